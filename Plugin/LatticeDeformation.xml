<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="LatticeDeformation" class="vtkLatticeDeformation" label="Lattice Deformation"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Free-form deformation: move the control points of a lattice around the data and space follows (Bernstein, B-spline or trilinear)."
        short_help="Free-form deformation with a lattice (Sederberg and Parry 1986).">
        Free-form deformation (T. W. Sederberg and S. R. Parry, "Free-form deformation of
        solid geometric models", SIGGRAPH 1986). The Lattice is a regular grid of control
        points around the data (for example from Lattice Builder); the Deformed Lattice is
        the same grid with moved points (for example through Lattice Direct Manipulation, a
        Calculator or a Transform). Each point moves by the control points' displacements
        weighted by the basis: Bernstein polynomials (every control point moves every
        point), uniform B-splines (local: each point follows Degree + 1 control points per
        axis) or trilinear interpolation. The undeformed lattice is the exact identity;
        normals and vectors are transformed with the exact Jacobian.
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
      <InputProperty name="Lattice" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkStructuredGrid" />
        </DataTypeDomain>
        <Documentation>
          The lattice in its rest pose: a structured grid of control points on a regular
          parallelepiped (Lattice Builder makes one around the data).
        </Documentation>
      </InputProperty>
      <InputProperty name="DeformedLattice" command="SetInputConnection" port_index="2"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkStructuredGrid" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          The same lattice with moved control points. Without it, the output is the input.
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="Basis" command="SetAllBases" number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Bernstein" />
          <Entry value="1" text="B-Spline" />
          <Entry value="2" text="Trilinear" />
        </EnumerationDomain>
        <Documentation>
          Bernstein: Sederberg and Parry's polynomials of the lattice's degree, smooth and
          global. B-Spline: uniform B-splines of the chosen Degree, smooth and local (cubic:
          C2). Trilinear: linear interpolation in each lattice cell. (From Python or C++ the
          basis can be chosen per axis with SetBasis(s, t, u).)
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Degree" command="SetAllDegrees" number_of_elements="1"
                         default_values="3">
        <IntRangeDomain name="range" min="1" max="5" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Basis" value="1" />
        </Hints>
        <Documentation>
          Degree of the B-splines (1 to 5; 3 is cubic). Each point follows Degree + 1
          control points per axis.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BSplineBorder" command="SetBSplineBorder" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Extrapolated" />
          <Entry value="1" text="Zero" />
        </EnumerationDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="Basis" value="1" />
        </Hints>
        <Documentation>
          B-splines of Degree 2 and more reach control points beyond the lattice near its
          faces. Extrapolated continues the lattice linearly there, so moving the whole
          lattice moves the data with it everywhere and (up to cubics) corners follow their
          control points. Zero gives them no motion (as VTK's vtkBSplineTransform with BorderMode
          Zero): the deformation fades near the faces. Lattice Deformation and Lattice
          Direct Manipulation must use the same setting.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutsidePolicy" command="SetOutsidePolicy" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Unchanged" />
          <Entry value="1" text="Continued" />
        </EnumerationDomain>
        <Documentation>
          Points outside the lattice: Unchanged leaves them where they are (as Sederberg and
          Parry; the result jumps at the lattice's boundary where its boundary control
          points moved); Continued moves them with the nearest boundary point of the
          lattice, so the result is continuous.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="DeformedLattice" rest="Lattice" style="lattice" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
