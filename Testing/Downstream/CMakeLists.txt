# Install to a prefix, build an application with find_package(Deform), run it, and load the
# installed plugin and Python package from there.
add_test(NAME Downstream.InstalledPackage
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.sh" "${CMAKE_BINARY_DIR}"
    "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/work")
set_tests_properties(Downstream.InstalledPackage PROPERTIES TIMEOUT 600 RUN_SERIAL ON)
