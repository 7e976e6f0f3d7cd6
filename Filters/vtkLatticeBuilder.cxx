#include "vtkLatticeBuilder.h"

#include "DeformParallel.h"
#include "LatticeDeformation.h"

#include "vtkCommunicator.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkLatticeBuilder);

namespace
{
// An axis whose extent is below this fraction of the diagonal counts as flat.
constexpr double FlatTolerance = 1e-6;
// Margin on each side of a flat axis, as a fraction of the diagonal.
constexpr double FlatPadding = 0.05;
// The most control points a lattice may have.
constexpr double MaximumControlPoints = 1e6;

// Calls f on every dataset of a dataset or composite dataset.
void ForEachDataSet(vtkDataObject* object, const std::function<void(vtkDataSet*)>& f)
{
  if (auto* ds = vtkDataSet::SafeDownCast(object))
  {
    f(ds);
    return;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(object);
  if (!composite)
  {
    return;
  }
  vtkSmartPointer<vtkCompositeDataIterator> it =
    vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    if (auto* block = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
    {
      f(block);
    }
  }
}

// Sum, min or max of n doubles over the ranks of a distributed run (in place); nothing
// without a controller (a serial execution).
void Reduce(vtkMultiProcessController* controller, double* values, int n, int operation)
{
  if (!controller)
  {
    return;
  }
  std::vector<double> local(values, values + n);
  controller->AllReduce(local.data(), values, n, operation);
}

// The extents [lo, hi] per axis padded on each side: Padding times the extent, or, for a
// flat axis, FlatPadding times the diagonal. Returns the diagonal.
double PadExtents(double lo[3], double hi[3], double padding)
{
  // (std::hypot: no overflow or underflow of the squares at 1e200 or 1e-200.)
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  for (int a = 0; a < 3; ++a)
  {
    const double extent = hi[a] - lo[a];
    const double pad =
      extent < FlatTolerance * diagonal ? FlatPadding * diagonal : padding * extent;
    lo[a] -= pad;
    hi[a] += pad;
  }
  return diagonal;
}

// Eigen rotation of vtkTransform's RotateZ(r[2]) RotateX(r[0]) RotateY(r[1]), degrees.
Eigen::Matrix3d BoxRotationMatrix(const double r[3])
{
  const double toRadians = std::acos(-1.0) / 180.0;
  return (Eigen::AngleAxisd(r[2] * toRadians, Eigen::Vector3d::UnitZ()) *
    Eigen::AngleAxisd(r[0] * toRadians, Eigen::Vector3d::UnitX()) *
    Eigen::AngleAxisd(r[1] * toRadians, Eigen::Vector3d::UnitY()))
    .toRotationMatrix();
}

// The number of points, their sum and bounds (pass 1 of RequestData).
struct PointStatistics
{
  double Stats[4] = { 0, 0, 0, 0 }; // count, sum x, sum y, sum z
  double Lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double Hi[3] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MIN, VTK_DOUBLE_MIN };
};

// Why Resolution, Padding and the box parameters cannot make a lattice, or "".
std::string ParameterProblem(const int r[3], double padding, const double position[3],
  const double rotation[3], const double scale[3])
{
  std::ostringstream msg;
  for (int a = 0; a < 3; ++a)
  {
    if (r[a] < 2)
    {
      msg << "Resolution is (" << r[0] << ", " << r[1] << ", " << r[2]
          << "); a lattice needs at least 2 control "
          << "points along each axis.";
      return msg.str();
    }
  }
  // A lattice is a control object, edited point by point: 10^6 control points is already
  // more than a user can place, and beyond it the vtkStructuredGrid alone takes gigabytes.
  const double count = double(r[0]) * r[1] * r[2];
  if (count > MaximumControlPoints)
  {
    msg << "Resolution (" << r[0] << ", " << r[1] << ", " << r[2] << ") makes " << count
        << " control points (about " << count * 3 * 8 / (1024.0 * 1024.0 * 1024.0)
        << " GiB of points), more than the " << MaximumControlPoints
        << " a lattice may have; lower Resolution.";
    return msg.str();
  }
  const double numbers[] = { padding, position[0], position[1], position[2], rotation[0],
    rotation[1], rotation[2], scale[0], scale[1], scale[2] };
  for (double v : numbers)
  {
    if (!std::isfinite(v))
    {
      msg << "Padding, BoxPosition, BoxRotation and BoxScale must be finite numbers "
          << "(one is " << v << ").";
      return msg.str();
    }
  }
  return std::string();
}

// Pass 1: number of points, their sum and bounds; the bounds of the datasets (what a
// ParaView widget calls the input's bounds). Reduced over the ranks and checked unless the
// box is the unit box. Returns why the input cannot make a lattice, or "".
std::string GatherPointStatistics(
  vtkDataObject* input, vtkMultiProcessController* parallel, bool unitBox, PointStatistics& s)
{
  double* stats = s.Stats;
  double* lo = s.Lo;
  double* hi = s.Hi;
  bool finite = true;
  ForEachDataSet(input,
    [&](vtkDataSet* ds)
    {
      const vtkIdType n = ds->GetNumberOfPoints();
      for (vtkIdType i = 0; i < n; ++i)
      {
        double x[3];
        ds->GetPoint(i, x);
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        {
          finite = false;
          continue;
        }
        stats[0] += 1;
        for (int a = 0; a < 3; ++a)
        {
          stats[1 + a] += x[a];
          lo[a] = std::min(lo[a], x[a]);
          hi[a] = std::max(hi[a], x[a]);
        }
      }
    });
  double notFinite = finite ? 0 : 1;
  if (!unitBox)
  {
    Reduce(parallel, stats, 4, vtkCommunicator::SUM_OP);
    Reduce(parallel, lo, 3, vtkCommunicator::MIN_OP);
    Reduce(parallel, hi, 3, vtkCommunicator::MAX_OP);
    Reduce(parallel, &notFinite, 1, vtkCommunicator::MAX_OP);
    if (stats[0] == 0)
    {
      return "The input has no points; connect a dataset with points to build a "
             "lattice around.";
    }
    if (notFinite > 0)
    {
      return "The input has NaN or infinite point coordinates; fix its points.";
    }
  }
  return std::string();
}

// The message for `count` points that are all at one place.
std::string OnePlaceProblem(double count)
{
  std::ostringstream msg;
  msg << "All " << count << " input points are at one place; a lattice "
      << "needs points that span some extent.";
  return msg.str();
}

// The lattice of the box: the unit box, or the bounding box of the points (relativeToInput),
// scaled, rotated and placed. Returns why it cannot be made, or "".
std::string BoxLattice(const double position[3], const double rotation[3], const double boxScale[3],
  bool relativeToInput, const PointStatistics& s, deform::LatticeOptions& p)
{
  const double* lo = s.Lo;
  const double* hi = s.Hi;
  double reference[6] = { 0, 1, 0, 1, 0, 1 };
  if (relativeToInput)
  {
    // The bounding box of the points; flat axes thickened so the box has a volume.
    double blo[3] = { lo[0], lo[1], lo[2] };
    double bhi[3] = { hi[0], hi[1], hi[2] };
    const double diagonal = PadExtents(blo, bhi, 0.0);
    if (!(diagonal > 0))
    {
      return "All input points are at one place; the box needs input bounds "
             "with an extent (or turn BoxRelativeToInput off).";
    }
    for (int a = 0; a < 3; ++a)
    {
      reference[2 * a] = blo[a];
      reference[2 * a + 1] = bhi[a];
    }
  }
  const Eigen::Matrix3d R = BoxRotationMatrix(rotation);
  const Eigen::Vector3d scale(boxScale[0], boxScale[1], boxScale[2]);
  const Eigen::Vector3d corner(reference[0], reference[2], reference[4]);
  p.Origin =
    Eigen::Vector3d(position[0], position[1], position[2]) + R * scale.cwiseProduct(corner);
  for (int a = 0; a < 3; ++a)
  {
    p.Axes.col(a) = R.col(a) * (scale[a] * (reference[2 * a + 1] - reference[2 * a]));
  }
  return std::string();
}

// The axis-aligned lattice: the points' bounds (s.Lo, s.Hi, padded in place). Returns why it
// cannot be made, or "".
std::string AxisAlignedLattice(PointStatistics& s, double padding, deform::LatticeOptions& p)
{
  double* lo = s.Lo;
  double* hi = s.Hi;
  const double diagonal = PadExtents(lo, hi, padding);
  if (!(diagonal > 0))
  {
    return OnePlaceProblem(s.Stats[0]);
  }
  p.Origin = Eigen::Vector3d(lo[0], lo[1], lo[2]);
  p.Axes = Eigen::Vector3d(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]).asDiagonal();
  return std::string();
}

