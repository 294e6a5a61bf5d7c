<?xml version="1.0"?>
<!--
  Spec B: bolted slip-joint test article. A graphite/epoxy bar sandwiched between two
  aluminium bars, bolted near both ends; the left bolt is clamped, so slip happens only at
  the right bolt, where the composite bar (slider) slides against the aluminium pair (pin).

  Pin-jointed idealisation (one-dimensional, along x):
    clamp (left bolt, fixed) ==al_upper, al_lower==> bolt_al  (the right bolt in the Al bars)
    clamp ==comp_bar==> bolt_comp (the composite bar at the right bolt)
    bolt_al -[friction joint, axis x]- bolt_comp
  so k1 = 2 E_al A_al / l and k2 = E_c A_c / l, as in the spec's model springs.
-->
<robot name="slip_joint" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <!-- Ambient 22-25 degC: the stress-free temperature is taken as 23.5 degC. -->
  <creak:structure t_ref="296.65" boundary="supported"/>

  <link name="clamp">
    <visual><geometry><box size="0.0254 0.0254 0.02"/></geometry></visual>
  </link>

  <!-- Bars 8 in (0.2032 m) long with holes 1 in from each end: the load path between the
       bolts is assumed to be l = 6 in = 0.1524 m (the spec does not say which l it used). -->
  <link name="al_upper">
    <visual>
      <origin xyz="0.0762 0 0.0020955" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.003175 0.0254 0.1524"/></geometry>
    </visual>
    <!-- 1 in x 0.125 in section: A = 0.0254 * 0.003175 = 8.0645e-5 m^2 -->
    <creak:member group="aluminum" youngs_modulus="69e9" area="8.0645e-5" cte="23.6e-6"
                  density="2700" length="0.1524"/>
    <creak:thermal specific_heat="962" conductivity="200"/>
  </link>
  <link name="al_lower">
    <visual>
      <origin xyz="0.0762 0 -0.0020955" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.003175 0.0254 0.1524"/></geometry>
    </visual>
    <creak:member group="aluminum" youngs_modulus="69e9" area="8.0645e-5" cte="23.6e-6"
                  density="2700" length="0.1524"/>
    <creak:thermal specific_heat="962" conductivity="200"/>
  </link>

  <link name="bolt_al">
    <visual><geometry><cylinder radius="0.003175" length="0.01"/></geometry></visual>
    <!-- Assumed: steel bolt, nut and washers ~ 10 g ride with the aluminium bars. -->
    <creak:fitting mass="0.01" group="fitting"/>
  </link>
  <link name="bolt_comp">
    <!-- The composite bar at the bolt: no fitting mass of its own. -->
    <visual><geometry><sphere radius="0.002"/></geometry></visual>
  </link>

  <link name="comp_bar">
    <visual>
      <origin xyz="0.0762 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.001016 0.0254 0.1524"/></geometry>
    </visual>
    <!-- 1 in x 0.04 in section: A = 0.0254 * 0.001016 = 2.58064e-5 m^2.
         CTE < 0.2e-6 /K in the spec: taken as 0 (so alpha_r = 0). kx = 0.7 W/m K. -->
    <creak:member group="composite" youngs_modulus="92e9" area="2.58064e-5" cte="0"
                  density="1716" length="0.1524"/>
    <creak:thermal specific_heat="1123" conductivity="0.7"/>
  </link>

  <joint name="clamp_to_al_upper" type="fixed">
    <parent link="clamp"/>
    <child link="al_upper"/>
  </joint>
  <joint name="clamp_to_al_lower" type="fixed">
    <parent link="clamp"/>
    <child link="al_lower"/>
  </joint>
  <joint name="al_upper_to_bolt" type="fixed">
    <origin xyz="0.1524 0 0"/>
    <parent link="al_upper"/>
    <child link="bolt_al"/>
  </joint>
  <joint name="right_bolt" type="prismatic">
    <parent link="bolt_al"/>
    <child link="bolt_comp"/>
    <axis xyz="1 0 0"/>
    <!-- Hole clearance about 0.04 in: no bolt-hole contact within +-0.5 mm. -->
    <limit lower="-0.0005" upper="0.0005" effort="200" velocity="0.01"/>
    <!-- Chosen bolt torque T_A = 20 in-lb = 2.2597 N m; N = T_A / (0.2 d_b) with
         d_b = 0.25 in = 0.00635 m gives N = 1779.3 N. mu_s = 0.063 (measured); the model's
         fk = 0.99 gives mu_k = 0.06237. Fs = mu_s N (the spec's model; one interface). -->
    <creak:friction mu_static="0.063" mu_kinetic="0.06237" normal_load="1779.29" interfaces="1"/>
  </joint>
  <joint name="bolt_to_comp_bar" type="fixed">
    <origin xyz="-0.1524 0 0"/>
    <parent link="bolt_comp"/>
    <child link="comp_bar"/>
  </joint>
  <creak:closure id="comp_bar_at_clamp" a="comp_bar" b="clamp"/>
  <creak:closure id="al_lower_at_bolt" a="al_lower" b="bolt_al" at_a="0.1524 0 0"/>

  <creak:support ref="clamp" fix="xyz"/>
  <!-- The bars are guided laterally by the bolts: the pin-jointed model moves along x only. -->
  <creak:support ref="bolt_al" fix="yz"/>
</robot>
