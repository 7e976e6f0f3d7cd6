// vtkDeformationFilter: the steps the ranks of a distributed run take together, once per
// execution and before any rank-local early return (deform::ParallelControllerFor decides
// whether there is a parallel controller; without one, nothing is communicated).
#include "vtkDeformationFilter.h"
#include "vtkDeformationFilterInternals.h"

#include "DeformParallel.h"

#include "vtkDataObject.h"
#include "vtkInformationVector.h"

#include <cmath>
#include <vector>

//------------------------------------------------------------------------------
std::string vtkDeformationFilter::Internals::ShareControls(vtkDeformationFilter* self,
  vtkInformationVector** inputVector, vtkDataObject* input, vtkSmartPointer<vtkDataObject>& rest,
  vtkSmartPointer<vtkDataObject>& deformed)
{
  if (self->GetNumberOfControlPorts() == 0)
  {
    return std::string();
  }
  vtkMultiProcessController* controller = self->ParallelController;
  rest = deform::ShareControl(controller,
    inputVector[1]->GetNumberOfInformationObjects() > 0 ? vtkDataObject::GetData(inputVector[1], 0)
                                                        : nullptr);
  deformed = inputVector[2]->GetNumberOfInformationObjects() > 0
    ? deform::ShareControl(controller, vtkDataObject::GetData(inputVector[2], 0))
    : nullptr;
  if (self->RestControlOptional)
  {
    return self->ControlFromInput(input, controller, rest);
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkDeformationFilter::Internals::MeasureWholeInput(
  vtkDeformationFilter* self, vtkDataObject* input)
{
  double bounds[6];
  deform::GlobalBounds(self->ParallelController, input, bounds);
  // (std::hypot: no overflow of the squares at 1e200.)
  const double diagonal = bounds[0] <= bounds[1]
    ? std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    : 0.0;
  self->FiniteDifferenceLength = diagonal > 0 && std::isfinite(diagonal) ? diagonal : 1.0;
  // (Non-finite points are reported as such, when binding or mapping.)
  const bool finiteBounds = std::isfinite(bounds[0]) && std::isfinite(bounds[1]) &&
    std::isfinite(bounds[2]) && std::isfinite(bounds[3]) && std::isfinite(bounds[4]) &&
    std::isfinite(bounds[5]);
  if (bounds[0] <= bounds[1] && finiteBounds && !std::isfinite(diagonal))
  {
    return "The input spans more than the largest double (its coordinates differ by "
           "more than 1.8e308, so no distance between its points can be computed); "
           "rescale it.";
  }
  return std::string();
}

//------------------------------------------------------------------------------
long long vtkDeformationFilter::Internals::InvertedCellsToReport(
  vtkDeformationFilter* self, bool ok)
{
  // Every rank gets here, a failed one with its count of 0.
  long long inverted = ok ? static_cast<long long>(self->NumberOfInvertedCells) : 0;
  if (self->RefuseInvertedCells)
  {
    std::vector<double> total{ static_cast<double>(inverted) };
    deform::SumOverRanks(self->ParallelController, total);
    inverted = static_cast<long long>(total[0]);
  }
  return inverted;
}
