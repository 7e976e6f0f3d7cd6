// Distributed-memory helpers of Deform::Filters (private).
//
// VTK's convention for parallel filters: communicate only when the pipeline asks for one
// piece of several. Every function here takes the controller to use, or null for a serial
// (or one-rank) execution, in which case it communicates nothing. With a controller they
// are collective: every rank of it must call them, in the same order.
#ifndef DeformParallel_h
#define DeformParallel_h

#include "CanonicalMesh.h"

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>
#include <vector>

class vtkDataObject;
class vtkInformation;
class vtkMultiProcessController;

namespace deform
{

/**
 * The controller an execution may communicate with: `controller` when the request in
 * `outInfo` is for one piece of several and the controller has more than one rank,
 * else null (a serial run, or a filter run on one rank alone).
 */
vtkMultiProcessController* ParallelControllerFor(
  vtkMultiProcessController* controller, vtkInformation* outInfo);

/**
 * A control object made whole on every rank: when ranks disagree about its point and cell
 * counts (a reader that delivers it on one rank only), the copy with the most points is
 * broadcast from its rank. Returns `control` itself when nothing had to move.
 */
vtkSmartPointer<vtkDataObject> ShareControl(
  vtkMultiProcessController* controller, vtkDataObject* control);

/**
 * Bounds {xmin, xmax, ymin, ymax, zmin, zmax} of the points of a dataset or of every leaf
 * of a composite dataset, over every rank. Empty input gives xmin > xmax.
 */
void GlobalBounds(vtkMultiProcessController* controller, vtkDataObject* input, double bounds[6]);

/** Element-wise sums over every rank, in place. */
void SumOverRanks(vtkMultiProcessController* controller, std::vector<double>& values);

/** The largest value over every rank. */
long long MaximumOverRanks(vtkMultiProcessController* controller, long long value);

/**
 * Every rank's `local` values, concatenated in rank order, on every rank (variable
 * lengths). `rankSizes`, when given, receives each rank's number of values.
 */
std::vector<double> GatherOnAllRanks(vtkMultiProcessController* controller,
  const std::vector<double>& local, std::vector<vtkIdType>* rankSizes = nullptr);

/** The same for integer values. */
std::vector<long long> GatherOnAllRanks(vtkMultiProcessController* controller,
  const std::vector<long long>& local, std::vector<vtkIdType>* rankSizes = nullptr);

/**
 * The first non-empty message over the ranks (in rank order), on every rank, so that
 * every rank reports the same error; "" when no rank has one.
 */
std::string AgreeOnMessage(vtkMultiProcessController* controller, const std::string& local);

/**
 * Every rank's piece of a mesh (`points` n x 3, `cells` m x k indices into them; k = 0
 * for points alone), on every rank, in canonical form (deform::Canonicalize): the same
 * on every rank and for every partition, ghost and shared points and repeated (ghost)
 * cells merged. Serial (null controller): the canonical form of the piece itself.
 * `localRows`, when given, receives the canonical row of each of this rank's points.
 */
CanonicalMesh GatherCanonicalMesh(vtkMultiProcessController* controller,
  const Eigen::MatrixX3d& points, const Eigen::MatrixXi& cells,
  std::vector<Eigen::Index>* localRows = nullptr);

} // namespace deform

#endif
