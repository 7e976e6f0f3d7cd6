// Unit tests for deform::InverseDistanceInterpolant (Witteveen & Bijl's IDW, summed by a
// tree). The reference is a brute-force sum written here from the formula, not from the
// class: the tree with opening ratio 0 must equal it, and with larger ratios stay within
// the errors measured (and stated in the class comment).
#include "InverseDistanceInterpolant.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace
{
using deform::InverseDistanceInterpolant;
using deform::InverseDistanceOptions;
using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

// A body (`inner` nodes on an ellipsoid of semi-axes 2, 0.5, 0.3) and a far field (`outer`
// nodes on a cube of half-size 6). Rows: inner first.
MatrixX3d BodyAndFarField(int inner, int outer, unsigned seed = 5)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  MatrixX3d x(inner + outer, 3);
  for (int i = 0; i < inner; ++i)
  {
    const Vector3d v = Vector3d(g(rng), g(rng), g(rng)).normalized();
    x.row(i) << 2.0 * v[0], 0.5 * v[1], 0.3 * v[2];
  }
  for (int i = 0; i < outer; ++i)
  {
    Vector3d v(u(rng), u(rng), u(rng));
    v[i % 3] = (i / 3) % 2 ? 6.0 : -6.0;
    x.row(inner + i) = v.transpose();
  }
  return x;
}

// The body rotated by `degrees` about z through (0.5, 0, 0): displacements and (row-major)
// linear parts; the far field fixed (identity).
void Pitch(const MatrixX3d& x, int inner, double degrees, MatrixX3d& d, MatrixXd& linear)
{
  const Matrix3d R =
    Eigen::AngleAxisd(degrees * M_PI / 180.0, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d pivot(0.5, 0, 0);
  d.setZero(x.rows(), 3);
  linear.setZero(x.rows(), 9);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    const Matrix3d L = i < inner ? R : Matrix3d::Identity();
    const Vector3d p = x.row(i).transpose();
    if (i < inner)
    {
      d.row(i) = (L * (p - pivot) + pivot - p).transpose();
    }
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        linear(i, 3 * r + c) = L(r, c);
      }
    }
  }
}

// BodyAndFarField(inner, outer) with the body pitched by `degrees` (Pitch).
struct Pitched
{
  MatrixX3d X, D;
  MatrixXd Linear;
};

Pitched PitchedBody(int inner, int outer, double degrees)
{
  Pitched p{ BodyAndFarField(inner, outer), MatrixX3d(), MatrixXd() };
  Pitch(p.X, inner, degrees, p.D, p.Linear);
  return p;
}

// The formula, summed over every node: d(q) and max_i |f_i(q) - d(q)|.
Vector3d BruteForce(const MatrixX3d& x, const MatrixX3d& d, const MatrixXd& linear,
  const Vector3d& q, double L, double E, double* spread = nullptr)
{
  double W = 0.0;
  Vector3d N = Vector3d::Zero();
  std::vector<Vector3d> f(static_cast<std::size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    Matrix3d Li = Matrix3d::Identity();
    if (linear.size())
    {
      for (int r = 0; r < 3; ++r)
      {
        for (int c = 0; c < 3; ++c)
        {
          Li(r, c) = linear(i, 3 * r + c);
        }
      }
    }
    const Vector3d xi = x.row(i).transpose();
    f[static_cast<std::size_t>(i)] = d.row(i).transpose() + (Li - Matrix3d::Identity()) * (q - xi);
    const double r = (q - xi).norm();
    const double w = std::pow(L / r, 3) + std::pow(E / r, 5);
    W += w;
    N += w * f[static_cast<std::size_t>(i)];
  }
  const Vector3d result = N / W;
  if (spread)
  {
    *spread = 0.0;
    for (const Vector3d& fi : f)
    {
      *spread = std::max(*spread, (fi - result).norm());
    }
  }
  return result;
}

// L and E from the formula's definitions: the moving nodes' largest distance from their
// centroid, and 5 x their mean displacement.
void LengthAndInfluence(const MatrixX3d& x, const MatrixX3d& d, int moving, double& L, double& E)
{
  const Vector3d c = x.topRows(moving).colwise().mean().transpose();
  L = 0.0;
  E = 0.0;
  for (int i = 0; i < moving; ++i)
  {
    L = std::max(L, (x.row(i).transpose() - c).norm());
    E += d.row(i).norm();
  }
  E = 5.0 * E / moving;
}

