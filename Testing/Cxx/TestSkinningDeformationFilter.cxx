// vtkSkinningDeformation: the twisted cylinder (LBS candy-wrapper vs DQS volume), VTK's
// vtkWeightedTransformFilter on the same weights and transforms, rigid and affine
// invariants for every handle type, and the error messages. vtkSkeletonPose's forward
// kinematics are tested in TestSkeletonPoseFilter.cxx.
#include "DeformTestUtilities.h"
#include "SkinningTestUtilities.h"
#include "vtkSkeletonPose.h"
#include "vtkSkinningDeformation.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkMassProperties.h"
#include "vtkMatrix4x4.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkSphereSource.h"
#include "vtkTransform.h"
#include "vtkWeightedTransformFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

using deformtest::Copy;
using deformtest::MessageObserver;

namespace
{
double Volume(vtkPolyData* mesh)
{
  vtkNew<vtkMassProperties> mass;
  mass->SetInputData(mesh);
  mass->Update();
  return mass->GetVolume();
}

vtkSmartPointer<vtkPolyData> Skin(vtkPolyData* mesh, vtkPolyData* rest, vtkPolyData* posed,
  int method, MessageObserver* observer = nullptr,
  const std::function<void(vtkSkinningDeformation*)>& setup = nullptr)
{
  vtkNew<vtkSkinningDeformation> skin;
  if (observer)
  {
    observer->Watch(skin);
  }
  skin->SetInputData(0, mesh);
  skin->SetInputData(1, rest);
  skin->SetInputData(2, posed);
  skin->SetMethod(method);
  if (setup)
  {
    setup(skin);
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(deformtest::UpdateKeepingPoints(skin, mesh));
  return out;
}

void TransformPoints(vtkPolyData* p, vtkTransform* t)
{
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i)
  {
    double x[3];
    p->GetPoint(i, x);
    p->GetPoints()->SetPoint(i, t->TransformDoublePoint(x));
  }
}

vtkSmartPointer<vtkPolyData> SpherePoints(int theta = 24, int phi = 16)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(0.8);
  sphere->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphere->SetThetaResolution(theta);
  sphere->SetPhiResolution(phi);
  sphere->Update();
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(sphere->GetOutput());
  normals->ComputeCellNormalsOn();
  normals->Update();
  return Copy(normals->GetOutput());
}

// Random partition-of-unity weights named after `handles`' handles (by name list).
void AddRandomWeights(
  vtkPolyData* mesh, const std::vector<std::string>& names, unsigned seed, bool single = false)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int m = static_cast<int>(names.size());
  vtkSmartPointer<vtkDataArray> w = single
    ? vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkFloatArray>::New())
    : vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkDoubleArray>::New());
  w->SetName("SkinningWeights");
  w->SetNumberOfComponents(m);
  for (int j = 0; j < m; ++j)
  {
    w->SetComponentName(j, names[j].c_str());
  }
  w->SetNumberOfTuples(mesh->GetNumberOfPoints());
  std::vector<double> row(m);
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double sum = 0;
    for (int j = 0; j < m; ++j)
    {
      row[j] = u(rng) < 0.4 ? 0.0 : u(rng); // sparse
      sum += row[j];
    }
    if (sum == 0)
    {
      row[0] = sum = 1;
    }
    for (int j = 0; j < m; ++j)
    {
      w->SetComponent(i, j, row[j] / sum);
    }
  }
  mesh->GetPointData()->AddArray(w);
}

