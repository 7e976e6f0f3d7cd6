// deform::MeanValueCoordinates against VTK's own vtkMeanValueCoordinatesInterpolator, and
// the invariants of generalised barycentric coordinates, on a non-convex closed cage.
#include "DeformTestUtilities.h"
#include "MeanValueCage.h"

#include "vtkCellArray.h"
#include "vtkMeanValueCoordinatesInterpolator.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace
{
// A closed cube cage [-1, 1]^3 (8 vertices, 12 outward triangles) with one corner pushed in,
// so that it is not convex.
struct Cage
{
  vtkNew<vtkPolyData> Mesh;
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

void MakeDentedCube(Cage& cage)
{
  cage.Mesh->DeepCopy(deformtest::CubeCage());
  const vtkIdType n = cage.Mesh->GetNumberOfPoints();
  ASSERT_EQ(n, 8);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    cage.Mesh->GetPoint(i, p);
    if (p[0] > 0 && p[1] > 0 && p[2] > 0)
    {
      cage.Mesh->GetPoints()->SetPoint(i, 0.3, 0.3, 0.3); // the dent
    }
  }
  cage.V.resize(n, 3);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    cage.Mesh->GetPoint(i, p);
    cage.V.row(i) << p[0], p[1], p[2];
  }
  vtkCellArray* polys = cage.Mesh->GetPolys();
  ASSERT_EQ(polys->GetNumberOfCells(), 12);
  cage.F.resize(12, 3);
  vtkIdType npts;
  const vtkIdType* ids;
  int t = 0;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids); ++t)
  {
    ASSERT_EQ(npts, 3);
    cage.F.row(t) << static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2]);
  }
}

Eigen::VectorXd VTKWeights(Cage& cage, const Eigen::Vector3d& x)
{
  std::vector<double> w(cage.V.rows());
  vtkMeanValueCoordinatesInterpolator::ComputeInterpolationWeights(
    x.data(), cage.Mesh->GetPoints(), cage.Mesh->GetPolys(), w.data());
  return Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
}

std::vector<Eigen::Vector3d> QueryPoints()
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < 300; ++i)
  {
    x.emplace_back(u(rng), u(rng), u(rng));
  }
  return x;
}
} // namespace

