#include "InverseDistanceInterpolant.h"

#include "DeformSIMD.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <utility>

namespace deform
{
std::string InverseDistanceInterpolant::SetNodes(
  const Eigen::MatrixX3d& nodes, const InverseDistanceOptions& options)
{
  const InverseDistanceOptions& o = options;
  if (!(o.FarExponent > 0) || !(o.NearExponent >= o.FarExponent) || !(o.NearExponent <= 12) ||
    !(o.InfluenceFactor >= 0) || !(o.OpeningRatio >= 0 && o.OpeningRatio < 1) || o.LeafSize < 1)
  {
    std::ostringstream msg;
    msg << "the IDW options need 0 < far exponent (" << o.FarExponent << ") <= near exponent ("
        << o.NearExponent << ") <= 12, an influence factor >= 0 (" << o.InfluenceFactor
        << ") and an opening ratio in [0, 1) (" << o.OpeningRatio << ").";
    return msg.str();
  }
  if (nodes.rows() < 1)
  {
    return "IDW needs at least one boundary node; there are none.";
  }
  if (!nodes.allFinite())
  {
    return "the boundary nodes have non-finite (NaN or infinite) coordinates.";
  }
  // Two nodes at one position would be two values at one point.
  std::vector<Eigen::Index> sorted(static_cast<std::size_t>(nodes.rows()));
  std::iota(sorted.begin(), sorted.end(), Eigen::Index(0));
  auto row = [&nodes](Eigen::Index i) {
    return std::array<double, 3>{ nodes(i, 0), nodes(i, 1), nodes(i, 2) };
  };
  std::sort(
    sorted.begin(), sorted.end(), [&](Eigen::Index i, Eigen::Index j) { return row(i) < row(j); });
  for (std::size_t j = 1; j < sorted.size(); ++j)
  {
    if (row(sorted[j]) == row(sorted[j - 1]))
    {
      std::ostringstream msg;
      msg << "boundary nodes " << std::min(sorted[j], sorted[j - 1]) << " and "
          << std::max(sorted[j], sorted[j - 1]) << " are at the same position ("
          << nodes(sorted[j], 0) << ", " << nodes(sorted[j], 1) << ", " << nodes(sorted[j], 2)
          << "); give each position once.";
      return msg.str();
    }
  }
  this->Options = options;
  this->Order.resize(static_cast<std::size_t>(nodes.rows()));
  std::iota(this->Order.begin(), this->Order.end(), Eigen::Index(0));
  this->Nodes = nodes;
  this->Clusters.clear();
  this->Clusters.reserve(2 * (this->Order.size() / options.LeafSize + 1));
  this->Build(0, nodes.rows());
  Eigen::MatrixX3d ordered(nodes.rows(), 3);
  for (Eigen::Index j = 0; j < nodes.rows(); ++j)
  {
    ordered.row(j) = nodes.row(this->Order[static_cast<std::size_t>(j)]);
  }
  this->Nodes = ordered;
  this->NodeX.assign(ordered.col(0).data(), ordered.col(0).data() + ordered.rows());
  this->NodeY.assign(ordered.col(1).data(), ordered.col(1).data() + ordered.rows());
  this->NodeZ.assign(ordered.col(2).data(), ordered.col(2).data() + ordered.rows());
  this->Motion.setZero(nodes.rows(), 12);
  this->Moving = false;
  return std::string();
}

int InverseDistanceInterpolant::Build(Eigen::Index begin, Eigen::Index end)
{
  const int id = static_cast<int>(this->Clusters.size());
  this->Clusters.emplace_back();
  Eigen::RowVector3d lo = this->Nodes.row(this->Order[begin]), hi = lo, sum = lo * 0.0;
  for (Eigen::Index j = begin; j < end; ++j)
  {
    const Eigen::RowVector3d x = this->Nodes.row(this->Order[static_cast<std::size_t>(j)]);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
    sum += x;
  }
  const Eigen::RowVector3d centre = sum / static_cast<double>(end - begin);
  double radius2 = 0.0;
  double second[6] = { 0, 0, 0, 0, 0, 0 };
  for (Eigen::Index j = begin; j < end; ++j)
  {
    const Eigen::RowVector3d d = this->Nodes.row(this->Order[static_cast<std::size_t>(j)]) - centre;
    radius2 = std::max(radius2, d.squaredNorm());
    second[0] += d[0] * d[0];
    second[1] += d[1] * d[1];
    second[2] += d[2] * d[2];
    second[3] += d[0] * d[1];
    second[4] += d[0] * d[2];
    second[5] += d[1] * d[2];
  }
  {
    Cluster& c = this->Clusters[static_cast<std::size_t>(id)];
    c.Begin = begin;
    c.End = end;
    std::copy(centre.data(), centre.data() + 3, c.Centre);
    c.Radius = std::sqrt(radius2);
    std::copy(second, second + 6, c.Second);
  }
  if (end - begin <= static_cast<Eigen::Index>(this->Options.LeafSize))
  {
    return id;
  }
  // Halve along the longest side, at the median.
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const Eigen::Index mid = begin + (end - begin) / 2;
  std::nth_element(this->Order.begin() + begin, this->Order.begin() + mid,
    this->Order.begin() + end,
    [this, axis](Eigen::Index i, Eigen::Index j)
    { return this->Nodes(i, axis) < this->Nodes(j, axis); });
  const int left = this->Build(begin, mid);
  const int right = this->Build(mid, end);
  this->Clusters[static_cast<std::size_t>(id)].Left = left;
  this->Clusters[static_cast<std::size_t>(id)].Right = right;
  return id;
}

std::string InverseDistanceInterpolant::Solve(
  const Eigen::MatrixX3d& displacements, const Eigen::MatrixXd& linear)
{
  const Eigen::Index k = this->Nodes.rows();
  if (displacements.rows() != k)
  {
    std::ostringstream msg;
    msg << "there are " << displacements.rows() << " displacements for " << k
        << " boundary nodes; give one per node.";
    return msg.str();
  }
  if (linear.size() != 0 && (linear.rows() != k || linear.cols() != 9))
  {
    return "the nodes' linear motions must be k x 9 (a row-major 3x3 matrix per node).";
  }
  if (!displacements.allFinite() || (linear.size() != 0 && !linear.allFinite()))
  {
    return "the boundary nodes' displacements are not finite (NaN or infinite).";
  }
  // Per node, in tree order: G = L - I and g = D - G x, so that f(x) = G x + g.
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  double meanDisplacement = 0.0;
  Eigen::Index moving = 0;
  for (Eigen::Index j = 0; j < k; ++j)
  {
    const Eigen::Index i = this->Order[static_cast<std::size_t>(j)];
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    if (linear.size() != 0)
    {
      for (int r = 0; r < 3; ++r)
      {
        for (int c = 0; c < 3; ++c)
        {
          G(r, c) = linear(i, 3 * r + c) - (r == c ? 1.0 : 0.0);
        }
      }
    }
    const Eigen::Vector3d D = displacements.row(i).transpose();
    const Eigen::Vector3d g = D - G * this->Nodes.row(j).transpose();
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        this->Motion(j, 3 * r + c) = G(r, c);
      }
      this->Motion(j, 9 + r) = g[r];
    }
    if (D.squaredNorm() > 0 || G.squaredNorm() > 0)
    {
      centroid += this->Nodes.row(j);
      meanDisplacement += D.norm();
      ++moving;
    }
  }
  this->Moving = moving > 0;
  this->HasLinear = this->Motion.leftCols<9>().cwiseAbs().maxCoeff() > 0;
  this->Length = this->Clusters[0].Radius > 0 ? this->Clusters[0].Radius : 1.0;
  this->Influence = 0.0;
  if (this->Moving)
  {
    centroid /= static_cast<double>(moving);
    double length = 0.0;
    for (Eigen::Index j = 0; j < k; ++j)
    {
      const bool moves = this->Motion.row(j).head<9>().squaredNorm() > 0 ||
        displacements.row(this->Order[static_cast<std::size_t>(j)]).squaredNorm() > 0;
      if (moves)
      {
        length = std::max(length, (this->Nodes.row(j) - centroid).norm());
      }
    }
    if (length > 0)
    {
      this->Length = length;
    }
    this->Influence =
      this->Options.InfluenceFactor * meanDisplacement / static_cast<double>(moving);
  }
  this->Sum(0);
  return std::string();
}

