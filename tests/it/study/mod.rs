//! Studies and verdicts (`src/study`).

mod claims;
mod guideline;
mod racing_verdicts;
mod verdicts;
