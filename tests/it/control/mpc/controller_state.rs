//! What the racing MPC reports of itself, against closed forms: the bounds of (26c) and (26d)
//! it builds from its configuration and track, the controller states it reconstructs from a
//! measurement (the quasi-static armature equation and the PI law, inverted by hand), the
//! progress it reads along a circle, the plan it keeps and the Clarabel solver it builds once.

use diffdrive::control::mpc::{LpvInner, MpcConfig, RacingMpc, StepModel, NX};
use diffdrive::control::{OuterLoop, OuterStatus, PiGains, Telemetry};
use diffdrive::model::Pose;
use diffdrive::plant::{Measurement, Plant};
use diffdrive::robot::Robot;
use diffdrive::track::Track;
use nalgebra::Vector2;

use crate::support::mpc_rig as common;

/// A counter-clockwise circle of radius 4 m, 200 points, 1.5 m wide: its centre line's Menger
/// curvature is exactly 1/R at every point (three points of a circle span that circle).
fn circle() -> Track {
    Track::circle(4.0, 200, 1.5).unwrap()
}

/// (26d): omega_c within v_max (kappa_min, kappa_max); on the circle both are v_max / R =
/// 2 / 4 = 0.5 rad/s. (26c): v_c within v_max +- epsilon with a band, else 0..v_max.
#[test]
fn the_input_bounds_are_those_of_26c_and_26d() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let cfg = MpcConfig::default();
    assert_eq!(cfg.v_max, 2.0);
    let mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, cfg);
    let (lo, hi) = mpc.omega_bounds();
    assert!(
        (lo - 0.5).abs() < 1e-12 && (hi - 0.5).abs() < 1e-12,
        "{lo} {hi}"
    );
    let w = &mpc.last_problem().weights;
    assert_eq!((w.omega_min, w.omega_max), (lo, hi));
    assert_eq!((w.v_min, w.v_max), (0.0, 2.0));
    assert_eq!((w.r.x, w.r.y, w.q_rho), (1.5, 1.5, 1e6));
    assert_eq!(w.trust_region, 1.5);

    let banded = MpcConfig {
        speed_band: Some(0.25),
        ..MpcConfig::default()
    };
    let mpc = RacingMpc::new(circle(), robot, PiGains::D2, banded);
    let w = &mpc.last_problem().weights;
    assert_eq!((w.v_min, w.v_max), (1.75, 2.25));
}

/// `Reconstruct` inverts two relations (see `ControllerStateEstimate`): per wheel the armature
/// voltage e = r_a i + k_b k_g omega_wheel (di/dt = 0), with e_bar = (e_r + e_l) / 2 and
/// delta_e = e_r - e_l the roll-off outputs x2_v, x2_omega; and the PI law at rest of the
/// roll-off, x2 = g (err + z x1), with err the last command minus the measurement (the last
/// command of a fresh MPC is zero). The test picks x1 and x2, builds the measurement whose
/// currents and wheel speeds give those voltages, and reads them back.
#[test]
fn reconstruct_inverts_the_armature_equation_and_the_pi_law() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let g = PiGains::D2;
    let mpc = RacingMpc::new(circle(), robot.clone(), g, MpcConfig::default());
    let mot = &robot.motor;
    let kb = mot.back_emf_constant * mot.gear_ratio;
    let (v, omega) = (0.8, -0.3);
    // Wanted controller states.
    let (x2v, x2w) = (3.0, -1.2);
    let (e_r, e_l) = (x2v + 0.5 * x2w, x2v - 0.5 * x2w);
    // Currents picked freely; the wheel speeds then carry the rest of each voltage.
    let (i_r, i_l) = (0.4, -0.15);
    let m = Measurement {
        t: 0.0,
        pose: Pose {
            x: 4.0,
            y: 0.1,
            theta: 1.5,
        },
        v,
        omega,
        i_r,
        i_l,
        wheel_speed_r: (e_r - mot.resistance * i_r) / kb,
        wheel_speed_l: (e_l - mot.resistance * i_l) / kb,
    };
    let x = mpc.estimate_state(&m);
    assert_eq!(x.len(), NX);
    let want_head = [4.0, 0.1, 1.5, v, omega, i_r, i_l];
    for (k, want) in want_head.iter().enumerate() {
        assert_eq!(x[k], *want, "state {k}");
    }
    // x2 = g (err + z x1) with err = 0 - v (resp. 0 - omega).
    let x1v = (x2v / g.g1 + v) / g.z1;
    let x1w = (x2w / g.g2 + omega) / g.z2;
    for (k, want) in [(7, x1v), (8, x2v), (9, x1w), (10, x2w)] {
        assert!((x[k] - want).abs() < 1e-12, "state {k}: {} vs {want}", x[k]);
    }
}

