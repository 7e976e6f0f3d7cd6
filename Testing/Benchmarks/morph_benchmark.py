"""On-demand benchmark (not a test): RBF mesh morphing at scale, Deform against scipy.

A structured O-grid of hexahedra around an ellipsoidal body (semi-axes 1, 0.3, 0.1),
out to a sphere of radius 20: the body's nodes (innermost layer) are handles, the far
field's nodes (outermost layer) are pinned, and the body pitches by 10 degrees about z.
The constraints are those two layers: 10k, 50k and 100k of them, with about 2M nodes in
all (the number of layers makes up the rest).

For each size, in the same process (Deform first, so that its peak memory is its own):
- Deform (vtkRBFDeformation, Method Automatic: greedy centre selection above 5000
  constraints, tolerance 1e-4 of the body's size): the fit (bind and centre selection, on
  a one-point input) and the evaluation at every node (threaded; the same filter, the
  whole grid as input), the centres used, the boundary error, the inverted cells
  (ComputeCellQuality) and the peak memory of the process so far;
- scipy.interpolate.RBFInterpolator (kernel cubic, degree 1: the same r^3 plus a linear
  polynomial): dense at 10k (its fit, and its evaluation on 100k nodes, scaled to all),
  and with neighbors=64 (its local mode) on 100k nodes, scaled likewise;
- the agreement: the largest distance between Deform's and scipy's positions on those
  100k nodes, beside every ratio.

Inverse distance weighting (--idw, default on):
- Deform's IDW (Method Inverse distance weighting, Witteveen & Bijl's exponents 3 and 5)
  driven as a user would: the body's nodes marked as handles on the grid itself, pitched by
  HandleRotationAngle, so that they propose their rotation; the time on every node, the
  boundary error and the inverted cells;
- like for like, on a sample of 4000 nodes: the PyGeM-style IDW (Shepard weights 1 / r^2,
  brute force in numpy, written out here: PyGeM is not on PyPI) against Deform's IDW with
  both exponents 2 (the same weights: (L/r)^2 + (E/r)^2 is proportional to 1 / r^2) and the
  same displacements, exactly (opening ratio 0: the same sum) and with its tree (0.3);
  agreement beside each ratio.

Usage: PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \
           Testing/Benchmarks/morph_benchmark.py [constraints ...] [--nodes N] [--no-scipy]
(scipy: Debian's python3-scipy.)
"""
import argparse
import resource
import time

import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkStructuredGrid

from deform import vtkRBFDeformation

IDW = 3  # vtkRBFDeformation.INVERSE_DISTANCE


def o_grid(constraints, nodes):
    """Points (n x 3, i fastest: phi, theta, then layer) and dimensions of the O-grid."""
    per_layer = constraints // 2
    n_theta = max(4, int(round(np.sqrt(per_layer / 2.0))))
    n_phi = max(8, per_layer // n_theta)
    layers = max(3, int(round(nodes / (n_theta * n_phi))))
    theta = np.linspace(np.radians(4), np.radians(176), n_theta)
    phi = np.linspace(0, 2 * np.pi, n_phi, endpoint=False)
    s = np.linspace(0, 1, layers) ** 2  # layers crowd at the body
    radius = 1 + 19 * s
    axes = np.array([1.0, 0.3, 0.1])
    P, T, S = np.meshgrid(phi, theta, np.arange(layers), indexing="xy")
    P = P.transpose(2, 0, 1).ravel()  # layer slowest, then theta, then phi
    T = T.transpose(2, 0, 1).ravel()
    S = S.transpose(2, 0, 1).ravel()
    blend = s[S][:, None]
    scale = ((1 - blend) * axes + blend) * radius[S][:, None]
    x = scale * np.column_stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)])
    return x, (n_phi, n_theta, layers)


def structured_grid(x, dims):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(x), deep=True))
    grid = vtkStructuredGrid()
    grid.SetDimensions(*dims)
    grid.SetPoints(points)
    return grid


def cloud(x):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(x), deep=True))
    poly = vtkPolyData()
    poly.SetPoints(points)
    return poly


def pitch(x, degrees):
    a = np.radians(degrees)
    R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    return x @ R.T


def peak_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def constraint_set(constraints, nodes):
    x, dims = o_grid(constraints, nodes)
    per_layer = dims[0] * dims[1]
    body = np.arange(per_layer)
    far = np.arange(len(x) - per_layer, len(x))
    centres = np.vstack([x[body], x[far]])
    targets = np.vstack([pitch(x[body], 10.0), x[far]])
    return x, dims, centres, targets


