#include "GreedyRBFInterpolant.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace deform
{
std::string GreedyRBFInterpolant::SetNodes(const Eigen::MatrixX3d& nodes, const RBFOptions& p,
  const GreedyRBFOptions& options, const std::function<void(double)>& progress)
{
  this->Interpolant = RBFInterpolant();
  this->Selected.clear();
  this->FittedCount = 0;
  this->MaximumError = 0.0;
  this->Nodes.resize(0, 3);
  std::string problem = RBFInterpolant::Validate(p);
  if (problem.empty())
  {
    problem = RBFInterpolant::CheckCentres(nodes, p.DuplicateTolerance);
  }
  if (problem.empty() && !(options.Tolerance >= 0 && std::isfinite(options.Tolerance)))
  {
    problem = "The boundary tolerance must be zero or positive.";
  }
  if (problem.empty() && options.MaximumCentres < 4)
  {
    problem = "A fit needs at least 4 centres (Maximum Number Of Centres).";
  }
  if (problem.empty() && options.MaximumCentres > RBFInterpolant::MaximumCentres)
  {
    std::ostringstream msg;
    msg << "Maximum Number Of Centres is " << options.MaximumCentres << "; a fit takes at most "
        << RBFInterpolant::MaximumCentres << " (its dense system needs 0.8 GiB there).";
    problem = msg.str();
  }
  if (!problem.empty())
  {
    return problem;
  }
  this->Nodes = nodes;
  this->Parameters = p;
  this->Options = options;
  if (options.Greedy)
  {
    this->Options.Growth = std::max(0.05, std::isfinite(options.Growth) ? options.Growth : 0.5);
    this->Options.InitialCentres = std::max<std::size_t>(4, options.InitialCentres);
    return std::string(); // the selection depends on the displacements: Solve
  }
  this->Selected = FarthestPointSample(nodes, options.MaximumCentres);
  return this->FitSelection(progress);
}

std::string GreedyRBFInterpolant::FitSelection(const std::function<void(double)>& progress)
{
  Eigen::MatrixX3d centres(static_cast<Eigen::Index>(this->Selected.size()), 3);
  for (std::size_t j = 0; j < this->Selected.size(); ++j)
  {
    centres.row(static_cast<Eigen::Index>(j)) = this->Nodes.row(this->Selected[j]);
  }
  const std::string problem = this->Interpolant.Fit(centres, this->Parameters, progress);
  this->FittedCount = problem.empty() ? this->Selected.size() : 0;
  return problem;
}

Eigen::VectorXd GreedyRBFInterpolant::NodeErrors(const Eigen::MatrixX3d& D) const
{
  const std::size_t k = this->GetNumberOfNodes();
  Eigen::VectorXd errors(static_cast<Eigen::Index>(k));
  auto body = [&](std::size_t begin, std::size_t end)
  {
    constexpr std::size_t Chunk = 256;
    double in[3 * Chunk], out[3 * Chunk];
    for (std::size_t s = begin; s < end; s += Chunk)
    {
      const std::size_t m = std::min(Chunk, end - s);
      for (std::size_t l = 0; l < m; ++l)
      {
        for (int c = 0; c < 3; ++c)
        {
          in[3 * l + c] = this->Nodes(static_cast<Eigen::Index>(s + l), c);
        }
      }
      this->Interpolant.MapPoints(m, in, out, nullptr);
      for (std::size_t l = 0; l < m; ++l)
      {
        const Eigen::Index i = static_cast<Eigen::Index>(s + l);
        const double ex = out[3 * l] - in[3 * l] - D(i, 0);
        const double ey = out[3 * l + 1] - in[3 * l + 1] - D(i, 1);
        const double ez = out[3 * l + 2] - in[3 * l + 2] - D(i, 2);
        errors[i] = std::sqrt(ex * ex + ey * ey + ez * ez);
      }
    }
  };
  if (this->Options.ParallelFor)
  {
    this->Options.ParallelFor(k, body);
  }
  else
  {
    body(0, k);
  }
  return errors;
}

std::string GreedyRBFInterpolant::Solve(const Eigen::MatrixX3d& D,
  const std::function<void(double)>& progress, const std::function<bool()>& stop)
{
  this->Stopped = false;
  const Eigen::Index k = this->Nodes.rows();
  if (k == 0)
  {
    return "Set the constraint nodes before solving.";
  }
  if (D.rows() != k)
  {
    std::ostringstream msg;
    msg << "Got " << D.rows() << " displacements for " << k << " constraint nodes; give one "
        << "per node.";
    return msg.str();
  }
  if (!D.allFinite())
  {
    return "The prescribed displacements have non-finite (NaN or infinite) values.";
  }
  const GreedyRBFOptions& o = this->Options;
  if (this->Selected.empty())
  {
    this->Selected = FarthestPointSample(this->Nodes, std::min(o.InitialCentres, o.MaximumCentres));
  }
  std::vector<char> chosen(static_cast<std::size_t>(k), 0);
  for (Eigen::Index i : this->Selected)
  {
    chosen[static_cast<std::size_t>(i)] = 1;
  }
  double first = -1.0; // the first round's error, for the progress
  this->AtMaximum = false;
  for (bool firstRound = true;; firstRound = false)
  {
    if (!firstRound && stop && stop())
    {
      this->Stopped = true;
      return std::string();
    }
    if (this->FittedCount != this->Selected.size())
    {
      const std::string problem = this->FitSelection({});
      if (!problem.empty())
      {
        return problem;
      }
    }
    Eigen::MatrixX3d sub(static_cast<Eigen::Index>(this->Selected.size()), 3);
    for (std::size_t j = 0; j < this->Selected.size(); ++j)
    {
      sub.row(static_cast<Eigen::Index>(j)) = D.row(this->Selected[j]);
    }
    const std::string problem = this->Interpolant.Solve(sub);
    if (!problem.empty())
    {
      return problem;
    }
    const Eigen::VectorXd errors = this->NodeErrors(D);
    this->MaximumError = errors.maxCoeff();
    if (!o.Greedy || this->MaximumError <= o.Tolerance)
    {
      break;
    }
    if (this->Selected.size() >= o.MaximumCentres)
    {
      this->AtMaximum = true;
      break;
    }
    if (progress)
    {
      if (first < 0)
      {
        first = this->MaximumError;
      }
      const double goal = std::log(first / std::max(o.Tolerance, 1e-300));
      progress(goal > 0 ? std::min(0.99, std::log(first / this->MaximumError) / goal) : 0.0);
    }
    // The worst-fitting nodes not yet centres.
    std::vector<Eigen::Index> candidates;
    for (Eigen::Index i = 0; i < k; ++i)
    {
      if (!chosen[static_cast<std::size_t>(i)] && errors[i] > o.Tolerance)
      {
        candidates.push_back(i);
      }
    }
    if (candidates.empty())
    {
      break; // only centres miss the tolerance (smoothing): more centres cannot help
    }
    // Up to `add` of them, worst first, each at least half its distance to the nearest
    // centre away from those taken this round: the worst nodes of a round lie side by
    // side, and neighbours as centres only add ill-conditioning (one centre fixes its
    // neighbours' errors too), while half the local spacing keeps rounds large where the
    // centres are dense.
    const std::size_t m = this->Selected.size();
    const std::size_t add = std::min({ candidates.size(), o.MaximumCentres - m,
      std::max(o.InitialCentres, static_cast<std::size_t>(o.Growth * static_cast<double>(m))) });
    std::sort(candidates.begin(), candidates.end(),
      [&](Eigen::Index a, Eigen::Index b) { return errors[a] > errors[b]; });
    Eigen::MatrixX3d current(static_cast<Eigen::Index>(m), 3);
    for (std::size_t j = 0; j < m; ++j)
    {
      current.row(static_cast<Eigen::Index>(j)) = this->Nodes.row(this->Selected[j]);
    }
    std::vector<Eigen::Index> taken;
    for (std::size_t c = 0; c < candidates.size() && taken.size() < add; ++c)
    {
      const Eigen::Index i = candidates[c];
      const Eigen::RowVector3d x = this->Nodes.row(i);
      const double spacing2 = 0.25 * (current.rowwise() - x).rowwise().squaredNorm().minCoeff();
      bool near = false;
      for (Eigen::Index q : taken)
      {
        if ((this->Nodes.row(q) - x).squaredNorm() < spacing2)
        {
          near = true;
          break;
        }
      }
      if (!near)
      {
        taken.push_back(i);
      }
    }
    for (Eigen::Index i : taken)
    {
      this->Selected.push_back(i);
      chosen[static_cast<std::size_t>(i)] = 1;
    }
  }
  if (!o.Greedy)
  {
    this->AtMaximum = this->Selected.size() < static_cast<std::size_t>(k); // a sample
  }
  if (progress)
  {
    progress(1.0);
  }
  return std::string();
}
} // namespace deform
