// vtkDeformationFilter: the bindings it keeps, one per block of a composite input, and
// which blocks must bind again (by identity and time first, then by content).
#include "vtkDeformationFilter.h"
#include "vtkDeformationFilterInternals.h"

#include "DeformFingerprint.h"

#include "vtkDataSet.h"
#include "vtkPointSet.h"

#include <iterator>

using deform::detail::BindingSlot;

//------------------------------------------------------------------------------
int vtkDeformationFilter::GetNumberOfBindings() const
{
  return static_cast<int>(this->Internal->Slots.size());
}

double vtkDeformationFilter::GetBindingMemorySize() const
{
  double bytes = 0.0;
  for (const auto& slot : this->Internal->Slots)
  {
    bytes += slot.second.Data ? static_cast<double>(slot.second.Data->GetMemorySize()) : 0.0;
  }
  return bytes;
}

std::size_t vtkDeformationFilter::GetBindingMemoryOfOtherBlocks() const
{
  std::size_t bytes = 0;
  for (const auto& slot : this->Internal->Slots)
  {
    if (slot.first != this->Internal->Binding && slot.second.Data)
    {
      bytes += slot.second.Data->GetMemorySize();
    }
  }
  return bytes;
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::Internals::ForgetStaleBindings(vtkMTimeType parametersTime)
{
  // Bindings of another rest control or other parameters are stale: every block binds
  // again, and the method's shared state (the prepared control) is rebuilt by that.
  for (auto s = this->Slots.begin(); s != this->Slots.end();)
  {
    const bool stale =
      s->second.RestContent != this->RestContent || s->second.ParametersTime != parametersTime;
    s = stale ? this->Slots.erase(s) : std::next(s);
  }
}

void vtkDeformationFilter::Internals::MarkAllUnused()
{
  for (auto& slot : this->Slots)
  {
    slot.second.Used = false;
  }
}

void vtkDeformationFilter::Internals::ForgetUnusedBindings()
{
  for (auto s = this->Slots.begin(); s != this->Slots.end();)
  {
    s = s->second.Used ? std::next(s) : this->Slots.erase(s);
  }
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::BindBlock(const Block& block, vtkPointSet* input, vtkDataObject* rest)
{
  Internals& I = *this->Internal;
  const bool perInput = this->BindDependsOnInput();
  const long long index = perInput ? block.Index : -1;
  const vtkMTimeType parameters = this->BindingParametersTime.GetMTime();
  auto sameControl = [&](const BindingSlot& slot)
  {
    return slot.RestContent == I.RestContent && slot.ParametersTime == parameters &&
      this->BindingSuffices(slot.Data.get(), input);
  };
  auto use = [&](BindingSlot& slot)
  {
    slot.Used = true;
    if (slot.Data)
    {
      this->SetCurrentBinding(slot.Data);
    }
    return true;
  };

  // The binding of this block, by identity and time, then by content (a new object with
  // the same points, as readers make at every time step; or a renumbered block).
  auto found = I.Slots.find(index);
  if (found != I.Slots.end() && sameControl(found->second) &&
    (!perInput ||
      (found->second.Input == block.Input && found->second.InputMTime == block.Input->GetMTime())))
  {
    return use(found->second);
  }
  const std::uint64_t content =
    perInput ? deform::InputFingerprint(input, this->BindingInputArrays()) : 0;
  if (perInput)
  {
    BindingSlot* same = nullptr;
    if (found != I.Slots.end() && sameControl(found->second) &&
      found->second.InputContent == content)
    {
      same = &found->second;
    }
    for (auto& slot : I.Slots)
    {
      if (!same && slot.second.Data && sameControl(slot.second) &&
        slot.second.InputContent == content)
      {
        same = &slot.second;
      }
    }
    if (same)
    {
      BindingSlot& slot = I.Slots[index];
      if (&slot != same)
      {
        slot = *same;
      }
      slot.Input = block.Input;
      slot.InputMTime = block.Input->GetMTime();
      return use(slot);
    }
  }

  // Bind.
  // Nothing is bound to non-finite points (the methods' searches and solves would fail
  // in ways that say nothing about the cause, or crash).
  if (!deform::detail::AllFinite(input))
  {
    I.Slots.clear();
    this->Fail(block.Output,
      "The input has non-finite (NaN or infinite) point coordinates; "
      "remove or fix those points before deforming.");
    return false;
  }
  I.Binding = index;
  I.Slots.erase(index);
  this->SetProgressText("Binding");
  this->UpdateBindProgress(0.0);
  const std::string problem = this->Bind(input, rest);
  ++this->BindCount;
  this->UpdateBindProgress(1.0);
  this->ProgressOffset = 0.5;
  if (!problem.empty() || this->CheckAbort())
  {
    // A failed or aborted bind may leave the method's shared state half made: bind every
    // block again next time. Aborted: an empty output, without an error.
    I.Slots.clear();
    if (problem.empty() || problem == "aborted")
    {
      block.Output->Initialize();
    }
    else
    {
      this->Fail(block.Output, problem);
    }
    return false;
  }
  BindingSlot slot;
  slot.Input = block.Input;
  slot.InputMTime = block.Input->GetMTime();
  slot.InputContent = content;
  slot.RestContent = I.RestContent;
  slot.ParametersTime = parameters;
  slot.Data = this->GetCurrentBinding();
  slot.Used = true;
  if (!slot.Data)
  {
    I.Slots.clear(); // the method keeps one binding: the others are gone
  }
  I.Slots[index] = slot;
  return true;
}
