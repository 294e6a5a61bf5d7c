//! The sensor elements of a link: `<creak:accelerometer>`, `<creak:displacement_gauge>`,
//! `<creak:strain_gauge>`, `<creak:thermocouple>`.

use roxmltree::Node as XNode;

use crate::structure::{SensorKind, SensorSpec};
use crate::urdf::source::{Source, R};
use crate::urdf::LoadErrorKind;

const POINT_SENSOR_ATTRS: &[&str] = &[
    "name",
    "direction",
    "at",
    "band",
    "filter_order",
    "noise_rms",
];
const SCALAR_SENSOR_ATTRS: &[&str] = &["name", "band", "filter_order", "noise_rms"];

/// Read a sensor element of link `link`. Its fields and its placement are checked by the
/// builder (`Structure::resolve_sensor`).
pub(in crate::urdf) fn sensor(src: &Source<'_, '_>, c: XNode<'_, '_>, link: &str) -> R<SensorSpec> {
    let tag = c.tag_name().name();
    let point = matches!(tag, "accelerometer" | "displacement_gauge");
    src.check_attrs(
        c,
        if point {
            POINT_SENSOR_ATTRS
        } else {
            SCALAR_SENSOR_ATTRS
        },
    )?;
    let name = src.name(c, "name")?.to_string();
    let (at, direction) = if point {
        let direction = src
            .opt_array::<3>(c, "direction", "three finite numbers")?
            .ok_or_else(|| src.missing(c, "direction"))?;
        (src.opt_f64(c, "at")?, Some(direction))
    } else {
        (None, None)
    };
    // `tag` is one of the four sensor elements (the link reader sorts them out).
    let Some(kind) = SensorKind::from_keyword(tag, link.to_string(), at, direction) else {
        return Err(src.node_err(
            c,
            LoadErrorKind::UnexpectedElement {
                name: tag.to_string(),
                context: "not a sensor element".into(),
            },
        ));
    };
    let band = src.opt_array::<2>(
        c,
        "band",
        "two finite numbers `low high` (Hz; low 0 for a low-pass)",
    )?;
    let filter_order = src.opt_parse::<usize>(c, "filter_order", "a positive integer")?;
    Ok(SensorSpec {
        name,
        kind,
        band,
        filter_order,
        noise_rms: src.opt_f64(c, "noise_rms")?.unwrap_or(0.0),
    })
}
