#include "vtkSkeletonPose.h"

#include "DeformArrayNames.h"

#include "Skinning.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"

#include <Eigen/Geometry>

#include <cmath>
#include <deque>
#include <map>
#include <sstream>

vtkStandardNewMacro(vtkSkeletonPose);

namespace
{
constexpr double Degree = M_PI / 180.0;

Eigen::Matrix3d Rotation(int mode, double a, double b, double c, double d)
{
  if (mode == vtkSkeletonPose::EULER_XYZ)
  {
    return (Eigen::AngleAxisd(c * Degree, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(b * Degree, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(a * Degree, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
  }
  const Eigen::Vector3d axis(a, b, c);
  if (!(axis.stableNorm() > 0) || d == 0)
  {
    return Eigen::Matrix3d::Identity();
  }
  return deform::AxisAngleRotation(axis.stableNormalized(), d * Degree);
}
// Why a rotation (a, b, c, d) cannot be used, or "": numbers that are not finite, or (axis
// and angle) a zero axis with a non-zero angle, which names no rotation.
std::string RotationProblem(int mode, double a, double b, double c, double d)
{
  std::ostringstream msg;
  const int count = mode == vtkSkeletonPose::EULER_XYZ ? 3 : 4;
  const double v[4] = { a, b, c, d };
  for (int i = 0; i < count; ++i)
  {
    if (!std::isfinite(v[i]))
    {
      msg << "has a non-finite number (" << v[i] << ")";
      return msg.str();
    }
  }
  if (mode == vtkSkeletonPose::AXIS_ANGLE && d != 0 && !(Eigen::Vector3d(a, b, c).stableNorm() > 0))
  {
    msg << "turns by " << d << " degrees about a zero axis, which names no rotation; give a "
        << "non-zero axis (or angle 0)";
    return msg.str();
  }
  return std::string();
}

// Why the skeleton cannot be posed (empty, or a joint with non-finite coordinates), or "".
std::string SkeletonProblem(vtkPolyData* input)
{
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return "vtkSkeletonPose: the skeleton (port 0) is empty.";
  }
  const vtkIdType nPoints = input->GetNumberOfPoints();
  for (vtkIdType i = 0; i < nPoints; ++i)
  {
    double x[3];
    input->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      std::ostringstream msg;
      msg << "vtkSkeletonPose: joint " << i << " of the skeleton has non-finite coordinates; "
          << "fix its points.";
      return msg.str();
    }
  }
  return std::string();
}

// The bones: 2-point line cells. Returns why the lines are not bones, or "".
std::string CollectBones(vtkPolyData* input, std::vector<std::array<vtkIdType, 2>>& bones)
{
  vtkNew<vtkIdList> ids;
  vtkCellArray* lines = input->GetLines();
  for (lines->InitTraversal(); lines->GetNextCell(ids);)
  {
    if (ids->GetNumberOfIds() != 2)
    {
      std::ostringstream msg;
      msg << "vtkSkeletonPose: line cell " << bones.size() << " has " << ids->GetNumberOfIds()
          << " points; give one 2-point line per bone (split polylines into segments).";
      return msg.str();
    }
    bones.push_back({ ids->GetId(0), ids->GetId(1) });
  }
  return std::string();
}

// The local rotations from the cell array `arrayName` of the skeleton (its line cells
// follow its nVerts vertex cells). Returns why they cannot be used, or "".
std::string RotationsFromCellArray(vtkPolyData* input, const std::string& arrayName, int mode,
  vtkIdType nVerts, std::vector<Eigen::Matrix3d>& local)
{
  const vtkIdType nb = static_cast<vtkIdType>(local.size());
  vtkDataArray* a = input->GetCellData()->GetArray(arrayName.c_str());
  const int need = mode == vtkSkeletonPose::AXIS_ANGLE ? 4 : 3;
  if (!a || a->GetNumberOfComponents() != need)
  {
    std::ostringstream msg;
    msg << "vtkSkeletonPose: the skeleton has no " << need << "-component cell array '" << arrayName
        << "' ("
        << (need == 4 ? "axis x, y, z, angle in degrees" : "Euler angles x, y, z in degrees")
        << ").";
    return msg.str();
  }
  for (vtkIdType k = 0; k < nb; ++k)
  {
    double v[4] = { 0, 0, 0, 0 };
    a->GetTuple(nVerts + k, v);
    const std::string problem = RotationProblem(mode, v[0], v[1], v[2], v[3]);
    if (!problem.empty())
    {
      std::ostringstream msg;
      msg << "vtkSkeletonPose: the rotation of bone " << k << " in the cell array '" << arrayName
          << "' " << problem << ".";
      return msg.str();
    }
    local[k] = Rotation(mode, v[0], v[1], v[2], v[3]);
  }
  return std::string();
}

// Sets the local rotation (a, b, c, d) of bone `bone`, given by `where` (a table row or a
// Bone Rotation). Returns why it cannot be used, or "".
std::string SetBoneRotation(int mode, double bone, double a, double b, double c, double d,
  const char* where, std::vector<Eigen::Matrix3d>& local)
{
  const vtkIdType nb = static_cast<vtkIdType>(local.size());
  if (!(bone >= 0 && bone < static_cast<double>(nb)) || bone != std::floor(bone))
  {
    std::ostringstream msg;
    msg << "vtkSkeletonPose: " << where << " names bone " << bone << " but the skeleton has " << nb
        << " bones (whole numbers 0 to " << nb - 1 << ").";
    return msg.str();
  }
  const long k = std::lround(bone);
  const std::string problem = RotationProblem(mode, a, b, c, d);
  if (!problem.empty())
  {
    std::ostringstream msg;
    msg << "vtkSkeletonPose: " << where << " for bone " << k << " " << problem << ".";
    return msg.str();
  }
  local[k] = Rotation(mode, a, b, c, d);
  return std::string();
}

// The local rotations from the rows of the rotation table. Returns why they cannot be
// used, or "".
std::string RotationsFromTable(vtkTable* table, int mode, std::vector<Eigen::Matrix3d>& local)
{
  const int need = mode == vtkSkeletonPose::AXIS_ANGLE ? 5 : 4;
  if (table->GetNumberOfColumns() < need)
  {
    std::ostringstream msg;
    msg << "vtkSkeletonPose: the rotation table has " << table->GetNumberOfColumns()
        << " columns; it needs " << need << " ("
        << (need == 5 ? "bone, axis x, y, z, angle in degrees"
                      : "bone, Euler angles x, y, z in degrees")
        << ").";
    return msg.str();
  }
  for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
  {
    double v[5] = { 0, 0, 0, 0, 0 };
    for (int c = 0; c < need; ++c)
    {
      v[c] = table->GetValue(r, c).ToDouble();
    }
    const std::string problem =
      SetBoneRotation(mode, v[0], v[1], v[2], v[3], v[4], "a row of the rotation table", local);
    if (!problem.empty())
    {
      return problem;
    }
  }
  return std::string();
}

// The tree of the bones, breadth first from the root joint.
struct BoneTree
{
  std::vector<vtkIdType> ReachedBy; // per joint, its bone: -2: not reached; -1: the root
  std::vector<vtkIdType> Start;     // per bone, its parent-side joint
  std::vector<vtkIdType> Order;     // the bones, parents first
};

// The tree, breadth first from the root: each bone's parent-side joint and parent. Returns
// why the bones are not a tree connected to the root, or "".
std::string BuildBoneTree(const std::vector<std::array<vtkIdType, 2>>& bones, vtkIdType nPoints,
  vtkIdType root, BoneTree& tree)
{
  const vtkIdType nb = static_cast<vtkIdType>(bones.size());
  std::multimap<vtkIdType, vtkIdType> bonesAt;
  for (vtkIdType k = 0; k < nb; ++k)
  {
    bonesAt.emplace(bones[k][0], k);
    bonesAt.emplace(bones[k][1], k);
  }
  if (bonesAt.find(root) == bonesAt.end())
  {
    std::ostringstream msg;
    msg << "vtkSkeletonPose: Root Joint " << root << " is not the end of any bone.";
    return msg.str();
  }
  std::vector<vtkIdType>& reachedBy = tree.ReachedBy;
  std::vector<vtkIdType>& start = tree.Start;
  std::vector<vtkIdType>& order = tree.Order;
  reachedBy.assign(nPoints, -2); // -2: not reached; -1: the root
  start.assign(nb, -1);
  order.clear();
  reachedBy[root] = -1;
  std::deque<vtkIdType> queue{ root };
  while (!queue.empty())
  {
    const vtkIdType joint = queue.front();
    queue.pop_front();
    auto range = bonesAt.equal_range(joint);
    for (auto it = range.first; it != range.second; ++it)
    {
      const vtkIdType k = it->second;
      if (start[k] >= 0 || reachedBy[joint] == k)
      {
        continue;
      }
      const vtkIdType other = bones[k][0] == joint ? bones[k][1] : bones[k][0];
      if (reachedBy[other] != -2)
      {
        std::ostringstream msg;
        msg << "vtkSkeletonPose: bone " << k << " closes a cycle (joint " << other
            << " is reached twice); the skeleton must be a tree.";
        return msg.str();
      }
      start[k] = joint;
      reachedBy[other] = k;
      order.push_back(k);
      queue.push_back(other);
    }
  }
  for (vtkIdType k = 0; k < nb; ++k)
  {
    if (start[k] < 0)
    {
      std::ostringstream msg;
      msg << "vtkSkeletonPose: bone " << k << " (points " << bones[k][0] << " to " << bones[k][1]
          << ") is not connected to Root Joint " << root << ".";
      return msg.str();
    }
  }
  return std::string();
}

// Forward kinematics, parents first: each bone's global transform, and the posed joints
// in `points`.
std::vector<Eigen::Affine3d> ForwardKinematics(vtkPolyData* input,
  const std::vector<std::array<vtkIdType, 2>>& bones, const std::vector<Eigen::Matrix3d>& local,
  const BoneTree& tree, vtkPoints* points)
{
  const vtkIdType nPoints = input->GetNumberOfPoints();
  const vtkIdType nb = static_cast<vtkIdType>(bones.size());
  const std::vector<vtkIdType>& reachedBy = tree.ReachedBy;
  const std::vector<vtkIdType>& start = tree.Start;
  std::vector<Eigen::Affine3d> global(nb, Eigen::Affine3d::Identity());
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(nPoints);
  for (vtkIdType i = 0; i < nPoints; ++i)
  {
    points->SetPoint(i, input->GetPoint(i));
  }
  for (vtkIdType k : tree.Order)
  {
    const vtkIdType a = start[k];
    double x[3];
    input->GetPoint(a, x);
    const Eigen::Vector3d pa(x[0], x[1], x[2]);
    Eigen::Affine3d about = Eigen::Affine3d::Identity();
    about.linear() = local[k];
    about.translation() = pa - local[k] * pa;
    const vtkIdType parent = reachedBy[a];
    global[k] = parent >= 0 ? global[parent] * about : about;
    const vtkIdType b = bones[k][0] == a ? bones[k][1] : bones[k][0];
    input->GetPoint(b, x);
    const Eigen::Vector3d moved = global[k] * Eigen::Vector3d(x[0], x[1], x[2]);
    points->SetPoint(b, moved.data());
  }
  return global;
}

// The output: the skeleton with the posed `points`, and the cell array BoneMatrix (each
// bone's global transform, row-major; the identity on the other cells).
void WritePose(vtkPolyData* input, vtkPolyData* output, vtkPoints* points,
  const std::vector<Eigen::Affine3d>& global, vtkIdType nVerts)
{
  const vtkIdType nb = static_cast<vtkIdType>(global.size());
  output->CopyStructure(input);
  output->SetPoints(points);
  output->GetPointData()->PassData(input->GetPointData());
  output->GetCellData()->PassData(input->GetCellData());
  output->GetFieldData()->PassData(input->GetFieldData());
  vtkNew<vtkDoubleArray> matrices;
  matrices->SetName("BoneMatrix");
  matrices->SetNumberOfComponents(16);
  matrices->SetNumberOfTuples(input->GetNumberOfCells());
  const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    matrices->SetTypedTuple(c, identity);
  }
  for (vtkIdType k = 0; k < nb; ++k)
  {
    double m[16];
    const Eigen::Matrix4d G = global[k].matrix();
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        m[4 * r + c] = G(r, c);
      }
    }
    matrices->SetTypedTuple(nVerts + k, m);
  }
  output->GetCellData()->AddArray(matrices);
}
} // namespace

