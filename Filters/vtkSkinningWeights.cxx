// Skinning weights as point data (see the header).
#include "vtkSkinningWeights.h"

#include "DeformArrayNames.h"

#include "CageGeometry.h"
#include "DeformEigenAdapters.h"
#include "DeformParallel.h"
#include "DeformSkinningHandles.h"
#include "DeformThreads.h"
#include "SkinningWeights.h"
#include "TetrahedralFEM.h"

#ifdef DEFORM_HAS_TETGEN
#include "TetrahedralDomain.h"
#endif
#ifdef DEFORM_HAS_CGAL
#include "CageBuilder.h"
#endif

#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStaticCellLocator.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkSkinningWeights);

void vtkSkinningWeights::SetRegionArrayName(const char* name)
{
  const std::string value = deform::ArrayNameOrNone(name);
  if (value != this->RegionArrayName)
  {
    this->RegionArrayName = value;
    this->Modified();
  }
}

namespace
{
// The cost model of the weight solve: handles x nodes^1.5 units, about a microsecond each
// on the project's 2-core machine, and the most it may take.
constexpr double SecondsPerWork = 1e-6;
constexpr double MaximumSolveWork = 1.2e9;
}

namespace
{
// One constraint sample: a position and the prescribed weights there (handle, value).
struct Sample
{
  Eigen::Vector3d Position;
  std::vector<std::pair<int, double>> Values;
};

Eigen::Vector3d HandlePoint(vtkPolyData* handles, vtkIdType id)
{
  double x[3];
  handles->GetPoint(id, x);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

// Samples of the point, bone and cage handles: points as they are, bones every `spacing`
// (joints once, shared among the bones that meet there), cage vertices once, cage edges
// and triangles on barycentric grids of about `spacing`, with the vertices' weights
// interpolated linearly.
std::vector<Sample> SampleHandles(
  vtkPolyData* handles, const deform::SkinningHandles& parsed, double spacing)
{
  using deform::SkinningHandleKind;
  std::vector<Sample> samples;
  std::map<vtkIdType, std::vector<int>> jointBones;
  std::map<vtkIdType, int> cageHandle;
  for (int j = 0; j < static_cast<int>(parsed.Handles.size()); ++j)
  {
    const deform::SkinningHandle& h = parsed.Handles[j];
    switch (h.Kind)
    {
      case SkinningHandleKind::Point:
        samples.push_back({ HandlePoint(handles, h.A), { { j, 1.0 } } });
        break;
      case SkinningHandleKind::Bone:
      {
        jointBones[h.A].push_back(j);
        jointBones[h.B].push_back(j);
        const Eigen::Vector3d a = HandlePoint(handles, h.A), b = HandlePoint(handles, h.B);
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
        for (int i = 1; i < n; ++i)
        {
          samples.push_back({ a + (b - a) * (static_cast<double>(i) / n), { { j, 1.0 } } });
        }
        break;
      }
      case SkinningHandleKind::CageVertex:
        cageHandle[h.A] = j;
        samples.push_back({ HandlePoint(handles, h.A), { { j, 1.0 } } });
        break;
      default:
        break;
    }
  }
  for (const auto& joint : jointBones)
  {
    Sample s{ HandlePoint(handles, joint.first), {} };
    for (int j : joint.second)
    {
      s.Values.emplace_back(j, 1.0 / joint.second.size());
    }
    samples.push_back(s);
  }
  std::set<std::pair<vtkIdType, vtkIdType>> edges;
  for (const auto& t : parsed.CageTriangles)
  {
    const Eigen::Vector3d p[3] = { HandlePoint(handles, t[0]), HandlePoint(handles, t[1]),
      HandlePoint(handles, t[2]) };
    const int h[3] = { cageHandle.at(t[0]), cageHandle.at(t[1]), cageHandle.at(t[2]) };
    for (int e = 0; e < 3; ++e)
    {
      const int u = e, v = (e + 1) % 3;
      const auto key = std::minmax(t[u], t[v]);
      if (!edges.insert(key).second)
      {
        continue;
      }
      const int n = std::max(1, static_cast<int>(std::ceil((p[v] - p[u]).norm() / spacing)));
      for (int i = 1; i < n; ++i)
      {
        const double s = static_cast<double>(i) / n;
        samples.push_back({ (1 - s) * p[u] + s * p[v], { { h[u], 1 - s }, { h[v], s } } });
      }
    }
    const double longest =
      std::max({ (p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm() });
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    for (int a = 1; a < n; ++a)
    {
      for (int b = 1; a + b < n; ++b)
      {
        const double la = static_cast<double>(a) / n, lb = static_cast<double>(b) / n;
        const double lc = 1.0 - la - lb;
        samples.push_back(
          { la * p[0] + lb * p[1] + lc * p[2], { { h[0], la }, { h[1], lb }, { h[2], lc } } });
      }
    }
  }
  return samples;
}

// The 3D cells of `input` as tetrahedra (point ids of `input`), and the cell each came from.
Eigen::MatrixX4i VolumeTetrahedra(vtkPointSet* input, std::vector<vtkIdType>* sources = nullptr)
{
  std::vector<std::array<int, 4>> tets;
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> points;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    input->GetCell(c, cell);
    if (cell->GetCellDimension() != 3)
    {
      continue;
    }
    if (cell->GetCellType() == VTK_TETRA)
    {
      tets.push_back({ static_cast<int>(cell->GetPointId(0)), static_cast<int>(cell->GetPointId(1)),
        static_cast<int>(cell->GetPointId(2)), static_cast<int>(cell->GetPointId(3)) });
      if (sources)
      {
        sources->push_back(c);
      }
      continue;
    }
    cell->Triangulate(0, ids, points);
    for (vtkIdType k = 0; k + 3 < ids->GetNumberOfIds(); k += 4)
    {
      tets.push_back({ static_cast<int>(ids->GetId(k)), static_cast<int>(ids->GetId(k + 1)),
        static_cast<int>(ids->GetId(k + 2)), static_cast<int>(ids->GetId(k + 3)) });
      if (sources)
      {
        sources->push_back(c);
      }
    }
  }
  Eigen::MatrixX4i result(static_cast<Eigen::Index>(tets.size()), 4);
  for (std::size_t t = 0; t < tets.size(); ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      result(static_cast<Eigen::Index>(t), c) = tets[t][c];
    }
  }
  return result;
}

// The polygons and strips of a polydata as triangles (fans for polygons).
Eigen::MatrixX3i SurfaceTriangles(vtkPolyData* surface)
{
  std::vector<std::array<int, 3>> triangles;
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = surface->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
  {
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      triangles.push_back({ static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(k)),
        static_cast<int>(ids->GetId(k + 1)) });
    }
  }
  vtkCellArray* strips = surface->GetStrips();
  for (strips->InitTraversal(); strips->GetNextCell(ids);)
  {
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); ++k)
    {
      const int a = static_cast<int>(ids->GetId(k)), b = static_cast<int>(ids->GetId(k + 1)),
                c = static_cast<int>(ids->GetId(k + 2));
      triangles.push_back(k % 2 ? std::array<int, 3>{ b, a, c } : std::array<int, 3>{ a, b, c });
    }
  }
  Eigen::MatrixX3i result(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      result(static_cast<Eigen::Index>(t), c) = triangles[t][c];
    }
  }
  return result;
}

