//! Sweeps (`src/sweep`).

mod cli;
mod errors;
mod merge_checks;
mod sobol_strata;
mod stability;
