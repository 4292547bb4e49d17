//! Guarantees of the wheel contact forces, each against a balance written out in this file from
//! the robot's fields (never from the code under test):
//!
//! 1. Normal loads: the chassis mass m_c at the c.g. offset d, the wheels and motors (m_w each)
//!    on the axle, the caster at x_c = +-l/2 (the `Contact` default on the c.g.'s side) carrying
//!    the moment m_c g d about the axle; the two wheels share the rest equally. With a c.g.
//!    height h, the quasi-static transfer of a steady turn (pitch m a_x h against the caster,
//!    roll m a_y h between the wheels, d_w apart). Checked for `Robot::static_normal_loads`,
//!    `model::normal_loads`, `model::contact_forces` and the physics plant's reported loads.
//! 2. A transient (a 1.5 Hz sine in omega_c under the inner loop, omega' up to ~11 rad/s^2): the
//!    physics plant's contact forces (its impulses over a 1 ms step, divided by the step)
//!    against the rigid-body balance of the centre of mass, from the plant's measured v, omega
//!    at both ends of each step (finite differences over that same step): lateral
//!    m (v omega + omega' x_g), longitudinal m (v' - omega^2 x_g), yaw moment about the c.g.
//!    (d_w/2)(F_x,r - F_x,l) - x_g F_y = I_cm omega'. `model::contact_forces` at the same state
//!    and rates against the same lateral balance.
//! 3. On a steady turn at (2 m/s, 1.2 rad/s), the physics plant's longitudinal forces and
//!    friction use agree within 1 % with `model::contact_forces` at the plant's state and wheel
//!    torques, and its lateral forces sum to the centripetal m v omega, shared equally between
//!    the wheels; with Coulomb wheels (gripping) and with the exact no-slip constraints.

use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::{contact_forces, nonlinear_rhs, normal_loads, NonlinearState, Pose};
use diffdrive::plant::{PhysicsPlant, Plant, WheelContact};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, Outcome, SimConfig};

/// g, m/s^2, as the robot model states it (`model::GRAVITY`, 9.81), typed here.
const G: f64 = 9.81;

/// Whole-robot mass, and the c.g. of the whole robot ahead of the axle, from the fields.
fn mass_and_xg(r: &Robot) -> (f64, f64) {
    let m = r.chassis_mass + 2.0 * r.wheel_mass;
    (m, r.chassis_mass * r.cg_offset / m)
}

