// Harmonic cage coordinates: TetGen mesh of the cage interior, P1 stiffness, one sparse
// Cholesky factorisation, and a uniform grid for point location (see the header).
#include "HarmonicCoordinates.h"

#include "CageGeometry.h"
#include "SparseCholesky.h"
#include "TetGenUtilities.h"
#include "TetrahedralFEM.h"

#include <tetgen.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

namespace deform
{
namespace
{
using Eigen::Index;
using Eigen::Vector3d;
using Box = Eigen::AlignedBox3d;

// A mesh this large would take TetGen and the solver (far) too long; refuse it up front.
constexpr double MaxTetrahedra = 2.0e7;
// Relative (to the cage's bounding-box diagonal) tolerances for coincident vertices and for
// a boundary node lying on a cage triangle.
constexpr double CoincidentTolerance = 1e-10;
constexpr double OnCageTolerance = 1e-6;
// The largest dihedral angle (degrees) TetGen's mesh optimisation aims for (its -o/ switch).
constexpr double MaxDihedralAngle = 120.0;

using namespace detail;

// Checks the cage; returns an empty string or what is wrong with it, and the bounding-box
// diagonal of the vertices that the triangles use.
std::string ValidateCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const HarmonicCoordinatesOptions& options, double& diagonal)
{
  std::ostringstream msg;
  if (vertices.rows() == 0 || triangles.rows() == 0)
  {
    return "The cage is empty: it needs vertices and triangles";
  }
  if (vertices.rows() > std::numeric_limits<int>::max() / 4 ||
    triangles.rows() > std::numeric_limits<int>::max() / 4)
  {
    return "The cage is too large";
  }
  if (!vertices.allFinite())
  {
    return "The cage has non-finite vertex coordinates";
  }
  if (!(std::isfinite(options.EdgeLength) && options.EdgeLength > 0.0))
  {
    msg << "EdgeLength must be positive (it is " << options.EdgeLength << ")";
    return msg.str();
  }
  // TetGen's Delaunay refinement may not terminate for radius-edge bounds close to 1.
  if (!(std::isfinite(options.RadiusEdgeRatio) && options.RadiusEdgeRatio >= 1.1))
  {
    msg << "RadiusEdgeRatio must be at least 1.1 (it is " << options.RadiusEdgeRatio << ")";
    return msg.str();
  }
  const Index k = vertices.rows();
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(t, c) < 0 || triangles(t, c) >= k)
      {
        msg << "Triangle " << t << " refers to vertex " << triangles(t, c) << ", but the cage has "
            << k << " vertices";
        return msg.str();
      }
    }
  }
  // The vertices the triangles use (the others play no part).
  std::vector<char> used(k, 0);
  Box bounds;
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      used[triangles(t, c)] = 1;
      bounds.extend(vertices.row(triangles(t, c)).transpose());
    }
  }
  diagonal = bounds.diagonal().norm();
  if (!(diagonal > 0.0))
  {
    return "The cage's vertices all coincide";
  }
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    const Vector3d a = vertices.row(triangles(t, 0)).transpose();
    const Vector3d b = vertices.row(triangles(t, 1)).transpose();
    const Vector3d c = vertices.row(triangles(t, 2)).transpose();
    if ((b - a).cross(c - a).norm() <= 1e-12 * diagonal * diagonal)
    {
      msg << "Triangle " << t << " of the cage is degenerate (it has no area)";
      return msg.str();
    }
  }
  // Closed and manifold: every (undirected) edge belongs to exactly two triangles.
  int u = 0, v = 0;
  if (const int count = FirstNonManifoldEdge(triangles, u, v))
  {
    msg << "The cage is not closed and manifold: edge (" << u << ", " << v << ") belongs to "
        << count << " triangle" << (count == 1 ? "" : "s") << " instead of 2";
    return msg.str();
  }
  // Coincident vertices (among those the triangles use) would be merged by TetGen.
  std::vector<int> order;
  for (Index i = 0; i < k; ++i)
  {
    if (used[i])
    {
      order.push_back(static_cast<int>(i));
    }
  }
  std::sort(
    order.begin(), order.end(), [&](int a, int b) { return vertices(a, 0) < vertices(b, 0); });
  const double tol = CoincidentTolerance * diagonal;
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    for (std::size_t j = i + 1;
         j < order.size() && vertices(order[j], 0) - vertices(order[i], 0) <= tol; ++j)
    {
      if ((vertices.row(order[i]) - vertices.row(order[j])).norm() <= tol)
      {
        msg << "Cage vertices " << std::min(order[i], order[j]) << " and "
            << std::max(order[i], order[j]) << " coincide";
        return msg.str();
      }
    }
  }
  // The enclosed volume (divergence theorem; the sign depends on the orientation).
  double volume = 0.0;
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    const Vector3d a = vertices.row(triangles(t, 0)).transpose();
    const Vector3d b = vertices.row(triangles(t, 1)).transpose();
    const Vector3d c = vertices.row(triangles(t, 2)).transpose();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  volume = std::abs(volume);
  if (volume <= 1e-12 * diagonal * diagonal * diagonal)
  {
    return "The cage encloses no volume (are its triangles consistently oriented?)";
  }
  const double l = options.EdgeLength * diagonal;
  const double tetVolume = l * l * l / (6.0 * std::sqrt(2.0));
  if (volume / tetVolume > MaxTetrahedra)
  {
    msg << "EdgeLength " << options.EdgeLength << " is too small: the mesh would need about "
        << volume / tetVolume << " tetrahedra";
    return msg.str();
  }
  return std::string();
}

