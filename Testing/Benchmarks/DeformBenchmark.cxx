// On-demand benchmark (not a test): each Deform filter beside its nearest VTK peer, run in
// the same process, the agreement of the two results printed beside every ratio where the
// peer computes the same thing.
//
// Usage: DeformBenchmark [barr|rbf|cage|normals|ffd|wire|multiblock|cagebuilder|skin|bbw|all]
//                        [--vtk-2000] [--mesh FILE.vtp] [number of points ...]
//   'all' runs every mode but bbw. --mesh adds that surface to rbf, ffd, cage and
//   cagebuilder, and bbw needs it (the demo writes the armadillo to
//   build/demo/armadillo.vtp). Default 1M points (barr: 1M and 10M).
//
//   barr: Barr's twist/bend/taper; vtkWarpVector on the same points is the floor (the cost
//         of touching every point once, a different map: no agreement).
//   rbf:  RBF handle deformation vs vtkThinPlateSplineTransform (basis R) through
//         vtkTransformFilter, like with like: Deform's biharmonic r at 500 and 1000 centres
//         (2000 with --vtk-2000: many minutes), with the agreement; Deform's r^3 at 500,
//         1000 and 2000 centres and 10000 Wendland centres have no VTK peer.
//   cage: cage deformation with a 322-vertex cage (a sphere around the data) for each
//         coordinate type vs vtkDeformPointSet (its first execution binds, the next
//         follows the moved cage), with memory per point and the redeform's bandwidth
//         against a plain threaded copy of the same number of bytes (1M points in a ball);
//         Green coordinates, which VTK lacks, against the paper's Algorithm 1 evaluated one
//         point at a time (the bind before; on every 20th point, with the agreement);
//         harmonic coordinates stored per tetrahedron and per point at two mesh sizes.
//   normals: the same cage on a surface with point normals (--mesh, or a 25,600-point
//         sphere): bind and re-deform for each coordinate type without normals, with
//         normals from the stored gradients, and with finite differences at every update.
//   ffd:  lattice deformation with 4^3, 8^3 and 16^3 control points and each basis; the
//         cubic B-spline rows vs vtkBSplineTransform through vtkTransformFilter (BorderMode
//         Zero), with the agreement.
//   wire: wire deformation with 1 and 100 wires; vtkStaticCellLocator's closest-point
//         queries as a reference for the bind (VTK has no wire deformer) and vtkWarpVector
//         as the floor.
//   multiblock: a cage (mean value, 322 vertices) animated over 20 frames on the input as
//         one block and split into 10 blocks: bind, time per frame, binds in all, the
//         ratio per frame and the agreement (1M points in a ball).
//   cagebuilder: vtkCageBuilder (alpha wrap + enclosing simplification, CGAL) on the mesh at
//         200 and 1000 target vertices, and on a point cloud sampled on the mesh's surface,
//         with CPU/wall; vtkHull (4 recursive sphere-plane levels) as a reference only.
//   skin: skinning with 20 point handles (random rigid 4x4 each), 4 and 20 influences per
//         point, LBS and DQS; the LBS rows vs vtkWeightedTransformFilter on the same float
//         weights and transforms (its transform-index form for 4 influences, dense for 20),
//         from scratch and for a re-pose, with the agreement; DQS has no VTK peer.
//   bbw:  bounded biharmonic skinning weights (vtkSkinningWeights) on the tetrahedralised
//         --mesh surface (needs TetGen) with 10 point handles and with a 20-bone skeleton:
//         TetGen time, weights time, peak memory (VmHWM growth), CPU/wall; VTK has no
//         skinning-weight filter, so vtkDelaunay3D on the same points is timed as the
//         nearest built-in (a tetrahedralisation without the solve). The comparison with
//         libigl's bbw on the same tetrahedra is Testing/Benchmarks/bbw_benchmark.py.
//
// Timing (W: one warm-up; B3: the best of 3; 1x: one cold run), as each table's footnote
// repeats:
//   barr         every column W+B3, vtkWarpVector too
//   rbf          every column 1x, VTK included
//   cage         bind 1x; re-deform W+B3; vtkDeformPointSet bind 1x, re-deform W+B3;
//                the copy W+B3
//   normals      bind 1x; re-deform W+B3; re-deform with finite differences 1x
//   ffd, skin    bind 1x; deform W+B3; the VTK peer W+B3 (serial)
//   wire         bind+1st 1x; deform W+B3 (without and with vectors); the VTK query 1x on
//                every 10th point, x10
//   multiblock   bind 1x; per frame, the mean of 19 updates
//   cagebuilder, bbw   every step 1x
#include "CageGeometry.h"
#include "DeformCellUtilities.h"
#include "DeformEigenAdapters.h"
#include "GreenCage.h"
#include "GreenCoordinates.h"
#include "RBFInterpolant.h"
#include "SparseCholesky.h"
#include "TetrahedralFEM.h"
#include "vtkCageBuilder.h"
#include "vtkSkinningWeights.h"
#ifdef DEFORM_HAS_TETGEN
#include "TetrahedralDomain.h"
#endif
#include "vtkCageDeformation.h"
#include "vtkCellArray.h"
#include "vtkDeformationFilter.h"
#include "vtkDelaunay3D.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkGlobalDeformation.h"
#include "vtkLatticeDeformation.h"
#include "vtkQuadricDecimation.h"
#include "vtkRBFDeformation.h"
#include "vtkSkinningDeformation.h"
#include "vtkStaticCellLocator.h"
#include "vtkUnstructuredGrid.h"
#include "vtkWireDeformation.h"
#include <fstream>

#include "vtkBSplineTransform.h"
#include "vtkCellArray.h"
#include "vtkDeformPointSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkHull.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkSMPTools.h"
#include "vtkSphereSource.h"
#include "vtkStructuredGrid.h"
#include "vtkThinPlateSplineTransform.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedShortArray.h"
#include "vtkWarpVector.h"
#include "vtkWeightedTransformFilter.h"
#include "vtkXMLPolyDataReader.h"

#include <sys/resource.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace
{
double CpuSeconds()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
    1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

struct Timing
{
  double Wall = 1e300; // best of the repetitions
  double CpuPerWall = 0;
};

// Best wall time of `repeats` runs of `run` (after one warm-up), and CPU/wall of that run.
Timing Measure(int threads, const std::function<void()>& run, int repeats = 3)
{
  Timing best;
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ threads },
    [&]
    {
      run();
      for (int r = 0; r < repeats; ++r)
      {
        const double cpu0 = CpuSeconds();
        const auto t0 = std::chrono::steady_clock::now();
        run();
        const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu = CpuSeconds() - cpu0;
        if (wall < best.Wall)
        {
          best.Wall = wall;
          best.CpuPerWall = cpu / wall;
        }
      }
    });
  return best;
}

// A deformation filter's timings: the first update (bind + first evaluation), then the
// update after its deformed control `moved` changes, on all cores and on one thread.
struct DeformTimings
{
  double Bind = 0;
  Timing All, One;
};
DeformTimings TimeDeformation(vtkAlgorithm* filter, vtkDataObject* moved, int cores)
{
  DeformTimings t;
  const auto t0 = std::chrono::steady_clock::now();
  filter->Update();
  t.Bind = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto redeform = [&]
  {
    moved->Modified();
    filter->Update();
  };
  t.All = Measure(cores, redeform);
  t.One = Measure(1, redeform);
  return t;
}

vtkSmartPointer<vtkPolyData> MakeCloud(vtkIdType n)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(n);
  vtkNew<vtkFloatArray> vectors;
  vectors->SetName("Motion");
  vectors->SetNumberOfComponents(3);
  vectors->SetNumberOfTuples(n);
  float* x = static_cast<vtkFloatArray*>(points->GetData())->GetPointer(0);
  float* v = vectors->GetPointer(0);
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(1);
  for (vtkIdType i = 0; i < 3 * n; ++i)
  {
    x[i] = static_cast<float>(random->GetNextRangeValue(-1, 1));
    v[i] = static_cast<float>(0.01 * x[i]);
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  cloud->GetPointData()->SetVectors(vectors);
  return cloud;
}

struct Row
{
  std::string Name;
  Timing One;
  Timing All;
};

void Print(vtkIdType n, const std::vector<Row>& rows, int cores)
{
  const Row& floor = rows.front();
  std::printf("\n%lld points (float), %d cores, backend %s\n", static_cast<long long>(n), cores,
    vtkSMPTools::GetBackend());
  std::printf("%-24s %12s %12s %10s %10s %10s %10s\n", "filter", "Mpts/s 1T", "Mpts/s allT",
    "speedup", "cpu/wall", "x warp 1T", "x warp allT");
  for (const Row& r : rows)
  {
    std::printf("%-24s %12.1f %12.1f %10.2f %10.2f %10.2f %10.2f\n", r.Name.c_str(),
      n / r.One.Wall / 1e6, n / r.All.Wall / 1e6, r.One.Wall / r.All.Wall, r.All.CpuPerWall,
      r.One.Wall / floor.One.Wall, r.All.Wall / floor.All.Wall);
  }
}

