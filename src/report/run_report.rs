//! Writing one run to disk: the time series as CSV and the figures people would rather look at
//! than read: path against reference, tracking errors, voltages and velocities against time (the
//! paper's Figure 6).

use super::{CsvTable, Figure, Panel, ReportError};
use crate::sim::Record;
use std::path::{Path, PathBuf};

/// What the report of one run shows: its labels, its record and the overlays of its path figure.
#[derive(Clone, Debug)]
pub struct RunView<'a> {
    /// Scene name.
    pub scene: &'a str,
    /// Robot name.
    pub robot: &'a str,
    /// Plant name (`lpv`, `nonlinear`, `physics`).
    pub plant: &'a str,
    /// The time series.
    pub record: &'a Record,
    /// Track borders (polylines, m), empty without a track.
    pub borders: &'a [Vec<(f64, f64)>],
    /// The MPC's prediction horizon H_p (shown in the titles); `None` without an MPC.
    pub mpc_horizon: Option<usize>,
    /// Predicted horizons (polylines, m) to draw on the path, empty without an MPC.
    pub horizons: &'a [Vec<(f64, f64)>],
    /// How the run ended (`completed`, `off_track`, `aborted`, ...), shown in the titles.
    pub outcome: String,
    /// True when the task was done; otherwise the path marks where the run ended.
    pub completed: bool,
}

