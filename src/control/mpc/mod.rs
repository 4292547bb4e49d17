//! The progress-maximising racing MPC of Section IV-B (eqs. 16-26), after Liniger et al. (2015).
//!
//! Each outer tick [`RacingMpc`]:
//! 1. forms the current 11-state x(0) from the measurement (pose, v, omega, currents) and an
//!    estimate of the four PI states, which are not measured ([`ControllerStateEstimate`]);
//! 2. takes the previous predicted trajectory shifted one step as the linearisation and
//!    reference trajectory (successive linearisation): step k is linearised at the shifted
//!    state (heading, v, omega) and input; on the very first tick a rollout that follows the
//!    centre line's curvature plays that role, refined by `warmup_iterations` extra solves;
//! 3. picks, for every predicted position p~_k, the nearest centre-line point j (eq. 19, a
//!    windowed search around last tick's index) and its border half-spaces (20-21), shrunk by a
//!    border margin so that the footprint, not only the axle centre, stays inside;
//! 4. solves the QP (26) with Clarabel ([`qp`]): progress f_j(p~_H)' p_H maximised, R on dU,
//!    v_c within the speed band v_max +- eps of (26c) when one is set (else 0 <= v_c <= v_max),
//!    omega_min <= omega_c <= omega_max with omega = v_max kappa, trust region
//!    |p - p~| <= L, one slack rho >= 0 on the borders;
//! 5. sends the first input; on any status but `Solved` it sends the shifted previous plan's
//!    first input instead and counts a QP failure, and the next tick starts again from a
//!    rollout (as on the first tick, but with at most `reinit_solves` solves): the hard trust
//!    region around a stale plan can be infeasible (with a narrow speed band, along-track errors
//!    cannot be corrected).
//!
//! The inner closed loop's discretisation (eq. 5) at each predicted (v, omega) is re-used from
//! the previous tick's step when (v, omega) moved less than `reuse_tolerance` (the hit rate is
//! reported by [`RacingMpc::stats`]).
//!
//! A prediction that blows up (a non-finite measurement or model, or a predicted speed or
//! distance beyond [`RUNAWAY_FACTOR`] times what v_max allows over the horizon) stops the
//! controller: [`RacingMpc::diverged`] and `abort()` then give a reason starting "diverged:",
//! and later ticks command zero without solving. Every loop in a tick has a fixed bound (the
//! horizon, the solve count, Clarabel's `max_iter`).
//!
//! Layout: [`config`] (validated settings), [`cache`] (what is kept between ticks), `step`
//! (one tick: linearise, build, solve), [`stats`], [`qp`] (the QP forms), [`model`] and
//! [`sensitivity`] (the prediction).

pub mod cache;
pub mod config;
pub mod model;
pub mod qp;
pub mod sensitivity;
pub mod stats;
mod step;

pub use cache::MpcCache;
pub use config::{
    BorderInset, BorderSlack, ControllerStateEstimate, GripLimit, KinematicsMethod, MpcConfig,
    MpcConfigError, Recovery, SolverSettings, MAX_HORIZON, MAX_SPEED,
};
pub use model::{
    discretize_inner, simulate, zoh_by_expm, zoh_structured, Condensed, DiscreteInner,
    InnerDiscretizer, InnerMethod, LpvInner, State, StepModel, NU, NX,
};
pub use qp::{
    Formulation, GripData, Plan, QpExport, QpOutcome, QpProblem, QpShape, QpSolver, QpWeights,
    RowLayout,
};
pub use sensitivity::PositionSensitivity;
pub use stats::MpcStats;

use crate::control::PiGains;
use crate::control::{Command, OuterLoop, OuterStatus, RacingTelemetry, Telemetry};
use crate::plant::Measurement;
use crate::robot::Robot;
use crate::track::{Footprint, LapCounter, Track};
use clarabel::solver::SolverStatus;
use nalgebra::Vector2;

/// A predicted speed above this many times v_max, or a predicted position farther from x(0)
/// than this many times v_max H_p dt, counts as a blown-up prediction.
pub const RUNAWAY_FACTOR: f64 = 10.0;

/// The racing MPC (an [`OuterLoop`]).
pub struct RacingMpc {
    track: Track,
    cfg: MpcConfig,
    robot: Robot,
    gains: PiGains,
    disc: Box<dyn InnerDiscretizer>,
    dt: f64,
    margin: f64,
    omega_bounds: (f64, f64),
    solver: QpSolver,
    problem: QpProblem,
    cache: MpcCache,
    laps: LapCounter,
    stats: MpcStats,
    last_status: SolverStatus,
    footprint: Footprint,
    last_outside: f64,
    failure_log: Vec<(f64, SolverStatus)>,
    diverged: Option<String>,
    /// The lateral acceleration the MPC plans with ([`lateral_limit`]), m/s^2.
    a_grip: f64,
    /// Per centre-line point: the highest speed at it from which the robot can still brake to
    /// what the curvature ahead allows (`terminal_decel`), m/s; empty without it.
    terminal_table: Vec<f64>,
    /// Failed ticks in a row.
    failures_in_row: usize,
}

