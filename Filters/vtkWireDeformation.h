/**
 * @class   vtkWireDeformation
 * @brief   Wires: space curves that pull the space around them.
 *
 * K. Singh and E. Fiume, "Wires: a geometric deformation technique", SIGGRAPH 1998. Port 1
 * holds the reference curves R (polylines; each line cell is one wire), port 2 the deformed
 * wires W (the same points moved, the same cells). For each point p and each wire within
 * its dropoff radius r, u is the parameter of the point of R closest to p and
 * F = f(|p - R(u)| / r). The wire scales the space about R(u) by 1 + (s - 1) F, turns it
 * about R(u) by F times the angle between the tangents R'(u) and W'(u) (times
 * RotationAmount), and translates it by F (W(u) - R(u)). Several wires blend as in the
 * paper's section 3.2:
 *
 *     p' = p + sum_i dp_i |dp_i|^m / sum_i |dp_i|^m,   m = Localization,
 *
 * over the wires that reach p; m > 0 keeps the blend continuous, small m tends to the average
 * of the moving wires' displacements and a large m lets the largest one win.
 *
 * Per-wire parameters come from cell-data arrays `DropoffRadius`, `Scale` and
 * `RotationAmount` of the curves when present (Scale and RotationAmount from the deformed
 * wires first, so they can be animated; DropoffRadius from the reference curves, as it
 * decides the binding), and otherwise from the properties of the same names. Extensions of
 * the paper: Rotation = Frame takes the rotation between the rotation-minimising frames of
 * R and W (Wang et al. 2008), which carries the twist along a bent wire (but cannot see a
 * roll of a wire about its own axis); a point-data array of the deformed wires named by
 * TwistArrayName (degrees) twists the space about the wire by F times its interpolated
 * angle, in every rotation mode. Closed wires (last point on the first, by index or by
 * position as ParaView's closed Spline Source makes them) are smooth across the seam.
 * Tangents are continuous along each polyline (vertex tangents are the mean of the two
 * segments' directions, interpolated along each segment); zero-length segments are
 * dropped with a warning.
 *
 * Bind finds, for every input point, the closest point of each wire within reach through a
 * uniform grid of the segments (no scan of every segment), and stores its segment,
 * parameter and falloff (24 bytes per point and wire in reach, plus 4 bytes per point). Evaluation
 * then only reads the deformed wires, threaded. The Jacobian (normals, vectors, det J) is
 * exact: every step is differentiated in forward mode, the closest-point parameter included
 * (t(p) = (p - a).e / |e|^2 on its segment), with no finite differences.
 * With ComputeDiagnostics the output gets `WireInfluenceCount` (how many wires reach each point)
 * and `WireFalloff` (the largest F). The math lives in deform::WireReference and deform::WireShape
 * (Deform::Core).
 */
#ifndef vtkWireDeformation_h
#define vtkWireDeformation_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkDeformationFilter.h"

#include <string> // for TwistArrayName

class DEFORMFILTERS_EXPORT vtkWireDeformation : public vtkDeformationFilter
{
public:
  static vtkWireDeformation* New();
  vtkTypeMacro(vtkWireDeformation, vtkDeformationFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Falloffs
  {
    QUARTIC = 0, // (1 - x^2)^2
    SMOOTH = 1,  // 1 - 3 x^2 + 2 x^3
    WENDLAND = 2 // (1 - x)^4 (4 x + 1)
  };
  enum Rotations
  {
    NO_ROTATION = 0,
    TANGENT = 1, // the paper: the minimal rotation of R'(u) onto W'(u)
    FRAME = 2    // rotation-minimising frames of R and W (carries twist)
  };

  ///@{
  /**
   * Dropoff radius r of the wires without a `DropoffRadius` cell value: points farther
   * than r from a wire are not moved by it. Must be positive. Default 1.
   */
  void SetDropoffRadius(double r);
  vtkGetMacro(DropoffRadius, double);
  ///@}

  ///@{
  /** The fall-off f(d / r): QUARTIC (default), SMOOTH or WENDLAND. */
  void SetFalloff(int falloff);
  vtkGetMacro(Falloff, int);
  ///@}

  ///@{
  /** Scale s about the wire (1: none), for wires without a `Scale` cell value. */
  vtkSetMacro(Scale, double);
  vtkGetMacro(Scale, double);
  ///@}

  ///@{
  /** Factor of the rotation angle (0: no rotation), for wires without a `RotationAmount`. */
  vtkSetMacro(RotationAmount, double);
  vtkGetMacro(RotationAmount, double);
  ///@}

  ///@{
  /** NO_ROTATION, TANGENT (default, the paper) or FRAME. */
  vtkSetClampMacro(Rotation, int, NO_ROTATION, FRAME);
  vtkGetMacro(Rotation, int);
  ///@}

  ///@{
  /** Localisation exponent m of the multi-wire blend (0.1 to 100). Default 1. */
  vtkSetClampMacro(Localization, double, 0.1, 100.0);
  vtkGetMacro(Localization, double);
  ///@}

  ///@{
  /**
   * A point array of the deformed wires with twist angles in degrees ("" or "None" for
   * none).
   */
  void SetTwistArrayName(const char* name);
  vtkGetCharFromStdStringMacro(TwistArrayName);
  ///@}

  ///@{
  /** Add the point arrays `WireInfluenceCount` and `WireFalloff`. Default off. */
  vtkSetMacro(ComputeDiagnostics, bool);
  vtkGetMacro(ComputeDiagnostics, bool);
  vtkBooleanMacro(ComputeDiagnostics, bool);
  ///@}

  /** Segments of zero length dropped at the last bind. */
  vtkGetMacro(NumberOfDroppedSegments, vtkIdType);
  /** Input points within reach of at least one wire at the last bind. */
  vtkGetMacro(NumberOfInfluencedPoints, vtkIdType);
  /** Bytes stored per input point by the last bind. */
  vtkGetMacro(BytesPerPoint, double);

protected:
  vtkWireDeformation();
  ~vtkWireDeformation() override;

  std::string ValidateParameters() override;
  std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed) override;
  std::vector<std::string> BindingControlArrays() const override;
  std::string Bind(vtkPointSet* input, vtkDataObject* rest) override;
  std::shared_ptr<Binding> GetCurrentBinding() const override;
  void SetCurrentBinding(const std::shared_ptr<Binding>& binding) override;
  bool IsIdentity(vtkDataObject* rest, vtkDataObject* deformed) override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool HasAnalyticJacobian() const override { return true; }
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;
  void EvaluateBoundPoints(
    vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const override;
  void AddOutputPointArrays(vtkPointSet* output) override;

  double DropoffRadius = 1.0;
  int Falloff = QUARTIC;
  double Scale = 1.0;
  double RotationAmount = 1.0;
  int Rotation = TANGENT;
  double Localization = 1.0;
  std::string TwistArrayName;
  bool ComputeDiagnostics = false;
  vtkIdType NumberOfDroppedSegments = 0;
  vtkIdType NumberOfInfluencedPoints = 0;
  double BytesPerPoint = 0.0;

private:
  vtkWireDeformation(const vtkWireDeformation&) = delete;
  void operator=(const vtkWireDeformation&) = delete;

  struct Internals;
  Internals* Internal;
};

#endif
