//! The delay margin from the characteristic loci and the loop-at-a-time margins: closed forms
//! for SISO loops (continuous and discrete), 2x2 loops whose loci are known, the sampled inner
//! loop against its continuous-time counterpart, and a time-domain check on the LPV plant with
//! a delay line of whole inner samples.

use crate::support::bundled;

use diffdrive::control::inner_margins::{continuous_input_loop, sampled_input_loop};
use diffdrive::control::{Discretization, InnerMargins, PiController, PiGains};
use diffdrive::linear::loci::unit_crossings;
use diffdrive::linear::{
    delay_margin, eigenvalues, loop_at_a_time_margins, margins, DelayMargin, StateSpace,
};
use diffdrive::model::{voltages_from_average_difference, Pose};
use diffdrive::plant::{LpvModelPlant, Plant};
use nalgebra::{Complex, DMatrix};
use std::collections::VecDeque;
use std::f64::consts::{FRAC_PI_2, PI};
use std::process::Command;

/// Relative tolerance of the closed-form comparisons (the bisection stops at 1e-12).
const REL: f64 = 1e-8;

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= REL * want.abs().max(1e-12),
        "{what}: got {got}, want {want}"
    );
}

fn ss(a: &[f64], b: &[f64], c: &[f64], n: usize, m: usize, dt: Option<f64>) -> StateSpace {
    let a = DMatrix::from_row_slice(n, n, a);
    let b = DMatrix::from_row_slice(n, m, b);
    let c = DMatrix::from_row_slice(m, n, c);
    let d = DMatrix::zeros(m, m);
    match dt {
        None => StateSpace::new(a, b, c, d).unwrap(),
        Some(t) => StateSpace::new_discrete(a, b, c, d, t).unwrap(),
    }
}

/// k / s.
fn integrator(k: f64) -> StateSpace {
    ss(&[0.0], &[1.0], &[k], 1, 1, None)
}

/// k / (s + a).
fn lag(k: f64, a: f64) -> StateSpace {
    ss(&[-a], &[1.0], &[k], 1, 1, None)
}

fn finite(m: &DelayMargin) -> f64 {
    assert!(m.stable, "the closed loop must be stable");
    m.delay().expect("a finite delay margin")
}

#[test]
fn integrator_loop_has_crossover_k_and_margin_pi_over_2k() {
    // L(s) = k/s: |L(j w)| = k/w, so w_c = k; arg L = -pi/2, so the phase margin is pi/2 and
    // the delay that turns L(j k) onto -1 is pi/(2k).
    for k in [0.3, 5.0, 40.0] {
        let m = delay_margin(&integrator(k)).unwrap();
        let c = m.critical.unwrap();
        close(c.omega, k, "w_c");
        close(c.phase_margin, FRAC_PI_2, "phase margin");
        close(finite(&m), PI / (2.0 * k), "delay margin");
        // The SISO margins of the same loop agree (90 degrees at w = k).
        let s = margins(&integrator(k)).unwrap();
        close(s.phase_margin, 90.0, "margins' phase margin");
    }
}

#[test]
fn a_loop_already_delayed_keeps_the_rest_of_its_margin() {
    // L(s) = k/s e^{-s tau0}: the same crossing w_c = k, phase margin pi/2 - k tau0, so the
    // extra delay it tolerates is pi/(2k) - tau0 (the crossing finder on a closure).
    let (k, tau0) = (8.0, 0.05);
    let loci = |w: f64| vec![Complex::new(0.0, -k / w) * Complex::from_polar(1.0, -w * tau0)];
    let grid: Vec<f64> = (0..=4000)
        .map(|i| 10f64.powf(-2.0 + i as f64 * 1e-3))
        .collect();
    let c = unit_crossings(&loci, &grid);
    assert_eq!(c.len(), 1, "{c:?}");
    close(c[0].omega, k, "w_c");
    close(c[0].delay, PI / (2.0 * k) - tau0, "remaining delay margin");
}

