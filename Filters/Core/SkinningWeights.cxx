// Harmonic, biharmonic and bounded biharmonic weights (see the header).
#include "SkinningWeights.h"

#include "SparseCholesky.h"
#include "TetrahedralFEM.h"

#include <Eigen/SparseCore>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <new>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>

namespace deform
{
namespace
{
using SpMat = Eigen::SparseMatrix<double>;

int FindRoot(std::vector<int>& parent, int i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// The lower triangle of the rows/columns `keep` of the symmetric a (pos[i]: the new index of
// i, or -1 to drop it).
SpMat SelectLower(const SpMat& a, const std::vector<int>& pos, int size)
{
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(a.nonZeros() / 2 + size));
  for (int c = 0; c < a.outerSize(); ++c)
  {
    const int pc = pos[c];
    if (pc < 0)
    {
      continue;
    }
    for (SpMat::InnerIterator it(a, c); it; ++it)
    {
      const int pr = pos[it.row()];
      if (pr >= pc)
      {
        entries.emplace_back(pr, pc, it.value());
      }
    }
  }
  SpMat s(size, size);
  s.setFromTriplets(entries.begin(), entries.end());
  return s;
}

// State of one node in the active set.
enum : char
{
  Free = 0,
  AtLower = 1,
  AtUpper = 2
};

struct HandleResult
{
  int Iterations = 0;
  int Violated = 0;
  double Residual = 0.0;
  bool Converged = true;
  int Factorizations = 0;
  std::string Error;
};

// What the active set needs of a QP min 1/2 x^T A x + q^T x over n variables:
// - Solve(state, x): the minimiser with the variables of state AtLower/AtUpper fixed at 0/1
//   (x is overwritten; returns "" or an error);
// - Gradient(x): A x + q.
struct BoundedProblem
{
  int Size = 0;
  double DiagScale = 1.0; // max |A_ii|, the scale of the multipliers
  std::function<std::string(const std::vector<char>&, Eigen::Ref<Eigen::VectorXd>)> Solve;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> Gradient;
  /// Factorisations Solve has done (shared by the copies of the problem).
  std::shared_ptr<int> Factorizations = std::make_shared<int>(0);
};

// The primal-dual active-set iteration from x (the unconstrained minimiser; overwritten
// with the solution): violated bounds join the active set, active variables whose
// multiplier has the wrong sign leave it, until nothing changes.
HandleResult SolveBounded(const BoundedProblem& problem, const SkinningWeightOptions& options,
  const std::atomic<bool>& abort, Eigen::Ref<Eigen::VectorXd> x)
{
  HandleResult result;
  const int n = problem.Size;
  const double tol = options.Tolerance;
  const double tolG = options.Tolerance * problem.DiagScale;
  std::vector<char> state(n, Free);
  int changes = 0;
  for (int i = 0; i < n; ++i)
  {
    if (x[i] < -tol)
    {
      state[i] = AtLower;
      ++changes;
    }
    else if (x[i] > 1.0 + tol)
    {
      state[i] = AtUpper;
      ++changes;
    }
  }
  Eigen::VectorXd g;
  for (int it = 0; changes > 0; ++it)
  {
    if (it >= options.MaximumIterations)
    {
      result.Converged = false;
      break;
    }
    if (abort.load())
    {
      result.Error = "aborted";
      return result;
    }
    result.Error = problem.Solve(state, x);
    result.Factorizations = *problem.Factorizations;
    if (!result.Error.empty())
    {
      return result;
    }
    ++result.Iterations;
    g = problem.Gradient(x);
    changes = 0;
    for (int i = 0; i < n; ++i)
    {
      if (state[i] == Free)
      {
        if (x[i] < -tol)
        {
          state[i] = AtLower;
          ++changes;
        }
        else if (x[i] > 1.0 + tol)
        {
          state[i] = AtUpper;
          ++changes;
        }
      }
      else if ((state[i] == AtLower && g[i] < -tolG) || (state[i] == AtUpper && g[i] > tolG))
      {
        state[i] = Free;
        ++changes;
      }
    }
  }
  // The KKT residual of the final iterate.
  if (g.size() != n)
  {
    g = problem.Gradient(x);
  }
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const double bound = std::max(-x[i], x[i] - 1.0);
    if (bound > tol)
    {
      ++result.Violated;
    }
    worst = std::max(worst, bound);
    double dual = 0.0;
    if (state[i] == Free)
    {
      dual = std::abs(g[i]);
    }
    else if (state[i] == AtLower)
    {
      dual = std::max(0.0, -g[i]);
    }
    else
    {
      dual = std::max(0.0, g[i]);
    }
    worst = std::max(worst, dual / problem.DiagScale);
  }
  result.Residual = worst;
  return result;
}

// A bounded problem on an explicit matrix (both triangles stored): reduced systems by
// selection and SparseCholesky.
BoundedProblem ExplicitProblem(const SpMat& a, const Eigen::VectorXd& q)
{
  BoundedProblem p;
  p.Size = static_cast<int>(a.rows());
  double scale = 0.0;
  for (int i = 0; i < p.Size; ++i)
  {
    scale = std::max(scale, std::abs(a.coeff(i, i)));
  }
  p.DiagScale = scale > 0.0 ? scale : 1.0;
  p.Gradient = [&a, &q](const Eigen::VectorXd& x) { return Eigen::VectorXd(a * x + q); };
  p.Solve = [&a, &q, count = p.Factorizations](
              const std::vector<char>& state, Eigen::Ref<Eigen::VectorXd> x) -> std::string
  {
    const int n = static_cast<int>(a.rows());
    std::vector<int> pos(n);
    int numFree = 0;
    for (int i = 0; i < n; ++i)
    {
      pos[i] = state[i] == Free ? numFree++ : -1;
    }
    Eigen::VectorXd rhs(numFree);
    for (int i = 0; i < n; ++i)
    {
      if (pos[i] >= 0)
      {
        rhs[pos[i]] = -q[i];
      }
    }
    for (int c = 0; c < n; ++c)
    {
      if (state[c] != AtUpper)
      {
        continue;
      }
      for (SpMat::InnerIterator e(a, c); e; ++e)
      {
        if (pos[e.row()] >= 0)
        {
          rhs[pos[e.row()]] -= e.value();
        }
      }
    }
    Eigen::VectorXd xf;
    if (numFree > 0)
    {
      SparseCholesky solver;
      ++*count;
      if (!solver.Compute(SelectLower(a, pos, numFree)))
      {
        return "the reduced system of the active set could not be factorised";
      }
      xf = solver.Solve(rhs);
    }
    for (int i = 0; i < n; ++i)
    {
      x[i] = state[i] == Free ? xf[pos[i]] : (state[i] == AtUpper ? 1.0 : 0.0);
    }
    return std::string();
  };
  return p;
}
} // namespace