double Seconds(const std::function<void()>& run)
{
  const auto t0 = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// k centres spread through the input's bounding box, and targets: the centres in the top
// fifth (along z) lifted by `lift` times the box height, the rest pinned.
void MakeCentres(int k, const double bounds[6], vtkPolyData* rest, vtkPolyData* moved, double lift)
{
  vtkNew<vtkPoints> a;
  vtkNew<vtkPoints> b;
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(7);
  const double height = bounds[5] - bounds[4];
  for (int j = 0; j < k; ++j)
  {
    double x[3];
    for (int d = 0; d < 3; ++d)
    {
      const double pad = 0.1 * (bounds[2 * d + 1] - bounds[2 * d]);
      x[d] = random->GetNextRangeValue(bounds[2 * d] - pad, bounds[2 * d + 1] + pad);
    }
    a->InsertNextPoint(x);
    const double top = bounds[5] - 0.2 * height;
    b->InsertNextPoint(x[0], x[1], x[2] + (x[2] > top ? lift * (x[2] - top) : 0.0));
  }
  rest->SetPoints(a);
  moved->SetPoints(b);
}

void BenchmarkBarr(const std::vector<vtkIdType>& sizes, int cores)
{
  for (vtkIdType n : sizes)
  {
    auto cloud = MakeCloud(n);
    std::vector<Row> rows;
    auto time = [&](const std::string& name, vtkAlgorithm* filter)
    {
      auto run = [filter]
      {
        filter->Modified();
        filter->Update();
      };
      rows.push_back({ name, Measure(1, run), Measure(cores, run) });
    };

    vtkNew<vtkWarpVector> warp;
    warp->SetInputData(cloud);
    warp->SetScaleFactor(1.0);
    time("vtkWarpVector", warp);

    const char* modes[] = { "twist", "bend", "taper" };
    for (int mode = vtkGlobalDeformation::TWIST; mode <= vtkGlobalDeformation::TAPER; ++mode)
    {
      vtkNew<vtkGlobalDeformation> barr;
      barr->SetInputData(cloud);
      barr->SetMode(mode);
      barr->SetRate(mode == vtkGlobalDeformation::TAPER ? 0.2 : 30);
      barr->TransformVectorsOff(); // points only, as vtkWarpVector
      time(std::string("GlobalDeformation ") + modes[mode], barr);
    }
    {
      vtkNew<vtkGlobalDeformation> barr;
      barr->SetInputData(cloud);
      barr->SetRate(30);
      time("  twist + vectors by J", barr);
    }
    Print(n, rows, cores);
  }
}

double MaxDistance(vtkPointSet* a, vtkPointSet* b);

void BenchmarkRBF(vtkPolyData* cloud, const std::string& what, int cores, bool vtk2000)
{
  const vtkIdType n = cloud->GetNumberOfPoints();
  double bounds[6];
  cloud->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  std::printf("\nRBF handle deformation on %s, %lld points, %d cores, backend %s\n", what.c_str(),
    static_cast<long long>(n), cores, vtkSMPTools::GetBackend());
  std::printf("%-30s %8s %8s %10s %10s %10s %12s %12s %10s %8s\n", "centres / kernel", "fit",
    "solve", "bind+eval", "re-deform", "1 thread", "VTK TPS", "VTK / ours", "vs VTK", "Mpts/s");
  struct Case
  {
    int Centres;
    int Kernel;
    const char* Name;
    bool CompareWithVTK;
  };
  // Like with like: VTK's thin-plate spline with basis R is phi(r) = r plus a linear
  // polynomial, Deform's biharmonic kernel; only those rows run VTK, and the agreement of
  // the two results is printed beside the ratio. VTK's solve is O(k^3) in a plain LU and
  // took 7 s at 500 centres and 86 s at 1000 here, so the 2000-centre comparison runs only
  // on request (--vtk-2000, many minutes). The r^3 (Deform's default) and Wendland rows
  // have no VTK peer.
  const Case cases[] = { { 500, vtkRBFDeformation::BIHARMONIC, "biharmonic r (= VTK's R)", true },
    { 1000, vtkRBFDeformation::BIHARMONIC, "biharmonic r (= VTK's R)", true },
    { 2000, vtkRBFDeformation::BIHARMONIC, "biharmonic r (= VTK's R)", vtk2000 },
    { 500, vtkRBFDeformation::TRIHARMONIC, "triharmonic r^3", false },
    { 1000, vtkRBFDeformation::TRIHARMONIC, "triharmonic r^3", false },
    { 2000, vtkRBFDeformation::TRIHARMONIC, "triharmonic r^3", false },
    { 10000, vtkRBFDeformation::WENDLAND, "Wendland, r = 0.06 diag", false } };
  for (const Case& c : cases)
  {
    vtkNew<vtkPolyData> rest;
    vtkNew<vtkPolyData> moved;
    MakeCentres(c.Centres, bounds, rest, moved, 0.5);
    vtkNew<vtkTrivialProducer> targets;
    targets->SetOutput(moved);
    vtkNew<vtkRBFDeformation> rbf;
    rbf->SetInputData(0, cloud);
    rbf->SetInputData(1, rest);
    rbf->SetInputConnection(2, targets->GetOutputPort());
    rbf->SetKernel(c.Kernel);
    rbf->SetSupportRadius(0.06 * diagonal);
    const double first = Seconds([&] { rbf->Update(); });
    // Move the targets: a re-solve and an evaluation, no new factorisation.
    vtkNew<vtkPolyData> moved2;
    vtkNew<vtkPolyData> unused;
    MakeCentres(c.Centres, bounds, unused, moved2, 0.8);
    targets->SetOutput(moved2);
    const double again = Seconds([&] { rbf->Update(); });
    double single = 0;
    vtkSMPTools::LocalScope(vtkSMPTools::Config{ 1 },
      [&]
      {
        targets->SetOutput(moved);
        single = Seconds([&] { rbf->Update(); });
      });
    double vtk = 0, agreement = 0;
    if (c.CompareWithVTK)
    {
      vtkNew<vtkThinPlateSplineTransform> tps;
      tps->SetSourceLandmarks(rest->GetPoints());
      tps->SetTargetLandmarks(moved->GetPoints());
      tps->SetBasisToR();
      vtkNew<vtkTransformFilter> apply;
      apply->SetInputData(cloud);
      apply->SetTransform(tps);
      vtk = Seconds([&] { apply->Update(); });
      // The last update above was for the same targets (`moved`).
      agreement =
        MaxDistance(vtkPointSet::SafeDownCast(rbf->GetOutputDataObject(0)), apply->GetOutput());
    }
    // The core alone: factorisation (fit) and one back-substitution (solve).
    Eigen::MatrixX3d centres(c.Centres, 3);
    Eigen::MatrixX3d displacement(c.Centres, 3);
    for (int j = 0; j < c.Centres; ++j)
    {
      double x[3];
      double y[3];
      rest->GetPoint(j, x);
      moved->GetPoint(j, y);
      centres.row(j) << x[0], x[1], x[2];
      displacement.row(j) << y[0] - x[0], y[1] - x[1], y[2] - x[2];
    }
    deform::RBFOptions parameters;
    parameters.Kernel = static_cast<deform::RBFKernel>(c.Kernel);
    parameters.SupportRadius = 0.06 * diagonal;
    deform::RBFInterpolant interpolant;
    const double fit = Seconds([&] { interpolant.Fit(centres, parameters); });
    const double solve = Seconds([&] { interpolant.Solve(displacement); });
    char label[64];
    std::snprintf(label, sizeof(label), "%5d %s", c.Centres, c.Name);
    if (vtk > 0)
    {
      std::printf("%-30s %7.3fs %7.4fs %9.3fs %9.3fs %9.3fs %11.3fs %11.1fx %10.1e %8.2f\n", label,
        fit, solve, first, again, single, vtk, vtk / first, agreement, n / again / 1e6);
    }
    else
    {
      std::printf("%-30s %7.3fs %7.4fs %9.3fs %9.3fs %9.3fs %12s %12s %10s %8.2f\n", label, fit,
        solve, first, again, single, "-", "-", "-", n / again / 1e6);
    }
  }
  std::printf("fit, solve: deform::RBFInterpolant alone (factorisation; one back-substitution).\n"
              "bind+eval: first update (factorisation, solve, evaluation); re-deform: update\n"
              "after the targets move (solve and evaluation only); 1 thread: re-deform on one\n"
              "thread; VTK TPS: vtkThinPlateSplineTransform (basis R, the same kernel r) through\n"
              "vtkTransformFilter, end to end, compared with our bind+eval; vs VTK: the largest\n"
              "distance between the two results. Every column is one cold run.\n");
}
// A sphere cage of 322 vertices (640 triangles) around `bounds`, and the same cage moved:
// each vertex displaced smoothly (a twist about z plus a bulge), a non-affine edit.
void MakeCage(const double bounds[6], vtkPolyData* rest, vtkPolyData* moved)
{
  const double centre[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  const double halfDiagonal = 0.5 *
    std::sqrt(std::pow(bounds[1] - bounds[0], 2) + std::pow(bounds[3] - bounds[2], 2) +
      std::pow(bounds[5] - bounds[4], 2));
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(centre[0], centre[1], centre[2]);
  sphere->SetRadius(1.1 * halfDiagonal);
  sphere->SetThetaResolution(20);
  sphere->SetPhiResolution(18);
  sphere->Update();
  rest->DeepCopy(sphere->GetOutput());
  rest->GetPointData()->Initialize();
  moved->DeepCopy(rest);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double p[3];
    rest->GetPoint(i, p);
    const double z = (p[2] - centre[2]) / halfDiagonal;
    const double angle = 0.4 * z;
    const double x = p[0] - centre[0], y = p[1] - centre[1];
    const double bulge = 1.0 + 0.15 * (1.0 - z * z);
    moved->GetPoints()->SetPoint(i, centre[0] + bulge * (std::cos(angle) * x - std::sin(angle) * y),
      centre[1] + bulge * (std::sin(angle) * x + std::cos(angle) * y),
      p[2] + 0.1 * halfDiagonal * z);
  }
}

// n random points in the unit ball (those of MakeCloud outside it pulled onto its sphere).
vtkSmartPointer<vtkPolyData> MakeBall(vtkIdType n)
{
  auto cloud = MakeCloud(n);
  cloud->GetPointData()->SetVectors(nullptr);
  float* x = static_cast<vtkFloatArray*>(cloud->GetPoints()->GetData())->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    float* p = x + 3 * i;
    const float r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (r > 1.0f)
    {
      p[0] /= r, p[1] /= r, p[2] /= r; // onto the unit sphere, inside the cage
    }
  }
  cloud->GetPoints()->Modified();
  return cloud;
}

double MaxDistance(vtkPointSet* a, vtkPointSet* b)
{
  if (!a || !b || a->GetNumberOfPoints() == 0 || a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return std::numeric_limits<double>::quiet_NaN(); // a failed run shows as nan
  }
  double worst = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    a->GetPoint(i, x);
    b->GetPoint(i, y);
    worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(x, y)));
  }
  return worst;
}

// Best-of-3 time of a threaded copy of `bytes` bytes: the memory bandwidth floor.
double CopySeconds(std::size_t bytes)
{
  const std::size_t n = bytes / sizeof(double);
  std::vector<double> from(n, 1.0), to(n, 0.0);
  double best = 1e300;
  for (int r = 0; r < 4; ++r)
  {
    const double t = Seconds(
      [&]
      {
        vtkSMPTools::For(0, static_cast<vtkIdType>(n), 1 << 16,
          [&](vtkIdType b, vtkIdType e)
          { std::copy(from.data() + b, from.data() + e, to.data() + b); });
      });
    best = r > 0 ? std::min(best, t) : best; // the first run pays the page faults
  }
  return best;
}

