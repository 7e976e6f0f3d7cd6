// vtkDeformationFilter, the base class of the deformation filters, tested through its
// smallest concrete filter, Twist Bend Taper (vtkGlobalDeformation), whose core map
// (deform::GlobalDeformation::Map) gives the expected points: every dataset type and the
// output type it gives, the arrays carried (normals and vectors transformed, the rest
// untouched, the input never modified), point precision, the Displacement array, errors
// on non-finite or unsupported input, threads, progress and abort. Twist Bend Taper's own
// map and parameters are tested in TestGlobalDeformationFilter.cxx; the base class's
// composite and temporal handling in TestCompositeBinding.cxx, the control objects in
// TestDeformationFilterControl.cxx, cell quality in TestCellQualityFilter.cxx.
//
// Every expected value here comes from somewhere other than the filter: the VTK-free core
// map, central finite differences of that map, or independent VTK classes
// (vtkPolyDataNormals).
#include "DeformTestUtilities.h"
#include "GlobalDeformation.h"
#include "GlobalDeformationTestUtilities.h"
#include "vtkGlobalDeformation.h"

#include "vtkAbstractArray.h"
#include "vtkAlgorithm.h"
#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyhedron.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStringArray.h"
#include "vtkStructuredGrid.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

using deformtest::MessageObserver;
using namespace globaltest;

namespace
{
// J = d Map / dx by central differences of the core map.
Eigen::Matrix3d FiniteDifferenceJacobian(
  const deform::GlobalDeformation& map, const Eigen::Vector3d& x, double h = 1e-6)
{
  Eigen::Matrix3d J;
  for (int c = 0; c < 3; ++c)
  {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[c] = h;
    J.col(c) = (map.Map(x + e) - map.Map(x - e)) / (2 * h);
  }
  return J;
}

// Mean of a cell's input points (where the filter evaluates J for cell arrays).
Eigen::Vector3d CellCentre(vtkDataSet* ds, vtkIdType c)
{
  vtkNew<vtkIdList> ids;
  ds->GetCellPoints(c, ids);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
  {
    sum += Point(ds, ids->GetId(k));
  }
  return sum / static_cast<double>(ids->GetNumberOfIds());
}

// Disconnected triangles, a duplicated point (same coordinates, different id) and an edge
// shared by three triangles.
vtkSmartPointer<vtkPolyData> MakePolygonSoup()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double xyz[][3] = {
    { 0.0, 0.0, 0.0 }, { 0.5, 0.1, 0.2 }, { 0.1, 0.6, -0.3 },      // triangle A
    { -0.8, -0.7, 0.9 }, { -0.4, -0.9, 0.7 }, { -0.6, -0.3, 1.0 }, // triangle B, disconnected
    { 0.0, 0.0, 0.0 },                                             // duplicate of point 0
    { 0.7, -0.5, -0.6 }, { 0.9, 0.2, -0.8 },                       // the shared edge 7-8
    { 0.3, 0.1, -1.0 }, { 1.1, -0.3, -0.2 }, { 0.6, 0.5, -0.4 },   // its three apexes
    { -0.9, 0.8, 0.1 }, { -0.5, 0.9, -0.2 },                       // with the duplicate
  };
  for (const auto& x : xyz)
  {
    points->InsertNextPoint(x);
  }
  vtkNew<vtkCellArray> polys;
  const vtkIdType tris[][3] = { { 0, 1, 2 }, { 3, 4, 5 }, { 7, 8, 9 }, { 7, 8, 10 }, { 8, 7, 11 },
    { 6, 12, 13 } };
  for (const auto& t : tris)
  {
    polys->InsertNextCell(3, t);
  }
  auto soup = vtkSmartPointer<vtkPolyData>::New();
  soup->SetPoints(points);
  soup->SetPolys(polys);
  return soup;
}

// Deterministic pseudo-random points in [-1, 1]^3.
vtkSmartPointer<vtkPoints> RandomPoints(vtkIdType n, int type, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(type);
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double x = uniform(rng);
    const double y = uniform(rng);
    const double z = uniform(rng);
    points->SetPoint(i, x, y, z);
  }
  return points;
}

// One vertex cell per point.
vtkSmartPointer<vtkCellArray> VertexCells(vtkIdType n)
{
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    offsets->SetValue(i, i);
    connectivity->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  return cells;
}

// A polyhedron cube (ids 0-7) given by its face stream, and a tetra (ids 8-11).
vtkSmartPointer<vtkUnstructuredGrid> MakeGridWithPolyhedron()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double cube[8][3] = { { -0.5, -0.5, -0.5 }, { 0.4, -0.5, -0.5 }, { 0.4, 0.45, -0.5 },
    { -0.5, 0.45, -0.5 }, { -0.5, -0.5, 0.55 }, { 0.4, -0.5, 0.55 }, { 0.4, 0.45, 0.55 },
    { -0.5, 0.45, 0.55 } };
  for (const auto& x : cube)
  {
    points->InsertNextPoint(x);
  }
  points->InsertNextPoint(0.6, 0.6, 0.6);
  points->InsertNextPoint(1.1, 0.6, 0.7);
  points->InsertNextPoint(0.7, 1.0, 0.5);
  points->InsertNextPoint(0.8, 0.8, 1.1);

  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  const vtkIdType cubeIds[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  const vtkIdType faces[] = {
    4, 0, 3, 2, 1, // bottom (outward -z)
    4, 4, 5, 6, 7, // top
    4, 0, 1, 5, 4, // front
    4, 1, 2, 6, 5, // right
    4, 2, 3, 7, 6, // back
    4, 3, 0, 4, 7, // left
  };
  grid->InsertNextCell(VTK_POLYHEDRON, 8, cubeIds, 6, faces);
  const vtkIdType tetra[4] = { 8, 9, 10, 11 };
  grid->InsertNextCell(VTK_TETRA, 4, tetra);
  return grid;
}

// A curved 4 x 3 x 5 structured grid.
vtkSmartPointer<vtkStructuredGrid> MakeStructuredGrid()
{
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(4, 3, 5);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < 5; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 4; ++i)
      {
        const double x = -0.9 + 0.6 * i;
        const double y = -0.8 + 0.7 * j + 0.1 * std::sin(x);
        const double z = -1.0 + 0.5 * k + 0.05 * x * y;
        points->InsertNextPoint(x, y, z);
      }
    }
  }
  grid->SetPoints(points);
  return grid;
}

vtkSmartPointer<vtkImageData> MakeImage()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(2, 7, -1, 2, 0, 3);
  image->SetOrigin(-1.2, -0.1, -0.7);
  image->SetSpacing(0.3, 0.25, 0.4);
  return image;
}

