//! The fast model code of the lifted MPC (the first two against the code they replace, to
//! 1e-10):
//! - the structured ZOH (`zoh_structured`, 8x8 and 8x3 products) against the exponential of the
//!   full 11x11 augmented matrix by `linear::expm` (`zoh_by_expm`, Higham's Padé method);
//! - the x/y-row sensitivity recursion (`PositionSensitivity`) against the condensed matrices
//!   of eq. (17) (`Condensed`, the previous implementation): with u_k = u0 + du_1 + .. + du_k,
//!   G_kj = Z_kj - Z_k,j+1 and g_k = C_xy (T_k x0 + W_k);
//! - against closed forms, the structured ZOH of a diagonal loop (the scalar exponential) and
//!   the Euler and Tustin models (their one-step definitions);
//! - the in-place rebuilds across horizons against fresh builds.

use diffdrive::control::mpc::{
    discretize_inner, zoh_by_expm, zoh_structured, Condensed, InnerMethod, LpvInner,
    PositionSensitivity, State, StepModel,
};
use diffdrive::control::PiGains;
use diffdrive::robot::Robot;

fn inner(d: f64, gains: PiGains) -> LpvInner {
    LpvInner {
        robot: Robot::table1().with_cg_offset(d),
        gains,
        method: InnerMethod::Zoh,
    }
}

#[test]
fn structured_zoh_matches_the_full_exponential() {
    let mut worst: f64 = 0.0;
    for (d, gains) in [
        (0.04, PiGains::D1),
        (-0.04, PiGains::D2),
        (0.0, PiGains::D1),
    ] {
        let lpv = inner(d, gains);
        for (v, w) in [(0.0, 0.0), (2.0, 0.0), (1.7, 1.3), (0.5, -2.4), (2.1, 3.0)] {
            let cl = lpv.continuous(v, w);
            for dt in [1.0 / 15.0, 1e-3, 0.25] {
                let a = zoh_structured(&cl, dt);
                let b = zoh_by_expm(&cl, dt);
                let scale = 1.0 + b.a.amax().max(b.b.amax()).max(b.e.amax());
                let err = (a.a - b.a)
                    .amax()
                    .max((a.b - b.b).amax())
                    .max((a.e - b.e).amax())
                    / scale;
                worst = worst.max(err);
                assert!(err < 1e-10, "d {d}, (v, w) ({v}, {w}), dt {dt}: {err:e}");
            }
        }
    }
    eprintln!("worst relative difference {worst:e}");
}

#[test]
fn structured_zoh_of_non_finite_data_is_nan_not_a_hang() {
    let mut cl = inner(0.04, PiGains::D1).continuous(1.0, 0.0);
    cl.a[(0, 0)] = f64::NAN;
    assert!(zoh_structured(&cl, 1.0 / 15.0).a[(0, 0)].is_nan());
    cl.a[(0, 0)] = 1e300;
    let d = zoh_structured(&cl, 1.0 / 15.0);
    assert!(!d.a.iter().all(|v| v.is_finite()));
}

