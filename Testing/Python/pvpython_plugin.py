"""pvpython: load the Deform plugin, create each proxy by its label's name and run it.

Usage: pvpython pvpython_plugin.py PLUGIN_PATH
Exits non-zero on the first failed check.
"""
import math
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin, PointSource, Sphere, Transform, UpdatePipeline, Wavelet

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
sphere.UpdatePipeline()  # so that the bounds domain sees real bounds
f = TwistBendTaper(Input=sphere)  # noqa: F821 (defined by LoadPlugin)

# Defaults, as documented in the XML.
check(f.Mode == "Bend", "default mode is Bend")
check(abs(f.Rate - 90.0) < 1e-12, "default rate is 90 degrees per unit")
check(list(f.Axis) == [0.0, 1.0, 0.0], "default axis is +y")
check(f.LimitRange == 0, "no range limit by default")
bounds = sphere.GetDataInformation().GetBounds()
centre = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
check(all(abs(a - b) < 1e-6 for a, b in zip(f.Origin, centre)),
      "Origin defaults to the centre of the input's bounds")
for name in ("TransformNormals", "TransformVectors", "ComputeDisplacement",
             "ComputeJacobianDeterminant", "GeometricVectorArrays", "GeometricNormalArrays"):
    check(name in f.ListProperties(), "inherits the base property " + name)

# The defaults visibly deform ParaView's default sphere (a twist about its own axis did
# not): some point moves by more than a tenth of the radius.
from paraview import servermanager as _sm  # noqa: E402
default_sphere = Sphere()
default_sphere.UpdatePipeline()
bent = TwistBendTaper(Input=default_sphere)  # noqa: F821
before, after = _sm.Fetch(default_sphere), _sm.Fetch(bent)
check(after.GetNumberOfPoints() == before.GetNumberOfPoints() > 0, "the default bend keeps the points")
moved = max(sum((a - b) ** 2 for a, b in zip(before.GetPoint(i), after.GetPoint(i))) ** 0.5
            for i in range(before.GetNumberOfPoints()))
check(moved > 0.05, "the default bend moves the default sphere visibly (%.3f)" % moved)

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

# Geometric arrays are transformed only when chosen: a new filter on an input with other
# 3-component arrays transforms none of them (ParaView would otherwise default the lists
# to the first array of their domain).
from paraview.simple import Calculator  # noqa: E402

tagged = Calculator(Input=sphere, ResultArrayName="X0", Function="coords")
tagged.UpdatePipeline()
plain = TwistBendTaper(Input=tagged)  # noqa: F821
UpdatePipeline(proxy=plain)
plain_object = plain.GetClientSideObject()
check(len(plain.GeometricNormalArrays) == 0 and len(plain.GeometricVectorArrays) == 0 and
      plain_object.GetNumberOfGeometricNormalArrays() == 0 and
      plain_object.GetNumberOfGeometricVectorArrays() == 0,
      "no geometric normal or vector arrays unless chosen")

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
# float points: measured 1.2e-7
check(worst < 5e-7, "bend matches Barr's formula (max error %g)" % worst)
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
# --- "RBF Handle Deformation" -------------------------------------------------------------
# Centres: 20 random points in a ball (not coplanar); targets: the centres through an affine
# Transform. The RBF field then reproduces that affine map everywhere, written out here.
ball = Sphere(Center=[0.2, -0.1, 0.3], Radius=0.8, ThetaResolution=12, PhiResolution=10)
UpdatePipeline(proxy=ball)  # so that HandleTarget's bounds domain sees the input's bounds
centres = PointSource(NumberOfPoints=20, Center=[0.2, -0.1, 0.3], Radius=1.0)
r = RBFHandleDeformation(Input=ball, Centres=centres)  # noqa: F821 (defined by LoadPlugin)

check(r.Kernel == "Triharmonic r^3", "RBF: default kernel is Triharmonic r^3")
check(list(r.GetProperty("Kernel").Available) ==
      ["Triharmonic r^3", "Biharmonic r", "Thin plate r^2 log r", "Gaussian",
       "Inverse multiquadric", "Wendland (compact)"], "RBF: the kernel enumeration")
check(r.ShapeParameter == 1.0 and r.SupportRadius == 1.0 and r.Smoothing == 0.0,
      "RBF: ShapeParameter 1, SupportRadius 1, Smoothing 0 by default")
check(r.DisplacementArray == "None", "RBF: no displacement array by default")
check(r.Method == "Automatic" and abs(r.BoundaryTolerance - 1e-4) < 1e-15
      and r.MaximumNumberOfCentres == 5000, "RBF: automatic method, tolerance 1e-4, 5000 centres")
check(r.ConstraintDisplacementArray == "None" and r.HandleRotationAngle == 0
      and list(r.HandleRotationAxis) == [0.0, 0.0, 1.0]
      and list(r.HandleTransform) == [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0],
      "RBF: the handle motion is the identity by default")
