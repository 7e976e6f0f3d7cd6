// Private helpers of the Deform filters: VTK data to the Eigen arrays that Deform::Core
// takes. Not installed, not wrapped.
#ifndef DeformEigenAdapters_h
#define DeformEigenAdapters_h

#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"

#include <Eigen/Core>

namespace deform
{
/** The points of `ps` as an n x 3 matrix, one point per row. */
inline Eigen::MatrixX3d PointsToEigen(vtkPointSet* ps)
{
  const vtkIdType n = ps->GetNumberOfPoints();
  Eigen::MatrixX3d x(n, 3);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    ps->GetPoint(i, p);
    x.row(i) << p[0], p[1], p[2];
  }
  return x;
}

/**
 * A shallow copy of `ps` (same cells and arrays) whose points are `x` (n x 3, one row per
 * point of ps), in double precision. `ps` is not changed.
 */
inline vtkSmartPointer<vtkPointSet> WithPoints(vtkPointSet* ps, const Eigen::MatrixX3d& x)
{
  auto copy = vtkSmartPointer<vtkPointSet>::Take(ps->NewInstance());
  copy->ShallowCopy(ps);
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    points->SetPoint(i, x(i, 0), x(i, 1), x(i, 2));
  }
  copy->SetPoints(points);
  return copy;
}
} // namespace deform

#endif
