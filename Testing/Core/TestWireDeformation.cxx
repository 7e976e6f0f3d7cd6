// Unit tests for deform::WireReference / WireShape (Singh & Fiume 1998 wires).
//
// The references are the paper's formulas written out again here for straight wires, where
// the closest point, its parameter and the tangents are known in closed form; a brute-force
// scan of every segment checks the grid locator; and the multi-wire blend is checked on a
// case computed by hand.
#include "WireDeformation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace
{
using deform::WireFalloff;
using deform::WireInfluence;
using deform::WireOptions;
using deform::WireReference;
using deform::WireRotation;
using deform::WireShape;
using Eigen::MatrixX3d;
using Eigen::Vector3d;

// A straight wire from a to b sampled with `n` segments.
MatrixX3d Straight(const Vector3d& a, const Vector3d& b, int n)
{
  MatrixX3d p(n + 1, 3);
  for (int i = 0; i <= n; ++i)
  {
    p.row(i) = (a + (b - a) * (double(i) / n)).transpose();
  }
  return p;
}

std::vector<Eigen::Index> Range(Eigen::Index first, Eigen::Index count)
{
  std::vector<Eigen::Index> ids(count);
  for (Eigen::Index i = 0; i < count; ++i)
  {
    ids[i] = first + i;
  }
  return ids;
}

// Deform one point with one or more wires through the public API, as the filter does.
Vector3d DeformPoint(
  const WireReference& ref, const WireShape& shape, const Vector3d& p, double m = 1.0)
{
  std::vector<WireInfluence> inf;
  ref.Query(p.data(), inf);
  return shape.Deform(ref, inf.data(), inf.size(), m, p);
}

double Quartic(double x)
{
  return x < 1.0 ? (1 - x * x) * (1 - x * x) : 0.0;
}

TEST(WireDeformation, FalloffsAreOneAtTheWireZeroBeyondAndFlatAtTheRadius)
{
  for (auto f : { WireFalloff::Quartic, WireFalloff::Smooth, WireFalloff::Wendland })
  {
    EXPECT_DOUBLE_EQ(deform::WireFalloffValue(f, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(deform::WireFalloffValue(f, 1.0), 0.0);
    EXPECT_DOUBLE_EQ(deform::WireFalloffValue(f, 3.0), 0.0);
    double previous = 1.0;
    for (double x = 0.01; x < 1.0; x += 0.01)
    {
      const double v = deform::WireFalloffValue(f, x);
      EXPECT_LT(v, previous);
      EXPECT_GT(v, 0.0);
      previous = v;
    }
    // C^1 at the radius: the one-sided slope vanishes.
    const double h = 1e-4;
    EXPECT_NEAR(
      (deform::WireFalloffValue(f, 1.0) - deform::WireFalloffValue(f, 1.0 - h)) / h, 0.0, 1e-3);
  }
  EXPECT_DOUBLE_EQ(deform::WireFalloffValue(WireFalloff::Quartic, 0.5), 0.5625);
}

TEST(WireDeformation, IdentityWhenTheWiresAreNotMoved)
{
  // A bent wire and a closed wire; every rotation mode, with twist zero.
  MatrixX3d pts(9, 3);
  pts << 0, 0, 0, 1, 0, 0, 2, 0.5, 0, 3, 1.5, 0.3, //
    0, 3, 0, 1, 3, 0, 1, 4, 0, 0, 4, 0, 0, 3.5, 0.2;
  std::vector<std::vector<Eigen::Index>> lines = { { 0, 1, 2, 3 }, { 4, 5, 6, 7, 8, 4 } };
  WireReference ref;
  ASSERT_EQ(ref.Build(pts, lines, { 1.0, 0.8 }, WireFalloff::Quartic), "");
  EXPECT_TRUE(ref.WireClosed[1]);
  for (auto rotation : { WireRotation::None, WireRotation::Tangent, WireRotation::Frame })
  {
    WireShape shape;
    ASSERT_EQ(shape.Prepare(ref, pts, { {}, {} }, {}, rotation), "");
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 5.0);
    for (int i = 0; i < 500; ++i)
    {
      const Vector3d p(u(rng), u(rng), u(rng) * 0.3);
      EXPECT_LT((DeformPoint(ref, shape, p) - p).norm(), 1e-12);
    }
  }
}

TEST(WireDeformation, PointsBeyondTheRadiusStay)
{
  const MatrixX3d r = Straight({ 0, 0, 0 }, { 4, 0, 0 }, 8);
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, 9) }, { 0.5 }, WireFalloff::Quartic), "");
  MatrixX3d w = r;
  w.col(1).array() += 0.4; // moved, bent and rotated too
  w(4, 2) = 1.0;
  WireShape shape;
  ASSERT_EQ(shape.Prepare(ref, w, { { 2.0, 1.0 } }, {}, WireRotation::Frame), "");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 6.0);
  int tested = 0;
  for (int i = 0; i < 2000; ++i)
  {
    const Vector3d p(u(rng), u(rng), u(rng));
    // Distance to the segment [0, 4] on the x axis.
    const double x = std::min(4.0, std::max(0.0, p[0]));
    if ((p - Vector3d(x, 0, 0)).norm() >= 0.5)
    {
      EXPECT_EQ(DeformPoint(ref, shape, p), p);
      ++tested;
    }
  }
  EXPECT_GT(tested, 1000);
}

