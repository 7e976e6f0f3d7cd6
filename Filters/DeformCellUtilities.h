// Private helpers of the Deform filters on VTK cells. Not installed, not wrapped.
#ifndef DeformCellUtilities_h
#define DeformCellUtilities_h

#include "vtkCellArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace deform
{
/**
 * Whether two cell arrays hold the same cells (the same point ids in the same order): a
 * rest and a deformed control object must share their connectivity.
 */
inline bool SameCells(vtkCellArray* a, vtkCellArray* b)
{
  if (a == b)
  {
    return true; // shared (a Transform filter passes the cells on)
  }
  if (a->GetNumberOfCells() != b->GetNumberOfCells() ||
    a->GetNumberOfConnectivityIds() != b->GetNumberOfConnectivityIds())
  {
    return false;
  }
  // Random access, not InitTraversal: the two arrays may share traversal state.
  vtkNew<vtkIdList> la;
  vtkNew<vtkIdList> lb;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    a->GetCellAtId(c, la);
    b->GetCellAtId(c, lb);
    if (la->GetNumberOfIds() != lb->GetNumberOfIds() ||
      !std::equal(la->begin(), la->end(), lb->begin()))
    {
      return false;
    }
  }
  return true;
}

/**
 * The fan triangulation of a polygon of `n` point ids: emit(ids[0], ids[k], ids[k + 1]) for
 * k = 1 .. n - 2. Exact for the convex polygons of cages and handles; the one place Deform
 * triangulates polygons.
 */
template <class Emit>
inline void FanTriangles(vtkIdType n, const vtkIdType* ids, Emit&& emit)
{
  for (vtkIdType k = 1; k + 1 < n; ++k)
  {
    emit(ids[0], ids[k], ids[k + 1]);
  }
}

/** Every polygon of `polys`, fan-triangulated (FanTriangles), as m x 3 point ids. */
inline Eigen::MatrixX3i FanTriangulation(vtkCellArray* polys)
{
  std::vector<int> t;
  vtkNew<vtkIdList> cell;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, cell);
    FanTriangles(cell->GetNumberOfIds(), cell->GetPointer(0),
      [&t](vtkIdType a, vtkIdType b, vtkIdType d) {
        t.insert(t.end(), { static_cast<int>(a), static_cast<int>(b), static_cast<int>(d) });
      });
  }
  Eigen::MatrixX3i triangles(static_cast<Eigen::Index>(t.size() / 3), 3);
  for (Eigen::Index i = 0; i < triangles.rows(); ++i)
  {
    triangles.row(i) << t[3 * i], t[3 * i + 1], t[3 * i + 2];
  }
  return triangles;
}
} // namespace deform

#endif
