// vtkLatticeDeformation (free-form deformation) against VTK's vtkBSplineTransform (the same
// cubic B-spline displacement grid), and the invariants: identity for every basis, affine
// maps with exact normals and Jacobian determinants, the outside policy, bind caching and
// the errors a user can act on.
#include "DeformTestUtilities.h"
#include "vtkLatticeDeformation.h"
#include "vtkLatticeDirectManipulation.h"

#include "LatticeDeformation.h"

#include "vtkBSplineTransform.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkStructuredGrid.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using deformtest::MessageObserver;

namespace
{
// A regular lattice o + (i/l) S + (j/m) T + (k/n) U with the frame in its field data.
vtkSmartPointer<vtkStructuredGrid> Lattice(
  const Eigen::Vector3d& o, const Eigen::Matrix3d& A, int ni, int nj, int nk, bool withFrame = true)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
      {
        const Eigen::Vector3d p =
          o + A * Eigen::Vector3d(double(i) / (ni - 1), double(j) / (nj - 1), double(k) / (nk - 1));
        points->InsertNextPoint(p.data());
      }
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(ni, nj, nk);
  grid->SetPoints(points);
  if (withFrame)
  {
    vtkNew<vtkDoubleArray> origin;
    origin->SetName("LatticeOrigin");
    origin->SetNumberOfComponents(3);
    origin->InsertNextTuple(o.data());
    vtkNew<vtkDoubleArray> axes;
    axes->SetName("LatticeAxes");
    axes->SetNumberOfComponents(3);
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Vector3d e = A.col(c);
      axes->InsertNextTuple(e.data());
    }
    grid->GetFieldData()->AddArray(origin);
    grid->GetFieldData()->AddArray(axes);
  }
  return grid;
}

vtkSmartPointer<vtkStructuredGrid> Moved(
  vtkStructuredGrid* grid, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& f)
{
  auto moved = vtkSmartPointer<vtkStructuredGrid>::New();
  moved->DeepCopy(grid);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    Eigen::Vector3d p;
    moved->GetPoint(i, p.data());
    const Eigen::Vector3d q = f(p);
    moved->GetPoints()->SetPoint(i, q.data());
  }
  return moved;
}

vtkSmartPointer<vtkPolyData> Cloud(const std::vector<Eigen::Vector3d>& x)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& p : x)
  {
    points->InsertNextPoint(p.data());
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  return cloud;
}

// Random points with local coordinates in [lo, hi]^3 of the frame (o, A).
std::vector<Eigen::Vector3d> LocalRandom(
  const Eigen::Vector3d& o, const Eigen::Matrix3d& A, int n, double lo, double hi, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < n; ++i)
  {
    x.push_back(o + A * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  }
  return x;
}

vtkPointSet* Deform(vtkLatticeDeformation* f, vtkDataObject* input, vtkStructuredGrid* rest,
  vtkStructuredGrid* deformed)
{
  f->SetInputData(0, input);
  f->SetInputData(1, rest);
  f->SetInputData(2, deformed);
  return deformtest::UpdateKeepingPoints(f, vtkPointSet::SafeDownCast(input));
}

Eigen::Matrix3d Oblique()
{
  Eigen::Matrix3d A;
  A << 2.0, 0.3, -0.2, 0.1, 1.5, 0.4, -0.3, 0.2, 1.8;
  return A;
}
} // namespace

