// Unit tests for deform skinning (Skinning.h): LBS, DQS (Kavan et al. 2007) and the
// blended mode over sparse weights; bone motions; Kabsch and affine fits.
// References are independent: Eigen's own Quaternion/AngleAxis, closed-form maps, central
// finite differences of the map with the weights held fixed.
#include "Skinning.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace
{
using deform::AffineMap;
using deform::SkinningMethod;
using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::Vector3d;

Matrix3d RandomRotation(std::mt19937& rng)
{
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

AffineMap RandomRigid(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-2, 2);
  AffineMap m;
  m.A = RandomRotation(rng);
  m.t = Vector3d(u(rng), u(rng), u(rng));
  return m;
}

// Random partition-of-unity weights, `k` influences per point among `m` handles.
deform::SparseSkinningWeights RandomWeights(std::mt19937& rng, int n, int m, int k)
{
  deform::SparseSkinningWeights W;
  W.Clear(m);
  std::uniform_real_distribution<double> u(0.05, 1);
  std::vector<double> row(m);
  for (int i = 0; i < n; ++i)
  {
    std::fill(row.begin(), row.end(), 0.0);
    double sum = 0;
    for (int c = 0; c < k; ++c)
    {
      const int j = static_cast<int>(rng() % m);
      const double w = u(rng);
      row[j] += w;
      sum += w;
    }
    for (double& w : row)
    {
      w /= sum;
    }
    W.AppendDenseRow(row.data());
  }
  return W;
}

std::vector<double> RandomPoints(std::mt19937& rng, int n)
{
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> x(3 * n);
  for (double& v : x)
  {
    v = u(rng);
  }
  return x;
}

Vector3d At(const std::vector<double>& x, int i)
{
  return Vector3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
}

struct Skinned
{
  std::vector<double> X, J;
};

Skinned Skin(const std::vector<AffineMap>& maps, const deform::SparseSkinningWeights& W,
  SkinningMethod method, const std::vector<double>& x, const double* alpha = nullptr,
  double defaultAlpha = 0.5)
{
  deform::SkinningTransforms T;
  T.Set(maps);
  const auto n = W.NumberOfPoints();
  Skinned s;
  s.X.resize(3 * n);
  s.J.resize(9 * n);
  deform::SkinPoints(T, W, method, alpha, defaultAlpha, 0, n, x.data(), s.X.data(), s.J.data());
  return s;
}

const SkinningMethod Methods[] = { SkinningMethod::Linear, SkinningMethod::DualQuaternion };

TEST(Skinning, RestPoseIsIdentity)
{
  std::mt19937 rng(1);
  const int n = 200, m = 7;
  const auto W = RandomWeights(rng, n, m, 4);
  const auto x = RandomPoints(rng, n);
  const std::vector<AffineMap> maps(m); // identities
  for (SkinningMethod method :
    { SkinningMethod::Linear, SkinningMethod::DualQuaternion, SkinningMethod::Blended })
  {
    const Skinned s = Skin(maps, W, method, x);
    for (int i = 0; i < n; ++i)
    {
      EXPECT_LT((At(s.X, i) - At(x, i)).norm(), 1e-14);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(s.J.data() + 9 * i);
      EXPECT_LT((J - Matrix3d::Identity()).norm(), 1e-14);
    }
  }
}

TEST(Skinning, OneRigidMotionOfAllHandlesMovesRigidly)
{
  std::mt19937 rng(2);
  const int n = 300, m = 6;
  const auto W = RandomWeights(rng, n, m, 4);
  const auto x = RandomPoints(rng, n);
  const AffineMap g = RandomRigid(rng);
  const std::vector<AffineMap> maps(m, g);
  for (SkinningMethod method : Methods)
  {
    const Skinned s = Skin(maps, W, method, x);
    for (int i = 0; i < n; ++i)
    {
      EXPECT_LT((At(s.X, i) - g(At(x, i))).norm(), 1e-12) << "method " << static_cast<int>(method);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(s.J.data() + 9 * i);
      EXPECT_LT((J - g.A).norm(), 1e-12);
    }
  }
}

TEST(Skinning, DualQuaternionEqualsLinearForTranslations)
{
  std::mt19937 rng(3);
  const int n = 300, m = 9;
  const auto W = RandomWeights(rng, n, m, 5);
  const auto x = RandomPoints(rng, n);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<AffineMap> maps(m);
  for (auto& map : maps)
  {
    map.t = Vector3d(u(rng), u(rng), u(rng));
  }
  const Skinned lbs = Skin(maps, W, SkinningMethod::Linear, x);
  const Skinned dqs = Skin(maps, W, SkinningMethod::DualQuaternion, x);
  for (int i = 0; i < 3 * n; ++i)
  {
    EXPECT_NEAR(lbs.X[i], dqs.X[i], 1e-12);
  }
  // ... and with rotations they differ (the test can fail).
  maps[0].A = deform::AxisAngleRotation(Vector3d(0, 0, 1), 1.5);
  const Skinned lbs2 = Skin(maps, W, SkinningMethod::Linear, x);
  const Skinned dqs2 = Skin(maps, W, SkinningMethod::DualQuaternion, x);
  double worst = 0;
  for (int i = 0; i < 3 * n; ++i)
  {
    worst = std::max(worst, std::abs(lbs2.X[i] - dqs2.X[i]));
  }
  EXPECT_GT(worst, 1e-3);
}

TEST(Skinning, DualQuaternionTwoHandlesBlendsOnTheCircle)
{
  // Two rotations about the same axis through the origin: DQS with weights (1 - s, s) is
  // the rotation of the normalised quaternion blend (DLB, eq. 5 of the paper, computed
  // here with Eigen's quaternions): a rotation, so radii are kept; LBS shrinks.
  const double a0 = 0.2, a1 = 2.4;
  std::vector<AffineMap> maps(2);
  maps[0].A = deform::AxisAngleRotation(Vector3d(0, 0, 1), a0);
  maps[1].A = deform::AxisAngleRotation(Vector3d(0, 0, 1), a1);
  deform::SparseSkinningWeights W;
  W.Clear(2);
  const double s = 0.3;
  const double row[2] = { 1 - s, s };
  W.AppendDenseRow(row);
  const std::vector<double> x = { 1, 0, 0.5 };
  const Skinned dqs = Skin(maps, W, SkinningMethod::DualQuaternion, x);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(a0, Vector3d::UnitZ()));
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(a1, Vector3d::UnitZ()));
  Eigen::Quaterniond b(Eigen::Vector4d((1 - s) * q0.coeffs() + s * q1.coeffs()));
  b.normalize();
  const Vector3d expected = b * At(x, 0);
  EXPECT_LT((At(dqs.X, 0) - expected).norm(), 1e-12);
  EXPECT_NEAR(std::hypot(dqs.X[0], dqs.X[1]), 1.0, 1e-12);
  EXPECT_NEAR(dqs.X[2], 0.5, 1e-12);
  const Skinned lbs = Skin(maps, W, SkinningMethod::Linear, x);
  EXPECT_LT(std::hypot(lbs.X[0], lbs.X[1]), 0.95); // candy-wrapper shrinkage
}

