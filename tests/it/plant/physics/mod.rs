//! The Rapier physics plant (`src/plant/physics`).

mod caster_and_slip;
mod contact_forces;
mod determinism;
mod energy;
mod friction;
mod open_loop_growth;
mod robot_contact;
mod scene_slip;
mod torque_driven;
mod vs_nonlinear;
mod walls;
