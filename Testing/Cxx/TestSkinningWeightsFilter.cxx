// vtkSkinningWeights: invariants of the weights (partition of unity, bounds, Lagrange
// property, linearity on cage faces, locality, mirror symmetry), the handle order and
// names, the k-largest truncation, the domains, and the error messages.
#include "vtkSkinningWeights.h"

#include "DeformTestUtilities.h"

#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStaticPointLocator.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace
{
vtkSmartPointer<vtkPolyData> Clean(vtkAlgorithm* source)
{
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(triangles->GetOutputPort());
  clean->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(clean->GetOutput());
  return out;
}

vtkSmartPointer<vtkPolyData> Sphere(double radius = 1.0, double cx = 0.0)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetCenter(cx, 0, 0);
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(12);
  return Clean(sphere);
}

// A closed cylinder along y: radius 0.3, from y = -1 to 1, 11 rings of 16 points and a
// centre point on each cap (vtkCylinderSource has no rings along its side).
vtkSmartPointer<vtkPolyData> Cylinder()
{
  const int rings = 11, around = 16;
  auto cylinder = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> tris;
  for (int r = 0; r < rings; ++r)
  {
    for (int a = 0; a < around; ++a)
    {
      const double t = 2.0 * M_PI * a / around;
      pts->InsertNextPoint(0.3 * std::cos(t), -1.0 + 2.0 * r / (rings - 1), 0.3 * std::sin(t));
    }
  }
  const vtkIdType bottom = pts->InsertNextPoint(0, -1, 0);
  const vtkIdType top = pts->InsertNextPoint(0, 1, 0);
  auto id = [&](int r, int a) { return static_cast<vtkIdType>(r * around + (a % around)); };
  for (int r = 0; r + 1 < rings; ++r)
  {
    for (int a = 0; a < around; ++a)
    {
      const vtkIdType t1[3] = { id(r, a), id(r + 1, a), id(r + 1, a + 1) };
      const vtkIdType t2[3] = { id(r, a), id(r + 1, a + 1), id(r, a + 1) };
      tris->InsertNextCell(3, t1);
      tris->InsertNextCell(3, t2);
    }
  }
  for (int a = 0; a < around; ++a)
  {
    const vtkIdType b[3] = { bottom, id(0, a), id(0, a + 1) };
    const vtkIdType t[3] = { top, id(rings - 1, a + 1), id(rings - 1, a) };
    tris->InsertNextCell(3, b);
    tris->InsertNextCell(3, t);
  }
  cylinder->SetPoints(pts);
  cylinder->SetPolys(tris);
  return cylinder;
}

// Handle polydata: points, vertex cells for `verts`, one polyline for `chain`.
vtkSmartPointer<vtkPolyData> Handles(const std::vector<std::array<double, 3>>& points,
  const std::vector<vtkIdType>& verts, const std::vector<vtkIdType>& chain = {})
{
  auto handles = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  for (const auto& p : points)
  {
    pts->InsertNextPoint(p.data());
  }
  handles->SetPoints(pts);
  vtkNew<vtkCellArray> v;
  for (vtkIdType id : verts)
  {
    v->InsertNextCell(1, &id);
  }
  handles->SetVerts(v);
  vtkNew<vtkCellArray> l;
  if (!chain.empty())
  {
    l->InsertNextCell(static_cast<vtkIdType>(chain.size()), chain.data());
  }
  handles->SetLines(l);
  return handles;
}

struct Result
{
  vtkSmartPointer<vtkPointSet> Output;
  vtkDataArray* Weights = nullptr;
  vtkIdType InputPoints = -1; // of a point-set input; -1 for a composite one
  std::vector<std::string> Errors, Warnings;
};

