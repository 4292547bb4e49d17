//! `diffdrive bound SCENE [--json] [--out DIR]`: the certified lower bound and the offline
//! reference lap of every robot of a race scene ([`crate::bound`]).

use super::CliError;
use crate::bound::{cache::cached_for_race, figure::write_lap, for_race, BoundError, LapBounds};
use crate::scene::{load_scene, SceneTask};
use std::path::PathBuf;

/// Arguments of `bound`.
#[derive(Debug, clap::Args)]
pub struct BoundArgs {
    /// A scene with a `Racing` task.
    pub scene: PathBuf,
    /// Print a JSON array with one object per robot: robot, lower_bound_s, reference_lap_s,
    /// mu, v_max, inset_m, iterations, solve_s (and the details of the computation).
    #[arg(long)]
    pub json: bool,
    /// Write `<robot>-reference-lap.csv` and its figure here, and cache the answers in
    /// `DIR/bound-cache`.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn to_cli(e: BoundError) -> CliError {
    match e {
        BoundError::Input(_) | BoundError::TooNarrow { .. } => CliError::Input(e.to_string()),
        other => CliError::Runtime(other.to_string()),
    }
}

/// The JSON object of one robot.
pub fn robot_json(robot: &str, b: &LapBounds, cached: bool) -> serde_json::Value {
    serde_json::json!({
        "robot": robot,
        "lower_bound_s": b.lower_bound_s,
        "reference_lap_s": b.reference_lap_s,
        "mu": b.mu,
        "v_max": b.v_max,
        "inset_m": b.inset_m,
        "iterations": b.iterations,
        "solve_s": b.solve_s,
        "final_change": b.final_change,
        "shortest_path_m": b.shortest_path_m,
        "grip_mps2": b.grip_mps2,
        "wheel_share": b.wheel_share,
        "omega_bounds": [b.omega_bounds.0, b.omega_bounds.1],
        "sections": b.sections,
        "dropped_sections": b.dropped_sections,
        "cached": cached,
    })
}

/// Runs the command.
pub fn run(a: BoundArgs) -> Result<(), CliError> {
    let scene = load_scene(&a.scene)?;
    let SceneTask::Racing { track, mpc, .. } = &scene.task else {
        return Err(CliError::Input(format!(
            "{}: bound needs a scene whose task is Racing(track: ..., mpc: ...)",
            a.scene.display()
        )));
    };
    let mut objects = Vec::new();
    for (case, robot) in &scene.robots {
        let (b, cached) = match &a.out {
            Some(dir) => cached_for_race(dir, track, robot, mpc, &Default::default()),
            None => for_race(track, robot, mpc).map(|b| (b, false)),
        }
        .map_err(to_cli)?;
        if let Some(dir) = &a.out {
            write_lap(dir, &case.name, track, &b.reference, b.v_max)?;
        }
        if !a.json {
            println!(
                "{}: lower bound {:.3} s (shortest path {:.3} m at v_max {} m/s, inset {:.3} m, \
                 {} sections, {} dropped); reference lap {:.3} s ({} iterations, last change \
                 {:.2e}); {:.2} s{}",
                case.name,
                b.lower_bound_s,
                b.shortest_path_m,
                b.v_max,
                b.inset_m,
                b.sections,
                b.dropped_sections,
                b.reference_lap_s,
                b.iterations,
                b.final_change,
                b.solve_s,
                if cached { " (cached)" } else { "" }
            );
        }
        objects.push(robot_json(&case.name, &b, cached));
    }
    if a.json {
        println!("{}", serde_json::Value::Array(objects));
    } else if let Some(dir) = &a.out {
        println!("wrote {}", dir.display());
    }
    Ok(())
}
