/**
 * @class   vtkSkinningWeights
 * @brief   Computes skinning weights (bounded biharmonic, biharmonic or harmonic) of point,
 *          bone, cage and region handles as point data on the input.
 *
 * A. Jacobson, I. Baran, J. Popovic and O. Sorkine, "Bounded Biharmonic Weights for
 * Real-Time Deformation", SIGGRAPH 2011. Each handle j gets a weight function w_j that
 * minimises the Laplacian energy (1/2) integral (Delta w_j)^2 over a tetrahedral domain, with
 * w_j = delta_jk on handle k, w_j linear on cage faces and (BOUNDED_BIHARMONIC, the
 * default) 0 <= w_j <= 1; the weights are then normalised to sum to 1. BIHARMONIC drops
 * the bounds (Botsch and Kobbelt 2004; weights may be negative), HARMONIC minimises the
 * Dirichlet energy integral |grad w_j|^2 instead. The math is in Deform::Core
 * (SkinningWeights.h, TetrahedralFEM.h: P1 elements, lumped mass, an active-set QP per
 * handle on sparse Cholesky factorisations, SparseCholesky.h: CHOLMOD where the build has
 * it).
 *
 * Port 0: any point set. Port 1: the handles, a vtkPolyData read in the order every
 * skinning filter uses (DeformSkinningHandles.h): vertex cells are point handles, line
 * cells bones (a polyline is a chain; its points are joints), polygons a cage whose vertices
 * are handles, then one region handle per id >= 0 of the input's RegionArrayName array (point
 * or cell data, RegionAssociation): the points with region id r (or the points of cells
 * with id r) get weight 1 for region r.
 *
 * The domain:
 * - a vtkUnstructuredGrid (or any point set) with 3D cells: its own cells (tetrahedra as
 *   they are, other 3D cells split into tetrahedra with vtkCell::Triangulate); handle
 *   samples are snapped to the nearest corner of the tetrahedron that holds them;
 * - a closed, manifold polygonal surface: its inside, tetrahedralised with TetGen; the
 *   handles are inserted as mesh nodes (bones and cage faces sampled at half the edge
 *   length, so the constraints hold along them);
 * - anything else (open surfaces, polygon soups, point clouds): the convex hull of the
 *   points (CONVEX_HULL, default) or their bounding box padded by 5% (BOUNDING_BOX),
 *   tetrahedralised with TetGen. The weights are then those of the filled hull or box:
 *   a handle's influence travels through the hull's volume, also across gaps and
 *   concavities that the surface itself does not bridge. ENVELOPE (with CGAL) uses instead
 *   the closed alpha-wrap envelope of the input that vtkCageBuilder builds (deform::
 *   BuildEnclosingDomain: alpha and offset 2% of the diagonal, 2000 vertices): it follows
 *   the shape, so the weights spread along an open surface and not across its gaps; the
 *   handles must then lie within that envelope (on or near the surface).
 * Without TetGen (DEFORM_USE_TETGEN=OFF) only inputs with 3D cells are supported.
 * EdgeLength sets TetGen's target edge length, relative to the input's bounding-box
 * diagonal (the volume bound is that of the regular tetrahedron of that edge).
 * The weights at the input's points are those of their mesh nodes (every input point is a
 * node in all three cases).
 *
 * The input is first put in a canonical form (points sorted, each position once, cells
 * once; 2D cells of any point set count as a surface), so the weights do not depend on the
 * numbering. A composite input (multiblock, partitioned) is one domain made of all its
 * blocks, and every block gets the weights of its points. In a distributed run (the
 * pipeline asks for one piece of several) every rank's piece is gathered in that form, rank
 * 0 solves on the whole domain and every rank gets the weights of its own points: the
 * serial weights, whatever the number of ranks.
 *
 * Output: the input (shallow copy, all arrays kept) with the point array SkinningWeights,
 * one component per handle named after the handle; MaximumInfluences k > 0 keeps the k
 * largest weights per point and renormalises. Field data (diagnostics):
 * SkinningWeightsTetrahedra (1), SkinningWeightsNodes (1: the mesh's nodes),
 * SkinningWeightsFactorizations (1: the sparse factorisations done), SkinningWeightsIterations,
 * SkinningWeightsViolatedBounds, SkinningWeightsResidual (one tuple per handle, see
 * deform::SkinningWeightReport), SkinningWeightsPartitionError (1), SkinningWeightsTruncationError
 * (1: the largest change of a weight that MaximumInfluences made).
 *
 * Errors (one message, then an empty output): bad handles (see DeformSkinningHandles.h,
 * e.g. zero-length bones), a missing region array, a handle outside the domain (its name and
 * distance), a domain TetGen cannot mesh, a part of the domain without handles, a domain
 * other than 3D cells without TetGen. A QP that did not converge within MaximumIterations
 * gives a warning with its residual.
 */