vtkSmartPointer<vtkRectilinearGrid> MakeRectilinearGrid()
{
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  grid->SetExtent(1, 4, 0, 3, -2, 1);
  const double xs[4] = { -0.9, -0.2, 0.1, 0.95 };
  const double ys[4] = { -1.0, -0.6, 0.3, 0.8 };
  const double zs[4] = { -0.7, 0.0, 0.2, 1.05 };
  vtkNew<vtkDoubleArray> x;
  vtkNew<vtkDoubleArray> y;
  vtkNew<vtkDoubleArray> z;
  for (int i = 0; i < 4; ++i)
  {
    x->InsertNextValue(xs[i]);
    y->InsertNextValue(ys[i]);
    z->InsertNextValue(zs[i]);
  }
  grid->SetXCoordinates(x);
  grid->SetYCoordinates(y);
  grid->SetZCoordinates(z);
  return grid;
}

// Same name, shape and values (data arrays by component, string arrays by value).
::testing::AssertionResult SameArray(vtkAbstractArray* a, vtkAbstractArray* b)
{
  if (!a || !b)
  {
    return ::testing::AssertionFailure()
      << "missing array " << (a ? a->GetName() : "") << (b ? b->GetName() : "");
  }
  const std::string name = a->GetName() ? a->GetName() : "";
  if (name != (b->GetName() ? b->GetName() : "") ||
    a->GetNumberOfTuples() != b->GetNumberOfTuples() ||
    a->GetNumberOfComponents() != b->GetNumberOfComponents() ||
    a->GetDataType() != b->GetDataType())
  {
    return ::testing::AssertionFailure() << "array '" << name << "' differs in name/shape/type";
  }
  auto* sa = vtkStringArray::SafeDownCast(a);
  auto* sb = vtkStringArray::SafeDownCast(b);
  auto* da = vtkDataArray::SafeDownCast(a);
  auto* db = vtkDataArray::SafeDownCast(b);
  if (sa && sb)
  {
    for (vtkIdType i = 0; i < sa->GetNumberOfValues(); ++i)
    {
      if (sa->GetValue(i) != sb->GetValue(i))
      {
        return ::testing::AssertionFailure() << "string array '" << name << "' differs at " << i;
      }
    }
    return ::testing::AssertionSuccess();
  }
  if (da && db)
  {
    for (vtkIdType i = 0; i < da->GetNumberOfTuples(); ++i)
    {
      for (int k = 0; k < da->GetNumberOfComponents(); ++k)
      {
        if (da->GetComponent(i, k) != db->GetComponent(i, k))
        {
          return ::testing::AssertionFailure()
            << "array '" << name << "' differs at tuple " << i << " component " << k;
        }
      }
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "array '" << name << "' of unexpected class";
}

// The same arrays in both, with the same values. None at all fails unless `mayBeEmpty`:
// a comparison of two failed outputs must not pass.
::testing::AssertionResult SameArrays(
  vtkFieldData* expected, vtkFieldData* got, bool mayBeEmpty = false)
{
  if ((!mayBeEmpty && expected->GetNumberOfArrays() == 0) ||
    expected->GetNumberOfArrays() != got->GetNumberOfArrays())
  {
    return ::testing::AssertionFailure() << expected->GetNumberOfArrays() << " arrays expected, "
                                         << got->GetNumberOfArrays() << " found";
  }
  for (int a = 0; a < expected->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* e = expected->GetAbstractArray(a);
    auto r = SameArray(e, got->GetAbstractArray(e->GetName()));
    if (!r)
    {
      return r;
    }
  }
  return ::testing::AssertionSuccess();
}
} // namespace

//==============================================================================
// 1. Every input type deforms to its own type (image and rectilinear to structured).

TEST(DeformationFilter, NonManifoldPolygonSoupDeformsPointByPoint)
{
  auto soup = MakePolygonSoup();
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> outObject = Deform(soup, p);
    auto* out = vtkPolyData::SafeDownCast(outObject);
    ASSERT_TRUE(out) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(soup, out, p, 1e-12));
    EXPECT_TRUE(SameCells(soup->GetPolys(), out->GetPolys())) << p.Name;
    // The duplicated point lands on its twin.
    EXPECT_EQ(Point(out, 0), Point(out, 6)) << p.Name;
  }
}

TEST(DeformationFilter, PointCloudWithVertexCellsDeforms)
{
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(RandomPoints(300, VTK_FLOAT, 7));
  cloud->SetVerts(VertexCells(300));
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> outObject = Deform(cloud, p);
    auto* out = vtkPolyData::SafeDownCast(outObject);
    ASSERT_TRUE(out) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(cloud, out, p, 1e-6));
    EXPECT_TRUE(SameCells(cloud->GetVerts(), out->GetVerts())) << p.Name;
    EXPECT_EQ(out->GetNumberOfPolys(), 0);
  }
}

TEST(DeformationFilter, PointCloudWithoutCellsDeforms)
{
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(RandomPoints(250, VTK_DOUBLE, 11));
  ASSERT_EQ(cloud->GetNumberOfCells(), 0);
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> outObject = Deform(cloud, p);
    auto* out = vtkPolyData::SafeDownCast(outObject);
    ASSERT_TRUE(out) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(cloud, out, p, 1e-12));
    EXPECT_EQ(out->GetNumberOfCells(), 0);
  }
}

TEST(DeformationFilter, UnstructuredGridKeepsPolyhedronFaces)
{
  auto grid = MakeGridWithPolyhedron();
  ASSERT_EQ(grid->GetNumberOfCells(), 2);
  ASSERT_NE(grid->GetFaces(), nullptr);
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> outObject = Deform(grid, p);
    auto* out = vtkUnstructuredGrid::SafeDownCast(outObject);
    ASSERT_TRUE(out) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(grid, out, p, 1e-12));
    ASSERT_EQ(out->GetNumberOfCells(), 2) << p.Name;
    EXPECT_EQ(out->GetCellType(0), VTK_POLYHEDRON) << p.Name;
    EXPECT_EQ(out->GetCellType(1), VTK_TETRA) << p.Name;
    ASSERT_NE(out->GetFaces(), nullptr) << p.Name << ": the polyhedron face stream is lost";
    EXPECT_TRUE(SameArray(grid->GetFaces(), out->GetFaces())) << p.Name;
    ASSERT_NE(out->GetFaceLocations(), nullptr) << p.Name;
    EXPECT_TRUE(SameArray(grid->GetFaceLocations(), out->GetFaceLocations())) << p.Name;
    EXPECT_TRUE(SameCells(grid->GetCells(), out->GetCells())) << p.Name;

    // The polyhedron cell of the output is built from the faces and the deformed points.
    auto* polyhedron = vtkPolyhedron::SafeDownCast(out->GetCell(0));
    ASSERT_NE(polyhedron, nullptr) << p.Name;
    EXPECT_EQ(polyhedron->GetNumberOfFaces(), 6) << p.Name;
    EXPECT_EQ(polyhedron->GetNumberOfPoints(), 8) << p.Name;
    vtkCell* face = polyhedron->GetFace(3);
    ASSERT_NE(face, nullptr);
    ASSERT_EQ(face->GetNumberOfPoints(), 4);
    EXPECT_EQ(face->GetPointId(0), 1);
    double x[3];
    face->GetPoints()->GetPoint(0, x);
    EXPECT_EQ(Eigen::Vector3d(x[0], x[1], x[2]), Point(out, 1)) << p.Name;
  }
}

