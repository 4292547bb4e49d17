//! The discrete PI inner loop as a controller object: gain validation, the bumpless preload,
//! the error's sign on both sides (command and measurement), the supply clamp when only one
//! wheel reaches it, and the conditional-integration anti-windup holding a clamped channel's
//! state. Each expectation is a closed form written out beside it.

use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::robot::Robot;

const METHODS: [Discretization; 2] = [Discretization::Tustin, Discretization::Zoh];

/// Sets one field of the gains.
type Setter = fn(&mut PiGains, f64);

#[test]
fn validation_names_each_bad_gain_and_only_it() {
    assert!(PiGains::D1.validate().is_empty());
    assert!(PiGains::D2.validate().is_empty());
    // The smallest positive value is admitted: the rule is "finite and > 0".
    let setters: [(&str, Setter); 5] = [
        ("g1", |g, v| g.g1 = v),
        ("z1", |g, v| g.z1 = v),
        ("g2", |g, v| g.g2 = v),
        ("z2", |g, v| g.z2 = v),
        ("rolloff", |g, v| g.rolloff = v),
    ];
    for (name, set) in setters {
        let mut tiny = PiGains::D1;
        set(&mut tiny, f64::MIN_POSITIVE);
        assert!(tiny.validate().is_empty(), "{name} = MIN_POSITIVE refused");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut g = PiGains::D1;
            set(&mut g, bad);
            let found = g.validate();
            assert_eq!(found.len(), 1, "{name} = {bad}: {found:?}");
            assert_eq!(found[0].0, name, "{name} = {bad}: {found:?}");
            assert!(
                found[0].1.contains("finite and positive"),
                "{name} = {bad}: {}",
                found[0].1
            );
        }
    }
}

#[test]
fn the_controller_reports_what_it_was_built_with() {
    let robot = Robot::table1();
    for method in METHODS {
        let k = PiController::new(&robot, PiGains::D2, 2.5e-3, method);
        assert_eq!(k.gains(), PiGains::D2);
        assert_eq!(k.dt(), 2.5e-3);
        assert_eq!(k.method(), method);
        assert!(!k.saturated);
    }
}

/// After `preload(e_bar, delta_e)` the controller outputs, at zero error, the voltages
/// M (e_bar, delta_e) = (e_bar + delta_e/2, e_bar - delta_e/2) on every sample: the states
/// sit on the integrator's eigenvector, which A_d leaves in place (eigenvalue 1).
#[test]
fn preload_holds_the_requested_voltages_at_zero_error() {
    let robot = Robot::table1();
    let (e_bar, delta_e) = (3.0, -1.5);
    let want = (e_bar + 0.5 * delta_e, e_bar - 0.5 * delta_e);
    for gains in [PiGains::D1, PiGains::D2] {
        for method in METHODS {
            let mut k = PiController::new(&robot, gains, 1e-3, method);
            k.preload(e_bar, delta_e);
            for i in 0..2000 {
                // Measurement equals command: zero error on both channels.
                let (er, el) = k.voltages(0.7, -0.4, 0.7, -0.4);
                assert!(
                    (er - want.0).abs() < 1e-9 && (el - want.1).abs() < 1e-9,
                    "{gains:?} {method:?} sample {i}: ({er}, {el}) vs {want:?}"
                );
            }
        }
    }
}

/// The error is command minus measurement on both channels: a measurement of +x gives the same
/// voltages as a command of -x, sample for sample (K is linear and starts at rest).
#[test]
fn the_measurement_enters_with_the_opposite_sign_of_the_command() {
    let robot = Robot::table1();
    for method in METHODS {
        let mut by_command = PiController::new(&robot, PiGains::D1, 1e-3, method);
        let mut by_measurement = PiController::new(&robot, PiGains::D1, 1e-3, method);
        for i in 0..500 {
            let (v, w) = (
                0.3 * (i as f64 * 0.01).sin(),
                0.8 * (i as f64 * 0.023).cos(),
            );
            let a = by_command.voltages(0.0, 0.0, -v, -w);
            let b = by_measurement.voltages(v, w, 0.0, 0.0);
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "{method:?} sample {i}: {a:?} vs {b:?}"
            );
            // From the second sample on (ZOH has no feedthrough) both channels are driven.
            assert!(i < 2 || (a.0 != 0.0 && a.0 != -a.1), "sample {i}: {a:?}");
        }
    }
}