TEST(LatticeDeformationFilter, CubicBSplinesMatchVTKsBSplineTransform)
{
  // An axis-aligned 6 x 5 x 7 lattice; vtkBSplineTransform gets the same displacements as
  // its coefficient grid (BorderMode Zero: no coefficients beyond the grid, as our lattice).
  const Eigen::Vector3d o(-1.0, 0.5, 2.0);
  const int dims[3] = { 6, 5, 7 };
  const Eigen::Vector3d extent(3.0, 2.0, 4.5);
  auto rest = Lattice(o, extent.asDiagonal(), dims[0], dims[1], dims[2]);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  auto deformed = Moved(rest,
    [&](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)); });

  vtkNew<vtkImageData> coefficients;
  coefficients->SetDimensions(dims[0], dims[1], dims[2]);
  coefficients->SetOrigin(o.data());
  coefficients->SetSpacing(
    extent[0] / (dims[0] - 1), extent[1] / (dims[1] - 1), extent[2] / (dims[2] - 1));
  vtkNew<vtkDoubleArray> d;
  d->SetNumberOfComponents(3);
  d->SetNumberOfTuples(rest->GetNumberOfPoints());
  for (vtkIdType i = 0; i < rest->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    rest->GetPoint(i, a);
    deformed->GetPoint(i, b);
    d->SetTuple3(i, b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  }
  coefficients->GetPointData()->SetScalars(d);
  vtkNew<vtkBSplineTransform> vtk;
  vtk->SetCoefficientData(coefficients);
  vtk->SetBorderModeToZero();
  vtk->SetDisplacementScale(1.0);
  vtk->Update();

  const auto x = LocalRandom(o, extent.asDiagonal(), 500, 0.0, 1.0, 7);
  vtkNew<vtkLatticeDeformation> filter;
  filter->SetBSplineBorder(vtkLatticeDeformation::ZERO);
  vtkPointSet* out = Deform(filter, Cloud(x), rest, deformed);
  ASSERT_EQ(out->GetNumberOfPoints(), 500);
  double worst = 0, moved = 0;
  for (vtkIdType i = 0; i < 500; ++i)
  {
    double expected[3], got[3];
    vtk->TransformPoint(x[i].data(), expected);
    out->GetPoint(i, got);
    worst = std::max(worst, (Eigen::Vector3d(got) - Eigen::Vector3d(expected)).norm());
    moved = std::max(moved, (Eigen::Vector3d(got) - x[i]).norm());
  }
  EXPECT_LT(worst, 1e-12 * extent.norm());
  EXPECT_GT(moved, 0.05) << "the points really moved";

  // The default border (extrapolated) agrees with it where no node beyond the lattice
  // reaches (one node spacing in from each face, for cubics), and differs nearer the faces.
  vtkNew<vtkLatticeDeformation> extrapolated;
  vtkPointSet* ext = Deform(extrapolated, Cloud(x), rest, deformed);
  double interior = 0, border = 0;
  for (vtkIdType i = 0; i < 500; ++i)
  {
    const Eigen::Vector3d s = (x[i] - o).cwiseQuotient(extent);
    bool inner = true;
    for (int c = 0; c < 3; ++c)
    {
      const double ls = s[c] * (dims[c] - 1);
      inner = inner && ls >= 1.0 && ls <= dims[c] - 2.0;
    }
    double expected[3], got[3];
    vtk->TransformPoint(x[i].data(), expected);
    ext->GetPoint(i, got);
    const double d = (Eigen::Vector3d(got) - Eigen::Vector3d(expected)).norm();
    (inner ? interior : border) = std::max(inner ? interior : border, d);
  }
  EXPECT_LT(interior, 1e-12 * extent.norm());
  EXPECT_GT(border, 1e-4);
}

TEST(LatticeDeformationFilter, MovingTheWholeLatticeMovesEveryInsidePoint)
{
  // With the default border every basis is a partition of unity on the whole lattice:
  // a rigid motion of the lattice moves every inside point by it (also near the faces,
  // where the vtkBSplineTransform-compatible Zero border fades).
  const Eigen::Vector3d o(0.2, -0.1, 0.3);
  auto rest = Lattice(o, Oblique(), 4, 4, 4);
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(1.0, -2.0, 0.5);
  auto moved = Moved(rest, [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return R * p + t; });
  const auto x = LocalRandom(o, Oblique(), 300, 0.0, 1.0, 13);
  for (int degree : { 2, 3, 4, 5 })
  {
    vtkNew<vtkLatticeDeformation> filter;
    filter->SetAllDegrees(degree);
    vtkPointSet* out = Deform(filter, Cloud(x), rest, moved);
    double worst = 0;
    for (vtkIdType i = 0; i < 300; ++i)
    {
      Eigen::Vector3d y;
      out->GetPoint(i, y.data());
      worst = std::max(worst, (y - (R * x[i] + t)).norm());
    }
    EXPECT_LT(worst, 1e-10) << "degree " << degree;
    filter->SetBSplineBorder(vtkLatticeDeformation::ZERO);
    out = Deform(filter, Cloud(x), rest, moved);
    worst = 0;
    for (vtkIdType i = 0; i < 300; ++i)
    {
      Eigen::Vector3d y;
      out->GetPoint(i, y.data());
      worst = std::max(worst, (y - (R * x[i] + t)).norm());
    }
    EXPECT_GT(worst, 0.1) << "degree " << degree << ": the Zero border fades";
  }
}

