// vtkRBFDeformation: the VTK adapter of deform::RBFInterpolant (Botsch & Kobbelt 2005).
//
// Expected values come from outside the filter: VTK's own vtkThinPlateSplineTransform (the
// same biharmonic phi(r) = r spline, solved by VTK with a Jacobi eigendecomposition of the
// full saddle system), closed-form affine maps and their Jacobians, the targets themselves
// (interpolation), a least-squares affine fit solved here (the limit of heavy smoothing),
// and, for the large threaded run and the caching checks, deform::RBFInterpolant or a fresh
// filter on the same data.
#include "CageGeometry.h"
#include "DeformTestUtilities.h"
#include "RBFInterpolant.h"
#include "vtkRBFDeformation.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkThinPlateSplineTransform.h"
#include "vtkTrivialProducer.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

using deformtest::MessageObserver;

namespace
{
using Mat = Eigen::MatrixX3d;
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

// n random points, uniform in [lo, hi]^3 (non-coplanar with probability one).
Mat RandomMatrix(int n, unsigned seed, double lo, double hi)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Mat x(n, 3);
  for (int i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      x(i, c) = u(rng);
    }
  }
  return x;
}

vtkSmartPointer<vtkPoints> ToPoints(const Mat& x)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    points->SetPoint(i, x(i, 0), x(i, 1), x(i, 2));
  }
  return points;
}

// A point set with double points and no cells (the controls must agree in cell counts).
vtkSmartPointer<vtkPolyData> Cloud(const Mat& x)
{
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(ToPoints(x));
  return cloud;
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

Mat TuplesOf(vtkDataArray* a)
{
  Mat x(a->GetNumberOfTuples(), 3);
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    double v[3];
    a->GetTuple(i, v);
    x.row(i) << v[0], v[1], v[2];
  }
  return x;
}

vtkSmartPointer<vtkDoubleArray> ArrayOf(const char* name, const Mat& x)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    a->SetTuple3(i, x(i, 0), x(i, 1), x(i, 2));
  }
  return a;
}

Mat Output(vtkRBFDeformation* f)
{
  return PointsOf(vtkDataSet::SafeDownCast(f->GetOutputDataObject(0)));
}

// Largest row distance, relative to max(1, largest row norm of `want`).
double RelativeError(const Mat& got, const Mat& want)
{
  EXPECT_EQ(got.rows(), want.rows());
  EXPECT_GT(want.rows(), 0);
  if (got.rows() != want.rows() || want.rows() == 0)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double scale = std::max(1.0, want.rowwise().norm().maxCoeff());
  return (got - want).rowwise().norm().maxCoeff() / scale;
}

struct KernelCase
{
  const char* Name;
  int Kernel;
  double Shape;
  double Radius;
};

void Configure(vtkRBFDeformation* f, const KernelCase& k)
{
  f->SetKernel(k.Kernel);
  f->SetShapeParameter(k.Shape);
  f->SetSupportRadius(k.Radius);
}

// Centres in [-1, 1]^3: Gaussian with e = 3 and Wendland with R = 1.5 keep the systems well
// conditioned, and each Wendland centre reaches several others.
const KernelCase AllKernels[] = {
  { "Triharmonic", vtkRBFDeformation::TRIHARMONIC, 1.0, 1.0 },
  { "Biharmonic", vtkRBFDeformation::BIHARMONIC, 1.0, 1.0 },
  { "ThinPlate", vtkRBFDeformation::THIN_PLATE, 1.0, 1.0 },
  { "Gaussian", vtkRBFDeformation::GAUSSIAN, 3.0, 1.0 },
  { "InverseMultiquadric", vtkRBFDeformation::INVERSE_MULTIQUADRIC, 3.0, 1.0 },
  { "Wendland", vtkRBFDeformation::WENDLAND, 1.0, 1.5 },
};

// Fresh filter, port 2 = targets: the reference for caching and precedence checks.
Mat FreshResult(const Mat& input, const Mat& rest, const Mat& targets,
  int kernel = vtkRBFDeformation::TRIHARMONIC, double smoothing = 0.0)
{
  vtkNew<vtkRBFDeformation> f;
  f->SetKernel(kernel);
  f->SetSmoothing(smoothing);
  f->SetInputData(0, Cloud(input));
  f->SetInputData(1, Cloud(rest));
  f->SetInputData(2, Cloud(targets));
  f->Update();
  return Output(f);
}
} // namespace

//==============================================================================
// 1. The same function as VTK's thin plate spline with the R basis.