/// (each wheel, caster) by the moment balance about the axle: N_c x_c = m_c g d (the wheels'
/// own weight acts on the axle), N_r = N_l = (m g - N_c) / 2.
fn hand_static_loads(r: &Robot) -> (f64, f64) {
    let (m, _) = mass_and_xg(r);
    let x_c = if r.cg_offset >= 0.0 {
        r.chassis_length / 2.0
    } else {
        -r.chassis_length / 2.0
    };
    let caster = r.chassis_mass * G * r.cg_offset / x_c;
    ((m * G - caster) / 2.0, caster)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// Static loads for c.g. offsets ahead, behind and on the axle from the hand balance.
#[test]
fn static_normal_loads_are_the_moment_balance() {
    for d in [0.04, -0.04, 0.025, 0.0] {
        let robot = Robot::table1().with_cg_offset(d);
        let (n_w, n_c) = hand_static_loads(&robot);
        println!("d = {d:+}: hand N_wheel {n_w:.6} N, N_caster {n_c:.6} N");
        // Rounding only: the same sums in another order.
        let (sw, sc) = robot.static_normal_loads();
        assert!(
            close(sw, n_w, 1e-12) && (sc - n_c).abs() < 1e-12,
            "{sw} {sc}"
        );
        let nl = normal_loads(&robot, 0.0, 0.0);
        assert!(
            close(nl.right, n_w, 1e-12) && close(nl.left, n_w, 1e-12),
            "{nl:?}"
        );
        assert!((nl.caster - n_c).abs() < 1e-12, "{nl:?}");
        let cf = contact_forces(&robot, (1.0, 0.5), (0.0, 0.0), (0.01, 0.02));
        assert!(close(cf.normal[0], n_w, 1e-12) && close(cf.normal[1], n_w, 1e-12));
        // The physics plant at rest reports the loads it built its friction cones from.
        let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
        plant.step(0.0, 0.0, 1e-3);
        let phys = plant.contact_forces().expect("forces");
        assert!(close(phys.normal[0], n_w, 1e-12) && close(phys.normal[1], n_w, 1e-12));
    }
}

/// A steady left turn with the c.g. 5 cm above the floor: the physics plant's loads against the
/// quasi-static balance at the centre of mass's acceleration (-omega^2 x_g, v omega) computed
/// from the plant's measured v, omega.
#[test]
fn steady_turn_load_transfer_is_the_moment_balance() {
    for (d, gains) in [(0.04, PiGains::D1), (-0.04, PiGains::D2)] {
        let mut robot = Robot::table1().with_cg_offset(d);
        let h = 0.05;
        robot.contact.cg_height = h;
        let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
        let mut pi = PiController::new(&robot, gains, 1e-3, Discretization::Tustin);
        for _ in 0..4000 {
            let m = plant.measurement();
            let (er, el) = pi.voltages(m.v, m.omega, 1.5, 1.0);
            plant.step(er, el, 1e-3);
        }
        let meas = plant.measurement();
        assert!((meas.v - 1.5).abs() < 1e-3 && (meas.omega - 1.0).abs() < 1e-3);
        let (m, xg) = mass_and_xg(&robot);
        let (a_x, a_y) = (-meas.omega * meas.omega * xg, meas.v * meas.omega);
        let x_c = robot.chassis_length / 2.0 * d.signum();
        // Pitch about the wheel contacts: N_c x_c = m g x_g - m a_x h. Roll about the axle
        // centre's longitudinal line: (N_r - N_l) d_w / 2 = m a_y h. Vertical: sum = m g.
        let caster = (m * G * xg - m * a_x * h) / x_c;
        let diff = 2.0 * m * a_y * h / robot.wheel_separation;
        let wheels = m * G - caster;
        let (n_r, n_l) = ((wheels + diff) / 2.0, (wheels - diff) / 2.0);
        let tel = plant.slip_telemetry().expect("telemetry");
        let phys = plant.contact_forces().expect("forces");
        println!(
            "d = {d:+}: hand N_r {n_r:.5} N_l {n_l:.5} N_c {caster:.5}; plant {:?}",
            tel.loads
        );
        // The plant takes the acceleration from the last contact step's impulses, which on the
        // steady turn carry the centre of mass round the circle; 1e-4 of the weight (3.3e-3 N)
        // is far below the 2 N difference between the wheels being checked.
        for (got, want) in [
            (tel.loads.right, n_r),
            (tel.loads.left, n_l),
            (tel.loads.caster, caster),
            (phys.normal[0], n_r),
            (phys.normal[1], n_l),
        ] {
            assert!((got - want).abs() < 1e-4 * m * G, "{got} vs {want}");
        }
        assert!(diff > 1.0, "the check sees the load transfer: {diff} N");
    }
}

/// The sample of one 1 ms step of the transient run.
struct Sample {
    /// (v, omega) at the start and the end of the step.
    ends: [(f64, f64); 2],
    phys: diffdrive::model::ContactForces,
}

/// The inner loop ramps v_c to 1 m/s over the first second, then drives
/// omega_c = 1.2 sin(2 pi 1.5 (t - 1)) rad/s (omega' up to about 11 rad/s^2, inside the wheels'
/// grip: a step in omega_c would slide them); every step from 1 s to 3 s is sampled.
fn transient(d: f64, gains: PiGains) -> (Robot, Vec<Sample>) {
    let robot = Robot::table1().with_cg_offset(d);
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut pi = PiController::new(&robot, gains, 1e-3, Discretization::Tustin);
    let mut out = Vec::new();
    for k in 0..3000 {
        let t = k as f64 * 1e-3;
        let w_c = if t < 1.0 {
            0.0
        } else {
            1.2 * (2.0 * std::f64::consts::PI * 1.5 * (t - 1.0)).sin()
        };
        let m0 = plant.measurement();
        let (er, el) = pi.voltages(m0.v, m0.omega, t.min(1.0), w_c);
        plant.step(er, el, 1e-3);
        let m1 = plant.measurement();
        let tel = plant.slip_telemetry().expect("telemetry");
        assert!(!tel.on_cone[0] && !tel.on_cone[1], "t = {t}: a wheel slid");
        if t >= 1.0 {
            out.push(Sample {
                ends: [(m0.v, m0.omega), (m1.v, m1.omega)],
                phys: plant.contact_forces().expect("forces"),
            });
        }
    }
    (robot, out)
}

/// The rigid-body balance over one step of `dt`: (lateral total, longitudinal total, yaw moment
/// about the c.g. I_cm omega'), with omega' and v' the step's finite differences and v, omega
/// the step's mean.
fn balance(robot: &Robot, s: &Sample, dt: f64) -> (f64, f64, f64, f64) {
    let (m, xg) = mass_and_xg(robot);
    let [(v0, w0), (v1, w1)] = s.ends;
    let (v, w) = (0.5 * (v0 + v1), 0.5 * (w0 + w1));
    let (dv, dw) = ((v1 - v0) / dt, (w1 - w0) / dt);
    let i_cm = robot.yaw_inertia - m * xg * xg;
    (m * (v * w + dw * xg), m * (dv - w * w * xg), i_cm * dw, dw)
}

fn check_transient(d: f64, gains: PiGains) {
    let (robot, samples) = transient(d, gains);
    let (m, xg) = mass_and_xg(&robot);
    let half = 0.5 * robot.wheel_separation;
    let dt = 1e-3;
    let (mut f_scale, mut x_scale, mut yaw_scale, mut term) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut e_lon, mut e_yaw, mut e_model) = (0.0f64, 0.0f64, 0.0f64);
    // (error, its one-step-lag bound) of the lateral balance per sample.
    let mut lateral = Vec::new();
    for s in &samples {
        let (f_y, f_x, moment, dw) = balance(&robot, s, dt);
        let p = &s.phys;
        let lat = p.lateral[0] + p.lateral[1];
        let lon = p.longitudinal[0] + p.longitudinal[1];
        let yaw = half * (p.longitudinal[0] - p.longitudinal[1]) - xg * lat;
        f_scale = f_scale.max(f_y.abs());
        x_scale = x_scale.max(f_x.abs());
        yaw_scale = yaw_scale.max(moment.abs());
        term = term.max((m * dw * xg).abs());
        let [(v0, w0), (v1, w1)] = s.ends;
        lateral.push(((lat - f_y).abs(), m * (0.5 * (v0 + v1) * (w1 - w0)).abs()));
        e_lon = e_lon.max((lon - f_x).abs());
        e_yaw = e_yaw.max((yaw - moment).abs());
        // The model's forces at the step's mean state and its finite-difference rates.
        let model = contact_forces(
            &robot,
            (0.5 * (v0 + v1), 0.5 * (w0 + w1)),
            ((v1 - v0) / dt, dw),
            (0.0, 0.0),
        );
        e_model = e_model.max((model.lateral[0] + model.lateral[1] - f_y).abs());
    }
    let e_lat = lateral.iter().fold(0.0f64, |a, e| a.max(e.0));
    let worst = lateral
        .iter()
        .fold(0.0f64, |a, e| a.max(e.0 / (e.1 + 1e-3 * f_scale)));
    println!(
        "d = {d:+}: peak lateral {f_scale:.4} N, peak m omega' x_g {term:.4} N, peak \
         longitudinal {x_scale:.4} N, peak I_cm omega' {yaw_scale:.5} N m"
    );
    println!(
        "  worst errors: lateral {e_lat:.3e} N ({worst:.3} of its bound), longitudinal \
         {e_lon:.3e} N, yaw {e_yaw:.3e} N m, model lateral {e_model:.3e} N"
    );
    // The transient exercises the omega' x_g term: it is over a fifth of the largest lateral
    // force.
    assert!(term > 0.2 * f_scale, "{term} vs {f_scale}");
    // Over one step the impulse balance is exact in continuous time for the omega' and v'
    // terms (the finite differences ARE the step's mean rates). The plant turns the body frame
    // in each step by the PREVIOUS Rapier step's heading change (module docs of
    // `plant::physics`, step 1), so its v omega term lags by up to one step: an error of at most
    // m v (omega_1 - omega_0) per sample (0.04 N at 11 rad/s^2, 1 m/s), plus 1e-3 of the peak
    // force for the mean of v omega against the product of the means and the first-order
    // scheme. Dropping omega' x_g would be an error of up to 1.3 N.
    assert!(worst <= 1.0, "lateral error {worst} of its bound");
    // The same lag in the longitudinal balance is m x_g omega (omega_1 - omega_0), the lateral
    // velocity x_g omega turned by one step (at most 1.5e-3 N here): 1 % of the peak force
    // (0.034 N) bounds it.
    assert!(e_lon < 0.01 * x_scale, "longitudinal {e_lon} vs {x_scale}");
    // The yaw moment: I_cm omega' is the moment of the impulses themselves (no lag term).
    assert!(e_yaw < 1e-9 * yaw_scale, "yaw {e_yaw} vs {yaw_scale}");
    // The model evaluates m (v omega + omega' x_g) at the given state and rates: rounding.
    assert!(e_model < 1e-12 * f_scale, "model {e_model} vs {f_scale}");
}

