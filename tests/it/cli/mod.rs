//! The command line end to end (`src/cli`): exit statuses, JSON, determinism.

mod exit_codes;
mod exit_statuses;
mod inner_and_tune;
mod run_bounds;
mod run_determinism;
