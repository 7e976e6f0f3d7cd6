/**
 * @class   vtkCageDeformation
 * @brief   Cage-based deformation with mean value, Green or harmonic coordinates.
 *
 * Each point x of the input is written in coordinates of a closed triangle cage in its
 * rest pose (port 1) and rebuilt from the deformed cage (port 2: the same cage with moved
 * points), so moving the cage's vertices moves space with them. Coordinates:
 *
 * - MeanValue (default): T. Ju, S. Schaefer and J. Warren, "Mean value coordinates for
 *   closed triangular meshes", SIGGRAPH 2005 (after M. Floater, CAGD 2003), evaluated
 *   robustly on vertices, faces and face planes. x' = sum_j w_j(x) p'_j. Defined inside and
 *   outside the cage; interpolate the cage and reproduce affine maps of it exactly. They go
 *   negative in non-convex cages (see the diagnostics).
 * - Green: Y. Lipman, D. Levin and D. Cohen-Or, "Green Coordinates", SIGGRAPH 2008.
 *   x' = sum_i phi_i(x) v'_i + sum_j psi_j(x) s_j n'_j, with the deformed face normals n'_j
 *   scaled by the paper's stretch factors s_j (eq. 18): shape-preserving (quasi-conformal),
 *   and a similarity of the cage maps space by that similarity. The cage must be
 *   consistently oriented; a wholly inward-oriented cage is flipped. Points outside the
 *   cage use the paper's extension across the face nearest to them (continuous across that
 *   face; it can jump where the nearest face changes, away from the cage): a warning
 *   counts them.
 * - Harmonic: P. Joshi, M. Meyer, T. DeRose, B. Green and T. Sanocki, "Harmonic coordinates
 *   for character articulation", SIGGRAPH 2007. Laplace's equation is solved inside the
 *   cage with linear finite elements on a TetGen mesh (HarmonicEdgeLength sets its
 *   resolution), factored once with a sparse Cholesky factorisation for all cage vertices.
 *   Each point is bound to its tetrahedron and barycentric coordinates (20 bytes a point,
 *   36 in double precision),
 *   and redeforming interpolates the deformed tetrahedral mesh; or (HarmonicStorage, by
 *   default when the points are fewer than the mesh's nodes) its row of harmonic
 *   coordinates, so that redeforming costs what mean value coordinates do, independent of
 *   the mesh. Points outside the cage
 *   use mean value coordinates, which agree with the harmonic ones on the cage (both are
 *   linear on its faces), so the map stays continuous across it. Available when Deform is
 *   built with TetGen (DEFORM_USE_TETGEN).
 *
 * Bind computes the coordinates of every input point once (threaded, and vectorised across
 * 8 points at a time: deform::MeanValueCage, deform::GreenCage). Re-deforming is
 * then one product of the stored coordinates with the cage's displacement, x' = x + sum_j
 * w_j (p'_j - p_j) (and the normals' change for Green), which keeps the identity exact and
 * lets the coordinates be stored as float (DoublePrecisionCoordinates for double) with an
 * error relative to the displacement only. Coordinates that would not fit in MemoryBudget
 * are recomputed at every evaluation instead (with a warning).
 *
 * The cage must be closed, manifold, consistently oriented and without degenerate faces;
 * polygons are fan-triangulated. Normals, vectors and det J use J = I + sum_j D_j grad
 * w_j^T, from gradients of the coordinates that the bind stores when the input needs J
 * (PointJacobiansNeeded: normals or vectors to carry, or JacobianDeterminant on; a binding
 * without them binds again once J is needed): forward-mode derivatives of the mean value
 * coordinates, and the Green coordinates' closed forms differentiated (exact up to
 * rounding); three more values per coefficient, 12 bytes
 * per point and coefficient in float, 24 in double. Harmonic coordinates stored per
 * tetrahedron store nothing more: inside, J is the tetrahedron's (the interpolated map is
 * linear there), outside the mean value rows store their gradients; stored per point, each
 * row stores its gradient (constant in its tetrahedron). Over MemoryBudget the gradients are not
 * stored (a warning) and J falls back to the base class's finite differences (six coordinate
 * evaluations per point), as it does for cell arrays (at cell centres, not bound points). With
 * ComputeDiagnostics the output gets `CageWeightSum` (1 where the coordinates are a partition of
 * unity; for Green the sum of the vertex coordinates), `CageMinimumWeight` (negative where MVC or
 * Green coordinates are not convex) and `InsideCage` (1 or 0, from the cage's winding number). With
 * Harmonic coordinates the field data holds the size of the tetrahedral mesh (CageHarmonicNodes,
 * CageHarmonicTetrahedra).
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

  enum CoordinatesType
  {
    MEAN_VALUE = 0,
    GREEN = 1,
    HARMONIC = 2
  };
  enum HarmonicStorageType
  {
    HARMONIC_AUTOMATIC = 0,
    HARMONIC_PER_TETRAHEDRON = 1,
    HARMONIC_PER_POINT = 2
  };

  ///@{
  /** Which coordinates: MEAN_VALUE (default), GREEN or HARMONIC. */
  void SetCoordinates(int type);
  vtkGetMacro(Coordinates, int);
  void SetCoordinatesToMeanValue() { this->SetCoordinates(MEAN_VALUE); }
  void SetCoordinatesToGreen() { this->SetCoordinates(GREEN); }
  void SetCoordinatesToHarmonic() { this->SetCoordinates(HARMONIC); }
  ///@}

  /** Whether this build has harmonic coordinates (built with TetGen). */
  static bool HasHarmonicCoordinates();

  ///@{
  /**
   * Harmonic only: the target edge length of the tetrahedral mesh of the cage's inside, as
   * a fraction of the cage's bounding-box diagonal, from 0.001 to 1 (other values are
   * refused with an error). Smaller is more accurate and slower to bind. Default 1/24.
   */
  void SetHarmonicEdgeLength(double fraction);
  vtkGetMacro(HarmonicEdgeLength, double);
  ///@}

  ///@{
  /**
   * Harmonic only: what the bind stores per point inside the cage.
   * - HARMONIC_PER_TETRAHEDRON: its tetrahedron and barycentric coordinates (20 bytes); an
   *   update moves every node of the tetrahedral mesh (H times the cage's displacement), so
   *   it costs in proportion to the mesh.
   * - HARMONIC_PER_POINT: its row of harmonic coordinates, the barycentric combination of
   *   its tetrahedron's rows (k values, like mean value coordinates; with the gradients for
   *   normals, vectors or det J, four times that); an update costs in proportion to the
   *   points and the cage alone, whatever the mesh. The same map to rounding.
   * - HARMONIC_AUTOMATIC (default): per point when there are fewer points than mesh nodes
   *   (a quarter as many when the gradients are stored too: an update is then cheaper that
   *   way) and the rows fit MemoryBudget; else per tetrahedron. HARMONIC_PER_POINT over the
   *   budget also falls back, with a warning.
   */
  void SetHarmonicStorage(int storage);
  vtkGetMacro(HarmonicStorage, int);
  /** Whether the last harmonic bind stored rows per point (see SetHarmonicStorage). */
  vtkGetMacro(HarmonicRowsStored, bool);
  ///@}

  ///@{
  /**
   * Most memory, in MiB, that the stored coordinates may take (per input point: 4 bytes,
   * or 8 in double precision, per cage vertex, and for Green per cage face too; four times
   * that with the gradients for normals, vectors or det J). Beyond it they are recomputed
   * at every evaluation (and gradients that do not fit are replaced by finite differences).
   * Default 2048.
   */
  void SetMemoryBudget(double mebibytes);
  vtkGetMacro(MemoryBudget, double);
  ///@}

  ///@{
  /** Store the coordinates in double instead of float precision. Default off. */
  void SetDoublePrecisionCoordinates(bool enable);
  vtkGetMacro(DoublePrecisionCoordinates, bool);
  vtkBooleanMacro(DoublePrecisionCoordinates, bool);
  ///@}

  ///@{
  /**
   * Add the point arrays CageWeightSum, CageMinimumWeight and InsideCage. The output is
   * then computed (and the cage bound) even when no deformed cage is connected. Default off.
   */
  void SetComputeDiagnostics(bool enable);
  vtkGetMacro(ComputeDiagnostics, bool);
  vtkBooleanMacro(ComputeDiagnostics, bool);
  ///@}

  /** Whether the last bind stored the coordinates (false: over the memory budget). */
  vtkGetMacro(CoordinatesCached, bool);
  /** Bytes the last bind stored per input point (gradients included). */
  vtkGetMacro(BytesPerPoint, double);
  /** Number of input points outside the cage at the last bind. */
  vtkGetMacro(NumberOfPointsOutside, vtkIdType);

  ///@{
  /**
   * The tetrahedral mesh of the last harmonic solve: its nodes and tetrahedra (0 before
   * one). With Harmonic coordinates the output's field data carries them too, as
   * CageHarmonicNodes and CageHarmonicTetrahedra (one value each), so the cost of a Harmonic
   * Edge Length can be read off in the GUI's Information panel.
   */
  vtkGetMacro(NumberOfHarmonicNodes, vtkIdType);
  vtkGetMacro(NumberOfHarmonicTetrahedra, vtkIdType);
  ///@}

