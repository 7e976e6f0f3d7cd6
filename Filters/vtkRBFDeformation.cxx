#include "vtkRBFDeformation.h"

#include "DeformArrayNames.h"

#include "CageGeometry.h"

#include "GreedyRBFInterpolant.h"
#include "InverseDistanceInterpolant.h"
#include "RBFInterpolant.h"

#include <Eigen/Geometry>

#include "DeformEigenAdapters.h"
#include "DeformParallel.h"

#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkRBFDeformation);

struct vtkRBFDeformation::Internals
{
  // The fit is made in a scale-free frame of the centres (their bounding box centred,
  // diagonal 1), so that it does not depend on the units: world x is (x - Centre) / Scale
  // there, displacements are divided by Scale, and the kernels' lengths are rescaled
  // (FrameParameters). The interpolant is the same function; only its conditioning and
  // its range (no r^3 overflow at 1e200) change.
  deform::GreedyRBFInterpolant Morph;
  deform::InverseDistanceInterpolant Idw; // INVERSE_DISTANCE's, in the same frame
  Eigen::MatrixX3d Rest;                  // the constraints, world units
  Eigen::RowVector3d Centre = Eigen::RowVector3d::Zero();
  double Scale = 1.0;
  std::vector<bool> IsHandle; // with ConstraintArray: which constraints are handle points
};

namespace
{
deform::RBFOptions MakeParameters(int kernel, double shape, double radius, double smoothing)
{
  deform::RBFOptions p;
  p.Kernel = static_cast<deform::RBFKernel>(kernel);
  p.ShapeParameter = shape;
  p.SupportRadius = radius;
  p.Smoothing = smoothing;
  return p;
}

// The parameters in a frame where lengths are divided by `scale`: the shape parameter (an
// inverse length) is multiplied by it, the support radius divided, and the smoothing
// divided by scale^h for the kernels homogeneous of degree h (r^3, r, r^2 log r: the
// kernel matrix is divided by scale^h, so the same regularised solution needs that).
deform::RBFOptions FrameParameters(deform::RBFOptions p, double scale)
{
  p.ShapeParameter *= scale;
  p.SupportRadius /= scale;
  const int degree = p.Kernel == deform::RBFKernel::Triharmonic ? 3
    : p.Kernel == deform::RBFKernel::Biharmonic                 ? 1
    : p.Kernel == deform::RBFKernel::ThinPlate                  ? 2
                                                                : 0;
  for (int k = 0; k < degree && p.Smoothing > 0; ++k)
  {
    p.Smoothing /= scale; // (one factor at a time: scale^3 underflows at 1e-200, 0/0)
  }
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
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->DisplacementArray)
  {
    this->DisplacementArray = value;
    this->Modified();
  }
}

void vtkRBFDeformation::SetMethod(int method)
{
  method = method < AUTOMATIC ? AUTOMATIC : (method > INVERSE_DISTANCE ? INVERSE_DISTANCE : method);
  if (method != this->Method)
  {
    this->Method = method;
    this->BindingParametersModified();
  }
}

const char* vtkRBFDeformation::GetMethodAsString() const
{
  static const char* names[] = { "Automatic", "Dense", "Greedy", "Inverse Distance" };
  return names[this->Method];
}

