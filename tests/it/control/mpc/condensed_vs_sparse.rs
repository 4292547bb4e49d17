//! The lifted, condensed (eqs. 17-26) and sparse QP forms give the same optimum, on real track
//! states taken from an MPC run on ORCA x5 (the sparse form, solved to 1e-11, is the reference);
//! the QP export is well-formed JSON and Clarabel's own file of it reloads to the same solution.

use clarabel::solver::{DefaultSettingsBuilder, SolverStatus};
use clarabel::solver::{DefaultSolver, IPSolver, SolverJSONReadWrite};
use diffdrive::control::mpc::{
    BorderInset, Formulation, MpcConfig, QpOutcome, QpProblem, QpSolver, RacingMpc, SolverSettings,
};

use crate::support::mpc_rig as common;

/// QPs of an MPC run at a few instants (straights and corners), with the default settings.
fn problems(horizon: usize) -> (Vec<QpProblem>, RacingMpc) {
    problems_with(MpcConfig {
        horizon,
        ..MpcConfig::default()
    })
}

/// The former settings of the racing scenes (speed band 1e-3 m/s, linear slack weight
/// 1e3, half-diagonal inset): with them all three forms reach 1e-11 tolerances. (With the new
/// defaults Clarabel stops the condensed form at 1e-11 with InsufficientProgress on one of these
/// problems.)
fn problems_before_issue_12(horizon: usize) -> (Vec<QpProblem>, RacingMpc) {
    problems_with(MpcConfig {
        horizon,
        speed_band: Some(1e-3),
        q_rho_linear: 1e3,
        border_inset: BorderInset::HalfDiagonal,
        ..MpcConfig::default()
    })
}

fn problems_with(cfg: MpcConfig) -> (Vec<QpProblem>, RacingMpc) {
    common::orca_problems(cfg, 150, |tick| tick % 30 == 10)
}

fn tight() -> clarabel::solver::DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .max_iter(200)
        .build()
        .unwrap()
}

/// Largest differences (omega_c, v_c, positions, relative objective, rho) between two plans.
fn differences(a: &QpOutcome, b: &QpOutcome) -> [f64; 5] {
    let dv = a
        .plan
        .u
        .iter()
        .zip(&b.plan.u)
        .map(|(x, y)| (x.y - y.y).abs())
        .fold(0.0, f64::max);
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
    [dv, du, dx, dj, (a.plan.rho - b.plan.rho).abs()]
}

#[test]
fn all_forms_agree_to_1e_6() {
    let (probs, mpc) = problems_before_issue_12(15);
    assert!(probs.len() >= 4);
    let mut sparse = QpSolver::with_settings(Formulation::Sparse, 15, tight());
    let mut condensed = QpSolver::with_settings(Formulation::Condensed, 15, tight());
    let mut lifted = QpSolver::with_settings(Formulation::Lifted, 15, tight());
    for (i, p) in probs.iter().enumerate() {
        let a = sparse.solve(p);
        assert_eq!(a.status, SolverStatus::Solved, "problem {i} sparse");
        for (name, solver) in [("condensed", &mut condensed), ("lifted", &mut lifted)] {
            let b = solver.solve(p);
            assert_eq!(b.status, SolverStatus::Solved, "problem {i} {name}");
            let [dv, du, dx, dj, drho] = differences(&a, &b);
            eprintln!(
                "problem {i} {name}: |domega| {dv:.2e} |du| {du:.2e}, |dp| {dx:.2e}, rel dJ \
                 {dj:.2e}, rho {:.2e}/{:.2e}, iterations {}/{}",
                a.plan.rho, b.plan.rho, a.iterations, b.iterations
            );
            // omega_c agrees to 1e-6. v_c sits on its epsilon box (26c) and, in the last steps
            // of the horizon, moves no predicted position: it is fixed only by R and the box,
            // where the interior-point solution stops about 1e-6 from the bound; allow 1e-5.
            assert!(dv < 1e-6, "problem {i} {name}: omega_c differs by {dv:e}");
            assert!(du < 1e-5, "problem {i} {name}: v_c differs by {du:e}");
            assert!(dx < 1e-6, "problem {i} {name}: positions differ by {dx:e}");
            assert!(dj < 1e-6, "problem {i} {name}: objectives differ by {dj:e}");
            assert!(drho < 1e-6, "problem {i} {name}: rho differs by {drho:e}");
        }
    }
    // The solver is created once and updated in place afterwards.
    assert_eq!(sparse.solver_builds, 1);
    assert_eq!(condensed.solver_builds, 1);
    assert_eq!(lifted.solver_builds, 1);
    assert!(mpc.predicted_path().len() == 15);
}

/// The MPC's default (fast) Clarabel settings reach the tight optimum of the lifted form to the
/// accuracy of their 1e-8 tolerances.
#[test]
fn default_settings_reach_the_optimum() {
    let (probs, _) = problems(15);
    let mut reference = QpSolver::with_settings(Formulation::Lifted, 15, tight());
    let mut fast = QpSolver::with_settings(
        Formulation::Lifted,
        15,
        SolverSettings::default().clarabel(),
    );
    for (i, p) in probs.iter().enumerate() {
        let a = reference.solve(p);
        let b = fast.solve(p);
        assert_eq!(b.status, SolverStatus::Solved, "problem {i}");
        let [dv, du, dx, dj, _] = differences(&a, &b);
        eprintln!("problem {i}: |domega| {dv:.2e} |du| {du:.2e} |dp| {dx:.2e} dJ {dj:.2e}");
        assert!(dx < 1e-5 && du < 1e-4 && dj < 1e-6, "problem {i}");
    }
}

