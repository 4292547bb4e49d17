//! `diffdrive run SCENE.ron [--plant lpv|nonlinear|physics|all] [--out DIR] [--json]`.

use super::{progress_bar, CliError};
use crate::report::run_report::write_run;
use crate::scene::{load_scene, PlantKind};
use crate::study::run::run_case_dumping;
use rayon::prelude::*;
use std::path::PathBuf;

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Which plant: lpv, nonlinear, physics or all (default: the scene's).
    #[arg(long)]
    pub plant: Option<String>,
    /// Where to write CSV and figures (default out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object per plant and robot on stdout (no progress bars).
    #[arg(long)]
    pub json: bool,
    /// Overrides the racing MPC's horizon H_p.
    #[arg(long)]
    pub horizon: Option<usize>,
    /// Writes every MPC step's QP (P, q, A, b, cones, solution) as JSON into this folder
    /// (one subfolder per robot and plant).
    #[arg(long)]
    pub dump_qp: Option<PathBuf>,
}

/// Parses a `--plant` value.
pub fn parse_plants(arg: Option<&str>, default: PlantKind) -> Result<Vec<PlantKind>, CliError> {
    match arg {
        None => Ok(vec![default]),
        Some("all") => Ok(PlantKind::ALL.to_vec()),
        Some("lpv") => Ok(vec![PlantKind::Lpv]),
        Some("nonlinear") => Ok(vec![PlantKind::Nonlinear]),
        Some("physics") => Ok(vec![PlantKind::Physics]),
        Some(other) => Err(CliError::Input(format!(
            "--plant: unknown plant `{other}` (expected lpv, nonlinear, physics or all)"
        ))),
    }
}

/// Runs the command.
pub fn run(a: RunArgs) -> Result<(), CliError> {
    let mut scene = load_scene(&a.scene)?;
    if let Some(h) = a.horizon {
        match &mut scene.spec.task {
            crate::scene::Task::Racing { mpc, .. } => {
                if h == 0 || h > crate::scene::schema::MAX_HORIZON {
                    return Err(CliError::Input(format!(
                        "--horizon: must be between 1 and {}, got {h}",
                        crate::scene::schema::MAX_HORIZON
                    )));
                }
                mpc.horizon = h;
            }
            _ => {
                return Err(CliError::Input(
                    "--horizon applies to racing scenes only".into(),
                ))
            }
        }
    }
    let plants = parse_plants(a.plant.as_deref(), scene.spec.plant.default)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.spec.name));
    let jobs: Vec<(usize, PlantKind)> = (0..scene.robots.len())
        .flat_map(|i| plants.iter().map(move |&p| (i, p)))
        .collect();
    let multi = indicatif::MultiProgress::new();
    let duration = scene.duration();
    let results: Vec<_> = jobs
        .par_iter()
        .map(|&(i, p)| {
            let label = format!("{} {}", scene.robots[i].0.name, p.name());
            let pb = multi.add(progress_bar(duration, &label, a.json));
            let dump = a
                .dump_qp
                .as_ref()
                .map(|d| d.join(format!("{}-{}", scene.robots[i].0.name, p.name())));
            if let Some(d) = &dump {
                let _ = std::fs::create_dir_all(d);
            }
            let r = run_case_dumping(&scene, i, p, dump.as_deref(), |t| {
                pb.set_position((t * 1000.0) as u64)
            });
            pb.finish();
            r
        })
        .collect();
    for r in &results {
        let files = write_run(r, &out)?;
        if a.json {
            let metrics = r.metrics_json();
            let obj = serde_json::json!({
                "scene": r.scene,
                "robot": r.robot,
                "plant": r.plant.name(),
                "completed": r.outcome.starts_with("completed"),
                "outcome": r.outcome,
                "notes": r.notes,
                "metrics": metrics,
                "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
            });
            println!("{obj}");
        } else {
            println!(
                "{} / {} on {}: {}",
                r.scene,
                r.robot,
                r.plant.name(),
                r.outcome
            );
            for n in &r.notes {
                println!("  {n}");
            }
            for (k, v) in &r.metrics {
                println!("  {k:<24} {v:.6}");
            }
        }
    }
    if !a.json {
        println!("wrote {}", out.display());
    }
    Ok(())
}