void vtkRBFDeformation::SetInverseDistanceExponents(double a, double b)
{
  if (a != this->InverseDistanceExponents[0] || b != this->InverseDistanceExponents[1])
  {
    this->InverseDistanceExponents[0] = a;
    this->InverseDistanceExponents[1] = b;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetInverseDistanceOpeningRatio(double t)
{
  t = std::min(std::max(t, 0.0), 0.9);
  if (t != this->InverseDistanceOpeningRatio)
  {
    this->InverseDistanceOpeningRatio = t;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetHandleTransform(const double m[16])
{
  if (!std::equal(m, m + 16, this->HandleTransform))
  {
    std::copy(m, m + 16, this->HandleTransform);
    this->Modified();
  }
}

void vtkRBFDeformation::SetHandleTransform(double m00, double m01, double m02, double m03,
  double m10, double m11, double m12, double m13, double m20, double m21, double m22, double m23,
  double m30, double m31, double m32, double m33)
{
  const double m[16] = { m00, m01, m02, m03, m10, m11, m12, m13, m20, m21, m22, m23, m30, m31, m32,
    m33 };
  this->SetHandleTransform(m);
}

void vtkRBFDeformation::SetConstraintDisplacementArray(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->ConstraintDisplacementArray)
  {
    this->ConstraintDisplacementArray = value;
    this->Modified();
  }
}

void vtkRBFDeformation::SetConstraintArray(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->ConstraintArray)
  {
    this->ConstraintArray = value;
    this->BindingParametersModified();
  }
}

void vtkRBFDeformation::SetMaximumNumberOfCentres(int k)
{
  const int most = static_cast<int>(deform::RBFInterpolant::MaximumCentres);
  k = k < 4 ? 4 : (k > most ? most : k);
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
  // ParaView's rows hold doubles: a whole number up to rounding names that centre; other
  // values (NaN, 2.5, -0.6) are kept as given, so that ValidateControl refuses them.
  const double whole = std::round(index);
  this->TargetOverrides.push_back({ std::abs(index - whole) <= 1e-6 ? whole : index, x, y, z });
  this->Modified();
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
  std::string problem = deform::RBFInterpolant::Validate(
    MakeParameters(this->Kernel, this->ShapeParameter, this->SupportRadius, this->Smoothing));
  if (problem.empty() && !(this->BoundaryTolerance >= 0 && std::isfinite(this->BoundaryTolerance)))
  {
    problem = "Boundary Tolerance must be zero or positive (a fraction of the moving "
              "constraints' size; default 1e-4).";
  }
  const double a = this->InverseDistanceExponents[0], b = this->InverseDistanceExponents[1];
  if (problem.empty() && this->Method == INVERSE_DISTANCE && !(a > 0 && b >= a && b <= 12))
  {
    std::ostringstream msg;
    msg << "Inverse Distance Exponents must be 0 < far <= near <= 12 (Witteveen & Bijl's 3 5); "
           "they are "
        << a << " " << b << ".";
    problem = msg.str();
  }
  return problem.empty() ? problem : std::string(this->GetClassName()) + ": " + problem;
}

std::string vtkRBFDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  if (!this->ConstraintArray.empty())
  {
    auto finite = [](const double* v, int n)
    { return std::all_of(v, v + n, [](double x) { return std::isfinite(x); }); };
    std::ostringstream msg;
    const double* t = this->HandleTranslation;
    if (!finite(t, 3))
    {
      msg << this->GetClassName() << ": HandleTranslation is (" << t[0] << ", " << t[1] << ", "
          << t[2] << "); give a finite translation.";
      return msg.str();
    }
    if (!finite(this->HandleTransform, 16))
    {
      return std::string(this->GetClassName()) +
        ": HandleTransform has non-finite entries; give a finite 4x4 matrix (row-major).";
    }
    const double* a = this->HandleRotationAxis;
    if (!std::isfinite(this->HandleRotationAngle) || !finite(a, 3) ||
      !finite(this->HandleRotationCentre, 3) ||
      (this->HandleRotationAngle != 0 && !(std::hypot(a[0], a[1], a[2]) > 0)))
    {
      msg << this->GetClassName() << ": the handle rotation (angle " << this->HandleRotationAngle
          << " degrees about the axis (" << a[0] << ", " << a[1] << ", " << a[2]
          << ")) needs a finite angle, a finite non-zero axis and a finite centre.";
      return msg.str();
    }
    return std::string(); // centres from the input; checked when binding
  }
  if (!rest && this->IsIdentityMotion(rest, deformed))
  {
    // Not configured yet (as the GUI creates it): the output is the input, with no message.
    return std::string();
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
    if (!(o[0] >= 0 && o[0] < k) || o[0] != std::floor(o[0]))
    {
      msg << this->GetClassName() << ": a target override names centre " << o[0]
          << ", but there are " << k << " centres (whole numbers 0 to " << k - 1 << ").";
      return msg.str();
    }
    if (!std::isfinite(o[1]) || !std::isfinite(o[2]) || !std::isfinite(o[3]))
    {
      msg << this->GetClassName() << ": the target override of centre " << o[0] << " is (" << o[1]
          << ", " << o[2] << ", " << o[3] << "); give a finite position.";
      return msg.str();
    }
  }
  if (this->HandleIndex >= 0 &&
    (!std::isfinite(this->HandleTarget[0]) || !std::isfinite(this->HandleTarget[1]) ||
      !std::isfinite(this->HandleTarget[2])))
  {
    msg << this->GetClassName() << ": HandleTarget is (" << this->HandleTarget[0] << ", "
        << this->HandleTarget[1] << ", " << this->HandleTarget[2] << "); give a finite position.";
    return msg.str();
  }
  if (this->HandleIndex >= k)
  {
    msg << this->GetClassName() << ": HandleIndex is " << this->HandleIndex << ", but there are "
        << k << " centres (0 to " << k - 1 << "); use -1 for no handle.";
    return msg.str();
  }
  return std::string();
}

bool vtkRBFDeformation::IsIdentity(vtkDataObject* rest, vtkDataObject* deformed)
{
  const bool identity = this->IsIdentityMotion(rest, deformed);
  if (identity)
  {
    // Nothing is fitted: nothing misses, and the getters do not keep the last fit's values.
    this->BoundaryError = 0.0;
    this->BoundaryToleranceUsed = 0.0;
    this->NumberOfCentresUsed = 0;
  }
  return identity;
}

bool vtkRBFDeformation::IsIdentityMotion(vtkDataObject*, vtkDataObject* deformed) const
{
  if (!this->ConstraintArray.empty())
  {
    static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    return this->ConstraintDisplacementArray.empty() && this->HandleTranslation[0] == 0 &&
      this->HandleTranslation[1] == 0 && this->HandleTranslation[2] == 0 &&
      this->HandleRotationAngle == 0 && std::equal(identity, identity + 16, this->HandleTransform);
  }
  return !deformed && this->DisplacementArray.empty() && this->TargetOverrides.empty() &&
    this->HandleIndex < 0;
}

namespace
{
// The point arrays of the centres made from a Constraint Array: 1 pinned, 2 handle; and
// the handle points' displacements (Constraint Displacement Array).
constexpr const char* ConstraintMarks = "ConstraintMark";
constexpr const char* ConstraintDisplacements = "ConstraintDisplacement";

// The marked points (x, y, z, mark[, dx, dy, dz]) of this rank's piece, and what was wrong
// with its datasets (each flag 0 or 1).
struct MarkedPoints
{
  std::vector<double> Local;
  long long Missing = 0;         // a non-empty dataset without the array
  long long NoDisplacement = 0;  // ... without a fitting displacement array
  long long Infinite = 0;        // marked points with NaN or infinite coordinates
  long long BadDisplacement = 0; // handle points with NaN or infinite displacements
};

// The points of every block of `input` marked 1 or 2 in the point array `markName`, with
// their displacements in the point array `displacementName` (none where it is "").
MarkedPoints CollectMarkedPoints(
  vtkDataObject* input, const std::string& markName, const std::string& displacementName)
{
  const bool displaced = !displacementName.empty();
  MarkedPoints m;
  std::vector<double>& local = m.Local;
  long long& missing = m.Missing;
  long long& noDisplacement = m.NoDisplacement;
  long long& infinite = m.Infinite;
  long long& badDisplacement = m.BadDisplacement;
  auto collect = [&](vtkDataSet* ds)
  {
    if (!ds || ds->GetNumberOfPoints() == 0)
    {
      return;
    }
    const vtkIdType n = ds->GetNumberOfPoints();
    vtkDataArray* marks = ds->GetPointData()->GetArray(markName.c_str());
    if (!marks || marks->GetNumberOfComponents() != 1 || marks->GetNumberOfTuples() < n)
    {
      missing = 1;
      return;
    }
    vtkDataArray* moves =
      displaced ? ds->GetPointData()->GetArray(displacementName.c_str()) : nullptr;
    if (displaced &&
      (!moves || moves->GetNumberOfComponents() != 3 || moves->GetNumberOfTuples() < n))
    {
      noDisplacement = 1;
      return;
    }
    for (vtkIdType i = 0; i < n; ++i)
    {
      const double v = marks->GetTuple1(i);
      if (v == 1 || v == 2)
      {
        double x[3];
        ds->GetPoint(i, x);
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        {
          infinite = 1;
          continue;
        }
        local.insert(local.end(), { x[0], x[1], x[2], v });
        if (displaced)
        {
          double d[3] = { 0, 0, 0 };
          if (v == 2)
          {
            moves->GetTuple(i, d);
            if (!std::isfinite(d[0]) || !std::isfinite(d[1]) || !std::isfinite(d[2]))
            {
              badDisplacement = 1;
            }
          }
          local.insert(local.end(), { d[0], d[1], d[2] });
        }
      }
    }
  };
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      collect(vtkDataSet::SafeDownCast(it->GetCurrentDataObject()));
    }
  }
  else
  {
    collect(vtkDataSet::SafeDownCast(input));
  }
  return m;
}

