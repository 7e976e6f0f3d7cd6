/**
 * @class   vtkLatticeBuilder
 * @brief   Builds the rest lattice of a free-form deformation around a dataset: a regular
 *          parallelepiped grid of control points.
 *
 * T. W. Sederberg and S. R. Parry, "Free-form deformation of solid geometric models",
 * SIGGRAPH 1986: the lattice is a parallelepiped frame with origin o and edges S, T, U
 * holding (l+1) x (m+1) x (n+1) control points P_ijk = o + (i/l) S + (j/m) T + (k/n) U.
 * The output is that lattice in its rest pose, as vtkLatticeDeformation (port 1) and
 * vtkLatticeDirectManipulation (port 0) take it: a vtkStructuredGrid of dimensions
 * Resolution (points in VTK's order, i fastest; double precision), with the field arrays
 * "LatticeOrigin" (1 tuple: o) and "LatticeAxes" (3 tuples: S, T, U). Nothing of the input
 * is passed.
 *
 * The frame, in order of precedence:
 *
 * - UseBox on: a box placed by hand. The box is the transform
 *   M = Translate(BoxPosition) RotateZ(BoxRotation[2]) RotateX(BoxRotation[0])
 *   RotateY(BoxRotation[1]) Scale(BoxScale) (ParaView's Transform convention, angles in
 *   degrees) applied to the input's bounding box (BoxRelativeToInput on, the default:
 *   identity values give the bounding box itself; ParaView's interactive box widget
 *   edits exactly these values) or to the unit cube [0, 1]^3 (BoxRelativeToInput off:
 *   BoxPosition is then the corner o and BoxScale the edge lengths). Padding is not applied.
 * - Frame AXIS_ALIGNED (default): the bounding box of the input's points.
 * - Frame ORIENTED: the principal axes of the input's points (eigenvectors of their
 *   covariance; S along the largest variance, U = S x T so the frame is right-handed),
 *   spanning the points' projections: a tighter box for elongated, tilted shapes.
 *
 * Without a box each side is moved out by Padding times the extent along that axis, so
 * that every input point is strictly inside. A flat or linear input (an axis of zero
 * extent: below 1e-6 of the diagonal) gets 0.05 of the bounding diagonal on both sides of
 * that axis instead, so the frame always spans a volume (also for the box's reference
 * bounds). Composite inputs use the points of all their datasets. In distributed runs the
 * bounds, mean and covariance are reduced over the ranks, so every rank builds the same
 * lattice.
 *
 * Errors (an error message, then an empty output): no input points, a Resolution below 2,
 * all points at one place, or a degenerate box (a zero scale).
 */

#ifndef vtkLatticeBuilder_h
#define vtkLatticeBuilder_h

#include "DeformFiltersModule.h" // for export macro
#include "vtkStructuredGridAlgorithm.h"

class vtkMultiProcessController;

class DEFORMFILTERS_EXPORT vtkLatticeBuilder : public vtkStructuredGridAlgorithm
{
public:
  static vtkLatticeBuilder* New();
  vtkTypeMacro(vtkLatticeBuilder, vtkStructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum FrameType
  {
    AXIS_ALIGNED = 0,
    ORIENTED = 1
  };

  ///@{
  /**
   * Control points per axis (l+1, m+1, n+1), each at least 2. Default (4, 4, 4).
   */
  vtkSetVector3Macro(Resolution, int);
  vtkGetVector3Macro(Resolution, int);
  ///@}

  ///@{
  /**
   * Margin added on each side, as a fraction of the extent along that axis. Default 0.05.
   * Not used with UseBox.
   */
  vtkSetClampMacro(Padding, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Padding, double);
  ///@}

  ///@{
  /**
   * AXIS_ALIGNED (default): the bounding box; ORIENTED: the principal axes of the points.
   * Not used with UseBox.
   */
  vtkSetClampMacro(Frame, int, AXIS_ALIGNED, ORIENTED);
  vtkGetMacro(Frame, int);
  void SetFrameToAxisAligned() { this->SetFrame(AXIS_ALIGNED); }
  void SetFrameToOriented() { this->SetFrame(ORIENTED); }
  const char* GetFrameAsString() const;
  ///@}

  ///@{
  /**
   * Place the lattice by hand with BoxPosition, BoxRotation and BoxScale. Default off.
   */
  vtkSetMacro(UseBox, bool);
  vtkGetMacro(UseBox, bool);
  vtkBooleanMacro(UseBox, bool);
  ///@}

  ///@{
  /**
   * The box transform: translation, rotation angles in degrees (applied in the order Z,
   * X, Y, as vtkTransform's RotateZ, RotateX, RotateY) and scale factors. Defaults
   * (0, 0, 0), (0, 0, 0), (1, 1, 1).
   */
  vtkSetVector3Macro(BoxPosition, double);
  vtkGetVector3Macro(BoxPosition, double);
  vtkSetVector3Macro(BoxRotation, double);
  vtkGetVector3Macro(BoxRotation, double);
  vtkSetVector3Macro(BoxScale, double);
  vtkGetVector3Macro(BoxScale, double);
  ///@}

  ///@{
  /**
   * The box transform applies to the input's bounding box (on, default) or to the unit
   * cube [0, 1]^3 (off).
   */
  vtkSetMacro(BoxRelativeToInput, bool);
  vtkGetMacro(BoxRelativeToInput, bool);
  vtkBooleanMacro(BoxRelativeToInput, bool);
  ///@}

  ///@{
  /**
   * The controller used in distributed runs (default: the global controller): when the
   * pipeline asks for one piece of several, bounds and principal axes are reduced over
   * every rank's piece, so every rank builds the lattice of the whole dataset.
   */
  virtual void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkLatticeBuilder();
  ~vtkLatticeBuilder() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  int Resolution[3] = { 4, 4, 4 };
  double Padding = 0.05;
  int Frame = AXIS_ALIGNED;
  bool UseBox = false;
  double BoxPosition[3] = { 0, 0, 0 };
  double BoxRotation[3] = { 0, 0, 0 };
  double BoxScale[3] = { 1, 1, 1 };
  bool BoxRelativeToInput = true;
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkLatticeBuilder(const vtkLatticeBuilder&) = delete;
  void operator=(const vtkLatticeBuilder&) = delete;
};

#endif
