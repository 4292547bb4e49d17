//! Axis ranges: finite data extents, padding, equal aspect and tick-label formatting.

/// Largest magnitude drawn on an axis: larger values are skipped like non-finite ones (plotters'
/// tick arithmetic overflows on spans near `f64::MAX`).
pub const AXIS_MAX_ABS: f64 = 1e100;

/// Smallest positive value drawn on a logarithmic axis; smaller values are skipped.
pub const LOG_AXIS_MIN: f64 = 1e-100;

/// Whether `v` can be placed on a linear axis.
pub fn on_linear_axis(v: f64) -> bool {
    v.is_finite() && v.abs() <= AXIS_MAX_ABS
}

/// Whether `v` can be placed on a logarithmic axis.
pub fn on_log_axis(v: f64) -> bool {
    (LOG_AXIS_MIN..=AXIS_MAX_ABS).contains(&v)
}

/// The (min, max) of the finite values, or `None` when there are none.
pub fn finite_extent<I: IntoIterator<Item = f64>>(values: I) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Widen `(lo, hi)` by `frac` of its span on each side; a (nearly) zero-width range, narrower
/// than 1e-12 of its magnitude, is widened to a visible one (±10 % of the value, or ±1 around
/// zero).
pub fn pad_range((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 1e-12 * lo.abs().max(hi.abs()) && span.is_finite() {
        (lo - frac * span, hi + frac * span)
    } else {
        let half = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        (lo - half, hi + half)
    }
}

/// Widen a positive range `(lo, hi)` for a logarithmic axis: by `frac` of its span in decades on
/// each side, or by half a decade each side when it has zero width.
pub fn pad_log_range((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let (a, b) = (lo.log10(), hi.log10());
    let span = b - a;
    let (a, b) = if span > 0.0 && span.is_finite() {
        (a - frac * span, b + frac * span)
    } else {
        (a - 0.5, b + 0.5)
    };
    (10f64.powf(a), 10f64.powf(b))
}

/// Expand the x or the y range (keeping its centre) so that one data unit covers the same number
/// of pixels on both axes of a plotting area `width_px` x `height_px`: afterwards
/// `(x1 - x0) / width_px == (y1 - y0) / height_px`. Neither range ever shrinks, so all data stays
/// visible. A zero-size plotting area or a degenerate pair of ranges is returned unchanged.
pub fn equal_aspect_ranges(
    x: (f64, f64),
    y: (f64, f64),
    width_px: u32,
    height_px: u32,
) -> ((f64, f64), (f64, f64)) {
    if width_px == 0 || height_px == 0 {
        return (x, y);
    }
    let (w, h) = (f64::from(width_px), f64::from(height_px));
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    if !(per_px > 0.0 && per_px.is_finite()) {
        return (x, y);
    }
    let (cx, cy) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
    let (hx, hy) = (0.5 * per_px * w, 0.5 * per_px * h);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

/// Format a tick value compactly for an axis spanning `span`: values within `span * 1e-9` of
/// zero print as `0`; the number of digits follows the tick spacing (about `span / 5`, at most
/// 10 digits); very large or small magnitudes use scientific notation; trailing zeros are
/// dropped.
pub(crate) fn format_tick(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let a = v.abs();
    let span = span.abs();
    if a <= span * 1e-9 || a == 0.0 {
        return "0".to_string();
    }
    let step = if span > 0.0 && span.is_finite() {
        span / 5.0
    } else {
        a
    };
    if !(1e-3..1e5).contains(&a) {
        let digits = ((a / step).log10().ceil() + 1.0).clamp(2.0, 10.0) as usize;
        let s = format!("{v:.digits$e}");
        match s.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{}", trim_zeros(mantissa), exp),
            None => s,
        }
    } else {
        let decimals = ((-step.log10()).ceil() + 1.0).clamp(0.0, 10.0) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    }
}

/// Format a tick value of a logarithmic axis with three significant digits (scientific
/// notation outside [1e-3, 1e5)), trailing zeros dropped.
pub(crate) fn format_log_tick(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return format_tick(v, 1.0);
    }
    if (1e-3..1e5).contains(&v) {
        let decimals = (2.0 - v.log10().floor()).clamp(0.0, 10.0) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{}", trim_zeros(mantissa), exp),
            None => s,
        }
    }
}

/// Strip trailing zeros (and a then-trailing decimal point) from a decimal number.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_compact() {
        assert_eq!(format_tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(format_tick(5.5e-17, 1.0), "0");
        assert_eq!(format_tick(100.0, 1.0), "100");
        assert_eq!(format_tick(1e-4, 1e-3), "1e-4");
        assert_eq!(format_tick(2.5e6, 1e7), "2.5e6");
        assert_eq!(format_tick(1e6, 1e6), "1e6");
        assert_eq!(format_tick(1.25, 1.0), "1.25");
        assert_eq!(format_tick(1.0005, 0.001), "1.0005");
        assert_eq!(format_tick(100_000.5, 2.0), "1.000005e5");
        assert_eq!(pad_range((1.0, 1.0 + 1e-15), 0.0), (0.9, 1.1 + 1e-15));
    }

    #[test]
    fn log_ticks_keep_small_decades() {
        assert_eq!(format_log_tick(0.1), "0.1");
        assert_eq!(format_log_tick(0.001), "0.001");
        assert_eq!(format_log_tick(100.0), "100");
        assert_eq!(format_log_tick(2e-7), "2e-7");
        assert_eq!(format_log_tick(3e6), "3e6");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(pad_range((0.0, 0.0), 0.05), (-1.0, 1.0));
        assert_eq!(pad_range((0.0, 10.0), 0.1), (-1.0, 11.0));
    }
}