// The marked points of all ranks (`all`, `width` numbers each), sorted, and each position
// once (a handle mark wins): independent of the order and partition of blocks and ranks,
// and without the duplicates that pieces share.
std::vector<std::array<double, 7>> UniqueMarkedPoints(
  const std::vector<double>& all, std::size_t width)
{
  std::vector<std::array<double, 7>> marked(all.size() / width);
  for (std::size_t j = 0; j < marked.size(); ++j)
  {
    marked[j].fill(0.0);
    std::copy(all.begin() + j * width, all.begin() + (j + 1) * width, marked[j].begin());
  }
  std::sort(marked.begin(), marked.end());
  std::vector<std::array<double, 7>> unique;
  for (const auto& m : marked)
  {
    if (!unique.empty() && unique.back()[0] == m[0] && unique.back()[1] == m[1] &&
      unique.back()[2] == m[2])
    {
      if (m[3] > unique.back()[3])
      {
        unique.back() = m; // (sorted: the last of a position has the largest mark)
      }
      continue;
    }
    unique.push_back(m);
  }
  return unique;
}

// The centres of the unique marked points: their positions, their marks (ConstraintMarks)
// and, where `displaced`, their displacements (ConstraintDisplacements).
vtkSmartPointer<vtkPolyData> ConstraintCentres(
  const std::vector<std::array<double, 7>>& unique, bool displaced)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(unique.size()));
  vtkNew<vtkUnsignedCharArray> marks;
  marks->SetName(ConstraintMarks);
  marks->SetNumberOfValues(static_cast<vtkIdType>(unique.size()));
  vtkNew<vtkDoubleArray> moves;
  moves->SetName(ConstraintDisplacements);
  moves->SetNumberOfComponents(3);
  moves->SetNumberOfTuples(static_cast<vtkIdType>(unique.size()));
  for (std::size_t j = 0; j < unique.size(); ++j)
  {
    points->SetPoint(static_cast<vtkIdType>(j), unique[j].data());
    marks->SetValue(static_cast<vtkIdType>(j), static_cast<unsigned char>(unique[j][3]));
    moves->SetTuple(static_cast<vtkIdType>(j), unique[j].data() + 4);
  }
  auto centres = vtkSmartPointer<vtkPolyData>::New();
  centres->SetPoints(points);
  centres->GetPointData()->AddArray(marks);
  if (displaced)
  {
    centres->GetPointData()->AddArray(moves);
  }
  return centres;
}
} // namespace

