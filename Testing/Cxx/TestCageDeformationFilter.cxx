// vtkCageDeformation (mean value coordinates) against VTK's vtkDeformPointSet, and the
// invariants: identity, affine reproduction, bind caching, errors.
#include "DeformTestUtilities.h"
#include "vtkCageDeformation.h"

#include "vtkCellArray.h"
#include "vtkDeformPointSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkSphereSource.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <functional>
#include <random>

using deformtest::CubeCage;
using deformtest::MessageObserver;

namespace
{
// The cage with its points moved by `move`.
vtkSmartPointer<vtkPolyData> Moved(
  vtkPolyData* cage, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& move)
{
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(cage);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double p[3];
    moved->GetPoint(i, p);
    const Eigen::Vector3d q = move(Eigen::Vector3d(p[0], p[1], p[2]));
    moved->GetPoints()->SetPoint(i, q[0], q[1], q[2]);
  }
  return moved;
}

vtkSmartPointer<vtkPolyData> Sphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(0.8);
  sphere->SetCenter(0.05, -0.02, 0.1);
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(16);
  sphere->Update();
  return sphere->GetOutput();
}

vtkSmartPointer<vtkPolyData> RandomlyMoved(vtkPolyData* cage)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  return Moved(cage,
    [&](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)); });
}
// The cube cage twisted about z by t * 15 degrees per unit height, at time steps 0..4: an
// animated cage, as a reader of a cage time series would deliver it.
Eigen::Vector3d Twisted(const Eigen::Vector3d& p, double t)
{
  const double a = t * 15.0 * M_PI / 180.0 * p[2];
  return Eigen::Vector3d(
    std::cos(a) * p[0] - std::sin(a) * p[1], std::sin(a) * p[0] + std::cos(a) * p[1], p[2]);
}

class AnimatedCageSource : public vtkPolyDataAlgorithm
{
public:
  static AnimatedCageSource* New();
  vtkTypeMacro(AnimatedCageSource, vtkPolyDataAlgorithm);
  int Executions = 0;

protected:
  AnimatedCageSource() { this->SetNumberOfInputPorts(0); }
  int RequestInformation(
    vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    double steps[5] = { 0, 1, 2, 3, 4 };
    double range[2] = { 0, 4 };
    vtkInformation* info = out->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps, 5);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    ++this->Executions;
    vtkInformation* info = out->GetInformationObject(0);
    const double t = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      : 0.0;
    vtkPolyData::GetData(out)->ShallowCopy(
      Moved(CubeCage(), [t](const Eigen::Vector3d& p) { return Twisted(p, t); }));
    return 1;
  }
};
vtkStandardNewMacro(AnimatedCageSource);
} // namespace