TEST(WireDeformation, TranslatedWireMovesPointsByTheFalloffTimesTheTranslation)
{
  const MatrixX3d r = Straight({ -2, 0, 0 }, { 2, 0, 0 }, 10);
  WireReference ref;
  const double radius = 1.5;
  ASSERT_EQ(ref.Build(r, { Range(0, 11) }, { radius }, WireFalloff::Quartic), "");
  const Vector3d delta(0.3, -0.7, 1.1);
  MatrixX3d w = r;
  w.rowwise() += delta.transpose();
  WireShape shape;
  ASSERT_EQ(shape.Prepare(ref, w, { {} }, {}, WireRotation::Tangent), "");
  for (double d : { 0.0, 0.2, 0.75, 1.2, 1.49 })
  {
    for (double x : { -1.3, 0.0, 0.55, 1.9 })
    {
      const Vector3d p(x, d * std::cos(x), d * std::sin(x));
      const Vector3d expected = p + Quartic(d / radius) * delta;
      EXPECT_LT((DeformPoint(ref, shape, p) - expected).norm(), 1e-12) << d << " " << x;
    }
  }
}

TEST(WireDeformation, ScaleActsRadiallyAboutTheWire)
{
  const MatrixX3d r = Straight({ 0, 0, -3 }, { 0, 0, 3 }, 6);
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, 7) }, { 2.0 }, WireFalloff::Smooth), "");
  WireShape shape;
  const double s = 2.5;
  ASSERT_EQ(shape.Prepare(ref, r, { { s, 1.0 } }, {}, WireRotation::Tangent), "");
  for (double d : { 0.1, 0.5, 1.0, 1.9 })
  {
    const Vector3d p(d * 0.6, d * 0.8, 0.7);
    const double f = deform::WireFalloffValue(WireFalloff::Smooth, d / 2.0);
    const Vector3d axis(0, 0, 0.7);
    const Vector3d expected = axis + (1.0 + (s - 1.0) * f) * (p - axis);
    EXPECT_LT((DeformPoint(ref, shape, p) - expected).norm(), 1e-12);
  }
}

TEST(WireDeformation, RotationTurnsAboutTheClosestPointByTheFalloffTimesTheAngle)
{
  // R on the x axis; W is R turned by alpha about z through the origin, so at u = origin
  // R(u) = W(u) = 0 and the tangent turns by alpha.
  const MatrixX3d r = Straight({ -1, 0, 0 }, { 1, 0, 0 }, 2);
  const double alpha = 1.1;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(alpha, Vector3d::UnitZ()).toRotationMatrix();
  MatrixX3d w = (rot * r.transpose()).transpose();
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, 3) }, { 1.0 }, WireFalloff::Quartic), "");
  for (auto mode : { WireRotation::Tangent, WireRotation::Frame })
  {
    for (double amount : { 1.0, 0.5, 0.0 })
    {
      WireShape shape;
      ASSERT_EQ(shape.Prepare(ref, w, { { 1.0, amount } }, {}, mode), "");
      for (double d : { 0.2, 0.6 })
      {
        const Vector3d p(0, d, 0);
        const double f = Quartic(d);
        const double angle = f * alpha * amount;
        const Vector3d expected(-d * std::sin(angle), d * std::cos(angle), 0.0);
        EXPECT_LT((DeformPoint(ref, shape, p) - expected).norm(), 1e-12) << amount;
      }
    }
  }
  // Without rotation only the (here zero) translation at u acts.
  WireShape none;
  ASSERT_EQ(none.Prepare(ref, w, { {} }, {}, WireRotation::None), "");
  EXPECT_LT((DeformPoint(ref, none, Vector3d(0, 0.4, 0)) - Vector3d(0, 0.4, 0)).norm(), 1e-12);
}

