// vtkLatticeBuilder (rest lattices for free-form deformation) and
// vtkLatticeDirectManipulation (Hsu, Hughes & Kaufman 1992).
//
// Expected values come from outside the filters: the input's bounds from vtkDataSet,
// frames of known rotated boxes, vtkTransform for the box placement, the targets themselves
// (a consistent constraint is met, checked by mapping it through deform::LatticeDeformation
// with the output's displacements), the closed-form least-squares compromise of two
// conflicting constraints, and deform::LatticeDirectManipulation for the residuals.
#include "DeformTestUtilities.h"
#include "LatticeDeformation.h"
#include "vtkLatticeBuilder.h"
#include "vtkLatticeDirectManipulation.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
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
#include <cmath>
#include <limits>
#include <random>
#include <string>

using deformtest::MessageObserver;

namespace
{
using Mat = Eigen::MatrixX3d;

vtkSmartPointer<vtkPolyData> Cloud(const Mat& x)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    points->SetPoint(i, x(i, 0), x(i, 1), x(i, 2));
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  return cloud;
}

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

Mat PointsOf(vtkDataSet* ds)
{
  Mat x(ds->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < ds->GetNumberOfPoints(); ++i)
  {
    double p[3];
    ds->GetPoint(i, p);
    x.row(i) << p[0], p[1], p[2];
  }
  return x;
}

