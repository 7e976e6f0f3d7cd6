"""pvpython: the installed plugin autoloads from PV_PLUGIN_PATH, and the installed `deform`
package is the one imported. Usage: pvpython installed_plugin.py PREFIX"""
import os
import sys

from paraview import servermanager, simple

prefix = os.path.realpath(sys.argv[1])
import deform  # noqa: E402

if not os.path.realpath(deform.__file__).startswith(prefix):
    sys.exit("FAILED: imported deform from %s, not from the install prefix" % deform.__file__)
# The autoloaded plugin's proxy appears in paraview.simple under its label's name.
if not hasattr(simple, "TwistBendTaper"):
    sys.exit("FAILED: the installed plugin did not autoload from PV_PLUGIN_PATH")
proxy = simple.TwistBendTaper(Input=simple.Sphere())
proxy.UpdatePipeline()
if not isinstance(proxy.GetClientSideObject(), deform.vtkGlobalDeformation):
    sys.exit("FAILED: the installed plugin's object is not deform.vtkGlobalDeformation")
if servermanager.Fetch(proxy).GetNumberOfPoints() == 0:
    sys.exit("FAILED: the installed plugin produced no points")
print("installed plugin and package load from", prefix)
