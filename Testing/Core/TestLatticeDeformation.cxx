// Unit tests for deform::LatticeDeformation (free-form deformation lattices after
// Sederberg & Parry 1986, B-spline lattices and direct manipulation after Hsu, Hughes &
// Kaufman 1992) and its 1D bases.
//
// Independent references used here (none shares code with the implementation):
//   - Bernstein polynomials from the binomial closed form C(l,i) s^i (1-s)^(l-i);
//   - cardinal B-splines from the centred recursion
//       N_0 = 1 on [-1/2, 1/2),  N_d(x) = ((x + (d+1)/2) N_(d-1)(x + 1/2)
//                                        + ((d+1)/2 - x) N_(d-1)(x - 1/2)) / d,
//     and for cubics the textbook uniform basis (1-f)^3/6, (3f^3-6f^2+4)/6, ... (the
//     weights of vtkBSplineTransform);
//   - a dense evaluation looping over every control point with those weights;
//   - central finite differences for derivatives and Jacobians;
//   - direct manipulation checked against closed forms / normal equations solved with
//     Eigen's dense LDLT.
// Most tests use an oblique (sheared, rotated) frame with 4 x 3 x 5 control points.
#include "LatticeDeformation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace
{

using deform::LatticeBasis;
using deform::LatticeBorder;
using deform::LatticeDeformation;
using deform::LatticeOptions;
using deform::LatticeOutside;
using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

// A sheared, non-orthogonal frame (det ~ 5.4, no two edges orthogonal).
const Vector3d ObliqueOrigin(0.3, -1.2, 0.7);
Matrix3d ObliqueAxes()
{
  Matrix3d A;
  A.col(0) = Vector3d(2.0, 0.3, -0.2);
  A.col(1) = Vector3d(0.5, 1.5, 0.4);
  A.col(2) = Vector3d(-0.3, 0.2, 1.8);
  return A;
}

struct BasisConfig
{
  const char* Name;
  std::array<LatticeBasis, 3> Basis;
  std::array<int, 3> Degree;
};

constexpr LatticeBasis Bern = LatticeBasis::Bernstein;
constexpr LatticeBasis Spline = LatticeBasis::BSpline;
constexpr LatticeBasis Lin = LatticeBasis::Trilinear;

const BasisConfig AllConfigs[] = {
  { "Bernstein", { { Bern, Bern, Bern } }, { { 3, 3, 3 } } },
  { "BSpline1", { { Spline, Spline, Spline } }, { { 1, 1, 1 } } },
  { "BSpline2", { { Spline, Spline, Spline } }, { { 2, 2, 2 } } },
  { "BSpline3", { { Spline, Spline, Spline } }, { { 3, 3, 3 } } },
  { "BSpline5", { { Spline, Spline, Spline } }, { { 5, 5, 5 } } },
  { "Trilinear", { { Lin, Lin, Lin } }, { { 3, 3, 3 } } },
  { "Mixed", { { Bern, Spline, Lin } }, { { 3, 2, 3 } } },
  { "Mixed2", { { Spline, Bern, Spline } }, { { 3, 3, 4 } } },
};

// Border Zero (missing nodes have no displacement) unless asked: the dense references
// below model that border; the Extrapolated default has tests of its own.
LatticeOptions Params(const BasisConfig& c, std::array<int, 3> dims = { { 4, 3, 5 } },
  LatticeOutside outside = LatticeOutside::Unchanged, LatticeBorder border = LatticeBorder::Zero)
{
  LatticeOptions p;
  p.Border = border;
  p.Origin = ObliqueOrigin;
  p.Axes = ObliqueAxes();
  p.Dimensions = dims;
  p.Basis = c.Basis;
  p.Degree = c.Degree;
  p.Outside = outside;
  return p;
}

Vector3d World(const LatticeOptions& p, const Vector3d& local)
{
  return p.Origin + p.Axes * local;
}

Vector3d RandomLocal(std::mt19937& rng, double lo, double hi)
{
  std::uniform_real_distribution<double> u(lo, hi);
  const double a = u(rng);
  const double b = u(rng);
  const double c = u(rng);
  return Vector3d(a, b, c);
}

// A local point with at least one coordinate outside [0, 1] (by at least `margin`).
Vector3d RandomOutsideLocal(std::mt19937& rng, double margin)
{
  std::uniform_real_distribution<double> u(-0.6, 1.6);
  for (;;)
  {
    Vector3d s;
    for (int a = 0; a < 3; ++a)
    {
      s[a] = u(rng);
    }
    bool outside = false;
    bool nearBoundary = false;
    for (int a = 0; a < 3; ++a)
    {
      outside = outside || s[a] < 0.0 || s[a] > 1.0;
      nearBoundary = nearBoundary || std::abs(s[a]) < margin || std::abs(s[a] - 1.0) < margin;
    }
    if (outside && !nearBoundary)
    {
      return s;
    }
  }
}

MatrixX3d RandomDisplacements(std::mt19937& rng, Eigen::Index n, double scale)
{
  std::uniform_real_distribution<double> u(-scale, scale);
  MatrixX3d D(n, 3);
  for (Eigen::Index r = 0; r < n; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      D(r, c) = u(rng);
    }
  }
  return D;
}

// ---- independent references -------------------------------------------------------------

double Binomial(int n, int k)
{
  double b = 1.0;
  for (int i = 1; i <= k; ++i)
  {
    b = b * (n - k + i) / i;
  }
  return b;
}

double RefBernstein(int l, int i, double s)
{
  return Binomial(l, i) * std::pow(s, i) * std::pow(1.0 - s, l - i);
}

double RefCardinal(int d, double x)
{
  if (d == 0)
  {
    return (x >= -0.5 && x < 0.5) ? 1.0 : 0.0;
  }
  const double h = 0.5 * (d + 1);
  return ((x + h) * RefCardinal(d - 1, x + 0.5) + (h - x) * RefCardinal(d - 1, x - 0.5)) / d;
}

// Weight of node i of one axis at local coordinate s (already clamped as the policy says).
double RefAxisWeight(const LatticeOptions& p, int axis, double s, int i)
{
  const int l = p.Dimensions[axis] - 1;
  switch (p.Basis[axis])
  {
    case LatticeBasis::Bernstein:
      return RefBernstein(l, i, s);
    case LatticeBasis::Trilinear:
      return RefCardinal(1, l * s - i);
    default:
      return RefCardinal(p.Degree[axis], l * s - i);
  }
}

// Dense evaluation: loops over every control point.
Vector3d RefDisplacement(const LatticeOptions& p, const MatrixX3d& D, const Vector3d& x)
{
  Vector3d s = p.Axes.inverse() * (x - p.Origin);
  for (int a = 0; a < 3; ++a)
  {
    if (s[a] < 0.0 || s[a] > 1.0)
    {
      if (p.Outside == LatticeOutside::Unchanged)
      {
        return Vector3d::Zero();
      }
      s[a] = std::min(std::max(s[a], 0.0), 1.0);
    }
  }
  const auto& d = p.Dimensions;
  Vector3d sum = Vector3d::Zero();
  for (int k = 0; k < d[2]; ++k)
  {
    for (int j = 0; j < d[1]; ++j)
    {
      for (int i = 0; i < d[0]; ++i)
      {
        const double w = RefAxisWeight(p, 0, s[0], i) * RefAxisWeight(p, 1, s[1], j) *
          RefAxisWeight(p, 2, s[2], k);
        sum += w * D.row(i + d[0] * (j + d[1] * k)).transpose();
      }
    }
  }
  return sum;
}

