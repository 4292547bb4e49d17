//! Writing one run to disk: the time series as CSV and the figures people would rather look at
//! than read: path against reference, tracking errors, voltages and velocities against time (the
//! paper's Figure 6).

use super::{CsvTable, Figure, Panel, ReportError};
use crate::sim::columns::{self as col, Column};
use crate::sim::Record;
use crate::study::RunResult;
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// Writes `<robot>-<plant>.csv` and `<robot>-<plant>-{path,errors,voltages,velocities}` figures
/// (SVG and PNG) into `dir`, and for a race `<robot>-<plant>-along-s` (v, omega and friction use
/// against the progress along the centre line); returns the files written.
pub fn write_run(r: &RunResult, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|e| ReportError::CreateDir {
        path: dir.to_path_buf(),
        source: e,
    })?;
    let rec = &r.record;
    let stem = format!("{}-{}", r.robot, r.plant.name());
    // Every file below is `dir` joined with the stem and a fixed suffix: checking the stem's CSV
    // checks them all.
    let csv = crate::scene::names::join_inside(dir, &format!("{stem}.csv")).map_err(|why| {
        ReportError::Write {
            path: dir.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, why),
        }
    })?;
    csv_table(rec).write(&csv)?;
    let mut files = vec![csv];
    let title = run_title(r);
    let t = &rec.t;
    let path = path_panel(r);
    files.extend(Figure::grid(title.clone(), vec![path], 1).save(dir, &format!("{stem}-path"))?);
    let errors = [col::X_E, col::Y_E, col::THETA_E].map(|c| c.values(rec));
    if let [Some(xe), Some(ye), Some(te)] = errors {
        let line = |title: &str, c: Column, values: Cow<[f64]>| {
            Panel::new(title, "t (s)", c.axis()).line(c.name, t.clone(), values.into_owned())
        };
        let panels = vec![
            line("Longitudinal error", col::X_E, xe),
            line("Lateral error", col::Y_E, ye),
            line("Heading error", col::THETA_E, te),
        ];
        files.extend(
            Figure::grid(title.clone(), panels, 1)
                .with_size(900, 900)
                .save(dir, &format!("{stem}-errors"))?,
        );
    }
    let volts = Panel::new("Armature voltages", "t (s)", "voltage (V)")
        .line(col::E_R.name, t.clone(), rec.e_r.clone())
        .line(col::E_L.name, t.clone(), rec.e_l.clone())
        .line("delta_e = e_r - e_l", t.clone(), col::DELTA_E.series(rec));
    files.extend(
        Figure::grid(title.clone(), vec![volts], 1).save(dir, &format!("{stem}-voltages"))?,
    );
    let vel = vec![
        Panel::new("Speed", "t (s)", col::V.axis())
            .dashed(col::V_C.name, t.clone(), rec.v_c.clone())
            .line(col::V.name, t.clone(), rec.v.clone()),
        Panel::new("Yaw rate", "t (s)", col::OMEGA.axis())
            .dashed(col::OMEGA_C.name, t.clone(), rec.omega_c.clone())
            .line(col::OMEGA.name, t.clone(), rec.omega.clone()),
    ];
    files.extend(
        Figure::grid(title.clone(), vel, 1)
            .with_size(900, 800)
            .save(dir, &format!("{stem}-velocities"))?,
    );
    if let Some(s) = col::MPC_PROGRESS.values(rec) {
        // A race: v, omega and the larger wheel's friction use against the progress along the
        // centre line (the MPC's, updated at its ticks), so that laps and plants line up by place.
        let s = s.into_owned();
        let mut panels = vec![
            Panel::new("Speed along the track", "s (m)", col::V.axis()).line(
                col::V.name,
                s.clone(),
                rec.v.clone(),
            ),
            Panel::new("Yaw rate along the track", "s (m)", col::OMEGA.axis()).line(
                col::OMEGA.name,
                s.clone(),
                rec.omega.clone(),
            ),
        ];
        if rec.friction_use.iter().any(|f| f.is_finite()) {
            panels.push(
                Panel::new("Friction use along the track", "s (m)", "|F| / (mu N)")
                    .line("larger wheel", s, rec.friction_use.clone())
                    .hline(1.0, "the friction cone"),
            );
        }
        files.extend(
            Figure::grid(title, panels, 1)
                .with_size(900, 1000)
                .save(dir, &format!("{stem}-along-s"))?,
        );
    }
    Ok(files)
}

/// The record as a table: every column of [`col::COLUMNS`] the record has, in that order.
fn csv_table(rec: &Record) -> CsvTable {
    let mut table = CsvTable::default();
    for c in col::COLUMNS {
        if let Some(values) = c.values(rec) {
            table.push_column(c.name, values.into_owned());
        }
    }
    table
}

/// A run figure's title: scene, robot, plant, H_p (racing) and outcome.
pub fn run_title(r: &RunResult) -> String {
    let horizon = r
        .mpc_horizon
        .map_or(String::new(), |h| format!(", H_p = {h}"));
    format!(
        "{} — {} on the {} plant{horizon}: {}",
        r.scene,
        r.robot,
        r.plant.name(),
        r.label()
    )
}

/// The path panel: track borders, reference, faint predicted horizons, the driven path on top,
/// and a marker where an unfinished run ended.
fn path_panel(r: &RunResult) -> Panel {
    let rec = &r.record;
    let mut path = Panel::new("Path", "x (m)", "y (m)").equal_aspect();
    for (i, b) in r.borders.iter().enumerate() {
        let label = if i == 0 { "track border" } else { "" };
        let (bx, by): (Vec<f64>, Vec<f64>) = b.iter().copied().unzip();
        path = path
            .series(super::Series::new(label, bx, by, super::SeriesStyle::Dashed).with_color(7));
    }
    if let (Some(xr), Some(yr)) = (col::X_REF.values(rec), col::Y_REF.values(rec)) {
        path = path.dashed("reference", xr.into_owned(), yr.into_owned());
    }
    for (i, h) in r.horizons.iter().enumerate() {
        let label = if i == 0 {
            "MPC predicted horizon (every 1 s)"
        } else {
            ""
        };
        let (hx, hy): (Vec<f64>, Vec<f64>) = h.iter().copied().unzip();
        path =
            path.series(super::Series::new(label, hx, hy, super::SeriesStyle::Faint).with_color(3));
    }
    // The driven path last, on top of the faint predicted horizons, in orange (tab10 1): apart
    // from a tracking reference (the first series, so tab10 0, blue), the horizons (red) and
    // the borders (grey).
    path = path.series(
        super::Series::new(
            "robot",
            rec.x.clone(),
            rec.y.clone(),
            super::SeriesStyle::Line,
        )
        .with_color(1),
    );
    let completed = r.outcome.is_completed();
    if let (false, Some(&x), Some(&y)) = (completed, rec.x.last(), rec.y.last()) {
        path = path.series(
            super::Series::new(
                format!("run ended here ({})", r.label()),
                vec![x],
                vec![y],
                super::SeriesStyle::Points,
            )
            .with_color(3),
        );
    }
    path
}
