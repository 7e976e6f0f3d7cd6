// vtkDeformationFilter: the pipeline (ports, data objects, time, update extents) and one
// execution: its checks, the blocks of a composite input, and each block bound and mapped.
// The binding cache, the distributed steps and the map of points and geometric arrays
// have files of their own (see vtkDeformationFilterInternals.h).
#include "vtkDeformationFilter.h"
#include "vtkDeformationFilterInternals.h"

#include "DeformCellQuality.h"
#include "DeformFingerprint.h"
#include "DeformParallel.h"
#include "DeformThreads.h"

#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObjectTypes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPartitionedDataSetCollection.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

bool deform::detail::AllFinite(vtkDataSet* ds)
{
  const vtkIdType n = ds->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    ds->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      return false;
    }
  }
  return true;
}

namespace
{
using deform::detail::AllFinite;

// Whether every coordinate difference of the points is a finite double: spans beyond
// about 1.8e308 (points at -1e308 and 1e308, say) overflow in any distance.
bool SpanIsFinite(vtkDataSet* ds)
{
  double b[6];
  ds->GetBounds(b);
  return ds->GetNumberOfPoints() == 0 ||
    std::isfinite(std::hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]));
}

// Image data and rectilinear grids become structured grids with explicit points.
vtkSmartPointer<vtkPointSet> AsPointSet(vtkDataSet* input)
{
  if (auto* ps = vtkPointSet::SafeDownCast(input))
  {
    return ps;
  }
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  if (auto* image = vtkImageData::SafeDownCast(input))
  {
    image->GetExtent(extent);
  }
  else if (auto* rect = vtkRectilinearGrid::SafeDownCast(input))
  {
    rect->GetExtent(extent);
  }
  else
  {
    return nullptr;
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(input->GetNumberOfPoints());
  auto* xyz = vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0);
  vtkSMPTools::For(0, input->GetNumberOfPoints(),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        input->GetPoint(i, xyz + 3 * i);
      }
    });
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetExtent(extent);
  grid->SetPoints(points);
  grid->GetPointData()->PassData(input->GetPointData());
  grid->GetCellData()->PassData(input->GetCellData());
  grid->GetFieldData()->PassData(input->GetFieldData());
  return grid;
}
} // namespace

//------------------------------------------------------------------------------
vtkDeformationFilter::vtkDeformationFilter()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkDeformationFilter::~vtkDeformationFilter()
{
  this->SetController(nullptr);
  delete this->Internal;
}

vtkCxxSetObjectMacro(vtkDeformationFilter, Controller, vtkMultiProcessController);