TEST(RBFDeformationFilter, BiharmonicEqualsVTKThinPlateSplineWithRBasis)
{
  const Mat rest = RandomMatrix(30, 11, -1, 1);
  const Mat target = rest + 0.25 * RandomMatrix(30, 12, -1, 1);
  const Mat query = RandomMatrix(400, 13, -1.3, 1.3);
  const Mat vectors = RandomMatrix(400, 14, -1, 1);

  auto input = Cloud(query);
  input->GetPointData()->SetVectors(ArrayOf("V", vectors));
  vtkNew<vtkRBFDeformation> filter;
  filter->SetKernelToBiharmonic();
  filter->SetInputData(0, input);
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(target));
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  auto* out = vtkDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), query.rows());

  // VTK: U(r) = phi(r / Sigma) with phi(r) = r for the R basis; Sigma = 1 gives phi(r) = r.
  vtkNew<vtkThinPlateSplineTransform> tps;
  tps->SetBasisToR();
  tps->SetSigma(1.0);
  tps->SetSourceLandmarks(ToPoints(rest));
  tps->SetTargetLandmarks(ToPoints(target));
  tps->Update();
  Mat want(query.rows(), 3);
  Mat wantVectors(query.rows(), 3);
  for (Eigen::Index i = 0; i < query.rows(); ++i)
  {
    const double x[3] = { query(i, 0), query(i, 1), query(i, 2) };
    double y[3];
    double d[3][3]; // d[r][c] = d y_r / d x_c
    tps->TransformPoint(x, y);
    want.row(i) << y[0], y[1], y[2];
    tps->InternalTransformDerivative(x, y, d);
    for (int r = 0; r < 3; ++r)
    {
      wantVectors(i, r) =
        d[r][0] * vectors(i, 0) + d[r][1] * vectors(i, 1) + d[r][2] * vectors(i, 2);
    }
  }
  const Mat got = PointsOf(out);
  EXPECT_LT(RelativeError(got, want), 1e-9);
  EXPECT_GT((got - query).rowwise().norm().maxCoeff(), 0.05) << "the map must move points";
  ASSERT_NE(out->GetPointData()->GetVectors(), nullptr);
  EXPECT_LT(RelativeError(TuplesOf(out->GetPointData()->GetVectors()), wantVectors), 1e-8)
    << "vectors follow the Jacobian of the same spline";

  // The comparison discriminates: the default r^3 kernel is a different function.
  filter->SetKernelToTriharmonic();
  filter->Update();
  EXPECT_GT(RelativeError(Output(filter), want), 1e-4);
}

//==============================================================================
// 2. Exact interpolation, and affine reproduction, for every kernel.

class RBFDeformationPerKernel : public ::testing::TestWithParam<KernelCase>
{
};

TEST_P(RBFDeformationPerKernel, InputPointsAtTheCentresLandOnTheTargets)
{
  const KernelCase& k = GetParam();
  const Mat rest = RandomMatrix(25, 21, -1, 1);
  const Mat target = rest + 0.3 * RandomMatrix(25, 22, -1, 1);
  vtkNew<vtkRBFDeformation> filter;
  Configure(filter, k);
  filter->SetInputData(0, Cloud(rest)); // the same coordinates, a separate object
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(target));
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty()) << k.Name;
  EXPECT_LT(RelativeError(Output(filter), target), 1e-9) << k.Name;
}

TEST_P(RBFDeformationPerKernel, AffineTargetsReproduceTheAffineMapWithItsJacobian)
{
  const KernelCase& k = GetParam();
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, -0.2, 0.9, 0.25, 0.15, -0.3, 1.1;
  ASSERT_GT(A.determinant(), 0);
  const Eigen::RowVector3d b(0.3, -0.2, 0.5);
  const Mat rest = RandomMatrix(20, 31, -1, 1);
  const Mat target = (rest * A.transpose()).rowwise() + b;

  const Mat query = RandomMatrix(300, 32, -1.5, 1.5);
  Mat normals = RandomMatrix(300, 33, -1, 1);
  normals.rowwise().normalize();
  const Mat vectors = RandomMatrix(300, 34, -1, 1);
  auto input = Cloud(query);
  input->GetPointData()->SetNormals(ArrayOf("N", normals));
  input->GetPointData()->SetVectors(ArrayOf("V", vectors));

  vtkNew<vtkRBFDeformation> filter;
  Configure(filter, k);
  filter->ComputeJacobianDeterminantOn();
  filter->SetInputData(0, input);
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(target));
  filter->Update();
  auto* out = vtkDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), query.rows()) << k.Name;

  const Mat wantPoints = (query * A.transpose()).rowwise() + b;
  Mat wantNormals = normals * A.inverse(); // rows: (A^-T n)^T = n^T A^-1
  wantNormals.rowwise().normalize();
  const Mat wantVectors = vectors * A.transpose();
  EXPECT_LT(RelativeError(PointsOf(out), wantPoints), 1e-9) << k.Name;
  ASSERT_NE(out->GetPointData()->GetNormals(), nullptr);
  ASSERT_NE(out->GetPointData()->GetVectors(), nullptr);
  EXPECT_LT(RelativeError(TuplesOf(out->GetPointData()->GetNormals()), wantNormals), 1e-9)
    << k.Name;
  EXPECT_LT(RelativeError(TuplesOf(out->GetPointData()->GetVectors()), wantVectors), 1e-9)
    << k.Name;
  vtkDataArray* det = out->GetPointData()->GetArray("JacobianDeterminant");
  ASSERT_NE(det, nullptr);
  ASSERT_EQ(det->GetNumberOfTuples(), wantNormals.rows());
  for (vtkIdType i = 0; i < det->GetNumberOfTuples(); ++i)
  {
    ASSERT_NEAR(det->GetComponent(i, 0), A.determinant(), 1e-9) << k.Name << " point " << i;
  }
  EXPECT_EQ(filter->GetNumberOfInvertedPoints(), 0);
}

