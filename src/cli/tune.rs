//! `diffdrive tune ROBOT.ron [--cg-offset D] [--v V] [--omega W] [--weights FILE.ron]
//! [--starts N] [--seed S] [--tune-rolloff] [--json]`: fixed-structure H-infinity tuning of the
//! PI inner loop (problem (4), see [`crate::control::hinf_tuning`]), then the `inner` analysis
//! of the tuned loop.

use super::inner::{check_gains, comparison_text, paper_design_for, PlantArgs};
use super::CliError;
use crate::control::{tune, LoopAnalysis, PaperTable2, TuneOptions, TuningProblem, Weights};
use crate::report::json::to_json;
use crate::report::loop_summary::{LoopContext, OperatingPoint, TuneJson};
use crate::scene::load_weights;
use std::path::PathBuf;

/// Largest `--starts`: the budget [`crate::scene::ranges::TUNE_STARTS`] (its reason says why).
pub const MAX_STARTS: usize = crate::scene::ranges::TUNE_STARTS.high as usize;

/// Arguments of `tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// Robot and operating point.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Weights file (RON, see `scenes/weights/default.ron`); default: the built-in weights.
    #[arg(long)]
    pub weights: Option<PathBuf>,
    /// Number of seeded random starts after the paper's gains (at most 20, the work budget).
    #[arg(long, default_value_t = TuneOptions::default().random_starts, allow_hyphen_values = true)]
    pub starts: usize,
    /// Seed of the random starts.
    #[arg(long, default_value_t = TuneOptions::default().seed, allow_hyphen_values = true)]
    pub seed: u64,
    /// Also tune the roll-off pole (otherwise fixed at 100 rad/s).
    #[arg(long)]
    pub tune_rolloff: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tune`.
pub fn run(a: TuneArgs) -> Result<(), CliError> {
    crate::scene::ranges::TUNE_STARTS
        .check_count(a.starts as u64)
        .map_err(|why| CliError::Input(format!("--starts: {why}")))?;
    let robot = a.plant.robot()?;
    let weights = match &a.weights {
        Some(path) => load_weights(path)?,
        None => Weights::default(),
    };
    let first = paper_design_for(robot.cg_offset);
    check_gains(&first, "first start")?;
    let plant = a.plant.plant(&robot).to_state_space();
    let problem = TuningProblem::new(&plant, &weights)
        .map_err(|e| CliError::Input(format!("weights: {e}")))?;
    let options = TuneOptions {
        random_starts: a.starts,
        seed: a.seed,
        tune_rolloff: a.tune_rolloff,
        ..TuneOptions::default()
    };
    let started = std::time::Instant::now();
    // The plant passed its checks and the weights theirs, so a failure to stabilise the loop
    // from every start is a property of these inputs, not an internal error.
    let result = tune(&problem, &first, &options).map_err(|e| {
        CliError::Input(format!(
            "{} at v = {} m/s, omega = {} rad/s: {e}",
            a.plant.robot.display(),
            crate::robot::short(a.plant.v),
            crate::robot::short(a.plant.omega)
        ))
    })?;
    let elapsed = started.elapsed().as_secs_f64();
    let analysis = LoopAnalysis::new(&plant, &result.gains)
        .map_err(|e| CliError::Runtime(format!("loop analysis of the tuned gains: {e}")))?;
    let targets = weights.targets();
    if a.json {
        println!(
            "{}",
            tune_json(&a, &robot, &result, &analysis, targets, elapsed)
        );
    } else {
        print_tune(&a, &robot, &result, &analysis, targets, elapsed);
    }
    if !analysis.stable {
        return Err(CliError::Runtime(
            "internal error: the tuned loop is not stable".into(),
        ));
    }
    Ok(())
}

/// The `tune --json` object: the `inner` analysis of the tuned loop and the tuning record.
fn tune_json(
    a: &TuneArgs,
    robot: &crate::robot::Robot,
    result: &crate::control::TuneResult,
    analysis: &LoopAnalysis,
    targets: [Option<f64>; 2],
    elapsed: f64,
) -> serde_json::Value {
    let context = LoopContext {
        cg_offset: robot.cg_offset,
        operating_point: OperatingPoint {
            omega: a.plant.omega,
            v: a.plant.v,
        },
        robot: a.plant.robot.display().to_string(),
    };
    to_json(&TuneJson::new(
        analysis, context, result, a.seed, targets, elapsed,
    ))
}

/// The tuning as text: each start, the tuned gains, the bandwidths and Table II.
fn print_tune(
    a: &TuneArgs,
    robot: &crate::robot::Robot,
    result: &crate::control::TuneResult,
    analysis: &LoopAnalysis,
    targets: [Option<f64>; 2],
    elapsed: f64,
) {
    let g = &result.gains;
    println!(
        "tuning the PI inner loop of {} (d = {} m) at v = {} m/s, omega = {} rad/s",
        a.plant.robot.display(),
        robot.cg_offset,
        a.plant.v,
        a.plant.omega
    );
    for (k, s) in result.starts.iter().enumerate() {
        println!(
            "  start {k} ({}): gamma {:.5} -> {:.5} in {} evaluations, gains {:.4}, {:.4}, \
             {:.4}, {:.4}, roll-off {:.2}",
            if s.random { "random" } else { "paper" },
            s.initial_gamma,
            s.gamma,
            s.evaluations,
            s.gains.g1,
            s.gains.z1,
            s.gains.g2,
            s.gains.z2,
            s.gains.rolloff
        );
    }
    println!(
        "tuned: gamma = {:.5}, g1 = {:.4}, z1 = {:.4}, g2 = {:.4}, z2 = {:.4}, roll-off {:.2} \
         rad/s ({:.2} s)",
        result.gamma, g.g1, g.z1, g.g2, g.z2, g.rolloff, elapsed
    );
    if let Some(ch) = &analysis.channels {
        for (k, name) in ["B_v", "B_omega"].iter().enumerate() {
            let b = ch[k].bandwidth.unwrap_or(f64::NAN);
            match targets[k] {
                Some(t) => println!(
                    "  {name} = {b:.3} rad/s, target {t} rad/s ({:+.1} %)",
                    100.0 * (b / t - 1.0)
                ),
                None => println!("  {name} = {b:.3} rad/s"),
            }
        }
    }
    let paper = if robot.cg_offset < 0.0 {
        PaperTable2::D2
    } else {
        PaperTable2::D1
    };
    print!("{}", comparison_text(analysis, &paper));
}
