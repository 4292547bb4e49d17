//! The one place a sweep touches the run pipeline: run one case, return its [`CaseOutcome`].

use crate::scene::schema::PlantKind;
use crate::scene::Scene;
use crate::study::run::run_case;
use std::collections::BTreeMap;

/// What a run gives a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseOutcome {
    /// `completed`, `diverged`, `aborted`, with `+saturation` / `+slip` when they happened.
    pub outcome: String,
    /// The run's notes (divergence time, guideline warnings).
    pub notes: Vec<String>,
    /// Deterministic metrics (SI units).
    pub metrics: BTreeMap<String, f64>,
    /// Wall-clock measurements (ms), which differ between runs and are left out of comparisons.
    pub timings: BTreeMap<String, f64>,
}

/// Metrics that are wall-clock measurements.
fn is_timing(name: &str) -> bool {
    name.starts_with("mpc_step_ms")
}

/// Runs robot 0 of `scene` on `plant`.
pub fn run_one(scene: &Scene, plant: PlantKind) -> CaseOutcome {
    let r = run_case(scene, 0, plant, |_| {});
    let (timings, metrics) = r.metrics.into_iter().partition(|(k, _)| is_timing(k));
    CaseOutcome {
        outcome: r.outcome,
        notes: r.notes,
        metrics,
        timings,
    }
}
