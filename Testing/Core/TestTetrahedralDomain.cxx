// TetGen domains for skinning weights, and the harmonic weights against HarmonicCoordinates.
#include "HarmonicCoordinates.h"
#include "SkinningWeights.h"
#include "TetrahedralDomain.h"
#include "TetrahedralFEM.h"

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace
{
// A UV sphere of radius 1: poles and rings, consistently oriented.
void UVSphere(int around, int rings, Eigen::MatrixX3d& v, Eigen::MatrixX3i& f)
{
  std::vector<Eigen::Vector3d> p{ { 0, 0, 1 } };
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < around; ++i)
    {
      const double phi = M_PI * j / rings, theta = 2 * M_PI * i / around;
      p.emplace_back(
        std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi), std::cos(phi));
    }
  p.emplace_back(0, 0, -1);
  const int south = static_cast<int>(p.size()) - 1;
  auto id = [&](int j, int i) { return 1 + (j - 1) * around + (i % around); };
  std::vector<Eigen::Vector3i> t;
  for (int i = 0; i < around; ++i)
    t.emplace_back(0, id(1, i), id(1, i + 1));
  for (int j = 1; j + 1 < rings; ++j)
    for (int i = 0; i < around; ++i)
    {
      t.emplace_back(id(j, i), id(j + 1, i), id(j + 1, i + 1));
      t.emplace_back(id(j, i), id(j + 1, i + 1), id(j, i + 1));
    }
  for (int i = 0; i < around; ++i)
    t.emplace_back(south, id(rings - 1, i + 1), id(rings - 1, i));
  v.resize(p.size(), 3);
  for (std::size_t i = 0; i < p.size(); ++i)
    v.row(i) = p[i].transpose();
  f.resize(t.size(), 3);
  for (std::size_t i = 0; i < t.size(); ++i)
    f.row(i) = t[i].transpose();
}

double MeshVolume(const deform::TetrahedralDomain& d)
{
  double volume = 0.0;
  for (Eigen::Index t = 0; t < d.Tets.rows(); ++t)
  {
    Eigen::Matrix3d j;
    for (int c = 1; c < 4; ++c)
      j.col(c - 1) = (d.Nodes.row(d.Tets(t, c)) - d.Nodes.row(d.Tets(t, 0))).transpose();
    volume += std::abs(j.determinant()) / 6.0;
  }
  return volume;
}

