"""ParaView Python state: pin the bottom of a mesh and drag its top with RBF Handle
Deformation (Botsch & Kobbelt 2005).

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
Then change Handle Translation in the Properties panel and press Apply: the top follows,
the bottom stays, and the rest bends smoothly (r^3 kernel).
"""
import os

from paraview.simple import (Calculator, ColorBy, GetActiveViewOrCreate, Render, ResetCamera,
                             Show, XMLUnstructuredGridReader)
import paraview.simple as simple

here = os.path.dirname(os.path.abspath(__file__))
beam = XMLUnstructuredGridReader(registrationName="beam.vtu",
                                 FileName=[os.path.join(here, "..", "beam.vtu")])
# 1 = pinned (the bottom end), 2 = handle (the top end), 0 = free.
regions = Calculator(registrationName="Regions", Input=beam, ResultArrayName="Region",
                     ResultArrayType="Int", Function="(coordsZ < -4) + 2 * (coordsZ > 4)")
dragged = simple.RBFHandleDeformation(registrationName="Pin and drag", Input=regions,
                                      ConstraintArray="Region",
                                      HandleTranslation=[3.0, 0.0, -1.0],
                                      ComputeJacobianDeterminant=1)
view = GetActiveViewOrCreate("RenderView")
display = Show(dragged, view)
ColorBy(display, ("POINTS", "Region"))
Show(beam, view).Representation = "Outline"
view.CameraPosition = [0, -40, 0]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
ResetCamera(view)
Render(view)
