// Private helpers of the Deform filters: VTK data to the Eigen arrays that Deform::Core
// takes. Not installed, not wrapped.
#ifndef DeformEigenAdapters_h
#define DeformEigenAdapters_h

#include "vtkPointSet.h"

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
} // namespace deform

#endif
