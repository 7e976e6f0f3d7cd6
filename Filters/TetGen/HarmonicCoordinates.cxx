// Harmonic cage coordinates: TetGen mesh of the cage interior, P1 stiffness, one sparse
// Cholesky factorisation, and a uniform grid for point location (see the header).
#include "HarmonicCoordinates.h"

#include <tetgen.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <new>
#include <sstream>
#include <utility>

namespace deform
{
namespace
{
using Eigen::Index;
using Eigen::Vector3d;
using Box = Eigen::AlignedBox3d;

// Uniform-grid limits: at most this many cells in all, and the average number of items
// (tetrahedra, triangles) per cell the grid is sized for.
constexpr double MaxGridCells = 1 << 22;
constexpr double ItemsPerCell = 1.5;
// A mesh this large would take TetGen and the solver (far) too long; refuse it up front.
constexpr double MaxTetrahedra = 2.0e7;
// Relative (to the cage's bounding-box diagonal) tolerances for coincident vertices and for
// a boundary node lying on a cage triangle.
constexpr double CoincidentTolerance = 1e-10;
constexpr double OnCageTolerance = 1e-6;
// The largest dihedral angle (degrees) TetGen's mesh optimisation aims for (its -o/ switch).
constexpr double MaxDihedralAngle = 120.0;

// A uniform grid over boxes: cell c lists Items[Start[c], Start[c + 1]).
struct BoxGrid
{
  Vector3d Origin = Vector3d::Zero();
  Vector3d Spacing = Vector3d::Ones();
  int Size[3] = { 0, 0, 0 };
  std::vector<int> Start;
  std::vector<int> Items;
};

// The cell range [lo, hi] (per axis, clamped to the grid) that box b covers.
void CellRange(const BoxGrid& grid, const Box& b, int lo[3], int hi[3])
{
  for (int d = 0; d < 3; ++d)
  {
    const double a = std::floor((b.min()[d] - grid.Origin[d]) / grid.Spacing[d]);
    const double z = std::floor((b.max()[d] - grid.Origin[d]) / grid.Spacing[d]);
    lo[d] = static_cast<int>(std::clamp(a, 0.0, grid.Size[d] - 1.0));
    hi[d] = static_cast<int>(std::clamp(z, 0.0, grid.Size[d] - 1.0));
  }
}

// The index of the cell holding x, or -1 when x is outside the grid.
int CellIndex(const Vector3d& origin, const Vector3d& spacing, const int size[3],
  const Vector3d& x)
{
  int ijk[3];
  for (int d = 0; d < 3; ++d)
  {
    const double c = std::floor((x[d] - origin[d]) / spacing[d]);
    if (!(c >= 0.0 && c < size[d])) // also false for NaN
    {
      return -1;
    }
    ijk[d] = static_cast<int>(c);
  }
  return (ijk[2] * size[1] + ijk[1]) * size[0] + ijk[0];
}

// Builds a grid over `bounds` with about ItemsPerCell boxes per cell; item i is listed in
// every cell its box (empty boxes are skipped) overlaps.
BoxGrid BuildBoxGrid(const std::vector<Box>& boxes, Box bounds)
{
  BoxGrid grid;
  // Pad, so that points on the bounds' faces fall inside the grid.
  const double pad = 1e-9 * bounds.diagonal().norm() + std::numeric_limits<double>::min();
  bounds.min().array() -= pad;
  bounds.max().array() += pad;
  const Vector3d extent = bounds.sizes();
  const double cells =
    std::clamp(static_cast<double>(boxes.size()) / ItemsPerCell, 1.0, MaxGridCells);
  // Cubic cells of edge h; each axis gets at least one cell.
  double h = std::cbrt(extent.prod() / cells);
  if (!(h > 0.0))
  {
    h = extent.maxCoeff() / std::cbrt(cells);
  }
  double n[3];
  for (int pass = 0; pass < 64; ++pass)
  {
    for (int d = 0; d < 3; ++d)
    {
      n[d] = std::clamp(std::ceil(extent[d] / h), 1.0, MaxGridCells);
    }
    if (n[0] * n[1] * n[2] <= MaxGridCells)
    {
      break;
    }
    h *= 1.1; // ceil() overshot the cap (thin boxes): coarsen a little
  }
  for (int d = 0; d < 3; ++d)
  {
    grid.Size[d] = static_cast<int>(n[d]);
    grid.Spacing[d] = extent[d] / n[d];
  }
  grid.Origin = bounds.min();

  const std::size_t numCells = static_cast<std::size_t>(grid.Size[0]) * grid.Size[1] * grid.Size[2];
  grid.Start.assign(numCells + 1, 0);
  // Two passes: count per cell, then fill.
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<int> fill;
    if (pass == 1)
    {
      for (std::size_t c = 0; c < numCells; ++c)
      {
        grid.Start[c + 1] += grid.Start[c];
      }
      grid.Items.resize(grid.Start[numCells]);
      fill.assign(grid.Start.begin(), grid.Start.end() - 1);
    }
    for (std::size_t i = 0; i < boxes.size(); ++i)
    {
      if (boxes[i].isEmpty())
      {
        continue;
      }
      int lo[3], hi[3];
      CellRange(grid, boxes[i], lo, hi);
      for (int k = lo[2]; k <= hi[2]; ++k)
      {
        for (int j = lo[1]; j <= hi[1]; ++j)
        {
          for (int l = lo[0]; l <= hi[0]; ++l)
          {
            const int c = (k * grid.Size[1] + j) * grid.Size[0] + l;
            if (pass == 0)
            {
              ++grid.Start[c + 1];
            }
            else
            {
              grid.Items[fill[c]++] = static_cast<int>(i);
            }
          }
        }
      }
    }
  }
  return grid;
}

// The point of triangle (a, b, c) nearest to p, as barycentric coordinates (non-negative,
// summing to 1); returns the squared distance.
double NearestOnTriangle(
  const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c, Vector3d& bary)
{
  // Projection onto the plane: solve the 2x2 normal equations for p - a = s (b - a) + t (c - a).
  const Vector3d e1 = b - a, e2 = c - a, r = p - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const double r1 = r.dot(e1), r2 = r.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  if (det > 0.0)
  {
    const double s = (d22 * r1 - d12 * r2) / det;
    const double t = (d11 * r2 - d12 * r1) / det;
    if (s >= 0.0 && t >= 0.0 && s + t <= 1.0)
    {
      bary = Vector3d(1.0 - s - t, s, t);
      return (r - s * e1 - t * e2).squaredNorm();
    }
  }
  // Otherwise the nearest point is on an edge.
  const Vector3d* corner[3] = { &a, &b, &c };
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
  {
    const Vector3d& u = *corner[i];
    const Vector3d& v = *corner[(i + 1) % 3];
    const Vector3d e = v - u;
    const double len2 = e.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - u).dot(e) / len2, 0.0, 1.0) : 0.0;
    const double dist2 = (p - u - s * e).squaredNorm();
    if (dist2 < best)
    {
      best = dist2;
      bary.setZero();
      bary[i] = 1.0 - s;
      bary[(i + 1) % 3] = s;
    }
  }
  return best;
}

