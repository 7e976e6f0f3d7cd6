// vtkCageDeformation's coordinates at the filter level, mean value and Green: identity,
// partition of unity and the inside flag (diagnostics), interpolation of the cage, linear
// (MVC) and similarity (Green) precision inside and outside the cage, Green's conformality,
// orientation, bind caching and storage, the over-budget path, polygonal cages and array
// pass-through. Convex (cube) and non-convex (L-shaped prism) cages; every expected value
// is analytic or computed independently of the filter.
#include "CageTestUtilities.h"
#include "DeformTestUtilities.h"
#include "vtkCageDeformation.h"

#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

using deformtest::MessageObserver;
using namespace cagetest;

namespace
{
// --- Geometry helpers -------------------------------------------------------------------

// Whether (x, y) is inside the L-shaped polygon [0,2]x[0,1] U [0,1]x[0,2].
bool InsideL(double x, double y)
{
  return (x > 0 && x < 2 && y > 0 && y < 1) || (x > 0 && x < 1 && y > 0 && y < 2);
}

// A non-convex cage: the L-shaped polygon above extruded over z in [0, 1] (12 vertices,
// 20 triangles, the concave edge at x = y = 1), oriented outward.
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
  std::vector<std::vector<vtkIdType>> tris;
  // Caps: the L is star-shaped about its vertex 0, so a fan from it is a triangulation.
  for (vtkIdType k = 1; k + 1 < 6; ++k)
  {
    tris.push_back({ 6, 6 + k, 6 + k + 1 }); // top, +z
    tris.push_back({ 0, k + 1, k });         // bottom, -z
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

vtkSmartPointer<vtkPolyData> Sphere(const Eigen::Vector3d& centre, double radius, int resolution)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(centre.data());
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(resolution);
  sphere->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphere->Update();
  return sphere->GetOutput();
}

// A regular grid of points inside the L prism, at least `margin` from its boundary.
Points InsideLPrism(double step, double margin)
{
  Points x;
  for (double a = margin; a < 2 - margin + 1e-12; a += step)
  {
    for (double b = margin; b < 2 - margin + 1e-12; b += step)
    {
      for (double c = margin; c < 1 - margin + 1e-12; c += step)
      {
        const bool inside = InsideL(a - margin, b - margin) && InsideL(a + margin, b + margin) &&
          InsideL(a - margin, b + margin) && InsideL(a + margin, b - margin);
        if (inside)
        {
          x.emplace_back(a, b, c);
        }
      }
    }
  }
  return x;
}

// Largest distance between the output points and the expected ones.
double MaxError(vtkPointSet* out, const Points& expected)
{
  EXPECT_EQ(out->GetNumberOfPoints(), static_cast<vtkIdType>(expected.size()));
  double worst = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints() && i < static_cast<vtkIdType>(expected.size());
       ++i)
  {
    Eigen::Vector3d y;
    out->GetPoint(i, y.data());
    worst = std::max(worst, (y - expected[i]).norm());
  }
  return worst;
}

// A filter with its messages captured.
struct Deformer
{
  vtkNew<vtkCageDeformation> Filter;
  vtkNew<MessageObserver> Messages;
  Deformer(int type, vtkDataObject* input, vtkPolyData* rest, vtkPolyData* deformed,
    bool doublePrecision = false)
  {
    this->Messages->Watch(this->Filter);
    this->Filter->SetCoordinates(type);
    this->Filter->SetDoublePrecisionCoordinates(doublePrecision);
    this->Filter->SetInputData(0, input);
    this->Filter->SetInputData(1, rest);
    if (deformed)
    {
      this->Filter->SetInputData(2, deformed);
    }
  }
  // The output (deformtest::UpdateKeepingPoints: an output that lost points fails).
  vtkPointSet* Update()
  {
    return deformtest::UpdateKeepingPoints(
      this->Filter, vtkPointSet::SafeDownCast(this->Filter->GetInputDataObject(0, 0)));
  }
};

const char* TypeName(int type)
{
  return type == vtkCageDeformation::GREEN ? "Green" : "MeanValue";
}

// A rotation about a tilted axis.
Eigen::Matrix3d Rotation()
{
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
}
} // namespace

// =========================================================================================
// Tests for both coordinates.
class CageCoordinatesTypes : public ::testing::TestWithParam<int>
{
};

// 1. The rest cage as the deformed one, or no deformed cage but the diagnostics on (the
// output is then computed): the input points come back.
TEST_P(CageCoordinatesTypes, IdentityGivesTheInputBack)
{
  const int type = GetParam();
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    // Inside points, and outside ones (which exercise Green's extension).
    auto input =
      PointCloud(cube ? Concat(InCube(80, 0.95, 1), OutsideCube(30, 1.2, 2.5, 2))
                      : Concat(InsideLPrism(0.2, 0.05),
                          Points{ { 2.5, 2.5, 0.5 }, { -0.5, 1, 2 }, { 1.5, 1.5, 0.5 } }));
    // x + sum_j w_j (p'_j - p_j) with p' = p: exact (the README's claim), whatever w is.
    auto copy = vtkSmartPointer<vtkPolyData>::New();
    copy->DeepCopy(rest);
    Deformer same(type, input, rest, copy);
    EXPECT_EQ(deformtest::MaxPointDistance(same.Update(), input), 0.0) << TypeName(type);
    EXPECT_EQ(same.Filter->GetBindCount(), 1);

    Deformer diagnostics(type, input, rest, nullptr);
    diagnostics.Filter->ComputeDiagnosticsOn();
    vtkPointSet* out = diagnostics.Update();
    EXPECT_EQ(diagnostics.Filter->GetBindCount(), 1) << "the output was computed, not passed";
    ASSERT_NE(out->GetPointData()->GetArray("CageWeightSum"), nullptr);
    EXPECT_EQ(deformtest::MaxPointDistance(out, input), 0.0) << TypeName(type);
    EXPECT_TRUE(diagnostics.Messages->Errors.empty());
  }
}

