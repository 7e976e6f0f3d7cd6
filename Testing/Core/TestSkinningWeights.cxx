// P1 operators and skinning-weight solvers on tetrahedra, checked against analytic values,
// an independent (cotangent-formula) assembly, dense solves, symmetry and KKT conditions.
#include "SkinningWeights.h"
#include "TetrahedralFEM.h"

#include "KuhnGrid.h"

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace
{
using deform::SkinningWeightMethod;

using deform_test::Grid;
using deform_test::MakeGrid;

// The stiffness matrix from the cotangent formula, K_ab = -(1/6) sum l_cd cot(theta_cd)
// over the tetrahedra with edge ab (cd: the opposite edge, theta_cd: the dihedral angle at
// it), K_aa = -sum_b K_ab. Independent of deform::StiffnessMatrix's gradient form.
Eigen::MatrixXd CotangentStiffness(const Eigen::MatrixX3d& x, const Eigen::MatrixX4i& tets)
{
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(x.rows(), x.rows());
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
  {
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
      {
        int cd[2], n = 0;
        for (int c = 0; c < 4; ++c)
          if (c != a && c != b)
            cd[n++] = c;
        const Eigen::Vector3d pc = x.row(tets(t, cd[0])).transpose();
        const Eigen::Vector3d pd = x.row(tets(t, cd[1])).transpose();
        const Eigen::Vector3d pa = x.row(tets(t, a)).transpose();
        const Eigen::Vector3d pb = x.row(tets(t, b)).transpose();
        const Eigen::Vector3d e = (pd - pc).normalized();
        // Components of (a - c) and (b - c) normal to the edge cd: their angle is theta_cd.
        Eigen::Vector3d u = pa - pc, v = pb - pc;
        u -= u.dot(e) * e;
        v -= v.dot(e) * e;
        const double cosine = u.dot(v), sine = u.cross(v).norm();
        const double w = -(pd - pc).norm() * cosine / sine / 6.0;
        k(tets(t, a), tets(t, b)) += w;
        k(tets(t, b), tets(t, a)) += w;
        k(tets(t, a), tets(t, a)) -= w;
        k(tets(t, b), tets(t, b)) -= w;
      }
  }
  return k;
}

TEST(TetrahedralFEM, RegularTetrahedronHasTheAnalyticStiffness)
{
  // Regular tetrahedron of edge a: K_aa = a / (4 sqrt 2), K_ab = -a / (12 sqrt 2)
  // (V = a^3 / (6 sqrt 2), |grad l| = 1 / h with h^2 = 2 a^2 / 3, face normals at
  // cos = -1/3), volume a^3 / (6 sqrt 2).
  const double a = 1.7;
  const Eigen::Vector3d p[4] = { Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, -1, -1),
    Eigen::Vector3d(-1, 1, -1), Eigen::Vector3d(-1, -1, 1) };
  const double scale = a / (2.0 * std::sqrt(2.0)); // those points have edge 2 sqrt 2
  Eigen::Matrix4d local;
  Eigen::Matrix3d inverse;
  const double volume = deform::TetrahedronStiffness(
    scale * p[0], scale * p[1], scale * p[2], scale * p[3], local, &inverse);
  EXPECT_NEAR(std::abs(volume), a * a * a / (6.0 * std::sqrt(2.0)), 1e-14);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(
        local(i, j), i == j ? a / (4 * std::sqrt(2.0)) : -a / (12 * std::sqrt(2.0)), 1e-14);
  // The inverse Jacobian gives barycentric coordinates: corner 2 maps to (0, 1, 0).
  const Eigen::Vector3d l = inverse * (scale * p[2] - scale * p[0]);
  EXPECT_NEAR((l - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-14);
  // A flat tetrahedron contributes nothing.
  EXPECT_EQ(deform::TetrahedronStiffness(p[0], p[1], p[2], 0.5 * (p[0] + p[1]), local), 0.0);
  EXPECT_EQ(local.norm(), 0.0);
}

TEST(TetrahedralFEM, StiffnessMatchesTheCotangentFormulaAndMassSumsToTheVolume)
{
  Grid g = MakeGrid(3, 2, 2, 0.5);
  // Perturb the nodes, so that the mesh is not regular.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  for (Eigen::Index i = 0; i < g.Nodes.rows(); ++i)
    for (int d = 0; d < 3; ++d)
      g.Nodes(i, d) += jitter(rng);
  const Eigen::MatrixXd k(deform::StiffnessMatrix(g.Nodes, g.Tets));
  const Eigen::MatrixXd cot = CotangentStiffness(g.Nodes, g.Tets);
  EXPECT_LT((k - cot).cwiseAbs().maxCoeff(), 1e-12 * cot.cwiseAbs().maxCoeff());
  EXPECT_LT((k - k.transpose()).norm(), 1e-14);
  // Constants are in the null space; w^T K w = integral |grad w|^2 = |g|^2 V for w = g.x.
  EXPECT_LT((k * Eigen::VectorXd::Ones(k.rows())).cwiseAbs().maxCoeff(), 1e-12);
  double volume = 0.0;
  for (Eigen::Index t = 0; t < g.Tets.rows(); ++t)
  {
    Eigen::Matrix4d local;
    volume += std::abs(deform::TetrahedronStiffness(g.Nodes.row(g.Tets(t, 0)).transpose(),
      g.Nodes.row(g.Tets(t, 1)).transpose(), g.Nodes.row(g.Tets(t, 2)).transpose(),
      g.Nodes.row(g.Tets(t, 3)).transpose(), local));
  }
  const Eigen::Vector3d grad(0.3, -1.2, 0.7);
  const Eigen::VectorXd w = g.Nodes * grad;
  EXPECT_NEAR(w.dot(k * w), grad.squaredNorm() * volume, 1e-11);
  // Mass: both variants integrate 1 to the volume; the consistent one's row sums are the
  // lumped one; 1^T M_consistent w = integral of a linear w (its mean times the volume).
  const Eigen::MatrixXd lumped(deform::MassMatrix(g.Nodes, g.Tets, true));
  const Eigen::MatrixXd consistent(deform::MassMatrix(g.Nodes, g.Tets, false));
  EXPECT_NEAR(lumped.sum(), volume, 1e-12);
  EXPECT_NEAR(consistent.sum(), volume, 1e-12);
  EXPECT_LT((consistent.rowwise().sum() - lumped.diagonal()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((deform::LumpedMass(g.Nodes, g.Tets) - lumped.diagonal()).cwiseAbs().maxCoeff(), 1e-15);
  // integral x^2 over the mesh with the consistent mass is exact for P1 x: compare with
  // per-tetrahedron quadrature (V/20 (sum x_i^2 + (sum x_i)^2)).
  const Eigen::VectorXd xs = g.Nodes.col(0);
  double exact = 0.0;
  for (Eigen::Index t = 0; t < g.Tets.rows(); ++t)
  {
    Eigen::Matrix4d local;
    const double v = std::abs(deform::TetrahedronStiffness(g.Nodes.row(g.Tets(t, 0)).transpose(),
      g.Nodes.row(g.Tets(t, 1)).transpose(), g.Nodes.row(g.Tets(t, 2)).transpose(),
      g.Nodes.row(g.Tets(t, 3)).transpose(), local));
    double s = 0.0, s2 = 0.0;
    for (int c = 0; c < 4; ++c)
    {
      s += xs[g.Tets(t, c)];
      s2 += xs[g.Tets(t, c)] * xs[g.Tets(t, c)];
    }
    exact += v / 20.0 * (s2 + s * s);
  }
  EXPECT_NEAR(xs.dot(consistent * xs), exact, 1e-12);
}

// Handles = the barycentric coordinates of an enclosing tetrahedron, prescribed on the
// boundary: harmonic weights reproduce them (affine functions) exactly inside.
TEST(SkinningWeights, HarmonicWeightsReproduceAffineBoundaryData)
{
  const Grid g = MakeGrid(4, 4, 4, 0.25);
  Eigen::Matrix4d corners; // columns: homogeneous corners of a big tetrahedron
  corners << -3, 4, -3, -3, -3, -3, 4, -3, -3, -3, -3, 4, 1, 1, 1, 1;
  const Eigen::Matrix4d inverse = corners.inverse();
  auto bary = [&](const Eigen::Vector3d& x) { return (inverse * x.homogeneous()).eval(); };
  std::vector<int> constrained;
  std::vector<Eigen::Vector4d> rows;
  for (int k = 0; k <= 4; ++k)
    for (int j = 0; j <= 4; ++j)
      for (int i = 0; i <= 4; ++i)
        if (i == 0 || j == 0 || k == 0 || i == 4 || j == 4 || k == 4)
        {
          constrained.push_back(g.Id(i, j, k));
          rows.push_back(bary(g.Nodes.row(g.Id(i, j, k)).transpose()));
        }
  Eigen::MatrixXd values(rows.size(), 4);
  for (std::size_t r = 0; r < rows.size(); ++r)
    values.row(r) = rows[r].transpose();
  deform::SkinningWeightOptions options;
  options.Method = SkinningWeightMethod::Harmonic;
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  ASSERT_EQ(
    deform::SolveSkinningWeights(g.Nodes, g.Tets, constrained, values, options, w, report), "");
  double worst = 0.0;
  for (Eigen::Index n = 0; n < g.Nodes.rows(); ++n)
    worst = std::max(
      worst, (w.row(n).transpose() - bary(g.Nodes.row(n).transpose())).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(report.PartitionError, 1e-12);
  EXPECT_EQ(report.Factorizations, 1);
}

// Point handles on grid nodes.
struct PointHandles
{
  std::vector<int> Nodes;
  Eigen::MatrixXd Values;
};
PointHandles Points(const std::vector<int>& nodes)
{
  PointHandles h{ nodes, Eigen::MatrixXd::Identity(nodes.size(), nodes.size()) };
  return h;
}

TEST(SkinningWeights, BiharmonicMatchesADenseSolveOfTheLaplacianEnergy)
{
  const Grid g = MakeGrid(3, 3, 2, 0.3);
  const PointHandles h = Points({ g.Id(0, 0, 0), g.Id(3, 1, 2), g.Id(1, 3, 1) });
  deform::SkinningWeightOptions options;
  options.Method = SkinningWeightMethod::Biharmonic;
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  ASSERT_EQ(
    deform::SolveSkinningWeights(g.Nodes, g.Tets, h.Nodes, h.Values, options, w, report), "");
  // Dense: Q = K M^-1 K from the cotangent assembly; minimise w^T Q w with w fixed on h.
  const Eigen::MatrixXd k = CotangentStiffness(g.Nodes, g.Tets);
  const Eigen::VectorXd m = deform::LumpedMass(g.Nodes, g.Tets);
  const Eigen::MatrixXd q = k * m.cwiseInverse().asDiagonal() * k;
  std::vector<int> freeNodes;
  for (int n = 0; n < g.Nodes.rows(); ++n)
    if (std::find(h.Nodes.begin(), h.Nodes.end(), n) == h.Nodes.end())
      freeNodes.push_back(n);
  const int nf = static_cast<int>(freeNodes.size());
  Eigen::MatrixXd qff(nf, nf), qfb(nf, 3);
  for (int a = 0; a < nf; ++a)
  {
    for (int b = 0; b < nf; ++b)
      qff(a, b) = q(freeNodes[a], freeNodes[b]);
    for (int b = 0; b < 3; ++b)
      qfb(a, b) = q(freeNodes[a], h.Nodes[b]);
  }
  const Eigen::MatrixXd dense = qff.ldlt().solve(-qfb * h.Values);
  double worst = 0.0;
  for (int a = 0; a < nf; ++a)
    worst = std::max(worst, (w.row(freeNodes[a]) - dense.row(a)).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-9);
  for (int j = 0; j < 3; ++j)
    EXPECT_EQ(w.row(h.Nodes[j]), h.Values.row(j));
  // Unbounded: partition of unity holds by itself (constants are in Q's null space).
  EXPECT_LT(report.PartitionError, 1e-10);
}

TEST(SkinningWeights, BoundedBiharmonicIsBoundedInterpolatingAndSymmetric)
{
  const Grid g = MakeGrid(4, 4, 4, 0.25);
  // Two handles swapped by the x <-> y reflection (a symmetry of the mesh), and one on
  // the reflection's plane.
  const PointHandles h = Points({ g.Id(1, 3, 2), g.Id(3, 1, 2), g.Id(0, 0, 4) });
  deform::SkinningWeightOptions options;
  options.Threads = 2;
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  ASSERT_EQ(
    deform::SolveSkinningWeights(g.Nodes, g.Tets, h.Nodes, h.Values, options, w, report), "");
  EXPECT_TRUE(report.AllConverged());
  for (int j = 0; j < 3; ++j)
  {
    EXPECT_EQ(report.ViolatedBounds[j], 0);
    EXPECT_LT(report.Residual[j], 1e-6);
  }
  EXPECT_GE(w.minCoeff(), 0.0);
  EXPECT_LE(w.maxCoeff(), 1.0);
  EXPECT_LT((w.rowwise().sum() - Eigen::VectorXd::Ones(w.rows())).cwiseAbs().maxCoeff(), 1e-12);
  for (int j = 0; j < 3; ++j)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(w(h.Nodes[j], c), j == c ? 1.0 : 0.0, 1e-12);
  double asymmetry = 0.0;
  for (int k = 0; k <= 4; ++k)
    for (int j = 0; j <= 4; ++j)
      for (int i = 0; i <= 4; ++i)
      {
        const int a = g.Id(i, j, k), b = g.Id(j, i, k);
        asymmetry =
          std::max({ asymmetry, std::abs(w(a, 0) - w(b, 1)), std::abs(w(a, 2) - w(b, 2)) });
      }
  EXPECT_LT(asymmetry, 1e-6);
  // The unconstrained biharmonic weights of the same handles do leave [0, 1] (otherwise
  // this test would not exercise the bounds).
  options.Method = SkinningWeightMethod::Biharmonic;
  Eigen::MatrixXd u;
  ASSERT_EQ(
    deform::SolveSkinningWeights(g.Nodes, g.Tets, h.Nodes, h.Values, options, u, report), "");
  EXPECT_LT(u.minCoeff(), -1e-4);
}

// With one worker thread (VTK_SMP_MAX_THREADS=1 in a filter) the QP still reports progress
// from the calling thread while the worker solves, and a false return stops it there.
TEST(SkinningWeights, OneThreadStillReportsProgressDuringTheQPAndStops)
{
  const Grid g = MakeGrid(10, 10, 10, 0.1);
  const PointHandles h = Points({ g.Id(2, 8, 5), g.Id(8, 2, 5), g.Id(0, 0, 10) });
  deform::SkinningWeightOptions options;
  options.Threads = 1;
  // The QP starts at the report of 0.3; the calls after it and before 1.0 are the polls.
  bool inQP = false;
  int polls = 0;
  bool stopAtFirstPoll = false;
  options.Progress = [&](double f)
  {
    if (f >= 1.0)
    {
      return true;
    }
    if (inQP)
    {
      ++polls;
      return !stopAtFirstPoll;
    }
    inQP = f >= 0.3;
    return true;
  };
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  ASSERT_EQ(
    deform::SolveSkinningWeights(g.Nodes, g.Tets, h.Nodes, h.Values, options, w, report), "");
  EXPECT_GT(polls, 0) << "no progress while the one worker solved";
  EXPECT_TRUE(report.AllConverged());
  inQP = false;
  polls = 0;
  stopAtFirstPoll = true;
  EXPECT_EQ(deform::SolveSkinningWeights(g.Nodes, g.Tets, h.Nodes, h.Values, options, w, report),
    "aborted");
  EXPECT_EQ(polls, 1);
}

TEST(SkinningWeights, AFarHandleHasLittleInfluence)
{
  // A bar along x with handles at both ends and in the middle: beyond the middle handle the
  // first handle's bounded weight decays towards 0.
  const Grid g = MakeGrid(16, 2, 2, 0.125);
  const PointHandles h = Points({ g.Id(0, 1, 1), g.Id(8, 1, 1), g.Id(16, 1, 1) });
  deform::SkinningWeightOptions options;
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  ASSERT_EQ(
    deform::SolveSkinningWeights(g.Nodes, g.Tets, h.Nodes, h.Values, options, w, report), "");
  double nearMax = 0.0, farMax = 0.0;
  for (Eigen::Index n = 0; n < g.Nodes.rows(); ++n)
  {
    const double x = g.Nodes(n, 0);
    if (x <= 0.25)
      nearMax = std::max(nearMax, w(n, 0));
    if (x >= 1.5)
      farMax = std::max(farMax, w(n, 0));
  }
  EXPECT_GT(nearMax, 0.5);
  EXPECT_LT(farMax, 0.02);
  // and it decreases from slab to slab (means over the cross-sections)
  double previous = 2.0;
  for (int i = 0; i <= 16; i += 2)
  {
    double mean = 0.0;
    for (int k = 0; k <= 2; ++k)
      for (int j = 0; j <= 2; ++j)
        mean += w(g.Id(i, j, k), 0) / 9.0;
    EXPECT_LE(mean, previous + 1e-9) << "slab " << i;
    previous = mean;
  }
}

TEST(SkinningWeights, ActiveSetSatisfiesTheKKTConditions)
{
  // A = T^2 + 0.01 I (T: the 1D Laplacian), q random and large enough that both bounds
  // become active.
  const int n = 40;
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
  {
    t(i, i) = 2.0;
    if (i > 0)
      t(i, i - 1) = t(i - 1, i) = -1.0;
  }
  const Eigen::MatrixXd a = t * t + 0.01 * Eigen::MatrixXd::Identity(n, n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-0.3, 0.3);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i)
    q[i] = uni(rng);
  Eigen::VectorXd x = a.ldlt().solve(-q);
  ASSERT_TRUE(x.minCoeff() < 0.0 && x.maxCoeff() > 1.0);
  const Eigen::SparseMatrix<double> sparse = a.sparseView();
  deform::SkinningWeightOptions options;
  options.Tolerance = 1e-10;
  int iterations = 0, violated = 0;
  double residual = 0.0;
  bool converged = false;
  ASSERT_EQ(
    deform::SolveBoundedQuadratic(sparse, q, options, x, iterations, violated, residual, converged),
    "");
  EXPECT_TRUE(converged);
  EXPECT_GT(iterations, 0);
  EXPECT_EQ(violated, 0);
  // KKT: feasibility, stationarity on free variables, multiplier signs on active ones.
  const Eigen::VectorXd g = a * x + q;
  int lower = 0, upper = 0;
  for (int i = 0; i < n; ++i)
  {
    ASSERT_GE(x[i], -1e-10);
    ASSERT_LE(x[i], 1.0 + 1e-10);
    if (x[i] <= 1e-10)
    {
      EXPECT_GE(g[i], -1e-8) << i;
      ++lower;
    }
    else if (x[i] >= 1.0 - 1e-10)
    {
      EXPECT_LE(g[i], 1e-8) << i;
      ++upper;
    }
    else
    {
      EXPECT_LT(std::abs(g[i]), 1e-8) << i;
    }
  }
  EXPECT_GT(lower, 0);
  EXPECT_GT(upper, 0);
  // Independent check of optimality: projected gradient descent reaches no lower objective.
  Eigen::VectorXd y = Eigen::VectorXd::Constant(n, 0.5);
  const double step = 1.0 / 16.1;
  for (int it = 0; it < 200000; ++it)
    y = (y - step * (a * y + q)).cwiseMax(0.0).cwiseMin(1.0);
  auto f = [&](const Eigen::VectorXd& v) { return 0.5 * v.dot(a * v) + q.dot(v); };
  EXPECT_LE(f(x), f(y) + 1e-10);
  EXPECT_LT((x - y).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(SkinningWeights, KeepLargestWeightsRenormalisesAndReportsTheChange)
{
  Eigen::MatrixXd w(3, 4);
  w << 0.1, 0.4, 0.3, 0.2, 0.7, 0.1, 0.1, 0.1, 0.25, 0.25, 0.25, 0.25;
  const Eigen::MatrixXd before = w;
  const double change = deform::KeepLargestWeights(w, 2);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(w.row(i).sum(), 1.0, 1e-15);
    EXPECT_EQ((w.row(i).array() > 0.0).count(), 2);
  }
  EXPECT_NEAR(w(0, 1), 0.4 / 0.7, 1e-15);
  EXPECT_NEAR(w(0, 2), 0.3 / 0.7, 1e-15);
  EXPECT_NEAR(change, (w - before).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(deform::KeepLargestWeights(w, 0), 0.0);
}

TEST(SkinningWeights, ReportsUndeterminedPartsAndBadConstraints)
{
  // Two separate tetrahedra, a handle in the first only.
  Eigen::MatrixX3d nodes(8, 3);
  nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 0, 0, 6, 0, 0, 5, 1, 0, 5, 0, 1;
  Eigen::MatrixX4i tets(2, 4);
  tets << 0, 1, 2, 3, 4, 5, 6, 7;
  deform::SkinningWeightOptions options;
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  Eigen::MatrixXd values = Eigen::MatrixXd::Identity(2, 2);
  std::string error =
    deform::SolveSkinningWeights(nodes, tets, { 0, 1 }, values, options, w, report);
  EXPECT_NE(error.find("holds no handle"), std::string::npos) << error;
  error = deform::SolveSkinningWeights(nodes, tets, { 0, 0 }, values, options, w, report);
  EXPECT_NE(error.find("constrained twice"), std::string::npos) << error;
  error = deform::SolveSkinningWeights(nodes, tets, { 0, 9 }, values, options, w, report);
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
}
} // namespace
