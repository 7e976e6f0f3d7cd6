"""The lattice filters under /usr/bin/python3: vtkLatticeBuilder's lattice around its input,
vtkLatticeDeformation's identity and reproduction of an affine map for every basis, and
vtkLatticeDirectManipulation moving picked points onto their targets (checked by deforming
the shape with its lattice), each against numpy computed here.
"""
import numpy as np
import pytest
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.util.misc import calldata_type
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkPoints
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkStructuredGrid
from vtkmodules.vtkFiltersSources import vtkSphereSource

import deform

# A map that is affine but neither a rotation nor a scaling: a shear, a stretch, a shift.
A = np.array([[1.2, 0.3, 0.0], [-0.1, 0.9, 0.2], [0.05, 0.0, 1.1]])
b = np.array([0.3, -0.2, 0.1])


def sphere():
    s = vtkSphereSource()
    s.SetThetaResolution(32)
    s.SetPhiResolution(24)
    s.SetCenter(0.2, -0.1, 0.3)
    s.SetOutputPointsPrecision(vtkAlgorithm.DOUBLE_PRECISION)  # the comparisons are in doubles
    s.Update()
    return s


def cloud(points):
    p = vtkPoints()
    p.SetDataTypeToDouble()  # the comparisons are in doubles
    cells = vtkCellArray()
    for i, x in enumerate(points):
        p.InsertNextPoint(*x)
        cells.InsertNextCell(1, [i])
    out = vtkPolyData()
    out.SetPoints(p)
    out.SetVerts(cells)
    return out


def points_of(data):
    return np.array(dsa.WrapDataObject(data).Points)


def moved_lattice(lattice, f):
    moved = vtkStructuredGrid()
    moved.DeepCopy(lattice)
    moved.GetPoints().SetData(numpy_to_vtk(np.ascontiguousarray(f(points_of(lattice))), deep=1))
    return moved


def build(source, resolution=(4, 3, 5)):
    builder = deform.vtkLatticeBuilder()
    builder.SetInputConnection(source.GetOutputPort())
    builder.SetResolution(*resolution)
    builder.Update()
    return builder


def test_builder_encloses_its_input_with_the_resolution_asked():
    src = sphere()
    builder = build(src)
    lattice = builder.GetOutput()
    dims = [0, 0, 0]
    lattice.GetDimensions(dims)
    assert dims == [4, 3, 5]
    assert lattice.GetNumberOfPoints() == 4 * 3 * 5
    lo, hi = np.array(lattice.GetBounds()).reshape(3, 2).T
    plo, phi = np.array(src.GetOutput().GetBounds()).reshape(3, 2).T
    extent = phi - plo
    # Each side moved out by Padding (5%) of the extent.
    np.testing.assert_allclose(lo, plo - builder.GetPadding() * extent, atol=1e-12)
    np.testing.assert_allclose(hi, phi + builder.GetPadding() * extent, atol=1e-12)


@pytest.mark.parametrize("basis", ["Bernstein", "BSpline", "Trilinear"])
def test_rest_lattice_is_the_identity_and_affine_maps_are_reproduced(basis):
    src = sphere()
    lattice = build(src).GetOutput()
    rest = points_of(src.GetOutput())
    f = deform.vtkLatticeDeformation()
    getattr(f, "SetBasisTo" + basis)()
    f.SetInputConnection(0, src.GetOutputPort())
    f.SetInputData(1, lattice)
    f.SetInputData(2, lattice)
    f.Update()
    out = points_of(f.GetOutput())
    assert out.shape == rest.shape
    assert np.abs(out - rest).max() <= 1e-12

    f.SetInputData(2, moved_lattice(lattice, lambda p: p @ A.T + b))
    f.Update()
    out = points_of(f.GetOutput())
    assert out.shape == rest.shape
    assert np.abs(out - (rest @ A.T + b)).max() < 1e-9


def test_direct_manipulation_moves_picked_points_onto_their_targets():
    src = sphere()
    lattice = build(src, (4, 4, 4)).GetOutput()
    rest = points_of(src.GetOutput())
    picked = [0, 100, 400, len(rest) - 1]
    constraints = rest[picked]
    targets = constraints + np.array([[0.1, 0.0, 0.0], [0.0, -0.1, 0.05],
                                      [0.0, 0.0, 0.12], [-0.05, 0.05, 0.0]])
    ldm = deform.vtkLatticeDirectManipulation()
    ldm.SetInputData(0, lattice)
    ldm.SetInputData(1, cloud(constraints))
    ldm.SetInputData(2, cloud(targets))
    ldm.Update()
    moved = ldm.GetOutput()
    assert moved.GetNumberOfPoints() == lattice.GetNumberOfPoints()
    residual = moved.GetFieldData().GetArray("ConstraintMaxResidual").GetValue(0)
    assert residual < 1e-9
    # The shape deformed by that lattice puts the picked points on their targets (and so
    # really moves).
    f = deform.vtkLatticeDeformation()
    f.SetInputConnection(0, src.GetOutputPort())
    f.SetInputData(1, lattice)
    f.SetInputData(2, moved)
    f.Update()
    out = points_of(f.GetOutput())
    assert out.shape == rest.shape
    assert np.abs(out[picked] - targets).max() < 1e-9
    assert np.linalg.norm(out - rest, axis=1).max() > 0.01


def test_mismatched_constraints_and_targets_give_an_empty_output():
    src = sphere()
    lattice = build(src).GetOutput()
    rest = points_of(src.GetOutput())
    ldm = deform.vtkLatticeDirectManipulation()
    errors = []
    ldm.AddObserver(vtkCommand.ErrorEvent, calldata_type(VTK_STRING)(lambda o, e, text: errors.append(text)))
    ldm.SetInputData(0, lattice)
    ldm.SetInputData(1, cloud(rest[:3]))
    ldm.SetInputData(2, cloud(rest[:2]))
    ldm.Update()
    assert ldm.GetOutput().GetNumberOfPoints() == 0
    assert len(errors) == 1 and "does not match target count" in errors[0]
