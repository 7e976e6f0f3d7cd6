/**
 * @class   vtkRBFDeformation
 * @brief   Radial basis function handle deformation: smooth space interpolation of the
 *          displacements of a few centres (handles and pinned points).
 *
 * M. Botsch and L. Kobbelt, "Real-Time Shape Editing using Radial Basis Functions",
 * Eurographics 2005. The displacement field
 *
 *     d(x) = sum_j w_j phi(|x - c_j|) + a + B x
 *
 * interpolates the displacements of the centres c_j (port 1, their rest positions) to
 * their targets (port 2, the same points moved), with the side conditions
 * sum_j w_j = 0 and sum_j w_j c_j^T = 0. A pinned centre has target = rest. The default
 * kernel phi(r) = r^3 gives the paper's C^2, fair deformation; r, r^2 log r (thin plate),
 * Gaussian, inverse multiquadric and a compactly supported Wendland kernel (sparse system,
 * for many thousands of centres) are offered too. Smoothing > 0 fits in the regularised
 * least-squares sense instead of interpolating.
 *
 * Centres come from port 1, or, with ConstraintArray, from the input itself (mesh
 * morphing): the points of an integer point array of the input with value 1 are pinned
 * (fixed) and those with value 2 are a handle region (0: free, interpolated). The handle
 * points move by HandleTransform (a 4x4 matrix), then a rotation of HandleRotationAngle
 * degrees about HandleRotationAxis through HandleRotationCentre, then HandleTranslation;
 * or, with ConstraintDisplacementArray, by that 3-component point array of the input (a
 * solver's boundary displacements). The marked points are taken from every block of a
 * composite input and, in a distributed run, gathered from every rank's piece; points at
 * the same position count once (pieces share their boundary points) and they are sorted,
 * so the result depends neither on the blocks' nor on the ranks' partition. In that mode
 * ports 1 and 2, TargetOverrides and HandleIndex are not used, and the bind is redone only
 * when the marked points change.
 *
 * Many constraints (Method): the DENSE fit makes every constraint a centre (exact at
 * them; k^2 memory and k^3 / 3 operations, by LAPACK's threaded Cholesky or Bunch-Kaufman; at most
 * MaximumNumberOfCentres, beyond which a farthest-point sample of them is fitted). GREEDY
 * selection (Rendall & Allen 2009, deform::GreedyRBFInterpolant) starts from 64 centres
 * and adds the constraints fitted worst until every constraint is met within
 * BoundaryTolerance (times the size of the moving constraints), using at most
 * MaximumNumberOfCentres: memory O(k) plus the selected centres' fit. AUTOMATIC (default)
 * is DENSE up to 5000 constraints and GREEDY above. INVERSE_DISTANCE has no fit: the
 * displacement is a weighted mean of what the constraints propose (J. A. S. Witteveen and
 * H. Bijl, "Explicit mesh deformation using inverse distance weighting interpolation",
 * AIAA 2009-3996; deform::InverseDistanceInterpolant), exact at every constraint. With
 * BlendRotations a constraint proposes its own rigid motion (the handle transform, or a
 * rotation estimated from its neighbours), so rotations are blended apart from
 * translations and a rigid motion of every constraint is reproduced exactly. The sum
 * is made over a tree of the constraints, whose far clusters count as one each
 * (InverseDistanceOpeningRatio; its error bound is in the core class). Whatever the method, the
 * largest distance between a constraint's target and where it lands is reported in the output's
 * field data (RBFBoundaryError, world units, beside RBFBoundaryTolerance and
 * RBFNumberOfCentres); a warning says when the tolerance was not met because of
 * MaximumNumberOfCentres (with Smoothing > 0 the fit misses on purpose, without one).
 *
 * Targets (centres from port 1), in order of precedence:
 * 1. the points of port 2, if connected; else the rest centres moved by the point array
 *    named DisplacementArray on port 1, if set; else the rest centres (all pinned);
 * 2. then the rows of TargetOverrides (centre index, x, y, z);
 * 3. then, if HandleIndex >= 0, that centre's target is HandleTarget (the property the
 *    ParaView handle widget drags).
 *
 * Bind factors the system once per set of rest centres (and kernel); it does not depend on
 * the input geometry. Moving the targets costs one back-substitution. Evaluation is a sum
 * over the centres, threaded and vectorised, with the analytic Jacobian, so normals and
 * vectors are carried exactly. The math lives in deform::RBFInterpolant (Deform::Core).
 */