// The 2D cells of any point set as triangles (polygons fanned, strips unrolled), and the
// cell each came from.
Eigen::MatrixX3i TrianglesOf(vtkPointSet* input, std::vector<vtkIdType>& sources)
{
  std::vector<std::array<int, 3>> triangles;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    const int type = input->GetCellType(c);
    if (type != VTK_TRIANGLE && type != VTK_POLYGON && type != VTK_QUAD &&
      type != VTK_TRIANGLE_STRIP)
    {
      continue;
    }
    input->GetCellPoints(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    for (vtkIdType k = 0; type == VTK_TRIANGLE_STRIP && k + 2 < n; ++k)
    {
      const int a = static_cast<int>(ids->GetId(k)), b = static_cast<int>(ids->GetId(k + 1)),
                d = static_cast<int>(ids->GetId(k + 2));
      triangles.push_back(k % 2 ? std::array<int, 3>{ b, a, d } : std::array<int, 3>{ a, b, d });
      sources.push_back(c);
    }
    for (vtkIdType k = 1; type != VTK_TRIANGLE_STRIP && k + 1 < n; ++k)
    {
      triangles.push_back({ static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(k)),
        static_cast<int>(ids->GetId(k + 1)) });
      sources.push_back(c);
    }
  }
  Eigen::MatrixX3i result(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    result.row(static_cast<Eigen::Index>(t)) << triangles[t][0], triangles[t][1], triangles[t][2];
  }
  return result;
}

// This rank's blocks, one after the other: points, tetrahedra, triangles, and the region id
// of every point, tetrahedron and triangle (from the cell each came from).
struct LocalBlocks
{
  std::vector<Eigen::Vector3d> Points;
  std::vector<std::array<int, 4>> Tets;
  std::vector<std::array<int, 3>> Triangles;
  std::vector<double> PointRegions, TetRegions, TriangleRegions;
  long long Missing = 0; // a non-empty block without the region array
};

// The points and cells (tetrahedra from the 3D cells, triangles from the 2D cells) of this
// rank's `leaves`, and their region ids when `regionName` is not empty.
LocalBlocks CollectLocalBlocks(
  const std::vector<vtkPointSet*>& leaves, const std::string& regionName, bool cellRegions)
{
  LocalBlocks local;
  for (vtkPointSet* leaf : leaves)
  {
    const int offset = static_cast<int>(local.Points.size());
    const vtkIdType n = leaf->GetNumberOfPoints();
    for (vtkIdType i = 0; i < n; ++i)
    {
      double x[3];
      leaf->GetPoint(i, x);
      local.Points.emplace_back(x[0], x[1], x[2]);
    }
    std::vector<vtkIdType> tetSources;
    std::vector<vtkIdType> triangleSources;
    const Eigen::MatrixX4i leafTets = VolumeTetrahedra(leaf, &tetSources);
    const Eigen::MatrixX3i leafTriangles = TrianglesOf(leaf, triangleSources);
    for (Eigen::Index t = 0; t < leafTets.rows(); ++t)
    {
      local.Tets.push_back({ offset + leafTets(t, 0), offset + leafTets(t, 1),
        offset + leafTets(t, 2), offset + leafTets(t, 3) });
    }
    for (Eigen::Index t = 0; t < leafTriangles.rows(); ++t)
    {
      local.Triangles.push_back({ offset + leafTriangles(t, 0), offset + leafTriangles(t, 1),
        offset + leafTriangles(t, 2) });
    }
    if (regionName.empty())
    {
      continue;
    }
    vtkDataArray* region = cellRegions ? leaf->GetCellData()->GetArray(regionName.c_str())
                                       : leaf->GetPointData()->GetArray(regionName.c_str());
    if (!region)
    {
      local.Missing = n > 0 ? 1 : local.Missing;
      continue;
    }
    if (cellRegions)
    {
      for (vtkIdType c : tetSources)
      {
        local.TetRegions.push_back(region->GetComponent(c, 0));
      }
      for (vtkIdType c : triangleSources)
      {
        local.TriangleRegions.push_back(region->GetComponent(c, 0));
      }
    }
    else
    {
      for (vtkIdType i = 0; i < n; ++i)
      {
        local.PointRegions.push_back(region->GetComponent(i, 0));
      }
    }
  }
  return local;
}

// The canonical mesh as a point set: a vtkUnstructuredGrid of tetrahedra (k == 4), else a
// vtkPolyData of triangles (k == 3) or of points only.
vtkSmartPointer<vtkPointSet> CanonicalPointSet(const deform::CanonicalMesh& mesh, long long k)
{
  vtkSmartPointer<vtkPointSet> whole;
  vtkNew<vtkPoints> wholePoints;
  wholePoints->SetDataTypeToDouble();
  wholePoints->SetNumberOfPoints(mesh.Points.rows());
  for (Eigen::Index i = 0; i < mesh.Points.rows(); ++i)
  {
    wholePoints->SetPoint(i, mesh.Points(i, 0), mesh.Points(i, 1), mesh.Points(i, 2));
  }
  if (k == 4)
  {
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    grid->SetPoints(wholePoints);
    grid->Allocate(mesh.Cells.rows());
    for (Eigen::Index c = 0; c < mesh.Cells.rows(); ++c)
    {
      const vtkIdType ids[4] = { mesh.Cells(c, 0), mesh.Cells(c, 1), mesh.Cells(c, 2),
        mesh.Cells(c, 3) };
      grid->InsertNextCell(VTK_TETRA, 4, ids);
    }
    whole = grid;
  }
  else
  {
    auto surface = vtkSmartPointer<vtkPolyData>::New();
    surface->SetPoints(wholePoints);
    if (k == 3)
    {
      vtkNew<vtkCellArray> polys;
      for (Eigen::Index c = 0; c < mesh.Cells.rows(); ++c)
      {
        const vtkIdType ids[3] = { mesh.Cells(c, 0), mesh.Cells(c, 1), mesh.Cells(c, 2) };
        polys->InsertNextCell(3, ids);
      }
      surface->SetPolys(polys);
    }
    whole = surface;
  }
  return whole;
}

// The region ids of every rank (`local`: this rank's, in the order of its points or cells),
// gathered and put in place on `whole` as the array `regionName`, unless a rank misses the
// array. Collective when `parallel` is not null.
void AddRegionIds(vtkMultiProcessController* parallel, const deform::CanonicalMesh& mesh,
  const std::string& regionName, bool cellRegions, const std::vector<double>& local,
  long long missing, vtkPointSet* whole)
{
  missing = deform::MaximumOverRanks(parallel, missing);
  const std::vector<double> all = deform::GatherOnAllRanks(parallel, local);
  const std::vector<Eigen::Index>& map = cellRegions ? mesh.CellMap : mesh.PointMap;
  if (!missing && all.size() == map.size())
  {
    vtkNew<vtkDoubleArray> ids;
    ids->SetName(regionName.c_str());
    ids->SetNumberOfTuples(cellRegions ? mesh.Cells.rows() : mesh.Points.rows());
    ids->Fill(-1);
    for (std::size_t i = 0; i < all.size(); ++i)
    {
      ids->SetValue(map[i], all[i]);
    }
    (cellRegions ? static_cast<vtkDataSetAttributes*>(whole->GetCellData())
                 : static_cast<vtkDataSetAttributes*>(whole->GetPointData()))
      ->AddArray(ids);
  }
}

