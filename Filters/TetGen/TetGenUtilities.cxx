// Shared TetGen helpers of Deform::Harmonic (see TetGenUtilities.h).
#include "TetGenUtilities.h"

#include <tetgen.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <new>

namespace deform
{
namespace detail
{
using Eigen::Index;
using Eigen::Vector3d;

namespace
{
// Uniform-grid limits: at most this many cells in all, and the average number of items
// (tetrahedra, triangles) per cell the grid is sized for.
constexpr double MaxGridCells = 1 << 22;
constexpr double ItemsPerCell = 1.5;
} // namespace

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
int CellIndex(const Vector3d& origin, const Vector3d& spacing, const int size[3], const Vector3d& x)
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

namespace
{
// TetGen's quality callback is a plain function: the caller's check lives in these.
struct TetGenStopped
{
};
thread_local const std::function<bool()>* KeepGoing = nullptr;
thread_local long CallsSinceClock = 0;
thread_local std::chrono::steady_clock::time_point LastCheck;

bool CheckBetweenTetrahedra(REAL*, REAL*, REAL*, REAL*, REAL*, REAL)
{
  if (KeepGoing && ++CallsSinceClock >= 1024)
  {
    CallsSinceClock = 0;
    const auto now = std::chrono::steady_clock::now();
    if (now - LastCheck > std::chrono::milliseconds(200))
    {
      LastCheck = now;
      if (!(*KeepGoing)())
      {
        throw TetGenStopped();
      }
    }
  }
  return false; // never unsuitable: TetGen's own quality and volume tests decide
}
} // namespace

std::string RunTetGen(const std::string& switches, tetgenio& in, tetgenio& out,
  const std::string& what, const std::function<bool()>& keepGoing)
{
  if (!keepGoing)
  {
    return RunTetGen(switches, in, out, what);
  }
  KeepGoing = &keepGoing;
  CallsSinceClock = 0;
  // The first check comes after the first 1024 refinement calls, the later ones 0.2 s apart.
  LastCheck = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  in.tetunsuitable = CheckBetweenTetrahedra;
  std::string result;
  try
  {
    result = RunTetGen(switches, in, out, what);
  }
  catch (const TetGenStopped&)
  {
    result = "aborted";
  }
  in.tetunsuitable = nullptr;
  KeepGoing = nullptr;
  if (!keepGoing())
  {
    result = "aborted"; // asked during a step without the hook
  }
  return result;
}

std::string RunTetGen(
  const std::string& switches, tetgenio& in, tetgenio& out, const std::string& what)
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
    return "TetGen could not mesh " + what + ": " + TetGenErrorText(code) + " (TetGen error " +
      std::to_string(code) + ")";
  }
  catch (const std::bad_alloc&)
  {
    return "TetGen could not mesh " + what + ": out of memory";
  }
  catch (const std::exception& e)
  {
    return std::string("TetGen could not mesh " + what + ": ") + e.what();
  }
  catch (const TetGenStopped&)
  {
    throw; // the caller's stop (RunTetGen with keepGoing), not a TetGen error
  }
  catch (...)
  {
    return "TetGen could not mesh " + what + ": unknown error";
  }
  return std::string();
}
} // namespace detail
} // namespace deform
