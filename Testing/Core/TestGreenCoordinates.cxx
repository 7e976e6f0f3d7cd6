// Green coordinates (Lipman, Levin & Cohen-Or 2008) against their defining identities:
// reproduction of the point inside (Green's third identity), the constant and linear
// reproduction outside with the extension, similarity invariance through the
// stretch-scaled normals, and the cage geometry helpers.
#include "CageGeometry.h"
#include "GreenCage.h"
#include "GreenCoordinates.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

namespace
{
// A unit cube [0,1]^3, 12 triangles oriented outward.
void Cube(Eigen::MatrixX3d& V, Eigen::MatrixX3i& F)
{
  V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
  {
    V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  }
  F.resize(12, 3);
  F << 0, 2, 1, 1, 2, 3, // z = 0
    4, 5, 6, 5, 7, 6,    // z = 1
    0, 1, 4, 1, 5, 4,    // y = 0
    2, 6, 3, 3, 6, 7,    // y = 1
    0, 4, 2, 2, 4, 6,    // x = 0
    1, 3, 5, 3, 7, 5;    // x = 1
}

// A non-convex L-shaped prism: the unit cube with the quadrant x > 0.5, y > 0.5 removed,
// built as the boundary of a 2x2x1 voxel set minus one voxel (each square split in two).
void LPrism(Eigen::MatrixX3d& V, Eigen::MatrixX3i& F)
{
  // Profile polygon (counter-clockwise in xy) extruded along z from 0 to 1.
  const double profile[6][2] = { { 0, 0 }, { 1, 0 }, { 1, 0.5 }, { 0.5, 0.5 }, { 0.5, 1 },
    { 0, 1 } };
  V.resize(12, 3);
  for (int i = 0; i < 6; ++i)
  {
    V.row(i) << profile[i][0], profile[i][1], 0;
    V.row(6 + i) << profile[i][0], profile[i][1], 1;
  }
  std::vector<Eigen::Vector3i> tris;
  // Bottom (normal -z) and top (+z): the L split into 4 triangles from vertex 0 / 3.
  const int cap[4][3] = { { 0, 1, 2 }, { 0, 2, 3 }, { 0, 3, 4 }, { 0, 4, 5 } };
  for (const auto& t : cap)
  {
    tris.emplace_back(t[0], t[2], t[1]);
    tris.emplace_back(6 + t[0], 6 + t[1], 6 + t[2]);
  }
  for (int i = 0; i < 6; ++i)
  {
    const int a = i, b = (i + 1) % 6;
    tris.emplace_back(a, b, 6 + b);
    tris.emplace_back(a, 6 + b, 6 + a);
  }
  F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
  {
    F.row(static_cast<Eigen::Index>(t)) = tris[t].transpose();
  }
}

Eigen::Vector3d Reproduce(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& scaledNormals,
  const Eigen::VectorXd& phi, const Eigen::VectorXd& psi)
{
  return V.transpose() * phi + scaledNormals.transpose() * psi;
}

std::vector<Eigen::Vector3d> RandomPoints(int n, double lo, double hi, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i)
  {
    points.emplace_back(u(rng), u(rng), u(rng));
  }
  return points;
}
// An icosphere of radius 1 about the origin (the icosahedron subdivided `levels` times,
// 20 * 4^levels triangles), oriented outward.
void Icosphere(int levels, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F)
{
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = { { -1, g, 0 }, { 1, g, 0 }, { -1, -g, 0 }, { 1, -g, 0 },
    { 0, -1, g }, { 0, 1, g }, { 0, -1, -g }, { 0, 1, -g }, { g, 0, -1 }, { g, 0, 1 },
    { -g, 0, -1 }, { -g, 0, 1 } };
  std::vector<Eigen::Vector3i> f = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 },
    { 0, 10, 11 }, { 1, 5, 9 }, { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 },
    { 3, 4, 2 }, { 3, 2, 6 }, { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 },
    { 8, 6, 7 }, { 9, 8, 1 } };
  for (auto& p : v)
  {
    p.normalize();
  }
  for (int level = 0; level < levels; ++level)
  {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b)
    {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto found = middle.find(key);
      if (found != middle.end())
        return found->second;
      v.push_back((v[a] + v[b]).normalized());
      return middle[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& t : f)
    {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(t[1], bc, ab);
      next.emplace_back(t[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    f = next;
  }
  V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t t = 0; t < f.size(); ++t)
    F.row(static_cast<Eigen::Index>(t)) = f[t].transpose();
}

// The batched evaluation (GreenCage, its own closed forms) against the one-point one
// (Algorithm 1 of the paper): the rows of `points`, their inside flags, and the
// reproduction x = sum_i phi_i v_i + sum_j psi_j n_j. Returns the largest difference.
double CompareBatched(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
  const std::vector<Eigen::Vector3d>& x, double tolerance)
{
  const Eigen::MatrixX3d N = deform::TriangleNormals(V, F);
  const std::size_t k = static_cast<std::size_t>(V.rows()), m = static_cast<std::size_t>(F.rows());
  std::vector<double> points;
  for (const Eigen::Vector3d& p : x)
  {
    points.insert(points.end(), { p[0], p[1], p[2] });
  }
  std::vector<double> batched(x.size() * (k + m), -7.0);
  std::unique_ptr<bool[]> inside(new bool[x.size()]);
  const deform::GreenCage cage(V, F);
  cage.Coordinates(points.data(), x.size(), batched.data(), inside.get());
  double largest = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    Eigen::VectorXd phi, psi;
    const bool in = deform::GreenCoordinates(V, F, x[i], phi, psi);
    EXPECT_EQ(inside[i], in) << x[i].transpose();
    const Eigen::Map<const Eigen::VectorXd> bphi(batched.data() + i * (k + m), V.rows());
    const Eigen::Map<const Eigen::VectorXd> bpsi(batched.data() + i * (k + m) + k, F.rows());
    EXPECT_TRUE(bphi.allFinite() && bpsi.allFinite()) << x[i].transpose();
    const double difference =
      std::max((bphi - phi).cwiseAbs().maxCoeff(), (bpsi - psi).cwiseAbs().maxCoeff());
    EXPECT_LT(difference, tolerance) << x[i].transpose() << " in " << in;
    largest = std::max(largest, difference);
    EXPECT_LT((Reproduce(V, N, bphi, bpsi) - x[i]).norm(), 1e-9) << x[i].transpose();
    EXPECT_NEAR(bphi.sum(), 1.0, 1e-9);
  }
  return largest;
}
// The batched gradients (GreenCage::CoordinatesAndGradients, the closed forms differentiated
// by hand) against the one-point dual numbers, the batched coordinates' central differences
// (step 1e-6: truncation and round-off below 1e-8 here; off face planes, where the one-by-one
// evaluation is flat along the normal) and the derivative of the reproduction,
// sum_i v_i grad phi_i^T + sum_j n_j grad psi_j^T = I. Returns the largest difference from
// the dual numbers; `compared` counts the points checked against central differences.
double CompareBatchedGradients(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
  const std::vector<Eigen::Vector3d>& x, double tolerance, int& compared)
{
  compared = 0;
  const Eigen::MatrixX3d N = deform::TriangleNormals(V, F);
  const std::size_t k = static_cast<std::size_t>(V.rows()), m = static_cast<std::size_t>(F.rows());
  const std::size_t S = k + m;
  std::vector<double> points;
  for (const Eigen::Vector3d& p : x)
  {
    points.insert(points.end(), { p[0], p[1], p[2] });
  }
  std::vector<double> values(x.size() * S, -7.0), gradients(3 * x.size() * S, -7.0),
    plain(x.size() * S, -5.0);
  std::unique_ptr<bool[]> inside(new bool[x.size()]), plainInside(new bool[x.size()]);
  const deform::GreenCage cage(V, F);
  cage.CoordinatesAndGradients(
    points.data(), x.size(), values.data(), gradients.data(), inside.get());
  cage.Coordinates(points.data(), x.size(), plain.data(), plainInside.get());
  double largest = 0.0;
  const double h = 1e-6;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    EXPECT_EQ(inside[i], plainInside[i]);
    const Eigen::Map<const Eigen::VectorXd> row(
      values.data() + i * S, static_cast<Eigen::Index>(S));
    const Eigen::Map<const Eigen::VectorXd> plainRow(
      plain.data() + i * S, static_cast<Eigen::Index>(S));
    EXPECT_LT((row - plainRow).cwiseAbs().maxCoeff(), 1e-12) << x[i].transpose();
    const Eigen::Map<const Eigen::MatrixX3d> g(
      gradients.data() + 3 * i * S, static_cast<Eigen::Index>(S), 3);
    EXPECT_TRUE(g.allFinite()) << x[i].transpose();
    Eigen::VectorXd phi, psi;
    Eigen::MatrixX3d dphi, dpsi;
    deform::GreenCoordinatesAndGradients(V, F, x[i], phi, psi, dphi, dpsi);
    const double difference = std::max((g.topRows(V.rows()) - dphi).cwiseAbs().maxCoeff(),
      (g.bottomRows(F.rows()) - dpsi).cwiseAbs().maxCoeff());
    EXPECT_LT(difference, tolerance) << x[i].transpose() << " in " << inside[i];
    largest = std::max(largest, difference);
    const Eigen::Matrix3d J =
      V.transpose() * g.topRows(V.rows()) + N.transpose() * g.bottomRows(F.rows());
    // Near a face's plane (evaluated one by one, with finite differences there; on the cage,
    // of the extrapolated interior limit) to 1e-6.
    double nearest2;
    deform::NearestTriangle(V, F, x[i], nearest2);
    bool nearPlane = false;
    for (Eigen::Index t = 0; t < F.rows(); ++t)
    {
      nearPlane |= std::abs(N.row(t).dot(x[i].transpose() - V.row(F(t, 0)))) < 1e-5;
    }
    // (At a cage vertex the interior limit is not differentiable: no identity there.)
    bool onVertex = false;
    for (Eigen::Index v = 0; v < V.rows(); ++v)
    {
      onVertex |= (V.row(v).transpose() - x[i]).norm() < 1e-6;
    }
    EXPECT_TRUE(onVertex || (J - Eigen::Matrix3d::Identity()).norm() < (nearPlane ? 1e-6 : 1e-9))
      << x[i].transpose() << ": |J - I| = " << (J - Eigen::Matrix3d::Identity()).norm();
    // Central differences of the batched coordinates, where both probes stay on x's side
    // (the extension outside changes with the nearest face).
    std::vector<double> probes(6 * 3), rows(6 * S);
    for (int c = 0; c < 3; ++c)
    {
      for (int sign = 0; sign < 2; ++sign)
      {
        Eigen::Vector3d q = x[i];
        q[c] += sign ? -h : h;
        for (int d = 0; d < 3; ++d)
          probes[3 * (2 * c + sign) + d] = q[d];
      }
    }
    std::unique_ptr<bool[]> probeInside(new bool[6]);
    cage.Coordinates(probes.data(), 6, rows.data(), probeInside.get());
    bool sameSide = true;
    double d2, e2;
    const Eigen::Index nearest = deform::NearestTriangle(V, F, x[i], d2);
    for (int p = 0; p < 6; ++p)
    {
      sameSide &= probeInside[p] == inside[i];
      sameSide &= inside[i] ||
        deform::NearestTriangle(
          V, F, Eigen::Map<const Eigen::Vector3d>(probes.data() + 3 * p), e2) == nearest;
    }
    if (sameSide && !nearPlane)
    {
      ++compared;
      for (int c = 0; c < 3; ++c)
      {
        const Eigen::Map<const Eigen::VectorXd> plus(
          rows.data() + 2 * c * S, static_cast<Eigen::Index>(S));
        const Eigen::Map<const Eigen::VectorXd> minus(
          rows.data() + (2 * c + 1) * S, static_cast<Eigen::Index>(S));
        EXPECT_LT(((plus - minus) / (2 * h) - g.col(c)).cwiseAbs().maxCoeff(), 1e-7)
          << x[i].transpose();
      }
    }
  }
  return largest;
}
} // namespace

