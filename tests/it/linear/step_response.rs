//! Checks step responses (exact ZOH sampling of continuous systems, discrete systems) and
//! discrete simulation (lsim, initial) against closed forms.

use approx::assert_relative_eq;
use diffdrive::linear::{
    default_step_time, initial, lsim, lsim_zoh, step_response, step_response_siso, StateSpace,
    TransferFunction,
};
use nalgebra::{DMatrix, DVector};

#[test]
fn first_order_matches_closed_form_at_samples() {
    // 1/(s+1): y(t) = 1 - e^{-t} (closed form), exactly at the ZOH sample instants.
    let sys = TransferFunction::new(vec![1.0], vec![1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let (t, y) = step_response_siso(&sys, 0, 0, 5.0, 0.05).unwrap();
    assert_eq!(t.len(), 101);
    assert_relative_eq!(t[100], 5.0, max_relative = 1e-12);
    for (tk, yk) in t.iter().zip(&y) {
        assert!((yk - (1.0 - (-tk).exp())).abs() < 1e-14, "t = {tk}");
    }
}

#[test]
fn underdamped_second_order_matches_closed_form() {
    // 1/(s^2+s+1): y = 1 - e^{-t/2} (cos(wd t) + sin(wd t)/(2 wd) ... ) with wd = sqrt(3)/2,
    // i.e. y = 1 - e^{-t/2} (cos wd t + (1/sqrt 3) sin wd t) (closed form).
    let sys = TransferFunction::new(vec![1.0], vec![1.0, 1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let (t, y) = step_response_siso(&sys, 0, 0, 12.0, 0.01).unwrap();
    let wd = 3f64.sqrt() / 2.0;
    for (tk, yk) in t.iter().zip(&y) {
        let want = 1.0 - (-tk / 2.0).exp() * ((wd * tk).cos() + (wd * tk).sin() / 3f64.sqrt());
        assert!((yk - want).abs() < 1e-13, "t = {tk}: {yk} vs {want}");
    }
}

#[test]
fn mimo_layout_and_feedthrough() {
    // y[output][input][k]; y[..][..][0] = D; channel (1, 0) of diag(1/(s+1), 2/(s+2)) with
    // coupling D is D[1][0] + 0 (no dynamics from input 0 to output 1).
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]),
        DMatrix::identity(2, 2),
        DMatrix::from_row_slice(2, 2, &[0.5, 0.0, 0.25, 0.0]),
    )
    .unwrap();
    let r = step_response(&sys, 1.0, 0.1).unwrap();
    assert_eq!(r.y.len(), 2);
    assert_eq!(r.y[0].len(), 2);
    assert_eq!(r.y[0][0].len(), 11);
    assert_eq!(r.y[0][0][0], 0.5);
    for k in 0..11 {
        let t = r.t[k];
        assert!((r.y[0][0][k] - (0.5 + 1.0 - (-t).exp())).abs() < 1e-14);
        assert!((r.y[1][1][k] - (1.0 - (-2.0 * t).exp())).abs() < 1e-14);
        assert_eq!(r.y[1][0][k], 0.25);
        assert_eq!(r.y[0][1][k], 0.0);
    }
}

#[test]
fn discrete_system_uses_its_own_sample_time() {
    // x[k+1] = 0.5 x + u, y = x: step response y[k] = 2 (1 - 0.5^k) (geometric series).
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        0.2,
    )
    .unwrap();
    let r = step_response(&sys, 2.0, 0.01).unwrap();
    assert_eq!(r.t.len(), 11);
    for k in 0..11 {
        assert_relative_eq!(r.t[k], 0.2 * k as f64, max_relative = 1e-12);
        assert!((r.y[0][0][k] - 2.0 * (1.0 - 0.5f64.powi(k as i32))).abs() < 1e-15);
    }
}

#[test]
fn lsim_and_initial() {
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 2.0),
        DMatrix::from_element(1, 1, 1.0),
        1.0,
    )
    .unwrap();
    // Free response from x0 = 4: x[k] = 4 * 0.5^k, y = 2 x.
    let free = initial(&sys, &DVector::from_element(1, 4.0), 5).unwrap();
    for k in 0..5 {
        assert_eq!(free.x[k][0], 4.0 * 0.5f64.powi(k as i32));
        assert_eq!(free.y[k][0], 8.0 * 0.5f64.powi(k as i32));
    }
    // Impulse: x = [0, 1, 0.5, 0.25], y = 2x + u.
    let u: Vec<DVector<f64>> = [1.0, 0.0, 0.0, 0.0]
        .iter()
        .map(|&v| DVector::from_element(1, v))
        .collect();
    let s = lsim(&sys, &u, &DVector::zeros(1)).unwrap();
    let want_y = [1.0, 2.0, 1.0, 0.5];
    for (yk, want) in s.y.iter().zip(want_y) {
        assert_eq!(yk[0], want);
    }
    assert!(lsim(&sys, &u, &DVector::zeros(2)).is_err());
    // lsim refuses continuous systems; lsim_zoh discretises them: 1/(s+1) step -> 1 - e^{-t}.
    let c = TransferFunction::new(vec![1.0], vec![1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    assert!(lsim(&c, &u, &DVector::zeros(1)).is_err());
    let ones = vec![DVector::from_element(1, 1.0); 10];
    let z = lsim_zoh(&c, &ones, &DVector::zeros(1), 0.1).unwrap();
    assert!((z.y[9][0] - (1.0 - (-0.9f64).exp())).abs() < 1e-14);
}

#[test]
fn default_time_and_bad_arguments() {
    // Slowest pole -0.5 (of 1/(s^2+s+1)): 7 / 0.5 = 14 s.
    let sys = TransferFunction::new(vec![1.0], vec![1.0, 1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    assert_relative_eq!(default_step_time(&sys), 14.0, max_relative = 1e-12);
    assert!(step_response(&sys, -1.0, 0.1).is_err());
    assert!(step_response(&sys, 1.0, 0.0).is_err());
    assert!(step_response(&sys, f64::NAN, 0.1).is_err());
    assert!(step_response_siso(&sys, 1, 0, 1.0, 0.1).is_err());
}
