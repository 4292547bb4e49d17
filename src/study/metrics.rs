//! Typed metrics of one run. Every field's unit is in its doc; counts are integers. JSON keys are
//! the field names, flattened into one object (`CommonMetrics` fields beside the task's own).

use serde::Serialize;

/// Metrics every run has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct CommonMetrics {
    /// Largest |e_r - e_l| over the run, V.
    pub max_abs_delta_voltage: f64,
    /// When it happened, s.
    pub t_max_abs_delta_voltage: f64,
    /// Largest |e_r| or |e_l| over the run, V.
    pub max_abs_voltage: f64,
    /// When it happened, s.
    pub t_max_abs_voltage: f64,
    /// Largest friction use |F| / (mu N) of either wheel (0 when the plant cannot tell).
    pub max_friction_use: f64,
    /// When it happened, s (NaN, written as null, when the plant cannot tell).
    pub t_max_friction_use: f64,
    /// Share of inner samples at which the supply clamped the inner loop's output (0 to 1).
    pub saturated_fraction: f64,
    /// Largest |lateral slip| of the axle centre, m/s (0 on the plants that cannot slip).
    pub max_lateral_slip: f64,
    /// Largest |wheel slip| of either wheel, m/s (0 on the plants that cannot slip).
    pub max_wheel_slip: f64,
    /// Share of inner samples after a plant step in which a wheel was on its friction cone
    /// (0 to 1).
    pub sliding_fraction: f64,
    /// Simulated time at the last recorded sample, s.
    pub duration_s: f64,
    /// Lowest terminal voltage of the battery over the recorded samples, V (only with a
    /// battery).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_supply_voltage: Option<f64>,
    /// Charge drawn from the battery by the last recorded sample, A h (only with a battery).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub charge_used_ah: Option<f64>,
}

/// Metrics of a trajectory-tracking run (the paper's Figures 7-8 and claims C12, C13).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TrackingMetrics {
    /// Metrics every run has.
    #[serde(flatten)]
    pub common: CommonMetrics,
    /// ||x_e||_inf, m.
    pub max_abs_x_error: f64,
    /// When it happened, s.
    pub t_max_abs_x_error: f64,
    /// ||y_e||_inf, m.
    pub max_abs_y_error: f64,
    /// When it happened, s.
    pub t_max_abs_y_error: f64,
    /// ||theta_e||_inf, rad.
    pub max_abs_heading_error: f64,
    /// When it happened, s.
    pub t_max_abs_heading_error: f64,
    /// RMS of y_e over the run, m.
    pub rms_y_error: f64,
    /// By how much the peak |omega| exceeds the largest reference yaw rate, % of that rate.
    pub omega_overshoot: f64,
    /// When the peak |omega| happened, s.
    pub t_max_abs_omega: f64,
}

/// Metrics of a racing run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RacingMetrics {
    /// Metrics every run has.
    #[serde(flatten)]
    pub common: CommonMetrics,
    /// Time of the first completed lap, s (NaN, written as null, when no lap was completed).
    pub lap_time_s: f64,
    /// Laps completed.
    pub laps_completed: usize,
    /// Inner samples at which the chassis footprint was outside a border.
    pub track_violations: usize,
    /// Deepest excursion of the footprint beyond a border, m.
    pub max_violation_m: f64,
    /// MPC steps whose QP was not solved.
    pub qp_failures: usize,
    /// Re-initialisations from a rollout after a failed QP.
    pub mpc_reinitializations: usize,
    /// QP solves spent on those re-initialisations.
    pub mpc_reinit_solves: usize,
    /// MPC steps whose predicted axle centre crossed its own inset border line.
    pub mpc_inset_crossings: usize,
    /// Contacts of the chassis with a track wall (physics plant).
    pub wall_collisions: usize,
    /// Median wall time of one MPC step on this machine, ms.
    pub mpc_step_ms_median: f64,
    /// 99th percentile of the MPC step wall time, ms.
    pub mpc_step_ms_p99: f64,
    /// Longest MPC step, ms.
    pub mpc_step_ms_max: f64,
    /// The offline minimum-time reference lap of this robot and track, s (NaN, null, when not
    /// computed: `crate::bound`).
    pub reference_lap_s: f64,
    /// The certified lower bound on any lap, s (NaN, null, when not computed).
    pub lower_bound_s: f64,
    /// lap / reference - 1 (NaN, null, without a lap or a reference).
    pub gap_to_reference: f64,
    /// lap / lower bound (NaN, null, without a lap or a bound).
    pub ratio_to_bound: f64,
}

