//! The racing scene's `Mpc(..)` settings: every setting of the MPC by name, with its default
//! and where that default comes from, converted to [`MpcConfig`] by [`MpcSpec::config`].

use crate::control::mpc::{
    BorderInset, BorderSlack, ControllerStateEstimate, Formulation, GripLimit, InnerMethod,
    KinematicsMethod, MpcConfig, MpcConfigError, Recovery, SolverSettings,
};
use serde::{Deserialize, Serialize};

/// The racing MPC's settings. The defaults are the paper's where it states them (f_c, q_rho,
/// R, L, v_max = 2 m/s of 26c) and H_p = 15 (the paper runs 10..25 and shows 15 in its
/// Figures 9 and 10); the plainest reading where it does not (border inset half the chassis
/// width, no linear slack weight, no speed band: the paper prints the band of 26c but no
/// epsilon); our extra choices are named options, off by default. The numbers must lie in the
/// ranges of [`crate::scene::ranges`] (`docs/input-ranges.md`), e.g. q_rho in [1e-3, 1e10],
/// Clarabel's `max_iter` at most 1000.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Mpc", default)]
pub struct MpcSpec {
    /// Prediction horizon H_p (default 15; the paper runs 10..25).
    pub horizon: usize,
    /// Rate f_c, Hz (default 15, the paper's).
    pub rate_hz: f64,
    /// Quadratic slack weight q_rho (default 1e6, the paper's).
    pub q_rho: f64,
    /// Weight R on dU, both inputs (default 1.5, the paper's R = 1.5 I).
    pub r: f64,
    /// Trust region L, m (default 1.5, the paper's).
    pub trust_region: f64,
    /// v_max of (26c), m/s (default 2, the paper's).
    pub v_max: f64,
    /// epsilon of the speed band (26c), |v_c - v_max| <= epsilon, m/s. The paper prints the
    /// band but gives no epsilon; `None` drops the band (0 <= v_c <= v_max).
    pub speed_band: Option<f64>,
    /// Linear slack weight beside q_rho (ours: 0 is the paper's purely quadratic penalty).
    pub slack_linear_weight: f64,
    /// How far the borders are pulled in for the axle centre.
    pub border_inset: BorderInset,
    /// QP form: `Lifted` (default, measured fastest), `Condensed` (eqs. 17-26 as printed) or
    /// `Sparse`.
    pub formulation: Formulation,
    /// Clarabel's settings (see [`SolverSettings`]).
    pub solver: SolverSettings,
    /// Discretisation of the inner loop in the prediction model (default `Zoh`, exact for the
    /// held command; the paper uses Tustin for the inner loop itself).
    pub inner_model: InnerMethod,
    /// How the unmeasured PI states enter x(0) (default `Reconstruct`).
    pub state_estimate: ControllerStateEstimate,
    /// Re-use a step's inner discretisation when |dv| and |domega| (m/s, rad/s) stay within
    /// these (default (0.02, 0.02)).
    pub reuse_tolerance: (f64, f64),
    /// Extra solves on the first tick (default 3).
    pub warmup_iterations: usize,
    /// Most solves on a tick that restarts after a failed QP (default 2).
    pub reinit_solves: usize,
    /// Discretisation of the kinematics in the prediction: `Euler` (default, the paper's
    /// eq. 1), `Midpoint` or `Exact` (the arc at constant v, omega).
    pub kinematics: KinematicsMethod,
    /// Border slacks: `Shared` (default, the paper's one rho) or `PerStage`.
    pub border_slack: BorderSlack,
    /// A soft friction circle per stage, written `grip: Grip(fraction: 0.7, weight: 10000.0)`
    /// (scene files take an option's value without `Some`); default `None` (the paper has
    /// none). Needs `formulation: Lifted`.
    pub grip: Option<GripLimit>,
    /// A terminal speed bound from braking at this deceleration, m/s^2 (`terminal_decel: 1.5`);
    /// default `None` (the paper has none). Needs `formulation: Lifted`.
    pub terminal_decel: Option<f64>,
    /// After a failed QP: `Rollout` (default) or `Brake(deceleration in m/s^2)`.
    pub recovery: Recovery,
    /// Restart from a rollout when the whole plan is slower than this, m/s
    /// (`restart_below: 0.3`; default `None`).
    pub restart_below: Option<f64>,
}

impl Default for MpcSpec {
    fn default() -> Self {
        let c = MpcConfig::default();
        MpcSpec {
            horizon: c.horizon,
            rate_hz: c.rate_hz,
            q_rho: c.q_rho,
            r: c.r.0,
            trust_region: c.trust_region,
            v_max: c.v_max,
            speed_band: c.speed_band,
            slack_linear_weight: c.q_rho_linear,
            border_inset: c.border_inset,
            formulation: c.formulation,
            solver: c.solver,
            inner_model: c.inner_method,
            state_estimate: c.state_estimate,
            reuse_tolerance: c.reuse_tolerance,
            warmup_iterations: c.warmup_iterations,
            reinit_solves: c.reinit_solves,
            kinematics: c.kinematics,
            border_slack: c.border_slack,
            grip: c.grip,
            terminal_decel: c.terminal_decel,
            recovery: c.recovery,
            restart_below: c.restart_below,
        }
    }
}

impl MpcSpec {
    /// The validated MPC configuration for `laps` laps.
    pub fn config(&self, laps: usize) -> Result<MpcConfig, MpcConfigError> {
        let cfg = self.to_config(laps);
        cfg.validate()?;
        Ok(cfg)
    }

    /// The MPC configuration for `laps` laps, not validated (see [`MpcSpec::config`]).
    pub fn to_config(&self, laps: usize) -> MpcConfig {
        MpcConfig {
            horizon: self.horizon,
            rate_hz: self.rate_hz,
            q_rho: self.q_rho,
            q_rho_linear: self.slack_linear_weight,
            r: (self.r, self.r),
            trust_region: self.trust_region,
            v_max: self.v_max,
            speed_band: self.speed_band,
            border_inset: self.border_inset,
            formulation: self.formulation,
            solver: self.solver,
            inner_method: self.inner_model,
            state_estimate: self.state_estimate,
            laps,
            reuse_tolerance: self.reuse_tolerance,
            warmup_iterations: self.warmup_iterations,
            reinit_solves: self.reinit_solves,
            kinematics: self.kinematics,
            border_slack: self.border_slack,
            grip: self.grip,
            terminal_decel: self.terminal_decel,
            recovery: self.recovery,
            restart_below: self.restart_below,
        }
    }
}