// Fills a TetGen PLC with the cage: the points and one triangle facet per cage triangle.
void FillPLC(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles, tetgenio& in)
{
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(vertices.rows());
  in.pointlist = new REAL[3 * vertices.rows()];
  for (Index i = 0; i < vertices.rows(); ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      in.pointlist[3 * i + d] = vertices(i, d);
    }
  }
  in.numberoffacets = static_cast<int>(triangles.rows());
  in.facetlist = new tetgenio::facet[triangles.rows()];
  for (Index f = 0; f < triangles.rows(); ++f)
  {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.polygonlist = new tetgenio::polygon[1];
    facet.numberofpolygons = 1;
    tetgenio::polygon& polygon = facet.polygonlist[0];
    tetgenio::init(&polygon);
    polygon.vertexlist = new int[3];
    polygon.numberofvertices = 3;
    for (int k = 0; k < 3; ++k)
    {
      polygon.vertexlist[k] = triangles(f, k);
    }
  }
}

std::string TetGenErrorText(int code)
{
  switch (code)
  {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "it intersects itself";
    case 4:
      return "it has a very small feature (relative to TetGen's tolerance)";
    case 5:
      return "two of its faces are very close to each other";
    case 10:
      return "invalid input";
    default:
      return "unknown error";
  }
}