TEST(Skinning, AntipodalityFix)
{
  // A handle rotated by 350 degrees and one by -10 degrees are the same rotation with
  // antipodal quaternions: the blend must not care.
  std::mt19937 rng(4);
  const int n = 100;
  const auto W = RandomWeights(rng, n, 2, 2);
  const auto x = RandomPoints(rng, n);
  const Vector3d axis = Vector3d(1, 2, 3).normalized();
  std::vector<AffineMap> a(2), b(2);
  a[1].A = deform::AxisAngleRotation(axis, 350.0 * M_PI / 180);
  b[1].A = deform::AxisAngleRotation(axis, -10.0 * M_PI / 180);
  a[1].t = b[1].t = Vector3d(0.1, 0.2, -0.3);
  deform::SkinningTransforms ta, tb;
  ta.Set(a);
  tb.Set(b);
  // Set() stores quaternions with w >= 0, which would hide the case: store handle 1 of
  // `a` as -q (the same rigid motion), so that the two sets really are antipodal.
  ta.Dual[8 + 0] *= -1;
  for (int c = 1; c < 8; ++c)
  {
    ta.Dual[8 + c] *= -1;
  }
  const double dot = ta.Dual[8] * tb.Dual[8] + ta.Dual[9] * tb.Dual[9] + ta.Dual[10] * tb.Dual[10] +
    ta.Dual[11] * tb.Dual[11];
  ASSERT_LT(dot, 0);
  std::vector<double> outA(3 * n), outB(3 * n);
  deform::SkinPoints(
    ta, W, SkinningMethod::DualQuaternion, nullptr, 0, 0, n, x.data(), outA.data(), nullptr);
  deform::SkinPoints(
    tb, W, SkinningMethod::DualQuaternion, nullptr, 0, 0, n, x.data(), outB.data(), nullptr);
  for (int i = 0; i < 3 * n; ++i)
  {
    EXPECT_NEAR(outA[i], outB[i], 1e-12);
  }
  // And the result is the short way round: weights (1/2, 1/2) give -5 degrees.
  deform::SparseSkinningWeights half;
  half.Clear(2);
  const double row[2] = { 0.5, 0.5 };
  half.AppendDenseRow(row);
  std::vector<AffineMap> r(2);
  r[1].A = deform::AxisAngleRotation(axis, 350.0 * M_PI / 180);
  const std::vector<double> p = { 0.3, -0.7, 0.2 };
  const Skinned s = Skin(r, half, SkinningMethod::DualQuaternion, p);
  EXPECT_LT(
    (At(s.X, 0) - deform::AxisAngleRotation(axis, -5.0 * M_PI / 180) * At(p, 0)).norm(), 1e-12);
}

