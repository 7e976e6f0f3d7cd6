// Unit tests for deform::RBFInterpolant (Botsch & Kobbelt 2005 RBF displacement
// interpolation with a linear polynomial) and the kernel functions RBFValue /
// RBFDerivativeOverR.
//
// The main independent reference is a dense solve of the full (k+4) x (k+4) saddle-point
// system
//     [Phi + s lambda I, P; P^T, 0] [w; c] = [d; 0],   P = [1, x, y, z] (unscaled),
// by Eigen::FullPivLU, with its own closed-form kernels and its own evaluation of
// d(x) = sum_j w_j phi(|x - c_j|) + c0 + C x. The interpolant itself eliminates the
// polynomial by a QR of a centred, scaled P and factors the projected kernel matrix by Cholesky
// (dense kernels) or the whole system by SparseLU (Wendland), so the two share no code.
#include "RBFInterpolant.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{

using deform::RBFInterpolant;
using deform::RBFKernel;
using deform::RBFOptions;
using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

// n x 3 points (or displacements), interleaved as MapPoints wants them.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double Inf = std::numeric_limits<double>::infinity();

const RBFKernel AllKernels[] = { RBFKernel::Triharmonic, RBFKernel::Biharmonic,
  RBFKernel::ThinPlate, RBFKernel::Gaussian, RBFKernel::InverseMultiquadric, RBFKernel::Wendland };

std::string KernelName(RBFKernel k)
{
  switch (k)
  {
    case RBFKernel::Triharmonic:
      return "Triharmonic";
    case RBFKernel::Biharmonic:
      return "Biharmonic";
    case RBFKernel::ThinPlate:
      return "ThinPlate";
    case RBFKernel::Gaussian:
      return "Gaussian";
    case RBFKernel::InverseMultiquadric:
      return "InverseMultiquadric";
    case RBFKernel::Wendland:
      return "Wendland";
  }
  return "Unknown";
}

// ---------------------------------------------------------------------------------------
// Independent closed forms of the kernels: phi(r) and phi'(r).

double RefPhi(const RBFOptions& p, double r)
{
  switch (p.Kernel)
  {
    case RBFKernel::Triharmonic:
      return r * r * r;
    case RBFKernel::Biharmonic:
      return r;
    case RBFKernel::ThinPlate:
      return r == 0.0 ? 0.0 : r * r * std::log(r);
    case RBFKernel::Gaussian:
    {
      const double er = p.ShapeParameter * r;
      return std::exp(-er * er);
    }
    case RBFKernel::InverseMultiquadric:
    {
      const double er = p.ShapeParameter * r;
      return 1.0 / std::sqrt(1.0 + er * er);
    }
    case RBFKernel::Wendland:
    {
      const double t = r / p.SupportRadius;
      return t >= 1.0 ? 0.0 : std::pow(1.0 - t, 4) * (4.0 * t + 1.0);
    }
  }
  return NaN;
}

double RefDPhi(const RBFOptions& p, double r)
{
  switch (p.Kernel)
  {
    case RBFKernel::Triharmonic:
      return 3.0 * r * r;
    case RBFKernel::Biharmonic:
      return 1.0;
    case RBFKernel::ThinPlate:
      return r == 0.0 ? 0.0 : 2.0 * r * std::log(r) + r;
    case RBFKernel::Gaussian:
    {
      const double e = p.ShapeParameter;
      return -2.0 * e * e * r * std::exp(-(e * r) * (e * r));
    }
    case RBFKernel::InverseMultiquadric:
    {
      const double e = p.ShapeParameter;
      return -e * e * r * std::pow(1.0 + (e * r) * (e * r), -1.5);
    }
    case RBFKernel::Wendland:
    {
      const double R = p.SupportRadius, t = r / R;
      return t >= 1.0 ? 0.0 : -20.0 * t * std::pow(1.0 - t, 3) / R;
    }
  }
  return NaN;
}

double Sign(RBFKernel k)
{
  return k == RBFKernel::Biharmonic ? -1.0 : 1.0;
}

// ---------------------------------------------------------------------------------------
// Independent reference: the full saddle-point system by FullPivLU, unscaled coordinates.

struct Reference
{
  RBFOptions P;
  MatrixX3d C;
  MatrixX3d W;                      // k x 3
  Eigen::Matrix<double, 4, 3> Poly; // rows c0, then C^T (same layout as GetPolynomial)

  Reference(const MatrixX3d& centres, const RBFOptions& p, const MatrixX3d& d)
    : P(p)
    , C(centres)
  {
    const Eigen::Index k = centres.rows();
    MatrixXd M = MatrixXd::Zero(k + 4, k + 4);
    for (Eigen::Index i = 0; i < k; ++i)
    {
      for (Eigen::Index j = 0; j < k; ++j)
      {
        M(i, j) = RefPhi(p, (centres.row(i) - centres.row(j)).norm());
      }
      M(i, i) += Sign(p.Kernel) * p.Smoothing;
      M(i, k) = M(k, i) = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        M(i, k + 1 + a) = M(k + 1 + a, i) = centres(i, a);
      }
    }
    MatrixXd rhs = MatrixXd::Zero(k + 4, 3);
    rhs.topRows(k) = d;
    Eigen::FullPivLU<MatrixXd> lu(M);
    EXPECT_TRUE(lu.isInvertible());
    const MatrixXd x = lu.solve(rhs);
    W = x.topRows(k);
    Poly = x.bottomRows(4);
  }

  Vector3d Displacement(const Vector3d& x) const
  {
    Vector3d d = Poly.row(0).transpose() + Poly.bottomRows(3).transpose() * x;
    for (Eigen::Index j = 0; j < C.rows(); ++j)
    {
      d += W.row(j).transpose() * RefPhi(P, (x - C.row(j).transpose()).norm());
    }
    return d;
  }

  // grad d (3 x 3, row a = gradient of component a); exclude r = 0 (callers avoid it).
  Matrix3d Gradient(const Vector3d& x) const
  {
    Matrix3d g = Poly.bottomRows(3).transpose();
    for (Eigen::Index j = 0; j < C.rows(); ++j)
    {
      const Vector3d v = x - C.row(j).transpose();
      const double r = v.norm();
      if (r > 0)
      {
        g += W.row(j).transpose() * (RefDPhi(P, r) / r) * v.transpose();
      }
    }
    return g;
  }
};

