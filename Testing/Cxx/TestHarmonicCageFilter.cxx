// vtkCageDeformation's harmonic coordinates at the filter level: identity, affine precision
// (inside, and outside through mean value coordinates), interpolation of the cage, partition
// of unity and non-negativity (diagnostics, against MVC on a non-convex cage), continuity
// across the cage, convergence with the mesh resolution, storage, bind reuse, a
// self-intersecting cage, and composite inputs. A convex (cube) and a non-convex (L-shaped
// prism) cage; every expected value is analytic or computed independently of the filter.
// Every test is skipped in a build without TetGen.
#include "CageTestUtilities.h"
#include "DeformTestUtilities.h"
#include "vtkCageDeformation.h"
#include "vtkCallbackCommand.h"

#include "vtkCellArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

using deformtest::MessageObserver;
using namespace cagetest;

namespace
{
// --- Geometry helpers (after TestCageCoordinatesFilter.cxx) ------------------------------

// Whether (x, y) is inside the L-shaped polygon [0,2]x[0,1] U [0,1]x[0,2] by at least m.
bool InsideL(double x, double y, double m = 0.0)
{
  return x > m && y > m && x < 2 - m && y < 2 - m && (x < 1 - m || y < 1 - m);
}

// A non-convex cage: the L-shaped polygon extruded over z in [0, 1] (12 vertices, 20
// triangles, the re-entrant edge at x = y = 1), oriented outward. The caps are fanned from
// the re-entrant corner (1, 1), from which the L is star-shaped: four right isosceles
// triangles, none thin (TetGen's mesh quality near the cage, and so the discrete maximum
// principle, depends on it).
vtkSmartPointer<vtkPolyData> LPrism()
{
  const double L[6][2] = { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } }; // CCW
  Points x;
  for (int z = 0; z < 2; ++z)
  {
    for (const auto& c : L)
    {
      x.emplace_back(c[0], c[1], z);
    }
  }
  Polys tris;
  const vtkIdType corner = 3;
  for (vtkIdType k = 0; k < 4; ++k)
  {
    const vtkIdType a = (corner + 1 + k) % 6, b = (corner + 2 + k) % 6;
    tris.push_back({ 6 + corner, 6 + a, 6 + b }); // top, +z
    tris.push_back({ corner, b, a });             // bottom, -z
  }
  // Sides: edge a -> b of the CCW polygon, outward to its right.
  for (vtkIdType a = 0; a < 6; ++a)
  {
    const vtkIdType b = (a + 1) % 6;
    tris.push_back({ a, b, b + 6 });
    tris.push_back({ a, b + 6, a + 6 });
  }
  return MakePolyData(x, tris);
}

// Random points inside the L prism, at least `margin` from its boundary.
Points InL(int n, double margin, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 2), w(margin, 1 - margin);
  Points x;
  while (static_cast<int>(x.size()) < n)
  {
    const double a = u(rng), b = u(rng);
    const double c = w(rng);
    if (InsideL(a, b, margin))
    {
      x.emplace_back(a, b, c);
    }
  }
  return x;
}

// Random points outside the L prism: in its notch (inside its bounding box), and around it.
Points OutsideL(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> notch(1.05, 1.95), z(0.05, 0.95), around(-1.5, 3.5);
  Points x;
  for (int i = 0; i < n; ++i)
  {
    if (i % 2 == 0)
    {
      x.emplace_back(notch(rng), notch(rng), z(rng));
    }
    else
    {
      Eigen::Vector3d p(around(rng), around(rng), around(rng) - 1.0);
      // Push it off the prism [0,2]^2 x [0,1] enlarged by 0.05: above or below it.
      if (p[0] > -0.05 && p[0] < 2.05 && p[1] > -0.05 && p[1] < 2.05)
      {
        p[2] = p[2] > 0.5 ? 1.1 + std::abs(p[2]) : -0.1 - std::abs(p[2]);
      }
      x.push_back(p);
    }
  }
  return x;
}

// Largest distance between the output points [first, first + expected.size()) and the
// expected ones.
double MaxError(vtkPointSet* out, const Points& expected, std::size_t first = 0)
{
  EXPECT_GE(out->GetNumberOfPoints(), static_cast<vtkIdType>(first + expected.size()));
  double worst = 0;
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    const vtkIdType id = static_cast<vtkIdType>(first + i);
    if (id >= out->GetNumberOfPoints())
    {
      return std::numeric_limits<double>::infinity();
    }
    Eigen::Vector3d y;
    out->GetPoint(id, y.data());
    worst = std::max(worst, (y - expected[i]).norm());
  }
  return worst;
}

// A filter with its messages captured, harmonic by default.
struct Deformer
{
  vtkNew<vtkCageDeformation> Filter;
  vtkNew<MessageObserver> Messages;
  Deformer(vtkDataObject* input, vtkPolyData* rest, vtkPolyData* deformed,
    double edgeLength = 1.0 / 24.0, bool doublePrecision = false,
    int type = vtkCageDeformation::HARMONIC)
  {
    this->Messages->Watch(this->Filter);
    this->Filter->SetCoordinates(type);
    this->Filter->SetHarmonicEdgeLength(edgeLength);
    this->Filter->SetDoublePrecisionCoordinates(doublePrecision);
    this->Filter->SetInputData(0, input);
    this->Filter->SetInputData(1, rest);
    if (deformed)
    {
      this->Filter->SetInputData(2, deformed);
    }
  }
  vtkPointSet* Update()
  {
    this->Filter->Update();
    return vtkPointSet::SafeDownCast(this->Filter->GetOutputDataObject(0));
  }
};