TEST(WireDeformation, FrameRotationFollowsARigidMotionOfACurvedWire)
{
  // A helix-like wire moved rigidly: its rotation-minimising frames move with it, so each
  // point near it turns by the fraction f of the same rotation Q about R(u), then moves by f(W(u) -
  // R(u)).
  const int n = 40;
  MatrixX3d r(n + 1, 3);
  for (int i = 0; i <= n; ++i)
  {
    const double t = 3.0 * i / n;
    r.row(i) << std::cos(t), std::sin(t), 0.4 * t;
  }
  // Curves alone cannot tell a twist about the first tangent, so W's first frame is R's
  // turned by the minimal rotation of the first tangents: take Q about an axis normal to
  // that tangent, which is then that minimal rotation.
  const Vector3d t0 = (r.row(1) - r.row(0)).transpose().normalized();
  const Vector3d axis = t0.cross(Vector3d(0.3, -0.5, 0.8)).normalized();
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.8, axis).toRotationMatrix();
  const Vector3d shift(0.2, -0.1, 0.3);
  MatrixX3d w = ((q * r.transpose()).colwise() + shift).transpose();
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, n + 1) }, { 0.6 }, WireFalloff::Wendland), "");
  WireShape shape;
  ASSERT_EQ(shape.Prepare(ref, w, { {} }, {}, WireRotation::Frame), "");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  int tested = 0;
  for (int i = 0; i <= n; i += 3)
  {
    const Vector3d p = r.row(i).transpose() + Vector3d(u(rng), u(rng), u(rng));
    std::vector<WireInfluence> inf;
    ref.Query(p.data(), inf);
    if (inf.size() != 1)
    {
      continue;
    }
    const auto& c = inf[0];
    const Vector3d a = r.row(ref.SegmentPoints[2 * c.Segment]).transpose();
    const Vector3d b = r.row(ref.SegmentPoints[2 * c.Segment + 1]).transpose();
    const Vector3d ru = a + c.T * (b - a);
    const Vector3d wu = q * ru + shift;
    const double f = c.Falloff;
    const Eigen::AngleAxisd full(q);
    const Vector3d expected =
      ru + Eigen::AngleAxisd(f * full.angle(), full.axis()) * (p - ru) + f * (wu - ru);
    // The frames are propagated along a polyline: exact for a rigid motion up to round-off.
    EXPECT_LT((shape.Deform(ref, inf.data(), 1, 1.0, p) - expected).norm(), 1e-9);
    ++tested;
  }
  EXPECT_GT(tested, 5);
}

TEST(WireDeformation, TwistTurnsAboutTheTangent)
{
  const MatrixX3d r = Straight({ 0, 0, 0 }, { 0, 0, 4 }, 4);
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, 5) }, { 1.0 }, WireFalloff::Quartic), "");
  // Twist growing linearly from 0 to pi along the wire.
  std::vector<double> twist = { 0, M_PI / 4, M_PI / 2, 3 * M_PI / 4, M_PI };
  for (auto mode : { WireRotation::Tangent, WireRotation::Frame })
  {
    WireShape shape;
    ASSERT_EQ(shape.Prepare(ref, r, { {} }, twist, mode), "");
    const Vector3d p(0.5, 0.0, 1.5); // u at z = 1.5: twist 3 pi / 8
    const double angle = Quartic(0.5) * 3 * M_PI / 8;
    const Vector3d expected(0.5 * std::cos(angle), 0.5 * std::sin(angle), 1.5);
    EXPECT_LT((DeformPoint(ref, shape, p) - expected).norm(), 1e-12);
  }
}

TEST(WireDeformation, DisjointWiresDoNotInterfere)
{
  MatrixX3d pts(6, 3);
  pts << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 5, 0, 1, 5, 0, 2, 5.5, 0;
  WireReference both, first;
  ASSERT_EQ(both.Build(pts, { { 0, 1, 2 }, { 3, 4, 5 } }, { 1.0, 1.0 }, WireFalloff::Quartic), "");
  ASSERT_EQ(first.Build(pts, { { 0, 1, 2 } }, { 1.0 }, WireFalloff::Quartic), "");
  MatrixX3d w = pts;
  w.row(1) << 1, 0.5, 0.2;
  w.row(4) << 1.5, 4.0, 1.0;
  WireShape shapeBoth, shapeFirst;
  ASSERT_EQ(
    shapeBoth.Prepare(both, w, { { 1.5, 1.0 }, { 0.5, 1.0 } }, {}, WireRotation::Tangent), "");
  ASSERT_EQ(shapeFirst.Prepare(first, w, { { 1.5, 1.0 } }, {}, WireRotation::Tangent), "");
  WireReference second;
  ASSERT_EQ(second.Build(pts, { { 3, 4, 5 } }, { 1.0 }, WireFalloff::Quartic), "");
  WireShape shapeSecond;
  ASSERT_EQ(shapeSecond.Prepare(second, w, { { 0.5, 1.0 } }, {}, WireRotation::Tangent), "");
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  int movedNear = 0;
  for (double m : { 0.5, 1.0, 3.0 })
  {
    for (int i = 0; i < 300; ++i)
    {
      const Vector3d p(1.0 + u(rng), u(rng), u(rng));       // near the first wire only
      const Vector3d q(1.0 + u(rng), 5.2 + u(rng), u(rng)); // near the second only
      EXPECT_EQ(DeformPoint(both, shapeBoth, p, m), DeformPoint(first, shapeFirst, p, m));
      EXPECT_EQ(DeformPoint(both, shapeBoth, q, m), DeformPoint(second, shapeSecond, q, m));
      movedNear += (DeformPoint(both, shapeBoth, q, m) - q).norm() > 1e-3 ? 1 : 0;
    }
  }
  EXPECT_GT(movedNear, 300);
}

