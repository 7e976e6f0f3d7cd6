// Unit tests for deform::HarmonicCoordinates (Joshi et al. 2007): the defining properties of
// the coordinates (partition of unity, Lagrange property, linear precision, non-negativity,
// piecewise linear boundary values), the discrete harmonicity of the solution, convergence
// under mesh refinement, point location, and the error paths.
#include "HarmonicCoordinates.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace
{

using deform::HarmonicCoordinates;
using deform::HarmonicCoordinatesOptions;
using Eigen::Index;
using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;

constexpr double Tol = 1e-9;

struct Cage
{
  MatrixX3d Vertices;
  MatrixX3i Triangles;
};

// The unit cube, 12 triangles oriented outward.
Cage MakeCube()
{
  Cage c;
  c.Vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
  {
    c.Vertices.row(i) << (i & 1), ((i >> 1) & 1), ((i >> 2) & 1);
  }
  // Quads, counter-clockwise seen from outside.
  const int quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  c.Triangles.resize(12, 3);
  for (int q = 0; q < 6; ++q)
  {
    c.Triangles.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    c.Triangles.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
  }
  return c;
}

// An L-shaped prism: the L [0,2]^2 minus the notch (1,2]^2, extruded over z in [0,1];
// triangles oriented outward. The L caps are fans from the re-entrant corner (1, 1), so that
// the cage's edges meet at angles of 45 degrees or more (see NonNegative below for why).
Cage MakeL()
{
  const double polygon[6][2] = { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } };
  const int n = 6;
  Cage c;
  c.Vertices.resize(2 * n, 3);
  for (int z = 0; z < 2; ++z)
  {
    for (int i = 0; i < n; ++i)
    {
      c.Vertices.row(z * n + i) << polygon[i][0], polygon[i][1], z;
    }
  }
  // The L (counter-clockwise) as 4 right isosceles triangles; the bottom is reversed to face
  // -z.
  const int caps[4][3] = { { 3, 0, 1 }, { 3, 1, 2 }, { 3, 4, 5 }, { 3, 5, 0 } };
  c.Triangles.resize(2 * 4 + 2 * n, 3);
  int t = 0;
  for (const auto& tri : caps)
  {
    c.Triangles.row(t++) << tri[0], tri[2], tri[1];
    c.Triangles.row(t++) << tri[0] + n, tri[1] + n, tri[2] + n;
  }
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    c.Triangles.row(t++) << i, j, j + n;
    c.Triangles.row(t++) << i, j + n, i + n;
  }
  return c;
}

// Whether x is inside the L prism, and its distance to the L's boundary (for points inside).
bool InsideL(const Vector3d& x, double& depth)
{
  const bool inBox = x.x() > 0 && x.x() < 2 && x.y() > 0 && x.y() < 2 && x.z() > 0 && x.z() < 1;
  const bool inNotch = x.x() > 1 && x.y() > 1;
  if (!inBox || inNotch)
  {
    return false;
  }
  depth = std::min({ x.x(), 2 - x.x(), x.y(), 2 - x.y(), x.z(), 1 - x.z() });
  if (x.x() > 1 || x.y() > 1) // in an arm: the notch's walls are x = 1 (y > 1), y = 1 (x > 1)
  {
    depth = std::min(depth, x.x() > 1 ? 1 - x.y() : 1 - x.x());
  }
  else // the corner square: the re-entrant edge at (1, 1)
  {
    depth = std::min(depth, std::hypot(1 - x.x(), 1 - x.y()));
  }
  return true;
}

HarmonicCoordinatesOptions WithEdge(double edge)
{
  HarmonicCoordinatesOptions o;
  o.EdgeLength = edge;
  return o;
}

