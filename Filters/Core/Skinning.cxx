#include "Skinning.h"

#include "DeformSIMD.h"

#include <Eigen/Dense>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace deform
{
AffineMap AffineMap::FromRowMajor4x4(const double* m)
{
  AffineMap map;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      map.A(r, c) = m[4 * r + c];
    }
    map.t(r) = m[4 * r + 3];
  }
  return map;
}

//------------------------------------------------------------------------------
void SparseSkinningWeights::Clear(int handles)
{
  this->NumberOfHandles = handles;
  this->Start.assign(1, 0);
  this->Index.clear();
  this->Value.clear();
  this->MaximumInfluences = 0;
}

void SparseSkinningWeights::AppendDenseRow(const double* w, double threshold)
{
  int count = 0;
  for (int j = 0; j < this->NumberOfHandles; ++j)
  {
    if (std::abs(w[j]) > threshold)
    {
      this->Index.push_back(j);
      this->Value.push_back(w[j]);
      ++count;
    }
  }
  this->Start.push_back(static_cast<std::int64_t>(this->Index.size()));
  this->MaximumInfluences = std::max(this->MaximumInfluences, count);
}

//------------------------------------------------------------------------------
Eigen::Vector4d QuaternionFromRotation(const Eigen::Matrix3d& R)
{
  const Eigen::Quaterniond q(R);
  Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
  v.normalize();
  return v(0) < 0 ? Eigen::Vector4d(-v) : v;
}

Eigen::Matrix3d RotationFromQuaternion(const Eigen::Vector4d& q)
{
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), //
    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),    //
    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

Eigen::Matrix3d AxisAngleRotation(const Eigen::Vector3d& axis, double angle)
{
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& from, const Eigen::Vector3d& to)
{
  const Eigen::Vector3d f = from.normalized();
  const Eigen::Vector3d g = to.normalized();
  const double c = f.dot(g);
  if (c < -1 + 1e-12)
  {
    // Opposite: half a turn about any axis perpendicular to f.
    Eigen::Vector3d p = f.cross(Eigen::Vector3d::UnitX());
    if (p.norm() < 1e-6)
    {
      p = f.cross(Eigen::Vector3d::UnitY());
    }
    return AxisAngleRotation(p.normalized(), M_PI);
  }
  return Eigen::Quaterniond::FromTwoVectors(f, g).toRotationMatrix();
}

void PolarDecomposition(const Eigen::Matrix3d& A, Eigen::Matrix3d& R, Eigen::Matrix3d& S)
{
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  R = svd.matrixU() * D * svd.matrixV().transpose();
  S = R.transpose() * A;
}

//------------------------------------------------------------------------------
std::string SkinningTransforms::Set(const std::vector<AffineMap>& maps)
{
  const std::size_t m = maps.size();
  this->Linear.resize(12 * m);
  this->Dual.resize(8 * m);
  this->Stretch.resize(9 * m);
  this->AllRigid = true;
  std::ostringstream warning;
  for (std::size_t j = 0; j < m; ++j)
  {
    const AffineMap& map = maps[j];
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        this->Linear[12 * j + 4 * r + c] = map.A(r, c);
      }
      this->Linear[12 * j + 4 * r + 3] = map.t(r);
    }
    Eigen::Matrix3d R, S;
    PolarDecomposition(map.A, R, S);
    if (!(map.A.determinant() > 1e-12) && warning.tellp() == 0)
    {
      warning << "handle " << j << "'s transform "
              << (map.A.determinant() < 0 ? "reflects" : "is singular") << " (det "
              << map.A.determinant()
              << "); dual-quaternion skinning blends its nearest rotation and keeps the rest in a "
                 "linearly blended stretch.";
    }
    if ((S - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-12)
    {
      this->AllRigid = false;
    }
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        this->Stretch[9 * j + 3 * r + c] = S(r, c);
      }
    }
    const Eigen::Vector4d q0 = QuaternionFromRotation(R);
    // qe = 1/2 (0, t) q0
    const double tw = 0, tx = map.t(0), ty = map.t(1), tz = map.t(2);
    const double w = q0(0), x = q0(1), y = q0(2), z = q0(3);
    double* d = this->Dual.data() + 8 * j;
    d[0] = w;
    d[1] = x;
    d[2] = y;
    d[3] = z;
    d[4] = 0.5 * (tw * w - tx * x - ty * y - tz * z);
    d[5] = 0.5 * (tw * x + tx * w + ty * z - tz * y);
    d[6] = 0.5 * (tw * y - tx * z + ty * w + tz * x);
    d[7] = 0.5 * (tw * z + tx * y - ty * x + tz * w);
  }
  return warning.str();
}

