# One server-manager XML file per filter; every filter is in the "Deformation" category.
# DeformationFilter.xml (the base proxy the filters inherit) comes first: the GUI registers
# the files in this order, and a filter listed before its base aborts the plugin's loading.
#
# The GUI part (Qt/): a behaviour that keeps control objects visible after Apply, and an
# array drop-down for optional inputs. The server side (pvbatch, pvserver, pvpython) loads
# the same library and never creates them.
paraview_plugin_add_auto_start(
  CLASS_NAME pqDeformControlsBehavior
  INTERFACES deform_behaviour_interfaces
  SOURCES deform_behaviour_sources)
paraview_plugin_add_property_widget(
  KIND WIDGET
  TYPE "deform_array_selector"
  CLASS_NAME pqDeformArraySelectorWidget
  INTERFACES deform_widget_interfaces
  SOURCES deform_widget_sources)

paraview_add_plugin(Deform
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  MODULES Deform::Filters
  UI_INTERFACES
    ${deform_behaviour_interfaces}
    ${deform_widget_interfaces}
  SOURCES
    Qt/pqDeformArraySelectorWidget.cxx
    Qt/pqDeformArraySelectorWidget.h
    Qt/pqDeformControlsBehavior.cxx
    Qt/pqDeformControlsBehavior.h
    ${deform_behaviour_sources}
    ${deform_widget_sources}
  SERVER_MANAGER_XML
    DeformationFilter.xml
    CageBuilder.xml
    CageDeformation.xml
    GlobalDeformation.xml
    LatticeBuilder.xml
    LatticeDeformation.xml
    LatticeDirectManipulation.xml
    RBFDeformation.xml
    SkeletonPose.xml
    SkinningDeformation.xml
    SkinningWeights.xml
    WireDeformation.xml)
target_include_directories(Deform PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Qt")
