<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="SkinningDeformation" class="vtkSkinningDeformation"
                 label="Skinning Deformation"
                 base_proxygroup="deform_base" base_proxyname="DeformationFilter">
      <Documentation
        long_help="Skin a dataset to point, bone, cage and region handles with per-point weights: linear blend, dual-quaternion or blended skinning."
        short_help="Linear blend and dual-quaternion skinning.">
        Skinning. Every point follows a weighted blend of its handles' transforms: x' = sum
        w_j T_j x (Linear blend skinning), or the dual-quaternion blend of their rigid parts
        (Kavan, Collins, Zara and O'Sullivan 2007), which keeps the volume under twists
        where linear blending collapses (the candy wrapper), or a per-point mix of the two.
        Handles (a polydata): vertex cells are point handles (translated by their point, or
        moved by a 16-component Point Matrix array), lines are bones (the rigid motion from
        the rest bone to the posed bone, with an optional roll or a 4x4 per bone, for
        example from Skeleton Pose), polygons are a cage (each vertex follows the fit of
        its one-ring), and vertex cells whose point array RegionId is at least 0 sample a
        region (fitted rest to posed). The weights are a point array of the input with one
        component per handle, in the handle order (point handles, bones, cage vertices,
        regions), as Skinning Weights computes them; they are read once (only the non-zero
        ones are kept) and reused while only the Posed Handles move. Normals follow the
        blended rotation.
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
        <InputArrayDomain name="weight_arrays" attribute_type="point" optional="1" />
        <InputArrayDomain name="blend_arrays" attribute_type="point" number_of_components="1" optional="1" />
        <Documentation>The dataset to deform, with a point array of weights.</Documentation>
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
          The handles at rest: a polydata of vertex cells (point handles, or region samples
          with RegionId at least 0), lines (bones; a polyline is a chain of bones) and
          polygons (a cage), the same one the weights were computed for.
        </Documentation>
      </InputProperty>
      <InputProperty name="PosedHandles" command="SetInputConnection" port_index="2"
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
          The same handles posed: the same cells with moved points (for example the Handles
          through a Transform, or a skeleton through Skeleton Pose). Without it, the output
          is the input.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="WeightsArrayName" command="SetWeightsArrayName"
                            number_of_elements="1" default_values="SkinningWeights">
        <ArrayListDomain name="array_list" input_domain_name="weight_arrays">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The input's point array of weights: one component per handle, in the handle order
          (point handles, bones, cage vertices, regions). If its components are named
          (Skinning Weights names them), the names must be the handles' names.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Linear" />
          <Entry value="1" text="Dual Quaternion" />
          <Entry value="2" text="Blended" />
        </EnumerationDomain>
        <Documentation>
          Linear: linear blend skinning, the weighted sum of the handle transforms (exact for
          affine handle motions; collapses under twists). Dual Quaternion: the handles'
          rigid parts blended as unit dual quaternions (with the antipodality fix), keeping
          the volume under twists and bends; a handle's scale or shear is blended linearly
          and applied first. Blended: per point, Blend Array (or Blend Factor) mixes the two,
          0 = Linear, 1 = Dual Quaternion.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="BlendArrayName" command="SetBlendArrayName"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="blend_arrays" none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="2" />
        </Hints>
        <Documentation>
          Blended: a 1-component point array of the input, 0 = linear .. 1 = dual
          quaternion per point (clamped). None: Blend Factor everywhere.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="BlendFactor" command="SetBlendFactor" number_of_elements="1"
                            default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Method" value="2" />
        </Hints>
        <Documentation>Blended without a Blend Array: the mix for every point (0 = linear, 1 = dual quaternion).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CageTransform" command="SetCageTransform" number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Translation" />
          <Entry value="1" text="Rigid" />
          <Entry value="2" text="Affine" />
        </EnumerationDomain>
        <Documentation>
          How a cage vertex's transform is found: Translation of the vertex; Rigid, the best
          rotation (Kabsch) of its one-ring edges and normal; Affine, the least-squares
          linear map of its one-ring edges (an affine motion of the whole cage is then
          reproduced exactly). The vertex itself always lands on its posed position.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RegionTransform" command="SetRegionTransform" number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Translation" />
          <Entry value="1" text="Rigid" />
          <Entry value="2" text="Affine" />
        </EnumerationDomain>
        <Documentation>
          How a region's transform is fitted to its RegionId samples, rest to posed:
          Translation of their centroid, Rigid (Kabsch, reflections excluded) or Affine
          (least squares; needs at least 4 samples not on one plane).
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="BoneRollArrayName" command="SetBoneRollArrayName"
                            number_of_elements="1" default_values="BoneRoll" panel_visibility="advanced">
        <Documentation>
          A 1-component cell array of the Posed Handles: the roll (radians) of each line
          cell's bones about their axis, which the bone's end points cannot give. Used when
          present.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BoneMatrixArrayName" command="SetBoneMatrixArrayName"
                            number_of_elements="1" default_values="BoneMatrix" panel_visibility="advanced">
        <Documentation>
          A 16-component cell array of the Posed Handles: each line cell's bone transform, a
          row-major 4x4 world matrix (x' = M x), overriding the end points and the roll.
          Skeleton Pose makes it. Used when present.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="PointMatrixArrayName" command="SetPointMatrixArrayName"
                            number_of_elements="1" default_values="PointMatrix" panel_visibility="advanced">
        <Documentation>
          A 16-component point array of the Posed Handles: point handles' transforms
          (row-major 4x4 world matrices) instead of the translation of their point. Used
          when present.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="WeightThreshold" command="SetWeightThreshold"
                            number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Weights at most this large are dropped when the weights are read (not
          renormalised), so that points with many tiny weights cost less. 0 keeps every
          non-zero weight.
        </Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <!-- ParaView would hide every input: the GUI behaviour (Plugin/Qt) hides the mesh only -->
        <Visibility replace_input="0" />
        <DeformControls>
          <HideInput property="Input" />
          <Control property="PosedHandles" rest="Handles" style="curve" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
