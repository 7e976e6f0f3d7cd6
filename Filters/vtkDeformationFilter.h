/**
 * @class   vtkDeformationFilter
 * @brief   Abstract base of every Deform filter: maps the points of any point set.
 *
 * A deformation maps each point x of the input to x' = f(x). A method subclass
 * implements only two things:
 *
 * - *bind* (`Bind`): the expensive precomputation that depends on the input geometry and
 *   on the rest pose of the control object (coordinates, weights, factorisations);
 * - *evaluate* (`EvaluatePositions`, and optionally `EvaluateBoundPoints`): map points
 *   and, where the method can, give the 3x3 Jacobian J = df/dx at each point.
 *
 * This class does the rest, once for all methods:
 *
 * - Ports. Port 0 takes any vtkPointSet, and also vtkImageData and vtkRectilinearGrid
 *   (the output is then a vtkStructuredGrid), and composite datasets of those (deformed
 *   block by block, with the same control objects). A method with a control object has two more
 *   ports: port 1 is the control object in its rest pose, port 2 (optional) the same
 *   object deformed. Without port 2 the result is the identity.
 * - Output. Same type and topology as the input, new points of the input's precision.
 *   All point, cell and field arrays are passed. Geometric arrays are transformed, not
 *   copied: the active normals (and the arrays named with AddGeometricNormalArray) by
 *   J^-T, renormalised (precisely by the cofactor matrix det(J) J^-T, so that where the map
 *   inverts space, det J < 0, they follow the deformed faces' winding); the active vectors (and
 * those named with AddGeometricVectorArray) by J. Cell arrays use J at the cell centre. Without an
 *   analytic Jacobian, J comes from central finite differences of the map with a step of
 *   FiniteDifferenceStep times the input's bounding-box diagonal. Optional output arrays:
 *   `Displacement` and `JacobianDeterminant`; inverted points (det J <= 0) are counted and
 *   reported in a warning. Cell quality for mesh morphing (ComputeCellQuality,
 *   RefuseInvertedCells): the deformed over rest volume of every cell, and the cells
 *   that inverted, counted, reported, or refused.
 * - Bind once, deform many times. A bind happens only when the content of the input (its
 *   points, and the arrays the bind reads; identity and modification time are checked
 *   first, so an unchanged object costs nothing), the content of the rest control object
 *   (a hash of its points and cells, so a moved rest pose with the same counts binds
 *   again) or a binding parameter changes; never when only the deformed control changes.
 *   Time steps of a temporal deformed control are propagated to the output.
 * - Composite inputs (vtkMultiBlockDataSet, vtkPartitionedDataSet,
 *   vtkPartitionedDataSetCollection) keep one binding per leaf, keyed by its flat index and
 *   content, so an animated control re-evaluates every block without binding any again;
 *   a block that appears or changes binds alone, and the bindings of blocks that vanish
 *   are dropped. A method whose bind ignores the input (BindDependsOnInput() false)
 *   keeps one binding for all blocks. Empty leaves pass through untouched. An error in
 *   one block names it (flat index and name) and empties the whole output.
 * - Threads. Evaluation runs in vtkSMPTools loops. Debian's VTK defaults vtkSMPTools to
 *   its Sequential backend; unless VTK_SMP_BACKEND_IN_USE is set, each execution runs in
 *   a vtkSMPTools::LocalScope with the STDThread backend (and the caller's thread count:
 *   vtkSMPTools::Initialize, VTK_SMP_MAX_THREADS, or every core), so every core is used in
 *   ParaView, pvpython, pvbatch and plain Python alike, and the process's backend, which
 *   other VTK filters use, is left as it was.
 * - Progress and abort: UpdateProgress between chunks of work; CheckAbort is honoured.
 * - Errors: one vtkErrorMacro line saying what is wrong and how to fix it, then an empty
 *   output. The input is never modified.
 * - Distributed runs. Control ports request the whole control object (piece 0 of 1) on
 *   every rank. The filter communicates through its Controller (the global controller
 *   by default) only when the request is for one piece of several, as VTK's parallel
 *   filters do; a filter run on one rank alone never enters a collective. Then a control
 *   object that a rank still lacks (a reader that delivers on one rank only) is broadcast
 *   from the rank that has the most points, and the finite-difference step comes from
 *   the bounds of the whole distributed input, so every rank computes what a serial run
 *   computes.
 */