Result RunFilter(vtkSkinningWeights* filter, vtkDataObject* input, vtkPolyData* handles)
{
  vtkNew<deformtest::MessageObserver> messages;
  messages->Watch(filter);
  filter->SetInputData(0, input);
  filter->SetInputData(1, handles);
  filter->Update();
  Result r;
  r.Output = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  r.Weights = r.Output ? r.Output->GetPointData()->GetArray("SkinningWeights") : nullptr;
  if (auto* points = vtkPointSet::SafeDownCast(input))
  {
    r.InputPoints = points->GetNumberOfPoints();
  }
  r.Errors = messages->Errors;
  r.Warnings = messages->Warnings;
  return r;
}

double Field(vtkPointSet* output, const char* name, vtkIdType i = 0)
{
  vtkDataArray* a = output->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(i, 0) : std::nan("");
}

// Partition of unity and bounds, on one weight tuple per input point (a failed, empty
// output must not pass).
void ExpectUnitPartitionAndBounds(const Result& r, double tolerance = 1e-12)
{
  vtkDataArray* w = r.Weights;
  ASSERT_NE(w, nullptr);
  ASSERT_GT(w->GetNumberOfTuples(), 0);
  if (r.InputPoints >= 0)
  {
    ASSERT_EQ(w->GetNumberOfTuples(), r.InputPoints);
  }
  double worstSum = 0.0, lo = 1.0, hi = 0.0;
  for (vtkIdType i = 0; i < w->GetNumberOfTuples(); ++i)
  {
    double sum = 0.0;
    for (int c = 0; c < w->GetNumberOfComponents(); ++c)
    {
      const double v = w->GetComponent(i, c);
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    worstSum = std::max(worstSum, std::abs(sum - 1.0));
  }
  EXPECT_LT(worstSum, tolerance);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
}

TEST(SkinningWeightsFilter, PointHandlesOnASphereArePartitionedBoundedAndMirrored)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  auto sphere = Sphere();
  vtkNew<vtkDoubleArray> foo;
  foo->SetName("Foo");
  foo->SetNumberOfTuples(sphere->GetNumberOfPoints());
  foo->Fill(3.0);
  sphere->GetPointData()->AddArray(foo);
  const int inputArrays = sphere->GetPointData()->GetNumberOfArrays();
  auto handles = Handles({ { 0.5, 0, 0 }, { -0.5, 0, 0 } }, { 0, 1 });
  vtkNew<vtkSkinningWeights> filter;
  filter->SetEdgeLength(0.08);
  Result r = RunFilter(filter, sphere, handles);
  ASSERT_TRUE(r.Errors.empty()) << r.Errors[0];
  EXPECT_TRUE(r.Warnings.empty());
  ASSERT_NE(r.Weights, nullptr);
  ASSERT_EQ(r.Weights->GetNumberOfComponents(), 2);
  EXPECT_STREQ(r.Weights->GetComponentName(0), "point 0");
  EXPECT_STREQ(r.Weights->GetComponentName(1), "point 1");
  EXPECT_NE(r.Output->GetPointData()->GetArray("Foo"), nullptr);
  EXPECT_EQ(sphere->GetPointData()->GetNumberOfArrays(), inputArrays); // input untouched
  EXPECT_EQ(r.Output->GetNumberOfCells(), sphere->GetNumberOfCells());
  ExpectUnitPartitionAndBounds(r);
  EXPECT_GT(Field(r.Output, "SkinningWeightsTetrahedra"), 100);
  EXPECT_EQ(Field(r.Output, "SkinningWeightsViolatedBounds", 0), 0);
  EXPECT_LT(Field(r.Output, "SkinningWeightsResidual", 0), 1e-6);
  // Mirror x -> -x swaps the handles: w0(p) = w1(mirror p), up to the (not symmetric) mesh.
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(sphere);
  locator->BuildLocator();
  double worst = 0.0, side = 0.0;
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    double p[3];
    sphere->GetPoint(i, p);
    const double q[3] = { -p[0], p[1], p[2] };
    const vtkIdType j = locator->FindClosestPoint(q);
    worst =
      std::max(worst, std::abs(r.Weights->GetComponent(i, 0) - r.Weights->GetComponent(j, 1)));
    if (p[0] > 0.9)
    {
      side = std::max(side, r.Weights->GetComponent(i, 0));
    }
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(side, 0.8);
}

