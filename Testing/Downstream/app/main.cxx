// Uses the installed Deform: the VTK filter and the VTK-free core, and checks one twist.
#include "GlobalDeformation.h"
#include "vtkGlobalDeformation.h"

#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"

#include <cmath>
#include <cstdio>

int main()
{
  vtkNew<vtkSphereSource> sphere;
  vtkNew<vtkGlobalDeformation> twist;
  twist->SetInputConnection(sphere->GetOutputPort());
  twist->SetRate(90);
  twist->Update();
  vtkPolyData* out = vtkPolyData::SafeDownCast(twist->GetOutput());
  if (!out || out->GetNumberOfPoints() != sphere->GetOutput()->GetNumberOfPoints())
  {
    std::printf("FAILED: no output\n");
    return 1;
  }
  // Twist about z by 90 degrees per unit: a point at height z turns by (pi / 2) z.
  double worst = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    double y[3];
    sphere->GetOutput()->GetPoint(i, x);
    out->GetPoint(i, y);
    const double a = M_PI / 2 * x[2];
    worst = std::fmax(worst, std::fabs(y[0] - (std::cos(a) * x[0] - std::sin(a) * x[1])));
    worst = std::fmax(worst, std::fabs(y[1] - (std::sin(a) * x[0] + std::cos(a) * x[1])));
  }
  deform::GlobalDeformationOptions p;
  p.Rate = 90;
  const Eigen::Vector3d q = deform::GlobalDeformation(p).Map(Eigen::Vector3d(1, 0, 1));
  std::printf(
    "downstream: max twist error %g, core maps (1,0,1) to (%g, %g, %g)\n", worst, q[0], q[1], q[2]);
  return worst < 1e-6 && std::fabs(q[0]) < 1e-12 && std::fabs(q[1] - 1) < 1e-12 ? 0 : 1;
}