TEST(DeformationFilter, StructuredGridKeepsItsDimensions)
{
  auto grid = MakeStructuredGrid();
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> outObject = Deform(grid, p);
    auto* out = vtkStructuredGrid::SafeDownCast(outObject);
    ASSERT_TRUE(out) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(grid, out, p, 1e-12));
    int dims[3];
    out->GetDimensions(dims);
    EXPECT_EQ(dims[0], 4);
    EXPECT_EQ(dims[1], 3);
    EXPECT_EQ(dims[2], 5);
    EXPECT_EQ(out->GetNumberOfCells(), grid->GetNumberOfCells());
  }
}

TEST(DeformationFilter, ImageDataBecomesAStructuredGridWithTheSameExtent)
{
  auto image = MakeImage();
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("Density");
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    scalars->InsertNextValue(0.5 * i - 3);
  }
  image->GetPointData()->SetScalars(scalars);
  for (const auto& p : ParameterSets())
  {
    auto object = Deform(image, p);
    auto* out = vtkStructuredGrid::SafeDownCast(object);
    ASSERT_TRUE(out) << p.Name << ": output is a " << (object ? object->GetClassName() : "null");
    EXPECT_TRUE(PointsMatchCoreMap(image, out, p, 1e-12));
    int extent[6];
    out->GetExtent(extent);
    const int* expected = image->GetExtent();
    for (int k = 0; k < 6; ++k)
    {
      EXPECT_EQ(extent[k], expected[k]) << p.Name << " extent[" << k << "]";
    }
    int dims[3];
    out->GetDimensions(dims);
    EXPECT_EQ(dims[0], 6);
    EXPECT_EQ(dims[1], 4);
    EXPECT_EQ(dims[2], 4);
    EXPECT_EQ(out->GetNumberOfCells(), image->GetNumberOfCells());
    EXPECT_TRUE(SameArray(scalars, out->GetPointData()->GetScalars())) << p.Name;
  }
}

TEST(DeformationFilter, RectilinearGridBecomesAStructuredGridWithTheSameExtent)
{
  auto grid = MakeRectilinearGrid();
  for (const auto& p : ParameterSets())
  {
    auto object = Deform(grid, p);
    auto* out = vtkStructuredGrid::SafeDownCast(object);
    ASSERT_TRUE(out) << p.Name << ": output is a " << (object ? object->GetClassName() : "null");
    EXPECT_TRUE(PointsMatchCoreMap(grid, out, p, 1e-12));
    int extent[6];
    out->GetExtent(extent);
    const int* expected = grid->GetExtent();
    for (int k = 0; k < 6; ++k)
    {
      EXPECT_EQ(extent[k], expected[k]) << p.Name << " extent[" << k << "]";
    }
    EXPECT_EQ(out->GetNumberOfCells(), grid->GetNumberOfCells());
  }
}

TEST(DeformationFilter, OrientedImageDataUsesItsPhysicalPoints)
{
  auto image = MakeImage();
  // A rotation of 30 degrees about z: physical point = origin + D (ijk * spacing).
  const double c = std::cos(Pi / 6), s = std::sin(Pi / 6);
  const double D[9] = { c, -s, 0, s, c, 0, 0, 0, 1 };
  image->SetDirectionMatrix(D);
  vtkNew<vtkIntArray> cellIds;
  cellIds->SetName("CellId");
  for (vtkIdType i = 0; i < image->GetNumberOfCells(); ++i)
  {
    cellIds->InsertNextValue(static_cast<int>(3 * i));
  }
  image->GetCellData()->AddArray(cellIds);
  const int* extent = image->GetExtent();
  const double* origin = image->GetOrigin();
  const double* spacing = image->GetSpacing();
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> object = Deform(image, p);
    auto* out = vtkStructuredGrid::SafeDownCast(object);
    ASSERT_TRUE(out) << p.Name;
    ASSERT_EQ(out->GetNumberOfPoints(), image->GetNumberOfPoints());
    deform::GlobalDeformation map(ToCore(p));
    double worst = 0;
    vtkIdType id = 0;
    for (int k = extent[4]; k <= extent[5]; ++k)
    {
      for (int j = extent[2]; j <= extent[3]; ++j)
      {
        for (int i = extent[0]; i <= extent[1]; ++i, ++id)
        {
          const Eigen::Vector3d local(i * spacing[0], j * spacing[1], k * spacing[2]);
          const Eigen::Vector3d x = Eigen::Vector3d(origin[0], origin[1], origin[2]) +
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(D) * local;
          worst = std::max(worst, (Point(out, id) - map.Map(x)).cwiseAbs().maxCoeff());
        }
      }
    }
    EXPECT_LT(worst, 1e-12) << p.Name;
    EXPECT_TRUE(SameArray(cellIds, out->GetCellData()->GetArray("CellId"))) << p.Name;
  }
}

TEST(DeformationFilter, OutputTypeFollowsTheInputWhenItChanges)
{
  vtkNew<vtkGlobalDeformation> filter;
  Configure(filter, ParameterSets()[2]);
  auto sphere = MakeSphere(8);
  auto grid = MakeGridWithPolyhedron();
  auto image = MakeImage();
  filter->SetInputData(sphere);
  filter->Update();
  EXPECT_TRUE(vtkPolyData::SafeDownCast(filter->GetOutputDataObject(0)));
  filter->SetInputData(grid);
  filter->Update();
  EXPECT_TRUE(vtkUnstructuredGrid::SafeDownCast(filter->GetOutputDataObject(0)));
  EXPECT_TRUE(PointsMatchCoreMap(grid, filter->GetOutputDataObject(0), ParameterSets()[2], 1e-12));
  filter->SetInputData(image);
  filter->Update();
  EXPECT_TRUE(vtkStructuredGrid::SafeDownCast(filter->GetOutputDataObject(0)));
  EXPECT_TRUE(PointsMatchCoreMap(image, filter->GetOutputDataObject(0), ParameterSets()[2], 1e-12));
  filter->SetInputData(sphere);
  filter->Update();
  EXPECT_TRUE(vtkPolyData::SafeDownCast(filter->GetOutputDataObject(0)));
  EXPECT_TRUE(PointsMatchCoreMap(sphere, filter->GetOutputDataObject(0), ParameterSets()[2], 1e-6));
}