void InverseDistanceInterpolant::Sum(int id)
{
  Cluster& c = this->Clusters[static_cast<std::size_t>(id)];
  std::fill(c.Linear, c.Linear + 9, 0.0);
  std::fill(c.Constant, c.Constant + 3, 0.0);
  std::fill(c.Moment, c.Moment + 27, 0.0);
  std::fill(c.ConstantMoment, c.ConstantMoment + 9, 0.0);
  // Adds a part (a node, or a child) with sums G, g and moments H, h about `centre`.
  auto add =
    [&c](const double* G, const double* g, const double* H, const double* h, const double* centre)
  {
    for (int k = 0; k < 3; ++k)
    {
      const double shift = centre[k] - c.Centre[k];
      for (int q = 0; q < 9; ++q)
      {
        c.Moment[9 * k + q] += (H ? H[9 * k + q] : 0.0) + shift * G[q];
      }
      for (int q = 0; q < 3; ++q)
      {
        c.ConstantMoment[3 * k + q] += (h ? h[3 * k + q] : 0.0) + shift * g[q];
      }
    }
    for (int q = 0; q < 9; ++q)
    {
      c.Linear[q] += G[q];
    }
    for (int q = 0; q < 3; ++q)
    {
      c.Constant[q] += g[q];
    }
  };
  // Whether two nodes propose the same motion (to rounding: 1e-12 of its size).
  auto same = [this](Eigen::Index i, Eigen::Index j)
  {
    const auto a = this->Motion.row(i), b = this->Motion.row(j);
    return (a - b).cwiseAbs().maxCoeff() <= 1e-12 * std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  };
  c.Representative = c.Begin;
  if (c.Left < 0)
  {
    bool still = true, uniform = true;
    for (Eigen::Index j = c.Begin; j < c.End; ++j)
    {
      const double* m = this->Motion.data() + 12 * j;
      const double x[3] = { this->Nodes(j, 0), this->Nodes(j, 1), this->Nodes(j, 2) };
      add(m, m + 9, nullptr, nullptr, x);
      still = still && this->Motion.row(j).cwiseAbs().maxCoeff() == 0;
      uniform = uniform && same(j, c.Begin);
    }
    c.Kind = still ? 1 : uniform ? 2 : 0;
    return;
  }
  this->Sum(c.Left);
  this->Sum(c.Right);
  for (int child : { c.Left, c.Right })
  {
    const Cluster& part = this->Clusters[static_cast<std::size_t>(child)];
    add(part.Linear, part.Constant, part.Moment, part.ConstantMoment, part.Centre);
  }
  const Cluster& l = this->Clusters[static_cast<std::size_t>(c.Left)];
  const Cluster& r = this->Clusters[static_cast<std::size_t>(c.Right)];
  c.Kind = l.Kind == 1 && r.Kind == 1                                        ? 1
    : l.Kind == 2 && r.Kind == 2 && same(l.Representative, r.Representative) ? 2
                                                                             : 0;
}

