#include "DeformCellQuality.h"

#include "CellMeasures.h"

#include "vtkCell3D.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace deform
{
namespace
{
// The faces of a linear 3D cell type: sizes, then the corners of each face in turn.
struct FaceTable
{
  std::vector<std::size_t> Sizes;
  std::vector<long long> Corners;
};

FaceTable TableOf(int type)
{
  FaceTable t;
  vtkNew<vtkGenericCell> prototype;
  prototype->SetCellType(type);
  auto* cell = vtkCell3D::SafeDownCast(prototype->GetRepresentativeCell());
  if (!cell)
  {
    return t;
  }
  for (int f = 0; f < cell->GetNumberOfFaces(); ++f)
  {
    const vtkIdType* pts = nullptr;
    const vtkIdType n = cell->GetFacePoints(f, pts);
    t.Sizes.push_back(static_cast<std::size_t>(n));
    t.Corners.insert(t.Corners.end(), pts, pts + n);
  }
  return t;
}

enum class Shape
{
  None,  // no measure (vertices, empty cells, unknown types)
  Solid, // a linear 3D cell (its first Corners points, faces of Linear)
  Polyhedron,
  Polygon, // the first Corners points in cyclic order
  Pixel,
  Strip,
  Curve // a polyline through the first Corners points (0: all)
};

struct Kind
{
  Shape S = Shape::None;
  int Linear = 0;  // the linear 3D type whose faces are used
  int Corners = 0; // 0: all the cell's points (-2: the first half)
};

Kind KindOf(int type)
{
  switch (type)
  {
    case VTK_TETRA:
    case VTK_QUADRATIC_TETRA:
    case VTK_LAGRANGE_TETRAHEDRON:
    case VTK_BEZIER_TETRAHEDRON:
      return { Shape::Solid, VTK_TETRA, 4 };
    case VTK_HEXAHEDRON:
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_TRIQUADRATIC_HEXAHEDRON:
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
    case VTK_BEZIER_HEXAHEDRON:
      return { Shape::Solid, VTK_HEXAHEDRON, 8 };
    case VTK_WEDGE:
    case VTK_QUADRATIC_WEDGE:
    case VTK_QUADRATIC_LINEAR_WEDGE:
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE:
    case VTK_LAGRANGE_WEDGE:
    case VTK_BEZIER_WEDGE:
      return { Shape::Solid, VTK_WEDGE, 6 };
    case VTK_PYRAMID:
    case VTK_QUADRATIC_PYRAMID:
    case VTK_TRIQUADRATIC_PYRAMID:
    case VTK_LAGRANGE_PYRAMID:
    case VTK_BEZIER_PYRAMID:
      return { Shape::Solid, VTK_PYRAMID, 5 };
    case VTK_VOXEL: // (measured as the hexahedron of its points, reordered below)
      return { Shape::Solid, VTK_HEXAHEDRON, 8 };
    case VTK_PENTAGONAL_PRISM:
      return { Shape::Solid, VTK_PENTAGONAL_PRISM, 10 };
    case VTK_HEXAGONAL_PRISM:
      return { Shape::Solid, VTK_HEXAGONAL_PRISM, 12 };
    case VTK_POLYHEDRON:
      return { Shape::Polyhedron, 0, 0 };
    case VTK_TRIANGLE:
    case VTK_QUADRATIC_TRIANGLE:
    case VTK_BIQUADRATIC_TRIANGLE:
    case VTK_LAGRANGE_TRIANGLE:
    case VTK_BEZIER_TRIANGLE:
      return { Shape::Polygon, 0, 3 };
    case VTK_QUAD:
    case VTK_QUADRATIC_QUAD:
    case VTK_BIQUADRATIC_QUAD:
    case VTK_QUADRATIC_LINEAR_QUAD:
    case VTK_LAGRANGE_QUADRILATERAL:
    case VTK_BEZIER_QUADRILATERAL:
      return { Shape::Polygon, 0, 4 };
    case VTK_POLYGON:
      return { Shape::Polygon, 0, 0 };
    case VTK_QUADRATIC_POLYGON:
      return { Shape::Polygon, 0, -2 };
    case VTK_PIXEL:
      return { Shape::Pixel, 0, 4 };
    case VTK_TRIANGLE_STRIP:
      return { Shape::Strip, 0, 0 };
    case VTK_LINE:
    case VTK_QUADRATIC_EDGE:
    case VTK_CUBIC_LINE:
    case VTK_LAGRANGE_CURVE:
    case VTK_BEZIER_CURVE:
      return { Shape::Curve, 0, 2 };
    case VTK_POLY_LINE:
      return { Shape::Curve, 0, 0 };
    default:
      return {};
  }
}

using FaceTables = std::array<FaceTable, VTK_NUMBER_OF_CELL_TYPES>;

// The face tables of the linear 3D types present (made before the threads start).
FaceTables LinearFaceTables()
{
  FaceTables tables;
  for (int type : { VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID, VTK_PENTAGONAL_PRISM,
         VTK_HEXAGONAL_PRISM })
  {
    tables[type] = TableOf(type);
  }
  return tables;
}

// Per-thread scratch of the measures, reused from cell to cell: the cell's rest (R) and
// moved (D) point coordinates, its corners, and a polyhedron's faces.
struct CellScratch
{
  std::vector<double> R, D;
  std::vector<long long> Corners, FaceCorners;
  std::vector<std::size_t> FaceSizes;
};

// The rest and moved coordinates of the cell's npts points into s.R and s.D, and its first
// `used` corners (0, 1, ...) into s.Corners.
void GatherCellPoints(int type, vtkIdType npts, const vtkIdType* pts, vtkIdType used,
  vtkPoints* restPoints, vtkPoints* movedPoints, CellScratch& s)
{
  std::vector<double>& r = s.R;
  std::vector<double>& d = s.D;
  std::vector<long long>& corners = s.Corners;
  r.resize(3 * static_cast<std::size_t>(npts));
  d.resize(3 * static_cast<std::size_t>(npts));
  // A voxel's points in the hexahedron's order (its faces are pixels, not cyclic).
  static const vtkIdType voxelAsHexahedron[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
  const bool voxel = type == VTK_VOXEL && npts == 8;
  for (vtkIdType i = 0; i < npts; ++i)
  {
    const vtkIdType id = pts[voxel ? voxelAsHexahedron[i] : i];
    restPoints->GetPoint(id, r.data() + 3 * i);
    movedPoints->GetPoint(id, d.data() + 3 * i);
  }
  corners.resize(static_cast<std::size_t>(used));
  for (vtkIdType i = 0; i < used; ++i)
  {
    corners[i] = i;
  }
}

// The measure of polyhedron cell c from its face stream into m; false where it has none
// (not an unstructured grid, no faces) or a face uses a point not in the cell.
bool MeasurePolyhedron(vtkUnstructuredGrid* grid, vtkIdType c, vtkIdType npts, const vtkIdType* pts,
  CellScratch& s, CellMeasure& m)
{
  const std::vector<double>& r = s.R;
  const std::vector<double>& d = s.D;
  std::vector<long long>& faceCorners = s.FaceCorners;
  std::vector<std::size_t>& faceSizes = s.FaceSizes;
  vtkIdType nfaces = 0;
  const vtkIdType* stream = nullptr;
  if (grid)
  {
    grid->GetFaceStream(c, nfaces, stream);
  }
  bool measured = grid && stream && nfaces > 0;
  faceSizes.clear();
  faceCorners.clear();
  for (vtkIdType f = 0; measured && f < nfaces; ++f)
  {
    const vtkIdType n = *stream++;
    faceSizes.push_back(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i, ++stream)
    {
      const vtkIdType* at = std::find(pts, pts + npts, *stream);
      measured = measured && at != pts + npts;
      faceCorners.push_back(static_cast<long long>(at - pts));
    }
  }
  if (measured)
  {
    m = PolyhedronMeasure(r.data(), d.data(), static_cast<std::size_t>(npts), faceSizes.size(),
      faceSizes.data(), faceCorners.data());
  }
  return measured;
}

// The measure of cell c (of the given kind, its points gathered in s) into m; false where the
// cell has none.
bool MeasureCell(const Kind& kind, const FaceTables& tables, vtkUnstructuredGrid* grid, vtkIdType c,
  vtkIdType npts, const vtkIdType* pts, vtkIdType used, CellScratch& s, CellMeasure& m)
{
  const std::vector<double>& r = s.R;
  const std::vector<double>& d = s.D;
  std::vector<long long>& corners = s.Corners;
  bool measured = true;
  switch (kind.S)
  {
    case Shape::Solid:
    {
      const FaceTable& t = tables[kind.Linear];
      measured = npts >= kind.Corners;
      if (measured)
      {
        m = PolyhedronMeasure(r.data(), d.data(), static_cast<std::size_t>(kind.Corners),
          t.Sizes.size(), t.Sizes.data(), t.Corners.data());
      }
      break;
    }
    case Shape::Polyhedron:
      measured = MeasurePolyhedron(grid, c, npts, pts, s, m);
      break;
    case Shape::Pixel:
      if (npts == 4)
      {
        const long long cyclic[4] = { 0, 1, 3, 2 };
        m = PolygonMeasure(r.data(), d.data(), 4, cyclic);
      }
      measured = npts == 4;
      break;
    case Shape::Polygon:
      measured = used >= 3;
      if (measured)
      {
        m = PolygonMeasure(r.data(), d.data(), static_cast<std::size_t>(used), corners.data());
      }
      break;
    case Shape::Strip:
      measured = npts >= 3;
      if (measured)
      {
        corners.resize(static_cast<std::size_t>(npts));
        for (vtkIdType i = 0; i < npts; ++i)
        {
          corners[i] = i;
        }
        m =
          TriangleStripMeasure(r.data(), d.data(), static_cast<std::size_t>(npts), corners.data());
      }
      break;
    case Shape::Curve:
      measured = used >= 2;
      m = PolylineMeasure(r.data(), d.data(), static_cast<std::size_t>(used), corners.data());
      break;
    case Shape::None:
    default:
      measured = false;
      break;
  }
  return measured;
}

} // namespace

CellQuality MeasureCellQuality(vtkPointSet* rest, vtkPointSet* deformed, bool arrays)
{
  CellQuality q;
  const vtkIdType nc = rest->GetNumberOfCells();
  if (arrays)
  {
    q.Ratio = vtkSmartPointer<vtkDoubleArray>::New();
    q.Ratio->SetName("CellVolumeRatio");
    q.Ratio->SetNumberOfTuples(nc);
    q.Folded = vtkSmartPointer<vtkUnsignedCharArray>::New();
    q.Folded->SetName("CellInverted");
    q.Folded->SetNumberOfTuples(nc);
  }
  if (nc == 0)
  {
    return q;
  }
  // The face tables of the linear 3D types present, made here (not in the threads).
  const FaceTables tables = LinearFaceTables();
  // The first call builds the cells' links (vtkPolyData): after it the calls are
  // thread-safe.
  {
    vtkNew<vtkIdList> ids;
    rest->GetCellType(0);
    rest->GetCellPoints(0, ids);
  }
  auto* grid = vtkUnstructuredGrid::SafeDownCast(rest);
  vtkPoints* restPoints = rest->GetPoints();
  vtkPoints* movedPoints = deformed->GetPoints();

  struct Local
  {
    vtkIdType Inverted = 0;
    vtkIdType Measured = 0;
    double MinimumRatio = std::numeric_limits<double>::infinity();
  };
  vtkSMPThreadLocal<Local> locals;
  vtkSMPThreadLocalObject<vtkIdList> lists;
  vtkSMPTools::For(0, nc, 1024,
    [&](vtkIdType begin, vtkIdType end)
    {
      Local& local = locals.Local();
      vtkIdList* list = lists.Local();
      CellScratch scratch;
      for (vtkIdType c = begin; c < end; ++c)
      {
        const int type = rest->GetCellType(c);
        const Kind kind = KindOf(type);
        vtkIdType npts = 0;
        const vtkIdType* pts = nullptr;
        rest->GetCellPoints(c, npts, pts, list);
        vtkIdType used = kind.Corners > 0 ? std::min<vtkIdType>(kind.Corners, npts)
          : kind.Corners == -2            ? npts / 2
                                          : npts;
        GatherCellPoints(type, npts, pts, used, restPoints, movedPoints, scratch);
        CellMeasure m;
        const bool measured = MeasureCell(kind, tables, grid, c, npts, pts, used, scratch, m);
        const double ratio = measured ? m.Ratio() : 1.0;
        const bool folded = measured && m.Folded;
        if (measured)
        {
          ++local.Measured;
          local.MinimumRatio = std::min(local.MinimumRatio, ratio);
          local.Inverted += folded ? 1 : 0;
        }
        if (arrays)
        {
          q.Ratio->SetValue(c, ratio);
          q.Folded->SetValue(c, folded ? 1 : 0);
        }
      }
    });
  for (const Local& local : locals)
  {
    q.Inverted += local.Inverted;
    q.Measured += local.Measured;
    q.MinimumRatio = std::min(q.MinimumRatio, local.MinimumRatio);
  }
  return q;
}
} // namespace deform
