// Unit tests for deform::PolyhedronMeasure / PolygonMeasure / PolylineMeasure (the
// cell-quality guard). References: closed-form volumes and areas, det A for affine maps.
// The hexahedron's faces are written here (VTK's point order, outward normals), so the
// test shares no table with the filter (which asks VTK's cells for theirs).
#include "CellMeasures.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

namespace
{
using deform::CellMeasure;

const std::size_t HexFaceSizes[6] = { 4, 4, 4, 4, 4, 4 };
const long long HexFaces[24] = { 0, 4, 7, 3, 1, 2, 6, 5, 0, 1, 5, 4, 3, 7, 6, 2, 0, 3, 2, 1, 4, 5,
  6, 7 };

std::vector<double> UnitCube()
{
  return { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
}

std::vector<double> Affine(const std::vector<double>& p, const Eigen::Matrix3d& A)
{
  std::vector<double> q(p.size());
  for (std::size_t i = 0; i < p.size(); i += 3)
  {
    const Eigen::Vector3d y =
      A * Eigen::Vector3d(p[i], p[i + 1], p[i + 2]) + Eigen::Vector3d(0.3, -2.0, 1.5);
    q[i] = y[0];
    q[i + 1] = y[1];
    q[i + 2] = y[2];
  }
  return q;
}

TEST(CellMeasures, HexahedronVolumeAndAffineRatioIsTheDeterminant)
{
  const auto rest = UnitCube();
  Eigen::Matrix3d A;
  A << 1.2, 0.3, 0.0, -0.1, 0.8, 0.2, 0.05, 0.0, 1.5;
  const CellMeasure m =
    deform::PolyhedronMeasure(rest.data(), Affine(rest, A).data(), 8, 6, HexFaceSizes, HexFaces);
  EXPECT_NEAR(m.Rest, 1.0, 1e-14);
  EXPECT_NEAR(m.Ratio(), A.determinant(), 1e-13);
  EXPECT_FALSE(m.Folded);
}

TEST(CellMeasures, AReflectionInvertsTheHexahedron)
{
  const auto rest = UnitCube();
  const Eigen::Matrix3d A = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  const CellMeasure m =
    deform::PolyhedronMeasure(rest.data(), Affine(rest, A).data(), 8, 6, HexFaceSizes, HexFaces);
  EXPECT_NEAR(m.Ratio(), -1.0, 1e-14);
  EXPECT_TRUE(m.Folded);
}

TEST(CellMeasures, ACornerPushedThroughFoldsTheCellWhileItsVolumeStaysPositive)
{
  const auto rest = UnitCube();
  auto moved = rest;
  // Corner 6 (1, 1, 1) pushed to (0.2, 0.2, 0.2), inside, past the cube's centre.
  moved[18] = moved[19] = moved[20] = 0.2;
  const CellMeasure m =
    deform::PolyhedronMeasure(rest.data(), moved.data(), 8, 6, HexFaceSizes, HexFaces);
  EXPECT_GT(m.Ratio(), 0.0);
  EXPECT_TRUE(m.Folded);
  // A mild push keeps it valid.
  moved[18] = moved[19] = moved[20] = 0.9;
  EXPECT_FALSE(
    deform::PolyhedronMeasure(rest.data(), moved.data(), 8, 6, HexFaceSizes, HexFaces).Folded);
}

TEST(CellMeasures, FaceOrientationDoesNotChangeTheRatio)
{
  // The same faces wound inwards: both volumes change sign, the ratio does not.
  long long inward[24];
  for (int f = 0; f < 6; ++f)
  {
    for (int i = 0; i < 4; ++i)
    {
      inward[4 * f + i] = HexFaces[4 * f + 3 - i];
    }
  }
  const auto rest = UnitCube();
  Eigen::Matrix3d A;
  A << 2.0, 0.1, 0.0, 0.0, 0.5, 0.0, 0.0, 0.3, 1.0;
  const auto moved = Affine(rest, A);
  const CellMeasure m =
    deform::PolyhedronMeasure(rest.data(), moved.data(), 8, 6, HexFaceSizes, inward);
  EXPECT_NEAR(m.Rest, -1.0, 1e-14);
  EXPECT_NEAR(m.Ratio(), A.determinant(), 1e-13);
  EXPECT_FALSE(m.Folded);
}

TEST(CellMeasures, TetrahedronMatchesTheTripleProduct)
{
  const std::vector<double> rest = { 0, 0, 0, 2, 0, 0, 0, 1, 0, 0.2, 0.1, 3 };
  const std::size_t sizes[4] = { 3, 3, 3, 3 };
  const long long faces[12] = { 0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 2, 1 };
  auto moved = rest;
  moved[9] = 0.5;   // move the apex
  moved[11] = -1.0; // through the base: inverted
  auto volume = [](const std::vector<double>& p)
  {
    const Eigen::Vector3d a(p[0], p[1], p[2]), b(p[3], p[4], p[5]), c(p[6], p[7], p[8]),
      d(p[9], p[10], p[11]);
    return (b - a).cross(c - a).dot(d - a) / 6.0;
  };
  const CellMeasure m = deform::PolyhedronMeasure(rest.data(), moved.data(), 4, 4, sizes, faces);
  EXPECT_NEAR(std::abs(m.Rest), std::abs(volume(rest)), 1e-14);
  EXPECT_NEAR(m.Ratio(), volume(moved) / volume(rest), 1e-13);
  EXPECT_LT(m.Ratio(), 0.0);
  EXPECT_TRUE(m.Folded);
}

TEST(CellMeasures, PolygonAreaIsSignedByItsNormalsSide)
{
  // A non-convex L-shaped hexagon in the plane z = 1, area 3.
  const std::vector<double> rest = { 0, 0, 1, 2, 0, 1, 2, 1, 1, 1, 1, 1, 1, 2, 1, 0, 2, 1 };
  const long long corners[6] = { 0, 1, 2, 3, 4, 5 };
  Eigen::Matrix3d A;
  A << 1.5, 0.2, 0.0, -0.3, 0.7, 0.0, 0.0, 0.0, 1.0;
  const CellMeasure m = deform::PolygonMeasure(rest.data(), Affine(rest, A).data(), 6, corners);
  EXPECT_NEAR(m.Rest, 3.0, 1e-14);
  const double det2 = A.topLeftCorner<2, 2>().determinant();
  EXPECT_NEAR(m.Ratio(), det2, 1e-13);
  EXPECT_FALSE(m.Folded);
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  const CellMeasure f =
    deform::PolygonMeasure(rest.data(), Affine(rest, mirror).data(), 6, corners);
  EXPECT_NEAR(f.Ratio(), -1.0, 1e-14);
  EXPECT_TRUE(f.Folded);
}

TEST(CellMeasures, PolylineLengthsAndDegenerateCells)
{
  const std::vector<double> rest = { 0, 0, 0, 3, 4, 0, 3, 4, 2 };
  const std::vector<double> moved = { 0, 0, 0, 6, 8, 0, 6, 8, 4 };
  const long long corners[3] = { 0, 1, 2 };
  const CellMeasure l = deform::PolylineMeasure(rest.data(), moved.data(), 3, corners);
  EXPECT_NEAR(l.Rest, 7.0, 1e-14);
  EXPECT_NEAR(l.Ratio(), 2.0, 1e-14);
  EXPECT_FALSE(l.Folded);
  // A polygon of zero area at rest: ratio 1, not folded.
  const std::vector<double> line = { 0, 0, 0, 1, 0, 0, 2, 0, 0 };
  const CellMeasure z = deform::PolygonMeasure(line.data(), moved.data(), 3, corners);
  EXPECT_EQ(z.Ratio(), 1.0);
  EXPECT_FALSE(z.Folded);
}
} // namespace

namespace
{
TEST(CellMeasures, ARotatedQuadKeepsItsAreaAndAFoldedOneIsFound)
{
  const std::vector<double> rest = { 0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0 };
  const long long corners[4] = { 0, 1, 2, 3 };
  // Turned 60 degrees about x: same area, not folded.
  const double c = 0.5, s = std::sqrt(3.0) / 2.0;
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  const CellMeasure m = deform::PolygonMeasure(rest.data(), Affine(rest, R).data(), 4, corners);
  EXPECT_NEAR(m.Ratio(), 1.0, 1e-14);
  EXPECT_FALSE(m.Folded);
  // Corner 2 pulled across the diagonal 1-3 (a bow tie-like fold): folded.
  auto moved = rest;
  moved[6] = -0.5;
  moved[7] = -0.5;
  EXPECT_TRUE(deform::PolygonMeasure(rest.data(), moved.data(), 4, corners).Folded);
}
} // namespace

namespace
{
TEST(CellMeasures, TheRatioDoesNotDependOnTheUnitsAndStaysFinite)
{
  Eigen::Matrix3d A;
  A << 1.2, 0.3, 0.0, -0.1, 0.8, 0.2, 0.05, 0.0, 1.5;
  for (double scale : { 1e-200, 1.0, 1e200 })
  {
    auto rest = UnitCube();
    for (double& v : rest)
    {
      v *= scale;
    }
    std::vector<double> linear(rest.size());
    for (std::size_t i = 0; i < rest.size(); i += 3)
    {
      const Eigen::Vector3d y = A * Eigen::Vector3d(rest[i], rest[i + 1], rest[i + 2]);
      linear[i] = y[0];
      linear[i + 1] = y[1];
      linear[i + 2] = y[2];
    }
    const CellMeasure m =
      deform::PolyhedronMeasure(rest.data(), linear.data(), 8, 6, HexFaceSizes, HexFaces);
    EXPECT_NEAR(m.Ratio(), A.determinant(), 1e-12) << scale;
    EXPECT_FALSE(m.Folded) << scale;
  }
  // Blown up by 1e300: the largest double, not infinity.
  const auto rest = UnitCube();
  auto huge = rest;
  for (double& v : huge)
  {
    v *= 1e300;
  }
  const CellMeasure m =
    deform::PolyhedronMeasure(rest.data(), huge.data(), 8, 6, HexFaceSizes, HexFaces);
  EXPECT_EQ(m.Ratio(), std::numeric_limits<double>::max());
}
} // namespace