TEST(WireDeformation, MultiWireBlendMatchesThePaperOnAHandComputedCase)
{
  // Two parallel wires along x at y = 0 and y = 1, radius 1, translated by (0, 0, 1) and
  // (0, 0, -2). The point (0, 0.25, 0) is at d1 = 0.25, d2 = 0.75:
  //   f1 = (1 - 1/16)^2 = 225/256, f2 = (1 - 9/16)^2 = 49/256,
  //   dp1 = (0, 0, 225/256), dp2 = (0, 0, -98/256).
  //   m = 1: dp = (dp1 |dp1| + dp2 |dp2|) / (|dp1| + |dp2|) = (225^2 - 98^2) / (256 (225 + 98))
  //   m = 2: (225^3 - 98^3) / (256 (225^2 + 98^2));
  //   m = 1/2: (225^1.5 - 98^1.5) / (256 (225^0.5 + 98^0.5)) = (3375 - 98^1.5) / (256 (15 +
  //   98^0.5)).
  MatrixX3d pts(4, 3);
  pts << -3, 0, 0, 3, 0, 0, -3, 1, 0, 3, 1, 0;
  WireReference ref;
  ASSERT_EQ(ref.Build(pts, { { 0, 1 }, { 2, 3 } }, { 1.0, 1.0 }, WireFalloff::Quartic), "");
  MatrixX3d w = pts;
  w.block(0, 2, 2, 1).array() += 1.0;
  w.block(2, 2, 2, 1).array() -= 2.0;
  WireShape shape;
  ASSERT_EQ(shape.Prepare(ref, w, { {}, {} }, {}, WireRotation::Tangent), "");
  const Vector3d p(0, 0.25, 0);
  const double a = 225.0, b = 98.0;
  EXPECT_NEAR(DeformPoint(ref, shape, p, 1.0)[2], (a * a - b * b) / (256.0 * (a + b)), 1e-14);
  EXPECT_NEAR(
    DeformPoint(ref, shape, p, 2.0)[2], (a * a * a - b * b * b) / (256.0 * (a * a + b * b)), 1e-14);
  EXPECT_NEAR(DeformPoint(ref, shape, p, 0.5)[2],
    (3375.0 - std::pow(b, 1.5)) / (256.0 * (15.0 + std::sqrt(b))), 1e-14);
  EXPECT_NEAR(DeformPoint(ref, shape, p, 1.0)[1], 0.25, 1e-15);
  // Large m: the larger displacement wins.
  EXPECT_NEAR(DeformPoint(ref, shape, p, 60.0)[2], a / 256.0, 1e-6);
}

TEST(WireDeformation, GridLocatorFindsWhatABruteForceScanFinds)
{
  // 30 random polylines of 40 segments, random radii; random points.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0), step(-0.5, 0.5), rad(0.2, 1.5);
  const int wires = 30, segs = 40;
  MatrixX3d pts(wires * (segs + 1), 3);
  std::vector<std::vector<Eigen::Index>> lines;
  std::vector<double> radii;
  for (int w = 0; w < wires; ++w)
  {
    Vector3d x(u(rng), u(rng), u(rng));
    std::vector<Eigen::Index> line;
    for (int k = 0; k <= segs; ++k)
    {
      pts.row(w * (segs + 1) + k) = x.transpose();
      line.push_back(w * (segs + 1) + k);
      x += Vector3d(step(rng), step(rng), step(rng));
    }
    lines.push_back(line);
    radii.push_back(rad(rng));
  }
  WireReference ref;
  ASSERT_EQ(ref.Build(pts, lines, radii, WireFalloff::Quartic), "");
  int found = 0;
  for (int i = 0; i < 3000; ++i)
  {
    const Vector3d p(u(rng), u(rng), u(rng));
    std::vector<WireInfluence> inf;
    ref.Query(p.data(), inf);
    // Brute force: the closest distance per wire.
    std::vector<WireInfluence> brute;
    for (int w = 0; w < wires; ++w)
    {
      double best = HUGE_VAL;
      for (int k = 0; k < segs; ++k)
      {
        const Vector3d a = pts.row(lines[w][k]).transpose(),
                       b = pts.row(lines[w][k + 1]).transpose();
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (p - a - t * (b - a)).norm());
      }
      const double f = Quartic(best / radii[w]);
      if (f > 0.0)
      {
        WireInfluence c;
        c.Segment = w;
        c.Falloff = f;
        brute.push_back(c);
      }
    }
    ASSERT_EQ(inf.size(), brute.size()) << i;
    for (std::size_t k = 0; k < inf.size(); ++k)
    {
      EXPECT_EQ(ref.SegmentWire[inf[k].Segment], brute[k].Segment);
      EXPECT_NEAR(inf[k].Falloff, brute[k].Falloff, 1e-6);
    }
    found += static_cast<int>(inf.size());
  }
  EXPECT_GT(found, 300); // the test really exercises influences
}

