// Tetrahedral domains for skinning weights, meshed with TetGen (Si 2015, "TetGen, a
// Delaunay-based quality tetrahedral mesh generator").
//
// - TetrahedralizeClosedSurface: the inside of a closed, manifold triangle surface
//   (TetGen -pq: constrained Delaunay, then Delaunay refinement with a radius-edge bound
//   and the volume bound of the regular tetrahedron of the target edge length).
// - TetrahedralizeConvexHull: the convex hull of a point set (open surfaces, polygon soups,
//   point clouds): the Delaunay tetrahedralisation of the points gives the hull's faces,
//   which are then meshed as above. Weights on such a domain are those of the "filled-in"
//   shape: handles influence points through the hull's volume, so parts that are far
//   apart along the surface but close across a concavity of the hull share weights
//   (a tighter envelope, e.g. an alpha-wrap cage, would fix that).
//
// In both, the input points stay mesh nodes (TetGen keeps them, with their indices), and
// the `extra` points (handle samples) are inserted as isolated vertices of the PLC, so that
// they become nodes too and constraints hold there exactly. An extra point closer to the
// surface than 1e-3 of the target edge length is not inserted (TetGen stops on such tiny
// features) but mapped to the nearest node. Extra points outside the domain map to -1
// and get their distance to the domain's surface.
#ifndef deform_TetrahedralDomain_h
#define deform_TetrahedralDomain_h

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace deform
{
struct TetrahedralDomainOptions
{
  /// Target tetrahedron edge length as a fraction of the points' bounding-box diagonal.
  double EdgeLength = 1.0 / 20.0;
  /// TetGen's radius-edge quality bound (-q), at least 1.1.
  double RadiusEdgeRatio = 1.5;
  /// Called during TetGen's quality refinement (see detail::RunTetGen); returning false
  /// stops it, and TetrahedralizeClosedSurface or TetrahedralizeConvexHull then returns
  /// "aborted". Empty: not called.
  std::function<bool()> KeepGoing;
};

struct TetrahedralDomain
{
  /// N x 3 node positions (some may belong to no tetrahedron: duplicates, outside points).
  Eigen::MatrixX3d Nodes;
  /// T x 4 node indices.
  Eigen::MatrixX4i Tets;
  /// For each input point, then each extra point: its node, or -1 when it is outside.
  std::vector<int> PointNodes;
  /// Same indexing: for points outside (PointNodes -1) their distance to the domain's
  /// boundary surface, else 0.
  std::vector<double> OutsideDistance;
};

/** Whether every (undirected) edge of the triangles belongs to exactly two of them. */
bool IsClosedManifold(const Eigen::MatrixX3i& triangles);

/**
 * Meshes the inside of a closed surface. points: n x 3; triangles: m x 3 (closed, manifold,
 * not self-intersecting; either orientation); extra: k x 3 points to make nodes.
 * Returns "" or a message (for example that TetGen cannot mesh the surface because it
 * intersects itself).
 */
std::string TetrahedralizeClosedSurface(const Eigen::MatrixX3d& points,
  const Eigen::MatrixX3i& triangles, const Eigen::MatrixX3d& extra,
  const TetrahedralDomainOptions& options, TetrahedralDomain& domain);

/** Meshes the convex hull of `points` (n x 3, spanning a volume); extra as above. */
std::string TetrahedralizeConvexHull(const Eigen::MatrixX3d& points, const Eigen::MatrixX3d& extra,
  const TetrahedralDomainOptions& options, TetrahedralDomain& domain);
} // namespace deform

#endif
