//! What an outer loop reports at each of its ticks, for the record: typed per controller, so
//! a reader names a signal (`y_e`, the MPC's progress) instead of looking up a string.

/// The tracker's values at a tick: the leader's pose and the errors of the command given.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackingTelemetry {
    /// Leader x, m.
    pub x_ref: f64,
    /// Leader y, m.
    pub y_ref: f64,
    /// Leader heading, rad.
    pub theta_ref: f64,
    /// Longitudinal error x_e (robot frame), m.
    pub x_e: f64,
    /// Lateral error y_e (robot frame), m.
    pub y_e: f64,
    /// Heading error theta_e, rad.
    pub theta_e: f64,
}

/// The racing MPC's values at a tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RacingTelemetry {
    /// Unwrapped progress along the centre line, m.
    pub progress: f64,
    /// Completed laps.
    pub laps: usize,
    /// QP failures so far.
    pub qp_failures: usize,
    /// Clarabel iterations of the last solve.
    pub iterations: u32,
    /// Slack of the last accepted plan, m.
    pub rho: f64,
    /// How far the chassis reaches beyond a border (0 inside the track), m.
    pub outside: f64,
}

/// An outer loop's report at a tick; the record holds it until the next tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Telemetry {
    /// Nothing to report (a scripted command sequence).
    #[default]
    None,
    /// The Lyapunov tracker's.
    Tracking(TrackingTelemetry),
    /// The racing MPC's.
    Racing(RacingTelemetry),
}

impl Telemetry {
    /// The tracker's values, if these are its.
    pub fn tracking(&self) -> Option<&TrackingTelemetry> {
        match self {
            Telemetry::Tracking(t) => Some(t),
            _ => None,
        }
    }

    /// The racing MPC's values, if these are its.
    pub fn racing(&self) -> Option<&RacingTelemetry> {
        match self {
            Telemetry::Racing(t) => Some(t),
            _ => None,
        }
    }
}
