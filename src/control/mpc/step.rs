//! One tick of the racing MPC (OpEn's solve step): state estimate, reference trajectory,
//! linearisation and track data, the solves, the fallback, and the blow-up checks.

use super::config::{ControllerStateEstimate, Recovery};
use super::model::{State, StepModel, NX};
use super::qp::Plan;
use super::{RacingMpc, RUNAWAY_FACTOR};
use crate::control::Command;
use crate::model::LpvKinematics;
use crate::plant::Measurement;
use clarabel::solver::SolverStatus;
use nalgebra::Vector2;
use std::time::Instant;

/// A predicted axle centre this far (m) beyond its inset line counts as an inset crossing.
const INSET_TOLERANCE: f64 = 1e-3;

/// `a` wrapped into [-pi, pi): shifted by pi, reduced by `rem_euclid(2 pi)`, shifted back (a
/// shift by -pi would give the same, the two differing by 2 pi, which `rem_euclid` removes).
fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    (a + 0.5 * t).rem_euclid(t) - 0.5 * t
}

impl RacingMpc {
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
                let (e_r, e_l) = m.steady_voltages(&self.robot);
                let (x2v, x2w) = (0.5 * (e_r + e_l), e_r - e_l);
                let last = self.cache.last_command;
                let err = [last.x - m.v, last.y - m.omega];
                let g = &self.gains;
                x[7] = (x2v / g.g1 - err[0]) / g.z1;
                x[8] = x2v;
                x[9] = (x2w / g.g2 - err[1]) / g.z2;
                x[10] = x2w;
            }
            ControllerStateEstimate::Propagate => {
                if let Some(p) = &self.cache.plan {
                    for i in 7..NX {
                        x[i] = p.x[0][i];
                    }
                }
            }
        }
        x
    }

    /// Fills `self.problem` for x(0) = `x0`, linearised along `reference` (states at t, t+1,
    /// ..., t+H: index 0 is x0; the model depends on the states only); `shifted` says the cache
    /// entries belong to one step later. Returns false (problem not filled) when a reference
    /// position is not finite.
    fn build_problem(&mut self, x0: &State, reference: &[State], shifted: bool) -> bool {
        let h = self.cfg.horizon;
        if reference.iter().any(|x| !x.iter().all(|v| v.is_finite())) {
            return false;
        }
        let pr = &mut self.problem;
        pr.x0 = *x0;
        pr.u0 = self.cache.last_command;
        pr.steps.clear();
        pr.p_ref.clear();
        pr.normals.clear();
        pr.left_bound.clear();
        pr.right_bound.clear();
        if let Some(g) = pr.grip.as_mut() {
            g.v_ref.clear();
            g.omega_ref.clear();
            for x in &reference[1..=h] {
                g.v_ref.push(x[3]);
                g.omega_ref.push(x[4]);
            }
        }
        for k in 0..h {
            let op = reference[k];
            let (theta, v, w) = (op[2], op[3], op[4]);
            let source = if shifted {
                (k + 1 < h).then_some(k + 1)
            } else {
                Some(k)
            };
            let (dt, tol) = (self.dt, self.cfg.reuse_tolerance);
            let inner = self.cache.discretization(
                self.disc.as_ref(),
                dt,
                tol,
                k,
                source,
                v,
                w,
                &mut self.stats,
            );
            let kin = LpvKinematics::with_method(theta, v, w, dt, self.cfg.kinematics);
            let pr = &mut self.problem;
            pr.steps.push(StepModel::assemble(&kin, &inner));
            let p = Vector2::new(reference[k + 1][0], reference[k + 1][1]);
            pr.p_ref.push(p);
            let j = self.track.nearest_index(&p, self.cache.hints[k]);
            self.cache.hints[k] = Some(j);
            let n = self.track.normals()[j];
            let mut bl = n.dot(&self.track.left_border()[j]) - self.margin;
            let mut br = n.dot(&self.track.right_border()[j]) + self.margin;
            // Crossed bounds meet at their midpoint (for bl == br that is bl already).
            if bl < br {
                let mid = 0.5 * (bl + br);
                bl = mid;
                br = mid;
            }
            pr.normals.push(n);
            pr.left_bound.push(bl);
            pr.right_bound.push(br);
            if k + 1 == h {
                pr.progress_dir = self.track.tangents()[j];
                if pr.terminal_speed.is_some() {
                    pr.terminal_speed = Some(self.terminal_table[j]);
                }
            }
        }
        self.cache.commit_inner();
        true
    }

    /// A first reference: roll the model forward following the centre line's curvature at
    /// v_max.
    fn rollout(&mut self, x0: &State) -> (Vec<State>, Vec<Vector2<f64>>) {
        let v_max = self.cfg.v_max;
        self.rollout_at(x0, move |_| v_max)
    }

    /// A braking plan: the speed command falls from x(0)'s speed by `decel` dt a step to zero,
    /// the yaw rate follows the centre line's curvature at that speed with the rollout's
    /// heading and offset correction scaled by the speed (so a standing robot does not turn).
    fn braking_rollout(&mut self, x0: &State, decel: f64) -> (Vec<State>, Vec<Vector2<f64>>) {
        let (v0, dt) = (x0[3].max(0.0), self.dt);
        self.rollout_at(x0, move |k| (v0 - decel * dt * (k + 1) as f64).max(0.0))
    }

    /// Rolls the model forward with v_c = `speed(k)` at step k and the steering law of
    /// [`RacingMpc::rollout`] at that speed.
    fn rollout_at(
        &mut self,
        x0: &State,
        speed: impl Fn(usize) -> f64,
    ) -> (Vec<State>, Vec<Vector2<f64>>) {
        let h = self.cfg.horizon;
        let mut xs = Vec::with_capacity(h + 1);
        let mut us = Vec::with_capacity(h);
        let mut x = *x0;
        xs.push(x);
        let mut hint = None;
        for k in 0..h {
            let p = Vector2::new(x[0], x[1]);
            let vc = speed(k);
            // The correction gains are the rollout's at v_max, scaled by vc / v_max.
            let scale = vc / self.cfg.v_max;
            let wc = if p.x.is_finite() && p.y.is_finite() {
                let pr = self.track.project(&p, hint);
                hint = Some(pr.segment);
                let (_, f, kappa) = self.track.at(pr.s);
                let heading_err = wrap_angle(f.y.atan2(f.x) - x[2]);
                (vc * kappa + scale * (2.0 * heading_err - 1.0 * pr.lateral))
                    .clamp(self.omega_bounds.0, self.omega_bounds.1)
            } else {
                0.0
            };
            let u = Vector2::new(vc, wc);
            let m = StepModel::linearize_with(
                self.disc.as_ref(),
                x[2],
                x[3],
                x[4],
                self.dt,
                self.cfg.kinematics,
            );
            x = m.step(&x, &u);
            xs.push(x);
            us.push(u);
        }
        (xs, us)
    }

    /// Why the predicted states `xs` (x_1..) count as blown up (see [`RUNAWAY_FACTOR`]), if
    /// they do.
    fn runaway(&self, x0: &State, xs: &[State]) -> Option<String> {
        let h = self.cfg.horizon as f64;
        let v_lim = RUNAWAY_FACTOR * self.cfg.v_max;
        let d_lim = RUNAWAY_FACTOR * self.cfg.v_max * h * self.dt;
        let p0 = Vector2::new(x0[0], x0[1]);
        for (k, x) in xs.iter().enumerate() {
            if !x.iter().all(|v| v.is_finite()) {
                return Some(format!("predicted state {} is not finite", k + 1));
            }
            if x[3].abs() > v_lim {
                return Some(format!(
                    "predicted speed {:.3e} m/s at step {} exceeds {v_lim} m/s",
                    x[3],
                    k + 1
                ));
            }
            let d = (Vector2::new(x[0], x[1]) - p0).norm();
            if d > d_lim {
                return Some(format!(
                    "predicted position {:.3e} m away at step {} exceeds {d_lim:.1} m",
                    d,
                    k + 1
                ));
            }
        }
        None
    }

    /// Whether a predicted axle centre of `plan` lies beyond its inset line in the last problem.
    fn crosses_inset(&self, plan: &Plan) -> bool {
        let pr = &self.problem;
        plan.x.iter().enumerate().any(|(k, x)| {
            let s = pr.normals[k].dot(&Vector2::new(x[0], x[1]));
            s > pr.left_bound[k] + INSET_TOLERANCE || s < pr.right_bound[k] - INSET_TOLERANCE
        })
    }

    fn mark_diverged(&mut self, t: f64, why: String) {
        if self.diverged.is_none() {
            self.diverged = Some(format!("diverged: {why} (t = {t:.3} s)"));
        }
    }

    /// Up to `solves` successive-linearisation solves from `reference`; true when one was
    /// accepted (its plan is then in the cache).
    fn solve_iterations(
        &mut self,
        t: f64,
        x0: &State,
        mut reference: Vec<State>,
        mut shifted: bool,
        solves: usize,
    ) -> bool {
        let mut accepted = false;
        for _ in 0..solves {
            let t0 = Instant::now();
            if let Some(why) = self.runaway(x0, &reference[1..]) {
                self.mark_diverged(t, format!("reference trajectory: {why}"));
                return false;
            }
            if !self.build_problem(x0, &reference, shifted) {
                self.mark_diverged(t, "the reference trajectory is not finite".into());
                return false;
            }
            let finite = self.problem.steps.iter().all(|m| {
                m.a.iter()
                    .chain(m.b.iter())
                    .chain(m.e.iter())
                    .all(|v| v.is_finite())
            });
            if !finite {
                self.mark_diverged(t, "the linearised prediction model is not finite".into());
                return false;
            }
            let t1 = Instant::now();
            let out = self.solver.solve(&self.problem);
            self.stats.total_linearize_s += (t1 - t0).as_secs_f64();
            self.stats.total_solve_s += t1.elapsed().as_secs_f64();
            self.stats.solves += 1;
            self.stats.last_iterations = out.iterations;
            self.stats.total_iterations += u64::from(out.iterations);
            self.last_status = out.status;
            if out.status != SolverStatus::Solved {
                self.failure_log.push((t, out.status));
                self.stats.qp_failures += 1;
                break;
            }
            if let Some(why) = self.runaway(x0, &out.plan.x) {
                self.mark_diverged(t, why);
                return false;
            }
            reference.clear();
            reference.push(*x0);
            reference.extend_from_slice(&out.plan.x);
            self.stats.last_rho = out.plan.rho;
            self.cache.plan = Some(out.plan);
            accepted = true;
            shifted = false;
        }
        accepted
    }

    /// After the solves: count an accepted plan's inset crossing, or fall back and ask for a
    /// re-initialisation next tick. The fallback is the shifted previous plan (the rollout
    /// `fallback_x`, `rollout_u` on the first tick); with [`Recovery::Brake`], from the second
    /// failed tick in a row on, a braking plan from `x0` along the centre line instead.
    fn settle_plan(
        &mut self,
        accepted: bool,
        rollout_u: Option<Vec<Vector2<f64>>>,
        fallback_x: Vec<State>,
        x0: &State,
    ) {
        if accepted {
            self.failures_in_row = 0;
            let crossed = self
                .cache
                .plan
                .as_ref()
                .is_some_and(|p| self.crosses_inset(p));
            self.stats.inset_crossings += usize::from(crossed);
            if let (Some(v_low), Some(p)) = (self.cfg.restart_below, &self.cache.plan) {
                if p.x.iter().all(|x| x[3] < v_low) {
                    self.stats.stall_restarts += 1;
                    self.cache.reinit = true;
                }
            }
            return;
        }
        self.failures_in_row += 1;
        let fallback = match (self.cfg.recovery, &self.cache.plan, rollout_u) {
            (Recovery::Brake(decel), _, _) if self.failures_in_row >= 2 => {
                self.stats.braking_plans += 1;
                let (x, u) = self.braking_rollout(x0, decel);
                Plan {
                    x: x[1..].to_vec(),
                    u,
                    ..Plan::default()
                }
            }
            (_, Some(p), _) => p.shifted(),
            (_, None, u) => Plan {
                x: fallback_x,
                u: u.unwrap_or_default(),
                ..Plan::default()
            },
        };
        self.cache.plan = Some(fallback);
        // Next tick: linearise along a fresh rollout instead of the shifted fallback, which
        // would otherwise keep the trust region where the robot can no longer go.
        self.cache.reinit = true;
    }

    /// One MPC step from a measurement: returns the command (and keeps the plan).
    pub fn step(&mut self, m: &Measurement) -> Command {
        let start = Instant::now();
        if self.diverged.is_some() {
            return Command {
                v_c: 0.0,
                omega_c: 0.0,
            };
        }
        if self.stats.ticks == 0 && self.cache.plan.is_none() {
            // The command "before" the first tick is the motion the robot already has: zero
            // from rest, (v, omega) for a start in motion, where the inner loop was preloaded to
            // hold exactly that. Otherwise the dU weight R would hold the first command near
            // zero and brake a robot that starts at speed, and the PI-state reconstruction would
            // see a 2 m/s error that is not there. (No plan and no tick go together: every tick
            // that counts itself keeps a plan, and one that diverges ends the controller.)
            self.cache.last_command = Vector2::new(m.v, m.omega);
        }
        let x0 = self.estimate_state(m);
        if !x0.iter().all(|v| v.is_finite()) {
            self.mark_diverged(m.t, "the measured state is not finite".into());
            return Command {
                v_c: 0.0,
                omega_c: 0.0,
            };
        }
        let p = Vector2::new(m.pose.x, m.pose.y);
        self.laps.update(&self.track, m.t, &p);
        self.last_outside = self
            .footprint
            .violation(&self.track, &m.pose, None)
            .max(0.0);
        let reinit = std::mem::take(&mut self.cache.reinit);
        let (reference, rollout_u, shifted, solves) = match &self.cache.plan {
            Some(plan) if !reinit => {
                let mut r = Vec::with_capacity(self.cfg.horizon + 1);
                r.push(x0);
                r.extend_from_slice(&plan.shifted().x);
                (r, None, true, 1)
            }
            _ => {
                let (r, u) = self.rollout(&x0);
                let solves = if reinit {
                    self.stats.reinitializations += 1;
                    self.cfg.reinit_solves
                } else {
                    1 + self.cfg.warmup_iterations
                };
                (r, Some(u), false, solves)
            }
        };
        let before = self.stats.solves;
        let fallback_x = reference[1..].to_vec();
        let accepted = self.solve_iterations(m.t, &x0, reference, shifted, solves);
        if reinit {
            self.stats.reinit_solves += self.stats.solves - before;
        }
        if self.diverged.is_some() {
            return Command {
                v_c: 0.0,
                omega_c: 0.0,
            };
        }
        self.settle_plan(accepted, rollout_u, fallback_x, &x0);
        let u = self
            .cache
            .plan
            .as_ref()
            .map_or(Vector2::zeros(), |p| p.u[0]);
        self.cache.last_command = u;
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

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    /// `wrap_angle` against its definition: the angle a - 2 pi k in [-pi, pi), with k picked by
    /// hand for each case.
    #[test]
    fn wrap_angle_maps_onto_minus_pi_to_pi() {
        let cases = [
            (0.0, 0.0),
            (0.3, 0.3),
            (-0.3, -0.3),
            (3.0, 3.0),
            (-3.0, -3.0),
            (PI, -PI),
            (-PI, -PI),
            (1.5 * PI, -0.5 * PI),
            (-1.5 * PI, 0.5 * PI),
            (7.0, 7.0 - 2.0 * PI),
            (-7.0, -7.0 + 2.0 * PI),
            (20.0, 20.0 - 6.0 * PI),
        ];
        for (a, want) in cases {
            let got = wrap_angle(a);
            assert!((got - want).abs() < 1e-12, "wrap({a}) = {got}, want {want}");
        }
    }
}

