# The test layers, each run by ctest:
#   Core/      GoogleTest on the VTK-free Deform::Core
#   Cxx/       GoogleTest on the VTK filters (and the base class, through a test subclass)
#   Python/    /usr/bin/python3 importing the `deform` package; pvpython loading the plugin
#   XML/       the ParaView GUI under xvfb-run, replaying a recorded event script
#   MPI        mpiexec -n 2 runs compared with serial runs
#   Downstream an application built against the installed package
#   Fuzz/      generated hostile inputs for every filter, each case in a process of its own
find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(Core)
add_subdirectory(Cxx)
add_subdirectory(Fuzz)
if (DEFORM_BUILD_PLUGIN AND NOT DEFORM_ENABLE_SANITIZERS)
  add_subdirectory(Python)
  add_subdirectory(MPI)
  add_subdirectory(XML)
  add_subdirectory(Downstream)
endif ()
add_subdirectory(Benchmarks)
