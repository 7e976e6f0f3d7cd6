// Run under `mpiexec -n N`: the mesh comes in pieces (one per rank) and the control object
// exists on rank 0 only, as a single-file reader delivers it. vtkDeformationFilter must
// broadcast the control before binding, and the gathered result must equal a serial run.
#include "vtkTestControlTranslation.h"

#include "vtkDoubleArray.h"
#include "vtkMPIController.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <vector>

namespace
{
vtkSmartPointer<vtkPolyData> MakeControl(double dx)
{
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0.25 + dx, -0.5, 1.0 + 0.5 * dx);
  points->InsertNextPoint(1, 0, 0);
  points->InsertNextPoint(0, 1, 0);
  auto control = vtkSmartPointer<vtkPolyData>::New();
  control->SetPoints(points);
  return control;
}

using Key = std::tuple<long long, long long, long long>;
Key KeyOf(const double x[3])
{
  return Key(std::llround(x[0] * 1e9), std::llround(x[1] * 1e9), std::llround(x[2] * 1e9));
}

// The input point positions travel with the output as an array, to pair points up.
vtkSmartPointer<vtkPolyData> WithRestPositions(vtkPolyData* mesh)
{
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(mesh);
  vtkNew<vtkDoubleArray> rest;
  rest->SetName("RestPosition");
  rest->SetNumberOfComponents(3);
  rest->SetNumberOfTuples(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    rest->SetTuple(i, mesh->GetPoint(i));
  }
  copy->GetPointData()->AddArray(rest);
  return copy;
}
} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  const int rank = controller->GetLocalProcessId();
  const int ranks = controller->GetNumberOfProcesses();

  // This rank's piece of the mesh.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(16);
  sphere->UpdatePiece(rank, ranks, 0);
  auto piece = WithRestPositions(sphere->GetOutput());

  // The control exists on rank 0 only.
  auto rest = rank == 0 ? MakeControl(0) : vtkSmartPointer<vtkPolyData>::New();
  auto deformed = rank == 0 ? MakeControl(0.75) : vtkSmartPointer<vtkPolyData>::New();

  vtkNew<vtkTestControlTranslation> filter;
  filter->SetInputData(0, piece);
  filter->SetInputData(1, rest);
  filter->SetInputData(2, deformed);
  // One piece of several: the filter communicates (the control is broadcast).
  filter->UpdatePiece(rank, ranks, 0);
  vtkNew<vtkPolyData> local;
  local->ShallowCopy(filter->GetOutputDataObject(0));

  int failures = 0;
  if (local->GetNumberOfPoints() != piece->GetNumberOfPoints() || piece->GetNumberOfPoints() == 0)
  {
    std::printf("rank %d: FAILED: %lld output points for a piece of %lld\n", rank,
      static_cast<long long>(local->GetNumberOfPoints()),
      static_cast<long long>(piece->GetNumberOfPoints()));
    ++failures;
  }

  // A multiblock input whose second block exists on rank 0 only: the control objects are
  // synchronised once per execution, not per block, so ranks with fewer blocks do not hang.
  {
    vtkNew<vtkMultiBlockDataSet> blocks;
    blocks->SetNumberOfBlocks(2);
    blocks->SetBlock(0, piece);
    if (rank == 0)
    {
      vtkNew<vtkSphereSource> extra;
      extra->SetCenter(3, 0, 0);
      extra->Update();
      blocks->SetBlock(1, extra->GetOutput());
    }
    vtkNew<vtkTestControlTranslation> composite;
    composite->SetInputData(0, blocks);
    composite->SetInputData(1, rest);
    composite->SetInputData(2, deformed);
    composite->UpdatePiece(rank, ranks, 0);
    auto* out = vtkMultiBlockDataSet::SafeDownCast(composite->GetOutputDataObject(0));
    auto* first = out ? vtkPointSet::SafeDownCast(out->GetBlock(0)) : nullptr;
    double worst = first ? 0.0 : 1.0;
    for (vtkIdType i = 0; first && i < first->GetNumberOfPoints(); ++i)
    {
      double p[3];
      double q[3];
      first->GetPoint(i, p);
      local->GetPoint(i, q);
      worst =
        std::max({ worst, std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2]) });
    }
    if (!first || first->GetNumberOfPoints() != local->GetNumberOfPoints() || worst > 0)
    {
      std::printf("rank %d: FAILED: the multiblock run differs from the single-block run\n", rank);
      ++failures;
    }
  }

  std::vector<vtkSmartPointer<vtkDataObject>> gathered;
  controller->Gather(local, gathered, 0);

  if (rank == 0)
  {
    // The serial run: the whole mesh and the control on rank 0 alone, with the global
    // controller still set and rank 1 waiting in the AllReduce below. One piece: the
    // filter must not communicate (it would hang here).
    vtkNew<vtkSphereSource> whole;
    whole->SetThetaResolution(32);
    whole->SetPhiResolution(16);
    whole->Update();
    vtkNew<vtkTestControlTranslation> serial;
    serial->SetInputData(0, whole->GetOutput());
    serial->SetInputData(1, MakeControl(0));
    serial->SetInputData(2, MakeControl(0.75));
    serial->Update();
    auto* serialOut = vtkPointSet::SafeDownCast(serial->GetOutputDataObject(0));
    if (!serialOut || serialOut->GetNumberOfPoints() != whole->GetOutput()->GetNumberOfPoints())
    {
      std::printf("FAILED: the serial run lost points\n");
      ++failures;
      serialOut = whole->GetOutput(); // keep the reads below in range; the test has failed
    }
    std::map<Key, vtkIdType> serialIndex;
    for (vtkIdType i = 0; i < whole->GetOutput()->GetNumberOfPoints(); ++i)
    {
      serialIndex[KeyOf(whole->GetOutput()->GetPoint(i))] = i;
    }

    double worst = 0;
    vtkIdType compared = 0;
    std::vector<char> seen(static_cast<std::size_t>(whole->GetOutput()->GetNumberOfPoints()), 0);
    for (int r = 0; r < ranks; ++r)
    {
      auto* part = vtkPolyData::SafeDownCast(gathered[r]);
      vtkDataArray* restPositions = part ? part->GetPointData()->GetArray("RestPosition") : nullptr;
      if (!part || !restPositions || part->GetNumberOfPoints() == 0)
      {
        std::printf("FAILED: rank %d returned no deformed points\n", r);
        ++failures;
        continue;
      }
      for (vtkIdType i = 0; i < part->GetNumberOfPoints(); ++i)
      {
        auto found = serialIndex.find(KeyOf(restPositions->GetTuple3(i)));
        if (found == serialIndex.end())
        {
          std::printf("FAILED: rank %d point %lld is not a point of the serial mesh\n", r,
            static_cast<long long>(i));
          ++failures;
          break;
        }
        double p[3];
        double q[3];
        part->GetPoint(i, p);
        serialOut->GetPoint(found->second, q);
        seen[static_cast<std::size_t>(found->second)] = 1;
        worst = std::max(
          worst, std::max({ std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2]) }));
        ++compared;
      }
    }
    std::printf("compared %lld points from %d ranks with the serial run: max difference %g\n",
      static_cast<long long>(compared), ranks, worst);
    if (std::count(seen.begin(), seen.end(), 1) != static_cast<std::ptrdiff_t>(seen.size()))
    {
      std::printf("FAILED: the ranks' pieces do not cover every serial point\n");
      ++failures;
    }
    if (worst > 1e-12)
    {
      std::printf("FAILED: parallel and serial results differ\n");
      ++failures;
    }
  }
  int total = 0;
  controller->AllReduce(&failures, &total, 1, vtkCommunicator::SUM_OP);
  controller->Finalize();
  if (rank == 0)
  {
    std::printf(total == 0 ? "1 passed, 0 failed\n" : "0 passed, 1 failed\n");
  }
  return total == 0 ? 0 : 1;
}
