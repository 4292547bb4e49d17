//! The JSON files `reproduce` writes: `claims.json` (every claim per variant) and
//! `timings.json` (the wall-clock times kept out of the report). Serialised through
//! `serde_json::Value`, so their keys come out sorted; the fields are listed in that order.
//! Non-finite numbers come out as `null`.

use crate::plant::PlantKind;
use crate::study::claims::Claim;
use crate::study::racing::RacingRow;
use serde::Serialize;
use serde_json::Value;

/// The claims of one robot variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VariantClaims {
    /// Every claim as [`Claim::to_json`] gives it.
    pub claims: Vec<Value>,
    /// What the variant is.
    pub description: String,
    /// Variant name (its folder under the output directory).
    pub variant: String,
}

impl VariantClaims {
    /// The claims `claims` of `variant`, described by `description`.
    pub fn new(variant: &str, description: &str, claims: &[Claim]) -> Self {
        VariantClaims {
            claims: claims.iter().map(Claim::to_json).collect(),
            description: description.to_string(),
            variant: variant.to_string(),
        }
    }
}

/// The `claims.json` file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClaimsFile {
    /// The first variant's claims (the robots as given).
    pub claims: Vec<Value>,
    /// Every variant's claims.
    pub variants: Vec<VariantClaims>,
}

impl ClaimsFile {
    /// The file of `variants`, the first of which gives the top-level `claims`.
    pub fn new(variants: Vec<VariantClaims>) -> Self {
        ClaimsFile {
            claims: variants.first().map_or(Vec::new(), |v| v.claims.clone()),
            variants,
        }
    }
}

/// The MPC step times of one racing run, ms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RacingTiming {
    /// Prediction horizon H_p, steps.
    pub horizon: usize,
    /// Longest MPC step, ms.
    pub mpc_step_ms_max: f64,
    /// Median MPC step, ms.
    pub mpc_step_ms_median: f64,
    /// 99th-percentile MPC step, ms.
    pub mpc_step_ms_p99: f64,
    /// Plant name.
    pub plant: &'static str,
    /// Robot name.
    pub robot: &'static str,
}

/// The MPC step times (ms: median, p99, max) of every racing run that has racing metrics,
/// plant by plant.
pub fn racing_timings(racing: &[(PlantKind, Vec<RacingRow>)]) -> Vec<RacingTiming> {
    let mut out = Vec::new();
    for (p, runs) in racing {
        for r in runs {
            if let Some(m) = r.result.metrics.racing() {
                out.push(RacingTiming {
                    horizon: r.horizon,
                    mpc_step_ms_max: m.mpc_step_ms_max,
                    mpc_step_ms_median: m.mpc_step_ms_median,
                    mpc_step_ms_p99: m.mpc_step_ms_p99,
                    plant: p.name(),
                    robot: r.robot,
                });
            }
        }
    }
    out
}

/// The timings of one robot variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VariantTimings {
    /// The racing runs' MPC step times.
    pub racing: Vec<RacingTiming>,
    /// Variant name.
    pub variant: String,
}

/// The `timings.json` file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimingsFile {
    /// Every variant's timings.
    pub variants: Vec<VariantTimings>,
    /// Wall-clock time of the whole `reproduce` run, s.
    pub wall_time_s: f64,
}
