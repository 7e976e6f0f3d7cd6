#include "vtkCageDeformation.h"

#include "CageGeometry.h"
#include "GreenCage.h"
#include "GreenCoordinates.h"
#include "MeanValueCage.h"
#ifdef DEFORM_HAS_TETGEN
#include "HarmonicCoordinates.h"
#endif

#include "DeformCellUtilities.h"
#include "DeformEigenAdapters.h"
#include "vtkCellArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkCageDeformation);

namespace
{
// What a bind computed for one input: each point's coordinates (unless over the memory
// budget), or for harmonic coordinates its tetrahedron; and the diagnostics.
struct CageBinding : vtkDeformationFilter::Binding
{
  bool Cached = false;         // coefficients stored (false: recomputed at every evaluation)
  bool Double = false;         // coefficients stored in double
  std::vector<float> WeightsF; // n x Stride, row-major, when cached
  std::vector<double> WeightsD;

  // Gradients of the coefficients (world units), when J was needed at the bind: per row of
  // WeightsF/D, three rows of Stride values (d/dx, d/dy, d/dz). For harmonic coordinates,
  // the rows of the points outside (inside, J comes from each tetrahedron).
  bool Gradients = false;      // J of every bound point is available
  bool GradientsAsked = false; // J was needed at the bind (so a rebind would not add them)
  std::vector<float> GradientsF;
  std::vector<double> GradientsD;

  // Harmonic: each point's tetrahedron (>= 0), or -1 - its row in the outside table of
  // mean value coordinates; and its barycentric coordinates.
  std::vector<int> Tet;
  std::vector<float> Barycentric;   // 4 per point (float storage)
  std::vector<double> BarycentricD; // or double
  bool OutsideCached = false;
  // Harmonic, stored per point (HARMONIC_PER_POINT): WeightsF/D hold every point's row of
  // harmonic (inside) or mean value (outside) coordinates, and Tet is empty.
  bool HarmonicRows = false;

  // Diagnostics, per bound point.
  std::vector<float> WeightSum;
  std::vector<float> MinimumWeight;
  std::vector<unsigned char> Inside;

  std::size_t GetMemorySize() const override
  {
    return WeightsF.size() * sizeof(float) + WeightsD.size() * sizeof(double) +
      GradientsF.size() * sizeof(float) + GradientsD.size() * sizeof(double) +
      Tet.size() * sizeof(int) + Barycentric.size() * sizeof(float) +
      BarycentricD.size() * sizeof(double) + WeightSum.size() * sizeof(float) +
      MinimumWeight.size() * sizeof(float) + Inside.size();
  }

  template <typename T>
  const T* Row(vtkIdType i, std::size_t stride) const;
};

// Stores coefficients w (stride values) as row `row`, and when `gradients` is not null their
// gradients (stride x 3, column-major: an Eigen::MatrixX3d's data) as three rows.
void StoreRow(
  CageBinding& B, std::size_t row, std::size_t stride, const double* w, const double* gradients)
{
  const std::size_t offset = row * stride;
  if (B.Double)
  {
    std::copy(w, w + stride, B.WeightsD.data() + offset);
  }
  else
  {
    std::transform(
      w, w + stride, B.WeightsF.data() + offset, [](double v) { return static_cast<float>(v); });
  }
  if (!gradients)
  {
    return;
  }
  for (int c = 0; c < 3; ++c)
  {
    const std::size_t to = (3 * row + c) * stride;
    for (std::size_t j = 0; j < stride; ++j)
    {
      const double g = gradients[c * stride + j];
      if (B.Double)
        B.GradientsD[to + j] = g;
      else
        B.GradientsF[to + j] = static_cast<float>(g);
    }
  }
}

// J = I + sum_j D_j g_j^T at `n` stored rows from `row` on (D: the coefficients' vectors as
// columns x, y, z; g: the stored gradients), into jacobians (n x 9, row-major).
void StoredJacobians(const CageBinding& B, std::size_t row, std::size_t n, std::size_t stride,
  const double* x, const double* y, const double* z, double* jacobians)
{
  thread_local std::vector<double> sums;
  sums.resize(9 * n);
  const std::size_t offset = 3 * row * stride;
  // Row 3 i + c of the gradients gives column c of J - I.
  if (B.Double)
    deform::WeightedSums(B.GradientsD.data() + offset, 3 * n, stride, stride, x, y, z, sums.data());
  else
    deform::WeightedSums(B.GradientsF.data() + offset, 3 * n, stride, stride, x, y, z, sums.data());
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        jacobians[9 * i + 3 * r + c] = (r == c ? 1.0 : 0.0) + sums[9 * i + 3 * c + r];
      }
    }
  }
}

template <>
const float* CageBinding::Row<float>(vtkIdType i, std::size_t stride) const
{
  return this->WeightsF.data() + static_cast<std::size_t>(i) * stride;
}
template <>
const double* CageBinding::Row<double>(vtkIdType i, std::size_t stride) const
{
  return this->WeightsD.data() + static_cast<std::size_t>(i) * stride;
}
} // namespace

struct vtkCageDeformation::Internals
{
  // The rest cage, prepared (the same for every block of a composite input).
  int Type = MEAN_VALUE; // the coordinates bound
  // The coordinates are computed in a scale-free frame (the rest cage's bounding box
  // centred and divided by its diagonal), so that they do not depend on the units: world
  // x is (x - Centre) / Scale there. Mean value, harmonic and Green phi coefficients are
  // invariant under that map; Green psi are in frame units, so the displacements of the
  // scaled normals they multiply are scaled by Scale.
  Eigen::RowVector3d Centre = Eigen::RowVector3d::Zero();
  double Scale = 1.0;
  Eigen::MatrixX3d RestWorld;      // k x 3 rest cage vertices, world units
  Eigen::MatrixX3d Rest;           // k x 3 rest cage vertices in the scale-free frame
  Eigen::MatrixX3i Triangles;      // the cage triangulated, oriented outward
  Eigen::MatrixX3d RestNormals;    // m x 3 unit face normals (Green)
  deform::MeanValueCage MeanValue; // the cage prepared for mean value coordinates
  deform::GreenCage Green;         // the cage prepared for Green coordinates (Green only)
  double Tolerance = 0.0;          // on the cage: 1e-6 of its size
  std::size_t Stride = 0;          // coefficients per point: k, or k + m for Green
#ifdef DEFORM_HAS_TETGEN
  std::unique_ptr<deform::HarmonicCoordinates> Harmonic;
  Eigen::MatrixX3d HarmonicCage; // what Harmonic was built for, to reuse it
  Eigen::MatrixX3i HarmonicTriangles;
  double HarmonicEdge = 0.0;
#endif

  // The input being evaluated (one per block).
  std::shared_ptr<CageBinding> Bound = std::make_shared<CageBinding>();

