<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CageDeformation" class="vtkCageDeformation" label="Cage Deformation"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Deform a dataset with a closed cage around it: move the cage's vertices and space follows (mean value, Green or harmonic coordinates)."
        short_help="Cage deformation with mean value, Green or harmonic coordinates.">
        Cage-based deformation. Each point is written in coordinates of the rest Cage and
        rebuilt from the Deformed Cage (the same cage with moved points, for example the
        Cage through a Transform filter). Mean value coordinates (Ju, Schaefer and Warren
        2005) interpolate the cage and reproduce affine maps; Green coordinates (Lipman,
        Levin and Cohen-Or 2008) also use the cage's face normals and preserve shape
        (a rotated and scaled cage rotates and scales the data exactly); harmonic
        coordinates (Joshi et al. 2007) solve Laplace's equation inside the cage and are
        never negative. The cage must be closed, manifold and consistently oriented;
        polygons are triangulated. The coordinates are computed once and reused while only
        the deformed cage changes, so animating the cage is fast; with normals (or vectors,
        or the Jacobian determinant) their gradients are stored too, so that normals follow
        the deformation without finite differences.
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
      <IntVectorProperty name="Coordinates" command="SetCoordinates" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Mean Value" />
          <Entry value="1" text="Green" />
          <Entry value="2" text="Harmonic" />
        </EnumerationDomain>
        <Documentation>
          Mean Value: smooth, interpolating, defined inside and outside the cage; can go
          negative in non-convex cages. Green: shape-preserving (quasi-conformal) and
          exact for similarities; uses the cage's face orientation; points outside the cage
          are continued across their nearest face. Harmonic: the smoothest non-negative
          coordinates inside the cage, from a tetrahedral mesh of its inside (needs a Deform
          built with TetGen); points outside use mean value coordinates.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HarmonicEdgeLength" command="SetHarmonicEdgeLength"
                            number_of_elements="1" default_values="0.041666666666666664">
        <DoubleRangeDomain name="range" min="0.005" max="0.25" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Coordinates" value="2" />
        </Hints>
        <Documentation>
          Target edge length of the tetrahedral mesh of the cage's inside, as a fraction of
          the cage's bounding-box diagonal (default 1/24). Smaller is more accurate and binds
          more slowly.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HarmonicStorage" command="SetHarmonicStorage"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="Per Tetrahedron" />
          <Entry value="2" text="Per Point" />
        </EnumerationDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Coordinates" value="2" />
        </Hints>
        <Documentation>
          What the bind stores per point inside the cage. Per Tetrahedron: its tetrahedron and
          barycentric coordinates (20 bytes, 36 in double precision); every update moves all
          nodes of the tetrahedral mesh, so it slows down as Harmonic Edge Length shrinks.
          Per Point: its row of harmonic coordinates (4 bytes per cage vertex, 8 in double
          precision, four times that with normals, vectors or the Jacobian determinant); an
          update then costs what mean value coordinates cost, whatever the mesh. Automatic
          (default): per point when there are fewer points than mesh nodes (a quarter as many
          with normals, vectors or the Jacobian determinant) and the rows fit the Memory
          Budget.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeDiagnostics" command="SetComputeDiagnostics"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Add point arrays CageWeightSum (1 where the coordinates sum to one),
          CageMinimumWeight (negative where the coordinates are not convex, for example
          mean value coordinates in a non-convex cage) and InsideCage (1 inside, 0 outside).
          The output is computed even before a Deformed Cage is connected.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DoublePrecisionCoordinates" command="SetDoublePrecisionCoordinates"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Store the coordinates in double instead of float precision. Float keeps the
          error near 1e-7 of the cage's displacement at half the memory.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MemoryBudget" command="SetMemoryBudget" number_of_elements="1"
                            default_values="2048" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Most memory (MiB) for the stored coordinates (4 bytes, or 8 in double precision,
          per point and cage vertex, and for Green per cage face too; four times that when
          normals, vectors or the Jacobian determinant are computed, which store the
          coordinates' gradients too). Beyond it they are recomputed at every update, which
          is much slower.
        </Documentation>
      </DoubleVectorProperty>
      <!-- The unit in a group title (a label would rename the Python property). -->
      <PropertyGroup label="Memory Budget (MiB)" panel_visibility="advanced">
        <Property name="MemoryBudget" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="DeformedCage" rest="Cage" style="cage" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
