/**
 * @class   vtkCageDeformation
 * @brief   Cage-based deformation with mean value coordinates.
 *
 * Each point x of the input is written in mean value coordinates w_j(x) of a closed
 * triangle cage in its rest pose (port 1) and mapped to x' = sum_j w_j(x) p'_j with the
 * deformed cage's vertices p'_j (port 2). T. Ju, S. Schaefer and J. Warren, "Mean value
 * coordinates for closed triangular meshes", SIGGRAPH 2005 (after M. Floater, "Mean value
 * coordinates", CAGD 2003). MVC are defined inside and outside the cage, interpolate the
 * cage vertices, and reproduce affine maps of the cage exactly.
 *
 * Bind computes the coordinates of every input point once (threaded) and keeps them if
 * they fit in MemoryBudget; re-deforming is then one product with the deformed cage. If
 * they do not fit, the coordinates are recomputed at every evaluation (with a warning).
 * Polygonal cages are triangulated. The cage must be closed and manifold, without
 * degenerate faces; the deformed cage must have the same connectivity. Normals use the
 * base class's finite-difference Jacobian.
 *
 * Green and harmonic coordinates are not implemented yet.
 */
#ifndef vtkCageDeformation_h
#define vtkCageDeformation_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkDeformationFilter.h"

class DEFORMFILTERS_EXPORT vtkCageDeformation : public vtkDeformationFilter
{
public:
  static vtkCageDeformation* New();
  vtkTypeMacro(vtkCageDeformation, vtkDeformationFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Most memory, in MiB, that the cached coordinates of the input may take (8 bytes per
   * input point and cage vertex). Beyond it they are recomputed at every evaluation.
   * Default 2048.
   */
  void SetMemoryBudget(double mebibytes);
  vtkGetMacro(MemoryBudget, double);
  ///@}

  /** Whether the last bind cached the coordinates (false: over the memory budget). */
  vtkGetMacro(CoordinatesCached, bool);

protected:
  vtkCageDeformation();
  ~vtkCageDeformation() override;

  std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed) override;
  std::string Bind(vtkPointSet* input, vtkDataObject* rest) override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;
  void EvaluateBoundPoints(vtkIdType first, vtkIdType n, const double* in, double* out,
    double* jacobians) const override;

  double MemoryBudget = 2048.0;
  bool CoordinatesCached = false;

private:
  vtkCageDeformation(const vtkCageDeformation&) = delete;
  void operator=(const vtkCageDeformation&) = delete;

  struct Internals;
  Internals* Internal;
};

#endif
