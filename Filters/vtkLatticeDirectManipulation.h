/**
 * @class   vtkLatticeDirectManipulation
 * @brief   Moves a free-form deformation lattice so that chosen points reach targets.
 *
 * W. M. Hsu, J. F. Hughes and H. Kaufman, "Direct manipulation of free-form
 * deformations", SIGGRAPH 1992. Instead of dragging control points, the user picks points
 * of the shape (constraints, port 1, at their rest positions) and says where they must go
 * (targets, port 2: the same number of points, in the same order). With B the lattice's
 * weight matrix at the constraints (B(q, ijk) = b_i(s_q) b_j(t_q) b_k(u_q)), the
 * control point displacements are the pseudo-inverse solution
 *
 *     D = B^+ (targets - constraints),
 *
 * the smallest change of the lattice that moves every constraint onto its target when they
 * are consistent, the least-squares compromise otherwise (two constraints at one point
 * with different targets go to the mean). The output is the deformed lattice, P + D: feed
 * it to vtkLatticeDeformation's port 2 (with the same rest lattice on port 1 and the same
 * Basis, Degree, BSplineBorder and OutsidePolicy) to deform the shape. Those settings
 * travel in the output's field array "LatticeBasisSettings" (8 ints: basis S T U, degree
 * S T U, border, outside policy), and vtkLatticeDeformation warns when its own differ.
 *
 * Port 0 is the rest lattice: a vtkStructuredGrid such as vtkLatticeBuilder's output, or
 * any regular parallelepiped structured grid. Its frame comes from the field arrays
 * "LatticeOrigin" and "LatticeAxes" when present (checked against the points), else from
 * its corner points (deform::ValidateLatticeFrame); every control point must sit on its
 * regular position.
 *
 * Output: a vtkStructuredGrid of the same dimensions, the deformed control points, the
 * rest frame's field arrays LatticeOrigin and LatticeAxes, and the field arrays
 * ConstraintRMSResidual and ConstraintMaxResidual (root mean square and largest distance
 * of a moved constraint from its target: zero when all are met) and ConstraintRank (the
 * numerical rank of B: below the number of constraints for duplicate or dependent ones).
 * Nothing else of the inputs is passed.
 *
 * Errors (an error message, then an empty output): a rest lattice that is not a
 * structured grid or not regular, invalid Basis/Degree, no constraints, different numbers
 * of constraints and targets, and, with OutsidePolicy UNCHANGED, constraints outside the
 * lattice (where it has no influence). The solve is dense, O(Q N min(Q, N)) for Q
 * constraints and N control points: fine up to a few thousand of each. In distributed
 * runs every rank requests and solves the whole inputs.
 */

#ifndef vtkLatticeDirectManipulation_h
#define vtkLatticeDirectManipulation_h

#include "DeformFiltersModule.h"   // for export macro
#include "vtkLatticeDeformation.h" // for the basis, border and outside constants
#include "vtkStructuredGridAlgorithm.h"

class DEFORMFILTERS_EXPORT vtkLatticeDirectManipulation : public vtkStructuredGridAlgorithm
{
public:
  static vtkLatticeDirectManipulation* New();
  vtkTypeMacro(vtkLatticeDirectManipulation, vtkStructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // vtkLatticeDeformation's constants, whose settings these must match.
  enum BasisType
  {
    BERNSTEIN = vtkLatticeDeformation::BERNSTEIN,
    BSPLINE = vtkLatticeDeformation::BSPLINE,
    TRILINEAR = vtkLatticeDeformation::TRILINEAR
  };
  enum OutsidePolicyType
  {
    UNCHANGED = vtkLatticeDeformation::UNCHANGED,
    CONTINUED = vtkLatticeDeformation::CONTINUED
  };
  enum BSplineBorderType
  {
    EXTRAPOLATED = vtkLatticeDeformation::EXTRAPOLATED,
    ZERO = vtkLatticeDeformation::ZERO
  };

  ///@{
  /**
   * The basis along S, T and U (BERNSTEIN, BSPLINE or TRILINEAR). Default B-spline. Must
   * match the deformation filter's.
   */
  vtkSetVector3Macro(Basis, int);
  vtkGetVector3Macro(Basis, int);
  /** The same basis on all three axes. */
  void SetAllBases(int basis) { this->SetBasis(basis, basis, basis); }
  void SetBasisToBernstein() { this->SetAllBases(BERNSTEIN); }
  void SetBasisToBSpline() { this->SetAllBases(BSPLINE); }
  void SetBasisToTrilinear() { this->SetAllBases(TRILINEAR); }
  ///@}

  ///@{
  /** B-spline degree per axis, 1 to 5. Default 3 (cubic). */
  vtkSetVector3Macro(Degree, int);
  vtkGetVector3Macro(Degree, int);
  void SetAllDegrees(int degree) { this->SetDegree(degree, degree, degree); }
  ///@}

  ///@{
  /** Points outside the lattice: UNCHANGED (default) or CONTINUED. */
  vtkSetClampMacro(OutsidePolicy, int, UNCHANGED, CONTINUED);
  vtkGetMacro(OutsidePolicy, int);

  /**
   * B-splines' nodes beyond the lattice: EXTRAPOLATED (default) or ZERO; as
   * vtkLatticeDeformation's BSplineBorder, which must match.
   */
  vtkSetClampMacro(BSplineBorder, int, EXTRAPOLATED, ZERO);
  vtkGetMacro(BSplineBorder, int);
  ///@}

  /** Convenience: port 1 and port 2. */
  void SetConstraintsConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetTargetsConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

protected:
  vtkLatticeDirectManipulation();
  ~vtkLatticeDirectManipulation() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  int Basis[3] = { BSPLINE, BSPLINE, BSPLINE };
  int Degree[3] = { 3, 3, 3 };
  int OutsidePolicy = UNCHANGED;
  int BSplineBorder = EXTRAPOLATED;

private:
  vtkLatticeDirectManipulation(const vtkLatticeDirectManipulation&) = delete;
  void operator=(const vtkLatticeDirectManipulation&) = delete;
};

#endif
