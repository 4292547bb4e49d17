//! The one place a sweep touches the run pipeline: run one case, return its [`CaseOutcome`].

use crate::plant::PlantKind;
use crate::scene::Scene;
use crate::study::run::run_case;
use serde_json::Value;
use std::collections::BTreeMap;

/// What a run gives a sweep, as JSON of the pipeline's typed values.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseOutcome {
    /// The typed [`crate::sim::Outcome`]: `{"kind": "completed"}`, `{"kind": "diverged", "t",
    /// "why"}`, ...
    pub outcome: Value,
    /// The typed [`crate::study::flags::Flags`]: when saturation and slip first happened, s.
    pub flags: Value,
    /// The outcome's name (`completed`, `off_track`, ...).
    pub label: String,
    /// The run's notes (guideline warnings, how a bad end happened).
    pub notes: Vec<String>,
    /// The typed [`crate::study::Metrics`] as a JSON object, without its wall-clock fields.
    pub metrics: BTreeMap<String, Value>,
    /// The metrics' wall-clock fields (ms), which differ between runs and are left out of
    /// comparisons.
    pub timings: BTreeMap<String, f64>,
}

/// Metrics that are wall-clock measurements.
fn is_timing(name: &str) -> bool {
    name.starts_with("mpc_step_ms")
}

/// Runs robot 0 of `scene` on `plant`; a race that completes a lap gets its lap-time bounds
/// ([`crate::study::lap_gap`]) through the cache in `bounds_cache`, when one is given.
pub fn run_one(
    scene: &Scene,
    plant: PlantKind,
    bounds_cache: Option<&std::path::Path>,
) -> CaseOutcome {
    let mut r = run_case(scene, 0, plant, |_| {});
    if let Some(dir) = bounds_cache {
        // A bound that cannot be computed leaves the case's gaps null, as in `run`.
        let _ = crate::study::lap_gap::attach_if_lapped(&mut r, scene, 0, dir);
    }
    let mut metrics = BTreeMap::new();
    let mut timings = BTreeMap::new();
    for (k, v) in r.metrics.to_json() {
        if is_timing(&k) {
            if let Some(t) = v.as_f64() {
                timings.insert(k, t);
            }
        } else {
            metrics.insert(k, v);
        }
    }
    CaseOutcome {
        outcome: serde_json::to_value(&r.outcome).unwrap_or(Value::Null),
        flags: serde_json::to_value(r.flags).unwrap_or(Value::Null),
        label: r.label(),
        notes: r.notes,
        metrics,
        timings,
    }
}
