//! Where the variable attributes of a structure file are: the `creak:` elements a
//! parameter path can select, with the byte ranges of their attribute values.

use std::ops::Range;

use crate::urdf::NAMESPACE;

/// The kind of `creak:` element a parameter path selects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UrdfKind {
    /// `creak:friction` (path prefix `joints`, named by its joint).
    Friction,
    /// `creak:member` (prefix `members`, named by its link).
    Member,
    /// `creak:cable` (prefix `members`, named by its link).
    Cable,
    /// `creak:fitting` (prefix `fittings`, named by its link).
    Fitting,
    /// `creak:thermal` (prefix `thermal`, named by its link).
    Thermal,
    /// `creak:structure` (path `structure.t_ref`).
    Structure,
}

impl UrdfKind {
    /// The attributes a sweep may vary, with their units.
    pub(crate) fn attributes(self) -> &'static [(&'static str, &'static str)] {
        match self {
            UrdfKind::Friction => &[
                ("static_force", "N"),
                ("kinetic_force", "N"),
                ("kinetic_ratio", "1"),
                ("mu_static", "1"),
                ("mu_kinetic", "1"),
                ("normal_load", "N"),
                ("tangential_stiffness", "N/m"),
                ("initial_offset", "m"),
            ],
            UrdfKind::Member => &[
                ("youngs_modulus", "Pa"),
                ("area", "m^2"),
                ("diameter", "m"),
                ("cte", "1/K"),
                ("density", "kg/m^3"),
                ("second_moment", "m^4"),
                ("end_fixity", "1"),
            ],
            UrdfKind::Cable => &[
                ("youngs_modulus", "Pa"),
                ("area", "m^2"),
                ("diameter", "m"),
                ("cte", "1/K"),
                ("density", "kg/m^3"),
                ("pretension", "N"),
                ("rest_length", "m"),
            ],
            UrdfKind::Fitting => &[("mass", "kg")],
            UrdfKind::Thermal => &[
                ("specific_heat", "J/(kg K)"),
                ("conductivity", "W/(m K)"),
                ("transverse_conductivity", "W/(m K)"),
                ("absorptivity", "1"),
                ("emissivity", "1"),
                ("diameter", "m"),
                ("surface_area", "m^2"),
                ("projected_area", "m^2"),
                ("mass", "kg"),
            ],
            UrdfKind::Structure => &[("t_ref", "K")],
        }
    }

    /// The unit of `attribute` on this kind, if it may be varied.
    pub(crate) fn unit(self, attribute: &str) -> Option<&'static str> {
        self.attributes()
            .iter()
            .find(|(a, _)| *a == attribute)
            .map(|&(_, u)| u)
    }
}

/// One attribute as written in the file.
#[derive(Clone, Debug)]
pub(crate) struct UrdfAttribute {
    pub name: String,
    /// Byte range of the value (inside the quotes).
    pub value: Range<usize>,
    pub text: String,
}

/// One selectable `creak:` element.
#[derive(Clone, Debug)]
pub(crate) struct UrdfItem {
    pub kind: UrdfKind,
    /// The joint (friction) or link name; `structure` for `creak:structure`.
    pub name: String,
    /// The group (members, cables, fittings; a thermal slot takes its link's).
    pub group: Option<String>,
    /// Byte offset just after the element's name, where a new attribute goes.
    pub insert_at: usize,
    /// First and last line of the element (1-based).
    pub lines: (u32, u32),
    pub attributes: Vec<UrdfAttribute>,
}

impl UrdfItem {
    /// The attribute `name`, if the element states it.
    pub(crate) fn attribute(&self, name: &str) -> Option<&UrdfAttribute> {
        self.attributes.iter().find(|a| a.name == name)
    }
}

/// The selectable elements of a structure file, in file order. `Err` is the XML parser's
/// message (the structure loader reports it properly; this runs after it).
pub(crate) fn index(text: &str) -> Result<Vec<UrdfItem>, String> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, opts).map_err(|e| e.to_string())?;
    let mut items = Vec::new();
    for node in doc.descendants().filter(|n| n.is_element()) {
        let tag = node.tag_name();
        if tag.namespace() != Some(NAMESPACE) {
            continue;
        }
        let kind = match tag.name() {
            "friction" => UrdfKind::Friction,
            "member" => UrdfKind::Member,
            "cable" => UrdfKind::Cable,
            "fitting" => UrdfKind::Fitting,
            "thermal" => UrdfKind::Thermal,
            "structure" => UrdfKind::Structure,
            _ => continue,
        };
        let parent = node.parent_element();
        let name = match kind {
            UrdfKind::Structure => "structure".to_string(),
            _ => parent
                .and_then(|p| p.attribute("name"))
                .unwrap_or_default()
                .to_string(),
        };
        let group = match kind {
            UrdfKind::Cable => Some(node.attribute("group").unwrap_or("cable").to_string()),
            UrdfKind::Member | UrdfKind::Fitting => node.attribute("group").map(str::to_string),
            UrdfKind::Thermal => parent.and_then(link_group),
            _ => None,
        };
        let range = node.range();
        let name_len = text[range.start + 1..]
            .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
            .unwrap_or(0);
        let attributes = node
            .attributes()
            .filter(|a| a.namespace().is_none())
            .map(|a| UrdfAttribute {
                name: a.name().to_string(),
                value: a.range_value(),
                text: a.value().to_string(),
            })
            .collect();
        items.push(UrdfItem {
            kind,
            name,
            group,
            insert_at: range.start + 1 + name_len,
            lines: (
                doc.text_pos_at(range.start).row,
                doc.text_pos_at(range.end).row,
            ),
            attributes,
        });
    }
    Ok(items)
}

/// The group of the member, cable or fitting element on `link`.
fn link_group(link: roxmltree::Node<'_, '_>) -> Option<String> {
    link.children()
        .filter(|c| c.is_element() && c.tag_name().namespace() == Some(NAMESPACE))
        .find_map(|c| match c.tag_name().name() {
            "member" | "fitting" => c.attribute("group").map(str::to_string),
            "cable" => Some(c.attribute("group").unwrap_or("cable").to_string()),
            _ => None,
        })
}
