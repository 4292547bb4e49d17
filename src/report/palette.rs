//! Colours: the tab10 series palette, a viridis-like colour map and the fixed heatmap colours.

use plotters::style::RGBColor;

/// The ten tab10 colours (matplotlib's default cycle), distinguishable in print and on screen.
pub const TAB10: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Grey used for undefined (NaN) heatmap cells.
pub const UNDEFINED_GREY: RGBColor = RGBColor(190, 190, 190);

/// Colour of the "true" cells of a binary heatmap (a blue).
pub const BINARY_TRUE: RGBColor = RGBColor(66, 146, 198);

/// Colour of the "false" cells of a binary heatmap (an orange, distinct for colour-blind readers).
pub const BINARY_FALSE: RGBColor = RGBColor(253, 174, 97);

/// The tab10 colour with the given index (wrapping around after ten).
pub fn tab10(index: usize) -> RGBColor {
    TAB10[index % TAB10.len()]
}

/// Viridis anchor colours at t = 0, 1/8, ..., 1.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (72, 40, 120),
    (62, 73, 137),
    (49, 104, 142),
    (38, 130, 142),
    (31, 158, 137),
    (53, 183, 121),
    (110, 206, 88),
    (253, 231, 37),
];

/// A viridis-like colour for `t` in [0, 1] (clamped; NaN gives the lowest colour).
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let scaled = t * (VIRIDIS.len() - 1) as f64;
    // `scaled` is in [0, 8], so the cast cannot truncate meaningfully.
    let i = (scaled.floor() as usize).min(VIRIDIS.len() - 2);
    let f = scaled - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
