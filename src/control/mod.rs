//! Controllers. They see only measurements and commands, never which plant they drive.

pub mod pi;

pub use pi::{Discretization, PiController, PiGains};