// Green coordinates have no VTK peer. The nearest is the paper's own Algorithm 1 (six
// GCTriInt calls per face), one point at a time (deform::GreenCoordinates, the bind before
// GreenCage): both threaded alike on every 20th point of the input, scaled by 20, with the
// largest difference of their coefficients on the first 1000 of those points.
void BenchmarkGreenAlgorithm1(vtkPointSet* input, vtkPolyData* cage)
{
  const vtkIdType k = cage->GetNumberOfPoints();
  const Eigen::MatrixX3d V = deform::PointsToEigen(cage);
  Eigen::MatrixX3i T = deform::FanTriangulation(cage->GetPolys());
  if (deform::SignedVolume(V, T) < 0)
  {
    T.col(1).swap(T.col(2));
  }
  constexpr vtkIdType every = 20;
  const vtkIdType n = input->GetNumberOfPoints();
  const vtkIdType sample = (n + every - 1) / every;
  std::vector<double> points(3 * static_cast<std::size_t>(sample));
  for (vtkIdType i = 0; i < sample; ++i)
  {
    input->GetPoint(i * every, points.data() + 3 * i);
  }
  const deform::GreenCage prepared(V, T);
  const std::size_t S = static_cast<std::size_t>(k + T.rows());
  const double algorithm1 = every *
    Seconds(
      [&]
      {
        vtkSMPTools::For(0, sample, 16,
          [&](vtkIdType b, vtkIdType e)
          {
            Eigen::VectorXd phi, psi;
            for (vtkIdType i = b; i < e; ++i)
            {
              deform::GreenCoordinates(
                V, T, Eigen::Map<const Eigen::Vector3d>(points.data() + 3 * i), phi, psi);
            }
          });
      });
  const double batched = every *
    Seconds(
      [&]
      {
        vtkSMPTools::For(0, sample, 64,
          [&](vtkIdType b, vtkIdType e)
          {
            std::vector<double> rows(64 * S);
            for (vtkIdType first = b; first < e; first += 64)
            {
              const vtkIdType count = std::min<vtkIdType>(64, e - first);
              prepared.Coordinates(
                points.data() + 3 * first, static_cast<std::size_t>(count), rows.data(), nullptr);
            }
          });
      });
  const vtkIdType compared = std::min<vtkIdType>(1000, sample);
  std::vector<double> rows(static_cast<std::size_t>(compared) * S);
  prepared.Coordinates(points.data(), static_cast<std::size_t>(compared), rows.data(), nullptr);
  double difference = 0.0;
  for (vtkIdType i = 0; i < compared; ++i)
  {
    Eigen::VectorXd phi, psi;
    deform::GreenCoordinates(
      V, T, Eigen::Map<const Eigen::Vector3d>(points.data() + 3 * i), phi, psi);
    for (Eigen::Index j = 0; j < k; ++j)
    {
      difference = std::max(difference, std::abs(phi[j] - rows[i * S + j]));
    }
    for (Eigen::Index j = 0; j < T.rows(); ++j)
    {
      difference = std::max(difference, std::abs(psi[j] - rows[i * S + k + j]));
    }
  }
  std::printf("green, the coordinates alone (every %lld-th point timed, x%lld): Algorithm 1 one "
              "point at a time %.3fs, batched %.3fs: %.1fx, largest difference %.1e\n",
    static_cast<long long>(every), static_cast<long long>(every), algorithm1, batched,
    algorithm1 / batched, difference);
}

// Harmonic coordinates stored per tetrahedron (an update moves every mesh node) and per
// point (each point's row: an update costs what mean value coordinates do), at two mesh
// resolutions: the re-deformation per point does not grow with the mesh. The same filter
// for both storages at one edge length, so that the mesh and its solve are made once.
void BenchmarkHarmonicStorage(
  vtkPointSet* input, vtkPolyData* rest, vtkPolyData* moved, vtkPolyData* movedAgain, int cores)
{
  std::printf("\nHarmonic coordinates, per tetrahedron against per point (float), %d cores\n"
              "%-12s %9s %11s %9s %10s %9s %10s %9s %10s\n",
    cores, "edge length", "nodes", "tetrahedra", "bind/tet", "re/tet", "bind/pt", "re/pt", "tet/pt",
    "agreement");
  for (double edge : { 1.0 / 24.0, 1.0 / 48.0 })
  {
    vtkNew<vtkCageDeformation> filter;
    filter->SetCoordinates(vtkCageDeformation::HARMONIC);
    filter->SetHarmonicEdgeLength(edge);
    filter->SetMemoryBudget(1e6);
    filter->SetInputData(0, input);
    filter->SetInputData(1, rest);
    filter->SetInputData(2, moved);
    double bind[2], redeform[2];
    vtkSmartPointer<vtkPointSet> result[2];
    for (int storage = 0; storage < 2; ++storage)
    {
      filter->SetHarmonicStorage(storage == 0 ? vtkCageDeformation::HARMONIC_PER_TETRAHEDRON
                                              : vtkCageDeformation::HARMONIC_PER_POINT);
      filter->SetInputData(2, moved);
      bind[storage] = Seconds([&] { filter->Update(); });
      int pose = 0;
      redeform[storage] = Measure(cores,
        [&]
        {
          filter->SetInputData(2, pose++ % 2 ? moved : movedAgain);
          filter->Update();
        }).Wall;
      filter->SetInputData(2, moved);
      filter->Update();
      result[storage] = vtkSmartPointer<vtkPointSet>::Take(
        vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0))->NewInstance());
      result[storage]->DeepCopy(filter->GetOutputDataObject(0));
    }
    std::printf("1/%-10.0f %9lld %11lld %8.3fs %9.4fs %8.3fs %9.4fs %9.1fx %10.1e\n", 1.0 / edge,
      static_cast<long long>(filter->GetNumberOfHarmonicNodes()),
      static_cast<long long>(filter->GetNumberOfHarmonicTetrahedra()), bind[0], redeform[0],
      bind[1], redeform[1], redeform[0] / redeform[1], MaxDistance(result[0], result[1]));
  }
  std::printf("bind/tet: the first bind includes the mesh and its solve, bind/pt reuses them;\n"
              "re: update after the cage moves (one warm-up, best of 3); tet/pt: re/tet over\n"
              "re/pt; agreement: the largest distance between the two storages' points.\n");
}