  // The deformed state: the displacement of each coefficient's vector (vertex moves, and
  // for Green the change of the scaled normals), as columns; for Harmonic the mesh nodes'.
  std::vector<double> DX, DY, DZ;
  // Harmonic: the mesh nodes' displacements, H times the cage vertices' (N x 3), made at
  // PrepareEvaluation for a binding stored per tetrahedron, else when first needed (another
  // block's binding, or unbound positions): NodeDisplacementReady says whether they are.
  mutable Eigen::MatrixX3d NodeDisplacement;
  mutable std::atomic<bool> NodeDisplacementReady{ false };
  mutable std::mutex NodeDisplacementMutex;

#ifdef DEFORM_HAS_TETGEN
  // H times the cage vertices' displacements (DX, DY, DZ), threaded or not.
  void ComputeNodeDisplacement(bool threaded) const
  {
    const Eigen::MatrixXd& H = this->Harmonic->NodeCoordinates();
    const Eigen::Index k = this->Rest.rows();
    Eigen::MatrixX3d D(k, 3);
    D.col(0) = Eigen::Map<const Eigen::VectorXd>(this->DX.data(), k);
    D.col(1) = Eigen::Map<const Eigen::VectorXd>(this->DY.data(), k);
    D.col(2) = Eigen::Map<const Eigen::VectorXd>(this->DZ.data(), k);
    this->NodeDisplacement.resize(H.rows(), 3);
    if (threaded)
    {
      vtkSMPTools::For(0, H.rows(), 1024,
        [&](vtkIdType b, vtkIdType e)
        { this->NodeDisplacement.middleRows(b, e - b).noalias() = H.middleRows(b, e - b) * D; });
    }
    else
    {
      this->NodeDisplacement.noalias() = H * D;
    }
    this->NodeDisplacementReady.store(true, std::memory_order_release);
  }

  // The nodes' displacements, made now if PrepareEvaluation did not (thread-safe; serial,
  // under a lock that the other workers wait on: only for a binding per tetrahedron after a
  // first one per point, or for unbound positions, once per execution).
  void EnsureNodeDisplacement() const
  {
    if (!this->NodeDisplacementReady.load(std::memory_order_acquire))
    {
      std::lock_guard<std::mutex> lock(this->NodeDisplacementMutex);
      if (!this->NodeDisplacementReady.load(std::memory_order_acquire))
      {
        this->ComputeNodeDisplacement(false);
      }
    }
  }
#endif

  // A world position in the scale-free frame.
  Eigen::Vector3d Local(const Eigen::Vector3d& world) const
  {
    return (world - this->Centre.transpose()) / this->Scale;
  }

  // Mean value coordinates of world position p (the harmonic binding's points outside the
  // cage), and their gradients with respect to p (one row per cage vertex).
  void MeanValueAndGradients(
    const Eigen::Vector3d& p, Eigen::VectorXd& w, Eigen::MatrixX3d& g) const
  {
    this->MeanValue.CoordinatesAndGradients(this->Local(p), w, g);
    g /= this->Scale; // d/dx of the frame's x = (p - Centre) / Scale
  }

  // sum_j w_j D_j over the first w.size() coefficients.
  void Displacement(const Eigen::VectorXd& w, double* out) const
  {
    deform::WeightedSums(w.data(), 1, static_cast<std::size_t>(w.size()),
      static_cast<std::size_t>(w.size()), this->DX.data(), this->DY.data(), this->DZ.data(), out);
  }

#ifdef DEFORM_HAS_TETGEN
  // The harmonic displacement of an arbitrary world position (mean value outside the mesh).
  // Mean value and Green coordinates evaluate many positions at once instead.
  void DisplacementAt(const Eigen::Vector3d& x, Eigen::VectorXd& w, double* out) const
  {
    Eigen::Vector4d b;
    const int t = this->Harmonic->Locate(this->Local(x), b);
    if (t >= 0)
    {
      this->EnsureNodeDisplacement();
      this->Interpolate(t, b.data(), out);
      return;
    }
    this->MeanValue.Coordinates(this->Local(x), w);
    this->Displacement(w, out);
  }

  template <typename B>
  void Interpolate(int t, const B* b, double* out) const
  {
    out[0] = out[1] = out[2] = 0.0;
    const Eigen::MatrixX4i& tets = this->Harmonic->Tetrahedra();
    for (int c = 0; c < 4; ++c)
    {
      const double weight = static_cast<double>(b[c]);
      const Eigen::Index node = tets(t, c);
      out[0] += weight * this->NodeDisplacement(node, 0);
      out[1] += weight * this->NodeDisplacement(node, 1);
      out[2] += weight * this->NodeDisplacement(node, 2);
    }
  }

  // J in tetrahedron t, where the map is linear: I + [d_a - d_0] [p_a - p_0]^-1 (a = 1..3;
  // p: the nodes in world units, d: their displacements).
  void TetrahedronJacobian(int t, double* jacobian) const
  {
    const Eigen::MatrixX4i& tets = this->Harmonic->Tetrahedra();
    const Eigen::MatrixX3d& nodes = this->Harmonic->Nodes();
    Eigen::Matrix3d edges, moves;
    for (int a = 1; a < 4; ++a)
    {
      edges.col(a - 1) = this->Scale * (nodes.row(tets(t, a)) - nodes.row(tets(t, 0))).transpose();
      moves.col(a - 1) =
        (this->NodeDisplacement.row(tets(t, a)) - this->NodeDisplacement.row(tets(t, 0)))
          .transpose();
    }
    const Eigen::Matrix3d J = Eigen::Matrix3d::Identity() + moves * edges.inverse();
    using RowMajor = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    Eigen::Map<RowMajor> out(jacobian);
    out = J;
  }
#endif
};

namespace
{
// The cage's polygons, fan-triangulated (cages are made of convex polygons).
Eigen::MatrixX3i Triangulate(vtkPolyData* cage)
{
  return deform::FanTriangulation(cage->GetPolys());
}

} // namespace

vtkCageDeformation::vtkCageDeformation()
  : Internal(new Internals)
{
  this->SetControlPorts("vtkPolyData");
}

vtkCageDeformation::~vtkCageDeformation()
{
  delete this->Internal;
}

bool vtkCageDeformation::HasHarmonicCoordinates()
{
#ifdef DEFORM_HAS_TETGEN
  return true;
#else
  return false;
#endif
}

void vtkCageDeformation::SetCoordinates(int type)
{
  type = std::min(std::max(type, static_cast<int>(MEAN_VALUE)), static_cast<int>(HARMONIC));
  if (type != this->Coordinates)
  {
    this->Coordinates = type;
    this->BindingParametersModified();
  }
}

void vtkCageDeformation::SetHarmonicStorage(int storage)
{
  storage = std::min(
    std::max(storage, static_cast<int>(HARMONIC_AUTOMATIC)), static_cast<int>(HARMONIC_PER_POINT));
  if (storage != this->HarmonicStorage)
  {
    this->HarmonicStorage = storage;
    this->HarmonicParameterModified();
  }
}

