#include "vtkWireDeformation.h"

#include "DeformArrayNames.h"

#include "DeformCellUtilities.h"
#include "DeformEigenAdapters.h"
#include "WireDeformation.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkWireDeformation);

namespace
{
constexpr const char* RadiusArray = "DropoffRadius";
constexpr const char* ScaleArray = "Scale";
constexpr const char* RotationArray = "RotationAmount";

// The value of cell-data array `name` for line cell `line` of `curves` (its cell id follows
// the vertex cells), or `fallback` when there is no such array.
double LineValue(vtkPolyData* curves, const char* name, vtkIdType line, double fallback)
{
  vtkDataArray* array = curves ? curves->GetCellData()->GetArray(name) : nullptr;
  const vtkIdType cell = curves ? curves->GetNumberOfVerts() + line : 0;
  if (!array || cell >= array->GetNumberOfTuples())
  {
    return fallback;
  }
  return array->GetComponent(cell, 0);
}
} // namespace

namespace
{
// What a bind found for one input: the influences of each point, in blocks of BlockSize
// points (filled in parallel, kept as they are: no joined copy). Point i of block b has
// Blocks[b][Start[i] .. end), end being the next point's start, or the block's size for its
// last point.
struct WireBinding : vtkDeformationFilter::Binding
{
  static constexpr vtkIdType BlockSize = 4096;
  std::vector<std::vector<deform::WireInfluence>> Blocks;
  std::vector<std::uint32_t> Start;

  // The influences of bound point i.
  std::pair<const deform::WireInfluence*, std::size_t> Of(vtkIdType i) const
  {
    const auto& block = this->Blocks[i / BlockSize];
    const std::size_t begin = this->Start[i];
    const bool last =
      (i + 1) % BlockSize == 0 || i + 1 == static_cast<vtkIdType>(this->Start.size());
    const std::size_t end = last ? block.size() : this->Start[i + 1];
    return { block.data() + begin, end - begin };
  }

  std::size_t GetMemorySize() const override
  {
    std::size_t bytes = this->Start.size() * sizeof(std::uint32_t);
    for (const auto& block : this->Blocks)
    {
      bytes += block.size() * sizeof(deform::WireInfluence);
    }
    return bytes;
  }
};
} // namespace

struct vtkWireDeformation::Internals
{
  deform::WireReference Reference; // the rest wires (the same for every block)
  deform::WireShape Shape;         // the deformed wires
  std::shared_ptr<WireBinding> Bound = std::make_shared<WireBinding>(); // the block evaluated
};

vtkWireDeformation::vtkWireDeformation()
  : Internal(new Internals)
{
  this->SetControlPorts("vtkPolyData");
}

vtkWireDeformation::~vtkWireDeformation()
{
  delete this->Internal;
}

void vtkWireDeformation::SetDropoffRadius(double r)
{
  if (r != this->DropoffRadius)
  {
    this->DropoffRadius = r;
    this->BindingParametersModified();
  }
}

void vtkWireDeformation::SetFalloff(int falloff)
{
  falloff = std::min(std::max(falloff, static_cast<int>(QUARTIC)), static_cast<int>(WENDLAND));
  if (falloff != this->Falloff)
  {
    this->Falloff = falloff;
    this->BindingParametersModified();
  }
}

void vtkWireDeformation::SetTwistArrayName(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->TwistArrayName)
  {
    this->TwistArrayName = value;
    this->Modified();
  }
}

std::string vtkWireDeformation::ValidateParameters()
{
  if (!(this->DropoffRadius > 0.0) || !std::isfinite(this->DropoffRadius))
  {
    std::ostringstream msg;
    msg << "DropoffRadius is " << this->DropoffRadius
        << "; it must be positive: the distance from the wire beyond which points stay. (In "
           "ParaView its default is a tenth of the input's extent, which comes out negative "
           "when the input had not been updated before the filter was made.)";
    return msg.str();
  }
  if (!std::isfinite(this->Scale) || !std::isfinite(this->RotationAmount) ||
    !std::isfinite(this->Localization))
  {
    return "Scale, RotationAmount and Localization must be finite numbers.";
  }
  return std::string();
}