// The distinct point positions of the whole input (every block, every rank's piece), in
// canonical order: pieces share boundary points, and the sums must not depend on the
// partition.
Eigen::MatrixX3d GatherUniquePoints(vtkDataObject* input, vtkMultiProcessController* parallel)
{
  std::vector<Eigen::Vector3d> local;
  ForEachDataSet(input,
    [&](vtkDataSet* ds)
    {
      const vtkIdType n = ds->GetNumberOfPoints();
      for (vtkIdType i = 0; i < n; ++i)
      {
        double x[3];
        ds->GetPoint(i, x);
        local.emplace_back(x[0], x[1], x[2]);
      }
    });
  Eigen::MatrixX3d localPoints(static_cast<Eigen::Index>(local.size()), 3);
  for (std::size_t i = 0; i < local.size(); ++i)
  {
    localPoints.row(static_cast<Eigen::Index>(i)) = local[i].transpose();
  }
  return deform::GatherCanonicalMesh(parallel, localPoints, Eigen::MatrixXi(0, 0)).Points;
}

// The principal axes of the points `centred` about their mean (columns S, T, U).
Eigen::Matrix3d PrincipalFrame(const Eigen::MatrixX3d& centred)
{
  // Of the points divided by their largest offset, so that the squares neither overflow
  // (1e200) nor underflow (1e-200); the axes do not depend on that factor.
  // (A power of two: the division is exact, so ordinary inputs get the same axes.)
  const double unit = centred.size() > 0 && centred.cwiseAbs().maxCoeff() > 0
    ? std::ldexp(1.0, std::ilogb(centred.cwiseAbs().maxCoeff()))
    : 1.0;
  const Eigen::MatrixX3d unitCentred = centred / unit;
  const Eigen::Matrix3d covariance =
    (unitCentred.transpose() * unitCentred) / static_cast<double>(centred.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  // Eigenvalues ascending: S along the largest variance, T the middle, U = S x T.
  Eigen::Matrix3d frame;
  frame.col(0) = eigen.eigenvectors().col(2);
  frame.col(1) = eigen.eigenvectors().col(1);
  for (int a = 0; a < 2; ++a)
  {
    // A deterministic sign: the largest component positive.
    Eigen::Index largest = 0;
    frame.col(a).cwiseAbs().maxCoeff(&largest);
    if (frame(largest, a) < 0)
    {
      frame.col(a) = -frame.col(a);
    }
  }
  frame.col(1) = (frame.col(1) - frame.col(1).dot(frame.col(0)) * frame.col(0)).normalized();
  frame.col(2) = frame.col(0).cross(frame.col(1));
  return frame;
}

// The oriented lattice: along the principal axes of the distinct point positions of the
// whole input, over the extents of their projections, padded. `count` is the number of
// points (for the message). Returns why it cannot be made, or "".
std::string OrientedLattice(vtkDataObject* input, vtkMultiProcessController* parallel,
  double padding, double count, deform::LatticeOptions& p)
{
  const Eigen::MatrixX3d unique = GatherUniquePoints(input, parallel);
  const Eigen::Vector3d mean = unique.colwise().mean().transpose();
  const Eigen::MatrixX3d centred = unique.rowwise() - mean.transpose();
  const Eigen::Matrix3d frame = PrincipalFrame(centred);

  // The extents of the projections (about the mean, for precision).
  const Eigen::MatrixX3d projected = centred * frame;
  double plo[3];
  double phi[3];
  for (int a = 0; a < 3; ++a)
  {
    plo[a] = projected.col(a).minCoeff();
    phi[a] = projected.col(a).maxCoeff();
  }
  const double diagonal = PadExtents(plo, phi, padding);
  if (!(diagonal > 0))
  {
    return OnePlaceProblem(count);
  }
  p.Origin = mean + frame * Eigen::Vector3d(plo[0], plo[1], plo[2]);
  for (int a = 0; a < 3; ++a)
  {
    p.Axes.col(a) = frame.col(a) * (phi[a] - plo[a]);
  }
  return std::string();
}

// Fills `output` with the lattice `p` of r[0] x r[1] x r[2] control points, with its origin
// and axes as field data.
void WriteLattice(vtkStructuredGrid* output, const int r[3], const deform::LatticeOptions& p)
{
  // The control points, i fastest: o + (i/l) S + (j/m) T + (k/n) U.
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(r[0]) * r[1] * r[2]);
  vtkIdType id = 0;
  for (int k = 0; k < r[2]; ++k)
  {
    for (int j = 0; j < r[1]; ++j)
    {
      for (int i = 0; i < r[0]; ++i)
      {
        const Eigen::Vector3d x = p.Origin +
          p.Axes *
            Eigen::Vector3d(static_cast<double>(i) / (r[0] - 1),
              static_cast<double>(j) / (r[1] - 1), static_cast<double>(k) / (r[2] - 1));
        points->SetPoint(id++, x[0], x[1], x[2]);
      }
    }
  }
  output->SetDimensions(r[0], r[1], r[2]);
  output->SetPoints(points);

  vtkNew<vtkDoubleArray> origin;
  origin->SetName("LatticeOrigin");
  origin->SetNumberOfComponents(3);
  origin->SetNumberOfTuples(1);
  origin->SetTuple(0, p.Origin.data());
  vtkNew<vtkDoubleArray> axes;
  axes->SetName("LatticeAxes");
  axes->SetNumberOfComponents(3);
  axes->SetNumberOfTuples(3);
  for (int a = 0; a < 3; ++a)
  {
    const Eigen::Vector3d edge = p.Axes.col(a);
    axes->SetTuple(a, edge.data());
  }
  output->GetFieldData()->AddArray(origin);
  output->GetFieldData()->AddArray(axes);
}
} // namespace

