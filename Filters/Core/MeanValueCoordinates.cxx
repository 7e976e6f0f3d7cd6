#include "MeanValueCoordinates.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform
{
void MeanValueCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon)
{
  const Eigen::Index n = vertices.rows();
  weights.setZero(n);
  if (n == 0)
  {
    return;
  }
  // Unit vectors from x to the vertices, and their distances.
  std::vector<double> d(n);
  Eigen::MatrixX3d u(n, 3);
  for (Eigen::Index j = 0; j < n; ++j)
  {
    const Eigen::Vector3d v = vertices.row(j).transpose() - x;
    d[j] = v.norm();
    if (d[j] < epsilon)
    {
      weights[j] = 1.0; // x is on vertex j
      return;
    }
    u.row(j) = v.transpose() / d[j];
  }

  double total = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const int v[3] = { triangles(t, 0), triangles(t, 1), triangles(t, 2) };
    double theta[3];
    double l[3];
    for (int i = 0; i < 3; ++i)
    {
      l[i] = (u.row(v[(i + 1) % 3]) - u.row(v[(i + 2) % 3])).norm();
      theta[i] = 2.0 * std::asin(std::min(1.0, l[i] / 2.0));
    }
    const double h = (theta[0] + theta[1] + theta[2]) / 2.0;
    if (M_PI - h < epsilon)
    {
      // x lies on this triangle: its 2D barycentric coordinates.
      weights.setZero(n);
      double sum = 0.0;
      for (int i = 0; i < 3; ++i)
      {
        const double w = std::sin(theta[i]) * d[v[(i + 2) % 3]] * d[v[(i + 1) % 3]];
        weights[v[i]] += w;
        sum += w;
      }
      weights /= sum;
      return;
    }
    double c[3];
    double s[3];
    // sign(det[u1, u2, u3]) = sign(u1 . (u2 x u3)): which side of the triangle x is on.
    const Eigen::RowVector3d a = u.row(v[0]), b = u.row(v[1]), e = u.row(v[2]);
    const double det = a[0] * (b[1] * e[2] - b[2] * e[1]) - a[1] * (b[0] * e[2] - b[2] * e[0]) +
      a[2] * (b[0] * e[1] - b[1] * e[0]);
    const double sign = det < 0 ? -1.0 : 1.0;
    bool coplanar = false;
    for (int i = 0; i < 3; ++i)
    {
      c[i] = 2.0 * std::sin(h) * std::sin(h - theta[i]) /
          (std::sin(theta[(i + 1) % 3]) * std::sin(theta[(i + 2) % 3])) -
        1.0;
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
      const double w = (theta[i] - c[next] * theta[prev] - c[prev] * theta[next]) /
        (d[v[i]] * std::sin(theta[next]) * s[prev]);
      weights[v[i]] += w;
      total += w;
    }
  }
  if (total != 0.0)
  {
    weights /= total;
  }
}
} // namespace deform
