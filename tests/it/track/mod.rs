//! Track geometry (`src/track`).

mod fit;
mod geometry;
mod parry_reference;
