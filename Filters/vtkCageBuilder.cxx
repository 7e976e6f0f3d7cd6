#include "vtkCageBuilder.h"

#include "DeformCellUtilities.h"

#ifdef DEFORM_HAS_CGAL
#include "CageBuilder.h"
#include "DeformEigenAdapters.h"
#endif
#include "DeformParallel.h"

#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <vector>

vtkStandardNewMacro(vtkCageBuilder);

//------------------------------------------------------------------------------
vtkCageBuilder::vtkCageBuilder()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkCageBuilder::~vtkCageBuilder()
{
  this->SetController(nullptr);
}

vtkCxxSetObjectMacro(vtkCageBuilder, Controller, vtkMultiProcessController);

//------------------------------------------------------------------------------
bool vtkCageBuilder::HasCGAL()
{
#ifdef DEFORM_HAS_CGAL
  return true;
#else
  return false;
#endif
}

//------------------------------------------------------------------------------
int vtkCageBuilder::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  // A composite dataset gets one cage around all its blocks.
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

#ifdef DEFORM_HAS_CGAL
namespace
{
// The triangles of the input's 2D cells (polygons fanned, strips unrolled), as m x 3.
Eigen::MatrixX3i InputTriangles(vtkPointSet* input)
{
  std::vector<int> t;
  auto fan = [&t](vtkIdType n, const vtkIdType* ids)
  {
    deform::FanTriangles(n, ids,
      [&t](vtkIdType a, vtkIdType b, vtkIdType c) {
        t.insert(t.end(), { int(a), int(b), int(c) });
      });
  };
  if (auto* poly = vtkPolyData::SafeDownCast(input))
  {
    vtkIdType n;
    const vtkIdType* ids;
    auto polys = vtk::TakeSmartPointer(poly->GetPolys()->NewIterator());
    for (polys->GoToFirstCell(); !polys->IsDoneWithTraversal(); polys->GoToNextCell())
    {
      polys->GetCurrentCell(n, ids);
      fan(n, ids);
    }
    auto strips = vtk::TakeSmartPointer(poly->GetStrips()->NewIterator());
    for (strips->GoToFirstCell(); !strips->IsDoneWithTraversal(); strips->GoToNextCell())
    {
      strips->GetCurrentCell(n, ids);
      for (vtkIdType k = 0; k + 2 < n; ++k)
      {
        t.insert(t.end(), { int(ids[k]), int(ids[k + 1]), int(ids[k + 2]) });
      }
    }
  }
  else
  {
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
    {
      if (input->GetCell(c)->GetCellDimension() == 2)
      {
        input->GetCellPoints(c, ids);
        fan(ids->GetNumberOfIds(), ids->GetPointer(0));
      }
    }
  }
  Eigen::MatrixX3i triangles(static_cast<Eigen::Index>(t.size() / 3), 3);
  for (Eigen::Index i = 0; i < triangles.rows(); ++i)
  {
    triangles.row(i) << t[3 * i], t[3 * i + 1], t[3 * i + 2];
  }
  return triangles;
}

template <typename ArrayT, typename T>
void AddValue(vtkFieldData* fd, const char* name, T value)
{
  vtkNew<ArrayT> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

// The local input's points and the triangles of its 2D cells (indices into those points):
// every point set block of a composite input, one after the other, or the point set itself.
void GatherLocalInput(
  vtkDataObject* input, Eigen::MatrixX3d& localPoints, Eigen::MatrixXi& localTriangles)
{
  std::vector<vtkPointSet*> leaves;
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* leaf = vtkPointSet::SafeDownCast(it->GetCurrentDataObject()))
      {
        leaves.push_back(leaf);
      }
    }
  }
  else if (auto* single = vtkPointSet::SafeDownCast(input))
  {
    leaves.push_back(single);
  }
  for (vtkPointSet* leaf : leaves)
  {
    if (leaf->GetNumberOfPoints() == 0)
    {
      continue;
    }
    const Eigen::MatrixX3d points = deform::PointsToEigen(leaf);
    const Eigen::MatrixX3i triangles = InputTriangles(leaf);
    const Eigen::Index p0 = localPoints.rows(), t0 = localTriangles.rows();
    localPoints.conservativeResize(p0 + points.rows(), 3);
    localPoints.bottomRows(points.rows()) = points;
    localTriangles.conservativeResize(t0 + triangles.rows(), 3);
    localTriangles.bottomRows(triangles.rows()) = triangles.array() + static_cast<int>(p0);
  }
}

// The built cage into `output`: its points, its triangles and its figures as field data.
void FillCageOutput(const deform::CageBuilderResult& r, vtkPolyData* output)
{
  vtkNew<vtkPoints> cagePoints;
  cagePoints->SetDataTypeToDouble();
  cagePoints->SetNumberOfPoints(r.Vertices.rows());
  for (Eigen::Index i = 0; i < r.Vertices.rows(); ++i)
  {
    cagePoints->SetPoint(i, r.Vertices(i, 0), r.Vertices(i, 1), r.Vertices(i, 2));
  }
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(r.Triangles.rows(), 3 * r.Triangles.rows());
  for (Eigen::Index f = 0; f < r.Triangles.rows(); ++f)
  {
    const vtkIdType ids[3] = { r.Triangles(f, 0), r.Triangles(f, 1), r.Triangles(f, 2) };
    cells->InsertNextCell(3, ids);
  }
  output->SetPoints(cagePoints);
  output->SetPolys(cells);

  vtkFieldData* fd = output->GetFieldData();
  AddValue<vtkIdTypeArray>(fd, "CageNumberOfVertices", vtkIdType(r.Vertices.rows()));
  AddValue<vtkIdTypeArray>(fd, "CageNumberOfFaces", vtkIdType(r.Triangles.rows()));
  AddValue<vtkIdTypeArray>(fd, "CageWrapNumberOfVertices", vtkIdType(r.WrapVertices));
  AddValue<vtkDoubleArray>(fd, "CageMinimumClearance", r.MinimumClearance);
  AddValue<vtkDoubleArray>(fd, "CageRequiredClearance", r.RequiredClearance);
  AddValue<vtkUnsignedCharArray>(fd, "CageIsValid", static_cast<unsigned char>(r.Valid ? 1 : 0));
}
} // namespace
#endif

