// vtkCageBuilder: cages around a closed mesh, a polygon soup made from a real mesh, and a
// point cloud, checked with VTK's own classes (vtkSelectEnclosedPoints for inside and
// closed-manifold, vtkImplicitPolyDataDistance for the clearance); the vertex count; the
// armadillo end to end through vtkCageDeformation; bad input.
#include "CageTestUtilities.h"
#include "DeformTestUtilities.h"
#include "vtkCageBuilder.h"
#include "vtkCageDeformation.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImplicitPolyDataDistance.h"
#include "vtkIntersectionPolyDataFilter.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkQuadricDecimation.h"
#include "vtkSelectEnclosedPoints.h"
#include "vtkSphereSource.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <random>
#include <string>

using deformtest::MessageObserver;

namespace
{
#define SKIP_WITHOUT_CGAL()                                                                        \
  if (!vtkCageBuilder::HasCGAL())                                                                  \
  GTEST_SKIP() << "Deform was built without CGAL (DEFORM_USE_CGAL=OFF)"

// The armadillo (Debian's libcgal-demo, extracted at configure time), or null.
vtkSmartPointer<vtkPolyData> Armadillo()
{
#ifdef DEFORM_TEST_ARMADILLO
  std::ifstream in(DEFORM_TEST_ARMADILLO);
  std::string off;
  int nv = 0, nf = 0, ne = 0;
  if (!(in >> off >> nv >> nf >> ne) || off != "OFF")
    return nullptr;
  cagetest::Points points(nv);
  for (auto& p : points)
    in >> p[0] >> p[1] >> p[2];
  cagetest::Polys polys(nf);
  for (auto& poly : polys)
  {
    int n = 0;
    in >> n;
    poly.resize(n);
    for (auto& id : poly)
      in >> id;
  }
  return in ? cagetest::MakePolyData(points, polys) : nullptr;
#else
  return nullptr;
#endif
}

vtkSmartPointer<vtkPolyData> Sphere(int resolution = 24)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(resolution);
  sphere->Update();
  return sphere->GetOutput();
}

double FieldValue(vtkPolyData* cage, const char* name)
{
  vtkDataArray* a = cage->GetFieldData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  return a ? a->GetTuple1(0) : -1;
}

// Every directed edge once and its reverse once: closed, manifold, consistently oriented.
bool ConsistentlyOriented(vtkPolyData* cage)
{
  std::map<std::pair<vtkIdType, vtkIdType>, int> count;
  for (const auto& t : cagetest::PolysOf(cage))
    for (std::size_t k = 0; k < t.size(); ++k)
      ++count[{ t[k], t[(k + 1) % t.size()] }];
  for (const auto& e : count)
  {
    auto r = count.find({ e.first.second, e.first.first });
    if (e.second != 1 || r == count.end() || r->second != 1)
      return false;
  }
  return !count.empty();
}

// Pairs of faces with no vertex in common that intersect (VTK's triangle-triangle test, all
// pairs): self-intersections away from shared vertices and edges.
int CountIntersectingFaces(vtkPolyData* cage)
{
  const cagetest::Points x = cagetest::PointsOf(cage);
  const cagetest::Polys t = cagetest::PolysOf(cage);
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
  {
    for (std::size_t j = i + 1; j < t.size(); ++j)
    {
      bool shared = false;
      for (vtkIdType a : t[i])
        for (vtkIdType b : t[j])
          shared = shared || a == b;
      if (shared)
        continue;
      Eigen::Vector3d p[6] = { x[t[i][0]], x[t[i][1]], x[t[i][2]], x[t[j][0]], x[t[j][1]],
        x[t[j][2]] };
      int coplanar = 0;
      double pt1[3], pt2[3], ids[2];
      count += vtkIntersectionPolyDataFilter::TriangleTriangleIntersection(p[0].data(), p[1].data(),
        p[2].data(), p[3].data(), p[4].data(), p[5].data(), coplanar, pt1, pt2, ids, 1e-12);
    }
  }
  return count;
}

