//! Checks step_info (python-control conventions) against the reference sheet: python-control
//! values on a 0.1 ms grid and closed forms.

use approx::assert_relative_eq;
use diffdrive::linear::{step_info, step_response_siso, TransferFunction};

const DT: f64 = 1e-4;

#[test]
fn fourth_order_reference_system() {
    // tf([1 5 5], [1 1.65 5 6.5 2]): python-control on a 0.1 ms grid gives rise 3.8434 s,
    // settling 27.980 s, overshoot 7.513 %, peak 2.6878 at 8.084 s, final 2.5 (reference
    // sheet; MATLAB's docs print 3.8456/27.9762/7.4915/8.0530 from a coarser grid). Times to
    // the grid step (plus the sheet's rounding), amplitudes to 0.5 %.
    let tf = TransferFunction::new(vec![1.0, 5.0, 5.0], vec![1.0, 1.65, 5.0, 6.5, 2.0]).unwrap();
    let sys = tf.to_ss().unwrap();
    let yf = sys.dc_gain().unwrap()[(0, 0)];
    assert_relative_eq!(yf, 2.5, max_relative = 1e-14);
    let (t, y) = step_response_siso(&sys, 0, 0, 40.0, DT).unwrap();
    let s = step_info(&t, &y, Some(yf));
    assert!(
        (s.rise_time - 3.8434).abs() <= 2.0 * DT,
        "rise {}",
        s.rise_time
    );
    assert!(
        (s.settling_time - 27.980).abs() <= 1e-3 + DT,
        "settling {}",
        s.settling_time
    );
    assert!(
        (s.overshoot - 7.513).abs() <= 0.005 * 7.513,
        "overshoot {}",
        s.overshoot
    );
    assert!((s.peak - 2.6878).abs() <= 0.005 * 2.6878, "peak {}", s.peak);
    assert!(
        (s.peak_time - 8.084).abs() <= 1e-3 + DT,
        "peak time {}",
        s.peak_time
    );
    assert_eq!(s.steady_state, 2.5);
    assert_eq!(s.undershoot, 0.0);
}

#[test]
fn second_order_closed_form() {
    // tf(1, [1 1 1]): peak 1 + e^{-pi/sqrt 3} = 1.16303 at pi/(sqrt(3)/2) = 3.6276 s,
    // overshoot 16.303 % (closed form); rise 1.6376 s, settling 8.0764 s (python-control on a
    // 0.1 ms grid, reference sheet).
    let sys = TransferFunction::new(vec![1.0], vec![1.0, 1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let (t, y) = step_response_siso(&sys, 0, 0, 20.0, DT).unwrap();
    let s = step_info(&t, &y, Some(1.0));
    let peak = 1.0 + (-std::f64::consts::PI / 3f64.sqrt()).exp();
    assert_relative_eq!(s.peak, peak, max_relative = 1e-7);
    assert!((s.peak_time - std::f64::consts::PI / (3f64.sqrt() / 2.0)).abs() <= DT);
    assert_relative_eq!(s.overshoot, (peak - 1.0) * 100.0, max_relative = 1e-5);
    assert!(
        (s.rise_time - 1.6376).abs() <= 1e-4 + DT,
        "rise {}",
        s.rise_time
    );
    assert!(
        (s.settling_time - 8.0764).abs() <= 1e-4 + DT,
        "settling {}",
        s.settling_time
    );
    // settling_min/max over the samples from the 90 % crossing on (python-control).
    assert_relative_eq!(s.settling_max, peak, max_relative = 1e-7);
    assert!(s.settling_min < 1.0 && s.settling_min > 0.89);
}

#[test]
fn conventions_on_hand_made_data() {
    // Samples picked by hand: final value 1 (last sample).
    let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let y = [0.0, 0.05, 0.5, 0.95, 1.1, 0.99, 1.0];
    let s = step_info(&t, &y, None);
    // First >= 0.1 at t = 2, first >= 0.9 at t = 3.
    assert_eq!(s.rise_time, 1.0);
    // Last sample with |y - 1| >= 2 % is t = 4 (1.1), so settled from t = 5.
    assert_eq!(s.settling_time, 5.0);
    assert!((s.overshoot - 10.0).abs() < 1e-12);
    assert_eq!(s.peak, 1.1);
    assert_eq!(s.peak_time, 4.0);
    assert_eq!(s.settling_min, 0.95);
    assert_eq!(s.settling_max, 1.1);
    // Negative final value with an undershoot to the positive side (20 %).
    let yn = [0.0, 0.2, -0.5, -1.0, -1.0];
    let s = step_info(&t[..5], &yn, None);
    assert!((s.undershoot - 20.0).abs() < 1e-12);
    assert_eq!(s.overshoot, 0.0);
    assert_eq!(s.steady_state, -1.0);
    // Degenerate inputs give NaN, never a panic.
    assert!(step_info(&[], &[], None).rise_time.is_nan());
    assert!(step_info(&t, &[0.0; 7], None).rise_time.is_nan());
}