TEST(CageDeformationFilter, ATimeSeriesOfCagesAnimatesTheMeshBindingOnce)
{
  auto sphere = Sphere();
  auto rest = CubeCage();
  vtkNew<AnimatedCageSource> animation;
  for (int type : { vtkCageDeformation::MEAN_VALUE, vtkCageDeformation::GREEN })
  {
    vtkNew<vtkCageDeformation> filter;
    filter->SetCoordinates(type);
    filter->SetInputData(0, sphere);
    filter->SetInputData(1, rest);
    filter->SetInputConnection(2, animation->GetOutputPort());
    filter->UpdateInformation();
    vtkInformation* outInfo = filter->GetOutputInformation(0);
    ASSERT_TRUE(outInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
    EXPECT_EQ(outInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 5);
    double previous = -1;
    const double times[] = { 0.0, 1.0, 2.0, 3.0, 4.0, 2.0 }; // played, then stepped back
    for (int step = 0; step < 6; ++step)
    {
      const double t = times[step];
      filter->UpdateTimeStep(t);
      auto* frame = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
      // Each frame equals a fresh deformation with that frame's cage.
      vtkNew<vtkCageDeformation> fresh;
      fresh->SetCoordinates(type);
      fresh->SetInputData(0, sphere);
      fresh->SetInputData(1, rest);
      fresh->SetInputData(2, Moved(rest, [t](const Eigen::Vector3d& p) { return Twisted(p, t); }));
      fresh->Update();
      EXPECT_LT(deformtest::MaxPointDistance(
                  frame, vtkPointSet::SafeDownCast(fresh->GetOutputDataObject(0))),
        1e-12)
        << "time " << t;
      const double moved = deformtest::MaxPointDistance(frame, sphere);
      if (step > 0 && step < 5)
      {
        EXPECT_GT(moved, previous) << "the twist grows with time";
      }
      previous = moved;
    }
    EXPECT_EQ(filter->GetBindCount(), 1) << "playing the animation must only re-evaluate";
  }
}

TEST(CageDeformationFilter, MatchesVTKsDeformPointSet)
{
  auto sphere = Sphere();
  auto rest = CubeCage();
  auto deformed = RandomlyMoved(rest);

  vtkNew<vtkCageDeformation> ours;
  ours->SetInputData(0, sphere);
  ours->SetInputData(1, rest);
  ours->SetInputData(2, deformed);
  ours->Update();

  // vtkDeformPointSet binds to the control mesh of its first run, then follows its points.
  auto control = vtkSmartPointer<vtkPolyData>::New();
  control->DeepCopy(rest);
  vtkNew<vtkDeformPointSet> vtk;
  vtk->SetInputData(sphere);
  vtk->SetControlMeshData(control);
  vtk->Update();
  control->GetPoints()->DeepCopy(deformed->GetPoints());
  control->Modified();
  vtk->Update();

  auto* a = vtkPointSet::SafeDownCast(ours->GetOutputDataObject(0));
  auto* b = vtkPointSet::SafeDownCast(vtk->GetOutput());
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  EXPECT_LT(deformtest::MaxPointDistance(a, b), 1e-6) << "(float input points)";
  EXPECT_GT(deformtest::MaxPointDistance(a, sphere), 0.05) << "the points really moved";
  EXPECT_TRUE(ours->GetCoordinatesCached());
}

TEST(CageDeformationFilter, IdentityAndAffineReproduction)
{
  auto sphere = Sphere();
  auto rest = CubeCage();
  vtkNew<vtkCageDeformation> filter;
  filter->SetInputData(0, sphere);
  filter->SetInputData(1, rest);
  filter->SetInputData(2, Moved(rest, [](const Eigen::Vector3d& p) { return p; }));
  filter->Update();
  EXPECT_LT(
    deformtest::MaxPointDistance(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0)), sphere),
    1e-6);

  Eigen::Matrix3d A;
  A << 1.2, 0.1, -0.2, 0.05, 0.9, 0.3, -0.1, 0.2, 1.1;
  const Eigen::Vector3d t(0.3, -0.4, 0.5);
  filter->SetInputData(
    2, Moved(rest, [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return A * p + t; }));
  filter->Update();
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetNumberOfPoints());
  double worst = 0;
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    double x[3];
    double y[3];
    sphere->GetPoint(i, x);
    out->GetPoint(i, y);
    const Eigen::Vector3d expected = A * Eigen::Vector3d(x[0], x[1], x[2]) + t;
    worst = std::max(worst, (expected - Eigen::Vector3d(y[0], y[1], y[2])).norm());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(filter->GetBindCount(), 1) << "moving the deformed cage does not bind again";
}

