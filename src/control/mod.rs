//! Controllers. They see only measurements and commands, never which plant they drive.

pub mod closed_loop;
pub mod hinf_tuning;
pub mod inner_margins;
pub mod loop_analysis;
pub mod mpc;
pub mod outer;
pub mod pi;
pub mod telemetry;
pub mod tracking;
pub mod weights;

pub use closed_loop::{DiscreteInnerLoop, InnerClosedLoop};
pub use hinf_tuning::{tune, StartResult, TuneError, TuneOptions, TuneResult, TuningProblem};
pub use inner_margins::InnerMargins;
pub use loop_analysis::{
    closed_loop_system, ChannelMetrics, LoopAnalysis, LoopTransfers, PaperTable2, Peak, Peaks,
};
pub use outer::{Command, OuterLoop, OuterStatus, ScriptedCommands};
pub use pi::{Discretization, PiController, PiGains};
pub use telemetry::{RacingTelemetry, Telemetry, TrackingTelemetry};
pub use tracking::{TrackingController, TrackingDesign, TrackingGains};
pub use weights::{Weight, Weights};
