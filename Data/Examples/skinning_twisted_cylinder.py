"""ParaView Python state: a cylinder with a two-bone skeleton, the second bone twisted 90
degrees about its own axis. Left: linear blend skinning collapses at the joint (the candy
wrapper); right: dual-quaternion skinning keeps the volume.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
The skeleton is three joints on the z axis (bones 0 and 1, one line cell each). "Pose"
(Skeleton Pose) turns bone 1 by 90 degrees about z; edit its Bone Rotations (bone, axis x,
y, z, angle) to bend or twist further: the weights are bound once, so posing is immediate.
The weights ("SkinningWeights", components "bone 0" and "bone 1") are bounded biharmonic
weights from Skinning Weights (Jacobson et al. 2011), computed once.
"""
from paraview.simple import (ColorBy, GetActiveViewOrCreate, Line, ProgrammableSource, Render,
                             ResetCamera, Show, Triangulate, Tube)
import paraview.simple as simple

LENGTH = 4.0
axis = Line(registrationName="Axis", Point1=[0, 0, 0], Point2=[0, 0, LENGTH], Resolution=80)
tube = Tube(registrationName="Tube", Input=axis, NumberofSides=48, Capping=1)
tube.Radius = 1.0  # after creation: the radius domain's default (from the bounds) wins otherwise
cylinder = Triangulate(registrationName="Cylinder", Input=tube)

skeleton = ProgrammableSource(registrationName="Skeleton", OutputDataSetType="vtkPolyData")
skeleton.Script = """
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
points = vtkPoints()
for z in (0.0, %g, %g):
    points.InsertNextPoint(0.0, 0.0, z)
lines = vtkCellArray()
lines.InsertNextCell(2, [0, 1])
lines.InsertNextCell(2, [1, 2])
out = self.GetPolyDataOutput()
out.SetPoints(points)
out.SetLines(lines)
""" % (LENGTH / 2, LENGTH)

# Bounded biharmonic weights of the two bones (Skinning Weights): one component per bone,
# "bone 0" and "bone 1"; the cylinder's inside is tetrahedralised with TetGen.
weights = simple.SkinningWeights(registrationName="Skinning weights", Input=cylinder,
                                 Handles=skeleton)

pose = simple.SkeletonPose(registrationName="Pose", Input=skeleton, RootJoint=0,
                           BoneRotations=[1, 0, 0, 1, 90])
lbs = simple.SkinningDeformation(registrationName="Linear blend", Input=weights,
                                 Handles=skeleton, PosedHandles=pose,
                                 WeightsArrayName="SkinningWeights", Method="Linear")
dqs = simple.SkinningDeformation(registrationName="Dual quaternion", Input=weights,
                                 Handles=skeleton, PosedHandles=pose,
                                 WeightsArrayName="SkinningWeights", Method="Dual Quaternion")

view = GetActiveViewOrCreate("RenderView")
left = Show(lbs, view)
ColorBy(left, ("POINTS", "SkinningWeights", "bone 1"))
right = Show(dqs, view)
right.Position = [3.0, 0.0, 0.0]
ColorBy(right, ("POINTS", "SkinningWeights", "bone 1"))
display_lbs, display_dqs = left, right
for display in (display_lbs, display_dqs):
    display.Opacity = 0.6  # the skeleton inside stays visible
left.SetScalarBarVisibility(view, True)
bones = Show(pose, view)
bones.LineWidth = 4.0
bones.RenderLinesAsTubes = 1
bones.DiffuseColor = bones.AmbientColor = [0.9, 0.15, 0.15]
# Side on (the cylinders stand along z): the candy wrapper and the kept volume show.
view.CameraPosition = [1.5, -16.0, 2.0]
view.CameraFocalPoint = [1.5, 0.0, 2.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
ResetCamera(view)
Render(view)
