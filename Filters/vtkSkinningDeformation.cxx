#include "vtkSkinningDeformation.h"

#include "DeformArrayNames.h"

#include "DeformSkinningHandles.h"
#include "Skinning.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStaticPointLocator.h"

#include <Eigen/Dense>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkSkinningDeformation);

namespace
{
// What a bind read from one input: each point's sparse weights (and blend factor), and the
// points themselves for the nearest-point look-up of arbitrary positions (cell centres).
struct SkinningBinding : vtkDeformationFilter::Binding
{
  int Handles = 0;                       // handle count at the bind
  deform::SparseSkinningWeights Weights; // per bound point
  std::vector<double> Alpha;             // Blended with an array: per bound point
  vtkSmartPointer<vtkPolyData> Points;
  vtkSmartPointer<vtkStaticPointLocator> Locator; // built on first use
  std::once_flag LocatorOnce;

  std::size_t GetMemorySize() const override
  {
    return this->Weights.Value.size() * sizeof(this->Weights.Value[0]) +
      this->Weights.Index.size() * sizeof(this->Weights.Index[0]) +
      this->Weights.Start.size() * sizeof(this->Weights.Start[0]) +
      this->Alpha.size() * sizeof(double) +
      (this->Points ? static_cast<std::size_t>(this->Points->GetActualMemorySize()) * 1024 : 0);
  }
};
} // namespace

struct vtkSkinningDeformation::Internals
{
  deform::SkinningHandles Handles;       // read from the rest handles (every execution)
  deform::SkinningTransforms Transforms; // per execution
  deform::SkinningMethod Method = deform::SkinningMethod::Linear;
  double DefaultAlpha = 0.5;
  std::shared_ptr<SkinningBinding> Bound =
    std::make_shared<SkinningBinding>(); // the block evaluated
};

namespace
{
Eigen::Vector3d Point(vtkPointSet* ps, vtkIdType id)
{
  double x[3];
  ps->GetPoint(id, x);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

// The line cell of each bone (in handle order), for the per-cell roll/matrix arrays.
std::vector<vtkIdType> BoneCells(vtkPolyData* handles)
{
  std::vector<vtkIdType> cells;
  const vtkIdType firstLine = handles->GetNumberOfVerts();
  vtkCellArray* lines = handles->GetLines();
  vtkNew<vtkIdList> ids;
  vtkIdType c = 0;
  for (lines->InitTraversal(); lines->GetNextCell(ids); ++c)
  {
    for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      cells.push_back(firstLine + c);
    }
  }
  return cells;
}

// An optional per-handle array of the posed handles: the array `name` of `attributes`, used
// when present, and then it must fit (components, `tuples` tuples, finite values). Returns
// nullptr where it is absent, or where `problem` is set (before, or here with the reason).
vtkDataArray* OptionalPosedArray(const char* className, vtkDataSetAttributes* attributes,
  const std::string& name, int components, vtkIdType tuples, const char* what, std::string& problem)
{
  vtkDataArray* a = name.empty() ? nullptr : attributes->GetArray(name.c_str());
  if (a && problem.empty() &&
    (a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != tuples))
  {
    std::ostringstream m;
    m << className << ": the posed handles' " << what << " array '" << name << "' has "
      << a->GetNumberOfComponents() << " components and " << a->GetNumberOfTuples()
      << " tuples; it needs " << components << " components and " << tuples
      << " tuples (rename it, or clear the array name to ignore it).";
    problem = m.str();
  }
  for (vtkIdType i = 0; a && problem.empty() && i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      if (!std::isfinite(a->GetComponent(i, c)))
      {
        std::ostringstream m;
        m << className << ": the posed handles' " << what << " array '" << name
          << "' has a non-finite value at tuple " << i << "; fix it, or clear the array "
          << "name to ignore it.";
        problem = m.str();
        break;
      }
    }
  }
  return problem.empty() ? a : nullptr;
}

using CageRings = std::map<vtkIdType, std::set<vtkIdType>>;
using CageNormals = std::map<vtkIdType, std::pair<Eigen::Vector3d, Eigen::Vector3d>>;