// Runs TetGen with the given switches; returns an empty string or what went wrong.
//
// Note: TetGen 1.5.0 (Debian's libtet1.5) frees its mesh in terminatetetgen() before it
// throws and then frees it again while the exception unwinds, so an error thrown from inside
// the mesher crashes the process before it can be caught here. Build() therefore screens the
// cage (validation, and TetGen's own -d intersection check) so that TetGen is never handed
// input it would reject; the catch clauses still serve later TetGen versions.
std::string RunTetGen(const std::string& switches, tetgenio& in, tetgenio& out)
{
  tetgenbehavior behavior;
  std::string buffer = switches; // parse_commandline wants a mutable string
  if (!behavior.parse_commandline(buffer.data()))
  {
    return "TetGen rejected the switches \"" + switches + "\"";
  }
  try
  {
    tetrahedralize(&behavior, &in, &out);
  }
  catch (int code)
  {
    return "TetGen could not mesh the cage: " + TetGenErrorText(code) + " (TetGen error " +
      std::to_string(code) + ")";
  }
  catch (const std::bad_alloc&)
  {
    return "TetGen could not mesh the cage: out of memory";
  }
  catch (const std::exception& e)
  {
    return std::string("TetGen could not mesh the cage: ") + e.what();
  }
  catch (...)
  {
    return "TetGen could not mesh the cage: unknown error";
  }
  return std::string();
}

// Checks the cage; returns an empty string or what is wrong with it, and the bounding-box
// diagonal of the vertices that the triangles use.
std::string ValidateCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const HarmonicCoordinates::Options& options, double& diagonal)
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
        msg << "Triangle " << t << " refers to vertex " << triangles(t, c)
            << ", but the cage has " << k << " vertices";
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
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * triangles.rows());
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int u = triangles(t, c), v = triangles(t, (c + 1) % 3);
      edges.emplace_back(std::min(u, v), std::max(u, v));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i])
    {
      ++j;
    }
    if (j - i != 2)
    {
      msg << "The cage is not closed and manifold: edge (" << edges[i].first << ", "
          << edges[i].second << ") belongs to " << (j - i) << " triangle"
          << (j - i == 1 ? "" : "s") << " instead of 2";
      return msg.str();
    }
    i = j;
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
  std::sort(order.begin(), order.end(),
    [&](int a, int b) { return vertices(a, 0) < vertices(b, 0); });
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
} // namespace

