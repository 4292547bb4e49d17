//! The racing MPC's options beyond the paper's QP, each against a closed form or the QP's own
//! data: the exact kinematics step is the arc; per-stage border slacks carry the weights
//! q_rho and q_lin in P and q and each stage's border rows use their own slack; the friction
//! circle holds a robot in a steady turn at the closed-form speed sqrt(a r / sqrt(1 +
//! d^2 / r^2)); the track-limit rule ends a model-plant race at a chassis corner beyond the
//! border, or only counts it.

use diffdrive::control::mpc::{
    BorderInset, BorderSlack, GripLimit, KinematicsMethod, MpcConfig, RacingMpc,
};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::{LpvKinematics, Pose};
use diffdrive::plant::{LpvModelPlant, Measurement};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate_on_track, SimConfig, TrackLimitMode, TrackLimits};
use diffdrive::track::{Footprint, Track};
use nalgebra::Vector3;

/// The arc driven at constant (v, omega) for dt from (x, y, theta), in closed form:
/// x + v/omega (sin(theta + omega dt) - sin theta), y - v/omega (cos(theta + omega dt) - cos theta).
fn arc(p: &Vector3<f64>, v: f64, w: f64, dt: f64) -> Vector3<f64> {
    let th = p[2] + w * dt;
    Vector3::new(
        p[0] + v / w * (th.sin() - p[2].sin()),
        p[1] - v / w * (th.cos() - p[2].cos()),
        th,
    )
}

#[test]
fn the_exact_step_is_the_arc_and_euler_drifts_by_v_omega_dt2_over_2() {
    let (v, w, dt) = (2.0, 1.2, 1.0 / 15.0);
    for theta in [0.0, 0.7, -2.5, 3.1] {
        let p = Vector3::new(1.5, -0.4, theta);
        let want = arc(&p, v, w, dt);
        let exact = LpvKinematics::with_method(theta, v, w, dt, KinematicsMethod::Exact);
        let got = exact.step(&p, v, w);
        assert!(
            (got - want).norm() < 1e-12,
            "theta {theta}: {got} vs {want}"
        );
        // Off the operating point by dv, domega the linearised step is the arc to first order.
        let (dv, dw) = (1e-5, -2e-5);
        let off = exact.step(&p, v + dv, w + dw);
        let true_off = arc(&p, v + dv, w + dw, dt);
        assert!(
            (off - true_off).norm() < 1e-9,
            "first order: {}",
            (off - true_off).norm()
        );
        // Euler holds the heading: its end point is off the arc by about v omega dt^2 / 2
        // (5.3 mm here); the midpoint step by v dt (1 - sinc(omega dt / 2)), 0.007 mm.
        let euler = LpvKinematics::with_method(theta, v, w, dt, KinematicsMethod::Euler);
        let e_err = (euler.step(&p, v, w) - want).fixed_rows::<2>(0).norm();
        assert!(
            (e_err - v * w * dt * dt / 2.0).abs() < 0.05 * e_err,
            "{e_err}"
        );
        let mid = LpvKinematics::with_method(theta, v, w, dt, KinematicsMethod::Midpoint);
        let m_err = (mid.step(&p, v, w) - want).norm();
        let a: f64 = 0.5 * w * dt;
        assert!(
            (m_err - v * dt * (1.0 - a.sin() / a)).abs() < 1e-12,
            "{m_err}"
        );
    }
    // At omega = 0 the exact step is a straight line (the sinc's series branch).
    let p = Vector3::new(0.0, 0.0, 0.3);
    let s =
        LpvKinematics::with_method(0.3, 2.0, 0.0, dt, KinematicsMethod::Exact).step(&p, 2.0, 0.0);
    let want = Vector3::new(2.0 * dt * 0.3f64.cos(), 2.0 * dt * 0.3f64.sin(), 0.3);
    assert!((s - want).norm() < 1e-15);
}

/// An MPC on a 3 m circle, 1.5 m wide, after one tick from the start line at 1 m/s.
fn ticked(cfg: MpcConfig, robot: &Robot) -> RacingMpc {
    let track = Track::circle(3.0, 200, 1.5).unwrap();
    let pose = track.start_pose();
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    mpc.step(&Measurement::from_motion(
        robot,
        0.0,
        pose,
        (1.0, 0.3),
        (0.0, 0.0),
    ));
    mpc
}