vtkSkeletonPose::vtkSkeletonPose()
{
  this->SetNumberOfInputPorts(2);
}

void vtkSkeletonPose::SetRotationArrayName(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->RotationArrayName)
  {
    this->RotationArrayName = value;
    this->Modified();
  }
}

void vtkSkeletonPose::AddBoneRotation(double bone, double a, double b, double c, double d)
{
  this->Rotations.push_back({ bone, a, b, c, d });
  this->Modified();
}

void vtkSkeletonPose::ClearBoneRotations()
{
  if (!this->Rotations.empty())
  {
    this->Rotations.clear();
    this->Modified();
  }
}

int vtkSkeletonPose::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkTable");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkSkeletonPose::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // A skeleton is a control object: every rank poses the whole of it (and the whole table),
  // whatever piece is asked for, as the deformation filters request their controls.
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (int port = 0; port < 2; ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* info = inputVector[port]->GetInformationObject(c);
      info->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      info->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
  return 1;
}

int vtkSkeletonPose::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkTable* table = inputVector[1]->GetNumberOfInformationObjects() > 0
    ? vtkTable::GetData(inputVector[1], 0)
    : nullptr;
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  auto fail = [&](const std::string& message)
  {
    output->Initialize();
    vtkErrorMacro(<< message);
    return 1;
  };
  std::string problem = SkeletonProblem(input);
  if (!problem.empty())
  {
    return fail(problem);
  }
  const vtkIdType nPoints = input->GetNumberOfPoints();
  const vtkIdType nVerts = input->GetNumberOfVerts();

  // 1. The bones: 2-point line cells.
  std::vector<std::array<vtkIdType, 2>> bones;
  problem = CollectBones(input, bones);
  if (!problem.empty())
  {
    return fail(problem);
  }
  const vtkIdType nb = static_cast<vtkIdType>(bones.size());
  if (nb == 0)
  {
    return fail("vtkSkeletonPose: the skeleton has no line cells (bones).");
  }
  if (this->RootJoint < 0 || this->RootJoint >= nPoints)
  {
    std::ostringstream msg;
    msg << "vtkSkeletonPose: Root Joint " << this->RootJoint
        << " is not a point of the skeleton (0 to " << nPoints - 1 << ").";
    return fail(msg.str());
  }

  // 2. The local rotations: cell array, then table rows, then the list.
  std::vector<Eigen::Matrix3d> local(nb, Eigen::Matrix3d::Identity());
  if (!this->RotationArrayName.empty())
  {
    problem =
      RotationsFromCellArray(input, this->RotationArrayName, this->RotationMode, nVerts, local);
    if (!problem.empty())
    {
      return fail(problem);
    }
  }
  if (table)
  {
    problem = RotationsFromTable(table, this->RotationMode, local);
    if (!problem.empty())
    {
      return fail(problem);
    }
  }
  for (const auto& row : this->Rotations)
  {
    problem = SetBoneRotation(
      this->RotationMode, row[0], row[1], row[2], row[3], row[4], "a Bone Rotation", local);
    if (!problem.empty())
    {
      return fail(problem);
    }
  }

  // 3. The tree, breadth first from the root: each bone's parent-side joint and parent.
  BoneTree tree;
  problem = BuildBoneTree(bones, nPoints, this->RootJoint, tree);
  if (!problem.empty())
  {
    return fail(problem);
  }

  // 4. Forward kinematics, parents first.
  vtkNew<vtkPoints> points;
  const std::vector<Eigen::Affine3d> global = ForwardKinematics(input, bones, local, tree, points);
  WritePose(input, output, points, global, nVerts);
  return 1;
}

void vtkSkeletonPose::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RootJoint: " << this->RootJoint << "\n";
  os << indent << "RotationMode: " << (this->RotationMode == AXIS_ANGLE ? "AxisAngle" : "EulerXYZ")
     << "\n";
  os << indent << "RotationArrayName: " << this->RotationArrayName << "\n";
  os << indent << "BoneRotations: " << this->Rotations.size() << "\n";
}
