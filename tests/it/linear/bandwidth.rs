//! Checks bandwidth (first -3 dB frequency below the DC gain) against closed forms and
//! MATLAB's documented values.

use approx::assert_relative_eq;
use diffdrive::linear::{bandwidth, c2d, C2dMethod, StateSpace, TransferFunction};
use nalgebra::DMatrix;

fn tf(num: &[f64], den: &[f64]) -> StateSpace {
    TransferFunction::new(num.to_vec(), den.to_vec())
        .unwrap()
        .to_ss()
        .unwrap()
}

#[test]
fn first_order() {
    // 1/(s+1): |G|^2 = 1/(1+w^2) = 10^-0.3 at w = sqrt(10^0.3 - 1) = 0.99763 (closed form).
    let bw = bandwidth(&tf(&[1.0], &[1.0, 1.0]), -3.0).unwrap().unwrap();
    assert_relative_eq!(bw, (10f64.powf(0.3) - 1.0).sqrt(), max_relative = 1e-9);
    // The drop level is free: -20 dB at sqrt(99).
    let bw20 = bandwidth(&tf(&[1.0], &[1.0, 1.0]), -20.0).unwrap().unwrap();
    assert_relative_eq!(bw20, 99f64.sqrt(), max_relative = 1e-9);
}

#[test]
fn matlab_second_order_family() {
    // m/(s^2+s+m), m = 1..5: 1.2712, 1.9991, 2.5298, 2.9678, 3.3493 rad/s (MATLAB
    // `bandwidth` documentation, 4 digits).
    let want = [1.2712, 1.9991, 2.5298, 2.9678, 3.3493];
    for (k, w) in want.iter().enumerate() {
        let m = (k + 1) as f64;
        let bw = bandwidth(&tf(&[m], &[1.0, 1.0, m]), -3.0).unwrap().unwrap();
        assert!((bw - w).abs() <= 0.5e-4 + 1e-12, "m = {m}: {bw} vs {w}");
    }
}

#[test]
fn no_drop_infinite_dc_and_errors() {
    // A constant gain never drops: None (python-control returns inf).
    let g = StateSpace::static_gain(DMatrix::from_element(1, 1, 2.0)).unwrap();
    assert_eq!(bandwidth(&g, -3.0).unwrap(), None);
    // An integrator has an infinite DC gain: error (python-control returns NaN).
    assert!(bandwidth(&tf(&[1.0], &[1.0, 0.0]), -3.0).is_err());
    assert!(bandwidth(&tf(&[1.0], &[1.0, 1.0]), 3.0).is_err());
    let mimo = StateSpace::static_gain(DMatrix::identity(2, 2)).unwrap();
    assert!(bandwidth(&mimo, -3.0).is_err());
}

#[test]
fn discrete_system() {
    // Tustin with prewarp at the continuous bandwidth keeps that exact frequency's gain, so
    // the discrete bandwidth equals the continuous one (definition of prewarping).
    let wb = (10f64.powf(0.3) - 1.0).sqrt();
    let c = tf(&[1.0], &[1.0, 1.0]);
    let d = c2d(&c, 0.1, C2dMethod::Tustin { prewarp: Some(wb) }).unwrap();
    let bw = bandwidth(&d, -3.0).unwrap().unwrap();
    assert_relative_eq!(bw, wb, max_relative = 1e-8);
}