TEST(SkinningWeightsFilter, BoneChainInACylinderIsLocalAndSymmetric)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  auto cylinder = Cylinder();
  auto bones = Handles({ { 0, -0.8, 0 }, { 0, 0, 0 }, { 0, 0.8, 0 } }, {}, { 0, 1, 2 });
  for (int method : { vtkSkinningWeights::BOUNDED_BIHARMONIC, vtkSkinningWeights::BIHARMONIC,
         vtkSkinningWeights::HARMONIC })
  {
    vtkNew<vtkSkinningWeights> filter;
    filter->SetMethod(method);
    Result r = RunFilter(filter, cylinder, bones);
    ASSERT_TRUE(r.Errors.empty()) << r.Errors[0];
    ASSERT_NE(r.Weights, nullptr);
    ASSERT_EQ(r.Weights->GetNumberOfComponents(), 2);
    EXPECT_STREQ(r.Weights->GetComponentName(1), "bone 1");
    if (method == vtkSkinningWeights::BOUNDED_BIHARMONIC)
    {
      ExpectUnitPartitionAndBounds(r);
    }
    double bottom = 1.0, topOfBone0 = 0.0, asymmetry = 0.0;
    vtkNew<vtkStaticPointLocator> locator;
    locator->SetDataSet(cylinder);
    locator->BuildLocator();
    for (vtkIdType i = 0; i < cylinder->GetNumberOfPoints(); ++i)
    {
      double p[3];
      cylinder->GetPoint(i, p);
      const double sum = r.Weights->GetComponent(i, 0) + r.Weights->GetComponent(i, 1);
      EXPECT_NEAR(sum, 1.0, 1e-9);
      if (p[1] < -0.99)
      {
        bottom = std::min(bottom, r.Weights->GetComponent(i, 0));
      }
      if (p[1] > 0.99)
      {
        topOfBone0 = std::max(topOfBone0, r.Weights->GetComponent(i, 0));
      }
      const double q[3] = { p[0], -p[1], p[2] };
      const vtkIdType j = locator->FindClosestPoint(q);
      asymmetry = std::max(
        asymmetry, std::abs(r.Weights->GetComponent(i, 0) - r.Weights->GetComponent(j, 1)));
    }
    EXPECT_GT(bottom, 0.8) << "method " << method;
    EXPECT_LT(topOfBone0, 0.2) << "method " << method;
    EXPECT_LT(asymmetry, 0.08) << "method " << method;
  }
}