TEST(WireDeformation, DeformationIsContinuousAcrossPolylineVertices)
{
  // A wire with a corner at (1, 0, 0), bent further in W: points just before and after the
  // corner's bisector get nearly the same displacement (the tangents are continuous).
  MatrixX3d r(3, 3);
  r << 0, 0, 0, 1, 0, 0, 1.8, 0.6, 0;
  MatrixX3d w = r;
  w.row(2) << 1.3, 0.9, 0.2;
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { { 0, 1, 2 } }, { 1.0 }, WireFalloff::Quartic), "");
  for (auto mode : { WireRotation::Tangent, WireRotation::Frame })
  {
    WireShape shape;
    ASSERT_EQ(shape.Prepare(ref, w, { {} }, {}, mode), "");
    // On the convex side, along the normal of segment 1 at the corner: just before it the
    // closest point is the corner (found on segment 0, t = 1), just after it is on segment
    // 1 (t > 0). Per-segment tangents would jump there: segment 0 keeps its direction in W,
    // segment 1 turns.
    const Vector3d corner(1, 0, 0);
    const Vector3d along(0.8, 0.6, 0.0), normal(0.6, -0.8, 0.0);
    for (double e : { 1e-3, 1e-5 })
    {
      const Vector3d p0 = corner + 0.3 * normal - e * along;
      const Vector3d p1 = corner + 0.3 * normal + e * along;
      std::vector<WireInfluence> i0, i1;
      ref.Query(p0.data(), i0);
      ref.Query(p1.data(), i1);
      ASSERT_EQ(i0.size(), 1u);
      ASSERT_EQ(i1.size(), 1u);
      EXPECT_NE(i0[0].Segment, i1[0].Segment); // the test does cross segments
      EXPECT_LT(
        (DeformPoint(ref, shape, p0) - p0 - (DeformPoint(ref, shape, p1) - p1)).norm(), 50 * e);
    }
  }
}

TEST(WireDeformation, TwistBeyondHalfATurnIsKept)
{
  const MatrixX3d r = Straight({ 0, 0, 0 }, { 0, 0, 4 }, 4);
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, 5) }, { 1.0 }, WireFalloff::Quartic), "");
  const std::vector<double> twist(5, 1.5 * M_PI); // 270 degrees everywhere
  for (auto mode : { WireRotation::None, WireRotation::Tangent, WireRotation::Frame })
  {
    WireShape shape;
    ASSERT_EQ(shape.Prepare(ref, r, { {} }, twist, mode), "");
    // d with F = 1/2: (1 - d^2)^2 = 1/2.
    const double d = std::sqrt(1.0 - std::sqrt(0.5));
    const Vector3d p(d, 0.0, 2.0);
    const double angle = 0.75 * M_PI; // half of 270 degrees, not -45
    EXPECT_LT(
      (DeformPoint(ref, shape, p) - Vector3d(d * std::cos(angle), d * std::sin(angle), 2.0)).norm(),
      1e-12);
  }
}

TEST(WireDeformation, ClosedWiresAreSmoothAcrossTheSeam)
{
  // A circle, closed as ParaView's closed Spline Source closes it: the last point repeats
  // the first under its own index. W: a non-planar closed curve, whose rotation-minimising
  // frames do not close up (holonomy) while the circle's do.
  const int n = 60;
  MatrixX3d r(n + 1, 3), w(n + 1, 3);
  for (int i = 0; i <= n; ++i)
  {
    const double a = 2 * M_PI * (i % n) / n;
    r.row(i) << std::cos(a), std::sin(a), 0.0;
    w.row(i) << std::cos(a), std::sin(a), 0.6 * std::sin(2 * a) + 0.4 * std::cos(3 * a);
  }
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, n + 1) }, { 0.5 }, WireFalloff::Quartic), "");
  ASSERT_TRUE(ref.WireClosed[0]);
  for (auto mode : { WireRotation::Tangent, WireRotation::Frame })
  {
    WireShape shape;
    ASSERT_EQ(shape.Prepare(ref, w, { {} }, {}, mode), "");
    // Across the seam: along the outward normal of the last segment at the first point,
    // the closest point passes from the last segment (t < 1) to the first point (found on
    // the first segment, t = 0). The displacement must not jump there.
    const Vector3d seam = r.row(0).transpose();
    const Vector3d along = (r.row(n) - r.row(n - 1)).transpose().normalized();
    const Vector3d normal = along.cross(Vector3d::UnitZ());
    for (double e : { 1e-4, 1e-6 })
    {
      const Vector3d before = seam + 0.2 * normal - e * along;
      const Vector3d after = seam + 0.2 * normal + e * along;
      std::vector<WireInfluence> i0, i1;
      ref.Query(before.data(), i0);
      ref.Query(after.data(), i1);
      ASSERT_EQ(i0.size(), 1u);
      ASSERT_EQ(i1.size(), 1u);
      EXPECT_NE(i0[0].Segment, i1[0].Segment); // the test does cross the seam
      EXPECT_LT(
        (DeformPoint(ref, shape, before) - before - (DeformPoint(ref, shape, after) - after))
          .norm(),
        100 * e)
        << static_cast<int>(mode);
    }
  }
}

