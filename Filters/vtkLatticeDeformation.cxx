#include "vtkLatticeDeformation.h"

#include "DeformEigenAdapters.h"
#include "LatticeDeformation.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkObjectFactory.h"
#include "vtkStructuredGrid.h"

#include <memory>
#include <sstream>

vtkStandardNewMacro(vtkLatticeDeformation);

struct vtkLatticeDeformation::Internals
{
  std::unique_ptr<deform::LatticeDeformation> Lattice;
  Eigen::MatrixX3d Displacement; // N x 3, P' - P
};

namespace
{
// The lattice's frame: from its field data (LatticeOrigin, LatticeAxes: S, T, U) when both
// are there, checked against the points, else from the points. "" or a message.
std::string LatticeFrame(vtkStructuredGrid* grid, const char* port, deform::LatticeParameters& p)
{
  int dims[3];
  grid->GetDimensions(dims);
  p.Dimensions = { { dims[0], dims[1], dims[2] } };
  const Eigen::MatrixX3d points = deform::PointsToEigen(grid);
  Eigen::Vector3d origin;
  Eigen::Matrix3d axes;
  std::string problem = deform::ValidateLatticeFrame(points, p.Dimensions, &origin, &axes);
  if (!problem.empty())
  {
    return std::string("the lattice (") + port + ") is not a regular parallelepiped grid: " +
      problem;
  }
  vtkDataArray* o = grid->GetFieldData()->GetArray("LatticeOrigin");
  vtkDataArray* a = grid->GetFieldData()->GetArray("LatticeAxes");
  if (o && a && o->GetNumberOfTuples() >= 1 && o->GetNumberOfComponents() == 3 &&
    a->GetNumberOfTuples() == 3 && a->GetNumberOfComponents() == 3)
  {
    Eigen::Vector3d fieldOrigin;
    Eigen::Matrix3d fieldAxes;
    o->GetTuple(0, fieldOrigin.data());
    for (int c = 0; c < 3; ++c)
    {
      double edge[3];
      a->GetTuple(c, edge);
      fieldAxes.col(c) = Eigen::Vector3d(edge[0], edge[1], edge[2]);
    }
    const double scale = axes.norm();
    if ((fieldOrigin - origin).norm() > 1e-6 * scale || (fieldAxes - axes).norm() > 1e-6 * scale)
    {
      return std::string("the lattice's (") + port +
        ") LatticeOrigin/LatticeAxes field data do not match its points; rebuild the "
        "lattice (Lattice Builder) or remove the field arrays.";
    }
    origin = fieldOrigin;
    axes = fieldAxes;
  }
  p.Origin = origin;
  p.Axes = axes;
  return std::string();
}
} // namespace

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
  deform::LatticeParameters p;
  std::string problem = LatticeFrame(lattice, "port 1", p);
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
  // Building the lattice is a few 3x3 operations: done at every execution, so that the
  // basis settings need no rebinding.
  auto* lattice = vtkStructuredGrid::SafeDownCast(rest);
  deform::LatticeParameters p;
  std::string problem = LatticeFrame(lattice, "port 1", p);
  if (problem.empty())
  {
    for (int c = 0; c < 3; ++c)
    {
      p.Basis[c] = static_cast<deform::LatticeBasis>(this->Basis[c]);
      p.Degree[c] = this->Degree[c];
    }
    p.Outside = this->OutsidePolicy == CONTINUED ? deform::LatticeOutside::Continued
                                                 : deform::LatticeOutside::Unchanged;
    p.Border = this->BSplineBorder == ZERO ? deform::LatticeBorder::Zero
                                           : deform::LatticeBorder::Extrapolated;
    problem = deform::LatticeDeformation::Validate(p);
  }
  if (!problem.empty())
  {
    this->Internal->Lattice.reset();
    return std::string(this->GetClassName()) + ": " + problem;
  }
  this->Internal->Lattice = std::make_unique<deform::LatticeDeformation>(p);
  // A deformed lattice from Lattice Direct Manipulation says which settings it assumed.
  if (auto* moved = vtkStructuredGrid::SafeDownCast(deformed))
  {
    vtkDataArray* used = moved->GetFieldData()->GetArray("LatticeBasisSettings");
    if (used && used->GetNumberOfComponents() == 8 && used->GetNumberOfTuples() == 1)
    {
      const int mine[8] = { this->Basis[0], this->Basis[1], this->Basis[2], this->Degree[0],
        this->Degree[1], this->Degree[2], this->BSplineBorder, this->OutsidePolicy };
      bool same = true;
      for (int c = 0; c < 8; ++c)
      {
        const bool isDegree = c >= 3 && c < 6;
        // Degrees matter only on B-spline axes.
        if (isDegree && mine[c - 3] != BSPLINE && static_cast<int>(used->GetComponent(0, c - 3)) != BSPLINE)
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
  }
  this->Internal->Displacement = deform::PointsToEigen(vtkStructuredGrid::SafeDownCast(deformed)) -
    deform::PointsToEigen(lattice);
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
  os << indent << "Degree: " << this->Degree[0] << " " << this->Degree[1] << " "
     << this->Degree[2] << "\n";
  os << indent << "OutsidePolicy: " << this->OutsidePolicy << "\n";
  os << indent << "BSplineBorder: " << this->BSplineBorder << "\n";
}
