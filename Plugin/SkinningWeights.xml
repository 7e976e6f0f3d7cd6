<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="SkinningWeights" class="vtkSkinningWeights" label="Skinning Weights">
      <Documentation
        long_help="Compute skinning weights (bounded biharmonic, biharmonic or harmonic) of point, bone, cage and region handles as the point array SkinningWeights, one component per handle."
        short_help="Bounded biharmonic skinning weights of handles.">
        Skinning weights for linear blend and dual-quaternion skinning (Jacobson, Baran,
        Popovic and Sorkine, "Bounded Biharmonic Weights for Real-Time Deformation", 2011).
        Every handle gets a smooth weight function that is 1 on the handle and 0 on the
        others, linear along cage faces and, for bounded biharmonic weights, between 0 and
        1; the weights sum to one. They are solved on a tetrahedral mesh: the input's own
        3D cells, the inside of a closed input surface (meshed with TetGen), or, for open
        surfaces, polygon soups and point clouds, an enclosing domain (convex hull or
        bounding box). The result is the input with the point array SkinningWeights (one
        component per handle, named after the handle: colour by it and pick a component),
        and diagnostics in field data (tetrahedra, iterations, violated bounds, residuals,
        truncation error).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <InputArrayDomain name="region_arrays" attribute_type="any-except-field" number_of_components="1" optional="1" />
        <Documentation>
          The shape to compute the weights on: a closed surface, a volume mesh, an open
          surface or a point cloud. The blocks of a multiblock or partitioned input, and
          the pieces of all ranks, are one domain: the weights are solved once, on all of
          them together, and are continuous across the blocks.
        </Documentation>
      </InputProperty>
      <InputProperty name="Handles" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>
          The handles as polydata: vertex cells are point handles, lines are bones (a
          polyline is a chain of bones whose points are joints), polygons are a cage whose
          vertices are handles. Handles must lie inside the domain. The handle order (and
          the component order of SkinningWeights) is: point handles, bones, cage vertices
          (ascending point id), regions (ascending id).
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Bounded Biharmonic" />
          <Entry value="1" text="Biharmonic" />
          <Entry value="2" text="Harmonic" />
        </EnumerationDomain>
        <Documentation>
          Bounded Biharmonic: minimise the Laplacian energy with the weights kept in [0, 1]
          (local, smooth, shape-aware; a quadratic programme per handle). Biharmonic: the
          same energy without bounds (Botsch and Kobbelt 2004; faster, weights may be
          negative or above 1 away from the handles). Harmonic: minimise the Dirichlet
          energy (fastest; less smooth at point handles and bones).
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="RegionArrayName" command="SetRegionArrayName"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="region_arrays" none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          An integer array of the input that defines region handles: every id r >= 0 is
          one handle whose weight is 1 on the points with that id (or on the points of the
          cells with that id: set Region Association to match the array); negative ids
          belong to no region. None: no region handles.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="RegionAssociation" command="SetRegionAssociation"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Point Data" />
          <Entry value="1" text="Cell Data" />
        </EnumerationDomain>
        <Documentation>Whether the region array is point data or cell data.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="EdgeLength" command="SetEdgeLength" number_of_elements="1"
                            default_values="0.05">
        <DoubleRangeDomain name="range" min="0.005" max="0.25" />
        <Documentation>
          Target edge length of the tetrahedral mesh TetGen builds, as a fraction of the
          input's bounding-box diagonal (its volume bound is that of the regular
          tetrahedron with this edge; bones and cage faces are sampled at half of it).
          Smaller is more accurate and much slower. Not used for inputs with 3D cells.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RadiusEdgeRatio" command="SetRadiusEdgeRatio"
                            number_of_elements="1" default_values="1.5"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1.1" max="10" />
        <Documentation>
          TetGen's quality bound (its -q switch: the largest ratio of a tetrahedron's
          circumradius to its shortest edge). Larger values let the mesh grow coarse faster
          away from a finely triangulated surface: fewer tetrahedra and a faster solve, at
          lower element quality.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Domain" command="SetDomain" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Convex Hull" />
          <Entry value="1" text="Bounding Box" />
          <Entry value="2" text="Envelope" />
        </EnumerationDomain>
        <Documentation>
          The domain of inputs that are neither closed surfaces nor volumes (open surfaces,
          polygon soups, point clouds). Convex Hull: the hull of the input's points. Bounding
          Box: the bounding box padded by 5% of its diagonal. The weights are then those of
          the filled hull or box, so a handle also influences parts that are close to it
          across a gap or concavity. Envelope (Deform built with CGAL): the closed envelope
          Cage Builder wraps around the data, 2% of the diagonal away from it; it follows the
          shape, so the weights spread along the surface and not across its gaps, and the
          handles must lie on or near the surface.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumInfluences" command="SetMaximumInfluences"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="32" />
        <Documentation>
          Keep only this many of the largest weights per point and renormalise them (0: keep
          all). The largest change this makes is reported in SkinningWeightsTruncationError.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
                            default_values="1e-06" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1e-12" max="0.01" />
        <Documentation>
          Tolerance of the bounded biharmonic QP: on the bounds [0, 1] and, relative to the
          energy's largest diagonal entry, on the Lagrange multipliers.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumIterations" command="SetMaximumIterations"
                         number_of_elements="1" default_values="100" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000" />
        <Documentation>
          Active-set iterations per handle at most. A handle that needs more gives a warning
          with its residual; its weights are then clamped to [0, 1] and normalised.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="" rest="Handles" style="curve" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