// Builds once per cage, shared by the tests (meshing and solving dominate their run time).
class HarmonicFixture : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    CubeCage = std::make_unique<Cage>(MakeCube());
    LCage = std::make_unique<Cage>(MakeL());
    CubeHC = std::make_unique<HarmonicCoordinates>();
    LHC = std::make_unique<HarmonicCoordinates>();
    CubeError = CubeHC->Build(CubeCage->Vertices, CubeCage->Triangles);
    LError = LHC->Build(LCage->Vertices, LCage->Triangles);
  }
  static void TearDownTestSuite()
  {
    CubeCage.reset();
    LCage.reset();
    CubeHC.reset();
    LHC.reset();
  }
  void SetUp() override
  {
    ASSERT_EQ(CubeError, "");
    ASSERT_EQ(LError, "");
    ASSERT_GT(CubeHC->Tetrahedra().rows(), 0);
    ASSERT_GT(LHC->Tetrahedra().rows(), 0);
  }

  // Random points inside the cube.
  static std::vector<Vector3d> CubePoints(int count, unsigned seed)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vector3d> points;
    for (int i = 0; i < count; ++i)
    {
      points.emplace_back(u(rng), u(rng), u(rng));
    }
    return points;
  }

  // Random points in the L's bounding box that Locate finds; checks on the way that Locate
  // agrees with the L's geometry for points not within 1e-6 of its boundary.
  static std::vector<Vector3d> LPoints(const HarmonicCoordinates& hc, int count, unsigned seed)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vector3d> points;
    int tries = 0;
    while (static_cast<int>(points.size()) < count && tries < 100 * count)
    {
      ++tries;
      const Vector3d x(2 * u(rng), 2 * u(rng), u(rng));
      Vector4d bary;
      const bool found = hc.Locate(x, bary) >= 0;
      double depth = 0.0;
      const bool inside = InsideL(x, depth);
      if (!inside || depth > 1e-6)
      {
        EXPECT_EQ(found, inside) << "at " << x.transpose();
      }
      if (found)
      {
        points.push_back(x);
      }
    }
    EXPECT_EQ(static_cast<int>(points.size()), count);
    return points;
  }

  static std::unique_ptr<Cage> CubeCage, LCage;
  static std::unique_ptr<HarmonicCoordinates> CubeHC, LHC;
  static std::string CubeError, LError;
};
std::unique_ptr<Cage> HarmonicFixture::CubeCage, HarmonicFixture::LCage;
std::unique_ptr<HarmonicCoordinates> HarmonicFixture::CubeHC, HarmonicFixture::LHC;
std::string HarmonicFixture::CubeError, HarmonicFixture::LError;

// ---------------------------------------------------------------------------------------
// 1. Partition of unity.
void ExpectPartitionOfUnity(const HarmonicCoordinates& hc, const std::vector<Vector3d>& points)
{
  const Eigen::MatrixXd& h = hc.NodeCoordinates();
  ASSERT_EQ(h.rows(), hc.Nodes().rows());
  for (Index n = 0; n < h.rows(); ++n)
  {
    ASSERT_NEAR(h.row(n).sum(), 1.0, Tol) << "node " << n;
  }
  for (const Vector3d& x : points)
  {
    VectorXd w;
    ASSERT_TRUE(hc.Evaluate(x, w)) << x.transpose();
    ASSERT_EQ(w.size(), hc.NumberOfCageVertices());
    EXPECT_NEAR(w.sum(), 1.0, Tol) << x.transpose();
  }
}

TEST_F(HarmonicFixture, PartitionOfUnityCube)
{
  EXPECT_EQ(CubeHC->NumberOfCageVertices(), 8);
  ExpectPartitionOfUnity(*CubeHC, CubePoints(500, 1));
}

TEST_F(HarmonicFixture, PartitionOfUnityL)
{
  EXPECT_EQ(LHC->NumberOfCageVertices(), 12);
  ExpectPartitionOfUnity(*LHC, LPoints(*LHC, 500, 2));
}

