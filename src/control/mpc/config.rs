//! The racing MPC's configuration, validated once ([`MpcConfig::validate`]).

use super::model::InnerMethod;
use super::qp::Formulation;
pub use crate::model::KinematicsMethod;
use crate::track::Footprint;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// How far the track borders are pulled in for the constraints on the axle centre (20-21).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum BorderInset {
    /// Half the chassis width: the axle centre keeps the chassis sides inside when the robot
    /// runs parallel to the border.
    HalfWidth,
    /// Half the chassis footprint's diagonal: no corner can cross a straight border at any
    /// heading.
    HalfDiagonal,
    /// An explicit distance, m.
    Metres(f64),
}

impl BorderInset {
    /// The inset in metres for a chassis `footprint`.
    pub fn metres(&self, footprint: &Footprint) -> f64 {
        match *self {
            BorderInset::HalfWidth => 0.5 * footprint.width,
            BorderInset::HalfDiagonal => 0.5 * footprint.length.hypot(footprint.width),
            BorderInset::Metres(m) => m,
        }
    }
}

/// How the border constraints (20-21) are softened.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum BorderSlack {
    /// One slack rho >= 0 for the whole horizon, as in (26): every stage's border rows share
    /// it, so a violation forced at one stage is allowed at all of them.
    #[default]
    Shared,
    /// One slack rho_k >= 0 per stage, each with the weights q_rho (quadratic) and the linear
    /// slack weight: a violation forced at one stage is paid for, and allowed, only there.
    PerStage,
}

/// A soft friction circle on the predicted acceleration of the centre of mass, stage by stage:
/// ||(a_x, a_y)|| <= fraction mu g w + sigma_k, sigma_k >= 0, where w is the share of the weight
/// the wheels carry at rest (the caster carries no horizontal force) and the accelerations,
/// in the body frame,
/// a_x = dv/dt - d omega^2, a_y = v omega + d domega/dt, are linearised about the previous
/// plan (v omega ~ v~ omega + omega~ v - v~ omega~, omega^2 ~ 2 omega~ omega - omega~^2) with the
/// derivatives as differences over one step. A second-order cone per stage in Clarabel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Grip")]
pub struct GripLimit {
    /// The fraction epsilon of the friction limit the plan may use, in (0, 1]: below 1 leaves
    /// room for the load transfer between the wheels, the model error and the linearisation.
    pub fraction: f64,
    /// Linear weight on each stage's excess sigma_k, per m/s^2 (a quadratic weight of the same
    /// value is added): large enough that the plan slows down rather than exceed the circle.
    pub weight: f64,
}

/// What the MPC does after a failed or non-converged QP.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Recovery {
    /// The shifted previous plan's first input, then a re-initialisation from a rollout at
    /// v_max that steers onto the centre line.
    #[default]
    Rollout,
    /// The shifted previous plan's first input while it lasts (one failure); after two
    /// failures in a row, a plan that brakes at the given deceleration (m/s^2) and steers onto
    /// the centre line (its yaw rate the centre line's curvature times the planned speed plus
    /// a heading and offset correction), never at full yaw rate.
    Brake(f64),
}

/// Largest accepted v_max, m/s: beyond any robot of this kind (Table I's 42 mm wheels would turn
/// at 1,190 rad/s, 57,000 rad/s at the motor through the 50:1 gear).
pub const MAX_SPEED: f64 = 50.0;

/// Largest accepted horizon (a QP of ~13 x 200 variables; beyond this a step takes seconds).
pub const MAX_HORIZON: usize = 200;

/// How the unmeasured PI states (x1_v, x2_v, x1_omega, x2_omega) enter x(0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerStateEstimate {
    /// Reconstruct them from the measurement (the default): x2 is the voltage demand, which
    /// the quasi-static armature equation gives from the measured currents and wheel speeds
    /// (e = r_a i + k_b k_g omega_wheel; the armature time constant, 0.57 ms, is far below the
    /// 67 ms period), and x1 follows from the PI law at rest of the roll-off,
    /// x2 = g (e + z x1), with e the error between the last command and the measurement.
    /// Drift-free, whatever the plant.
    #[default]
    Reconstruct,
    /// Propagate them with the prediction model: take the controller states of the previous
    /// plan's first predicted state (zero at the start). Drifts when the plant differs from the
    /// model.
    Propagate,
}