std::vector<std::string> vtkRBFDeformation::BindingControlArrays() const
{
  return { ConstraintMarks };
}

std::string vtkRBFDeformation::ControlFromInput(
  vtkDataObject* input, vtkMultiProcessController* controller, vtkSmartPointer<vtkDataObject>& rest)
{
  if (this->ConstraintArray.empty())
  {
    return std::string(); // the centres are port 1's
  }
  // The marked points (x, y, z, mark[, dx, dy, dz]) of every block of this rank's piece.
  const bool displaced = !this->ConstraintDisplacementArray.empty();
  const std::size_t width = displaced ? 7 : 4;
  MarkedPoints m =
    CollectMarkedPoints(input, this->ConstraintArray, this->ConstraintDisplacementArray);
  // Every rank learns the same, so that every rank reports the same.
  const long long missing = deform::MaximumOverRanks(controller, m.Missing);
  const long long noDisplacement = deform::MaximumOverRanks(controller, m.NoDisplacement);
  const long long infinite = deform::MaximumOverRanks(controller, m.Infinite);
  const long long badDisplacement = deform::MaximumOverRanks(controller, m.BadDisplacement);
  const std::vector<double> all = deform::GatherOnAllRanks(controller, m.Local);
  if (missing)
  {
    return std::string(this->GetClassName()) + ": the input has no 1-component point array '" +
      this->ConstraintArray +
      "' (Constraint Array) with a value for every point in every "
      "non-empty block; name an array whose value is 1 on pinned points and 2 on handle points.";
  }
  if (noDisplacement)
  {
    return std::string(this->GetClassName()) + ": the input has no 3-component point array '" +
      this->ConstraintDisplacementArray +
      "' (Constraint Displacement Array) with a value for "
      "every point in every non-empty block; name the array of the boundary displacements, "
      "or None to move the handle points by the handle transform.";
  }
  if (infinite)
  {
    return std::string(this->GetClassName()) + ": points marked in '" + this->ConstraintArray +
      "' have non-finite (NaN or infinite) coordinates; fix them or unmark them.";
  }
  if (badDisplacement)
  {
    return std::string(this->GetClassName()) + ": handle points (marked 2 in '" +
      this->ConstraintArray + "') have non-finite (NaN or infinite) displacements in '" +
      this->ConstraintDisplacementArray + "'; fix them, or mark those points 0 or 1.";
  }
  // Sorted, and each position once (a handle mark wins).
  const std::vector<std::array<double, 7>> unique = UniqueMarkedPoints(all, width);
  if (unique.empty())
  {
    return std::string(this->GetClassName()) +
      ": no point of the input is marked 1 (pinned) "
      "or 2 (handle) in '" +
      this->ConstraintArray + "' (Constraint Array); mark some.";
  }
  rest = ConstraintCentres(unique, displaced);
  return std::string();
}