// The whole input, every block of every rank's piece, in canonical form
// (deform::Canonicalize): its 3D cells as tetrahedra (a vtkUnstructuredGrid), else its 2D
// cells as triangles (a vtkPolyData), else its points; with the region array, if named.
// `rows` receives the row of each point of `leaves`, one leaf after the other. Collective
// when `parallel` is not null.
vtkSmartPointer<vtkPointSet> WholeInput(vtkMultiProcessController* parallel,
  const std::vector<vtkPointSet*>& leaves, const std::string& regionName, bool cellRegions,
  std::vector<Eigen::Index>& rows)
{
  // This rank's blocks, one after the other: points, tetrahedra, triangles, and the region
  // id of every point, tetrahedron and triangle (from the cell each came from).
  const LocalBlocks local = CollectLocalBlocks(leaves, regionName, cellRegions);

  // One kind of cell for all ranks: tetrahedra if any rank has some.
  const long long k = deform::MaximumOverRanks(
    parallel, !local.Tets.empty() ? 4 : (!local.Triangles.empty() ? 3 : 0));
  Eigen::MatrixX3d localPoints(static_cast<Eigen::Index>(local.Points.size()), 3);
  for (std::size_t i = 0; i < local.Points.size(); ++i)
  {
    localPoints.row(static_cast<Eigen::Index>(i)) = local.Points[i].transpose();
  }
  Eigen::MatrixXi cells(0, k);
  const std::vector<double>* cellRegionValues = nullptr;
  if (k == 4)
  {
    cells.resize(static_cast<Eigen::Index>(local.Tets.size()), 4);
    for (std::size_t t = 0; t < local.Tets.size(); ++t)
    {
      const std::array<int, 4>& tet = local.Tets[t];
      cells.row(static_cast<Eigen::Index>(t)) << tet[0], tet[1], tet[2], tet[3];
    }
    cellRegionValues = &local.TetRegions;
  }
  else if (k == 3)
  {
    cells.resize(static_cast<Eigen::Index>(local.Triangles.size()), 3);
    for (std::size_t t = 0; t < local.Triangles.size(); ++t)
    {
      const std::array<int, 3>& triangle = local.Triangles[t];
      cells.row(static_cast<Eigen::Index>(t)) << triangle[0], triangle[1], triangle[2];
    }
    cellRegionValues = &local.TriangleRegions;
  }
  const deform::CanonicalMesh mesh =
    deform::GatherCanonicalMesh(parallel, localPoints, cells, &rows);
  vtkSmartPointer<vtkPointSet> whole = CanonicalPointSet(mesh, k);

  // The region ids, gathered in the order of the points (or cells), then put in place.
  if (!regionName.empty())
  {
    static const std::vector<double> none;
    const std::vector<double>& regions =
      cellRegions ? (cellRegionValues ? *cellRegionValues : none) : local.PointRegions;
    AddRegionIds(parallel, mesh, regionName, cellRegions, regions, local.Missing, whole);
  }
  return whole;
}

vtkSmartPointer<vtkDoubleArray> FieldArray(const char* name, const std::vector<double>& values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  return array;
}

// The locals that the steps of vtkSkinningWeights::ComputeWeights share: the input and the
// handles in the scale-free frame of step 0, the parsed handles, their samples and the
// domain.
struct WeightsContext
{
  vtkIdType NumPoints = 0;
  vtkSmartPointer<vtkPointSet> FrameInput;     // owns the input in the frame
  vtkSmartPointer<vtkPointSet> FrameHandleSet; // owns the handles in the frame
  vtkPointSet* Input = nullptr;                // the input in the frame
  vtkPolyData* Handles = nullptr;              // the handles in the frame
  Eigen::RowVector3d Centre;                   // the frame: world = local * Scale + Centre
  double Scale = 1.0;
  vtkDataArray* RegionArray = nullptr; // the input's region ids, when named
  deform::SkinningHandles Parsed;
  int M = 0;                       // the number of handles
  std::map<int, int> RegionHandle; // region id -> handle index
  Eigen::MatrixX3d Points;         // the input's points
  double Diagonal = 0.0;           // the input's bounding-box diagonal
  double Edge = 0.0;               // the target edge length
  std::vector<Sample> Samples;
  Eigen::MatrixX3d SamplePoints;
  Eigen::MatrixX3d Nodes;
  Eigen::MatrixX4i Tets;
  std::vector<int> PointNodes; // input points, then samples: node or -1
  std::vector<double> Outside; // same: distance outside the domain
  std::string DomainName;
};

// The settings that must be finite numbers: "" or the message.
std::string CheckFiniteSettings(double edgeLength, double radiusEdgeRatio, double tolerance)
{
  if (!std::isfinite(edgeLength) || !std::isfinite(radiusEdgeRatio) || !std::isfinite(tolerance))
  {
    std::ostringstream msg;
    msg << "Edge Length (" << edgeLength << "), Radius Edge Ratio (" << radiusEdgeRatio
        << ") and Tolerance (" << tolerance << ") must be finite numbers.";
    return msg.str();
  }
  return std::string();
}

// 0. Finite, and in the scale-free frame (the input's bounding box centred, diagonal 1): sets
// the frame and the input and handles in it; "" or the message.
std::string ToScaleFreeFrame(vtkPointSet* input, vtkPolyData* handles, WeightsContext& ctx)
{
  const Eigen::MatrixX3d world = deform::PointsToEigen(input);
  const Eigen::MatrixX3d handleWorld = deform::PointsToEigen(handles);
  if (!world.allFinite())
  {
    return "The input has non-finite (NaN or infinite) point coordinates; fix its points.";
  }
  if (!handleWorld.allFinite())
  {
    return "The handles (port 1) have non-finite (NaN or infinite) point coordinates; "
           "fix their points.";
  }
  const Eigen::RowVector3d extent = world.colwise().maxCoeff() - world.colwise().minCoeff();
  if (!(std::hypot(extent[0], extent[1], extent[2]) > 0))
  {
    return "The input's points all coincide.";
  }
  if (!std::isfinite(std::hypot(extent[0], extent[1], extent[2])))
  {
    return "The input spans more than the largest double (its coordinates differ by "
           "more than 1.8e308); rescale it.";
  }
  const Eigen::MatrixX3d local = deform::NormalizedVertices(world, ctx.Centre, ctx.Scale);
  const Eigen::MatrixX3d handleLocal = (handleWorld.rowwise() - ctx.Centre) / ctx.Scale;
  if (handleLocal.rows() > 0 &&
    (!handleLocal.allFinite() || handleLocal.cwiseAbs().maxCoeff() > 1e6))
  {
    return "The handles (port 1) are more than a million times the input's size away "
           "from it; place them in (or near) the shape.";
  }
  ctx.FrameInput = deform::WithPoints(input, local);
  ctx.FrameHandleSet = deform::WithPoints(handles, handleLocal);
  ctx.Input = ctx.FrameInput;
  ctx.Handles = vtkPolyData::SafeDownCast(ctx.FrameHandleSet);
  return std::string();
}