/// Drives the MPC on the LPV plant for `ticks` ticks (`common::Rig`, on the exact clock).
fn drive(mpc: &mut RacingMpc, robot: &Robot, pose: Pose, ticks: usize) -> Vec<(f64, f64)> {
    let mut rig = common::Rig::new(robot, pose);
    (0..ticks)
        .map(|_| {
            let c = rig.tick(mpc);
            assert_eq!(
                mpc.plan().map(|p| (p.u[0].x, p.u[0].y)),
                Some((c.v_c, c.omega_c)),
                "the command sent is the kept plan's first input"
            );
            (c.v_c, c.omega_c)
        })
        .collect()
}

/// The QP's structure is fixed by the horizon and presolve is off, so Clarabel is built on the
/// first solve and updated in place on every later one: one build over many ticks.
#[test]
fn the_solver_is_built_once_and_updated_in_place() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let track = circle();
    let pose = track.start_pose();
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, MpcConfig::default());
    assert_eq!(mpc.stats().solver_builds, 0);
    drive(&mut mpc, &robot, pose, 12);
    let s = mpc.stats();
    assert!(s.solves >= 12, "{s:?}");
    assert_eq!(s.solver_builds, 1, "{s:?}");
}

/// Progress is the unwrapped arc length of the projection onto the centre line: measurements
/// at the circle's vertices k = 0, 1, ..., 12 read k chords, 2 R sin(pi / n) each.
#[test]
fn progress_is_the_arc_length_along_the_centre_line() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let (r, n) = (4.0, 200);
    let mut mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, MpcConfig::default());
    let chord = 2.0 * r * (std::f64::consts::PI / n as f64).sin();
    for k in 0..=12 {
        mpc.step(&at_vertex(&robot, k, k as f64 / 15.0));
        let want = k as f64 * chord;
        assert!(
            (mpc.progress() - want).abs() < 1e-9,
            "vertex {k}: {} vs {want}",
            mpc.progress()
        );
    }
}

/// The measurement at vertex `k` of the 200-point circle of radius 4 m at time `t`, heading
/// along the centre line.
fn at_vertex(robot: &Robot, k: usize, t: f64) -> Measurement {
    let a = std::f64::consts::TAU * k as f64 / 200.0;
    let pose = Pose {
        x: 4.0 * a.cos(),
        y: 4.0 * a.sin(),
        theta: a + std::f64::consts::FRAC_PI_2,
    };
    Measurement::from_motion(robot, t, pose, (1.0, 0.25), (0.0, 0.0))
}

/// A lap is the centre line's length from the start: measurements every second vertex, one a
/// tick of 1/15 s, from vertex 0 at t = 0 reach vertex 200 (the start again) at t = 100/15 s;
/// the crossing is interpolated between the ticks around it, so the one lap reads 100/15 s
/// (up to rounding), the status turns `Finished` with it (one lap asked, the default) and not
/// before.
#[test]
fn one_lap_round_the_circle_is_counted_and_finishes_the_run() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let cfg = MpcConfig::default();
    assert_eq!(cfg.laps, 1);
    let mut mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, cfg);
    for k in 0..=101 {
        let m = at_vertex(&robot, 2 * k, k as f64 / 15.0);
        if k <= 100 {
            let status = mpc.status(&m);
            assert_eq!(
                status,
                OuterStatus::Running,
                "tick {k}: finished before the lap"
            );
        }
        mpc.step(&m);
        if k < 100 {
            assert_eq!(mpc.laps(), 0, "tick {k}");
        }
    }
    assert_eq!(mpc.laps(), 1);
    let m = at_vertex(&robot, 204, 102.0 / 15.0);
    assert_eq!(mpc.status(&m), OuterStatus::Finished);
    let times = mpc.lap_times();
    assert_eq!(times.len(), 1);
    assert!((times[0] - 100.0 / 15.0).abs() < 1e-9, "{times:?}");
}