// Handles of every kind: point handles 0 and 1 (vertex cell), bones on points 2-3 and
// 4-5 (two lines), and region 0 sampled by points 6..10. Handle order: point 0, point 1,
// bone 0, bone 1, region 0.
vtkSmartPointer<vtkPolyData> MixedHandles()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double xyz[11][3] = { { 0.9, 0, 0 }, { -0.9, 0.1, 0 }, { 0, 0.2, -0.5 }, { 0, 0.2, 0.5 },
    { 0.3, -0.6, 0 }, { 0.3, -0.6, 0.8 }, { 0, 0, 1 }, { 0.2, 0, 1.1 }, { 0, 0.3, 0.9 },
    { -0.2, 0.1, 1.2 }, { 0.1, -0.2, 1.0 } };
  for (const auto& p : xyz)
  {
    points->InsertNextPoint(p);
  }
  vtkNew<vtkCellArray> verts;
  const vtkIdType v[7] = { 0, 1, 6, 7, 8, 9, 10 };
  verts->InsertNextCell(7, v);
  vtkNew<vtkCellArray> lines;
  const vtkIdType l0[2] = { 2, 3 };
  const vtkIdType l1[2] = { 4, 5 };
  lines->InsertNextCell(2, l0);
  lines->InsertNextCell(2, l1);
  vtkNew<vtkIntArray> region;
  region->SetName("RegionId");
  for (int i = 0; i < 11; ++i)
  {
    region->InsertNextValue(i >= 6 ? 0 : -1);
  }
  auto h = vtkSmartPointer<vtkPolyData>::New();
  h->SetPoints(points);
  h->SetVerts(verts);
  h->SetLines(lines);
  h->GetPointData()->AddArray(region);
  return h;
}

const std::vector<std::string> MixedNames = { "point 0", "point 1", "bone 0", "bone 1",
  "region 0" };

double RelativeDifference(vtkPolyData* a, vtkPolyData* b)
{
  return deformtest::MaxPointDistance(a, b) / a->GetLength();
}

//------------------------------------------------------------------------------
TEST(SkinningDeformation, TwistedCylinderDualQuaternionKeepsTheVolume)
{
  auto cylinder = deformtest::ClosedCylinder();
  deformtest::AddJointWeights(cylinder);
  auto rest = deformtest::TwoBoneSkeleton();
  auto posed = Copy(rest);
  vtkNew<vtkDoubleArray> roll;
  roll->SetName("BoneRoll");
  roll->InsertNextValue(0);
  roll->InsertNextValue(M_PI / 2);
  posed->GetCellData()->AddArray(roll);

  const double v0 = Volume(cylinder);
  auto lbs = Skin(cylinder, rest, posed, vtkSkinningDeformation::LINEAR);
  auto dqs = Skin(cylinder, rest, posed, vtkSkinningDeformation::DUAL_QUATERNION);
  ASSERT_EQ(lbs->GetNumberOfPoints(), cylinder->GetNumberOfPoints());
  ASSERT_EQ(dqs->GetNumberOfPoints(), cylinder->GetNumberOfPoints());
  const double lossLbs = 1 - Volume(lbs) / v0;
  const double lossDqs = 1 - Volume(dqs) / v0;
  std::printf("twisted cylinder (90 degrees, logistic weights of width 0.25): volume loss "
              "LBS %.2f%%, DQS %.4f%%\n",
    100 * lossLbs, 100 * lossDqs);
  ::testing::Test::RecordProperty("VolumeLossLBS", std::to_string(lossLbs));
  ::testing::Test::RecordProperty("VolumeLossDQS", std::to_string(lossDqs));
  // DQS: measured 0.05% (the README's figure), the polygonal cylinder's share; twice that.
  EXPECT_LT(std::abs(lossDqs), 0.001);
  // LBS: the area of a slice with weights (1 - w, w) shrinks by 2 w (1 - w) at 90 degrees;
  // integrated over the logistic, the expected loss is 2 * width / length = 12.5%
  // (measured 12.53%).
  EXPECT_NEAR(lossLbs, 0.125, 0.002);
  // The far end turned by 90 degrees about z with both methods.
  for (vtkPolyData* out : { lbs.GetPointer(), dqs.GetPointer() })
  {
    const vtkIdType top = cylinder->GetNumberOfPoints() - 3; // last point of the last ring
    double x[3], y[3];
    cylinder->GetPoint(top, x);
    out->GetPoint(top, y);
    // (w1 = 0.9997 there, not 1)
    EXPECT_NEAR(y[0], -x[1], 2e-3);
    EXPECT_NEAR(y[1], x[0], 2e-3);
    EXPECT_NEAR(y[2], x[2], 2e-3);
  }

  // The same twist through vtkSkeletonPose (a 90 degree rotation of bone 1 about its own
  // axis moves no joint; the BoneMatrix cell array carries it).
  vtkNew<vtkSkeletonPose> pose;
  pose->SetInputData(rest);
  pose->AddBoneRotation(1, 0, 0, 1, 90);
  pose->Update();
  auto fk = Copy(pose->GetOutput());
  EXPECT_LT(deformtest::MaxPointDistance(fk, rest), 1e-12);
  auto dqsFk = Skin(cylinder, rest, fk, vtkSkinningDeformation::DUAL_QUATERNION);
  EXPECT_LT(deformtest::MaxPointDistance(dqsFk, dqs), 1e-9);
}