// The cage reduced to the vertices its triangles use.
struct CompactCage
{
  std::vector<int> ToCage;    // compact vertex -> cage vertex
  Eigen::MatrixX3d Points;    // the used vertices, in their order
  Eigen::MatrixX3i Triangles; // the triangles, in compact vertex indices
};

// The mesh nodes split into interior and boundary ones.
struct NodeSplit
{
  std::vector<char> OnBoundary;
  std::vector<int> Slot; // index among the interior or among the boundary nodes
  int NumInterior = 0;
  int NumBoundary = 0;
};

// Only the vertices the triangles use go to TetGen (an unused one has a zero coordinate),
// in their order, so that TetGen's first points, and so the first mesh nodes, are the cage
// vertices.
CompactCage MakeCompactCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
{
  const Index k = vertices.rows();
  CompactCage cage;
  std::vector<int> toCompact(k, -1);
  std::vector<int>& toCage = cage.ToCage;
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      toCompact[triangles(t, c)] = 0;
    }
  }
  for (Index i = 0; i < k; ++i)
  {
    if (toCompact[i] == 0)
    {
      toCompact[i] = static_cast<int>(toCage.size());
      toCage.push_back(static_cast<int>(i));
    }
  }
  Eigen::MatrixX3d& cagePoints = cage.Points;
  cagePoints.resize(static_cast<Index>(toCage.size()), 3);
  for (std::size_t i = 0; i < toCage.size(); ++i)
  {
    cagePoints.row(static_cast<Index>(i)) = vertices.row(toCage[i]);
  }
  Eigen::MatrixX3i& cageTriangles = cage.Triangles;
  cageTriangles.resize(triangles.rows(), 3);
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      cageTriangles(t, c) = toCompact[triangles(t, c)];
    }
  }
  return cage;
}

// Step 1: TetGen's -d check lists the intersecting facets (and, unlike the mesher, does not
// throw for them). Returns "" or the error.
std::string CheckSelfIntersections(const CompactCage& cage)
{
  tetgenio in, out;
  FillPLC(cage.Points, cage.Triangles, in);
  std::string error = RunTetGen("pdzQ", in, out);
  if (!error.empty())
  {
    return error;
  }
  if (out.numberoftrifaces > 0)
  {
    return "TetGen could not mesh the cage: it intersects itself (TetGen's -d check found " +
      std::to_string(out.numberoftrifaces) +
      " intersecting triangles; meshing would stop with TetGen error 3)";
  }
  return std::string();
}

