<?xml version="1.0"?>
<!-- Single pendulum of the predictive-dynamics paper (Xiang et al. 2010, sec. 6, eq. 14):
     a uniform bar, m = 0.5 kg, l = 0.4 m, pivoting at one end about a horizontal axis.
     I q'' + m g (l/2) cos q = tau with I = 0.0267 kg m^2 about the pivot:
     q = 0 is horizontal (bar along +x), q < 0 swings down under gravity.
     The axis is -y so that positive q raises the bar; the inertia about the centre of mass,
     0.0067 = 0.0267 - m (l/2)^2, makes the pivot inertia exactly the paper's value. -->
<robot name="pendulum">
  <link name="base"/>
  <link name="bar">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0067" iyz="0" izz="0.0067"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.015" length="0.4"/></geometry>
      <material name="bar"><color rgba="0.85 0.45 0.15 1"/></material>
    </visual>
  </link>
  <link name="tip"/>
  <joint name="pivot" type="revolute">
    <parent link="base"/>
    <child link="bar"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="10" velocity="100"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="bar"/>
    <child link="tip"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
</robot>