Vector3d Map(const InverseDistanceInterpolant& f, const Vector3d& q, Matrix3d* J = nullptr)
{
  double out[3], jac[9];
  f.MapPoints(1, q.data(), out, J ? jac : nullptr);
  if (J)
  {
    *J = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jac);
  }
  return Vector3d(out[0], out[1], out[2]);
}

MatrixX3d Queries(int n, unsigned seed = 9)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.5, 5.5);
  MatrixX3d q(n, 3);
  for (int i = 0; i < n; ++i)
  {
    q.row(i) << u(rng), u(rng) / 2, u(rng) / 2;
  }
  return q;
}

TEST(InverseDistance, WithoutClustersItIsTheBruteForceSum)
{
  const int inner = 600;
  const auto [x, d, linear] = PitchedBody(inner, 400, 30.0);
  InverseDistanceOptions o;
  o.OpeningRatio = 0.0;
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, o), "");
  ASSERT_EQ(f.Solve(d, linear), "");
  double L, E;
  LengthAndInfluence(x, d, inner, L, E);
  EXPECT_NEAR(f.GetLength(), L, 1e-12 * L);
  EXPECT_NEAR(f.GetInfluence(), E, 1e-12 * E);
  const MatrixX3d q = Queries(200);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < q.rows(); ++i)
  {
    const Vector3d p = q.row(i).transpose();
    const Vector3d exact = BruteForce(x, d, linear, p, L, E);
    worst = std::max(worst, (Map(f, p) - p - exact).norm());
  }
  EXPECT_LT(worst, 1e-12);
  // Without the linear parts it is plain IDW of the displacements: different, and also exact.
  ASSERT_EQ(f.Solve(d), "");
  const Vector3d p = q.row(0).transpose();
  EXPECT_LT((Map(f, p) - p - BruteForce(x, d, MatrixXd(), p, L, E)).norm(), 1e-12);
  EXPECT_GT(
    (BruteForce(x, d, MatrixXd(), p, L, E) - BruteForce(x, d, linear, p, L, E)).norm(), 1e-3);
}

TEST(InverseDistance, TheTreesSumIsCloseToTheExactSum)
{
  const int inner = 6000;
  const auto [x, d, linear] = PitchedBody(inner, 3000, 10.0);
  double L, E;
  LengthAndInfluence(x, d, inner, L, E);
  const MatrixX3d q = Queries(300);
  // The largest error over the largest displacement, as measured (a margin of 2.5 is
  // allowed): with the rotation's linear parts (every body node proposes the same rigid
  // motion: only the weights are approximated), and without (the proposals vary across a
  // cluster too).
  struct Row
  {
    bool WithLinear;
    double Ratio, Measured;
  };
  const Row rows[] = { { true, 0.1, 3.9e-6 }, { true, 0.3, 2.9e-4 }, { true, 0.5, 3.1e-3 },
    { false, 0.1, 2.0e-5 }, { false, 0.3, 7.7e-4 }, { false, 0.5, 2.2e-3 } };
  for (const Row& row : rows)
  {
    const MatrixXd& lin = row.WithLinear ? linear : MatrixXd();
    InverseDistanceOptions o;
    o.OpeningRatio = row.Ratio;
    InverseDistanceInterpolant f;
    ASSERT_EQ(f.SetNodes(x, o), "");
    ASSERT_EQ(f.Solve(d, lin), "");
    double worst = 0.0, largest = 0.0;
    for (Eigen::Index i = 0; i < q.rows(); ++i)
    {
      const Vector3d p = q.row(i).transpose();
      const Vector3d exact = BruteForce(x, d, lin, p, L, E);
      worst = std::max(worst, (Map(f, p) - p - exact).norm());
      largest = std::max(largest, exact.norm());
    }
    std::printf("%s linear parts, opening ratio %.1f: largest error %.3g of the largest "
                "displacement %.3g\n",
      row.WithLinear ? "with" : "without", row.Ratio, worst / largest, largest);
    EXPECT_LT(worst, 2.5 * row.Measured * largest) << row.WithLinear << " " << row.Ratio;
    EXPECT_GT(worst, 0.0); // (the tree did shorten the sum)
  }
}

