//! `diffdrive study tracking|racing [--plant ...] [--out DIR] [--scenes DIR]`.

use super::{CliError, PlantChoice};
use crate::plant::PlantKind;
use crate::report::json::to_json;
use crate::report::{write_json_value, Figure, Panel};
use crate::study::metrics::unit as metric_unit;
use crate::study::study_summary::{
    RacingRunRow, RacingSummary, TrackingRunRow, TrackingSummary, VerdictRow,
};
use crate::study::tracking::{
    curvatures, metric as tracking_metric, run_tracking_study, verdicts, Getter, DESIGNS, TABLE,
};
use std::path::{Path, PathBuf};

/// The studies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Which {
    /// Trajectory tracking (claims C12, C13): P1 with D-I and P2 with D-II on the six bundled
    /// tracking scenes.
    Tracking,
    /// Racing (claims C14, C15): both bundled race scenes at every horizon of `--horizons`.
    Racing,
    /// Real-robot effects: P1 and P2 with the c.g. across the paper's range, with the effects
    /// off, realistic and doubled, and the compute delay that loses the lap (default plants:
    /// physics and lpv).
    Effects,
}

/// Arguments of `study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Which study.
    #[arg(value_enum)]
    pub which: Which,
    /// Which plant (default: all three for `tracking`, lpv for `racing`; every choice works
    /// for both).
    #[arg(long, value_enum)]
    pub plant: Option<PlantChoice>,
    /// Output directory for the study's JSON, text, figures and runs (default
    /// out/study-<which>); created once the runs are done.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Folder of the bundled scenes (default scenes/tracking or scenes/racing, or the crate's
    /// own copy).
    #[arg(long)]
    pub scenes: Option<PathBuf>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Horizons of the racing study: `10..25` (every one) or a list `10,15,20,25` (the default).
    #[arg(long)]
    pub horizons: Option<String>,
    /// Run the robots without back-EMF (k_b = 0, damping kept): the variant under which the
    /// paper's stability numbers hold.
    #[arg(long)]
    pub no_back_emf: bool,
    /// The racing study's MPC: `recommended` (the bundled race scenes) or `paper` (their
    /// `-paper` copies, the paper's QP).
    #[arg(long, value_enum, default_value = "recommended")]
    pub mpc: crate::study::racing::RaceFormulation,
}

/// The bundled scene folder `sub` (relative to the working directory, else the crate's).
pub fn bundled(sub: &str) -> PathBuf {
    local_or_crate(&Path::new("scenes").join(sub))
}

/// The bundled `scenes/` folder (relative to the working directory, else the crate's).
pub fn bundled_root() -> PathBuf {
    local_or_crate(Path::new("scenes"))
}

/// The folder `rel` under the working directory when it is one, else under the crate.
fn local_or_crate(rel: &Path) -> PathBuf {
    if rel.is_dir() {
        rel.to_path_buf()
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
    }
}

/// Runs the command.
pub fn run(a: StudyArgs) -> Result<(), CliError> {
    match a.which {
        Which::Tracking => tracking(a),
        Which::Racing => racing(a),
        Which::Effects => super::study_effects::effects(a.plant, a.out, a.scenes, a.json),
    }
}

fn tracking(a: StudyArgs) -> Result<(), CliError> {
    let plants = match a.plant {
        None => PlantKind::ALL.to_vec(),
        s => PlantChoice::resolve(s, PlantKind::Physics),
    };
    let dir = a.scenes.clone().unwrap_or_else(|| bundled("tracking"));
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/study-tracking"));
    let pb = super::runs_bar(6 * plants.len(), "tracking study", a.json);
    let results = run_tracking_study(&dir, &plants, a.no_back_emf, || pb.inc(1))?;
    pb.finish_and_clear();
    create_dir(&out)?;
    let mut summary = TrackingSummary::default();
    let mut text = String::new();
    for (plant, rows) in &results {
        text.push_str(&format!("\n== plant: {} ==\n", plant.name()));
        text.push_str(&format!("{:<8} {:<8}", "design", "kappa"));
        for (m, _) in &TABLE {
            text.push_str(&format!(" {:>22}", m));
        }
        text.push_str("  outcome\n");
        text.push_str(&format!("{:<8} {:<8}", "", "(rad/m)"));
        for (m, _) in &TABLE {
            text.push_str(&format!(" {:>22}", format!("({})", metric_unit(m))));
        }
        text.push('\n');
        for r in rows {
            text.push_str(&format!("{:<8} {:<8.4}", r.design, r.curvature));
            for (_, get) in &TABLE {
                let v = r.result.metrics.tracking().map_or(f64::NAN, get);
                text.push_str(&format!(" {v:>22.5}"));
            }
            text.push_str(&format!("  {}\n", r.result.label()));
            summary.rows.push(TrackingRunRow::new(*plant, r));
        }
        for v in verdicts(*plant, rows) {
            text.push_str(&format!(
                "{} on {}: {}\n",
                v.claim,
                plant.name(),
                v.verdict.label()
            ));
            for reason in &v.reasons {
                text.push_str(&format!("    {reason}\n"));
            }
            summary
                .verdicts
                .push(VerdictRow::new(v.claim, *plant, v.verdict, &v.reasons));
        }
        tracking_figure(*plant, rows, &out)?;
        for r in rows {
            crate::report::run_report::write_run(&r.result, &out.join(&r.result.scene))?;
        }
    }
    finish(&out, "tracking", &to_json(&summary), &text, a.json)
}

