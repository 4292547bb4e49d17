//! Controllers. They see only measurements and commands, never which plant they drive.

pub mod closed_loop;
pub mod mpc;
pub mod pi;

pub use closed_loop::InnerClosedLoop;
pub use pi::{Discretization, PiController, PiGains};