void vtkCageDeformation::HarmonicParameterModified()
{
  // A harmonic setting binds again only while the coordinates are harmonic.
  if (this->Coordinates == HARMONIC)
  {
    this->BindingParametersModified();
  }
  else
  {
    this->Modified();
  }
}

void vtkCageDeformation::SetHarmonicEdgeLength(double fraction)
{
  // Kept as given: ValidateParameters refuses values outside [0.001, 1] with the value the
  // user set, rather than clamping it silently into a later "too small".
  if (fraction != this->HarmonicEdgeLength)
  {
    this->HarmonicEdgeLength = fraction;
    this->HarmonicParameterModified();
  }
}

void vtkCageDeformation::SetMemoryBudget(double mebibytes)
{
  mebibytes = std::max(0.0, mebibytes);
  if (mebibytes != this->MemoryBudget)
  {
    this->MemoryBudget = mebibytes;
    this->BindingParametersModified();
  }
}

void vtkCageDeformation::SetDoublePrecisionCoordinates(bool enable)
{
  if (enable != this->DoublePrecisionCoordinates)
  {
    this->DoublePrecisionCoordinates = enable;
    this->BindingParametersModified();
  }
}

void vtkCageDeformation::SetComputeDiagnostics(bool enable)
{
  if (enable != this->ComputeDiagnostics)
  {
    this->ComputeDiagnostics = enable;
    this->BindingParametersModified();
  }
}

std::string vtkCageDeformation::ValidateParameters()
{
  if (this->Coordinates == HARMONIC &&
    !(this->HarmonicEdgeLength >= 1e-3 && this->HarmonicEdgeLength <= 1.0))
  {
    std::ostringstream msg;
    msg << this->GetClassName() << ": Harmonic Edge Length is " << this->HarmonicEdgeLength
        << "; give a fraction of the cage's size from 0.001 to 1 (smaller is finer and "
        << "slower).";
    return msg.str();
  }
  if (this->Coordinates == HARMONIC && !HasHarmonicCoordinates())
  {
    return std::string(this->GetClassName()) +
      ": harmonic coordinates need TetGen, and this Deform was built without it "
      "(DEFORM_USE_TETGEN=OFF); choose Mean Value or Green coordinates, or rebuild Deform "
      "with TetGen (Debian: libtet1.5-dev).";
  }
  return std::string();
}

std::string vtkCageDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  auto* cage = vtkPolyData::SafeDownCast(rest);
  std::ostringstream msg;
  const Eigen::MatrixX3i F = Triangulate(cage);
  if (F.rows() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= cage->GetNumberOfPoints()))
  {
    msg << this->GetClassName() << ": a polygon of the cage (port 1) refers to a point that "
        << "does not exist (the cage has " << cage->GetNumberOfPoints() << " points).";
    return msg.str();
  }
  if (F.rows() < 4)
  {
    msg << this->GetClassName() << ": the cage (port 1) has " << F.rows()
        << " triangles; a closed cage needs at least 4 polygons (a tetrahedron).";
    return msg.str();
  }
  // Closed and manifold: every edge is shared by exactly two triangles.
  const deform::NonManifoldEdges open = deform::CountNonManifoldEdges(F);
  if (open.Boundary > 0 || open.NonManifold > 0)
  {
    msg << this->GetClassName() << ": the cage (port 1) must be a closed, manifold surface, "
        << "but it has " << open.Boundary << " boundary edges and " << open.NonManifold
        << " edges shared by more than two faces (the first: points " << open.FirstU << " and "
        << open.FirstV << ", in " << open.FirstCount << " faces); close it "
        << "(for example with Fill Holes) or build a cage around the shape.";
    return msg.str();
  }
  const Eigen::Index inconsistent = deform::CountInconsistentEdges(F);
  if (inconsistent > 0)
  {
    msg << this->GetClassName()
        << ": the cage (port 1) is not consistently oriented: " << inconsistent
        << " edges are traversed in the same direction by both of their "
        << "faces; orient its polygons consistently (for example with Generate Surface "
        << "Normals, Consistency on).";
    return msg.str();
  }
  // In the scale-free frame, so that the tolerances do not depend on the units.
  Eigen::RowVector3d centre;
  double scale = 1.0;
  const Eigen::MatrixX3d V = deform::NormalizedVertices(deform::PointsToEigen(cage), centre, scale);
  Eigen::Index i = -1, j = -1;
  if (deform::FirstCoincidentVertices(V, F, 1e-9, i, j))
  {
    const Eigen::RowVector3d x = V.row(i) * scale + centre;
    msg << this->GetClassName() << ": cage vertices " << i << " and " << j
        << " are at the same position (" << x[0] << ", " << x[1] << ", " << x[2]
        << "), which pinches the cage and makes its coordinates undefined there; merge "
        << "them (Clean), or make a cage with Cage Builder.";
    return msg.str();
  }
  vtkIdType degenerate = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
  {
    const Eigen::Vector3d a = V.row(F(t, 1)) - V.row(F(t, 0));
    const Eigen::Vector3d b = V.row(F(t, 2)) - V.row(F(t, 0));
    degenerate += a.cross(b).norm() <= 1e-12 ? 1 : 0;
  }
  if (degenerate > 0)
  {
    msg << this->GetClassName() << ": the cage (port 1) has " << degenerate
        << " degenerate (zero-area) faces; remove them (for example with Clean).";
    return msg.str();
  }
  if (deform::FirstSelfIntersection(V, F, 1e-9, i, j))
  {
    msg << this->GetClassName() << ": the cage (port 1) intersects itself (its triangles " << i
        << " and " << j << " cross), so it has no inside: points would be carried far "
        << "beyond the cage. Untangle it, or make a cage with Cage Builder.";
    return msg.str();
  }
  if (auto* moved = vtkPolyData::SafeDownCast(deformed))
  {
    if (!deform::SameCells(cage->GetPolys(), moved->GetPolys()))
    {
      return std::string(this->GetClassName()) +
        ": the deformed cage (port 2) has other polygons than the rest cage (port 1); it "
        "must be the rest cage with moved points.";
    }
  }
  return std::string();
}

