#include "vtkRBFDeformation.h"

#include "CageGeometry.h"

#include "RadialBasisFunctions.h"

#include "DeformEigenAdapters.h"
#include "DeformParallel.h"

#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkRBFDeformation);

struct vtkRBFDeformation::Internals
{
  // The fit is made in a scale-free frame of the centres (their bounding box centred,
  // diagonal 1), so that it does not depend on the units: world x is (x - Centre) / Scale
  // there, displacements are divided by Scale, and the kernels' lengths are rescaled
  // (FrameParameters). The interpolant is the same function; only its conditioning and
  // its range (no r^3 overflow at 1e200) change.
  deform::RBFInterpolant Interpolant;
  Eigen::MatrixX3d Rest; // world units
  Eigen::RowVector3d Centre = Eigen::RowVector3d::Zero();
  double Scale = 1.0;
  std::vector<bool> IsHandle; // with ConstraintArray: which centres are handle points
};

namespace
{
deform::RBFParameters MakeParameters(int kernel, double shape, double radius, double smoothing)
{
  deform::RBFParameters p;
  p.Kernel = static_cast<deform::RBFKernel>(kernel);
  p.ShapeParameter = shape;
  p.SupportRadius = radius;
  p.Smoothing = smoothing;
  return p;
}

// The parameters in a frame where lengths are divided by `scale`: the shape parameter (an
// inverse length) is multiplied by it, the support radius divided, and the smoothing
// divided by scale^h for the kernels homogeneous of degree h (r^3, r, r^2 log r: the
// kernel matrix is divided by scale^h, so the same regularised solution needs that).
deform::RBFParameters FrameParameters(deform::RBFParameters p, double scale)
{
  p.ShapeParameter *= scale;
  p.SupportRadius /= scale;
  const int degree = p.Kernel == deform::RBFKernel::Triharmonic ? 3
    : p.Kernel == deform::RBFKernel::Biharmonic                 ? 1
    : p.Kernel == deform::RBFKernel::ThinPlate                  ? 2
                                                                : 0;
  for (int k = 0; k < degree && p.Smoothing > 0; ++k)
  {
    p.Smoothing /= scale; // (one factor at a time: scale^3 underflows at 1e-200, 0/0)
  }
  return p;
}
} // namespace

vtkRBFDeformation::vtkRBFDeformation()
  : Internal(new Internals)
{
  this->SetControlPorts("vtkPointSet", /*restOptional=*/true);
}

vtkRBFDeformation::~vtkRBFDeformation()
{
  delete this->Internal;
}

