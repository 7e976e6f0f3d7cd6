#include "LatticeDeformation.h"

#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

namespace deform
{

namespace
{

// Local coordinates this far outside [0, 1] still count as inside (rounding of A^-1 (x - o)).
constexpr double InsideTolerance = 1e-12;
// |det A| <= this * |S| |T| |U| is a degenerate frame.
constexpr double VolumeTolerance = 1e-9;

// Whether the edge vectors (columns) span a volume: the determinant of the unit edge
// vectors above VolumeTolerance (stableNorm: the squares neither overflow at 1e200 nor
// underflow at 1e-200, so a frame of any size is judged like one of size 1).
bool SpansVolume(const Eigen::Matrix3d& axes)
{
  Eigen::Matrix3d unit = axes;
  for (int a = 0; a < 3; ++a)
  {
    const double length = axes.col(a).stableNorm();
    if (!(length > 0))
    {
      return false;
    }
    unit.col(a) /= length;
  }
  return std::abs(unit.determinant()) > VolumeTolerance;
}
// Control points farther than this * L from their regular position fail validation.
constexpr double RegularityTolerance = 1e-6;
// Pivots below this fraction of the largest count as zero in the direct-manipulation solve.
constexpr double RankTolerance = 1e-10;
constexpr int MaxBernsteinPoints = 64;
constexpr int MaxDegree = 5;

const char* const AxisName[3] = { "S", "T", "U" };

std::string DimensionsString(const std::array<int, 3>& d)
{
  std::ostringstream os;
  os << d[0] << " x " << d[1] << " x " << d[2];
  return os.str();
}

// Degree of the 1D basis of one axis as a B-spline (Trilinear: 1), or -1 for Bernstein.
int SplineDegree(const LatticeOptions& p, int axis)
{
  switch (p.Basis[axis])
  {
    case LatticeBasis::BSpline:
      return p.Degree[axis];
    case LatticeBasis::Trilinear:
      return 1;
    default:
      return -1;
  }
}

} // namespace

//------------------------------------------------------------------------------
void BernsteinBasis(int degree, double s, double* values, double* derivatives)
{
  assert(degree >= 0);
  const double t = 1.0 - s;
  values[0] = 1.0;
  if (derivatives && degree == 0)
  {
    derivatives[0] = 0.0;
  }
  // At the start of step r, values[0..r-1] hold the degree r-1 polynomials.
  for (int r = 1; r <= degree; ++r)
  {
    if (derivatives && r == degree)
    {
      // d B_i^l / ds = l (B_(i-1)^(l-1) - B_i^(l-1)), B_(-1) = B_l^(l-1) = 0.
      for (int i = 0; i <= degree; ++i)
      {
        const double lower = i > 0 ? values[i - 1] : 0.0;
        const double upper = i < degree ? values[i] : 0.0;
        derivatives[i] = degree * (lower - upper);
      }
    }
    values[r] = s * values[r - 1];
    for (int i = r - 1; i > 0; --i)
    {
      values[i] = t * values[i] + s * values[i - 1];
    }
    values[0] *= t;
  }
}

//------------------------------------------------------------------------------
namespace
{
// The d+1 cardinal B-splines of the knot span [base, base + 1) (odd degree) or
// [base - 1/2, base + 1/2) (even degree) at local parameter f in [0, 1] within it.
// Returns the first node.
int CardinalSpan(int degree, int base, double f, double* values, double* derivatives)
{
  const bool odd = (degree % 2) == 1;
  const int first = base - (odd ? (degree - 1) / 2 : degree / 2);

  // Cox-de Boor (de Boor's BasisFuns) on the knots 0, 1, 2, ... with the span [d, d+1)
  // and u = d + f: left_j = u - u_(d+1-j) = f + j - 1, right_j = u_(d+j) - u = j - f, and
  // every denominator right_(r+1) + left_(j-r) equals j.
  double n[MaxDegree + 1];
  double lower[MaxDegree + 1]; // the degree d-1 values, for the derivatives
  n[0] = 1.0;
  for (int j = 1; j <= degree; ++j)
  {
    if (j == degree)
    {
      std::copy(n, n + degree, lower);
    }
    const double inv = 1.0 / j;
    double saved = 0.0;
    for (int r = 0; r < j; ++r)
    {
      const double temp = n[r] * inv;
      n[r] = saved + (r + 1 - f) * temp;
      saved = (f + (j - r - 1)) * temp;
    }
    n[j] = saved;
  }
  std::copy(n, n + degree + 1, values);
  if (derivatives)
  {
    // Uniform knots: N_d'(x) = N_(d-1)(x + 1/2) - N_(d-1)(x - 1/2), i.e. the difference
    // of the two degree d-1 splines whose supports start at this one's first two knots.
    for (int r = 0; r <= degree; ++r)
    {
      const double a = r > 0 ? lower[r - 1] : 0.0;
      const double b = r < degree ? lower[r] : 0.0;
      derivatives[r] = a - b;
    }
  }
  return first;
}
} // namespace

//------------------------------------------------------------------------------
int CardinalBSplineBasis(int degree, double x, double* values, double* derivatives)
{
  assert(degree >= 1 && degree <= MaxDegree);
  const bool odd = (degree % 2) == 1;
  // The knot span [base, base + 1) (odd) or [base - 1/2, base + 1/2) (even) holding x,
  // and the local parameter f in [0, 1) within it.
  const double base = odd ? std::floor(x) : std::floor(x + 0.5);
  const double f = odd ? x - base : (x - base) + 0.5;
  return CardinalSpan(degree, static_cast<int>(base), f, values, derivatives);
}

//------------------------------------------------------------------------------
struct LatticeDeformation::AxisWeights
{
  int First = 0;
  int Count = 0;
  double W[MaxBernsteinPoints];
  double DW[MaxBernsteinPoints]; // d / d(local coordinate)
};

//------------------------------------------------------------------------------
std::string LatticeDeformation::Validate(const LatticeOptions& p)
{
  if (!p.Origin.allFinite())
  {
    return "Origin has a NaN or infinite component; give a finite lattice corner.";
  }
  if (!p.Axes.allFinite())
  {
    return "Axes has a NaN or infinite component; give finite edge vectors S, T, U.";
  }
  if (p.Border != LatticeBorder::Extrapolated && p.Border != LatticeBorder::Zero)
  {
    return "Border is not Extrapolated (0) or Zero (1); choose one of these.";
  }
  if (p.Outside != LatticeOutside::Unchanged && p.Outside != LatticeOutside::Continued)
  {
    return "Outside is not Unchanged (0) or Continued (1); choose one of these.";
  }
  for (int a = 0; a < 3; ++a)
  {
    std::ostringstream os;
    const LatticeBasis b = p.Basis[a];
    if (b != LatticeBasis::Bernstein && b != LatticeBasis::BSpline && b != LatticeBasis::Trilinear)
    {
      os << "Basis along " << AxisName[a]
         << " is not Bernstein (0), BSpline (1) or Trilinear (2); choose one of these.";
      return os.str();
    }
    if (p.Dimensions[a] < 2)
    {
      os << "Resolution below 2 along " << AxisName[a] << " (dimensions "
         << DimensionsString(p.Dimensions)
         << "); a lattice needs at least 2 control points per axis.";
      return os.str();
    }
    if (b == LatticeBasis::Bernstein && p.Dimensions[a] > MaxBernsteinPoints)
    {
      os << "The Bernstein basis along " << AxisName[a] << " has " << p.Dimensions[a]
         << " control points (degree " << p.Dimensions[a] - 1 << "); use at most "
         << MaxBernsteinPoints << ", or a B-spline basis for finer lattices.";
      return os.str();
    }
    if (b == LatticeBasis::BSpline && (p.Degree[a] < 1 || p.Degree[a] > MaxDegree))
    {
      os << "B-spline degree " << p.Degree[a] << " along " << AxisName[a] << " is not in 1.."
         << MaxDegree << "; 3 (cubic) is the usual choice.";
      return os.str();
    }
  }
  if (!SpansVolume(p.Axes))
  {
    return "Degenerate frame (zero volume): the edge vectors S, T, U (columns of Axes) are "
           "coplanar or one is zero; give three independent edge vectors.";
  }
  return std::string();
}

//------------------------------------------------------------------------------
LatticeDeformation::LatticeDeformation(const LatticeOptions& p)
  : Parameters(p)
{
  assert(Validate(p).empty());
  // Inverted at unit size (the determinant of a 1e200 frame overflows, of a 1e-200 one
  // underflows): inv(A) = inv(A / L) / L.
  const double size = p.Axes.cwiseAbs().maxCoeff();
  this->InverseAxes =
    size > 0 ? Eigen::Matrix3d((p.Axes / size).inverse() / size) : p.Axes.inverse();
  this->InverseAxesTranspose = this->InverseAxes.transpose();
}

//------------------------------------------------------------------------------
Eigen::Index LatticeDeformation::GetNumberOfControlPoints() const
{
  const auto& d = this->Parameters.Dimensions;
  return static_cast<Eigen::Index>(d[0]) * d[1] * d[2];
}

//------------------------------------------------------------------------------
Eigen::Index LatticeDeformation::FlatIndex(int i, int j, int k) const
{
  const auto& d = this->Parameters.Dimensions;
  return i + static_cast<Eigen::Index>(d[0]) * (j + static_cast<Eigen::Index>(d[1]) * k);
}

//------------------------------------------------------------------------------
Eigen::MatrixX3d LatticeDeformation::GetRestControlPoints() const
{
  const auto& d = this->Parameters.Dimensions;
  const Eigen::Matrix3d& A = this->Parameters.Axes;
  Eigen::MatrixX3d P(this->GetNumberOfControlPoints(), 3);
  for (int k = 0; k < d[2]; ++k)
  {
    for (int j = 0; j < d[1]; ++j)
    {
      for (int i = 0; i < d[0]; ++i)
      {
        const Eigen::Vector3d local(static_cast<double>(i) / (d[0] - 1),
          static_cast<double>(j) / (d[1] - 1), static_cast<double>(k) / (d[2] - 1));
        P.row(this->FlatIndex(i, j, k)) = (this->Parameters.Origin + A * local).transpose();
      }
    }
  }
  return P;
}

//------------------------------------------------------------------------------
Eigen::Vector3d LatticeDeformation::LocalCoordinates(const Eigen::Vector3d& x) const
{
  return this->InverseAxes * (x - this->Parameters.Origin);
}

//------------------------------------------------------------------------------
int LatticeDeformation::GetMaximumSupportSize() const
{
  int size = 1;
  for (int a = 0; a < 3; ++a)
  {
    const int degree = SplineDegree(this->Parameters, a);
    const int dim = this->Parameters.Dimensions[a];
    size *= degree < 0 ? dim : std::min(degree + 1, dim);
  }
  return size;
}

//------------------------------------------------------------------------------
void LatticeDeformation::EvaluateAxis(int axis, double s, bool clamped, AxisWeights& a) const
{
  const int l = this->Parameters.Dimensions[axis] - 1;
  const int degree = SplineDegree(this->Parameters, axis);
  if (degree < 0)
  {
    a.First = 0;
    a.Count = l + 1;
    BernsteinBasis(l, s, a.W, a.DW);
  }
  else
  {
    double w[MaxDegree + 1];
    double dw[MaxDegree + 1];
    // On the far face (s = 1, a knot for odd degrees) take the span inside the lattice, so
    // that derivatives there are one-sided from inside as on the near face.
    const int first = (degree % 2 == 1 && s >= 1.0) ? CardinalSpan(degree, l - 1, 1.0, w, dw)
                                                    : CardinalBSplineBasis(degree, l * s, w, dw);
    // Keep the nodes that exist (0..l). The missing ones have zero displacement (Border
    // Zero) or continue the boundary's linearly (Extrapolated): node q < 0 has
    // D_q = (1 - q) D_0 + q D_1, node q > l has D_q = (1 + q - l) D_l - (q - l) D_(l-1), so
    // their weights fold onto the two boundary nodes (which lie in [lo, hi]: see below).
    const int lo = std::max(first, 0);
    const int hi = std::min(first + degree, l);
    a.First = lo;
    a.Count = std::max(hi - lo + 1, 0);
    for (int r = 0; r < a.Count; ++r)
    {
      a.W[r] = w[lo - first + r];
      a.DW[r] = l * dw[lo - first + r]; // d/ds = l d/dx
    }
    if (this->Parameters.Border == LatticeBorder::Extrapolated && a.Count >= 2)
    {
      // first >= 1 - d and l >= 1 put nodes 0 and 1 in range when first < 0; likewise
      // l - 1 and l when first + d > l (first <= l - 1 for d >= 2).
      for (int r = 0; r <= degree; ++r)
      {
        const int q = first + r;
        if (q >= 0 && q <= l)
        {
          continue;
        }
        const int near = q < 0 ? 0 : l;      // boundary node
        const int next = q < 0 ? 1 : l - 1;  // its neighbour inside
        const double t = q < 0 ? -q : q - l; // node spacings beyond
        const double wq = w[r], dwq = l * dw[r];
        a.W[near - lo] += (1.0 + t) * wq;
        a.W[next - lo] -= t * wq;
        a.DW[near - lo] += (1.0 + t) * dwq;
        a.DW[next - lo] -= t * dwq;
      }
    }
  }
  if (clamped)
  {
    std::fill(a.DW, a.DW + a.Count, 0.0);
  }
}

//------------------------------------------------------------------------------
int LatticeDeformation::Support(
  const Eigen::Vector3d& x, Eigen::Index* indices, double* weights, double* gradients) const
{
  Eigen::Vector3d s = this->LocalCoordinates(x);
  if (!s.allFinite())
  {
    return 0;
  }
  bool clamped[3];
  for (int a = 0; a < 3; ++a)
  {
    clamped[a] = s[a] < -InsideTolerance || s[a] > 1.0 + InsideTolerance;
    if (clamped[a] && this->Parameters.Outside == LatticeOutside::Unchanged)
    {
      return 0;
    }
    s[a] = std::min(std::max(s[a], 0.0), 1.0);
  }
  AxisWeights ax[3];
  for (int a = 0; a < 3; ++a)
  {
    this->EvaluateAxis(a, s[a], clamped[a], ax[a]);
  }
  const Eigen::Index d0 = this->Parameters.Dimensions[0];
  const Eigen::Index d1 = this->Parameters.Dimensions[1];
  int e = 0;
  for (int k = 0; k < ax[2].Count; ++k)
  {
    const Eigen::Index kk = ax[2].First + k;
    const double wk = ax[2].W[k];
    for (int j = 0; j < ax[1].Count; ++j)
    {
      const Eigen::Index row = d0 * ((ax[1].First + j) + d1 * kk);
      const double wj = ax[1].W[j];
      const double wjk = wj * wk;
      for (int i = 0; i < ax[0].Count; ++i, ++e)
      {
        indices[e] = row + ax[0].First + i;
        weights[e] = ax[0].W[i] * wjk;
        if (gradients)
        {
          const Eigen::Vector3d local(
            ax[0].DW[i] * wjk, ax[0].W[i] * ax[1].DW[j] * wk, ax[0].W[i] * wj * ax[2].DW[k]);
          Eigen::Map<Eigen::Vector3d>(gradients + 3 * e) = this->InverseAxesTranspose * local;
        }
      }
    }
  }
  return e;
}

//------------------------------------------------------------------------------
Eigen::Vector3d LatticeDeformation::Displacement(
  const Eigen::Vector3d& x, const Eigen::MatrixX3d& D, Eigen::Matrix3d* gradient) const
{
  assert(D.rows() == this->GetNumberOfControlPoints());
  const int capacity = this->GetMaximumSupportSize();
  std::vector<Eigen::Index> idx(capacity);
  std::vector<double> w(capacity);
  std::vector<double> g(gradient ? 3 * capacity : 0);
  const int count = this->Support(x, idx.data(), w.data(), gradient ? g.data() : nullptr);
  Eigen::Vector3d disp = Eigen::Vector3d::Zero();
  if (gradient)
  {
    gradient->setZero();
  }
  for (int e = 0; e < count; ++e)
  {
    const Eigen::Vector3d de = D.row(idx[e]).transpose();
    disp += w[e] * de;
    if (gradient)
    {
      *gradient += de * Eigen::Map<const Eigen::RowVector3d>(g.data() + 3 * e);
    }
  }
  return disp;
}

//------------------------------------------------------------------------------
Eigen::Vector3d LatticeDeformation::Map(
  const Eigen::Vector3d& x, const Eigen::MatrixX3d& D, Eigen::Matrix3d* J) const
{
  const Eigen::Vector3d out = x + this->Displacement(x, D, J);
  if (J)
  {
    *J += Eigen::Matrix3d::Identity();
  }
  return out;
}

//------------------------------------------------------------------------------
void LatticeDeformation::MapPoints(
  const Eigen::MatrixX3d& D, std::size_t n, const double* in, double* out, double* jacobians) const
{
  assert(D.rows() == this->GetNumberOfControlPoints());
  const int capacity = this->GetMaximumSupportSize();
  std::vector<Eigen::Index> idx(capacity);
  std::vector<double> w(capacity);
  std::vector<double> g(jacobians ? 3 * capacity : 0);
  for (std::size_t p = 0; p < n; ++p)
  {
    const Eigen::Vector3d x(in[3 * p], in[3 * p + 1], in[3 * p + 2]);
    const int count = this->Support(x, idx.data(), w.data(), jacobians ? g.data() : nullptr);
    Eigen::Vector3d disp = Eigen::Vector3d::Zero();
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    for (int e = 0; e < count; ++e)
    {
      const Eigen::Vector3d de = D.row(idx[e]).transpose();
      disp += w[e] * de;
      if (jacobians)
      {
        G += de * Eigen::Map<const Eigen::RowVector3d>(g.data() + 3 * e);
      }
    }
    Eigen::Map<Eigen::Vector3d>(out + 3 * p) = x + disp;
    if (jacobians)
    {
      G += Eigen::Matrix3d::Identity();
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobians + 9 * p) = G;
    }
  }
}

