//! The outer loop's interface: whatever sets (v_c, omega_c) for the inner loop — the Lyapunov
//! tracker, the racing MPC or a scripted sequence — sees only a [`Measurement`].

use super::Telemetry;
use crate::plant::Measurement;

/// The command the outer loop sends the inner loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Commanded speed v_c, m/s.
    pub v_c: f64,
    /// Commanded yaw rate omega_c, rad/s.
    pub omega_c: f64,
}

/// An outer-loop controller (tracking, racing MPC, or a scripted command sequence).
pub trait OuterLoop: Send {
    /// The command for the next outer period, from the current measurement.
    fn command(&mut self, m: &Measurement) -> Command;
    /// What to record at each outer tick (held between ticks), e.g. tracking errors.
    fn telemetry(&self) -> Telemetry {
        Telemetry::None
    }
    /// Where the task stands at measurement `m`, asked at every outer tick before
    /// [`OuterLoop::command`]: anything but [`OuterStatus::Running`] ends the run.
    fn status(&self, _m: &Measurement) -> OuterStatus {
        OuterStatus::Running
    }
}

/// Where an outer loop's task stands; the simulator ends the run on anything but `Running`.
#[derive(Clone, Debug, PartialEq)]
pub enum OuterStatus {
    /// The task goes on.
    Running,
    /// The task is over (reference finished, laps done): the run completes.
    Finished,
    /// The outer loop stops the run for a reason of the task (e.g. the robot left the track).
    Aborted(String),
    /// Something blew up inside the controller (a non-finite or runaway prediction): the run
    /// ends as diverged, not aborted.
    Diverged(String),
}

/// A scripted outer loop: a piecewise-defined command as a function of time.
pub struct ScriptedCommands<F: Fn(f64) -> Command + Send>(pub F);

impl<F: Fn(f64) -> Command + Send> OuterLoop for ScriptedCommands<F> {
    fn command(&mut self, m: &Measurement) -> Command {
        (self.0)(m.t)
    }
}