TEST(TetrahedralDomain, ClosedSurfaceKeepsItsPointsAndFindsHandlesOutside)
{
  Eigen::MatrixX3d v;
  Eigen::MatrixX3i f;
  UVSphere(16, 10, v, f);
  ASSERT_TRUE(deform::IsClosedManifold(f));
  ASSERT_FALSE(deform::IsClosedManifold(f.topRows(f.rows() - 1)));
  Eigen::MatrixX3d extra(3, 3);
  extra << 0.3, 0.1, -0.2, 2.5, 0, 0, 0, 0, 0.99999;
  deform::TetrahedralDomain d;
  deform::TetrahedralDomainOptions options;
  options.EdgeLength = 0.1;
  ASSERT_EQ(deform::TetrahedralizeClosedSurface(v, f, extra, options, d), "");
  ASSERT_EQ(d.PointNodes.size(), static_cast<std::size_t>(v.rows() + 3));
  for (Eigen::Index i = 0; i < v.rows(); ++i)
  {
    ASSERT_GE(d.PointNodes[i], 0);
    EXPECT_EQ((d.Nodes.row(d.PointNodes[i]) - v.row(i)).norm(), 0.0);
  }
  ASSERT_GE(d.PointNodes[v.rows()], 0);
  EXPECT_EQ((d.Nodes.row(d.PointNodes[v.rows()]) - extra.row(0)).norm(), 0.0);
  EXPECT_EQ(d.PointNodes[v.rows() + 1], -1);
  // The nearest point of the polyhedral sphere to (2.5, 0, 0) is on the equator's ring
  // (radius 1 at the vertices, cos(pi/16) between them): 2.5 - 1 <= distance <= 2.5 - cos.
  EXPECT_GE(d.OutsideDistance[v.rows() + 1], 1.5 - 1e-12);
  EXPECT_LE(d.OutsideDistance[v.rows() + 1], 2.5 - std::cos(M_PI / 16) + 1e-12);
  // Just below the north pole: too close to the surface to insert, mapped to a node nearby.
  ASSERT_GE(d.PointNodes[v.rows() + 2], 0);
  EXPECT_LT(
    (d.Nodes.row(d.PointNodes[v.rows() + 2]) - extra.row(2)).norm(), 0.1 * 2 * std::sqrt(3.0));
  // The mesh fills the polyhedron exactly (divergence theorem).
  double enclosed = 0.0;
  for (Eigen::Index t = 0; t < f.rows(); ++t)
    enclosed += v.row(f(t, 0)).dot(v.row(f(t, 1)).cross(v.row(f(t, 2)))) / 6.0;
  EXPECT_NEAR(MeshVolume(d), std::abs(enclosed), 1e-10);

  // Inconsistently oriented triangles (every third one flipped) mesh the same, and the
  // inside/outside test of the handles still holds.
  Eigen::MatrixX3i mixed = f;
  for (Eigen::Index t = 0; t < mixed.rows(); t += 3)
    std::swap(mixed(t, 1), mixed(t, 2));
  deform::TetrahedralDomain e;
  ASSERT_EQ(deform::TetrahedralizeClosedSurface(v, mixed, extra, options, e), "");
  EXPECT_GE(e.PointNodes[v.rows()], 0);
  EXPECT_EQ(e.PointNodes[v.rows() + 1], -1);
  EXPECT_NEAR(MeshVolume(e), std::abs(enclosed), 1e-10);
}

TEST(TetrahedralDomain, ConvexHullOfACloudWithDuplicatesIsItsHull)
{
  // The unit cube's corners, random points inside, and duplicates of both.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0.05, 0.95);
  Eigen::MatrixX3d p(8 + 40 + 10, 3);
  for (int c = 0; c < 8; ++c)
    p.row(c) << (c & 1), (c >> 1) & 1, (c >> 2) & 1;
  for (int i = 8; i < 48; ++i)
    p.row(i) << uni(rng), uni(rng), uni(rng);
  for (int i = 48; i < 58; ++i)
    p.row(i) = p.row((i - 48) * 4);
  Eigen::MatrixX3d extra(2, 3);
  extra << 0.5, 0.5, 0.5, 1.5, 0.5, 0.5;
  deform::TetrahedralDomain d;
  deform::TetrahedralDomainOptions options;
  options.EdgeLength = 0.15;
  ASSERT_EQ(deform::TetrahedralizeConvexHull(p, extra, options, d), "");
  EXPECT_NEAR(MeshVolume(d), 1.0, 1e-10);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
  {
    ASSERT_GE(d.PointNodes[i], 0) << i;
    EXPECT_LT((d.Nodes.row(d.PointNodes[i]) - p.row(i)).norm(), 1e-12);
  }
  EXPECT_GE(d.PointNodes[p.rows()], 0);
  EXPECT_EQ(d.PointNodes[p.rows() + 1], -1);
  EXPECT_NEAR(d.OutsideDistance[p.rows() + 1], 0.5, 1e-12);
  // Flat input has no hull volume.
  Eigen::MatrixX3d flat = p;
  flat.col(2).setZero();
  const std::string error = deform::TetrahedralizeConvexHull(flat, extra, options, d);
  EXPECT_NE(error.find("coplanar"), std::string::npos) << error;
}

