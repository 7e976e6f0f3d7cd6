// Unit tests for deform::GlobalDeformation (Barr 1984 twist, bend, taper).
#include "GlobalDeformation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{

using deform::GlobalDeformation;
using deform::GlobalDeformationMode;
using deform::GlobalDeformationOptions;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double Pi = 3.14159265358979323846;
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

GlobalDeformationOptions MakeParams(GlobalDeformationMode mode, double rate,
  const Vector3d& origin = Vector3d::Zero(), const Vector3d& axis = Vector3d::UnitZ(),
  const Vector3d& bendDir = Vector3d::UnitX(), double rmin = -Inf, double rmax = Inf)
{
  GlobalDeformationOptions p;
  p.Mode = mode;
  p.Rate = rate;
  p.Origin = origin;
  p.Axis = axis;
  p.BendDirection = bendDir;
  p.RangeMin = rmin;
  p.RangeMax = rmax;
  return p;
}

// Builds a deformation, failing the test if the parameters are rejected.
GlobalDeformation Make(const GlobalDeformationOptions& p)
{
  EXPECT_EQ(GlobalDeformation::Validate(p), "");
  return GlobalDeformation(p);
}

// Orthonormal frame from the spec: a = axis/|axis|, b = bendDir minus its a
// component, normalised, c = a x b.
struct Frame
{
  Vector3d a, b, c;
};

Frame MakeFrame(const Vector3d& axis, const Vector3d& bendDir)
{
  Frame f;
  f.a = axis.normalized();
  f.b = (bendDir - bendDir.dot(f.a) * f.a).normalized();
  f.c = f.a.cross(f.b);
  return f;
}

#define EXPECT_VEC_NEAR(expected, actual, tol)                                                     \
  do                                                                                               \
  {                                                                                                \
    const Vector3d e_ = (expected);                                                                \
    const Vector3d a_ = (actual);                                                                  \
    EXPECT_LE((e_ - a_).norm(), (tol))                                                             \
      << "expected " << e_.transpose() << "\n  actual " << a_.transpose();                         \
  } while (0)

#define EXPECT_MAT_NEAR(expected, actual, tol)                                                     \
  do                                                                                               \
  {                                                                                                \
    const Matrix3d e_ = (expected);                                                                \
    const Matrix3d a_ = (actual);                                                                  \
    EXPECT_LE((e_ - a_).cwiseAbs().maxCoeff(), (tol)) << "expected\n" << e_ << "\nactual\n" << a_; \
  } while (0)

class Rng
{
public:
  explicit Rng(unsigned seed)
    : Gen(seed)
  {
  }
  double Uniform(double lo, double hi)
  {
    return std::uniform_real_distribution<double>(lo, hi)(Gen);
  }
  Vector3d Vec(double lo, double hi)
  {
    return Vector3d(Uniform(lo, hi), Uniform(lo, hi), Uniform(lo, hi));
  }
  Vector3d UnitVec()
  {
    Vector3d v;
    do
    {
      v = Vec(-1, 1);
    } while (v.norm() < 0.1 || v.norm() > 1.0);
    return v.normalized();
  }

private:
  std::mt19937 Gen;
};

Matrix3d FiniteDifferenceJacobian(const GlobalDeformation& g, const Vector3d& x, double h)
{
  Matrix3d J;
  for (int c = 0; c < 3; ++c)
  {
    Vector3d xp = x, xm = x;
    xp[c] += h;
    xm[c] -= h;
    J.col(c) = (g.Map(xp) - g.Map(xm)) / (2.0 * h);
  }
  return J;
}

// Points at axial coordinate t (from origin along a) in [tlo, thi], with random
// perpendicular offsets.
std::vector<Vector3d> PointsInSlab(Rng& rng, const Vector3d& origin, const Frame& f, double tlo,
  double thi, int count, double radial = 1.5)
{
  std::vector<Vector3d> pts;
  for (int i = 0; i < count; ++i)
  {
    const double t = rng.Uniform(tlo, thi);
    const double u = rng.Uniform(-radial, radial);
    const double v = rng.Uniform(-radial, radial);
    pts.push_back(origin + t * f.a + u * f.b + v * f.c);
  }
  return pts;
}

// Checks the analytic Jacobian against central differences at points inside,
// below and above the range (away from the range ends, where J jumps).
void CheckJacobians(const GlobalDeformationOptions& p, unsigned seed)
{
  const GlobalDeformation g = Make(p);
  Rng rng(seed);
  const Frame f = MakeFrame(p.Axis, Vector3d(0.3, -0.8, 0.5)); // any frame with the same a
  const double margin = 0.05;
  const double lo = std::isfinite(p.RangeMin) ? p.RangeMin : -3.0;
  const double hi = std::isfinite(p.RangeMax) ? p.RangeMax : 3.0;
  std::vector<Vector3d> pts = PointsInSlab(rng, p.Origin, f, lo + margin, hi - margin, 30);
  if (std::isfinite(p.RangeMin))
  {
    const auto below = PointsInSlab(rng, p.Origin, f, p.RangeMin - 2.0, p.RangeMin - margin, 30);
    pts.insert(pts.end(), below.begin(), below.end());
  }
  if (std::isfinite(p.RangeMax))
  {
    const auto above = PointsInSlab(rng, p.Origin, f, p.RangeMax + margin, p.RangeMax + 2.0, 30);
    pts.insert(pts.end(), above.begin(), above.end());
  }
  for (const Vector3d& x : pts)
  {
    Matrix3d J;
    const Vector3d y = g.Map(x, &J);
    EXPECT_VEC_NEAR(g.Map(x), y, 0.0); // the Jacobian request does not change the point
    EXPECT_MAT_NEAR(FiniteDifferenceJacobian(g, x, 1e-5), J, 1e-7);
  }
}