// ---------------------------------------------------------------------------------------
// 2. Lagrange property: h_i(p_j) = delta_ij, through Evaluate and at the mesh node there.
void ExpectLagrange(const HarmonicCoordinates& hc, const Cage& cage)
{
  const Index k = cage.Vertices.rows();
  for (Index j = 0; j < k; ++j)
  {
    const Vector3d p = cage.Vertices.row(j).transpose();
    VectorXd w;
    ASSERT_TRUE(hc.Evaluate(p, w)) << "cage vertex " << j;
    EXPECT_LE((w - VectorXd::Unit(k, j)).lpNorm<Eigen::Infinity>(), Tol) << "cage vertex " << j;
    // The mesh has a node at every cage vertex (the first nodes are the cage vertices), with
    // the value e_j.
    Index node = -1;
    (hc.Nodes().rowwise() - p.transpose()).rowwise().norm().minCoeff(&node);
    EXPECT_EQ(node, j);
    EXPECT_LE((hc.Nodes().row(node).transpose() - p).norm(), 1e-12);
    EXPECT_LE(
      (hc.NodeCoordinates().row(node).transpose() - VectorXd::Unit(k, j)).lpNorm<Eigen::Infinity>(),
      Tol);
  }
}

TEST_F(HarmonicFixture, LagrangeCube)
{
  ExpectLagrange(*CubeHC, *CubeCage);
}

TEST_F(HarmonicFixture, LagrangeL)
{
  ExpectLagrange(*LHC, *LCage);
}

// ---------------------------------------------------------------------------------------
// 3. Linear precision, sum_j h_j(x) p_j = x, and so affine invariance:
//    sum_j h_j(x) (A p_j + t) = A x + t.
void ExpectLinearPrecision(
  const HarmonicCoordinates& hc, const Cage& cage, const std::vector<Vector3d>& points)
{
  const double size =
    (cage.Vertices.colwise().maxCoeff() - cage.Vertices.colwise().minCoeff()).norm();
  Eigen::Matrix3d a;
  a << 1.3, -0.4, 0.2, 0.5, 0.8, -0.7, -0.1, 0.6, 1.9;
  const Vector3d t(0.3, -2.0, 5.0);
  const MatrixX3d mapped = (cage.Vertices * a.transpose()).rowwise() + t.transpose();
  // At the nodes, then at the points.
  const MatrixX3d nodeImage = hc.NodeCoordinates() * cage.Vertices;
  EXPECT_LE((nodeImage - hc.Nodes()).cwiseAbs().maxCoeff(), Tol * size);
  for (const Vector3d& x : points)
  {
    VectorXd w;
    ASSERT_TRUE(hc.Evaluate(x, w));
    const Vector3d image = cage.Vertices.transpose() * w;
    EXPECT_LE((image - x).norm(), Tol * size) << x.transpose();
    const Vector3d affine = mapped.transpose() * w;
    EXPECT_LE((affine - (a * x + t)).norm(), Tol * size * a.norm()) << x.transpose();
  }
}

TEST_F(HarmonicFixture, LinearPrecisionCube)
{
  ExpectLinearPrecision(*CubeHC, *CubeCage, CubePoints(500, 3));
}

TEST_F(HarmonicFixture, LinearPrecisionL)
{
  ExpectLinearPrecision(*LHC, *LCage, LPoints(*LHC, 500, 4));
}

// ---------------------------------------------------------------------------------------
// 4. Non-negativity inside. The P1 solution obeys a discrete maximum principle when no
//    off-diagonal of the stiffness matrix is positive (no badly obtuse dihedral angles),
//    which TetGen's meshes do not guarantee. Investigated on this L with its caps as fans
//    from the corner at the origin instead (edges meeting at 18 and 27 degrees there): the
//    meshes for EdgeLength 1/6 to 1/40 then have nodes next to that corner at down to about
//    -2e-2 with TetGen's default mesh optimisation, and down to about -2e-3 with the
//    library's (towards dihedral angles of at most 120 degrees). With the caps used here
//    (angles of 45 degrees or more) and the cube, every one of those meshes is non-negative
//    to round-off, so the bound is -1e-9, checked on several meshes.
void ExpectNonNegative(const HarmonicCoordinates& hc, const std::vector<Vector3d>& points)
{
  EXPECT_GE(hc.NodeCoordinates().minCoeff(), -Tol);
  EXPECT_LE(hc.NodeCoordinates().maxCoeff(), 1.0 + Tol);
  for (const Vector3d& x : points)
  {
    VectorXd w;
    ASSERT_TRUE(hc.Evaluate(x, w));
    EXPECT_GE(w.minCoeff(), -Tol) << x.transpose();
  }
}

