//! Studies and verdicts (`src/study`).

mod claims;
mod guideline;
mod lap_gap;
mod racing_verdicts;
mod verdicts;