INSTANTIATE_TEST_SUITE_P(RBFDeformation, RBFDeformationPerKernel, ::testing::ValuesIn(AllKernels),
  [](const ::testing::TestParamInfo<KernelCase>& info) { return std::string(info.param.Name); });

//==============================================================================
// 3. Bind caching: the fit depends on the rest centres and the binding parameters only.

TEST(RBFDeformationFilter, MovingTargetsOrTheInputDoesNotRebind)
{
  const Mat rest = RandomMatrix(20, 41, -1, 1);
  Mat target = rest + 0.2 * RandomMatrix(20, 42, -1, 1);
  Mat query = RandomMatrix(200, 43, -1.2, 1.2);
  auto input = Cloud(query);
  auto targets = Cloud(target);
  vtkNew<vtkTrivialProducer> targetProducer;
  targetProducer->SetOutput(targets);

  vtkNew<vtkRBFDeformation> filter;
  filter->SetInputData(0, input);
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputConnection(2, targetProducer->GetOutputPort());
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  const Mat first = Output(filter);
  EXPECT_LT(RelativeError(first, FreshResult(query, rest, target)), 1e-12);

  // Move the targets (port 2): a back-substitution, no new fit.
  target += 0.1 * RandomMatrix(20, 44, -1, 1);
  for (Eigen::Index j = 0; j < target.rows(); ++j)
  {
    targets->GetPoints()->SetPoint(j, target(j, 0), target(j, 1), target(j, 2));
  }
  targets->GetPoints()->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1) << "only the targets moved";
  const Mat second = Output(filter);
  EXPECT_GT((second - first).norm(), 1e-3) << "the output must follow the targets";
  EXPECT_LT(RelativeError(second, FreshResult(query, rest, target)), 1e-12)
    << "a re-solve gives what a fresh filter gives";

  // Change the input geometry: the fit does not depend on it.
  query *= 0.8;
  for (Eigen::Index i = 0; i < query.rows(); ++i)
  {
    input->GetPoints()->SetPoint(i, query(i, 0), query(i, 1), query(i, 2));
  }
  input->GetPoints()->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1) << "the input geometry changed";
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, target)), 1e-12);

  // A different input object altogether.
  const Mat other = RandomMatrix(50, 45, -1, 1);
  filter->SetInputData(0, Cloud(other));
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1) << "a new input object";
  EXPECT_LT(RelativeError(Output(filter), FreshResult(other, rest, target)), 1e-12);

  // Overrides and the handle are targets too.
  filter->AddTargetOverride(3, 0.1, 0.2, 0.3);
  filter->SetHandleIndex(5);
  filter->SetHandleTarget(-0.4, 0.5, 0.6);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1) << "overrides and the handle only move targets";
}

TEST(RBFDeformationFilter, BindingParametersAndMovedRestCentresRebind)
{
  Mat rest = RandomMatrix(20, 51, -1, 1);
  const Mat target = rest + 0.2 * RandomMatrix(20, 52, -1, 1);
  const Mat query = RandomMatrix(100, 53, -1.2, 1.2);
  auto restCloud = Cloud(rest);
  vtkNew<vtkTrivialProducer> restProducer;
  restProducer->SetOutput(restCloud);

  vtkNew<vtkRBFDeformation> filter;
  filter->SetKernelToGaussian();
  filter->SetShapeParameter(3.0);
  filter->SetInputData(0, Cloud(query));
  filter->SetInputConnection(1, restProducer->GetOutputPort());
  filter->SetInputData(2, Cloud(target));
  filter->Update();
  vtkIdType binds = filter->GetBindCount();
  EXPECT_EQ(binds, 1);

  const std::vector<std::pair<std::string, std::function<void()>>> changes = {
    { "ShapeParameter", [&] { filter->SetShapeParameter(2.5); } },
    { "SupportRadius", [&] { filter->SetSupportRadius(2.0); } },
    { "Smoothing", [&] { filter->SetSmoothing(1e-6); } },
    { "Kernel", [&] { filter->SetKernelToTriharmonic(); } },
  };
  for (const auto& change : changes)
  {
    change.second();
    filter->Update();
    EXPECT_EQ(filter->GetBindCount(), binds + 1) << change.first << " must rebind";
    binds = filter->GetBindCount();
  }
  // Setting the same values again changes nothing.
  filter->SetSmoothing(1e-6);
  filter->SetKernelToTriharmonic();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), binds);

  // Move one rest centre (same count): a new fit, and the result of a fresh filter.
  filter->SetSmoothing(0.0);
  filter->Update();
  binds = filter->GetBindCount();
  rest.row(7) += Eigen::RowVector3d(0.05, -0.03, 0.02);
  restCloud->GetPoints()->SetPoint(7, rest(7, 0), rest(7, 1), rest(7, 2));
  restCloud->GetPoints()->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), binds + 1) << "moved rest centres";
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, target)), 1e-12);
}

//==============================================================================
// 4. Where the targets come from.

