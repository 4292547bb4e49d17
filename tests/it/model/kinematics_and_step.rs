//! Guarantee: the model layer's kinematics, nonlinear state and Runge–Kutta step, and the
//! plant admissibility checks, agree with closed forms and independent computations: the
//! unicycle right-hand side and the input Jacobian of its Euler form by hand; one `rk4_step`
//! against 10^5 explicit Euler steps of the same right-hand side (an independent integrator
//! written here) and its local error shrinking as h^5 (32 times per halving: the classical
//! fourth-order method); the admissibility limits at and past their documented values.

use diffdrive::model::{
    average_difference_from_voltages, check_plant, nonlinear_rhs, rk4_step, unicycle_rhs,
    voltages_from_average_difference, LpvKinematics, LpvPlant, NonlinearState, Pose,
};
use diffdrive::robot::Robot;
use nalgebra::{Matrix4, Matrix4x2};

#[test]
fn unicycle_rhs_is_v_cos_v_sin_omega() {
    // x' = v cos(theta), y' = v sin(theta), theta' = omega (module doc), by hand.
    let p = Pose {
        x: 3.0,
        y: -1.0,
        theta: 0.7,
    };
    let r = unicycle_rhs(&p, 2.0, -0.3);
    assert!((r.x - 2.0 * 0.7f64.cos()).abs() < 1e-15, "{r:?}");
    assert!((r.y - 2.0 * 0.7f64.sin()).abs() < 1e-15, "{r:?}");
    assert_eq!(r.theta, -0.3);
}

#[test]
fn input_jacobian_is_the_euler_unicycle_derivative_in_v_and_omega() {
    // The Euler step x + dt (v cos theta_r, v sin theta_r, omega) is linear in (v, omega), so its
    // Jacobian is exactly [[c dt, s dt, 0], [0, 0, dt]] (rows v, omega; columns x, y, theta).
    let dt = 1.0 / 15.0;
    for (theta_r, v_r) in [(0.3, 2.0), (-2.5, 1.1)] {
        let j = LpvKinematics::new(theta_r, v_r, dt).input_jacobian_t();
        let (s, c) = f64::sin_cos(theta_r);
        let hand = [[c * dt, s * dt, 0.0], [0.0, 0.0, dt]];
        for (row, want) in hand.iter().enumerate() {
            for (col, &w) in want.iter().enumerate() {
                assert!((j[(row, col)] - w).abs() < 1e-15, "[{row}][{col}]");
            }
        }
    }
}

fn state() -> NonlinearState {
    NonlinearState {
        v: 1.0,
        omega: 0.8,
        i_r: 0.5,
        i_l: -0.3,
        pose: Pose {
            x: 0.2,
            y: -0.1,
            theta: 0.7,
        },
    }
}

#[test]
fn state_arrays_and_finiteness() {
    let s = state();
    assert_eq!(s.to_array(), [1.0, 0.8, 0.5, -0.3, 0.2, -0.1, 0.7]);
    assert_eq!(NonlinearState::from_array(s.to_array()), s);
    let rate = NonlinearState::from_array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
    let sum = s.add_scaled(&rate, 0.5).to_array();
    let hand = [1.5, 1.8, 2.0, 1.7, 2.7, 2.9, 4.2];
    for i in 0..7 {
        assert!((sum[i] - hand[i]).abs() < 1e-15, "{i}: {sum:?}");
    }
    assert!(s.is_finite());
    for i in 0..7 {
        let mut a = s.to_array();
        a[i] = if i % 2 == 0 {
            f64::NAN
        } else {
            f64::NEG_INFINITY
        };
        assert!(!NonlinearState::from_array(a).is_finite(), "component {i}");
    }
}

/// `n` explicit Euler steps of `nonlinear_rhs` over `h`: an integrator independent of `rk4_step`.
fn euler(robot: &Robot, s: &NonlinearState, e: (f64, f64), h: f64, n: usize) -> NonlinearState {
    let mut x = *s;
    for _ in 0..n {
        x = x.add_scaled(&nonlinear_rhs(robot, &x, e.0, e.1), h / n as f64);
    }
    x
}