// Step 2: the quality mesh of the cage into `out`; returns "" or the error.
// -p: mesh the PLC; -q: radius-edge bound; -a: volume bound (that of the regular tetrahedron
// of the target edge); -o/: the largest dihedral angle that TetGen's final flips and
// smoothing aim for (165 degrees by default); -z: zero-based; -M: keep the cage's coplanar
// triangles apart, so that every boundary face lies in one cage triangle, where the boundary
// data is linear; -Q: quiet.
// -Y (keep the surface) is not used: with it TetGen 1.5 cannot refine next to the cage's
// large faces (the refinement points would encroach on them) and leaves the mesh as coarse
// as the cage. So the surface gets Steiner points, which step 3 maps onto the cage.
// Why -o/: the P1 solution obeys the discrete maximum principle (so the coordinates are
// non-negative) when no off-diagonal stiffness is positive, that is without (badly) obtuse
// dihedral angles; TetGen's quality bound alone leaves angles near 165 degrees. Even so the
// principle is not guaranteed: next to cage corners where the cage's edges meet at small
// angles (about 20 degrees) coordinates can dip to about -2e-3 (-2e-2 without -o/).
std::string MeshCage(const CompactCage& cage, const HarmonicCoordinatesOptions& options,
  double diagonal, const std::function<bool(double)>& proceed, tetgenio& out)
{
  {
    const double l = options.EdgeLength * diagonal;
    const double maxVolume = l * l * l / (6.0 * std::sqrt(2.0));
    char switches[128];
    std::snprintf(switches, sizeof(switches), "pq%.17ga%.17go/%gzMQ", options.RadiusEdgeRatio,
      maxVolume, MaxDihedralAngle);
    tetgenio in;
    FillPLC(cage.Points, cage.Triangles, in);
    // The refinement reports (creeping from 0.05 towards 0.35: its length is unknown, and
    // a repeated value raises no progress event, so the GUI would not look at its abort
    // button) and stops.
    int checks = 0;
    const std::string error = RunTetGen(switches, in, out, "the cage",
      [&]()
      {
        ++checks;
        return proceed(0.05 + 0.3 * checks / (checks + 20.0));
      });
    if (!error.empty())
    {
      return error;
    }
  }
  if (out.numberoftetrahedra <= 0 || out.numberofpoints <= 0 || !out.tetrahedronlist ||
    out.numberofcorners < 4)
  {
    return "TetGen produced no tetrahedra for the cage";
  }
  return std::string();
}

// The nodes: TetGen's points that tetrahedra use, in TetGen's order; and the tetrahedra in
// node indices. Returns "" or the error.
std::string ExtractMesh(
  const tetgenio& out, Eigen::MatrixX3d& nodePositions, Eigen::MatrixX4i& tets)
{
  const Index numTets = out.numberoftetrahedra;
  std::vector<int> nodeId(out.numberofpoints, -1);
  for (Index t = 0; t < numTets; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      const int p = out.tetrahedronlist[t * out.numberofcorners + c];
      if (p < 0 || p >= out.numberofpoints)
      {
        return "TetGen produced an invalid tetrahedron";
      }
      nodeId[p] = 0;
    }
  }
  int numNodes = 0;
  for (int& id : nodeId)
  {
    if (id == 0)
    {
      id = numNodes++;
    }
  }
  nodePositions.resize(numNodes, 3);
  for (int p = 0; p < out.numberofpoints; ++p)
  {
    if (nodeId[p] >= 0)
    {
      for (int d = 0; d < 3; ++d)
      {
        nodePositions(nodeId[p], d) = out.pointlist[3 * p + d];
      }
    }
  }
  tets.resize(numTets, 4);
  for (Index t = 0; t < numTets; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      tets(t, c) = nodeId[out.tetrahedronlist[t * out.numberofcorners + c]];
    }
  }
  return std::string();
}

