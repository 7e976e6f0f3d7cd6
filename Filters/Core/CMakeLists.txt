# Deform::Core: the VTK-free math of every method (Eigen in, Eigen out).
set(sources
  CageGeometry.cxx
  CanonicalMesh.cxx
  CellMeasures.cxx
  GlobalDeformation.cxx
  GreedyRBFInterpolant.cxx
  InverseDistanceInterpolant.cxx
  GreenCage.cxx
  GreenCoordinates.cxx
  LatticeDeformation.cxx
  MeanValueCage.cxx
  RBFInterpolant.cxx
  Skinning.cxx
  SkinningWeights.cxx
  SparseCholesky.cxx
  TetrahedralFEM.cxx
  VectorMath.cxx
  WireDeformation.cxx)
set(headers
  CageGeometry.h
  CanonicalMesh.h
  CellMeasures.h
  GlobalDeformation.h
  GreedyRBFInterpolant.h
  InverseDistanceInterpolant.h
  GreenCage.h
  GreenCoordinates.h
  LatticeDeformation.h
  MeanValueCage.h
  RBFInterpolant.h
  Skinning.h
  SkinningWeights.h
  SparseCholesky.h
  TetrahedralFEM.h
  VectorMath.h
  WireDeformation.h)
set(private_headers
  DeformSIMD.h)

add_library(DeformCore STATIC ${sources} ${headers} ${private_headers})
add_library(Deform::Core ALIAS DeformCore)
set_target_properties(DeformCore PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME Core)
target_compile_features(DeformCore PUBLIC cxx_std_17)
target_include_directories(DeformCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/Deform/Core>")
# LAPACK: the dense RBF fit's Cholesky (Debian: OpenBLAS, libopenblas-dev).
find_package(LAPACK REQUIRED)
target_link_libraries(DeformCore PUBLIC Eigen3::Eigen PRIVATE LAPACK::LAPACK)
# CHOLMOD (SuiteSparse): the supernodal sparse Cholesky of SparseCholesky.cxx, when found
# (Debian: libsuitesparse-dev); Eigen's simplicial factor otherwise.
if (DEFORM_USE_CHOLMOD)
  find_path(DEFORM_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(DEFORM_CHOLMOD_LIBRARY cholmod)
  mark_as_advanced(DEFORM_CHOLMOD_INCLUDE_DIR DEFORM_CHOLMOD_LIBRARY)
  if (DEFORM_CHOLMOD_INCLUDE_DIR AND DEFORM_CHOLMOD_LIBRARY)
    set_source_files_properties(SparseCholesky.cxx PROPERTIES
      INCLUDE_DIRECTORIES "${DEFORM_CHOLMOD_INCLUDE_DIR}"
      COMPILE_DEFINITIONS DEFORM_HAS_CHOLMOD)
    get_filename_component(cholmod_dir "${DEFORM_CHOLMOD_LIBRARY}" DIRECTORY)
    if (cholmod_dir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
      target_link_libraries(DeformCore PRIVATE cholmod) # by name: the export stays relocatable
    else ()
      target_link_libraries(DeformCore PRIVATE "${DEFORM_CHOLMOD_LIBRARY}")
    endif ()
    target_link_libraries(DeformCore PRIVATE ${CMAKE_DL_LIBS}) # dlsym: the BLAS's threads
    message(STATUS "Deform: sparse Cholesky by CHOLMOD (${DEFORM_CHOLMOD_LIBRARY})")
  else ()
    message(STATUS "Deform: CHOLMOD not found (libsuitesparse-dev); sparse Cholesky by Eigen")
  endif ()
endif ()
# The math library, where the platform has one apart from libc.
find_library(DEFORM_LIBM m)
mark_as_advanced(DEFORM_LIBM)
if (DEFORM_LIBM)
  target_link_libraries(DeformCore PRIVATE m) # by name: the export stays relocatable
endif ()
# libmvec: glibc's vector math, which GCC calls from VectorMath.cxx's loops (fast-math
# makes glibc declare the vector variants). Elsewhere those loops call the scalar functions.
find_library(DEFORM_LIBMVEC mvec)
mark_as_advanced(DEFORM_LIBMVEC)
if (DEFORM_LIBMVEC)
  target_link_libraries(DeformCore PRIVATE mvec)
endif ()

# Hand-written x86-64 SIMD (AVX2/FMA intrinsics, function multi-versioning, chosen at run time
# by CPU), where the compiler can build it (DeformSIMD.h); the portable code otherwise.
include(CheckCXXSourceCompiles)
check_cxx_source_compiles([[
#include <immintrin.h>
__attribute__((target("avx2,fma"))) double Fused(const double* x)
{
  const __m256d a = _mm256_loadu_pd(x);
  return _mm_cvtsd_f64(_mm256_castpd256_pd128(_mm256_fmadd_pd(a, a, a)));
}
__attribute__((target_clones("avx2", "default"))) int Cloned(int x) { return x + 1; }
int main()
{
  const double x[4] = { 0, 0, 0, 0 };
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return (avx2 ? static_cast<int>(Fused(x)) : 0) + Cloned(-1);
}
]] DEFORM_COMPILER_HAS_X86_SIMD)
if (DEFORM_ENABLE_SIMD AND DEFORM_COMPILER_HAS_X86_SIMD)
  target_compile_definitions(DeformCore PRIVATE DEFORM_X86_SIMD=1)
endif ()
target_compile_options(DeformCore PRIVATE -Wall -Wextra
  # Clang names each omp simd loop it leaves scalar (no vector math library): expected.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
# The RBF sums vectorise across query points (omp simd, no OpenMP runtime); sqrt needs no
# errno for that.
set_source_files_properties(RBFInterpolant.cxx GreedyRBFInterpolant.cxx CageGeometry.cxx Skinning.cxx PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fopenmp-simd")

install(TARGETS DeformCore EXPORT DeformCore
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES ${headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/Deform/Core")
install(EXPORT DeformCore NAMESPACE Deform:: FILE DeformCore-targets.cmake
  DESTINATION "${Deform_CMAKE_DESTINATION}")
# The build tree is usable with find_package(Deform) too (-DDeform_DIR=build/lib/cmake/Deform).
export(EXPORT DeformCore NAMESPACE Deform::
  FILE "${CMAKE_BINARY_DIR}/${Deform_CMAKE_DESTINATION}/DeformCore-targets.cmake")
# The IDW sums and the batched mean value and Green coordinates select (clamps, blends) per lane:
# without trapping math those selects if-convert and the lanes vectorise.
set_source_files_properties(InverseDistanceInterpolant.cxx MeanValueCage.cxx GreenCage.cxx PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
set_source_files_properties(VectorMath.cxx PROPERTIES COMPILE_OPTIONS "-O3;-ffast-math;-fopenmp-simd")
