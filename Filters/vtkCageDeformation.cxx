#include "vtkCageDeformation.h"

#include "MeanValueCoordinates.h"

#include "vtkCellArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "DeformEigenAdapters.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkCageDeformation);

struct vtkCageDeformation::Internals
{
  Eigen::MatrixX3d Rest;      // k x 3 rest cage vertices
  Eigen::MatrixX3i Triangles; // the cage triangulated
  Eigen::MatrixX3d Deformed;  // k x 3 deformed cage vertices
  std::vector<double> Weights; // n x k, row-major, when cached
};

namespace
{
// The cage's polygons, fan-triangulated (cages are made of convex polygons).
Eigen::MatrixX3i Triangulate(vtkPolyData* cage)
{
  std::vector<Eigen::Vector3i> triangles;
  vtkCellArray* polys = cage->GetPolys();
  vtkNew<vtkIdList> cell;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, cell);
    const vtkIdType npts = cell->GetNumberOfIds();
    const vtkIdType* ids = cell->GetPointer(0);
    for (vtkIdType k = 1; k + 1 < npts; ++k)
    {
      triangles.emplace_back(
        static_cast<int>(ids[0]), static_cast<int>(ids[k]), static_cast<int>(ids[k + 1]));
    }
  }
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    F.row(static_cast<Eigen::Index>(t)) = triangles[t].transpose();
  }
  return F;
}

bool SameConnectivity(vtkPolyData* a, vtkPolyData* b)
{
  vtkCellArray* pa = a->GetPolys();
  vtkCellArray* pb = b->GetPolys();
  if (pa == pb)
  {
    return true; // shared (a Transform filter passes the cells on)
  }
  if (pa->GetNumberOfCells() != pb->GetNumberOfCells() ||
    pa->GetNumberOfConnectivityIds() != pb->GetNumberOfConnectivityIds())
  {
    return false;
  }
  // Random access, not InitTraversal: the two arrays may share traversal state.
  vtkNew<vtkIdList> la;
  vtkNew<vtkIdList> lb;
  for (vtkIdType c = 0; c < pa->GetNumberOfCells(); ++c)
  {
    pa->GetCellAtId(c, la);
    pb->GetCellAtId(c, lb);
    if (la->GetNumberOfIds() != lb->GetNumberOfIds() ||
      !std::equal(la->begin(), la->end(), lb->begin()))
    {
      return false;
    }
  }
  return true;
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

void vtkCageDeformation::SetMemoryBudget(double mebibytes)
{
  mebibytes = std::max(0.0, mebibytes);
  if (mebibytes != this->MemoryBudget)
  {
    this->MemoryBudget = mebibytes;
    this->BindingParametersModified();
  }
}

std::string vtkCageDeformation::ValidateControl(vtkDataObject* rest, vtkDataObject* deformed)
{
  auto* cage = vtkPolyData::SafeDownCast(rest);
  std::ostringstream msg;
  const Eigen::MatrixX3i F = Triangulate(cage);
  if (F.rows() < 4)
  {
    msg << this->GetClassName() << ": the cage (port 1) has " << F.rows()
        << " triangles; a closed cage needs at least 4 polygons (a tetrahedron).";
    return msg.str();
  }
  // Closed and manifold: every edge is shared by exactly two triangles.
  std::map<std::pair<int, int>, int> edges;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
  {
    for (int i = 0; i < 3; ++i)
    {
      const int a = F(t, i), b = F(t, (i + 1) % 3);
      ++edges[std::make_pair(std::min(a, b), std::max(a, b))];
    }
  }
  vtkIdType boundary = 0, nonManifold = 0;
  for (const auto& e : edges)
  {
    boundary += e.second == 1 ? 1 : 0;
    nonManifold += e.second > 2 ? 1 : 0;
  }
  if (boundary > 0 || nonManifold > 0)
  {
    msg << this->GetClassName() << ": the cage (port 1) must be a closed, manifold surface, "
        << "but it has " << boundary << " boundary edges and " << nonManifold
        << " edges shared by more than two faces; close it (for example with Fill Holes) "
        << "or build a cage around the shape.";
    return msg.str();
  }
  const Eigen::MatrixX3d V = deform::PointsToEigen(cage);
  vtkIdType degenerate = 0;
  const double scale = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  for (Eigen::Index t = 0; t < F.rows(); ++t)
  {
    const Eigen::Vector3d a = V.row(F(t, 1)) - V.row(F(t, 0));
    const Eigen::Vector3d b = V.row(F(t, 2)) - V.row(F(t, 0));
    const Eigen::Vector3d n(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
      a[0] * b[1] - a[1] * b[0]);
    degenerate += n.norm() <= 1e-12 * scale * scale ? 1 : 0;
  }
  if (degenerate > 0)
  {
    msg << this->GetClassName() << ": the cage (port 1) has " << degenerate
        << " degenerate (zero-area) faces; remove them (for example with Clean).";
    return msg.str();
  }
  if (auto* moved = vtkPolyData::SafeDownCast(deformed))
  {
    if (!SameConnectivity(cage, moved))
    {
      return std::string(this->GetClassName()) +
        ": the deformed cage (port 2) has other polygons than the rest cage (port 1); it "
        "must be the rest cage with moved points.";
    }
  }
  return std::string();
}

std::string vtkCageDeformation::Bind(vtkPointSet* input, vtkDataObject* rest)
{
  auto* cage = vtkPolyData::SafeDownCast(rest);
  Internals& I = *this->Internal;
  I.Rest = deform::PointsToEigen(cage);
  I.Triangles = Triangulate(cage);
  I.Weights.clear();
  const vtkIdType n = input->GetNumberOfPoints();
  const Eigen::Index k = I.Rest.rows();
  const double bytes = 8.0 * static_cast<double>(n) * static_cast<double>(k);
  this->CoordinatesCached = bytes <= this->MemoryBudget * 1024.0 * 1024.0;
  if (!this->CoordinatesCached)
  {
    vtkWarningMacro(<< "The mean value coordinates of " << n << " points and " << k
                    << " cage vertices would take " << bytes / (1024.0 * 1024.0)
                    << " MiB, over the memory budget of " << this->MemoryBudget
                    << " MiB; they are recomputed at every evaluation (slower). Raise "
                    << "Memory Budget to cache them.");
    return std::string();
  }
  I.Weights.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(k));
  vtkSMPTools::For(0, n, 256, [&](vtkIdType b, vtkIdType e) {
    Eigen::VectorXd w;
    for (vtkIdType i = b; i < e; ++i)
    {
      double x[3];
      input->GetPoint(i, x);
      deform::MeanValueCoordinates(I.Rest, I.Triangles, Eigen::Vector3d(x[0], x[1], x[2]), w);
      std::copy(w.data(), w.data() + k, I.Weights.data() + static_cast<std::size_t>(i) * k);
    }
  });
  return std::string();
}

