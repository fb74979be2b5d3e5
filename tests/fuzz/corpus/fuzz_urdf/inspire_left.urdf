<?xml version="1.0"?>
<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).
     Joint origins, axes, limits, mimic terms and inertials are the vendor's
     figures, from Inspire RH56 (Unitree), unitreerobotics/xr_teleoperate @d1510db0, assets/inspire_hand/inspire_hand_left.urdf (Apache-2.0).
     Geometry is derived from the vendor's meshes by egotwin's own code: each
     collision mesh as convex pieces (at most 16 per mesh, 32 vertices each),
     each visual mesh simplified to at most 200 triangles. -->
<robot name="inspire_hand_left">
  <link name="L_hand_base_link">
    <inertial>
      <origin xyz="-0.002551 -0.066047 -0.0019357" rpy="0 0 0"/>
      <mass value="0.14143"/>
      <inertia ixx="0.0001234" ixy="2.1995e-06" ixz="-1.7694e-06" iyy="8.3835e-05" iyz="1.5968e-06" izz="7.7231e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_hand_base_link_v0.obj"/></geometry>
      <material name="L_hand_base_link_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.075 0 0" rpy="3.141592653589793 -1.570792653589793 3.141592653589793"/>
      <geometry><cylinder radius="0.004" length="0.15"/></geometry>
      <material name="L_hand_base_link_v1"><color rgba="1.000 0.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="3.141592653589793 -1.570792653589793 3.141592653589793"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="L_hand_base_link_v2"><color rgba="1.000 0.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.075 0" rpy="1.5708000000000002 0 0"/>
      <geometry><cylinder radius="0.004" length="0.15"/></geometry>
      <material name="L_hand_base_link_v3"><color rgba="0.000 1.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.15 0" rpy="1.5708000000000002 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="L_hand_base_link_v4"><color rgba="0.000 1.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.004" length="0.15"/></geometry>
      <material name="L_hand_base_link_v5"><color rgba="0.000 0.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="L_hand_base_link_v6"><color rgba="0.000 0.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_hand_base_link_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_thumb_proximal_base">
    <inertial>
      <origin xyz="0.0048817 0.00038782 -0.00722" rpy="0 0 0"/>
      <mass value="0.0018869"/>
      <inertia ixx="5.5158e-08" ixy="-1.1803e-08" ixz="-4.6743e-09" iyy="8.2164e-08" iyz="-1.3521e-09" izz="6.7434e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_proximal_base_v0.obj"/></geometry>
      <material name="L_thumb_proximal_base_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_proximal_base_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_thumb_proximal">
    <inertial>
      <origin xyz="0.021936 -0.01279 -0.0080386" rpy="0 0 0"/>
      <mass value="0.0066101"/>
      <inertia ixx="1.5693e-06" ixy="7.8339e-07" ixz="8.5959e-10" iyy="1.7356e-06" iyz="1.0378e-09" izz="2.787e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_proximal_v0.obj"/></geometry>
      <material name="L_thumb_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_thumb_intermediate">
    <inertial>
      <origin xyz="0.0095531 0.0016282 -0.0072002" rpy="0 0 0"/>
      <mass value="0.0037844"/>
      <inertia ixx="3.6981e-07" ixy="9.8603e-08" ixz="-2.8173e-12" iyy="3.2395e-07" iyz="-2.8028e-12" izz="4.6532e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_intermediate_v0.obj"/></geometry>
      <material name="L_thumb_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_thumb_distal">
    <inertial>
      <origin xyz="0.0092888 -0.004953 -0.0060033" rpy="0 0 0"/>
      <mass value="0.003344"/>
      <inertia ixx="1.3632e-07" ixy="5.6787e-08" ixz="-9.1939e-11" iyy="1.4052e-07" iyz="1.2145e-10" izz="2.0026e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_distal_v0.obj"/></geometry>
      <material name="L_thumb_distal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_thumb_distal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_index_proximal">
    <inertial>
      <origin xyz="0.0012971 -0.011934 -0.0059998" rpy="0 0 0"/>
      <mass value="0.0042405"/>
      <inertia ixx="6.6215e-07" ixy="1.8442e-08" ixz="1.3746e-12" iyy="2.1167e-07" iyz="-1.4773e-11" izz="6.9402e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_index_proximal_v0.obj"/></geometry>
      <material name="L_index_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_index_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_thumb_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="L_thumb_tip_v0"><color rgba="1.000 0.000 0.000 1.000"/></material>
    </visual>
  </link>
  <link name="L_index_intermediate">
    <inertial>
      <origin xyz="0.0021753 -0.019567 -0.005" rpy="0 0 0"/>
      <mass value="0.0045682"/>
      <inertia ixx="7.6284e-07" ixy="-8.063e-08" ixz="3.6797e-13" iyy="9.4308e-08" iyz="1.5743e-13" izz="7.8176e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_index_intermediate_v0.obj"/></geometry>
      <material name="L_index_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_index_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_index_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="L_index_tip_v0"><color rgba="0.000 1.000 0.000 1.000"/></material>
    </visual>
  </link>
  <link name="L_middle_proximal">
    <inertial>
      <origin xyz="0.0012971 -0.011934 -0.0059999" rpy="0 0 0"/>
      <mass value="0.0042405"/>
      <inertia ixx="6.6215e-07" ixy="1.8442e-08" ixz="1.2299e-12" iyy="2.1167e-07" iyz="-1.4484e-11" izz="6.9402e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_middle_proximal_v0.obj"/></geometry>
      <material name="L_middle_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_middle_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_middle_intermediate">
    <inertial>
      <origin xyz="0.001921 -0.020796 -0.0049999" rpy="0 0 0"/>
      <mass value="0.0050397"/>
      <inertia ixx="9.5823e-07" ixy="-1.1425e-07" ixz="-2.4186e-12" iyy="1.0646e-07" iyz="3.6974e-12" izz="9.8385e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_middle_intermediate_v0.obj"/></geometry>
      <material name="L_middle_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_middle_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_middle_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="L_middle_tip_v0"><color rgba="0.000 0.000 1.000 1.000"/></material>
    </visual>
  </link>
  <link name="L_ring_proximal">
    <inertial>
      <origin xyz="0.0012971 -0.011934 -0.0059999" rpy="0 0 0"/>
      <mass value="0.0042405"/>
      <inertia ixx="6.6215e-07" ixy="1.8442e-08" ixz="9.6052e-13" iyy="2.1167e-07" iyz="-1.4124e-11" izz="6.9402e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_ring_proximal_v0.obj"/></geometry>
      <material name="L_ring_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_ring_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_ring_intermediate">
    <inertial>
      <origin xyz="0.0021753 -0.019567 -0.005" rpy="0 0 0"/>
      <mass value="0.0045682"/>
      <inertia ixx="7.6285e-07" ixy="-8.0631e-08" ixz="3.3472e-14" iyy="9.4308e-08" iyz="-4.4773e-13" izz="7.8176e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_ring_intermediate_v0.obj"/></geometry>
      <material name="L_ring_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_ring_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_ring_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="L_ring_tip_v0"><color rgba="0.000 1.000 1.000 1.000"/></material>
    </visual>
  </link>
  <link name="L_pinky_proximal">
    <inertial>
      <origin xyz="0.0012971 -0.011934 -0.0059999" rpy="0 0 0"/>
      <mass value="0.0042405"/>
      <inertia ixx="6.6215e-07" ixy="1.8442e-08" ixz="1.0279e-12" iyy="2.1167e-07" iyz="-1.4277e-11" izz="6.9402e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_pinky_proximal_v0.obj"/></geometry>
      <material name="L_pinky_proximal_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_pinky_proximal_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_pinky_intermediate">
    <inertial>
      <origin xyz="0.0024788 -0.016208 -0.0050001" rpy="0 0 0"/>
      <mass value="0.0036036"/>
      <inertia ixx="4.3923e-07" ixy="-4.1355e-08" ixz="1.2263e-12" iyy="7.0315e-08" iyz="3.1311e-12" izz="4.4881e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_pinky_intermediate_v0.obj"/></geometry>
      <material name="L_pinky_intermediate_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/L_pinky_intermediate_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="L_pinky_tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="L_pinky_tip_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
  </link>
  <joint name="L_thumb_proximal_yaw_joint" type="revolute">
    <origin xyz="-0.01696 -0.0691 0.02045" rpy="-1.570792653621743 -1.570792653589793 3.141592653589793"/>
    <parent link="L_hand_base_link"/>
    <child link="L_thumb_proximal_base"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="1.3" effort="1" velocity="0.5"/>
  </joint>
  <joint name="L_thumb_proximal_pitch_joint" type="revolute">
    <origin xyz="0.0099867 0.0098242 -0.0089" rpy="-1.5708 0 0.16938999999999999"/>
    <parent link="L_thumb_proximal_base"/>
    <child link="L_thumb_proximal"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.5" effort="1" velocity="0.5"/>
  </joint>
  <joint name="L_thumb_intermediate_joint" type="revolute">
    <origin xyz="0.04407 -0.034553 -0.0008" rpy="0 0 0"/>
    <parent link="L_thumb_proximal"/>
    <child link="L_thumb_intermediate"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.8" effort="1" velocity="0.5"/>
    <mimic joint="L_thumb_proximal_pitch_joint" multiplier="1.6" offset="0"/>
  </joint>
  <joint name="L_thumb_distal_joint" type="revolute">
    <origin xyz="0.020248 -0.010156 -0.0012" rpy="0 0 0"/>
    <parent link="L_thumb_intermediate"/>
    <child link="L_thumb_distal"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.2" effort="1" velocity="0.5"/>
    <mimic joint="L_thumb_proximal_pitch_joint" multiplier="2.4" offset="0"/>
  </joint>
  <joint name="L_thumb_tip_joint" type="fixed">
    <origin xyz="0.015 -0.013 -0.004" rpy="0 0 0"/>
    <parent link="L_thumb_distal"/>
    <child link="L_thumb_tip"/>
  </joint>
  <joint name="L_index_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.13653 0.032268" rpy="-0.034907 0 0"/>
    <parent link="L_hand_base_link"/>
    <child link="L_index_proximal"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="L_index_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0"/>
    <parent link="L_index_proximal"/>
    <child link="L_index_intermediate"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="L_index_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="L_index_tip_joint" type="fixed">
    <origin xyz="-0.005 -0.04 -0.004" rpy="0 0 0"/>
    <parent link="L_index_intermediate"/>
    <child link="L_index_tip"/>
  </joint>
  <joint name="L_middle_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.1371 0.01295" rpy="0 0 0"/>
    <parent link="L_hand_base_link"/>
    <child link="L_middle_proximal"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="L_middle_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0"/>
    <parent link="L_middle_proximal"/>
    <child link="L_middle_intermediate"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="L_middle_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="L_middle_tip_joint" type="fixed">
    <origin xyz="-0.005 -0.045 -0.004" rpy="0 0 0"/>
    <parent link="L_middle_intermediate"/>
    <child link="L_middle_tip"/>
  </joint>
  <joint name="L_ring_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.13691 -0.0062872" rpy="0.05236 0 0"/>
    <parent link="L_hand_base_link"/>
    <child link="L_ring_proximal"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="L_ring_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0"/>
    <parent link="L_ring_proximal"/>
    <child link="L_ring_intermediate"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="L_ring_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="L_ring_tip_joint" type="fixed">
    <origin xyz="-0.002 -0.04 -0.004" rpy="0 0 0"/>
    <parent link="L_ring_intermediate"/>
    <child link="L_ring_tip"/>
  </joint>
  <joint name="L_pinky_proximal_joint" type="revolute">
    <origin xyz="0.00028533 -0.13571 -0.025488" rpy="0.10472000000000001 0 0"/>
    <parent link="L_hand_base_link"/>
    <child link="L_pinky_proximal"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
  </joint>
  <joint name="L_pinky_intermediate_joint" type="revolute">
    <origin xyz="-0.0024229 -0.032041 -0.001" rpy="0 0 0"/>
    <parent link="L_pinky_proximal"/>
    <child link="L_pinky_intermediate"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.7" effort="1" velocity="0.5"/>
    <mimic joint="L_pinky_proximal_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="L_pinky_tip_joint" type="fixed">
    <origin xyz="-0.002 -0.032 -0.004" rpy="0 0 0"/>
    <parent link="L_pinky_intermediate"/>
    <child link="L_pinky_tip"/>
  </joint>
</robot>