// 2. Diagnostics: partition of unity and the inside flag.
TEST_P(CageCoordinatesTypes, WeightsSumToOneAndInsideIsFlagged)
{
  const int type = GetParam();
  const Points inside = InCube(150, 0.97, 3);
  const Points outside = OutsideCube(60, 1.05, 3.0, 4);
  auto input = PointCloud(Concat(inside, outside));
  auto rest = Cube();
  Deformer d(type, input, rest, nullptr);
  d.Filter->ComputeDiagnosticsOn();
  vtkPointSet* out = d.Update();
  auto* sum = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("CageWeightSum"));
  auto* minimum = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("CageMinimumWeight"));
  auto* flag = vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetArray("InsideCage"));
  ASSERT_TRUE(sum && minimum && flag) << "float sums and minima, unsigned char flags";
  ASSERT_EQ(sum->GetNumberOfTuples(), input->GetNumberOfPoints());
  const vtkIdType n = static_cast<vtkIdType>(inside.size());
  double worstInside = 0, worstOutside = 0, smallest = 0;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    const bool in = i < n;
    EXPECT_EQ(flag->GetValue(i), in ? 1 : 0) << "point " << i;
    (in ? worstInside : worstOutside) =
      std::max(in ? worstInside : worstOutside, std::abs(sum->GetValue(i) - 1.0));
    if (in)
    {
      smallest = std::min(smallest, static_cast<double>(minimum->GetValue(i)));
    }
  }
  EXPECT_LT(worstInside, 1e-6) << TypeName(type);
  // MVC are normalised everywhere. Green's phi integrate the normal derivative of the Green
  // function against hat functions summing to 1: the solid angle, 1 inside and 0 outside,
  // and the extension adds the 3 barycentric coordinates of the nearest face, summing to 1.
  EXPECT_LT(worstOutside, 1e-6) << TypeName(type);
  if (type == vtkCageDeformation::MEAN_VALUE)
  {
    EXPECT_GE(smallest, -1e-6) << "MVC are positive inside a convex cage";
  }
  EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()));
}

// 4 (Green part is in its own test). A similarity of the cage, for both coordinates: the
// points, inside and outside the cage, move by that similarity.
TEST_P(CageCoordinatesTypes, SimilarityOfTheCageMovesThePointsByIt)
{
  const int type = GetParam();
  const Eigen::Matrix3d S = 1.3 * Rotation();
  const Eigen::Vector3d t(0.4, -0.7, 0.25);
  const Map similarity = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return S * p + t; };
  const Points inside = InCube(120, 0.95, 5);
  const Points outside = OutsideCube(40, 1.1, 2.5, 6);
  const Points x = Concat(inside, outside);
  auto input = PointCloud(x);
  auto rest = Cube();
  auto deformed = Moved(rest, similarity);
  const Points expected = Apply(x, similarity);
  const double size = Diagonal(rest);
  for (bool dbl : { false, true })
  {
    Deformer d(type, input, rest, deformed, dbl);
    vtkPointSet* out = d.Update();
    EXPECT_LT(MaxError(out, expected), (dbl ? 1e-9 : 1e-6) * size)
      << TypeName(type) << (dbl ? " double" : " float");
    if (type == vtkCageDeformation::GREEN)
    {
      EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()));
      EXPECT_TRUE(AnyContains(d.Messages->Warnings, "outside"))
        << "Green warns about the points outside the cage";
    }
    else
    {
      EXPECT_TRUE(d.Messages->Warnings.empty());
    }
  }
}