/// The telemetry the sim loop records: the racing MPC's six values, each that of its accessor.
#[test]
fn telemetry_reports_the_controllers_own_counters() {
    use diffdrive::control::OuterLoop;
    let robot = Robot::table1().with_cg_offset(-0.04);
    let mut mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, MpcConfig::default());
    for k in 0..6 {
        mpc.step(&at_vertex(&robot, 2 * k, k as f64 / 15.0));
    }
    let s = mpc.stats();
    assert!(s.last_iterations > 0 && mpc.progress() > 0.5, "{s:?}");
    let Telemetry::Racing(tel) = mpc.telemetry() else {
        panic!("the MPC reports racing telemetry");
    };
    assert_eq!(tel.progress, mpc.progress());
    assert_eq!(tel.laps, mpc.laps());
    assert_eq!(tel.qp_failures, mpc.qp_failures());
    assert_eq!(tel.iterations, s.last_iterations);
    assert_eq!(tel.rho, s.last_rho);
    // On the centre line, heading along it, the 0.25 m wide chassis is inside the 1.5 m track.
    assert_eq!(tel.outside, 0.0);
}

/// The default inset is half the chassis width (`BorderInset::HalfWidth`): 0.25 / 2 m for the
/// Table I robot. The axle-centre constraints of (20-21) are the borders pulled in by it: on
/// the circle the inward normal n gives n . p = -R on the centre line, so
/// n . p <= -R + w / 2 - margin and n . p >= -R - w / 2 + margin. On a track narrower than
/// twice the margin the two lines would cross; both then sit on the centre line.
#[test]
fn the_border_constraints_are_the_borders_pulled_in_by_the_margin() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    assert_eq!(robot.chassis_width, 0.25);
    for (width, left, right) in [
        (1.5, -4.0 + 0.75 - 0.125, -4.0 - 0.75 + 0.125),
        (0.2, -4.0, -4.0),
    ] {
        let track = Track::circle(4.0, 200, width).unwrap();
        let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, MpcConfig::default());
        assert_eq!(mpc.border_margin(), 0.125);
        mpc.step(&at_vertex(&robot, 0, 0.0));
        let pr = mpc.last_problem();
        assert_eq!(pr.left_bound.len(), 15);
        for k in 0..15 {
            let (l, r) = (pr.left_bound[k], pr.right_bound[k]);
            assert!(
                (l - left).abs() < 1e-9 && (r - right).abs() < 1e-9,
                "width {width}, step {k}: {l} {r}"
            );
        }
    }
}