// A general (non-similarity) affine map.
Eigen::Vector3d Affine(const Eigen::Vector3d& p)
{
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.2, 0.05, 0.8, 0.4, -0.25, 0.2, 1.4;
  return A * p + Eigen::Vector3d(0.3, -0.4, 0.5);
}

const char* Name(vtkPolyData* cage)
{
  return cage->GetNumberOfPoints() == 8 ? "cube" : "L";
}
} // namespace

// 1. The rest cage as the deformed one, or no deformed cage but the diagnostics on (the
// output is then computed): the input points come back, inside and outside the cage.
TEST(HarmonicCageFilter, IdentityGivesTheInputBack)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  for (auto rest : { Cube(), LPrism() })
  {
    ASSERT_GT(SignedVolume(rest), 0) << "the test cages are oriented outward";
    const bool cube = rest->GetNumberOfPoints() == 8;
    auto input = PointCloud(cube ? Concat(InCube(200, 0.97, 1), OutsideCube(30, 1.1, 2.5, 2))
                                 : Concat(InL(200, 0.02, 1), OutsideL(20, 2)));
    // x + sum_j w_j (p'_j - p_j) with p' = p: exact (the README's claim).
    auto copy = vtkSmartPointer<vtkPolyData>::New();
    copy->DeepCopy(rest);
    Deformer same(input, rest, copy);
    EXPECT_EQ(deformtest::MaxPointDistance(same.Update(), input), 0.0) << Name(rest);
    EXPECT_EQ(same.Update()->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_EQ(same.Filter->GetBindCount(), 1);
    EXPECT_TRUE(same.Messages->Errors.empty());

    Deformer diagnostics(input, rest, nullptr);
    diagnostics.Filter->ComputeDiagnosticsOn();
    vtkPointSet* out = diagnostics.Update();
    EXPECT_EQ(diagnostics.Filter->GetBindCount(), 1) << "the output was computed, not passed";
    ASSERT_NE(out->GetPointData()->GetArray("CageWeightSum"), nullptr);
    ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_EQ(deformtest::MaxPointDistance(out, input), 0.0) << Name(rest);
    EXPECT_TRUE(diagnostics.Messages->Errors.empty());
  }
}

// 2. Affine precision. P1 elements reproduce linear functions, so the harmonic coordinates
// reproduce an affine map of the cage inside it; outside, mean value coordinates do too.
// Precision: a point inside is stored as its tetrahedron and 4 barycentric coordinates, in
// float by default, so its displacement sum_c b_c d_c carries the float rounding of b_c
// (relative 6e-8) times the mesh nodes' displacements (of the cage's size here): 1-2e-8 of
// the cage's size measured, bound by 1e-6 (as the MVC table's float rows outside). With
// DoublePrecisionCoordinates the barycentric coordinates are doubles (36 bytes a point)
// and what is left is the round-off of TetGen's nodes, the linear solve and the MVC sums:
// measured 4e-15 inside and 1e-12 outside, bound by 1e-9.
TEST(HarmonicCageFilter, AffineMapsAreReproducedInsideAndOutside)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    const Points inside = cube ? InCube(300, 0.99, 3) : InL(300, 0.01, 3);
    const Points outside = cube ? OutsideCube(40, 1.05, 3.0, 4) : OutsideL(40, 4);
    auto input = PointCloud(Concat(inside, outside));
    auto deformed = Moved(rest, Affine);
    const double size = Diagonal(rest);
    for (bool dbl : { false, true })
    {
      Deformer d(input, rest, deformed, 1.0 / 24.0, dbl);
      vtkPointSet* out = d.Update();
      ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
      const double in = MaxError(out, Apply(inside, Affine));
      const double outErr = MaxError(out, Apply(outside, Affine), inside.size());
      EXPECT_LT(in, (dbl ? 1e-9 : 1e-6) * size)
        << Name(rest) << (dbl ? " double" : " float") << " inside";
      EXPECT_LT(outErr, (dbl ? 1e-9 : 1e-6) * size)
        << Name(rest) << (dbl ? " double" : " float") << " outside";
      EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()))
        << Name(rest);
      EXPECT_TRUE(AnyContains(d.Messages->Warnings, "outside")) << Name(rest);
      EXPECT_TRUE(d.Messages->Errors.empty());
    }
  }
}