/// The lateral acceleration the MPC plans with on a curve, m/s^2: the friction circle's limit
/// with `grip` on, else mu g (wheel share).
fn lateral_limit(cfg: &MpcConfig, robot: &Robot) -> f64 {
    let share = wheel_share(robot);
    let mu = robot.contact.friction_coefficient;
    cfg.grip.map_or(1.0, |g| g.fraction) * mu * crate::model::GRAVITY * share
}

/// The share of the weight the driven wheels carry at rest (the caster carries the rest and no
/// horizontal force): (N_r + N_l) / (m g) of [`crate::model::normal_loads`] at zero acceleration.
pub fn wheel_share(robot: &Robot) -> f64 {
    let loads = crate::model::normal_loads(robot, 0.0, 0.0);
    (loads.right + loads.left) / (robot.total_mass() * crate::model::GRAVITY)
}

/// For each centre-line point i: min over the points j up to v_max^2 / (2 a) ahead of
/// sqrt(v_lim(j)^2 + 2 a (s_j - s_i)), capped at v_max, where v_lim(j) = sqrt(a_lat / |kappa_j|)
/// is the speed at which the centre line's curvature there uses the lateral limit `a_lat`.
/// A speed above it at point i cannot be braked, at `decel`, to what the curve ahead allows.
pub fn terminal_speeds(track: &Track, v_max: f64, a_lat: f64, decel: f64) -> Vec<f64> {
    let n = track.len();
    let s = track.arc_lengths();
    let kap = track.curvature();
    let total = track.length();
    let reach = v_max * v_max / (2.0 * decel);
    (0..n)
        .map(|i| {
            let mut best = v_max;
            let mut j = i;
            loop {
                let mut ds = s[j] - s[i];
                if ds < 0.0 {
                    ds += total;
                }
                if ds > reach {
                    break;
                }
                let v_lim = if kap[j].abs() > 0.0 {
                    (a_lat / kap[j].abs()).sqrt()
                } else {
                    f64::INFINITY
                };
                best = best.min((v_lim * v_lim + 2.0 * decel * ds).sqrt());
                j = (j + 1) % n;
                if j == i {
                    break;
                }
            }
            best
        })
        .collect()
}

impl RacingMpc {
    /// An MPC for `robot` with inner-loop `gains` on `track` (already scaled); the prediction
    /// model uses the robot's LPV plant under the gains (eq. 5) with `cfg.inner_method`.
    ///
    /// # Panics
    /// If `cfg.validate()` fails (validate the configuration first, or use [`RacingMpc::try_new`]).
    pub fn new(track: Track, robot: Robot, gains: PiGains, cfg: MpcConfig) -> RacingMpc {
        RacingMpc::try_new(track, robot, gains, cfg).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`RacingMpc::new`], returning the configuration error instead of panicking.
    pub fn try_new(
        track: Track,
        robot: Robot,
        gains: PiGains,
        cfg: MpcConfig,
    ) -> Result<RacingMpc, MpcConfigError> {
        let disc = Box::new(LpvInner {
            robot: robot.clone(),
            gains,
            method: cfg.inner_method,
        });
        RacingMpc::with_discretizer(track, robot, gains, disc, cfg)
    }