// ---------------------------------------------------------------------------
// Twist

TEST(GlobalDeformationTwist, QuarterTurnPerUnitHandComputed)
{
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Twist, 90.0));
  EXPECT_VEC_NEAR(Vector3d(0, 1, 1), g.Map(Vector3d(1, 0, 1)), 1e-14);
  EXPECT_VEC_NEAR(Vector3d(-1, 0, 1), g.Map(Vector3d(0, 1, 1)), 1e-14); // right-handed
  EXPECT_VEC_NEAR(Vector3d(-1, 0, 2), g.Map(Vector3d(1, 0, 2)), 1e-14); // half turn
  EXPECT_VEC_NEAR(Vector3d(0, -1, -1), g.Map(Vector3d(1, 0, -1)), 1e-14);
  EXPECT_VEC_NEAR(Vector3d(1, 0, 0), g.Map(Vector3d(1, 0, 0)), 1e-14); // t = 0: unchanged
  EXPECT_VEC_NEAR(Vector3d(0, 0, 5), g.Map(Vector3d(0, 0, 5)), 1e-14); // on the axis
}

TEST(GlobalDeformationTwist, OffsetOriginAndSkewAxisHandComputed)
{
  // Axis through (1,1,0) along z: (2,1,1) is at offset +x, t = 1 -> offset +y.
  const GlobalDeformation g1 =
    Make(MakeParams(GlobalDeformationMode::Twist, 90.0, Vector3d(1, 1, 0), Vector3d(0, 0, 3)));
  EXPECT_VEC_NEAR(Vector3d(1, 2, 1), g1.Map(Vector3d(2, 1, 1)), 1e-14);

  // A right-handed 120 degree rotation about (1,1,1) cycles x -> y -> z -> x.
  // (1,0,0) and (0,1,0) are at t = 1/sqrt(3), so Rate = 120*sqrt(3) deg/unit.
  const GlobalDeformation g2 = Make(MakeParams(
    GlobalDeformationMode::Twist, 120.0 * std::sqrt(3.0), Vector3d::Zero(), Vector3d(1, 1, 1)));
  EXPECT_VEC_NEAR(Vector3d(0, 1, 0), g2.Map(Vector3d(1, 0, 0)), 1e-13);
  EXPECT_VEC_NEAR(Vector3d(0, 0, 1), g2.Map(Vector3d(0, 1, 0)), 1e-13);
  EXPECT_VEC_NEAR(Vector3d(1, 0, 0), g2.Map(Vector3d(0, 0, 1)), 1e-13);
}

TEST(GlobalDeformationTwist, RigidContinuationOutsideRange)
{
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Twist, 90.0, Vector3d::Zero(),
    Vector3d::UnitZ(), Vector3d::UnitX(), 0.0, 1.0));
  // Above: angle frozen at 90 degrees.
  EXPECT_VEC_NEAR(Vector3d(0, 1, 3), g.Map(Vector3d(1, 0, 3)), 1e-14);
  EXPECT_VEC_NEAR(Vector3d(0, 2, 1.5), g.Map(Vector3d(2, 0, 1.5)), 1e-14);
  // Below: angle frozen at 0.
  EXPECT_VEC_NEAR(Vector3d(1, 0, -2), g.Map(Vector3d(1, 0, -2)), 1e-14);
  // Inside: 45 degrees at t = 0.5.
  const double r = std::sqrt(0.5);
  EXPECT_VEC_NEAR(Vector3d(r, r, 0.5), g.Map(Vector3d(1, 0, 0.5)), 1e-14);
}