// The one-ring of each cage vertex, and the sums of its triangles' rest and posed normals.
void CageOneRings(const deform::SkinningHandles& handles, vtkPolyData* R, vtkPolyData* P,
  CageRings& rings, CageNormals& normals)
{
  for (const auto& t : handles.CageTriangles)
  {
    const Eigen::Vector3d a = Point(R, t[0]), b = Point(R, t[1]), c = Point(R, t[2]);
    const Eigen::Vector3d pa = Point(P, t[0]), pb = Point(P, t[1]), pc = Point(P, t[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const Eigen::Vector3d pn = (pb - pa).cross(pc - pa);
    for (int k = 0; k < 3; ++k)
    {
      rings[t[k]].insert(t[(k + 1) % 3]);
      rings[t[k]].insert(t[(k + 2) % 3]);
      auto it = normals.find(t[k]);
      if (it == normals.end())
      {
        it = normals
               .emplace(t[k],
                 std::make_pair(Eigen::Vector3d::Zero().eval(), Eigen::Vector3d::Zero().eval()))
               .first;
      }
      auto& nn = it->second;
      nn.first += n;
      nn.second += pn;
    }
  }
}

// What the handles' maps are made from: the rest (R) and posed (P) handles, the posed
// handles' optional arrays, the line cell of each bone, the cage one-rings and the filter's
// settings.
struct PoseInputs
{
  vtkPolyData* R = nullptr;
  vtkPolyData* P = nullptr;
  vtkDataArray* PointMatrix = nullptr;
  vtkDataArray* BoneMatrix = nullptr;
  vtkDataArray* BoneRoll = nullptr;
  std::vector<vtkIdType> BoneCellIds;
  CageRings Rings;
  CageNormals Normals;
  int CageTransform = vtkSkinningDeformation::RIGID;
  int RegionTransform = vtkSkinningDeformation::RIGID;
  std::string BoneMatrixArrayName;
};

// A point handle's map: its 4x4 of the point matrix array, or its point's translation.
void PointHandleMap(const PoseInputs& in, const deform::SkinningHandle& h, deform::AffineMap& map)
{
  double m16[16];
  if (in.PointMatrix)
  {
    in.PointMatrix->GetTuple(h.A, m16);
    map = deform::AffineMap::FromRowMajor4x4(m16);
  }
  else
  {
    map.t = Point(in.P, h.A) - Point(in.R, h.A);
  }
}

// Bone `bone`'s map: its 4x4 of the bone matrix array, or the motion of its joints (and its
// roll). False, with the reason in msg, where its posed joints coincide.
bool BoneHandleMap(const PoseInputs& in, const deform::SkinningHandle& h, int bone,
  deform::AffineMap& map, std::ostream& msg)
{
  const vtkIdType cell = in.BoneCellIds[bone];
  if (in.BoneMatrix)
  {
    double m16[16];
    in.BoneMatrix->GetTuple(cell, m16);
    map = deform::AffineMap::FromRowMajor4x4(m16);
    return true;
  }
  const Eigen::Vector3d pa = Point(in.P, h.A), pb = Point(in.P, h.B);
  if (!((pb - pa).norm() > 1e-9 * (Point(in.R, h.B) - Point(in.R, h.A)).norm()))
  {
    msg << "posed bone " << bone << " (points " << h.A << " to " << h.B
        << ") has zero length; its direction is undefined. Keep its joints apart, or "
           "give the bone's transform in the cell array '"
        << in.BoneMatrixArrayName << "'.";
    return false;
  }
  const double roll = in.BoneRoll ? in.BoneRoll->GetComponent(cell, 0) : 0.0;
  map = deform::BoneMotion(Point(in.R, h.A), Point(in.R, h.B), pa, pb, roll);
  return true;
}

// A cage vertex's map: its translation, or the fit (rigid or affine) of its one-ring.
void CageVertexMap(PoseInputs& in, const deform::SkinningHandle& h, deform::AffineMap& map)
{
  const Eigen::Vector3d v = Point(in.R, h.A), pv = Point(in.P, h.A);
  if (in.CageTransform == vtkSkinningDeformation::TRANSLATION)
  {
    map.t = pv - v;
    return;
  }
  const std::set<vtkIdType>& ring = in.Rings[h.A];
  Eigen::MatrixX3d X(ring.size(), 3), Y(ring.size(), 3);
  Eigen::Index r = 0;
  for (vtkIdType id : ring)
  {
    X.row(r) = Point(in.R, id).transpose();
    Y.row(r++) = Point(in.P, id).transpose();
  }
  map = deform::FitOneRing(v, pv, X, Y, in.Normals[h.A].first, in.Normals[h.A].second,
    in.CageTransform == vtkSkinningDeformation::AFFINE);
}

// A region's map, fitted to its samples (translation, rigid or affine). False, with the
// reason in msg, where it has no samples or an affine fit is undetermined.
bool RegionHandleMap(
  const PoseInputs& in, const deform::SkinningHandle& h, deform::AffineMap& map, std::ostream& msg)
{
  const vtkIdType k = static_cast<vtkIdType>(h.Samples.size());
  if (k == 0)
  {
    msg << "region " << h.Region << " has no samples in the handles (points with "
        << deform::RegionIdArrayName << " = " << h.Region << "); its transform cannot be fitted.";
    return false;
  }
  Eigen::MatrixX3d X(k, 3), Y(k, 3);
  for (vtkIdType s = 0; s < k; ++s)
  {
    X.row(s) = Point(in.R, h.Samples[s]).transpose();
    Y.row(s) = Point(in.P, h.Samples[s]).transpose();
  }
  if (in.RegionTransform == vtkSkinningDeformation::TRANSLATION)
  {
    map.t = (Y.colwise().mean() - X.colwise().mean()).transpose();
  }
  else if (in.RegionTransform == vtkSkinningDeformation::RIGID)
  {
    map = deform::FitRigid(X, Y);
  }
  else if (!deform::FitAffine(X, Y, map))
  {
    msg << "region " << h.Region << " has " << k
        << " samples that do not span 3D (fewer than 4, or coplanar): an affine fit is "
           "undetermined. Use Region Transform Rigid, or add samples.";
    return false;
  }
  return true;
}
} // namespace

vtkSkinningDeformation::vtkSkinningDeformation()
  : Internal(new Internals)
{
  this->SetControlPorts("vtkPolyData");
}

vtkSkinningDeformation::~vtkSkinningDeformation()
{
  delete this->Internal;
}

void vtkSkinningDeformation::SetWeightsArrayName(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->WeightsArrayName)
  {
    this->WeightsArrayName = value;
    this->BindingParametersModified();
  }
}