// A tetrahedral grid [0, 4]^3 as a vtkUnstructuredGrid (Kuhn split of unit cubes).
vtkSmartPointer<vtkUnstructuredGrid> TetGrid(int n)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  auto id = [n](int i, int j, int k)
  { return static_cast<vtkIdType>((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        pts->InsertNextPoint(i, j, k);
  grid->SetPoints(pts);
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms)
        {
          int c[3] = { i, j, k };
          vtkIdType ids[4];
          ids[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[p[s]];
            ids[s + 1] = id(c[0], c[1], c[2]);
          }
          grid->InsertNextCell(VTK_TETRA, 4, ids);
        }
  return grid;
}

TEST(SkinningWeightsFilter, TetrahedralInputsUseTheirCellsAndInterpolateTheHandles)
{
  auto grid = TetGrid(4);
  // Point handles on nodes, and a bone along the grid line y = z = 3 from x = 0 to 4.
  auto handles =
    Handles({ { 1, 1, 1 }, { 3, 1, 2 }, { 0, 3, 3 }, { 4, 3, 3 } }, { 0, 1 }, { 2, 3 });
  vtkNew<vtkSkinningWeights> filter;
  Result r = RunFilter(filter, grid, handles);
  ASSERT_TRUE(r.Errors.empty()) << r.Errors[0];
  ASSERT_NE(r.Weights, nullptr);
  EXPECT_TRUE(vtkUnstructuredGrid::SafeDownCast(r.Output) != nullptr);
  EXPECT_EQ(Field(r.Output, "SkinningWeightsTetrahedra"), 6 * 64);
  EXPECT_EQ(Field(r.Output, "SkinningWeightsNodes"), 125);
  // One factorisation for the unconstrained solutions, one per active-set re-solve.
  vtkDataArray* iterations = r.Output->GetFieldData()->GetArray("SkinningWeightsIterations");
  ASSERT_NE(iterations, nullptr);
  double resolves = 0.0;
  for (vtkIdType j = 0; j < iterations->GetNumberOfTuples(); ++j)
  {
    resolves += iterations->GetComponent(j, 0);
  }
  EXPECT_EQ(Field(r.Output, "SkinningWeightsFactorizations"), 1.0 + resolves);
  ExpectUnitPartitionAndBounds(r);
  auto at = [&](int i, int j, int k, int c)
  { return r.Weights->GetComponent((k * 5 + j) * 5 + i, c); };
  EXPECT_NEAR(at(1, 1, 1, 0), 1.0, 1e-12);
  EXPECT_NEAR(at(3, 1, 2, 1), 1.0, 1e-12);
  for (int i = 0; i <= 4; ++i)
  {
    EXPECT_NEAR(at(i, 3, 3, 2), 1.0, 1e-12) << i; // the Lagrange property along the bone
  }
  EXPECT_LT(at(1, 1, 1, 1), 1e-12);
}

TEST(SkinningWeightsFilter, CageHandlesAreLinearOnTheCageFacesAndMixWithOtherHandles)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  // Input: a point cloud (sphere points and points on the faces of a cube cage inside it),
  // so the domain is the convex hull. Handles: one point, the cube cage, and a region of
  // the input points.
  auto sphere = Sphere(1.0);
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(-0.3, 0.3, -0.3, 0.3, -0.3, 0.3);
  cube->Update();
  vtkNew<vtkCleanPolyData> cleanCube;
  cleanCube->SetInputConnection(cube->GetOutputPort());
  cleanCube->Update();
  vtkPolyData* cage = cleanCube->GetOutput(); // 8 points, 6 quads
  ASSERT_EQ(cage->GetNumberOfPoints(), 8);

  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkIntArray> region;
  region->SetName("Part");
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    double p[3];
    sphere->GetPoint(i, p);
    pts->InsertNextPoint(p);
    region->InsertNextValue(p[1] > 0.95 ? 0 : -1); // the top cap is region 0
  }
  // Points on the cage triangles (fans of the quads), with their expected weights.
  struct FacePoint
  {
    vtkIdType Id;
    vtkIdType Corner[3];
    double Bary[3];
  };
  std::vector<FacePoint> facePoints;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  vtkNew<vtkIdList> ids;
  vtkCellArray* quads = cage->GetPolys();
  for (quads->InitTraversal(); quads->GetNextCell(ids);)
  {
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      for (int s = 0; s < 4; ++s)
      {
        double a = uni(rng), b = uni(rng);
        if (a + b > 1)
        {
          a = 1 - a;
          b = 1 - b;
        }
        FacePoint f{ 0, { ids->GetId(0), ids->GetId(k), ids->GetId(k + 1) }, { 1 - a - b, a, b } };
        double x[3] = { 0, 0, 0 };
        for (int c = 0; c < 3; ++c)
        {
          double q[3];
          cage->GetPoint(f.Corner[c], q);
          for (int d = 0; d < 3; ++d)
            x[d] += f.Bary[c] * q[d];
        }
        f.Id = pts->InsertNextPoint(x);
        region->InsertNextValue(-1);
        facePoints.push_back(f);
      }
    }
  }
  cloud->SetPoints(pts);
  cloud->GetPointData()->AddArray(region);

  // Handles: point 8 = a point handle at (0, -0.7, 0); points 0..7 the cage.
  auto handles = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> hp;
  hp->DeepCopy(cage->GetPoints());
  const vtkIdType pointHandle = hp->InsertNextPoint(0, -0.7, 0);
  handles->SetPoints(hp);
  handles->SetPolys(cage->GetPolys());
  vtkNew<vtkCellArray> verts;
  verts->InsertNextCell(1, &pointHandle);
  handles->SetVerts(verts);

  vtkNew<vtkSkinningWeights> filter;
  filter->SetRegionArrayName("Part");
  filter->SetEdgeLength(0.08);
  Result r = RunFilter(filter, cloud, handles);
  ASSERT_TRUE(r.Errors.empty()) << r.Errors[0];
  ASSERT_NE(r.Weights, nullptr);
  // Order: point handles, cage vertices (ascending id), regions.
  ASSERT_EQ(r.Weights->GetNumberOfComponents(), 10);
  EXPECT_STREQ(r.Weights->GetComponentName(0), "point 8");
  EXPECT_STREQ(r.Weights->GetComponentName(1), "cage vertex 0");
  EXPECT_STREQ(r.Weights->GetComponentName(9), "region 0");
  ExpectUnitPartitionAndBounds(r);
  // Region 0: the Lagrange property on its points.
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    if (region->GetValue(i) == 0)
    {
      EXPECT_NEAR(r.Weights->GetComponent(i, 9), 1.0, 1e-12);
    }
  }
  // On the cage faces: the barycentric interpolation of the corners' deltas, up to the
  // P1 interpolation between the face samples (spaced at half the edge length).
  double worst = 0.0;
  for (const FacePoint& f : facePoints)
  {
    for (int c = 0; c < 10; ++c)
    {
      double expected = 0.0;
      for (int k = 0; k < 3; ++k)
        if (c == 1 + f.Corner[k])
          expected += f.Bary[k];
      worst = std::max(worst, std::abs(r.Weights->GetComponent(f.Id, c) - expected));
    }
  }
  EXPECT_LT(worst, 0.05);
}