TEST(TetrahedralDomain, HarmonicWeightsMatchHarmonicCoordinates)
{
  // Harmonic coordinates of a cube cage, and deform::SolveSkinningWeights (Harmonic) on the
  // same mesh with the same boundary values: the two solvers must agree inside.
  Eigen::MatrixX3d cage(8, 3);
  for (int c = 0; c < 8; ++c)
    cage.row(c) << (c & 1), (c >> 1) & 1, (c >> 2) & 1;
  Eigen::MatrixX3i tris(12, 3);
  tris << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
    1, 3, 5, 3, 7, 5;
  deform::HarmonicCoordinates hc;
  deform::HarmonicCoordinatesOptions hcOptions;
  hcOptions.EdgeLength = 0.2;
  ASSERT_EQ(hc.Build(cage, tris, hcOptions), "");
  const Eigen::MatrixX3d& nodes = hc.Nodes();
  const Eigen::MatrixX4i& tets = hc.Tetrahedra();
  // Boundary nodes: those on faces of one tetrahedron.
  std::vector<std::array<int, 3>> faces;
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
    for (int skip = 0; skip < 4; ++skip)
    {
      std::array<int, 3> face;
      int m = 0;
      for (int c = 0; c < 4; ++c)
        if (c != skip)
          face[m++] = tets(t, c);
      std::sort(face.begin(), face.end());
      faces.push_back(face);
    }
  std::sort(faces.begin(), faces.end());
  std::vector<char> boundary(nodes.rows(), 0);
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j] == faces[i])
      ++j;
    if (j - i == 1)
      for (int c : faces[i])
        boundary[c] = 1;
    i = j;
  }
  std::vector<int> constrained;
  for (Eigen::Index n = 0; n < nodes.rows(); ++n)
    if (boundary[n])
      constrained.push_back(static_cast<int>(n));
  Eigen::MatrixXd values(constrained.size(), 8);
  for (std::size_t i = 0; i < constrained.size(); ++i)
    values.row(i) = hc.NodeCoordinates().row(constrained[i]);
  deform::SkinningWeightOptions options;
  options.Method = deform::SkinningWeightMethod::Harmonic;
  Eigen::MatrixXd w;
  deform::SkinningWeightReport report;
  ASSERT_EQ(deform::SolveSkinningWeights(nodes, tets, constrained, values, options, w, report), "");
  ASSERT_LT(constrained.size(), static_cast<std::size_t>(nodes.rows())); // has interior nodes
  EXPECT_LT((w - hc.NodeCoordinates()).cwiseAbs().maxCoeff(), 1e-9);
  // and they reproduce the coordinates' linear precision: sum_j w_j cage_j = x
  EXPECT_LT((w * cage - nodes).cwiseAbs().maxCoeff(), 1e-9);
}
} // namespace

TEST(TetrahedralDomain, TheCallerCanStopTetGensRefinementAndOtherwiseGetsTheSameMesh)
{
  // Fine enough that TetGen refines for longer than the 0.2 s between checks (the first
  // check comes after 1024 refinement calls, whatever the time).
  Eigen::MatrixX3d v;
  Eigen::MatrixX3i f;
  UVSphere(32, 20, v, f);
  const Eigen::MatrixX3d none(0, 3);
  deform::TetrahedralDomainOptions options;
  options.EdgeLength = 0.02;
  deform::TetrahedralDomain plain;
  ASSERT_EQ(deform::TetrahedralizeClosedSurface(v, f, none, options, plain), "");

  int asked = 0;
  options.KeepGoing = [&asked]()
  {
    ++asked;
    return true;
  };
  deform::TetrahedralDomain checked;
  ASSERT_EQ(deform::TetrahedralizeClosedSurface(v, f, none, options, checked), "");
  EXPECT_GT(asked, 1);                 // during the refinement, not only once at the end
  EXPECT_EQ(checked.Tets, plain.Tets); // the check answers "suitable": the same mesh
  EXPECT_EQ(checked.Nodes, plain.Nodes);

  // Stopped from inside the refinement: asked once there (the exception) and once at the
  // end; a hook that never ran would be asked once.
  int stops = 0;
  options.KeepGoing = [&stops]()
  {
    ++stops;
    return false;
  };
  deform::TetrahedralDomain stopped;
  EXPECT_EQ(deform::TetrahedralizeClosedSurface(v, f, none, options, stopped), "aborted");
  EXPECT_EQ(stops, 2);
}
