"""On-demand benchmark (not a test): bounded biharmonic weights, Deform against libigl's bbw.

The same tetrahedral mesh and the same handles go to both, in the same process:
- the armadillo (CGAL's demo mesh, Data/cgal_meshes.py), decimated by vtkQuadricDecimation
  and tetrahedralised by gmsh (Debian's gmsh, an independent mesher) to about --tets
  tetrahedra (100k by default);
- 10 point handles: farthest-point samples of the interior nodes, each one mesh node
  (libigl's b, with bc the identity; Deform snaps a point handle to that same node);
- Deform: vtkSkinningWeights on that vtkUnstructuredGrid (its tetrahedra as they are),
  BOUNDED_BIHARMONIC, tolerance --tol; libigl: igl.bbw(V, T, b, bc) with max_iter 100 and
  its default thresholds, then its rows normalised (as Deform's are).
- Both assemble the same energy (P1 stiffness, i.e. libigl's cotmatrix, and the
  barycentric lumped mass) and use the machine's cores as they do by default (Deform:
  handles in parallel, or one at a time with CHOLMOD on a multithreaded OpenBLAS, whose
  threads then share each factorisation; libigl: igl::parallel_for over the handles), so
  the ratio compares the two solvers, wall time against wall time, on the same work.

Printed beside the ratio: the largest weight difference, each one's bound violations and
KKT residual: Deform's from its report (SkinningWeightsViolatedBounds, ...Residual: its
solver's unnormalised iterate), libigl's computed here from its raw (unnormalised) weights
by this script's own formula: for the free nodes |(Q w)_i|, for the nodes at a bound the
wrong-sign part, relative to max Q_ii (Deform's output is normalised, so the formula cannot
be applied to it).

libigl (the `libigl` package on PyPI) is not a dependency of Deform: without it, this
script makes a virtual environment once (/usr/bin/python3 -m venv --system-site-packages,
so Debian's numpy, scipy and ParaView stay visible; under $XDG_CACHE_HOME or ~/.cache,
deform-benchmarks/venv) and runs itself again there.

Usage: PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \
           Testing/Benchmarks/bbw_benchmark.py [--tets N] [--handles M] [--tol T] [--no-libigl]
"""
import argparse
import functools
import os
import subprocess
import sys
import tempfile
import time

print = functools.partial(print, flush=True)  # noqa: A001 (progress as it runs)
HERE = os.path.dirname(os.path.abspath(__file__))


def ensure_libigl():
    """Imports igl, or re-runs this script in a venv that has it."""
    try:
        import igl  # noqa: F401
        return
    except ImportError:
        pass
    if os.environ.get("DEFORM_BBW_VENV"):
        sys.exit("libigl could not be imported in the benchmark's virtual environment")
    cache = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    venv = os.path.join(cache, "deform-benchmarks", "venv")
    python = os.path.join(venv, "bin", "python")
    if not os.path.exists(python):
        print("making %s (libigl from PyPI, for this benchmark only)" % venv, flush=True)
        subprocess.check_call(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv])
    if subprocess.call([python, "-c", "import igl"], stderr=subprocess.DEVNULL) != 0:
        subprocess.check_call([python, "-m", "pip", "install", "-q", "libigl"])
    env = dict(os.environ, DEFORM_BBW_VENV="1")
    os.execve(python, [python] + sys.argv, env)


