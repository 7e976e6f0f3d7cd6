// Deform: VTK-free global deformations (twist, bend, taper) after Barr 1984.
#ifndef deform_GlobalDeformation_h
#define deform_GlobalDeformation_h

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <string>

namespace deform
{

/// Which of Barr's global deformations to apply.
enum class GlobalDeformationMode
{
  Twist = 0,
  Bend = 1,
  Taper = 2
};

/// Parameters of a global deformation. All lengths are in the units of the
/// input points; all positions are in world coordinates.
struct GlobalDeformationOptions
{
  /// Deformation to apply.
  GlobalDeformationMode Mode = GlobalDeformationMode::Twist;
  /// A point on the deformation axis (the "centre" of the deformation: t = 0 here).
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();
  /// Direction of the deformation axis; any non-zero length, normalised internally.
  Eigen::Vector3d Axis = Eigen::Vector3d::UnitZ();
  /// Bend mode: direction toward which the axis curves. Its component along
  /// Axis is removed internally, so it only needs to be non-parallel to Axis.
  /// Ignored by Twist and Taper (which are rotationally symmetric about the axis).
  Eigen::Vector3d BendDirection = Eigen::Vector3d::UnitX();
  /// Twist: rotation angle in degrees per unit length along the axis.
  /// Bend:  curvature in degrees per unit length of axis (k = Rate*pi/180,
  ///        radius of curvature 1/k).
  /// Taper: relative change of the cross-section scale per unit length
  ///        (scale s = 1 + Rate*t).
  double Rate = 0.0;
  /// Deformed region along the axis, as signed distance from Origin
  /// (t in [RangeMin, RangeMax]). Outside it the deformation continues rigidly
  /// (Twist, Bend) or with constant scale (Taper). May be infinite.
  double RangeMin = -std::numeric_limits<double>::infinity();
  double RangeMax = +std::numeric_limits<double>::infinity();
};

/// Barr's global deformations, A. H. Barr, "Global and local deformations of
/// solid primitives", SIGGRAPH '84, Computer Graphics 18(3):21-30, 1984.
///
/// An orthonormal right-handed frame (a, b, c) is built from the parameters:
///   a = Axis / |Axis|,
///   b = normalize(BendDirection - (BendDirection . a) a)   (for Twist/Taper any
///       unit vector orthogonal to a if BendDirection is degenerate),
///   c = a x b.
/// A point x has local coordinates d = x - Origin, t = d.a, u = d.b, v = d.c and
/// t' = clamp(t, RangeMin, RangeMax). The output is Origin + T a + U b + V c with
///
///   Twist (right-handed rotation about the axis line, theta = Rate*pi/180 * t'):
///     T = t,  U = cos(theta) u - sin(theta) v,  V = sin(theta) u + cos(theta) v
///     det J = 1.
///   Taper (s = 1 + Rate * t'):
///     T = t,  U = s u,  V = s v                               det J = s^2.
///   Bend (Barr's bend with y0 = 0, ymin = RangeMin, ymax = RangeMax, bending in
///   the (a, b) plane toward b; k = Rate*pi/180, theta = k t', C = cos(theta),
///   S = sin(theta)):
///     T = -S (u - 1/k)          [ + C (t - RangeMin) if t < RangeMin ]
///                               [ + C (t - RangeMax) if t > RangeMax ]
///     U =  C (u - 1/k) + 1/k    [ + S (t - RangeMin) if t < RangeMin ]
///                               [ + S (t - RangeMax) if t > RangeMax ]
///     V = v
///   The axis becomes a circular arc of curvature k tangent to a at Origin with
///   centre Origin + b/k; a point at offset u toward b stays at offset u from the
///   arc along its normal; outside the range the axis continues along the end
///   tangents. det J = 1 - k u inside the range, 1 outside.
///   It is evaluated as T = t' sinc(theta) - S u, U = C u + t' (1 - C)/theta
///   (with half-angle forms), which is stable for k -> 0.
///
/// Outside the range the angle/scale is constant, so dtheta/dt = 0 (ds/dt = 0)
/// there. At exactly t == RangeMin or t == RangeMax the Jacobian is the one-sided
/// value from inside the range. Rate == 0 gives exactly the identity (bitwise)
/// in every mode.
///
/// The object is immutable after construction and safe to use from several
/// threads at once.
class GlobalDeformation
{
public:
  /// Checks parameters.
  ///
  /// Inputs:
  ///   p  parameters to check
  /// Returns:
  ///   an empty string if p is valid, otherwise one sentence saying what is
  ///   wrong and how to fix it. Invalid are: an unknown Mode; non-finite Origin,
  ///   Axis, BendDirection or Rate; NaN range bounds, RangeMin == +inf or
  ///   RangeMax == -inf; a zero Axis; RangeMin > RangeMax; and in Bend mode a
  ///   zero BendDirection or one parallel to Axis (within about 1e-6 rad).
  static std::string Validate(const GlobalDeformationOptions& p);

  /// Builds the deformation (orthonormal frame and precomputed constants).
  ///
  /// Inputs:
  ///   p  parameters; precondition: Validate(p).empty() (checked by assert)
  explicit GlobalDeformation(const GlobalDeformationOptions& p);

  /// Maps one point.
  ///
  /// Inputs:
  ///   x  3-vector, point in world coordinates
  /// Outputs:
  ///   J  optional (nullptr to skip) 3x3 Jacobian d(out)/d(x), J(r,c) = d out_r / d x_c
  /// Returns:
  ///   3-vector, the deformed point
  Eigen::Vector3d Map(const Eigen::Vector3d& x, Eigen::Matrix3d* J = nullptr) const;

  /// Maps many points.
  ///
  /// Inputs:
  ///   n   number of points
  ///   in  n*3 doubles, xyz interleaved (point i at in[3*i + 0..2])
  /// Outputs:
  ///   out         n*3 doubles, deformed points, same layout; out == in is allowed
  ///               (other partial overlaps are not)
  ///   jacobians   nullptr, or n*9 doubles receiving the per-point Jacobian
  ///               row-major: J(r,c) at jacobians[9*i + 3*r + c]
  void MapPoints(std::size_t n, const double* in, double* out, double* jacobians) const;

  /// Returns the parameters given to the constructor (unnormalised).
  const GlobalDeformationOptions& GetParameters() const;

private:
  template <int ModeId, bool WithJacobian>
  void Kernel(std::size_t n, const double* in, double* out, double* jacobians) const;

  GlobalDeformationOptions Parameters;

  // Precomputed constants.
  Eigen::Vector3d O;  // Origin
  Eigen::Vector3d A;  // unit axis
  Eigen::Vector3d B;  // unit, orthogonal to A (bend direction)
  Eigen::Vector3d C;  // A x B
  double K = 0.0;     // twist/bend: radians per unit length; taper: Rate
  double HalfK = 0.0; // K / 2 (twist/bend)
  double TMin = 0.0;
  double TMax = 0.0;
  bool Identity = true; // Rate == 0
};

} // namespace deform

#endif
