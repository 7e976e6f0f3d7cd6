#include "DeformFingerprint.h"

#include "vtkAOSDataArrayTemplate.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"

#include <cstring>

namespace deform
{
namespace
{
inline std::uint64_t Mix(std::uint64_t h, std::uint64_t word)
{
  h ^= word;
  h *= 0xff51afd7ed558ccdull; // an odd 64-bit multiplier (MurmurHash3's finaliser)
  return h ^ (h >> 29);
}

// Contiguous values of an array in memory, when it has them (AOS float or double).
const void* Contiguous(vtkDataArray* array, std::size_t& bytes)
{
  const std::size_t values =
    static_cast<std::size_t>(array->GetNumberOfTuples()) * array->GetNumberOfComponents();
  if (auto* f = vtkAOSDataArrayTemplate<float>::FastDownCast(array))
  {
    bytes = values * sizeof(float);
    return f->GetPointer(0);
  }
  if (auto* d = vtkAOSDataArrayTemplate<double>::FastDownCast(array))
  {
    bytes = values * sizeof(double);
    return d->GetPointer(0);
  }
  return nullptr;
}
} // namespace

void Fingerprint::Add(const void* data, std::size_t bytes)
{
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= bytes; i += 8)
  {
    std::uint64_t word;
    std::memcpy(&word, p + i, 8);
    this->State = Mix(this->State, word);
  }
  if (i < bytes)
  {
    std::uint64_t word = 0;
    std::memcpy(&word, p + i, bytes - i);
    this->State = Mix(this->State, word ^ 0xa5a5a5a5ull);
  }
  this->Length += bytes;
}

void Fingerprint::AddArray(vtkDataArray* array)
{
  if (!array)
  {
    this->AddValue(static_cast<vtkIdType>(-1));
    return;
  }
  const vtkIdType n = array->GetNumberOfTuples();
  const int c = array->GetNumberOfComponents();
  this->AddValue(n);
  this->AddValue(c);
  std::size_t bytes = 0;
  if (const void* values = Contiguous(array, bytes))
  {
    this->AddValue(array->GetDataType());
    this->Add(values, bytes);
    return;
  }
  for (vtkIdType t = 0; t < n; ++t)
  {
    for (int k = 0; k < c; ++k)
    {
      this->AddValue(array->GetComponent(t, k));
    }
  }
}

std::uint64_t Fingerprint::Value() const
{
  return Mix(this->State, this->Length);
}

std::uint64_t ControlFingerprint(vtkDataObject* control, const std::vector<std::string>& arrays)
{
  Fingerprint hash;
  if (!control)
  {
    return hash.Value();
  }
  hash.AddValue(control->GetDataObjectType());
  auto* ds = vtkDataSet::SafeDownCast(control);
  if (!ds)
  {
    return hash.Value();
  }
  const vtkIdType n = ds->GetNumberOfPoints();
  hash.AddValue(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    ds->GetPoint(i, x);
    hash.Add(x, sizeof(x));
  }
  const vtkIdType nc = ds->GetNumberOfCells();
  hash.AddValue(nc);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    hash.AddValue(ds->GetCellType(c));
    ds->GetCellPoints(c, ids);
    hash.AddValue(ids->GetNumberOfIds());
    hash.Add(ids->GetPointer(0), sizeof(vtkIdType) * ids->GetNumberOfIds());
  }
  // The point or cell arrays whose values the bind reads (per-control parameters).
  for (const std::string& name : arrays)
  {
    hash.AddArray(ds->GetPointData()->GetArray(name.c_str()));
    hash.AddArray(ds->GetCellData()->GetArray(name.c_str()));
  }
  return hash.Value();
}

std::uint64_t InputFingerprint(vtkPointSet* input, const std::vector<std::string>& arrays)
{
  Fingerprint hash;
  const vtkIdType n = input->GetNumberOfPoints();
  hash.AddValue(n);
  hash.AddValue(input->GetNumberOfCells());
  if (vtkPoints* points = input->GetPoints())
  {
    hash.AddArray(points->GetData());
  }
  for (const std::string& name : arrays)
  {
    hash.AddArray(input->GetPointData()->GetArray(name.c_str()));
  }
  return hash.Value();
}

} // namespace deform
