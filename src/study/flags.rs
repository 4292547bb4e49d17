//! Outcome flags: things that happened during a run without ending it, each with the time it
//! first happened.

use super::evaluate::SLIP_THRESHOLD;
use crate::sim::Record;
use serde::Serialize;

/// When each flagged event first happened, s (`None`: it never did).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Flags {
    /// The supply clamped the inner loop's output.
    pub saturation: Option<f64>,
    /// The physics plant's wheels actually slid (a wheel's force on its friction cone).
    pub slip: Option<f64>,
    /// A wheel's friction demand |F| / (mu N) exceeded 1 on a plant that holds its wheels
    /// whatever the force (lpv, nonlinear, physics with NoSlip): a real robot would slip there.
    pub grip_exceeded: Option<f64>,
    /// A driven wheel would have lifted (its load balance went negative).
    pub wheel_lift: Option<f64>,
}

impl Flags {
    /// The flags of a record.
    pub fn of(r: &Record) -> Flags {
        let first = |hit: &dyn Fn(usize) -> bool| (0..r.len()).find(|&i| hit(i)).map(|i| r.t[i]);
        Flags {
            saturation: first(&|i| r.saturated[i]),
            slip: first(&|i| r.sliding[i]),
            // A Coulomb wheel on its cone sits at a friction use of 1 to rounding: only a
            // demand beyond 1 by more than rounding counts.
            grip_exceeded: first(&|i| r.friction_use[i].abs() > SLIP_THRESHOLD * (1.0 + 1e-9)),
            wheel_lift: first(&|i| r.wheel_lift[i]),
        }
    }

    /// `+saturation`, `+slip`, `+grip_exceeded`, `+wheel_lift`, in that order, for the flags
    /// that are set.
    pub fn suffix(&self) -> String {
        let mut s = String::new();
        if self.saturation.is_some() {
            s.push_str("+saturation");
        }
        if self.slip.is_some() {
            s.push_str("+slip");
        }
        if self.grip_exceeded.is_some() {
            s.push_str("+grip_exceeded");
        }
        if self.wheel_lift.is_some() {
            s.push_str("+wheel_lift");
        }
        s
    }
}