TEST(CageGeometry, VolumeOrientationAndWindingNumber)
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  LPrism(V, F);
  EXPECT_NEAR(deform::SignedVolume(V, F), 0.75, 1e-12);
  EXPECT_EQ(deform::CountInconsistentEdges(F), 0);
  EXPECT_NEAR(deform::WindingNumber(V, F, Eigen::Vector3d(0.25, 0.25, 0.5)), 1.0, 1e-12);
  EXPECT_NEAR(deform::WindingNumber(V, F, Eigen::Vector3d(0.75, 0.75, 0.5)), 0.0, 1e-12);
  Eigen::MatrixX3i flipped = F;
  flipped.col(1).swap(flipped.col(2));
  EXPECT_NEAR(deform::SignedVolume(V, flipped), -0.75, 1e-12);
  Eigen::MatrixX3i mixed = F;
  mixed.row(0) = flipped.row(0);
  EXPECT_GT(deform::CountInconsistentEdges(mixed), 0);
  double d2;
  const Eigen::Index t = deform::NearestTriangle(V, F, Eigen::Vector3d(0.3, 0.2, 1.5), d2);
  EXPECT_NEAR(d2, 0.25, 1e-12);
  EXPECT_NEAR(V(F(t, 0), 2), 1.0, 0.0); // a top face
}

