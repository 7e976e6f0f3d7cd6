/**
 * @class   vtkCageBuilder
 * @brief   Builds a coarse, closed cage around any point set: a mesh, a polygon soup or a
 *          point cloud.
 *
 * The output is a triangle cage for vtkCageDeformation (its ports 1 and 2): closed,
 * 2-manifold, oriented outward, free of self-intersections, with every input point strictly
 * inside and at least a clearance away from it, and about TargetNumberOfVertices vertices
 * (or ReductionRatio of the wrap's vertices). It is made in the core library
 * Deform::Envelope (see CageBuilder.h) with CGAL:
 *
 * 1. C. Portaneri, M. Rouxel-Labbe, M. Hemmer, D. Cohen-Steiner and P. Alliez, "Alpha
 *    wrapping with an offset", SIGGRAPH 2022 (CGAL's 3D Alpha Wrapping): a watertight,
 *    manifold envelope at Offset from the input, with features down to about Alpha.
 * 2. Edge collapses with P. Lindstrom and G. Turk's cost and placement (IEEE Visualization
 *    1998; cf. M. Garland and P. Heckbert, SIGGRAPH 1997), each one accepted only if no
 *    input point leaves the cage or gets closer than ClearanceFraction x Offset to it, no
 *    face flips and no new face intersects the cage. The result is checked again (CGAL's
 *    does_self_intersect, the clearance of every point); a cage that fails is simplified
 *    again towards more vertices, a wrap too close to the input is made with half Alpha.
 * 3. SmoothingIterations passes of constrained Laplacian smoothing (same checks).
 *
 * Alpha and Offset are fractions of the input's bounding-box diagonal. The cage's validity
 * is checked at the end; the output's field data holds CageNumberOfVertices,
 * CageNumberOfFaces, CageWrapNumberOfVertices, CageMinimumClearance (the smallest distance
 * from an input point to the cage, absolute units), CageRequiredClearance and CageIsValid
 * (1 or 0).
 *
 * Input: any vtkPointSet, or a composite dataset of them (one cage around all the
 * blocks). The triangles of its 2D cells (polygons and strips of a
 * vtkPolyData, 2D cells of other point sets; polygons are fan-triangulated) are wrapped
 * when it has some, with its other points; otherwise its points (point clouds, vertex and
 * line cells). Soups, duplicated and non-manifold faces are fine.
 *
 * The input is first put in a canonical form (points sorted, each position once, each
 * triangle once), so the cage does not depend on the order of points and cells. In a
 * distributed run (the pipeline asks for one piece of several) every rank's piece is
 * gathered in that form, rank 0 builds the cage around the whole dataset and every rank
 * gets it: the cage is the serial one, whatever the number of ranks.
 *
 * Errors (an error message, empty output): an empty input, all points at one place (no
 * extent to size a cage by), bad parameters, a build without CGAL (DEFORM_USE_CGAL=OFF).
 * Warnings: collinear or coplanar input (a thin tube or slab: a degenerate envelope), a
 * target too small to reach within the clearance (the coarsest valid cage found is
 * returned), a cage that needed more vertices to be free of self-intersections.
 */

#ifndef vtkCageBuilder_h
#define vtkCageBuilder_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

class vtkMultiProcessController;

class DEFORMFILTERS_EXPORT vtkCageBuilder : public vtkPolyDataAlgorithm
{
public:
  static vtkCageBuilder* New();
  vtkTypeMacro(vtkCageBuilder, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum TargetModeType
  {
    NUMBER_OF_VERTICES = 0,
    REDUCTION_RATIO = 1
  };

  /** Whether this build can build cages (Deform built with CGAL, DEFORM_USE_CGAL). */
  static bool HasCGAL();

  ///@{
  /**
   * Alpha-wrap ball size as a fraction of the input's bounding-box diagonal: larger gives a
   * coarser wrap that bridges more concavities and gaps (and is quicker to make). Default
   * 0.01.
   */
  vtkSetClampMacro(Alpha, double, 1e-6, 10.0);
  vtkGetMacro(Alpha, double);
  ///@}

  ///@{
  /**
   * Alpha-wrap offset (distance of the envelope from the input) as a fraction of the
   * bounding-box diagonal. Default 0.02.
   */
  vtkSetClampMacro(Offset, double, 1e-6, 10.0);
  vtkGetMacro(Offset, double);
  ///@}

  ///@{
  /**
   * The clearance every input point keeps from the cage, as a fraction of Offset, in
   * (0, 1). Lower lets the simplification go coarser. Default 0.5.
   */
  vtkSetClampMacro(ClearanceFraction, double, 0.01, 0.99);
  vtkGetMacro(ClearanceFraction, double);
  ///@}

  ///@{
  /** NUMBER_OF_VERTICES (default): simplify to TargetNumberOfVertices; REDUCTION_RATIO:
   * to ReductionRatio times the wrap's vertices. */
  vtkSetClampMacro(TargetMode, int, NUMBER_OF_VERTICES, REDUCTION_RATIO);
  vtkGetMacro(TargetMode, int);
  void SetTargetModeToNumberOfVertices() { this->SetTargetMode(NUMBER_OF_VERTICES); }
  void SetTargetModeToReductionRatio() { this->SetTargetMode(REDUCTION_RATIO); }
  ///@}

  ///@{
  /** The number of cage vertices to aim at (at least 4). Default 500. */
  vtkSetClampMacro(TargetNumberOfVertices, int, 4, VTK_INT_MAX);
  vtkGetMacro(TargetNumberOfVertices, int);
  ///@}

  ///@{
  /** The fraction of the wrap's vertices to keep, in (0, 1]. Default 0.1. */
  vtkSetClampMacro(ReductionRatio, double, 1e-6, 1.0);
  vtkGetMacro(ReductionRatio, double);
  ///@}

  ///@{
  /** Constrained Laplacian smoothing passes over the coarse cage. Default 0 (none). */
  vtkSetClampMacro(SmoothingIterations, int, 0, 1000);
  vtkGetMacro(SmoothingIterations, int);
  ///@}

  ///@{
  /** Results of the last run: the cage's smallest clearance and whether it is valid. */
  vtkGetMacro(MinimumClearance, double);
  vtkGetMacro(CageIsValid, bool);
  ///@}

  ///@{
  /**
   * The controller used in distributed runs (default: the global controller), only when
   * the pipeline asks for one piece of several.
   */
  virtual void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkCageBuilder();
  ~vtkCageBuilder() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  double Alpha = 0.01;
  double Offset = 0.02;
  double ClearanceFraction = 0.5;
  int TargetMode = NUMBER_OF_VERTICES;
  int TargetNumberOfVertices = 500;
  double ReductionRatio = 0.1;
  int SmoothingIterations = 0;
  double MinimumClearance = 0.0;
  bool CageIsValid = false;
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkCageBuilder(const vtkCageBuilder&) = delete;
  void operator=(const vtkCageBuilder&) = delete;
};

#endif
