#include "MeanValueCage.h"

#include "CageGeometry.h"
#include "DeformSIMD.h"
#include "VectorMath.h"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform
{
MeanValueCage::MeanValueCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
  : Vertices(vertices)
  , Triangles(triangles)
{
  // The edge opposite corner i runs from corner i + 1 to corner i + 2.
  Eigen::MatrixX3i fromCorner;
  EdgeTable(triangles, this->Edges, fromCorner);
  this->TriangleEdges.resize(triangles.rows(), 3);
  for (int i = 0; i < 3; ++i)
  {
    this->TriangleEdges.col(i) = fromCorner.col((i + 1) % 3);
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

// Points evaluated together by MeanValueLanes.
constexpr std::size_t Lanes = 8;

// The first step of both lane kernels (inlined into each clone, so vectorised there): per
// cage vertex j and lane l, invD[j * Lanes + l] = 1 / |p_j - x_l| and the unit vector u
// towards p_j (u[(3 j + c) * Lanes + l]); special[l] |= x_l is on a vertex.
DEFORM_ALWAYS_INLINE void UnitVectorsToVertices(const double* vx, const double* vy,
  const double* vz, std::size_t n, const double* x, double epsilon, double* invD, double* u,
  int* special)
{
  constexpr std::size_t L = Lanes;
  for (std::size_t j = 0; j < n; ++j)
  {
    double* invDj = invD + j * L;
    double* uj = u + 3 * j * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      const double v0 = vx[j] - x[l], v1 = vy[j] - x[L + l], v2 = vz[j] - x[2 * L + l];
      const double dist = std::sqrt(v0 * v0 + v1 * v1 + v2 * v2);
      const double inv = 1.0 / dist;
      invDj[l] = inv;
      special[l] |= dist < epsilon ? 1 : 0;
      uj[l] = v0 * inv;
      uj[L + l] = v1 * inv;
      uj[2 * L + l] = v2 * inv;
    }
  }
}

// theta = 2 atan2(sin(theta / 2), cos(theta / 2)) for `count` values.
DEFORM_ALWAYS_INLINE void Angles(
  const double* sinHalf, const double* cosHalf, double* theta, std::size_t count)
{
  vectormath::Atan2(sinHalf, cosHalf, theta, count);
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i)
  {
    theta[i] *= 2.0;
  }
}

// MeanValueWeights<double> for Lanes points at once, each loop over the lanes vectorised.
// The same evaluation, with reciprocals shared where that spares divisions (one per
// triangle instead of six): the same values up to rounding. Column pointers of the cage: vx, vy, vz
// (n), the triangles' corners t[0..2] and opposite edges te[0..2] (m), the edges' ends e0, e1 (E).
// x:       3 x Lanes, the points (x[c * Lanes + l]).
// scratch: (4 n + 4 E) x Lanes doubles.
// acc:     out, n x Lanes (acc[j * Lanes + l]): the weights before normalisation.
// total:   out, Lanes: their sums.
// special: out, Lanes: 1 where the point is on a vertex or a face (those lanes' sums are
//          meaningless: the caller evaluates those points one by one), else 0.
DEFORM_CLONES_AVX2 void MeanValueLanes(const double* vx, const double* vy, const double* vz,
  std::size_t n, const int* const t[3], const int* const te[3], std::size_t m, const int* e0,
  const int* e1, std::size_t E, const double* x, double epsilon, double* scratch, double* acc,
  double* total, int* special)
{
  constexpr std::size_t L = Lanes;
  double* invD = scratch;                // n x L: 1 / |p_j - x|
  double* u = invD + n * L;              // 3n x L: u[(3 j + c) * L + l]
  double* theta = u + 3 * n * L;         // E x L
  double* sinHalf = theta + E * L;       // sin(theta / 2)
  double* cosHalf = sinHalf + E * L;     // cos(theta / 2)
  double* invSinTheta = cosHalf + E * L; // 1 / sin(theta)
  for (std::size_t l = 0; l < L; ++l)
  {
    special[l] = 0;
    total[l] = 0.0;
  }
  std::fill(acc, acc + n * L, 0.0);
  UnitVectorsToVertices(vx, vy, vz, n, x, epsilon, invD, u, special);
  for (std::size_t e = 0; e < E; ++e)
  {
    const double* a = u + 3 * static_cast<std::size_t>(e0[e]) * L;
    const double* b = u + 3 * static_cast<std::size_t>(e1[e]) * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      const double a0 = a[l], a1 = a[L + l], a2 = a[2 * L + l];
      const double b0 = b[l], b1 = b[L + l], b2 = b[2 * L + l];
      const double lv =
        std::sqrt((a0 - b0) * (a0 - b0) + (a1 - b1) * (a1 - b1) + (a2 - b2) * (a2 - b2));
      const double mv =
        std::sqrt((a0 + b0) * (a0 + b0) + (a1 + b1) * (a1 + b1) + (a2 + b2) * (a2 + b2));
      // lv^2 + mv^2 = 2 (|a|^2 + |b|^2) = 4 to rounding (unit vectors): the one-point
      // evaluation's normalisation by its square root changes the last bit at most.
      sinHalf[e * L + l] = 0.5 * lv;
      cosHalf[e * L + l] = 0.5 * mv;
      invSinTheta[e * L + l] = 2.0 / (lv * mv); // 1 / (2 sin(theta/2) cos(theta/2))
    }
  }
  Angles(sinHalf, cosHalf, theta, E * L);
  for (std::size_t f = 0; f < m; ++f)
  {
    const std::size_t v[3] = { static_cast<std::size_t>(t[0][f]), static_cast<std::size_t>(t[1][f]),
      static_cast<std::size_t>(t[2][f]) };
    const std::size_t ed[3] = { static_cast<std::size_t>(te[0][f]) * L,
      static_cast<std::size_t>(te[1][f]) * L, static_cast<std::size_t>(te[2][f]) * L };
    const double* ua = u + 3 * v[0] * L;
    const double* ub = u + 3 * v[1] * L;
    const double* uc = u + 3 * v[2] * L;
    const double* i0 = invD + v[0] * L;
    const double* i1 = invD + v[1] * L;
    const double* i2 = invD + v[2] * L;
    double* w0 = acc + v[0] * L;
    double* w1 = acc + v[1] * L;
    double* w2 = acc + v[2] * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      double th[3], sa[3], ca[3], invSinT[3];
      for (int i = 0; i < 3; ++i)
      {
        th[i] = theta[ed[i] + l];
        sa[i] = sinHalf[ed[i] + l];
        ca[i] = cosHalf[ed[i] + l];
        invSinT[i] = invSinTheta[ed[i] + l];
      }
      const double h = (th[0] + th[1] + th[2]) / 2.0;
      special[l] |= M_PI - h < epsilon ? 1 : 0; // on this triangle
      const double sinH = sa[0] * ca[1] * ca[2] + ca[0] * sa[1] * ca[2] + ca[0] * ca[1] * sa[2] -
        sa[0] * sa[1] * sa[2];
      const double a0 = ua[l], a1 = ua[L + l], a2 = ua[2 * L + l];
      const double b0 = ub[l], b1 = ub[L + l], b2 = ub[2 * L + l];
      const double c0 = uc[l], c1 = uc[L + l], c2 = uc[2 * L + l];
      const double det =
        a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);
      bool skip = std::abs(det) <= epsilon; // in the triangle's plane, outside it
      const double sign = det < 0 ? -1.0 : 1.0;
      double c[3], s[3];
      for (int i = 0; i < 3; ++i)
      {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const double sinRest =
          (sa[j] * ca[k] + ca[j] * sa[k]) * ca[i] - (ca[j] * ca[k] - sa[j] * sa[k]) * sa[i];
        c[i] = 2.0 * sinH * sinRest * invSinT[j] * invSinT[k] - 1.0;
        s[i] = sign * std::sqrt(std::max(0.0, 1.0 - c[i] * c[i]));
        skip |= std::abs(s[i]) <= epsilon;
      }
      const double invDv[3] = { i0[l], i1[l], i2[l] };
      const double invS = 1.0 / (s[0] * s[1] * s[2]); // 1 / s_prev = s_i s_next invS
      double w[3];
      for (int i = 0; i < 3; ++i)
      {
        const int next = (i + 1) % 3;
        const int prev = (i + 2) % 3;
        const double value = (th[i] - c[next] * th[prev] - c[prev] * th[next]) * invDv[i] *
          invSinT[next] * (s[i] * s[next] * invS);
        w[i] = skip ? 0.0 : value; // adding 0 changes no sum: as if skipped
      }
      w0[l] += w[0];
      total[l] += w[0];
      w1[l] += w[1];
      total[l] += w[1];
      w2[l] += w[2];
      total[l] += w[2];
    }
  }
}

