<?xml version="1.0"?>
<!--
  The creak element of creak-model.md section 1 as a truss, SI units, with nice numbers:
  two springs from one ground point to a pin and a slider held together by friction.

    k1 = E A / L = 1e10 Pa * 1e-4 m^2 / 1 m = 1e6 N/m   (pin path, CTE 1e-5 /K)
    k2 = E A / L = 1e6 N/m                               (slider path, CTE 0: alpha_r = 0)
    Fs = 10 N, fk = Fk/Fs = 0.8                          x* = Fs/k1 = 1e-5 m
    x1t = alpha dT L = 1e-5 m per K, i.e. xi1t = dT (in K); first slip at
    xi1t_cr = (kappa + 1)/(kappa |1 - alpha_r|) = 2, i.e. dT = 2 K.
    m1 ~ 1 kg (pin fitting), m2 ~ 1 kg (slider fitting): omega = sqrt(k1/m1) ~ 1000 rad/s.
  Assumed (no physical original): the bar density (100 kg/m^3, so the bars add only
  0.01 kg each) and the transverse restraint of the pin (the element is one-dimensional).
-->
<robot name="creak_element" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>

  <link name="ground">
    <visual><geometry><box size="0.05 0.05 0.05"/></geometry></visual>
  </link>

  <link name="k1_bar">
    <visual>
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0056" length="1"/></geometry>
    </visual>
    <creak:member group="pin_path" youngs_modulus="1e10" area="1e-4" cte="1e-5"
                  density="100" length="1"/>
  </link>

  <link name="pin">
    <visual><geometry><sphere radius="0.02"/></geometry></visual>
    <creak:fitting mass="1" group="fitting"/>
  </link>

  <link name="slider">
    <visual><geometry><sphere radius="0.015"/></geometry></visual>
    <creak:fitting mass="1" group="fitting"/>
  </link>

  <link name="k2_bar">
    <visual>
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0056" length="1"/></geometry>
    </visual>
    <!-- CTE 0 makes alpha_r = x2t/x1t = 0 -->
    <creak:member group="slider_path" youngs_modulus="1e10" area="1e-4" cte="0"
                  density="100" length="1"/>
  </link>

  <joint name="ground_to_k1" type="fixed">
    <parent link="ground"/>
    <child link="k1_bar"/>
  </joint>
  <joint name="k1_to_pin" type="fixed">
    <origin xyz="1 0 0"/>
    <parent link="k1_bar"/>
    <child link="pin"/>
  </joint>
  <!-- The friction joint: slip of the slider relative to the pin along x. -->
  <joint name="element" type="prismatic">
    <parent link="pin"/>
    <child link="slider"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.01" upper="0.01" effort="10" velocity="1"/>
    <creak:friction static_force="10" kinetic_ratio="0.8"/>
  </joint>
  <!-- k2_bar hangs from the slider with its frame back at the ground point. -->
  <joint name="slider_to_k2" type="fixed">
    <origin xyz="-1 0 0"/>
    <parent link="slider"/>
    <child link="k2_bar"/>
  </joint>
  <!-- URDF is a tree: the slider path's far end reaches the ground by a loop closure. -->
  <creak:closure id="k2_to_ground" a="k2_bar" b="ground" at_a="0 0 0" at_b="0 0 0"/>

  <creak:support ref="ground" fix="xyz"/>
  <!-- One-dimensional element: the pin (and with it the slider) moves along x only. -->
  <creak:support ref="pin" fix="yz"/>
</robot>
