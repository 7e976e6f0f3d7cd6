// vtkWireDeformation (Singh & Fiume 1998) as a VTK filter: identity, reach, the paper's
// translation, scale and rotation on straight wires where the closest point is known in
// closed form, per-wire cell arrays, binding once, bad input, normals against the
// normals of the deformed surface recomputed by vtkPolyDataNormals.
#include "DeformTestUtilities.h"
#include "vtkWireDeformation.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkSMPTools.h"
#include "vtkSphereSource.h"
#include "vtkTransform.h"
#include "vtkTransformPolyDataFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

namespace
{
using deformtest::MaxPointDistance;
using deformtest::MessageObserver;

// Polylines through the given points, `perWire` points each.
vtkSmartPointer<vtkPolyData> Curves(const std::vector<std::array<double, 3>>& pts, int perWire)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& p : pts)
  {
    points->InsertNextPoint(p.data());
  }
  vtkNew<vtkCellArray> lines;
  for (int first = 0; first + perWire <= static_cast<int>(pts.size()); first += perWire)
  {
    lines->InsertNextCell(perWire);
    for (int k = 0; k < perWire; ++k)
    {
      lines->InsertCellPoint(first + k);
    }
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  return poly;
}

// A straight wire along x from -2 to 2 (9 points).
vtkSmartPointer<vtkPolyData> StraightWire(double y = 0.0, double z = 0.0)
{
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i <= 8; ++i)
  {
    pts.push_back({ -2.0 + 0.5 * i, y, z });
  }
  return Curves(pts, 9);
}

vtkSmartPointer<vtkPolyData> Moved(vtkPolyData* curves, const double delta[3])
{
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(curves);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double p[3];
    moved->GetPoint(i, p);
    moved->GetPoints()->SetPoint(i, p[0] + delta[0], p[1] + delta[1], p[2] + delta[2]);
  }
  return moved;
}

// Random points in a box, as a point cloud with a point array to carry through.
vtkSmartPointer<vtkPolyData> Cloud(int n, double lo, double hi, unsigned seed = 1)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkIntArray> ids;
  ids->SetName("Id");
  for (int i = 0; i < n; ++i)
  {
    points->InsertNextPoint(u(rng), u(rng), u(rng));
    ids->InsertNextValue(i);
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  cloud->GetPointData()->AddArray(ids);
  return cloud;
}

double Quartic(double x)
{
  return x < 1.0 ? (1 - x * x) * (1 - x * x) : 0.0;
}

vtkPolyData* RunWires(
  vtkWireDeformation* filter, vtkPolyData* input, vtkPolyData* rest, vtkPolyData* moved)
{
  filter->SetInputData(0, input);
  filter->SetInputData(1, rest);
  filter->SetInputData(2, moved);
  return vtkPolyData::SafeDownCast(deformtest::UpdateKeepingPoints(filter, input));
}

TEST(WireDeformationFilter, IdentityWhenTheWireIsNotMoved)
{
  auto input = Cloud(3000, -3, 3);
  auto wire = StraightWire();
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(wire);
  for (int rotation : { vtkWireDeformation::TANGENT, vtkWireDeformation::FRAME })
  {
    vtkNew<vtkWireDeformation> filter;
    filter->SetRotation(rotation);
    vtkPolyData* out = RunWires(filter, input, wire, copy);
    ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_EQ(MaxPointDistance(out, input), 0.0);
    ASSERT_NE(out->GetPointData()->GetArray("Id"), nullptr);
  }
}

TEST(WireDeformationFilter, TranslationMovesPointsByTheFalloffAndFarPointsStay)
{
  auto input = Cloud(5000, -3, 3);
  auto wire = StraightWire();
  const double delta[3] = { 0.1, 0.4, -0.3 };
  auto moved = Moved(wire, delta);
  vtkNew<vtkWireDeformation> filter;
  filter->SetDropoffRadius(1.2);
  vtkPolyData* out = RunWires(filter, input, wire, moved);
  vtkIdType near = 0, far = 0;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    input->GetPoint(i, p);
    out->GetPoint(i, q);
    const double x = std::min(2.0, std::max(-2.0, p[0]));
    const double d = std::sqrt((p[0] - x) * (p[0] - x) + p[1] * p[1] + p[2] * p[2]);
    const double f = Quartic(d / 1.2);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(q[c], p[c] + f * delta[c], 1e-12);
    }
    (f > 0 ? near : far) += 1;
  }
  EXPECT_GT(near, 100);
  EXPECT_GT(far, 1000);
  EXPECT_EQ(filter->GetNumberOfInfluencedPoints(), near);
}

