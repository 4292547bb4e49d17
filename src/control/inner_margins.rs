//! Stability margins of the inner loop at the plant inputs (e_bar, delta_e): the delay margin
//! from the characteristic loci of L_i = K P, and the loop-at-a-time gain and phase margins of
//! each input channel.
//!
//! The loop analysed is the one a simulation runs: the discrete controller
//! ([`PiGains::discrete_state_space`], the realisation [`super::PiController`] uses) at the
//! inner rate, and the plant seen through a zero-order hold (its voltages are held over each
//! inner step, [`crate::linear::c2d`] with ZOH), evaluated at `z = e^{j w T}` up to the Nyquist
//! frequency. The measurement is taken at the start of a step and its voltage applied at once,
//! so the sampled loop has no computation delay; the hold itself acts like a delay of about
//! T/2 at frequencies well below Nyquist, which is why the continuous-time loop K(s) P(s),
//! also analysed, has a delay margin larger by about T/2.
//!
//! On the sampled loop a delay of n whole inner samples is exactly z^-n, so the loop is stable
//! with n samples of delay when n T is below the margin and unstable just above it. A delay that
//! is not a multiple of T is the continuous rotation e^{-j w tau} of the same loci, an
//! interpolation between those whole-sample cases.
//!
//! A common delay in both voltage channels is the same in (e_r, e_l) and in
//! (e_bar, delta_e): the input map between them is a constant matrix and commutes with a scalar
//! delay, so the loci (eigenvalues) are the same either way. The per-channel margins are those
//! of the (e_bar, delta_e) channels, i.e. the v and omega controller channels.

use super::pi::{Discretization, PiGains};
use crate::linear::{
    c2d, delay_margin, loop_at_a_time_margins, series, C2dMethod, DelayMargin, LinearError,
    Margins, StateSpace,
};

/// The inner loop's margins at one operating point.
#[derive(Clone, Debug, PartialEq)]
pub struct InnerMargins {
    /// Inner-loop rate, Hz.
    pub rate_hz: f64,
    /// How the controller is discretised.
    pub method: Discretization,
    /// The delay margin of the sampled loop (discrete controller, ZOH plant).
    pub discrete: DelayMargin,
    /// The delay margin of the continuous-time loop K(s) P(s).
    pub continuous: DelayMargin,
    /// Loop-at-a-time margins of the sampled loop at the plant inputs: [v (e_bar), omega
    /// (delta_e)], each channel broken with the other closed.
    pub channels: Vec<Margins>,
}

/// The sampled loop broken at the plant inputs, `L_i(z) = K_d(z) P_zoh(z)`, from the plant
/// inputs (e_bar, delta_e) back to the controller outputs (sign convention: closed with unity
/// negative feedback).
pub fn sampled_input_loop(
    plant: &StateSpace,
    gains: &PiGains,
    dt: f64,
    method: Discretization,
) -> Result<StateSpace, LinearError> {
    let pd = c2d(plant, dt, C2dMethod::Zoh)?;
    series(&pd, &gains.discrete_state_space(dt, method))
}

/// The continuous-time loop broken at the plant inputs, `L_i(s) = K(s) P(s)`.
pub fn continuous_input_loop(
    plant: &StateSpace,
    gains: &PiGains,
) -> Result<StateSpace, LinearError> {
    series(plant, &gains.to_state_space())
}

impl InnerMargins {
    /// The margins of the continuous plant `plant` (2x2, (e_bar, delta_e) -> (v, omega)) under
    /// `gains` run at `rate_hz` with `method`.
    ///
    /// Errors: an invalid plant or rate (the toolkit's errors).
    pub fn new(
        plant: &StateSpace,
        gains: &PiGains,
        rate_hz: f64,
        method: Discretization,
    ) -> Result<InnerMargins, LinearError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(LinearError::InvalidArgument(format!(
                "the inner rate must be finite and positive, got {rate_hz}"
            )));
        }
        let sampled = sampled_input_loop(plant, gains, 1.0 / rate_hz, method)?;
        let continuous = continuous_input_loop(plant, gains)?;
        Ok(InnerMargins {
            rate_hz,
            method,
            discrete: delay_margin(&sampled)?,
            continuous: delay_margin(&continuous)?,
            channels: loop_at_a_time_margins(&sampled)?,
        })
    }

    /// The inner sample time T, s.
    pub fn sample_time(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// The delay the sampling itself adds: the zero-order hold's T/2 (the sampled loop has no
    /// computation delay), s.
    pub fn discretization_delay(&self) -> f64 {
        0.5 * self.sample_time()
    }
}