TEST(CageGeometry, NonManifoldEdgesAreCountedAndTheFirstIsNamed)
{
  // A tetrahedron: closed, every edge in two faces.
  Eigen::MatrixX3i tet(4, 3);
  tet << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  deform::NonManifoldEdges closed = deform::CountNonManifoldEdges(tet);
  EXPECT_EQ(closed.Boundary, 0);
  EXPECT_EQ(closed.NonManifold, 0);
  EXPECT_EQ(closed.FirstCount, 0);
  int u = -1, v = -1;
  EXPECT_EQ(deform::FirstNonManifoldEdge(tet, u, v), 0);
  // Without its last face (0, 3, 2): the three edges of that face are boundary edges, the
  // first in (u, v) order being (0, 2).
  const Eigen::MatrixX3i open = tet.topRows(3);
  const deform::NonManifoldEdges holes = deform::CountNonManifoldEdges(open);
  EXPECT_EQ(holes.Boundary, 3);
  EXPECT_EQ(holes.NonManifold, 0);
  EXPECT_EQ(holes.FirstU, 0);
  EXPECT_EQ(holes.FirstV, 2);
  EXPECT_EQ(holes.FirstCount, 1);
  EXPECT_EQ(deform::FirstNonManifoldEdge(open, u, v), 1);
  EXPECT_EQ(u, 0);
  EXPECT_EQ(v, 2);
  // A fin on edge (1, 3): that edge is in three faces, the fin's two other edges in one.
  Eigen::MatrixX3i fin(5, 3);
  fin << tet, 1, 3, 4;
  const deform::NonManifoldEdges fins = deform::CountNonManifoldEdges(fin);
  EXPECT_EQ(fins.NonManifold, 1);
  EXPECT_EQ(fins.Boundary, 2);
  EXPECT_EQ(fins.FirstU, 1);
  EXPECT_EQ(fins.FirstV, 3);
  EXPECT_EQ(fins.FirstCount, 3);
}

