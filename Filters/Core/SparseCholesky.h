// The sparse Cholesky factorisation of Deform's symmetric positive definite systems (the
// biharmonic and harmonic energies of SkinningWeights.h and of harmonic cage coordinates).
//
// With CHOLMOD (SuiteSparse; Debian's libsuitesparse-dev, found at configure time, see
// DEFORM_USE_CHOLMOD): its LL^T with AMD ordering, supernodal where CHOLMOD's own rule finds
// it pays (Y. Chen, T. A. Davis, W. W. Hager and S. Rajamanickam, "Algorithm 887: CHOLMOD,
// supernodal sparse Cholesky factorization and update/downdate", ACM TOMS 35(3), 2008):
// the dense supernode blocks run in the BLAS. Measured on the 17k-node biharmonic system of
// 88k tetrahedra (2 cores): factored in 0.29 s where Eigen's simplicial LDL^T takes 4.95 s,
// 10 right-hand sides solved in 25 ms against 211 ms. Without CHOLMOD: Eigen's
// SimplicialLDLT with AMD ordering, the same interface.
// (Licences: CHOLMOD's Supernodal module is GPL-2.0-or-later; see README.md, Licence.)
//
// Analyze() orders the matrix and builds the symbolic factor; Factorize() then takes that
// matrix or any other with the same pattern (entries may be zero): a new numeric factor on
// the same ordering. Failures to factor return false; only running out of memory throws
// (std::bad_alloc), which the callers turn into messages.
#ifndef deform_SparseCholesky_h
#define deform_SparseCholesky_h

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace deform
{
class SparseCholesky
{
public:
  /// CHOLMOD where the build has it, unless preferCholmod is false (Eigen's factor, for
  /// comparisons and tests of both in one build).
  explicit SparseCholesky(bool preferCholmod = true);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// The ordering and the symbolic factor of the n x n `lower` (its lower triangle is read).
  void Analyze(const Eigen::SparseMatrix<double>& lower);
  /// The numeric factor of `lower`, whose pattern is that of the last Analyze (entries
  /// may be zero). False if the matrix is not (numerically) positive definite.
  bool Factorize(const Eigen::SparseMatrix<double>& lower);
  /// Analyze then Factorize.
  bool Compute(const Eigen::SparseMatrix<double>& lower);
  /// x = A^-1 b for the n x k `b` (k right-hand sides at once). Needs a successful
  /// Factorize; thread-safe for concurrent solves with the same factor.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& b) const;
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;
  /// Whether this build has CHOLMOD.
  static bool HasCholmod();
  /// What a default-constructed factor uses: "CHOLMOD" or "Eigen SimplicialLDLT".
  static const char* Backend();
  /// What this one uses.
  const char* BackendInUse() const;
  /// Whether factorisations run on a multithreaded BLAS (CHOLMOD with OpenBLAS and more
  /// than one OpenBLAS thread, as by default): concurrent factorisations then compete for
  /// the same BLAS threads, so callers factor one system at a time.
  static bool ThreadedBLAS();

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};
} // namespace deform

#endif
