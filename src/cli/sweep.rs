//! `diffdrive sweep SWEEP.ron --out DIR [--shard K/N] [--jobs J]`,
//! `diffdrive sweep merge DIR... --out DIR` and `diffdrive sweep compare A B`.

use super::CliError;
use crate::report::sweep_figures::{axis_figures, pareto_figures};
use crate::report::sweep_summary::summary_csv;
use crate::sweep::merge::{compare, merge, read_dir};
use crate::sweep::plan::{DEFAULT_MAX_CASES, MAX_CASES_CEILING};
use crate::sweep::runner::RunError;
use crate::sweep::{load_plan_limited, run_plan, Shard};
use std::path::{Path, PathBuf};

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// `merge` or `compare` (without one: run the sweep file).
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// The sweep file.
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// The results folder (a re-run into it does only the missing cases).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Run only the cases i with i mod N = K.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Threads (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Refuse a sweep of more than N cases (samples times plants) before anything runs
    /// (default 100000, at most 1000000).
    #[arg(long, value_name = "N")]
    pub max_cases: Option<usize>,
}

/// The sweep subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum SweepAction {
    /// Join shard folders into one results folder (refuses mixed sweeps and duplicate cases).
    Merge {
        /// The shard folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged folder.
        #[arg(long)]
        out: PathBuf,
        /// Replace the results of another sweep that `--out` holds.
        #[arg(long)]
        force: bool,
    },
    /// Compare two results folders, timings ignored; exit status 1 on any difference.
    Compare {
        /// One folder.
        a: PathBuf,
        /// The other.
        b: PathBuf,
    },
}

/// Writes `summary.csv`, `pareto-<plant>.*` and `axis-*.*` for the results in `dir`.
fn finish(dir: &Path) -> Result<(), CliError> {
    let (m, lines) = read_dir(dir).map_err(CliError::Runtime)?;
    let results: Vec<_> = lines.into_iter().map(|(r, _)| r).collect();
    let csv = dir.join("summary.csv");
    std::fs::write(&csv, summary_csv(&m.spec, &results))
        .map_err(|e| CliError::Runtime(format!("{}: {e}", csv.display())))?;
    pareto_figures(dir, &m.spec, &results)?;
    axis_figures(dir, &m.spec, &results)?;
    Ok(())
}

/// A difference when the folder's `summary.csv` is not the one its own `results.jsonl` gives
/// (edited, stale or missing), so that `compare`, which compares the results, covers the
/// summary too.
fn stale_summary(dir: &Path) -> Result<Option<String>, CliError> {
    let (m, lines) = read_dir(dir).map_err(CliError::Input)?;
    let results: Vec<_> = lines.into_iter().map(|(r, _)| r).collect();
    let csv = dir.join("summary.csv");
    let want = summary_csv(&m.spec, &results);
    Ok(match crate::scene::read_capped_text(&csv) {
        Ok(have) if have == want => None,
        Ok(_) => Some(format!(
            "{}: differs from the summary of the folder's results.jsonl (edited or stale)",
            csv.display()
        )),
        Err(e) => Some(format!("{}: cannot be read: {e}", csv.display())),
    })
}

fn run_sweep(a: SweepArgs) -> Result<(), CliError> {
    let (Some(sweep), Some(out)) = (a.sweep, a.out) else {
        return Err(CliError::Input(
            "sweep: give SWEEP.ron and --out DIR".into(),
        ));
    };
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(CliError::Input)?,
        None => Shard::ALL,
    };
    let jobs = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    if jobs == 0 {
        return Err(CliError::Input("--jobs: must be at least 1".into()));
    }
    let max_cases = a.max_cases.unwrap_or(DEFAULT_MAX_CASES);
    if max_cases == 0 || max_cases > MAX_CASES_CEILING {
        return Err(CliError::Input(format!(
            "--max-cases: must be 1 to {MAX_CASES_CEILING}, got {max_cases}"
        )));
    }
    let plan = load_plan_limited(&sweep, max_cases)?;
    let pb = if a.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(0)
    };
    pb.set_style(
        indicatif::ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} cases {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_prefix(plan.spec.name.clone());
    let summary = run_plan(
        &plan,
        &out,
        shard,
        jobs,
        |s| {
            pb.set_length(s.ran as u64);
            if s.already_done > 0 && !a.quiet {
                eprintln!(
                    "{} of {} cases already in {}; running the other {}",
                    s.already_done,
                    s.in_shard,
                    out.display(),
                    s.ran
                );
            }
        },
        || pb.inc(1),
    )
    .map_err(|e| match e {
        RunError::Refused(m) => CliError::Input(m),
        RunError::Io(m) => CliError::Runtime(m),
    })?;
    pb.finish_and_clear();
    finish(&out)?;
    if !a.quiet {
        eprintln!(
            "{}: {} cases in {} ({} run now, {} already there)",
            plan.spec.name,
            summary.in_shard,
            out.display(),
            summary.ran,
            summary.already_done
        );
    }
    Ok(())
}

/// Runs the command.
pub fn run(a: SweepArgs) -> Result<(), CliError> {
    match a.action {
        None => run_sweep(a),
        Some(SweepAction::Merge { dirs, out, force }) => {
            let (m, missing) = merge(&dirs, &out, force).map_err(CliError::Input)?;
            finish(&out)?;
            if !missing.is_empty() {
                eprintln!(
                    "warning: {} of {} cases are missing from the merged folders: {:?}",
                    missing.len(),
                    m.cases,
                    missing
                );
            }
            Ok(())
        }
        Some(SweepAction::Compare { a, b }) => {
            let mut diffs = compare(&a, &b).map_err(CliError::Input)?;
            for dir in [&a, &b] {
                diffs.extend(stale_summary(dir)?);
            }
            if diffs.is_empty() {
                println!(
                    "{} and {}: equal (timings ignored)",
                    a.display(),
                    b.display()
                );
                Ok(())
            } else {
                for d in &diffs {
                    println!("{d}");
                }
                Err(CliError::Runtime(format!(
                    "{} differences between {} and {}",
                    diffs.len(),
                    a.display(),
                    b.display()
                )))
            }
        }
    }
}
