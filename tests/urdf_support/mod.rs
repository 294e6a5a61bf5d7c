//! The small friction-joint structure the URDF error tests mutate, and where a text sits.
#![allow(dead_code)]

pub const BASE: &str = r#"<?xml version="1.0"?>
<robot name="t" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15"/>
  <link name="ground"/>
  <link name="bar1">
    <creak:member group="g" youngs_modulus="1e10" area="1e-4" cte="1e-5" density="100" length="1"/>
  </link>
  <link name="pin"><creak:fitting mass="1"/></link>
  <link name="slider"><creak:fitting mass="1"/></link>
  <link name="bar2">
    <creak:member group="g" youngs_modulus="1e10" area="1e-4" cte="0" density="100"/>
  </link>
  <joint name="j1" type="fixed"><parent link="ground"/><child link="bar1"/></joint>
  <joint name="j2" type="fixed"><origin xyz="1 0 0"/><parent link="bar1"/><child link="pin"/></joint>
  <joint name="fj" type="prismatic">
    <parent link="pin"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-0.01" upper="0.01" effort="10" velocity="1"/>
    <creak:friction static_force="10" kinetic_ratio="0.8"/>
  </joint>
  <joint name="j3" type="fixed"><origin xyz="-1 0 0"/><parent link="slider"/><child link="bar2"/></joint>
  <creak:closure id="c" a="bar2" b="ground"/>
  <creak:support ref="ground" fix="xyz"/>
  <creak:support ref="pin" fix="yz"/>
</robot>
"#;

/// 1-based (line, column) of the `nth` occurrence of `needle`, plus `offset` characters.
pub fn pos(text: &str, needle: &str, nth: usize, offset: usize) -> (u32, u32) {
    let mut start = 0;
    let mut at = 0;
    for _ in 0..=nth {
        at = start
            + text[start..]
                .find(needle)
                .unwrap_or_else(|| panic!("`{needle}` not in text"));
        start = at + 1;
    }
    let at = at + offset;
    let line = text[..at].matches('\n').count() as u32 + 1;
    let col = text[..at].chars().rev().take_while(|&c| c != '\n').count() as u32 + 1;
    (line, col)
}