// The input's region array `name` (point data, or cell data when `cellRegions`) into
// ctx.RegionArray and its distinct ids >= 0, sorted, into `regionIds` (nothing when `name`
// is empty); "" or the message.
std::string ReadRegionIds(
  WeightsContext& ctx, const std::string& name, bool cellRegions, std::vector<int>& regionIds)
{
  if (name.empty())
  {
    return std::string();
  }
  vtkPointSet* input = ctx.Input;
  ctx.RegionArray = cellRegions ? input->GetCellData()->GetArray(name.c_str())
                                : input->GetPointData()->GetArray(name.c_str());
  vtkDataArray* regionArray = ctx.RegionArray;
  if (!regionArray)
  {
    return "The input has no " + std::string(cellRegions ? "cell" : "point") + " array \"" + name +
      "\" (RegionArrayName).";
  }
  std::set<int> ids;
  for (vtkIdType i = 0; i < regionArray->GetNumberOfTuples(); ++i)
  {
    const double value = regionArray->GetComponent(i, 0);
    if (!std::isfinite(value) || std::abs(value) > 1e9)
    {
      std::ostringstream msg;
      msg << "The region array \"" << name << "\" has the value " << value << " at "
          << (cellRegions ? "cell " : "point ") << i
          << "; region ids are whole numbers (negative: no region).";
      return msg.str();
    }
    const int r = static_cast<int>(std::lround(value));
    if (r >= 0)
    {
      ids.insert(r);
    }
  }
  regionIds.assign(ids.begin(), ids.end());
  return std::string();
}

// Point handles at one position would share the weight 1 that each must have there: "" or
// the message naming the first two.
std::string CheckDistinctPointHandles(vtkPolyData* handles, const deform::SkinningHandles& parsed)
{
  const int m = static_cast<int>(parsed.Handles.size());
  std::vector<std::pair<Eigen::Vector3d, int>> at;
  for (int j = 0; j < m; ++j)
  {
    if (parsed.Handles[j].Kind == deform::SkinningHandleKind::Point)
    {
      double x[3];
      handles->GetPoint(parsed.Handles[j].A, x);
      at.emplace_back(Eigen::Vector3d(x[0], x[1], x[2]), j);
    }
  }
  std::sort(
    at.begin(), at.end(), [](const auto& p, const auto& q) { return p.first[0] < q.first[0]; });
  for (std::size_t p = 0; p < at.size(); ++p)
  {
    for (std::size_t q = p + 1; q < at.size() && at[q].first[0] - at[p].first[0] <= 1e-9; ++q)
    {
      if ((at[q].first - at[p].first).norm() <= 1e-9)
      {
        const int a = std::min(at[p].second, at[q].second);
        const int b = std::max(at[p].second, at[q].second);
        return "Handles " + std::to_string(a) + " ('" + parsed.Handles[a].Name + "') and " +
          std::to_string(b) + " ('" + parsed.Handles[b].Name +
          "') are at the same position; each must have weight 1 there, which they cannot "
          "both have. Remove one, or move it.";
      }
    }
  }
  return std::string();
}

// 1. Regions from the input's id array, then all handles in the shared order: sets
// ctx.RegionArray, Parsed, M and RegionHandle; "" or the message.
std::string ParseHandles(WeightsContext& ctx, const std::string& regionName, bool cellRegions)
{
  std::vector<int> regionIds;
  std::string error = ReadRegionIds(ctx, regionName, cellRegions, regionIds);
  if (!error.empty())
  {
    return error;
  }
  const std::string handleError =
    deform::ExtractSkinningHandles(ctx.Handles, &regionIds, ctx.Parsed);
  if (!handleError.empty())
  {
    return "Bad handles: " + handleError;
  }
  const deform::SkinningHandles& parsed = ctx.Parsed;
  const int m = static_cast<int>(parsed.Handles.size());
  ctx.M = m;
  error = CheckDistinctPointHandles(ctx.Handles, parsed);
  if (!error.empty())
  {
    return error;
  }
  for (int j = 0; j < m; ++j)
  {
    if (parsed.Handles[j].Kind == deform::SkinningHandleKind::Region)
    {
      ctx.RegionHandle[parsed.Handles[j].Region] = j;
    }
  }

  if (m > ctx.NumPoints)
  {
    std::ostringstream msg;
    msg << "There are " << m << " handles but only " << ctx.NumPoints << " input points; give "
        << "at most as many handles as points (each point gets one weight per handle, so "
        << "more handles cannot shape the result more), or a finer input.";
    return msg.str();
  }
  return std::string();
}

// 2. The handles' samples, every half of the target edge length (`edgeLength` relative to
// the input's diagonal): sets ctx.Points, Diagonal, Edge, Samples and SamplePoints; "" or
// the message.
std::string PrepareSamples(WeightsContext& ctx, double edgeLength)
{
  ctx.Points = deform::PointsToEigen(ctx.Input);
  ctx.Diagonal = ctx.Input->GetLength();
  if (!(ctx.Diagonal > 0.0))
  {
    return "The input's points all coincide.";
  }
  ctx.Edge = edgeLength * ctx.Diagonal;
  ctx.Samples = SampleHandles(ctx.Handles, ctx.Parsed, 0.5 * ctx.Edge);
  ctx.SamplePoints.resize(static_cast<Eigen::Index>(ctx.Samples.size()), 3);
  for (std::size_t s = 0; s < ctx.Samples.size(); ++s)
  {
    ctx.SamplePoints.row(static_cast<Eigen::Index>(s)) = ctx.Samples[s].Position.transpose();
  }
  return std::string();
}

// The domain of the input's 3D cells (ctx.Tets): its nodes are the input's points, and each
// sample goes to the nearest corner of the tetrahedron that holds it (-1 and its distance
// when outside all of them).
void SnapSamplesToCells(WeightsContext& ctx)
{
  const vtkIdType numPoints = ctx.NumPoints;
  const Eigen::MatrixX3d& points = ctx.Points;
  const Eigen::MatrixX4i& tets = ctx.Tets;
  const std::vector<Sample>& samples = ctx.Samples;
  std::vector<int>& pointNodes = ctx.PointNodes;
  std::vector<double>& outside = ctx.Outside;
  ctx.DomainName = "the input's 3D cells";
  ctx.Nodes = points;
  pointNodes.resize(numPoints + samples.size());
  outside.assign(numPoints + samples.size(), 0.0);
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    pointNodes[i] = static_cast<int>(i);
  }
  // Samples: the nearest corner of the tetrahedron that holds them.
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> gridPoints;
  gridPoints->SetDataTypeToDouble();
  gridPoints->SetNumberOfPoints(numPoints);
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    gridPoints->SetPoint(i, points(i, 0), points(i, 1), points(i, 2));
  }
  grid->SetPoints(gridPoints);
  grid->Allocate(tets.rows());
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
  {
    const vtkIdType ids[4] = { tets(t, 0), tets(t, 1), tets(t, 2), tets(t, 3) };
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    double x[3] = { samples[s].Position[0], samples[s].Position[1], samples[s].Position[2] };
    double pcoords[3], w[4];
    const vtkIdType c = locator->FindCell(x, 1e-9 * ctx.Diagonal, cell, pcoords, w);
    if (c < 0)
    {
      // Outside: the distance to the nearest cell.
      double closest[3], d2 = 0.0;
      vtkIdType cellId = -1;
      int subId = 0;
      locator->FindClosestPoint(x, closest, cell, cellId, subId, d2);
      pointNodes[numPoints + s] = -1;
      outside[numPoints + s] = std::sqrt(d2);
      continue;
    }
    const int corner = static_cast<int>(std::max_element(w, w + 4) - w);
    pointNodes[numPoints + s] = tets(c, corner);
  }
}

