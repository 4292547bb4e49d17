//! Checks the H-infinity and L-infinity norms (value and peak frequency) against closed forms,
//! the reference sheet, and dense frequency sweeps.

use approx::assert_relative_eq;
use diffdrive::linear::{
    append, c2d, hinf_norm, linf_norm, logspace, sigma, C2dMethod, LinearError, StateSpace,
    TransferFunction,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn ss(a: &[f64], b: &[f64], c: &[f64], d: &[f64], n: usize, m: usize, p: usize) -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(n, n, a),
        DMatrix::from_row_slice(n, m, b),
        DMatrix::from_row_slice(p, n, c),
        DMatrix::from_row_slice(p, m, d),
    )
    .unwrap()
}

#[test]
fn second_order_resonance() {
    // ss([0 1; -1 -1], [0; 1], [1 0], 0) = 1/(s^2+s+1): closed form
    // |G|^2 = 1/((1-w^2)^2 + w^2), peak 2/sqrt(3) at w = 1/sqrt(2) (reference sheet).
    let sys = ss(
        &[0.0, 1.0, -1.0, -1.0],
        &[0.0, 1.0],
        &[1.0, 0.0],
        &[0.0],
        2,
        1,
        1,
    );
    let h = hinf_norm(&sys).unwrap();
    assert_relative_eq!(h.gamma, 1.154_700_538_379_251_7, max_relative = 1e-9);
    assert_relative_eq!(
        h.omega,
        std::f64::consts::FRAC_1_SQRT_2,
        max_relative = 1e-4
    );
}

#[test]
fn peak_at_dc_with_feedthrough() {
    // ss(-1, 1, 1, 1) = (s+2)/(s+1): |G| decreases from 2 (w = 0) to 1 (reference sheet).
    let sys = ss(&[-1.0], &[1.0], &[1.0], &[1.0], 1, 1, 1);
    let h = hinf_norm(&sys).unwrap();
    assert_relative_eq!(h.gamma, 2.0, max_relative = 1e-9);
    assert_eq!(h.omega, 0.0);
}

#[test]
fn peak_at_infinity() {
    // (s+1)/(s+2) = 1 - 1/(s+2): |G| rises from 0.5 to 1 as w -> infinity (closed form).
    let sys = ss(&[-2.0], &[1.0], &[-1.0], &[1.0], 1, 1, 1);
    let h = hinf_norm(&sys).unwrap();
    assert_relative_eq!(h.gamma, 1.0, max_relative = 1e-9);
    assert!(h.omega.is_infinite());
}

#[test]
fn unstable_system_has_infinite_hinf_but_finite_linf() {
    // 1/(s-1): unstable, so H-inf is infinite; |G(jw)| = 1/sqrt(1+w^2), L-inf 1 at w = 0
    // (reference sheet).
    let sys = ss(&[1.0], &[1.0], &[1.0], &[0.0], 1, 1, 1);
    assert!(matches!(hinf_norm(&sys), Err(LinearError::Unstable(_))));
    let l = linf_norm(&sys).unwrap();
    assert_relative_eq!(l.gamma, 1.0, max_relative = 1e-9);
    assert_eq!(l.omega, 0.0);
}

#[test]
fn imaginary_axis_pole_is_reported() {
    // 1/s has an unbounded gain at w = 0.
    let sys = ss(&[0.0], &[1.0], &[1.0], &[0.0], 1, 1, 1);
    assert!(matches!(
        linf_norm(&sys),
        Err(LinearError::PoleOnBoundary(_))
    ));
    assert!(matches!(hinf_norm(&sys), Err(LinearError::Unstable(_))));
}

#[test]
fn static_gain_and_zero_system() {
    // A pure gain: the norm is its largest singular value; diag(3, -5) -> 5.
    let g = StateSpace::static_gain(DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, -5.0])).unwrap();
    assert_relative_eq!(hinf_norm(&g).unwrap().gamma, 5.0, max_relative = 1e-12);
    // C = 0, D = 0: zero transfer function.
    let z = ss(&[-1.0], &[1.0], &[0.0], &[0.0], 1, 1, 1);
    assert_eq!(hinf_norm(&z).unwrap().gamma, 0.0);
}

#[test]
fn lightly_damped_resonance() {
    // w0^2/(s^2 + 2 zeta w0 s + w0^2) with zeta = 0.01, w0 = 10: closed-form peak
    // 1/(2 zeta sqrt(1-zeta^2)) at w0 sqrt(1 - 2 zeta^2).
    let (z, w0) = (0.01f64, 10.0f64);
    let tf = TransferFunction::new(vec![w0 * w0], vec![1.0, 2.0 * z * w0, w0 * w0]).unwrap();
    let h = hinf_norm(&tf.to_ss().unwrap()).unwrap();
    assert_relative_eq!(
        h.gamma,
        1.0 / (2.0 * z * (1.0 - z * z).sqrt()),
        max_relative = 1e-8
    );
    assert_relative_eq!(
        h.omega,
        w0 * (1.0 - 2.0 * z * z).sqrt(),
        max_relative = 1e-6
    );
}