TEST(Skinning, BlendedAtZeroAndOneIsLinearAndDualQuaternion)
{
  std::mt19937 rng(5);
  const int n = 200, m = 5;
  const auto W = RandomWeights(rng, n, m, 3);
  const auto x = RandomPoints(rng, n);
  std::vector<AffineMap> maps(m);
  for (auto& map : maps)
  {
    map = RandomRigid(rng);
  }
  const Skinned lbs = Skin(maps, W, SkinningMethod::Linear, x);
  const Skinned dqs = Skin(maps, W, SkinningMethod::DualQuaternion, x);
  const Skinned b0 = Skin(maps, W, SkinningMethod::Blended, x, nullptr, 0.0);
  const Skinned b1 = Skin(maps, W, SkinningMethod::Blended, x, nullptr, 1.0);
  std::vector<double> alpha(n);
  for (int i = 0; i < n; ++i)
  {
    alpha[i] = i % 2;
  }
  const Skinned mixed = Skin(maps, W, SkinningMethod::Blended, x, alpha.data());
  for (int i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(b0.X[3 * i + c], lbs.X[3 * i + c], 1e-14);
      EXPECT_NEAR(b1.X[3 * i + c], dqs.X[3 * i + c], 1e-14);
      EXPECT_NEAR(mixed.X[3 * i + c], (i % 2 ? dqs : lbs).X[3 * i + c], 1e-14);
    }
    for (int c = 0; c < 9; ++c)
    {
      EXPECT_NEAR(b0.J[9 * i + c], lbs.J[9 * i + c], 1e-14);
      EXPECT_NEAR(b1.J[9 * i + c], dqs.J[9 * i + c], 1e-14);
    }
  }
}

TEST(Skinning, JacobianMatchesFiniteDifferencesWithWeightsFixed)
{
  std::mt19937 rng(6);
  const int n = 50, m = 6;
  const auto W = RandomWeights(rng, n, m, 4);
  const auto x = RandomPoints(rng, n);
  std::vector<AffineMap> maps(m);
  for (auto& map : maps)
  {
    map = RandomRigid(rng);
  }
  // One handle with scale and shear: exercises the DQS stretch blend.
  maps[2].A = maps[2].A * (Matrix3d() << 1.3, 0.2, 0, 0, 0.8, 0.1, 0, 0, 1.1).finished();
  deform::SkinningTransforms T;
  T.Set(maps);
  ASSERT_FALSE(T.Rigid());
  const double h = 1e-6;
  for (SkinningMethod method :
    { SkinningMethod::Linear, SkinningMethod::DualQuaternion, SkinningMethod::Blended })
  {
    for (int i = 0; i < n; ++i)
    {
      const auto s = W.Start[i];
      const int count = static_cast<int>(W.Start[i + 1] - s);
      double out[3], J[9];
      deform::SkinPoint(T, method, 0.4, &x[3 * i], count, &W.Index[s], &W.Value[s], out, J);
      for (int c = 0; c < 3; ++c)
      {
        double p[3] = { x[3 * i], x[3 * i + 1], x[3 * i + 2] };
        double q[3] = { p[0], p[1], p[2] };
        p[c] += h;
        q[c] -= h;
        double fp[3], fq[3];
        deform::SkinPoint(T, method, 0.4, p, count, &W.Index[s], &W.Value[s], fp, nullptr);
        deform::SkinPoint(T, method, 0.4, q, count, &W.Index[s], &W.Value[s], fq, nullptr);
        for (int r = 0; r < 3; ++r)
        {
          EXPECT_NEAR(J[3 * r + c], (fp[r] - fq[r]) / (2 * h), 1e-7);
        }
      }
    }
  }
}