#ifdef DEFORM_HAS_TETGEN
#ifdef DEFORM_HAS_CGAL
// A closed envelope that follows the shape (the Cage Builder's), meshed with the input's
// points and the handle samples as nodes: "", "aborted" or the message.
std::string TetrahedralizeEnvelope(const WeightsContext& ctx, const Eigen::MatrixX3i& triangles,
  const deform::TetrahedralDomainOptions& options, deform::TetrahedralDomain& domain)
{
  const vtkIdType numPoints = ctx.NumPoints;
  const Eigen::MatrixX3d& points = ctx.Points;
  const Eigen::MatrixX3d& samplePoints = ctx.SamplePoints;
  deform::CageBuilderOptions envelope;
  envelope.TargetNumberOfVertices = 2000;
  envelope.Alpha = 0.02;
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  std::string error = deform::BuildEnclosingDomain(points, triangles, envelope, V, F);
  if (error.empty())
  {
    Eigen::MatrixX3d extra(numPoints + samplePoints.rows(), 3);
    extra << points, samplePoints;
    error = deform::TetrahedralizeClosedSurface(V, F, extra, options, domain);
  }
  if (error.empty())
  {
    // PointNodes: the envelope's vertices, then the input's points, then the samples.
    domain.PointNodes.erase(domain.PointNodes.begin(), domain.PointNodes.begin() + V.rows());
    domain.OutsideDistance.erase(
      domain.OutsideDistance.begin(), domain.OutsideDistance.begin() + V.rows());
  }
  return error;
}
#endif

// The input's bounding box padded by 5% of its diagonal, tetrahedralised as the convex hull
// of the points and the box's corners (dropped again from the point-to-node map): "",
// "aborted" or the message. Sets the options' edge length relative to the box's diagonal.
std::string TetrahedralizeBox(const WeightsContext& ctx, deform::TetrahedralDomainOptions& options,
  deform::TetrahedralDomain& domain)
{
  const vtkIdType numPoints = ctx.NumPoints;
  const Eigen::MatrixX3d& points = ctx.Points;
  // The box's corners join the points; the hull is then the box.
  double b[6];
  ctx.Input->GetBounds(b);
  const double pad = 0.05 * ctx.Diagonal;
  Eigen::MatrixX3d withBox(numPoints + 8, 3);
  withBox.topRows(numPoints) = points;
  for (int c = 0; c < 8; ++c)
  {
    withBox.row(numPoints + c) << (c & 1 ? b[1] + pad : b[0] - pad),
      (c & 2 ? b[3] + pad : b[2] - pad), (c & 4 ? b[5] + pad : b[4] - pad);
  }
  // Relative to the box's diagonal, the edge keeps its length.
  options.EdgeLength =
    ctx.Edge / (withBox.colwise().maxCoeff() - withBox.colwise().minCoeff()).norm();
  std::string error = deform::TetrahedralizeConvexHull(withBox, ctx.SamplePoints, options, domain);
  if (error.empty())
  {
    // Drop the corners from the point-to-node map.
    domain.PointNodes.erase(
      domain.PointNodes.begin() + numPoints, domain.PointNodes.begin() + numPoints + 8);
    domain.OutsideDistance.erase(
      domain.OutsideDistance.begin() + numPoints, domain.OutsideDistance.begin() + numPoints + 8);
  }
  return error;
}

// TetGen's domain for an input without 3D cells: the inside of a closed manifold surface,
// else (domainType) the alpha-wrap envelope, the padded bounding box or the convex hull of
// the points. Sets ctx.DomainName, and on success ctx.Nodes, Tets, PointNodes and Outside;
// "", "aborted" or TetGen's (or CGAL's) message.
std::string TetrahedralizeInput(
  WeightsContext& ctx, int domainType, deform::TetrahedralDomainOptions& options)
{
  const Eigen::MatrixX3d& points = ctx.Points;
  const Eigen::MatrixX3d& samplePoints = ctx.SamplePoints;
  deform::TetrahedralDomain domain;
  std::string error;
  vtkPolyData* surface = vtkPolyData::SafeDownCast(ctx.Input);
  const Eigen::MatrixX3i triangles = surface ? SurfaceTriangles(surface) : Eigen::MatrixX3i(0, 3);
  if (triangles.rows() > 0 && deform::IsClosedManifold(triangles))
  {
    ctx.DomainName = "the inside of the closed input surface";
    error = deform::TetrahedralizeClosedSurface(points, triangles, samplePoints, options, domain);
  }
  else if (domainType == vtkSkinningWeights::ENVELOPE)
  {
    ctx.DomainName = "the input's alpha-wrap envelope";
#ifdef DEFORM_HAS_CGAL
    error = TetrahedralizeEnvelope(ctx, triangles, options, domain);
#else
    error = "Domain Envelope needs a Deform built with CGAL (DEFORM_USE_CGAL=ON); use "
            "Convex Hull or Bounding Box";
#endif
  }
  else if (domainType == vtkSkinningWeights::BOUNDING_BOX)
  {
    ctx.DomainName = "the input's padded bounding box";
    error = TetrahedralizeBox(ctx, options, domain);
  }
  else
  {
    ctx.DomainName = "the convex hull of the input's points";
    error = deform::TetrahedralizeConvexHull(points, samplePoints, options, domain);
  }
  if (!error.empty())
  {
    return error;
  }
  ctx.Nodes = std::move(domain.Nodes);
  ctx.Tets = std::move(domain.Tets);
  ctx.PointNodes = std::move(domain.PointNodes);
  ctx.Outside = std::move(domain.OutsideDistance);
  return std::string();
}
#endif

// 3. The domain: the input's 3D cells, else (TetGen) the inside of a closed surface or an
// enclosing envelope, box or hull, TetGen's progress (creeping towards 0.15) and abort
// checks going through `algorithm`. Sets ctx.DomainName, Nodes, Tets, PointNodes and
// Outside; "", "aborted" or the message.
std::string BuildDomain(WeightsContext& ctx, vtkAlgorithm* algorithm, int domainType,
  double edgeLength, double radiusEdgeRatio)
{
  ctx.Tets = VolumeTetrahedra(ctx.Input);
  if (ctx.Tets.rows() > 0)
  {
    SnapSamplesToCells(ctx);
    return std::string();
  }
#ifdef DEFORM_HAS_TETGEN
  deform::TetrahedralDomainOptions options;
  options.EdgeLength = edgeLength;
  options.RadiusEdgeRatio = radiusEdgeRatio;
  int checks = 0;
  options.KeepGoing = [algorithm, &checks]()
  {
    // TetGen's refinement has no known length: creep towards 0.15 (a repeated value
    // raises no progress event, and the GUI looks at its abort button on those).
    ++checks;
    algorithm->UpdateProgress(0.15 * checks / (checks + 20.0));
    return !algorithm->CheckAbort();
  };
  const std::string error = TetrahedralizeInput(ctx, domainType, options);
  if (error == "aborted")
  {
    return "aborted";
  }
  if (!error.empty())
  {
    return "Cannot build the domain (" + ctx.DomainName + "): " + error + ".";
  }
  return std::string();
#else
  (void)algorithm;
  (void)domainType;
  (void)edgeLength;
  (void)radiusEdgeRatio;
  return "This build has no TetGen (DEFORM_USE_TETGEN=OFF): the input must have 3D "
         "cells (tetrahedra or other volume cells) to serve as the domain.";
#endif
}

