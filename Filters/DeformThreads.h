// Private helper of the Deform filters: their loops on every core, without touching the
// process's vtkSMPTools set-up. Not installed, not wrapped.
#ifndef DeformThreads_h
#define DeformThreads_h

#include "vtkSMPTools.h"

#include <cstdlib>
#include <cstring>
#include <utility>

namespace deform
{
/**
 * Whether Deform's own loops should run under a scoped STDThread backend: the backend in
 * use is Sequential (Debian's VTK default, which would keep every loop on one core) and the
 * user did not choose one with VTK_SMP_BACKEND_IN_USE. Read at every call.
 */
inline bool WantsScopedThreads()
{
#if VTK_SMP_ENABLE_STDTHREAD
  const char* requested = std::getenv("VTK_SMP_BACKEND_IN_USE");
  if (requested && *requested)
  {
    return false;
  }
  return std::strcmp(vtkSMPTools::GetBackend(), "Sequential") == 0;
#else
  return false;
#endif
}

/**
 * Run `work` (a callable with no arguments) with vtkSMPTools set up for Deform's loops, and
 * restore the caller's set-up afterwards, also when `work` throws
 * (vtkSMPTools::LocalScope, VTK 9.2). When WantsScopedThreads(), the scope switches to
 * STDThread and keeps the caller's thread count (vtkSMPTools::Initialize(n), or
 * VTK_SMP_MAX_THREADS, or every core); otherwise the caller's backend runs `work` as it is.
 * Not thread safe, like LocalScope itself: call it from the thread that runs the pipeline.
 */
template <class Work>
void WithDeformThreads(Work&& work)
{
  if (!WantsScopedThreads())
  {
    std::forward<Work>(work)();
    return;
  }
  vtkSMPTools::Config config(vtk::detail::smp::vtkSMPToolsAPI::GetInstance());
  config.Backend = "STDThread";
  vtkSMPTools::LocalScope(config, std::forward<Work>(work));
}
} // namespace deform

#endif
