//! The racing MPC's QP optimum re-checked by its KKT conditions at the default settings, from the
//! exported problem (minimise 1/2 x'Px + q'x subject to A x + s = b, s in the cones: zero cone =
//! equalities, nonnegative cone = A x <= b) and the returned x alone, not Clarabel's own residuals.
//!
//! Multipliers are recovered here: the active set is the equality rows plus the inequality rows
//! with slack b - A x below 1e-5 (1 + |b_i|); z solves min |A_act' z + P x + q| by least squares.
//! Then: stationarity |P x + q + A_act' z|_inf, primal feasibility max(A x - b)_+ (and |A x - b|
//! on equalities), dual feasibility z_ineq >= 0, and complementarity, which holds by construction
//! z_i (b - A x)_i over the active set (z = 0 elsewhere by construction).
//! An interior-point solve stopped at loose gap/feasibility tolerances (1e-1 instead of 1e-8)
//! leaves the iterate in the interior, with slacks far above 1e-5 at the true active set, so the
//! stationarity residual stays of the order of the gradient.

use diffdrive::control::OuterLoop;
use diffdrive::plant::PlantKind;
use diffdrive::scene::load_scene;
use diffdrive::study::run::{build, Outer};
use nalgebra::{DMatrix, DVector};

#[test]
fn qp_optimum_satisfies_kkt_at_default_settings() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = load_scene(&root.join("scenes/racing/p1-d1-orca-paper.ron")).unwrap();
    let mut s = build(&scene, 0, PlantKind::Lpv);
    let Outer::Racing(mpc) = &mut s.outer else {
        panic!("not a racing scene")
    };
    // Active-set threshold on the slack (see the module doc).
    let active_tol = 1e-5;
    let m = s.plant.measurement();
    let _ = mpc.command(&m);
    let qp = mpc.export_qp().expect("a QP was solved");
    assert_eq!(qp.status, "Solved");
    let (n, rows) = (qp.n, qp.m);
    let x = &qp.x;
    // g = P x + q, P given as its upper triangle.
    let mut g = qp.q.clone();
    for j in 0..qp.p.n {
        for k in qp.p.colptr[j]..qp.p.colptr[j + 1] {
            let (i, v) = (qp.p.rowval[k], qp.p.nzval[k]);
            g[i] += v * x[j];
            if i != j {
                g[j] += v * x[i];
            }
        }
    }
    // Dense A, A x.
    let mut a = DMatrix::<f64>::zeros(rows, n);
    for j in 0..qp.a.n {
        for k in qp.a.colptr[j]..qp.a.colptr[j + 1] {
            a[(qp.a.rowval[k], j)] = qp.a.nzval[k];
        }
    }
    let ax = &a * DVector::from_column_slice(x);
    let mut is_eq = vec![false; rows];
    let mut r0 = 0;
    for c in &qp.cones {
        assert!(
            c.kind == "zero" || c.kind == "nonnegative",
            "cone {}",
            c.kind
        );
        for e in is_eq.iter_mut().skip(r0).take(c.dim) {
            *e = c.kind == "zero";
        }
        r0 += c.dim;
    }
    assert_eq!(r0, rows);
    let mut primal: f64 = 0.0;
    let mut active = Vec::new();
    for i in 0..rows {
        let slack = qp.b[i] - ax[i];
        primal = primal.max(if is_eq[i] {
            slack.abs()
        } else {
            (-slack).max(0.0)
        });
        if is_eq[i] || slack < active_tol * (1.0 + qp.b[i].abs()) {
            active.push(i);
        }
    }
    let at = DMatrix::from_fn(n, active.len(), |r, c| a[(active[c], r)]);
    let rhs = -DVector::from_column_slice(&g);
    let z = at.clone().svd(true, true).solve(&rhs, 1e-12).unwrap();
    let resid = &at * &z - &rhs;
    let gscale = g.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let stat = resid.amax() / gscale;
    let dual_min = active
        .iter()
        .zip(z.iter())
        .filter(|(i, _)| !is_eq[**i])
        .fold(0.0f64, |m, (_, zi)| m.min(*zi));
    let zscale = z.amax().max(1.0);
    let compl = active
        .iter()
        .zip(z.iter())
        .fold(0.0f64, |m, (&i, zi)| m.max((zi * (qp.b[i] - ax[i])).abs()));
    eprintln!(
        "n {n}, rows {rows}, active {}, stationarity {stat:e}, primal {primal:e}, min z {dual_min:e}, compl {compl:e}",
        active.len()
    );
    // The solver's gap/feasibility tolerances are 1e-8; the bounds allow for the least-squares
    // recovery of z and the 1e-5 active-set threshold (stationarity measured 5e-9 relative).
    assert!(stat < 1e-5, "stationarity residual {stat:e}");
    assert!(primal < 1e-6, "primal infeasibility {primal:e}");
    assert!(
        dual_min > -1e-5 * zscale,
        "negative multiplier {dual_min:e}"
    );
    assert!(compl < 1e-6 * zscale, "complementarity {compl:e}");
}
