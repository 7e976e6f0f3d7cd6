"""ParaView Python state: no cage? build one. The armadillo (from Debian's libcgal-demo) gets
its cage from Cage Builder, and ParaView's Transform filter moves that cage.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH), and
Deform must be built with CGAL (DEFORM_USE_CGAL, the default).
"Cage" is a 200-vertex cage that Cage Builder wraps around the armadillo (closed, without
self-intersections, every armadillo point inside; see its field data); "Moved Cage" is that
cage through a Transform. Edit the Transform, or the builder's Target Number Of Vertices,
Offset or Smoothing Iterations, and press Apply.
"""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, ResetCamera, Show,
                             Transform, XMLPolyDataReader)
import paraview.simple as simple

# Data/cgal_meshes.py: a helper (not a state) that finds the CGAL demo meshes.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402

mesh_file = cgal_mesh_vtp("armadillo")
if mesh_file is None:
    raise RuntimeError("the armadillo comes from Debian's libcgal-demo package: install it")
armadillo = XMLPolyDataReader(registrationName="armadillo.vtp", FileName=[mesh_file])

# The one extra filter: the cage, built from the data.
cage = simple.CageBuilder(registrationName="Cage", Input=armadillo,
                          TargetNumberOfVertices=200, Offset=0.02)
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
display.SetScalarBarVisibility(view, True)  # CageMinimumWeight: below 0 a point moves against the cage
cage_display = Show(moved_cage, view)
cage_display.ColorArrayName = ["POINTS", ""]  # solid colour
cage_display.Representation = "Wireframe"
cage_display.DiffuseColor = cage_display.AmbientColor = [1.0, 0.55, 0.1]
Show(armadillo, view).Opacity = 0.3
ResetCamera(view)
Render(view)
