<?xml version="1.0"?>
<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).
     Joint origins, axes, limits, mimic terms and inertials are the vendor's
     figures, from Galaxea R1 Pro, Rampantsen/GalaxeaManipSim @3fcaecc9, galaxea_sim/assets/r1_pro/new_robot.urdf (Apache-2.0).
     Geometry is derived from the vendor's meshes by egotwin's own code: each
     collision mesh as convex pieces (at most 16 per mesh, 32 vertices each),
     each visual mesh simplified to at most 400 triangles. -->
<robot name="r1_pro_with_gripper">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.049262 -8.8054e-05 0.18255" rpy="0 0 0"/>
      <mass value="47.63"/>
      <inertia ixx="1.5812" ixy="-1.0625e-05" ixz="0.053601" iyy="1.4648" iyz="5.7054e-06" izz="2.835"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/base_link_v0.obj"/></geometry>
      <material name="base_link_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/base_link_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="torso_link1">
    <inertial>
      <origin xyz="0.00065636 0.0032244 0.23142" rpy="0 0 0"/>
      <mass value="5.72"/>
      <inertia ixx="0.10931" ixy="7.7894e-06" ixz="-0.00017473" iyy="0.10736" iyz="0.00013778" izz="0.0081222"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link1_v0.obj"/></geometry>
      <material name="torso_link1_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="torso_link2">
    <inertial>
      <origin xyz="0.0052517 0.014411 0.15711" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.026081" ixy="-3.3436e-07" ixz="0.00024541" iyy="0.027574" iyz="4.2283e-07" izz="0.0018515"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link2_v0.obj"/></geometry>
      <material name="torso_link2_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="torso_link3">
    <inertial>
      <origin xyz="-9.8337e-07 -0.0055146 0.020182" rpy="0 0 0"/>
      <mass value="3.4"/>
      <inertia ixx="0.0016099" ixy="3.5899e-07" ixz="2.5497e-07" iyy="0.0023011" iyz="1.367e-05" izz="0.0017027"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link3_v0.obj"/></geometry>
      <material name="torso_link3_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="torso_link4">
    <inertial>
      <origin xyz="0.0049601 -1.2497e-05 0.21237" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.026836" ixy="1.3048e-05" ixz="-0.00014074" iyy="0.013023" iyz="4.6641e-07" izz="0.021541"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link4_v0.obj"/></geometry>
      <material name="torso_link4_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_link4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="zed_link">
    <inertial>
      <origin xyz="0.060004 0.015906 -0.068413" rpy="0 0 0"/>
      <mass value="2.05"/>
      <inertia ixx="0.010375" ixy="1.8965e-07" ixz="1.3342e-08" iyy="0.014618" iyz="0.00028961" izz="0.012229"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/zed_link_v0.obj"/></geometry>
      <material name="zed_link_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/zed_link_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_base_link">
    <inertial>
      <origin xyz="0.00026981 0.034587 1.3734e-08" rpy="0 0 0"/>
      <mass value="1.48"/>
      <inertia ixx="0.0010298" ixy="5.2194e-06" ixz="-1.2182e-07" iyy="0.0014076" iyz="-3.9334e-09" izz="0.0010201"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_base_link_v0.obj"/></geometry>
      <material name="left_arm_base_link_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_base_link_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link1">
    <inertial>
      <origin xyz="0.00042258 0.074131 7.9156e-05" rpy="0 0 0"/>
      <mass value="1.135"/>
      <inertia ixx="0.00061603" ixy="-1.1635e-06" ixz="-6.9725e-07" iyy="0.00030259" iyz="-6.2894e-07" izz="0.00047136"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link1_v0.obj"/></geometry>
      <material name="left_arm_link1_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link2">
    <inertial>
      <origin xyz="-0.026826 -0.0040392 -0.031835" rpy="0 0 0"/>
      <mass value="0.92"/>
      <inertia ixx="0.00037378" ixy="-7.5909e-07" ixz="2.9042e-06" iyy="0.00033872" iyz="1.2166e-05" izz="0.00032361"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link2_v0.obj"/></geometry>
      <material name="left_arm_link2_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link3">
    <inertial>
      <origin xyz="0.0053849 -0.00086892 -0.1126" rpy="0 0 0"/>
      <mass value="1.245"/>
      <inertia ixx="0.00072339" ixy="-3.3477e-06" ixz="-0.00012824" iyy="0.00073856" iyz="-8.3574e-06" izz="0.00037352"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link3_v0.obj"/></geometry>
      <material name="left_arm_link3_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link4">
    <inertial>
      <origin xyz="-0.0011018 -0.036243 -0.042164" rpy="0 0 0"/>
      <mass value="0.827"/>
      <inertia ixx="0.00013884" ixy="7.8394e-08" ixz="3.5926e-06" iyy="0.00019751" iyz="1.4227e-06" izz="0.00010229"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link4_v0.obj"/></geometry>
      <material name="left_arm_link4_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link5">
    <inertial>
      <origin xyz="3.7881e-07 -0.0028035 -0.062981" rpy="0 0 0"/>
      <mass value="0.939"/>
      <inertia ixx="0.00070496" ixy="1.4329e-08" ixz="-2.9036e-09" iyy="0.00067006" iyz="-5.1951e-05" izz="0.00032998"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link5_v0.obj"/></geometry>
      <material name="left_arm_link5_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link5_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link6">
    <inertial>
      <origin xyz="0.0017919 0.027487 0.00025471" rpy="0 0 0"/>
      <mass value="0.527"/>
      <inertia ixx="8.5442e-05" ixy="-1.5351e-07" ixz="8.3797e-07" iyy="8.1186e-05" iyz="-2.1972e-08" izz="8.2736e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link6_v0.obj"/></geometry>
      <material name="left_arm_link6_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link6_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="left_arm_link7">
    <inertial>
      <origin xyz="-0.022945 8.4007e-07 -0.056525" rpy="0 0 0"/>
      <mass value="0.185"/>
      <inertia ixx="4.2564e-05" ixy="-2.1577e-09" ixz="-6.9368e-06" iyy="4.5515e-05" iyz="-1.9389e-09" izz="4.7946e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link7_v0.obj"/></geometry>
      <material name="left_arm_link7_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/left_arm_link7_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_base_link">
    <inertial>
      <origin xyz="-0.00026981 -0.034587 -3.669e-08" rpy="0 0 0"/>
      <mass value="1.48"/>
      <inertia ixx="0.0010298" ixy="5.2194e-06" ixz="1.2188e-07" iyy="0.0014076" iyz="5.1015e-09" izz="0.0010201"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_base_link_v0.obj"/></geometry>
      <material name="right_arm_base_link_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_base_link_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link1">
    <inertial>
      <origin xyz="-0.00042261 -0.074132 7.8365e-05" rpy="0 0 0"/>
      <mass value="1.135"/>
      <inertia ixx="0.00061603" ixy="-1.1635e-06" ixz="6.9785e-07" iyy="0.00030259" iyz="6.2359e-07" izz="0.00047135"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link1_v0.obj"/></geometry>
      <material name="right_arm_link1_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link2">
    <inertial>
      <origin xyz="-0.022361 0.0049527 -0.032732" rpy="0 0 0"/>
      <mass value="0.92"/>
      <inertia ixx="0.00038179" ixy="2.6532e-07" ixz="-3.6367e-06" iyy="0.00034188" iyz="-8.4407e-06" izz="0.00032895"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link2_v0.obj"/></geometry>
      <material name="right_arm_link2_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link3">
    <inertial>
      <origin xyz="0.0053839 -0.00087109 -0.11261" rpy="0 0 0"/>
      <mass value="1.245"/>
      <inertia ixx="0.00072336" ixy="-3.3628e-06" ixz="-0.00012821" iyy="0.00073854" iyz="-8.3749e-06" izz="0.00037348"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link3_v0.obj"/></geometry>
      <material name="right_arm_link3_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link4">
    <inertial>
      <origin xyz="-0.00058877 -0.035687 -0.057422" rpy="0 0 0"/>
      <mass value="0.827"/>
      <inertia ixx="0.00016157" ixy="7.8184e-08" ixz="3.5925e-06" iyy="0.00022024" iyz="1.4211e-06" izz="0.00012683"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link4_v0.obj"/></geometry>
      <material name="right_arm_link4_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link5">
    <inertial>
      <origin xyz="-2.2815e-07 0.0031762 -0.07334" rpy="0 0 0"/>
      <mass value="0.63"/>
      <inertia ixx="0.00069134" ixy="1.4191e-08" ixz="3.837e-09" iyy="0.00065644" iyz="5.1952e-05" izz="0.00031157"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link5_v0.obj"/></geometry>
      <material name="right_arm_link5_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link5_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link6">
    <inertial>
      <origin xyz="0.0017914 -0.027486 0.00025485" rpy="0 0 0"/>
      <mass value="0.527"/>
      <inertia ixx="8.5442e-05" ixy="1.5357e-07" ixz="8.3693e-07" iyy="8.1185e-05" iyz="2.2221e-08" izz="8.2736e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link6_v0.obj"/></geometry>
      <material name="right_arm_link6_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link6_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="right_arm_link7">
    <inertial>
      <origin xyz="-0.022945 2.2938e-07 -0.056523" rpy="0 0 0"/>
      <mass value="0.185"/>
      <inertia ixx="7.8535e-05" ixy="-9.5509e-10" ixz="-2.8712e-05" iyy="9.467e-05" iyz="9.104e-11" izz="6.1128e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link7_v0.obj"/></geometry>
      <material name="right_arm_link7_v0"><color rgba="0.824 0.824 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/right_arm_link7_c0.obj"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint1" type="revolute">
    <origin xyz="-0.079032 0 0.34265" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="torso_link1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1345" upper="1.8326" effort="100" velocity="2.5"/>
  </joint>
  <joint name="torso_joint2" type="revolute">
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <parent link="torso_link1"/>
    <child link="torso_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7925" upper="2.5307" effort="100" velocity="2.5"/>
  </joint>
  <joint name="torso_joint3" type="revolute">
    <origin xyz="0 0.0001005 0.3" rpy="0 0 0"/>
    <parent link="torso_link2"/>
    <child link="torso_link3"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8326" upper="1.5708" effort="100" velocity="2.5"/>
  </joint>
  <joint name="torso_joint4" type="revolute">
    <origin xyz="0 -0.00010015 0.09962" rpy="0 0 0"/>
    <parent link="torso_link3"/>
    <child link="torso_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0543" upper="3.0543" effort="100" velocity="2.5"/>
  </joint>
  <joint name="zed_joint" type="fixed">
    <origin xyz="0.065511 0.060003 0.47598" rpy="-1.9199 0 -1.5707999999999998"/>
    <parent link="torso_link4"/>
    <child link="zed_link"/>
  </joint>
  <joint name="left_arm_base_joint" type="fixed">
    <origin xyz="-0.00048618 0.097234 0.30302" rpy="0 0 0"/>
    <parent link="torso_link4"/>
    <child link="left_arm_base_link"/>
  </joint>
  <joint name="left_arm_joint1" type="revolute">
    <origin xyz="0 0.0735 0" rpy="0 0 0"/>
    <parent link="left_arm_base_link"/>
    <child link="left_arm_link1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.4506" upper="1.309" effort="55" velocity="7.1209"/>
  </joint>
  <joint name="left_arm_joint2" type="revolute">
    <origin xyz="0.025012 0.081265 0" rpy="0 0 0"/>
    <parent link="left_arm_link1"/>
    <child link="left_arm_link2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1745" upper="3.1416" effort="55" velocity="7.1209"/>
  </joint>
  <joint name="left_arm_joint3" type="revolute">
    <origin xyz="-0.025012 0 -0.1155" rpy="0 0 0"/>
    <parent link="left_arm_link2"/>
    <child link="left_arm_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356196" upper="2.356196" effort="25" velocity="8.3776"/>
  </joint>
  <joint name="left_arm_joint4" type="revolute">
    <origin xyz="0 0.035065 -0.1945" rpy="0 0 0"/>
    <parent link="left_arm_link3"/>
    <child link="left_arm_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453" upper="0.3491" effort="25" velocity="8.3776"/>
  </joint>
  <joint name="left_arm_joint5" type="revolute">
    <origin xyz="0 -0.035065 -0.095" rpy="0 0 0"/>
    <parent link="left_arm_link4"/>
    <child link="left_arm_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356196" upper="2.356196" effort="18" velocity="10.472"/>
  </joint>
  <joint name="left_arm_joint6" type="revolute">
    <origin xyz="0 -0.028 -0.16305" rpy="0 0 0"/>
    <parent link="left_arm_link5"/>
    <child link="left_arm_link6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="18" velocity="10.472"/>
  </joint>
  <joint name="left_arm_joint7" type="revolute">
    <origin xyz="0.0295 0.028 0" rpy="0 0 0"/>
    <parent link="left_arm_link6"/>
    <child link="left_arm_link7"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="18" velocity="10.472"/>
  </joint>
  <joint name="right_arm_base_joint" type="fixed">
    <origin xyz="-0.00048706 -0.097236 0.30302" rpy="0 0 0"/>
    <parent link="torso_link4"/>
    <child link="right_arm_base_link"/>
  </joint>
  <joint name="right_arm_joint1" type="revolute">
    <origin xyz="0 -0.0735 0" rpy="0 0 0"/>
    <parent link="right_arm_base_link"/>
    <child link="right_arm_link1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.4506" upper="1.309" effort="55" velocity="7.1209"/>
  </joint>
  <joint name="right_arm_joint2" type="revolute">
    <origin xyz="0.023988 -0.081265 0" rpy="0 0 0"/>
    <parent link="right_arm_link1"/>
    <child link="right_arm_link2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="0.1745" effort="55" velocity="7.1209"/>
  </joint>
  <joint name="right_arm_joint3" type="revolute">
    <origin xyz="-0.023988 0 -0.1155" rpy="0 0 0"/>
    <parent link="right_arm_link2"/>
    <child link="right_arm_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356196" upper="2.356196" effort="25" velocity="8.3776"/>
  </joint>
  <joint name="right_arm_joint4" type="revolute">
    <origin xyz="0 0.035058 -0.1945" rpy="0 0 0"/>
    <parent link="right_arm_link3"/>
    <child link="right_arm_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453" upper="0.3491" effort="25" velocity="8.3776"/>
  </joint>
  <joint name="right_arm_joint5" type="revolute">
    <origin xyz="0 -0.035058 -0.095" rpy="0 0 0"/>
    <parent link="right_arm_link4"/>
    <child link="right_arm_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356196" upper="2.356196" effort="18" velocity="10.472"/>
  </joint>
  <joint name="right_arm_joint6" type="revolute">
    <origin xyz="0 0.028001 -0.16305" rpy="0 0 0"/>
    <parent link="right_arm_link5"/>
    <child link="right_arm_link6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="18" velocity="10.472"/>
  </joint>
  <joint name="right_arm_joint7" type="revolute">
    <origin xyz="0.0295 -0.028001 0" rpy="0 0 0"/>
    <parent link="right_arm_link6"/>
    <child link="right_arm_link7"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="18" velocity="10.472"/>
  </joint>
</robot>