std::string vtkRBFDeformation::Bind(vtkPointSet*, vtkDataObject* rest)
{
  Internals& I = *this->Internal;
  I.IsHandle.clear();
  auto* centres = vtkPointSet::SafeDownCast(rest);
  I.Rest = deform::PointsToEigen(centres);
  if (!this->ConstraintArray.empty())
  {
    // The marked points of the whole input (ControlFromInput).
    vtkDataArray* marks = centres->GetPointData()->GetArray(ConstraintMarks);
    for (vtkIdType j = 0; j < centres->GetNumberOfPoints(); ++j)
    {
      I.IsHandle.push_back(marks->GetTuple1(j) == 2);
    }
    const std::string problem = this->FitInFrame();
    return problem.empty() ? problem
                           : std::string(this->GetClassName()) + ": the points marked in '" +
        this->ConstraintArray + "': " + problem;
  }
  const std::string problem = this->FitInFrame();
  return problem.empty() ? problem
                         : std::string(this->GetClassName()) + ": centres (port 1): " + problem;
}

namespace
{
// AUTOMATIC fits densely up to this many constraints and selects greedily above.
constexpr Eigen::Index AutomaticDenseLimit = 5000;
} // namespace

std::string vtkRBFDeformation::FitInFrame()
{
  Internals& I = *this->Internal;
  const Eigen::MatrixX3d frame = deform::NormalizedVertices(I.Rest, I.Centre, I.Scale, false);
  if (this->Method == INVERSE_DISTANCE)
  {
    deform::InverseDistanceOptions options;
    options.FarExponent = this->InverseDistanceExponents[0];
    options.NearExponent = this->InverseDistanceExponents[1];
    options.OpeningRatio = this->InverseDistanceOpeningRatio;
    return I.Idw.SetNodes(frame, options);
  }
  deform::GreedyRBFOptions options;
  options.Greedy =
    this->Method == GREEDY || (this->Method == AUTOMATIC && frame.rows() > AutomaticDenseLimit);
  options.MaximumCentres = static_cast<std::size_t>(this->MaximumNumberOfCentres);
  options.ParallelFor = [](std::size_t n, const std::function<void(std::size_t, std::size_t)>& body)
  {
    vtkSMPTools::For(0, static_cast<vtkIdType>(n), 1024,
      [&](vtkIdType b, vtkIdType e)
      { body(static_cast<std::size_t>(b), static_cast<std::size_t>(e)); });
  };
  return I.Morph.SetNodes(frame,
    FrameParameters(
      MakeParameters(this->Kernel, this->ShapeParameter, this->SupportRadius, this->Smoothing),
      I.Scale),
    options, [this](double f) { this->UpdateBindProgress(f); });
}

