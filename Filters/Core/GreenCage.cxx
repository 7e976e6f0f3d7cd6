#include "GreenCage.h"

#include "CageGeometry.h"
#include "DeformSIMD.h"
#include "GreenCoordinates.h"
#include "VectorMath.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform
{
namespace
{
// Points evaluated together by GreenLanes.
constexpr std::size_t Lanes = 8;

// Columns of GreenCage::Faces.
constexpr int NormalAt = 0;       // n (3)
constexpr int EdgeNormalAt = 3;   // m_e (3 x 3): edge e's component c at 3 + 3 e + c
constexpr int HatGradientAt = 12; // g_i (3 x 3): corner i's component c at 12 + 3 i + c
constexpr int HatEdgeAt = 21;     // g_i . m_e at 21 + 3 i + e
constexpr int EdgeSignAt = 30;    // +1 where edge e runs as in the edge table, else -1 (3)
constexpr int FaceConstants = 33;

// The steps shared by both lane kernels, inlined into each clone (so vectorised there).

// Per cage vertex j and lane l: a = v_j - x (a[(3 j + c) * Lanes + l]), r = |a| (r[j * Lanes
// + l]) and, with Gradients, invR = 1 / r.
template <bool Gradients>
DEFORM_ALWAYS_INLINE void VertexOffsets(const double* vx, const double* vy, const double* vz,
  std::size_t k, const double* x, double* a, double* r, double* invR)
{
  constexpr std::size_t L = Lanes;
  for (std::size_t j = 0; j < k; ++j)
  {
    double* aj = a + 3 * j * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      const double v0 = vx[j] - x[l], v1 = vy[j] - x[L + l], v2 = vz[j] - x[2 * L + l];
      aj[l] = v0;
      aj[L + l] = v1;
      aj[2 * L + l] = v2;
      const double length = std::sqrt(v0 * v0 + v1 * v1 + v2 * v2);
      r[j * L + l] = length;
      if (Gradients)
      {
        invR[j * L + l] = 1.0 / length;
      }
    }
  }
}

// Per edge e (from e0 to e1) and lane: logs = L_e = log((r_s + r_t + l) / (r_s + r_t - l)),
// with r_s + r_t - l = 2 P / (r_s + r_t + l), P = r_s r_t + a_s.a_t, and P = |a_s x a_t|^2 /
// (r_s r_t - a_s.a_t) where a_s.a_t < 0 (x near the edge), so that nothing cancels.
// With Gradients (invR given), per edge and lane 3 components each (at (3 e + c) * Lanes + l):
// gradL = grad L_e = (l / P) (a_s / r_s + a_t / r_t), and
// gradOmega = (a_s x a_t) (r_s + r_t) / (r_s r_t P), the edge's share of the gradient of the
// solid angle of a face that runs along it from e0 to e1 (Biot and Savart's segment).
template <bool Gradients>
DEFORM_ALWAYS_INLINE void EdgeTerms(const int* e0, const int* e1, const double* lengths,
  std::size_t E, const double* a, const double* r, const double* invR, double* logs, double* gradL,
  double* gradOmega)
{
  constexpr std::size_t L = Lanes;
  for (std::size_t e = 0; e < E; ++e)
  {
    const std::size_t s = static_cast<std::size_t>(e0[e]), u = static_cast<std::size_t>(e1[e]);
    const double* as = a + 3 * s * L;
    const double* at = a + 3 * u * L;
    const double* rs = r + s * L;
    const double* rt = r + u * L;
    const double* is = Gradients ? invR + s * L : nullptr;
    const double* it = Gradients ? invR + u * L : nullptr;
    double* gL = Gradients ? gradL + 3 * e * L : nullptr;
    double* gO = Gradients ? gradOmega + 3 * e * L : nullptr;
    const double length = lengths[e];
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      const double p0 = as[l], p1 = as[L + l], p2 = as[2 * L + l];
      const double q0 = at[l], q1 = at[L + l], q2 = at[2 * L + l];
      const double dot = p0 * q0 + p1 * q1 + p2 * q2;
      const double c0 = p1 * q2 - p2 * q1, c1 = p2 * q0 - p0 * q2, c2 = p0 * q1 - p1 * q0;
      const double product = rs[l] * rt[l];
      // 1 / P with one division either way.
      const double invP =
        dot >= 0.0 ? 1.0 / (product + dot) : (product - dot) / (c0 * c0 + c1 * c1 + c2 * c2);
      const double sum = rs[l] + rt[l] + length;
      logs[e * L + l] = 0.5 * sum * sum * invP;
      if (Gradients)
      {
        const double scale = length * invP;
        gL[l] = scale * (p0 * is[l] + q0 * it[l]);
        gL[L + l] = scale * (p1 * is[l] + q1 * it[l]);
        gL[2 * L + l] = scale * (p2 * is[l] + q2 * it[l]);
        const double biot = (rs[l] + rt[l]) * is[l] * it[l] * invP;
        gO[l] = biot * c0;
        gO[L + l] = biot * c1;
        gO[2 * L + l] = biot * c2;
      }
    }
  }
  vectormath::Log(logs, logs, E * L);
}