#[test]
fn rk4_step_agrees_with_fine_euler_integration() {
    // h = 50 us against the fastest mode, the armature's r_a / l_a = 1741 1/s. RK4's local
    // error there is ~3e-11 A (the next test's one-step difference at 10 us) times 5^5, ~1e-7 A
    // on a 0.2 A increment; Euler's with 10^5 substeps of 0.5 ns is ~ 0.5e-9 s * 1741 1/s ~ 1e-6
    // of the increment. Each state increment agrees to 1e-4 of its size (or 1e-12 absolute).
    let robot = Robot::table1().with_cg_offset(0.04);
    let (s, e, h) = (state(), (6.0, 2.0), 5e-5);
    let rk = rk4_step(&robot, &s, e.0, e.1, h).to_array();
    let eu = euler(&robot, &s, e, h, 100_000).to_array();
    let s0 = s.to_array();
    for i in 0..7 {
        let (drk, deu) = (rk[i] - s0[i], eu[i] - s0[i]);
        assert!(
            (drk - deu).abs() <= 1e-4 * deu.abs() + 1e-12,
            "component {i}: rk4 increment {drk}, Euler {deu}"
        );
    }
}

#[test]
fn rk4_local_error_shrinks_as_h_to_the_fifth() {
    // One step of h against two of h/2: the difference is (1 - 2^-4) C h^5 + O(h^6) for a
    // fourth-order method, so halving h divides it by 2^5 = 32. At h = 20 us the fastest mode
    // has h lambda = 0.035, so the O(h) correction is a few percent: 32 within 15 %.
    let robot = Robot::table1().with_cg_offset(0.04);
    let (s, e) = (state(), (6.0, 2.0));
    let diff = |h: f64| {
        let one = rk4_step(&robot, &s, e.0, e.1, h).to_array();
        let half = rk4_step(&robot, &s, e.0, e.1, h / 2.0);
        let two = rk4_step(&robot, &half, e.0, e.1, h / 2.0).to_array();
        // The armature currents, whose error dominates (the fastest mode).
        (one[2] - two[2]).abs().max((one[3] - two[3]).abs())
    };
    let ratio = diff(2e-5) / diff(1e-5);
    assert!((ratio - 32.0).abs() <= 0.15 * 32.0, "ratio {ratio}");
}

/// An LPV plant with the given A_p, zero B_p.
fn plant_with(a: Matrix4<f64>) -> LpvPlant {
    LpvPlant {
        a,
        b: Matrix4x2::zeros(),
        ..LpvPlant::new(&Robot::table1(), 0.0, 0.0)
    }
}

#[test]
fn admissibility_limits_admit_their_value_and_refuse_past_it() {
    // MAX_ENTRY = 1e12 and MAX_RATE = 1e9 are the *largest admitted* entry and pole modulus
    // (module doc). A diagonal A_p has its diagonal as poles exactly.
    let diag = |a: f64| Matrix4::from_diagonal(&nalgebra::Vector4::new(a, -1.0, -2.0, -3.0));
    assert_eq!(check_plant(&plant_with(diag(-1e9)), false), Ok(()));
    let e = check_plant(&plant_with(diag(-1.000001e9)), false).unwrap_err();
    assert!(e.contains("fastest pole"), "{e}");
    // An entry of exactly 1e12 passes (above the diagonal: the poles stay -1, -1, -2, -3); the
    // next double up is refused, named.
    let mut a = diag(-1.0);
    a[(0, 3)] = 1e12;
    assert_eq!(check_plant(&plant_with(a), false), Ok(()));
    a[(0, 3)] = 1e12f64.next_up();
    let e = check_plant(&plant_with(a), false).unwrap_err();
    assert!(e.contains("A_p[v][i_l]") && e.contains("exceeds"), "{e}");
}

