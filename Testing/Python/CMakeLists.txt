# Python: the `deform` package under Debian's /usr/bin/python3, and the plugin under pvpython.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(DEFORM_PVPYTHON NAMES pvpython REQUIRED)

add_test(NAME Python.Package
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/test_deform_python.py")
set_tests_properties(Python.Package PROPERTIES ENVIRONMENT "PYTHONPATH=${DEFORM_PYTHONPATH}")

add_test(NAME Python.PvpythonPlugin
  COMMAND "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/pvpython_plugin.py" "$<TARGET_FILE:Deform>")
set_tests_properties(Python.PvpythonPlugin PROPERTIES ENVIRONMENT "PYTHONPATH=${DEFORM_PYTHONPATH}")

add_test(NAME Python.RBF
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/test_rbf_python.py")
set_tests_properties(Python.RBF PROPERTIES ENVIRONMENT "PYTHONPATH=${DEFORM_PYTHONPATH}")
