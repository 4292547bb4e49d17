//! Checks c2d (ZOH and Tustin, with prewarp) and c2d_affine against MATLAB reference values
//! and closed forms.

use approx::assert_relative_eq;
use diffdrive::linear::{c2d, c2d_affine, C2dMethod, StateSpace};
use nalgebra::{DMatrix, DVector};

fn assert_mat(got: &DMatrix<f64>, want: &[f64], tol: f64) {
    let want = DMatrix::from_row_slice(got.nrows(), got.ncols(), want);
    let err = (got - &want).iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(err < tol, "got {got}, want {want}, err {err}");
}

#[test]
fn zoh_scalar_closed_form() {
    // x' = a x + b u: A_d = e^{aT}, B_d = (e^{aT} - 1)/a * b (closed form).
    let (a, b, t) = (-0.7f64, 2.5f64, 0.3f64);
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, a),
        DMatrix::from_element(1, 1, b),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 0.5),
    )
    .unwrap();
    let d = c2d(&sys, t, C2dMethod::Zoh).unwrap();
    assert_relative_eq!(d.a[(0, 0)], (a * t).exp(), max_relative = 1e-14);
    assert_relative_eq!(
        d.b[(0, 0)],
        ((a * t).exp() - 1.0) / a * b,
        max_relative = 1e-13
    );
    assert_eq!(d.c, sys.c);
    assert_eq!(d.d, sys.d);
    assert_eq!(d.dt, Some(t));
}

#[test]
fn zoh_double_integrator() {
    // x'' = u: A_d = [[1, T], [0, 1]], B_d = [T^2/2, T] (closed form).
    let t = 0.1;
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let d = c2d(&sys, t, C2dMethod::Zoh).unwrap();
    assert_mat(&d.a, &[1.0, t, 0.0, 1.0], 1e-15);
    assert_mat(&d.b, &[t * t / 2.0, t], 1e-16);
}

fn matlab_sys() -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-5.0, -3.0, 2.0, -9.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
    )
    .unwrap()
}

#[test]
fn tustin_matches_matlab() {
    // MATLAB c2d(ss([-5 -3; 2 -9], [1 0; 0 2], eye(2), eye(2)), 0.01, 'tustin') (reference
    // sheet, 1e-12).
    let d = c2d(&matlab_sys(), 0.01, C2dMethod::Tustin { prewarp: None }).unwrap();
    assert_mat(
        &d.a,
        &[
            0.95094630230333,
            -0.02800401390866,
            0.018669342605773,
            0.913607617091783,
        ],
        1e-12,
    );
    assert_mat(
        &d.b,
        &[
            0.009754731511517,
            -0.000280040139087,
            9.3346713029e-5,
            0.019136076170918,
        ],
        1e-12,
    );
    assert_mat(
        &d.c,
        &[
            0.975473151151665,
            -0.01400200695433,
            0.009334671302887,
            0.956803808545892,
        ],
        1e-12,
    );
    assert_mat(
        &d.d,
        &[
            1.004877365755758,
            -0.000140020069543,
            4.6673356514e-5,
            1.009568038085459,
        ],
        1e-12,
    );
}

#[test]
fn tustin_prewarp_matches_at_the_prewarp_frequency() {
    // With prewarping at w, G_d(e^{j w T}) = G_c(j w) exactly (definition of prewarping);
    // without it they differ at that frequency.
    let sys = matlab_sys();
    let (t, w) = (0.1, 12.0);
    let d = c2d(&sys, t, C2dMethod::Tustin { prewarp: Some(w) }).unwrap();
    let gc = sys.freq_response(w);
    let gd = d.freq_response(w);
    assert!((&gc - &gd).iter().all(|e| e.norm() < 1e-12), "{gc} vs {gd}");
    let plain = c2d(&sys, t, C2dMethod::Tustin { prewarp: None }).unwrap();
    assert!((&gc - plain.freq_response(w))
        .iter()
        .any(|e| e.norm() > 1e-3));
    // Invalid prewarp frequencies (beyond Nyquist, negative).
    assert!(c2d(
        &sys,
        t,
        C2dMethod::Tustin {
            prewarp: Some(40.0)
        }
    )
    .is_err());
    assert!(c2d(
        &sys,
        t,
        C2dMethod::Tustin {
            prewarp: Some(-1.0)
        }
    )
    .is_err());
}

