//! The seat fixture shared by the seat tests: a solid aluminium strut (L 1 m, d 20 mm,
//! 4 segments, along x) clamped at its tip and moment-connected to the ball node of a seat
//! (axis y) whose socket is held by `mount`.
// Each test crate uses a part of the fixture.
#![allow(dead_code)]

/// The socket clamped to the ground.
pub const CLAMPED_SOCKET: &str = r#"<creak:support ref="socket" fix="xyz" fix_rotation="xyz"/>"#;

/// The socket on a 0.5 m aluminium post along -y (d 20 mm, `segments` segments) clamped at
/// its foot, the socket's translations held and its rotation free: only the post's torsion
/// resists the seat's moment about y.
pub fn torsion_post(segments: usize) -> String {
    format!(
        r#"<link name="foot"/>
  <link name="post">
    <creak:member group="post" frame="true" youngs_modulus="6.9e10" diameter="0.02" cte="2.36e-5" density="2700" length="0.5" segments="{segments}" poisson_ratio="0.33"/>
  </link>
  <joint name="foot_to_post" type="fixed"><parent link="foot"/><child link="post"/></joint>
  <joint name="post_to_socket" type="fixed"><origin xyz="0 0.5 0"/><parent link="post"/><child link="socket"/></joint>
  <creak:support ref="foot" fix="xyz" fix_rotation="xyz"/>
  <creak:support ref="socket" fix="xyz"/>"#
    )
}

/// The fixture with `seat` (a `<creak:friction>`) and the socket held by `mount` (supports,
/// or links and joints holding it).
pub fn strut_in_seat_with(seat: &str, mount: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="seat_strut" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>
  <link name="socket"/>
  <link name="ball"/>
  <link name="strut">
    <creak:member group="strut" frame="true" youngs_modulus="6.9e10" diameter="0.02" cte="2.36e-5" density="2700" length="1" segments="4" poisson_ratio="0.33"/>
  </link>
  <link name="tip"/>
  <joint name="seat" type="continuous">
    <parent link="socket"/><child link="ball"/><axis xyz="0 1 0"/>
    {seat}
  </joint>
  <joint name="ball_to_strut" type="fixed"><parent link="ball"/><child link="strut"/></joint>
  <joint name="strut_to_tip" type="fixed"><origin xyz="1 0 0"/><parent link="strut"/><child link="tip"/></joint>
  {mount}
  <creak:support ref="tip" fix="xyz" fix_rotation="xyz"/>
</robot>
"#
    )
}