namespace
{
// The checks of the arguments alone (sizes, options, indices): "" or the message.
std::string CheckArguments(const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets,
  const std::vector<int>& constrained, const Eigen::MatrixXd& values,
  const SkinningWeightOptions& options)
{
  const int numNodes = static_cast<int>(nodes.rows());
  const int m = static_cast<int>(values.cols());
  std::ostringstream msg;
  if (numNodes == 0 || tets.rows() == 0)
  {
    return "the mesh has no tetrahedra";
  }
  if (m == 0 || values.rows() != static_cast<Eigen::Index>(constrained.size()))
  {
    msg << "the prescribed values are " << values.rows() << " x " << m << " for "
        << constrained.size() << " constrained nodes";
    return msg.str();
  }
  if (!(options.Tolerance > 0.0) || options.MaximumIterations < 1)
  {
    return "the tolerance must be positive and the iteration count at least 1";
  }
  if (tets.size() > 0 && (tets.minCoeff() < 0 || tets.maxCoeff() >= numNodes))
  {
    return "a tetrahedron refers to a node that does not exist";
  }
  return std::string();
}

// The nodes that tetrahedra use (`used`) and the connected parts they form (`parent`, a
// union-find forest over all nodes; both sized to the number of nodes).
void ConnectNodes(const Eigen::MatrixX4i& tets, std::vector<char>& used, std::vector<int>& parent)
{
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
  {
    const int r0 = FindRoot(parent, tets(t, 0));
    for (int c = 0; c < 4; ++c)
    {
      used[tets(t, c)] = 1;
      parent[FindRoot(parent, tets(t, c))] = r0;
    }
  }
}

// The row of the prescribed values of every constrained node (`constrainedSlot`, -1 for the
// others): "" or why a constrained node is invalid.
std::string AssignConstrainedSlots(const std::vector<int>& constrained,
  const std::vector<char>& used, std::vector<int>& constrainedSlot)
{
  const int numNodes = static_cast<int>(used.size());
  std::ostringstream msg;
  for (std::size_t i = 0; i < constrained.size(); ++i)
  {
    const int c = constrained[i];
    if (c < 0 || c >= numNodes)
    {
      msg << "constrained node " << c << " does not exist";
      return msg.str();
    }
    if (!used[c])
    {
      msg << "constrained node " << c << " belongs to no tetrahedron";
      return msg.str();
    }
    if (constrainedSlot[c] >= 0)
    {
      msg << "node " << c << " is constrained twice";
      return msg.str();
    }
    constrainedSlot[c] = static_cast<int>(i);
  }
  return std::string();
}

// Every connected part needs a constrained node, otherwise its weights are undetermined:
// "" or the message that names the first part without one.
std::string CheckEveryPartConstrained(const Eigen::MatrixX3d& nodes,
  const std::vector<int>& constrained, const std::vector<char>& used, std::vector<int>& parent)
{
  const int numNodes = static_cast<int>(nodes.rows());
  std::ostringstream msg;
  std::vector<char> touched(numNodes, 0);
  for (int c : constrained)
  {
    touched[FindRoot(parent, c)] = 1;
  }
  for (int i = 0; i < numNodes; ++i)
  {
    if (used[i] && !touched[FindRoot(parent, i)])
    {
      int size = 0;
      const int root = FindRoot(parent, i);
      for (int k = 0; k < numNodes; ++k)
      {
        size += used[k] && FindRoot(parent, k) == root;
      }
      msg << "a connected part of the domain (" << size << " nodes, one at (" << nodes.row(i)
          << ")) holds no handle, so its weights are undetermined";
      return msg.str();
    }
  }
  return std::string();
}

// Where each node goes in the reduced systems: constrained nodes read their row of the
// prescribed values, free nodes (used and not constrained) are the unknowns.
struct NodeSlots
{
  std::vector<int> Constrained; // node -> row of the prescribed values, or -1
  std::vector<int> Free;        // node -> index among the free nodes, or -1
  std::vector<int> FreeNodes;   // index among the free nodes -> node
};

// Harmonic weights, K_II w_I = -K_IC w_C: one factorisation, m right-hand sides. Fills the
// free rows of `full` and the report's residuals; "" or the message.
std::string SolveHarmonic(const SpMat& k, const Eigen::MatrixXd& values, const NodeSlots& slots,
  Eigen::MatrixXd& full, SkinningWeightReport& report)
{
  const int m = static_cast<int>(values.cols());
  const int numFree = static_cast<int>(slots.FreeNodes.size());
  const std::vector<int>& freeSlot = slots.Free;
  const std::vector<int>& constrainedSlot = slots.Constrained;
  const std::vector<int>& freeNodes = slots.FreeNodes;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(k.nonZeros()));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(numFree, m);
  for (int c = 0; c < k.outerSize(); ++c)
  {
    for (SpMat::InnerIterator it(k, c); it; ++it)
    {
      const int r = freeSlot[it.row()];
      if (r < 0)
      {
        continue;
      }
      if (freeSlot[c] >= 0)
      {
        if (r >= freeSlot[c])
        {
          entries.emplace_back(r, freeSlot[c], it.value());
        }
      }
      else if (constrainedSlot[c] >= 0)
      {
        rhs.row(r) -= it.value() * values.row(constrainedSlot[c]);
      }
    }
  }
  SpMat kII(numFree, numFree);
  kII.setFromTriplets(entries.begin(), entries.end());
  SparseCholesky solver;
  ++report.Factorizations;
  if (!solver.Compute(kII))
  {
    return "the stiffness matrix could not be factorised (is the mesh degenerate?)";
  }
  const Eigen::MatrixXd x = solver.Solve(rhs);
  if (!x.allFinite())
  {
    return "the linear solve for the weights failed";
  }
  for (int f = 0; f < numFree; ++f)
  {
    full.row(freeNodes[f]) = x.row(f);
  }
  double diagScale = 0.0;
  for (int f = 0; f < numFree; ++f)
  {
    diagScale = std::max(diagScale, kII.coeff(f, f));
  }
  const Eigen::MatrixXd residual = k * full;
  for (int j = 0; j < m; ++j)
  {
    double worst = 0.0;
    for (int f = 0; f < numFree; ++f)
    {
      worst = std::max(worst, std::abs(residual(freeNodes[f], j)));
    }
    report.Residual[j] = worst / (diagScale > 0.0 ? diagScale : 1.0);
    report.Iterations[j] = 1;
  }
  return std::string();
}