#[cfg(test)]
mod inset_tests {
    use super::super::{MpcConfig, RacingMpc};
    use super::{Plan, State, INSET_TOLERANCE};
    use crate::control::PiGains;
    use crate::model::Pose;
    use crate::plant::Measurement;
    use crate::robot::Robot;
    use crate::track::Track;
    use nalgebra::Vector2;

    /// An MPC on a 4 m circle after one tick, so that its last problem holds inset lines.
    fn ticked() -> RacingMpc {
        let robot = Robot::table1();
        let track = Track::circle(4.0, 200, 1.5).unwrap();
        let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, MpcConfig::default());
        let pose = Pose {
            x: 4.0,
            y: 0.0,
            theta: std::f64::consts::FRAC_PI_2,
        };
        mpc.step(&Measurement::from_motion(
            &robot,
            0.0,
            pose,
            (1.0, 0.25),
            (0.0, 0.0),
        ));
        mpc
    }

    /// A plan whose k-th axle centre q satisfies n_k . q = `offset(k)` (q = n_k offset(k)).
    fn plan_at(mpc: &RacingMpc, offset: impl Fn(usize) -> f64) -> Plan {
        let pr = &mpc.problem;
        let x = (0..pr.normals.len())
            .map(|k| {
                let q = pr.normals[k] * offset(k);
                let mut s = State::zeros();
                s[0] = q.x;
                s[1] = q.y;
                s
            })
            .collect();
        Plan {
            x,
            u: vec![Vector2::zeros(); pr.normals.len()],
            ..Plan::default()
        }
    }

    /// A crossing is an axle centre beyond its inset line by more than `INSET_TOLERANCE`
    /// (1 mm), on either side, at any step: 2 mm beyond counts, 0.5 mm beyond or inside does
    /// not.
    #[test]
    fn an_inset_crossing_is_a_step_beyond_either_line_by_more_than_a_millimetre() {
        let mpc = ticked();
        let pr = &mpc.problem;
        let (bl, br) = (pr.left_bound.clone(), pr.right_bound.clone());
        assert!(bl.iter().zip(&br).all(|(l, r)| l > r));
        let mid = |k: usize| 0.5 * (bl[k] + br[k]);
        assert!(!mpc.crosses_inset(&plan_at(&mpc, mid)));
        let tol = INSET_TOLERANCE;
        for step in [0, 7, 14] {
            for (side, beyond) in [
                (0, 2.0 * tol),
                (0, 0.5 * tol),
                (1, 2.0 * tol),
                (1, 0.5 * tol),
            ] {
                let plan = plan_at(&mpc, |k| {
                    if k != step {
                        mid(k)
                    } else if side == 0 {
                        bl[k] + beyond
                    } else {
                        br[k] - beyond
                    }
                });
                assert_eq!(
                    mpc.crosses_inset(&plan),
                    beyond > tol,
                    "step {step}, side {side}, {beyond} m beyond"
                );
            }
        }
    }

    /// An accepted plan that crosses adds one to `inset_crossings`; one that does not, none.
    #[test]
    fn accepted_crossing_plans_are_counted() {
        let mut mpc = ticked();
        let before = mpc.stats.inset_crossings;
        let (bl, br) = (
            mpc.problem.left_bound.clone(),
            mpc.problem.right_bound.clone(),
        );
        let inside = plan_at(&mpc, |k| 0.5 * (bl[k] + br[k]));
        let crossing = plan_at(&mpc, |k| bl[k] + 0.01);
        mpc.cache.plan = Some(inside);
        mpc.settle_plan(true, None, Vec::new(), &State::zeros());
        assert_eq!(mpc.stats.inset_crossings, before);
        mpc.cache.plan = Some(crossing);
        mpc.settle_plan(true, None, Vec::new(), &State::zeros());
        mpc.cache.plan = Some(plan_at(&mpc, |k| br[k] - 0.01));
        mpc.settle_plan(true, None, Vec::new(), &State::zeros());
        assert_eq!(mpc.stats.inset_crossings, before + 2);
    }
}

