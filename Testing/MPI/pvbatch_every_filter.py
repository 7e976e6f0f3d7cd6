"""mpiexec -n 2 pvbatch: every Deform filter on a D3-distributed mesh equals its serial run.

Usage: mpiexec -n 2 pvbatch pvbatch_every_filter.py PLUGIN_PATH

The script runs on rank 0 and drives both ranks through proxies. The input and every
control object come from Programmable Sources that produce them on rank 0 only (as a
single-file reader would); D3 distributes the input. The serial references are plain VTK
filters and the `deform` helpers run on rank 0 alone in this process, with the global
controller set: they must not enter a collective (they would hang). Distributed points are
paired with the serial ones through the X0 array (their rest position).
"""
import sys

from paraview import servermanager
from paraview.simple import D3, LoadPlugin

LoadPlugin(sys.argv[1], ns=globals())

# Programmable Sources bring numpy's max, min, abs... into this main namespace: name
# Python's own explicitly.
import builtins as B  # noqa: E402

import deform  # noqa: E402
import deform_fixtures as F  # noqa: E402
from deform_pvtools import (Checks, Pairing, largest_difference, on_rank_zero, pieces,  # noqa: E402
                            structured_on_rank_zero)


def run(f):
    f.Update()
    return f.GetOutput()


def main():
    checks = Checks()
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    checks.check(ranks >= 2, "%d ranks" % ranks)

    # The input, distributed by D3 from rank 0.
    distributed = D3(Input=on_rank_zero("mesh()"))
    serial_mesh = F.mesh()
    pairing = Pairing(serial_mesh)
    diagonal = pairing.diagonal

    # --- Deformation filters, control objects on rank 0 only. -------------------------
    cage0 = on_rank_zero("cage(0.0)")
    cage1 = on_rank_zero("cage(1.0)")
    for coordinates, label in (("Mean Value", "mean_value"), ("Green", "green"),
                               ("Harmonic", "harmonic")):
        settings = dict(HarmonicEdgeLength=0.25) if coordinates == "Harmonic" else {}
        # det J on: the bind stores the coordinates' gradients, on every rank's piece.
        proxy = CageDeformation(Input=distributed, Cage=cage0, DeformedCage=cage1,  # noqa: F821
                                Coordinates=coordinates, TransformVectors=0,
                                ComputeJacobianDeterminant=1, **settings)
        serial = deform.cage_deform(serial_mesh, F.cage(0.0), F.cage(1.0), coordinates=label,
                                    TransformVectors=0, ComputeJacobianDeterminant=1, **settings)
        parts = pieces(proxy, ranks)
        pairing.compare(checks, "Cage Deformation (%s)" % coordinates, parts, serial)
        pairing.compare_array(checks, "Cage Deformation (%s)" % coordinates, parts, serial,
                              "JacobianDeterminant")

    proxy = LatticeDeformation(Input=distributed, Lattice=structured_on_rank_zero("lattice(0.0)"),  # noqa: F821
                               DeformedLattice=structured_on_rank_zero("lattice(1.0)"),
                               TransformVectors=0)
    f = deform.vtkLatticeDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetInputData(1, F.lattice(0.0))
    f.SetInputData(2, F.lattice(1.0))
    f.TransformVectorsOff()
    pairing.compare(checks, "Lattice Deformation", pieces(proxy, ranks), run(f))

    proxy = RBFHandleDeformation(Input=distributed, Centres=on_rank_zero("centres(0.0)"),  # noqa: F821
                                 TargetCentres=on_rank_zero("centres(1.0)"), TransformVectors=0)
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetInputData(1, F.centres(0.0))
    f.SetInputData(2, F.centres(1.0))
    f.TransformVectorsOff()
    pairing.compare(checks, "RBF Handle Deformation (centres on a port)", pieces(proxy, ranks), run(f))

    proxy = WireDeformation(Input=distributed, ReferenceCurves=on_rank_zero("wire(0.0)"),  # noqa: F821
                            DeformedWires=on_rank_zero("wire(1.0)"), DropoffRadius=0.5,
                            TransformVectors=0)
    serial = deform.wire_deform(serial_mesh, F.wire(0.0), F.wire(1.0), DropoffRadius=0.5,
                                TransformVectors=0)
    pairing.compare(checks, "Wire Deformation", pieces(proxy, ranks), serial)

    proxy = SkinningDeformation(Input=distributed, Handles=on_rank_zero("handles(0.0)"),  # noqa: F821
                                PosedHandles=on_rank_zero("handles(1.0)"), WeightsArrayName="W",
                                Method="Dual Quaternion", TransformVectors=0)
    serial = deform.skin(serial_mesh, F.handles(0.0), F.handles(1.0), weights="W",
                         method="dual_quaternion", TransformVectors=0)
    pairing.compare(checks, "Skinning Deformation (weights array)", pieces(proxy, ranks), serial)

    # --- Control objects made by Deform's own filters from controls on rank 0. ---------
    lattice0 = structured_on_rank_zero("lattice(0.0)")
    moved_lattice = LatticeDirectManipulation(Lattice=lattice0,  # noqa: F821
                                              Constraints=on_rank_zero("constraints(0.0)"),
                                              Targets=on_rank_zero("constraints(1.0)"))
    proxy = LatticeDeformation(Input=distributed, Lattice=lattice0,  # noqa: F821
                               DeformedLattice=moved_lattice, TransformVectors=0)
    manipulation = deform.vtkLatticeDirectManipulation()
    manipulation.SetInputData(0, F.lattice(0.0))
    manipulation.SetInputData(1, F.constraints(0.0))
    manipulation.SetInputData(2, F.constraints(1.0))
    f = deform.vtkLatticeDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetInputData(1, F.lattice(0.0))
    f.SetInputData(2, run(manipulation))
    f.TransformVectorsOff()
    pairing.compare(checks, "Lattice Deformation (lattice from Lattice Direct Manipulation)",
                    pieces(proxy, ranks), run(f))

    skeleton0 = on_rank_zero("skeleton()")
    rotations = [v for row in F.BONE_ROTATIONS for v in row]
    posed = SkeletonPose(Input=skeleton0, BoneRotations=rotations)  # noqa: F821
    proxy = SkinningDeformation(Input=distributed, Handles=skeleton0, PosedHandles=posed,  # noqa: F821
                                WeightsArrayName="WB", Method="Dual Quaternion",
                                TransformVectors=0)
    pose = deform.vtkSkeletonPose()
    pose.SetInputData(F.skeleton())
    for row in F.BONE_ROTATIONS:
        pose.AddBoneRotation(*row)
    serial = deform.skin(serial_mesh, F.skeleton(), run(pose), weights="WB",
                         method="dual_quaternion", TransformVectors=0)
    pairing.compare(checks, "Skinning Deformation (bones posed by Skeleton Pose)",
                    pieces(proxy, ranks), serial)

    # --- Filters that derive their control from the whole distributed input. ----------
    proxy = RBFHandleDeformation(Input=distributed, ConstraintArray="Marks",  # noqa: F821
                                 HandleTranslation=[0.05, 0.1, 0.2], TransformVectors=0)
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetConstraintArray("Marks")
    f.SetHandleTranslation(0.05, 0.1, 0.2)
    f.TransformVectorsOff()
    pairing.compare(checks, "RBF Handle Deformation (Constraint Array, gathered)",
                    pieces(proxy, ranks), run(f))

    # Mesh morphing: a solver's displacements on the marked points, greedy centres, and the
    # cell-quality guard.
    proxy = RBFHandleDeformation(Input=distributed, ConstraintArray="Marks",  # noqa: F821
                                 ConstraintDisplacementArray="Disp", Method="Greedy selection",
                                 BoundaryTolerance=1e-6, ComputeCellQuality=1,
                                 TransformVectors=0)
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetConstraintArray("Marks")
    f.SetConstraintDisplacementArray("Disp")
    f.SetMethodToGreedy()
    f.SetBoundaryTolerance(1e-6)
    f.ComputeCellQualityOn()
    f.TransformVectorsOff()
    pairing.compare(checks, "RBF Handle Deformation (Constraint Displacement Array, greedy)",
                    pieces(proxy, ranks), run(f))

    # Inverse distance weighting of the gathered constraints, with the handle's rotation
    # blended apart (its tree is built on the same sorted constraints on every rank).
    proxy = RBFHandleDeformation(Input=distributed, ConstraintArray="Marks",  # noqa: F821
                                 Method="Inverse distance weighting", BlendRotations=1,
                                 HandleRotationAngle=25,
                                 HandleRotationCentre=[0.1, 0.0, 0.0], ComputeCellQuality=1,
                                 TransformVectors=0)
    f = deform.vtkRBFDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetConstraintArray("Marks")
    f.SetMethodToInverseDistance()
    f.BlendRotationsOn()
    f.SetHandleRotationAngle(25)
    f.SetHandleRotationCentre(0.1, 0.0, 0.0)
    f.ComputeCellQualityOn()
    f.TransformVectorsOff()
    pairing.compare(checks, "RBF Handle Deformation (inverse distance weighting, rotation)",
                    pieces(proxy, ranks), run(f))

    proxy = CageBuilder(Input=distributed, TargetNumberOfVertices=60)  # noqa: F821
    serial = deform.build_cage(serial_mesh, TargetNumberOfVertices=60)
    built = pieces(proxy, ranks)
    worst = B.max(largest_difference(piece, serial) for piece in built)
    checks.check(worst <= 1e-12 * diagonal and serial.GetNumberOfCells() == built[0].GetNumberOfCells(),
                 "Cage Builder: the %d-vertex serial cage on every rank (largest difference %.3g)"
                 % (serial.GetNumberOfPoints(), worst))

    proxy = LatticeBuilder(Input=distributed, Frame="Oriented", Resolution=[3, 4, 5])  # noqa: F821
    f = deform.vtkLatticeBuilder()
    f.SetInputData(serial_mesh)
    f.SetFrameToOriented()
    f.SetResolution(3, 4, 5)
    serial = run(f)
    worst = B.max(largest_difference(piece, serial) for piece in pieces(proxy, ranks))
    checks.check(worst <= 1e-12 * diagonal,
                 "Lattice Builder (Oriented): the serial %d-point lattice on every rank "
                 "(largest difference %.3g)" % (serial.GetNumberOfPoints(), worst))

    small = D3(Input=on_rank_zero("mesh(20, 14)"))
    proxy = SkinningWeights(Input=small, Handles=on_rank_zero("handles(0.0)"), EdgeLength=0.12)  # noqa: F821
    f = deform.vtkSkinningWeights()
    f.SetInputData(0, F.mesh(20, 14))
    f.SetInputData(1, F.handles(0.0))
    f.SetEdgeLength(0.12)
    serial = run(f)
    serial_weights = serial.GetPointData().GetArray("SkinningWeights")
    x0 = serial.GetPointData().GetArray("X0")
    rows = {x0.GetTuple3(i): i for i in range(serial.GetNumberOfPoints())}
    worst = 0.0
    counts = []
    seen = set()
    for piece in pieces(proxy, ranks):
        counts.append(piece.GetNumberOfPoints())
        w = piece.GetPointData().GetArray("SkinningWeights")
        px0 = piece.GetPointData().GetArray("X0")
        if not w or not px0 or not serial_weights:
            worst = float("inf")
            continue
        for i in range(piece.GetNumberOfPoints()):
            j = rows[px0.GetTuple3(i)]
            seen.add(j)
            worst = B.max(worst, B.max(B.abs(a - b) for a, b in zip(w.GetTuple(i), serial_weights.GetTuple(j))))
    # Every distinct rest position of the serial run reached some rank.
    checks.check(B.min(counts) > 0 and worst <= 1e-10 and len(rows) > 0 and len(seen) == len(rows),
                 "Skinning Weights (gathered, solved once, scattered): points per rank %s, "
                 "largest weight difference %.3g" % (counts, worst))
    return checks.summary()


# Only a failure exits early: sys.exit(0) on rank 0 skips MPI's finalize and mpiexec reports
# an abnormal termination.
if main():
    sys.exit(1)
