"""deform.cage_deform, the one-call helper, under /usr/bin/python3: it matches the raw
vtkCageDeformation class, reproduces affine maps (mean value, harmonic) and similarities
(Green) of the cage computed here with numpy, and turns filter errors into ValueError.
"""
import numpy as np
import pytest
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkCleanPolyData, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkCubeSource

import deform
from deform import vtkCageDeformation

COORDINATES = ["mean_value", "green"] + (
    ["harmonic"] if vtkCageDeformation.HasHarmonicCoordinates() else [])


def cube_cage():
    cube = vtkCubeSource()
    cube.SetBounds(-1, 1, -1, 1, -1, 1)
    tri = vtkTriangleFilter()
    tri.SetInputConnection(cube.GetOutputPort())
    clean = vtkCleanPolyData()
    clean.SetInputConnection(tri.GetOutputPort())
    clean.Update()
    cage = vtkPolyData()
    cage.DeepCopy(clean.GetOutput())
    return cage


def cloud(x):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(x, dtype=float), deep=True))
    poly = vtkPolyData()
    poly.SetPoints(points)
    return poly


def points_of(dataset):
    return np.array(dsa.WrapDataObject(dataset).Points, dtype=float)


def moved(cage, f):
    out = vtkPolyData()
    out.DeepCopy(cage)
    out.GetPoints().SetData(numpy_to_vtk(np.ascontiguousarray(f(points_of(cage))), deep=True))
    return out


@pytest.fixture
def inside_points():
    rng = np.random.default_rng(7)
    return rng.uniform(-0.9, 0.9, size=(300, 3))


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


@pytest.mark.parametrize("coordinates", COORDINATES)
def test_similarity_of_the_cage_moves_the_points_by_it(coordinates, inside_points):
    cage = cube_cage()
    R = 1.3 * rotation([1, 2, 3], 0.6)
    t = np.array([0.5, -1.0, 2.0])
    target = moved(cage, lambda p: p @ R.T + t)
    result = deform.cage_deform(cloud(inside_points), cage, target, coordinates=coordinates,
                                DoublePrecisionCoordinates=True)
    assert np.abs(points_of(result) - (inside_points @ R.T + t)).max() < 1e-8


@pytest.mark.parametrize("coordinates", [c for c in COORDINATES if c != "green"])
def test_affine_map_of_the_cage_is_reproduced(coordinates, inside_points):
    cage = cube_cage()
    A = np.array([[1.3, 0.2, -0.1], [0.0, 0.7, 0.4], [0.3, -0.2, 1.1]])
    t = np.array([0.1, 0.2, -0.3])
    target = moved(cage, lambda p: p @ A.T + t)
    result = deform.cage_deform(cloud(inside_points), cage, target, coordinates=coordinates)
    # float coordinates: the error is relative to the cage's displacement (about 1)
    assert np.abs(points_of(result) - (inside_points @ A.T + t)).max() < 1e-5


def test_helper_matches_the_raw_class(inside_points):
    cage = cube_cage()
    rng = np.random.default_rng(1)
    target = moved(cage, lambda p: p + rng.uniform(-0.3, 0.3, p.shape))
    data = cloud(inside_points)
    f = vtkCageDeformation()
    f.SetInputData(0, data)
    f.SetInputData(1, cage)
    f.SetInputData(2, target)
    f.SetCoordinatesToGreen()
    f.Update()
    helper = deform.cage_deform(data, cage, target, coordinates="green")
    assert np.array_equal(points_of(helper), points_of(f.GetOutputDataObject(0)))
    assert np.array_equal(points_of(data), inside_points), "the input is not modified"
    assert np.abs(points_of(helper) - inside_points).max() > 0.01, "the points moved"


def test_errors_become_value_errors(inside_points):
    cage = cube_cage()
    open_cage = vtkPolyData()
    open_cage.DeepCopy(cage)
    open_cage.GetPolys().Initialize()
    cells = cage.GetPolys()
    from vtkmodules.vtkCommonCore import vtkIdList
    ids = vtkIdList()
    for c in range(cells.GetNumberOfCells() - 1):
        cells.GetCellAtId(c, ids)
        open_cage.GetPolys().InsertNextCell(ids)
    with pytest.raises(ValueError, match="closed"):
        deform.cage_deform(cloud(inside_points), open_cage, open_cage)
    with pytest.raises(ValueError, match="coordinates"):
        deform.cage_deform(cloud(inside_points), cage, cage, coordinates="bezier")
    with pytest.raises(ValueError, match="property"):
        deform.cage_deform(cloud(inside_points), cage, cage, NoSuchThing=1)


def test_diagnostics_through_the_helper(inside_points):
    cage = cube_cage()
    outside = np.array([[2.0, 0.0, 0.0], [0.0, -3.0, 1.0]])
    data = cloud(np.vstack([inside_points, outside]))
    result = dsa.WrapDataObject(deform.cage_deform(data, cage, cage, ComputeDiagnostics=True))
    inside = np.asarray(result.PointData["InsideCage"])
    assert len(inside) == data.GetNumberOfPoints() > 2
    assert inside[:-2].all() and not inside[-2:].any()
    assert np.abs(np.asarray(result.PointData["CageWeightSum"]) - 1).max() < 1e-5
    # the cube is convex: mean value coordinates are non-negative inside it
    assert np.asarray(result.PointData["CageMinimumWeight"])[:-2].min() > -1e-6


@pytest.mark.skipif(not deform.vtkCageBuilder.HasCGAL(), reason="Deform built without CGAL")
def test_build_cage_then_deform(inside_points):
    # No cage? Build one: around a point cloud, then the identity and a translation.
    rng = np.random.default_rng(4)
    d = rng.normal(size=(800, 3))
    points = d / np.linalg.norm(d, axis=1)[:, None] * np.array([1.0, 0.7, 0.5])
    data = cloud(points)
    cage = deform.build_cage(data, TargetNumberOfVertices=80, Alpha=0.03, Offset=0.04)
    fd = cage.GetFieldData()
    assert fd.GetArray("CageIsValid").GetValue(0) == 1
    assert fd.GetArray("CageMinimumClearance").GetValue(0) > 0
    assert cage.GetNumberOfPoints() == fd.GetArray("CageNumberOfVertices").GetValue(0)
    same = dsa.WrapDataObject(deform.cage_deform(data, cage, cage))
    assert np.abs(np.asarray(same.Points) - points).max() == 0
    moved = vtkPolyData()
    moved.DeepCopy(cage)
    shifted = dsa.numpy_support.vtk_to_numpy(moved.GetPoints().GetData()) + [0.5, 0.0, -0.25]
    moved.GetPoints().SetData(numpy_to_vtk(shifted, deep=True))
    out = dsa.WrapDataObject(deform.cage_deform(data, cage, moved))
    assert np.abs(np.asarray(out.Points) - points - [0.5, 0.0, -0.25]).max() < 1e-5
    with pytest.raises(ValueError, match="empty"):
        deform.build_cage(vtkPolyData())
    with pytest.raises(ValueError, match="property"):
        deform.build_cage(data, NoSuchThing=1)
