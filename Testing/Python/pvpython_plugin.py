"""pvpython: load the Deform plugin, create each proxy by its label's name and run it.

Usage: pvpython pvpython_plugin.py PLUGIN_PATH
Exits non-zero on the first failed check.
"""
import math
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin, Sphere, UpdatePipeline, Wavelet

LoadPlugin(sys.argv[1], ns=globals())
# With the `deform` package on PYTHONPATH, objects made through proxies are instances of
# the wrapped classes: the plugin and the package share one library.
import deform  # noqa: E402


def check(condition, what):
    if not condition:
        print("FAILED:", what)
        sys.exit(1)
    print("ok:", what)


# The proxy is named after its label, "Twist Bend Taper".
sphere = Sphere(Center=[1.0, 2.0, 3.0], Radius=0.5, ThetaResolution=16, PhiResolution=12)
f = TwistBendTaper(Input=sphere)  # noqa: F821 (defined by LoadPlugin)

# Defaults, as documented in the XML.
check(f.Mode == "Twist", "default mode is Twist")
check(abs(f.Rate - 45.0) < 1e-12, "default rate is 45 degrees per unit")
check(list(f.Axis) == [0.0, 0.0, 1.0], "default axis is +z")
check(f.LimitRange == 0, "no range limit by default")
bounds = sphere.GetDataInformation().GetBounds()
centre = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
check(all(abs(a - b) < 1e-6 for a, b in zip(f.Origin, centre)),
      "Origin defaults to the centre of the input's bounds")
for name in ("TransformNormals", "TransformVectors", "ComputeDisplacement",
             "ComputeJacobianDeterminant", "GeometricVectorArrays", "GeometricNormalArrays"):
    check(name in f.ListProperties(), "inherits the base property " + name)

# Set properties; they reach the VTK object.
f.Mode = "Bend"
f.Rate = 40.0
f.Origin = [1.0, 2.0, 3.0]
f.Axis = [0.0, 0.0, 2.0]
f.BendDirection = [1.0, 0.0, 0.0]
f.ComputeJacobianDeterminant = 1
UpdatePipeline(proxy=f)
vtk_object = f.GetClientSideObject()
check(isinstance(vtk_object, deform.vtkGlobalDeformation), "the proxy's object is deform's class")
check(vtk_object.GetMode() == 1 and abs(vtk_object.GetRate() - 40.0) < 1e-12,
      "Mode and Rate reach the VTK object")

# Result against Barr's bend written out here.
inp = servermanager.Fetch(sphere)
out = servermanager.Fetch(f)
check(out.GetNumberOfPoints() == inp.GetNumberOfPoints(), "same number of points")
k = math.radians(40.0)
worst = 0.0
for i in range(inp.GetNumberOfPoints()):
    x, y, z = inp.GetPoint(i)
    u, t = x - 1.0, z - 3.0
    th = k * t
    want = (1.0 + math.cos(th) * (u - 1 / k) + 1 / k, y, 3.0 - math.sin(th) * (u - 1 / k))
    got = out.GetPoint(i)
    worst = max(worst, max(abs(a - b) for a, b in zip(got, want)))
check(worst < 1e-5, "bend matches Barr's formula (max error %g)" % worst)
det = out.GetPointData().GetArray("JacobianDeterminant")
check(det is not None, "JacobianDeterminant array produced")
x0 = inp.GetPoint(0)
check(abs(det.GetValue(0) - (1 - k * (x0[0] - 1.0))) < 1e-5, "det J = 1 - k u")

# Image data in, structured grid out.
wavelet = Wavelet(WholeExtent=[0, 4, 0, 4, 0, 4])
g = TwistBendTaper(Input=wavelet, Mode="Taper", Rate=0.01)  # noqa: F821
UpdatePipeline(proxy=g)
check(servermanager.Fetch(g).GetClassName() == "vtkStructuredGrid",
      "image data becomes a structured grid")
check(servermanager.Fetch(g).GetPointData().GetArray("RTData") is not None,
      "point arrays are passed")
print("all checks passed")