TEST(WireDeformationFilter, ScaleAndRotationActAboutTheWire)
{
  // Scale 2 from the property; the wire turned by 60 degrees about z through the origin.
  auto wire = StraightWire();
  vtkNew<vtkTransform> turn;
  turn->RotateZ(60.0);
  vtkNew<vtkTransformPolyDataFilter> turned;
  turned->SetTransform(turn);
  turned->SetInputData(wire);
  turned->Update();
  auto input = Cloud(1, 0, 0);
  input->GetPoints()->SetPoint(0, 0.0, 0.0, 0.5); // closest point: the origin, d = 0.5
  vtkNew<vtkWireDeformation> filter;
  filter->SetScale(2.0);
  vtkPolyData* out = RunWires(filter, input, wire, turned->GetOutput());
  const double f = Quartic(0.5);
  // p_s = (1 + f) p; the rotation is about z and p is on z: unchanged by it.
  double q[3];
  out->GetPoint(0, q);
  EXPECT_NEAR(q[2], (1 + f) * 0.5, 1e-12);
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  // A point on y turns by f * 60 degrees.
  input->GetPoints()->SetPoint(0, 0.0, 0.5, 0.0);
  input->Modified();
  filter->SetScale(1.0);
  out = RunWires(filter, input, wire, turned->GetOutput());
  out->GetPoint(0, q);
  const double angle = vtkMath::RadiansFromDegrees(60.0) * f;
  EXPECT_NEAR(q[0], -0.5 * std::sin(angle), 1e-12);
  EXPECT_NEAR(q[1], 0.5 * std::cos(angle), 1e-12);
  // RotationAmount 0 switches the rotation off.
  filter->SetRotationAmount(0.0);
  out = RunWires(filter, input, wire, turned->GetOutput());
  out->GetPoint(0, q);
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  EXPECT_NEAR(q[1], 0.5, 1e-12);
}

TEST(WireDeformationFilter, PerWireCellArraysOverrideTheProperties)
{
  // Two parallel wires far apart; the second has radius 0.5 and scale 3 from cell data.
  auto wires =
    Curves({ { -2, 0, 0 }, { 0, 0, 0 }, { 2, 0, 0 }, { -2, 5, 0 }, { 0, 5, 0 }, { 2, 5, 0 } }, 3);
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("DropoffRadius");
  radius->InsertNextValue(1.0);
  radius->InsertNextValue(0.5);
  wires->GetCellData()->AddArray(radius);
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(wires);
  vtkNew<vtkDoubleArray> scale;
  scale->SetName("Scale");
  scale->InsertNextValue(1.0);
  scale->InsertNextValue(3.0);
  moved->GetCellData()->AddArray(scale);

  auto input = Cloud(2, 0, 0);
  input->GetPoints()->SetPoint(0, 0.0, 0.0, 0.4); // near wire 0: scale 1, unmoved
  input->GetPoints()->SetPoint(1, 0.0, 5.0, 0.4); // near wire 1: d / r = 0.8
  vtkNew<vtkWireDeformation> filter;
  filter->SetDropoffRadius(100.0); // overridden by the array
  vtkPolyData* out = RunWires(filter, input, wires, moved);
  double q[3];
  out->GetPoint(0, q);
  EXPECT_NEAR(q[2], 0.4, 1e-12);
  out->GetPoint(1, q);
  EXPECT_NEAR(q[2], 0.4 * (1 + 2 * Quartic(0.8)), 1e-12);
  EXPECT_EQ(filter->GetBindCount(), 1);

  // Moving only the deformed wires does not bind again; a new radius value does.
  moved->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  radius->SetValue(1, 0.45);
  wires->Modified();
  out = RunWires(filter, input, wires, moved);
  EXPECT_EQ(filter->GetBindCount(), 2);
  out->GetPoint(1, q);
  EXPECT_NEAR(q[2], 0.4 * (1 + 2 * Quartic(0.4 / 0.45)), 1e-12);
}