TEST(CageGeometry, WeightedSumsMatchEigen)
{
  const std::size_t n = 37, k = 19, stride = 23;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<float> wf(n * stride);
  std::vector<double> wd(n * stride);
  for (std::size_t i = 0; i < wf.size(); ++i)
  {
    wd[i] = wf[i] = static_cast<float>(u(rng));
  }
  std::vector<double> x(k), y(k), z(k);
  for (std::size_t j = 0; j < k; ++j)
  {
    x[j] = u(rng), y[j] = u(rng), z[j] = u(rng);
  }
  std::vector<double> of(3 * n), od(3 * n);
  deform::WeightedSums(wf.data(), n, k, stride, x.data(), y.data(), z.data(), of.data());
  deform::WeightedSums(wd.data(), n, k, stride, x.data(), y.data(), z.data(), od.data());
  for (std::size_t i = 0; i < n; ++i)
  {
    double e[3] = { 0, 0, 0 };
    for (std::size_t j = 0; j < k; ++j)
    {
      e[0] += wd[i * stride + j] * x[j];
      e[1] += wd[i * stride + j] * y[j];
      e[2] += wd[i * stride + j] * z[j];
    }
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(of[3 * i + c], e[c], 1e-12);
      EXPECT_NEAR(od[3 * i + c], e[c], 1e-12);
    }
  }
}

class GreenCages : public ::testing::TestWithParam<int>
{
protected:
  void SetUp() override
  {
    if (GetParam() == 0)
      Cube(V, F);
    else
      LPrism(V, F);
    N = deform::TriangleNormals(V, F);
  }
  Eigen::MatrixX3d V, N;
  Eigen::MatrixX3i F;
};

