//! `diffdrive validate SCENE.ron [--json] [--out DIR]`.

use super::CliError;
use crate::plant::PlantKind;
use crate::report::{finite_or_null, write_json_value, Figure, Panel};
use crate::scene::{load_scene, SceneTask};
use crate::study::validate::{departure_study, signal, validate};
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

/// Manoeuvre sizes of the departure study: omega_c steps in rad/s away from (2, 1.2).
pub const AMPLITUDES: [f64; 7] = [0.0, 0.01, 0.02, 0.1, 0.25, 0.5, 1.0];

/// Runs the command.
pub fn run(a: ValidateArgs) -> Result<(), CliError> {
    let scene = load_scene(&a.scene)?;
    if !matches!(scene.task, SceneTask::Commands { .. }) {
        return Err(CliError::Input(format!(
            "{}: validate needs a scene whose task is Commands(sequence: [...])",
            a.scene.display()
        )));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.spec.name));
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
    let pb = super::progress_bar(0.0, "validate", a.json);
    pb.set_message("running");
    let (runs, cmp) = validate(&scene);
    let dep = departure_study(&scene, PlantKind::Physics, &AMPLITUDES);
    pb.finish_and_clear();
    // Overlays per robot.
    for (case, _) in &scene.robots {
        let mine: Vec<_> = runs.iter().filter(|r| r.robot == case.name).collect();
        let mut panels = Vec::new();
        for (s, unit) in [
            ("v", "m/s"),
            ("omega", "rad/s"),
            ("i_r", "A"),
            ("theta", "rad"),
        ] {
            let mut p = Panel::new(s, "t (s)", format!("{s} ({unit})"));
            for r in &mine {
                p = p.line(
                    r.plant.name(),
                    r.record.t.clone(),
                    signal(&r.record, s).to_vec(),
                );
            }
            panels.push(p);
        }
        let mut path = Panel::new("path", "x (m)", "y (m)").equal_aspect();
        for r in &mine {
            path = path.line(r.plant.name(), r.record.x.clone(), r.record.y.clone());
        }
        panels.push(path);
        Figure::grid(
            format!("{}: {} on the three plants", scene.spec.name, case.name),
            panels,
            2,
        )
        .with_size(1200, 1100)
        .save(&out, &format!("overlay-{}", case.name))?;
    }
    let mut dep_panel = Panel::new(
        "LPV frozen at (2, 1.2) vs physics",
        "step in omega_c (rad/s)",
        "max |omega_lpv - omega_physics| (rad/s)",
    );
    for (case, _) in &scene.robots {
        let pts: Vec<_> = dep.iter().filter(|d| d.robot == case.name).collect();
        dep_panel = dep_panel.line(
            case.name.clone(),
            pts.iter().map(|d| d.amplitude).collect::<Vec<_>>(),
            pts.iter().map(|d| d.max_abs_omega).collect::<Vec<_>>(),
        );
    }
    Figure::single(dep_panel).save(&out, "departure")?;
    let obj = serde_json::json!({
        "comparisons": cmp.iter().map(|c| serde_json::json!({
            "a": c.a.name(), "b": c.b.name(), "robot": c.robot, "signal": c.signal,
            "max_abs": finite_or_null(c.max_abs), "rms": finite_or_null(c.rms),
            "range": finite_or_null(c.range),
        })).collect::<Vec<_>>(),
        "outcomes": runs.iter().map(|r| serde_json::json!({
            "robot": r.robot, "plant": r.plant.name(), "outcome": r.label(),
        })).collect::<Vec<_>>(),
        "departure": dep.iter().map(|d| serde_json::json!({
            "robot": d.robot, "a": "lpv-frozen", "b": "physics", "omega_step": d.amplitude,
            "max_abs_omega": finite_or_null(d.max_abs_omega), "max_abs_v": finite_or_null(d.max_abs_v),
            "max_position": finite_or_null(d.max_position),
        })).collect::<Vec<_>>(),
    });
    write_json_value(&out.join("validate.json"), &obj)?;
    if a.json {
        println!("{obj}");
        return Ok(());
    }
    println!(
        "{:<6} {:<10} {:<10} {:<7} {:>12} {:>12} {:>10}",
        "robot", "a", "b", "signal", "max_abs", "rms", "% range"
    );
    for c in &cmp {
        println!(
            "{:<6} {:<10} {:<10} {:<7} {:>12.3e} {:>12.3e} {:>9.3}%",
            c.robot,
            c.a.name(),
            c.b.name(),
            c.signal,
            c.max_abs,
            c.rms,
            100.0 * c.max_abs / c.range
        );
    }
    println!("\nLPV frozen at (2 m/s, 1.2 rad/s) against physics, steps of (a/2 m/s, a rad/s):");
    for d in &dep {
        println!(
            "  {} a = {:<5} max |d omega| = {:.4e} rad/s, max |d v| = {:.4e} m/s",
            d.robot, d.amplitude, d.max_abs_omega, d.max_abs_v
        );
    }
    for r in &runs {
        if !r.outcome.is_completed() {
            println!("{} on {}: {}", r.robot, r.plant.name(), r.label());
        }
    }
    println!("wrote {}", out.display());
    Ok(())
}
