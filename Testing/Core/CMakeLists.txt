add_executable(TestDeformCore
  TestCanonicalMesh.cxx
  TestCellMeasures.cxx
  TestGlobalDeformation.cxx
  TestGreenCoordinates.cxx
  TestGreedyRBFInterpolant.cxx
  TestInverseDistanceInterpolant.cxx
  TestLatticeDeformation.cxx
  TestRBFInterpolant.cxx
  TestSkinning.cxx
  TestSkinningWeights.cxx
  TestSparseCholesky.cxx
  TestWireDeformation.cxx)
target_link_libraries(TestDeformCore PRIVATE Deform::Core GTest::gtest_main)
gtest_discover_tests(TestDeformCore TEST_PREFIX "Core." DISCOVERY_MODE PRE_TEST)

if (TARGET Deform::Harmonic)
  add_executable(TestDeformHarmonic TestHarmonicCoordinates.cxx TestTetrahedralDomain.cxx)
  target_link_libraries(TestDeformHarmonic PRIVATE Deform::Harmonic Deform::Core GTest::gtest_main)
  gtest_discover_tests(TestDeformHarmonic TEST_PREFIX "Harmonic." DISCOVERY_MODE PRE_TEST)
endif ()

if (TARGET Deform::Envelope)
  add_executable(TestDeformEnvelope TestCageBuilder.cxx)
  target_link_libraries(TestDeformEnvelope PRIVATE Deform::Envelope Deform::Core GTest::gtest_main)
  gtest_discover_tests(TestDeformEnvelope TEST_PREFIX "Envelope." DISCOVERY_MODE PRE_TEST)
endif ()
