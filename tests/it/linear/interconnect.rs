//! Checks series, parallel, feedback and append against closed-form transfer functions.

use diffdrive::linear::{
    append, feedback, parallel, series, LinearError, StateSpace, TransferFunction,
};
use nalgebra::{Complex, DMatrix};

fn tf(num: &[f64], den: &[f64]) -> StateSpace {
    TransferFunction::new(num.to_vec(), den.to_vec())
        .unwrap()
        .to_ss()
        .unwrap()
}

fn c(re: f64, im: f64) -> Complex<f64> {
    Complex::new(re, im)
}

const POINTS: [f64; 4] = [0.0, 0.5, 2.0, 9.0];

fn assert_siso(sys: &StateSpace, want: impl Fn(Complex<f64>) -> Complex<f64>) {
    for &w in &POINTS {
        let s = c(0.0, w);
        let g = sys.freq_response(w)[(0, 0)];
        let e = want(s);
        assert!(
            (g - e).norm() < 1e-13 * e.norm().max(1.0),
            "w = {w}: {g} vs {e}"
        );
    }
}

#[test]
fn feedback_of_an_integrator_with_unity_gain() {
    // 1/s with unity negative feedback is 1/(s+1) (closed form).
    let g = tf(&[1.0], &[1.0, 0.0]);
    let h = StateSpace::static_gain(DMatrix::from_element(1, 1, 1.0)).unwrap();
    let cl = feedback(&g, &h, -1.0).unwrap();
    assert_siso(&cl, |s| c(1.0, 0.0) / (s + 1.0));
    // Positive feedback gives 1/(s-1).
    let pos = feedback(&g, &h, 1.0).unwrap();
    assert_siso(&pos, |s| c(1.0, 0.0) / (s - 1.0));
}

#[test]
fn feedback_with_dynamics_and_feedthrough() {
    // G = (s+2)/(s+3), H = 2/(s+1): G/(1 + G H) = (s+2)(s+1)/((s+3)(s+1) + 2(s+2)).
    let g = tf(&[1.0, 2.0], &[1.0, 3.0]);
    let h = tf(&[2.0], &[1.0, 1.0]);
    let cl = feedback(&g, &h, -1.0).unwrap();
    assert_siso(&cl, |s| {
        (s + 2.0) * (s + 1.0) / ((s + 3.0) * (s + 1.0) + (s + 2.0) * 2.0)
    });
}

#[test]
fn algebraic_loop_is_rejected() {
    // Unity positive feedback around a unit gain: 1 - 1 * 1 = 0.
    let g = StateSpace::static_gain(DMatrix::from_element(1, 1, 1.0)).unwrap();
    assert!(matches!(
        feedback(&g, &g, 1.0),
        Err(LinearError::AlgebraicLoop(_))
    ));
}

#[test]
fn series_and_parallel() {
    // series(g1, g2) = g2 g1 (order matters for MIMO; check SISO value and a MIMO shape).
    let g1 = tf(&[1.0], &[1.0, 1.0]);
    let g2 = tf(&[2.0, 1.0], &[1.0, 5.0]);
    let s12 = series(&g1, &g2).unwrap();
    assert_siso(&s12, |s| (s * 2.0 + 1.0) / ((s + 1.0) * (s + 5.0)));
    let p = parallel(&g1, &g2).unwrap();
    assert_siso(&p, |s| {
        c(1.0, 0.0) / (s + 1.0) + (s * 2.0 + 1.0) / (s + 5.0)
    });
    // MIMO: a 2-output g1 into a 2-input g2 with 1 output: G = G2 G1 as matrices.
    let a = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_row_slice(2, 1, &[1.0, 2.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    )
    .unwrap();
    let b = StateSpace::static_gain(DMatrix::from_row_slice(1, 2, &[3.0, -1.0])).unwrap();
    let ab = series(&a, &b).unwrap();
    let w = 0.7;
    let want = b.freq_response(w) * a.freq_response(w);
    assert!((ab.freq_response(w) - want).norm() < 1e-14);
    assert!(matches!(
        series(&b, &b),
        Err(LinearError::DimensionMismatch(_))
    ));
}

#[test]
fn append_is_block_diagonal() {
    let g1 = tf(&[1.0], &[1.0, 1.0]);
    let g2 = tf(&[3.0], &[1.0, 2.0]);
    let ap = append(&g1, &g2).unwrap();
    let g = ap.freq_response(1.0);
    assert!((g[(0, 0)] - c(1.0, 0.0) / c(1.0, 1.0)).norm() < 1e-15);
    assert!((g[(1, 1)] - c(3.0, 0.0) / c(2.0, 1.0)).norm() < 1e-15);
    assert_eq!(g[(0, 1)], c(0.0, 0.0));
    assert_eq!(g[(1, 0)], c(0.0, 0.0));
}

#[test]
fn sample_times_must_match() {
    let g = tf(&[1.0], &[1.0, 1.0]);
    let d =
        StateSpace::new_discrete(g.a.clone(), g.b.clone(), g.c.clone(), g.d.clone(), 0.1).unwrap();
    let d2 =
        StateSpace::new_discrete(g.a.clone(), g.b.clone(), g.c.clone(), g.d.clone(), 0.2).unwrap();
    assert!(matches!(
        series(&g, &d),
        Err(LinearError::SampleTimeMismatch(_))
    ));
    assert!(matches!(
        parallel(&d, &d2),
        Err(LinearError::SampleTimeMismatch(_))
    ));
    // A stateless gain adopts the discrete sample time.
    let k = StateSpace::static_gain(DMatrix::from_element(1, 1, 2.0)).unwrap();
    assert_eq!(feedback(&d, &k, -1.0).unwrap().dt, Some(0.1));
}