TEST_P(GreenCages, ReproduceInteriorAndExteriorPoints)
{
  int inside = 0, outside = 0;
  for (const Eigen::Vector3d& x : RandomPoints(400, -0.5, 1.5, 11))
  {
    Eigen::VectorXd phi, psi;
    const bool in = deform::GreenCoordinates(V, F, x, phi, psi);
    EXPECT_EQ(in, deform::WindingNumber(V, F, x) > 0.5);
    EXPECT_LT((Reproduce(V, N, phi, psi) - x).norm(), 1e-9) << x.transpose() << " in " << in;
    EXPECT_NEAR(phi.sum(), 1.0, 1e-9);
    (in ? inside : outside)++;
    if (in)
    {
      // Without the extension an interior point has psi_j = -integral of G > 0.
      EXPECT_GT(psi.minCoeff(), 0.0);
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(outside, 20);
}

TEST_P(GreenCages, ExteriorPointsUseTheExtensionAcrossTheirNearestFace)
{
  // Green's third identity gives 0 outside; the extension adds the point's affine frame
  // coordinates in its nearest face, whose vertex part sums to 1.
  const Eigen::Vector3d x(1.8, 0.3, 0.4);
  Eigen::VectorXd phi, psi;
  EXPECT_FALSE(deform::GreenCoordinates(V, F, x, phi, psi));
  EXPECT_NEAR(phi.sum(), 1.0, 1e-9);
  EXPECT_LT((Reproduce(V, N, phi, psi) - x).norm(), 1e-9);
  // Without the extension (as from a point just inside the far side's mirror) the vertex
  // coordinates of an outside point sum to 0: check it through the nearest face's share.
  double d2;
  const Eigen::Index j = deform::NearestTriangle(V, F, x, d2);
  EXPECT_NEAR(std::sqrt(d2), 0.8, 1e-12);
  double extension = 0.0;
  for (int l = 0; l < 3; ++l)
  {
    extension += phi[F(j, l)];
  }
  EXPECT_GT(extension, 0.5) << "the nearest face carries the extension";
}

TEST_P(GreenCages, PointsOnFacesAndInFacePlanes)
{
  // On a face (inner limit) and in the plane of a face beside it (the L's notch walls).
  std::vector<Eigen::Vector3d> points = { { 0.3, 0.2, 0.0 }, { 0.0, 0.4, 0.6 }, { 0.25, 0.25, 1.0 },
    { 0.3, 0.3, 0.5 }, { 0.2, 0.5, 0.5 }, { 0.4, 0.5, 0.3 } };
  // The cage's vertices, edge midpoints and points within 5e-8 of them (inside and out).
  for (Eigen::Index t = 0; t < F.rows(); ++t)
  {
    for (int l = 0; l < 3; ++l)
    {
      const Eigen::Vector3d a = V.row(F(t, l)), b = V.row(F(t, (l + 1) % 3));
      const Eigen::Vector3d centre(0.4, 0.3, 0.5);
      for (const Eigen::Vector3d& p : { a, Eigen::Vector3d(0.5 * (a + b)) })
      {
        points.push_back(p);
        points.push_back(p + 5e-8 * (centre - p));
        points.push_back(p - 5e-8 * (centre - p));
      }
    }
  }
  for (const Eigen::Vector3d& x : points)
  {
    Eigen::VectorXd phi, psi;
    deform::GreenCoordinates(V, F, x, phi, psi);
    EXPECT_TRUE(phi.allFinite() && psi.allFinite());
    EXPECT_LT((Reproduce(V, N, phi, psi) - x).norm(), 1e-7) << x.transpose();
    EXPECT_NEAR(phi.sum(), 1.0, 1e-7) << x.transpose();
  }
}

TEST_P(GreenCages, SimilarityOfTheCageIsReproduced)
{
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const double scale = 1.7;
  const Eigen::Vector3d t(0.3, -2.0, 5.0);
  Eigen::MatrixX3d moved(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i)
  {
    moved.row(i) = (scale * R * V.row(i).transpose() + t).transpose();
  }
  const Eigen::MatrixX3d scaled = deform::GreenScaledNormals(V, moved, F);
  const Eigen::MatrixX3d identity = deform::GreenScaledNormals(V, V, F);
  EXPECT_LT((identity - N).cwiseAbs().maxCoeff(), 1e-12);
  for (const Eigen::Vector3d& x : RandomPoints(200, -0.3, 1.3, 5))
  {
    Eigen::VectorXd phi, psi;
    deform::GreenCoordinates(V, F, x, phi, psi);
    EXPECT_LT((Reproduce(moved, scaled, phi, psi) - (scale * R * x + t)).norm(), 1e-8);
  }
}

// The gradients (forward-mode) are the derivative of the reproduction x = sum_i phi_i v_i +
// sum_j psi_j n_j: sum_i v_i grad phi_i^T + sum_j n_j grad psi_j^T = I, inside and outside,
// and sum_i grad phi_i = 0; and they match central differences of GreenCoordinates (step
// 1e-5: truncation about 1e-10, round-off 1e-11, bound by 1e-6) away from nearest-face
// switches outside. The coordinates are those of GreenCoordinates (to round-off: the
// batched transcendental calls are vectorised for doubles only). The identity holds to
// 1e-12 away from face planes, and to a few 1e-9 at 1e-4 from one (the terms cancel there):
// bound by 1e-7.
TEST_P(GreenCages, GradientsAreTheDerivativeOfTheReproduction)
{
  int checked = 0, compared = 0;
  for (const Eigen::Vector3d& x : RandomPoints(200, -0.5, 1.5, 12))
  {
    Eigen::VectorXd phi, psi, phi0, psi0;
    Eigen::MatrixX3d dphi, dpsi;
    const bool in = deform::GreenCoordinatesAndGradients(V, F, x, phi, psi, dphi, dpsi);
    EXPECT_EQ(in, deform::GreenCoordinates(V, F, x, phi0, psi0));
    EXPECT_LT((phi - phi0).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((psi - psi0).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_EQ(dphi.rows(), V.rows());
    ASSERT_EQ(dpsi.rows(), F.rows());
    const Eigen::Matrix3d J = V.transpose() * dphi + N.transpose() * dpsi;
    EXPECT_LT((J - Eigen::Matrix3d::Identity()).norm(), 1e-7) << x.transpose() << " in " << in;
    EXPECT_LT(dphi.colwise().sum().norm(), 1e-7);
    EXPECT_GT(dphi.norm(), 0.1);
    Eigen::MatrixX3d fphi(V.rows(), 3), fpsi(F.rows(), 3);
    const double h = 1e-5;
    bool sameSide = true;
    for (int c = 0; c < 3; ++c)
    {
      Eigen::VectorXd phiP, psiP, phiM, psiM;
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      sameSide &= deform::GreenCoordinates(V, F, x + step, phiP, psiP) == in;
      sameSide &= deform::GreenCoordinates(V, F, x - step, phiM, psiM) == in;
      fphi.col(c) = (phiP - phiM) / (2 * h);
      fpsi.col(c) = (psiP - psiM) / (2 * h);
    }
    double d2;
    const Eigen::Index nearest = deform::NearestTriangle(V, F, x, d2);
    for (int c = 0; c < 3 && !in; ++c)
    {
      double e2;
      for (double sign : { -1.0, 1.0 })
      {
        sameSide &=
          deform::NearestTriangle(V, F, x + sign * h * Eigen::Vector3d::Unit(c), e2) == nearest;
      }
    }
    if (sameSide)
    {
      EXPECT_LT((dphi - fphi).cwiseAbs().maxCoeff(), 1e-6) << x.transpose() << " in " << in;
      EXPECT_LT((dpsi - fpsi).cwiseAbs().maxCoeff(), 1e-6) << x.transpose() << " in " << in;
      ++compared;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 200);
  EXPECT_GT(compared, 150);
}

// Points whose projection on a face lies on the line of one of its edges (here the
// diagonal y + z = 1 of the cube's face x = 1, and z = 2 y of the L's face x = 1; grid-
// aligned data meets such lines) have a
// sub-triangle without area, whose derivative the dual numbers miss: there the gradients
// are central differences, and match those of GreenCoordinates (to 1e-6, as above).
TEST_P(GreenCages, GradientsWhereAProjectionMeetsAnEdgeLine)
{
  int compared = 0;
  for (double t : { 0.1, 0.2, 1.0 / 3.0, 0.4 })
  {
    const Eigen::Vector3d x(0.8, t, 1.0 - t); // inside both cages
    Eigen::VectorXd phi, psi;
    Eigen::MatrixX3d dphi, dpsi, fphi(V.rows(), 3), fpsi(F.rows(), 3);
    deform::GreenCoordinatesAndGradients(V, F, x, phi, psi, dphi, dpsi);
    const double h = 1e-5;
    for (int c = 0; c < 3; ++c)
    {
      Eigen::VectorXd phiP, psiP, phiM, psiM;
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      deform::GreenCoordinates(V, F, x + step, phiP, psiP);
      deform::GreenCoordinates(V, F, x - step, phiM, psiM);
      fphi.col(c) = (phiP - phiM) / (2 * h);
      fpsi.col(c) = (psiP - psiM) / (2 * h);
    }
    EXPECT_LT((dphi - fphi).cwiseAbs().maxCoeff(), 1e-6) << x.transpose();
    EXPECT_LT((dpsi - fpsi).cwiseAbs().maxCoeff(), 1e-6) << x.transpose();
    ++compared;
  }
  EXPECT_EQ(compared, 4);
}

// The batched coordinates (8 points per vectorised pass, closed forms sharing their
// transcendental calls) are those of the one-point evaluation, inside and outside (with the
// extension), on faces and in face planes (evaluated one by one), with a count that is not a
// multiple of 8 so that the last batch is padded. Measured: below 1e-14.
TEST_P(GreenCages, BatchedCoordinatesAreTheOnePointOnes)
{
  std::vector<Eigen::Vector3d> x = RandomPoints(203, -0.5, 1.5, 21);
  // On a face, in the plane of a face beside it (the L's notch walls), at a vertex and
  // 5e-8 from it, into the middle of the batches.
  const std::vector<Eigen::Vector3d> special = { { 0.3, 0.2, 0.0 }, { 0.25, 0.25, 1.0 },
    { 0.4, 0.5, 0.3 }, { 0.2, 0.5, 0.5 }, Eigen::Vector3d(V.row(3)),
    Eigen::Vector3d(V.row(3)) + 5e-8 * Eigen::Vector3d(1, 1, 1) };
  for (std::size_t s = 0; s < special.size(); ++s)
  {
    x.insert(x.begin() + static_cast<std::ptrdiff_t>(13 * s + 5), special[s]);
  }
  ASSERT_NE(x.size() % 8, 0u);
  int inside = 0;
  for (const Eigen::Vector3d& p : x)
  {
    inside += deform::WindingNumber(V, F, p) > 0.5 ? 1 : 0;
  }
  EXPECT_GT(inside, 20);
  EXPECT_LT(inside, static_cast<int>(x.size()) - 20);
  EXPECT_LT(CompareBatched(V, F, x, 1e-11), 1e-11);
}

// On a cage of 320 faces, points inside at all depths (down to 1e-5 from the surface) and
// outside up to 3 radii away: the same coordinates. Measured: 3e-13.
TEST(GreenCage, BatchedCoordinatesOnAnIcosphere)
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Icosphere(2, V, F);
  ASSERT_EQ(F.rows(), 320);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < 300; ++i)
  {
    const Eigen::Vector3d direction =
      Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double radius = i < 200 ? 0.95 * std::cbrt(uniform(rng)) : 1.0 + 2.0 * uniform(rng);
    x.push_back(radius * direction);
  }
  // Near edges and vertices (3e-6 to 1e-5 of the radius inward, where the solid angle's
  // denominator loses digits), and just inside the faces' centres (the inscribed sphere's
  // radius is about 0.98).
  for (Eigen::Index t = 0; t < 20; ++t)
  {
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1));
    const double depth = t % 2 ? 3e-6 : 1e-5;
    x.push_back((0.5 * (a + b)) * (1.0 - depth));
    x.push_back(a * (1.0 - depth));
  }
  for (Eigen::Index t = 0; t < 40; ++t)
  {
    const Eigen::Vector3d centre =
      (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))).transpose() / 3.0;
    x.push_back(centre * (1.0 - 1e-5));
  }
  EXPECT_LT(CompareBatched(V, F, x, 1e-10), 1e-10);
}