TEST(WireDeformationFilter, CellArraysOfLinesFollowTheVertexCells)
{
  // Curves with a vertex cell before the line: cell data has one tuple per cell (vertex
  // first), so the line's radius is the second tuple.
  auto wires = Curves({ { -2, 0, 0 }, { 0, 0, 0 }, { 2, 0, 0 } }, 3);
  vtkNew<vtkCellArray> verts;
  verts->InsertNextCell(1);
  verts->InsertCellPoint(1);
  wires->SetVerts(verts);
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("DropoffRadius");
  radius->InsertNextValue(100.0); // the vertex cell's
  radius->InsertNextValue(0.5);   // the line's
  wires->GetCellData()->AddArray(radius);
  const double delta[3] = { 0, 0, 1 };
  auto moved = Moved(wires, delta);
  auto input = Cloud(2, 0, 0);
  input->GetPoints()->SetPoint(0, 0.0, 0.25, 0.0);
  input->GetPoints()->SetPoint(1, 0.0, 0.75, 0.0); // beyond 0.5
  vtkNew<vtkWireDeformation> filter;
  vtkPolyData* out = RunWires(filter, input, wires, moved);
  double q[3];
  out->GetPoint(0, q);
  EXPECT_NEAR(q[2], Quartic(0.5), 1e-12);
  out->GetPoint(1, q);
  EXPECT_EQ(q[2], 0.0);
}

TEST(WireDeformationFilter, TwistArrayTurnsAboutTheWire)
{
  auto wire = StraightWire();
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(wire);
  vtkNew<vtkDoubleArray> twist;
  twist->SetName("Twist");
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    twist->InsertNextValue(90.0);
  }
  moved->GetPointData()->AddArray(twist);
  auto input = Cloud(1, 0, 0);
  input->GetPoints()->SetPoint(0, 0.3, 0.0, 0.5);
  vtkNew<vtkWireDeformation> filter;
  filter->SetTwistArrayName("Twist");
  vtkPolyData* out = RunWires(filter, input, wire, moved);
  const double angle = M_PI / 2 * Quartic(0.5);
  double q[3];
  out->GetPoint(0, q);
  EXPECT_NEAR(q[0], 0.3, 1e-12);
  EXPECT_NEAR(q[1], -0.5 * std::sin(angle), 1e-12);
  EXPECT_NEAR(q[2], 0.5 * std::cos(angle), 1e-12);
}

TEST(WireDeformationFilter, NormalsFollowTheDeformedSurface)
{
  // A finely tessellated sphere pushed by a wire through it: the transformed normals match
  // the normals vtkPolyDataNormals computes on the deformed surface.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(160);
  sphere->SetPhiResolution(160);
  sphere->SetRadius(1.0);
  sphere->Update();
  auto wire = StraightWire(0.0, 0.9);
  const double delta[3] = { 0.0, 0.0, 0.3 };
  auto moved = Moved(wire, delta);
  vtkNew<vtkWireDeformation> filter;
  filter->SetDropoffRadius(0.8);
  filter->SetInputConnection(0, sphere->GetOutputPort());
  filter->SetInputData(1, wire);
  filter->SetInputData(2, moved);
  filter->Update();
  auto* out = vtkPolyData::SafeDownCast(filter->GetOutput());
  vtkNew<vtkPolyDataNormals> recomputed;
  recomputed->SetInputData(out);
  recomputed->SplittingOff();
  recomputed->ConsistencyOff();
  recomputed->Update();
  vtkDataArray* ours = out->GetPointData()->GetNormals();
  vtkDataArray* theirs = recomputed->GetOutput()->GetPointData()->GetNormals();
  ASSERT_NE(ours, nullptr);
  double worst = 0.0, moved2 = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3], n0[3];
    ours->GetTuple(i, a);
    theirs->GetTuple(i, b);
    sphere->GetOutput()->GetPointData()->GetNormals()->GetTuple(i, n0);
    double p[3];
    out->GetPoint(i, p);
    if (std::abs(p[2]) > 0.999)
    {
      continue; // the poles' fans
    }
    worst = std::max(worst, std::acos(std::min(1.0, vtkMath::Dot(a, b))));
    moved2 = std::max(moved2, std::acos(std::min(1.0, vtkMath::Dot(a, n0))));
  }
  EXPECT_LT(worst, vtkMath::RadiansFromDegrees(2.0));
  EXPECT_GT(moved2, vtkMath::RadiansFromDegrees(5.0)); // the normals really changed
}