// 6. Orientation: a wholly inward cage is the outward one; one flipped face is an error.
TEST_P(CageCoordinatesTypes, InwardCageIsFlippedAndOneFlippedFaceIsAnError)
{
  const int type = GetParam();
  for (auto rest : { Cube(), LPrism() })
  {
    ASSERT_GT(SignedVolume(rest), 0) << "the test cages are oriented outward";
    const bool cube = rest->GetNumberOfPoints() == 8;
    Points x = cube ? InCube(100, 0.95, 7) : InsideLPrism(0.25, 0.05);
    if (type == vtkCageDeformation::MEAN_VALUE)
    {
      x = Concat(
        x, cube ? OutsideCube(20, 1.2, 2.0, 8) : Points{ { 2.5, 2.5, 0.5 }, { 1.5, 1.5, 0.3 } });
    }
    auto input = PointCloud(x);
    auto deformed = RandomlyMoved(rest, 0.2, 9);
    // All faces reversed (c, b, a): not the filter's own flip (a, c, b).
    auto reversedPolys = PolysOf(rest);
    for (auto& poly : reversedPolys)
    {
      std::reverse(poly.begin(), poly.end());
    }
    auto restIn = MakePolyData(PointsOf(rest), reversedPolys);
    auto deformedIn = MakePolyData(PointsOf(deformed), reversedPolys);
    ASSERT_LT(SignedVolume(restIn), 0);
    Deformer outward(type, input, rest, deformed, true);
    Deformer inward(type, input, restIn, deformedIn, true);
    vtkPointSet* a = outward.Update();
    vtkPointSet* b = inward.Update();
    ASSERT_EQ(b->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_TRUE(inward.Messages->Errors.empty());
    EXPECT_LT(deformtest::MaxPointDistance(a, b), 1e-9 * Diagonal(rest)) << TypeName(type);
    EXPECT_GT(deformtest::MaxPointDistance(a, input), 0.02) << "the points really moved";

    // One face flipped.
    auto onePolys = PolysOf(rest);
    std::reverse(onePolys[3].begin(), onePolys[3].end());
    auto restOne = MakePolyData(PointsOf(rest), onePolys);
    auto deformedOne = MakePolyData(PointsOf(deformed), onePolys);
    Deformer bad(type, input, restOne, deformedOne);
    vtkPointSet* out = bad.Update();
    ASSERT_EQ(bad.Messages->Errors.size(), 1u);
    EXPECT_NE(bad.Messages->Errors[0].find("oriented"), std::string::npos)
      << bad.Messages->Errors[0];
    EXPECT_EQ(out->GetNumberOfPoints(), 0);
  }
}

// 8 (both; Green asked for). Over the memory budget the coordinates are recomputed at every
// evaluation, in double: the cached double coordinates' result, with a warning.
TEST_P(CageCoordinatesTypes, OverTheMemoryBudgetMatchesCachedDouble)
{
  const int type = GetParam();
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    auto input = PointCloud(cube ? Concat(InCube(100, 0.95, 10), OutsideCube(20, 1.1, 2.0, 11))
                                 : Concat(InsideLPrism(0.25, 0.05), Points{ { 2.5, 2.5, 0.5 } }));
    auto deformed = RandomlyMoved(rest, 0.25, 12);
    Deformer cached(type, input, rest, deformed, true);
    Deformer uncached(type, input, rest, deformed, true);
    uncached.Filter->SetMemoryBudget(0);
    vtkPointSet* a = cached.Update();
    vtkPointSet* b = uncached.Update();
    EXPECT_TRUE(cached.Filter->GetCoordinatesCached());
    EXPECT_FALSE(uncached.Filter->GetCoordinatesCached());
    EXPECT_EQ(uncached.Filter->GetBytesPerPoint(), 0.0);
    EXPECT_TRUE(AnyContains(uncached.Messages->Warnings, "memory budget"));
    EXPECT_FALSE(AnyContains(cached.Messages->Warnings, "memory budget"));
    ASSERT_EQ(b->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_LT(deformtest::MaxPointDistance(a, b), 1e-9 * Diagonal(rest)) << TypeName(type);
    EXPECT_GT(deformtest::MaxPointDistance(a, input), 0.02) << "the points really moved";
    // Redeforming without a bind recomputes them again.
    auto again = RandomlyMoved(rest, 0.25, 13);
    cached.Filter->SetInputData(2, again);
    uncached.Filter->SetInputData(2, again);
    EXPECT_LT(
      deformtest::MaxPointDistance(cached.Update(), uncached.Update()), 1e-9 * Diagonal(rest));
    EXPECT_EQ(uncached.Filter->GetBindCount(), 1);
  }
}

// 9. A cage of quads is fan-triangulated from each polygon's first point: the same result
// as that triangulation built here.
TEST_P(CageCoordinatesTypes, QuadCageEqualsItsFanTriangulation)
{
  const int type = GetParam();
  vtkNew<vtkCubeSource> source;
  source->SetBounds(-1, 1, -1, 1, -1, 1);
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(source->GetOutputPort());
  clean->Update();
  auto quads = Moved(clean->GetOutput(), [](const Eigen::Vector3d& p) { return p; });
  ASSERT_EQ(quads->GetNumberOfPoints(), 8);
  ASSERT_EQ(quads->GetNumberOfPolys(), 6);
  std::vector<std::vector<vtkIdType>> fan;
  for (const auto& q : PolysOf(quads))
  {
    ASSERT_EQ(q.size(), 4u);
    fan.push_back({ q[0], q[1], q[2] });
    fan.push_back({ q[0], q[2], q[3] });
  }
  auto triangles = MakePolyData(PointsOf(quads), fan);
  ASSERT_GT(SignedVolume(triangles), 0);
  // Non-planar deformed quads, so that the diagonals matter.
  auto movedQuads = RandomlyMoved(quads, 0.3, 14);
  auto movedTriangles = MakePolyData(PointsOf(movedQuads), fan);
  auto input = PointCloud(Concat(InCube(100, 0.95, 15), OutsideCube(20, 1.1, 2.0, 16)));
  Deformer a(type, input, quads, movedQuads, true);
  Deformer b(type, input, triangles, movedTriangles, true);
  vtkPointSet* qa = a.Update();
  vtkPointSet* tb = b.Update();
  EXPECT_TRUE(a.Messages->Errors.empty());
  ASSERT_EQ(qa->GetNumberOfPoints(), input->GetNumberOfPoints());
  EXPECT_LT(deformtest::MaxPointDistance(qa, tb), 1e-12 * Diagonal(quads)) << TypeName(type);
  EXPECT_GT(deformtest::MaxPointDistance(qa, input), 0.05) << "the points really moved";
  // The other diagonals give another map for non-planar quads: the comparison can fail.
  std::vector<std::vector<vtkIdType>> other;
  for (const auto& q : PolysOf(quads))
  {
    other.push_back({ q[1], q[2], q[3] });
    other.push_back({ q[1], q[3], q[0] });
  }
  Deformer c(type, input, MakePolyData(PointsOf(quads), other),
    MakePolyData(PointsOf(movedQuads), other), true);
  EXPECT_GT(deformtest::MaxPointDistance(qa, c.Update()), 1e-4);
  // Storage: k = 8 vertices and, for Green, m = 12 triangles.
  EXPECT_EQ(a.Filter->GetBytesPerPoint(), type == vtkCageDeformation::GREEN ? 8.0 * 20 : 8.0 * 8);
}

// 10. Point and cell arrays of the input pass to the output unchanged, with the diagnostics.
TEST_P(CageCoordinatesTypes, ArraysPassThroughWithTheDiagnostics)
{
  const int type = GetParam();
  const Points x = InCube(60, 0.9, 17);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkUnstructuredGrid> grid;
  for (const auto& p : x)
  {
    points->InsertNextPoint(p.data());
  }
  grid->SetPoints(points);
  grid->Allocate(static_cast<vtkIdType>(x.size()));
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(x.size()); ++i)
  {
    grid->InsertNextCell(VTK_VERTEX, 1, &i);
  }
  vtkNew<vtkDoubleArray> temperature;
  temperature->SetName("Temperature");
  vtkNew<vtkIntArray> region;
  region->SetName("Region");
  region->SetNumberOfComponents(2);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(x.size()); ++i)
  {
    temperature->InsertNextValue(std::sin(0.37 * i) * 100.0);
    region->InsertNextTuple2(i % 7, -3 * i);
  }
  grid->GetPointData()->SetScalars(temperature);
  grid->GetCellData()->AddArray(region);

  auto rest = Cube();
  Deformer d(type, grid, rest, RandomlyMoved(rest, 0.2, 18));
  d.Filter->ComputeDiagnosticsOn();
  vtkPointSet* out = d.Update();
  ASSERT_TRUE(vtkUnstructuredGrid::SafeDownCast(out));
  ASSERT_EQ(out->GetNumberOfPoints(), grid->GetNumberOfPoints());
  ASSERT_EQ(out->GetNumberOfCells(), grid->GetNumberOfCells());
  EXPECT_GT(deformtest::MaxPointDistance(out, grid), 0.02) << "the points really moved";
  auto* t = out->GetPointData()->GetArray("Temperature");
  auto* r = out->GetCellData()->GetArray("Region");
  ASSERT_TRUE(t && r);
  EXPECT_EQ(t->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(r->GetDataType(), VTK_INT);
  ASSERT_EQ(r->GetNumberOfComponents(), 2);
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    EXPECT_EQ(t->GetTuple1(i), temperature->GetValue(i));
    EXPECT_EQ(r->GetComponent(i, 0), region->GetComponent(i, 0));
    EXPECT_EQ(r->GetComponent(i, 1), region->GetComponent(i, 1));
  }
  EXPECT_EQ(out->GetPointData()->GetScalars(), t) << "still the active scalars";
  for (const char* name : { "CageWeightSum", "CageMinimumWeight", "InsideCage" })
  {
    auto* a = out->GetPointData()->GetArray(name);
    ASSERT_NE(a, nullptr) << name;
    EXPECT_EQ(a->GetNumberOfTuples(), grid->GetNumberOfPoints()) << name;
  }
  EXPECT_EQ(grid->GetPointData()->GetNumberOfArrays(), 1) << "the input is not modified";
}

