#include "GreenCoordinates.h"

#include "CageGeometry.h"
#include "VectorMath.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform
{
namespace
{
// The coordinates are computed for T = double, or for T = Dual: a value and its gradient
// with respect to the query point (forward-mode differentiation of the same closed forms).
using Dual = Eigen::AutoDiffScalar<Eigen::Vector3d>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

inline double Value(double v)
{
  return v;
}
inline double Value(const Dual& v)
{
  return v.value();
}

// sqrt, with the derivative 0 at 0 (where a squared distance of 0 has derivative 0: the
// 0 / 0 of the chain rule would give NaN).
inline double Sqrt(double v)
{
  return std::sqrt(v);
}
inline Dual Sqrt(const Dual& v)
{
  using std::sqrt;
  return v.value() > 0 ? Dual(sqrt(v)) : Dual(0.0, Eigen::Vector3d::Zero());
}

// The transcendental calls, batched (vectorised) for doubles; with their derivatives
// (d atan2 = (x dy - y dx) / r^2, d atan = da / (1 + a^2), d log = da / a) for Dual.
inline void BatchAtan2(const double* y, const double* x, double* out, std::size_t n)
{
  vectormath::Atan2(y, x, out, n);
}
inline void BatchAtan(const double* x, double* out, std::size_t n)
{
  vectormath::Atan(x, out, n);
}
inline void BatchLog(const double* x, double* out, std::size_t n)
{
  vectormath::Log(x, out, n);
}
inline void BatchAtan2(const Dual* y, const Dual* x, Dual* out, std::size_t n)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    const double a = y[i].value(), b = x[i].value();
    out[i] = Dual(std::atan2(a, b),
      Eigen::Vector3d((b * y[i].derivatives() - a * x[i].derivatives()) / (a * a + b * b)));
  }
}
inline void BatchAtan(const Dual* x, Dual* out, std::size_t n)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    const double a = x[i].value();
    out[i] = Dual(std::atan(a), Eigen::Vector3d(x[i].derivatives() / (1.0 + a * a)));
  }
}
inline void BatchLog(const Dual* x, Dual* out, std::size_t n)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = Dual(std::log(x[i].value()), Eigen::Vector3d(x[i].derivatives() / x[i].value()));
  }
}

// GCTriInt(p, v1, v2, eta) of the paper's appendix, the integral over the triangle
// (p, v1, v2) of the Green function about eta (eta's projection being p), split around its
// transcendental calls so that those run batched (vectorised) over all faces of the cage.
// The paper's angles enter only through sines and cosines, which come from dot and cross
// products here, and its two logarithms are merged into one: per call one atan2 (the angle
// beta), two atan and one log.
template <typename T>
struct Integral
{
  T SqrtC = T(0.0);
  T SqrtL = T(0.0);
  bool Zero = true;
};