TEST(WireDeformationFilter, JacobianDeterminantMatchesFiniteDifferencesOfTheOutput)
{
  // Two curved wires bent non-rigidly, with a scale, frame rotation and the blend: the
  // filter's det J (its analytic Jacobian, through the bound points) against central
  // differences of whole filter runs on shifted copies of the input.
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 9; ++i)
  {
    const double t = 0.3 * i;
    pts.push_back({ std::cos(t), std::sin(t), 0.2 * t });
  }
  for (int i = 0; i < 9; ++i)
  {
    pts.push_back({ 1.0 - 0.25 * i, 0.4, 0.1 * i });
  }
  auto rest = Curves(pts, 9);
  auto bent = vtkSmartPointer<vtkPolyData>::New();
  bent->DeepCopy(rest);
  for (vtkIdType i = 0; i < bent->GetNumberOfPoints(); ++i)
  {
    double p[3];
    bent->GetPoint(i, p);
    bent->GetPoints()->SetPoint(
      i, p[0] + 0.2 * std::sin(2 * p[2]), p[1] + 0.15 * p[0] * p[1], p[2] - 0.1 + 0.2 * p[0]);
  }
  auto run = [&](vtkPolyData* input, bool determinant) -> vtkSmartPointer<vtkPolyData>
  {
    vtkNew<vtkWireDeformation> filter;
    filter->SetDropoffRadius(0.6);
    filter->SetScale(1.3);
    filter->SetRotation(vtkWireDeformation::FRAME);
    filter->SetRotationAmount(0.7);
    filter->SetLocalization(2.0);
    filter->SetComputeJacobianDeterminant(determinant);
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->DeepCopy(RunWires(filter, input, rest, bent));
    return out;
  };
  auto cloud = Cloud(300, -1.2, 1.6, 4);
  // Active vectors, transformed by J: they check the Jacobian's layout, which det J cannot.
  vtkNew<vtkDoubleArray> vectors;
  vectors->SetName("V");
  vectors->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
  {
    vectors->InsertNextTuple3(0.3 + 0.01 * i, -0.7, 0.5 - 0.002 * i);
  }
  cloud->GetPointData()->SetVectors(vectors);
  auto out = run(cloud, true);
  ASSERT_EQ(out->GetNumberOfPoints(), cloud->GetNumberOfPoints());
  vtkDataArray* det = out->GetPointData()->GetArray("JacobianDeterminant");
  ASSERT_NE(det, nullptr);
  vtkDataArray* turned = out->GetPointData()->GetVectors();
  ASSERT_NE(turned, nullptr);
  const double h = 1e-5;
  vtkSmartPointer<vtkPolyData> shifted[3][2];
  for (int c = 0; c < 3; ++c)
  {
    for (int side = 0; side < 2; ++side)
    {
      auto copy = vtkSmartPointer<vtkPolyData>::New();
      copy->DeepCopy(cloud);
      for (vtkIdType i = 0; i < copy->GetNumberOfPoints(); ++i)
      {
        double p[3];
        copy->GetPoint(i, p);
        p[c] += side == 0 ? h : -h;
        copy->GetPoints()->SetPoint(i, p);
      }
      shifted[c][side] = run(copy, false);
      ASSERT_EQ(shifted[c][side]->GetNumberOfPoints(), cloud->GetNumberOfPoints());
    }
  }
  double worst = 0.0, farthest = 0.0, worstVector = 0.0;
  for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
  {
    double J[3][3];
    for (int c = 0; c < 3; ++c)
    {
      double a[3], b[3];
      shifted[c][0]->GetPoint(i, a);
      shifted[c][1]->GetPoint(i, b);
      for (int r = 0; r < 3; ++r)
      {
        J[r][c] = (a[r] - b[r]) / (2 * h);
      }
    }
    const double fd = vtkMath::Determinant3x3(J);
    double v[3], Jv[3], got[3];
    vectors->GetTuple(i, v);
    vtkMath::Multiply3x3(J, v, Jv);
    turned->GetTuple(i, got);
    worstVector = std::max(worstVector,
      std::sqrt(vtkMath::Distance2BetweenPoints(Jv, got)) / std::max(1e-3, vtkMath::Norm(Jv)));
    worst = std::max(worst, std::abs(det->GetTuple1(i) - fd));
    farthest = std::max(farthest, std::abs(fd - 1.0));
  }
  std::printf("wire det J against finite differences: largest difference %.1e (det J - 1 up to "
              "%.2f); J v: %.1e relative\n",
    worst, farthest, worstVector);
  EXPECT_GT(farthest, 0.2) << "the map changes volumes: the test can fail";
  EXPECT_LT(worst, 1e-7); // central differences of the output: measured 1.2e-9
  EXPECT_LT(worstVector, 1e-7);
}