std::string vtkCageDeformation::BindRestCage(vtkPointSet* input, vtkDataObject* rest)
{
  auto* cage = vtkPolyData::SafeDownCast(rest);
  Internals& I = *this->Internal;
  I.Type = this->Coordinates;
  I.RestWorld = deform::PointsToEigen(cage);
  // Rounded (to 2^-40) only for the harmonic mesh, which must not change with the units;
  // mean value and Green coordinates keep every bit.
  I.Rest =
    deform::NormalizedVertices(I.RestWorld, I.Centre, I.Scale, this->Coordinates == HARMONIC);
  I.Triangles = Triangulate(cage);
  if (deform::SignedVolume(I.Rest, I.Triangles) < 0)
  {
    I.Triangles.col(1).swap(I.Triangles.col(2)); // inward-oriented cage: orient it outward
  }
  I.RestNormals = deform::TriangleNormals(I.Rest, I.Triangles);
  I.MeanValue = deform::MeanValueCage(I.Rest, I.Triangles);
  I.Green = I.Type == GREEN ? deform::GreenCage(I.Rest, I.Triangles) : deform::GreenCage();
  I.Tolerance = 1e-6 * (I.Rest.colwise().maxCoeff() - I.Rest.colwise().minCoeff()).norm();
  {
    // The input in the cage's frame: beyond 1e100 cage sizes away the coordinates'
    // squares overflow.
    double b[6];
    input->GetBounds(b);
    const double far = std::max({ std::abs(b[0] - I.Centre[0]), std::abs(b[1] - I.Centre[0]),
                         std::abs(b[2] - I.Centre[1]), std::abs(b[3] - I.Centre[1]),
                         std::abs(b[4] - I.Centre[2]), std::abs(b[5] - I.Centre[2]) }) /
      I.Scale;
    if (input->GetNumberOfPoints() > 0 && !(far <= 1e100))
    {
      std::ostringstream msg;
      msg << this->GetClassName() << ": the input reaches " << far << " cage sizes from the "
          << "cage; beyond 1e100 its coordinates cannot be computed. Use a cage around the "
          << "input (Cage Builder).";
      return msg.str();
    }
  }
  return std::string();
}

#ifdef DEFORM_HAS_TETGEN
std::string vtkCageDeformation::BuildHarmonic()
{
  Internals& I = *this->Internal;
  // The solve depends on the cage alone: keep it while only the input changes.
  if (!I.Harmonic || I.HarmonicEdge != this->HarmonicEdgeLength ||
    I.HarmonicCage.rows() != I.Rest.rows() || I.HarmonicCage != I.Rest ||
    I.HarmonicTriangles.rows() != I.Triangles.rows() || I.HarmonicTriangles != I.Triangles)
  {
    I.Harmonic.reset();
    auto harmonic = std::make_unique<deform::HarmonicCoordinates>();
    deform::HarmonicCoordinatesOptions options;
    options.EdgeLength = this->HarmonicEdgeLength;
    options.Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
    options.Progress = [this](double fraction)
    {
      this->UpdateBindProgress(0.5 * fraction);
      return !this->CheckAbort();
    };
    this->UpdateBindProgress(0.0);
    const std::string problem = harmonic->Build(I.Rest, I.Triangles, options);
    if (problem == "aborted")
    {
      return problem; // the base class's abort sentinel: an empty output, no error
    }
    if (!problem.empty())
    {
      return std::string(this->GetClassName()) + ": harmonic coordinates: " + problem +
        (problem.find("too small") != std::string::npos ? "; raise Harmonic Edge Length." : "");
    }
    I.Harmonic = std::move(harmonic);
    I.HarmonicCage = I.Rest;
    I.HarmonicTriangles = I.Triangles;
    I.HarmonicEdge = this->HarmonicEdgeLength;
  }
  this->NumberOfHarmonicNodes = static_cast<vtkIdType>(I.Harmonic->Nodes().rows());
  this->NumberOfHarmonicTetrahedra = static_cast<vtkIdType>(I.Harmonic->Tetrahedra().rows());
  return std::string();
}

void vtkCageDeformation::BindHarmonicDiagnostics(vtkPointSet* input)
{
  Internals& I = *this->Internal;
  CageBinding& B = *I.Bound;
  const vtkIdType n = input->GetNumberOfPoints();
  vtkSMPTools::For(0, n, 256,
    [&](vtkIdType b, vtkIdType e)
    {
      Eigen::VectorXd w;
      for (vtkIdType i = b; i < e; ++i)
      {
        double x[3];
        input->GetPoint(i, x);
        const Eigen::Vector3d p = I.Local(Eigen::Vector3d(x[0], x[1], x[2]));
        if (B.Tet[i] < 0 || !I.Harmonic->Evaluate(p, w))
        {
          I.MeanValue.Coordinates(p, w);
        }
        B.WeightSum[i] = static_cast<float>(w.sum());
        B.MinimumWeight[i] = static_cast<float>(w.minCoeff());
        B.Inside[i] = B.Tet[i] >= 0 ? 1 : 0;
      }
    });
}