#ifndef vtkDeformationFilter_h
#define vtkDeformationFilter_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkPointSetAlgorithm.h"
#include "vtkSmartPointer.h" // for members

#include <cstddef> // for std::size_t
#include <memory>  // for the subclass API (bindings)
#include <string>  // for the subclass API
#include <vector>  // for members

class vtkDataArray;
class vtkMultiProcessController;
class vtkDataSet;
class vtkDataSetAttributes;
class vtkPointSet;

class DEFORMFILTERS_EXPORT vtkDeformationFilter : public vtkPointSetAlgorithm
{
public:
  vtkTypeMacro(vtkDeformationFilter, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Add a point array `Displacement` (x' - x). Default off.
   */
  vtkSetMacro(ComputeDisplacement, bool);
  vtkGetMacro(ComputeDisplacement, bool);
  vtkBooleanMacro(ComputeDisplacement, bool);
  ///@}

  ///@{
  /**
   * Add a point array `JacobianDeterminant` (det J) and warn about inverted points
   * (det J <= 0). Default off.
   */
  vtkSetMacro(ComputeJacobianDeterminant, bool);
  vtkGetMacro(ComputeJacobianDeterminant, bool);
  vtkBooleanMacro(ComputeJacobianDeterminant, bool);
  ///@}

  ///@{
  /**
   * Cell quality (mesh morphing): add the cell arrays `CellVolumeRatio` (deformed over
   * rest signed volume for 3D cells, polyhedra included; area for 2D cells, negative
   * where the cell's normal turned against its rest direction; length for 1D cells; 1 for vertices
   * and for cells of zero rest measure) and `CellInverted` (1 where the cell folded: its ratio is
   * at most 0, or one of its pieces, the tetrahedra cell centre / face centre / edge or the
   * triangles centre / edge, turned over), and the field data `NumberOfInvertedCells` and
   * `MinimumCellVolumeRatio`; warn when cells invert. Default off.
   */
  vtkSetMacro(ComputeCellQuality, bool);
  vtkGetMacro(ComputeCellQuality, bool);
  vtkBooleanMacro(ComputeCellQuality, bool);
  ///@}

  ///@{
  /**
   * Refuse a result with inverted cells (see ComputeCellQuality): an error naming how many,
   * and an empty output, for pipelines that must not hand a broken mesh to a solver. In a
   * distributed run every rank refuses when any rank's piece has an inverted cell.
   * Default off.
   */
  vtkSetMacro(RefuseInvertedCells, bool);
  vtkGetMacro(RefuseInvertedCells, bool);
  vtkBooleanMacro(RefuseInvertedCells, bool);
  ///@}

  /**
   * Inverted cells and the smallest CellVolumeRatio of the last execution, over all
   * blocks of this rank's piece (only measured with ComputeCellQuality or
   * RefuseInvertedCells; 1 when no cell was measured).
   */
  vtkGetMacro(NumberOfInvertedCells, vtkIdType);
  vtkGetMacro(MinimumCellVolumeRatio, double);

  ///@{
  /**
   * Transform the active normals (point and cell data) by J^-T and renormalise them.
   * Default on.
   */
  vtkSetMacro(TransformNormals, bool);
  vtkGetMacro(TransformNormals, bool);
  vtkBooleanMacro(TransformNormals, bool);
  ///@}

  ///@{
  /**
   * Transform the active vectors (point and cell data) by J. Default on.
   */
  vtkSetMacro(TransformVectors, bool);
  vtkGetMacro(TransformVectors, bool);
  vtkBooleanMacro(TransformVectors, bool);
  ///@}

  ///@{
  /**
   * Further 3-component point or cell arrays, by name, to transform as vectors (by J)
   * or as normals (by J^-T, renormalised).
   */
  void AddGeometricVectorArray(const char* name);
  void ClearGeometricVectorArrays();
  int GetNumberOfGeometricVectorArrays() const;
  const char* GetGeometricVectorArray(int i) const;
  void AddGeometricNormalArray(const char* name);
  void ClearGeometricNormalArrays();
  int GetNumberOfGeometricNormalArrays() const;
  const char* GetGeometricNormalArray(int i) const;
  ///@}

  ///@{
  /**
   * Step of the central finite differences used for J when the method has no analytic
   * Jacobian, relative to the input's bounding-box diagonal. Default 1e-5.
   */
  vtkSetClampMacro(FiniteDifferenceStep, double, 1e-12, 1e-1);
  vtkGetMacro(FiniteDifferenceStep, double);
  ///@}

  ///@{
  /**
   * The controller used in distributed runs (default: the global controller). It is only
   * used when the pipeline asks for one piece of several.
   */
  virtual void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  /**
   * Number of binds done so far (diagnostics: shows that only the deformed control
   * changing does not bind again; a composite input binds once per block).
   */
  vtkGetMacro(BindCount, vtkIdType);

  /**
   * Number of bindings held (one per bound block of a composite input, or one).
   */
  int GetNumberOfBindings() const;

  /**
   * Bytes held by the bindings of every block, as the methods report them.
   */
  double GetBindingMemorySize() const;

  /**
   * Number of points with det J <= 0 in the last execution (only counted when J is
   * computed: JacobianDeterminant on, or geometric arrays to transform).
   */
  vtkGetMacro(NumberOfInvertedPoints, vtkIdType);

  /**
   * Number of control ports (0, or 2: rest and deformed).
   */
  int GetNumberOfControlPorts() { return this->GetNumberOfInputPorts() - 1; }

  /**
   * Bind-time modification time: the latest change of a binding parameter.
   */
  vtkMTimeType GetBindingParametersMTime() const { return this->BindingParametersTime; }

  /** Internal: a 3-component array being carried through the map. */
  struct GeometricArray;

  /**
   * Internal (for subclasses): what Bind computed for one input dataset (coordinates,
   * weights, influences). See GetCurrentBinding.
   */
  struct Binding
  {
    virtual ~Binding() = default;
    /** Bytes held, for memory budgets (see GetBindingMemoryOfOtherBlocks). */
    virtual std::size_t GetMemorySize() const { return 0; }
  };

protected:
  vtkDeformationFilter();
  ~vtkDeformationFilter() override;

  // --- Subclass API ---------------------------------------------------------------

  /**
   * Give the filter a rest and a deformed control port (ports 1 and 2). Call in the
   * subclass constructor. `controlType` is the VTK class the control ports accept.
   * With `restOptional`, port 1 may be left unconnected too (a method that can take its
   * control from the input itself); ValidateControl and Bind then get a null rest.
   */
  void SetControlPorts(const char* controlType, bool restOptional = false);

  /**
   * Check the method's parameters; return "" when valid, else a message that says what is
   * wrong and how to fix it.
   */
  virtual std::string ValidateParameters() { return std::string(); }

  /**
   * Check the control objects beyond what the base checks (both present, the same point
   * and cell counts, finite points). `deformed` may be null. Return "" or a message.
   */
  virtual std::string ValidateControl(vtkDataObject* rest, vtkDataObject* deformed);

  /**
   * Precompute whatever depends on the input geometry and the rest control (null for a
   * method without control ports). Return "" or a message; "aborted" when it stopped on
   * CheckAbort() (an empty output, no error).
   */
  virtual std::string Bind(vtkPointSet* input, vtkDataObject* rest);

  /**
   * Whether Bind depends on the input geometry (default) or only on the rest control and
   * the binding parameters (for example, a solver that factors a system of the control).
   */
  virtual bool BindDependsOnInput() const { return true; }

  /**
   * Names of point or cell arrays of the rest control whose values Bind reads (for
   * example per-wire radii): a change of their values binds again. Default none.
   */
  virtual std::vector<std::string> BindingControlArrays() const { return {}; }

  /**
   * Names of point arrays of the input whose values Bind reads (for example skinning
   * weights): part of the input's content fingerprint. Default none.
   */
  virtual std::vector<std::string> BindingInputArrays() const { return {}; }

  /**
   * A method whose bind depends on the input keeps its per-input results in a Binding of
   * its own (see the struct), made anew by every Bind and never modified after it: the
   * base class keeps one per block of a composite input and hands it back
   * (SetCurrentBinding) before that block is evaluated. A method that returns null keeps
   * one binding only: each block then binds again whenever another block was bound since.
   */
  virtual std::shared_ptr<Binding> GetCurrentBinding() const { return nullptr; }
  virtual void SetCurrentBinding(const std::shared_ptr<Binding>& binding) { (void)binding; }

  /**
   * During Bind: the bytes the bindings of the other blocks hold, so that a memory budget
   * covers their sum.
   */
  std::size_t GetBindingMemoryOfOtherBlocks() const;

  /**
   * For a method whose rest control may come from the input itself (SetControlPorts
   * with restOptional): called at every execution with `rest` holding port 1's control (or
   * null), which the method may replace by one made from the whole input: every block of
   * a composite input and, when `controller` is not null, every rank's piece (a collective
   * call: every rank calls it, whatever its piece holds). Return "" or a message.
   * Default: nothing changes.
   */
  virtual std::string ControlFromInput(vtkDataObject* input, vtkMultiProcessController* controller,
    vtkSmartPointer<vtkDataObject>& rest);

  /**
   * During RequestData: the controller to communicate with, or null when this execution
   * is serial (one piece, or one rank).
   */
  vtkMultiProcessController* GetParallelController() const { return this->ParallelController; }

  /**
   * Whether this execution is the identity, so that nothing is bound or evaluated.
   * Default: no deformed control connected.
   */
  virtual bool IsIdentity(vtkDataObject* rest, vtkDataObject* deformed);

  /**
   * Per-execution set-up that does not depend on each point (for example, build the map
   * from the parameters, or read the deformed control). Return "" or a message.
   */
  virtual std::string PrepareEvaluation(vtkDataObject* rest, vtkDataObject* deformed);

  /** Whether EvaluatePositions/EvaluateBoundPoints fill `jacobians`. */
  virtual bool HasAnalyticJacobian() const { return false; }

  /**
   * Whether EvaluateBoundPoints fills `jacobians` for the points of the bound input (from
   * what Bind stored), even where EvaluatePositions does not. Default HasAnalyticJacobian().
   */
  virtual bool HasBoundPointJacobian() const { return this->HasAnalyticJacobian(); }

  /**
   * Whether this execution needs J at the points of `input`: Jacobian Determinant on, or a
   * point array to carry through the map (normals, vectors, named geometric arrays). A Bind
   * may then store what J needs.
   */
  bool PointJacobiansNeeded(vtkPointSet* input) const;

  /**
   * Whether a kept binding still serves this execution's `input`: false (for example, it
   * lacks gradients that are now needed) binds again. Default true.
   */
  virtual bool BindingSuffices(const Binding* binding, vtkPointSet* input) const
  {
    (void)binding;
    (void)input;
    return true;
  }

  /**
   * Map `n` arbitrary positions. `in`, `out`: n x 3 doubles, interleaved. `jacobians`:
   * null, or n x 9 doubles, row-major per point (J(r, c) at [9 i + 3 r + c]); only filled
   * when HasAnalyticJacobian(). Called from several threads at once: must be const-safe.
   */
  virtual void EvaluatePositions(
    vtkIdType n, const double* in, double* out, double* jacobians) const = 0;

  /**
   * Map input points `first` .. `first + n - 1` of the bound input, whose positions are
   * `in`. Defaults to EvaluatePositions; methods with per-point bound data override it.
   */
  virtual void EvaluateBoundPoints(
    vtkIdType first, vtkIdType n, const double* in, double* out, double* jacobians) const;

  /**
   * Add method-specific point arrays (diagnostics) to a deformed output whose points are
   * those of the bound input, in order. Called after the points are mapped; default none.
   */
  virtual void AddOutputPointArrays(vtkPointSet* output) { (void)output; }

  /** Subclasses call this from the setters of parameters that Bind depends on. */
  void BindingParametersModified();

  /**
   * Subclasses call this during a long Bind with the fraction done (0 to 1): the progress
   * bar moves (the bind takes the first half of the progress range when it runs).
   */
  void UpdateBindProgress(double fraction);

  // --- Pipeline ---------------------------------------------------------------------
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ExecuteInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ComputeInputUpdateExtent(
    vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool ComputeDisplacement = false;
  bool ComputeJacobianDeterminant = false;
  bool TransformNormals = true;
  bool TransformVectors = true;
  double FiniteDifferenceStep = 1e-5;
  vtkIdType BindCount = 0;
  vtkIdType NumberOfInvertedPoints = 0;
  bool ComputeCellQuality = false;
  bool RefuseInvertedCells = false;
  vtkIdType NumberOfInvertedCells = 0;
  double MinimumCellVolumeRatio = 1.0;
  std::vector<std::string> GeometricVectorArrays;
  std::vector<std::string> GeometricNormalArrays;
  std::string ControlDataType;
  bool RestControlOptional = false;
  double ProgressOffset = 0.0; // where the evaluation's progress starts (after a bind)
  double ProgressBase = 0.0;   // the current block's share of the progress range
  double ProgressSpan = 1.0;
  double FiniteDifferenceLength = 1.0; // the whole input's bounding-box diagonal
  vtkTimeStamp BindingParametersTime;
  vtkMultiProcessController* Controller = nullptr;
  vtkMultiProcessController* ParallelController = nullptr; // this execution's, or null

private:
  vtkDeformationFilter(const vtkDeformationFilter&) = delete;
  void operator=(const vtkDeformationFilter&) = delete;

  struct Internals;
  Internals* Internal;

  struct Block;

  // RequestData inside Deform's thread scope (deform::WithDeformThreads).
  int ExecuteData(vtkInformation*, vtkInformationVector**, vtkInformationVector*);

  // Steps of RequestData.
  std::string CheckControl(vtkDataObject* rest, vtkDataObject* deformed);
  bool DeformBlock(const Block& block, vtkDataObject* rest, vtkDataObject* deformed, bool identity,
    bool& prepared);
  bool BindBlock(const Block& block, vtkPointSet* input, vtkDataObject* rest);
  bool MapPoints(vtkPointSet* input, vtkPointSet* output, bool identity);
  void MapCellArrays(vtkPointSet* input, vtkPointSet* output);
  void MeasureCells(vtkPointSet* input, vtkPointSet* output);
  std::vector<GeometricArray> CollectGeometricArrays(
    vtkDataSetAttributes* attributes, vtkIdType expectedTuples);
  void InstallGeometricArrays(
    const std::vector<GeometricArray>& arrays, vtkDataSetAttributes* output);
  void JacobiansOfPositions(
    vtkIdType n, const double* positions, double* jacobians, double step) const;
  void Fail(vtkPointSet* output, const std::string& message);
  std::string CurrentBlockLabel; // "block 3 ('wing'): " for a block of a composite input
};

#endif
