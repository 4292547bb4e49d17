//! `diffdrive study tracking [--plant ...] [--out DIR] [--scenes DIR]`.

use super::run::parse_plants;
use super::CliError;
use crate::report::{finite_or_null, write_json_value, Figure, Panel};
use crate::scene::PlantKind;
use crate::study::tracking::{run_tracking_study, verdicts, CURVATURES, DESIGNS};
use std::path::{Path, PathBuf};

/// Arguments of `study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Which study: `tracking`.
    pub which: String,
    /// Which plant: lpv, nonlinear, physics or all (default all).
    #[arg(long)]
    pub plant: Option<String>,
    /// Output directory (default out/study-<which>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Folder of the bundled scenes (default scenes/tracking, or the crate's own copy).
    #[arg(long)]
    pub scenes: Option<PathBuf>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Run the robots without back-EMF (k_b = 0, damping kept): the variant under which the
    /// paper's stability numbers hold.
    #[arg(long)]
    pub no_back_emf: bool,
}

/// The bundled scene folder `sub` (relative to the working directory, else the crate's).
pub fn bundled(sub: &str) -> PathBuf {
    let local = Path::new("scenes").join(sub);
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(sub)
    }
}

/// Runs the command.
pub fn run(a: StudyArgs) -> Result<(), CliError> {
    match a.which.as_str() {
        "tracking" => tracking(a),
        other => Err(CliError::Input(format!(
            "unknown study `{other}` (expected tracking)"
        ))),
    }
}

fn tracking(a: StudyArgs) -> Result<(), CliError> {
    let plants = match a.plant.as_deref() {
        None => PlantKind::ALL.to_vec(),
        s => parse_plants(s, PlantKind::Physics)?,
    };
    let dir = a.scenes.clone().unwrap_or_else(|| bundled("tracking"));
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/study-tracking"));
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
    let pb = super::progress_bar(0.0, "tracking study", a.json);
    pb.set_length((6 * plants.len()) as u64);
    let results = run_tracking_study(&dir, &plants, a.no_back_emf, || pb.inc(1))?;
    pb.finish_and_clear();
    let metrics = [
        "max_abs_x_error",
        "max_abs_y_error",
        "max_abs_heading_error",
        "rms_y_error",
        "max_abs_delta_voltage",
        "max_abs_voltage",
        "omega_overshoot",
        "max_friction_use",
    ];
    let mut json_rows = Vec::new();
    let mut json_verdicts = Vec::new();
    let mut text = String::new();
    for (plant, rows) in &results {
        text.push_str(&format!("\n== plant: {} ==\n", plant.name()));
        text.push_str(&format!("{:<8} {:<8}", "design", "kappa"));
        for m in &metrics {
            text.push_str(&format!(" {:>22}", m));
        }
        text.push_str("  outcome\n");
        for r in rows {
            text.push_str(&format!("{:<8} {:<8.4}", r.design, r.curvature));
            let mut mj = serde_json::Map::new();
            for m in &metrics {
                let v = r.result.metrics.get(*m).copied().unwrap_or(f64::NAN);
                text.push_str(&format!(" {v:>22.5}"));
                mj.insert(m.to_string(), finite_or_null(v));
            }
            text.push_str(&format!("  {}\n", r.result.outcome));
            json_rows.push(serde_json::json!({
                "plant": plant.name(), "design": r.design, "curvature": r.curvature,
                "outcome": r.result.outcome, "metrics": mj,
            }));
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
            json_verdicts.push(serde_json::json!({
                "claim": v.claim, "plant": plant.name(), "verdict": v.verdict.label(), "reasons": v.reasons,
            }));
        }
        // Figure: the C12/C13 metrics against curvature for both designs.
        let ks: Vec<f64> = CURVATURES.iter().map(|c| c.1).collect();
        let mut panels = Vec::new();
        for (m, unit) in [
            ("max_abs_y_error", "m"),
            ("max_abs_heading_error", "rad"),
            ("max_abs_delta_voltage", "V"),
            ("omega_overshoot", "%"),
        ] {
            let mut p = Panel::new(m, "corner curvature (rad/m)", unit);
            for &(_, design, _) in &DESIGNS {
                let ys: Vec<f64> = ks
                    .iter()
                    .map(|&k| {
                        rows.iter()
                            .find(|r| r.design == design && (r.curvature - k).abs() < 1e-12)
                            .and_then(|r| r.result.metrics.get(m).copied())
                            .unwrap_or(f64::NAN)
                    })
                    .collect();
                p = p.line(design, ks.clone(), ys);
            }
            panels.push(p);
        }
        Figure::grid(
            format!(
                "Tracking study on the {} plant (P1 D-I vs P2 D-II)",
                plant.name()
            ),
            panels,
            2,
        )
        .with_size(1100, 800)
        .save(&out, &format!("tracking-{}", plant.name()))?;
        for r in rows {
            crate::report::run_report::write_run(&r.result, &out.join(&r.result.scene))?;
        }
    }
    let obj = serde_json::json!({"rows": json_rows, "verdicts": json_verdicts});
    write_json_value(&out.join("tracking.json"), &obj)?;
    std::fs::write(out.join("tracking.txt"), &text)
        .map_err(|e| CliError::Runtime(format!("cannot write: {e}")))?;
    if a.json {
        println!("{obj}");
    } else {
        print!("{text}");
        println!("\nwrote {}", out.display());
    }
    Ok(())
}