// Per face f and lane: half the solid angle, omega = atan2(a_1 . (a_2 x a_3),
// r_1 r_2 r_3 + (a_1.a_2) r_3 + (a_1.a_3) r_2 + (a_2.a_3) r_1); numerator and denominator are
// scratch (m x Lanes each).
DEFORM_ALWAYS_INLINE void HalfSolidAngles(const int* const t[3], std::size_t m, const double* a,
  const double* r, double* numerator, double* denominator, double* omega)
{
  constexpr std::size_t L = Lanes;
  for (std::size_t f = 0; f < m; ++f)
  {
    const double* a1 = a + 3 * static_cast<std::size_t>(t[0][f]) * L;
    const double* a2 = a + 3 * static_cast<std::size_t>(t[1][f]) * L;
    const double* a3 = a + 3 * static_cast<std::size_t>(t[2][f]) * L;
    const double* r1 = r + static_cast<std::size_t>(t[0][f]) * L;
    const double* r2 = r + static_cast<std::size_t>(t[1][f]) * L;
    const double* r3 = r + static_cast<std::size_t>(t[2][f]) * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      const double p0 = a1[l], p1 = a1[L + l], p2 = a1[2 * L + l];
      const double q0 = a2[l], q1 = a2[L + l], q2 = a2[2 * L + l];
      const double s0 = a3[l], s1 = a3[L + l], s2 = a3[2 * L + l];
      numerator[f * L + l] =
        p0 * (q1 * s2 - q2 * s1) + p1 * (q2 * s0 - q0 * s2) + p2 * (q0 * s1 - q1 * s0);
      denominator[f * L + l] = r1[l] * r2[l] * r3[l] + (p0 * q0 + p1 * q1 + p2 * q2) * r3[l] +
        (p0 * s0 + p1 * s1 + p2 * s2) * r2[l] + (q0 * s0 + q1 * s1 + q2 * s2) * r1[l];
    }
  }
  vectormath::Atan2(numerator, denominator, omega, m * L);
}