/// The metrics of a run, by task.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Metrics {
    /// A scripted command sequence.
    Commands(CommonMetrics),
    /// Trajectory tracking.
    Tracking(TrackingMetrics),
    /// Racing.
    Racing(RacingMetrics),
}

impl Metrics {
    /// The metrics every run has.
    pub fn common(&self) -> &CommonMetrics {
        match self {
            Metrics::Commands(c) => c,
            Metrics::Tracking(t) => &t.common,
            Metrics::Racing(r) => &r.common,
        }
    }

    /// The tracking metrics of a tracking run.
    pub fn tracking(&self) -> Option<&TrackingMetrics> {
        match self {
            Metrics::Tracking(t) => Some(t),
            _ => None,
        }
    }

    /// The racing metrics of a racing run.
    pub fn racing(&self) -> Option<&RacingMetrics> {
        match self {
            Metrics::Racing(r) => Some(r),
            _ => None,
        }
    }

    /// The metrics as a JSON object with sorted keys (non-finite values become null).
    pub fn to_json(&self) -> serde_json::Map<String, serde_json::Value> {
        match serde_json::to_value(self) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => serde_json::Map::new(),
        }
    }

    /// (key, value, unit) in key order, for text tables: counts as integers, non-finite
    /// values as `null` (as in the JSON), each with its unit from [`unit`].
    pub fn entries(&self) -> Vec<(String, String, &'static str)> {
        self.to_json()
            .into_iter()
            .map(|(k, v)| {
                let text = match (&v, v.as_u64(), v.as_f64()) {
                    (_, Some(n), _) => n.to_string(),
                    (_, None, Some(x)) => format!("{x:.6}"),
                    _ => v.to_string(),
                };
                let u = unit(&k);
                (k, text, u)
            })
            .collect()
    }
}

/// The unit of metric `key` as printed: `s`, `m`, `m/s`, `V`, `A h`, `rad`, `ms`, `%`, `1` for a
/// share from 0 to 1 (or a friction use |F| / (mu N)), `count` for an integer count; `?` for
/// a key this table does not know. `docs/json-units.md` lists the same.
pub fn unit(key: &str) -> &'static str {
    match key {
        k if k.starts_with("t_") || k.ends_with("_s") => "s",
        k if k.ends_with("_ms_median") || k.ends_with("_ms_p99") || k.ends_with("_ms_max") => "ms",
        "max_abs_delta_voltage" | "max_abs_voltage" | "min_supply_voltage" => "V",
        "charge_used_ah" => "A h",
        "max_abs_x_error" | "max_abs_y_error" | "rms_y_error" | "max_violation_m" => "m",
        "max_abs_heading_error" => "rad",
        "gap_to_reference" | "ratio_to_bound" => "1",
        "max_lateral_slip" | "max_wheel_slip" => "m/s",
        "omega_overshoot" => "%",
        "max_friction_use" | "saturated_fraction" | "sliding_fraction" => "1",
        "laps_completed"
        | "track_violations"
        | "qp_failures"
        | "mpc_reinitializations"
        | "mpc_reinit_solves"
        | "mpc_inset_crossings"
        | "wall_collisions" => "count",
        _ => "?",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_metric_key_has_a_unit_and_is_documented() {
        let docs = include_str!("../../docs/json-units.md");
        // A run with a battery has its two metrics too.
        let battery = CommonMetrics {
            min_supply_voltage: Some(24.0),
            charge_used_ah: Some(0.01),
            ..CommonMetrics::default()
        };
        for m in [
            Metrics::Commands(CommonMetrics::default()),
            Metrics::Commands(battery),
            Metrics::Tracking(TrackingMetrics::default()),
            Metrics::Racing(RacingMetrics::default()),
        ] {
            for (key, value, unit) in m.entries() {
                assert_ne!(unit, "?", "{key} has no unit");
                assert!(
                    docs.contains(&format!("`{key}`")),
                    "{key} is not in docs/json-units.md"
                );
                // Counts print as integers, the others with six decimals.
                assert_eq!(
                    unit == "count",
                    !value.contains('.'),
                    "{key} prints as {value}"
                );
            }
        }
    }
}
