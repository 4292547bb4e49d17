//! `diffdrive run SCENE.ron [--plant lpv|nonlinear|physics|all] [--out DIR] [--json]`.

use super::{progress_bar, CliError, PlantChoice};
use crate::plant::PlantKind;
use crate::report::run_report::write_run;
use crate::scene::{load_scene_with, SceneTask};
use crate::study::{run_case_with, RunOptions, RunResult};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Which plant (default: the scene's `plant.default`).
    #[arg(long, value_enum)]
    pub plant: Option<PlantChoice>,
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
    /// Largest number of samples one run may record (default 2e6; see the README's input
    /// limits).
    #[arg(long, default_value_t = crate::scene::run_size::DEFAULT_MAX_SAMPLES)]
    pub max_samples: f64,
    /// Skip the lap-time bounds of a race (`diffdrive bound`; about 1.5 s per robot on ORCA x5
    /// the first time, cached in the output folder): the race JSON's gaps are then null. A race that
    /// completes no lap skips them anyway (there is no lap time to compare).
    #[arg(long)]
    pub no_bound: bool,
}

/// Runs the command.
pub fn run(a: RunArgs) -> Result<(), CliError> {
    if !(a.max_samples.is_finite() && a.max_samples >= 1.0) {
        return Err(CliError::Input(format!(
            "--max-samples: must be a finite number >= 1, got {}",
            crate::robot::short(a.max_samples)
        )));
    }
    let mut scene = load_scene_with(&a.scene, a.max_samples)?;
    if let Some(h) = a.horizon {
        let SceneTask::Racing { mpc, .. } = &mut scene.task else {
            return Err(CliError::Input(
                "--horizon applies to racing scenes only".into(),
            ));
        };
        if h == 0 || h > crate::scene::schema::MAX_HORIZON {
            return Err(CliError::Input(format!(
                "--horizon: must be between 1 and {}, got {h}",
                crate::scene::schema::MAX_HORIZON
            )));
        }
        mpc.horizon = h;
    }
    let plants = PlantChoice::resolve(a.plant, scene.plant.default);
    let out = match &a.out {
        Some(out) => out.clone(),
        None => crate::scene::names::join_inside(Path::new("out"), &scene.name)
            .map_err(CliError::Input)?,
    };
    let dump_dirs = dump_folders(&a, &scene, &plants)?;
    let jobs: Vec<(usize, PlantKind)> = (0..scene.robots.len())
        .flat_map(|i| plants.iter().map(move |&p| (i, p)))
        .collect();
    let multi = indicatif::MultiProgress::new();
    let duration = scene.duration();
    let mut results: Vec<(usize, RunResult)> = jobs
        .par_iter()
        .map(|&(i, p)| {
            let label = format!("{} {}", scene.robots[i].0.name, p.name());
            let pb = multi.add(progress_bar(duration, &label, a.json));
            let dump_qp = dump_dirs.get(&(i, p)).cloned();
            let opts = RunOptions { dump_qp };
            let r = run_case_with(&scene, i, p, &opts, |t| {
                pb.set_position((t * 1000.0) as u64)
            });
            pb.finish_and_clear();
            (i, r)
        })
        .collect();
    // The bars are cleared before the summary is printed, so the two never interleave.
    let _ = multi.clear();
    // The lap-time bounds of each race that completed a lap, cached in the output folder (the
    // plants of one robot share them), unless --no-bound.
    if !a.no_bound {
        for (i, r) in &mut results {
            if let Err(why) = crate::study::lap_gap::attach_if_lapped(r, &scene, *i, &out) {
                eprintln!("note: no lap-time bounds for robot {i}: {why}");
            }
        }
    }
    for (_, r) in &results {
        let files = write_run(r, &out)?;
        print_result(r, &files, a.json);
    }
    if !a.json {
        println!("wrote {}", out.display());
    }
    Ok(())
}

/// The `--dump-qp` subfolder of each robot and plant, created and checked writable before the
/// runs start (an error naming `--dump-qp` when it cannot be); none, with a note on stderr, for
/// a scene without an MPC.
fn dump_folders(
    a: &RunArgs,
    scene: &crate::scene::Scene,
    plants: &[PlantKind],
) -> Result<HashMap<(usize, PlantKind), PathBuf>, CliError> {
    let mut dirs = HashMap::new();
    let Some(root) = &a.dump_qp else {
        return Ok(dirs);
    };
    if !matches!(scene.task, SceneTask::Racing { .. }) {
        eprintln!(
            "note: --dump-qp does nothing here: only racing scenes solve QPs, and {} is not one",
            a.scene.display()
        );
        return Ok(dirs);
    }
    let refuse = |d: &Path, e: std::io::Error| {
        CliError::Input(format!("--dump-qp: cannot write into {}: {e}", d.display()))
    };
    for (i, (case, _)) in scene.robots.iter().enumerate() {
        for &p in plants {
            let name = format!("{}-{}", case.name, p.name());
            let d = crate::scene::names::join_inside(root, &name).map_err(CliError::Input)?;
            std::fs::create_dir_all(&d).map_err(|e| refuse(&d, e))?;
            let probe = d.join(".diffdrive-write-check");
            std::fs::write(&probe, b"").map_err(|e| refuse(&d, e))?;
            std::fs::remove_file(&probe).map_err(|e| refuse(&d, e))?;
            dirs.insert((i, p), d);
        }
    }
    Ok(dirs)
}

/// Prints one run: a JSON object on one line, or a text summary.
fn print_result(r: &RunResult, files: &[PathBuf], json: bool) {
    if json {
        println!("{}", crate::report::run_summary::run_json(r, files));
    } else {
        print!("{}", crate::report::run_summary::run_text(r));
    }
}