//------------------------------------------------------------------------------
vtkLatticeBuilder::vtkLatticeBuilder()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkLatticeBuilder::~vtkLatticeBuilder()
{
  this->SetController(nullptr);
}

vtkCxxSetObjectMacro(vtkLatticeBuilder, Controller, vtkMultiProcessController);

//------------------------------------------------------------------------------
const char* vtkLatticeBuilder::GetFrameAsString() const
{
  return this->Frame == ORIENTED ? "Oriented" : "AxisAligned";
}

//------------------------------------------------------------------------------
int vtkLatticeBuilder::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkLatticeBuilder::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // The output's extent does not depend on the data (a Resolution below 2 is reported
  // by RequestData).
  int extent[6];
  for (int a = 0; a < 3; ++a)
  {
    extent[2 * a] = 0;
    extent[2 * a + 1] = std::max(this->Resolution[a], 1) - 1;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  return 1;
}

//------------------------------------------------------------------------------
int vtkLatticeBuilder::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector**, vtkInformationVector*)
{
  // The executive already passed the piece request to the unstructured input; the
  // lattice is reduced over all pieces in RequestData, so nothing more is needed here.
  return 1;
}

//------------------------------------------------------------------------------
int vtkLatticeBuilder::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkStructuredGrid* output = vtkStructuredGrid::GetData(outputVector, 0);
  if (!output)
  {
    return 0;
  }
  output->Initialize();
  // Communicate only when the pipeline asks for one piece of several.
  vtkMultiProcessController* parallel =
    deform::ParallelControllerFor(this->Controller, outputVector->GetInformationObject(0));

  // Every rank runs the same reductions below, in the same order, whatever its data, so
  // that errors never leave a rank waiting for the others.
  std::string problem = ParameterProblem(
    this->Resolution, this->Padding, this->BoxPosition, this->BoxRotation, this->BoxScale);
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return 1;
  }
  const bool unitBox = this->UseBox && !this->BoxRelativeToInput;

  // Pass 1: number of points, their sum and bounds.
  PointStatistics stats;
  problem = GatherPointStatistics(input, parallel, unitBox, stats);
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return 1;
  }

  deform::LatticeOptions p;
  p.Dimensions = { { this->Resolution[0], this->Resolution[1], this->Resolution[2] } };
  if (this->UseBox)
  {
    problem = BoxLattice(
      this->BoxPosition, this->BoxRotation, this->BoxScale, this->BoxRelativeToInput, stats, p);
  }
  else if (this->Frame == AXIS_ALIGNED)
  {
    problem = AxisAlignedLattice(stats, this->Padding, p);
  }
  else
  {
    problem = OrientedLattice(input, parallel, this->Padding, stats.Stats[0], p);
  }
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return 1;
  }

  problem = deform::LatticeDeformation::Validate(p);
  if (!problem.empty())
  {
    vtkErrorMacro(<< "Cannot build the lattice: " << problem
                  << (this->UseBox ? " Check BoxScale (no zero factor)." : ""));
    return 1;
  }

  WriteLattice(output, this->Resolution, p);
  return 1;
}

//------------------------------------------------------------------------------
void vtkLatticeBuilder::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Resolution: (" << this->Resolution[0] << ", " << this->Resolution[1] << ", "
     << this->Resolution[2] << ")\n";
  os << indent << "Padding: " << this->Padding << "\n";
  os << indent << "Frame: " << this->GetFrameAsString() << "\n";
  os << indent << "UseBox: " << (this->UseBox ? "On" : "Off") << "\n";
  os << indent << "BoxPosition: (" << this->BoxPosition[0] << ", " << this->BoxPosition[1] << ", "
     << this->BoxPosition[2] << ")\n";
  os << indent << "BoxRotation: (" << this->BoxRotation[0] << ", " << this->BoxRotation[1] << ", "
     << this->BoxRotation[2] << ")\n";
  os << indent << "BoxScale: (" << this->BoxScale[0] << ", " << this->BoxScale[1] << ", "
     << this->BoxScale[2] << ")\n";
  os << indent << "BoxRelativeToInput: " << (this->BoxRelativeToInput ? "On" : "Off") << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
