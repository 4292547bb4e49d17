//! The controllers and their design (`src/control`).

mod delay_margin;
mod inner_loop;
mod mpc;
mod nelder_mead_steps;
mod pi_channels;
mod pi_controller;
mod pi_discrete;
mod tracker_law;
mod tracking_design;
mod tune_hinf;
mod tune_starts;