// ---------------------------------------------------------------------------------------
// Problem set-up.

// Centres in the box [Lo, Lo + L]^3 (straddles x = 0, so grid cells of both signs occur).
const Vector3d Lo(-1.0, -3.0, 2.0);
constexpr double L = 2.0;

MatrixX3d RandomInBox(std::mt19937& rng, int n, double margin = 0.0)
{
  std::uniform_real_distribution<double> u(-margin, 1.0 + margin);
  MatrixX3d x(n, 3);
  for (int i = 0; i < n; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      x(i, a) = Lo[a] + L * u(rng);
    }
  }
  return x;
}

MatrixX3d RandomDisplacements(std::mt19937& rng, int n, double amplitude = 0.2)
{
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  MatrixX3d d(n, 3);
  for (int i = 0; i < n; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      d(i, a) = u(rng);
    }
  }
  return d;
}

double Spacing(int k)
{
  return L / std::cbrt(static_cast<double>(k));
}

RBFOptions ParamsFor(RBFKernel kernel, int k, double smoothing = 0.0)
{
  RBFOptions p;
  p.Kernel = kernel;
  p.ShapeParameter = 1.0 / Spacing(k);
  p.SupportRadius = 2.0 * Spacing(k);
  p.Smoothing = smoothing;
  return p;
}

double MinDistanceToCentres(const Vector3d& x, const MatrixX3d& c)
{
  return (c.rowwise() - x.transpose()).rowwise().norm().minCoeff();
}

// Random test points in an enlarged box (inside and outside the centres' hull), at least
// `clearance` from every centre, plus a few far-away points.
MatrixX3d TestPoints(std::mt19937& rng, const MatrixX3d& centres, int n, double clearance)
{
  MatrixX3d x(n + 3, 3);
  int i = 0;
  while (i < n)
  {
    const MatrixX3d y = RandomInBox(rng, 1, 0.5);
    if (MinDistanceToCentres(y.row(0).transpose(), centres) >= clearance)
    {
      x.row(i++) = y.row(0);
    }
  }
  x.row(n) = Lo.transpose() + Eigen::RowVector3d(3.1 * L, 0.4 * L, -0.2 * L);
  x.row(n + 1) = Lo.transpose() + Eigen::RowVector3d(-2.2 * L, 1.7 * L, 2.9 * L);
  x.row(n + 2) = Lo.transpose() + Eigen::RowVector3d(0.5 * L, -1.6 * L, 0.5 * L);
  return x;
}

// Fits and solves, failing the test on any message.
RBFInterpolant MakeInterpolant(const MatrixX3d& centres, const RBFOptions& p, const MatrixX3d& d)
{
  RBFInterpolant rbf;
  EXPECT_EQ(rbf.Fit(centres, p), "");
  EXPECT_TRUE(rbf.IsFitted());
  EXPECT_EQ(rbf.Solve(d), "");
  return rbf;
}

// Mapped points (x + d(x)) via MapPoints, optionally with Jacobians (n x 9, row-major).
Points Map(const RBFInterpolant& rbf, const MatrixX3d& x, MatrixXd* jacobians = nullptr)
{
  const Points in = x;
  Points out(x.rows(), 3);
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> J(x.rows(), 9);
  rbf.MapPoints(
    static_cast<std::size_t>(x.rows()), in.data(), out.data(), jacobians ? J.data() : nullptr);
  if (jacobians)
  {
    *jacobians = J;
  }
  return out;
}

// Displacements d(x) = MapPoints(x) - x.
MatrixX3d Displacements(const RBFInterpolant& rbf, const MatrixX3d& x)
{
  return MatrixX3d(Map(rbf, x)) - x;
}

Matrix3d JacobianRow(const MatrixXd& J, Eigen::Index i)
{
  Matrix3d m;
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      m(a, b) = J(i, 3 * a + b);
    }
  }
  return m;
}

// Central finite differences of MapPoints: J(a, b) = d out_a / d x_b.
Matrix3d FiniteDifferenceJacobian(const RBFInterpolant& rbf, const Vector3d& x, double h)
{
  Matrix3d J;
  for (int b = 0; b < 3; ++b)
  {
    double plus[3], minus[3];
    Vector3d xp = x, xm = x;
    xp[b] += h;
    xm[b] -= h;
    rbf.MapPoints(1, xp.data(), plus, nullptr);
    rbf.MapPoints(1, xm.data(), minus, nullptr);
    for (int a = 0; a < 3; ++a)
    {
      J(a, b) = (plus[a] - minus[a]) / (xp[b] - xm[b]);
    }
  }
  return J;
}

double MaxPhiOverCentres(const MatrixX3d& c, const RBFOptions& p)
{
  double m = 0.0;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < c.rows(); ++j)
    {
      m = std::max(m, std::abs(RefPhi(p, (c.row(i) - c.row(j)).norm())));
    }
  }
  return m;
}