// Step 3a: the boundary nodes (on faces that belong to one tetrahedron), and each node's
// index among the interior or among the boundary nodes.
NodeSplit SplitNodes(const Eigen::MatrixX4i& tets, int numNodes)
{
  const Index numTets = tets.rows();
  NodeSplit split;
  std::vector<char>& onBoundary = split.OnBoundary;
  onBoundary.assign(numNodes, 0);
  {
    std::vector<std::array<int, 4>> faces; // sorted corners, then the tet
    faces.reserve(4 * numTets);
    for (Index t = 0; t < numTets; ++t)
    {
      for (int skip = 0; skip < 4; ++skip)
      {
        std::array<int, 4> f;
        int n = 0;
        for (int c = 0; c < 4; ++c)
        {
          if (c != skip)
          {
            f[n++] = tets(t, c);
          }
        }
        std::sort(f.begin(), f.begin() + 3);
        f[3] = static_cast<int>(t);
        faces.push_back(f);
      }
    }
    std::sort(faces.begin(), faces.end());
    for (std::size_t i = 0; i < faces.size();)
    {
      std::size_t j = i + 1;
      while (
        j < faces.size() && std::equal(faces[j].begin(), faces[j].begin() + 3, faces[i].begin()))
      {
        ++j;
      }
      if (j - i == 1)
      {
        for (int c = 0; c < 3; ++c)
        {
          onBoundary[faces[i][c]] = 1;
        }
      }
      i = j;
    }
  }
  split.Slot.resize(numNodes);
  for (int n = 0; n < numNodes; ++n)
  {
    split.Slot[n] = onBoundary[n] ? split.NumBoundary++ : split.NumInterior++;
  }
  return split;
}

// Step 3b: the boundary nodes' values (rows of `boundaryValues`, sized by the caller): the
// barycentric coordinates of the nearest point on the nearest cage triangle. Returns "" or
// the error.
std::string ComputeBoundaryValues(const Eigen::MatrixX3d& nodes, const NodeSplit& split,
  const CompactCage& cage, double diagonal, Eigen::SparseMatrix<double>& boundaryValues)
{
  const int numNodes = static_cast<int>(nodes.rows());
  const std::vector<char>& onBoundary = split.OnBoundary;
  const Eigen::MatrixX3d& cagePoints = cage.Points;
  const Eigen::MatrixX3i& cageTriangles = cage.Triangles;
  std::vector<Box> boxes(cageTriangles.rows());
  Box cageBounds;
  const double pad = CoincidentTolerance * diagonal;
  for (Index t = 0; t < cageTriangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      boxes[t].extend(cagePoints.row(cageTriangles(t, c)).transpose());
    }
    boxes[t].min().array() -= pad;
    boxes[t].max().array() += pad;
    cageBounds.extend(boxes[t]);
  }
  const BoxGrid grid = BuildBoxGrid(boxes, cageBounds);
  const double maxDistance2 = std::pow(OnCageTolerance * diagonal, 2);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(3 * split.NumBoundary);
  for (int n = 0; n < numNodes; ++n)
  {
    if (!onBoundary[n])
    {
      continue;
    }
    const Vector3d x = nodes.row(n).transpose();
    double best = std::numeric_limits<double>::infinity();
    int bestTriangle = -1;
    Vector3d bestBary = Vector3d::Zero();
    auto test = [&](int t)
    {
      Vector3d bary;
      const double d2 = NearestOnTriangle(x, cagePoints.row(cageTriangles(t, 0)).transpose(),
        cagePoints.row(cageTriangles(t, 1)).transpose(),
        cagePoints.row(cageTriangles(t, 2)).transpose(), bary);
      if (d2 < best)
      {
        best = d2;
        bestTriangle = t;
        bestBary = bary;
      }
    };
    const int cell = CellIndex(grid.Origin, grid.Spacing, grid.Size, x);
    if (cell >= 0)
    {
      for (int i = grid.Start[cell]; i < grid.Start[cell + 1]; ++i)
      {
        test(grid.Items[i]);
      }
    }
    if (!(best <= maxDistance2))
    {
      for (Index t = 0; t < cageTriangles.rows(); ++t) // not expected: search them all
      {
        test(static_cast<int>(t));
      }
    }
    if (!(best <= maxDistance2))
    {
      std::ostringstream msg;
      msg << "TetGen's mesh has a boundary node at (" << x.transpose()
          << ") that is not on the cage";
      return msg.str();
    }
    for (int c = 0; c < 3; ++c)
    {
      if (bestBary[c] != 0.0)
      {
        entries.emplace_back(
          split.Slot[n], cage.ToCage[cageTriangles(bestTriangle, c)], bestBary[c]);
      }
    }
  }
  boundaryValues.setFromTriplets(entries.begin(), entries.end());
  return std::string();
}

