<?xml version="1.0"?>
<!--
  One aluminium strut as a frame member between two clevises fixed to the ground, pinned
  about the structure's y axis at both ends (issue 12's pinned-pinned check). E 69 GPa,
  rho 2700 kg/m^3, alpha 23.6e-6 /K, L 1 m, d 20 mm, 16 segments; G from nu = 0.33.
  Bending in the x-z plane (about the pins) is pinned-pinned:
  f_n = (n pi / L)^2 sqrt(E I / (rho A)) / (2 pi): 39.70, 158.81, 357.34 Hz. Bending in
  the x-y plane is clamped-clamped (the pins hold that rotation), torsion and the axial
  mode fixed-fixed: sqrt(E / rho) / (2 L) = 2527.6 Hz.
-->
<robot name="strut_pinned" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>
  <link name="clevis_a">
    <visual><geometry><sphere radius="0.016"/></geometry></visual>
  </link>
  <link name="strut">
    <visual><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="1"/></geometry></visual>
    <collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="1"/></geometry></collision>
    <creak:member group="strut" frame="true" youngs_modulus="6.9e10" diameter="0.02" cte="2.36e-5" density="2700" length="1" segments="16" poisson_ratio="0.33"/>
  </link>
  <link name="clevis_b">
    <visual><geometry><sphere radius="0.016"/></geometry></visual>
  </link>
  <!-- revolute joints: the strut is pinned about y at both ends -->
  <joint name="pin_a" type="revolute">
    <parent link="clevis_a"/>
    <child link="strut"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="100" velocity="1"/>
  </joint>
  <joint name="pin_b" type="revolute">
    <origin xyz="1 0 0"/>
    <parent link="strut"/>
    <child link="clevis_b"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="100" velocity="1"/>
  </joint>
  <!-- the clevises are fixed to the ground in translation and rotation -->
  <creak:support ref="clevis_a" fix="xyz" fix_rotation="xyz"/>
  <creak:support ref="clevis_b" fix="xyz" fix_rotation="xyz"/>
</robot>
