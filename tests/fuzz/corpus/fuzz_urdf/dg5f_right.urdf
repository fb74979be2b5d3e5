<?xml version="1.0"?>
<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).
     Joint origins, axes, limits, mimic terms and inertials are the vendor's
     figures, from Tesollo DG-5F, tesollodelto/dg5f_ros2 @a5922656, dg5f_description/urdf/dg5f_right.urdf (BSD-3-Clause).
     Geometry is derived from the vendor's meshes by egotwin's own code: each
     collision mesh as convex pieces (at most 16 per mesh, 32 vertices each),
     each visual mesh simplified to at most 150 triangles. -->
<robot name="dg5f_right">
  <link name="rl_dg_mount">
    <inertial>
      <origin xyz="-6.4721e-09 -2.1674e-05 0.0049997" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.0999e-05" ixy="-2.1734e-12" ixz="1.2441e-12" iyy="1.1018e-05" iyz="4.0435e-09" izz="2.0531e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_mount_v0.obj"/></geometry>
      <material name="rl_dg_mount_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_mount_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_base">
    <inertial>
      <origin xyz="-0.00058969 0.0005138 0.037363" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00048608" ixy="1.041e-05" ixz="1.7229e-05" iyy="0.00049085" iyz="-5.1908e-06" izz="0.00043369"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_base_v0.obj"/></geometry>
      <material name="rl_dg_base_v0"><color rgba="0.000 0.000 0.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_base_v1.obj"/></geometry>
      <material name="rl_dg_base_v1"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_base_v2.obj"/></geometry>
      <material name="rl_dg_base_v2"><color rgba="0.400 0.400 0.400 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_base_v3.obj"/></geometry>
      <material name="rl_dg_base_v3"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_base_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_palm">
    <inertial>
      <origin xyz="-0.0089577 0.00095577 0.041325" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00052656" ixy="2.513e-06" ixz="-2.2304e-05" iyy="0.00041654" iyz="-4.8956e-05" izz="0.00045783"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_palm_v0.obj"/></geometry>
      <material name="rl_dg_palm_v0"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_palm_v1.obj"/></geometry>
      <material name="rl_dg_palm_v1"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_palm_v2.obj"/></geometry>
      <material name="rl_dg_palm_v2"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_palm_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_1_1">
    <inertial>
      <origin xyz="0.021473 3.1163e-06 0.0028146" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="4.2707e-06" ixy="2.4123e-09" ixz="2.9055e-06" iyy="1.3718e-05" iyz="-1.3824e-09" izz="1.2161e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_1_v0.obj"/></geometry>
      <material name="rl_dg_1_1_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_1_2">
    <inertial>
      <origin xyz="0.00055633 0.0155 0.00055633" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="1.9935e-06" ixy="-1.5774e-07" ixz="3.114e-09" iyy="1.459e-06" iyz="1.5774e-07" izz="1.9935e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_2_v0.obj"/></geometry>
      <material name="rl_dg_1_2_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_1_3">
    <inertial>
      <origin xyz="2.3008e-05 0.014842 4.7446e-06" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="5.9794e-06" ixy="-3.6014e-07" ixz="-1.3678e-09" iyy="2.458e-06" iyz="-2.3552e-09" izz="6.4181e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_3_v0.obj"/></geometry>
      <material name="rl_dg_1_3_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_1_4">
    <inertial>
      <origin xyz="-0.00020482 0.018795 -0.00036539" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="9.4915e-06" ixy="-1.5157e-07" ixz="3.4626e-09" iyy="2.9391e-06" iyz="3.7813e-07" izz="9.8194e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_4_v0.obj"/></geometry>
      <material name="rl_dg_1_4_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_1_tip">
    <inertial>
      <origin xyz="5.479e-07 0.007157 0.0038063" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.9895e-07" ixy="-3.0731e-11" ixz="2.1191e-12" iyy="2.5698e-07" iyz="1.3375e-08" izz="3.2445e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_tip_v0.obj"/></geometry>
      <material name="rl_dg_1_tip_v0"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_1_tip_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_2_1">
    <inertial>
      <origin xyz="0.001061 0.00024417 0.023499" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.5538e-06" ixy="3.9294e-08" ixz="-1.1507e-06" iyy="9.5305e-06" iyz="7.6072e-08" izz="7.0877e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_1_v0.obj"/></geometry>
      <material name="rl_dg_2_1_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_1_v1.obj"/></geometry>
      <material name="rl_dg_2_1_v1"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_2_2">
    <inertial>
      <origin xyz="-4.7446e-06 2.3008e-05 0.023958" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.4181e-06" ixy="1.3678e-09" ixz="-2.3552e-09" iyy="5.9794e-06" iyz="3.6014e-07" izz="2.458e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_2_v0.obj"/></geometry>
      <material name="rl_dg_2_2_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_2_3">
    <inertial>
      <origin xyz="-4.7446e-06 2.3008e-05 0.023958" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.4181e-06" ixy="1.3678e-09" ixz="-2.3552e-09" iyy="5.9794e-06" iyz="3.6014e-07" izz="2.458e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_3_v0.obj"/></geometry>
      <material name="rl_dg_2_3_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_2_4">
    <inertial>
      <origin xyz="-0.00070816 0.00043036 0.017842" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="2.8592e-06" ixy="-5.9306e-09" ixz="2.1028e-07" iyy="2.3907e-06" iyz="1.8286e-07" izz="1.6592e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_4_v0.obj"/></geometry>
      <material name="rl_dg_2_4_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_2_tip">
    <inertial>
      <origin xyz="0.0038062910498208 5.47903831610297e-07 0.00715699051285251" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.24447323464583e-07" ixy="2.11907398040965e-12" ixz="1.337493321886e-08" iyy="1.98954959099231e-07" iyz="-3.07311776926212e-11" izz="2.56982145081954e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_tip_v0.obj"/></geometry>
      <material name="rl_dg_2_tip_v0"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_2_tip_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_3_1">
    <inertial>
      <origin xyz="0.0012558 -0.00017703 0.023374" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.233e-06" ixy="1.1315e-07" ixz="-1.1589e-06" iyy="9.3331e-06" iyz="3.5383e-08" izz="6.7817e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_1_v0.obj"/></geometry>
      <material name="rl_dg_3_1_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_1_v1.obj"/></geometry>
      <material name="rl_dg_3_1_v1"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_3_2">
    <inertial>
      <origin xyz="-4.7446e-06 2.3008e-05 0.023958" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.4181e-06" ixy="1.3678e-09" ixz="-2.3552e-09" iyy="5.9794e-06" iyz="3.6014e-07" izz="2.458e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_2_v0.obj"/></geometry>
      <material name="rl_dg_3_2_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_3_3">
    <inertial>
      <origin xyz="-4.7446e-06 2.3008e-05 0.023958" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.4181e-06" ixy="1.3678e-09" ixz="-2.3552e-09" iyy="5.9794e-06" iyz="3.6014e-07" izz="2.458e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_3_v0.obj"/></geometry>
      <material name="rl_dg_3_3_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_3_4">
    <inertial>
      <origin xyz="-0.00070816 0.00043036 0.017842" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="2.8592e-06" ixy="-5.9306e-09" ixz="2.1028e-07" iyy="2.3907e-06" iyz="1.8286e-07" izz="1.6592e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_4_v0.obj"/></geometry>
      <material name="rl_dg_3_4_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_3_tip">
    <inertial>
      <origin xyz="0.0038062910498208 5.47903831610297e-07 0.00715699051285251" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.24447323464583e-07" ixy="2.11907398040965e-12" ixz="1.337493321886e-08" iyy="1.98954959099231e-07" iyz="-3.07311776926212e-11" izz="2.56982145081954e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_tip_v0.obj"/></geometry>
      <material name="rl_dg_3_tip_v0"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_3_tip_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_4_1">
    <inertial>
      <origin xyz="6.0566e-05 -0.00058566 0.023499" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.5541e-06" ixy="1.8684e-07" ixz="-1.1508e-06" iyy="9.5306e-06" iyz="-5.3298e-09" izz="7.0879e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_1_v0.obj"/></geometry>
      <material name="rl_dg_4_1_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_1_v1.obj"/></geometry>
      <material name="rl_dg_4_1_v1"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_4_2">
    <inertial>
      <origin xyz="-4.7446e-06 2.3008e-05 0.023958" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.4181e-06" ixy="1.3678e-09" ixz="-2.3552e-09" iyy="5.9794e-06" iyz="3.6014e-07" izz="2.458e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_2_v0.obj"/></geometry>
      <material name="rl_dg_4_2_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_4_3">
    <inertial>
      <origin xyz="-4.7446e-06 2.3008e-05 0.023958" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.4181e-06" ixy="1.3678e-09" ixz="-2.3552e-09" iyy="5.9794e-06" iyz="3.6014e-07" izz="2.458e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_3_v0.obj"/></geometry>
      <material name="rl_dg_4_3_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_4_4">
    <inertial>
      <origin xyz="-0.00070816 0.00043036 0.017842" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="2.8592e-06" ixy="-5.9306e-09" ixz="2.1028e-07" iyy="2.3907e-06" iyz="1.8286e-07" izz="1.6592e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_4_v0.obj"/></geometry>
      <material name="rl_dg_4_4_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_4_tip">
    <inertial>
      <origin xyz="0.0038062910498208 5.47903831610297e-07 0.00715699051285251" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.24447323464583e-07" ixy="2.11907398040965e-12" ixz="1.337493321886e-08" iyy="1.98954959099231e-07" iyz="-3.07311776926212e-11" izz="2.56982145081954e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_tip_v0.obj"/></geometry>
      <material name="rl_dg_4_tip_v0"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_4_tip_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_5_1">
    <inertial>
      <origin xyz="-0.00433013582483537 -0.0250157327042134 0.0140244480786593" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="2.36207639664085e-05" ixy="2.93907895931127e-07" ixz="2.26324366936635e-06" iyy="2.36540063110524e-05" iyz="4.47865100758349e-06" izz="1.12977296557035e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_1_v0.obj"/></geometry>
      <material name="rl_dg_5_1_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_1_v1.obj"/></geometry>
      <material name="rl_dg_5_1_v1"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_1_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_5_2">
    <inertial>
      <origin xyz="-0.000537630631570108 0.000537630708726741 0.0155000698139622" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="1.99384439440442e-06" ixy="-8.19844977566199e-09" ixz="-1.59465145750793e-07" iyy="1.99384475671682e-06" iyz="-1.59463723420756e-07" izz="1.4598228332417e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_2_v0.obj"/></geometry>
      <material name="rl_dg_5_2_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_2_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_5_3">
    <inertial>
      <origin xyz="4.7446492172469e-06 2.30083649378834e-05 0.0148418615456518" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="6.41805423935041e-06" ixy="-1.36778125377832e-09" ixz="-2.35515982623531e-09" iyy="5.97938336588576e-06" iyz="-3.60143752502035e-07" izz="2.4580051713906e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_3_v0.obj"/></geometry>
      <material name="rl_dg_5_3_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_3_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_5_4">
    <inertial>
      <origin xyz="-0.000365388872256418 -0.000204821110631699 0.0187946706549663" rpy="0 0 0"/>
      <mass value="0.045"/>
      <inertia ixx="9.81936385229629e-06" ixy="3.46258177073373e-09" ixz="3.7813020115566e-07" iyy="9.49149264777591e-06" iyz="-1.51572680457615e-07" izz="2.93905089746507e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_4_v0.obj"/></geometry>
      <material name="rl_dg_5_4_v0"><color rgba="0.200 0.200 0.170 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_4_c0.obj"/></geometry>
    </collision>
  </link>
  <link name="rl_dg_5_tip">
    <inertial>
      <origin xyz="0.0038062910498208 5.47903831610297e-07 0.00715699051285251" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.24447323464583e-07" ixy="2.11907398040965e-12" ixz="1.337493321886e-08" iyy="1.98954959099231e-07" iyz="-3.07311776926212e-11" izz="2.56982145081954e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_tip_v0.obj"/></geometry>
      <material name="rl_dg_5_tip_v0"><color rgba="0.800 0.800 0.800 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/rl_dg_5_tip_c0.obj"/></geometry>
    </collision>
  </link>
  <joint name="rj_dg_base" type="fixed">
    <origin xyz="0 0 0.004" rpy="0 0 0"/>
    <parent link="rl_dg_mount"/>
    <child link="rl_dg_base"/>
  </joint>
  <joint name="rj_dg_palm" type="fixed">
    <origin xyz="0 0 0.0698" rpy="0 0 0"/>
    <parent link="rl_dg_base"/>
    <child link="rl_dg_palm"/>
  </joint>
  <joint name="rj_dg_1_1" type="revolute">
    <origin xyz="-0.0162 0.019 0.0128" rpy="0 0 0"/>
    <parent link="rl_dg_palm"/>
    <child link="rl_dg_1_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3839724354387525" upper="0.8901179185171081" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_1_2" type="revolute">
    <origin xyz="0.04195 0 0" rpy="0 0 0"/>
    <parent link="rl_dg_1_1"/>
    <child link="rl_dg_1_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="0" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_1_3" type="revolute">
    <origin xyz="0 0.031 0" rpy="0 0 0"/>
    <parent link="rl_dg_1_2"/>
    <child link="rl_dg_1_3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_1_4" type="revolute">
    <origin xyz="0 0.0388 0" rpy="0 0 0"/>
    <parent link="rl_dg_1_3"/>
    <child link="rl_dg_1_4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_1_tip" type="fixed">
    <origin xyz="0 0.0363 0" rpy="0 0 0"/>
    <parent link="rl_dg_1_4"/>
    <child link="rl_dg_1_tip"/>
  </joint>
  <joint name="rj_dg_2_1" type="revolute">
    <origin xyz="-0.0071 0.027 0.0661" rpy="0 0 0"/>
    <parent link="rl_dg_palm"/>
    <child link="rl_dg_2_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4188790204786391" upper="0.6108652381980153" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_2_2" type="revolute">
    <origin xyz="0.01765 0 0.0265" rpy="0 0 0"/>
    <parent link="rl_dg_2_1"/>
    <child link="rl_dg_2_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.007128639793479" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_2_3" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_2_2"/>
    <child link="rl_dg_2_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_2_4" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_2_3"/>
    <child link="rl_dg_2_4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_2_tip" type="fixed">
    <origin xyz="0 0 0.0255" rpy="0 0 0"/>
    <parent link="rl_dg_2_4"/>
    <child link="rl_dg_2_tip"/>
  </joint>
  <joint name="rj_dg_3_1" type="revolute">
    <origin xyz="-0.0071 0.0025 0.0701" rpy="0 0 0"/>
    <parent link="rl_dg_palm"/>
    <child link="rl_dg_3_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6108652381980153" upper="0.6108652381980153" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_3_2" type="revolute">
    <origin xyz="0.01765 0 0.0265" rpy="0 0 0"/>
    <parent link="rl_dg_3_1"/>
    <child link="rl_dg_3_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.9547687622336491" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_3_3" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_3_2"/>
    <child link="rl_dg_3_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_3_4" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_3_3"/>
    <child link="rl_dg_3_4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_3_tip" type="fixed">
    <origin xyz="0 0 0.0255" rpy="0 0 0"/>
    <parent link="rl_dg_3_4"/>
    <child link="rl_dg_3_tip"/>
  </joint>
  <joint name="rj_dg_4_1" type="revolute">
    <origin xyz="-0.0071 -0.022 0.0621" rpy="0 0 0"/>
    <parent link="rl_dg_palm"/>
    <child link="rl_dg_4_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6108652381980153" upper="0.4188790204786391" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_4_2" type="revolute">
    <origin xyz="0.01765 0 0.0265" rpy="0 0 0"/>
    <parent link="rl_dg_4_1"/>
    <child link="rl_dg_4_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.9024088846738192" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_4_3" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_4_2"/>
    <child link="rl_dg_4_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_4_4" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_4_3"/>
    <child link="rl_dg_4_4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_4_tip" type="fixed">
    <origin xyz="0 0 0.0255" rpy="0 0 0"/>
    <parent link="rl_dg_4_4"/>
    <child link="rl_dg_4_tip"/>
  </joint>
  <joint name="rj_dg_5_1" type="revolute">
    <origin xyz="0.0103 -0.0195 0.0182" rpy="0 0 0"/>
    <parent link="rl_dg_palm"/>
    <child link="rl_dg_5_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.017453292519943295" upper="1.0471975511965976" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_5_2" type="revolute">
    <origin xyz="0 -0.028 0.0381" rpy="0 0 0"/>
    <parent link="rl_dg_5_1"/>
    <child link="rl_dg_5_2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4188790204786391" upper="0.6108652381980153" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_5_3" type="revolute">
    <origin xyz="0 0 0.031" rpy="0 0 0"/>
    <parent link="rl_dg_5_2"/>
    <child link="rl_dg_5_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_5_4" type="revolute">
    <origin xyz="0 0 0.0388" rpy="0 0 0"/>
    <parent link="rl_dg_5_3"/>
    <child link="rl_dg_5_4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="7.5" velocity="3.141592653589793"/>
  </joint>
  <joint name="rj_dg_5_tip" type="fixed">
    <origin xyz="0 0 0.0363" rpy="0 0 0"/>
    <parent link="rl_dg_5_4"/>
    <child link="rl_dg_5_tip"/>
  </joint>
</robot>