void BenchmarkCage(vtkPointSet* input, const std::string& label, int cores, bool withVTK)
{
  const vtkIdType n = input->GetNumberOfPoints();
  double bounds[6];
  input->GetBounds(bounds);
  vtkNew<vtkPolyData> rest, moved, movedAgain;
  MakeCage(bounds, rest, moved);
  movedAgain->DeepCopy(moved);
  for (vtkIdType i = 0; i < movedAgain->GetNumberOfPoints(); ++i)
  {
    double p[3];
    movedAgain->GetPoint(i, p);
    movedAgain->GetPoints()->SetPoint(i, p[0], p[1], p[2] + 0.01 * (bounds[5] - bounds[4]));
  }
  const vtkIdType k = rest->GetNumberOfPoints();
  std::printf("\nCage deformation: %s, %lld points, cage of %lld vertices and %lld triangles, "
              "%d cores, backend %s\n",
    label.c_str(), static_cast<long long>(n), static_cast<long long>(k),
    static_cast<long long>(rest->GetNumberOfPolys()), cores, vtkSMPTools::GetBackend());

  // vtkDeformPointSet: its first execution computes (serially) and stores the dense double
  // weights, later ones multiply them with the control mesh's points.
  double vtkBind = 0, vtkRedeform = 0;
  vtkSmartPointer<vtkPointSet> vtkResult;
  if (withVTK)
  {
    vtkNew<vtkPolyData> control;
    control->DeepCopy(rest);
    vtkNew<vtkDeformPointSet> vtk;
    vtk->SetInputData(input);
    vtk->SetControlMeshData(control);
    vtkBind = Seconds([&] { vtk->Update(); });
    control->GetPoints()->DeepCopy(moved->GetPoints());
    control->Modified();
    vtk->Update(); // the first update after the move
    vtkRedeform = 1e300;
    for (int r = 0; r < 3; ++r)
    {
      control->GetPoints()->DeepCopy((r % 2 ? moved : movedAgain)->GetPoints());
      control->Modified();
      vtkRedeform = std::min(vtkRedeform, Seconds([&] { vtk->Update(); }));
    }
    control->GetPoints()->DeepCopy(moved->GetPoints());
    control->Modified();
    vtk->Update();
    vtkResult = vtk->GetOutput();
  }

  std::printf("%-22s %9s %10s %10s %10s %9s %9s %8s %9s %11s\n", "coordinates", "bind", "re-deform",
    "1 thread", "bytes/pt", "GB/s", "x copy", "x VTK b", "x VTK re", "vs VTK");
  const char* names[] = { "mean value (float)", "mean value (double)", "green (float)",
    "harmonic (float)" };
  const int types[] = { vtkCageDeformation::MEAN_VALUE, vtkCageDeformation::MEAN_VALUE,
    vtkCageDeformation::GREEN, vtkCageDeformation::HARMONIC };
  for (int row = 0; row < 4; ++row)
  {
    if (types[row] == vtkCageDeformation::HARMONIC && !vtkCageDeformation::HasHarmonicCoordinates())
    {
      std::printf("%-22s (this build has no TetGen)\n", names[row]);
      continue;
    }
    vtkNew<vtkCageDeformation> filter;
    filter->SetCoordinates(types[row]);
    filter->SetDoublePrecisionCoordinates(row == 1);
    filter->SetMemoryBudget(1e6);
    filter->SetInputData(0, input);
    filter->SetInputData(1, rest);
    filter->SetInputData(2, moved);
    const double bind = Seconds([&] { filter->Update(); });
    // Re-deform as vtkDeformPointSet's is timed: one warm-up, then the best of 3, the cage
    // alternating between two poses so that every update re-evaluates.
    int pose = 0;
    auto redeformOnce = [&]
    {
      filter->SetInputData(2, pose++ % 2 ? moved : movedAgain);
      filter->Update();
    };
    const double redeform = Measure(cores, redeformOnce).Wall;
    const double single = Measure(1, redeformOnce).Wall;
    filter->SetInputData(2, moved);
    filter->Update();
    const double bytesPerPoint = filter->GetBytesPerPoint();
    // Bytes the redeform must move: the stored coordinates, the input and output points.
    const double bytes = n * (bytesPerPoint + 2.0 * 3.0 * sizeof(float));
    const double copy = CopySeconds(static_cast<std::size_t>(bytes / 2)); // read + write
    const double gbs = bytes / redeform / 1e9;
    char vsVTK[32] = "-";
    if (vtkResult && types[row] == vtkCageDeformation::MEAN_VALUE)
    {
      std::snprintf(vsVTK, sizeof vsVTK, "%.1e",
        MaxDistance(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0)), vtkResult));
    }
    if (withVTK && types[row] == vtkCageDeformation::MEAN_VALUE)
    {
      std::printf("%-22s %8.3fs %9.4fs %9.4fs %10.0f %9.2f %9.2f %7.1fx %8.1fx %11s\n", names[row],
        bind, redeform, single, bytesPerPoint, gbs, copy / redeform, vtkBind / bind,
        vtkRedeform / redeform, vsVTK);
    }
    else
    {
      std::printf("%-22s %8.3fs %9.4fs %9.4fs %10.0f %9.2f %9.2f %8s %9s %11s\n", names[row], bind,
        redeform, single, bytesPerPoint, gbs, copy / redeform, "-", "-", vsVTK);
    }
  }
  if (withVTK)
  {
    std::printf("%-22s %8.3fs %9.4fs %10s %10.0f (nominal: k doubles)\n", "vtkDeformPointSet",
      vtkBind, vtkRedeform, "(serial)", 8.0 * k);
  }
  BenchmarkGreenAlgorithm1(input, rest);
  std::printf(
    "bind: first update (coordinates of every point); re-deform: update after the\n"
    "cage moves (one warm-up, best of 3); GB/s: bytes moved (stored coordinates, input and output\n"
    "points) per second of re-deform; x copy: the re-deform's share of the bandwidth\n"
    "of a threaded copy of as many bytes (1.00 = as fast as a copy); x VTK: VTK's\n"
    "time over ours; vs VTK: largest distance from vtkDeformPointSet's points.\n");
  if (vtkCageDeformation::HasHarmonicCoordinates())
  {
    BenchmarkHarmonicStorage(input, rest, moved, movedAgain, cores);
  }
}
// Cage deformation of a surface with point normals: for each coordinate type, the bind
// and re-deform without normals (Transform Normals off), with normals from the gradients
// stored at the bind, and with normals from finite differences of the map at every update
// (the path before gradients were stored; forced here by a memory budget that holds the
// coefficients but not their gradients). The same 322-vertex cage as BenchmarkCage. The
// agreement: the largest difference of the two paths' unit normals.
void BenchmarkCageNormals(vtkPolyData* surface, const std::string& label, int cores)
{
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(surface);
  normals->SplittingOff(); // the same points
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  normals->Update();
  vtkPolyData* input = normals->GetOutput();
  const vtkIdType n = input->GetNumberOfPoints();
  double bounds[6];
  input->GetBounds(bounds);
  vtkNew<vtkPolyData> rest, moved, movedAgain;
  MakeCage(bounds, rest, moved);
  movedAgain->DeepCopy(moved);
  for (vtkIdType i = 0; i < movedAgain->GetNumberOfPoints(); ++i)
  {
    double p[3];
    movedAgain->GetPoint(i, p);
    movedAgain->GetPoints()->SetPoint(i, p[0], p[1], p[2] + 0.01 * (bounds[5] - bounds[4]));
  }
  std::printf("\nCage deformation with point normals: %s, %lld points, cage of %lld vertices "
              "and %lld triangles, %d cores, backend %s\n",
    label.c_str(), static_cast<long long>(n), static_cast<long long>(rest->GetNumberOfPoints()),
    static_cast<long long>(rest->GetNumberOfPolys()), cores, vtkSMPTools::GetBackend());
  std::printf("%-18s %9s %9s %10s %10s %7s %9s %10s %8s %8s %10s\n", "coordinates", "bind",
    "bind+J", "re-deform", "re+normals", "ratio", "bytes/pt", "re+FD", "ratio", "FD/ours", "vs FD");
  const char* names[] = { "mean value", "green", "harmonic" };
  const int types[] = { vtkCageDeformation::MEAN_VALUE, vtkCageDeformation::GREEN,
    vtkCageDeformation::HARMONIC };
  for (int row = 0; row < 3; ++row)
  {
    if (types[row] == vtkCageDeformation::HARMONIC && !vtkCageDeformation::HasHarmonicCoordinates())
    {
      std::printf("%-18s (this build has no TetGen)\n", names[row]);
      continue;
    }
    // 0: no normals; 1: stored gradients; 2: finite differences at every update.
    double bind[3] = { 0, 0, 0 }, redeform[3] = { 0, 0, 0 }, bytes = 0;
    vtkSmartPointer<vtkPointSet> result[3];
    for (int path = 0; path < 3; ++path)
    {
      vtkNew<vtkCageDeformation> filter;
      filter->SetCoordinates(types[row]);
      filter->SetTransformNormals(path > 0);
      filter->SetInputData(0, input);
      filter->SetInputData(1, rest);
      filter->SetInputData(2, moved);
      if (path == 2)
      {
        if (types[row] == vtkCageDeformation::HARMONIC)
        {
          continue; // J of points inside is each tetrahedron's: nothing to force
        }
        const double stride = static_cast<double>(rest->GetNumberOfPoints()) +
          (types[row] == vtkCageDeformation::GREEN ? rest->GetNumberOfPolys() : 0);
        filter->SetMemoryBudget(2.0 * n * stride * 4.0 / (1024.0 * 1024.0));
      }
      else
      {
        filter->SetMemoryBudget(1e6);
      }
      bind[path] = Seconds([&] { filter->Update(); });
      int pose = 0;
      auto redeformOnce = [&]
      {
        filter->SetInputData(2, pose++ % 2 ? moved : movedAgain);
        filter->Update();
      };
      // Finite differences recompute the coordinates six times a point: one cold run.
      redeform[path] = path == 2 ? Seconds(redeformOnce) : Measure(cores, redeformOnce).Wall;
      filter->SetInputData(2, moved);
      filter->Update();
      if (path == 1)
      {
        bytes = filter->GetBytesPerPoint();
      }
      result[path] = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
    }
    auto normalsDifference = [&](vtkPointSet* a, vtkPointSet* b)
    {
      vtkDataArray* x = a ? a->GetPointData()->GetNormals() : nullptr;
      vtkDataArray* y = b ? b->GetPointData()->GetNormals() : nullptr;
      if (!x || !y || x->GetNumberOfTuples() != y->GetNumberOfTuples() || x == y)
      {
        return std::numeric_limits<double>::quiet_NaN();
      }
      double worst = 0;
      for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
      {
        for (int c = 0; c < 3; ++c)
        {
          worst = std::max(worst, std::abs(x->GetComponent(i, c) - y->GetComponent(i, c)));
        }
      }
      return worst;
    };
    if (result[2])
    {
      std::printf("%-18s %8.3fs %8.3fs %9.4fs %9.4fs %6.2fx %9.0f %9.3fs %7.0fx %7.0fx %10.1e\n",
        names[row], bind[0], bind[1], redeform[0], redeform[1], redeform[1] / redeform[0], bytes,
        redeform[2], redeform[2] / redeform[0], redeform[2] / redeform[1],
        normalsDifference(result[1], result[2]));
    }
    else
    {
      std::printf("%-18s %8.3fs %8.3fs %9.4fs %9.4fs %6.2fx %9.0f %10s %8s %8s %10s\n", names[row],
        bind[0], bind[1], redeform[0], redeform[1], redeform[1] / redeform[0], bytes, "-", "-", "-",
        "-");
    }
  }
  std::printf(
    "bind: first update without normals, bind+J: with them (coordinates and their gradients);\n"
    "re-deform: update after the cage moves without normals, re+normals: with normals from the\n"
    "stored gradients (both one warm-up, best of 3), ratio: re+normals over re-deform;\n"
    "bytes/pt: stored per point with gradients; re+FD: with normals from finite differences at\n"
    "every update (the path before, one cold run), its ratio over re-deform and over ours;\n"
    "vs FD: the largest difference of the two paths' unit normals.\n");
}

// A composite input over an animated cage: the 1M-point ball as one block and split into
// `blocks` blocks (contiguous index ranges), deformed by a 322-vertex cage over `frames`
// frames; the time per frame of each, their ratio, the binds done, and the agreement.
void BenchmarkMultiblock(vtkIdType n, int blocks, int frames, int cores)
{
  auto ball = MakeBall(n);
  double bounds[6];
  ball->GetBounds(bounds);
  vtkNew<vtkPolyData> rest, moved;
  MakeCage(bounds, rest, moved);
  // Frame f's cage: rest + (f / frames) (moved - rest).
  std::vector<vtkSmartPointer<vtkPolyData>> cages;
  for (int f = 1; f <= frames; ++f)
  {
    auto cage = vtkSmartPointer<vtkPolyData>::New();
    cage->DeepCopy(rest);
    const double t = static_cast<double>(f) / frames;
    for (vtkIdType i = 0; i < cage->GetNumberOfPoints(); ++i)
    {
      double a[3], b[3];
      rest->GetPoint(i, a);
      moved->GetPoint(i, b);
      cage->GetPoints()->SetPoint(
        i, a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]));
    }
    cages.push_back(cage);
  }
  vtkNew<vtkMultiBlockDataSet> split;
  split->SetNumberOfBlocks(blocks);
  for (int b = 0; b < blocks; ++b)
  {
    const vtkIdType first = n * b / blocks, last = n * (b + 1) / blocks;
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(last - first);
    for (vtkIdType i = first; i < last; ++i)
    {
      points->SetPoint(i - first, ball->GetPoint(i));
    }
    vtkNew<vtkPolyData> block;
    block->SetPoints(points);
    split->SetBlock(b, block);
  }
  std::printf("\nMultiblock: %lld points (float) as 1 block and as %d blocks, a %lld-vertex "
              "cage (mean value coordinates) animated over %d frames, %d cores, backend %s\n",
    static_cast<long long>(n), blocks, static_cast<long long>(rest->GetNumberOfPoints()), frames,
    cores, vtkSMPTools::GetBackend());
  std::printf(
    "%-12s %10s %12s %14s %8s\n", "input", "bind", "per frame", "binds in all", "x 1 block");
  double oneBlockFrame = 0;
  vtkSmartPointer<vtkPointSet> oneBlockResult;
  vtkSmartPointer<vtkMultiBlockDataSet> splitResult;
  for (int pass = 0; pass < 2; ++pass)
  {
    vtkNew<vtkCageDeformation> filter;
    filter->SetMemoryBudget(1e6);
    filter->SetInputData(0, pass == 0 ? static_cast<vtkDataObject*>(ball) : split.GetPointer());
    filter->SetInputData(1, rest);
    filter->SetInputData(2, cages.front());
    const double bind = Seconds([&] { filter->Update(); });
    const double all = Seconds(
      [&]
      {
        for (int f = 1; f < frames; ++f)
        {
          filter->SetInputData(2, cages[f]);
          filter->Update();
        }
      });
    const double frame = all / (frames - 1);
    if (pass == 0)
    {
      oneBlockFrame = frame;
      oneBlockResult = vtkSmartPointer<vtkPolyData>::New();
      oneBlockResult->DeepCopy(filter->GetOutputDataObject(0));
    }
    else
    {
      splitResult = vtkSmartPointer<vtkMultiBlockDataSet>::New();
      splitResult->DeepCopy(filter->GetOutputDataObject(0));
    }
    std::printf("%-12s %9.3fs %11.4fs %14lld %7.2fx\n", pass == 0 ? "1 block" : "blocks", bind,
      frame, static_cast<long long>(filter->GetBindCount()), frame / oneBlockFrame);
  }
  // The same points, block by block.
  double worst = 0;
  vtkIdType compared = 0;
  for (int b = 0; b < blocks; ++b)
  {
    auto* leaf = vtkPointSet::SafeDownCast(splitResult->GetBlock(b));
    const vtkIdType first = n * b / blocks;
    for (vtkIdType i = 0; leaf && i < leaf->GetNumberOfPoints(); ++i, ++compared)
    {
      double x[3], y[3];
      leaf->GetPoint(i, x);
      oneBlockResult->GetPoint(first + i, y);
      worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(x, y)));
    }
  }
  std::printf("bind: the first update (coordinates of every point); per frame: the mean of the\n"
              "next %d updates (only the cage moves); x 1 block: per frame over the one-block\n"
              "input's; agreement: %lld of %lld points compared, largest distance %.1e.\n",
    frames - 1, static_cast<long long>(compared), static_cast<long long>(n), worst);
}
// An axis-aligned lattice of r^3 control points around `bounds` (2% padding), and the same
// lattice with every control point displaced smoothly (a sine wave).
void MakeLattice(const double bounds[6], int r, vtkStructuredGrid* rest, vtkStructuredGrid* moved,
  double o[3], double spacing[3])
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int c = 0; c < 3; ++c)
  {
    const double pad = 0.02 * (bounds[2 * c + 1] - bounds[2 * c]);
    o[c] = bounds[2 * c] - pad;
    spacing[c] = (bounds[2 * c + 1] - bounds[2 * c] + 2 * pad) / (r - 1);
  }
  for (int k = 0; k < r; ++k)
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < r; ++i)
        points->InsertNextPoint(
          o[0] + i * spacing[0], o[1] + j * spacing[1], o[2] + k * spacing[2]);
  rest->SetDimensions(r, r, r);
  rest->SetPoints(points);
  moved->DeepCopy(rest);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double p[3];
    rest->GetPoint(i, p);
    const double a = 0.3 * spacing[0] * std::sin(7.0 * i);
    moved->GetPoints()->SetPoint(i, p[0] + a, p[1] - 0.5 * a, p[2] + 0.25 * a);
  }
}