TEST(SkinningDeformation, MatchesVtkWeightedTransformFilter)
{
  auto mesh = SpherePoints();
  // vtkWeightedTransformFilter reads its weights as floats (it casts the array to
  // vtkFloatArray whatever its type), so both filters get float weights.
  AddRandomWeights(mesh, MixedNames, 11, true);
  auto rest = MixedHandles();
  auto posed = Copy(rest);
  // The five transforms, as VTK transforms.
  std::vector<vtkSmartPointer<vtkTransform>> T;
  for (int j = 0; j < 5; ++j)
  {
    T.push_back(vtkSmartPointer<vtkTransform>::New());
    T.back()->PostMultiply();
  }
  T[0]->Translate(0.2, -0.1, 0.3);
  T[1]->Translate(-0.3, 0.4, 0.1);
  // Bones: rotations about an axis perpendicular to the bone through its first joint,
  // then a translation (so the least rotation between the axes is exactly this one).
  auto bone = [](
                vtkTransform* t, const double* a, const double* axis, double angle, const double* d)
  {
    t->Translate(-a[0], -a[1], -a[2]);
    t->RotateWXYZ(angle, axis);
    t->Translate(a[0] + d[0], a[1] + d[1], a[2] + d[2]);
  };
  const double a0[3] = { 0, 0.2, -0.5 }, ax0[3] = { 1, 0, 0 }, d0[3] = { 0.1, 0, 0 };
  const double a1[3] = { 0.3, -0.6, 0 }, ax1[3] = { 1, 1, 0 }, d1[3] = { 0, 0.2, -0.1 };
  bone(T[2], a0, ax0, 40, d0);
  bone(T[3], a1, ax1, -70, d1);
  T[4]->RotateWXYZ(25, 0.3, -0.5, 0.8);
  T[4]->Translate(0.1, 0.1, -0.2);
  const int handleOf[11] = { 0, 1, 2, 2, 3, 3, 4, 4, 4, 4, 4 };
  for (vtkIdType i = 0; i < 11; ++i)
  {
    double x[3];
    rest->GetPoint(i, x);
    posed->GetPoints()->SetPoint(i, T[handleOf[i]]->TransformDoublePoint(x));
  }
  auto ours = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR);

  vtkNew<vtkWeightedTransformFilter> vtk;
  vtk->SetInputData(mesh);
  vtk->SetNumberOfTransforms(5);
  for (int j = 0; j < 5; ++j)
  {
    vtk->SetTransform(T[j], j);
  }
  vtk->SetWeightArray("SkinningWeights");
  vtk->Update();
  auto theirs = vtkPolyData::SafeDownCast(vtk->GetOutput());
  ASSERT_EQ(ours->GetNumberOfPoints(), mesh->GetNumberOfPoints());
  ASSERT_EQ(theirs->GetNumberOfPoints(), mesh->GetNumberOfPoints());
  // VTK computes in double and stores float points: ours, in double, must round to the
  // same floats (within one float rounding of each coordinate).
  ASSERT_EQ(theirs->GetPoints()->GetDataType(), VTK_FLOAT);
  double worst = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    ours->GetPoint(i, p);
    theirs->GetPoint(i, q);
    for (int c = 0; c < 3; ++c)
    {
      const double ulp = std::nextafter(static_cast<float>(std::abs(q[c])), 1e30f) -
        std::abs(static_cast<float>(q[c]));
      worst = std::max(worst, std::abs(p[c] - q[c]) / ulp);
    }
  }
  std::printf("vs vtkWeightedTransformFilter (float output): largest difference %.2f float ulps, "
              "%.2e of the size\n",
    worst, RelativeDifference(ours, theirs));
  EXPECT_LE(worst, 1.0);
  // And something did move.
  EXPECT_GT(RelativeDifference(ours, mesh), 0.05);
}