namespace
{
using Cluster = InverseDistanceInterpolant::Cluster;
// (Inlined into each target clone below, so that they are compiled for its instructions.)
#define DEFORM_IDW_INLINE DEFORM_ALWAYS_INLINE
constexpr int Lanes = 8; // query points summed together, so that each term vectorises
// A cluster's term fades in between ratios t and BlendStart x t (its children fading out),
// so that the sum has no jump where a cluster starts to count as one.
constexpr double BlendStart = 0.75;

// What a group's sums read: the tree, the nodes and the weight's constants.
struct Tree
{
  const Cluster* Clusters;
  const double *NodeX, *NodeY, *NodeZ;
  const double* Motion; // 12 per node: G row-major, g
  double A, B;          // the exponents
  int IntA, IntB;       // the same, for the Integer mode
  double InvL, RatioB;  // 1 / L and (E / L)^b
  double Open, Open2;   // t and t^2
  double BlendOpen;     // the ratio below which a cluster is one term alone (< t)
  double Hit2;          // the squared distance below which a node is hit
  double Low, High;     // (1 + t)^-b and (1 - t)^-b: a far node's weight over w(R)
};

// How the powers are taken: a = 3, b = 5 (the default: one square root), whole exponents
// up to 15 (by squaring), or any (pow).
enum PowerMode
{
  Generic = 0,
  Cubic = 1,
  Integer = 2
};

// s^n for a whole n in [0, 15], by squaring, without branches (so that lanes vectorise).
DEFORM_IDW_INLINE double WholePower(double s, int n)
{
  double p = (n & 1) ? s : 1.0;
  s *= s;
  p *= (n & 2) ? s : 1.0;
  s *= s;
  p *= (n & 4) ? s : 1.0;
  s *= s;
  p *= (n & 8) ? s : 1.0;
  return p;
}

// The two parts of the weight at squared distance r2: sa = (L / r)^a and sb = (E / r)^b
// (w = sa + sb).
template <int Mode>
DEFORM_IDW_INLINE void PowersOf(const Tree& T, double invR2, double& sa, double& sb)
{
  if constexpr (Mode == Cubic)
  {
    const double s2 = invR2 / (T.InvL * T.InvL);
    sa = s2 * std::sqrt(s2);
    sb = sa * s2 * T.RatioB;
  }
  else if constexpr (Mode == Integer)
  {
    const double s = std::sqrt(invR2) / T.InvL;
    sa = WholePower(s, T.IntA);
    sb = WholePower(s, T.IntB) * T.RatioB;
  }
  else
  {
    const double s = std::sqrt(invR2) / T.InvL;
    sa = std::pow(s, T.A);
    sb = std::pow(s, T.B) * T.RatioB;
  }
}

// The weight at squared distance r2 and its derivative: w, and q = w'(r) / r (so that
// grad_x w = q e, e = x - y).
template <int Mode>
DEFORM_IDW_INLINE void WeightOf(const Tree& T, double r2, double& w, double& q)
{
  const double invR2 = 1.0 / r2;
  double sa, sb;
  PowersOf<Mode>(T, invR2, sa, sb);
  w = sa + sb;
  q = -(T.A * sa + T.B * sb) * invR2;
}

// The running sums of a group's lanes: W, N (3), and with Jac grad W (3) and dN (9,
// row-major), lane-minor.
struct GroupSums
{
  alignas(64) double W[Lanes], N[3][Lanes], dW[3][Lanes], dN[9][Lanes];
};

// Adds on[l] x (a term of `count` nodes at centre y with summed proposal G x + g) to each
// lane l. on[l] is 0 or 1.
template <bool Jac, int Mode, bool Linear>
DEFORM_IDW_INLINE void AddTerm(const Tree& T, const double* X, const double* Y, const double* Z,
  const double* on, double yx, double yy, double yz, double count, const double* G, const double* g,
  GroupSums& S)
{
  // (Everything the lanes share in locals, and no inner loops: so that the lanes vectorise.)
  const double g0 = g[0], g1 = g[1], g2 = g[2];
  double G0 = 0, G1 = 0, G2 = 0, G3 = 0, G4 = 0, G5 = 0, G6 = 0, G7 = 0, G8 = 0;
  if constexpr (Linear)
  {
    G0 = G[0], G1 = G[1], G2 = G[2], G3 = G[3], G4 = G[4], G5 = G[5], G6 = G[6], G7 = G[7],
    G8 = G[8];
  }
  const double hit2 = T.Hit2;
#pragma omp simd
  for (int l = 0; l < Lanes; ++l)
  {
    const double x0 = X[l], x1 = Y[l], x2 = Z[l];
    const double e0 = x0 - yx, e1 = x1 - yy, e2 = x2 - yz;
    const double d2 = e0 * e0 + e1 * e1 + e2 * e2;
    const double r2 = d2 > hit2 ? d2 : hit2;
    double w, q;
    WeightOf<Mode>(T, r2, w, q);
    w *= on[l];
    q *= on[l];
    double f0 = g0, f1 = g1, f2 = g2;
    if constexpr (Linear)
    {
      f0 += G0 * x0 + G1 * x1 + G2 * x2;
      f1 += G3 * x0 + G4 * x1 + G5 * x2;
      f2 += G6 * x0 + G7 * x1 + G8 * x2;
    }
    S.N[0][l] += w * f0;
    S.N[1][l] += w * f1;
    S.N[2][l] += w * f2;
    S.W[l] += count * w;
    if constexpr (Jac)
    {
      const double cq = count * q;
      S.dW[0][l] += cq * e0;
      S.dW[1][l] += cq * e1;
      S.dW[2][l] += cq * e2;
      const double q0 = q * e0, q1 = q * e1, q2 = q * e2;
      S.dN[0][l] += f0 * q0 + w * G0;
      S.dN[1][l] += f0 * q1 + w * G1;
      S.dN[2][l] += f0 * q2 + w * G2;
      S.dN[3][l] += f1 * q0 + w * G3;
      S.dN[4][l] += f1 * q1 + w * G4;
      S.dN[5][l] += f1 * q2 + w * G5;
      S.dN[6][l] += f2 * q0 + w * G6;
      S.dN[7][l] += f2 * q1 + w * G7;
      S.dN[8][l] += f2 * q2 + w * G8;
    }
  }
}

// Adds on[l] x a far cluster's term to each lane l: its nodes' weights are taken as their
// mean, to second order about the centroid (the first order vanishes there),
//
//     w~ = w(R) + 1/(2 count) sum_i delta_i^T Hess w delta_i
//        = w(R) + [(a(a+2) sa + b(b+2) sb) e^T Q e / R^2 - (a sa + b sb) tr Q] / (2 R^2 count),
//
// with Q = sum_i delta_i delta_i^T, clamped to the range [(1 + t)^-b, (1 - t)^-b] w(R) that
// every node's own weight lies in (so that the stated bound holds). W gets count x w~, N
// gets w~ (G x + g) summed.
template <bool Jac, int Mode, bool Linear, int Kind>
DEFORM_IDW_INLINE void AddClusterTerm(const Tree& T, const double* X, const double* Y,
  const double* Z, const double* on, const Cluster& c, GroupSums& S)
{
  const double yx = c.Centre[0], yy = c.Centre[1], yz = c.Centre[2];
  const double count = static_cast<double>(c.End - c.Begin);
  const double Qxx = c.Second[0], Qyy = c.Second[1], Qzz = c.Second[2], Qxy = c.Second[3],
               Qxz = c.Second[4], Qyz = c.Second[5];
  const double trQ = Qxx + Qyy + Qzz;
  const double a = T.A, b = T.B;
  const double g0 = c.Constant[0], g1 = c.Constant[1], g2 = c.Constant[2];
  double G0 = 0, G1 = 0, G2 = 0, G3 = 0, G4 = 0, G5 = 0, G6 = 0, G7 = 0, G8 = 0;
  if constexpr (Linear)
  {
    G0 = c.Linear[0], G1 = c.Linear[1], G2 = c.Linear[2], G3 = c.Linear[3], G4 = c.Linear[4],
    G5 = c.Linear[5], G6 = c.Linear[6], G7 = c.Linear[7], G8 = c.Linear[8];
  }
  const double* h = c.ConstantMoment;
  const double* H = c.Moment;
  const double low = T.Low, high = T.High;
#pragma omp simd
  for (int l = 0; l < Lanes; ++l)
  {
    const double x0 = X[l], x1 = Y[l], x2 = Z[l];
    const double e0 = x0 - yx, e1 = x1 - yy, e2 = x2 - yz;
    // (Clamped as in AddTerm: a lane that opens this cluster may sit on its centroid, and
    // 0 x inf would spoil it.)
    const double d2 = e0 * e0 + e1 * e1 + e2 * e2;
    const double invR2 = 1.0 / (d2 > T.Hit2 ? d2 : T.Hit2);
    double sa, sb;
    PowersOf<Mode>(T, invR2, sa, sb);
    const double w = sa + sb;
    const double A1 = a * sa + b * sb;
    const double A2 = a * (a + 2) * sa + b * (b + 2) * sb;
    const double Qe0 = Qxx * e0 + Qxy * e1 + Qxz * e2;
    const double Qe1 = Qxy * e0 + Qyy * e1 + Qyz * e2;
    const double Qe2 = Qxz * e0 + Qyz * e1 + Qzz * e2;
    const double eQe = e0 * Qe0 + e1 * Qe1 + e2 * Qe2;
    const double mean = w + 0.5 * invR2 * (A2 * eQe * invR2 - A1 * trQ) / count;
    // (Selects, not branches: the lanes vectorise.)
    const double lo = low * w, hi = high * w;
    const double clamped = mean < lo ? lo : (mean > hi ? hi : mean);
    const double inRange = ((mean >= lo) & (mean <= hi)) ? 1.0 : 0.0;
    const double factor = clamped / w; // (used where clamped: low or high)
    const double we = clamped * on[l];
    double f0 = g0, f1 = g1, f2 = g2;
    if constexpr (Linear)
    {
      f0 += G0 * x0 + G1 * x1 + G2 * x2;
      f1 += G3 * x0 + G4 * x1 + G5 * x2;
      f2 += G6 * x0 + G7 * x1 + G8 * x2;
    }
    // The proposals' first moments: N gets -q e.P, P_k = H_k x + h_k (the weights' first
    // order, q = w'(R) / R = -A1 / R^2, times how the proposals vary across the cluster;
    // nothing for one motion or none).
    double P[3][3] = {};
    if constexpr (Kind == 0)
    {
      for (int k = 0; k < 3; ++k)
      {
        for (int r = 0; r < 3; ++r)
        {
          P[k][r] = h[3 * k + r];
          if constexpr (Linear)
          {
            P[k][r] +=
              H[9 * k + 3 * r] * x0 + H[9 * k + 3 * r + 1] * x1 + H[9 * k + 3 * r + 2] * x2;
          }
        }
      }
    }
    const double qm = -A1 * invR2 * on[l];
    const double T0 = e0 * P[0][0] + e1 * P[1][0] + e2 * P[2][0];
    const double T1 = e0 * P[0][1] + e1 * P[1][1] + e2 * P[2][1];
    const double T2 = e0 * P[0][2] + e1 * P[1][2] + e2 * P[2][2];
    if constexpr (Kind != 1) // (none: the proposals are zero)
    {
      S.N[0][l] += we * f0 - qm * T0;
      S.N[1][l] += we * f1 - qm * T1;
      S.N[2][l] += we * f2 - qm * T2;
    }
    S.W[l] += count * we;
    if constexpr (Jac)
    {
      if constexpr (Kind == 0)
      {
        // -grad(q T_r) = -T_r grad q - q (P_c[r] + sum_k e_k H_k[r][c]), grad q = A2 e / R^4.
        const double g2 = A2 * invR2 * invR2 * on[l];
        const double Tr[3] = { T0, T1, T2 };
        for (int r = 0; r < 3; ++r)
        {
          for (int cc = 0; cc < 3; ++cc)
          {
            double dS = P[cc][r];
            if constexpr (Linear)
            {
              dS += e0 * H[3 * r + cc] + e1 * H[9 + 3 * r + cc] + e2 * H[18 + 3 * r + cc];
            }
            const double ec = cc == 0 ? e0 : (cc == 1 ? e1 : e2);
            S.dN[3 * r + cc][l] += -Tr[r] * g2 * ec - qm * dS;
          }
        }
      }
      // grad w = -A1 e / R^2; grad of the correction:
      // [2 A2 Q e + e (-(A3 + 4 A2) e^T Q e / R^2 + (A1' + 2 A1) tr Q)] / (2 R^4 count),
      // A3 = a^2 (a+2) sa + b^2 (b+2) sb, A1' = a^2 sa + b^2 sb.
      const double A3 = a * a * (a + 2) * sa + b * b * (b + 2) * sb;
      const double A1p = a * a * sa + b * b * sb;
      const double radial = -A1 * invR2;
      const double k = 0.5 * invR2 * invR2 / count;
      const double along = (-(A3 + 4 * A2) * eQe * invR2 + (A1p + 2 * A1) * trQ);
      const double out = 1.0 - inRange;
      const double d0 =
        inRange * (radial * e0 + k * (2 * A2 * Qe0 + along * e0)) + out * factor * radial * e0;
      const double d1 =
        inRange * (radial * e1 + k * (2 * A2 * Qe1 + along * e1)) + out * factor * radial * e1;
      const double d2 =
        inRange * (radial * e2 + k * (2 * A2 * Qe2 + along * e2)) + out * factor * radial * e2;
      const double q0 = d0 * on[l], q1 = d1 * on[l], q2 = d2 * on[l];
      S.dW[0][l] += count * q0;
      S.dW[1][l] += count * q1;
      S.dW[2][l] += count * q2;
      if constexpr (Kind != 1)
      {
        S.dN[0][l] += f0 * q0 + we * G0;
        S.dN[1][l] += f0 * q1 + we * G1;
        S.dN[2][l] += f0 * q2 + we * G2;
        S.dN[3][l] += f1 * q0 + we * G3;
        S.dN[4][l] += f1 * q1 + we * G4;
        S.dN[5][l] += f1 * q2 + we * G5;
        S.dN[6][l] += f2 * q0 + we * G6;
        S.dN[7][l] += f2 * q1 + we * G7;
        S.dN[8][l] += f2 * q2 + we * G8;
      }
    }
  }
}

// One group of Lanes points: the tree walked once, each cluster summed as one term for the
// lanes where it is far enough (the same test as for a point alone, so a point's result
// does not depend on its group), opened for the others. Leaves are summed node by node;
// a lane closer than Hit2 to a node records it (hit[l]) and takes its proposal after.
template <bool Jac, int Mode, bool Linear>
DEFORM_IDW_INLINE void SumGroup(
  const Tree& T, const double* X, const double* Y, const double* Z, GroupSums& S, long long* hit)
{
  std::fill(&S.W[0], &S.W[0] + Lanes, 0.0);
  std::fill(&S.N[0][0], &S.N[0][0] + 3 * Lanes, 0.0);
  if (Jac)
  {
    std::fill(&S.dW[0][0], &S.dW[0][0] + 3 * Lanes, 0.0);
    std::fill(&S.dN[0][0], &S.dN[0][0] + 9 * Lanes, 0.0);
  }
  std::fill(hit, hit + Lanes, -1LL);
  // Each lane's share of a cluster: 1 at the root; a cluster in the blend band gives
  // lambda of it to its own term and 1 - lambda to its children.
  struct Item
  {
    int Cluster;
    alignas(64) double Share[Lanes];
  };
  Item stack[128];
  int top = 0;
  stack[0].Cluster = 0;
  std::fill(stack[0].Share, stack[0].Share + Lanes, 1.0);
  top = 1;
  alignas(64) double term[Lanes], rest[Lanes];
  while (top > 0)
  {
    const Item& item = stack[--top];
    const Cluster& c = T.Clusters[item.Cluster];
    const double rho2 = c.Radius * c.Radius;
    const double cx = c.Centre[0], cy = c.Centre[1], cz = c.Centre[2];
    // (open = 0: every cluster opened, the exact sum.)
    const double open = T.Open, band = T.Open > 0 ? 1.0 / (T.Open - T.BlendOpen) : 0.0;
    const double hit2 = T.Hit2;
    double termSum = 0.0, restSum = 0.0;
#pragma omp simd reduction(+ : termSum, restSum)
    for (int l = 0; l < Lanes; ++l)
    {
      const double e0 = X[l] - cx, e1 = Y[l] - cy, e2 = Z[l] - cz;
      const double r2 = e0 * e0 + e1 * e1 + e2 * e2;
      // lambda: 1 for rho / r <= 0.75 t, 0 for rho / r >= t, smooth between; a point at
      // the centre (of a one-node cluster too, radius 0) always opens it.
      const double u = r2 > hit2 ? std::sqrt(rho2 / r2) : 1e300;
      const double v0 = open > 0 ? (open - u) * band : -1.0;
      const double v = v0 < 0 ? 0.0 : (v0 > 1 ? 1.0 : v0);
      const double lambda = v * v * (3.0 - 2.0 * v);
      term[l] = item.Share[l] * lambda;
      rest[l] = item.Share[l] - term[l];
      termSum += term[l];
      restSum += rest[l];
    }
    const bool anyTerm = termSum > 0, anyRest = restSum > 0;
    if (anyTerm)
    {
      switch (c.Kind)
      {
        case 1:
          AddClusterTerm<Jac, Mode, false, 1>(T, X, Y, Z, term, c, S);
          break;
        case 2:
          AddClusterTerm<Jac, Mode, Linear, 2>(T, X, Y, Z, term, c, S);
          break;
        default:
          AddClusterTerm<Jac, Mode, Linear, 0>(T, X, Y, Z, term, c, S);
      }
    }
    if (!anyRest)
    {
      continue;
    }
    if (c.Left >= 0)
    {
      // (A fixed order, so that every point's terms are summed in the same order.)
      const int left = c.Left, right = c.Right;
      Item& r = stack[top++]; // (overwrites `item`: its shares are in `rest`)
      r.Cluster = right;
      std::copy(rest, rest + Lanes, r.Share);
      Item& l = stack[top++];
      l.Cluster = left;
      std::copy(rest, rest + Lanes, l.Share);
      continue;
    }
    for (Eigen::Index j = c.Begin; j < c.End; ++j)
    {
      const double nx = T.NodeX[j], ny = T.NodeY[j], nz = T.NodeZ[j];
      alignas(64) double live[Lanes];
      bool anyHit = false;
      for (int l = 0; l < Lanes; ++l)
      {
        const double e0 = X[l] - nx, e1 = Y[l] - ny, e2 = Z[l] - nz;
        const bool isHit = rest[l] > 0 && e0 * e0 + e1 * e1 + e2 * e2 <= T.Hit2;
        anyHit = anyHit || isHit;
        live[l] = isHit ? 0.0 : rest[l];
      }
      if (anyHit) // (rare: a point on a node)
      {
        for (int l = 0; l < Lanes; ++l)
        {
          if (live[l] == 0 && rest[l] > 0 && hit[l] < 0)
          {
            hit[l] = j;
          }
        }
      }
      const double* m = T.Motion + 12 * j;
      AddTerm<Jac, Mode, Linear>(T, X, Y, Z, live, nx, ny, nz, 1.0, m, m + 9, S);
    }
  }
}

// The instances, each compiled for AVX2 and for the baseline where GCC can (x86-64; Clang
// does not inline the always_inline helpers into target clones).
#if DEFORM_X86_SIMD && !defined(__clang__)
#define DEFORM_IDW_CLONES DEFORM_CLONES_AVX2
#else
#define DEFORM_IDW_CLONES
#endif
#define DEFORM_IDW_GROUP(NAME, JAC, MODE, LINEAR)                                                  \
  DEFORM_IDW_CLONES void NAME(const Tree& T, const double* X, const double* Y, const double* Z,    \
    GroupSums& S, long long* hit)                                                                  \
  {                                                                                                \
    SumGroup<JAC, MODE, LINEAR>(T, X, Y, Z, S, hit);                                               \
  }
DEFORM_IDW_GROUP(Group000, false, Generic, false)
DEFORM_IDW_GROUP(Group001, false, Generic, true)
DEFORM_IDW_GROUP(Group010, false, Cubic, false)
DEFORM_IDW_GROUP(Group011, false, Cubic, true)
DEFORM_IDW_GROUP(Group020, false, Integer, false)
DEFORM_IDW_GROUP(Group021, false, Integer, true)
DEFORM_IDW_GROUP(Group100, true, Generic, false)
DEFORM_IDW_GROUP(Group101, true, Generic, true)
DEFORM_IDW_GROUP(Group110, true, Cubic, false)
DEFORM_IDW_GROUP(Group111, true, Cubic, true)
DEFORM_IDW_GROUP(Group120, true, Integer, false)
DEFORM_IDW_GROUP(Group121, true, Integer, true)
#undef DEFORM_IDW_GROUP
#undef DEFORM_IDW_CLONES
#undef DEFORM_IDW_INLINE

using GroupFunction = void (*)(
  const Tree&, const double*, const double*, const double*, GroupSums&, long long*);
// [jacobians][mode][linear]
constexpr GroupFunction Groups[2][3][2] = { { { Group000, Group001 }, { Group010, Group011 },
                                              { Group020, Group021 } },
  { { Group100, Group101 }, { Group110, Group111 }, { Group120, Group121 } } };

// 30-bit Morton code of a point in [0, 1)^3 (10 bits per axis).
std::uint32_t Morton(double x, double y, double z)
{
  auto spread = [](double v)
  {
    std::uint32_t b = static_cast<std::uint32_t>(std::min(std::max(v, 0.0), 0.999999) * 1024.0);
    b = (b | (b << 16)) & 0x030000FFu;
    b = (b | (b << 8)) & 0x0300F00Fu;
    b = (b | (b << 4)) & 0x030C30C3u;
    b = (b | (b << 2)) & 0x09249249u;
    return b;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}
} // namespace

void InverseDistanceInterpolant::MapNodes(double* out) const
{
  for (Eigen::Index j = 0; j < this->Nodes.rows(); ++j)
  {
    const double* m = this->Motion.data() + 12 * j;
    const double x[3] = { this->Nodes(j, 0), this->Nodes(j, 1), this->Nodes(j, 2) };
    double* y = out + 3 * this->Order[static_cast<std::size_t>(j)];
    for (int r = 0; r < 3; ++r)
    {
      y[r] = x[r] + m[3 * r] * x[0] + m[3 * r + 1] * x[1] + m[3 * r + 2] * x[2] + m[9 + r];
    }
  }
}

Eigen::MatrixXd InverseDistanceInterpolant::EstimateRotations(
  const Eigen::MatrixX3d& D, int neighbours) const
{
  const Eigen::Index k = this->Nodes.rows();
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(k, 9);
  R.col(0).setOnes();
  R.col(4).setOnes();
  R.col(8).setOnes();
  if (D.rows() != k || k < 3)
  {
    return R;
  }
  const std::size_t K =
    static_cast<std::size_t>(std::max(3, std::min<int>(neighbours, static_cast<int>(k))));
  std::vector<std::pair<double, Eigen::Index>> heap; // the K nearest so far (a max-heap)
  std::vector<int> stack;
  for (Eigen::Index j = 0; j < k; ++j) // (tree order)
  {
    const Eigen::RowVector3d x = this->Nodes.row(j);
    heap.clear();
    stack.assign(1, 0);
    while (!stack.empty())
    {
      const Cluster& c = this->Clusters[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      const double gap =
        (x - Eigen::RowVector3d(c.Centre[0], c.Centre[1], c.Centre[2])).norm() - c.Radius;
      if (heap.size() == K && gap > 0 && gap * gap >= heap.front().first)
      {
        continue; // (nothing in it is nearer than the K-th so far)
      }
      if (c.Left >= 0)
      {
        stack.push_back(c.Left);
        stack.push_back(c.Right);
        continue;
      }
      for (Eigen::Index q = c.Begin; q < c.End; ++q)
      {
        const double d2 = (this->Nodes.row(q) - x).squaredNorm();
        if (heap.size() < K)
        {
          heap.emplace_back(d2, q);
          std::push_heap(heap.begin(), heap.end());
        }
        else if (d2 < heap.front().first)
        {
          std::pop_heap(heap.begin(), heap.end());
          heap.back() = { d2, q };
          std::push_heap(heap.begin(), heap.end());
        }
      }
    }
    // Kabsch over them.
    Eigen::RowVector3d p0 = Eigen::RowVector3d::Zero(), q0 = p0;
    bool moves = false;
    for (const auto& h : heap)
    {
      const Eigen::Index i = this->Order[static_cast<std::size_t>(h.second)];
      p0 += this->Nodes.row(h.second);
      q0 += this->Nodes.row(h.second) + D.row(i);
      moves = moves || D.row(i).squaredNorm() > 0;
    }
    if (!moves)
    {
      continue;
    }
    p0 /= static_cast<double>(heap.size());
    q0 /= static_cast<double>(heap.size());
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (const auto& h : heap)
    {
      const Eigen::Index i = this->Order[static_cast<std::size_t>(h.second)];
      H +=
        (this->Nodes.row(h.second) - p0).transpose() * (this->Nodes.row(h.second) + D.row(i) - q0);
    }
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d s = svd.singularValues();
    if (!(s[1] > 1e-12 * s[0])) // collinear (or one point): the rotation is not determined
    {
      continue;
    }
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Eigen::Matrix3d rotation = svd.matrixV() * F * svd.matrixU().transpose();
    const Eigen::Index i = this->Order[static_cast<std::size_t>(j)];
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        R(i, 3 * r + c) = rotation(r, c);
      }
    }
  }
  return R;
}