TEST(DeformationFilter, EmptyInputGivesAnEmptyOutputWithoutMessages)
{
  vtkNew<vtkPolyData> empty;
  vtkNew<vtkGlobalDeformation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  Configure(filter, ParameterSets()[0]);
  filter->ComputeDisplacementOn();
  filter->ComputeJacobianDeterminantOn();
  filter->SetInputData(empty);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty()) << messages->Errors[0];
  EXPECT_TRUE(messages->Warnings.empty()) << messages->Warnings[0];
  EXPECT_EQ(NumberOfOutputPoints(filter), 0);
}

//==============================================================================
// 2. Arrays are passed through; the input is never modified.

TEST(DeformationFilter, PassesPointCellStringAndFieldArraysAndLeavesTheInputUnchanged)
{
  auto sphere = MakeSphere(12);
  const vtkIdType np = sphere->GetNumberOfPoints();
  const vtkIdType nc = sphere->GetNumberOfCells();

  vtkNew<vtkDoubleArray> temperature;
  temperature->SetName("Temperature");
  vtkNew<vtkStringArray> labels;
  labels->SetName("Label");
  vtkNew<vtkDoubleArray> velocity;
  velocity->SetName("Velocity");
  velocity->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < np; ++i)
  {
    temperature->InsertNextValue(300 + 0.25 * i);
    labels->InsertNextValue("p" + std::to_string(i));
    velocity->InsertNextTuple3(0.1 * i, 1.0, -0.5);
  }
  sphere->GetPointData()->SetScalars(temperature);
  sphere->GetPointData()->AddArray(labels);
  sphere->GetPointData()->SetVectors(velocity); // transformed, but the input must stay intact

  vtkNew<vtkIntArray> material;
  material->SetName("Material");
  for (vtkIdType c = 0; c < nc; ++c)
  {
    material->InsertNextValue(static_cast<int>(c % 5));
  }
  sphere->GetCellData()->SetScalars(material);

  vtkNew<vtkDoubleArray> run;
  run->SetName("Run");
  run->InsertNextValue(42);
  run->InsertNextValue(-1.5);
  vtkNew<vtkStringArray> author;
  author->SetName("Author");
  author->InsertNextValue("Barr");
  sphere->GetFieldData()->AddArray(run);
  sphere->GetFieldData()->AddArray(author);

  vtkNew<vtkPolyData> before;
  before->DeepCopy(sphere);

  for (const auto& p : ParameterSets())
  {
    vtkNew<vtkGlobalDeformation> filter;
    Configure(filter, p);
    filter->ComputeDisplacementOn();
    filter->ComputeJacobianDeterminantOn();
    filter->SetInputData(sphere);
    filter->Update();
    auto* out = vtkPolyData::SafeDownCast(filter->GetOutput());
    ASSERT_TRUE(out);
    ASSERT_EQ(out->GetNumberOfPoints(), np);

    EXPECT_TRUE(SameArray(temperature, out->GetPointData()->GetScalars())) << p.Name;
    EXPECT_TRUE(SameArray(labels, out->GetPointData()->GetAbstractArray("Label"))) << p.Name;
    EXPECT_TRUE(SameArray(material, out->GetCellData()->GetScalars())) << p.Name;
    EXPECT_TRUE(SameArray(run, out->GetFieldData()->GetAbstractArray("Run"))) << p.Name;
    EXPECT_TRUE(SameArray(author, out->GetFieldData()->GetAbstractArray("Author"))) << p.Name;
    EXPECT_NE(out->GetPointData()->GetNormals(), sphere->GetPointData()->GetNormals());
    EXPECT_NE(out->GetPointData()->GetVectors(), nullptr);
    EXPECT_NE(out->GetPointData()->GetArray("Displacement"), nullptr);

    // The input: same points, same arrays, bit for bit.
    ASSERT_EQ(sphere->GetNumberOfPoints(), before->GetNumberOfPoints());
    EXPECT_EQ(deformtest::MaxPointDistance(sphere, before), 0.0) << p.Name;
    EXPECT_EQ(
      sphere->GetPointData()->GetNumberOfArrays(), before->GetPointData()->GetNumberOfArrays())
      << p.Name;
    EXPECT_TRUE(SameArrays(before->GetPointData(), sphere->GetPointData(), true)) << p.Name;
    EXPECT_TRUE(SameArrays(before->GetCellData(), sphere->GetCellData(), true)) << p.Name;
    EXPECT_TRUE(SameArrays(before->GetFieldData(), sphere->GetFieldData(), true)) << p.Name;
    EXPECT_TRUE(SameCells(before->GetPolys(), sphere->GetPolys())) << p.Name;
  }
}

//==============================================================================
// 3. Normals: J^-T n, renormalised; consistent with the deformed surface.

namespace
{
std::vector<Params> NormalsParameterSets()
{
  std::vector<Params> sets;
  {
    // 1/k = 180 / (40 pi) = 1.43, beyond the sphere (radius 0.9 around a point ~0.3 from
    // the axis' origin): no inversion, so surface and J^-T n agree on orientation.
    Params p =
      MakeParams("Bend", vtkGlobalDeformation::BEND, { 0.05, 0.1, -0.1 }, { 0.2, -0.3, 1 }, 40);
    p.BendDirection[0] = 1;
    p.BendDirection[1] = 0.3;
    p.BendDirection[2] = 0;
    sets.push_back(p);
  }
  sets.push_back(
    MakeParams("Twist", vtkGlobalDeformation::TWIST, { 0.1, 0.0, -0.1 }, { 1, 1, 2 }, 100));
  return sets;
}
} // namespace