// 4. Handles outside the domain: "" or the message naming the first one, where its sample
// is (in the input's units) and how far outside.
std::string CheckSamplesInDomain(const WeightsContext& ctx)
{
  const vtkIdType numPoints = ctx.NumPoints;
  const std::vector<Sample>& samples = ctx.Samples;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    if (ctx.PointNodes[numPoints + s] < 0)
    {
      std::ostringstream msg;
      const int j = samples[s].Values.front().first;
      msg << "Handle " << j << " (" << ctx.Parsed.Handles[j].Name << ") is outside the domain ("
          << ctx.DomainName << "): its " << (samples[s].Values.size() > 1 ? "sample" : "point")
          << " at (" << (samples[s].Position.transpose() * ctx.Scale + ctx.Centre) << ") is "
          << ctx.Outside[numPoints + s] * ctx.Scale << " away from it ("
          << ctx.Outside[numPoints + s] / ctx.Diagonal
          << " of the input's diagonal). Move it inside.";
      return msg.str();
    }
  }
  return std::string();
}

// Node -> the sum of the prescribed rows that land on it (m values) and how many they are.
using PrescribedRows = std::map<int, std::pair<Eigen::VectorXd, int>>;

// Adds the prescribed weights `values` (handle, value) to the row of `node`.
void Prescribe(
  PrescribedRows& prescribed, int m, int node, const std::vector<std::pair<int, double>>& values)
{
  auto it = prescribed.find(node);
  if (it == prescribed.end())
  {
    it = prescribed.emplace(node, std::make_pair(Eigen::VectorXd::Zero(m).eval(), 0)).first;
  }
  for (const auto& v : values)
  {
    it->second.first[v.first] += v.second;
  }
  ++it->second.second;
}

// The region handles' rows: every input point in a region (cellRegions: every point of a
// cell in it) gets weight 1 for its regions, shared equally among them.
void PrescribeRegions(const WeightsContext& ctx, bool cellRegions, PrescribedRows& prescribed)
{
  const vtkIdType numPoints = ctx.NumPoints;
  vtkPointSet* input = ctx.Input;
  vtkDataArray* regionArray = ctx.RegionArray;
  // Point regions: the point's own id; cell regions: every point of the cell.
  std::vector<std::set<int>> pointRegions(numPoints);
  if (cellRegions)
  {
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
    {
      const int r = static_cast<int>(std::lround(regionArray->GetComponent(c, 0)));
      if (r < 0)
      {
        continue;
      }
      input->GetCellPoints(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        pointRegions[ids->GetId(k)].insert(r);
      }
    }
  }
  else
  {
    for (vtkIdType i = 0; i < numPoints; ++i)
    {
      const int r = static_cast<int>(std::lround(regionArray->GetComponent(i, 0)));
      if (r >= 0)
      {
        pointRegions[i].insert(r);
      }
    }
  }
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    if (pointRegions[i].empty() || ctx.PointNodes[i] < 0)
    {
      continue;
    }
    std::vector<std::pair<int, double>> values;
    for (int r : pointRegions[i])
    {
      values.emplace_back(ctx.RegionHandle.at(r), 1.0 / pointRegions[i].size());
    }
    Prescribe(prescribed, ctx.M, ctx.PointNodes[i], values);
  }
}

// 5. The constraints: node -> mean of the prescribed rows that land on it (`constrained`
// and the rows of `values`); "" or the message naming a handle that constrains no node.
std::string BuildConstraints(const WeightsContext& ctx, bool cellRegions,
  std::vector<int>& constrained, Eigen::MatrixXd& values)
{
  const vtkIdType numPoints = ctx.NumPoints;
  const int m = ctx.M;
  const deform::SkinningHandles& parsed = ctx.Parsed;
  PrescribedRows prescribed;
  for (std::size_t s = 0; s < ctx.Samples.size(); ++s)
  {
    Prescribe(prescribed, m, ctx.PointNodes[numPoints + s], ctx.Samples[s].Values);
  }
  if (ctx.RegionArray)
  {
    PrescribeRegions(ctx, cellRegions, prescribed);
  }
  values.resize(static_cast<Eigen::Index>(prescribed.size()), m);
  for (const auto& p : prescribed)
  {
    values.row(static_cast<Eigen::Index>(constrained.size())) =
      p.second.first.transpose() / p.second.second;
    constrained.push_back(p.first);
  }
  // Every handle must own at least one node (e.g. two handles snapped onto one node).
  for (int j = 0; j < m; ++j)
  {
    if (!(values.rows() > 0 && values.col(j).maxCoeff() > 0.0))
    {
      return "Handle " + std::to_string(j) + " (" + parsed.Handles[j].Name +
        ") constrains no node of the domain" +
        (parsed.Handles[j].Kind == deform::SkinningHandleKind::Region
            ? std::string(": no input point has that region id.")
            : std::string(": refine the mesh (EdgeLength) or move it."));
    }
  }
  return std::string();
}

// One sparse solve per handle and active-set iteration, each about nodes^1.5: "" or the
// message refusing a solve that would take more than MaximumSolveWork (`edgeLength`: the
// filter's, for the message).
std::string CheckSolveWork(const WeightsContext& ctx, double edgeLength)
{
  const int m = ctx.M;
  const double work = double(m) * std::pow(double(ctx.Nodes.rows()), 1.5);
  if (work > MaximumSolveWork)
  {
    std::ostringstream msg;
    msg.precision(2);
    msg << "The solve for " << m << " handles on a domain of " << ctx.Nodes.rows()
        << " nodes would take about " << work * SecondsPerWork / 60.0
        << " minutes; use fewer handles, or a larger Edge Length (now " << edgeLength
        << ") for a coarser domain.";
    return msg.str();
  }
  return std::string();
}

// The warning for the handles whose QP did not converge within `maximumIterations`.
std::string ConvergenceWarning(
  const WeightsContext& ctx, const deform::SkinningWeightReport& report, int maximumIterations)
{
  std::ostringstream msg;
  msg << "The bounded biharmonic QP did not converge within " << maximumIterations
      << " active-set iterations for:";
  for (int j = 0; j < ctx.M; ++j)
  {
    if (!report.Converged[j])
    {
      msg << " " << ctx.Parsed.Handles[j].Name << " (residual " << report.Residual[j] << ", "
          << report.ViolatedBounds[j] << " violated bounds)";
    }
  }
  msg << ". Raise MaximumIterations or Tolerance; the weights were clamped and normalised.";
  return msg.str();
}

