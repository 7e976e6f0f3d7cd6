// vtkLatticeDeformation (free-form deformation) against VTK's vtkBSplineTransform (the same
// cubic B-spline displacement grid), and the invariants: identity for every basis, affine
// maps with exact normals and Jacobian determinants, the outside policy, bind caching and
// the errors a user can act on.
#include "DeformTestUtilities.h"
#include "vtkLatticeDeformation.h"

#include "vtkBSplineTransform.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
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
vtkSmartPointer<vtkStructuredGrid> Lattice(const Eigen::Vector3d& o, const Eigen::Matrix3d& A,
  int ni, int nj, int nk, bool withFrame = true)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
      {
        const Eigen::Vector3d p = o + A * Eigen::Vector3d(double(i) / (ni - 1),
                                            double(j) / (nj - 1), double(k) / (nk - 1));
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
std::vector<Eigen::Vector3d> LocalRandom(const Eigen::Vector3d& o, const Eigen::Matrix3d& A,
  int n, double lo, double hi, unsigned seed)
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
  f->Update();
  return vtkPointSet::SafeDownCast(f->GetOutputDataObject(0));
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
  auto deformed = Moved(rest, [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng));
  });

  vtkNew<vtkImageData> coefficients;
  coefficients->SetDimensions(dims[0], dims[1], dims[2]);
  coefficients->SetOrigin(o.data());
  coefficients->SetSpacing(extent[0] / (dims[0] - 1), extent[1] / (dims[1] - 1),
    extent[2] / (dims[2] - 1));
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
  auto deformed = Moved(rest, [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return M * p + t; });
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
  auto deformed = Moved(rest, [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return p[2] > 0.99 ? Eigen::Vector3d(p + Eigen::Vector3d(0, 0, 0.5)) : p;
  });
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
  auto deformed = Moved(withFrame, [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng));
  });
  vtkNew<vtkLatticeDeformation> a, b;
  EXPECT_LT(deformtest::MaxPointDistance(Deform(a, input, withFrame, deformed),
              Deform(b, input, withoutFrame, deformed)),
    1e-13);
  EXPECT_GT(deformtest::MaxPointDistance(a->GetOutput(), input), 0.01);

  auto expectError = [&](vtkStructuredGrid* rest, vtkStructuredGrid* moved, const char* what,
                       int degree = 3) {
    vtkNew<vtkLatticeDeformation> f;
    vtkNew<MessageObserver> messages;
    messages->Watch(f);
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
}

TEST(LatticeDeformationFilter, BindsOnceAcrossInputsAndBases)
{
  const Eigen::Vector3d o(0, 0, 0);
  auto rest = Lattice(o, Eigen::Matrix3d::Identity(), 4, 4, 4);
  auto deformed = Moved(rest, [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return p + Eigen::Vector3d(0.1 * p[2] * p[2], 0, 0);
  });
  vtkNew<vtkLatticeDeformation> filter;
  for (unsigned seed = 0; seed < 3; ++seed)
  {
    Deform(filter, Cloud(LocalRandom(o, Eigen::Matrix3d::Identity(), 50, 0, 1, seed)), rest, deformed);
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
