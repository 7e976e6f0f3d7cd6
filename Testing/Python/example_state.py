"""pvpython (under xvfb-run): Data/Examples/rbf_pin_and_drag.py loads and does what it
says: the pinned bottom stays, the top moves by Handle Translation, the middle in between.
Usage: pvpython example_state.py STATE_FILE   (the plugin autoloads from PV_PLUGIN_PATH)
"""
import runpy
import sys

from paraview import servermanager
import paraview.simple as simple

runpy.run_path(sys.argv[1])
dragged = simple.FindSource("Pin and drag")
beam = simple.FindSource("beam.vtu")
if dragged is None or beam is None:
    sys.exit("FAILED: the state did not create its pipeline")
after = servermanager.Fetch(dragged)
before = servermanager.Fetch(beam)
if before.GetNumberOfPoints() == 0 or after.GetNumberOfPoints() != before.GetNumberOfPoints():
    sys.exit("FAILED: the dragged beam has %d points, the beam %d"
             % (after.GetNumberOfPoints(), before.GetNumberOfPoints()))
move = list(dragged.HandleTranslation)
worst_pinned = worst_handle = 0.0
middle = []
for i in range(before.GetNumberOfPoints()):
    x = before.GetPoint(i)
    y = after.GetPoint(i)
    d = [b - a for a, b in zip(x, y)]
    if x[2] < -4:
        worst_pinned = max(worst_pinned, max(abs(c) for c in d))
    elif x[2] > 4:
        worst_handle = max(worst_handle, max(abs(c - m) for c, m in zip(d, move)))
    elif abs(x[2]) < 0.2:
        middle.append(d[0])
print("pinned error %g, handle error %g, middle x-motion %g" %
      (worst_pinned, worst_handle, sum(middle) / len(middle)))
if worst_pinned > 1e-9 or worst_handle > 1e-9:
    sys.exit("FAILED: the constraints are not met")
if not 0.1 * move[0] < sum(middle) / len(middle) < 0.9 * move[0]:
    sys.exit("FAILED: the middle of the beam does not move part of the way")
print("1 passed, 0 failed")