void vtkSkinningDeformation::SetBlendArrayName(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->BlendArrayName)
  {
    this->BlendArrayName = value;
    this->BindingParametersModified();
  }
}

void vtkSkinningDeformation::SetWeightThreshold(double threshold)
{
  threshold = threshold < 0 ? 0 : threshold; // (NaN stays NaN: refused when binding)
  if (threshold != this->WeightThreshold)
  {
    this->WeightThreshold = threshold;
    this->BindingParametersModified();
  }
}

std::string vtkSkinningDeformation::ValidateParameters()
{
  if (!std::isfinite(this->WeightThreshold) || !std::isfinite(this->BlendFactor))
  {
    std::ostringstream msg;
    msg << this->GetClassName() << ": Weight Threshold (" << this->WeightThreshold
        << ") and Blend Factor (" << this->BlendFactor << ") must be finite numbers.";
    return msg.str();
  }
  return std::string();
}

const char* vtkSkinningDeformation::GetMethodAsString() const
{
  static const char* names[] = { "Linear", "DualQuaternion", "Blended" };
  return names[this->Method];
}

int vtkSkinningDeformation::GetNumberOfHandles() const
{
  return this->Internal->Bound->Handles;
}

vtkIdType vtkSkinningDeformation::GetNumberOfNonZeroWeights() const
{
  return static_cast<vtkIdType>(this->Internal->Bound->Weights.NumberOfNonZeros());
}