void vtkRBFDeformation::SetKernel(int kernel)
{
  kernel = kernel < TRIHARMONIC ? TRIHARMONIC : (kernel > WENDLAND ? WENDLAND : kernel);
  if (kernel != this->Kernel)
  {
    this->Kernel = kernel;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetShapeParameter(double e)
{
  if (e != this->ShapeParameter)
  {
    this->ShapeParameter = e;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetSupportRadius(double r)
{
  if (r != this->SupportRadius)
  {
    this->SupportRadius = r;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetSmoothing(double lambda)
{
  if (lambda != this->Smoothing)
  {
    this->Smoothing = lambda;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetDisplacementArray(const char* name)
{
  // ParaView's array list sends "None" for no array.
  std::string value = name ? name : "";
  if (value == "None")
  {
    value.clear();
  }
  if (value != this->DisplacementArray)
  {
    this->DisplacementArray = value;
    this->Modified();
  }
}

void vtkRBFDeformation::SetConstraintArray(const char* name)
{
  std::string value = name ? name : "";
  if (value == "None")
  {
    value.clear();
  }
  if (value != this->ConstraintArray)
  {
    this->ConstraintArray = value;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetMaximumNumberOfCentres(int k)
{
  k = k < 4 ? 4 : k;
  if (k != this->MaximumNumberOfCentres)
  {
    this->MaximumNumberOfCentres = k;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::AddTargetOverride(int index, double x, double y, double z)
{
  this->TargetOverrides.push_back({ static_cast<double>(index), x, y, z });
  this->Modified();
}

void vtkRBFDeformation::AddTargetOverrideRow(double index, double x, double y, double z)
{
  // ParaView's rows hold doubles: a whole number up to rounding names that centre; other
  // values (NaN, 2.5, -0.6) are kept as given, so that ValidateControl refuses them.
  const double whole = std::round(index);
  this->TargetOverrides.push_back({ std::abs(index - whole) <= 1e-6 ? whole : index, x, y, z });
  this->Modified();
}

void vtkRBFDeformation::ClearTargetOverrides()
{
  if (!this->TargetOverrides.empty())
  {
    this->TargetOverrides.clear();
    this->Modified();
  }
}

const char* vtkRBFDeformation::GetKernelAsString() const
{
  static const char* names[] = { "Triharmonic", "Biharmonic", "ThinPlate", "Gaussian",
    "InverseMultiquadric", "Wendland" };
  return names[this->Kernel];
}

std::string vtkRBFDeformation::ValidateParameters()
{
  const std::string problem = deform::RBFInterpolant::Validate(
    MakeParameters(this->Kernel, this->ShapeParameter, this->SupportRadius, this->Smoothing));
  return problem.empty() ? problem : std::string(this->GetClassName()) + ": " + problem;
}

std::string vtkRBFDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject*)
{
  if (!this->ConstraintArray.empty())
  {
    const double* t = this->HandleTranslation;
    if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2]))
    {
      std::ostringstream msg;
      msg << this->GetClassName() << ": HandleTranslation is (" << t[0] << ", " << t[1] << ", "
          << t[2] << "); give a finite translation.";
      return msg.str();
    }
    return std::string(); // centres from the input; checked when binding
  }
  if (!rest)
  {
    return std::string(this->GetClassName()) +
      ": connect the centres to port 1, or name a ConstraintArray of the input that marks "
      "pinned (1) and handle (2) points.";
  }
  auto* centres = vtkPointSet::SafeDownCast(rest);
  const vtkIdType k = centres->GetNumberOfPoints();
  std::ostringstream msg;
  if (!this->DisplacementArray.empty() && !this->GetInputDataObject(2, 0))
  {
    vtkDataArray* d = centres->GetPointData()->GetArray(this->DisplacementArray.c_str());
    if (!d || d->GetNumberOfComponents() != 3)
    {
      msg << this->GetClassName() << ": the centres (port 1) have no 3-component point array '"
          << this->DisplacementArray << "'; name an existing displacement array, or connect "
          << "the moved centres to port 2.";
      return msg.str();
    }
  }
  for (const auto& o : this->TargetOverrides)
  {
    if (!(o[0] >= 0 && o[0] < k) || o[0] != std::floor(o[0]))
    {
      msg << this->GetClassName() << ": a target override names centre " << o[0]
          << ", but there are " << k << " centres (whole numbers 0 to " << k - 1 << ").";
      return msg.str();
    }
    if (!std::isfinite(o[1]) || !std::isfinite(o[2]) || !std::isfinite(o[3]))
    {
      msg << this->GetClassName() << ": the target override of centre " << o[0] << " is ("
          << o[1] << ", " << o[2] << ", " << o[3] << "); give a finite position.";
      return msg.str();
    }
  }
  if (this->HandleIndex >= 0 &&
    (!std::isfinite(this->HandleTarget[0]) || !std::isfinite(this->HandleTarget[1]) ||
      !std::isfinite(this->HandleTarget[2])))
  {
    msg << this->GetClassName() << ": HandleTarget is (" << this->HandleTarget[0] << ", "
        << this->HandleTarget[1] << ", " << this->HandleTarget[2] << "); give a finite position.";
    return msg.str();
  }
  if (this->HandleIndex >= k)
  {
    msg << this->GetClassName() << ": HandleIndex is " << this->HandleIndex << ", but there are "
        << k << " centres (0 to " << k - 1 << "); use -1 for no handle.";
    return msg.str();
  }
  return std::string();
}

bool vtkRBFDeformation::IsIdentity(vtkDataObject*, vtkDataObject* deformed)
{
  if (!this->ConstraintArray.empty())
  {
    return this->HandleTranslation[0] == 0 && this->HandleTranslation[1] == 0 &&
      this->HandleTranslation[2] == 0;
  }
  return !deformed && this->DisplacementArray.empty() && this->TargetOverrides.empty() &&
    this->HandleIndex < 0;
}

namespace
{
// The point array of the centres made from a Constraint Array: 1 pinned, 2 handle.
constexpr const char* ConstraintMarks = "ConstraintMark";
} // namespace

std::vector<std::string> vtkRBFDeformation::BindingControlArrays() const
{
  return { ConstraintMarks };
}

std::string vtkRBFDeformation::ControlFromInput(
  vtkDataObject* input, vtkMultiProcessController* controller, vtkSmartPointer<vtkDataObject>& rest)
{
  if (this->ConstraintArray.empty())
  {
    return std::string(); // the centres are port 1's
  }
  // The marked points (x, y, z, mark) of every block of this rank's piece.
  std::vector<double> local;
  long long missing = 0;  // a non-empty dataset without the array
  long long infinite = 0; // marked points with NaN or infinite coordinates
  auto collect = [&](vtkDataSet* ds) {
    if (!ds || ds->GetNumberOfPoints() == 0)
    {
      return;
    }
    vtkDataArray* marks = ds->GetPointData()->GetArray(this->ConstraintArray.c_str());
    if (!marks || marks->GetNumberOfComponents() != 1)
    {
      missing = 1;
      return;
    }
    for (vtkIdType i = 0; i < marks->GetNumberOfTuples(); ++i)
    {
      const double v = marks->GetTuple1(i);
      if (v == 1 || v == 2)
      {
        double x[3];
        ds->GetPoint(i, x);
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        {
          infinite = 1;
          continue;
        }
        local.insert(local.end(), { x[0], x[1], x[2], v });
      }
    }
  };
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      collect(vtkDataSet::SafeDownCast(it->GetCurrentDataObject()));
    }
  }
  else
  {
    collect(vtkDataSet::SafeDownCast(input));
  }
  // Every rank learns the same, so that every rank reports the same.
  missing = deform::MaximumOverRanks(controller, missing);
  infinite = deform::MaximumOverRanks(controller, infinite);
  const std::vector<double> all = deform::GatherOnAllRanks(controller, local);
  if (missing)
  {
    return std::string(this->GetClassName()) + ": the input has no 1-component point array '" +
      this->ConstraintArray + "' (Constraint Array) in every non-empty block; name an array "
      "whose value is 1 on pinned points and 2 on handle points.";
  }
  if (infinite)
  {
    return std::string(this->GetClassName()) + ": points marked in '" + this->ConstraintArray +
      "' have non-finite (NaN or infinite) coordinates; fix them or unmark them.";
  }
  // Sorted, and each position once (a handle mark wins): independent of the order and
  // partition of blocks and ranks, and without the duplicates that pieces share.
  std::vector<std::array<double, 4>> marked(all.size() / 4);
  for (std::size_t j = 0; j < marked.size(); ++j)
  {
    marked[j] = { all[4 * j], all[4 * j + 1], all[4 * j + 2], all[4 * j + 3] };
  }
  std::sort(marked.begin(), marked.end());
  std::vector<std::array<double, 4>> unique;
  for (const auto& m : marked)
  {
    if (!unique.empty() && unique.back()[0] == m[0] && unique.back()[1] == m[1] &&
      unique.back()[2] == m[2])
    {
      unique.back()[3] = std::max(unique.back()[3], m[3]);
      continue;
    }
    unique.push_back(m);
  }
  if (unique.empty())
  {
    return std::string(this->GetClassName()) + ": no point of the input is marked 1 (pinned) "
      "or 2 (handle) in '" + this->ConstraintArray + "' (Constraint Array); mark some.";
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(unique.size()));
  vtkNew<vtkUnsignedCharArray> marks;
  marks->SetName(ConstraintMarks);
  marks->SetNumberOfValues(static_cast<vtkIdType>(unique.size()));
  for (std::size_t j = 0; j < unique.size(); ++j)
  {
    points->SetPoint(static_cast<vtkIdType>(j), unique[j].data());
    marks->SetValue(static_cast<vtkIdType>(j), static_cast<unsigned char>(unique[j][3]));
  }
  auto centres = vtkSmartPointer<vtkPolyData>::New();
  centres->SetPoints(points);
  centres->GetPointData()->AddArray(marks);
  rest = centres;
  return std::string();
}

std::string vtkRBFDeformation::Bind(vtkPointSet*, vtkDataObject* rest)
{
  this->Internal->IsHandle.clear();
  if (!this->ConstraintArray.empty())
  {
    // The marked points of the whole input (ControlFromInput).
    auto* centres = vtkPointSet::SafeDownCast(rest);
    vtkDataArray* marks = centres->GetPointData()->GetArray(ConstraintMarks);
    const Eigen::MatrixX3d marked = deform::PointsToEigen(centres);
    const auto sample =
      deform::FarthestPointSample(marked, static_cast<std::size_t>(this->MaximumNumberOfCentres));
    this->Internal->Rest.resize(static_cast<Eigen::Index>(sample.size()), 3);
    for (std::size_t j = 0; j < sample.size(); ++j)
    {
      this->Internal->Rest.row(static_cast<Eigen::Index>(j)) = marked.row(sample[j]);
      this->Internal->IsHandle.push_back(marks->GetTuple1(static_cast<vtkIdType>(sample[j])) == 2);
    }
    const std::string problem = this->FitInFrame();
    return problem.empty() ? problem
                           : std::string(this->GetClassName()) + ": the points marked in '" +
        this->ConstraintArray + "': " + problem;
  }
  this->Internal->Rest = deform::PointsToEigen(vtkPointSet::SafeDownCast(rest));
  const std::string problem = this->FitInFrame();
  return problem.empty() ? problem
                         : std::string(this->GetClassName()) + ": centres (port 1): " + problem;
}

std::string vtkRBFDeformation::FitInFrame()
{
  Internals& I = *this->Internal;
  const Eigen::MatrixX3d frame = deform::NormalizedVertices(I.Rest, I.Centre, I.Scale, false);
  return I.Interpolant.Fit(frame,
    FrameParameters(
      MakeParameters(this->Kernel, this->ShapeParameter, this->SupportRadius, this->Smoothing),
      I.Scale),
    [this](double f) { this->UpdateBindProgress(f); });
}

std::string vtkRBFDeformation::PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed)
{
  const Eigen::MatrixX3d& c = this->Internal->Rest;
  Eigen::MatrixX3d targets = c;
  if (!this->ConstraintArray.empty())
  {
    const Eigen::RowVector3d t(
      this->HandleTranslation[0], this->HandleTranslation[1], this->HandleTranslation[2]);
    for (Eigen::Index j = 0; j < c.rows(); ++j)
    {
      if (this->Internal->IsHandle[j])
      {
        targets.row(j) += t;
      }
    }
    const std::string problem =
      this->Internal->Interpolant.Solve((targets - c) / this->Internal->Scale);
    return problem.empty() ? problem : std::string(this->GetClassName()) + ": " + problem;
  }
  if (auto* moved = vtkPointSet::SafeDownCast(deformed))
  {
    targets = deform::PointsToEigen(moved);
  }
  else if (!this->DisplacementArray.empty())
  {
    vtkDataArray* d =
      vtkPointSet::SafeDownCast(rest)->GetPointData()->GetArray(this->DisplacementArray.c_str());
    for (Eigen::Index j = 0; j < c.rows(); ++j)
    {
      double v[3];
      d->GetTuple(j, v);
      targets.row(j) += Eigen::RowVector3d(v[0], v[1], v[2]);
    }
  }
  for (const auto& o : this->TargetOverrides)
  {
    targets.row(static_cast<Eigen::Index>(o[0])) << o[1], o[2], o[3];
  }
  if (this->HandleIndex >= 0)
  {
    targets.row(this->HandleIndex) << this->HandleTarget[0], this->HandleTarget[1],
      this->HandleTarget[2];
  }
  const std::string problem =
    this->Internal->Interpolant.Solve((targets - c) / this->Internal->Scale);
  return problem.empty() ? problem
                         : std::string(this->GetClassName()) + ": targets: " + problem;
}

void vtkRBFDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  // In the frame, and back: x + Scale d'(x'); the Jacobian is the frame's (no units).
  const Internals& I = *this->Internal;
  std::vector<double> local(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      local[3 * i + c] = (in[3 * i + c] - I.Centre[c]) / I.Scale;
    }
  }
  this->Internal->Interpolant.MapPoints(static_cast<std::size_t>(n), local.data(), out, jacobians);
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      out[3 * i + c] = in[3 * i + c] + I.Scale * (out[3 * i + c] - local[3 * i + c]);
    }
  }
}

void vtkRBFDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Kernel: " << this->GetKernelAsString() << "\n";
  os << indent << "ShapeParameter: " << this->ShapeParameter << "\n";
  os << indent << "SupportRadius: " << this->SupportRadius << "\n";
  os << indent << "Smoothing: " << this->Smoothing << "\n";
  os << indent << "DisplacementArray: " << this->DisplacementArray << "\n";
  os << indent << "TargetOverrides: " << this->TargetOverrides.size() << "\n";
  os << indent << "HandleIndex: " << this->HandleIndex << "\n";
  os << indent << "ConstraintArray: " << this->ConstraintArray << "\n";
  os << indent << "HandleTranslation: (" << this->HandleTranslation[0] << ", "
     << this->HandleTranslation[1] << ", " << this->HandleTranslation[2] << ")\n";
  os << indent << "MaximumNumberOfCentres: " << this->MaximumNumberOfCentres << "\n";
  os << indent << "HandleTarget: (" << this->HandleTarget[0] << ", " << this->HandleTarget[1]
     << ", " << this->HandleTarget[2] << ")\n";
}
