/**
 * @class   vtkSkeletonPose
 * @brief   Forward kinematics: poses a rest skeleton (polydata lines) from per-bone
 *          rotations, for vtkSkinningDeformation.
 *
 * Port 0: the rest skeleton, a vtkPolyData whose line cells are bones (two points each;
 * split polylines first) and whose points are joints, forming a tree rooted at RootJoint
 * (every bone reachable from it, no cycles). Port 1 (optional): a vtkTable of rotations,
 * one row per posed bone, read by column position:
 * - RotationMode AXIS_ANGLE: bone index, axis x, y, z, angle (degrees);
 * - RotationMode EULER_XYZ: bone index, angles about x, y, z (degrees), applied in that
 *   order about the fixed rest axes: R = Rz Ry Rx.
 * Rotations also come from the cell array RotationArrayName of the skeleton (4 components
 * axis + angle, or 3 Euler angles, per RotationMode) and from the BoneRotation list (the
 * ParaView property); later sources override earlier ones: cell array, table, list.
 * Bone index k is the k-th line cell. A bone without a rotation keeps its rest orientation
 * relative to its parent.
 *
 * Each rotation is local: expressed in the rest pose's world axes about the bone's joint
 * nearer the root (a). The global motion of bone k with parent bone p (the bone that
 * reaches a) is G_k = G_p * T(a) R_k T(-a); root bones have G_k = T(a) R_k T(-a). The
 * posed skeleton has the same points (the joint a bone leads to moved by its G_k; the root
 * stays), the same cells and arrays, plus the cell array `BoneMatrix` (16 components,
 * row-major G_k, identity for cells that are not bones), which vtkSkinningDeformation
 * uses as the bones' transforms, so a twist about a bone's own axis (which moves no joint)
 * is carried.
 */

#ifndef vtkSkeletonPose_h
#define vtkSkeletonPose_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <array>  // for the rotation list
#include <string> // for RotationArrayName
#include <vector> // for the rotation list

class DEFORMFILTERS_EXPORT vtkSkeletonPose : public vtkPolyDataAlgorithm
{
public:
  static vtkSkeletonPose* New();
  vtkTypeMacro(vtkSkeletonPose, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum RotationModes
  {
    AXIS_ANGLE = 0,
    EULER_XYZ = 1
  };

  ///@{
  /** The joint (point id) at the root of the tree. Default 0. */
  vtkSetMacro(RootJoint, vtkIdType);
  vtkGetMacro(RootJoint, vtkIdType);
  ///@}

  ///@{
  /** How rotations are written: AXIS_ANGLE (default) or EULER_XYZ, in degrees. */
  vtkSetClampMacro(RotationMode, int, AXIS_ANGLE, EULER_XYZ);
  vtkGetMacro(RotationMode, int);
  ///@}

  ///@{
  /** A cell array of the skeleton with per-bone rotations. Default empty: none. */
  void SetRotationArrayName(const char* name);
  const char* GetRotationArrayName() const { return this->RotationArrayName.c_str(); }
  ///@}

  ///@{
  /**
   * The rotation list: bone, then axis x, y, z and angle (AXIS_ANGLE) or the three Euler
   * angles and an unused value (EULER_XYZ), degrees.
   */
  void AddBoneRotation(double bone, double a, double b, double c, double d);
  void ClearBoneRotations();
  int GetNumberOfBoneRotations() const { return static_cast<int>(this->Rotations.size()); }
  ///@}

protected:
  vtkSkeletonPose();
  ~vtkSkeletonPose() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkIdType RootJoint = 0;
  int RotationMode = AXIS_ANGLE;
  std::string RotationArrayName;
  std::vector<std::array<double, 5>> Rotations;

private:
  vtkSkeletonPose(const vtkSkeletonPose&) = delete;
  void operator=(const vtkSkeletonPose&) = delete;
};

#endif