TEST(WireDeformation, GridLocatorHandlesFarApartWiresOfMixedRadii)
{
  // Tiny and huge radii, wires far apart (the grid coarsens), points everywhere.
  MatrixX3d pts(8, 3);
  pts << 0, 0, 0, 0.01, 0, 0, 100, 100, 100, 101, 100, 100, -50, 20, 0, -50, 21, 0, 0, 0, 50, 0, 0,
    51;
  const std::vector<double> radii = { 0.002, 30.0, 0.5, 80.0 };
  WireReference ref;
  ASSERT_EQ(
    ref.Build(pts, { { 0, 1 }, { 2, 3 }, { 4, 5 }, { 6, 7 } }, radii, WireFalloff::Smooth), "");
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-120.0, 140.0), near(-0.6, 0.6);
  int found = 0;
  for (int i = 0; i < 4000; ++i)
  {
    Vector3d p(u(rng), u(rng), u(rng));
    if (i % 4 == 1)
    {
      p = Vector3d(0.005 + near(rng) * 0.01, near(rng) * 0.004, near(rng) * 0.004); // the tiny one
    }
    else if (i % 4 == 2)
    {
      p = Vector3d(-50 + near(rng), 20.5 + near(rng), near(rng)); // the small one
    }
    std::vector<WireInfluence> inf;
    ref.Query(p.data(), inf);
    std::size_t k = 0;
    for (int wire = 0; wire < 4; ++wire)
    {
      const Vector3d a = pts.row(2 * wire).transpose(), b = pts.row(2 * wire + 1).transpose();
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const double d = (p - a - t * (b - a)).norm();
      if (d < radii[wire] && deform::WireFalloffValue(WireFalloff::Smooth, d / radii[wire]) > 0)
      {
        ASSERT_LT(k, inf.size()) << i;
        EXPECT_EQ(ref.SegmentWire[inf[k].Segment], wire);
        EXPECT_NEAR(inf[k].T, t, 1e-12);
        ++k;
        ++found;
      }
    }
    EXPECT_EQ(k, inf.size()) << i;
  }
  EXPECT_GT(found, 1500);
}

TEST(WireDeformation, BadInputIsReported)
{
  MatrixX3d pts(4, 3);
  pts << 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0;
  WireReference ref;
  EXPECT_NE(ref.Build(pts, {}, {}, WireFalloff::Quartic).find("no wires"), std::string::npos);
  EXPECT_NE(
    ref.Build(pts, { { 0, 2 } }, { 0.0 }, WireFalloff::Quartic).find("radius"), std::string::npos);
  EXPECT_NE(
    ref.Build(pts, { { 0, 2 } }, { -1.0 }, WireFalloff::Quartic).find("wire 0"), std::string::npos);
  EXPECT_NE(ref.Build(pts, { { 0, 1 } }, { 1.0 }, WireFalloff::Quartic).find("no segment"),
    std::string::npos);
  // Zero-length segments are dropped and counted.
  ASSERT_EQ(ref.Build(pts, { { 0, 1, 2, 3 } }, { 1.0 }, WireFalloff::Quartic), "");
  EXPECT_EQ(ref.DroppedSegments(), 2);
  EXPECT_EQ(ref.NumberOfSegments(), 1);
  WireShape shape;
  EXPECT_NE(
    shape.Prepare(ref, pts.topRows(3), { {} }, {}, WireRotation::Tangent).find("number of points"),
    std::string::npos);
  MatrixX3d bad = pts;
  bad(2, 1) = NAN;
  EXPECT_NE(shape.Prepare(ref, bad, { {} }, {}, WireRotation::Tangent).find("not finite"),
    std::string::npos);
  // A wire collapsed to a point in W keeps a defined rotation (R's tangent).
  MatrixX3d collapsed = pts;
  collapsed.row(2) = collapsed.row(0);
  ASSERT_EQ(shape.Prepare(ref, collapsed, { {} }, {}, WireRotation::Frame), "");
  const Vector3d p(0.5, 0.2, 0.0);
  EXPECT_TRUE(DeformPoint(ref, shape, p).allFinite());
}
// The analytic Jacobian against central differences of Deform at points near the wires:
// returns the largest |J - J_fd| and counts the points tested, blended (more than one wire)
// and clamped (a closest point at a segment end). Its value must be Deform's. Points whose
// influences change segment or clamping within the difference step are left out (the map
// has a kink there).
struct JacobianCheck
{
  int Tested = 0, Blended = 0, Clamped = 0;
  double Worst = 0.0, Largest = 0.0; // |J - J_fd|, |J - I|
};

