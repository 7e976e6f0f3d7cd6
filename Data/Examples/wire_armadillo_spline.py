"""ParaView Python state: bend the armadillo (from Debian's libcgal-demo) with a wire along
its body axis, edited with ParaView's spline widget.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
"Body Axis" is a Spline Source through four handles on the torso's centreline (the
centroids of horizontal slices of the mesh): the reference curve. "Wire" is a second
Spline Source with the same number of handles and the same resolution, its upper handles
moved sideways. Select "Wire" in the Pipeline Browser and drag its handles in the 3D view
(the spline widget), then Apply: the armadillo follows. The closest points on the body
axis are found once, so dragging the wire only re-evaluates. Points farther than the
Dropoff Radius from the axis (coloured by WireFalloff = 0) do not move.
"""
import os
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, ResetCamera, Show,
                             SplineSource, XMLPolyDataReader)
import paraview.simple as simple

# Data/cgal_meshes.py: a helper (not a state) that finds the CGAL demo meshes.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402

mesh_file = cgal_mesh_vtp("armadillo")
if mesh_file is None:
    raise RuntimeError("the armadillo comes from Debian's libcgal-demo package: install it")
armadillo = XMLPolyDataReader(registrationName="armadillo.vtp", FileName=[mesh_file])

# Handles on the body axis: centroids of 6-unit thick slices across the torso (y is up).
mesh = servermanager.Fetch(armadillo)
handles = []
for y in (-40.0, -10.0, 20.0, 45.0):
    total, count = [0.0, 0.0, 0.0], 0
    for i in range(mesh.GetNumberOfPoints()):
        p = mesh.GetPoint(i)
        if abs(p[1] - y) < 3.0:
            total = [a + b for a, b in zip(total, p)]
            count += 1
    handles.append([c / count for c in total])

RESOLUTION = 80
axis = SplineSource(registrationName="Body Axis")
axis.ParametricFunction.Points = [c for h in handles for c in h]
axis.Resolution = RESOLUTION
# The wire: the same spline, the upper two handles swung sideways and forward.
moved = [list(h) for h in handles]
moved[2][0] += 12.0
moved[3][0] += 30.0
moved[3][2] += 10.0
wire = SplineSource(registrationName="Wire")
wire.ParametricFunction.Points = [c for h in moved for c in h]
wire.Resolution = RESOLUTION

bent = simple.WireDeformation(registrationName="Bent armadillo", Input=armadillo,
                              ReferenceCurves=axis, DeformedWires=wire, DropoffRadius=40.0,
                              ComputeDiagnostics=1)

view = GetActiveViewOrCreate("RenderView")
display = Show(bent, view)
ColorBy(display, ("POINTS", "WireFalloff"))
display.SetScalarBarVisibility(view, True)
display.Opacity = 0.6  # the wires run inside the body
wire_display = Show(wire, view)
wire_display.LineWidth = 4.0
wire_display.RenderLinesAsTubes = 1
wire_display.DiffuseColor = wire_display.AmbientColor = [0.9, 0.15, 0.15]
Show(axis, view).Opacity = 0.5
ResetCamera(view)
Render(view)
