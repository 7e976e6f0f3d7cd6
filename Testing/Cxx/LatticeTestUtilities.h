// Helpers shared by the lattice filter tests (TestLatticeBuilderFilter,
// TestLatticeDirectManipulationFilter): point clouds from Eigen rows and back, the lattice
// frame read from a builder output's field arrays, a builder run, and the check for one
// error naming a word. Expected values stay independent of the filters.
#ifndef LatticeTestUtilities_h
#define LatticeTestUtilities_h

#include "LatticeDeformation.h"
#include "vtkLatticeBuilder.h"

#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"

#include <Eigen/Dense>

#include <cmath>
#include <string>
#include <vector>

namespace latticetest
{
using Mat = Eigen::MatrixX3d;

inline vtkSmartPointer<vtkPolyData> Cloud(const Mat& x)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    points->SetPoint(i, x(i, 0), x(i, 1), x(i, 2));
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  return cloud;
}

inline Mat PointsOf(vtkDataSet* ds)
{
  Mat x(ds->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < ds->GetNumberOfPoints(); ++i)
  {
    double p[3];
    ds->GetPoint(i, p);
    x.row(i) << p[0], p[1], p[2];
  }
  return x;
}

// Tuple t of a 3-component field array (NaN if missing).
inline Eigen::Vector3d FieldTuple(vtkDataSet* ds, const char* name, int t)
{
  vtkDataArray* a = ds->GetFieldData()->GetArray(name);
  if (!a || a->GetNumberOfComponents() != 3 || a->GetNumberOfTuples() <= t)
  {
    return Eigen::Vector3d::Constant(std::nan(""));
  }
  double v[3];
  a->GetTuple(t, v);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

inline Eigen::Matrix3d FieldAxes(vtkDataSet* ds)
{
  Eigen::Matrix3d A;
  for (int c = 0; c < 3; ++c)
  {
    A.col(c) = FieldTuple(ds, "LatticeAxes", c);
  }
  return A;
}

// The lattice parameters of a builder output, read from its field data.
inline deform::LatticeOptions ParametersOf(vtkStructuredGrid* grid)
{
  deform::LatticeOptions p;
  int dims[3];
  grid->GetDimensions(dims);
  p.Dimensions = { { dims[0], dims[1], dims[2] } };
  p.Origin = FieldTuple(grid, "LatticeOrigin", 0);
  p.Axes = FieldAxes(grid);
  return p;
}

// Runs `builder` on `input` and returns a copy of its output.
inline vtkSmartPointer<vtkStructuredGrid> Build(vtkDataObject* input, vtkLatticeBuilder* builder)
{
  builder->SetInputData(input);
  builder->Update();
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->ShallowCopy(builder->GetOutput());
  return out;
}

// Exactly one error, and it contains `word`.
inline bool Mentions(const std::vector<std::string>& errors, const std::string& word)
{
  return errors.size() == 1 && errors[0].find(word) != std::string::npos;
}
} // namespace latticetest

#endif