#[test]
fn sensitivity_recursion_matches_the_condensed_matrices() {
    let dt = 1.0 / 15.0;
    let lpv = inner(-0.04, PiGains::D2);
    for h in [1usize, 2, 10, 25] {
        let steps: Vec<StepModel> = (0..h)
            .map(|k| {
                let s = k as f64;
                StepModel::linearize(&lpv, 0.3 + 0.2 * s, 1.5 + 0.03 * s, 1.2 - 0.1 * s, dt)
            })
            .collect();
        let mut x0 = State::zeros();
        for i in 0..11 {
            x0[i] = 0.1 * (i as f64 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        let c = Condensed::build(&steps);
        let s = PositionSensitivity::build(&steps, &x0);
        let g = &c.t * x0 + &c.w;
        for k in 0..h {
            for r in 0..2 {
                let want = g[11 * k + r];
                let err = (s.constant(k)[r] - want).abs() / (1.0 + want.abs());
                assert!(err < 1e-10, "H {h}, g_{k}[{r}]: {err:e}");
                for j in 0..=k {
                    for col in 0..2 {
                        let zj = c.z[(11 * k + r, 2 * j + col)];
                        let zn = if j < k {
                            c.z[(11 * k + r, 2 * (j + 1) + col)]
                        } else {
                            0.0
                        };
                        let want = zj - zn;
                        let err = (s.block(k, j)[(r, col)] - want).abs() / (1.0 + want.abs());
                        assert!(err < 1e-10, "H {h}, G_{k}{j}[{r},{col}]: {err:e}");
                    }
                }
            }
        }
    }
}

/// Rebuilding a sensitivity made for another horizon gives the one built for the new steps
/// (the in-place rebuild must resize, not index past its blocks or keep stale ones).
#[test]
fn sensitivity_rebuild_resizes_to_the_new_horizon() {
    let dt = 1.0 / 15.0;
    let lpv = inner(0.04, PiGains::D1);
    let steps: Vec<StepModel> = (0..5)
        .map(|k| StepModel::linearize(&lpv, 0.1 * k as f64, 1.0, 0.5, dt))
        .collect();
    let x0 = State::from_element(0.2);
    let fresh = PositionSensitivity::build(&steps, &x0);
    for start in [3usize, 8] {
        let mut s = PositionSensitivity::zeros(start);
        s.rebuild(&steps, &x0);
        assert_eq!(s.horizon(), 5);
        for k in 0..5 {
            assert_eq!(s.constant(k), fresh.constant(k));
            for j in 0..=k {
                assert_eq!(s.block(k, j), fresh.block(k, j), "from H {start}: G_{k}{j}");
            }
        }
    }
}

/// The Tustin discretisation of the inner loop agrees with the exact ZOH to second order: with
/// h ||A|| small, (I - A h/2)^-1 (I + A h/2) = e^{A h} + O((h ||A||)^3) and
/// (I - A h/2)^-1 B h = int_0^h e^{A s} ds B + O(h (h ||A||)^2), so at small h both differ
/// from the ZOH by less than (h ||A||_inf)^2 relative (the series' coefficient is 1/12). The
/// inner loop's ||A||_inf, ~1.8e4 1/s, asks for h = 1e-6 s.
#[test]
fn tustin_inner_model_agrees_with_zoh_to_second_order() {
    let h = 1e-6;
    for (d, gains) in [(0.04, PiGains::D1), (-0.04, PiGains::D2)] {
        let lpv = inner(d, gains);
        for (v, w) in [(0.5, 0.0), (1.7, 1.3), (2.0, -2.4)] {
            let cl = lpv.continuous(v, w);
            let norm = (0..8)
                .map(|i| cl.a.row(i).iter().map(|x| x.abs()).sum::<f64>())
                .fold(0.0, f64::max);
            let tol = (h * norm).powi(2);
            assert!(tol < 1e-2, "h ||A|| = {} is not small", h * norm);
            let t = discretize_inner(&cl, h, InnerMethod::Tustin);
            let z = zoh_by_expm(&cl, h);
            let rel = |a: f64, b: f64| a / b.max(f64::MIN_POSITIVE);
            let ea = rel((t.a - z.a).amax(), z.a.amax());
            let eb = rel((t.b - z.b).amax(), z.b.amax());
            let ee = rel((t.e - z.e).amax(), z.e.amax().max(h));
            assert!(
                ea < tol && eb < tol && ee < tol,
                "d {d}, (v, w) ({v}, {w}): A {ea:e}, B {eb:e}, E {ee:e} against {tol:e}"
            );
        }
    }
}

/// `zoh_structured` on a diagonal loop against the closed form: with A = diag(lambda_i),
/// A_d = diag(e^{lambda_i dt}) and [B_d E_d] = diag((e^{lambda_i dt} - 1) / lambda_i) [B E].
/// The comparison with `zoh_by_expm` above cannot resolve the scaling (both agree to ~1e-11
/// there); this one can: lambda dt from -0.01 to -4 covers the case where too few squarings
/// leave the degree-16 series at a norm of 4 (truncation ~ 4^17 / 17! ~ 5e-5). Each squaring
/// adds a few rounding errors, so 1e-13 relative bounds the correct code.
#[test]
fn structured_zoh_of_a_diagonal_loop_is_the_scalar_exponential() {
    use nalgebra::{SMatrix, SVector};
    let lambdas = [-0.15, -1.0, -3.0, -6.0, -15.0, -30.0, -45.0, -60.0];
    for dt in [1.0 / 15.0, 1e-3] {
        let mut a = SMatrix::<f64, 8, 8>::zeros();
        let mut b = SMatrix::<f64, 8, 2>::zeros();
        let mut e = SVector::<f64, 8>::zeros();
        for (i, l) in lambdas.iter().enumerate() {
            a[(i, i)] = *l;
            b[(i, i % 2)] = 1.0 + i as f64;
            e[i] = 0.5 - i as f64;
        }
        let cl = diffdrive::control::InnerClosedLoop {
            a,
            b,
            c: SMatrix::<f64, 2, 8>::zeros(),
            e,
        };
        let d = zoh_structured(&cl, dt);
        for (i, l) in lambdas.iter().enumerate() {
            let phi = (l * dt).exp();
            let gamma = (l * dt).exp_m1() / l;
            let rel = |got: f64, want: f64| (got - want).abs() / want.abs();
            assert!(
                rel(d.a[(i, i)], phi) < 1e-13,
                "dt {dt}, lambda {l}: {}",
                d.a[(i, i)]
            );
            assert!(
                rel(d.b[(i, i % 2)], gamma * b[(i, i % 2)]) < 1e-13,
                "dt {dt}, lambda {l}"
            );
            assert!(rel(d.e[i], gamma * e[i]) < 1e-13, "dt {dt}, lambda {l}");
            for j in 0..8 {
                if j != i {
                    assert_eq!(d.a[(i, j)], 0.0);
                }
            }
        }
    }
}

/// The forward-Euler and Tustin models against their one-step definitions, evaluated without
/// any matrix inverse: Euler x+ = x + dt (A x + B u + E); Tustin (the trapezoidal rule with
/// the command held) x+ - x = dt/2 (A x + A x+) + dt (B u + E).
#[test]
fn euler_and_tustin_models_satisfy_their_step_definitions() {
    use nalgebra::{SVector, Vector2};
    let lpv = inner(-0.04, PiGains::D2);
    let cl = lpv.continuous(1.2, 0.7);
    let x = SVector::<f64, 8>::from_fn(|i, _| 0.3 * i as f64 - 1.0);
    let u = Vector2::new(1.5, -0.4);
    for dt in [1.0 / 15.0, 1e-3] {
        let rate = cl.a * x + cl.b * u + cl.e;
        let eu = discretize_inner(&cl, dt, InnerMethod::Euler);
        let next = eu.a * x + eu.b * u + eu.e;
        let want = x + rate * dt;
        let scale = 1.0 + want.amax();
        assert!((next - want).amax() < 1e-12 * scale, "Euler, dt {dt}");

        let tu = discretize_inner(&cl, dt, InnerMethod::Tustin);
        let next = tu.a * x + tu.b * u + tu.e;
        let residual = next - x - (cl.a * x + cl.a * next) * (0.5 * dt) - (cl.b * u + cl.e) * dt;
        // The residual is a difference of terms up to |A| |x+| dt ~ 1e4 in size.
        let scale = 1.0 + (cl.a * next).amax() * dt;
        assert!(
            residual.amax() < 1e-12 * scale,
            "Tustin, dt {dt}: {}",
            residual.amax()
        );
    }
}

/// The same for the condensed matrices of eq. (17): `rebuild` from another horizon equals a
/// fresh `build` for the new steps.
#[test]
fn condensed_rebuild_resizes_to_the_new_horizon() {
    let dt = 1.0 / 15.0;
    let lpv = inner(-0.04, PiGains::D2);
    let steps: Vec<StepModel> = (0..5)
        .map(|k| StepModel::linearize(&lpv, 0.1 * k as f64, 1.0, 0.5, dt))
        .collect();
    let fresh = Condensed::build(&steps);
    for start in [3usize, 8] {
        let mut c = Condensed::build(&steps[..start.min(5)]);
        if start > 5 {
            c = Condensed::zeros(start);
        }
        c.rebuild(&steps);
        assert_eq!(c, fresh, "from H {start}");
    }
}