TEST(InverseDistance, TheTreesSumHasNoJumps)
{
  // Where a cluster starts to count as one term its term fades in (and its children's
  // out): consecutive samples h apart along lines through the field differ by about h
  // times the Jacobian, never by a jump.
  const int inner = 4000;
  const auto [x, d, linear] = PitchedBody(inner, 2000, 30.0);
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, InverseDistanceOptions()), "");
  ASSERT_EQ(f.Solve(d, linear), "");
  const double h = 1e-3;
  double worst = 0.0;
  for (int line = 0; line < 4; ++line)
  {
    const Vector3d start(-5.0, -2.0 + line, 0.7 - 0.4 * line),
      end(5.0, 1.5 - line, -0.5 + 0.3 * line);
    const Vector3d step = (end - start).normalized() * h;
    const int n = static_cast<int>((end - start).norm() / h);
    std::vector<double> in(3 * static_cast<std::size_t>(n)), out(in.size()), J(3 * in.size());
    for (int i = 0; i < n; ++i)
    {
      const Vector3d p = start + i * step;
      std::copy(p.data(), p.data() + 3, in.data() + 3 * i);
    }
    f.MapPoints(static_cast<std::size_t>(n), in.data(), out.data(), J.data());
    for (int i = 1; i < n; ++i)
    {
      const Vector3d change =
        Vector3d::Map(out.data() + 3 * i) - Vector3d::Map(out.data() + 3 * (i - 1));
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Ji(J.data() + 9 * i);
      const Vector3d expected = Ji * step;
      // Beyond the map's own change: its curvature (h^2) and a jump, if any.
      worst = std::max(worst, (change - expected).norm() / h);
    }
  }
  std::printf("largest |change - J step| / step along the lines: %.3g\n", worst);
  // Measured: 0.0024 (the curvature, and the blend's own slope, which the Jacobian leaves
  // out); without the blend (first-order clusters) the jumps gave 4.1.
  EXPECT_LT(worst, 0.01);
}

TEST(InverseDistance, InterpolatesEveryNodeAndKeepsPinnedNodesExactly)
{
  const int inner = 500;
  const auto [x, d, linear] = PitchedBody(inner, 300, 45.0);
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, InverseDistanceOptions()), "");
  ASSERT_EQ(f.Solve(d, linear), "");
  std::vector<double> atNodes(3 * static_cast<std::size_t>(x.rows()));
  f.MapNodes(atNodes.data());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    const Vector3d p = x.row(i).transpose();
    Matrix3d J;
    const Vector3d y = Map(f, p, &J);
    EXPECT_EQ(Vector3d::Map(atNodes.data() + 3 * i), y) << i; // (MapNodes: the same, in O(k))
    if (i < inner)
    {
      EXPECT_LT((y - p - d.row(i).transpose()).norm(), 1e-14) << i;
    }
    else
    {
      EXPECT_EQ(y, p) << i; // pinned: exactly where it was
      EXPECT_LT((J - Matrix3d::Identity()).norm(), 1e-15);
    }
  }
}

TEST(InverseDistance, ReproducesAnAffineMotionOfEveryNodeEverywhere)
{
  const MatrixX3d x = BodyAndFarField(700, 300);
  Matrix3d A;
  A << 0.9, 0.1, 0.0, -0.2, 1.1, 0.05, 0.0, 0.3, 1.0;
  A = Eigen::AngleAxisd(1.2, Vector3d(1, 2, 3).normalized()).toRotationMatrix() * A;
  const Vector3d t(0.5, -1.0, 2.0);
  MatrixX3d d(x.rows(), 3);
  MatrixXd linear(x.rows(), 9);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    d.row(i) = (A * x.row(i).transpose() + t - x.row(i).transpose()).transpose();
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        linear(i, 3 * r + c) = A(r, c);
      }
    }
  }
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, InverseDistanceOptions()), "");
  ASSERT_EQ(f.Solve(d, linear), "");
  const MatrixX3d q = Queries(200, 4);
  for (Eigen::Index i = 0; i < q.rows(); ++i)
  {
    const Vector3d p = q.row(i).transpose();
    Matrix3d J;
    const Vector3d y = Map(f, p, &J);
    EXPECT_LT((y - (A * p + t)).norm(), 1e-12) << i;
    EXPECT_LT((J - A).norm(), 1e-12) << i;
  }
  // Without the linear parts a rotation is not reproduced: the blend shears.
  ASSERT_EQ(f.Solve(d), "");
  const Vector3d p = q.row(0).transpose();
  EXPECT_GT((Map(f, p) - (A * p + t)).norm(), 1e-2);
}