// MeanValueLanes with forward-mode derivatives by hand, each loop over the lanes vectorised:
// the weights before normalisation and their gradients with respect to x. Lanes where the
// evaluation takes a special case, or skips a triangle whose plane holds x (where the
// derivative of the skipped term is missing), are flagged for the one-point path.
// scratch: (4 n + 10 E) x Lanes doubles.
// accG:    out, 3n x Lanes (accG[(3 j + c) * Lanes + l]): the gradients of acc.
// totalG:  out, 3 x Lanes: the gradient of total.
DEFORM_CLONES_AVX2 void MeanValueLanesAndGradients(const double* vx, const double* vy,
  const double* vz, std::size_t n, const int* const t[3], const int* const te[3], std::size_t m,
  const int* e0, const int* e1, std::size_t E, const double* x, double epsilon, double* scratch,
  double* acc, double* accG, double* total, double* totalG, int* special)
{
  constexpr std::size_t L = Lanes;
  double* invD = scratch;            // n x L: 1 / |p_j - x|
  double* u = invD + n * L;          // 3n x L: the unit vectors towards the vertices
  double* theta = u + 3 * n * L;     // E x L
  double* sinHalf = theta + E * L;   // sin(theta / 2)
  double* cosHalf = sinHalf + E * L; // cos(theta / 2)
  double* invSin = cosHalf + E * L;  // 1 / sin(theta)
  double* gTheta = invSin + E * L;   // 3E x L each: the gradients, gX[(3 e + c) * L + l]
  double* gInvSin = gTheta + 3 * E * L;
  for (std::size_t l = 0; l < L; ++l)
  {
    special[l] = 0;
    total[l] = 0.0;
    totalG[l] = totalG[L + l] = totalG[2 * L + l] = 0.0;
  }
  std::fill(acc, acc + n * L, 0.0);
  std::fill(accG, accG + 3 * n * L, 0.0);
  UnitVectorsToVertices(vx, vy, vz, n, x, epsilon, invD, u, special);
  // With u = (p - x) / |p - x|: du/dx = (u u^T - I) / |p - x| (symmetric), so the gradient
  // of |u_a -/+ u_b| is (du_a/dx (u_a -/+ u_b) -/+ du_b/dx (u_a -/+ u_b)) / |u_a -/+ u_b|.
  for (std::size_t e = 0; e < E; ++e)
  {
    const std::size_t ia = static_cast<std::size_t>(e0[e]), ib = static_cast<std::size_t>(e1[e]);
    const double* a = u + 3 * ia * L;
    const double* b = u + 3 * ib * L;
    const double* invA = invD + ia * L;
    const double* invB = invD + ib * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      const double av[3] = { a[l], a[L + l], a[2 * L + l] };
      const double bv[3] = { b[l], b[L + l], b[2 * L + l] };
      double y[3], z[3];
#pragma GCC unroll 3
      for (int c = 0; c < 3; ++c)
      {
        y[c] = av[c] - bv[c];
        z[c] = av[c] + bv[c];
      }
      const double lv = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
      const double mv = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
      const double ay = av[0] * y[0] + av[1] * y[1] + av[2] * y[2];
      const double by = bv[0] * y[0] + bv[1] * y[1] + bv[2] * y[2];
      const double az = av[0] * z[0] + av[1] * z[1] + av[2] * z[2];
      const double bz = bv[0] * z[0] + bv[1] * z[1] + bv[2] * z[2];
      const double ilv = 1.0 / lv, imv = 1.0 / mv;
      const double sa = 0.5 * lv, ca = 0.5 * mv;
      const double inv = 2.0 / (lv * mv);
      sinHalf[e * L + l] = sa;
      cosHalf[e * L + l] = ca;
      invSin[e * L + l] = inv;
      const double r2 = sa * sa + ca * ca; // 1, up to rounding
#pragma GCC unroll 3
      for (int c = 0; c < 3; ++c)
      {
        const double glv = (invA[l] * (av[c] * ay - y[c]) - invB[l] * (bv[c] * by - y[c])) * ilv;
        const double gmv = (invA[l] * (av[c] * az - z[c]) + invB[l] * (bv[c] * bz - z[c])) * imv;
        const std::size_t at = (3 * e + c) * L + l;
        gTheta[at] = (ca * glv - sa * gmv) / r2; // 2 d atan2(sa, ca)
        gInvSin[at] = -inv * (glv * ilv + gmv * imv);
      }
    }
  }
  Angles(sinHalf, cosHalf, theta, E * L);
  for (std::size_t f = 0; f < m; ++f)
  {
    const std::size_t v[3] = { static_cast<std::size_t>(t[0][f]), static_cast<std::size_t>(t[1][f]),
      static_cast<std::size_t>(t[2][f]) };
    const std::size_t ed[3] = { static_cast<std::size_t>(te[0][f]),
      static_cast<std::size_t>(te[1][f]), static_cast<std::size_t>(te[2][f]) };
    const double* ua = u + 3 * v[0] * L;
    const double* ub = u + 3 * v[1] * L;
    const double* uc = u + 3 * v[2] * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      double th[3], sa[3], ca[3], is[3], gth[3][3], gis[3][3];
#pragma GCC unroll 3
      for (int i = 0; i < 3; ++i)
      {
        th[i] = theta[ed[i] * L + l];
        sa[i] = sinHalf[ed[i] * L + l];
        ca[i] = cosHalf[ed[i] * L + l];
        is[i] = invSin[ed[i] * L + l];
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c)
        {
          const std::size_t at = (3 * ed[i] + c) * L + l;
          gth[i][c] = gTheta[at];
          gis[i][c] = gInvSin[at];
        }
      }
      const double h = (th[0] + th[1] + th[2]) / 2.0;
      int lane = M_PI - h < epsilon ? 1 : 0; // on this triangle
      // sin(h) by the addition formulas; its gradient cos(h) grad h.
      const double sinH = sa[0] * ca[1] * ca[2] + ca[0] * sa[1] * ca[2] + ca[0] * ca[1] * sa[2] -
        sa[0] * sa[1] * sa[2];
      const double cosH = ca[0] * ca[1] * ca[2] - ca[0] * sa[1] * sa[2] - sa[0] * ca[1] * sa[2] -
        sa[0] * sa[1] * ca[2];
      double gh[3], gSinH[3];
