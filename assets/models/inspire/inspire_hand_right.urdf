<?xml version="1.0"?>
<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).
     Joint origins, axes, limits, mimic terms and inertials are the vendor's
     figures, from Inspire RH56 (Unitree), unitreerobotics/xr_teleoperate @d1510db0, assets/inspire_hand/inspire_hand_right.urdf (Apache-2.0).
     Geometry is derived from the vendor's meshes by egotwin's own code: each
     collision mesh as convex pieces (at most 16 per mesh, 32 vertices each),
     each visual mesh simplified to at most 200 triangles. -->
<robot name="inspire_hand_right">
  <link name="R_hand_base_link">
    <inertial>
      <origin xyz="-0.0025264 -0.066047 0.0019598" rpy="0 0 0"/>
      <mass value="0.14143"/>
      <inertia ixx="0.00012281" ixy="2.1711e-06" ixz="1.7709e-06" iyy="8.3832e-05" iyz="-1.6551e-06" izz="7.6663e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_hand_base_link_v0.obj"/></geometry>
      <material name="R_hand_base_link_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.075 0 0" rpy="3.141592653589793 -1.570792653589793 3.141592653589793"/>
      <geometry><cylinder radius="0.004" length="0.15"/></geometry>
      <material name="R_hand_base_link_v1"><color rgba="1.000 0.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="3.141592653589793 -1.570792653589793 3.141592653589793"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="R_hand_base_link_v2"><color rgba="1.000 0.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.075 0" rpy="1.5708000000000002 0 0"/>
      <geometry><cylinder radius="0.004" length="0.15"/></geometry>
      <material name="R_hand_base_link_v3"><color rgba="0.000 1.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.15 0" rpy="1.5708000000000002 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="R_hand_base_link_v4"><color rgba="0.000 1.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.004" length="0.15"/></geometry>
      <material name="R_hand_base_link_v5"><color rgba="0.000 0.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="R_hand_base_link_v6"><color rgba="0.000 0.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_hand_base_link_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_proximal_base">
    <inertial>
      <origin xyz="-0.0048064 0.0009382 -0.00757" rpy="0 0 0"/>
      <mass value="0.0018869"/>
      <inertia ixx="5.816e-08" ixy="1.4539e-08" ixz="4.491e-09" iyy="7.9161e-08" iyz="-1.8727e-09" izz="6.7433e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_proximal_base_v0.obj"/></geometry>
      <material name="R_thumb_proximal_base_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_proximal_base_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_proximal">
    <inertial>
      <origin xyz="0.021932 0.012785 -0.0080386" rpy="0 0 0"/>
      <mass value="0.0066075"/>
      <inertia ixx="1.5686e-06" ixy="-7.8296e-07" ixz="8.9143e-10" iyy="1.7353e-06" iyz="-1.0191e-09" izz="2.786e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_proximal_v0.obj"/></geometry>
      <material name="R_thumb_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_intermediate">
    <inertial>
      <origin xyz="0.0095544 -0.0016282 -0.0071997" rpy="0 0 0"/>
      <mass value="0.0037847"/>
      <inertia ixx="3.6981e-07" ixy="-9.8581e-08" ixz="-4.7469e-12" iyy="3.2394e-07" iyz="1.0939e-12" izz="4.6531e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_intermediate_v0.obj"/></geometry>
      <material name="R_thumb_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_distal">
    <inertial>
      <origin xyz="0.0092888 0.0049529 -0.0060033" rpy="0 0 0"/>
      <mass value="0.0033441"/>
      <inertia ixx="1.3632e-07" ixy="-5.6788e-08" ixz="-9.2764e-11" iyy="1.4052e-07" iyz="-1.2283e-10" izz="2.0026e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_distal_v0.obj"/></geometry>
      <material name="R_thumb_distal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_thumb_distal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="R_thumb_tip_v0"><color rgba="1.000 0.000 0.000 1.000"/></material>
    </visual>
  </link>
  <link name="R_index_proximal">
    <inertial>
      <origin xyz="0.0012259 0.011942 -0.0060001" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6232e-07" ixy="-1.5775e-08" ixz="1.8515e-12" iyy="2.1146e-07" iyz="-5.0828e-12" izz="6.9398e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_index_proximal_v0.obj"/></geometry>
      <material name="R_index_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_index_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_index_intermediate">
    <inertial>
      <origin xyz="0.0019697 0.019589 -0.005" rpy="0 0 0"/>
      <mass value="0.0045683"/>
      <inertia ixx="7.6111e-07" ixy="8.7637e-08" ixz="-3.7751e-13" iyy="9.6076e-08" iyz="9.9444e-13" izz="7.8179e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_index_intermediate_v0.obj"/></geometry>
      <material name="R_index_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_index_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_index_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="R_index_tip_v0"><color rgba="0.000 1.000 0.000 1.000"/></material>
    </visual>
  </link>
  <link name="R_middle_proximal">
    <inertial>
      <origin xyz="0.001297 0.011934 -0.0060001" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6211e-07" ixy="-1.8461e-08" ixz="1.8002e-12" iyy="2.1167e-07" iyz="-6.6808e-12" izz="6.9397e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_middle_proximal_v0.obj"/></geometry>
      <material name="R_middle_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_middle_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_middle_intermediate">
    <inertial>
      <origin xyz="0.001921 0.020796 -0.005" rpy="0 0 0"/>
      <mass value="0.0050396"/>
      <inertia ixx="9.5822e-07" ixy="1.1425e-07" ixz="-2.4791e-12" iyy="1.0646e-07" iyz="5.9173e-12" izz="9.8384e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_middle_intermediate_v0.obj"/></geometry>
      <material name="R_middle_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_middle_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_middle_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="R_middle_tip_v0"><color rgba="0.000 0.000 1.000 1.000"/></material>
    </visual>
  </link>
  <link name="R_ring_proximal">
    <inertial>
      <origin xyz="0.001297 0.011934 -0.0060002" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6211e-07" ixy="-1.8461e-08" ixz="1.5793e-12" iyy="2.1167e-07" iyz="-6.6868e-12" izz="6.9397e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_ring_proximal_v0.obj"/></geometry>
      <material name="R_ring_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_ring_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_ring_intermediate">
    <inertial>
      <origin xyz="0.0021753 0.019567 -0.005" rpy="0 0 0"/>
      <mass value="0.0045683"/>
      <inertia ixx="7.6286e-07" ixy="8.0635e-08" ixz="-6.1562e-13" iyy="9.431e-08" iyz="5.8619e-13" izz="7.8177e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_ring_intermediate_v0.obj"/></geometry>
      <material name="R_ring_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_ring_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_ring_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="R_ring_tip_v0"><color rgba="0.000 1.000 1.000 1.000"/></material>
    </visual>
  </link>
  <link name="R_pinky_proximal">
    <inertial>
      <origin xyz="0.001297 0.011934 -0.0060001" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6211e-07" ixy="-1.8461e-08" ixz="1.6907e-12" iyy="2.1167e-07" iyz="-6.9334e-12" izz="6.9397e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_pinky_proximal_v0.obj"/></geometry>
      <material name="R_pinky_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_pinky_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_pinky_intermediate">
    <inertial>
      <origin xyz="0.0024748 0.016203 -0.0050031" rpy="0 0 0"/>
      <mass value="0.0035996"/>
      <inertia ixx="4.3913e-07" ixy="4.1418e-08" ixz="3.7168e-11" iyy="7.0247e-08" iyz="5.8613e-11" izz="4.4867e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_pinky_intermediate_v0.obj"/></geometry>
      <material name="R_pinky_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/R_pinky_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="R_pinky_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="R_pinky_tip_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
  </link>
  <joint name="R_thumb_proximal_yaw_joint" type="revolute">
    <origin xyz="-0.01696 -0.0691 -0.02045" rpy="-1.570792653621743 -1.570792653589793 3.141592653589793"/>
    <parent link="R_hand_base_link"/>
    <child link="R_thumb_proximal_base"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.3" effort="1" velocity="0.5"/>
  </joint>
  <joint name="R_thumb_proximal_pitch_joint" type="revolute">
    <origin xyz="-0.0088099 0.010892 -0.00925" rpy="1.5708 0 2.8587"/>
    <parent link="R_thumb_proximal_base"/>
    <child link="R_thumb_proximal"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="1" velocity="0.5"/>
  </joint>
  <joint name="R_thumb_intermediate_joint" type="revolute">
    <origin xyz="0.04407 0.034553 -0.0008" rpy="0 0 0"/>
    <parent link="R_thumb_proximal"/>
    <child link="R_thumb_intermediate"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8" effort="1" velocity="0.5"/>
    <mimic joint="R_thumb_proximal_pitch_joint" multiplier="1.6" offset="0"/>
  </joint>
  <joint name="R_thumb_distal_joint" type="revolute">
    <origin xyz="0.020248 0.010156 -0.0012" rpy="0 0 0"/>
    <parent link="R_thumb_intermediate"/>
    <child link="R_thumb_distal"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.2" effort="1" velocity="0.5"/>
    <mimic joint="R_thumb_proximal_pitch_joint" multiplier="2.4" offset="0"/>
  </joint>
  <joint name="R_thumb_tip_joint" type="fixed">
    <origin xyz="0.015 0.013 -0.004" rpy="0 0 0"/>
    <parent link="R_thumb_distal"/>
    <child link="R_thumb_tip"/>
  </joint>
  <joint name="R_index_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.13653 -0.032268" rpy="-3.1067 0 0"/>
    <parent link="R_hand_base_link"/>
    <child link="R_index_proximal"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="R_index_intermediate_joint" type="revolute">
    <origin xyz="-0.0026138 0.032026 -0.001" rpy="0 0 0"/>
    <parent link="R_index_proximal"/>
    <child link="R_index_intermediate"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="R_index_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="R_index_tip_joint" type="fixed">
    <origin xyz="-0.005 0.04 -0.004" rpy="0 0 0"/>
    <parent link="R_index_intermediate"/>
    <child link="R_index_tip"/>
  </joint>
  <joint name="R_middle_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.1371 -0.01295" rpy="3.1415853071795867 0 0"/>
    <parent link="R_hand_base_link"/>
    <child link="R_middle_proximal"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="R_middle_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 0.032041 -0.001" rpy="0 0 0"/>
    <parent link="R_middle_proximal"/>
    <child link="R_middle_intermediate"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="R_middle_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="R_middle_tip_joint" type="fixed">
    <origin xyz="-0.005 0.045 -0.004" rpy="0 0 0"/>
    <parent link="R_middle_intermediate"/>
    <child link="R_middle_tip"/>
  </joint>
  <joint name="R_ring_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.13691 0.0062872" rpy="3.0892 0 0"/>
    <parent link="R_hand_base_link"/>
    <child link="R_ring_proximal"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="R_ring_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 0.032041 -0.001" rpy="0 0 0"/>
    <parent link="R_ring_proximal"/>
    <child link="R_ring_intermediate"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="R_ring_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="R_ring_tip_joint" type="fixed">
    <origin xyz="-0.002 0.04 -0.004" rpy="0 0 0"/>
    <parent link="R_ring_intermediate"/>
    <child link="R_ring_tip"/>
  </joint>
  <joint name="R_pinky_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.13571 0.025488" rpy="3.0369 0 0"/>
    <parent link="R_hand_base_link"/>
    <child link="R_pinky_proximal"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="R_pinky_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 0.032041 -0.001" rpy="0 0 0"/>
    <parent link="R_pinky_proximal"/>
    <child link="R_pinky_intermediate"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="R_pinky_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="R_pinky_tip_joint" type="fixed">
    <origin xyz="-0.002 0.032 -0.004" rpy="0 0 0"/>
    <parent link="R_pinky_intermediate"/>
    <child link="R_pinky_tip"/>
  </joint>
</robot>
