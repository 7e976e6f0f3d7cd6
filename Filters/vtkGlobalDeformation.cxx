#include "vtkGlobalDeformation.h"

#include "GlobalDeformation.h"

#include "vtkObjectFactory.h"

#include <limits>
#include <memory>

vtkStandardNewMacro(vtkGlobalDeformation);

struct vtkGlobalDeformation::Internals
{
  std::unique_ptr<deform::GlobalDeformation> Map;
};

namespace
{
deform::GlobalDeformationOptions MakeParameters(int mode, const double origin[3],
  const double axis[3], const double bendDirection[3], double rate, bool limit,
  const double range[2])
{
  deform::GlobalDeformationOptions p;
  p.Mode = static_cast<deform::GlobalDeformationMode>(mode);
  p.Origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  p.Axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  p.BendDirection = Eigen::Vector3d(bendDirection[0], bendDirection[1], bendDirection[2]);
  p.Rate = rate;
  if (limit)
  {
    p.RangeMin = range[0];
    p.RangeMax = range[1];
  }
  return p;
}
} // namespace

vtkGlobalDeformation::vtkGlobalDeformation()
  : Internal(new Internals)
{
}

vtkGlobalDeformation::~vtkGlobalDeformation()
{
  delete this->Internal;
}

const char* vtkGlobalDeformation::GetModeAsString() const
{
  switch (this->Mode)
  {
    case BEND:
      return "Bend";
    case TAPER:
      return "Taper";
    default:
      return "Twist";
  }
}

std::string vtkGlobalDeformation::ValidateParameters()
{
  std::string problem = deform::GlobalDeformation::Validate(MakeParameters(this->Mode, this->Origin,
    this->Axis, this->BendDirection, this->Rate, this->LimitRange, this->Range));
  return problem.empty() ? problem : std::string(this->GetClassName()) + ": " + problem;
}

std::string vtkGlobalDeformation::PrepareEvaluation(vtkDataObject*, vtkDataObject*)
{
  this->Internal->Map = std::make_unique<deform::GlobalDeformation>(MakeParameters(this->Mode,
    this->Origin, this->Axis, this->BendDirection, this->Rate, this->LimitRange, this->Range));
  return std::string();
}

void vtkGlobalDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  this->Internal->Map->MapPoints(static_cast<std::size_t>(n), in, out, jacobians);
}

void vtkGlobalDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << this->GetModeAsString() << "\n";
  os << indent << "Origin: (" << this->Origin[0] << ", " << this->Origin[1] << ", "
     << this->Origin[2] << ")\n";
  os << indent << "Axis: (" << this->Axis[0] << ", " << this->Axis[1] << ", " << this->Axis[2]
     << ")\n";
  os << indent << "BendDirection: (" << this->BendDirection[0] << ", " << this->BendDirection[1]
     << ", " << this->BendDirection[2] << ")\n";
  os << indent << "Rate: " << this->Rate << "\n";
  os << indent << "LimitRange: " << this->LimitRange << "\n";
  os << indent << "Range: [" << this->Range[0] << ", " << this->Range[1] << "]\n";
}
