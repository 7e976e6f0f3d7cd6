// Free-form deformation (FFD) lattices: the VTK-free core.
//
// T. W. Sederberg and S. R. Parry, "Free-form deformation of solid geometric models",
// SIGGRAPH '86, Computer Graphics 20(4):151-160, 1986 (the trivariate Bernstein lattice);
// W. M. Hsu, J. F. Hughes and H. Kaufman, "Direct manipulation of free-form
// deformations", SIGGRAPH '92, Computer Graphics 26(2):177-184, 1992 (B-spline lattices
// and the pseudo-inverse solve that moves the lattice so that chosen points reach targets).
//
// Lattice. A parallelepiped frame with origin o and edge vectors S, T, U (the columns of
// A = [S T U]), holding (l+1) x (m+1) x (n+1) control points, each count >= 2. The rest
// control point (i, j, k) is
//
//     P_ijk = o + (i/l) S + (j/m) T + (k/n) U,
//
// stored at the flat index i + (l+1) (j + (m+1) k) (x fastest, as vtkStructuredGrid).
// A point x has the local coordinates (s, t, u) = A^-1 (x - o); it is inside the lattice
// when all three lie in [0, 1] (points on the boundary are inside).
//
// Deformation, in displacement form. With D_ijk = P'_ijk - P_ijk the control points'
// displacements (an N x 3 matrix, N = (l+1)(m+1)(n+1), row = flat index),
//
//     x' = x + sum_ijk w_ijk(s, t, u) D_ijk,      w_ijk = b_i(s) b_j(t) b_k(u),
//
// a tensor product of one 1D basis per axis (LatticeBasis, chosen per axis). D = 0 is the
// exact identity for every basis. Sederberg & Parry's eq. (1), X_ffd = sum_ijk B_i^l(s)
// B_j^m(t) B_k^n(u) P'_ijk, is the Bernstein case: by linear precision of the Bernstein
// basis (sum_i B_i^l(s) i/l = s) it equals the formula above inside the lattice.
//
// The Jacobian d x' / d x is
//
//     J = I + sum_ijk D_ijk (grad w_ijk)^T,   grad w_ijk = A^-T (dw/ds, dw/dt, dw/du)^T.
//
// Outside the lattice (LatticeOutside): Unchanged gives x' = x, J = I (Sederberg & Parry);
// Continued clamps (s, t, u) to [0, 1] and so continues the boundary's displacement
// (continuous across the boundary; the clamped directions contribute no derivative).
// Local coordinates within 1e-12 outside [0, 1] count as inside (and are clamped): that
// absorbs the rounding of A^-1 (x - o) for points on the boundary.
//
// All classes here are immutable after construction and safe to use from several threads.
#ifndef deform_LatticeDeformation_h
#define deform_LatticeDeformation_h

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace deform
{

/// The 1D basis of one lattice axis with l+1 control points (nodes i = 0..l at s = i/l).
enum class LatticeBasis
{
  /// Sederberg & Parry: the Bernstein polynomials of degree l,
  /// B_i^l(s) = C(l, i) s^i (1 - s)^(l - i). Global support (every control point
  /// moves every inside point), interpolates the end control points, linear precision.
  Bernstein = 0,
  /// Uniform (cardinal, centred) B-spline of degree d (1..5, LatticeOptions::Degree):
  /// b_i(s) = N_d(l s - i), N_d the centred cardinal B-spline (support |x| < (d+1)/2).
  /// Nodes beyond 0..l (reached within (d-1)/2 node spacings of a face) follow
  /// LatticeOptions::Border: by default their displacement continues the boundary's
  /// linearly (partition of unity and linear precision everywhere); with Border Zero they
  /// have none, and the weights sum to 1 only for l s in [(d-1)/2, l - (d-1)/2]. C^(d-1); knots at
  /// the nodes (odd d) or halfway between them (even d); d+1 nodes per axis influence a point.
  /// Cubic with Border Zero = vtkBSplineTransform's kernel with BorderMode Zero (see
  /// LatticeDeformation).
  BSpline = 1,
  /// The hat function on the nodes: linear interpolation (the B-spline of degree 1).
  Trilinear = 2
};

/// What happens to points outside the lattice (any local coordinate outside [0, 1]).
enum class LatticeOutside
{
  /// Not moved: x' = x, J = I (Sederberg & Parry). Discontinuous at the boundary
  /// wherever the boundary's displacement is not zero.
  Unchanged = 0,
  /// (s, t, u) clamped to [0, 1]: the displacement of the nearest boundary point, so the
  /// map is continuous across the boundary.
  Continued = 1
};

/// How B-splines treat the nodes beyond the lattice (degree >= 2 reaches them within
/// (d-1)/2 node spacings of a face).
enum class LatticeBorder
{
  /// The missing nodes' displacements continue the boundary's linearly,
  /// D_-q = (1 + q) D_0 - q D_1 (and likewise at the far face), folded into the weights of
  /// the two boundary nodes: partition of unity and linear precision hold on the whole
  /// lattice, and (up to cubics) a corner follows its control point. From quartics on a
  /// little negative weight folds onto the node next to the boundary.
  Extrapolated = 0,
  /// The missing nodes have zero displacement (vtkBSplineTransform's BorderMode Zero): the
  /// weights sum to less than 1 near the faces, so the deformation fades there.
  Zero = 1
};

/// A lattice: frame, resolution, bases and outside policy.
struct LatticeOptions
{
  /// o, the corner of control point (0, 0, 0).
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();
  /// A = [S T U]: column 0 is S (from P_000 to P_l00), 1 is T, 2 is U; det(A) != 0.
  Eigen::Matrix3d Axes = Eigen::Matrix3d::Identity();
  /// Control points per axis (l+1, m+1, n+1), each >= 2 (at most 64 for Bernstein).
  std::array<int, 3> Dimensions = { { 4, 4, 4 } };
  /// Basis per axis (S, T, U).
  std::array<LatticeBasis, 3> Basis = { { LatticeBasis::BSpline, LatticeBasis::BSpline,
    LatticeBasis::BSpline } };
  /// B-spline degree per axis, 1..5 (only read where Basis is BSpline).
  std::array<int, 3> Degree = { { 3, 3, 3 } };
  LatticeOutside Outside = LatticeOutside::Unchanged;
  /// Nodes beyond the lattice, for B-splines of degree >= 2.
  LatticeBorder Border = LatticeBorder::Extrapolated;
};

/// Bernstein polynomials of one degree at one parameter, by the de Casteljau-type
/// triangle B_i^r(s) = (1 - s) B_i^(r-1)(s) + s B_(i-1)^(r-1)(s) (stable, no binomials).
///
/// Inputs:
///   degree  l >= 0
///   s       parameter (any value; the polynomials are partition of unity and
///           non-negative for s in [0, 1])
/// Outputs:
///   values       l+1 doubles: values[i] = B_i^l(s) = C(l, i) s^i (1 - s)^(l - i)
///   derivatives  nullptr, or l+1 doubles: d B_i^l / ds = l (B_(i-1)^(l-1) - B_i^(l-1))
void BernsteinBasis(int degree, double s, double* values, double* derivatives);

/// The d+1 centred cardinal B-splines N_d(x - i) that are not zero at x, by the Cox-de Boor
/// recurrence on integer knots (all denominators equal the current degree).
///
/// N_d is the (d+1)-fold convolution of the unit box on [-1/2, 1/2): support (-(d+1)/2, (d+1)/2),
/// sum_i N_d(x - i) = 1 and sum_i i N_d(x - i) = x for every x (the nodes are the whole
/// integers here; the lattice drops the missing ones). Pieces are polynomials between
/// integers (odd d) or half-integers (even d); the piece containing x is the one to its
/// right (x on a knot takes the right piece). Cubic: N_3(0) = 2/3, N_3(+-1) = 1/6.
///
/// Inputs:
///   degree  d in 1..5
///   x       position in node units
/// Outputs:
///   values       d+1 doubles: values[r] = N_d(x - (first + r))
///   derivatives  nullptr, or d+1 doubles: d/dx of the same
/// Returns:
///   first, the node of values[0]: floor(x) - (d-1)/2 for odd d,
///   floor(x + 1/2) - d/2 for even d.
int CardinalBSplineBasis(int degree, double x, double* values, double* derivatives);

/// Weights of many points, in compressed rows, for evaluating the lattice repeatedly with
/// new displacements (LatticeDeformation::Bind, ApplyLatticeBinding).
struct LatticeBinding
{
  /// n+1 offsets: the entries of point p are [Offsets[p], Offsets[p+1]).
  std::vector<Eigen::Index> Offsets;
  /// Flat control point index of each entry.
  std::vector<Eigen::Index> Indices;
  /// w_ijk of each entry.
  std::vector<double> Weights;
  /// Empty, or 3 doubles per entry: grad w_ijk in world coordinates (d w / d x).
  std::vector<double> Gradients;
  /// Number of control points of the lattice that was bound.
  Eigen::Index NumberOfControlPoints = 0;
};

/// A free-form deformation lattice (see the top of this file). The displacements D are
/// passed to every evaluation, so one lattice serves any number of deformations.
///
/// Relation to vtkBSplineTransform (cubic B-spline on an image grid of coefficients):
/// for an axis-aligned frame (A = diag(spacing) * diag(l, m, n), o = the grid origin,
/// coefficients = D) and cubic B-splines on all axes, its kernel is N_3(index - node)
/// exactly as here, and its BorderMode Zero ("coefficients past edge are all zero") is
/// our "missing nodes are zero": the two agree inside the lattice. Outside they differ:
/// Zero keeps decaying smoothly over two more node spacings, while Unchanged stops at the
/// boundary and Continued clamps. BorderMode Edge (VTK's default: edge coefficients
/// repeated beyond the edge) differs even inside, within 1 node spacing of the boundary.
class LatticeDeformation
{
public:
  /// Checks parameters.
  ///
  /// Returns "" if valid, else one sentence saying what is wrong and how to fix it:
  /// non-finite Origin or Axes, a dimension below 2 (or above 64 on a Bernstein axis),
  /// a B-spline degree outside 1..5, an unknown basis or outside policy, or a degenerate
  /// frame: |det A| <= 1e-9 |S| |T| |U|.
  static std::string Validate(const LatticeOptions& p);

  /// Builds the lattice. Precondition: Validate(p).empty() (checked by assert).
  explicit LatticeDeformation(const LatticeOptions& p);

  const LatticeOptions& GetParameters() const { return Parameters; }

  /// N = (l+1)(m+1)(n+1).
  Eigen::Index GetNumberOfControlPoints() const;

  /// Flat index i + (l+1) (j + (m+1) k) of control point (i, j, k).
  Eigen::Index FlatIndex(int i, int j, int k) const;

  /// N x 3: the rest control points P_ijk, row = flat index.
  Eigen::MatrixX3d GetRestControlPoints() const;

  /// (s, t, u) = A^-1 (x - o), not clamped.
  Eigen::Vector3d LocalCoordinates(const Eigen::Vector3d& x) const;

  /// The largest number of entries Support can return: the product over the axes of
  /// l+1 (Bernstein) or min(d+1, l+1) (B-spline, trilinear: d = 1).
  int GetMaximumSupportSize() const;

  /// The control points that influence one point, with their weights.
  ///
  /// Inputs:
  ///   x  3-vector, point in world coordinates
  /// Outputs:
  ///   indices    GetMaximumSupportSize() entries (at least): flat control point indices
  ///   weights    as many doubles: w_ijk(s, t, u) (>= 0 for s, t, u in [0, 1])
  ///   gradients  nullptr, or 3 doubles per entry: grad w_ijk = d w_ijk / d x (world),
  ///              A^-T (dw/ds, dw/dt, dw/du) with the clamped directions' terms zero
  ///              (Continued); on interior knots one-sided from the right span, on
  ///              the lattice's faces one-sided from inside
  /// Returns:
  ///   the number of entries: 0 for points outside under Unchanged or non-finite points;
  ///   otherwise prod over the axes of the nodes that exist in the point's span:
  ///   (d+1)^3 for a cubic point whose four nodes per axis all exist. Entries may have
  ///   weight 0 (e.g. on a knot). x' = x + sum_e weights[e] D.row(indices[e]).
  int Support(
    const Eigen::Vector3d& x, Eigen::Index* indices, double* weights, double* gradients) const;

  /// The displacement sum_ijk w_ijk D_ijk at x, and optionally its gradient.
  ///
  /// Inputs:
  ///   x  3-vector, point in world coordinates
  ///   D  N x 3, control point displacements P' - P (row = flat index)
  /// Outputs:
  ///   gradient  nullptr, or the 3x3 displacement gradient G(r, c) = d disp_r / d x_c
  ///             (J = I + G); zero outside under Unchanged
  Eigen::Vector3d Displacement(
    const Eigen::Vector3d& x, const Eigen::MatrixX3d& D, Eigen::Matrix3d* gradient = nullptr) const;

  /// Maps one point: x + Displacement(x, D), and optionally J (3x3, J(r,c) = d x'_r / d x_c).
  Eigen::Vector3d Map(
    const Eigen::Vector3d& x, const Eigen::MatrixX3d& D, Eigen::Matrix3d* J = nullptr) const;

  /// Maps many points.
  ///
  /// Inputs:
  ///   D   N x 3 displacements
  ///   n   number of points
  ///   in  n*3 doubles, xyz interleaved
  /// Outputs:
  ///   out        n*3 doubles (out == in allowed, no other overlap)
  ///   jacobians  nullptr, or n*9 doubles, row-major per point: J(r,c) at [9p + 3r + c]
  void MapPoints(const Eigen::MatrixX3d& D, std::size_t n, const double* in, double* out,
    double* jacobians) const;

  /// Binds points: their supports, for ApplyLatticeBinding.
  ///
  /// Inputs:
  ///   n, points      n*3 doubles, xyz interleaved
  ///   withGradients  also store the weight gradients (for Jacobians)
  LatticeBinding Bind(std::size_t n, const double* points, bool withGradients) const;

  /// B (Q x N, sparse, row-major): B(q, e) = w_e(points.row(q)); rows of points outside
  /// under Unchanged are empty. B D is the displacement of every point.
  Eigen::SparseMatrix<double, Eigen::RowMajor> WeightMatrix(const Eigen::MatrixX3d& points) const;

private:
  // One axis's weights at one local coordinate: Count nodes starting at First.
  struct AxisWeights;
  void EvaluateAxis(int axis, double s, bool clamped, AxisWeights& a) const;

  LatticeOptions Parameters;
  Eigen::Matrix3d InverseAxes;          // A^-1
  Eigen::Matrix3d InverseAxesTranspose; // A^-T
};

/// Maps bound points with a sparse sum: out_p = in_p + sum_e w_e D.row(idx_e), and
/// J_p = I + sum_e D.row(idx_e)^T grad_e^T.
///
/// Inputs:
///   binding  from LatticeDeformation::Bind on these same n points
///   D        N x 3 displacements (N = binding.NumberOfControlPoints)
///   n, in    n*3 doubles, the bound points, xyz interleaved
/// Outputs:
///   out        n*3 doubles (out == in allowed)
///   jacobians  nullptr, or n*9 doubles row-major per point; requires a binding with
///              gradients (otherwise the Jacobians are left untouched and false returned)
/// Returns:
///   false if the binding does not match n or D (nothing written), or jacobians were
///   asked for without gradients; true otherwise.
bool ApplyLatticeBinding(const LatticeBinding& binding, const Eigen::MatrixX3d& D, std::size_t n,
  const double* in, double* out, double* jacobians);

/// Checks that rest control points form a regular parallelepiped lattice and recovers
/// its frame.
///
/// From the corners: o = P_000, S = P_l00 - o, T = P_0m0 - o, U = P_00n - o. Every
/// control point must lie within 1e-6 L of o + (i/l) S + (j/m) T + (k/n) U, where
/// L = sqrt(|S|^2 + |T|^2 + |U|^2) (the diagonal of a rectangular frame), and the frame
/// must have volume: |det A| > 1e-9 |S| |T| |U|.
///
/// Inputs:
///   points      N x 3, the rest control points, row = flat index (x fastest)
///   dimensions  control points per axis (l+1, m+1, n+1)
/// Outputs:
///   origin, axes  nullptr, or the recovered o and A = [S T U] (also written on failure
///                 when the corners could be read)
/// Returns:
///   "" if regular, else a message: "resolution below 2 along T ...", "control point
///   count N does not match dims ...", a non-finite point, "degenerate frame (zero
///   volume) ...", or the worst control point off its regular position and by how much.
std::string ValidateLatticeFrame(const Eigen::MatrixX3d& points,
  const std::array<int, 3>& dimensions, Eigen::Vector3d* origin = nullptr,
  Eigen::Matrix3d* axes = nullptr);

/// Result of LatticeDirectManipulation.
struct LatticeManipulationResult
{
  /// "" on success, else what is wrong (then the matrices are empty).
  std::string Message;
  /// N x 3: the new displacements D (current + the minimum-norm change).
  Eigen::MatrixX3d Displacements;
  /// N x 3: the deformed control points P + D.
  Eigen::MatrixX3d ControlPoints;
  /// Constraint errors after the solve, |c_q + (B D)_q - t_q|: root mean square and max.
  double RMSResidual = 0.0;
  double MaxResidual = 0.0;
  /// Numerical rank of B (< number of constraints for duplicate or dependent ones).
  Eigen::Index Rank = 0;
};

/// Hsu, Hughes & Kaufman's direct manipulation: moves the lattice so that chosen points
/// reach targets, with the least change of the control points.
///
/// With B (Q x N) the weight matrix of the constraints (WeightMatrix), R = T - C - B D0
/// the remaining motion, the change is the pseudo-inverse solution
///
///     dD = B^+ R   (Hsu et al. section 3: minimum |dD| among least-squares solutions),
///
/// so D = D0 + dD: every constraint reached when they are consistent (B of full row
/// rank: Q <= N, distinct points), the least-squares compromise otherwise (e.g. the mean
/// target for two constraints at one point). Solved by a complete orthogonal decomposition
/// of the dense B (pivots below 1e-10 of the largest count as zero, so nearly coincident
/// constraints act as duplicates); O(Q N min(Q, N)), fine for N and Q up to a few thousand.
///
/// Inputs:
///   lattice      the lattice
///   constraints  Q x 3, C: rest positions of the constrained points (world coordinates,
///                inside the lattice; under Continued outside points are allowed and
///                follow the clamped boundary)
///   targets      Q x 3, T: where they must go
///   current      nullptr, or N x 3, D0: the displacements to start from (zero if null)
/// Returns:
///   the new displacements and control points, the residual and rank, or a message:
///   empty constraints, mismatched counts, non-finite values, constraints outside the
///   lattice under Unchanged (they have no influence), a wrong-sized current.
LatticeManipulationResult LatticeDirectManipulation(const LatticeDeformation& lattice,
  const Eigen::MatrixX3d& constraints, const Eigen::MatrixX3d& targets,
  const Eigen::MatrixX3d* current = nullptr);

} // namespace deform

#endif
