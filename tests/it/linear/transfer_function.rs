//! Checks transfer functions: validation, evaluation, and that the controllable canonical
//! realisation has the same frequency response and the polynomial roots as poles.

use approx::assert_relative_eq;
use diffdrive::linear::{LinearError, TransferFunction};
use nalgebra::Complex;

#[test]
fn validation() {
    assert!(matches!(
        TransferFunction::new(vec![1.0, 0.0, 0.0], vec![1.0, 1.0]),
        Err(LinearError::InvalidArgument(_))
    ));
    assert!(TransferFunction::new(vec![1.0], vec![0.0, 1.0]).is_err());
    assert!(TransferFunction::new(vec![1.0], vec![]).is_err());
    assert!(TransferFunction::new(vec![f64::NAN], vec![1.0]).is_err());
    // Leading zeros of the numerator are dropped, so this is proper.
    let tf = TransferFunction::new(vec![0.0, 0.0, 2.0], vec![1.0, 3.0]).unwrap();
    assert_eq!(tf.num, vec![2.0]);
}

#[test]
fn realisation_matches_evaluation() {
    // (2 s^3 + 3 s + 1) / (4 s^3 + s^2 + 2 s + 8): biproper with a non-monic denominator.
    let tf = TransferFunction::new(vec![2.0, 0.0, 3.0, 1.0], vec![4.0, 1.0, 2.0, 8.0]).unwrap();
    let ss = tf.to_ss().unwrap();
    assert_eq!(ss.nstates(), 3);
    assert_relative_eq!(ss.d[(0, 0)], 0.5, max_relative = 1e-15);
    for &s in &[
        Complex::new(0.0, 0.0),
        Complex::new(0.3, 1.2),
        Complex::new(-2.0, 5.0),
    ] {
        // Direct evaluation by hand: num(s)/den(s).
        let num = s * s * s * 2.0 + s * 3.0 + 1.0;
        let den = s * s * s * 4.0 + s * s + s * 2.0 + 8.0;
        let want = num / den;
        assert!((tf.eval(s) - want).norm() < 1e-14 * want.norm().max(1.0));
        assert!((ss.eval(s)[(0, 0)] - want).norm() < 1e-13 * want.norm().max(1.0));
    }
}

#[test]
fn poles_are_the_denominator_roots() {
    // (s+1)(s+4)(s^2+2s+10) = s^4 + 7 s^3 + 24 s^2 + 58 s + 40 (expanded by hand).
    let tf = TransferFunction::new(vec![1.0], vec![1.0, 7.0, 24.0, 58.0, 40.0]).unwrap();
    let p = tf.to_ss().unwrap().poles();
    let want = [
        Complex::new(-4.0, 0.0),
        Complex::new(-1.0, -3.0),
        Complex::new(-1.0, 0.0),
        Complex::new(-1.0, 3.0),
    ];
    assert_relative_eq!(p[0].re, -4.0, epsilon = 1e-12);
    for w in &want[1..] {
        assert!(p.iter().any(|x| (x - w).norm() < 1e-12), "{w} not in {p:?}");
    }
}

#[test]
fn static_transfer_function() {
    let tf = TransferFunction::new(vec![3.0], vec![2.0]).unwrap();
    let ss = tf.to_ss().unwrap();
    assert_eq!(ss.nstates(), 0);
    assert_eq!(ss.d[(0, 0)], 1.5);
}