TEST(Skinning, DualQuaternionReproducesOneNonRigidHandle)
{
  // With a single influence DQS must give the handle's map, scale and shear included.
  std::mt19937 rng(7);
  AffineMap g = RandomRigid(rng);
  g.A = g.A * (Matrix3d() << 1.5, 0.3, 0, 0, 0.7, 0, 0.1, 0, 1.2).finished();
  std::vector<AffineMap> maps = { AffineMap(), g };
  deform::SparseSkinningWeights W;
  W.Clear(2);
  const double row[2] = { 0, 1 };
  W.AppendDenseRow(row);
  EXPECT_EQ(W.NumberOfNonZeros(), 1);
  const std::vector<double> x = { 0.4, -0.2, 0.9 };
  const Skinned s = Skin(maps, W, SkinningMethod::DualQuaternion, x);
  EXPECT_LT((At(s.X, 0) - g(At(x, 0))).norm(), 1e-12);
}

TEST(Skinning, SparseWeightsKeepOnlyNonZeros)
{
  deform::SparseSkinningWeights W;
  W.Clear(5);
  const double a[5] = { 0, 0.5, 0, 0.5, 0 };
  const double b[5] = { 1e-9, 0, 0, 0, 1 };
  W.AppendDenseRow(a);
  W.AppendDenseRow(b, 1e-6);
  ASSERT_EQ(W.NumberOfPoints(), 2);
  EXPECT_EQ(W.NumberOfNonZeros(), 3);
  EXPECT_EQ(W.Index[0], 1);
  EXPECT_EQ(W.Index[1], 3);
  EXPECT_EQ(W.Index[2], 4);
  EXPECT_EQ(W.MaximumInfluences, 2);
}

TEST(Skinning, BoneMotion)
{
  const Vector3d a(1, 0, 0), b(1, 0, 2);
  const Vector3d pa(0, 1, 0);
  const Vector3d dir = Vector3d(1, 1, 0).normalized();
  const Vector3d pb = pa + 2 * dir;
  const AffineMap m = deform::BoneMotion(a, b, pa, pb);
  EXPECT_LT((m(a) - pa).norm(), 1e-12);
  EXPECT_LT((m(b) - pb).norm(), 1e-12);
  EXPECT_NEAR(m.A.determinant(), 1, 1e-12);
  EXPECT_LT((m.A.transpose() * m.A - Matrix3d::Identity()).norm(), 1e-12);
  // Minimal angle: the rotation axis is perpendicular to both bone axes.
  const Eigen::AngleAxisd aa(m.A);
  EXPECT_NEAR(aa.axis().dot(Vector3d(0, 0, 1)), 0, 1e-12);
  EXPECT_NEAR(aa.angle(), M_PI / 2, 1e-12);
  // A roll turns points about the posed axis and keeps the joints.
  const AffineMap r = deform::BoneMotion(a, b, pa, pb, M_PI / 2);
  EXPECT_LT((r(a) - pa).norm(), 1e-12);
  EXPECT_LT((r(b) - pb).norm(), 1e-12);
  const Vector3d off = a + Vector3d(0, 1, 1); // off the axis, at mid-bone height
  EXPECT_LT(
    (r(off) - (pa + deform::AxisAngleRotation(dir, M_PI / 2) * (m(off) - pa))).norm(), 1e-12);
  // Opposite axes: half a turn.
  const AffineMap flip = deform::BoneMotion(a, b, a, a - (b - a));
  EXPECT_LT((flip(b) - (a - (b - a))).norm(), 1e-12);
}

