// Radial basis function interpolation of displacements with a linear polynomial.
//
// M. Botsch and L. Kobbelt, "Real-Time Shape Editing using Radial Basis Functions",
// Eurographics 2005: the displacement field
//
//     d(x) = sum_j w_j phi(|x - c_j|) + p(x),   p(x) = a + B x  (linear),
//
// interpolates prescribed displacements d(c_j) = d_j at the centres c_j, with the side
// conditions sum_j w_j = 0 and sum_j w_j c_j^T = 0 (eq. 2-4 of the paper). The default
// kernel phi(r) = r^3 (triharmonic) gives C^2, fair deformations.
//
// The fit ("bind") factors the system once per set of centres; new displacements then
// cost a back-substitution (Solve), and evaluation a sum over the centres.
//
// Solving: for the dense kernels the polynomial side conditions are eliminated with a
// QR factorisation of the polynomial block P = [1 c_j^T] (k x 4): w = Q2 g, where Q2
// spans the null space of P^T, and Q2^T (Phi + s lambda I) Q2 g = Q2^T d. That projected
// matrix is definite for these conditionally positive definite kernels (negative definite
// for r, whose sign s = -1); it is factored in place by the system LAPACK's blocked
// Cholesky (dpotrf, threaded by OpenBLAS), or, where rounding made the matrix of
// clustered centres indefinite, its symmetric indefinite factorisation (dsytrf), so the
// fit needs k^2 doubles and k^3/3 operations at BLAS speed. The compactly supported
// Wendland kernel gives a sparse, positive definite kernel matrix A, factored by a sparse
// LDL^T; the polynomial part then solves through the 4 x 4 Schur complement P^T A^-1 P.
#ifndef deform_RBFInterpolant_h
#define deform_RBFInterpolant_h

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace deform
{
enum class RBFKernel
{
  Triharmonic = 0,         // phi(r) = r^3 (Botsch & Kobbelt's choice)
  Biharmonic = 1,          // phi(r) = r
  ThinPlate = 2,           // phi(r) = r^2 log r
  Gaussian = 3,            // phi(r) = exp(-(e r)^2), e = ShapeParameter
  InverseMultiquadric = 4, // phi(r) = 1 / sqrt(1 + (e r)^2)
  Wendland = 5             // phi(r) = (1 - r/R)_+^4 (4 r/R + 1), R = SupportRadius (C^2)
};

struct RBFOptions
{
  RBFKernel Kernel = RBFKernel::Triharmonic;
  double ShapeParameter = 1.0; // e, for Gaussian and InverseMultiquadric (1 / length)
  double SupportRadius = 1.0;  // R, for Wendland
  double Smoothing = 0.0;      // lambda >= 0: regularised least squares instead of interpolation
  // Centres closer than this (relative to the centres' bounding-box diagonal) are duplicates.
  double DuplicateTolerance = 1e-9;
};

/** phi(r) of `kernel`. */
double RBFValue(const RBFOptions& p, double r);

/** phi'(r) / r of `kernel` (the gradient of phi(|x - c|) is this times (x - c)); finite at r = 0.
 */
double RBFDerivativeOverR(const RBFOptions& p, double r);

/**
 * Farthest point sampling: `count` row indices of `points` (n x 3), starting from row 0,
 * each next one the point farthest from those chosen. All rows if count >= n. O(n count).
 */
std::vector<Eigen::Index> FarthestPointSample(const Eigen::MatrixX3d& points, std::size_t count);

class RBFInterpolant
{
public:
  RBFInterpolant();
  ~RBFInterpolant();
  RBFInterpolant(RBFInterpolant&&) noexcept;
  RBFInterpolant& operator=(RBFInterpolant&&) noexcept;

  /** "" if valid, else a message saying what is wrong and how to fix it. */
  static std::string Validate(const RBFOptions& p);

  /**
   * "" if `centres` (k x 3) can be fitted: at least 4, finite, spanning 3D, no two within
   * `duplicateTolerance` times their bounding-box diagonal, an extent within 1e-100 to
   * 1e100; else a message. O(k log k); Fit checks the same.
   */
  static std::string CheckCentres(const Eigen::MatrixX3d& centres, double duplicateTolerance);

  /** The most centres Fit takes (its dense system: 0.8 GiB at 10^4). */
  static constexpr std::size_t MaximumCentres = 10000;

  /**
   * Factor the interpolation system for `centres` (k x 3, one centre per row).
   * Returns "" or a message: fewer than 4 centres, coplanar centres, duplicate centres,
   * non-finite values, or a singular system. On failure the interpolant is empty.
   * `progress`, if given, is called with the fraction done (0 to 1) between the steps.
   */
  std::string Fit(const Eigen::MatrixX3d& centres, const RBFOptions& p,
    const std::function<void(double)>& progress = {});

  /**
   * Compute the weights for prescribed displacements at the centres (k x 3, row j for
   * centre j), reusing the factorisation. Returns "" or a message.
   */
  std::string Solve(const Eigen::MatrixX3d& displacements);

  /** Whether Fit succeeded. */
  bool IsFitted() const;
  /** Number of centres. */
  std::size_t GetNumberOfCentres() const;

  /**
   * Map n points: out = x + d(x). `in`, `out`: n x 3 doubles, interleaved (in == out
   * allowed). `jacobians`: null, or n x 9 doubles, row-major per point: J = I + grad d.
   * Thread-safe after Solve.
   */
  void MapPoints(std::size_t n, const double* in, double* out, double* jacobians) const;

  /** The displacement d(x) at one point. */
  Eigen::Vector3d Displacement(const Eigen::Vector3d& x) const;

  /** Weights w (k x 3) and polynomial coefficients (4 x 3: rows a, then B^T). */
  const Eigen::MatrixX3d& GetWeights() const;
  const Eigen::Matrix<double, 4, 3>& GetPolynomial() const;

private:
  struct Internals;
  std::unique_ptr<Internals> Internal;
};
} // namespace deform

#endif