// 12. With normals to carry and JacobianDeterminant on, J comes from the coordinates'
// gradients stored at the bind (three more rows a point: BytesPerPoint four times the
// coefficients'), not from finite differences at every evaluation. Exact for a map the
// coordinates reproduce (any affine map for mean value, a similarity for Green): det J =
// det A and the normals cof(A) n, inside and outside the cage. For a random cage the same
// as the finite differences of the path that stores nothing (over the memory budget).
// Tolerances: float coefficients round to 6e-8 relative, of gradients of order 1 to 10 here
// (1e-5); in double what is left is the finite differences' (step 1e-5 of the size: for
// Green's stored gradients, and for the unstored path's J) truncation, measured 1e-9, and
// cancellation near the cage, bound by 1e-6.
TEST_P(CageCoordinatesTypes, StoredGradientsGiveTheJacobian)
{
  const int type = GetParam();
  Eigen::Matrix3d A;
  if (type == vtkCageDeformation::GREEN)
    A = 1.3 * Rotation();
  else
    A << 1.2, 0.3, -0.2, 0.05, 0.8, 0.4, -0.25, 0.2, 1.4;
  const Eigen::Vector3d b(0.3, -0.4, 0.5);
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    auto input = PointCloud(cube ? Concat(InCube(100, 0.95, 20), OutsideCube(20, 1.1, 2.0, 21))
                                 : Concat(InsideLPrism(0.25, 0.05), Points{ { 2.5, 0.3, 0.6 } }));
    // (The point outside the L is nearest to the inside of one triangle: where two are
    // nearest, Green's extension switches faces and J does not exist.)
    AddRandomNormals(input, 22);
    double triangles = 0; // the cage's polygons, fan-triangulated
    for (vtkIdType c = 0; c < rest->GetNumberOfCells(); ++c)
    {
      triangles += static_cast<double>(rest->GetCell(c)->GetNumberOfPoints() - 2);
    }
    const double stride = static_cast<double>(rest->GetNumberOfPoints()) +
      (type == vtkCageDeformation::GREEN ? triangles : 0.0);
    auto affine = Moved(rest, [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(A * p + b); });
    for (bool dbl : { false, true })
    {
      Deformer d(type, input, rest, affine, dbl);
      d.Filter->ComputeJacobianDeterminantOn();
      vtkPointSet* out = d.Update();
      EXPECT_EQ(d.Filter->GetBytesPerPoint(), 4 * stride * (dbl ? 8 : 4)) << TypeName(type);
      EXPECT_LT(JacobianError(input, out, A), dbl ? 1e-6 : 1e-5)
        << TypeName(type) << (dbl ? " double" : " float") << (cube ? " cube" : " L");
      EXPECT_EQ(d.Filter->GetNumberOfInvertedPoints(), 0);
    }
    auto deformed = RandomlyMoved(rest, 0.25, 23);
    Deformer stored(type, input, rest, deformed, true);
    Deformer differenced(type, input, rest, deformed, true);
    differenced.Filter->SetMemoryBudget(0);
    for (auto* d : { &stored, &differenced })
    {
      d->Filter->ComputeJacobianDeterminantOn();
    }
    const double difference = JacobianDifference(stored.Update(), differenced.Update());
    EXPECT_LT(difference, 1e-6) << TypeName(type) << (cube ? " cube" : " L");
    EXPECT_EQ(differenced.Filter->GetBytesPerPoint(), 0.0) << "the unstored path is compared";
    // The map is not affine: J varies, so the comparison is not of constants.
    vtkDataArray* det = stored.Filter->GetOutput()->GetPointData()->GetArray("JacobianDeterminant");
    ASSERT_NE(det, nullptr);
    EXPECT_GT(det->GetRange()[1] - det->GetRange()[0], 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(CageCoordinates, CageCoordinatesTypes,
  ::testing::Values(
    static_cast<int>(vtkCageDeformation::MEAN_VALUE), static_cast<int>(vtkCageDeformation::GREEN)),
  [](const ::testing::TestParamInfo<int>& info) { return std::string(TypeName(info.param)); });

// =========================================================================================
// Mean value coordinates.

// 2. In a non-convex cage MVC go negative. The diagnostic minimum is checked against the
// weights read back from the deformation itself: moving only vertex j by e_x moves x by
// w_j(x) e_x.
TEST(CageCoordinatesFilter, MeanValueGoNegativeInANonConvexCage)
{
  auto rest = LPrism();
  ASSERT_GT(SignedVolume(rest), 0);
  const Points x = InsideLPrism(0.15, 0.04);
  auto input = PointCloud(x);
  Deformer d(vtkCageDeformation::MEAN_VALUE, input, rest, nullptr, true);
  d.Filter->ComputeDiagnosticsOn();
  vtkPointSet* out = d.Update();
  // Copies: every update replaces the output's arrays.
  vtkNew<vtkFloatArray> sum, minimum;
  vtkNew<vtkUnsignedCharArray> flag;
  ASSERT_TRUE(out->GetPointData()->GetArray("CageWeightSum") &&
    out->GetPointData()->GetArray("CageMinimumWeight") &&
    out->GetPointData()->GetArray("InsideCage"));
  sum->DeepCopy(out->GetPointData()->GetArray("CageWeightSum"));
  minimum->DeepCopy(out->GetPointData()->GetArray("CageMinimumWeight"));
  flag->DeepCopy(out->GetPointData()->GetArray("InsideCage"));

  const vtkIdType k = rest->GetNumberOfPoints();
  const vtkIdType n = input->GetNumberOfPoints();
  Eigen::MatrixXd w(n, k);
  for (vtkIdType j = 0; j < k; ++j)
  {
    auto deformed = Moved(rest, [](const Eigen::Vector3d& p) { return p; });
    double p[3];
    deformed->GetPoint(j, p);
    deformed->GetPoints()->SetPoint(j, p[0] + 1.0, p[1], p[2]);
    d.Filter->SetInputData(2, deformed);
    vtkPointSet* moved = d.Update();
    for (vtkIdType i = 0; i < n; ++i)
    {
      double y[3];
      moved->GetPoint(i, y);
      w(i, j) = y[0] - x[i][0];
      EXPECT_NEAR(y[1], x[i][1], 1e-12);
      EXPECT_NEAR(y[2], x[i][2], 1e-12);
    }
  }
  EXPECT_EQ(d.Filter->GetBindCount(), 1);
  double smallest = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    EXPECT_EQ(flag->GetTuple1(i), 1) << "point " << i;
    EXPECT_NEAR(sum->GetTuple1(i), 1.0, 1e-6);
    EXPECT_NEAR(w.row(i).sum(), 1.0, 1e-9);
    EXPECT_NEAR(minimum->GetTuple1(i), w.row(i).minCoeff(), 1e-6) << "point " << i;
    // Linear precision of the weights read back: sum_j w_j v_j = x.
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (vtkIdType j = 0; j < k; ++j)
    {
      double v[3];
      rest->GetPoint(j, v);
      r += w(i, j) * Eigen::Vector3d(v[0], v[1], v[2]);
    }
    EXPECT_LT((r - x[i]).norm(), 1e-9);
    smallest = std::min(smallest, w.row(i).minCoeff());
  }
  EXPECT_LT(smallest, -1e-3) << "MVC are negative somewhere inside the L";
}

// 3. MVC interpolate the cage: its vertices map onto the deformed vertices, points inside
// its triangles onto the same barycentric combination of the deformed triangle (MVC are
// linear on the cage's triangles).
static void CheckMeanValueInterpolation(const double (*bary)[3], int count, unsigned seed)
{
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    const Points v = PointsOf(rest);
    auto deformed = RandomlyMoved(rest, 0.3, seed);
    const Points dv = PointsOf(deformed);
    Points x = v, expected = dv;
    for (const auto& t : PolysOf(rest))
    {
      for (int b = 0; b < count; ++b)
      {
        x.push_back(bary[b][0] * v[t[0]] + bary[b][1] * v[t[1]] + bary[b][2] * v[t[2]]);
        expected.push_back(bary[b][0] * dv[t[0]] + bary[b][1] * dv[t[1]] + bary[b][2] * dv[t[2]]);
      }
    }
    const double size = Diagonal(rest);
    for (bool dbl : { false, true })
    {
      Deformer d(vtkCageDeformation::MEAN_VALUE, PointCloud(x), rest, deformed, dbl);
      vtkPointSet* out = d.Update();
      ASSERT_EQ(out->GetNumberOfPoints(), static_cast<vtkIdType>(x.size()));
      for (std::size_t i = 0; i < x.size(); ++i)
      {
        Eigen::Vector3d y;
        out->GetPoint(static_cast<vtkIdType>(i), y.data());
        // The vertices' weights are exactly 0 or 1, even in float.
        const double tolerance = (i < v.size() ? 1e-9 : (dbl ? 1e-9 : 1e-6)) * size;
        EXPECT_LT((y - expected[i]).norm(), tolerance)
          << (cube ? "cube" : "L") << (dbl ? " double" : " float") << ": point " << x[i].transpose()
          << " went to " << y.transpose() << ", not " << expected[i].transpose();
      }
    }
  }
}

