// The cell-quality guard of vtkDeformationFilter (ComputeCellQuality, RefuseInvertedCells).
//
// References from outside Deform: vtkMeshQuality's signed tetrahedron volume, and
// vtkCellSizeFilter's volumes, areas and lengths, each computed on the rest and on the
// deformed dataset; det A for affine maps. The maps: an RBF of 4 centres (purely affine)
// and Barr's twist.
#include "DeformTestUtilities.h"
#include "vtkGlobalDeformation.h"
#include "vtkRBFDeformation.h"

#include "vtkCellData.h"
#include "vtkCellSizeFilter.h"
#include "vtkCellType.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkMeshQuality.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPointData.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using deformtest::MessageObserver;

namespace
{
vtkSmartPointer<vtkPolyData> FourPoints(const Eigen::Matrix3d& A, const Eigen::Vector3d& t)
{
  const double c[4][3] = { { -3, -3, -3 }, { 9, -3, -3 }, { -3, 9, -3 }, { -3, -3, 9 } };
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& p : c)
  {
    const Eigen::Vector3d y = A * Eigen::Vector3d(p[0], p[1], p[2]) + t;
    points->InsertNextPoint(y.data());
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  return poly;
}

// An RBF of 4 centres: the affine map x -> A x + t, exactly.
vtkSmartPointer<vtkRBFDeformation> AffineMap(vtkDataObject* input, const Eigen::Matrix3d& A)
{
  auto f = vtkSmartPointer<vtkRBFDeformation>::New();
  f->SetInputData(0, input);
  f->SetInputData(1, FourPoints(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  f->SetInputData(2, FourPoints(A, Eigen::Vector3d(0.5, -0.25, 1.0)));
  f->ComputeCellQualityOn();
  return f;
}

// One cell of each kind, each at its own place in [0, 10]^3.
vtkSmartPointer<vtkUnstructuredGrid> EveryCellType()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  grid->SetPoints(points);
  auto add = [&](int type, std::vector<std::array<double, 3>> pts, double ox)
  {
    std::vector<vtkIdType> ids;
    for (auto p : pts)
    {
      ids.push_back(points->InsertNextPoint(p[0] + ox, p[1], p[2]));
    }
    grid->InsertNextCell(type, static_cast<vtkIdType>(ids.size()), ids.data());
    return ids;
  };
  add(VTK_TETRA, { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, 0);
  add(VTK_HEXAHEDRON,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 },
      { 0, 1, 1 } },
    1.5);
  add(
    VTK_WEDGE, { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 } }, 3);
  add(VTK_PYRAMID, { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.5, 1 } }, 4.5);
  add(VTK_VOXEL,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 },
      { 1, 1, 1 } },
    6);
  add(VTK_QUADRATIC_TETRA,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0.5, 0, 0 }, { 0.5, 0.5, 0 },
      { 0, 0.5, 0 }, { 0, 0, 0.5 }, { 0.5, 0, 0.5 }, { 0, 0.5, 0.5 } },
    7.5);
  {
    // A polyhedron: the unit cube given by its faces.
    std::vector<vtkIdType> ids;
    const double c[8][3] = { { 0, 0, 2 }, { 1, 0, 2 }, { 1, 1, 2 }, { 0, 1, 2 }, { 0, 0, 3 },
      { 1, 0, 3 }, { 1, 1, 3 }, { 0, 1, 3 } };
    for (const auto& p : c)
    {
      ids.push_back(points->InsertNextPoint(p));
    }
    const vtkIdType f[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
      { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
    std::vector<vtkIdType> faces;
    for (const auto& face : f)
    {
      faces.push_back(4);
      for (vtkIdType i : face)
      {
        faces.push_back(ids[i]);
      }
    }
    grid->InsertNextCell(VTK_POLYHEDRON, 8, ids.data(), 6, faces.data());
  }
  add(VTK_TRIANGLE, { { 0, 0, 5 }, { 1, 0, 5 }, { 0, 1, 5 } }, 0);
  add(VTK_QUAD, { { 0, 0, 5 }, { 1, 0, 5.2 }, { 1, 1, 5 }, { 0, 1, 5.1 } }, 1.5);
  add(VTK_PIXEL, { { 0, 0, 5 }, { 1, 0, 5 }, { 0, 1, 5 }, { 1, 1, 5 } }, 3);
  add(VTK_POLYGON, { { 0, 0, 5 }, { 2, 0, 5 }, { 2, 1, 5 }, { 1, 1, 5 }, { 1, 2, 5 }, { 0, 2, 5 } },
    4.5);
  add(VTK_TRIANGLE_STRIP, { { 0, 0, 5 }, { 0, 1, 5 }, { 1, 0, 5 }, { 1, 1, 5 }, { 2, 0, 5 } }, 6);
  add(VTK_LINE, { { 0, 0, 7 }, { 1, 2, 7 } }, 0);
  add(VTK_POLY_LINE, { { 0, 0, 7 }, { 1, 0, 7 }, { 1, 1, 8 } }, 1.5);
  add(VTK_VERTEX, { { 0, 0, 9 } }, 0);
  return grid;
}

vtkDataArray* CellArray(vtkDataSet* ds, const char* name)
{
  return ds->GetCellData()->GetArray(name);
}

// vtkCellSizeFilter's size of every cell (its volume, area, length or vertex count).
std::vector<double> VTKSizes(vtkDataSet* ds)
{
  vtkNew<vtkCellSizeFilter> sizes;
  sizes->SetInputData(ds);
  sizes->Update();
  auto* out = vtkDataSet::SafeDownCast(sizes->GetOutputDataObject(0));
  std::vector<double> s(out->GetNumberOfCells(), 0.0);
  for (const char* name : { "Volume", "Area", "Length" })
  {
    vtkDataArray* a = out->GetCellData()->GetArray(name);
    for (vtkIdType c = 0; a && c < out->GetNumberOfCells(); ++c)
    {
      if (a->GetTuple1(c) != 0)
      {
        s[c] = a->GetTuple1(c);
      }
    }
  }
  return s;
}

TEST(CellQuality, TetrahedraMatchVTKsSignedVolumesUnderATwist)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(6, 6, 6);
  image->SetSpacing(0.2, 0.2, 0.2);
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->SetInputData(image);
  tets->Update();
  vtkNew<vtkGlobalDeformation> twist;
  twist->SetInputConnection(tets->GetOutputPort());
  twist->SetRate(90); // degrees per unit length
  twist->ComputeCellQualityOn();
  twist->Update();
  auto* out = vtkUnstructuredGrid::SafeDownCast(twist->GetOutput());
  ASSERT_GT(out->GetNumberOfCells(), 500);
  auto signedVolumes = [](vtkDataSet* ds)
  {
    vtkNew<vtkMeshQuality> q;
    q->SetInputData(ds);
    q->SetTetQualityMeasureToVolume();
    q->Update();
    return vtkSmartPointer<vtkDataArray>(
      vtkDataSet::SafeDownCast(q->GetOutputDataObject(0))->GetCellData()->GetArray("Quality"));
  };
  auto rest = signedVolumes(tets->GetOutput());
  auto moved = signedVolumes(out);
  vtkDataArray* ratio = CellArray(out, "CellVolumeRatio");
  ASSERT_NE(ratio, nullptr);
  ASSERT_GT(out->GetNumberOfCells(), 0);
  ASSERT_EQ(out->GetNumberOfCells(), tets->GetOutput()->GetNumberOfCells());
  ASSERT_EQ(ratio->GetNumberOfTuples(), out->GetNumberOfCells());
  double worst = 0;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    worst =
      std::max(worst, std::abs(ratio->GetTuple1(c) - moved->GetTuple1(c) / rest->GetTuple1(c)));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(twist->GetNumberOfInvertedCells(), 0);
}

