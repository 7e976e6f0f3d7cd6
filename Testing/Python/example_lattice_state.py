"""pvpython (under xvfb-run): Data/Examples/lattice_direct_manipulation_armadillo.py loads
and does what it says: the two picked armadillo points land on their targets (the solved
lattice's least-norm move takes them there), and points far from them move less.
Usage: pvpython example_lattice_state.py STATE_FILE   (the plugin autoloads from PV_PLUGIN_PATH)
"""
import runpy
import sys

from paraview import servermanager
import paraview.simple as simple

runpy.run_path(sys.argv[1])
out = simple.FindSource("Manipulated armadillo")
rest = simple.FindSource("armadillo.vtp")
picked = simple.FindSource("Picked points")
targets = simple.FindSource("Targets")
if None in (out, rest, picked, targets):
    sys.exit("FAILED: the state did not create its pipeline")
before = servermanager.Fetch(rest)
after = servermanager.Fetch(out)
if after.GetNumberOfPoints() != before.GetNumberOfPoints() or after.GetNumberOfPoints() == 0:
    sys.exit("FAILED: the output has %d points, the armadillo %d"
             % (after.GetNumberOfPoints(), before.GetNumberOfPoints()))
b = before.GetBounds()
size = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
p = list(picked.Points)
t = list(targets.Points)
worst = 0.0
for k in range(2):
    pk, tk = p[3 * k:3 * k + 3], t[3 * k:3 * k + 3]
    # the armadillo's point at the picked position
    i = min(range(before.GetNumberOfPoints()),
            key=lambda j: sum((a - c) ** 2 for a, c in zip(before.GetPoint(j), pk)))
    worst = max(worst, max(abs(a - c) for a, c in zip(after.GetPoint(i), tk)))
    moved = max(abs(a - c) for a, c in zip(tk, pk))
    if moved < 0.05 * size:
        sys.exit("FAILED: target %d is only %g from its point: nothing to test" % (k, moved))
print("picked points miss their targets by %.3g (%.2g of the size)" % (worst, worst / size))
if worst > 1e-6 * size:
    sys.exit("FAILED: a picked point misses its target by %g" % worst)
lowest = min(range(before.GetNumberOfPoints()), key=lambda j: before.GetPoint(j)[1])
foot = max(abs(a - c) for a, c in zip(after.GetPoint(lowest), before.GetPoint(lowest)))
if not foot < 0.05 * size:
    sys.exit("FAILED: the lowest point (a foot) moved by %g" % foot)
print("lattice direct manipulation state: 1 passed, 0 failed")
