//! One run as `diffdrive run` prints it: a JSON object (`--json`, units in
//! `docs/json-units.md`) or a text summary with units.

use crate::study::{Flags, RunResult};
use serde::Serialize;
use std::path::PathBuf;

/// The `run --json` object of one run. Serialised through `serde_json::Value`, so its keys come
/// out sorted.
#[derive(Serialize)]
struct RunJson<'a> {
    scene: &'a str,
    robot: &'a str,
    plant: &'a str,
    completed: bool,
    outcome: String,
    end: &'a crate::sim::Outcome,
    flags: &'a Flags,
    /// Outer-loop ticks simulated.
    outer_ticks: usize,
    notes: &'a [String],
    metrics: serde_json::Map<String, serde_json::Value>,
    /// A race's settings (`null` for other tasks).
    settings: &'a Option<serde_json::Value>,
    files: Vec<String>,
}

/// The `run --json` object of run `r` whose report went to `files`.
pub fn run_json(r: &RunResult, files: &[PathBuf]) -> serde_json::Value {
    let obj = RunJson {
        scene: &r.scene,
        robot: &r.robot,
        plant: r.plant.name(),
        completed: r.outcome.is_completed(),
        outcome: r.label(),
        end: &r.outcome,
        flags: &r.flags,
        outer_ticks: r.record.outer_tick.iter().filter(|&&b| b).count(),
        notes: &r.notes,
        metrics: r.metrics.to_json(),
        settings: &r.settings,
        files: files.iter().map(|f| f.display().to_string()).collect(),
    };
    serde_json::to_value(&obj).unwrap_or(serde_json::Value::Null)
}

/// Run `r` as text: the outcome line, the notes, then each metric with its unit (counts as
/// integers, without a unit).
pub fn run_text(r: &RunResult) -> String {
    let mut out = format!(
        "{} / {} on {}: {}\n",
        r.scene,
        r.robot,
        r.plant.name(),
        r.label()
    );
    for n in &r.notes {
        out.push_str(&format!("  {n}\n"));
    }
    for (k, v, unit) in r.metrics.entries() {
        let unit = if unit == "count" { "" } else { unit };
        out.push_str(&format!("  {k:<24} {v} {unit}\n"));
    }
    out
}
