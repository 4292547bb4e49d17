//! Outcome flags: things that happened during a run without ending it, each with the time it
//! first happened.

use super::evaluate::SLIP_THRESHOLD;
use crate::sim::Record;
use serde::Serialize;

/// The first occurrence of a flagged event: when, where along the centre line (races only),
/// and whether the run ended because of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FlagEvent {
    /// Time, s.
    pub t: f64,
    /// Arc length of the axle centre's projection on the track's centre line, m (`None`
    /// without a track).
    pub s: Option<f64>,
    /// True when this event is the cause of the run's end.
    pub ended_run: bool,
}

/// The first occurrence of each flagged event (`None`: it never happened).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Flags {
    /// The supply clamped the inner loop's output.
    pub saturation: Option<FlagEvent>,
    /// The physics plant's wheels actually slid (a wheel's force on its friction cone).
    pub slip: Option<FlagEvent>,
    /// A wheel's friction demand |F| / (mu N) exceeded 1 on a plant that holds its wheels
    /// whatever the force (lpv, nonlinear, physics with NoSlip): a real robot would slip there.
    pub grip_exceeded: Option<FlagEvent>,
    /// A driven wheel would have lifted (its load balance went negative).
    pub wheel_lift: Option<FlagEvent>,
    /// A chassis corner went beyond a track border (the track-limit rule).
    pub off_track: Option<FlagEvent>,
    /// The chassis hit a track wall (physics plant).
    pub wall: Option<FlagEvent>,
}

impl Flags {
    /// The flags of a record; `s_of` gives the centre-line arc length of a position (races),
    /// `first_violation` the track-limit rule's first violation, if any.
    pub fn of(
        r: &Record,
        mut s_of: Option<&mut dyn FnMut(f64, f64) -> f64>,
        first_violation: Option<crate::sim::Violation>,
    ) -> Flags {
        let outcome = r.outcome.clone().unwrap_or(crate::sim::Outcome::Completed);
        let mut at = |i: usize, ended_run: bool| FlagEvent {
            t: r.t[i],
            s: s_of.as_mut().map(|f| f(r.x[i], r.y[i])),
            ended_run,
        };
        let first = |hit: &dyn Fn(usize) -> bool| (0..r.len()).find(|&i| hit(i));
        let saturation = first(&|i| r.saturated[i]).map(|i| at(i, false));
        let slip = first(&|i| r.sliding[i]).map(|i| at(i, false));
        // A Coulomb wheel on its cone sits at a friction use of 1 to rounding: only a demand
        // beyond 1 by more than rounding counts.
        let grip_exceeded = first(&|i| r.friction_use[i].abs() > SLIP_THRESHOLD * (1.0 + 1e-9))
            .map(|i| at(i, false));
        let wheel_lift = first(&|i| r.wheel_lift[i]).map(|i| at(i, false));
        let off_track = first_violation.map(|v| FlagEvent {
            t: v.t,
            s: Some(v.s),
            ended_run: matches!(outcome, crate::sim::Outcome::OffTrack { .. }),
        });
        let wall = r.events.first().map(|e| match e {
            crate::plant::PlantEvent::Collision { t, x, y } => FlagEvent {
                t: *t,
                s: s_of.as_mut().map(|f| f(*x, *y)),
                ended_run: matches!(&outcome, crate::sim::Outcome::Aborted { t: te, why }
                    if te == t && why.contains("wall")),
            },
        });
        Flags {
            saturation,
            slip,
            grip_exceeded,
            wheel_lift,
            off_track,
            wall,
        }
    }
}
