"""The Deform demo: deforms bundled and Debian-packaged data with every Deform filter and
writes the results (.vtu/.vtp) and PNG renderings.

Run through Utilities/demo.sh, or directly:
    xvfb-run -a pvbatch Utilities/demo.py PLUGIN OUTPUT_DIR
"""
import os
import sys

from paraview.simple import (Box, Calculator, Clean, ColorBy, GetActiveViewOrCreate, LoadPlugin, Render,
                             ResetCamera, SaveData, SaveScreenshot, Show, SplineSource, Transform,
                             Triangulate, XMLPolyDataReader, XMLUnstructuredGridReader)

plugin, out_dir = sys.argv[1], sys.argv[2]
repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.makedirs(out_dir, exist_ok=True)
LoadPlugin(plugin, ns=globals())


sys.path.insert(0, os.path.join(repo, "Data"))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402


def armadillo_vtp():
    """The armadillo from Debian's libcgal-demo, converted from OFF to .vtp."""
    target = cgal_mesh_vtp("armadillo", out_dir)
    if target is None:
        print("skipping the armadillo: install libcgal-demo")
    return target


view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 600]
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass


def render(sources, name, colour_by=None, camera=None):
    for s in view.Representations:
        s.Visibility = 0
    for s in sources:
        display = Show(s, view)
        if colour_by:
            ColorBy(display, colour_by)
    if camera:
        camera(view)
    else:
        view.CameraPosition = [0, -40, 0]
        view.CameraFocalPoint = [0, 0, 0]
        view.CameraViewUp = [0, 0, 1]
    ResetCamera(view)
    Render(view)
    path = os.path.join(out_dir, name + ".png")
    SaveScreenshot(path, view, ImageResolution=[900, 600])
    print("wrote", path)


# 1. Barr's twist, bend and taper of an FE-like beam (Data/beam.vtu).
beam = XMLUnstructuredGridReader(FileName=[os.path.join(repo, "Data", "beam.vtu")])
barr = {
    "twist": TwistBendTaper(Input=beam, Mode="Twist", Rate=18.0, Origin=[0, 0, 0],  # noqa: F821
                            Axis=[0, 0, 1], ComputeJacobianDeterminant=1),
    "bend": TwistBendTaper(Input=beam, Mode="Bend", Rate=12.0, Origin=[0, 0, -5],  # noqa: F821
                           Axis=[0, 0, 1], BendDirection=[1, 0, 0]),
    "taper": TwistBendTaper(Input=beam, Mode="Taper", Rate=0.15, Origin=[0, 0, -5],  # noqa: F821
                            Axis=[0, 0, 1]),
}
placed = []
for offset, (mode, f) in zip((-8.0, -4.0, 7.0), barr.items()):
    path = os.path.join(out_dir, "beam_%s.vtu" % mode)
    SaveData(path, proxy=f)
    print("wrote", path)
    render([f], "beam_%s" % mode, colour_by=("POINTS", "Temperature"))
    moved = Transform(Input=f)
    moved.Transform.Translate = [offset, 0, 0]
    placed.append(moved)
render(placed, "beams", colour_by=("POINTS", "Temperature"))

# 2. RBF handle deformation: the beam's bottom end pinned, its top end dragged sideways.
regions = Calculator(Input=beam, ResultArrayName="Region", ResultArrayType="Int",
                     Function="(coordsZ < -4) + 2 * (coordsZ > 4)")
dragged = RBFHandleDeformation(Input=regions, ConstraintArray="Region",  # noqa: F821
                               HandleTranslation=[3.0, 0.0, -1.0])
SaveData(os.path.join(out_dir, "beam_rbf.vtu"), proxy=dragged)
print("wrote", os.path.join(out_dir, "beam_rbf.vtu"))
render([dragged], "beam_rbf", colour_by=("POINTS", "Region"))