/// With a 12 V supply, a preloaded e_bar = 10 V and delta_e = 6 V asks for e_r = 13 V and
/// e_l = 7 V: only e_r clamps, to 12 V, and the controller reports the clamp.
#[test]
fn one_clamped_wheel_is_a_saturated_output() {
    let mut robot = Robot::table1();
    robot.motor.supply_voltage = Some(12.0);
    for method in METHODS {
        let mut k = PiController::new(&robot, PiGains::D1, 1e-3, method);
        k.preload(10.0, 6.0);
        let (er, el) = k.voltages(0.0, 0.0, 0.0, 0.0);
        assert_eq!(er, 12.0, "{method:?}");
        assert!((el - 7.0).abs() < 1e-9, "{method:?}: e_l = {el}");
        assert!(k.saturated, "{method:?}: e_r was clamped");
        // Mirrored: only e_l clamps, at -12 V.
        k.preload(-10.0, 6.0);
        let (er, el) = k.voltages(0.0, 0.0, 0.0, 0.0);
        assert_eq!(el, -12.0, "{method:?}");
        assert!((er + 7.0).abs() < 1e-9, "{method:?}: e_r = {er}");
        assert!(k.saturated, "{method:?}: e_l was clamped");
        // Inside the limits: not saturated.
        k.preload(5.0, 2.0);
        k.voltages(0.0, 0.0, 0.0, 0.0);
        assert!(!k.saturated, "{method:?}");
    }
}

/// Conditional integration: while the supply clamps the output and the error pushes it further
/// out, the clamped channel's state does not move. Two controllers held at the limit by the same
/// error for 1 s and for 2 s therefore return, once the error drops to zero, exactly the same
/// voltages; an integrator that kept winding would give the longer run a larger output.
#[test]
fn a_clamped_channel_holds_its_state_while_the_error_pushes_outwards() {
    let mut robot = Robot::table1();
    robot.motor.supply_voltage = Some(12.0);
    for method in METHODS {
        for (channel, err) in [(0, 5.0), (0, -5.0), (1, 20.0), (1, -20.0)] {
            let cmd = |e: f64| if channel == 0 { (e, 0.0) } else { (0.0, e) };
            let after = |n: usize| {
                let mut k = PiController::new(&robot, PiGains::D1, 1e-3, method);
                let (vc, wc) = cmd(err);
                for _ in 0..n {
                    k.voltages(0.0, 0.0, vc, wc);
                }
                assert!(k.saturated, "{method:?} channel {channel}: never clamped");
                // Zero error from here on: the output is C x with the held state (Tustin's
                // D e term vanishes). Take it over a few samples.
                (0..5)
                    .map(|_| k.voltages(0.0, 0.0, 0.0, 0.0))
                    .collect::<Vec<_>>()
            };
            let (short, long) = (after(1000), after(2000));
            assert_eq!(short, long, "{method:?} channel {channel} error {err}");
        }
    }
}

/// The rule is applied in the (e_bar, delta_e) coordinates of the two channels: a channel does
/// not integrate when its achieved value (from the clamped voltages) falls short of its demand
/// and its error pushes the demand further that way. With a 12 V supply and the controller
/// preloaded to (e_bar, delta_e), each case below has one wheel clamped and a constant error
/// that pushes that wheel further out; the output must then stay on its first sample (Tustin's
/// D_d e term is constant for a constant error; ZOH has none). An integrating channel would
/// move the free wheel by about g z e t, volts within the 0.5 s.
///
/// | preload (e_bar, delta_e) | demand (e_r, e_l) | achieved (e_bar, delta_e) | error pushing out |
/// |---|---|---|---|
/// | (0.2, 24) | (12.2, -11.8) | (0.1, 23.8) | v: +0.05 m/s |
/// | (-0.2, 24) | (11.8, -12.2) | (-0.1, 23.8) | v: -0.05 m/s |
/// | (6.5, 12) | (12.5, 0.5) | (6.25, 11.5) | omega: +0.2 rad/s |
/// | (-6.5, 12) | (-0.5, -12.5) | (-6.25, 11.5) | omega: +0.2 rad/s |
#[test]
fn a_channel_whose_error_pushes_a_clamped_wheel_further_out_holds_still() {
    let mut robot = Robot::table1();
    robot.motor.supply_voltage = Some(12.0);
    for method in METHODS {
        for (preload, (v_c, w_c), clamped) in [
            ((0.2, 24.0), (0.05, 0.0), 0),
            ((-0.2, 24.0), (-0.05, 0.0), 1),
            ((6.5, 12.0), (0.0, 0.2), 0),
            ((-6.5, 12.0), (0.0, 0.2), 1),
        ] {
            let label = format!("{method:?} preload {preload:?}");
            let mut k = PiController::new(&robot, PiGains::D1, 1e-3, method);
            k.preload(preload.0, preload.1);
            let first = k.voltages(0.0, 0.0, v_c, w_c);
            let limit = [12.0, -12.0][clamped];
            assert_eq!([first.0, first.1][clamped], limit, "{label}");
            assert!(k.saturated, "{label}");
            for i in 1..500 {
                let now = k.voltages(0.0, 0.0, v_c, w_c);
                assert!(
                    (now.0 - first.0).abs() < 1e-12 && (now.1 - first.1).abs() < 1e-12,
                    "{label} sample {i}: {now:?}, first {first:?}"
                );
            }
        }
    }
}
