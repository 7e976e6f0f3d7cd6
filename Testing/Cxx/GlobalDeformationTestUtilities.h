// Helpers shared by the Twist Bend Taper tests (TestGlobalDeformationFilter) and the base
// class tests that run through it (TestDeformationFilter): the filter's parameters kept in
// one place for the filter and the core map, the core map as the reference for the output
// points, a sphere, connectivity comparison, reference surface normals, and the "one error,
// empty output" check. Expected values stay independent of the filter.
#ifndef GlobalDeformationTestUtilities_h
#define GlobalDeformationTestUtilities_h

#include "DeformTestUtilities.h"
#include "GlobalDeformation.h"
#include "vtkGlobalDeformation.h"

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

namespace globaltest
{
inline constexpr double Pi = 3.14159265358979323846;

// The filter's parameters, kept in one place so that the filter and the core map are both
// configured from the same numbers (never from each other).
struct Params
{
  std::string Name;
  int Mode = vtkGlobalDeformation::TWIST;
  double Origin[3] = { 0, 0, 0 };
  double Axis[3] = { 0, 0, 1 };
  double BendDirection[3] = { 1, 0, 0 };
  double Rate = 0;
  bool Limit = false;
  double Range[2] = { -1, 1 };
};

inline Params MakeParams(const std::string& name, int mode, std::initializer_list<double> origin,
  std::initializer_list<double> axis, double rate)
{
  Params p;
  p.Name = name;
  p.Mode = mode;
  std::copy(origin.begin(), origin.end(), p.Origin);
  std::copy(axis.begin(), axis.end(), p.Axis);
  p.Rate = rate;
  return p;
}

inline deform::GlobalDeformationOptions ToCore(const Params& p)
{
  deform::GlobalDeformationOptions c;
  c.Mode = static_cast<deform::GlobalDeformationMode>(p.Mode);
  c.Origin = Eigen::Vector3d(p.Origin[0], p.Origin[1], p.Origin[2]);
  c.Axis = Eigen::Vector3d(p.Axis[0], p.Axis[1], p.Axis[2]);
  c.BendDirection = Eigen::Vector3d(p.BendDirection[0], p.BendDirection[1], p.BendDirection[2]);
  c.Rate = p.Rate;
  if (p.Limit)
  {
    c.RangeMin = p.Range[0];
    c.RangeMax = p.Range[1];
  }
  return c;
}

inline void Configure(vtkGlobalDeformation* filter, const Params& p)
{
  filter->SetMode(p.Mode);
  filter->SetOrigin(p.Origin);
  filter->SetAxis(p.Axis);
  filter->SetBendDirection(p.BendDirection);
  filter->SetRate(p.Rate);
  filter->SetLimitRange(p.Limit);
  filter->SetRange(p.Range);
}

// Non-trivial parameter sets: skew, unnormalised axes, non-zero origins, every mode, and
// limited ranges (the test inputs span about [-1.1, 1.1] along each axis, so the limits cut
// through them).
inline std::vector<Params> ParameterSets()
{
  std::vector<Params> sets;
  sets.push_back(
    MakeParams("TwistSkew", vtkGlobalDeformation::TWIST, { 0.2, -0.1, 0.3 }, { 1, 2, 3 }, 75));
  {
    Params p = MakeParams(
      "TwistSkewLimited", vtkGlobalDeformation::TWIST, { -0.1, 0.05, 0.2 }, { 0, 1, 1 }, -120);
    p.Limit = true;
    p.Range[0] = -0.25;
    p.Range[1] = 0.5;
    sets.push_back(p);
  }
  {
    Params p =
      MakeParams("BendSkew", vtkGlobalDeformation::BEND, { 0.1, 0.2, -0.2 }, { 0.3, -1, 0.4 }, 50);
    p.BendDirection[0] = 1; // not orthogonal to the axis: the filter must orthogonalise it
    p.BendDirection[1] = 0.5;
    p.BendDirection[2] = 0.2;
    sets.push_back(p);
  }
  {
    Params p = MakeParams(
      "BendSkewLimited", vtkGlobalDeformation::BEND, { -0.15, 0.1, 0.05 }, { 1, 0.2, -0.5 }, -35);
    p.BendDirection[0] = 0.1;
    p.BendDirection[1] = 1;
    p.BendDirection[2] = 0.3;
    p.Limit = true;
    p.Range[0] = -0.4;
    p.Range[1] = 0.35;
    sets.push_back(p);
  }
  sets.push_back(
    MakeParams("TaperSkew", vtkGlobalDeformation::TAPER, { -0.3, 0.1, 0.2 }, { -2, 1, 1 }, 0.4));
  {
    Params p = MakeParams(
      "TaperSkewLimited", vtkGlobalDeformation::TAPER, { 0.05, -0.05, 0.1 }, { 0.5, 0.5, -1 }, 0.7);
    p.Limit = true;
    p.Range[0] = -0.3;
    p.Range[1] = 0.45;
    sets.push_back(p);
  }
  return sets;
}

inline Eigen::Vector3d Point(vtkDataSet* ds, vtkIdType i)
{
  double x[3];
  ds->GetPoint(i, x);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

inline Eigen::Vector3d Tuple3(vtkDataArray* a, vtkIdType i)
{
  double v[3];
  a->GetTuple(i, v);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

inline double AngleDegrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / Pi;
}

// Output points equal the core map of the input points, and the map really moves them.
inline ::testing::AssertionResult PointsMatchCoreMap(
  vtkDataSet* input, vtkDataObject* outputObject, const Params& p, double tolerance)
{
  auto* output = vtkPointSet::SafeDownCast(outputObject);
  if (!output)
  {
    return ::testing::AssertionFailure() << "output is not a vtkPointSet";
  }
  if (output->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    return ::testing::AssertionFailure() << "output has " << output->GetNumberOfPoints()
                                         << " points, input " << input->GetNumberOfPoints();
  }
  deform::GlobalDeformation map(ToCore(p));
  double worst = 0;
  double moved = 0;
  vtkIdType at = -1;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d x = Point(input, i);
    const Eigen::Vector3d expected = map.Map(x);
    const Eigen::Vector3d got = Point(output, i);
    const double err = (got - expected).cwiseAbs().maxCoeff();
    if (!(err <= worst))
    {
      worst = err;
      at = i;
    }
    moved = std::max(moved, (got - x).norm());
  }
  if (!(worst <= tolerance))
  {
    return ::testing::AssertionFailure()
      << p.Name << ": point " << at << " is off by " << worst << " (tolerance " << tolerance << ")";
  }
  if (input->GetNumberOfPoints() > 0 && !(moved > 1e-2))
  {
    return ::testing::AssertionFailure()
      << p.Name << ": no point moved more than 1e-2 (max " << moved
      << "); the test parameters do not exercise the map";
  }
  return ::testing::AssertionSuccess();
}

// Runs a fresh filter with parameters p on `input` and returns its output.
inline vtkSmartPointer<vtkDataObject> Deform(
  vtkDataObject* input, const Params& p, deformtest::MessageObserver* messages = nullptr)
{
  vtkNew<vtkGlobalDeformation> filter;
  if (messages)
  {
    messages->Watch(filter);
  }
  Configure(filter, p);
  filter->SetInputData(input);
  filter->Update();
  return filter->GetOutputDataObject(0);
}

inline vtkSmartPointer<vtkPolyData> MakeSphere(int resolution,
  int precision = vtkAlgorithm::SINGLE_PRECISION, double radius = 0.9,
  std::initializer_list<double> centre = { 0.1, -0.2, 0.15 })
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(resolution);
  sphere->SetRadius(radius);
  sphere->SetCenter(centre.begin()[0], centre.begin()[1], centre.begin()[2]);
  sphere->SetOutputPointsPrecision(precision);
  sphere->Update();
  return sphere->GetOutput();
}