TEST(LatticeDeformationFilter, RestLatticeIsTheIdentityForEveryBasis)
{
  const Eigen::Vector3d o(0.2, -0.1, 0.3);
  auto rest = Lattice(o, Oblique(), 4, 3, 5);
  auto copy = Moved(rest, [](const Eigen::Vector3d& p) { return p; });
  auto input = Cloud(LocalRandom(o, Oblique(), 200, -0.2, 1.2, 3));
  for (int basis : { 0, 1, 2 })
  {
    for (int degree : { 1, 2, 3, 5 })
    {
      vtkNew<vtkLatticeDeformation> filter;
      filter->SetAllBases(basis);
      filter->SetAllDegrees(degree);
      filter->SetOutsidePolicy(degree % 2);
      EXPECT_LT(deformtest::MaxPointDistance(Deform(filter, input, rest, copy), input), 1e-14)
        << "basis " << basis << " degree " << degree;
    }
  }
}

TEST(LatticeDeformationFilter, AffineMapsWithExactNormalsAndDeterminants)
{
  // Bernstein and trilinear bases reproduce an affine map of the lattice inside it; the
  // normals of a sphere become A^-T n, renormalised, and det J = det A.
  const Eigen::Vector3d o(-1.2, -1.1, -1.3);
  auto rest = Lattice(o, 2.5 * Eigen::Matrix3d::Identity() + 0.1 * Oblique(), 4, 5, 3);
  Eigen::Matrix3d M;
  M << 1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.2, 0.0, 1.2;
  const Eigen::Vector3d t(0.3, -0.2, 0.5);
  auto deformed =
    Moved(rest, [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return M * p + t; });
  vtkNew<vtkSphereSource> sphereSource;
  sphereSource->SetRadius(0.8);
  sphereSource->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphereSource->Update();
  vtkPolyData* sphere = sphereSource->GetOutput();
  const Eigen::Matrix3d normalMap = M.inverse().transpose();
  for (int basis : { vtkLatticeDeformation::BERNSTEIN, vtkLatticeDeformation::TRILINEAR })
  {
    vtkNew<vtkLatticeDeformation> filter;
    filter->SetAllBases(basis);
    filter->ComputeJacobianDeterminantOn();
    vtkPointSet* out = Deform(filter, sphere, rest, deformed);
    vtkDataArray* normals = out->GetPointData()->GetNormals();
    vtkDataArray* det = out->GetPointData()->GetArray("JacobianDeterminant");
    ASSERT_NE(normals, nullptr);
    ASSERT_NE(det, nullptr);
    double worstPoint = 0, worstNormal = 0, worstDet = 0;
    for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
    {
      Eigen::Vector3d x, y, n, m;
      sphere->GetPoint(i, x.data());
      out->GetPoint(i, y.data());
      sphere->GetPointData()->GetNormals()->GetTuple(i, n.data());
      normals->GetTuple(i, m.data());
      worstPoint = std::max(worstPoint, (y - (M * x + t)).norm());
      worstNormal = std::max(worstNormal, (m - (normalMap * n).normalized()).norm());
      worstDet = std::max(worstDet, std::abs(det->GetTuple1(i) - M.determinant()));
    }
    EXPECT_LT(worstPoint, 1e-12) << "basis " << basis;
    EXPECT_LT(worstNormal, 1e-6) << "basis " << basis << " (float normals)";
    EXPECT_LT(worstDet, 1e-10) << "basis " << basis;
  }
}

