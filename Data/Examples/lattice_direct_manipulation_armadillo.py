"""ParaView Python state: direct manipulation of a free-form deformation (Hsu, Hughes and
Kaufman 1992): drag two points of the armadillo (from Debian's libcgal-demo), and the
lattice moves as little as it can to take them there.

Load it in the GUI with File > Load State (Python state file), or run it with pvpython.
The Deform plugin must be loaded first (Tools > Manage Plugins, or PV_PLUGIN_PATH).
"Picked points" are two points of the armadillo (the top of its head and the tip of its
right hand, grey); "Targets" are where they should go (red). "Solved Lattice" (Lattice
Direct Manipulation) is the least-norm lattice move that takes them there, and
"Manipulated armadillo" (Lattice Deformation) follows it, coloured by how far each point
moved. Edit the Targets' points (a Poly Point Source) and press Apply.
"""
import os
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, PolyPointSource, Render,
                             ResetCamera, Show, XMLPolyDataReader)
import paraview.simple as simple

# Data/cgal_meshes.py: a helper (not a state) that finds the CGAL demo meshes.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from cgal_meshes import cgal_mesh_vtp  # noqa: E402

mesh_file = cgal_mesh_vtp("armadillo")
if mesh_file is None:
    raise RuntimeError("the armadillo comes from Debian's libcgal-demo package: install it")
armadillo = XMLPolyDataReader(registrationName="armadillo.vtp", FileName=[mesh_file])
mesh = servermanager.Fetch(armadillo)
points = [mesh.GetPoint(i) for i in range(mesh.GetNumberOfPoints())]
head = max(points, key=lambda p: p[1])       # highest point (y is up)
hand = min(points, key=lambda p: p[0])       # the point furthest to -x
b = mesh.GetBounds()
height = b[3] - b[2]

picked = PolyPointSource(registrationName="Picked points", Points=list(head) + list(hand))
targets = PolyPointSource(registrationName="Targets", Points=[
    head[0] + 0.15 * height, head[1] + 0.05 * height, head[2],
    hand[0] - 0.1 * height, hand[1] + 0.15 * height, hand[2]])

lattice = simple.LatticeBuilder(registrationName="Lattice", Input=armadillo, Resolution=[5, 5, 5])
solved = simple.LatticeDirectManipulation(registrationName="Solved Lattice", Lattice=lattice,
                                          Constraints=picked, Targets=targets)
manipulated = simple.LatticeDeformation(registrationName="Manipulated armadillo",
                                        Input=armadillo, Lattice=lattice,
                                        DeformedLattice=solved, ComputeDisplacement=1)

view = GetActiveViewOrCreate("RenderView")
display = Show(manipulated, view)
ColorBy(display, ("POINTS", "Displacement", "Magnitude"))
display.SetScalarBarVisibility(view, True)
control = Show(solved, view)
control.Representation = "Surface With Edges"
control.Opacity = 0.15
control.EdgeColor = control.DiffuseColor = control.AmbientColor = [0.25, 0.55, 1.0]
for source, colour in ((picked, [0.6, 0.6, 0.6]), (targets, [0.9, 0.15, 0.15])):
    shown = Show(source, view)
    shown.Representation = "Points"
    shown.PointSize = 14.0
    shown.RenderPointsAsSpheres = 1
    shown.DiffuseColor = shown.AmbientColor = colour
ResetCamera(view)
Render(view)
