# MPI: a C++ program under mpiexec (control object on one rank, broadcast by the base
# class), and pvbatch under mpiexec (Barr's filter on a D3-distributed mesh).
find_program(DEFORM_MPIEXEC NAMES mpiexec REQUIRED)
set(deform_mpi_env
  "OMPI_ALLOW_RUN_AS_ROOT=1"
  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1")

add_executable(TestDeformationFilterMPI
  TestDeformationFilterMPI.cxx
  "${CMAKE_CURRENT_SOURCE_DIR}/../Cxx/vtkTestControlTranslation.cxx")
target_include_directories(TestDeformationFilterMPI PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Cxx")
target_link_libraries(TestDeformationFilterMPI PRIVATE
  Deform::Filters VTK::ParallelMPI VTK::ParallelCore VTK::FiltersSources)
add_test(NAME MPI.ControlOnOneRank
  COMMAND "${DEFORM_MPIEXEC}" -n 2 --oversubscribe $<TARGET_FILE:TestDeformationFilterMPI>)
set_tests_properties(MPI.ControlOnOneRank PROPERTIES
  ENVIRONMENT "${deform_mpi_env}" TIMEOUT 120 PROCESSORS 2)

find_program(DEFORM_PVBATCH NAMES pvbatch REQUIRED)
add_test(NAME MPI.PvbatchD3Serial
  COMMAND "${DEFORM_MPIEXEC}" -n 2 --oversubscribe "${DEFORM_PVBATCH}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_d3.py" "$<TARGET_FILE:Deform>")
set_tests_properties(MPI.PvbatchD3Serial PROPERTIES
  ENVIRONMENT "${deform_mpi_env};PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 180 PROCESSORS 2)

# Every filter under mpiexec -n 2 pvbatch, against its serial run in the same process.
add_test(NAME MPI.PvbatchEveryFilter
  COMMAND "${DEFORM_MPIEXEC}" -n 2 --oversubscribe "${DEFORM_PVBATCH}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_every_filter.py" "$<TARGET_FILE:Deform>")
set_tests_properties(MPI.PvbatchEveryFilter PROPERTIES
  ENVIRONMENT "${deform_mpi_env};PYTHONPATH=${DEFORM_PYTHONPATH}:${CMAKE_CURRENT_SOURCE_DIR}"
  TIMEOUT 300 PROCESSORS 2)

# Client-server: mpiexec -n 2 pvserver on a free local port, pvpython loads the plugin on it
# and compares a cage and a lattice deformation of a distributed mesh with serial.
find_program(DEFORM_PVSERVER NAMES pvserver REQUIRED)
find_program(DEFORM_PVPYTHON NAMES pvpython REQUIRED)
add_test(NAME MPI.ClientServer
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/client_server.py" "${DEFORM_MPIEXEC}"
    "${DEFORM_PVSERVER}" "${DEFORM_PVPYTHON}" "$<TARGET_FILE:Deform>")
set_tests_properties(MPI.ClientServer PROPERTIES
  ENVIRONMENT "${deform_mpi_env};PYTHONPATH=${DEFORM_PYTHONPATH}:${CMAKE_CURRENT_SOURCE_DIR}"
  TIMEOUT 300 PROCESSORS 2)

# Simulation output: an Exodus file (3 element blocks, 4 time steps) read by the IOSS reader
# and deformed by a time series of cages, serially in pvpython and on 2 ranks in pvbatch.
add_test(NAME MPI.ExodusTimeSeriesSerial
  COMMAND "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/exodus_time_series.py"
    "$<TARGET_FILE:Deform>" "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(MPI.ExodusTimeSeriesSerial PROPERTIES
  ENVIRONMENT "PYTHONPATH=${DEFORM_PYTHONPATH}:${CMAKE_CURRENT_SOURCE_DIR}" TIMEOUT 120)
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/two_ranks")
add_test(NAME MPI.ExodusTimeSeriesTwoRanks
  COMMAND "${DEFORM_MPIEXEC}" -n 2 --oversubscribe "${DEFORM_PVBATCH}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/exodus_time_series.py" "$<TARGET_FILE:Deform>"
    "${CMAKE_CURRENT_BINARY_DIR}/two_ranks")
set_tests_properties(MPI.ExodusTimeSeriesTwoRanks PROPERTIES
  ENVIRONMENT "${deform_mpi_env};PYTHONPATH=${DEFORM_PYTHONPATH}:${CMAKE_CURRENT_SOURCE_DIR}"
  TIMEOUT 180 PROCESSORS 2)
