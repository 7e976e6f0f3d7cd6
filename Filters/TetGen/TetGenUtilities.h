// Private helpers of Deform::Harmonic shared by HarmonicCoordinates and TetrahedralDomain:
// TetGen set-up and calls, a uniform grid over boxes, nearest points on triangles.
// Not installed.
#ifndef deform_TetGenUtilities_h
#define deform_TetGenUtilities_h

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <functional>
#include <string>
#include <vector>

class tetgenio;

namespace deform
{
namespace detail
{
using Box = Eigen::AlignedBox3d;

// A uniform grid over boxes: cell c lists Items[Start[c], Start[c + 1]).
struct BoxGrid
{
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d Spacing = Eigen::Vector3d::Ones();
  int Size[3] = { 0, 0, 0 };
  std::vector<int> Start;
  std::vector<int> Items;
};

/** The cell range [lo, hi] (per axis, clamped to the grid) that box b covers. */
void CellRange(const BoxGrid& grid, const Box& b, int lo[3], int hi[3]);

/** The index of the cell holding x, or -1 when x is outside the grid. */
int CellIndex(const Eigen::Vector3d& origin, const Eigen::Vector3d& spacing, const int size[3],
  const Eigen::Vector3d& x);

/**
 * A grid over `bounds` with about 1.5 boxes per cell; item i is listed in every cell its box
 * (empty boxes are skipped) overlaps.
 */
BoxGrid BuildBoxGrid(const std::vector<Box>& boxes, Box bounds);

/**
 * The point of triangle (a, b, c) nearest to p, as barycentric coordinates (non-negative,
 * summing to 1); returns the squared distance.
 */
double NearestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b, const Eigen::Vector3d& c, Eigen::Vector3d& bary);

/** Fills a TetGen PLC with the points and one triangle facet per triangle. */
void FillPLC(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& triangles, tetgenio& in);

/** TetGen's error code in words. */
std::string TetGenErrorText(int code);

/**
 * Runs TetGen with the given switches; returns "" or what went wrong ("TetGen could not
 * mesh <what>: ...").
 *
 * Note: TetGen 1.5.0 (Debian's libtet1.5) frees its mesh in terminatetetgen() before it
 * throws and then frees it again while the exception unwinds, so an error thrown from inside
 * the mesher crashes the process before it can be caught here. Callers therefore screen
 * their input (validation, and TetGen's own -d intersection check) so that TetGen is never
 * handed input it would reject; the catch clauses still serve later TetGen versions.
 */
std::string RunTetGen(
  const std::string& switches, tetgenio& in, tetgenio& out, const std::string& what = "the cage");

/**
 * The same, calling `keepGoing` during TetGen's Delaunay refinement (after its first 1024
 * quality checks, then at most every 0.2 s), from tetgenio::tetunsuitable: TetGen calls it
 * for the tetrahedra that pass its own volume and quality tests, and the answer is always
 * "suitable", so the mesh is unchanged. When keepGoing returns false the meshing stops and
 * "aborted" is returned; keepGoing is asked once more at the end. The steps before and
 * after the refinement (the Delaunay tetrahedralisation, the boundary recovery, the
 * splitting of encroached segments and faces, the -o/ optimisation) have no such hook.
 * Stopping leaks some of TetGen 1.5's work arrays, which its refinement frees only at its
 * end (Utilities/lsan.supp).
 */
std::string RunTetGen(const std::string& switches, tetgenio& in, tetgenio& out,
  const std::string& what, const std::function<bool()>& keepGoing);
} // namespace detail
} // namespace deform

#endif