#[test]
fn tustin_preserves_dc_gain() {
    // s = 0 maps to z = 1, so the DC gains agree.
    let sys = matlab_sys();
    let d = c2d(&sys, 0.05, C2dMethod::Tustin { prewarp: None }).unwrap();
    let (g1, g2) = (sys.dc_gain().unwrap(), d.dc_gain().unwrap());
    assert!((g1 - g2).norm() < 1e-13);
}

#[test]
fn affine_zoh_scalar() {
    // x' = a x + b u + e: E_d = (e^{aT} - 1)/a * e (closed form, like B_d).
    let (a, b, e, t) = (-2.0f64, 1.5f64, 0.7f64, 0.25f64);
    let (ad, bd, ed) = c2d_affine(
        &DMatrix::from_element(1, 1, a),
        &DMatrix::from_element(1, 1, b),
        &DVector::from_element(1, e),
        t,
        C2dMethod::Zoh,
    )
    .unwrap();
    let phi = ((a * t).exp() - 1.0) / a;
    assert_relative_eq!(ad[(0, 0)], (a * t).exp(), max_relative = 1e-14);
    assert_relative_eq!(bd[(0, 0)], phi * b, max_relative = 1e-13);
    assert_relative_eq!(ed[0], phi * e, max_relative = 1e-13);
}

#[test]
fn affine_zoh_constant_drift_is_exact() {
    // Double integrator with constant acceleration E = [0, g]: after one step from rest,
    // x = [g T^2/2, g T] (closed form).
    let (g, t) = (-9.81, 0.02);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let e = DVector::from_row_slice(&[0.0, g]);
    let (_, _, ed) = c2d_affine(&a, &b, &e, t, C2dMethod::Zoh).unwrap();
    assert_relative_eq!(ed[0], g * t * t / 2.0, max_relative = 1e-13);
    assert_relative_eq!(ed[1], g * t, max_relative = 1e-13);
}

#[test]
fn affine_tustin_is_the_trapezoidal_rule() {
    // A_d, B_d equal c2d's Tustin A_d, B_d; E_d = (I - A T/2)^-1 E T, i.e. E treated as an
    // input held at 1.
    let sys = matlab_sys();
    let e = DVector::from_row_slice(&[0.3, -0.4]);
    let t = 0.01;
    let m = C2dMethod::Tustin { prewarp: None };
    let (ad, bd, ed) = c2d_affine(&sys.a, &sys.b, &e, t, m).unwrap();
    let d = c2d(&sys, t, m).unwrap();
    assert!((&ad - &d.a).norm() < 1e-15);
    assert!((&bd - &d.b).norm() < 1e-15);
    let ima = DMatrix::identity(2, 2) - &sys.a * (t / 2.0);
    let want = ima.try_inverse().unwrap() * &e * t;
    assert!((ed - want).norm() < 1e-15);
}

#[test]
fn rejects_bad_arguments() {
    let sys = matlab_sys();
    assert!(c2d(&sys, 0.0, C2dMethod::Zoh).is_err());
    assert!(c2d(&sys, f64::NAN, C2dMethod::Zoh).is_err());
    let d = c2d(&sys, 0.1, C2dMethod::Zoh).unwrap();
    assert!(c2d(&d, 0.1, C2dMethod::Zoh).is_err());
    let e = DVector::from_row_slice(&[0.3]);
    assert!(c2d_affine(&sys.a, &sys.b, &e, 0.1, C2dMethod::Zoh).is_err());
}
