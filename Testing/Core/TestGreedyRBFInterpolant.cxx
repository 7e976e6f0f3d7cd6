// Unit tests for deform::GreedyRBFInterpolant (Rendall & Allen 2009 greedy centre
// selection). The errors at the nodes are recomputed here from the interpolant's own map
// (not read from GetMaximumError), and the exact mode is compared with a direct
// RBFInterpolant fit of every node.
#include "GreedyRBFInterpolant.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

namespace
{
using deform::GreedyRBFInterpolant;
using deform::GreedyRBFOptions;
using deform::RBFInterpolant;
using deform::RBFOptions;
using Eigen::MatrixX3d;
using Eigen::Vector3d;

// A CFD-like constraint set: `inner` nodes on a unit sphere (the body) and `outer` nodes
// on a cube of half-size 5 (the far field). Rows: inner first.
MatrixX3d BodyAndFarField(int inner, int outer, unsigned seed = 3)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  MatrixX3d x(inner + outer, 3);
  for (int i = 0; i < inner; ++i)
  {
    Vector3d v(g(rng), g(rng), g(rng));
    x.row(i) = v.normalized().transpose();
  }
  for (int i = 0; i < outer; ++i)
  {
    Vector3d v(u(rng), u(rng), u(rng));
    v[i % 3] = (i / 3) % 2 ? 5.0 : -5.0;
    x.row(inner + i) = v.transpose();
  }
  return x;
}

// The body pitched by `degrees` about z through the origin; the far field fixed.
MatrixX3d Pitch(const MatrixX3d& x, int inner, double degrees)
{
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd(degrees * M_PI / 180.0, Vector3d::UnitZ()).toRotationMatrix();
  MatrixX3d d = MatrixX3d::Zero(x.rows(), 3);
  for (int i = 0; i < inner; ++i)
  {
    d.row(i) = (R * x.row(i).transpose() - x.row(i).transpose()).transpose();
  }
  return d;
}

// |d(x_i) - D_i| at every node, from the interpolant's map.
Eigen::VectorXd Errors(const GreedyRBFInterpolant& f, const MatrixX3d& x, const MatrixX3d& d)
{
  Eigen::VectorXd e(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    const double in[3] = { x(i, 0), x(i, 1), x(i, 2) };
    double out[3];
    f.MapPoints(1, in, out, nullptr);
    e[i] = (Vector3d(out[0] - in[0], out[1] - in[1], out[2] - in[2]) - d.row(i).transpose()).norm();
  }
  return e;
}

TEST(GreedyRBF, MeetsTheToleranceAtEveryNodeWithFewerCentres)
{
  const MatrixX3d x = BodyAndFarField(2000, 1000);
  const MatrixX3d d = Pitch(x, 2000, 10.0);
  GreedyRBFOptions o;
  o.Tolerance = 1e-5;
  GreedyRBFInterpolant f;
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(f.Solve(d), "");
  const Eigen::VectorXd e = Errors(f, x, d);
  EXPECT_LE(e.maxCoeff(), 1e-5);
  EXPECT_NEAR(f.GetMaximumError(), e.maxCoeff(), 1e-12);
  EXPECT_TRUE(f.ReachedTolerance());
  EXPECT_LT(f.GetSelected().size(), 3000u);
  EXPECT_GT(f.GetSelected().size(), 64u); // a rotation of the body alone is not affine
  // A tighter tolerance needs more centres and meets it too.
  o.Tolerance = 1e-7;
  GreedyRBFInterpolant tight;
  ASSERT_EQ(tight.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(tight.Solve(d), "");
  EXPECT_LE(Errors(tight, x, d).maxCoeff(), 1e-7);
  EXPECT_GT(tight.GetSelected().size(), f.GetSelected().size());
}

TEST(GreedyRBF, AnAffineMapNeedsOnlyTheFirstCentresAndIsReproducedEverywhere)
{
  const MatrixX3d x = BodyAndFarField(500, 500);
  Eigen::Matrix3d A;
  A << 0.9, 0.1, 0.0, -0.2, 1.1, 0.05, 0.0, 0.3, 1.0;
  const Vector3d t(0.5, -1.0, 2.0);
  MatrixX3d d(x.rows(), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    d.row(i) = (A * x.row(i).transpose() + t - x.row(i).transpose()).transpose();
  }
  GreedyRBFOptions o;
  o.Tolerance = 1e-9;
  GreedyRBFInterpolant f;
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(f.Solve(d), "");
  EXPECT_EQ(f.GetSelected().size(), o.InitialCentres);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int i = 0; i < 100; ++i)
  {
    const Vector3d q(u(rng), u(rng), u(rng));
    double out[3];
    f.MapPoints(1, q.data(), out, nullptr);
    EXPECT_LT((Vector3d(out[0], out[1], out[2]) - (A * q + t)).norm(), 1e-9);
  }
}