std::string vtkCageDeformation::BindHarmonic(vtkPointSet* input, double scalar, double budget)
{
  Internals& I = *this->Internal;
  CageBinding& B = *I.Bound;
  const vtkIdType n = input->GetNumberOfPoints();
  const std::size_t k = static_cast<std::size_t>(I.Rest.rows());
  const bool diagnostics = this->ComputeDiagnostics;
  std::atomic<vtkIdType> outside{ 0 };
  const std::string problem = this->BuildHarmonic();
  if (!problem.empty())
  {
    return problem;
  }
  this->UpdateBindProgress(0.5);
  // Per point (every point's row, its tetrahedron's harmonic rows combined) or per
  // tetrahedron; per point, the barycentric coordinates are kept in double until the rows
  // are made from them.
  B.GradientsAsked = this->PointJacobiansNeeded(input);
  this->HarmonicRowsStored = false;
  const double allRows = static_cast<double>(n) * k * scalar * (B.GradientsAsked ? 4.0 : 1.0);
  const bool perPoint = this->HarmonicRowsWanted(n, allRows, budget);
  const bool doubleBarycentric = B.Double || perPoint;
  B.Tet.resize(n);
  (doubleBarycentric ? B.BarycentricD.resize(4 * static_cast<std::size_t>(n))
                     : B.Barycentric.resize(4 * static_cast<std::size_t>(n)));
  vtkSMPTools::For(0, n, 1024,
    [&](vtkIdType b, vtkIdType e)
    {
      Eigen::Vector4d bary;
      vtkIdType missed = 0;
      for (vtkIdType i = b; i < e; ++i)
      {
        double x[3];
        input->GetPoint(i, x);
        const int t = I.Harmonic->Locate(I.Local(Eigen::Vector3d(x[0], x[1], x[2])), bary);
        B.Tet[i] = t;
        for (int c = 0; c < 4; ++c)
        {
          const double value = t >= 0 ? bary[c] : 0.0;
          if (doubleBarycentric)
            B.BarycentricD[4 * i + c] = value;
          else
            B.Barycentric[4 * i + c] = static_cast<float>(value);
        }
        missed += t < 0 ? 1 : 0;
      }
      outside += missed;
    });
  // Outside points: a table of mean value coordinates, one row each, in point order.
  const vtkIdType rows = outside;
  if (perPoint)
  {
    this->BindHarmonicRows(input);
    if (diagnostics)
    {
      this->BindHarmonicDiagnostics(input);
    }
    std::vector<int>().swap(B.Tet);
    std::vector<float>().swap(B.Barycentric);
    std::vector<double>().swap(B.BarycentricD);
    this->NumberOfPointsOutside = rows;
    this->WarnHarmonicOutside(rows, n);
    return std::string();
  }
  const double rowBytes = static_cast<double>(rows) * k * scalar;
  B.OutsideCached = rowBytes <= budget;
  // Inside, J comes from each tetrahedron; outside from the rows' stored gradients (three
  // times the rows' memory more), when they fit too.
  const bool rowGradients = B.OutsideCached && B.GradientsAsked && 4.0 * rowBytes <= budget;
  B.Gradients = rows == 0 || rowGradients;
  if (B.OutsideCached && B.GradientsAsked && !rowGradients)
  {
    vtkWarningMacro(<< "The gradients of the mean value rows of the points outside the cage, for "
                    << "the normals, vectors or Jacobian determinant, would take "
                    << 3.0 * rowBytes / (1024.0 * 1024.0) << " MiB more, over the memory budget "
                    << "of " << this->MemoryBudget << " MiB; they come from finite differences "
                    << "at every evaluation (slower). Raise Memory Budget to store them.");
  }
  int row = 0;
  std::vector<vtkIdType> outsidePoints;
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (B.Tet[i] < 0)
    {
      B.Tet[i] = -1 - row++;
      outsidePoints.push_back(i);
    }
  }
  if (B.OutsideCached)
  {
    const std::size_t size = static_cast<std::size_t>(rows) * k;
    (B.Double ? B.WeightsD.resize(size) : B.WeightsF.resize(size));
    (B.Double ? B.GradientsD.resize(rowGradients ? 3 * size : 0)
              : B.GradientsF.resize(rowGradients ? 3 * size : 0));
    vtkSMPTools::For(0, rows, 64,
      [&](vtkIdType b, vtkIdType e)
      {
        Eigen::VectorXd w;
        Eigen::MatrixX3d g;
        for (vtkIdType r = b; r < e; ++r)
        {
          double x[3];
          input->GetPoint(outsidePoints[r], x);
          const Eigen::Vector3d p(x[0], x[1], x[2]);
          if (rowGradients)
          {
            I.MeanValueAndGradients(p, w, g);
          }
          else
          {
            I.MeanValue.Coordinates(I.Local(p), w);
          }
          StoreRow(B, static_cast<std::size_t>(r), k, w.data(), rowGradients ? g.data() : nullptr);
        }
      });
  }
  B.Cached = B.OutsideCached;
  this->CoordinatesCached = B.Cached;
  this->BytesPerPoint = 4.0 + 4.0 * scalar +
    (B.OutsideCached && n > 0
        ? static_cast<double>(rows) * k * scalar * (B.Gradients ? 4.0 : 1.0) / n
        : 0.0);
  this->NumberOfPointsOutside = rows;
  if (diagnostics)
  {
    this->BindHarmonicDiagnostics(input);
  }
  this->WarnHarmonicOutside(rows, n);
  return std::string();
}

void vtkCageDeformation::WarnHarmonicOutside(vtkIdType outside, vtkIdType n)
{
  if (outside > 0)
  {
    vtkWarningMacro(<< outside << " of " << n << " points are outside the cage; they are "
                    << "deformed with mean value coordinates, which agree with the harmonic "
                    << "ones on the cage. Enlarge the cage to enclose the data.");
  }
}

bool vtkCageDeformation::HarmonicRowsWanted(vtkIdType points, double rowBytes, double budget)
{
  if (this->HarmonicStorage == HARMONIC_PER_TETRAHEDRON)
  {
    return false;
  }
  const bool fits = rowBytes <= budget;
  if (this->HarmonicStorage == HARMONIC_PER_POINT)
  {
    if (!fits)
    {
      vtkWarningMacro(<< "The harmonic coordinates per point would take "
                      << rowBytes / (1024.0 * 1024.0) << " MiB, over the memory budget of "
                      << this->MemoryBudget << " MiB; they are stored per tetrahedron instead "
                      << "(updates then move every mesh node). Raise Memory Budget to store "
                      << "them per point.");
    }
    return fits;
  }
  // Automatic: per point when that makes an update cheaper (k values a point, 4 k with the
  // gradients, against k a mesh node) and the rows fit.
  const double perPoint = this->Internal->Bound->GradientsAsked ? 4.0 : 1.0;
  return fits &&
    perPoint * static_cast<double>(points) <
    static_cast<double>(this->Internal->Harmonic->Nodes().rows());
}

void vtkCageDeformation::BindHarmonicRows(vtkPointSet* input)
{
  Internals& I = *this->Internal;
  CageBinding& B = *I.Bound;
  const vtkIdType n = input->GetNumberOfPoints();
  const std::size_t k = static_cast<std::size_t>(I.Rest.rows());
  B.HarmonicRows = true;
  B.Cached = true;
  B.Gradients = B.GradientsAsked;
  const std::size_t size = static_cast<std::size_t>(n) * k;
  (B.Double ? B.WeightsD.resize(size) : B.WeightsF.resize(size));
  (B.Double ? B.GradientsD.resize(B.Gradients ? 3 * size : 0)
            : B.GradientsF.resize(B.Gradients ? 3 * size : 0));
  const Eigen::MatrixXd& H = I.Harmonic->NodeCoordinates();
  const Eigen::MatrixX4i& tets = I.Harmonic->Tetrahedra();
  const Eigen::MatrixX3d& nodes = I.Harmonic->Nodes();
  const vtkIdType chunk = std::max<vtkIdType>(4096, n / 10);
  for (vtkIdType begin = 0; begin < n; begin += chunk)
  {
    const vtkIdType end = std::min(n, begin + chunk);
    vtkSMPTools::For(begin, end, 64,
      [&](vtkIdType b, vtkIdType e)
      {
        Eigen::VectorXd w(static_cast<Eigen::Index>(k));
        Eigen::MatrixX3d g(static_cast<Eigen::Index>(k), 3);
        for (vtkIdType i = b; i < e; ++i)
        {
          const int t = B.Tet[i];
          if (t < 0)
          {
            double x[3];
            input->GetPoint(i, x);
            const Eigen::Vector3d p(x[0], x[1], x[2]);
            // Outside: mean value coordinates, as for a binding per tetrahedron.
            if (B.Gradients)
              I.MeanValueAndGradients(p, w, g);
            else
              I.MeanValue.Coordinates(I.Local(p), w);
            StoreRow(B, static_cast<std::size_t>(i), k, w.data(), B.Gradients ? g.data() : nullptr);
            continue;
          }
          // w = sum_c b_c H(node_c, :), in double whatever the storage; inside the
          // tetrahedron grad b_c is constant: the rows of the inverse of its edge matrix.
          const double* bary = B.BarycentricD.data() + 4 * static_cast<std::size_t>(i);
          w.setZero();
          for (int c = 0; c < 4; ++c)
          {
            w += bary[c] * H.row(tets(t, c)).transpose();
          }
          if (B.Gradients)
          {
            Eigen::Matrix3d edges;
            for (int a = 1; a < 4; ++a)
            {
              edges.col(a - 1) =
                I.Scale * (nodes.row(tets(t, a)) - nodes.row(tets(t, 0))).transpose();
            }
            const Eigen::Matrix3d inverse = edges.inverse(); // world units
            g.setZero();
            for (int a = 1; a < 4; ++a)
            {
              const Eigen::RowVector3d grad = inverse.row(a - 1);
              g.noalias() += (H.row(tets(t, a)) - H.row(tets(t, 0))).transpose() * grad;
            }
          }
          StoreRow(B, static_cast<std::size_t>(i), k, w.data(), B.Gradients ? g.data() : nullptr);
        }
      });
    this->UpdateBindProgress(0.5 + 0.5 * static_cast<double>(end) / n);
  }
  this->HarmonicRowsStored = true;
  this->CoordinatesCached = true;
  this->BytesPerPoint = static_cast<double>(k) * (B.Double ? 8.0 : 4.0) * (B.Gradients ? 4.0 : 1.0);
}