TEST(GlobalDeformationTwist, IndependentOfBendDirection)
{
  const Vector3d axis(0.2, -0.5, 0.9);
  const GlobalDeformation g1 = Make(MakeParams(GlobalDeformationMode::Twist, 40.0,
    Vector3d(0.1, 0.2, 0.3), axis, Vector3d::UnitX(), -1.0, 2.0));
  const GlobalDeformation g2 = Make(MakeParams(GlobalDeformationMode::Twist, 40.0,
    Vector3d(0.1, 0.2, 0.3), axis, Vector3d(0.3, 0.9, -0.1), -1.0, 2.0));
  // Degenerate bend directions are allowed for twist.
  const GlobalDeformation g3 = Make(MakeParams(
    GlobalDeformationMode::Twist, 40.0, Vector3d(0.1, 0.2, 0.3), axis, 2.0 * axis, -1.0, 2.0));
  const GlobalDeformation g4 = Make(MakeParams(GlobalDeformationMode::Twist, 40.0,
    Vector3d(0.1, 0.2, 0.3), axis, Vector3d::Zero(), -1.0, 2.0));
  Rng rng(7);
  for (int i = 0; i < 50; ++i)
  {
    const Vector3d x = rng.Vec(-3, 3);
    EXPECT_VEC_NEAR(g1.Map(x), g2.Map(x), 1e-13);
    EXPECT_VEC_NEAR(g1.Map(x), g3.Map(x), 1e-13);
    EXPECT_VEC_NEAR(g1.Map(x), g4.Map(x), 1e-13);
  }
}

TEST(GlobalDeformationTwist, PreservesAxialCoordinateAndDistanceToAxis)
{
  const Vector3d origin(0.5, -1.0, 2.0);
  const Vector3d axis = Vector3d(1, 2, -2) / 3.0;
  const GlobalDeformation g = Make(
    MakeParams(GlobalDeformationMode::Twist, 73.0, origin, axis, Vector3d::UnitX(), -0.5, 1.0));
  Rng rng(11);
  for (int i = 0; i < 100; ++i)
  {
    const Vector3d x = rng.Vec(-4, 4);
    const Vector3d y = g.Map(x);
    const Vector3d dx = x - origin, dy = y - origin;
    EXPECT_NEAR(dx.dot(axis), dy.dot(axis), 1e-13);
    EXPECT_NEAR((dx - dx.dot(axis) * axis).norm(), (dy - dy.dot(axis) * axis).norm(), 1e-13);
    // Rotation angle matches Rate * clamp(t).
    const double t = std::min(std::max(dx.dot(axis), -0.5), 1.0);
    const double theta = 73.0 * Pi / 180.0 * t;
    const Vector3d rx = Eigen::AngleAxisd(theta, axis) * dx + origin;
    EXPECT_VEC_NEAR(rx, y, 1e-13);
  }
}

TEST(GlobalDeformationTwist, DeterminantIsOne)
{
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Twist, 123.0,
    Vector3d(1, 2, 3), Vector3d(-0.3, 0.4, 0.8), Vector3d::UnitX(), -1.0, 1.5));
  Rng rng(3);
  for (int i = 0; i < 200; ++i)
  {
    Matrix3d J;
    g.Map(rng.Vec(-5, 5) + Vector3d(1, 2, 3), &J);
    EXPECT_NEAR(J.determinant(), 1.0, 1e-12);
  }
}

TEST(GlobalDeformationTwist, InverseTwistComposesToIdentity)
{
  auto p = MakeParams(GlobalDeformationMode::Twist, 57.0, Vector3d(-1, 0.5, 2),
    Vector3d(0.6, -0.2, 0.3), Vector3d::UnitY(), -0.8, 1.7);
  const GlobalDeformation fwd = Make(p);
  p.Rate = -p.Rate;
  const GlobalDeformation inv = Make(p);
  Rng rng(5);
  double maxErr = 0.0;
  for (int i = 0; i < 500; ++i)
  {
    const Vector3d x = rng.Vec(-3, 3);
    const Vector3d y = fwd.Map(x);
    maxErr = std::max(maxErr, (inv.Map(y) - x).norm());
  }
  EXPECT_LE(maxErr, 1e-12);
  // The forward twist is not itself the identity.
  EXPECT_GT((fwd.Map(Vector3d(2, 1, 1)) - Vector3d(2, 1, 1)).norm(), 1e-3);
}

TEST(GlobalDeformationTwist, JacobianMatchesFiniteDifferences)
{
  SCOPED_TRACE("finite range, skew axis, offset origin");
  CheckJacobians(MakeParams(GlobalDeformationMode::Twist, 37.0, Vector3d(0.4, -0.7, 1.1),
                   Vector3d(0.3, -0.5, 0.8), Vector3d::UnitX(), -0.7, 1.3),
    101);
  SCOPED_TRACE("infinite range");
  CheckJacobians(MakeParams(GlobalDeformationMode::Twist, -64.0, Vector3d(-0.2, 0.1, 0.3),
                   Vector3d(1.0, 1.0, -0.5)),
    102);
  SCOPED_TRACE("zero rate");
  CheckJacobians(MakeParams(GlobalDeformationMode::Twist, 0.0, Vector3d(0.4, -0.7, 1.1),
                   Vector3d(0.3, -0.5, 0.8), Vector3d::UnitX(), -0.7, 1.3),
    103);
}

// ---------------------------------------------------------------------------
// Taper

