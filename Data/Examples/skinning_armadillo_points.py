"""ParaView Python state: the armadillo (from Debian's libcgal-demo) skinned to six point
handles: its extreme points along x, y and z. "Posed handles" lifts two of them (the
highest and the lowest in x) and the armadillo follows, smoothly in between.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
The handles are vertex cells (point handles "point 0" .. "point 5"). The weights
("SkinningWeights") are Shepard weights 1/d^4 normalised to sum one, made by a
Programmable Filter: bounded biharmonic weights (Skinning Weights, shape-aware where these
are not) of the full 26k-vertex armadillo take minutes; replace "Shepard weights" with
Skinning Weights(Input=armadillo, Handles=handles) to use them. Edit the Lift in the
"Posed handles" script, or move the posed handles any other way (a Transform, a
Calculator): the weights are bound once, so moving handles is immediate.
"""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, ProgrammableFilter, Render,
                             ResetCamera, Show, XMLPolyDataReader)
import paraview.simple as simple

# Data/cgal_meshes.py: a helper (not a state) that finds the CGAL demo meshes.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402

mesh_file = cgal_mesh_vtp("armadillo")
if mesh_file is None:
    raise RuntimeError("the armadillo comes from Debian's libcgal-demo package: install it")
armadillo = XMLPolyDataReader(registrationName="armadillo.vtp", FileName=[mesh_file])

handles = ProgrammableFilter(registrationName="Handles", Input=armadillo,
                             OutputDataSetType="vtkPolyData")
handles.Script = """
import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.numpy_interface import dataset_adapter as dsa
x = np.asarray(dsa.WrapDataObject(self.GetInputDataObject(0, 0)).Points)
ids = [int(np.argmax(x[:, 0])), int(np.argmin(x[:, 0])), int(np.argmax(x[:, 1])),
       int(np.argmin(x[:, 1])), int(np.argmax(x[:, 2])), int(np.argmin(x[:, 2]))]
points = vtkPoints()
points.SetDataTypeToDouble()
verts = vtkCellArray()
for i in ids:
    verts.InsertNextCell(1, [points.InsertNextPoint(*x[i])])
out = self.GetPolyDataOutput()
out.Initialize()  # not the armadillo's cells: only the handles
out.SetPoints(points)
out.SetVerts(verts)
"""

posed = ProgrammableFilter(registrationName="Posed handles", Input=handles)
posed.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.DeepCopy(inp)
x = np.array(dsa.WrapDataObject(inp).Points)
size = np.linalg.norm(x.max(axis=0) - x.min(axis=0))
LIFT = 0.15  # of the handles' size, along y
x[0, 1] += LIFT * size
x[1, 1] += LIFT * size
for i in range(len(x)):
    out.GetPoints().SetPoint(i, *x[i])
"""

weights = ProgrammableFilter(registrationName="Shepard weights", Input=[armadillo, handles])
weights.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk
mesh = self.GetInputDataObject(0, 0)
h = np.asarray(dsa.WrapDataObject(self.GetInputDataObject(0, 1)).Points)
x = np.asarray(dsa.WrapDataObject(mesh).Points)
d2 = ((x[:, None, :] - h[None, :, :]) ** 2).sum(axis=2)
w = np.zeros_like(d2)
exact = d2 < 1e-24
inv = 1.0 / np.where(exact, 1.0, d2) ** 2
w = np.where(exact.any(axis=1)[:, None], exact.astype(float), inv)
w /= w.sum(axis=1)[:, None]
array = numpy_to_vtk(np.ascontiguousarray(w), deep=1)
array.SetName("SkinningWeights")
for j in range(h.shape[0]):
    array.SetComponentName(j, "point %d" % j)
out = self.GetOutputDataObject(0)
out.ShallowCopy(mesh)
out.GetPointData().AddArray(array)
"""

skinned = simple.SkinningDeformation(registrationName="Skinned armadillo", Input=weights,
                                     Handles=handles, PosedHandles=posed,
                                     WeightsArrayName="SkinningWeights",
                                     Method="Dual Quaternion", ComputeDisplacement=1)

view = GetActiveViewOrCreate("RenderView")
display = Show(skinned, view)
ColorBy(display, ("POINTS", "Displacement", "Magnitude"))
handle_display = Show(posed, view)
handle_display.PointSize = 12.0
handle_display.RenderPointsAsSpheres = 1
Show(armadillo, view).Opacity = 0.25
ResetCamera(view)
Render(view)
