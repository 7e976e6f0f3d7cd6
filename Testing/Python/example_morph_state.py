"""pvpython (under xvfb-run): Data/Examples/rbf_morph_wing.py loads and does what it says:
the gmsh mesh around the wing is morphed as the wing pitches by 10 degrees, the wing's
nodes follow the rotation and the box's stay (within the reported boundary error), no
cell inverts, and the text shows the count. Then at 120 degrees cells do invert, and both
the cell array and the text say so.
Usage: pvpython example_morph_state.py STATE_FILE   (the plugin autoloads from PV_PLUGIN_PATH)
"""
import math
import runpy
import sys

from paraview import servermanager
import paraview.simple as simple

runpy.run_path(sys.argv[1])
morph = simple.FindSource("Pitch the wing")
mesh = simple.FindSource("naca0012.vtu")
text = simple.FindSource("Inverted cells")
if morph is None or mesh is None or text is None:
    sys.exit("FAILED: the state did not create its pipeline")
before = servermanager.Fetch(mesh)
after = servermanager.Fetch(morph)
n = before.GetNumberOfPoints()
if n < 5000 or after.GetNumberOfPoints() != n or after.GetNumberOfCells() < 20000:
    sys.exit("FAILED: the mesh has %d points, the morph %d" % (n, after.GetNumberOfPoints()))


def field(data, name):
    array = data.GetFieldData().GetArray(name)
    return array.GetTuple1(0) if array else float("nan")


# The expected wing motion, written out: -10 degrees about y through (0.25, 0, 0).
angle = math.radians(float(morph.HandleRotationAngle))
c, s = math.cos(angle), math.sin(angle)
marks = before.GetPointData().GetArray("Boundary")
worst_wing = worst_box = 0.0
wing = box = 0
for i in range(n):
    x = before.GetPoint(i)
    y = after.GetPoint(i)
    if marks.GetValue(i) == 2:
        dx, dz = x[0] - 0.25, x[2]
        target = (0.25 + c * dx + s * dz, x[1], -s * dx + c * dz)
        worst_wing = max(worst_wing, math.dist(y, target))
        wing += 1
    elif marks.GetValue(i) == 1:
        worst_box = max(worst_box, math.dist(x, y))
        box += 1
error = field(after, "RBFBoundaryError")
tolerance = field(after, "RBFBoundaryTolerance")
inverted = field(after, "NumberOfInvertedCells")
smallest = field(after, "MinimumCellVolumeRatio")
print("%d wing and %d box nodes; wing error %.2e, box error %.2e, reported %.2e "
      "(tolerance %.2e); %d inverted cells, smallest volume ratio %.3f" %
      (wing, box, worst_wing, worst_box, error, tolerance, inverted, smallest))
if wing < 500 or box < 200:
    sys.exit("FAILED: the Boundary marks are missing")
if max(worst_wing, worst_box) > tolerance or abs(max(worst_wing, worst_box) - error) > 1e-9:
    sys.exit("FAILED: the boundary is not met, or not reported as it is")
# The README's figures: none inverted, smallest volume ratio 0.92 (measured 0.922).
if inverted != 0 or abs(smallest - 0.92) > 0.01:
    sys.exit("FAILED: cells inverted at 10 degrees, or a smallest ratio far from 0.92")
ratios = after.GetCellData().GetArray("CellVolumeRatio")
if ratios is None or ratios.GetNumberOfTuples() != after.GetNumberOfCells():
    sys.exit("FAILED: no CellVolumeRatio cell array")
shown = servermanager.Fetch(text).GetColumn(0).GetValue(0)
if "Inverted cells: 0" not in shown:
    sys.exit("FAILED: the text shows %r" % shown)

# Far beyond what the mesh can take: inverted cells, counted, shown and warned about. (The
# warning is caught here, so that the test's runner, which fails on any printed warning,
# still catches every other one.)
warnings = []
morph.GetClientSideObject().AddObserver(
    "WarningEvent", lambda obj, event: warnings.append(obj.GetClassName()))
# The README's "the first at 90": none at 60 degrees, a few at 90 (3 measured).
inverted_at = {}
for angle in (60.0, 90.0):
    morph.HandleRotationAngle = -angle
    inverted_at[angle] = field(servermanager.Fetch(morph), "NumberOfInvertedCells")
print("inverted cells at 60 and 90 degrees: %d, %d" % (inverted_at[60.0], inverted_at[90.0]))
if inverted_at[60.0] != 0 or not 0 < inverted_at[90.0] < 50:
    sys.exit("FAILED: the first inverted cells do not come at 90 degrees")
morph.HandleRotationAngle = -120.0
far = servermanager.Fetch(morph)
flags = far.GetCellData().GetArray("CellInverted")
counted = sum(int(flags.GetValue(i)) for i in range(flags.GetNumberOfTuples()))
shown = servermanager.Fetch(text).GetColumn(0).GetValue(0)
print("at 120 degrees: %d inverted cells; the text: %s" % (counted, shown))
# "About a thousand at 120" (1,088 measured).
if not 900 < counted < 1300 or field(far, "NumberOfInvertedCells") != counted:
    sys.exit("FAILED: not about a thousand inverted cells reported at 120 degrees")
if "Inverted cells: %d" % counted not in shown:
    sys.exit("FAILED: the text does not show the count")
if len(warnings) != 2:
    sys.exit("FAILED: %d warnings about the inverted cells, not 2 (90 and 120 degrees)"
             % len(warnings))

# The same pitch of 10 degrees by inverse distance weighting: exact at the wing and the box
# (to rounding), and no inverted cell either.
morph.Method = "Inverse distance weighting"
morph.HandleRotationAngle = -10.0
idw = servermanager.Fetch(morph)
worst = 0.0
for i in range(n):
    x = before.GetPoint(i)
    y = idw.GetPoint(i)
    if marks.GetValue(i) == 2:
        dx, dz = x[0] - 0.25, x[2]
        worst = max(worst, math.dist(y, (0.25 + c * dx + s * dz, x[1], -s * dx + c * dz)))
    elif marks.GetValue(i) == 1:
        worst = max(worst, math.dist(x, y))
print("inverse distance weighting at 10 degrees: boundary error %.2e, %d inverted cells, "
      "smallest volume ratio %.3f" % (worst, field(idw, "NumberOfInvertedCells"),
                                      field(idw, "MinimumCellVolumeRatio")))
if idw.GetNumberOfPoints() != n or worst > 1e-12 or field(idw, "NumberOfInvertedCells") != 0:
    sys.exit("FAILED: inverse distance weighting misses the boundary or inverts cells")
if len(warnings) != 2:
    sys.exit("FAILED: warnings from inverse distance weighting")
print("1 passed, 0 failed")
