<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="GlobalDeformation" class="vtkGlobalDeformation" label="Twist Bend Taper"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Twist, bend or taper a dataset about an axis (Barr 1984)."
        short_help="Barr's global deformations: twist, bend, taper.">
        Barr's global deformations (A. H. Barr, "Global and local deformations of solid
        primitives", SIGGRAPH 1984). Twist rotates about the axis by Rate degrees per unit
        length; Taper scales the distance from the axis by 1 + Rate per unit length; Bend
        turns the axis into a circular arc of curvature Rate degrees per unit length,
        tangent to the axis at Origin and curving toward Bend Direction. With Limit Range,
        the deformation acts only between Range[0] and Range[1] along the axis (measured
        from Origin) and continues rigidly beyond. Normals and vectors are transformed with
        the exact Jacobian. Works on any point set, image data and rectilinear grids
        (these become structured grids).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any-except-field" number_of_components="3" optional="1" />
        <Documentation>The dataset to deform.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Mode" command="SetMode" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Twist" />
          <Entry value="1" text="Bend" />
          <Entry value="2" text="Taper" />
        </EnumerationDomain>
        <Documentation>
          Twist: rotate about the axis. Bend: curve the axis into a circular arc toward
          Bend Direction. Taper: scale the distance from the axis linearly along it. The
          default, Bend at 90 degrees per unit length about y, visibly bends ParaView's default
          sources (a twist of a sphere about an axis through its centre changes nothing).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Rate" command="SetRate" number_of_elements="1"
                            default_values="90" animateable="1">
        <DoubleRangeDomain name="range" />
        <Documentation>
          Twist and Bend: degrees per unit length along the axis. Taper: relative change of
          scale per unit length (0.5 doubles the cross-section's size two units from
          Origin).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" command="SetOrigin" number_of_elements="3"
                            default_values="0 0 0">
        <BoundsDomain name="bounds" mode="normal" default_mode="mid">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          A point on the deformation axis; the deformation is zero there. Defaults to the
          centre of the input's bounds.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Axis" command="SetAxis" number_of_elements="3"
                            default_values="0 1 0">
        <Documentation>
          The direction of the deformation axis (normalised internally). The default, y,
          is up in ParaView's default view, so the default bend is seen side on.
        </Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Axis" panel_widget="InteractivePlane">
        <Property function="Origin" name="Origin" />
        <Property function="Normal" name="Axis" />
        <Property function="Input" name="Input" />
      </PropertyGroup>
      <DoubleVectorProperty name="BendDirection" command="SetBendDirection"
                            number_of_elements="3" default_values="1 0 0">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Mode" value="1" />
        </Hints>
        <Documentation>
          Bend: the direction the shape curves toward. Its component along the axis is
          ignored; it must not be parallel to the axis.
        </Documentation>
      </DoubleVectorProperty>
      <!-- A titled group (not a label: a label renames the Python property). -->
      <PropertyGroup label="Bend: the axis curves toward Bend Direction (world x y z)">
        <Property name="BendDirection" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Mode" value="1" />
        </Hints>
      </PropertyGroup>
      <IntVectorProperty name="LimitRange" command="SetLimitRange" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Deform only between Range[0] and Range[1] along the axis; beyond, the shape
          continues rigidly (Barr's bend region).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Range" command="SetRange" number_of_elements="2"
                            default_values="-1 1">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="LimitRange" value="1" />
        </Hints>
        <Documentation>
          Lower and upper limits along the axis, measured from Origin, of the deformed
          region.
        </Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