TEST(GlobalDeformationTaper, HandComputed)
{
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Taper, 0.5));
  // t = 2: s = 2, radial offset doubles, t unchanged.
  EXPECT_VEC_NEAR(Vector3d(2, -2, 2), g.Map(Vector3d(1, -1, 2)), 1e-14);
  // t = 0: s = 1.
  EXPECT_VEC_NEAR(Vector3d(1, -1, 0), g.Map(Vector3d(1, -1, 0)), 1e-14);
  // t = -1: s = 0.5.
  EXPECT_VEC_NEAR(Vector3d(0.5, 1.5, -1), g.Map(Vector3d(1, 3, -1)), 1e-14);

  // Offset origin (1,1,1), axis z: (2,0,3) is at t = 2, radial (1,-1).
  const GlobalDeformation g2 =
    Make(MakeParams(GlobalDeformationMode::Taper, 0.5, Vector3d(1, 1, 1), Vector3d(0, 0, 7)));
  EXPECT_VEC_NEAR(Vector3d(3, -1, 3), g2.Map(Vector3d(2, 0, 3)), 1e-14);

  // Skew axis along (1,1,0)/sqrt2 through 0: radial offset along z.
  const GlobalDeformation g3 =
    Make(MakeParams(GlobalDeformationMode::Taper, 0.5, Vector3d::Zero(), Vector3d(1, 1, 0)));
  const double t = 2.0, r = 1.0 / std::sqrt(2.0);
  EXPECT_VEC_NEAR(Vector3d(t * r, t * r, 2.0), g3.Map(Vector3d(t * r, t * r, 1.0)), 1e-14);
}

TEST(GlobalDeformationTaper, ConstantScaleOutsideRange)
{
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Taper, 0.5, Vector3d::Zero(),
    Vector3d::UnitZ(), Vector3d::UnitX(), 0.0, 1.0));
  EXPECT_VEC_NEAR(Vector3d(1.5, 0, 2), g.Map(Vector3d(1, 0, 2)), 1e-14);      // s(1) = 1.5
  EXPECT_VEC_NEAR(Vector3d(0, 3, 7), g.Map(Vector3d(0, 2, 7)), 1e-14);        // s(1) = 1.5
  EXPECT_VEC_NEAR(Vector3d(1, 1, -3), g.Map(Vector3d(1, 1, -3)), 1e-14);      // s(0) = 1
  EXPECT_VEC_NEAR(Vector3d(1.25, 0, 0.5), g.Map(Vector3d(1, 0, 0.5)), 1e-14); // s = 1.25
}

TEST(GlobalDeformationTaper, DeterminantIsScaleSquared)
{
  const Vector3d origin(0.3, 0.2, -0.1);
  const Vector3d axis = Vector3d(2, -1, 2) / 3.0;
  const double rate = 0.4, rmin = -1.0, rmax = 1.5;
  const GlobalDeformation g = Make(
    MakeParams(GlobalDeformationMode::Taper, rate, origin, axis, Vector3d::UnitX(), rmin, rmax));
  Rng rng(13);
  for (int i = 0; i < 200; ++i)
  {
    const Vector3d x = origin + rng.Vec(-3, 3);
    const double t = std::min(std::max((x - origin).dot(axis), rmin), rmax);
    const double s = 1.0 + rate * t;
    Matrix3d J;
    g.Map(x, &J);
    EXPECT_NEAR(J.determinant(), s * s, 1e-12);
  }
}

TEST(GlobalDeformationTaper, JacobianMatchesFiniteDifferences)
{
  SCOPED_TRACE("finite range, skew axis, offset origin");
  CheckJacobians(MakeParams(GlobalDeformationMode::Taper, 0.3, Vector3d(0.4, -0.7, 1.1),
                   Vector3d(-0.6, 0.5, 0.4), Vector3d::UnitX(), -0.7, 1.3),
    201);
  SCOPED_TRACE("infinite range, negative rate");
  CheckJacobians(MakeParams(GlobalDeformationMode::Taper, -0.2, Vector3d(1.0, 2.0, 3.0),
                   Vector3d(0.1, 0.9, 0.3)),
    202);
  SCOPED_TRACE("zero rate");
  CheckJacobians(MakeParams(GlobalDeformationMode::Taper, 0.0, Vector3d(0.4, -0.7, 1.1),
                   Vector3d(-0.6, 0.5, 0.4), Vector3d::UnitX(), -0.7, 1.3),
    203);
}

// ---------------------------------------------------------------------------
// Bend