#[test]
fn the_condition_limit_admits_1e12_and_refuses_past_it() {
    // MAX_CONDITION = 1e12 is the largest admitted 1-norm condition number. A_p = -I plus c in
    // entry (v, omega): its inverse is -I minus c there (det = 1, all in exact integers), both
    // 1-norms are 1 + c, so kappa = (1 + c)^2 exactly: 1e12 for c = 999 999. Its poles are all -1.
    let with_c = |c: f64| {
        let mut a = -Matrix4::identity();
        a[(0, 1)] = c;
        plant_with(a)
    };
    assert_eq!(check_plant(&with_c(999_999.0), true), Ok(()));
    // c = 1e6: kappa = 1.000002e12 (printed to four digits), refused, but only where the DC
    // gain is needed.
    assert_eq!(check_plant(&with_c(1e6), false), Ok(()));
    let e = check_plant(&with_c(1e6), true).unwrap_err();
    assert!(e.contains("condition number 1.000e12"), "{e}");
    // A_p = diag(1e-310, -1, -1, -1): kappa = 1e310 overflows a double, so A_p is refused as
    // numerically singular, not admitted as well conditioned.
    let tiny = Matrix4::from_diagonal(&nalgebra::Vector4::new(1e-310, -1.0, -1.0, -1.0));
    let e = check_plant(&plant_with(tiny), true).unwrap_err();
    assert!(e.contains("condition number inf"), "{e}");
}

#[test]
fn average_and_difference_of_the_armature_voltages_by_hand_and_round_trip() {
    // e_bar = (e_r + e_l) / 2, delta_e = e_r - e_l (the paper's M^-1).
    assert_eq!(average_difference_from_voltages(12.0, 4.0), (8.0, 8.0));
    assert_eq!(average_difference_from_voltages(-3.0, 5.0), (1.0, -8.0));
    // M then M^-1 is the identity (exact in f64 for these dyadic values).
    for (e_bar, delta_e) in [(1.5, -0.25), (-6.0, 3.0), (0.0, 12.0)] {
        let (e_r, e_l) = voltages_from_average_difference(e_bar, delta_e);
        assert_eq!(average_difference_from_voltages(e_r, e_l), (e_bar, delta_e));
    }
}

#[test]
fn supply_clamp_limits_both_signs_and_passes_inside() {
    let mut m = Robot::table1().motor;
    m.supply_voltage = Some(12.0);
    assert_eq!(m.clamp_voltage(20.0), 12.0);
    assert_eq!(m.clamp_voltage(-20.0), -12.0);
    assert_eq!(m.clamp_voltage(5.0), 5.0);
    assert_eq!(m.clamp_voltage(-5.0), -5.0);
    m.supply_voltage = None;
    assert_eq!(m.clamp_voltage(-200.0), -200.0);
}

#[test]
fn armature_current_step_matches_fine_euler_of_the_armature_equation() {
    // l_a di/dt = e - r_a i - k_b k_g omega_w, written out here (not `current_rate`) and
    // integrated by 10^5 explicit Euler steps: first order, so agreement to ~1e-5 relative.
    let m = Robot::table1().motor;
    let (e, i0, w) = (6.0, 0.5, 20.0);
    let tau = m.inductance / m.resistance;
    assert_eq!(m.electrical_time_constant(), tau);
    for dt in [0.3 * tau, tau, 3.0 * tau] {
        let n = 100_000;
        let h = dt / n as f64;
        let mut i = i0;
        for _ in 0..n {
            i += h * (e - m.resistance * i - m.back_emf_constant * m.gear_ratio * w) / m.inductance;
        }
        let got = m.advance_current(e, i0, w, dt);
        assert!(
            (got - i).abs() < 1e-4 * i.abs().max(1.0),
            "dt {dt}: {got} vs {i}"
        );
        // The decay factor is exp(-dt / tau): 1/e at one time constant.
        let decay = m.current_decay(dt);
        assert!((decay - (-dt / tau).exp()).abs() < 1e-15, "{decay}");
        assert_eq!(m.advance_current_by(e, i0, w, decay), got);
    }
    assert!((m.current_decay(tau) - (-1.0f64).exp()).abs() < 1e-15);
}