TEST_F(HarmonicFixture, NonNegativeCube)
{
  ExpectNonNegative(*CubeHC, CubePoints(500, 5));
}

TEST_F(HarmonicFixture, NonNegativeL)
{
  ExpectNonNegative(*LHC, LPoints(*LHC, 500, 6));
}

TEST(Harmonic, NonNegativeOnOtherMeshes)
{
  const Cage cages[2] = { MakeCube(), MakeL() };
  for (const Cage& c : cages)
  {
    for (const double edge : { 1.0 / 6, 1.0 / 8, 1.0 / 12, 1.0 / 16 })
    {
      SCOPED_TRACE("EdgeLength 1/" + std::to_string(std::lround(1.0 / edge)) + ", " +
        std::to_string(c.Vertices.rows()) + " cage vertices");
      HarmonicCoordinates hc;
      ASSERT_EQ(hc.Build(c.Vertices, c.Triangles, WithEdge(edge)), "");
      EXPECT_GE(hc.NodeCoordinates().minCoeff(), -Tol);
    }
  }
}

// The coordinates are not trivially non-negative: a harmonic coordinate of an interior
// point is strictly positive for every cage vertex (strong maximum principle), and so are
// the discrete ones here, away from the boundary. This guards against a solver that
// returned, say, clamped or zero interior values.
TEST_F(HarmonicFixture, PositiveAtCentre)
{
  VectorXd w;
  ASSERT_TRUE(CubeHC->Evaluate(Vector3d(0.5, 0.5, 0.5), w));
  EXPECT_GT(w.minCoeff(), 0.01);
  ASSERT_TRUE(LHC->Evaluate(Vector3d(0.5, 0.5, 0.5), w));
  EXPECT_GT(w.minCoeff(), 0.0);
}

// ---------------------------------------------------------------------------------------
// 5. Boundary values: on a cage face, the weights are the face's barycentric coordinates.
void ExpectBoundaryValues(const HarmonicCoordinates& hc, const Cage& cage, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Index k = cage.Vertices.rows();
  for (Index f = 0; f < cage.Triangles.rows(); ++f)
  {
    for (int s = 0; s < 20; ++s)
    {
      double b1 = u(rng), b2 = u(rng);
      if (b1 + b2 > 1.0)
      {
        b1 = 1.0 - b1;
        b2 = 1.0 - b2;
      }
      const double bary[3] = { 1.0 - b1 - b2, b1, b2 };
      Vector3d x = Vector3d::Zero();
      VectorXd expected = VectorXd::Zero(k);
      for (int c = 0; c < 3; ++c)
      {
        x += bary[c] * cage.Vertices.row(cage.Triangles(f, c)).transpose();
        expected[cage.Triangles(f, c)] += bary[c];
      }
      VectorXd w;
      ASSERT_TRUE(hc.Evaluate(x, w)) << "face " << f << " at " << x.transpose();
      EXPECT_LE((w - expected).lpNorm<Eigen::Infinity>(), Tol)
        << "face " << f << " at " << x.transpose();
    }
  }
}

TEST_F(HarmonicFixture, BoundaryValuesCube)
{
  ExpectBoundaryValues(*CubeHC, *CubeCage, 7);
}

TEST_F(HarmonicFixture, BoundaryValuesL)
{
  ExpectBoundaryValues(*LHC, *LCage, 8);
}