TEST(CageCoordinatesFilter, MeanValueInterpolateTheCageVerticesAndFaces)
{
  const double inside[3][3] = { { 1. / 3, 1. / 3, 1. / 3 }, { 0.6, 0.1, 0.3 },
    { 0.05, 0.15, 0.8 } };
  CheckMeanValueInterpolation(inside, 3, 19);
}

// Points exactly on a cage edge, where the edge spans an angle of pi from x (the robust
// evaluation must recognise that x is on both of its triangles), including the diagonals
// shared by two coplanar triangles of the L's caps.
TEST(CageCoordinatesFilter, MeanValueInterpolateTheCageEdges)
{
  const double onEdges[2][3] = { { 0.5, 0.5, 0 }, { 0.3, 0.7, 0 } };
  CheckMeanValueInterpolation(onEdges, 2, 19);
}

// 4. MVC reproduce any affine map of the cage, inside and outside it.
TEST(CageCoordinatesFilter, MeanValueReproduceAffineMaps)
{
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.2, 0.05, 0.8, 0.4, -0.25, 0.2, 1.4;
  const Eigen::Vector3d t(0.3, -0.4, 0.5);
  const Map affine = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return A * p + t; };
  for (auto rest : { Cube(), LPrism() })
  {
    const bool cube = rest->GetNumberOfPoints() == 8;
    const Points x = cube ? Concat(InCube(150, 0.97, 20), OutsideCube(50, 1.1, 3.0, 21))
                          : Concat(InsideLPrism(0.15, 0.03),
                              Points{ { 1.5, 1.5, 0.5 }, { 3, 0.5, 0.5 }, { 0.5, 0.5, -1 } });
    auto input = PointCloud(x);
    auto deformed = Moved(rest, affine);
    const Points expected = Apply(x, affine);
    for (bool dbl : { false, true })
    {
      Deformer d(vtkCageDeformation::MEAN_VALUE, input, rest, deformed, dbl);
      EXPECT_LT(MaxError(d.Update(), expected), (dbl ? 1e-10 : 1e-6) * Diagonal(rest))
        << (cube ? "cube" : "L") << (dbl ? " double" : " float");
    }
  }
}

