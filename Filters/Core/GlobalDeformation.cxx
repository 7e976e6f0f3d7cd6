#include "GlobalDeformation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace deform
{

namespace
{

constexpr double Pi = 3.14159265358979323846;
constexpr double DegToRad = Pi / 180.0;

// Minimum sine of the angle between BendDirection and Axis for Bend mode.
constexpr double ParallelTolerance = 1e-6;

bool AllFinite(const Eigen::Vector3d& v)
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// Unit vector along v (v finite and non-zero), robust to very small or large
// components (scales by the largest magnitude before normalising).
Eigen::Vector3d UnitVector(const Eigen::Vector3d& v)
{
  const double scale = v.cwiseAbs().maxCoeff();
  return (v / scale).normalized();
}

// Component of d orthogonal to unit vector a, normalised. Returns false if d is
// zero, non-finite, or within ParallelTolerance of being parallel to a.
bool OrthogonalUnit(const Eigen::Vector3d& a, const Eigen::Vector3d& d, Eigen::Vector3d& b)
{
  if (!AllFinite(d))
  {
    return false;
  }
  const double scale = d.cwiseAbs().maxCoeff();
  if (!(scale > 0.0))
  {
    return false;
  }
  const Eigen::Vector3d ds = d / scale; // norm in [1, sqrt(3)]
  const Eigen::Vector3d perp = ds - ds.dot(a) * a;
  const double n = perp.norm();
  if (!(n > ParallelTolerance * ds.norm()))
  {
    return false;
  }
  b = perp / n;
  return true;
}

// sin(h)/h, accurate for all h including 0.
inline double Sinc(double h)
{
  if (std::abs(h) < 1e-4)
  {
    return 1.0 - h * h * (1.0 / 6.0); // next term h^4/120 < 1e-18
  }
  return std::sin(h) / h;
}

} // namespace

std::string GlobalDeformation::Validate(const GlobalDeformationOptions& p)
{
  if (p.Mode != GlobalDeformationMode::Twist && p.Mode != GlobalDeformationMode::Bend &&
    p.Mode != GlobalDeformationMode::Taper)
  {
    return "Mode is not one of Twist (0), Bend (1) or Taper (2); choose one of these.";
  }
  if (!AllFinite(p.Origin))
  {
    return "Origin has a NaN or infinite component; give a finite point on the axis.";
  }
  if (!AllFinite(p.Axis))
  {
    return "Axis has a NaN or infinite component; give a finite, non-zero direction.";
  }
  if (!AllFinite(p.BendDirection))
  {
    return "BendDirection has a NaN or infinite component; give a finite direction.";
  }
  if (!std::isfinite(p.Rate))
  {
    return "Rate is NaN or infinite; give a finite rate.";
  }
  if (std::isnan(p.RangeMin) || std::isnan(p.RangeMax))
  {
    return "RangeMin or RangeMax is NaN; give numbers (infinite values mean an unbounded range).";
  }
  if (p.RangeMin == std::numeric_limits<double>::infinity() ||
    p.RangeMax == -std::numeric_limits<double>::infinity())
  {
    return "RangeMin is +infinity or RangeMax is -infinity, so the range is empty; use finite "
           "bounds or -infinity/+infinity respectively.";
  }
  if (p.RangeMin > p.RangeMax)
  {
    return "RangeMin is greater than RangeMax; swap them or set RangeMin <= RangeMax.";
  }
  if (!(p.Axis.cwiseAbs().maxCoeff() > 0.0))
  {
    return "Axis has zero length; give a non-zero axis direction.";
  }
  if (p.Mode == GlobalDeformationMode::Bend)
  {
    Eigen::Vector3d b;
    if (!OrthogonalUnit(UnitVector(p.Axis), p.BendDirection, b))
    {
      return "BendDirection is zero or parallel to Axis, so the bending plane is undefined; "
             "give a direction that is not parallel to Axis.";
    }
  }
  return std::string();
}

GlobalDeformation::GlobalDeformation(const GlobalDeformationOptions& p)
  : Parameters(p)
{
  assert(Validate(p).empty() && "GlobalDeformation: invalid parameters, call Validate() first");

  this->O = p.Origin;
  this->A = UnitVector(p.Axis);
  if (!OrthogonalUnit(this->A, p.BendDirection, this->B))
  {
    // Twist/Taper: any unit vector orthogonal to A; use the coordinate axis
    // least aligned with A.
    Eigen::Index i = 0;
    this->A.cwiseAbs().minCoeff(&i);
    OrthogonalUnit(this->A, Eigen::Vector3d::Unit(i), this->B);
  }
  this->C = this->A.cross(this->B);

  this->Identity = (p.Rate == 0.0);
  this->K = (p.Mode == GlobalDeformationMode::Taper) ? p.Rate : p.Rate * DegToRad;
  this->HalfK = 0.5 * this->K;
  this->TMin = p.RangeMin;
  this->TMax = p.RangeMax;
}

const GlobalDeformationOptions& GlobalDeformation::GetParameters() const
{
  return this->Parameters;
}

template <int ModeId, bool WithJacobian>
void GlobalDeformation::Kernel(
  std::size_t n, const double* in, double* out, double* jacobians) const
{
  constexpr int TwistId = static_cast<int>(GlobalDeformationMode::Twist);
  constexpr int BendId = static_cast<int>(GlobalDeformationMode::Bend);
  constexpr int TaperId = static_cast<int>(GlobalDeformationMode::Taper);
  static_assert(ModeId == TwistId || ModeId == BendId || ModeId == TaperId, "bad mode");

  const double o0 = this->O[0], o1 = this->O[1], o2 = this->O[2];
  const double a0 = this->A[0], a1 = this->A[1], a2 = this->A[2];
  const double b0 = this->B[0], b1 = this->B[1], b2 = this->B[2];
  const double c0 = this->C[0], c1 = this->C[1], c2 = this->C[2];
  const double k = this->K;
  const double hk = this->HalfK;
  const double tmin = this->TMin;
  const double tmax = this->TMax;

  for (std::size_t i = 0; i < n; ++i)
  {
    // Read everything first so that in == out works.
    const double x0 = in[3 * i + 0];
    const double x1 = in[3 * i + 1];
    const double x2 = in[3 * i + 2];
    const double d0 = x0 - o0, d1 = x1 - o1, d2 = x2 - o2;
    const double t = a0 * d0 + a1 * d1 + a2 * d2;
    const double u = b0 * d0 + b1 * d1 + b2 * d2;
    const double v = c0 * d0 + c1 * d1 + c2 * d2;
    const double tc = std::min(std::max(t, tmin), tmax);

    // Local displacement (dT, dU, dV) and local Jacobian L (rows: T,U,V; cols: t,u,v).
    double dT = 0.0, dU = 0.0, dV = 0.0;
    double L00 = 1.0, L01 = 0.0, L02 = 0.0;
    double L10 = 0.0, L11 = 1.0, L12 = 0.0;
    double L20 = 0.0, L21 = 0.0, L22 = 1.0;

    if constexpr (ModeId == TwistId || ModeId == BendId)
    {
      // Half-angle forms: theta = 2h, S = 2 sh ch, C - 1 = -2 sh^2.
      const double h = hk * tc;
      const double sh = std::sin(h);
      const double ch = std::cos(h);
      const double S = 2.0 * sh * ch;
      const double Cm1 = -2.0 * sh * sh;
      const double Cs = 1.0 + Cm1;
      if constexpr (ModeId == TwistId)
      {
        dU = Cm1 * u - S * v;
        dV = S * u + Cm1 * v;
        if constexpr (WithJacobian)
        {
          const double kk = (t >= tmin && t <= tmax) ? k : 0.0;
          L10 = -(S * u + Cs * v) * kk;
          L11 = Cs;
          L12 = -S;
          L20 = (Cs * u - S * v) * kk;
          L21 = S;
          L22 = Cs;
        }
      }
      else
      {
        const double sinch = Sinc(h);
        const double sincTheta = ch * sinch; // sin(theta)/theta
        const double versTheta = sh * sinch; // (1 - cos(theta))/theta
        const double dt = t - tc;            // distance beyond the range (0 inside)
        dT = tc * (sincTheta - 1.0) - S * u + Cm1 * dt;
        dU = Cm1 * u + tc * versTheta + S * dt;
        if constexpr (WithJacobian)
        {
          const double kk = (t >= tmin && t <= tmax) ? k : 0.0;
          const double f = 1.0 - kk * u;
          L00 = Cs * f;
          L01 = -S;
          L10 = S * f;
          L11 = Cs;
        }
      }
    }
    else // Taper
    {
      const double sm1 = k * tc; // s - 1
      dU = sm1 * u;
      dV = sm1 * v;
      if constexpr (WithJacobian)
      {
        const double kk = (t >= tmin && t <= tmax) ? k : 0.0;
        L10 = kk * u;
        L11 = 1.0 + sm1;
        L20 = kk * v;
        L22 = 1.0 + sm1;
      }
    }

    out[3 * i + 0] = x0 + dT * a0 + dU * b0 + dV * c0;
    out[3 * i + 1] = x1 + dT * a1 + dU * b1 + dV * c1;
    out[3 * i + 2] = x2 + dT * a2 + dU * b2 + dV * c2;

    if constexpr (WithJacobian)
    {
      // J = F L F^T with F = [a b c] (columns). R_i = sum_j L(i,j) e_j.
      const double r00 = L00 * a0 + L01 * b0 + L02 * c0;
      const double r01 = L00 * a1 + L01 * b1 + L02 * c1;
      const double r02 = L00 * a2 + L01 * b2 + L02 * c2;
      const double r10 = L10 * a0 + L11 * b0 + L12 * c0;
      const double r11 = L10 * a1 + L11 * b1 + L12 * c1;
      const double r12 = L10 * a2 + L11 * b2 + L12 * c2;
      const double r20 = L20 * a0 + L21 * b0 + L22 * c0;
      const double r21 = L20 * a1 + L21 * b1 + L22 * c1;
      const double r22 = L20 * a2 + L21 * b2 + L22 * c2;
      double* J = jacobians + 9 * i;
      J[0] = a0 * r00 + b0 * r10 + c0 * r20;
      J[1] = a0 * r01 + b0 * r11 + c0 * r21;
      J[2] = a0 * r02 + b0 * r12 + c0 * r22;
      J[3] = a1 * r00 + b1 * r10 + c1 * r20;
      J[4] = a1 * r01 + b1 * r11 + c1 * r21;
      J[5] = a1 * r02 + b1 * r12 + c1 * r22;
      J[6] = a2 * r00 + b2 * r10 + c2 * r20;
      J[7] = a2 * r01 + b2 * r11 + c2 * r21;
      J[8] = a2 * r02 + b2 * r12 + c2 * r22;
    }
  }
}

void GlobalDeformation::MapPoints(
  std::size_t n, const double* in, double* out, double* jacobians) const
{
  if (n == 0)
  {
    return;
  }
  if (this->Identity)
  {
    if (out != in)
    {
      std::memmove(out, in, 3 * n * sizeof(double));
    }
    if (jacobians)
    {
      for (std::size_t i = 0; i < n; ++i)
      {
        double* J = jacobians + 9 * i;
        J[0] = 1.0;
        J[1] = 0.0;
        J[2] = 0.0;
        J[3] = 0.0;
        J[4] = 1.0;
        J[5] = 0.0;
        J[6] = 0.0;
        J[7] = 0.0;
        J[8] = 1.0;
      }
    }
    return;
  }

  constexpr int TwistId = static_cast<int>(GlobalDeformationMode::Twist);
  constexpr int BendId = static_cast<int>(GlobalDeformationMode::Bend);
  constexpr int TaperId = static_cast<int>(GlobalDeformationMode::Taper);
  switch (this->Parameters.Mode)
  {
    case GlobalDeformationMode::Twist:
      if (jacobians)
      {
        this->Kernel<TwistId, true>(n, in, out, jacobians);
      }
      else
      {
        this->Kernel<TwistId, false>(n, in, out, nullptr);
      }
      break;
    case GlobalDeformationMode::Bend:
      if (jacobians)
      {
        this->Kernel<BendId, true>(n, in, out, jacobians);
      }
      else
      {
        this->Kernel<BendId, false>(n, in, out, nullptr);
      }
      break;
    case GlobalDeformationMode::Taper:
      if (jacobians)
      {
        this->Kernel<TaperId, true>(n, in, out, jacobians);
      }
      else
      {
        this->Kernel<TaperId, false>(n, in, out, nullptr);
      }
      break;
  }
}

Eigen::Vector3d GlobalDeformation::Map(const Eigen::Vector3d& x, Eigen::Matrix3d* J) const
{
  const double in[3] = { x[0], x[1], x[2] };
  double out[3];
  if (J)
  {
    double jac[9];
    this->MapPoints(1, in, out, jac);
    *J = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jac);
  }
  else
  {
    this->MapPoints(1, in, out, nullptr);
  }
  return Eigen::Vector3d(out[0], out[1], out[2]);
}

} // namespace deform