#[test]
fn per_stage_slacks_appear_in_the_qp_with_the_stated_weights() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let h = 12;
    let cfg = MpcConfig {
        horizon: h,
        q_rho: 7.0,
        q_rho_linear: 3.0,
        border_slack: BorderSlack::PerStage,
        ..MpcConfig::default()
    };
    let mpc = ticked(cfg, &robot);
    let qp = mpc.export_qp().expect("solved once");
    // Lifted form: u (2H), p (2H), then the H slacks.
    assert_eq!(qp.n, 4 * h + h);
    let rho0 = 4 * h;
    // P: each slack column holds 2 q_rho on its diagonal and nothing else.
    for k in 0..h {
        let c = rho0 + k;
        let (a, b) = (qp.p.colptr[c], qp.p.colptr[c + 1]);
        assert_eq!(&qp.p.rowval[a..b], &[c], "P column {c}");
        assert_eq!(qp.p.nzval[a], 14.0);
        assert_eq!(qp.q[c], 3.0);
    }
    // A: slack k's column is -1 in stage k's two border rows (rows 2H + 2k, 2H + 2k + 1 after
    // the 2H equalities) and its own rho_k >= 0 row, nowhere else.
    let borders = 2 * h;
    let slack_rows = borders + (2 + 4 + 4) * h;
    for k in 0..h {
        let c = rho0 + k;
        let (a, b) = (qp.a.colptr[c], qp.a.colptr[c + 1]);
        let rows: Vec<usize> = qp.a.rowval[a..b].to_vec();
        assert_eq!(
            rows,
            vec![borders + 2 * k, borders + 2 * k + 1, slack_rows + k]
        );
        assert!(qp.a.nzval[a..b].iter().all(|&v| v == -1.0));
    }
    // The paper's shared slack: one column, in every border row.
    let shared = ticked(
        MpcConfig {
            horizon: h,
            ..MpcConfig::default()
        },
        &robot,
    )
    .export_qp()
    .unwrap();
    assert_eq!(shared.n, 4 * h + 1);
    let c = 4 * h;
    let (a, b) = (shared.a.colptr[c], shared.a.colptr[c + 1]);
    assert_eq!(b - a, 2 * h + 1);
}

/// A stadium: straights of 8 m along y = -6 and y = +6, joined by semicircles of radius 6 m
/// about (+-4, 0), 1 m wide, run anticlockwise from (0, -6). Its curvature lies in [0, 1/6], so
/// the MPC's yaw-rate bounds (26d) are [0, v_max / 6].
fn stadium() -> Track {
    let (half, r) = (4.0, 6.0);
    let mut pts = Vec::new();
    for i in 0..40 {
        pts.push(nalgebra::Vector2::new(
            -half + 2.0 * half * i as f64 / 40.0,
            -r,
        ));
    }
    for i in 0..120 {
        let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 120.0;
        pts.push(nalgebra::Vector2::new(half + r * a.cos(), r * a.sin()));
    }
    for i in 0..40 {
        pts.push(nalgebra::Vector2::new(
            half - 2.0 * half * i as f64 / 40.0,
            r,
        ));
    }
    for i in 0..120 {
        let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 120.0;
        pts.push(nalgebra::Vector2::new(-half + r * a.cos(), r * a.sin()));
    }
    // Start at (0, -6), the middle of the lower straight.
    pts.rotate_left(20);
    Track::new(
        "stadium",
        &pts,
        diffdrive::track::TrackWidth::Constant(1.0),
        0.0,
    )
    .unwrap()
}

/// Runs the MPC on the LPV plant round the stadium for 25 s; returns (speed, radius of the
/// path's curvature v / omega) at the samples in the middle half of the semicircles (within 45
/// degrees of their apex) where the speed changes by less than `steady` (m/s^2, a difference
/// over +-50 ms), at the outer ticks: the instants the plan's stages predict (between them the
/// inner loop's yaw-rate overshoot is not the plan's to bound).
fn stadium_run(robot: &Robot, cfg: MpcConfig, steady: f64) -> Vec<(f64, f64)> {
    stadium_mpc(robot, cfg, steady, 25.0).0
}

