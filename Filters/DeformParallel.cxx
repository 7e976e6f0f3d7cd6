#include "DeformParallel.h"

#include "vtkCommunicator.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObjectTypes.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <limits>

namespace deform
{
namespace
{
vtkIdType NumberOfPoints(vtkDataObject* object)
{
  auto* ds = vtkDataSet::SafeDownCast(object);
  return ds ? ds->GetNumberOfPoints() : 0;
}

vtkIdType NumberOfCells(vtkDataObject* object)
{
  auto* ds = vtkDataSet::SafeDownCast(object);
  return ds ? ds->GetNumberOfCells() : 0;
}

template <typename T>
std::vector<T> Gather(vtkMultiProcessController* controller, const std::vector<T>& local,
  std::vector<vtkIdType>* rankSizes)
{
  if (!controller)
  {
    if (rankSizes)
    {
      rankSizes->assign(1, static_cast<vtkIdType>(local.size()));
    }
    return local;
  }
  const int ranks = controller->GetNumberOfProcesses();
  vtkIdType size = static_cast<vtkIdType>(local.size());
  std::vector<vtkIdType> sizes(ranks);
  controller->AllGather(&size, sizes.data(), 1);
  std::vector<vtkIdType> offsets(ranks, 0);
  for (int r = 1; r < ranks; ++r)
  {
    offsets[r] = offsets[r - 1] + sizes[r - 1];
  }
  std::vector<T> all(static_cast<std::size_t>(offsets[ranks - 1] + sizes[ranks - 1]));
  // An empty local buffer still needs a valid pointer for MPI.
  T dummy{};
  controller->AllGatherV(local.empty() ? &dummy : local.data(), all.empty() ? &dummy : all.data(),
    size, sizes.data(), offsets.data());
  if (rankSizes)
  {
    *rankSizes = sizes;
  }
  return all;
}
} // namespace

vtkMultiProcessController* ParallelControllerFor(
  vtkMultiProcessController* controller, vtkInformation* outInfo)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  const int pieces = outInfo && outInfo->Has(SDDP::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES())
    : 1;
  return pieces > 1 && controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
}

vtkSmartPointer<vtkDataObject> ShareControl(
  vtkMultiProcessController* controller, vtkDataObject* control)
{
  if (!controller)
  {
    return control;
  }
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();
  long long local[2] = { NumberOfPoints(control), NumberOfCells(control) };
  std::vector<long long> all(2 * ranks);
  controller->AllGather(local, all.data(), 2);
  int root = 0;
  bool same = true;
  for (int r = 1; r < ranks; ++r)
  {
    same &= all[2 * r] == all[0] && all[2 * r + 1] == all[1];
    if (all[2 * r] > all[2 * root] ||
      (all[2 * r] == all[2 * root] && all[2 * r + 1] > all[2 * root + 1]))
    {
      root = r;
    }
  }
  if (same)
  {
    return control;
  }
  int type = control ? control->GetDataObjectType() : -1;
  controller->Broadcast(&type, 1, root);
  if (rank == root)
  {
    controller->Broadcast(control, root);
    return control;
  }
  auto received = vtkSmartPointer<vtkDataObject>::Take(vtkDataObjectTypes::NewDataObject(type));
  if (!received)
  {
    return control;
  }
  controller->Broadcast(received, root);
  return received;
}

void GlobalBounds(vtkMultiProcessController* controller, vtkDataObject* input, double bounds[6])
{
  const double inf = std::numeric_limits<double>::infinity();
  double lo[3] = { inf, inf, inf };
  double hi[3] = { -inf, -inf, -inf };
  auto add = [&](vtkDataSet* ds)
  {
    if (!ds || ds->GetNumberOfPoints() == 0)
    {
      return;
    }
    double b[6];
    ds->GetBounds(b);
    for (int d = 0; d < 3; ++d)
    {
      lo[d] = std::min(lo[d], b[2 * d]);
      hi[d] = std::max(hi[d], b[2 * d + 1]);
    }
  };
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      add(vtkDataSet::SafeDownCast(it->GetCurrentDataObject()));
    }
  }
  else
  {
    add(vtkDataSet::SafeDownCast(input));
  }
  if (controller)
  {
    double globalLo[3], globalHi[3];
    controller->AllReduce(lo, globalLo, 3, vtkCommunicator::MIN_OP);
    controller->AllReduce(hi, globalHi, 3, vtkCommunicator::MAX_OP);
    std::copy(globalLo, globalLo + 3, lo);
    std::copy(globalHi, globalHi + 3, hi);
  }
  for (int d = 0; d < 3; ++d)
  {
    bounds[2 * d] = lo[d];
    bounds[2 * d + 1] = hi[d];
  }
}

