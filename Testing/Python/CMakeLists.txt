# Python: the `deform` package under Debian's /usr/bin/python3, and the plugin under pvpython.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(DEFORM_PVPYTHON NAMES pvpython REQUIRED)

# The plain-Python tests: one ctest per pytest function, so that a skipped test shows as
# skipped (run_pytest.py exits 77 then) and a failure names its test.
function(deform_add_pytest_file prefix file)
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/${file}" definitions REGEX "^def test_[A-Za-z0-9_]+\\(")
  foreach (definition IN LISTS definitions)
    string(REGEX REPLACE "^def (test_[A-Za-z0-9_]+)\\(.*" "\\1" name "${definition}")
    add_test(NAME "${prefix}.${name}"
      COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.py"
        "${CMAKE_CURRENT_SOURCE_DIR}/${file}::${name}")
    set_tests_properties("${prefix}.${name}" PROPERTIES
      ENVIRONMENT "PYTHONPATH=${DEFORM_PYTHONPATH}" SKIP_RETURN_CODE 77)
  endforeach ()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
endfunction()

deform_add_pytest_file(Python.Package test_deform_python.py)
deform_add_pytest_file(Python.RBF test_rbf_python.py)
deform_add_pytest_file(Python.Cage test_cage_python.py)
deform_add_pytest_file(Python.Wire test_wire_python.py)
deform_add_pytest_file(Python.Skinning test_skinning_python.py)
deform_add_pytest_file(Python.Lattice test_lattice_python.py)
deform_add_pytest_file(Python.SkinningWeights test_skinning_weights_python.py)

add_test(NAME Python.PvpythonPlugin
  COMMAND "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/pvpython_plugin.py" "$<TARGET_FILE:Deform>")
set_tests_properties(Python.PvpythonPlugin PROPERTIES ENVIRONMENT "PYTHONPATH=${DEFORM_PYTHONPATH}")

# The example state file (pin the bottom of a mesh, drag its top) loads and works.
find_program(DEFORM_XVFB_RUN_PY NAMES xvfb-run REQUIRED)
add_test(NAME Python.ExampleStatePinAndDrag
  COMMAND "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_state.py"
    "${CMAKE_SOURCE_DIR}/Data/Examples/rbf_pin_and_drag.py")
set_tests_properties(Python.ExampleStatePinAndDrag PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 120 RUN_SERIAL ON)

# The cage example state (the armadillo, a cage moved by ParaView's Transform filter).
add_test(NAME Python.ExampleStateCageTransform
  COMMAND "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_cage_state.py"
    "${CMAKE_SOURCE_DIR}/Data/Examples/cage_armadillo_transform.py")
set_tests_properties(Python.ExampleStateCageTransform PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 300 RUN_SERIAL ON)

# The wire example state (the armadillo bent by a spline wire along its body axis).
add_test(NAME Python.ExampleStateWireSpline
  COMMAND "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_wire_state.py"
    "${CMAKE_SOURCE_DIR}/Data/Examples/wire_armadillo_spline.py")
set_tests_properties(Python.ExampleStateWireSpline PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 300 RUN_SERIAL ON)

# The Cage Builder example state (the armadillo's cage built by Cage Builder, moved by a
# Transform): the same checks as the state above; needs CGAL.
if (TARGET Deform::Envelope)
  add_test(NAME Python.ExampleStateCageBuilder
    COMMAND "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_cage_state.py"
      "${CMAKE_SOURCE_DIR}/Data/Examples/cage_builder_armadillo.py")
  set_tests_properties(Python.ExampleStateCageBuilder PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
    TIMEOUT 300 RUN_SERIAL ON)
endif ()

# The mesh-morphing example state: a gmsh mesh around a wing (made at load time by
# Debian's gmsh), morphed as the wing pitches; no cell inverts at 10 degrees.
find_program(DEFORM_GMSH NAMES gmsh REQUIRED)
add_test(NAME Python.ExampleStateMorphWing
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/run_requiring.sh" "1 passed, 0 failed"
    "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_morph_state.py"
    "${CMAKE_SOURCE_DIR}/Data/Examples/rbf_morph_wing.py")
set_tests_properties(Python.ExampleStateMorphWing PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 300 RUN_SERIAL ON)

# The lattice direct manipulation state: the picked points land on their targets.
add_test(NAME Python.ExampleStateLatticeDirectManipulation
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/run_requiring.sh" "1 passed, 0 failed"
    "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_lattice_state.py"
    "${CMAKE_SOURCE_DIR}/Data/Examples/lattice_direct_manipulation_armadillo.py")
set_tests_properties(Python.ExampleStateLatticeDirectManipulation PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 300 RUN_SERIAL ON)

# The GUI itself loads the plugin and runs every filter (menus are rebuilt per XML file).
find_program(DEFORM_PARAVIEW_GUI NAMES paraview REQUIRED)
# It must exit 0, print its pass line, and print no warning, error or traceback (the GUI
# exits 0 after a script's exception).
add_test(NAME Python.GuiLoadsThePlugin
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/run_requiring.sh" "GUI plugin load: 1 passed, 0 failed"
    "${DEFORM_XVFB_RUN_PY}" -a -s "-screen 0 1280x1024x24" "${DEFORM_PARAVIEW_GUI}"
    "--script=${CMAKE_CURRENT_SOURCE_DIR}/gui_load_plugin.py" --exit)
set_tests_properties(Python.GuiLoadsThePlugin PROPERTIES
  ENVIRONMENT "DEFORM_PLUGIN=$<TARGET_FILE:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
  TIMEOUT 120 RUN_SERIAL ON)

# The skinning example states: the twisted cylinder (LBS candy wrapper vs DQS volume) and
# the armadillo with point handles.
foreach (state IN ITEMS skinning_twisted_cylinder skinning_armadillo_points)
  add_test(NAME Python.ExampleState_${state}
    COMMAND "${DEFORM_XVFB_RUN_PY}" -a "${DEFORM_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/example_skinning_state.py"
      "${CMAKE_SOURCE_DIR}/Data/Examples/${state}.py")
  set_tests_properties(Python.ExampleState_${state} PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>;PYTHONPATH=${DEFORM_PYTHONPATH}"
    TIMEOUT 300 RUN_SERIAL ON)
endforeach ()

# Every example state loads in the real GUI (as File > Load State runs a Python state) with
# nothing in Output Messages: no VTK warning or error, no traceback, and a view that shows
# data (Utilities/gallery.py, which also makes the README's gallery).
file(GLOB deform_example_states CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/Data/Examples/*.py")
# States that need the optional parts: the Cage Builder (CGAL), Skinning Weights (TetGen).
if (NOT TARGET Deform::Envelope)
  list(FILTER deform_example_states EXCLUDE REGEX "cage_builder_")
endif ()
if (NOT TARGET Deform::Harmonic)
  list(FILTER deform_example_states EXCLUDE REGEX "skinning_weights_bar|skinning_twisted_cylinder")
endif ()
foreach (state_file IN LISTS deform_example_states)
  get_filename_component(state "${state_file}" NAME_WE)
  add_test(NAME GUI.LoadState_${state}
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/run_requiring.sh" "state loaded: ${state}"
      "${DEFORM_XVFB_RUN_PY}" -a -s "-screen 0 1280x1024x24" "${DEFORM_PARAVIEW_GUI}"
      "--script=${CMAKE_SOURCE_DIR}/Utilities/gallery.py" --exit)
  set_tests_properties(GUI.LoadState_${state} PROPERTIES
    ENVIRONMENT "DEFORM_PLUGIN=$<TARGET_FILE:Deform>;DEFORM_STATE=${state_file};PYTHONPATH=${DEFORM_PYTHONPATH}"
    TIMEOUT 300 RUN_SERIAL ON)
endforeach ()
