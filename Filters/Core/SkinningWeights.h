// Skinning weights on a tetrahedral mesh: harmonic, biharmonic and bounded biharmonic.
//
// A. Jacobson, I. Baran, J. Popovic and O. Sorkine, "Bounded Biharmonic Weights for
// Real-Time Deformation", SIGGRAPH 2011, section 3 (the optimisation problem and its
// discretisation; equation numbers are not quoted here because they could not be checked
// against the paper while writing this). For each handle j the weight function w_j
// minimises the Laplacian energy
//
//   (1/2) sum_j integral (Delta w_j)^2 dV
//
// subject to w_j|H_k = delta_jk, w_j linear on cage faces and, for the *bounded* weights,
// 0 <= w_j <= 1; partition of unity is not imposed in the solve: as the paper suggests the
// handles are solved independently and the weights normalised afterwards. Discretised with
// P1 elements (TetrahedralFEM.h) the energy is w_j^T Q w_j with Q = K M^-1 K (K: stiffness,
// M: lumped mass; the paper's quadratic form "L M^-1 L" with natural boundary conditions).
//
// Methods:
//   Harmonic           min w^T K w, w = bc on the constrained nodes (linear solve).
//   Biharmonic         min w^T Q w, w = bc (Botsch and Kobbelt 2004; linear solve,
//                      weights may leave [0, 1]).
//   BoundedBiharmonic  min w^T Q w, w = bc, 0 <= w <= 1, per handle; then every row is
//                      clamped to [0, 1] (within the tolerance) and divided by its sum.
//
// The bounded problem is solved per handle by a primal-dual active-set method (the
// strategy of libigl's active_set: fix the violated bounds, release those whose Lagrange
// multiplier has the wrong sign, re-solve) started from the unconstrained biharmonic
// solution. What is factored when (SparseCholesky.h: CHOLMOD's supernodal factor where the
// build has CHOLMOD, Eigen's simplicial one otherwise):
//   - Q_II (the free-free block of Q) is factored ONCE and gives the unconstrained solution
//     of every handle, which is also the first iterate;
//   - every change of a handle's active set needs the reduced matrix Q_FF (F: the nodes not
//     at a bound) ordered and factored again (a handle whose unconstrained solution already
//     lies in [0, 1] needs none). Reusing one factor across the changes instead was
//     measured and loses here: conjugate gradients on Q_FF preconditioned by the previous
//     factor take 0.6-0.8 iterations per changed node, each a solve, and with CHOLMOD a
//     solve costs about 1/40 of a new analysis and factor (17k nodes), so past ~50 changed
//     nodes refactoring is cheaper, and the changes run in the hundreds (issue 17's note).
// It stops when the active set no longer changes (KKT conditions hold to the tolerance:
// no free node outside [-tol, 1 + tol] and no multiplier of the wrong sign beyond
// tol * max|Q_ii|) or after MaximumIterations re-solves, and reports per handle.
// Handles run in parallel on plain std::threads, except where the factorisations run on a
// multithreaded BLAS (SparseCholesky::ThreadedBLAS: CHOLMOD on OpenBLAS's threads): there
// one handle at a time, each factorisation on the BLAS's threads, since concurrent ones
// queue for them (on 2 cores: 47 s one at a time against 75 s two at a time, 88k
// tetrahedra and 10 handles; with OPENBLAS_NUM_THREADS=1 the handles run in parallel, 36 s).
#ifndef deform_SkinningWeights_h
#define deform_SkinningWeights_h

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <string>
#include <vector>

namespace deform
{
enum class SkinningWeightMethod
{
  BoundedBiharmonic = 0,
  Biharmonic = 1,
  Harmonic = 2
};

struct SkinningWeightOptions
{
  SkinningWeightMethod Method = SkinningWeightMethod::BoundedBiharmonic;
  /// Bound tolerance (weights are in [0, 1]) and, relative to max|Q_ii|, the multiplier
  /// tolerance of the active set.
  double Tolerance = 1e-6;
  /// Active-set re-solves per handle at most (BoundedBiharmonic).
  int MaximumIterations = 100;
  /// Worker threads for the handles (0: std::thread::hardware_concurrency()); one where
  /// the factorisations run on a multithreaded BLAS (see above).
  int Threads = 0;
  /// Called from the calling thread with the fraction done; return false to abort.
  std::function<bool(double)> Progress;
};

struct SkinningWeightReport
{
  /// Per handle: active-set re-solves (0: the unconstrained solution was feasible).
  std::vector<int> Iterations;
  /// Per handle: nodes whose weight is outside [-tol, 1 + tol] in the solver's final
  /// iterate (before clamping and normalisation; always 0 when converged).
  std::vector<int> ViolatedBounds;
  /// Per handle: the KKT residual of the final iterate: the largest of the bound
  /// violation, the wrong-sign multiplier / max|Q_ii|, and the relative residual of the
  /// linear solve.
  std::vector<double> Residual;
  /// Per handle: whether the active set settled within MaximumIterations.
  std::vector<char> Converged;
  /// Largest |row sum - 1| before normalisation (BoundedBiharmonic), or after (others).
  double PartitionError = 0.0;
  /// Number of sparse factorisations done in all.
  int Factorizations = 0;
  bool AllConverged() const
  {
    for (char c : this->Converged)
    {
      if (!c)
      {
        return false;
      }
    }
    return true;
  }
};

/**
 * Solves for the weights of m handles.
 *
 * nodes:       N x 3 mesh node positions.
 * tets:        T x 4 node indices.
 * constrained: the distinct nodes with prescribed weights (b of them).
 * values:      b x m, the prescribed weights (row i: node constrained[i]); rows should sum
 *              to 1 (handle j's own nodes 1 in column j, cage-face nodes the barycentric
 *              combination of their cage vertices).
 * weights:     N x m output (nodes no tetrahedron uses get 0).
 * Returns "" or a message: bad indices, a constrained node given twice, a connected part
 * of the mesh that no constrained node touches (its weights would be undetermined), a
 * failed factorisation, or an abort.
 */
std::string SolveSkinningWeights(const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets,
  const std::vector<int>& constrained, const Eigen::MatrixXd& values,
  const SkinningWeightOptions& options, Eigen::MatrixXd& weights, SkinningWeightReport& report);

/**
 * The bound-constrained QP of one handle, min 1/2 x^T A x + q^T x subject to 0 <= x <= 1, by
 * the active-set method above. a: n x n symmetric positive definite (the lower triangle is
 * read); q: n; x: n, on entry the unconstrained minimiser -A^-1 q, on return the solution.
 * Returns "" or a message; iterations/violated/residual/converged as in the report.
 */
std::string SolveBoundedQuadratic(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& q,
  const SkinningWeightOptions& options, Eigen::VectorXd& x, int& iterations, int& violated,
  double& residual, bool& converged);

/**
 * Keeps the k largest weights of every row, sets the others to 0 and renormalises the row
 * (k <= 0 or k >= m: nothing changes). Returns the largest absolute change of one weight.
 */
double KeepLargestWeights(Eigen::MatrixXd& weights, int k);
} // namespace deform

#endif
