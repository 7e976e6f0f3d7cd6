#include "CanonicalMesh.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <tuple>

namespace deform
{
namespace
{
// The even permutations of 4 elements (rotations that keep a tetrahedron's orientation).
constexpr std::array<std::array<int, 4>, 12> EvenPermutations = { { { 0, 1, 2, 3 }, { 0, 2, 3, 1 },
  { 0, 3, 1, 2 }, { 1, 0, 3, 2 }, { 1, 2, 0, 3 }, { 1, 3, 2, 0 }, { 2, 0, 1, 3 }, { 2, 1, 3, 0 },
  { 2, 3, 0, 1 }, { 3, 0, 2, 1 }, { 3, 1, 0, 2 }, { 3, 2, 1, 0 } } };

// The cell turned so that it starts at its smallest index, orientation kept; the
// lexicographically smallest such order.
std::vector<int> Turned(const std::vector<int>& cell)
{
  const std::size_t k = cell.size();
  std::vector<int> best = cell;
  if (k == 4)
  {
    for (const auto& p : EvenPermutations)
    {
      std::vector<int> candidate{ cell[p[0]], cell[p[1]], cell[p[2]], cell[p[3]] };
      best = std::min(best, candidate);
    }
    return best;
  }
  // Any other polygon: its rotations (a triangle's are its even permutations).
  for (std::size_t r = 1; r < k; ++r)
  {
    std::vector<int> candidate(k);
    for (std::size_t i = 0; i < k; ++i)
    {
      candidate[i] = cell[(i + r) % k];
    }
    best = std::min(best, candidate);
  }
  return best;
}
} // namespace

CanonicalMesh Canonicalize(const Eigen::MatrixX3d& points, const Eigen::MatrixXi& cells)
{
  CanonicalMesh mesh;
  const Eigen::Index n = points.rows();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  auto less = [&points](Eigen::Index a, Eigen::Index b)
  {
    for (int d = 0; d < 3; ++d)
    {
      if (points(a, d) != points(b, d))
      {
        return points(a, d) < points(b, d);
      }
    }
    return false;
  };
  std::stable_sort(order.begin(), order.end(), less);
  mesh.PointMap.assign(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::Index> unique;
  for (std::size_t s = 0; s < order.size(); ++s)
  {
    if (unique.empty() || less(unique.back(), order[s]))
    {
      unique.push_back(order[s]);
    }
    mesh.PointMap[static_cast<std::size_t>(order[s])] =
      static_cast<Eigen::Index>(unique.size()) - 1;
  }
  mesh.Points.resize(static_cast<Eigen::Index>(unique.size()), 3);
  for (std::size_t u = 0; u < unique.size(); ++u)
  {
    mesh.Points.row(static_cast<Eigen::Index>(u)) = points.row(unique[u]);
  }

  const Eigen::Index k = cells.cols();
  std::vector<std::vector<int>> turned;
  turned.reserve(static_cast<std::size_t>(cells.rows()));
  for (Eigen::Index c = 0; c < cells.rows() && k > 0; ++c)
  {
    std::vector<int> cell(static_cast<std::size_t>(k));
    for (Eigen::Index i = 0; i < k; ++i)
    {
      cell[static_cast<std::size_t>(i)] =
        static_cast<int>(mesh.PointMap[static_cast<std::size_t>(cells(c, i))]);
    }
    turned.push_back(Turned(cell));
  }
  // Sorted by their sorted points, so that a cell repeated in another orientation is
  // recognised; the first (in the canonical order) is kept.
  auto key = [](std::vector<int> cell)
  {
    std::sort(cell.begin(), cell.end());
    return cell;
  };
  struct Keyed
  {
    std::vector<int> Key;
    std::vector<int> Cell;
    Eigen::Index Input;
    bool operator<(const Keyed& o) const
    {
      return std::tie(this->Key, this->Cell) < std::tie(o.Key, o.Cell);
    }
  };
  std::vector<Keyed> keyed;
  keyed.reserve(turned.size());
  for (std::size_t c = 0; c < turned.size(); ++c)
  {
    keyed.push_back({ key(turned[c]), std::move(turned[c]), static_cast<Eigen::Index>(c) });
  }
  std::stable_sort(keyed.begin(), keyed.end());
  mesh.CellMap.assign(keyed.size(), 0);
  std::vector<const std::vector<int>*> kept;
  for (std::size_t c = 0; c < keyed.size(); ++c)
  {
    if (c == 0 || keyed[c].Key != keyed[c - 1].Key)
    {
      kept.push_back(&keyed[c].Cell);
    }
    mesh.CellMap[static_cast<std::size_t>(keyed[c].Input)] =
      static_cast<Eigen::Index>(kept.size()) - 1;
  }
  mesh.Cells.resize(static_cast<Eigen::Index>(kept.size()), k);
  for (std::size_t c = 0; c < kept.size(); ++c)
  {
    for (Eigen::Index i = 0; i < k; ++i)
    {
      mesh.Cells(static_cast<Eigen::Index>(c), i) = (*kept[c])[static_cast<std::size_t>(i)];
    }
  }
  return mesh;
}

} // namespace deform