// GreenCage::Coordinates for Lanes points at once, each loop over the lanes vectorised (see
// the header for the closed forms). Column pointers of the cage: vx, vy, vz (k), the
// triangles' corners t[0..2] and edges te[0..2] (m; edge l from corner l to l + 1), the
// edges' ends e0, e1 and lengths (E), the face constants faces (m x FaceConstants, row-major).
// x:       3 x Lanes, the points (x[c * Lanes + l]).
// scratch: (4 k + E + 3 m) x Lanes doubles.
// phi:     out, k x Lanes (phi[i * Lanes + l]).
// psi:     out, m x Lanes.
// winding: out, Lanes: the winding numbers.
// special: out, Lanes: 1 where the point is within `tolerance` of a face's plane (its values
//          are meaningless: the caller evaluates it one by one), else 0.
DEFORM_CLONES_AVX2 void GreenLanes(const double* vx, const double* vy, const double* vz,
  std::size_t k, const int* const t[3], const int* const te[3], std::size_t m, const int* e0,
  const int* e1, const double* lengths, std::size_t E, const double* faces, const double* x,
  double tolerance, double* scratch, double* phi, double* psi, double* winding, int* special)
{
  constexpr std::size_t L = Lanes;
  double* a = scratch;              // 3k x L: a[(3 j + c) * L + l] = (v_j - x)_c
  double* r = a + 3 * k * L;        // k x L: |v_j - x|
  double* logs = r + k * L;         // E x L: L_e
  double* numerator = logs + E * L; // m x L: the solid angle's atan2 arguments
  double* denominator = numerator + m * L;
  double* omega = denominator + m * L;
  for (std::size_t l = 0; l < L; ++l)
  {
    special[l] = 0;
    winding[l] = 0.0;
  }
  std::fill(phi, phi + k * L, 0.0);
  VertexOffsets<false>(vx, vy, vz, k, x, a, r, nullptr);
  EdgeTerms<false>(e0, e1, lengths, E, a, r, nullptr, logs, nullptr, nullptr);
  HalfSolidAngles(t, m, a, r, numerator, denominator, omega);
  constexpr double quarterPi = 0.25 / M_PI;
  for (std::size_t f = 0; f < m; ++f)
  {
    const double* cf = faces + f * FaceConstants;
    // Named pointers, not arrays of them: the lane loop below vectorises only so.
    const double* a0 = a + 3 * static_cast<std::size_t>(t[0][f]) * L;
    const double* a1 = a + 3 * static_cast<std::size_t>(t[1][f]) * L;
    const double* a2 = a + 3 * static_cast<std::size_t>(t[2][f]) * L;
    double* phi0 = phi + static_cast<std::size_t>(t[0][f]) * L;
    double* phi1 = phi + static_cast<std::size_t>(t[1][f]) * L;
    double* phi2 = phi + static_cast<std::size_t>(t[2][f]) * L;
    const double* log0 = logs + static_cast<std::size_t>(te[0][f]) * L;
    const double* log1 = logs + static_cast<std::size_t>(te[1][f]) * L;
    const double* log2 = logs + static_cast<std::size_t>(te[2][f]) * L;
    const double* omegaF = omega + f * L;
    double* psiF = psi + f * L;
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      // Written out (no arrays indexed in the loop): it vectorises only so.
      const double p0 = a0[l], p1 = a0[L + l], p2 = a0[2 * L + l];
      const double q0 = a1[l], q1 = a1[L + l], q2 = a1[2 * L + l];
      const double s0 = a2[l], s1 = a2[L + l], s2 = a2[2 * L + l];
      const double le0 = log0[l], le1 = log1[l], le2 = log2[l];
      const double h = cf[NormalAt] * p0 + cf[NormalAt + 1] * p1 + cf[NormalAt + 2] * p2;
      special[l] |= std::abs(h) <= tolerance ? 1 : 0;
      const double o = 2.0 * omegaF[l];
      winding[l] += o;
      // psi = (sum_e (a_e . m_e) L_e - h Omega) / (4 pi), edge e starting at corner e.
      const double* m0 = cf + EdgeNormalAt;
      const double* m1 = m0 + 3;
      const double* m2 = m0 + 6;
      psiF[l] = quarterPi *
        ((p0 * m0[0] + p1 * m0[1] + p2 * m0[2]) * le0 +
          (q0 * m1[0] + q1 * m1[1] + q2 * m1[2]) * le1 +
          (s0 * m2[0] + s1 * m2[1] + s2 * m2[2]) * le2 - h * o);
      // phi_i += (lambda_i Omega - h sum_e (g_i . m_e) L_e) / (4 pi), with the hat function
      // at x's projection lambda_i = g_i . (x - x_{i+1}) = -g_i . a_{i+1}.
      const double* g0 = cf + HatGradientAt;
      const double* g1 = g0 + 3;
      const double* g2 = g0 + 6;
      const double* gm0 = cf + HatEdgeAt;
      const double* gm1 = gm0 + 3;
      const double* gm2 = gm0 + 6;
      const double lambda0 = -(g0[0] * q0 + g0[1] * q1 + g0[2] * q2);
      const double lambda1 = -(g1[0] * s0 + g1[1] * s1 + g1[2] * s2);
      const double lambda2 = -(g2[0] * p0 + g2[1] * p1 + g2[2] * p2);
      const double add[3] = { quarterPi *
          (lambda0 * o - h * (gm0[0] * le0 + gm0[1] * le1 + gm0[2] * le2)),
        quarterPi * (lambda1 * o - h * (gm1[0] * le0 + gm1[1] * le1 + gm1[2] * le2)),
        quarterPi * (lambda2 * o - h * (gm2[0] * le0 + gm2[1] * le1 + gm2[2] * le2)) };
      phi0[l] += add[0];
      phi1[l] += add[1];
      phi2[l] += add[2];
    }
  }
