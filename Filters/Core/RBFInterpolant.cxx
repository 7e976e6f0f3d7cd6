#include "RBFInterpolant.h"

#include "DeformSIMD.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <type_traits>
#include <unordered_map>
#include <vector>

// LAPACK (the system's, OpenBLAS on Debian): the blocked, threaded symmetric indefinite
// (Bunch-Kaufman) factorisation. The trailing
// arguments are the hidden lengths of the character arguments (gfortran's convention).
extern "C"
{
  void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);
  void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
    double* b, const int* ldb, int* info, std::size_t);
  void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
    const int* lwork, int* info, std::size_t);
  void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
    const int* ipiv, double* b, const int* ldb, int* info, std::size_t);
}

namespace
{
// Factors the n x n symmetric positive definite block at `a` (column-major, leading
// dimension lda; lower triangle read) into L L^T in place. False if not positive definite.
bool CholeskyInPlace(double* a, long long n, long long lda)
{
  const int nn = static_cast<int>(n), ld = static_cast<int>(lda);
  int info = 0;
  dpotrf_("L", &nn, a, &ld, &info, 1);
  return info == 0;
}

// Solves L L^T X = B in place for the factor of CholeskyInPlace; B is n x nrhs at `b`.
void CholeskySolveInPlace(
  const double* a, long long n, long long lda, double* b, long long ldb, long long nrhs)
{
  const int nn = static_cast<int>(n), ld = static_cast<int>(lda), lb = static_cast<int>(ldb),
            r = static_cast<int>(nrhs);
  int info = 0;
  dpotrs_("L", &nn, &r, a, &ld, b, &lb, &info, 1);
}

// Factors the n x n symmetric block at `a` (lower triangle) into L D L^T with Bunch-Kaufman
// pivoting, in place. False if it is singular.
bool IndefiniteInPlace(double* a, long long n, long long lda, int* pivots)
{
  const int nn = static_cast<int>(n), ld = static_cast<int>(lda);
  int info = 0, query = -1;
  double size = 0.0;
  dsytrf_("L", &nn, a, &ld, pivots, &size, &query, &info, 1);
  int lwork = std::max(1, static_cast<int>(size));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dsytrf_("L", &nn, a, &ld, pivots, work.data(), &lwork, &info, 1);
  if (info != 0)
  {
    return false;
  }
  // The 1 x 1 pivots' spread: beyond 1e16 the factor is noise.
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (long long i = 0; i < n; ++i)
  {
    const double d = std::abs(a[i * lda + i]);
    if (pivots[i] > 0)
    {
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  }
  return !(hi > 0) || lo > 1e-16 * hi;
}

void IndefiniteSolveInPlace(const double* a, long long n, long long lda, const int* pivots,
  double* b, long long ldb, long long nrhs)
{
  const int nn = static_cast<int>(n), ld = static_cast<int>(lda), lb = static_cast<int>(ldb),
            r = static_cast<int>(nrhs);
  int info = 0;
  dsytrs_("L", &nn, &r, a, &ld, pivots, b, &lb, &info, 1);
}

// (RBFInterpolant::MaximumCentres: 10^4 is 0.8 GiB of matrix and about 6 s of factorisation.)
constexpr long long DenseLimit = static_cast<long long>(deform::RBFInterpolant::MaximumCentres);
}

namespace deform
{
namespace
{
// Kernels as small structs so the evaluation loops inline them. Each gives phi(r) and
// phi'(r) / r, both finite at r = 0.
struct Triharmonic
{
  double Phi(double r) const { return r * r * r; }
  double DOverR(double r) const { return 3.0 * r; }
};
struct Biharmonic
{
  double Phi(double r) const { return r; }
  double DOverR(double r) const { return r > 0 ? 1.0 / r : 0.0; }
};
struct ThinPlate
{
  double Phi(double r) const { return r > 0 ? r * r * std::log(r) : 0.0; }
  double DOverR(double r) const { return r > 0 ? 2.0 * std::log(r) + 1.0 : 0.0; }
};
struct Gaussian
{
  double E2;
  double Phi(double r) const { return std::exp(-E2 * r * r); }
  double DOverR(double r) const { return -2.0 * E2 * std::exp(-E2 * r * r); }
};
struct InverseMultiquadric
{
  double E2;
  double Phi(double r) const { return 1.0 / std::sqrt(1.0 + E2 * r * r); }
  double DOverR(double r) const
  {
    const double q = 1.0 / std::sqrt(1.0 + E2 * r * r);
    return -E2 * q * q * q;
  }
};
struct Wendland
{
  double InvR;
  double Phi(double r) const
  {
    const double t = r * InvR;
    if (t >= 1.0)
    {
      return 0.0;
    }
    const double u = 1.0 - t;
    return u * u * u * u * (4.0 * t + 1.0);
  }
  double DOverR(double r) const
  {
    const double t = r * InvR;
    if (t >= 1.0)
    {
      return 0.0;
    }
    const double u = 1.0 - t;
    return -20.0 * InvR * InvR * u * u * u;
  }
};

// Sign s of the definite part of the projected kernel matrix (smoothing adds s lambda I).
double KernelSign(RBFKernel k)
{
  return k == RBFKernel::Biharmonic ? -1.0 : 1.0;
}

template <typename F>
auto WithKernel(const RBFOptions& p, F&& f)
{
  switch (p.Kernel)
  {
    case RBFKernel::Biharmonic:
      return f(Biharmonic{});
    case RBFKernel::ThinPlate:
      return f(ThinPlate{});
    case RBFKernel::Gaussian:
      return f(Gaussian{ p.ShapeParameter * p.ShapeParameter });
    case RBFKernel::InverseMultiquadric:
      return f(InverseMultiquadric{ p.ShapeParameter * p.ShapeParameter });
    case RBFKernel::Wendland:
      return f(Wendland{ 1.0 / p.SupportRadius });
    case RBFKernel::Triharmonic:
    default:
      return f(Triharmonic{});
  }
}

// A uniform grid over the centres with cells of the Wendland support radius: the centres
// that can reach a point lie in its cell and the 26 around it.
struct CentreGrid
{
  double Cell = 1.0;
  std::unordered_map<std::int64_t, std::vector<int>> Cells;

