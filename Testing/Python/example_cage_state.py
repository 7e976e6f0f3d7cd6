"""pvpython (under xvfb-run): Data/Examples/cage_armadillo_transform.py (or
cage_builder_armadillo.py, whose cage Cage Builder makes) loads and does what it says. The cage moves by a similarity (a Transform filter), so every coordinate type must
move the armadillo by that same similarity: compared with the armadillo itself put through
an identical Transform. Switching Coordinates rebinds; moving the cage again does not.
Usage: pvpython example_cage_state.py STATE_FILE   (the plugin autoloads from PV_PLUGIN_PATH)
"""
import runpy
import sys

from paraview import servermanager
import paraview.simple as simple

import deform  # noqa: F401  (so that filter objects are the wrapped Deform classes)

runpy.run_path(sys.argv[1])
caged = simple.FindSource("Caged armadillo")
armadillo = simple.FindSource("armadillo.vtp")
moved_cage = simple.FindSource("Moved Cage")
if caged is None or armadillo is None or moved_cage is None:
    sys.exit("FAILED: the state did not create its pipeline")

expected = simple.Transform(Input=armadillo)
expected.Transform = "Transform"


def check(label):
    for name in ("Rotate", "Scale", "Translate"):
        setattr(expected.Transform, name, list(getattr(moved_cage.Transform, name)))
    got = servermanager.Fetch(caged)
    want = servermanager.Fetch(expected)
    b = want.GetBounds()
    size = sum((b[2 * i + 1] - b[2 * i]) ** 2 for i in range(3)) ** 0.5
    worst = 0.0
    for i in range(want.GetNumberOfPoints()):
        p, q = got.GetPoint(i), want.GetPoint(i)
        worst = max(worst, max(abs(a - c) for a, c in zip(p, q)))
    print("%-30s %d points, worst error %.3g (relative %.3g)" %
          (label, got.GetNumberOfPoints(), worst, worst / size))
    if want.GetNumberOfPoints() == 0 or got.GetNumberOfPoints() != want.GetNumberOfPoints() \
            or worst > 1e-6 * size:  # measured 3.1e-7 (float points) at most
        sys.exit("FAILED: %s does not reproduce the cage's similarity" % label)
    return got


cage = simple.FindSource("Cage")
if cage is not None and cage.GetXMLName() == "CageBuilder":
    # A built cage: valid, as its field data says, and what the deformation used.
    built = servermanager.Fetch(cage)
    valid = built.GetFieldData().GetArray("CageIsValid")
    if valid is None or valid.GetTuple1(0) != 1:
        sys.exit("FAILED: Cage Builder's cage is not valid")
    print("Cage Builder: %d vertices, minimum clearance %.3g" % (
        built.GetNumberOfPoints(),
        built.GetFieldData().GetArray("CageMinimumClearance").GetTuple1(0)))

check("Green, as in the state")
# Move the cage again (a new similarity): no new bind.
filter_object = caged.GetClientSideObject()
binds = filter_object.GetBindCount()
moved_cage.Transform.Rotate = [10.0, -20.0, 45.0]
moved_cage.Transform.Scale = [0.8, 0.8, 0.8]
check("Green, cage moved again")
if filter_object.GetBindCount() != binds:
    sys.exit("FAILED: moving the cage rebound the coordinates")
caged.Coordinates = "Mean Value"
check("Mean Value")
if filter_object.GetBindCount() != binds + 1:
    sys.exit("FAILED: changing Coordinates did not rebind exactly once")
if filter_object.HasHarmonicCoordinates():
    caged.Coordinates = "Harmonic"
    check("Harmonic")
print("1 passed, 0 failed")