void SumOverRanks(vtkMultiProcessController* controller, std::vector<double>& values)
{
  if (!controller || values.empty())
  {
    return;
  }
  std::vector<double> sums(values.size());
  controller->AllReduce(
    values.data(), sums.data(), static_cast<vtkIdType>(values.size()), vtkCommunicator::SUM_OP);
  values.swap(sums);
}

long long MaximumOverRanks(vtkMultiProcessController* controller, long long value)
{
  if (!controller)
  {
    return value;
  }
  long long result = value;
  controller->AllReduce(&value, &result, 1, vtkCommunicator::MAX_OP);
  return result;
}

std::vector<double> GatherOnAllRanks(vtkMultiProcessController* controller,
  const std::vector<double>& local, std::vector<vtkIdType>* rankSizes)
{
  return Gather(controller, local, rankSizes);
}

std::vector<long long> GatherOnAllRanks(vtkMultiProcessController* controller,
  const std::vector<long long>& local, std::vector<vtkIdType>* rankSizes)
{
  return Gather(controller, local, rankSizes);
}

std::string AgreeOnMessage(vtkMultiProcessController* controller, const std::string& local)
{
  if (!controller)
  {
    return local;
  }
  std::vector<long long> bytes(local.begin(), local.end());
  std::vector<vtkIdType> sizes;
  const std::vector<long long> all = Gather(controller, bytes, &sizes);
  std::size_t offset = 0;
  for (vtkIdType size : sizes)
  {
    if (size > 0)
    {
      return std::string(all.begin() + offset, all.begin() + offset + size);
    }
    offset += static_cast<std::size_t>(size);
  }
  return std::string();
}

CanonicalMesh GatherCanonicalMesh(vtkMultiProcessController* controller,
  const Eigen::MatrixX3d& points, const Eigen::MatrixXi& cells,
  std::vector<Eigen::Index>* localRows)
{
  if (!controller)
  {
    CanonicalMesh mesh = Canonicalize(points, cells);
    if (localRows)
    {
      *localRows = mesh.PointMap;
    }
    return mesh;
  }
  // Cells of every rank have one size (a rank with no cells may say 0; a rank whose cells
  // have another size contributes its points only).
  const long long k = MaximumOverRanks(controller, static_cast<long long>(cells.cols()));
  std::vector<double> xyz(static_cast<std::size_t>(3 * points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      xyz[static_cast<std::size_t>(3 * i + d)] = points(i, d);
    }
  }
  std::vector<vtkIdType> pointSizes;
  const std::vector<double> allXYZ = Gather(controller, xyz, &pointSizes);
  const int rank = controller->GetLocalProcessId();
  std::vector<long long> offsets(pointSizes.size() + 1, 0);
  for (std::size_t r = 0; r < pointSizes.size(); ++r)
  {
    offsets[r + 1] = offsets[r] + pointSizes[r] / 3;
  }
  // This rank's cells, numbered among all points.
  std::vector<long long> ids;
  if (cells.cols() == k)
  {
    ids.reserve(static_cast<std::size_t>(cells.size()));
    for (Eigen::Index c = 0; c < cells.rows(); ++c)
    {
      for (Eigen::Index i = 0; i < k; ++i)
      {
        ids.push_back(offsets[rank] + cells(c, i));
      }
    }
  }
  const std::vector<long long> allIds = Gather(controller, ids, nullptr);
  Eigen::MatrixX3d allPoints(static_cast<Eigen::Index>(allXYZ.size() / 3), 3);
  for (Eigen::Index i = 0; i < allPoints.rows(); ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      allPoints(i, d) = allXYZ[static_cast<std::size_t>(3 * i + d)];
    }
  }
  Eigen::MatrixXi allCells(k > 0 ? static_cast<Eigen::Index>(allIds.size() / k) : 0, k);
  for (Eigen::Index c = 0; c < allCells.rows(); ++c)
  {
    for (Eigen::Index i = 0; i < k; ++i)
    {
      allCells(c, i) = static_cast<int>(allIds[static_cast<std::size_t>(c * k + i)]);
    }
  }
  CanonicalMesh mesh = Canonicalize(allPoints, allCells);
  if (localRows)
  {
    localRows->assign(
      mesh.PointMap.begin() + offsets[rank], mesh.PointMap.begin() + offsets[rank + 1]);
  }
  return mesh;
}

} // namespace deform