TEST(SkinningWeightsFilter, MaximumInfluencesKeepsTheLargestAndReportsTheChange)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  auto cylinder = Cylinder();
  auto bones =
    Handles({ { 0, -0.8, 0 }, { 0, -0.3, 0 }, { 0, 0.3, 0 }, { 0, 0.8, 0 } }, {}, { 0, 1, 2, 3 });
  vtkNew<vtkSkinningWeights> all;
  Result full = RunFilter(all, cylinder, bones);
  ASSERT_TRUE(full.Errors.empty()) << full.Errors[0];
  EXPECT_EQ(Field(full.Output, "SkinningWeightsTruncationError"), 0.0);
  vtkNew<vtkSkinningWeights> two;
  two->SetMaximumInfluences(1);
  Result k2 = RunFilter(two, cylinder, bones);
  ASSERT_TRUE(k2.Errors.empty()) << k2.Errors[0];
  ASSERT_TRUE(k2.Weights && full.Weights);
  ASSERT_EQ(k2.Weights->GetNumberOfTuples(), cylinder->GetNumberOfPoints());
  ASSERT_EQ(full.Weights->GetNumberOfTuples(), cylinder->GetNumberOfPoints());
  double change = 0.0;
  for (vtkIdType i = 0; i < cylinder->GetNumberOfPoints(); ++i)
  {
    int nonzero = 0;
    double sum = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      const double v = k2.Weights->GetComponent(i, c);
      nonzero += v > 0.0;
      sum += v;
      change = std::max(change, std::abs(v - full.Weights->GetComponent(i, c)));
    }
    EXPECT_LE(nonzero, 1);
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  EXPECT_GT(change, 0.05);
  EXPECT_NEAR(Field(k2.Output, "SkinningWeightsTruncationError"), change, 1e-12);
}