// ---------------------------------------------------------------------------------------
// Per-kernel tests.

class RBFPerKernel : public ::testing::TestWithParam<RBFKernel>
{
};

std::string ParamName(const ::testing::TestParamInfo<RBFKernel>& info)
{
  return KernelName(info.param);
}

// 1. Exact interpolation at the centres.
TEST_P(RBFPerKernel, InterpolatesAtCentres)
{
  std::mt19937 rng(101);
  for (int k : { 30, 47, 60 })
  {
    SCOPED_TRACE("k = " + std::to_string(k));
    const MatrixX3d c = RandomInBox(rng, k);
    const MatrixX3d d = RandomDisplacements(rng, k);
    const RBFOptions p = ParamsFor(GetParam(), k);
    if (GetParam() == RBFKernel::Wendland)
    {
      // Precondition of the set-up: every centre reaches several others.
      for (int i = 0; i < k; ++i)
      {
        const Eigen::VectorXd r = (c.rowwise() - c.row(i)).rowwise().norm();
        ASSERT_GE((r.array() < p.SupportRadius).count(), 4) << "centre " << i;
      }
    }
    const RBFInterpolant rbf = MakeInterpolant(c, p, d);
    EXPECT_EQ(rbf.GetNumberOfCentres(), static_cast<std::size_t>(k));
    const double scale = d.cwiseAbs().maxCoeff();
    const MatrixX3d got = Displacements(rbf, c);
    EXPECT_LE((got - d).cwiseAbs().maxCoeff(), 1e-9 * scale);
    // Displacement() is the same evaluation, one point at a time.
    for (int j = 0; j < k; ++j)
    {
      EXPECT_LE(
        (rbf.Displacement(c.row(j).transpose()) - d.row(j).transpose()).cwiseAbs().maxCoeff(),
        1e-9 * scale)
        << "centre " << j;
    }
  }
}

// 2. Affine displacements are reproduced exactly by the polynomial, with zero weights.
TEST_P(RBFPerKernel, ReproducesAffineDisplacements)
{
  std::mt19937 rng(202);
  const int k = 40;
  const MatrixX3d c = RandomInBox(rng, k);
  const RBFOptions p = ParamsFor(GetParam(), k);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Matrix3d A;
  Vector3d b;
  for (int i = 0; i < 3; ++i)
  {
    b[i] = u(rng);
    for (int j = 0; j < 3; ++j)
    {
      A(i, j) = u(rng);
    }
  }
  const MatrixX3d d = (c * A.transpose()).rowwise() + b.transpose();
  const RBFInterpolant rbf = MakeInterpolant(c, p, d);
  const double dscale = d.cwiseAbs().maxCoeff();

  // Weights vanish: their contribution, max|w| * max|phi|, is round-off.
  EXPECT_LE(rbf.GetWeights().cwiseAbs().maxCoeff() * MaxPhiOverCentres(c, p), 1e-9 * dscale);
  // The polynomial is d(x) = b + A x: rows b^T, then A^T.
  const Eigen::Matrix<double, 4, 3>& poly = rbf.GetPolynomial();
  EXPECT_LE((poly.row(0).transpose() - b).cwiseAbs().maxCoeff(), 1e-9 * dscale);
  EXPECT_LE((poly.bottomRows(3).transpose() - A).cwiseAbs().maxCoeff(), 1e-9);

  // Everywhere (inside and outside the hull), with J = I + A.
  const MatrixX3d x = TestPoints(rng, c, 50, 0.0);
  MatrixXd J;
  const Points y = Map(rbf, x, &J);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    const Vector3d xi = x.row(i).transpose();
    const Vector3d expected = xi + A * xi + b;
    const double scale = std::max(dscale, (A * xi + b).cwiseAbs().maxCoeff());
    EXPECT_LE((y.row(i).transpose() - expected).cwiseAbs().maxCoeff(), 1e-9 * scale)
      << "point " << i << " = " << xi.transpose();
    EXPECT_LE((JacobianRow(J, i) - (Matrix3d::Identity() + A)).cwiseAbs().maxCoeff(), 1e-8)
      << "point " << i;
  }
}

// 3. Against the independent dense saddle-point solve, with and without smoothing.
TEST_P(RBFPerKernel, MatchesDenseSaddlePointSolve)
{
  for (double lambda : { 0.0, 0.05, 0.5 })
  {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    std::mt19937 rng(303);
    const int k = 45;
    const MatrixX3d c = RandomInBox(rng, k);
    const MatrixX3d d = RandomDisplacements(rng, k);
    const RBFOptions p = ParamsFor(GetParam(), k, lambda);
    const RBFInterpolant rbf = MakeInterpolant(c, p, d);
    const Reference ref(c, p, d);

    // Points away from the centres, and the centres themselves.
    MatrixX3d x(k + 43, 3);
    x.topRows(40 + 3) = TestPoints(rng, c, 40, 0.02 * L);
    x.bottomRows(k) = c;
    MatrixXd J;
    const Points y = Map(rbf, x, &J);
    MatrixX3d expected(x.rows(), 3);
    for (Eigen::Index i = 0; i < x.rows(); ++i)
    {
      expected.row(i) = ref.Displacement(x.row(i).transpose()).transpose();
    }
    const double scale = std::max(d.cwiseAbs().maxCoeff(), expected.cwiseAbs().maxCoeff());
    for (Eigen::Index i = 0; i < x.rows(); ++i)
    {
      const Vector3d got = y.row(i).transpose() - x.row(i).transpose();
      EXPECT_LE((got - expected.row(i).transpose()).cwiseAbs().maxCoeff(), 1e-8 * scale)
        << "point " << i << " = " << x.row(i);
      if (i < 43)
      {
        // Gradient against the reference's own closed-form derivative.
        const Matrix3d G = ref.Gradient(x.row(i).transpose());
        const double gscale = std::max(1.0, G.cwiseAbs().maxCoeff());
        EXPECT_LE(
          (JacobianRow(J, i) - Matrix3d::Identity() - G).cwiseAbs().maxCoeff(), 1e-8 * gscale)
          << "point " << i;
      }
    }
    // The polynomial part, in plain coordinates, agrees as well.
    const double pscale = std::max(1.0, ref.Poly.cwiseAbs().maxCoeff());
    EXPECT_LE((rbf.GetPolynomial() - ref.Poly).cwiseAbs().maxCoeff(), 1e-6 * pscale);
  }
}