// ---------------------------------------------------------------------------------------
// 8. Discrete harmonicity, checked independently of the library's assembly: the P1
//    stiffness matrix assembled here (K_ab = vol grad(lambda_a) . grad(lambda_b)) applied to
//    the node values vanishes at the interior nodes (those on no boundary face), and it does
//    not at the boundary nodes, so that the check can tell them apart.
void ExpectDiscreteHarmonic(const HarmonicCoordinates& hc)
{
  const MatrixX3d& nodes = hc.Nodes();
  const Eigen::MatrixX4i& tets = hc.Tetrahedra();
  const Index n = nodes.rows();
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<std::vector<int>> faces;
  for (Index t = 0; t < tets.rows(); ++t)
  {
    Eigen::Matrix4d m;
    for (int a = 0; a < 4; ++a)
    {
      m.col(a) << nodes.row(tets(t, a)).transpose(), 1.0;
    }
    // lambda = m^-1 [x; 1], so grad(lambda_a) is row a of m^-1, first three columns.
    const Eigen::Matrix4d inv = m.inverse();
    const double volume = std::abs(m.determinant()) / 6.0;
    ASSERT_GT(volume, 0.0);
    const Eigen::Matrix<double, 4, 3> g = inv.leftCols<3>();
    const Eigen::Matrix4d local = volume * g * g.transpose();
    for (int a = 0; a < 4; ++a)
    {
      for (int b = 0; b < 4; ++b)
      {
        entries.emplace_back(tets(t, a), tets(t, b), local(a, b));
      }
      std::vector<int> face;
      for (int c = 0; c < 4; ++c)
      {
        if (c != a)
        {
          face.push_back(tets(t, c));
        }
      }
      std::sort(face.begin(), face.end());
      faces.push_back(face);
    }
  }
  Eigen::SparseMatrix<double> k(n, n);
  k.setFromTriplets(entries.begin(), entries.end());
  std::sort(faces.begin(), faces.end());
  std::vector<char> boundary(n, 0);
  for (std::size_t i = 0; i < faces.size(); ++i)
  {
    const bool shared =
      (i > 0 && faces[i] == faces[i - 1]) || (i + 1 < faces.size() && faces[i] == faces[i + 1]);
    if (!shared)
    {
      for (int c : faces[i])
      {
        boundary[c] = 1;
      }
    }
  }
  const Eigen::MatrixXd residual = k * hc.NodeCoordinates();
  const double scale = k.coeffs().cwiseAbs().maxCoeff();
  double interiorMax = 0.0, boundaryMax = 0.0;
  int interior = 0;
  for (Index i = 0; i < n; ++i)
  {
    const double r = residual.row(i).cwiseAbs().maxCoeff();
    if (boundary[i])
    {
      boundaryMax = std::max(boundaryMax, r);
    }
    else
    {
      interiorMax = std::max(interiorMax, r);
      ++interior;
    }
  }
  EXPECT_GT(interior, 0);
  EXPECT_LE(interiorMax, 1e-10 * scale);
  EXPECT_GT(boundaryMax, 1e-3 * scale);
}

TEST_F(HarmonicFixture, DiscreteHarmonicCube)
{
  ExpectDiscreteHarmonic(*CubeHC);
}

TEST_F(HarmonicFixture, DiscreteHarmonicL)
{
  ExpectDiscreteHarmonic(*LHC);
}

// A tetrahedron cage: its barycentric coordinates are linear, so harmonic with the right
// boundary values, and P1 reproduces them exactly.
TEST(Harmonic, TetrahedronCageGivesBarycentrics)
{
  Cage c;
  c.Vertices.resize(4, 3);
  c.Vertices << 0.1, 0.2, -0.3, 2.0, 0.1, 0.0, 0.4, 1.7, 0.2, 0.6, 0.5, 1.5;
  c.Triangles.resize(4, 3);
  c.Triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  HarmonicCoordinates hc;
  ASSERT_EQ(hc.Build(c.Vertices, c.Triangles, WithEdge(1.0 / 10)), "");
  EXPECT_GT(hc.Nodes().rows(), 4); // refined, so that the check is not trivial
  Eigen::Matrix4d m;
  for (int a = 0; a < 4; ++a)
  {
    m.col(a) << c.Vertices.row(a).transpose(), 1.0;
  }
  const Eigen::Matrix4d inv = m.inverse();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < 200; ++s)
  {
    Vector4d b(u(rng), u(rng), u(rng), u(rng));
    b /= b.sum();
    const Vector3d x = c.Vertices.transpose() * b;
    VectorXd w;
    ASSERT_TRUE(hc.Evaluate(x, w));
    const Vector4d expected = inv * Vector4d(x.x(), x.y(), x.z(), 1.0);
    EXPECT_LE((w - expected).lpNorm<Eigen::Infinity>(), Tol);
  }
}

