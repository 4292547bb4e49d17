//! Numerical helpers that belong to no model: bracketing searches shared by the layers above.

mod bisect;

pub use bisect::{bisect, bisect_sign_change, Bracket, Stop};