TEST(GlobalDeformationBend, QuarterAndHalfCircleHandComputed)
{
  // k = 90 deg/unit = pi/2 per unit, radius R = 2/pi, centre Origin + R b.
  // Axis z (not unit), bend direction x (given with an axial component).
  const Vector3d origin(1, 2, 3);
  const GlobalDeformation g = Make(
    MakeParams(GlobalDeformationMode::Bend, 90.0, origin, Vector3d(0, 0, 2), Vector3d(1, 0, 0.5)));
  const double R = 2.0 / Pi;
  // t = 1: theta = pi/2, quarter circle: T = R, U = R.
  EXPECT_VEC_NEAR(origin + Vector3d(R, 0, R), g.Map(origin + Vector3d(0, 0, 1)), 1e-14);
  // t = 2: theta = pi, half circle: T = 0, U = 2R.
  EXPECT_VEC_NEAR(origin + Vector3d(2 * R, 0, 0), g.Map(origin + Vector3d(0, 0, 2)), 1e-14);
  // t = -1: theta = -pi/2: T = -R, U = R.
  EXPECT_VEC_NEAR(origin + Vector3d(R, 0, -R), g.Map(origin + Vector3d(0, 0, -1)), 1e-14);
  // t = 1 with offset u = 0.1 toward b: on the normal, at distance R - 0.1 from the centre.
  EXPECT_VEC_NEAR(origin + Vector3d(R, 0, R - 0.1), g.Map(origin + Vector3d(0.1, 0, 1)), 1e-14);
  // Offset along c = a x b = z x x = y is untouched.
  EXPECT_VEC_NEAR(origin + Vector3d(R, 0.7, R), g.Map(origin + Vector3d(0, 0.7, 1)), 1e-14);
  // t = 0: unchanged.
  EXPECT_VEC_NEAR(origin + Vector3d(0.3, -0.4, 0), g.Map(origin + Vector3d(0.3, -0.4, 0)), 1e-14);
}

TEST(GlobalDeformationBend, AxisBecomesArcAndOffsetsStayOnNormals)
{
  const Vector3d origin(-0.5, 1.0, 0.25);
  const Vector3d axis(0.3, 0.4, -0.5);
  const Vector3d bendDir(1.0, 0.0, 0.2);
  const double rateDeg = 50.0;
  const double k = rateDeg * Pi / 180.0;
  const GlobalDeformation g =
    Make(MakeParams(GlobalDeformationMode::Bend, rateDeg, origin, axis, bendDir));
  const Frame f = MakeFrame(axis, bendDir);
  const Vector3d centre = origin + f.b / k;
  Rng rng(17);
  for (int i = 0; i < 100; ++i)
  {
    const double t = rng.Uniform(-4.0, 4.0);
    const double u = rng.Uniform(-0.5, 0.5);
    const double v = rng.Uniform(-0.5, 0.5);
    const double theta = k * t;
    // On the axis: circle of radius 1/k about the centre, arc length t from Origin.
    const Vector3d onAxis = g.Map(origin + t * f.a);
    EXPECT_NEAR((onAxis - centre).norm(), 1.0 / k, 1e-13);
    const Vector3d arc = centre + (1.0 / k) * (std::sin(theta) * f.a - std::cos(theta) * f.b);
    EXPECT_VEC_NEAR(arc, onAxis, 1e-13);
    // Offset u toward b: distance 1/k - u from the centre, on the same ray.
    const Vector3d offset = g.Map(origin + t * f.a + u * f.b);
    EXPECT_NEAR((offset - centre).norm(), 1.0 / k - u, 1e-13);
    EXPECT_VEC_NEAR(centre + (1.0 - k * u) * (onAxis - centre), offset, 1e-13);
    // Offset v along c: translated by v c.
    EXPECT_VEC_NEAR(offset + v * f.c, g.Map(origin + t * f.a + u * f.b + v * f.c), 1e-13);
  }
  // Tangent at the origin is a: a short step along the axis moves along a to first order.
  const double h = 1e-4;
  EXPECT_VEC_NEAR(f.a, (g.Map(origin + h * f.a) - g.Map(origin - h * f.a)) / (2 * h), 1e-7);
  // Curves toward b (positive k).
  EXPECT_GT((g.Map(origin + 0.5 * f.a) - origin).dot(f.b), 0.0);
}

TEST(GlobalDeformationBend, SmallCurvatureMatchesArcFormula)
{
  // k = 1e-3 rad/unit (radius 1000): half-angles k t / 2 of order 1e-4 exercise the
  // switch between series and closed forms; the arc formula itself is accurate
  // to ~1e-12 here.
  const double k = 1e-3;
  const Vector3d origin(0.1, 0.2, 0.3);
  const Vector3d axis(0.2, 0.9, -0.4);
  const Vector3d bendDir(0.0, 0.3, 1.0);
  const GlobalDeformation g =
    Make(MakeParams(GlobalDeformationMode::Bend, k * 180.0 / Pi, origin, axis, bendDir));
  const Frame f = MakeFrame(axis, bendDir);
  const Vector3d centre = origin + f.b / k;
  Rng rng(37);
  for (int i = 0; i < 200; ++i)
  {
    const double t = rng.Uniform(-1.0, 1.0);
    const double u = rng.Uniform(-0.5, 0.5);
    const double theta = k * t;
    const Vector3d expected =
      centre + (1.0 / k - u) * (std::sin(theta) * f.a - std::cos(theta) * f.b);
    SCOPED_TRACE(t);
    EXPECT_VEC_NEAR(expected, g.Map(origin + t * f.a + u * f.b), 1e-11);
  }
}

