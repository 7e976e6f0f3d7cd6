// On-demand benchmark (not a test): points per second of each Deform filter on 1M and 10M
// points, with every core and with one, side by side with vtkWarpVector run in the same
// process (the memory-bound "touch every point once" floor), as ratios.
//
// Usage: DeformBenchmark [number of points ...]     (default: 1000000 10000000)
#include "vtkDeformationFilter.h"
#include "vtkGlobalDeformation.h"

#include "vtkFloatArray.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkWarpVector.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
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
} // namespace

int main(int argc, char* argv[])
{
  vtkDeformationFilter::UseParallelBackend();
  std::vector<vtkIdType> sizes;
  for (int i = 1; i < argc; ++i)
  {
    sizes.push_back(std::atoll(argv[i]));
  }
  if (sizes.empty())
  {
    sizes = { 1000000, 10000000 };
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("Deform benchmark: time columns are the best of 3 runs after a warm-up.\n"
              "'x warp' is the filter's time over vtkWarpVector's in the same process and\n"
              "thread count (1.00 = as fast as touching every point once).\n");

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
  return 0;
}
