// Geometry of closed triangle cages shared by the cage coordinates: orientation, inside
// tests, nearest faces and the dense weighted sums that redeform bound points.
#ifndef deform_CageGeometry_h
#define deform_CageGeometry_h

#include <Eigen/Core>

#include <cstddef>

namespace deform
{
/**
 * Signed volume of a closed triangle mesh (positive when its faces are oriented outward).
 * vertices: n x 3; triangles: m x 3 vertex indices.
 */
double SignedVolume(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles);

/**
 * Number of edges that two triangles traverse in the same direction: 0 for a consistently
 * oriented closed manifold mesh.
 */
Eigen::Index CountInconsistentEdges(const Eigen::MatrixX3i& triangles);

/** The undirected edges of a triangle mesh that do not belong to exactly two triangles. */
struct NonManifoldEdges
{
  Eigen::Index Boundary = 0;    // edges of one triangle
  Eigen::Index NonManifold = 0; // edges of more than two
  int FirstU = -1, FirstV = -1; // the first such edge in ascending (u, v) order, u < v
  int FirstCount = 0;           // its number of triangles (0: none, the mesh is closed)
};

/** Counts the edges of `triangles` (m x 3 vertex indices) not shared by exactly two. */
NonManifoldEdges CountNonManifoldEdges(const Eigen::MatrixX3i& triangles);

/**
 * The first undirected edge of `triangles` (m x 3 vertex indices) that does not belong to
 * exactly two triangles, in ascending (u, v) order: returns its count of triangles (0 when
 * the mesh is closed and manifold in that sense) and sets u < v (CountNonManifoldEdges).
 */
int FirstNonManifoldEdge(const Eigen::MatrixX3i& triangles, int& u, int& v);

/**
 * The edges of a triangle mesh, each once: edges (E x 2 vertex indices, the smaller first)
 * and triangleEdges (m x 3): triangleEdges(t, l) is the edge from corner l to corner l + 1
 * of triangle t.
 */
void EdgeTable(
  const Eigen::MatrixX3i& triangles, Eigen::MatrixX2i& edges, Eigen::MatrixX3i& triangleEdges);

/**
 * Winding number of a closed mesh around x: the solid angles of its triangles seen from x,
 * summed, over 4 pi (A. Van Oosterom and J. Strackee, IEEE TBME 30(2), 1983). 1 inside an
 * outward-oriented cage, 0 outside (on the surface itself it is not meaningful: see
 * InsideClosedMesh).
 */
double WindingNumber(
  const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles, const Eigen::Vector3d& x);

/**
 * Squared distance from x to the triangle (a, b, c).
 */
double PointTriangleDistance2(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/**
 * Whether x is inside the closed, outward-oriented mesh: on it (within `tolerance`) counts
 * as inside, otherwise the winding number decides (it is ambiguous on the surface itself).
 */
bool InsideClosedMesh(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, double tolerance);

/**
 * The triangle nearest to x, and the squared distance to it in `distance2`.
 */
Eigen::Index NearestTriangle(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, double& distance2);

/**
 * Unit normals (m x 3) of the triangles, (p1 - p0) x (p2 - p0) normalised.
 */
Eigen::MatrixX3d TriangleNormals(
  const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles);

/**
 * The vertices in a scale-free frame: translated by the centre of their bounding box and
 * divided by its diagonal, so that they span 1 whatever their units (1e-12 or 1e100), and
 * (with `round`) rounded to multiples of 2^-40, so that the same shape in other units
 * gives (but for values on a rounding boundary) the same coordinates to the bit: for
 * meshers (TetGen, CGAL), whose output changes with the last bit of their input. The
 * diagonal falls back to the largest extent when it overflows, and to 1 when it is 0.
 * vertices: n x 3. Sets `centre` and `scale` (the diagonal; 1 when it is 0 or not finite),
 * so that vertices = normalized * scale + centre.
 */
Eigen::MatrixX3d NormalizedVertices(
  const Eigen::MatrixX3d& vertices, Eigen::RowVector3d& centre, double& scale, bool round = true);

/**
 * The first two distinct vertices used by `triangles` (m x 3) that lie within `tolerance`
 * of each other (i < j); false when there are none. O(n log n).
 */
bool FirstCoincidentVertices(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  double tolerance, Eigen::Index& i, Eigen::Index& j);

/**
 * The first two triangles (a < b) that share no vertex and cross: an edge of one passes
 * through the inside of the other, by more than `tolerance` on both sides of its plane and
 * from its edges. Touching and coplanar overlaps are not reported. false when there are
 * none. A sweep over the triangles' bounding boxes: O(m log m + pairs whose boxes meet).
 */
bool FirstSelfIntersection(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  double tolerance, Eigen::Index& a, Eigen::Index& b);

/**
 * Dense weighted sums of a table of 3-vectors, the inner loop of every bound cage:
 *
 *     out[i] = sum_j weights[i * stride + j] * (x[j], y[j], z[j]),   i < n, j < k.
 *
 * weights: n rows of k coefficients (float or double), `stride` apart; x, y, z: k values
 * each (the table as separate columns, so the loop vectorises); out: n x 3, row-major.
 * Accumulates in double.
 */
void WeightedSums(const float* weights, std::size_t n, std::size_t k, std::size_t stride,
  const double* x, const double* y, const double* z, double* out);
void WeightedSums(const double* weights, std::size_t n, std::size_t k, std::size_t stride,
  const double* x, const double* y, const double* z, double* out);
} // namespace deform

#endif