TEST(RBFDeformationFilter, DisplacementArrayEqualsMovedCentresOnPort2)
{
  const Mat rest = RandomMatrix(20, 61, -1, 1);
  const Mat displacement = 0.2 * RandomMatrix(20, 62, -1, 1);
  const Mat query = RandomMatrix(200, 63, -1.2, 1.2);
  auto restCloud = Cloud(rest);
  restCloud->GetPointData()->AddArray(ArrayOf("D", displacement));

  vtkNew<vtkRBFDeformation> filter;
  filter->SetDisplacementArray("D");
  filter->SetInputData(0, Cloud(query));
  filter->SetInputData(1, restCloud);
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  const Mat want = FreshResult(query, rest, rest + displacement);
  EXPECT_GT((want - query).norm(), 1e-2);
  EXPECT_LT(RelativeError(Output(filter), want), 1e-12);

  // A float array gives the same (up to its precision).
  vtkNew<vtkFloatArray> f;
  f->DeepCopy(restCloud->GetPointData()->GetArray("D"));
  f->SetName("F");
  restCloud->GetPointData()->AddArray(f);
  filter->SetDisplacementArray("F");
  filter->Update();
  EXPECT_LT(RelativeError(Output(filter), want), 1e-6);

  // Port 2, when connected, takes precedence over the array.
  const Mat moved = rest + 0.1 * RandomMatrix(20, 64, -1, 1);
  filter->SetInputData(2, Cloud(moved));
  filter->Update();
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, moved)), 1e-12);

  // "None" (ParaView's no-array value) means no array: identity without port 2.
  filter->SetInputConnection(2, nullptr);
  filter->SetDisplacementArray("None");
  EXPECT_STREQ(filter->GetDisplacementArray(), "");
  filter->Update();
  ASSERT_EQ(Output(filter).rows(), query.rows());
  EXPECT_EQ(Output(filter), query);
  EXPECT_TRUE(messages->Errors.empty());
}

TEST(RBFDeformationFilter, OverridesThenTheHandleOverrideTheTargets)
{
  const Mat rest = RandomMatrix(20, 71, -1, 1);
  const Mat moved = rest + 0.2 * RandomMatrix(20, 72, -1, 1);
  const Mat query = RandomMatrix(200, 73, -1.2, 1.2);
  auto restCloud = Cloud(rest);
  restCloud->GetPointData()->AddArray(ArrayOf("D", moved - rest));

  const Eigen::RowVector3d o3(0.9, -0.8, 0.7), o5(-0.5, 0.4, 0.3), h5(0.25, 0.35, -0.45);
  vtkNew<vtkRBFDeformation> filter;
  filter->SetInputData(0, Cloud(query));
  filter->SetInputData(1, restCloud);
  filter->SetInputData(2, Cloud(moved));
  filter->AddTargetOverride(3, o3[0], o3[1], o3[2]);
  filter->AddTargetOverrideRow(5.0000001, o5[0], o5[1], o5[2]); // ParaView's row: rounded
  EXPECT_EQ(filter->GetNumberOfTargetOverrides(), 2);
  filter->Update();
  Mat want = moved;
  want.row(3) = o3;
  want.row(5) = o5;
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, want)), 1e-12)
    << "overrides replace port 2's rows";

  // The handle is applied last, over an override of the same centre.
  filter->SetHandleIndex(5);
  filter->SetHandleTarget(h5[0], h5[1], h5[2]);
  filter->Update();
  want.row(5) = h5;
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, want)), 1e-12)
    << "the handle wins over an override";

  // With the centres as input, the handle centre lands exactly on the handle target.
  filter->SetInputData(0, Cloud(rest));
  filter->Update();
  EXPECT_LT(RelativeError(Output(filter), want), 1e-9);

  // The same over the displacement array.
  filter->SetInputConnection(2, nullptr);
  filter->SetDisplacementArray("D");
  filter->SetInputData(0, Cloud(query));
  filter->Update();
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, want)), 1e-12)
    << "overrides and the handle over DisplacementArray";

  // Without port 2 or array, the other centres are pinned.
  filter->SetDisplacementArray(nullptr);
  filter->Update();
  Mat pinned = rest;
  pinned.row(3) = o3;
  pinned.row(5) = h5;
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, pinned)), 1e-12);

  // Only the handle.
  filter->ClearTargetOverrides();
  EXPECT_EQ(filter->GetNumberOfTargetOverrides(), 0);
  filter->Update();
  pinned.row(3) = rest.row(3);
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, pinned)), 1e-12);
}