// Regular grid built directly from the definition (not with GetRestControlPoints).
MatrixX3d RegularGrid(const Vector3d& o, const Matrix3d& A, const std::array<int, 3>& d)
{
  MatrixX3d P(d[0] * d[1] * d[2], 3);
  int r = 0;
  for (int k = 0; k < d[2]; ++k)
  {
    for (int j = 0; j < d[1]; ++j)
    {
      for (int i = 0; i < d[0]; ++i, ++r)
      {
        P.row(r) = (o + double(i) / (d[0] - 1) * A.col(0) + double(j) / (d[1] - 1) * A.col(1) +
          double(k) / (d[2] - 1) * A.col(2))
                     .transpose();
      }
    }
  }
  return P;
}

Matrix3d FiniteDifferenceJacobian(
  const LatticeDeformation& lat, const MatrixX3d& D, const Vector3d& x, double h)
{
  Matrix3d J;
  for (int c = 0; c < 3; ++c)
  {
    const Vector3d e = h * Vector3d::Unit(c);
    J.col(c) = (lat.Map(x + e, D) - lat.Map(x - e, D)) / (2.0 * h);
  }
  return J;
}

// Dense weight row of one point (from Support).
Eigen::RowVectorXd WeightRow(const LatticeDeformation& lat, const Vector3d& x)
{
  std::vector<Eigen::Index> idx(lat.GetMaximumSupportSize());
  std::vector<double> w(idx.size());
  const int n = lat.Support(x, idx.data(), w.data(), nullptr);
  Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(lat.GetNumberOfControlPoints());
  for (int e = 0; e < n; ++e)
  {
    b[idx[e]] += w[e];
  }
  return b;
}

MatrixXd DenseWeights(const LatticeDeformation& lat, const MatrixX3d& points)
{
  MatrixXd B(points.rows(), lat.GetNumberOfControlPoints());
  for (Eigen::Index q = 0; q < points.rows(); ++q)
  {
    B.row(q) = WeightRow(lat, points.row(q).transpose());
  }
  return B;
}

bool Contains(const std::string& s, const std::string& what)
{
  return s.find(what) != std::string::npos;
}

// ---- 1D bases ---------------------------------------------------------------------------

TEST(LatticeBasis1D, BernsteinMatchesBinomialFormAndHasLinearPrecision)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int l = 0; l <= 12; ++l)
  {
    std::vector<double> v(l + 1), dv(l + 1), vp(l + 1), vm(l + 1);
    for (int trial = 0; trial < 20; ++trial)
    {
      const double s = trial == 0 ? 0.0 : (trial == 1 ? 1.0 : u(rng));
      deform::BernsteinBasis(l, s, v.data(), dv.data());
      double sum = 0.0;
      double mean = 0.0;
      for (int i = 0; i <= l; ++i)
      {
        EXPECT_NEAR(v[i], RefBernstein(l, i, s), 1e-14) << "l " << l << " i " << i;
        EXPECT_GE(v[i], 0.0);
        sum += v[i];
        mean += l > 0 ? v[i] * i / l : 0.0;
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
      if (l > 0)
      {
        EXPECT_NEAR(mean, s, 1e-14) << "linear precision sum_i B_i^l(s) i/l = s, l " << l;
      }
      // Derivatives against central differences of the closed form.
      if (s > 1e-3 && s < 1.0 - 1e-3)
      {
        const double h = 1e-6;
        for (int i = 0; i <= l; ++i)
        {
          const double fd = (RefBernstein(l, i, s + h) - RefBernstein(l, i, s - h)) / (2 * h);
          EXPECT_NEAR(dv[i], fd, 1e-7 * std::max(1.0, std::abs(fd))) << "l " << l << " i " << i;
        }
      }
    }
  }
  // End-point interpolation: B_0(0) = 1, B_l(1) = 1.
  std::vector<double> v(6);
  deform::BernsteinBasis(5, 0.0, v.data(), nullptr);
  EXPECT_EQ(v[0], 1.0);
  deform::BernsteinBasis(5, 1.0, v.data(), nullptr);
  EXPECT_EQ(v[5], 1.0);
}

TEST(LatticeBasis1D, CardinalBSplineMatchesRecursiveDefinition)
{
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-4.0, 9.0);
  for (int d = 1; d <= 5; ++d)
  {
    double v[6], dv[6];
    for (int trial = 0; trial < 200; ++trial)
    {
      // Some trials exactly on knots and node midpoints.
      const double x = trial < 10 ? 0.5 * (trial - 3) : u(rng);
      const int first = deform::CardinalBSplineBasis(d, x, v, dv);
      const int expectedFirst =
        d % 2 ? int(std::floor(x)) - (d - 1) / 2 : int(std::floor(x + 0.5)) - d / 2;
      EXPECT_EQ(first, expectedFirst) << "d " << d << " x " << x;
      double sum = 0.0;
      double mean = 0.0;
      for (int r = 0; r <= d; ++r)
      {
        const int node = first + r;
        EXPECT_NEAR(v[r], RefCardinal(d, x - node), 1e-14) << "d " << d << " x " << x;
        EXPECT_GE(v[r], 0.0);
        sum += v[r];
        mean += v[r] * node;
      }
      // The d+1 nodes returned are all nodes where N_d is not zero.
      EXPECT_EQ(RefCardinal(d, x - (first - 1)), 0.0);
      EXPECT_EQ(RefCardinal(d, x - (first + d + 1)), 0.0);
      EXPECT_NEAR(sum, 1.0, 1e-14);
      EXPECT_NEAR(mean, x, 1e-13);
      // Derivatives: central differences of the reference, away from knots.
      const double knotOffset = d % 2 ? x - std::floor(x) : x + 0.5 - std::floor(x + 0.5);
      if (knotOffset > 1e-3 && knotOffset < 1.0 - 1e-3)
      {
        const double h = 1e-6;
        for (int r = 0; r <= d; ++r)
        {
          const double y = x - (first + r);
          const double fd = (RefCardinal(d, y + h) - RefCardinal(d, y - h)) / (2 * h);
          EXPECT_NEAR(dv[r], fd, 1e-8) << "d " << d << " x " << x;
        }
      }
    }
  }
  // The cubic is the uniform cubic B-spline basis of vtkBSplineTransform (nodes
  // floor(x)-1 .. floor(x)+2, f = x - floor(x)).
  for (int trial = 0; trial < 50; ++trial)
  {
    const double x = u(rng);
    const double f = x - std::floor(x);
    const double vtk[4] = { (1 - f) * (1 - f) * (1 - f) / 6, (3 * f * f * f - 6 * f * f + 4) / 6,
      (-3 * f * f * f + 3 * f * f + 3 * f + 1) / 6, f * f * f / 6 };
    const double dvtk[4] = { -(1 - f) * (1 - f) / 2, (9 * f * f - 12 * f) / 6,
      (-9 * f * f + 6 * f + 3) / 6, f * f / 2 };
    double v[4], dv[4];
    const int first = deform::CardinalBSplineBasis(3, x, v, dv);
    EXPECT_EQ(first, int(std::floor(x)) - 1);
    for (int r = 0; r < 4; ++r)
    {
      EXPECT_NEAR(v[r], vtk[r], 1e-15);
      EXPECT_NEAR(dv[r], dvtk[r], 1e-14);
    }
  }
  double v[4];
  deform::CardinalBSplineBasis(3, 2.0, v, nullptr);
  EXPECT_NEAR(v[0], 1.0 / 6, 1e-16);
  EXPECT_NEAR(v[1], 2.0 / 3, 1e-16);
  EXPECT_NEAR(v[2], 1.0 / 6, 1e-16);
  EXPECT_EQ(v[3], 0.0);
}