// The cage and `points` checked independently of the builder.
void CheckCage(vtkPolyData* cage, vtkPointSet* points)
{
  ASSERT_GT(cage->GetNumberOfPolys(), 0);
  EXPECT_EQ(FieldValue(cage, "CageIsValid"), 1);
  EXPECT_EQ(FieldValue(cage, "CageNumberOfVertices"), cage->GetNumberOfPoints());
  EXPECT_EQ(FieldValue(cage, "CageNumberOfFaces"), cage->GetNumberOfPolys());
  EXPECT_EQ(vtkSelectEnclosedPoints::IsSurfaceClosed(cage), 1); // closed and manifold
  EXPECT_TRUE(ConsistentlyOriented(cage));
  EXPECT_GT(cagetest::SignedVolume(cage), 0); // outward
  EXPECT_EQ(CountIntersectingFaces(cage), 0);

  vtkNew<vtkSelectEnclosedPoints> select;
  select->SetSurfaceData(cage);
  select->SetInputData(points);
  select->CheckSurfaceOn();
  select->SetTolerance(1e-9);
  select->Update();
  vtkIdType outside = 0;
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
    outside += select->IsInside(i) ? 0 : 1;
  EXPECT_EQ(outside, 0) << "of " << points->GetNumberOfPoints() << " points";

  // Clearance: VTK's signed distance (negative inside) at every input point.
  vtkNew<vtkImplicitPolyDataDistance> distance;
  distance->SetInput(cage);
  const double required = FieldValue(cage, "CageRequiredClearance");
  const double reported = FieldValue(cage, "CageMinimumClearance");
  EXPECT_GT(required, 0);
  double closest = 1e300;
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    const double d = distance->EvaluateFunction(x);
    EXPECT_LT(d, 0) << "point " << i;
    closest = std::min(closest, -d);
  }
  EXPECT_GE(closest, required * (1 - 1e-6));
  EXPECT_NEAR(closest, reported, 1e-6 * cagetest::Diagonal(cage));
}

bool Mentions(const std::vector<std::string>& messages, const std::string& word)
{
  return std::any_of(messages.begin(), messages.end(),
    [&](const std::string& m) { return m.find(word) != std::string::npos; });
}

// A soup from `mesh`: each triangle with its own points (one component each), a third
// duplicated reversed (edges of four triangles), shuffled, and three fins on one edge.
vtkSmartPointer<vtkPolyData> Soup(vtkPolyData* mesh, unsigned seed)
{
  const cagetest::Points x = cagetest::PointsOf(mesh);
  cagetest::Points points;
  cagetest::Polys polys;
  std::mt19937 rng(seed);
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
  {
    const vtkIdType i = static_cast<vtkIdType>(points.size());
    points.insert(points.end(), { a, b, c });
    polys.push_back({ i, i + 1, i + 2 });
  };
  for (const auto& t : cagetest::PolysOf(mesh))
  {
    for (std::size_t k = 1; k + 1 < t.size(); ++k)
    {
      add(x[t[0]], x[t[k]], x[t[k + 1]]);
      if (rng() % 3 == 0)
        add(x[t[0]], x[t[k + 1]], x[t[k]]);
    }
  }
  const auto first = cagetest::PolysOf(mesh).front();
  const Eigen::Vector3d a = x[first[0]], b = x[first[1]];
  const double l = (b - a).norm();
  for (const Eigen::Vector3d& dir :
    { Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1) })
    add(a, b, 0.5 * (a + b) + 2 * l * dir);
  std::shuffle(polys.begin(), polys.end(), rng);
  return cagetest::MakePolyData(points, polys);
}
} // namespace

TEST(CageBuilder, ClosedMesh)
{
  SKIP_WITHOUT_CGAL();
  auto sphere = Sphere();
  vtkNew<vtkCageBuilder> builder;
  builder->SetInputData(sphere);
  builder->SetAlpha(0.05);
  builder->SetTargetNumberOfVertices(80);
  builder->Update();
  CheckCage(builder->GetOutput(), sphere);
  EXPECT_TRUE(builder->GetCageIsValid());
  EXPECT_GT(builder->GetMinimumClearance(), 0);
}

TEST(CageBuilder, PolygonSoupOfARealMesh)
{
  SKIP_WITHOUT_CGAL();
  auto mesh = Armadillo();
  if (mesh)
  {
    vtkNew<vtkQuadricDecimation> decimate; // keep the test quick (and the ASan build)
    decimate->SetInputData(mesh);
    decimate->SetTargetReduction(0.95);
    decimate->Update();
    mesh = decimate->GetOutput();
  }
  else
  {
    mesh = Sphere(16); // without libcgal-demo
  }
  auto soup = Soup(mesh, 11);
  ASSERT_GT(soup->GetNumberOfPolys(), mesh->GetNumberOfPolys());
  vtkNew<vtkCageBuilder> builder;
  builder->SetInputData(soup);
  builder->SetAlpha(0.03);
  builder->SetTargetNumberOfVertices(150);
  vtkNew<MessageObserver> messages;
  messages->Watch(builder);
  builder->Update();
  EXPECT_TRUE(messages->Errors.empty());
  CheckCage(builder->GetOutput(), soup);
  const double k = builder->GetOutput()->GetNumberOfPoints();
  EXPECT_TRUE((k >= 120 && k <= 180) || Mentions(messages->Warnings, "too small")) << k;
}

