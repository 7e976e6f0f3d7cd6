// vtkLatticeBuilder (rest lattices for free-form deformation).
//
// Expected values come from outside the filter: the input's bounds from vtkDataSet, frames
// of known rotated boxes, vtkTransform for the box placement, and the core's own frame
// recovery and validation (deform::ValidateLatticeFrame, deform::LatticeDeformation).
// vtkLatticeDirectManipulation is tested in TestLatticeDirectManipulationFilter.cxx.
#include "DeformTestUtilities.h"
#include "LatticeDeformation.h"
#include "LatticeTestUtilities.h"
#include "vtkLatticeBuilder.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStructuredGrid.h"
#include "vtkTransform.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>

using deformtest::MessageObserver;
using namespace latticetest;

namespace
{
Mat RandomBox(int n, unsigned seed, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Mat x(n, 3);
  for (int i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      x(i, c) = lo[c] + (hi[c] - lo[c]) * u(rng);
    }
  }
  return x;
}

// Largest distance of the grid's points from o + A (i/l, j/m, k/n).
double MaxOffGrid(vtkStructuredGrid* grid, const Eigen::Vector3d& o, const Eigen::Matrix3d& A)
{
  int d[3];
  grid->GetDimensions(d);
  const vtkIdType points = grid->GetNumberOfPoints();
  if (points == 0 || points != vtkIdType(d[0]) * d[1] * d[2])
  {
    return std::numeric_limits<double>::quiet_NaN(); // an empty or broken grid fails
  }
  double worst = 0;
  vtkIdType id = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
      {
        double x[3];
        grid->GetPoint(id++, x);
        const Eigen::Vector3d expected = o +
          A *
            Eigen::Vector3d(double(i) / (d[0] - 1), double(j) / (d[1] - 1), double(k) / (d[2] - 1));
        worst = std::max(worst, (Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm());
      }
  return worst;
}

// Smallest and largest local coordinate of the points in the frame (o, A).
std::pair<double, double> LocalRange(
  const Mat& x, const Eigen::Vector3d& o, const Eigen::Matrix3d& A)
{
  const Eigen::Matrix3d inverse = A.inverse();
  double lo = 1e300;
  double hi = -1e300;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    const Eigen::Vector3d s = inverse * (x.row(i).transpose() - o);
    lo = std::min(lo, s.minCoeff());
    hi = std::max(hi, s.maxCoeff());
  }
  return { lo, hi };
}
} // namespace

//------------------------------------------------------------------------------
TEST(LatticeBuilder, AxisAlignedSpansThePaddedBounds)
{
  const Mat x = RandomBox(500, 7, Eigen::Vector3d(1, -2, 0), Eigen::Vector3d(3, 0.5, 4));
  auto cloud = Cloud(x);
  double b[6];
  cloud->GetBounds(b);
  vtkNew<vtkLatticeBuilder> builder;
  vtkNew<MessageObserver> observer;
  observer->Watch(builder);
  auto lattice = Build(cloud, builder);
  EXPECT_TRUE(observer->Errors.empty());

  int dims[3];
  lattice->GetDimensions(dims);
  EXPECT_EQ(dims[0], 4);
  EXPECT_EQ(dims[1], 4);
  EXPECT_EQ(dims[2], 4);
  EXPECT_EQ(lattice->GetNumberOfPoints(), 64);
  EXPECT_EQ(lattice->GetPointData()->GetNumberOfArrays(), 0);

  Eigen::Vector3d o;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 3; ++a)
  {
    const double extent = b[2 * a + 1] - b[2 * a];
    o[a] = b[2 * a] - 0.05 * extent;
    A(a, a) = 1.1 * extent;
  }
  EXPECT_LT((FieldTuple(lattice, "LatticeOrigin", 0) - o).norm(), 1e-12);
  EXPECT_LT((FieldAxes(lattice) - A).norm(), 1e-12);
  EXPECT_LT(MaxOffGrid(lattice, o, A), 1e-12);
  const auto range = LocalRange(x, o, A);
  EXPECT_GT(range.first, 0.0);
  EXPECT_LT(range.second, 1.0);
  // Padding 0: the extreme points lie on the faces, still inside.
  builder->SetPadding(0);
  auto tight = Build(cloud, builder);
  const auto tightRange = LocalRange(x, FieldTuple(tight, "LatticeOrigin", 0), FieldAxes(tight));
  EXPECT_NEAR(tightRange.first, 0.0, 1e-12);
  EXPECT_NEAR(tightRange.second, 1.0, 1e-12);
  // The lattice is one the core accepts.
  EXPECT_EQ(deform::LatticeDeformation::Validate(ParametersOf(lattice)), "");
}