TEST(GlobalDeformationBend, StraightContinuationAlongEndTangents)
{
  const Vector3d origin(0.2, -0.3, 0.4);
  const Vector3d axis(0, 1, 0);
  const Vector3d bendDir(0, 0, 1);
  const double k = Pi / 2.0, rmin = -0.5, rmax = 0.5;
  const GlobalDeformation g =
    Make(MakeParams(GlobalDeformationMode::Bend, 90.0, origin, axis, bendDir, rmin, rmax));
  const Frame f = MakeFrame(axis, bendDir);
  // End tangents of the arc (derivative of the arc w.r.t. arc length).
  const Vector3d tanMax = std::cos(k * rmax) * f.a + std::sin(k * rmax) * f.b;
  const Vector3d tanMin = std::cos(k * rmin) * f.a + std::sin(k * rmin) * f.b;
  for (double u : { 0.0, 0.3, -0.2 })
  {
    const Vector3d pMax = g.Map(origin + rmax * f.a + u * f.b);
    const Vector3d pMin = g.Map(origin + rmin * f.a + u * f.b);
    for (double s : { 0.25, 1.0, 2.0, 5.0 })
    {
      const Vector3d above = g.Map(origin + (rmax + s) * f.a + u * f.b);
      const Vector3d below = g.Map(origin + (rmin - s) * f.a + u * f.b);
      EXPECT_VEC_NEAR(pMax + s * tanMax, above, 1e-13);
      EXPECT_VEC_NEAR(pMin - s * tanMin, below, 1e-13);
      EXPECT_NEAR((above - pMax).norm(), s, 1e-13); // distance grows linearly
      EXPECT_NEAR((below - pMin).norm(), s, 1e-13);
    }
  }
  // Hand value: end point of the axis at t = 0.5 is at theta = pi/4 on the circle of
  // radius 2/pi, then 1 unit along the 45-degree tangent.
  const double R = 2.0 / Pi, r = std::sqrt(0.5);
  const Vector3d expected = origin + (R * r + r) * f.a + (R * (1 - r) + r) * f.b;
  EXPECT_VEC_NEAR(expected, g.Map(origin + 1.5 * f.a), 1e-14);
}

TEST(GlobalDeformationBend, DeterminantIsOneMinusKuInsideAndOneOutside)
{
  const Vector3d origin(1.0, -2.0, 0.5);
  const Vector3d axis(-0.4, 0.7, 0.2);
  const Vector3d bendDir(0.5, 0.5, 0.5);
  const double rateDeg = 35.0, k = rateDeg * Pi / 180.0, rmin = -1.0, rmax = 2.0;
  const GlobalDeformation g =
    Make(MakeParams(GlobalDeformationMode::Bend, rateDeg, origin, axis, bendDir, rmin, rmax));
  const Frame f = MakeFrame(axis, bendDir);
  Rng rng(19);
  for (int i = 0; i < 200; ++i)
  {
    const double t = rng.Uniform(-3.0, 4.0);
    const double u = rng.Uniform(-1.0, 1.0);
    const double v = rng.Uniform(-1.0, 1.0);
    Matrix3d J;
    g.Map(origin + t * f.a + u * f.b + v * f.c, &J);
    const bool inside = t > rmin && t < rmax;
    EXPECT_NEAR(J.determinant(), inside ? 1.0 - k * u : 1.0, 1e-12) << "t=" << t << " u=" << u;
  }
}

TEST(GlobalDeformationBend, TinyCurvatureIsNearIdentityWithoutNaN)
{
  Rng rng(23);
  for (double rate : { 1e-12, -1e-12, 1e-200, 5e-324 })
  {
    SCOPED_TRACE(rate);
    for (bool finiteRange : { false, true })
    {
      const GlobalDeformation g = Make(
        MakeParams(GlobalDeformationMode::Bend, rate, Vector3d(0.5, 0.5, -0.5), Vector3d(1, 2, 3),
          Vector3d(0, 0, 1), finiteRange ? -1.0 : -Inf, finiteRange ? 1.0 : Inf));
      for (int i = 0; i < 100; ++i)
      {
        // |x - Origin| < 4: the true displacement is below k |x|^2 ~ 3e-13, while the
        // naive formula (u - 1/k with 1/k ~ 6e13) would be off by ~1e-2.
        const Vector3d x = rng.Vec(-2, 2);
        Matrix3d J;
        const Vector3d y = g.Map(x, &J);
        ASSERT_TRUE(y.allFinite());
        ASSERT_TRUE(J.allFinite());
        EXPECT_VEC_NEAR(x, y, 1e-12);
        EXPECT_MAT_NEAR(Matrix3d::Identity(), J, 1e-12);
      }
    }
  }
}

