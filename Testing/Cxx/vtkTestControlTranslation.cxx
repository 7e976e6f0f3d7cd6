#include "vtkTestControlTranslation.h"

#include "vtkObjectFactory.h"
#include "vtkPointSet.h"

vtkStandardNewMacro(vtkTestControlTranslation);

vtkTestControlTranslation::vtkTestControlTranslation()
{
  this->SetControlPorts("vtkPointSet");
}

std::string vtkTestControlTranslation::Bind(vtkPointSet*, vtkDataObject* rest)
{
  vtkPointSet::SafeDownCast(rest)->GetPoint(0, this->RestPoint);
  return std::string();
}

std::string vtkTestControlTranslation::PrepareEvaluation(vtkDataObject*, vtkDataObject* deformed)
{
  double moved[3];
  vtkPointSet::SafeDownCast(deformed)->GetPoint(0, moved);
  for (int k = 0; k < 3; ++k)
  {
    this->Translation[k] = this->Scale * (moved[k] - this->RestPoint[k]);
  }
  return std::string();
}

void vtkTestControlTranslation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double*) const
{
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      out[3 * i + k] = in[3 * i + k] + this->Translation[k];
    }
  }
}
