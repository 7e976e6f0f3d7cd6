#include "vtkLatticeDeformation.h"

#include "DeformEigenAdapters.h"
#include "DeformLatticeSettings.h"
#include "LatticeDeformation.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkObjectFactory.h"
#include "vtkStructuredGrid.h"

#include <array>
#include <memory>
#include <sstream>

vtkStandardNewMacro(vtkLatticeDeformation);

struct vtkLatticeDeformation::Internals
{
  std::unique_ptr<deform::LatticeDeformation> Lattice;
  deform::LatticeOptions Frame;  // the rest lattice's, read by ValidateControl
  Eigen::MatrixX3d Displacement; // N x 3, P' - P
};

vtkLatticeDeformation::vtkLatticeDeformation()
  : Internal(new Internals)
{
  // Any dataset is accepted on the lattice ports so that a wrong type gets this filter's
  // error (and an empty output) rather than the executive's.
  this->SetControlPorts("vtkDataSet");
}

vtkLatticeDeformation::~vtkLatticeDeformation()
{
  delete this->Internal;
}

std::string vtkLatticeDeformation::ValidateParameters()
{
  for (int c = 0; c < 3; ++c)
  {
    if (this->Basis[c] < BERNSTEIN || this->Basis[c] > TRILINEAR)
    {
      return std::string(this->GetClassName()) +
        ": Basis must be 0 (Bernstein), 1 (B-spline) or 2 (trilinear) on each axis.";
    }
    if (this->Basis[c] == BSPLINE && (this->Degree[c] < 1 || this->Degree[c] > 5))
    {
      return std::string(this->GetClassName()) + ": the B-spline Degree must be 1 to 5.";
    }
  }
  return std::string();
}

std::string vtkLatticeDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  auto* lattice = vtkStructuredGrid::SafeDownCast(rest);
  for (vtkDataObject* control : { rest, deformed })
  {
    if (control && !vtkStructuredGrid::SafeDownCast(control))
    {
      return std::string(this->GetClassName()) + ": the " +
        (control == rest ? "lattice (port 1)" : "deformed lattice (port 2)") + " is a " +
        control->GetClassName() +
        "; it must be a vtkStructuredGrid of control points (Lattice Builder makes one).";
    }
  }
  std::string problem =
    deform::ReadLatticeFrame(lattice, "the lattice (port 1)", this->Internal->Frame);
  if (!problem.empty())
  {
    return std::string(this->GetClassName()) + ": " + problem;
  }
  if (auto* moved = vtkStructuredGrid::SafeDownCast(deformed))
  {
    int a[3], b[3];
    lattice->GetDimensions(a);
    moved->GetDimensions(b);
    if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2])
    {
      std::ostringstream msg;
      msg << this->GetClassName() << ": the deformed lattice (port 2) has dimensions " << b[0]
          << " x " << b[1] << " x " << b[2] << " but the rest lattice (port 1) " << a[0] << " x "
          << a[1] << " x " << a[2] << "; it must be the rest lattice with moved points.";
      return msg.str();
    }
  }
  return std::string();
}

std::string vtkLatticeDeformation::PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed)
{
  // Building the lattice is a few 3x3 operations: done at every execution (on the frame
  // ValidateControl read), so that the basis settings need no rebinding.
  deform::LatticeOptions p = this->Internal->Frame;
  deform::SetLatticeBasis(this->Basis, this->Degree, this->BSplineBorder, this->OutsidePolicy, p);
  const std::string problem = deform::LatticeDeformation::Validate(p);
  if (!problem.empty())
  {
    this->Internal->Lattice.reset();
    return std::string(this->GetClassName()) + ": " + problem;
  }
  this->Internal->Lattice = std::make_unique<deform::LatticeDeformation>(p);
  // A deformed lattice from Lattice Direct Manipulation says which settings it assumed.
  auto* moved = vtkStructuredGrid::SafeDownCast(deformed);
  vtkDataArray* used = moved->GetFieldData()->GetArray("LatticeBasisSettings");
  if (used && used->GetNumberOfComponents() == 8 && used->GetNumberOfTuples() == 1)
  {
    const std::array<int, 8> mine = deform::LatticeSettingsTuple(
      this->Basis, this->Degree, this->BSplineBorder, this->OutsidePolicy);
    bool same = true;
    for (int c = 0; c < 8; ++c)
    {
      // Degrees (components 3..5) matter only on B-spline axes.
      if (c >= 3 && c < 6 && mine[c - 3] != BSPLINE &&
        static_cast<int>(used->GetComponent(0, c - 3)) != BSPLINE)
      {
        continue;
      }
      same = same && static_cast<int>(used->GetComponent(0, c)) == mine[c];
    }
    if (!same)
    {
      vtkWarningMacro(<< "The deformed lattice (port 2) was solved by Lattice Direct "
                         "Manipulation for other Basis, Degree, B-Spline Border or Outside "
                         "Policy settings than this filter's, so its constraints are not met "
                         "here; use the same settings in both filters.");
    }
  }
  this->Internal->Displacement =
    deform::PointsToEigen(moved) - deform::PointsToEigen(vtkStructuredGrid::SafeDownCast(rest));
  return std::string();
}

void vtkLatticeDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  this->Internal->Lattice->MapPoints(
    this->Internal->Displacement, static_cast<std::size_t>(n), in, out, jacobians);
}

void vtkLatticeDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Basis: " << this->Basis[0] << " " << this->Basis[1] << " " << this->Basis[2]
     << "\n";
  os << indent << "Degree: " << this->Degree[0] << " " << this->Degree[1] << " " << this->Degree[2]
     << "\n";
  os << indent << "OutsidePolicy: " << this->OutsidePolicy << "\n";
  os << indent << "BSplineBorder: " << this->BSplineBorder << "\n";
}