namespace
{
// The handle motion of a Constraint Array without displacements: the matrix, then the
// rotation about its centre, then the translation.
struct HandleMotion
{
  Eigen::Matrix4d M;
  Eigen::Affine3d R = Eigen::Affine3d::Identity();
  Eigen::Vector3d T;
};

// The handle motion of `transform` (4x4, row-major), the rotation by `angle` degrees about
// `rotationAxis` through `rotationCentre`, and `translation`.
HandleMotion MakeHandleMotion(const double transform[16], double angle,
  const double rotationAxis[3], const double rotationCentre[3], const double translation[3])
{
  HandleMotion motion;
  Eigen::Matrix4d& M = motion.M;
  for (int r = 0; r < 4; ++r)
  {
    for (int q = 0; q < 4; ++q)
    {
      M(r, q) = transform[4 * r + q];
    }
  }
  const Eigen::Vector3d axis(rotationAxis);
  const Eigen::Vector3d pivot(rotationCentre);
  if (angle != 0)
  {
    motion.R = Eigen::Translation3d(pivot) *
      Eigen::AngleAxisd(vtkMath::RadiansFromDegrees(angle), axis.normalized()) *
      Eigen::Translation3d(-pivot);
  }
  motion.T = Eigen::Vector3d(translation);
  return motion;
}

// The targets of the handle points among the constraints `c`: moved by their displacements
// `moves` where given, else by `motion`, and then (where `linear` is set: IDW's
// BlendRotations) with the motion's derivative there. False if the motion maps a handle
// point to infinity.
bool MoveHandles(const HandleMotion& motion, const Eigen::MatrixX3d& c,
  const std::vector<bool>& isHandle, vtkDataArray* moves, Eigen::MatrixX3d& targets,
  Eigen::MatrixXd& linear)
{
  const Eigen::Matrix4d& M = motion.M;
  const Eigen::Affine3d& R = motion.R;
  const Eigen::Vector3d& t = motion.T;
  for (Eigen::Index j = 0; j < c.rows(); ++j)
  {
    if (!isHandle[j])
    {
      continue;
    }
    if (moves)
    {
      double d[3];
      moves->GetTuple(j, d);
      targets.row(j) += Eigen::RowVector3d(d[0], d[1], d[2]);
      continue;
    }
    const Eigen::Vector4d h = M * Eigen::Vector4d(c(j, 0), c(j, 1), c(j, 2), 1.0);
    if (!(std::abs(h[3]) > 0))
    {
      return false;
    }
    const Eigen::Vector3d p = h.head<3>() / h[3];
    targets.row(j) = (R * p + t).transpose();
    if (linear.size())
    {
      // The motion's derivative at the point (for IDW's proposals): R dp/dc, with
      // dp/dc = (M3 - p m^T) / w for the projective map p = M [c; 1] / w.
      const Eigen::Matrix3d D =
        R.linear() * (M.topLeftCorner<3, 3>() - p * M.block<1, 3>(3, 0)) / h[3];
      for (int r = 0; r < 3; ++r)
      {
        for (int q = 0; q < 3; ++q)
        {
          linear(j, 3 * r + q) = D(r, q);
        }
      }
    }
  }
  return true;
}

// The size of the constraints `c` that move (the diagonal of their bounding box), or
// `fallback` if none moves.
double MovingConstraintsSize(
  const Eigen::MatrixX3d& c, const Eigen::MatrixX3d& displacements, double fallback)
{
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d hi = -lo;
  for (Eigen::Index j = 0; j < c.rows(); ++j)
  {
    if (displacements.row(j).cwiseAbs().maxCoeff() > 0)
    {
      lo = lo.cwiseMin(c.row(j));
      hi = hi.cwiseMax(c.row(j));
    }
  }
  double size = (lo.array() <= hi.array()).all() ? (hi - lo).stableNorm() : 0.0;
  if (!(size > 0))
  {
    size = fallback;
  }
  return size;
}

// IDW's rotations of the constraints, estimated from the neighbours' motion (displacements
// in the frame of `scale`); `isHandle` marks the handle points (if not empty).
Eigen::MatrixXd EstimatedRotations(const deform::InverseDistanceInterpolant& idw,
  const Eigen::MatrixX3d& displacements, double scale, const std::vector<bool>& isHandle)
{
  Eigen::MatrixXd linear = idw.EstimateRotations(displacements / scale);
  for (Eigen::Index j = 0; j < displacements.rows(); ++j)
  {
    // Pinned points, and constraints that do not move, stay and do not turn (else the
    // fixed neighbours of a dragged handle would turn about themselves).
    const bool pinned = !isHandle.empty() && !isHandle[j];
    if (pinned || displacements.row(j).cwiseAbs().maxCoeff() == 0)
    {
      linear.row(j) << 1, 0, 0, 0, 1, 0, 0, 0, 1;
    }
  }
  return linear;
}

// The largest distance (world units) between IDW's images of its k nodes and `targets`,
// the frame being x' = (x - centre) / scale.
double LargestNodeMiss(const deform::InverseDistanceInterpolant& idw, Eigen::Index k,
  const Eigen::MatrixX3d& targets, const Eigen::RowVector3d& centre, double scale)
{
  std::vector<double> mapped(3 * static_cast<std::size_t>(k));
  idw.MapNodes(mapped.data());
  double worst = 0.0;
  for (Eigen::Index j = 0; j < k; ++j)
  {
    const Eigen::RowVector3d y(mapped[3 * j], mapped[3 * j + 1], mapped[3 * j + 2]);
    worst = std::max(worst, (scale * y + centre - targets.row(j)).norm());
  }
  return worst;
}

// The warning for a fit that stopped at Maximum Number Of Centres (`used` centres) with the
// boundary error `error` above `tolerance`, or "".
std::string StoppedAtMaximumWarning(
  const deform::GreedyRBFInterpolant& morph, vtkIdType used, double error, double tolerance)
{
  std::ostringstream msg;
  if (!morph.ReachedTolerance() && morph.StoppedAtMaximum())
  {
    if (morph.IsGreedy())
    {
      msg << "The greedy fit stopped at " << used
          << " centres (Maximum Number Of Centres) with a boundary error of " << error
          << ", above the tolerance " << tolerance
          << "; raise Maximum Number Of Centres or Boundary Tolerance.";
    }
    else
    {
      msg << "The dense fit used a sample of " << used << " of the " << morph.GetNumberOfNodes()
          << " constraints (Maximum Number Of Centres) and misses the others by up to " << error
          << ", above the tolerance " << tolerance
          << "; use the greedy method, or raise Maximum Number Of Centres.";
    }
  }
  return msg.str();
}
} // namespace