#[test]
fn p1_transient_forces_are_the_rigid_body_balance() {
    check_transient(0.04, PiGains::D1);
}

#[test]
fn p2_transient_forces_are_the_rigid_body_balance() {
    check_transient(-0.04, PiGains::D2);
}

/// The steady turn: physics against `model::contact_forces` at the plant's own state and wheel
/// torques (rates from `model::nonlinear_rhs`, about zero), and the lateral force against the
/// centripetal m v omega.
fn check_steady(d: f64, gains: PiGains) {
    for contact in [WheelContact::Coulomb, WheelContact::NoSlip] {
        check_steady_with(d, gains, contact);
    }
}

/// [`check_steady`] with the wheels held by `contact`: Coulomb friction (gripping inside the
/// cones here) or the exact no-slip constraints, whose impulses come from the no-slip
/// projection; both split the lateral force equally between the wheels.
fn check_steady_with(d: f64, gains: PiGains, contact: WheelContact) {
    let robot = Robot::table1().with_cg_offset(d);
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default()).with_wheel_contact(contact);
    let mut pi = PiController::new(&robot, gains, 1e-3, Discretization::Tustin);
    let mut outer = ScriptedCommands(|_| Command {
        v_c: 2.0,
        omega_c: 1.2,
    });
    let cfg = SimConfig {
        t_final: 6.0,
        ..Default::default()
    };
    let rec = simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ());
    assert_eq!(rec.outcome, Some(Outcome::Completed));
    let n = rec.len() - 1;
    let m = plant.measurement();
    assert!(
        (m.v - 2.0).abs() < 1e-3 && (m.omega - 1.2).abs() < 1e-3,
        "{m:?}"
    );
    let phys = plant.contact_forces().expect("forces");
    let s = NonlinearState {
        v: m.v,
        omega: m.omega,
        i_r: m.i_r,
        i_l: m.i_l,
        pose: m.pose,
    };
    let rate = nonlinear_rhs(&robot, &s, rec.e_r[n], rec.e_l[n]);
    let mot = &robot.motor;
    let torques = (
        mot.wheel_torque(m.i_r, m.wheel_speed_r),
        mot.wheel_torque(m.i_l, m.wheel_speed_l),
    );
    let model = contact_forces(&robot, (m.v, m.omega), (rate.v, rate.omega), torques);
    let pairs = [
        (
            "longitudinal r",
            phys.longitudinal[0],
            model.longitudinal[0],
        ),
        (
            "longitudinal l",
            phys.longitudinal[1],
            model.longitudinal[1],
        ),
        (
            "friction use r",
            phys.friction_use[0],
            model.friction_use[0],
        ),
        (
            "friction use l",
            phys.friction_use[1],
            model.friction_use[1],
        ),
    ];
    for (name, a, b) in pairs {
        let rel = (a - b).abs() / b.abs();
        println!("d = {d:+} {contact:?}: {name}: {a:.5} vs {b:.5} ({rel:.2e})");
        assert!(rel < 0.01, "{name}: {a} vs {b}");
    }
    let (mass, _) = mass_and_xg(&robot);
    let centripetal = mass * m.v * m.omega;
    let lat = phys.lateral[0] + phys.lateral[1];
    assert!(
        (lat / centripetal - 1.0).abs() < 0.01,
        "{contact:?}: {lat} vs {centripetal}"
    );
    assert!(
        (phys.lateral[0] - phys.lateral[1]).abs() < 1e-9 * centripetal,
        "{contact:?}: {:?}",
        phys.lateral
    );
}

