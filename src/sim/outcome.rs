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
    /// A chassis corner went beyond a track border on a plant without walls (the track-limit
    /// rule, [`super::TrackLimits`]).
    OffTrack {
        /// When, s.
        t: f64,
        /// Where along the centre line, m.
        s: f64,
        /// How far beyond the border, m.
        depth: f64,
    },
    /// The run was stopped for a reason of the task (the robot hit a wall, the controller
    /// gave up).
    Aborted {
        /// When, s.
        t: f64,
        /// Why.
        why: String,
    },
}

impl Outcome {
    /// A short name: `completed`, `timed_out`, `diverged`, `off_track`, `aborted`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::TimedOut { .. } => "timed_out",
            Outcome::Diverged { .. } => "diverged",
            Outcome::OffTrack { .. } => "off_track",
            Outcome::Aborted { .. } => "aborted",
        }
    }

    /// When the run ended early (`None` when completed).
    pub fn time(&self) -> Option<f64> {
        match self {
            Outcome::Completed => None,
            Outcome::TimedOut { t }
            | Outcome::OffTrack { t, .. }
            | Outcome::Diverged { t, .. }
            | Outcome::Aborted { t, .. } => Some(*t),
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
            Outcome::OffTrack { t, s, depth } => Some(format!(
                "off_track at t = {t:.3} s: a chassis corner {depth:.3} m beyond the border at \
                 s = {s:.2} m"
            )),
            Outcome::Diverged { t, why } | Outcome::Aborted { t, why } => {
                Some(format!("{} at t = {t:.3} s: {why}", self.name()))
            }
        }
    }
}
