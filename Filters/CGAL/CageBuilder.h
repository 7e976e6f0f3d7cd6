// Automatic cages: a coarse, closed, enclosing triangle cage around any input (a mesh, a
// polygon soup, a point cloud), built with CGAL.
//
// 1. Alpha wrapping with an offset: C. Portaneri, M. Rouxel-Labbe, M. Hemmer, D. Cohen-Steiner
//    and P. Alliez, "Alpha wrapping with an offset", ACM TOG 41(4) (SIGGRAPH 2022); CGAL's
//    3D Alpha Wrapping package (CGAL/alpha_wrap_3.h). It turns a soup, a non-manifold mesh or
//    a bare point set into a watertight, 2-manifold, orientable, intersection-free envelope
//    at about `Offset` from the input.
// 2. Edge-collapse simplification: CGAL's Triangulated Surface Mesh Simplification package,
//    with P. Lindstrom and G. Turk's cost and placement ("Fast and memory efficient polygonal
//    simplification", IEEE Visualization 1998; in the spirit of M. Garland and P. Heckbert,
//    "Surface simplification using quadric error metrics", SIGGRAPH 1997). Every collapse is
//    checked before it is made: its placement (Lindstrom-Turk's, else the midpoint or one of
//    the edge's ends) is accepted only if no input point changes side of the cage (the
//    winding number of the swept region old star + reversed new star is 0 there), no input
//    point gets closer than the clearance to the new triangles, no face normal turns by
//    90 degrees or more or degenerates, and no new face intersects another face of the cage
//    (exact predicates, faces found through a uniform grid). The input points are thinned to
//    a grid of representatives for the clearance test, with the clearance raised by the
//    representatives' radius, so the guarantee covers every input point.
// 3. Optional constrained Laplacian smoothing of the coarse cage (nicer handles), with the
//    same per-move checks.
// 4. Verification of the result: closed, 2-manifold, outward (positive signed volume,
//    consistently oriented), free of self-intersections
//    (CGAL::Polygon_mesh_processing::does_self_intersect), and every input point inside with
//    its clearance measured (AABB tree distance, side-of-mesh test). A wrap whose faces pass
//    closer to the input than the clearance (the faces are chords between points at the
//    offset: a coarse Alpha makes them long) is made again with half Alpha; a simplified
//    cage that fails a check is simplified again from the wrap towards more vertices (the
//    wrap itself is the last resort). Both come with a warning.
//
// VTK-free: Eigen arrays in, Eigen arrays out. CGAL's packages used here are GPL-3.0-or-later.
#ifndef deform_CageBuilder_h
#define deform_CageBuilder_h

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace deform
{
struct CageBuilderOptions
{
  /// Alpha-wrap ball size, as a fraction of the input's bounding-box diagonal: larger is
  /// coarser, fills more of the concavities, and makes the wrap's faces cut closer to the
  /// input (then it is wrapped again with half Alpha). Default 0.01.
  double Alpha = 0.01;
  /// Alpha-wrap offset, as a fraction of the bounding-box diagonal: how far the envelope
  /// sits from the input. Default 0.02.
  double Offset = 0.02;
  /// The clearance every input point must keep from the cage, as a fraction of the
  /// offset, during and after simplification (in (0, 1)). Default 0.5.
  double ClearanceFraction = 0.5;
  /// Simplify to this many cage vertices (> 0)... Default 500.
  int TargetNumberOfVertices = 500;
  /// ...or, when positive, to this fraction (0, 1] of the wrap's vertices instead.
  double ReductionRatio = 0.0;
  /// Constrained Laplacian smoothing passes over the simplified cage (0: none).
  int SmoothingIterations = 0;
};

struct CageBuilderResult
{
  Eigen::MatrixX3d Vertices; ///< k x 3 cage vertex positions
  Eigen::MatrixX3i
    Triangles; ///< f x 3 vertex indices, outward (counter-clockwise seen from outside)
  Eigen::Index WrapVertices = 0;   ///< vertices of the alpha wrap before simplification
  Eigen::Index TargetVertices = 0; ///< the vertex count aimed at
  double Diagonal = 0.0;           ///< the input's bounding-box diagonal
  double RequiredClearance = 0.0;  ///< ClearanceFraction x Offset x Diagonal (absolute)
  /// Smallest distance from an input point to the cage (absolute; negative: the largest
  /// distance of a point outside).
  double MinimumClearance = 0.0;
  bool Closed = false;
  bool Manifold = false;
  bool Outward = false; ///< positive signed volume and consistently oriented
  bool SelfIntersecting = true;
  bool EnclosesInput = false; ///< every input point strictly inside with the required clearance
  bool Valid = false;         ///< all of the above (not self-intersecting)
  std::string Error;          ///< non-empty: no cage was built, and why
  std::vector<std::string> Warnings;
};

/**
 * Builds a cage around the input.
 *
 * points:    n x 3 input positions (every one of them must end up inside the cage).
 * triangles: m x 3 indices into points, or 0 x 3 for a point cloud. Any soup: duplicated,
 *            inconsistently oriented, non-manifold, self-intersecting triangles are fine.
 *            Points that no triangle uses are wrapped too.
 * options:   see CageBuilderOptions (lengths relative to the bounding-box diagonal).
 * progress:  optional; called with a fraction in [0, 1]; returning true aborts (the result
 *            then has Error set).
 *
 * Bad input gives Error and no cage: no points, non-finite coordinates, all points at one
 * place (a cage sized relative to a zero diagonal is empty), out-of-range options.
 * Collinear or coplanar points give a thin cage (a tube or a slab about twice the offset
 * thick) and a warning. A target too small to reach within the clearance gives the coarsest
 * valid cage found and a warning.
 */
CageBuilderResult BuildCage(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const CageBuilderOptions& options,
  const std::function<bool(double)>& progress = std::function<bool(double)>());

/**
 * The closed domain around an open surface, a soup or a point cloud that a tetrahedral
 * mesher needs (for example for skinning weights): BuildCage with `options`, returning
 * only the cage when it is valid. Returns an empty string on success, otherwise the reason.
 */
std::string BuildEnclosingDomain(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const CageBuilderOptions& options, Eigen::MatrixX3d& domainVertices,
  Eigen::MatrixX3i& domainTriangles);
} // namespace deform

#endif
