// vtkDeformationFilter's control-object machinery, through vtkTestControlTranslation:
// ports and mismatch errors, bind caching, temporal controls.
#include "DeformTestUtilities.h"
#include "vtkTestControlTranslation.h"

#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkSphereSource.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"

#include <gtest/gtest.h>

#include <cmath>

using deformtest::MessageObserver;

namespace
{
vtkSmartPointer<vtkPolyData> MakeControl(double x0, int n = 4)
{
  vtkNew<vtkPoints> points;
  for (int i = 0; i < n; ++i)
  {
    points->InsertNextPoint(x0 + i, 0.5 * i, 0);
  }
  auto control = vtkSmartPointer<vtkPolyData>::New();
  control->SetPoints(points);
  return control;
}

vtkSmartPointer<vtkPolyData> MakeSphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(12);
  sphere->SetPhiResolution(8);
  sphere->Update();
  return sphere->GetOutput();
}

// A temporal control: time steps 0..3, the rest control moved by (t, 2t, 0).
class TemporalControlSource : public vtkPolyDataAlgorithm
{
public:
  static TemporalControlSource* New();
  vtkTypeMacro(TemporalControlSource, vtkPolyDataAlgorithm);
  int Executions = 0;

protected:
  TemporalControlSource() { this->SetNumberOfInputPorts(0); }
  int RequestInformation(
    vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    double steps[4] = { 0, 1, 2, 3 };
    double range[2] = { 0, 3 };
    vtkInformation* info = out->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps, 4);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    ++this->Executions;
    vtkInformation* info = out->GetInformationObject(0);
    double t = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      : 0.0;
    vtkPolyData* output = vtkPolyData::GetData(out);
    auto control = MakeControl(0);
    vtkNew<vtkPoints> moved;
    for (vtkIdType i = 0; i < control->GetNumberOfPoints(); ++i)
    {
      double x[3];
      control->GetPoint(i, x);
      moved->InsertNextPoint(x[0] + t, x[1] + 2 * t, x[2]);
    }
    output->SetPoints(moved);
    return 1;
  }
};
vtkStandardNewMacro(TemporalControlSource);
} // namespace

TEST(DeformationFilterControl, HasThreePortsAndTheDeformedOneIsOptional)
{
  vtkNew<vtkTestControlTranslation> filter;
  EXPECT_EQ(filter->GetNumberOfInputPorts(), 3);
  EXPECT_EQ(filter->GetNumberOfControlPorts(), 2);
  EXPECT_EQ(filter->GetInputPortInformation(2)->Get(vtkAlgorithm::INPUT_IS_OPTIONAL()), 1);
  EXPECT_FALSE(filter->GetInputPortInformation(1)->Has(vtkAlgorithm::INPUT_IS_OPTIONAL()) &&
    filter->GetInputPortInformation(1)->Get(vtkAlgorithm::INPUT_IS_OPTIONAL()) == 1);
}

TEST(DeformationFilterControl, TranslatesByTheFirstControlPointsDisplacement)
{
  auto sphere = MakeSphere();
  vtkNew<vtkTestControlTranslation> filter;
  filter->SetInputData(0, sphere);
  filter->SetInputData(1, MakeControl(0));
  filter->SetInputData(2, MakeControl(2));
  filter->Update();
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetNumberOfPoints());
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    double y[3];
    sphere->GetPoint(i, x);
    out->GetPoint(i, y);
    EXPECT_NEAR(y[0], x[0] + 2, 1e-6);
    EXPECT_NEAR(y[1], x[1], 1e-6);
    EXPECT_NEAR(y[2], x[2], 1e-6);
  }
}

TEST(DeformationFilterControl, WithoutTheDeformedControlTheResultIsTheIdentity)
{
  auto sphere = MakeSphere();
  vtkNew<vtkTestControlTranslation> filter;
  filter->SetInputData(0, sphere);
  filter->SetInputData(1, MakeControl(0));
  filter->Update();
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetNumberOfPoints());
  EXPECT_EQ(deformtest::MaxPointDistance(out, sphere), 0.0);
  EXPECT_EQ(filter->GetBindCount(), 0) << "the identity needs no bind";
}