TEST(DeformationFilter, PointNormalsMatchTheDeformedSurfaceAndInverseTransposeJacobian)
{
  auto sphere = MakeSphere(64);
  vtkDataArray* inNormals = sphere->GetPointData()->GetNormals();
  ASSERT_NE(inNormals, nullptr);
  for (const auto& p : NormalsParameterSets())
  {
    vtkNew<vtkGlobalDeformation> filter;
    Configure(filter, p);
    filter->SetInputData(sphere);
    filter->Update();
    auto* out = vtkPolyData::SafeDownCast(filter->GetOutput());
    ASSERT_NE(out, nullptr);
    vtkDataArray* normals = out->GetPointData()->GetNormals();
    ASSERT_NE(normals, nullptr) << p.Name;
    ASSERT_EQ(normals->GetNumberOfTuples(), sphere->GetNumberOfPoints());
    EXPECT_EQ(filter->GetNumberOfInvertedPoints(), 0) << p.Name;

    auto reference = SurfaceNormals(out, false);
    vtkDataArray* surfaceNormals = reference->GetPointData()->GetNormals();
    ASSERT_NE(surfaceNormals, nullptr);
    deform::GlobalDeformation map(ToCore(p));

    double worstLength = 0, maxChange = 0, worstSurface = 0, sumSurface = 0, worstJacobian = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      const Eigen::Vector3d n = Tuple3(normals, i);
      const Eigen::Vector3d n0 = Tuple3(inNormals, i);
      worstLength = std::max(worstLength, std::abs(n.norm() - 1));
      maxChange = std::max(maxChange, AngleDegrees(n, n0));
      const double surfaceAngle = AngleDegrees(n, Tuple3(surfaceNormals, i));
      worstSurface = std::max(worstSurface, surfaceAngle);
      sumSurface += surfaceAngle;
      const Eigen::Matrix3d J = FiniteDifferenceJacobian(map, Point(sphere, i));
      const Eigen::Vector3d expected = (J.inverse().transpose() * n0).normalized();
      worstJacobian = std::max(worstJacobian, (n - expected).cwiseAbs().maxCoeff());
    }
    const double meanSurface = sumSurface / out->GetNumberOfPoints();
    EXPECT_LT(worstLength, 1e-6) << p.Name << ": normals are not unit length";
    EXPECT_GT(maxChange, 10.0) << p.Name << ": normals were not transformed";
    EXPECT_LT(worstSurface, 2.0) << p.Name << ": worst angle to vtkPolyDataNormals";
    EXPECT_LT(meanSurface, 0.5) << p.Name << ": mean angle to vtkPolyDataNormals";
    EXPECT_LT(worstJacobian, 1e-5) << p.Name << ": differs from J^-T n (finite differences)";
  }
}

TEST(DeformationFilter, CellNormalsAreTransformedAtTheCellCentre)
{
  for (const auto& p : NormalsParameterSets())
  {
    // Angle to the deformed flat faces' own normals (vtkPolyDataNormals), worst and mean,
    // at two resolutions: J^-T n at the centre and the chord triangle's normal differ at
    // first order in the cell size, so the gap must halve when the cells do.
    double worstFace[2] = { 0, 0 };
    double meanFace[2] = { 0, 0 };
    const int resolutions[2] = { 32, 64 };
    for (int r = 0; r < 2; ++r)
    {
      auto withCellNormals = SurfaceNormals(MakeSphere(resolutions[r]), true);
      vtkDataArray* inCellNormals = withCellNormals->GetCellData()->GetNormals();
      ASSERT_NE(inCellNormals, nullptr);
      vtkNew<vtkGlobalDeformation> filter;
      Configure(filter, p);
      filter->SetInputData(withCellNormals);
      filter->Update();
      auto* out = vtkPolyData::SafeDownCast(filter->GetOutput());
      ASSERT_NE(out, nullptr);
      vtkDataArray* cellNormals = out->GetCellData()->GetNormals();
      ASSERT_NE(cellNormals, nullptr) << p.Name;
      ASSERT_NE(cellNormals, inCellNormals) << p.Name;
      ASSERT_EQ(cellNormals->GetNumberOfTuples(), withCellNormals->GetNumberOfCells());

      auto reference = SurfaceNormals(out, true);
      vtkDataArray* faceNormals = reference->GetCellData()->GetNormals();
      ASSERT_NE(faceNormals, nullptr);
      deform::GlobalDeformation map(ToCore(p));
      double worstLength = 0, maxChange = 0, worstJacobian = 0, sumFace = 0;
      for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
      {
        const Eigen::Vector3d n = Tuple3(cellNormals, c);
        const Eigen::Vector3d n0 = Tuple3(inCellNormals, c);
        worstLength = std::max(worstLength, std::abs(n.norm() - 1));
        maxChange = std::max(maxChange, AngleDegrees(n, n0));
        const Eigen::Matrix3d J = FiniteDifferenceJacobian(map, CellCentre(withCellNormals, c));
        const Eigen::Vector3d expected = (J.inverse().transpose() * n0).normalized();
        worstJacobian = std::max(worstJacobian, (n - expected).cwiseAbs().maxCoeff());
        const double faceAngle = AngleDegrees(n, Tuple3(faceNormals, c));
        worstFace[r] = std::max(worstFace[r], faceAngle);
        sumFace += faceAngle;
      }
      meanFace[r] = sumFace / out->GetNumberOfCells();
      EXPECT_LT(worstLength, 1e-6) << p.Name << ": cell normals are not unit length";
      EXPECT_GT(maxChange, 10.0) << p.Name << ": cell normals were not transformed";
      EXPECT_LT(worstJacobian, 1e-5) << p.Name << ": differs from J^-T n at the cell centre";
      EXPECT_LT(worstFace[r], 90.0) << p.Name << ": a cell normal is flipped";
    }
    EXPECT_LT(worstFace[1], 0.6 * worstFace[0]) << p.Name << ": no first-order convergence";
    EXPECT_LT(meanFace[1], 0.6 * meanFace[0]) << p.Name << ": no first-order convergence";
    EXPECT_LT(meanFace[1], 2.0) << p.Name;
  }
}

//==============================================================================
// 4. Vectors: J v.

