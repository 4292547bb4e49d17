//! Each QP form's data (P, q, A, b and the cones) is problem (26) itself, checked at points away
//! from the optimum, where every term and every row counts (at the optimum most rows are
//! inactive and the slack is zero, so a wrong coefficient there can leave the solution alone).
//!
//! The expectations are written here from the documents, not from the assembly code:
//! - the variables (sparse: x_1..x_H, u_1..u_H, rho; lifted: u_1..u_H, p_1..p_H, rho; condensed:
//!   du_1..du_H, rho with u_k = u0 + du_1 + ... + du_k, eq. 18);
//! - the step model x_k = A_k x_{k-1} + B_k u_k + E_k (eq. 16), iterated here by hand;
//! - the objective (26a, unhalved) sum_k (u_k - u_{k-1})' R (u_k - u_{k-1}) + q_rho rho^2 +
//!   q_lin rho - f' p_H with u_0 the previous command, against Clarabel's 1/2 z'Pz + q'z (P
//!   stored as its upper triangle), which drops a constant: u0' R u0 in the forms with absolute
//!   inputs (the first rate term expands to u_1'Ru_1 - 2 u0'Ru_1 + u0'Ru0), and -f' p_H(dU = 0)
//!   in the condensed form (the free response's share of the progress term);
//! - the row order of `RowLayout`'s documentation: first the equality rows (sparse: the 11 rows
//!   x_k - A_k x_{k-1} - B_k u_k = E_k of each step, with A_1 x_0 moved to the right-hand
//!   side; lifted: the 2 rows p_k = predicted position of each step), then per step 2 border
//!   rows (n' p - rho <= left bound, right bound - n' p - rho <= 0), 4 trust-region rows
//!   (x - p~_x <= L, p~_x - x <= L, the same for y), 4 input rows (v <= v_max, v_min - v <= 0,
//!   omega <= omega_max, omega_min - omega <= 0), and last rho >= 0 (as -rho <= 0);
//!
//! so that the residual A z - b of every row is known in closed form at any point z.

use diffdrive::control::mpc::{
    Formulation, MpcConfig, Plan, QpExport, QpProblem, QpSolver, QpWeights, State,
};
use nalgebra::Vector2;

use crate::support::mpc_rig as common;

const H: usize = 10;
const NX: usize = 11;

/// Two QPs of an MPC run on ORCA x5 (ticks 10 and 40), with every weight and limit then set to
/// distinct values (unequal input weights, a speed band, asymmetric turn limits), so a
/// swap of two of them shows.
fn problems() -> Vec<QpProblem> {
    let cfg = MpcConfig {
        horizon: H,
        ..MpcConfig::default()
    };
    let (mut out, _) = common::orca_problems(cfg, 45, |tick| tick == 10 || tick == 40);
    for p in &mut out {
        p.weights = QpWeights {
            r: Vector2::new(1.5, 0.4),
            q_rho: 7.0,
            q_rho_linear: 3.0,
            trust_region: 0.6,
            v_min: 0.2,
            v_max: 2.5,
            omega_min: -3.0,
            omega_max: 2.0,
        };
    }
    out
}

/// A point away from the optimum: inputs u_1..u_H, the states they give by eq. (16), the slack.
struct Point {
    u: Vec<Vector2<f64>>,
    x: Vec<State>,
    rho: f64,
}

/// The position (x, y) of a state: its first two entries (eq. 16's state order).
fn position(x: &State) -> Vector2<f64> {
    Vector2::new(x[0], x[1])
}

/// Eq. (16) iterated by hand from x0.
fn states(prob: &QpProblem, u: &[Vector2<f64>]) -> Vec<State> {
    let mut x = prob.x0;
    let mut out = Vec::new();
    for (m, uk) in prob.steps.iter().zip(u) {
        x = m.a * x + m.b * uk + m.e;
        out.push(x);
    }
    out
}

