/**
 * @class   vtkTestControlTranslation
 * @brief   Test-only deformation with a control object: translates every point by the
 *          displacement of the control's first point.
 *
 * It exercises vtkDeformationFilter's control-object machinery (ports, checks, bind
 * caching, time, MPI broadcast) before any real method needs it. It has no analytic
 * Jacobian on purpose, so the base class's finite-difference fallback is exercised too.
 */
#ifndef vtkTestControlTranslation_h
#define vtkTestControlTranslation_h

#include "vtkDeformationFilter.h"

class vtkTestControlTranslation : public vtkDeformationFilter
{
public:
  static vtkTestControlTranslation* New();
  vtkTypeMacro(vtkTestControlTranslation, vtkDeformationFilter);

  /** A binding parameter: changing it must bind again. */
  void SetBindingParameter(double v)
  {
    if (v != this->BindingParameter)
    {
      this->BindingParameter = v;
      this->BindingParametersModified();
    }
  }

  /** An evaluation-only parameter: extra scale of the translation; no rebind. */
  vtkSetMacro(Scale, double);

  /** The first rest point recorded at the last bind. */
  const double* GetBoundRestPoint() const { return this->RestPoint; }

protected:
  vtkTestControlTranslation();
  ~vtkTestControlTranslation() override = default;

  std::string Bind(vtkPointSet* input, vtkDataObject* rest) override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;

  double BindingParameter = 0;
  double Scale = 1;
  double RestPoint[3] = { 0, 0, 0 };
  double Translation[3] = { 0, 0, 0 };

private:
  vtkTestControlTranslation(const vtkTestControlTranslation&) = delete;
  void operator=(const vtkTestControlTranslation&) = delete;
};

#endif
