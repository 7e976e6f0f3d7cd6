// Private helper of the skinning filters (vtkSkinningWeights, vtkSkinningDeformation): the
// handles a polydata describes, in the one order both filters use, so that component j of a
// `SkinningWeights` array always belongs to handle j. Not installed, not wrapped.
//
// A handle polydata holds any mix of:
// - vertex cells (vertices, poly-vertices): each point is a *point handle*, unless the
//   point-data array `RegionId` gives it a value >= 0: it is then a sample of *region*
//   handle RegionId (the region's transform is fitted to its samples);
// - line cells (lines, polylines): each segment is a *bone*, its two points are joints
//   (shared joints are allowed, a polyline is a chain of bones);
// - polygon cells: a *cage*; every point they use is a handle (weights linear on faces).
//   Polygons are fan-triangulated into CageTriangles.
// Handle order: point handles (cell order, then point order in the cell), bones (cell
// order, segment order), cage vertices (ascending point id), regions (ascending id).
#ifndef DeformSkinningHandles_h
#define DeformSkinningHandles_h

#include "DeformCellUtilities.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkIdList.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace deform
{
/** Name of the point-data array that marks region samples in a handle polydata. */
constexpr const char* RegionIdArrayName = "RegionId";

enum class SkinningHandleKind
{
  Point,
  Bone,
  CageVertex,
  Region
};

struct SkinningHandle
{
  SkinningHandleKind Kind = SkinningHandleKind::Point;
  /** Point and CageVertex: the point id. Bone: the joint it starts at. Region: -1. */
  vtkIdType A = -1;
  /** Bone: the joint it ends at. Otherwise -1. */
  vtkIdType B = -1;
  /** Region: the region id. Otherwise -1. */
  int Region = -1;
  /** Region: ids of the handle polydata's points that sample it (may be empty). */
  std::vector<vtkIdType> Samples;
  /** Human-readable name, also the component name of the weights array. */
  std::string Name;
};

struct SkinningHandles
{
  std::vector<SkinningHandle> Handles;
  /** The cage polygons, fan-triangulated, as handle-polydata point ids. */
  std::vector<std::array<vtkIdType, 3>> CageTriangles;

  int Count(SkinningHandleKind kind) const
  {
    return static_cast<int>(std::count_if(
      Handles.begin(), Handles.end(), [kind](const SkinningHandle& h) { return h.Kind == kind; }));
  }
};

namespace detail
{
// The cage polygons of `handles`: their points into cagePoints, their fan triangles into
// out.CageTriangles. Returns "" or what is wrong.
inline std::string ExtractCagePolygons(
  vtkPolyData* handles, vtkIdList* ids, std::set<vtkIdType>& cagePoints, SkinningHandles& out)
{
  vtkCellArray* polys = handles->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
  {
    const vtkIdType n = ids->GetNumberOfIds();
    if (n < 3)
    {
      return "a cage polygon of the handles has fewer than 3 points.";
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      cagePoints.insert(ids->GetId(k));
    }
    deform::FanTriangles(n, ids->GetPointer(0),
      [&out](vtkIdType a, vtkIdType b, vtkIdType c) {
        out.CageTriangles.push_back({ a, b, c });
      });
  }
  return std::string();
}

// The vertex cells of `handles`: point handles into out.Handles, region samples (points
// with a region >= 0 in regionArray) into samplesByRegion. Returns "" or what is wrong.
inline std::string ExtractPointHandles(vtkPolyData* handles, vtkIdList* ids,
  vtkDataArray* regionArray, const std::set<vtkIdType>& cagePoints,
  std::vector<std::vector<vtkIdType>>& samplesByRegion, SkinningHandles& out)
{
  auto regionOf = [regionArray](vtkIdType id)
  { return regionArray ? static_cast<int>(std::lround(regionArray->GetComponent(id, 0))) : -1; };

  std::set<vtkIdType> pointHandles;
  vtkCellArray* verts = handles->GetVerts();
  for (verts->InitTraversal(); verts->GetNextCell(ids);)
  {
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      const vtkIdType id = ids->GetId(k);
      const int region = regionOf(id);
      if (region >= 0)
      {
        if (static_cast<int>(samplesByRegion.size()) <= region)
        {
          samplesByRegion.resize(region + 1);
        }
        samplesByRegion[region].push_back(id);
        continue;
      }
      if (cagePoints.count(id))
      {
        std::ostringstream msg;
        msg << "handle point " << id
            << " is both a point handle (vertex cell) and a cage vertex; use one or the other.";
        return msg.str();
      }
      if (!pointHandles.insert(id).second)
      {
        std::ostringstream msg;
        msg << "handle point " << id << " is listed twice as a point handle.";
        return msg.str();
      }
      SkinningHandle h;
      h.Kind = SkinningHandleKind::Point;
      h.A = id;
      h.Name = "point " + std::to_string(id);
      out.Handles.push_back(h);
    }
  }
  return std::string();
}

// The line cells of `handles`: each segment a bone into out.Handles. Returns "" or what is
// wrong (a bone shorter than 1e-9 of the handles' bounding-box diagonal).
inline std::string ExtractBones(vtkPolyData* handles, vtkIdList* ids, SkinningHandles& out)
{
  double box[6] = { 0, 0, 0, 0, 0, 0 };
  if (handles->GetNumberOfPoints() > 0)
  {
    handles->GetBounds(box);
  }
  const double diagonal = std::hypot(box[1] - box[0], box[3] - box[2], box[5] - box[4]);
  vtkCellArray* lines = handles->GetLines();
  int bone = 0;
  for (lines->InitTraversal(); lines->GetNextCell(ids);)
  {
    for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k, ++bone)
    {
      double a[3], b[3];
      handles->GetPoint(ids->GetId(k), a);
      handles->GetPoint(ids->GetId(k + 1), b);
      // (hypot: no overflow or underflow of the squares at extreme scales.)
      const double length = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
      if (!(length > 1e-9 * diagonal) || length == 0.0)
      {
        std::ostringstream msg;
        msg << "bone " << bone << " (points " << ids->GetId(k) << " to " << ids->GetId(k + 1)
            << ") has zero length (" << (diagonal > 0 ? length / diagonal : 0.0)
            << " of the handles' extent); remove the repeated joint.";
        return msg.str();
      }
      SkinningHandle h;
      h.Kind = SkinningHandleKind::Bone;
      h.A = ids->GetId(k);
      h.B = ids->GetId(k + 1);
      h.Name = "bone " + std::to_string(bone);
      out.Handles.push_back(h);
    }
  }
  return std::string();
}