TEST(GreedyRBF, WithoutGreedyItIsTheDenseFitOfEveryNode)
{
  const MatrixX3d x = BodyAndFarField(300, 200);
  const MatrixX3d d = Pitch(x, 300, 20.0);
  GreedyRBFOptions o;
  o.Greedy = false;
  GreedyRBFInterpolant f;
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(f.Solve(d), "");
  EXPECT_EQ(f.GetSelected().size(), 500u);
  EXPECT_LT(Errors(f, x, d).maxCoeff(), 1e-10);
  RBFInterpolant dense;
  ASSERT_EQ(dense.Fit(x, RBFOptions()), "");
  ASSERT_EQ(dense.Solve(d), "");
  EXPECT_LT((dense.GetWeights() - f.GetInterpolant().GetWeights()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(GreedyRBF, WithoutGreedyAndFewerCentresItFitsAFarthestPointSample)
{
  const MatrixX3d x = BodyAndFarField(300, 200);
  const MatrixX3d d = Pitch(x, 300, 20.0);
  GreedyRBFOptions o;
  o.Greedy = false;
  o.MaximumCentres = 100;
  GreedyRBFInterpolant f;
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(f.Solve(d), "");
  EXPECT_EQ(f.GetSelected(), deform::FarthestPointSample(x, 100));
  const Eigen::VectorXd e = Errors(f, x, d);
  EXPECT_NEAR(f.GetMaximumError(), e.maxCoeff(), 1e-12);
  EXPECT_GT(e.maxCoeff(), 1e-6); // the others are not interpolated, and the error says so
  for (Eigen::Index i : f.GetSelected())
  {
    EXPECT_LT(e[i], 1e-10);
  }
}

TEST(GreedyRBF, ANewSolveStartsFromTheLastSelection)
{
  const MatrixX3d x = BodyAndFarField(1500, 500);
  GreedyRBFOptions o;
  o.Tolerance = 1e-5;
  GreedyRBFInterpolant f;
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(f.Solve(Pitch(x, 1500, 10.0)), "");
  const auto first = f.GetSelected();
  const MatrixX3d d = Pitch(x, 1500, 12.0);
  ASSERT_EQ(f.Solve(d), "");
  ASSERT_GE(f.GetSelected().size(), first.size());
  EXPECT_TRUE(std::equal(first.begin(), first.end(), f.GetSelected().begin()));
  EXPECT_LE(Errors(f, x, d).maxCoeff(), 1e-5);
}

TEST(GreedyRBF, StopsAtTheMaximumAndSaysSo)
{
  const MatrixX3d x = BodyAndFarField(1000, 500);
  const MatrixX3d d = Pitch(x, 1000, 10.0);
  GreedyRBFOptions o;
  o.Tolerance = 0.0;
  o.MaximumCentres = 200;
  GreedyRBFInterpolant f;
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(f.Solve(d), "");
  EXPECT_EQ(f.GetSelected().size(), 200u);
  EXPECT_FALSE(f.ReachedTolerance());
  EXPECT_NEAR(f.GetMaximumError(), Errors(f, x, d).maxCoeff(), 1e-12);
  EXPECT_GT(f.GetMaximumError(), 0.0);
}

TEST(GreedyRBF, ParallelErrorsEqualSerialOnes)
{
  const MatrixX3d x = BodyAndFarField(800, 400);
  const MatrixX3d d = Pitch(x, 800, 10.0);
  GreedyRBFOptions o;
  o.Tolerance = 1e-5;
  int calls = 0;
  o.ParallelFor = [&calls](std::size_t n, const std::function<void(std::size_t, std::size_t)>& body)
  {
    ++calls;
    body(n / 2, n); // out of order
    body(0, n / 2);
  };
  GreedyRBFInterpolant parallel, serial;
  ASSERT_EQ(parallel.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(parallel.Solve(d), "");
  o.ParallelFor = nullptr;
  ASSERT_EQ(serial.SetNodes(x, RBFOptions(), o), "");
  ASSERT_EQ(serial.Solve(d), "");
  EXPECT_GT(calls, 0);
  EXPECT_EQ(parallel.GetSelected(), serial.GetSelected());
  EXPECT_EQ(parallel.GetMaximumError(), serial.GetMaximumError());
}

TEST(GreedyRBF, BadInputGetsAMessage)
{
  GreedyRBFInterpolant f;
  const MatrixX3d x = BodyAndFarField(100, 100);
  EXPECT_NE(f.Solve(MatrixX3d::Zero(200, 3)), ""); // no nodes
  EXPECT_NE(f.SetNodes(x.topRows(3), RBFOptions(), {}).find("3 centres"), std::string::npos);
  MatrixX3d dup = x;
  dup.row(7) = dup.row(3);
  EXPECT_NE(f.SetNodes(dup, RBFOptions(), {}).find("coincide"), std::string::npos);
  GreedyRBFOptions bad;
  bad.Tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(f.SetNodes(x, RBFOptions(), bad), "");
  ASSERT_EQ(f.SetNodes(x, RBFOptions(), {}), "");
  EXPECT_NE(f.Solve(MatrixX3d::Zero(199, 3)).find("199 displacements"), std::string::npos);
  MatrixX3d nan = MatrixX3d::Zero(200, 3);
  nan(5, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(f.Solve(nan).find("non-finite"), std::string::npos);
}
} // namespace
