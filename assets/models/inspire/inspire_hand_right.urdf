<?xml version="1.0"?>
<!-- egotwin embedded model, written by egotwin-derive-model (docs/models.md).
     Joint origins, axes, limits, mimic terms and inertials are the vendor's
     figures, from Inspire RH56 (Unitree), unitreerobotics/xr_teleoperate @d1510db0, assets/inspire_hand/inspire_hand_right.urdf (Apache-2.0).
     Geometry is egotwin's own: a box or a capsule per link, fitted to the
     bounds of the vendor's collision mesh. -->
<robot name="inspire_hand_right">
  <link name="R_hand_base_link">
    <inertial>
      <origin xyz="-0.0025264 -0.066047 0.0019598" rpy="0 0 0"/>
      <mass value="0.14143"/>
      <inertia ixx="0.00012281" ixy="2.1711e-06" ixz="1.7709e-06" iyy="8.3832e-05" iyz="-1.6551e-06" izz="7.6663e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0027 -0.0708 0.0099" rpy="1.5707963267948966 0 1.5707963267948966"/>
      <geometry><box size="0.1416 0.0657 0.0494"/></geometry>
      <material name="R_hand_base_link"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0027 -0.0708 0.0099" rpy="1.5707963267948966 0 1.5707963267948966"/>
      <geometry><box size="0.1416 0.0657 0.0494"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_proximal_base">
    <inertial>
      <origin xyz="-0.0048064 0.0009382 -0.00757" rpy="0 0 0"/>
      <mass value="0.0018869"/>
      <inertia ixx="5.816e-08" ixy="1.4539e-08" ixz="4.491e-09" iyy="7.9161e-08" iyz="-1.8727e-09" izz="6.7433e-08"/>
    </inertial>
    <visual>
      <origin xyz="-0.0044 -0.0001 -0.0058" rpy="0 0 0"/>
      <geometry><box size="0.0211 0.0172 0.0168"/></geometry>
      <material name="R_thumb_proximal_base"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="-0.0044 -0.0001 -0.0058" rpy="0 0 0"/>
      <geometry><box size="0.0211 0.0172 0.0168"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_proximal">
    <inertial>
      <origin xyz="0.021932 0.012785 -0.0080386" rpy="0 0 0"/>
      <mass value="0.0066075"/>
      <inertia ixx="1.5686e-06" ixy="-7.8296e-07" ixz="8.9143e-10" iyy="1.7353e-06" iyz="-1.0191e-09" izz="2.786e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.0359 0.0142 -0.008" rpy="3.141592653589793 0 1.5707963267948966"/>
      <geometry><box size="0.0496 0.0477 0.0194"/></geometry>
      <material name="R_thumb_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0359 0.0142 -0.008" rpy="3.141592653589793 0 1.5707963267948966"/>
      <geometry><box size="0.0496 0.0477 0.0194"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_intermediate">
    <inertial>
      <origin xyz="0.0095544 -0.0016282 -0.0071997" rpy="0 0 0"/>
      <mass value="0.0037847"/>
      <inertia ixx="3.6981e-07" ixy="-9.8581e-08" ixz="-4.7469e-12" iyy="3.2394e-07" iyz="1.0939e-12" izz="4.6531e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0077 -0.0014 -0.007" rpy="-1.4921665555539132 1.5229126497357055 -0.6564614039734481"/>
      <geometry><cylinder radius="0.0101" length="0.0213"/></geometry>
      <material name="R_thumb_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0005 -0.0093 -0.0071" rpy="0 0 0"/>
      <geometry><sphere radius="0.0101"/></geometry>
      <material name="R_thumb_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0148 0.0065 -0.007" rpy="0 0 0"/>
      <geometry><sphere radius="0.0101"/></geometry>
      <material name="R_thumb_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0077 -0.0014 -0.007" rpy="-1.4921665555539132 1.5229126497357055 -0.6564614039734481"/>
      <geometry><cylinder radius="0.0101" length="0.0213"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0005 -0.0093 -0.0071" rpy="0 0 0"/>
      <geometry><sphere radius="0.0101"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0148 0.0065 -0.007" rpy="0 0 0"/>
      <geometry><sphere radius="0.0101"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_distal">
    <inertial>
      <origin xyz="0.0092888 0.0049529 -0.0060033" rpy="0 0 0"/>
      <mass value="0.0033441"/>
      <inertia ixx="1.3632e-07" ixy="-5.6788e-08" ixz="-9.2764e-11" iyy="1.4052e-07" iyz="-1.2283e-10" izz="2.0026e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0088 0.0043 -0.0057" rpy="1.5773956698826923 -1.330890676223537 2.260359978447113"/>
      <geometry><cylinder radius="0.0078" length="0.0145"/></geometry>
      <material name="R_thumb_distal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0032 -0.0004 -0.0057" rpy="0 0 0"/>
      <geometry><sphere radius="0.0078"/></geometry>
      <material name="R_thumb_distal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0144 0.0089 -0.0057" rpy="0 0 0"/>
      <geometry><sphere radius="0.0078"/></geometry>
      <material name="R_thumb_distal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0088 0.0043 -0.0057" rpy="1.5773956698826923 -1.330890676223537 2.260359978447113"/>
      <geometry><cylinder radius="0.0078" length="0.0145"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0032 -0.0004 -0.0057" rpy="0 0 0"/>
      <geometry><sphere radius="0.0078"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0144 0.0089 -0.0057" rpy="0 0 0"/>
      <geometry><sphere radius="0.0078"/></geometry>
    </collision>
  </link>
  <link name="R_thumb_tip">
  </link>
  <link name="R_index_proximal">
    <inertial>
      <origin xyz="0.0012259 0.011942 -0.0060001" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6232e-07" ixy="-1.5775e-08" ixz="1.8515e-12" iyy="2.1146e-07" iyz="-5.0828e-12" izz="6.9398e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0005 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
      <material name="R_index_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0005 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_index_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0005 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_index_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0005 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0005 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0005 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
  </link>
  <link name="R_index_intermediate">
    <inertial>
      <origin xyz="0.0019697 0.019589 -0.005" rpy="0 0 0"/>
      <mass value="0.0045683"/>
      <inertia ixx="7.6111e-07" ixy="8.7637e-08" ixz="-3.7751e-13" iyy="9.6076e-08" iyz="9.9444e-13" izz="7.8179e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0018 0.0187 -0.005" rpy="1.2595472079017076 -1.5678675812188503 0.4184138037855216"/>
      <geometry><cylinder radius="0.0069" length="0.0397"/></geometry>
      <material name="R_index_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0003 0.0384 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
      <material name="R_index_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0039 -0.001 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
      <material name="R_index_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0018 0.0187 -0.005" rpy="1.2595472079017076 -1.5678675812188503 0.4184138037855216"/>
      <geometry><cylinder radius="0.0069" length="0.0397"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0003 0.0384 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0039 -0.001 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
    </collision>
  </link>
  <link name="R_index_tip">
  </link>
  <link name="R_middle_proximal">
    <inertial>
      <origin xyz="0.001297 0.011934 -0.0060001" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6211e-07" ixy="-1.8461e-08" ixz="1.8002e-12" iyy="2.1167e-07" iyz="-6.6808e-12" izz="6.9397e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0006 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
      <material name="R_middle_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0006 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_middle_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0006 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_middle_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0006 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0006 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0006 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
  </link>
  <link name="R_middle_intermediate">
    <inertial>
      <origin xyz="0.001921 0.020796 -0.005" rpy="0 0 0"/>
      <mass value="0.0050396"/>
      <inertia ixx="9.5822e-07" ixy="1.1425e-07" ixz="-2.4791e-12" iyy="1.0646e-07" iyz="5.9173e-12" izz="9.8384e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0023 0.0205 -0.005" rpy="-1.5762381188017267 -1.4921017624500836 -3.069061645210374"/>
      <geometry><cylinder radius="0.0069" length="0.043"/></geometry>
      <material name="R_middle_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0008 0.0419 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
      <material name="R_middle_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0037 -0.001 -0.0051" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
      <material name="R_middle_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0023 0.0205 -0.005" rpy="-1.5762381188017267 -1.4921017624500836 -3.069061645210374"/>
      <geometry><cylinder radius="0.0069" length="0.043"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0008 0.0419 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0037 -0.001 -0.0051" rpy="0 0 0"/>
      <geometry><sphere radius="0.0069"/></geometry>
    </collision>
  </link>
  <link name="R_middle_tip">
  </link>
  <link name="R_ring_proximal">
    <inertial>
      <origin xyz="0.001297 0.011934 -0.0060002" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6211e-07" ixy="-1.8461e-08" ixz="1.5793e-12" iyy="2.1167e-07" iyz="-6.6868e-12" izz="6.9397e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0006 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
      <material name="R_ring_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0006 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_ring_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0006 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_ring_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0006 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0006 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0006 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
  </link>
  <link name="R_ring_intermediate">
    <inertial>
      <origin xyz="0.0021753 0.019567 -0.005" rpy="0 0 0"/>
      <mass value="0.0045683"/>
      <inertia ixx="7.6286e-07" ixy="8.0635e-08" ixz="-6.1562e-13" iyy="9.431e-08" iyz="5.8619e-13" izz="7.8177e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0028 0.0187 -0.005" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0073" length="0.0386"/></geometry>
      <material name="R_ring_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0028 -0.0007 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0073"/></geometry>
      <material name="R_ring_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0028 0.038 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0073"/></geometry>
      <material name="R_ring_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0028 0.0187 -0.005" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0073" length="0.0386"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0028 -0.0007 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0073"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0028 0.038 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0073"/></geometry>
    </collision>
  </link>
  <link name="R_ring_tip">
  </link>
  <link name="R_pinky_proximal">
    <inertial>
      <origin xyz="0.001297 0.011934 -0.0060001" rpy="0 0 0"/>
      <mass value="0.0042403"/>
      <inertia ixx="6.6211e-07" ixy="-1.8461e-08" ixz="1.6907e-12" iyy="2.1167e-07" iyz="-6.9334e-12" izz="6.9397e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0006 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
      <material name="R_pinky_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0006 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_pinky_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0006 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
      <material name="R_pinky_proximal"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0006 0.013 -0.006" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0089" length="0.0274"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0006 -0.0007 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0006 0.0267 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.0089"/></geometry>
    </collision>
  </link>
  <link name="R_pinky_intermediate">
    <inertial>
      <origin xyz="0.0024748 0.016203 -0.0050031" rpy="0 0 0"/>
      <mass value="0.0035996"/>
      <inertia ixx="4.3913e-07" ixy="4.1418e-08" ixz="3.7168e-11" iyy="7.0247e-08" iyz="5.8613e-11" izz="4.4867e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0031 0.0148 -0.005" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.0312"/></geometry>
      <material name="R_pinky_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0031 -0.0008 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
      <material name="R_pinky_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <visual>
      <origin xyz="0.0031 0.0305 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
      <material name="R_pinky_intermediate"><color rgba="1.000 1.000 1.000 1.000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0031 0.0148 -0.005" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.007" length="0.0312"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0031 -0.0008 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0031 0.0305 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
  </link>
  <link name="R_pinky_tip">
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