void BenchmarkLattice(vtkPointSet* input, const std::string& label, int cores)
{
  const vtkIdType n = input->GetNumberOfPoints();
  double bounds[6];
  input->GetBounds(bounds);
  std::printf("\nLattice deformation: %s, %lld points, %d cores, backend %s\n", label.c_str(),
    static_cast<long long>(n), cores, vtkSMPTools::GetBackend());
  std::printf("%-10s %-16s %9s %10s %10s %10s %12s %9s %9s %11s\n", "lattice", "basis", "bind",
    "deform", "1 thread", "Mpts/s", "VTK deform", "x VTK", "x VTK 1T", "vs VTK");
  for (int r : { 4, 8, 16 })
  {
    vtkNew<vtkStructuredGrid> rest, moved;
    double o[3], spacing[3];
    MakeLattice(bounds, r, rest, moved, o, spacing);
    // vtkBSplineTransform with the same displacements as its coefficients.
    vtkNew<vtkImageData> coefficients;
    coefficients->SetDimensions(r, r, r);
    coefficients->SetOrigin(o);
    coefficients->SetSpacing(spacing);
    vtkNew<vtkDoubleArray> d;
    d->SetNumberOfComponents(3);
    d->SetNumberOfTuples(rest->GetNumberOfPoints());
    for (vtkIdType i = 0; i < rest->GetNumberOfPoints(); ++i)
    {
      double a[3], b[3];
      rest->GetPoint(i, a);
      moved->GetPoint(i, b);
      d->SetTuple3(i, b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    }
    coefficients->GetPointData()->SetScalars(d);
    vtkNew<vtkBSplineTransform> spline;
    spline->SetCoefficientData(coefficients);
    spline->SetBorderModeToZero();
    vtkNew<vtkTransformFilter> vtk;
    vtk->SetInputData(input);
    vtk->SetTransform(spline);
    const Timing vtkTime = Measure(1,
      [&]
      {
        spline->Modified();
        vtk->Update();
      });

    const char* names[] = { "B-spline cubic", "trilinear", "Bernstein" };
    const int bases[] = { vtkLatticeDeformation::BSPLINE, vtkLatticeDeformation::TRILINEAR,
      vtkLatticeDeformation::BERNSTEIN };
    for (int b = 0; b < 3; ++b)
    {
      vtkNew<vtkLatticeDeformation> filter;
      filter->SetAllBases(bases[b]);
      filter->SetBSplineBorder(vtkLatticeDeformation::ZERO); // as vtkBSplineTransform
      filter->SetInputData(0, input);
      filter->SetInputData(1, rest);
      filter->SetInputData(2, moved);
      const DeformTimings timings = TimeDeformation(filter, moved, cores);
      const double bind = timings.Bind;
      const Timing& all = timings.All;
      const Timing& one = timings.One;
      char versus[32] = "-";
      if (bases[b] == vtkLatticeDeformation::BSPLINE)
      {
        std::snprintf(versus, sizeof versus, "%.1e",
          MaxDistance(vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0)), vtk->GetOutput()));
      }
      char lattice[16];
      std::snprintf(lattice, sizeof lattice, "%d^3", r);
      if (bases[b] == vtkLatticeDeformation::BSPLINE) // VTK's peer is the cubic B-spline only
      {
        std::printf("%-10s %-16s %8.3fs %9.4fs %9.4fs %10.1f %11.4fs %8.1fx %8.1fx %11s\n", lattice,
          names[b], bind, all.Wall, one.Wall, n / all.Wall / 1e6, vtkTime.Wall,
          vtkTime.Wall / all.Wall, vtkTime.Wall / one.Wall, versus);
      }
      else
      {
        std::printf("%-10s %-16s %8.3fs %9.4fs %9.4fs %10.1f %12s %9s %9s %11s\n", lattice,
          names[b], bind, all.Wall, one.Wall, n / all.Wall / 1e6, "-", "-", "-", versus);
      }
    }
  }
  std::printf("bind: first update; deform: update after the lattice moves (best of 3, all\n"
              "cores; then one thread); VTK: vtkBSplineTransform (cubic, BorderMode Zero)\n"
              "through vtkTransformFilter, serial; x VTK: VTK's deform time over ours (x VTK 1T:\n"
              "over ours on one thread); vs VTK: largest distance between VTK's points and our\n"
              "cubic B-spline's (Border Zero here, as VTK; the default Extrapolated border costs\n"
              "the same). Bernstein 16^3 uses all 4096 control points for every point.\n");
}
// `wires` random-walk polylines of `segments` segments in [-1, 1]^3, and the same curves
// moved by a smooth field.
void MakeWires(int wires, int segments, vtkPolyData* rest, vtkPolyData* moved)
{
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(7);
  vtkNew<vtkPoints> points, movedPoints;
  vtkNew<vtkCellArray> lines;
  const double step = 2.0 / segments;
  for (int w = 0; w < wires; ++w)
  {
    double x[3], d[3];
    for (int c = 0; c < 3; ++c)
    {
      x[c] = random->GetNextRangeValue(-0.8, 0.8);
      d[c] = random->GetNextRangeValue(-1, 1);
    }
    vtkMath::Normalize(d);
    lines->InsertNextCell(segments + 1);
    for (int k = 0; k <= segments; ++k)
    {
      lines->InsertCellPoint(points->InsertNextPoint(x));
      movedPoints->InsertNextPoint(x[0] + 0.05 * std::sin(3 * x[1]),
        x[1] + 0.05 * std::cos(2 * x[2]), x[2] + 0.05 * std::sin(2 * x[0]));
      for (int c = 0; c < 3; ++c) // a smooth random walk, kept in the box
      {
        d[c] += random->GetNextRangeValue(-0.3, 0.3);
      }
      vtkMath::Normalize(d);
      for (int c = 0; c < 3; ++c)
      {
        x[c] = std::max(-1.0, std::min(1.0, x[c] + step * d[c]));
      }
    }
  }
  rest->SetPoints(points);
  rest->SetLines(lines);
  moved->SetPoints(movedPoints);
  moved->SetLines(lines);
}

void BenchmarkWire(vtkPolyData* cloud, int cores)
{
  const vtkIdType n = cloud->GetNumberOfPoints();
  std::printf("\nWire deformation: %lld points in [-1, 1]^3 (float), %d cores, backend %s\n",
    static_cast<long long>(n), cores, vtkSMPTools::GetBackend());
  std::printf("%-22s %7s %9s %9s %10s %9s %8s %10s %13s %11s %10s\n", "wires", "radius", "in reach",
    "bind+1st", "deform", "1 thread", "cpu/wall", "B/point", "VTK query ref", "warp floor",
    "vectors");
  vtkNew<vtkWarpVector> warp;
  warp->SetInputData(cloud);
  const Timing warpTime = Measure(cores,
    [&]
    {
      warp->Modified();
      warp->Update();
    });
  struct Case
  {
    int Wires, Segments;
    double Radius;
  };
  for (const Case& c : { Case{ 1, 100, 0.3 }, Case{ 100, 100, 0.1 }, Case{ 100, 100, 0.2 } })
  {
    vtkNew<vtkPolyData> rest, moved;
    MakeWires(c.Wires, c.Segments, rest, moved);
    vtkNew<vtkWireDeformation> filter;
    filter->SetDropoffRadius(c.Radius);
    filter->TransformVectorsOff(); // points only, as the VTK filters compared
    filter->SetInputData(0, cloud);
    filter->SetInputData(1, rest);
    filter->SetInputData(2, moved);
    const DeformTimings timings = TimeDeformation(filter, moved, cores);
    const double bind = timings.Bind;
    const Timing& all = timings.All;
    const Timing& one = timings.One;
    // The same update with the cloud's vectors transformed by the Jacobian at every point.
    filter->TransformVectorsOn();
    filter->Update();
    const Timing withJacobian = Measure(cores,
      [&]
      {
        moved->Modified();
        filter->Update();
      });
    // VTK's nearest built-in for the bind: one closest-point query within the radius per
    // point on a vtkStaticCellLocator of the segments (ours finds the closest point of
    // every wire in reach).
    // It is slow: measured on every 10th point, and scaled to all of them.
    vtkNew<vtkStaticCellLocator> locator;
    const double vtkBuild = Seconds(
      [&]
      {
        locator->SetDataSet(rest);
        locator->BuildLocator();
      });
    const double vtkBind = vtkBuild +
      10.0 *
        Seconds(
          [&]
          {
            vtkNew<vtkGenericCell> cell;
            vtkIdType found = 0;
            for (vtkIdType i = 0; i < n; i += 10)
            {
              double x[3], closest[3], d2;
              vtkIdType cellId;
              int subId;
              cloud->GetPoint(i, x);
              found += locator->FindClosestPointWithinRadius(
                x, c.Radius, closest, cell, cellId, subId, d2);
            }
            if (found < 0)
            {
              std::printf("unreachable\n");
            }
          });
    char label[32];
    std::snprintf(label, sizeof label, "%d x %d segments", c.Wires, c.Segments);
    std::printf("%-22s %7.2f %8.1f%% %8.3fs %9.4fs %8.4fs %8.2f %10.1f %12.3fs %10.1fx %9.2fx\n",
      label, c.Radius, 100.0 * filter->GetNumberOfInfluencedPoints() / n, bind, all.Wall, one.Wall,
      all.CpuPerWall, filter->GetBytesPerPoint(), vtkBind, all.Wall / warpTime.Wall,
      withJacobian.Wall / all.Wall);
  }
  std::printf(
    "bind+1st: first update (the closest points of every wire in reach, threaded,\n"
    "then the first deformation); deform:\n"
    "update after the wires move (best of 3, all cores; then one thread); B/point:\n"
    "bytes stored per input point; VTK query ref: vtkStaticCellLocator built on the\n"
    "segments plus one FindClosestPointWithinRadius per point (serial, the queries timed\n"
    "on every 10th point and scaled by 10), a reference only: VTK has no wire deformer,\n"
    "and that query finds one closest segment where our bind finds every wire in reach\n"
    "and deforms, so no ratio is printed; warp floor: our deform time over\n"
    "vtkWarpVector's on the same points (all cores; a different map, the cost of\n"
    "touching every point once); vectors: the deform with the cloud's vectors\n"
    "transformed by the (analytic) Jacobian at every point, over the deform without\n"
    "(best of 3, all cores).\n");
}