TEST(CageBuilder, PointCloud)
{
  SKIP_WITHOUT_CGAL();
  // Points on and near an ellipsoid, as vertex cells.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  cagetest::Points x;
  for (int i = 0; i < 1500; ++i)
  {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    x.push_back(d.cwiseProduct(Eigen::Vector3d(1.5, 1.0, 0.6)) * (1 + 0.01 * g(rng)));
  }
  auto cloud = cagetest::PointCloud(x);
  vtkNew<vtkCageBuilder> builder;
  builder->SetInputData(cloud);
  builder->SetAlpha(0.02);
  builder->SetOffset(0.04);
  builder->SetTargetNumberOfVertices(150);
  builder->SetSmoothingIterations(2);
  builder->Update();
  CheckCage(builder->GetOutput(), cloud);
}

TEST(CageBuilder, VertexCountWithinTwentyPercentOrWarning)
{
  SKIP_WITHOUT_CGAL();
  auto sphere = Sphere();
  for (int target : { 6, 40, 120 })
  {
    vtkNew<vtkCageBuilder> builder;
    builder->SetInputData(sphere);
    builder->SetAlpha(0.05);
    builder->SetTargetNumberOfVertices(target);
    vtkNew<MessageObserver> messages;
    messages->Watch(builder);
    builder->Update();
    const double k = builder->GetOutput()->GetNumberOfPoints();
    const bool within = k >= 0.8 * target && k <= 1.2 * target;
    EXPECT_TRUE(within || Mentions(messages->Warnings, "too small")) << target << ": " << k;
    EXPECT_EQ(within, !Mentions(messages->Warnings, "too small")) << target << ": " << k;
    EXPECT_EQ(FieldValue(builder->GetOutput(), "CageIsValid"), 1);
    if (target == 6)
    {
      EXPECT_FALSE(within); // a 6-vertex cage cannot keep a sphere within 1% of its size
    }
  }
  // Reduction ratio: a tenth of the wrap's vertices.
  vtkNew<vtkCageBuilder> ratio;
  ratio->SetInputData(sphere);
  ratio->SetAlpha(0.05);
  ratio->SetTargetModeToReductionRatio();
  ratio->SetReductionRatio(0.2);
  vtkNew<MessageObserver> messages;
  messages->Watch(ratio);
  ratio->Update();
  const double wrap = FieldValue(ratio->GetOutput(), "CageWrapNumberOfVertices");
  const double k = ratio->GetOutput()->GetNumberOfPoints();
  // The target is the rounded ratio of the wrap; over 20% above it, the builder warns.
  const double target = std::round(0.2 * wrap);
  const bool within = k <= 1.2 * target;
  EXPECT_EQ(within, !Mentions(messages->Warnings, "too small")) << k << " of " << wrap;
  EXPECT_NEAR(k, 0.2 * wrap, 0.3 * 0.2 * wrap) << "near the ratio, with or without a warning";
}