TEST(CellQuality, HexahedraAgreeWithVTKsCellSizesUnderATwist)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(9, 9, 9);
  image->SetSpacing(0.125, 0.125, 0.125);
  vtkNew<vtkGlobalDeformation> twist;
  twist->SetInputData(image);
  twist->SetRate(60);
  twist->ComputeCellQualityOn();
  twist->Update();
  auto* out = vtkStructuredGrid::SafeDownCast(twist->GetOutput());
  ASSERT_EQ(out->GetNumberOfCells(), 512);
  const auto rest = VTKSizes(image);
  const auto moved = VTKSizes(out);
  vtkDataArray* ratio = CellArray(out, "CellVolumeRatio");
  ASSERT_NE(ratio, nullptr);
  double worst = 0;
  for (vtkIdType c = 0; c < 512; ++c)
  {
    worst = std::max(worst, std::abs(ratio->GetTuple1(c) - moved[c] / rest[c]));
  }
  // The twisted hexahedra have non-planar faces, which both measure the same way (measured
  // 1e-15 apart).
  EXPECT_LT(worst, 1e-12) << worst;
  EXPECT_EQ(twist->GetNumberOfInvertedCells(), 0);
}

TEST(CellQuality, EveryCellTypeUnderAnAffineMap)
{
  auto grid = EveryCellType();
  const vtkIdType n = grid->GetNumberOfCells();
  vtkNew<vtkPoints> before;
  before->SetDataTypeToDouble();
  before->DeepCopy(grid->GetPoints());
  Eigen::Matrix3d A;
  A << 1.3, 0.2, -0.1, 0.1, 0.9, 0.3, 0.0, -0.2, 1.1;
  auto f = AffineMap(grid, A);
  vtkNew<MessageObserver> messages;
  messages->Watch(f);
  f->Update();
  auto* out = vtkUnstructuredGrid::SafeDownCast(f->GetOutput());
  ASSERT_EQ(out->GetNumberOfCells(), n);
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_TRUE(messages->Warnings.empty());
  vtkDataArray* ratio = CellArray(out, "CellVolumeRatio");
  vtkDataArray* inverted = CellArray(out, "CellInverted");
  ASSERT_TRUE(ratio && inverted);
  ASSERT_EQ(out->GetNumberOfCells(), n);
  ASSERT_EQ(ratio->GetNumberOfTuples(), n);
  ASSERT_EQ(inverted->GetNumberOfTuples(), n);
  const auto rest = VTKSizes(grid);
  const auto moved = VTKSizes(out);
  for (vtkIdType c = 0; c < n; ++c)
  {
    const int type = grid->GetCellType(c);
    const bool solid = type == VTK_TETRA || type == VTK_HEXAHEDRON || type == VTK_WEDGE ||
      type == VTK_PYRAMID || type == VTK_VOXEL || type == VTK_QUADRATIC_TETRA ||
      type == VTK_POLYHEDRON;
    if (solid)
    {
      EXPECT_NEAR(ratio->GetTuple1(c), A.determinant(), 1e-12) << "cell type " << type;
    }
    if (type == VTK_TRIANGLE || type == VTK_PIXEL || type == VTK_POLYGON ||
      type == VTK_TRIANGLE_STRIP)
    {
      // Planar in z = const: the area scales by |det A A^-T e_z|.
      const double scale =
        (A.determinant() * A.inverse().transpose() * Eigen::Vector3d::UnitZ()).norm();
      EXPECT_NEAR(ratio->GetTuple1(c), scale, 1e-12) << "cell type " << type;
    }
    if (type == VTK_VERTEX)
    {
      EXPECT_EQ(ratio->GetTuple1(c), 1.0);
    }
    // (VTK's voxel and pixel sizes assume axis-aligned cells, and its quad area is not that
    // of the quad's faces when they are not planar.)
    else if (rest[c] > 0 && type != VTK_QUAD && type != VTK_VOXEL && type != VTK_PIXEL &&
      type != VTK_TRIANGLE_STRIP)
    {
      EXPECT_NEAR(ratio->GetTuple1(c), moved[c] / rest[c], 1e-12) << "cell type " << type;
    }
    EXPECT_EQ(inverted->GetTuple1(c), 0) << "cell type " << type;
  }
  EXPECT_EQ(f->GetNumberOfInvertedCells(), 0);
  auto* count =
    vtkIdTypeArray::SafeDownCast(out->GetFieldData()->GetArray("NumberOfInvertedCells"));
  auto* minimum = out->GetFieldData()->GetArray("MinimumCellVolumeRatio");
  ASSERT_TRUE(count && minimum);
  EXPECT_EQ(count->GetValue(0), 0);
  double smallest = 1e300;
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (grid->GetCellType(c) != VTK_VERTEX)
    {
      smallest = std::min(smallest, ratio->GetTuple1(c));
    }
  }
  EXPECT_DOUBLE_EQ(minimum->GetTuple1(0), smallest);
  EXPECT_DOUBLE_EQ(f->GetMinimumCellVolumeRatio(), smallest); // (above 1: A expands every cell)
  // The input is untouched and has no quality arrays.
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    grid->GetPoint(i, a);
    before->GetPoint(i, b);
    EXPECT_EQ(std::vector<double>(a, a + 3), std::vector<double>(b, b + 3));
  }
  EXPECT_EQ(CellArray(grid, "CellVolumeRatio"), nullptr);
}

