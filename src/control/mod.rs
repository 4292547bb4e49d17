//! Controllers. They see only measurements and commands, never which plant they drive.

pub mod closed_loop;
pub mod mpc;
pub mod pi;
pub mod tracking;

pub use closed_loop::{DiscreteInnerLoop, InnerClosedLoop};
pub use pi::{Discretization, PiController, PiGains};
pub use tracking::{TrackingController, TrackingDesign, TrackingGains};