#ifndef vtkSkinningWeights_h
#define vtkSkinningWeights_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkPointSetAlgorithm.h"

#include <string> // for std::string

class vtkFieldData;
class vtkMultiProcessController;
class vtkPolyData;

class DEFORMFILTERS_EXPORT vtkSkinningWeights : public vtkPointSetAlgorithm
{
public:
  static vtkSkinningWeights* New();
  vtkTypeMacro(vtkSkinningWeights, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum MethodType
  {
    BOUNDED_BIHARMONIC = 0,
    BIHARMONIC = 1,
    HARMONIC = 2
  };
  enum DomainType
  {
    CONVEX_HULL = 0,
    BOUNDING_BOX = 1,
    ENVELOPE = 2 // needs CGAL (HasCGAL)
  };
  enum AssociationType
  {
    POINTS = 0,
    CELLS = 1
  };

  /** Whether this build has TetGen (surfaces and point sets; otherwise only 3D cells). */
  static bool HasTetGen();

  /** Whether this build has CGAL (the ENVELOPE domain). */
  static bool HasCGAL();

  /** The handles (port 1). */
  void SetHandlesConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  ///@{
  /** BOUNDED_BIHARMONIC (default), BIHARMONIC or HARMONIC. */
  vtkSetClampMacro(Method, int, BOUNDED_BIHARMONIC, HARMONIC);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /** Name of the input's region id array (empty or "None", ParaView's none entry: no
   * region handles). */
  void SetRegionArrayName(const char* name);
  vtkGetCharFromStdStringMacro(RegionArrayName);
  /** Whether the region array is point data (POINTS, default) or cell data (CELLS). */
  vtkSetClampMacro(RegionAssociation, int, POINTS, CELLS);
  vtkGetMacro(RegionAssociation, int);
  ///@}

  ///@{
  /** TetGen's target edge length, relative to the input's bounding-box diagonal (0.05). */
  vtkSetClampMacro(EdgeLength, double, 1e-4, 1.0);
  vtkGetMacro(EdgeLength, double);
  /** TetGen's radius-edge quality bound (-q, default 1.5): larger grades the mesh faster
   *  away from a finely triangulated surface (fewer tetrahedra, lower quality). */
  vtkSetClampMacro(RadiusEdgeRatio, double, 1.1, 10.0);
  vtkGetMacro(RadiusEdgeRatio, double);
  ///@}

  ///@{
  /** The domain of inputs that are not closed surfaces or volumes: CONVEX_HULL (default),
   *  BOUNDING_BOX or ENVELOPE. */
  vtkSetClampMacro(Domain, int, CONVEX_HULL, ENVELOPE);
  vtkGetMacro(Domain, int);
  ///@}

  ///@{
  /** Keep only the k largest weights per point, renormalised (0, the default: all). */
  vtkSetClampMacro(MaximumInfluences, int, 0, VTK_INT_MAX);
  vtkGetMacro(MaximumInfluences, int);
  ///@}

  ///@{
  /** The QP's tolerance on the bounds (and, relative, on its multipliers): 1e-6. */
  vtkSetClampMacro(Tolerance, double, 1e-14, 1e-1);
  vtkGetMacro(Tolerance, double);
  /** Active-set re-solves per handle at most (100). */
  vtkSetClampMacro(MaximumIterations, int, 1, 100000);
  vtkGetMacro(MaximumIterations, int);
  ///@}

  ///@{
  /**
   * The controller used in distributed runs (default: the global controller), only when
   * the pipeline asks for one piece of several: then every rank's piece is gathered, rank
   * 0 solves on the whole domain and every rank gets the weights of its own points.
   */
  virtual void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkSkinningWeights();
  ~vtkSkinningWeights() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ComputeInputUpdateExtent(
    vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /**
   * The weights of the handles on the (whole, canonical) input: "" and the arrays
   * SkinningWeights (one tuple per input point) and the diagnostics in `result`, or a
   * message ("aborted" when aborted).
   */
  std::string ComputeWeights(vtkPointSet* input, vtkPolyData* handles, vtkFieldData* result);

  // RequestData inside Deform's thread scope (deform::WithDeformThreads).
  int ExecuteData(vtkInformation*, vtkInformationVector**, vtkInformationVector*);

  int Method = BOUNDED_BIHARMONIC;
  std::string RegionArrayName;
  int RegionAssociation = POINTS;
  double EdgeLength = 0.05;
  double RadiusEdgeRatio = 1.5;
  int Domain = CONVEX_HULL;
  int MaximumInfluences = 0;
  double Tolerance = 1e-6;
  int MaximumIterations = 100;
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkSkinningWeights(const vtkSkinningWeights&) = delete;
  void operator=(const vtkSkinningWeights&) = delete;
};

#endif