  static std::int64_t Key(std::int64_t i, std::int64_t j, std::int64_t k)
  {
    return (i & 0x1FFFFF) | ((j & 0x1FFFFF) << 21) | ((k & 0x1FFFFF) << 42);
  }
  // Clamped to +-2^52: a tiny radius (or far centres) must not overflow the index (keys
  // wrap anyway; a shared cell only adds neighbours, whose distances are still checked).
  std::int64_t Index(double x) const
  {
    const double q = std::floor(x / this->Cell);
    return static_cast<std::int64_t>(std::max(-4.5e15, std::min(4.5e15, q)));
  }

  void Build(const Eigen::MatrixX3d& c, double cell)
  {
    this->Cell = cell;
    this->Cells.clear();
    for (int j = 0; j < c.rows(); ++j)
    {
      this->Cells[Key(this->Index(c(j, 0)), this->Index(c(j, 1)), this->Index(c(j, 2)))].push_back(
        j);
    }
  }

  template <typename Visit>
  void ForNeighbours(const double x[3], Visit&& visit) const
  {
    const std::int64_t i0 = this->Index(x[0]), j0 = this->Index(x[1]), k0 = this->Index(x[2]);
    for (std::int64_t i = i0 - 1; i <= i0 + 1; ++i)
    {
      for (std::int64_t j = j0 - 1; j <= j0 + 1; ++j)
      {
        for (std::int64_t k = k0 - 1; k <= k0 + 1; ++k)
        {
          auto found = this->Cells.find(Key(i, j, k));
          if (found != this->Cells.end())
          {
            for (int c : found->second)
            {
              visit(c);
            }
          }
        }
      }
    }
  }
};
} // namespace

struct RBFInterpolant::Internals
{
  RBFOptions P;
  Eigen::MatrixX3d Centres;
  Eigen::RowVector3d Mean = Eigen::RowVector3d::Zero(); // polynomial basis: (x - Mean) / Scale
  double Scale = 1.0;
  bool Fitted = false;
  bool Solved = false;

  // Dense kernels.
  Eigen::HouseholderQR<Eigen::MatrixXd> QR; // of the polynomial block (k x 4)
  // Q^T (Phi + s lambda I) Q (k x k), its trailing block overwritten by the L L^T or
  // L D L^T factor (lower) of s Q2^T (Phi + s lambda I) Q2.
  Eigen::MatrixXd A;
  Eigen::Matrix<double, 4, Eigen::Dynamic> Top; // Q1^T (Phi + s lambda I) (4 x k)
  std::vector<int> Pivots; // empty: a Cholesky factor; else the Bunch-Kaufman factor's
  // Wendland: A is sparse and positive definite; the polynomial goes through the 4 x 4
  // Schur complement S = P^T A^-1 P.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> Sparse;
  Eigen::MatrixXd AinvP;                   // A^-1 P (k x 4)
  Eigen::FullPivLU<Eigen::Matrix4d> Schur; // of S
  Eigen::MatrixXd Basis;                   // P (k x 4)
  CentreGrid Grid;

  // Solution.
  Eigen::MatrixX3d W;
  Eigen::Matrix<double, 4, 3> Poly = Eigen::Matrix<double, 4, 3>::Zero(); // unscaled: a; G^T
  // Structure of arrays for the evaluation loops.
  std::vector<double> Cx, Cy, Cz, Wx, Wy, Wz;

