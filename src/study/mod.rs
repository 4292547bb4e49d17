//! Studies: running scenes and computing what the reports show.

pub mod claim_rules;
pub mod claims;
pub mod effects;
pub mod evaluate;
pub mod flags;
pub mod grip_map;
pub mod lap_gap;
pub mod maps;
pub mod metrics;
pub mod observers;
pub mod plant_analysis;
pub mod racing;
pub mod run;
pub mod slide_onset;
pub mod study_summary;
pub mod tracking;
pub mod validate;
pub mod validate_study;
pub mod validate_summary;
pub mod verdict;

pub use flags::Flags;
pub use metrics::{CommonMetrics, Metrics, RacingMetrics, TrackingMetrics};
pub use run::{run_case, run_case_with, RunOptions, RunResult};
