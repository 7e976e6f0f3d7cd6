// Inverse-distance-weighting (IDW) interpolation of boundary motion, summed by a tree.
//
// J. A. S. Witteveen and H. Bijl, "Explicit mesh deformation using inverse distance
// weighting interpolation", AIAA 2009-3996; the tree code follows E. Luke, E. Collins and
// E. Blades, "A fast mesh deformation method using explicit interpolation", J. Comput.
// Phys. 231 (2012) 586-601. There is no system to solve: the displacement at x is a
// weighted mean of what the boundary nodes propose for it,
//
//     d(x) = sum_i w_i(x) f_i(x) / sum_i w_i(x),
//     w_i(x) = (L / r_i)^a + (E / r_i)^b,        r_i = |x - x_i|,
//
// with the two exponents of Witteveen & Bijl (a = 3 far, b = 5 near; L the size of the
// moving nodes, the largest distance of one from their centroid; E = eta x their mean
// displacement, eta = 5, the region that follows the body nearly rigidly). Node i proposes
// the displacement its own local motion gives x, f_i(x) = D_i + (L_i - I)(x - x_i), with
// L_i the linear part of that motion (a rotation for a rigid body; the identity when only
// the displacement D_i is known). Blending those proposals instead of the bare D_i is how
// rotations are blended separately: a rigid (indeed any affine) motion of every node is
// reproduced exactly everywhere, and a body pitched by a large angle carries the cells
// near it round with it instead of shearing them. The price: far from the body its
// rotation is extrapolated (f_i grows with |x - x_i|), which distorts cells near a coarse
// pinned far field (vtkRBFDeformation's BlendRotations has the figures). At a node,
// d = D_i (interpolation).
//
// The tree (a k-d tree over the nodes, leaves of LeafSize) sums a cluster of radius rho
// whose centroid is at distance R > rho / t (t = OpeningRatio) as one term, after Barnes &
// Hut, expanded about the centroid c (e = x - c, delta_i = x_i - c, n nodes):
// - the weights, to second order (the first vanishes at the centroid): every node gets
//   the mean w~ = w(R) + [(a(a+2) s_a + b(b+2) s_b) e^T Q e / R^2 - (a s_a + b s_b) tr Q]
//   / (2 R^2 n), with Q = sum_i delta_i delta_i^T, s_a = (L/R)^a, s_b = (E/R)^b, clamped
//   to [(1 + t)^-b, (1 - t)^-b] w(R), the range each node's own weight lies in;
// - the proposals, to first order: sum_i w_i f_i = w~ sum_i f_i - q e.sum_i delta_i f_i,
//   q = w'(R) / R, the last sum from the cluster's first moments of G_i and g_i.
// So that the sum has no jump where a cluster starts to count as one, its term fades in
// smoothly between rho / R = t and 0.75 t while its children's fade out.
//
// The error, measured against the exact sum (TestInverseDistanceInterpolant: a body of
// 6000 nodes and a far field of 3000 pinned ones, 300 points around it), as a fraction of
// the largest displacement: 3e-4 at the default t = 0.3 (4e-6 at t = 0.1, 3e-3 at 0.5)
// when the nodes propose a rigid motion (linear parts given), 8e-4 (2e-5, 2e-3) with
// displacements alone; on the O-grid of Testing/Benchmarks/morph_benchmark.py, 5e-3 at
// t = 0.3 and 3e-4 at t = 0.1. It falls as about t^2.5. t = 0 sums every node exactly
// (N x k). The Jacobian is that of the sum, except for the blend factors' own slope
// (exact where no cluster is in its blend band, and for t = 0). Nodes are in any
// consistent units; the result does not depend on them.
#ifndef deform_InverseDistanceInterpolant_h
#define deform_InverseDistanceInterpolant_h

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace deform
{
struct InverseDistanceOptions
{
  double FarExponent = 3.0;     // a: the decay far from the boundary
  double NearExponent = 5.0;    // b: the decay near it (a <= b <= 12)
  double InfluenceFactor = 5.0; // eta: E = eta x the moving nodes' mean displacement
  double OpeningRatio = 0.3;    // t: a cluster is one term when its radius < t x distance
  std::size_t LeafSize = 8;     // nodes per tree leaf
};

class InverseDistanceInterpolant
{
public:
  /**
   * The boundary nodes (k x 3, k >= 1, finite) and the options: builds the tree. Returns
   * "" or a message.
   */
  std::string SetNodes(const Eigen::MatrixX3d& nodes, const InverseDistanceOptions& options);

  /**
   * The nodes' motion: displacements (k x 3) and, optionally, the linear part of each
   * node's local motion (k x 9, row i the row-major 3x3 matrix L_i; empty: the identity,
   * plain IDW of the displacements). Sums the tree's clusters. Returns "" or a message.
   */
  std::string Solve(const Eigen::MatrixX3d& displacements, const Eigen::MatrixXd& linear = {});

  /**
   * x + d(x) for n points (in: 3n, out: 3n) and, if jacobians is not null, the 3x3
   * row-major Jacobian of that map at each point (9n): the tree's sum's, but for the blend
   * factors' own slope (see above).
   */
  void MapPoints(std::size_t n, const double* in, double* out, double* jacobians) const;

  /**
   * x_i + d(x_i) at the nodes themselves (out: 3k, input order): what MapPoints gives
   * there (a node's own proposal), in O(k) instead of a sum per node.
   */
  void MapNodes(double* out) const;

  /**
   * Each node's local rotation, estimated from how its `neighbours` nearest nodes (itself
   * included) move: the rotation R minimising sum_j |R (x_j - c) - (y_j - c')|^2 over them
   * (Kabsch; y = x + D, c and c' their centroids). Returns k x 9 (row-major, input order),
   * for Solve's linear parts: a rigid motion is recovered exactly wherever a node's
   * neighbours are not collinear (there, and where nothing moves, the identity). Call
   * after SetNodes.
   */
  Eigen::MatrixXd EstimateRotations(
    const Eigen::MatrixX3d& displacements, int neighbours = 12) const;

  /** L and E of the last Solve (the nodes' units). */
  double GetLength() const { return this->Length; }
  double GetInfluence() const { return this->Influence; }
  std::size_t GetNumberOfNodes() const { return static_cast<std::size_t>(this->Nodes.rows()); }
  const InverseDistanceOptions& GetOptions() const { return this->Options; }

  /** A node of the tree over the boundary nodes. */
  struct Cluster
  {
    Eigen::Index Begin = 0, End = 0; // rows of Nodes (tree order)
    int Left = -1, Right = -1;       // children (-1: a leaf)
    double Centre[3] = { 0, 0, 0 };  // the centroid of its nodes
    double Radius = 0.0;             // the largest distance of one from it
    double Second[6] = {};           // sum of (x_i - Centre)(x_i - Centre)^T: xx yy zz xy xz yz
    // Sums over its nodes i of G_i = L_i - I and g_i = D_i - G_i x_i.
    double Linear[9] = {};
    double Constant[3] = {};
    // Their first moments about Centre: Moment[9 k + 3 r + c] = sum_i (x_i - Centre)_k
    // G_i(r, c), ConstantMoment[3 k + r] = sum_i (x_i - Centre)_k g_i(r).
    double Moment[27] = {};
    double ConstantMoment[9] = {};
    // What its nodes propose: 0 differing motions; 1 none (all pinned: only its weight
    // counts); 2 one motion (a rigid handle region: the first moments vanish).
    int Kind = 0;
    Eigen::Index Representative = 0; // a node of it
  };

private:
  int Build(Eigen::Index begin, Eigen::Index end);
  void Sum(int c);

  InverseDistanceOptions Options;
  Eigen::MatrixX3d Nodes;                  // in tree order
  std::vector<double> NodeX, NodeY, NodeZ; // the same, by coordinate (the sums' lanes)
  std::vector<Eigen::Index> Order;         // Nodes row j is input node Order[j]
  std::vector<Cluster> Clusters;           // [0]: the root
  Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor> Motion; // per node: L - I, constant
  double Length = 1.0;
  double Influence = 0.0;
  bool Moving = false;
  bool HasLinear = false; // some G_i is not zero
};
} // namespace deform

#endif