// Step 4: assembles the interior-interior and interior-boundary stiffness blocks (sized by
// the caller) and fills the valid tetrahedra's inverse Jacobians and flags.
void AssembleStiffness(const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets,
  const NodeSplit& split, std::vector<Eigen::Matrix3d>& inverseJacobians,
  std::vector<char>& validTet, Eigen::SparseMatrix<double>& kII, Eigen::SparseMatrix<double>& kIB)
{
  const Index numTets = tets.rows();
  const std::vector<char>& onBoundary = split.OnBoundary;
  std::vector<Eigen::Triplet<double>> ii, ib;
  ii.reserve(16 * numTets);
  ib.reserve(8 * numTets);
  for (Index t = 0; t < numTets; ++t)
  {
    Eigen::Matrix4d local;
    Eigen::Matrix3d inverse;
    if (TetrahedronStiffness(nodes.row(tets(t, 0)).transpose(), nodes.row(tets(t, 1)).transpose(),
          nodes.row(tets(t, 2)).transpose(), nodes.row(tets(t, 3)).transpose(), local,
          &inverse) == 0.0)
    {
      continue; // a flat tetrahedron (TetGen's quality meshes have none): skip it
    }
    validTet[t] = 1;
    inverseJacobians[t] = inverse;
    for (int a = 0; a < 4; ++a)
    {
      const int na = tets(t, a);
      if (onBoundary[na])
      {
        continue;
      }
      for (int b = 0; b < 4; ++b)
      {
        const int nb = tets(t, b);
        (onBoundary[nb] ? ib : ii).emplace_back(split.Slot[na], split.Slot[nb], local(a, b));
      }
    }
  }
  kII.setFromTriplets(ii.begin(), ii.end());
  kIB.setFromTriplets(ib.begin(), ib.end());
}

