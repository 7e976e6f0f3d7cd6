#include "GreenCoordinates.h"

#include "CageGeometry.h"
#include "VectorMath.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform
{
namespace
{
// GCTriInt(p, v1, v2, eta) of the paper's appendix, the integral over the triangle
// (p, v1, v2) of the Green function about eta (eta's projection being p), split around its
// transcendental calls so that those run batched (vectorised) over all faces of the cage.
// The paper's angles enter only through sines and cosines, which come from dot and cross
// products here, and its two logarithms are merged into one: per call one atan2 (the angle
// beta), two atan and one log.
struct Integral
{
  double SqrtC = 0.0;
  double SqrtL = 0.0;
  bool Zero = true;
};

Integral PrepareIntegral(const Eigen::Vector3d& p, const Eigen::Vector3d& v1,
  const Eigen::Vector3d& v2, const Eigen::Vector3d& eta, double tiny2, double& betaY, double& betaX,
  double* atanArguments, double& logArgument)
{
  Integral r;
  betaY = 0.0;
  betaX = 1.0;
  atanArguments[0] = atanArguments[1] = 0.0;
  logArgument = 1.0;
  const Eigen::Vector3d e = v2 - v1, a = p - v1, q1 = v1 - p, q2 = v2 - p;
  const double le2 = e.squaredNorm(), la2 = a.squaredNorm(), lq22 = q2.squaredNorm();
  const double area2 = e.cross(a).squaredNorm(); // (twice the sub-triangle's area)^2
  // A degenerate sub-triangle (p on its edge line or at a vertex) has no area to integrate.
  if (area2 <= tiny2 * tiny2 || la2 <= tiny2 || lq22 <= tiny2)
  {
    return r;
  }
  const double le = std::sqrt(le2), la = std::sqrt(la2);
  const double cosAlpha = e.dot(a) / (le * la);
  const double sinAlpha = std::sqrt(area2) / (le * la);
  const double l12 = std::sqrt(q1.squaredNorm() * lq22);
  const double cosBeta = q1.dot(q2) / l12;
  const double sinBeta = q1.cross(q2).norm() / l12;
  // t = alpha and alpha + beta (pi - theta of the paper): sin t = S > 0, cos t = -C.
  const double sinT[2] = { sinAlpha, sinAlpha * cosBeta + cosAlpha * sinBeta };
  const double cosT[2] = { cosAlpha, cosAlpha * cosBeta - sinAlpha * sinBeta };
  if (sinT[0] <= 1e-12 || sinT[1] <= 1e-12)
  {
    return r; // p (nearly) on the edge's line: a sliver without area
  }
  const double lambda = area2 / le2; // |p - v1|^2 sin^2(alpha)
  const double c = (p - eta).squaredNorm();
  r.SqrtL = std::sqrt(lambda);
  r.SqrtC = std::sqrt(c);
  r.Zero = false;
  betaY = sinBeta;
  betaX = cosBeta;
  // I(theta) = -1/2 [2 sqrt(c) atan(sqrt(c) C / sqrt(lambda + S^2 c)) + sqrt(lambda) log(L)],
  // L = 2 sqrt(lambda) S^2 / (1 - C)^2 (1 - 2 c C / (c (1 + C) + lambda + R)),
  // R = sqrt(lambda^2 + lambda c S^2). Rewritten without cancellation (every term below is
  // non-negative): S^2 / (1 - C)^2 = (1 + C) / (1 - C), and
  // 1 - 2 c C / (c (1 + C) + lambda + R) = (c (1 - C) + lambda + R) / (c (1 + C) + lambda + R),
  // with 1 +- C = 1 -+ cos t taken as S^2 / (1 +- cos t) where the difference would cancel.
  double L[2];
  for (int k = 0; k < 2; ++k)
  {
    const double S = sinT[k], C = -cosT[k];
    const double onePlusCos = cosT[k] >= 0 ? 1.0 + cosT[k] : S * S / (1.0 - cosT[k]);
    const double oneMinusCos = cosT[k] <= 0 ? 1.0 - cosT[k] : S * S / (1.0 + cosT[k]);
    const double R = std::sqrt(lambda * lambda + lambda * c * S * S);
    atanArguments[k] = r.SqrtC * C / std::sqrt(lambda + S * S * c);
    L[k] =
      oneMinusCos / onePlusCos * (c * onePlusCos + lambda + R) / (c * oneMinusCos + lambda + R);
  }
  logArgument = L[0] / L[1]; // the factor 2 sqrt(lambda) of L cancels
  return r;
}

double FinishIntegral(const Integral& r, double beta, const double* atans, double logL)
{
  if (r.Zero)
  {
    return 0.0;
  }
  const double difference = -r.SqrtC * (atans[0] - atans[1]) - 0.5 * r.SqrtL * logL;
  return -std::abs(difference - r.SqrtC * beta) / (4.0 * M_PI);
}

// The contributions of a batch of faces at a point (Algorithm 1 of the paper, per face):
// Add() each face, then Evaluate() adds to phi and returns each face's psi in order.
class FaceBatch
{
public:
  void Clear() { this->Faces.clear(); }

  void Add(const Eigen::Vector3d (&corner)[3], const Eigen::Vector3d& n, const Eigen::Vector3d& eta,
    const int (&ids)[3], double tiny2)
  {
    this->Faces.emplace_back();
    Face& f = this->Faces.back();
    const std::size_t slot = 6 * (this->Faces.size() - 1);
    this->Resize(slot + 6);
    for (int l = 0; l < 3; ++l)
    {
      f.V[l] = corner[l] - eta;
      f.Ids[l] = ids[l];
    }
    f.Normal = n;
    const Eigen::Vector3d p = f.V[0].dot(n) * n;
    const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    for (int l = 0; l < 3; ++l)
    {
      const int next = (l + 1) % 3;
      f.S[l] = (f.V[l] - p).cross(f.V[next] - p).dot(n) < 0 ? -1.0 : 1.0;
      // I_l = GCTriInt(p, v_l, v_l+1, 0) and II_l = GCTriInt(0, v_l+1, v_l, 0).
      const std::size_t a = slot + l, b = slot + 3 + l;
      f.Terms[l] = PrepareIntegral(p, f.V[l], f.V[next], origin, tiny2, this->BetaY[a],
        this->BetaX[a], &this->AtanArguments[2 * a], this->LogArguments[a]);
      f.Terms[3 + l] = PrepareIntegral(origin, f.V[next], f.V[l], origin, tiny2, this->BetaY[b],
        this->BetaX[b], &this->AtanArguments[2 * b], this->LogArguments[b]);
      const Eigen::Vector3d q = f.V[next].cross(f.V[l]);
      const double length = q.norm();
      f.N[l] = length > 0 ? Eigen::Vector3d(q / length) : Eigen::Vector3d::Zero();
    }
  }

  void Evaluate(Eigen::VectorXd& phi, double* psi)
  {
    const std::size_t slots = 6 * this->Faces.size();
    vectormath::Atan2(this->BetaY.data(), this->BetaX.data(), this->Beta.data(), slots);
    vectormath::Atan(this->AtanArguments.data(), this->Atans.data(), 2 * slots);
    vectormath::Log(this->LogArguments.data(), this->Logs.data(), slots);
    for (std::size_t face = 0; face < this->Faces.size(); ++face)
    {
      const Face& f = this->Faces[face];
      double value[6];
      for (int t = 0; t < 6; ++t)
      {
        const std::size_t s = 6 * face + t;
        value[t] = FinishIntegral(f.Terms[t], this->Beta[s], &this->Atans[2 * s], this->Logs[s]);
      }
      const double I = -std::abs(f.S[0] * value[0] + f.S[1] * value[1] + f.S[2] * value[2]);
      Eigen::Vector3d w = f.Normal * I;
      for (int l = 0; l < 3; ++l)
      {
        w += f.N[l] * value[3 + l];
      }
      if (w.squaredNorm() > 1e-30)
      {
        for (int l = 0; l < 3; ++l)
        {
          const Eigen::Vector3d& Nn = f.N[(l + 1) % 3];
          const double denominator = Nn.dot(f.V[l]);
          if (denominator != 0.0)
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
    Eigen::Vector3d V[3]; // corners relative to the point
    Eigen::Vector3d N[3]; // unit normals of the planes through the point and each edge
    Eigen::Vector3d Normal;
    double S[3];
    Integral Terms[6];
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
  std::vector<double> BetaY, BetaX, Beta, AtanArguments, Atans, LogArguments, Logs;
};

// One face's contribution at eta, alone: adds to phi, returns psi.
double FaceContribution(const Eigen::Vector3d (&corner)[3], const Eigen::Vector3d& n,
  const Eigen::Vector3d& eta, const int (&ids)[3], Eigen::VectorXd& phi, double tiny2)
{
  FaceBatch batch;
  batch.Add(corner, n, eta, ids, tiny2);
  double psi = 0.0;
  batch.Evaluate(phi, &psi);
  return psi;
}
} // namespace

namespace
{
// The integrals of every face at x, for x off the cage surface (at least `tolerance` from
// it). A face whose plane nearly holds x (x beside it, in its plane) is evaluated as the mean
// of two points on either side of the plane, where its closed form is accurate; its
// contribution is smooth there.
void FaceIntegrals(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, double tiny2, double nearPlane, Eigen::VectorXd& phi,
  Eigen::VectorXd& psi)
{
  const Eigen::Index k = vertices.rows(), m = triangles.rows();
  phi.setZero(k);
  psi.setZero(m);
  thread_local FaceBatch batch;
  thread_local std::vector<Eigen::Index> batched;
  thread_local std::vector<double> batchedPsi;
  batch.Clear();
  batched.clear();
  Eigen::VectorXd phiA, phiB;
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
    const double height = (x - corner[0]).dot(n);
    if (std::abs(height) > nearPlane)
    {
      batch.Add(corner, n, x, ids, tiny2);
      batched.push_back(j);
      continue;
    }
    // Beside the face by at least `nearPlane` (x is off the surface): probe on each side at
    // `nearPlane` (or half the distance to the face, if less), where the closed form is still
    // accurate and the mean is within O(offset^2) of the value.
    const Eigen::Vector3d q = x - height * n;
    const double offset = std::min(10.0 * nearPlane,
      0.5 * std::sqrt(PointTriangleDistance2(x, corner[0], corner[1], corner[2])));
    phiA.setZero(k);
    phiB.setZero(k);
    const double a = FaceContribution(corner, n, q + offset * n, ids, phiA, tiny2);
    const double b = FaceContribution(corner, n, q - offset * n, ids, phiB, tiny2);
    psi[j] = 0.5 * (a + b);
    for (int l = 0; l < 3; ++l)
    {
      phi[ids[l]] += 0.5 * (phiA[ids[l]] + phiB[ids[l]]);
    }
  }
  batchedPsi.resize(batched.size());
  batch.Evaluate(phi, batchedPsi.data());
  for (std::size_t b = 0; b < batched.size(); ++b)
  {
    psi[batched[b]] = batchedPsi[b];
  }
}
} // namespace

bool GreenCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& phi, Eigen::VectorXd& psi)
{
  const Eigen::Index k = vertices.rows(), m = triangles.rows();
  phi.setZero(k);
  psi.setZero(m);
  if (k == 0 || m == 0)
  {
    return false;
  }
  const double size = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
  const double tiny2 = 1e-28 * size * size;
  const double tolerance = 1e-6 * size;

  double distance2;
  const Eigen::Index nearest = NearestTriangle(vertices, triangles, x, distance2);
  if (distance2 <= tolerance * tolerance)
  {
    // On the cage (or within `tolerance` of it, also at its edges and vertices, where several
    // faces meet): the interior limit, extrapolated from two points inside along minus the
    // sum of the normals of the faces there: 2 f(x + h d) - f(x + 2 h d), error O(h^2).
    const Eigen::MatrixX3d normals = TriangleNormals(vertices, triangles);
    Eigen::Vector3d outward = Eigen::Vector3d::Zero();
    for (Eigen::Index j = 0; j < m; ++j)
    {
      const double d2 = PointTriangleDistance2(x, vertices.row(triangles(j, 0)),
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
    Eigen::VectorXd phi2, psi2;
    FaceIntegrals(vertices, triangles, x + h * inward, tiny2, tolerance, phi, psi);
    FaceIntegrals(vertices, triangles, x + 2.0 * h * inward, tiny2, tolerance, phi2, psi2);
    phi = 2.0 * phi - phi2;
    psi = 2.0 * psi - psi2;
    return true;
  }

  FaceIntegrals(vertices, triangles, x, tiny2, tolerance, phi, psi);
  if (WindingNumber(vertices, triangles, x) >= 0.5)
  {
    return true;
  }
  // Outside: continue the map across the nearest face (x = sum alpha_l v_l + alpha_4 n).
  const Eigen::Index j = nearest;
  const Eigen::Vector3d a = vertices.row(triangles(j, 0));
  const Eigen::Vector3d u = vertices.row(triangles(j, 1)).transpose() - a;
  const Eigen::Vector3d v = vertices.row(triangles(j, 2)).transpose() - a;
  Eigen::Vector3d n = u.cross(v);
  n.normalize();
  Eigen::Matrix3d frame;
  frame << u, v, n;
  const Eigen::Vector3d alpha = frame.partialPivLu().solve(x - a);
  phi[triangles(j, 0)] += 1.0 - alpha[0] - alpha[1];
  phi[triangles(j, 1)] += alpha[0];
  phi[triangles(j, 2)] += alpha[1];
  psi[j] += alpha[2];
  return false;
}

bool GreenCoordinatesAndGradients(const Eigen::MatrixX3d& vertices,
  const Eigen::MatrixX3i& triangles, const Eigen::Vector3d& x, Eigen::VectorXd& phi,
  Eigen::VectorXd& psi, Eigen::MatrixX3d& dphi, Eigen::MatrixX3d& dpsi)
{
  const bool inside = GreenCoordinates(vertices, triangles, x, phi, psi);
  const double size = vertices.rows() > 0
    ? (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm()
    : 0.0;
  const double h = 1e-5 * size;
  dphi.setZero(phi.size(), 3);
  dpsi.setZero(psi.size(), 3);
  if (h <= 0)
  {
    return inside;
  }
  Eigen::VectorXd phiPlus, psiPlus, phiMinus, psiMinus;
  for (int c = 0; c < 3; ++c)
  {
    const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(c);
    GreenCoordinates(vertices, triangles, x + step, phiPlus, psiPlus);
    GreenCoordinates(vertices, triangles, x - step, phiMinus, psiMinus);
    dphi.col(c) = (phiPlus - phiMinus) / (2.0 * h);
    dpsi.col(c) = (psiPlus - psiMinus) / (2.0 * h);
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
