/**
 * @class   vtkSkinningDeformation
 * @brief   Skinning: linear blend (LBS), dual-quaternion (DQS) or blended skinning of a
 *          dataset by point, bone, cage and region handles, with per-point weights.
 *
 * Port 0: the dataset, with a point array of weights (WeightsArrayName, default
 * `SkinningWeights`, what vtkSkinningWeights makes): one component per handle, in the
 * handle order of the handle polydata (point handles, bones, cage vertices, regions; see
 * vtkSkinningWeights). If the components are named, the names must be the handle names
 * ("point 3", "bone 0", "cage vertex 5", "region 2"). Port 1: the handles at rest (a
 * vtkPolyData: vertex cells = point handles, or region samples with the point array
 * `RegionId` >= 0; lines = bones; polygons = a cage). Port 2: the same polydata posed
 * (moved points, the same cells).
 *
 * Each handle's transform, rest -> posed:
 * - point handle: the translation of its point; or, if the posed handles have the
 *   16-component point array PointMatrixArrayName, that row-major 4x4 (x' = M x).
 * - bone: the rigid motion taking the rest bone to the posed bone (the rotation of least
 *   angle between the bone axes, about the rest start joint, which goes to the posed
 *   one), then a roll about the posed axis by the cell array BoneRollArrayName (radians,
 *   one value per line cell, for every bone of that cell), if present on the posed
 *   handles. A 16-component cell array BoneMatrixArrayName (row-major world 4x4 maps,
 *   what vtkSkeletonPose makes) overrides both. A bone's length change is ignored.
 * - cage vertex (CageTransform): Translation of the vertex; or the Rigid (Kabsch) or
 *   Affine (least-squares) fit of its one-ring edges (and vertex normal), anchored so
 *   that the vertex goes exactly to its posed position.
 * - region (RegionTransform): Translation of the samples' centroid, or the Rigid (Kabsch,
 *   reflection fixed) or Affine (least squares; needs 4 non-coplanar samples) best fit of
 *   its `RegionId` samples rest -> posed.
 *
 * Method: Linear (x' = sum w_j T_j x), DualQuaternion (Kavan, Collins, Žára and
 * O'Sullivan 2007: the rigid parts blended as dual quaternions with the antipodality fix
 * against the point's largest weight; a scale/shear part S_j of a handle (polar
 * decomposition A_j = R_j S_j) is blended linearly and applied first: x' = DQB(S x)), or
 * Blended: per point, (1 - alpha) LBS + alpha DQS with alpha from the point array
 * BlendArrayName of the input (0 = LBS .. 1 = DQS, clamped), or BlendFactor where that
 * array is not named.
 *
 * Bind (when the input, the rest handles or a binding parameter change): the handles are
 * read, the weights checked and made sparse (per point the weights with
 * |w| > WeightThreshold), so evaluation costs O(non-zeros per point). Evaluation is
 * threaded (vtkSMPTools) with an analytic Jacobian: the blended linear part (sum_j w_j
 * A_j for LBS, the blended rotation times the blended stretch for DQS), the weight
 * gradients neglected as is standard; normals are hence carried by the blended rotation.
 *
 * Positions that are not bound points (the base class maps cell centres for cell
 * normals/vectors) take the weights of the nearest bound input point.
 *
 * The math is in deform::SkinPoints (Deform::Core, Skinning.h).
 */

#ifndef vtkSkinningDeformation_h
#define vtkSkinningDeformation_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkDeformationFilter.h"

#include <string> // for array names