int vtkSkinningDeformation::GetMaximumInfluences() const
{
  return this->Internal->Bound->Weights.MaximumInfluences;
}

std::vector<std::string> vtkSkinningDeformation::BindingInputArrays() const
{
  std::vector<std::string> arrays{ this->WeightsArrayName };
  if (!this->BlendArrayName.empty())
  {
    arrays.push_back(this->BlendArrayName);
  }
  return arrays;
}

std::shared_ptr<vtkDeformationFilter::Binding> vtkSkinningDeformation::GetCurrentBinding() const
{
  return this->Internal->Bound;
}

void vtkSkinningDeformation::SetCurrentBinding(const std::shared_ptr<Binding>& binding)
{
  if (auto bound = std::dynamic_pointer_cast<SkinningBinding>(binding))
  {
    this->Internal->Bound = bound;
  }
}

//------------------------------------------------------------------------------
std::string vtkSkinningDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  auto* restHandles = vtkPolyData::SafeDownCast(rest);
  std::string problem =
    deform::ExtractSkinningHandles(restHandles, nullptr, this->Internal->Handles);
  if (!problem.empty())
  {
    return std::string(this->GetClassName()) + ": the rest handles (port 1): " + problem;
  }
  auto* posed = vtkPolyData::SafeDownCast(deformed);
  if (!posed)
  {
    return std::string();
  }
  // The base compared the counts; the cells must be the same too.
  const vtkIdType nc = restHandles->GetNumberOfCells();
  vtkNew<vtkIdList> a;
  vtkNew<vtkIdList> b;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    restHandles->GetCellPoints(c, a);
    posed->GetCellPoints(c, b);
    bool same = restHandles->GetCellType(c) == posed->GetCellType(c) &&
      a->GetNumberOfIds() == b->GetNumberOfIds();
    for (vtkIdType k = 0; same && k < a->GetNumberOfIds(); ++k)
    {
      same = a->GetId(k) == b->GetId(k);
    }
    if (!same)
    {
      std::ostringstream msg;
      msg << this->GetClassName() << ": the posed handles (port 2) differ from the rest handles "
          << "(port 1) in cell " << c
          << "; the posed handles must be the rest handles with moved points (same cells).";
      return msg.str();
    }
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkSkinningDeformation::Bind(vtkPointSet* input, vtkDataObject*)
{
  Internals& I = *this->Internal;
  const deform::SkinningHandles& H = I.Handles;
  const int m = static_cast<int>(H.Handles.size());
  std::ostringstream msg;
  msg << this->GetClassName() << ": ";
  vtkDataArray* weights = this->WeightsArrayName.empty()
    ? nullptr
    : input->GetPointData()->GetArray(this->WeightsArrayName.c_str());
  if (!weights)
  {
    msg << "the input has no point array '" << this->WeightsArrayName
        << "' of weights; compute it with Skinning Weights, or name the input's weights array "
           "(one component per handle).";
    return msg.str();
  }
  if (weights->GetNumberOfComponents() != m)
  {
    msg << "the weights array '" << this->WeightsArrayName << "' has "
        << weights->GetNumberOfComponents() << " components but the handles have " << m
        << " handles (" << H.Count(deform::SkinningHandleKind::Point) << " points, "
        << H.Count(deform::SkinningHandleKind::Bone) << " bones, "
        << H.Count(deform::SkinningHandleKind::CageVertex) << " cage vertices, "
        << H.Count(deform::SkinningHandleKind::Region)
        << " regions); compute the weights for these handles.";
    return msg.str();
  }
  bool named = false;
  for (int j = 0; j < m; ++j)
  {
    named |= weights->GetComponentName(j) != nullptr;
  }
  for (int j = 0; named && j < m; ++j)
  {
    const char* name = weights->GetComponentName(j);
    if (!name || H.Handles[j].Name != name)
    {
      msg << "component " << j << " of the weights array '" << this->WeightsArrayName
          << "' is named '" << (name ? name : "") << "' but handle " << j << " is '"
          << H.Handles[j].Name
          << "'; the weights were computed for other handles (or in another order).";
      return msg.str();
    }
  }
  vtkDataArray* alpha = nullptr;
  if (!this->BlendArrayName.empty())
  {
    alpha = input->GetPointData()->GetArray(this->BlendArrayName.c_str());
    if (!alpha || alpha->GetNumberOfComponents() != 1)
    {
      msg << "the input has no 1-component point array '" << this->BlendArrayName
          << "' for the blend (0 = linear .. 1 = dual quaternion); name one, or clear Blend "
             "Array Name to use Blend Factor everywhere.";
      return msg.str();
    }
  }

  // A new binding for this input (the previous one may still serve another block).
  I.Bound = std::make_shared<SkinningBinding>();
  SkinningBinding& B = *I.Bound;
  const vtkIdType n = input->GetNumberOfPoints();
  B.Weights.Clear(m);
  B.Weights.Start.reserve(n + 1);
  std::vector<double> row(m);
  vtkIdType weightless = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    weights->GetTuple(i, row.data());
    for (int j = 0; j < m; ++j)
    {
      if (!std::isfinite(row[j]))
      {
        msg << "the weights array '" << this->WeightsArrayName << "' has a non-finite value ("
            << row[j] << ") at point " << i << ", handle " << j << "; recompute the weights.";
        return msg.str();
      }
    }
    B.Weights.AppendDenseRow(row.data(), this->WeightThreshold);
    weightless += B.Weights.Start[i + 1] == B.Weights.Start[i] ? 1 : 0;
    if ((i & 0xffff) == 0)
    {
      this->UpdateBindProgress(static_cast<double>(i) / n);
    }
  }
  if (alpha)
  {
    B.Alpha.resize(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      B.Alpha[i] = alpha->GetComponent(i, 0);
      if (!std::isfinite(B.Alpha[i]))
      {
        msg << "the blend array '" << this->BlendArrayName << "' has a non-finite value ("
            << B.Alpha[i] << ") at point " << i << "; give values from 0 (linear) to 1 (dual "
            << "quaternion).";
        return msg.str();
      }
    }
  }
  if (weightless > 0)
  {
    vtkWarningMacro(<< weightless << " of " << n << " points have no weight above Weight "
                    << "Threshold (" << this->WeightThreshold << ") in '" << this->WeightsArrayName
                    << "'; they stay at their rest positions.");
  }
  B.Handles = m;

  // Kept for the nearest-point look-up of arbitrary positions (built on first use).
  B.Points = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->DeepCopy(input->GetPoints());
  B.Points->SetPoints(points);
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkSkinningDeformation::PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed)
{
  Internals& I = *this->Internal;
  auto* R = vtkPolyData::SafeDownCast(rest);
  auto* P = vtkPolyData::SafeDownCast(deformed);
  const auto& handles = I.Handles.Handles;
  std::ostringstream msg;
  msg << this->GetClassName() << ": ";
  if (static_cast<int>(handles.size()) != I.Bound->Handles)
  {
    msg << "the handles changed from " << I.Bound->Handles << " to " << handles.size()
        << " since the weights were bound (a changed RegionId array?); modify the input to bind "
           "again.";
    return msg.str();
  }
  I.Method = static_cast<deform::SkinningMethod>(this->Method);
  I.DefaultAlpha = this->BlendFactor;

  // The optional per-handle arrays of the posed handles: used when present, and then
  // they must fit (components, one tuple per point or cell).
  PoseInputs in;
  in.R = R;
  in.P = P;
  in.CageTransform = this->CageTransform;
  in.RegionTransform = this->RegionTransform;
  in.BoneMatrixArrayName = this->BoneMatrixArrayName;
  std::string problem;
  in.PointMatrix = OptionalPosedArray(this->GetClassName(), P->GetPointData(),
    this->PointMatrixArrayName, 16, P->GetNumberOfPoints(), "point", problem);
  in.BoneMatrix = OptionalPosedArray(this->GetClassName(), P->GetCellData(),
    this->BoneMatrixArrayName, 16, P->GetNumberOfCells(), "cell", problem);
  in.BoneRoll = OptionalPosedArray(this->GetClassName(), P->GetCellData(), this->BoneRollArrayName,
    1, P->GetNumberOfCells(), "cell", problem);
  if (!problem.empty())
  {
    return problem;
  }
  in.BoneCellIds = BoneCells(P);

  // Cage one-rings.
  if (this->CageTransform != TRANSLATION)
  {
    CageOneRings(I.Handles, R, P, in.Rings, in.Normals);
  }

  std::vector<deform::AffineMap> maps(handles.size());
  int bone = 0;
  for (std::size_t j = 0; j < handles.size(); ++j)
  {
    const deform::SkinningHandle& h = handles[j];
    deform::AffineMap& map = maps[j];
    switch (h.Kind)
    {
      case deform::SkinningHandleKind::Point:
        PointHandleMap(in, h, map);
        break;
      case deform::SkinningHandleKind::Bone:
        if (!BoneHandleMap(in, h, bone++, map, msg))
        {
          return msg.str();
        }
        break;
      case deform::SkinningHandleKind::CageVertex:
        CageVertexMap(in, h, map);
        break;
      case deform::SkinningHandleKind::Region:
        if (!RegionHandleMap(in, h, map, msg))
        {
          return msg.str();
        }
        break;
    }
  }
  const std::string warning = I.Transforms.Set(maps);
  if (!warning.empty() && this->Method != LINEAR)
  {
    vtkWarningMacro(<< warning);
  }
  return std::string();
}