// The batched gradients on the cube and the L, inside and outside (with the extension's
// gradients), and at points in face planes (one by one). Measured: 6e-10 from the dual
// numbers at 6e-4 from a face's plane, where Algorithm 1's terms cancel (the identity
// J = I holds to 1e-9 for the batched gradients there); below 1e-13 elsewhere.
TEST_P(GreenCages, BatchedGradientsAreTheDualNumbers)
{
  std::vector<Eigen::Vector3d> x = RandomPoints(101, -0.5, 1.5, 31);
  x.insert(x.begin() + 9, { 0.4, 0.5, 0.3 });          // in the plane of the L's notch wall
  x.insert(x.begin() + 17, { 0.3, 0.2, 0.0 });         // on a face
  x.insert(x.begin() + 25, { 1.3, 0.4, 0.0 });         // outside, in a face's plane
  x.insert(x.begin() + 33, Eigen::Vector3d(V.row(3))); // on a vertex
  // Projected onto the line of a face's edge (the cube's diagonal y + z = 1 of x = 1): the
  // dual numbers take central differences there, the batched gradients are exact.
  for (double t : { 0.1, 0.2, 0.4 })
  {
    x.insert(x.begin() + 41, { 0.8, t, 1.0 - t });
  }
  int outside = 0;
  for (const Eigen::Vector3d& p : x)
    outside += deform::WindingNumber(V, F, p) < 0.5 ? 1 : 0;
  EXPECT_GT(outside, 20);
  int compared;
  EXPECT_LT(CompareBatchedGradients(V, F, x, 1e-8, compared), 1e-8);
  EXPECT_GT(compared, 80);
}