// Every cage point a cage-vertex handle, into out.Handles (ascending point id).
inline void AddCageVertexHandles(const std::set<vtkIdType>& cagePoints, SkinningHandles& out)
{
  for (vtkIdType id : cagePoints)
  {
    SkinningHandle h;
    h.Kind = SkinningHandleKind::CageVertex;
    h.A = id;
    h.Name = "cage vertex " + std::to_string(id);
    out.Handles.push_back(h);
  }
}

// The region handles into out.Handles: those of regionIds, or (nullptr) every region with
// samples, in ascending order; each with its samples.
inline void AddRegionHandles(const std::vector<int>* regionIds,
  const std::vector<std::vector<vtkIdType>>& samplesByRegion, SkinningHandles& out)
{
  std::vector<int> regions;
  if (regionIds)
  {
    regions = *regionIds;
  }
  else
  {
    for (int r = 0; r < static_cast<int>(samplesByRegion.size()); ++r)
    {
      if (!samplesByRegion[r].empty())
      {
        regions.push_back(r);
      }
    }
  }
  for (int r : regions)
  {
    SkinningHandle h;
    h.Kind = SkinningHandleKind::Region;
    h.Region = r;
    if (r >= 0 && r < static_cast<int>(samplesByRegion.size()))
    {
      h.Samples = samplesByRegion[r];
    }
    h.Name = "region " + std::to_string(r);
    out.Handles.push_back(h);
  }
}
} // namespace detail

/**
 * Read the handles of `handles`. `regionIds`: the region ids to add as region handles, in
 * ascending order (the weights filter takes them from its input's region array); pass
 * nullptr to take them from the `RegionId` samples of `handles` (the deformation filter).
 * Returns "" or a message that says what is wrong: no handles at all, triangle strips, a
 * point that is both a point handle and a cage vertex, a point handle listed twice, a bone
 * shorter than 1e-9 of the handles' bounding-box diagonal (by index and length), a region
 * of `regionIds` with no samples is allowed (its transform then cannot be fitted: the
 * deformation filter reports that).
 */
inline std::string ExtractSkinningHandles(
  vtkPolyData* handles, const std::vector<int>* regionIds, SkinningHandles& out)
{
  out = SkinningHandles();
  if (!handles)
  {
    return "no handle polydata is connected.";
  }
  if (handles->GetNumberOfStrips() > 0)
  {
    return "the handles contain triangle strips; use Triangulate first (cages must be "
           "polygons).";
  }
  vtkDataArray* regionArray = handles->GetPointData()->GetArray(RegionIdArrayName);

  std::set<vtkIdType> cagePoints;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  std::string problem = detail::ExtractCagePolygons(handles, ids, cagePoints, out);
  if (!problem.empty())
  {
    return problem;
  }

  std::vector<std::vector<vtkIdType>> samplesByRegion; // indexed by region id
  problem =
    detail::ExtractPointHandles(handles, ids, regionArray, cagePoints, samplesByRegion, out);
  if (!problem.empty())
  {
    return problem;
  }

  problem = detail::ExtractBones(handles, ids, out);
  if (!problem.empty())
  {
    return problem;
  }

  detail::AddCageVertexHandles(cagePoints, out);
  detail::AddRegionHandles(regionIds, samplesByRegion, out);

  if (out.Handles.empty())
  {
    return "the handle polydata has no handles: give vertex cells (point handles), lines "
           "(bones), polygons (a cage) or regions.";
  }
  return std::string();
}
} // namespace deform

#endif
