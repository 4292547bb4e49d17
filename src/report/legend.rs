//! Where a panel's legend goes: the corner of the plotting area it hides the least data in.

use plotters::prelude::SeriesLabelPosition;

use super::clip::Window;
use super::figure::SeriesStyle;
use super::render::Prepared;

/// Pick the corner where the legend covers the fewest data samples (upper right on ties).
pub(crate) fn legend_corner(
    prepared: &[Prepared],
    win: &Window,
    log_x: bool,
    plot_px: (u32, u32),
) -> SeriesLabelPosition {
    let labelled: Vec<&Prepared> = prepared.iter().filter(|s| !s.label.is_empty()).collect();
    let longest = labelled
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    // Legend box estimate in pixels (glyph + text + padding, one row per entry) plus margin.
    let box_w = 50.0 + 8.5 * longest as f64 + 10.0;
    let box_h = 14.0 + 20.0 * labelled.len() as f64 + 10.0;
    let (pw, ph) = (f64::from(plot_px.0.max(1)), f64::from(plot_px.1.max(1)));
    let (bw, bh) = (box_w / pw, box_h / ph);

    let norm = |(x, y): (f64, f64)| {
        let ax = if log_x { x.log10() } else { x };
        (
            (ax - win.x0) / (win.x1 - win.x0),
            (y - win.y0) / (win.y1 - win.y0),
        )
    };
    let mut samples: Vec<(f64, f64)> = Vec::new();
    for s in prepared {
        for piece in &s.pieces {
            let pts: Vec<(f64, f64)> = piece.iter().map(|&p| norm(p)).collect();
            samples.extend(pts.iter().copied());
            if s.style != SeriesStyle::Points {
                for pair in pts.windows(2) {
                    let (a, b) = (pair[0], pair[1]);
                    let len = (b.0 - a.0).hypot(b.1 - a.1);
                    let steps = (len / 0.02).ceil().min(100.0) as usize;
                    for k in 1..steps {
                        let t = k as f64 / steps as f64;
                        samples.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                    }
                }
            }
        }
    }
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (pos, right, upper) in corners {
        let count = samples
            .iter()
            .filter(|&&(u, v)| {
                let in_x = if right { u >= 1.0 - bw } else { u <= bw };
                let in_y = if upper { v >= 1.0 - bh } else { v <= bh };
                in_x && in_y
            })
            .count();
        if count < best.1 {
            best = (pos, count);
        }
    }
    best.0
}
