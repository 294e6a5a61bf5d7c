//! The viridis colour map and a colour bar beside a chart (heat maps, coloured scatter).

use plotters::coord::Shift;
use plotters::prelude::*;

/// Viridis control points (matplotlib's map sampled at 0, 1/8, ..., 1).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// Viridis colour at `u` in [0, 1] (clamped).
pub(crate) fn viridis(u: f64) -> RGBColor {
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = u * (VIRIDIS.len() - 1) as f64;
    let k = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A vertical viridis colour bar for values `lo..hi` labelled `label`, drawn into `area`.
pub(crate) fn colour_bar(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    lo: f64,
    hi: f64,
    label: &str,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let mut cb = ChartBuilder::on(area)
        .margin(10)
        .margin_top(10)
        .x_label_area_size(50)
        .y_label_area_size(0)
        .right_y_label_area_size(90)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| err(&e))?
        .set_secondary_coord(0.0..1.0, lo..hi);
    let zs = hi - lo;
    let zdigits = (1.0 - zs.log10().floor()).clamp(0.0, 8.0) as usize;
    let zfmt = move |v: &f64| {
        let v = if v.abs() <= 1e-9 * zs { 0.0 } else { *v };
        if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
            format!("{v:.2e}")
        } else {
            format!("{v:.zdigits$}")
        }
    };
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .disable_y_axis()
        .draw()
        .map_err(|e| err(&e))?;
    cb.configure_secondary_axes()
        .y_label_formatter(&zfmt)
        .y_desc(label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| err(&e))?;
    let steps = 120;
    cb.draw_series((0..steps).map(|k| {
        let a = lo + zs * k as f64 / steps as f64;
        let b = lo + zs * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((k as f64 + 0.5) / steps as f64).filled(),
        )
    }))
    .map_err(|e| err(&e))?;
    Ok(())
}
