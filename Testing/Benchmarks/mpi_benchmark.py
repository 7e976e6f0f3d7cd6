"""Cage and lattice deformation of a distributed 1M-point mesh: time on N ranks, and the
largest difference to the serial result computed in the same process.

Usage: mpiexec -n N pvbatch mpi_benchmark.py PLUGIN_PATH [THETA PHI]
  (PYTHONPATH: the deform package and Testing/MPI, for deform_fixtures)

The mesh is ParaView's Sphere source (it makes one piece per rank by itself), 1000 x 1002
by default (1,000,002 points); the controls are made on rank 0 only. Rows: the first update
(bind + evaluation) and the mean of 5 updates after the control moved, on this many ranks;
then the serial `deform` filter on the whole mesh in this process (rank 0 alone, all its
threads), and the largest distance between each rank's points and the serial filter's
result for that rank's rest points (X0; the Sphere source computes a piece's points in
another order than the whole sphere's, so they differ from the whole's in the last bit).
"""
import sys
import time

from paraview import servermanager
from paraview.simple import Calculator, LoadPlugin, Sphere

LoadPlugin(sys.argv[1], ns=globals())

import builtins as B  # noqa: E402

import deform  # noqa: E402
import deform_fixtures as F  # noqa: E402
from deform_pvtools import on_rank_zero, say, structured_on_rank_zero  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPolyData  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402


def seconds(run):
    t0 = time.time()
    run()
    return time.time() - t0


def main():
    theta, phi = (int(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) > 3 else (1000, 1002)
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    mesh = Calculator(Input=Sphere(Radius=0.5, ThetaResolution=theta, PhiResolution=phi),
                      ResultArrayName="X0", Function="coords", ResultArrayType="Double")
    mesh.UpdatePipeline()
    n = mesh.GetDataInformation().GetNumberOfPoints()
    source = vtkSphereSource()
    source.SetRadius(0.5)
    source.SetThetaResolution(theta)
    source.SetPhiResolution(phi)
    source.Update()
    whole = source.GetOutput()
    say("%d points on %d rank(s); threads per rank: all cores" % (n, ranks))
    say("%-34s %10s %12s %12s %12s" % ("filter", "first", "re-deform", "serial 1st", "max diff"))

    cases = [
        ("Cage Deformation (mean value)", lambda t: on_rank_zero("cage(%g)" % t),
         lambda: on_rank_zero("cage(0.0)"), "CageDeformation", ("Cage", "DeformedCage"),
         lambda t: F.cage(t), lambda: F.cage(0.0), deform.vtkCageDeformation),
        ("Lattice Deformation (B-spline 3)", lambda t: structured_on_rank_zero("lattice(%g)" % t),
         lambda: structured_on_rank_zero("lattice(0.0)"), "LatticeDeformation",
         ("Lattice", "DeformedLattice"), lambda t: F.lattice(t), lambda: F.lattice(0.0),
         deform.vtkLatticeDeformation),
    ]
    for name, moved, rest, proxy_name, ports, serial_moved, serial_rest, vtk_class in cases:
        controls = {ports[0]: rest(), ports[1]: moved(1.0)}
        proxy = globals()[proxy_name](Input=mesh, TransformVectors=0, TransformNormals=0, **controls)
        first = seconds(proxy.UpdatePipeline)
        redeform = []
        for k in range(5):
            setattr(proxy, ports[1], moved(1.0 - 0.05 * (k + 1)))
            redeform.append(seconds(proxy.UpdatePipeline))
        setattr(proxy, ports[1], moved(1.0))
        proxy.UpdatePipeline()
        f = vtk_class()
        f.SetInputData(0, whole)
        f.SetInputData(1, serial_rest())
        f.SetInputData(2, serial_moved(1.0))
        f.TransformNormalsOff()
        f.TransformVectorsOff()
        serial_first = seconds(f.Update)
        worst = 0.0
        for r in range(ranks):
            piece = servermanager.Fetch(proxy, r)
            x0 = piece.GetPointData().GetArray("X0")
            rest_points = vtkPoints()
            rest_points.SetDataTypeToFloat()
            rest_points.SetNumberOfPoints(piece.GetNumberOfPoints())
            for i in range(piece.GetNumberOfPoints()):
                rest_points.SetPoint(i, x0.GetTuple3(i))
            alone = vtkPolyData()
            alone.SetPoints(rest_points)
            f.SetInputData(0, alone)
            f.Update()
            want = f.GetOutput()
            for i in range(piece.GetNumberOfPoints()):
                p, q = piece.GetPoint(i), want.GetPoint(i)
                worst = B.max(worst, B.abs(p[0] - q[0]), B.abs(p[1] - q[1]), B.abs(p[2] - q[2]))
        say("%-34s %9.2fs %11.3fs %11.2fs %12.1e" % (name, first, B.sum(redeform) / len(redeform),
                                                    serial_first, worst))


main()