template <typename T>
Integral<T> PrepareIntegral(const Vec3<T>& p, const Vec3<T>& v1, const Vec3<T>& v2,
  const Vec3<T>& eta, double tiny2, T& betaY, T& betaX, T* atanArguments, T& logArgument)
{
  Integral<T> r;
  betaY = T(0.0);
  betaX = T(1.0);
  atanArguments[0] = atanArguments[1] = T(0.0);
  logArgument = T(1.0);
  const Vec3<T> e = v2 - v1, a = p - v1, q1 = v1 - p, q2 = v2 - p;
  const T le2 = e.squaredNorm(), la2 = a.squaredNorm(), lq22 = q2.squaredNorm();
  const T area2 = e.cross(a).squaredNorm(); // (twice the sub-triangle's area)^2
  // A degenerate sub-triangle (p on its edge line or at a vertex) has no area to integrate.
  if (Value(area2) <= tiny2 * tiny2 || Value(la2) <= tiny2 || Value(lq22) <= tiny2)
  {
    return r;
  }
  const T le = Sqrt(le2), la = Sqrt(la2);
  const T cosAlpha = e.dot(a) / (le * la);
  const T sinAlpha = Sqrt(area2) / (le * la);
  const T l12 = Sqrt(q1.squaredNorm() * lq22);
  const T cosBeta = q1.dot(q2) / l12;
  const T sinBeta = Sqrt(q1.cross(q2).squaredNorm()) / l12;
  // t = alpha and alpha + beta (pi - theta of the paper): sin t = S > 0, cos t = -C.
  const T sinT[2] = { sinAlpha, sinAlpha * cosBeta + cosAlpha * sinBeta };
  const T cosT[2] = { cosAlpha, cosAlpha * cosBeta - sinAlpha * sinBeta };
  if (Value(sinT[0]) <= 1e-12 || Value(sinT[1]) <= 1e-12)
  {
    return r; // p (nearly) on the edge's line: a sliver without area
  }
  const T lambda = area2 / le2; // |p - v1|^2 sin^2(alpha)
  const T c = (p - eta).squaredNorm();
  r.SqrtL = Sqrt(lambda);
  r.SqrtC = Sqrt(c);
  r.Zero = false;
  betaY = sinBeta;
  betaX = cosBeta;
  // I(theta) = -1/2 [2 sqrt(c) atan(sqrt(c) C / sqrt(lambda + S^2 c)) + sqrt(lambda) log(L)],
  // L = 2 sqrt(lambda) S^2 / (1 - C)^2 (1 - 2 c C / (c (1 + C) + lambda + R)),
  // R = sqrt(lambda^2 + lambda c S^2). Rewritten without cancellation (every term below is
  // non-negative): S^2 / (1 - C)^2 = (1 + C) / (1 - C), and
  // 1 - 2 c C / (c (1 + C) + lambda + R) = (c (1 - C) + lambda + R) / (c (1 + C) + lambda + R),
  // with 1 +- C = 1 -+ cos t taken as S^2 / (1 +- cos t) where the difference would cancel.
  T L[2];
  for (int k = 0; k < 2; ++k)
  {
    const T S = sinT[k], C = -cosT[k];
    const T onePlusCos = Value(cosT[k]) >= 0 ? T(1.0 + cosT[k]) : T(S * S / (1.0 - cosT[k]));
    const T oneMinusCos = Value(cosT[k]) <= 0 ? T(1.0 - cosT[k]) : T(S * S / (1.0 + cosT[k]));
    const T R = Sqrt(lambda * lambda + lambda * c * S * S);
    atanArguments[k] = r.SqrtC * C / Sqrt(lambda + S * S * c);
    L[k] =
      oneMinusCos / onePlusCos * (c * onePlusCos + lambda + R) / (c * oneMinusCos + lambda + R);
  }
  logArgument = L[0] / L[1]; // the factor 2 sqrt(lambda) of L cancels
  return r;
}

template <typename T>
T FinishIntegral(const Integral<T>& r, const T& beta, const T* atans, const T& logL)
{
  using std::abs;
  if (r.Zero)
  {
    return T(0.0);
  }
  const T difference = -r.SqrtC * (atans[0] - atans[1]) - 0.5 * r.SqrtL * logL;
  return -abs(T(difference - r.SqrtC * beta)) / (4.0 * M_PI);
}

// The contributions of a batch of faces at a point (Algorithm 1 of the paper, per face):
// Add() each face, then Evaluate() adds to phi and returns each face's psi in order.
template <typename T>
class FaceBatch
{
public:
  void Clear()
  {
    this->Faces.clear();
    this->Degenerate = false;
  }

  // Whether a sub-triangle had no area (the point's projection on a face's edge line): its
  // integral is 0 there, but not its derivative, which the dual numbers then miss.
  bool Degenerate = false;