// 2b. With normals to carry and JacobianDeterminant on, J inside is each tetrahedron's
// (where the interpolated map is linear; nothing more is stored) and outside comes from the
// gradients of the mean value rows, stored at the bind. An affine map of the cage is
// reproduced, so J = A: det J = det A and the normals are cof(A) n. Tolerance: the nodes'
// displacements solve to 1e-12 and TetGen's tetrahedra are not slivers (edge ratios below
// 100), so J inside is exact to 1e-9; outside, float rows of gradients of order 1 round to
// 1e-7 (double: 1e-12). For a random cage, inside J is constant per tetrahedron and agrees
// with the finite differences of the map away from the tetrahedra's faces only, so the
// unstored path is not compared there; the outside rows are.
TEST(HarmonicCageFilter, JacobiansOfAffineMapsInsideAndOutside)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.2, 0.05, 0.8, 0.4, -0.25, 0.2, 1.4;
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    const Points inside = cube ? InCube(200, 0.99, 5) : InL(200, 0.01, 5);
    const Points outside = cube ? OutsideCube(30, 1.05, 3.0, 6) : OutsideL(30, 6);
    auto input = PointCloud(Concat(inside, outside));
    AddRandomNormals(input, 7);
    auto deformed = Moved(rest, Affine);
    for (bool dbl : { false, true })
    {
      Deformer d(input, rest, deformed, 1.0 / 12.0, dbl);
      d.Filter->ComputeJacobianDeterminantOn();
      vtkPointSet* out = d.Update();
      EXPECT_LT(JacobianError(input, out, A), dbl ? 1e-9 : 1e-6)
        << Name(rest) << (dbl ? " double" : " float");
      EXPECT_EQ(d.Filter->GetNumberOfInvertedPoints(), 0);
    }
    // Outside, against the finite differences of the path that stores no rows.
    auto random = RandomlyMoved(rest, 0.25, 8);
    auto far = PointCloud(outside);
    AddRandomNormals(far, 9);
    Deformer stored(far, rest, random, 1.0 / 12.0, true);
    Deformer differenced(far, rest, random, 1.0 / 12.0, true);
    differenced.Filter->SetMemoryBudget(0);
    stored.Filter->ComputeJacobianDeterminantOn();
    differenced.Filter->ComputeJacobianDeterminantOn();
    EXPECT_LT(JacobianDifference(stored.Update(), differenced.Update()), 1e-6) << Name(rest);
    EXPECT_FALSE(differenced.Filter->GetCoordinatesCached());
  }
}

// 2c. A memory budget that holds the outside rows but not their gradients keeps the rows
// (the points are the same as with the whole budget), warns, and takes J from finite
// differences; the binding is not made again at the next update.
TEST(HarmonicCageFilter, RowsWithoutTheirGradientsWhenOnlyTheyFit)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = Cube();
  const Points inside = InCube(100, 0.95, 13);
  const Points outside = OutsideCube(40, 1.1, 2.0, 14);
  auto input = PointCloud(Concat(inside, outside));
  AddRandomNormals(input, 15);
  auto deformed = RandomlyMoved(rest, 0.2, 16);
  const double rowBytes = static_cast<double>(outside.size()) * 8 * 4; // float rows, k = 8
  Deformer whole(input, rest, deformed, 1.0 / 12.0);
  Deformer tight(input, rest, deformed, 1.0 / 12.0);
  whole.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_TETRAHEDRON);
  tight.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_TETRAHEDRON);
  tight.Filter->SetMemoryBudget(2.0 * rowBytes / (1024.0 * 1024.0));
  vtkPointSet* a = whole.Update();
  vtkPointSet* b = tight.Update();
  EXPECT_TRUE(tight.Filter->GetCoordinatesCached());
  EXPECT_TRUE(AnyContains(tight.Messages->Warnings, "gradients of the mean value rows"));
  EXPECT_FALSE(AnyContains(whole.Messages->Warnings, "memory budget"));
  EXPECT_LT(deformtest::MaxPointDistance(a, b), 1e-12);
  ASSERT_NE(b->GetPointData()->GetNormals(), nullptr);
  EXPECT_EQ(b->GetPointData()->GetNormals()->GetNumberOfTuples(), input->GetNumberOfPoints());
  const double bytes = tight.Filter->GetBytesPerPoint();
  EXPECT_LT(bytes, whole.Filter->GetBytesPerPoint()) << "no gradient rows stored";
  tight.Filter->SetInputData(2, RandomlyMoved(rest, 0.2, 17));
  tight.Update();
  EXPECT_EQ(tight.Filter->GetBindCount(), 1);
}

// 3. The coordinates interpolate the cage: its vertices map onto the deformed vertices, and
// points on its triangles onto the same barycentric combination of the deformed triangle
// (the boundary data is linear on each cage triangle). All of them are found inside the
// mesh, so this is the harmonic path, not the mean value fallback.
TEST(HarmonicCageFilter, InterpolateTheCageVerticesAndFaces)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  const double bary[3][3] = { { 1. / 3, 1. / 3, 1. / 3 }, { 0.6, 0.1, 0.3 }, { 0.05, 0.15, 0.8 } };
  for (auto rest : { Cube(), LPrism() })
  {
    const Points v = PointsOf(rest);
    auto deformed = RandomlyMoved(rest, 0.3, 5);
    const Points dv = PointsOf(deformed);
    Points x = v, expected = dv;
    for (const auto& t : PolysOf(rest))
    {
      for (const auto& b : bary)
      {
        x.push_back(b[0] * v[t[0]] + b[1] * v[t[1]] + b[2] * v[t[2]]);
        expected.push_back(b[0] * dv[t[0]] + b[1] * dv[t[1]] + b[2] * dv[t[2]]);
      }
    }
    const double size = Diagonal(rest);
    Deformer d(PointCloud(x), rest, deformed, 1.0 / 24.0, true);
    vtkPointSet* out = d.Update();
    ASSERT_EQ(out->GetNumberOfPoints(), static_cast<vtkIdType>(x.size()));
    EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), 0) << Name(rest);
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      Eigen::Vector3d y;
      out->GetPoint(static_cast<vtkIdType>(i), y.data());
      const double tolerance = (i < v.size() ? 1e-9 : 1e-6) * size;
      EXPECT_LT((y - expected[i]).norm(), tolerance)
        << Name(rest) << ": point " << x[i].transpose() << " went to " << y.transpose() << ", not "
        << expected[i].transpose();
    }
  }
}

