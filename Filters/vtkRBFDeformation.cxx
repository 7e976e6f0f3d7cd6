#include "vtkRBFDeformation.h"

#include "RadialBasisFunctions.h"

#include "vtkDataArray.h"
#include "vtkMultiProcessController.h"
#include "DeformEigenAdapters.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"

#include <cmath>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkRBFDeformation);

struct vtkRBFDeformation::Internals
{
  deform::RBFInterpolant Interpolant;
  Eigen::MatrixX3d Rest;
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
  this->AddTargetOverride(static_cast<int>(std::lround(index)), x, y, z);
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
    if (o[0] < 0 || o[0] >= k)
    {
      msg << this->GetClassName() << ": a target override names centre " << o[0]
          << ", but there are " << k << " centres (0 to " << k - 1 << ").";
      return msg.str();
    }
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

std::string vtkRBFDeformation::Bind(vtkPointSet* input, vtkDataObject* rest)
{
  this->Internal->IsHandle.clear();
  if (!this->ConstraintArray.empty())
  {
    vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
    if (controller && controller->GetNumberOfProcesses() > 1)
    {
      vtkWarningMacro(<< "Constraint Array takes the centres from this rank's piece of the "
                      << "input, so pieces deform independently; in parallel runs give the "
                      << "centres on port 1 instead (for example Extract Selection).");
    }
    vtkDataArray* marks = input->GetPointData()->GetArray(this->ConstraintArray.c_str());
    if (!marks || marks->GetNumberOfComponents() != 1)
    {
      return std::string(this->GetClassName()) + ": the input has no 1-component point array '" +
        this->ConstraintArray + "'; name an array whose value is 1 on pinned points and 2 on "
        "handle points.";
    }
    std::vector<vtkIdType> ids;
    for (vtkIdType i = 0; i < marks->GetNumberOfTuples(); ++i)
    {
      const double v = marks->GetTuple1(i);
      if (v == 1 || v == 2)
      {
        ids.push_back(i);
      }
    }
    Eigen::MatrixX3d marked(static_cast<Eigen::Index>(ids.size()), 3);
    for (std::size_t j = 0; j < ids.size(); ++j)
    {
      double x[3];
      input->GetPoint(ids[j], x);
      marked.row(static_cast<Eigen::Index>(j)) << x[0], x[1], x[2];
    }
    const auto sample =
      deform::FarthestPointSample(marked, static_cast<std::size_t>(this->MaximumNumberOfCentres));
    this->Internal->Rest.resize(static_cast<Eigen::Index>(sample.size()), 3);
    for (std::size_t j = 0; j < sample.size(); ++j)
    {
      this->Internal->Rest.row(static_cast<Eigen::Index>(j)) = marked.row(sample[j]);
      this->Internal->IsHandle.push_back(marks->GetTuple1(ids[sample[j]]) == 2);
    }
    const std::string problem = this->Internal->Interpolant.Fit(this->Internal->Rest,
      MakeParameters(this->Kernel, this->ShapeParameter, this->SupportRadius, this->Smoothing),
      [this](double f) { this->UpdateBindProgress(f); });
    return problem.empty() ? problem
                           : std::string(this->GetClassName()) + ": the points marked in '" +
        this->ConstraintArray + "': " + problem;
  }
  this->Internal->Rest = deform::PointsToEigen(vtkPointSet::SafeDownCast(rest));
  const std::string problem = this->Internal->Interpolant.Fit(this->Internal->Rest,
    MakeParameters(this->Kernel, this->ShapeParameter, this->SupportRadius, this->Smoothing),
    [this](double f) { this->UpdateBindProgress(f); });
  return problem.empty() ? problem
                         : std::string(this->GetClassName()) + ": centres (port 1): " + problem;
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
    const std::string problem = this->Internal->Interpolant.Solve(targets - c);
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
  const std::string problem = this->Internal->Interpolant.Solve(targets - c);
  return problem.empty() ? problem
                         : std::string(this->GetClassName()) + ": targets: " + problem;
}

void vtkRBFDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  this->Internal->Interpolant.MapPoints(static_cast<std::size_t>(n), in, out, jacobians);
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
