"""ParaView Python state: deform the armadillo (from Debian's libcgal-demo) with a coarse
cage that ParaView's Transform filter moves.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
The cage is a sphere of 130 vertices around the armadillo; "Moved Cage" is that sphere
through a Transform (rotation and scale). Edit the Transform's properties, or switch Cage
Deformation's Coordinates between Mean Value, Green and Harmonic, and press Apply: the
coordinates are bound once, so moving the cage again is immediate. Any edit of the cage's
points works the same way (for example a Calculator, or the Transform's interactive widget).
"""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, ResetCamera, Show,
                             Sphere, Transform, XMLPolyDataReader)
import paraview.simple as simple

# Data/cgal_meshes.py: a helper (not a state) that finds the CGAL demo meshes.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402

mesh_file = cgal_mesh_vtp("armadillo")
if mesh_file is None:
    raise RuntimeError("the armadillo comes from Debian's libcgal-demo package: install it")
armadillo = XMLPolyDataReader(registrationName="armadillo.vtp", FileName=[mesh_file])
armadillo.UpdatePipeline()
b = armadillo.GetDataInformation().GetBounds()
centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
half_diagonal = 0.5 * sum((b[2 * i + 1] - b[2 * i]) ** 2 for i in range(3)) ** 0.5

cage = Sphere(registrationName="Cage", Center=centre, Radius=1.1 * half_diagonal,
              ThetaResolution=16, PhiResolution=10)
moved_cage = Transform(registrationName="Moved Cage", Input=cage)
moved_cage.Transform = "Transform"
moved_cage.Transform.Rotate = [0.0, 0.0, 30.0]
moved_cage.Transform.Scale = [1.25, 1.25, 1.25]
moved_cage.Transform.Translate = [0.0, 0.0, 20.0]

caged = simple.CageDeformation(registrationName="Caged armadillo", Input=armadillo,
                               Cage=cage, DeformedCage=moved_cage, Coordinates="Green",
                               ComputeDiagnostics=1)

view = GetActiveViewOrCreate("RenderView")
display = Show(caged, view)
ColorBy(display, ("POINTS", "CageMinimumWeight"))
Show(moved_cage, view).Representation = "Wireframe"
Show(armadillo, view).Opacity = 0.3
ResetCamera(view)
Render(view)