#pragma GCC unroll 3
      for (int c = 0; c < 3; ++c)
      {
        gh[c] = (gth[0][c] + gth[1][c] + gth[2][c]) / 2.0;
        gSinH[c] = cosH * gh[c];
      }
      const double a0 = ua[l], a1 = ua[L + l], a2 = ua[2 * L + l];
      const double b0 = ub[l], b1 = ub[L + l], b2 = ub[2 * L + l];
      const double c0 = uc[l], c1 = uc[L + l], c2 = uc[2 * L + l];
      const double det =
        a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);
      lane |= std::abs(det) <= epsilon ? 1 : 0; // in the triangle's plane
      const double sign = det < 0 ? -1.0 : 1.0;
      double cv[3], s[3], gc[3][3];
#pragma GCC unroll 3
      for (int i = 0; i < 3; ++i)
      {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const double sinSum = sa[j] * ca[k] + ca[j] * sa[k]; // sin((theta_j + theta_k) / 2)
        const double cosSum = ca[j] * ca[k] - sa[j] * sa[k];
        const double sinRest = sinSum * ca[i] - cosSum * sa[i]; // sin(h - theta_i)
        const double cosRest = cosSum * ca[i] + sinSum * sa[i];
        cv[i] = 2.0 * sinH * sinRest * is[j] * is[k] - 1.0;
        s[i] = sign * std::sqrt(std::max(0.0, 1.0 - cv[i] * cv[i]));
        lane |= std::abs(s[i]) <= epsilon ? 1 : 0;
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c)
        {
          const double gRest = cosRest * (gh[c] - gth[i][c]);
          gc[i][c] = 2.0 *
            ((gSinH[c] * sinRest + sinH * gRest) * is[j] * is[k] +
              sinH * sinRest * (gis[j][c] * is[k] + is[j] * gis[k][c]));
        }
      }
      special[l] |= lane;
      const double invS = 1.0 / (s[0] * s[1] * s[2]);
      double r[3], gs[3][3];