TEST(RBFDeformationFilter, WithoutAnyTargetTheOutputIsTheInputAndNothingBinds)
{
  const Mat rest = RandomMatrix(20, 81, -1, 1);
  const Mat query = RandomMatrix(200, 82, -1.2, 1.2);
  auto input = Cloud(query);
  auto restCloud = Cloud(rest);
  restCloud->GetPointData()->AddArray(ArrayOf("D", 0.2 * RandomMatrix(20, 83, -1, 1)));
  vtkNew<vtkRBFDeformation> filter;
  filter->SetInputData(0, input);
  filter->SetInputData(1, restCloud);
  filter->SetHandleTarget(1, 2, 3); // ignored: HandleIndex is -1
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  ASSERT_EQ(Output(filter).rows(), query.rows());
  EXPECT_EQ(Output(filter), query);
  EXPECT_EQ(filter->GetBindCount(), 0);

  // A handle makes it a deformation (all other centres pinned) ...
  filter->SetHandleIndex(2);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  EXPECT_GT((Output(filter) - query).norm(), 1e-3);
  // ... and removing it gives the identity again.
  filter->SetHandleIndex(-1);
  filter->Update();
  ASSERT_EQ(Output(filter).rows(), query.rows());
  EXPECT_EQ(Output(filter), query);
  EXPECT_EQ(filter->GetBindCount(), 1);
}

TEST(RBFDeformationFilter, NotYetConfiguredGivesTheInputWithoutAMessage)
{
  // As the GUI creates it from the menu: a mesh, no centres, no Constraint Array.
  const Mat query = RandomMatrix(50, 84, -1, 1);
  vtkNew<vtkRBFDeformation> filter;
  filter->SetInputData(0, Cloud(query));
  filter->SetDisplacementArray("None");
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_TRUE(messages->Warnings.empty());
  ASSERT_EQ(Output(filter).rows(), query.rows());
  EXPECT_EQ(Output(filter), query);

  // Asking for a motion without centres is an error that says what to connect.
  filter->SetHandleIndex(0);
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(messages->Errors[0].find("connect the centres to port 1"), std::string::npos);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(RBFDeformationFilter, DefaultsMatchTheXML)
{
  vtkNew<vtkRBFDeformation> f;
  EXPECT_EQ(f->GetKernel(), vtkRBFDeformation::TRIHARMONIC);
  EXPECT_STREQ(f->GetKernelAsString(), "Triharmonic");
  EXPECT_EQ(f->GetShapeParameter(), 1.0);
  EXPECT_EQ(f->GetSupportRadius(), 1.0);
  EXPECT_EQ(f->GetSmoothing(), 0.0);
  EXPECT_STREQ(f->GetDisplacementArray(), "");
  EXPECT_EQ(f->GetHandleIndex(), -1);
  EXPECT_EQ(f->GetNumberOfTargetOverrides(), 0);
  EXPECT_EQ(f->GetNumberOfControlPorts(), 2);
  EXPECT_EQ(f->GetMethod(), vtkRBFDeformation::AUTOMATIC);
  EXPECT_STREQ(f->GetMethodAsString(), "Automatic");
  EXPECT_EQ(f->GetBoundaryTolerance(), 1e-4);
  EXPECT_EQ(f->GetMaximumNumberOfCentres(), 5000);
  EXPECT_STREQ(f->GetConstraintDisplacementArray(), "");
  EXPECT_EQ(f->GetHandleRotationAngle(), 0.0);
  const double* axis = f->GetHandleRotationAxis();
  EXPECT_EQ(std::vector<double>(axis, axis + 3), std::vector<double>({ 0, 0, 1 }));
  const double* m = f->GetHandleTransform();
  for (int i = 0; i < 16; ++i)
  {
    EXPECT_EQ(m[i], i % 5 == 0 ? 1.0 : 0.0);
  }
  EXPECT_FALSE(f->GetComputeCellQuality());
  f->SetMaximumNumberOfCentres(20000); // beyond what a fit takes: clamped
  EXPECT_EQ(f->GetMaximumNumberOfCentres(), 10000);
  f->SetKernelToWendland();
  EXPECT_STREQ(f->GetKernelAsString(), "Wendland");
  f->SetKernelToThinPlate();
  EXPECT_STREQ(f->GetKernelAsString(), "ThinPlate");
}

//==============================================================================
// 5. Errors: one message saying what is wrong, and an empty output.

namespace
{
struct ErrorCase
{
  std::string Name;
  std::string Substring;
  std::function<void(vtkRBFDeformation*)> Setup;
};

void ExpectOneError(const ErrorCase& c)
{
  vtkNew<vtkRBFDeformation> filter;
  // A valid set-up, which each case then breaks.
  const Mat rest = RandomMatrix(12, 91, -1, 1);
  filter->SetInputData(0, Cloud(RandomMatrix(50, 92, -1, 1)));
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(rest + 0.1 * RandomMatrix(12, 93, -1, 1)));
  c.Setup(filter);
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u) << c.Name;
  EXPECT_NE(messages->Errors[0].find(c.Substring), std::string::npos)
    << c.Name << ": " << messages->Errors[0];
  auto* out = vtkDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->GetNumberOfPoints(), 0) << c.Name;
}

vtkSmartPointer<vtkPolyData> CloudWithNaN(const Mat& x, int row)
{
  Mat y = x;
  y(row, 1) = NaN;
  return Cloud(y);
}
} // namespace