TEST(SkinningDeformation, OneRigidMotionOfEveryHandleTypeMovesRigidly)
{
  auto mesh = SpherePoints();
  // Mixed handles plus a cube cage around everything: 2 points, 2 bones, 8 cage
  // vertices, 1 region.
  auto rest = MixedHandles();
  auto cage = deformtest::CubeCage();
  const vtkIdType offset = rest->GetNumberOfPoints();
  for (vtkIdType i = 0; i < cage->GetNumberOfPoints(); ++i)
  {
    double x[3];
    cage->GetPoint(i, x);
    rest->GetPoints()->InsertNextPoint(1.5 * x[0], 1.5 * x[1], 1.5 * x[2]);
    vtkIntArray::SafeDownCast(rest->GetPointData()->GetArray("RegionId"))->InsertNextValue(-1);
  }
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cage->GetNumberOfCells(); ++c)
  {
    cage->GetCellPoints(c, ids);
    vtkIdType t[3] = { ids->GetId(0) + offset, ids->GetId(1) + offset, ids->GetId(2) + offset };
    polys->InsertNextCell(3, t);
  }
  rest->SetPolys(polys);
  std::vector<std::string> names = { "point 0", "point 1", "bone 0", "bone 1" };
  for (vtkIdType i = 0; i < cage->GetNumberOfPoints(); ++i)
  {
    names.push_back("cage vertex " + std::to_string(offset + i));
  }
  names.push_back("region 0");
  AddRandomWeights(mesh, names, 5);

  vtkNew<vtkTransform> g;
  g->PostMultiply();
  g->RotateWXYZ(70, 1, -2, 0.5);
  g->Translate(0.4, -0.3, 1.2);
  auto posed = Copy(rest);
  TransformPoints(posed, g);
  // Bones: endpoints cannot give the roll part of g; give their matrices.
  vtkNew<vtkDoubleArray> matrices;
  matrices->SetName("BoneMatrix");
  matrices->SetNumberOfComponents(16);
  matrices->SetNumberOfTuples(posed->GetNumberOfCells());
  for (vtkIdType c = 0; c < posed->GetNumberOfCells(); ++c)
  {
    matrices->SetTuple(c, g->GetMatrix()->GetData());
  }
  posed->GetCellData()->AddArray(matrices);
  // Point handles: a translation unless given a matrix too.
  vtkNew<vtkDoubleArray> pointMatrices;
  pointMatrices->SetName("PointMatrix");
  pointMatrices->SetNumberOfComponents(16);
  pointMatrices->SetNumberOfTuples(posed->GetNumberOfPoints());
  for (vtkIdType i = 0; i < posed->GetNumberOfPoints(); ++i)
  {
    pointMatrices->SetTuple(i, g->GetMatrix()->GetData());
  }
  posed->GetPointData()->AddArray(pointMatrices);

  auto expected = Copy(mesh);
  TransformPoints(expected, g);
  for (int method : { vtkSkinningDeformation::LINEAR, vtkSkinningDeformation::DUAL_QUATERNION,
         vtkSkinningDeformation::BLENDED })
  {
    MessageObserver* observer = MessageObserver::New();
    auto out = Skin(mesh, rest, posed, method, observer);
    EXPECT_TRUE(observer->Errors.empty()) << (observer->Errors.empty() ? "" : observer->Errors[0]);
    observer->Delete();
    ASSERT_EQ(out->GetNumberOfPoints(), mesh->GetNumberOfPoints());
    EXPECT_LT(RelativeDifference(out, expected), 1e-12) << "method " << method;
    // Point and cell normals rotate with g (cell normals use the nearest point's weights).
    for (int kind = 0; kind < 2; ++kind)
    {
      vtkDataSetAttributes* attributes = kind == 0
        ? static_cast<vtkDataSetAttributes*>(out->GetPointData())
        : static_cast<vtkDataSetAttributes*>(out->GetCellData());
      vtkDataSetAttributes* inAttributes = kind == 0
        ? static_cast<vtkDataSetAttributes*>(mesh->GetPointData())
        : static_cast<vtkDataSetAttributes*>(mesh->GetCellData());
      vtkDataArray* n = attributes->GetNormals();
      vtkDataArray* n0 = inAttributes->GetNormals();
      ASSERT_NE(n, nullptr);
      ASSERT_NE(n0, nullptr);
      ASSERT_GT(n0->GetNumberOfTuples(), 0);
      ASSERT_EQ(n->GetNumberOfTuples(), n0->GetNumberOfTuples());
      double worst = 0;
      for (vtkIdType i = 0; i < n->GetNumberOfTuples(); ++i)
      {
        double a[3], b[3];
        n0->GetTuple(i, a);
        g->TransformNormal(a, b);
        const double* c = n->GetTuple3(i);
        worst =
          std::max(worst, std::abs(b[0] - c[0]) + std::abs(b[1] - c[1]) + std::abs(b[2] - c[2]));
      }
      EXPECT_LT(worst, 1e-5); // float normals
    }
  }
}

