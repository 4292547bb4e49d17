//! The linear-systems layer (`src/linear`) against closed forms and reference values.

mod bandwidth;
mod c2d;
mod eigen;
mod expm;
mod frequency;
mod hinf;
mod interconnect;
mod margins;
mod state_space;
mod step_info;
mod step_response;
mod transfer_function;
