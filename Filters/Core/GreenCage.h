// Green coordinates of many points at once: a closed triangle cage prepared for the bind.
//
// The coordinates are those of GreenCoordinates (Lipman, Levin and Cohen-Or, "Green
// Coordinates", SIGGRAPH 2008; see GreenCoordinates.h), evaluated by a different closed form
// of the same integrals, one that shares its transcendental calls across faces. For a face
// t with unit normal n, corners x_i (a_i = x_i - eta), edges e (unit outward in-plane normals
// m_e, first corner x_e) and the hat functions lambda_i (constant in-plane gradients g_i):
//
//   h       = n . a_1                                   (eta's height below the face)
//   Omega_t = 2 atan2(a_1 . (a_2 x a_3), r_1 r_2 r_3 + (a_1.a_2) r_3 + (a_1.a_3) r_2
//                     + (a_2.a_3) r_1)                  (signed solid angle, Van Oosterom
//                                                        and Strackee 1983)
//   L_e     = log((r_s + r_t + l_e) / (r_s + r_t - l_e)) (the integral of 1/r along edge e)
//
//   psi_t   = 1/(4 pi) int_t 1/r     = 1/(4 pi) (sum_e (a_e . m_e) L_e - h Omega_t)
//   phi_i  += 1/(4 pi) int_t lambda_i h/r^3
//           = 1/(4 pi) (lambda_i(eta') Omega_t - h sum_e (g_i . m_e) L_e),
//
// eta' being eta's projection on the face's plane. Both follow from the divergence theorem
// in the face's plane: div(rho / r) = 1/r + h^2/r^3 and grad(1/r) = -rho/r^3, with rho the
// in-plane offset from eta'. (The same identities give the boundary element method's
// potentials of linearly varying triangles.) So a point costs one square root per cage
// vertex, one logarithm per edge (shared by its two faces) and one atan2 per face, against
// six GCTriInt calls per face (each an atan2, two atan and a log) of Algorithm 1.
//
// Points are evaluated 8 at a time, each step a loop over the 8 points that the compiler
// vectorises (AVX2 where the CPU has it). Points within 1e-6 of the cage's size of a face's
// plane (on the cage, or beside a face in its plane, where GreenCoordinates takes its
// special cases) are evaluated one by one by GreenCoordinates; outside points get its
// extension across the nearest face.
#ifndef deform_GreenCage_h
#define deform_GreenCage_h

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace deform
{
/**
 * A closed, outward-oriented triangle cage prepared for Green coordinates of many points.
 * Evaluation is const and thread-safe.
 */
class GreenCage
{
public:
  GreenCage() = default;
  /**
   * vertices:  k x 3 cage vertex positions.
   * triangles: m x 3 vertex indices, closed, manifold, oriented outward and without
   *            degenerate (zero-area) faces: the callers reject those.
   */
  GreenCage(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles);

  /**
   * Green coordinates of many points, as GreenCoordinates gives them (to rounding: about
   * 1e-12 relative to the largest coordinate, more for points far outside).
   * points:       count x 3 query points, row-major (x0 y0 z0 x1 y1 z1 ...).
   * coordinates:  out, count x (k + m), row-major: point p's phi (k values) then psi
   *               (m values) at coordinates + p * (k + m).
   * inside:       out, count flags (nullable): whether the point is inside the cage (by
   *               the winding number; on the cage counts as inside). A non-finite point
   *               gets non-finite coordinates (callers reject such input).
   */
  void Coordinates(
    const double* points, std::size_t count, double* coordinates, bool* inside) const;

  /**
   * The coordinates as Coordinates gives them, and their gradients: the closed forms
   * differentiated by hand (grad Omega is Biot and Savart's sum over the face's edges), as
   * GreenCoordinatesAndGradients gives them to rounding, except where that one takes finite
   * differences (x projected onto the line of a face's edge: exact here). Points within
   * 1e-6 of the cage's size of a face's plane are evaluated one by one by it.
   * points:      count x 3, row-major.
   * coordinates: out, count x (k + m), row-major, as for Coordinates.
   * gradients:   out, count blocks of (k + m) x 3, column-major each: the derivative of
   *              coefficient j (phi, then psi) of point p along x_c at
   *              gradients[p * 3 (k + m) + c (k + m) + j] (an Eigen::MatrixX3d's layout).
   * inside:      out, count flags (nullable), as for Coordinates.
   */
  void CoordinatesAndGradients(const double* points, std::size_t count, double* coordinates,
    double* gradients, bool* inside) const;

  Eigen::Index NumberOfVertices() const { return this->Vertices.rows(); }
  Eigen::Index NumberOfTriangles() const { return this->Triangles.rows(); }

private:
  // Both public evaluations: the gradients too where `gradients` is not null.
  void Evaluate(const double* points, std::size_t count, double* coordinates, double* gradients,
    bool* inside) const;

  Eigen::MatrixX3d Vertices;
  Eigen::MatrixX3i Triangles;
  Eigen::MatrixX2i Edges;         // E x 2 vertex indices
  Eigen::VectorXd EdgeLengths;    // E
  Eigen::MatrixX3i TriangleEdges; // m x 3: edge l runs from corner l to corner l + 1
  // m x 33, row-major (a face's constants together): n (3), m_e (3 x 3, edge-major),
  // g_i (3 x 3, corner-major), g_i . m_e (9, corner-major), and per edge +1 where the face
  // runs along it as Edges stores it, else -1 (3).
  std::vector<double> Faces;
  double Tolerance = 0.0; // 1e-6 of the cage's size
};
} // namespace deform

#endif