#[test]
fn first_order_lag_loop_matches_its_closed_form() {
    // L(s) = k/(s + a), k > a: |L| = 1 at w_c = sqrt(k^2 - a^2), arg L = -atan(w_c/a), so
    // PM = pi - atan(w_c/a) and tau = PM / w_c.
    for (k, a) in [(10.0, 2.0), (3.0, 2.9), (100.0, 1.0)] {
        let wc = f64::sqrt(k * k - a * a);
        let pm = PI - (wc / a).atan();
        let m = delay_margin(&lag(k, a)).unwrap();
        let c = m.critical.unwrap();
        close(c.omega, wc, "w_c");
        close(c.phase_margin, pm, "phase margin");
        close(finite(&m), pm / wc, "delay margin");
    }
}

#[test]
fn no_crossing_is_an_infinite_margin_and_an_unstable_loop_has_none() {
    // k/(s + a) with k < a: |L| <= k/a < 1 everywhere, no locus reaches unit gain.
    let m = delay_margin(&lag(0.5, 2.0)).unwrap();
    assert!(
        m.stable && m.crossings.is_empty() && m.delay().is_none(),
        "{m:?}"
    );
    // k/(s - a) with k < a: the closed-loop pole a - k is in the right half-plane.
    let m = delay_margin(&ss(&[2.0], &[1.0], &[0.5], 1, 1, None)).unwrap();
    assert!(!m.stable && m.delay().is_none(), "{m:?}");
}

#[test]
fn crossings_above_the_real_axis_turn_the_long_way_round() {
    // L(s) = k s / ((s + a)(s + b)): |L|^2 = 1 where w^4 + (a^2 + b^2 - k^2) w^2 + a^2 b^2 = 0
    // (two roots w^2), with arg L = pi/2 - atan(w/a) - atan(w/b). At the low crossing arg L > 0:
    // a delay turns it clockwise by pi + arg L (more than pi), not pi - arg L.
    let (k, a, b) = (200.0, 1.0, 100.0);
    let sys = ss(
        &[0.0, 1.0, -a * b, -(a + b)],
        &[0.0, 1.0],
        &[0.0, k],
        2,
        1,
        None,
    );
    let p = a * a + b * b - k * k;
    let disc = (p * p - 4.0 * a * a * b * b).sqrt();
    let roots = [((-p - disc) / 2.0).sqrt(), ((-p + disc) / 2.0).sqrt()];
    let m = delay_margin(&sys).unwrap();
    assert_eq!(m.crossings.len(), 2, "{:?}", m.crossings);
    for (c, wc) in m.crossings.iter().zip(roots) {
        let arg = FRAC_PI_2 - (wc / a).atan() - (wc / b).atan();
        close(c.omega, wc, "w_c");
        close(c.phase_margin, PI + arg, "phase margin");
    }
    assert!(
        m.crossings[0].phase_margin > PI,
        "the low crossing is above the axis"
    );
    close(finite(&m), m.crossings[1].delay, "the smaller delay wins");
}

#[test]
fn discrete_integrator_loop_matches_its_closed_form_and_whole_sample_delays() {
    // L(z) = K/(z - 1) at z = e^{j w T}: |e^{j w T} - 1| = 2 sin(w T/2), so
    // w_c = (2/T) asin(K/2), and arg(e^{j w T} - 1) = pi/2 + w T/2 gives
    // PM = pi/2 - w_c T/2, tau = PM / w_c.
    let (gain, t) = (0.3, 0.01);
    let sys = ss(&[1.0], &[1.0], &[gain], 1, 1, Some(t));
    let wc = (2.0 / t) * (gain / 2.0).asin();
    let pm = FRAC_PI_2 - wc * t / 2.0;
    let m = delay_margin(&sys).unwrap();
    close(m.critical.unwrap().omega, wc, "w_c");
    close(finite(&m), pm / wc, "delay margin");
    // A delay of n samples closes the loop as z^n (z - 1) + K = 0: its companion matrix is
    // stable for n T below the margin and unstable above it.
    let margin_samples = finite(&m) / t;
    for n in 1..(2.0 * margin_samples) as usize {
        // Coefficients of z^{n+1} - z^n + K.
        let deg = n + 1;
        let mut comp = DMatrix::zeros(deg, deg);
        for i in 1..deg {
            comp[(i, i - 1)] = 1.0;
        }
        comp[(0, 0)] = 1.0; // -(-1)
        comp[(0, deg - 1)] = -gain;
        let stable = eigenvalues(&comp).unwrap().iter().all(|z| z.norm() < 1.0);
        assert_eq!(
            stable,
            (n as f64) < margin_samples,
            "n = {n}, margin = {margin_samples} samples"
        );
    }
}