std::string vtkRBFDeformation::PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed)
{
  Internals& I = *this->Internal;
  const Eigen::MatrixX3d& c = I.Rest;
  Eigen::MatrixX3d targets = c;
  // IDW with BlendRotations: each constraint's local linear motion (row-major 3x3), the
  // identity unless a handle transform gives it.
  Eigen::MatrixXd linear;
  if (this->Method == INVERSE_DISTANCE && this->BlendRotations)
  {
    linear.setZero(c.rows(), 9);
    linear.col(0).setOnes();
    linear.col(4).setOnes();
    linear.col(8).setOnes();
  }
  std::string context = ": targets: ";
  bool rotationsGiven = false; // by the handle transform (IDW's BlendRotations)
  if (!this->ConstraintArray.empty())
  {
    context = ": ";
    vtkDataArray* moves =
      vtkPointSet::SafeDownCast(rest)->GetPointData()->GetArray(ConstraintDisplacements);
    rotationsGiven = moves == nullptr;
    // The handle motion: the matrix, the rotation about its centre, the translation.
    const HandleMotion motion = MakeHandleMotion(this->HandleTransform, this->HandleRotationAngle,
      this->HandleRotationAxis, this->HandleRotationCentre, this->HandleTranslation);
    if (!MoveHandles(motion, c, I.IsHandle, moves, targets, linear))
    {
      return std::string(this->GetClassName()) +
        ": HandleTransform maps a handle point to "
        "infinity (its last row gives w = 0); give an affine matrix (last row 0 0 0 1).";
    }
  }
  else if (auto* moved = vtkPointSet::SafeDownCast(deformed))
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
  if (this->ConstraintArray.empty())
  {
    for (const auto& o : this->TargetOverrides)
    {
      targets.row(static_cast<Eigen::Index>(o[0])) << o[1], o[2], o[3];
    }
    if (this->HandleIndex >= 0)
    {
      targets.row(this->HandleIndex) << this->HandleTarget[0], this->HandleTarget[1],
        this->HandleTarget[2];
    }
  }
  const Eigen::MatrixX3d displacements = targets - c;
  if (!displacements.allFinite())
  {
    return std::string(this->GetClassName()) + context +
      "the constraints' displacements are not finite (NaN, infinite or overflowing); give "
      "finite targets.";
  }

  // The tolerance: a fraction of the size of the constraints that move (of all if none).
  this->BoundaryToleranceUsed =
    this->BoundaryTolerance * MovingConstraintsSize(c, displacements, I.Scale);
  if (this->Method == INVERSE_DISTANCE)
  {
    // Rotations not given by the handle transform: estimated from the neighbours' motion.
    if (this->BlendRotations && !rotationsGiven)
    {
      linear = EstimatedRotations(I.Idw, displacements, I.Scale, I.IsHandle);
    }
    const std::string problem = I.Idw.Solve(displacements / I.Scale, linear);
    if (!problem.empty())
    {
      return std::string(this->GetClassName()) + context + problem;
    }
    // Exact at the constraints by construction: MapNodes gives what MapPoints does there
    // (a node's own proposal) in O(k), checked against the targets computed here.
    const Eigen::Index k = c.rows();
    this->BoundaryError = LargestNodeMiss(I.Idw, k, targets, I.Centre, I.Scale);
    this->NumberOfCentresUsed = static_cast<vtkIdType>(k);
    return std::string();
  }
  I.Morph.SetTolerance(this->BoundaryToleranceUsed / I.Scale);
  this->SetProgressText("Fitting the constraints");
  const std::string problem = I.Morph.Solve(
    displacements / I.Scale,
    [this](double f) { this->UpdateProgress(this->ProgressBase + this->ProgressSpan * f); },
    [this]() { return this->CheckAbort(); });
  if (!problem.empty())
  {
    return std::string(this->GetClassName()) + context + problem;
  }
  if (I.Morph.WasStopped())
  {
    return std::string(); // aborted between rounds: the base class empties the output
  }
  this->BoundaryError = I.Morph.GetMaximumError() * I.Scale;
  this->NumberOfCentresUsed = static_cast<vtkIdType>(I.Morph.GetSelected().size());
  const std::string warning = StoppedAtMaximumWarning(
    I.Morph, this->NumberOfCentresUsed, this->BoundaryError, this->BoundaryToleranceUsed);
  if (!warning.empty())
  {
    vtkWarningMacro(<< warning);
  }
  return std::string();
}

