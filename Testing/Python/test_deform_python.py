"""The `deform` Python package under /usr/bin/python3 (ParaView's vtkmodules, no pvpython).

The expected points come from numpy implementations of Barr's formulas written here,
independently of the C++ core.
"""
import math
import os

import numpy as np
import pytest
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.misc import calldata_type
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkMultiBlockDataSet, vtkStructuredGrid
from vtkmodules.vtkFiltersSources import vtkSphereSource

from deform import vtkDeformationFilter, vtkGlobalDeformation


def sphere(resolution=24):
    source = vtkSphereSource()
    source.SetThetaResolution(resolution)
    source.SetPhiResolution(resolution)
    source.SetCenter(0.2, -0.1, 0.3)
    source.Update()
    return source


def points_of(dataset):
    return np.array(dsa.WrapDataObject(dataset).Points, dtype=float)


def twist_reference(x, rate_degrees):
    theta = np.radians(rate_degrees) * x[:, 2]
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack((c * x[:, 0] - s * x[:, 1], s * x[:, 0] + c * x[:, 1], x[:, 2]))


def bend_reference(x, rate_degrees, lo=-np.inf, hi=np.inf):
    """Barr's bend of the z axis toward +x about the origin (y unchanged)."""
    k = np.radians(rate_degrees)
    t, u = x[:, 2], x[:, 0]
    tc = np.clip(t, lo, hi)
    theta = k * tc
    c, s = np.cos(theta), np.sin(theta)
    along = -s * (u - 1 / k) + c * (t - tc)
    across = c * (u - 1 / k) + 1 / k + s * (t - tc)
    return np.column_stack((across, x[:, 1], along))


def test_package_exposes_the_filters():
    assert issubclass(vtkGlobalDeformation, vtkDeformationFilter)
    f = vtkGlobalDeformation()
    assert f.GetModeAsString() == "Twist"
    assert f.GetNumberOfControlPorts() == 0


def test_twist_pipeline_matches_numpy():
    src = sphere()
    f = vtkGlobalDeformation()
    f.SetInputConnection(src.GetOutputPort())
    f.SetModeToTwist()
    f.SetRate(70.0)
    f.Update()
    got = points_of(f.GetOutput())
    want = twist_reference(points_of(src.GetOutput()), 70.0)
    np.testing.assert_allclose(got, want, atol=1e-6)


@pytest.mark.parametrize("limits", [None, (-0.3, 0.4)])
def test_bend_pipeline_matches_numpy(limits):
    src = sphere()
    f = vtkGlobalDeformation()
    f.SetInputConnection(src.GetOutputPort())
    f.SetModeToBend()
    f.SetAxis(0, 0, 1)
    f.SetBendDirection(1, 0, 0.5)  # the axial part is ignored
    f.SetRate(60.0)
    if limits:
        f.LimitRangeOn()
        f.SetRange(*limits)
    f.Update()
    got = points_of(f.GetOutput())
    want = bend_reference(points_of(src.GetOutput()), 60.0, *(limits or (-np.inf, np.inf)))
    np.testing.assert_allclose(got, want, atol=1e-6)


def test_image_data_becomes_a_structured_grid():
    image = vtkImageData()
    image.SetDimensions(4, 5, 6)
    image.SetSpacing(0.1, 0.2, 0.3)
    f = vtkGlobalDeformation()
    f.SetInputData(image)
    f.SetRate(45.0)
    f.Update()
    out = f.GetOutput()
    assert isinstance(out, vtkStructuredGrid)
    assert out.GetDimensions() == (4, 5, 6)
    before = np.array([image.GetPoint(i) for i in range(image.GetNumberOfPoints())])
    np.testing.assert_allclose(points_of(out), twist_reference(before, 45.0), atol=1e-12)


def test_invalid_parameters_give_one_error_and_an_empty_output():
    messages = []

    @calldata_type(VTK_STRING)
    def on_error(obj, event, text):
        messages.append(text)

    f = vtkGlobalDeformation()
    f.AddObserver(vtkCommand.ErrorEvent, on_error)
    src = sphere()
    f.SetInputConnection(src.GetOutputPort())
    f.SetAxis(0, 0, 0)
    f.Update()
    assert len(messages) == 1
    assert "axis" in messages[0].lower()
    assert f.GetOutput().GetNumberOfPoints() == 0


