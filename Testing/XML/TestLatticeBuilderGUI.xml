<?xml version="1.0" ?>
<!-- ParaView GUI event playback: a sphere, then Filters > Deformation > Lattice Builder and
     Apply. The sphere stays visible and the lattice is drawn as a translucent surface with
     its edges (Plugin/Qt/pqDeformControlsBehavior); compared with
     Testing/Baselines/TestLatticeBuilderGUI.png. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuSources" />
  <pqevent object="pqClientMainWindow/menubar/menuSources/Alphabetical" command="activate" arguments="SphereSource" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Deformation" command="activate" arguments="LatticeBuilder" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
</pqevents>