// On the 320-face icosphere, inside and outside. The dual numbers lose digits far outside
// (3e-8 at 2.7 radii, where Richardson-extrapolated central differences agree with the
// batched gradients to 1e-11): 1e-7 from them, 1e-7 from the central differences.
TEST(GreenCage, BatchedGradientsOnAnIcosphere)
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Icosphere(2, V, F);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < 60; ++i)
  {
    const Eigen::Vector3d direction =
      Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    x.push_back((i < 40 ? 0.95 * std::cbrt(uniform(rng)) : 1.0 + 2.0 * uniform(rng)) * direction);
  }
  int compared;
  EXPECT_LT(CompareBatchedGradients(V, F, x, 1e-7, compared), 1e-7);
  EXPECT_GT(compared, 50);
}

INSTANTIATE_TEST_SUITE_P(CubeAndL, GreenCages, ::testing::Values(0, 1));

TEST(CageGeometry, NormalizedVerticesSpanOneAndReconstruct)
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  LPrism(V, F);
  for (double s : { 1e-200, 1e-12, 1.0, 1e100, 1e200 })
  {
    const Eigen::MatrixX3d W = (s * V).rowwise() + Eigen::RowVector3d(3 * s, -s, 0.5 * s);
    Eigen::RowVector3d centre;
    double scale = 0;
    const Eigen::MatrixX3d N = deform::NormalizedVertices(W, centre, scale);
    const Eigen::RowVector3d extent = N.colwise().maxCoeff() - N.colwise().minCoeff();
    EXPECT_NEAR(extent.norm(), 1.0, 1e-11) << s;
    EXPECT_NEAR(N.colwise().maxCoeff().maxCoeff() + N.colwise().minCoeff().maxCoeff(), 0.0, 1e-11);
    EXPECT_NEAR(scale / (s * std::sqrt(3.0)), 1.0, 1e-14) << s;
    const Eigen::MatrixX3d back = (N * scale).rowwise() + centre;
    EXPECT_LE(((back - W) / s).cwiseAbs().maxCoeff(), 1e-11) << s;
    // The normalized cage is the same, to the bit here, whatever the scale.
    Eigen::RowVector3d c1;
    double s1;
    EXPECT_EQ((N - deform::NormalizedVertices(V, c1, s1)).cwiseAbs().maxCoeff(), 0.0) << s;
  }
}