// Step 5: solves K_II H_I = -K_IB H_B, one factorisation for all k right-hand sides, into
// the numNodes x k `nodeValues`. Returns "" or the error ("aborted" when stopped).
std::string SolveNodeValues(const Eigen::SparseMatrix<double>& kII,
  const Eigen::SparseMatrix<double>& kIB, const Eigen::SparseMatrix<double>& boundaryValues,
  const NodeSplit& split, int numNodes, Index k, int threads,
  const std::function<bool(double)>& proceed, Eigen::MatrixXd& nodeValues)
{
  const std::vector<char>& onBoundary = split.OnBoundary;
  const std::vector<int>& slot = split.Slot;
  nodeValues.setZero(numNodes, k);
  const Eigen::MatrixXd boundaryDense(boundaryValues);
  Eigen::MatrixXd interiorValues;
  if (split.NumInterior > 0)
  {
    SparseCholesky solver;
    if (!solver.Compute(kII))
    {
      return "The stiffness matrix of the cage's mesh could not be factorised (it is not "
             "positive definite)";
    }
    if (!proceed(0.6))
    {
      return "aborted";
    }
    // In blocks of columns, on `threads` workers (the factor's solves are const), so that
    // progress and abort come between blocks of cage vertices: the calling thread only
    // reports them. Where the factor's solves already run on a multithreaded BLAS, one
    // worker (concurrent solves would queue for the same BLAS threads).
    const Eigen::MatrixXd rhs = -(kIB * boundaryValues);
    interiorValues.resize(rhs.rows(), rhs.cols());
    const Index columns = rhs.cols();
    constexpr Index block = 8;
    std::atomic<Index> next(0), done(0);
    std::atomic<bool> failed(false), stop(false);
    auto work = [&]()
    {
      for (Index j = block * next++; j < columns && !stop.load(); j = block * next++)
      {
        const Index width = std::min(block, columns - j);
        try
        {
          interiorValues.middleCols(j, width) =
            solver.Solve(Eigen::MatrixXd(rhs.middleCols(j, width)));
        }
        catch (const std::exception&)
        {
          interiorValues.middleCols(j, width).setConstant(
            std::numeric_limits<double>::quiet_NaN()); // out of memory: reported below
        }
        if (!interiorValues.middleCols(j, width).allFinite())
        {
          failed = true;
          stop = true;
        }
        done += width;
      }
    };
    const Index blocks = (columns + block - 1) / block;
    const int workers = SparseCholesky::ThreadedBLAS()
      ? 1
      : static_cast<int>(std::clamp<Index>(threads, 1, std::max<Index>(blocks, 1)));
    std::vector<std::thread> pool;
    for (int t = 0; t < workers; ++t)
    {
      pool.emplace_back(work);
    }
    bool aborted = false;
    while (done.load() < columns && !stop.load())
    {
      if (!proceed(0.6 + 0.35 * static_cast<double>(done.load()) / static_cast<double>(columns)))
      {
        aborted = true;
        stop = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& t : pool)
    {
      t.join();
    }
    if (failed.load())
    {
      return "The linear solve for the harmonic coordinates failed";
    }
    if (aborted)
    {
      return "aborted";
    }
  }
  for (int n = 0; n < numNodes; ++n)
  {
    if (onBoundary[n])
    {
      nodeValues.row(n) = boundaryDense.row(slot[n]);
    }
    else
    {
      nodeValues.row(n) = interiorValues.row(slot[n]);
    }
  }
  return std::string();
}

// Step 6: the locator grid over the (valid) tetrahedra's boxes, padded by the tolerance.
BoxGrid BuildLocatorGrid(
  const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets, const std::vector<char>& validTet)
{
  const Index numTets = tets.rows();
  std::vector<Box> boxes(numTets);
  Box bounds;
  for (Index t = 0; t < numTets; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      boxes[t].extend(nodes.row(tets(t, c)).transpose());
    }
    bounds.extend(boxes[t]);
    if (!validTet[t])
    {
      boxes[t].setEmpty();
      continue;
    }
    const double pad = 1e-9 * boxes[t].diagonal().norm();
    boxes[t].min().array() -= pad;
    boxes[t].max().array() += pad;
  }
  return BuildBoxGrid(boxes, bounds);
}
} // namespace