// 4. Diagnostics: the coordinates sum to 1 everywhere (inside: harmonic, outside: MVC), are
// non-negative inside both cages (discrete maximum principle on TetGen's mesh), and the
// inside flag is right. On the L, mean value coordinates go negative (by more than 1e-3)
// at points where the harmonic ones do not: the check tells the two apart.
TEST(HarmonicCageFilter, PartitionOfUnityAndNonNegativity)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    const Points inside = cube ? InCube(400, 0.999, 6) : InL(600, 0.001, 6);
    const Points outside = cube ? OutsideCube(40, 1.02, 3.0, 7) : OutsideL(40, 7);
    auto input = PointCloud(Concat(inside, outside));
    const vtkIdType n = static_cast<vtkIdType>(inside.size());
    auto diagnose = [&](int type, std::vector<double>& minima)
    {
      Deformer d(input, rest, nullptr, 1.0 / 24.0, false, type);
      d.Filter->ComputeDiagnosticsOn();
      vtkPointSet* out = d.Update();
      auto* sum = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("CageWeightSum"));
      auto* minimum =
        vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("CageMinimumWeight"));
      auto* flag = vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetArray("InsideCage"));
      ASSERT_TRUE(sum && minimum && flag);
      ASSERT_EQ(sum->GetNumberOfTuples(), input->GetNumberOfPoints());
      minima.clear();
      double worstSum = 0;
      int wrongFlags = 0;
      for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
      {
        worstSum = std::max(worstSum, std::abs(sum->GetValue(i) - 1.0));
        wrongFlags += flag->GetValue(i) == (i < n ? 1 : 0) ? 0 : 1;
        minima.push_back(minimum->GetValue(i));
      }
      EXPECT_LT(worstSum, 1e-6) << Name(rest) << " type " << type;
      EXPECT_EQ(wrongFlags, 0) << Name(rest) << " type " << type;
      EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()));
    };
    std::vector<double> harmonic, mvc;
    diagnose(vtkCageDeformation::HARMONIC, harmonic);
    ASSERT_EQ(harmonic.size(), static_cast<std::size_t>(input->GetNumberOfPoints()));
    const double smallest = *std::min_element(harmonic.begin(), harmonic.begin() + n);
    EXPECT_GE(smallest, -1e-6) << Name(rest) << ": harmonic coordinates are non-negative";
    if (!cube)
    {
      diagnose(vtkCageDeformation::MEAN_VALUE, mvc);
      ASSERT_EQ(mvc.size(), harmonic.size());
      int discriminating = 0;
      for (vtkIdType i = 0; i < n; ++i)
      {
        discriminating += mvc[i] < -1e-3 && harmonic[i] >= -1e-6 ? 1 : 0;
      }
      EXPECT_GT(discriminating, 0) << "MVC are negative somewhere inside the L";
    }
  }
}

// 5. Continuity across the cage: under a random deformation, a point 1e-7 inside a face
// (harmonic, interpolated in the mesh) and its mirror 1e-7 outside (mean value
// coordinates) map to nearly the same place, which is the barycentric combination of the
// deformed face: both coordinates are linear on the cage's faces.
TEST(HarmonicCageFilter, ContinuousAcrossTheCage)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  const double bary[3][3] = { { 1. / 3, 1. / 3, 1. / 3 }, { 0.6, 0.15, 0.25 }, { 0.1, 0.2, 0.7 } };
  for (auto rest : { Cube(), LPrism() })
  {
    const Points v = PointsOf(rest);
    auto deformed = RandomlyMoved(rest, 0.25, 8);
    const Points dv = PointsOf(deformed);
    Points in, out, onDeformed;
    for (const auto& t : PolysOf(rest))
    {
      const Eigen::Vector3d normal = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
      for (const auto& b : bary)
      {
        const Eigen::Vector3d p = b[0] * v[t[0]] + b[1] * v[t[1]] + b[2] * v[t[2]];
        in.push_back(p - 1e-7 * normal);
        out.push_back(p + 1e-7 * normal);
        onDeformed.push_back(b[0] * dv[t[0]] + b[1] * dv[t[1]] + b[2] * dv[t[2]]);
      }
    }
    Deformer d(PointCloud(Concat(in, out)), rest, deformed);
    vtkPointSet* result = d.Update();
    ASSERT_EQ(result->GetNumberOfPoints(), static_cast<vtkIdType>(2 * in.size()));
    EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(out.size()))
      << Name(rest) << ": the mirrors are outside, the others inside";
    const double size = Diagonal(rest);
    double jump = 0, moved = 0;
    for (std::size_t i = 0; i < in.size(); ++i)
    {
      Eigen::Vector3d a, b;
      result->GetPoint(static_cast<vtkIdType>(i), a.data());
      result->GetPoint(static_cast<vtkIdType>(in.size() + i), b.data());
      jump = std::max(jump, (a - b).norm());
      moved = std::max(moved, (a - in[i]).norm());
    }
    // Measured: jumps of 6e-8 to 8e-8, 3e-8 to 4e-8 from the face (float storage).
    EXPECT_LT(jump, 5e-7 * size) << Name(rest);
    EXPECT_LT(MaxError(result, onDeformed), 5e-7 * size) << Name(rest) << " inside";
    EXPECT_LT(MaxError(result, onDeformed, in.size()), 5e-7 * size) << Name(rest) << " outside";
    EXPECT_GT(moved, 0.05) << "the points really moved";
  }
}