// =========================================================================================
// Green coordinates.

// 4. A similarity of a non-convex cage (rotation, uniform scale, translation) moves space by
// it, inside and outside, and the outside points are warned about.
TEST(CageCoordinatesFilter, GreenReproduceSimilaritiesOfANonConvexCage)
{
  const Eigen::Matrix3d S = 0.8 * Rotation();
  const Eigen::Vector3d t(-0.3, 0.6, 1.1);
  const Map similarity = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return S * p + t; };
  auto rest = LPrism();
  const Points inside = InsideLPrism(0.15, 0.03);
  const Points outside = { { 1.5, 1.5, 0.5 }, { 3, 0.5, 0.5 }, { 0.5, 0.5, -1 },
    { 1.2, 1.2, 1.3 } };
  const Points x = Concat(inside, outside);
  auto input = PointCloud(x);
  const Points expected = Apply(x, similarity);
  for (bool dbl : { false, true })
  {
    Deformer d(vtkCageDeformation::GREEN, input, rest, Moved(rest, similarity), dbl);
    EXPECT_LT(MaxError(d.Update(), expected), (dbl ? 1e-9 : 1e-6) * Diagonal(rest));
    EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), static_cast<vtkIdType>(outside.size()));
    ASSERT_EQ(d.Messages->Warnings.size(), 1u);
    EXPECT_NE(d.Messages->Warnings[0].find("outside"), std::string::npos)
      << d.Messages->Warnings[0];
  }
  // Not an affine-map reproduction: a general linear map of the cage is not reproduced.
  Eigen::Matrix3d A;
  A << 1.5, 0.3, 0, 0, 0.7, 0.2, 0.1, 0, 1.1;
  Deformer affine(vtkCageDeformation::GREEN, input, rest,
    Moved(rest, [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return A * p; }), true);
  EXPECT_GT(MaxError(affine.Update(),
              Apply(x, [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return A * p; })),
    1e-3);
}

