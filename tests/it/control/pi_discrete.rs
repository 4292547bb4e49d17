//! The discrete PI inner loop equals an independent discretisation of K(s) = g (s + z)/s *
//! p/(s + p) (our transfer-function -> state-space -> c2d path) sample for sample, for Tustin and
//! ZOH and both channels, when the supply does not clamp; and when it clamps, the integrators
//! stop winding up.
//! (Regression: a floating-point round trip once made the anti-windup skip integration at random.)

use crate::support::pi as pi_common;

use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::linear::{c2d, lsim, C2dMethod, TransferFunction};
use diffdrive::robot::Robot;
use nalgebra::DVector;
use pi_common::{channel_output, errors};

#[test]
fn discrete_pi_matches_an_independent_discretisation() {
    let dt = 1e-3;
    let g = PiGains::D2;
    for (method, c2d_method) in [
        (Discretization::Tustin, C2dMethod::Tustin { prewarp: None }),
        (Discretization::Zoh, C2dMethod::Zoh),
    ] {
        // Channel 0 (v -> e_bar) with the omega error zero, then channel 1 (omega -> delta_e)
        // with the v error zero: the other channel's output stays 0.
        for channel in 0..2 {
            let robot = Robot::table1();
            let mut k = PiController::new(&robot, g, dt, method);
            let e = errors(3000);
            let out = channel_output(&mut k, channel, &e);
            let (gain, zero) = g.channel(channel);
            let p = g.rolloff;
            let tf =
                TransferFunction::new(vec![gain * p, gain * p * zero], vec![1.0, p, 0.0]).unwrap();
            let sys = c2d(&tf.to_ss().unwrap(), dt, c2d_method).unwrap();
            let u: Vec<DVector<f64>> = e.iter().map(|&x| DVector::from_element(1, x)).collect();
            let sim = lsim(&sys, &u, &DVector::zeros(sys.nstates())).unwrap();
            let scale = out.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (i, (a, b)) in out.iter().zip(&sim.y).enumerate() {
                assert!(
                    (a - b[0]).abs() <= 1e-9 * scale,
                    "{method:?} channel {channel} sample {i}: {a} vs {}",
                    b[0]
                );
            }
        }
    }
}

#[test]
fn clamped_output_does_not_wind_up() {
    let mut robot = Robot::table1();
    robot.motor.supply_voltage = Some(12.0);
    // Both realisations: Tustin's feedthrough alone would let the output leave the limit when
    // the error reverses; ZOH has none, so there only the integrator's own unwinding can.
    for method in [Discretization::Tustin, Discretization::Zoh] {
        let mut k = PiController::new(&robot, PiGains::D1, 1e-3, method);
        // A large persistent error saturates the output for 2 s ...
        for _ in 0..2000 {
            let (er, _) = k.voltages(0.0, 0.0, 5.0, 0.0);
            assert!(er <= 12.0);
        }
        assert!(k.saturated, "{method:?}");
        // ... and once the error reverses, the output leaves the limit at once instead of
        // unwinding an integrator charged for 2 s.
        let mut left = false;
        for _ in 0..21 {
            let (er, _) = k.voltages(0.0, 0.0, -0.5, 0.0);
            left |= er < 12.0;
        }
        assert!(
            left,
            "{method:?}: the output stayed clamped: integrator wound up"
        );
    }
}