/// `save_qp_clarabel` writes the last QP in Clarabel's file format: reloaded and solved, it
/// gives the MPC's own solution (same data and settings); before any solve it is an error.
#[test]
fn the_last_qp_saved_in_clarabels_format_solves_to_the_same_plan() {
    use clarabel::solver::{DefaultSolver, IPSolver, SolverJSONReadWrite, SolverStatus};
    let robot = Robot::table1().with_cg_offset(-0.04);
    let mut mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, MpcConfig::default());
    let dir = std::env::temp_dir().join(format!("diffdrive-mpc-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("qp.clarabel.json");
    assert!(mpc.save_qp_clarabel(&path).is_err(), "no QP yet");
    assert!(!path.exists());
    mpc.step(&at_vertex(&robot, 0, 0.0));
    mpc.save_qp_clarabel(&path).unwrap();
    let mut f = std::fs::File::open(&path).unwrap();
    let mut again = DefaultSolver::<f64>::load_from_file(&mut f, None).unwrap();
    again.solve();
    assert_eq!(again.solution.status, SolverStatus::Solved);
    let x = mpc.export_qp().unwrap().x;
    let err = x
        .iter()
        .zip(&again.solution.x)
        .map(|(a, b)| (a - b).abs() / (1.0 + a.abs()))
        .fold(0.0, f64::max);
    // As in tests/it/control/mpc/condensed_vs_sparse.rs: the same iterations up to the rounding of the
    // equilibration.
    assert!(err < 1e-7, "{err:e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Successive linearisation (module docs of `control::mpc`, step 2): the second tick's QP is
/// built along the first tick's plan shifted one step, [x0, x_2, ..., x_H, 2 x_H - x_{H-1}]:
/// step k predicts the position of reference k + 1 and is linearised at reference k, the
/// kinematics always afresh, the inner loop either afresh (the same bits as
/// `StepModel::linearize` there) or re-used from the first tick's step k + 1 (the same bits as
/// that step's inner block). Both kinds occur on this run.
#[test]
fn the_second_tick_linearises_along_the_shifted_plan() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let track = circle();
    let pose = track.start_pose();
    let cfg = MpcConfig::default();
    let (h, dt) = (cfg.horizon, 1.0 / cfg.rate_hz);
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    let mut rig = common::Rig::new(&robot, pose);
    rig.tick(&mut mpc);
    let plant = &rig.plant;
    let plan1 = mpc.plan().unwrap().clone();
    let steps1 = mpc.last_problem().steps.clone();
    let solves1 = mpc.stats().solves;
    // The first tick: the rollout's solve and `warmup_iterations` (3) re-linearised ones.
    assert_eq!(solves1, 1 + cfg.warmup_iterations);
    assert_eq!(cfg.warmup_iterations, 3);
    let m = plant.measurement();
    let x0 = mpc.estimate_state(&m);
    mpc.step(&m);
    assert_eq!(
        mpc.stats().solves,
        solves1 + 1,
        "one solve on a shifted tick"
    );
    let mut reference = vec![x0];
    reference.extend(plan1.shifted().x);
    assert_eq!(reference.len(), h + 1);
    let pr = mpc.last_problem();
    assert_eq!(pr.x0, x0);
    let disc = LpvInner {
        robot: robot.clone(),
        gains: PiGains::D2,
        method: cfg.inner_method,
    };
    let (mut fresh, mut reused) = (0, 0);
    for k in 0..h {
        let next = reference[k + 1];
        assert_eq!(pr.p_ref[k], Vector2::new(next[0], next[1]), "step {k}");
        let op = reference[k];
        let want = StepModel::linearize(&disc, op[2], op[3], op[4], dt);
        let got = &pr.steps[k];
        let kinematic = |m: &StepModel| {
            (
                m.a.fixed_rows::<3>(0).into_owned(),
                m.e.fixed_rows::<3>(0).into_owned(),
            )
        };
        assert_eq!(kinematic(got), kinematic(&want), "step {k}");
        let inner_block = |m: &StepModel| {
            (
                m.a.fixed_view::<8, 8>(3, 3).into_owned(),
                m.b.fixed_rows::<8>(3).into_owned(),
                m.e.fixed_rows::<8>(3).into_owned(),
            )
        };
        if inner_block(got) == inner_block(&want) {
            fresh += 1;
        } else {
            assert!(k + 1 < h, "step {k}: the last step has nothing to re-use");
            assert_eq!(inner_block(got), inner_block(&steps1[k + 1]), "step {k}");
            reused += 1;
        }
    }
    assert!(fresh > 0 && reused > 0, "{fresh} fresh, {reused} re-used");
    // The progress direction of (26a) is the tangent at the centre-line point nearest the last
    // predicted position: on the circle, at the vertex nearest its polar angle, the tangent
    // (-sin a_j, cos a_j) (central differences of a regular polygon are perpendicular to the
    // radius).
    let last = pr.p_ref[h - 1];
    let step = std::f64::consts::TAU / 200.0;
    let a_j = (last.y.atan2(last.x) / step).round() * step;
    let want = Vector2::new(-a_j.sin(), a_j.cos());
    assert!(
        (pr.progress_dir - want).norm() < 1e-9,
        "{:?} vs {want:?}",
        pr.progress_dir
    );
}

/// `abort` asks to stop once the robot's footprint is beyond the border by more than the
/// track's narrowest width (1.5 m here): not on the centre line, not 0.5 m beyond the outer
/// border, yes 3 m beyond it.
#[test]
fn the_run_is_aborted_once_the_robot_is_a_track_width_outside() {
    use diffdrive::control::OuterLoop;
    let robot = Robot::table1().with_cg_offset(-0.04);
    for (radius, aborted) in [(4.0, false), (4.75 + 0.5, false), (4.75 + 3.0, true)] {
        let mut mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, MpcConfig::default());
        let pose = Pose {
            x: radius,
            y: 0.0,
            theta: std::f64::consts::FRAC_PI_2,
        };
        let m = Measurement::from_motion(&robot, 0.0, pose, (0.5, 0.0), (0.0, 0.0));
        mpc.step(&m);
        let why = match mpc.status(&m) {
            OuterStatus::Aborted(why) => Some(why),
            _ => None,
        };
        assert_eq!(why.is_some(), aborted, "r = {radius}: {why:?}");
        if let Some(why) = why {
            assert!(why.starts_with("the robot left the track"), "{why}");
        }
    }
}

/// The run's totals add up over its solves: every solve takes at least one interior-point
/// iteration and at most `max_iter`, so solves <= total_iterations <= solves x max_iter, and
/// total_iterations exceeds the last solve's count; the time spent
/// linearising and solving is positive and within the ticks' total.
#[test]
fn the_stats_accumulate_over_the_solves() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let track = circle();
    let pose = track.start_pose();
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, MpcConfig::default());
    drive(&mut mpc, &robot, pose, 8);
    let s = mpc.stats();
    assert!(s.solves >= 8 && s.last_iterations >= 1, "{s:?}");
    // Each solve also stops by Clarabel's max_iter.
    let max_iter = u64::from(MpcConfig::default().solver.max_iter);
    assert!(
        s.total_iterations >= s.solves as u64
            && s.total_iterations > s.last_iterations as u64
            && s.total_iterations <= s.solves as u64 * max_iter,
        "{s:?}"
    );
    assert!(s.total_linearize_s > 0.0 && s.total_solve_s > 0.0, "{s:?}");
    assert!(
        s.total_linearize_s + s.total_solve_s <= s.total_tick_s,
        "{s:?}"
    );
}

