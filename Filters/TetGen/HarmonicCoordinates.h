// Harmonic coordinates of a closed triangle cage.
//
// P. Joshi, M. Meyer, T. DeRose, B. Green and T. Sanocki, "Harmonic coordinates for
// character articulation", SIGGRAPH 2007. Coordinate h_i is the solution of Laplace's
// equation inside the cage whose boundary values are piecewise linear on the cage faces with
// h_i(p_j) = delta_ij. It is discretised with linear (P1) finite elements on a quality
// tetrahedral mesh of the cage interior from TetGen (constrained to the cage faces: -pqaM and
// -o/120; the faces may get Steiner points, whose boundary values come from the cage triangle
// they lie on), and solved with one sparse Cholesky factorisation of the interior stiffness matrix,
// with the cage vertices as right-hand sides. A point is interpolated barycentrically in the
// tetrahedron that holds it, found through a uniform grid over the tetrahedra.
//
// P1 elements reproduce linear functions exactly, so the coordinates keep the continuous
// ones' partition of unity and linear precision, up to the solver's round-off. Their
// non-negativity holds where the discrete maximum principle does, that is when no
// off-diagonal stiffness is positive (no badly obtuse dihedral angles). TetGen's meshes,
// optimised towards dihedral angles of at most 120 degrees, give it in practice but do not
// guarantee it: next to cage corners where the cage's edges meet at small angles (about 20
// degrees) a mesh can give values down to about -2e-3.
#ifndef deform_HarmonicCoordinates_h
#define deform_HarmonicCoordinates_h

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace deform
{
/** What HarmonicCoordinates::Build meshes and solves with, and how it reports progress. */
struct HarmonicCoordinatesOptions
{
  /// Target tetrahedron edge length as a fraction of the cage's bounding-box diagonal.
  /// TetGen's volume bound is that of the regular tetrahedron with this edge.
  double EdgeLength = 1.0 / 24.0;
  /// TetGen's radius-edge quality bound (-q).
  double RadiusEdgeRatio = 1.5;
  /// Called with the fraction done (0 to 1) between the steps, during TetGen's refinement
  /// (see detail::RunTetGen) and after each block of 8 cage vertices' solves; returning
  /// false stops
  /// the build, which then returns "aborted" and leaves *this empty. The sparse
  /// factorisation between 0.45 and 0.6 is silent. Called from the calling thread only.
  /// Empty: not called.
  std::function<bool(double)> Progress;
  /// Threads for the solves, a block of 8 cage vertices at a time each (0: all the
  /// hardware's); one where the factor's solves run on a multithreaded BLAS
  /// (SparseCholesky::ThreadedBLAS), since they would queue for the same BLAS threads.
  int Threads = 0;
};

class HarmonicCoordinates
{
public:
  /**
   * Meshes the inside of the cage and solves for the coordinates.
   *
   * vertices:  k x 3 cage vertex positions.
   * triangles: m x 3 vertex indices, closed and manifold (either orientation).
   * Returns an empty string on success, otherwise a message that names the problem (for a
   * cage TetGen cannot mesh, for example because it intersects itself, it says so).
   */
  std::string Build(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
    const HarmonicCoordinatesOptions& options);
  std::string Build(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
  {
    return this->Build(vertices, triangles, HarmonicCoordinatesOptions());
  }

  /// N x 3 nodes of the tetrahedral mesh.
  const Eigen::MatrixX3d& Nodes() const { return this->NodePositions; }
  /// T x 4 node indices of the tetrahedra.
  const Eigen::MatrixX4i& Tetrahedra() const { return this->Tets; }
  /// N x k: the coordinates h_i at each node (each row sums to 1).
  const Eigen::MatrixXd& NodeCoordinates() const { return this->NodeValues; }
  /// Number of cage vertices k.
  Eigen::Index NumberOfCageVertices() const { return this->NodeValues.cols(); }

  /**
   * The tetrahedron that holds x (-1 when x is outside the mesh, that is, outside the
   * cage) and x's barycentric coordinates in it. Thread-safe.
   */
  int Locate(const Eigen::Vector3d& x, Eigen::Vector4d& barycentric) const;

  /**
   * The k coordinates of x (resized), interpolated in its tetrahedron. Returns false, with
   * weights untouched, when x is outside the mesh. Thread-safe.
   */
  bool Evaluate(const Eigen::Vector3d& x, Eigen::VectorXd& weights) const;

private:
  Eigen::MatrixX3d NodePositions;
  Eigen::MatrixX4i Tets;
  Eigen::MatrixXd NodeValues;

  // Point location: a uniform grid over the mesh's bounding box; each cell lists the
  // tetrahedra whose bounding boxes overlap it.
  Eigen::Vector3d GridOrigin = Eigen::Vector3d::Zero();
  Eigen::Vector3d GridSpacing = Eigen::Vector3d::Ones();
  int GridSize[3] = { 0, 0, 0 };
  std::vector<int> CellStart; // GridSize product + 1 offsets into CellTets
  std::vector<int> CellTets;
  double Tolerance = 1e-10; // barycentric slack, so points on faces are found
  // Per tetrahedron: the inverse of [p1 - p0, p2 - p0, p3 - p0], so that its barycentric
  // coordinates 1..3 at x are InverseJacobians[t] * (x - p0) (zero for a flat one).
  std::vector<Eigen::Matrix3d> InverseJacobians;
};
} // namespace deform

#endif
