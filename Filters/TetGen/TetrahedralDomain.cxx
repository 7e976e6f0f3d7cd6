// TetGen domains for skinning weights (see the header).
#include "TetrahedralDomain.h"

#include "CageGeometry.h"

#include "TetGenUtilities.h"

#include <tetgen.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <math.h>
#include <sstream>
#include <utility>

namespace deform
{
namespace
{
using detail::Box;
using Eigen::Index;
using Eigen::Vector3d;

// Refuse meshes larger than this (TetGen and the solvers would take far too long).
constexpr double MaxTetrahedra = 2.0e7;
// Extra points nearer the surface than this fraction of the edge length are not inserted.
constexpr double NearSurface = 1e-3;

std::string Switches(const TetrahedralDomainOptions& options, double diagonal)
{
  const double l = options.EdgeLength * diagonal;
  const double maxVolume = l * l * l / (6.0 * std::sqrt(2.0));
  char switches[128];
  std::snprintf(switches, sizeof(switches), "pq%.17ga%.17gzQ", options.RadiusEdgeRatio, maxVolume);
  return switches;
}

std::string CheckOptions(const TetrahedralDomainOptions& options)
{
  std::ostringstream msg;
  if (!(std::isfinite(options.EdgeLength) && options.EdgeLength > 0.0))
  {
    msg << "the edge length must be positive (it is " << options.EdgeLength << ")";
  }
  else if (!(std::isfinite(options.RadiusEdgeRatio) && options.RadiusEdgeRatio >= 1.1))
  {
    msg << "the radius-edge ratio must be at least 1.1 (it is " << options.RadiusEdgeRatio << ")";
  }
  return msg.str();
}

// Distances of the extra points to the surface triangles (brute force for the far ones, the
// grid for the near test): near[i] is set when extra point i is within `near` of it.
std::vector<char> NearSurfacePoints(const Eigen::MatrixX3d& points,
  const Eigen::MatrixX3i& triangles, const Eigen::MatrixX3d& extra, double near)
{
  std::vector<char> result(extra.rows(), 0);
  if (extra.rows() == 0 || triangles.rows() == 0)
  {
    return result;
  }
  std::vector<Box> boxes(triangles.rows());
  Box bounds;
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      boxes[t].extend(points.row(triangles(t, c)).transpose());
    }
    boxes[t].min().array() -= near;
    boxes[t].max().array() += near;
    bounds.extend(boxes[t]);
  }
  const detail::BoxGrid grid = detail::BuildBoxGrid(boxes, bounds);
  for (Index i = 0; i < extra.rows(); ++i)
  {
    const Vector3d x = extra.row(i).transpose();
    const int cell = detail::CellIndex(grid.Origin, grid.Spacing, grid.Size, x);
    if (cell < 0)
    {
      continue;
    }
    for (int k = grid.Start[cell]; k < grid.Start[cell + 1]; ++k)
    {
      const int t = grid.Items[k];
      Vector3d bary;
      if (detail::NearestOnTriangle(x, points.row(triangles(t, 0)).transpose(),
            points.row(triangles(t, 1)).transpose(), points.row(triangles(t, 2)).transpose(),
            bary) <= near * near)
      {
        result[i] = 1;
        break;
      }
    }
  }
  return result;
}

double DistanceToSurface(
  const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles, const Vector3d& x)
{
  double best = std::numeric_limits<double>::infinity();
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    Vector3d bary;
    best = std::min(best,
      detail::NearestOnTriangle(x, points.row(triangles(t, 0)).transpose(),
        points.row(triangles(t, 1)).transpose(), points.row(triangles(t, 2)).transpose(), bary));
  }
  return std::sqrt(best);
}

// The generalised winding number of the closed surface at x (van Oosterom and Strackee's
// solid angle per triangle, summed and divided by 4 pi): about +-1 inside, 0 outside.
double WindingNumber(
  const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles, const Vector3d& x)
{
  double total = 0.0;
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    const Vector3d a = points.row(triangles(t, 0)).transpose() - x;
    const Vector3d b = points.row(triangles(t, 1)).transpose() - x;
    const Vector3d c = points.row(triangles(t, 2)).transpose() - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * M_PI);
}