TEST(GlobalDeformationBend, JacobianMatchesFiniteDifferences)
{
  SCOPED_TRACE("finite range, skew axis, offset origin");
  CheckJacobians(MakeParams(GlobalDeformationMode::Bend, 37.0, Vector3d(0.4, -0.7, 1.1),
                   Vector3d(0.3, -0.5, 0.8), Vector3d(1.0, 0.2, -0.3), -0.7, 1.3),
    301);
  SCOPED_TRACE("infinite range, negative rate");
  CheckJacobians(MakeParams(GlobalDeformationMode::Bend, -80.0, Vector3d(-1.0, 0.5, 0.0),
                   Vector3d(0.9, 0.1, -0.4), Vector3d(0.0, 1.0, 0.0)),
    302);
  SCOPED_TRACE("one-sided range");
  CheckJacobians(MakeParams(GlobalDeformationMode::Bend, 60.0, Vector3d(0.0, 0.0, 0.0),
                   Vector3d(-0.2, 0.3, 0.9), Vector3d(0.0, 1.0, 0.0), 0.25, Inf),
    303);
  SCOPED_TRACE("zero rate");
  CheckJacobians(MakeParams(GlobalDeformationMode::Bend, 0.0, Vector3d(0.4, -0.7, 1.1),
                   Vector3d(0.3, -0.5, 0.8), Vector3d(1.0, 0.2, -0.3), -0.7, 1.3),
    304);
}

// ---------------------------------------------------------------------------
// All modes

TEST(GlobalDeformation, ZeroRateIsExactlyIdentity)
{
  Rng rng(29);
  for (auto mode :
    { GlobalDeformationMode::Twist, GlobalDeformationMode::Bend, GlobalDeformationMode::Taper })
  {
    SCOPED_TRACE(static_cast<int>(mode));
    const GlobalDeformation g = Make(MakeParams(
      mode, 0.0, Vector3d(0.3, -7.1, 2.2), Vector3d(0.3, 0.2, -0.9), Vector3d(1, 0, 0), -0.3, 0.9));
    for (int i = 0; i < 100; ++i)
    {
      const Vector3d x = rng.Vec(-1e3, 1e3);
      Matrix3d J;
      const Vector3d y = g.Map(x, &J);
      EXPECT_EQ(x[0], y[0]);
      EXPECT_EQ(x[1], y[1]);
      EXPECT_EQ(x[2], y[2]);
      EXPECT_TRUE(J == Matrix3d::Identity()) << J;
    }
  }
}

TEST(GlobalDeformation, MapPointsMatchesMapIncludingInPlace)
{
  Rng rng(31);
  const std::size_t n = 64;
  for (auto mode :
    { GlobalDeformationMode::Twist, GlobalDeformationMode::Bend, GlobalDeformationMode::Taper })
  {
    for (double rate : { 0.0, 0.35, 45.0 })
    {
      SCOPED_TRACE(std::to_string(static_cast<int>(mode)) + " rate " + std::to_string(rate));
      const GlobalDeformation g = Make(MakeParams(mode, rate, Vector3d(0.1, 0.2, 0.3),
        Vector3d(0.5, -0.5, 0.7), Vector3d(0, 1, 0), -1.0, 1.2));
      std::vector<double> in(3 * n);
      for (double& c : in)
      {
        c = rng.Uniform(-3, 3);
      }
      std::vector<double> out(3 * n, NaN), jac(9 * n, NaN), inplace = in, jacInplace(9 * n, NaN),
                                                            outNoJ(3 * n, NaN);
      g.MapPoints(n, in.data(), out.data(), jac.data());
      g.MapPoints(n, inplace.data(), inplace.data(), jacInplace.data());
      g.MapPoints(n, in.data(), outNoJ.data(), nullptr);
      for (std::size_t i = 0; i < n; ++i)
      {
        const Vector3d x(in[3 * i], in[3 * i + 1], in[3 * i + 2]);
        Matrix3d J;
        const Vector3d y = g.Map(x, &J);
        for (int c = 0; c < 3; ++c)
        {
          EXPECT_EQ(y[c], out[3 * i + c]);
          EXPECT_EQ(y[c], inplace[3 * i + c]);
          EXPECT_EQ(y[c], outNoJ[3 * i + c]);
        }
        for (int r = 0; r < 3; ++r)
        {
          for (int c = 0; c < 3; ++c)
          {
            EXPECT_EQ(J(r, c), jac[9 * i + 3 * r + c]) << "row-major layout";
            EXPECT_EQ(J(r, c), jacInplace[9 * i + 3 * r + c]);
          }
        }
      }
    }
  }
  // n == 0 touches nothing.
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Bend, 10.0));
  double sentinel[3] = { 1, 2, 3 };
  g.MapPoints(0, sentinel, sentinel, nullptr);
  EXPECT_EQ(sentinel[0], 1.0);
}

TEST(GlobalDeformation, JacobianLayoutIsRowMajor)
{
  // Taper along z with rate 1: J = [[s,0,x],[0,s,y],[0,0,1]] at (x,y,t), s = 1 + t.
  const GlobalDeformation g = Make(MakeParams(GlobalDeformationMode::Taper, 1.0));
  const double p[3] = { 2.0, 3.0, 0.5 };
  double out[3], J[9];
  g.MapPoints(1, p, out, J);
  const double expected[9] = { 1.5, 0, 2.0, 0, 1.5, 3.0, 0, 0, 1 };
  for (int i = 0; i < 9; ++i)
  {
    EXPECT_NEAR(expected[i], J[i], 1e-15) << "index " << i;
  }
}