/// [`stadium_run`] over `t_final` seconds, and the MPC at the end of the run.
fn stadium_mpc(
    robot: &Robot,
    cfg: MpcConfig,
    steady: f64,
    t_final: f64,
) -> (Vec<(f64, f64)>, RacingMpc) {
    let track = stadium();
    let pose = track.start_pose();
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    let mut plant = LpvModelPlant::new(robot.clone(), pose, 1.0 / 15.0);
    let mut inner = PiController::new(robot, PiGains::D2, 1e-3, Discretization::Tustin);
    let sim = SimConfig {
        t_final,
        task_ends_at_t_final: true,
        ..SimConfig::default()
    };
    let rec = simulate_on_track(&mut plant, &mut inner, &mut mpc, &sim, &mut (), None);
    let c45 = std::f64::consts::FRAC_1_SQRT_2;
    let samples = (50..rec.t.len().saturating_sub(50))
        .filter_map(|i| {
            let cx = if rec.x[i] > 0.0 { 4.0 } else { -4.0 };
            let (dx, dy) = (rec.x[i] - cx, rec.y[i]);
            let r = dx.hypot(dy);
            let dv = (rec.v[i + 50] - rec.v[i - 50]) / (rec.t[i + 50] - rec.t[i - 50]);
            let rho = rec.v[i] / rec.omega[i];
            let keep = rec.outer_tick[i] && dx.abs() > c45 * r && dx * cx > 0.0;
            (keep && dv.abs() < steady).then_some((rec.v[i], rho))
        })
        .collect();
    (samples, mpc)
}

#[test]
fn the_friction_circle_holds_the_closed_form_speed_in_a_steady_turn() {
    let mut robot = Robot::table1().with_cg_offset(-0.04);
    robot.contact.friction_coefficient = 0.07;
    let fraction = 0.7;
    let base = MpcConfig {
        border_inset: BorderInset::HalfDiagonal,
        kinematics: KinematicsMethod::Exact,
        border_slack: BorderSlack::PerStage,
        ..MpcConfig::default()
    };
    let grip = MpcConfig {
        grip: Some(GripLimit {
            fraction,
            weight: 1e4,
        }),
        ..base
    };
    // At constant speed v on a path of curvature radius r = v / omega the c.g., d ahead of the
    // axle, accelerates by (-d omega^2, v omega): |a| = v^2 / r sqrt(1 + d^2 / r^2), so the
    // circle's limit a = fraction mu g (wheel share) allows v = sqrt(a r / sqrt(1 + d^2 / r^2)).
    let share = diffdrive::control::mpc::wheel_share(&robot);
    let a = fraction * 0.07 * diffdrive::model::GRAVITY * share;
    let d = robot.com_offset();
    let limit = |r: f64| (a * r / (1.0 + d * d / (r * r)).sqrt()).sqrt();
    // Steady: the speed changes at under a tenth of the limit (the rest of the circle is then
    // the lateral part that the closed form counts).
    let samples = stadium_run(&robot, grip, 0.1 * a);
    assert!(samples.len() > 20, "{} steady samples", samples.len());
    // The median steady sample is at the closed form (a sample entering an arc too fast, or
    // leaving it early, lies off it on either side).
    let mut dev: Vec<f64> = samples
        .iter()
        .map(|&(v, r)| (v - limit(r)) / limit(r))
        .collect();
    dev.sort_by(f64::total_cmp);
    let median = dev[dev.len() / 2];
    assert!(
        median.abs() < 0.01,
        "median relative departure {median} of {}",
        dev.len()
    );
    // The QP 11.5 s in, at the apex of the first arc at a near-steady speed: every stage's
    // linearised acceleration, from the plan's (v, omega) and the problem's v~, omega~, lies
    // inside the circle (its excess sigma_k is zero), and the circle binds at some stage.
    let (_, mpc) = stadium_mpc(&robot, grip, 0.1 * a, 11.5);
    let plan = mpc.plan().expect("a plan");
    let g = mpc.last_problem().grip.clone().expect("the circle is on");
    assert!((g.a_max - a).abs() < 1e-12 && (mpc.grip_limit() - a).abs() < 1e-12);
    let x0 = mpc.last_problem().x0;
    let mut largest: f64 = 0.0;
    for (k, x) in plan.x.iter().enumerate() {
        let (v, w) = (x[3], x[4]);
        let (vp, wp) = if k == 0 {
            (x0[3], x0[4])
        } else {
            (plan.x[k - 1][3], plan.x[k - 1][4])
        };
        let (vb, wb) = (g.v_ref[k], g.omega_ref[k]);
        let ax = (v - vp) / g.dt - d * (2.0 * wb * w - wb * wb);
        let ay = vb * w + wb * v - vb * wb + d * (w - wp) / g.dt;
        let norm = ax.hypot(ay);
        assert!(
            plan.grip_excess[k] < 1e-6,
            "stage {k}: excess {}",
            plan.grip_excess[k]
        );
        assert!(
            norm <= g.a_max * (1.0 + 1e-6),
            "stage {k}: |a| {norm} > {}",
            g.a_max
        );
        largest = largest.max(norm);
    }
    assert!(
        largest > g.a_max * (1.0 - 1e-4),
        "the circle does not bind: {largest}"
    );
    // Without the circle the same MPC drives the arcs faster: the circle is what holds it.
    let free = stadium_run(&robot, base, f64::INFINITY);
    let mean = free.iter().map(|&(v, r)| v / limit(r)).sum::<f64>() / free.len() as f64;
    assert!(mean > 1.15, "without the circle v / limit = {mean}");
}

