//! The plants behind the `Plant` interface (`src/plant`).

mod clocks;
mod effects;
mod interface;
mod physics;
