//! # diffdrive
//!
//! A testbed for differential-drive robots whose centre of gravity sits ahead of or behind the
//! wheel axle. It implements the models, analysis and controllers of the reference paper
//! ("Stability versus maneuverability of non-holonomic differential drive mobile robot"), and
//! drives three plants with the same controllers: the paper's LPV model, the full nonlinear model,
//! and a Rapier rigid-body simulation.
//!
//! Layers (one folder each):
//! - [`linear`]: our own linear-systems toolkit on nalgebra (state space, interconnection, c2d,
//!   responses, norms).
//! - [`model`]: the paper's equations (kinematics, offset-c.g. dynamics, DC motors, LPV plant).
//! - [`report`]: figures, CSV and JSON output.
//! - [`scene`]: RON input files and their error reporting.
//! - [`sweep`]: design sweeps over scene and robot fields, sharded and resumable.

pub mod cli;
pub mod control;
pub mod linear;
pub mod model;
pub mod plant;
pub mod reference;
pub mod report;
pub mod robot;
pub mod scene;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod track;
