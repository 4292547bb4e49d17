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
    /// A wheel's friction use exceeded 1: a real robot would slip there.
    pub slip: Option<f64>,
}

impl Flags {
    /// The flags of a record.
    pub fn of(r: &Record) -> Flags {
        let first = |hit: &dyn Fn(usize) -> bool| (0..r.len()).find(|&i| hit(i)).map(|i| r.t[i]);
        Flags {
            saturation: first(&|i| r.saturated[i]),
            slip: first(&|i| r.friction_use[i].abs() > SLIP_THRESHOLD),
        }
    }

    /// `+saturation`, `+slip`, in that order, for the flags that are set.
    pub fn suffix(&self) -> String {
        let mut s = String::new();
        if self.saturation.is_some() {
            s.push_str("+saturation");
        }
        if self.slip.is_some() {
            s.push_str("+slip");
        }
        s
    }
}