JacobianCheck CheckJacobian(const WireReference& ref, const WireShape& shape, double m,
  const MatrixX3d& near, double spread, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  const double h = 1e-6;
  auto sameCase = [](const WireInfluence& a, const WireInfluence& b) {
    return a.Segment == b.Segment && (a.T == 0.0) == (b.T == 0.0) && (a.T == 1.0) == (b.T == 1.0);
  };
  JacobianCheck check;
  for (int k = 0; k < 120; ++k)
  {
    const Vector3d p = near.row(k % near.rows()).transpose() + Vector3d(u(rng), u(rng), u(rng));
    std::vector<WireInfluence> inf;
    ref.Query(p.data(), inf);
    if (inf.empty())
    {
      continue;
    }
    bool same = true;
    Eigen::Matrix3d fd;
    for (int c = 0; c < 3 && same; ++c)
    {
      Vector3d a = p, b = p;
      a[c] += h;
      b[c] -= h;
      std::vector<WireInfluence> ia, ib;
      ref.Query(a.data(), ia);
      ref.Query(b.data(), ib);
      same = ia.size() == inf.size() && ib.size() == inf.size();
      for (std::size_t j = 0; same && j < inf.size(); ++j)
      {
        same = sameCase(ia[j], inf[j]) && sameCase(ib[j], inf[j]);
      }
      fd.col(c) = (shape.Deform(ref, ia.data(), ia.size(), m, a) -
                    shape.Deform(ref, ib.data(), ib.size(), m, b)) /
        (2 * h);
    }
    if (!same)
    {
      continue;
    }
    double jacobian[9];
    const Vector3d value = shape.DeformWithJacobian(ref, inf.data(), inf.size(), m, p, jacobian);
    EXPECT_LT((value - shape.Deform(ref, inf.data(), inf.size(), m, p)).norm(), 1e-12);
    const Eigen::Matrix3d J = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobian);
    check.Worst = std::max(check.Worst, (J - fd).norm());
    check.Largest = std::max(check.Largest, (J - Eigen::Matrix3d::Identity()).norm());
    ++check.Tested;
    check.Blended += inf.size() > 1;
    check.Clamped += std::any_of(
      inf.begin(), inf.end(), [](const WireInfluence& i) { return i.T == 0.0 || i.T == 1.0; });
  }
  return check;
}

// In every rotation mode and fall-off, with a twist array, a scale, a rotation amount and two
// open wires that overlap (the blend, exponents 1 and 2.5), bent non-rigidly.
TEST(WireDeformation, JacobianMatchesFiniteDifferencesInEveryMode)
{
  const int n = 30;
  MatrixX3d r(2 * (n + 1), 3), w(2 * (n + 1), 3);
  for (int i = 0; i <= n; ++i)
  {
    const double t = 2.5 * i / n;
    r.row(i) << std::cos(t), std::sin(t), 0.3 * t;                 // a helix
    r.row(n + 1 + i) << 1.2 - 0.8 * t, 0.3 + 0.1 * t * t, 0.2 * t; // a bent line across it
  }
  for (Eigen::Index i = 0; i < r.rows(); ++i)
  {
    const Vector3d x = r.row(i).transpose();
    w.row(i) = (x + Vector3d(0.2 * std::sin(2 * x[2]), 0.15 * x[0] * x[1], -0.1 + 0.2 * x[0]))
                 .transpose(); // a non-rigid bend of both wires
  }
  std::vector<double> twist(r.rows());
  for (std::size_t i = 0; i < twist.size(); ++i)
  {
    twist[i] = 0.6 * std::sin(0.3 * static_cast<double>(i));
  }
  WireOptions options;
  options.Scale = 1.4;
  options.RotationAmount = 0.8;
  for (WireFalloff falloff : { WireFalloff::Quartic, WireFalloff::Smooth, WireFalloff::Wendland })
  {
    WireReference ref;
    ASSERT_EQ(ref.Build(r, { Range(0, n + 1), Range(n + 1, n + 1) }, { 0.5, 0.7 }, falloff), "");
    for (WireRotation rotation : { WireRotation::None, WireRotation::Tangent, WireRotation::Frame })
    {
      WireShape shape;
      ASSERT_EQ(shape.Prepare(ref, w, { options, options }, twist, rotation), "");
      for (double m : { 1.0, 2.5 })
      {
        const JacobianCheck c = CheckJacobian(ref, shape, m, r, 0.45, 5);
        std::printf("falloff %d, rotation %d, m %.1f: %d points (%d blended, %d clamped), "
                    "|J - I| up to %.2f, |J - J_fd| up to %.1e\n",
          static_cast<int>(falloff), static_cast<int>(rotation), m, c.Tested, c.Blended, c.Clamped,
          c.Largest, c.Worst);
        SCOPED_TRACE(::testing::Message()
          << "falloff " << static_cast<int>(falloff) << ", rotation " << static_cast<int>(rotation)
          << ", m " << m);
        EXPECT_GT(c.Tested, 40);
        EXPECT_GT(c.Blended, 3) << "the blend of two wires is exercised";
        EXPECT_GT(c.Clamped, 3) << "closest points at the wires' ends are exercised";
        EXPECT_GT(c.Largest, 0.3) << "the map is far from a translation: the test can fail";
        // Central differences err by about h^2 |f3| + 1e-16 / h: measured 2e-10 to 4e-10.
        EXPECT_LT(c.Worst, 1e-8);
      }
    }
  }
}