TEST(InverseDistance, JacobianMatchesFiniteDifferences)
{
  const int inner = 300;
  const auto [x, d, linear] = PitchedBody(inner, 200, 20.0);
  for (bool withLinear : { true, false })
  {
    InverseDistanceOptions o;
    o.OpeningRatio = 0.0; // (the tree's sum jumps where a cluster opens: no differences across it)
    InverseDistanceInterpolant f;
    ASSERT_EQ(f.SetNodes(x, o), "");
    ASSERT_EQ(f.Solve(d, withLinear ? linear : MatrixXd()), "");
    const MatrixX3d q = Queries(50, 2);
    for (Eigen::Index i = 0; i < q.rows(); ++i)
    {
      const Vector3d p = q.row(i).transpose();
      Matrix3d J;
      Map(f, p, &J);
      const double h = 1e-6;
      for (int c = 0; c < 3; ++c)
      {
        const Vector3d e = h * Vector3d::Unit(c);
        const Vector3d fd = (Map(f, p + e) - Map(f, p - e)) / (2 * h);
        EXPECT_LT((J.col(c) - fd).norm(), 1e-6 * (1 + J.norm())) << i << " " << c;
      }
    }
  }
}

TEST(InverseDistance, FarClustersTermsHaveTheirExactJacobian)
{
  // Two compact, anisotropic clusters of nodes far from the query points: each one term
  // (nowhere near the blend band), so the sum is the second-order cluster terms alone and
  // finite differences must match its Jacobian tightly.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int per = 64;
  MatrixX3d x(2 * per, 3);
  MatrixX3d d = MatrixX3d::Zero(2 * per, 3);
  MatrixXd linear = MatrixXd::Zero(2 * per, 9);
  const Matrix3d R = Eigen::AngleAxisd(0.4, Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  for (int i = 0; i < 2 * per; ++i)
  {
    const Vector3d offset(0.5 * u(rng), 0.2 * u(rng), 0.1 * u(rng));
    const Vector3d p = (i < per ? Vector3d(12, 0, 0) : Vector3d(0, -15, 3)) + offset;
    x.row(i) = p.transpose();
    // The first cluster's nodes each propose a motion of their own (so that its first
    // moments count too), the second's all the same translation.
    Matrix3d L = Matrix3d::Identity();
    if (i < per)
    {
      L = R + 0.05 * Matrix3d::Random();
    }
    d.row(i) = i < per ? (R * p - p + 0.02 * Vector3d::Random()).transpose()
                       : Eigen::RowVector3d(0.3, -0.2, 0.5);
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        linear(i, 3 * r + c) = L(r, c);
      }
    }
  }
  InverseDistanceOptions o;
  o.LeafSize = per; // each cluster a leaf, the root their parent
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, o), "");
  ASSERT_EQ(f.Solve(d, linear), "");
  const MatrixX3d q = Queries(40, 8) / 3.0;
  double worstValue = 0.0, largest = 0.0;
  for (Eigen::Index i = 0; i < q.rows(); ++i)
  {
    const Vector3d p = q.row(i).transpose();
    Matrix3d J;
    const Vector3d y = Map(f, p, &J);
    const double h = 1e-5;
    for (int c = 0; c < 3; ++c)
    {
      const Vector3d e = h * Vector3d::Unit(c);
      const Vector3d fd = (Map(f, p + e) - Map(f, p - e)) / (2 * h);
      EXPECT_LT((J.col(c) - fd).norm(), 1e-8 * (1 + J.norm())) << i << " " << c;
    }
    const Vector3d exact = BruteForce(x, d, linear, p, f.GetLength(), f.GetInfluence());
    worstValue = std::max(worstValue, (y - p - exact).norm());
    largest = std::max(largest, exact.norm());
  }
  // And second-order accurate: the clusters' size over their distance is about 0.04.
  EXPECT_LT(worstValue, 1e-3 * largest) << worstValue << " of " << largest;
  EXPECT_GT(worstValue, 0.0); // (they were summed as clusters)
}