//------------------------------------------------------------------------------
int vtkCageBuilder::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!output)
  {
    return 0;
  }
  output->Initialize();
  this->MinimumClearance = 0.0;
  this->CageIsValid = false;
  // Communicate only when the pipeline asks for one piece of several.
  vtkMultiProcessController* parallel =
    deform::ParallelControllerFor(this->Controller, outputVector->GetInformationObject(0));
#ifndef DEFORM_HAS_CGAL
  (void)input;
  (void)parallel;
  vtkErrorMacro(<< "Deform was built without CGAL (DEFORM_USE_CGAL=OFF), so it cannot build "
                << "cages; rebuild it with -DDEFORM_USE_CGAL=ON (Debian: libcgal-dev).");
  return 1;
#else
  // The whole input (every rank's piece), in canonical form: the cage does not depend on
  // the order or the partition of the points.
  // Every block of a composite input, one after the other.
  Eigen::MatrixX3d localPoints(0, 3);
  Eigen::MatrixXi localTriangles(0, 3);
  GatherLocalInput(input, localPoints, localTriangles);
  // Non-finite points would be merged or dropped by the canonical form: refuse them first
  // (on every rank, when one has some).
  if (deform::MaximumOverRanks(parallel, localPoints.allFinite() ? 0 : 1))
  {
    vtkErrorMacro(<< "The input has NaN or infinite point coordinates; fix its points.");
    return 1;
  }
  const deform::CanonicalMesh whole =
    deform::GatherCanonicalMesh(parallel, localPoints, localTriangles);
  if (whole.Points.rows() == 0)
  {
    vtkErrorMacro(<< "The input is empty (no points): connect a mesh, a polygon soup or a "
                  << "point cloud to build a cage around.");
    return 1;
  }

  deform::CageBuilderOptions options;
  options.Alpha = this->Alpha;
  options.Offset = this->Offset;
  options.ClearanceFraction = this->ClearanceFraction;
  options.TargetNumberOfVertices = this->TargetNumberOfVertices;
  options.ReductionRatio = this->TargetMode == REDUCTION_RATIO ? this->ReductionRatio : 0.0;
  options.SmoothingIterations = this->SmoothingIterations;

  // Rank 0 builds (alone in a serial run), then every rank gets its cage.
  const bool builds = !parallel || parallel->GetLocalProcessId() == 0;
  deform::CageBuilderResult r;
  if (builds)
  {
    r = deform::BuildCage(whole.Points, Eigen::MatrixX3i(whole.Cells), options,
      [this](double fraction)
      {
        this->UpdateProgress(fraction);
        return this->CheckAbort();
      });
    if (r.Error.empty() && r.Vertices.rows() == 0)
    {
      r.Error = "the cage came out empty.";
    }
  }
  if (parallel)
  {
    const std::string error = deform::AgreeOnMessage(parallel, r.Error);
    if (!error.empty())
    {
      if (builds && error != "Aborted.")
      {
        vtkErrorMacro(<< "Cannot build a cage: " << error);
      }
      return 1;
    }
  }
  if (!r.Error.empty())
  {
    if (r.Error != "Aborted.")
    {
      vtkErrorMacro(<< "Cannot build a cage: " << r.Error);
    }
    return 1;
  }
  for (const std::string& w : r.Warnings)
  {
    vtkWarningMacro(<< w);
  }
  if (!builds)
  {
    parallel->Broadcast(output, 0);
    auto value = [output](const char* name)
    {
      vtkDataArray* a = output->GetFieldData()->GetArray(name);
      return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : 0.0;
    };
    this->MinimumClearance = value("CageMinimumClearance");
    this->CageIsValid = value("CageIsValid") != 0;
    return 1;
  }

  FillCageOutput(r, output);
  this->MinimumClearance = r.MinimumClearance;
  this->CageIsValid = r.Valid;
  if (parallel)
  {
    parallel->Broadcast(output, 0);
  }
  return 1;
#endif
}

//------------------------------------------------------------------------------
void vtkCageBuilder::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Alpha: " << this->Alpha << "\n";
  os << indent << "Offset: " << this->Offset << "\n";
  os << indent << "ClearanceFraction: " << this->ClearanceFraction << "\n";
  os << indent << "TargetMode: "
     << (this->TargetMode == REDUCTION_RATIO ? "ReductionRatio" : "NumberOfVertices") << "\n";
  os << indent << "TargetNumberOfVertices: " << this->TargetNumberOfVertices << "\n";
  os << indent << "ReductionRatio: " << this->ReductionRatio << "\n";
  os << indent << "SmoothingIterations: " << this->SmoothingIterations << "\n";
  os << indent << "MinimumClearance: " << this->MinimumClearance << "\n";
  os << indent << "CageIsValid: " << (this->CageIsValid ? "true" : "false") << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