// 6. Convergence: under a non-affine edit of the L cage, the map at edge lengths 1/6, 1/12
// and 1/24 approaches the one at 1/40.
TEST(HarmonicCageFilter, ConvergesAsTheMeshIsRefined)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = LPrism();
  auto deformed = Moved(rest,
    [](const Eigen::Vector3d& p) -> Eigen::Vector3d
    {
      // Bend and twist: quadratic in the vertex positions, so not affine on them.
      return p +
        Eigen::Vector3d(0.3 * p[1] * p[2], -0.25 * p[0] * p[0] + 0.2 * p[2], 0.35 * p[0] * p[1]);
    });
  auto input = PointCloud(InL(300, 0.02, 9));
  Deformer reference(input, rest, deformed, 1.0 / 40.0, true);
  const Points exact = PointsOf(reference.Update());
  ASSERT_EQ(exact.size(), static_cast<std::size_t>(input->GetNumberOfPoints()));
  EXPECT_GT(deformtest::MaxPointDistance(reference.Update(), input), 0.1) << "the points moved";
  std::vector<double> errors;
  for (double fraction : { 1.0 / 6.0, 1.0 / 12.0, 1.0 / 24.0 })
  {
    Deformer d(input, rest, deformed, fraction, true);
    errors.push_back(MaxError(d.Update(), exact));
  }
  EXPECT_GT(errors[0], errors[1]);
  EXPECT_GT(errors[1], errors[2]);
  EXPECT_LT(errors[2], errors[0] / 2) << errors[0] << " " << errors[1] << " " << errors[2];
  EXPECT_GT(errors[0], 1e-6) << "the resolution matters: the test can fail";
}

// 6b. The tetrahedral mesh is reported (field data and getters): it keeps the cage's
// vertices and refines as the edge length shrinks (measured 5.6x the tetrahedra at half the
// edge, from 1/12 to 1/24; 8x in the limit); mean value coordinates report none.
TEST(HarmonicCageFilter, ReportsItsTetrahedralMesh)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = LPrism();
  auto input = PointCloud(InL(50, 0.02, 3));
  auto count = [](vtkPointSet* out, const char* name) -> vtkIdType
  {
    vtkDataArray* a = out ? out->GetFieldData()->GetArray(name) : nullptr;
    return a && a->GetNumberOfTuples() == 1 ? static_cast<vtkIdType>(a->GetTuple1(0)) : -1;
  };
  std::vector<vtkIdType> tetrahedra;
  for (double fraction : { 1.0 / 12.0, 1.0 / 24.0 })
  {
    Deformer d(input, rest, Moved(rest, Affine), fraction);
    vtkPointSet* out = d.Update();
    ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_EQ(count(out, "CageHarmonicNodes"), d.Filter->GetNumberOfHarmonicNodes());
    EXPECT_EQ(count(out, "CageHarmonicTetrahedra"), d.Filter->GetNumberOfHarmonicTetrahedra());
    EXPECT_GE(d.Filter->GetNumberOfHarmonicNodes(), rest->GetNumberOfPoints());
    EXPECT_GT(d.Filter->GetNumberOfHarmonicTetrahedra(), d.Filter->GetNumberOfHarmonicNodes());
    tetrahedra.push_back(d.Filter->GetNumberOfHarmonicTetrahedra());
  }
  std::printf("L cage: %lld tetrahedra at edge 1/12, %lld at 1/24\n",
    static_cast<long long>(tetrahedra[0]), static_cast<long long>(tetrahedra[1]));
  EXPECT_GT(tetrahedra[1], 4 * tetrahedra[0]);
  EXPECT_LT(tetrahedra[1], 16 * tetrahedra[0]);

  Deformer meanValue(
    input, rest, Moved(rest, Affine), 1.0 / 24.0, false, vtkCageDeformation::MEAN_VALUE);
  vtkPointSet* out = meanValue.Update();
  ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
  EXPECT_EQ(out->GetFieldData()->GetArray("CageHarmonicTetrahedra"), nullptr);
}

// 7. Storage: a tetrahedron index and 4 barycentric coordinates a point inside, 20 bytes
// in float, 36 in double; points outside add a row of k mean value coordinates.
TEST(HarmonicCageFilter, StoresTwentyBytesAPointInside)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = Cube();
  const Points inside = InCube(200, 0.95, 10);
  const Points outside = OutsideCube(50, 1.1, 2.0, 12);
  auto deformed = RandomlyMoved(rest, 0.2, 11);
  const double n = static_cast<double>(inside.size() + outside.size()), k = 8;
  for (bool dbl : { false, true })
  {
    const double scalar = dbl ? 8 : 4;
    Deformer d(PointCloud(inside), rest, deformed, 1.0 / 12.0, dbl);
    d.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_TETRAHEDRON);
    d.Update();
    EXPECT_FALSE(d.Filter->GetHarmonicRowsStored());
    EXPECT_TRUE(d.Filter->GetCoordinatesCached());
    EXPECT_EQ(d.Filter->GetBytesPerPoint(), 4 + 4 * scalar) << (dbl ? "double" : "float");
    EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), 0);
    EXPECT_TRUE(d.Messages->Warnings.empty());

    Deformer mixed(PointCloud(Concat(inside, outside)), rest, deformed, 1.0 / 12.0, dbl);
    mixed.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_TETRAHEDRON);
    mixed.Update();
    EXPECT_TRUE(mixed.Filter->GetCoordinatesCached());
    EXPECT_EQ(mixed.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()));
    EXPECT_NEAR(mixed.Filter->GetBytesPerPoint(),
      4 + 4 * scalar + static_cast<double>(outside.size()) * k * scalar / n, 1e-9)
      << (dbl ? "double" : "float");
  }
}

