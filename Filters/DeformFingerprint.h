// Content fingerprints of datasets, private to Deform::Filters.
//
// vtkDeformationFilter binds again only when what a bind reads changes. Identity and
// modification time answer that cheaply, but readers and upstream filters hand over new
// objects with the same content at every time step; a fingerprint of the content tells
// those apart from real changes at the cost of one pass over the points.
#ifndef DeformFingerprint_h
#define DeformFingerprint_h

#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkDataArray;
class vtkDataObject;
class vtkPointSet;

namespace deform
{

/** A 64-bit running hash (word-wise multiply-xor; not cryptographic). */
class Fingerprint
{
public:
  void Add(const void* data, std::size_t bytes);
  template <typename T>
  void AddValue(const T& v)
  {
    this->Add(&v, sizeof(T));
  }
  /** The values of every tuple (or -1 for a null array). */
  void AddArray(vtkDataArray* array);
  std::uint64_t Value() const;

private:
  std::uint64_t State = 0x9e3779b97f4a7c15ull;
  std::uint64_t Length = 0;
};

/**
 * The content a bind of a control object reads: its type, points, cells (types and
 * connectivity), and the point or cell arrays named in `arrays`.
 */
std::uint64_t ControlFingerprint(vtkDataObject* control, const std::vector<std::string>& arrays);

/**
 * The content a bind of an input dataset reads: its point count and coordinates, its cell
 * count, and the point arrays named in `arrays`. One pass over the data.
 */
std::uint64_t InputFingerprint(vtkPointSet* input, const std::vector<std::string>& arrays);

} // namespace deform

#endif