def deform_fit_and_evaluate(centres, targets, query, method):
    """Deform's fit (on a one-point input) and evaluation (on `query`), in seconds."""
    f = vtkRBFDeformation()
    f.SetMethod(method)
    f.SetMaximumNumberOfCentres(max(5000, len(centres)) if method == vtkRBFDeformation.DENSE
                                else 5000)
    f.SetInputData(0, cloud(np.zeros((1, 3))))
    f.SetInputData(1, cloud(centres))
    f.SetInputData(2, cloud(targets))
    t = time.perf_counter()
    f.Update()
    fit = time.perf_counter() - t
    f.SetInputData(0, query)
    t = time.perf_counter()
    f.Update()
    evaluate = time.perf_counter() - t
    return f, fit, evaluate, np.array(dsa.WrapDataObject(f.GetOutput()).Points)


def dense_table(sizes, rng):
    """Like for like: Deform's dense fit against scipy's, the same constraints and points."""
    from scipy.interpolate import RBFInterpolator
    print("\nDense fit, every constraint a centre (r^3 + linear), evaluated on 20,000 nodes:")
    for k in sizes:
        x, dims, centres, targets = constraint_set(k, 40 * k)
        query = x[rng.choice(len(x), size=20000, replace=False)]
        f, fit, evaluate, moved = deform_fit_and_evaluate(centres, targets, cloud(query),
                                                          vtkRBFDeformation.DENSE)
        t = time.perf_counter()
        peer = RBFInterpolator(centres, targets - centres, kernel="cubic", degree=1)
        peer_fit = time.perf_counter() - t
        t = time.perf_counter()
        y = query + peer(query)
        peer_eval = time.perf_counter() - t
        print("  k %5d: Deform fit %7.3f s + evaluation %6.3f s, scipy %7.3f s + %6.3f s: "
              "fit %.2fx, in all %.2fx faster; boundary error %.1e; Deform - scipy %.1e" %
              (len(centres), fit, evaluate, peer_fit, peer_eval, peer_fit / fit,
               (peer_fit + peer_eval) / (fit + evaluate), f.GetBoundaryError(),
               np.abs(y - moved).max()), flush=True)


def morph(constraints, nodes):
    """Deform at scale: the fit, the evaluation on every node, the cell quality."""
    x, dims, centres, targets = constraint_set(constraints, nodes)
    grid = structured_grid(x, dims)
    f, fit, evaluate, moved = deform_fit_and_evaluate(centres, targets, grid,
                                                      vtkRBFDeformation.AUTOMATIC)
    f.ComputeCellQualityOn()
    t = time.perf_counter()
    f.Update()
    quality = time.perf_counter() - t - evaluate
    print("  k %6d, %d nodes, %d hexahedra: fit %.2f s, evaluation %.2f s (%s, %d centres, "
          "boundary error %.2e, tolerance %.2e); %d inverted cells, smallest volume ratio "
          "%.3f (quality %.2f s more); peak %.0f MiB so far" %
          (len(centres), len(x), grid.GetNumberOfCells(), fit, evaluate, f.GetMethodAsString(),
           f.GetNumberOfCentresUsed(), f.GetBoundaryError(), f.GetBoundaryToleranceUsed(),
           f.GetNumberOfInvertedCells(), f.GetMinimumCellVolumeRatio(), quality, peak_mib()),
          flush=True)
    return x, centres, targets, moved, fit, evaluate


def peers_at_scale(constraints, nodes, result, rng):
    """scipy on the same morph: dense where it fits (10k), and its local mode."""
    from scipy.interpolate import RBFInterpolator
    x, centres, targets, moved, fit, evaluate = result
    sample = rng.choice(len(x), size=min(100000, len(x)), replace=False)
    scale_up = len(x) / len(sample)
    modes = [("neighbors=64", 64)]
    if len(centres) <= 10000:
        modes.insert(0, ("dense", None))
    for name, neighbors in modes:
        t = time.perf_counter()
        peer = RBFInterpolator(centres, targets - centres, kernel="cubic", degree=1,
                               neighbors=neighbors)
        peer_fit = time.perf_counter() - t
        t = time.perf_counter()
        y = x[sample] + peer(x[sample])
        peer_eval = (time.perf_counter() - t) * scale_up
        agree = np.abs(y - moved[sample]).max()
        # Not like with like: Deform's Automatic method fits its greedy selection of
        # centres, scipy all k of them (dense) or 64 neighbours per point; the agreement says
        # how far apart the two interpolants of the same data are.
        print("  k %6d, scipy %-12s: fit %7.2f s (Deform's automatic, greedy: %.2f s), "
              "evaluation %7.1f s (%d nodes timed, scaled to all; Deform's %.2f s): %.0fx in "
              "all (different interpolants); Deform - scipy %.1e (%.1e of the largest motion)" %
              (len(centres), name, peer_fit, fit, peer_eval, len(sample), evaluate,
               (peer_fit + peer_eval) / (fit + evaluate), agree,
               agree / np.abs(targets - centres).max()), flush=True)


