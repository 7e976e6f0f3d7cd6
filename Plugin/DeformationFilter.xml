<ServerManagerConfiguration>
  <!-- Properties shared by every Deform filter (vtkDeformationFilter). Each filter's proxy
       inherits them with base_proxygroup="deform_base" base_proxyname="DeformationFilter". -->
  <ProxyGroup name="deform_base">
    <Proxy name="DeformationFilter" class="vtkDeformationFilter">
      <IntVectorProperty name="TransformNormals" command="SetTransformNormals"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Transform the active normals (point and cell data) by the inverse transpose of the
          Jacobian of the deformation, and renormalise them, so shading stays right.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TransformVectors" command="SetTransformVectors"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Transform the active vectors (point and cell data) by the Jacobian of the
          deformation, as a velocity or displacement field is carried by the map.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="GeometricVectorArrays" command="AddGeometricVectorArray"
                            clean_command="ClearGeometricVectorArrays" repeat_command="1"
                            number_of_elements_per_command="1" panel_visibility="advanced">
        <ArrayListDomain name="array_list" input_domain_name="input_array" attribute_type="Vectors">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Further 3-component arrays to transform by the Jacobian, like the active vectors.
        </Documentation>
        <Hints>
          <!-- None unless chosen: without this, ParaView picks the first array of the domain
               and every new filter would transform it. -->
          <NoDefault />
        </Hints>
      </StringVectorProperty>
      <StringVectorProperty name="GeometricNormalArrays" command="AddGeometricNormalArray"
                            clean_command="ClearGeometricNormalArrays" repeat_command="1"
                            number_of_elements_per_command="1" panel_visibility="advanced">
        <ArrayListDomain name="array_list" input_domain_name="input_array" attribute_type="Vectors">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Further 3-component arrays to transform like normals (inverse transpose of the
          Jacobian, renormalised).
        </Documentation>
        <Hints>
          <!-- None unless chosen: without this, ParaView picks the first array of the domain
               and every new filter would transform it. -->
          <NoDefault />
        </Hints>
      </StringVectorProperty>
      <IntVectorProperty name="ComputeDisplacement" command="SetComputeDisplacement"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Add a point array "Displacement" holding each point's motion (new minus old
          position).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeJacobianDeterminant" command="SetComputeJacobianDeterminant"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Add a point array "JacobianDeterminant" (local volume change of the map). Points
          where it is zero or negative are inverted: cells around them are turned inside
          out, which breaks simulations on the deformed mesh. Their number is reported as a
          warning.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCellQuality" command="SetComputeCellQuality"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Add the cell arrays "CellVolumeRatio" (deformed over rest volume of 3D cells,
          polyhedra included; area of 2D cells, negative where a cell flipped; length of
          lines) and "CellInverted" (1 where a cell folded or turned inside out), and the
          field data NumberOfInvertedCells and MinimumCellVolumeRatio; inverted cells are
          reported as a warning. For mesh morphing: colour by CellVolumeRatio to see where
          the mesh is squeezed.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RefuseInvertedCells" command="SetRefuseInvertedCells"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Give an error and an empty output when any cell inverts, instead of a warning: for
          pipelines that must not hand a broken mesh to a solver.
        </Documentation>
      </IntVectorProperty>
    </Proxy>
  </ProxyGroup>
</ServerManagerConfiguration>