std::string vtkWireDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  auto* curves = vtkPolyData::SafeDownCast(rest);
  if (!curves || curves->GetNumberOfLines() == 0)
  {
    return "the reference curves (port 1) have no lines: give one polyline per wire (for "
           "example from Poly Line Source or Spline Source).";
  }
  auto* wires = vtkPolyData::SafeDownCast(deformed);
  if (wires && !deform::SameCells(curves->GetLines(), wires->GetLines()))
  {
    return "the deformed wires (port 2) must have the same lines as the reference curves "
           "(port 1): the same points in the same order, only moved.";
  }
  if (wires && !this->TwistArrayName.empty())
  {
    vtkDataArray* twist = wires->GetPointData()->GetArray(this->TwistArrayName.c_str());
    if (!twist || twist->GetNumberOfComponents() != 1)
    {
      return "the deformed wires have no one-component point array '" + this->TwistArrayName +
        "' (TwistArrayName); add it or clear TwistArrayName.";
    }
    for (vtkIdType i = 0; i < twist->GetNumberOfTuples(); ++i)
    {
      if (!std::isfinite(twist->GetComponent(i, 0)))
      {
        return "the twist array '" + this->TwistArrayName + "' of the deformed wires has a " +
          "non-finite value at point " + std::to_string(i) + "; give angles in degrees.";
      }
    }
  }
  return std::string();
}

std::vector<std::string> vtkWireDeformation::BindingControlArrays() const
{
  return { RadiusArray };
}

