//! Both channels (v and omega) of the discrete PI inner loop against an independent Tustin
//! discretisation of K(s) = g (s + z)/s * p/(s + p), derived in this file by substituting
//! s = c (q - 1)/(q + 1), c = 2/T, into K(s) by hand:
//!
//! K(q) = g p [(c + z) q^2 + 2 z q + (z - c)] / (c [(c + p) q^2 - 2 c q + (c - p)]),
//!
//! i.e. the difference equation
//! u_k = [g p ((c + z) e_k + 2 z e_{k-1} + (z - c) e_{k-2}) + 2 c^2 u_{k-1} - c (c - p) u_{k-2}] / (c (c + p)).
//!
//! And D-I / D-II pinned to the paper's printed numbers (Section III): (g1 = 10.8, z1 = 12.5,
//! g2 = 10, z2 = 16.5) for D-I, (g1 = 10.8, z1 = 12.5, g2 = 8.5, z2 = 3.5) for D-II, and the
//! roll-off 100/(s + 100) on both.

use crate::support::pi as pi_common;

use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::robot::Robot;
use pi_common::{channel_output, errors};

/// The hand-derived Tustin difference equation above, from zero initial conditions.
fn tustin_by_hand(g: f64, z: f64, p: f64, dt: f64, e: &[f64]) -> Vec<f64> {
    let c = 2.0 / dt;
    let a0 = c * (c + p);
    let (mut e1, mut e2, mut u1, mut u2) = (0.0, 0.0, 0.0, 0.0);
    e.iter()
        .map(|&ek| {
            let u = (g * p * ((c + z) * ek + 2.0 * z * e1 + (z - c) * e2) + 2.0 * c * c * u1
                - c * (c - p) * u2)
                / a0;
            (e2, e1, u2, u1) = (e1, ek, u1, u);
            u
        })
        .collect()
}

fn check_channel(gains: PiGains, channel: usize, dt: f64) {
    let robot = Robot::table1();
    let mut k = PiController::new(&robot, gains, dt, Discretization::Tustin);
    let e = errors(3000);
    let out = channel_output(&mut k, channel, &e);
    let (g, z) = if channel == 0 {
        (gains.g1, gains.z1)
    } else {
        (gains.g2, gains.z2)
    };
    let want = tustin_by_hand(g, z, gains.rolloff, dt, &e);
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, (a, b)) in out.iter().zip(&want).enumerate() {
        assert!(
            (a - b).abs() <= 1e-9 * scale,
            "channel {channel} sample {i}: {a} vs {b}"
        );
    }
}

#[test]
fn v_channel_matches_hand_tustin_for_both_designs() {
    for gains in [PiGains::D1, PiGains::D2] {
        for dt in [1e-3, 5e-3] {
            check_channel(gains, 0, dt);
        }
    }
}

#[test]
fn omega_channel_matches_hand_tustin_for_both_designs() {
    // Catches a g2 scaled by 1.5 in the discrete omega channel.
    for gains in [PiGains::D1, PiGains::D2] {
        for dt in [1e-3, 5e-3] {
            check_channel(gains, 1, dt);
        }
    }
}

#[test]
fn hand_tustin_has_the_continuous_dc_behaviour() {
    // Sanity of the reference itself: a unit step error makes K ramp at g z per second (the
    // integral action of g (s + z)/s) once the roll-off has settled (after ~10/p).
    let (g, z, p, dt) = (2.0, 3.0, 100.0, 1e-3);
    let u = tustin_by_hand(g, z, p, dt, &vec![1.0; 2001]);
    let slope = (u[2000] - u[1000]) / 1.0;
    assert!((slope - g * z).abs() < 1e-6 * g * z, "slope {slope}");
    // u(t) = g + g z t - g z/p (the roll-off's lag on the ramp) for t >> 1/p. The trapezoidal
    // rule integrates a step applied at k = 0 as if from t = -T/2 (it averages e_0 with the zero
    // before it only once), so at sample k the ramp is g z (k T + T/2). Tustin keeps the first
    // two derivatives of K at s = 0 (2/T tanh(sT/2) = s + O(s^3)), so the lag -g z/p is exact.
    let want = g + g * z * (2.0 + dt / 2.0) - g * z / p;
    assert!((u[2000] - want).abs() < 1e-9, "{} vs {want}", u[2000]);
}

#[test]
fn designs_are_the_papers_printed_gains() {
    // Section III of the paper, printed values.
    let d1 = PiGains::D1;
    let d2 = PiGains::D2;
    assert_eq!((d1.g1, d1.z1, d1.g2, d1.z2), (10.8, 12.5, 10.0, 16.5));
    assert_eq!((d2.g1, d2.z1, d2.g2, d2.z2), (10.8, 12.5, 8.5, 3.5));
    // "A roll-off term 100/(s + 100) separately added to the PI controllers".
    assert_eq!(d1.rolloff, 100.0);
    assert_eq!(d2.rolloff, 100.0);
    // A scene that names no roll-off gets the paper's.
    let parsed: PiGains = ron::from_str("(g1: 1.0, z1: 2.0, g2: 3.0, z2: 4.0)").unwrap();
    assert_eq!(parsed.rolloff, 100.0);
}

#[test]
fn table2_is_the_papers_printed_table() {
    use diffdrive::control::PaperTable2;
    // Table II of the paper, row by row (peaks S_e, S_c, T_e, T_c, KS_e, PS_c; then v_ts,
    // omega_ts, v_tr, omega_tr, B_v, B_omega), and the overshoots from the text below it
    // ("16.97% overshoot for both designs", "4.19% and 17% ... for D-I and D-II").
    for (t, name, peaks, times, overshoots) in [
        (
            PaperTable2::D1,
            "D-I",
            [1.65, 1.65, 1.47, 1.49, 26.49, -21.96],
            [0.87, 0.18, 0.16, 0.051, 9.02, 18.26],
            [16.97, 4.19],
        ),
        (
            PaperTable2::D2,
            "D-II",
            [1.68, 1.66, 2.01, 1.65, 26.51, -17.74],
            [0.87, 0.65, 0.16, 0.053, 9.05, 19.05],
            [16.97, 17.0],
        ),
    ] {
        assert_eq!(t.design, name);
        assert_eq!(
            [t.s_e, t.s_c, t.t_e, t.t_c, t.ks_e_db, t.ps_c_db],
            peaks,
            "{name}"
        );
        assert_eq!(
            [t.v_ts, t.omega_ts, t.v_tr, t.omega_tr, t.b_v, t.b_omega],
            times,
            "{name}"
        );
        assert_eq!([t.v_overshoot, t.omega_overshoot], overshoots, "{name}");
    }
}

#[test]
fn guideline_bandwidths_only_for_the_papers_designs() {
    use diffdrive::study::run::paper_bandwidths;
    // Table II: B_v, B_omega = 9.02, 18.26 (D-I) and 9.05, 19.05 (D-II) rad/s.
    assert_eq!(paper_bandwidths(PiGains::D1), Some((9.02, 18.26)));
    assert_eq!(paper_bandwidths(PiGains::D2), Some((9.05, 19.05)));
    let other = PiGains {
        g2: 9.0,
        ..PiGains::D1
    };
    assert_eq!(paper_bandwidths(other), None);
}
