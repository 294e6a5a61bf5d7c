//! The font every figure is drawn with: Liberation Sans Regular (SIL Open Font License
//! 1.1, `assets/fonts/OFL.txt`), bundled in the crate and registered with plotters'
//! ab_glyph text backend, so a figure renders with the same glyphs on every machine and
//! no system font (nor fontconfig) is looked up.

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

/// The bundled TrueType font.
pub const FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/LiberationSans-Regular.ttf");

/// The font families the figures name (every one maps to the bundled font).
const FAMILIES: [&str; 3] = ["sans-serif", "serif", "monospace"];

/// Register the bundled font under every family the figures use (once per process).
/// Returns `false` when the font could not be parsed (the figures then fail with a
/// [`super::PlotError::Backend`] naming the font).
pub(crate) fn ensure_font() -> bool {
    static DONE: OnceLock<bool> = OnceLock::new();
    *DONE.get_or_init(|| {
        FAMILIES
            .iter()
            .all(|f| register_font(f, FontStyle::Normal, FONT_TTF).is_ok())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_bundled_font_registers() {
        assert!(super::ensure_font());
        assert!(super::ensure_font());
    }
}
