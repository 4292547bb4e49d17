//! Which plant a run uses, and the settings of the plants.

use super::WheelContact;
use serde::{Deserialize, Serialize};

/// Where the inner loop's speed and yaw rate come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Feedback {
    /// The wheel encoders, v = r (w_r + w_l)/2, omega = r (w_r - w_l)/d_w ([`super::Plant::encoder_motion`]):
    /// a spinning or sliding wheel fools the inner loop as on a real robot.
    #[default]
    Encoders,
    /// The true body motion of the axle centre ([`super::Plant::measurement`]).
    Body,
}

/// Which plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PlantKind {
    /// The paper's LPV model (eq. 3 re-linearised, eq. 1 kinematics).
    Lpv,
    /// The full nonlinear model (RK4).
    Nonlinear,
    /// The Rapier rigid-body simulation.
    Physics,
}

impl PlantKind {
    /// All three, in the order reports list them.
    pub const ALL: [PlantKind; 3] = [PlantKind::Lpv, PlantKind::Nonlinear, PlantKind::Physics];

    /// `lpv`, `nonlinear`, `physics`.
    pub fn name(&self) -> &'static str {
        match self {
            PlantKind::Lpv => "lpv",
            PlantKind::Nonlinear => "nonlinear",
            PlantKind::Physics => "physics",
        }
    }
}

/// Plant settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSettings {
    /// The plant `diffdrive run` uses without `--plant` (default Physics).
    #[serde(default = "default_plant")]
    pub default: PlantKind,
    /// Plant steps per inner-loop sample (default 1).
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// The LPV plant's re-linearisation period, s (default 1/15, the paper's outer rate).
    #[serde(default = "default_relin")]
    pub lpv_relinearize_period: f64,
    /// The physics plant's wheel contact (default Coulomb; the model plants cannot slip and
    /// ignore it).
    #[serde(default)]
    pub wheel_contact: WheelContact,
    /// What the inner loop measures (default the wheel encoders; identical to the body motion
    /// on the plants whose wheels cannot slip).
    #[serde(default)]
    pub feedback: Feedback,
}

fn default_plant() -> PlantKind {
    PlantKind::Physics
}
fn default_substeps() -> usize {
    1
}
fn default_relin() -> f64 {
    1.0 / 15.0
}

impl Default for PlantSettings {
    fn default() -> Self {
        PlantSettings {
            default: default_plant(),
            substeps: default_substeps(),
            lpv_relinearize_period: default_relin(),
            wheel_contact: WheelContact::default(),
            feedback: Feedback::default(),
        }
    }
}