//------------------------------------------------------------------------------
LatticeBinding LatticeDeformation::Bind(
  std::size_t n, const double* points, bool withGradients) const
{
  LatticeBinding b;
  b.NumberOfControlPoints = this->GetNumberOfControlPoints();
  b.Offsets.reserve(n + 1);
  b.Offsets.push_back(0);
  const int capacity = this->GetMaximumSupportSize();
  std::vector<Eigen::Index> idx(capacity);
  std::vector<double> w(capacity);
  std::vector<double> g(withGradients ? 3 * capacity : 0);
  for (std::size_t p = 0; p < n; ++p)
  {
    const Eigen::Vector3d x(points[3 * p], points[3 * p + 1], points[3 * p + 2]);
    const int count = this->Support(x, idx.data(), w.data(), withGradients ? g.data() : nullptr);
    b.Indices.insert(b.Indices.end(), idx.begin(), idx.begin() + count);
    b.Weights.insert(b.Weights.end(), w.begin(), w.begin() + count);
    if (withGradients)
    {
      b.Gradients.insert(b.Gradients.end(), g.begin(), g.begin() + 3 * count);
    }
    b.Offsets.push_back(static_cast<Eigen::Index>(b.Indices.size()));
  }
  return b;
}

//------------------------------------------------------------------------------
Eigen::SparseMatrix<double, Eigen::RowMajor> LatticeDeformation::WeightMatrix(
  const Eigen::MatrixX3d& points) const
{
  const Eigen::Index q = points.rows();
  const int capacity = this->GetMaximumSupportSize();
  std::vector<Eigen::Index> idx(capacity);
  std::vector<double> w(capacity);
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index r = 0; r < q; ++r)
  {
    const int count = this->Support(points.row(r).transpose(), idx.data(), w.data(), nullptr);
    for (int e = 0; e < count; ++e)
    {
      if (w[e] != 0.0)
      {
        triplets.emplace_back(r, idx[e], w[e]);
      }
    }
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> B(q, this->GetNumberOfControlPoints());
  B.setFromTriplets(triplets.begin(), triplets.end());
  return B;
}

