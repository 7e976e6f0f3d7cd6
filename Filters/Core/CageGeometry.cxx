#include "CageGeometry.h"

#include <Eigen/Geometry>

#include "DeformSIMD.h"

#if DEFORM_X86_SIMD
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace deform
{
Eigen::MatrixX3d NormalizedVertices(
  const Eigen::MatrixX3d& vertices, Eigen::RowVector3d& centre, double& scale, bool round)
{
  centre.setZero();
  scale = 1.0;
  if (vertices.rows() == 0)
  {
    return vertices;
  }
  const Eigen::RowVector3d lo = vertices.colwise().minCoeff();
  const Eigen::RowVector3d hi = vertices.colwise().maxCoeff();
  centre = 0.5 * lo + 0.5 * hi; // (no overflow of lo + hi near the largest double)
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const double largest = (hi - lo).maxCoeff();
  scale = std::isfinite(diagonal) ? diagonal : largest;
  scale = scale > 0 && std::isfinite(scale) ? scale : 1.0;
  if (!round)
  {
    return (vertices.rowwise() - centre) / scale;
  }
  // Rounded to multiples of 2^-40 (about 1e-12), so that the same shape in other units
  // (or moved) has, but for values on a rounding boundary, the same frame coordinates to
  // the bit: methods that mesh it (TetGen) then make the same mesh.
  const double grid = std::ldexp(1.0, 40);
  return ((vertices.rowwise() - centre) / scale * grid).array().round() / grid;
}

bool FirstCoincidentVertices(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  double tolerance, Eigen::Index& i, Eigen::Index& j)
{
  std::vector<Eigen::Index> used;
  std::vector<char> seen(static_cast<std::size_t>(vertices.rows()), 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Index v = triangles(t, c);
      if (v >= 0 && v < vertices.rows() && !seen[static_cast<std::size_t>(v)])
      {
        seen[static_cast<std::size_t>(v)] = 1;
        used.push_back(v);
      }
    }
  }
  // Sorted by x: only neighbours within the tolerance in x can coincide.
  std::sort(used.begin(), used.end(),
    [&](Eigen::Index p, Eigen::Index q) { return vertices(p, 0) < vertices(q, 0); });
  bool found = false;
  for (std::size_t p = 0; p < used.size(); ++p)
  {
    for (std::size_t q = p + 1;
         q < used.size() && vertices(used[q], 0) - vertices(used[p], 0) <= tolerance; ++q)
    {
      if ((vertices.row(used[p]) - vertices.row(used[q])).norm() <= tolerance)
      {
        const Eigen::Index lo = std::min(used[p], used[q]), hi = std::max(used[p], used[q]);
        if (!found || lo < i || (lo == i && hi < j))
        {
          i = lo;
          j = hi;
          found = true;
        }
      }
    }
  }
  return found;
}

namespace
{
// Whether the segment pq passes through the inside of the triangle abc, by more than
// `tolerance` on each side of its plane and inside its edges.
bool SegmentCrossesTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
  const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double tolerance)
{
  Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.norm();
  if (!(area2 > 0))
  {
    return false;
  }
  n /= area2;
  const double dp = n.dot(p - a);
  const double dq = n.dot(q - a);
  if (!((dp > tolerance && dq < -tolerance) || (dp < -tolerance && dq > tolerance)))
  {
    return false;
  }
  const Eigen::Vector3d x = p + (dp / (dp - dq)) * (q - p);
  const Eigen::Vector3d corners[3] = { a, b, c };
  for (int e = 0; e < 3; ++e)
  {
    const Eigen::Vector3d& u = corners[e];
    const Eigen::Vector3d& v = corners[(e + 1) % 3];
    const double length = (v - u).norm();
    // The distance of x from the edge's line, positive on the triangle's side.
    if (!(n.dot((v - u).cross(x - u)) > tolerance * length))
    {
      return false;
    }
  }
  return true;
}
} // namespace

