//! Guarantee: with the motors bypassed (wheel torques applied directly), the Rapier body with the
//! projected wheel constraints reproduces the nonlinear eq. (2) of the paper, including the
//! m_c d omega^2 and m_c d omega v terms, to 1e-3 of each signal's range over 10 s of a turning
//! manoeuvre, for d = +0.04 m and d = -0.04 m. The reference numbers come from an independent
//! RK4 integration (written here) of `model::accelerations` (eq. 2, with m_hat and I_hat of
//! Table I) plus the unicycle pose, at the same step h = 1e-4 s and with the same sampled wheel
//! torques. The same comparison against a d = 0 reference must fail (differ by more than the
//! tolerance), so the test can detect missing c.g. terms. And the remaining difference must be
//! the integrator's alone: halving the step halves it (first order), which a modelling error
//! does not (a 0.1 % wheel-inertia error passes the 1e-3 tolerance but fails this).

use diffdrive::model::{accelerations, aggregate_force_torque, Pose};
use diffdrive::plant::{PhysicsPlant, Plant};
use diffdrive::robot::Robot;

const H: f64 = 1e-4;
const T_END: f64 = 10.0;
const TOL: f64 = 1e-3;

/// (v, omega, x, y, theta).
type State = [f64; 5];

/// Yaw-rate feedback gain of the torque law, 1/s.
const K_OMEGA: f64 = 20.0;

/// The commanded speed and yaw-rate of the manoeuvre: v up to 2 m/s, omega_ref a sine of
/// amplitude `amp` with one change of sign.
fn reference_command(t: f64, amp: f64) -> (f64, f64) {
    let v = 2.0 * (t / 3.0).min(1.0);
    let w = amp * (std::f64::consts::TAU * t / 10.0).sin();
    (v, w)
}

/// The omega_ref amplitude that makes the proportional law reach about 1.2 rad/s at 2 m/s on
/// the robot with offset `d` (its c.g. term m_c d v / I_hat adds to or takes from the gain).
fn amplitude_for(d: f64) -> f64 {
    let r = Robot::table1().with_cg_offset(d);
    1.2 * (K_OMEGA + r.chassis_mass * d * 2.0 / r.i_hat()) / K_OMEGA
}

/// Sampled state feedback giving the wheel torques (the same law drives both models; it only
/// keeps the unstable d < 0 yaw mode bounded).
fn torques(robot: &Robot, amp: f64, t: f64, v: f64, w: f64) -> (f64, f64) {
    let (v_ref, w_ref) = reference_command(t, amp);
    let f = robot.m_hat() * 3.0 * (v_ref - v);
    let tau = robot.i_hat() * K_OMEGA * (w_ref - w);
    let r = robot.wheel_radius;
    // F = (tau_r + tau_l)/r, tau = (d_w/2)(tau_r - tau_l)/r.
    let sum = f * r;
    let diff = 2.0 * tau * r / robot.wheel_separation;
    (0.5 * (sum + diff), 0.5 * (sum - diff))
}

fn rhs(robot: &Robot, s: &State, tau_r: f64, tau_l: f64) -> State {
    let (f, tau) = aggregate_force_torque(robot, tau_r, tau_l);
    let (dv, dw) = accelerations(robot, s[0], s[1], f, tau);
    [dv, dw, s[0] * s[4].cos(), s[0] * s[4].sin(), s[1]]
}

fn rk4(robot: &Robot, s: &State, tau: (f64, f64), h: f64) -> State {
    let add = |a: &State, k: &State, c: f64| -> State { std::array::from_fn(|i| a[i] + c * k[i]) };
    let k1 = rhs(robot, s, tau.0, tau.1);
    let k2 = rhs(robot, &add(s, &k1, 0.5 * h), tau.0, tau.1);
    let k3 = rhs(robot, &add(s, &k2, 0.5 * h), tau.0, tau.1);
    let k4 = rhs(robot, &add(s, &k3, h), tau.0, tau.1);
    std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Runs the manoeuvre on eq. (2) of `robot`, the torques computed from its own state and held
/// over each step of `h` seconds.
fn reference_run(robot: &Robot, amp: f64, h: f64) -> Vec<State> {
    let n = (T_END / h).round() as usize;
    let mut s = [0.0; 5];
    let mut out = vec![s];
    for k in 0..n {
        let tau = torques(robot, amp, k as f64 * h, s[0], s[1]);
        s = rk4(robot, &s, tau, h);
        out.push(s);
    }
    out
}

fn physics_run(robot: &Robot, amp: f64, h: f64) -> Vec<State> {
    let n = (T_END / h).round() as usize;
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let sample = |p: &PhysicsPlant| {
        let m = p.measurement();
        [m.v, m.omega, m.pose.x, m.pose.y, m.pose.theta]
    };
    let mut out = vec![sample(&plant)];
    for k in 0..n {
        let m = plant.measurement();
        let (tr, tl) = torques(robot, amp, k as f64 * h, m.v, m.omega);
        plant.step_torques(tr, tl, h);
        out.push(sample(&plant));
    }
    out
}

/// For each of (v, omega, x, y, theta): max |a - b| / range(b).
fn relative_errors(a: &[State], b: &[State]) -> [f64; 5] {
    std::array::from_fn(|i| {
        let (lo, hi) = b.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
            (lo.min(s[i]), hi.max(s[i]))
        });
        let err = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x[i] - y[i]).abs())
            .fold(0.0, f64::max);
        err / (hi - lo)
    })
}