protected:
  vtkCageDeformation();
  ~vtkCageDeformation() override;

  std::string ValidateParameters() override;
  std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed) override;
  std::string Bind(vtkPointSet* input, vtkDataObject* rest) override;
  std::shared_ptr<Binding> GetCurrentBinding() const override;
  void SetCurrentBinding(const std::shared_ptr<Binding>& binding) override;
  bool IsIdentity(vtkDataObject* rest, vtkDataObject* deformed) override;
  std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed) override;
  void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const override;
  void EvaluateBoundPoints(
    vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const override;
  void AddOutputPointArrays(vtkPointSet* output) override;
  bool HasBoundPointJacobian() const override;
  bool BindingSuffices(const Binding* binding, vtkPointSet* input) const override;

  int Coordinates = MEAN_VALUE;
  double HarmonicEdgeLength = 1.0 / 24.0;
  int HarmonicStorage = HARMONIC_AUTOMATIC;
  bool HarmonicRowsStored = false;
  double MemoryBudget = 2048.0;
  bool DoublePrecisionCoordinates = false;
  bool ComputeDiagnostics = false;
  bool CoordinatesCached = false;
  double BytesPerPoint = 0.0;
  vtkIdType NumberOfPointsOutside = 0;
  vtkIdType NumberOfHarmonicNodes = 0;
  vtkIdType NumberOfHarmonicTetrahedra = 0;

private:
  vtkCageDeformation(const vtkCageDeformation&) = delete;
  void operator=(const vtkCageDeformation&) = delete;

  struct Internals;
  Internals* Internal;

  void HarmonicParameterModified();

  // Bind's steps. The harmonic ones are defined only when built with TetGen.
  std::string BindRestCage(vtkPointSet* input, vtkDataObject* rest);
  std::string BuildHarmonic();
  void BindHarmonicDiagnostics(vtkPointSet* input);
  std::string BindHarmonic(vtkPointSet* input, double scalar, double budget);
  bool HarmonicRowsWanted(vtkIdType points, double rowBytes, double budget);
  void BindHarmonicRows(vtkPointSet* input);
  void WarnHarmonicOutside(vtkIdType outside, vtkIdType n);
  std::string BindCoefficients(vtkPointSet* input, double scalar, double budget);
};

#endif
