//! `diffdrive validate SCENE.ron [--json] [--out DIR]`.

use super::CliError;
use crate::report::validate_figures::write_validate_figures;
use crate::report::write_json_value;
use crate::scene::{load_scene, SceneTask};
use crate::study::grip_map::{GripPoint, ONSET_RAMP};
use crate::study::validate_study::validate_study;
use crate::study::validate_summary::{CoulombRow, ValidateSummary};
use std::path::PathBuf;

/// Arguments of `validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// A scene with a `Commands` task.
    pub scene: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Output directory for overlays and JSON (default out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the command.
pub fn run(a: ValidateArgs) -> Result<(), CliError> {
    let scene = load_scene(&a.scene)?;
    if !matches!(scene.task, SceneTask::Commands { .. }) {
        return Err(CliError::Input(format!(
            "{}: validate needs a scene whose task is Commands(sequence: [...])",
            a.scene.display()
        )));
    }
    let out = match &a.out {
        Some(out) => out.clone(),
        None => crate::scene::names::join_inside(std::path::Path::new("out"), &scene.name)
            .map_err(CliError::Input)?,
    };
    let pb = super::spinner("validate: running the three plants", a.json);
    let study = validate_study(&scene);
    pb.finish_and_clear();
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
    write_validate_figures(&scene, &study, &out)?;
    let summary = ValidateSummary::new(
        &study.runs,
        &study.comparisons,
        study.coulomb.clone(),
        study.grip.clone(),
        &study.departure,
    );
    let obj = crate::report::json::to_json(&summary);
    write_json_value(&out.join("validate.json"), &obj)?;
    if a.json {
        println!("{obj}");
        return Ok(());
    }
    print_text(
        &scene,
        &study.runs,
        &study.comparisons,
        &study.departure,
        &summary.coulomb,
        &summary.grip_map,
    );
    println!("wrote {}", out.display());
    Ok(())
}

/// The unit of a compared signal, from the record's column table.
fn signal_unit(signal: &str) -> &'static str {
    crate::sim::columns::COLUMNS
        .iter()
        .find(|c| c.name == signal)
        .map_or("?", |c| c.unit)
}

fn print_text(
    scene: &crate::scene::Scene,
    runs: &[crate::study::RunResult],
    cmp: &[crate::study::validate::Comparison],
    dep: &[crate::study::validate::Departure],
    coulomb: &[CoulombRow],
    grip: &[GripPoint],
) {
    println!(
        "{:<6} {:<10} {:<10} {:<7} {:>12} {:>12} {:<6} {:>10}",
        "robot", "a", "b", "signal", "max_abs", "rms", "unit", "% range"
    );
    for c in cmp {
        let share = 100.0 * c.max_abs / c.range;
        let share = if share.is_finite() {
            format!("{share:>9.3}%")
        } else {
            format!("{:>10}", "n/a")
        };
        let note = if crate::study::validate_summary::both_completed(c, runs) {
            ""
        } else {
            "  (a run ended early: not an agreement)"
        };
        println!(
            "{:<6} {:<10} {:<10} {:<7} {:>12.3e} {:>12.3e} {:<6} {share}{note}",
            c.robot,
            c.a.name(),
            c.b.name(),
            c.signal,
            c.max_abs,
            c.rms,
            signal_unit(c.signal),
        );
    }
    println!("\nLPV frozen at (2 m/s, 1.2 rad/s) against physics, steps of (a/2 m/s, a rad/s):");
    for d in dep {
        println!(
            "  {} a = {:<5} max |d omega| = {:.4e} rad/s, max |d v| = {:.4e} m/s",
            d.robot, d.amplitude, d.max_abs_omega, d.max_abs_v
        );
    }
    println!("\nCoulomb physics (feedback as the scene says) against nonlinear, same commands:");
    for c in coulomb {
        println!(
            "  {} mu = {:<4} {:<6} max |d| = {:>10.3e} {unit} ({:>8} of range), rms {:>10.3e} {unit}  [{}]",
            c.robot,
            c.mu,
            c.signal,
            c.max_abs,
            {
                let share = 100.0 * c.max_abs / c.range;
                if share.is_finite() {
                    format!("{share:.3}%")
                } else {
                    "n/a".to_string()
                }
            },
            c.rms,
            c.outcome,
            unit = signal_unit(c.signal)
        );
    }
    println!("\nGrip map ({}): steady-turn slide speed, closed form and physics onset (ramp {ONSET_RAMP} m/s^2):", scene.robots[0].0.name);
    for g in grip.iter().filter(|g| g.measured.is_some()) {
        let m = g.measured.unwrap_or(f64::NAN);
        println!(
            "  d = {:+.3} m, R = {:.1} m: closed form {:.4} m/s, physics {:.4} m/s ({:+.2} %)",
            g.cg_offset,
            g.radius,
            g.closed_form,
            m,
            100.0 * (m / g.closed_form - 1.0)
        );
    }
    for r in runs {
        if !r.outcome.is_completed() {
            println!("{} on {}: {}", r.robot, r.plant.name(), r.label());
        }
    }
}
