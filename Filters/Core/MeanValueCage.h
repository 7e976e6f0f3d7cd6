// Mean value coordinates of closed triangle meshes.
//
// T. Ju, S. Schaefer and J. Warren, "Mean value coordinates for closed triangular meshes",
// SIGGRAPH 2005 (after M. Floater, "Mean value coordinates", CAGD 20(1), 2003). For a
// closed, consistently oriented cage with vertices p_j, the weights w_j(x) are smooth,
// sum to 1 and reproduce linear functions: sum_j w_j(x) p_j = x, inside and outside the
// cage. This is the paper's robust evaluation (its Figure 4, also the lecture slide
// "3D Mean Value Coordinates"): a point on a vertex gets that vertex's weight 1, a point
// on a face gets the face's barycentric coordinates, and a face whose plane holds the
// point (outside the face) contributes nothing.
//
// Speed: the angle theta of each cage edge seen from x is shared by its two triangles, so
// it is computed once per edge (one atan2); the sines of the half-angle sums the paper's
// c_i need come from the half-angles' sines l/2 and cosines by the addition formulas,
// without further trigonometric calls. Many points at once (the bind) run 8 at a time, each
// step a loop over the 8 points that the compiler vectorises (AVX2 where the CPU has it),
// with the reciprocals shared so that a triangle costs one division instead of six: about
// 3x the one-point evaluation (11 against 37 us a point for a 640-triangle cage, one core);
// with gradients, forward mode written out by hand, 29 against 143 us.
#ifndef deform_MeanValueCage_h
#define deform_MeanValueCage_h

#include <Eigen/Core>

#include <cstddef>

namespace deform
{
/**
 * A cage prepared for evaluating the mean value coordinates of many points: its vertices,
 * triangles and edge table. Evaluation is const and thread-safe.
 */
class MeanValueCage
{
public:
  MeanValueCage() = default;
  /**
   * vertices:  n x 3 cage vertex positions.
   * triangles: m x 3 vertex indices of the cage's triangles, consistently oriented.
   */
  MeanValueCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles);

  /**
   * Mean value coordinates of x.
   * weights: out, n weights summing to 1 (resized).
   * epsilon: the distance (relative to the cage's size, see the paper's eps) under which x
   *          is taken to be on a vertex or on a face.
   */
  void Coordinates(
    const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon = 1e-10) const;

  /**
   * The coordinates of x and their gradients, by forward-mode differentiation of the same
   * evaluation (exact up to rounding, about 4x the cost of Coordinates).
   * weights:   out, n weights (resized), as Coordinates gives them.
   * gradients: out, n x 3 (resized): row j is the gradient of w_j at x. The rows sum to zero.
   *            Where the evaluation takes a special case (x on a vertex or a face, or in a
   *            face's plane beside it, as grid-aligned data can be), central differences
   *            with a step of 1e-5 of the cage's size instead.
   */
  void CoordinatesAndGradients(const Eigen::Vector3d& x, Eigen::VectorXd& weights,
    Eigen::MatrixX3d& gradients, double epsilon = 1e-10) const;

  /**
   * Mean value coordinates of many points at once, vectorised across points (8 at a time):
   * the same evaluation as Coordinates, with reciprocals shared differently: the same
   * values to rounding (which grows to about 1e-10 close to a face's plane). Points where
   * the paper's special cases apply (on a vertex or a face) are evaluated one by one.
   * Thread-safe; the bind's fast path.
   * points:  count x 3 query points, row-major (x0 y0 z0 x1 y1 z1 ...).
   * weights: out, count x n, row-major: the n weights of point p at weights + p * n.
   */
  void Coordinates(
    const double* points, std::size_t count, double* weights, double epsilon = 1e-10) const;

  /**
   * The coordinates and their gradients for many points at once, vectorised across points
   * like Coordinates(points, ...): forward-mode derivatives written out by hand, the same
   * values as CoordinatesAndGradients(x, ...) to rounding. Points where that takes a special
   * case (or finite differences) are evaluated one by one.
   * points:    count x 3, row-major.
   * weights:   out, count x n, row-major.
   * gradients: out, count blocks of n x 3, column-major each: d w_j / d x_c of point p at
   *            gradients[p * 3 n + c * n + j] (an Eigen::MatrixX3d's layout).
   */
  void CoordinatesAndGradients(const double* points, std::size_t count, double* weights,
    double* gradients, double epsilon = 1e-10) const;

  Eigen::Index NumberOfVertices() const { return this->Vertices.rows(); }

private:
  Eigen::MatrixX3d Vertices;
  Eigen::MatrixX3i Triangles;
  Eigen::MatrixX2i Edges;         // E x 2 vertex indices
  Eigen::MatrixX3i TriangleEdges; // m x 3: the edge opposite each corner
};

/**
 * Mean value coordinates of one point (prepares the cage each call; use MeanValueCage
 * for many points).
 *
 * vertices:  n x 3 cage vertex positions.
 * triangles: m x 3 vertex indices of the cage's triangles, consistently oriented.
 * x:         the query point.
 * weights:   out, n weights summing to 1 (resized).
 * epsilon:   as in MeanValueCage::Coordinates.
 */
void MeanValueCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon = 1e-10);
} // namespace deform

#endif