// For each row of x: the first row that coincides with it (within tol), itself if none.
std::vector<int> Representatives(const Eigen::MatrixX3d& x, double tol)
{
  const int n = static_cast<int>(x.rows());
  std::vector<int> order(n), rep(n);
  for (int i = 0; i < n; ++i)
  {
    order[i] = i;
    rep[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x(a, 0) < x(b, 0); });
  for (int a = 0; a < n; ++a)
  {
    for (int b = a + 1; b < n && x(order[b], 0) - x(order[a], 0) <= tol; ++b)
    {
      const int i = order[a], j = order[b];
      if ((x.row(i) - x.row(j)).norm() <= tol)
      {
        const int lo = std::min(rep[i], rep[j]);
        rep[std::max(i, j)] = std::min(rep[std::max(i, j)], lo);
      }
    }
  }
  for (int i = 0; i < n; ++i)
  {
    rep[i] = rep[rep[i]];
  }
  return rep;
}

// Meshes the PLC of the triangles (over `points`) as facets, with the other input points
// and the extra points inserted as isolated vertices where they are inside, not too near
// the surface and not duplicates (TetGen 1.5 extends the mesh to isolated points outside
// the facets, and crashes on some duplicates), then maps every input and extra point to
// its node.
std::string MeshPLC(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const Eigen::MatrixX3d& extra, const TetrahedralDomainOptions& options, double diagonal,
  const std::string& what, TetrahedralDomain& domain)
{
  const Index n = points.rows(), k = extra.rows();
  const double l = options.EdgeLength * diagonal;
  const double coincident = 1e-9 * diagonal;
  Eigen::MatrixX3d all(n + k, 3);
  all.topRows(n) = points;
  all.bottomRows(k) = extra;
  const std::vector<int> rep = Representatives(all, coincident);
  std::vector<char> onFacet(n + k, 0);
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      onFacet[triangles(t, c)] = 1;
    }
  }
  const std::vector<char> nearExtra = NearSurfacePoints(points, triangles, extra, NearSurface * l);
  std::vector<char> inside(n + k, 1), near(n + k, 0);
  std::vector<int> plcIndex(n + k, -1);
  Index count = 0;
  for (Index i = 0; i < n + k; ++i)
  {
    if (!onFacet[i])
    {
      near[i] = i >= n && nearExtra[i - n];
      if (rep[i] != i || near[i])
      {
        continue; // mapped after meshing
      }
      inside[i] = std::abs(WindingNumber(points, triangles, all.row(i).transpose())) > 0.5;
      if (!inside[i])
      {
        continue;
      }
    }
    plcIndex[i] = static_cast<int>(count++);
  }
  Eigen::MatrixX3d plcPoints(count, 3);
  for (Index i = 0; i < n + k; ++i)
  {
    if (plcIndex[i] >= 0)
    {
      plcPoints.row(plcIndex[i]) = all.row(i);
    }
  }
  Eigen::MatrixX3i plcTriangles(triangles.rows(), 3);
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      plcTriangles(t, c) = plcIndex[triangles(t, c)];
    }
  }

  tetgenio out;
  {
    tetgenio in;
    detail::FillPLC(plcPoints, plcTriangles, in);
    const std::string error =
      detail::RunTetGen(Switches(options, diagonal), in, out, what, options.KeepGoing);
    if (!error.empty())
    {
      return error;
    }
  }
  if (out.numberoftetrahedra <= 0 || out.numberofpoints < count || !out.tetrahedronlist ||
    out.numberofcorners < 4)
  {
    return "TetGen produced no tetrahedra for " + what;
  }
  domain.Nodes.resize(out.numberofpoints, 3);
  for (int p = 0; p < out.numberofpoints; ++p)
  {
    for (int d = 0; d < 3; ++d)
    {
      domain.Nodes(p, d) = out.pointlist[3 * p + d];
    }
  }
  domain.Tets.resize(out.numberoftetrahedra, 4);
  std::vector<char> used(out.numberofpoints, 0);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      const int p = out.tetrahedronlist[t * out.numberofcorners + c];
      if (p < 0 || p >= out.numberofpoints)
      {
        return "TetGen produced an invalid tetrahedron";
      }
      domain.Tets(t, c) = p;
      used[p] = 1;
    }
  }
  // Nearest used node to x (brute force; only for the few points that need it).
  auto nearestUsed = [&](const Vector3d& x, double& distance)
  {
    int best = -1;
    double best2 = std::numeric_limits<double>::infinity();
    for (int p = 0; p < out.numberofpoints; ++p)
    {
      if (used[p])
      {
        const double d2 = (domain.Nodes.row(p).transpose() - x).squaredNorm();
        if (d2 < best2)
        {
          best2 = d2;
          best = p;
        }
      }
    }
    distance = std::sqrt(best2);
    return best;
  };
  domain.PointNodes.assign(n + k, -1);
  domain.OutsideDistance.assign(n + k, 0.0);
  for (Index i = 0; i < n + k; ++i)
  {
    const int plc = plcIndex[rep[i]];
    if (plc >= 0 && used[plc])
    {
      domain.PointNodes[i] = plc;
      continue;
    }
    const Vector3d x = all.row(i).transpose();
    if (inside[rep[i]])
    {
      // A point at the surface (or one TetGen dropped): the nearest node, if near.
      double distance = 0.0;
      const int node = nearestUsed(x, distance);
      if (node >= 0 && distance <= ((near[i] || near[rep[i]]) ? l : coincident))
      {
        domain.PointNodes[i] = node;
        continue;
      }
    }
    domain.OutsideDistance[i] = DistanceToSurface(points, triangles, x);
  }
  return std::string();
}