#[test]
fn mimo_diagonal_is_the_max_of_its_channels() {
    // append(1/(s^2+s+1), 3/(s+1), 2/(s^2+0.2s+1)): channel peaks 2/sqrt(3), 3 (at DC) and
    // 1/(zeta sqrt(1-zeta^2)) with zeta = 0.1 (closed form, = 10.0503781525921).
    let g1 = TransferFunction::new(vec![1.0], vec![1.0, 1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let g2 = TransferFunction::new(vec![3.0], vec![1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let g3 = TransferFunction::new(vec![2.0], vec![1.0, 0.2, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let sys = append(&append(&g1, &g2).unwrap(), &g3).unwrap();
    let zeta: f64 = 0.1;
    let want = 1.0 / (zeta * (1.0 - zeta * zeta).sqrt());
    let h = hinf_norm(&sys).unwrap();
    assert_relative_eq!(h.gamma, want, max_relative = 1e-8);
    assert_relative_eq!(
        h.omega,
        (1.0 - 2.0 * zeta * zeta).sqrt(),
        max_relative = 1e-5
    );
}

/// A random stable system: A = -(S S^T + 0.1 I) + (K - K^T) has A + A^T < 0, hence is stable.
fn random_stable(rng: &mut ChaCha8Rng, n: usize, m: usize, p: usize) -> StateSpace {
    let mut r = |rows, cols| DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0));
    let s = r(n, n);
    let k = r(n, n) * 3.0;
    let a = -(&s * s.transpose()) * 0.5 - DMatrix::identity(n, n) * 0.05 + (&k - k.transpose());
    StateSpace::new(a, r(n, m), r(p, n), r(p, m) * 0.3).unwrap()
}

/// Peak of sigma_max over a dense log grid, refined around the best sample.
fn sweep_peak(sys: &StateSpace) -> (f64, f64) {
    let w = logspace(-3.0, 3.0, 30_000);
    let s = sigma(sys, &w);
    let (mut k, mut best) = (0, 0.0);
    for (i, sv) in s.iter().enumerate() {
        if sv[0] > best {
            best = sv[0];
            k = i;
        }
    }
    let lo = w[k.saturating_sub(1)];
    let hi = w[(k + 1).min(w.len() - 1)];
    let fine: Vec<f64> = (0..=2000)
        .map(|i| lo + (hi - lo) * i as f64 / 2000.0)
        .collect();
    let mut wbest = w[k];
    for (wf, sv) in fine.iter().zip(sigma(sys, &fine)) {
        if sv[0] > best {
            best = sv[0];
            wbest = *wf;
        }
    }
    (best, wbest)
}

#[test]
fn random_mimo_system_matches_a_dense_sweep() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for _ in 0..5 {
        let sys = random_stable(&mut rng, 8, 3, 2);
        let h = hinf_norm(&sys).unwrap();
        let (peak, _) = sweep_peak(&sys);
        // A sweep only samples, so it can never exceed the true norm...
        assert!(
            peak <= h.gamma * (1.0 + 1e-9),
            "sweep {peak} > norm {}",
            h.gamma
        );
        // ...and a dense one gets close to it.
        assert!(
            peak >= h.gamma * (1.0 - 1e-3),
            "sweep {peak} << norm {}",
            h.gamma
        );
        // The reported frequency really attains the norm.
        let at = sigma(&sys, &[h.omega])[0][0];
        assert_relative_eq!(at, h.gamma, max_relative = 1e-9);
    }
}

#[test]
fn discrete_first_order() {
    // 1/(z - 0.5), dt = 1: |G(e^jw)| = 1/|e^jw - 0.5| is largest at w = 0: 2 (reference sheet).
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 0.0),
        1.0,
    )
    .unwrap();
    let h = hinf_norm(&sys).unwrap();
    assert_relative_eq!(h.gamma, 2.0, max_relative = 1e-9);
    assert!(h.omega.abs() < 1e-6);
    // 1/(z + 0.5): peak 2 at the Nyquist frequency pi/dt.
    let sys2 = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, -0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 0.0),
        0.1,
    )
    .unwrap();
    let h2 = hinf_norm(&sys2).unwrap();
    assert_relative_eq!(h2.gamma, 2.0, max_relative = 1e-9);
    assert_relative_eq!(h2.omega, std::f64::consts::PI / 0.1, max_relative = 1e-6);
    // Unstable discrete system.
    let sys3 = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 1.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 0.0),
        0.1,
    )
    .unwrap();
    assert!(matches!(hinf_norm(&sys3), Err(LinearError::Unstable(_))));
    // L-inf of 1/(z - 1.5): |e^jw - 1.5| is smallest at w = 0, so the peak is 1/0.5 = 2.
    let l = linf_norm(&sys3).unwrap();
    assert_relative_eq!(l.gamma, 2.0, max_relative = 1e-9);
}

#[test]
fn discrete_resonance_matches_a_dense_sweep() {
    // ZOH discretisation of the lightly damped resonance; the discrete norm must match a
    // dense sweep on [0, pi/dt] (independent evaluation of G(e^{jwT})).
    let (z, w0) = (0.05f64, 3.0f64);
    let tf = TransferFunction::new(vec![w0 * w0], vec![1.0, 2.0 * z * w0, w0 * w0]).unwrap();
    let dt = 0.2;
    let dsys = c2d(&tf.to_ss().unwrap(), dt, C2dMethod::Zoh).unwrap();
    let h = hinf_norm(&dsys).unwrap();
    let w: Vec<f64> = (0..=200_000)
        .map(|k| std::f64::consts::PI / dt * k as f64 / 200_000.0)
        .collect();
    let peak = sigma(&dsys, &w).iter().map(|s| s[0]).fold(0.0, f64::max);
    assert!(peak <= h.gamma * (1.0 + 1e-9));
    assert!(peak >= h.gamma * (1.0 - 1e-6), "{peak} vs {}", h.gamma);
    assert_relative_eq!(sigma(&dsys, &[h.omega])[0][0], h.gamma, max_relative = 1e-9);
}
