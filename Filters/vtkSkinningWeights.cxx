// Skinning weights as point data (see the header).
#include "vtkSkinningWeights.h"

#include "DeformArrayNames.h"

#include "CageGeometry.h"
#include "DeformEigenAdapters.h"
#include "DeformParallel.h"
#include "DeformThreads.h"
#include "DeformSkinningHandles.h"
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
#include "vtkSMPTools.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkMultiProcessController.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStaticCellLocator.h"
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
    const double longest = std::max({ (p[1] - p[0]).norm(), (p[2] - p[1]).norm(),
      (p[0] - p[2]).norm() });
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    for (int a = 1; a < n; ++a)
    {
      for (int b = 1; a + b < n; ++b)
      {
        const double la = static_cast<double>(a) / n, lb = static_cast<double>(b) / n;
        const double lc = 1.0 - la - lb;
        samples.push_back({ la * p[0] + lb * p[1] + lc * p[2],
          { { h[0], la }, { h[1], lb }, { h[2], lc } } });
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
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<int, 3>> triangles;
  std::vector<double> pointRegions, tetRegions, triangleRegions;
  long long missing = 0; // a non-empty block without the region array
  for (vtkPointSet* leaf : leaves)
  {
    const int offset = static_cast<int>(points.size());
    const vtkIdType n = leaf->GetNumberOfPoints();
    for (vtkIdType i = 0; i < n; ++i)
    {
      double x[3];
      leaf->GetPoint(i, x);
      points.emplace_back(x[0], x[1], x[2]);
    }
    std::vector<vtkIdType> tetSources;
    std::vector<vtkIdType> triangleSources;
    const Eigen::MatrixX4i leafTets = VolumeTetrahedra(leaf, &tetSources);
    const Eigen::MatrixX3i leafTriangles = TrianglesOf(leaf, triangleSources);
    for (Eigen::Index t = 0; t < leafTets.rows(); ++t)
    {
      tets.push_back({ offset + leafTets(t, 0), offset + leafTets(t, 1), offset + leafTets(t, 2),
        offset + leafTets(t, 3) });
    }
    for (Eigen::Index t = 0; t < leafTriangles.rows(); ++t)
    {
      triangles.push_back(
        { offset + leafTriangles(t, 0), offset + leafTriangles(t, 1), offset + leafTriangles(t, 2) });
    }
    if (regionName.empty())
    {
      continue;
    }
    vtkDataArray* region = cellRegions ? leaf->GetCellData()->GetArray(regionName.c_str())
                                       : leaf->GetPointData()->GetArray(regionName.c_str());
    if (!region)
    {
      missing = n > 0 ? 1 : missing;
      continue;
    }
    if (cellRegions)
    {
      for (vtkIdType c : tetSources)
      {
        tetRegions.push_back(region->GetComponent(c, 0));
      }
      for (vtkIdType c : triangleSources)
      {
        triangleRegions.push_back(region->GetComponent(c, 0));
      }
    }
    else
    {
      for (vtkIdType i = 0; i < n; ++i)
      {
        pointRegions.push_back(region->GetComponent(i, 0));
      }
    }
  }

  // One kind of cell for all ranks: tetrahedra if any rank has some.
  const long long k = deform::MaximumOverRanks(
    parallel, !tets.empty() ? 4 : (!triangles.empty() ? 3 : 0));
  Eigen::MatrixX3d localPoints(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    localPoints.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  }
  Eigen::MatrixXi cells(0, k);
  const std::vector<double>* cellRegionValues = nullptr;
  if (k == 4)
  {
    cells.resize(static_cast<Eigen::Index>(tets.size()), 4);
    for (std::size_t t = 0; t < tets.size(); ++t)
    {
      cells.row(static_cast<Eigen::Index>(t)) << tets[t][0], tets[t][1], tets[t][2], tets[t][3];
    }
    cellRegionValues = &tetRegions;
  }
  else if (k == 3)
  {
    cells.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    for (std::size_t t = 0; t < triangles.size(); ++t)
    {
      cells.row(static_cast<Eigen::Index>(t)) << triangles[t][0], triangles[t][1], triangles[t][2];
    }
    cellRegionValues = &triangleRegions;
  }
  const deform::CanonicalMesh mesh = deform::GatherCanonicalMesh(parallel, localPoints, cells, &rows);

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
      const vtkIdType ids[4] = { mesh.Cells(c, 0), mesh.Cells(c, 1), mesh.Cells(c, 2), mesh.Cells(c, 3) };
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

  // The region ids, gathered in the order of the points (or cells), then put in place.
  if (!regionName.empty())
  {
    missing = deform::MaximumOverRanks(parallel, missing);
    static const std::vector<double> none;
    const std::vector<double>& local =
      cellRegions ? (cellRegionValues ? *cellRegionValues : none) : pointRegions;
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

  if (!std::isfinite(this->EdgeLength) || !std::isfinite(this->RadiusEdgeRatio) ||
    !std::isfinite(this->Tolerance))
  {
    std::ostringstream msg;
    msg << "Edge Length (" << this->EdgeLength << "), Radius Edge Ratio ("
        << this->RadiusEdgeRatio << ") and Tolerance (" << this->Tolerance
        << ") must be finite numbers.";
    return fail(msg.str());
  }

  // 0. Finite, and in a scale-free frame (the input's bounding box centred, diagonal 1):
  //    the weights are invariant under that similarity, and TetGen's and the solver's
  //    tolerances then hold whatever the units (TetGen asserts near 1e100).
  const Eigen::MatrixX3d world = deform::PointsToEigen(input);
  const Eigen::MatrixX3d handleWorld = deform::PointsToEigen(handles);
  if (!world.allFinite())
  {
    return fail("The input has non-finite (NaN or infinite) point coordinates; fix its points.");
  }
  if (!handleWorld.allFinite())
  {
    return fail("The handles (port 1) have non-finite (NaN or infinite) point coordinates; "
                "fix their points.");
  }
  const Eigen::RowVector3d extent = world.colwise().maxCoeff() - world.colwise().minCoeff();
  if (!(std::hypot(extent[0], extent[1], extent[2]) > 0))
  {
    return fail("The input's points all coincide.");
  }
  if (!std::isfinite(std::hypot(extent[0], extent[1], extent[2])))
  {
    return fail("The input spans more than the largest double (its coordinates differ by "
                "more than 1.8e308); rescale it.");
  }
  Eigen::RowVector3d centre;
  double scale = 1.0;
  const Eigen::MatrixX3d local = deform::NormalizedVertices(world, centre, scale);
  const Eigen::MatrixX3d handleLocal = (handleWorld.rowwise() - centre) / scale;
  if (handleLocal.rows() > 0 && (!handleLocal.allFinite() || handleLocal.cwiseAbs().maxCoeff() > 1e6))
  {
    return fail("The handles (port 1) are more than a million times the input's size away "
                "from it; place them in (or near) the shape.");
  }
  const vtkSmartPointer<vtkPointSet> frameInput = deform::WithPoints(input, local);
  const vtkSmartPointer<vtkPointSet> frameHandleSet = deform::WithPoints(handles, handleLocal);
  input = frameInput;
  handles = vtkPolyData::SafeDownCast(frameHandleSet);

  // 1. Regions from the input's id array, then all handles in the shared order.
  std::vector<int> regionIds;
  vtkDataArray* regionArray = nullptr;
  if (!this->RegionArrayName.empty())
  {
    regionArray = this->RegionAssociation == CELLS
      ? input->GetCellData()->GetArray(this->RegionArrayName.c_str())
      : input->GetPointData()->GetArray(this->RegionArrayName.c_str());
    if (!regionArray)
    {
      return fail("The input has no " +
        std::string(this->RegionAssociation == CELLS ? "cell" : "point") + " array \"" +
        this->RegionArrayName + "\" (RegionArrayName).");
    }
    std::set<int> ids;
    for (vtkIdType i = 0; i < regionArray->GetNumberOfTuples(); ++i)
    {
      const double value = regionArray->GetComponent(i, 0);
      if (!std::isfinite(value) || std::abs(value) > 1e9)
      {
        std::ostringstream msg;
        msg << "The region array \"" << this->RegionArrayName << "\" has the value " << value
            << " at " << (this->RegionAssociation == CELLS ? "cell " : "point ") << i
            << "; region ids are whole numbers (negative: no region).";
        return fail(msg.str());
      }
      const int r = static_cast<int>(std::lround(value));
      if (r >= 0)
      {
        ids.insert(r);
      }
    }
    regionIds.assign(ids.begin(), ids.end());
  }
  deform::SkinningHandles parsed;
  const std::string handleError = deform::ExtractSkinningHandles(handles, &regionIds, parsed);
  if (!handleError.empty())
  {
    return fail("Bad handles: " + handleError);
  }
  const int m = static_cast<int>(parsed.Handles.size());
  {
    // Point handles at one position would share the weight 1 that each must have there.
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
    std::sort(at.begin(), at.end(),
      [](const auto& p, const auto& q) { return p.first[0] < q.first[0]; });
    for (std::size_t p = 0; p < at.size(); ++p)
    {
      for (std::size_t q = p + 1; q < at.size() && at[q].first[0] - at[p].first[0] <= 1e-9; ++q)
      {
        if ((at[q].first - at[p].first).norm() <= 1e-9)
        {
          const int a = std::min(at[p].second, at[q].second);
          const int b = std::max(at[p].second, at[q].second);
          return fail("Handles " + std::to_string(a) + " ('" + parsed.Handles[a].Name +
            "') and " + std::to_string(b) + " ('" + parsed.Handles[b].Name +
            "') are at the same position; each must have weight 1 there, which they cannot "
            "both have. Remove one, or move it.");
        }
      }
    }
  }
  std::map<int, int> regionHandle; // region id -> handle index
  for (int j = 0; j < m; ++j)
  {
    if (parsed.Handles[j].Kind == deform::SkinningHandleKind::Region)
    {
      regionHandle[parsed.Handles[j].Region] = j;
    }
  }

  if (m > numPoints)
  {
    std::ostringstream msg;
    msg << "There are " << m << " handles but only " << numPoints << " input points; give "
        << "at most as many handles as points (each point gets one weight per handle, so "
        << "more handles cannot shape the result more), or a finer input.";
    return fail(msg.str());
  }

  // 2. The handles' samples.
  const Eigen::MatrixX3d points = deform::PointsToEigen(input);
  const double diagonal = input->GetLength();
  if (!(diagonal > 0.0))
  {
    return fail("The input's points all coincide.");
  }
  const double edge = this->EdgeLength * diagonal;
  const std::vector<Sample> samples = SampleHandles(handles, parsed, 0.5 * edge);
  Eigen::MatrixX3d samplePoints(static_cast<Eigen::Index>(samples.size()), 3);
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    samplePoints.row(static_cast<Eigen::Index>(s)) = samples[s].Position.transpose();
  }

  // 3. The domain: the input's 3D cells, the inside of a closed surface, or an enclosing
  //    hull.
  Eigen::MatrixX3d nodes;
  Eigen::MatrixX4i tets = VolumeTetrahedra(input);
  std::vector<int> pointNodes;  // input points, then samples: node or -1
  std::vector<double> outside;  // same: distance outside the domain
  std::string domainName;
  if (tets.rows() > 0)
  {
    domainName = "the input's 3D cells";
    nodes = points;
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
      const vtkIdType c = locator->FindCell(x, 1e-9 * diagonal, cell, pcoords, w);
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
  else
  {
#ifdef DEFORM_HAS_TETGEN
    deform::TetrahedralDomainOptions options;
    options.EdgeLength = this->EdgeLength;
    options.RadiusEdgeRatio = this->RadiusEdgeRatio;
    int checks = 0;
    options.KeepGoing = [this, &checks]()
    {
      // TetGen's refinement has no known length: creep towards 0.15 (a repeated value
      // raises no progress event, and the GUI looks at its abort button on those).
      ++checks;
      this->UpdateProgress(0.15 * checks / (checks + 20.0));
      return !this->CheckAbort();
    };
    deform::TetrahedralDomain domain;
    std::string error;
    vtkPolyData* surface = vtkPolyData::SafeDownCast(input);
    const Eigen::MatrixX3i triangles =
      surface ? SurfaceTriangles(surface) : Eigen::MatrixX3i(0, 3);
    if (triangles.rows() > 0 && deform::IsClosedManifold(triangles))
    {
      domainName = "the inside of the closed input surface";
      error = deform::TetrahedralizeClosedSurface(points, triangles, samplePoints, options, domain);
    }
    else if (this->Domain == ENVELOPE)
    {
      domainName = "the input's alpha-wrap envelope";
#ifdef DEFORM_HAS_CGAL
      // A closed envelope that follows the shape (the Cage Builder's), meshed with the
      // input's points and the handle samples as nodes.
      deform::CageBuilderOptions envelope;
      envelope.TargetNumberOfVertices = 2000;
      envelope.Alpha = 0.02;
      Eigen::MatrixX3d V;
      Eigen::MatrixX3i F;
      error = deform::BuildEnclosingDomain(points, triangles, envelope, V, F);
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
#else
      error = "Domain Envelope needs a Deform built with CGAL (DEFORM_USE_CGAL=ON); use "
              "Convex Hull or Bounding Box";
#endif
    }
    else if (this->Domain == BOUNDING_BOX)
    {
      domainName = "the input's padded bounding box";
      // The box's corners join the points; the hull is then the box.
      double b[6];
      input->GetBounds(b);
      const double pad = 0.05 * diagonal;
      Eigen::MatrixX3d withBox(numPoints + 8, 3);
      withBox.topRows(numPoints) = points;
      for (int c = 0; c < 8; ++c)
      {
        withBox.row(numPoints + c) << (c & 1 ? b[1] + pad : b[0] - pad),
          (c & 2 ? b[3] + pad : b[2] - pad), (c & 4 ? b[5] + pad : b[4] - pad);
      }
      // Relative to the box's diagonal, the edge keeps its length.
      options.EdgeLength = edge / (withBox.colwise().maxCoeff() - withBox.colwise().minCoeff()).norm();
      error = deform::TetrahedralizeConvexHull(withBox, samplePoints, options, domain);
      if (error.empty())
      {
        // Drop the corners from the point-to-node map.
        domain.PointNodes.erase(domain.PointNodes.begin() + numPoints,
          domain.PointNodes.begin() + numPoints + 8);
        domain.OutsideDistance.erase(domain.OutsideDistance.begin() + numPoints,
          domain.OutsideDistance.begin() + numPoints + 8);
      }
    }
    else
    {
      domainName = "the convex hull of the input's points";
      error = deform::TetrahedralizeConvexHull(points, samplePoints, options, domain);
    }
    if (error == "aborted")
    {
      return "aborted";
    }
    if (!error.empty())
    {
      return fail("Cannot build the domain (" + domainName + "): " + error + ".");
    }
    nodes = std::move(domain.Nodes);
    tets = std::move(domain.Tets);
    pointNodes = std::move(domain.PointNodes);
    outside = std::move(domain.OutsideDistance);
#else
    return fail("This build has no TetGen (DEFORM_USE_TETGEN=OFF): the input must have 3D "
                "cells (tetrahedra or other volume cells) to serve as the domain.");
#endif
  }
  this->UpdateProgress(0.2);
  if (this->CheckAbort())
  {
    return "aborted";
  }

  // 4. Handles outside the domain.
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    if (pointNodes[numPoints + s] < 0)
    {
      std::ostringstream msg;
      const int j = samples[s].Values.front().first;
      msg << "Handle " << j << " (" << parsed.Handles[j].Name << ") is outside the domain ("
          << domainName << "): its " << (samples[s].Values.size() > 1 ? "sample" : "point")
          << " at (" << (samples[s].Position.transpose() * scale + centre) << ") is "
          << outside[numPoints + s] * scale << " away from it ("
          << outside[numPoints + s] / diagonal
          << " of the input's diagonal). Move it inside.";
      return fail(msg.str());
    }
  }

  // 5. The constraints: node -> mean of the prescribed rows that land on it.
  std::map<int, std::pair<Eigen::VectorXd, int>> prescribed;
  auto prescribe = [&](int node, const std::vector<std::pair<int, double>>& values)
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
  };
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    prescribe(pointNodes[numPoints + s], samples[s].Values);
  }
  if (regionArray)
  {
    // Point regions: the point's own id; cell regions: every point of the cell.
    std::vector<std::set<int>> pointRegions(numPoints);
    if (this->RegionAssociation == CELLS)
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
      if (pointRegions[i].empty() || pointNodes[i] < 0)
      {
        continue;
      }
      std::vector<std::pair<int, double>> values;
      for (int r : pointRegions[i])
      {
        values.emplace_back(regionHandle.at(r), 1.0 / pointRegions[i].size());
      }
      prescribe(pointNodes[i], values);
    }
  }
  std::vector<int> constrained;
  Eigen::MatrixXd values(static_cast<Eigen::Index>(prescribed.size()), m);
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
      return fail("Handle " + std::to_string(j) + " (" + parsed.Handles[j].Name +
        ") constrains no node of the domain" +
        (parsed.Handles[j].Kind == deform::SkinningHandleKind::Region
            ? std::string(": no input point has that region id.")
            : std::string(": refine the mesh (EdgeLength) or move it.")));
    }
  }

  // 6. The solve: one sparse solve per handle and active-set iteration, each about
  //    nodes^1.5 (measured on 2 cores: 200 handles x 2,500 nodes, 21 s; 10 handles x
  //    29,000 nodes, 51 s). Refused when it would take more than about 20 minutes.
  {
    const double work = double(m) * std::pow(double(nodes.rows()), 1.5);
    if (work > MaximumSolveWork)
    {
      std::ostringstream msg;
      msg.precision(2);
      msg << "The solve for " << m << " handles on a domain of " << nodes.rows()
          << " nodes would take about " << work * SecondsPerWork / 60.0
          << " minutes; use fewer handles, or a larger Edge Length (now " << this->EdgeLength
          << ") for a coarser domain.";
      return fail(msg.str());
    }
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
    nodes, tets, constrained, values, solveOptions, nodeWeights, report);
  if (solveError == "aborted")
  {
    return "aborted";
  }
  if (!solveError.empty())
  {
    return fail("The weights could not be solved on " + domainName + ": " + solveError + ".");
  }
  if (!report.AllConverged())
  {
    std::ostringstream msg;
    msg << "The bounded biharmonic QP did not converge within " << this->MaximumIterations
        << " active-set iterations for:";
    for (int j = 0; j < m; ++j)
    {
      if (!report.Converged[j])
      {
        msg << " " << parsed.Handles[j].Name << " (residual " << report.Residual[j] << ", "
            << report.ViolatedBounds[j] << " violated bounds)";
      }
    }
    msg << ". Raise MaximumIterations or Tolerance; the weights were clamped and normalised.";
    vtkWarningMacro(<< msg.str());
  }

  // 7. Back to the input's points, optionally the k largest.
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(numPoints, m);
  vtkIdType unmapped = 0; // input points outside the domain (not used by its surface)
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    if (pointNodes[i] >= 0)
    {
      weights.row(i) = nodeWeights.row(pointNodes[i]);
    }
    else
    {
      ++unmapped;
    }
  }
  if (unmapped > 0)
  {
    vtkWarningMacro(<< unmapped << " input points lie outside " << domainName
                    << " (points no cell uses); their weights are 0.");
  }
  const double truncation = deform::KeepLargestWeights(weights, this->MaximumInfluences);

  vtkNew<vtkDoubleArray> array;
  array->SetName("SkinningWeights");
  array->SetNumberOfComponents(m);
  array->SetNumberOfTuples(numPoints);
  for (int j = 0; j < m; ++j)
  {
    array->SetComponentName(j, parsed.Handles[j].Name.c_str());
  }
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      array->SetTypedComponent(i, j, weights(i, j));
    }
  }
  result->AddArray(array);
  result->AddArray(FieldArray("SkinningWeightsTetrahedra", { static_cast<double>(tets.rows()) }));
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