// ---- the lattice map --------------------------------------------------------------------

TEST(LatticeIdentity, UndeformedLatticeIsExactIdentity)
{
  std::mt19937 rng(3);
  for (const BasisConfig& c : AllConfigs)
  {
    for (LatticeOutside outside : { LatticeOutside::Unchanged, LatticeOutside::Continued })
    {
      const LatticeOptions p = Params(c, { { 4, 3, 5 } }, outside);
      ASSERT_EQ(LatticeDeformation::Validate(p), "");
      const LatticeDeformation lat(p);
      const MatrixX3d D = MatrixX3d::Zero(lat.GetNumberOfControlPoints(), 3);
      for (int trial = 0; trial < 100; ++trial)
      {
        const Vector3d x = World(p, RandomLocal(rng, -0.5, 1.5));
        Matrix3d J;
        const Vector3d y = lat.Map(x, D, &J);
        EXPECT_EQ(y, x) << c.Name;
        EXPECT_EQ(J, Matrix3d::Identity()) << c.Name;
      }
      // The control points themselves.
      const MatrixX3d P = lat.GetRestControlPoints();
      MatrixX3d out(P.rows(), 3);
      for (Eigen::Index r = 0; r < P.rows(); ++r)
      {
        out.row(r) = lat.Map(P.row(r).transpose(), D).transpose();
      }
      EXPECT_EQ(out, P) << c.Name;
    }
  }
}

// P' = M P + b for every control point.
MatrixX3d AffineDisplacements(const MatrixX3d& P, const Matrix3d& M, const Vector3d& b)
{
  MatrixX3d D(P.rows(), 3);
  for (Eigen::Index r = 0; r < P.rows(); ++r)
  {
    const Vector3d x = P.row(r).transpose();
    D.row(r) = (M * x + b - x).transpose();
  }
  return D;
}

Matrix3d SomeAffine(Vector3d& b)
{
  Matrix3d M;
  M << 1.2, 0.3, -0.1, -0.2, 0.9, 0.25, 0.15, -0.05, 1.1;
  b = Vector3d(0.4, -0.7, 0.2);
  return M;
}

TEST(LatticeAffine, BernsteinAndTrilinearReproduceAffineMapsInside)
{
  std::mt19937 rng(4);
  Vector3d b;
  const Matrix3d M = SomeAffine(b);
  const BasisConfig configs[] = { AllConfigs[0], AllConfigs[1], AllConfigs[5],
    { "BernsteinTrilinear", { { Bern, Lin, Bern } }, { { 3, 3, 3 } } } };
  for (const BasisConfig& c : configs)
  {
    const LatticeOptions p = Params(c);
    const LatticeDeformation lat(p);
    const MatrixX3d D = AffineDisplacements(RegularGrid(p.Origin, p.Axes, p.Dimensions), M, b);
    for (int trial = 0; trial < 200; ++trial)
    {
      const Vector3d x = World(p, RandomLocal(rng, 0.0, 1.0));
      Matrix3d J;
      const Vector3d y = lat.Map(x, D, &J);
      EXPECT_LT((y - (M * x + b)).norm(), 1e-10) << c.Name;
      EXPECT_LT((J - M).norm(), 1e-10) << c.Name;
    }
  }
}

TEST(LatticeAffine, CubicBSplineReproducesAffineMapsOnlyAwayFromTheBoundary)
{
  // The cardinal cubic reproduces linear functions where all 4 nodes of a span exist,
  // l s in [1, l-1] per axis (here 6 x 5 x 7 control points), but not nearer the boundary,
  // where missing nodes count as zero.
  std::mt19937 rng(5);
  Vector3d b;
  const Matrix3d M = SomeAffine(b);
  const LatticeOptions p = Params(AllConfigs[3], { { 6, 5, 7 } });
  const LatticeDeformation lat(p);
  const MatrixX3d D = AffineDisplacements(lat.GetRestControlPoints(), M, b);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    Vector3d s;
    for (int a = 0; a < 3; ++a)
    {
      const int l = p.Dimensions[a] - 1;
      s[a] = (1.0 + (l - 2) * u(rng)) / l; // l s in [1, l-1]
    }
    const Vector3d x = World(p, s);
    Matrix3d J;
    const Vector3d y = lat.Map(x, D, &J);
    EXPECT_LT((y - (M * x + b)).norm(), 1e-10);
    EXPECT_LT((J - M).norm(), 1e-10);
  }
  // At least 2 node spacings in: the same (a subset of the above, the brief's region).
  double maxBoundaryError = 0.0;
  for (int trial = 0; trial < 50; ++trial)
  {
    Vector3d s = RandomLocal(rng, 0.2, 0.8);
    s[trial % 3] = 0.1 * u(rng); // within one node spacing (1/5 .. 1/6) of a face
    const Vector3d x = World(p, s);
    maxBoundaryError = std::max(maxBoundaryError, (lat.Map(x, D) - (M * x + b)).norm());
  }
  EXPECT_GT(maxBoundaryError, 1e-6) << "near the boundary the cubic lattice is not affine";
}

TEST(LatticeWeights, PartitionOfUnityAndNonNegativity)
{
  std::mt19937 rng(6);
  for (const BasisConfig& c : AllConfigs)
  {
    const LatticeOptions p = Params(c, { { 6, 5, 7 } });
    const LatticeDeformation lat(p);
    std::vector<Eigen::Index> idx(lat.GetMaximumSupportSize());
    std::vector<double> w(idx.size());
    // Region where every axis has all its nodes: l s in [(d-1)/2, l - (d-1)/2] (B-spline).
    Vector3d lo, hi;
    for (int a = 0; a < 3; ++a)
    {
      const int l = p.Dimensions[a] - 1;
      const int d = c.Basis[a] == Spline ? c.Degree[a] : (c.Basis[a] == Lin ? 1 : 0);
      const double margin = d > 0 ? 0.5 * (d - 1) / l : 0.0;
      lo[a] = margin;
      hi[a] = 1.0 - margin;
    }
    double minSum = 2.0;
    for (int trial = 0; trial < 300; ++trial)
    {
      const Vector3d s = RandomLocal(rng, 0.0, 1.0);
      const int n = lat.Support(World(p, s), idx.data(), w.data(), nullptr);
      ASSERT_GT(n, 0);
      double sum = 0.0;
      for (int e = 0; e < n; ++e)
      {
        EXPECT_GE(w[e], 0.0) << c.Name;
        sum += w[e];
      }
      EXPECT_LE(sum, 1.0 + 1e-14) << c.Name;
      minSum = std::min(minSum, sum);
      if ((s.array() >= lo.array()).all() && (s.array() <= hi.array()).all())
      {
        EXPECT_NEAR(sum, 1.0, 1e-14) << c.Name;
      }
    }
    const bool allInterpolating = std::all_of(c.Basis.begin(), c.Basis.end(),
                                    [&](LatticeBasis b) { return b == Bern || b == Lin; }) ||
      std::string(c.Name) == "BSpline1";
    if (allInterpolating)
    {
      EXPECT_NEAR(minSum, 1.0, 1e-14) << c.Name << ": sums to 1 everywhere inside";
    }
    else
    {
      EXPECT_LT(minSum, 1.0 - 1e-3) << c.Name << ": missing nodes near the boundary";
    }
  }
}

