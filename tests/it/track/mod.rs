//! Track geometry (`src/track`).

mod fit;
mod geometry;
mod hull;
mod parry_reference;