// A vertex that no triangle uses gets a zero coordinate and does not change the mesh (its
// size is relative to the bounding box of the vertices the triangles use).
TEST(Harmonic, UnusedVertex)
{
  const Cage cube = MakeCube();
  Cage extra = cube;
  extra.Vertices.conservativeResize(9, 3);
  extra.Vertices.row(8) << 10.0, -7.0, 3.0;
  HarmonicCoordinates plain, withExtra;
  ASSERT_EQ(plain.Build(cube.Vertices, cube.Triangles, WithEdge(1.0 / 10)), "");
  ASSERT_EQ(withExtra.Build(extra.Vertices, extra.Triangles, WithEdge(1.0 / 10)), "");
  EXPECT_EQ(withExtra.NumberOfCageVertices(), 9);
  EXPECT_EQ(withExtra.Tetrahedra().rows(), plain.Tetrahedra().rows());
  EXPECT_EQ(withExtra.NodeCoordinates().col(8).cwiseAbs().maxCoeff(), 0.0);
  VectorXd w, w8;
  ASSERT_TRUE(plain.Evaluate(Vector3d(0.3, 0.6, 0.2), w));
  ASSERT_TRUE(withExtra.Evaluate(Vector3d(0.3, 0.6, 0.2), w8));
  ASSERT_EQ(w8.size(), 9);
  EXPECT_LE((w8.head(8) - w).lpNorm<Eigen::Infinity>(), Tol);
  EXPECT_EQ(w8[8], 0.0);
}

// ---------------------------------------------------------------------------------------
// 6. Convergence under refinement, for the non-convex cage, against a fine reference.
TEST(Harmonic, ConvergenceL)
{
  const Cage c = MakeL();
  HarmonicCoordinates reference;
  ASSERT_EQ(reference.Build(c.Vertices, c.Triangles, WithEdge(1.0 / 40)), "");
  const double edges[3] = { 1.0 / 6, 1.0 / 12, 1.0 / 24 };
  std::vector<HarmonicCoordinates> meshes(3);
  for (int i = 0; i < 3; ++i)
  {
    ASSERT_EQ(meshes[i].Build(c.Vertices, c.Triangles, WithEdge(edges[i])), "");
  }
  // Sample points found by all the meshes (the meshes all fill the same L).
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> points;
  while (points.size() < 400)
  {
    const Vector3d x(2 * u(rng), 2 * u(rng), u(rng));
    Vector4d bary;
    bool all = reference.Locate(x, bary) >= 0;
    for (const HarmonicCoordinates& m : meshes)
    {
      all = all && m.Locate(x, bary) >= 0;
    }
    if (all)
    {
      points.push_back(x);
    }
  }
  double errors[3];
  for (int i = 0; i < 3; ++i)
  {
    errors[i] = 0.0;
    for (const Vector3d& x : points)
    {
      VectorXd w, wRef;
      ASSERT_TRUE(meshes[i].Evaluate(x, w));
      ASSERT_TRUE(reference.Evaluate(x, wRef));
      errors[i] = std::max(errors[i], (w - wRef).lpNorm<Eigen::Infinity>());
    }
  }
  const std::string trace = "errors for EdgeLength 1/6, 1/12, 1/24: " + std::to_string(errors[0]) +
    ", " + std::to_string(errors[1]) + ", " + std::to_string(errors[2]);
  SCOPED_TRACE(trace);
  RecordProperty("MaxErrors", trace);
  EXPECT_GT(errors[0], 0.0);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(2.0 * errors[2], errors[0]);
}