TEST(SkinningDeformation, AffineCageMotionIsReproduced)
{
  auto mesh = SpherePoints(12, 8);
  auto rest = Copy(deformtest::CubeCage());
  vtkNew<vtkPoints> doublePoints;
  doublePoints->SetDataTypeToDouble();
  doublePoints->DeepCopy(rest->GetPoints());
  rest->SetPoints(doublePoints);
  std::vector<std::string> names;
  for (vtkIdType i = 0; i < rest->GetNumberOfPoints(); ++i)
  {
    names.push_back("cage vertex " + std::to_string(i));
  }
  AddRandomWeights(mesh, names, 9);
  vtkNew<vtkTransform> a;
  a->PostMultiply();
  a->Scale(1.3, 0.7, 1.1);
  a->RotateWXYZ(30, 0, 1, 1);
  a->Translate(0.2, 0, -0.1);
  auto posed = Copy(rest);
  TransformPoints(posed, a);
  auto expected = Copy(mesh);
  TransformPoints(expected, a);
  auto affine = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR, nullptr,
    [](vtkSkinningDeformation* s) { s->SetCageTransform(vtkSkinningDeformation::AFFINE); });
  EXPECT_LT(RelativeDifference(affine, expected), 1e-12);
  // DQS with the stretch blend reproduces it too (every handle has the same map).
  auto dqs = Skin(mesh, rest, posed, vtkSkinningDeformation::DUAL_QUATERNION, nullptr,
    [](vtkSkinningDeformation* s) { s->SetCageTransform(vtkSkinningDeformation::AFFINE); });
  EXPECT_LT(RelativeDifference(dqs, expected), 1e-12);
  // Rigid fits cannot: the test can fail.
  auto rigid = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR, nullptr,
    [](vtkSkinningDeformation* s) { s->SetCageTransform(vtkSkinningDeformation::RIGID); });
  EXPECT_GT(RelativeDifference(rigid, expected), 1e-3);
  // Translation: each vertex's translation, blended: for this mesh and weights the
  // result is sum_j w_j (x + t_j), checked point by point.
  auto translated = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR, nullptr,
    [](vtkSkinningDeformation* s) { s->SetCageTransform(vtkSkinningDeformation::TRANSLATION); });
  vtkDataArray* w = mesh->GetPointData()->GetArray("SkinningWeights");
  double worst = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    mesh->GetPoint(i, x);
    double e[3] = { x[0], x[1], x[2] };
    for (vtkIdType j = 0; j < rest->GetNumberOfPoints(); ++j)
    {
      double r[3], p[3];
      rest->GetPoint(j, r);
      posed->GetPoint(j, p);
      for (int c = 0; c < 3; ++c)
      {
        e[c] += w->GetComponent(i, j) * (p[c] - r[c]);
      }
    }
    translated->GetPoint(i, y);
    worst = std::max(worst, std::abs(e[0] - y[0]) + std::abs(e[1] - y[1]) + std::abs(e[2] - y[2]));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(SkinningDeformation, DualQuaternionEqualsLinearForTranslationsAndBlendEnds)
{
  auto mesh = SpherePoints(12, 8);
  AddRandomWeights(mesh, MixedNames, 3);
  auto rest = MixedHandles();
  auto posed = Copy(rest);
  vtkNew<vtkTransform> t;
  t->Translate(0.3, -0.2, 0.5);
  TransformPoints(posed, t);
  posed->GetPoints()->SetPoint(0, 1.5, 0.3, 0.1); // point handle 0 moves differently
  auto lbs = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR);
  auto dqs = Skin(mesh, rest, posed, vtkSkinningDeformation::DUAL_QUATERNION);
  EXPECT_LT(RelativeDifference(lbs, dqs), 1e-12);
  EXPECT_GT(RelativeDifference(lbs, mesh), 0.05);

  // With rotations: a blend array of 0 on even and 1 on odd points gives LBS and DQS.
  posed = Copy(rest);
  vtkNew<vtkTransform> r;
  r->RotateWXYZ(80, 0, 0, 1);
  for (vtkIdType i = 6; i < 11; ++i) // the region turns
  {
    double x[3];
    rest->GetPoint(i, x);
    posed->GetPoints()->SetPoint(i, r->TransformDoublePoint(x));
  }
  lbs = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR);
  dqs = Skin(mesh, rest, posed, vtkSkinningDeformation::DUAL_QUATERNION);
  ASSERT_GT(RelativeDifference(lbs, dqs), 1e-3);
  vtkNew<vtkDoubleArray> alpha;
  alpha->SetName("Alpha");
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    alpha->InsertNextValue(static_cast<double>(i % 2));
  }
  mesh->GetPointData()->AddArray(alpha);
  auto blended = Skin(mesh, rest, posed, vtkSkinningDeformation::BLENDED, nullptr,
    [](vtkSkinningDeformation* s) { s->SetBlendArrayName("Alpha"); });
  double worst = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    blended->GetPoint(i, x);
    (i % 2 ? dqs : lbs)->GetPoint(i, y);
    worst = std::max(worst, std::abs(x[0] - y[0]) + std::abs(x[1] - y[1]) + std::abs(x[2] - y[2]));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(SkinningDeformation, RestPoseIsIdentityAndBindsOnce)
{
  auto cylinder = deformtest::ClosedCylinder(1, 4, 21, 16);
  deformtest::AddJointWeights(cylinder);
  auto rest = deformtest::TwoBoneSkeleton();
  auto posed = Copy(rest);
  vtkNew<vtkSkinningDeformation> skin;
  skin->SetInputData(0, cylinder);
  skin->SetInputData(1, rest);
  skin->SetInputData(2, posed);
  for (int method = 0; method <= 2; ++method)
  {
    skin->SetMethod(method);
    skin->Update();
    EXPECT_LT(deformtest::MaxPointDistance(
                vtkPointSet::SafeDownCast(skin->GetOutputDataObject(0)), cylinder),
      1e-12);
  }
  EXPECT_EQ(skin->GetBindCount(), 1);
  EXPECT_EQ(skin->GetNumberOfHandles(), 2);
  EXPECT_EQ(skin->GetMaximumInfluences(), 2);
  // Moving the posed skeleton does not bind again.
  posed->GetPoints()->SetPoint(2, 1, 0, 3.5);
  posed->Modified();
  skin->Update();
  EXPECT_EQ(skin->GetBindCount(), 1);
  EXPECT_GT(
    deformtest::MaxPointDistance(vtkPointSet::SafeDownCast(skin->GetOutputDataObject(0)), cylinder),
    0.1);
}

