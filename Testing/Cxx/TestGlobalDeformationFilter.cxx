// vtkGlobalDeformation: the VTK adapter of deform::GlobalDeformation.
#include "DeformTestUtilities.h"
#include "GlobalDeformation.h"
#include "vtkGlobalDeformation.h"

#include "vtkPolyData.h"
#include "vtkSphereSource.h"

#include <gtest/gtest.h>

TEST(GlobalDeformationFilter, TwistMatchesTheCoreMap)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->Update();
  vtkNew<vtkGlobalDeformation> filter;
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetRate(90);
  filter->Update();
  auto* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_EQ(out->GetNumberOfPoints(), sphere->GetOutput()->GetNumberOfPoints());

  deform::GlobalDeformationParameters p;
  p.Rate = 90;
  deform::GlobalDeformation map(p);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    double y[3];
    sphere->GetOutput()->GetPoint(i, x);
    out->GetPoint(i, y);
    const Eigen::Vector3d expected = map.Map(Eigen::Vector3d(x[0], x[1], x[2]));
    EXPECT_NEAR(y[0], expected[0], 1e-6);
    EXPECT_NEAR(y[1], expected[1], 1e-6);
    EXPECT_NEAR(y[2], expected[2], 1e-6);
  }
}