// 7b. Stored per point (each point's row of harmonic coordinates, its tetrahedron's rows
// combined), the map is the one stored per tetrahedron: the points, the normals and det J
// (from the rows' gradients there, from the tetrahedron's J here) agree to rounding in
// double precision (1e-12 of the size; J 1e-9, the tetrahedra's edge matrices inverted),
// and to float storage (1e-6) in float. The memory is the rows' (k values a point, four
// times that with gradients).
TEST(HarmonicCageFilter, RowsPerPointGiveTheMapPerTetrahedron)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    const Points inside = cube ? InCube(150, 0.99, 41) : InL(150, 0.01, 41);
    const Points outside = cube ? OutsideCube(20, 1.05, 3.0, 42) : OutsideL(20, 42);
    auto input = PointCloud(Concat(inside, outside));
    AddRandomNormals(input, 43);
    auto deformed = RandomlyMoved(rest, 0.2, 44);
    const double size = Diagonal(rest);
    const double k = static_cast<double>(rest->GetNumberOfPoints());
    for (bool dbl : { false, true })
    {
      Deformer perTet(input, rest, deformed, 1.0 / 12.0, dbl);
      Deformer perPoint(input, rest, deformed, 1.0 / 12.0, dbl);
      perTet.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_TETRAHEDRON);
      perPoint.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_POINT);
      perTet.Filter->ComputeJacobianDeterminantOn();
      perPoint.Filter->ComputeJacobianDeterminantOn();
      vtkPointSet* a = perTet.Update();
      vtkPointSet* b = perPoint.Update();
      ASSERT_EQ(b->GetNumberOfPoints(), input->GetNumberOfPoints());
      EXPECT_FALSE(perTet.Filter->GetHarmonicRowsStored());
      EXPECT_TRUE(perPoint.Filter->GetHarmonicRowsStored());
      EXPECT_GT(deformtest::MaxPointDistance(a, input), 1e-3 * size) << "the cage moved";
      EXPECT_LT(deformtest::MaxPointDistance(a, b), (dbl ? 1e-12 : 1e-6) * size)
        << Name(rest) << (dbl ? " double" : " float");
      EXPECT_LT(JacobianDifference(a, b), dbl ? 1e-9 : 1e-5)
        << Name(rest) << (dbl ? " double" : " float");
      EXPECT_EQ(perPoint.Filter->GetBytesPerPoint(), k * (dbl ? 8 : 4) * 4) << Name(rest);
      EXPECT_EQ(
        perPoint.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()));
      EXPECT_TRUE(perPoint.Messages->Errors.empty());
      // A second pose re-evaluates from the same rows (no new bind).
      auto again = RandomlyMoved(rest, 0.2, 45);
      perTet.Filter->SetInputData(2, again);
      perPoint.Filter->SetInputData(2, again);
      EXPECT_LT(deformtest::MaxPointDistance(perTet.Update(), perPoint.Update()),
        (dbl ? 1e-12 : 1e-6) * size);
      EXPECT_EQ(perPoint.Filter->GetBindCount(), 1);
    }
  }
}

// 7c. Automatic storage: per point for fewer points than mesh nodes (a quarter as many with
// gradients; within the budget), per tetrahedron for more, or over the budget; Per Point over the
// budget warns and stores per tetrahedron. A composite input whose blocks bind differently (a small
// block per point first, a large one per tetrahedron) still follows the cage in both: the nodes'
// displacements are made when the second block needs them.
TEST(HarmonicCageFilter, AutomaticStorageFollowsThePointCountAndTheBudget)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = Cube();
  auto deformed = Moved(rest, Affine);
  const double size = Diagonal(rest);
  const Points few = InCube(50, 0.95, 51);
  Deformer small(PointCloud(few), rest, deformed, 1.0 / 12.0);
  vtkPointSet* out = small.Update();
  const vtkIdType nodes = small.Filter->GetNumberOfHarmonicNodes();
  ASSERT_GT(nodes, 100);
  EXPECT_TRUE(small.Filter->GetHarmonicRowsStored());
  EXPECT_LT(MaxError(out, Apply(few, Affine)), 1e-6 * size);

  // With normals (gradients stored), per point only for fewer than a quarter of the nodes.
  const Points quarter = InCube(static_cast<int>(nodes) / 2, 0.95, 53);
  auto withNormals = PointCloud(quarter);
  AddRandomNormals(withNormals, 54);
  Deformer normals(withNormals, rest, deformed, 1.0 / 12.0);
  normals.Update();
  EXPECT_FALSE(normals.Filter->GetHarmonicRowsStored());
  Deformer plain(PointCloud(quarter), rest, deformed, 1.0 / 12.0);
  plain.Update();
  EXPECT_TRUE(plain.Filter->GetHarmonicRowsStored());

  const Points many = InCube(static_cast<int>(nodes) + 100, 0.95, 52);
  Deformer large(PointCloud(many), rest, deformed, 1.0 / 12.0);
  out = large.Update();
  EXPECT_FALSE(large.Filter->GetHarmonicRowsStored());
  EXPECT_LT(MaxError(out, Apply(many, Affine)), 1e-6 * size);

  Deformer tight(PointCloud(few), rest, deformed, 1.0 / 12.0);
  tight.Filter->SetMemoryBudget(few.size() * 8 * 4 * 0.5 / (1024.0 * 1024.0)); // half the rows
  tight.Update();
  EXPECT_FALSE(tight.Filter->GetHarmonicRowsStored());
  EXPECT_TRUE(tight.Messages->Warnings.empty());
  tight.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_POINT);
  out = tight.Update();
  EXPECT_FALSE(tight.Filter->GetHarmonicRowsStored());
  EXPECT_TRUE(AnyContains(tight.Messages->Warnings, "stored per tetrahedron instead"));
  EXPECT_LT(MaxError(out, Apply(few, Affine)), 1e-6 * size);

  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, PointCloud(few));
  blocks->SetBlock(1, PointCloud(many));
  Deformer mixed(blocks, rest, nullptr, 1.0 / 12.0);
  // Two poses: the second's nodes are made again (not the first pose's kept).
  const Map second = [](const Eigen::Vector3d& p) -> Eigen::Vector3d
  { return 0.9 * Affine(p) + Eigen::Vector3d(-0.2, 0.1, 0.3); };
  for (const Map& map : { Map(Affine), second })
  {
    mixed.Filter->SetInputData(2, Moved(rest, map));
    mixed.Filter->Update();
    auto* composite = vtkMultiBlockDataSet::SafeDownCast(mixed.Filter->GetOutputDataObject(0));
    ASSERT_NE(composite, nullptr);
    auto* outFew = vtkPointSet::SafeDownCast(composite->GetBlock(0));
    auto* outMany = vtkPointSet::SafeDownCast(composite->GetBlock(1));
    ASSERT_TRUE(outFew && outMany);
    EXPECT_LT(MaxError(outFew, Apply(few, map)), 1e-6 * size);
    EXPECT_LT(MaxError(outMany, Apply(many, map)), 1e-6 * size);
  }
  EXPECT_TRUE(mixed.Messages->Errors.empty());

  // The storage is a binding parameter: changing it binds again (and the same map).
  Deformer change(PointCloud(few), rest, deformed, 1.0 / 12.0);
  change.Update();
  EXPECT_EQ(change.Filter->GetBindCount(), 1);
  change.Filter->SetHarmonicStorage(vtkCageDeformation::HARMONIC_PER_TETRAHEDRON);
  out = change.Update();
  EXPECT_EQ(change.Filter->GetBindCount(), 2);
  EXPECT_FALSE(change.Filter->GetHarmonicRowsStored());
  EXPECT_LT(MaxError(out, Apply(few, Affine)), 1e-6 * size);
}

