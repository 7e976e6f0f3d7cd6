"""vtkRBFDeformation through the `deform` package under /usr/bin/python3.

The expected points come from a numpy solve, written here, of the full RBF saddle system

    [Phi  P] [w]   [d]
    [P^T  0] [a] = [0],    P = [1 x y z],   d = targets - centres,

evaluated as x + sum_j w_j phi(|x - c_j|) + [1 x] a: no code shared with the C++ core
(which eliminates the polynomial by a QR and factors a projected matrix).
"""
import numpy as np
import pytest
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData

from deform import vtkDeformationFilter, vtkRBFDeformation

KERNELS = {
    "Triharmonic": (vtkRBFDeformation.TRIHARMONIC, lambda r: r ** 3),
    "Biharmonic": (vtkRBFDeformation.BIHARMONIC, lambda r: r),
}


def cloud(x):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(x, dtype=float), deep=True))
    poly = vtkPolyData()
    poly.SetPoints(points)
    return poly


def points_of(dataset):
    if dataset.GetNumberOfPoints() == 0:
        return np.zeros((0, 3))
    return np.array(dsa.WrapDataObject(dataset).Points, dtype=float)


def numpy_rbf(centres, targets, query, phi):
    """Independent reference: dense solve of the (k + 4) x (k + 4) saddle system."""
    k = len(centres)
    P = np.hstack([np.ones((k, 1)), centres])
    r = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
    L = np.zeros((k + 4, k + 4))
    L[:k, :k] = phi(r)
    L[:k, k:] = P
    L[k:, :k] = P.T
    rhs = np.zeros((k + 4, 3))
    rhs[:k] = targets - centres
    sol = np.linalg.solve(L, rhs)
    w, a = sol[:k], sol[k:]
    rq = np.linalg.norm(query[:, None, :] - centres[None, :, :], axis=2)
    return query + phi(rq) @ w + np.hstack([np.ones((len(query), 1)), query]) @ a


def make_filter(query, rest, targets=None, kernel=vtkRBFDeformation.TRIHARMONIC):
    f = vtkRBFDeformation()
    f.SetKernel(kernel)
    f.SetInputData(0, cloud(query))
    f.SetInputData(1, cloud(rest))
    if targets is not None:
        f.SetInputData(2, cloud(targets))
    return f


def watch_errors(f):
    messages = []

    @calldata_type(VTK_STRING)
    def on_error(obj, event, text):
        messages.append(text)

    f.AddObserver(vtkCommand.ErrorEvent, on_error)
    return messages


@pytest.fixture
def data():
    rng = np.random.default_rng(7)
    rest = rng.uniform(-1, 1, (30, 3))
    targets = rest + 0.25 * rng.uniform(-1, 1, (30, 3))
    query = rng.uniform(-1.3, 1.3, (300, 3))
    return rest, targets, query


def test_is_a_deformation_filter_with_control_ports():
    f = vtkRBFDeformation()
    assert isinstance(f, vtkDeformationFilter)
    assert f.GetNumberOfControlPorts() == 2
    assert f.GetKernelAsString() == "Triharmonic"
    assert f.GetHandleIndex() == -1


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_matches_a_numpy_saddle_solve(data, name):
    rest, targets, query = data
    kernel, phi = KERNELS[name]
    f = make_filter(query, rest, targets, kernel)
    errors = watch_errors(f)
    f.Update()
    assert errors == []
    got = points_of(f.GetOutput())
    want = numpy_rbf(rest, targets, query, phi)
    assert np.abs(want - query).max() > 0.05  # it does move the points
    np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-10)
    # The other kernel is a different function: the comparison discriminates.
    other = next(p for n, (_, p) in KERNELS.items() if n != name)
    assert np.abs(numpy_rbf(rest, targets, query, other) - got).max() > 1e-4


def test_handle_moves_one_centre_and_pins_the_others(data):
    rest, _, query = data
    f = make_filter(query, rest)
    f.SetHandleIndex(4)
    f.SetHandleTarget(0.3, -0.2, 1.1)
    f.Update()
    want_targets = rest.copy()
    want_targets[4] = (0.3, -0.2, 1.1)
    np.testing.assert_allclose(points_of(f.GetOutput()),
                               numpy_rbf(rest, want_targets, query, KERNELS["Triharmonic"][1]),
                               rtol=1e-8, atol=1e-10)
    # At the centres themselves: the handle on its target, the others where they were.
    f.SetInputData(0, cloud(rest))
    f.Update()
    np.testing.assert_allclose(points_of(f.GetOutput()), want_targets, rtol=0, atol=1e-9)
    assert f.GetBindCount() == 1


def test_overrides_replace_targets_and_the_handle_comes_last(data):
    rest, targets, query = data
    f = make_filter(query, rest, targets)
    f.AddTargetOverrideRow(2.0, 0.5, 0.5, 0.5)
    f.AddTargetOverride(9, -0.7, 0.1, 0.2)
    f.SetHandleIndex(9)
    f.SetHandleTarget(0.0, 0.9, -0.9)
    f.Update()
    assert f.GetNumberOfTargetOverrides() == 2
    want_targets = targets.copy()
    want_targets[2] = (0.5, 0.5, 0.5)
    want_targets[9] = (0.0, 0.9, -0.9)
    np.testing.assert_allclose(points_of(f.GetOutput()),
                               numpy_rbf(rest, want_targets, query, KERNELS["Triharmonic"][1]),
                               rtol=1e-8, atol=1e-10)
    # Clearing the overrides and the handle gives port 2's targets back, without a new fit.
    f.ClearTargetOverrides()
    f.SetHandleIndex(-1)
    f.Update()
    np.testing.assert_allclose(points_of(f.GetOutput()),
                               numpy_rbf(rest, targets, query, KERNELS["Triharmonic"][1]),
                               rtol=1e-8, atol=1e-10)
    assert f.GetBindCount() == 1


def test_without_targets_the_output_is_the_input(data):
    rest, _, query = data
    f = make_filter(query, rest)
    f.Update()
    np.testing.assert_array_equal(points_of(f.GetOutput()), query)
    assert f.GetBindCount() == 0


@pytest.mark.parametrize("how", ["port2", "handle"])
def test_three_centres_give_one_error_and_an_empty_output(data, how):
    rest, _, query = data
    three = rest[:3]
    f = make_filter(query, three, three + 0.1 if how == "port2" else None)
    if how == "handle":
        f.SetHandleIndex(0)
        f.SetHandleTarget(1, 1, 1)
    errors = watch_errors(f)
    f.Update()
    assert len(errors) == 1
    assert "There are 3 centres" in errors[0]
    assert "at least 4" in errors[0]
    assert f.GetOutput().GetNumberOfPoints() == 0
