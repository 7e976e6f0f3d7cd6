<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="SkeletonPose" class="vtkSkeletonPose" label="Skeleton Pose">
      <Documentation
        long_help="Pose a rest skeleton (lines = bones, points = joints) by forward kinematics from per-bone rotations."
        short_help="Forward kinematics of a skeleton.">
        Forward kinematics. The skeleton's line cells are bones (two points each) and its
        points joints, a tree from Root Joint. Each bone turns about its joint nearer the
        root, in the rest pose's axes, and carries the bones beyond it. Rotations come from
        a Rotation Array of the skeleton's cells, a Rotations table (columns by position:
        bone, axis x, y, z, angle; or bone and three Euler angles) and the Bone Rotations
        list, later ones overriding earlier ones; angles in degrees. The output is the posed
        skeleton, with the cell array BoneMatrix (each bone's 4x4 world transform), which
        Skinning Deformation uses, so a twist about a bone's own axis is carried too.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <InputArrayDomain name="rotation_arrays" attribute_type="cell" optional="1" />
        <Documentation>The skeleton at rest: a polydata of 2-point lines.</Documentation>
      </InputProperty>
      <InputProperty name="Rotations" command="SetInputConnection" port_index="1"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkTable" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional: a table with one row per posed bone, read by column position: bone
          index, then axis x, y, z and angle (Axis Angle) or the angles about x, y and z
          (Euler XYZ), in degrees (for example a CSV file).
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="RootJoint" command="SetRootJoint" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>The joint (point id) at the root of the skeleton; it stays in place.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RotationMode" command="SetRotationMode" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Axis Angle" />
          <Entry value="1" text="Euler XYZ" />
        </EnumerationDomain>
        <Documentation>
          Axis Angle: an axis (x, y, z) and an angle. Euler XYZ: angles about x, then y,
          then z (fixed rest axes). Degrees.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="RotationArray" command="SetRotationArrayName"
                            number_of_elements="1" default_values="None">
        <ArrayListDomain name="array_list" input_domain_name="rotation_arrays" none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Optional: a cell array of the skeleton with each bone's rotation (4 components,
          axis and angle, or 3 Euler angles, as Rotation Mode says).
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="BoneRotations" command="AddBoneRotation"
                            clean_command="ClearBoneRotations" repeat_command="1"
                            number_of_elements_per_command="5" use_index="0"
                            number_of_elements="0" default_values="">
        <Documentation>
          Rows of (bone, a, b, c, d): Axis Angle: axis (a, b, c) and angle d; Euler XYZ:
          angles a, b, c (d unused). Degrees. They override the table and the array.
        </Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Deformation" />
        <DeformControls>
          <Output style="curve" />
        </DeformControls>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