#pragma omp simd
  for (std::size_t l = 0; l < L; ++l)
  {
    winding[l] *= quarterPi;
  }
}

// GreenLanes with the gradients (with respect to x), each loop over the lanes vectorised:
// grad h = -n, grad lambda_i = g_i, grad (a_e . m_e) = -m_e, and grad L_e and grad Omega from
// EdgeTerms, through the product rule.
// scratch: (5 k + 7 E + 3 m) x Lanes doubles.
// dphi:    out, 3k x Lanes (dphi[(3 i + c) * Lanes + l]).
// dpsi:    out, 3m x Lanes.
DEFORM_CLONES_AVX2 void GreenLanesAndGradients(const double* vx, const double* vy, const double* vz,
  std::size_t k, const int* const t[3], const int* const te[3], std::size_t m, const int* e0,
  const int* e1, const double* lengths, std::size_t E, const double* faces, const double* x,
  double tolerance, double* scratch, double* phi, double* psi, double* dphi, double* dpsi,
  double* winding, int* special)
{
  constexpr std::size_t L = Lanes;
  double* a = scratch;               // 3k x L
  double* r = a + 3 * k * L;         // k x L
  double* invR = r + k * L;          // k x L
  double* logs = invR + k * L;       // E x L
  double* gradL = logs + E * L;      // 3E x L
  double* gradO = gradL + 3 * E * L; // 3E x L
  double* numerator = gradO + 3 * E * L;
  double* denominator = numerator + m * L;
  double* omega = denominator + m * L;
  for (std::size_t l = 0; l < L; ++l)
  {
    special[l] = 0;
    winding[l] = 0.0;
  }
  std::fill(phi, phi + k * L, 0.0);
  std::fill(dphi, dphi + 3 * k * L, 0.0);
  VertexOffsets<true>(vx, vy, vz, k, x, a, r, invR);
  EdgeTerms<true>(e0, e1, lengths, E, a, r, invR, logs, gradL, gradO);
  HalfSolidAngles(t, m, a, r, numerator, denominator, omega);
  constexpr double quarterPi = 0.25 / M_PI;
  for (std::size_t f = 0; f < m; ++f)
  {
    const double* cf = faces + f * FaceConstants;
    const double* a0 = a + 3 * static_cast<std::size_t>(t[0][f]) * L;
    const double* a1 = a + 3 * static_cast<std::size_t>(t[1][f]) * L;
    const double* a2 = a + 3 * static_cast<std::size_t>(t[2][f]) * L;
    double* phi0 = phi + static_cast<std::size_t>(t[0][f]) * L;
    double* phi1 = phi + static_cast<std::size_t>(t[1][f]) * L;
    double* phi2 = phi + static_cast<std::size_t>(t[2][f]) * L;
    double* dphi0 = dphi + 3 * static_cast<std::size_t>(t[0][f]) * L;
    double* dphi1 = dphi + 3 * static_cast<std::size_t>(t[1][f]) * L;
    double* dphi2 = dphi + 3 * static_cast<std::size_t>(t[2][f]) * L;
    const std::size_t edge0 = static_cast<std::size_t>(te[0][f]);
    const std::size_t edge1 = static_cast<std::size_t>(te[1][f]);
    const std::size_t edge2 = static_cast<std::size_t>(te[2][f]);
    const double* log0 = logs + edge0 * L;
    const double* log1 = logs + edge1 * L;
    const double* log2 = logs + edge2 * L;
    const double* gL0 = gradL + 3 * edge0 * L;
    const double* gL1 = gradL + 3 * edge1 * L;
    const double* gL2 = gradL + 3 * edge2 * L;
    const double* gO0 = gradO + 3 * edge0 * L;
    const double* gO1 = gradO + 3 * edge1 * L;
    const double* gO2 = gradO + 3 * edge2 * L;
    const double* omegaF = omega + f * L;
    double* psiF = psi + f * L;
    double* dpsiF = dpsi + 3 * f * L;
    const double* n = cf + NormalAt;
    const double* m0 = cf + EdgeNormalAt;
    const double* m1 = m0 + 3;
    const double* m2 = m0 + 6;
    const double* g0 = cf + HatGradientAt;
    const double* g1 = g0 + 3;
    const double* g2 = g0 + 6;
    const double* gm0 = cf + HatEdgeAt;
    const double* gm1 = gm0 + 3;
    const double* gm2 = gm0 + 6;
    const double sign0 = cf[EdgeSignAt], sign1 = cf[EdgeSignAt + 1], sign2 = cf[EdgeSignAt + 2];
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l)
    {
      // Written out (no arrays indexed in the loop): it vectorises only so.
      const double p0 = a0[l], p1 = a0[L + l], p2 = a0[2 * L + l];
      const double q0 = a1[l], q1 = a1[L + l], q2 = a1[2 * L + l];
      const double s0 = a2[l], s1 = a2[L + l], s2 = a2[2 * L + l];
      const double le0 = log0[l], le1 = log1[l], le2 = log2[l];
      const double h = n[0] * p0 + n[1] * p1 + n[2] * p2;
      special[l] |= std::abs(h) <= tolerance ? 1 : 0;
      const double o = 2.0 * omegaF[l];
      winding[l] += o;
      // grad Omega: the three edges' shares, each with the face's direction along it.
      const double go0 = sign0 * gO0[l] + sign1 * gO1[l] + sign2 * gO2[l];
      const double go1 = sign0 * gO0[L + l] + sign1 * gO1[L + l] + sign2 * gO2[L + l];
      const double go2 = sign0 * gO0[2 * L + l] + sign1 * gO1[2 * L + l] + sign2 * gO2[2 * L + l];
      const double am0 = p0 * m0[0] + p1 * m0[1] + p2 * m0[2];
      const double am1 = q0 * m1[0] + q1 * m1[1] + q2 * m1[2];
      const double am2 = s0 * m2[0] + s1 * m2[1] + s2 * m2[2];
      psiF[l] = quarterPi * (am0 * le0 + am1 * le1 + am2 * le2 - h * o);
      // grad psi = (sum_e (-m_e L_e + (a_e . m_e) grad L_e) + n Omega - h grad Omega) / (4 pi)
      dpsiF[l] = quarterPi *
        (-(m0[0] * le0 + m1[0] * le1 + m2[0] * le2) + am0 * gL0[l] + am1 * gL1[l] + am2 * gL2[l] +
          n[0] * o - h * go0);
      dpsiF[L + l] = quarterPi *
        (-(m0[1] * le0 + m1[1] * le1 + m2[1] * le2) + am0 * gL0[L + l] + am1 * gL1[L + l] +
          am2 * gL2[L + l] + n[1] * o - h * go1);
      dpsiF[2 * L + l] = quarterPi *
        (-(m0[2] * le0 + m1[2] * le1 + m2[2] * le2) + am0 * gL0[2 * L + l] + am1 * gL1[2 * L + l] +
          am2 * gL2[2 * L + l] + n[2] * o - h * go2);
      // phi_i += (lambda_i Omega - h E_i) / (4 pi), E_i = sum_e (g_i . m_e) L_e, and
      // grad = (g_i Omega + lambda_i grad Omega + n E_i - h sum_e (g_i . m_e) grad L_e) / (4 pi).
      const double lambda0 = -(g0[0] * q0 + g0[1] * q1 + g0[2] * q2);
      const double lambda1 = -(g1[0] * s0 + g1[1] * s1 + g1[2] * s2);
      const double lambda2 = -(g2[0] * p0 + g2[1] * p1 + g2[2] * p2);
      const double E0 = gm0[0] * le0 + gm0[1] * le1 + gm0[2] * le2;
      const double E1 = gm1[0] * le0 + gm1[1] * le1 + gm1[2] * le2;
      const double E2 = gm2[0] * le0 + gm2[1] * le1 + gm2[2] * le2;
      phi0[l] += quarterPi * (lambda0 * o - h * E0);
      phi1[l] += quarterPi * (lambda1 * o - h * E1);
      phi2[l] += quarterPi * (lambda2 * o - h * E2);
      const double gl[3][3] = { { gL0[l], gL0[L + l], gL0[2 * L + l] },
        { gL1[l], gL1[L + l], gL1[2 * L + l] }, { gL2[l], gL2[L + l], gL2[2 * L + l] } };
      const double go[3] = { go0, go1, go2 };
#pragma GCC unroll 3
      for (int c = 0; c < 3; ++c)
      {
        dphi0[c * L + l] += quarterPi *
          (g0[c] * o + lambda0 * go[c] + n[c] * E0 -
            h * (gm0[0] * gl[0][c] + gm0[1] * gl[1][c] + gm0[2] * gl[2][c]));
        dphi1[c * L + l] += quarterPi *
          (g1[c] * o + lambda1 * go[c] + n[c] * E1 -
            h * (gm1[0] * gl[0][c] + gm1[1] * gl[1][c] + gm1[2] * gl[2][c]));
        dphi2[c * L + l] += quarterPi *
          (g2[c] * o + lambda2 * go[c] + n[c] * E2 -
            h * (gm2[0] * gl[0][c] + gm2[1] * gl[1][c] + gm2[2] * gl[2][c]));
      }
    }
  }
