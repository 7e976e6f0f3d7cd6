// vtkSkeletonPose: forward kinematics against a chain composed by hand with vtkTransform
// (from a table of axis-angle rotations and from Euler angles), the BoneMatrix cell array,
// and the error messages.
#include "DeformTestUtilities.h"
#include "SkinningTestUtilities.h"
#include "vtkSkeletonPose.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkTransform.h"

#include <gtest/gtest.h>

#include <string>

using deformtest::Copy;
using deformtest::MessageObserver;

//------------------------------------------------------------------------------
TEST(SkeletonPose, ForwardKinematicsMatchesAChainComposedByHand)
{
  // A chain of three bones along x, joints 0..3, from a table of axis-angle rotations.
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 4; ++i)
  {
    points->InsertNextPoint(i, 0.1 * i * i, 0);
  }
  vtkNew<vtkCellArray> lines;
  // Deliberately not in chain order, and the middle bone written backwards.
  const vtkIdType c0[2] = { 2, 3 };
  const vtkIdType c1[2] = { 0, 1 };
  const vtkIdType c2[2] = { 2, 1 };
  lines->InsertNextCell(2, c0); // bone 0: joints 2-3 (the last in the chain)
  lines->InsertNextCell(2, c1); // bone 1: joints 0-1 (the root bone)
  lines->InsertNextCell(2, c2); // bone 2: joints 1-2
  vtkNew<vtkPolyData> skeleton;
  skeleton->SetPoints(points);
  skeleton->SetLines(lines);

  vtkNew<vtkTable> table;
  const char* columns[] = { "bone", "ax", "ay", "az", "angle" };
  for (const char* c : columns)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(c);
    table->AddColumn(a);
  }
  table->SetNumberOfRows(3);
  const double rows[3][5] = { { 1, 0, 0, 1, 30 }, { 2, 0, 1, 0, 45 }, { 0, 1, 0, 0, 60 } };
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 5; ++c)
    {
      table->SetValue(r, c, rows[r][c]);
    }
  }
  vtkNew<vtkSkeletonPose> pose;
  pose->SetInputData(0, skeleton);
  pose->SetInputData(1, table);
  pose->SetRootJoint(0);
  pose->Update();
  vtkPolyData* out = pose->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), 4);

  // By hand: G(root bone) = T(j0) R(z, 30) T(-j0); G(next) = G(root) T(j1) R(y, 45) T(-j1);
  // G(last) = G(next) T(j2) R(x, 60) T(-j2).
  auto about = [&](vtkTransform* t, int joint, double angle, double x, double y, double z)
  {
    double j[3];
    skeleton->GetPoint(joint, j);
    t->Translate(j);
    t->RotateWXYZ(angle, x, y, z);
    t->Translate(-j[0], -j[1], -j[2]);
  };
  vtkNew<vtkTransform> g1, g2, g0;
  about(g1, 0, 30, 0, 0, 1); // PreMultiply (the default): right to left as written
  g2->SetMatrix(g1->GetMatrix());
  about(g2, 1, 45, 0, 1, 0);
  g0->SetMatrix(g2->GetMatrix());
  about(g0, 2, 60, 1, 0, 0);
  double expected[4][3];
  skeleton->GetPoint(0, expected[0]);
  double x[3];
  skeleton->GetPoint(1, x);
  g1->TransformPoint(x, expected[1]);
  skeleton->GetPoint(2, x);
  g2->TransformPoint(x, expected[2]);
  skeleton->GetPoint(3, x);
  g0->TransformPoint(x, expected[3]);
  for (int i = 0; i < 4; ++i)
  {
    double p[3];
    out->GetPoint(i, p);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(p[c], expected[i][c], 1e-12) << "joint " << i;
    }
  }
  vtkDataArray* m = out->GetCellData()->GetArray("BoneMatrix");
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->GetNumberOfComponents(), 16);
  vtkTransform* byBone[3] = { g0, g1, g2 };
  for (int b = 0; b < 3; ++b)
  {
    for (int k = 0; k < 16; ++k)
    {
      EXPECT_NEAR(m->GetComponent(b, k), byBone[b]->GetMatrix()->GetElement(k / 4, k % 4), 1e-12);
    }
  }

  // Euler angles from the list, same result for single-axis rotations.
  vtkNew<vtkSkeletonPose> euler;
  euler->SetInputData(0, skeleton);
  euler->SetRotationMode(vtkSkeletonPose::EULER_XYZ);
  euler->AddBoneRotation(1, 0, 0, 30, 0);
  euler->AddBoneRotation(2, 0, 45, 0, 0);
  euler->AddBoneRotation(0, 60, 0, 0, 0);
  euler->Update();
  EXPECT_LT(deformtest::MaxPointDistance(euler->GetOutput(), out), 1e-12);

  // Errors: a cycle, and a root that is not a joint of a bone.
  MessageObserver* observer = MessageObserver::New();
  vtkNew<vtkSkeletonPose> bad;
  observer->Watch(bad);
  auto cyclic = Copy(skeleton);
  const vtkIdType c3[2] = { 3, 0 };
  cyclic->GetLines()->InsertNextCell(2, c3);
  bad->SetInputData(0, cyclic);
  bad->Update();
  ASSERT_EQ(observer->Errors.size(), 1u);
  EXPECT_NE(observer->Errors[0].find("cycle"), std::string::npos) << observer->Errors[0];
  EXPECT_EQ(bad->GetOutput()->GetNumberOfPoints(), 0);
  observer->Clear();
  bad->SetInputData(0, skeleton);
  bad->SetRootJoint(7);
  bad->Update();
  ASSERT_EQ(observer->Errors.size(), 1u);
  EXPECT_NE(observer->Errors[0].find("Root Joint 7"), std::string::npos) << observer->Errors[0];
  observer->Delete();
}