def test_uses_every_core_and_leaves_the_backend_alone():
    if os.environ.get("VTK_SMP_BACKEND_IN_USE") or vtkSMPTools.GetBackend() != "Sequential":
        pytest.skip("needs VTK's Sequential default and no VTK_SMP_BACKEND_IN_USE")
    inside = []
    f = vtkGlobalDeformation()

    def during(obj, event):
        # The pipeline's own 0 and 1 are sent outside RequestData.
        if 0.0 < obj.GetProgress() < 1.0:
            inside.append((vtkSMPTools.GetBackend(), vtkSMPTools.GetEstimatedNumberOfThreads()))

    f.AddObserver(vtkCommand.ProgressEvent, during)
    src = sphere(200)
    f.SetInputConnection(src.GetOutputPort())
    f.SetRate(30.0)
    f.Update()
    assert f.GetOutput().GetNumberOfPoints() == src.GetOutput().GetNumberOfPoints()
    assert inside, "no progress event was seen"
    assert all(b == "STDThread" for b, _ in inside)
    if (os.cpu_count() or 1) > 1 and not os.environ.get("VTK_SMP_MAX_THREADS"):
        assert all(t > 1 for _, t in inside)
    assert vtkSMPTools.GetBackend() == "Sequential"


def test_multiblock_input_deforms_each_block():
    src = sphere()
    image = vtkImageData()
    image.SetDimensions(3, 3, 3)
    blocks = vtkMultiBlockDataSet()
    blocks.SetBlock(0, src.GetOutput())
    blocks.SetBlock(1, image)
    f = vtkGlobalDeformation()
    f.SetInputData(blocks)
    f.SetRate(30.0)
    f.Update()
    out = f.GetOutputDataObject(0)
    assert isinstance(out, vtkMultiBlockDataSet)
    np.testing.assert_allclose(points_of(out.GetBlock(0)),
                               twist_reference(points_of(src.GetOutput()), 30.0), atol=1e-6)
    assert isinstance(out.GetBlock(1), vtkStructuredGrid)
    before = np.array([image.GetPoint(i) for i in range(image.GetNumberOfPoints())])
    np.testing.assert_allclose(points_of(out.GetBlock(1)), twist_reference(before, 30.0), atol=1e-12)


def test_explicit_structured_grid_keeps_its_type_and_cells():
    from vtkmodules.vtkFiltersCore import vtkImageDataToExplicitStructuredGrid
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

    source = vtkRTAnalyticSource()
    source.SetWholeExtent(-2, 2, -2, 2, -2, 2)
    explicit = vtkImageDataToExplicitStructuredGrid()
    explicit.SetInputConnection(source.GetOutputPort())
    explicit.Update()
    grid = explicit.GetOutput()
    f = vtkGlobalDeformation()
    f.SetInputData(grid)
    f.SetRate(20.0)
    f.Update()
    out = f.GetOutput()
    assert out.GetClassName() == "vtkExplicitStructuredGrid"
    assert out.GetNumberOfCells() == grid.GetNumberOfCells() > 0
    np.testing.assert_allclose(points_of(out), twist_reference(points_of(grid), 20.0), atol=1e-5)
    assert out.GetPointData().GetArray("RTData") is not None


def test_a_lattice_read_back_from_a_file_deforms_image_data_silently(tmp_path):
    """A lattice saved as .vts and read back (the reader answers extent requests) deforms
    image data of another extent with no pipeline messages, like the in-memory lattice."""
    from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
    from vtkmodules.vtkIOXML import vtkXMLStructuredGridReader, vtkXMLStructuredGridWriter

    from deform import vtkLatticeBuilder, vtkLatticeDeformation

    log = vtkStringOutputWindow()
    previous = vtkOutputWindow.GetInstance()
    vtkOutputWindow.SetInstance(log)
    try:
        image = vtkRTAnalyticSource()
        image.SetWholeExtent(-5, 5, -5, 5, -5, 5)
        rest = vtkLatticeBuilder()
        rest.SetInputConnection(image.GetOutputPort())
        rest.SetResolution(4, 3, 5)
        moved = vtkLatticeBuilder()
        moved.SetInputConnection(image.GetOutputPort())
        moved.SetResolution(4, 3, 5)
        moved.SetPadding(0.3)
        writer = vtkXMLStructuredGridWriter()
        writer.SetInputConnection(rest.GetOutputPort())
        writer.SetFileName(str(tmp_path / "lattice.vts"))
        writer.Write()
        reader = vtkXMLStructuredGridReader()
        reader.SetFileName(str(tmp_path / "lattice.vts"))

        def deformed(lattice_port):
            f = vtkLatticeDeformation()
            f.SetInputConnection(0, image.GetOutputPort())
            f.SetInputConnection(1, lattice_port)
            f.SetInputConnection(2, moved.GetOutputPort())
            f.Update()
            return points_of(f.GetOutput())

        from_file = deformed(reader.GetOutputPort())
        in_memory = deformed(rest.GetOutputPort())
    finally:
        vtkOutputWindow.SetInstance(previous)
    assert log.GetOutput() == ""
    assert from_file.shape == (11 ** 3, 3)
    assert np.abs(from_file - in_memory).max() == 0.0
    image.Update()
    grid = image.GetOutput()
    original = np.array([grid.GetPoint(i) for i in range(grid.GetNumberOfPoints())])
    assert np.abs(from_file - original).max() > 0.01  # it did deform
