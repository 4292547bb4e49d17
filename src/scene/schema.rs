//! The scene file: which robots, which inner loop, which plant settings, and which task
//! (a scripted command sequence, trajectory tracking, or racing). RON, unknown fields rejected.
//!
//! ```ron
//! Scene(
//!     name: "tracking-p1-d1-pi5",
//!     robots: [ RobotCase(name: "p1", file: "../robots/p1.ron", gains: D1) ],
//!     inner: Inner(rate_hz: 1000.0, discretization: Tustin),   // optional, these are defaults
//!     plant: PlantSettings(default: Physics, substeps: 1, lpv_relinearize_period: 0.0666667),
//!     task: Tracking(rate_hz: 15.0, gains: Design(zeta_1: 0.7071, omega_n1: 1.27, zeta_2: 0.7071,
//!                    omega_n2: 3.8, v_r: 2.0, omega_r: 2.0),
//!                    reference: Reference(speed: 2.0, segments: [Line(length: 4.0), ...])),
//! )
//! ```

use crate::control::tracking::{TrackingDesign, TrackingGains};
use crate::control::{Discretization, PiGains};
use crate::plant::PlantSettings;
use crate::reference::Reference;
use serde::{Deserialize, Serialize};

/// A whole scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
pub struct SceneSpec {
    /// A short name, used in reports and output file names.
    pub name: String,
    /// The robots the scene runs, each with its inner-loop gains.
    pub robots: Vec<RobotCase>,
    /// The inner loop's rate and discretisation.
    #[serde(default)]
    pub inner: InnerSpec,
    /// Plant settings.
    #[serde(default)]
    pub plant: PlantSettings,
    /// What to do.
    pub task: Task,
    /// How the robot starts (default: `Rest` for a command sequence, `AtSpeed` for tracking and
    /// racing).
    #[serde(default)]
    pub start: Option<Start>,
    /// Sensing and actuation effects (default none: exact sensing, instant exact actuation).
    #[serde(default)]
    pub effects: crate::plant::effects::EffectsSpec,
}

/// How a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Start {
    /// At rest at the task's start pose, the inner loop's integrators empty.
    Rest,
    /// At the task's speed (tracking: the reference speed; racing: the MPC's v_max) on a
    /// straight line at the start pose, in the equilibrium of eq. (3) for that speed, with the
    /// inner loop's integrators holding the equilibrium voltages (a bumpless start). So a race
    /// is not dominated by its launch from standstill.
    AtSpeed,
}

/// One robot of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotCase {
    /// A short name (`p1`, `p2`).
    pub name: String,
    /// The robot file, relative to the scene file.
    pub file: String,
    /// Overrides the robot file's `cg_offset`, m.
    #[serde(default)]
    pub cg_offset: Option<f64>,
    /// The inner-loop gains.
    pub gains: GainsSpec,
}

/// Inner-loop gains: one of the paper's designs or explicit values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum GainsSpec {
    /// The paper's D-I (g1 10.8, z1 12.5, g2 10, z2 16.5).
    D1,
    /// The paper's D-II (g1 10.8, z1 12.5, g2 8.5, z2 3.5).
    D2,
    /// Explicit gains.
    Gains(PiGains),
}

impl GainsSpec {
    /// The gains.
    pub fn gains(&self) -> PiGains {
        match self {
            GainsSpec::D1 => PiGains::D1,
            GainsSpec::D2 => PiGains::D2,
            GainsSpec::Gains(g) => *g,
        }
    }
}

/// The inner loop in a simulation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Inner")]
pub struct InnerSpec {
    /// Rate, Hz (default 1000).
    #[serde(default = "default_inner_rate")]
    pub rate_hz: f64,
    /// How K(s) is discretised (default Tustin).
    #[serde(default)]
    pub discretization: Discretization,
}

fn default_inner_rate() -> f64 {
    1000.0
}

impl Default for InnerSpec {
    fn default() -> Self {
        InnerSpec {
            rate_hz: default_inner_rate(),
            discretization: Discretization::Tustin,
        }
    }
}