#pragma omp simd
  for (std::size_t l = 0; l < L; ++l)
  {
    winding[l] *= quarterPi;
  }
}
} // namespace

GreenCage::GreenCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles)
  : Vertices(vertices)
  , Triangles(triangles)
{
  const Eigen::Index m = triangles.rows();
  EdgeTable(triangles, this->Edges, this->TriangleEdges);
  const Eigen::Index E = this->Edges.rows();
  this->EdgeLengths.resize(E);
  for (Eigen::Index e = 0; e < E; ++e)
  {
    this->EdgeLengths[e] =
      (vertices.row(this->Edges(e, 1)) - vertices.row(this->Edges(e, 0))).norm();
  }
  this->Faces.assign(static_cast<std::size_t>(m) * FaceConstants, 0.0);
  for (Eigen::Index f = 0; f < m; ++f)
  {
    Eigen::Vector3d x[3];
    for (int i = 0; i < 3; ++i)
    {
      x[i] = vertices.row(triangles(f, i)).transpose();
    }
    const Eigen::Vector3d area2 = (x[1] - x[0]).cross(x[2] - x[0]); // 2 A n
    const double twiceArea = area2.norm();
    const Eigen::Vector3d n =
      twiceArea > 0 ? Eigen::Vector3d(area2 / twiceArea) : Eigen::Vector3d::Zero();
    double* face = this->Faces.data() + static_cast<std::size_t>(f) * FaceConstants;
    Eigen::Vector3d me[3], g[3];
    for (int i = 0; i < 3; ++i)
    {
      const Eigen::Vector3d edge = x[(i + 1) % 3] - x[i];
      const double length = edge.norm();
      me[i] = length > 0 ? Eigen::Vector3d(edge.cross(n) / length) : Eigen::Vector3d::Zero();
      // grad lambda_i = n x (x_{i+2} - x_{i+1}) / (2 A).
      g[i] = twiceArea > 0 ? Eigen::Vector3d(n.cross(x[(i + 2) % 3] - x[(i + 1) % 3]) / twiceArea)
                           : Eigen::Vector3d::Zero();
    }
    for (int c = 0; c < 3; ++c)
    {
      face[NormalAt + c] = n[c];
      face[EdgeSignAt + c] = triangles(f, c) < triangles(f, (c + 1) % 3) ? 1.0 : -1.0;
    }
    for (int i = 0; i < 3; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        face[EdgeNormalAt + 3 * i + c] = me[i][c];
        face[HatGradientAt + 3 * i + c] = g[i][c];
        face[HatEdgeAt + 3 * i + c] = g[i].dot(me[c]);
      }
    }
  }
  if (vertices.rows() > 0)
  {
    this->Tolerance = 1e-6 * (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
  }
}