/// Inputs that move away from u0 by a different amount in each step and channel, some outside
/// the limits, and a positive slack.
fn point(prob: &QpProblem, seed: f64) -> Point {
    let u: Vec<Vector2<f64>> = (0..H)
        .map(|k| {
            let t = k as f64 + seed;
            prob.u0
                + Vector2::new(
                    0.9 * (1.3 * t).sin() + 0.05 * t,
                    2.5 * (0.7 * t + 0.4).cos(),
                )
        })
        .collect();
    let x = states(prob, &u);
    Point {
        u,
        x,
        rho: 0.37 + 0.1 * seed,
    }
}

/// Eq. (26a), unhalved, at the inputs, end position and slack given.
fn objective_26a(prob: &QpProblem, u: &[Vector2<f64>], p_h: Vector2<f64>, rho: f64) -> f64 {
    let w = &prob.weights;
    let mut j = 0.0;
    let mut prev = prob.u0;
    for uk in u {
        let d = uk - prev;
        j += w.r.x * d.x * d.x + w.r.y * d.y * d.y;
        prev = *uk;
    }
    j + w.q_rho * rho * rho + w.q_rho_linear * rho - prob.progress_dir.dot(&p_h)
}

/// 1/2 z'Pz + q'z from the exported data (P is the upper triangle).
fn qp_objective(qp: &QpExport, z: &[f64]) -> f64 {
    let mut j: f64 = qp.q.iter().zip(z).map(|(q, x)| q * x).sum();
    for (c, zc) in z.iter().enumerate() {
        for k in qp.p.colptr[c]..qp.p.colptr[c + 1] {
            let r = qp.p.rowval[k];
            assert!(r <= c, "P holds an entry below the diagonal ({r}, {c})");
            let w = if r == c { 0.5 } else { 1.0 };
            j += w * qp.p.nzval[k] * z[r] * zc;
        }
    }
    j
}

/// A z - b from the exported data.
fn residual(qp: &QpExport, z: &[f64]) -> Vec<f64> {
    let mut r: Vec<f64> = qp.b.iter().map(|b| -b).collect();
    for (c, zc) in z.iter().enumerate() {
        for k in qp.a.colptr[c]..qp.a.colptr[c + 1] {
            r[qp.a.rowval[k]] += qp.a.nzval[k] * zc;
        }
    }
    r
}

/// The inequality rows' residuals in the documented order, at inputs `u`, positions `p`, slack
/// `rho`.
fn inequality_residuals(
    prob: &QpProblem,
    u: &[Vector2<f64>],
    p: &[Vector2<f64>],
    rho: f64,
) -> Vec<f64> {
    let w = &prob.weights;
    let mut out = Vec::new();
    for (k, pk) in p.iter().enumerate() {
        let np = prob.normals[k].dot(pk);
        out.push(np - rho - prob.left_bound[k]);
        out.push(-np - rho + prob.right_bound[k]);
    }
    for (pk, reference) in p.iter().zip(&prob.p_ref) {
        let d = pk - reference;
        for dc in [d.x, d.y] {
            out.push(dc - w.trust_region);
            out.push(-dc - w.trust_region);
        }
    }
    for uk in u {
        out.push(uk.x - w.v_max);
        out.push(-uk.x + w.v_min);
        out.push(uk.y - w.omega_max);
        out.push(-uk.y + w.omega_min);
    }
    out.push(-rho);
    out
}

/// The largest |a - b| / (1 + |b|) over two equally long lists.
fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "row counts");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .fold(0.0, f64::max)
}

/// The exported cones: `eq` equality rows (the zero cone), then the 10 H + 1 inequality rows (a
/// cone of dimension 0 holds no rows and is left out of the comparison).
fn check_cones(qp: &QpExport, eq: usize) {
    let dims: Vec<(&str, usize)> = qp
        .cones
        .iter()
        .filter(|c| c.dim > 0)
        .map(|c| (c.kind, c.dim))
        .collect();
    if eq > 0 {
        assert_eq!(dims, [("zero", eq), ("nonnegative", 10 * H + 1)]);
    } else {
        assert_eq!(dims, [("nonnegative", 10 * H + 1)]);
    }
    assert_eq!(qp.m, eq + 10 * H + 1);
}