#[test]
fn the_track_limit_rule_stops_or_counts_a_model_plant_race() {
    // A robot commanded straight ahead from the start line of a 3 m circle runs out of the
    // track: Stop ends the run at the first sample with a corner beyond the border, Count
    // lets it go on.
    let robot = Robot::table1();
    let track = Track::circle(3.0, 300, 1.5).unwrap();
    let pose = track.start_pose();
    let fp = Footprint {
        length: robot.chassis_length,
        width: robot.chassis_width,
    };
    let run = |mode| {
        let mut plant = LpvModelPlant::new(robot.clone(), pose, 1.0 / 15.0);
        let mut inner = PiController::new(&robot, PiGains::D2, 1e-3, Discretization::Tustin);
        let mut straight =
            diffdrive::control::ScriptedCommands(|_t: f64| diffdrive::control::Command {
                v_c: 1.0,
                omega_c: 0.0,
            });
        let mut lim = TrackLimits::new(track.clone(), fp, mode);
        let sim = SimConfig {
            t_final: 6.0,
            ..SimConfig::default()
        };
        let rec = simulate_on_track(
            &mut plant,
            &mut inner,
            &mut straight,
            &sim,
            &mut (),
            Some(&mut lim),
        );
        (rec, lim.first)
    };
    let (rec, first) = run(TrackLimitMode::Stop);
    let first = first.expect("the robot leaves the circle");
    assert_eq!(rec.outcome.as_ref().unwrap().name(), "off_track");
    // The run ended at that sample: it is the last one recorded, and its footprint is out.
    assert_eq!(*rec.t.last().unwrap(), first.t);
    let last = rec.t.len() - 1;
    let p = Pose {
        x: rec.x[last],
        y: rec.y[last],
        theta: rec.theta[last],
    };
    assert!(fp.violation(&track, &p, None) > 0.0);
    let prev = Pose {
        x: rec.x[last - 1],
        y: rec.y[last - 1],
        theta: rec.theta[last - 1],
    };
    assert_eq!(fp.violation(&track, &prev, None), 0.0);
    let (counted, first_c) = run(TrackLimitMode::Count);
    assert_eq!(counted.outcome.as_ref().unwrap().name(), "completed");
    assert_eq!(first_c.map(|v| v.t), Some(first.t));
    assert!(counted.t.len() > rec.t.len());
    let _ = pose;
}