TEST(MeanValueCoordinates, MatchVTKsInterpolatorInsideAndOutsideANonConvexCage)
{
  Cage cage;
  MakeDentedCube(cage);
  double worst = 0;
  for (const auto& x : QueryPoints())
  {
    Eigen::VectorXd w;
    deform::MeanValueCoordinates(cage.V, cage.F, x, w);
    ASSERT_EQ(w.size(), cage.V.rows());
    worst = std::max(worst, (w - VTKWeights(cage, x)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(MeanValueCoordinates, PartitionOfUnityAndLinearPrecision)
{
  Cage cage;
  MakeDentedCube(cage);
  bool sawNegative = false;
  for (const auto& x : QueryPoints())
  {
    Eigen::VectorXd w;
    deform::MeanValueCoordinates(cage.V, cage.F, x, w);
    EXPECT_NEAR(w.sum(), 1.0, 1e-12);
    const Eigen::Vector3d reproduced = cage.V.transpose() * w;
    EXPECT_LT((reproduced - x).norm(), 1e-9) << x.transpose(); // round-off near face planes
    sawNegative |= w.minCoeff() < 0;
  }
  EXPECT_TRUE(sawNegative) << "MVC go negative around a non-convex cage";
}

TEST(MeanValueCoordinates, LagrangePropertyOnFacesAndInTheirPlanes)
{
  Cage cage;
  MakeDentedCube(cage);
  for (Eigen::Index j = 0; j < cage.V.rows(); ++j)
  {
    Eigen::VectorXd w;
    deform::MeanValueCoordinates(cage.V, cage.F, cage.V.row(j).transpose(), w);
    ASSERT_EQ(w.size(), cage.V.rows());
    for (Eigen::Index k = 0; k < w.size(); ++k)
    {
      EXPECT_DOUBLE_EQ(w[k], j == k ? 1.0 : 0.0);
    }
  }
  // On a face: the triangle's barycentric coordinates, matching VTK.
  const Eigen::Vector3i f = cage.F.row(0);
  const Eigen::Vector3d x =
    0.2 * cage.V.row(f[0]) + 0.3 * cage.V.row(f[1]) + 0.5 * cage.V.row(f[2]);
  Eigen::VectorXd w;
  deform::MeanValueCoordinates(cage.V, cage.F, x, w);
  ASSERT_EQ(w.size(), cage.V.rows());
  EXPECT_NEAR(w[f[0]], 0.2, 1e-9);
  EXPECT_NEAR(w[f[1]], 0.3, 1e-9);
  EXPECT_NEAR(w[f[2]], 0.5, 1e-9);
  EXPECT_LT((w - VTKWeights(cage, x)).cwiseAbs().maxCoeff(), 1e-9);
  // In the plane x = -1 of a face, outside it: still reproduces x (the face is skipped).
  const Eigen::Vector3d outside(-1.0, -1.4, 0.2);
  deform::MeanValueCoordinates(cage.V, cage.F, outside, w);
  EXPECT_NEAR(w.sum(), 1.0, 1e-12);
  EXPECT_LT((cage.V.transpose() * w - outside).norm(), 1e-9);
}

// The gradients of forward-mode differentiation: the same weights as Coordinates, the
// central differences of VTK's independent weights (step 1e-5: truncation and round-off
// about 1e-9 where the weights are smooth, points closer than 0.01 to a face plane are
// skipped), and the derivative of the two invariants: sum_j grad w_j = 0 (partition of
// unity) and sum_j p_j grad w_j^T = I (linear precision).
TEST(MeanValueCoordinates, GradientsMatchDifferencesOfVTKsWeightsAndTheInvariants)
{
  Cage cage;
  MakeDentedCube(cage);
  const deform::MeanValueCage prepared(cage.V, cage.F);
  const double h = 1e-5;
  int compared = 0;
  double worst = 0, largest = 0;
  for (const auto& x : QueryPoints())
  {
    Eigen::VectorXd w, plain;
    Eigen::MatrixX3d g;
    prepared.CoordinatesAndGradients(x, w, g);
    prepared.Coordinates(x, plain);
    ASSERT_EQ(g.rows(), cage.V.rows());
    // (The scalar path's atan2 is vectorised, the dual one's is std::atan2.)
    EXPECT_LT((w - plain).cwiseAbs().maxCoeff(), 1e-11);
    // Near a face plane (outside the face) the terms cancel: round-off grows there.
    const bool nearPlane = (x.cwiseAbs().array() - 1.0).abs().minCoeff() < 0.01 ||
      std::abs((x - Eigen::Vector3d(0.3, 0.3, 0.3)).sum()) < 0.05;
    const double tolerance = nearPlane ? 1e-5 : 1e-9;
    EXPECT_LT(g.colwise().sum().norm(), tolerance * std::max(1.0, g.norm()));
    EXPECT_LT((cage.V.transpose() * g - Eigen::Matrix3d::Identity()).norm(),
      tolerance * std::max(1.0, g.norm()))
      << x.transpose();
    if (nearPlane)
    {
      continue; // the differences of VTK's weights too
    }
    Eigen::MatrixX3d fd(cage.V.rows(), 3);
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      fd.col(c) = (VTKWeights(cage, x + step) - VTKWeights(cage, x - step)) / (2 * h);
    }
    worst = std::max(worst, (g - fd).cwiseAbs().maxCoeff());
    largest = std::max(largest, g.cwiseAbs().maxCoeff());
    ++compared;
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(largest, 0.1) << "the gradients are not all zero";
  EXPECT_LT(worst, 1e-6);
}

// In a face's plane beside the face (x = -1 here, where the paper's evaluation skips the
// face), the dual numbers would miss that face's derivative: the gradients there are central
// differences (step 1e-5 of the cage's size, 3.5e-5), and match those of VTK's weights (step
// 1e-5): two truncation errors of order h^2 |w'''| / 6, measured 3e-6, bound by 2e-5.
TEST(MeanValueCoordinates, GradientsInAFacePlaneBesideTheFace)
{
  Cage cage;
  MakeDentedCube(cage);
  const deform::MeanValueCage prepared(cage.V, cage.F);
  const double h = 1e-5;
  for (const Eigen::Vector3d x :
    { Eigen::Vector3d(-1.0, -1.4, 0.2), Eigen::Vector3d(0.4, 1.0, 1.3) })
  {
    Eigen::VectorXd w;
    Eigen::MatrixX3d g, fd(cage.V.rows(), 3);
    prepared.CoordinatesAndGradients(x, w, g);
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      fd.col(c) = (VTKWeights(cage, x + step) - VTKWeights(cage, x - step)) / (2 * h);
    }
    EXPECT_LT((g - fd).cwiseAbs().maxCoeff(), 2e-5) << x.transpose();
    EXPECT_GT(fd.cwiseAbs().maxCoeff(), 0.01);
  }
}

// The batched evaluation (8 points per vectorised pass) against VTK's independent weights and
// the one-point evaluation: random points inside and outside, with the special cases mixed
// into the batches (on a vertex, on a face, in a face's plane beside it), and a count that
// is not a multiple of 8, so that the last batch is padded.
TEST(MeanValueCoordinates, BatchedMatchesOnePointAtATimeAndVTK)
{
  Cage cage;
  MakeDentedCube(cage);
  const deform::MeanValueCage prepared(cage.V, cage.F);
  std::vector<Eigen::Vector3d> x = QueryPoints();
  const Eigen::Vector3i f = cage.F.row(3);
  x.insert(x.begin() + 5, cage.V.row(2).transpose()); // on a vertex
  x.insert(x.begin() + 11,                            // on a face
    (0.2 * cage.V.row(f[0]) + 0.3 * cage.V.row(f[1]) + 0.5 * cage.V.row(f[2])).transpose());
  x.insert(x.begin() + 12, Eigen::Vector3d(-1.0, -1.4, 0.2)); // in a face's plane, beside it
  while ((x.size() + 1) % 8 != 6) // a padded last batch, with a vertex in it
  {
    x.erase(x.begin() + 20);
  }
  x.push_back(cage.V.row(7).transpose());
  ASSERT_EQ(x.size() % 8, 6u);
  std::vector<double> points;
  for (const auto& p : x)
  {
    points.insert(points.end(), { p[0], p[1], p[2] });
  }
  const Eigen::Index n = cage.V.rows();
  std::vector<double> batched(x.size() * n, -7.0);
  prepared.Coordinates(points.data(), x.size(), batched.data());
  double vsOne = 0, vsVTK = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const Eigen::Map<const Eigen::VectorXd> row(batched.data() + i * n, n);
    Eigen::VectorXd one;
    prepared.Coordinates(x[i], one);
    ASSERT_EQ(one.size(), n);
    ASSERT_TRUE(row.allFinite()) << i;
    EXPECT_NEAR(row.sum(), 1.0, 1e-12) << i;
    vsOne = std::max(vsOne, (row - one).cwiseAbs().maxCoeff());
    vsVTK = std::max(vsVTK, (row - VTKWeights(cage, x[i])).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(vsOne, 1e-10); // reciprocals shared differently: rounding, largest near face planes
  EXPECT_LT(vsVTK, 1e-9);
  const Eigen::Map<const Eigen::VectorXd> onVertex(batched.data() + 5 * n, n);
  EXPECT_EQ(onVertex[2], 1.0);
  EXPECT_EQ(onVertex.cwiseAbs().sum(), 1.0);
  const Eigen::Map<const Eigen::VectorXd> onFace(batched.data() + 11 * n, n);
  EXPECT_NEAR(onFace[f[1]], 0.3, 1e-9);
  const Eigen::Map<const Eigen::VectorXd> last(batched.data() + (x.size() - 1) * n, n);
  EXPECT_EQ(last[7], 1.0);
  EXPECT_EQ(last.cwiseAbs().sum(), 1.0);
}

// The batched gradients (forward mode by hand, 8 points per pass) against the one-point dual
// numbers and against central differences of VTK's independent weights, on the same mix of
// points; the special points (which take the one-point path, with its finite differences)
// included, and the invariants: the rows sum to zero and sum_j p_j grad w_j^T = I.
TEST(MeanValueCoordinates, BatchedGradientsMatchDualNumbersAndVTK)
{
  Cage cage;
  MakeDentedCube(cage);
  const deform::MeanValueCage prepared(cage.V, cage.F);
  std::vector<Eigen::Vector3d> x = QueryPoints();
  x.insert(x.begin() + 3, Eigen::Vector3d(-1.0, -1.4, 0.2)); // in a face's plane, beside it
  x.insert(x.begin() + 9, cage.V.row(4).transpose());        // on a vertex
  const Eigen::Vector3i f = cage.F.row(5);
  x.insert(x.begin() + 14, // on a face
    (0.3 * cage.V.row(f[0]) + 0.3 * cage.V.row(f[1]) + 0.4 * cage.V.row(f[2])).transpose());
  x.resize(x.size() - (x.size() % 8 == 0 ? 1 : 0));
  std::vector<double> points;
  for (const auto& p : x)
  {
    points.insert(points.end(), { p[0], p[1], p[2] });
  }
  const Eigen::Index n = cage.V.rows();
  std::vector<double> weights(x.size() * n, -7.0), gradients(x.size() * 3 * n, -7.0);
  prepared.CoordinatesAndGradients(points.data(), x.size(), weights.data(), gradients.data());
  const double h = 1e-5;
  double vsDual = 0, vsDualAway = 0, vsVTK = 0, largest = 0, invariants = 0;
  int compared = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const Eigen::Map<const Eigen::VectorXd> w(weights.data() + i * n, n);
    const Eigen::Map<const Eigen::MatrixX3d> g(gradients.data() + i * 3 * n, n, 3);
    Eigen::VectorXd w1;
    Eigen::MatrixX3d g1;
    prepared.CoordinatesAndGradients(x[i], w1, g1);
    ASSERT_TRUE(w.allFinite() && g.allFinite()) << i;
    EXPECT_LT((w - w1).cwiseAbs().maxCoeff(), 1e-10) << i;
    // Near a face plane both are ill-conditioned (d s/dx = -c dc/dx / s, s small): measured
    // 8e-8 at 1e-4 from the plane x = 1.
    const bool nearPlane =
      (x[i].cwiseAbs() - Eigen::Vector3d::Ones()).cwiseAbs().minCoeff() < 0.01 ||
      (x[i] - Eigen::Vector3d(0.3, 0.3, 0.3)).cwiseAbs().minCoeff() < 0.01;
    const double relative = (g - g1).cwiseAbs().maxCoeff() / (1.0 + g1.cwiseAbs().maxCoeff());
    vsDual = std::max(vsDual, relative);
    vsDualAway = std::max(vsDualAway, nearPlane ? 0.0 : relative);
    largest = std::max(largest, g.cwiseAbs().maxCoeff());
    invariants = std::max(invariants, g.colwise().sum().cwiseAbs().maxCoeff());
    invariants = std::max(
      invariants, (cage.V.transpose() * g - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
    // Central differences of VTK's weights, away from the face planes (as in the test above).
    if (nearPlane)
    {
      continue;
    }
    Eigen::MatrixX3d fd(n, 3);
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      fd.col(c) = (VTKWeights(cage, x[i] + step) - VTKWeights(cage, x[i] - step)) / (2 * h);
    }
    vsVTK = std::max(vsVTK, (g - fd).cwiseAbs().maxCoeff());
    ++compared;
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(largest, 0.1) << "the gradients are not all zero";
  EXPECT_LT(vsDualAway, 1e-9);
  EXPECT_LT(vsDual, 1e-6);
  EXPECT_LT(vsVTK, 1e-6);
  EXPECT_LT(invariants, 1e-6);
}
