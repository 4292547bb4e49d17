//! Linear-systems toolkit on nalgebra: state-space models, transfer functions,
//! interconnections, discretisation, time and frequency responses, norms and margins.
//!
//! All numbers are `f64`; every fallible function returns [`Result`] with a [`LinearError`].

pub mod bandwidth;
pub mod discretize;
pub mod eigen;
pub mod error;
pub mod expm;
mod freq_eval;
pub mod frequency;
pub mod interconnect;
mod linalg;
pub mod loci;
pub mod margins;
pub mod norms;
pub mod response;
pub mod state_space;
pub mod step_info;
pub mod transfer_function;

pub use bandwidth::bandwidth;
pub use discretize::{c2d, c2d_affine, C2dMethod};
pub use eigen::{eigenvalues, sort_eigenvalues, EigenWorkspace};
pub use error::{LinearError, Result};
pub use expm::expm;
pub use frequency::{bode_siso, logspace, sigma, sigma_max, singular_values};
pub use interconnect::{append, feedback, parallel, series};
pub use loci::{delay_margin, loop_at_a_time_margins, DelayMargin, LocusCrossing};
pub use margins::{margins, margins_on_grid, Margins};
pub use norms::{hinf_norm, linf_norm, HinfNorm};
pub use response::{
    default_step_time, initial, lsim, lsim_zoh, step_response, step_response_siso, Simulation,
    StepResponse,
};
pub use state_space::StateSpace;
pub use step_info::{step_info, step_info_with, StepInfo, RISE_TIME_LIMITS, SETTLING_THRESHOLD};
pub use transfer_function::TransferFunction;