check(r.ComputeCellQuality == 0 and r.RefuseInvertedCells == 0, "cell quality is off by default")
check(list(r.TargetOverrides) == [] and r.HandleIndex == -1, "RBF: no overrides, no handle")
check(r.TargetCentres is None, "RBF: TargetCentres is optional and empty")
bb = ball.GetDataInformation().GetBounds()
mid = [(bb[0] + bb[1]) / 2, (bb[2] + bb[3]) / 2, (bb[4] + bb[5]) / 2]
check(max(abs(m - c) for m, c in zip(mid, [0.2, -0.1, 0.3])) < 1e-3, "RBF: the input is updated")
check(all(abs(a - b) < 1e-6 for a, b in zip(r.HandleTarget, mid)),
      "RBF: HandleTarget defaults to the centre of the input's bounds")
for name in ("TransformNormals", "ComputeJacobianDeterminant", "GeometricVectorArrays"):
    check(name in r.ListProperties(), "RBF: inherits the base property " + name)

# Without targets the result is the input.
UpdatePipeline(proxy=r)
vtk_rbf = r.GetClientSideObject()
check(isinstance(vtk_rbf, deform.vtkRBFDeformation), "RBF: the proxy's object is deform's class")
ball_data = servermanager.Fetch(ball)
identity = servermanager.Fetch(r)
check(identity.GetNumberOfPoints() == ball_data.GetNumberOfPoints() and
      all(identity.GetPoint(i) == ball_data.GetPoint(i) for i in range(ball_data.GetNumberOfPoints())),
      "RBF: without targets the output is the input")
check(vtk_rbf.GetBindCount() == 0, "RBF: and nothing is bound")

# The kernel text reaches the VTK object as its enum value.
for text, value in (("Biharmonic r", 1), ("Wendland (compact)", 5), ("Triharmonic r^3", 0)):
    r.Kernel = text
    r.UpdateVTKObjects()
    check(vtk_rbf.GetKernel() == value, "RBF: Kernel '%s' is %d on the VTK object" % (text, value))

# Affine targets: x' = t + Rz(30 deg) S x (vtkTransform: translate, rotate, then scale).
moved = Transform(Input=centres)
moved.Transform.Translate = [0.3, -0.2, 0.1]
moved.Transform.Rotate = [0.0, 0.0, 30.0]
moved.Transform.Scale = [1.2, 0.8, 1.1]
r.TargetCentres = moved
r.ComputeJacobianDeterminant = 1
UpdatePipeline(proxy=r)
cz, sz = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))


def affine(p):
    sx, sy, sz_ = 1.2 * p[0], 0.8 * p[1], 1.1 * p[2]
    return (0.3 + cz * sx - sz * sy, -0.2 + sz * sx + cz * sy, 0.1 + sz_)


centre_data = servermanager.Fetch(centres)
moved_data = servermanager.Fetch(moved)
check(max(abs(a - b) for i in range(20)
          for a, b in zip(moved_data.GetPoint(i), affine(centre_data.GetPoint(i)))) < 1e-5,
      "RBF: the Transform moves the centres as written out here")
out = servermanager.Fetch(r)
check(out.GetNumberOfPoints() == ball_data.GetNumberOfPoints(), "RBF: same number of points")
worst = max(abs(a - b) for i in range(out.GetNumberOfPoints())
            for a, b in zip(out.GetPoint(i), affine(ball_data.GetPoint(i))))
# float points: measured 1.1e-7
check(worst < 5e-7, "RBF: affine targets reproduce the affine map (max error %g)" % worst)
det = out.GetPointData().GetArray("JacobianDeterminant")
check(det is not None and abs(det.GetValue(0) - 1.2 * 0.8 * 1.1) < 1e-5,
      "RBF: det J is the affine map's determinant")
check(vtk_rbf.GetBindCount() == 1, "RBF: one bind")

# Overrides (flat rows index, x, y, z) and the handle reach the VTK object; deforming the
# centres themselves shows each named centre on its new target (interpolation).
at_centres = RBFHandleDeformation(Input=centres, Centres=centres,  # noqa: F821
                                  TargetCentres=moved)
at_centres.TargetOverrides = [2, 0.5, 0.6, 0.7, 7, -0.4, 0.1, 0.9]
at_centres.HandleIndex = 11
at_centres.HandleTarget = [0.9, -0.8, 0.05]
UpdatePipeline(proxy=at_centres)
vtk_at = at_centres.GetClientSideObject()
check(vtk_at.GetNumberOfTargetOverrides() == 2, "RBF: two override rows on the VTK object")
check(vtk_at.GetHandleIndex() == 11 and
      all(abs(a - b) < 1e-12 for a, b in zip(vtk_at.GetHandleTarget(), [0.9, -0.8, 0.05])),
      "RBF: HandleIndex and HandleTarget reach the VTK object")