  void Add(const Eigen::Vector3d (&corner)[3], const Eigen::Vector3d& normal, const Vec3<T>& eta,
    const int (&ids)[3], double tiny2)
  {
    this->Faces.emplace_back();
    Face& f = this->Faces.back();
    const std::size_t slot = 6 * (this->Faces.size() - 1);
    this->Resize(slot + 6);
    const Vec3<T> n = normal.cast<T>();
    for (int l = 0; l < 3; ++l)
    {
      f.V[l] = corner[l].cast<T>() - eta;
      f.Ids[l] = ids[l];
    }
    f.Normal = n;
    const Vec3<T> p = f.V[0].dot(n) * n;
    const Vec3<T> origin = Vec3<T>::Zero();
    for (int l = 0; l < 3; ++l)
    {
      const int next = (l + 1) % 3;
      f.S[l] = Value((f.V[l] - p).cross(f.V[next] - p).dot(n)) < 0 ? -1.0 : 1.0;
      // I_l = GCTriInt(p, v_l, v_l+1, 0) and II_l = GCTriInt(0, v_l+1, v_l, 0).
      const std::size_t a = slot + l, b = slot + 3 + l;
      f.Terms[l] = PrepareIntegral<T>(p, f.V[l], f.V[next], origin, tiny2, this->BetaY[a],
        this->BetaX[a], &this->AtanArguments[2 * a], this->LogArguments[a]);
      f.Terms[3 + l] = PrepareIntegral<T>(origin, f.V[next], f.V[l], origin, tiny2, this->BetaY[b],
        this->BetaX[b], &this->AtanArguments[2 * b], this->LogArguments[b]);
      this->Degenerate |= f.Terms[l].Zero || f.Terms[3 + l].Zero;
      const Vec3<T> q = f.V[next].cross(f.V[l]);
      const T length = q.norm();
      f.N[l] = Value(length) > 0 ? Vec3<T>(q / length) : Vec3<T>::Zero();
    }
  }

  void Evaluate(T* phi, T* psi)
  {
    using std::abs;
    const std::size_t slots = 6 * this->Faces.size();
    BatchAtan2(this->BetaY.data(), this->BetaX.data(), this->Beta.data(), slots);
    BatchAtan(this->AtanArguments.data(), this->Atans.data(), 2 * slots);
    BatchLog(this->LogArguments.data(), this->Logs.data(), slots);
    for (std::size_t face = 0; face < this->Faces.size(); ++face)
    {
      const Face& f = this->Faces[face];
      T value[6];
      for (int t = 0; t < 6; ++t)
      {
        const std::size_t s = 6 * face + t;
        value[t] = FinishIntegral(f.Terms[t], this->Beta[s], &this->Atans[2 * s], this->Logs[s]);
      }
      const T I = -abs(T(f.S[0] * value[0] + f.S[1] * value[1] + f.S[2] * value[2]));
      Vec3<T> w = f.Normal * I;
      for (int l = 0; l < 3; ++l)
      {
        w += f.N[l] * value[3 + l];
      }
      if (Value(w.squaredNorm()) > 1e-30)
      {
        for (int l = 0; l < 3; ++l)
        {
          const Vec3<T>& Nn = f.N[(l + 1) % 3];
          const T denominator = Nn.dot(f.V[l]);
          if (Value(denominator) != 0.0)
          {
            phi[f.Ids[l]] += Nn.dot(w) / denominator;
          }
        }
      }
      psi[face] = -I;
    }
  }

private:
  struct Face
  {
    int Ids[3];
    Vec3<T> V[3]; // corners relative to the point
    Vec3<T> N[3]; // unit normals of the planes through the point and each edge
    Vec3<T> Normal;
    double S[3];
    Integral<T> Terms[6];
  };

  void Resize(std::size_t slots)
  {
    if (this->BetaY.size() < slots)
    {
      const std::size_t size = std::max(slots, 2 * this->BetaY.size());
      for (auto* v : { &this->BetaY, &this->BetaX, &this->Beta, &this->LogArguments, &this->Logs })
      {
        v->resize(size);
      }
      this->AtanArguments.resize(2 * size);
      this->Atans.resize(2 * size);
    }
  }

  std::vector<Face> Faces;
  std::vector<T> BetaY, BetaX, Beta, AtanArguments, Atans, LogArguments, Logs;
};

// One face's contribution at eta, alone: adds to phi, returns psi.
template <typename T>
T FaceContribution(const Eigen::Vector3d (&corner)[3], const Eigen::Vector3d& n, const Vec3<T>& eta,
  const int (&ids)[3], T* phi, double tiny2)
{
  FaceBatch<T> batch;
  batch.Add(corner, n, eta, ids, tiny2);
  T psi(0.0);
  batch.Evaluate(phi, &psi);
  return psi;
}

