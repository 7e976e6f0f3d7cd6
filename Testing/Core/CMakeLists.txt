add_executable(TestDeformCore
  TestGlobalDeformation.cxx
  TestRadialBasisFunctions.cxx)
target_link_libraries(TestDeformCore PRIVATE Deform::Core GTest::gtest_main)
gtest_discover_tests(TestDeformCore TEST_PREFIX "Core." DISCOVERY_MODE PRE_TEST)