TEST(CellQuality, AReflectionInvertsTheCellsWarnsAndRefusingEmptiesTheOutput)
{
  auto grid = EveryCellType();
  const Eigen::Matrix3d A = Eigen::Vector3d(-1.0, 1.0, 1.2).asDiagonal();
  auto f = AffineMap(grid, A);
  vtkNew<MessageObserver> messages;
  messages->Watch(f);
  f->Update();
  auto* out = vtkUnstructuredGrid::SafeDownCast(f->GetOutput());
  ASSERT_EQ(out->GetNumberOfCells(), grid->GetNumberOfCells());
  vtkDataArray* ratio = CellArray(out, "CellVolumeRatio");
  vtkDataArray* inverted = CellArray(out, "CellInverted");
  ASSERT_TRUE(ratio && inverted);
  vtkIdType expected = 0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const int type = grid->GetCellType(c);
    const bool flat = type == VTK_TRIANGLE || type == VTK_QUAD || type == VTK_PIXEL ||
      type == VTK_POLYGON || type == VTK_TRIANGLE_STRIP;
    const bool curve = type == VTK_LINE || type == VTK_POLY_LINE || type == VTK_VERTEX;
    if (!curve)
    {
      // Volumes: det A < 0. The planar cells lie in z = const: x -> -x turns their normal.
      EXPECT_LT(ratio->GetTuple1(c), 0.0) << "cell type " << type;
      EXPECT_EQ(inverted->GetTuple1(c), 1) << "cell type " << type;
      ++expected;
      if (!flat)
      {
        EXPECT_NEAR(ratio->GetTuple1(c), A.determinant(), 1e-12);
      }
    }
    else
    {
      EXPECT_EQ(inverted->GetTuple1(c), 0);
    }
  }
  EXPECT_EQ(f->GetNumberOfInvertedCells(), expected);
  EXPECT_TRUE(messages->Errors.empty());
  ASSERT_EQ(messages->Warnings.size(), 1u);
  EXPECT_NE(
    messages->Warnings[0].find(std::to_string(expected) + " cells are inverted"), std::string::npos)
    << messages->Warnings[0];

  // Refused: one error, an empty output.
  messages->Clear();
  f->RefuseInvertedCellsOn();
  f->ComputeCellQualityOff();
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(messages->Errors[0].find("Refuse Inverted Cells"), std::string::npos);
  // And a mild map passes.
  messages->Clear();
  auto ok = AffineMap(grid, Eigen::Matrix3d::Identity() * 1.1);
  ok->RefuseInvertedCellsOn();
  ok->ComputeCellQualityOff();
  messages->Watch(ok);
  ok->Update();
  EXPECT_EQ(ok->GetOutput()->GetNumberOfCells(), grid->GetNumberOfCells());
  EXPECT_EQ(CellArray(vtkDataSet::SafeDownCast(ok->GetOutput()), "CellVolumeRatio"), nullptr);
  EXPECT_TRUE(messages->Errors.empty());
}