TEST(LatticeDeformationFilter, OutsideUnchangedOrContinued)
{
  const Eigen::Vector3d o(0, 0, 0);
  auto rest = Lattice(o, Eigen::Matrix3d::Identity(), 4, 4, 4);
  // Lift the whole top layer (k = 3) by 0.5: points above the lattice jump under Unchanged
  // and follow the top under Continued.
  auto deformed = Moved(rest,
    [](const Eigen::Vector3d& p) -> Eigen::Vector3d
    { return p[2] > 0.99 ? Eigen::Vector3d(p + Eigen::Vector3d(0, 0, 0.5)) : p; });
  const std::vector<Eigen::Vector3d> x = { { 0.5, 0.5, 1.0 - 1e-9 }, { 0.5, 0.5, 1.0 + 1e-9 },
    { 0.5, 0.5, 1.7 } };
  auto input = Cloud(x);
  for (int policy : { vtkLatticeDeformation::UNCHANGED, vtkLatticeDeformation::CONTINUED })
  {
    for (int basis : { 0, 1, 2 })
    {
      vtkNew<vtkLatticeDeformation> filter;
      filter->SetOutsidePolicy(policy);
      filter->SetAllBases(basis);
      vtkPointSet* out = Deform(filter, input, rest, deformed);
      double inside[3], justOutside[3], far[3];
      out->GetPoint(0, inside);
      out->GetPoint(1, justOutside);
      out->GetPoint(2, far);
      EXPECT_GT(inside[2] - x[0][2], 0.1) << "the top of the lattice moves points up";
      if (policy == vtkLatticeDeformation::UNCHANGED)
      {
        EXPECT_EQ(Eigen::Vector3d(justOutside), x[1]);
        EXPECT_EQ(Eigen::Vector3d(far), x[2]);
      }
      else
      {
        EXPECT_NEAR(justOutside[2] - x[1][2], inside[2] - x[0][2], 1e-6) << "continuous";
        EXPECT_NEAR(far[2] - x[2][2], inside[2] - x[0][2], 1e-6) << "the boundary's motion";
      }
    }
  }
}