def shepard(centres, displacements, query, power=2.0, chunk=100):
    """PyGeM's IDW, brute force: d(x) = sum_i w_i d_i / sum_i w_i, w_i = 1 / |x - c_i|^p."""
    out = np.empty_like(query)
    for s in range(0, len(query), chunk):
        q = query[s:s + chunk]
        r2 = ((q[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
        w = r2 ** (-power / 2)
        out[s:s + chunk] = (w @ displacements) / w.sum(axis=1)[:, None]
    return query + out


def idw_at_scale(constraints, nodes, rng):
    """Deform's IDW as a user would drive it, and like for like against numpy."""
    x, dims = o_grid(constraints, nodes)
    grid = structured_grid(x, dims)
    per_layer = dims[0] * dims[1]
    marks = np.zeros(len(x), dtype=np.int32)
    marks[:per_layer] = 2
    marks[-per_layer:] = 1
    array = numpy_to_vtk(marks, deep=True, array_type=vtkIntArray().GetDataType())
    array.SetName("boundary")
    grid.GetPointData().AddArray(array)
    f = vtkRBFDeformation()
    f.SetInputData(grid)
    f.SetMethod(IDW)
    f.SetConstraintArray("boundary")
    f.SetHandleRotationAngle(10.0)
    f.BlendRotationsOn()
    f.ComputeCellQualityOn()
    t = time.perf_counter()
    f.Update()
    whole = time.perf_counter() - t
    print("  k %6d, %d nodes: IDW (exponents 3 5, opening ratio 0.3, the body's rotation "
          "blended) %.2f s in all; boundary error %.1e; %d inverted cells, smallest volume "
          "ratio %.3f; peak %.0f MiB so far" %
          (2 * per_layer, len(x), whole, f.GetBoundaryError(), f.GetNumberOfInvertedCells(),
           f.GetMinimumCellVolumeRatio(), peak_mib()), flush=True)

    centres = np.vstack([x[:per_layer], x[-per_layer:]])
    targets = np.vstack([pitch(x[:per_layer], 10.0), x[-per_layer:]])
    sample = x[rng.choice(np.arange(per_layer, len(x) - per_layer), size=4000, replace=False)]
    shepard(centres, targets - centres, sample[:100])  # warm-up, as Deform's first Update below
    t = time.perf_counter()
    peer = shepard(centres, targets - centres, sample)
    peer_time = time.perf_counter() - t
    for ratio in (0.0, 0.3):
        g = vtkRBFDeformation()
        g.SetMethod(IDW)
        g.SetInverseDistanceExponents(2.0, 2.0)
        g.SetInverseDistanceOpeningRatio(ratio)
        g.SetInputData(0, cloud(sample))
        g.SetInputData(1, cloud(centres))
        g.SetInputData(2, cloud(targets))
        g.Update()  # (the tree and its sums: made once, like numpy's arrays)
        g.GetOutput().GetPoints().Modified()
        g.Modified()
        t = time.perf_counter()
        g.Update()
        own = time.perf_counter() - t
        moved = np.array(dsa.WrapDataObject(g.GetOutput()).Points)
        agree = np.abs(moved - peer).max()
        print("  k %6d, 4000 nodes, Shepard 1/r^2: numpy brute force %.2f s, Deform %s %.3f s: "
              "%.0fx; Deform - numpy %.1e (%.1e of the largest motion)" %
              (len(centres), peer_time, "exact sum" if ratio == 0 else "tree 0.3", own,
               peer_time / own, agree, agree / np.abs(targets - centres).max()), flush=True)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("constraints", nargs="*", type=int, default=[10000, 50000, 100000])
    parser.add_argument("--nodes", type=int, default=2000000)
    parser.add_argument("--dense", nargs="*", type=int, default=[1000, 2000, 4000, 8000])
    parser.add_argument("--no-scipy", action="store_true")
    parser.add_argument("--no-idw", action="store_true")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print("Mesh morphing: r^3 + linear RBF, body pitched by 10 degrees; wall-clock times, "
          "every core (vtkSMPTools STDThread; LAPACK: OpenBLAS, threaded), one run each "
          "(each fit is made once: no warm-up)")
    print("\nDeform at scale (Method Automatic):")
    results = {k: morph(k, args.nodes) for k in args.constraints}
    if not args.no_idw:
        print("\nInverse distance weighting:")
        for k in args.constraints:
            idw_at_scale(k, args.nodes, rng)
    if args.no_scipy:
        return
    dense_table(args.dense, rng)
    print("\nscipy on the morphs above:")
    for k in args.constraints:
        peers_at_scale(k, args.nodes, results[k], rng)


if __name__ == "__main__":
    main()