TEST(LatticeContinuity, BSplinesAreCdMinus1AcrossKnots)
{
  // Along S, fit the degree-d polynomial of each side of a knot from d+1 samples on that
  // side only (exact: the map is one polynomial per span), then compare the derivatives
  // at the knot: orders 0..d-1 must agree (C^(d-1)), order d must jump (so the check would
  // see a missing smoothness: e.g. degree 1 is C0 but not C1, the cubic C2 but not C3).
  std::mt19937 rng(7);
  for (int d = 1; d <= 5; ++d)
  {
    BasisConfig c = { "line", { { Spline, Bern, Spline } }, { { d, 3, 3 } } };
    const LatticeOptions p = Params(c, { { 7, 3, 5 } });
    const LatticeDeformation lat(p);
    const MatrixX3d D = RandomDisplacements(rng, lat.GetNumberOfControlPoints(), 0.2);
    const int l = p.Dimensions[0] - 1;
    const double knot = d % 2 ? 3.0 : 2.5; // node plane (odd) or mid-plane (even), node units
    const double h = 0.1;
    const Vector3d tu = RandomLocal(rng, 0.1, 0.9);
    Eigen::MatrixXd derivatives[2]; // (d+1) x 3 per side: row j = j-th derivative at the knot
    for (int side = 0; side < 2; ++side)
    {
      const double sign = side == 0 ? -1.0 : 1.0;
      MatrixXd V(d + 1, d + 1);
      MatrixXd F(d + 1, 3);
      for (int k = 0; k <= d; ++k)
      {
        const double tau = sign * (k + 1) * h;
        for (int j = 0; j <= d; ++j)
        {
          V(k, j) = std::pow(tau, j);
        }
        const Vector3d x = World(p, Vector3d((knot + tau) / l, tu[1], tu[2]));
        F.row(k) = lat.Displacement(x, D).transpose();
      }
      MatrixXd coeffs = V.fullPivLu().solve(F);
      double factorial = 1.0;
      for (int j = 0; j <= d; ++j)
      {
        factorial *= j > 0 ? j : 1;
        coeffs.row(j) *= factorial;
      }
      derivatives[side] = coeffs;
    }
    for (int j = 0; j <= d; ++j)
    {
      const double scale = std::max(derivatives[0].row(j).norm(), derivatives[1].row(j).norm());
      const double jump = (derivatives[0].row(j) - derivatives[1].row(j)).norm();
      ASSERT_GT(scale, 1e-3) << "degree " << d << " derivative " << j;
      if (j < d)
      {
        const double tol = j == 0 ? 1e-12 : (j == 1 ? 1e-9 : 1e-6);
        EXPECT_LT(jump, tol * scale) << "degree " << d << ": C" << j << " at the knot";
      }
      else
      {
        EXPECT_GT(jump, 1e-3 * scale) << "degree " << d << ": derivative " << j << " jumps";
      }
    }
  }
}

TEST(LatticeJacobian, MatchesCentralDifferences)
{
  std::mt19937 rng(8);
  for (const BasisConfig& c : AllConfigs)
  {
    for (LatticeOutside outside : { LatticeOutside::Unchanged, LatticeOutside::Continued })
    {
      const LatticeOptions p = Params(c, { { 4, 3, 5 } }, outside);
      const LatticeDeformation lat(p);
      const MatrixX3d D = RandomDisplacements(rng, lat.GetNumberOfControlPoints(), 0.3);
      int checked = 0;
      for (int trial = 0; trial < 80; ++trial)
      {
        const Vector3d s =
          trial % 4 == 3 ? RandomOutsideLocal(rng, 1e-3) : RandomLocal(rng, 1e-3, 1 - 1e-3);
        // Central differences need the map smooth within h: skip points near the knots of
        // degree-1 axes (C0 there); clamped directions are constant.
        bool nearKink = false;
        for (int a = 0; a < 3; ++a)
        {
          if ((c.Basis[a] == Lin || (c.Basis[a] == Spline && c.Degree[a] == 1)) && s[a] >= 0 &&
            s[a] <= 1)
          {
            const double xa = (p.Dimensions[a] - 1) * s[a];
            nearKink = nearKink || std::abs(xa - std::round(xa)) < 1e-3;
          }
        }
        if (nearKink)
        {
          continue;
        }
        const Vector3d x = World(p, s);
        Matrix3d J;
        lat.Map(x, D, &J);
        const Matrix3d fd = FiniteDifferenceJacobian(lat, D, x, 1e-6);
        EXPECT_LT((J - fd).norm(), 1e-6 * std::max(1.0, J.norm()))
          << c.Name << " at local " << s.transpose();
        const int clamped = int((s.array() < 0).count() + (s.array() > 1).count());
        if ((clamped > 0 && outside == LatticeOutside::Unchanged) || clamped == 3)
        {
          // Unchanged outside; Continued beyond a corner (all directions clamped).
          EXPECT_EQ(J, Matrix3d::Identity()) << c.Name;
        }
        else
        {
          EXPECT_GT((J - Matrix3d::Identity()).norm(), 1e-3) << "the test sees the deformation";
        }
        ++checked;
      }
      EXPECT_GT(checked, 70);
    }
  }
}

TEST(LatticeJacobian, IsOneSidedFromInsideOnTheFaces)
{
  // On the faces s = 0 and s = 1 (knots for odd degrees) the Jacobian is the derivative
  // of the inside span: compare J v, v the inward edge direction, with the 3-point
  // one-sided difference (exact for the quadratic and linear pieces, O(h^2) for cubics).
  std::mt19937 rng(17);
  for (const BasisConfig& c : { AllConfigs[1], AllConfigs[2], AllConfigs[3], AllConfigs[5] })
  {
    const LatticeOptions p = Params(c);
    const LatticeDeformation lat(p);
    const MatrixX3d D = RandomDisplacements(rng, lat.GetNumberOfControlPoints(), 0.3);
    for (int axis = 0; axis < 3; ++axis)
    {
      for (int side = 0; side < 2; ++side)
      {
        for (int trial = 0; trial < 5; ++trial)
        {
          Vector3d s = RandomLocal(rng, 0.05, 0.95);
          s[axis] = side;
          const Vector3d x = World(p, s);
          const Vector3d v = (side ? -1.0 : 1.0) * p.Axes.col(axis);
          const double h = 1e-5;
          Matrix3d J;
          const Vector3d y0 = lat.Map(x, D, &J);
          const Vector3d fd =
            (-3.0 * y0 + 4.0 * lat.Map(x + h * v, D) - lat.Map(x + 2 * h * v, D)) / (2 * h);
          EXPECT_LT((J * v - fd).norm(), 1e-6 * std::max(1.0, fd.norm()))
            << c.Name << " axis " << axis << " side " << side;
        }
      }
    }
  }
}

