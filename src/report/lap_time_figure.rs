//! Lap time against the prediction horizon (the paper's Figure 10, right): every horizon asked
//! for is on the axis; finished laps are drawn with markers. The horizons without a finished lap
//! are drawn apart, in a band below the fastest lap beyond a reference line labelled "no lap", and
//! named in the legend with how and where (arc length along the centre line) each race ended.

use super::{Figure, Panel, ReportError};
use crate::plant::PlantKind;
use crate::study::racing::RacingRow;
use std::path::{Path, PathBuf};

/// The panel for one plant's racing rows over `horizons`.
pub fn lap_time_panel(plant: PlantKind, rows: &[RacingRow], horizons: &[usize]) -> Panel {
    let lap = |robot: &str, h: usize| {
        rows.iter()
            .find(|r| r.robot == robot && r.horizon == h)
            .and_then(|r| r.result.metrics.racing().map(|m| m.lap_time_s))
            .filter(|t| t.is_finite())
    };
    let robots = ["P1", "P2"];
    let finished: Vec<f64> = robots
        .iter()
        .flat_map(|r| horizons.iter().filter_map(move |&h| lap(r, h)))
        .collect();
    let slowest = finished.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let fastest = finished.iter().copied().fold(f64::INFINITY, f64::min);
    // The "no lap" band sits below the fastest lap by a tenth of the laps' spread (at least
    // 1 s), its dividing line halfway; the range leaves the top 40 % for the legend.
    let (band, divide, lo, hi, gap) = if slowest.is_finite() {
        let gap = (0.1 * (slowest - fastest)).max(1.0);
        let (band, lo) = (fastest - 2.0 * gap, fastest - 3.0 * gap);
        (band, fastest - gap, lo, slowest + 0.7 * (slowest - lo), gap)
    } else {
        (1.0, 2.0, 0.0, 5.0, 1.0)
    };
    let (h_lo, h_hi) = horizons
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
            (a.min(h as f64), b.max(h as f64))
        });
    let mut panel = Panel::new(
        format!("Lap time against horizon ({} plant)", plant.name()),
        "prediction horizon H_p",
        "lap time (s)",
    )
    .x_range(h_lo - 1.0, h_hi + 1.0)
    .y_range(lo, hi);
    let any_missing = robots
        .iter()
        .any(|r| horizons.iter().any(|&h| lap(r, h).is_none()));
    if any_missing {
        panel = panel.hline(
            divide,
            "no lap: the runs below this line ended without a lap",
        );
    }
    for robot in robots {
        let (x, y): (Vec<f64>, Vec<f64>) = horizons
            .iter()
            .filter_map(|&h| lap(robot, h).map(|t| (h as f64, t)))
            .unzip();
        let missing: Vec<usize> = horizons
            .iter()
            .copied()
            .filter(|&h| lap(robot, h).is_none())
            .collect();
        if robot == "P2" {
            panel = panel.dashed(format!("{robot} (dashed)"), x.clone(), y.clone());
        } else {
            panel = panel.line(robot, x.clone(), y.clone());
        }
        panel = panel.points(format!("{robot} finished laps"), x, y);
        if !missing.is_empty() {
            let list: Vec<String> = missing
                .iter()
                .map(|&h| {
                    let end = rows
                        .iter()
                        .find(|r| r.robot == robot && r.horizon == h)
                        .map(|r| crate::study::racing::end_text(&r.result))
                        .unwrap_or_else(|| "not run".into());
                    format!("H_p {h}: {end}")
                })
                .collect();
            panel = panel.points(
                format!("{robot} no lap: {}", list.join("; ")),
                missing.iter().map(|&h| h as f64).collect::<Vec<f64>>(),
                // P2's markers half a step lower, so that the two robots' do not overlap.
                vec![
                    if robot == "P2" {
                        band - 0.5 * gap
                    } else {
                        band
                    };
                    missing.len()
                ],
            );
        }
    }
    panel
}

/// Saves `lap-time-vs-horizon-<plant>` (SVG and PNG) into `dir`.
pub fn lap_time_figure(
    plant: PlantKind,
    rows: &[RacingRow],
    horizons: &[usize],
    dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    Figure::single(lap_time_panel(plant, rows, horizons))
        .save(dir, &format!("lap-time-vs-horizon-{}", plant.name()))
}
