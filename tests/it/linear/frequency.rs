//! Checks logspace, singular values (sigma) and Bode data against closed forms.

use approx::assert_relative_eq;
use diffdrive::linear::{bode_siso, logspace, sigma, StateSpace, TransferFunction};
use nalgebra::DMatrix;

#[test]
fn logspace_matches_numpy() {
    // numpy.logspace(-1, 2, 4) = [0.1, 1, 10, 100].
    let w = logspace(-1.0, 2.0, 4);
    for (a, b) in w.iter().zip([0.1, 1.0, 10.0, 100.0]) {
        assert_relative_eq!(*a, b, max_relative = 1e-15);
    }
    assert!(logspace(0.0, 1.0, 0).is_empty());
    assert_eq!(logspace(2.0, 3.0, 1), vec![100.0]);
}

#[test]
fn sigma_of_a_diagonal_system() {
    // diag(1/(s+1), 10/(s+10)): singular values are the channel gains, sorted descending.
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -10.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 10.0]),
        DMatrix::identity(2, 2),
        DMatrix::zeros(2, 2),
    )
    .unwrap();
    let w = [0.0, 3.0, 100.0];
    let s = sigma(&sys, &w);
    for (k, &wk) in w.iter().enumerate() {
        let g1 = 1.0 / (1.0 + wk * wk).sqrt();
        let g2 = 10.0 / (100.0 + wk * wk).sqrt();
        assert_relative_eq!(s[k][0], g1.max(g2), max_relative = 1e-14);
        assert_relative_eq!(s[k][1], g1.min(g2), max_relative = 1e-13);
    }
}

#[test]
fn bode_of_a_third_order_lag() {
    // 1/(s+1)^3: magnitude (1+w^2)^{-3/2}, phase -3 atan(w), unwrapped past -180 degrees.
    let sys = TransferFunction::new(vec![1.0], vec![1.0, 3.0, 3.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let w = logspace(-2.0, 2.0, 200);
    let (mag, phase) = bode_siso(&sys, &w).unwrap();
    for k in 0..w.len() {
        assert_relative_eq!(mag[k], (1.0 + w[k] * w[k]).powf(-1.5), max_relative = 1e-12);
        assert_relative_eq!(phase[k], -3.0 * w[k].atan(), epsilon = 1e-12);
    }
    assert!(bode_siso(
        &StateSpace::static_gain(DMatrix::identity(2, 2)).unwrap(),
        &w
    )
    .is_err());
}