/// diag(k1/s, k2/(s + a)) with every entry of its input and output maps optionally rotated:
/// L' = R L R^-1 (the same loci, other singular values and diagonal entries).
fn diagonal_loop(k1: f64, k2: f64, a: f64, rotate: bool) -> StateSpace {
    let mut sys = ss(
        &[0.0, 0.0, 0.0, -a],
        &[1.0, 0.0, 0.0, 1.0],
        &[k1, 0.0, 0.0, k2],
        2,
        2,
        None,
    );
    if rotate {
        let r = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, -0.5, 3.0]);
        let ri = r.clone().try_inverse().unwrap();
        sys.b = &sys.b * ri;
        sys.c = r * &sys.c;
    }
    sys
}

#[test]
fn diagonal_loop_margin_is_the_smaller_channel_margin_and_rotation_keeps_it() {
    // Channel 1: k1/s, tau1 = pi/(2 k1) at w = k1. Channel 2: k2/(s + a), tau2 = (pi -
    // atan(w2/a))/w2 at w2 = sqrt(k2^2 - a^2). With k1 = 5, k2 = 20, a = 10 the moduli swap order
    // between w = 1 (5 vs 1.99) and w = 10 (0.5 vs 1.41), so the search must follow the sorted
    // moduli, not a branch of the quadratic formula.
    let (k1, k2, a) = (5.0, 20.0, 10.0);
    let tau1 = PI / (2.0 * k1);
    let w2 = f64::sqrt(k2 * k2 - a * a);
    let tau2 = (PI - (w2 / a).atan()) / w2;
    for rotate in [false, true] {
        let m = delay_margin(&diagonal_loop(k1, k2, a, rotate)).unwrap();
        assert_eq!(m.crossings.len(), 2, "rotate {rotate}: {:?}", m.crossings);
        close(m.crossings[0].delay, tau1, "channel-1 crossing");
        close(m.crossings[1].delay, tau2, "channel-2 crossing");
        close(finite(&m), tau1.min(tau2), "delay margin");
    }
    // Unrotated, loop-at-a-time is the channels' own SISO margins (no coupling).
    let lat = loop_at_a_time_margins(&diagonal_loop(k1, k2, a, false)).unwrap();
    close(lat[0].phase_margin, 90.0, "channel-1 phase margin");
    close(lat[0].gain_crossover, k1, "channel-1 crossover");
    close(lat[1].gain_crossover, w2, "channel-2 crossover");
    close(
        lat[1].phase_margin,
        (PI - (w2 / a).atan()).to_degrees(),
        "channel-2 phase margin",
    );
}