/// What the scene does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
// Rejects unknown fields inside every struct variant.
#[serde(deny_unknown_fields)]
pub enum Task {
    /// A scripted sequence of (v_c, omega_c) commands fed straight to the inner loop (the
    /// validation manoeuvres).
    Commands {
        /// The pieces, played in order.
        sequence: Vec<CommandPiece>,
    },
    /// Trajectory tracking with the Lyapunov tracker.
    Tracking {
        /// Outer-loop rate, Hz (default 15).
        #[serde(default = "default_outer_rate")]
        rate_hz: f64,
        /// The tracker's gains.
        gains: TrackingGainsSpec,
        /// The path to follow.
        reference: Reference,
    },
    /// Racing with the progress-maximising MPC.
    Racing {
        /// The track file, relative to the scene file.
        track: String,
        /// Scale factor applied to the track's coordinates (default: the track file's
        /// `intended_scale`; the bundled tracks were made for 1:43 cars and say 5.0, which suits
        /// our 28 x 25 cm robot).
        #[serde(default)]
        scale: Option<f64>,
        /// Laps to drive (default 1).
        #[serde(default = "default_laps")]
        laps: usize,
        /// Longest run, s (default 120).
        #[serde(default = "default_max_time")]
        max_time: f64,
        /// The MPC's settings (defaults: the paper's).
        #[serde(default)]
        mpc: MpcSpec,
        /// What a chassis corner beyond a border does: `Stop` (default) ends the race as
        /// off_track there, on every plant (on the physics plant a wall stops it first); `Count`
        /// counts the violations and lets the race go on.
        #[serde(default)]
        track_limits: crate::sim::TrackLimitMode,
    },
}

fn default_laps() -> usize {
    1
}
fn default_max_time() -> f64 {
    120.0
}

pub use super::mpc_spec::MpcSpec;

/// Largest accepted horizon (the MPC's own limit).
pub const MAX_HORIZON: usize = crate::control::mpc::MAX_HORIZON;

fn default_outer_rate() -> f64 {
    15.0
}

/// Tracker gains: from the paper's design guideline, or explicit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TrackingGainsSpec {
    /// Designed from (zeta_1, omega_n1, zeta_2, omega_n2, v_r, omega_r).
    Design(TrackingDesign),
    /// Explicit (k_x, k_y, k_theta).
    Gains(TrackingGains),
}

/// One piece of a scripted command sequence.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
// Rejects unknown fields inside every struct variant.
#[serde(deny_unknown_fields)]
pub enum CommandPiece {
    /// Hold (v_c, omega_c) for `duration` seconds.
    Hold {
        /// Duration, s.
        duration: f64,
        /// Commanded speed, m/s.
        v_c: f64,
        /// Commanded yaw rate, rad/s.
        omega_c: f64,
    },
    /// A linear-frequency chirp in omega_c about `omega_c` with `amplitude`, from `f0_hz` to
    /// `f1_hz`, at constant v_c.
    Sweep {
        /// Duration, s.
        duration: f64,
        /// Commanded speed, m/s.
        v_c: f64,
        /// Mean yaw-rate command, rad/s.
        omega_c: f64,
        /// Amplitude of the chirp, rad/s.
        amplitude: f64,
        /// Start frequency, Hz.
        f0_hz: f64,
        /// End frequency, Hz.
        f1_hz: f64,
    },
}

impl CommandPiece {
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        match *self {
            CommandPiece::Hold { duration, .. } | CommandPiece::Sweep { duration, .. } => duration,
        }
    }

    /// The command `tau` seconds into the piece.
    pub fn at(&self, tau: f64) -> (f64, f64) {
        match *self {
            CommandPiece::Hold { v_c, omega_c, .. } => (v_c, omega_c),
            CommandPiece::Sweep {
                duration,
                v_c,
                omega_c,
                amplitude,
                f0_hz,
                f1_hz,
            } => {
                let k = (f1_hz - f0_hz) / duration;
                let phase = 2.0 * std::f64::consts::PI * (f0_hz * tau + 0.5 * k * tau * tau);
                (v_c, omega_c + amplitude * phase.sin())
            }
        }
    }
}

/// The command of a sequence at time `t` (the last piece's end value after the end).
pub fn sequence_at(seq: &[CommandPiece], t: f64) -> (f64, f64) {
    let mut start = 0.0;
    for p in seq {
        if t < start + p.duration() {
            return p.at(t - start);
        }
        start += p.duration();
    }
    seq.last().map(|p| p.at(p.duration())).unwrap_or((0.0, 0.0))
}
