// Small helpers shared by the filter tests.
#ifndef DeformTestUtilities_h
#define DeformTestUtilities_h

#include "vtkAlgorithm.h"
#include "vtkCleanPolyData.h"
#include "vtkCommand.h"
#include "vtkCubeSource.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTriangleFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace deformtest
{
/** Records the error and warning messages an object emits, instead of printing them. */
class MessageObserver : public vtkCommand
{
public:
  static MessageObserver* New() { return new MessageObserver; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    const std::string text = data ? static_cast<const char*>(data) : "";
    (event == vtkCommand::ErrorEvent ? this->Errors : this->Warnings).push_back(text);
  }
  void Watch(vtkObject* object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }
  void Clear()
  {
    this->Errors.clear();
    this->Warnings.clear();
  }
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};

/**
 * Updates a deformation filter and returns its point-set output. Unless the filter raised
 * an error (an empty output is then right, and the test checks the message), an output
 * whose point count is not `input`'s, or an empty input, fails the test; `input` is then
 * returned instead, so that the loops that follow read valid points. The test's own
 * observers still see every message. `input` null (a composite input): no check.
 */
inline vtkPointSet* UpdateKeepingPoints(vtkAlgorithm* filter, vtkPointSet* input)
{
  vtkNew<MessageObserver> seen;
  const unsigned long tag = filter->AddObserver(vtkCommand::ErrorEvent, seen);
  filter->Update();
  filter->RemoveObserver(tag);
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  if (seen->Errors.empty() && input &&
    (!out || out->GetNumberOfPoints() != input->GetNumberOfPoints() ||
      input->GetNumberOfPoints() == 0))
  {
    ADD_FAILURE() << "the output has " << (out ? out->GetNumberOfPoints() : -1)
                  << " points, its input " << input->GetNumberOfPoints();
    return input;
  }
  return out;
}

/**
 * Largest distance between corresponding points; NaN when either set is missing or empty
 * or their sizes differ. NaN fails every comparison, so that a failed (empty) output passes
 * neither a check that points stayed (EXPECT_LT) nor one that they moved (EXPECT_GT).
 */
inline double MaxPointDistance(vtkPointSet* a, vtkPointSet* b)
{
  if (!a || !b || a->GetNumberOfPoints() == 0 || a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double worst = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double x[3];
    double y[3];
    a->GetPoint(i, x);
    b->GetPoint(i, y);
    const double d2 =
      (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]);
    worst = d2 > worst ? d2 : worst;
  }
  return std::sqrt(worst);
}
/** A closed cube cage [-1, 1]^3: 8 vertices, 12 outward triangles. */
inline vtkSmartPointer<vtkPolyData> CubeCage()
{
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(-1, 1, -1, 1, -1, 1);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(triangles->GetOutputPort());
  clean->Update();
  auto cage = vtkSmartPointer<vtkPolyData>::New();
  cage->DeepCopy(clean->GetOutput());
  return cage;
}
} // namespace deformtest

#endif
