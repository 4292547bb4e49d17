//! Lap time against the prediction horizon (the paper's Figure 10, right): every horizon asked
//! for is on the axis; finished laps are drawn with markers, the horizons without a finished lap
//! are marked on the lower edge and named in the legend.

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
    let floor = finished.iter().copied().fold(f64::INFINITY, f64::min);
    let floor = if floor.is_finite() { 0.95 * floor } else { 0.0 };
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
    .x_range(h_lo - 1.0, h_hi + 1.0);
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
            let list: Vec<String> = missing.iter().map(|h| h.to_string()).collect();
            panel = panel.points(
                format!("{robot}: no finished lap at H_p = {}", list.join(", ")),
                missing.iter().map(|&h| h as f64).collect::<Vec<f64>>(),
                vec![floor; missing.len()],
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