class DEFORMFILTERS_EXPORT vtkSkinningDeformation : public vtkDeformationFilter
{
public:
  static vtkSkinningDeformation* New();
  vtkTypeMacro(vtkSkinningDeformation, vtkDeformationFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Methods
  {
    LINEAR = 0,
    DUAL_QUATERNION = 1,
    BLENDED = 2
  };

  enum FitModes
  {
    TRANSLATION = 0,
    RIGID = 1,
    AFFINE = 2
  };

  ///@{
  /** The skinning method: LINEAR (default), DUAL_QUATERNION or BLENDED. */
  vtkSetClampMacro(Method, int, LINEAR, BLENDED);
  vtkGetMacro(Method, int);
  void SetMethodToLinear() { this->SetMethod(LINEAR); }
  void SetMethodToDualQuaternion() { this->SetMethod(DUAL_QUATERNION); }
  void SetMethodToBlended() { this->SetMethod(BLENDED); }
  const char* GetMethodAsString() const;
  ///@}

  ///@{
  /** The input's point array of weights. Default "SkinningWeights". A binding parameter. */
  void SetWeightsArrayName(const char* name);
  const char* GetWeightsArrayName() const { return this->WeightsArrayName.c_str(); }
  ///@}

  ///@{
  /**
   * Weights with |w| <= WeightThreshold are dropped at bind (not renormalised). Default 0:
   * every non-zero weight is kept. A binding parameter.
   */
  void SetWeightThreshold(double threshold);
  vtkGetMacro(WeightThreshold, double);
  ///@}

  ///@{
  /**
   * Blended: the input's 1-component point array of alpha (0 = LBS, 1 = DQS). Empty or
   * "None" (default): BlendFactor for every point. A binding parameter.
   */
  void SetBlendArrayName(const char* name);
  const char* GetBlendArrayName() const { return this->BlendArrayName.c_str(); }
  ///@}

  ///@{
  /** Blended without a BlendArrayName: alpha for every point. Default 0.5. */
  vtkSetClampMacro(BlendFactor, double, 0.0, 1.0);
  vtkGetMacro(BlendFactor, double);
  ///@}

  ///@{
  /** How region handles get their transform: TRANSLATION, RIGID (default) or AFFINE. */
  vtkSetClampMacro(RegionTransform, int, TRANSLATION, AFFINE);
  vtkGetMacro(RegionTransform, int);
  ///@}

  ///@{
  /** How cage vertices get their transform: TRANSLATION, RIGID (default) or AFFINE. */
  vtkSetClampMacro(CageTransform, int, TRANSLATION, AFFINE);
  vtkGetMacro(CageTransform, int);
  ///@}

  ///@{
  /**
   * Cell array (1 component, radians) of the posed handles: the roll of each line cell's
   * bones about their axis. Default "BoneRoll"; used when present.
   */
  vtkSetStdStringFromCharMacro(BoneRollArrayName);
  vtkGetCharFromStdStringMacro(BoneRollArrayName);
  ///@}

  ///@{
  /**
   * Cell array (16 components, row-major 4x4, x' = M x) of the posed handles: each line
   * cell's bone transform, overriding the endpoints and the roll. Default "BoneMatrix"
   * (what vtkSkeletonPose makes); used when present.
   */
  vtkSetStdStringFromCharMacro(BoneMatrixArrayName);
  vtkGetCharFromStdStringMacro(BoneMatrixArrayName);
  ///@}

  ///@{
  /**
   * Point array (16 components, row-major 4x4) of the posed handles: point handles'
   * transforms, instead of their translation. Default "PointMatrix"; used when present.
   */
  vtkSetStdStringFromCharMacro(PointMatrixArrayName);
  vtkGetCharFromStdStringMacro(PointMatrixArrayName);
  ///@}

  /** After a bind: number of handles, and of non-zero weights kept (all points). */
  int GetNumberOfHandles() const;
  vtkIdType GetNumberOfNonZeroWeights() const;
  /** After a bind: the largest number of influences of one point. */
  int GetMaximumInfluences() const;

protected:
  vtkSkinningDeformation();
  ~vtkSkinningDeformation() override;

  std::string ValidateParameters() override;
  std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed) override;
  std::string Bind(vtkPointSet* input, vtkDataObject* rest) override;
  std::vector<std::string> BindingInputArrays() const override;
  std::shared_ptr<Binding> GetCurrentBinding() const override;
  void SetCurrentBinding(const std::shared_ptr<Binding>& binding) override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  bool HasAnalyticJacobian() const override { return true; }
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;
  void EvaluateBoundPoints(
    vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const override;

  int Method = LINEAR;
  std::string WeightsArrayName = "SkinningWeights";
  double WeightThreshold = 0.0;
  std::string BlendArrayName;
  double BlendFactor = 0.5;
  int RegionTransform = RIGID;
  int CageTransform = RIGID;
  std::string BoneRollArrayName = "BoneRoll";
  std::string BoneMatrixArrayName = "BoneMatrix";
  std::string PointMatrixArrayName = "PointMatrix";

private:
  vtkSkinningDeformation(const vtkSkinningDeformation&) = delete;
  void operator=(const vtkSkinningDeformation&) = delete;

  struct Internals;
  Internals* Internal;
};

#endif