#pragma GCC unroll 3
      for (int i = 0; i < 3; ++i)
      {
        r[i] = s[(i + 1) % 3] * s[(i + 2) % 3] * invS; // 1 / s_i
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c)
        {
          gs[i][c] = -cv[i] * gc[i][c] * r[i];
        }
      }
      const double* uv[3] = { ua, ub, uc };
#pragma GCC unroll 3
      for (int i = 0; i < 3; ++i)
      {
        const int next = (i + 1) % 3;
        const int prev = (i + 2) % 3;
        const double N = th[i] - cv[next] * th[prev] - cv[prev] * th[next];
        const double P = invD[v[i] * L + l], Q = is[next], R = r[prev];
        const double w = N * P * Q * R;
        const double keep = lane ? 0.0 : 1.0; // flagged lanes are recomputed: keep out their terms
        acc[v[i] * L + l] += keep * w;
        total[l] += keep * w;
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c)
        {
          const double gN = gth[i][c] - gc[next][c] * th[prev] - cv[next] * gth[prev][c] -
            gc[prev][c] * th[next] - cv[prev] * gth[next][c];
          const double gP = uv[i][c * L + l] * P * P; // grad 1/|p - x| = u / |p - x|^2
          const double gR = -R * R * gs[prev][c];
          const double gw = gN * P * Q * R + N * (gP * Q * R + P * gis[next][c] * R + P * Q * gR);
          accG[(3 * v[i] + c) * L + l] += keep * gw;
          totalG[c * L + l] += keep * gw;
        }
      }
    }
  }
}
} // namespace