TEST(CellQuality, OffByDefaultAndPerBlockInComposites)
{
  auto grid = EveryCellType();
  vtkNew<vtkRBFDeformation> plain;
  EXPECT_FALSE(plain->GetComputeCellQuality());
  EXPECT_FALSE(plain->GetRefuseInvertedCells());
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, grid);
  blocks->SetBlock(1, EveryCellType());
  const Eigen::Matrix3d A = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  auto f = AffineMap(blocks, A);
  vtkNew<MessageObserver> messages;
  messages->Watch(f);
  f->Update();
  auto* out = vtkMultiBlockDataSet::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfBlocks(), 2u);
  vtkIdType perBlock = -1;
  for (unsigned int b = 0; b < 2; ++b)
  {
    auto* leaf = vtkDataSet::SafeDownCast(out->GetBlock(b));
    ASSERT_NE(leaf, nullptr);
    auto* count =
      vtkIdTypeArray::SafeDownCast(leaf->GetFieldData()->GetArray("NumberOfInvertedCells"));
    ASSERT_NE(count, nullptr);
    EXPECT_GT(count->GetValue(0), 0);
    perBlock = count->GetValue(0);
  }
  EXPECT_EQ(f->GetNumberOfInvertedCells(), 2 * perBlock);
  // Off: no arrays.
  f->ComputeCellQualityOff();
  f->Update();
  auto* leaf = vtkDataSet::SafeDownCast(
    vtkMultiBlockDataSet::SafeDownCast(f->GetOutputDataObject(0))->GetBlock(0));
  ASSERT_NE(leaf, nullptr);
  EXPECT_EQ(CellArray(leaf, "CellInverted"), nullptr);
  EXPECT_EQ(leaf->GetFieldData()->GetArray("NumberOfInvertedCells"), nullptr);
}
} // namespace
