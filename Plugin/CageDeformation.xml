<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CageDeformation" class="vtkCageDeformation" label="Cage Deformation"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Deform a dataset with a closed cage around it: move the cage's vertices and space follows (mean value coordinates)."
        short_help="Cage deformation with mean value coordinates.">
        Cage-based deformation with mean value coordinates (T. Ju, S. Schaefer and J.
        Warren, "Mean value coordinates for closed triangular meshes", SIGGRAPH 2005). Each
        point is written in the coordinates of the rest Cage and rebuilt from the
        Deformed Cage (the same cage with moved points, for example the Cage through a
        Transform filter). The cage must be closed and manifold; polygons are
        triangulated. The coordinates are computed once and reused while only the
        deformed cage changes.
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
        <InputArrayDomain name="input_array" number_of_components="3" optional="1" />
        <Documentation>The dataset to deform.</Documentation>
      </InputProperty>
      <InputProperty name="Cage" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The cage in its rest pose: a closed polygonal surface around the data.</Documentation>
      </InputProperty>
      <InputProperty name="DeformedCage" command="SetInputConnection" port_index="2"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          The same cage with moved points. Without it, the output is the input.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="MemoryBudget" command="SetMemoryBudget" number_of_elements="1"
                            default_values="2048" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Most memory (MiB) for the cached coordinates (8 bytes per point and cage vertex).
          Beyond it they are recomputed at every update, which is slower.
        </Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
