/**
 * @class   vtkLatticeDeformation
 * @brief   Free-form deformation with a lattice of control points (Bernstein, B-spline or
 *          trilinear bases).
 *
 * T. W. Sederberg and S. R. Parry, "Free-form deformation of solid geometric models",
 * SIGGRAPH 1986. A regular parallelepiped lattice of (l+1) x (m+1) x (n+1) control points
 * in its rest pose (port 1, a vtkStructuredGrid such as vtkLatticeBuilder's output) spans
 * local coordinates (s, t, u) in [0, 1]^3; the same lattice with moved points (port 2)
 * deforms space as
 *
 *     x' = x + sum_ijk b_i(s) b_j(t) b_k(u) (P'_ijk - P_ijk),
 *
 * with one 1D basis per axis: Bernstein polynomials of degree l (Sederberg & Parry's
 * eq. 1), uniform B-splines of a chosen degree (local support; the cubic is
 * vtkBSplineTransform's kernel), or trilinear interpolation. The displacement form makes
 * the rest lattice the exact identity for every basis; all bases reproduce affine maps of
 * the lattice (B-splines with the default BSplineBorder EXTRAPOLATED, which continues the
 * lattice linearly beyond its faces; with ZERO, as vtkBSplineTransform's BorderMode Zero,
 * only away from the faces).
 *
 * The frame (origin o and edges S, T, U) comes from the rest lattice's field data
 * (LatticeOrigin, LatticeAxes) when present, else from its corner points; either way every
 * rest control point must sit on its regular position. Points outside the lattice are left
 * unchanged (OutsidePolicy UNCHANGED, as in the paper) or follow the boundary's
 * displacement (CONTINUED, continuous across it). The Jacobian is analytic (from the basis
 * derivatives), so normals and vectors come out exact.
 *
 * Nothing is bound per point: a point's local coordinates cost one 3x3 product, less than
 * reading them back from memory would, and its basis weights a few dozen flops. The lattice
 * itself is rebuilt at each execution (a few 3x3 operations), so changing the input or the
 * basis never binds again.
 */
#ifndef vtkLatticeDeformation_h
#define vtkLatticeDeformation_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkDeformationFilter.h"

class DEFORMFILTERS_EXPORT vtkLatticeDeformation : public vtkDeformationFilter
{
public:
  static vtkLatticeDeformation* New();
  vtkTypeMacro(vtkLatticeDeformation, vtkDeformationFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum BasisType
  {
    BERNSTEIN = 0,
    BSPLINE = 1,
    TRILINEAR = 2
  };
  enum OutsidePolicyType
  {
    UNCHANGED = 0,
    CONTINUED = 1
  };
  enum BSplineBorderType
  {
    EXTRAPOLATED = 0,
    ZERO = 1
  };

  ///@{
  /** The basis along S, T and U (BERNSTEIN, BSPLINE or TRILINEAR). Default B-spline. */
  vtkSetVector3Macro(Basis, int);
  vtkGetVector3Macro(Basis, int);
  /** The same basis on all three axes. */
  void SetAllBases(int basis) { this->SetBasis(basis, basis, basis); }
  void SetBasisToBernstein() { this->SetAllBases(BERNSTEIN); }
  void SetBasisToBSpline() { this->SetAllBases(BSPLINE); }
  void SetBasisToTrilinear() { this->SetAllBases(TRILINEAR); }
  ///@}

  ///@{
  /** B-spline degree per axis, 1 to 5. Default 3 (cubic). */
  vtkSetVector3Macro(Degree, int);
  vtkGetVector3Macro(Degree, int);
  void SetAllDegrees(int degree) { this->SetDegree(degree, degree, degree); }
  ///@}

  ///@{
  /** What happens outside the lattice: UNCHANGED (default) or CONTINUED. */
  vtkSetClampMacro(OutsidePolicy, int, UNCHANGED, CONTINUED);
  vtkGetMacro(OutsidePolicy, int);
  ///@}

  ///@{
  /**
   * B-splines of degree 2 and more reach nodes beyond the lattice near its faces.
   * EXTRAPOLATED (default): those continue the boundary's displacement linearly, so the
   * weights sum to one and affine maps are reproduced on the whole lattice, and (up to
   * cubics) the corners follow their control points. ZERO: they have no displacement, as in
   * vtkBSplineTransform's BorderMode Zero (identical results); the deformation then fades
   * within (Degree - 1) / 2 node spacings of the faces.
   */
  vtkSetClampMacro(BSplineBorder, int, EXTRAPOLATED, ZERO);
  vtkGetMacro(BSplineBorder, int);
  ///@}

protected:
  vtkLatticeDeformation();
  ~vtkLatticeDeformation() override;

  std::string ValidateParameters() override;
  std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool BindDependsOnInput() const override { return false; }
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool HasAnalyticJacobian() const override { return true; }
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;

  int Basis[3] = { BSPLINE, BSPLINE, BSPLINE };
  int Degree[3] = { 3, 3, 3 };
  int OutsidePolicy = UNCHANGED;
  int BSplineBorder = EXTRAPOLATED;

private:
  vtkLatticeDeformation(const vtkLatticeDeformation&) = delete;
  void operator=(const vtkLatticeDeformation&) = delete;

  struct Internals;
  Internals* Internal;
};

#endif