TEST(Skinning, KabschAndAffineFitsRecoverKnownTransforms)
{
  std::mt19937 rng(8);
  const int k = 30;
  MatrixX3d X(k, 3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < k; ++i)
  {
    X.row(i) << u(rng), u(rng), u(rng);
  }
  const AffineMap g = RandomRigid(rng);
  MatrixX3d Y = (X * g.A.transpose()).rowwise() + g.t.transpose();
  const AffineMap fit = deform::FitRigid(X, Y);
  EXPECT_LT((fit.A - g.A).norm(), 1e-10);
  EXPECT_LT((fit.t - g.t).norm(), 1e-10);
  // Reflection fix: a mirrored set gives a proper rotation, not the mirror.
  MatrixX3d mirrored = X;
  mirrored.col(0) *= -1;
  EXPECT_NEAR(deform::FitRigid(X, mirrored).A.determinant(), 1, 1e-10);
  // Affine.
  AffineMap h;
  h.A << 1.2, 0.3, -0.1, 0.0, 0.9, 0.4, 0.2, 0.1, 1.5;
  h.t << 0.5, -1, 2;
  Y = (X * h.A.transpose()).rowwise() + h.t.transpose();
  AffineMap afit;
  ASSERT_TRUE(deform::FitAffine(X, Y, afit));
  EXPECT_LT((afit.A - h.A).norm(), 1e-10);
  EXPECT_LT((afit.t - h.t).norm(), 1e-10);
  // Coplanar samples: undetermined.
  MatrixX3d flat = X;
  flat.col(2).setZero();
  EXPECT_FALSE(deform::FitAffine(flat, flat, afit));
  // One-ring: a vertex with a flat ring still gets the rotation (the normal fixes it).
  const Vector3d v(0, 0, 0);
  MatrixX3d ring(6, 3);
  for (int i = 0; i < 6; ++i)
  {
    ring.row(i) << std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0;
  }
  const MatrixX3d pring = (ring * g.A.transpose()).rowwise() + g.t.transpose();
  const AffineMap ringFit =
    deform::FitOneRing(v, g(v), ring, pring, Vector3d(0, 0, 1), g.A * Vector3d(0, 0, 1), false);
  EXPECT_LT((ringFit.A - g.A).norm(), 1e-10);
  EXPECT_LT((ringFit.t - g.t).norm(), 1e-10);
  const AffineMap ringAffine =
    deform::FitOneRing(v, g(v), ring, pring, Vector3d(0, 0, 1), g.A * Vector3d(0, 0, 1), true);
  EXPECT_LT((ringAffine.A - g.A).norm(), 1e-10);
}

TEST(Skinning, PolarDecomposition)
{
  std::mt19937 rng(9);
  const Matrix3d R0 = RandomRotation(rng);
  Matrix3d S0;
  S0 << 1.5, 0.2, 0.1, 0.2, 0.8, 0.0, 0.1, 0.0, 1.1;
  Matrix3d R, S;
  deform::PolarDecomposition(R0 * S0, R, S);
  EXPECT_LT((R - R0).norm(), 1e-12);
  EXPECT_LT((S - S0).norm(), 1e-12);
}
} // namespace

TEST(Skinning, APointWithoutInfluenceStaysWhereItIs)
{
  // Every method, moved handles: a row without weights maps its point (and J) to itself.
  const int m = 3;
  std::vector<AffineMap> maps(m);
  for (auto& map : maps)
  {
    map.A = deform::AxisAngleRotation(Eigen::Vector3d(1, 2, 3), 0.7);
    map.t = Eigen::Vector3d(0.5, -1, 2);
  }
  deform::SparseSkinningWeights W;
  W.Clear(m);
  const double some[m] = { 0.2, 0.0, 0.8 }, none[m] = { 0.0, 0.0, 0.0 };
  W.AppendDenseRow(some);
  W.AppendDenseRow(none);
  const std::vector<double> x = { 0.1, 0.2, 0.3, -0.4, 0.5, 0.6 };
  for (SkinningMethod method :
    { SkinningMethod::Linear, SkinningMethod::DualQuaternion, SkinningMethod::Blended })
  {
    const Skinned s = Skin(maps, W, method, x);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_EQ(s.X[3 + c], x[3 + c]);
      EXPECT_NE(s.X[c], x[c]); // the weighted point moved
    }
    for (int c = 0; c < 9; ++c)
    {
      EXPECT_EQ(s.J[9 + c], c % 4 == 0 ? 1.0 : 0.0);
    }
  }
}