def tet_mesh(target_tets, work):
    """(V, T, vtkUnstructuredGrid) of the decimated armadillo's inside, meshed by gmsh."""
    import numpy as np
    from vtkmodules.vtkFiltersCore import vtkQuadricDecimation, vtkTriangleFilter
    from vtkmodules.vtkIOGeometry import vtkSTLWriter
    from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy

    sys.path.insert(0, os.path.join(HERE, "..", "..", "Data"))
    import cgal_meshes
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(cgal_meshes.cgal_mesh_vtp("armadillo"))
    tri = vtkTriangleFilter()
    tri.SetInputConnection(reader.GetOutputPort())
    decimate = vtkQuadricDecimation()
    decimate.SetInputConnection(tri.GetOutputPort())
    decimate.SetTargetReduction(0.8)
    decimate.VolumePreservationOn()
    stl = os.path.join(work, "surface.stl")
    writer = vtkSTLWriter()
    writer.SetInputConnection(decimate.GetOutputPort())
    writer.SetFileName(stl)
    writer.Write()
    bounds = decimate.GetOutput().GetBounds()
    diagonal = np.linalg.norm(np.array(bounds[1::2]) - np.array(bounds[0::2]))
    size = 0.02 * diagonal
    for _ in range(6):  # the size that gives about target_tets (volume ~ size^3)
        geo = os.path.join(work, "volume.geo")
        with open(geo, "w") as f:
            f.write('Merge "%s";\nSurface Loop(1) = {1};\nVolume(1) = {1};\n'
                    "Mesh.MeshSizeMax = %.9g;\nMesh.MeshSizeMin = %.9g;\n" % (stl, size, size / 4))
        out = os.path.join(work, "volume.vtk")
        subprocess.check_call(["gmsh", "-3", "-v", "0", "-format", "vtk", geo, "-o", out])
        ugrid = vtkUnstructuredGridReader()
        ugrid.SetFileName(out)
        ugrid.Update()
        grid = ugrid.GetOutput()
        types = vtk_to_numpy(grid.GetCellTypesArray())
        conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).astype(np.int64)
        offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray()).astype(np.int64)
        tets = np.stack([conn[offsets[:-1][types == 10] + k] for k in range(4)], axis=1)
        ratio = len(tets) / target_tets
        if 0.85 < ratio < 1.15:
            break
        size *= ratio ** (1.0 / 3.0)
    V = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    used = np.unique(tets)
    remap = -np.ones(len(V), dtype=np.int64)
    remap[used] = np.arange(len(used))
    return V[used], remap[tets]