TEST(LatticeBuilder, ResolutionTwoAndNonCubic)
{
  const Mat x = RandomBox(100, 3, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 1));
  for (const auto& r : { std::array<int, 3>{ { 2, 2, 2 } }, std::array<int, 3>{ { 2, 5, 3 } },
         std::array<int, 3>{ { 7, 3, 2 } } })
  {
    vtkNew<vtkLatticeBuilder> builder;
    builder->SetResolution(r[0], r[1], r[2]);
    auto lattice = Build(Cloud(x), builder);
    int dims[3];
    lattice->GetDimensions(dims);
    EXPECT_EQ(dims[0], r[0]);
    EXPECT_EQ(dims[1], r[1]);
    EXPECT_EQ(dims[2], r[2]);
    EXPECT_EQ(lattice->GetNumberOfPoints(), r[0] * r[1] * r[2]);
    const Eigen::Vector3d o = FieldTuple(lattice, "LatticeOrigin", 0);
    const Eigen::Matrix3d A = FieldAxes(lattice);
    EXPECT_LT(MaxOffGrid(lattice, o, A), 1e-12);
    // The far corner is the last point; the frame agrees with the core's recovery.
    double last[3];
    lattice->GetPoint(lattice->GetNumberOfPoints() - 1, last);
    EXPECT_LT((Eigen::Vector3d(last[0], last[1], last[2]) - (o + A.rowwise().sum())).norm(), 1e-12);
    Eigen::Vector3d ro;
    Eigen::Matrix3d rA;
    EXPECT_EQ(deform::ValidateLatticeFrame(PointsOf(lattice), r, &ro, &rA), "");
    EXPECT_LT((ro - o).norm() + (rA - A).norm(), 1e-12);
  }
}

TEST(LatticeBuilder, FlatInputGivesAVolume)
{
  vtkNew<vtkPlaneSource> plane; // a 2 x 1 rectangle at z = 0.25
  plane->SetOrigin(-1, -0.5, 0.25);
  plane->SetPoint1(1, -0.5, 0.25);
  plane->SetPoint2(-1, 0.5, 0.25);
  plane->SetResolution(8, 4);
  plane->Update();
  for (int frame : { vtkLatticeBuilder::AXIS_ALIGNED, vtkLatticeBuilder::ORIENTED })
  {
    vtkNew<vtkLatticeBuilder> builder;
    vtkNew<MessageObserver> observer;
    observer->Watch(builder);
    builder->SetFrame(frame);
    auto lattice = Build(plane->GetOutput(), builder);
    EXPECT_TRUE(observer->Errors.empty()) << frame;
    ASSERT_EQ(lattice->GetNumberOfPoints(), 64) << frame;
    const deform::LatticeOptions p = ParametersOf(lattice);
    EXPECT_EQ(deform::LatticeDeformation::Validate(p), "") << frame;
    // 0.05 of the diagonal sqrt(5) on both sides of the flat axis; the others padded.
    Eigen::Vector3d lengths = p.Axes.colwise().norm().transpose();
    std::sort(lengths.data(), lengths.data() + 3);
    EXPECT_NEAR(lengths[0], 0.1 * std::sqrt(5.0), 1e-9) << frame;
    EXPECT_NEAR(lengths[1], 1.1, 1e-9) << frame;
    EXPECT_NEAR(lengths[2], 2.2, 1e-9) << frame;
    EXPECT_NEAR(std::abs(p.Axes.determinant()), 0.1 * std::sqrt(5.0) * 1.1 * 2.2, 1e-9) << frame;
    // Centred on the plane.
    EXPECT_LT((p.Origin + 0.5 * p.Axes.rowwise().sum() - Eigen::Vector3d(0, 0, 0.25)).norm(), 1e-9);
    const auto range = LocalRange(PointsOf(plane->GetOutput()), p.Origin, p.Axes);
    EXPECT_GT(range.first, 0.0) << frame;
    EXPECT_LT(range.second, 1.0) << frame;
  }
}