//------------------------------------------------------------------------------
bool ApplyLatticeBinding(const LatticeBinding& binding, const Eigen::MatrixX3d& D, std::size_t n,
  const double* in, double* out, double* jacobians)
{
  const std::size_t entries = binding.Indices.size();
  if (binding.Offsets.size() != n + 1 || D.rows() != binding.NumberOfControlPoints ||
    binding.Weights.size() != entries || binding.Offsets.front() != 0 ||
    static_cast<std::size_t>(binding.Offsets.back()) != entries ||
    (jacobians && binding.Gradients.size() != 3 * entries))
  {
    return false;
  }
  for (const Eigen::Index i : binding.Indices)
  {
    if (i < 0 || i >= binding.NumberOfControlPoints)
    {
      return false;
    }
  }
  for (std::size_t p = 0; p < n; ++p)
  {
    const Eigen::Vector3d x(in[3 * p], in[3 * p + 1], in[3 * p + 2]);
    Eigen::Vector3d disp = Eigen::Vector3d::Zero();
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    for (Eigen::Index e = binding.Offsets[p]; e < binding.Offsets[p + 1]; ++e)
    {
      const Eigen::Vector3d de = D.row(binding.Indices[e]).transpose();
      disp += binding.Weights[e] * de;
      if (jacobians)
      {
        G += de * Eigen::Map<const Eigen::RowVector3d>(binding.Gradients.data() + 3 * e);
      }
    }
    Eigen::Map<Eigen::Vector3d>(out + 3 * p) = x + disp;
    if (jacobians)
    {
      G += Eigen::Matrix3d::Identity();
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobians + 9 * p) = G;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
std::string ValidateLatticeFrame(const Eigen::MatrixX3d& points,
  const std::array<int, 3>& dimensions, Eigen::Vector3d* origin, Eigen::Matrix3d* axes)
{
  std::ostringstream os;
  for (int a = 0; a < 3; ++a)
  {
    if (dimensions[a] < 2)
    {
      os << "Resolution below 2 along " << AxisName[a] << " (dimensions "
         << DimensionsString(dimensions)
         << "); a lattice needs at least 2 control points per axis.";
      return os.str();
    }
  }
  const Eigen::Index d0 = dimensions[0];
  const Eigen::Index d1 = dimensions[1];
  const Eigen::Index count = d0 * d1 * dimensions[2];
  if (points.rows() != count)
  {
    os << "Control point count " << points.rows() << " does not match dims "
       << DimensionsString(dimensions) << " (" << count
       << " control points); give one control point per lattice node.";
    return os.str();
  }
  for (Eigen::Index r = 0; r < count; ++r)
  {
    if (!points.row(r).allFinite())
    {
      os << "Control point " << r << " has a NaN or infinite coordinate.";
      return os.str();
    }
  }
  const int l = dimensions[0] - 1;
  const int m = dimensions[1] - 1;
  const int n = dimensions[2] - 1;
  auto flat = [&](int i, int j, int k) { return i + d0 * (j + d1 * k); };
  const Eigen::Vector3d o = points.row(0).transpose();
  Eigen::Matrix3d A;
  A.col(0) = points.row(flat(l, 0, 0)).transpose() - o;
  A.col(1) = points.row(flat(0, m, 0)).transpose() - o;
  A.col(2) = points.row(flat(0, 0, n)).transpose() - o;
  if (origin)
  {
    *origin = o;
  }
  if (axes)
  {
    *axes = A;
  }
  if (!SpansVolume(A))
  {
    os << "Degenerate frame (zero volume): the edges from control point 0 to control points "
       << flat(l, 0, 0) << " (S), " << flat(0, m, 0) << " (T) and " << flat(0, 0, n)
       << " (U) are coplanar or one is zero; the lattice must span a volume.";
    return os.str();
  }
  const double size =
    std::hypot(A.col(0).stableNorm(), A.col(1).stableNorm(), A.col(2).stableNorm());
  const double tolerance = RegularityTolerance * size;
  double worst = 0.0;
  Eigen::Index worstIndex = -1;
  int worstIjk[3] = { 0, 0, 0 };
  Eigen::Index off = 0;
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= m; ++j)
    {
      for (int i = 0; i <= l; ++i)
      {
        const Eigen::Vector3d local(
          static_cast<double>(i) / l, static_cast<double>(j) / m, static_cast<double>(k) / n);
        const Eigen::Index r = flat(i, j, k);
        const double dev = (points.row(r).transpose() - (o + A * local)).norm();
        if (dev > tolerance)
        {
          ++off;
          if (dev > worst)
          {
            worst = dev;
            worstIndex = r;
            worstIjk[0] = i;
            worstIjk[1] = j;
            worstIjk[2] = k;
          }
        }
      }
    }
  }
  if (worstIndex >= 0)
  {
    os << "Control point " << worstIndex << " (i = " << worstIjk[0] << ", j = " << worstIjk[1]
       << ", k = " << worstIjk[2] << ") is " << worst
       << " away from its regular position (tolerance " << tolerance << ", 1e-6 of the "
       << "lattice size " << size << ")";
    if (off > 1)
    {
      os << "; " << off << " of " << count << " control points are off";
    }
    os << ". The rest lattice must be a regular parallelepiped grid (frame read from the "
          "corners 0, "
       << flat(l, 0, 0) << ", " << flat(0, m, 0) << ", " << flat(0, 0, n)
       << "); reset it, and give the deformation as moved control points of that grid.";
    return os.str();
  }
  return std::string();
}