bool FirstSelfIntersection(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  double tolerance, Eigen::Index& a, Eigen::Index& b)
{
  const Eigen::Index m = triangles.rows();
  Eigen::MatrixX3d lo(m, 3), hi(m, 3);
  for (Eigen::Index t = 0; t < m; ++t)
  {
    for (int d = 0; d < 3; ++d)
    {
      const double x = vertices(triangles(t, 0), d), y = vertices(triangles(t, 1), d),
                   z = vertices(triangles(t, 2), d);
      lo(t, d) = std::min({ x, y, z });
      hi(t, d) = std::max({ x, y, z });
    }
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(m));
  for (Eigen::Index t = 0; t < m; ++t)
  {
    order[static_cast<std::size_t>(t)] = t;
  }
  std::sort(order.begin(), order.end(),
    [&](Eigen::Index p, Eigen::Index q) { return lo(p, 0) < lo(q, 0); });
  auto cross = [&](Eigen::Index s, Eigen::Index t)
  {
    for (int e = 0; e < 3; ++e)
    {
      const Eigen::Vector3d p = vertices.row(triangles(s, e));
      const Eigen::Vector3d q = vertices.row(triangles(s, (e + 1) % 3));
      if (SegmentCrossesTriangle(p, q, vertices.row(triangles(t, 0)), vertices.row(triangles(t, 1)),
            vertices.row(triangles(t, 2)), tolerance))
      {
        return true;
      }
    }
    return false;
  };
  bool found = false;
  for (std::size_t p = 0; p < order.size(); ++p)
  {
    const Eigen::Index s = order[p];
    for (std::size_t r = p + 1; r < order.size() && lo(order[r], 0) <= hi(s, 0); ++r)
    {
      const Eigen::Index t = order[r];
      if (lo(t, 1) > hi(s, 1) || lo(s, 1) > hi(t, 1) || lo(t, 2) > hi(s, 2) || lo(s, 2) > hi(t, 2))
      {
        continue;
      }
      bool shared = false;
      for (int c = 0; c < 3 && !shared; ++c)
      {
        for (int d = 0; d < 3 && !shared; ++d)
        {
          shared = triangles(s, c) == triangles(t, d);
        }
      }
      if (shared || !(cross(s, t) || cross(t, s)))
      {
        continue;
      }
      const Eigen::Index first = std::min(s, t), second = std::max(s, t);
      if (!found || first < a || (first == a && second < b))
      {
        a = first;
        b = second;
        found = true;
      }
    }
  }
  return found;
}

double SignedVolume(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
{
  double volume = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = vertices.row(triangles(t, 0));
    const Eigen::Vector3d b = vertices.row(triangles(t, 1));
    const Eigen::Vector3d c = vertices.row(triangles(t, 2));
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

Eigen::Index CountInconsistentEdges(const Eigen::MatrixX3i& triangles)
{
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int i = 0; i < 3; ++i)
    {
      ++directed[std::make_pair(triangles(t, i), triangles(t, (i + 1) % 3))];
    }
  }
  Eigen::Index bad = 0;
  for (const auto& e : directed)
  {
    bad += e.second > 1 ? 1 : 0;
  }
  return bad;
}

void EdgeTable(
  const Eigen::MatrixX3i& triangles, Eigen::MatrixX2i& edges, Eigen::MatrixX3i& triangleEdges)
{
  std::map<std::pair<int, int>, int> index;
  std::vector<std::pair<int, int>> list;
  triangleEdges.resize(triangles.rows(), 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int l = 0; l < 3; ++l)
    {
      const int a = triangles(t, l), b = triangles(t, (l + 1) % 3);
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto found = index.find(key);
      if (found == index.end())
      {
        found = index.emplace(key, static_cast<int>(list.size())).first;
        list.push_back(key);
      }
      triangleEdges(t, l) = found->second;
    }
  }
  edges.resize(static_cast<Eigen::Index>(list.size()), 2);
  for (std::size_t e = 0; e < list.size(); ++e)
  {
    edges(static_cast<Eigen::Index>(e), 0) = list[e].first;
    edges(static_cast<Eigen::Index>(e), 1) = list[e].second;
  }
}

double WindingNumber(
  const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles, const Eigen::Vector3d& x)
{
  double total = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = vertices.row(triangles(t, 0)).transpose() - x;
    const Eigen::Vector3d b = vertices.row(triangles(t, 1)).transpose() - x;
    const Eigen::Vector3d c = vertices.row(triangles(t, 2)).transpose() - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * M_PI);
}