TEST(DeformationFilter, VectorsAreMappedByTheJacobian)
{
  auto sphere = MakeSphere(24, vtkAlgorithm::DOUBLE_PRECISION);
  const vtkIdType np = sphere->GetNumberOfPoints();
  const vtkIdType nc = sphere->GetNumberOfCells();
  auto makeField = [&](const char* name, vtkIdType n, double phase)
  {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      a->SetTuple3(i, std::sin(0.3 * i + phase), std::cos(0.7 * i - phase), 0.5 + 0.01 * i);
    }
    return a;
  };
  auto active = makeField("V", np, 0.0);
  auto named = makeField("W", np, 1.0);
  auto untouched = makeField("Untouched", np, 2.0);
  auto cellActive = makeField("CV", nc, 3.0);
  sphere->GetPointData()->SetVectors(active);
  sphere->GetPointData()->AddArray(named);
  sphere->GetPointData()->AddArray(untouched);
  sphere->GetCellData()->SetVectors(cellActive);

  for (const auto& p : ParameterSets())
  {
    vtkNew<vtkGlobalDeformation> filter;
    Configure(filter, p);
    filter->AddGeometricVectorArray("W");
    ASSERT_EQ(filter->GetNumberOfGeometricVectorArrays(), 1);
    filter->SetInputData(sphere);
    filter->Update();
    auto* out = filter->GetOutput();
    ASSERT_EQ(out->GetNumberOfPoints(), np) << p.Name;
    vtkDataArray* v = out->GetPointData()->GetVectors();
    vtkDataArray* w = out->GetPointData()->GetArray("W");
    vtkDataArray* cv = out->GetCellData()->GetVectors();
    ASSERT_NE(v, nullptr) << p.Name;
    ASSERT_NE(w, nullptr) << p.Name;
    ASSERT_NE(cv, nullptr) << p.Name;
    EXPECT_STREQ(v->GetName(), "V");
    EXPECT_STREQ(cv->GetName(), "CV");
    EXPECT_TRUE(SameArray(untouched, out->GetPointData()->GetArray("Untouched"))) << p.Name;

    deform::GlobalDeformation map(ToCore(p));
    const double eps = 1e-6;
    auto directional = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& dir)
    { return Eigen::Vector3d((map.Map(x + eps * dir) - map.Map(x - eps * dir)) / (2 * eps)); };
    double worstV = 0, worstW = 0, worstCell = 0, changed = 0;
    vtkIdType kinks = 0;
    for (vtkIdType i = 0; i < np; ++i)
    {
      const Eigen::Vector3d x = Point(sphere, i);
      if (p.Limit)
      {
        // Central differences straddling a range end see a kink; skip those few points.
        Eigen::Vector3d a(p.Axis[0], p.Axis[1], p.Axis[2]);
        const double t =
          (x - Eigen::Vector3d(p.Origin[0], p.Origin[1], p.Origin[2])).dot(a.normalized());
        if (std::abs(t - p.Range[0]) < 1e-4 || std::abs(t - p.Range[1]) < 1e-4)
        {
          ++kinks;
          continue;
        }
      }
      worstV = std::max(worstV, (Tuple3(v, i) - directional(x, Tuple3(active, i))).norm());
      worstW = std::max(worstW, (Tuple3(w, i) - directional(x, Tuple3(named, i))).norm());
      changed = std::max(changed, (Tuple3(v, i) - Tuple3(active, i)).norm());
    }
    for (vtkIdType c = 0; c < nc; ++c)
    {
      worstCell = std::max(worstCell,
        (Tuple3(cv, c) - directional(CellCentre(sphere, c), Tuple3(cellActive, c))).norm());
    }
    EXPECT_LT(kinks, 5) << p.Name;
    EXPECT_LT(worstV, 1e-7) << p.Name << ": active point vectors";
    EXPECT_LT(worstW, 1e-7) << p.Name << ": AddGeometricVectorArray vectors";
    EXPECT_LT(worstCell, 1e-7) << p.Name << ": cell vectors at the cell centres";
    EXPECT_GT(changed, 0.05) << p.Name << ": the vectors were not transformed";
  }
}