void InverseDistanceInterpolant::MapPoints(
  std::size_t n, const double* in, double* out, double* jacobians) const
{
  if (n == 0)
  {
    return;
  }
  if (!this->Moving)
  {
    std::copy(in, in + 3 * n, out);
    for (std::size_t p = 0; jacobians && p < n; ++p)
    {
      double* J = jacobians + 9 * p;
      std::fill(J, J + 9, 0.0);
      J[0] = J[4] = J[8] = 1.0;
    }
    return;
  }
  Tree T;
  T.Clusters = this->Clusters.data();
  T.NodeX = this->NodeX.data();
  T.NodeY = this->NodeY.data();
  T.NodeZ = this->NodeZ.data();
  T.Motion = this->Motion.data();
  T.A = this->Options.FarExponent;
  T.B = this->Options.NearExponent;
  T.InvL = 1.0 / this->Length;
  T.RatioB = std::pow(this->Influence / this->Length, T.B);
  T.Open = this->Options.OpeningRatio;
  T.Open2 = T.Open * T.Open;
  T.BlendOpen = BlendStart * T.Open;
  // A node closer than this (relative to the nodes' extent) is hit: d = D_i there.
  T.Hit2 = std::max(std::pow(1e-12 * this->Clusters[0].Radius, 2), 1e-300);
  T.Low = std::pow(1 + T.Open, -T.B);
  T.High = std::pow(1 - T.Open, -T.B);
  const bool whole =
    T.B <= 15 && T.A == std::floor(T.A) && T.B == std::floor(T.B); // (b <= 12: SetNodes)
  T.IntA = whole ? static_cast<int>(T.A) : 0;
  T.IntB = whole ? static_cast<int>(T.B) : 0;
  const int mode = T.A == 3.0 && T.B == 5.0 ? Cubic : whole ? Integer : Generic;
  const GroupFunction sum = Groups[jacobians ? 1 : 0][mode][this->HasLinear ? 1 : 0];

  // Nearby points in the same group (Morton order), so that they open the same clusters.
  double lo[3] = { in[0], in[1], in[2] }, hi[3] = { in[0], in[1], in[2] };
  for (std::size_t p = 0; p < n; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], in[3 * p + c]);
      hi[c] = std::max(hi[c], in[3 * p + c]);
    }
  }
  const double extent = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300 });
  std::vector<std::pair<std::uint32_t, std::size_t>> order(n);
  for (std::size_t p = 0; p < n; ++p)
  {
    order[p] = { Morton((in[3 * p] - lo[0]) / extent, (in[3 * p + 1] - lo[1]) / extent,
                   (in[3 * p + 2] - lo[2]) / extent),
      p };
  }
  std::sort(order.begin(), order.end());

  GroupSums S;
  for (std::size_t s = 0; s < n; s += Lanes)
  {
    const std::size_t m = std::min<std::size_t>(Lanes, n - s);
    alignas(64) double X[Lanes], Y[Lanes], Z[Lanes];
    std::size_t index[Lanes];
    for (std::size_t l = 0; l < Lanes; ++l)
    {
      index[l] = order[s + std::min(l, m - 1)].second; // pad with the last point
      X[l] = in[3 * index[l]];
      Y[l] = in[3 * index[l] + 1];
      Z[l] = in[3 * index[l] + 2];
    }
    long long hit[Lanes];
    sum(T, X, Y, Z, S, hit);
    for (std::size_t l = 0; l < m; ++l)
    {
      const std::size_t p = index[l];
      const double x[3] = { X[l], Y[l], Z[l] };
      double* y = out + 3 * p;
      double* J = jacobians ? jacobians + 9 * p : nullptr;
      if (hit[l] >= 0)
      {
        // The limit at a node: its own proposal (the other weights vanish as r^a, a > 1).
        const double* g = this->Motion.data() + 12 * hit[l];
        for (int r = 0; r < 3; ++r)
        {
          y[r] = x[r] + g[3 * r] * x[0] + g[3 * r + 1] * x[1] + g[3 * r + 2] * x[2] + g[9 + r];
          for (int c = 0; J && c < 3; ++c)
          {
            J[3 * r + c] = (r == c ? 1.0 : 0.0) + g[3 * r + c];
          }
        }
        continue;
      }
      // d = N / W; its Jacobian (dN - d grad W^T) / W.
      double d[3];
      for (int r = 0; r < 3; ++r)
      {
        d[r] = S.N[r][l] / S.W[l];
        y[r] = x[r] + d[r];
      }
      for (int r = 0; J && r < 3; ++r)
      {
        for (int c = 0; c < 3; ++c)
        {
          J[3 * r + c] = (r == c ? 1.0 : 0.0) + (S.dN[3 * r + c][l] - d[r] * S.dW[c][l]) / S.W[l];
        }
      }
    }
  }
}
} // namespace deform