// The weights of the input's points (numPoints x m, `weights`) from those of their nodes;
// returns the number of input points outside the domain (weights 0).
vtkIdType WeightsAtPoints(
  const WeightsContext& ctx, const Eigen::MatrixXd& nodeWeights, Eigen::MatrixXd& weights)
{
  weights = Eigen::MatrixXd::Zero(ctx.NumPoints, ctx.M);
  vtkIdType unmapped = 0; // input points outside the domain (not used by its surface)
  for (vtkIdType i = 0; i < ctx.NumPoints; ++i)
  {
    if (ctx.PointNodes[i] >= 0)
    {
      weights.row(i) = nodeWeights.row(ctx.PointNodes[i]);
    }
    else
    {
      ++unmapped;
    }
  }
  return unmapped;
}

// The output arrays: SkinningWeights (one component per handle, named after it) and the
// diagnostics of the solve, into `result`.
void AddWeightArrays(const WeightsContext& ctx, const Eigen::MatrixXd& weights,
  const deform::SkinningWeightReport& report, double truncation, vtkFieldData* result)
{
  const vtkIdType numPoints = ctx.NumPoints;
  const int m = ctx.M;
  vtkNew<vtkDoubleArray> array;
  array->SetName("SkinningWeights");
  array->SetNumberOfComponents(m);
  array->SetNumberOfTuples(numPoints);
  for (int j = 0; j < m; ++j)
  {
    array->SetComponentName(j, ctx.Parsed.Handles[j].Name.c_str());
  }
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      array->SetTypedComponent(i, j, weights(i, j));
    }
  }
  result->AddArray(array);
  result->AddArray(
    FieldArray("SkinningWeightsTetrahedra", { static_cast<double>(ctx.Tets.rows()) }));
  result->AddArray(FieldArray("SkinningWeightsNodes", { static_cast<double>(ctx.Nodes.rows()) }));
  result->AddArray(
    FieldArray("SkinningWeightsFactorizations", { static_cast<double>(report.Factorizations) }));
  std::vector<double> iterations(m), violated(m);
  for (int j = 0; j < m; ++j)
  {
    iterations[j] = report.Iterations[j];
    violated[j] = report.ViolatedBounds[j];
  }
  result->AddArray(FieldArray("SkinningWeightsIterations", iterations));
  result->AddArray(FieldArray("SkinningWeightsViolatedBounds", violated));
  result->AddArray(FieldArray("SkinningWeightsResidual", report.Residual));
  result->AddArray(FieldArray("SkinningWeightsPartitionError", { report.PartitionError }));
  result->AddArray(FieldArray("SkinningWeightsTruncationError", { truncation }));
}
} // namespace

bool vtkSkinningWeights::HasTetGen()
{
#ifdef DEFORM_HAS_TETGEN
  return true;
#else
  return false;
#endif
}

bool vtkSkinningWeights::HasCGAL()
{
#ifdef DEFORM_HAS_CGAL
  return true;
#else
  return false;
#endif
}

vtkSkinningWeights::vtkSkinningWeights()
{
  this->SetNumberOfInputPorts(2);
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkSkinningWeights::~vtkSkinningWeights()
{
  this->SetController(nullptr);
}

vtkCxxSetObjectMacro(vtkSkinningWeights, Controller, vtkMultiProcessController);

int vtkSkinningWeights::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    // A composite dataset: one domain for all its blocks.
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  }
  else
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSkinningWeights::ComputeInputUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The input: the piece asked for; the handles: whole on every rank.
  this->Superclass::ComputeInputUpdateExtent(request, inputVector, outputVector);
  using SDDP = vtkStreamingDemandDrivenPipeline;
  if (inputVector[1]->GetNumberOfInformationObjects() > 0)
  {
    vtkInformation* handleInfo = inputVector[1]->GetInformationObject(0);
    handleInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
    handleInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
    handleInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSkinningWeights::FillOutputPortInformation(int, vtkInformation* info)
{
  // A point set, or a composite dataset of them: RequestDataObject makes the concrete type.
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject");
  return 1;
}

//------------------------------------------------------------------------------
int vtkSkinningWeights::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The output is of the input's type: a point set, or a composite dataset of them.
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  if (!input)
  {
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(outInfo);
  if (!output || !output->IsA(input->GetClassName()))
  {
    outInfo->Set(vtkDataObject::DATA_OBJECT(), vtk::TakeSmartPointer(input->NewInstance()));
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSkinningWeights::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The solve's threads follow vtkSMPTools' thread count, the process's set-up left alone.
  int result = 0;
  deform::WithDeformThreads(
    [&] { result = this->ExecuteData(request, inputVector, outputVector); });
  return result;
}

//------------------------------------------------------------------------------
int vtkSkinningWeights::ExecuteData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* output = vtkDataObject::GetData(outputVector, 0);
  if (!input || !output)
  {
    return 0;
  }
  // The point sets of the input: itself, or every block of a composite one (one domain for
  // all of them, so that the weights are continuous across blocks), and their outputs.
  std::vector<vtkPointSet*> leaves;
  std::vector<vtkSmartPointer<vtkPointSet>> outputs;
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (composite)
  {
    auto* compositeOutput = vtkCompositeDataSet::SafeDownCast(output);
    compositeOutput->CopyStructure(composite);
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* leaf = vtkPointSet::SafeDownCast(it->GetCurrentDataObject()))
      {
        leaves.push_back(leaf);
        outputs.push_back(vtk::TakeSmartPointer(leaf->NewInstance()));
        compositeOutput->SetDataSet(it, outputs.back());
      }
    }
  }
  else if (auto* single = vtkPointSet::SafeDownCast(input))
  {
    leaves.push_back(single);
    outputs.push_back(vtkPointSet::SafeDownCast(output));
  }
  // Communicate only when the pipeline asks for one piece of several. Every rank takes
  // part in the collective steps below, whatever its piece holds.
  vtkMultiProcessController* parallel =
    deform::ParallelControllerFor(this->Controller, outputVector->GetInformationObject(0));
  vtkSmartPointer<vtkDataObject> handleObject = deform::ShareControl(parallel,
    inputVector[1]->GetNumberOfInformationObjects() > 0 ? vtkDataObject::GetData(inputVector[1], 0)
                                                        : nullptr);
  auto* handles = vtkPolyData::SafeDownCast(handleObject);
  this->UpdateProgress(0.0);

  // The whole input (every block of every rank's piece) in canonical form, so that the
  // weights do not depend on the partition or the numbering; and where each point is in it.
  // Non-finite points would be merged or dropped by the canonical form: refuse them first
  // (on every rank, when one has some).
  long long nonFinite = 0;
  for (vtkPointSet* leaf : leaves)
  {
    for (vtkIdType i = 0; i < leaf->GetNumberOfPoints() && !nonFinite; ++i)
    {
      double x[3];
      leaf->GetPoint(i, x);
      nonFinite = std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]) ? 0 : 1;
    }
  }
  if (deform::MaximumOverRanks(parallel, nonFinite))
  {
    vtkErrorMacro(<< "The input has non-finite (NaN or infinite) point coordinates; fix its "
                  << "points.");
    output->Initialize();
    return 1;
  }
  std::vector<Eigen::Index> rows;
  vtkSmartPointer<vtkPointSet> whole =
    WholeInput(parallel, leaves, this->RegionArrayName, this->RegionAssociation == CELLS, rows);

  // Rank 0 solves (alone in a serial run); every rank gets the weights of the whole.
  vtkNew<vtkPolyData> solved;
  std::string error;
  const bool solves = !parallel || parallel->GetLocalProcessId() == 0;
  if (solves)
  {
    error = !handles
      ? std::string("Connect the handles (port 1): a polydata of vertices, lines or polygons.")
      : this->ComputeWeights(whole, handles, solved->GetFieldData());
  }
  if (parallel)
  {
    error = deform::AgreeOnMessage(parallel, error);
    if (error.empty())
    {
      parallel->Broadcast(solved, 0);
    }
  }
  vtkDataArray* all = solved->GetFieldData()->GetArray("SkinningWeights");
  if (error.empty() && (!all || all->GetNumberOfTuples() != whole->GetNumberOfPoints()))
  {
    error = "The solved weights were lost on their way to this rank.";
  }
  if (!error.empty())
  {
    if (error != "aborted" && solves)
    {
      vtkErrorMacro(<< error);
    }
    output->Initialize();
    return 1;
  }

  // The weights of each block's points, and the diagnostics in its field data.
  std::size_t row = 0;
  for (std::size_t b = 0; b < leaves.size(); ++b)
  {
    vtkPointSet* leaf = leaves[b];
    vtkPointSet* out = outputs[b];
    const vtkIdType numPoints = leaf->GetNumberOfPoints();
    vtkNew<vtkDoubleArray> array;
    array->SetName("SkinningWeights");
    array->SetNumberOfComponents(all->GetNumberOfComponents());
    for (int j = 0; j < all->GetNumberOfComponents(); ++j)
    {
      array->SetComponentName(j, all->GetComponentName(j));
    }
    array->SetNumberOfTuples(numPoints);
    for (vtkIdType i = 0; i < numPoints; ++i)
    {
      array->SetTuple(i, all->GetTuple(rows[row++]));
    }
    out->ShallowCopy(leaf);
    out->GetPointData()->AddArray(array);
    vtkNew<vtkFieldData> field;
    field->ShallowCopy(leaf->GetFieldData());
    for (int a = 0; a < solved->GetFieldData()->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* diagnostic = solved->GetFieldData()->GetAbstractArray(a);
      if (diagnostic != all)
      {
        field->AddArray(diagnostic);
      }
    }
    out->SetFieldData(field);
  }
  this->UpdateProgress(1.0);
  return 1;
}

