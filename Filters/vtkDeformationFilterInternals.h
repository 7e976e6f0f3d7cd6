// Private to vtkDeformationFilter: what its translation units share.
//
//   vtkDeformationFilter.cxx                 the pipeline: ports, blocks, one execution
//   vtkDeformationFilterBindingCache.cxx     which blocks bind, and the bindings kept
//   vtkDeformationFilterDistributed.cxx      what the ranks of a distributed run do together
//   vtkDeformationFilterGeometricArrays.cxx  points, vectors and normals through the map
#ifndef vtkDeformationFilterInternals_h
#define vtkDeformationFilterInternals_h

#include "vtkDeformationFilter.h"

#include "vtkSmartPointer.h"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

class vtkDataSet;
class vtkInformationVector;

namespace deform
{
namespace detail
{
/** Whether every point of `ds` has finite coordinates. */
bool AllFinite(vtkDataSet* ds);

/**
 * One binding: what it was made from, and the method's results (null for a method that
 * keeps one binding only, in its own members).
 */
struct BindingSlot
{
  vtkDataSet* Input = nullptr; // identity and time first: the cheap check
  vtkMTimeType InputMTime = 0;
  std::uint64_t InputContent = 0; // then the content
  std::uint64_t RestContent = 0;
  vtkMTimeType ParametersTime = 0;
  std::shared_ptr<vtkDeformationFilter::Binding> Data;
  bool Used = false; // by the current execution
};
} // namespace detail
} // namespace deform

// A leaf of the input (or the input itself) and its output.
struct vtkDeformationFilter::Block
{
  long long Index = 0;         // flat index in a composite input, 0 otherwise
  vtkDataSet* Input = nullptr; // as given
  vtkPointSet* Output = nullptr;
  std::string Label;         // "block 3 ('wing'): " in a composite input, else ""
  double ProgressBase = 0.0; // its share of the progress range
  double ProgressSpan = 1.0;
};

struct vtkDeformationFilter::Internals
{
  // By flat index; -1 is the one binding of a method whose bind ignores the input.
  std::map<long long, deform::detail::BindingSlot> Slots;
  long long Binding = 0;         // the slot being bound
  std::uint64_t RestContent = 0; // this execution's rest control

  // The binding cache (vtkDeformationFilterBindingCache.cxx).
  /** Forgets the bindings made from another rest control or other binding parameters. */
  void ForgetStaleBindings(vtkMTimeType parametersTime);
  /** Starts an execution: no binding used yet. */
  void MarkAllUnused();
  /** Ends an execution: forgets the bindings of blocks that are gone. */
  void ForgetUnusedBindings();

  // The distributed steps (vtkDeformationFilterDistributed.cxx). Collective: with a
  // parallel controller, every rank calls them at the same point of every execution.
  /**
   * The control objects of ports 1 and 2, whole on every rank, or the rest control made
   * from the whole input (ControlFromInput). Returns a problem to report, or "".
   */
  static std::string ShareControls(vtkDeformationFilter* self, vtkInformationVector** inputVector,
    vtkDataObject* input, vtkSmartPointer<vtkDataObject>& rest,
    vtkSmartPointer<vtkDataObject>& deformed);
  /**
   * The whole input's extent over every rank: sets FiniteDifferenceLength to its bounding
   * box's diagonal. Returns a problem to report (an extent beyond doubles), or "".
   */
  static std::string MeasureWholeInput(vtkDeformationFilter* self, vtkDataObject* input);
  /**
   * This execution's inverted cells: this rank's (0 when `ok` is false), summed over the
   * ranks when Refuse Inverted Cells is on, so that every rank refuses together.
   */
  static long long InvertedCellsToReport(vtkDeformationFilter* self, bool ok);

  // The blocks (vtkDeformationFilter.cxx).
  /**
   * The dataset, or each dataset leaf of a composite one with its output leaf made and
   * placed in `output` (which gets the input's structure), with its share of progress.
   */
  static std::vector<Block> CollectBlocks(vtkDataObject* input, vtkDataObject* output);
};

#endif
