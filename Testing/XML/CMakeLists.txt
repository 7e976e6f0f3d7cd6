# The ParaView GUI on a virtual screen: replay a recorded event script that uses the
# Filters > Deformation menu, then compare the view with a baseline image (made by the same
# playback and checked by eye; a missing baseline fails with ImageNotFound).
find_program(DEFORM_PARAVIEW NAMES paraview REQUIRED)
find_program(DEFORM_XVFB_RUN NAMES xvfb-run REQUIRED)
foreach (test IN ITEMS TestTwistBendTaperGUI TestLatticeBuilderGUI TestCageDeformationGUI
                       TestRBFDeformationGUI TestLatticeBoxGUI)
  add_test(NAME GUI.${test}
    COMMAND "${DEFORM_XVFB_RUN}" -a -s "-screen 0 1280x1024x24"
      "${DEFORM_PARAVIEW}" --dr
        "--test-directory=${CMAKE_CURRENT_BINARY_DIR}/${test}"
        "--test-script=${CMAKE_CURRENT_SOURCE_DIR}/${test}.xml"
        "--test-baseline=${CMAKE_CURRENT_SOURCE_DIR}/../Baselines/${test}.png"
        # ParaView's default threshold (10) passed a lattice drawn as a bare outline (2.2)
        --test-threshold=1
        --exit)
  set_tests_properties(GUI.${test} PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Deform>"
    # Any VTK error or warning in the log (what Output Messages would show) fails it too.
    FAIL_REGULAR_EXPRESSION "Success = +false;ImageNotFound;Failed Image Test;ERR\\|;WARN\\|;Warning: In "
    TIMEOUT 120
    RUN_SERIAL ON)
endforeach ()
