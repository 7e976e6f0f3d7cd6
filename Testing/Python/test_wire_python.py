"""deform.wire_deform and vtkWireDeformation under /usr/bin/python3, on a real mesh: the
armadillo (Debian's libcgal-demo) with a wire along its body axis (the centreline of its
torso, from the centroids of horizontal slices). The result is compared with an
independent numpy implementation of Singh & Fiume's formulas (closest point by scanning
every segment, the tangent rotation by Rodrigues' formula), and the helper's errors are
checked.
"""
import os
import sys

import numpy as np
import pytest
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import deform
from deform import vtkWireDeformation

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "Data"))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402


def polyline(x):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(x, dtype=float), deep=True))
    lines = vtkCellArray()
    lines.InsertNextCell(len(x), list(range(len(x))))
    poly = vtkPolyData()
    poly.SetPoints(points)
    poly.SetLines(lines)
    return poly


@pytest.fixture(scope="module")
def armadillo():
    path = cgal_mesh_vtp("armadillo")
    if path is None:
        pytest.skip("libcgal-demo is not installed")
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    mesh = vtkPolyData()
    mesh.DeepCopy(reader.GetOutput())
    return mesh


def body_axis(points, count=9):
    """The torso's centreline: centroids of thin horizontal (y) slices of the mesh."""
    y = np.linspace(-40.0, 45.0, count)
    return np.array([points[np.abs(points[:, 1] - v) < 3.0].mean(axis=0) for v in y])


def tangents(curve):
    """Unit tangents at the vertices: the mean of the adjacent segments' directions."""
    d = np.diff(curve, axis=0)
    d /= np.linalg.norm(d, axis=1)[:, None]
    t = np.vstack([d[:1], d[:-1] + d[1:], d[-1:]])
    return t / np.linalg.norm(t, axis=1)[:, None]


def rotate(v, a, b, fraction):
    """Rotate rows of v by `fraction` of the minimal rotation taking unit a to unit b."""
    axis = np.cross(a, b)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        return v
    k = axis / s
    angle = fraction * np.arctan2(s, np.dot(a, b))
    return (v * np.cos(angle) + np.cross(k, v) * np.sin(angle)
            + np.outer(v @ k, k) * (1 - np.cos(angle)))


def reference_wire(p, rest, moved, radius, scale):
    """Singh & Fiume for one polyline wire, in numpy, point by point."""
    tr, tw = tangents(rest), tangents(moved)
    out = p.copy()
    for i, x in enumerate(p):
        a, b = rest[:-1], rest[1:]
        e = b - a
        t = np.clip(np.einsum("ij,ij->i", x - a, e) / np.einsum("ij,ij->i", e, e), 0, 1)
        closest = a + t[:, None] * e
        d = np.linalg.norm(x - closest, axis=1)
        s = int(np.argmin(d))
        if d[s] >= radius:
            continue
        f = (1 - (d[s] / radius) ** 2) ** 2
        r = closest[s]
        w = moved[s] + t[s] * (moved[s + 1] - moved[s])
        ta = (1 - t[s]) * tr[s] + t[s] * tr[s + 1]
        tb = (1 - t[s]) * tw[s] + t[s] * tw[s + 1]
        offset = (1 + (scale - 1) * f) * (x - r)
        offset = rotate(offset[None, :], ta / np.linalg.norm(ta), tb / np.linalg.norm(tb), f)[0]
        out[i] = r + offset + f * (w - r)
    return out


def test_bent_body_axis_matches_numpy(armadillo):
    points = dsa.WrapDataObject(armadillo).Points
    rest = body_axis(points)
    # Bend the upper half of the axis sideways (a circular arc about the middle), and
    # shift it forward.
    moved = rest.copy()
    middle = rest[len(rest) // 2]
    for k in range(len(rest) // 2 + 1, len(rest)):
        angle = np.radians(8.0) * (k - len(rest) // 2)
        v = rest[k] - middle
        moved[k] = middle + [v[0] * np.cos(angle) - v[1] * np.sin(angle),
                             v[0] * np.sin(angle) + v[1] * np.cos(angle), v[2] + 3.0]
    radius, scale = 35.0, 1.2
    out = deform.wire_deform(armadillo, polyline(rest), polyline(moved),
                             DropoffRadius=radius, Scale=scale)
    got = dsa.WrapDataObject(out).Points
    # The numpy reference on a subsample (it scans every segment per point).
    sample = np.arange(0, len(points), 13)
    want = reference_wire(points[sample], rest, moved, radius, scale)
    moved_points = np.linalg.norm(want - points[sample], axis=1) > 1e-9
    assert moved_points.sum() > 300, "the wire must reach a good part of the torso"
    assert (~moved_points).sum() > 300, "and leave the rest of the armadillo alone"
    # The armadillo's points are float32: the output is rounded to float (1 ulp at 100 is
    # 7.6e-6), the reference is not.
    assert got.dtype == np.float32
    np.testing.assert_allclose(got[sample], want, rtol=0, atol=2 * np.spacing(np.float32(128)))
    # Unreached points are unchanged exactly; the input is untouched.
    assert np.array_equal(got[sample][~moved_points], points[sample][~moved_points])
    assert np.array_equal(dsa.WrapDataObject(armadillo).Points, points)


def test_identity_and_errors(armadillo):
    points = dsa.WrapDataObject(armadillo).Points
    rest = body_axis(points)
    out = deform.wire_deform(armadillo, polyline(rest), polyline(rest.copy()),
                             rotation="frame", DropoffRadius=30.0)
    assert np.array_equal(dsa.WrapDataObject(out).Points, points)
    with pytest.raises(ValueError, match="positive"):
        deform.wire_deform(armadillo, polyline(rest), polyline(rest), DropoffRadius=-1.0)
    with pytest.raises(ValueError, match="same lines"):
        deform.wire_deform(armadillo, polyline(rest), _reversed_cells(rest), DropoffRadius=5.0)
    with pytest.raises(ValueError, match="rotation"):
        deform.wire_deform(armadillo, polyline(rest), polyline(rest), rotation="twisty")
    with pytest.raises(ValueError, match="property"):
        deform.wire_deform(armadillo, polyline(rest), polyline(rest), Radius=3.0)
    assert vtkWireDeformation.QUARTIC == 0


def _reversed_cells(x):
    """The same points as polyline(x), connected in the opposite order."""
    poly = polyline(x)
    lines = vtkCellArray()
    lines.InsertNextCell(len(x), list(range(len(x)))[::-1])
    poly.SetLines(lines)
    return poly
