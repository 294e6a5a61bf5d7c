<?xml version="1.0"?>
<!--
  One aluminium strut as a frame member, clamped at the ground and free at the tip
  (issue 12's cantilever check). E 69 GPa, rho 2700 kg/m^3, alpha 23.6e-6 /K, L 1 m,
  d 20 mm, 16 segments; G from nu = 0.33 (aluminium).
  Euler-Bernoulli cantilever: f_n = (beta_n L)^2 sqrt(E I / (rho A)) / (2 pi L^2),
  beta_n L = 1.87510, 4.69409, 7.85476: 14.144, 88.641, 248.20 Hz (both bending planes);
  axial fixed-free sqrt(E / rho) / (4 L) = 1263.8 Hz.
  Free tip rotation under a through-section difference dT: alpha dT L / d.
-->
<robot name="strut_cantilever" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>
  <link name="ground">
    <visual><geometry><sphere radius="0.016"/></geometry></visual>
  </link>
  <link name="strut">
    <visual><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="1"/></geometry></visual>
    <collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="1"/></geometry></collision>
    <creak:member group="strut" frame="true" youngs_modulus="6.9e10" diameter="0.02" cte="2.36e-5" density="2700" length="1" segments="16" poisson_ratio="0.33"/>
  </link>
  <link name="tip">
    <visual><geometry><sphere radius="0.016"/></geometry></visual>
  </link>
  <!-- fixed joints: the strut is moment-connected at both ends -->
  <joint name="ground_to_strut" type="fixed">
    <parent link="ground"/>
    <child link="strut"/>
  </joint>
  <joint name="strut_to_tip" type="fixed">
    <origin xyz="1 0 0"/>
    <parent link="strut"/>
    <child link="tip"/>
  </joint>
  <!-- the clamp: translations and rotations of the ground node fixed -->
  <creak:support ref="ground" fix="xyz" fix_rotation="xyz"/>
</robot>