void vtkRBFDeformation::AddOutputPointArrays(vtkPointSet* output)
{
  auto add = [output](const char* name, double value)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    output->GetFieldData()->AddArray(a);
  };
  add("RBFBoundaryError", this->BoundaryError);
  add("RBFBoundaryTolerance", this->BoundaryToleranceUsed);
  vtkNew<vtkIdTypeArray> count;
  count->SetName("RBFNumberOfCentres");
  count->InsertNextValue(this->NumberOfCentresUsed);
  output->GetFieldData()->AddArray(count);
}

void vtkRBFDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double* jacobians) const
{
  // In the frame, and back: x + Scale d'(x'); the Jacobian is the frame's (no units).
  const Internals& I = *this->Internal;
  std::vector<double> local(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      local[3 * i + c] = (in[3 * i + c] - I.Centre[c]) / I.Scale;
    }
  }
  if (this->Method == INVERSE_DISTANCE)
  {
    I.Idw.MapPoints(static_cast<std::size_t>(n), local.data(), out, jacobians);
  }
  else
  {
    I.Morph.MapPoints(static_cast<std::size_t>(n), local.data(), out, jacobians);
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      out[3 * i + c] = in[3 * i + c] + I.Scale * (out[3 * i + c] - local[3 * i + c]);
    }
  }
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
  os << indent << "Method: " << this->GetMethodAsString() << "\n";
  os << indent << "BoundaryTolerance: " << this->BoundaryTolerance << "\n";
  os << indent << "InverseDistanceExponents: " << this->InverseDistanceExponents[0] << " "
     << this->InverseDistanceExponents[1] << "\n";
  os << indent << "InverseDistanceOpeningRatio: " << this->InverseDistanceOpeningRatio << "\n";
  os << indent << "BlendRotations: " << this->BlendRotations << "\n";
  os << indent << "HandleRotationAngle: " << this->HandleRotationAngle << "\n";
  os << indent << "HandleRotationAxis: (" << this->HandleRotationAxis[0] << ", "
     << this->HandleRotationAxis[1] << ", " << this->HandleRotationAxis[2] << ")\n";
  os << indent << "HandleRotationCentre: (" << this->HandleRotationCentre[0] << ", "
     << this->HandleRotationCentre[1] << ", " << this->HandleRotationCentre[2] << ")\n";
  os << indent << "ConstraintDisplacementArray: " << this->ConstraintDisplacementArray << "\n";
  os << indent << "HandleTransform:";
  for (double v : this->HandleTransform)
  {
    os << " " << v;
  }
  os << "\n";
  os << indent << "BoundaryError: " << this->BoundaryError << "\n";
  os << indent << "BoundaryToleranceUsed: " << this->BoundaryToleranceUsed << "\n";
  os << indent << "NumberOfCentresUsed: " << this->NumberOfCentresUsed << "\n";
  os << indent << "HandleTarget: (" << this->HandleTarget[0] << ", " << this->HandleTarget[1]
     << ", " << this->HandleTarget[2] << ")\n";
}
