/**
 * The fuzz layer's harness: every case runs in a child process of its own (fork), with a
 * time limit and, outside sanitizer builds, a memory cap, and is judged by what a user can
 * see: an error with a message and an empty output, or a success whose output is finite,
 * keeps the input's points, and leaves the inputs unchanged.
 *
 * A case is a function that builds its inputs and filter (in the child: the parent never
 * runs VTK, so no thread pool is forked) and returns a Run: the filter, ready to Update,
 * its inputs, and what is expected of it. The child hashes the inputs, updates the filter,
 * judges, and writes its verdict ("" = pass) to a pipe.
 */
#ifndef DeformFuzz_h
#define DeformFuzz_h

#include <functional>
#include <string>
#include <vector>

#include "vtkSmartPointer.h"

class vtkAlgorithm;
class vtkDataObject;

namespace deformfuzz
{
/** What a case expects beyond the general rules. */
enum class Expect
{
  ErrorOrValid, // either an error with an empty output, or a valid success
  Error,        // the input makes the method meaningless: it must be refused
  Success,      // a valid input (hostile only in form): it must succeed
};

/** One executed case, as the child sees it. */
struct Run
{
  vtkSmartPointer<vtkAlgorithm> Filter;               // set up, not yet updated
  std::vector<vtkSmartPointer<vtkDataObject>> Inputs; // the objects given to the filter
  Expect Expectation = Expect::ErrorOrValid;
  bool KeepsPoints = true; // a deformation: the output has the input's (port 0) points
  /** An extra check of a successful output: "" when right, else what is wrong. */
  std::function<std::string(vtkDataObject* output)> Check;
};

/** A named case: builds its Run in the child process. */
struct Case
{
  std::string Name;
  std::function<Run()> Make;
};

/**
 * Runs every case in a child of its own, `limit` seconds each, prints one line per case,
 * and returns the failures ("name: verdict").
 */
std::vector<std::string> RunCases(const std::vector<Case>& cases, double limit);

/** The content of a data object (points, cells, all arrays, field data, recursively). */
std::size_t ContentHash(vtkDataObject* object);

/** Points in the output (all leaves of a composite one); 0 for anything else. */
long long NumberOfPoints(vtkDataObject* object);

/** Whether every point of the output (all leaves) is finite. */
bool PointsFinite(vtkDataObject* object);
}

#endif
