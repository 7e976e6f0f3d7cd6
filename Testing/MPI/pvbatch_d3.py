"""mpiexec -n 2 pvbatch: Barr's filter on a D3-distributed mesh gives the serial result.

Usage: mpiexec -n 2 pvbatch pvbatch_d3.py PLUGIN_PATH
The script runs on rank 0 and drives both ranks. The serial reference is a plain VTK
pipeline (the `deform` package) in this process. Points are paired through a point array
holding the original coordinates (nearest serial input point), since D3 reorders and
duplicates points.
"""
import sys

from paraview import servermanager
from paraview.simple import D3, Calculator, LoadPlugin, Sphere

LoadPlugin(sys.argv[1], ns=globals())

import deform  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402


def fail(message):
    print("FAILED:", message)
    print("0 passed, 1 failed")
    sys.exit(1)


ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
if ranks < 2:
    fail("expected at least 2 ranks, got %d" % ranks)

settings = dict(Mode="Bend", Rate=50.0, Origin=[0.0, 0.0, 0.0], Axis=[0.2, 0.1, 1.0],
                BendDirection=[1.0, 0.0, 0.0], LimitRange=1, Range=[-0.3, 0.35])
sphere = Sphere(ThetaResolution=48, PhiResolution=32)
tagged = Calculator(Input=sphere, ResultArrayName="X0", Function="coords")
distributed = D3(Input=tagged)
# Calculator makes X0 the active vectors; keep it as it is (it pairs points up).
deformed = TwistBendTaper(Input=distributed, TransformVectors=0, **settings)  # noqa: F821
deformed.UpdatePipeline()
# Fetch each rank's piece (Fetch with no rank argument returned rank 0's piece only here).
pieces = [servermanager.Fetch(deformed, rank) for rank in range(ranks)]
sizes = [piece.GetNumberOfPoints() for piece in pieces]
if min(sizes) == 0:
    fail("D3 did not distribute the mesh: points per rank %s" % sizes)

# Serial reference, in this process.
source = vtkSphereSource()
source.SetThetaResolution(48)
source.SetPhiResolution(32)
serial = deform.vtkGlobalDeformation()
serial.SetInputConnection(source.GetOutputPort())
serial.SetModeToBend()
serial.SetRate(settings["Rate"])
serial.SetOrigin(settings["Origin"])
serial.SetAxis(settings["Axis"])
serial.SetBendDirection(settings["BendDirection"])
serial.LimitRangeOn()
serial.SetRange(settings["Range"])
serial.Update()
source_points = source.GetOutput()
serial_points = serial.GetOutput()
if source_points.GetNumberOfPoints() == 0 or \
        serial_points.GetNumberOfPoints() != source_points.GetNumberOfPoints():
    fail("the serial run has %d points, its input %d"
         % (serial_points.GetNumberOfPoints(), source_points.GetNumberOfPoints()))


locator = vtkStaticPointLocator()
locator.SetDataSet(source_points)
locator.BuildLocator()

worst = 0.0
seen = set()
for rank, piece in enumerate(pieces):
    x0 = piece.GetPointData().GetArray("X0")
    for i in range(piece.GetNumberOfPoints()):
        x = x0.GetTuple3(i)
        j = locator.FindClosestPoint(x)
        if max(abs(a - b) for a, b in zip(source_points.GetPoint(j), x)) > 1e-6:
            fail("point %d of rank %d (%s) is not a point of the serial input (nearest %s)"
                 % (i, rank, x, source_points.GetPoint(j)))
        seen.add(j)
        want = serial_points.GetPoint(j)
        got = piece.GetPoint(i)
        worst = max(worst, max(abs(a - b) for a, b in zip(got, want)))
print("compared %s points per rank with the serial run: max difference %g" % (sizes, worst))
if len(seen) != source_points.GetNumberOfPoints():
    fail("the ranks' pieces hold %d of the %d serial points" % (len(seen), source_points.GetNumberOfPoints()))
if worst > 1e-6:
    fail("parallel and serial results differ")
print("1 passed, 0 failed")