// The cage builder on `input` at each target, and vtkHull around the same points.
void BenchmarkCageBuilder(
  vtkPointSet* input, const std::string& label, const std::vector<int>& targets)
{
  std::printf("\nCage Builder on %s (%lld points, %lld cells); one cold run each (seconds to\n"
              "minutes would make 3 runs long); vtkHull s is a reference, not a peer (a convex\n"
              "polytope, not a fitted cage), so no ratio is printed\n",
    label.c_str(), static_cast<long long>(input->GetNumberOfPoints()),
    static_cast<long long>(input->GetNumberOfCells()));
  std::printf("%8s %10s %9s %8s %8s %10s %12s %6s %10s\n", "target", "seconds", "cpu/wall",
    "vertices", "faces", "wrap verts", "clearance", "valid", "vtkHull s");
  vtkNew<vtkHull> hull;
  hull->SetInputData(input);
  hull->AddRecursiveSpherePlanes(4);
  const double hullSeconds = Seconds(
    [&]()
    {
      hull->Modified();
      hull->Update();
    });
  for (int target : targets)
  {
    vtkNew<vtkCageBuilder> builder;
    builder->SetInputData(input);
    builder->SetTargetNumberOfVertices(target);
    const double cpu0 = CpuSeconds();
    const double seconds = Seconds([&]() { builder->Update(); });
    const double cpuPerWall = (CpuSeconds() - cpu0) / seconds;
    vtkPolyData* cage = builder->GetOutput();
    auto value = [cage](const char* name)
    {
      vtkDataArray* a = cage->GetFieldData()->GetArray(name);
      return a ? a->GetTuple1(0) : -1.0;
    };
    std::printf("%8d %10.2f %9.2f %8lld %8lld %10.0f %12.4g %6s %10.3f\n", target, seconds,
      cpuPerWall, static_cast<long long>(cage->GetNumberOfPoints()),
      static_cast<long long>(cage->GetNumberOfPolys()), value("CageWrapNumberOfVertices"),
      value("CageMinimumClearance"), value("CageIsValid") == 1 ? "yes" : "NO", hullSeconds);
  }
  std::printf("vtkHull: %lld faces (a convex polytope; the cage follows the shape)\n",
    static_cast<long long>(
      vtkPolyData::SafeDownCast(hull->GetOutputDataObject(0))->GetNumberOfPolys()));
}

// n points sampled uniformly on the triangles of `surface`, each moved off it by up to 0.2%
// of the bounding diagonal (a scan-like cloud), as vertex-free points.
vtkSmartPointer<vtkPolyData> SampleSurface(vtkPolyData* surface, vtkIdType n)
{
  std::vector<std::array<vtkIdType, 3>> tris;
  std::vector<double> area;
  vtkNew<vtkIdList> ids;
  double total = 0;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c)
  {
    surface->GetCellPoints(c, ids);
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      double a[3], b[3], d[3];
      surface->GetPoint(ids->GetId(0), a);
      surface->GetPoint(ids->GetId(k), b);
      surface->GetPoint(ids->GetId(k + 1), d);
      const Eigen::Vector3d u(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
      const Eigen::Vector3d v(d[0] - a[0], d[1] - a[1], d[2] - a[2]);
      total += 0.5 * u.cross(v).norm();
      tris.push_back({ ids->GetId(0), ids->GetId(k), ids->GetId(k + 1) });
      area.push_back(total);
    }
  }
  const double diagonal = surface->GetLength();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u01(0, 1), jitter(-0.002 * diagonal, 0.002 * diagonal);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const std::size_t t =
      std::lower_bound(area.begin(), area.end(), u01(rng) * total) - area.begin();
    const auto& tri = tris[std::min(t, tris.size() - 1)];
    double a[3], b[3], d[3];
    surface->GetPoint(tri[0], a);
    surface->GetPoint(tri[1], b);
    surface->GetPoint(tri[2], d);
    double r1 = u01(rng), r2 = u01(rng);
    if (r1 + r2 > 1)
    {
      r1 = 1 - r1;
      r2 = 1 - r2;
    }
    double x[3];
    for (int k = 0; k < 3; ++k)
    {
      x[k] = a[k] + r1 * (b[k] - a[k]) + r2 * (d[k] - a[k]) + jitter(rng);
    }
    points->SetPoint(i, x);
  }
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(points);
  return cloud;
}

// Skinning throughput: vtkSkinningDeformation (sparse weights, bound once; each update
// re-reads the posed handles and skins every point) against vtkWeightedTransformFilter
// (serial; it loops over its weight components per point).
void BenchmarkSkin(vtkIdType n, int cores)
{
  const int handles = 20;
  auto cloud = MakeCloud(n);
  cloud->GetPointData()->SetVectors(nullptr);
  std::printf("\nSkinning, %lld points (float), %d point handles with random rigid 4x4s, %d "
              "cores, backend %s\n",
    static_cast<long long>(n), handles, cores, vtkSMPTools::GetBackend());
  std::printf("%-12s %-6s %8s %9s %9s %8s %8s %10s %9s %10s %9s %9s %10s\n", "influences", "method",
    "bind", "deform", "1 thread", "CPU/wall", "Mpts/s", "VTK", "VTK/1st", "VTK/ours", "VTK/1T",
    "nnz/pt", "vs VTK");
  // Handles: 20 vertex points, posed with a 16-component PointMatrix.
  vtkNew<vtkPolyData> rest;
  vtkNew<vtkPoints> hp;
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(7);
  std::vector<vtkSmartPointer<vtkTransform>> transforms;
  vtkNew<vtkDoubleArray> matrices;
  matrices->SetName("PointMatrix");
  matrices->SetNumberOfComponents(16);
  for (int j = 0; j < handles; ++j)
  {
    const vtkIdType id = hp->InsertNextPoint(random->GetNextRangeValue(-1, 1),
      random->GetNextRangeValue(-1, 1), random->GetNextRangeValue(-1, 1));
    verts->InsertNextCell(1, &id);
    auto t = vtkSmartPointer<vtkTransform>::New();
    t->PostMultiply();
    t->RotateWXYZ(random->GetNextRangeValue(-90, 90), random->GetNextRangeValue(-1, 1),
      random->GetNextRangeValue(-1, 1), random->GetNextRangeValue(-1, 1));
    t->Translate(random->GetNextRangeValue(-0.2, 0.2), random->GetNextRangeValue(-0.2, 0.2),
      random->GetNextRangeValue(-0.2, 0.2));
    t->Update();
    transforms.push_back(t);
    matrices->InsertNextTuple(t->GetMatrix()->GetData());
  }
  rest->SetPoints(hp);
  rest->SetVerts(verts);
  vtkNew<vtkPolyData> posed;
  posed->DeepCopy(rest);
  posed->GetPointData()->AddArray(matrices);

  for (int k : { 4, 20 })
  {
    // Dense float weights (what both filters read) and, for VTK's sparse form, the
    // indices and weights of the k influences.
    vtkNew<vtkFloatArray> dense;
    dense->SetName("SkinningWeights");
    dense->SetNumberOfComponents(handles);
    dense->SetNumberOfTuples(n);
    vtkNew<vtkFloatArray> sparse;
    sparse->SetName("SparseWeights");
    sparse->SetNumberOfComponents(k);
    sparse->SetNumberOfTuples(n);
    vtkNew<vtkUnsignedShortArray> index;
    index->SetName("SparseIndex");
    index->SetNumberOfComponents(k);
    index->SetNumberOfTuples(n);
    float* w = dense->GetPointer(0);
    std::fill(w, w + static_cast<std::size_t>(handles) * n, 0.0f);
    std::vector<int> order(handles);
    for (vtkIdType i = 0; i < n; ++i)
    {
      for (int j = 0; j < handles; ++j)
      {
        order[j] = j;
      }
      float sum = 0;
      float* row = w + static_cast<std::size_t>(handles) * i;
      for (int c = 0; c < k; ++c) // k distinct handles
      {
        const int pick = c + static_cast<int>(random->GetNextRangeValue(0, handles - c - 1e-9));
        std::swap(order[c], order[pick]);
        row[order[c]] = static_cast<float>(random->GetNextRangeValue(0.1, 1));
        sum += row[order[c]];
      }
      for (int c = 0; c < k; ++c)
      {
        row[order[c]] /= sum;
        sparse->SetTypedComponent(i, c, row[order[c]]);
        index->SetTypedComponent(i, c, static_cast<unsigned short>(order[c]));
      }
    }
    auto input = vtkSmartPointer<vtkPolyData>::New();
    input->ShallowCopy(cloud);
    input->GetPointData()->AddArray(dense);
    input->GetPointData()->AddArray(sparse);
    input->GetPointData()->AddArray(index);

    vtkNew<vtkWeightedTransformFilter> vtk;
    vtk->SetInputData(input);
    vtk->SetNumberOfTransforms(handles);
    for (int j = 0; j < handles; ++j)
    {
      vtk->SetTransform(transforms[j], j);
    }
    if (k < handles)
    {
      vtk->SetWeightArray("SparseWeights");
      vtk->SetTransformIndexArray("SparseIndex");
    }
    else
    {
      vtk->SetWeightArray("SkinningWeights");
    }
    const Timing vtkTime = Measure(1,
      [&]
      {
        vtk->Modified();
        vtk->Update();
      });

    for (int method : { vtkSkinningDeformation::LINEAR, vtkSkinningDeformation::DUAL_QUATERNION })
    {
      vtkNew<vtkSkinningDeformation> skin;
      skin->SetInputData(0, input);
      skin->SetInputData(1, rest);
      skin->SetInputData(2, posed);
      skin->SetMethod(method);
      skin->SetTransformNormals(false);
      const DeformTimings timings = TimeDeformation(skin, posed, cores);
      const double bind = timings.Bind;
      const Timing& all = timings.All;
      const Timing& one = timings.One;
      char versus[32] = "-";
      if (method == vtkSkinningDeformation::LINEAR)
      {
        std::snprintf(versus, sizeof versus, "%.1e",
          MaxDistance(vtkPointSet::SafeDownCast(skin->GetOutputDataObject(0)), vtk->GetOutput()));
      }
      if (method == vtkSkinningDeformation::LINEAR) // VTK's peer blends linearly only
      {
        std::printf(
          "%-12d %-6s %7.3fs %8.4fs %8.4fs %8.2f %8.1f %9.4fs %8.1fx %9.1fx %8.1fx %9.1f %10s\n", k,
          "LBS", bind, all.Wall, one.Wall, all.CpuPerWall, n / all.Wall / 1e6, vtkTime.Wall,
          vtkTime.Wall / bind, vtkTime.Wall / all.Wall, vtkTime.Wall / one.Wall,
          static_cast<double>(skin->GetNumberOfNonZeroWeights()) / n, versus);
      }
      else
      {
        std::printf("%-12d %-6s %7.3fs %8.4fs %8.4fs %8.2f %8.1f %10s %9s %10s %9s %9.1f %10s\n", k,
          "DQS", bind, all.Wall, one.Wall, all.CpuPerWall, n / all.Wall / 1e6, "-", "-", "-", "-",
          static_cast<double>(skin->GetNumberOfNonZeroWeights()) / n, versus);
      }
    }
  }
  std::printf(
    "bind: first update (reads the dense weights, keeps the non-zeros); deform: update\n"
    "after the posed handles change (best of 3, all cores; then one thread); CPU/wall of\n"
    "the all-core run; VTK: vtkWeightedTransformFilter, serial (float output);\n"
    "VTK has no bind: each of its runs reads the dense weights and skins every point.\n"
    "VTK/1st: its run over our bind (first update: bind + first skin), the cost from\n"
    "scratch; VTK/ours: its run over our re-pose on all cores (VTK/1T: on one thread),\n"
    "the cost of posing again, where VTK must redo all of its work; vs VTK: largest\n"
    "distance between its points and our LBS's. DQS has no VTK peer.\n");
}