/// The bundled robot and its paper design: p1 with D-I, p2 with D-II.
fn cases() -> [(&'static str, PiGains); 2] {
    [("p1", PiGains::D1), ("p2", PiGains::D2)]
}

const RATE_HZ: f64 = 1000.0;

/// The margins of bundled robot `name`'s inner loop with `gains` at RATE_HZ, Tustin.
fn bundled_margins(name: &str, gains: PiGains) -> InnerMargins {
    InnerMargins::new(
        &bundled::plant(name),
        &gains,
        RATE_HZ,
        Discretization::Tustin,
    )
    .unwrap()
}

#[test]
fn the_sampled_loop_loses_about_the_holds_half_sample() {
    // The zero-order hold behaves as a delay of T/2 well below Nyquist, and the Tustin PI
    // matches K(s) to O((w T)^2) there: the continuous-time loop's margin exceeds the sampled
    // one's by T/2, to a tenth of T at crossings near 70 rad/s (w T = 0.07).
    let t = 1.0 / RATE_HZ;
    for (name, gains) in cases() {
        let plant = bundled::plant(name);
        let m = InnerMargins::new(&plant, &gains, RATE_HZ, Discretization::Tustin).unwrap();
        let (disc, cont) = (finite(&m.discrete), finite(&m.continuous));
        assert!(
            (cont - disc - 0.5 * t).abs() < 0.1 * t,
            "{name}: continuous {cont} s, sampled {disc} s, difference {} T",
            (cont - disc) / t
        );
        close(m.discretization_delay(), 0.5 * t, "T/2");
        // Both loops are the same size: plant (4) and controller (4) states.
        assert_eq!(
            sampled_input_loop(&plant, &gains, t, m.method)
                .unwrap()
                .nstates(),
            8
        );
        assert_eq!(continuous_input_loop(&plant, &gains).unwrap().nstates(), 8);
    }
}

/// Largest |v - v_eq| + |omega - omega_eq| in each `window`-sample slice of the run of the
/// inner loop at RATE_HZ on the LPV plant held at (V_EQ, OMEGA_EQ), with `delay` samples between
/// the controller's voltages and the plant, after a 0.2 V pulse on e_r over the first 20 samples.
/// The delay is realised either by the test's own line or, when `scene_effect`, by the
/// product's `actuation_delay` effect (the plant wrapped by `with_effects`, the test's line
/// left empty).
fn delayed_run_by(
    name: &str,
    gains: PiGains,
    delay: usize,
    samples: usize,
    window: usize,
    scene_effect: bool,
) -> Vec<f64> {
    let robot = bundled::robot(name);
    let lin = bundled::lpv(name);
    let (x_eq, u_eq) = lin.equilibrium().unwrap();
    let t = 1.0 / RATE_HZ;
    // No re-linearisation during the run: the model stays the one at the operating point.
    let mut lpv = LpvModelPlant::new(robot.clone(), Pose::default(), 1e9);
    lpv.set_state(x_eq[0], x_eq[1], x_eq[2], x_eq[3]);
    let (mut plant, own_line): (Box<dyn Plant>, usize) = if scene_effect {
        let fx = diffdrive::plant::effects::EffectsSpec {
            actuation_delay: delay as f64 * t,
            ..Default::default()
        };
        (
            diffdrive::plant::effects::with_effects(Box::new(lpv), &robot, &fx, RATE_HZ, 1),
            0,
        )
    } else {
        (Box::new(lpv), delay)
    };
    let mut pi = PiController::new(&robot, gains, t, Discretization::Tustin);
    pi.preload(u_eq[0], u_eq[1]);
    let v_eq = voltages_from_average_difference(u_eq[0], u_eq[1]);
    let mut line: VecDeque<(f64, f64)> = std::iter::repeat_n(v_eq, own_line).collect();
    let mut peaks = Vec::new();
    let mut peak: f64 = 0.0;
    for k in 0..samples {
        let m = plant.measurement();
        let dev = (m.v - bundled::V_EQ).abs() + (m.omega - bundled::OMEGA_EQ).abs();
        peak = peak.max(if dev.is_finite() { dev } else { f64::INFINITY });
        if (k + 1) % window == 0 {
            peaks.push(peak);
            peak = 0.0;
        }
        let u = pi.voltages(m.v, m.omega, bundled::V_EQ, bundled::OMEGA_EQ);
        line.push_back(u);
        let (mut er, el) = line.pop_front().unwrap();
        if k < 20 {
            er += 0.2;
        }
        plant.step(er, el, t);
    }
    peaks
}

#[test]
fn the_lpv_loop_holds_at_three_quarters_of_the_margin_and_diverges_beyond_it() {
    held_and_lost(false);
}

#[test]
fn the_scene_actuation_delay_holds_and_loses_the_loop_at_the_same_delays() {
    held_and_lost(true);
}

/// The loop at 0.75 and 1.3 times the delay margin, the delay made by the test's own line or
/// by the product's actuation-delay effect.
fn held_and_lost(scene_effect: bool) {
    let t = 1.0 / RATE_HZ;
    // 4 s in 0.5 s windows.
    let (samples, window) = (4000, 500);
    for (name, gains) in cases() {
        let m = bundled_margins(name, gains);
        let tau = finite(&m.discrete);
        // Whole samples: at most 0.75 tau, at least 1.3 tau.
        let low = (0.75 * tau / t).floor() as usize;
        let high = (1.3 * tau / t).ceil() as usize;
        assert!(low >= 4, "{name}: the margin is only {} samples", tau / t);
        let held = delayed_run_by(name, gains, low, samples, window, scene_effect);
        let lost = delayed_run_by(name, gains, high, samples, window, scene_effect);
        eprintln!(
            "{name}: margin {tau} s = {} samples; {low} samples: window peaks {held:?}; {high} \
             samples: {lost:?}",
            tau / t
        );
        // Bounded and decaying: every late window below the pulse's window, the last far below.
        let first = held[0];
        assert!(
            held.iter().all(|p| *p <= first),
            "{name}, {low} samples: {held:?}"
        );
        assert!(
            held[held.len() - 1] < 0.01 * first,
            "{name}, {low} samples: {held:?}"
        );
        // Growing envelope: every window above the one before from the second on, the last
        // far above the first.
        assert!(
            lost.windows(2).skip(1).all(|w| w[1] > w[0]),
            "{name}, {high} samples: {lost:?}"
        );
        assert!(
            lost[lost.len() - 1] > 100.0 * lost[0],
            "{name}, {high} samples: {lost:?}"
        );
    }
}

fn inner_json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(String::from_utf8(out.stdout).unwrap().trim()).unwrap()
}