TEST(DeformationFilter, NamedNormalArraysUseTheInverseTransposeAndOtherShapesWarn)
{
  auto sphere = MakeSphere(24, vtkAlgorithm::DOUBLE_PRECISION);
  const vtkIdType np = sphere->GetNumberOfPoints();
  // A non-active copy of the normals, named as a normal array, and a 2-component array
  // named as a vector array (cannot be transformed: passed through with a warning).
  vtkNew<vtkDoubleArray> other;
  other->DeepCopy(sphere->GetPointData()->GetNormals());
  other->SetName("OtherNormals");
  vtkNew<vtkDoubleArray> flat;
  flat->SetName("Flat");
  flat->SetNumberOfComponents(2);
  for (vtkIdType i = 0; i < np; ++i)
  {
    flat->InsertNextTuple2(i, -i);
  }
  sphere->GetPointData()->AddArray(other);
  sphere->GetPointData()->AddArray(flat);
  for (const auto& p : NormalsParameterSets())
  {
    vtkNew<vtkGlobalDeformation> filter;
    vtkNew<MessageObserver> messages;
    messages->Watch(filter);
    Configure(filter, p);
    filter->TransformNormalsOff(); // the active normals stay as they are
    filter->AddGeometricNormalArray("OtherNormals");
    filter->AddGeometricVectorArray("Flat");
    filter->SetInputData(sphere);
    filter->Update();
    auto* out = filter->GetOutput();
    ASSERT_EQ(out->GetNumberOfPoints(), np);
    vtkDataArray* transformed = out->GetPointData()->GetArray("OtherNormals");
    ASSERT_NE(transformed, nullptr);
    EXPECT_TRUE(SameArray(sphere->GetPointData()->GetNormals(), out->GetPointData()->GetNormals()))
      << p.Name << ": TransformNormals off must pass the active normals through";
    EXPECT_TRUE(SameArray(flat, out->GetPointData()->GetArray("Flat"))) << p.Name;
    ASSERT_EQ(messages->Warnings.size(), 1u) << p.Name;
    EXPECT_NE(messages->Warnings[0].find("Flat"), std::string::npos) << messages->Warnings[0];
    EXPECT_NE(messages->Warnings[0].find("2 components"), std::string::npos)
      << messages->Warnings[0];
    deform::GlobalDeformation map(ToCore(p));
    double worst = 0;
    for (vtkIdType i = 0; i < np; ++i)
    {
      const Eigen::Matrix3d J = FiniteDifferenceJacobian(map, Point(sphere, i));
      const Eigen::Vector3d expected = (J.inverse().transpose() * Tuple3(other, i)).normalized();
      worst = std::max(worst, (Tuple3(transformed, i) - expected).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-6) << p.Name;
  }
}

//==============================================================================
// 5. Precision of the points is kept.

TEST(DeformationFilter, KeepsFloatAndDoublePointPrecision)
{
  for (int precision : { vtkAlgorithm::SINGLE_PRECISION, vtkAlgorithm::DOUBLE_PRECISION })
  {
    auto sphere = MakeSphere(20, precision);
    const int type = precision == vtkAlgorithm::SINGLE_PRECISION ? VTK_FLOAT : VTK_DOUBLE;
    ASSERT_EQ(sphere->GetPoints()->GetDataType(), type);
    for (const auto& p : ParameterSets())
    {
      vtkSmartPointer<vtkDataObject> outObject = Deform(sphere, p);
      auto* out = vtkPolyData::SafeDownCast(outObject);
      ASSERT_TRUE(out);
      ASSERT_NE(out->GetPoints(), nullptr);
      EXPECT_EQ(out->GetPoints()->GetDataType(), type) << p.Name;
      EXPECT_TRUE(PointsMatchCoreMap(sphere, out, p, type == VTK_FLOAT ? 1e-6 : 1e-12));
    }
  }
}

TEST(DeformationFilter, IntegerPointsBecomeDoublePoints)
{
  vtkNew<vtkPoints> points;
  points->SetDataType(VTK_INT);
  for (int i = -2; i <= 2; ++i)
  {
    for (int j = -1; j <= 1; ++j)
    {
      points->InsertNextPoint(i, j, i * j);
    }
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  for (const auto& p : ParameterSets())
  {
    vtkSmartPointer<vtkDataObject> outObject = Deform(cloud, p);
    auto* out = vtkPolyData::SafeDownCast(outObject);
    ASSERT_TRUE(out && out->GetPoints());
    EXPECT_EQ(out->GetPoints()->GetDataType(), VTK_DOUBLE) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(cloud, out, p, 1e-12));
  }
}

//==============================================================================
// 6. The optional Displacement output.

TEST(DeformationFilter, DisplacementIsTheMovementOfEachPoint)
{
  for (int precision : { vtkAlgorithm::SINGLE_PRECISION, vtkAlgorithm::DOUBLE_PRECISION })
  {
    auto sphere = MakeSphere(16, precision);
    const double tolerance = precision == vtkAlgorithm::SINGLE_PRECISION ? 1e-6 : 1e-12;
    for (const auto& p : ParameterSets())
    {
      vtkNew<vtkGlobalDeformation> filter;
      Configure(filter, p);
      filter->ComputeDisplacementOn();
      filter->SetInputData(sphere);
      filter->Update();
      auto* out = filter->GetOutput();
      vtkDataArray* d = out->GetPointData()->GetArray("Displacement");
      ASSERT_NE(d, nullptr) << p.Name;
      ASSERT_EQ(d->GetNumberOfComponents(), 3);
      ASSERT_EQ(d->GetNumberOfTuples(), sphere->GetNumberOfPoints());
      deform::GlobalDeformation map(ToCore(p));
      double worst = 0;
      double largest = 0;
      for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
      {
        const Eigen::Vector3d x = Point(sphere, i);
        const Eigen::Vector3d expected = Point(out, i) - x;
        worst = std::max(worst, (Tuple3(d, i) - expected).cwiseAbs().maxCoeff());
        // ... and independently of the output points, the core map's movement.
        worst = std::max(worst, (Tuple3(d, i) - (map.Map(x) - x)).cwiseAbs().maxCoeff());
        largest = std::max(largest, expected.norm());
      }
      EXPECT_LT(worst, tolerance) << p.Name;
      EXPECT_GT(largest, 1e-2) << p.Name;
    }
  }
}

//==============================================================================
// 7. Input errors: non-finite points (one message, empty output) and a table.

TEST(DeformationFilter, NaNInputPointIsAnError)
{
  auto sphere = MakeSphere(8);
  sphere->GetPoints()->SetPoint(5, 0.1, std::nan(""), 0.2);
  Params p = MakeParams("NaNPoint", vtkGlobalDeformation::TWIST, { 0, 0, 0 }, { 0, 0, 1 }, 45);
  ExpectOneErrorAndEmptyOutput(sphere, p, "non-finite", MakeSphere(8));
}

TEST(DeformationFilter, InfiniteInputPointIsAnError)
{
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(RandomPoints(100, VTK_DOUBLE, 3));
  cloud->GetPoints()->SetPoint(99, 0, 0, std::numeric_limits<double>::infinity());
  Params p = MakeParams("InfPoint", vtkGlobalDeformation::BEND, { 0, 0, 0 }, { 0, 0, 1 }, 20);
  auto clean = vtkSmartPointer<vtkPolyData>::New();
  clean->SetPoints(RandomPoints(100, VTK_DOUBLE, 3));
  ExpectOneErrorAndEmptyOutput(cloud, p, "non-finite", clean);
}

TEST(DeformationFilter, TableInputIsRejectedWithoutACrash)
{
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> column;
  column->SetName("x");
  column->InsertNextValue(1.0);
  table->AddColumn(column);

  vtkNew<vtkGlobalDeformation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  messages->Watch(filter->GetExecutive()); // the executive may reject the type first
  filter->SetRate(45);
  filter->SetInputData(table);
  filter->Update();
  EXPECT_GE(messages->Errors.size(), 1u);
  auto* out = vtkDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  EXPECT_TRUE(out == nullptr || out->GetNumberOfPoints() == 0);
}

//==============================================================================
// 8. Threads: the parallel result equals the sequential one, bit for bit.

namespace
{
// What vtkSMPTools says from inside an execution: read in the progress events that the
// filter sends from the thread that runs the pipeline.
class ThreadSetUpInside : public vtkCommand
{
public:
  static ThreadSetUpInside* New() { return new ThreadSetUpInside; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    // The pipeline's own 0 and 1 are sent outside RequestData.
    const double progress = *static_cast<double*>(data);
    if (std::this_thread::get_id() == this->Main && progress > 0.0 && progress < 1.0)
    {
      this->Backend = vtkSMPTools::GetBackend();
      this->Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
    }
  }
  std::thread::id Main = std::this_thread::get_id();
  std::string Backend;
  int Threads = 0;
};

bool BackendChosenByTheUser()
{
  const char* requested = std::getenv("VTK_SMP_BACKEND_IN_USE");
  return requested && *requested;
}
} // namespace

TEST(DeformationFilter, ThreadsAreScopedToTheExecution)
{
  if (BackendChosenByTheUser() || std::string(vtkSMPTools::GetBackend()) != "Sequential")
  {
    GTEST_SKIP() << "needs VTK's Sequential default and no VTK_SMP_BACKEND_IN_USE";
  }
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(200);
  sphere->SetPhiResolution(200);
  vtkNew<vtkGlobalDeformation> filter;
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetRate(30.0);
  vtkNew<ThreadSetUpInside> inside;
  filter->AddObserver(vtkCommand::ProgressEvent, inside);
  const char* maxThreads = std::getenv("VTK_SMP_MAX_THREADS");
  const int hardware = static_cast<int>(std::thread::hardware_concurrency());
  // STDThread clamps VTK_SMP_MAX_THREADS to the cores.
  const int cores =
    maxThreads && std::atoi(maxThreads) > 0 ? std::min(std::atoi(maxThreads), hardware) : hardware;

  // Inside: STDThread on every core (or VTK_SMP_MAX_THREADS); after: Sequential again,
  // so the other VTK filters of the process keep the behaviour their user chose.
  filter->Update();
  ASSERT_EQ(filter->GetOutput()->GetNumberOfPoints(), sphere->GetOutput()->GetNumberOfPoints());
  EXPECT_EQ(inside.GetPointer()->Backend, "STDThread");
  EXPECT_EQ(inside.GetPointer()->Threads, cores);
  EXPECT_STREQ(vtkSMPTools::GetBackend(), "Sequential");
  EXPECT_EQ(vtkSMPTools::GetEstimatedNumberOfThreads(), 1);

  // The caller's thread count is kept: vtkSMPTools::Initialize(1) gives one thread.
  vtkSMPTools::Initialize(1);
  inside.GetPointer()->Threads = 0;
  filter->Modified();
  filter->Update();
  EXPECT_EQ(inside.GetPointer()->Backend, "STDThread");
  EXPECT_EQ(inside.GetPointer()->Threads, 1);
  vtkSMPTools::Initialize(0);

  // An explicit VTK_SMP_BACKEND_IN_USE is obeyed, whatever it says.
  ASSERT_EQ(setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1), 0);
  filter->Modified();
  filter->Update();
  ASSERT_EQ(unsetenv("VTK_SMP_BACKEND_IN_USE"), 0);
  EXPECT_EQ(inside.GetPointer()->Backend, "Sequential");
  EXPECT_STREQ(vtkSMPTools::GetBackend(), "Sequential");
}

