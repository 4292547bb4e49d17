//! Controllers. They see only measurements and commands, never which plant they drive.

pub mod closed_loop;
pub mod loop_analysis;
pub mod pi;
pub mod tracking;

pub use closed_loop::{DiscreteInnerLoop, InnerClosedLoop};
pub use loop_analysis::{
    closed_loop_system, ChannelMetrics, LoopAnalysis, LoopTransfers, PaperTable2, Peak, Peaks,
};
pub use pi::{Discretization, PiController, PiGains};
pub use tracking::{TrackingController, TrackingDesign, TrackingGains};
