#include "MeanValueCage.h"

#include "VectorMath.h"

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

void MeanValueCage::Coordinates(
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon) const
{
  const Eigen::Index n = this->Vertices.rows();
  weights.setZero(n);
  if (n == 0)
  {
    return;
  }
  // Scratch per thread: unit vectors from x to the vertices and their distances; per edge
  // the angle theta it spans from x and the sine and cosine of theta / 2.
  thread_local std::vector<double> scratch;
  const Eigen::Index E = this->Edges.rows();
  scratch.resize(static_cast<std::size_t>(4 * n + 3 * E));
  double* d = scratch.data();
  double* u = d + n; // n x 3
  double* theta = u + 3 * n;
  double* sinHalf = theta + E;
  double* cosHalf = sinHalf + E;
  for (Eigen::Index j = 0; j < n; ++j)
  {
    const double v[3] = { this->Vertices(j, 0) - x[0], this->Vertices(j, 1) - x[1],
      this->Vertices(j, 2) - x[2] };
    d[j] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (d[j] < epsilon)
    {
      weights[j] = 1.0; // x is on vertex j
      return;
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
    const double* a = u + 3 * this->Edges(e, 0);
    const double* b = u + 3 * this->Edges(e, 1);
    const double l = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
      (a[2] - b[2]) * (a[2] - b[2]));
    const double m = std::sqrt((a[0] + b[0]) * (a[0] + b[0]) + (a[1] + b[1]) * (a[1] + b[1]) +
      (a[2] + b[2]) * (a[2] + b[2]));
    const double r = std::sqrt(l * l + m * m); // 2, up to rounding
    sinHalf[e] = l / r;
    cosHalf[e] = m / r;
  }
  vectormath::Atan2(sinHalf, cosHalf, theta, static_cast<std::size_t>(E));
  for (Eigen::Index e = 0; e < E; ++e)
  {
    theta[e] *= 2.0;
  }

  double total = 0.0;
  for (Eigen::Index t = 0; t < this->Triangles.rows(); ++t)
  {
    const int v[3] = { this->Triangles(t, 0), this->Triangles(t, 1), this->Triangles(t, 2) };
    double th[3], sa[3], ca[3], sinTheta[3];
    for (int i = 0; i < 3; ++i)
    {
      const int e = this->TriangleEdges(t, i);
      th[i] = theta[e];
      sa[i] = sinHalf[e];
      ca[i] = cosHalf[e];
      sinTheta[i] = 2.0 * sa[i] * ca[i];
    }
    const double h = (th[0] + th[1] + th[2]) / 2.0;
    if (M_PI - h < epsilon)
    {
      // x lies on this triangle: its 2D barycentric coordinates.
      weights.setZero(n);
      double sum = 0.0;
      for (int i = 0; i < 3; ++i)
      {
        const double w = sinTheta[i] * d[v[(i + 2) % 3]] * d[v[(i + 1) % 3]];
        weights[v[i]] += w;
        sum += w;
      }
      weights /= sum;
      return;
    }
    // sin(h) and sin(h - theta_i), h = sum of the half-angles, by the addition formulas.
    const double sinH =
      sa[0] * ca[1] * ca[2] + ca[0] * sa[1] * ca[2] + ca[0] * ca[1] * sa[2] - sa[0] * sa[1] * sa[2];
    // sign(det[u1, u2, u3]): which side of the triangle x is on.
    const double* a = u + 3 * v[0];
    const double* b = u + 3 * v[1];
    const double* e = u + 3 * v[2];
    const double det = a[0] * (b[1] * e[2] - b[2] * e[1]) - a[1] * (b[0] * e[2] - b[2] * e[0]) +
      a[2] * (b[0] * e[1] - b[1] * e[0]);
    if (std::abs(det) <= epsilon)
    {
      continue; // x is outside this triangle, in its plane: no contribution
    }
    const double sign = det < 0 ? -1.0 : 1.0;
    double c[3], s[3];
    bool coplanar = false;
    for (int i = 0; i < 3; ++i)
    {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const double sinRest =
        (sa[j] * ca[k] + ca[j] * sa[k]) * ca[i] - (ca[j] * ca[k] - sa[j] * sa[k]) * sa[i];
      c[i] = 2.0 * sinH * sinRest / (sinTheta[j] * sinTheta[k]) - 1.0;
      s[i] = sign * std::sqrt(std::max(0.0, 1.0 - c[i] * c[i]));
      coplanar |= std::abs(s[i]) <= epsilon;
    }
    if (coplanar)
    {
      continue; // x is outside this triangle, in its plane: no contribution
    }
    for (int i = 0; i < 3; ++i)
    {
      const int next = (i + 1) % 3;
      const int prev = (i + 2) % 3;
      const double w =
        (th[i] - c[next] * th[prev] - c[prev] * th[next]) / (d[v[i]] * sinTheta[next] * s[prev]);
      weights[v[i]] += w;
      total += w;
    }
  }
  if (total != 0.0)
  {
    weights /= total;
  }
}

void MeanValueCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon)
{
  MeanValueCage(vertices, triangles).Coordinates(x, weights, epsilon);
}
} // namespace deform
