set(classes
  vtkCageDeformation
  vtkDeformationFilter
  vtkGlobalDeformation
  vtkRBFDeformation)

vtk_module_add_module(Deform::Filters
  CLASSES ${classes})
vtk_module_link(Deform::Filters PRIVATE Deform::Core)
