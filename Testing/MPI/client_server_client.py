"""The pvpython client of client_server.py: connects to a 2-rank pvserver, loads the plugin
there, deforms a distributed mesh with a cage and with a lattice, fetches every rank's piece
and compares it with the serial result computed here with the `deform` package.

Usage: pvpython client_server_client.py PORT PLUGIN_PATH
"""
import sys

from paraview import servermanager
from paraview.simple import D3, Connect, Disconnect, LoadPlugin

port, plugin = int(sys.argv[1]), sys.argv[2]
connection = Connect("127.0.0.1", port, timeout=60)
if not connection:
    print("FAILED: could not connect to 127.0.0.1:%d" % port)
    sys.exit(1)
LoadPlugin(plugin, remote=True, ns=globals())

import builtins as B  # noqa: E402  (Programmable Sources shadow max and friends here)

import deform  # noqa: E402
import deform_fixtures as F  # noqa: E402
from deform_pvtools import Checks, Pairing, on_rank_zero, pieces, structured_on_rank_zero  # noqa: E402


def main():
    checks = Checks()
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    checks.check(ranks == 2, "the server has %d ranks" % ranks)
    distributed = D3(Input=on_rank_zero("mesh()"))
    serial_mesh = F.mesh()
    pairing = Pairing(serial_mesh)

    proxy = CageDeformation(Input=distributed, Cage=on_rank_zero("cage(0.0)"),  # noqa: F821
                            DeformedCage=on_rank_zero("cage(1.0)"), TransformVectors=0)
    serial = deform.cage_deform(serial_mesh, F.cage(0.0), F.cage(1.0), TransformVectors=0)
    pairing.compare(checks, "client-server Cage Deformation", pieces(proxy, ranks), serial)

    proxy = LatticeDeformation(Input=distributed, Lattice=structured_on_rank_zero("lattice(0.0)"),  # noqa: F821
                               DeformedLattice=structured_on_rank_zero("lattice(1.0)"),
                               TransformVectors=0)
    f = deform.vtkLatticeDeformation()
    f.SetInputData(0, serial_mesh)
    f.SetInputData(1, F.lattice(0.0))
    f.SetInputData(2, F.lattice(1.0))
    f.TransformVectorsOff()
    f.Update()
    pairing.compare(checks, "client-server Lattice Deformation", pieces(proxy, ranks), f.GetOutput())
    return checks.summary()


failed = main()
Disconnect()
sys.exit(B.int(failed))