// 3. Green coordinates do not interpolate the cage in general (phi_i is not 1 at v_i: psi
// adds the faces' normals), so there is no Lagrange property to test. What holds on the cage
// is the similarity reproduction (the map is continuous up to the cage from inside, and the
// extension is continuous across it from outside), which includes its boundary points and
// the points just inside it; and, under a small edit, points by a face stay close to the
// deformed face (next test).
// DISABLED, a bug: near and on the cage's edges and vertices the map is wrong. With the cube
// [-1, 1]^3 translated by t = (0.5, -0.2, 0.3):
// - the vertex (-1, -1, -1) goes to x + 1.5 t, the edge point (-1, -1, 0) to x + 1.75 t;
// - points strictly inside, 1e-7 from a vertex (e.g. (-1 + 1e-7) (1, 1, 1)) or an edge, are
//   wrong too (sum of phi 0.502 at that point instead of 1): GreenCoordinates evaluates every
//   face closer than 1e-6 of the cage's size to x's plane at x projected and pushed 1e-5 along
//   that face's own normal, which near an edge or vertex is not the limit at x;
// - points on a face get x + 2 t or x + t by rounding: the winding number of a point on a
//   face is 0 or 1 (the face holding x adds atan2(+-0, negative) = +-pi), not 0.5, so the
//   filter often calls it outside and adds the extension to the interior limit; vertices
//   (winding 1/8) and edges (1/4) always get the extension added.
TEST(CageCoordinatesFilter, GreenReproduceSimilaritiesOnAndNearTheCage)
{
  auto rest = Cube();
  const Points v = PointsOf(rest);
  Points x = v; // vertices
  for (const auto& p : v)
  {
    x.push_back((1 - 5e-8) * p); // just inside the vertices
  }
  const auto tris = PolysOf(rest);
  for (const auto& t : tris)
  {
    const Eigen::Vector3d edge = 0.5 * (v[t[0]] + v[t[1]]);
    x.push_back(edge);                                          // on edges (or diagonals)
    x.push_back((1 - 5e-8) * edge);                             // just inside them
    x.push_back(0.2 * v[t[0]] + 0.3 * v[t[1]] + 0.5 * v[t[2]]); // on the faces
  }
  const Eigen::Matrix3d S = 1.2 * Rotation();
  const Eigen::Vector3d t(0.5, -0.2, 0.3);
  const Map translation = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return p + t; };
  const Map similarity = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return S * p + t; };
  for (const Map& map : { translation, similarity })
  {
    Deformer d(vtkCageDeformation::GREEN, PointCloud(x), rest, Moved(rest, map), true);
    vtkPointSet* out = d.Update();
    const Points expected = Apply(x, map);
    ASSERT_EQ(out->GetNumberOfPoints(), static_cast<vtkIdType>(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      Eigen::Vector3d y;
      out->GetPoint(static_cast<vtkIdType>(i), y.data());
      EXPECT_LT((y - expected[i]).norm(), 1e-6)
        << "point " << i << " at " << x[i].transpose() << " went to " << y.transpose() << ", not "
        << expected[i].transpose();
    }
  }
}

// 3. Points just inside a face (beyond the bug above) stay close to the
// deformed face under a small non-rigid edit of the cage: within a fraction of the edit.
TEST(CageCoordinatesFilter, GreenPointsNearAFaceFollowItUnderASmallEdit)
{
  auto rest = Cube();
  const Points v = PointsOf(rest);
  const auto tris = PolysOf(rest);
  const double epsilon = 0.02; // 1% of the cage's size
  auto deformed = RandomlyMoved(rest, epsilon, 22);
  const Points dv = PointsOf(deformed);
  Points x;
  std::vector<std::size_t> face;
  const double bary[3][3] = { { 1. / 3, 1. / 3, 1. / 3 }, { 0.6, 0.2, 0.2 }, { 0.15, 0.25, 0.6 } };
  for (std::size_t j = 0; j < tris.size(); ++j)
  {
    const auto& t = tris[j];
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
    for (const auto& b : bary)
    {
      // 1e-4 inside the face: safely classed inside.
      x.push_back(b[0] * v[t[0]] + b[1] * v[t[1]] + b[2] * v[t[2]] - 1e-4 * n);
      face.push_back(j);
    }
  }
  Deformer d(vtkCageDeformation::GREEN, PointCloud(x), rest, deformed, true);
  vtkPointSet* out = d.Update();
  EXPECT_EQ(d.Filter->GetNumberOfPointsOutside(), 0);
  double worst = 0, moved = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const auto& t = tris[face[i]];
    const Eigen::Vector3d n = (dv[t[1]] - dv[t[0]]).cross(dv[t[2]] - dv[t[0]]).normalized();
    Eigen::Vector3d y;
    out->GetPoint(static_cast<vtkIdType>(i), y.data());
    worst = std::max(worst, std::abs((y - dv[t[0]]).dot(n)));
    moved = std::max(moved, (y - x[i]).norm());
  }
  EXPECT_GT(moved, 0.2 * epsilon) << "the points really moved";
  EXPECT_LT(worst, 0.5 * epsilon) << "distance to the deformed face's plane";
}