/// The default settings with H = 10 (so that H dt = 2/3 s, not 1 s, and the runaway distance
/// 10 v_max H dt is told apart from sums such as 10 v_max + H dt).
fn ten_step_horizon() -> MpcConfig {
    MpcConfig {
        horizon: 10,
        ..MpcConfig::default()
    }
}

/// The blow-up limits of `RUNAWAY_FACTOR` (10): a speed above 10 v_max = 20 m/s, a position
/// farther than 10 v_max H dt from x(0) (H = 10, dt = 1/15 s: 13.3 m). A measured robot put
/// 12.3 m from the plan it was following stays inside the limit; one put 17 m away is
/// reported as a blown-up reference.
#[test]
fn a_reference_farther_than_the_runaway_distance_is_a_divergence() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let cfg = ten_step_horizon();
    for (jump, diverged) in [(12.3, false), (17.0, true)] {
        let track = circle();
        let pose = track.start_pose();
        let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
        drive(&mut mpc, &robot, pose, 3);
        let mut m = Measurement::from_motion(&robot, 0.2, pose, (0.3, 0.0), (0.0, 0.0));
        // Straight out from the centre, away from the plan near (4, 0.3).
        m.pose.x += jump;
        mpc.step(&m);
        let why = mpc.diverged();
        assert_eq!(why.is_some(), diverged, "{jump} m: {why:?}");
        if let Some(why) = why {
            assert!(
                why.contains("reference trajectory: predicted position"),
                "{why}"
            );
        }
    }
}

/// An inner loop whose speed state jumps to `v` in one step (A_d = 0, B_d = 0, E_d = v on the
/// speed): its predicted speed is `v` from step 1 on.
struct SpeedJump(f64);

impl diffdrive::control::mpc::InnerDiscretizer for SpeedJump {
    fn discrete(&self, _v: f64, _omega: f64, _dt: f64) -> diffdrive::control::mpc::DiscreteInner {
        let mut e = nalgebra::SVector::<f64, 8>::zeros();
        e[0] = self.0;
        diffdrive::control::mpc::DiscreteInner {
            a: nalgebra::SMatrix::zeros(),
            b: nalgebra::SMatrix::zeros(),
            e,
        }
    }
}

/// A predicted speed of 15 m/s is under the 20 m/s limit (and its 10 steps of 1/15 s cover
/// 10 m, under the 13.3 m one); 25 m/s is reported as a predicted speed beyond 20 m/s.
#[test]
fn a_predicted_speed_beyond_ten_times_v_max_is_a_divergence() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let cfg = ten_step_horizon();
    for (v, diverged) in [(15.0, false), (25.0, true)] {
        let track = circle();
        let pose = track.start_pose();
        let mut mpc = RacingMpc::with_discretizer(
            track,
            robot.clone(),
            PiGains::D2,
            Box::new(SpeedJump(v)),
            cfg,
        )
        .unwrap();
        mpc.step(&Measurement::from_motion(
            &robot,
            0.0,
            pose,
            (0.0, 0.0),
            (0.0, 0.0),
        ));
        let why = mpc.diverged();
        assert_eq!(why.is_some(), diverged, "{v} m/s: {why:?}");
        if let Some(why) = why {
            assert!(why.contains("predicted speed"), "{why}");
            assert!(why.contains("exceeds 20 m/s"), "{why}");
        }
    }
}

/// The command "before" the first tick is the motion the robot already has (see
/// `RacingMpc::step`): the first QP's u0, from which dU is counted, is the measured (v, omega).
#[test]
fn a_start_in_motion_counts_its_motion_as_the_last_command() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let mut mpc = RacingMpc::new(circle(), robot.clone(), PiGains::D2, MpcConfig::default());
    mpc.step(&at_vertex(&robot, 0, 0.0));
    assert_eq!(mpc.last_problem().u0, Vector2::new(1.0, 0.25));
}