#endif

std::string vtkCageDeformation::BindCoefficients(vtkPointSet* input, double scalar, double budget)
{
  Internals& I = *this->Internal;
  CageBinding& B = *I.Bound;
  const vtkIdType n = input->GetNumberOfPoints();
  const std::size_t k = static_cast<std::size_t>(I.Rest.rows());
  const bool diagnostics = this->ComputeDiagnostics;
  std::atomic<vtkIdType> outside{ 0 };
  const double bytes = static_cast<double>(n) * I.Stride * scalar;
  B.Cached = bytes <= budget;
  // Gradients too (three times the coefficients' memory) when J is needed.
  B.GradientsAsked = this->PointJacobiansNeeded(input);
  B.Gradients = B.Cached && B.GradientsAsked && 4.0 * bytes <= budget;
  this->CoordinatesCached = B.Cached;
  this->BytesPerPoint = B.Cached ? I.Stride * scalar * (B.Gradients ? 4.0 : 1.0) : 0.0;
  const bool needInside = I.Type == GREEN || diagnostics;
  if (B.Cached && B.GradientsAsked && !B.Gradients)
  {
    vtkWarningMacro(<< "The coordinates' gradients, for the normals, vectors or Jacobian "
                    << "determinant, would take " << 3.0 * bytes / (1024.0 * 1024.0)
                    << " MiB more, over the memory budget of " << this->MemoryBudget
                    << " MiB; they come from finite differences at every evaluation "
                    << "(slower). Raise Memory Budget to store them.");
  }
  if (!B.Cached)
  {
    vtkWarningMacro(<< "The coordinates of " << n << " points and " << I.Stride
                    << " cage coefficients would take " << bytes / (1024.0 * 1024.0)
                    << " MiB, over the memory budget of " << this->MemoryBudget
                    << " MiB; they are recomputed at every evaluation (slower). Raise "
                    << "Memory Budget to store them.");
    if (!needInside)
    {
      this->NumberOfPointsOutside = -1;
      return std::string();
    }
  }
  else if (B.Double)
  {
    B.WeightsD.resize(static_cast<std::size_t>(n) * I.Stride);
    B.GradientsD.resize(B.Gradients ? 3 * B.WeightsD.size() : 0);
  }
  else
  {
    B.WeightsF.resize(static_cast<std::size_t>(n) * I.Stride);
    B.GradientsF.resize(B.Gradients ? 3 * B.WeightsF.size() : 0);
  }
  // In chunks, so that the progress bar moves (from this thread only).
  const vtkIdType chunk = std::max<vtkIdType>(4096, n / 20);
  for (vtkIdType begin = 0; begin < n; begin += chunk)
  {
    const vtkIdType end = std::min(n, begin + chunk);
    vtkSMPTools::For(begin, end, 64,
      [&](vtkIdType b, vtkIdType e)
      {
        vtkIdType missed = 0;
        // Mean value and Green coordinates (and their gradients): 64 points at a time,
        // vectorised across points.
        const bool green = I.Type == GREEN;
        constexpr vtkIdType batch = 64;
        std::vector<double> local(3 * static_cast<std::size_t>(batch));
        std::vector<double> rows(static_cast<std::size_t>(batch) * I.Stride);
        std::vector<double> grads(B.Gradients ? 3 * rows.size() : 0);
        std::unique_ptr<bool[]> insides(new bool[static_cast<std::size_t>(batch)]);
        for (vtkIdType first = b; first < e; first += batch)
        {
          const vtkIdType count = std::min(batch, e - first);
          for (vtkIdType q = 0; q < count; ++q)
          {
            double x[3];
            input->GetPoint(first + q, x);
            Eigen::Map<Eigen::Vector3d>(local.data() + 3 * q) =
              I.Local(Eigen::Vector3d(x[0], x[1], x[2]));
          }
          if (B.Gradients)
          {
            if (green)
            {
              I.Green.CoordinatesAndGradients(local.data(), static_cast<std::size_t>(count),
                rows.data(), grads.data(), insides.get());
            }
            else
            {
              I.MeanValue.CoordinatesAndGradients(
                local.data(), static_cast<std::size_t>(count), rows.data(), grads.data());
            }
            const std::size_t used = 3 * static_cast<std::size_t>(count) * I.Stride;
            for (std::size_t v = 0; v < used; ++v)
            {
              grads[v] /= I.Scale; // d/dx of the frame's x = (p - Centre) / Scale
            }
          }
          else if (green)
          {
            I.Green.Coordinates(
              local.data(), static_cast<std::size_t>(count), rows.data(), insides.get());
          }
          else
          {
            I.MeanValue.Coordinates(local.data(), static_cast<std::size_t>(count), rows.data());
          }
          for (vtkIdType q = 0; q < count; ++q)
          {
            const vtkIdType i = first + q;
            const double* row = rows.data() + static_cast<std::size_t>(q) * I.Stride;
            const double* gradient =
              B.Gradients ? grads.data() + 3 * static_cast<std::size_t>(q) * I.Stride : nullptr;
            const bool inside = green ? insides[static_cast<std::size_t>(q)]
                                      : !needInside ||
                deform::InsideClosedMesh(I.Rest, I.Triangles,
                  Eigen::Map<const Eigen::Vector3d>(local.data() + 3 * q), I.Tolerance);
            missed += inside ? 0 : 1;
            // Not cached: only counting the points outside (and diagnostics).
            if (B.Cached)
            {
              StoreRow(B, static_cast<std::size_t>(i), I.Stride, row, gradient);
            }
            if (diagnostics)
            {
              const Eigen::Map<const Eigen::VectorXd> vertexWeights(
                row, static_cast<Eigen::Index>(k));
              B.WeightSum[i] = static_cast<float>(vertexWeights.sum());
              B.MinimumWeight[i] = static_cast<float>(vertexWeights.minCoeff());
              B.Inside[i] = inside ? 1 : 0;
            }
          }
        }
        outside += missed;
      });
    this->UpdateBindProgress(static_cast<double>(end) / n);
  }
  this->NumberOfPointsOutside = needInside ? static_cast<vtkIdType>(outside) : -1;
  if (I.Type == GREEN && this->NumberOfPointsOutside > 0)
  {
    vtkWarningMacro(<< this->NumberOfPointsOutside << " of " << n
                    << " points are outside the cage; Green coordinates extend across each "
                    << "one's nearest cage face (Lipman et al. 2008), which is continuous "
                    << "across that face but can jump where the nearest face changes. "
                    << "Enlarge the cage to enclose the data.");
  }
  return std::string();
}