// The integrals of every face at x, for x off the cage surface (at least `tolerance` from
// it). A face whose plane nearly holds x (x beside it, in its plane) is evaluated as the mean
// of two points on either side of the plane, where its closed form is accurate; its
// contribution is smooth there. phi: k values, psi: m values (set here).
//
// Returns whether the gradients of T = Dual are not those of the coordinates there: a
// sub-triangle without area (see FaceBatch::Degenerate), or a face probed beside its plane.
template <typename T>
bool FaceIntegrals(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Vec3<T>& x, double tiny2, double nearPlane, std::vector<T>& phi, std::vector<T>& psi)
{
  bool degenerate = false;
  using std::abs;
  const Eigen::Index k = vertices.rows(), m = triangles.rows();
  phi.assign(static_cast<std::size_t>(k), T(0.0));
  psi.assign(static_cast<std::size_t>(m), T(0.0));
  thread_local FaceBatch<T> batch;
  thread_local std::vector<Eigen::Index> batched;
  thread_local std::vector<T> batchedPsi;
  batch.Clear();
  batched.clear();
  std::vector<T> phiA, phiB;
  for (Eigen::Index j = 0; j < m; ++j)
  {
    const int ids[3] = { triangles(j, 0), triangles(j, 1), triangles(j, 2) };
    const Eigen::Vector3d corner[3] = { vertices.row(ids[0]), vertices.row(ids[1]),
      vertices.row(ids[2]) };
    Eigen::Vector3d n = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
    const double area2 = n.norm();
    if (area2 <= 0)
    {
      continue; // degenerate faces are rejected by the callers; contribute nothing
    }
    n /= area2;
    const T height = (x - corner[0].cast<T>()).dot(n.cast<T>());
    if (abs(Value(height)) > nearPlane)
    {
      batch.Add(corner, n, x, ids, tiny2);
      batched.push_back(j);
      continue;
    }
    // Beside the face by at least `nearPlane` (x is off the surface): probe on each side at
    // `nearPlane` (or half the distance to the face, if less), where the closed form is still
    // accurate and the mean is within O(offset^2) of the value.
    degenerate = true;
    const Vec3<T> q = x - height * n.cast<T>();
    Eigen::Vector3d xv;
    for (int c = 0; c < 3; ++c)
    {
      xv[c] = Value(x[c]);
    }
    const double offset = std::min(10.0 * nearPlane,
      0.5 * std::sqrt(PointTriangleDistance2(xv, corner[0], corner[1], corner[2])));
    phiA.assign(static_cast<std::size_t>(k), T(0.0));
    phiB.assign(static_cast<std::size_t>(k), T(0.0));
    const Vec3<T> step = (offset * n).cast<T>();
    const T a = FaceContribution<T>(corner, n, Vec3<T>(q + step), ids, phiA.data(), tiny2);
    const T b = FaceContribution<T>(corner, n, Vec3<T>(q - step), ids, phiB.data(), tiny2);
    psi[j] = 0.5 * (a + b);
    for (int l = 0; l < 3; ++l)
    {
      phi[ids[l]] += 0.5 * (phiA[ids[l]] + phiB[ids[l]]);
    }
  }
  batchedPsi.resize(batched.size());
  batch.Evaluate(phi.data(), batchedPsi.data());
  for (std::size_t b = 0; b < batched.size(); ++b)
  {
    psi[batched[b]] = batchedPsi[b];
  }
  return degenerate || batch.Degenerate;
}

// The paper's extension across face j (its section 4.2), added to phi and psi:
// x = sum_l alpha_l v_{j,l} + alpha_4 n_j, phi_{j,l} += alpha_l, psi_j += alpha_4.
template <typename T>
void AddExtension(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  Eigen::Index j, const Vec3<T>& x, T* phi, T* psi)
{
  const Eigen::Vector3d a = vertices.row(triangles(j, 0));
  const Eigen::Vector3d u = vertices.row(triangles(j, 1)).transpose() - a;
  const Eigen::Vector3d v = vertices.row(triangles(j, 2)).transpose() - a;
  Eigen::Vector3d n = u.cross(v);
  n.normalize();
  Eigen::Matrix3d frame;
  frame << u, v, n;
  const Eigen::Matrix3d inverse = frame.inverse(); // a non-degenerate face
  const Vec3<T> alpha = inverse.cast<T>() * Vec3<T>(x - a.cast<T>());
  phi[triangles(j, 0)] += 1.0 - alpha[0] - alpha[1];
  phi[triangles(j, 1)] += alpha[0];
  phi[triangles(j, 2)] += alpha[1];
  psi[j] += alpha[2];
}

