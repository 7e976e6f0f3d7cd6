// Compiled with -O3 -ffast-math -fopenmp-simd (see CMakeLists.txt): fast-math is what
// makes glibc declare its vector variants (math-vector.h); only these loops get it.
#include "VectorMath.h"

#include "DeformSIMD.h"

#include <cmath>

namespace deform
{
namespace vectormath
{
DEFORM_CLONES_AVX2 void Atan2(const double* y, const double* x, double* out, std::size_t n)
{
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = std::atan2(y[i], x[i]);
  }
}

DEFORM_CLONES_AVX2 void Atan(const double* x, double* out, std::size_t n)
{
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = std::atan(x[i]);
  }
}

DEFORM_CLONES_AVX2 void Log(const double* x, double* out, std::size_t n)
{
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = std::log(x[i]);
  }
}
} // namespace vectormath
} // namespace deform