TEST(RBFDeformationFilter, ErrorsGiveOneMessageAndAnEmptyOutput)
{
  const Mat three = RandomMatrix(3, 101, -1, 1);
  Mat coplanar = RandomMatrix(10, 102, -1, 1);
  coplanar.col(2) =
    0.3 * coplanar.col(0) - 0.2 * coplanar.col(1) + Eigen::VectorXd::Constant(10, 0.1);
  Mat duplicate = RandomMatrix(10, 103, -1, 1);
  duplicate.row(6) = duplicate.row(2);
  Mat nearDuplicate = duplicate; // within the relative tolerance (1e-9 of the diagonal)
  nearDuplicate.row(6) += Eigen::RowVector3d(1e-12, -1e-12, 1e-12);
  const Mat twelve = RandomMatrix(12, 91, -1, 1); // the rest centres of ExpectOneError

  const std::vector<ErrorCase> cases = {
    { "ThreeCentres", "There are 3 centres",
      [&](vtkRBFDeformation* f)
      {
        f->SetInputData(1, Cloud(three));
        f->SetInputData(2, Cloud(three));
      } },
    { "CoplanarCentres", "lie on one plane",
      [&](vtkRBFDeformation* f)
      {
        f->SetInputData(1, Cloud(coplanar));
        f->SetInputData(2, Cloud(coplanar));
      } },
    { "DuplicateCentres", "Centres 2 and 6 coincide",
      [&](vtkRBFDeformation* f)
      {
        f->SetInputData(1, Cloud(duplicate));
        f->SetInputData(2, Cloud(duplicate));
      } },
    { "NearlyDuplicateCentres", "Centres 2 and 6 coincide",
      [&](vtkRBFDeformation* f)
      {
        f->SetInputData(1, Cloud(nearDuplicate));
        f->SetInputData(2, Cloud(nearDuplicate));
      } },
    { "CountsDiffer", "deformed control object (port 2) has 11 points",
      [&](vtkRBFDeformation* f) { f->SetInputData(2, Cloud(twelve.topRows(11))); } },
    { "MissingDisplacementArray", "no 3-component point array 'Nope'",
      [&](vtkRBFDeformation* f)
      {
        f->SetInputConnection(2, nullptr);
        f->SetDisplacementArray("Nope");
      } },
    { "OneComponentDisplacementArray", "no 3-component point array 'S'",
      [&](vtkRBFDeformation* f)
      {
        auto rest = Cloud(twelve);
        vtkNew<vtkDoubleArray> s;
        s->SetName("S");
        s->SetNumberOfTuples(12);
        s->Fill(0.1);
        rest->GetPointData()->AddArray(s);
        f->SetInputData(1, rest);
        f->SetInputConnection(2, nullptr);
        f->SetDisplacementArray("S");
      } },
    { "OverrideIndexTooLarge", "a target override names centre 12",
      [&](vtkRBFDeformation* f) { f->AddTargetOverride(12, 0, 0, 0); } },
    { "OverrideIndexNegative", "a target override names centre -1",
      [&](vtkRBFDeformation* f) { f->AddTargetOverride(-1, 0, 0, 0); } },
    { "OverrideRowOfNoCentre", "a target override names centre -0.6",
      [&](vtkRBFDeformation* f) { f->AddTargetOverrideRow(-0.6, 0, 0, 0); } },
    { "HandleIndexTooLarge", "HandleIndex is 12",
      [&](vtkRBFDeformation* f) { f->SetHandleIndex(12); } },
    { "NaNTargetOnPort2", "deformed control object (port 2) has non-finite",
      [&](vtkRBFDeformation* f) { f->SetInputData(2, CloudWithNaN(twelve, 4)); } },
    { "NaNHandleTarget", "HandleTarget is (0, nan, 0); give a finite position",
      [&](vtkRBFDeformation* f)
      {
        f->SetHandleIndex(3);
        f->SetHandleTarget(0, NaN, 0);
      } },
    { "NaNOverride", "the target override of centre 2 is (nan, 0, 0); give a finite position",
      [&](vtkRBFDeformation* f) { f->AddTargetOverride(2, NaN, 0, 0); } },
    { "NaNRestCentre", "rest control object (port 1) has non-finite",
      [&](vtkRBFDeformation* f) { f->SetInputData(1, CloudWithNaN(twelve, 4)); } },
    { "GaussianShapeZero", "shape parameter must be positive",
      [&](vtkRBFDeformation* f)
      {
        f->SetKernelToGaussian();
        f->SetShapeParameter(0.0);
      } },
    { "InverseMultiquadricShapeNegative", "shape parameter must be positive",
      [&](vtkRBFDeformation* f)
      {
        f->SetKernelToInverseMultiquadric();
        f->SetShapeParameter(-1.0);
      } },
    { "WendlandRadiusZero", "support radius",
      [&](vtkRBFDeformation* f)
      {
        f->SetKernelToWendland();
        f->SetSupportRadius(0.0);
      } },
    { "NegativeSmoothing", "Smoothing must be",
      [&](vtkRBFDeformation* f) { f->SetSmoothing(-1.0); } },
  };
  for (const auto& c : cases)
  {
    SCOPED_TRACE(c.Name);
    ExpectOneError(c);
  }
}