TEST(LatticeDeformationFilter, FrameFromFieldDataOrPointsAndBadLattices)
{
  const Eigen::Vector3d o(0.5, 0.5, 0.5);
  auto withFrame = Lattice(o, Oblique(), 3, 4, 3, true);
  auto withoutFrame = Lattice(o, Oblique(), 3, 4, 3, false);
  auto input = Cloud(LocalRandom(o, Oblique(), 100, 0.0, 1.0, 9));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  auto deformed = Moved(withFrame,
    [&](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)); });
  vtkNew<vtkLatticeDeformation> a, b;
  EXPECT_LT(deformtest::MaxPointDistance(
              Deform(a, input, withFrame, deformed), Deform(b, input, withoutFrame, deformed)),
    1e-13);
  EXPECT_GT(deformtest::MaxPointDistance(a->GetOutput(), input), 0.01);

  auto expectError =
    [&](vtkStructuredGrid* rest, vtkStructuredGrid* moved, const char* what, int degree = 3)
  {
    vtkNew<vtkLatticeDeformation> f;
    vtkNew<MessageObserver> messages;
    messages->Watch(f);
    // A good run first, so that an empty output proves the error path cleared it.
    ASSERT_EQ(Deform(f, input, withFrame, deformed)->GetNumberOfPoints(), 100);
    f->SetAllDegrees(degree);
    vtkPointSet* out = Deform(f, input, rest, moved);
    ASSERT_EQ(messages->Errors.size(), 1u) << what;
    EXPECT_NE(messages->Errors[0].find(what), std::string::npos) << messages->Errors[0];
    EXPECT_EQ(out->GetNumberOfPoints(), 0) << what;
  };
  // One rest control point off its place.
  auto irregular = Moved(withoutFrame, [](const Eigen::Vector3d& p) { return p; });
  irregular->GetPoints()->SetPoint(7, 10.0, 10.0, 10.0);
  expectError(irregular, deformed, "regular");
  // A frame in the field data that disagrees with the points.
  auto wrongFrame = Moved(withFrame, [](const Eigen::Vector3d& p) { return p; });
  wrongFrame->GetFieldData()->GetArray("LatticeOrigin")->SetTuple3(0, 0, 0, 0);
  expectError(wrongFrame, deformed, "field data");
  // A deformed lattice of other dimensions (same point count: 4 x 3 x 3).
  auto other = Lattice(o, Oblique(), 4, 3, 3, true);
  expectError(withFrame, other, "dimensions");
  // A flat lattice.
  Eigen::Matrix3d flat = Oblique();
  flat.col(2) = flat.col(0);
  auto degenerate = Lattice(o, flat, 3, 4, 3, false);
  expectError(degenerate, degenerate, "egenerate");
  // A B-spline degree out of range.
  expectError(withFrame, deformed, "Degree", 7);
  // A lattice that is not a structured grid.
  vtkNew<vtkPolyData> notAGrid;
  notAGrid->ShallowCopy(Cloud(LocalRandom(o, Oblique(), 36, 0.0, 1.0, 4)));
  {
    vtkNew<vtkLatticeDeformation> f;
    vtkNew<MessageObserver> messages;
    messages->Watch(f);
    ASSERT_EQ(Deform(f, input, withFrame, deformed)->GetNumberOfPoints(), 100);
    f->SetInputData(1, notAGrid);
    f->SetInputData(2, notAGrid);
    f->Update();
    ASSERT_EQ(messages->Errors.size(), 1u);
    EXPECT_NE(messages->Errors[0].find("vtkStructuredGrid"), std::string::npos)
      << messages->Errors[0];
    EXPECT_EQ(vtkPointSet::SafeDownCast(f->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
  }
}

TEST(LatticeDeformationFilter, BindsOnceAcrossInputsAndBases)
{
  const Eigen::Vector3d o(0, 0, 0);
  auto rest = Lattice(o, Eigen::Matrix3d::Identity(), 4, 4, 4);
  auto deformed = Moved(rest,
    [](const Eigen::Vector3d& p) -> Eigen::Vector3d
    { return p + Eigen::Vector3d(0.1 * p[2] * p[2], 0, 0); });
  vtkNew<vtkLatticeDeformation> filter;
  for (unsigned seed = 0; seed < 3; ++seed)
  {
    Deform(
      filter, Cloud(LocalRandom(o, Eigen::Matrix3d::Identity(), 50, 0, 1, seed)), rest, deformed);
    filter->SetAllBases(seed % 3);
  }
  EXPECT_EQ(filter->GetBindCount(), 1);
  // And a changed basis does change the result (it is not cached away).
  auto input = Cloud(LocalRandom(o, Eigen::Matrix3d::Identity(), 50, 0, 1, 11));
  filter->SetBasisToBernstein();
  vtkNew<vtkPolyData> bernstein;
  bernstein->DeepCopy(Deform(filter, input, rest, deformed));
  filter->SetBasisToBSpline();
  EXPECT_GT(deformtest::MaxPointDistance(Deform(filter, input, rest, deformed), bernstein), 1e-4);
}

TEST(LatticeDeformationFilter, ThreadedEvaluationMatchesTheCoreOnManyPoints)
{
  // Enough points for the base class's threaded blocks, with normals (analytic Jacobians
  // from several threads at once); compared with the core's serial map.
  const Eigen::Vector3d o(-0.5, -0.5, -0.5);
  auto rest = Lattice(o, Oblique(), 5, 4, 6);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  auto deformed = Moved(rest,
    [&](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)); });
  const auto x = LocalRandom(o, Oblique(), 60000, -0.1, 1.1, 17);
  auto input = Cloud(x);
  vtkNew<vtkFloatArray> normals;
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(60000);
  for (vtkIdType i = 0; i < 60000; ++i)
  {
    normals->SetTuple3(i, 0.0, 0.0, 1.0);
  }
  input->GetPointData()->SetNormals(normals);
  vtkNew<vtkLatticeDeformation> filter;
  filter->SetOutsidePolicy(vtkLatticeDeformation::CONTINUED);
  vtkPointSet* out = Deform(filter, input, rest, deformed);

  deform::LatticeOptions p;
  p.Origin = o;
  p.Axes = Oblique();
  p.Dimensions = { { 5, 4, 6 } };
  p.Outside = deform::LatticeOutside::Continued;
  const deform::LatticeDeformation lattice(p);
  Eigen::MatrixX3d D(rest->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < rest->GetNumberOfPoints(); ++i)
  {
    Eigen::Vector3d a, b;
    rest->GetPoint(i, a.data());
    deformed->GetPoint(i, b.data());
    D.row(i) = (b - a).transpose();
  }
  double worstPoint = 0, worstNormal = 0;
  for (vtkIdType i = 0; i < 60000; i += 7)
  {
    Eigen::Matrix3d J;
    const Eigen::Vector3d y = lattice.Map(x[i], D, &J);
    Eigen::Vector3d got, n;
    out->GetPoint(i, got.data());
    out->GetPointData()->GetNormals()->GetTuple(i, n.data());
    worstPoint = std::max(worstPoint, (got - y).norm());
    const Eigen::Vector3d expected =
      (J.inverse().transpose() * Eigen::Vector3d(0, 0, 1)).normalized();
    worstNormal = std::max(worstNormal, (n - expected).norm());
  }
  EXPECT_LT(worstPoint, 1e-12);
  EXPECT_LT(worstNormal, 1e-6);
}

