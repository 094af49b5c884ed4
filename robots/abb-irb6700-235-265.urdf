<?xml version="1.0"?>
<!-- ABB IRB6700-235/2.65: the kinematic chain from the public data sheet (joint 1 axis
     at z 0.78 m; link offsets 0.32, 1.135, 0.2, 1.1825, 0.2 m), joint limits and top
     speeds. Zero pose: upper arm vertical, forearm horizontal. Velocities in rad/s,
     efforts in N·m (estimates). Accelerations, the tool and the collision model are in
     abb-irb6700-235-265.toml beside this file. -->
<robot name="abb_irb6700_235_265">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool0"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.7453292519943295" effort="20000"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.32 0 0.78" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1344640137963142" upper="1.4835298641951802" velocity="1.5707963267948966" effort="20000"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 1.135" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="1.2217304763960306" velocity="1.5707963267948966" effort="10000"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-5.235987755982989" upper="5.235987755982989" velocity="2.9670597283903604" effort="2000"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="1.1825 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2689280275926285" upper="2.2689280275926285" velocity="2.0943951023931953" effort="2000"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.3161255787892263" effort="1000"/>
  </joint>
  <!-- The flange: Z out of the tool mounting face. -->
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