# 3. The armadillo, twisted about its vertical axis and bent forward.
armadillo_file = armadillo_vtp()
if armadillo_file:
    armadillo = XMLPolyDataReader(FileName=[armadillo_file])
    armadillo.UpdatePipeline()
    b = armadillo.GetDataInformation().GetBounds()
    centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    height = b[3] - b[2]
    twisted = TwistBendTaper(Input=armadillo, Mode="Twist", Rate=180.0 / height,  # noqa: F821
                             Origin=centre, Axis=[0, 1, 0])
    bent = TwistBendTaper(Input=armadillo, Mode="Bend", Rate=70.0 / height,  # noqa: F821
                          Origin=[centre[0], b[2], centre[2]], Axis=[0, 1, 0],
                          BendDirection=[0, 0, 1])
    # Pin the feet, pull the top of the body forward (RBF, at most 500 centres).
    marks = Calculator(Input=armadillo, ResultArrayName="Region", ResultArrayType="Int",
                       Function="(coordsY < %g) + 2 * (coordsY > %g)"
                       % (b[2] + 0.12 * height, b[3] - 0.2 * height))
    pulled = RBFHandleDeformation(Input=marks, ConstraintArray="Region",  # noqa: F821
                                  MaximumNumberOfCentres=500,
                                  HandleTranslation=[0, -0.05 * height, 0.3 * height])
    # A box cage 10% larger than the armadillo; one top corner pulled up and out.
    pad = 0.1
    box = Box(XLength=(b[1] - b[0]) * (1 + pad), YLength=(b[3] - b[2]) * (1 + pad),
              ZLength=(b[5] - b[4]) * (1 + pad), Center=centre)
    cage = Clean(Input=Triangulate(Input=box))
    moved_cage = Calculator(Input=cage, CoordinateResults=1, ResultArrayName="moved",
                            Function="coords + (coordsY > %g) * (coordsX > %g) * (coordsZ > %g)"
                            " * (%g * iHat + %g * jHat)"
                            % (centre[1], centre[0], centre[2], 0.4 * height, 0.3 * height))
    caged = CageDeformation(Input=armadillo, Cage=cage, DeformedCage=moved_cage)  # noqa: F821
    # The same edit with Green coordinates (shape-preserving) and harmonic coordinates.
    green = CageDeformation(Input=armadillo, Cage=cage, DeformedCage=moved_cage,  # noqa: F821
                            Coordinates="Green")
    harmonic = CageDeformation(Input=armadillo, Cage=cage, DeformedCage=moved_cage,  # noqa: F821
                               Coordinates="Harmonic")
    # A wire up the body axis whose upper half swings sideways (a spline; Wire Deformation).
    handles = [[centre[0], b[2] + k * height, centre[2] + 0.1 * height] for k in (0.1, 0.4, 0.7)]
    axis = SplineSource()
    axis.ParametricFunction.Points = [c for h in handles for c in h]
    axis.Resolution = 60
    swung = SplineSource()
    swung.ParametricFunction.Points = [c for h in (handles[0], [handles[1][0] + 0.1 * height]
                                                   + handles[1][1:], [handles[2][0] + 0.3 * height]
                                                   + handles[2][1:]) for c in h]
    swung.Resolution = 60
    wired = WireDeformation(Input=armadillo, ReferenceCurves=axis,  # noqa: F821
                            DeformedWires=swung, DropoffRadius=0.35 * height)
    for name, f in (("armadillo_twist", twisted), ("armadillo_bend", bent),
                    ("armadillo_rbf", pulled), ("armadillo_cage", caged),
                    ("armadillo_cage_green", green), ("armadillo_cage_harmonic", harmonic),
                    ("armadillo_wire", wired)):
        path = os.path.join(out_dir, name + ".vtp")
        SaveData(path, proxy=f)
        print("wrote", path)

        def front(v):
            v.CameraPosition = [centre[0], centre[1], centre[2] + 5 * height]
            v.CameraFocalPoint = centre
            v.CameraViewUp = [0, 1, 0]

        def side(v):
            v.CameraPosition = [centre[0] + 5 * height, centre[1], centre[2]]
            v.CameraFocalPoint = centre
            v.CameraViewUp = [0, 1, 0]

        render([f], name, camera=front if any(k in name for k in ("twist", "cage", "wire")) else side,
               colour_by=("POINTS", "Region") if name.endswith("rbf") else None)
print("demo done: results in", out_dir)
