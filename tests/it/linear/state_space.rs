//! Checks StateSpace construction, validation, DC gain, stability, frequency response and
//! subsystem extraction against closed forms.

use approx::assert_relative_eq;
use diffdrive::linear::{LinearError, StateSpace};
use nalgebra::{Complex, DMatrix};

fn osc() -> StateSpace {
    // 1/(s^2 + s + 1) in companion form.
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -1.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
}

#[test]
fn validation() {
    let ok = osc();
    assert_eq!((ok.nstates(), ok.ninputs(), ok.noutputs()), (2, 1, 1));
    assert!(!ok.is_discrete());
    let bad_b = StateSpace::new(
        ok.a.clone(),
        DMatrix::zeros(3, 1),
        ok.c.clone(),
        ok.d.clone(),
    );
    assert!(matches!(bad_b, Err(LinearError::DimensionMismatch(_))));
    let bad_d = StateSpace::new(
        ok.a.clone(),
        ok.b.clone(),
        ok.c.clone(),
        DMatrix::zeros(2, 1),
    );
    assert!(matches!(bad_d, Err(LinearError::DimensionMismatch(_))));
    let mut a = ok.a.clone();
    a[(0, 0)] = f64::INFINITY;
    let nonfinite = StateSpace::new(a, ok.b.clone(), ok.c.clone(), ok.d.clone());
    assert!(matches!(nonfinite, Err(LinearError::NonFinite(_))));
    let bad_dt =
        StateSpace::new_discrete(ok.a.clone(), ok.b.clone(), ok.c.clone(), ok.d.clone(), -1.0);
    assert!(bad_dt.is_err());
    let g = StateSpace::static_gain(DMatrix::from_element(2, 3, 1.5)).unwrap();
    assert_eq!((g.nstates(), g.ninputs(), g.noutputs()), (0, 3, 2));
}

#[test]
fn poles_and_stability() {
    // Poles of s^2 + s + 1: -1/2 +- j sqrt(3)/2 (closed form), sorted by imaginary part.
    let p = osc().poles();
    assert_relative_eq!(p[0].re, -0.5, epsilon = 1e-15);
    assert_relative_eq!(p[0].im, -(3f64.sqrt()) / 2.0, epsilon = 1e-15);
    assert_relative_eq!(p[1].im, 3f64.sqrt() / 2.0, epsilon = 1e-15);
    assert!(osc().is_stable());
    let d = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, -0.99),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        0.1,
    )
    .unwrap();
    assert!(d.is_stable());
    let mut u = d.clone();
    u.a[(0, 0)] = 1.0;
    assert!(!u.is_stable());
}

#[test]
fn dc_gain_continuous_and_discrete() {
    // ss([-5 -3; 2 -9], [1 0; 0 2], I, I): D - C A^-1 B with A^-1 = [-9 3; -2 -5]/51
    // (hand-computed): [1 + 9/51, -6/51; 2/51, 1 + 10/51].
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-5.0, -3.0, 2.0, -9.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
    )
    .unwrap();
    let g = sys.dc_gain().unwrap();
    let want = [1.0 + 9.0 / 51.0, -6.0 / 51.0, 2.0 / 51.0, 1.0 + 10.0 / 51.0];
    for (k, w) in want.iter().enumerate() {
        assert_relative_eq!(g[(k / 2, k % 2)], *w, max_relative = 1e-14);
    }
    // Discrete 1/(z - 0.5): G(1) = 2.
    let d = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        1.0,
    )
    .unwrap();
    assert_relative_eq!(d.dc_gain().unwrap()[(0, 0)], 2.0, max_relative = 1e-15);
    // An integrator has no DC gain.
    let int = StateSpace::new(
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    assert!(matches!(int.dc_gain(), Err(LinearError::Singular(_))));
}

#[test]
fn frequency_response_closed_form() {
    // G(jw) = 1/(1 - w^2 + j w).
    let sys = osc();
    for &w in &[0.0, 0.3, 1.0, 7.0] {
        let g = sys.freq_response(w)[(0, 0)];
        let want = Complex::new(1.0, 0.0) / Complex::new(1.0 - w * w, w);
        assert!((g - want).norm() < 1e-14, "w = {w}: {g} vs {want}");
    }
    // Discrete 1/(z - 0.5) at w with dt = 0.1: 1/(e^{j 0.1 w} - 0.5).
    let d = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        0.1,
    )
    .unwrap();
    let w = 4.0;
    let want = Complex::new(1.0, 0.0) / (Complex::from_polar(1.0, 0.1 * w) - 0.5);
    assert!((d.freq_response(w)[(0, 0)] - want).norm() < 1e-14);
    // At a pole the response is NaN rather than a panic.
    let int = StateSpace::new(
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    assert!(int.freq_response(0.0)[(0, 0)].re.is_nan());
}

#[test]
fn subsystem_selects_channels() {
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
        DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]),
        DMatrix::from_row_slice(2, 3, &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]),
    )
    .unwrap();
    let sub = sys.subsystem(&[1], &[2, 0]).unwrap();
    assert_eq!(sub.b, DMatrix::from_row_slice(2, 2, &[3.0, 1.0, 6.0, 4.0]));
    assert_eq!(sub.c, DMatrix::from_row_slice(1, 2, &[0.0, 1.0]));
    assert_eq!(sub.d, DMatrix::from_row_slice(1, 2, &[0.6, 0.4]));
    // The channel's transfer function: output 1 from input 2 is 6/(s+2) + 0.6.
    let g = sub.freq_response(1.0)[(0, 0)];
    let want = Complex::new(6.0, 0.0) / Complex::new(2.0, 1.0) + 0.6;
    assert!((g - want).norm() < 1e-14);
    assert!(sys.subsystem(&[2], &[0]).is_err());
    assert!(sys.subsystem(&[0], &[3]).is_err());
}