std::string vtkCageDeformation::Bind(vtkPointSet* input, vtkDataObject* rest)
{
  Internals& I = *this->Internal;
  this->HarmonicRowsStored = false;
  // The rest cage, prepared in the scale-free frame, and the input's distance from it.
  const std::string problem = this->BindRestCage(input, rest);
  if (!problem.empty())
  {
    return problem;
  }
  // A new binding for this input (the previous one may still serve another block).
  I.Bound = std::make_shared<CageBinding>();
  CageBinding& B = *I.Bound;
  B.Double = this->DoublePrecisionCoordinates;

  const vtkIdType n = input->GetNumberOfPoints();
  const std::size_t k = static_cast<std::size_t>(I.Rest.rows());
  const std::size_t m = static_cast<std::size_t>(I.Triangles.rows());
  I.Stride = I.Type == GREEN ? k + m : k;
  const double scalar = B.Double ? 8.0 : 4.0;
  // The budget covers the coordinates of every block of a composite input.
  const double budget = this->MemoryBudget * 1024.0 * 1024.0 -
    static_cast<double>(this->GetBindingMemoryOfOtherBlocks());
  const bool diagnostics = this->ComputeDiagnostics;
  if (diagnostics)
  {
    B.WeightSum.resize(n);
    B.MinimumWeight.resize(n);
    B.Inside.resize(n);
  }

#ifdef DEFORM_HAS_TETGEN
  if (I.Type == HARMONIC)
  {
    // Each point's tetrahedron, and mean value coordinates for the points outside.
    return this->BindHarmonic(input, scalar, budget);
  }
#endif
  // Mean value or Green coordinates of every point, stored unless over the budget.
  return this->BindCoefficients(input, scalar, budget);
}

std::shared_ptr<vtkDeformationFilter::Binding> vtkCageDeformation::GetCurrentBinding() const
{
  return this->Internal->Bound;
}

void vtkCageDeformation::SetCurrentBinding(const std::shared_ptr<Binding>& binding)
{
  if (auto bound = std::dynamic_pointer_cast<CageBinding>(binding))
  {
    this->Internal->Bound = bound;
  }
}

bool vtkCageDeformation::IsIdentity(vtkDataObject*, vtkDataObject* deformed)
{
  return !deformed && !this->ComputeDiagnostics;
}

std::string vtkCageDeformation::PrepareEvaluation(vtkDataObject*, vtkDataObject* deformed)
{
  Internals& I = *this->Internal;
  auto* moved = vtkPolyData::SafeDownCast(deformed);
  const Eigen::MatrixX3d V = moved ? deform::PointsToEigen(moved) : I.RestWorld;
  const Eigen::Index k = I.Rest.rows();
  I.DX.assign(I.Stride, 0.0);
  I.DY.assign(I.Stride, 0.0);
  I.DZ.assign(I.Stride, 0.0);
  for (Eigen::Index j = 0; j < k; ++j)
  {
    I.DX[j] = V(j, 0) - I.RestWorld(j, 0);
    I.DY[j] = V(j, 1) - I.RestWorld(j, 1);
    I.DZ[j] = V(j, 2) - I.RestWorld(j, 2);
  }
  if (I.Type == GREEN)
  {
    // The scaled normals of the deformed cage in the rest cage's frame; psi are in frame
    // units, so their vectors are scaled back to world units.
    // (As moves of the frame's rest cage, so that an unmoved cage has no psi displacement
    // whatever the rounding of the frame.)
    const Eigen::MatrixX3d local = I.Rest + (V - I.RestWorld) / I.Scale;
    const Eigen::MatrixX3d scaled = deform::GreenScaledNormals(I.Rest, local, I.Triangles);
    for (Eigen::Index j = 0; j < I.Triangles.rows(); ++j)
    {
      I.DX[k + j] = I.Scale * (scaled(j, 0) - I.RestNormals(j, 0));
      I.DY[k + j] = I.Scale * (scaled(j, 1) - I.RestNormals(j, 1));
      I.DZ[k + j] = I.Scale * (scaled(j, 2) - I.RestNormals(j, 2));
    }
  }
#ifdef DEFORM_HAS_TETGEN
  if (I.Type == HARMONIC)
  {
    // The mesh nodes move by their harmonic coordinates: H (N x k) times the vertex moves;
    // not needed by a binding that stores rows per point (then made only if asked for).
    I.NodeDisplacementReady.store(false);
    if (!I.Bound || !I.Bound->HarmonicRows)
    {
      I.ComputeNodeDisplacement(true);
    }
  }
#endif
  return std::string();
}

void vtkCageDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double*) const
{
  const Internals& I = *this->Internal;
  if (I.Type == MEAN_VALUE || I.Type == GREEN)
  {
    // 64 points at a time, vectorised across points (unstored coordinates, the finite
    // differences' probes).
    constexpr vtkIdType batch = 64;
    const std::size_t k = I.Stride;
    thread_local std::vector<double> local, rows;
    local.resize(3 * batch);
    rows.resize(batch * k);
    for (vtkIdType first = 0; first < n; first += batch)
    {
      const vtkIdType count = std::min(batch, n - first);
      const double* x = in + 3 * first;
      for (vtkIdType q = 0; q < count; ++q)
      {
        Eigen::Map<Eigen::Vector3d>(local.data() + 3 * q) =
          I.Local(Eigen::Vector3d(x[3 * q], x[3 * q + 1], x[3 * q + 2]));
      }
      if (I.Type == GREEN)
      {
        I.Green.Coordinates(local.data(), static_cast<std::size_t>(count), rows.data(), nullptr);
      }
      else
      {
        I.MeanValue.Coordinates(local.data(), static_cast<std::size_t>(count), rows.data());
      }
      double* y = out + 3 * first;
      deform::WeightedSums(rows.data(), static_cast<std::size_t>(count), k, k, I.DX.data(),
        I.DY.data(), I.DZ.data(), y);
      for (vtkIdType c = 0; c < 3 * count; ++c)
      {
        y[c] += x[c];
      }
    }
    return;
  }
#ifdef DEFORM_HAS_TETGEN
  Eigen::VectorXd w; // harmonic: one position at a time
  for (vtkIdType i = 0; i < n; ++i)
  {
    double d[3];
    I.DisplacementAt(Eigen::Vector3d(in[3 * i], in[3 * i + 1], in[3 * i + 2]), w, d);
    for (int c = 0; c < 3; ++c)
    {
      out[3 * i + c] = in[3 * i + c] + d[c];
    }
  }
#endif
}

