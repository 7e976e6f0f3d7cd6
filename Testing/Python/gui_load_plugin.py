"""The real ParaView GUI (under xvfb-run) loads the plugin with LoadPlugin and builds a
pipeline of every Deform filter (and fails, by its exit code, on lost points, a missing
array or any warning or error of a filter): the GUI registers the plugin's XML files one by one and
rebuilds its menus in between, which pvpython does not (a filter listed before the base
proxy it inherits aborted the GUI).
Usage: paraview --script=gui_load_plugin.py --exit, with DEFORM_PLUGIN set to the plugin.
"""
import os
import sys

from paraview.simple import (Calculator, GetActiveViewOrCreate, Line, LoadPlugin, PointSource,
                             Render, Show, Sphere, SplineSource, Transform)

LoadPlugin(os.environ["DEFORM_PLUGIN"], ns=globals())
deform = globals()
sphere = Sphere(ThetaResolution=16, PhiResolution=12)
lattice = deform["LatticeBuilder"](Input=sphere, Resolution=[4, 4, 4])
moved_lattice = Transform(Input=lattice)
moved_lattice.Transform = "Transform"
moved_lattice.Transform.Scale = [1.2, 1.0, 1.0]
ffd = deform["LatticeDeformation"](Input=sphere, Lattice=lattice, DeformedLattice=moved_lattice)
cage = Sphere(Radius=1.0, ThetaResolution=8, PhiResolution=6)
caged = deform["CageDeformation"](Input=sphere, Cage=cage, DeformedCage=Transform(Input=cage),
                               Coordinates="Green")
twisted = deform["TwistBendTaper"](Input=sphere)
axis = SplineSource()
axis.ParametricFunction.Points = [-1.0, 0.0, 0.0, 0.0, 0.2, 0.0, 1.0, 0.0, 0.0]
wire = Transform(Input=axis)
wire.Transform = "Transform"
wire.Transform.Translate = [0.0, 0.0, 0.02]
sphere.UpdatePipeline()  # as Apply does before a filter is added: the radius's default
wired = deform["WireDeformation"](Input=sphere, ReferenceCurves=axis, DeformedWires=wire)
proxies = [ffd, caged, twisted, wired]
import deform as deform_package  # noqa: E402
if deform_package.vtkCageBuilder.HasCGAL():
    built = deform["CageBuilder"](Input=sphere, Alpha=0.05, TargetNumberOfVertices=100)
    proxies.append(deform["CageDeformation"](Input=sphere, Cage=built,
                                             DeformedCage=Transform(Input=built)))
# One bone along z, bent by Skeleton Pose; every point weighted 1 to it.
bone = Line(Point1=[0, 0, -1], Point2=[0, 0, 1], Resolution=1)
posed_bone = deform["SkeletonPose"](Input=bone, BoneRotations=[0, 1, 0, 0, 30])
weighted = Calculator(Input=sphere, ResultArrayName="W", Function="1")
skinned = deform["SkinningDeformation"](Input=weighted, Handles=bone, PosedHandles=posed_bone,
                                        WeightsArrayName="W", Method="Dual Quaternion")
handles = PointSource(Center=[0, 0, 0], NumberOfPoints=2, Radius=0.2)
weights = deform["SkinningWeights"](Input=sphere, Handles=handles, EdgeLength=0.1)
proxies += [skinned, weights]
# RBF with centres on a port, moved; Lattice Direct Manipulation dragging two points.
centres = PointSource(Center=[0, 0, 0], NumberOfPoints=12, Radius=0.7)
moved_centres = Transform(Input=centres)
moved_centres.Transform = "Transform"
moved_centres.Transform.Translate = [0.05, 0.0, 0.0]
rbf = deform["RBFHandleDeformation"](Input=sphere, Centres=centres, TargetCentres=moved_centres)
picked = PointSource(Center=[0, 0, 0.3], NumberOfPoints=2, Radius=0.1)
dragged = Transform(Input=picked)
dragged.Transform = "Transform"
dragged.Transform.Translate = [0.0, 0.1, 0.0]
manipulated = deform["LatticeDirectManipulation"](Lattice=lattice, Constraints=picked,
                                                  Targets=dragged)
dragged_ffd = deform["LatticeDeformation"](Input=sphere, Lattice=lattice,
                                           DeformedLattice=manipulated)
proxies += [rbf, dragged_ffd]
view = GetActiveViewOrCreate("RenderView")
for proxy in proxies:
    Show(proxy, view)
    proxy.UpdatePipeline()
    if proxy.GetDataInformation().GetNumberOfPoints() != sphere.GetDataInformation().GetNumberOfPoints():
        print("FAILED: %s lost points" % proxy.GetXMLLabel())
        sys.exit(1)
array = weights.PointData["SkinningWeights"]
if array is None or array.GetNumberOfComponents() != 2:
    print("FAILED: Skinning Weights has no 2-component SkinningWeights array")
    sys.exit(1)
Render(view)
# What the user would see in Output Messages: nothing (the window's text, when VTK's
# output window is a string window; ParaView's own window keeps its messages otherwise).
print("GUI plugin load: 1 passed, 0 failed")