// Peak resident memory (VmHWM, kB) after resetting it to the current resident size.
long ReadStatusKB(const char* key)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind(key, 0) == 0)
    {
      return std::atol(line.c_str() + std::string(key).size());
    }
  }
  return -1;
}
void ResetPeakMemory()
{
  std::ofstream("/proc/self/clear_refs") << "5";
}

#ifdef DEFORM_HAS_TETGEN
void BenchmarkBBW(vtkPolyData* original, const std::string& name, int cores)
{
  // A surface of 26k vertices (the armadillo) alone makes TetGen grade several hundred
  // thousand tetrahedra; the 50k-200k are reached by decimating it first.
  vtkSmartPointer<vtkPolyData> surface = original;
  if (original->GetNumberOfPoints() > 10000)
  {
    vtkNew<vtkQuadricDecimation> decimate;
    decimate->SetInputData(original);
    decimate->SetTargetReduction(0.8);
    decimate->VolumePreservationOn();
    decimate->Update();
    surface = decimate->GetOutput();
    std::printf("\n%s decimated by vtkQuadricDecimation (TargetReduction 0.8)\n", name.c_str());
  }
  const double radiusEdge = 2.0;
  std::printf("\nBounded biharmonic weights on %s (%lld points, %lld cells), %d cores; sparse "
              "Cholesky: %s%s\n",
    name.c_str(), static_cast<long long>(surface->GetNumberOfPoints()),
    static_cast<long long>(surface->GetNumberOfCells()), cores, deform::SparseCholesky::Backend(),
    deform::SparseCholesky::ThreadedBLAS() ? " on a multithreaded BLAS (handles one at a time)"
                                           : "");
  const double edgeLength = 0.05;
  // The domain alone (what the filter meshes), for its size and its interior nodes.
  Eigen::MatrixX3d points(surface->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    double x[3];
    surface->GetPoint(i, x);
    points.row(i) << x[0], x[1], x[2];
  }
  std::vector<Eigen::Vector3i> tris;
  vtkNew<vtkIdList> ids;
  for (surface->GetPolys()->InitTraversal(); surface->GetPolys()->GetNextCell(ids);)
  {
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      tris.emplace_back(ids->GetId(0), ids->GetId(k), ids->GetId(k + 1));
    }
  }
  Eigen::MatrixX3i triangles(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
  {
    triangles.row(static_cast<Eigen::Index>(t)) = tris[t].transpose();
  }
  deform::TetrahedralDomain domain;
  deform::TetrahedralDomainOptions options;
  options.EdgeLength = edgeLength;
  options.RadiusEdgeRatio = radiusEdge;
  std::string error;
  const double meshTime = Seconds(
    [&]
    {
      error = deform::TetrahedralizeClosedSurface(
        points, triangles, Eigen::MatrixX3d(0, 3), options, domain);
    });
  if (!error.empty())
  {
    std::printf("TetGen failed: %s\n", error.c_str());
    return;
  }
  vtkNew<vtkDelaunay3D> delaunay;
  delaunay->SetInputData(surface);
  const double delaunayTime = Seconds([&] { delaunay->Update(); });
  std::printf(
    "TetGen (EdgeLength %.3g of the diagonal, RadiusEdgeRatio %.2g): %lld tetrahedra, %lld nodes "
    "in %.2f s; "
    "vtkDelaunay3D of the surface points (no quality, no constraints): %lld cells in %.2f s\n",
    edgeLength, radiusEdge, static_cast<long long>(domain.Tets.rows()),
    static_cast<long long>(domain.Nodes.rows()), meshTime,
    static_cast<long long>(delaunay->GetOutput()->GetNumberOfCells()), delaunayTime);

  // Interior nodes (on no boundary face), and a locator to test segments for insideness.
  const Eigen::Index numNodes = domain.Nodes.rows();
  std::vector<char> boundary(numNodes, 0);
  {
    std::vector<std::array<int, 3>> faces;
    for (Eigen::Index t = 0; t < domain.Tets.rows(); ++t)
    {
      for (int skip = 0; skip < 4; ++skip)
      {
        std::array<int, 3> f;
        int m = 0;
        for (int c = 0; c < 4; ++c)
        {
          if (c != skip)
          {
            f[m++] = domain.Tets(t, c);
          }
        }
        std::sort(f.begin(), f.end());
        faces.push_back(f);
      }
    }
    std::sort(faces.begin(), faces.end());
    for (std::size_t i = 0; i < faces.size();)
    {
      std::size_t j = i + 1;
      while (j < faces.size() && faces[j] == faces[i])
      {
        ++j;
      }
      if (j - i == 1)
      {
        for (int c : faces[i])
        {
          boundary[c] = 1;
        }
      }
      i = j;
    }
  }
  std::vector<char> used(numNodes, 0);
  for (Eigen::Index t = 0; t < domain.Tets.rows(); ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      used[domain.Tets(t, c)] = 1;
    }
  }
  std::vector<int> interior;
  for (Eigen::Index i = 0; i < numNodes; ++i)
  {
    if (used[i] && !boundary[i])
    {
      interior.push_back(static_cast<int>(i));
    }
  }
  // Farthest-point samples of the interior nodes.
  auto farthest = [&](int count)
  {
    std::vector<int> chosen{ interior[interior.size() / 2] };
    std::vector<double> d(interior.size(), 1e300);
    while (static_cast<int>(chosen.size()) < count)
    {
      const Eigen::Vector3d last = domain.Nodes.row(chosen.back()).transpose();
      std::size_t best = 0;
      for (std::size_t i = 0; i < interior.size(); ++i)
      {
        d[i] = std::min(d[i], (domain.Nodes.row(interior[i]).transpose() - last).norm());
        if (d[i] > d[best])
        {
          best = i;
        }
      }
      chosen.push_back(interior[best]);
    }
    return chosen;
  };
  vtkNew<vtkUnstructuredGrid> grid;
  {
    vtkNew<vtkPoints> gp;
    gp->SetDataTypeToDouble();
    for (Eigen::Index i = 0; i < numNodes; ++i)
    {
      gp->InsertNextPoint(domain.Nodes(i, 0), domain.Nodes(i, 1), domain.Nodes(i, 2));
    }
    grid->SetPoints(gp);
    grid->Allocate(domain.Tets.rows());
    for (Eigen::Index t = 0; t < domain.Tets.rows(); ++t)
    {
      const vtkIdType c[4] = { domain.Tets(t, 0), domain.Tets(t, 1), domain.Tets(t, 2),
        domain.Tets(t, 3) };
      grid->InsertNextCell(VTK_TETRA, 4, c);
    }
  }
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  auto segmentInside = [&](int a, int b)
  {
    for (int s = 1; s < 16; ++s)
    {
      const Eigen::Vector3d x = domain.Nodes.row(a).transpose() +
        (s / 16.0) * (domain.Nodes.row(b) - domain.Nodes.row(a)).transpose();
      double p[3] = { x[0], x[1], x[2] }, pc[3], w[4];
      if (locator->FindCell(p, 1e-9, cell, pc, w) < 0)
      {
        return false;
      }
    }
    return true;
  };

  auto run = [&](vtkPolyData* handles, const char* label)
  {
    vtkNew<vtkSkinningWeights> filter;
    filter->SetEdgeLength(edgeLength);
    filter->SetRadiusEdgeRatio(radiusEdge);
    filter->SetInputData(0, surface);
    filter->SetInputData(1, handles);
    const long before = ReadStatusKB("VmRSS:");
    ResetPeakMemory();
    const double cpu0 = CpuSeconds();
    const double wall = Seconds([&] { filter->Update(); });
    const double cpu = CpuSeconds() - cpu0;
    const long peak = ReadStatusKB("VmHWM:");
    vtkPointSet* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
    vtkFieldData* fd = out->GetFieldData();
    auto sum = [&](const char* n, bool max)
    {
      vtkDataArray* a = fd->GetArray(n);
      double v = 0.0;
      for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
      {
        v = max ? std::max(v, a->GetComponent(i, 0)) : v + a->GetComponent(i, 0);
      }
      return v;
    };
    std::printf("%-22s %8.0f tets %9.2f s (%6.1f CPU s) %6.0f MiB peak %5.2f CPU/wall   active-set "
                "iterations "
                "%4.0f (max %2.0f per handle), violated bounds %3.0f, max residual %.1e\n",
      label, sum("SkinningWeightsTetrahedra", true), wall, cpu, (peak - before) / 1024.0,
      cpu / wall, sum("SkinningWeightsIterations", false), sum("SkinningWeightsIterations", true),
      sum("SkinningWeightsViolatedBounds", false), sum("SkinningWeightsResidual", true));
  };

  // 10 point handles.
  {
    const std::vector<int> nodes = farthest(10);
    if (deform::SparseCholesky::HasCholmod())
    {
      // The factorisation alone, like for like: the biharmonic system of this mesh with the
      // handles' nodes fixed, by Eigen's simplicial factor and by CHOLMOD, in this process.
      const Eigen::SparseMatrix<double> k = deform::StiffnessMatrix(domain.Nodes, domain.Tets);
      const Eigen::VectorXd mass = deform::LumpedMass(domain.Nodes, domain.Tets);
      const Eigen::VectorXd inverseMass =
        mass.unaryExpr([](double v) { return v > 0.0 ? 1.0 / v : 0.0; });
      const Eigen::SparseMatrix<double> q = k * inverseMass.asDiagonal() * k;
      std::vector<int> slot(numNodes, -1);
      int numFree = 0;
      for (Eigen::Index i = 0; i < numNodes; ++i)
      {
        if (used[i] && std::find(nodes.begin(), nodes.end(), static_cast<int>(i)) == nodes.end())
        {
          slot[i] = numFree++;
        }
      }
      std::vector<Eigen::Triplet<double>> entries;
      for (int c = 0; c < q.outerSize(); ++c)
      {
        for (Eigen::SparseMatrix<double>::InnerIterator it(q, c); it; ++it)
        {
          if (slot[c] >= 0 && slot[it.row()] >= slot[c])
          {
            entries.emplace_back(slot[it.row()], slot[c], it.value());
          }
        }
      }
      Eigen::SparseMatrix<double> lower(numFree, numFree);
      lower.setFromTriplets(entries.begin(), entries.end());
      const Eigen::MatrixXd rhs = Eigen::MatrixXd::Random(numFree, 10);
      double factor[2], solve[2];
      Eigen::MatrixXd x[2];
      for (int b = 0; b < 2; ++b)
      {
        deform::SparseCholesky solver(b == 1);
        factor[b] = Seconds([&] { solver.Compute(lower); });
        solve[b] = Seconds([&] { x[b] = solver.Solve(rhs); });
      }
      std::printf("the biharmonic system alone (%d unknowns, 1x each): Eigen SimplicialLDLT "
                  "factor %.2f s, 10 solves %.3f s; CHOLMOD factor %.2f s (%.1fx), 10 solves "
                  "%.3f s (%.1fx); agreement %.1e (relative)\n",
        numFree, factor[0], solve[0], factor[1], factor[0] / factor[1], solve[1],
        solve[0] / solve[1], (x[0] - x[1]).norm() / x[0].norm());
    }
    vtkNew<vtkPolyData> handles;
    vtkNew<vtkPoints> hp;
    vtkNew<vtkCellArray> verts;
    for (int n : nodes)
    {
      const vtkIdType id =
        hp->InsertNextPoint(domain.Nodes(n, 0), domain.Nodes(n, 1), domain.Nodes(n, 2));
      verts->InsertNextCell(1, &id);
    }
    handles->SetPoints(hp);
    handles->SetVerts(verts);
    run(handles, "10 point handles");
  }
  // A skeleton: the minimum spanning tree of interior samples over the segments that stay
  // inside the shape (Prim), stopped at 20 bones (more samples than joints, since some
  // cannot be reached through inside segments).
  {
    const std::vector<int> joints = farthest(40);
    const int n = static_cast<int>(joints.size());
    std::vector<char> inTree(n, 0);
    std::vector<double> cost(n, 1e300);
    std::vector<int> parent(n, -1);
    cost[0] = 0.0;
    vtkNew<vtkPolyData> handles;
    vtkNew<vtkPoints> hp;
    vtkNew<vtkCellArray> lines;
    for (int j : joints)
    {
      hp->InsertNextPoint(domain.Nodes(j, 0), domain.Nodes(j, 1), domain.Nodes(j, 2));
    }
    int bones = 0;
    for (int step = 0; step < n; ++step)
    {
      int best = -1;
      for (int i = 0; i < n; ++i)
      {
        if (!inTree[i] && cost[i] < 1e300 && (best < 0 || cost[i] < cost[best]))
        {
          best = i;
        }
      }
      if (best < 0 || bones == 20)
      {
        break; // 20 bones, or the rest is not reachable through inside segments
      }
      inTree[best] = 1;
      if (parent[best] >= 0)
      {
        const vtkIdType seg[2] = { parent[best], best };
        lines->InsertNextCell(2, seg);
        ++bones;
      }
      for (int i = 0; i < n; ++i)
      {
        const double d = (domain.Nodes.row(joints[i]) - domain.Nodes.row(joints[best])).norm();
        if (!inTree[i] && d < cost[i] && segmentInside(joints[best], joints[i]))
        {
          cost[i] = d;
          parent[i] = best;
        }
      }
    }
    handles->SetPoints(hp);
    handles->SetLines(lines);
    char label[64];
    std::snprintf(label, sizeof label, "%d-bone skeleton", bones);
    run(handles, label);
  }
  std::printf("time: vtkSkinningWeights::Update, TetGen meshing included (the bone samples make\n"
              "the mesh a little larger than the one above); peak: VmHWM growth during it.\n"
              "VTK has no skinning-weight filter to compare with.\n");
}
#endif
// The surface in a .vtp file, points only (as the VTK filters compared with compute).
vtkSmartPointer<vtkPolyData> ReadSurface(const std::string& path)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->ShallowCopy(reader->GetOutput());
  surface->GetPointData()->Initialize();
  return surface;
}
} // namespace