// Tuple t of a 3-component field array (NaN if missing).
Eigen::Vector3d FieldTuple(vtkDataSet* ds, const char* name, int t)
{
  vtkDataArray* a = ds->GetFieldData()->GetArray(name);
  if (!a || a->GetNumberOfComponents() != 3 || a->GetNumberOfTuples() <= t)
  {
    return Eigen::Vector3d::Constant(std::nan(""));
  }
  double v[3];
  a->GetTuple(t, v);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

double FieldScalar(vtkDataSet* ds, const char* name)
{
  vtkDataArray* a = ds->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() == 1 && a->GetNumberOfComponents() == 1 ? a->GetTuple1(0)
                                                                             : std::nan("");
}

Eigen::Matrix3d FieldAxes(vtkDataSet* ds)
{
  Eigen::Matrix3d A;
  for (int c = 0; c < 3; ++c)
  {
    A.col(c) = FieldTuple(ds, "LatticeAxes", c);
  }
  return A;
}

// The lattice parameters of a builder output, read from its field data.
deform::LatticeOptions ParametersOf(vtkStructuredGrid* grid)
{
  deform::LatticeOptions p;
  int dims[3];
  grid->GetDimensions(dims);
  p.Dimensions = { { dims[0], dims[1], dims[2] } };
  p.Origin = FieldTuple(grid, "LatticeOrigin", 0);
  p.Axes = FieldAxes(grid);
  return p;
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
          A * Eigen::Vector3d(double(i) / (d[0] - 1), double(j) / (d[1] - 1),
                double(k) / (d[2] - 1));
        worst = std::max(worst, (Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm());
      }
  return worst;
}

// Smallest and largest local coordinate of the points in the frame (o, A).
std::pair<double, double> LocalRange(const Mat& x, const Eigen::Vector3d& o, const Eigen::Matrix3d& A)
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

vtkSmartPointer<vtkStructuredGrid> Build(vtkDataObject* input, vtkLatticeBuilder* builder)
{
  builder->SetInputData(input);
  builder->Update();
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->ShallowCopy(builder->GetOutput());
  return out;
}

// A 4x4x4 rest lattice on [-1, 1]^3 from the builder (padding 0), with its field arrays.
vtkSmartPointer<vtkStructuredGrid> CubeLattice()
{
  vtkNew<vtkLatticeBuilder> builder;
  builder->SetPadding(0);
  Mat corners(2, 3);
  corners << -1, -1, -1, 1, 1, 1;
  return Build(Cloud(corners), builder);
}

struct Manipulation
{
  vtkSmartPointer<vtkStructuredGrid> Output;
  std::vector<std::string> Errors;
};

Manipulation Manipulate(vtkDataObject* rest, const Mat& constraints, const Mat& targets,
  int basis = vtkLatticeDirectManipulation::BSPLINE,
  int outside = vtkLatticeDirectManipulation::UNCHANGED)
{
  vtkNew<vtkLatticeDirectManipulation> dm;
  vtkNew<MessageObserver> observer;
  observer->Watch(dm);
  dm->SetAllBases(basis);
  dm->SetOutsidePolicy(outside);
  dm->SetInputData(0, rest);
  dm->SetInputData(1, Cloud(constraints));
  dm->SetInputData(2, Cloud(targets));
  dm->Update();
  Manipulation m;
  m.Output = vtkSmartPointer<vtkStructuredGrid>::New();
  m.Output->ShallowCopy(dm->GetOutput());
  m.Errors = observer->Errors;
  return m;
}

// Maps x through the lattice (rest -> deformed) with the core.
Eigen::Vector3d MapThrough(vtkStructuredGrid* rest, vtkStructuredGrid* deformed,
  const Eigen::Vector3d& x, deform::LatticeBasis basis = deform::LatticeBasis::BSpline,
  deform::LatticeOutside outside = deform::LatticeOutside::Unchanged)
{
  deform::LatticeOptions p = ParametersOf(rest);
  p.Basis = { { basis, basis, basis } };
  p.Outside = outside;
  const deform::LatticeDeformation lattice(p);
  const Mat D = PointsOf(deformed) - PointsOf(rest);
  return lattice.Map(x, D);
}

bool Mentions(const std::vector<std::string>& errors, const std::string& word)
{
  return errors.size() == 1 && errors[0].find(word) != std::string::npos;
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
  EXPECT_LT((FieldAxes(lattice) - Eigen::Vector3d(3, 2, 2).asDiagonal().toDenseMatrix()).norm(),
    1e-12);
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
  auto apply = [&](double px, double py, double pz) {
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
  EXPECT_LT((FieldTuple(identity, "LatticeOrigin", 0) - Eigen::Vector3d(b[0], b[2], b[4])).norm(),
    1e-12);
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

//------------------------------------------------------------------------------
TEST(LatticeDirectManipulation, OneConstraintReachesItsTarget)
{
  auto rest = CubeLattice();
  ASSERT_EQ(rest->GetNumberOfPoints(), 64);
  Mat c(1, 3);
  c << 0.1, 0.2, -0.3;
  Mat t(1, 3);
  t << 0.3, 0.1, -0.15;
  for (int basis : { vtkLatticeDirectManipulation::BERNSTEIN, vtkLatticeDirectManipulation::BSPLINE,
         vtkLatticeDirectManipulation::TRILINEAR })
  {
    const Manipulation m = Manipulate(rest, c, t, basis);
    EXPECT_TRUE(m.Errors.empty()) << basis;
    ASSERT_EQ(m.Output->GetNumberOfPoints(), 64) << basis;
    int dims[3];
    m.Output->GetDimensions(dims);
    EXPECT_EQ(dims[0] * 100 + dims[1] * 10 + dims[2], 444);
    const Eigen::Vector3d mapped = MapThrough(rest, m.Output, c.row(0).transpose(),
      static_cast<deform::LatticeBasis>(basis));
    EXPECT_LT((mapped - t.row(0).transpose()).norm(), 1e-9) << basis;
    EXPECT_LT(FieldScalar(m.Output, "ConstraintRMSResidual"), 1e-12) << basis;
    EXPECT_LT(FieldScalar(m.Output, "ConstraintMaxResidual"), 1e-12) << basis;
    EXPECT_EQ(FieldScalar(m.Output, "ConstraintRank"), 1.0) << basis;
    EXPECT_TRUE(vtkIntArray::SafeDownCast(m.Output->GetFieldData()->GetArray("ConstraintRank")));
    // The rest frame is carried.
    EXPECT_EQ(FieldTuple(m.Output, "LatticeOrigin", 0), FieldTuple(rest, "LatticeOrigin", 0));
    EXPECT_EQ(FieldAxes(m.Output), FieldAxes(rest));
    // The lattice moved (least norm: not all of it, but some).
    EXPECT_GT(deformtest::MaxPointDistance(m.Output, rest), 0.01) << basis;
  }
}

TEST(LatticeDirectManipulation, ConflictingConstraintsGiveTheLeastSquaresCompromise)
{
  auto rest = CubeLattice();
  // Two constraints at one point with different targets, plus two consistent ones.
  Mat c(4, 3);
  c << 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, -0.5, 0.4, 0.1, 0.6, -0.6, -0.2;
  Mat t = c;
  t.row(0) += Eigen::RowVector3d(0.2, 0, 0);
  t.row(1) += Eigen::RowVector3d(-0.1, 0.1, 0);
  t.row(2) += Eigen::RowVector3d(0, 0, 0.1);
  const Manipulation m = Manipulate(rest, c, t);
  EXPECT_TRUE(m.Errors.empty());
  ASSERT_EQ(m.Output->GetNumberOfPoints(), 64);
  // Each of the first two misses by half their targets' distance; the others are met.
  const double half = 0.5 * (t.row(0) - t.row(1)).norm();
  EXPECT_NEAR(FieldScalar(m.Output, "ConstraintRMSResidual"), std::sqrt(2 * half * half / 4), 1e-9);
  EXPECT_NEAR(FieldScalar(m.Output, "ConstraintMaxResidual"), half, 1e-9);
  EXPECT_EQ(FieldScalar(m.Output, "ConstraintRank"), 3.0);
  const Eigen::Vector3d mean = 0.5 * (t.row(0) + t.row(1)).transpose();
  EXPECT_LT((MapThrough(rest, m.Output, c.row(0).transpose()) - mean).norm(), 1e-9);
  EXPECT_LT((MapThrough(rest, m.Output, c.row(2).transpose()) - t.row(2).transpose()).norm(), 1e-9);
  // The same as the core's solve.
  const deform::LatticeDeformation lattice(ParametersOf(rest));
  const deform::LatticeManipulationResult core = deform::LatticeDirectManipulation(lattice, c, t);
  ASSERT_EQ(core.Message, "");
  ASSERT_GT(core.ControlPoints.rows(), 0);
  ASSERT_EQ(PointsOf(m.Output).rows(), core.ControlPoints.rows());
  EXPECT_NEAR(FieldScalar(m.Output, "ConstraintRMSResidual"), core.RMSResidual, 1e-12);
  EXPECT_NEAR(FieldScalar(m.Output, "ConstraintMaxResidual"), core.MaxResidual, 1e-12);
  EXPECT_LT((PointsOf(m.Output) - core.ControlPoints).norm(), 1e-12);
}

TEST(LatticeDirectManipulation, FrameFromPointsWithoutFieldArrays)
{
  // A tilted lattice without field arrays: the frame is recovered from the corners and
  // written to the output.
  auto built = CubeLattice();
  vtkNew<vtkTransform> tilt;
  tilt->RotateWXYZ(25, 1, 1, 0);
  tilt->Scale(2, 1, 0.5);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < built->GetNumberOfPoints(); ++i)
  {
    double x[3];
    built->GetPoint(i, x);
    tilt->TransformPoint(x, x);
    points->InsertNextPoint(x);
  }
  vtkNew<vtkStructuredGrid> rest;
  rest->SetDimensions(4, 4, 4);
  rest->SetPoints(points);
  double c0[3] = { 0.1, -0.2, 0.3 };
  tilt->TransformPoint(c0, c0);
  Mat c(1, 3);
  c << c0[0], c0[1], c0[2];
  Mat t = c;
  t(0, 2) += 0.2;
  const Manipulation m = Manipulate(rest, c, t);
  EXPECT_TRUE(m.Errors.empty());
  ASSERT_EQ(m.Output->GetNumberOfPoints(), 64);
  Eigen::Vector3d o;
  Eigen::Matrix3d A;
  ASSERT_EQ(deform::ValidateLatticeFrame(PointsOf(rest), { { 4, 4, 4 } }, &o, &A), "");
  EXPECT_LT((FieldTuple(m.Output, "LatticeOrigin", 0) - o).norm(), 1e-12);
  EXPECT_LT((FieldAxes(m.Output) - A).norm(), 1e-12);
  EXPECT_LT((MapThrough(m.Output, m.Output, c.row(0).transpose()) - c.row(0).transpose()).norm(),
    1e-12); // sanity: identity with itself
  deform::LatticeOptions p;
  p.Origin = o;
  p.Axes = A;
  const deform::LatticeDeformation lattice(p);
  const Eigen::Vector3d mapped =
    lattice.Map(c.row(0).transpose(), PointsOf(m.Output) - PointsOf(rest));
  EXPECT_LT((mapped - t.row(0).transpose()).norm(), 1e-9);
}

TEST(LatticeDirectManipulation, ContinuedAllowsConstraintsOutside)
{
  auto rest = CubeLattice();
  Mat c(1, 3);
  c << 1.5, 0.2, 0.0; // outside, beyond the x = 1 face
  Mat t = c;
  t(0, 1) += 0.3;
  const Manipulation m = Manipulate(rest, c, t, vtkLatticeDirectManipulation::BSPLINE,
    vtkLatticeDirectManipulation::CONTINUED);
  EXPECT_TRUE(m.Errors.empty());
  ASSERT_EQ(m.Output->GetNumberOfPoints(), 64);
  EXPECT_LT((MapThrough(rest, m.Output, c.row(0).transpose(), deform::LatticeBasis::BSpline,
               deform::LatticeOutside::Continued) -
              t.row(0).transpose())
              .norm(),
    1e-9);
}

TEST(LatticeDirectManipulation, Errors)
{
  auto rest = CubeLattice();
  Mat c(2, 3);
  c << 0, 0, 0, 0.5, 0.5, 0.5;
  // Mismatched counts.
  {
    Mat t(3, 3);
    t.setZero();
    const Manipulation m = Manipulate(rest, c, t);
    EXPECT_TRUE(Mentions(m.Errors, "does not match target count")) << m.Errors.size();
    EXPECT_EQ(m.Output->GetNumberOfPoints(), 0);
  }
  // No constraints.
  {
    const Manipulation m = Manipulate(rest, Mat(0, 3), Mat(0, 3));
    EXPECT_TRUE(Mentions(m.Errors, "No constraint points")) << m.Errors.size();
    EXPECT_EQ(m.Output->GetNumberOfPoints(), 0);
  }
  // A constraint outside the lattice under Unchanged.
  {
    Mat outside = c;
    outside.row(1) << 5, 5, 5;
    const Manipulation m = Manipulate(rest, outside, outside);
    EXPECT_TRUE(Mentions(m.Errors, "outside the lattice")) << m.Errors.size();
    EXPECT_EQ(m.Output->GetNumberOfPoints(), 0);
  }
  // A rest lattice with one point moved (field arrays removed too: the points decide).
  {
    vtkNew<vtkStructuredGrid> bent;
    bent->DeepCopy(rest);
    bent->GetFieldData()->Initialize();
    double x[3];
    bent->GetPoint(21, x);
    x[1] += 0.05;
    bent->GetPoints()->SetPoint(21, x);
    const Manipulation m = Manipulate(bent, c, c);
    EXPECT_TRUE(Mentions(m.Errors, "not a regular parallelepiped")) << m.Errors.size();
    if (!m.Errors.empty())
    {
      EXPECT_NE(m.Errors[0].find("Control point 21"), std::string::npos) << m.Errors[0];
    }
    EXPECT_EQ(m.Output->GetNumberOfPoints(), 0);
  }
  // Field arrays that disagree with the points (a transformed lattice).
  {
    vtkNew<vtkStructuredGrid> moved;
    moved->DeepCopy(rest);
    for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
    {
      double x[3];
      moved->GetPoint(i, x);
      x[0] += 1;
      moved->GetPoints()->SetPoint(i, x);
    }
    const Manipulation m = Manipulate(moved, c, c);
    EXPECT_TRUE(Mentions(m.Errors, "do not match its points")) << m.Errors.size();
    EXPECT_EQ(m.Output->GetNumberOfPoints(), 0);
  }
  // Not a structured grid.
  {
    vtkNew<vtkImageData> image;
    image->SetDimensions(4, 4, 4);
    const Manipulation m = Manipulate(image, c, c);
    EXPECT_TRUE(Mentions(m.Errors, "vtkStructuredGrid")) << m.Errors.size();
    EXPECT_EQ(m.Output->GetNumberOfPoints(), 0);
  }
  // A bad degree.
  {
    vtkNew<vtkLatticeDirectManipulation> dm;
    vtkNew<MessageObserver> observer;
    observer->Watch(dm);
    dm->SetDegree(3, 9, 3);
    dm->SetInputData(0, rest);
    dm->SetInputData(1, Cloud(c));
    dm->SetInputData(2, Cloud(c));
    dm->Update();
    EXPECT_TRUE(Mentions(observer->Errors, "egree")) << observer->Errors.size();
    EXPECT_EQ(dm->GetOutput()->GetNumberOfPoints(), 0);
    // And it recovers.
    observer->Clear();
    dm->SetAllDegrees(2);
    dm->Update();
    EXPECT_TRUE(observer->Errors.empty());
    EXPECT_EQ(dm->GetOutput()->GetNumberOfPoints(), 64);
  }
}
