//! The `study tracking --json` and `study racing --json` objects (also written as
//! `tracking.json` and `racing.json`): one row per run and one verdict per claim per plant.
//! Serialised through `serde_json::Value`, so their keys come out sorted; the fields are listed
//! in that order. Non-finite numbers come out as `null`; metric units are in
//! `docs/json-units.md`.

use super::racing::RacingRow;
use super::tracking::{ClaimVerdict, TrackingRow, TABLE};
use super::verdict::Verdict;
use crate::plant::PlantKind;
use serde::Serialize;
use std::collections::BTreeMap;

/// The verdict on one claim on one plant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VerdictRow {
    /// Claim id (`C12`, ...).
    pub claim: &'static str,
    /// Plant name.
    pub plant: &'static str,
    /// Why: the measured numbers behind the verdict.
    pub reasons: Vec<String>,
    /// Verdict label.
    pub verdict: &'static str,
}

impl VerdictRow {
    /// The verdict `verdict` on `claim` on `plant` with its `reasons`.
    pub fn new(
        claim: &'static str,
        plant: PlantKind,
        verdict: Verdict,
        reasons: &[String],
    ) -> Self {
        VerdictRow {
            claim,
            plant: plant.name(),
            reasons: reasons.to_vec(),
            verdict: verdict.label(),
        }
    }
}

impl From<&ClaimVerdict> for VerdictRow {
    fn from(v: &ClaimVerdict) -> Self {
        VerdictRow::new(v.claim, v.plant, v.verdict, &v.reasons)
    }
}

/// One run of the tracking study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackingRunRow {
    /// Largest corner curvature of the scene's reference, rad/m.
    pub curvature: f64,
    /// Design name (`D-I`, `D-II`).
    pub design: &'static str,
    /// The study's table metrics by key (`null` where the run has no tracking metrics).
    pub metrics: BTreeMap<&'static str, f64>,
    /// Outcome label of the run.
    pub outcome: String,
    /// Plant name.
    pub plant: &'static str,
}

impl TrackingRunRow {
    /// Row `r` of the study on `plant`.
    pub fn new(plant: PlantKind, r: &TrackingRow) -> Self {
        let metrics = TABLE
            .iter()
            .map(|(m, get)| (*m, r.result.metrics.tracking().map_or(f64::NAN, get)))
            .collect();
        TrackingRunRow {
            curvature: r.curvature,
            design: r.design,
            metrics,
            outcome: r.result.label(),
            plant: plant.name(),
        }
    }
}

/// The whole `study tracking --json` object.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TrackingSummary {
    /// Every run, plant by plant.
    pub rows: Vec<TrackingRunRow>,
    /// The verdicts on C12 and C13, plant by plant.
    pub verdicts: Vec<VerdictRow>,
}

/// One run of the racing study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RacingRunRow {
    /// Prediction horizon H_p, steps.
    pub horizon: usize,
    /// Every metric of the run (units in `docs/json-units.md`).
    pub metrics: serde_json::Map<String, serde_json::Value>,
    /// Outcome label of the run.
    pub outcome: String,
    /// Plant name.
    pub plant: &'static str,
    /// Robot name (`P1`, `P2`).
    pub robot: &'static str,
}

impl RacingRunRow {
    /// Row `r` of the study on `plant`.
    pub fn new(plant: PlantKind, r: &RacingRow) -> Self {
        RacingRunRow {
            horizon: r.horizon,
            metrics: r.result.metrics.to_json(),
            outcome: r.result.label(),
            plant: plant.name(),
            robot: r.robot,
        }
    }
}

/// The whole `study racing --json` object.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RacingSummary {
    /// The horizons run, steps.
    pub horizons: Vec<usize>,
    /// Every run, plant by plant, sorted by robot then horizon.
    pub rows: Vec<RacingRunRow>,
    /// The verdicts on C14 and C15, plant by plant.
    pub verdicts: Vec<VerdictRow>,
}
