set(classes
  vtkCageBuilder
  vtkCageDeformation
  vtkDeformationFilter
  vtkGlobalDeformation
  vtkLatticeBuilder
  vtkLatticeDeformation
  vtkLatticeDirectManipulation
  vtkRBFDeformation
  vtkSkeletonPose
  vtkSkinningDeformation
  vtkSkinningWeights
  vtkWireDeformation)

vtk_module_add_module(Deform::Filters
  CLASSES ${classes}
  # Internal helpers: the cell-quality guard, content fingerprints (bind caching) and
  # distributed-memory steps.
  PRIVATE_CLASSES DeformCellQuality DeformFingerprint DeformParallel
  # vtkDeformationFilter's parts: its binding cache, distributed steps and geometric arrays.
  SOURCES vtkDeformationFilterBindingCache.cxx vtkDeformationFilterDistributed.cxx
    vtkDeformationFilterGeometricArrays.cxx
  PRIVATE_HEADERS vtkDeformationFilterInternals.h DeformArrayNames.h DeformThreads.h DeformEigenAdapters.h DeformCellUtilities.h DeformLatticeSettings.h DeformSkinningHandles.h)
vtk_module_link(Deform::Filters PRIVATE Deform::Core)
if (TARGET Deform::Harmonic)
  vtk_module_link(Deform::Filters PRIVATE Deform::Harmonic)
  vtk_module_definitions(Deform::Filters PRIVATE DEFORM_HAS_TETGEN)
endif ()
if (TARGET Deform::Envelope)
  vtk_module_link(Deform::Filters PRIVATE Deform::Envelope)
  vtk_module_definitions(Deform::Filters PRIVATE DEFORM_HAS_CGAL)
endif ()
