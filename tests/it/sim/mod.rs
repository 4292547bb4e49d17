//! The simulation loop and its clock (`src/sim`).

mod outer_clock;
mod simulate_loop;