fn robot_path(name: &str) -> String {
    format!("{}/scenes/robots/{name}.ron", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn inner_json_reports_the_margins_of_the_sampled_loop() {
    for (name, gains, design) in [("p1", PiGains::D1, "d1"), ("p2", PiGains::D2, "d2")] {
        let v = inner_json(&["inner", &robot_path(name), "--design", design, "--json"]);
        let m = bundled_margins(name, gains);
        assert_eq!(v["delay_margin_status"], "finite");
        close(
            v["delay_margin_s"].as_f64().unwrap(),
            finite(&m.discrete),
            "delay_margin_s",
        );
        close(
            v["delay_margin_continuous_s"].as_f64().unwrap(),
            finite(&m.continuous),
            "continuous",
        );
        assert_eq!(v["discretization_delay_s"].as_f64(), Some(0.5 / RATE_HZ));
        let ch = v["channel_margins"].as_array().unwrap();
        assert_eq!(ch.len(), 2);
        for (c, want) in ch.iter().zip(["v", "omega"]) {
            assert_eq!(c["channel"], want);
            for key in ["gain_margin_db", "phase_margin_deg", "crossover_rad_s"] {
                assert!(c[key].as_f64().unwrap() > 0.0, "{name} {want} {key}: {c}");
            }
        }
    }
    // A slower loop has a smaller margin (a larger hold delay).
    let slow = inner_json(&[
        "inner",
        &robot_path("p1"),
        "--design",
        "d1",
        "--inner-rate",
        "200",
        "--json",
    ]);
    let fast = inner_json(&["inner", &robot_path("p1"), "--design", "d1", "--json"]);
    assert!(slow["delay_margin_s"].as_f64() < fast["delay_margin_s"].as_f64());
}

#[test]
fn bad_sampling_flags_exit_2() {
    for (flag, value, needle) in [
        ("--inner-rate", "0", "--inner-rate"),
        ("--inner-rate", "nan", "--inner-rate"),
        ("--inner-rate", "-5", "--inner-rate"),
        ("--discretization", "euler", "--discretization"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
            .args(["inner", &robot_path("p1"), flag, value])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{err}");
    }
}

#[test]
fn text_output_has_the_delay_margin_line() {
    let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(["inner", &robot_path("p1"), "--design", "d1"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("delay margin (common delay of both voltages): "),
        "{text}"
    );
    assert_eq!(
        text.matches("loop-at-a-time margins, input").count(),
        2,
        "{text}"
    );
}

/// The sampled loop with a delay line of `n` inner samples between the controller and the
/// plant, as one discrete state matrix on (x_p, x_k, u[k-1], ..., u[k-n]) (r = 0):
/// u = C_k x_k - D_k C_p x_p; x_p+ = A_p x_p + B_p u[k-n] (u itself for n = 0);
/// x_k+ = A_k x_k - B_k C_p x_p; u[k-1]+ = u, u[k-i]+ = u[k-i+1].
fn delayed_loop_matrix(name: &str, gains: PiGains, n: usize) -> DMatrix<f64> {
    let t = 1.0 / RATE_HZ;
    let p = diffdrive::linear::c2d(&bundled::plant(name), t, diffdrive::linear::C2dMethod::Zoh)
        .unwrap();
    let k = gains.discrete_state_space(t, Discretization::Tustin);
    let size = 8 + 2 * n;
    let mut a = DMatrix::zeros(size, size);
    // u as a row block over (x_p, x_k).
    let mut u = DMatrix::zeros(2, size);
    u.view_mut((0, 0), (2, 4)).copy_from(&(-(&k.d * &p.c)));
    u.view_mut((0, 4), (2, 4)).copy_from(&k.c);
    a.view_mut((0, 0), (4, 4)).copy_from(&p.a);
    if n == 0 {
        let bu = &p.b * &u;
        let top = a.view((0, 0), (4, size)).into_owned() + bu;
        a.view_mut((0, 0), (4, size)).copy_from(&top);
    } else {
        a.view_mut((0, 8 + 2 * (n - 1)), (4, 2)).copy_from(&p.b);
        a.view_mut((8, 0), (2, size)).copy_from(&u);
        for i in 1..n {
            a.view_mut((8 + 2 * i, 8 + 2 * (i - 1)), (2, 2))
                .copy_from(&DMatrix::identity(2, 2));
        }
    }
    a.view_mut((4, 0), (4, 4)).copy_from(&(-(&k.b * &p.c)));
    a.view_mut((4, 4), (4, 4)).copy_from(&k.a);
    a
}

#[test]
fn whole_sample_delays_change_stability_at_the_margin() {
    // A delay of n samples is exactly z^-n on the sampled loop, so the loop must be stable for
    // n T below the margin and unstable above it: floor(tau/T) samples stable, ceil unstable.
    let t = 1.0 / RATE_HZ;
    for (name, gains) in cases() {
        let m = bundled_margins(name, gains);
        let samples = finite(&m.discrete) / t;
        let radius = |n: usize| {
            eigenvalues(&delayed_loop_matrix(name, gains, n))
                .unwrap()
                .iter()
                .map(|z| z.norm())
                .fold(0.0, f64::max)
        };
        for n in [0, samples.floor() as usize] {
            assert!(
                radius(n) < 1.0,
                "{name}: {n} samples of {samples}: {}",
                radius(n)
            );
        }
        let n = samples.ceil() as usize;
        assert!(
            radius(n) > 1.0,
            "{name}: {n} samples of {samples}: {}",
            radius(n)
        );
    }
}
