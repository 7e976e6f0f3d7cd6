"""ParaView Python state: bounded biharmonic skinning weights (Jacobson et al. 2011) of a
bar with three point handles, and the bar posed by them.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
"Handles" are three points on the bar's axis (ends and middle). "Skinning weights"
(Skinning Weights) gives each point of the bar one weight per handle, in the point array
SkinningWeights (components "point 0" .. "point 2"): the middle handle's weight is shown
on the rest bar, above, with its colour legend. "Posed handles" lifts the middle handle;
"Posed bar" (Skinning Deformation) follows it, below. The weights are solved once: move
the posed handles (edit the Poly Point Source) and the bar follows at once.
"""
from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, Line,
                             PolyPointSource, Render, ResetCamera, Show, Triangulate, Tube)
import paraview.simple as simple

LENGTH = 6.0
axis = Line(registrationName="Bar axis", Point1=[0, 0, 0], Point2=[LENGTH, 0, 0], Resolution=60)
tube = Tube(registrationName="Tube", Input=axis, NumberofSides=16, Capping=1)
tube.Radius = 0.5  # after creation: the radius domain's default (from the bounds) wins otherwise
bar = Triangulate(registrationName="Bar", Input=tube)

rest_points = [0.0, 0.0, 0.0, LENGTH / 2, 0.0, 0.0, LENGTH, 0.0, 0.0]
handles = PolyPointSource(registrationName="Handles", Points=rest_points)
lifted = list(rest_points)
lifted[4] = 1.5
posed_handles = PolyPointSource(registrationName="Posed handles", Points=lifted)
weights = simple.SkinningWeights(registrationName="Skinning weights", Input=bar,
                                 Handles=handles, EdgeLength=0.05)
posed = simple.SkinningDeformation(registrationName="Posed bar", Input=weights,
                                   Handles=handles, PosedHandles=posed_handles,
                                   WeightsArrayName="SkinningWeights")

view = GetActiveViewOrCreate("RenderView")
left = Show(weights, view)
ColorBy(left, ("POINTS", "SkinningWeights", "point 1"))
GetColorTransferFunction("SkinningWeights").RescaleTransferFunction(0.0, 1.0)
left.SetScalarBarVisibility(view, True)
right = Show(posed, view)
right.Position = [0.0, -3.0, 0.0]  # below the rest bar
ColorBy(right, ("POINTS", "SkinningWeights", "point 1"))
for source, offset in ((handles, 0.0), (posed_handles, -3.0)):
    shown = Show(source, view)
    shown.Representation = "Points"
    shown.PointSize = 14.0
    shown.RenderPointsAsSpheres = 1
    shown.DiffuseColor = shown.AmbientColor = [0.9, 0.15, 0.15]
    shown.Position = [0.0, offset, 0.0]
ResetCamera(view)
Render(view)