//------------------------------------------------------------------------------
void vtkSkinningDeformation::EvaluateBoundPoints(
  vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  const SkinningBinding& B = *I.Bound;
  deform::SkinPoints(I.Transforms, B.Weights, I.Method, B.Alpha.empty() ? nullptr : B.Alpha.data(),
    I.DefaultAlpha, first, n, in, out, jacobians);
}

void vtkSkinningDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  SkinningBinding& B = *I.Bound;
  std::call_once(B.LocatorOnce,
    [&B]
    {
      B.Locator = vtkSmartPointer<vtkStaticPointLocator>::New();
      B.Locator->SetDataSet(B.Points);
      B.Locator->BuildLocator();
    });
  const auto& W = B.Weights;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const vtkIdType p = B.Locator->FindClosestPoint(in + 3 * i);
    if (p < 0)
    {
      std::copy(in + 3 * i, in + 3 * i + 3, out + 3 * i);
      continue;
    }
    const std::int64_t s = W.Start[p];
    deform::SkinPoint(I.Transforms, I.Method, B.Alpha.empty() ? I.DefaultAlpha : B.Alpha[p],
      in + 3 * i, static_cast<int>(W.Start[p + 1] - s), W.Index.data() + s, W.Value.data() + s,
      out + 3 * i, jacobians ? jacobians + 9 * i : nullptr);
  }
}

//------------------------------------------------------------------------------
void vtkSkinningDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->GetMethodAsString() << "\n";
  os << indent << "WeightsArrayName: " << this->WeightsArrayName << "\n";
  os << indent << "WeightThreshold: " << this->WeightThreshold << "\n";
  os << indent << "BlendArrayName: " << this->BlendArrayName << "\n";
  os << indent << "BlendFactor: " << this->BlendFactor << "\n";
  os << indent << "RegionTransform: " << this->RegionTransform << "\n";
  os << indent << "CageTransform: " << this->CageTransform << "\n";
  os << indent << "BoneRollArrayName: " << this->BoneRollArrayName << "\n";
  os << indent << "BoneMatrixArrayName: " << this->BoneMatrixArrayName << "\n";
  os << indent << "PointMatrixArrayName: " << this->PointMatrixArrayName << "\n";
  os << indent << "NumberOfHandles: " << this->GetNumberOfHandles() << "\n";
  os << indent << "NumberOfNonZeroWeights: " << this->GetNumberOfNonZeroWeights() << "\n";
}