TEST(LatticeOutsidePolicy, UnchangedLeavesOutsidePointsAndCountsTheBoundaryInside)
{
  std::mt19937 rng(9);
  for (const BasisConfig& c : AllConfigs)
  {
    const LatticeOptions p = Params(c);
    const LatticeDeformation lat(p);
    const MatrixX3d D = RandomDisplacements(rng, lat.GetNumberOfControlPoints(), 0.3);
    for (int trial = 0; trial < 100; ++trial)
    {
      const Vector3d x = World(p, RandomOutsideLocal(rng, 1e-6));
      Matrix3d J;
      EXPECT_EQ(lat.Map(x, D, &J), x) << c.Name;
      EXPECT_EQ(J, Matrix3d::Identity()) << c.Name;
    }
  }
  // Bernstein interpolates the corner control points, so a rest corner (on the boundary)
  // goes to the moved corner: the boundary is inside.
  const LatticeOptions p = Params(AllConfigs[0]);
  const LatticeDeformation lat(p);
  const MatrixX3d D = RandomDisplacements(rng, lat.GetNumberOfControlPoints(), 0.3);
  const MatrixX3d P = lat.GetRestControlPoints();
  for (int k : { 0, 4 })
  {
    for (int j : { 0, 2 })
    {
      for (int i : { 0, 3 })
      {
        const Eigen::Index r = lat.FlatIndex(i, j, k);
        const Vector3d y = lat.Map(P.row(r).transpose(), D);
        EXPECT_LT((y - (P.row(r) + D.row(r)).transpose()).norm(), 1e-12) << "corner " << r;
      }
    }
  }
}

TEST(LatticeOutsidePolicy, ContinuedIsContinuousAcrossTheBoundary)
{
  std::mt19937 rng(10);
  for (const BasisConfig& c : { AllConfigs[0], AllConfigs[3], AllConfigs[6] })
  {
    const LatticeOptions p = Params(c, { { 4, 3, 5 } }, LatticeOutside::Continued);
    const LatticeDeformation continued(p);
    const LatticeDeformation unchanged(Params(c, { { 4, 3, 5 } }, LatticeOutside::Unchanged));
    const MatrixX3d D = RandomDisplacements(rng, continued.GetNumberOfControlPoints(), 0.3);
    for (int axis = 0; axis < 3; ++axis)
    {
      for (int side = 0; side < 2; ++side)
      {
        for (int trial = 0; trial < 10; ++trial)
        {
          Vector3d in = RandomLocal(rng, 0.1, 0.9);
          Vector3d out = in;
          Vector3d far = in;
          Vector3d face = in;
          in[axis] = side ? 1 - 1e-9 : 1e-9;
          out[axis] = side ? 1 + 1e-9 : -1e-9;
          far[axis] = side ? 1.3 : -0.3;
          face[axis] = side;
          const Vector3d yIn = continued.Map(World(p, in), D);
          const Vector3d yOut = continued.Map(World(p, out), D);
          EXPECT_LT((yIn - yOut).norm(), 1e-7) << c.Name;
          // Unchanged jumps there (the boundary control points moved).
          EXPECT_GT(
            (unchanged.Map(World(p, in), D) - unchanged.Map(World(p, out), D)).norm(), 1e-3);
          // Far outside: the displacement of the boundary point, != Unchanged.
          const Vector3d xFar = World(p, far);
          const Vector3d yFar = continued.Map(xFar, D);
          EXPECT_LT((yFar - xFar - continued.Displacement(World(p, face), D)).norm(), 1e-13);
          EXPECT_LT((yFar - xFar - RefDisplacement(p, D, World(p, face))).norm(), 1e-13);
          EXPECT_GT((yFar - unchanged.Map(xFar, D)).norm(), 1e-3) << c.Name;
        }
      }
    }
  }
}

TEST(LatticeSupport, SparseSumEqualsDenseEvaluation)
{
  std::mt19937 rng(11);
  for (const BasisConfig& c : AllConfigs)
  {
    for (LatticeOutside outside : { LatticeOutside::Unchanged, LatticeOutside::Continued })
    {
      const LatticeOptions p = Params(c, { { 6, 5, 7 } }, outside);
      const LatticeDeformation lat(p);
      const Eigen::Index N = lat.GetNumberOfControlPoints();
      const MatrixX3d D = RandomDisplacements(rng, N, 0.3);
      const int count = 120;
      Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> X(count, 3);
      for (int q = 0; q < count; ++q)
      {
        const Vector3d s = q % 3 == 2 ? RandomOutsideLocal(rng, 1e-6) : RandomLocal(rng, 0, 1);
        X.row(q) = World(p, s).transpose();
      }
      std::vector<Eigen::Index> idx(lat.GetMaximumSupportSize());
      std::vector<double> w(idx.size());
      for (int q = 0; q < count; ++q)
      {
        const Vector3d x = X.row(q).transpose();
        const int n = lat.Support(x, idx.data(), w.data(), nullptr);
        ASSERT_LE(n, lat.GetMaximumSupportSize());
        std::set<Eigen::Index> unique(idx.begin(), idx.begin() + n);
        EXPECT_EQ(unique.size(), std::size_t(n)) << c.Name;
        Vector3d sum = Vector3d::Zero();
        for (int e = 0; e < n; ++e)
        {
          ASSERT_GE(idx[e], 0);
          ASSERT_LT(idx[e], N);
          sum += w[e] * D.row(idx[e]).transpose();
        }
        EXPECT_LT((sum - RefDisplacement(p, D, x)).norm(), 1e-14) << c.Name;
        EXPECT_LT((lat.Displacement(x, D) - sum).norm(), 1e-15) << c.Name;
      }
      // Binding + sparse apply == MapPoints, bitwise (same sums).
      const deform::LatticeBinding binding = lat.Bind(count, X.data(), true);
      Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Y1(count, 3), Y2(count, 3);
      std::vector<double> J1(9 * count), J2(9 * count);
      lat.MapPoints(D, count, X.data(), Y1.data(), J1.data());
      ASSERT_TRUE(deform::ApplyLatticeBinding(binding, D, count, X.data(), Y2.data(), J2.data()));
      EXPECT_EQ(Y1, Y2) << c.Name;
      EXPECT_EQ(J1, J2) << c.Name;
      for (int q = 0; q < count; ++q)
      {
        Matrix3d J;
        const Vector3d y = lat.Map(X.row(q).transpose(), D, &J);
        EXPECT_EQ(y, Y1.row(q).transpose());
        EXPECT_EQ(J, (Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&J1[9 * q])));
      }
      // The sparse weight matrix gives the same displacements.
      const MatrixX3d XB = X;
      const MatrixX3d BD = lat.WeightMatrix(XB) * D;
      EXPECT_LT((BD - (Y1 - X)).cwiseAbs().maxCoeff(), 1e-14) << c.Name;
      // Mismatched binding / jacobians without gradients are refused.
      const deform::LatticeBinding noGradients = lat.Bind(count, X.data(), false);
      EXPECT_FALSE(
        deform::ApplyLatticeBinding(noGradients, D, count, X.data(), Y2.data(), J2.data()));
      EXPECT_TRUE(deform::ApplyLatticeBinding(noGradients, D, count, X.data(), Y2.data(), nullptr));
      EXPECT_EQ(Y1, Y2);
      EXPECT_FALSE(
        deform::ApplyLatticeBinding(binding, D, count - 1, X.data(), Y2.data(), nullptr));
      EXPECT_FALSE(deform::ApplyLatticeBinding(
        binding, D.topRows(N - 1), count, X.data(), Y2.data(), nullptr));
    }
  }
  // Support size (d+1)^3 for interior cubic points; fewer nearer the boundary.
  const LatticeOptions p = Params(AllConfigs[3], { { 6, 5, 7 } });
  const LatticeDeformation lat(p);
  EXPECT_EQ(lat.GetMaximumSupportSize(), 64);
  std::vector<Eigen::Index> idx(64);
  std::vector<double> w(64);
  for (int trial = 0; trial < 50; ++trial)
  {
    Vector3d s;
    for (int a = 0; a < 3; ++a)
    {
      const int l = p.Dimensions[a] - 1;
      s[a] = (1.0 + (l - 2) * std::uniform_real_distribution<double>(0, 0.999)(rng)) / l;
    }
    EXPECT_EQ(lat.Support(World(p, s), idx.data(), w.data(), nullptr), 64);
    s[trial % 3] = 0.05; // node units 0.25..0.3: the node -1 is missing
    EXPECT_EQ(lat.Support(World(p, s), idx.data(), w.data(), nullptr), 48);
  }
  EXPECT_EQ(
    LatticeDeformation(Params(AllConfigs[0], { { 6, 5, 7 } })).GetMaximumSupportSize(), 210);
}

