//! How a run ended.

use serde::Serialize;

/// How a run ended. Serialised as `{"kind": "diverged", "t": .., "why": ..}`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// The task was done: the scripted sequence or the reference ran to its end, or the laps asked
    /// for were driven.
    Completed,
    /// The time limit came before the task was done (a race that did not finish its laps).
    TimedOut {
        /// When, s.
        t: f64,
    },
    /// The state became non-finite or ran away.
    Diverged {
        /// When, s.
        t: f64,
        /// What ran away.
        why: String,
    },
    /// The run was stopped for a reason of the task (the robot left the track, hit a wall).
    Aborted {
        /// When, s.
        t: f64,
        /// Why.
        why: String,
    },
}

impl Outcome {
    /// A short name: `completed`, `timed_out`, `diverged`, `aborted`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::TimedOut { .. } => "timed_out",
            Outcome::Diverged { .. } => "diverged",
            Outcome::Aborted { .. } => "aborted",
        }
    }

    /// True for [`Outcome::Completed`].
    pub fn is_completed(&self) -> bool {
        matches!(self, Outcome::Completed)
    }

    /// A sentence for a bad end (`None` when completed).
    pub fn describe(&self) -> Option<String> {
        match self {
            Outcome::Completed => None,
            Outcome::TimedOut { t } => Some(format!(
                "timed_out at t = {t:.3} s: the time limit came before the task was done"
            )),
            Outcome::Diverged { t, why } | Outcome::Aborted { t, why } => {
                Some(format!("{} at t = {t:.3} s: {why}", self.name()))
            }
        }
    }
}