/// Creates the output folder (once there is something to write into it).
pub(super) fn create_dir(out: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))
}

/// Writes a study's `<stem>.json` and `<stem>.txt` into `out`, then prints the JSON or the text.
pub(super) fn finish(
    out: &Path,
    stem: &str,
    obj: &serde_json::Value,
    text: &str,
    json: bool,
) -> Result<(), CliError> {
    write_json_value(&out.join(format!("{stem}.json")), obj)?;
    let txt = out.join(format!("{stem}.txt"));
    std::fs::write(&txt, text)
        .map_err(|e| CliError::Runtime(format!("cannot write {}: {e}", txt.display())))?;
    if json {
        println!("{obj}");
    } else {
        print!("{text}");
        println!("\nwrote {}", out.display());
    }
    Ok(())
}

/// Parses `--horizons`: `a..b` (inclusive) or a comma list; each between 1 and 200.
pub fn parse_horizons(arg: Option<&str>) -> Result<Vec<usize>, CliError> {
    let bad = |why: String| CliError::Input(format!("--horizons: {why}"));
    let list: Vec<usize> = match arg {
        None => vec![10, 15, 20, 25],
        Some(s) if s.contains("..") => {
            let (a, b) = s.split_once("..").unwrap_or((s, s));
            let a: usize = a
                .trim()
                .parse()
                .map_err(|_| bad(format!("cannot read `{s}`")))?;
            let b: usize = b
                .trim()
                .parse()
                .map_err(|_| bad(format!("cannot read `{s}`")))?;
            if a > b {
                return Err(bad(format!("empty range `{s}`")));
            }
            (a..=b).collect()
        }
        Some(s) => s
            .split(',')
            .map(|x| {
                x.trim()
                    .parse::<usize>()
                    .map_err(|_| bad(format!("cannot read `{x}`")))
            })
            .collect::<Result<_, _>>()?,
    };
    if let Some(h) = list
        .iter()
        .find(|&&h| h == 0 || h > crate::scene::schema::MAX_HORIZON)
    {
        return Err(bad(format!(
            "{h} is not between 1 and {}",
            crate::scene::schema::MAX_HORIZON
        )));
    }
    Ok(list)
}

/// The C12/C13 metrics against curvature for both designs, on one plant.
fn tracking_figure(
    plant: PlantKind,
    rows: &[crate::study::tracking::TrackingRow],
    out: &Path,
) -> Result<(), CliError> {
    let ks = curvatures(rows);
    let mut panels = Vec::new();
    let figure: [(&str, &str, Getter); 4] = [
        ("max_abs_y_error", "m", |m| m.max_abs_y_error),
        ("max_abs_heading_error", "rad", |m| m.max_abs_heading_error),
        ("max_abs_delta_voltage", "V", |m| {
            m.common.max_abs_delta_voltage
        }),
        ("omega_overshoot", "%", |m| m.omega_overshoot),
    ];
    for (m, unit, get) in figure {
        let mut p = Panel::new(m, "corner curvature (rad/m)", format!("{m} ({unit})"));
        for &(_, design, _) in &DESIGNS {
            let ys: Vec<f64> = ks
                .iter()
                .map(|&k| tracking_metric(rows, design, k, get))
                .collect();
            p = p.series(crate::report::Series::new(
                design,
                ks.clone(),
                ys,
                crate::report::SeriesStyle::LineMarkers,
            ));
        }
        panels.push(p);
    }
    Figure::grid(
        format!(
            "Tracking study on the {} plant (P1 D-I vs P2 D-II): {}",
            plant.name(),
            outcome_counts(rows.iter().map(|r| r.result.label()))
        ),
        panels,
        2,
    )
    .with_size(1100, 800)
    .save(out, &format!("tracking-{}", plant.name()))?;
    Ok(())
}