TEST(CageBuilder, ArmadilloEndToEndIdentity)
{
  SKIP_WITHOUT_CGAL();
  auto armadillo = Armadillo();
  if (!armadillo)
    GTEST_SKIP() << "libcgal-demo's armadillo is not installed";
  vtkNew<vtkCageBuilder> builder;
  builder->SetInputData(armadillo);
  builder->SetAlpha(0.02);
  builder->SetTargetNumberOfVertices(200);
  builder->Update();
  vtkPolyData* cage = builder->GetOutput();
  EXPECT_EQ(FieldValue(cage, "CageIsValid"), 1);
  EXPECT_NEAR(cage->GetNumberOfPoints(), 200, 40);

  vtkNew<vtkCageDeformation> deform;
  deform->SetInputData(armadillo);
  deform->SetInputConnection(1, builder->GetOutputPort());
  deform->SetInputConnection(2, builder->GetOutputPort());
  deform->Update();
  auto* out = vtkPointSet::SafeDownCast(deform->GetOutput());
  ASSERT_EQ(out->GetNumberOfPoints(), armadillo->GetNumberOfPoints());
  EXPECT_LE(deformtest::MaxPointDistance(out, armadillo), 1e-12 * cagetest::Diagonal(armadillo));

  // And the cage does move it: a translated cage translates the armadillo.
  auto moved = cagetest::Moved(cage,
    [](const Eigen::Vector3d& p) -> Eigen::Vector3d
    {
      return p +
        Eigen::Vector3d(3, -2, 1); // (an explicit type: no Eigen expression of a temporary)
    });
  deform->SetInputData(2, moved);
  deform->Update();
  out = vtkPointSet::SafeDownCast(deform->GetOutput());
  ASSERT_EQ(out->GetNumberOfPoints(), armadillo->GetNumberOfPoints());
  double worst = 0;
  for (vtkIdType i = 0; i < armadillo->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    armadillo->GetPoint(i, a);
    out->GetPoint(i, b);
    worst = std::max(worst,
      (Eigen::Vector3d(b[0] - a[0], b[1] - a[1], b[2] - a[2]) - Eigen::Vector3d(3, -2, 1)).norm());
  }
  // Measured 6e-10 of the diagonal: the output's float points.
  EXPECT_LT(worst, 1e-8 * cagetest::Diagonal(armadillo));
}

TEST(CageBuilder, BadInput)
{
  vtkNew<vtkCageBuilder> builder;
  vtkNew<MessageObserver> messages;
  messages->Watch(builder);
  if (!vtkCageBuilder::HasCGAL())
  {
    builder->SetInputData(Sphere());
    builder->Update();
    EXPECT_TRUE(Mentions(messages->Errors, "DEFORM_USE_CGAL=OFF"));
    EXPECT_EQ(builder->GetOutput()->GetNumberOfPoints(), 0);
    return;
  }

  vtkNew<vtkPolyData> empty;
  builder->SetInputData(empty);
  builder->Update();
  EXPECT_TRUE(Mentions(messages->Errors, "empty")) << messages->Errors.size();
  EXPECT_EQ(builder->GetOutput()->GetNumberOfPoints(), 0);

  messages->Clear();
  builder->SetInputData(cagetest::PointCloud({ Eigen::Vector3d(1, 2, 3) }));
  builder->Update();
  EXPECT_TRUE(Mentions(messages->Errors, "at one place"));
  EXPECT_EQ(builder->GetOutput()->GetNumberOfPoints(), 0);

  messages->Clear();
  cagetest::Points line;
  for (int i = 0; i < 15; ++i)
    line.emplace_back(0.2 * i, 0.1 * i, 0.0);
  auto collinear = cagetest::PointCloud(line);
  builder->SetInputData(collinear);
  builder->SetAlpha(0.05);
  builder->SetTargetNumberOfVertices(30);
  builder->Update();
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_TRUE(Mentions(messages->Warnings, "collinear"));
  CheckCage(builder->GetOutput(), collinear); // a thin tube, still a valid cage
}

TEST(CageBuilder, TheIndependentChecksCatchBadCages)
{
  // The cube with a corner pushed through the opposite side: self-intersecting; the cube
  // turned inside out: negative volume; the cube without a face: open.
  auto cube = cagetest::Cube();
  auto pierced = cagetest::Moved(cube,
    [](const Eigen::Vector3d& p) -> Eigen::Vector3d
    { return p == Eigen::Vector3d(1, 1, 1) ? Eigen::Vector3d(-2, -2, -2) : p; });
  EXPECT_GT(CountIntersectingFaces(pierced), 0);
  EXPECT_EQ(CountIntersectingFaces(cube), 0);
  cagetest::Polys flipped = cagetest::PolysOf(cube);
  for (auto& t : flipped)
    std::reverse(t.begin(), t.end());
  auto inside = cagetest::MakePolyData(cagetest::PointsOf(cube), flipped);
  EXPECT_LT(cagetest::SignedVolume(inside), 0);
  EXPECT_TRUE(ConsistentlyOriented(inside));
  flipped.pop_back();
  auto open = cagetest::MakePolyData(cagetest::PointsOf(cube), flipped);
  EXPECT_FALSE(ConsistentlyOriented(open));
  EXPECT_EQ(vtkSelectEnclosedPoints::IsSurfaceClosed(open), 0);
}
