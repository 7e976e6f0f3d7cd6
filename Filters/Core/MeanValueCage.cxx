#include "MeanValueCage.h"

#include "VectorMath.h"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace deform
{
MeanValueCage::MeanValueCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
  : Vertices(vertices)
  , Triangles(triangles)
{
  std::map<std::pair<int, int>, int> index;
  std::vector<std::pair<int, int>> edges;
  this->TriangleEdges.resize(triangles.rows(), 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int i = 0; i < 3; ++i)
    {
      const int a = triangles(t, (i + 1) % 3), b = triangles(t, (i + 2) % 3);
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto found = index.find(key);
      if (found == index.end())
      {
        found = index.emplace(key, static_cast<int>(edges.size())).first;
        edges.push_back(key);
      }
      this->TriangleEdges(t, i) = found->second;
    }
  }
  this->Edges.resize(static_cast<Eigen::Index>(edges.size()), 2);
  for (std::size_t e = 0; e < edges.size(); ++e)
  {
    this->Edges(static_cast<Eigen::Index>(e), 0) = edges[e].first;
    this->Edges(static_cast<Eigen::Index>(e), 1) = edges[e].second;
  }
}

namespace
{
// Forward-mode derivatives: a value and its gradient with respect to x.
using Dual = Eigen::AutoDiffScalar<Eigen::Vector3d>;

inline double Value(double v)
{
  return v;
}
inline double Value(const Dual& v)
{
  return v.value();
}
inline double NonNegative(double v)
{
  return std::max(0.0, v);
}
inline Dual NonNegative(const Dual& v)
{
  return v.value() > 0.0 ? v : Dual(0.0, Eigen::Vector3d::Zero());
}
// out = atan2(y, x), batched (vectorised) for doubles.
inline void Atan2(const double* y, const double* x, double* out, std::size_t n)
{
  vectormath::Atan2(y, x, out, n);
}
inline void Atan2(const Dual* y, const Dual* x, Dual* out, std::size_t n)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    const double a = y[i].value(), b = x[i].value();
    out[i] = Dual(std::atan2(a, b),
      Eigen::Vector3d((b * y[i].derivatives() - a * x[i].derivatives()) / (a * a + b * b)));
  }
}