double Diagonal(const Eigen::MatrixX3d& points)
{
  if (points.rows() == 0)
  {
    return 0.0;
  }
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

// The triangles of a closed manifold surface, each connected part consistently oriented
// (neighbours traverse their shared edge in opposite directions) and outwards (positive
// enclosed volume), so that the winding number is +1 inside. A cavity (a part inside
// another) would need the opposite orientation; that case is not detected.
Eigen::MatrixX3i Oriented(const Eigen::MatrixX3d& points, Eigen::MatrixX3i triangles)
{
  const Index m = triangles.rows();
  // (min, max, triangle) per edge; manifold: each undirected edge twice.
  std::vector<std::array<int, 3>> edges;
  edges.reserve(3 * m);
  for (Index t = 0; t < m; ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int u = triangles(t, c), v = triangles(t, (c + 1) % 3);
      edges.push_back({ std::min(u, v), std::max(u, v), static_cast<int>(t) });
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<int>> neighbours(m);
  for (std::size_t i = 0; i + 1 < edges.size(); i += 2)
  {
    neighbours[edges[i][2]].push_back(edges[i + 1][2]);
    neighbours[edges[i + 1][2]].push_back(edges[i][2]);
  }
  auto hasDirected = [&](Index t, int u, int v)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(t, c) == u && triangles(t, (c + 1) % 3) == v)
      {
        return true;
      }
    }
    return false;
  };
  std::vector<char> done(m, 0);
  for (Index seed = 0; seed < m; ++seed)
  {
    if (done[seed])
    {
      continue;
    }
    std::vector<int> part{ static_cast<int>(seed) };
    done[seed] = 1;
    for (std::size_t k = 0; k < part.size(); ++k)
    {
      const int t = part[k];
      for (int n : neighbours[t])
      {
        if (done[n])
        {
          continue;
        }
        // n must traverse each edge it shares with t the other way round.
        for (int c = 0; c < 3; ++c)
        {
          const int u = triangles(t, c), v = triangles(t, (c + 1) % 3);
          if (hasDirected(n, u, v))
          {
            std::swap(triangles(n, 1), triangles(n, 2));
            break;
          }
        }
        done[n] = 1;
        part.push_back(n);
      }
    }
    double volume = 0.0;
    for (int t : part)
    {
      volume += points.row(triangles(t, 0))
                  .dot(points.row(triangles(t, 1)).cross(points.row(triangles(t, 2))));
    }
    if (volume < 0.0)
    {
      for (int t : part)
      {
        std::swap(triangles(t, 1), triangles(t, 2));
      }
    }
  }
  return triangles;
}

