// Helpers shared by the skinning filter tests and the benchmark: a deep copy of a polydata,
// a closed cylinder along z, a two-bone skeleton along its axis, and smooth weights across
// the joint.
#ifndef SkinningTestUtilities_h
#define SkinningTestUtilities_h

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <string>

namespace deformtest
{
/** A deep copy of `p`. */
inline vtkSmartPointer<vtkPolyData> Copy(vtkPolyData* p)
{
  auto c = vtkSmartPointer<vtkPolyData>::New();
  c->DeepCopy(p);
  return c;
}

/**
 * A closed, outward-oriented triangulated cylinder of radius `radius` along z from 0 to
 * `length`: `rings` rings of `sectors` points, and one centre point on each cap.
 */
inline vtkSmartPointer<vtkPolyData> ClosedCylinder(
  double radius = 1.0, double length = 4.0, int rings = 81, int sectors = 64)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int r = 0; r < rings; ++r)
  {
    const double z = length * r / (rings - 1);
    for (int t = 0; t < sectors; ++t)
    {
      const double a = 2 * M_PI * t / sectors;
      points->InsertNextPoint(radius * std::cos(a), radius * std::sin(a), z);
    }
  }
  const vtkIdType bottom = points->InsertNextPoint(0, 0, 0);
  const vtkIdType top = points->InsertNextPoint(0, 0, length);
  vtkNew<vtkCellArray> triangles;
  auto id = [sectors](int r, int t) { return static_cast<vtkIdType>(r * sectors + (t % sectors)); };
  for (int r = 0; r + 1 < rings; ++r)
  {
    for (int t = 0; t < sectors; ++t)
    {
      const vtkIdType a[3] = { id(r, t), id(r, t + 1), id(r + 1, t + 1) };
      const vtkIdType b[3] = { id(r, t), id(r + 1, t + 1), id(r + 1, t) };
      triangles->InsertNextCell(3, a);
      triangles->InsertNextCell(3, b);
    }
  }
  for (int t = 0; t < sectors; ++t)
  {
    const vtkIdType a[3] = { bottom, id(0, t + 1), id(0, t) };
    const vtkIdType b[3] = { top, id(rings - 1, t), id(rings - 1, t + 1) };
    triangles->InsertNextCell(3, a);
    triangles->InsertNextCell(3, b);
  }
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(triangles);
  return mesh;
}

/** Joints (0,0,0), (0,0,length/2), (0,0,length); bones 0 and 1 as two 2-point lines. */
inline vtkSmartPointer<vtkPolyData> TwoBoneSkeleton(double length = 4.0)
{
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  points->InsertNextPoint(0, 0, length / 2);
  points->InsertNextPoint(0, 0, length);
  vtkNew<vtkCellArray> lines;
  const vtkIdType b0[2] = { 0, 1 };
  const vtkIdType b1[2] = { 1, 2 };
  lines->InsertNextCell(2, b0);
  lines->InsertNextCell(2, b1);
  auto skeleton = vtkSmartPointer<vtkPolyData>::New();
  skeleton->SetPoints(points);
  skeleton->SetLines(lines);
  return skeleton;
}

/**
 * Point array `SkinningWeights` (components "bone 0", "bone 1"): a logistic blend across
 * z = joint, of width `width`, w1 = 1 / (1 + exp(-(z - joint) / width)), w0 = 1 - w1.
 */
inline void AddJointWeights(vtkPolyData* mesh, double joint = 2.0, double width = 0.25)
{
  vtkNew<vtkDoubleArray> w;
  w->SetName("SkinningWeights");
  w->SetNumberOfComponents(2);
  w->SetComponentName(0, "bone 0");
  w->SetComponentName(1, "bone 1");
  w->SetNumberOfTuples(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double x[3];
    mesh->GetPoint(i, x);
    const double w1 = 1.0 / (1.0 + std::exp(-(x[2] - joint) / width));
    w->SetTuple2(i, 1 - w1, w1);
  }
  mesh->GetPointData()->AddArray(w);
}
} // namespace deformtest

#endif
