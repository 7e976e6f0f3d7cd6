cmake_minimum_required(VERSION 3.16)
# C is needed too: ParaView's FindHDF5 runs a C try_compile.
project(Deform VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
# Installed libraries, plugin and Python module find libDeformFilters relative to themselves
# (lib/, lib/paraview-5.11/plugins/Deform/, lib/python3/dist-packages/deform/).
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../../..")

option(DEFORM_BUILD_PLUGIN "Build the ParaView plugin and the Python package" ON)
option(DEFORM_USE_TETGEN "Build harmonic cage coordinates, which need TetGen (AGPL-3.0)" ON)
option(DEFORM_USE_CGAL "Build the Cage Builder (automatic cages), which needs CGAL (GPL-3.0-or-later)" ON)
option(DEFORM_USE_CHOLMOD "Factor the sparse systems (skinning weights, harmonic coordinates) with CHOLMOD when it is found (SuiteSparse; its Supernodal module is GPL-2.0+); OFF: Eigen's simplicial Cholesky" ON)
option(DEFORM_ENABLE_SIMD "Use the hand-written x86-64 SIMD paths (AVX2/FMA, chosen at run time) where the compiler supports them; OFF: the portable code only" ON)
option(DEFORM_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
include(CTest)

if (DEFORM_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif ()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ParaView 5.10 REQUIRED)

set(Deform_CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/Deform")

# The VTK-free math core (Deform::Core).
add_subdirectory(Filters/Core)
# The optional TetGen-dependent core (Deform::Harmonic): harmonic cage coordinates. TetGen
# is AGPL-3.0, so a DeformFilters library built with it is distributed under the AGPL too;
# configure with -DDEFORM_USE_TETGEN=OFF for a BSD-only build.
if (DEFORM_USE_TETGEN)
  add_subdirectory(Filters/TetGen)
endif ()
# The optional CGAL-dependent core (Deform::Envelope): automatic cages. CGAL's packages used
# there are GPL-3.0-or-later, so a DeformFilters library built with it is distributed under
# the GPL too; configure with -DDEFORM_USE_CGAL=OFF for a build without it.
if (DEFORM_USE_CGAL)
  add_subdirectory(Filters/CGAL)
endif ()

# The VTK module (Deform::Filters), built outside the plugin so that the plugin and the
# Python package share one library.
vtk_module_find_modules(deform_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Filters")
vtk_module_scan(
  MODULE_FILES        ${deform_module_files}
  REQUEST_MODULES     Deform::Filters
  PROVIDES_MODULES    deform_modules
  ENABLE_TESTS        OFF)
vtk_module_build(
  MODULES             ${deform_modules}
  INSTALL_EXPORT      Deform
  CMAKE_DESTINATION   "${Deform_CMAKE_DESTINATION}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/Deform"
  VERSION             "${PROJECT_VERSION}"
  SOVERSION           "${PROJECT_VERSION_MAJOR}")

if (DEFORM_BUILD_PLUGIN)
  add_subdirectory(Wrapping/Python)
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  deform_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    RUNTIME_DESTINATION  "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION  "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    PLUGINS ${deform_plugins})
endif ()

# Package configuration for find_package(Deform).
include(CMakePackageConfigHelpers)
configure_package_config_file(
  "${CMAKE_CURRENT_SOURCE_DIR}/Utilities/DeformConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/${Deform_CMAKE_DESTINATION}/DeformConfig.cmake"
  INSTALL_DESTINATION "${Deform_CMAKE_DESTINATION}")
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/${Deform_CMAKE_DESTINATION}/DeformConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
install(FILES
  "${CMAKE_BINARY_DIR}/${Deform_CMAKE_DESTINATION}/DeformConfig.cmake"
  "${CMAKE_BINARY_DIR}/${Deform_CMAKE_DESTINATION}/DeformConfigVersion.cmake"
  DESTINATION "${Deform_CMAKE_DESTINATION}")

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