// A closed wire (a circle, across its seam) bent and twisted, and a curved wire reversed
// (W = -R: W' = -R' on every segment, the tangent rotation's half-turn branch).
TEST(WireDeformation, JacobianMatchesFiniteDifferencesOnClosedAndReversedWires)
{
  const int n = 24;
  MatrixX3d circle(n, 3), bentCircle(n, 3);
  std::vector<Eigen::Index> loop = Range(0, n);
  loop.push_back(0);
  std::vector<double> twist(n);
  for (int i = 0; i < n; ++i)
  {
    const double a = 2 * M_PI * i / n;
    circle.row(i) << std::cos(a), std::sin(a), 0.0;
    bentCircle.row(i) << 1.1 * std::cos(a), std::sin(a), 0.3 * std::sin(2 * a);
    twist[i] = 0.5 * std::cos(a);
  }
  WireReference closed;
  ASSERT_EQ(closed.Build(circle, { loop }, { 0.4 }, WireFalloff::Quartic), "");
  for (WireRotation rotation : { WireRotation::Tangent, WireRotation::Frame })
  {
    WireShape shape;
    ASSERT_EQ(shape.Prepare(closed, bentCircle, { {} }, twist, rotation), "");
    const JacobianCheck c = CheckJacobian(closed, shape, 1.0, circle, 0.3, 7);
    std::printf("closed wire, rotation %d: %d points, |J - I| up to %.2f, |J - J_fd| up to %.1e\n",
      static_cast<int>(rotation), c.Tested, c.Largest, c.Worst);
    EXPECT_GT(c.Tested, 60);
    EXPECT_GT(c.Largest, 0.3);
    EXPECT_LT(c.Worst, 1e-8);
  }

  const int k = 20;
  MatrixX3d arc(k + 1, 3);
  for (int i = 0; i <= k; ++i)
  {
    const double a = 1.5 * i / k;
    arc.row(i) << std::cos(a), std::sin(a), 0.2 * a;
  }
  const MatrixX3d reversed = -arc;
  WireReference open;
  ASSERT_EQ(open.Build(arc, { Range(0, k + 1) }, { 0.5 }, WireFalloff::Smooth), "");
  WireShape shape;
  ASSERT_EQ(shape.Prepare(open, reversed, { {} }, {}, WireRotation::Tangent), "");
  const JacobianCheck c = CheckJacobian(open, shape, 1.0, arc, 0.35, 9);
  std::printf("reversed wire: %d points, |J - I| up to %.2f, |J - J_fd| up to %.1e\n", c.Tested,
    c.Largest, c.Worst);
  EXPECT_GT(c.Tested, 60);
  EXPECT_GT(c.Largest, 0.3);
  EXPECT_LT(c.Worst, 1e-8);
}

// Where no wire reaches (and where the wires do not move), the Jacobian is the identity.
TEST(WireDeformation, JacobianIsTheIdentityWhereNothingMoves)
{
  const MatrixX3d r = Straight(Vector3d(0, 0, 0), Vector3d(2, 0, 0), 4);
  WireReference ref;
  ASSERT_EQ(ref.Build(r, { Range(0, 5) }, { 0.5 }, WireFalloff::Quartic), "");
  WireShape shape;
  ASSERT_EQ(shape.Prepare(ref, r, { {} }, {}, WireRotation::Tangent), "");
  for (const Vector3d& p : { Vector3d(1.1, 0.2, 0.1), Vector3d(1.0, 3.0, 0.0) })
  {
    std::vector<WireInfluence> inf;
    ref.Query(p.data(), inf);
    double jacobian[9];
    EXPECT_LT(
      (shape.DeformWithJacobian(ref, inf.data(), inf.size(), 1.0, p, jacobian) - p).norm(), 1e-15);
    const Eigen::Matrix3d J = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobian);
    EXPECT_LT((J - Eigen::Matrix3d::Identity()).norm(), 1e-14) << p.transpose();
  }
}
} // namespace