TEST(WireDeformationFilter, ThreadsGiveTheSameResultAsOneThread)
{
  // 50 random wires, 20 segments each, over a cloud.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 3), step(-0.3, 0.3);
  std::vector<std::array<double, 3>> pts;
  for (int w = 0; w < 50; ++w)
  {
    std::array<double, 3> x = { u(rng), u(rng), u(rng) };
    for (int k = 0; k <= 20; ++k)
    {
      pts.push_back(x);
      for (auto& c : x)
      {
        c += step(rng);
      }
    }
  }
  auto wires = Curves(pts, 21);
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(wires);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double p[3];
    moved->GetPoint(i, p);
    moved->GetPoints()->SetPoint(i, p[0] + 0.2 * std::sin(p[1]), p[1], p[2] + 0.1 * std::cos(p[0]));
  }
  auto input = Cloud(20000, -3, 3);
  vtkNew<vtkWireDeformation> threaded;
  threaded->SetDropoffRadius(0.7);
  threaded->SetRotation(vtkWireDeformation::FRAME);
  threaded->SetLocalization(2.0);
  vtkNew<vtkPolyData> a;
  a->DeepCopy(RunWires(threaded, input, wires, moved));
  vtkSMPTools::Initialize(1);
  vtkNew<vtkWireDeformation> single;
  single->SetDropoffRadius(0.7);
  single->SetRotation(vtkWireDeformation::FRAME);
  single->SetLocalization(2.0);
  vtkPolyData* b = RunWires(single, input, wires, moved);
  vtkSMPTools::Initialize(0);
  EXPECT_EQ(MaxPointDistance(a, b), 0.0);
  EXPECT_GT(MaxPointDistance(a, input), 0.05);
}

TEST(WireDeformationFilter, DiagnosticsCountTheWiresInReach)
{
  auto wires = Curves({ { -2, 0, 0 }, { 2, 0, 0 }, { -2, 0.5, 0 }, { 2, 0.5, 0 } }, 2);
  auto input = Cloud(3, 0, 0);
  input->GetPoints()->SetPoint(0, 0.0, 0.25, 0.0); // both
  input->GetPoints()->SetPoint(1, 0.0, -0.5, 0.0); // the first
  input->GetPoints()->SetPoint(2, 0.0, 5.0, 0.0);  // none
  vtkNew<vtkWireDeformation> filter;
  filter->ComputeDiagnosticsOn();
  filter->SetInputData(0, input);
  filter->SetInputData(1, wires);
  filter->Update(); // no deformed wires: diagnostics of the identity
  auto* out = vtkPolyData::SafeDownCast(filter->GetOutput());
  auto* count = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray("WireInfluenceCount"));
  auto* falloff = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("WireFalloff"));
  ASSERT_NE(count, nullptr);
  ASSERT_NE(falloff, nullptr);
  EXPECT_EQ(count->GetValue(0), 2);
  EXPECT_EQ(count->GetValue(1), 1);
  EXPECT_EQ(count->GetValue(2), 0);
  EXPECT_NEAR(falloff->GetValue(1), Quartic(0.5), 1e-6);
  EXPECT_EQ(MaxPointDistance(out, input), 0.0);
}

