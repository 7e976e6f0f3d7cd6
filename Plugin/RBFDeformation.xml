<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="RBFDeformation" class="vtkRBFDeformation" label="RBF Handle Deformation"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Deform space smoothly so that a few centres (handles and pinned points) reach their targets (Botsch and Kobbelt 2005)."
        short_help="Radial basis function handle deformation.">
        Radial basis function handle deformation (M. Botsch and L. Kobbelt, "Real-Time Shape
        Editing using Radial Basis Functions", Eurographics 2005). The displacement of every
        point is a sum of kernels phi(|x - c|) centred on the Centres plus a linear
        polynomial, solved so that each centre reaches its target: the matching point of
        Target Centres, or its rest position moved by Displacement Array, or (neither
        given) its rest position, i.e. pinned. Target Overrides and the Handle move chosen
        centres further; drag the handle in the 3D view. The default kernel r^3 gives a
        smooth (C2), fair deformation; the fit is factored once per set of centres, so
        moving targets is fast. Also known as RBF mesh morphing: move a CFD or FE mesh to
        new boundary positions.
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
        <InputArrayDomain name="constraint_arrays" attribute_type="point" number_of_components="1" optional="1" />
        <InputArrayDomain name="constraint_vectors" attribute_type="point" number_of_components="3" optional="1" />
        <Documentation>The dataset to deform.</Documentation>
      </InputProperty>
      <InputProperty name="Centres" command="SetInputConnection" port_index="1"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <InputArrayDomain name="centre_arrays" attribute_type="point" number_of_components="3" optional="1" />
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          The centres in their rest positions: the points of any point set (handle points
          and pinned points; at least 4, not all on one plane). Not needed with Constraint
          Array.
        </Documentation>
      </InputProperty>
      <InputProperty name="TargetCentres" command="SetInputConnection" port_index="2"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional: the centres at their targets (the same points, moved; for example the
          Centres through a Transform). A pinned centre keeps its rest position.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="ConstraintArray" command="SetConstraintArray"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="constraint_arrays" none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Handle regions on the input itself: a point array whose value is 1 on pinned
          points and 2 on handle points (0: free), for example made with a Calculator or by
          Edit ▸ Find Data and Mark: mesh morphing, where the body's boundary nodes are
          handles and the far field is pinned. The handle points move by the handle motion
          below, or by Constraint Displacement Array. With this, Centres and Target Centres
          are not used. None: centres come from Centres.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ConstraintDisplacementArray" command="SetConstraintDisplacementArray"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="constraint_vectors" none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Hints>
          <NoDefault />
        </Hints>
        <Documentation>
          With Constraint Array: a 3-component point array of the input holding the
          displacements of the handle points, as a solver writes them (fluid-structure
          interaction). Pinned points stay whatever it holds. None: the handle points move
          by Handle Transform, Handle Rotation and Handle Translation.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="HandleTransform" command="SetHandleTransform"
                            number_of_elements="16"
                            default_values="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"
                            panel_visibility="advanced">
        <Documentation>
          With Constraint Array: a 4x4 matrix (row by row) applied to the handle points
          first, for example a rigid motion from a solver or a script.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HandleRotationAngle" command="SetHandleRotationAngle"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-180" max="180" />
        <Documentation>
          With Constraint Array: the handle points turn by this many degrees about Handle
          Rotation Axis through Handle Rotation Centre (a body pitching), after Handle
          Transform and before Handle Translation.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HandleRotationAxis" command="SetHandleRotationAxis"
                            number_of_elements="3" default_values="0 0 1">
        <Documentation>With Constraint Array: the axis of the handle rotation.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HandleRotationCentre" command="SetHandleRotationCentre"
                            number_of_elements="3" default_values="0 0 0">
        <Documentation>With Constraint Array: a point on the axis of the handle rotation (world units).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HandleTranslation" command="SetHandleTranslation"
                            number_of_elements="3" default_values="0 0 0">
        <Documentation>With Constraint Array: the translation of the handle points (value 2), applied last.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="Dense (exact)" />
          <Entry value="2" text="Greedy selection" />
          <Entry value="3" text="Inverse distance weighting" />
        </EnumerationDomain>
        <Documentation>
          How the constraints are fitted. Dense makes every constraint an interpolation
          centre: exact, with memory growing as the square and time as the cube of their
          number.
          Greedy selection (Rendall and Allen 2009) starts from 64 centres and adds those
          fitted worst until every constraint is within Boundary Tolerance: for thousands to
          hundreds of thousands of boundary nodes. Automatic: Dense up to 5000 constraints,
          Greedy above. Inverse distance weighting (Witteveen and Bijl 2009) fits nothing:
          each point moves by a weighted mean of what the constraints propose for it (their
          displacements, or with Blend Rotations their rigid motions), exact at every
          constraint. The kernel, smoothing and centre properties are not used by it. The error reached is in the output's field data
          (RBFBoundaryError).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InverseDistanceExponents" command="SetInverseDistanceExponents"
                            number_of_elements="2" default_values="3 5">
        <DoubleRangeDomain name="range" min="0.5 0.5" max="12 12" />
        <Documentation>
          Inverse distance weighting: the exponents a (far) and b (near, b at least a) of the
          weight (L/r)^a + (E/r)^b of a constraint at distance r, where L is the size of the
          moving constraints and E five times their mean displacement. Witteveen and Bijl's
          3 and 5 (the defaults) keep the cells near a body nearly rigid and let the motion
          fade far from it.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="3" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="BlendRotations" command="SetBlendRotations"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Inverse distance weighting: the constraints propose their rigid motion, not only
          their displacement. Handle points take it from the handle transform and rotation;
          points moved by a displacement array, by the moved centres or by target overrides
          take a rotation estimated from how their 12 nearest constraints move. Pinned points,
          and constraints that do not move, never turn. On, a rigid motion of every
          constraint moves the whole mesh rigidly and large rotations carry the cells near the body round (the wing example at 90
          degrees: 1,055 inverted cells instead of 29,628); but the rotation is extrapolated
          far from the body, which distorts cells near a coarsely meshed far-field boundary
          (there the first inversions come at 30 degrees instead of 60). Off (default): plain
          inverse distance weighting of the displacements.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="3" />
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="InverseDistanceOpeningRatio" command="SetInverseDistanceOpeningRatio"
                            number_of_elements="1" default_values="0.3" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.9" />
        <Documentation>
          Inverse distance weighting: how the sum over the constraints is shortened. A
          cluster of constraints whose radius is below this ratio times its distance counts
          as one (a tree code). 0 sums every constraint exactly (slow: points times
          constraints). At the default 0.3 the error measured against the exact sum was
          3e-4 of the largest displacement; 0.1 gave 4e-6 in 3.4 times the time, 0.5 gave
          2e-3 in three quarters of it.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="3" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoundaryTolerance" command="SetBoundaryTolerance"
                            number_of_elements="1" default_values="0.0001">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Greedy selection: the largest allowed distance between a constraint's target and
          where it lands, as a fraction of the size (bounding-box diagonal) of the
          constraints that move. The distance reached (world units) is in the field data
          array RBFBoundaryError, beside RBFBoundaryTolerance and RBFNumberOfCentres.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumNumberOfCentres" command="SetMaximumNumberOfCentres"
                         number_of_elements="1" default_values="5000" panel_visibility="advanced">
        <IntRangeDomain name="range" min="4" max="10000" />
        <Documentation>
          The most centres a fit uses (4 to 10000): Dense fits a farthest-point sample of this many when
          there are more constraints (the others are then only approximated: see
          RBFBoundaryError); Greedy selection stops adding centres here, with a warning if
          the tolerance is not met. The dense fit of 5000 centres takes 0.2 GB and about a
          second.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Kernel" command="SetKernel" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Triharmonic r^3" />
          <Entry value="1" text="Biharmonic r" />
          <Entry value="2" text="Thin plate r^2 log r" />
          <Entry value="3" text="Gaussian" />
          <Entry value="4" text="Inverse multiquadric" />
          <Entry value="5" text="Wendland (compact)" />
        </EnumerationDomain>
        <Documentation>
          The radial kernel. Triharmonic r^3 (Botsch and Kobbelt's choice) is the smoothest
          and needs no parameter. Gaussian and inverse multiquadric need a Shape Parameter;
          the compactly supported Wendland kernel needs a Support Radius and scales to many
          thousands of centres (sparse system).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ShapeParameter" command="SetShapeParameter"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" />
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Kernel" value="3" />
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Kernel" value="4" />
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
        <Documentation>
          e in exp(-(e r)^2) or 1/sqrt(1 + (e r)^2): one over the kernel's width. Larger
          values give more local deformations.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SupportRadius" command="SetSupportRadius"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Kernel" value="5" />
        </Hints>
        <Documentation>
          The Wendland kernel is zero beyond this distance (world units). Each centre should
          reach several others.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Smoothing" command="SetSmoothing" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          0 interpolates the targets exactly. A positive value is added to the kernel
          matrix's diagonal (regularised least squares): centres are approached, not met,
          and the field gets smoother.
        </Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="DisplacementArray" command="SetDisplacementArray" panel_widget="deform_array_selector"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="centre_arrays" none_string="None">
          <RequiredProperties>
            <Property name="Centres" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Without Target Centres: a 3-component point array of the Centres holding each
          centre's displacement. None: centres without a target are pinned.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TargetOverrides" command="AddTargetOverrideRow"
                            clean_command="ClearTargetOverrides" repeat_command="1"
                            number_of_elements_per_command="4" use_index="0"
                            number_of_elements="0" default_values="">
        <Documentation>
          Rows of (centre index, x, y, z): these centres go to these positions, whatever
          Target Centres or Displacement Array say.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HandleIndex" command="SetHandleIndex" number_of_elements="1"
                         default_values="-1">
        <Documentation>
          The centre that Handle Target moves (drag the handle widget in the 3D view);
          -1 for none.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HandleTarget" command="SetHandleTarget" number_of_elements="3"
                            default_values="0 0 0">
        <BoundsDomain name="bounds" mode="normal" default_mode="mid">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          Where the Handle Index centre goes (world units): drag the handle widget in the 3D
          view, or type the position.
        </Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Target Overrides (centre index, x, y, z)">
        <Property name="TargetOverrides" />
      </PropertyGroup>
      <PropertyGroup label="Handle Target (drag the handle in the view)" panel_widget="InteractiveHandle">
        <Property function="WorldPosition" name="HandleTarget" />
        <Property function="Input" name="Input" />
        <Documentation>
          Where the Handle Index centre goes: drag the handle widget in the 3D view, or type
          the position (world units). Shown only when Handle Index names a centre.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="HandleIndex" value="-1" inverse="1" />
        </Hints>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="TargetCentres" rest="Centres" style="points" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