TEST(DeformationFilter, ParallelAndSequentialResultsAreIdentical)
{
  vtkNew<vtkGlobalDeformation> filter;
  const bool requested = BackendChosenByTheUser();
  const std::string backend = vtkSMPTools::GetBackend();
  vtkNew<ThreadSetUpInside> inside;
  filter->AddObserver(vtkCommand::ProgressEvent, inside);

  const vtkIdType n = 200000;
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(RandomPoints(n, VTK_DOUBLE, 2024));
  cloud->SetVerts(VertexCells(n));
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(n);
  vtkNew<vtkDoubleArray> vectors;
  vectors->SetName("V");
  vectors->SetNumberOfComponents(3);
  vectors->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const Eigen::Vector3d x = Point(cloud, i);
    const Eigen::Vector3d m = (x + Eigen::Vector3d(0.01, 0.02, 0.03)).normalized();
    normals->SetTuple3(i, m[0], m[1], m[2]);
    vectors->SetTuple3(i, x[1], -x[0], 0.5);
  }
  cloud->GetPointData()->SetNormals(normals);
  cloud->GetPointData()->SetVectors(vectors);
  vtkNew<vtkDoubleArray> cellVectors;
  cellVectors->DeepCopy(vectors);
  cellVectors->SetName("CV");
  cloud->GetCellData()->SetVectors(cellVectors);

  Params p = ParameterSets()[3]; // bend, skew, limited range
  Configure(filter, p);
  filter->ComputeDisplacementOn();
  filter->ComputeJacobianDeterminantOn();
  filter->SetInputData(cloud);
  filter->Update();
  vtkNew<vtkPolyData> parallel;
  parallel->DeepCopy(filter->GetOutput());
  const vtkIdType parallelInverted = filter->GetNumberOfInvertedPoints();
  if (!requested && std::thread::hardware_concurrency() > 1)
  {
    EXPECT_GT(inside.GetPointer()->Threads, 1)
      << "the parallel run must really use several threads for the comparison to mean much";
  }
  ASSERT_EQ(parallel->GetNumberOfPoints(), n);

  // The sequential run: the Sequential backend chosen as a user chooses it.
  if (!requested)
  {
    ASSERT_EQ(setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1), 0);
  }
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ 1, "Sequential", false },
    [&]()
    {
      filter->Modified();
      filter->Update();
    });
  if (!requested)
  {
    ASSERT_EQ(unsetenv("VTK_SMP_BACKEND_IN_USE"), 0);
  }
  EXPECT_EQ(inside.GetPointer()->Backend, "Sequential");
  EXPECT_EQ(inside.GetPointer()->Threads, 1);
  EXPECT_EQ(vtkSMPTools::GetBackend(), backend) << "LocalScope must restore it";
  auto* sequential = filter->GetOutput();
  ASSERT_EQ(sequential->GetNumberOfPoints(), n);
  EXPECT_EQ(filter->GetNumberOfInvertedPoints(), parallelInverted);
  EXPECT_EQ(deformtest::MaxPointDistance(parallel, sequential), 0.0);
  EXPECT_TRUE(SameArrays(parallel->GetPointData(), sequential->GetPointData()));
  EXPECT_TRUE(SameArrays(parallel->GetCellData(), sequential->GetCellData()));
  EXPECT_TRUE(PointsMatchCoreMap(cloud, parallel, p, 1e-12));
}

//==============================================================================
// 9. Progress and abort.

namespace
{
class ProgressRecorder : public vtkCommand
{
public:
  static ProgressRecorder* New() { return new ProgressRecorder; }
  void Execute(vtkObject* caller, unsigned long, void* data) override
  {
    const double progress = *static_cast<double*>(data);
    this->Values.push_back(progress);
    if (this->AbortAfterFirstChunk && progress > 0 && progress < 1)
    {
      vtkAlgorithm::SafeDownCast(caller)->SetAbortExecute(1);
    }
  }
  std::vector<double> Values;
  bool AbortAfterFirstChunk = false;
};

vtkSmartPointer<vtkPolyData> LargeCloud()
{
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(RandomPoints(500000, VTK_FLOAT, 99));
  return cloud;
}
} // namespace

TEST(DeformationFilter, ReportsIncreasingProgressEndingAtOne)
{
  auto cloud = LargeCloud();
  vtkNew<vtkGlobalDeformation> filter;
  vtkNew<ProgressRecorder> recorder;
  filter->AddObserver(vtkCommand::ProgressEvent, recorder);
  Configure(filter, ParameterSets()[0]);
  filter->SetInputData(cloud);
  filter->Update();
  ASSERT_EQ(filter->GetOutput()->GetNumberOfPoints(), cloud->GetNumberOfPoints());
  ASSERT_FALSE(recorder->Values.empty());
  int intermediate = 0;
  for (std::size_t i = 0; i < recorder->Values.size(); ++i)
  {
    if (i > 0)
    {
      EXPECT_GE(recorder->Values[i], recorder->Values[i - 1]) << "at event " << i;
    }
    EXPECT_GE(recorder->Values[i], 0.0);
    EXPECT_LE(recorder->Values[i], 1.0);
    intermediate += recorder->Values[i] > 0 && recorder->Values[i] < 1 ? 1 : 0;
  }
  EXPECT_GE(intermediate, 3) << "progress must be reported while deforming, not just at the end";
  EXPECT_EQ(recorder->Values.back(), 1.0);
}

TEST(DeformationFilter, AbortFromTheProgressObserverLeavesAnEmptyOutput)
{
  auto cloud = LargeCloud();
  vtkNew<vtkGlobalDeformation> filter;
  vtkNew<ProgressRecorder> recorder;
  recorder->AbortAfterFirstChunk = true;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->AddObserver(vtkCommand::ProgressEvent, recorder);
  Configure(filter, ParameterSets()[0]);
  filter->ComputeDisplacementOn();
  filter->SetInputData(cloud);
  filter->Update();
  EXPECT_EQ(NumberOfOutputPoints(filter), 0);
  EXPECT_TRUE(messages->Errors.empty()) << messages->Errors[0];
  // It stopped early: no progress value after the abort reached the end of the work.
  int afterAbort = 0;
  bool aborted = false;
  for (double v : recorder->Values)
  {
    if (aborted && v > 0 && v < 1)
    {
      ++afterAbort;
    }
    aborted |= v > 0 && v < 1;
  }
  EXPECT_EQ(afterAbort, 0) << "work went on after the abort";

  // Without the abort, the same filter runs to completion again.
  recorder->AbortAfterFirstChunk = false;
  filter->SetAbortExecute(0);
  filter->Modified();
  filter->Update();
  EXPECT_EQ(NumberOfOutputPoints(filter), cloud->GetNumberOfPoints());
}
