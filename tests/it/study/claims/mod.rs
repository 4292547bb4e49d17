//! The paper's claims as `study::claims` computes and judges them.

mod c1_c2;
mod model;
mod per_claim;
mod rules;
mod table;
