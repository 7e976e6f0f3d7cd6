"""mpiexec -n 2 pvbatch: every Deform filter on a D3-distributed mesh equals its serial run.

Usage: mpiexec -n 2 pvbatch pvbatch_every_filter.py PLUGIN_PATH

The script runs on rank 0 and drives both ranks through proxies. The input and every
control object come from Programmable Sources that produce them on rank 0 only (as a
single-file reader would); D3 distributes the input. The serial references are plain VTK
filters and the `deform` helpers run on rank 0 alone in this process, with the global
controller set: they must not enter a collective (they would hang). Distributed points are
paired with the serial ones through the X0 array (their rest position).
"""
import os
import sys
import time

from paraview import servermanager
from paraview.simple import D3, LoadPlugin, ProgrammableSource

LoadPlugin(sys.argv[1], ns=globals())
# Programmable Sources run their scripts in this interpreter's main namespace and bring
# numpy's and ParaView's array functions (max, index, diagonal...) into it: everything
# below lives in main(), and Python's own max/min/abs are named explicitly.
import builtins as B  # noqa: E402

import deform  # noqa: E402
import deform_fixtures as F  # noqa: E402


def main():
    started = time.time()
    failures = []


    def say(text):
        os.write(1, (text + "\n").encode())


    def check(ok, what):
        say(("ok: " if ok else "FAILED: ") + what)
        if not ok:
            failures.append(what)


    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    if ranks < 2:
        say("FAILED: expected at least 2 ranks, got %d" % ranks)
        return 1


    def on_rank_zero(expression, output_type="vtkPolyData"):
        """A source that makes F.<expression> on rank 0 only (empty elsewhere)."""
        script = (
            "from vtkmodules.vtkParallelCore import vtkMultiProcessController\n"
            "import deform_fixtures as F\n"
            "c = vtkMultiProcessController.GetGlobalController()\n"
            "if c is None or c.GetLocalProcessId() == 0:\n"
            "    self.GetOutput().ShallowCopy(F.%s)\n" % expression)
        return ProgrammableSource(OutputDataSetType=output_type, Script=script)


    def structured_on_rank_zero(expression):
        """The same for a structured grid, whose whole extent every rank must know."""
        info = (
            "import deform_fixtures as F\n"
            "from paraview import util\n"
            "util.SetOutputWholeExtent(self, F.%s.GetExtent())\n" % expression)
        source = on_rank_zero(expression, "vtkStructuredGrid")
        source.ScriptRequestInformation = info
        return source


    # The input, distributed.
    mesh_source = on_rank_zero("mesh()")
    distributed = D3(Input=mesh_source)
    distributed.UpdatePipeline()
    serial_mesh = F.mesh()
    diagonal = serial_mesh.GetLength()
    serial_index = {}
    for i in range(serial_mesh.GetNumberOfPoints()):
        serial_index[serial_mesh.GetPointData().GetArray("X0").GetTuple3(i)] = i


    def pieces(proxy):
        proxy.UpdatePipeline()
        return [servermanager.Fetch(proxy, r) for r in range(ranks)]


    def compare_points(name, proxy, serial, tolerance=1e-12):
        """Every rank's points against the serial output's, paired through X0."""
        worst = 0.0
        counts = []
        for piece in pieces(proxy):
            counts.append(piece.GetNumberOfPoints() if piece else 0)
            x0 = piece.GetPointData().GetArray("X0") if piece else None
            if not x0:
                continue
            for i in range(piece.GetNumberOfPoints()):
                j = serial_index[x0.GetTuple3(i)]
                worst = B.max(worst, B.max(B.abs(a - b) for a, b in zip(piece.GetPoint(i), serial.GetPoint(j))))
        moved = B.max(B.max(B.abs(a - b) for a, b in zip(serial.GetPoint(j), serial_mesh.GetPoint(j)))
                    for j in range(serial.GetNumberOfPoints())) if serial.GetNumberOfPoints() else 0.0
        check(B.min(counts) > 0 and serial.GetNumberOfPoints() == serial_mesh.GetNumberOfPoints()
              and moved > 1e-3 * diagonal and worst <= tolerance * diagonal,
              "%s: points per rank %s, serial moved up to %.3g, largest difference %.3g (%.2g of the diagonal)"
              % (name, counts, moved, worst, worst / diagonal))


    def run(f):
        f.Update()
        return f.GetOutput()


    # --- Deformation filters with control objects on rank 0 only. -----------------------
    cage0 = on_rank_zero("cage(0.0)")
    cage1 = on_rank_zero("cage(1.0)")
    for coordinates, label in (("Mean Value", "mean_value"), ("Green", "green"), ("Harmonic", "harmonic")):
        settings = dict(HarmonicEdgeLength=0.25) if coordinates == "Harmonic" else {}
        proxy = CageDeformation(Input=distributed, Cage=cage0, DeformedCage=cage1,  # noqa: F821
                                Coordinates=coordinates, TransformVectors=0, **settings)
        serial = deform.cage_deform(serial_mesh, F.cage(0.0), F.cage(1.0), coordinates=label,
                                    TransformVectors=0, **settings)
        compare_points("Cage Deformation (%s)" % coordinates, proxy, serial)

    lattice0 = structured_on_rank_zero("lattice(0.0)")
    lattice1 = structured_on_rank_zero("lattice(1.0)")
    proxy = LatticeDeformation(Input=distributed, Lattice=lattice0, DeformedLattice=lattice1,  # noqa: F821
                               TransformVectors=0)
    f = deform.vtkLatticeDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetInputData(1, F.lattice(0.0))
    f.SetInputData(2, F.lattice(1.0))
    f.TransformVectorsOff()
    compare_points("Lattice Deformation", proxy, run(f))

    proxy = RBFHandleDeformation(Input=distributed, Centres=on_rank_zero("centres(0.0)"),  # noqa: F821
                           TargetCentres=on_rank_zero("centres(1.0)"), TransformVectors=0)
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetInputData(1, F.centres(0.0))
    f.SetInputData(2, F.centres(1.0))
    f.TransformVectorsOff()
    compare_points("RBF Handle Deformation (centres on a port)", proxy, run(f))

    proxy = WireDeformation(Input=distributed, ReferenceCurves=on_rank_zero("wire(0.0)"),  # noqa: F821
                            DeformedWires=on_rank_zero("wire(1.0)"), DropoffRadius=0.5, TransformVectors=0)
    serial = deform.wire_deform(serial_mesh, F.wire(0.0), F.wire(1.0), DropoffRadius=0.5,
                                TransformVectors=0)
    compare_points("Wire Deformation", proxy, serial)

    proxy = SkinningDeformation(Input=distributed, Handles=on_rank_zero("handles(0.0)"),  # noqa: F821
                                PosedHandles=on_rank_zero("handles(1.0)"), WeightsArrayName="W",
                                Method="Dual Quaternion", TransformVectors=0)
    serial = deform.skin(serial_mesh, F.handles(0.0), F.handles(1.0), weights="W",
                         method="dual_quaternion", TransformVectors=0)
    compare_points("Skinning Deformation (weights array)", proxy, serial)

    # --- Filters that derive their control object from the whole distributed input. -----
    proxy = RBFHandleDeformation(Input=distributed, ConstraintArray="Marks",  # noqa: F821
                           HandleTranslation=[0.05, 0.1, 0.2], TransformVectors=0)
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetConstraintArray("Marks")
    f.SetHandleTranslation(0.05, 0.1, 0.2)
    f.TransformVectorsOff()
    compare_points("RBF Handle Deformation (Constraint Array, gathered)", proxy, run(f))


    def same_points(a, b):
        if not a or not b or a.GetNumberOfPoints() != b.GetNumberOfPoints() or a.GetNumberOfPoints() == 0:
            return float("inf")
        return B.max(B.max(B.abs(p - q) for p, q in zip(a.GetPoint(i), b.GetPoint(i)))
                   for i in range(a.GetNumberOfPoints()))


    proxy = CageBuilder(Input=distributed, TargetNumberOfVertices=60)  # noqa: F821
    serial = deform.build_cage(serial_mesh, TargetNumberOfVertices=60)
    built = pieces(proxy)
    worst = B.max(same_points(piece, serial) for piece in built)
    check(worst <= 1e-12 * diagonal and serial.GetNumberOfCells() == built[0].GetNumberOfCells(),
          "Cage Builder: %d-vertex cage on every rank, largest difference to serial %.3g"
          % (serial.GetNumberOfPoints(), worst))

    proxy = LatticeBuilder(Input=distributed, Frame="Oriented", Resolution=[3, 4, 5])  # noqa: F821
    f = deform.vtkLatticeBuilder()
    f.SetInputData(serial_mesh)
    f.SetFrameToOriented()
    f.SetResolution(3, 4, 5)
    serial = run(f)
    built = pieces(proxy)
    worst = B.max(same_points(piece, serial) for piece in built)
    check(worst <= 1e-12 * diagonal,
          "Lattice Builder (Oriented): %d control points on every rank, largest difference to serial %.3g"
          % (serial.GetNumberOfPoints(), worst))

    small_source = on_rank_zero("mesh(20, 14)")
    small = D3(Input=small_source)
    proxy = SkinningWeights(Input=small, Handles=on_rank_zero("handles(0.0)"), EdgeLength=0.12)  # noqa: F821
    f = deform.vtkSkinningWeights()
    f.SetInputData(0, F.mesh(20, 14))
    f.SetInputData(1, F.handles(0.0))
    f.SetEdgeLength(0.12)
    serial = run(f)
    serial_weights = serial.GetPointData().GetArray("SkinningWeights")
    small_index = {}
    for i in range(serial.GetNumberOfPoints()):
        small_index[serial.GetPointData().GetArray("X0").GetTuple3(i)] = i
    worst = 0.0
    counts = []
    for piece in pieces(proxy):
        counts.append(piece.GetNumberOfPoints())
        w = piece.GetPointData().GetArray("SkinningWeights")
        x0 = piece.GetPointData().GetArray("X0")
        if not w or not x0:
            worst = float("inf")
            continue
        for i in range(piece.GetNumberOfPoints()):
            j = small_index[x0.GetTuple3(i)]
            worst = B.max(worst, B.max(B.abs(a - b) for a, b in zip(w.GetTuple(i), serial_weights.GetTuple(j))))
    check(serial_weights is not None and B.min(counts) > 0 and worst <= 1e-10,
          "Skinning Weights (gathered, solved once, scattered): points per rank %s, largest weight difference %.3g"
          % (counts, worst))

    say("%d checks failed, in %.1f s" % (len(failures), time.time() - started))
    say("0 passed, 1 failed" if failures else "1 passed, 0 failed")
    return 1 if failures else 0


# Only a failure exits early: sys.exit(0) on rank 0 skips MPI's finalize and mpiexec reports
# an abnormal termination.
if main():
    sys.exit(1)