TEST(GlobalDeformation, GetParametersReturnsInput)
{
  const auto p = MakeParams(GlobalDeformationMode::Bend, 12.5, Vector3d(1, 2, 3), Vector3d(0, 0, 4),
    Vector3d(2, 0, 1), -1.5, 2.5);
  const GlobalDeformation g = Make(p);
  const GlobalDeformationOptions& q = g.GetParameters();
  EXPECT_EQ(q.Mode, p.Mode);
  EXPECT_EQ(q.Rate, p.Rate);
  EXPECT_EQ(q.Origin, p.Origin);
  EXPECT_EQ(q.Axis, p.Axis);
  EXPECT_EQ(q.BendDirection, p.BendDirection);
  EXPECT_EQ(q.RangeMin, p.RangeMin);
  EXPECT_EQ(q.RangeMax, p.RangeMax);
}

// ---------------------------------------------------------------------------
// Validate

TEST(GlobalDeformationValidate, ValidParametersGiveEmptyMessage)
{
  EXPECT_EQ(GlobalDeformation::Validate(GlobalDeformationOptions()), "");
  for (auto mode :
    { GlobalDeformationMode::Twist, GlobalDeformationMode::Bend, GlobalDeformationMode::Taper })
  {
    EXPECT_EQ(GlobalDeformation::Validate(MakeParams(mode, 30.0, Vector3d(1, 2, 3),
                Vector3d(1e-30, 0, 0), Vector3d(0, 1e-20, 5), -1.0, 1.0)),
      "");
    EXPECT_EQ(GlobalDeformation::Validate(MakeParams(mode, -3.0, Vector3d(1, 2, 3),
                Vector3d(1e300, 1e300, 0), Vector3d(0, 0, 1), 2.0, 2.0)),
      "");
    EXPECT_EQ(GlobalDeformation::Validate(MakeParams(
                mode, 0.0, Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), 0.5, Inf)),
      "");
  }
  // Twist and taper do not need a bend direction.
  for (auto mode : { GlobalDeformationMode::Twist, GlobalDeformationMode::Taper })
  {
    EXPECT_EQ(GlobalDeformation::Validate(
                MakeParams(mode, 30.0, Vector3d::Zero(), Vector3d(0, 0, 1), Vector3d(0, 0, -2))),
      "");
    EXPECT_EQ(GlobalDeformation::Validate(
                MakeParams(mode, 30.0, Vector3d::Zero(), Vector3d(0, 0, 1), Vector3d::Zero())),
      "");
  }
}

TEST(GlobalDeformationValidate, InvalidParametersGiveMessage)
{
  struct Case
  {
    const char* name;
    GlobalDeformationOptions p;
  };
  std::vector<Case> cases;
  for (auto mode :
    { GlobalDeformationMode::Twist, GlobalDeformationMode::Bend, GlobalDeformationMode::Taper })
  {
    auto base = MakeParams(mode, 10.0, Vector3d(1, 2, 3), Vector3d(0, 1, 1), Vector3d(1, 0, 0));
    auto p = base;
    p.Axis = Vector3d::Zero();
    cases.push_back({ "zero axis", p });
    p = base;
    p.Origin[1] = NaN;
    cases.push_back({ "NaN origin", p });
    p = base;
    p.Origin[2] = Inf;
    cases.push_back({ "infinite origin", p });
    p = base;
    p.Axis[0] = NaN;
    cases.push_back({ "NaN axis", p });
    p = base;
    p.BendDirection[0] = Inf;
    cases.push_back({ "infinite bend direction", p });
    p = base;
    p.Rate = NaN;
    cases.push_back({ "NaN rate", p });
    p = base;
    p.Rate = -Inf;
    cases.push_back({ "infinite rate", p });
    p = base;
    p.RangeMin = 2.0;
    p.RangeMax = 1.0;
    cases.push_back({ "inverted range", p });
    p = base;
    p.RangeMax = NaN;
    cases.push_back({ "NaN range", p });
    p = base;
    p.RangeMin = Inf;
    cases.push_back({ "RangeMin +inf", p });
    p = base;
    p.RangeMax = -Inf;
    cases.push_back({ "RangeMax -inf", p });
    p = base;
    p.Mode = static_cast<GlobalDeformationMode>(7);
    cases.push_back({ "unknown mode", p });
  }
  auto bend = MakeParams(GlobalDeformationMode::Bend, 10.0, Vector3d(1, 2, 3), Vector3d(0, 1, 1));
  bend.BendDirection = Vector3d(0, -3, -3);
  cases.push_back({ "bend direction parallel to axis", bend });
  bend.BendDirection = Vector3d(1e-9, 2, 2);
  cases.push_back({ "bend direction nearly parallel to axis", bend });
  bend.BendDirection = Vector3d::Zero();
  cases.push_back({ "zero bend direction", bend });

  for (const Case& c : cases)
  {
    const std::string msg = GlobalDeformation::Validate(c.p);
    EXPECT_FALSE(msg.empty()) << c.name;
  }
}

} // namespace
