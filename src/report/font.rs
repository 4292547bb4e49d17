//! The bundled DejaVu Sans font, registered with plotters' `ab_glyph` support, which measures
//! text to lay figures out (the PNG rasteriser loads the same font, `raster.rs`).

use std::sync::OnceLock;

use plotters::style::FontStyle;

use super::error::ReportError;

/// The font family figures name for all their text (the SVG's `font-family`): the bundled font
/// first, so that a browser with DejaVu Sans draws the SVG as the PNG and the layout assume,
/// then the generic family for one without it.
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

/// The bundled DejaVu Sans (`assets/`, Bitstream Vera licence).
pub(crate) const DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

static REGISTERED: OnceLock<bool> = OnceLock::new();

/// Register the bundled font once per process; later calls are free.
pub(crate) fn ensure_font() -> Result<(), ReportError> {
    let ok = REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if *ok {
        Ok(())
    } else {
        Err(ReportError::Font)
    }
}