/// Writes `<robot>-<plant>.csv` and `<robot>-<plant>-{path,errors,voltages,velocities}` figures
/// (SVG and PNG) into `dir`, and for a race `<robot>-<plant>-along-s` (v, omega and friction use
/// against the progress along the centre line); returns the files written.
pub fn write_run(r: &RunView, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|e| ReportError::CreateDir {
        path: dir.to_path_buf(),
        source: e,
    })?;
    let rec = r.record;
    let stem = format!("{}-{}", r.robot, r.plant);
    // Every file below is `dir` joined with the stem and a fixed suffix: checking the stem's CSV
    // checks them all.
    let csv = crate::scene::names::join_inside(dir, &format!("{stem}.csv")).map_err(|why| {
        ReportError::Write {
            path: dir.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, why),
        }
    })?;
    let table = csv_table(rec);
    let delta: Vec<f64> = rec.e_r.iter().zip(&rec.e_l).map(|(a, b)| a - b).collect();
    table.write(&csv)?;
    let mut files = vec![csv];
    let title = run_title(r);
    let t = &rec.t;
    let path = path_panel(r);
    files.extend(Figure::grid(title.clone(), vec![path], 1).save(dir, &format!("{stem}-path"))?);
    if let (Some(xe), Some(ye), Some(te)) =
        (rec.extra("x_e"), rec.extra("y_e"), rec.extra("theta_e"))
    {
        let panels = vec![
            Panel::new("Longitudinal error", "t (s)", "x_e (m)").line(
                "x_e",
                t.clone(),
                xe.to_vec(),
            ),
            Panel::new("Lateral error", "t (s)", "y_e (m)").line("y_e", t.clone(), ye.to_vec()),
            Panel::new("Heading error", "t (s)", "theta_e (rad)").line(
                "theta_e",
                t.clone(),
                te.to_vec(),
            ),
        ];
        files.extend(
            Figure::grid(title.clone(), panels, 1)
                .with_size(900, 900)
                .save(dir, &format!("{stem}-errors"))?,
        );
    }
    let volts = Panel::new("Armature voltages", "t (s)", "voltage (V)")
        .line("e_r", t.clone(), rec.e_r.clone())
        .line("e_l", t.clone(), rec.e_l.clone())
        .line("delta_e = e_r - e_l", t.clone(), delta);
    files.extend(
        Figure::grid(title.clone(), vec![volts], 1).save(dir, &format!("{stem}-voltages"))?,
    );
    let vel = vec![
        Panel::new("Speed", "t (s)", "v (m/s)")
            .dashed("v_c", t.clone(), rec.v_c.clone())
            .line("v", t.clone(), rec.v.clone()),
        Panel::new("Yaw rate", "t (s)", "omega (rad/s)")
            .dashed("omega_c", t.clone(), rec.omega_c.clone())
            .line("omega", t.clone(), rec.omega.clone()),
    ];
    files.extend(
        Figure::grid(title.clone(), vel, 1)
            .with_size(900, 800)
            .save(dir, &format!("{stem}-velocities"))?,
    );
    if let Some(s) = rec.extra("mpc_progress") {
        // A race: v, omega and the larger wheel's friction use against the progress along the
        // centre line (the MPC's, updated at its ticks), so that laps and plants line up by place.
        let s = s.to_vec();
        let mut panels = vec![
            Panel::new("Speed along the track", "s (m)", "v (m/s)").line(
                "v",
                s.clone(),
                rec.v.clone(),
            ),
            Panel::new("Yaw rate along the track", "s (m)", "omega (rad/s)").line(
                "omega",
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

/// The record as a table: the signals, the physics plant's slip columns, the outer-tick marks
/// and the outer loop's telemetry (wall-clock timings left out).
fn csv_table(rec: &Record) -> CsvTable {
    let delta: Vec<f64> = rec.e_r.iter().zip(&rec.e_l).map(|(a, b)| a - b).collect();
    let mut table = CsvTable::new(
        [
            "t", "x", "y", "theta", "v", "omega", "v_c", "omega_c", "e_r", "e_l", "delta_e",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        vec![
            rec.t.clone(),
            rec.x.clone(),
            rec.y.clone(),
            rec.theta.clone(),
            rec.v.clone(),
            rec.omega.clone(),
            rec.v_c.clone(),
            rec.omega_c.clone(),
            rec.e_r.clone(),
            rec.e_l.clone(),
            delta,
        ],
    );
    table.push_column("i_r", rec.i_r.clone());
    table.push_column("i_l", rec.i_l.clone());
    table.push_column("friction_use", rec.friction_use.clone());
    for (name, col) in [
        ("v_meas", &rec.v_meas),
        ("omega_meas", &rec.omega_meas),
        ("lateral_slip", &rec.lateral_slip),
        ("wheel_slip_r", &rec.wheel_slip_r),
        ("wheel_slip_l", &rec.wheel_slip_l),
        ("normal_load_r", &rec.normal_load_r),
        ("normal_load_l", &rec.normal_load_l),
        ("normal_load_caster", &rec.normal_load_caster),
    ] {
        table.push_column(name, col.clone());
    }
    // The battery's columns, only when the robot has one (they are empty otherwise).
    for (name, col) in [
        ("supply_voltage", &rec.supply_voltage),
        ("charge_used_ah", &rec.charge_used_ah),
    ] {
        if !col.is_empty() {
            table.push_column(name, col.clone());
        }
    }
    table.push_column(
        "outer_tick",
        rec.outer_tick
            .iter()
            .map(|&b| f64::from(u8::from(b)))
            .collect(),
    );
    for (name, col) in &rec.extra {
        // Wall-clock timings are measurements of this machine, not of the simulation: they stay
        // out of the CSV so that the same scene writes the same file bit for bit.
        if !name.ends_with("_ms") {
            table.push_column(name.clone(), col.clone());
        }
    }
    table
}

/// A run figure's title: scene, robot, plant, H_p (racing) and outcome.
pub fn run_title(r: &RunView) -> String {
    let horizon = r
        .mpc_horizon
        .map_or(String::new(), |h| format!(", H_p = {h}"));
    format!(
        "{} — {} on the {} plant{horizon}: {}",
        r.scene, r.robot, r.plant, r.outcome
    )
}

/// The path panel: track borders, reference, faint predicted horizons, the driven path on top,
/// and a marker where an unfinished run ended.
fn path_panel(r: &RunView) -> Panel {
    let rec = r.record;
    let mut path = Panel::new("Path", "x (m)", "y (m)").equal_aspect();
    for (i, b) in r.borders.iter().enumerate() {
        let label = if i == 0 { "track border" } else { "" };
        let (bx, by): (Vec<f64>, Vec<f64>) = b.iter().copied().unzip();
        path = path
            .series(super::Series::new(label, bx, by, super::SeriesStyle::Dashed).with_color(7));
    }
    if let (Some(xr), Some(yr)) = (rec.extra("x_ref"), rec.extra("y_ref")) {
        path = path.dashed("reference", xr.to_vec(), yr.to_vec());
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
    if let (false, Some(&x), Some(&y)) = (r.completed, rec.x.last(), rec.y.last()) {
        path = path.series(
            super::Series::new(
                format!("run ended here ({})", r.outcome),
                vec![x],
                vec![y],
                super::SeriesStyle::Points,
            )
            .with_color(3),
        );
    }
    path
}