// 8. Bind reuse: animating the deformed cage binds once (each frame the same as a fresh
// filter's); the edge length and the coordinates' type bind again; the edge length does
// not while the coordinates are mean value ones (it is not used then).
TEST(HarmonicCageFilter, BindsOnlyWhenTheHarmonicSetupChanges)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = LPrism();
  auto input = PointCloud(InL(150, 0.02, 13));
  Deformer d(input, rest, nullptr, 1.0 / 12.0);
  for (int frame = 0; frame < 4; ++frame)
  {
    auto deformed = RandomlyMoved(rest, 0.1 + 0.03 * frame, 200 + frame);
    d.Filter->SetInputData(2, deformed);
    vtkPointSet* out = d.Update();
    Deformer fresh(input, rest, deformed, 1.0 / 12.0);
    EXPECT_LT(deformtest::MaxPointDistance(out, fresh.Update()), 1e-12) << "frame " << frame;
    EXPECT_GT(deformtest::MaxPointDistance(out, input), 0.02) << "frame " << frame;
    EXPECT_EQ(d.Filter->GetBindCount(), 1) << "frame " << frame;
  }
  const Points coarse = PointsOf(d.Update());
  d.Filter->SetHarmonicEdgeLength(1.0 / 16.0);
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 2) << "a new edge length binds again";
  EXPECT_GT(MaxError(d.Update(), coarse), 1e-6) << "on a new mesh";
  d.Filter->SetHarmonicEdgeLength(1.0 / 16.0); // unchanged
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 2);
  d.Filter->SetCoordinatesToMeanValue();
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 3);
  d.Filter->SetCoordinatesToHarmonic();
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 4);
  d.Filter->SetCoordinatesToMeanValue();
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 5);
  d.Filter->SetHarmonicEdgeLength(1.0 / 10.0);
  EXPECT_EQ(d.Filter->GetHarmonicEdgeLength(), 1.0 / 10.0);
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 5) << "the edge length does not matter to MVC";
  // ... but it is used when going back to harmonic.
  d.Filter->SetCoordinatesToHarmonic();
  vtkPointSet* out = d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 6);
  Deformer fresh(
    input, rest, vtkPolyData::SafeDownCast(d.Filter->GetInputDataObject(2, 0)), 1.0 / 10.0);
  EXPECT_LT(deformtest::MaxPointDistance(out, fresh.Update()), 1e-12);
  EXPECT_TRUE(d.Messages->Errors.empty());
}

