// Sparse Cholesky: CHOLMOD's factor, or Eigen's simplicial one (see the header).
#include "SparseCholesky.h"

#include <Eigen/SparseCholesky>

#ifdef DEFORM_HAS_CHOLMOD
#include <cholmod.h>
#include <dlfcn.h>
#endif

#include <new>
#include <stdexcept>

namespace deform
{
#ifdef DEFORM_HAS_CHOLMOD
namespace
{
// A CHOLMOD workspace that reports nothing itself (the callers turn failures into
// messages) and orders with AMD alone (deterministic, and the analysis stays cheap).
struct Common
{
  cholmod_common C;
  Common()
  {
    cholmod_start(&this->C);
    this->C.print = 0;
    this->C.error_handler = nullptr;
    this->C.supernodal = CHOLMOD_AUTO; // supernodal where flops / nnz(L) >= 40
    this->C.nmethods = 1;
    this->C.method[0].ordering = CHOLMOD_AMD;
    this->C.postorder = 1;
    this->C.final_ll = 1; // LL^T also when simplicial: an indefinite matrix fails to factor
  }
  ~Common() { cholmod_finish(&this->C); }
  Common(const Common&) = delete;
  Common& operator=(const Common&) = delete;
};

// A read-only CHOLMOD view of a compressed Eigen matrix's lower triangle.
cholmod_sparse View(const Eigen::SparseMatrix<double>& a)
{
  if (!a.isCompressed())
  {
    throw std::invalid_argument("SparseCholesky: the matrix must be compressed");
  }
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(a.rows());
  s.ncol = static_cast<size_t>(a.cols());
  s.nzmax = static_cast<size_t>(a.nonZeros());
  s.p = const_cast<int*>(a.outerIndexPtr());
  s.i = const_cast<int*>(a.innerIndexPtr());
  s.x = const_cast<double*>(a.valuePtr());
  s.stype = -1; // the lower triangle
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}
} // namespace

#endif

namespace
{
// Eigen's simplicial factor: the fallback, and a choice where CHOLMOD exists (comparisons).
struct EigenFactor
{
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> Solver;
  bool Analyzed = false;
};
} // namespace

struct SparseCholesky::Internals
{
  bool UseCholmod = false;
  bool Factored = false;
  EigenFactor Eigen;
#ifdef DEFORM_HAS_CHOLMOD
  std::unique_ptr<Common> Workspace;
  cholmod_factor* Factor = nullptr;
  ~Internals()
  {
    if (this->Factor)
    {
      cholmod_free_factor(&this->Factor, &this->Workspace->C);
    }
  }
#endif
};

SparseCholesky::SparseCholesky(bool preferCholmod)
  : Impl(new Internals)
{
#ifdef DEFORM_HAS_CHOLMOD
  this->Impl->UseCholmod = preferCholmod;
  if (preferCholmod)
  {
    this->Impl->Workspace.reset(new Common);
  }
#else
  (void)preferCholmod;
#endif
}

SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::HasCholmod()
{
#ifdef DEFORM_HAS_CHOLMOD
  return true;
#else
  return false;
#endif
}

const char* SparseCholesky::Backend()
{
  return HasCholmod() ? "CHOLMOD" : "Eigen SimplicialLDLT";
}

const char* SparseCholesky::BackendInUse() const
{
  return this->Impl->UseCholmod ? "CHOLMOD" : "Eigen SimplicialLDLT";
}

bool SparseCholesky::ThreadedBLAS()
{
#ifdef DEFORM_HAS_CHOLMOD
  // OpenBLAS's thread count, read (never set: it is the process's) where OpenBLAS is the
  // BLAS; another BLAS is taken as single-threaded.
  using Getter = int (*)();
  static const Getter get =
    reinterpret_cast<Getter>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  return get && get() > 1;
#else
  return false;
#endif
}

void SparseCholesky::Analyze(const Eigen::SparseMatrix<double>& lower)
{
  Internals& d = *this->Impl;
  d.Factored = false;
#ifdef DEFORM_HAS_CHOLMOD
  if (d.UseCholmod)
  {
    if (d.Factor)
    {
      cholmod_free_factor(&d.Factor, &d.Workspace->C);
    }
    cholmod_sparse a = View(lower);
    d.Factor = cholmod_analyze(&a, &d.Workspace->C);
    if (!d.Factor && d.Workspace->C.status == CHOLMOD_OUT_OF_MEMORY)
    {
      throw std::bad_alloc();
    }
    return; // otherwise (a matrix too large for int indices, say) Factorize says false
  }
#endif
  d.Eigen.Solver.analyzePattern(lower);
  d.Eigen.Analyzed = true;
}

bool SparseCholesky::Factorize(const Eigen::SparseMatrix<double>& lower)
{
  Internals& d = *this->Impl;
  d.Factored = false;
#ifdef DEFORM_HAS_CHOLMOD
  if (d.UseCholmod)
  {
    if (!d.Factor)
    {
      return false;
    }
    cholmod_sparse a = View(lower);
    cholmod_common& c = d.Workspace->C;
    const int ok = cholmod_factorize(&a, d.Factor, &c);
    if (c.status == CHOLMOD_OUT_OF_MEMORY)
    {
      throw std::bad_alloc();
    }
    d.Factored = ok && c.status == CHOLMOD_OK && d.Factor->minor == d.Factor->n;
    return d.Factored;
  }
#endif
  if (!d.Eigen.Analyzed)
  {
    return false;
  }
  d.Eigen.Solver.factorize(lower);
  d.Factored =
    d.Eigen.Solver.info() == Eigen::Success && (d.Eigen.Solver.vectorD().array() > 0.0).all();
  return d.Factored;
}

Eigen::MatrixXd SparseCholesky::Solve(const Eigen::MatrixXd& b) const
{
  const Internals& d = *this->Impl;
#ifdef DEFORM_HAS_CHOLMOD
  if (d.UseCholmod)
  {
    if (!d.Factored || b.rows() != static_cast<Eigen::Index>(d.Factor->n))
    {
      throw std::logic_error("SparseCholesky::Solve without a factor of that size");
    }
    Eigen::MatrixXd x(b.rows(), b.cols());
    if (b.size() == 0)
    {
      return x;
    }
    // A workspace per call: concurrent solves with one factor share nothing but the factor.
    Common local;
    cholmod_dense rhs{};
    rhs.nrow = static_cast<size_t>(b.rows());
    rhs.ncol = static_cast<size_t>(b.cols());
    rhs.nzmax = rhs.nrow * rhs.ncol;
    rhs.d = rhs.nrow;
    rhs.x = const_cast<double*>(b.data());
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* solution = cholmod_solve(CHOLMOD_A, d.Factor, &rhs, &local.C);
    if (!solution)
    {
      throw std::bad_alloc();
    }
    x = Eigen::Map<const Eigen::MatrixXd>(
      static_cast<const double*>(solution->x), b.rows(), b.cols());
    cholmod_free_dense(&solution, &local.C);
    return x;
  }
#endif
  if (!d.Factored || b.rows() != d.Eigen.Solver.rows())
  {
    throw std::logic_error("SparseCholesky::Solve without a factor of that size");
  }
  return d.Eigen.Solver.solve(b);
}

bool SparseCholesky::Compute(const Eigen::SparseMatrix<double>& lower)
{
  this->Analyze(lower);
  return this->Factorize(lower);
}

Eigen::VectorXd SparseCholesky::Solve(const Eigen::VectorXd& b) const
{
  return this->Solve(Eigen::MatrixXd(b)).col(0);
}
} // namespace deform