std::string vtkWireDeformation::Bind(vtkPointSet* input, vtkDataObject* rest)
{
  auto* curves = vtkPolyData::SafeDownCast(rest);
  Internals& I = *this->Internal;
  // Wires work with squared distances, which overflow beyond about 1e154.
  {
    double a[6] = { 0, 0, 0, 0, 0, 0 }, b[6];
    if (input->GetNumberOfPoints() > 0) // (empty: VTK's bounds are +-VTK_DOUBLE_MAX)
    {
      input->GetBounds(a);
    }
    curves->GetBounds(b);
    double largest = 0.0;
    for (int k = 0; k < 6; ++k)
    {
      largest = std::max({ largest, std::abs(a[k]), std::abs(b[k]) });
    }
    const double span = std::hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
    if (largest > 1e150 || (span > 0 && span < 1e-150))
    {
      std::ostringstream msg;
      msg << "the input or the wires reach coordinates of " << largest << " and the wires "
          << "span " << span << "; beyond 1e150, or for wires below 1e-150 across, the "
          << "wires' squared distances overflow or underflow. Rescale the input and the "
          << "wires (and DropoffRadius).";
      return msg.str();
    }
  }
  // A new binding for this input (the previous one may still serve another block).
  I.Bound = std::make_shared<WireBinding>();
  WireBinding& B = *I.Bound;

  std::vector<std::vector<Eigen::Index>> polylines;
  std::vector<double> radii;
  vtkNew<vtkIdList> ids;
  vtkCellArray* lines = curves->GetLines();
  for (vtkIdType c = 0; c < lines->GetNumberOfCells(); ++c)
  {
    lines->GetCellAtId(c, ids);
    polylines.emplace_back(ids->begin(), ids->end());
    radii.push_back(LineValue(curves, RadiusArray, c, this->DropoffRadius));
  }
  // Lines of two points that share end points are usually one curve cut into segments
  // (Feature Edges, Slice): as separate wires they blend instead of sharing tangents.
  {
    std::vector<int> uses(curves->GetNumberOfPoints(), 0);
    vtkIdType twoPoint = 0, chained = 0;
    for (const auto& line : polylines)
    {
      if (line.size() == 2)
      {
        ++twoPoint;
        chained += (uses[line[0]]++ > 0 ? 1 : 0) + (uses[line[1]]++ > 0 ? 1 : 0);
      }
    }
    if (twoPoint > 1 && chained > 0)
    {
      vtkWarningMacro(<< twoPoint << " of the reference curves' lines are single segments "
                      << "joined end to end; each line is a wire of its own. Join them into "
                      << "polylines (the Stripper filter, on both curves) for one smooth wire.");
    }
  }
  const auto falloff = static_cast<deform::WireFalloff>(this->Falloff);
  std::string problem = I.Reference.Build(deform::PointsToEigen(curves), polylines, radii, falloff);
  if (!problem.empty())
  {
    return problem +
      (curves->GetCellData()->GetArray(RadiusArray)
          ? " (the radii come from the curves' DropoffRadius cell array)"
          : "");
  }
  this->NumberOfDroppedSegments = I.Reference.DroppedSegments();
  if (this->NumberOfDroppedSegments > 0)
  {
    vtkWarningMacro(<< this->NumberOfDroppedSegments
                    << " segments of the reference curves have zero length (repeated "
                       "points) and were dropped.");
  }

  // Query every point, in blocks that each keep their own list.
  const vtkIdType n = input->GetNumberOfPoints();
  const vtkIdType block = WireBinding::BlockSize;
  const vtkIdType blocks = (n + block - 1) / block;
  B.Blocks.assign(blocks, {});
  B.Start.assign(n, 0);
  std::atomic<vtkIdType> influenced(0);
  const vtkIdType stride = std::max<vtkIdType>(1, blocks / 20);
  for (vtkIdType begin = 0; begin < blocks; begin += stride)
  {
    const vtkIdType end = std::min(blocks, begin + stride);
    vtkSMPTools::For(begin, end, 1,
      [&](vtkIdType b0, vtkIdType b1)
      {
        vtkIdType reached = 0;
        for (vtkIdType b = b0; b < b1; ++b)
        {
          auto& found = B.Blocks[b];
          for (vtkIdType i = b * block, last = std::min(n, (b + 1) * block); i < last; ++i)
          {
            double x[3];
            input->GetPoint(i, x);
            B.Start[i] = static_cast<std::uint32_t>(found.size());
            I.Reference.Query(x, found);
            reached += found.size() > B.Start[i] ? 1 : 0;
          }
          found.shrink_to_fit();
        }
        influenced += reached;
      });
    this->UpdateBindProgress(static_cast<double>(end) / blocks);
    if (this->CheckAbort())
    {
      return std::string();
    }
  }
  std::size_t total = 0;
  for (const auto& found : B.Blocks)
  {
    total += found.size();
  }
  this->NumberOfInfluencedPoints = influenced;
  this->BytesPerPoint = n > 0
    ? (static_cast<double>(total) * sizeof(deform::WireInfluence) + n * sizeof(std::uint32_t)) / n
    : 0.0;
  return std::string();
}

std::shared_ptr<vtkDeformationFilter::Binding> vtkWireDeformation::GetCurrentBinding() const
{
  return this->Internal->Bound;
}

void vtkWireDeformation::SetCurrentBinding(const std::shared_ptr<Binding>& binding)
{
  if (auto bound = std::dynamic_pointer_cast<WireBinding>(binding))
  {
    this->Internal->Bound = bound;
  }
}

bool vtkWireDeformation::IsIdentity(vtkDataObject*, vtkDataObject* deformed)
{
  return !deformed && !this->ComputeDiagnostics;
}

std::string vtkWireDeformation::PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed)
{
  auto* curves = vtkPolyData::SafeDownCast(rest);
  // Without deformed wires (diagnostics only), the wires stay where they are.
  auto* wires = deformed ? vtkPolyData::SafeDownCast(deformed) : curves;
  Internals& I = *this->Internal;
  const vtkIdType nw = curves->GetNumberOfLines();
  std::vector<deform::WireOptions> parameters(nw);
  for (vtkIdType c = 0; c < nw; ++c)
  {
    parameters[c].Scale =
      LineValue(wires, ScaleArray, c, LineValue(curves, ScaleArray, c, this->Scale));
    parameters[c].RotationAmount =
      LineValue(wires, RotationArray, c, LineValue(curves, RotationArray, c, this->RotationAmount));
  }
  std::vector<double> twist;
  if (deformed && !this->TwistArrayName.empty())
  {
    vtkDataArray* array = wires->GetPointData()->GetArray(this->TwistArrayName.c_str());
    twist.resize(array->GetNumberOfTuples());
    for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
    {
      twist[i] = vtkMath::RadiansFromDegrees(array->GetComponent(i, 0));
    }
  }
  return I.Shape.Prepare(I.Reference, deform::PointsToEigen(wires), parameters, twist,
    static_cast<deform::WireRotation>(this->Rotation));
}

void vtkWireDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  std::vector<deform::WireInfluence> influences;
  for (vtkIdType i = 0; i < n; ++i)
  {
    influences.clear();
    I.Reference.Query(in + 3 * i, influences);
    const Eigen::Vector3d p(in[3 * i], in[3 * i + 1], in[3 * i + 2]);
    const Eigen::Vector3d q = jacobians
      ? I.Shape.DeformWithJacobian(I.Reference, influences.data(), influences.size(),
          this->Localization, p, jacobians + 9 * i)
      : I.Shape.Deform(I.Reference, influences.data(), influences.size(), this->Localization, p);
    std::copy(q.data(), q.data() + 3, out + 3 * i);
  }
}

void vtkWireDeformation::EvaluateBoundPoints(
  vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  const WireBinding& B = *I.Bound;
  for (vtkIdType k = 0; k < n; ++k)
  {
    const auto influences = B.Of(first + k);
    if (influences.second == 0 && !jacobians)
    {
      std::copy(in + 3 * k, in + 3 * k + 3, out + 3 * k); // out of every wire's reach
      continue;
    }
    const Eigen::Vector3d p(in[3 * k], in[3 * k + 1], in[3 * k + 2]);
    const Eigen::Vector3d q = jacobians
      ? I.Shape.DeformWithJacobian(I.Reference, influences.first, influences.second,
          this->Localization, p, jacobians + 9 * k)
      : I.Shape.Deform(I.Reference, influences.first, influences.second, this->Localization, p);
    std::copy(q.data(), q.data() + 3, out + 3 * k);
  }
}

void vtkWireDeformation::AddOutputPointArrays(vtkPointSet* output)
{
  if (!this->ComputeDiagnostics)
  {
    return;
  }
  const WireBinding& B = *this->Internal->Bound;
  const vtkIdType n = output->GetNumberOfPoints();
  vtkNew<vtkIntArray> count;
  count->SetName("WireInfluenceCount");
  count->SetNumberOfTuples(n);
  vtkNew<vtkFloatArray> falloff;
  falloff->SetName("WireFalloff");
  falloff->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const auto influences = B.Of(i);
    double largest = 0.0;
    for (std::size_t k = 0; k < influences.second; ++k)
    {
      largest = std::max(largest, influences.first[k].Falloff);
    }
    count->SetValue(i, static_cast<int>(influences.second));
    falloff->SetValue(i, static_cast<float>(largest));
  }
  output->GetPointData()->AddArray(count);
  output->GetPointData()->AddArray(falloff);
}

void vtkWireDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* falloffs[] = { "Quartic", "Smooth", "Wendland" };
  static const char* rotations[] = { "None", "Tangent", "Frame" };
  os << indent << "DropoffRadius: " << this->DropoffRadius << "\n";
  os << indent << "Falloff: " << falloffs[this->Falloff] << "\n";
  os << indent << "Scale: " << this->Scale << "\n";
  os << indent << "RotationAmount: " << this->RotationAmount << "\n";
  os << indent << "Rotation: " << rotations[this->Rotation] << "\n";
  os << indent << "Localization: " << this->Localization << "\n";
  os << indent << "TwistArrayName: " << this->TwistArrayName << "\n";
  os << indent << "ComputeDiagnostics: " << this->ComputeDiagnostics << "\n";
  os << indent << "NumberOfDroppedSegments: " << this->NumberOfDroppedSegments << "\n";
  os << indent << "NumberOfInfluencedPoints: " << this->NumberOfInfluencedPoints << "\n";
  os << indent << "BytesPerPoint: " << this->BytesPerPoint << "\n";
}
