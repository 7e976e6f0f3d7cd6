// Batched transcendental functions, vectorised through glibc's libmvec (4 doubles per AVX2
// instruction). The coordinate kernels gather their arguments in arrays first, so that
// these loops, not scalar calls, take the time. Accuracy: libmvec's, within 4 ulp.
#ifndef deform_VectorMath_h
#define deform_VectorMath_h

#include <cstddef>

namespace deform
{
namespace vectormath
{
/** out[i] = atan2(y[i], x[i]) for i < n. */
void Atan2(const double* y, const double* x, double* out, std::size_t n);
/** out[i] = atan(x[i]). */
void Atan(const double* x, double* out, std::size_t n);
/** out[i] = log(x[i]). */
void Log(const double* x, double* out, std::size_t n);
} // namespace vectormath
} // namespace deform

#endif