TEST(DeformationFilterControl, MismatchedControlsGiveOneClearError)
{
  auto sphere = MakeSphere();
  vtkNew<vtkTestControlTranslation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->SetInputData(0, sphere);
  filter->SetInputData(1, MakeControl(0, 4));
  filter->SetInputData(2, MakeControl(0, 5));
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(messages->Errors[0].find("5 points"), std::string::npos) << messages->Errors[0];
  EXPECT_NE(messages->Errors[0].find("4 points"), std::string::npos) << messages->Errors[0];
  EXPECT_EQ(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
}

TEST(DeformationFilterControl, EmptyRestControlIsAnError)
{
  vtkNew<vtkTestControlTranslation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->SetInputData(0, MakeSphere());
  filter->SetInputData(1, vtkNew<vtkPolyData>());
  filter->SetInputData(2, vtkNew<vtkPolyData>());
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(
    messages->Errors[0].find("rest control object (port 1) is missing or empty"), std::string::npos)
    << messages->Errors[0];
  EXPECT_EQ(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
}

TEST(DeformationFilterControl, NonFiniteControlIsAnError)
{
  vtkNew<vtkTestControlTranslation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  auto deformed = MakeControl(0);
  deformed->GetPoints()->SetPoint(2, std::nan(""), 0, 0);
  filter->SetInputData(0, MakeSphere());
  filter->SetInputData(1, MakeControl(0));
  filter->SetInputData(2, deformed);
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(messages->Errors[0].find("non-finite"), std::string::npos) << messages->Errors[0];
}

TEST(DeformationFilterControl, BindsOnceWhenOnlyTheDeformedControlChanges)
{
  vtkNew<vtkTestControlTranslation> filter;
  vtkNew<vtkTrivialProducer> deformedSource;
  deformedSource->SetOutput(MakeControl(1));
  filter->SetInputData(0, MakeSphere());
  filter->SetInputData(1, MakeControl(0));
  filter->SetInputConnection(2, deformedSource->GetOutputPort());
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  for (int step = 2; step < 6; ++step)
  {
    deformedSource->SetOutput(MakeControl(step));
    filter->Update();
    double x[3];
    ASSERT_GT(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
    vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetPoint(0, x);
    double x0[3];
    vtkPointSet::SafeDownCast(filter->GetInputDataObject(0, 0))->GetPoint(0, x0);
    EXPECT_NEAR(x[0] - x0[0], step, 1e-6);
  }
  EXPECT_EQ(filter->GetBindCount(), 1) << "a moved deformed control must not bind again";

  // An evaluation parameter does not bind again either.
  filter->SetScale(2);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
}

TEST(DeformationFilterControl, BindsAgainWhenTheRestPoseMovesWithTheSameCounts)
{
  vtkNew<vtkTestControlTranslation> filter;
  auto rest = MakeControl(0);
  filter->SetInputData(0, MakeSphere());
  filter->SetInputData(1, rest);
  filter->SetInputData(2, MakeControl(3));
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  EXPECT_DOUBLE_EQ(filter->GetBoundRestPoint()[0], 0.0);

  // Same object, same counts, moved points.
  rest->GetPoints()->SetPoint(0, 1, 0, 0);
  rest->GetPoints()->Modified();
  rest->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 2);
  EXPECT_DOUBLE_EQ(filter->GetBoundRestPoint()[0], 1.0);
  double x[3];
  double x0[3];
  ASSERT_GT(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
  vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetPoint(0, x);
  vtkPointSet::SafeDownCast(filter->GetInputDataObject(0, 0))->GetPoint(0, x0);
  EXPECT_NEAR(x[0] - x0[0], 2.0, 1e-6);

  // A new object with the same content does not bind again (content, not identity).
  auto sameContent = MakeControl(0);
  sameContent->GetPoints()->SetPoint(0, 1, 0, 0);
  filter->SetInputData(1, sameContent);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 2);

  // A binding parameter binds again.
  filter->SetBindingParameter(1.5);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 3);

  // A new input object with the same points does not (readers make one at every time
  // step); a changed input geometry does.
  auto sphere = MakeSphere();
  filter->SetInputData(0, sphere);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 3);
  sphere->GetPoints()->SetPoint(0, 0, 0, 0.7);
  sphere->GetPoints()->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 4);
  // So does another point count.
  auto finer = vtkSmartPointer<vtkPolyData>::New();
  finer->DeepCopy(sphere);
  finer->GetPoints()->InsertNextPoint(0, 0, 0);
  filter->SetInputData(0, finer);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 5);
}