/// The Clarabel settings the MPC changes, by name (everything else is Clarabel's default;
/// presolve is always off, so that the solver can be updated in place, and output is quiet).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Clarabel", default)]
pub struct SolverSettings {
    /// Clarabel's `iterative_refinement_enable`.
    pub iterative_refinement: bool,
    /// Clarabel's `static_regularization_enable`.
    pub static_regularization: bool,
    /// Clarabel's `equilibrate_max_iter` (its default: 10).
    pub equilibrate_max_iter: u32,
    /// Clarabel's `tol_gap_abs`, `tol_gap_rel` and `tol_feas` (its default: 1e-8 each).
    pub tolerance: f64,
    /// Clarabel's `max_iter`.
    pub max_iter: u32,
}

impl SolverSettings {
    /// The default: iterative refinement and static regularisation off, Clarabel's
    /// equilibration and 1e-8 tolerances. A prototype of the lifted form measured these fastest
    /// (with static regularisation on, its QP failures rose from 7 to 28 a lap; 1e-6
    /// tolerances changed the laps); here, static regularisation on with refinement off
    /// raised the QP failures of P2 at H_p = 10 on the LPV plant from 0 to 19.
    pub const FAST: SolverSettings = SolverSettings {
        iterative_refinement: false,
        static_regularization: false,
        equilibrate_max_iter: 10,
        tolerance: 1e-8,
        max_iter: 100,
    };

    /// Clarabel's own defaults for these settings, with max_iter 100.
    pub const CLARABEL: SolverSettings = SolverSettings {
        iterative_refinement: true,
        static_regularization: true,
        equilibrate_max_iter: 10,
        tolerance: 1e-8,
        max_iter: 100,
    };

    /// The Clarabel settings object.
    pub fn clarabel(&self) -> DefaultSettings<f64> {
        DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .max_iter(self.max_iter)
            .iterative_refinement_enable(self.iterative_refinement)
            .static_regularization_enable(self.static_regularization)
            .equilibrate_max_iter(self.equilibrate_max_iter)
            .tol_gap_abs(self.tolerance)
            .tol_gap_rel(self.tolerance)
            .tol_feas(self.tolerance)
            .build()
            .expect("every field is set to a valid value")
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings::FAST
    }
}

/// The MPC's parameters. Defaults: the paper's where it states them (f_c, q_rho, R, L, v_max,
/// and H_p = 15, which it shows in Figures 9 and 10 of its 10..25), the plainest reading where it does not (border inset half the
/// chassis width, no linear slack weight, no speed band: the paper prints the band of (26c)
/// but no epsilon), and the measured solver choices of [`SolverSettings::FAST`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcConfig {
    /// H_p (paper: 15).
    pub horizon: usize,
    /// Outer rate f_c, Hz (paper: 15).
    pub rate_hz: f64,
    /// q_rho (paper: 1e6).
    pub q_rho: f64,
    /// Linear slack weight (ours, see [`super::qp`]; default 0, the paper's purely quadratic
    /// penalty).
    pub q_rho_linear: f64,
    /// Diagonal of R (paper: 1.5 I).
    pub r: (f64, f64),
    /// Trust region L, m (paper: 1.5).
    pub trust_region: f64,
    /// v_max, m/s (paper: 2).
    pub v_max: f64,
    /// epsilon of the speed band (26c), |v_c - v_max| <= epsilon, m/s; `None`: no band,
    /// 0 <= v_c <= v_max.
    pub speed_band: Option<f64>,
    /// How far the borders are pulled in for the axle-centre constraints.
    pub border_inset: BorderInset,
    /// QP form.
    pub formulation: Formulation,
    /// Clarabel settings.
    pub solver: SolverSettings,
    /// Discretisation of the inner loop.
    pub inner_method: InnerMethod,
    /// PI-state estimate.
    pub state_estimate: ControllerStateEstimate,
    /// Laps to drive before `finished`.
    pub laps: usize,
    /// Re-use a step's inner discretisation when |dv| and |domega| are within these.
    pub reuse_tolerance: (f64, f64),
    /// Extra solves on the first tick (successive linearisation from the rollout).
    pub warmup_iterations: usize,
    /// Most solves on a tick that restarts from a rollout after a failed QP (the rollout's
    /// solve, then re-linearised ones); 1 or 2 (the default: 2).
    pub reinit_solves: usize,
    /// Discretisation of the kinematics in the prediction (default the paper's Euler).
    pub kinematics: KinematicsMethod,
    /// One border slack for the horizon (the paper's) or one per stage.
    pub border_slack: BorderSlack,
    /// A soft friction circle on the predicted accelerations (default none, as the paper).
    pub grip: Option<GripLimit>,
    /// A bound on the predicted speed at the end of the horizon: the speed from which the
    /// robot can still brake, at this deceleration (m/s^2), to the speed the centre line's
    /// curvature allows beyond the horizon (default none, as the paper).
    pub terminal_decel: Option<f64>,
    /// What follows a failed QP.
    pub recovery: Recovery,
    /// Re-linearise along a fresh rollout at v_max when every predicted speed of the accepted
    /// plan is below this, m/s (default none). About a plan at standstill the linearised
    /// kinematics lose the effect of the heading on the position (it scales with the planned
    /// speed), so the QP sees no gain in turning and a stopped robot facing a border stays
    /// stopped; a moving rollout restores it.
    pub restart_below: Option<f64>,
}

