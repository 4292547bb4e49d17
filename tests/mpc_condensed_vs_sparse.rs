//! The condensed (eqs. 17-26) and sparse QP forms give the same optimum, on real track states
//! taken from an MPC run on ORCA x5; the QP export is well-formed JSON.

use clarabel::solver::{DefaultSettingsBuilder, SolverStatus};
use diffdrive::control::mpc::{Formulation, MpcConfig, QpProblem, QpSolver, RacingMpc};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{LpvModelPlant, Plant};
use diffdrive::robot::Robot;
use diffdrive::scene::load_track;
use std::path::Path;

/// QPs of an MPC run at a few instants (straights and corners).
fn problems(horizon: usize) -> (Vec<QpProblem>, RacingMpc) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robot = Robot::table1().with_cg_offset(-0.04);
    let track = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
    let (p0, f0, _) = track.at(track.s_start());
    let pose = Pose {
        x: p0.x,
        y: p0.y,
        theta: f0.y.atan2(f0.x),
    };
    let cfg = MpcConfig {
        horizon,
        ..MpcConfig::default()
    };
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    let mut plant = LpvModelPlant::new(robot.clone(), pose, 1.0 / 15.0);
    let mut inner = PiController::new(&robot, PiGains::D2, 1e-3, Discretization::Tustin);
    let mut out = Vec::new();
    for tick in 0..150 {
        let m = plant.measurement();
        let c = mpc.step(&m);
        if tick % 30 == 10 {
            out.push(mpc.last_problem().clone());
        }
        for _ in 0..67 {
            let m = plant.measurement();
            let (er, el) = inner.voltages(m.v, m.omega, c.v_c, c.omega_c);
            plant.step(er, el, 1e-3);
        }
    }
    (out, mpc)
}

#[test]
fn condensed_and_sparse_agree_to_1e_6() {
    let (probs, mpc) = problems(15);
    assert!(probs.len() >= 4);
    let tight = || {
        DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .tol_feas(1e-11)
            .max_iter(200)
            .build()
            .unwrap()
    };
    let mut sparse = QpSolver::with_settings(Formulation::Sparse, 15, tight());
    let mut condensed = QpSolver::with_settings(Formulation::Condensed, 15, tight());
    for (i, p) in probs.iter().enumerate() {
        let a = sparse.solve(p);
        let b = condensed.solve(p);
        assert_eq!(a.status, SolverStatus::Solved, "problem {i} sparse");
        assert_eq!(b.status, SolverStatus::Solved, "problem {i} condensed");
        let dv = a
            .plan
            .u
            .iter()
            .zip(&b.plan.u)
            .map(|(x, y)| (x.y - y.y).abs())
            .fold(0.0, f64::max);
        eprintln!("problem {i}: omega_c differ by {dv:.2e}");
        let du = a
            .plan
            .u
            .iter()
            .zip(&b.plan.u)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max);
        let dx = a
            .plan
            .x
            .iter()
            .zip(&b.plan.x)
            .map(|(x, y)| (x.fixed_rows::<2>(0) - y.fixed_rows::<2>(0)).amax())
            .fold(0.0, f64::max);
        let dj = (a.objective - b.objective).abs() / (1.0 + a.objective.abs());
        eprintln!(
            "problem {i}: |du| {du:.2e}, |dp| {dx:.2e}, rel dJ {dj:.2e}, rho {:.2e}/{:.2e}, \
             iterations {}/{}",
            a.plan.rho, b.plan.rho, a.iterations, b.iterations
        );
        // omega_c agrees to 1e-6. v_c sits on its epsilon box (26c) and, in the last steps of
        // the horizon, moves no predicted position: it is fixed only by R and the box, where the
        // interior-point solution stops about 1e-6 from the bound; allow 1e-5 there.
        assert!(dv < 1e-6, "problem {i}: omega_c differs by {dv:e}");
        assert!(du < 1e-5, "problem {i}: v_c differs by {du:e}");
        assert!(dx < 1e-6, "problem {i}: positions differ by {dx:e}");
        assert!(dj < 1e-6, "problem {i}: objectives differ by {dj:e}");
        assert!((a.plan.rho - b.plan.rho).abs() < 1e-6);
    }
    // The solver is created once and updated in place afterwards.
    assert_eq!(sparse.solver_builds, 1);
    assert_eq!(condensed.solver_builds, 1);
    assert!(mpc.predicted_path().len() == 15);
}

#[test]
fn qp_export_is_documented_json() {
    let (probs, mpc) = problems(10);
    let ex = mpc.export_qp().expect("a QP was solved");
    assert_eq!(ex.form, "condensed");
    assert_eq!(ex.n, 2 * 10 + 1);
    assert_eq!(ex.m, 10 * 10 + 1);
    assert_eq!(ex.p.colptr.len(), ex.n + 1);
    assert_eq!(ex.a.colptr.len(), ex.n + 1);
    assert_eq!(ex.cones.iter().map(|c| c.dim).sum::<usize>(), ex.m);
    let dir = std::env::temp_dir().join(format!("diffdrive-qp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("qp.json");
    ex.write_json(&path).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["format"], "diffdrive-mpc-qp/1");
    assert_eq!(v["x"].as_array().unwrap().len(), ex.n);
    assert_eq!(v["A"]["nzval"].as_array().unwrap().len(), ex.a.nzval.len());
    assert_eq!(v["cones"][0]["type"], "nonnegative");
    std::fs::remove_dir_all(&dir).ok();
    // The sparse export has the dynamics as a zero cone first.
    let mut c = QpSolver::new(Formulation::Sparse, 10);
    c.solve(&probs[0]);
    let se = c.export().unwrap();
    assert_eq!((se.n, se.m, se.cones.len()), (131, 211, 2));
    assert_eq!(se.cones[0].kind, "zero");
}
