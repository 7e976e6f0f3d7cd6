<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="LatticeDirectManipulation" class="vtkLatticeDirectManipulation"
                 label="Lattice Direct Manipulation">
      <Documentation
        long_help="Move a free-form deformation lattice so that chosen points of the shape reach their targets, with the least change of the control points (Hsu, Hughes and Kaufman 1992)."
        short_help="Deformed lattice from point constraints.">
        Direct manipulation of free-form deformations (W. M. Hsu, J. F. Hughes and H.
        Kaufman, "Direct manipulation of free-form deformations", SIGGRAPH 1992). Instead of
        moving control points, pick points of the shape (Constraints, in their rest
        positions) and give where they must go (Targets: the same number of points, in the
        same order, for example the Constraints through a Transform). The output is the
        deformed lattice: the smallest change of the control points (pseudo-inverse) that
        brings every constraint onto its target, or, when the constraints conflict, the
        least-squares compromise. Give it to Lattice Deformation as the Deformed Lattice,
        with the same Lattice and the same Basis, Degree, B-Spline Border and Outside Policy
        (Lattice Deformation warns when they differ: the output records them). The field
        arrays ConstraintRMSResidual and ConstraintMaxResidual tell how far the constraints
        remain from their targets (zero when all are met) and ConstraintRank how many
        independent constraints there are.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0"
                     label="Lattice">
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
      <InputProperty name="Constraints" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          The constrained points at their rest positions: the points of any point set (for
          example a selection of the shape's points), inside the lattice.
        </Documentation>
      </InputProperty>
      <InputProperty name="Targets" command="SetInputConnection" port_index="2">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          Where the constrained points must go: a point set with as many points as the
          Constraints, in the same order.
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
          The lattice's basis; must be the one of the Lattice Deformation that applies the
          result. Bernstein: Sederberg and Parry's global polynomials. B-Spline: uniform
          B-splines of the chosen Degree, local. Trilinear: linear interpolation in each
          lattice cell. (From Python or C++ the basis can be chosen per axis with
          SetBasis(s, t, u).)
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
          Degree of the B-splines (1 to 5; 3 is cubic); must match the Lattice Deformation's.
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
          Points outside the lattice: Unchanged (they do not move, so constraints must be
          inside the lattice) or Continued (they follow the nearest boundary point, so
          constraints outside are allowed). Must match the Lattice Deformation's.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="Targets" rest="Constraints" style="points" />
          <Output style="lattice" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
