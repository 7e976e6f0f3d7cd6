// Wire deformation: space curves that pull the space around them.
//
// K. Singh and E. Fiume, "Wires: a geometric deformation technique", SIGGRAPH 1998. A wire
// is a reference curve R, its deformed copy W (the same points moved), a dropoff radius r, a
// scale s and a fall-off f : [0, 1] -> [0, 1] (f(0) = 1, f(1) = 0, zero beyond). For a point
// p, let u be the parameter of the point of R closest to p and F = f(|p - R(u)| / r). The
// paper's three steps (section 3) are
//
//     scale:      p_s = R(u) + (1 + (s - 1) F) (p - R(u))
//     rotate:     p_r = R(u) + Rot(F theta)(p_s - R(u)),  theta: the angle taking R'(u) to W'(u),
//                 about the axis R'(u) x W'(u), times the wire's RotationAmount
//     translate:  p_w = p_r + F (W(u) - R(u)),
//
// and several wires i combine by the blend of section 3.2 with the localisation exponent m:
//
//     p' = p + sum_i dp_i |dp_i|^m / sum_i |dp_i|^m,   dp_i = p_w,i - p
//
// over the wires whose radius contains p (wires out of reach have dp_i = 0 and weight 0).
// m must be positive: then a wire's weight fades with its displacement at the edge of its
// reach, and the blend is continuous (m = 0, a plain average, would jump there). m = 1 is
// the default; small m tends to the average of the moving wires, large m lets the largest
// displacement win. Where every dp_i is zero, p stays.
//
// Curves are polylines. Their tangents are continuous: the tangent at a vertex is the mean
// of its two segments' directions, interpolated linearly along each segment. Two extensions:
// - Frame rotation (Rotation = Frame): the rotation at u is the one between the
//   rotation-minimising frames of R and W (double reflection, Wang et al., "Computation of
//   rotation minimizing frames", ACM TOG 2008), which also carries twist along the wire;
// - a per-point twist angle on W (radians), interpolated along the curve and times F,
//   turns the space about R'(u) before the wire's rotation carries it along (in every
//   rotation mode; angles beyond half a turn are kept). Frame rotation cannot see a roll
//   of the wire about its own axis (curves carry no roll): the twist array gives that.
// Closed wires (the last point on the first) average the tangents at the seam, and their
// frames are closed up by spreading the frames' holonomy along the arc length.
//
// WireReference does the bind: it drops zero-length segments, and finds for any point the
// closest point of every wire within its radius through a uniform grid of the segments'
// boxes inflated by their wire's radius (no scan of all segments). WireShape holds the
// deformed wires for one evaluation; Deform maps a point from its bound influences.
#ifndef deform_WireDeformation_h
#define deform_WireDeformation_h

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace deform
{
enum class WireFalloff
{
  Quartic = 0, // (1 - x^2)^2, the paper's smooth choice (C^1 at x = 1)
  Smooth = 1,  // 1 - 3 x^2 + 2 x^3 (C^1)
  Wendland = 2 // (1 - x)^4 (4 x + 1) (C^2)
};

enum class WireRotation
{
  None = 0,    // translation and scale only
  Tangent = 1, // the paper: the minimal rotation taking R'(u) to W'(u)
  Frame = 2    // the rotation between the rotation-minimising frames of R and W
};

/** f(x) of `falloff` for x >= 0 (0 for x >= 1). */
double WireFalloffValue(WireFalloff falloff, double x);

/** One wire near a point: the closest point of the wire is on `Segment` at parameter `T`. */
struct WireInfluence
{
  std::int64_t Segment = 0; // index into WireReference's segments (it names the wire too)
  double T = 0.0;           // 0 at the segment's first point, 1 at its second
  double Falloff = 0.0;     // F = f(d / r) > 0
};

/**
 * The reference curves R and their locator.
 *
 * Build takes `points` (n x 3), the `polylines` as lists of point indices (one wire each;
 * a polyline whose last index equals its first is closed), and one dropoff radius per wire.
 * Segments of zero length (coincident points) are dropped; the count is kept in
 * DroppedSegments. Returns "" or a message (no wires, a non-positive or non-finite radius
 * with its wire's index, a wire with no segment left).
 */
class WireReference
{
public:
  std::string Build(const Eigen::MatrixX3d& points,
    const std::vector<std::vector<Eigen::Index>>& polylines, const std::vector<double>& radii,
    WireFalloff falloff);

  /**
   * The wires within their radius of `x`, one influence per wire (its closest point), in
   * ascending wire order, appended to `out`.
   */
  void Query(const double x[3], std::vector<WireInfluence>& out) const;

  Eigen::Index NumberOfWires() const { return static_cast<Eigen::Index>(this->Radii.size()); }
  Eigen::Index NumberOfSegments() const
  {
    return static_cast<Eigen::Index>(this->SegmentWire.size());
  }
  Eigen::Index DroppedSegments() const { return this->Dropped; }

  // Per segment: its wire, its two point indices (into the points given to Build) and the
  // rest tangents at its ends (unit).
  std::vector<std::int32_t> SegmentWire;
  std::vector<Eigen::Index> SegmentPoints; // 2 per segment
  std::vector<double> Radii;               // per wire
  /** The kept segments of each wire, in curve order. */
  std::vector<std::vector<std::int32_t>> WireSegments;
  /** Whether each wire is closed. */
  std::vector<bool> WireClosed;
  Eigen::MatrixX3d Points;
  Eigen::MatrixX3d StartTangents, EndTangents; // per segment
  WireFalloff Falloff = WireFalloff::Quartic;

private:
  Eigen::Index Dropped = 0;
  // The uniform grid: cell c lists the segments in CellSegments[CellStart[c] .. CellStart[c+1]).
  Eigen::Vector3d GridOrigin = Eigen::Vector3d::Zero();
  double CellSize = 1.0;
  int Dims[3] = { 0, 0, 0 };
  std::vector<std::int64_t> CellStart;
  std::vector<std::int32_t> CellSegments;
};

/** Per-wire evaluation parameters. */
struct WireOptions
{
  double Scale = 1.0;          // s
  double RotationAmount = 1.0; // multiplies the rotation angle (0: no rotation)
};

/**
 * The deformed wires W for one evaluation: `points` has the reference's point count and
 * order; `twist` is empty or one angle (radians) per point. Prepare returns "" or a
 * message (parameters of the wrong size, non-finite values).
 */
class WireShape
{
public:
  std::string Prepare(const WireReference& reference, const Eigen::MatrixX3d& points,
    const std::vector<WireOptions>& parameters, const std::vector<double>& twist,
    WireRotation rotation);

  /** The displacement of wire `influence` at p (dp of the paper), added to nothing. */
  Eigen::Vector3d Displacement(
    const WireReference& reference, const WireInfluence& influence, const Eigen::Vector3d& p) const;

  /**
   * The deformed position of p from its influences (all wires within reach), blended with
   * exponent m > 0.
   */
  Eigen::Vector3d Deform(const WireReference& reference, const WireInfluence* influences,
    std::size_t count, double m, const Eigen::Vector3d& p) const;

  /**
   * Deform, with the Jacobian d p' / d p written row-major into `jacobian` (J(r, c) at
   * [3 r + c]). Exact (forward-mode differentiation of every step), with the closest-point
   * parameter differentiated too: t(p) = (p - a).e / |e|^2 on the influence's segment
   * (0 where t is clamped to a segment end), and F(p) = f(|p - R(t)| / r). The influences'
   * stored T and Falloff are not used: they are recomputed from p, so p must be the point
   * they were found for (or any point whose closest points lie on the same segments).
   */
  Eigen::Vector3d DeformWithJacobian(const WireReference& reference,
    const WireInfluence* influences, std::size_t count, double m, const Eigen::Vector3d& p,
    double jacobian[9]) const;

private:
  // Displacement for a closest point at parameter t of segment s with fall-off f; T is
  // double, or a value with its derivatives (DeformWithJacobian).
  template <typename T>
  Eigen::Matrix<T, 3, 1> DisplacementAt(const WireReference& reference, std::int64_t s, const T& t,
    const T& f, const Eigen::Matrix<T, 3, 1>& p) const;

  Eigen::MatrixX3d Points;
  std::vector<WireOptions> Parameters;
  std::vector<double> Twist;
  WireRotation Rotation = WireRotation::Tangent;
  Eigen::MatrixX3d StartTangents, EndTangents; // of W, per segment
  // Frame mode (and twist): the rotation taking R's frame to W's at each segment end.
  std::vector<Eigen::Vector4d> StartRotations, EndRotations; // quaternions (x, y, z, w)
};
} // namespace deform

#endif