/// Runs the binary on a copy of the bundled P2 race scene with `from` replaced by `to`,
/// written into a temporary folder beside copies of its robot and track paths.
fn run_edited(from: &str, to: &str, extra: &[&str]) -> std::process::Output {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(root.join("scenes/racing/p2-d2-orca.ron")).unwrap();
    assert!(src.contains(from), "{from}");
    let robots = root.join("scenes/robots").display().to_string();
    let tracks = root.join("scenes/tracks").display().to_string();
    let text = src
        .replace(from, to)
        .replace("../robots", &robots)
        .replace("../tracks", &tracks);
    let dir = std::env::temp_dir().join(format!("diffdrive-mpc-options-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("edit-{n}.ron"));
    std::fs::write(&path, text).unwrap();
    let mut args = vec!["run".to_string(), path.display().to_string()];
    args.extend(extra.iter().map(|s| s.to_string()));
    std::process::Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(&args)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap()
}

#[test]
fn every_new_mpc_option_is_validated_with_exit_2_naming_the_field() {
    let cases = [
        ("v_max: 2.0", "v_max: 1e300", "v_max"),
        ("restart_below: 0.3", "restart_below: 2.5", "restart_below"),
        ("restart_below: 0.3", "restart_below: -1.0", "restart_below"),
        ("recovery: Brake(2.0)", "recovery: Brake(0.0)", "recovery"),
        ("recovery: Brake(2.0)", "recovery: Brake(1e9)", "recovery"),
        ("kinematics: Exact", "kinematics: Arc", "kinematics"),
        (
            "border_slack: PerStage",
            "border_slack: Each",
            "border_slack",
        ),
        (
            "grip: Grip(fraction: 0.7, weight: 10000.0)",
            "grip: Grip(fraction: 1.5, weight: 10000.0)",
            "grip.fraction",
        ),
        (
            "grip: Grip(fraction: 0.7, weight: 10000.0)",
            "grip: Grip(fraction: 0.7, weight: 0.0)",
            "grip.weight",
        ),
        (
            "grip: Grip(fraction: 0.7, weight: 10000.0)",
            "grip: Grip(fraction: 0.7, weight: 10000.0), formulation: Condensed",
            "formulation",
        ),
        (
            "restart_below: 0.3",
            "restart_below: 0.3, terminal_decel: -1.0",
            "terminal_decel",
        ),
        (
            "grip: Grip(fraction: 0.7, weight: 10000.0)",
            "terminal_decel: 1.0, formulation: Sparse",
            "formulation",
        ),
    ];
    for (from, to, field) in cases {
        let o = run_edited(from, to, &["--plant", "lpv", "--json"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(field), "{to}: {err}");
        assert!(err.contains("edit-"), "names the file: {err}");
    }
}

#[test]
fn a_physics_race_at_h_p_10_finishes_with_the_recommended_options() {
    // The bundled scene (recommended options) at the paper's shortest horizon, on the walled
    // physics plant at mu = 0.8: a lap, no wall, no corner beyond a border.
    let o = run_edited(
        "horizon: 15",
        "horizon: 10",
        &["--plant", "physics", "--json"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "completed", "{v}");
    assert_eq!(v["metrics"]["laps_completed"], 1);
    assert_eq!(v["metrics"]["wall_collisions"], 0);
    assert_eq!(v["metrics"]["track_violations"], 0);
    assert_eq!(v["settings"]["horizon"], 10);
    assert_eq!(v["settings"]["kinematics"], "Exact");
    assert_eq!(v["settings"]["track_limits"], "stop");
}

#[test]
fn the_bundled_race_scenes_use_the_recommended_options_and_the_paper_copies_the_paper_qp() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["p1-d1-orca", "p2-d2-orca"] {
        let at = |f: &str| {
            let scene = diffdrive::scene::load_scene(&root.join("scenes/racing").join(f)).unwrap();
            match scene.task {
                diffdrive::scene::SceneTask::Racing { mpc, .. } => mpc,
                _ => panic!("{f} is not a race"),
            }
        };
        let rec = at(&format!("{name}.ron"));
        assert_eq!(rec, MpcConfig::recommended(), "{name}");
        let paper = at(&format!("{name}-paper.ron"));
        // The paper's QP: every option of ours at its default but the border inset.
        let want = MpcConfig {
            border_inset: BorderInset::HalfDiagonal,
            ..MpcConfig::default()
        };
        assert_eq!(paper, want, "{name}-paper");
        assert_eq!(paper.kinematics, KinematicsMethod::Euler);
        assert_eq!(paper.border_slack, BorderSlack::Shared);
        assert_eq!((paper.r, paper.grip), ((1.5, 1.5), None));
    }
}