/// Builds `prob` on `solver` (after building `before` on it, so that the second build refills a
/// fixed pattern) and exports the data.
fn built(solver: &mut QpSolver, before: &QpProblem, prob: &QpProblem) -> QpExport {
    solver.build(before);
    solver.build(prob);
    solver.export().expect("built")
}

/// The constant u0' R u0 that the forms with absolute inputs drop from (26a).
fn rate_constant(prob: &QpProblem) -> f64 {
    let r = prob.weights.r;
    r.x * prob.u0.x * prob.u0.x + r.y * prob.u0.y * prob.u0.y
}

/// At `z`: every row's residual A z - b is `expected`, and 1/2 z'Pz + q'z plus the constant the
/// form drops is (26a)'s value `j`.
fn assert_is_26(qp: &QpExport, z: &[f64], expected: &[f64], j: f64, dropped: f64, what: &str) {
    assert_eq!(z.len(), qp.n, "{what}: variables");
    let err = worst(&residual(qp, z), expected);
    eprintln!("{what}: rows off by {err:.1e}");
    assert!(err < TOL, "{what}: rows off by {err:e}");
    let got = qp_objective(qp, z) + dropped;
    assert!(
        (got - j).abs() < TOL * (1.0 + j.abs()),
        "{what}: objective {got} against (26a) {j}"
    );
}

/// Tolerance: every quantity is a sum of at most a few hundred products of numbers of order 1-10
/// (positions of order 10 m on ORCA x5), evaluated in two orders; 1e-11 relative is ~10^5 ulp.
const TOL: f64 = 1e-11;

#[test]
fn sparse_form_is_problem_26_at_any_point() {
    let probs = problems();
    assert_eq!(probs.len(), 2);
    let mut solver = QpSolver::new(Formulation::Sparse, H);
    for (i, prob) in probs.iter().enumerate() {
        let qp = built(&mut solver, &probs[1 - i], prob);
        check_cones(&qp, NX * H);
        for seed in [0.0, 1.7] {
            let pt = point(prob, seed);
            // The states are variables: move them off the dynamics by a known amount.
            let delta = |k: usize, j: usize| 1e-2 * ((3 * k + j) as f64 * 0.9).sin();
            let x: Vec<State> =
                pt.x.iter()
                    .enumerate()
                    .map(|(k, xk)| State::from_fn(|j, _| xk[j] + delta(k, j)))
                    .collect();
            let mut z: Vec<f64> = x.iter().flat_map(|xk| xk.iter().copied()).collect();
            z.extend(pt.u.iter().flat_map(|u| [u.x, u.y]));
            z.push(pt.rho);
            // Equality rows: x_k - A_k x_{k-1} - B_k u_k - E_k (x_0 the current state).
            let mut expected = Vec::new();
            for k in 0..H {
                let prev = if k == 0 { prob.x0 } else { x[k - 1] };
                let m = &prob.steps[k];
                let r = x[k] - (m.a * prev + m.b * pt.u[k] + m.e);
                expected.extend(r.iter().copied());
            }
            let p: Vec<Vector2<f64>> = x.iter().map(position).collect();
            expected.extend(inequality_residuals(prob, &pt.u, &p, pt.rho));
            let j = objective_26a(prob, &pt.u, p[H - 1], pt.rho);
            let what = format!("problem {i} seed {seed}");
            assert_is_26(&qp, &z, &expected, j, rate_constant(prob), &what);
            // The objective a solve reports, `QpProblem::objective`, is (26a) too.
            let plan = Plan {
                x,
                u: pt.u.clone(),
                rho: pt.rho,
                ..Plan::default()
            };
            let reported = prob.objective(&plan);
            assert!(
                (reported - j).abs() < TOL * (1.0 + j.abs()),
                "problem {i} seed {seed}: QpProblem::objective {reported} against (26a) {j}"
            );
        }
    }
}

