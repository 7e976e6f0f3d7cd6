#include "WireDeformation.h"

#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace deform
{
namespace
{
using Quaternion = Eigen::Quaterniond;

Eigen::Vector4d FromQuaternion(const Quaternion& q)
{
  return Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
}

// The smallest rotation taking unit a to unit b (any half turn when they are opposite).
Quaternion MinimalRotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d axis = a.cross(b);
  const double s = axis.norm();
  const double c = a.dot(b);
  if (s < 1e-12)
  {
    if (c > 0.0)
    {
      return Quaternion::Identity();
    }
    // Opposite: turn half way about any axis perpendicular to a.
    Eigen::Vector3d perpendicular = a.unitOrthogonal();
    return Quaternion(Eigen::AngleAxisd(M_PI, perpendicular));
  }
  return Quaternion(Eigen::AngleAxisd(std::atan2(s, c), axis / s));
}

using Dual = Eigen::AutoDiffScalar<Eigen::Vector3d>; // a value and its gradient along p

inline double Value(double x)
{
  return x;
}
inline double Value(const Dual& x)
{
  return x.value();
}
inline Eigen::Vector3d Values(const Eigen::Matrix<Dual, 3, 1>& v)
{
  return Eigen::Vector3d(v[0].value(), v[1].value(), v[2].value());
}

// atan2(y, x) with its derivative (Eigen's AutoDiff atan2 returns a dynamic-size gradient).
inline double Atan2(double y, double x)
{
  return std::atan2(y, x);
}
inline Dual Atan2(const Dual& y, const Dual& x)
{
  const double r2 = x.value() * x.value() + y.value() * y.value();
  return Dual(std::atan2(y.value(), x.value()),
    Eigen::Vector3d((x.value() * y.derivatives() - y.value() * x.derivatives()) / r2));
}

// Row i of an n x 3 matrix, as a column of T.
template <typename T>
Eigen::Matrix<T, 3, 1> Row(const Eigen::MatrixX3d& m, Eigen::Index i)
{
  return Eigen::Matrix<T, 3, 1>(T(m(i, 0)), T(m(i, 1)), T(m(i, 2)));
}

// Quaternions below are (x, y, z, w) columns, so that they can carry derivatives.
// q raised to the power `fraction`: the same axis, the angle scaled.
template <typename T>
Eigen::Matrix<T, 4, 1> Fraction(const Eigen::Matrix<T, 4, 1>& q, const T& fraction)
{
  using std::cos;
  using std::sin;
  using std::sqrt;
  Eigen::Matrix<T, 4, 1> r = q;
  if (Value(r[3]) < 0.0)
  {
    r = -r; // the shorter way round
  }
  const Eigen::Matrix<T, 3, 1> axis = r.template head<3>();
  const T s = sqrt(axis.dot(axis));
  if (Value(s) < 1e-15)
  {
    return Eigen::Matrix<T, 4, 1>(T(0.0), T(0.0), T(0.0), T(1.0));
  }
  const T half = Atan2(s, r[3]) * fraction;
  const Eigen::Matrix<T, 3, 1> v = axis / s * T(sin(half));
  return Eigen::Matrix<T, 4, 1>(v[0], v[1], v[2], T(cos(half)));
}

// v turned by the unit quaternion q (Eigen's formula: v + 2 w (u x v) + u x (2 u x v)).
template <typename T>
Eigen::Matrix<T, 3, 1> RotateByQuaternion(
  const Eigen::Matrix<T, 4, 1>& q, const Eigen::Matrix<T, 3, 1>& v)
{
  const Eigen::Matrix<T, 3, 1> u = q.template head<3>();
  const Eigen::Matrix<T, 3, 1> uu = T(2.0) * u.cross(v);
  return v + q[3] * uu + u.cross(uu);
}

// The half turn about a unit vector perpendicular to unit a, Eigen's a.unitOrthogonal()
// (MinimalRotation's choice for opposite vectors), written in T so that the axis's
// dependence on a is differentiated too.
template <typename T>
Eigen::Matrix<T, 4, 1> HalfTurnAbout(const Eigen::Matrix<T, 3, 1>& a)
{
  using std::sqrt;
  const double precision = Eigen::NumTraits<double>::dummy_precision();
  const double x = std::abs(Value(a[0])), y = std::abs(Value(a[1])), z = std::abs(Value(a[2]));
  Eigen::Matrix<T, 3, 1> k;
  if (!(x <= z * precision) || !(y <= z * precision))
  {
    const T n = sqrt(a[0] * a[0] + a[1] * a[1]);
    k << -a[1] / n, a[0] / n, T(0.0);
  }
  else
  {
    const T n = sqrt(a[1] * a[1] + a[2] * a[2]);
    k << T(0.0), -a[2] / n, a[1] / n;
  }
  // Eigen's Quaternion(AngleAxis(pi, k)): (k sin(pi / 2), cos(pi / 2)).
  const double w = std::cos(0.5 * M_PI);
  return Eigen::Matrix<T, 4, 1>(k[0], k[1], k[2], T(w));
}

// Spherical interpolation from unit a to unit b at t (Eigen's Quaternion::slerp).
template <typename T>
Eigen::Matrix<T, 4, 1> Slerp(const Eigen::Vector4d& a, const Eigen::Vector4d& b, const T& t)
{
  using std::sin;
  const double one = 1.0 - Eigen::NumTraits<double>::epsilon();
  const double d = a.dot(b);
  const double absD = std::abs(d);
  T scale0, scale1;
  if (absD >= one)
  {
    scale0 = T(1.0) - t;
    scale1 = t;
  }
  else
  {
    const double theta = std::acos(absD);
    const double sinTheta = std::sin(theta);
    scale0 = T(sin((T(1.0) - t) * theta)) / sinTheta;
    scale1 = T(sin(t * theta)) / sinTheta;
  }
  if (d < 0.0)
  {
    scale1 = -scale1;
  }
  return scale0 * a.cast<T>() + scale1 * b.cast<T>();
}

// v turned by `angle` about the unit axis k (Rodrigues' formula).
template <typename T>
Eigen::Matrix<T, 3, 1> Rotate(
  const Eigen::Matrix<T, 3, 1>& v, const Eigen::Matrix<T, 3, 1>& k, const T& angle)
{
  using std::cos;
  using std::sin;
  const T co = cos(angle), si = sin(angle);
  return co * v + si * k.cross(v) + (T(1.0) - co) * k.dot(v) * k;
}

template <typename T>
Eigen::Matrix<T, 3, 1> Lerp(
  const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b, const T& t)
{
  return (T(1.0) - t) * a + t * b;
}

// f(x) of WireFalloffValue for 0 <= x, with its derivative when T carries one.
template <typename T>
T FalloffAt(WireFalloff falloff, const T& x)
{
  if (!(Value(x) < 1.0))
  {
    return T(0.0);
  }
  switch (falloff)
  {
    case WireFalloff::Smooth:
      return T(1.0) - x * x * (T(3.0) - 2.0 * x);
    case WireFalloff::Wendland:
    {
      const T a = T(1.0) - x;
      return a * a * a * a * (T(4.0) * x + 1.0);
    }
    case WireFalloff::Quartic:
    default:
    {
      const T a = T(1.0) - x * x;
      return a * a;
    }
  }
}

// Unit tangents at the two ends of each segment of each wire: the mean of the two adjacent
// segments' directions at inner vertices (and at the seam of a closed wire). A zero-length
// segment (only possible on W) takes the direction of `fallback` (R's tangents), if given.
void ComputeTangents(const WireReference& wires, const Eigen::MatrixX3d& points,
  const Eigen::MatrixX3d* fallbackStart, const Eigen::MatrixX3d* fallbackEnd,
  Eigen::MatrixX3d& start, Eigen::MatrixX3d& end)
{
  const Eigen::Index ns = wires.NumberOfSegments();
  start.resize(ns, 3);
  end.resize(ns, 3);
  std::vector<Eigen::Vector3d> direction(ns);
  for (Eigen::Index s = 0; s < ns; ++s)
  {
    Eigen::Vector3d d =
      points.row(wires.SegmentPoints[2 * s + 1]) - points.row(wires.SegmentPoints[2 * s]);
    const double length = d.norm();
    if (length > 0.0)
    {
      direction[s] = d / length;
    }
    else if (fallbackStart)
    {
      direction[s] = (fallbackStart->row(s) + fallbackEnd->row(s)).transpose().normalized();
    }
    else
    {
      direction[s] = Eigen::Vector3d::UnitX();
    }
  }
  // The mean of two directions; at a cusp (the curve turns back) each segment keeps its own.
  auto mean = [](const Eigen::Vector3d& own, const Eigen::Vector3d& other)
  {
    const Eigen::Vector3d m = own + other;
    const double n = m.norm();
    return n > 0.1 ? Eigen::Vector3d(m / n) : own;
  };
  for (std::size_t w = 0; w < wires.WireSegments.size(); ++w)
  {
    const auto& segments = wires.WireSegments[w];
    const std::size_t k = segments.size();
    for (std::size_t j = 0; j < k; ++j)
    {
      const std::int32_t s = segments[j];
      Eigen::Vector3d a = direction[s], b = direction[s];
      if (j > 0)
      {
        a = mean(direction[s], direction[segments[j - 1]]);
      }
      else if (wires.WireClosed[w] && k > 1)
      {
        a = mean(direction[s], direction[segments[k - 1]]);
      }
      if (j + 1 < k)
      {
        b = mean(direction[s], direction[segments[j + 1]]);
      }
      else if (wires.WireClosed[w] && k > 1)
      {
        b = mean(direction[s], direction[segments[0]]);
      }
      start.row(s) = a.transpose();
      end.row(s) = b.transpose();
    }
  }
}

// Whether there are wires and one positive, finite dropoff radius per wire: "" or what is wrong.
std::string CheckWires(
  const std::vector<std::vector<Eigen::Index>>& polylines, const std::vector<double>& radii)
{
  if (polylines.empty())
  {
    return "there are no wires: the reference curves need at least one polyline.";
  }
  if (radii.size() != polylines.size())
  {
    return "internal: one dropoff radius per wire is needed.";
  }
  for (std::size_t w = 0; w < radii.size(); ++w)
  {
    if (!(radii[w] > 0.0) || !std::isfinite(radii[w]))
    {
      std::ostringstream msg;
      msg << "wire " << w << " has the dropoff radius " << radii[w]
          << "; the radius must be positive and finite.";
      return msg.str();
    }
  }
  return std::string();
}

// The segments of each wire into `wires` (SegmentWire, SegmentPoints, WireSegments,
// WireClosed), the zero-length ones dropped and counted in `dropped`: "" or what is wrong.
std::string CollectSegments(WireReference& wires, const Eigen::MatrixX3d& points,
  const std::vector<std::vector<Eigen::Index>>& polylines, Eigen::Index& dropped)
{
  wires.WireSegments.resize(polylines.size());
  wires.WireClosed.resize(polylines.size(), false);
  for (std::size_t w = 0; w < polylines.size(); ++w)
  {
    const auto& line = polylines[w];
    for (std::size_t k = 0; k + 1 < line.size(); ++k)
    {
      const Eigen::Index a = line[k], b = line[k + 1];
      if (a < 0 || b < 0 || a >= points.rows() || b >= points.rows())
      {
        return "internal: a wire point index is out of range.";
      }
      if ((points.row(a) - points.row(b)).cwiseAbs().maxCoeff() == 0.0)
      {
        ++dropped;
        continue;
      }
      wires.WireSegments[w].push_back(static_cast<std::int32_t>(wires.SegmentWire.size()));
      wires.SegmentWire.push_back(static_cast<std::int32_t>(w));
      wires.SegmentPoints.push_back(a);
      wires.SegmentPoints.push_back(b);
    }
    if (wires.WireSegments[w].empty())
    {
      std::ostringstream msg;
      msg << "wire " << w << " has no segment of non-zero length; give it at least two "
          << "distinct points.";
      return msg.str();
    }
    // Closed: the last point is the first (by index, or by position: ParaView's closed
    // Spline Source repeats the first point under a new id).
    wires.WireClosed[w] = line.size() > 2 &&
      (line.front() == line.back() ||
        (points.row(line.front()) - points.row(line.back())).squaredNorm() == 0.0);
  }
  return std::string();
}

// The grid's cell size over the segments' boxes inflated by their wire's radius (their
// union from `lo`, of size `extent`): a third of the median radius, coarsened until the
// grid and its lists stay small.
double GridCellSize(const WireReference& wires, const Eigen::MatrixX3d& points, Eigen::Vector3d& lo,
  Eigen::Vector3d& extent)
{
  const Eigen::Index ns = wires.NumberOfSegments();
  lo = Eigen::Vector3d::Constant(HUGE_VAL);
  Eigen::Vector3d hi = -lo;
  std::vector<double> radiiSorted;
  radiiSorted.reserve(ns);
  for (Eigen::Index s = 0; s < ns; ++s)
  {
    const double r = wires.Radii[wires.SegmentWire[s]];
    for (int e = 0; e < 2; ++e)
    {
      const Eigen::Vector3d p = points.row(wires.SegmentPoints[2 * s + e]).transpose();
      lo = lo.cwiseMin(p - Eigen::Vector3d::Constant(r));
      hi = hi.cwiseMax(p + Eigen::Vector3d::Constant(r));
    }
    radiiSorted.push_back(r);
  }
  std::nth_element(radiiSorted.begin(), radiiSorted.begin() + ns / 2, radiiSorted.end());
  extent = hi - lo;
  // A cell of a third of the median radius (a query then tests the segments within about
  // 1.2 r of its cell), coarsened until the grid and its lists stay small.
  double h = radiiSorted[ns / 2] / 3.0;
  // Every segment is in at least one cell, so the lists may need ns entries however coarse.
  const double maxCells = 4.0e6, maxEntries = std::max(4.0e7, 2.0 * ns);
  for (;;)
  {
    double cells = 1.0;
    for (int d = 0; d < 3; ++d)
    {
      cells *= std::max(1.0, std::ceil(extent[d] / h));
    }
    double entries = 0.0;
    if (cells <= maxCells)
    {
      for (Eigen::Index s = 0; s < ns && entries <= maxEntries; ++s)
      {
        const double r = wires.Radii[wires.SegmentWire[s]];
        const Eigen::Vector3d a = points.row(wires.SegmentPoints[2 * s]).transpose();
        const Eigen::Vector3d b = points.row(wires.SegmentPoints[2 * s + 1]).transpose();
        double count = 1.0;
        for (int d = 0; d < 3; ++d)
        {
          count *= std::floor((std::max(a[d], b[d]) + r - lo[d]) / h) -
            std::floor((std::min(a[d], b[d]) - r - lo[d]) / h) + 1.0;
        }
        entries += count;
      }
    }
    if (cells <= maxCells && entries <= maxEntries)
    {
      break;
    }
    h *= 1.5;
  }
  return h;
}

// The lists of the grid (origin `lo`, cell size `h`, `dims` cells): cell c lists the
// segments whose inflated box meets it in cellSegments[cellStart[c] .. cellStart[c+1]).
void FillGrid(const WireReference& wires, const Eigen::MatrixX3d& points, const Eigen::Vector3d& lo,
  double h, const int dims[3], std::vector<std::int64_t>& cellStart,
  std::vector<std::int32_t>& cellSegments)
{
  const Eigen::Index ns = wires.NumberOfSegments();
  const std::int64_t ncells = static_cast<std::int64_t>(dims[0]) * dims[1] * dims[2];
  auto cellRange = [&](Eigen::Index s, int range[6])
  {
    const double r = wires.Radii[wires.SegmentWire[s]];
    const Eigen::Vector3d a = points.row(wires.SegmentPoints[2 * s]).transpose();
    const Eigen::Vector3d b = points.row(wires.SegmentPoints[2 * s + 1]).transpose();
    for (int d = 0; d < 3; ++d)
    {
      const auto clampIndex = [&](double v)
      { return std::min(dims[d] - 1, std::max(0, static_cast<int>(std::floor((v - lo[d]) / h)))); };
      range[2 * d] = clampIndex(std::min(a[d], b[d]) - r);
      range[2 * d + 1] = clampIndex(std::max(a[d], b[d]) + r);
    }
  };
  cellStart.assign(ncells + 1, 0);
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<std::int64_t> fill;
    if (pass == 1)
    {
      for (std::int64_t c = 0; c < ncells; ++c)
      {
        cellStart[c + 1] += cellStart[c];
      }
      cellSegments.resize(cellStart[ncells]);
      fill.assign(cellStart.begin(), cellStart.end() - 1);
    }
    for (Eigen::Index s = 0; s < ns; ++s) // ascending: each cell's list is in wire order
    {
      int range[6];
      cellRange(s, range);
      for (int k = range[4]; k <= range[5]; ++k)
      {
        for (int j = range[2]; j <= range[3]; ++j)
        {
          for (int i = range[0]; i <= range[1]; ++i)
          {
            const std::int64_t c = (static_cast<std::int64_t>(k) * dims[1] + j) * dims[0] + i;
            if (pass == 0)
            {
              ++cellStart[c + 1];
            }
            else
            {
              cellSegments[fill[c]++] = static_cast<std::int32_t>(s);
            }
          }
        }
      }
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
double WireFalloffValue(WireFalloff falloff, double x)
{
  return FalloffAt<double>(falloff, std::max(x, 0.0));
}

//------------------------------------------------------------------------------
std::string WireReference::Build(const Eigen::MatrixX3d& points,
  const std::vector<std::vector<Eigen::Index>>& polylines, const std::vector<double>& radii,
  WireFalloff falloff)
{
  *this = WireReference();
  this->Falloff = falloff;
  this->Points = points;
  std::string problem = CheckWires(polylines, radii);
  if (!problem.empty())
  {
    return problem;
  }
  this->Radii = radii;
  problem = CollectSegments(*this, points, polylines, this->Dropped);
  if (!problem.empty())
  {
    return problem;
  }
  ComputeTangents(*this, points, nullptr, nullptr, this->StartTangents, this->EndTangents);

  // The grid over the segments' boxes inflated by their wire's radius.
  Eigen::Vector3d lo, extent;
  const double h = GridCellSize(*this, points, lo, extent);
  this->GridOrigin = lo;
  this->CellSize = h;
  for (int d = 0; d < 3; ++d)
  {
    this->Dims[d] = std::max(1, static_cast<int>(std::ceil(extent[d] / h)));
  }
  FillGrid(*this, points, lo, h, this->Dims, this->CellStart, this->CellSegments);
  return std::string();
}

//------------------------------------------------------------------------------
void WireReference::Query(const double x[3], std::vector<WireInfluence>& out) const
{
  int index[3];
  for (int d = 0; d < 3; ++d)
  {
    const double v = (x[d] - this->GridOrigin[d]) / this->CellSize;
    if (!(v >= 0.0) || v >= this->Dims[d] + 1e-9)
    {
      return; // outside every inflated box (or not finite)
    }
    index[d] = std::min(this->Dims[d] - 1, static_cast<int>(v));
  }
  const std::int64_t c =
    (static_cast<std::int64_t>(index[2]) * this->Dims[1] + index[1]) * this->Dims[0] + index[0];
  std::int32_t currentWire = -1;
  double best = HUGE_VAL;
  WireInfluence candidate;
  auto flush = [&]()
  {
    if (currentWire >= 0 && best < HUGE_VAL)
    {
      const double f = WireFalloffValue(this->Falloff, std::sqrt(best) / this->Radii[currentWire]);
      if (f > 0.0)
      {
        candidate.Falloff = f;
        out.push_back(candidate);
      }
    }
  };
  for (std::int64_t k = this->CellStart[c]; k < this->CellStart[c + 1]; ++k)
  {
    const std::int32_t s = this->CellSegments[k];
    const std::int32_t w = this->SegmentWire[s];
    if (w != currentWire)
    {
      flush();
      currentWire = w;
      best = HUGE_VAL;
    }
    const auto pa = this->Points.row(this->SegmentPoints[2 * s]);
    const auto pb = this->Points.row(this->SegmentPoints[2 * s + 1]);
    const double e[3] = { pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2] };
    const double q[3] = { x[0] - pa[0], x[1] - pa[1], x[2] - pa[2] };
    const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    const double t = std::min(1.0, std::max(0.0, (q[0] * e[0] + q[1] * e[1] + q[2] * e[2]) / ee));
    const double dx = q[0] - t * e[0], dy = q[1] - t * e[1], dz = q[2] - t * e[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double r = this->Radii[w];
    if (d2 < best && d2 < r * r)
    {
      best = d2;
      candidate.Segment = s;
      candidate.T = t;
    }
  }
  flush();
}

//------------------------------------------------------------------------------
std::string WireShape::Prepare(const WireReference& reference, const Eigen::MatrixX3d& points,
  const std::vector<WireOptions>& parameters, const std::vector<double>& twist,
  WireRotation rotation)
{
  if (points.rows() != reference.Points.rows())
  {
    return "the deformed wires have a different number of points than the reference curves.";
  }
  if (static_cast<Eigen::Index>(parameters.size()) != reference.NumberOfWires())
  {
    return "internal: one set of parameters per wire is needed.";
  }
  if (!twist.empty() && static_cast<Eigen::Index>(twist.size()) != points.rows())
  {
    return "the twist array needs one value per point of the deformed wires.";
  }
  if (!points.allFinite())
  {
    return "the deformed wires have points that are not finite.";
  }
  for (const auto& p : parameters)
  {
    if (!std::isfinite(p.Scale) || !std::isfinite(p.RotationAmount))
    {
      return "a wire's scale or rotation amount is not finite.";
    }
  }
  this->Points = points;
  this->Parameters = parameters;
  this->Twist = twist;
  this->Rotation = rotation;
  ComputeTangents(reference, points, &reference.StartTangents, &reference.EndTangents,
    this->StartTangents, this->EndTangents);

  this->StartRotations.clear();
  this->EndRotations.clear();
  if (rotation != WireRotation::Frame)
  {
    return std::string();
  }
  // Rotation-minimising frames of R and W along each wire (double reflection), W's first
  // frame being R's first frame turned by the minimal rotation of the first tangents.
  const Eigen::Index ns = reference.NumberOfSegments();
  this->StartRotations.resize(ns);
  this->EndRotations.resize(ns);
  for (std::size_t wire = 0; wire < reference.WireSegments.size(); ++wire)
  {
    const auto& segments = reference.WireSegments[wire];
    const std::size_t k = segments.size();
    // Vertex j: positions and tangents of R and W.
    std::vector<Eigen::Vector3d> xr(k + 1), xw(k + 1), tr(k + 1), tw(k + 1);
    for (std::size_t j = 0; j <= k; ++j)
    {
      const std::int32_t s = segments[j < k ? j : k - 1];
      const int e = j < k ? 0 : 1;
      const Eigen::Index id = reference.SegmentPoints[2 * s + e];
      xr[j] = reference.Points.row(id).transpose();
      xw[j] = points.row(id).transpose();
      tr[j] = (e == 0 ? reference.StartTangents.row(s) : reference.EndTangents.row(s)).transpose();
      tw[j] = (e == 0 ? this->StartTangents.row(s) : this->EndTangents.row(s)).transpose();
    }
    const bool closed = reference.WireClosed[wire];
    auto propagate = [closed](const std::vector<Eigen::Vector3d>& x,
                       const std::vector<Eigen::Vector3d>& t, Eigen::Vector3d r0)
    {
      const std::size_t n = x.size();
      std::vector<Eigen::Vector3d> r(n);
      std::vector<double> arc(n, 0.0);
      r[0] = r0;
      for (std::size_t j = 0; j + 1 < n; ++j)
      {
        const Eigen::Vector3d v1 = x[j + 1] - x[j];
        const double c1 = v1.squaredNorm();
        arc[j + 1] = arc[j] + std::sqrt(c1);
        Eigen::Vector3d next = r[j];
        if (c1 > 0.0)
        {
          const Eigen::Vector3d rl = r[j] - (2.0 / c1) * v1.dot(r[j]) * v1;
          const Eigen::Vector3d tl = t[j] - (2.0 / c1) * v1.dot(t[j]) * v1;
          const Eigen::Vector3d v2 = t[j + 1] - tl;
          const double c2 = v2.squaredNorm();
          next = c2 > 1e-24 ? Eigen::Vector3d(rl - (2.0 / c2) * v2.dot(rl) * v2) : rl;
        }
        // Exactly perpendicular to the tangent and unit, against round-off (and across a
        // collapsed segment of W, where the tangent changes without a reflection).
        next -= next.dot(t[j + 1]) * t[j + 1];
        const double length = next.norm();
        r[j + 1] = length > 1e-12 ? Eigen::Vector3d(next / length) : t[j + 1].unitOrthogonal();
      }
      if (closed && arc[n - 1] > 0.0)
      {
        // Rotation-minimising frames do not close up (holonomy): spread the angle between
        // the last frame and the first along the arc length, so that the seam matches.
        const double angle = std::atan2(r[n - 1].cross(r[0]).dot(t[0]), r[n - 1].dot(r[0]));
        for (std::size_t j = 1; j < n; ++j)
        {
          r[j] = Eigen::AngleAxisd(angle * arc[j] / arc[n - 1], t[j]) * r[j];
        }
      }
      return r;
    };
    const Eigen::Vector3d r0 = tr[0].unitOrthogonal();
    const auto rr = propagate(xr, tr, r0);
    const auto rw = propagate(xw, tw, MinimalRotation(tr[0], tw[0]) * r0);
    std::vector<Quaternion> q(k + 1);
    for (std::size_t j = 0; j <= k; ++j)
    {
      Eigen::Matrix3d fr, fw;
      fr << tr[j], rr[j], tr[j].cross(rr[j]);
      fw << tw[j], rw[j], tw[j].cross(rw[j]);
      q[j] = Quaternion(Eigen::Matrix3d(fw * fr.transpose()));
      q[j].normalize();
    }
    for (std::size_t j = 0; j < k; ++j)
    {
      this->StartRotations[segments[j]] = FromQuaternion(q[j]);
      this->EndRotations[segments[j]] = FromQuaternion(q[j + 1]);
    }
  }
  return std::string();
}

//------------------------------------------------------------------------------
template <typename T>
Eigen::Matrix<T, 3, 1> WireShape::DisplacementAt(const WireReference& reference, std::int64_t s,
  const T& t, const T& f, const Eigen::Matrix<T, 3, 1>& p) const
{
  using std::sqrt;
  using V3 = Eigen::Matrix<T, 3, 1>;
  const Eigen::Index a = reference.SegmentPoints[2 * s], b = reference.SegmentPoints[2 * s + 1];
  const WireOptions& parameters = this->Parameters[reference.SegmentWire[s]];
  const V3 r = Lerp<T>(Row<T>(reference.Points, a), Row<T>(reference.Points, b), t);
  const V3 w = Lerp<T>(Row<T>(this->Points, a), Row<T>(this->Points, b), t);

  // Scale about R(u).
  V3 offset = (T(1.0) + (parameters.Scale - 1.0) * f) * (p - r);
  // R'(u), needed by the twist and by the tangent rotation: computed once.
  const bool needsTangent = !this->Twist.empty() || this->Rotation == WireRotation::Tangent;
  V3 tr = V3::UnitX();
  if (needsTangent)
  {
    const V3 v = Lerp<T>(Row<T>(reference.StartTangents, s), Row<T>(reference.EndTangents, s), t);
    const T n = sqrt(v.dot(v));
    tr = Value(n) > 1e-12 ? V3(v / n) : Row<T>(reference.StartTangents, s);
  }
  // Twist about R'(u) by F times the interpolated angle (a plain angle, so turns beyond
  // half a turn are kept), before the wire's rotation carries it along.
  if (!this->Twist.empty())
  {
    const T angle = f * ((T(1.0) - t) * this->Twist[a] + t * this->Twist[b]);
    if (Value(angle) != 0.0)
    {
      offset = Rotate<T>(offset, tr, angle);
    }
  }
  // Rotate about R(u) by the fraction F RotationAmount of the wire's rotation at u.
  const T fraction = f * parameters.RotationAmount;
  if (this->Rotation == WireRotation::Frame && Value(fraction) != 0.0)
  {
    const Eigen::Matrix<T, 4, 1> q = Slerp<T>(this->StartRotations[s], this->EndRotations[s], t);
    offset = RotateByQuaternion<T>(Fraction<T>(q, fraction), offset);
  }
  else if (this->Rotation == WireRotation::Tangent && Value(fraction) != 0.0)
  {
    V3 tw = Lerp<T>(Row<T>(this->StartTangents, s), Row<T>(this->EndTangents, s), t);
    const T n = sqrt(tw.dot(tw));
    tw = Value(n) > 1e-12 ? V3(tw / n) : tr;
    const V3 axis = tr.cross(tw);
    const T sine = sqrt(axis.dot(axis));
    if (Value(sine) > 1e-12)
    {
      // Rodrigues' formula: one atan2 and one sin/cos pair.
      offset = Rotate<T>(offset, V3(axis / sine), T(Atan2(sine, T(tr.dot(tw))) * fraction));
    }
    else if (Value(tr.dot(tw)) < 0.0)
    {
      // Turned right round (as where W' = -R' along a segment): MinimalRotation's half turn.
      offset = RotateByQuaternion<T>(Fraction<T>(HalfTurnAbout<T>(tr), fraction), offset);
    }
  }
  // Translate by F (W(u) - R(u)).
  return r + offset + f * (w - r) - p;
}

//------------------------------------------------------------------------------
Eigen::Vector3d WireShape::Displacement(
  const WireReference& reference, const WireInfluence& influence, const Eigen::Vector3d& p) const
{
  return this->DisplacementAt<double>(
    reference, influence.Segment, influence.T, influence.Falloff, p);
}

namespace
{
// The blend of section 3.2, p + sum_i dp_i |dp_i|^m / sum_i |dp_i|^m, with the weights
// relative to the largest |dp_i| (the same blend, without under- or overflow for large m;
// the common factor cancels, so it needs no derivative). Where every dp_i is zero, p.
template <typename T>
Eigen::Matrix<T, 3, 1> Blend(
  const Eigen::Matrix<T, 3, 1>* dp, std::size_t count, double m, const Eigen::Matrix<T, 3, 1>& p)
{
  using std::pow;
  using std::sqrt;
  if (count == 1)
  {
    return p + dp[0];
  }
  double largest = 0.0;
  for (std::size_t i = 0; i < count; ++i)
  {
    largest = std::max(largest, Value(T(dp[i].dot(dp[i]))));
  }
  if (largest == 0.0)
  {
    return p;
  }
  Eigen::Matrix<T, 3, 1> sum = Eigen::Matrix<T, 3, 1>::Zero();
  T weights(0.0);
  for (std::size_t i = 0; i < count; ++i)
  {
    const T ratio = dp[i].dot(dp[i]) / largest;
    if (Value(ratio) == 0.0)
    {
      continue; // weight 0, and a weight whose slope there is 0 (m > 1) or a kink (m <= 1)
    }
    const T weight = m == 1.0 ? T(sqrt(ratio)) : (m == 2.0 ? ratio : T(pow(ratio, 0.5 * m)));
    sum += weight * dp[i];
    weights += weight;
  }
  return p + sum / weights;
}
} // namespace

//------------------------------------------------------------------------------
Eigen::Vector3d WireShape::Deform(const WireReference& reference, const WireInfluence* influences,
  std::size_t count, double m, const Eigen::Vector3d& p) const
{
  if (count == 0)
  {
    return p;
  }
  // Few wires reach a point: keep their displacements on the stack.
  constexpr std::size_t stack = 16;
  Eigen::Vector3d local[stack];
  std::vector<Eigen::Vector3d> heap;
  Eigen::Vector3d* dp = local;
  if (count > stack)
  {
    heap.resize(count);
    dp = heap.data();
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    dp[i] = this->Displacement(reference, influences[i], p);
  }
  return Blend<double>(dp, count, m, p);
}

//------------------------------------------------------------------------------
Eigen::Vector3d WireShape::DeformWithJacobian(const WireReference& reference,
  const WireInfluence* influences, std::size_t count, double m, const Eigen::Vector3d& p,
  double jacobian[9]) const
{
  using std::sqrt;
  using V3 = Eigen::Matrix<Dual, 3, 1>;
  V3 x;
  for (int c = 0; c < 3; ++c)
  {
    x[c] = Dual(p[c], 3, c); // d x / d p_c = e_c
  }
  // Few wires reach a point: keep their displacements on the stack.
  constexpr std::size_t stack = 16;
  V3 local[stack];
  std::vector<V3> heap;
  V3* dp = local;
  if (count > stack)
  {
    heap.resize(count);
    dp = heap.data();
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    // The closest point's parameter t(p) and fall-off F(p): their values as Query found them
    // (so that the positions do not depend on whether the Jacobian is asked for), their
    // derivatives from the formulas: dt/dp = e / |e|^2 inside the segment, 0 where t is
    // clamped to an end; dF/dp = f'(d / r) (d(d)/dp) / r.
    const WireInfluence& influence = influences[i];
    const std::int64_t s = influence.Segment;
    const V3 a = Row<Dual>(reference.Points, reference.SegmentPoints[2 * s]);
    const V3 e = Row<Dual>(reference.Points, reference.SegmentPoints[2 * s + 1]) - a;
    const V3 q = x - a;
    const bool inside = influence.T > 0.0 && influence.T < 1.0;
    const Eigen::Vector3d edge = Values(e);
    const Dual t(
      influence.T, inside ? Eigen::Vector3d(edge / edge.squaredNorm()) : Eigen::Vector3d::Zero());
    const V3 offset = q - t * e;
    const Dual d2 = offset.dot(offset);
    const double radius = reference.Radii[reference.SegmentWire[s]];
    // At the curve itself (d = 0) every fall-off is flat: F' = 0 there.
    const Eigen::Vector3d slope = Value(d2) > 0.0
      ? FalloffAt(reference.Falloff, Dual(sqrt(d2) / radius)).derivatives()
      : Eigen::Vector3d::Zero();
    const Dual f(influence.Falloff, slope);
    dp[i] = this->DisplacementAt<Dual>(reference, s, t, f, x);
  }
  const V3 y = count == 0 ? x : Blend<Dual>(dp, count, m, x);
  Eigen::Vector3d out;
  for (int r = 0; r < 3; ++r)
  {
    out[r] = y[r].value();
    for (int c = 0; c < 3; ++c)
    {
      jacobian[3 * r + c] = y[r].derivatives()[c];
    }
  }
  return out;
}
} // namespace deform
