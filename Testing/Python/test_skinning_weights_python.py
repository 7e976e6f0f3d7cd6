"""vtkSkinningWeights under /usr/bin/python3, on a tetrahedral grid (its own cells are the
domain, so no TetGen is needed): for every method, one weight per handle and point, weights
that sum to one, the Lagrange property at the handles, and (bounded biharmonic) weights in
[0, 1]; then the weights drive vtkSkinningDeformation, which must reproduce a translation
given to every handle.
"""
import numpy as np
import pytest
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.util.misc import calldata_type
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter

import deform

HANDLES = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1.0, 1.0]])


def tet_grid(n=7):
    image = vtkImageData()
    image.SetDimensions(n, n, n)
    image.SetSpacing(1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1))
    tets = vtkDataSetTriangleFilter()
    tets.SetInputData(image)
    grid = vtkAppendFilter()  # an unstructured grid, as a user's mesh would be
    grid.SetInputConnection(tets.GetOutputPort())
    grid.Update()
    out = grid.GetOutput()
    # Double points: the comparisons are in doubles.
    x = np.array(dsa.WrapDataObject(out).Points, dtype=np.float64)
    out.GetPoints().SetData(numpy_to_vtk(np.ascontiguousarray(x), deep=1))
    return out


def point_handles(points):
    p = vtkPoints()
    p.SetDataTypeToDouble()  # the comparisons are in doubles
    cells = vtkCellArray()
    for i, x in enumerate(points):
        p.InsertNextPoint(*x)
        cells.InsertNextCell(1, [i])
    handles = vtkPolyData()
    handles.SetPoints(p)
    handles.SetVerts(cells)
    return handles


@pytest.mark.parametrize("method", [0, 1, 2])  # bounded biharmonic, biharmonic, harmonic
def test_weights_are_a_partition_of_unity_with_the_lagrange_property(method):
    grid = tet_grid()
    f = deform.vtkSkinningWeights()
    f.SetInputData(0, grid)
    f.SetInputData(1, point_handles(HANDLES))
    f.SetMethod(method)
    f.Update()
    out = f.GetOutput()
    assert out.GetNumberOfPoints() == grid.GetNumberOfPoints()
    w = np.array(dsa.WrapDataObject(out).PointData["SkinningWeights"])
    assert w.shape == (grid.GetNumberOfPoints(), len(HANDLES))
    assert np.abs(w.sum(axis=1) - 1.0).max() < 1e-9
    x = np.array(dsa.WrapDataObject(grid).Points)
    for j, h in enumerate(HANDLES):
        at = np.argmin(np.linalg.norm(x - h, axis=1))
        expected = np.zeros(len(HANDLES))
        expected[j] = 1.0
        assert np.abs(w[at] - expected).max() < 1e-9
    if method == 0:
        assert w.min() >= -1e-12 and w.max() <= 1 + 1e-12
    # The grid's own arrays and points are untouched.
    assert np.array_equal(np.array(dsa.WrapDataObject(out).Points), x)


def test_the_weights_drive_skinning_deformation():
    grid = tet_grid()
    weights = deform.vtkSkinningWeights()
    weights.SetInputData(0, grid)
    weights.SetInputData(1, point_handles(HANDLES))
    shift = np.array([0.1, -0.2, 0.3])
    skin = deform.vtkSkinningDeformation()
    skin.SetInputConnection(0, weights.GetOutputPort())
    skin.SetInputData(1, point_handles(HANDLES))
    skin.SetInputData(2, point_handles(HANDLES + shift))
    skin.Update()
    out = np.array(dsa.WrapDataObject(skin.GetOutput()).Points)
    x = np.array(dsa.WrapDataObject(grid).Points)
    assert out.shape == x.shape
    assert np.abs(out - (x + shift)).max() < 1e-9


def test_a_handle_outside_the_grid_is_an_error():
    grid = tet_grid()
    f = deform.vtkSkinningWeights()
    errors = []
    f.AddObserver(vtkCommand.ErrorEvent, calldata_type(VTK_STRING)(lambda o, e, text: errors.append(text)))
    f.SetInputData(0, grid)
    f.SetInputData(1, point_handles(np.vstack((HANDLES, [[5.0, 5.0, 5.0]]))))
    f.Update()
    assert f.GetOutput().GetNumberOfPoints() == 0
    assert len(errors) == 1 and "Handle 3" in errors[0] and "outside the domain" in errors[0]
