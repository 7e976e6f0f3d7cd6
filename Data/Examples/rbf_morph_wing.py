"""ParaView Python state: morph the tetrahedral mesh around a wing as the wing pitches by
10 degrees (RBF Handle Deformation as a mesh morpher), with the cell-quality guard on.

The mesh is made when the state loads, by Debian's gmsh (a NACA 0012 wing of chord 1 and
span 2 in the box [-3, 4] x [-4, 4] x [-3, 3]; about 16,000 nodes and 90,000
tetrahedra), and cached in the temporary directory (deform-examples/naca0012.vtu). Its
point array Boundary marks the wing's surface nodes 2 (handles) and the box's 1 (pinned).

Load it in the GUI with File > Load State (Python state file), or run it with pvpython;
the Deform plugin must be loaded first. The slice through the mid-span is coloured by
CellVolumeRatio (deformed over rest volume of each tetrahedron) and the text shows the
inverted-cell count. Change Handle Rotation Angle and press Apply: the smallest volume
ratio falls (0.92 at 10 degrees, 0.30 at 60); at 90 degrees the first cells invert, at 120
about a thousand, and the count, the CellInverted array and a warning say so.
"""
import os
import subprocess
import tempfile

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             PythonAnnotation, Render, Show, Slice,
                             XMLUnstructuredGridReader)
import paraview.simple as simple