#[cfg(test)]
mod rollout_tests {
    use super::super::{MpcConfig, RacingMpc};
    use super::State;
    use crate::control::PiGains;
    use crate::robot::Robot;
    use crate::scene::load_track;
    use nalgebra::Vector2;

    /// The first input of the rollout is its steering law at x(0) (`rollout`): v_c = v_max,
    /// omega_c = v_max kappa + 2 (heading error) - 1 (lateral offset), clamped to (26d), with
    /// kappa, the tangent and the offset those of x(0)'s projection onto the centre line
    /// (`Track::project` and `Track::at`, tested in tests/track_*.rs). The case: orca (scale 5)
    /// near a centre-line vertex 1 m before the sharpest point, the robot 0.3 m to the left and
    /// turned 0.1 rad to the right of the vertex tangent; omega_c is then well inside the
    /// +-2.156 rad/s of (26d), so the clamp does not act.
    #[test]
    fn the_rollout_starts_with_its_steering_law() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let track = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
        let robot = Robot::table1().with_cg_offset(-0.04);
        let cfg = MpcConfig::default();
        // The vertex 1 m of arc before the sharpest point (as measured along the centre line).
        let kap = track.curvature();
        let sharpest = (0..kap.len())
            .max_by(|&a, &b| kap[a].abs().total_cmp(&kap[b].abs()))
            .unwrap();
        let s_apex = track.arc_lengths()[sharpest];
        let i = (0..kap.len())
            .min_by(|&a, &b| {
                let da = (track.arc_lengths()[a] - (s_apex - 1.0)).abs();
                let db = (track.arc_lengths()[b] - (s_apex - 1.0)).abs();
                da.total_cmp(&db)
            })
            .unwrap();
        let (p, f, kappa) = track.at(track.arc_lengths()[i]);
        assert!((0.1..0.5).contains(&kappa), "kappa {kappa}");
        let n = Vector2::new(-f.y, f.x);
        let mut mpc = RacingMpc::new(track.clone(), robot, PiGains::D2, cfg);
        let (lo, hi) = mpc.omega_bounds;
        let mut x0 = State::zeros();
        let q = p + n * 0.3;
        x0[0] = q.x;
        x0[1] = q.y;
        x0[2] = f.y.atan2(f.x) - 0.1;
        x0[3] = 1.0;
        x0[4] = kappa;
        let (xs, us) = mpc.rollout(&x0);
        assert_eq!((xs.len(), us.len()), (16, 15));
        assert_eq!(xs[0], x0);
        let pr = track.project(&q, None);
        assert!((pr.lateral - 0.3).abs() < 0.01, "{pr:?}");
        let (_, f_s, kappa_s) = track.at(pr.s);
        let heading_error = f_s.y.atan2(f_s.x) - x0[2];
        assert!((heading_error - 0.1).abs() < 0.05, "{heading_error}");
        let want = cfg.v_max * kappa_s + 2.0 * heading_error - pr.lateral;
        assert!(want > lo + 1.0 && want < hi - 1.0, "{want}");
        assert_eq!(us[0].x, cfg.v_max);
        assert!((us[0].y - want).abs() < 1e-12, "{} vs {want}", us[0].y);

        // A non-finite position steers straight (omega_c = 0) instead of projecting it; the
        // non-finite states that follow are what the runaway check reports.
        x0[0] = f64::NAN;
        let (xs, us) = mpc.rollout(&x0);
        assert_eq!(us[0], Vector2::new(cfg.v_max, 0.0));
        assert!(xs[1].iter().any(|v| !v.is_finite()));
    }
}
