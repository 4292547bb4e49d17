//! The integration tests, one crate (one binary to link): modules mirror `src/`, and
//! `support` holds what several of them share.

mod support;

mod bound;
mod cli;
mod control;
mod hostile;
mod linear;
mod model;
mod numeric;
mod plant;
mod report;
mod scene;
mod sim;
mod study;
mod sweep;
mod track;
