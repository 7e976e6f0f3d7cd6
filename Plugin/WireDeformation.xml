<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="WireDeformation" class="vtkWireDeformation" label="Wire Deformation"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Deform a dataset with curves: move, bend, scale or twist a wire and the space around it follows (Singh and Fiume 1998)."
        short_help="Wire deformation: curves that pull the space around them.">
        Wires (Singh and Fiume, SIGGRAPH 1998). Reference Curves are polylines placed along
        features of the data (a centreline, a ridge, an edge); each line is one wire.
        Deformed Wires are the same curves with moved points, for example a Spline Source
        or Poly Line Source with the same number of points whose handles are dragged in the
        3D view. Each point within the Dropoff Radius of a wire is scaled about its closest
        point on the wire, turned with the wire's tangent and moved with the wire, all
        weighted by a smooth fall-off of its distance; several wires are blended by the
        paper's formula with the Localization exponent. Per-wire values come from cell
        arrays DropoffRadius, Scale and RotationAmount of the curves when present. The
        closest points are found once; moving the wires only re-evaluates.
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
      <InputProperty name="ReferenceCurves" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>
          The wires in their rest position: polylines, one per wire. Optional cell arrays
          DropoffRadius, Scale and RotationAmount give per-wire values.
        </Documentation>
      </InputProperty>
      <InputProperty name="DeformedWires" command="SetInputConnection" port_index="2"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <InputArrayDomain name="twist_arrays" attribute_type="point" number_of_components="1"
                          optional="1" />
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          The same curves with moved points (the same lines). Without it, the output is the
          input.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="DropoffRadius" command="SetDropoffRadius"
                            number_of_elements="1" default_values="1">
        <BoundsDomain name="bounds" mode="scaled_extent" scale_factor="0.1">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Distance from a wire beyond which points are not moved by it (default: a tenth
          of the input's largest extent). Wires with a DropoffRadius cell value use that.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Falloff" command="SetFalloff" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Quartic" />
          <Entry value="1" text="Smooth" />
          <Entry value="2" text="Wendland" />
        </EnumerationDomain>
        <Documentation>
          How the influence fades with the distance d from the wire, x = d / radius:
          Quartic (1 - x^2)^2, the paper's smooth choice; Smooth 1 - 3x^2 + 2x^3;
          Wendland (1 - x)^4 (4x + 1), the flattest near the radius.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Scale" command="SetScale" number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="4" />
        <Documentation>
          Scale about the wire (1: none, 2: points near the wire move twice as far from
          it), for wires without a Scale cell value.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Rotation" command="SetRotation" number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="Tangent" />
          <Entry value="2" text="Frame" />
        </EnumerationDomain>
        <Documentation>
          None: the wire only translates and scales. Tangent (the paper): space turns by
          the rotation of the wire's tangent at the closest point. Frame: the rotation
          between rotation-minimising frames of the two curves, which also follows the
          twist of a bent wire.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RotationAmount" command="SetRotationAmount"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Fraction of the wire's rotation given to the space (0: none, 1: all), for wires
          without a RotationAmount cell value.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Localization" command="SetLocalization"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.1" max="10" />
        <Documentation>
          Exponent m of the blend of several wires that reach a point: each wire's
          displacement is weighted by its length to the power m. Small values tend to the
          average of the moving wires; larger values let the wire that moves a point most
          dominate.
        </Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="TwistArrayName" command="SetTwistArrayName" panel_widget="deform_array_selector"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="twist_arrays" none_string="None">
          <RequiredProperties>
            <Property name="DeformedWires" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          A point array of the Deformed Wires with twist angles in degrees: space turns
          about the wire by the (interpolated) angle, weighted by the fall-off, whatever
          the Rotation (angles beyond 180 degrees are kept). Use it to roll a wire about its
          own axis, which the curves alone cannot show. None: no twist.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ComputeDiagnostics" command="SetComputeDiagnostics"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Add point arrays WireInfluenceCount (how many wires reach each point) and
          WireFalloff (the largest influence, 0 to 1), to see each wire's reach. The output
          is computed even before Deformed Wires are connected.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="DeformedWires" rest="ReferenceCurves" style="curve" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