TEST(SkinningWeightsFilter, OpenSurfacesAndPointCloudsUseAnEnclosingDomain)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  vtkNew<vtkSphereSource> half;
  half->SetThetaResolution(16);
  half->SetPhiResolution(12);
  half->SetRadius(1.0);
  half->SetEndTheta(180); // open: the half y >= 0
  auto open = Clean(half);
  auto handles = Handles({ { 0.5, 0.4, 0 }, { -0.5, 0.4, 0 } }, { 0, 1 });
  for (int domain : { vtkSkinningWeights::CONVEX_HULL, vtkSkinningWeights::BOUNDING_BOX })
  {
    vtkNew<vtkSkinningWeights> filter;
    filter->SetDomain(domain);
    filter->SetEdgeLength(0.1);
    Result r = RunFilter(filter, open, handles);
    ASSERT_TRUE(r.Errors.empty()) << r.Errors[0];
    ExpectUnitPartitionAndBounds(r);
  }
  // A handle outside the hull but inside the box.
  auto outside = Handles({ { 0, -0.1, 0 }, { 0.2, 0.3, 0 } }, { 0, 1 });
  vtkNew<vtkSkinningWeights> hull;
  hull->SetEdgeLength(0.1);
  Result r = RunFilter(hull, open, outside);
  ASSERT_EQ(r.Errors.size(), 1u);
  EXPECT_NE(r.Errors[0].find("Handle 0 (point 0) is outside the domain"), std::string::npos)
    << r.Errors[0];
  EXPECT_NE(r.Errors[0].find("is 0.1 away"), std::string::npos) << r.Errors[0];
  vtkNew<vtkSkinningWeights> box;
  box->SetDomain(vtkSkinningWeights::BOUNDING_BOX);
  box->SetEdgeLength(0.1);
  r = RunFilter(box, open, outside);
  EXPECT_TRUE(r.Errors.empty()) << r.Errors[0];
}

TEST(SkinningWeightsFilter, TheEnvelopeDomainMeshesAThinShellAroundAnOpenSurface)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  // A half sphere (a bowl, open) with one handle on each side of its rim, on the surface:
  // the envelope (the Cage Builder's wrap, a thin closed shell round the bowl) is meshed
  // with every input point as a node, and gives valid, mirrored, local weights.
  vtkNew<vtkSphereSource> half;
  half->SetThetaResolution(16);
  half->SetPhiResolution(12);
  half->SetRadius(1.0);
  half->SetEndTheta(180); // the half y >= 0; its rim is y = 0
  auto open = Clean(half);
  auto handles = Handles({ { 1, 0.02, 0 }, { -1, 0.02, 0 } }, { 0, 1 });
  vtkNew<vtkSkinningWeights> envelope;
  envelope->SetDomain(vtkSkinningWeights::ENVELOPE);
  envelope->SetEdgeLength(0.08);
  Result r = RunFilter(envelope, open, handles);
  if (!vtkSkinningWeights::HasCGAL())
  {
    ASSERT_EQ(r.Errors.size(), 1u);
    EXPECT_NE(r.Errors[0].find("DEFORM_USE_CGAL"), std::string::npos) << r.Errors[0];
    return;
  }
  ASSERT_TRUE(r.Errors.empty()) << r.Errors[0];
  ExpectUnitPartitionAndBounds(r);
  // By symmetry x -> -x, the weights are mirrored: the point of the bowl's apex (0, 1, 0)
  // is half way along the shell from both handles.
  vtkIdType apex = -1;
  double best = 1e300;
  for (vtkIdType i = 0; i < open->GetNumberOfPoints(); ++i)
  {
    double p[3];
    open->GetPoint(i, p);
    const double d = p[0] * p[0] + (p[1] - 1) * (p[1] - 1) + p[2] * p[2];
    if (d < best)
    {
      best = d;
      apex = i;
    }
  }
  EXPECT_NEAR(r.Weights->GetComponent(apex, 0), 0.5, 0.05);
  // Near each handle its own weight dominates.
  for (vtkIdType i = 0; i < open->GetNumberOfPoints(); ++i)
  {
    double p[3];
    open->GetPoint(i, p);
    if (p[1] < 0.2 && std::abs(p[0]) > 0.95)
    {
      EXPECT_GT(r.Weights->GetComponent(i, p[0] > 0 ? 0 : 1), 0.8) << i;
    }
  }
}

