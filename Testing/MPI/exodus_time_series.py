"""Simulation output: an Exodus file of 3 element blocks and 4 time steps, read by the IOSS
reader (a vtkPartitionedDataSetCollection) and deformed through a time series of cages.

Usage: pvpython exodus_time_series.py PLUGIN_PATH WORKDIR
   or: mpiexec -n 2 pvbatch exodus_time_series.py PLUGIN_PATH WORKDIR

Checks at every time step: the time values, block names, element blocks, point, cell and
field arrays survive; each block equals the `deform` package's cage deformation of the
reader's block with that step's cage; and the whole animation binds once per block.
"""
import os
import subprocess
import sys

from paraview.simple import IOSSReader, LoadPlugin, ProgrammableSource, UpdatePipeline

LoadPlugin(sys.argv[1], ns=globals())

import builtins as B  # noqa: E402  (Programmable Sources shadow max and friends here)

import deform  # noqa: E402
from vtkmodules.vtkCommonCore import vtkIndent  # noqa: E402
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline  # noqa: E402
import deform_fixtures as F  # noqa: E402
from deform_pvtools import Checks, largest_difference, on_rank_zero  # noqa: E402


def cage_series():
    """The deformed cage as a time series over the file's time steps (cage(t) at time t)."""
    source = ProgrammableSource(OutputDataSetType="vtkPolyData")
    source.ScriptRequestInformation = (
        "from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S\n"
        "import deform_fixtures as F\n"
        "info = self.GetOutputInformation(0)\n"
        "info.Remove(S.TIME_STEPS())\n"
        "for t in F.FE_TIMES:\n"
        "    info.Append(S.TIME_STEPS(), t)\n"
        "info.Set(S.TIME_RANGE(), [F.FE_TIMES[0], F.FE_TIMES[-1]], 2)\n")
    source.Script = (
        "from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S\n"
        "from vtkmodules.vtkCommonDataModel import vtkDataObject\n"
        "import deform_fixtures as F\n"
        "info = self.GetOutputInformation(0)\n"
        "t = info.Get(S.UPDATE_TIME_STEP()) if info.Has(S.UPDATE_TIME_STEP()) else 0.0\n"
        "self.GetOutput().ShallowCopy(F.cage(t))\n"
        "self.GetOutput().GetInformation().Set(vtkDataObject.DATA_TIME_STEP(), t)\n")
    return source


def names_of(collection):
    return [collection.GetMetaData(i).Get(collection.NAME()) if collection.HasMetaData(i) else None
            for i in range(collection.GetNumberOfPartitionedDataSets())]


def main():
    checks = Checks()
    # Written by a plain Python process: in pvbatch the writer would be the parallel one,
    # whose Write() is collective, and this script runs on rank 0 alone.
    path = os.path.join(sys.argv[2], "fe_blocks.exo")
    subprocess.run(["/usr/bin/python3", "-c", "import sys, deform_fixtures; "
                    "deform_fixtures.write_fe_file(sys.argv[1])", path], check=True, timeout=60)
    reader = IOSSReader(FileName=[path])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    checks.check(times == F.FE_TIMES, "the reader's time steps %s" % times)
    deformed = CageDeformation(Input=reader, Cage=on_rank_zero("cage(0.0)"),  # noqa: F821
                               DeformedCage=cage_series(), TransformVectors=0)
    deformed.UpdatePipelineInformation()
    info = deformed.GetClientSideObject().GetOutputInformation(0)
    steps = list(info.Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())) if info.Has(
        vtkStreamingDemandDrivenPipeline.TIME_STEPS()) else []
    checks.check(steps == F.FE_TIMES, "the deformed output has the same time steps %s" % steps)
    for t in F.FE_TIMES:
        UpdatePipeline(time=t, proxy=deformed)
        # Rank 0's own outputs (pvbatch runs this script on rank 0; pvpython is rank 0):
        # Fetch would drop a collection's assembly and field data on its way.
        read = reader.GetClientSideObject().GetOutputDataObject(0)
        out = deformed.GetClientSideObject().GetOutputDataObject(0)
        ok = out is not None and out.IsA("vtkPartitionedDataSetCollection")
        checks.check(ok, "t = %g: the output is a vtkPartitionedDataSetCollection" % t)
        if not ok:
            continue
        checks.check(names_of(out) == names_of(read) == F.FE_BLOCK_NAMES,
                     "t = %g: block names %s" % (t, names_of(out)))
        assembly = out.GetDataAssembly()
        checks.check(assembly is not None and
                     assembly.SerializeToXML(vtkIndent()) ==
                     read.GetDataAssembly().SerializeToXML(vtkIndent()),
                     "t = %g: the data assembly (element blocks) is the reader's" % t)
        field = out.GetFieldData().GetArray("loadfactor")
        checks.check(field is not None and B.abs(field.GetValue(0) - (1.0 + t)) < 1e-12,
                     "t = %g: the collection's field array loadfactor = %s" % (t, field.GetValue(0) if field else None))
        worst = 0.0
        blocks = 0
        for i in range(read.GetNumberOfPartitionedDataSets()):
            for k in range(read.GetPartitionedDataSet(i).GetNumberOfPartitions()):
                rest = read.GetPartition(i, k)
                got = out.GetPartition(i, k)
                blocks += 1
                want = deform.cage_deform(rest, F.cage(0.0), F.cage(t), TransformVectors=0)
                worst = B.max(worst, largest_difference(got, want))
                for attributes, name in ((got.GetPointData(), "temperature"), (got.GetCellData(), "pressure")):
                    a = attributes.GetArray(name)
                    source = (rest.GetPointData() if name == "temperature" else rest.GetCellData()).GetArray(name)
                    if not a or not source or a.GetRange() != source.GetRange():
                        worst = float("inf")
                moved = largest_difference(got, rest)
                if t > 0 and not moved > 1e-3:
                    worst = float("inf")
        checks.check(blocks == 3 and worst <= 1e-12,
                     "t = %g: %d blocks, each the cage deformation of the reader's block with its "
                     "arrays (largest difference %.3g)" % (t, blocks, worst))
    binds = deformed.GetClientSideObject().GetBindCount()
    checks.check(binds == 3, "%d binds for 3 blocks over %d time steps" % (binds, len(F.FE_TIMES)))
    return checks.summary()


if main():
    sys.exit(1)