TEST(SkinningDeformation, RegionTransformModesAndPolylineBones)
{
  // All weight on region 0, whose samples move by an affine map.
  auto mesh = SpherePoints(12, 8);
  vtkNew<vtkDoubleArray> w;
  w->SetName("SkinningWeights");
  w->SetNumberOfComponents(5);
  w->SetNumberOfTuples(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    const double row[5] = { 0, 0, 0, 0, 1 };
    w->SetTuple(i, row);
  }
  mesh->GetPointData()->AddArray(w);
  auto rest = MixedHandles();
  auto posed = Copy(rest);
  vtkNew<vtkTransform> a;
  a->PostMultiply();
  a->Scale(1.2, 0.8, 1.0);
  a->RotateWXYZ(35, 1, 1, 0);
  a->Translate(0.1, 0.2, 0.3);
  double centroid[3] = { 0, 0, 0 }, moved[3] = { 0, 0, 0 };
  for (vtkIdType i = 6; i < 11; ++i)
  {
    double x[3], y[3];
    rest->GetPoint(i, x);
    a->TransformPoint(x, y);
    posed->GetPoints()->SetPoint(i, y);
    for (int c = 0; c < 3; ++c)
    {
      centroid[c] += x[c] / 5;
      moved[c] += y[c] / 5;
    }
  }
  auto affine = Copy(mesh);
  TransformPoints(affine, a);
  auto run = [&](int mode)
  {
    return Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR, nullptr,
      [mode](vtkSkinningDeformation* s) { s->SetRegionTransform(mode); });
  };
  EXPECT_LT(RelativeDifference(run(vtkSkinningDeformation::AFFINE), affine), 1e-12);
  EXPECT_GT(RelativeDifference(run(vtkSkinningDeformation::RIGID), affine), 1e-3);
  auto translated = run(vtkSkinningDeformation::TRANSLATION);
  double worst = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    mesh->GetPoint(i, x);
    translated->GetPoint(i, y);
    for (int c = 0; c < 3; ++c)
    {
      worst = std::max(worst, std::abs(y[c] - (x[c] + moved[c] - centroid[c])));
    }
  }
  EXPECT_LT(worst, 1e-12);

  // A polyline is a chain of bones: the same result as one line cell per bone.
  auto cylinder = deformtest::ClosedCylinder(1, 4, 21, 16);
  deformtest::AddJointWeights(cylinder);
  auto lines = deformtest::TwoBoneSkeleton();
  auto chain = Copy(lines);
  vtkNew<vtkCellArray> polyline;
  const vtkIdType ids[3] = { 0, 1, 2 };
  polyline->InsertNextCell(3, ids);
  chain->SetLines(polyline);
  auto bend = [](vtkPolyData* skeleton)
  {
    auto p = Copy(skeleton);
    p->GetPoints()->SetPoint(2, 1.5, 0, 2 + std::sqrt(4 - 2.25));
    return p;
  };
  auto a1 = Skin(cylinder, lines, bend(lines), vtkSkinningDeformation::DUAL_QUATERNION);
  auto a2 = Skin(cylinder, chain, bend(chain), vtkSkinningDeformation::DUAL_QUATERNION);
  ASSERT_EQ(a1->GetNumberOfPoints(), cylinder->GetNumberOfPoints());
  EXPECT_LT(deformtest::MaxPointDistance(a1, a2), 1e-12);
  EXPECT_GT(deformtest::MaxPointDistance(a1, cylinder), 0.5);
}

