// vtkLatticeDirectManipulation (Hsu, Hughes & Kaufman 1992).
//
// Expected values come from outside the filter: the targets themselves (a consistent
// constraint is met, checked by mapping it through deform::LatticeDeformation with the
// output's displacements), the closed-form least-squares compromise of two conflicting
// constraints, and deform::LatticeDirectManipulation for the residuals. The rest lattices
// come from vtkLatticeBuilder (tested in TestLatticeBuilderFilter.cxx).
#include "DeformTestUtilities.h"
#include "LatticeDeformation.h"
#include "LatticeTestUtilities.h"
#include "vtkLatticeBuilder.h"
#include "vtkLatticeDirectManipulation.h"

#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStructuredGrid.h"
#include "vtkTransform.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using deformtest::MessageObserver;
using namespace latticetest;

namespace
{
double FieldScalar(vtkDataSet* ds, const char* name)
{
  vtkDataArray* a = ds->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() == 1 && a->GetNumberOfComponents() == 1 ? a->GetTuple1(0)
                                                                             : std::nan("");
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
} // namespace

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
    const Eigen::Vector3d mapped =
      MapThrough(rest, m.Output, c.row(0).transpose(), static_cast<deform::LatticeBasis>(basis));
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
  const Manipulation m = Manipulate(
    rest, c, t, vtkLatticeDirectManipulation::BSPLINE, vtkLatticeDirectManipulation::CONTINUED);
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