std::string vtkDeformationFilter::ControlFromInput(
  vtkDataObject*, vtkMultiProcessController*, vtkSmartPointer<vtkDataObject>&)
{
  return std::string();
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::SetControlPorts(const char* controlType, bool restOptional)
{
  this->ControlDataType = controlType ? controlType : "vtkPointSet";
  this->RestControlOptional = restOptional;
  this->SetNumberOfInputPorts(3);
}

void vtkDeformationFilter::UpdateBindProgress(double fraction)
{
  this->UpdateProgress(
    this->ProgressBase + this->ProgressSpan * 0.5 * std::min(1.0, std::max(0.0, fraction)));
}

void vtkDeformationFilter::BindingParametersModified()
{
  this->BindingParametersTime.Modified();
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::AddGeometricVectorArray(const char* name)
{
  if (name && *name)
  {
    this->GeometricVectorArrays.emplace_back(name);
    this->Modified();
  }
}

void vtkDeformationFilter::ClearGeometricVectorArrays()
{
  if (!this->GeometricVectorArrays.empty())
  {
    this->GeometricVectorArrays.clear();
    this->Modified();
  }
}

int vtkDeformationFilter::GetNumberOfGeometricVectorArrays() const
{
  return static_cast<int>(this->GeometricVectorArrays.size());
}

const char* vtkDeformationFilter::GetGeometricVectorArray(int i) const
{
  return i >= 0 && i < this->GetNumberOfGeometricVectorArrays()
    ? this->GeometricVectorArrays[i].c_str()
    : nullptr;
}

void vtkDeformationFilter::AddGeometricNormalArray(const char* name)
{
  if (name && *name)
  {
    this->GeometricNormalArrays.emplace_back(name);
    this->Modified();
  }
}

void vtkDeformationFilter::ClearGeometricNormalArrays()
{
  if (!this->GeometricNormalArrays.empty())
  {
    this->GeometricNormalArrays.clear();
    this->Modified();
  }
}

int vtkDeformationFilter::GetNumberOfGeometricNormalArrays() const
{
  return static_cast<int>(this->GeometricNormalArrays.size());
}

const char* vtkDeformationFilter::GetGeometricNormalArray(int i) const
{
  return i >= 0 && i < this->GetNumberOfGeometricNormalArrays()
    ? this->GeometricNormalArrays[i].c_str()
    : nullptr;
}

//------------------------------------------------------------------------------
std::string vtkDeformationFilter::ValidateControl(vtkDataObject*, vtkDataObject*)
{
  return std::string();
}

std::string vtkDeformationFilter::Bind(vtkPointSet*, vtkDataObject*)
{
  return std::string();
}

bool vtkDeformationFilter::IsIdentity(vtkDataObject*, vtkDataObject* deformed)
{
  return deformed == nullptr;
}

std::string vtkDeformationFilter::PrepareEvaluation(vtkDataObject*, vtkDataObject*)
{
  return std::string();
}

void vtkDeformationFilter::EvaluateBoundPoints(
  vtkIdType, vtkIdType n, const double* in, double* out, double* jacobians) const
{
  this->EvaluatePositions(n, in, out, jacobians);
}

//------------------------------------------------------------------------------
int vtkDeformationFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkRectilinearGrid");
    // Composite datasets are deformed block by block here, not by the executive, so that
    // the control objects are synchronised across ranks once per execution.
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(),
    this->ControlDataType.empty() ? "vtkPointSet" : this->ControlDataType.c_str());
  if (port == 2 || this->RestControlOptional)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkDeformationFilter::FillOutputPortInformation(int, vtkInformation* info)
{
  // A point set, or a composite dataset of them: RequestDataObject makes the concrete type.
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject");
  return 1;
}

//------------------------------------------------------------------------------
int vtkDeformationFilter::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  if (!input)
  {
    return 0;
  }
  const char* outputType = nullptr;
  if (vtkPointSet::SafeDownCast(input) || vtkCompositeDataSet::SafeDownCast(input))
  {
    outputType = input->GetClassName();
  }
  else if (vtkImageData::SafeDownCast(input) || vtkRectilinearGrid::SafeDownCast(input))
  {
    outputType = "vtkStructuredGrid";
  }
  else
  {
    vtkErrorMacro(<< this->GetClassName() << " deforms a vtkPointSet, vtkImageData or "
                  << "vtkRectilinearGrid, not a " << input->GetClassName()
                  << "; convert the input first (for example with Merge Blocks).");
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(outInfo);
  if (!output || !output->IsA(outputType))
  {
    vtkSmartPointer<vtkDataObject> created =
      vtkSmartPointer<vtkDataObject>::Take(vtkDataObjectTypes::NewDataObject(outputType));
    outInfo->Set(vtkDataObject::DATA_OBJECT(), created);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkDeformationFilter::ExecuteInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The executive copies port 0's time steps; a temporal deformed control drives time too.
  if (this->GetNumberOfControlPorts() == 0 || inputVector[2]->GetNumberOfInformationObjects() == 0)
  {
    return 1;
  }
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* deformedInfo = inputVector[2]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  using SDDP = vtkStreamingDemandDrivenPipeline;
  if (deformedInfo->Has(SDDP::TIME_STEPS()) && !inInfo->Has(SDDP::TIME_STEPS()))
  {
    outInfo->CopyEntry(deformedInfo, SDDP::TIME_STEPS());
    outInfo->CopyEntry(deformedInfo, SDDP::TIME_RANGE());
  }
  else if (deformedInfo->Has(SDDP::TIME_RANGE()) && !inInfo->Has(SDDP::TIME_RANGE()))
  {
    outInfo->CopyEntry(deformedInfo, SDDP::TIME_RANGE());
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkDeformationFilter::ComputeInputUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->Superclass::ComputeInputUpdateExtent(request, inputVector, outputVector);
  // Every rank needs the whole control object, not a piece of it.
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (int port = 1; port < this->GetNumberOfInputPorts(); ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* info = inputVector[port]->GetInformationObject(c);
      info->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      info->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
      // A structured control (a lattice) whole too, not cropped to port 0's extent.
      if (info->Has(SDDP::WHOLE_EXTENT()))
      {
        info->Set(SDDP::UPDATE_EXTENT(), info->Get(SDDP::WHOLE_EXTENT()), 6);
      }
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
std::string vtkDeformationFilter::CheckControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  std::ostringstream msg;
  auto* restSet = vtkDataSet::SafeDownCast(rest);
  if (!rest && this->RestControlOptional)
  {
    if (deformed)
    {
      return "A deformed control object (port 2) is connected without a rest control object "
             "(port 1); connect both, or neither.";
    }
    return this->ValidateControl(nullptr, nullptr);
  }
  if (!restSet || restSet->GetNumberOfPoints() == 0)
  {
    msg << "The rest control object (port 1) is missing or empty; connect a "
        << this->ControlDataType << " with at least one point.";
    return msg.str();
  }
  if (!AllFinite(restSet))
  {
    return "The rest control object (port 1) has non-finite (NaN or infinite) coordinates; "
           "fix its points.";
  }
  if (!SpanIsFinite(restSet))
  {
    return "The rest control object (port 1) spans more than the largest double (its "
           "coordinates differ by more than 1.8e308); rescale it and the input.";
  }
  if (deformed)
  {
    auto* deformedSet = vtkDataSet::SafeDownCast(deformed);
    if (!deformedSet || deformedSet->GetNumberOfPoints() != restSet->GetNumberOfPoints() ||
      deformedSet->GetNumberOfCells() != restSet->GetNumberOfCells())
    {
      msg << "The deformed control object (port 2) has "
          << (deformedSet ? deformedSet->GetNumberOfPoints() : 0) << " points and "
          << (deformedSet ? deformedSet->GetNumberOfCells() : 0)
          << " cells but the rest control object (port 1) has " << restSet->GetNumberOfPoints()
          << " points and " << restSet->GetNumberOfCells()
          << " cells; the deformed control must be the rest control with moved points.";
      return msg.str();
    }
    if (!AllFinite(deformedSet))
    {
      return "The deformed control object (port 2) has non-finite (NaN or infinite) "
             "coordinates; fix its points.";
    }
    if (!SpanIsFinite(deformedSet))
    {
      return "The deformed control object (port 2) spans more than the largest double "
             "(its coordinates differ by more than 1.8e308); rescale it and the input.";
    }
  }
  return this->ValidateControl(rest, deformed);
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::Fail(vtkPointSet* output, const std::string& message)
{
  output->Initialize();
  if (this->CurrentBlockLabel.empty())
  {
    vtkErrorMacro(<< message);
  }
  else
  {
    // Name the block of a composite input that the message is about.
    vtkErrorMacro(<< "In " << this->CurrentBlockLabel << message);
  }
}

//------------------------------------------------------------------------------
namespace
{
// The name of a leaf: its own metadata's, or that of the partitioned dataset holding it.
std::string LeafName(vtkCompositeDataSet* composite, vtkCompositeDataIterator* it)
{
  if (it->HasCurrentMetaData() && it->GetCurrentMetaData()->Has(vtkCompositeDataSet::NAME()))
  {
    return it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
  }
  if (auto* collection = vtkPartitionedDataSetCollection::SafeDownCast(composite))
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    for (unsigned int p = 0; p < collection->GetNumberOfPartitionedDataSets(); ++p)
    {
      vtkPartitionedDataSet* partitioned = collection->GetPartitionedDataSet(p);
      for (unsigned int k = 0; partitioned && k < partitioned->GetNumberOfPartitions(); ++k)
      {
        if (partitioned->GetPartitionAsDataObject(k) == leaf && collection->HasMetaData(p) &&
          collection->GetMetaData(p)->Has(vtkCompositeDataSet::NAME()))
        {
          return collection->GetMetaData(p)->Get(vtkCompositeDataSet::NAME());
        }
      }
    }
  }
  return std::string();
}

vtkIdType PointsOf(vtkDataSet* ds)
{
  return ds ? ds->GetNumberOfPoints() : 0;
}
} // namespace

int vtkDeformationFilter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Every core for Deform's loops, the process's vtkSMPTools set-up left as it was.
  int result = 0;
  deform::WithDeformThreads(
    [&] { result = this->ExecuteData(request, inputVector, outputVector); });
  return result;
}

//------------------------------------------------------------------------------
std::vector<vtkDeformationFilter::Block> vtkDeformationFilter::Internals::CollectBlocks(
  vtkDataObject* inputObject, vtkDataObject* outputObject)
{
  std::vector<Block> blocks;
  auto* inputs = vtkCompositeDataSet::SafeDownCast(inputObject);
  auto* outputs = vtkCompositeDataSet::SafeDownCast(outputObject);
  if (!inputs)
  {
    Block block;
    block.Input = vtkDataSet::SafeDownCast(inputObject);
    block.Output = vtkPointSet::SafeDownCast(outputObject);
    blocks.push_back(block);
  }
  else
  {
    outputs->CopyStructure(inputs);
    auto it = vtkSmartPointer<vtkCompositeDataIterator>::Take(inputs->NewIterator());
    it->SkipEmptyNodesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
      if (!leaf)
      {
        continue; // not a dataset (a table, say): nothing to deform, left out
      }
      vtkSmartPointer<vtkPointSet> out;
      if (vtkPointSet::SafeDownCast(leaf))
      {
        out = vtkSmartPointer<vtkPointSet>::Take(vtkPointSet::SafeDownCast(leaf->NewInstance()));
      }
      else
      {
        out = vtkSmartPointer<vtkStructuredGrid>::New();
      }
      Block block;
      block.Index = static_cast<long long>(it->GetCurrentFlatIndex());
      block.Input = leaf;
      block.Output = out; // held by `outputs` from here on
      const std::string name = LeafName(inputs, it);
      std::ostringstream label;
      label << "block " << block.Index;
      if (!name.empty())
      {
        label << " ('" << name << "')";
      }
      label << ": ";
      block.Label = label.str();
      blocks.push_back(block);
      outputs->SetDataSet(it, out);
    }
  }
  vtkIdType total = 0;
  for (const Block& block : blocks)
  {
    total += PointsOf(block.Input);
  }
  vtkIdType done = 0;
  for (Block& block : blocks)
  {
    const vtkIdType n = PointsOf(block.Input);
    block.ProgressBase = total > 0 ? static_cast<double>(done) / total : 0.0;
    block.ProgressSpan = total > 0 ? static_cast<double>(n) / total : 1.0;
    done += n;
  }
  return blocks;
}

//------------------------------------------------------------------------------
int vtkDeformationFilter::ExecuteData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* inputObject = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* outputObject = vtkDataObject::GetData(outputVector, 0);
  if (!inputObject || !outputObject)
  {
    vtkErrorMacro(<< "No input or output data object; this is a pipeline set-up error.");
    return 0;
  }
  // Communicate only when the pipeline asks for one piece of several.
  this->ParallelController =
    deform::ParallelControllerFor(this->Controller, outputVector->GetInformationObject(0));
  this->CurrentBlockLabel.clear();
  Internals& I = *this->Internal;

  // 1. What every rank must do together, once per execution and before any rank-local
  //    early return: the control objects made whole on every rank (or made from the
  //    whole input), and the extent of the whole input (the finite-difference step).
  vtkSmartPointer<vtkDataObject> rest;
  vtkSmartPointer<vtkDataObject> deformed;
  std::string problem = Internals::ShareControls(this, inputVector, inputObject, rest, deformed);
  const std::string extentProblem = Internals::MeasureWholeInput(this, inputObject);
  if (problem.empty())
  {
    problem = extentProblem;
  }

  // 2. Check the parameters and the control objects, once.
  if (problem.empty() && !std::isfinite(this->FiniteDifferenceStep))
  {
    problem = "Finite Difference Step must be a number: a fraction of the input's size, "
              "from 1e-12 to 0.1.";
  }
  if (problem.empty())
  {
    problem = this->ValidateParameters();
  }
  if (problem.empty() && this->GetNumberOfControlPorts() > 0)
  {
    problem = this->CheckControl(rest, deformed);
  }
  if (!problem.empty())
  {
    outputObject->Initialize();
    vtkErrorMacro(<< problem);
    return 1;
  }
  const bool identity = this->GetNumberOfControlPorts() > 0 && this->IsIdentity(rest, deformed);
  I.RestContent = rest ? deform::ControlFingerprint(rest, this->BindingControlArrays()) : 0;
  if (!identity)
  {
    I.ForgetStaleBindings(this->BindingParametersTime.GetMTime());
  }

  // 3. The blocks: the dataset, or each leaf of a composite one.
  const std::vector<Block> blocks = Internals::CollectBlocks(inputObject, outputObject);
  const bool composite = vtkCompositeDataSet::SafeDownCast(inputObject) != nullptr;

  // 4. Bind each block that needs it, prepare the evaluation once, map each block.
  I.MarkAllUnused();
  bool prepared = false;
  bool ok = true;
  this->NumberOfInvertedCells = 0;
  this->MinimumCellVolumeRatio = std::numeric_limits<double>::infinity();
  for (const Block& block : blocks)
  {
    this->CurrentBlockLabel = block.Label;
    // Empty leaves have nothing to bind or map: they pass through.
    const bool empty = composite && PointsOf(block.Input) == 0;
    if (!this->DeformBlock(block, rest, deformed, identity || empty, prepared))
    {
      ok = false;
      break;
    }
  }
  this->CurrentBlockLabel.clear();
  this->ProgressBase = 0.0;
  this->ProgressSpan = 1.0;
  if (!(this->MinimumCellVolumeRatio < std::numeric_limits<double>::infinity()))
  {
    this->MinimumCellVolumeRatio = 1.0; // nothing measured
  }

  // 5. Inverted cells: reported, or refused (by every rank when any rank has some).
  const long long inverted = Internals::InvertedCellsToReport(this, ok);
  if (ok && inverted > 0)
  {
    std::ostringstream msg;
    msg << inverted << " cells are inverted (folded or turned inside out) by this deformation";
    if (this->RefuseInvertedCells)
    {
      msg << "; the output is empty because Refuse Inverted Cells is on. Make the deformation "
             "smaller or smoother, or move the constraints that squeeze the mesh.";
      vtkErrorMacro(<< msg.str());
      outputObject->Initialize();
      return 1;
    }
    if (this->ComputeCellQuality)
    {
      msg << " (smallest volume ratio " << this->MinimumCellVolumeRatio
          << "); see the cell array CellInverted.";
      vtkWarningMacro(<< msg.str());
    }
  }
  if (!ok)
  {
    outputObject->Initialize();
    return 1;
  }
  if (!identity)
  {
    I.ForgetUnusedBindings(); // of blocks that are gone
  }
  return 1;
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::DeformBlock(
  const Block& block, vtkDataObject* rest, vtkDataObject* deformed, bool identity, bool& prepared)
{
  vtkSmartPointer<vtkPointSet> input = block.Input ? AsPointSet(block.Input) : nullptr;
  vtkPointSet* output = block.Output;
  if (!input || !output)
  {
    if (output)
    {
      this->Fail(output,
        std::string(this->GetClassName()) +
          " needs a vtkPointSet, vtkImageData or vtkRectilinearGrid input on port 0.");
    }
    return false;
  }
  this->ProgressBase = block.ProgressBase;
  this->ProgressSpan = block.ProgressSpan;
  this->ProgressOffset = 0.0;

  // Bind (only when the block, the rest control or a binding parameter changed), then
  // prepare the evaluation once per execution: it depends on the controls alone.
  if (!identity)
  {
    if (!this->BindBlock(block, input, rest))
    {
      return false;
    }
    if (!prepared)
    {
      const std::string problem = this->PrepareEvaluation(rest, deformed);
      if (!problem.empty())
      {
        this->Fail(output, problem);
        return false;
      }
      if (this->CheckAbort())
      {
        output->Initialize(); // aborted while preparing (a greedy fit's rounds): no error
        return false;
      }
      prepared = true;
    }
  }

  // Evaluate: map the points, and carry the geometric arrays through the map.
  this->SetProgressText("Deforming");
  output->CopyStructure(input);
  output->GetPointData()->PassData(input->GetPointData());
  output->GetCellData()->PassData(input->GetCellData());
  output->GetFieldData()->PassData(input->GetFieldData());
  if (!this->MapPoints(input, output, identity))
  {
    return false;
  }
  if (!identity)
  {
    this->MapCellArrays(input, output);
    this->AddOutputPointArrays(output);
  }
  if (this->ComputeCellQuality || this->RefuseInvertedCells)
  {
    this->MeasureCells(input, output);
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::MeasureCells(vtkPointSet* input, vtkPointSet* output)
{
  const deform::CellQuality q = deform::MeasureCellQuality(input, output, this->ComputeCellQuality);
  this->NumberOfInvertedCells += q.Inverted;
  if (q.Measured > 0)
  {
    this->MinimumCellVolumeRatio = std::min(this->MinimumCellVolumeRatio, q.MinimumRatio);
  }
  if (!this->ComputeCellQuality)
  {
    return;
  }
  output->GetCellData()->AddArray(q.Ratio);
  output->GetCellData()->AddArray(q.Folded);
  vtkNew<vtkIdTypeArray> count;
  count->SetName("NumberOfInvertedCells");
  count->InsertNextValue(q.Inverted);
  output->GetFieldData()->AddArray(count);
  vtkNew<vtkDoubleArray> minimum;
  minimum->SetName("MinimumCellVolumeRatio");
  minimum->InsertNextValue(q.Measured > 0 ? q.MinimumRatio : 1.0);
  output->GetFieldData()->AddArray(minimum);
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ComputeDisplacement: " << this->ComputeDisplacement << "\n";
  os << indent << "ComputeJacobianDeterminant: " << this->ComputeJacobianDeterminant << "\n";
  os << indent << "TransformNormals: " << this->TransformNormals << "\n";
  os << indent << "TransformVectors: " << this->TransformVectors << "\n";
  os << indent << "FiniteDifferenceStep: " << this->FiniteDifferenceStep << "\n";
  os << indent << "GeometricVectorArrays:";
  for (const auto& name : this->GeometricVectorArrays)
  {
    os << " " << name;
  }
  os << "\n" << indent << "GeometricNormalArrays:";
  for (const auto& name : this->GeometricNormalArrays)
  {
    os << " " << name;
  }
  os << "\n" << indent << "BindCount: " << this->BindCount << "\n";
  os << indent << "NumberOfInvertedPoints: " << this->NumberOfInvertedPoints << "\n";
  os << indent << "ComputeCellQuality: " << this->ComputeCellQuality << "\n";
  os << indent << "RefuseInvertedCells: " << this->RefuseInvertedCells << "\n";
  os << indent << "NumberOfInvertedCells: " << this->NumberOfInvertedCells << "\n";
  os << indent << "MinimumCellVolumeRatio: " << this->MinimumCellVolumeRatio << "\n";
  os << indent << "NumberOfControlPorts: " << this->GetNumberOfControlPorts() << "\n";
  os << indent << "NumberOfBindings: " << this->GetNumberOfBindings() << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