std::string HarmonicCoordinates::Build(const Eigen::MatrixX3d& vertices,
  const Eigen::MatrixX3i& triangles, const HarmonicCoordinatesOptions& options)
{
  // Whatever happens, *this holds either the new result or nothing.
  *this = HarmonicCoordinates();
  // Between steps and between right-hand sides; false from the callback stops the build.
  auto proceed = [&options](double fraction)
  { return !options.Progress || options.Progress(fraction); };
  double diagonal = 0.0;
  std::string error = ValidateCage(vertices, triangles, options, diagonal);
  if (!error.empty())
  {
    return error;
  }
  const Index k = vertices.rows();

  // Only the vertices the triangles use go to TetGen (see MakeCompactCage).
  const CompactCage cage = MakeCompactCage(vertices, triangles);

  // 1. Self-intersections: TetGen's -d check lists the intersecting facets (and, unlike the
  //    mesher, does not throw for them).
  error = CheckSelfIntersections(cage);
  if (!error.empty())
  {
    return error;
  }

  if (!proceed(0.05))
  {
    return "aborted";
  }

  // 2. The quality mesh (see MeshCage for TetGen's switches).
  tetgenio out;
  error = MeshCage(cage, options, diagonal, proceed, out);
  if (!error.empty())
  {
    return error;
  }

  // The nodes: TetGen's points that tetrahedra use, in TetGen's order.
  HarmonicCoordinates result;
  error = ExtractMesh(out, result.NodePositions, result.Tets);
  if (!error.empty())
  {
    return error;
  }
  const Eigen::MatrixX3d& nodes = result.NodePositions;
  const Eigen::MatrixX4i& tets = result.Tets;
  const Index numTets = tets.rows();
  const int numNodes = static_cast<int>(nodes.rows());

  if (!proceed(0.35))
  {
    return "aborted";
  }

  // 3. Boundary nodes (on faces that belong to one tetrahedron) and their values: the
  //    barycentric coordinates of the nearest point on the nearest cage triangle. With
  //    TetGen's Steiner points on the surface, a node lies on (one or two, when on an edge)
  //    cage triangles, and the piecewise linear boundary data is continuous.
  const NodeSplit split = SplitNodes(tets, numNodes);
  Eigen::SparseMatrix<double> boundaryValues(split.NumBoundary, k); // rows: boundary nodes
  error = ComputeBoundaryValues(nodes, split, cage, diagonal, boundaryValues);
  if (!error.empty())
  {
    return error;
  }

  if (!proceed(0.4))
  {
    return "aborted";
  }

  // 4. P1 stiffness matrix, K_ab = vol * grad(lambda_a) . grad(lambda_b), split into its
  //    interior-interior and interior-boundary blocks; and the tetrahedra's inverse
  //    Jacobians (lambda_1..3 = J^-1 (x - p_0)) for point location.
  result.InverseJacobians.assign(numTets, Eigen::Matrix3d::Zero());
  std::vector<char> validTet(numTets, 0);
  Eigen::SparseMatrix<double> kII(split.NumInterior, split.NumInterior),
    kIB(split.NumInterior, split.NumBoundary);
  AssembleStiffness(nodes, tets, split, result.InverseJacobians, validTet, kII, kIB);

  if (!proceed(0.45))
  {
    return "aborted";
  }

  // 5. Solve K_II H_I = -K_IB H_B, one factorisation for all k right-hand sides.
  try
  {
    error = SolveNodeValues(kII, kIB, boundaryValues, split, numNodes, k,
      options.Threads > 0 ? options.Threads : static_cast<int>(std::thread::hardware_concurrency()),
      proceed, result.NodeValues);
  }
  catch (const std::bad_alloc&)
  {
    error = "Not enough memory to factor the stiffness matrix of the cage's mesh (" +
      std::to_string(kII.rows()) + " unknowns); try a larger edge length";
  }
  if (!error.empty())
  {
    return error;
  }

  if (!proceed(0.95))
  {
    return "aborted";
  }

  // 6. The locator grid over the (valid) tetrahedra's boxes, padded by the tolerance.
  {
    BoxGrid grid = BuildLocatorGrid(nodes, tets, validTet);
    result.GridOrigin = grid.Origin;
    result.GridSpacing = grid.Spacing;
    std::copy(grid.Size, grid.Size + 3, result.GridSize);
    result.CellStart = std::move(grid.Start);
    result.CellTets = std::move(grid.Items);
  }

  *this = std::move(result);
  proceed(1.0);
  return std::string();
}

int HarmonicCoordinates::Locate(const Eigen::Vector3d& x, Eigen::Vector4d& barycentric) const
{
  if (this->CellStart.empty())
  {
    return -1;
  }
  const int cell = CellIndex(this->GridOrigin, this->GridSpacing, this->GridSize, x);
  if (cell < 0)
  {
    return -1;
  }
  int best = -1;
  double bestMin = -std::numeric_limits<double>::infinity();
  for (int i = this->CellStart[cell]; i < this->CellStart[cell + 1]; ++i)
  {
    const int t = this->CellTets[i];
    const Vector3d l =
      this->InverseJacobians[t] * (x - this->NodePositions.row(this->Tets(t, 0)).transpose());
    const double l0 = 1.0 - l.sum();
    const double m = std::min(l0, l.minCoeff());
    if (m >= -this->Tolerance && m > bestMin)
    {
      best = t;
      bestMin = m;
      barycentric << l0, l;
    }
  }
  return best;
}

bool HarmonicCoordinates::Evaluate(const Eigen::Vector3d& x, Eigen::VectorXd& weights) const
{
  Eigen::Vector4d lambda;
  const int t = this->Locate(x, lambda);
  if (t < 0)
  {
    return false;
  }
  weights.resize(this->NodeValues.cols());
  weights.setZero();
  for (int b = 0; b < 4; ++b)
  {
    weights += lambda[b] * this->NodeValues.row(this->Tets(t, b)).transpose();
  }
  return true;
}
} // namespace deform