#[test]
fn p1_steady_turn_forces() {
    check_steady(0.04, PiGains::D1);
}

#[test]
fn p2_steady_turn_forces() {
    check_steady(-0.04, PiGains::D2);
}

/// `model::contact_forces` in an accelerating turn (v' and omega' both nonzero, so the wheels'
/// spin-up terms matter) against the two balances written out here: each wheel's spin balance
/// I_w omega_w' = tau_w - r F_x, with omega_w' the rate of the no-slip wheel speed
/// omega_w = (v +- omega d_w/2) / r (taken as the difference of that speed one second apart,
/// exact for the constant rates used), and the lateral m (v omega + omega' x_g) shared equally;
/// friction use |F| / (mu N_w) with the hand static load.
#[test]
fn model_forces_follow_the_wheel_spin_and_lateral_balances() {
    for d in [0.04, -0.04] {
        let robot = Robot::table1().with_cg_offset(d);
        let (m, xg) = mass_and_xg(&robot);
        let (n_w, _) = hand_static_loads(&robot);
        let (r, s) = (robot.wheel_radius, robot.wheel_separation);
        let (v, w, dv, dw) = (1.2, 0.8, 0.6, 9.0);
        // Torques of the order of the spin-up torque I_w omega_w' (~7e-5 N m here: the table-I
        // wheel is light), so that both terms of the spin balance are visible.
        let tau = [3e-4, -1e-4];
        let got = contact_forces(&robot, (v, w), (dv, dw), (tau[0], tau[1]));
        // Wheel speeds at t = 0 and t = 1 s; side +1 is the right wheel (outer in a left turn).
        let wheel = |t: f64, side: f64| ((v + dv * t) + side * (w + dw * t) * s / 2.0) / r;
        let mut spin_share = 0.0f64;
        for (i, side) in [(0, 1.0), (1, -1.0)] {
            let dw_wheel = wheel(1.0, side) - wheel(0.0, side);
            let f_x = (tau[i] - robot.wheel_inertia * dw_wheel) / r;
            let f_y = 0.5 * m * (v * w + dw * xg);
            let use_ = (f_x * f_x + f_y * f_y).sqrt() / (robot.contact.friction_coefficient * n_w);
            spin_share = spin_share.max((robot.wheel_inertia * dw_wheel / r).abs() / f_x.abs());
            for (name, got, want) in [
                ("longitudinal", got.longitudinal[i], f_x),
                ("lateral", got.lateral[i], f_y),
                ("friction use", got.friction_use[i], use_),
                ("normal", got.normal[i], n_w),
            ] {
                assert!(
                    close(got, want, 1e-12),
                    "d = {d}, wheel {i}, {name}: {got} vs {want}"
                );
            }
        }
        // The spin-up term is a visible part of the force, so a wrong wheel acceleration (its
        // half-track lever arm or its radius) shows.
        assert!(spin_share > 0.05, "d = {d}: spin-up share {spin_share}");
    }
}