std::string vtkSkinningWeights::ComputeWeights(
  vtkPointSet* input, vtkPolyData* handles, vtkFieldData* result)
{
  auto fail = [](const std::string& message) { return message; };
  const vtkIdType numPoints = input->GetNumberOfPoints();
  if (numPoints == 0)
  {
    return fail("The input has no points.");
  }
  if (!handles)
  {
    return fail("Connect the handles (port 1): a polydata of vertices, lines or polygons.");
  }
  this->UpdateProgress(0.0);

  std::string error = CheckFiniteSettings(this->EdgeLength, this->RadiusEdgeRatio, this->Tolerance);
  if (!error.empty())
  {
    return fail(error);
  }

  // 0. Finite, and in a scale-free frame (the input's bounding box centred, diagonal 1):
  //    the weights are invariant under that similarity, and TetGen's and the solver's
  //    tolerances then hold whatever the units (TetGen asserts near 1e100).
  WeightsContext ctx;
  ctx.NumPoints = numPoints;
  error = ToScaleFreeFrame(input, handles, ctx);
  if (!error.empty())
  {
    return fail(error);
  }

  // 1. Regions from the input's id array, then all handles in the shared order.
  error = ParseHandles(ctx, this->RegionArrayName, this->RegionAssociation == CELLS);
  if (!error.empty())
  {
    return fail(error);
  }

  // 2. The handles' samples.
  error = PrepareSamples(ctx, this->EdgeLength);
  if (!error.empty())
  {
    return fail(error);
  }

  // 3. The domain: the input's 3D cells, the inside of a closed surface, or an enclosing
  //    hull.
  error = BuildDomain(ctx, this, this->Domain, this->EdgeLength, this->RadiusEdgeRatio);
  if (!error.empty())
  {
    return fail(error); // or "aborted"
  }
  this->UpdateProgress(0.2);
  if (this->CheckAbort())
  {
    return "aborted";
  }

  // 4. Handles outside the domain.
  error = CheckSamplesInDomain(ctx);
  if (!error.empty())
  {
    return fail(error);
  }

  // 5. The constraints: node -> mean of the prescribed rows that land on it.
  std::vector<int> constrained;
  Eigen::MatrixXd values;
  error = BuildConstraints(ctx, this->RegionAssociation == CELLS, constrained, values);
  if (!error.empty())
  {
    return fail(error);
  }

  // 6. The solve: one sparse solve per handle and active-set iteration, each about
  //    nodes^1.5 (measured on 2 cores: 200 handles x 2,500 nodes, 21 s; 10 handles x
  //    29,000 nodes, 51 s). Refused when it would take more than about 20 minutes.
  error = CheckSolveWork(ctx, this->EdgeLength);
  if (!error.empty())
  {
    return fail(error);
  }
  deform::SkinningWeightOptions solveOptions;
  solveOptions.Method = static_cast<deform::SkinningWeightMethod>(this->Method);
  solveOptions.Tolerance = this->Tolerance;
  solveOptions.MaximumIterations = this->MaximumIterations;
  // VTK's thread settings (vtkSMPTools::Initialize, VTK_SMP_MAX_THREADS), not every core.
  solveOptions.Threads = vtkSMPTools::GetEstimatedNumberOfThreads();
  solveOptions.Progress = [this](double f)
  {
    this->UpdateProgress(0.2 + 0.7 * f);
    return !this->CheckAbort();
  };
  Eigen::MatrixXd nodeWeights;
  deform::SkinningWeightReport report;
  const std::string solveError = deform::SolveSkinningWeights(
    ctx.Nodes, ctx.Tets, constrained, values, solveOptions, nodeWeights, report);
  if (solveError == "aborted")
  {
    return "aborted";
  }
  if (!solveError.empty())
  {
    return fail("The weights could not be solved on " + ctx.DomainName + ": " + solveError + ".");
  }
  if (!report.AllConverged())
  {
    const std::string warning = ConvergenceWarning(ctx, report, this->MaximumIterations);
    vtkWarningMacro(<< warning);
  }

  // 7. Back to the input's points, optionally the k largest.
  Eigen::MatrixXd weights;
  const vtkIdType unmapped = WeightsAtPoints(ctx, nodeWeights, weights);
  if (unmapped > 0)
  {
    vtkWarningMacro(<< unmapped << " input points lie outside " << ctx.DomainName
                    << " (points no cell uses); their weights are 0.");
  }
  const double truncation = deform::KeepLargestWeights(weights, this->MaximumInfluences);
  AddWeightArrays(ctx, weights, report, truncation, result);
  return std::string();
}

void vtkSkinningWeights::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n";
  os << indent << "RegionArrayName: " << this->RegionArrayName << "\n";
  os << indent << "RegionAssociation: " << this->RegionAssociation << "\n";
  os << indent << "EdgeLength: " << this->EdgeLength << "\n";
  os << indent << "RadiusEdgeRatio: " << this->RadiusEdgeRatio << "\n";
  os << indent << "Domain: " << this->Domain << "\n";
  os << indent << "MaximumInfluences: " << this->MaximumInfluences << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumIterations: " << this->MaximumIterations << "\n";
}
