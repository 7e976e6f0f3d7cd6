// Skinning: linear blend skinning (LBS), dual-quaternion skinning (DQS) and a per-point
// blend of the two, over sparse per-point handle weights; and the per-handle transforms
// the skinning filter needs (bone motions, Kabsch rigid and least-squares affine fits).
//
// References:
// - LBS: x' = sum_j w_j (A_j x + t_j) (Magnenat-Thalmann, Laperrière & Thalmann 1988;
//   the lecture's "linear blend skinning" slide).
// - DQS: L. Kavan, S. Collins, J. Žára and C. O'Sullivan, "Skinning with Dual
//   Quaternions", I3D 2007 (and the TOG 2008 version "Geometric Skinning with
//   Approximate Dual Quaternion Blending"). Each rigid transform (R_j, t_j) becomes the
//   unit dual quaternion q_j = q0_j + eps qe_j with q0_j the rotation quaternion and
//   qe_j = 1/2 (0, t_j) q0_j (paper eq. 2 / section 3). The blend is DLB (eq. 5):
//   b = sum_j s_j w_j q_j, normalised by |b0|, with the antipodality sign fix
//   s_j = sign(q0_pivot . q0_j) against the pivot handle (the point's largest weight),
//   so that q and -q (the same rotation, e.g. 350 and -10 degrees) blend alike.
//   The normalised b gives back R (from b0) and t = 2 (be b0*).vec.
// - Scale and shear (a non-rigid A_j): DQS blends rigid motions only. Following the
//   paper's suggestion for non-rigid joints (TOG 2008, section 4.2, "scale/shear"), each
//   A_j is split by the polar decomposition A_j = R_j S_j (R_j a rotation, S_j = R_j^T A_j,
//   symmetric positive definite when A_j keeps orientation), the S_j are blended linearly,
//   S = sum_j w_j S_j, and applied first (about the world origin), then the dual
//   quaternion blend of the rigid parts (R_j, t_j): x' = DQB(R_j, t_j)(S x). A single
//   handle (one weight 1) is then reproduced exactly, scale included; with rigid
//   transforms S = I and this is plain DQS.
// - Kabsch: W. Kabsch, "A solution for the best rotation to relate two sets of vectors",
//   Acta Cryst. 1976, with the reflection fix d = sign(det(V U^T)) (Umeyama 1991).
//
// Weights are expected to be a partition of unity (sum_j w_j = 1, what the weights
// filter produces). LBS takes them as they are; DQS normalises the blended quaternion, so
// where the weights do not sum to one the two differ even for pure translations.
#ifndef deform_Skinning_h
#define deform_Skinning_h

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace deform
{
/** An affine map x' = A x + t. */
struct AffineMap
{
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return A * x + t; }
  /** From a row-major 4x4 matrix (the last row is ignored). */
  static AffineMap FromRowMajor4x4(const double* m);
};

enum class SkinningMethod
{
  Linear = 0,
  DualQuaternion = 1,
  Blended = 2
};

/**
 * Per-point sparse weights (compressed rows): point i's influences are
 * Index[Start[i] .. Start[i+1]-1] (handle indices) with Value[...] (weights).
 */
struct SparseSkinningWeights
{
  int NumberOfHandles = 0;
  std::vector<std::int64_t> Start{ 0 };
  std::vector<std::int32_t> Index;
  std::vector<double> Value;
  /** The largest number of influences of any point. */
  int MaximumInfluences = 0;

  std::int64_t NumberOfPoints() const { return static_cast<std::int64_t>(Start.size()) - 1; }
  std::int64_t NumberOfNonZeros() const { return static_cast<std::int64_t>(Index.size()); }
  /** Append one point from its dense row `w` (NumberOfHandles values): keeps |w_j| > threshold. */
  void AppendDenseRow(const double* w, double threshold = 0.0);
  void Clear(int handles);
};

/**
 * The handle transforms in the forms the inner loops use (struct of arrays, one entry per
 * handle): the 3x4 LBS matrices, the unit dual quaternions of the rigid parts and the
 * non-rigid parts S_j (see the file comment).
 */
class SkinningTransforms
{
public:
  /**
   * Set the handle maps. Returns "" or a warning text (not an error): a map whose linear
   * part reflects (det A < 0) or is singular cannot be written as rotation times a
   * positive-definite stretch; DQS then uses R_j from the polar decomposition with the
   * reflection put into S_j.
   */
  std::string Set(const std::vector<AffineMap>& maps);
  int NumberOfHandles() const { return static_cast<int>(this->Linear.size() / 12); }
  /** Whether every S_j is the identity (to 1e-12): DQS then skips the stretch blend. */
  bool Rigid() const { return this->AllRigid; }