impl Default for MpcConfig {
    fn default() -> Self {
        MpcConfig {
            horizon: 15,
            rate_hz: 15.0,
            q_rho: 1e6,
            q_rho_linear: 0.0,
            r: (1.5, 1.5),
            trust_region: 1.5,
            v_max: 2.0,
            speed_band: None,
            border_inset: BorderInset::HalfWidth,
            formulation: Formulation::Lifted,
            solver: SolverSettings::FAST,
            inner_method: InnerMethod::Zoh,
            state_estimate: ControllerStateEstimate::Reconstruct,
            laps: 1,
            reuse_tolerance: (0.02, 0.02),
            warmup_iterations: 3,
            reinit_solves: 2,
            kinematics: KinematicsMethod::Euler,
            border_slack: BorderSlack::Shared,
            grip: None,
            terminal_decel: None,
            recovery: Recovery::Rollout,
            restart_below: None,
        }
    }
}

impl MpcConfig {
    /// The project's recommended options on top of the paper's settings (the bundled race
    /// scenes use them; `docs/racing.md` has the measurements behind each): the axle centre
    /// kept half the chassis diagonal inside the borders, the exact (arc) kinematics, one
    /// border slack per stage, a friction circle at 70 % of the grip with weight 1e4, braking
    /// after two failed QPs in a row at 2 m/s^2, a restart from a moving rollout when the plan
    /// falls below 0.3 m/s, and R = 0.3 I (the paper's 1.5 I makes a 10-step horizon brake to
    /// a stop at the hairpin exit of ORCA x5 rather than pay for reversing omega).
    pub fn recommended() -> MpcConfig {
        MpcConfig {
            r: (0.3, 0.3),
            border_inset: BorderInset::HalfDiagonal,
            kinematics: KinematicsMethod::Exact,
            border_slack: BorderSlack::PerStage,
            grip: Some(GripLimit {
                fraction: 0.7,
                weight: 1e4,
            }),
            recovery: Recovery::Brake(2.0),
            restart_below: Some(0.3),
            ..MpcConfig::default()
        }
    }
}

/// A setting of [`MpcConfig`] out of its range.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("MPC setting `{field}` {why}")]
pub struct MpcConfigError {
    /// The field's name.
    pub field: &'static str,
    /// What is wrong with it.
    pub why: String,
}

fn check(ok: bool, field: &'static str, why: impl Into<String>) -> Result<(), MpcConfigError> {
    if ok {
        Ok(())
    } else {
        Err(MpcConfigError {
            field,
            why: why.into(),
        })
    }
}

fn positive(x: f64, field: &'static str) -> Result<(), MpcConfigError> {
    check(
        x.is_finite() && x > 0.0,
        field,
        format!("must be finite and > 0, is {x}"),
    )
}

fn non_negative(x: f64, field: &'static str) -> Result<(), MpcConfigError> {
    check(
        x.is_finite() && x >= 0.0,
        field,
        format!("must be finite and >= 0, is {x}"),
    )
}