    /// An MPC with its own inner-loop discretisation (e.g. for tests).
    pub fn with_discretizer(
        track: Track,
        robot: Robot,
        gains: PiGains,
        disc: Box<dyn InnerDiscretizer>,
        cfg: MpcConfig,
    ) -> Result<RacingMpc, MpcConfigError> {
        cfg.validate()?;
        let h = cfg.horizon;
        let footprint = Footprint::of(&robot);
        let margin = cfg.border_inset.metres(&footprint);
        let omega_bounds = (cfg.v_max * track.kappa_min(), cfg.v_max * track.kappa_max());
        let weights = QpWeights {
            r: Vector2::new(cfg.r.0, cfg.r.1),
            q_rho: cfg.q_rho,
            q_rho_linear: cfg.q_rho_linear,
            trust_region: cfg.trust_region,
            v_min: cfg.speed_band.map_or(0.0, |e| cfg.v_max - e),
            v_max: cfg.v_max + cfg.speed_band.unwrap_or(0.0),
            omega_min: omega_bounds.0,
            omega_max: omega_bounds.1,
        };
        let a_grip = lateral_limit(&cfg, &robot);
        let terminal_table = cfg
            .terminal_decel
            .map_or_else(Vec::new, |a| terminal_speeds(&track, cfg.v_max, a_grip, a));
        let shape = QpShape {
            per_stage_slack: cfg.border_slack == BorderSlack::PerStage,
            grip: cfg.grip.is_some(),
            terminal: cfg.terminal_decel.is_some(),
        };
        let problem = QpProblem {
            x0: State::zeros(),
            u0: Vector2::zeros(),
            steps: Vec::with_capacity(h),
            p_ref: Vec::with_capacity(h),
            normals: Vec::with_capacity(h),
            left_bound: Vec::with_capacity(h),
            right_bound: Vec::with_capacity(h),
            progress_dir: Vector2::zeros(),
            weights,
            per_stage_slack: shape.per_stage_slack,
            grip: cfg.grip.map(|g| GripData {
                a_max: a_grip,
                weight: g.weight,
                d: robot.com_offset(),
                dt: 1.0 / cfg.rate_hz,
                v_ref: Vec::with_capacity(h),
                omega_ref: Vec::with_capacity(h),
            }),
            terminal_speed: cfg.terminal_decel.map(|_| cfg.v_max),
        };
        Ok(RacingMpc {
            track,
            robot,
            gains,
            disc,
            dt: 1.0 / cfg.rate_hz,
            margin,
            omega_bounds,
            solver: QpSolver::with_shape(cfg.formulation, h, shape, cfg.solver.clarabel()),
            problem,
            cache: MpcCache::new(h),
            laps: LapCounter::new(),
            stats: MpcStats::default(),
            last_status: SolverStatus::Unsolved,
            footprint,
            last_outside: 0.0,
            failure_log: Vec::new(),
            diverged: None,
            a_grip,
            terminal_table,
            failures_in_row: 0,
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &MpcConfig {
        &self.cfg
    }
    /// The track.
    pub fn track(&self) -> &Track {
        &self.track
    }
    /// Counters and timings.
    pub fn stats(&self) -> MpcStats {
        MpcStats {
            solver_builds: self.solver.solver_builds,
            ..self.stats
        }
    }
    /// QP failures so far.
    pub fn qp_failures(&self) -> usize {
        self.stats.qp_failures
    }
    /// (omega_min, omega_max) of (26d), rad/s.
    pub fn omega_bounds(&self) -> (f64, f64) {
        self.omega_bounds
    }
    /// The lateral acceleration limit the MPC plans with, m/s^2: epsilon mu g (wheel share)
    /// with the friction circle on, mu g (wheel share) without.
    pub fn grip_limit(&self) -> f64 {
        self.a_grip
    }
    /// The border margin in use, m.
    pub fn border_margin(&self) -> f64 {
        self.margin
    }
    /// Completed laps (counted at the MPC's ticks).
    pub fn laps(&self) -> usize {
        self.laps.laps()
    }
    /// Lap times so far, s (at the MPC's tick resolution, interpolated).
    pub fn lap_times(&self) -> Vec<f64> {
        self.laps.lap_times()
    }
    /// Unwrapped progress along the centre line, m.
    pub fn progress(&self) -> f64 {
        self.laps.progress()
    }
    /// The last accepted plan.
    pub fn plan(&self) -> Option<&Plan> {
        self.cache.plan.as_ref()
    }
    /// The last predicted x-y path (for plotting).
    pub fn predicted_path(&self) -> Vec<(f64, f64)> {
        self.cache
            .plan
            .as_ref()
            .map(|p| p.x.iter().map(|x| (x[0], x[1])).collect())
            .unwrap_or_default()
    }
    /// The last QP's data (to re-solve it in another form, or export it).
    pub fn last_problem(&self) -> &QpProblem {
        &self.problem
    }
    /// The last QP with its solution, for JSON export.
    pub fn export_qp(&self) -> Option<QpExport> {
        self.solver.export()
    }
    /// Writes the last QP in Clarabel's own file format (see [`QpSolver::save_clarabel`]).
    pub fn save_qp_clarabel(&self, path: &std::path::Path) -> std::io::Result<()> {
        self.solver.save_clarabel(path)
    }
    /// (time, status) of every failed solve.
    pub fn failures(&self) -> &[(f64, SolverStatus)] {
        &self.failure_log
    }
    /// The Clarabel status of the last solve.
    pub fn last_status(&self) -> SolverStatus {
        self.last_status
    }
    /// Why the prediction blew up ("diverged: ..."), once it has.
    pub fn diverged(&self) -> Option<&str> {
        self.diverged.as_deref()
    }
}

impl OuterLoop for RacingMpc {
    fn command(&mut self, m: &Measurement) -> Command {
        self.step(m)
    }

    fn telemetry(&self) -> Telemetry {
        Telemetry::Racing(RacingTelemetry {
            progress: self.laps.progress(),
            laps: self.laps.laps(),
            qp_failures: self.stats.qp_failures,
            iterations: self.stats.last_iterations,
            rho: self.stats.last_rho,
            outside: self.last_outside,
        })
    }

    /// Finished when the laps asked for are driven; else diverged when the prediction blew up
    /// ("diverged: ..."); else aborted when the robot is beyond the border by more than the
    /// track's narrowest width.
    fn status(&self, _m: &Measurement) -> OuterStatus {
        if self.laps.laps() >= self.cfg.laps {
            return OuterStatus::Finished;
        }
        if let Some(why) = &self.diverged {
            return OuterStatus::Diverged(why.clone());
        }
        let limit = self.track.min_width();
        if self.last_outside > limit {
            return OuterStatus::Aborted(format!(
                "the robot left the track: {:.2} m beyond the border (limit {:.2} m)",
                self.last_outside, limit
            ));
        }
        OuterStatus::Running
    }
}
