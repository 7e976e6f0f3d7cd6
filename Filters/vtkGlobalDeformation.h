/**
 * @class   vtkGlobalDeformation
 * @brief   Barr's global deformations: twist, bend and taper about an axis.
 *
 * A. H. Barr, "Global and local deformations of solid primitives", SIGGRAPH 1984.
 * With t the coordinate along Axis measured from Origin and t' = clamp(t, Range):
 *
 * - Twist rotates right-handedly about the axis by Rate * t' degrees (det J = 1).
 * - Taper scales the offset from the axis by 1 + Rate * t' (det J = (1 + Rate t')^2).
 * - Bend follows Barr's bending formulas (his section on bending, with the bend centre at
 *   Origin): the axis becomes a circular arc of curvature k = Rate * pi / 180, tangent to
 *   Axis at Origin, curving toward BendDirection; a point offset u toward BendDirection
 *   stays at offset u from the arc on its normal (det J = 1 - k u). Outside the range
 *   the shape continues rigidly along the end tangents.
 *
 * The Jacobian is analytic, so normals and vectors are transformed exactly.
 * The math lives in deform::GlobalDeformation (Deform::Core).
 */

#ifndef vtkGlobalDeformation_h
#define vtkGlobalDeformation_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkDeformationFilter.h"

class DEFORMFILTERS_EXPORT vtkGlobalDeformation : public vtkDeformationFilter
{
public:
  static vtkGlobalDeformation* New();
  vtkTypeMacro(vtkGlobalDeformation, vtkDeformationFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Modes
  {
    TWIST = 0,
    BEND = 1,
    TAPER = 2
  };

  ///@{
  /**
   * The deformation: TWIST (default), BEND or TAPER.
   */
  vtkSetClampMacro(Mode, int, TWIST, TAPER);
  vtkGetMacro(Mode, int);
  void SetModeToTwist() { this->SetMode(TWIST); }
  void SetModeToBend() { this->SetMode(BEND); }
  void SetModeToTaper() { this->SetMode(TAPER); }
  const char* GetModeAsString() const;
  ///@}

  ///@{
  /**
   * A point on the deformation axis. Default (0, 0, 0).
   */
  vtkSetVector3Macro(Origin, double);
  vtkGetVector3Macro(Origin, double);
  ///@}

  ///@{
  /**
   * The axis direction; normalised internally. Default (0, 0, 1).
   */
  vtkSetVector3Macro(Axis, double);
  vtkGetVector3Macro(Axis, double);
  ///@}

  ///@{
  /**
   * For BEND: the direction the shape curves toward, made orthogonal to the axis.
   * Default (1, 0, 0).
   */
  vtkSetVector3Macro(BendDirection, double);
  vtkGetVector3Macro(BendDirection, double);
  ///@}

  ///@{
  /**
   * Degrees per unit length along the axis (TWIST, BEND); relative scale change per unit
   * length (TAPER). Default 0 (the identity).
   */
  vtkSetMacro(Rate, double);
  vtkGetMacro(Rate, double);
  ///@}

  ///@{
  /**
   * Limit the deformation to Range along the axis (measured from Origin); outside it the
   * deformation continues rigidly. Default off (no limit).
   */
  vtkSetMacro(LimitRange, bool);
  vtkGetMacro(LimitRange, bool);
  vtkBooleanMacro(LimitRange, bool);
  vtkSetVector2Macro(Range, double);
  vtkGetVector2Macro(Range, double);
  ///@}

protected:
  vtkGlobalDeformation();
  ~vtkGlobalDeformation() override;

  std::string ValidateParameters() override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool HasAnalyticJacobian() const override { return true; }
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;

  int Mode = TWIST;
  double Origin[3] = { 0, 0, 0 };
  double Axis[3] = { 0, 0, 1 };
  double BendDirection[3] = { 1, 0, 0 };
  double Rate = 0;
  bool LimitRange = false;
  double Range[2] = { -1, 1 };

private:
  vtkGlobalDeformation(const vtkGlobalDeformation&) = delete;
  void operator=(const vtkGlobalDeformation&) = delete;

  struct Internals;
  Internals* Internal;
};

#endif