// GreenCoordinates for T = double or Dual (see the header). phi: k values, psi: m values.
// `degenerate`: set when the gradients of T = Dual are not the coordinates' (on the cage,
// or see FaceIntegrals).
template <typename T>
bool Coordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Vec3<T>& x, std::vector<T>& phi, std::vector<T>& psi, bool& degenerate)
{
  degenerate = false;
  const Eigen::Index k = vertices.rows(), m = triangles.rows();
  phi.assign(static_cast<std::size_t>(k), T(0.0));
  psi.assign(static_cast<std::size_t>(m), T(0.0));
  if (k == 0 || m == 0)
  {
    return false;
  }
  const double size = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
  const double tiny2 = 1e-28 * size * size;
  const double tolerance = 1e-6 * size;
  const Eigen::Vector3d xv(Value(x[0]), Value(x[1]), Value(x[2]));

  double distance2;
  const Eigen::Index nearest = NearestTriangle(vertices, triangles, xv, distance2);
  if (distance2 <= tolerance * tolerance)
  {
    // On the cage (or within `tolerance` of it, also at its edges and vertices, where several
    // faces meet): the interior limit, extrapolated from two points inside along minus the
    // sum of the normals of the faces there: 2 f(x + h d) - f(x + 2 h d), error O(h^2).
    const Eigen::MatrixX3d normals = TriangleNormals(vertices, triangles);
    Eigen::Vector3d outward = Eigen::Vector3d::Zero();
    for (Eigen::Index j = 0; j < m; ++j)
    {
      const double d2 = PointTriangleDistance2(xv, vertices.row(triangles(j, 0)),
        vertices.row(triangles(j, 1)), vertices.row(triangles(j, 2)));
      if (d2 <= tolerance * tolerance)
      {
        outward += normals.row(j).transpose();
      }
    }
    if (outward.norm() < 1e-6)
    {
      outward = normals.row(nearest).transpose(); // a sheet folded back on itself
    }
    const Eigen::Vector3d inward = -outward.normalized();
    const double h = 1e-4 * size;
    degenerate = true;
    std::vector<T> phi2, psi2;
    FaceIntegrals<T>(
      vertices, triangles, Vec3<T>(x + (h * inward).cast<T>()), tiny2, tolerance, phi, psi);
    FaceIntegrals<T>(
      vertices, triangles, Vec3<T>(x + (2.0 * h * inward).cast<T>()), tiny2, tolerance, phi2, psi2);
    for (Eigen::Index i = 0; i < k; ++i)
    {
      phi[i] = 2.0 * phi[i] - phi2[i];
    }
    for (Eigen::Index j = 0; j < m; ++j)
    {
      psi[j] = 2.0 * psi[j] - psi2[j];
    }
    return true;
  }

  degenerate = FaceIntegrals<T>(vertices, triangles, x, tiny2, tolerance, phi, psi);
  if (WindingNumber(vertices, triangles, xv) >= 0.5)
  {
    return true;
  }
  // Outside: continue the map across the nearest face.
  AddExtension<T>(vertices, triangles, nearest, x, phi.data(), psi.data());
  return false;
}
} // namespace

bool GreenCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& phi, Eigen::VectorXd& psi)
{
  thread_local std::vector<double> a, b;
  bool degenerate;
  const bool inside = Coordinates<double>(vertices, triangles, x, a, b, degenerate);
  phi = Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
  psi = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
  return inside;
}