std::string CheckSize(
  const Eigen::MatrixX3d& points, const TetrahedralDomainOptions& options, double diagonal)
{
  const Vector3d extent = (points.colwise().maxCoeff() - points.colwise().minCoeff()).transpose();
  const double l = options.EdgeLength * diagonal;
  const double estimate = extent.prod() / (l * l * l / (6.0 * std::sqrt(2.0)));
  if (estimate > MaxTetrahedra)
  {
    std::ostringstream msg;
    msg << "the edge length " << options.EdgeLength
        << " (of the bounding-box diagonal) is too small: the mesh would need up to about "
        << estimate << " tetrahedra";
    return msg.str();
  }
  return std::string();
}
} // namespace

bool IsClosedManifold(const Eigen::MatrixX3i& triangles)
{
  if (triangles.rows() == 0)
  {
    return false;
  }
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(t, c) == triangles(t, (c + 1) % 3))
      {
        return false;
      }
    }
  }
  int u = 0, v = 0;
  return FirstNonManifoldEdge(triangles, u, v) == 0;
}

std::string TetrahedralizeClosedSurface(const Eigen::MatrixX3d& points,
  const Eigen::MatrixX3i& triangles, const Eigen::MatrixX3d& extra,
  const TetrahedralDomainOptions& options, TetrahedralDomain& domain)
{
  domain = TetrahedralDomain();
  std::string error = CheckOptions(options);
  if (!error.empty())
  {
    return error;
  }
  if (!points.allFinite() || !extra.allFinite())
  {
    return "the surface or the handles have non-finite coordinates";
  }
  if (triangles.rows() == 0 || triangles.minCoeff() < 0 || triangles.maxCoeff() >= points.rows())
  {
    return "the surface has no triangles or refers to points it does not have";
  }
  if (!IsClosedManifold(triangles))
  {
    return "the surface is not closed and manifold";
  }
  const double diagonal = Diagonal(points);
  if (!(diagonal > 0.0))
  {
    return "the surface's points all coincide";
  }
  for (Index t = 0; t < triangles.rows(); ++t)
  {
    const Vector3d a = points.row(triangles(t, 0)).transpose();
    const Vector3d b = points.row(triangles(t, 1)).transpose();
    const Vector3d c = points.row(triangles(t, 2)).transpose();
    if ((b - a).cross(c - a).norm() <= 1e-12 * diagonal * diagonal)
    {
      std::ostringstream msg;
      msg << "TetGen cannot mesh the surface: triangle " << t << " is degenerate (no area)";
      return msg.str();
    }
  }
  error = CheckSize(points, options, diagonal);
  if (!error.empty())
  {
    return error;
  }
  // Self-intersections: TetGen's -d check (the mesher would crash on them, see
  // TetGenUtilities.h).
  {
    tetgenio in, out;
    detail::FillPLC(points, triangles, in);
    error = detail::RunTetGen("pdzQ", in, out, "the surface");
    if (!error.empty())
    {
      return error;
    }
    if (out.numberoftrifaces > 0)
    {
      return "TetGen cannot mesh the surface: it intersects itself (TetGen's -d check found " +
        std::to_string(out.numberoftrifaces) + " intersecting triangles)";
    }
  }
  return MeshPLC(
    points, Oriented(points, triangles), extra, options, diagonal, "the surface", domain);
}