TEST(SkinningWeightsFilter, BadInputsGiveOneActionableError)
{
  if (!vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built without TetGen";
  auto sphere = Sphere();
  auto expectError = [](Result r, const std::string& text)
  {
    ASSERT_EQ(r.Errors.size(), 1u) << text;
    EXPECT_NE(r.Errors[0].find(text), std::string::npos) << r.Errors[0];
    EXPECT_EQ(r.Output->GetNumberOfPoints(), 0);
  };
  {
    vtkNew<vtkSkinningWeights> filter;
    expectError(RunFilter(filter, sphere, Handles({ { 0, 0, 0 }, { 2.5, 0, 0 } }, { 0, 1 })),
      "Handle 1 (point 1) is outside the domain (the inside of the closed input surface)");
  }
  {
    vtkNew<vtkSkinningWeights> filter;
    expectError(RunFilter(filter, sphere,
                  Handles({ { 0, 0, 0 }, { 0, 0, 0 }, { 0.5, 0, 0 } }, {}, { 0, 1, 2 })),
      "has zero length");
  }
  {
    vtkNew<vtkSkinningWeights> filter;
    filter->SetRegionArrayName("Nope");
    expectError(
      RunFilter(filter, sphere, Handles({ { 0, 0, 0 } }, { 0 })), "no point array \"Nope\"");
  }
  {
    vtkNew<vtkSkinningWeights> filter;
    expectError(RunFilter(filter, sphere, Handles({}, {})), "no handles");
  }
  {
    // Two overlapping spheres in one closed surface: TetGen cannot mesh it.
    vtkNew<vtkAppendPolyData> append;
    append->AddInputData(Sphere(1.0, 0.0));
    append->AddInputData(Sphere(1.0, 0.7));
    append->Update();
    vtkNew<vtkSkinningWeights> filter;
    expectError(
      RunFilter(filter, append->GetOutput(), Handles({ { 0, 0, 0 } }, { 0 })), "intersects itself");
  }
}
TEST(SkinningWeightsFilter, WithoutTetGenOnlyVolumesAreSupported)
{
  if (vtkSkinningWeights::HasTetGen())
    GTEST_SKIP() << "built with TetGen";
  vtkNew<vtkSkinningWeights> filter;
  Result r = RunFilter(filter, Sphere(), Handles({ { 0, 0, 0 } }, { 0 }));
  ASSERT_EQ(r.Errors.size(), 1u);
  EXPECT_NE(r.Errors[0].find("DEFORM_USE_TETGEN=OFF"), std::string::npos) << r.Errors[0];
}
} // namespace

TEST(SkinningWeightsFilter, TheNoneEntryOfParaViewsArrayListMeansNoRegionArray)
{
  vtkNew<vtkSkinningWeights> filter;
  filter->SetRegionArrayName("Part");
  EXPECT_STREQ(filter->GetRegionArrayName(), "Part");
  const vtkMTimeType before = filter->GetMTime();
  filter->SetRegionArrayName("None");
  EXPECT_STREQ(filter->GetRegionArrayName(), "");
  EXPECT_GT(filter->GetMTime(), before);
  filter->SetRegionArrayName(nullptr);
  EXPECT_STREQ(filter->GetRegionArrayName(), "");
}
