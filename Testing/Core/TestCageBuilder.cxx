// deform::BuildCage (Deform::Envelope) on a closed mesh, a soup, a point cloud, an open
// surface and bad input. The checks are independent of the builder: every directed edge
// once and its reverse once (closed, manifold, consistently oriented), positive signed
// volume, winding number 1 and a brute-force distance at every input point.
#include "CageBuilder.h"
#include "CageGeometry.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <array>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace
{
struct Mesh
{
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

// A sphere of `radius` at `centre`: an octahedron subdivided `levels` times, outward.
Mesh Sphere(int levels, double radius = 1.0, Eigen::Vector3d centre = Eigen::Vector3d::Zero())
{
  std::vector<Eigen::Vector3d> v = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 },
    { 0, 0, 1 }, { 0, 0, -1 } };
  std::vector<std::array<int, 3>> f = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 },
    { 2, 0, 5 }, { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  for (int l = 0; l < levels; ++l)
  {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b)
    {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size() - 1);
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& t : f)
    {
      const int ab = m(t[0], t[1]), bc = m(t[1], t[2]), ca = m(t[2], t[0]);
      g.push_back({ t[0], ab, ca });
      g.push_back({ ab, t[1], bc });
      g.push_back({ ca, bc, t[2] });
      g.push_back({ ab, bc, ca });
    }
    f = g;
  }
  Mesh s;
  s.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    s.V.row(i) = (centre + radius * v[i]).transpose();
  s.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i)
    s.F.row(i) << f[i][0], f[i][1], f[i][2];
  return s;
}

// Every directed edge exactly once and its reverse exactly once.
bool ClosedManifoldOriented(const Eigen::MatrixX3i& F)
{
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      ++count[{ F(t, k), F(t, (k + 1) % 3) }];
  for (const auto& e : count)
  {
    auto r = count.find({ e.first.second, e.first.first });
    if (e.second != 1 || r == count.end() || r->second != 1)
      return false;
  }
  return !count.empty();
}

double Volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F)
{
  double v = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    v += V.row(F(t, 0)).dot(V.row(F(t, 1)).cross(V.row(F(t, 2)))) / 6.0;
  return v;
}

// Checks the cage around `points` and returns the smallest distance to it.
double CheckCage(const deform::CageBuilderResult& r, const Eigen::MatrixX3d& points)
{
  EXPECT_TRUE(r.Error.empty()) << r.Error;
  EXPECT_TRUE(r.Valid);
  EXPECT_TRUE(r.Closed && r.Manifold && r.Outward && !r.SelfIntersecting && r.EnclosesInput);
  EXPECT_TRUE(ClosedManifoldOriented(r.Triangles));
  EXPECT_GT(Volume(r.Vertices, r.Triangles), 0);
  double closest = 1e300;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
  {
    const Eigen::Vector3d x = points.row(i).transpose();
    EXPECT_NEAR(deform::WindingNumber(r.Vertices, r.Triangles, x), 1.0, 1e-6) << "point " << i;
    for (Eigen::Index t = 0; t < r.Triangles.rows(); ++t)
    {
      closest = std::min(closest,
        deform::PointTriangleDistance2(x, r.Vertices.row(r.Triangles(t, 0)).transpose(),
          r.Vertices.row(r.Triangles(t, 1)).transpose(),
          r.Vertices.row(r.Triangles(t, 2)).transpose()));
    }
  }
  closest = std::sqrt(closest);
  EXPECT_GE(closest, r.RequiredClearance * (1 - 1e-9));
  EXPECT_NEAR(closest, r.MinimumClearance, 1e-9 * r.Diagonal);
  return closest;
}

bool HasWarning(const deform::CageBuilderResult& r, const std::string& word)
{
  return std::any_of(r.Warnings.begin(), r.Warnings.end(),
    [&](const std::string& w) { return w.find(word) != std::string::npos; });
}

// Vertex count within 20% of the target, or the warning that says why not.
void CheckCount(const deform::CageBuilderResult& r, int target)
{
  const double k = static_cast<double>(r.Vertices.rows());
  EXPECT_TRUE((k >= 0.8 * target && k <= 1.2 * target) || HasWarning(r, "too small"))
    << k << " vertices for a target of " << target;
}