// ---------------------------------------------------------------------------------------
// 7. Errors and point location outside.
TEST(Harmonic, EmptyCage)
{
  HarmonicCoordinates hc;
  EXPECT_NE(hc.Build(MatrixX3d(0, 3), MatrixX3i(0, 3)), "");
  const Cage cube = MakeCube();
  EXPECT_NE(hc.Build(cube.Vertices, MatrixX3i(0, 3)), "");
  EXPECT_NE(hc.Build(MatrixX3d(0, 3), cube.Triangles), "");
  Vector4d bary;
  EXPECT_EQ(hc.Locate(Vector3d(0.5, 0.5, 0.5), bary), -1);
  VectorXd w;
  EXPECT_FALSE(hc.Evaluate(Vector3d(0.5, 0.5, 0.5), w));
}

TEST(Harmonic, BadInput)
{
  Cage cube = MakeCube();
  HarmonicCoordinates hc;
  {
    MatrixX3i t = cube.Triangles;
    t(3, 1) = 8; // out of range
    const std::string msg = hc.Build(cube.Vertices, t);
    EXPECT_NE(msg.find("vertex 8"), std::string::npos) << msg;
    t(3, 1) = -1;
    EXPECT_NE(hc.Build(cube.Vertices, t), "");
  }
  {
    // An open cage (one triangle missing).
    const MatrixX3i t = cube.Triangles.topRows(11);
    const std::string msg = hc.Build(cube.Vertices, t);
    EXPECT_NE(msg.find("closed"), std::string::npos) << msg;
  }
  {
    MatrixX3d v = cube.Vertices;
    v(2, 1) = std::nan("");
    EXPECT_NE(hc.Build(v, cube.Triangles), "");
  }
  EXPECT_NE(hc.Build(cube.Vertices, cube.Triangles, WithEdge(0.0)), "");
  EXPECT_NE(hc.Build(cube.Vertices, cube.Triangles, WithEdge(1e-5)), ""); // far too many tets
  HarmonicCoordinatesOptions o;
  o.RadiusEdgeRatio = 0.5;
  EXPECT_NE(hc.Build(cube.Vertices, cube.Triangles, o), "");
  // A failed Build leaves nothing behind.
  EXPECT_EQ(hc.Nodes().rows(), 0);
  VectorXd w;
  EXPECT_FALSE(hc.Evaluate(Vector3d(0.5, 0.5, 0.5), w));
}

TEST(Harmonic, SelfIntersectingCages)
{
  HarmonicCoordinates hc;
  // The cube with vertex 7 = (1, 1, 1) pushed through the opposite (bottom) face.
  Cage cube = MakeCube();
  cube.Vertices.row(7) << 0.5, 0.5, -0.5;
  std::string msg = hc.Build(cube.Vertices, cube.Triangles);
  EXPECT_NE(msg.find("TetGen"), std::string::npos) << msg;
  EXPECT_NE(msg.find("intersects itself"), std::string::npos) << msg;
  EXPECT_EQ(hc.Tetrahedra().rows(), 0);

  // Two overlapping tetrahedra, sharing no vertices, as one "cage".
  Cage two;
  two.Vertices.resize(8, 3);
  two.Vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2, 0.2, 0.2, 1.2, 0.2, 0.2, 0.2, 1.2, 0.2,
    0.2, 0.2, 1.2;
  two.Triangles.resize(8, 3);
  two.Triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 4, 6, 5, 4, 5, 7, 4, 7, 6, 5, 6, 7;
  msg = hc.Build(two.Vertices, two.Triangles);
  EXPECT_NE(msg.find("TetGen"), std::string::npos) << msg;
  EXPECT_NE(msg.find("intersects itself"), std::string::npos) << msg;

  // The same cage, rebuilt after the errors, works.
  const Cage good = MakeCube();
  EXPECT_EQ(hc.Build(good.Vertices, good.Triangles, WithEdge(1.0 / 8)), "");
  EXPECT_GT(hc.Tetrahedra().rows(), 0);
}