def interior_handles(V, T, count):
    """Farthest-point samples of the nodes on no boundary face."""
    import numpy as np
    faces = np.sort(np.concatenate([T[:, [1, 2, 3]], T[:, [0, 2, 3]], T[:, [0, 1, 3]],
                                    T[:, [0, 1, 2]]]), axis=1)
    unique, counts = np.unique(faces, axis=0, return_counts=True)
    boundary = np.zeros(len(V), bool)
    boundary[unique[counts == 1].ravel()] = True
    interior = np.flatnonzero(~boundary)
    chosen = [interior[len(interior) // 2]]
    d = np.full(len(interior), np.inf)
    while len(chosen) < count:
        d = np.minimum(d, np.linalg.norm(V[interior] - V[chosen[-1]], axis=1))
        chosen.append(interior[np.argmax(d)])
    return np.array(chosen, dtype=np.int64)


def energy_matrix(V, T):
    """Q = K M^-1 K (P1 stiffness, barycentric lumped mass), scipy, for the KKT residual."""
    import numpy as np
    import scipy.sparse as sp
    p = V[T]  # t x 4 x 3
    e = p[:, 1:, :] - p[:, :1, :]
    vol = np.abs(np.linalg.det(e)) / 6.0
    inv = np.linalg.inv(e)  # column k: the gradient of barycentric k + 1
    grads = np.concatenate([-inv.sum(axis=2, keepdims=True), inv], axis=2)  # t x 3 x 4
    local = np.einsum("tdi,tdj->tij", grads, grads) * vol[:, None, None]
    rows = np.repeat(T, 4, axis=1).ravel()
    cols = np.tile(T, (1, 4)).ravel()
    n = len(V)
    K = sp.csr_matrix((local.ravel(), (rows, cols)), shape=(n, n))
    mass = np.bincount(T.ravel(), weights=np.repeat(vol / 4.0, 4), minlength=n)
    return (K @ sp.diags(1.0 / mass) @ K).tocsr()


def kkt_residual(Q, W, b, tol):
    """The largest KKT residual over the handles (relative to max Q_ii), and the number of
    free nodes outside [-tol, 1 + tol]."""
    import numpy as np
    free = np.ones(W.shape[0], bool)
    free[b] = False
    scale = Q.diagonal()[free].max()
    worst, violated = 0.0, 0
    for j in range(W.shape[1]):
        w = W[:, j]
        g = (Q @ w)[free]
        wf = w[free]
        lower, upper = wf <= tol, wf >= 1.0 - tol
        inner = ~(lower | upper)
        dual = np.concatenate([np.abs(g[inner]), np.maximum(0.0, -g[lower]),
                               np.maximum(0.0, g[upper])])
        worst = max(worst, dual.max() / scale, max(0.0, -wf.min(), wf.max() - 1.0))
        violated += int(np.count_nonzero((wf < -tol) | (wf > 1.0 + tol)))
    return worst, violated


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tets", type=int, default=100000)
    parser.add_argument("--handles", type=int, default=10)
    parser.add_argument("--tol", type=float, default=1e-8)
    parser.add_argument("--no-libigl", action="store_true")
    args = parser.parse_args()
    if not args.no_libigl:
        ensure_libigl()
    import numpy as np
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkUnstructuredGrid
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy, numpy_to_vtkIdTypeArray
    from deform.DeformFilters import vtkSkinningWeights

    with tempfile.TemporaryDirectory() as work:
        V, T = tet_mesh(args.tets, work)
    b = interior_handles(V, T, args.handles)
    m = len(b)
    print("bounded biharmonic weights: armadillo (decimated 0.8) meshed by gmsh: %d nodes, "
          "%d tetrahedra, %d point handles, %d cores" % (len(V), len(T), m, os.cpu_count()))

    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(V, deep=True))
    grid.SetPoints(points)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 4 * len(T) + 1, 4), deep=True),
                  numpy_to_vtkIdTypeArray(T.ravel().copy(), deep=True))
    grid.SetCells(10, cells)
    handles = vtkPolyData()
    hp = vtkPoints()
    verts = vtkCellArray()
    for i in b:
        verts.InsertNextCell(1, [hp.InsertNextPoint(*V[i])])
    handles.SetPoints(hp)
    handles.SetVerts(verts)

    f = vtkSkinningWeights()
    f.SetInputData(0, grid)
    f.SetInputData(1, handles)
    f.SetTolerance(args.tol)
    t0 = time.perf_counter()
    f.Update()
    deform_time = time.perf_counter() - t0
    out = f.GetOutput()
    Wd = vtk_to_numpy(out.GetPointData().GetArray("SkinningWeights")).reshape(len(V), m)
    fd = out.GetFieldData()
    iterations = vtk_to_numpy(fd.GetArray("SkinningWeightsIterations"))
    residual = vtk_to_numpy(fd.GetArray("SkinningWeightsResidual")).max()
    violated = int(vtk_to_numpy(fd.GetArray("SkinningWeightsViolatedBounds")).sum())
    factorizations = fd.GetArray("SkinningWeightsFactorizations")
    print("Deform  %8.2f s   active-set iterations %s, violated bounds %d, reported KKT "
          "residual %.1e%s" % (deform_time, iterations.astype(int).tolist(), violated, residual,
                               ", sparse factorisations %d" % factorizations.GetValue(0)
                               if factorizations else ""))
    if args.no_libigl:
        return
    import igl
    bc = np.eye(m)
    t0 = time.perf_counter()
    Wi = igl.bbw(V, T, b, bc, max_iter=100)
    igl_time = time.perf_counter() - t0
    Q = energy_matrix(V, T)
    igl_res, igl_violated = kkt_residual(Q, Wi, b, args.tol)
    Wi_norm = Wi / Wi.sum(axis=1, keepdims=True)
    print("libigl  %8.2f s   (igl.bbw, max_iter 100, default thresholds) violated bounds %d, "
          "KKT residual %.1e (this script's formula)" % (igl_time, igl_violated, igl_res))
    print("ratio libigl / Deform: %.2fx   agreement (normalised weights, max |dW|): %.1e"
          % (igl_time / deform_time, np.abs(Wd - Wi_norm).max()))


if __name__ == "__main__":
    main()