void MeanValueCage::Coordinates(
  const double* points, std::size_t count, double* weights, double epsilon) const
{
  const std::size_t n = static_cast<std::size_t>(this->Vertices.rows());
  const std::size_t m = static_cast<std::size_t>(this->Triangles.rows());
  const std::size_t E = static_cast<std::size_t>(this->Edges.rows());
  if (n == 0 || count == 0)
  {
    return;
  }
  constexpr std::size_t L = Lanes;
  thread_local std::vector<double> scratch, acc, single;
  scratch.resize((4 * n + 4 * E) * L);
  acc.resize(n * L);
  const double* V = this->Vertices.data(); // column-major
  const int* T = this->Triangles.data();
  const int* TE = this->TriangleEdges.data();
  const int* const t[3] = { T, T + m, T + 2 * m };
  const int* const te[3] = { TE, TE + m, TE + 2 * m };
  const int* Ed = this->Edges.data();
  for (std::size_t begin = 0; begin < count; begin += L)
  {
    const std::size_t used = std::min(L, count - begin);
    double x[3 * L], total[L];
    int special[L];
    LoadLanes<L>(points + 3 * begin, used, x);
    MeanValueLanes(V, V + n, V + 2 * n, n, t, te, m, Ed, Ed + E, E, x, epsilon, scratch.data(),
      acc.data(), total, special);
    for (std::size_t l = 0; l < used; ++l)
    {
      double* out = weights + (begin + l) * n;
      if (special[l])
      {
        MeanValueWeights(this->Vertices, this->Triangles, this->Edges, this->TriangleEdges,
          points + 3 * (begin + l), out, epsilon, single);
        continue;
      }
      const double sum = total[l];
      for (std::size_t j = 0; j < n; ++j)
      {
        out[j] = sum != 0.0 ? acc[j * L + l] / sum : acc[j * L + l];
      }
    }
  }
}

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