int main(int argc, char* argv[])
{
  // This program owns its process: its VTK peers run on the backend Deform's loops use
  // (STDThread, unless VTK_SMP_BACKEND_IN_USE chooses), so every ratio compares like with
  // like. Deform itself scopes its backend and would leave the peers on Sequential.
  if (!(std::getenv("VTK_SMP_BACKEND_IN_USE") && *std::getenv("VTK_SMP_BACKEND_IN_USE")) &&
    std::string(vtkSMPTools::GetBackend()) == "Sequential")
  {
    vtkSMPTools::SetBackend("STDThread");
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0); // rows appear as they are measured
  std::string which = "all";
  bool vtk2000 = false;
  std::string mesh;
  std::vector<vtkIdType> sizes;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "barr" || arg == "rbf" || arg == "cage" || arg == "normals" || arg == "ffd" ||
      arg == "wire" || arg == "cagebuilder" || arg == "skin" || arg == "bbw" ||
      arg == "multiblock" || arg == "all")
    {
      which = arg;
    }
    else if (arg == "--vtk-2000")
    {
      vtk2000 = true;
    }
    else if (arg == "--mesh" && i + 1 < argc)
    {
      mesh = argv[++i];
    }
    else
    {
      sizes.push_back(std::atoll(argv[i]));
    }
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("Deform benchmark: each table's footnote says how it was timed (see the\n"
              "header of DeformBenchmark.cxx). 'x warp' is the filter's time over\n"
              "vtkWarpVector's in the same process and thread count (1.00 = as fast as\n"
              "touching every point once).\n");
  if (which == "barr" || which == "all")
  {
    BenchmarkBarr(sizes.empty() ? std::vector<vtkIdType>{ 1000000, 10000000 } : sizes, cores);
  }
  if (which == "rbf" || which == "all")
  {
    if (!mesh.empty())
    {
      BenchmarkRBF(ReadSurface(mesh), mesh, cores, vtk2000);
    }
    auto cloud = MakeCloud(sizes.empty() ? 1000000 : sizes.front());
    cloud->GetPointData()->SetVectors(nullptr); // points only, as vtkTransformFilter
    BenchmarkRBF(cloud, "a random point cloud (float)", cores, vtk2000);
  }
  if (which == "ffd" || which == "all")
  {
    if (!mesh.empty())
    {
      BenchmarkLattice(ReadSurface(mesh), mesh, cores);
    }
    auto cloud = MakeCloud(sizes.empty() ? 1000000 : sizes.front());
    cloud->GetPointData()->SetVectors(nullptr);
    BenchmarkLattice(cloud, "a random point cloud (float)", cores);
  }
  if (which == "cage" || which == "all")
  {
    if (!mesh.empty())
    {
      BenchmarkCage(ReadSurface(mesh), mesh, cores, true);
    }
    auto ball = MakeBall(sizes.empty() ? 1000000 : sizes.front());
    BenchmarkCage(ball, "a random point cloud in a ball (float)", cores, true);
  }
  if (which == "normals" || which == "all")
  {
    // Without --mesh: a 25,600-point sphere stands in for the surface.
    vtkSmartPointer<vtkPolyData> surface;
    if (!mesh.empty())
    {
      surface = ReadSurface(mesh);
    }
    else
    {
      vtkNew<vtkSphereSource> sphere;
      sphere->SetThetaResolution(160);
      sphere->SetPhiResolution(162);
      sphere->Update();
      surface = sphere->GetOutput();
      surface->GetPointData()->Initialize();
    }
    BenchmarkCageNormals(surface, mesh.empty() ? "a UV sphere" : mesh, cores);
  }
  if (which == "multiblock" || which == "all")
  {
    BenchmarkMultiblock(sizes.empty() ? 1000000 : sizes.front(), 10, 20, cores);
  }
  if (which == "wire" || which == "all")
  {
    BenchmarkWire(MakeCloud(sizes.empty() ? 1000000 : sizes.front()), cores);
  }
  if (which == "cagebuilder" || which == "all")
  {
    if (!vtkCageBuilder::HasCGAL())
    {
      std::printf("\nCage Builder: Deform was built without CGAL (DEFORM_USE_CGAL=OFF)\n");
    }
    else
    {
      // Without --mesh: a sphere stands in for the surface.
      vtkSmartPointer<vtkPolyData> surface;
      if (!mesh.empty())
      {
        surface = ReadSurface(mesh);
        BenchmarkCageBuilder(surface, mesh, { 200, 1000 });
      }
      else
      {
        vtkNew<vtkSphereSource> sphere;
        sphere->SetThetaResolution(64);
        sphere->SetPhiResolution(64);
        sphere->Update();
        surface = sphere->GetOutput();
      }
      const vtkIdType n = sizes.empty() ? 1000000 : sizes.front();
      BenchmarkCageBuilder(SampleSurface(surface, n),
        "a point cloud sampled on " + (mesh.empty() ? std::string("a sphere") : mesh),
        { 200, 1000 });
    }
  }
  if (which == "skin" || which == "all")
  {
    BenchmarkSkin(sizes.empty() ? 1000000 : sizes.front(), cores);
  }
  if (which == "bbw")
  {
#ifdef DEFORM_HAS_TETGEN
    if (mesh.empty())
    {
      std::printf("bbw needs --mesh FILE.vtp (a closed surface, e.g. the armadillo)\n");
      return 1;
    }
    BenchmarkBBW(ReadSurface(mesh), mesh, cores);
#else
    std::printf("bbw needs a build with TetGen (DEFORM_USE_TETGEN=ON)\n");
    return 1;
#endif
  }
  return 0;
}
