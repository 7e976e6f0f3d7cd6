<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CageBuilder" class="vtkCageBuilder" label="Cage Builder">
      <Documentation
        long_help="Build a coarse, closed cage around any data (a mesh, a polygon soup, a point cloud) for Cage Deformation: alpha wrapping with an offset, then a simplification that keeps every input point inside."
        short_help="Automatic enclosing cage for Cage Deformation.">
        Builds a cage for Cage Deformation: a closed, 2-manifold, outward-oriented triangle
        surface without self-intersections that strictly encloses every input point, with
        about Target Number Of Vertices vertices. The input is wrapped at Offset with CGAL's
        3D alpha wrapping (Portaneri et al., "Alpha wrapping with an offset", SIGGRAPH
        2022), then simplified by edge collapses (Lindstrom and Turk 1998) that are
        accepted only if no input point leaves the cage or comes closer than Clearance
        Fraction times Offset. The result is checked at the end; its field data gives
        CageNumberOfVertices, CageNumberOfFaces, CageMinimumClearance and CageIsValid. Give
        the output to Cage Deformation as the Cage, and a moved copy of it (a Transform, a
        Calculator) as the Deformed Cage. A target too small to reach gives the coarsest
        valid cage and a warning. Needs a Deform built with CGAL (DEFORM_USE_CGAL).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          The data to enclose: its 2D cells' triangles (polygons are triangulated) and all
          its points; a point cloud or vertex or line cells: its points. Soups,
          non-manifold and duplicated faces are fine. The blocks of a multiblock or
          partitioned input, and the pieces of all ranks, are enclosed by one cage.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Alpha" command="SetAlpha" number_of_elements="1"
                            default_values="0.01">
        <DoubleRangeDomain name="range" min="0.002" max="0.2" />
        <Documentation>
          Size of the wrapping ball as a fraction of the input's bounding-box diagonal.
          Larger bridges wider gaps and concavities and is quicker; smaller follows the
          shape more closely. A wrap whose faces come too close to the input is redone with
          half of it.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Offset" command="SetOffset" number_of_elements="1"
                            default_values="0.02">
        <DoubleRangeDomain name="range" min="0.001" max="0.2" />
        <Documentation>
          Distance of the wrap from the input, as a fraction of the bounding-box diagonal.
          A larger offset lets the cage get coarser.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ClearanceFraction" command="SetClearanceFraction"
                            number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0.01" max="0.99" />
        <Documentation>
          The smallest distance every input point keeps from the cage, as a fraction of
          Offset. Lower lets the simplification go further.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TargetMode" command="SetTargetMode" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Number Of Vertices" />
          <Entry value="1" text="Reduction Ratio" />
        </EnumerationDomain>
        <Documentation>
          Number Of Vertices: simplify to Target Number Of Vertices. Reduction Ratio: keep
          that fraction of the wrap's vertices.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TargetNumberOfVertices" command="SetTargetNumberOfVertices"
                         number_of_elements="1" default_values="500">
        <IntRangeDomain name="range" min="4" max="5000" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="TargetMode" value="0" />
        </Hints>
        <Documentation>
          The number of cage vertices to aim at. When it cannot be reached within the
          clearance, the coarsest valid cage found is returned with a warning.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ReductionRatio" command="SetReductionRatio"
                            number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0.001" max="1" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="TargetMode" value="1" />
        </Hints>
        <Documentation>The fraction of the wrap's vertices to keep.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SmoothingIterations" command="SetSmoothingIterations"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="50" />
        <Documentation>
          Passes of constrained Laplacian smoothing over the coarse cage, for more even
          handles; moves that would bring an input point closer than the clearance are
          skipped.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- Builders keep their input visible: the lattice or cage is drawn around it -->
        <Visibility replace_input="0" />
        <DeformControls>
          <Output style="cage" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
