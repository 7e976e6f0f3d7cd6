<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="LatticeBuilder" class="vtkLatticeBuilder" label="Lattice Builder">
      <Documentation
        long_help="Build a free-form deformation lattice around the data: a regular grid of control points on its bounding box, its principal axes, or a box placed by hand."
        short_help="Rest lattice of control points for Lattice Deformation.">
        Builds the rest lattice of a free-form deformation (T. W. Sederberg and S. R. Parry,
        "Free-form deformation of solid geometric models", SIGGRAPH 1986): a structured
        grid of Resolution control points on a parallelepiped around the input, with its
        frame in the field arrays LatticeOrigin and LatticeAxes. Give it to Lattice
        Deformation as the Lattice, move its points (Lattice Direct Manipulation, a
        Transform, a Calculator) and give the moved copy as the Deformed Lattice. The frame
        is the input's bounding box (Axis Aligned), its principal axes (Oriented: tighter
        for tilted, elongated shapes), both enlarged by Padding, or, with Use Box, the box
        placed with the interactive box widget. A flat input gets a lattice of some
        thickness (5% of its diagonal on each side of the flat axis).
      </Documentation>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="3"
                         default_values="4 4 4">
        <IntRangeDomain name="range" min="2 2 2" />
        <Documentation>
          Number of control points along each axis of the lattice (at least 2). More
          points give more local control; a Bernstein lattice takes at most 64.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Frame" command="SetFrame" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Axis Aligned" />
          <Entry value="1" text="Oriented" />
        </EnumerationDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="UseBox" value="0" />
        </Hints>
        <Documentation>
          Axis Aligned: the lattice spans the bounding box of the points. Oriented: its
          axes are the principal axes of the points (eigenvectors of their covariance, the
          first along the largest spread; right-handed), spanning their projections.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Padding" command="SetPadding" number_of_elements="1"
                            default_values="0.05">
        <DoubleRangeDomain name="range" min="0" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="UseBox" value="0" />
        </Hints>
        <Documentation>
          Margin added on each side of the lattice, as a fraction of the data's extent
          along that axis, so the data lies strictly inside.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseBox" command="SetUseBox" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Place the lattice by hand: the box of Box Position, Box Rotation and Box Scale
          (edited in the 3D view with the box widget) instead of Frame and Padding.
        </Documentation>
      </IntVectorProperty>
      <!-- Input comes after Use Box: ParaView places a property group where its first
           property is, and the box group holds Input (for the bounds). -->
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <Documentation>
          The data to build the lattice around (its points; composite datasets: the points
          of all blocks).
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="BoxPosition" command="SetBoxPosition" number_of_elements="3"
                            default_values="0 0 0" label="Box Position">
        <DoubleRangeDomain name="range" />
        <Documentation>
          Translation of the box. With the defaults of Box Position, Box Rotation and Box
          Scale the box is the input's bounding box.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoxRotation" command="SetBoxRotation" number_of_elements="3"
                            default_values="0 0 0" label="Box Rotation">
        <DoubleRangeDomain name="range" />
        <Documentation>
          Rotation of the box, in degrees about the X, Y and Z axes (applied in the order
          Z, X, Y, as in Transform), about the origin of the coordinates.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoxScale" command="SetBoxScale" number_of_elements="3"
                            default_values="1 1 1" label="Box Scale">
        <DoubleRangeDomain name="range" />
        <Documentation>
          Scale factors of the box along X, Y and Z (not zero), applied to the input's
          bounding box before the rotation and translation.
        </Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Lattice Box" panel_widget="InteractiveBox">
        <Property function="Position" name="BoxPosition" />
        <Property function="Rotation" name="BoxRotation" />
        <Property function="Scale" name="BoxScale" />
        <Property function="Input" name="Input" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="UseBox" value="1" />
        </Hints>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- Builders keep their input visible: the lattice or cage is drawn around it -->
        <Visibility replace_input="0" />
        <DeformControls>
          <Output style="lattice" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