/// "6 runs: 4 completed, 2 off_track" (labels in first-seen order).
fn outcome_counts(labels: impl Iterator<Item = String>) -> String {
    let mut counts: Vec<(String, usize)> = Vec::new();
    for l in labels {
        match counts.iter_mut().find(|(k, _)| *k == l) {
            Some((_, n)) => *n += 1,
            None => counts.push((l, 1)),
        }
    }
    let total: usize = counts.iter().map(|c| c.1).sum();
    let parts: Vec<String> = counts.iter().map(|(k, n)| format!("{n} {k}")).collect();
    format!("{total} runs: {}", parts.join(", "))
}

fn racing(a: StudyArgs) -> Result<(), CliError> {
    use crate::study::racing::{racing_verdicts, run_racing_study};
    let plants = PlantChoice::resolve(a.plant, PlantKind::Lpv);
    let horizons = parse_horizons(a.horizons.as_deref())?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/study-racing"));
    let pb = super::runs_bar(2 * horizons.len() * plants.len(), "racing study", a.json);
    let dir = a.scenes.clone().unwrap_or_else(|| bundled("racing"));
    let results = run_racing_study(
        &dir,
        &horizons,
        &plants,
        a.no_back_emf,
        a.mpc,
        Some(&out),
        || pb.inc(1),
    )?;
    pb.finish_and_clear();
    create_dir(&out)?;
    let mut text = String::new();
    let mut summary = RacingSummary {
        horizons: horizons.clone(),
        ..RacingSummary::default()
    };
    for (plant, rows) in &results {
        text.push_str(&format!("\n== plant: {} ==\n", plant.name()));
        let mut sorted = rows.clone();
        sorted.sort_by_key(|r| (r.robot, r.horizon));
        text.push_str(&racing_table_text(&sorted));
        for r in &sorted {
            summary.rows.push(RacingRunRow::new(*plant, r));
        }
        for (claim, v, reasons) in racing_verdicts(rows, &horizons) {
            text.push_str(&format!("{claim} on {}: {}\n", plant.name(), v.label()));
            for reason in &reasons {
                text.push_str(&format!("    {reason}\n"));
            }
            summary
                .verdicts
                .push(VerdictRow::new(claim, *plant, v, &reasons));
        }
        crate::report::lap_time_figure::lap_time_figure(*plant, rows, &horizons, &out)?;
        for r in rows.iter().filter(|r| r.horizon == 15 || r.horizon == 25) {
            crate::report::run_report::write_run(
                &r.result,
                &out.join(format!("{}-h{}", r.result.scene, r.horizon)),
            )?;
        }
    }
    finish(&out, "racing", &to_json(&summary), &text, a.json)
}

/// The racing rows as a text table, each column with its unit.
fn racing_table_text(sorted: &[crate::study::racing::RacingRow]) -> String {
    let mut text = String::from(
        "robot  H_p  lap_time_s  gap_to_ref  violations  max_violation_m  qp_failures  max|delta_e|_V  mpc_ms_median  outcome (t_s, s_m where it ended)\n",
    );
    for r in sorted {
        let rm = r.result.metrics.racing().copied().unwrap_or_default();
        let lap = if rm.lap_time_s.is_finite() {
            format!("{:.2}", rm.lap_time_s)
        } else {
            "no lap".to_string()
        };
        let gap = if rm.gap_to_reference.is_finite() {
            format!("{:+.1} %", 100.0 * rm.gap_to_reference)
        } else {
            "-".to_string()
        };
        text.push_str(&format!(
            "{:<6} {:>3} {:>11} {:>11} {:>11} {:>16.3} {:>12} {:>15.2} {:>14.3}  {}\n",
            r.robot,
            r.horizon,
            lap,
            gap,
            rm.track_violations,
            rm.max_violation_m,
            rm.qp_failures,
            rm.common.max_abs_delta_voltage,
            rm.mpc_step_ms_median,
            crate::study::racing::end_text(&r.result)
        ));
    }
    text
}
