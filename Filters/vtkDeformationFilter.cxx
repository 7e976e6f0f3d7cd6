#include "vtkDeformationFilter.h"

#include "DeformFingerprint.h"
#include "DeformCellQuality.h"
#include "DeformParallel.h"
#include "DeformThreads.h"

#include "vtkArrayDispatch.h"
#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPartitionedDataSetCollection.h"
#include "vtkDataArrayRange.h"
#include "vtkDataObjectTypes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

namespace
{
// Points are mapped in blocks through small stack buffers, so that subclasses see plain
// double arrays whatever the input's precision, at no extra memory.
constexpr vtkIdType BlockSize = 256;
// Work is split into this many sequential chunks, between which progress is reported.
constexpr int ProgressChunks = 10;

bool AllFinite(vtkDataSet* ds)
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
  vtkSMPTools::For(0, input->GetNumberOfPoints(), [&](vtkIdType b, vtkIdType e) {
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

inline double Det3(const double* J)
{
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
    J[2] * (J[3] * J[7] - J[4] * J[6]);
}

// n' = cof(J) n = det(J) J^-T n, normalised: J^-T n where J keeps orientation, and the
// deformed faces' own winding where J inverts it (det J < 0). Rows r0, r1, r2 of J give
// cof(J) = [r1 x r2; r2 x r0; r0 x r1]. A degenerate J (zero result) keeps the normal.
inline void TransformNormal(const double* J, const double n[3], double out[3])
{
  const double* r0 = J;
  const double* r1 = J + 3;
  const double* r2 = J + 6;
  double c[3][3];
  c[0][0] = r1[1] * r2[2] - r1[2] * r2[1];
  c[0][1] = r1[2] * r2[0] - r1[0] * r2[2];
  c[0][2] = r1[0] * r2[1] - r1[1] * r2[0];
  c[1][0] = r2[1] * r0[2] - r2[2] * r0[1];
  c[1][1] = r2[2] * r0[0] - r2[0] * r0[2];
  c[1][2] = r2[0] * r0[1] - r2[1] * r0[0];
  c[2][0] = r0[1] * r1[2] - r0[2] * r1[1];
  c[2][1] = r0[2] * r1[0] - r0[0] * r1[2];
  c[2][2] = r0[0] * r1[1] - r0[1] * r1[0];
  double len2 = 0;
  for (int k = 0; k < 3; ++k)
  {
    out[k] = c[k][0] * n[0] + c[k][1] * n[1] + c[k][2] * n[2];
    len2 += out[k] * out[k];
  }
  if (len2 > 0 && std::isfinite(len2))
  {
    const double inv = 1.0 / std::sqrt(len2);
    out[0] *= inv;
    out[1] *= inv;
    out[2] *= inv;
  }
  else
  {
    out[0] = n[0];
    out[1] = n[1];
    out[2] = n[2];
  }
}

inline void TransformVector(const double* J, const double v[3], double out[3])
{
  for (int r = 0; r < 3; ++r)
  {
    out[r] = J[3 * r] * v[0] + J[3 * r + 1] * v[1] + J[3 * r + 2] * v[2];
  }
}

// Maps a range of points through `evaluate` in blocks, from the input's array type to the
// output's, and flags non-finite input coordinates on the way.
} // namespace

// A 3-component array carried through the map: vectors by J, normals by J^-T.
struct vtkDeformationFilter::GeometricArray
{
  vtkDataArray* In;
  vtkSmartPointer<vtkDataArray> Out;
  bool IsNormal;
  int Attribute; // vtkDataSetAttributes::NORMALS or VECTORS if active, else -1
};

namespace
{
using GeometricArray = vtkDeformationFilter::GeometricArray;

template <typename T>
void TransformTuples(const T* in, T* out, vtkIdType n, const double* J, bool normal)
{
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v[3] = { static_cast<double>(in[3 * i]), static_cast<double>(in[3 * i + 1]),
      static_cast<double>(in[3 * i + 2]) };
    double w[3];
    if (normal)
    {
      TransformNormal(J + 9 * i, v, w);
    }
    else
    {
      TransformVector(J + 9 * i, v, w);
    }
    out[3 * i] = static_cast<T>(w[0]);
    out[3 * i + 1] = static_cast<T>(w[1]);
    out[3 * i + 2] = static_cast<T>(w[2]);
  }
}

// Transforms tuples first .. first + n - 1 of each array with their Jacobians `J`.
void TransformBlock(
  const std::vector<GeometricArray>& arrays, vtkIdType first, vtkIdType n, const double* J)
{
  for (const auto& a : arrays)
  {
    auto* inF = vtkArrayDownCast<vtkFloatArray>(a.In);
    auto* outF = vtkArrayDownCast<vtkFloatArray>(a.Out);
    auto* inD = vtkArrayDownCast<vtkDoubleArray>(a.In);
    auto* outD = vtkArrayDownCast<vtkDoubleArray>(a.Out);
    if (inF && outF)
    {
      TransformTuples(inF->GetPointer(3 * first), outF->GetPointer(3 * first), n, J, a.IsNormal);
    }
    else if (inD && outD)
    {
      TransformTuples(inD->GetPointer(3 * first), outD->GetPointer(3 * first), n, J, a.IsNormal);
    }
    else
    {
      for (vtkIdType i = 0; i < n; ++i)
      {
        double v[3];
        double w[3];
        a.In->GetTuple(first + i, v);
        if (a.IsNormal)
        {
          TransformNormal(J + 9 * i, v, w);
        }
        else
        {
          TransformVector(J + 9 * i, v, w);
        }
        a.Out->SetTuple(first + i, w);
      }
    }
  }
}

// Writes n 3-vectors (or scalars) of doubles into a float or double array at `first`.
void WriteTuples(vtkDataArray* array, vtkIdType first, vtkIdType n, const double* values)
{
  const int c = array->GetNumberOfComponents();
  if (auto* f = vtkArrayDownCast<vtkFloatArray>(array))
  {
    float* out = f->GetPointer(c * first);
    for (vtkIdType i = 0; i < c * n; ++i)
    {
      out[i] = static_cast<float>(values[i]);
    }
  }
  else
  {
    std::copy(values, values + c * n, vtkArrayDownCast<vtkDoubleArray>(array)->GetPointer(c * first));
  }
}

// Converts a range of points, in blocks, from the input's array type to doubles, hands
// each block to `process` (which maps it), and writes the mapped block to the output's
// array type. Flags non-finite input coordinates on the way.
template <typename Process>
struct MapPointsWorker
{
  Process& Run;
  vtkIdType Begin;
  vtkIdType End;
  std::atomic<bool> NonFinite{ false };       // an input point is not finite
  std::atomic<bool> NonFiniteOutput{ false }; // a mapped point is not finite

  MapPointsWorker(Process& run, vtkIdType begin, vtkIdType end)
    : Run(run)
    , Begin(begin)
    , End(end)
  {
  }

  template <typename InArray, typename OutArray>
  void operator()(InArray* inArray, OutArray* outArray)
  {
    vtkSMPTools::For(this->Begin, this->End, 4 * BlockSize, [&](vtkIdType b, vtkIdType e) {
      const auto in = vtk::DataArrayTupleRange<3>(inArray, b, e);
      auto out = vtk::DataArrayTupleRange<3>(outArray, b, e);
      double bufIn[3 * BlockSize];
      double bufOut[3 * BlockSize];
      bool finite = true;
      bool finiteOut = true;
      for (vtkIdType s = b; s < e; s += BlockSize)
      {
        const vtkIdType n = std::min(BlockSize, e - s);
        for (vtkIdType i = 0; i < n; ++i)
        {
          const auto p = in[s - b + i];
          bufIn[3 * i] = static_cast<double>(p[0]);
          bufIn[3 * i + 1] = static_cast<double>(p[1]);
          bufIn[3 * i + 2] = static_cast<double>(p[2]);
          finite &= std::isfinite(bufIn[3 * i]) && std::isfinite(bufIn[3 * i + 1]) &&
            std::isfinite(bufIn[3 * i + 2]);
        }
        this->Run(s, n, bufIn, bufOut);
        using OutValue = vtk::GetAPIType<OutArray>;
        for (vtkIdType i = 0; i < n; ++i)
        {
          auto q = out[s - b + i];
          q[0] = static_cast<OutValue>(bufOut[3 * i]);
          q[1] = static_cast<OutValue>(bufOut[3 * i + 1]);
          q[2] = static_cast<OutValue>(bufOut[3 * i + 2]);
          finiteOut &= std::isfinite(static_cast<double>(q[0])) &&
            std::isfinite(static_cast<double>(q[1])) && std::isfinite(static_cast<double>(q[2]));
        }
      }
      if (!finite)
      {
        this->NonFinite = true;
      }
      if (!finiteOut)
      {
        this->NonFiniteOutput = true;
      }
    });
  }
};

// One binding: what it was made from, and the method's results (null for a method that
// keeps one binding only, in its own members).
struct BindingSlot
{
  vtkDataSet* Input = nullptr; // identity and time first: the cheap check
  vtkMTimeType InputMTime = 0;
  std::uint64_t InputContent = 0; // then the content
  std::uint64_t RestContent = 0;
  vtkMTimeType ParametersTime = 0;
  std::shared_ptr<vtkDeformationFilter::Binding> Data;
  bool Used = false; // by the current execution
};

} // namespace

// A leaf of the input (or the input itself) and its output.
struct vtkDeformationFilter::Block
{
  long long Index = 0;          // flat index in a composite input, 0 otherwise
  vtkDataSet* Input = nullptr;  // as given
  vtkPointSet* Output = nullptr;
  std::string Label;            // "block 3 ('wing'): " in a composite input, else ""
  double ProgressBase = 0.0;    // its share of the progress range
  double ProgressSpan = 1.0;
};

struct vtkDeformationFilter::Internals
{
  // By flat index; -1 is the one binding of a method whose bind ignores the input.
  std::map<long long, BindingSlot> Slots;
  long long Binding = 0;        // the slot being bound
  std::uint64_t RestContent = 0; // this execution's rest control
};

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

int vtkDeformationFilter::GetNumberOfBindings() const
{
  return static_cast<int>(this->Internal->Slots.size());
}

double vtkDeformationFilter::GetBindingMemorySize() const
{
  double bytes = 0.0;
  for (const auto& slot : this->Internal->Slots)
  {
    bytes += slot.second.Data ? static_cast<double>(slot.second.Data->GetMemorySize()) : 0.0;
  }
  return bytes;
}

std::size_t vtkDeformationFilter::GetBindingMemoryOfOtherBlocks() const
{
  std::size_t bytes = 0;
  for (const auto& slot : this->Internal->Slots)
  {
    if (slot.first != this->Internal->Binding && slot.second.Data)
    {
      bytes += slot.second.Data->GetMemorySize();
    }
  }
  return bytes;
}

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
std::vector<GeometricArray> vtkDeformationFilter::CollectGeometricArrays(
  vtkDataSetAttributes* attributes, vtkIdType expectedTuples)
{
  std::vector<GeometricArray> arrays;
  auto add = [&](vtkDataArray* array, bool isNormal) {
    if (!array)
    {
      return;
    }
    for (const auto& a : arrays)
    {
      if (a.In == array)
      {
        return;
      }
    }
    if (array->GetNumberOfComponents() != 3)
    {
      vtkWarningMacro(<< "Array '" << (array->GetName() ? array->GetName() : "")
                      << "' has " << array->GetNumberOfComponents()
                      << " components, not 3; it is passed through untransformed.");
      return;
    }
    if (array->GetNumberOfTuples() != expectedTuples)
    {
      vtkWarningMacro(<< "Array '" << (array->GetName() ? array->GetName() : "") << "' has "
                      << array->GetNumberOfTuples() << " tuples for " << expectedTuples
                      << " points or cells; it is passed through untransformed.");
      return;
    }
    GeometricArray a;
    a.In = array;
    a.Out = vtkSmartPointer<vtkDataArray>::Take(array->NewInstance());
    a.Out->SetName(array->GetName());
    a.Out->SetNumberOfComponents(3);
    a.Out->SetNumberOfTuples(array->GetNumberOfTuples());
    a.IsNormal = isNormal;
    a.Attribute = array == attributes->GetNormals() ? vtkDataSetAttributes::NORMALS
      : array == attributes->GetVectors()           ? vtkDataSetAttributes::VECTORS
                                                    : -1;
    arrays.push_back(a);
  };
  if (this->TransformNormals)
  {
    add(attributes->GetNormals(), true);
  }
  if (this->TransformVectors)
  {
    add(attributes->GetVectors(), false);
  }
  for (const auto& name : this->GeometricNormalArrays)
  {
    add(attributes->GetArray(name.c_str()), true);
  }
  for (const auto& name : this->GeometricVectorArrays)
  {
    add(attributes->GetArray(name.c_str()), false);
  }
  return arrays;
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::InstallGeometricArrays(
  const std::vector<GeometricArray>& arrays, vtkDataSetAttributes* output)
{
  for (const auto& a : arrays)
  {
    if (a.Attribute >= 0)
    {
      output->SetAttribute(a.Out, a.Attribute);
    }
    else
    {
      output->AddArray(a.Out);
    }
  }
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::JacobiansOfPositions(
  vtkIdType n, const double* positions, double* jacobians, double step) const
{
  double mapped[3 * BlockSize];
  for (vtkIdType s = 0; s < n; s += BlockSize)
  {
    const vtkIdType m = std::min(BlockSize, n - s);
    if (this->HasAnalyticJacobian())
    {
      this->EvaluatePositions(m, positions + 3 * s, mapped, jacobians + 9 * s);
      continue;
    }
    // Central differences: J(r, c) = (f(x + h e_c) - f(x - h e_c))_r / 2h.
    double probe[18 * BlockSize];
    double probed[18 * BlockSize];
    for (vtkIdType i = 0; i < m; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        for (int sign = 0; sign < 2; ++sign)
        {
          double* q = probe + 3 * (6 * i + 2 * c + sign);
          std::copy(positions + 3 * (s + i), positions + 3 * (s + i) + 3, q);
          q[c] += sign ? -step : step;
        }
      }
    }
    this->EvaluatePositions(6 * m, probe, probed, nullptr);
    for (vtkIdType i = 0; i < m; ++i)
    {
      double* J = jacobians + 9 * (s + i);
      for (int c = 0; c < 3; ++c)
      {
        const double* plus = probed + 3 * (6 * i + 2 * c);
        const double* minus = plus + 3;
        for (int r = 0; r < 3; ++r)
        {
          J[3 * r + c] = (plus[r] - minus[r]) / (2 * step);
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::MapPoints(vtkPointSet* input, vtkPointSet* output, bool identity)
{
  vtkPoints* inPoints = input->GetPoints();
  const vtkIdType n = input->GetNumberOfPoints();
  this->NumberOfInvertedPoints = 0;
  if (!inPoints || n == 0)
  {
    return true;
  }

  // What each block produces besides its points.
  const std::vector<GeometricArray> arrays =
    identity ? std::vector<GeometricArray>() : this->CollectGeometricArrays(input->GetPointData(), n);
  const int type = inPoints->GetDataType();
  const int outType = type == VTK_FLOAT || type == VTK_DOUBLE ? type : VTK_DOUBLE;
  auto newArray = [&](const char* name, int components) {
    auto a = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(outType));
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(n);
    return a;
  };
  vtkSmartPointer<vtkDataArray> displacement =
    this->ComputeDisplacement ? newArray("Displacement", 3) : nullptr;
  vtkSmartPointer<vtkDataArray> determinant =
    this->ComputeJacobianDeterminant ? newArray("JacobianDeterminant", 1) : nullptr;

  if (identity)
  {
    output->SetPoints(inPoints);
    if (displacement)
    {
      displacement->Fill(0.0);
      output->GetPointData()->AddArray(displacement);
    }
    if (determinant)
    {
      determinant->Fill(1.0);
      output->GetPointData()->AddArray(determinant);
    }
    return true;
  }

  vtkNew<vtkPoints> outPoints;
  outPoints->SetDataType(outType);
  outPoints->SetNumberOfPoints(n);

  const bool needJacobian = determinant || !arrays.empty();
  const bool analytic = this->HasAnalyticJacobian();
  const double step = this->FiniteDifferenceStep * this->FiniteDifferenceLength;
  std::atomic<vtkIdType> inverted{ 0 };
  auto process = [&](vtkIdType first, vtkIdType m, const double* in, double* out) {
    double J[9 * BlockSize];
    this->EvaluateBoundPoints(first, m, in, out, needJacobian && analytic ? J : nullptr);
    if (displacement)
    {
      double d[3 * BlockSize];
      for (vtkIdType i = 0; i < 3 * m; ++i)
      {
        d[i] = out[i] - in[i];
      }
      WriteTuples(displacement, first, m, d);
    }
    if (!needJacobian)
    {
      return;
    }
    if (!analytic)
    {
      this->JacobiansOfPositions(m, in, J, step);
    }
    TransformBlock(arrays, first, m, J);
    double det[BlockSize];
    vtkIdType folded = 0;
    for (vtkIdType i = 0; i < m; ++i)
    {
      det[i] = Det3(J + 9 * i);
      folded += det[i] <= 0 ? 1 : 0;
    }
    if (folded)
    {
      inverted += folded;
    }
    if (determinant)
    {
      WriteTuples(determinant, first, m, det);
    }
  };

  const vtkIdType chunk =
    std::max<vtkIdType>(64 * BlockSize, (n + ProgressChunks - 1) / ProgressChunks);
  bool nonFinite = false;
  bool nonFiniteOutput = false;
  for (vtkIdType begin = 0; begin < n && !nonFinite && !nonFiniteOutput; begin += chunk)
  {
    const vtkIdType end = std::min(n, begin + chunk);
    MapPointsWorker<decltype(process)> worker(process, begin, end);
    using Dispatcher =
      vtkArrayDispatch::Dispatch2ByValueType<vtkArrayDispatch::AllTypes, vtkArrayDispatch::Reals>;
    if (!Dispatcher::Execute(inPoints->GetData(), outPoints->GetData(), worker))
    {
      worker(inPoints->GetData(), outPoints->GetData());
    }
    nonFinite = worker.NonFinite;
    nonFiniteOutput = worker.NonFiniteOutput;
    this->UpdateProgress(this->ProgressBase +
      this->ProgressSpan *
        (this->ProgressOffset + (1.0 - this->ProgressOffset) * static_cast<double>(end) / n));
    if (this->CheckAbort())
    {
      output->Initialize();
      return false;
    }
  }
  if (nonFinite)
  {
    this->Fail(output, "The input has non-finite (NaN or infinite) point coordinates; remove "
                       "or fix those points before deforming.");
    return false;
  }
  if (nonFiniteOutput)
  {
    // A safety net: no method should get here, but a non-finite result is never passed on.
    this->Fail(output, "The deformation came out non-finite (NaN or infinite) at some "
                       "points: the input's coordinates or the control's values are too "
                       "large for this method (or for the output's float points, beyond "
                       "3.4e38); rescale the data and the control.");
    return false;
  }

  output->SetPoints(outPoints);
  this->InstallGeometricArrays(arrays, output->GetPointData());
  if (displacement)
  {
    output->GetPointData()->AddArray(displacement);
  }
  if (determinant)
  {
    output->GetPointData()->AddArray(determinant);
  }
  if (needJacobian)
  {
    this->NumberOfInvertedPoints = inverted;
    if (this->NumberOfInvertedPoints > 0)
    {
      vtkWarningMacro(<< this->NumberOfInvertedPoints << " of " << n
                      << " points are inverted (det J <= 0): the deformation folds space "
                         "there, and cells around them are turned inside out.");
    }
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::MapCellArrays(vtkPointSet* input, vtkPointSet* output)
{
  const std::vector<GeometricArray> arrays =
    this->CollectGeometricArrays(input->GetCellData(), input->GetNumberOfCells());
  const vtkIdType nc = input->GetNumberOfCells();
  if (arrays.empty() || nc == 0)
  {
    return;
  }
  // J at each cell's centre (the mean of its points).
  std::vector<double> centres(3 * nc, 0.0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    input->GetCellPoints(c, ids);
    const vtkIdType m = ids->GetNumberOfIds();
    for (vtkIdType k = 0; k < m; ++k)
    {
      double x[3];
      input->GetPoint(ids->GetId(k), x);
      for (int d = 0; d < 3; ++d)
      {
        centres[3 * c + d] += x[d] / m;
      }
    }
  }
  const double step = this->FiniteDifferenceStep * this->FiniteDifferenceLength;
  vtkSMPTools::For(0, nc, BlockSize, [&](vtkIdType b, vtkIdType e) {
    double J[9 * BlockSize];
    for (vtkIdType s = b; s < e; s += BlockSize)
    {
      const vtkIdType m = std::min(BlockSize, e - s);
      this->JacobiansOfPositions(m, centres.data() + 3 * s, J, step);
      TransformBlock(arrays, s, m, J);
    }
  });
  this->InstallGeometricArrays(arrays, output->GetCellData());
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

  // 1. What every rank must do together, once per execution and before any rank-local
  //    early return: the control objects made whole on every rank (or made from the
  //    whole input), and the extent of the whole input (the finite-difference step).
  vtkSmartPointer<vtkDataObject> rest;
  vtkSmartPointer<vtkDataObject> deformed;
  std::string problem;
  if (this->GetNumberOfControlPorts() > 0)
  {
    rest = deform::ShareControl(this->ParallelController,
      inputVector[1]->GetNumberOfInformationObjects() > 0 ? vtkDataObject::GetData(inputVector[1], 0)
                                                           : nullptr);
    deformed = inputVector[2]->GetNumberOfInformationObjects() > 0
      ? deform::ShareControl(this->ParallelController, vtkDataObject::GetData(inputVector[2], 0))
      : nullptr;
    if (this->RestControlOptional)
    {
      problem = this->ControlFromInput(inputObject, this->ParallelController, rest);
    }
  }
  double bounds[6];
  deform::GlobalBounds(this->ParallelController, inputObject, bounds);
  // (std::hypot: no overflow of the squares at 1e200.)
  const double diagonal = bounds[0] <= bounds[1]
    ? std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    : 0.0;
  this->FiniteDifferenceLength = diagonal > 0 && std::isfinite(diagonal) ? diagonal : 1.0;
  // (Non-finite points are reported as such, when binding or mapping.)
  const bool finiteBounds = std::isfinite(bounds[0]) && std::isfinite(bounds[1]) &&
    std::isfinite(bounds[2]) && std::isfinite(bounds[3]) && std::isfinite(bounds[4]) &&
    std::isfinite(bounds[5]);
  if (problem.empty() && bounds[0] <= bounds[1] && finiteBounds && !std::isfinite(diagonal))
  {
    problem = "The input spans more than the largest double (its coordinates differ by "
              "more than 1.8e308, so no distance between its points can be computed); "
              "rescale it.";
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
  this->Internal->RestContent =
    rest ? deform::ControlFingerprint(rest, this->BindingControlArrays()) : 0;
  if (!identity)
  {
    // Bindings of another rest control or other parameters are stale: every block binds
    // again, and the method's shared state (the prepared control) is rebuilt by that.
    const vtkMTimeType parameters = this->BindingParametersTime.GetMTime();
    for (auto s = this->Internal->Slots.begin(); s != this->Internal->Slots.end();)
    {
      const bool stale = s->second.RestContent != this->Internal->RestContent ||
        s->second.ParametersTime != parameters;
      s = stale ? this->Internal->Slots.erase(s) : std::next(s);
    }
  }

  // 3. The blocks: the dataset, or each leaf of a composite one.
  std::vector<Block> blocks;
  auto* inputs = vtkCompositeDataSet::SafeDownCast(inputObject);
  auto* outputs = vtkCompositeDataSet::SafeDownCast(outputObject);
  std::vector<vtkSmartPointer<vtkPointSet>> made; // the output leaves
  vtkSmartPointer<vtkCompositeDataIterator> it;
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
    it = vtkSmartPointer<vtkCompositeDataIterator>::Take(inputs->NewIterator());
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
      block.Output = out;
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
      made.push_back(out);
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

  // 4. Bind each block that needs it, prepare the evaluation once, map each block.
  for (auto& slot : this->Internal->Slots)
  {
    slot.second.Used = false;
  }
  bool prepared = false;
  bool ok = true;
  this->NumberOfInvertedCells = 0;
  this->MinimumCellVolumeRatio = std::numeric_limits<double>::infinity();
  for (const Block& block : blocks)
  {
    this->CurrentBlockLabel = block.Label;
    // Empty leaves have nothing to bind or map: they pass through.
    const bool empty = inputs && PointsOf(block.Input) == 0;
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
  // Inverted cells: reported, or refused (by every rank when any rank has some; every
  // rank gets here, a failed one with its count of 0).
  long long inverted = ok ? static_cast<long long>(this->NumberOfInvertedCells) : 0;
  if (this->RefuseInvertedCells)
  {
    std::vector<double> total{ static_cast<double>(inverted) };
    deform::SumOverRanks(this->ParallelController, total);
    inverted = static_cast<long long>(total[0]);
  }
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
  // The bindings of blocks that are gone.
  if (!identity)
  {
    for (auto s = this->Internal->Slots.begin(); s != this->Internal->Slots.end();)
    {
      s = s->second.Used ? std::next(s) : this->Internal->Slots.erase(s);
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::BindBlock(const Block& block, vtkPointSet* input, vtkDataObject* rest)
{
  Internals& I = *this->Internal;
  const bool perInput = this->BindDependsOnInput();
  const long long index = perInput ? block.Index : -1;
  const vtkMTimeType parameters = this->BindingParametersTime.GetMTime();
  auto sameControl = [&](const BindingSlot& slot) {
    return slot.RestContent == I.RestContent && slot.ParametersTime == parameters;
  };
  auto use = [&](BindingSlot& slot) {
    slot.Used = true;
    if (slot.Data)
    {
      this->SetCurrentBinding(slot.Data);
    }
    return true;
  };

  // The binding of this block, by identity and time, then by content (a new object with
  // the same points, as readers make at every time step; or a renumbered block).
  auto found = I.Slots.find(index);
  if (found != I.Slots.end() && sameControl(found->second) &&
    (!perInput ||
      (found->second.Input == block.Input &&
        found->second.InputMTime == block.Input->GetMTime())))
  {
    return use(found->second);
  }
  const std::uint64_t content =
    perInput ? deform::InputFingerprint(input, this->BindingInputArrays()) : 0;
  if (perInput)
  {
    BindingSlot* same = nullptr;
    if (found != I.Slots.end() && sameControl(found->second) &&
      found->second.InputContent == content)
    {
      same = &found->second;
    }
    for (auto& slot : I.Slots)
    {
      if (!same && slot.second.Data && sameControl(slot.second) &&
        slot.second.InputContent == content)
      {
        same = &slot.second;
      }
    }
    if (same)
    {
      BindingSlot& slot = I.Slots[index];
      if (&slot != same)
      {
        slot = *same;
      }
      slot.Input = block.Input;
      slot.InputMTime = block.Input->GetMTime();
      return use(slot);
    }
  }

  // Bind.
  // Nothing is bound to non-finite points (the methods' searches and solves would fail
  // in ways that say nothing about the cause, or crash).
  if (!AllFinite(input))
  {
    I.Slots.clear();
    this->Fail(block.Output, "The input has non-finite (NaN or infinite) point coordinates; "
                             "remove or fix those points before deforming.");
    return false;
  }
  I.Binding = index;
  I.Slots.erase(index);
  this->SetProgressText("Binding");
  this->UpdateBindProgress(0.0);
  const std::string problem = this->Bind(input, rest);
  ++this->BindCount;
  this->UpdateBindProgress(1.0);
  this->ProgressOffset = 0.5;
  if (!problem.empty() || this->CheckAbort())
  {
    // A failed or aborted bind may leave the method's shared state half made: bind every
    // block again next time. Aborted: an empty output, without an error.
    I.Slots.clear();
    if (problem.empty() || problem == "aborted")
    {
      block.Output->Initialize();
    }
    else
    {
      this->Fail(block.Output, problem);
    }
    return false;
  }
  BindingSlot slot;
  slot.Input = block.Input;
  slot.InputMTime = block.Input->GetMTime();
  slot.InputContent = content;
  slot.RestContent = I.RestContent;
  slot.ParametersTime = parameters;
  slot.Data = this->GetCurrentBinding();
  slot.Used = true;
  if (!slot.Data)
  {
    I.Slots.clear(); // the method keeps one binding: the others are gone
  }
  I.Slots[index] = slot;
  return true;
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::DeformBlock(const Block& block, vtkDataObject* rest,
  vtkDataObject* deformed, bool identity, bool& prepared)
{
  vtkSmartPointer<vtkPointSet> input = block.Input ? AsPointSet(block.Input) : nullptr;
  vtkPointSet* output = block.Output;
  if (!input || !output)
  {
    if (output)
    {
      this->Fail(output, std::string(this->GetClassName()) +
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
  const deform::CellQuality q =
    deform::MeasureCellQuality(input, output, this->ComputeCellQuality);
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
