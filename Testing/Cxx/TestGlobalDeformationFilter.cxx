// vtkGlobalDeformation: the VTK adapter of deform::GlobalDeformation (Twist Bend Taper).
//
// Every expected value here comes from somewhere other than the filter: the VTK-free core
// map (deform::GlobalDeformation::Map), closed-form Jacobian determinants computed from the
// parameters, or independent VTK classes (vtkPolyDataNormals). These are the tests of the
// filter's own map and parameters; the base class vtkDeformationFilter's behaviour (dataset
// types, arrays carried, non-finite input, progress, abort, threads), which is tested
// through this filter, is in TestDeformationFilter.cxx.
#include "DeformTestUtilities.h"
#include "GlobalDeformation.h"
#include "GlobalDeformationTestUtilities.h"
#include "vtkGlobalDeformation.h"

#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using deformtest::MessageObserver;
using namespace globaltest;

TEST(GlobalDeformationFilter, TwistMatchesTheCoreMap)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->Update();
  vtkNew<vtkGlobalDeformation> filter;
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetRate(90);
  filter->Update();
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetOutput()->GetNumberOfPoints());

  deform::GlobalDeformationOptions p;
  p.Rate = 90;
  deform::GlobalDeformation map(p);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    double y[3];
    sphere->GetOutput()->GetPoint(i, x);
    out->GetPoint(i, y);
    const Eigen::Vector3d expected = map.Map(Eigen::Vector3d(x[0], x[1], x[2]));
    EXPECT_NEAR(y[0], expected[0], 1e-6);
    EXPECT_NEAR(y[1], expected[1], 1e-6);
    EXPECT_NEAR(y[2], expected[2], 1e-6);
  }
}

//==============================================================================
// 1. The map on a surface, for every parameter set.

TEST(GlobalDeformationFilter, SpherePolyDataMatchesTheCoreMapForEveryParameterSet)
{
  auto sphere = MakeSphere(16);
  for (const auto& p : ParameterSets())
  {
    auto out = Deform(sphere, p);
    ASSERT_TRUE(vtkPolyData::SafeDownCast(out)) << p.Name;
    EXPECT_TRUE(PointsMatchCoreMap(sphere, out, p, 1e-6));
    EXPECT_TRUE(SameCells(sphere->GetPolys(), vtkPolyData::SafeDownCast(out)->GetPolys()))
      << p.Name;
  }
}

//==============================================================================
// 2. JacobianDeterminant and inverted points.

namespace
{
// det J from the parameters alone (Barr: twist 1, taper s^2, bend 1 - k u in the range).
double AnalyticDeterminant(const Params& p, const Eigen::Vector3d& x)
{
  const Eigen::Vector3d a = Eigen::Vector3d(p.Axis[0], p.Axis[1], p.Axis[2]).normalized();
  const Eigen::Vector3d d = x - Eigen::Vector3d(p.Origin[0], p.Origin[1], p.Origin[2]);
  const double t = d.dot(a);
  const double lo = p.Limit ? p.Range[0] : -std::numeric_limits<double>::infinity();
  const double hi = p.Limit ? p.Range[1] : std::numeric_limits<double>::infinity();
  const double tc = std::min(std::max(t, lo), hi);
  switch (p.Mode)
  {
    case vtkGlobalDeformation::TAPER:
    {
      const double s = 1 + p.Rate * tc;
      return s * s;
    }
    case vtkGlobalDeformation::BEND:
    {
      if (t < lo || t > hi)
      {
        return 1.0;
      }
      const Eigen::Vector3d bd(p.BendDirection[0], p.BendDirection[1], p.BendDirection[2]);
      const Eigen::Vector3d b = (bd - bd.dot(a) * a).normalized();
      return 1 - p.Rate * Pi / 180 * d.dot(b);
    }
    default:
      return 1.0;
  }
}
} // namespace