// Same connectivity (offsets and ids) in two cell arrays.
inline ::testing::AssertionResult SameCells(vtkCellArray* a, vtkCellArray* b)
{
  if (!a || !b)
  {
    return ::testing::AssertionFailure() << "missing cell array";
  }
  if (a->GetNumberOfCells() != b->GetNumberOfCells() ||
    a->GetNumberOfConnectivityIds() != b->GetNumberOfConnectivityIds())
  {
    return ::testing::AssertionFailure()
      << a->GetNumberOfCells() << " vs " << b->GetNumberOfCells() << " cells";
  }
  vtkNew<vtkIdList> ia;
  vtkNew<vtkIdList> ib;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    a->GetCellAtId(c, ia);
    b->GetCellAtId(c, ib);
    if (ia->GetNumberOfIds() != ib->GetNumberOfIds())
    {
      return ::testing::AssertionFailure() << "cell " << c << " has a different size";
    }
    for (vtkIdType k = 0; k < ia->GetNumberOfIds(); ++k)
    {
      if (ia->GetId(k) != ib->GetId(k))
      {
        return ::testing::AssertionFailure() << "cell " << c << " differs at " << k;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// Point count of the filter's output; -1 when the output is not a vtkDataSet.
inline vtkIdType NumberOfOutputPoints(vtkAlgorithm* filter)
{
  auto* ds = vtkDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  return ds ? ds->GetNumberOfPoints() : -1;
}

// Reference normals of `surface` by vtkPolyDataNormals (no splitting, no reorientation).
inline vtkSmartPointer<vtkPolyData> SurfaceNormals(vtkPolyData* surface, bool cellNormals)
{
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(surface);
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->AutoOrientNormalsOff();
  normals->FlipNormalsOff();
  normals->ComputePointNormalsOn();
  normals->SetComputeCellNormals(cellNormals);
  normals->Update();
  return normals->GetOutput();
}

// Runs a good configuration first (on `cleanInput` when given), then `p` on `input`:
// exactly one error, naming the filter and containing `substring`, and an empty output.
inline void ExpectOneErrorAndEmptyOutput(vtkDataObject* input, const Params& p,
  const std::string& substring, vtkDataObject* cleanInput = nullptr)
{
  vtkNew<vtkGlobalDeformation> filter;
  vtkNew<deformtest::MessageObserver> messages;
  messages->Watch(filter);
  // A good run first, so that an emptied output is not just a never-filled one.
  filter->SetInputData(cleanInput ? cleanInput : input);
  Params good = MakeParams("good", vtkGlobalDeformation::TWIST, { 0, 0, 0 }, { 0, 0, 1 }, 30);
  Configure(filter, good);
  filter->Update();
  ASSERT_TRUE(messages->Errors.empty()) << messages->Errors[0];
  ASSERT_GT(NumberOfOutputPoints(filter), 0);

  filter->SetInputData(input);
  messages->Clear();
  Configure(filter, p);
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u) << p.Name;
  EXPECT_NE(messages->Errors[0].find(substring), std::string::npos)
    << p.Name << ": " << messages->Errors[0];
  EXPECT_NE(messages->Errors[0].find("vtkGlobalDeformation"), std::string::npos)
    << messages->Errors[0];
  auto* out = vtkDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->GetNumberOfPoints(), 0) << p.Name;
  EXPECT_EQ(out->GetNumberOfCells(), 0) << p.Name;
}
} // namespace globaltest

#endif
