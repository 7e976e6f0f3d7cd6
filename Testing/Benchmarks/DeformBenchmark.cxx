// On-demand benchmark (not a test): points per second of each Deform filter on 1M and 10M
// points, with every core and with one, side by side with vtkWarpVector run in the same
// process (the memory-bound "touch every point once" floor), as ratios.
//
// Usage: DeformBenchmark [barr|rbf|all] [--vtk-2000] [--mesh FILE.vtp] [number of points ...]
//   --mesh: also run the RBF table on this surface (the demo writes the armadillo to
//           build/demo/armadillo.vtp)
//   barr: Barr's twist/bend/taper vs vtkWarpVector     (default sizes 1M and 10M)
//   rbf:  RBF handle deformation vs vtkThinPlateSplineTransform + vtkTransformFilter,
//         with 500, 1000 and 2000 triharmonic centres and 10000 Wendland centres
//         (default 1M points; VTK at 2000 centres only with --vtk-2000: many minutes)
#include "RadialBasisFunctions.h"
#include "vtkDeformationFilter.h"
#include "vtkGlobalDeformation.h"
#include "vtkRBFDeformation.h"

#include "vtkFloatArray.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkThinPlateSplineTransform.h"
#include "vtkTransformFilter.h"
#include "vtkTrivialProducer.h"
#include "vtkWarpVector.h"
#include "vtkXMLPolyDataReader.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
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
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ threads }, [&] {
    run();
    for (int r = 0; r < repeats; ++r)
    {
      const double cpu0 = CpuSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      run();
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
    auto time = [&](const std::string& name, vtkAlgorithm* filter) {
      auto run = [filter] {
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

void BenchmarkRBF(vtkPolyData* cloud, const std::string& what, int cores, bool vtk2000)
{
  const vtkIdType n = cloud->GetNumberOfPoints();
  double bounds[6];
  cloud->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) + (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  std::printf("\nRBF handle deformation on %s, %lld points, %d cores, backend %s\n",
    what.c_str(), static_cast<long long>(n), cores, vtkSMPTools::GetBackend());
  std::printf("%-30s %8s %8s %10s %10s %10s %12s %12s %8s\n", "centres / kernel", "fit",
    "solve", "bind+eval", "re-deform", "1 thread", "VTK TPS", "VTK / ours", "Mpts/s");
  struct Case
  {
    int Centres;
    int Kernel;
    const char* Name;
    bool CompareWithVTK;
  };
  // VTK's solve is O(k^3) in a plain LU and took 7 s at 500 centres and 86 s at 1000 here,
  // so the 2000-centre comparison runs only on request (--vtk-2000, many minutes).
  const Case cases[] = { { 500, vtkRBFDeformation::TRIHARMONIC, "triharmonic r^3", true },
    { 1000, vtkRBFDeformation::TRIHARMONIC, "triharmonic r^3", true },
    { 2000, vtkRBFDeformation::TRIHARMONIC, "triharmonic r^3", vtk2000 },
    { 2000, vtkRBFDeformation::BIHARMONIC, "biharmonic r (= VTK's R)", false },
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
    vtkSMPTools::LocalScope(vtkSMPTools::Config{ 1 }, [&] {
      targets->SetOutput(moved);
      single = Seconds([&] { rbf->Update(); });
    });
    double vtk = 0;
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
    deform::RBFParameters parameters;
    parameters.Kernel = static_cast<deform::RBFKernel>(c.Kernel);
    parameters.SupportRadius = 0.06 * diagonal;
    deform::RBFInterpolant interpolant;
    const double fit = Seconds([&] { interpolant.Fit(centres, parameters); });
    const double solve = Seconds([&] { interpolant.Solve(displacement); });
    char label[64];
    std::snprintf(label, sizeof(label), "%5d %s", c.Centres, c.Name);
    if (vtk > 0)
    {
      std::printf("%-30s %7.3fs %7.4fs %9.3fs %9.3fs %9.3fs %11.3fs %11.1fx %8.2f\n", label,
        fit, solve, first, again, single, vtk, vtk / first, n / again / 1e6);
    }
    else
    {
      std::printf("%-30s %7.3fs %7.4fs %9.3fs %9.3fs %9.3fs %12s %12s %8.2f\n", label, fit,
        solve, first, again, single, "-", "-", n / again / 1e6);
    }
  }
  std::printf("fit, solve: deform::RBFInterpolant alone (factorisation; one back-substitution).\n"
              "bind+eval: first update (factorisation, solve, evaluation); re-deform: update\n"
              "after the targets move (solve and evaluation only); 1 thread: re-deform on one\n"
              "thread; VTK TPS: vtkThinPlateSplineTransform (basis R) through vtkTransformFilter,\n"
              "end to end, compared with our bind+eval.\n");
}
} // namespace

int main(int argc, char* argv[])
{
  vtkDeformationFilter::UseParallelBackend();
  std::setvbuf(stdout, nullptr, _IOLBF, 0); // rows appear as they are measured
  std::string which = "all";
  bool vtk2000 = false;
  std::string mesh;
  std::vector<vtkIdType> sizes;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "barr" || arg == "rbf" || arg == "all")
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
  std::printf("Deform benchmark: time columns are the best of 3 runs after a warm-up.\n"
              "'x warp' is the filter's time over vtkWarpVector's in the same process and\n"
              "thread count (1.00 = as fast as touching every point once).\n");
  if (which == "barr" || which == "all")
  {
    BenchmarkBarr(sizes.empty() ? std::vector<vtkIdType>{ 1000000, 10000000 } : sizes, cores);
  }
  if (which == "rbf" || which == "all")
  {
    if (!mesh.empty())
    {
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName(mesh.c_str());
      reader->Update();
      vtkNew<vtkPolyData> surface;
      surface->ShallowCopy(reader->GetOutput());
      surface->GetPointData()->Initialize(); // points only, as vtkTransformFilter
      BenchmarkRBF(surface, mesh, cores, vtk2000);
    }
    auto cloud = MakeCloud(sizes.empty() ? 1000000 : sizes.front());
    cloud->GetPointData()->SetVectors(nullptr); // points only, as vtkTransformFilter
    BenchmarkRBF(cloud, "a random point cloud (float)", cores, vtk2000);
  }
  return 0;
}
