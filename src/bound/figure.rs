//! The reference lap's figure and CSV: the path coloured by speed on the track, beside its
//! speed along the lap.

use super::ReferenceLap;
use crate::report::{CsvTable, Figure, Panel, ReportError, Series, SeriesStyle};
use crate::track::Track;
use std::path::{Path, PathBuf};

/// Speed bands the path is coloured in (tab10 colours 0..).
pub const SPEED_BANDS: usize = 5;

/// The lap as a table with columns `t,x,y,theta,v,omega` (SI units).
pub fn lap_table(lap: &ReferenceLap) -> CsvTable {
    CsvTable::new(
        ["t", "x", "y", "theta", "v", "omega"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        vec![
            lap.t.clone(),
            lap.x.clone(),
            lap.y.clone(),
            lap.theta.clone(),
            lap.v.clone(),
            lap.omega.clone(),
        ],
    )
}

/// A closed polyline's coordinates with the first point repeated at the end.
fn closed(pts: &[nalgebra::Vector2<f64>]) -> (Vec<f64>, Vec<f64>) {
    let mut x: Vec<f64> = pts.iter().map(|p| p.x).collect();
    let mut y: Vec<f64> = pts.iter().map(|p| p.y).collect();
    x.push(x[0]);
    y.push(y[0]);
    (x, y)
}

/// The figure: the track's borders with the path in [`SPEED_BANDS`] speed bands (each
/// segment in the band of its mean speed; NaN breaks the line between runs of a band), and
/// speed against time with v_max.
pub fn lap_figure(track: &Track, lap: &ReferenceLap, v_max: f64, title: &str) -> Figure {
    let (lx, ly) = closed(track.left_border());
    let (rx, ry) = closed(track.right_border());
    let mut map = Panel::new("path coloured by speed", "x [m]", "y [m]")
        .equal_aspect()
        .series(Series::new("left border", lx, ly, SeriesStyle::Line).with_color(7))
        .series(Series::new("", rx, ry, SeriesStyle::Line).with_color(7));
    let lo = lap.v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = lap.v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = ((hi - lo) / SPEED_BANDS as f64).max(1e-9);
    let band = |v: f64| (((v - lo) / width) as usize).min(SPEED_BANDS - 1);
    for k in 0..SPEED_BANDS {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for i in 0..lap.x.len() - 1 {
            if band(0.5 * (lap.v[i] + lap.v[i + 1])) == k {
                x.extend([lap.x[i], lap.x[i + 1], f64::NAN]);
                y.extend([lap.y[i], lap.y[i + 1], f64::NAN]);
            }
        }
        let label = format!(
            "{:.2}-{:.2} m/s",
            lo + width * k as f64,
            lo + width * (k + 1) as f64
        );
        map = map.series(Series::new(label, x, y, SeriesStyle::Line).with_color(k));
    }
    let speed = Panel::new("speed along the lap", "time [s]", "speed [m/s]")
        .line("v", lap.t.clone(), lap.v.clone())
        .hline(v_max, "v_max");
    Figure::grid(title, vec![map, speed], 2).with_size(1400, 650)
}

/// Writes `<dir>/<robot>-reference-lap.csv` and the figure `<dir>/<robot>-reference-lap.svg`
/// (and `.png`); returns the paths written.
pub fn write_lap(
    dir: &Path,
    robot: &str,
    track: &Track,
    lap: &ReferenceLap,
    v_max: f64,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::CreateDir {
        path: dir.to_path_buf(),
        source,
    })?;
    let stem = format!("{robot}-reference-lap");
    let csv = dir.join(format!("{stem}.csv"));
    lap_table(lap).write(&csv)?;
    let title = format!(
        "{robot}: reference lap {:.3} s on {}",
        lap.time,
        track.name()
    );
    let mut paths = vec![csv];
    paths.extend(lap_figure(track, lap, v_max, &title).save(dir, &stem)?);
    Ok(paths)
}