fn check(d: f64) {
    let robot = Robot::table1().with_cg_offset(d);
    let amp = amplitude_for(d);
    let reference = reference_run(&robot, amp, H);
    let physics = physics_run(&robot, amp, H);
    let err = relative_errors(&physics, &reference);
    let names = ["v", "omega", "x", "y", "theta"];
    for (name, e) in names.iter().zip(err) {
        println!("d = {d:+}: {name}: max error / range = {e:.3e}");
    }
    let (v_max, w_min, w_max) = reference.iter().fold((0.0f64, 0.0f64, 0.0f64), |a, s| {
        (a.0.max(s[0]), a.1.min(s[1]), a.2.max(s[1]))
    });
    println!("d = {d:+}: v up to {v_max:.3} m/s, omega in [{w_min:.3}, {w_max:.3}] rad/s");
    assert!(
        v_max > 1.9 && w_max > 1.0 && w_min < -1.0 && w_max < 1.5 && w_min > -1.5,
        "not the intended manoeuvre"
    );
    for (name, e) in names.iter().zip(err) {
        assert!(e < TOL, "d = {d}: {name} differs by {e:.3e} of its range");
    }

    // The same physics run against eq. (2) without the c.g. terms (d = 0) is far off.
    let no_cg = reference_run(&Robot::table1().with_cg_offset(0.0), amp, H);
    let err0 = relative_errors(&physics, &no_cg);
    println!(
        "d = {d:+}: against a d = 0 reference: v {:.3e}, omega {:.3e}",
        err0[0], err0[1]
    );
    assert!(
        err0[0] > 3.0 * TOL && err0[1] > 3.0 * TOL,
        "the c.g. terms are not visible: {err0:?}"
    );
}

#[test]
fn body_mass_properties_are_the_robots() {
    for d in [0.04, -0.04] {
        let robot = Robot::table1().with_cg_offset(d);
        let plant = PhysicsPlant::new(robot.clone(), Pose::default());
        let (m, com, i_cm) = plant.body_mass_properties();
        let xg = robot.chassis_mass * d / robot.total_mass();
        assert!((m - robot.total_mass()).abs() < 1e-12);
        assert!((com.0 - xg).abs() < 1e-15 && com.1 == 0.0);
        let i_axle = i_cm + m * xg * xg;
        assert!((i_axle - robot.yaw_inertia).abs() < 1e-12, "{i_axle}");
    }
}

/// The plant's difference from eq. (2) is its integrator's: a first-order step (the velocity
/// update, then the pose with the new velocity) against RK4, whose own error is O(h^4) and
/// negligible here. Each run is compared with the reference at its own step (the torques are
/// held over a step, so the sampled-data system depends on h); halving h must then halve the
/// error of every signal (ratio 2 for a first-order method; [1.6, 2.4] allows the O(h^2)
/// remainder). A modelling error (a wrong mass, a dropped c.g. term) adds a part that does not
/// shrink with h and pulls the ratio towards 1.
fn check_first_order(d: f64) {
    let robot = Robot::table1().with_cg_offset(d);
    let amp = amplitude_for(d);
    let err =
        |h: f64| relative_errors(&physics_run(&robot, amp, h), &reference_run(&robot, amp, h));
    let (coarse, fine) = (err(4.0 * H), err(2.0 * H));
    let names = ["v", "omega", "x", "y", "theta"];
    for (i, name) in names.iter().enumerate() {
        let ratio = coarse[i] / fine[i];
        println!(
            "d = {d:+}: {name}: error at h = 4e-4 {:.3e}, at 2e-4 {:.3e}, ratio {ratio:.3}",
            coarse[i], fine[i]
        );
        assert!(
            (1.6..=2.4).contains(&ratio),
            "d = {d}: {name}: halving h took the error from {:.3e} to {:.3e} (ratio {ratio:.3}), \
             not first order",
            coarse[i],
            fine[i]
        );
    }
}

#[test]
fn cg_ahead_error_is_first_order_in_h() {
    check_first_order(0.04);
}

#[test]
fn cg_behind_error_is_first_order_in_h() {
    check_first_order(-0.04);
}

#[test]
fn cg_ahead_matches_eq2() {
    check(0.04);
}

#[test]
fn cg_behind_matches_eq2() {
    check(-0.04);
}