void vtkCageDeformation::EvaluateBoundPoints(
  vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  const CageBinding& B = *I.Bound;
#ifdef DEFORM_HAS_TETGEN
  if (I.Type == HARMONIC && !B.HarmonicRows)
  {
    I.EnsureNodeDisplacement();
    const std::size_t k = static_cast<std::size_t>(I.Rest.rows());
    Eigen::VectorXd w;
    for (vtkIdType i = 0; i < n; ++i)
    {
      const int t = B.Tet[first + i];
      double* y = out + 3 * i;
      if (t >= 0)
      {
        const std::size_t offset = 4 * static_cast<std::size_t>(first + i);
        if (B.Double)
          I.Interpolate(t, B.BarycentricD.data() + offset, y);
        else
          I.Interpolate(t, B.Barycentric.data() + offset, y);
        if (jacobians)
        {
          I.TetrahedronJacobian(t, jacobians + 9 * i);
        }
      }
      else if (B.OutsideCached)
      {
        const std::size_t row = static_cast<std::size_t>(-1 - t);
        const std::size_t offset = row * k;
        if (B.Double)
          deform::WeightedSums(
            B.WeightsD.data() + offset, 1, k, k, I.DX.data(), I.DY.data(), I.DZ.data(), y);
        else
          deform::WeightedSums(
            B.WeightsF.data() + offset, 1, k, k, I.DX.data(), I.DY.data(), I.DZ.data(), y);
        if (jacobians)
        {
          StoredJacobians(B, row, 1, k, I.DX.data(), I.DY.data(), I.DZ.data(), jacobians + 9 * i);
        }
      }
      else
      {
        I.DisplacementAt(Eigen::Vector3d(in[3 * i], in[3 * i + 1], in[3 * i + 2]), w, y);
      }
      for (int c = 0; c < 3; ++c)
      {
        y[c] += in[3 * i + c];
      }
    }
    return;
  }
#endif
  if (!B.Cached)
  {
    this->EvaluatePositions(n, in, out, jacobians);
    return;
  }
  if (B.Double)
  {
    deform::WeightedSums(B.Row<double>(first, I.Stride), static_cast<std::size_t>(n), I.Stride,
      I.Stride, I.DX.data(), I.DY.data(), I.DZ.data(), out);
  }
  else
  {
    deform::WeightedSums(B.Row<float>(first, I.Stride), static_cast<std::size_t>(n), I.Stride,
      I.Stride, I.DX.data(), I.DY.data(), I.DZ.data(), out);
  }
  for (vtkIdType i = 0; i < 3 * n; ++i)
  {
    out[i] += in[i];
  }
  if (jacobians)
  {
    StoredJacobians(B, static_cast<std::size_t>(first), static_cast<std::size_t>(n), I.Stride,
      I.DX.data(), I.DY.data(), I.DZ.data(), jacobians);
  }
}

bool vtkCageDeformation::HasBoundPointJacobian() const
{
  return this->Internal->Bound && this->Internal->Bound->Gradients;
}

bool vtkCageDeformation::BindingSuffices(const Binding* binding, vtkPointSet* input) const
{
  // A binding made without gradients binds again once J is needed (unless they were
  // asked for and did not fit the memory budget: binding again would not add them).
  const auto* bound = dynamic_cast<const CageBinding*>(binding);
  return !bound || bound->Gradients || bound->GradientsAsked || !bound->Cached ||
    !this->PointJacobiansNeeded(input);
}

void vtkCageDeformation::AddOutputPointArrays(vtkPointSet* output)
{
  const Internals& I = *this->Internal;
  if (I.Type == HARMONIC)
  {
    for (const auto& count : { std::make_pair("CageHarmonicNodes", this->NumberOfHarmonicNodes),
           std::make_pair("CageHarmonicTetrahedra", this->NumberOfHarmonicTetrahedra) })
    {
      vtkNew<vtkIdTypeArray> a;
      a->SetName(count.first);
      a->InsertNextValue(count.second);
      output->GetFieldData()->AddArray(a);
    }
  }
  const CageBinding& B = *I.Bound;
  const vtkIdType n = output->GetNumberOfPoints();
  if (!this->ComputeDiagnostics || static_cast<vtkIdType>(B.WeightSum.size()) != n)
  {
    return;
  }
  vtkNew<vtkFloatArray> sum;
  sum->SetName("CageWeightSum");
  vtkNew<vtkFloatArray> minimum;
  minimum->SetName("CageMinimumWeight");
  vtkNew<vtkUnsignedCharArray> inside;
  inside->SetName("InsideCage");
  sum->SetNumberOfValues(n);
  minimum->SetNumberOfValues(n);
  inside->SetNumberOfValues(n);
  std::copy(B.WeightSum.begin(), B.WeightSum.end(), sum->GetPointer(0));
  std::copy(B.MinimumWeight.begin(), B.MinimumWeight.end(), minimum->GetPointer(0));
  std::copy(B.Inside.begin(), B.Inside.end(), inside->GetPointer(0));
  output->GetPointData()->AddArray(sum);
  output->GetPointData()->AddArray(minimum);
  output->GetPointData()->AddArray(inside);
}

void vtkCageDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* names[] = { "MeanValue", "Green", "Harmonic" };
  os << indent << "Coordinates: " << names[this->Coordinates] << "\n";
  os << indent << "HarmonicEdgeLength: " << this->HarmonicEdgeLength << "\n";
  static const char* storages[] = { "Automatic", "PerTetrahedron", "PerPoint" };
  os << indent << "HarmonicStorage: " << storages[this->HarmonicStorage] << "\n";
  os << indent << "HarmonicRowsStored: " << this->HarmonicRowsStored << "\n";
  os << indent << "MemoryBudget: " << this->MemoryBudget << " MiB\n";
  os << indent << "DoublePrecisionCoordinates: " << this->DoublePrecisionCoordinates << "\n";
  os << indent << "ComputeDiagnostics: " << this->ComputeDiagnostics << "\n";
  os << indent << "CoordinatesCached: " << this->CoordinatesCached << "\n";
  os << indent << "BytesPerPoint: " << this->BytesPerPoint << "\n";
  os << indent << "NumberOfPointsOutside: " << this->NumberOfPointsOutside << "\n";
  os << indent << "NumberOfHarmonicNodes: " << this->NumberOfHarmonicNodes << "\n";
  os << indent << "NumberOfHarmonicTetrahedra: " << this->NumberOfHarmonicTetrahedra << "\n";
}
