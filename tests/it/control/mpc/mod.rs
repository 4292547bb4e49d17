//! The racing MPC (`src/control/mpc`).

mod condensed_vs_sparse;
mod controller_state;
mod fast_model;
mod kkt;
mod lap;
mod plan_shift;
mod prediction;
mod qp_data;
mod racing_options;
mod robustness;
mod stats;