//------------------------------------------------------------------------------
LatticeManipulationResult LatticeDirectManipulation(const LatticeDeformation& lattice,
  const Eigen::MatrixX3d& constraints, const Eigen::MatrixX3d& targets,
  const Eigen::MatrixX3d* current)
{
  LatticeManipulationResult result;
  std::ostringstream os;
  const Eigen::Index q = constraints.rows();
  const Eigen::Index nc = lattice.GetNumberOfControlPoints();
  if (q == 0)
  {
    result.Message = "No constraint points: give at least one point and its target.";
    return result;
  }
  if (targets.rows() != q)
  {
    os << "Constraint count " << q << " does not match target count " << targets.rows()
       << "; give one target per constraint point.";
    result.Message = os.str();
    return result;
  }
  if (current && current->rows() != nc)
  {
    os << "The current displacements have " << current->rows() << " rows; the lattice has " << nc
       << " control points.";
    result.Message = os.str();
    return result;
  }
  if (!constraints.allFinite() || !targets.allFinite() || (current && !current->allFinite()))
  {
    result.Message = "A constraint point, target or current displacement is NaN or infinite.";
    return result;
  }
  // The solve is dense: Q x N doubles and O(Q N min(Q, N)) work. Refuse what would not fit
  // rather than exhaust the memory (64 M entries: 512 MiB).
  const double entries =
    static_cast<double>(q) * static_cast<double>(lattice.GetNumberOfControlPoints());
  if (entries > 64.0 * 1024 * 1024)
  {
    std::ostringstream os;
    os << q << " constraint points on a lattice of " << lattice.GetNumberOfControlPoints()
       << " control points make a dense system of " << entries
       << " entries, more than this direct solve handles (67108864); use fewer constraint "
          "points (a few per region you want to move) or a coarser lattice.";
    result.Message = os.str();
    return result;
  }
  const Eigen::SparseMatrix<double, Eigen::RowMajor> B = lattice.WeightMatrix(constraints);
  // Rows without influence: outside under Unchanged.
  Eigen::Index firstOutside = -1;
  Eigen::Index outside = 0;
  for (Eigen::Index r = 0; r < q; ++r)
  {
    if (B.row(r).nonZeros() == 0)
    {
      ++outside;
      if (firstOutside < 0)
      {
        firstOutside = r;
      }
    }
  }
  if (outside > 0)
  {
    os << "Constraint point " << firstOutside;
    if (outside > 1)
    {
      os << " (and " << outside - 1 << " more)";
    }
    os << " is outside the lattice, where with Outside = Unchanged the lattice has no "
          "influence, so it cannot be moved; pick points inside the lattice, enlarge the "
          "lattice, or use Outside = Continued.";
    result.Message = os.str();
    return result;
  }

  Eigen::MatrixX3d R = targets - constraints;
  if (current)
  {
    R -= B * (*current);
  }
  const Eigen::MatrixXd dense(B);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(RankTolerance);
  cod.compute(dense);
  Eigen::MatrixX3d D = cod.solve(R);
  if (current)
  {
    D += *current;
  }
  const Eigen::MatrixX3d error = B * D - (targets - constraints);
  const Eigen::VectorXd norms = error.rowwise().norm();
  result.RMSResidual = std::sqrt(norms.squaredNorm() / static_cast<double>(q));
  result.MaxResidual = norms.maxCoeff();
  result.Rank = cod.rank();
  result.ControlPoints = lattice.GetRestControlPoints() + D;
  result.Displacements = std::move(D);
  return result;
}

} // namespace deform