#[test]
fn clarabel_file_round_trip_gives_the_same_solution() {
    let (probs, _) = problems(10);
    let dir = std::env::temp_dir().join(format!("diffdrive-clarabel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for form in [
        Formulation::Lifted,
        Formulation::Condensed,
        Formulation::Sparse,
    ] {
        let mut s = QpSolver::new(form, 10);
        let out = s.solve(&probs[1]);
        assert_eq!(out.status, SolverStatus::Solved);
        let path = dir.join(format!("{}.clarabel.json", form.name()));
        s.save_clarabel(&path).unwrap();
        let mut f = std::fs::File::open(&path).unwrap();
        let mut again = DefaultSolver::<f64>::load_from_file(&mut f, None).unwrap();
        again.solve();
        assert_eq!(again.solution.status, SolverStatus::Solved);
        let x = s.export().unwrap().x;
        let err = x
            .iter()
            .zip(&again.solution.x)
            .map(|(a, b)| (a - b).abs() / (1.0 + a.abs()))
            .fold(0.0, f64::max);
        eprintln!("{form:?}: reloaded solution differs by {err:.2e}");
        // Same data and settings: the same iterations up to the rounding of the file's numbers
        // (serde_json writes f64 exactly) and of the equilibration.
        assert!(err < 1e-7, "{form:?}: {err:e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn qp_export_is_documented_json() {
    let (probs, mpc) = problems(10);
    let ex = mpc.export_qp().expect("a QP was solved");
    assert_eq!(ex.form, "lifted");
    // Lifted: u (2H), p (2H), rho; 2H position equalities, then 10H + 1 inequalities.
    assert_eq!(ex.n, 4 * 10 + 1);
    assert_eq!(ex.m, 2 * 10 + 10 * 10 + 1);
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
    assert_eq!(v["cones"][0]["type"], "zero");
    assert_eq!(v["cones"][1]["type"], "nonnegative");
    std::fs::remove_dir_all(&dir).ok();
    // The sparse export has the dynamics as a zero cone first.
    let mut c = QpSolver::new(Formulation::Sparse, 10);
    c.solve(&probs[0]);
    let se = c.export().unwrap();
    assert_eq!((se.n, se.m, se.cones.len()), (131, 211, 2));
    assert_eq!(se.cones[0].kind, "zero");
}

/// The objective a solve reports is (26a) of its plan: for the lifted form it equals the QP's
/// own 1/2 z'Pz + q'z at the returned z (computed here from the exported data) plus the constant
/// sum_c r_c u0_c^2 the QP drops (the first input's rate term (u_1 - u0)' R (u_1 - u0) expands to
/// u_1' R u_1 - 2 u0' R u_1 + u0' R u0). The plan's end position comes from simulating its
/// inputs, the QP's from the position variables; they agree to the equality rows' tolerance.
/// Unequal input weights, so that a mix-up of the two inputs' terms shows.
#[test]
fn reported_objective_is_the_qp_objective_plus_its_constant() {
    let (probs, _) = problems_with(MpcConfig {
        horizon: 10,
        r: (1.5, 0.4),
        ..MpcConfig::default()
    });
    for (i, prob) in probs.iter().enumerate() {
        let mut solver = QpSolver::new(Formulation::Lifted, 10);
        let out = solver.solve(prob);
        assert_eq!(out.status, SolverStatus::Solved, "problem {i}");
        let qp = solver.export().expect("solved");
        let x = &qp.x;
        let mut j = qp.q.iter().zip(x).map(|(q, x)| q * x).sum::<f64>();
        for c in 0..qp.p.n {
            for k in qp.p.colptr[c]..qp.p.colptr[c + 1] {
                let (r, v) = (qp.p.rowval[k], qp.p.nzval[k]);
                let w = if r == c { 0.5 } else { 1.0 };
                j += w * v * x[r] * x[c];
            }
        }
        let r = prob.weights.r;
        j += r.x * prob.u0.x * prob.u0.x + r.y * prob.u0.y * prob.u0.y;
        let err = (out.objective - j).abs() / (1.0 + j.abs());
        assert!(
            err < 1e-6,
            "problem {i}: reported {} against {j}",
            out.objective
        );
    }
}

/// Each form's size from its variables (sparse: x, u, rho; condensed: dU, rho; lifted: u, p,
/// rho) and rows (sparse: 11 H dynamics equalities; lifted: 2 H position equalities; every form:
/// 2 border, 4 trust-region and 4 input rows a step and rho >= 0, 10 H + 1 inequalities).
#[test]
fn each_form_has_the_size_of_its_variables_and_rows() {
    let h = 7;
    for (form, n, m) in [
        (Formulation::Sparse, 13 * h + 1, 11 * h + 10 * h + 1),
        (Formulation::Condensed, 2 * h + 1, 10 * h + 1),
        (Formulation::Lifted, 4 * h + 1, 2 * h + 10 * h + 1),
    ] {
        let s = QpSolver::new(form, h);
        assert_eq!(s.formulation(), form);
        assert_eq!((s.num_variables(), s.num_constraints()), (n, m), "{form:?}");
        assert_eq!(form.size(h).0, n, "{form:?}");
    }
}