  bool IsSparse() const { return this->P.Kernel == RBFKernel::Wendland; }
};

double RBFValue(const RBFOptions& p, double r)
{
  return WithKernel(p, [r](auto kernel) { return kernel.Phi(r); });
}

double RBFDerivativeOverR(const RBFOptions& p, double r)
{
  return WithKernel(p, [r](auto kernel) { return kernel.DOverR(r); });
}

std::vector<Eigen::Index> FarthestPointSample(const Eigen::MatrixX3d& points, std::size_t count)
{
  const Eigen::Index n = points.rows();
  std::vector<Eigen::Index> chosen;
  if (count >= static_cast<std::size_t>(n))
  {
    chosen.resize(n);
    std::iota(chosen.begin(), chosen.end(), 0);
    return chosen;
  }
  if (count == 0 || n == 0)
  {
    return chosen;
  }
  Eigen::VectorXd distance = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  Eigen::Index next = 0;
  while (chosen.size() < count)
  {
    chosen.push_back(next);
    const Eigen::RowVector3d c = points.row(next);
    distance = distance.cwiseMin((points.rowwise() - c).rowwise().squaredNorm());
    distance.maxCoeff(&next);
  }
  return chosen;
}

RBFInterpolant::RBFInterpolant()
  : Internal(new Internals)
{
}
RBFInterpolant::~RBFInterpolant() = default;
RBFInterpolant::RBFInterpolant(RBFInterpolant&&) noexcept = default;
RBFInterpolant& RBFInterpolant::operator=(RBFInterpolant&&) noexcept = default;

std::string RBFInterpolant::Validate(const RBFOptions& p)
{
  const int k = static_cast<int>(p.Kernel);
  if (k < 0 || k > static_cast<int>(RBFKernel::Wendland))
  {
    return "Unknown kernel; choose Triharmonic, Biharmonic, ThinPlate, Gaussian, "
           "InverseMultiquadric or Wendland.";
  }
  if ((p.Kernel == RBFKernel::Gaussian || p.Kernel == RBFKernel::InverseMultiquadric) &&
    !(p.ShapeParameter > 0 && std::isfinite(p.ShapeParameter)))
  {
    return "The shape parameter must be positive and finite (it is 1 / the kernel's width).";
  }
  if (p.Kernel == RBFKernel::Wendland && !(p.SupportRadius > 0 && std::isfinite(p.SupportRadius)))
  {
    return "The support radius of the Wendland kernel must be positive and finite.";
  }
  if (!(p.Smoothing >= 0 && std::isfinite(p.Smoothing)))
  {
    return "Smoothing must be zero (exact interpolation) or positive.";
  }
  if (!(p.DuplicateTolerance >= 0 && std::isfinite(p.DuplicateTolerance)))
  {
    return "The duplicate tolerance must be zero or positive.";
  }
  return std::string();
}

std::string RBFInterpolant::CheckCentres(const Eigen::MatrixX3d& centres, double duplicateTolerance)
{
  const Eigen::Index k = centres.rows();
  if (k < 4)
  {
    std::ostringstream msg;
    msg << "There are " << k << " centres; a linear polynomial needs at least 4 that do not "
        << "lie on one plane. Add centres (pinned points count).";
    return msg.str();
  }
  if (!centres.allFinite())
  {
    return "The centres have non-finite (NaN or infinite) coordinates.";
  }

  // Duplicates: sweep along x over the centres sorted by x.
  const Eigen::RowVector3d lo = centres.colwise().minCoeff();
  const Eigen::RowVector3d hi = centres.colwise().maxCoeff();
  const double diagonal = (hi - lo).stableNorm(); // (no overflow of the squares)
  if (diagonal > 1e100 || (diagonal > 0 && diagonal < 1e-100))
  {
    std::ostringstream msg;
    msg << "The centres span " << diagonal << "; the kernels and their fit (r^3 and its "
        << "products) overflow or underflow beyond 1e100 or below 1e-100. Rescale the data "
        << "and the centres.";
    return msg.str();
  }
  const double tolerance = duplicateTolerance * (diagonal > 0 ? diagonal : 1.0);
  {
    std::vector<Eigen::Index> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
      [&](Eigen::Index a, Eigen::Index b) { return centres(a, 0) < centres(b, 0); });
    for (Eigen::Index a = 0; a < k; ++a)
    {
      for (Eigen::Index b = a + 1;
           b < k && centres(order[b], 0) - centres(order[a], 0) <= tolerance; ++b)
      {
        if ((centres.row(order[a]) - centres.row(order[b])).norm() <= tolerance)
        {
          std::ostringstream msg;
          const Eigen::Index i = std::min(order[a], order[b]), j = std::max(order[a], order[b]);
          msg << "Centres " << i << " and " << j << " coincide (within " << duplicateTolerance
              << " of the centres' extent); remove one of them, or "
              << "give each position one target.";
          return msg.str();
        }
      }
    }
  }