std::string vtkCageDeformation::PrepareEvaluation(vtkDataObject*, vtkDataObject* deformed)
{
  this->Internal->Deformed = deform::PointsToEigen(vtkPolyData::SafeDownCast(deformed));
  return std::string();
}

void vtkCageDeformation::EvaluatePositions(
  vtkIdType n, const double* in, double* out, double*) const
{
  const Internals& I = *this->Internal;
  Eigen::VectorXd w;
  for (vtkIdType i = 0; i < n; ++i)
  {
    deform::MeanValueCoordinates(
      I.Rest, I.Triangles, Eigen::Vector3d(in[3 * i], in[3 * i + 1], in[3 * i + 2]), w);
    const Eigen::Vector3d y = I.Deformed.transpose() * w;
    out[3 * i] = y[0];
    out[3 * i + 1] = y[1];
    out[3 * i + 2] = y[2];
  }
}

void vtkCageDeformation::EvaluateBoundPoints(
  vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const
{
  const Internals& I = *this->Internal;
  if (I.Weights.empty())
  {
    this->EvaluatePositions(n, in, out, jacobians);
    return;
  }
  const Eigen::Index k = I.Deformed.rows();
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double* w = I.Weights.data() + static_cast<std::size_t>(first + i) * k;
    double y[3] = { 0, 0, 0 };
    for (Eigen::Index j = 0; j < k; ++j)
    {
      y[0] += w[j] * I.Deformed(j, 0);
      y[1] += w[j] * I.Deformed(j, 1);
      y[2] += w[j] * I.Deformed(j, 2);
    }
    out[3 * i] = y[0];
    out[3 * i + 1] = y[1];
    out[3 * i + 2] = y[2];
  }
}

void vtkCageDeformation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MemoryBudget: " << this->MemoryBudget << " MiB\n";
  os << indent << "CoordinatesCached: " << this->CoordinatesCached << "\n";
}