std::string HarmonicCoordinates::Build(const Eigen::MatrixX3d& vertices,
  const Eigen::MatrixX3i& triangles, const Options& options)
{
  // Whatever happens, *this holds either the new result or nothing.
  *this = HarmonicCoordinates();
  double diagonal = 0.0;
  std::string error = ValidateCage(vertices, triangles, options, diagonal);
  if (!error.empty())
  {
    return error;
  }
  const Index k = vertices.rows();

  // Only the vertices the triangles use go to TetGen (an unused one has a zero coordinate),
  // in their order, so that TetGen's first points, and so the first mesh nodes, are the cage
  // vertices.
  std::vector<int> toCompact(k, -1);
  std::vector<int> toCage;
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
  Eigen::MatrixX3d cagePoints(static_cast<Index>(toCage.size()), 3);
  for (std::size_t i = 0; i < toCage.size(); ++i)
  {
    cagePoints.row(static_cast<Index>(i)) = vertices.row(toCage[i]);
  }
  Eigen::MatrixX3i cageTriangles(triangles.rows(), 3);
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      cageTriangles(t, c) = toCompact[triangles(t, c)];
    }
  }

  // 1. Self-intersections: TetGen's -d check lists the intersecting facets (and, unlike the
  //    mesher, does not throw for them).
  {
    tetgenio in, out;
    FillPLC(cagePoints, cageTriangles, in);
    error = RunTetGen("pdzQ", in, out);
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
  }

  // 2. The quality mesh. -p: mesh the PLC; -q: radius-edge bound; -a: volume bound (that of
  //    the regular tetrahedron of the target edge); -o/: the largest dihedral angle that
  //    TetGen's final flips and smoothing aim for (165 degrees by default); -z: zero-based;
  //    -M: keep the cage's coplanar triangles apart, so that every boundary face lies in one
  //    cage triangle, where the boundary data is linear; -Q: quiet.
  //    -Y (keep the surface) is not used: with it TetGen 1.5 cannot refine next to the cage's
  //    large faces (the refinement points would encroach on them) and leaves the mesh as
  //    coarse as the cage. So the surface gets Steiner points, which step 3 maps onto the cage.
  //    Why -o/: the P1 solution obeys the discrete maximum principle (so the coordinates are
  //    non-negative) when no off-diagonal stiffness is positive, that is without (badly)
  //    obtuse dihedral angles; TetGen's quality bound alone leaves angles near 165 degrees.
  //    Even so the principle is not guaranteed: next to cage corners where the cage's edges
  //    meet at small angles (about 20 degrees) coordinates can dip to about -2e-3 (-2e-2
  //    without -o/).
  tetgenio out;
  {
    const double l = options.EdgeLength * diagonal;
    const double maxVolume = l * l * l / (6.0 * std::sqrt(2.0));
    char switches[128];
    std::snprintf(switches, sizeof(switches), "pq%.17ga%.17go/%gzMQ", options.RadiusEdgeRatio,
      maxVolume, MaxDihedralAngle);
    tetgenio in;
    FillPLC(cagePoints, cageTriangles, in);
    error = RunTetGen(switches, in, out);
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

  // The nodes: TetGen's points that tetrahedra use, in TetGen's order.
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
  HarmonicCoordinates result;
  result.NodePositions.resize(numNodes, 3);
  for (int p = 0; p < out.numberofpoints; ++p)
  {
    if (nodeId[p] >= 0)
    {
      for (int d = 0; d < 3; ++d)
      {
        result.NodePositions(nodeId[p], d) = out.pointlist[3 * p + d];
      }
    }
  }
  result.Tets.resize(numTets, 4);
  for (Index t = 0; t < numTets; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      result.Tets(t, c) = nodeId[out.tetrahedronlist[t * out.numberofcorners + c]];
    }
  }
  const Eigen::MatrixX3d& nodes = result.NodePositions;
  const Eigen::MatrixX4i& tets = result.Tets;

  // 3. Boundary nodes (on faces that belong to one tetrahedron) and their values: the
  //    barycentric coordinates of the nearest point on the nearest cage triangle. With
  //    TetGen's Steiner points on the surface, a node lies on (one or two, when on an edge)
  //    cage triangles, and the piecewise linear boundary data is continuous.
  std::vector<char> onBoundary(numNodes, 0);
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
      while (j < faces.size() && std::equal(faces[j].begin(), faces[j].begin() + 3,
                                   faces[i].begin()))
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
  std::vector<int> slot(numNodes); // index among the interior or among the boundary nodes
  int numInterior = 0, numBoundary = 0;
  for (int n = 0; n < numNodes; ++n)
  {
    slot[n] = onBoundary[n] ? numBoundary++ : numInterior++;
  }

  Eigen::SparseMatrix<double> boundaryValues(numBoundary, k); // rows: boundary nodes
  {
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
    entries.reserve(3 * numBoundary);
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
      auto test = [&](int t) {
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
          entries.emplace_back(slot[n], toCage[cageTriangles(bestTriangle, c)], bestBary[c]);
        }
      }
    }
    boundaryValues.setFromTriplets(entries.begin(), entries.end());
  }

  // 4. P1 stiffness matrix, K_ab = vol * grad(lambda_a) . grad(lambda_b), split into its
  //    interior-interior and interior-boundary blocks; and the tetrahedra's inverse
  //    Jacobians (lambda_1..3 = J^-1 (x - p_0)) for point location.
  result.InverseJacobians.assign(numTets, Eigen::Matrix3d::Zero());
  std::vector<char> validTet(numTets, 0);
  Eigen::SparseMatrix<double> kII(numInterior, numInterior), kIB(numInterior, numBoundary);
  {
    std::vector<Eigen::Triplet<double>> ii, ib;
    ii.reserve(16 * numTets);
    ib.reserve(8 * numTets);
    for (Index t = 0; t < numTets; ++t)
    {
      const Vector3d p0 = nodes.row(tets(t, 0)).transpose();
      Eigen::Matrix3d jacobian;
      double maxEdge2 = 0.0;
      for (int c = 1; c < 4; ++c)
      {
        jacobian.col(c - 1) = nodes.row(tets(t, c)).transpose() - p0;
        maxEdge2 = std::max(maxEdge2, jacobian.col(c - 1).squaredNorm());
      }
      const double det = jacobian.determinant();
      if (!(std::abs(det) > 1e-12 * std::pow(maxEdge2, 1.5)))
      {
        continue; // a flat tetrahedron (TetGen's quality meshes have none): skip it
      }
      validTet[t] = 1;
      const Eigen::Matrix3d inverse = jacobian.inverse();
      result.InverseJacobians[t] = inverse;
      Eigen::Matrix<double, 4, 3> gradients; // row a: grad(lambda_a)
      gradients.bottomRows<3>() = inverse;
      gradients.row(0) = -inverse.colwise().sum();
      const Eigen::Matrix4d local = (std::abs(det) / 6.0) * gradients * gradients.transpose();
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
          (onBoundary[nb] ? ib : ii).emplace_back(slot[na], slot[nb], local(a, b));
        }
      }
    }
    kII.setFromTriplets(ii.begin(), ii.end());
    kIB.setFromTriplets(ib.begin(), ib.end());
  }

  // 5. Solve K_II H_I = -K_IB H_B, one factorisation for all k right-hand sides.
  result.NodeValues.setZero(numNodes, k);
  const Eigen::MatrixXd boundaryDense(boundaryValues);
  Eigen::MatrixXd interiorValues;
  if (numInterior > 0)
  {
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> solver(kII);
    if (solver.info() != Eigen::Success)
    {
      return "The stiffness matrix of the cage's mesh could not be factorised (it is not "
             "positive definite)";
    }
    const Eigen::MatrixXd rhs = -(kIB * boundaryValues);
    interiorValues = solver.solve(rhs);
    if (solver.info() != Eigen::Success || !interiorValues.allFinite())
    {
      return "The linear solve for the harmonic coordinates failed";
    }
  }
  for (int n = 0; n < numNodes; ++n)
  {
    if (onBoundary[n])
    {
      result.NodeValues.row(n) = boundaryDense.row(slot[n]);
    }
    else
    {
      result.NodeValues.row(n) = interiorValues.row(slot[n]);
    }
  }

  // 6. The locator grid over the (valid) tetrahedra's boxes, padded by the tolerance.
  {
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
    BoxGrid grid = BuildBoxGrid(boxes, bounds);
    result.GridOrigin = grid.Origin;
    result.GridSpacing = grid.Spacing;
    std::copy(grid.Size, grid.Size + 3, result.GridSize);
    result.CellStart = std::move(grid.Start);
    result.CellTets = std::move(grid.Items);
  }

  *this = std::move(result);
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