deform::CageBuilderOptions Options(int target)
{
  deform::CageBuilderOptions o;
  o.Alpha = 0.05; // small inputs: a coarse wrap is fine and quick
  o.Offset = 0.03;
  o.TargetNumberOfVertices = target;
  return o;
}
} // namespace

TEST(CageBuilder, ClosedMesh)
{
  const Mesh s = Sphere(3); // 258 vertices
  const auto r = deform::BuildCage(s.V, s.F, Options(60));
  CheckCage(r, s.V);
  CheckCount(r, 60);
  EXPECT_LT(r.Vertices.rows(), r.WrapVertices);
  EXPECT_EQ(r.TargetVertices, 60);
}

TEST(CageBuilder, PolygonSoupWithNonManifoldEdgesAndManyComponents)
{
  // Two spheres; every triangle gets its own three points (as many components as
  // triangles), a third of them duplicated with the opposite orientation (edges shared by
  // four triangles), all shuffled, and fins sticking out of one edge in three directions.
  const Mesh a = Sphere(2, 1.0), b = Sphere(2, 0.6, Eigen::Vector3d(1.9, 0.2, 0));
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::array<int, 3>> tris;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r)
  {
    const int i = static_cast<int>(pts.size());
    pts.insert(pts.end(), { p, q, r });
    tris.push_back({ i, i + 1, i + 2 });
  };
  std::mt19937 rng(5);
  for (const Mesh* m : { &a, &b })
    for (Eigen::Index t = 0; t < m->F.rows(); ++t)
    {
      const Eigen::Vector3d p = m->V.row(m->F(t, 0)), q = m->V.row(m->F(t, 1)),
                            r = m->V.row(m->F(t, 2));
      add(p, q, r);
      if (rng() % 3 == 0)
        add(p, r, q);
    }
  const Eigen::Vector3d e0(0, 0, 1), e1(0.3, 0, 1.3);
  add(e0, e1, Eigen::Vector3d(0.3, 0.4, 1.1));
  add(e0, e1, Eigen::Vector3d(0.3, -0.4, 1.1));
  add(e1, e0, Eigen::Vector3d(-0.2, 0, 1.4));
  std::shuffle(tris.begin(), tris.end(), rng);
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    V.row(i) = pts[i].transpose();
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i)
    F.row(i) << tris[i][0], tris[i][1], tris[i][2];

  const auto r = deform::BuildCage(V, F, Options(80));
  CheckCage(r, V);
  CheckCount(r, 80);
}

TEST(CageBuilder, PointCloud)
{
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixX3d P(1500, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
  {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    // An ellipsoid's surface, a little noisy.
    P.row(i) =
      (d.normalized().cwiseProduct(Eigen::Vector3d(2, 1, 0.7)) * (1 + 0.02 * g(rng))).transpose();
  }
  const auto r = deform::BuildCage(P, Eigen::MatrixX3i(0, 3), Options(100));
  CheckCage(r, P);
  CheckCount(r, 100);
}

TEST(CageBuilder, ReductionRatioAndSmoothing)
{
  const Mesh s = Sphere(3);
  auto o = Options(0);
  o.TargetNumberOfVertices = 4;
  o.ReductionRatio = 0.25;
  o.SmoothingIterations = 3;
  const auto r = deform::BuildCage(s.V, s.F, o);
  CheckCage(r, s.V);
  EXPECT_EQ(r.TargetVertices, static_cast<Eigen::Index>(std::llround(0.25 * r.WrapVertices)));
  CheckCount(r, static_cast<int>(r.TargetVertices));
}

TEST(CageBuilder, TooSmallTargetGivesCoarsestValidCageAndWarning)
{
  const Mesh s = Sphere(3);
  auto o = Options(4); // a tetrahedron cannot hold a sphere within 1.5% of its diagonal
  o.Offset = 0.02;
  const auto r = deform::BuildCage(s.V, s.F, o);
  CheckCage(r, s.V);
  EXPECT_GT(r.Vertices.rows(), 5);
  EXPECT_TRUE(HasWarning(r, "too small")) << (r.Warnings.empty() ? "" : r.Warnings[0]);
}

TEST(CageBuilder, OpenSurfaceDomain)
{
  // A hemisphere (open): the domain is closed and holds all of it.
  const Mesh s = Sphere(2);
  std::vector<int> keep;
  for (Eigen::Index t = 0; t < s.F.rows(); ++t)
    if (s.V(s.F(t, 0), 2) + s.V(s.F(t, 1), 2) + s.V(s.F(t, 2), 2) > 0)
      keep.push_back(static_cast<int>(t));
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i)
    F.row(i) = s.F.row(keep[i]);
  // The lower half's points stay in the input as loose points: they are wrapped too.
  Eigen::MatrixX3d domainV;
  Eigen::MatrixX3i domainF;
  auto o = Options(40);
  o.Alpha = 0.1; // keep it quick (also under ASan)
  o.Offset = 0.05;
  const std::string error = deform::BuildEnclosingDomain(s.V, F, o, domainV, domainF);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(ClosedManifoldOriented(domainF));
  for (Eigen::Index i = 0; i < s.V.rows(); ++i)
    EXPECT_NEAR(deform::WindingNumber(domainV, domainF, s.V.row(i).transpose()), 1.0, 1e-6);
}

