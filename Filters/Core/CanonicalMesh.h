// A mesh in a form that does not depend on how it was numbered or cut into pieces.
//
// Filters that compute a control object from the whole of a distributed dataset (a cage
// around it, its principal axes, skinning weights on it) gather every rank's piece. Pieces
// share their boundary points and arrive in an order that depends on the partition; the
// canonical form (points sorted by position, each position once, cells renumbered and
// sorted, each once) is the same for every partition, so the result is too, and equal to
// the serial one when the serial run goes through the same form.
#ifndef DeformCanonicalMesh_h
#define DeformCanonicalMesh_h

#include <Eigen/Core>

#include <vector>

namespace deform
{

/** A mesh: n x 3 points and m x k cells of point indices (k = 3 triangles, 4 tetrahedra). */
struct CanonicalMesh
{
  Eigen::MatrixX3d Points;
  Eigen::MatrixXi Cells;
  /** For each input point, its row in Points (points at one position share a row). */
  std::vector<Eigen::Index> PointMap;
  /** For each input cell, its row in Cells (repeated cells share a row). */
  std::vector<Eigen::Index> CellMap;
};

/**
 * The canonical form of `points` (n x 3) and `cells` (m x k, indices into points; k may be
 * 0 for a point cloud): points sorted lexicographically, exact duplicates merged; each cell
 * renumbered, turned to start at its smallest point by an orientation-preserving
 * permutation (a rotation of a triangle, an even permutation of a tetrahedron), cells
 * sorted and repeated cells (the same points, in any order) kept once. Cells that use one
 * point twice after merging are kept (the caller decides).
 */
CanonicalMesh Canonicalize(const Eigen::MatrixX3d& points, const Eigen::MatrixXi& cells);

} // namespace deform

#endif
