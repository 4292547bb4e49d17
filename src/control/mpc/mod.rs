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
//!    v_c = v_max +- eps, omega_min <= omega_c <= omega_max with omega = v_max kappa, trust region
//!    |p - p~| <= L, one slack rho >= 0 on the borders;
//! 5. sends the first input; on any status but `Solved` it sends the shifted previous plan's
//!    first input instead and counts a QP failure, and the next tick starts again from a
//!    rollout (as on the first tick): the hard trust region around a stale plan can be
//!    infeasible (v_c is pinned to v_max, so along-track errors cannot be corrected).
//!
//! The inner closed loop's discretisation (eq. 5) at each predicted (v, omega) is re-used from
//! the previous tick's step when (v, omega) moved less than `reuse_tolerance` (the hit rate is
//! reported by [`RacingMpc::stats`]).

pub mod model;
pub mod qp;

pub use model::{
    discretize_inner, expm_taylor, simulate, Condensed, DiscreteInner, InnerDiscretizer,
    InnerMethod, LpvInner, State, StepModel, NU, NX,
};
pub use qp::{Formulation, Plan, QpExport, QpOutcome, QpProblem, QpSolver, QpWeights};

use crate::control::PiGains;
use crate::control::{Command, OuterLoop};
use crate::model::LpvKinematics;
use crate::plant::Measurement;
use crate::robot::Robot;
use crate::track::{Footprint, LapCounter, Track};
use clarabel::solver::SolverStatus;
use nalgebra::Vector2;
use std::time::Instant;

/// How the unmeasured PI states (x1_v, x2_v, x1_omega, x2_omega) enter x(0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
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

/// The MPC's parameters (defaults: the paper's, where it gives them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcConfig {
    /// H_p (paper: 15).
    pub horizon: usize,
    /// Outer rate f_c, Hz (paper: 15).
    pub rate_hz: f64,
    /// q_rho (paper: 1e6).
    pub q_rho: f64,
    /// Linear slack weight (ours, see [`qp`]; 1e3).
    pub q_rho_linear: f64,
    /// Diagonal of R (paper: 1.5 I).
    pub r: (f64, f64),
    /// Trust region L, m (paper: 1.5).
    pub trust_region: f64,
    /// v_max, m/s (paper: 2).
    pub v_max: f64,
    /// epsilon of (26c), m/s.
    pub v_eps: f64,
    /// Distance the borders are pulled in for the axle-centre constraints, m. `None`: half the
    /// diagonal of the robot's footprint (then no corner can leave a straight track).
    pub border_margin: Option<f64>,
    /// QP form.
    pub formulation: Formulation,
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
}

impl Default for MpcConfig {
    fn default() -> Self {
        MpcConfig {
            horizon: 15,
            rate_hz: 15.0,
            q_rho: 1e6,
            q_rho_linear: 1e3,
            r: (1.5, 1.5),
            trust_region: 1.5,
            v_max: 2.0,
            v_eps: 1e-3,
            border_margin: None,
            formulation: Formulation::Condensed,
            inner_method: InnerMethod::Zoh,
            state_estimate: ControllerStateEstimate::Reconstruct,
            laps: 1,
            reuse_tolerance: (0.02, 0.02),
            warmup_iterations: 3,
        }
    }
}

/// Counters and timings.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MpcStats {
    /// Ticks.
    pub ticks: usize,
    /// QPs solved (including warm-up solves).
    pub solves: usize,
    /// Solves whose status was not `Solved` (the shifted previous plan was used).
    pub qp_failures: usize,
    /// Inner discretisations computed.
    pub discretizations: usize,
    /// Inner discretisations re-used.
    pub discretization_reuses: usize,
    /// Wall time of the last tick (linearise, build, solve), s.
    pub last_tick_s: f64,
    /// Largest tick wall time, s.
    pub max_tick_s: f64,
    /// Sum of tick wall times, s.
    pub total_tick_s: f64,
    /// Total wall time spent linearising and picking track data, s.
    pub total_linearize_s: f64,
    /// Total wall time spent building and solving QPs, s.
    pub total_solve_s: f64,
    /// Clarabel iterations of the last solve.
    pub last_iterations: u32,
    /// Total Clarabel iterations.
    pub total_iterations: u64,
    /// Times the Clarabel solver was created (1 when in-place data updates work).
    pub solver_builds: usize,
    /// Slack of the last accepted plan, m.
    pub last_rho: f64,
}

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
    plan: Option<Plan>,
    /// Per step: the (v, omega) its discretisation was computed at, and the result.
    disc_cache: Vec<Option<(f64, f64, DiscreteInner)>>,
    disc_next: Vec<Option<(f64, f64, DiscreteInner)>>,
    hints: Vec<Option<usize>>,
    last_command: Vector2<f64>,
    laps: LapCounter,
    stats: MpcStats,
    last_status: SolverStatus,
    footprint: Footprint,
    last_outside: f64,
    failure_log: Vec<(f64, SolverStatus)>,
    reinit: bool,
}