#[test]
fn lifted_form_is_problem_26_at_any_point() {
    let probs = problems();
    let mut solver = QpSolver::new(Formulation::Lifted, H);
    for (i, prob) in probs.iter().enumerate() {
        let qp = built(&mut solver, &probs[1 - i], prob);
        check_cones(&qp, 2 * H);
        for seed in [0.0, 1.7] {
            let pt = point(prob, seed);
            // The positions are variables: move them off the prediction by a known amount.
            let delta = |k: usize, c: usize| Vector2::new(0.02, -0.03)[c] * (k as f64 + 1.0);
            let p: Vec<Vector2<f64>> = (0..H)
                .map(|k| position(&pt.x[k]) + Vector2::new(delta(k, 0), delta(k, 1)))
                .collect();
            let mut z: Vec<f64> = pt.u.iter().flat_map(|u| [u.x, u.y]).collect();
            z.extend(p.iter().flat_map(|pk| [pk.x, pk.y]));
            z.push(pt.rho);
            // Equality rows: p_k minus the position eq. (16) predicts from the inputs.
            let mut expected: Vec<f64> = (0..H).flat_map(|k| [delta(k, 0), delta(k, 1)]).collect();
            expected.extend(inequality_residuals(prob, &pt.u, &p, pt.rho));
            // (The equality rows' coefficients come from the sensitivities, products of up to H
            // step matrices, the expectation from the step recursion: a few more roundings.)
            let j = objective_26a(prob, &pt.u, p[H - 1], pt.rho);
            let what = format!("problem {i} seed {seed}");
            assert_is_26(&qp, &z, &expected, j, rate_constant(prob), &what);
        }
    }
}

#[test]
fn condensed_form_is_problem_26_at_any_point() {
    let probs = problems();
    let mut solver = QpSolver::new(Formulation::Condensed, H);
    for (i, prob) in probs.iter().enumerate() {
        let qp = built(&mut solver, &probs[1 - i], prob);
        check_cones(&qp, 0);
        // The free response (dU = 0: every input u0), whose progress the QP drops.
        let free = states(prob, &[prob.u0; H]);
        let free_progress = prob.progress_dir.dot(&position(&free[H - 1]));
        for seed in [0.0, 1.7] {
            let pt = point(prob, seed);
            let mut z = Vec::new();
            let mut prev = prob.u0;
            for u in &pt.u {
                z.extend([u.x - prev.x, u.y - prev.y]);
                prev = *u;
            }
            z.push(pt.rho);
            // No equality rows; the positions are those eq. (16) predicts.
            let p: Vec<Vector2<f64>> = pt.x.iter().map(position).collect();
            let expected = inequality_residuals(prob, &pt.u, &p, pt.rho);
            let j = objective_26a(prob, &pt.u, p[H - 1], pt.rho);
            let what = format!("problem {i} seed {seed}");
            assert_is_26(&qp, &z, &expected, j, -free_progress, &what);
        }
    }
}

/// The same data however often it is rebuilt: the pattern is fixed by the first build and later
/// builds only refill the values, so a solver that built another problem first exports the
/// same P, q, A, b as a fresh one.
#[test]
fn rebuilding_refills_the_same_data() {
    let probs = problems();
    for form in [
        Formulation::Sparse,
        Formulation::Lifted,
        Formulation::Condensed,
    ] {
        let mut fresh = QpSolver::new(form, H);
        fresh.build(&probs[0]);
        let a = fresh.export().unwrap();
        let mut reused = QpSolver::new(form, H);
        reused.build(&probs[1]);
        reused.build(&probs[0]);
        let b = reused.export().unwrap();
        assert_eq!(a.p, b.p, "{form:?}: P");
        assert_eq!(a.a, b.a, "{form:?}: A");
        assert_eq!((&a.q, &a.b), (&b.q, &b.b), "{form:?}: q, b");
    }
}
