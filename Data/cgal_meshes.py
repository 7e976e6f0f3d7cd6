"""Real test meshes from Debian's libcgal-demo package (data/meshes/*.off in
/usr/share/doc/libcgal-dev/data.tar.gz), converted to .vtp once so that ParaView reads them.
Nobody on this project made these meshes; the package is installed by
Utilities/setup-debian.sh.
"""
import os
import tarfile
import tempfile

ARCHIVE = "/usr/share/doc/libcgal-dev/data.tar.gz"


def cgal_mesh_vtp(name="armadillo", directory=None):
    """Path of `name`.vtp (extracted and converted on first use), or None without the
    package."""
    directory = directory or os.path.join(tempfile.gettempdir(), "deform-meshes")
    target = os.path.join(directory, name + ".vtp")
    if os.path.exists(target):
        return target
    if not os.path.exists(ARCHIVE):
        return None
    with tarfile.open(ARCHIVE) as tar:
        member = next(m for m in tar.getmembers() if m.name.endswith("meshes/%s.off" % name))
        words = tar.extractfile(member).read().decode().split()
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    if words[0] != "OFF":
        raise ValueError("%s in %s is not an OFF file" % (member.name, ARCHIVE))
    nv, nf = int(words[1]), int(words[2])
    points = vtkPoints()
    at = 4
    for _ in range(nv):
        points.InsertNextPoint(float(words[at]), float(words[at + 1]), float(words[at + 2]))
        at += 3
    polys = vtkCellArray()
    for _ in range(nf):
        n = int(words[at])
        polys.InsertNextCell(n, [int(w) for w in words[at + 1:at + 1 + n]])
        at += 1 + n
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(polys)
    os.makedirs(directory, exist_ok=True)
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(target + ".part")
    writer.SetInputData(mesh)
    writer.Write()
    os.replace(target + ".part", target)  # atomic: parallel tests never read half a file
    return target
