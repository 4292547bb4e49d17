//! The paper's models (`src/model`).

mod kinematics_and_step;
mod linearisation;
mod lpv_departure;
mod structure;
mod supply_voltage;