TEST(WireDeformationFilter, BadInputGetsAClearError)
{
  auto input = Cloud(10, -1, 1);
  auto wire = StraightWire();
  vtkNew<MessageObserver> messages;
  {
    // The same counts, other connectivity: the polyline runs the other way.
    auto other = vtkSmartPointer<vtkPolyData>::New();
    other->DeepCopy(wire);
    vtkNew<vtkCellArray> reversed;
    reversed->InsertNextCell(9);
    for (vtkIdType k = 8; k >= 0; --k)
    {
      reversed->InsertCellPoint(k);
    }
    other->SetLines(reversed);
    vtkNew<vtkWireDeformation> filter;
    messages->Watch(filter);
    messages->Clear();
    vtkPolyData* out = RunWires(filter, input, wire, other);
    ASSERT_FALSE(messages->Errors.empty());
    EXPECT_NE(messages->Errors[0].find("same lines"), std::string::npos) << messages->Errors[0];
    EXPECT_EQ(out->GetNumberOfPoints(), 0);
  }
  {
    // No lines.
    vtkNew<vtkPolyData> points;
    points->SetPoints(wire->GetPoints());
    vtkNew<vtkWireDeformation> filter;
    messages->Watch(filter);
    messages->Clear();
    RunWires(filter, input, points, points);
    ASSERT_FALSE(messages->Errors.empty());
    EXPECT_NE(messages->Errors[0].find("no lines"), std::string::npos) << messages->Errors[0];
  }
  {
    // A non-positive radius, from the property and from the cell array.
    vtkNew<vtkWireDeformation> filter;
    messages->Watch(filter);
    messages->Clear();
    filter->SetDropoffRadius(0.0);
    const double delta[3] = { 0, 0, 1 };
    RunWires(filter, input, wire, Moved(wire, delta));
    ASSERT_FALSE(messages->Errors.empty());
    EXPECT_NE(messages->Errors[0].find("DropoffRadius is 0"), std::string::npos)
      << messages->Errors[0];
    filter->SetDropoffRadius(1.0);
    auto withArray = vtkSmartPointer<vtkPolyData>::New();
    withArray->DeepCopy(wire);
    vtkNew<vtkDoubleArray> radius;
    radius->SetName("DropoffRadius");
    radius->InsertNextValue(-2.0);
    withArray->GetCellData()->AddArray(radius);
    messages->Clear();
    RunWires(filter, input, withArray, Moved(withArray, delta));
    ASSERT_FALSE(messages->Errors.empty());
    EXPECT_NE(messages->Errors[0].find("wire 0 has the dropoff radius -2"), std::string::npos)
      << messages->Errors[0];
  }
  {
    // A missing twist array.
    vtkNew<vtkWireDeformation> filter;
    messages->Watch(filter);
    messages->Clear();
    filter->SetTwistArrayName("Nope");
    const double delta[3] = { 0, 0, 1 };
    RunWires(filter, input, wire, Moved(wire, delta));
    ASSERT_FALSE(messages->Errors.empty());
    EXPECT_NE(messages->Errors[0].find("'Nope'"), std::string::npos) << messages->Errors[0];
  }
  {
    // Zero-length segments: dropped with a warning, and the wire still works.
    auto repeated = Curves({ { -2, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 }, { 2, 0, 0 } }, 4);
    vtkNew<vtkWireDeformation> filter;
    messages->Watch(filter);
    messages->Clear();
    const double delta[3] = { 0, 0, 1 };
    input->GetPoints()->SetPoint(0, 0.5, 0.5, 0.0);
    input->Modified();
    vtkPolyData* out = RunWires(filter, input, repeated, Moved(repeated, delta));
    EXPECT_TRUE(messages->Errors.empty());
    ASSERT_FALSE(messages->Warnings.empty());
    EXPECT_NE(messages->Warnings[0].find("1 segments"), std::string::npos) << messages->Warnings[0];
    EXPECT_EQ(filter->GetNumberOfDroppedSegments(), 1);
    double q[3];
    out->GetPoint(0, q);
    EXPECT_NEAR(q[2], Quartic(0.5), 1e-12);
  }
}
} // namespace