TEST(LatticeBuilder, OrientedFollowsTheRotatedBox)
{
  // A regular grid of points in a box of half-sizes (3, 1.5, 0.5), rotated and moved: its
  // covariance is diagonal in the box's frame, so the principal axes are the box's axes.
  vtkNew<vtkTransform> rotation;
  rotation->RotateWXYZ(37, 1, 2, 0.5);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      R(r, c) = rotation->GetMatrix()->GetElement(r, c);
  const Eigen::Vector3d half(3, 1.5, 0.5);
  const Eigen::Vector3d centre(10, -4, 2);
  const int n[3] = { 31, 16, 6 };
  Mat x(n[0] * n[1] * n[2], 3);
  int row = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        const Eigen::Vector3d local(-half[0] + 2 * half[0] * i / (n[0] - 1),
          -half[1] + 2 * half[1] * j / (n[1] - 1), -half[2] + 2 * half[2] * k / (n[2] - 1));
        x.row(row++) = (centre + R * local).transpose();
      }
  auto cloud = Cloud(x);

  vtkNew<vtkLatticeBuilder> oriented;
  oriented->SetFrameToOriented();
  auto lattice = Build(cloud, oriented);
  ASSERT_EQ(lattice->GetNumberOfPoints(), 64);
  const deform::LatticeOptions p = ParametersOf(lattice);
  EXPECT_EQ(deform::LatticeDeformation::Validate(p), "");
  EXPECT_GT(p.Axes.determinant(), 0.0); // right-handed
  // S along the box's longest axis, T the middle one, U the shortest (up to sign), with
  // the padded lengths.
  for (int a = 0; a < 3; ++a)
  {
    const Eigen::Vector3d axis = p.Axes.col(a).normalized();
    EXPECT_NEAR(std::abs(axis.dot(R.col(a))), 1.0, 1e-9) << a;
    EXPECT_NEAR(p.Axes.col(a).norm(), 2 * half[a] * 1.1, 1e-9) << a;
  }
  EXPECT_LT(MaxOffGrid(lattice, p.Origin, p.Axes), 1e-9);
  // The lattice's centre is the box's centre.
  EXPECT_LT((p.Origin + 0.5 * p.Axes.rowwise().sum() - centre).norm(), 1e-9);
  const auto range = LocalRange(x, p.Origin, p.Axes);
  EXPECT_GT(range.first, 0.0);
  EXPECT_LT(range.second, 1.0);

  vtkNew<vtkLatticeBuilder> aligned;
  auto box = Build(cloud, aligned);
  const double orientedVolume = std::abs(p.Axes.determinant());
  const double alignedVolume = std::abs(FieldAxes(box).determinant());
  EXPECT_NEAR(orientedVolume, 6 * 3 * 1 * std::pow(1.1, 3), 1e-9);
  EXPECT_LT(orientedVolume, 0.5 * alignedVolume);
}

TEST(LatticeBuilder, OrientedRandomCloudContainsEveryPoint)
{
  vtkNew<vtkTransform> rotation;
  rotation->RotateWXYZ(-63, 0.3, -1, 2);
  Mat x = RandomBox(3000, 11, Eigen::Vector3d(-4, -1, -0.3), Eigen::Vector3d(4, 1, 0.3));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    double p[3] = { x(i, 0), x(i, 1), x(i, 2) };
    rotation->TransformPoint(p, p);
    x.row(i) << p[0], p[1], p[2];
  }
  vtkNew<vtkLatticeBuilder> builder;
  builder->SetFrame(vtkLatticeBuilder::ORIENTED);
  builder->SetResolution(5, 3, 2);
  auto lattice = Build(Cloud(x), builder);
  const deform::LatticeOptions p = ParametersOf(lattice);
  const auto range = LocalRange(x, p.Origin, p.Axes);
  EXPECT_GT(range.first, 0.0);
  EXPECT_LT(range.second, 1.0);
  // The longest axis is close to the rotated x axis (sampling noise only).
  const Eigen::Vector3d e0(rotation->GetMatrix()->GetElement(0, 0),
    rotation->GetMatrix()->GetElement(1, 0), rotation->GetMatrix()->GetElement(2, 0));
  EXPECT_GT(std::abs(p.Axes.col(0).normalized().dot(e0)), 0.999);
}