  std::vector<double> Linear;  // 12 per handle: row-major 3x4 [A | t]
  std::vector<double> Dual;    // 8 per handle: q0 (w, x, y, z), qe (w, x, y, z)
  std::vector<double> Stretch; // 9 per handle: row-major S_j
  bool AllRigid = true;
};

/**
 * Skin one point. `x`: rest position (3). `count`, `index`, `weight`: its influences.
 * `alpha`: 0 = LBS, 1 = DQS, in between the per-point blend (used by Blended; Linear and
 * DualQuaternion ignore it). `out`: 3 values; `jacobian`: null or 9 values, row-major,
 * the blended linear part (sum_j w_j A_j for LBS; R_b S for DQS; their alpha blend),
 * with the weight gradients neglected, as is standard for skinning. A point without
 * influences stays where it is (J = I).
 */
void SkinPoint(const SkinningTransforms& transforms, SkinningMethod method, double alpha,
  const double* x, int count, const std::int32_t* index, const double* weight, double* out,
  double* jacobian);

/**
 * Skin points first .. first + n - 1 of `weights`, positions `in` (n x 3), into `out`
 * (n x 3) and optionally `jacobians` (n x 9). `alpha`: null, or per-point blend values
 * indexed like the weights (only read by Blended); `defaultAlpha` otherwise.
 */
void SkinPoints(const SkinningTransforms& transforms, const SparseSkinningWeights& weights,
  SkinningMethod method, const double* alpha, double defaultAlpha, std::int64_t first,
  std::int64_t n, const double* in, double* out, double* jacobians);

/** Unit quaternion (w, x, y, z) of a rotation matrix, with w >= 0. */
Eigen::Vector4d QuaternionFromRotation(const Eigen::Matrix3d& R);
/** Rotation matrix of a unit quaternion (w, x, y, z). */
Eigen::Matrix3d RotationFromQuaternion(const Eigen::Vector4d& q);
/** Rotation by `angle` radians about the unit `axis` (Rodrigues). */
Eigen::Matrix3d AxisAngleRotation(const Eigen::Vector3d& axis, double angle);
/** The rotation of least angle taking unit vector `from` to unit vector `to`. */
Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

/**
 * The polar decomposition A = R S with R a rotation (det +1) and S = R^T A (symmetric
 * positive semi-definite when det A >= 0). From the SVD A = U Sigma V^T: R = U D V^T with
 * D = diag(1, 1, sign det(U V^T)).
 */
void PolarDecomposition(const Eigen::Matrix3d& A, Eigen::Matrix3d& R, Eigen::Matrix3d& S);

/**
 * The rigid motion of a bone: the rotation of minimal angle taking the rest axis
 * (b - a) to the posed axis (b' - a'), followed by a roll of `roll` radians about the
 * posed axis, pivoting about the rest joint a, which goes to a':
 * x' = Rroll Rmin (x - a) + a'. The bone's length change is ignored (the motion is rigid).
 * `a`, `b`: rest joints; `pa`, `pb`: posed joints (distinct points are the caller's job).
 */
AffineMap BoneMotion(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& pa,
  const Eigen::Vector3d& pb, double roll = 0.0);

/**
 * Best rigid motion (Kabsch, with the reflection fix) taking the rows of `rest` (k x 3) to
 * those of `posed`, about their centroids, in the least-squares sense. With one point, a
 * translation; with two, the rotation is the least one the SVD gives (the roll about the
 * line through them is not determined).
 */
AffineMap FitRigid(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& posed);

/**
 * Best affine map (least squares) taking the rows of `rest` to those of `posed`. Needs the
 * rest points to span 3D (at least 4, not coplanar): returns false (and leaves `map`
 * unchanged) when the centred rest points have rank < 3 (singular value below 1e-9 of the
 * largest).
 */
bool FitAffine(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& posed, AffineMap& map);

/**
 * A cage vertex's map from its one-ring: the linear part fitted to the edge vectors
 * (ring_k - v) -> (ring'_k - v'), and the translation chosen so that v goes exactly to v'.
 * Rigid: Kabsch on the edges plus the vertex normals (area-weighted, scaled to the mean
 * edge length), which make it well-posed on a flat one-ring. Affine: least squares on
 * the edges where they span 3D (then an affine motion of the cage is reproduced exactly),
 * else with the normal pair added; if that is still rank-deficient, the rigid fit.
 * `v`, `pv`: the vertex rest/posed. `ring`, `pring`: the neighbours. `normal`, `pnormal`:
 * rest/posed vertex normals (any length; zero to leave them out).
 */
AffineMap FitOneRing(const Eigen::Vector3d& v, const Eigen::Vector3d& pv,
  const Eigen::MatrixX3d& ring, const Eigen::MatrixX3d& pring, const Eigen::Vector3d& normal,
  const Eigen::Vector3d& pnormal, bool affine);
} // namespace deform

#endif
