//! Studies: running scenes and computing what the reports show.

pub mod maps;
pub mod run;

pub use run::{run_case, RunResult};
