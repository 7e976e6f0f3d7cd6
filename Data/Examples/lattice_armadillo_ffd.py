"""ParaView Python state: free-form deformation of the armadillo (from Debian's libcgal-demo)
with a 4x4x4 lattice (Sederberg and Parry 1986).

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
"Lattice" (Lattice Builder) is the rest lattice around the armadillo; "Moved Lattice" is a
Calculator that bends its upper control points sideways (edit its Function, or move the
points any other way). "FFD armadillo" (Lattice Deformation) follows the moved lattice,
coloured by how far each point moved; the rest armadillo is ghosted behind it.
"""
import os
import sys

from paraview.simple import (Calculator, ColorBy, GetActiveViewOrCreate, Render, ResetCamera,
                             Show, XMLPolyDataReader)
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
height = b[3] - b[2]

lattice = simple.LatticeBuilder(registrationName="Lattice", Input=armadillo, Resolution=[4, 4, 4])
# The control points move sideways (x) by the square of their height above the feet: the
# top layer by 35% of the height, the bottom layer not at all.
moved = Calculator(registrationName="Moved Lattice", Input=lattice)
moved.CoordinateResults = 1
moved.Function = "coords + iHat*%g*((coordsY-(%g))/%g)^2" % (0.35 * height, b[2], height)
ffd = simple.LatticeDeformation(registrationName="FFD armadillo", Input=armadillo,
                                Lattice=lattice, DeformedLattice=moved, ComputeDisplacement=1)

view = GetActiveViewOrCreate("RenderView")
display = Show(ffd, view)
ColorBy(display, ("POINTS", "Displacement", "Magnitude"))
display.SetScalarBarVisibility(view, True)
control = Show(moved, view)
control.Representation = "Surface With Edges"
control.Opacity = 0.2
control.EdgeColor = control.DiffuseColor = control.AmbientColor = [0.25, 0.55, 1.0]
control.LineWidth = 2.0
ghost = Show(armadillo, view)
ghost.Opacity = 0.15
ResetCamera(view)
Render(view)