void MeanValueCage::CoordinatesAndGradients(
  const double* points, std::size_t count, double* weights, double* gradients, double epsilon) const
{
  const std::size_t n = static_cast<std::size_t>(this->Vertices.rows());
  const std::size_t m = static_cast<std::size_t>(this->Triangles.rows());
  const std::size_t E = static_cast<std::size_t>(this->Edges.rows());
  if (n == 0 || count == 0)
  {
    return;
  }
  constexpr std::size_t L = Lanes;
  thread_local std::vector<double> scratch, acc, accG;
  scratch.resize((4 * n + 10 * E) * L);
  acc.resize(n * L);
  accG.resize(3 * n * L);
  const double* V = this->Vertices.data(); // column-major
  const int* T = this->Triangles.data();
  const int* TE = this->TriangleEdges.data();
  const int* const t[3] = { T, T + m, T + 2 * m };
  const int* const te[3] = { TE, TE + m, TE + 2 * m };
  const int* Ed = this->Edges.data();
  Eigen::VectorXd w;
  Eigen::MatrixX3d g;
  for (std::size_t begin = 0; begin < count; begin += L)
  {
    const std::size_t used = std::min(L, count - begin);
    double x[3 * L], total[L], totalG[3 * L];
    int special[L];
    LoadLanes<L>(points + 3 * begin, used, x);
    MeanValueLanesAndGradients(V, V + n, V + 2 * n, n, t, te, m, Ed, Ed + E, E, x, epsilon,
      scratch.data(), acc.data(), accG.data(), total, totalG, special);
    for (std::size_t l = 0; l < used; ++l)
    {
      double* out = weights + (begin + l) * n;
      double* grad = gradients + (begin + l) * 3 * n;
      if (special[l])
      {
        const double* p = points + 3 * (begin + l);
        this->CoordinatesAndGradients(Eigen::Vector3d(p[0], p[1], p[2]), w, g, epsilon);
        std::copy(w.data(), w.data() + n, out);
        std::copy(g.data(), g.data() + 3 * n, grad);
        continue;
      }
      // w_j = a_j / T: grad w_j = (grad a_j - w_j grad T) / T.
      const double sum = total[l];
      const double inv = sum != 0.0 ? 1.0 / sum : 1.0;
      const double gT[3] = { sum != 0.0 ? totalG[l] : 0.0, sum != 0.0 ? totalG[L + l] : 0.0,
        sum != 0.0 ? totalG[2 * L + l] : 0.0 };
      for (std::size_t j = 0; j < n; ++j)
      {
        const double wj = sum != 0.0 ? acc[j * L + l] / sum : acc[j * L + l];
        out[j] = wj;
        for (std::size_t c = 0; c < 3; ++c)
        {
          grad[c * n + j] = (accG[(3 * j + c) * L + l] - wj * gT[c]) * inv;
        }
      }
    }
  }
}

void MeanValueCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& weights, double epsilon)
{
  MeanValueCage(vertices, triangles).Coordinates(x, weights, epsilon);
}
} // namespace deform