// 4. Jacobians against central finite differences of MapPoints.
TEST_P(RBFPerKernel, JacobianMatchesFiniteDifferences)
{
  std::mt19937 rng(404);
  const int k = 40;
  const MatrixX3d c = RandomInBox(rng, k);
  const MatrixX3d d = RandomDisplacements(rng, k);
  const RBFOptions p = ParamsFor(GetParam(), k);
  const RBFInterpolant rbf = MakeInterpolant(c, p, d);
  const double h = 1e-5 * L;

  // Away from the centres (where every kernel is smooth).
  const MatrixX3d x = TestPoints(rng, c, 30, 0.05 * L);
  MatrixXd J;
  Map(rbf, x, &J);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    const Matrix3d fd = FiniteDifferenceJacobian(rbf, x.row(i).transpose(), h);
    EXPECT_LE((JacobianRow(J, i) - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.norm()))
      << "point " << i << " = " << x.row(i) << "\nanalytic\n"
      << JacobianRow(J, i) << "\nfinite differences\n"
      << fd;
  }

  // At centres: every kernel but Biharmonic (phi = r has a cone there) is differentiable,
  // and phi(|x - c|) is even about c, so central differences are exact for that term.
  if (GetParam() != RBFKernel::Biharmonic)
  {
    MatrixXd Jc;
    Map(rbf, c, &Jc);
    for (int j : { 0, 13, 27, 39 })
    {
      const Matrix3d fd = FiniteDifferenceJacobian(rbf, c.row(j).transpose(), h);
      ASSERT_TRUE(JacobianRow(Jc, j).allFinite()) << "centre " << j;
      EXPECT_LE((JacobianRow(Jc, j) - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.norm()))
        << "centre " << j << "\nanalytic\n"
        << JacobianRow(Jc, j) << "\nfinite differences\n"
        << fd;
    }
  }
}

// 5. Re-solving with new displacements equals a fresh Fit + Solve.
TEST_P(RBFPerKernel, ResolveMatchesFreshFit)
{
  std::mt19937 rng(505);
  const int k = 40;
  const MatrixX3d c = RandomInBox(rng, k);
  const MatrixX3d d1 = RandomDisplacements(rng, k);
  const MatrixX3d d2 = RandomDisplacements(rng, k, 0.5);
  const RBFOptions p = ParamsFor(GetParam(), k, 0.01);

  RBFInterpolant reused = MakeInterpolant(c, p, d1);
  const MatrixX3d x = TestPoints(rng, c, 37, 0.0);
  const MatrixX3d first = Displacements(reused, x);
  ASSERT_EQ(reused.Solve(d2), "");
  const RBFInterpolant fresh = MakeInterpolant(c, p, d2);

  const MatrixX3d a = Displacements(reused, x), b = Displacements(fresh, x);
  const double scale = b.cwiseAbs().maxCoeff();
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_GT((a - first).cwiseAbs().maxCoeff(), 1e-3 * scale); // the re-solve did something
  const double wscale = fresh.GetWeights().cwiseAbs().maxCoeff();
  EXPECT_LE((reused.GetWeights() - fresh.GetWeights()).cwiseAbs().maxCoeff(), 1e-12 * wscale);
  const double pscale = fresh.GetPolynomial().cwiseAbs().maxCoeff();
  EXPECT_LE((reused.GetPolynomial() - fresh.GetPolynomial()).cwiseAbs().maxCoeff(), 1e-12 * pscale);
}

// 8. Smoothing: centres are approximated, not interpolated; the residual is s lambda w_j
// (from the first block row) and shrinks to zero with lambda.
TEST_P(RBFPerKernel, SmoothingResidualShrinksWithLambda)
{
  std::mt19937 rng(808);
  const int k = 40;
  const MatrixX3d c = RandomInBox(rng, k);
  const MatrixX3d d = RandomDisplacements(rng, k);
  const double scale = d.cwiseAbs().maxCoeff();
  double previous = Inf;
  for (double lambda : { 1e-1, 1e-2, 1e-3, 1e-4, 0.0 })
  {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    const RBFOptions p = ParamsFor(GetParam(), k, lambda);
    const RBFInterpolant rbf = MakeInterpolant(c, p, d);
    const MatrixX3d residual = d - Displacements(rbf, c);
    const double size = residual.cwiseAbs().maxCoeff();
    if (lambda > 0)
    {
      EXPECT_GT(size, 1e-8 * scale);
      EXPECT_LT(size, previous);
    }
    else
    {
      EXPECT_LE(size, 1e-9 * scale);
    }
    // (Phi + s lambda I) w + P c = d  =>  d_j - d(c_j) = s lambda w_j.
    const MatrixX3d expected = Sign(GetParam()) * lambda * rbf.GetWeights();
    EXPECT_LE((residual - expected).cwiseAbs().maxCoeff(), 1e-9 * scale);
    previous = size;
  }
}