impl RacingMpc {
    /// An MPC for `robot` with inner-loop `gains` on `track` (already scaled); the prediction
    /// model uses the robot's LPV plant under the gains (eq. 5) with `cfg.inner_method`.
    pub fn new(track: Track, robot: Robot, gains: PiGains, cfg: MpcConfig) -> RacingMpc {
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
    ) -> RacingMpc {
        let h = cfg.horizon.max(2);
        let cfg = MpcConfig { horizon: h, ..cfg };
        let footprint = Footprint {
            length: robot.chassis_length,
            width: robot.chassis_width,
        };
        let margin = cfg
            .border_margin
            .unwrap_or(0.5 * footprint.length.hypot(footprint.width));
        let omega_bounds = (cfg.v_max * track.kappa_min(), cfg.v_max * track.kappa_max());
        let weights = QpWeights {
            r: Vector2::new(cfg.r.0, cfg.r.1),
            q_rho: cfg.q_rho,
            q_rho_linear: cfg.q_rho_linear,
            trust_region: cfg.trust_region,
            v_max: cfg.v_max,
            v_eps: cfg.v_eps,
            omega_min: omega_bounds.0,
            omega_max: omega_bounds.1,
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
        };
        RacingMpc {
            track,
            robot,
            gains,
            disc,
            dt: 1.0 / cfg.rate_hz,
            margin,
            omega_bounds,
            solver: QpSolver::new(cfg.formulation, h),
            problem,
            plan: None,
            disc_cache: vec![None; h],
            disc_next: vec![None; h],
            hints: vec![None; h],
            last_command: Vector2::zeros(),
            laps: LapCounter::new(),
            stats: MpcStats::default(),
            last_status: SolverStatus::Unsolved,
            footprint,
            last_outside: 0.0,
            failure_log: Vec::new(),
            reinit: false,
            cfg,
        }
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
        self.plan.as_ref()
    }
    /// The last predicted x-y path (for plotting).
    pub fn predicted_path(&self) -> Vec<(f64, f64)> {
        self.plan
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
    /// (time, status) of every failed solve.
    pub fn failures(&self) -> &[(f64, SolverStatus)] {
        &self.failure_log
    }
    /// The Clarabel status of the last solve.
    pub fn last_status(&self) -> SolverStatus {
        self.last_status
    }

    /// The 11-state x(0) from a measurement.
    pub fn estimate_state(&self, m: &Measurement) -> State {
        let mut x = State::zeros();
        x[0] = m.pose.x;
        x[1] = m.pose.y;
        x[2] = m.pose.theta;
        x[3] = m.v;
        x[4] = m.omega;
        x[5] = m.i_r;
        x[6] = m.i_l;
        match self.cfg.state_estimate {
            ControllerStateEstimate::Reconstruct => {
                let mot = &self.robot.motor;
                let kb = mot.back_emf_constant * mot.gear_ratio;
                let e_r = mot.resistance * m.i_r + kb * m.wheel_speed_r;
                let e_l = mot.resistance * m.i_l + kb * m.wheel_speed_l;
                let (x2v, x2w) = (0.5 * (e_r + e_l), e_r - e_l);
                let err = [self.last_command.x - m.v, self.last_command.y - m.omega];
                let g = &self.gains;
                x[7] = (x2v / g.g1 - err[0]) / g.z1;
                x[8] = x2v;
                x[9] = (x2w / g.g2 - err[1]) / g.z2;
                x[10] = x2w;
            }
            ControllerStateEstimate::Propagate => {
                if let Some(p) = &self.plan {
                    for i in 7..NX {
                        x[i] = p.x[0][i];
                    }
                }
            }
        }
        x
    }

    fn discretization(&mut self, k: usize, source: Option<usize>, v: f64, w: f64) -> DiscreteInner {
        let (tv, tw) = self.cfg.reuse_tolerance;
        if let Some(Some((cv, cw, d))) = source.map(|s| self.disc_cache[s]) {
            if (cv - v).abs() <= tv && (cw - w).abs() <= tw {
                self.stats.discretization_reuses += 1;
                self.disc_next[k] = Some((cv, cw, d));
                return d;
            }
        }
        let d = self.disc.discrete(v, w, self.dt);
        self.stats.discretizations += 1;
        self.disc_next[k] = Some((v, w, d));
        d
    }

    /// Fills `self.problem` for x(0) = `x0`, linearised along `reference` (states at t, t+1,
    /// ..., t+H: index 0 is x0; the model depends on the states only); `shifted` says the cache entries
    /// belong to one step later.
    fn build_problem(&mut self, x0: &State, reference: &[State], shifted: bool) {
        let h = self.cfg.horizon;
        self.problem.x0 = *x0;
        self.problem.u0 = self.last_command;
        self.problem.steps.clear();
        self.problem.p_ref.clear();
        self.problem.normals.clear();
        self.problem.left_bound.clear();
        self.problem.right_bound.clear();
        for k in 0..h {
            let op = reference[k];
            let (theta, v, w) = (op[2], op[3], op[4]);
            let source = if shifted {
                (k + 1 < h).then_some(k + 1)
            } else {
                Some(k)
            };
            let inner = self.discretization(k, source, v, w);
            let kin = LpvKinematics::new(theta, v, self.dt);
            self.problem.steps.push(StepModel::assemble(&kin, &inner));
            let p = Vector2::new(reference[k + 1][0], reference[k + 1][1]);
            self.problem.p_ref.push(p);
            let hint = self.hints[k];
            let j = self.track.nearest_index(&p, hint);
            self.hints[k] = Some(j);
            let n = self.track.normals()[j];
            let mut bl = n.dot(&self.track.left_border()[j]) - self.margin;
            let mut br = n.dot(&self.track.right_border()[j]) + self.margin;
            if bl < br {
                let mid = 0.5 * (bl + br);
                bl = mid;
                br = mid;
            }
            self.problem.normals.push(n);
            self.problem.left_bound.push(bl);
            self.problem.right_bound.push(br);
            if k + 1 == h {
                self.problem.progress_dir = self.track.tangents()[j];
            }
        }
        std::mem::swap(&mut self.disc_cache, &mut self.disc_next);
    }

    /// A first reference: roll the model forward following the centre line's curvature.
    fn rollout(&mut self, x0: &State) -> (Vec<State>, Vec<Vector2<f64>>) {
        let h = self.cfg.horizon;
        let mut xs = Vec::with_capacity(h + 1);
        let mut us = Vec::with_capacity(h);
        let mut x = *x0;
        xs.push(x);
        let mut hint = None;
        for _ in 0..h {
            let p = Vector2::new(x[0], x[1]);
            let pr = self.track.project(&p, hint);
            hint = Some(pr.segment);
            let (_, f, kappa) = self.track.at(pr.s);
            let heading_err = wrap_angle(f.y.atan2(f.x) - x[2]);
            let wc = (self.cfg.v_max * kappa + 2.0 * heading_err - 1.0 * pr.lateral)
                .clamp(self.omega_bounds.0, self.omega_bounds.1);
            let u = Vector2::new(self.cfg.v_max, wc);
            let m = StepModel::linearize(self.disc.as_ref(), x[2], x[3], x[4], self.dt);
            x = m.step(&x, &u);
            xs.push(x);
            us.push(u);
        }
        (xs, us)
    }

    /// One MPC step from a measurement: returns the command (and keeps the plan).
    pub fn step(&mut self, m: &Measurement) -> Command {
        let start = Instant::now();
        let p = Vector2::new(m.pose.x, m.pose.y);
        self.laps.update(&self.track, m.t, &p);
        self.last_outside = self
            .footprint
            .violation(&self.track, &m.pose, None)
            .max(0.0);
        let x0 = self.estimate_state(m);
        let h = self.cfg.horizon;
        let reinit = std::mem::take(&mut self.reinit);
        let (mut reference, mut ref_u, mut shifted, iterations) = match &self.plan {
            Some(plan) if !reinit => {
                let mut r = Vec::with_capacity(h + 1);
                r.push(x0);
                r.extend_from_slice(&plan.x[1..]);
                r.push(plan.x[h - 1] * 2.0 - plan.x[h - 2]);
                let mut u: Vec<Vector2<f64>> = plan.u[1..].to_vec();
                u.push(plan.u[h - 1]);
                (r, u, true, 1)
            }
            _ => {
                let (r, u) = self.rollout(&x0);
                (r, u, false, 1 + self.cfg.warmup_iterations)
            }
        };
        let mut accepted = false;
        for _ in 0..iterations {
            let t0 = Instant::now();
            self.build_problem(&x0, &reference, shifted);
            let t1 = Instant::now();
            let out = self.solver.solve(&self.problem);
            self.stats.total_linearize_s += (t1 - t0).as_secs_f64();
            self.stats.total_solve_s += t1.elapsed().as_secs_f64();
            if out.status != SolverStatus::Solved {
                self.failure_log.push((m.t, out.status));
            }
            self.stats.solves += 1;
            self.stats.last_iterations = out.iterations;
            self.stats.total_iterations += u64::from(out.iterations);
            self.last_status = out.status;
            if out.status == SolverStatus::Solved {
                reference.clear();
                reference.push(x0);
                reference.extend_from_slice(&out.plan.x);
                ref_u.clone_from(&out.plan.u);
                self.stats.last_rho = out.plan.rho;
                self.plan = Some(out.plan);
                accepted = true;
                shifted = false;
            } else {
                self.stats.qp_failures += 1;
                break;
            }
        }
        if !accepted {
            // Fall back to the shifted previous plan (or the rollout on the first tick).
            let fallback = match &self.plan {
                Some(p) => p.shifted(),
                None => Plan {
                    x: reference[1..].to_vec(),
                    u: ref_u.clone(),
                    rho: 0.0,
                },
            };
            self.plan = Some(fallback);
            // Next tick: linearise along a fresh rollout instead of the shifted fallback, which
            // would otherwise keep the trust region where the robot can no longer go.
            self.reinit = true;
        }
        let u = self.plan.as_ref().map_or(Vector2::zeros(), |p| p.u[0]);
        self.last_command = u;
        let el = start.elapsed().as_secs_f64();
        self.stats.ticks += 1;
        self.stats.last_tick_s = el;
        self.stats.max_tick_s = self.stats.max_tick_s.max(el);
        self.stats.total_tick_s += el;
        Command {
            v_c: u.x,
            omega_c: u.y,
        }
    }
}

fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    (a + 0.5 * t).rem_euclid(t) - 0.5 * t
}

impl OuterLoop for RacingMpc {
    fn command(&mut self, m: &Measurement) -> Command {
        self.step(m)
    }

    fn telemetry(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("mpc_progress", self.laps.progress()),
            ("mpc_laps", self.laps.laps() as f64),
            ("mpc_qp_failures", self.stats.qp_failures as f64),
            ("mpc_tick_ms", 1e3 * self.stats.last_tick_s),
            ("mpc_iterations", self.stats.last_iterations as f64),
            ("mpc_rho", self.stats.last_rho),
            ("mpc_outside", self.last_outside),
        ]
    }

    fn finished(&self, _m: &Measurement) -> bool {
        self.laps.laps() >= self.cfg.laps
    }

    fn abort(&self) -> Option<String> {
        let limit = self.track.min_width();
        (self.last_outside > limit).then(|| {
            format!(
                "the robot left the track: {:.2} m beyond the border (limit {:.2} m)",
                self.last_outside, limit
            )
        })
    }
}