// The mean value coordinates of x (3 values of T) into weights (n values, zeroed here), for
// T = double, or Dual for their gradients too. `scratch` is the caller's (per thread).
// Returns whether a special case of the paper's evaluation was taken (x on a vertex or a
// face, or in the plane of a face beside it), where the dual numbers' derivatives are those
// of the special case's formula, not of the coordinates.
template <typename T>
bool MeanValueWeights(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::MatrixX2i& edges, const Eigen::MatrixX3i& triangleEdges, const T* x, T* weights,
  double epsilon, std::vector<T>& scratch)
{
  using std::sqrt;
  bool special = false;
  const Eigen::Index n = vertices.rows();
  std::fill(weights, weights + n, T(0.0));
  if (n == 0)
  {
    return false;
  }
  // Scratch: unit vectors from x to the vertices and their distances; per edge the angle
  // theta it spans from x and the sine and cosine of theta / 2.
  const Eigen::Index E = edges.rows();
  scratch.resize(static_cast<std::size_t>(4 * n + 3 * E));
  T* d = scratch.data();
  T* u = d + n; // n x 3
  T* theta = u + 3 * n;
  T* sinHalf = theta + E;
  T* cosHalf = sinHalf + E;
  for (Eigen::Index j = 0; j < n; ++j)
  {
    const T v[3] = { vertices(j, 0) - x[0], vertices(j, 1) - x[1], vertices(j, 2) - x[2] };
    d[j] = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (Value(d[j]) < epsilon)
    {
      weights[j] = T(1.0); // x is on vertex j
      return true;
    }
    for (int c = 0; c < 3; ++c)
    {
      u[3 * j + c] = v[c] / d[j];
    }
  }
  // theta = 2 atan2(|u_a - u_b|, |u_a + u_b|): accurate also near pi (x on the edge),
  // where the paper's 2 asin(|u_a - u_b| / 2) loses half the digits. The atan2 calls run
  // batched (vectorised) over the edges.
  for (Eigen::Index e = 0; e < E; ++e)
  {
    const T* a = u + 3 * edges(e, 0);
    const T* b = u + 3 * edges(e, 1);
    const T l = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
      (a[2] - b[2]) * (a[2] - b[2]));
    const T m = sqrt((a[0] + b[0]) * (a[0] + b[0]) + (a[1] + b[1]) * (a[1] + b[1]) +
      (a[2] + b[2]) * (a[2] + b[2]));
    const T r = sqrt(l * l + m * m); // 2, up to rounding
    sinHalf[e] = l / r;
    cosHalf[e] = m / r;
  }
  Atan2(sinHalf, cosHalf, theta, static_cast<std::size_t>(E));
  for (Eigen::Index e = 0; e < E; ++e)
  {
    theta[e] *= 2.0;
  }

  T total(0.0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const int v[3] = { triangles(t, 0), triangles(t, 1), triangles(t, 2) };
    T th[3], sa[3], ca[3], sinTheta[3];
    for (int i = 0; i < 3; ++i)
    {
      const int e = triangleEdges(t, i);
      th[i] = theta[e];
      sa[i] = sinHalf[e];
      ca[i] = cosHalf[e];
      sinTheta[i] = 2.0 * sa[i] * ca[i];
    }
    const T h = (th[0] + th[1] + th[2]) / 2.0;
    if (M_PI - Value(h) < epsilon)
    {
      // x lies on this triangle: its 2D barycentric coordinates.
      std::fill(weights, weights + n, T(0.0));
      T sum(0.0);
      for (int i = 0; i < 3; ++i)
      {
        const T w = sinTheta[i] * d[v[(i + 2) % 3]] * d[v[(i + 1) % 3]];
        weights[v[i]] += w;
        sum += w;
      }
      for (Eigen::Index j = 0; j < n; ++j)
      {
        weights[j] /= sum;
      }
      return true;
    }
    // sin(h) and sin(h - theta_i), h = sum of the half-angles, by the addition formulas.
    const T sinH =
      sa[0] * ca[1] * ca[2] + ca[0] * sa[1] * ca[2] + ca[0] * ca[1] * sa[2] - sa[0] * sa[1] * sa[2];
    // sign(det[u1, u2, u3]): which side of the triangle x is on.
    const T* a = u + 3 * v[0];
    const T* b = u + 3 * v[1];
    const T* e = u + 3 * v[2];
    const double det = Value(a[0] * (b[1] * e[2] - b[2] * e[1]) -
      a[1] * (b[0] * e[2] - b[2] * e[0]) + a[2] * (b[0] * e[1] - b[1] * e[0]));
    if (std::abs(det) <= epsilon)
    {
      special = true;
      continue; // x is outside this triangle, in its plane: no contribution
    }
    const double sign = det < 0 ? -1.0 : 1.0;
    T c[3], s[3];
    bool coplanar = false;
    for (int i = 0; i < 3; ++i)
    {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const T sinRest =
        (sa[j] * ca[k] + ca[j] * sa[k]) * ca[i] - (ca[j] * ca[k] - sa[j] * sa[k]) * sa[i];
      c[i] = 2.0 * sinH * sinRest / (sinTheta[j] * sinTheta[k]) - 1.0;
      s[i] = sign * sqrt(NonNegative(1.0 - c[i] * c[i]));
      coplanar |= std::abs(Value(s[i])) <= epsilon;
    }
    if (coplanar)
    {
      special = true;
      continue; // x is outside this triangle, in its plane: no contribution
    }
    for (int i = 0; i < 3; ++i)
    {
      const int next = (i + 1) % 3;
      const int prev = (i + 2) % 3;
      const T w =
        (th[i] - c[next] * th[prev] - c[prev] * th[next]) / (d[v[i]] * sinTheta[next] * s[prev]);
      weights[v[i]] += w;
      total += w;
    }
  }
  if (Value(total) != 0.0)
  {
    for (Eigen::Index j = 0; j < n; ++j)
    {
      weights[j] /= total;
    }
  }
  return special;
}
} // namespace

void MeanValueCage::Coordinates(
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon) const
{
  thread_local std::vector<double> scratch;
  weights.resize(this->Vertices.rows());
  MeanValueWeights(this->Vertices, this->Triangles, this->Edges, this->TriangleEdges, x.data(),
    weights.data(), epsilon, scratch);
}

void MeanValueCage::CoordinatesAndGradients(const Eigen::Vector3d& x, Eigen::VectorXd& weights,
  Eigen::MatrixX3d& gradients, double epsilon) const
{
  thread_local std::vector<Dual> scratch;
  thread_local std::vector<Dual> w;
  const Eigen::Index n = this->Vertices.rows();
  const Dual p[3] = { Dual(x[0], Eigen::Vector3d::UnitX()), Dual(x[1], Eigen::Vector3d::UnitY()),
    Dual(x[2], Eigen::Vector3d::UnitZ()) };
  w.resize(static_cast<std::size_t>(n));
  const bool special = MeanValueWeights(this->Vertices, this->Triangles, this->Edges,
    this->TriangleEdges, p, w.data(), epsilon, scratch);
  weights.resize(n);
  gradients.resize(n, 3);
  for (Eigen::Index j = 0; j < n; ++j)
  {
    weights[j] = w[j].value();
    gradients.row(j) = w[j].derivatives().transpose();
  }
  if (special && n > 0)
  {
    // Central differences, step 1e-5 of the cage's size: the coordinates are smooth across
    // a face's plane beside the face; on the cage, the two sides' mean.
    const double h =
      1e-5 * (this->Vertices.colwise().maxCoeff() - this->Vertices.colwise().minCoeff()).norm();
    Eigen::VectorXd plus, minus;
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      this->Coordinates(x + step, plus, epsilon);
      this->Coordinates(x - step, minus, epsilon);
      gradients.col(c) = (plus - minus) / (2.0 * h);
    }
  }
}

void MeanValueCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon)
{
  MeanValueCage(vertices, triangles).Coordinates(x, weights, epsilon);
}
} // namespace deform