  // Whether they span 3D: the rank of the polynomial block [1, (c - mean) / extent].
  Eigen::MatrixXd P(k, 4);
  P.col(0).setOnes();
  P.rightCols(3) = (centres.rowwise() - centres.colwise().mean()) / (diagonal > 0 ? diagonal : 1.0);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(P);
  if (qr.matrixQR().diagonal().head(4).cwiseAbs().minCoeff() < 1e-10 * std::sqrt(double(k)))
  {
    return "The centres lie on one plane (or line); a linear polynomial needs 4 centres that "
           "span 3D. Add a centre off that plane.";
  }
  return std::string();
}

namespace
{
// Why Fit cannot fit `centres` with `p`: invalid options, centres it cannot fit, or more
// centres than the dense fit takes; or "".
std::string FitProblem(const Eigen::MatrixX3d& centres, const RBFOptions& p)
{
  std::string problem = RBFInterpolant::Validate(p);
  if (!problem.empty())
  {
    return problem;
  }
  problem = RBFInterpolant::CheckCentres(centres, p.DuplicateTolerance);
  if (!problem.empty())
  {
    return problem;
  }
  const Eigen::Index k = centres.rows();
  // The fit is dense: (k + 4)^2 doubles and about k^3 operations.
  if (k > DenseLimit)
  {
    std::ostringstream msg;
    const double bytes = 8.0 * double(k + 4) * double(k + 4);
    msg << "There are " << k << " centres; the dense fit would take "
        << bytes / (1024.0 * 1024.0 * 1024.0) << " GiB and about " << double(k) * k * k / 3
        << " operations, beyond the " << DenseLimit << " centres it fits. Use the greedy "
        << "method (it selects the centres it needs), or fewer centres.";
    return msg.str();
  }
  return std::string();
}

// The Wendland kernel matrix of the centres plus s lambda I (`sign` s), sparse: the pairs
// that `grid` finds within the support radius.
Eigen::SparseMatrix<double> SparseKernelMatrix(
  const CentreGrid& grid, const Eigen::MatrixX3d& centres, const RBFOptions& p, double sign)
{
  const Eigen::Index k = centres.rows();
  std::vector<Eigen::Triplet<double>> entries;
  const Wendland kernel{ 1.0 / p.SupportRadius };
  for (Eigen::Index i = 0; i < k; ++i)
  {
    const double x[3] = { centres(i, 0), centres(i, 1), centres(i, 2) };
    grid.ForNeighbours(x,
      [&](int j)
      {
        const double r = (centres.row(i) - centres.row(j)).norm();
        const double v = kernel.Phi(r) + (i == j ? sign * p.Smoothing : 0.0);
        if (v != 0.0)
        {
          entries.emplace_back(static_cast<int>(i), j, v);
        }
      });
  }
  Eigen::SparseMatrix<double> system(k, k);
  system.setFromTriplets(entries.begin(), entries.end());
  return system;
}

// The kernel matrix, then Q^T (Phi + s lambda I) Q in place in `A` (k x k; `sign` s, Q of
// `qr`, the polynomial block's), its trailing (k - 4)^2 block times s, and `top` =
// Q1^T (Phi + s lambda I). `separation` gets the smallest squared distance between centres.
void ProjectKernelMatrix(const Eigen::MatrixX3d& centres, const RBFOptions& p, double sign,
  const Eigen::HouseholderQR<Eigen::MatrixXd>& qr, Eigen::MatrixXd& A,
  Eigen::Matrix<double, 4, Eigen::Dynamic>& top, double& separation)
{
  const Eigen::Index k = centres.rows();
  A.resize(k, k);
  WithKernel(p,
    [&](auto kernel)
    {
      // Whole columns (each entry twice, contiguous, vectorised) rather than one
      // triangle and a strided transpose.
      for (Eigen::Index j = 0; j < k; ++j)
      {
        const double xj = centres(j, 0), yj = centres(j, 1), zj = centres(j, 2);
        const double* cx = centres.col(0).data();
        const double* cy = centres.col(1).data();
        const double* cz = centres.col(2).data();
        double* column = A.col(j).data();
        double nearest = std::numeric_limits<double>::infinity();
#pragma omp simd reduction(min : nearest)
        for (Eigen::Index i = 0; i < k; ++i)
        {
          const double dx = cx[i] - xj, dy = cy[i] - yj, dz = cz[i] - zj;
          const double r2 = dx * dx + dy * dy + dz * dz;
          column[i] = kernel.Phi(std::sqrt(r2));
          nearest = std::min(nearest, i == j ? std::numeric_limits<double>::infinity() : r2);
        }
        separation = std::min(separation, nearest);
      }
      return 0;
    });
  A.diagonal().array() += sign * p.Smoothing;
  // Q = H0 H1 H2 H3 = I - V T V^T (the compact WY form of the 4 reflections), so
  // Q^T A Q is A minus two rank-4 products: three passes over A at GEMM speed.
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(k, 4);
  Eigen::Matrix4d T = Eigen::Matrix4d::Zero();
  for (int c = 0; c < 4; ++c)
  {
    V(c, c) = 1.0;
    V.col(c).tail(k - c - 1) = qr.matrixQR().col(c).tail(k - c - 1);
    const double tau = qr.hCoeffs()[c];
    T(c, c) = tau;
    if (c > 0)
    {
      const Eigen::VectorXd w = V.leftCols(c).transpose() * V.col(c);
      T.col(c).head(c) = -tau * (T.topLeftCorner(c, c) * w);
    }
  }
  const Eigen::MatrixXd Y = V.transpose() * A;            // V^T A (4 x k)
  const Eigen::MatrixXd TY = T.transpose() * Y;           // Q^T A = A - V TY
  top = A.topRows(4) - V.topRows(4) * TY;                 // Q1^T A
  const Eigen::MatrixXd M = Y.transpose() - V * (TY * V); // (Q^T A) V (k x 4)
  A.noalias() -= V * TY;
  A.noalias() -= M * (T * V.transpose());
  if (sign < 0 && k > 4)
  {
    A.bottomRightCorner(k - 4, k - 4) *= -1.0;
  }
}

// The Cholesky factor of the trailing (k - 4)^2 block of the projected `A` (k x k, k > 4),
// in place, where it can succeed. False if it was not tried (`kernel` r^3 on centres
// clustered at `separation`, squared, for their extent `diagonal`), failed, or is noise:
// then A must be projected again.
bool TryCholesky(Eigen::MatrixXd& A, RBFKernel kernel, double separation, double diagonal)
{
  const Eigen::Index k = A.rows();
  const Eigen::Index m = k - 4;
  // It fails where the conditioning, about (extent / separation)^3 for r^3, reaches
  // 1 / (k eps): then r^3 does not try it (a failure costs most of a factorisation).
  // Measured on mesh boundary nodes (Testing/Benchmarks/morph_benchmark.py), with a
  // margin of 4 on the separation.
  const double largest = A.bottomRightCorner(m, m).diagonal().cwiseAbs().maxCoeff();
  const double clustered =
    0.25 * std::cbrt(static_cast<double>(k) * std::numeric_limits<double>::epsilon());
  const bool hopeless =
    kernel == RBFKernel::Triharmonic && std::sqrt(separation) < clustered * diagonal;
  bool factored = !hopeless && CholeskyInPlace(A.data() + 4 * k + 4, m, k);
  if (factored)
  {
    // A factor that only just exists (condition beyond 1e16) is noise.
    const double smallest = A.bottomRightCorner(m, m).diagonal().minCoeff();
    factored = smallest * smallest > 1e-16 * largest;
  }
  return factored;
}
} // namespace

std::string RBFInterpolant::Fit(
  const Eigen::MatrixX3d& centres, const RBFOptions& p, const std::function<void(double)>& progress)
{
  auto report = [&progress](double f)
  {
    if (progress)
    {
      progress(f);
    }
  };
  this->Internal.reset(new Internals);
  Internals& I = *this->Internal;
  const std::string problem = FitProblem(centres, p);
  if (!problem.empty())
  {
    return problem;
  }
  const Eigen::Index k = centres.rows();
  const Eigen::RowVector3d lo = centres.colwise().minCoeff();
  const Eigen::RowVector3d hi = centres.colwise().maxCoeff();
  const double diagonal = (hi - lo).stableNorm();
  I.P = p;
  I.Centres = centres;
  I.Mean = centres.colwise().mean();
  I.Scale = diagonal > 0 ? diagonal : 1.0;

  // Polynomial block in a centred, scaled basis, for conditioning (CheckCentres found it
  // of full rank: the centres span 3D).
  Eigen::MatrixXd P(k, 4);
  P.col(0).setOnes();
  P.rightCols(3) = (centres.rowwise() - I.Mean) / I.Scale;
  const double sign = KernelSign(p.Kernel);

  if (I.IsSparse())
  {
    I.Grid.Build(centres, p.SupportRadius);
    const Eigen::SparseMatrix<double> system = SparseKernelMatrix(I.Grid, centres, p, sign);
    report(0.3);
    I.Sparse.compute(system);
    report(0.9);
    if (I.Sparse.info() != Eigen::Success || !(I.Sparse.vectorD().minCoeff() > 0))
    {
      this->Internal.reset(new Internals);
      return "The interpolation system is singular; check that no two centres coincide.";
    }
    I.Basis = P;
    I.AinvP = I.Sparse.solve(P);
    const Eigen::Matrix4d S = P.transpose() * I.AinvP;
    I.Schur.compute(S);
    if (!I.Schur.isInvertible())
    {
      this->Internal.reset(new Internals);
      return "The interpolation system is singular; try a larger support radius, so that "
             "every centre reaches its neighbours.";
    }
  }
  else
  {
    I.QR.compute(P);
    // The kernel matrix, then Q^T (Phi + s lambda I) Q in place (4 Householder
    // reflections from each side: O(k^2)); its trailing (k - 4)^2 block times s is
    // positive definite in exact arithmetic: LAPACK's blocked, threaded Cholesky (dpotrf)
    // factors it. On clustered centres (a mesh's boundary nodes) rounding can make it
    // indefinite, and Cholesky fails: then the symmetric indefinite factorisation
    // (Bunch-Kaufman, dsytrf), as robust as the LU of the whole saddle system that other
    // implementations use (scipy), at 0.7 of its time (1.4 times Cholesky's).
    double separation = std::numeric_limits<double>::infinity(); // smallest squared distance
    ProjectKernelMatrix(centres, p, sign, I.QR, I.A, I.Top, separation);
    report(0.3);
    if (k > 4)
    {
      const Eigen::Index m = k - 4;
      // Cholesky when it can succeed (1.4 times faster); else, or when it fails (the
      // matrix made again), Bunch-Kaufman.
      bool factored = TryCholesky(I.A, p.Kernel, separation, diagonal);
      if (!factored)
      {
        ProjectKernelMatrix(centres, p, sign, I.QR, I.A, I.Top, separation);
        I.Pivots.resize(static_cast<std::size_t>(m));
        factored = IndefiniteInPlace(I.A.data() + 4 * k + 4, m, k, I.Pivots.data());
      }
      report(0.9);
      if (!factored)
      {
        this->Internal.reset(new Internals);
        return "The interpolation system is singular or too ill-conditioned; for Gaussian or "
               "inverse multiquadric kernels increase the shape parameter (narrower kernels).";
      }
    }
  }
  I.W = Eigen::MatrixX3d::Zero(k, 3);
  I.Fitted = true;
  return this->Solve(Eigen::MatrixX3d::Zero(k, 3));
}

std::string RBFInterpolant::Solve(const Eigen::MatrixX3d& D)
{
  Internals& I = *this->Internal;
  if (!I.Fitted)
  {
    return "Fit the interpolant to its centres before solving.";
  }
  const Eigen::Index k = I.Centres.rows();
  if (D.rows() != k)
  {
    std::ostringstream msg;
    msg << "Got " << D.rows() << " displacements for " << k << " centres; give one per centre.";
    return msg.str();
  }
  if (!D.allFinite())
  {
    return "The prescribed displacements have non-finite (NaN or infinite) values.";
  }
  Eigen::Matrix<double, 4, 3> scaled; // coefficients in the basis [1, (x - Mean) / Scale]
  if (I.IsSparse())
  {
    // A w + P c = D, P^T w = 0:  c = S^-1 P^T A^-1 D,  w = A^-1 D - A^-1 P c.
    const Eigen::MatrixXd y = I.Sparse.solve(Eigen::MatrixXd(D));
    scaled = I.Schur.solve(I.Basis.transpose() * y);
    I.W = y - I.AinvP * scaled;
  }
  else
  {
    // W = Q [0; g] with s L L^T g = (Q^T D)_bottom; then R c = (Q^T D)_top - Q1^T A W.
    Eigen::MatrixXd rhs = D;
    I.QR.householderQ().adjoint().applyThisOnTheLeft(rhs);
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(k, 3);
    if (k > 4)
    {
      g.bottomRows(k - 4) = KernelSign(I.P.Kernel) * rhs.bottomRows(k - 4);
      if (I.Pivots.empty())
      {
        CholeskySolveInPlace(I.A.data() + 4 * k + 4, k - 4, k, g.data() + 4, k, 3);
      }
      else
      {
        IndefiniteSolveInPlace(
          I.A.data() + 4 * k + 4, k - 4, k, I.Pivots.data(), g.data() + 4, k, 3);
      }
    }
    I.QR.householderQ().applyThisOnTheLeft(g);
    I.W = g;
    scaled = I.QR.matrixQR().topLeftCorner(4, 4).triangularView<Eigen::Upper>().solve(
      rhs.topRows(4) - I.Top * I.W);
  }
  // Back to d(x) = a + G x:  G^T = B / Scale,  a = a_s - Mean G^T.
  I.Poly.bottomRows(3) = scaled.bottomRows(3) / I.Scale;
  I.Poly.row(0) = scaled.row(0) - I.Mean * I.Poly.bottomRows(3);
  I.Cx.assign(I.Centres.col(0).data(), I.Centres.col(0).data() + k);
  I.Cy.assign(I.Centres.col(1).data(), I.Centres.col(1).data() + k);
  I.Cz.assign(I.Centres.col(2).data(), I.Centres.col(2).data() + k);
  I.Wx.assign(I.W.col(0).data(), I.W.col(0).data() + k);
  I.Wy.assign(I.W.col(1).data(), I.W.col(1).data() + k);
  I.Wz.assign(I.W.col(2).data(), I.W.col(2).data() + k);
  I.Solved = true;
  return std::string();
}

bool RBFInterpolant::IsFitted() const
{
  return this->Internal->Fitted;
}

std::size_t RBFInterpolant::GetNumberOfCentres() const
{
  return static_cast<std::size_t>(this->Internal->Centres.rows());
}

const Eigen::MatrixX3d& RBFInterpolant::GetWeights() const
{
  return this->Internal->W;
}

const Eigen::Matrix<double, 4, 3>& RBFInterpolant::GetPolynomial() const
{
  return this->Internal->Poly;
}

namespace
{
constexpr int Lanes = 8; // query points evaluated together, so the centre loop vectorises

// Sums the kernel terms for a block of `Lanes` points over all centres (dense kernels).
template <bool WithJacobian, typename Kernel>
DEFORM_ALWAYS_INLINE void SumKernelTerms(const Kernel& kernel, std::size_t k, const double* cx,
  const double* cy, const double* cz, const double* wx, const double* wy, const double* wz,
  const double* __restrict X, const double* __restrict Y, const double* __restrict Z,
  double* __restrict acc)
{
  // acc: 3 x Lanes displacement sums, then 9 x Lanes gradient sums (row-major J entries).
  for (std::size_t j = 0; j < k; ++j)
  {
    const double px = cx[j], py = cy[j], pz = cz[j];
    const double ux = wx[j], uy = wy[j], uz = wz[j];
#pragma omp simd
    for (int l = 0; l < Lanes; ++l)
    {
      const double dx = X[l] - px, dy = Y[l] - py, dz = Z[l] - pz;
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = kernel.Phi(r);
      acc[0 * Lanes + l] += ux * f;
      acc[1 * Lanes + l] += uy * f;
      acc[2 * Lanes + l] += uz * f;
      if (WithJacobian)
      {
        const double g = kernel.DOverR(r);
        const double gx = g * dx, gy = g * dy, gz = g * dz;
        acc[3 * Lanes + l] += ux * gx;
        acc[4 * Lanes + l] += ux * gy;
        acc[5 * Lanes + l] += ux * gz;
        acc[6 * Lanes + l] += uy * gx;
        acc[7 * Lanes + l] += uy * gy;
        acc[8 * Lanes + l] += uy * gz;
        acc[9 * Lanes + l] += uz * gx;
        acc[10 * Lanes + l] += uz * gy;
        acc[11 * Lanes + l] += uz * gz;
      }
    }
  }
}

#define DEFORM_RBF_SUM(NAME, KERNEL, JAC)                                                          \
  DEFORM_CLONES_AVX2 void NAME(const KERNEL& kernel, std::size_t k, const double* cx,              \
    const double* cy, const double* cz, const double* wx, const double* wy, const double* wz,      \
    const double* X, const double* Y, const double* Z, double* acc)                                \
  {                                                                                                \
    SumKernelTerms<JAC>(kernel, k, cx, cy, cz, wx, wy, wz, X, Y, Z, acc);                          \
  }
DEFORM_RBF_SUM(SumTriharmonic, Triharmonic, false)
DEFORM_RBF_SUM(SumTriharmonicJ, Triharmonic, true)
DEFORM_RBF_SUM(SumBiharmonic, Biharmonic, false)
DEFORM_RBF_SUM(SumBiharmonicJ, Biharmonic, true)
DEFORM_RBF_SUM(SumThinPlate, ThinPlate, false)
DEFORM_RBF_SUM(SumThinPlateJ, ThinPlate, true)
DEFORM_RBF_SUM(SumGaussian, Gaussian, false)
DEFORM_RBF_SUM(SumGaussianJ, Gaussian, true)
DEFORM_RBF_SUM(SumInverseMultiquadric, InverseMultiquadric, false)
DEFORM_RBF_SUM(SumInverseMultiquadricJ, InverseMultiquadric, true)
#undef DEFORM_RBF_SUM

template <typename Kernel>
void Sum(const Kernel& kernel, bool jac, std::size_t k, const double* cx, const double* cy,
  const double* cz, const double* wx, const double* wy, const double* wz, const double* X,
  const double* Y, const double* Z, double* acc);

#define DEFORM_RBF_DISPATCH(KERNEL)                                                                \
  template <>                                                                                      \
  void Sum<KERNEL>(const KERNEL& kernel, bool jac, std::size_t k, const double* cx,                \
    const double* cy, const double* cz, const double* wx, const double* wy, const double* wz,      \
    const double* X, const double* Y, const double* Z, double* acc)                                \
  {                                                                                                \
    if (jac)                                                                                       \
      Sum##KERNEL##J(kernel, k, cx, cy, cz, wx, wy, wz, X, Y, Z, acc);                             \
    else                                                                                           \
      Sum##KERNEL(kernel, k, cx, cy, cz, wx, wy, wz, X, Y, Z, acc);                                \
  }
DEFORM_RBF_DISPATCH(Triharmonic)
DEFORM_RBF_DISPATCH(Biharmonic)
DEFORM_RBF_DISPATCH(ThinPlate)
DEFORM_RBF_DISPATCH(Gaussian)
DEFORM_RBF_DISPATCH(InverseMultiquadric)
#undef DEFORM_RBF_DISPATCH

} // namespace

void RBFInterpolant::MapPoints(
  std::size_t n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  const Eigen::Matrix<double, 4, 3>& poly = I.Poly;
  const std::size_t k = I.Cx.size();
  const bool jac = jacobians != nullptr;

  WithKernel(I.P,
    [&](auto kernel)
    {
      using Kernel = decltype(kernel);
      for (std::size_t s = 0; s < n; s += Lanes)
      {
        const std::size_t m = std::min<std::size_t>(Lanes, n - s);
        alignas(64) double X[Lanes], Y[Lanes], Z[Lanes];
        alignas(64) double acc[12 * Lanes] = {};
        for (int l = 0; l < Lanes; ++l)
        {
          const std::size_t i = s + std::min<std::size_t>(l, m - 1); // pad with the last point
          X[l] = in[3 * i];
          Y[l] = in[3 * i + 1];
          Z[l] = in[3 * i + 2];
        }
        if constexpr (std::is_same<Kernel, Wendland>::value)
        {
          for (std::size_t l = 0; l < m; ++l)
          {
            const double x[3] = { X[l], Y[l], Z[l] };
            I.Grid.ForNeighbours(x,
              [&](int j)
              {
                const double dx = x[0] - I.Cx[j], dy = x[1] - I.Cy[j], dz = x[2] - I.Cz[j];
                const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
                const double f = kernel.Phi(r);
                if (f == 0.0)
                {
                  return;
                }
                const double w[3] = { I.Wx[j], I.Wy[j], I.Wz[j] };
                const double g = kernel.DOverR(r);
                const double d[3] = { g * dx, g * dy, g * dz };
                for (int a = 0; a < 3; ++a)
                {
                  acc[a * Lanes + l] += w[a] * f;
                  if (jac)
                  {
                    for (int b = 0; b < 3; ++b)
                    {
                      acc[(3 + 3 * a + b) * Lanes + l] += w[a] * d[b];
                    }
                  }
                }
              });
          }
        }
        else
        {
          Sum(kernel, jac, k, I.Cx.data(), I.Cy.data(), I.Cz.data(), I.Wx.data(), I.Wy.data(),
            I.Wz.data(), X, Y, Z, acc);
        }
        for (std::size_t l = 0; l < m; ++l)
        {
          const std::size_t i = s + l;
          const double x[3] = { X[l], Y[l], Z[l] };
          for (int a = 0; a < 3; ++a)
          {
            out[3 * i + a] = x[a] + acc[a * Lanes + l] + poly(0, a) + x[0] * poly(1, a) +
              x[1] * poly(2, a) + x[2] * poly(3, a);
          }
          if (jac)
          {
            double* J = jacobians + 9 * i;
            for (int a = 0; a < 3; ++a)
            {
              for (int b = 0; b < 3; ++b)
              {
                J[3 * a + b] =
                  (a == b ? 1.0 : 0.0) + acc[(3 + 3 * a + b) * Lanes + l] + poly(1 + b, a);
              }
            }
          }
        }
      }
      return 0;
    });
}

Eigen::Vector3d RBFInterpolant::Displacement(const Eigen::Vector3d& x) const
{
  double out[3];
  this->MapPoints(1, x.data(), out, nullptr);
  return Eigen::Vector3d(out[0], out[1], out[2]) - x;
}
} // namespace deform
