<?xml version="1.0"?>
<!--
  The static (stiff, light) variant of urdf/creak_element.urdf: the same creak element
  (creak-model.md section 1) with negligible masses, so that it behaves as the massless
  "static element" of section 1 at any time step a thermal run uses.

    k1 = E A / L = 1e10 Pa * 1e-4 m^2 / 1 m = 1e6 N/m   (pin path, CTE 1e-5 /K)
    k2 = E A / L = 1e6 N/m                               (slider path, CTE 0: alpha_r = 0)
    Fs = 10 N, fk = Fk/Fs = 0.8                          x* = Fs/k1 = 1e-5 m
    x1t = alpha dT L = 1e-5 m per K, i.e. xi1t = dT (in K); first slip at
    xi1t_cr = (kappa + 1)/(kappa |1 - alpha_r|) = 2, i.e. dT = 2 K; static slip step
    A_c = (1 + 1/kappa)(1 - fk) = 0.4 x*, a slip every 0.4 K of a monotonic load.
    m1 ~ m2 ~ 1.3e-8 kg: omega = sqrt(k1/m1) ~ 8.7e6 rad/s (1.4 MHz).
  Assumed (no physical original): the fitting masses (1e-8 kg) and the bar density
  (1e-4 kg/m^3, so each bar weighs 1e-8 kg) are chosen to make the masses negligible:
  at a substep h = 1e-5 s, omega h ~ 90, i.e. the inertia m/h^2 is ~1e-4 of the
  stiffness, and the element is inertia-free at the resolution of a thermal run (the
  static regime of `creak compare`, which needs the multibody assembly). The transverse
  restraint of the pin is assumed as in creak_element.urdf (the element is 1-D).
-->
<robot name="creak_element_static" xmlns:creak="https://thermal-creak.dev/urdf/1">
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
                  density="1e-4" length="1"/>
  </link>

  <link name="pin">
    <visual><geometry><sphere radius="0.02"/></geometry></visual>
    <creak:fitting mass="1e-8" group="fitting"/>
  </link>

  <link name="slider">
    <visual><geometry><sphere radius="0.015"/></geometry></visual>
    <creak:fitting mass="1e-8" group="fitting"/>
  </link>

  <link name="k2_bar">
    <visual>
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0056" length="1"/></geometry>
    </visual>
    <!-- CTE 0 makes alpha_r = x2t/x1t = 0 -->
    <creak:member group="slider_path" youngs_modulus="1e10" area="1e-4" cte="0"
                  density="1e-4" length="1"/>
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
