# Filter tests: VTK objects in, VTK objects out, checked against analytic maps,
# finite differences and VTK's own classes.
add_executable(TestDeformFilters
  TestCageBuilderFilter.cxx
  TestCageCoordinatesFilter.cxx
  TestCageDeformationFilter.cxx
  TestCellQualityFilter.cxx
  TestCompositeBinding.cxx
  TestDeformationFilter.cxx
  TestDeformationFilterControl.cxx
  TestGlobalDeformationFilter.cxx
  TestHarmonicCageFilter.cxx
  TestLatticeBuilderFilter.cxx
  TestLatticeDeformationFilter.cxx
  TestLatticeDirectManipulationFilter.cxx
  TestMeanValueCage.cxx
  TestRBFDeformationFilter.cxx
  TestRBFMorphingFilter.cxx
  TestSkeletonPoseFilter.cxx
  TestSkinningDeformationFilter.cxx
  TestSkinningWeightsFilter.cxx
  TestWireDeformationFilter.cxx
  vtkTestControlTranslation.cxx)
target_link_libraries(TestDeformFilters PRIVATE
  Deform::Filters Deform::Core GTest::gtest_main
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersSources VTK::FiltersHybrid
  VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersModeling VTK::CommonTransforms VTK::FiltersVerdict)
target_include_directories(TestDeformFilters PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
# The armadillo from Debian's libcgal-demo (see Data/cgal_meshes.py) for the Cage
# Builder's end-to-end test; the test is skipped without it.
set(deform_cgal_data "/usr/share/doc/libcgal-dev/data.tar.gz")
if (EXISTS "${deform_cgal_data}")
  set(deform_armadillo "${CMAKE_CURRENT_BINARY_DIR}/data/meshes/armadillo.off")
  if (NOT EXISTS "${deform_armadillo}")
    file(ARCHIVE_EXTRACT INPUT "${deform_cgal_data}" DESTINATION "${CMAKE_CURRENT_BINARY_DIR}"
      PATTERNS "data/meshes/armadillo.off")
  endif ()
  set_property(SOURCE TestCageBuilderFilter.cxx APPEND PROPERTY
    COMPILE_DEFINITIONS "DEFORM_TEST_ARMADILLO=\"${deform_armadillo}\"")
endif ()
gtest_discover_tests(TestDeformFilters TEST_PREFIX "Filters." DISCOVERY_MODE PRE_TEST)