TEST(CageDeformationFilter, OverTheMemoryBudgetGivesTheSameResultWithAWarning)
{
  auto sphere = Sphere();
  auto rest = CubeCage();
  auto deformed = RandomlyMoved(rest);
  vtkNew<vtkCageDeformation> cached;
  cached->SetInputData(0, sphere);
  cached->SetInputData(1, rest);
  cached->SetInputData(2, deformed);
  cached->Update();
  vtkNew<vtkCageDeformation> uncached;
  vtkNew<MessageObserver> messages;
  messages->Watch(uncached);
  uncached->SetMemoryBudget(0);
  uncached->SetInputData(0, sphere);
  uncached->SetInputData(1, rest);
  uncached->SetInputData(2, deformed);
  uncached->Update();
  EXPECT_FALSE(uncached->GetCoordinatesCached());
  ASSERT_EQ(messages->Warnings.size(), 1u);
  EXPECT_NE(messages->Warnings[0].find("memory budget"), std::string::npos);
  // The uncached path evaluates in double; the stored coordinates are float, whose error is
  // relative to the cage's displacement (x' = x + sum_j w_j (p'_j - p_j)), and double when
  // asked for.
  double displacement = 0.0;
  for (vtkIdType j = 0; j < rest->GetNumberOfPoints(); ++j)
  {
    double a[3], b[3];
    rest->GetPoint(j, a);
    deformed->GetPoint(j, b);
    displacement = std::max(displacement, std::sqrt(vtkMath::Distance2BetweenPoints(a, b)));
  }
  const double floatError =
    deformtest::MaxPointDistance(vtkPointSet::SafeDownCast(cached->GetOutputDataObject(0)),
      vtkPointSet::SafeDownCast(uncached->GetOutputDataObject(0)));
  // Measured 1.3e-7 to 1.7e-7 of the cage's motion (the README's "about 1e-7").
  EXPECT_LT(floatError, 3e-7 * displacement);
  EXPECT_GT(floatError, 0.0); // float storage is really in use
  cached->DoublePrecisionCoordinatesOn();
  cached->Update();
  EXPECT_LT(deformtest::MaxPointDistance(vtkPointSet::SafeDownCast(cached->GetOutputDataObject(0)),
              vtkPointSet::SafeDownCast(uncached->GetOutputDataObject(0))),
    1e-12 * displacement);
}

TEST(CageDeformationFilter, OpenOrMismatchedCagesAreErrors)
{
  auto sphere = Sphere();
  auto rest = CubeCage();
  // An open cage: drop the last triangle.
  auto open = vtkSmartPointer<vtkPolyData>::New();
  open->DeepCopy(rest);
  vtkNew<vtkCellArray> fewer;
  vtkIdType npts;
  const vtkIdType* ids;
  vtkIdType kept = 0;
  for (rest->GetPolys()->InitTraversal(); rest->GetPolys()->GetNextCell(npts, ids);)
  {
    if (++kept < rest->GetNumberOfPolys())
    {
      fewer->InsertNextCell(npts, ids);
    }
  }
  open->SetPolys(fewer);
  {
    vtkNew<vtkCageDeformation> filter;
    vtkNew<MessageObserver> messages;
    messages->Watch(filter);
    filter->SetInputData(0, sphere);
    filter->SetInputData(1, open);
    filter->SetInputData(2, open);
    filter->Update();
    ASSERT_EQ(messages->Errors.size(), 1u);
    EXPECT_NE(messages->Errors[0].find("3 boundary edges"), std::string::npos)
      << messages->Errors[0];
    EXPECT_EQ(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
  }
  // Same counts, other connectivity: two triangles' vertex orders swapped.
  auto other = vtkSmartPointer<vtkPolyData>::New();
  other->DeepCopy(rest);
  vtkNew<vtkCellArray> shuffled;
  for (rest->GetPolys()->InitTraversal(); rest->GetPolys()->GetNextCell(npts, ids);)
  {
    const vtkIdType flipped[3] = { ids[0], ids[2], ids[1] };
    shuffled->InsertNextCell(3, flipped);
  }
  other->SetPolys(shuffled);
  {
    vtkNew<vtkCageDeformation> filter;
    vtkNew<MessageObserver> messages;
    messages->Watch(filter);
    filter->SetInputData(0, sphere);
    filter->SetInputData(1, rest);
    filter->SetInputData(2, other);
    filter->Update();
    ASSERT_EQ(messages->Errors.size(), 1u);
    EXPECT_NE(messages->Errors[0].find("other polygons"), std::string::npos) << messages->Errors[0];
  }
}
