// Helpers shared by the cage coordinate tests (TestCageCoordinatesFilter,
// TestHarmonicCageFilter): cages and point sets as Eigen points and VTK objects, random
// points around a cube, and comparisons. Expected values stay independent of the filter.
#ifndef CageTestUtilities_h
#define CageTestUtilities_h

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include "DeformTestUtilities.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace cagetest
{
using Points = std::vector<Eigen::Vector3d>;
using Polys = std::vector<std::vector<vtkIdType>>;
using Map = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

inline vtkSmartPointer<vtkPolyData> MakePolyData(const Points& points, const Polys& polys)
{
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (const auto& x : points)
  {
    p->InsertNextPoint(x.data());
  }
  vtkNew<vtkCellArray> cells;
  for (const auto& poly : polys)
  {
    cells->InsertNextCell(static_cast<vtkIdType>(poly.size()), poly.data());
  }
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(p);
  mesh->SetPolys(cells);
  return mesh;
}

inline Points PointsOf(vtkPointSet* set)
{
  Points x(static_cast<std::size_t>(set->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < set->GetNumberOfPoints(); ++i)
  {
    set->GetPoint(i, x[i].data());
  }
  return x;
}

inline Polys PolysOf(vtkPolyData* mesh)
{
  Polys polys;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < mesh->GetPolys()->GetNumberOfCells(); ++c)
  {
    mesh->GetPolys()->GetCellAtId(c, ids);
    polys.emplace_back(ids->begin(), ids->end());
  }
  return polys;
}

// A copy of `cage` (double points) with its points moved by `move`, same cells.
inline vtkSmartPointer<vtkPolyData> Moved(vtkPolyData* cage, const Map& move)
{
  Points x = PointsOf(cage);
  for (auto& p : x)
  {
    p = move(p);
  }
  return MakePolyData(x, PolysOf(cage));
}

// The cube cage [-1, 1]^3 (8 vertices, 12 outward triangles), with double points.
inline vtkSmartPointer<vtkPolyData> Cube()
{
  return Moved(deformtest::CubeCage(), [](const Eigen::Vector3d& p) { return p; });
}

// Signed volume of a triangle cage, independently of the library (positive: outward).
inline double SignedVolume(vtkPolyData* cage)
{
  const Points x = PointsOf(cage);
  double v = 0;
  for (const auto& t : PolysOf(cage))
  {
    for (std::size_t k = 1; k + 1 < t.size(); ++k)
    {
      v += x[t[0]].dot(x[t[k]].cross(x[t[k + 1]])) / 6.0;
    }
  }
  return v;
}

inline double Diagonal(vtkPolyData* cage)
{
  double b[6];
  cage->GetBounds(b);
  return std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
}

inline vtkSmartPointer<vtkPolyData> PointCloud(const Points& points)
{
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  vtkNew<vtkCellArray> verts;
  for (const auto& x : points)
  {
    const vtkIdType id = p->InsertNextPoint(x.data());
    verts->InsertNextCell(1, &id);
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(p);
  cloud->SetVerts(verts);
  return cloud;
}

// Random points inside the cube [-a, a]^3.
inline Points InCube(int n, double a, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-a, a);
  Points x;
  for (int i = 0; i < n; ++i)
  {
    x.emplace_back(u(rng), u(rng), u(rng));
  }
  return x;
}

// Random points outside the cube [-1, 1]^3: max-norm in [lo, hi].
inline Points OutsideCube(int n, double lo, double hi, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), r(lo, hi);
  Points x;
  while (static_cast<int>(x.size()) < n)
  {
    const Eigen::Vector3d d(u(rng), u(rng), u(rng));
    if (d.lpNorm<Eigen::Infinity>() > 1e-3)
    {
      x.push_back(d / d.lpNorm<Eigen::Infinity>() * r(rng));
    }
  }
  return x;
}

inline Points Concat(Points a, const Points& b)
{
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline vtkSmartPointer<vtkPolyData> RandomlyMoved(
  vtkPolyData* cage, double amplitude, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  return Moved(cage,
    [&](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)); });
}

inline Points Apply(const Points& x, const Map& f)
{
  Points y;
  for (const auto& p : x)
  {
    y.push_back(f(p));
  }
  return y;
}

// Random unit vectors (seeded) as the active normals of `data`, one per point.
inline void AddRandomNormals(vtkPolyData* data, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  vtkNew<vtkDoubleArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    normals->SetTuple(i, n.data());
  }
  data->GetPointData()->SetNormals(normals);
}

// How far the output's JacobianDeterminant and normals are from those of the linear map A
// (det A, and the input normals n mapped to cof(A) n = det(A) A^-T n, normalised): the
// largest of the relative determinant error and the normals' distance. Fails (returns
// infinity) when an array is missing.
inline double JacobianError(vtkPointSet* input, vtkPointSet* output, const Eigen::Matrix3d& A)
{
  vtkDataArray* det = output->GetPointData()->GetArray("JacobianDeterminant");
  vtkDataArray* in = input->GetPointData()->GetNormals();
  vtkDataArray* out = output->GetPointData()->GetNormals();
  const vtkIdType n = input->GetNumberOfPoints();
  if (!det || !in || !out || det->GetNumberOfTuples() != n || out->GetNumberOfTuples() != n ||
    n == 0)
  {
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::Matrix3d cofactor = A.determinant() * A.inverse().transpose();
  double worst = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    Eigen::Vector3d a, b;
    in->GetTuple(i, a.data());
    out->GetTuple(i, b.data());
    worst =
      std::max(worst, std::abs(det->GetTuple1(i) - A.determinant()) / std::abs(A.determinant()));
    worst = std::max(worst, (b - (cofactor * a).normalized()).norm());
  }
  return worst;
}

// The largest difference of the JacobianDeterminant arrays and of the normals of two
// outputs of the same input (infinity when one is missing).
inline double JacobianDifference(vtkPointSet* a, vtkPointSet* b)
{
  double worst = 0;
  for (const char* name : { "JacobianDeterminant", "Normals" })
  {
    vtkDataArray* x = a->GetPointData()->GetArray(name);
    vtkDataArray* y = b->GetPointData()->GetArray(name);
    if (!x || !y || x->GetNumberOfTuples() != y->GetNumberOfTuples() ||
      x->GetNumberOfComponents() != y->GetNumberOfComponents() || x->GetNumberOfTuples() == 0)
    {
      return std::numeric_limits<double>::infinity();
    }
    for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < x->GetNumberOfComponents(); ++c)
      {
        worst = std::max(worst, std::abs(x->GetComponent(i, c) - y->GetComponent(i, c)));
      }
    }
  }
  return worst;
}

inline bool AnyContains(const std::vector<std::string>& messages, const std::string& what)
{
  return std::any_of(messages.begin(), messages.end(),
    [&](const std::string& m) { return m.find(what) != std::string::npos; });
}
} // namespace cagetest

#endif