TEST(RBFDeformationFilter, RecoversAfterAnError)
{
  const Mat rest = RandomMatrix(12, 111, -1, 1);
  const Mat target = rest + 0.1 * RandomMatrix(12, 112, -1, 1);
  const Mat query = RandomMatrix(40, 113, -1, 1);
  vtkNew<vtkRBFDeformation> filter;
  filter->SetInputData(0, Cloud(query));
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(target));
  filter->SetHandleIndex(40);
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_EQ(messages->Errors.size(), 1u);
  filter->SetHandleIndex(-1);
  filter->Update();
  EXPECT_EQ(messages->Errors.size(), 1u);
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, target)), 1e-12);

  // A failed fit (coplanar centres), then valid ones.
  Mat flat = rest;
  flat.col(2).setZero();
  filter->SetInputData(1, Cloud(flat));
  filter->SetInputData(2, Cloud(flat));
  filter->Update();
  EXPECT_EQ(messages->Errors.size(), 2u);
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(target));
  filter->Update();
  EXPECT_EQ(messages->Errors.size(), 2u);
  EXPECT_LT(RelativeError(Output(filter), FreshResult(query, rest, target)), 1e-12);
}

//==============================================================================
// 6. Smoothing: approach, do not meet, and stay continuous.

namespace
{
// Least-squares affine fit y ~ [1 x] C of the targets at the centres: the limit of the
// regularised fit as the smoothing grows (the kernel part then vanishes).
Mat LeastSquaresAffine(const Mat& centres, const Mat& targets, const Mat& query)
{
  Eigen::MatrixXd P(centres.rows(), 4);
  P.col(0).setOnes();
  P.rightCols(3) = centres;
  const Eigen::MatrixXd C = P.colPivHouseholderQr().solve(Eigen::MatrixXd(targets));
  Eigen::MatrixXd Q(query.rows(), 4);
  Q.col(0).setOnes();
  Q.rightCols(3) = query;
  return Q * C;
}
} // namespace

TEST(RBFDeformationFilter, SmoothingApproachesTheCentresAndStaysContinuous)
{
  const Mat rest = RandomMatrix(30, 121, -1, 1);
  const Mat target = rest + 0.2 * RandomMatrix(30, 122, -1, 1);
  for (int kernel : { vtkRBFDeformation::TRIHARMONIC, vtkRBFDeformation::BIHARMONIC })
  {
    SCOPED_TRACE(kernel);
    vtkNew<vtkRBFDeformation> filter;
    filter->SetKernel(kernel);
    filter->SetInputData(0, Cloud(rest));
    filter->SetInputData(1, Cloud(rest));
    filter->SetInputData(2, Cloud(target));
    double previous = 0;
    for (double lambda : { 1e-6, 1e-5, 1e-4, 1e-3 })
    {
      filter->SetSmoothing(lambda);
      filter->Update();
      ASSERT_EQ(Output(filter).rows(), target.rows());
      const Mat residual = target - Output(filter);
      const double worst = residual.rowwise().norm().maxCoeff();
      const double largest = (target - rest).rowwise().norm().maxCoeff();
      EXPECT_GT(worst, 1e-8) << "lambda " << lambda << ": the centres are not met exactly";
      EXPECT_LT(worst, 0.1 * largest) << "lambda " << lambda << ": but nearly";
      // The residual sum of squares of a smoothing spline grows with lambda.
      EXPECT_GT(residual.norm(), previous) << "lambda " << lambda;
      previous = residual.norm();
      // The residual is lambda w (up to sign), and w is orthogonal to the linear
      // polynomials: sum_j r_j = 0 and sum_j r_j c_j^T = 0.
      EXPECT_LT(residual.colwise().sum().norm(), 1e-11);
      EXPECT_LT((residual.transpose() * rest).norm(), 1e-11);
    }

    // Over a sweep of lambda across the kernel matrix's scales, the residual sum of squares
    // grows monotonically and stays below that of the least-squares affine fit (its limit):
    // in the eigenbasis of the projected kernel matrix (eigenvalues mu_i > 0 for the proper
    // sign), RSS = sum_i (lambda / (mu_i + lambda))^2 e_i^2.
    const Mat affineFit = LeastSquaresAffine(rest, target, rest);
    const double affineRSS = (target - affineFit).squaredNorm();
    double rss = 0;
    for (double lambda = 1e-3; lambda < 2e3; lambda *= 1.5)
    {
      filter->SetSmoothing(lambda);
      filter->Update();
      const Mat mapped = Output(filter);
      ASSERT_EQ(mapped.rows(), rest.rows()) << "lambda " << lambda;
      const double next = (target - mapped).squaredNorm();
      EXPECT_GE(next, rss * (1 - 1e-9)) << "lambda " << lambda;
      EXPECT_LE(next, affineRSS * (1 + 1e-9)) << "lambda " << lambda;
      rss = next;
    }
    EXPECT_GT(rss, 0.5 * affineRSS) << "the sweep reaches the heavily smoothed regime";

    // Continuity: along a segment through a centre, steps of 1e-4 move the output by
    // at most a small multiple of 1e-4 (Lipschitz, no jump at the centre).
    filter->SetSmoothing(1e-3);
    const int n = 2001;
    Mat line(n, 3);
    const Eigen::RowVector3d dir = Eigen::RowVector3d(1, 2, -1).normalized();
    for (int i = 0; i < n; ++i)
    {
      line.row(i) = rest.row(4) + (i - (n - 1) / 2) * 1e-4 * dir;
    }
    filter->SetInputData(0, Cloud(line));
    filter->Update();
    const Mat mapped = Output(filter);
    ASSERT_EQ(mapped.rows(), line.rows());
    const double step =
      (mapped.bottomRows(n - 1) - mapped.topRows(n - 1)).rowwise().norm().maxCoeff();
    EXPECT_LT(step, 5 * 1e-4);
    EXPECT_GT(step, 0.2 * 1e-4);

    // Heavy smoothing tends to the least-squares affine fit of the targets.
    const Mat query = RandomMatrix(100, 123, -1, 1);
    filter->SetInputData(0, Cloud(query));
    filter->SetSmoothing(1e8);
    filter->Update();
    EXPECT_LT(RelativeError(Output(filter), LeastSquaresAffine(rest, target, query)), 1e-6);
    // ... and no smoothing is far from it (the comparison discriminates).
    filter->SetSmoothing(0);
    filter->Update();
    EXPECT_GT(RelativeError(Output(filter), LeastSquaresAffine(rest, target, query)), 1e-3);
  }
}