// 5. Green coordinates are quasi-conformal: a small sphere deep inside the cage stays
// (nearly) a sphere under a non-rigid edit, while MVC shear it.
TEST(CageCoordinatesFilter, GreenAreNearlyConformalAndMeanValueAreNot)
{
  auto rest = Cube();
  // The top face stretched outward by 30% about its centre and sheared along x by 10% of
  // the cage's size. (In 3D, Green coordinates are only quasi-conformal: the stretch alone
  // gives a ratio of about 1.08 here, MVC about 1.19.)
  auto deformed = Moved(rest,
    [](const Eigen::Vector3d& p) -> Eigen::Vector3d
    { return p[2] > 0 ? Eigen::Vector3d(1.3 * p[0] + 0.2, 1.3 * p[1], p[2]) : p; });
  const Eigen::Vector3d centre(0.1, -0.15, 0.2);
  auto sphere = Sphere(centre, 0.04, 16); // 2% of the cage's size
  auto ratio = [&](int type)
  {
    Deformer d(type, sphere, rest, deformed, true);
    vtkPointSet* out = d.Update();
    // Least-squares affine fit y = M x + b of the deformed sphere.
    const vtkIdType n = sphere->GetNumberOfPoints();
    Eigen::MatrixXd X(n, 4), Y(n, 3);
    for (vtkIdType i = 0; i < n; ++i)
    {
      double p[3], q[3];
      sphere->GetPoint(i, p);
      out->GetPoint(i, q);
      X.row(i) << p[0] - centre[0], p[1] - centre[1], p[2] - centre[2], 1.0;
      Y.row(i) << q[0], q[1], q[2];
    }
    const Eigen::MatrixXd B = X.colPivHouseholderQr().solve(Y); // 4 x 3
    const Eigen::Matrix3d M = B.topRows(3).transpose();
    const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(M).singularValues();
    EXPECT_GT(s[2], 0.5) << TypeName(type);
    return s[0] / s[2];
  };
  const double green = ratio(vtkCageDeformation::GREEN);
  const double mvc = ratio(vtkCageDeformation::MEAN_VALUE);
  EXPECT_LT(green, 1.1);
  EXPECT_GT(mvc, green + 0.1) << "the test tells the two apart";
}

// =========================================================================================
// Bind caching and storage.

// 7. Animating the deformed cage binds once; changing the coordinates (or their precision)
// binds once more. Bytes per point: 4 k (MVC float), 8 k (double), 4 (k + m) for Green.
// Once J is needed (here: normals come back) the gradients are stored too, in one more bind
// (four times the bytes); they are kept when J is no longer needed.
TEST(CageCoordinatesFilter, BindsOnceWhileTheDeformedCageMoves)
{
  auto rest = LPrism();
  const double k = 12, m = 20;
  auto input = Sphere(Eigen::Vector3d(0.5, 0.5, 0.5), 0.3, 12);
  Deformer d(vtkCageDeformation::MEAN_VALUE, input, rest, nullptr);
  auto animate = [&](int expectedBinds, int type)
  {
    vtkSmartPointer<vtkPolyData> previous;
    for (int frame = 0; frame < 5; ++frame)
    {
      auto deformed = RandomlyMoved(rest, 0.1 + 0.02 * frame, 100 + frame);
      d.Filter->SetInputData(2, deformed);
      vtkPointSet* out = d.Update();
      // The same as a fresh filter's result for this frame.
      Deformer fresh(type, input, rest, deformed, d.Filter->GetDoublePrecisionCoordinates());
      EXPECT_LT(deformtest::MaxPointDistance(out, fresh.Update()), 1e-12) << "frame " << frame;
      EXPECT_EQ(d.Filter->GetBindCount(), expectedBinds) << "frame " << frame;
    }
    // Moving the connected deformed cage's points in place does not bind either.
    auto deformed = vtkPolyData::SafeDownCast(d.Filter->GetInputDataObject(2, 0));
    const Points before = PointsOf(d.Update());
    deformed->GetPoints()->SetPoint(0, -0.2, -0.1, 0.1);
    deformed->Modified();
    EXPECT_GT(MaxError(d.Update(), before), 1e-4) << "the new frame is computed";
    EXPECT_EQ(d.Filter->GetBindCount(), expectedBinds);
  };
  // Without normals (the sphere's are removed), only the coefficients are stored.
  input->GetPointData()->SetNormals(nullptr);
  animate(1, vtkCageDeformation::MEAN_VALUE);
  EXPECT_EQ(d.Filter->GetBytesPerPoint(), 4 * k);
  d.Filter->SetCoordinatesToMeanValue(); // unchanged: no bind
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 1);
  d.Filter->DoublePrecisionCoordinatesOn();
  animate(2, vtkCageDeformation::MEAN_VALUE);
  EXPECT_EQ(d.Filter->GetBytesPerPoint(), 8 * k);
  d.Filter->DoublePrecisionCoordinatesOff();
  d.Filter->SetCoordinatesToGreen();
  animate(3, vtkCageDeformation::GREEN);
  EXPECT_EQ(d.Filter->GetBytesPerPoint(), 4 * (k + m));
  EXPECT_TRUE(d.Filter->GetCoordinatesCached());
  d.Filter->SetCoordinatesToMeanValue();
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 4);
  EXPECT_EQ(d.Filter->GetBytesPerPoint(), 4 * k);
  auto withNormals = Sphere(Eigen::Vector3d(0.5, 0.5, 0.5), 0.3, 12); // the same points
  d.Filter->SetInputData(0, withNormals);
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 5);
  EXPECT_EQ(d.Filter->GetBytesPerPoint(), 16 * k);
  d.Filter->SetInputData(0, input);
  d.Filter->ComputeJacobianDeterminantOn();
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 5) << "the same points' binding, with gradients";
  d.Filter->ComputeJacobianDeterminantOff();
  d.Update();
  EXPECT_EQ(d.Filter->GetBindCount(), 5);
}