TEST(LatticeBuilder, CompositeInputUsesAllBlocks)
{
  Mat a(2, 3);
  a << 0, 0, 0, 1, 1, 1;
  Mat b(2, 3);
  b << 2, -1, 0.5, 3, 0, 2;
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, Cloud(a));
  blocks->SetBlock(1, Cloud(b));
  vtkNew<vtkLatticeBuilder> builder;
  builder->SetPadding(0);
  auto lattice = Build(blocks, builder);
  EXPECT_LT((FieldTuple(lattice, "LatticeOrigin", 0) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT(
    (FieldAxes(lattice) - Eigen::Vector3d(3, 2, 2).asDiagonal().toDenseMatrix()).norm(), 1e-12);
}

TEST(LatticeBuilder, BoxPlacementMatchesVTKTransform)
{
  const Mat x = RandomBox(50, 5, Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(2, 3, 2.5));
  auto cloud = Cloud(x);
  double b[6];
  cloud->GetBounds(b);
  const double position[3] = { 0.5, -2, 1 };
  const double angles[3] = { 20, -35, 70 };
  const double scale[3] = { 1.5, 0.5, 2 };
  vtkNew<vtkTransform> M; // ParaView's Transform convention
  M->Translate(position);
  M->RotateZ(angles[2]);
  M->RotateX(angles[0]);
  M->RotateY(angles[1]);
  M->Scale(scale);
  auto apply = [&](double px, double py, double pz)
  {
    double p[3] = { px, py, pz };
    M->TransformPoint(p, p);
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };

  vtkNew<vtkLatticeBuilder> builder;
  builder->UseBoxOn();
  builder->SetBoxPosition(position[0], position[1], position[2]);
  builder->SetBoxRotation(angles[0], angles[1], angles[2]);
  builder->SetBoxScale(scale[0], scale[1], scale[2]);
  builder->SetFrameToOriented(); // not used with a box
  builder->SetPadding(0.3);      // nor this
  // Relative to the input's bounding box.
  auto lattice = Build(cloud, builder);
  const Eigen::Vector3d o = apply(b[0], b[2], b[4]);
  Eigen::Matrix3d A;
  A.col(0) = apply(b[1], b[2], b[4]) - o;
  A.col(1) = apply(b[0], b[3], b[4]) - o;
  A.col(2) = apply(b[0], b[2], b[5]) - o;
  EXPECT_LT((FieldTuple(lattice, "LatticeOrigin", 0) - o).norm(), 1e-12);
  EXPECT_LT((FieldAxes(lattice) - A).norm(), 1e-12);
  EXPECT_LT(MaxOffGrid(lattice, o, A), 1e-12);
  // Relative to the unit cube.
  builder->BoxRelativeToInputOff();
  auto unit = Build(cloud, builder);
  const Eigen::Vector3d uo = apply(0, 0, 0);
  Eigen::Matrix3d uA;
  uA.col(0) = apply(1, 0, 0) - uo;
  uA.col(1) = apply(0, 1, 0) - uo;
  uA.col(2) = apply(0, 0, 1) - uo;
  EXPECT_LT((FieldTuple(unit, "LatticeOrigin", 0) - uo).norm(), 1e-12);
  EXPECT_LT((FieldAxes(unit) - uA).norm(), 1e-12);
  // Identity values: the bounding box itself.
  builder->BoxRelativeToInputOn();
  builder->SetBoxPosition(0, 0, 0);
  builder->SetBoxRotation(0, 0, 0);
  builder->SetBoxScale(1, 1, 1);
  auto identity = Build(cloud, builder);
  EXPECT_LT(
    (FieldTuple(identity, "LatticeOrigin", 0) - Eigen::Vector3d(b[0], b[2], b[4])).norm(), 1e-12);
  EXPECT_LT((FieldAxes(identity) -
              Eigen::Vector3d(b[1] - b[0], b[3] - b[2], b[5] - b[4]).asDiagonal().toDenseMatrix())
              .norm(),
    1e-12);
  // A zero scale is an error.
  vtkNew<MessageObserver> observer;
  observer->Watch(builder);
  builder->SetBoxScale(1, 0, 1);
  auto flat = Build(cloud, builder);
  EXPECT_TRUE(Mentions(observer->Errors, "BoxScale")) << observer->Errors.size();
  EXPECT_EQ(flat->GetNumberOfPoints(), 0);
}

TEST(LatticeBuilder, Errors)
{
  vtkNew<vtkLatticeBuilder> builder;
  vtkNew<MessageObserver> observer;
  observer->Watch(builder);
  // No points.
  auto empty = Build(vtkSmartPointer<vtkPolyData>::New(), builder);
  EXPECT_TRUE(Mentions(observer->Errors, "no points")) << observer->Errors.size();
  EXPECT_EQ(empty->GetNumberOfPoints(), 0);
  EXPECT_EQ(empty->GetFieldData()->GetNumberOfArrays(), 0);
  // Resolution below 2.
  observer->Clear();
  Mat x(2, 3);
  x << 0, 0, 0, 1, 1, 1;
  builder->SetResolution(1, 4, 4);
  auto coarse = Build(Cloud(x), builder);
  EXPECT_TRUE(Mentions(observer->Errors, "Resolution")) << observer->Errors.size();
  EXPECT_EQ(coarse->GetNumberOfPoints(), 0);
  // All points at one place.
  observer->Clear();
  builder->SetResolution(4, 4, 4);
  Mat same(3, 3);
  same << 1, 2, 3, 1, 2, 3, 1, 2, 3;
  auto point = Build(Cloud(same), builder);
  EXPECT_TRUE(Mentions(observer->Errors, "one place")) << observer->Errors.size();
  EXPECT_EQ(point->GetNumberOfPoints(), 0);
  // And it recovers.
  observer->Clear();
  auto good = Build(Cloud(x), builder);
  EXPECT_TRUE(observer->Errors.empty());
  EXPECT_EQ(good->GetNumberOfPoints(), 64);
}
