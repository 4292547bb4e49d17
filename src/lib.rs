//! # diffdrive
//!
//! A testbed for differential-drive robots whose centre of gravity sits ahead of or behind the
//! wheel axle. It implements the models, analysis and controllers of the reference paper
//! ("Stability versus maneuverability of non-holonomic differential drive mobile robot"), and
//! drives three plants with the same controllers: the paper's LPV model, the full nonlinear model,
//! and a Rapier rigid-body simulation.
//!
//! Layers, lowest first; a module imports only from the layers below it (doc links aside):
//! 1. [`numeric`]: generic numerical helpers (the one bisection every bracketing search uses).
//! 2. [`linear`]: our own linear-systems toolkit on nalgebra (state space, interconnection, c2d,
//!    responses, norms, bandwidth).
//! 3. [`robot`]: the robot's parameters (Table I), derived constants and validation.
//! 4. [`model`]: the paper's equations (kinematics, offset-c.g. dynamics, DC motors, LPV plant,
//!    nonlinear model, contact forces).
//! 5. [`plant`]: the [`plant::Plant`] trait, the [`plant::Measurement`] every controller sees, and
//!    the LPV, nonlinear and Rapier physics plants.
//! 6. [`reference`] and [`track`]: reference paths, race tracks (geometry, projection, laps).
//! 7. [`control`]: the inner PI loop, its analysis and H-infinity tuning, the outer-loop interface
//!    ([`control::OuterLoop`]), the Lyapunov tracker and the racing MPC. Controllers see only a
//!    `Measurement` and never know which plant they drive.
//! 8. [`sim`]: the multi-rate loop on an exact clock, its observers, record and outcomes.
//! 9. [`scene`]: RON input files (robots, scenes, tracks, weights) with located errors.
//! 10. [`study`]: building, running and evaluating runs; maps, validation, studies, claims.
//! 11. [`sweep`]: design sweeps over scene and robot fields (grid or Sobol), sharded, resumable
//!     and mergeable, with the model's stability facts and Pareto fronts.
//! 12. [`report`]: figures, CSV and JSON (from records, not from study results; the sweep figures
//!     from sweep results).
//! 13. [`bound`]: a certified lower bound on a race's lap time and an offline minimum-time
//!     reference lap (SOCPs on Clarabel), cached per (track, robot, settings).
//! 14. [`cli`]: the command line.

#![deny(missing_docs)]

pub mod bound;
pub mod cli;
pub mod control;
pub mod linear;
pub mod model;
pub mod numeric;
pub mod plant;
pub mod reference;
pub mod report;
pub mod robot;
pub mod scene;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod track;