impl MpcConfig {
    /// Checks every setting's range (the first bad one is reported).
    pub fn validate(&self) -> Result<(), MpcConfigError> {
        let h = self.horizon;
        check(
            (1..=MAX_HORIZON).contains(&h),
            "horizon",
            format!("must be in 1..={MAX_HORIZON}, is {h}"),
        )?;
        positive(self.rate_hz, "rate_hz")?;
        non_negative(self.q_rho, "q_rho")?;
        non_negative(self.q_rho_linear, "q_rho_linear")?;
        positive(self.r.0, "r")?;
        positive(self.r.1, "r")?;
        positive(self.trust_region, "trust_region")?;
        positive(self.v_max, "v_max")?;
        if let Some(e) = self.speed_band {
            non_negative(e, "speed_band")?;
            check(
                e < self.v_max,
                "speed_band",
                format!("must be below v_max = {}, is {e}", self.v_max),
            )?;
        }
        if let BorderInset::Metres(m) = self.border_inset {
            non_negative(m, "border_inset")?;
        }
        positive(self.solver.tolerance, "solver.tolerance")?;
        check(self.solver.max_iter >= 1, "solver.max_iter", "must be >= 1")?;
        check(self.laps >= 1, "laps", "must be >= 1")?;
        non_negative(self.reuse_tolerance.0, "reuse_tolerance")?;
        non_negative(self.reuse_tolerance.1, "reuse_tolerance")?;
        check(
            self.warmup_iterations <= 20,
            "warmup_iterations",
            format!("must be <= 20, is {}", self.warmup_iterations),
        )?;
        check(
            (1..=2).contains(&self.reinit_solves),
            "reinit_solves",
            format!("must be 1 or 2, is {}", self.reinit_solves),
        )?;
        check(
            self.v_max.is_finite() && self.v_max <= MAX_SPEED,
            "v_max",
            format!("must be at most {MAX_SPEED} m/s, is {}", self.v_max),
        )?;
        if let Some(g) = self.grip {
            check(
                g.fraction.is_finite() && g.fraction > 0.0 && g.fraction <= 1.0,
                "grip.fraction",
                format!("must be in (0, 1], is {}", g.fraction),
            )?;
            check(
                g.weight.is_finite() && (1e-3..=1e9).contains(&g.weight),
                "grip.weight",
                format!("must be in [1e-3, 1e9], is {}", g.weight),
            )?;
        }
        if let Some(a) = self.terminal_decel {
            check(
                a.is_finite() && (0.05..=50.0).contains(&a),
                "terminal_decel",
                format!("must be in [0.05, 50] m/s^2, is {a}"),
            )?;
        }
        if let Recovery::Brake(a) = self.recovery {
            check(
                a.is_finite() && (0.05..=50.0).contains(&a),
                "recovery",
                format!("Brake's deceleration must be in [0.05, 50] m/s^2, is {a}"),
            )?;
        }
        if let Some(v) = self.restart_below {
            check(
                v.is_finite() && v > 0.0 && v < self.v_max,
                "restart_below",
                format!("must be in (0, v_max = {}) m/s, is {v}", self.v_max),
            )?;
        }
        let lifted_only = self.grip.is_some() || self.terminal_decel.is_some();
        check(
            !lifted_only || self.formulation == Formulation::Lifted,
            "formulation",
            "must be Lifted with `grip` or `terminal_decel` (the other forms do not build them)",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The insets of a 0.28 m x 0.25 m chassis (Table I) by hand: half the width 0.125 m, half
    /// the diagonal sqrt(0.0784 + 0.0625) / 2 = 0.187683 m, and an explicit distance as given.
    #[test]
    fn border_insets_by_hand() {
        let footprint = Footprint {
            length: 0.28,
            width: 0.25,
        };
        assert_eq!(BorderInset::HalfWidth.metres(&footprint), 0.125);
        let diagonal = BorderInset::HalfDiagonal.metres(&footprint);
        assert!((diagonal - 0.187_683_243_791_2).abs() < 1e-12, "{diagonal}");
        assert_eq!(BorderInset::Metres(0.07).metres(&footprint), 0.07);
    }

    /// The speed band must lie below v_max (a band of v_max would allow a standstill command):
    /// a band equal to v_max is refused, one just below accepted.
    #[test]
    fn the_speed_band_must_be_below_v_max() {
        let at = |e: f64| MpcConfig {
            speed_band: Some(e),
            ..MpcConfig::default()
        };
        let v_max = MpcConfig::default().v_max;
        let err = at(v_max).validate().unwrap_err();
        assert_eq!(err.field, "speed_band");
        assert!(at(0.999 * v_max).validate().is_ok());
    }
}
