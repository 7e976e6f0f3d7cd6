# The fuzz layer: every filter against generated hostile inputs, each case in a process of
# its own with a time limit (and, outside sanitizer builds, a memory cap). One ctest test
# per filter, so that ctest -j runs them side by side.
add_executable(TestDeformFuzz DeformFuzz.cxx TestDeformFuzz.cxx)
target_link_libraries(TestDeformFuzz PRIVATE
  Deform::Filters GTest::gtest_main
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonTransforms
  VTK::FiltersGeneral VTK::FiltersSources)
gtest_discover_tests(TestDeformFuzz TEST_PREFIX "" DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 1500)