std::string TetrahedralizeConvexHull(const Eigen::MatrixX3d& points, const Eigen::MatrixX3d& extra,
  const TetrahedralDomainOptions& options, TetrahedralDomain& domain)
{
  domain = TetrahedralDomain();
  std::string error = CheckOptions(options);
  if (!error.empty())
  {
    return error;
  }
  if (points.rows() < 4)
  {
    return "the convex hull needs at least 4 points";
  }
  if (!points.allFinite() || !extra.allFinite())
  {
    return "the points or the handles have non-finite coordinates";
  }
  const double diagonal = Diagonal(points);
  // The points must span a volume (TetGen stops on flat input).
  {
    const Eigen::RowVector3d mean = points.colwise().mean();
    const Eigen::MatrixX3d centred = points.rowwise() - mean;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
      centred.transpose() * centred / points.rows());
    if (!(diagonal > 0.0) || !(std::sqrt(std::max(0.0, eig.eigenvalues()[0])) > 1e-6 * diagonal))
    {
      return "the points are (nearly) coplanar or collinear: their convex hull has no volume";
    }
  }
  error = CheckSize(points, options, diagonal);
  if (!error.empty())
  {
    return error;
  }
  // 1. The Delaunay tetrahedralisation of the points; its boundary faces are the hull.
  Eigen::MatrixX3i hull;
  {
    // Without duplicates (TetGen 1.5 may crash on them).
    const std::vector<int> rep = Representatives(points, 1e-9 * diagonal);
    std::vector<int> unique;
    for (Index i = 0; i < points.rows(); ++i)
    {
      if (rep[i] == i)
      {
        unique.push_back(static_cast<int>(i));
      }
    }
    tetgenio in, out;
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(unique.size());
    in.pointlist = new REAL[3 * unique.size()];
    for (std::size_t i = 0; i < unique.size(); ++i)
    {
      for (int d = 0; d < 3; ++d)
      {
        in.pointlist[3 * i + d] = points(unique[i], d);
      }
    }
    error = detail::RunTetGen("zQ", in, out, "the convex hull");
    if (!error.empty())
    {
      return error;
    }
    if (out.numberoftetrahedra <= 0)
    {
      return "TetGen produced no tetrahedra for the convex hull";
    }
    std::vector<std::array<int, 4>> faces;
    faces.reserve(4 * static_cast<std::size_t>(out.numberoftetrahedra));
    for (int t = 0; t < out.numberoftetrahedra; ++t)
    {
      const int* corners = out.tetrahedronlist + t * out.numberofcorners;
      const int c[4] = { unique[corners[0]], unique[corners[1]], unique[corners[2]],
        unique[corners[3]] };
      for (int skip = 0; skip < 4; ++skip)
      {
        std::array<int, 4> f;
        int m = 0;
        for (int i = 0; i < 4; ++i)
        {
          if (i != skip)
          {
            f[m++] = c[i];
          }
        }
        std::sort(f.begin(), f.begin() + 3);
        f[3] = c[skip]; // the opposite corner, to orient the face outwards
        faces.push_back(f);
      }
    }
    std::sort(faces.begin(), faces.end());
    std::vector<std::array<int, 3>> boundary;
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
        const Vector3d a = points.row(faces[i][0]).transpose();
        const Vector3d b = points.row(faces[i][1]).transpose();
        const Vector3d c = points.row(faces[i][2]).transpose();
        const Vector3d o = points.row(faces[i][3]).transpose();
        if ((b - a).cross(c - a).dot(o - a) > 0.0)
        {
          boundary.push_back({ faces[i][0], faces[i][2], faces[i][1] });
        }
        else
        {
          boundary.push_back({ faces[i][0], faces[i][1], faces[i][2] });
        }
      }
      i = j;
    }
    hull.resize(static_cast<Index>(boundary.size()), 3);
    for (std::size_t f = 0; f < boundary.size(); ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        hull(static_cast<Index>(f), c) = boundary[f][c];
      }
    }
  }
  // 2. The quality mesh of the hull, with all points (the interior ones become isolated
  //    vertices of the PLC).
  return MeshPLC(points, hull, extra, options, diagonal, "the convex hull", domain);
}
} // namespace deform