//------------------------------------------------------------------------------
// Expects one error containing every one of `words`, and an empty output.
void ExpectError(vtkPolyData* mesh, vtkPolyData* rest, vtkPolyData* posed,
  const std::vector<std::string>& words,
  const std::function<void(vtkSkinningDeformation*)>& setup = nullptr)
{
  MessageObserver* observer = MessageObserver::New();
  auto out = Skin(mesh, rest, posed, vtkSkinningDeformation::LINEAR, observer, setup);
  ASSERT_EQ(observer->Errors.size(), 1u);
  for (const auto& w : words)
  {
    EXPECT_NE(observer->Errors[0].find(w), std::string::npos)
      << "'" << w << "' not in: " << observer->Errors[0];
  }
  EXPECT_EQ(out->GetNumberOfPoints(), 0);
  observer->Delete();
}

TEST(SkinningDeformation, ErrorsOnBadInput)
{
  auto cylinder = deformtest::ClosedCylinder(1, 4, 11, 8);
  auto rest = deformtest::TwoBoneSkeleton();
  auto posed = Copy(rest);
  posed->GetPoints()->SetPoint(2, 1, 0, 3.5);

  // No weights.
  ExpectError(cylinder, rest, posed, { "no point array 'SkinningWeights'" });
  // Wrong number of components.
  auto three = Copy(cylinder);
  AddRandomWeights(three, { "bone 0", "bone 1", "bone 2" }, 1);
  ExpectError(three, rest, posed, { "3 components", "2 handles", "2 bones" });
  // Names that do not match the handles.
  auto misnamed = Copy(cylinder);
  AddRandomWeights(misnamed, { "bone 0", "point 7" }, 1);
  ExpectError(misnamed, rest, posed, { "component 1", "'point 7'", "'bone 1'" });
  // Another weights array name.
  auto weighted = Copy(cylinder);
  deformtest::AddJointWeights(weighted);
  ExpectError(weighted, rest, posed, { "no point array 'W'" },
    [](vtkSkinningDeformation* s) { s->SetWeightsArrayName("W"); });
  // Rest and posed handles with different cells (same counts).
  auto rewired = Copy(posed);
  vtkNew<vtkCellArray> lines;
  const vtkIdType b0[2] = { 0, 1 };
  const vtkIdType b1[2] = { 0, 2 };
  lines->InsertNextCell(2, b0);
  lines->InsertNextCell(2, b1);
  rewired->SetLines(lines);
  ExpectError(weighted, rest, rewired, { "differ from the rest handles", "cell 1" });
  // A zero-length bone at rest.
  auto collapsed = Copy(rest);
  collapsed->GetPoints()->SetPoint(2, 0, 0, 2);
  ExpectError(weighted, collapsed, Copy(collapsed), { "bone 1", "zero length" });
  // A zero-length bone in the pose.
  auto collapsedPose = Copy(rest);
  collapsedPose->GetPoints()->SetPoint(2, 0, 0, 2);
  ExpectError(weighted, rest, collapsedPose, { "posed bone 1", "zero length" });
  // A blend array that is not there.
  ExpectError(weighted, rest, posed, { "no 1-component point array 'Nope'" },
    [](vtkSkinningDeformation* s)
    {
      s->SetMethodToBlended();
      s->SetBlendArrayName("Nope");
    });
  // A roll array that does not fit the bones.
  auto badRoll = Copy(posed);
  vtkNew<vtkDoubleArray> roll3;
  roll3->SetName("BoneRoll");
  roll3->SetNumberOfComponents(3);
  roll3->SetNumberOfTuples(2);
  roll3->Fill(0);
  badRoll->GetCellData()->AddArray(roll3);
  ExpectError(weighted, rest, badRoll, { "'BoneRoll' has 3 components", "needs 1 components" });
  // An affine region fit from coplanar samples.
  auto regions = MixedHandles();
  for (vtkIdType i = 6; i < 11; ++i)
  {
    double x[3];
    regions->GetPoint(i, x);
    regions->GetPoints()->SetPoint(i, x[0], x[1], 1.0);
  }
  auto sphere = SpherePoints(8, 6);
  AddRandomWeights(sphere, MixedNames, 2);
  ExpectError(sphere, regions, Copy(regions), { "region 0", "do not span 3D", "Rigid" },
    [](vtkSkinningDeformation* s) { s->SetRegionTransform(vtkSkinningDeformation::AFFINE); });
}
} // namespace
