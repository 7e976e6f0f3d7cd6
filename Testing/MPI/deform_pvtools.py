"""ParaView-side helpers of the MPI and client-server tests (paraview.simple proxies).

Kept in a module of their own: Programmable Sources run their scripts in the driving
interpreter's main namespace and bring numpy's and ParaView's array functions (max, index,
diagonal...) into it, which would shadow names a test script defines at its top level.
"""
import os
import time

from paraview import servermanager
from paraview.simple import ProgrammableSource


def say(text):
    """Print through the OS: pvpython sends print() through vtkOutputWindow."""
    os.write(1, (text + "\n").encode())


class Checks:
    """Named checks, reported as they happen, failed ones kept."""

    def __init__(self):
        self.failures = []
        self.started = time.time()

    def check(self, ok, what):
        say(("ok: " if ok else "FAILED: ") + what)
        if not ok:
            self.failures.append(what)

    def summary(self):
        say("%d checks failed, in %.1f s" % (len(self.failures), time.time() - self.started))
        say("0 passed, 1 failed" if self.failures else "1 passed, 0 failed")
        return 1 if self.failures else 0


def on_rank_zero(expression, output_type="vtkPolyData"):
    """A source that makes deform_fixtures.<expression> on rank 0 only (empty elsewhere), as
    a single-file reader delivers its data."""
    script = (
        "from vtkmodules.vtkParallelCore import vtkMultiProcessController\n"
        "import deform_fixtures as F\n"
        "c = vtkMultiProcessController.GetGlobalController()\n"
        "if c is None or c.GetLocalProcessId() == 0:\n"
        "    self.GetOutput().ShallowCopy(F.%s)\n" % expression)
    return ProgrammableSource(OutputDataSetType=output_type, Script=script)


def structured_on_rank_zero(expression):
    """The same for a structured grid, whose whole extent every rank must know."""
    source = on_rank_zero(expression, "vtkStructuredGrid")
    source.ScriptRequestInformation = (
        "import deform_fixtures as F\n"
        "from paraview import util\n"
        "util.SetOutputWholeExtent(self, F.%s.GetExtent())\n" % expression)
    return source


def pieces(proxy, ranks):
    """Each rank's piece of the proxy's output."""
    proxy.UpdatePipeline()
    return [servermanager.Fetch(proxy, r) for r in range(ranks)]


def largest_difference(a, b):
    """The largest coordinate difference between two point sets of equal size (inf if
    their sizes differ or they are empty: a failed output never passes)."""
    if not a or not b or a.GetNumberOfPoints() != b.GetNumberOfPoints() or a.GetNumberOfPoints() == 0:
        return float("inf")
    return max(max(abs(p - q) for p, q in zip(a.GetPoint(i), b.GetPoint(i)))
               for i in range(a.GetNumberOfPoints()))


class Pairing:
    """Pairs distributed points with a serial mesh's through their X0 array (the rest
    position), since D3 reorders and duplicates points."""

    def __init__(self, serial_mesh):
        self.mesh = serial_mesh
        self.diagonal = serial_mesh.GetLength()
        x0 = serial_mesh.GetPointData().GetArray("X0")
        self.index = {x0.GetTuple3(i): i for i in range(serial_mesh.GetNumberOfPoints())}

    def compare_array(self, checks, name, parts, serial, array, tolerance=1e-9):
        """Every piece's point array `array` against the serial output's, paired as in
        compare. A missing array, a piece without points or a constant serial array fail
        (a comparison of nothing, or of constants, proves nothing)."""
        expected = serial.GetPointData().GetArray(array)
        worst = 0.0 if expected else float("inf")
        counts = []
        for piece in parts:
            counts.append(piece.GetNumberOfPoints() if piece else 0)
            x0 = piece.GetPointData().GetArray("X0") if piece else None
            values = piece.GetPointData().GetArray(array) if piece else None
            if not x0 or not values or not expected:
                worst = float("inf")
                continue
            for i in range(piece.GetNumberOfPoints()):
                j = self.index.get(x0.GetTuple3(i))
                if j is None:
                    worst = float("inf")
                    continue
                worst = max(worst, max(abs(a - b) for a, b in zip(values.GetTuple(i),
                                                                  expected.GetTuple(j))))
        spread = (expected.GetRange(0)[1] - expected.GetRange(0)[0]) if expected else 0.0
        checks.check(min(counts) > 0 and spread > 1e-3 and worst <= tolerance,
                     "%s: %s per rank %s, serial range spread %.3g, largest difference %.3g"
                     % (name, array, counts, spread, worst))
        return worst

    def compare(self, checks, name, parts, serial, tolerance=1e-12):
        """Every piece's points against the serial output's; the serial output must have
        moved (a no-op would pass trivially), every rank must hold points, and the pieces
        together must hold every serial point (a rank that dropped some would otherwise
        pass)."""
        worst = 0.0
        counts = []
        seen = set()
        for piece in parts:
            counts.append(piece.GetNumberOfPoints() if piece else 0)
            x0 = piece.GetPointData().GetArray("X0") if piece else None
            if not x0:
                worst = float("inf")
                continue
            for i in range(piece.GetNumberOfPoints()):
                j = self.index.get(x0.GetTuple3(i))
                if j is None or j >= serial.GetNumberOfPoints():
                    worst = float("inf")  # not a point of the serial mesh
                    continue
                seen.add(j)
                worst = max(worst, max(abs(a - b) for a, b in zip(piece.GetPoint(i), serial.GetPoint(j))))
        if len(seen) != len(set(self.index.values())):  # every distinct rest position
            worst = float("inf")
        n = serial.GetNumberOfPoints()
        moved = max(max(abs(a - b) for a, b in zip(serial.GetPoint(j), self.mesh.GetPoint(j)))
                    for j in range(n)) if n else 0.0
        checks.check(min(counts) > 0 and n == self.mesh.GetNumberOfPoints() and
                     moved > 1e-3 * self.diagonal and worst <= tolerance * self.diagonal,
                     "%s: points per rank %s, serial moved up to %.3g, largest difference %.3g "
                     "(%.2g of the diagonal)" % (name, counts, moved, worst, worst / self.diagonal))
        return worst
