<?xml version="1.0" ?>
<!-- ParaView GUI event playback: a sphere, then Filters > Deformation > RBF Handle
     Deformation and Apply, with its optional Centres port empty (as the menu creates it):
     no message in the log (ParaView 5.11's array selector logged "Index out of range: 0"
     three times; an unconfigured filter gave an error) and the sphere unchanged. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuSources" />
  <pqevent object="pqClientMainWindow/menubar/menuSources/Alphabetical" command="activate" arguments="SphereSource" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Deformation" command="activate" arguments="RBFDeformation" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
</pqevents>