void AddGreenExtension(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  Eigen::Index face, const Eigen::Vector3d& x, double* phi, double* psi, double* gradients,
  std::size_t stride)
{
  if (!gradients)
  {
    AddExtension<double>(vertices, triangles, face, x, phi, psi);
    return;
  }
  // The same on dual numbers, for the four coefficients it changes.
  const Eigen::Index k = vertices.rows();
  Eigen::MatrixX3i one(1, 3);
  one << 0, 1, 2;
  Eigen::MatrixX3d corners(3, 3);
  for (int l = 0; l < 3; ++l)
  {
    corners.row(l) = vertices.row(triangles(face, l));
  }
  const Vec3<Dual> p(Dual(x[0], Eigen::Vector3d::UnitX()), Dual(x[1], Eigen::Vector3d::UnitY()),
    Dual(x[2], Eigen::Vector3d::UnitZ()));
  Dual dphi[3] = { Dual(0.0, Eigen::Vector3d::Zero()), Dual(0.0, Eigen::Vector3d::Zero()),
    Dual(0.0, Eigen::Vector3d::Zero()) };
  Dual dpsi(0.0, Eigen::Vector3d::Zero());
  AddExtension<Dual>(corners, one, 0, p, dphi, &dpsi);
  for (int l = 0; l < 3; ++l)
  {
    const Eigen::Index i = triangles(face, l);
    phi[i] += dphi[l].value();
    for (int c = 0; c < 3; ++c)
    {
      gradients[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(i)] +=
        dphi[l].derivatives()[c];
    }
  }
  psi[face] += dpsi.value();
  for (int c = 0; c < 3; ++c)
  {
    gradients[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(k + face)] +=
      dpsi.derivatives()[c];
  }
}

bool GreenCoordinatesAndGradients(const Eigen::MatrixX3d& vertices,
  const Eigen::MatrixX3i& triangles, const Eigen::Vector3d& x, Eigen::VectorXd& phi,
  Eigen::VectorXd& psi, Eigen::MatrixX3d& dphi, Eigen::MatrixX3d& dpsi)
{
  thread_local std::vector<Dual> a, b;
  const Vec3<Dual> p(Dual(x[0], Eigen::Vector3d::UnitX()), Dual(x[1], Eigen::Vector3d::UnitY()),
    Dual(x[2], Eigen::Vector3d::UnitZ()));
  bool degenerate;
  const bool inside = Coordinates<Dual>(vertices, triangles, p, a, b, degenerate);
  phi.resize(static_cast<Eigen::Index>(a.size()));
  psi.resize(static_cast<Eigen::Index>(b.size()));
  dphi.resize(phi.size(), 3);
  dpsi.resize(psi.size(), 3);
  for (Eigen::Index i = 0; i < phi.size(); ++i)
  {
    phi[i] = a[i].value();
    dphi.row(i) = a[i].derivatives().transpose();
  }
  for (Eigen::Index j = 0; j < psi.size(); ++j)
  {
    psi[j] = b[j].value();
    dpsi.row(j) = b[j].derivatives().transpose();
  }
  if (degenerate)
  {
    // Where the dual numbers miss a derivative: central differences, step 1e-5 of the size
    // (the coordinates are smooth there, off the cage; on it they are the interior limit's).
    const double h = 1e-5 * (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
    Eigen::VectorXd phiPlus, psiPlus, phiMinus, psiMinus;
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
      GreenCoordinates(vertices, triangles, x + step, phiPlus, psiPlus);
      GreenCoordinates(vertices, triangles, x - step, phiMinus, psiMinus);
      dphi.col(c) = (phiPlus - phiMinus) / (2.0 * h);
      dpsi.col(c) = (psiPlus - psiMinus) / (2.0 * h);
    }
  }
  return inside;
}

Eigen::MatrixX3d GreenScaledNormals(
  const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& deformed, const Eigen::MatrixX3i& triangles)
{
  const Eigen::MatrixX3d normals = TriangleNormals(deformed, triangles);
  Eigen::MatrixX3d scaled(triangles.rows(), 3);
  for (Eigen::Index j = 0; j < triangles.rows(); ++j)
  {
    const Eigen::Vector3d u = rest.row(triangles(j, 1)) - rest.row(triangles(j, 0));
    const Eigen::Vector3d v = rest.row(triangles(j, 2)) - rest.row(triangles(j, 0));
    const Eigen::Vector3d du = deformed.row(triangles(j, 1)) - deformed.row(triangles(j, 0));
    const Eigen::Vector3d dv = deformed.row(triangles(j, 2)) - deformed.row(triangles(j, 0));
    const double area = 0.5 * u.cross(v).norm();
    const double s2 = du.squaredNorm() * v.squaredNorm() - 2.0 * du.dot(dv) * u.dot(v) +
      dv.squaredNorm() * u.squaredNorm();
    const double s = area > 0 ? std::sqrt(std::max(0.0, s2)) / (std::sqrt(8.0) * area) : 0.0;
    scaled.row(j) = s * normals.row(j);
  }
  return scaled;
}
} // namespace deform