TEST(CageGeometry, CoincidentVerticesAreFound)
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Cube(V, F);
  Eigen::Index i = -1, j = -1;
  EXPECT_FALSE(deform::FirstCoincidentVertices(V, F, 1e-9, i, j));
  V.row(5) = V.row(2) + Eigen::RowVector3d(1e-12, 0, 0);
  ASSERT_TRUE(deform::FirstCoincidentVertices(V, F, 1e-9, i, j));
  EXPECT_EQ(i, 2);
  EXPECT_EQ(j, 5);
  // An unused point at the same position is not a vertex of the cage.
  Cube(V, F);
  Eigen::MatrixX3d extra(9, 3);
  extra << V, V.row(3);
  EXPECT_FALSE(deform::FirstCoincidentVertices(extra, F, 1e-9, i, j));
}

TEST(CageGeometry, SelfIntersectionsAreFoundAndTouchingIsNot)
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Eigen::Index a = -1, b = -1;
  Cube(V, F);
  EXPECT_FALSE(deform::FirstSelfIntersection(V, F, 1e-9, a, b));
  LPrism(V, F);
  EXPECT_FALSE(deform::FirstSelfIntersection(V, F, 1e-9, a, b)); // non-convex, valid
  // Two tetrahedra in one mesh: apart, then interpenetrating.
  auto twoTets = [](double shift, Eigen::MatrixX3d& W, Eigen::MatrixX3i& G)
  {
    W.resize(8, 3);
    W << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, //
      shift, 0.1, 0.1, shift + 1, 0.1, 0.1, shift, 1.1, 0.1, shift, 0.1, 1.1;
    G.resize(8, 3);
    G << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 4, 6, 5, 4, 5, 7, 4, 7, 6, 5, 6, 7;
  };
  twoTets(3.0, V, F);
  EXPECT_FALSE(deform::FirstSelfIntersection(V, F, 1e-9, a, b));
  twoTets(0.2, V, F);
  ASSERT_TRUE(deform::FirstSelfIntersection(V, F, 1e-9, a, b));
  EXPECT_LT(a, 4); // one face of each tetrahedron
  EXPECT_GE(b, 4);
  // A cube whose corner is pushed through the opposite faces folds over itself.
  Cube(V, F);
  V.row(0) << 1.6, 1.6, 1.6;
  EXPECT_TRUE(deform::FirstSelfIntersection(V, F, 1e-9, a, b));
}