def naca0012_geo(path):
    """The gmsh script: the box minus the wing, finer near the wing."""
    import math
    n = 40
    xs = [0.5 * (1 - math.cos(math.pi * i / (n - 1))) for i in range(n)]
    half = [0.6 * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x ** 2 + 0.2843 * x ** 3
                   - 0.1036 * x ** 4) for x in xs]
    lines = ['SetFactory("OpenCASCADE");']
    upper = []  # trailing edge to leading edge, over the top
    for i in reversed(range(n)):
        lines.append("Point(%d) = {%.10f, -1, %.10f};" % (len(upper) + 1, xs[i], half[i]))
        upper.append(len(upper) + 1)
    lower = [upper[-1]]  # leading edge back to the trailing edge, underneath
    for i in range(1, n - 1):
        pid = len(upper) + len(lower)
        lines.append("Point(%d) = {%.10f, -1, %.10f};" % (pid, xs[i], -half[i]))
        lower.append(pid)
    lower.append(upper[0])
    lines += [
        "Spline(1) = {%s};" % ", ".join(map(str, upper)),
        "Spline(2) = {%s};" % ", ".join(map(str, lower)),
        "Curve Loop(1) = {1, 2};", "Plane Surface(1) = {1};",
        "wing[] = Extrude {0, 2, 0} { Surface{1}; };",
        "Box(100) = {-3, -4, -3, 7, 8, 6};",
        "BooleanDifference(200) = { Volume{100}; Delete; }{ Volume{wing[1]}; Delete; };",
        "body() = Surface In BoundingBox {-0.01, -1.01, -0.07, 1.01, 1.01, 0.07};",
        "outer() = Boundary{ Volume{200}; };", "outer() -= body();",
        "Physical Surface(1) = {outer()};", "Physical Surface(2) = {body()};",
        "Physical Volume(3) = {200};",
        "Field[1] = Distance;", "Field[1].SurfacesList = {body()};",
        "Field[2] = Threshold;", "Field[2].InField = 1;", "Field[2].SizeMin = 0.03;",
        "Field[2].SizeMax = 0.6;", "Field[2].DistMin = 0.0;", "Field[2].DistMax = 2.5;",
        "Background Field = 2;", "Mesh.MeshSizeExtendFromBoundary = 0;",
        "Mesh.MeshSizeFromPoints = 0;", "Mesh.MeshSizeFromCurvature = 0;"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def wing_mesh():
    """The marked tetrahedral mesh (made once, then cached)."""
    cache = os.path.join(tempfile.gettempdir(), "deform-examples")
    mesh = os.path.join(cache, "naca0012.vtu")
    if os.path.exists(mesh):
        return mesh
    from vtkmodules.vtkCommonCore import vtkIntArray
    from vtkmodules.vtkCommonDataModel import VTK_TETRA, VTK_TRIANGLE, vtkUnstructuredGrid
    from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    os.makedirs(cache, exist_ok=True)
    geo = os.path.join(cache, "naca0012.geo")
    raw = os.path.join(cache, "naca0012.vtk")
    naca0012_geo(geo)
    subprocess.run(["gmsh", "-3", "-format", "vtk", "-o", raw, geo], check=True,
                   stdout=subprocess.DEVNULL)
    reader = vtkUnstructuredGridReader()
    reader.SetFileName(raw)
    reader.Update()
    grid = reader.GetOutput()
    # The triangles are the physical surfaces: their nodes are the boundary; the box's lie
    # on its planes, the others on the wing.
    marks = vtkIntArray()
    marks.SetName("Boundary")
    marks.SetNumberOfTuples(grid.GetNumberOfPoints())
    marks.Fill(0)
    tets = vtkUnstructuredGrid()
    tets.SetPoints(grid.GetPoints())
    tets.Allocate(grid.GetNumberOfCells())
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        ids = [cell.GetPointId(i) for i in range(cell.GetNumberOfPoints())]
        if grid.GetCellType(c) == VTK_TETRA:
            tets.InsertNextCell(VTK_TETRA, 4, ids)
        elif grid.GetCellType(c) == VTK_TRIANGLE:
            for i in ids:
                x, y, z = grid.GetPoint(i)
                on_box = (min(abs(x + 3), abs(x - 4), abs(abs(y) - 4), abs(abs(z) - 3)) < 1e-9)
                marks.SetValue(i, 1 if on_box else 2)
    tets.GetPointData().AddArray(marks)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(mesh + ".part")
    writer.SetInputData(tets)
    writer.Write()
    os.replace(mesh + ".part", mesh)  # (whole, or not at all, for concurrent loads)
    return mesh


mesh = XMLUnstructuredGridReader(registrationName="naca0012.vtu", FileName=[wing_mesh()])
# The wing pitches nose up by 10 degrees about its quarter-chord line (the span axis y).
morph = simple.RBFHandleDeformation(registrationName="Pitch the wing", Input=mesh,
                                    ConstraintArray="Boundary",
                                    HandleRotationAngle=-10.0,
                                    HandleRotationAxis=[0.0, 1.0, 0.0],
                                    HandleRotationCentre=[0.25, 0.0, 0.0],
                                    ComputeCellQuality=1)
cut = Slice(registrationName="Mid-span cells", Input=morph)
cut.SliceType = "Plane"
cut.SliceType.Origin = [0.0, 0.0, 0.0]
cut.SliceType.Normal = [0.0, 1.0, 0.0]
cut.Crinkleslice = 1
count = PythonAnnotation(registrationName="Inverted cells", Input=morph)
count.ArrayAssociation = "Field Data"
count.Expression = ('"Inverted cells: %d    smallest volume ratio: %.3f    boundary error: '
                    '%.1e" % (NumberOfInvertedCells[0], MinimumCellVolumeRatio[0], '
                    'RBFBoundaryError[0])')

view = GetActiveViewOrCreate("RenderView")
display = Show(cut, view)
display.Representation = "Surface With Edges"
display.Ambient = 1.0  # flat colours: the crinkled cells' shading would hide the ratio
display.Diffuse = 0.0
ColorBy(display, ("CELLS", "CellVolumeRatio"))
ratio = GetColorTransferFunction("CellVolumeRatio")
ratio.ApplyPreset("Cool to Warm", True)
ratio.RescaleTransferFunction(0.9, 1.1)
display.SetScalarBarVisibility(view, True)
bar = simple.GetScalarBar(ratio, view)
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]  # (on the light cells)
text = Show(count, view)
text.FontSize = 14
text.Color = [0.0, 0.0, 0.0]
text.WindowLocation = "Upper Center"
# Looking along the span at the wing's section and the cells around it (after a first
# render, which would reset the camera).
Render(view)
view.CameraPosition = [0.4, -6.0, 0.0]
view.CameraFocalPoint = [0.4, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 1.0
Render(view)
