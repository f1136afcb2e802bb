<?xml version="1.0"?>
<!-- Meltran II (Kajita & Tani, section 3): 6-DoF planar biped, x forward, y left, z up.
     The body frame origin is on the hip pitch axis; the root joint (x, z, pitch) is added in code.
     Total mass 4.7 kg, most of it in the body where the leg motors sit, so the CoM stays near the hip.
     Legs are serial hip-knee-ankle chains drawn as parallel links (two bars per segment).
     Frames: hip (hip axis), sensor_head (ultrasonic head, beam along -z), left_sole / right_sole
     (centre of the sole, on the bottom face of the foot, directly below the ankle).
     Collision geometry: only the sole plates, the feet's contact boxes (d = half their length).
     Joint limits cover steps up to 0.16 m and +-4 cm stairs with the hip 0.23-0.27 m above the
     support foot, knee bent forward (knee angle > 0).
     Inertias are those of the drawn shapes (boxes, cylinders) about each link CoM.
     Actuator limits (effort [N m], velocity [rad/s]) from section 3 of the paper: hip and knee are driven by
     11 W DC motors through a 1/69.3 reduction, the ankles by 6.4 W motors through 1/34.7. The paper gives no
     motor constants; assumed, for small ironless Maxon-class motors of that power on a 12 V winding:
       no-load speed n0 = 10,000 rpm (w0 = 1047 rad/s);
       the torque-speed line tau = tau_s (1 - w / w0), whose top output tau_s w0 / 4 is 3x the rated power
         (catalogue lines of that size give 2-5x), so tau_s = 12 P / w0;
       gearhead efficiency eta = 0.7 (three planetary stages).
     Joint limits: velocity = w0 / N, effort = tau_s N eta (the short-time peak torque; the continuous,
     thermal rating is lower and not checked). The limits are a box: the corner (full torque at full speed)
     is optimistic, the motor gives neither at once.
       hip, knee: N = 69.3, tau_s = 12 * 11 / 1047 = 0.126 N m -> effort 6.1 N m, velocity 15.1 rad/s;
       ankle:     N = 34.7, tau_s = 12 * 6.4 / 1047 = 0.0733 N m -> effort 1.78 N m, velocity 30.2 rad/s.
     (The ankle's 1.78 N m is just below m g d = 1.84 N m, the eq (2) torque that puts the ZMP at the toe.) -->
<robot name="meltran2">
  <material name="body_grey"><color rgba="0.3 0.33 0.38 1"/></material>
  <material name="motor_black"><color rgba="0.08 0.08 0.09 1"/></material>
  <material name="aluminium"><color rgba="0.76 0.78 0.8 1"/></material>
  <material name="pipe_steel"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="sensor_orange"><color rgba="0.95 0.55 0.12 1"/></material>
  <material name="left_blue"><color rgba="0.22 0.42 0.8 1"/></material>
  <material name="right_red"><color rgba="0.8 0.3 0.22 1"/></material>

  <link name="body">
    <!-- body box with the four leg motors and the electronics; CoM a little above the hip axis -->
    <inertial>
      <origin xyz="-0.017 0 0.031" rpy="0 0 0"/>
      <mass value="3.75"/>
      <inertia ixx="0.0151563" ixy="0" ixz="0" iyy="0.0121563" iyz="0" izz="0.00925"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.1 0.14 0.17"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.03 0.085 0.02" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.016" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="-0.03 -0.085 0.02" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.016" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="0.02 0.085 0.02" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.016" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="0.02 -0.085 0.02" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.016" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>

  <link name="hip"/>
  <joint name="hip_frame" type="fixed">
    <parent link="body"/>
    <child link="hip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="sensor_pipe">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="9e-07" ixy="0" ixz="0" iyy="0.000282117" iyz="0" izz="0.000282117"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.006" length="0.26"/></geometry>
      <material name="pipe_steel"/>
    </visual>
  </link>
  <joint name="sensor_pipe_mount" type="fixed">
    <parent link="body"/>
    <child link="sensor_pipe"/>
    <origin xyz="0.17 0 -0.004" rpy="0 0 0"/>
  </joint>

  <link name="sensor_head">
    <!-- ultrasonic sensor head (Keyence UD-1130): the frame origin is the emitting face, beam along -z -->
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.89583e-05" ixy="0" ixz="0" iyy="1.89583e-05" iyz="0" izz="1.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.04"/></geometry>
      <material name="sensor_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.001" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.002"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>
  <joint name="sensor_head_mount" type="fixed">
    <parent link="body"/>
    <child link="sensor_head"/>
    <origin xyz="0.30 0 -0.05" rpy="0 0 0"/>
  </joint>

  <!-- left leg -->
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.0002468" ixy="0" ixz="0" iyy="0.0002674" iyz="0" izz="2.42e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.02"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="body"/>
    <child link="left_thigh"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.2" effort="6.1" velocity="15.1"/>
  </joint>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.000166505" ixy="0" ixz="0" iyy="0.00017278" iyz="0" izz="1.6715e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.025" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.013" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.02"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="6.1" velocity="15.1"/>
  </joint>
  <link name="left_foot">
    <inertial>
      <origin xyz="0 0 -0.0203846" rpy="0 0 0"/>
      <mass value="0.13"/>
      <inertia ixx="2.83974e-05" ixy="0" ixz="0" iyy="5.76474e-05" iyz="0" izz="6.94167e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.08 0.05 0.01"/></geometry>
      <material name="left_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.02"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.024"/></geometry>
      <material name="motor_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.08 0.05 0.01"/></geometry>
    </collision>
  </link>
  <joint name="left_ankle" type="revolute">
    <parent link="left_shank"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.0" effort="1.78" velocity="30.2"/>
  </joint>
  <link name="left_sole"/>
  <joint name="left_sole_frame" type="fixed">
    <parent link="left_foot"/>
    <child link="left_sole"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>

  <!-- right leg -->
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.0002468" ixy="0" ixz="0" iyy="0.0002674" iyz="0" izz="2.42e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.02"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="body"/>
    <child link="right_thigh"/>
    <origin xyz="0 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.2" effort="6.1" velocity="15.1"/>
  </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.000166505" ixy="0" ixz="0" iyy="0.00017278" iyz="0" izz="1.6715e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0.012 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.008 0.012 0.14"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.025" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.013" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.009" length="0.02"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="6.1" velocity="15.1"/>
  </joint>
  <link name="right_foot">
    <inertial>
      <origin xyz="0 0 -0.0203846" rpy="0 0 0"/>
      <mass value="0.13"/>
      <inertia ixx="2.83974e-05" ixy="0" ixz="0" iyy="5.76474e-05" iyz="0" izz="6.94167e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.08 0.05 0.01"/></geometry>
      <material name="right_red"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.02"/></geometry>
      <material name="aluminium"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.024"/></geometry>
      <material name="motor_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.08 0.05 0.01"/></geometry>
    </collision>
  </link>
  <joint name="right_ankle" type="revolute">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.0" effort="1.78" velocity="30.2"/>
  </joint>
  <link name="right_sole"/>
  <joint name="right_sole_frame" type="fixed">
    <parent link="right_foot"/>
    <child link="right_sole"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>
</robot>
