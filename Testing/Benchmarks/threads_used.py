"""Whether Deform's loops really use every core, and leave the process's vtkSMPTools backend
alone (on demand, not a timed test). Binds mean value coordinates of a point cloud to a
sphere cage, and solves Skinning Weights (its own solver threads, one handle each) on a
tetrahedral grid; prints the CPU time over the wall time of each Update(), with the backend
before and after. With VTK_SMP_MAX_THREADS=1 both must drop to one core. The same script runs under plain Python, pvpython and the ParaView GUI:

  PYTHONPATH=build/lib/python3/dist-packages python3 Testing/Benchmarks/threads_used.py
  PYTHONPATH=build/lib/python3/dist-packages pvpython Testing/Benchmarks/threads_used.py
  PYTHONPATH=build/lib/python3/dist-packages xvfb-run -a paraview \
      --script=Testing/Benchmarks/threads_used.py --exit

Optional argument (plain Python and pvpython): the number of points (default 200000).
"""
import os
import sys
import time

import deform
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersSources import vtkPointSource, vtkSphereSource


def main(n):
    cage = vtkSphereSource()
    cage.SetThetaResolution(16)
    cage.SetPhiResolution(16)
    cage.Update()
    cloud = vtkPointSource()
    cloud.SetNumberOfPoints(n)
    cloud.SetRadius(0.45)
    cloud.Update()
    f = deform.vtkCageDeformation()
    f.SetInputData(0, cloud.GetOutput())
    f.SetInputData(1, cage.GetOutput())
    f.SetInputData(2, cage.GetOutput())
    f.SetCoordinates(0)  # mean value
    before = vtkSMPTools.GetBackend()
    cpu, wall = time.process_time(), time.perf_counter()
    f.Update()
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    got = f.GetOutput().GetNumberOfPoints()
    print(f"{LABEL}: {got} of {n} points bound and deformed against a "
          f"{cage.GetOutput().GetNumberOfPolys()}-face cage in {wall:.2f} s wall, "
          f"{cpu:.2f} s CPU: CPU/wall {cpu / wall:.2f} on {os.cpu_count()} cores; "
          f"vtkSMPTools backend {before} before, {vtkSMPTools.GetBackend()} after", flush=True)
    if got != n:
        raise SystemExit("the filter failed")


def skinning_weights(n=14, handles=4):
    image = vtkImageData()
    image.SetDimensions(n, n, n)
    image.SetSpacing(1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1))
    tets = vtkDataSetTriangleFilter()
    tets.SetInputData(image)
    grid = vtkAppendFilter()
    grid.SetInputConnection(tets.GetOutputPort())
    grid.Update()
    points, verts = vtkPoints(), vtkCellArray()
    for i in range(handles):
        points.InsertNextPoint(i / (handles - 1), 0.5, 0.5)
        verts.InsertNextCell(1, [i])
    h = vtkPolyData()
    h.SetPoints(points)
    h.SetVerts(verts)
    f = deform.vtkSkinningWeights()
    f.SetInputData(0, grid.GetOutput())
    f.SetInputData(1, h)
    before = vtkSMPTools.GetBackend()
    cpu, wall = time.process_time(), time.perf_counter()
    f.Update()
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    got = f.GetOutput().GetNumberOfPoints()
    print(f"{LABEL}: Skinning Weights, {handles} point handles on {got} grid points, "
          f"{wall:.2f} s wall, {cpu:.2f} s CPU: CPU/wall {cpu / wall:.2f} on {os.cpu_count()} "
          f"cores; vtkSMPTools backend {before} before, {vtkSMPTools.GetBackend()} after",
          flush=True)
    if got != grid.GetOutput().GetNumberOfPoints():
        raise SystemExit("the filter failed")


# pvpython and the GUI run ParaView's vtkpython; the GUI's --script leaves argv empty.
if "vtkpython" not in os.path.basename(sys.executable):
    LABEL = os.path.basename(sys.executable)
else:
    LABEL = "ParaView GUI" if sys.argv in ([], [""]) else "pvpython"
main(int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1].isdigit() else 200000)
skinning_weights()
