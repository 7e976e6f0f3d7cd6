# One server-manager XML file per filter; every filter is in the "Deformation" category.
# DeformationFilter.xml (the base proxy the filters inherit) comes first: the GUI registers
# the files in this order, and a filter listed before its base aborts the plugin's loading.
#
# The GUI part (Qt/): a behaviour that keeps control objects visible after Apply, and an
# array drop-down for optional inputs. The server side (pvbatch, pvserver, pvpython) loads
# the same library and never creates them; a ParaView built without Qt gets the plugin
# without them (the panel widget falls back to a text field).
set(deform_ui_interfaces)
set(deform_ui_sources)
if (PARAVIEW_USE_QT)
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
  list(APPEND deform_ui_interfaces ${deform_behaviour_interfaces} ${deform_widget_interfaces})
  list(APPEND deform_ui_sources
    Qt/pqDeformArraySelectorWidget.cxx
    Qt/pqDeformArraySelectorWidget.h
    Qt/pqDeformControlsBehavior.cxx
    Qt/pqDeformControlsBehavior.h
    ${deform_behaviour_sources}
    ${deform_widget_sources})
endif ()

paraview_add_plugin(Deform
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  MODULES Deform::Filters
  UI_INTERFACES ${deform_ui_interfaces}
  SOURCES ${deform_ui_sources}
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
if (PARAVIEW_USE_QT)
  target_include_directories(Deform PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Qt")
endif ()
