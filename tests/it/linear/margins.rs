//! Checks gain and phase margins against python-control's test values and closed forms.

use approx::assert_relative_eq;
use diffdrive::linear::{margins, TransferFunction};

#[test]
fn third_order_gain_margin() {
    // 1/(s^3+2s^2+3s+4): phase crossover where 3w - w^3 = 0, w = sqrt 3, L = 1/(4-6) = -1/2,
    // gain margin 2 (python-control tests, closed form).
    let l = TransferFunction::new(vec![1.0], vec![1.0, 2.0, 3.0, 4.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let m = margins(&l).unwrap();
    assert_relative_eq!(m.gain_margin, 2.0, max_relative = 1e-9);
    assert_relative_eq!(m.phase_crossover, 3f64.sqrt(), max_relative = 1e-9);
    // |L| < 1/4... never reaches 1 for w >= 0 (|L(0)| = 1/4 is its maximum), so no gain
    // crossover.
    assert!(m.phase_margin.is_infinite());
}

#[test]
fn integrator_loop_phase_margin() {
    // L = 2/(s (s+1)): gain crossover at w^2 (w^2 + 1) = 4, w^2 = (-1 + sqrt 17)/2; phase
    // -90 - atan(w), PM = 90 - atan(w) degrees; no phase crossover (closed form).
    let l = TransferFunction::new(vec![2.0], vec![1.0, 1.0, 0.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let m = margins(&l).unwrap();
    let wc = ((-1.0 + 17f64.sqrt()) / 2.0).sqrt();
    assert_relative_eq!(m.gain_crossover, wc, max_relative = 1e-9);
    assert_relative_eq!(
        m.phase_margin,
        90.0 - wc.atan().to_degrees(),
        max_relative = 1e-8
    );
    assert!(m.gain_margin.is_infinite());
}
