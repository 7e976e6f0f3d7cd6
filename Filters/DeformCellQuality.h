// Private helper of vtkDeformationFilter: the cell-quality guard of mesh morphing. For
// every cell of a deformed dataset, the ratio of its deformed to its rest signed measure
// (volume of 3D cells, area of 2D cells signed by their normal's side, length of 1D
// cells) and
// whether it folded (deform::CellMeasures: a piece changed orientation, or the ratio is
// at most 0). Not installed, not wrapped.
#ifndef DeformCellQuality_h
#define DeformCellQuality_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <limits>

class vtkDoubleArray;
class vtkPointSet;
class vtkUnsignedCharArray;

namespace deform
{
struct CellQuality
{
  vtkIdType Inverted = 0; // cells that folded
  vtkIdType Measured = 0; // cells with a measure (not vertices, not empty cells)
  double MinimumRatio = std::numeric_limits<double>::infinity(); // over the measured cells
  vtkSmartPointer<vtkDoubleArray> Ratio;        // "CellVolumeRatio" (1 where not measured)
  vtkSmartPointer<vtkUnsignedCharArray> Folded; // "CellInverted" (0 or 1)
};

/**
 * The quality of the cells of `deformed`, whose cells are those of `rest` and whose points
 * are the rest points moved. With `arrays`, Ratio and Folded are filled (one tuple per
 * cell); else only the counts. Threaded (vtkSMPTools).
 */
CellQuality MeasureCellQuality(vtkPointSet* rest, vtkPointSet* deformed, bool arrays);
} // namespace deform

#endif