TEST_F(HarmonicFixture, OutsidePoints)
{
  const Vector3d outside[] = { Vector3d(-0.5, 0.5, 0.5), Vector3d(0.5, 0.5, 1.0 + 1e-6),
    Vector3d(3, 3, 3), Vector3d(0.5, 0.5, std::nan("")) };
  for (const Vector3d& x : outside)
  {
    Vector4d bary;
    EXPECT_EQ(CubeHC->Locate(x, bary), -1) << x.transpose();
    VectorXd w = VectorXd::Constant(3, 42.0);
    EXPECT_FALSE(CubeHC->Evaluate(x, w)) << x.transpose();
    EXPECT_EQ(w, VectorXd::Constant(3, 42.0)); // untouched
  }
  // Inside the L's bounding box but in its notch (x > 1, y > 1).
  const Vector3d notch[] = { Vector3d(1.5, 1.5, 0.5), Vector3d(1.01, 1.01, 0.5),
    Vector3d(1.9, 1.2, 0.1), Vector3d(1.0 + 1e-6, 1.5, 0.5) };
  for (const Vector3d& x : notch)
  {
    Vector4d bary;
    EXPECT_EQ(LHC->Locate(x, bary), -1) << x.transpose();
    VectorXd w;
    EXPECT_FALSE(LHC->Evaluate(x, w)) << x.transpose();
  }
  // ... and just inside, across the notch's walls and at the re-entrant edge.
  const Vector3d inside[] = { Vector3d(1.0 - 1e-6, 1.5, 0.5), Vector3d(1.5, 1.0 - 1e-6, 0.5),
    Vector3d(1.0, 1.0, 0.5), Vector3d(1.0, 1.5, 0.5) };
  for (const Vector3d& x : inside)
  {
    Vector4d bary;
    const int t = LHC->Locate(x, bary);
    ASSERT_GE(t, 0) << x.transpose();
    EXPECT_GE(bary.minCoeff(), -1e-9);
    EXPECT_NEAR(bary.sum(), 1.0, 1e-12);
    // The barycentric coordinates reproduce x in the returned tetrahedron.
    Vector3d y = Vector3d::Zero();
    for (int c = 0; c < 4; ++c)
    {
      y += bary[c] * LHC->Nodes().row(LHC->Tetrahedra()(t, c)).transpose();
    }
    EXPECT_LE((y - x).norm(), 1e-12);
  }
}

// Evaluate is const and thread-safe: concurrent calls agree with serial ones.
TEST_F(HarmonicFixture, ConcurrentEvaluate)
{
  const std::vector<Vector3d> points = LPoints(*LHC, 400, 11);
  std::vector<VectorXd> serial(points.size()), parallel(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    ASSERT_TRUE(LHC->Evaluate(points[i], serial[i]));
  }
  std::vector<std::thread> threads;
  const std::size_t numThreads = 4;
  for (std::size_t t = 0; t < numThreads; ++t)
  {
    threads.emplace_back(
      [&, t]()
      {
        for (std::size_t i = t; i < points.size(); i += numThreads)
        {
          LHC->Evaluate(points[i], parallel[i]);
        }
      });
  }
  for (std::thread& th : threads)
  {
    th.join();
  }
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    EXPECT_EQ(serial[i], parallel[i]);
  }
}

} // namespace

TEST(HarmonicCoordinatesBuild, ProgressRisesAndFalseStopsTheBuildLeavingItEmpty)
{
  const Cage cube = MakeCube();
  HarmonicCoordinatesOptions options;
  std::vector<double> seen;
  options.Progress = [&seen](double f)
  {
    seen.push_back(f);
    return true;
  };
  HarmonicCoordinates full;
  ASSERT_EQ(full.Build(cube.Vertices, cube.Triangles, options), "");
  ASSERT_GT(
    seen.size(), static_cast<std::size_t>(cube.Vertices.rows())); // one per cage vertex at least
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);

  // Stopped during the solves (past 0.6): "aborted", and nothing is kept.
  options.Progress = [](double f) { return f < 0.7; };
  HarmonicCoordinates stopped;
  EXPECT_EQ(stopped.Build(cube.Vertices, cube.Triangles, options), "aborted");
  EXPECT_EQ(stopped.Nodes().rows(), 0);
  EXPECT_EQ(stopped.NumberOfCageVertices(), 0);
}