TEST(DeformationFilterControl, PropagatesTheDeformedControlsTimeStepsAndBindsOnce)
{
  vtkNew<TemporalControlSource> temporal;
  vtkNew<vtkTestControlTranslation> filter;
  auto sphere = MakeSphere();
  filter->SetInputData(0, sphere);
  filter->SetInputData(1, MakeControl(0));
  filter->SetInputConnection(2, temporal->GetOutputPort());
  filter->UpdateInformation();
  vtkInformation* outInfo = filter->GetOutputInformation(0);
  ASSERT_TRUE(outInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  ASSERT_EQ(outInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 4);
  EXPECT_DOUBLE_EQ(outInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS())[3], 3.0);

  for (double t : { 0.0, 1.0, 2.0, 3.0 })
  {
    filter->UpdateTimeStep(t);
    double x[3];
    double x0[3];
    ASSERT_GT(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
    vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->GetPoint(0, x);
    sphere->GetPoint(0, x0);
    EXPECT_NEAR(x[0] - x0[0], t, 1e-6) << "time " << t;
    EXPECT_NEAR(x[1] - x0[1], 2 * t, 1e-6) << "time " << t;
  }
  EXPECT_EQ(temporal->Executions, 4);
  EXPECT_EQ(filter->GetBindCount(), 1) << "playing the animation must only re-evaluate";
}

TEST(DeformationFilterControl, FiniteDifferenceFallbackKeepsNormalsOfATranslation)
{
  // The test subclass has no analytic Jacobian: J comes from central differences, which
  // for a translation is the identity, so normals come out unchanged.
  vtkNew<vtkSphereSource> sphere;
  sphere->Update();
  vtkNew<vtkTestControlTranslation> filter;
  filter->SetInputData(0, sphere->GetOutput());
  filter->SetInputData(1, MakeControl(0));
  filter->SetInputData(2, MakeControl(1));
  filter->ComputeJacobianDeterminantOn();
  filter->Update();
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  vtkDataArray* in = sphere->GetOutput()->GetPointData()->GetNormals();
  vtkDataArray* normals = out->GetPointData()->GetNormals();
  ASSERT_NE(normals, nullptr);
  ASSERT_NE(normals, in) << "normals must be a new array, not the input's";
  vtkDataArray* det = out->GetPointData()->GetArray("JacobianDeterminant");
  ASSERT_NE(det, nullptr);
  ASSERT_GT(sphere->GetOutput()->GetNumberOfPoints(), 0);
  ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetOutput()->GetNumberOfPoints());
  ASSERT_EQ(normals->GetNumberOfTuples(), out->GetNumberOfPoints());
  ASSERT_EQ(det->GetNumberOfTuples(), out->GetNumberOfPoints());
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(normals->GetComponent(i, k), in->GetComponent(i, k), 1e-6);
    }
    EXPECT_NEAR(det->GetTuple1(i), 1.0, 1e-6);
  }
}

TEST(DeformationFilterControl, MultiblockInputDeformsEveryBlockWithTheSameControl)
{
  auto a = MakeSphere();
  vtkNew<vtkSphereSource> other;
  other->SetCenter(5, 0, 0);
  other->Update();
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetBlock(0, a);
  blocks->SetBlock(1, other->GetOutput());
  vtkNew<vtkTestControlTranslation> filter;
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->SetInputData(0, blocks);
  filter->SetInputData(1, MakeControl(0));
  filter->SetInputData(2, MakeControl(1.5));
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  auto* out = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  for (unsigned int b = 0; b < 2; ++b)
  {
    auto* in = vtkPointSet::SafeDownCast(blocks->GetBlock(b));
    auto* moved = vtkPointSet::SafeDownCast(out->GetBlock(b));
    ASSERT_NE(moved, nullptr);
    ASSERT_EQ(moved->GetNumberOfPoints(), in->GetNumberOfPoints());
    for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
    {
      double x[3];
      double y[3];
      in->GetPoint(i, x);
      moved->GetPoint(i, y);
      EXPECT_NEAR(y[0], x[0] + 1.5, 1e-6);
      EXPECT_NEAR(y[1], x[1], 1e-6);
    }
  }

  // A bad control empties the whole composite output with one error.
  messages->Clear();
  filter->SetInputData(2, MakeControl(0, 7));
  filter->Update();
  EXPECT_EQ(messages->Errors.size(), 1u);
  out = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  EXPECT_TRUE(out == nullptr || out->GetNumberOfBlocks() == 0);
}