// The free-free block a_II of a (aII: numFree x numFree, empty) and the linear terms
// q = a_IC w_C of every handle (q: numFree x m, zero).
void FreeBlock(const SpMat& a, const Eigen::MatrixXd& values, const NodeSlots& slots, SpMat& aII,
  Eigen::MatrixXd& q)
{
  const std::vector<int>& freeSlot = slots.Free;
  const std::vector<int>& constrainedSlot = slots.Constrained;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(a.nonZeros()));
  for (int c = 0; c < a.outerSize(); ++c)
  {
    for (SpMat::InnerIterator it(a, c); it; ++it)
    {
      const int r = freeSlot[it.row()];
      if (r < 0)
      {
        continue;
      }
      if (freeSlot[c] >= 0)
      {
        entries.emplace_back(r, freeSlot[c], it.value());
      }
      else if (constrainedSlot[c] >= 0)
      {
        q.row(r) += it.value() * values.row(constrainedSlot[c]);
      }
    }
  }
  aII.setFromTriplets(entries.begin(), entries.end());
}

// The bounded problem of every handle by the active set (SolveBounded), handles in
// parallel on plain std::threads, from the unconstrained solution in the free rows of
// `full` (overwritten with the solution): "", "aborted" or the message of the first handle
// that failed.
std::string SolveBoundedHandles(const SpMat& aII, const Eigen::MatrixXd& q, double diagScale,
  const std::vector<int>& freeNodes, const SkinningWeightOptions& options,
  const std::atomic<bool>& abort, const std::function<bool(double)>& progress,
  Eigen::MatrixXd& full, SkinningWeightReport& report)
{
  const int m = static_cast<int>(q.cols());
  const int numFree = static_cast<int>(freeNodes.size());
  int numThreads =
    options.Threads > 0 ? options.Threads : static_cast<int>(std::thread::hardware_concurrency());
  if (SparseCholesky::ThreadedBLAS())
  {
    // Concurrent factorisations would queue on the BLAS's own threads (measured: 2 handle
    // threads took 1.6x the time of 1 on 2 cores); one at a time, each uses them all.
    numThreads = 1;
  }
  numThreads = std::clamp(numThreads, 1, m);
  std::atomic<int> next(0), done(0);
  std::vector<HandleResult> results(m);
  auto work = [&]()
  {
    for (int j = next++; j < m; j = next++)
    {
      try
      {
        // Handle j's problem over the free nodes, its prescribed values in q.
        const Eigen::VectorXd qj = q.col(j);
        BoundedProblem p = ExplicitProblem(aII, qj);
        p.DiagScale = diagScale;
        Eigen::VectorXd x(numFree);
        for (int f = 0; f < numFree; ++f)
        {
          x[f] = full(freeNodes[f], j);
        }
        results[j] = SolveBounded(p, options, abort, x);
        for (int f = 0; f < numFree; ++f)
        {
          full(freeNodes[f], j) = x[f];
        }
      }
      catch (const std::exception& e)
      {
        results[j].Error = e.what();
      }
      ++done;
    }
  };
  // With a progress callback the calling thread only reports (and forwards aborts),
  // with one worker or several; otherwise it is one of the workers.
  const bool poll = static_cast<bool>(options.Progress);
  std::vector<std::thread> threads;
  for (int t = poll ? 0 : 1; t < numThreads; ++t)
  {
    threads.emplace_back(work);
  }
  if (poll)
  {
    // Once a stop is asked for, the workers see `abort` and return: no more polls.
    while (done.load() < m && progress(0.3 + 0.65 * done.load() / m))
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  else
  {
    work();
  }
  for (auto& t : threads)
  {
    t.join();
  }
  if (abort.load())
  {
    return "aborted"; // asked to stop, even if the last handles finished meanwhile
  }
  for (int j = 0; j < m; ++j)
  {
    if (!results[j].Error.empty())
    {
      return abort.load() ? std::string("aborted")
                          : "handle " + std::to_string(j) + ": " + results[j].Error;
    }
    report.Iterations[j] = results[j].Iterations;
    report.ViolatedBounds[j] = results[j].Violated;
    report.Residual[j] = results[j].Residual;
    report.Converged[j] = results[j].Converged;
    report.Factorizations += results[j].Factorizations;
  }
  return std::string();
}

// Biharmonic and bounded biharmonic weights on the free nodes (there are some): the
// unconstrained solution of every handle, then for the bounded weights the active set of
// every handle. Fills the free rows of `full` and the report; "", "aborted" or the message.
std::string SolveBiharmonic(const SpMat& k, const Eigen::VectorXd& mass,
  const Eigen::MatrixXd& values, const NodeSlots& slots, const SkinningWeightOptions& options,
  const std::atomic<bool>& abort, const std::function<bool(double)>& progress,
  Eigen::MatrixXd& full, SkinningWeightReport& report)
{
  const int m = static_cast<int>(values.cols());
  const int numFree = static_cast<int>(slots.FreeNodes.size());
  const std::vector<int>& freeNodes = slots.FreeNodes;
  // The Laplacian energy's matrix Q = K M^-1 K (lumped M), its free-free block a_II and
  // the linear terms q = a_IC w_C of every handle.
  const Eigen::VectorXd inverseMass =
    mass.unaryExpr([](double v) { return v > 0.0 ? 1.0 / v : 0.0; });
  const SpMat a = (k * inverseMass.asDiagonal() * k).pruned();
  SpMat aII(numFree, numFree);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(numFree, m);
  FreeBlock(a, values, slots, aII, q);
  double diagScale = 0.0;
  for (int f = 0; f < numFree; ++f)
  {
    diagScale = std::max(diagScale, aII.coeff(f, f));
  }
  if (!(diagScale > 0.0))
  {
    diagScale = 1.0;
  }
  // The unconstrained solution of every handle: one factorisation, m right-hand sides.
  {
    SparseCholesky solver;
    ++report.Factorizations;
    if (!solver.Compute(aII))
    {
      return "the biharmonic system could not be factorised (is the mesh degenerate?)";
    }
    const Eigen::MatrixXd x = solver.Solve(Eigen::MatrixXd(-q));
    if (!x.allFinite())
    {
      return "the linear solve for the weights failed";
    }
    for (int f = 0; f < numFree; ++f)
    {
      full.row(freeNodes[f]) = x.row(f);
    }
  }
  if (!progress(0.3))
  {
    return "aborted";
  }
  auto gradient = [&](const Eigen::VectorXd& w)
  {
    const Eigen::VectorXd g = a * w;
    Eigen::VectorXd gf(numFree);
    for (int f = 0; f < numFree; ++f)
    {
      gf[f] = g[freeNodes[f]];
    }
    return gf;
  };
  if (options.Method == SkinningWeightMethod::Biharmonic)
  {
    for (int j = 0; j < m; ++j)
    {
      report.Residual[j] = gradient(full.col(j)).cwiseAbs().maxCoeff() / diagScale;
      report.Iterations[j] = 1;
    }
    return std::string();
  }
  return SolveBoundedHandles(aII, q, diagScale, freeNodes, options, abort, progress, full, report);
}

// Partition of unity: the largest |row sum - 1| of the used rows into the report and, for
// the bounded weights, every used row clamped to [0, 1] and divided by its sum.
void NormalizeWeights(const std::vector<char>& used, SkinningWeightMethod method,
  Eigen::MatrixXd& weights, SkinningWeightReport& report)
{
  const int numNodes = static_cast<int>(used.size());
  const int m = static_cast<int>(weights.cols());
  for (int i = 0; i < numNodes; ++i)
  {
    if (!used[i])
    {
      continue;
    }
    report.PartitionError = std::max(report.PartitionError, std::abs(weights.row(i).sum() - 1.0));
    if (method == SkinningWeightMethod::BoundedBiharmonic)
    {
      auto row = weights.row(i);
      row = row.cwiseMax(0.0).cwiseMin(1.0);
      const double sum = row.sum();
      if (sum > 0.0)
      {
        row /= sum;
      }
      else
      {
        row.setConstant(1.0 / m);
      }
    }
  }
}
} // namespace