//------------------------------------------------------------------------------
namespace
{
// LBS: M = sum_j w_j [A_j | t_j]; x' = M x. 12 multiply-adds per influence.
inline void LinearBlend(const double* __restrict T, int count, const std::int32_t* __restrict index,
  const double* __restrict weight, const double* x, double* out, double* J)
{
  // No influence: the identity (the point stays where it is).
  double M[12] = { count ? 0.0 : 1.0, 0, 0, 0, 0, count ? 0.0 : 1.0, 0, 0, 0, 0, count ? 0.0 : 1.0,
    0 };
  for (int k = 0; k < count; ++k)
  {
    const double w = weight[k];
    const double* t = T + 12 * index[k];
    for (int c = 0; c < 12; ++c)
    {
      M[c] += w * t[c];
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    out[r] = M[4 * r] * x[0] + M[4 * r + 1] * x[1] + M[4 * r + 2] * x[2] + M[4 * r + 3];
  }
  if (J)
  {
    for (int r = 0; r < 3; ++r)
    {
      J[3 * r] = M[4 * r];
      J[3 * r + 1] = M[4 * r + 1];
      J[3 * r + 2] = M[4 * r + 2];
    }
  }
}

// DQS (Kavan et al. 2007, DLB with the antipodality fix), after the linear blend of the
// stretches S_j when some handle is not rigid.
inline void DualQuaternionBlend(const double* __restrict D, const double* __restrict St, bool rigid,
  int count, const std::int32_t* __restrict index, const double* __restrict weight, const double* x,
  double* out, double* J)
{
  if (count == 0)
  {
    out[0] = x[0];
    out[1] = x[1];
    out[2] = x[2];
    if (J)
    {
      J[0] = J[4] = J[8] = 1;
      J[1] = J[2] = J[3] = J[5] = J[6] = J[7] = 0;
    }
    return;
  }
  // The pivot: the largest weight.
  int pivot = 0;
  for (int k = 1; k < count; ++k)
  {
    if (weight[k] > weight[pivot])
    {
      pivot = k;
    }
  }
  const double* p = D + 8 * index[pivot];
  double b[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
  double S[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  for (int k = 0; k < count; ++k)
  {
    const double* q = D + 8 * index[k];
    const double dot = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
    const double w = dot < 0 ? -weight[k] : weight[k];
    for (int c = 0; c < 8; ++c)
    {
      b[c] += w * q[c];
    }
    if (!rigid)
    {
      const double* s = St + 9 * index[k];
      for (int c = 0; c < 9; ++c)
      {
        S[c] += weight[k] * s[c];
      }
    }
  }
  const double n2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
  if (!(n2 > 0))
  {
    // The blend cancelled out (weights summing to zero): keep the point.
    out[0] = x[0];
    out[1] = x[1];
    out[2] = x[2];
    if (J)
    {
      J[0] = J[4] = J[8] = 1;
      J[1] = J[2] = J[3] = J[5] = J[6] = J[7] = 0;
    }
    return;
  }
  const double inv = 1.0 / std::sqrt(n2);
  const double w0 = b[0] * inv, x0 = b[1] * inv, y0 = b[2] * inv, z0 = b[3] * inv;
  const double we = b[4] * inv, xe = b[5] * inv, ye = b[6] * inv, ze = b[7] * inv;
  // t = 2 (be b0*).vec = 2 (w0 ve - we v0 + v0 x ve)
  const double t0 = 2 * (w0 * xe - we * x0 + y0 * ze - z0 * ye);
  const double t1 = 2 * (w0 * ye - we * y0 + z0 * xe - x0 * ze);
  const double t2 = 2 * (w0 * ze - we * z0 + x0 * ye - y0 * xe);
  const double R[9] = { 1 - 2 * (y0 * y0 + z0 * z0), 2 * (x0 * y0 - w0 * z0),
    2 * (x0 * z0 + w0 * y0), 2 * (x0 * y0 + w0 * z0), 1 - 2 * (x0 * x0 + z0 * z0),
    2 * (y0 * z0 - w0 * x0), 2 * (x0 * z0 - w0 * y0), 2 * (y0 * z0 + w0 * x0),
    1 - 2 * (x0 * x0 + y0 * y0) };
  double y[3] = { x[0], x[1], x[2] };
  if (!rigid)
  {
    for (int r = 0; r < 3; ++r)
    {
      y[r] = S[3 * r] * x[0] + S[3 * r + 1] * x[1] + S[3 * r + 2] * x[2];
    }
  }
  out[0] = R[0] * y[0] + R[1] * y[1] + R[2] * y[2] + t0;
  out[1] = R[3] * y[0] + R[4] * y[1] + R[5] * y[2] + t1;
  out[2] = R[6] * y[0] + R[7] * y[1] + R[8] * y[2] + t2;
  if (J)
  {
    if (rigid)
    {
      std::copy(R, R + 9, J);
    }
    else
    {
      for (int r = 0; r < 3; ++r)
      {
        for (int c = 0; c < 3; ++c)
        {
          J[3 * r + c] = R[3 * r] * S[c] + R[3 * r + 1] * S[3 + c] + R[3 * r + 2] * S[6 + c];
        }
      }
    }
  }
}

inline void SkinOne(const SkinningTransforms& T, SkinningMethod method, double alpha,
  const double* x, int count, const std::int32_t* index, const double* weight, double* out,
  double* J)
{
  switch (method)
  {
    case SkinningMethod::Linear:
      LinearBlend(T.Linear.data(), count, index, weight, x, out, J);
      return;
    case SkinningMethod::DualQuaternion:
      DualQuaternionBlend(
        T.Dual.data(), T.Stretch.data(), T.AllRigid, count, index, weight, x, out, J);
      return;
    case SkinningMethod::Blended:
    default:
    {
      alpha = alpha < 0 ? 0 : (alpha > 1 ? 1 : alpha);
      double lbs[3], dqs[3], Jl[9], Jd[9];
      LinearBlend(T.Linear.data(), count, index, weight, x, lbs, J ? Jl : nullptr);
      DualQuaternionBlend(T.Dual.data(), T.Stretch.data(), T.AllRigid, count, index, weight, x, dqs,
        J ? Jd : nullptr);
      for (int r = 0; r < 3; ++r)
      {
        out[r] = (1 - alpha) * lbs[r] + alpha * dqs[r];
      }
      if (J)
      {
        for (int c = 0; c < 9; ++c)
        {
          J[c] = (1 - alpha) * Jl[c] + alpha * Jd[c];
        }
      }
    }
  }
}
} // namespace

void SkinPoint(const SkinningTransforms& transforms, SkinningMethod method, double alpha,
  const double* x, int count, const std::int32_t* index, const double* weight, double* out,
  double* jacobian)
{
  SkinOne(transforms, method, alpha, x, count, index, weight, out, jacobian);
}

// The point loop is compiled twice on x86-64, for AVX2 + FMA and for the baseline, and the
// loader picks one at run time (GCC function multi-versioning): the blends are
// multiply-adds over 8 or 12 doubles per influence.
#if DEFORM_X86_SIMD && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define DEFORM_SKINNING_CLONES __attribute__((target_clones("arch=haswell", "default")))
#else
#define DEFORM_SKINNING_CLONES
#endif
DEFORM_SKINNING_CLONES
void SkinPoints(const SkinningTransforms& transforms, const SparseSkinningWeights& weights,
  SkinningMethod method, const double* alpha, double defaultAlpha, std::int64_t first,
  std::int64_t n, const double* in, double* out, double* jacobians)
{
  const std::int64_t* start = weights.Start.data();
  const std::int32_t* index = weights.Index.data();
  const double* value = weights.Value.data();
  // One branch per block, not per point, for the two plain methods.
  if (method == SkinningMethod::Linear)
  {
    const double* T = transforms.Linear.data();
    for (std::int64_t i = 0; i < n; ++i)
    {
      const std::int64_t s = start[first + i];
      LinearBlend(T, static_cast<int>(start[first + i + 1] - s), index + s, value + s, in + 3 * i,
        out + 3 * i, jacobians ? jacobians + 9 * i : nullptr);
    }
    return;
  }
  if (method == SkinningMethod::DualQuaternion)
  {
    const double* D = transforms.Dual.data();
    const double* S = transforms.Stretch.data();
    const bool rigid = transforms.AllRigid;
    for (std::int64_t i = 0; i < n; ++i)
    {
      const std::int64_t s = start[first + i];
      DualQuaternionBlend(D, S, rigid, static_cast<int>(start[first + i + 1] - s), index + s,
        value + s, in + 3 * i, out + 3 * i, jacobians ? jacobians + 9 * i : nullptr);
    }
    return;
  }
  for (std::int64_t i = 0; i < n; ++i)
  {
    const std::int64_t s = start[first + i];
    SkinOne(transforms, method, alpha ? alpha[first + i] : defaultAlpha, in + 3 * i,
      static_cast<int>(start[first + i + 1] - s), index + s, value + s, out + 3 * i,
      jacobians ? jacobians + 9 * i : nullptr);
  }
}

//------------------------------------------------------------------------------
AffineMap BoneMotion(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& pa,
  const Eigen::Vector3d& pb, double roll)
{
  const Eigen::Vector3d axis = (pb - pa).normalized();
  Eigen::Matrix3d R = MinimalRotation(b - a, pb - pa);
  if (roll != 0)
  {
    R = AxisAngleRotation(axis, roll) * R;
  }
  AffineMap map;
  map.A = R;
  map.t = pa - R * a;
  return map;
}

AffineMap FitRigid(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& posed)
{
  AffineMap map;
  if (rest.rows() == 0)
  {
    return map;
  }
  const Eigen::RowVector3d c = rest.colwise().mean();
  const Eigen::RowVector3d pc = posed.colwise().mean();
  const Eigen::Matrix3d H = (rest.rowwise() - c).transpose() * (posed.rowwise() - pc);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  map.A = svd.matrixV() * D * svd.matrixU().transpose();
  map.t = pc.transpose() - map.A * c.transpose();
  return map;
}

bool FitAffine(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& posed, AffineMap& map)
{
  if (rest.rows() < 4)
  {
    return false;
  }
  const Eigen::RowVector3d c = rest.colwise().mean();
  const Eigen::RowVector3d pc = posed.colwise().mean();
  const Eigen::MatrixX3d X = rest.rowwise() - c;
  const Eigen::MatrixX3d Y = posed.rowwise() - pc;
  Eigen::JacobiSVD<Eigen::MatrixX3d> svd(X, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector3d sigma = svd.singularValues();
  if (!(sigma(2) > 1e-9 * sigma(0)))
  {
    return false;
  }
  // X A^T = Y in the least-squares sense.
  const Eigen::Matrix3d At = svd.solve(Y);
  map.A = At.transpose();
  map.t = pc.transpose() - map.A * c.transpose();
  return true;
}

AffineMap FitOneRing(const Eigen::Vector3d& v, const Eigen::Vector3d& pv,
  const Eigen::MatrixX3d& ring, const Eigen::MatrixX3d& pring, const Eigen::Vector3d& normal,
  const Eigen::Vector3d& pnormal, bool affine)
{
  const Eigen::Index k = ring.rows();
  const bool haveNormal = normal.norm() > 0 && pnormal.norm() > 0;
  // The edges, and optionally the normal pair (scaled to the mean edge length).
  auto rows = [&](bool withNormal, Eigen::MatrixX3d& E, Eigen::MatrixX3d& F)
  {
    E.resize(k + (withNormal ? 1 : 0), 3);
    F.resize(E.rows(), 3);
    double mean = 0, pmean = 0;
    for (Eigen::Index i = 0; i < k; ++i)
    {
      E.row(i) = ring.row(i) - v.transpose();
      F.row(i) = pring.row(i) - pv.transpose();
      mean += E.row(i).norm() / std::max<Eigen::Index>(k, 1);
      pmean += F.row(i).norm() / std::max<Eigen::Index>(k, 1);
    }
    if (withNormal)
    {
      E.row(k) = normal.normalized().transpose() * (mean > 0 ? mean : 1.0);
      F.row(k) = pnormal.normalized().transpose() * (pmean > 0 ? pmean : 1.0);
    }
  };
  auto fullRank = [](const Eigen::MatrixX3d& E)
  {
    if (E.rows() < 3)
    {
      return false;
    }
    Eigen::JacobiSVD<Eigen::MatrixX3d> svd(E);
    const Eigen::Vector3d sigma = svd.singularValues();
    return sigma(2) > 1e-9 * sigma(0);
  };
  AffineMap map;
  Eigen::MatrixX3d E, F;
  bool done = false;
  if (affine)
  {
    // The edges alone determine an affine map where they span 3D (the normal would
    // constrain it wrongly: normals do not transform by A). On a flat one-ring the normal
    // pair fixes the out-of-plane column.
    rows(false, E, F);
    if (!fullRank(E) && haveNormal)
    {
      rows(true, E, F);
    }
    if (fullRank(E))
    {
      Eigen::JacobiSVD<Eigen::MatrixX3d> svd(E, Eigen::ComputeThinU | Eigen::ComputeThinV);
      map.A = svd.solve(F).transpose();
      done = true;
    }
  }
  if (!done)
  {
    rows(haveNormal, E, F);
    const Eigen::Matrix3d H = E.transpose() * F;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    map.A = svd.matrixV() * D * svd.matrixU().transpose();
  }
  map.t = pv - map.A * v;
  return map;
}
} // namespace deform