#ifndef vtkRBFDeformation_h
#define vtkRBFDeformation_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkDeformationFilter.h"

#include <array>  // for TargetOverrides
#include <string> // for DisplacementArray
#include <vector> // for TargetOverrides

class DEFORMFILTERS_EXPORT vtkRBFDeformation : public vtkDeformationFilter
{
public:
  static vtkRBFDeformation* New();
  vtkTypeMacro(vtkRBFDeformation, vtkDeformationFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Kernels
  {
    TRIHARMONIC = 0,
    BIHARMONIC = 1,
    THIN_PLATE = 2,
    GAUSSIAN = 3,
    INVERSE_MULTIQUADRIC = 4,
    WENDLAND = 5
  };

  enum Methods
  {
    AUTOMATIC = 0,
    DENSE = 1,
    GREEDY = 2,
    INVERSE_DISTANCE = 3
  };

  ///@{
  /**
   * How the constraints are fitted: AUTOMATIC (default: DENSE up to 5000 constraints,
   * GREEDY above), DENSE (every constraint a centre, exact), GREEDY (Rendall & Allen's
   * centre selection, to BoundaryTolerance) or INVERSE_DISTANCE (Witteveen & Bijl's
   * inverse distance weighting: no fit, exact at every constraint; the kernel, smoothing
   * and centre properties are not used). A binding parameter.
   */
  void SetMethod(int method);
  vtkGetMacro(Method, int);
  void SetMethodToAutomatic() { this->SetMethod(AUTOMATIC); }
  void SetMethodToDense() { this->SetMethod(DENSE); }
  void SetMethodToGreedy() { this->SetMethod(GREEDY); }
  void SetMethodToInverseDistance() { this->SetMethod(INVERSE_DISTANCE); }
  const char* GetMethodAsString() const;
  ///@}

  ///@{
  /**
   * INVERSE_DISTANCE: the two exponents (a, b) of the weight (L / r)^a + (E / r)^b, far
   * and near the boundary (Witteveen & Bijl's 3 and 5, the defaults; 0 < a <= b <= 12), and
   * the tree's opening ratio t in [0, 0.9]: a cluster of constraints of radius rho at
   * distance R > rho / t counts as one (default 0.3; 0 sums every constraint exactly).
   * Binding parameters.
   */
  void SetInverseDistanceExponents(double a, double b);
  void SetInverseDistanceExponents(const double ab[2])
  {
    this->SetInverseDistanceExponents(ab[0], ab[1]);
  }
  vtkGetVector2Macro(InverseDistanceExponents, double);
  void SetInverseDistanceOpeningRatio(double t);
  vtkGetMacro(InverseDistanceOpeningRatio, double);
  ///@}

  ///@{
  /**
   * INVERSE_DISTANCE: whether the constraints propose their rigid motion rather than their
   * displacement alone. Handle points take it from the handle transform and rotation;
   * points moved by a displacement array, by port 2 or by target overrides take a rotation
   * estimated from how their 12 nearest constraints move (Kabsch; exact for a rigid
   * motion). Pinned points, and constraints that do not move, never turn. On, a rigid
   * (indeed affine) motion of every constraint moves the whole mesh rigidly, and large
   * rotations of a body carry the cells
   * near it round (on the wing example at 90 degrees, 1,055 inverted cells instead of
   * 29,628); but far from the body the proposed rotation is extrapolated, and where the
   * far-field boundary is meshed coarsely its cells distort (on the same mesh the first
   * inversions come at 30 degrees instead of 60). Default off: plain inverse distance
   * weighting of the displacements.
   */
  vtkSetMacro(BlendRotations, bool);
  vtkGetMacro(BlendRotations, bool);
  vtkBooleanMacro(BlendRotations, bool);
  ///@}

  ///@{
  /**
   * The largest distance allowed between a constraint's target and where the morph puts
   * it, for GREEDY, as a fraction of the bounding-box diagonal of the constraints that move
   * (of all of them if none moves). Default 1e-4.
   */
  vtkSetMacro(BoundaryTolerance, double);
  vtkGetMacro(BoundaryTolerance, double);
  ///@}

  ///@{
  /**
   * After the last execution: the largest distance between a constraint's target and its
   * deformed position (world units), the tolerance it was held to, and how many centres
   * the fit used. Also in the output's field data.
   */
  vtkGetMacro(BoundaryError, double);
  vtkGetMacro(BoundaryToleranceUsed, double);
  vtkGetMacro(NumberOfCentresUsed, vtkIdType);
  ///@}

  ///@{
  /**
   * The kernel phi: TRIHARMONIC r^3 (default), BIHARMONIC r, THIN_PLATE r^2 log r,
   * GAUSSIAN exp(-(e r)^2), INVERSE_MULTIQUADRIC 1/sqrt(1 + (e r)^2), or WENDLAND
   * (1 - r/R)^4 (4 r/R + 1) for r < R. A binding parameter.
   */
  void SetKernel(int kernel);
  vtkGetMacro(Kernel, int);
  void SetKernelToTriharmonic() { this->SetKernel(TRIHARMONIC); }
  void SetKernelToBiharmonic() { this->SetKernel(BIHARMONIC); }
  void SetKernelToThinPlate() { this->SetKernel(THIN_PLATE); }
  void SetKernelToGaussian() { this->SetKernel(GAUSSIAN); }
  void SetKernelToInverseMultiquadric() { this->SetKernel(INVERSE_MULTIQUADRIC); }
  void SetKernelToWendland() { this->SetKernel(WENDLAND); }
  const char* GetKernelAsString() const;
  ///@}

  ///@{
  /**
   * The shape parameter e (1 / length) of the Gaussian and inverse multiquadric kernels.
   * Default 1.
   */
  void SetShapeParameter(double e);
  vtkGetMacro(ShapeParameter, double);
  ///@}

  ///@{
  /**
   * The support radius R of the Wendland kernel, in world units. Default 1.
   */
  void SetSupportRadius(double r);
  vtkGetMacro(SupportRadius, double);
  ///@}

  ///@{
  /**
   * Regularisation lambda >= 0 added to the kernel matrix's diagonal: 0 (default)
   * interpolates the targets exactly; larger values trade accuracy at the centres for a
   * smoother field.
   */
  void SetSmoothing(double lambda);
  vtkGetMacro(Smoothing, double);
  ///@}

  ///@{
  /**
   * Without port 2: the name of a 3-component point array on the rest centres (port 1)
   * holding their displacements. Empty or "None" (default): not used.
   */
  void SetDisplacementArray(const char* name);
  const char* GetDisplacementArray() const { return this->DisplacementArray.c_str(); }
  ///@}

  ///@{
  /**
   * Per-centre target overrides: centre `index` goes to (x, y, z). Applied after port 2 /
   * DisplacementArray. In ParaView this is a table.
   */
  void AddTargetOverride(int index, double x, double y, double z);
  /** The same with a floating-point index (rounded): the ParaView table's command. */
  void AddTargetOverrideRow(double index, double x, double y, double z);
  void ClearTargetOverrides();
  int GetNumberOfTargetOverrides() const { return static_cast<int>(this->TargetOverrides.size()); }
  ///@}

  ///@{
  /**
   * One handle dragged interactively: if HandleIndex >= 0 (default -1, none), centre
   * HandleIndex goes to HandleTarget. ParaView shows HandleTarget as a handle widget.
   */
  vtkSetMacro(HandleIndex, int);
  vtkGetMacro(HandleIndex, int);
  vtkSetVector3Macro(HandleTarget, double);
  vtkGetVector3Macro(HandleTarget, double);
  ///@}

  ///@{
  /**
   * Handle regions on the input: the name of an integer point array of the input whose
   * value 1 marks pinned points and 2 handle points (0: free). Empty or "None" (default):
   * centres come from port 1.
   */
  void SetConstraintArray(const char* name);
  const char* GetConstraintArray() const { return this->ConstraintArray.c_str(); }
  ///@}

  ///@{
  /**
   * With ConstraintArray: the rigid (or any affine) motion of the handle points (value 2):
   * HandleTransform (a row-major 4x4 matrix, default the identity) first, then a rotation
   * of HandleRotationAngle degrees (default 0) about HandleRotationAxis (default z)
   * through HandleRotationCentre (default the origin), then HandleTranslation (default 0).
   */
  void SetHandleTransform(const double m[16]);
  // (The 16-argument form: ParaView's 16-element property calls this one.)
  void SetHandleTransform(double m00, double m01, double m02, double m03, double m10, double m11,
    double m12, double m13, double m20, double m21, double m22, double m23, double m30, double m31,
    double m32, double m33);
  vtkGetVectorMacro(HandleTransform, double, 16);
  vtkSetMacro(HandleRotationAngle, double);
  vtkGetMacro(HandleRotationAngle, double);
  vtkSetVector3Macro(HandleRotationAxis, double);
  vtkGetVector3Macro(HandleRotationAxis, double);
  vtkSetVector3Macro(HandleRotationCentre, double);
  vtkGetVector3Macro(HandleRotationCentre, double);
  vtkSetVector3Macro(HandleTranslation, double);
  vtkGetVector3Macro(HandleTranslation, double);
  ///@}

  ///@{
  /**
   * With ConstraintArray: the name of a 3-component point array of the input holding the
   * displacements of the handle points (value 2), as a solver writes them; the handle
   * motion above is then not used. Pinned points (value 1) stay whatever it holds. Empty
   * or "None" (default): not used.
   */
  void SetConstraintDisplacementArray(const char* name);
  const char* GetConstraintDisplacementArray() const
  {
    return this->ConstraintDisplacementArray.c_str();
  }
  ///@}

  ///@{
  /**
   * The most centres a fit uses: DENSE fits a farthest-point sample of this many
   * constraints when there are more; GREEDY stops adding centres here. 4 to 10000
   * (clamped); default 5000 (the dense fit of 5000 centres takes 0.2 GiB and about a
   * second). A binding parameter.
   */
  void SetMaximumNumberOfCentres(int k);
  vtkGetMacro(MaximumNumberOfCentres, int);
  ///@}

protected:
  vtkRBFDeformation();
  ~vtkRBFDeformation() override;

  std::string ValidateParameters() override;
  // Fits Internal->Interpolant to Internal->Rest in the centres' scale-free frame.
  std::string FitInFrame();
  std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed) override;
  void AddOutputPointArrays(vtkPointSet* output) override;
  bool BindDependsOnInput() const override { return false; } // on the centres alone
  std::string ControlFromInput(vtkDataObject* input, vtkMultiProcessController* controller,
    vtkSmartPointer<vtkDataObject>& rest) override;
  std::vector<std::string> BindingControlArrays() const override;
  bool IsIdentity(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool IsIdentityMotion(vtkDataObject* rest, vtkDataObject* deformed) const;
  std::string Bind(vtkPointSet* input, vtkDataObject* rest) override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool HasAnalyticJacobian() const override { return true; }
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;

  int Kernel = TRIHARMONIC;
  double ShapeParameter = 1.0;
  double SupportRadius = 1.0;
  double Smoothing = 0.0;
  std::string DisplacementArray;
  std::vector<std::array<double, 4>> TargetOverrides;
  int HandleIndex = -1;
  double HandleTarget[3] = { 0, 0, 0 };
  std::string ConstraintArray;
  double HandleTranslation[3] = { 0, 0, 0 };
  int MaximumNumberOfCentres = 5000;
  int Method = AUTOMATIC;
  double BoundaryTolerance = 1e-4;
  double InverseDistanceExponents[2] = { 3.0, 5.0 };
  double InverseDistanceOpeningRatio = 0.3;
  bool BlendRotations = false;
  double HandleTransform[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  double HandleRotationAngle = 0.0;
  double HandleRotationAxis[3] = { 0, 0, 1 };
  double HandleRotationCentre[3] = { 0, 0, 0 };
  std::string ConstraintDisplacementArray;
  double BoundaryError = 0.0;
  double BoundaryToleranceUsed = 0.0;
  vtkIdType NumberOfCentresUsed = 0;

private:
  vtkRBFDeformation(const vtkRBFDeformation&) = delete;
  void operator=(const vtkRBFDeformation&) = delete;

  struct Internals;
  Internals* Internal;
};

#endif
