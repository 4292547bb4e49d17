//! The lap-time bound (`src/bound`).

mod lap_bound;
