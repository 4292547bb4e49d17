//! Studies: running scenes and computing what the reports show.

pub mod claims;
pub mod maps;
pub mod racing;
pub mod run;
pub mod tracking;
pub mod validate;
pub mod verdict;

pub use run::{run_case, RunResult};