// Squared distance from x to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
double PointTriangleDistance2(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = x - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0)
    return ap.squaredNorm();
  const Eigen::Vector3d bp = x - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3)
    return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return (x - (a + ab * (d1 / (d1 - d3)))).squaredNorm();
  const Eigen::Vector3d cp = x - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6)
    return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return (x - (a + ac * (d2 / (d2 - d6)))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (x - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  return (x - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

bool InsideClosedMesh(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, double tolerance)
{
  double distance2;
  NearestTriangle(vertices, triangles, x, distance2);
  return distance2 <= tolerance * tolerance || WindingNumber(vertices, triangles, x) >= 0.5;
}

Eigen::Index NearestTriangle(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, double& distance2)
{
  Eigen::Index best = -1;
  distance2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const double d = PointTriangleDistance2(x, vertices.row(triangles(t, 0)),
      vertices.row(triangles(t, 1)), vertices.row(triangles(t, 2)));
    if (d < distance2)
    {
      distance2 = d;
      best = t;
    }
  }
  return best;
}

Eigen::MatrixX3d TriangleNormals(
  const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
{
  Eigen::MatrixX3d normals(triangles.rows(), 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = vertices.row(triangles(t, 0));
    const Eigen::Vector3d n = (vertices.row(triangles(t, 1)).transpose() - a)
                                .cross(vertices.row(triangles(t, 2)).transpose() - a);
    const double length = n.norm();
    normals.row(t) =
      length > 0 ? Eigen::RowVector3d(n.transpose() / length) : Eigen::RowVector3d::Zero();
  }
  return normals;
}

namespace
{
// One pass over the weights, scalar (any CPU).
template <typename T>
void WeightedSumsScalar(const T* weights, std::size_t n, std::size_t k, std::size_t stride,
  const double* x, const double* y, const double* z, double* out)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    const T* w = weights + i * stride;
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (std::size_t j = 0; j < k; ++j)
    {
      const double wj = static_cast<double>(w[j]);
      sx += wj * x[j];
      sy += wj * y[j];
      sz += wj * z[j];
    }
    out[3 * i] = sx;
    out[3 * i + 1] = sy;
    out[3 * i + 2] = sz;
  }
}

#if DEFORM_X86_SIMD
// AVX2: 16 weights an iteration into 12 independent accumulators (4 per coordinate), which
// hides the latency of the fused multiply-adds; the loop then runs at the speed of the loads.
__attribute__((target("avx2,fma"))) inline __m256d Load4(const float* w)
{
  return _mm256_cvtps_pd(_mm_loadu_ps(w));
}
__attribute__((target("avx2,fma"))) inline __m256d Load4(const double* w)
{
  return _mm256_loadu_pd(w);
}
__attribute__((target("avx2,fma"))) inline double Sum4(__m256d a)
{
  const __m128d s = _mm_add_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}

template <typename T>
__attribute__((target("avx2,fma"))) void WeightedSumsAVX2(const T* weights, std::size_t n,
  std::size_t k, std::size_t stride, const double* x, const double* y, const double* z, double* out)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    const T* w = weights + i * stride;
    __m256d ax[4], ay[4], az[4];
    for (int q = 0; q < 4; ++q)
    {
      ax[q] = ay[q] = az[q] = _mm256_setzero_pd();
    }
    std::size_t j = 0;
    for (; j + 16 <= k; j += 16)
    {
      for (int q = 0; q < 4; ++q)
      {
        const __m256d wq = Load4(w + j + 4 * q);
        ax[q] = _mm256_fmadd_pd(wq, _mm256_loadu_pd(x + j + 4 * q), ax[q]);
        ay[q] = _mm256_fmadd_pd(wq, _mm256_loadu_pd(y + j + 4 * q), ay[q]);
        az[q] = _mm256_fmadd_pd(wq, _mm256_loadu_pd(z + j + 4 * q), az[q]);
      }
    }
    for (; j + 4 <= k; j += 4)
    {
      const __m256d wq = Load4(w + j);
      ax[0] = _mm256_fmadd_pd(wq, _mm256_loadu_pd(x + j), ax[0]);
      ay[0] = _mm256_fmadd_pd(wq, _mm256_loadu_pd(y + j), ay[0]);
      az[0] = _mm256_fmadd_pd(wq, _mm256_loadu_pd(z + j), az[0]);
    }
    double sx = Sum4(_mm256_add_pd(_mm256_add_pd(ax[0], ax[1]), _mm256_add_pd(ax[2], ax[3])));
    double sy = Sum4(_mm256_add_pd(_mm256_add_pd(ay[0], ay[1]), _mm256_add_pd(ay[2], ay[3])));
    double sz = Sum4(_mm256_add_pd(_mm256_add_pd(az[0], az[1]), _mm256_add_pd(az[2], az[3])));
    for (; j < k; ++j)
    {
      const double wj = static_cast<double>(w[j]);
      sx += wj * x[j];
      sy += wj * y[j];
      sz += wj * z[j];
    }
    out[3 * i] = sx;
    out[3 * i + 1] = sy;
    out[3 * i + 2] = sz;
  }
}

const bool HasAVX2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#define DEFORM_WEIGHTED_SUMS(T) (HasAVX2 ? WeightedSumsAVX2<T> : WeightedSumsScalar<T>)
#else
#define DEFORM_WEIGHTED_SUMS(T) WeightedSumsScalar<T>
#endif
} // namespace

void WeightedSums(const float* weights, std::size_t n, std::size_t k, std::size_t stride,
  const double* x, const double* y, const double* z, double* out)
{
  DEFORM_WEIGHTED_SUMS(float)(weights, n, k, stride, x, y, z, out);
}

void WeightedSums(const double* weights, std::size_t n, std::size_t k, std::size_t stride,
  const double* x, const double* y, const double* z, double* out)
{
  DEFORM_WEIGHTED_SUMS(double)(weights, n, k, stride, x, y, z, out);
}
//------------------------------------------------------------------------------
NonManifoldEdges CountNonManifoldEdges(const Eigen::MatrixX3i& triangles)
{
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * triangles.rows());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(t, c), b = triangles(t, (c + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  NonManifoldEdges result;
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i])
    {
      ++j;
    }
    const int count = static_cast<int>(j - i);
    if (count != 2)
    {
      (count == 1 ? result.Boundary : result.NonManifold) += 1;
      if (result.FirstCount == 0)
      {
        result.FirstU = edges[i].first;
        result.FirstV = edges[i].second;
        result.FirstCount = count;
      }
    }
    i = j;
  }
  return result;
}

int FirstNonManifoldEdge(const Eigen::MatrixX3i& triangles, int& u, int& v)
{
  const NonManifoldEdges edges = CountNonManifoldEdges(triangles);
  if (edges.FirstCount != 0)
  {
    u = edges.FirstU;
    v = edges.FirstV;
  }
  return edges.FirstCount;
}
} // namespace deform
