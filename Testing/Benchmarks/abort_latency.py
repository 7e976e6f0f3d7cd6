"""How the long Deform steps honour abort (on demand, not a timed test): for each step, one
full run, then one run with an abort requested at 40% of that time from a progress
observer (as ParaView's abort button is read, on a progress event). Prints the largest gap
between progress events (how long the GUI goes without a chance to abort) and the time
from the request to Update() returning. The goal is at most 1 s between events and 2 s
from a request to the stop.

Usage: PYTHONPATH=build/lib/python3/dist-packages python3 Testing/Benchmarks/abort_latency.py \
         [SKINNING_EDGE=0.02] [HARMONIC_EDGE=0.01] [RBF_CENTRES=6000] [skinning,harmonic,cage,rbf]
"""
import sys
import time

import deform
from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkFiltersSources import vtkSphereSource, vtkPointSource


def sphere(r=1.0, res=48):
    s = vtkSphereSource()
    s.SetRadius(r)
    s.SetThetaResolution(res)
    s.SetPhiResolution(res)
    s.Update()
    return s.GetOutput()


def points(pts):
    p = vtkPoints()
    cells = vtkCellArray()
    for i, x in enumerate(pts):
        p.InsertNextPoint(*x)
        cells.InsertNextCell(1, [i])
    out = vtkPolyData()
    out.SetPoints(p)
    out.SetVerts(cells)
    return out


def measure(name, make, abort_after):
    f = make()
    stamps = []
    state = {"requested": None}

    def on_progress(obj, event):
        now = time.perf_counter()
        stamps.append(now)
        if abort_after is not None and state["requested"] is None and now - t0 > abort_after:
            state["requested"] = now
            obj.SetAbortExecute(1)

    f.AddObserver(vtkCommand.ProgressEvent, on_progress)
    t0 = time.perf_counter()
    f.Update()
    t1 = time.perf_counter()
    gaps = [b - a for a, b in zip([t0] + stamps, stamps + [t1])]
    latency = t1 - state["requested"] if state["requested"] else float("nan")
    out = f.GetOutputDataObject(0)
    print("%-28s total %6.2f s  progress events %4d  largest gap %5.2f s  abort latency %s  output points %d"
          % (name, t1 - t0, len(stamps), max(gaps), "%.2f s" % latency if state["requested"] else "-",
             out.GetNumberOfPoints() if hasattr(out, "GetNumberOfPoints") else -1))
    return t1 - t0


def skinning_weights():
    f = deform.vtkSkinningWeights()
    f.SetInputData(0, sphere(1.0, 48))
    f.SetInputData(1, points([(0.5, 0, 0), (-0.5, 0, 0), (0, 0.5, 0), (0, -0.5, 0)]))
    f.SetEdgeLength(float(sys.argv[1]) if len(sys.argv) > 1 else 0.02)
    return f


def harmonic():
    f = deform.vtkCageDeformation()
    f.SetInputData(0, sphere(0.8, 32))
    f.SetInputData(1, sphere(1.0, 12))
    f.SetInputData(2, sphere(1.1, 12))
    f.SetCoordinates(2)
    f.SetHarmonicEdgeLength(float(sys.argv[2]) if len(sys.argv) > 2 else 0.01)
    return f


def cage_builder():
    p = vtkPointSource()
    p.SetNumberOfPoints(200000)
    p.SetRadius(1.0)
    p.Update()
    f = deform.vtkCageBuilder()
    f.SetInputData(0, p.GetOutput())
    return f


def rbf_dense():
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 6000
    p = vtkPointSource()
    p.SetNumberOfPoints(n)
    p.SetRadius(1.0)
    p.Update()
    q = vtkPointSource()
    q.SetNumberOfPoints(n)
    q.SetRadius(1.05)
    q.Update()
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, sphere(1.0, 64))
    f.SetInputData(1, p.GetOutput())
    f.SetInputData(2, q.GetOutput())
    f.SetMethod(1)
    f.SetMaximumNumberOfCentres(10000)
    return f


cases = {"skinning": ("Skinning Weights", skinning_weights), "harmonic": ("Harmonic cage coordinates", harmonic),
         "cage": ("Cage Builder", cage_builder), "rbf": ("RBF dense fit", rbf_dense)}
for name, make in [cases[c] for c in (sys.argv[4].split(",") if len(sys.argv) > 4 else cases)]:
    try:
        total = measure(name + " (full)", make, None)
        measure(name + " (abort)", make, 0.4 * total)
    except Exception as e:  # noqa: BLE001
        print(name, "failed:", e)
