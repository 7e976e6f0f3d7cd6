"""On-demand benchmark (not a test): the inverted cells of the wing example as the wing
pitches, for each mesh-morphing method of RBF Handle Deformation.

It loads the example state Data/Examples/rbf_morph_wing.py as it is (its gmsh mesh of
about 16,000 nodes and 90,000 tetrahedra around a NACA 0012 wing; the wing's nodes are the
handles, the box's are pinned), then sets Handle Rotation Angle to each pitch and Method
to each of:
- RBF (Automatic: the r^3 fit, dense below 5000 constraints);
- inverse distance weighting, the constraints proposing their displacement alone;
- inverse distance weighting with Blend Rotations (the constraints propose their rigid
  motion).
For each it prints the inverted cells (NumberOfInvertedCells), the smallest volume ratio
and the boundary error. The README's wing figures come from this table.

Usage: PV_PLUGIN_PATH=build/lib/paraview-5.11/plugins/Deform \
           PYTHONPATH=build/lib/python3/dist-packages \
           pvpython Testing/Benchmarks/wing_pitch.py [degrees ...]   (default 10 30 60 90 120)
"""
import os
import sys
import time

import paraview.simple as simple
from paraview import servermanager

here = os.path.dirname(os.path.abspath(__file__))
state = os.path.join(here, "..", "..", "Data", "Examples", "rbf_morph_wing.py")
angles = [float(a) for a in sys.argv[1:]] or [10.0, 30.0, 60.0, 90.0, 120.0]

scope = {"__file__": state, "__name__": "wing_state"}
with open(state) as f:
    exec(compile(f.read(), state, "exec"), scope)
morph = scope["morph"]

methods = [("RBF (Automatic)", 0, 0), ("IDW", 3, 0), ("IDW, Blend Rotations", 3, 1)]
nodes = servermanager.Fetch(morph.Input).GetNumberOfPoints()
print("wing example: %d nodes; pitch in degrees; inverted cells, smallest volume ratio, "
      "boundary error, seconds" % nodes)
print("%-22s" % "method" + "".join("%24s" % ("%g deg" % a) for a in angles))
for label, method, blend in methods:
    morph.Method = method
    morph.BlendRotations = blend
    row = "%-22s" % label
    for angle in angles:
        morph.HandleRotationAngle = -angle  # nose up, as the example
        start = time.perf_counter()
        out = servermanager.Fetch(morph)
        seconds = time.perf_counter() - start
        fd = out.GetFieldData()
        if out.GetNumberOfPoints() != nodes or not fd.GetArray("NumberOfInvertedCells"):
            row += "%24s" % "failed"
            continue
        row += "%24s" % ("%d %.2f %.0e %.1fs" % (
            fd.GetArray("NumberOfInvertedCells").GetValue(0),
            fd.GetArray("MinimumCellVolumeRatio").GetValue(0),
            fd.GetArray("RBFBoundaryError").GetValue(0), seconds))
    print(row, flush=True)
