# One server-manager XML file per filter; every filter is in the "Deformation" category.
paraview_add_plugin(Deform
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  MODULES Deform::Filters
  SERVER_MANAGER_XML
    CageDeformation.xml
    DeformationFilter.xml
    GlobalDeformation.xml
    RBFDeformation.xml)
