"""Loads every example state (Data/Examples/*.py) in the real ParaView GUI, one GUI per state
as File > Load State would, and fails on any message a user would see in Output Messages;
with an output folder it also saves each view as STATE.png (the README's gallery).

Usage (the plugin's .so in DEFORM_PLUGIN; one state per run):
  xvfb-run -a -s "-screen 0 1280x1024x24" paraview --script=Utilities/gallery.py --exit
with DEFORM_STATE=Data/Examples/NAME.py and, for a screenshot, DEFORM_GALLERY=FOLDER.
Utilities/make_gallery.sh runs it over every state. It prints "state loaded: NAME" when the
state ran and its view rendered; Testing/Python/run_requiring.sh fails the test on any VTK
warning or error printed on the way (what Output Messages shows).
"""
import os
import runpy
import sys

import paraview.simple as simple

simple.LoadPlugin(os.environ["DEFORM_PLUGIN"], ns=vars(simple))
state = os.environ["DEFORM_STATE"]
name = os.path.splitext(os.path.basename(state))[0]
runpy.run_path(state, run_name="__main__")
view = simple.GetActiveView()
sources = simple.GetSources()
if view is None or not sources:
    print("FAILED: %s made no view or no pipeline" % name)
    sys.exit(1)
# What the view shows (GetDisplayProperties would create, and show, what the state hides).
shown = [r for r in view.Representations
         if r.GetProperty("Visibility") is not None and r.Visibility and
         r.GetProperty("Input") is not None and r.Input is not None and
         r.Input.GetDataInformation().GetNumberOfPoints() > 0]
if not shown:
    print("FAILED: %s shows nothing with points" % name)
    sys.exit(1)
# Every Deform filter of the state gives points (an empty output is a failed filter).
import deform  # noqa: E402
for source_name, source in sources.items():
    vtk_class = source.SMProxy.GetVTKClassName() or ""
    if hasattr(deform, vtk_class) and source.GetDataInformation().GetNumberOfPoints() == 0:
        print("FAILED: %s: the Deform filter %s gives no points" % (name, source_name[0]))
        sys.exit(1)
simple.SetActiveSource(None)  # no interactive widget over the picture
simple.Render(view)
folder = os.environ.get("DEFORM_GALLERY")
if folder:
    simple.SaveScreenshot(os.path.join(folder, name + ".png"), view, ImageResolution=[800, 600])
print("state loaded: %s (%d representations shown)" % (name, len(shown)))