// 10. MapPoints in place equals out of place; block remainders; n = 0 and 1.
TEST_P(RBFPerKernel, MapPointsInPlaceAndBlockRemainders)
{
  std::mt19937 rng(1010);
  const int k = 35;
  const MatrixX3d c = RandomInBox(rng, k);
  const MatrixX3d d = RandomDisplacements(rng, k);
  const RBFInterpolant rbf = MakeInterpolant(c, ParamsFor(GetParam(), k), d);

  for (int n : { 0, 1, 2, 7, 8, 9, 15, 16, 17, 31 })
  {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Points x = TestPoints(rng, c, 40, 0.0).topRows(n);
    // Sentinels past the end must not be touched.
    const double sentinel = -12345.0;
    std::vector<double> out(3 * n + 3, sentinel), jac(9 * n + 9, sentinel);
    std::vector<double> inPlace(x.data(), x.data() + 3 * n);
    inPlace.resize(3 * n + 3, sentinel);
    std::vector<double> jacInPlace(9 * n + 9, sentinel);
    rbf.MapPoints(n, x.data(), out.data(), jac.data());
    rbf.MapPoints(n, inPlace.data(), inPlace.data(), jacInPlace.data());
    for (int i = 3 * n; i < 3 * n + 3; ++i)
    {
      EXPECT_EQ(out[i], sentinel);
      EXPECT_EQ(inPlace[i], sentinel);
    }
    for (int i = 9 * n; i < 9 * n + 9; ++i)
    {
      EXPECT_EQ(jac[i], sentinel);
      EXPECT_EQ(jacInPlace[i], sentinel);
    }
    for (int i = 0; i < 3 * n; ++i)
    {
      EXPECT_EQ(inPlace[i], out[i]) << "coordinate " << i;
    }
    for (int i = 0; i < 9 * n; ++i)
    {
      EXPECT_EQ(jacInPlace[i], jac[i]) << "entry " << i;
    }
    // Each point on its own (a block padded with itself) gives the same values, and the
    // mapped point with no Jacobian requested is the same too.
    std::vector<double> noJac(3 * n);
    rbf.MapPoints(n, x.data(), noJac.data(), nullptr);
    for (int i = 0; i < n; ++i)
    {
      double one[3], oneJ[9];
      rbf.MapPoints(1, x.data() + 3 * i, one, oneJ);
      const double scale = std::max(1.0, x.row(i).cwiseAbs().maxCoeff());
      for (int a = 0; a < 3; ++a)
      {
        EXPECT_NEAR(one[a], out[3 * i + a], 1e-14 * scale) << "point " << i;
        EXPECT_NEAR(noJac[3 * i + a], out[3 * i + a], 1e-14 * scale) << "point " << i;
      }
      for (int a = 0; a < 9; ++a)
      {
        EXPECT_NEAR(oneJ[a], jac[9 * i + a], 1e-13) << "point " << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RBF, RBFPerKernel, ::testing::ValuesIn(AllKernels), ParamName);

// ---------------------------------------------------------------------------------------
// 6. The kernel functions.

TEST(RBFKernelFunctions, ValuesMatchClosedForms)
{
  RBFOptions p;
  p.ShapeParameter = 1.7;
  p.SupportRadius = 0.8;
  const double e = p.ShapeParameter, R = p.SupportRadius;
  for (double r : { 0.0, 1e-3, 0.1, 0.35, 0.79, 1.0, 1.3, 2.5 })
  {
    SCOPED_TRACE("r = " + std::to_string(r));
    const double t = r / R;
    p.Kernel = RBFKernel::Triharmonic;
    EXPECT_NEAR(deform::RBFValue(p, r), r * r * r, 1e-15 * (1 + r * r * r));
    p.Kernel = RBFKernel::Biharmonic;
    EXPECT_NEAR(deform::RBFValue(p, r), r, 1e-15 * (1 + r));
    p.Kernel = RBFKernel::ThinPlate;
    EXPECT_NEAR(deform::RBFValue(p, r), r > 0 ? r * r * std::log(r) : 0.0, 1e-15 * (1 + r * r));
    p.Kernel = RBFKernel::Gaussian;
    EXPECT_NEAR(deform::RBFValue(p, r), std::exp(-(e * r) * (e * r)), 1e-15);
    p.Kernel = RBFKernel::InverseMultiquadric;
    EXPECT_NEAR(deform::RBFValue(p, r), 1.0 / std::sqrt(1.0 + (e * r) * (e * r)), 1e-15);
    p.Kernel = RBFKernel::Wendland;
    const double wend = t < 1 ? std::pow(1 - t, 4) * (4 * t + 1) : 0.0;
    EXPECT_NEAR(deform::RBFValue(p, r), wend, 1e-15);
  }
  // Hand-checked values.
  p.Kernel = RBFKernel::ThinPlate;
  EXPECT_DOUBLE_EQ(deform::RBFValue(p, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(deform::RBFValue(p, std::exp(1.0)), std::exp(2.0));
  p.Kernel = RBFKernel::Wendland;
  EXPECT_DOUBLE_EQ(deform::RBFValue(p, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(deform::RBFValue(p, 0.4), 0.0625 * 3.0); // t = 1/2: (1/2)^4 * 3
  EXPECT_EQ(deform::RBFValue(p, R), 0.0);
  EXPECT_EQ(deform::RBFValue(p, 5 * R), 0.0);
  p.Kernel = RBFKernel::Gaussian;
  EXPECT_DOUBLE_EQ(deform::RBFValue(p, 1.0 / e), std::exp(-1.0));
  p.Kernel = RBFKernel::InverseMultiquadric;
  EXPECT_DOUBLE_EQ(deform::RBFValue(p, 1.0 / e), 1.0 / std::sqrt(2.0));
}

TEST(RBFKernelFunctions, DerivativeOverRMatchesClosedFormsAndFiniteDifferences)
{
  RBFOptions p;
  p.ShapeParameter = 1.7;
  p.SupportRadius = 0.8;
  for (RBFKernel kernel : AllKernels)
  {
    p.Kernel = kernel;
    SCOPED_TRACE(KernelName(kernel));
    for (double r : { 0.01, 0.1, 0.35, 0.6, 0.79, 1.0, 1.3, 2.5 })
    {
      SCOPED_TRACE("r = " + std::to_string(r));
      const double got = deform::RBFDerivativeOverR(p, r);
      const double closed = RefDPhi(p, r) / r;
      EXPECT_NEAR(got, closed, 1e-13 * std::max(1.0, std::abs(closed)));
      const double h = 1e-6 * r;
      const double fd = (deform::RBFValue(p, r + h) - deform::RBFValue(p, r - h)) / (2 * h) / r;
      EXPECT_NEAR(got, fd, 1e-6 * std::max(1.0, std::abs(fd)));
    }
  }
  // r = 0: finite, and the limit of phi'(r) / r where that exists.
  const double e = p.ShapeParameter, R = p.SupportRadius;
  for (RBFKernel kernel : AllKernels)
  {
    p.Kernel = kernel;
    EXPECT_TRUE(std::isfinite(deform::RBFDerivativeOverR(p, 0.0))) << KernelName(kernel);
  }
  p.Kernel = RBFKernel::Triharmonic;
  EXPECT_EQ(deform::RBFDerivativeOverR(p, 0.0), 0.0);
  p.Kernel = RBFKernel::Gaussian;
  EXPECT_DOUBLE_EQ(deform::RBFDerivativeOverR(p, 0.0), -2 * e * e);
  p.Kernel = RBFKernel::InverseMultiquadric;
  EXPECT_DOUBLE_EQ(deform::RBFDerivativeOverR(p, 0.0), -e * e);
  p.Kernel = RBFKernel::Wendland;
  EXPECT_DOUBLE_EQ(deform::RBFDerivativeOverR(p, 0.0), -20 / (R * R));
  EXPECT_EQ(deform::RBFDerivativeOverR(p, R), 0.0);
  EXPECT_EQ(deform::RBFDerivativeOverR(p, 3 * R), 0.0);
}

// ---------------------------------------------------------------------------------------
// 7. Wendland compact support: beyond R of every centre only the polynomial is left.

TEST(RBFWendland, FarPointsGetOnlyThePolynomial)
{
  std::mt19937 rng(707);
  const int k = 50;
  const MatrixX3d c = RandomInBox(rng, k);
  const MatrixX3d d = RandomDisplacements(rng, k);
  const RBFOptions p = ParamsFor(RBFKernel::Wendland, k);
  const RBFInterpolant rbf = MakeInterpolant(c, p, d);
  const Eigen::Matrix<double, 4, 3>& poly = rbf.GetPolynomial();
  ASSERT_GT(rbf.GetWeights().cwiseAbs().maxCoeff(), 1e-3); // the kernel part is not trivial

  // Points just beyond R of the nearest centre (in grid cells next to the centres') and far.
  std::vector<Vector3d> points;
  while (points.size() < 20)
  {
    const Vector3d x = RandomInBox(rng, 1, 1.5).row(0).transpose();
    const double m = MinDistanceToCentres(x, c);
    if (m > p.SupportRadius && m < 1.5 * p.SupportRadius)
    {
      points.push_back(x);
    }
  }
  points.push_back(Lo + Vector3d(10 * L, -7 * L, 3 * L));
  points.push_back(Lo + Vector3d(-40 * L, 0.5 * L, 0.5 * L));

  // A point inside the support of some centre does get a kernel contribution (so the
  // comparison above is meaningful).
  const Vector3d inside = c.row(0).transpose() + Vector3d(0.1, 0, 0) * p.SupportRadius;
  const Vector3d polyInside = poly.row(0).transpose() + poly.bottomRows(3).transpose() * inside;
  EXPECT_GT((rbf.Displacement(inside) - polyInside).norm(), 1e-6);

  for (const Vector3d& x : points)
  {
    const Vector3d expected = poly.row(0).transpose() + poly.bottomRows(3).transpose() * x;
    double y[3], J[9];
    rbf.MapPoints(1, x.data(), y, J);
    const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_NEAR(y[a], x[a] + expected[a], 1e-14 * scale) << "x = " << x.transpose();
      for (int b = 0; b < 3; ++b)
      {
        EXPECT_NEAR(J[3 * a + b], (a == b ? 1.0 : 0.0) + poly(1 + b, a), 1e-15)
          << "x = " << x.transpose();
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// 9. Errors: a non-empty, meaningful message, and no fit.

MatrixX3d GoodCentres(int k = 20)
{
  std::mt19937 rng(909);
  return RandomInBox(rng, k);
}

void ExpectFitFails(const MatrixX3d& c, const RBFOptions& p, const std::string& substring)
{
  RBFInterpolant rbf;
  // First a good fit, so that the failure must also discard it.
  ASSERT_EQ(rbf.Fit(GoodCentres(), RBFOptions()), "");
  ASSERT_TRUE(rbf.IsFitted());
  const std::string message = rbf.Fit(c, p);
  EXPECT_FALSE(message.empty());
  EXPECT_NE(message.find(substring), std::string::npos) << "message: " << message;
  EXPECT_FALSE(rbf.IsFitted()) << "message: " << message;
  // Nothing to solve against now.
  EXPECT_NE(rbf.Solve(MatrixX3d::Zero(c.rows(), 3)), "");
}

TEST(RBFErrors, FewerThanFourCentres)
{
  for (int k : { 0, 1, 3 })
  {
    SCOPED_TRACE("k = " + std::to_string(k));
    ExpectFitFails(GoodCentres().topRows(k), RBFOptions(), "at least 4");
    RBFOptions w = ParamsFor(RBFKernel::Wendland, 20);
    ExpectFitFails(GoodCentres().topRows(k), w, "at least 4");
  }
}

TEST(RBFErrors, CoplanarCentres)
{
  // On the tilted plane x + 2y - z = 1, and on a line.
  std::mt19937 rng(911);
  std::uniform_real_distribution<double> u(-1, 1);
  MatrixX3d plane(25, 3), line(25, 3);
  for (int i = 0; i < 25; ++i)
  {
    const double s = u(rng), t = u(rng);
    plane.row(i) << s, t, s + 2 * t - 1;
    line.row(i) << 1 + s, 2 - 3 * s, 0.5 * s;
  }
  for (RBFKernel kernel : AllKernels)
  {
    SCOPED_TRACE(KernelName(kernel));
    const RBFOptions p = ParamsFor(kernel, 25);
    ExpectFitFails(plane, p, "one plane");
    ExpectFitFails(line, p, "one plane");
    ExpectFitFails(plane.topRows(4), p, "one plane");
  }
}

TEST(RBFErrors, DuplicateCentres)
{
  for (RBFKernel kernel : { RBFKernel::Triharmonic, RBFKernel::Wendland })
  {
    SCOPED_TRACE(KernelName(kernel));
    const RBFOptions p = ParamsFor(kernel, 20);
    MatrixX3d c = GoodCentres();
    c.row(11) = c.row(4);
    ExpectFitFails(c, p, "Centres 4 and 11 coincide");

    // Within the tolerance (relative to the bounding-box diagonal).
    c = GoodCentres();
    const double diagonal = (c.colwise().maxCoeff() - c.colwise().minCoeff()).norm();
    c.row(11) = c.row(4) + Eigen::RowVector3d(0.3, -0.4, 0.5) * (p.DuplicateTolerance * diagonal);
    ExpectFitFails(c, p, "Centres 4 and 11 coincide");
  }
  // With a coarse tolerance: inside it fails, outside it fits.
  RBFOptions p;
  p.DuplicateTolerance = 1e-3;
  MatrixX3d c = GoodCentres();
  const double diagonal = (c.colwise().maxCoeff() - c.colwise().minCoeff()).norm();
  const Eigen::RowVector3d unit = Eigen::RowVector3d(1, 2, -2) / 3.0;
  c.row(17) = c.row(2) + 0.9e-3 * diagonal * unit;
  ExpectFitFails(c, p, "Centres 2 and 17 coincide");
  c.row(17) = c.row(2) + 1.2e-3 * diagonal * unit;
  RBFInterpolant rbf;
  EXPECT_EQ(rbf.Fit(c, p), "");
  EXPECT_TRUE(rbf.IsFitted());
}

TEST(RBFErrors, NonFiniteCentres)
{
  for (double bad : { NaN, Inf, -Inf })
  {
    MatrixX3d c = GoodCentres();
    c(6, 1) = bad;
    ExpectFitFails(c, RBFOptions(), "non-finite");
    ExpectFitFails(c, ParamsFor(RBFKernel::Wendland, 20), "non-finite");
  }
}

TEST(RBFErrors, BadParameters)
{
  const MatrixX3d c = GoodCentres();
  for (RBFKernel kernel : { RBFKernel::Gaussian, RBFKernel::InverseMultiquadric })
  {
    for (double e : { 0.0, -1.0, NaN, Inf })
    {
      RBFOptions p = ParamsFor(kernel, 20);
      p.ShapeParameter = e;
      SCOPED_TRACE(KernelName(kernel) + " e = " + std::to_string(e));
      ExpectFitFails(c, p, "shape parameter");
      EXPECT_NE(RBFInterpolant::Validate(p).find("shape parameter"), std::string::npos);
    }
  }
  for (double R : { 0.0, -0.5, NaN, Inf })
  {
    RBFOptions p = ParamsFor(RBFKernel::Wendland, 20);
    p.SupportRadius = R;
    SCOPED_TRACE("R = " + std::to_string(R));
    ExpectFitFails(c, p, "support radius");
    EXPECT_NE(RBFInterpolant::Validate(p).find("support radius"), std::string::npos);
  }
  for (RBFKernel kernel : AllKernels)
  {
    for (double lambda : { -1e-6, -1.0, NaN })
    {
      RBFOptions p = ParamsFor(kernel, 20);
      p.Smoothing = lambda;
      SCOPED_TRACE(KernelName(kernel) + " lambda = " + std::to_string(lambda));
      ExpectFitFails(c, p, "Smoothing");
    }
  }
  // The shape parameter and radius only matter for their own kernels.
  RBFOptions p;
  p.ShapeParameter = -1;
  p.SupportRadius = -1;
  EXPECT_EQ(RBFInterpolant::Validate(p), "");
}

TEST(RBFErrors, SolveErrors)
{
  const MatrixX3d c = GoodCentres();
  std::mt19937 rng(912);
  const MatrixX3d d = RandomDisplacements(rng, 20);
  const MatrixX3d x = RandomInBox(rng, 10, 0.3);

  // Before Fit.
  {
    RBFInterpolant rbf;
    EXPECT_FALSE(rbf.IsFitted());
    const std::string message = rbf.Solve(d);
    EXPECT_NE(message.find("Fit"), std::string::npos) << "message: " << message;
    EXPECT_FALSE(rbf.IsFitted());
  }
  for (RBFKernel kernel : { RBFKernel::Triharmonic, RBFKernel::Wendland })
  {
    SCOPED_TRACE(KernelName(kernel));
    RBFInterpolant rbf = MakeInterpolant(c, ParamsFor(kernel, 20), d);
    const MatrixX3d before = Displacements(rbf, x);
    for (int rows : { 0, 19, 21 })
    {
      const std::string message = rbf.Solve(MatrixX3d::Zero(rows, 3));
      EXPECT_NE(message.find("Got " + std::to_string(rows) + " displacements for 20 centres"),
        std::string::npos)
        << "message: " << message;
    }
    MatrixX3d bad = d;
    bad(3, 2) = NaN;
    std::string message = rbf.Solve(bad);
    EXPECT_NE(message.find("non-finite"), std::string::npos) << "message: " << message;
    bad(3, 2) = -Inf;
    message = rbf.Solve(bad);
    EXPECT_NE(message.find("non-finite"), std::string::npos) << "message: " << message;
    // A failed Solve keeps the factorisation (still fitted) and the previous solution.
    EXPECT_TRUE(rbf.IsFitted());
    EXPECT_EQ(Displacements(rbf, x), before);
  }
}

// ---------------------------------------------------------------------------------------
// Edge and scale cases.

// k = 4 (the minimum): the projected system is empty and the polynomial interpolates.
TEST(RBFEdge, FourCentresArePurelyAffine)
{
  MatrixX3d c(4, 3);
  c << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  c = (c * 1.5).rowwise() + Lo.transpose();
  std::mt19937 rng(999);
  const MatrixX3d d = RandomDisplacements(rng, 4);
  for (RBFKernel kernel : AllKernels)
  {
    SCOPED_TRACE(KernelName(kernel));
    const RBFInterpolant rbf = MakeInterpolant(c, ParamsFor(kernel, 4), d);
    EXPECT_LE((Displacements(rbf, c) - d).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE(rbf.GetWeights().cwiseAbs().maxCoeff(), 1e-12);
  }
}

// A fit with no Solve yet maps with zero displacements (Fit solves for d = 0).
TEST(RBFEdge, FitWithoutSolveIsIdentity)
{
  const MatrixX3d c = GoodCentres();
  RBFInterpolant rbf;
  ASSERT_EQ(rbf.Fit(c, RBFOptions()), "");
  std::mt19937 rng(1001);
  const MatrixX3d x = RandomInBox(rng, 9, 0.5);
  EXPECT_LE(Displacements(rbf, x).cwiseAbs().maxCoeff(), 1e-15);
}

// 11. A larger triharmonic case: conditioning of the projected LDLT. One Fit, two Solves.
//  - A smooth displacement field (the realistic case): interpolated to 1e-8 relative.
//  - Random displacements at random centres: the weights are large (~1e4) and even a
//    backward-stable dense LU of the full saddle system leaves ~5e-9..1.5e-8 relative at
//    the centres, i.e. the double-precision floor eps * max_i sum_j |w_j| phi_ij. So there
//    the check is against that floor (measured 1.0-6.1x of it over 11 seeds), not 1e-8.
TEST(RBFLarge, TwoThousandTriharmonicCentresInterpolate)
{
  std::mt19937 rng(1111);
  const int k = 2000;
  const MatrixX3d c = RandomInBox(rng, k);
  const RBFOptions p; // Triharmonic
  RBFInterpolant rbf;
  ASSERT_EQ(rbf.Fit(c, p), "");

  constexpr double Pi = 3.14159265358979323846;
  MatrixX3d smooth(k, 3);
  for (int i = 0; i < k; ++i)
  {
    const Vector3d u = (c.row(i).transpose() - Lo) / L;
    smooth(i, 0) = 0.2 * std::sin(Pi * u[0] + 0.3) * std::cos(Pi * u[1]);
    smooth(i, 1) = 0.15 * std::cos(2 * Pi * u[2]) + 0.05 * u[0];
    smooth(i, 2) = 0.2 * std::sin(Pi * (u[0] + u[1] - u[2]));
  }
  ASSERT_EQ(rbf.Solve(smooth), "");
  double scale = smooth.cwiseAbs().maxCoeff();
  EXPECT_LE((Displacements(rbf, c) - smooth).cwiseAbs().maxCoeff(), 1e-8 * scale);

  const MatrixX3d random = RandomDisplacements(rng, k);
  ASSERT_EQ(rbf.Solve(random), "");
  scale = random.cwiseAbs().maxCoeff();
  const MatrixX3d& W = rbf.GetWeights();
  double floor = 0.0; // max_i sum_j |w_j| phi(|c_i - c_j|), per component
  for (int i = 0; i < k; ++i)
  {
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (int j = 0; j < k; ++j)
    {
      s += W.row(j).cwiseAbs() * RefPhi(p, (c.row(i) - c.row(j)).norm());
    }
    floor = std::max(floor, s.maxCoeff());
  }
  floor *= std::numeric_limits<double>::epsilon();
  const double residual = (Displacements(rbf, c) - random).cwiseAbs().maxCoeff();
  EXPECT_LE(residual, 50 * floor) << "relative residual " << residual / scale;
  EXPECT_LE(residual, 1e-7 * scale);
}

} // namespace
