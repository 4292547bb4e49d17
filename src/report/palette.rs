//! Colours: the tab10 series palette and the viridis colour map (both from `colorous`), and the
//! fixed heatmap colours.

use plotters::style::RGBColor;

/// Grey used for undefined (NaN) heatmap cells.
pub const UNDEFINED_GREY: RGBColor = RGBColor(190, 190, 190);

/// Colour of the "true" cells of a binary heatmap (a blue).
pub const BINARY_TRUE: RGBColor = RGBColor(66, 146, 198);

/// Colour of the "false" cells of a binary heatmap (an orange, distinct for colour-blind readers).
pub const BINARY_FALSE: RGBColor = RGBColor(253, 174, 97);

/// A `colorous` colour as a plotters colour.
fn rgb(c: colorous::Color) -> RGBColor {
    RGBColor(c.r, c.g, c.b)
}

/// The tab10 colour (matplotlib's default cycle, d3's category10: distinguishable in print and
/// on screen) with the given index, wrapping around after ten.
pub fn tab10(index: usize) -> RGBColor {
    let colours = &colorous::CATEGORY10;
    rgb(colours[index % colours.len()])
}

/// The viridis colour for `t` in [0, 1] (clamped; NaN gives the lowest colour).
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    rgb(colorous::VIRIDIS.eval_continuous(t))
}
