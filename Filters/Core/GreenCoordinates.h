// Green coordinates of closed triangle cages.
//
// Y. Lipman, D. Levin and D. Cohen-Or, "Green Coordinates", SIGGRAPH 2008. From Green's
// third identity, a point eta inside an outward-oriented cage with vertices v_i and faces
// t_j (unit normals n_j) is
//
//     eta = sum_i phi_i(eta) v_i + sum_j psi_j(eta) n_j,
//
// where phi_i integrates the normal derivative of the 3D Green function against the hat
// function of v_i, and psi_j integrates the Green function over face t_j; both are closed
// forms (the paper's appendix, Algorithm 1 and GCTriInt, with the -sqrt(c) beta term of the
// paper's errata). The deformed point is
//
//     eta' = sum_i phi_i v'_i + sum_j psi_j s_j n'_j,
//
// with the deformed unit normals n'_j scaled by the face's stretch s_j (the paper's eq. 18):
// this makes the map quasi-conformal, and exactly a similarity when the cage moves by one.
//
// Outside the cage the integrals reproduce 0 instead of eta. The paper's extension (its
// section 4.2) continues the map across the face t_j the point is beyond: with
// eta = sum_{l<3} alpha_l v_{j,l} + alpha_4 n_j, phi_{j,l} += alpha_l and psi_j += alpha_4.
// It is continuous across t_j; we take t_j to be the nearest face, so the extension may jump
// where the nearest face changes, away from the cage.
//
// These are the one-point evaluation, Algorithm 1 of the paper; GreenCage evaluates many
// points at once (the bind), some 30x faster, by another closed form of the same integrals.
#ifndef deform_GreenCoordinates_h
#define deform_GreenCoordinates_h

#include <Eigen/Core>

#include <cstddef>

namespace deform
{
/**
 * Green coordinates of one point.
 *
 * vertices:  k x 3 cage vertex positions.
 * triangles: m x 3 vertex indices, closed, manifold and oriented outward (positive
 *            SignedVolume).
 * x:         the query point.
 * phi:       out, k vertex coordinates (resized).
 * psi:       out, m face coordinates (resized).
 * Returns whether x is inside the cage (by the winding number; points on the cage count as
 * inside). Outside points get the extension across their nearest face.
 *
 * Points on the cage (within 1e-6 of its size, also on edges and vertices) get the interior
 * limit, extrapolated from two points 1e-4 and 2e-4 of the size inside (error of order
 * 1e-8 of the size); a face whose plane holds x beside the face is evaluated as the mean of
 * both sides.
 */
bool GreenCoordinates(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  const Eigen::Vector3d& x, Eigen::VectorXd& phi, Eigen::VectorXd& psi);

/**
 * Green coordinates of one point, as GreenCoordinates gives them, and their gradients by
 * forward-mode differentiation of the same closed forms (the per-face terms evaluated on
 * dual numbers). Where they would miss a derivative (x on the cage, beside a face in its
 * plane, or projected onto the line of a face's edge, as grid-aligned data can be), the
 * gradients are central differences of GreenCoordinates with a step of 1e-5 of the size.
 * dphi: out, k x 3 (resized): row i is the gradient of phi_i at x.
 * dpsi: out, m x 3 (resized): row j is the gradient of psi_j at x.
 * Returns whether x is inside the cage.
 */
bool GreenCoordinatesAndGradients(const Eigen::MatrixX3d& vertices,
  const Eigen::MatrixX3i& triangles, const Eigen::Vector3d& x, Eigen::VectorXd& phi,
  Eigen::VectorXd& psi, Eigen::MatrixX3d& dphi, Eigen::MatrixX3d& dpsi);

/**
 * Adds the paper's exterior extension across `face` at x (its section 4.2, see above) to
 * phi (k values) and psi (m values): what GreenCoordinates does for a point outside the
 * cage, with `face` the nearest one. With `gradients` (nullable), adds the extension's
 * gradients too: `gradients` holds (k + m) x 3 values, column-major with `stride` (>= k + m)
 * between columns, phi's rows first.
 */
void AddGreenExtension(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles,
  Eigen::Index face, const Eigen::Vector3d& x, double* phi, double* psi, double* gradients,
  std::size_t stride);

/**
 * The stretch-scaled deformed normals s_j n'_j (m x 3) of the paper's eq. 18:
 * s_j = sqrt(|u'|^2 |v|^2 - 2 (u'.v')(u.v) + |v'|^2 |u|^2) / (sqrt(8) area(t_j)), with
 * u, v the rest face's edges from its first vertex and u', v' the deformed ones.
 */
Eigen::MatrixX3d GreenScaledNormals(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& deformed,
  const Eigen::MatrixX3i& triangles);
} // namespace deform

#endif