got = servermanager.Fetch(at_centres)
check(got.GetNumberOfPoints() == 20, "RBF: the centres deformed keep their 20 points")
want = {i: affine(centre_data.GetPoint(i)) for i in range(20)}
want[2] = (0.5, 0.6, 0.7)
want[7] = (-0.4, 0.1, 0.9)
want[11] = (0.9, -0.8, 0.05)
worst = max(abs(a - b) for i in range(20) for a, b in zip(got.GetPoint(i), want[i]))
check(worst < 1e-5, "RBF: overridden, handled and other centres land on their targets (%g)" % worst)

# Dragging the handle only re-solves.
at_centres.HandleTarget = [0.7, -0.6, 0.2]
UpdatePipeline(proxy=at_centres)
got = servermanager.Fetch(at_centres)
check(got.GetNumberOfPoints() == 20 and
      max(abs(a - b) for a, b in zip(got.GetPoint(11), (0.7, -0.6, 0.2))) < 1e-5,
      "RBF: the moved handle centre follows HandleTarget")
check(vtk_at.GetBindCount() == 1, "RBF: moving the handle does not bind again")
at_centres.TargetOverrides = []
UpdatePipeline(proxy=at_centres)
check(vtk_at.GetNumberOfTargetOverrides() == 0, "RBF: clearing the table clears the overrides")

# Cage Deformation: a cube cage scaled by 1.5 in x through a Transform (which shares the
# cage's cells) maps the points by the same scaling (mean value coordinates reproduce
# affine maps).
from paraview.simple import Box, Clean, Transform, Triangulate  # noqa: E402

ball = Sphere(Radius=0.8, ThetaResolution=12, PhiResolution=10)
cage = Clean(Input=Triangulate(Input=Box(XLength=2, YLength=2, ZLength=2)))
scaled = Transform(Input=cage)
scaled.Transform.Scale = [1.5, 1.0, 1.0]
caged = CageDeformation(Input=ball, Cage=cage, DeformedCage=scaled)  # noqa: F821
UpdatePipeline(proxy=caged)
check(isinstance(caged.GetClientSideObject(), deform.vtkCageDeformation), "the cage proxy's class")
before = servermanager.Fetch(ball)
after = servermanager.Fetch(caged)
check(after.GetNumberOfPoints() == before.GetNumberOfPoints(), "cage: same number of points")
worst = 0.0
for i in range(before.GetNumberOfPoints()):
    x, y, z = before.GetPoint(i)
    got = after.GetPoint(i)
    worst = max(worst, abs(got[0] - 1.5 * x), abs(got[1] - y), abs(got[2] - z))
# float points: measured 6e-8
check(worst < 5e-7, "cage: a scaled cage scales the points (max error %g)" % worst)

# Wire Deformation: the defaults of the XML, the radius from the input's extent, and a
# translated straight wire moving the points near it by the fall-off times the translation.
from paraview.simple import Line  # noqa: E402

ball.UpdatePipeline()
axis = Line(Point1=[-2.0, 0.0, 0.0], Point2=[2.0, 0.0, 0.0], Resolution=8)
lifted = Transform(Input=axis)
lifted.Transform.Translate = [0.0, 0.0, 0.25]
wired = WireDeformation(Input=ball, ReferenceCurves=axis, DeformedWires=lifted)  # noqa: F821
check(isinstance(wired.GetClientSideObject(), deform.vtkWireDeformation), "the wire proxy's class")
check(wired.Falloff == "Quartic" and wired.Rotation == "Tangent", "wire: Quartic fall-off, Tangent rotation")
check(wired.Scale == 1.0 and wired.RotationAmount == 1.0 and wired.Localization == 1.0,
      "wire: Scale, RotationAmount and Localization 1 by default")
check(wired.TwistArrayName == "None", "wire: no twist array by default")
b = ball.GetDataInformation().GetBounds()
extent = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
check(abs(wired.DropoffRadius - 0.1 * extent) < 1e-9 * extent,
      "wire: DropoffRadius defaults to a tenth of the input's extent (%g)" % wired.DropoffRadius)
wired.DropoffRadius = 1.0
UpdatePipeline(proxy=wired)
before = servermanager.Fetch(ball)
after = servermanager.Fetch(wired)
check(before.GetNumberOfPoints() > 0 and after.GetNumberOfPoints() == before.GetNumberOfPoints(),
      "wire: the lifted ball keeps its points")
worst = 0.0
for i in range(before.GetNumberOfPoints()):
    x, y, z = before.GetPoint(i)
    d = math.hypot(y, z)  # the closest point is on the axis: |x| < 2
    f = (1 - d * d) ** 2 if d < 1 else 0.0
    got = after.GetPoint(i)
    worst = max(worst, abs(got[0] - x), abs(got[1] - y), abs(got[2] - (z + 0.25 * f)))
# float points: measured 2.8e-8
check(worst < 5e-7, "wire: a lifted wire lifts the points by the fall-off (max error %g)" % worst)

print("all checks passed")