//==============================================================================
// 7. A large threaded run equals the core interpolant called directly.

TEST(RBFDeformationFilter, LargeThreadedRunMatchesTheCoreInterpolant)
{
  vtkNew<vtkRBFDeformation> filter;
  const std::string backend = vtkSMPTools::GetBackend();
  const Mat rest = RandomMatrix(500, 131, -1, 1);
  const Mat target = rest + 0.1 * RandomMatrix(500, 132, -1, 1);
  const int n = 100000;
  const Mat query = RandomMatrix(n, 133, -1.2, 1.2);
  filter->SetInputData(0, Cloud(query));
  filter->SetInputData(1, Cloud(rest));
  filter->SetInputData(2, Cloud(target));
  filter->Update();
  EXPECT_EQ(vtkSMPTools::GetBackend(), backend) << "the filter must leave the backend alone";
  const Mat got = Output(filter);
  ASSERT_EQ(got.rows(), n);

  // The core, called as the filter calls it: in the centres' frame (bounding box centred,
  // diagonal 1), displacements divided by the diagonal, mapped back.
  deform::RBFInterpolant core;
  deform::RBFOptions p;
  p.Kernel = deform::RBFKernel::Triharmonic;
  Eigen::RowVector3d centre;
  double scale = 1.0;
  const Mat frame = deform::NormalizedVertices(rest, centre, scale, false);
  ASSERT_EQ(core.Fit(frame, p), "");
  ASSERT_EQ(core.Solve((target - rest) / scale), "");
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMajor in = (query.rowwise() - centre) / scale;
  RowMajor mapped(n, 3);
  core.MapPoints(static_cast<std::size_t>(n), in.data(), mapped.data(), nullptr);
  const Mat want = query + scale * (Mat(mapped) - Mat(in));
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-12);
  // The frame changes nothing but rounding: the core called in world units agrees to the
  // fit's conditioning (500 centres of r^3).
  deform::RBFInterpolant world;
  ASSERT_EQ(world.Fit(rest, p), "");
  ASSERT_EQ(world.Solve(target - rest), "");
  const RowMajor q = query;
  RowMajor direct(n, 3);
  world.MapPoints(static_cast<std::size_t>(n), q.data(), direct.data(), nullptr);
  EXPECT_LT((got - Mat(direct)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((got - query).rowwise().norm().maxCoeff(), 1e-2);
}

namespace
{
class ProgressValues : public vtkCommand
{
public:
  static ProgressValues* New() { return new ProgressValues; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    this->Values.push_back(*static_cast<double*>(data));
  }
  std::vector<double> Values;
};
} // namespace

TEST(RBFDeformationFilter, TheProgressBarMovesDuringTheBind)
{
  const Mat centres = RandomMatrix(400, 31, -1, 1);
  vtkNew<vtkRBFDeformation> filter;
  vtkNew<ProgressValues> progress;
  filter->AddObserver(vtkCommand::ProgressEvent, progress);
  filter->SetInputData(0, Cloud(RandomMatrix(2000, 32, -1, 1)));
  filter->SetInputData(1, Cloud(centres));
  filter->SetInputData(2, Cloud(centres.array() + 0.1));
  filter->Update();
  ASSERT_EQ(filter->GetBindCount(), 1);
  int duringBind = 0;
  for (double v : progress->Values)
  {
    duringBind += v > 0 && v < 0.5 ? 1 : 0;
  }
  EXPECT_GE(duringBind, 2) << "the fit reports its steps";
  ASSERT_FALSE(progress->Values.empty());
  EXPECT_DOUBLE_EQ(progress->Values.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(progress->Values.begin(), progress->Values.end()));

  // A re-deformation (no bind) still ends at 1.
  progress->Values.clear();
  filter->SetInputData(2, Cloud(centres.array() + 0.2));
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  ASSERT_FALSE(progress->Values.empty());
  EXPECT_DOUBLE_EQ(progress->Values.back(), 1.0);
}