TEST(CageBuilder, BadInput)
{
  const deform::CageBuilderOptions o;
  auto r = deform::BuildCage(Eigen::MatrixX3d(0, 3), Eigen::MatrixX3i(0, 3), o);
  EXPECT_NE(r.Error.find("no points"), std::string::npos) << r.Error;
  EXPECT_EQ(r.Vertices.rows(), 0);

  Eigen::MatrixX3d one(3, 3);
  one << 1, 2, 3, 1, 2, 3, 1, 2, 3;
  r = deform::BuildCage(one, Eigen::MatrixX3i(0, 3), o);
  EXPECT_NE(r.Error.find("at one place"), std::string::npos) << r.Error;
  EXPECT_EQ(r.Vertices.rows(), 0);

  Eigen::MatrixX3d nan(2, 3);
  nan << 0, 0, 0, std::nan(""), 0, 0;
  r = deform::BuildCage(nan, Eigen::MatrixX3i(0, 3), o);
  EXPECT_NE(r.Error.find("NaN"), std::string::npos) << r.Error;

  Eigen::MatrixX3d square(4, 3);
  square << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Eigen::MatrixX3i bad(1, 3);
  bad << 0, 1, 7;
  r = deform::BuildCage(square, bad, o);
  EXPECT_NE(r.Error.find("does not exist"), std::string::npos) << r.Error;

  auto wrong = o;
  wrong.ClearanceFraction = 1.5;
  r = deform::BuildCage(square, Eigen::MatrixX3i(0, 3), wrong);
  EXPECT_NE(r.Error.find("ClearanceFraction"), std::string::npos) << r.Error;
}

TEST(CageBuilder, CollinearPointsGiveATubeAndAWarning)
{
  Eigen::MatrixX3d line(20, 3);
  for (int i = 0; i < 20; ++i)
    line.row(i) << i * 0.1, i * 0.05, -i * 0.02;
  auto o = Options(30);
  const auto r = deform::BuildCage(line, Eigen::MatrixX3i(0, 3), o);
  EXPECT_TRUE(HasWarning(r, "collinear")) << (r.Warnings.empty() ? "" : r.Warnings[0]);
  CheckCage(r, line);
}

TEST(CageBuilder, CoplanarPointsWarn)
{
  Eigen::MatrixX3d plane(100, 3);
  for (int i = 0; i < 100; ++i)
    plane.row(i) << (i % 10) * 0.1, (i / 10) * 0.1, 0;
  auto o = Options(40);
  o.Alpha = 0.1; // keep it quick (also under ASan)
  o.Offset = 0.05;
  const auto r = deform::BuildCage(plane, Eigen::MatrixX3i(0, 3), o);
  EXPECT_TRUE(HasWarning(r, "coplanar"));
  CheckCage(r, plane);
}

TEST(CageBuilder, AbortThroughProgress)
{
  const Mesh s = Sphere(2);
  std::vector<double> seen;
  const auto r = deform::BuildCage(s.V, s.F, Options(30),
    [&](double f)
    {
      seen.push_back(f);
      return f >= 0.4;
    });
  EXPECT_EQ(r.Error, "Aborted.");
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), 0.0);
}