TEST(GlobalDeformationFilter, JacobianDeterminantMatchesBarrsFormulas)
{
  auto sphere = MakeSphere(20, vtkAlgorithm::DOUBLE_PRECISION);
  for (const auto& p : ParameterSets())
  {
    vtkNew<vtkGlobalDeformation> filter;
    vtkNew<MessageObserver> messages;
    messages->Watch(filter);
    Configure(filter, p);
    filter->ComputeJacobianDeterminantOn();
    filter->SetInputData(sphere);
    filter->Update();
    auto* out = filter->GetOutput();
    vtkDataArray* det = out->GetPointData()->GetArray("JacobianDeterminant");
    ASSERT_NE(det, nullptr) << p.Name;
    ASSERT_EQ(det->GetNumberOfComponents(), 1);
    ASSERT_EQ(det->GetNumberOfTuples(), sphere->GetNumberOfPoints());
    double worst = 0;
    double spread = 0;
    vtkIdType inverted = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      const double expected = AnalyticDeterminant(p, Point(sphere, i));
      worst = std::max(worst, std::abs(det->GetTuple1(i) - expected));
      spread = std::max(spread, std::abs(expected - 1));
      inverted += expected <= 0 ? 1 : 0;
    }
    EXPECT_LT(worst, 1e-12) << p.Name;
    if (p.Mode != vtkGlobalDeformation::TWIST)
    {
      EXPECT_GT(spread, 0.1) << p.Name << ": the test does not exercise det J != 1";
    }
    EXPECT_EQ(inverted, 0) << p.Name << ": these parameter sets are meant not to invert";
    EXPECT_EQ(filter->GetNumberOfInvertedPoints(), 0) << p.Name;
    EXPECT_TRUE(messages->Warnings.empty()) << p.Name << ": " << messages->Warnings[0];
  }
}

TEST(GlobalDeformationFilter, BendPastTheCentreOfCurvatureCountsInvertedPointsAndWarnsOnce)
{
  // Unit sphere at the origin, bending toward +x with k = 90 deg/unit = pi/2: the centre of
  // curvature is at x = 1/k = 0.64, inside the sphere, so points with 1 - k x <= 0 invert.
  auto sphere = MakeSphere(30, vtkAlgorithm::DOUBLE_PRECISION, 1.0, { 0, 0, 0 });
  Params p = MakeParams("BendInverting", vtkGlobalDeformation::BEND, { 0, 0, 0 }, { 0, 0, 1 }, 90);
  vtkIdType expected = 0;
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    expected += AnalyticDeterminant(p, Point(sphere, i)) <= 0 ? 1 : 0;
  }
  ASSERT_GT(expected, 0);
  ASSERT_LT(expected, sphere->GetNumberOfPoints());

  vtkNew<vtkGlobalDeformation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  Configure(filter, p);
  filter->ComputeJacobianDeterminantOn();
  filter->SetInputData(sphere);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfInvertedPoints(), expected);
  EXPECT_TRUE(messages->Errors.empty());
  ASSERT_EQ(messages->Warnings.size(), 1u);
  EXPECT_NE(messages->Warnings[0].find("inverted"), std::string::npos) << messages->Warnings[0];
  EXPECT_NE(messages->Warnings[0].find(std::to_string(expected)), std::string::npos)
    << messages->Warnings[0];
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), sphere->GetNumberOfPoints())
    << "inversion is a warning, not an error";

  // Normals follow the deformed faces' winding, inverted points included (cofactor rule).
  auto* out = vtkPolyData::SafeDownCast(filter->GetOutput());
  auto reference = SurfaceNormals(out, false);
  vtkDataArray* normals = out->GetPointData()->GetNormals();
  vtkDataArray* surfaceNormals = reference->GetPointData()->GetNormals();
  ASSERT_NE(normals, nullptr);
  vtkIdType checkedInverted = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const double det = AnalyticDeterminant(p, Point(sphere, i));
    if (std::abs(det) < 0.3)
    {
      continue; // near the fold, faces are too distorted for a surface-normal reference
    }
    EXPECT_LT(AngleDegrees(Tuple3(normals, i), Tuple3(surfaceNormals, i)), 30.0)
      << "point " << i << " det " << det;
    checkedInverted += det < 0 ? 1 : 0;
  }
  EXPECT_GT(checkedInverted, 0);

  // A milder bend of the same sphere inverts nothing and says nothing; the count is reset.
  messages->Clear();
  filter->SetRate(30);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfInvertedPoints(), 0);
  EXPECT_TRUE(messages->Warnings.empty());
}

