#include "CellMeasures.h"

#include <cmath>
#include <limits>
#include <vector>

namespace deform
{
namespace
{
struct V3
{
  double x, y, z;
};
V3 At(const double* p, long long i)
{
  return { p[3 * i], p[3 * i + 1], p[3 * i + 2] };
}
V3 Sub(const V3& a, const V3& b)
{
  return { a.x - b.x, a.y - b.y, a.z - b.z };
}
V3 Cross(const V3& a, const V3& b)
{
  return { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
}
double Dot(const V3& a, const V3& b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3 Mean(const double* p, std::size_t n, const long long* ids)
{
  V3 m{ 0, 0, 0 };
  for (std::size_t i = 0; i < n; ++i)
  {
    const V3 q = At(p, ids ? ids[i] : static_cast<long long>(i));
    m.x += q.x;
    m.y += q.y;
    m.z += q.z;
  }
  return { m.x / n, m.y / n, m.z / n };
}
// Pieces smaller than this fraction of the largest piece at rest are degenerate there:
// their orientation says nothing.
constexpr double Degenerate = 1e-12;

// The points `ids` (or the first n) of `p`, relative to the first and divided by their
// largest coordinate difference L: the measures of cells at 1e-200 or 1e200 neither
// underflow nor overflow. Returns L (1 for coincident points).
double Normalize(const double* p, std::size_t n, const long long* ids, std::vector<double>& out)
{
  out.resize(3 * n);
  const V3 o = At(p, ids ? ids[0] : 0);
  double L = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const V3 q = Sub(At(p, ids ? ids[i] : static_cast<long long>(i)), o);
    out[3 * i] = q.x;
    out[3 * i + 1] = q.y;
    out[3 * i + 2] = q.z;
    L = std::fmax(L, std::fmax(std::fabs(q.x), std::fmax(std::fabs(q.y), std::fabs(q.z))));
  }
  if (!(L > 0) || !std::isfinite(L))
  {
    return 1.0;
  }
  for (double& v : out)
  {
    v /= L;
  }
  return L;
}

// The true measures and the ratio from those of the normalised cells: the ratio is
// (deformed / rest) (Ld / Lr)^dimension, kept finite (a cell blown up by 1e300 has the
// ratio 1.8e308, the largest double).
void Rescale(CellMeasure& m, double Lr, double Ld, int dimension)
{
  const bool measured = m.Rest != 0.0;
  double ratio = measured ? m.Deformed / m.Rest : 1.0;
  const double s = Ld / Lr;
  for (int k = 0; k < dimension && measured; ++k)
  {
    m.Rest *= Lr;
    m.Deformed *= Ld;
    ratio *= s;
  }
  if (std::isnan(ratio))
  {
    ratio = 0.0; // (0 times an overflowed scale: the cell collapsed)
  }
  const double largest = std::numeric_limits<double>::max();
  m.RatioValue = std::fmax(-largest, std::fmin(largest, ratio));
}
} // namespace

double CellMeasure::Ratio() const
{
  return this->RatioValue;
}

namespace
{
CellMeasure NormalizedPolyhedronMeasure(const double* rest, const double* deformed,
  std::size_t nPoints, std::size_t nFaces, const std::size_t* faceSizes,
  const long long* faceCorners)
{
  CellMeasure m;
  if (nPoints == 0 || nFaces == 0)
  {
    return m;
  }
  const V3 cr = Mean(rest, nPoints, nullptr), cd = Mean(deformed, nPoints, nullptr);
  // Two passes: the pieces' rest volumes first (for the degeneracy scale), then the signs.
  double largest = 0.0;
  for (int pass = 0; pass < 2; ++pass)
  {
    const long long* f = faceCorners;
    for (std::size_t face = 0; face < nFaces; f += faceSizes[face], ++face)
    {
      const std::size_t n = faceSizes[face];
      if (n < 3)
      {
        continue;
      }
      const V3 gr = Sub(Mean(rest, n, f), cr), gd = Sub(Mean(deformed, n, f), cd);
      for (std::size_t i = 0; i < n; ++i)
      {
        const long long a = f[i], b = f[(i + 1) % n];
        const double vr = Dot(gr, Cross(Sub(At(rest, a), cr), Sub(At(rest, b), cr))) / 6.0;
        if (pass == 0)
        {
          largest = std::fmax(largest, std::fabs(vr));
          continue;
        }
        const double vd = Dot(gd, Cross(Sub(At(deformed, a), cd), Sub(At(deformed, b), cd))) / 6.0;
        m.Rest += vr;
        m.Deformed += vd;
        if (std::fabs(vr) > Degenerate * largest && !(vr * vd > 0))
        {
          m.Folded = true;
        }
      }
    }
  }
  if (m.Rest != 0.0 && !(m.Deformed / m.Rest > 0))
  {
    m.Folded = true;
  }
  return m;
}

CellMeasure NormalizedPolygonMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners)
{
  CellMeasure m;
  if (n < 3)
  {
    return m;
  }
  const V3 gr = Mean(rest, n, corners), gd = Mean(deformed, n, corners);
  // The rest area vector (twice), the pieces' normal and the deformed one.
  V3 ar{ 0, 0, 0 }, ad{ 0, 0, 0 };
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const V3 t = Cross(Sub(At(rest, corners[i]), gr), Sub(At(rest, corners[(i + 1) % n]), gr));
    const V3 u =
      Cross(Sub(At(deformed, corners[i]), gd), Sub(At(deformed, corners[(i + 1) % n]), gd));
    ar = { ar.x + t.x, ar.y + t.y, ar.z + t.z };
    ad = { ad.x + u.x, ad.y + u.y, ad.z + u.z };
    largest = std::fmax(largest, std::sqrt(Dot(t, t)));
  }
  const double norm = std::sqrt(Dot(ar, ar));
  const double deformedNorm = std::sqrt(Dot(ad, ad));
  if (!(norm > 0))
  {
    return m; // degenerate at rest: no orientation to keep
  }
  // The area, signed by whether the normal kept its side; the pieces against their own
  // polygon's normal, at rest and deformed (a fold inside the polygon, at any rotation).
  m.Rest = 0.5 * norm;
  m.Deformed = 0.5 * (Dot(ad, ar) >= 0 ? deformedNorm : -deformedNorm);
  for (std::size_t i = 0; i < n; ++i)
  {
    const V3 t = Cross(Sub(At(rest, corners[i]), gr), Sub(At(rest, corners[(i + 1) % n]), gr));
    const V3 u =
      Cross(Sub(At(deformed, corners[i]), gd), Sub(At(deformed, corners[(i + 1) % n]), gd));
    const double sr = Dot(t, ar), sd = Dot(u, ad);
    if (std::sqrt(Dot(t, t)) > Degenerate * largest && !(sr * sd > 0))
    {
      m.Folded = true;
    }
  }
  if (!(m.Deformed > 0))
  {
    m.Folded = true;
  }
  return m;
}
} // namespace