// 9. A self-intersecting cage that is closed, manifold, consistently oriented and has no
// degenerate face (the cube with vertex (1, 1, 1) pushed through the bottom face) has no
// inside: one error that says so, an empty output, for every coordinate type.
TEST(HarmonicCageFilter, SelfIntersectingCageIsAnError)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto cube = Cube();
  Points v = PointsOf(cube);
  int moved = -1;
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    if ((v[i] - Eigen::Vector3d(1, 1, 1)).norm() < 1e-12)
    {
      moved = static_cast<int>(i);
    }
  }
  ASSERT_GE(moved, 0);
  v[moved] = Eigen::Vector3d(0.3, 0.4, -1.6);
  auto rest = MakePolyData(v, PolysOf(cube));
  auto deformed = RandomlyMoved(rest, 0.05, 14);
  auto input = PointCloud(InCube(50, 0.5, 15));

  // Mean value coordinates refuse it too (points would move far beyond the cage).
  Deformer mvc(input, rest, deformed, 1.0 / 24.0, false, vtkCageDeformation::MEAN_VALUE);
  EXPECT_EQ(mvc.Update()->GetNumberOfPoints(), 0);
  ASSERT_EQ(mvc.Messages->Errors.size(), 1u);
  EXPECT_NE(mvc.Messages->Errors[0].find("intersects itself"), std::string::npos)
    << mvc.Messages->Errors[0];

  Deformer d(input, rest, deformed);
  vtkPointSet* out = d.Update();
  ASSERT_EQ(d.Messages->Errors.size(), 1u);
  EXPECT_NE(d.Messages->Errors[0].find("intersect"), std::string::npos) << d.Messages->Errors[0];
  EXPECT_EQ(out->GetNumberOfPoints(), 0);

  // The same filter recovers with a valid cage.
  auto good = Cube();
  d.Filter->SetInputData(1, good);
  d.Filter->SetInputData(2, Moved(good, Affine));
  out = d.Update();
  EXPECT_EQ(d.Messages->Errors.size(), 1u) << "no new error";
  ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
  EXPECT_LT(MaxError(out, Apply(PointsOf(input), Affine)), 1e-6 * Diagonal(good));
}

// 10. A composite input: two point clouds (of different sizes) inside the cage, both
// deformed by an affine map of the cage, over two frames.
TEST(HarmonicCageFilter, CompositeInputFollowsTheCage)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = LPrism();
  const Points a = InL(120, 0.02, 16), b = InL(70, 0.02, 17);
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, PointCloud(a));
  blocks->SetBlock(1, PointCloud(b));
  const double size = Diagonal(rest);
  Deformer d(blocks, rest, nullptr);
  const Map second = [](const Eigen::Vector3d& p) -> Eigen::Vector3d
  { return 0.9 * Affine(p) + Eigen::Vector3d(-0.2, 0.1, 0.3); };
  for (const Map& map : { Map(Affine), second })
  {
    d.Filter->SetInputData(2, Moved(rest, map));
    d.Filter->Update();
    auto* out = vtkMultiBlockDataSet::SafeDownCast(d.Filter->GetOutputDataObject(0));
    ASSERT_NE(out, nullptr);
    ASSERT_EQ(out->GetNumberOfBlocks(), 2u);
    auto* outA = vtkPointSet::SafeDownCast(out->GetBlock(0));
    auto* outB = vtkPointSet::SafeDownCast(out->GetBlock(1));
    ASSERT_TRUE(outA && outB);
    ASSERT_EQ(outA->GetNumberOfPoints(), static_cast<vtkIdType>(a.size()));
    ASSERT_EQ(outB->GetNumberOfPoints(), static_cast<vtkIdType>(b.size()));
    EXPECT_LT(MaxError(outA, Apply(a, map)), 1e-6 * size);
    EXPECT_LT(MaxError(outB, Apply(b, map)), 1e-6 * size);
  }
  EXPECT_TRUE(d.Messages->Errors.empty());
}

// Aborted during the harmonic bind (as the GUI's abort button is read, on a progress
// event): an empty output, no message, nothing kept; the next update binds and deforms.
TEST(HarmonicCageFilter, AbortDuringTheBindEmptiesTheOutputWithoutAnErrorAndTheNextUpdateBinds)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
    GTEST_SKIP() << "built without TetGen";
  auto rest = Cube();
  auto input = PointCloud(InCube(200, 0.97, 1));
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(rest);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double x[3];
    rest->GetPoint(i, x);
    const Eigen::Vector3d y = Affine(Eigen::Vector3d(x[0], x[1], x[2]));
    moved->GetPoints()->SetPoint(i, y.data());
  }
  Deformer d(input, rest, moved, 1.0 / 16.0);
  struct State
  {
    vtkCageDeformation* Filter;
    bool Abort = true;
    int Events = 0;
  } state{ d.Filter };
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&state);
  onProgress->SetCallback(
    [](vtkObject*, unsigned long, void* data, void*)
    {
      auto* s = static_cast<State*>(data);
      const char* text = s->Filter->GetProgressText();
      if (text && std::string(text) == "Binding" && ++s->Events == 3 && s->Abort)
      {
        s->Filter->SetAbortExecute(1);
      }
    });
  d.Filter->AddObserver(vtkCommand::ProgressEvent, onProgress);
  EXPECT_EQ(d.Update()->GetNumberOfPoints(), 0);
  EXPECT_TRUE(d.Messages->Errors.empty());
  EXPECT_TRUE(d.Messages->Warnings.empty());
  // The bind reported, and stopped at the request: the build's later steps and its solves
  // (one progress each, below) did not run.
  EXPECT_GE(state.Events, 3);
  EXPECT_LE(state.Events, 5);

  state.Abort = false;
  state.Events = 0;
  d.Filter->SetAbortExecute(0);
  d.Filter->Modified();
  vtkPointSet* out = d.Update();
  ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
  double worst = 0.0;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    input->GetPoint(i, x);
    out->GetPoint(i, y);
    worst = std::max(worst,
      (Affine(Eigen::Vector3d(x[0], x[1], x[2])) - Eigen::Vector3d(y[0], y[1], y[2])).norm());
  }
  EXPECT_LT(worst, 1e-6 * Diagonal(rest)); // the affine map, reproduced (test 2's bound)
  EXPECT_TRUE(d.Messages->Errors.empty());
  EXPECT_GT(state.Events, 12); // a whole bind: the steps and the 8 cage vertices' solves
}