// ---- direct manipulation ----------------------------------------------------------------

TEST(LatticeManipulation, SingleConstraintIsReachedWithMinimumNorm)
{
  std::mt19937 rng(12);
  const LatticeOptions p = Params(AllConfigs[3], { { 4, 4, 4 } });
  const LatticeDeformation lat(p);
  for (int trial = 0; trial < 5; ++trial)
  {
    const Vector3d c = World(p, RandomLocal(rng, 0.05, 0.95));
    const Vector3d t = c + RandomLocal(rng, -0.4, 0.4);
    const auto r = lat.GetNumberOfControlPoints();
    const deform::LatticeManipulationResult res =
      deform::LatticeDirectManipulation(lat, c.transpose(), t.transpose());
    ASSERT_EQ(res.Message, "");
    ASSERT_EQ(res.Displacements.rows(), r);
    EXPECT_LT((lat.Map(c, res.Displacements) - t).norm(), 1e-10);
    EXPECT_LT(res.MaxResidual, 1e-10);
    EXPECT_EQ(res.Rank, 1);
    // Minimum norm for one constraint: D = b^T (t - c)^T / (b . b).
    const Eigen::RowVectorXd b = WeightRow(lat, c);
    const MatrixX3d expected = b.transpose() * (t - c).transpose() / b.squaredNorm();
    EXPECT_LT((res.Displacements - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(
      (res.ControlPoints - lat.GetRestControlPoints() - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(LatticeManipulation, DeterminedAndUnderdeterminedConstraintsAreReached)
{
  std::mt19937 rng(13);
  struct Case
  {
    BasisConfig Config;
    std::array<int, 3> Dims;
    int Q;
  };
  const Case cases[] = { { AllConfigs[0], { { 2, 2, 2 } }, 8 }, // square B
    { AllConfigs[3], { { 4, 3, 5 } }, 12 }, { AllConfigs[6], { { 4, 3, 5 } }, 20 } };
  for (const Case& k : cases)
  {
    const LatticeOptions p = Params(k.Config, k.Dims);
    const LatticeDeformation lat(p);
    MatrixX3d C(k.Q, 3), T(k.Q, 3);
    for (int q = 0; q < k.Q; ++q)
    {
      C.row(q) = World(p, RandomLocal(rng, 0.05, 0.95)).transpose();
      T.row(q) = C.row(q) + RandomLocal(rng, -0.2, 0.2).transpose();
    }
    const deform::LatticeManipulationResult res = deform::LatticeDirectManipulation(lat, C, T);
    ASSERT_EQ(res.Message, "");
    EXPECT_EQ(res.Rank, k.Q);
    for (int q = 0; q < k.Q; ++q)
    {
      EXPECT_LT(
        (lat.Map(C.row(q).transpose(), res.Displacements) - T.row(q).transpose()).norm(), 1e-10)
        << k.Config.Name;
    }
    EXPECT_LT(res.MaxResidual, 1e-10);
    EXPECT_LE(res.RMSResidual, res.MaxResidual);
    // Minimum norm: D = B^T (B B^T)^-1 (T - C).
    const MatrixXd B = DenseWeights(lat, C);
    const MatrixXd R = T - C;
    const MatrixXd expected = B.transpose() * (B * B.transpose()).ldlt().solve(R);
    EXPECT_LT(
      (res.Displacements - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff())
      << k.Config.Name;
  }
}

TEST(LatticeManipulation, OverdeterminedConstraintsGiveTheLeastSquaresResidual)
{
  std::mt19937 rng(14);
  const LatticeOptions p = Params(AllConfigs[5], { { 3, 2, 2 } }); // trilinear, N = 12
  const LatticeDeformation lat(p);
  const int Q = 30;
  MatrixX3d C(Q, 3), T(Q, 3);
  for (int q = 0; q < Q; ++q)
  {
    C.row(q) = World(p, RandomLocal(rng, 0.0, 1.0)).transpose();
    T.row(q) = C.row(q) + RandomLocal(rng, -0.3, 0.3).transpose(); // inconsistent
  }
  const deform::LatticeManipulationResult res = deform::LatticeDirectManipulation(lat, C, T);
  ASSERT_EQ(res.Message, "");
  EXPECT_EQ(res.Rank, lat.GetNumberOfControlPoints());
  // Normal equations (B^T B) D = B^T (T - C).
  const MatrixXd B = DenseWeights(lat, C);
  const MatrixXd D = (B.transpose() * B).ldlt().solve(B.transpose() * (T - C));
  const MatrixXd E = B * D - (T - C);
  const Eigen::VectorXd norms = E.rowwise().norm();
  const double rms = std::sqrt(norms.squaredNorm() / Q);
  ASSERT_GT(rms, 1e-3) << "the constraints are inconsistent";
  EXPECT_NEAR(res.RMSResidual, rms, 1e-9 * rms);
  EXPECT_NEAR(res.MaxResidual, norms.maxCoeff(), 1e-9 * rms);
  EXPECT_LT((res.Displacements - D).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LatticeManipulation, DuplicateConstraintsAreHandled)
{
  std::mt19937 rng(15);
  const LatticeOptions p = Params(AllConfigs[3]);
  const LatticeDeformation lat(p);
  MatrixX3d C(4, 3), T(4, 3);
  for (int q = 0; q < 4; ++q)
  {
    C.row(q) = World(p, RandomLocal(rng, 0.1, 0.9)).transpose();
    T.row(q) = C.row(q) + RandomLocal(rng, -0.2, 0.2).transpose();
  }
  const deform::LatticeManipulationResult base = deform::LatticeDirectManipulation(lat, C, T);
  ASSERT_EQ(base.Message, "");
  // Constraint 1 twice with the same target: same (minimum-norm) solution, all reached.
  MatrixX3d C2(5, 3), T2(5, 3);
  C2 << C, C.row(1);
  T2 << T, T.row(1);
  const deform::LatticeManipulationResult dup = deform::LatticeDirectManipulation(lat, C2, T2);
  ASSERT_EQ(dup.Message, "");
  EXPECT_EQ(dup.Rank, 4);
  EXPECT_LT(dup.MaxResidual, 1e-10);
  EXPECT_LT((dup.Displacements - base.Displacements).cwiseAbs().maxCoeff(), 1e-10);
  // Twice with different targets: the least-squares compromise is their mean.
  const Vector3d other = T.row(1).transpose() + Vector3d(0.1, -0.2, 0.05);
  T2.row(4) = other.transpose();
  const deform::LatticeManipulationResult split = deform::LatticeDirectManipulation(lat, C2, T2);
  ASSERT_EQ(split.Message, "");
  ASSERT_TRUE(split.Displacements.allFinite());
  const double half = 0.5 * (other - T.row(1).transpose()).norm();
  EXPECT_NEAR(split.MaxResidual, half, 1e-10);
  EXPECT_NEAR(split.RMSResidual, std::sqrt(2 * half * half / 5), 1e-10);
  EXPECT_LT(
    (lat.Map(C.row(1).transpose(), split.Displacements) - 0.5 * (other + T.row(1).transpose()))
      .norm(),
    1e-10);
}

TEST(LatticeManipulation, StartsFromCurrentDisplacements)
{
  std::mt19937 rng(16);
  const LatticeOptions p = Params(AllConfigs[2]);
  const LatticeDeformation lat(p);
  const MatrixX3d D0 = RandomDisplacements(rng, lat.GetNumberOfControlPoints(), 0.2);
  const Vector3d c = World(p, RandomLocal(rng, 0.1, 0.9));
  const Vector3d t = lat.Map(c, D0) + Vector3d(0.1, 0.2, -0.1);
  const deform::LatticeManipulationResult res =
    deform::LatticeDirectManipulation(lat, c.transpose(), t.transpose(), &D0);
  ASSERT_EQ(res.Message, "");
  EXPECT_LT((lat.Map(c, res.Displacements) - t).norm(), 1e-10);
  const Eigen::RowVectorXd b = WeightRow(lat, c);
  const Vector3d remaining = t - c - (b * D0).transpose();
  const MatrixX3d change = b.transpose() * remaining.transpose() / b.squaredNorm();
  EXPECT_LT((res.Displacements - D0 - change).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LatticeManipulation, ReportsErrors)
{
  const LatticeOptions p = Params(AllConfigs[3]);
  const LatticeDeformation lat(p);
  const Vector3d inside = World(p, Vector3d(0.5, 0.5, 0.5));
  const Vector3d outside = World(p, Vector3d(0.5, 1.2, 0.5));
  MatrixX3d C(2, 3);
  C << inside.transpose(), outside.transpose();
  const MatrixX3d T = C.array() + 0.1;

  auto res = deform::LatticeDirectManipulation(lat, MatrixX3d(0, 3), MatrixX3d(0, 3));
  EXPECT_TRUE(Contains(res.Message, "No constraint")) << res.Message;
  EXPECT_EQ(res.Displacements.rows(), 0);
  res = deform::LatticeDirectManipulation(lat, C, T.topRows(1));
  EXPECT_TRUE(Contains(res.Message, "does not match")) << res.Message;
  res = deform::LatticeDirectManipulation(lat, C, T);
  EXPECT_TRUE(Contains(res.Message, "Constraint point 1 ")) << res.Message;
  EXPECT_TRUE(Contains(res.Message, "no influence")) << res.Message;
  EXPECT_EQ(res.Displacements.rows(), 0);
  MatrixX3d Cn = C;
  Cn(0, 1) = NaN;
  res = deform::LatticeDirectManipulation(lat, Cn, T);
  EXPECT_TRUE(Contains(res.Message, "NaN")) << res.Message;
  const MatrixX3d wrong = MatrixX3d::Zero(5, 3);
  res = deform::LatticeDirectManipulation(lat, C.topRows(1), T.topRows(1), &wrong);
  EXPECT_TRUE(Contains(res.Message, "current displacements")) << res.Message;
  // Under Continued the outside point follows the boundary and can be moved.
  LatticeOptions pc = p;
  pc.Outside = LatticeOutside::Continued;
  const LatticeDeformation continued(pc);
  res = deform::LatticeDirectManipulation(continued, C, T);
  ASSERT_EQ(res.Message, "");
  EXPECT_LT(res.MaxResidual, 1e-10);
}

// ---- validation -------------------------------------------------------------------------

TEST(LatticeValidation, RestFrameChecks)
{
  const std::array<int, 3> dims = { { 4, 3, 5 } };
  const Matrix3d A = ObliqueAxes();
  const MatrixX3d P = RegularGrid(ObliqueOrigin, A, dims);
  // GetRestControlPoints gives the same grid.
  EXPECT_LT(
    (LatticeDeformation(Params(AllConfigs[3])).GetRestControlPoints() - P).cwiseAbs().maxCoeff(),
    1e-14);
  Vector3d o;
  Matrix3d axes;
  EXPECT_EQ(deform::ValidateLatticeFrame(P, dims, &o, &axes), "");
  EXPECT_LT((o - ObliqueOrigin).norm(), 1e-14);
  EXPECT_LT((axes - A).norm(), 1e-14);

  // Off by far less than the tolerance (1e-6 of the size ~ 3.3): still regular.
  MatrixX3d Q = P;
  Q(17, 1) += 1e-8;
  EXPECT_EQ(deform::ValidateLatticeFrame(Q, dims), "");
  // Moved control point 17 (i = 1, j = 1, k = 1).
  Q(17, 1) += 0.01;
  std::string msg = deform::ValidateLatticeFrame(Q, dims);
  EXPECT_TRUE(Contains(msg, "Control point 17 ")) << msg;
  EXPECT_TRUE(Contains(msg, "i = 1, j = 1, k = 1")) << msg;
  EXPECT_TRUE(Contains(msg, "0.01")) << msg;

  // Flat frames.
  Matrix3d flat = A;
  flat.col(2).setZero();
  msg = deform::ValidateLatticeFrame(RegularGrid(ObliqueOrigin, flat, dims), dims);
  EXPECT_TRUE(Contains(msg, "Degenerate frame (zero volume)")) << msg;
  flat.col(2) = 0.5 * A.col(0);
  msg = deform::ValidateLatticeFrame(RegularGrid(ObliqueOrigin, flat, dims), dims);
  EXPECT_TRUE(Contains(msg, "Degenerate frame (zero volume)")) << msg;
  // Nearly flat but not degenerate is fine.
  flat.col(2) = 0.5 * A.col(0) + 1e-4 * A.col(2);
  EXPECT_EQ(deform::ValidateLatticeFrame(RegularGrid(ObliqueOrigin, flat, dims), dims), "");

  // Resolution and counts.
  const std::array<int, 3> thin = { { 4, 1, 5 } };
  msg = deform::ValidateLatticeFrame(MatrixX3d::Zero(20, 3), thin);
  EXPECT_TRUE(Contains(msg, "below 2 along T")) << msg;
  msg = deform::ValidateLatticeFrame(P.topRows(59), dims);
  EXPECT_TRUE(Contains(msg, "count 59 does not match dims 4 x 3 x 5")) << msg;
  Q = P;
  Q(5, 2) = NaN;
  msg = deform::ValidateLatticeFrame(Q, dims);
  EXPECT_TRUE(Contains(msg, "Control point 5 ")) << msg;
}

TEST(LatticeValidation, ParameterChecks)
{
  EXPECT_EQ(LatticeDeformation::Validate(LatticeOptions()), "");
  for (const BasisConfig& c : AllConfigs)
  {
    EXPECT_EQ(LatticeDeformation::Validate(Params(c)), "") << c.Name;
  }
  LatticeOptions p = Params(AllConfigs[3]);
  p.Degree[1] = 0;
  EXPECT_TRUE(Contains(LatticeDeformation::Validate(p), "degree 0 along T"));
  p.Degree[1] = 6;
  EXPECT_TRUE(Contains(LatticeDeformation::Validate(p), "degree 6 along T"));
  p.Basis[1] = Bern; // degree ignored
  EXPECT_EQ(LatticeDeformation::Validate(p), "");
  p.Dimensions[1] = 65;
  EXPECT_TRUE(Contains(LatticeDeformation::Validate(p), "Bernstein"));
  p.Dimensions[1] = 1;
  EXPECT_TRUE(Contains(LatticeDeformation::Validate(p), "below 2 along T"));
  p = Params(AllConfigs[3]);
  p.Axes.col(2) = p.Axes.col(0) - p.Axes.col(1);
  EXPECT_TRUE(Contains(LatticeDeformation::Validate(p), "Degenerate frame"));
  p = Params(AllConfigs[3]);
  p.Origin[0] = NaN;
  EXPECT_FALSE(LatticeDeformation::Validate(p).empty());
  p = Params(AllConfigs[3]);
  p.Outside = static_cast<LatticeOutside>(7);
  EXPECT_FALSE(LatticeDeformation::Validate(p).empty());
}

} // namespace

// The Extrapolated border (the default): missing nodes continue the boundary's displacement
// linearly, so B-splines of every degree keep partition of unity and linear precision on the
// whole lattice, and corners follow their control points.
TEST(LatticeBorder, ExtrapolatedBSplinesArePartitionOfUnityAndAffineEverywhere)
{
  std::mt19937 rng(21);
  Vector3d b;
  const Matrix3d M = SomeAffine(b);
  for (const BasisConfig& c : AllConfigs)
  {
    const LatticeOptions p =
      Params(c, { { 6, 5, 7 } }, LatticeOutside::Unchanged, LatticeBorder::Extrapolated);
    EXPECT_EQ(LatticeDeformation::Validate(p), "");
    const LatticeDeformation lat(p);
    const MatrixX3d D = AffineDisplacements(lat.GetRestControlPoints(), M, b);
    std::vector<Eigen::Index> idx(lat.GetMaximumSupportSize());
    std::vector<double> w(idx.size());
    double worstSum = 0.0, worstAffine = 0.0, worstJ = 0.0, minWeight = 1.0;
    for (int trial = 0; trial < 300; ++trial)
    {
      Vector3d s = RandomLocal(rng, 0.0, 1.0);
      s[trial % 3] = trial % 2 ? 0.05 * s[trial % 3] : 1.0 - 0.05 * s[trial % 3]; // near a face
      const Vector3d x = World(p, s);
      const int n = lat.Support(x, idx.data(), w.data(), nullptr);
      double sum = 0.0;
      for (int e = 0; e < n; ++e)
      {
        sum += w[e];
        minWeight = std::min(minWeight, w[e]);
      }
      worstSum = std::max(worstSum, std::abs(sum - 1.0));
      Matrix3d J;
      const Vector3d y = lat.Map(x, D, &J);
      worstAffine = std::max(worstAffine, (y - (M * x + b)).norm());
      worstJ = std::max(worstJ, (J - M).norm());
    }
    EXPECT_LT(worstSum, 1e-13) << c.Name;
    EXPECT_LT(worstAffine, 1e-10) << c.Name;
    EXPECT_LT(worstJ, 1e-9) << c.Name;
    // Cubic and lower stay non-negative; quartic and quintic fold a little negative weight
    // onto the node next to the boundary.
    const int maxDegree = *std::max_element(c.Degree.begin(), c.Degree.end());
    if (maxDegree <= 3)
    {
      EXPECT_GE(minWeight, -1e-15) << c.Name;
    }
  }
}

TEST(LatticeBorder, ExtrapolatedCornersFollowTheirControlPointsAndJacobiansMatch)
{
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const BasisConfig& c : AllConfigs)
  {
    const LatticeOptions p =
      Params(c, { { 4, 3, 5 } }, LatticeOutside::Unchanged, LatticeBorder::Extrapolated);
    const LatticeDeformation lat(p);
    MatrixX3d D(lat.GetNumberOfControlPoints(), 3);
    for (Eigen::Index i = 0; i < D.rows(); ++i)
    {
      D.row(i) << u(rng), u(rng), u(rng);
    }
    const MatrixX3d P = lat.GetRestControlPoints();
    const int li = p.Dimensions[0] - 1, lj = p.Dimensions[1] - 1, lk = p.Dimensions[2] - 1;
    // Interpolation at the corners needs kernels that vanish beyond the neighbouring
    // nodes (B-splines up to cubic): N_d(+-2) != 0 from quartics on.
    const int maxDegree = *std::max_element(c.Degree.begin(), c.Degree.end());
    const bool anySpline = std::any_of(
      c.Basis.begin(), c.Basis.end(), [](LatticeBasis b) { return b == LatticeBasis::BSpline; });
    for (int corner = 0; corner < 8 && !(anySpline && maxDegree > 3); ++corner)
    {
      const int i = corner & 1 ? li : 0, j = corner & 2 ? lj : 0, k = corner & 4 ? lk : 0;
      const Eigen::Index f = lat.FlatIndex(i, j, k);
      const Vector3d x = P.row(f).transpose();
      EXPECT_LT((lat.Map(x, D) - (x + D.row(f).transpose())).norm(), 1e-12)
        << c.Name << " corner " << corner;
    }
    for (int trial = 0; trial < 40; ++trial)
    {
      Vector3d s = RandomLocal(rng, 0.02, 0.98);
      s[trial % 3] = 0.03 + 0.05 * (trial % 2); // near a face, inside
      const Vector3d x = World(p, s);
      Matrix3d J;
      lat.Map(x, D, &J);
      const Matrix3d fd = FiniteDifferenceJacobian(lat, D, x, 1e-6);
      EXPECT_LT((J - fd).norm(), 1e-6 * std::max(1.0, J.norm())) << c.Name;
    }
  }
}
