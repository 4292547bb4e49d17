//! The shared numerical helpers (`src/numeric`).

mod bisect;