TEST(LatticeDeformationFilter, DirectManipulationPipelineMeetsTheConstraintsAndWarnsOnMismatch)
{
  // Lattice Direct Manipulation -> Lattice Deformation: the shape's constraint points
  // reach their targets with the same settings; other settings get a warning (the output
  // carries the settings the solve assumed).
  const Eigen::Vector3d o(-1, -1, -1);
  auto rest = Lattice(o, 2.0 * Eigen::Matrix3d::Identity(), 5, 5, 5);
  const std::vector<Eigen::Vector3d> c = { { 0.2, 0.1, 0.3 }, { -0.5, 0.4, -0.2 } };
  const std::vector<Eigen::Vector3d> t = { { 0.4, 0.0, 0.35 }, { -0.55, 0.6, -0.1 } };
  vtkNew<vtkLatticeDirectManipulation> dm;
  dm->SetInputData(0, rest);
  dm->SetInputData(1, Cloud(c));
  dm->SetInputData(2, Cloud(t));
  dm->Update();
  auto* solved = vtkStructuredGrid::SafeDownCast(dm->GetOutputDataObject(0));
  ASSERT_EQ(solved->GetNumberOfPoints(), rest->GetNumberOfPoints());
  for (int basis : { vtkLatticeDeformation::BSPLINE, vtkLatticeDeformation::BERNSTEIN })
  {
    vtkNew<vtkLatticeDeformation> f;
    vtkNew<MessageObserver> messages;
    messages->Watch(f);
    f->SetAllBases(basis);
    vtkPointSet* out = Deform(f, Cloud(c), rest, solved);
    double worst = 0;
    for (int q = 0; q < 2; ++q)
    {
      Eigen::Vector3d y;
      out->GetPoint(q, y.data());
      worst = std::max(worst, (y - t[q]).norm());
    }
    if (basis == vtkLatticeDeformation::BSPLINE) // the settings of the solve
    {
      EXPECT_LT(worst, 1e-9);
      EXPECT_TRUE(messages->Warnings.empty());
    }
    else
    {
      EXPECT_GT(worst, 1e-3);
      ASSERT_EQ(messages->Warnings.size(), 1u);
      EXPECT_NE(messages->Warnings[0].find("Direct Manipulation"), std::string::npos);
    }
  }
}
