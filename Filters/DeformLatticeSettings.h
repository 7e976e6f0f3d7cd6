// The lattice conventions shared by vtkLatticeDeformation and vtkLatticeDirectManipulation
// (private header): a lattice's frame from its points and field data, the filters' basis
// properties as core parameters, and the field array that records them.
#ifndef DeformLatticeSettings_h
#define DeformLatticeSettings_h

#include "DeformEigenAdapters.h"
#include "LatticeDeformation.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkLatticeDeformation.h"
#include "vtkStructuredGrid.h"

#include <array>
#include <string>

namespace deform
{
// The filters' constants (vtkLatticeDirectManipulation takes vtkLatticeDeformation's) are the
// core's enumerators, so that SetLatticeBasis can cast them.
static_assert(vtkLatticeDeformation::BERNSTEIN == static_cast<int>(LatticeBasis::Bernstein) &&
    vtkLatticeDeformation::BSPLINE == static_cast<int>(LatticeBasis::BSpline) &&
    vtkLatticeDeformation::TRILINEAR == static_cast<int>(LatticeBasis::Trilinear),
  "lattice basis constants");
static_assert(vtkLatticeDeformation::UNCHANGED == static_cast<int>(LatticeOutside::Unchanged) &&
    vtkLatticeDeformation::CONTINUED == static_cast<int>(LatticeOutside::Continued),
  "lattice outside-policy constants");
static_assert(
  vtkLatticeDeformation::EXTRAPOLATED == static_cast<int>(LatticeBorder::Extrapolated) &&
    vtkLatticeDeformation::ZERO == static_cast<int>(LatticeBorder::Zero),
  "lattice B-spline border constants");

/**
 * Sets p.Dimensions, p.Origin and p.Axes from a rest lattice: from its field arrays
 * LatticeOrigin and LatticeAxes (S, T, U) when both are there, checked against the points,
 * else from the corner points; every point must sit on its regular position. `what` names
 * the lattice in the messages ("the lattice (port 1)"). Returns "" or a message.
 */
inline std::string ReadLatticeFrame(
  vtkStructuredGrid* grid, const std::string& what, LatticeOptions& p)
{
  int dims[3];
  grid->GetDimensions(dims);
  p.Dimensions = { { dims[0], dims[1], dims[2] } };
  Eigen::Vector3d origin;
  Eigen::Matrix3d axes;
  const std::string problem =
    ValidateLatticeFrame(PointsToEigen(grid), p.Dimensions, &origin, &axes);
  if (!problem.empty())
  {
    return what + " is not a regular parallelepiped grid: " + problem;
  }
  vtkDataArray* o = grid->GetFieldData()->GetArray("LatticeOrigin");
  vtkDataArray* a = grid->GetFieldData()->GetArray("LatticeAxes");
  if (o && a && o->GetNumberOfTuples() >= 1 && o->GetNumberOfComponents() == 3 &&
    a->GetNumberOfTuples() == 3 && a->GetNumberOfComponents() == 3)
  {
    Eigen::Vector3d fieldOrigin;
    Eigen::Matrix3d fieldAxes;
    o->GetTuple(0, fieldOrigin.data());
    for (int c = 0; c < 3; ++c)
    {
      double edge[3];
      a->GetTuple(c, edge);
      fieldAxes.col(c) = Eigen::Vector3d(edge[0], edge[1], edge[2]);
    }
    const double scale = axes.norm();
    if ((fieldOrigin - origin).norm() > 1e-6 * scale || (fieldAxes - axes).norm() > 1e-6 * scale)
    {
      return what +
        ": its LatticeOrigin/LatticeAxes field data do not match its points (was it "
        "transformed?); rebuild the lattice (Lattice Builder) or remove the field arrays.";
    }
    origin = fieldOrigin;
    axes = fieldAxes;
  }
  p.Origin = origin;
  p.Axes = axes;
  return std::string();
}

/**
 * The filters' basis properties (per axis basis 0 Bernstein, 1 B-spline, 2 trilinear;
 * B-spline degrees; border 0 extrapolated, 1 zero; outside 0 unchanged, 1 continued) into p.
 */
inline void SetLatticeBasis(
  const int basis[3], const int degree[3], int border, int outside, LatticeOptions& p)
{
  for (int c = 0; c < 3; ++c)
  {
    p.Basis[c] = static_cast<LatticeBasis>(basis[c]);
    p.Degree[c] = degree[c];
  }
  p.Border = static_cast<LatticeBorder>(border);
  p.Outside = static_cast<LatticeOutside>(outside);
}

/**
 * The tuple of the field array "LatticeBasisSettings" that records the settings a deformed
 * lattice was solved for: basis S T U, degree S T U, border, outside policy.
 */
inline std::array<int, 8> LatticeSettingsTuple(
  const int basis[3], const int degree[3], int border, int outside)
{
  return { { basis[0], basis[1], basis[2], degree[0], degree[1], degree[2], border, outside } };
}
} // namespace deform

#endif