/// The tip-over limits of `model::normal_loads`, from the moment balances of the module docs
/// solved for the acceleration at which a contact's load reaches zero (c.g. height h, whole mass
/// m at x_g, caster at x_c, wheels d_w apart):
/// - the caster unloads when m a_x h = m g x_g, i.e. a_x = g x_g / h (accelerating, d > 0);
/// - the wheels unload (the robot rests on its caster) when N_c = m g, i.e.
///   a_x = g (x_g - x_c) / h (braking);
/// - the inner wheel unloads when the roll moment m a_y h equals (N_r + N_l) d_w / 2, i.e.
///   a_y = (m g - N_c) d_w / (2 m h).
///
/// Just inside each limit nothing is flagged; just outside, the load is clamped to zero, the
/// others carry the whole weight, and that contact is flagged. With the c.g. on the axle
/// (d = 0) the caster carries exactly nothing and is not lifted.
#[test]
fn normal_loads_clamp_at_the_tip_over_limits() {
    let h = 0.05;
    let mut robot = Robot::table1().with_cg_offset(0.04);
    robot.contact.cg_height = h;
    let (m, xg) = mass_and_xg(&robot);
    let (w, x_c) = (m * G, robot.chassis_length / 2.0);
    let (inside, outside) = (1.0 - 1e-6, 1.0 + 1e-6);
    let sum = |n: &diffdrive::model::NormalLoads| n.right + n.left + n.caster;
    // Caster unloading.
    let a_lift = G * xg / h;
    let n = normal_loads(&robot, a_lift * inside, 0.0);
    assert!(n.caster > 0.0 && n.lifted == [false; 3], "{n:?}");
    let n = normal_loads(&robot, a_lift * outside, 0.0);
    assert!(n.caster == 0.0 && n.lifted == [false, false, true], "{n:?}");
    assert!(
        close(n.right, w / 2.0, 1e-12) && close(n.left, w / 2.0, 1e-12),
        "{n:?}"
    );
    // Wheels unloading under braking (a_tip < 0).
    let a_tip = G * (xg - x_c) / h;
    let n = normal_loads(&robot, a_tip * inside, 0.0);
    assert!(n.caster < w && n.lifted == [false; 3], "{n:?}");
    let n = normal_loads(&robot, a_tip * outside, 0.0);
    assert!(n.caster == w && n.right == 0.0 && n.left == 0.0, "{n:?}");
    assert_eq!(n.lifted, [true, true, false], "{n:?}");
    // The inner wheel unloading in a turn, both ways (a_y > 0 is a left turn: left is inner).
    let (_, n_c) = hand_static_loads(&robot);
    let a_roll = (w - n_c) * robot.wheel_separation / (2.0 * m * h);
    for (sign, inner) in [(1.0, 1), (-1.0, 0)] {
        let n = normal_loads(&robot, 0.0, sign * a_roll * inside);
        assert!(
            n.lifted == [false; 3] && n.right > 0.0 && n.left > 0.0,
            "{n:?}"
        );
        let n = normal_loads(&robot, 0.0, sign * a_roll * outside);
        let (loads, mut want) = ([n.right, n.left], [false; 3]);
        want[inner] = true;
        assert_eq!(n.lifted, want, "a_y = {}: {n:?}", sign * a_roll);
        assert!(
            loads[inner] == 0.0 && close(loads[1 - inner], w - n_c, 1e-12),
            "{n:?}"
        );
        assert!(close(n.caster, n_c, 1e-12), "{n:?}");
    }
    // Every case keeps the vertical balance.
    for (ax, ay) in [(a_lift * 2.0, 0.0), (a_tip * 2.0, 0.0), (0.0, a_roll * 2.0)] {
        assert!(close(sum(&normal_loads(&robot, ax, ay)), w, 1e-12));
    }
    // The c.g. on the axle: the caster carries nothing and is not lifted.
    let mut on_axle = Robot::table1().with_cg_offset(0.0);
    on_axle.contact.cg_height = h;
    let n = normal_loads(&on_axle, 0.0, 0.0);
    assert!(n.caster == 0.0 && n.lifted == [false; 3], "{n:?}");
}