void GreenCage::Coordinates(
  const double* points, std::size_t count, double* coordinates, bool* inside) const
{
  this->Evaluate(points, count, coordinates, nullptr, inside);
}

void GreenCage::CoordinatesAndGradients(const double* points, std::size_t count,
  double* coordinates, double* gradients, bool* inside) const
{
  this->Evaluate(points, count, coordinates, gradients, inside);
}

void GreenCage::Evaluate(const double* points, std::size_t count, double* coordinates,
  double* gradients, bool* inside) const
{
  const std::size_t k = static_cast<std::size_t>(this->Vertices.rows());
  const std::size_t m = static_cast<std::size_t>(this->Triangles.rows());
  const std::size_t E = static_cast<std::size_t>(this->Edges.rows());
  if (count == 0)
  {
    return;
  }
  const std::size_t stride = k + m;
  if (k == 0 || m == 0)
  {
    std::fill(coordinates, coordinates + count * stride, 0.0);
    if (gradients)
    {
      std::fill(gradients, gradients + 3 * count * stride, 0.0);
    }
    if (inside)
    {
      std::fill(inside, inside + count, false);
    }
    return;
  }
  constexpr std::size_t L = Lanes;
  thread_local std::vector<double> scratch, phi, psi, dphi, dpsi;
  scratch.resize((gradients ? 5 * k + 7 * E + 3 * m : 4 * k + E + 3 * m) * L);
  phi.resize(k * L);
  psi.resize(m * L);
  dphi.resize(gradients ? 3 * k * L : 0);
  dpsi.resize(gradients ? 3 * m * L : 0);
  const double* V = this->Vertices.data(); // column-major
  const int* T = this->Triangles.data();
  const int* TE = this->TriangleEdges.data();
  const int* const t[3] = { T, T + m, T + 2 * m };
  const int* const te[3] = { TE, TE + m, TE + 2 * m };
  const int* Ed = this->Edges.data();
  Eigen::VectorXd phiOne, psiOne;
  Eigen::MatrixX3d dphiOne, dpsiOne;
  for (std::size_t begin = 0; begin < count; begin += L)
  {
    const std::size_t used = std::min(L, count - begin);
    double x[3 * L], winding[L];
    int special[L];
    LoadLanes<L>(points + 3 * begin, used, x);
    if (gradients)
    {
      GreenLanesAndGradients(V, V + k, V + 2 * k, k, t, te, m, Ed, Ed + E, this->EdgeLengths.data(),
        E, this->Faces.data(), x, this->Tolerance, scratch.data(), phi.data(), psi.data(),
        dphi.data(), dpsi.data(), winding, special);
    }
    else
    {
      GreenLanes(V, V + k, V + 2 * k, k, t, te, m, Ed, Ed + E, this->EdgeLengths.data(), E,
        this->Faces.data(), x, this->Tolerance, scratch.data(), phi.data(), psi.data(), winding,
        special);
    }
    for (std::size_t l = 0; l < used; ++l)
    {
      const std::size_t p = begin + l;
      double* out = coordinates + p * stride;
      double* grad = gradients ? gradients + 3 * p * stride : nullptr; // stride x 3, col-major
      const Eigen::Vector3d xp(points[3 * p], points[3 * p + 1], points[3 * p + 2]);
      bool in = true;
      if (special[l])
      {
        // One by one, by Algorithm 1 (its special cases).
        in = grad ? GreenCoordinatesAndGradients(
                      this->Vertices, this->Triangles, xp, phiOne, psiOne, dphiOne, dpsiOne)
                  : GreenCoordinates(this->Vertices, this->Triangles, xp, phiOne, psiOne);
        std::copy(phiOne.data(), phiOne.data() + k, out);
        std::copy(psiOne.data(), psiOne.data() + m, out + k);
        for (std::size_t c = 0; grad && c < 3; ++c)
        {
          std::copy(dphiOne.col(c).data(), dphiOne.col(c).data() + k, grad + c * stride);
          std::copy(dpsiOne.col(c).data(), dpsiOne.col(c).data() + m, grad + c * stride + k);
        }
      }
      else
      {
        for (std::size_t i = 0; i < k; ++i)
        {
          out[i] = phi[i * L + l];
        }
        for (std::size_t f = 0; f < m; ++f)
        {
          out[k + f] = psi[f * L + l];
        }
        for (std::size_t c = 0; grad && c < 3; ++c)
        {
          for (std::size_t i = 0; i < k; ++i)
          {
            grad[c * stride + i] = dphi[(3 * i + c) * L + l];
          }
          for (std::size_t f = 0; f < m; ++f)
          {
            grad[c * stride + k + f] = dpsi[(3 * f + c) * L + l];
          }
        }
        in = winding[l] >= 0.5;
        if (!in)
        {
          double distance2;
          const Eigen::Index nearest =
            NearestTriangle(this->Vertices, this->Triangles, xp, distance2);
          if (nearest >= 0) // not for a non-finite point, which has no nearest face
          {
            AddGreenExtension(
              this->Vertices, this->Triangles, nearest, xp, out, out + k, grad, stride);
          }
        }
      }
      if (inside)
      {
        inside[p] = in;
      }
    }
  }
}
} // namespace deform