//==============================================================================
// 3. Parameter errors: one message, empty output.

TEST(GlobalDeformationFilter, ZeroAxisIsAnError)
{
  Params p = MakeParams("ZeroAxis", vtkGlobalDeformation::TWIST, { 0, 0, 0 }, { 0, 0, 0 }, 45);
  ExpectOneErrorAndEmptyOutput(MakeSphere(8), p, "Axis has zero length");
}

TEST(GlobalDeformationFilter, NaNOriginIsAnError)
{
  Params p =
    MakeParams("NaNOrigin", vtkGlobalDeformation::TAPER, { 0, std::nan(""), 0 }, { 0, 0, 1 }, 0.5);
  ExpectOneErrorAndEmptyOutput(MakeSphere(8), p, "Origin has a NaN");
}

TEST(GlobalDeformationFilter, NaNRateIsAnError)
{
  Params p =
    MakeParams("NaNRate", vtkGlobalDeformation::BEND, { 0, 0, 0 }, { 0, 0, 1 }, std::nan(""));
  ExpectOneErrorAndEmptyOutput(MakeSphere(8), p, "Rate is NaN");
}

TEST(GlobalDeformationFilter, ReversedRangeIsAnErrorOnlyWhenTheRangeIsLimited)
{
  Params p = MakeParams("ReversedRange", vtkGlobalDeformation::TWIST, { 0, 0, 0 }, { 0, 0, 1 }, 45);
  p.Limit = true;
  p.Range[0] = 0.5;
  p.Range[1] = -0.5;
  ExpectOneErrorAndEmptyOutput(MakeSphere(8), p, "RangeMin is greater than RangeMax");

  // The same Range with LimitRange off is ignored: a plain twist, no error.
  p.Limit = false;
  vtkNew<MessageObserver> messages;
  auto sphere = MakeSphere(8);
  auto out = Deform(sphere, p, messages);
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_TRUE(PointsMatchCoreMap(sphere, out, p, 1e-6));
}

TEST(GlobalDeformationFilter, BendDirectionParallelToAxisIsAnError)
{
  Params p = MakeParams("BendParallel", vtkGlobalDeformation::BEND, { 0.1, 0, 0 }, { 1, 2, 2 }, 30);
  p.BendDirection[0] = -0.5; // -0.5 * Axis
  p.BendDirection[1] = -1;
  p.BendDirection[2] = -1;
  ExpectOneErrorAndEmptyOutput(MakeSphere(8), p, "parallel to Axis");
}

//==============================================================================
// 4. Rate 0 is the identity, bit for bit.

TEST(GlobalDeformationFilter, ZeroRateGivesTheInputPointsExactlyInEveryMode)
{
  for (int precision : { vtkAlgorithm::SINGLE_PRECISION, vtkAlgorithm::DOUBLE_PRECISION })
  {
    auto sphere = MakeSphere(16, precision);
    for (auto p : ParameterSets())
    {
      p.Rate = 0;
      vtkSmartPointer<vtkDataObject> outObject = Deform(sphere, p);
      auto* out = vtkPolyData::SafeDownCast(outObject);
      ASSERT_TRUE(out);
      ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetNumberOfPoints());
      EXPECT_EQ(out->GetPoints()->GetDataType(), sphere->GetPoints()->GetDataType());
      vtkIdType different = 0;
      for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
      {
        different += Point(out, i) == Point(sphere, i) ? 0 : 1;
      }
      EXPECT_EQ(different, 0) << p.Name << " precision " << precision;
    }
  }
}