std::string SolveSkinningWeights(const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets,
  const std::vector<int>& constrained, const Eigen::MatrixXd& values,
  const SkinningWeightOptions& options, Eigen::MatrixXd& weights, SkinningWeightReport& report)
{
  report = SkinningWeightReport();
  const int numNodes = static_cast<int>(nodes.rows());
  const int m = static_cast<int>(values.cols());
  std::string error = CheckArguments(nodes, tets, constrained, values, options);
  if (!error.empty())
  {
    return error;
  }
  std::vector<char> used(numNodes, 0);
  std::vector<int> parent(numNodes);
  ConnectNodes(tets, used, parent);
  NodeSlots slots;
  slots.Constrained.assign(numNodes, -1);
  error = AssignConstrainedSlots(constrained, used, slots.Constrained);
  if (!error.empty())
  {
    return error;
  }
  error = CheckEveryPartConstrained(nodes, constrained, used, parent);
  if (!error.empty())
  {
    return error;
  }
  std::atomic<bool> abort(false);
  auto progress = [&](double f)
  {
    if (options.Progress && !options.Progress(f))
    {
      abort = true;
    }
    return !abort.load();
  };

  const SpMat k = StiffnessMatrix(nodes, tets);
  const Eigen::VectorXd mass = LumpedMass(nodes, tets);
  if (!progress(0.05))
  {
    return "aborted";
  }
  // Free nodes: used and not constrained.
  slots.Free.assign(numNodes, -1);
  for (int i = 0; i < numNodes; ++i)
  {
    if (used[i] && slots.Constrained[i] < 0)
    {
      slots.Free[i] = static_cast<int>(slots.FreeNodes.size());
      slots.FreeNodes.push_back(i);
    }
  }
  const int numFree = static_cast<int>(slots.FreeNodes.size());
  report.Iterations.assign(m, 0);
  report.ViolatedBounds.assign(m, 0);
  report.Residual.assign(m, 0.0);
  report.Converged.assign(m, 1);
  // The weights of all nodes, column j for handle j: the prescribed values, 0 elsewhere
  // until solved.
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(numNodes, m);
  for (std::size_t i = 0; i < constrained.size(); ++i)
  {
    full.row(constrained[i]) = values.row(static_cast<Eigen::Index>(i));
  }

  try
  {
    if (options.Method == SkinningWeightMethod::Harmonic)
    {
      // K_II w_I = -K_IC w_C: one factorisation, m right-hand sides.
      if (numFree > 0)
      {
        error = SolveHarmonic(k, values, slots, full, report);
      }
    }
    else if (numFree > 0)
    {
      error = SolveBiharmonic(k, mass, values, slots, options, abort, progress, full, report);
    }
  }
  catch (const std::bad_alloc&)
  {
    error = "not enough memory to factor the " + std::to_string(numFree) +
      "-unknown system of the weights; try a larger edge length";
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (!error.empty())
  {
    return error;
  }

  weights = std::move(full);
  NormalizeWeights(used, options.Method, weights, report);
  progress(1.0);
  return std::string();
}

std::string SolveBoundedQuadratic(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& q,
  const SkinningWeightOptions& options, Eigen::VectorXd& x, int& iterations, int& violated,
  double& residual, bool& converged)
{
  if (a.rows() != a.cols() || a.rows() != q.size() || x.size() != q.size())
  {
    return "the sizes of A, q and x do not match";
  }
  const SpMat full = a.selfadjointView<Eigen::Lower>(); // the solves read both triangles
  const std::atomic<bool> abort(false);
  HandleResult r;
  try
  {
    r = SolveBounded(ExplicitProblem(full, q), options, abort, x);
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  iterations = r.Iterations;
  violated = r.Violated;
  residual = r.Residual;
  converged = r.Converged;
  return r.Error;
}

double KeepLargestWeights(Eigen::MatrixXd& weights, int k)
{
  const int m = static_cast<int>(weights.cols());
  if (k <= 0 || k >= m)
  {
    return 0.0;
  }
  double worst = 0.0;
  std::vector<int> order(m);
  for (Eigen::Index i = 0; i < weights.rows(); ++i)
  {
    std::iota(order.begin(), order.end(), 0);
    std::nth_element(order.begin(), order.begin() + k, order.end(),
      [&](int a, int b) { return weights(i, a) > weights(i, b); });
    Eigen::VectorXd row = weights.row(i).transpose();
    Eigen::VectorXd kept = Eigen::VectorXd::Zero(m);
    for (int c = 0; c < k; ++c)
    {
      kept[order[c]] = row[order[c]];
    }
    const double sum = kept.sum();
    if (!(sum > 0.0))
    {
      continue;
    }
    kept /= sum;
    worst = std::max(worst, (kept - row).cwiseAbs().maxCoeff());
    weights.row(i) = kept.transpose();
  }
  return worst;
}
} // namespace deform
