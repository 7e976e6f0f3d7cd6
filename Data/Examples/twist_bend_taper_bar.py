"""ParaView Python state: Barr's global deformations (Barr 1984) of a square bar: twisted,
bent and tapered about its axis, beside the bar at rest.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
"Bar" is a square tube along y (4 units long, 80 rings). "Twisted", "Bent" and "Tapered"
are three Twist Bend Taper filters on it, shown left to right after the ghosted bar; each is coloured by how far its points moved,
on one colour scale. Edit their Rate, Axis, Origin or Range and press Apply.
"""
from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, Line,
                             Render, ResetCamera, Show, Triangulate, Tube)
import paraview.simple as simple

LENGTH = 4.0
axis = Line(registrationName="Bar axis", Point1=[0, 0, 0], Point2=[0, LENGTH, 0], Resolution=80)
tube = Tube(registrationName="Square tube", Input=axis, NumberofSides=4, Capping=1)
tube.Radius = 0.35  # after creation: the radius domain's default (from the bounds) wins otherwise
bar = Triangulate(registrationName="Bar", Input=tube)

common = dict(Input=bar, Origin=[0, 0, 0], Axis=[0, 1, 0], ComputeDisplacement=1)
twisted = simple.TwistBendTaper(registrationName="Twisted", Mode="Twist", Rate=45.0, **common)
bent = simple.TwistBendTaper(registrationName="Bent", Mode="Bend", Rate=20.0,
                             BendDirection=[1, 0, 0], **common)
tapered = simple.TwistBendTaper(registrationName="Tapered", Mode="Taper", Rate=0.25, **common)

view = GetActiveViewOrCreate("RenderView")
rest = Show(bar, view)
rest.Opacity = 0.35
# Left to right: the bar at rest (ghosted), twisted, bent, tapered.
for x, proxy in ((1.5, twisted), (3.0, bent), (7.0, tapered)):
    display = Show(proxy, view)
    display.Position = [x, 0.0, 0.0]
    ColorBy(display, ("POINTS", "Displacement", "Magnitude"))
display.SetScalarBarVisibility(view, True)
GetColorTransferFunction("Displacement").RescaleTransferFunction(0.0, 2.5)
view.CameraPosition = [3.5, 2.0, 16.0]
view.CameraFocalPoint = [3.5, 2.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
ResetCamera(view)
Render(view)
