//! The sweep file: a base scene, axes over scene or robot fields named by path, the plants, the
//! sampling (a full grid or a seeded Sobol sample) and the objectives of the trade-off figure.
//!
//! ```ron
//! Sweep(
//!     name: "cg-vs-grip",
//!     base: "../racing/p2-d2-orca.ron",
//!     axes: [
//!         Axis(field: "robots[0].robot.cg_offset", values: Range(from: -0.06, to: 0.06, steps: 13)),
//!         Axis(field: "task.mpc.horizon", values: List([15, 25])),
//!     ],
//!     plants: [Lpv, Physics],
//!     samples: Grid,            // or Sobol(count: 256, seed: 1)
//! )
//! ```

use crate::plant::PlantKind;
use serde::{Deserialize, Serialize};

/// A whole sweep file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Sweep")]
pub struct SweepSpec {
    /// A short name, used in reports.
    pub name: String,
    /// The base scene file, relative to the sweep file.
    pub base: String,
    /// The swept fields, at least one.
    pub axes: Vec<Axis>,
    /// The plants every sample runs on (default `[Lpv]`).
    #[serde(default = "default_plants")]
    pub plants: Vec<PlantKind>,
    /// How the samples are chosen (default `Grid`).
    #[serde(default)]
    pub samples: Samples,
    /// The objectives of the trade-off figure (default: minimise `lap_time_s`, minimise
    /// `max_abs_delta_voltage`, maximise `stability_margin`).
    #[serde(default = "default_objectives")]
    pub objectives: Vec<Objective>,
    /// Yaw rate of the operating point at which the model's stability facts are computed, rad/s
    /// (default 1.2, the yaw rate of the paper's Figure 2).
    #[serde(default = "default_omega")]
    pub stability_omega: f64,
}

/// One swept field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The field path, e.g. `robots[0].cg_offset` (the scene's override),
    /// `robots[0].robot.contact.friction_coefficient` (a field of the robot file that
    /// `robots[0]` references) or `task.mpc.horizon`.
    pub field: String,
    /// The values it takes.
    pub values: Values,
}

/// The values of an axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Values {
    /// `steps` evenly spaced values from `from` to `to` inclusive (`steps` = 1 gives `from`).
    Range {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of values, at least 1.
        steps: usize,
    },
    /// Explicit values (numbers, booleans or strings).
    List(Vec<serde_json::Value>),
}

impl Values {
    /// The values, in order.
    pub fn expand(&self) -> Vec<serde_json::Value> {
        match self {
            Values::Range { from, to, steps } => (0..*steps)
                .map(|i| {
                    let v = if *steps == 1 {
                        *from
                    } else {
                        from + (to - from) * i as f64 / (*steps - 1) as f64
                    };
                    serde_json::Value::from(v)
                })
                .collect(),
            Values::List(v) => v.clone(),
        }
    }
}

/// How samples are drawn from the axes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Samples {
    /// Every combination of the axes' values (the last axis varies fastest).
    #[default]
    Grid,
    /// `count` points of the Sobol sequence (digitally shifted by `seed`), each coordinate
    /// choosing one of its axis's values.
    Sobol {
        /// Number of samples, at least 1.
        count: usize,
        /// Seed of the digital shift (0: the unshifted sequence).
        seed: u64,
    },
}

/// One objective of the trade-off figure: a metric or stability key and its direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Objective {
    /// Smaller is better.
    Minimize(String),
    /// Larger is better.
    Maximize(String),
}

impl Objective {
    /// The key it reads (see [`crate::sweep::results::CaseResult::value`]).
    pub fn key(&self) -> &str {
        match self {
            Objective::Minimize(k) | Objective::Maximize(k) => k,
        }
    }

    /// The value to minimise: the key's value, negated for `Maximize`.
    pub fn cost(&self, v: f64) -> f64 {
        match self {
            Objective::Minimize(_) => v,
            Objective::Maximize(_) => -v,
        }
    }
}

fn default_plants() -> Vec<PlantKind> {
    vec![PlantKind::Lpv]
}

fn default_objectives() -> Vec<Objective> {
    vec![
        Objective::Minimize("lap_time_s".into()),
        Objective::Minimize("max_abs_delta_voltage".into()),
        Objective::Maximize("stability_margin".into()),
    ]
}

fn default_omega() -> f64 {
    1.2
}

/// The objective keys a result can have: every metric `study::run` computes, and the stability
/// facts of [`crate::sweep::stability`].
pub const KNOWN_KEYS: &[&str] = &[
    "lap_time_s",
    "laps_completed",
    "track_violations",
    "max_violation_m",
    "qp_failures",
    "wall_collisions",
    "max_abs_delta_voltage",
    "max_abs_voltage",
    "max_friction_use",
    "saturated_fraction",
    "duration_s",
    "max_abs_x_error",
    "max_abs_y_error",
    "max_abs_heading_error",
    "rms_y_error",
    "omega_overshoot",
    "stability_margin",
    "max_real_pole",
    "boundary_speed",
];
