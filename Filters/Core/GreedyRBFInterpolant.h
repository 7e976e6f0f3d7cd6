// RBF interpolation of many constraints by greedy centre selection.
//
// T. C. S. Rendall and C. B. Allen, "Efficient mesh motion using radial basis functions
// with data reduction algorithms", J. Comput. Phys. 228 (2009) 6231-6249: instead of one
// centre per constraint (a dense k x k fit), start from a few centres and add the
// constraints the current interpolant fits worst, refitting, until every constraint is met
// within a tolerance. The interpolant is an RBFInterpolant (phi plus a linear polynomial)
// on the m selected centres; the memory is O(k) for the constraints plus the m x m fit,
// never k x k. The selection depends on the displacements, so it is made by Solve; a new
// Solve starts from the last selection (a dragged handle refits only if the new
// displacements need more centres).
//
// Where the rounds add centres: each adds up to Growth x m of the constraints with the
// largest error (at least InitialCentres), so the fits' cost sums to a small multiple of
// the last one's, m^3 / 3, and each round's error evaluation costs k x m kernel terms.
//
// Without Greedy, one fit is made on a farthest-point sample of MaximumCentres nodes: every
// node when there are no more (the exact dense fit, m = k). Solve reports its error the
// same way.
#ifndef deform_GreedyRBFInterpolant_h
#define deform_GreedyRBFInterpolant_h

#include "RBFInterpolant.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace deform
{
struct GreedyRBFOptions
{
  bool Greedy = true;              // false: one fit on MaximumCentres nodes (all if k is less)
  double Tolerance = 1e-4;         // the largest allowed error |d(x_i) - D_i|, in the nodes' units
  std::size_t InitialCentres = 64; // a farthest-point sample to start from
  std::size_t MaximumCentres = 5000; // at most RBFInterpolant::MaximumCentres
  double Growth = 0.5;               // a round adds up to Growth x m centres
  // Runs body(begin, end) over [0, n) in chunks, possibly in parallel; empty: serial.
  std::function<void(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body)>
    ParallelFor;
};

class GreedyRBFInterpolant
{
public:
  /**
   * The constraint nodes (k x 3), the kernel and the options. Checks the nodes
   * (RBFInterpolant::CheckCentres) and, without Greedy, makes the one fit. Returns "" or a
   * message.
   */
  std::string SetNodes(const Eigen::MatrixX3d& nodes, const RBFOptions& p,
    const GreedyRBFOptions& options, const std::function<void(double)>& progress = {});

  /**
   * Interpolate `displacements` (k x 3, row i for node i): select centres until the error
   * at every node is at most the tolerance, or MaximumCentres are used. progress(f) is
   * called after each round, and stop(), if given, before each round after the first (an
   * abort: see WasStopped). Returns "" or a message (a failed fit).
   */
  std::string Solve(const Eigen::MatrixX3d& displacements,
    const std::function<void(double)>& progress = {}, const std::function<bool()>& stop = {});

  /**
   * Whether the last Solve was stopped (stop() returned true before a round): the
   * interpolant is then the fit of the centres selected so far, and the next Solve goes on
   * from them.
   */
  bool WasStopped() const { return this->Stopped; }

  /** The tolerance of the next Solve (the nodes' units); no refit. */
  void SetTolerance(double tolerance) { this->Options.Tolerance = tolerance; }
  double GetTolerance() const { return this->Options.Tolerance; }
  bool IsGreedy() const { return this->Options.Greedy; }

  /** The interpolant on the selected centres (valid after Solve). */
  const RBFInterpolant& GetInterpolant() const { return this->Interpolant; }
  /** Row indices of the nodes used as centres. */
  const std::vector<Eigen::Index>& GetSelected() const { return this->Selected; }
  /** The largest error |d(x_i) - D_i| over the nodes after the last Solve. */
  double GetMaximumError() const { return this->MaximumError; }
  /** Whether the last Solve met the tolerance. */
  bool ReachedTolerance() const { return this->MaximumError <= this->Options.Tolerance; }
  /**
   * Why the last Solve may have stopped short of the tolerance: true when MaximumCentres
   * were used (greedy), or when they were a sample of more nodes (not greedy); false when
   * only centres missed it (Smoothing > 0: more centres cannot help).
   */
  bool StoppedAtMaximum() const { return this->AtMaximum; }
  std::size_t GetNumberOfNodes() const { return static_cast<std::size_t>(this->Nodes.rows()); }

  /** As RBFInterpolant::MapPoints. */
  void MapPoints(std::size_t n, const double* in, double* out, double* jacobians) const
  {
    this->Interpolant.MapPoints(n, in, out, jacobians);
  }

  /** Errors |d(x_i) - D_i| at every node for the current interpolant (k). */
  Eigen::VectorXd NodeErrors(const Eigen::MatrixX3d& displacements) const;

private:
  std::string FitSelection(const std::function<void(double)>& progress);

  Eigen::MatrixX3d Nodes;
  RBFOptions Parameters;
  GreedyRBFOptions Options;
  RBFInterpolant Interpolant;
  std::vector<Eigen::Index> Selected;
  std::size_t FittedCount = 0; // how many of Selected the interpolant is fitted on
  double MaximumError = 0.0;
  bool AtMaximum = false;
  bool Stopped = false;
};
} // namespace deform

#endif
