// The sparse Cholesky wrapper, CHOLMOD's (where the build has it) and Eigen's, against dense
// factorisations of the same matrices: solves, refactoring on the analysed pattern with
// entries zeroed, failures on indefinite matrices and concurrent solves.
#include "SparseCholesky.h"
#include "TetrahedralFEM.h"

#include "KuhnGrid.h"

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace
{
using SpMat = Eigen::SparseMatrix<double>;

// The biharmonic energy K M^-1 K of a jittered grid of Kuhn tetrahedra plus a small shift
// (definite without boundary conditions): the kind of matrix the skinning weights factor.
SpMat Biharmonic(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  deform_test::Grid grid = deform_test::MakeGrid(n, n, n);
  for (Eigen::Index i = 0; i < grid.Nodes.rows(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      grid.Nodes(i, c) += jitter(rng);
    }
  }
  const Eigen::MatrixX3d& nodes = grid.Nodes;
  const Eigen::MatrixX4i& tets = grid.Tets;
  const SpMat k = deform::StiffnessMatrix(nodes, tets);
  const Eigen::VectorXd inverseMass = deform::LumpedMass(nodes, tets).cwiseInverse();
  SpMat a = k * inverseMass.asDiagonal() * k;
  for (int i = 0; i < a.rows(); ++i)
  {
    a.coeffRef(i, i) += 1e-3;
  }
  a.makeCompressed();
  return a;
}

SpMat Lower(const SpMat& a)
{
  SpMat l = a.triangularView<Eigen::Lower>();
  l.makeCompressed();
  return l;
}

// true: CHOLMOD where the build has it; false: Eigen's simplicial factor.
class SparseCholeskyBackends : public ::testing::TestWithParam<bool>
{
};

double RelativeError(const Eigen::MatrixXd& x, const Eigen::MatrixXd& reference)
{
  return (x - reference).norm() / reference.norm();
}

TEST_P(SparseCholeskyBackends, SolvesLikeADenseCholesky)
{
  const SpMat a = Biharmonic(6, 1);
  const Eigen::MatrixXd dense(a);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(a.rows(), 3);
  deform::SparseCholesky solver(GetParam());
  EXPECT_STREQ(solver.BackendInUse(),
    GetParam() && deform::SparseCholesky::HasCholmod() ? "CHOLMOD" : "Eigen SimplicialLDLT");
  ASSERT_TRUE(solver.Compute(Lower(a))) << solver.BackendInUse();
  const Eigen::MatrixXd x = solver.Solve(b);
  const Eigen::MatrixXd reference = dense.llt().solve(b);
  ASSERT_EQ(x.rows(), a.rows());
  EXPECT_LT(RelativeError(x, reference), 1e-8) << solver.BackendInUse();
  // One column through the vector overload.
  const Eigen::VectorXd x0 = solver.Solve(Eigen::VectorXd(b.col(0)));
  EXPECT_LT(RelativeError(x0, reference.col(0)), 1e-8);
}

TEST_P(SparseCholeskyBackends, RefactorsOnTheAnalysedPatternWithEntriesRemoved)
{
  // Rows and columns of a set of nodes replaced by the identity (zeros kept in the
  // pattern), as a bounded problem fixes variables: the new factor solves the new matrix.
  const SpMat a = Biharmonic(5, 2);
  deform::SparseCholesky solver(GetParam());
  solver.Analyze(Lower(a));
  ASSERT_TRUE(solver.Factorize(Lower(a)));
  SpMat modified = Lower(a);
  std::vector<char> fixed(a.rows(), 0);
  for (int i = 0; i < a.rows(); i += 3)
  {
    fixed[i] = 1;
  }
  for (int c = 0; c < modified.outerSize(); ++c)
  {
    for (SpMat::InnerIterator it(modified, c); it; ++it)
    {
      if (fixed[c] || fixed[it.row()])
      {
        it.valueRef() = it.row() == c ? 1.0 : 0.0;
      }
    }
  }
  ASSERT_EQ(modified.nonZeros(), Lower(a).nonZeros());
  ASSERT_TRUE(solver.Factorize(modified));
  const Eigen::MatrixXd dense = Eigen::MatrixXd(modified).selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(a.rows());
  const Eigen::VectorXd x = solver.Solve(b);
  EXPECT_LT(RelativeError(x, dense.llt().solve(b)), 1e-8);
  for (int i = 0; i < a.rows(); ++i)
  {
    if (fixed[i])
    {
      EXPECT_NEAR(x[i], b[i], 1e-9 * b.cwiseAbs().maxCoeff()); // identity rows
    }
  }
}

TEST_P(SparseCholeskyBackends, RejectsIndefiniteMatricesAndSolvesWithoutAFactor)
{
  SpMat a = Biharmonic(3, 3);
  for (int i = 0; i < a.rows(); ++i)
  {
    a.coeffRef(i, i) -= 1.0; // shifts the spectrum below zero
  }
  a.makeCompressed();
  deform::SparseCholesky solver(GetParam());
  EXPECT_FALSE(solver.Compute(Lower(a)));
  EXPECT_THROW(solver.Solve(Eigen::VectorXd(Eigen::VectorXd::Ones(a.rows()))), std::logic_error);
  deform::SparseCholesky fresh(GetParam());
  EXPECT_THROW(fresh.Solve(Eigen::VectorXd(Eigen::VectorXd::Ones(3))), std::logic_error);
}

TEST_P(SparseCholeskyBackends, ConcurrentSolvesShareTheFactor)
{
  const SpMat a = Biharmonic(6, 4);
  deform::SparseCholesky solver(GetParam());
  ASSERT_TRUE(solver.Compute(Lower(a)));
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(a.rows(), 8);
  const Eigen::MatrixXd reference = solver.Solve(b);
  Eigen::MatrixXd x(b.rows(), b.cols());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
  {
    threads.emplace_back(
      [&, t]
      {
        for (int j = t; j < b.cols(); j += 4)
        {
          x.col(j) = solver.Solve(Eigen::VectorXd(b.col(j)));
        }
      });
  }
  for (auto& th : threads)
  {
    th.join();
  }
  EXPECT_LT(RelativeError(x, reference), 1e-12);
}
TEST(SparseCholesky, BothBackendsAgreeOnALargeSystem)
{
  // 3,375 nodes: large enough for CHOLMOD's supernodal path (where the build has it),
  // checked against Eigen's simplicial factor and the residual.
  const SpMat a = Biharmonic(14, 5);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(a.rows(), 4);
  deform::SparseCholesky cholmod(true), eigen(false);
  ASSERT_TRUE(cholmod.Compute(Lower(a)));
  ASSERT_TRUE(eigen.Compute(Lower(a)));
  const Eigen::MatrixXd x = cholmod.Solve(b);
  EXPECT_LT(RelativeError(x, eigen.Solve(b)), 1e-8);
  EXPECT_LT((a * x - b).norm() / b.norm(), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Factor, SparseCholeskyBackends, ::testing::Bool(),
  [](const ::testing::TestParamInfo<bool>& info)
  { return std::string(info.param ? "Cholmod" : "Eigen"); });
} // namespace
