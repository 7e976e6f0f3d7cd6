#include "vtkLatticeDirectManipulation.h"

#include "DeformEigenAdapters.h"
#include "DeformLatticeSettings.h"
#include "LatticeDeformation.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

#include <sstream>
#include <string>

vtkStandardNewMacro(vtkLatticeDirectManipulation);

namespace
{
vtkSmartPointer<vtkDoubleArray> FieldArray(
  const char* name, int components, int tuples, const double* values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(tuples);
  for (int t = 0; t < tuples; ++t)
  {
    array->SetTuple(t, values + components * t);
  }
  return array;
}
} // namespace

//------------------------------------------------------------------------------
vtkLatticeDirectManipulation::vtkLatticeDirectManipulation()
{
  this->SetNumberOfInputPorts(3);
}

//------------------------------------------------------------------------------
int vtkLatticeDirectManipulation::FillInputPortInformation(int port, vtkInformation* info)
{
  // Port 0 takes any dataset, so that a wrong type gets a clear message in RequestData.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkDataSet" : "vtkPointSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkLatticeDirectManipulation::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (inInfo && inInfo->Has(SDDP::WHOLE_EXTENT()))
  {
    outInfo->CopyEntry(inInfo, SDDP::WHOLE_EXTENT());
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkLatticeDirectManipulation::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Every rank solves with the whole lattice and all constraints.
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (int port = 0; port < 3; ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* info = inputVector[port]->GetInformationObject(c);
      info->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      info->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
      if (info->Has(SDDP::WHOLE_EXTENT()))
      {
        int extent[6];
        info->Get(SDDP::WHOLE_EXTENT(), extent);
        info->Set(SDDP::UPDATE_EXTENT(), extent, 6);
      }
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkLatticeDirectManipulation::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkStructuredGrid* output = vtkStructuredGrid::GetData(outputVector, 0);
  if (!output)
  {
    return 0;
  }
  output->Initialize();
  vtkDataObject* restObject = vtkDataObject::GetData(inputVector[0], 0);
  auto* rest = vtkStructuredGrid::SafeDownCast(restObject);
  if (!rest)
  {
    vtkErrorMacro(<< "The rest lattice (port 0) must be a vtkStructuredGrid (for example the "
                  << "output of Lattice Builder), not "
                  << (restObject ? restObject->GetClassName() : "nothing") << ".");
    return 1;
  }
  auto* constraints = vtkPointSet::GetData(inputVector[1], 0);
  auto* targets = vtkPointSet::GetData(inputVector[2], 0);
  if (!constraints || !targets)
  {
    vtkErrorMacro(<< "Connect the constraint points (port 1) and their targets (port 2).");
    return 1;
  }

  deform::LatticeOptions p;
  deform::SetLatticeBasis(this->Basis, this->Degree, this->BSplineBorder, this->OutsidePolicy, p);
  std::string problem = deform::ReadLatticeFrame(rest, "The rest lattice (port 0)", p);
  if (problem.empty())
  {
    problem = deform::LatticeDeformation::Validate(p);
  }
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return 1;
  }
  const deform::LatticeDeformation lattice(p);
  const deform::LatticeManipulationResult result = deform::LatticeDirectManipulation(
    lattice, deform::PointsToEigen(constraints), deform::PointsToEigen(targets));
  if (!result.Message.empty())
  {
    vtkErrorMacro(<< "Constraints (port 1) and targets (port 2): " << result.Message);
    return 1;
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(result.ControlPoints.rows());
  for (Eigen::Index i = 0; i < result.ControlPoints.rows(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), result.ControlPoints(i, 0),
      result.ControlPoints(i, 1), result.ControlPoints(i, 2));
  }
  output->SetExtent(rest->GetExtent());
  output->SetPoints(points);

  vtkFieldData* fd = output->GetFieldData();
  // Eigen is column-major: S, T, U are contiguous, one tuple each.
  fd->AddArray(FieldArray("LatticeOrigin", 3, 1, p.Origin.data()));
  fd->AddArray(FieldArray("LatticeAxes", 3, 3, p.Axes.data()));
  fd->AddArray(FieldArray("ConstraintRMSResidual", 1, 1, &result.RMSResidual));
  fd->AddArray(FieldArray("ConstraintMaxResidual", 1, 1, &result.MaxResidual));
  vtkNew<vtkIntArray> rank;
  rank->SetName("ConstraintRank");
  rank->SetNumberOfTuples(1);
  rank->SetValue(0, static_cast<int>(result.Rank));
  fd->AddArray(rank);
  // The settings the solve assumed: vtkLatticeDeformation warns when it uses others, since
  // the constraints are then not met.
  vtkNew<vtkIntArray> settings;
  settings->SetName("LatticeBasisSettings");
  settings->SetNumberOfComponents(8);
  settings->InsertNextTypedTuple(deform::LatticeSettingsTuple(
    this->Basis, this->Degree, this->BSplineBorder, this->OutsidePolicy)
                                   .data());
  fd->AddArray(settings);
  return 1;
}

//------------------------------------------------------------------------------
void vtkLatticeDirectManipulation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Basis: (" << this->Basis[0] << ", " << this->Basis[1] << ", " << this->Basis[2]
     << ")\n";
  os << indent << "Degree: (" << this->Degree[0] << ", " << this->Degree[1] << ", "
     << this->Degree[2] << ")\n";
  os << indent << "BSplineBorder: " << this->BSplineBorder << "\n";
  os << indent
     << "OutsidePolicy: " << (this->OutsidePolicy == CONTINUED ? "Continued" : "Unchanged") << "\n";
}
