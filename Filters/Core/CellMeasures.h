// Signed measures of one cell at rest and deformed, for the cell-quality guard of mesh
// morphing: the deformed over rest volume (3D) or area (2D) ratio, and whether the cell
// folded.
//
// A 3D cell is split into the tetrahedra (cell centroid, face centroid, edge) of each face
// (24 for a hexahedron), whose signed volumes sum, by the divergence theorem, to the
// volume enclosed by its faces (planar or not) when the faces are consistently oriented
// (either way: the ratio of the two sums does not depend on that). A 2D cell is split into
// the triangles (centroid, edge); its area is the length of its area vector (Newell),
// negative when that vector turned against its rest direction, so a flipped polygon of a
// planar 2D mesh (the mesh-morphing case) has a negative ratio. A cell of a surface in 3D
// that turns by more than 90 degrees reads as flipped too (a single polygon in space has
// no orientation of its own to keep); a fold inside a polygon is found at any rotation. The cell
// folded when the ratio is at most 0, or when any piece that is not degenerate at rest has changed
// orientation: a hexahedron with one corner pushed through the opposite face folds with a positive
// total volume.
#ifndef deform_CellMeasures_h
#define deform_CellMeasures_h

#include <cstddef>

namespace deform
{
struct CellMeasure
{
  double Rest = 0.0;     // signed volume or area at rest
  double Deformed = 0.0; // the same, deformed
  bool Folded = false;   // a piece changed orientation (see above), or Deformed / Rest <= 0
  double RatioValue = 1.0;
  /**
   * Deformed / Rest, computed on the cell scaled to unit size (so no overflow for cells
   * at 1e200, and a finite value, at most the largest double); 1 for a cell of zero rest
   * measure.
   */
  double Ratio() const;
};

/**
 * A polyhedron with `nFaces` faces. `rest`, `deformed`: the cell's points, 3 doubles each.
 * `faceSizes[f]`: the number of corners of face f; `faceCorners`: the corners of all faces
 * in turn (indices into the points), each face in cyclic order.
 */
CellMeasure PolyhedronMeasure(const double* rest, const double* deformed, std::size_t nPoints,
  std::size_t nFaces, const std::size_t* faceSizes, const long long* faceCorners);

/**
 * A polygon of `n` corners in cyclic order (`corners` indexes into `rest` and `deformed`,
 * 3 doubles per point).
 */
CellMeasure PolygonMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners);

/**
 * A triangle strip through `corners` (n >= 3; every other triangle wound the other way):
 * the sum of its triangles' areas, folded if any triangle is.
 */
CellMeasure TriangleStripMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners);

/** The length of a polyline through `corners`, at rest and deformed (never folded). */
CellMeasure PolylineMeasure(
  const double* rest, const double* deformed, std::size_t n, const long long* corners);
} // namespace deform

#endif