TEST(InverseDistance, EstimatedRotationsRecoverARigidMotion)
{
  const int inner = 2000;
  const auto [x, d, linear] = PitchedBody(inner, 1000, 60.0);
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, InverseDistanceOptions()), "");
  const MatrixXd estimated = f.EstimateRotations(d);
  ASSERT_EQ(estimated.rows(), x.rows());
  // The body's nodes: the pitch's rotation (their 12 neighbours are body nodes, which
  // move rigidly); the far field's: the identity (nothing near them moves).
  EXPECT_LT((estimated.topRows(inner) - linear.topRows(inner)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(estimated.bottomRows(1000), linear.bottomRows(1000));
  // So the morph from the displacements with them is the one from the rotation itself.
  ASSERT_EQ(f.Solve(d, estimated), "");
  InverseDistanceInterpolant g;
  ASSERT_EQ(g.SetNodes(x, InverseDistanceOptions()), "");
  ASSERT_EQ(g.Solve(d, linear), "");
  const MatrixX3d q = Queries(100, 6);
  for (Eigen::Index i = 0; i < q.rows(); ++i)
  {
    const Vector3d p = q.row(i).transpose();
    EXPECT_LT((Map(f, p) - Map(g, p)).norm(), 1e-9) << i;
  }
}

TEST(InverseDistance, OneNodeAndTinyLeavesAreSummedWithoutNaN)
{
  // One node: every point moves by its proposal, and a point on it too (a cluster of
  // radius 0 must still open for the point at its centre). Tiny leaves, with the exact sum
  // (t = 0): the brute-force sum.
  InverseDistanceInterpolant one;
  MatrixX3d x1(1, 3);
  x1 << 0.5, -1.0, 2.0;
  MatrixX3d d1(1, 3);
  d1 << 0.1, 0.2, -0.3;
  for (double t : { 0.0, 0.3 })
  {
    InverseDistanceOptions o;
    o.OpeningRatio = t;
    ASSERT_EQ(one.SetNodes(x1, o), "");
    ASSERT_EQ(one.Solve(d1), "");
    for (const Vector3d& p :
      { Vector3d(0.5, -1.0, 2.0), Vector3d(3, 1, -2), Vector3d(0.5, -1.0, 2.1) })
    {
      Matrix3d J;
      const Vector3d y = Map(one, p, &J);
      EXPECT_LT((y - p - d1.row(0).transpose()).norm(), 1e-15) << t;
      EXPECT_TRUE(J.allFinite()) << t;
    }
  }
  const int inner = 200;
  const auto [x, d, linear] = PitchedBody(inner, 100, 20.0);
  double L, E;
  LengthAndInfluence(x, d, inner, L, E);
  for (std::size_t leaf : { 1, 2 })
  {
    InverseDistanceOptions o;
    o.OpeningRatio = 0.0;
    o.LeafSize = leaf;
    InverseDistanceInterpolant f;
    ASSERT_EQ(f.SetNodes(x, o), "");
    ASSERT_EQ(f.Solve(d, linear), "");
    const MatrixX3d q = Queries(30, 3);
    for (Eigen::Index i = 0; i < q.rows(); ++i)
    {
      const Vector3d p = q.row(i).transpose();
      EXPECT_LT((Map(f, p) - p - BruteForce(x, d, linear, p, L, E)).norm(), 1e-12) << leaf;
    }
  }
}

TEST(InverseDistance, NoMotionIsTheIdentity)
{
  const MatrixX3d x = BodyAndFarField(100, 100);
  InverseDistanceInterpolant f;
  ASSERT_EQ(f.SetNodes(x, InverseDistanceOptions()), "");
  ASSERT_EQ(f.Solve(MatrixX3d::Zero(x.rows(), 3)), "");
  const Vector3d p(0.3, 0.2, -0.1);
  Matrix3d J;
  EXPECT_EQ(Map(f, p, &J), p);
  EXPECT_EQ(J, Matrix3d::Identity());
}

TEST(InverseDistance, BadInputIsRefusedWithAMessage)
{
  InverseDistanceInterpolant f;
  EXPECT_NE(
    f.SetNodes(MatrixX3d(0, 3), InverseDistanceOptions()).find("at least one"), std::string::npos);
  MatrixX3d x = BodyAndFarField(20, 20);
  MatrixX3d nan = x;
  nan(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(f.SetNodes(nan, InverseDistanceOptions()).find("non-finite"), std::string::npos);
  MatrixX3d twice = x;
  twice.row(7) = twice.row(2);
  EXPECT_NE(f.SetNodes(twice, InverseDistanceOptions()).find("nodes 2 and 7"), std::string::npos);
  InverseDistanceOptions bad;
  bad.OpeningRatio = 1.0;
  EXPECT_NE(f.SetNodes(x, bad).find("opening ratio"), std::string::npos);
  bad = InverseDistanceOptions();
  bad.NearExponent = 2.0; // below the far one
  EXPECT_NE(f.SetNodes(x, bad).find("exponent"), std::string::npos);
  ASSERT_EQ(f.SetNodes(x, InverseDistanceOptions()), "");
  EXPECT_NE(f.Solve(MatrixX3d::Zero(5, 3)).find("5 displacements for 40"), std::string::npos);
  MatrixX3d d = MatrixX3d::Zero(x.rows(), 3);
  d(4, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(f.Solve(d).find("not finite"), std::string::npos);
  EXPECT_NE(f.Solve(MatrixX3d::Zero(x.rows(), 3), MatrixXd::Zero(x.rows(), 4)).find("k x 9"),
    std::string::npos);
}
} // namespace
