//! The `diffdrive` command line. The binary only parses arguments and calls the library; a bad
//! input file or parameter is reported with its file, line:column and field, and exit status 2.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod analyze;
mod bound;
mod flags;
pub mod inner;
mod reproduce;
mod run;
mod study;
mod study_effects;
mod sweep;
pub mod tune;
mod validate;

/// What went wrong in a command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A bad input file or parameter (exit status 2).
    #[error("{0}")]
    Input(String),
    /// A failure while running (exit status 1).
    #[error("{0}")]
    Runtime(String),
}

impl From<crate::scene::SceneError> for CliError {
    fn from(e: crate::scene::SceneError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<crate::report::ReportError> for CliError {
    fn from(e: crate::report::ReportError) -> Self {
        CliError::Runtime(e.to_string())
    }
}

/// diffdrive: differential-drive robots with an offset centre of gravity — the paper's models
/// and controllers on an LPV model, a nonlinear model and a Rapier physics plant.
#[derive(Debug, Parser)]
#[command(name = "diffdrive", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
    /// Lets values outside the plausible range (or above the work budget) of the named entry
    /// of docs/input-ranges.md through, e.g. `--outside-range contact.friction_coefficient`
    /// for a deliberate study of mu = 5; each value let through is reported on stderr.
    /// Repeatable.
    #[arg(long = "outside-range", value_name = "NAME", global = true)]
    pub outside_range: Vec<String>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Poles, stability, DC gain and singular values of the LPV plant (printed); or the
    /// paper's maps (`--map`, written to `--out`).
    Analyze(analyze::AnalyzeArgs),
    /// A certified lower bound on every robot's lap time in a race scene, and an offline
    /// minimum-time reference lap (`--out` writes its CSV and figure).
    Bound(bound::BoundArgs),
    /// Every figure, table and claim of the paper, for Table I and its back-EMF-free variant.
    Reproduce(reproduce::ReproduceArgs),
    /// Run a scene on one or all plants; write CSV and figures.
    Run(run::RunArgs),
    /// Run a study over the bundled scenes (tracking or racing) and give verdicts on the
    /// paper's claims.
    Study(study::StudyArgs),
    /// Drive all three plants with the same inner loop and commands; compare them.
    Validate(validate::ValidateArgs),
    /// Analyse the inner (v, omega) loop against Table II; write Figure 5.
    Inner(inner::InnerArgs),
    /// Design sweeps: run a sweep file (`sweep SWEEP.ron --out DIR`), `merge` or `compare` results.
    Sweep(sweep::SweepArgs),
    /// Tune the PI inner loop by fixed-structure H-infinity synthesis (eq. 4); prints the
    /// result and writes no files.
    Tune(tune::TuneArgs),
}

impl Command {
    /// The `--out` folder the command was given, if it takes one and it was given.
    pub fn out(&self) -> Option<&std::path::Path> {
        match self {
            Command::Analyze(a) => a.out.as_deref(),
            Command::Bound(a) => a.out.as_deref(),
            Command::Reproduce(a) => a.out.as_deref(),
            Command::Run(a) => a.out.as_deref(),
            Command::Study(a) => a.out.as_deref(),
            Command::Validate(a) => a.out.as_deref(),
            Command::Inner(a) => a.out.as_deref(),
            Command::Sweep(a) => a.out.as_deref(),
            Command::Tune(_) => None,
        }
    }
}

/// Refuses an `--out` that names an existing file that is not a folder, a folder that cannot
/// be created or one that takes no file (before any work is done; a bad-input error naming
/// `--out`). A folder that does not exist yet is created to prove it can be, then removed
/// again with every parent this check created, so a refused command leaves nothing behind.
pub fn check_out(out: Option<&std::path::Path>) -> Result<(), CliError> {
    let Some(dir) = out else {
        return Ok(());
    };
    if dir.exists() {
        if !dir.is_dir() {
            return Err(CliError::Input(format!(
                "--out: {} exists and is not a folder",
                dir.display()
            )));
        }
        // An existing folder must take a file: one is created and removed again.
        let probe = dir.join(format!(".diffdrive-write-check-{}", std::process::id()));
        return match std::fs::File::create(&probe) {
            Ok(_) => {
                let _ = std::fs::remove_file(&probe);
                Ok(())
            }
            Err(e) => Err(CliError::Input(format!(
                "--out: cannot write into the folder {}: {e}",
                dir.display()
            ))),
        };
    }
    // The folders missing below the nearest existing ancestor, deepest first.
    let missing: Vec<&std::path::Path> = dir
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
        .collect();
    let created = std::fs::create_dir_all(dir);
    for m in &missing {
        let _ = std::fs::remove_dir(m);
    }
    created.map_err(|e| {
        CliError::Input(format!(
            "--out: cannot create the folder {}: {e}",
            dir.display()
        ))
    })
}

/// Parses the arguments, runs the command, and maps errors to exit statuses (2 for bad input).
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    if let Err(e) = crate::scene::ranges::allow_outside(&cli.outside_range) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    if let Err(e) = check_out(cli.command.out()) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let result = match cli.command {
        Command::Analyze(a) => analyze::run(a),
        Command::Bound(a) => bound::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Run(a) => run::run(a),
        Command::Study(a) => study::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Inner(a) => inner::run(a),
        Command::Tune(a) => tune::run(a),
        Command::Sweep(a) => sweep::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(CliError::Runtime(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

/// The `--plant` choices: one plant, or all three.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantChoice {
    /// The paper's LPV model.
    Lpv,
    /// The full nonlinear model.
    Nonlinear,
    /// The Rapier rigid-body plant.
    Physics,
    /// All three, in that order.
    All,
}

impl PlantChoice {
    /// The plants chosen; `None` (no flag) is the scene's `default`.
    pub fn resolve(
        choice: Option<PlantChoice>,
        default: crate::plant::PlantKind,
    ) -> Vec<crate::plant::PlantKind> {
        use crate::plant::PlantKind;
        match choice {
            None => vec![default],
            Some(PlantChoice::Lpv) => vec![PlantKind::Lpv],
            Some(PlantChoice::Nonlinear) => vec![PlantKind::Nonlinear],
            Some(PlantChoice::Physics) => vec![PlantKind::Physics],
            Some(PlantChoice::All) => PlantKind::ALL.to_vec(),
        }
    }
}

/// A progress bar on stderr for a run of `total` simulated seconds, hidden when `quiet`: it
/// counts simulated time in seconds ("12.3/43.2 s simulated"), its position set in ms.
pub fn progress_bar(total: f64, label: &str, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new((total * 1000.0).round().max(1.0) as u64);
    let seconds = |ms: u64| format!("{:.1}", ms as f64 / 1000.0);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:>24} [{bar:30}] {sim_pos}/{sim_len} s simulated {elapsed}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .with_key(
            "sim_pos",
            move |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = w.write_str(&seconds(s.pos()));
            },
        )
        .with_key(
            "sim_len",
            move |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = w.write_str(&seconds(s.len().unwrap_or(0)));
            },
        )
        .progress_chars("=> "),
    );
    pb.set_prefix(label.to_string());
    pb
}

/// A progress bar on stderr counting `total` runs, hidden when `quiet`.
pub fn runs_bar(total: usize, label: &str, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(total as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:>24} [{bar:30}] {pos}/{len} runs {elapsed}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    pb.set_prefix(label.to_string());
    pb
}

/// A spinner on stderr for work without a count, hidden when `quiet`.
pub fn spinner(message: &str, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new_spinner();
    pb.set_message(message.to_string());
    pb.enable_steady_tick(std::time::Duration::from_millis(200));
    pb
}