CellMeasure PolyhedronMeasure(const double* rest, const double* deformed, std::size_t nPoints,
  std::size_t nFaces, const std::size_t* faceSizes, const long long* faceCorners)
{
  if (nPoints == 0)
  {
    return CellMeasure();
  }
  std::vector<double> r, d;
  const double Lr = Normalize(rest, nPoints, nullptr, r);
  const double Ld = Normalize(deformed, nPoints, nullptr, d);
  CellMeasure m =
    NormalizedPolyhedronMeasure(r.data(), d.data(), nPoints, nFaces, faceSizes, faceCorners);
  Rescale(m, Lr, Ld, 3);
  return m;
}

CellMeasure PolygonMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners)
{
  if (n == 0)
  {
    return CellMeasure();
  }
  std::vector<double> r, d;
  std::vector<long long> local(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    local[i] = static_cast<long long>(i);
  }
  const double Lr = Normalize(rest, n, corners, r);
  const double Ld = Normalize(deformed, n, corners, d);
  CellMeasure m = NormalizedPolygonMeasure(r.data(), d.data(), n, local.data());
  Rescale(m, Lr, Ld, 2);
  return m;
}

CellMeasure TriangleStripMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners)
{
  CellMeasure m;
  if (n < 3)
  {
    return m;
  }
  std::vector<double> r, d;
  const double Lr = Normalize(rest, n, corners, r);
  const double Ld = Normalize(deformed, n, corners, d);
  for (std::size_t i = 0; i + 2 < n; ++i)
  {
    const long long tri[3] = { static_cast<long long>(i),
      static_cast<long long>(i % 2 ? i + 2 : i + 1),
      static_cast<long long>(i % 2 ? i + 1 : i + 2) };
    const CellMeasure t = NormalizedPolygonMeasure(r.data(), d.data(), 3, tri);
    m.Rest += t.Rest;
    m.Deformed += t.Deformed;
    m.Folded = m.Folded || t.Folded;
  }
  if (!(m.Deformed > 0))
  {
    m.Folded = true;
  }
  Rescale(m, Lr, Ld, 2);
  return m;
}

CellMeasure PolylineMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners)
{
  CellMeasure m;
  if (n == 0)
  {
    return m;
  }
  std::vector<double> r, d;
  const double Lr = Normalize(rest, n, corners, r);
  const double Ld = Normalize(deformed, n, corners, d);
  for (std::size_t i = 0; i + 1 < n; ++i)
  {
    const V3 a = Sub(At(r.data(), i + 1), At(r.data(), i));
    const V3 b = Sub(At(d.data(), i + 1), At(d.data(), i));
    m.Rest += std::sqrt(Dot(a, a));
    m.Deformed += std::sqrt(Dot(b, b));
  }
  Rescale(m, Lr, Ld, 1);
  return m;
}
} // namespace deform
