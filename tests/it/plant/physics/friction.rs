//! Guarantees of the Coulomb wheel contact of the physics plant. Every
//! reference number comes from a closed form derived in the test's comment or in
//! `model::contact` (`steady_turn_slide_speed`: the rigid-body steady-turn forces against the two
//! friction cones), never from the plant itself.

use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::{steady_turn_forces, steady_turn_slide_speed, Pose, GRAVITY};
use diffdrive::plant::{PhysicsPlant, Plant, WheelContact, MAX_SWEEPS};
use diffdrive::robot::Robot;
use diffdrive::study::slide_onset::measured_slide_onset;

const DT: f64 = 1e-3;

/// A robot with c.g. offset `d`, caster at `caster_x` (not the default chassis end) and
/// friction coefficient `mu`.
fn robot(d: f64, caster_x: f64, mu: f64) -> Robot {
    let mut r = Robot::table1().with_cg_offset(d);
    r.contact.caster_x = Some(caster_x);
    r.contact.friction_coefficient = mu;
    r
}

/// The two robots of the onset tests: c.g. ahead (caster ahead, at 0.10 m instead of the
/// default 0.14 m, c.g. height 0) and c.g. behind (caster behind, at -0.12 m instead of
/// -0.14 m, c.g. height 0.05 m: load transfer between the wheels and to the caster), both at
/// mu = 0.5. (A robot and its mirror image, d -> -d with x_c -> -x_c, have the same onset: the
/// steady-turn forces and loads only swap between the wheels.)
fn onset_robots() -> [Robot; 2] {
    let mut behind = robot(-0.04, -0.12, 0.5);
    behind.contact.cg_height = 0.05;
    [robot(0.04, 0.10, 0.5), behind]
}

/// Starts `robot` on a steady left turn of radius `radius` at speed `v` and holds the wheel
/// torques of that turn, tau_i = r F_x,i (the steady spin balance I_w omega_w' = tau - r F_x
/// with omega_w' = 0), for `t` seconds; returns (max |lateral slip| over the run, whether a
/// wheel was on its cone in any step).
fn hold_turn(robot: &Robot, v: f64, radius: f64, t: f64) -> (f64, bool) {
    let f = steady_turn_forces(robot, v, radius);
    let tau = [
        robot.wheel_radius * f.longitudinal[0],
        robot.wheel_radius * f.longitudinal[1],
    ];
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    plant.set_state(v, v / radius, 0.0, 0.0);
    let (mut max_slip, mut slid) = (0.0_f64, false);
    for _ in 0..(t / DT).round() as usize {
        plant.step_torques(tau[0], tau[1], DT);
        let tel = plant.slip_telemetry().expect("telemetry");
        max_slip = max_slip.max(tel.lateral_slip.abs());
        slid |= tel.on_cone[0] || tel.on_cone[1];
    }
    (max_slip, slid)
}

/// Steady turn at 0.98 and 1.02 of the closed-form slide speed (R = 0.5 m), for a c.g. ahead
/// and behind with a non-default caster: below, the axle holds the circle (lateral slip zero to
/// rounding, no wheel on its cone); above, it slides at once (a wheel on its cone, lateral slip
/// above 1 mm/s within 0.3 s).
#[test]
fn steady_turn_slides_at_the_closed_form_onset() {
    let radius = 0.5;
    for robot in onset_robots() {
        let v_star = steady_turn_slide_speed(&robot, radius);
        println!(
            "d = {:+}: closed-form slide speed {v_star:.4} m/s",
            robot.cg_offset
        );
        assert!(v_star.is_finite() && v_star > 0.5, "{v_star}");
        let (slip_lo, slid_lo) = hold_turn(&robot, 0.98 * v_star, radius, 0.3);
        let (slip_hi, slid_hi) = hold_turn(&robot, 1.02 * v_star, radius, 0.3);
        println!("  0.98 v*: max lateral slip {slip_lo:.3e} m/s, slid {slid_lo}");
        println!("  1.02 v*: max lateral slip {slip_hi:.3e} m/s, slid {slid_hi}");
        assert!(!slid_lo && slip_lo < 1e-9, "{slip_lo}");
        assert!(slid_hi && slip_hi > 1e-3, "{slip_hi}");
    }
}

/// The inner loop (D-I, body feedback) drives a slow ramp v_c = 0.2 t on a circle of radius
/// R = 0.5 m (omega_c = v_c / R); the speed at the first tick with a wheel on its cone is the
/// measured onset (`measured_slide_onset`). The ramp is not a steady turn: its accelerations
/// (0.2 m/s^2 and 0.4 rad/s^2) add forces of a few per cent of the grip, and the inner loop lags
/// the command, so the measured onset may differ from the closed form; the test allows 3 %
/// below and 1 % above it. Then holding 0.9 v* for 2 s keeps the lateral slip at zero, holding
/// 1.1 v* slides.
#[test]
fn closed_loop_ramp_onset_matches_closed_form() {
    let radius = 0.5;
    for robot in onset_robots() {
        let v_star = steady_turn_slide_speed(&robot, radius);
        let onset = measured_slide_onset(&robot, radius, PiGains::D1, 0.2, 1.5 * v_star);
        let onset = onset.expect("the ramp slid");
        println!(
            "d = {:+}: measured onset {onset:.4} m/s, closed form {v_star:.4} m/s ({:+.2} %)",
            robot.cg_offset,
            100.0 * (onset / v_star - 1.0)
        );
        assert!(onset > 0.97 * v_star && onset < 1.01 * v_star);
        for (frac, slides) in [(0.9, false), (1.1, true)] {
            let max_slip = hold_closed_loop(&robot, frac * v_star, radius);
            println!("  hold {frac} v*: max lateral slip in the last second {max_slip:.3e} m/s");
            if slides {
                assert!(max_slip > 1e-2, "{max_slip}");
            } else {
                assert!(max_slip < 1e-9, "{max_slip}");
            }
        }
    }
}

/// Ramps to `v` at 0.2 m/s^2 on the circle, holds it 2 s; max |lateral slip| in the last second.
fn hold_closed_loop(robot: &Robot, v: f64, radius: f64) -> f64 {
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut pi = PiController::new(robot, PiGains::D1, DT, Discretization::Tustin);
    let t_ramp = v / 0.2;
    let n = ((t_ramp + 2.0) / DT) as usize;
    let mut max_slip: f64 = 0.0;
    for k in 0..n {
        let t = k as f64 * DT;
        let v_c = (0.2 * t).min(v);
        let m = plant.measurement();
        let (er, el) = pi.voltages(m.v, m.omega, v_c, v_c / radius);
        plant.step(er, el, DT);
        if t > t_ramp + 1.0 {
            max_slip = max_slip.max(plant.lateral_slip().abs());
        }
    }
    max_slip
}

/// Launch at mu = 0.1 with 12 V on both motors (a stall force of about 45 N per wheel, far
/// above the grip). The caster (ideal swivel, no rolling resistance) carries no horizontal
/// force, so the body's acceleration never exceeds mu (N_r + N_l) / m, N_r + N_l = W - N_c with
/// N_c = W x_g / x_c (moment balance, c.g. height 0); both wheels slide, so after the first
/// milliseconds it equals that bound, and the wheels spin ahead of the ground.
#[test]
fn low_mu_launch_is_grip_limited_and_wheels_spin() {
    let robot = robot(0.025, 0.14, 0.1);
    let m = robot.total_mass();
    let weight = m * GRAVITY;
    let n_wheels = weight - weight * robot.com_offset() / 0.14;
    let a_max = 0.1 * n_wheels / m;
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut v_prev = 0.0;
    for k in 0..300 {
        plant.step(12.0, 12.0, DT);
        let meas = plant.measurement();
        let a = (meas.v - v_prev) / DT;
        v_prev = meas.v;
        assert!(a <= a_max * (1.0 + 1e-9), "step {k}: a = {a} > {a_max}");
        if k >= 20 {
            assert!(
                (a / a_max - 1.0).abs() < 1e-6,
                "step {k}: a = {a}, bound {a_max}"
            );
            let tel = plant.slip_telemetry().expect("telemetry");
            assert!(tel.on_cone[0] && tel.on_cone[1]);
            assert!(
                tel.wheel_slip[0] > 0.05 && tel.wheel_slip[1] > 0.05,
                "{tel:?}"
            );
            let (v_enc, _) = plant.encoder_motion();
            assert!(v_enc > meas.v + 0.05, "encoders {v_enc} vs body {}", meas.v);
        }
    }
    println!("a_max = {a_max:.6} m/s^2, v(0.3 s) = {v_prev:.6} m/s");
}

/// Drives a robot through a launch and a turn under the inner loop; returns the measurements
/// and telemetry of every tick.
fn manoeuvre(
    robot: &Robot,
    contact: WheelContact,
    v_c: f64,
    omega_c: f64,
    t: f64,
) -> Vec<(
    diffdrive::plant::Measurement,
    diffdrive::model::SlipTelemetry,
)> {
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default()).with_wheel_contact(contact);
    let mut pi = PiController::new(robot, PiGains::D2, DT, Discretization::Tustin);
    let mut out = Vec::new();
    for k in 0..(t / DT).round() as usize {
        let s = (k as f64 * DT / 2.0).min(1.0);
        let m = plant.measurement();
        let (er, el) = pi.voltages(m.v, m.omega, s * v_c, s * omega_c);
        plant.step(er, el, DT);
        out.push((
            plant.measurement(),
            plant.slip_telemetry().unwrap_or_default(),
        ));
    }
    out
}

/// Within the cones (a gentle manoeuvre ramped over 2 s at mu = 0.8, no wheel ever on its
/// cone) Coulomb and NoSlip give the same trajectory to 1e-12 (in fact the same operations).
#[test]
fn within_the_cone_coulomb_is_no_slip() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let a = manoeuvre(&robot, WheelContact::Coulomb, 1.0, 1.0, 5.0);
    let b = manoeuvre(&robot, WheelContact::NoSlip, 1.0, 1.0, 5.0);
    for ((ma, ta), (mb, _)) in a.iter().zip(&b) {
        assert!(!ta.on_cone[0] && !ta.on_cone[1], "slid at {}", ma.t);
        let pa = [
            ma.pose.x,
            ma.pose.y,
            ma.pose.theta,
            ma.v,
            ma.omega,
            ma.i_r,
            ma.i_l,
        ];
        let pb = [
            mb.pose.x,
            mb.pose.y,
            mb.pose.theta,
            mb.v,
            mb.omega,
            mb.i_r,
            mb.i_l,
        ];
        for (x, y) in pa.iter().zip(pb) {
            assert!((x - y).abs() <= 1e-12, "t = {}: {x} vs {y}", ma.t);
        }
    }
    let last = a.last().expect("ticks").0;
    assert!(last.v > 0.9 && last.omega > 0.9, "{last:?}");
}

/// The work of the wheel contact impulses is never positive: per tick in a sliding launch and
/// turn at mu = 0.3 (the telemetry's P^T s', impulses times the slip velocities they leave;
/// the friction solve converged in every internal step), and, independently, the
/// kinetic energy of a robot coasting with zero wheel torques while sliding (v = 2 m/s,
/// omega = 4 rad/s: lateral acceleration 8 m/s^2 > mu g = 2.9 m/s^2) never increases.
#[test]
fn friction_work_is_never_positive() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let mut low = robot.clone();
    low.contact.friction_coefficient = 0.3;
    let ticks = manoeuvre(&low, WheelContact::Coulomb, 2.0, 3.0, 4.0);
    let slid = ticks
        .iter()
        .filter(|(_, t)| t.on_cone[0] || t.on_cone[1])
        .count();
    assert!(slid > 100, "only {slid} sliding ticks");
    let sweeps = ticks
        .iter()
        .map(|(_, t)| t.solver_sweeps)
        .max()
        .unwrap_or(0);
    let work: f64 = ticks.iter().map(|(_, t)| t.friction_work).sum();
    println!("{slid} sliding ticks, most sweeps {sweeps}, friction work {work:.4} J");
    assert!(sweeps < MAX_SWEEPS);
    for (m, t) in &ticks {
        assert!(
            t.friction_work <= 1e-12,
            "t = {}: work {}",
            m.t,
            t.friction_work
        );
    }
    let mut plant = PhysicsPlant::new(low.clone(), Pose::default());
    plant.set_state(2.0, 4.0, 0.0, 0.0);
    let mut ke = plant.kinetic_energy();
    let mut sliding = 0;
    let mut coast_work = 0.0;
    for _ in 0..500 {
        plant.step_torques(0.0, 0.0, DT);
        let next = plant.kinetic_energy();
        assert!(next <= ke * (1.0 + 1e-14), "{next} > {ke}");
        ke = next;
        let t = plant.slip_telemetry().expect("telemetry");
        sliding += usize::from(t.on_cone[0]);
        // One contact solve per tick here, so the reported work is the reported impulses
        // (forces times DT) times the slip velocities the telemetry reports after them: rows
        // (u_f +- omega d_w/2 - r omega_w) = -wheel_slip and (u_l - x_g omega) = lateral_slip.
        let f = plant.contact_forces().expect("contact forces");
        let parts = [
            -f.longitudinal[0] * t.wheel_slip[0],
            -f.longitudinal[1] * t.wheel_slip[1],
            (f.lateral[0] + f.lateral[1]) * t.lateral_slip,
        ];
        let by_parts = DT * parts.iter().sum::<f64>();
        let scale = DT * parts.iter().map(|x| x.abs()).sum::<f64>();
        assert!(
            (t.friction_work - by_parts).abs() <= 1e-12 * scale,
            "{} vs {by_parts}",
            t.friction_work
        );
        coast_work += t.friction_work;
    }
    assert!(sliding > 50, "{sliding}");
    // A sliding wheel's impulse does the work -kappa |P|^2 < 0 (`friction` module docs).
    assert!(coast_work < 0.0, "{coast_work}");
}

/// The same sliding run twice gives the same numbers bit for bit.
#[test]
fn sliding_runs_are_deterministic() {
    let mut robot = Robot::table1().with_cg_offset(0.04);
    robot.contact.friction_coefficient = 0.3;
    let a = manoeuvre(&robot, WheelContact::Coulomb, 2.0, 3.0, 3.0);
    let b = manoeuvre(&robot, WheelContact::Coulomb, 2.0, 3.0, 3.0);
    assert!(a.iter().any(|(_, t)| t.on_cone[0] || t.on_cone[1]));
    for ((ma, ta), (mb, tb)) in a.iter().zip(&b) {
        assert_eq!(format!("{ma:?} {ta:?}"), format!("{mb:?} {tb:?}"));
    }
}

/// Load transfer (c.g. height h = 0.2 m, c.g. x_g = 0.0325 m ahead, caster ahead at 0.14 m):
/// the pitch balance N_c x_c = W x_g - m a_x h lifts the caster once a_x > g x_g / h
/// = 1.59 m/s^2. A 12 V launch at mu = 0.8 accelerates harder than that at first (grip-limited
/// near mu g), so the caster lifts (flagged, load clamped to 0); after 2 s the robot is near its
/// no-load speed, a_x is near 0 and the caster is down again. The three loads always sum to the
/// weight and are never negative.
#[test]
fn a_tall_robot_lifts_its_caster_in_a_hard_launch() {
    let mut robot = robot(0.04, 0.14, 0.8);
    robot.contact.cg_height = 0.2;
    let weight = robot.total_mass() * GRAVITY;
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut lifted = false;
    let mut last = None;
    for _ in 0..2000 {
        plant.step(12.0, 12.0, DT);
        let tel = plant.slip_telemetry().expect("telemetry");
        let l = tel.loads;
        assert!(
            (l.right + l.left + l.caster - weight).abs() < 1e-9 * weight,
            "{l:?}"
        );
        assert!(l.right >= 0.0 && l.left >= 0.0 && l.caster >= 0.0);
        lifted |= tel.lifted[2];
        last = Some(tel);
    }
    assert!(lifted);
    let last = last.expect("ticks");
    assert!(!last.lifted[2] && last.loads.caster > 0.0, "{last:?}");
}

/// The wheel spin balance I_w omega_w' = tau - r F_x holds in both regimes: with one motor step
/// per plant step the mean wheel torque tau over a step is `last_wheel_torques` and F_x the
/// step's mean longitudinal contact force, so I_w (omega_w(t + dt) - omega_w(t)) must equal
/// (tau - r F_x) dt, gripping (mu = 0.8, 2 V and 1.5 V) and sliding (mu = 0.1, 12 V and 8 V).
#[test]
fn wheel_spin_balance_holds_gripping_and_sliding() {
    for (mu, e, sliding) in [(0.8, (2.0, 1.5), false), (0.1, (12.0, 8.0), true)] {
        let robot = robot(0.04, 0.14, mu);
        let (iw, r) = (robot.wheel_inertia, robot.wheel_radius);
        let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
        plant.motor_substeps = 1;
        let mut slid = 0;
        for _ in 0..500 {
            let (wr0, wl0) = plant.wheel_spins();
            plant.step(e.0, e.1, DT);
            let (wr, wl) = plant.wheel_spins();
            let (tr, tl) = plant.last_wheel_torques();
            let f = plant.contact_forces().expect("forces");
            for (dw, tau, fx) in [
                (wr - wr0, tr, f.longitudinal[0]),
                (wl - wl0, tl, f.longitudinal[1]),
            ] {
                let lhs = iw * dw;
                let rhs = (tau - r * fx) * DT;
                let scale = (tau * DT).abs() + (r * fx * DT).abs();
                assert!((lhs - rhs).abs() <= 1e-9 * scale, "mu {mu}: {lhs} vs {rhs}");
            }
            let tel = plant.slip_telemetry().expect("telemetry");
            slid += usize::from(tel.on_cone[0] || tel.on_cone[1]);
        }
        assert_eq!(slid > 400, sliding, "mu {mu}: {slid} sliding steps of 500");
    }
}

/// `steady_turn_forces` with caster rolling resistance (c_rr = 0.05) and a raised c.g., for a
/// c.g. ahead and behind: the forces it returns satisfy the three balances of its docs written
/// out here (the caster force F_c = -c_rr N_c (v, omega x_c) / |(v, omega x_c)| from its
/// definition): F_x,r + F_x,l + F_c,x = m a_x, F_y + F_c,y = m a_y and zero yaw moment about the
/// c.g., -x_g F_y + (d_w/2)(F_x,r - F_x,l) + (x_c - x_g) F_c,y = 0, with
/// a = (-omega^2 x_g, v omega). The drag is a visible part of the longitudinal forces. At
/// v = 0 (the caster has no direction to resist) every force is zero.
///
/// Then the physics plant, started on the turn with the wheel torques r F_x these forces give,
/// holds its speed and yaw rate: over 0.5 s they move by less than a tenth of what the caster
/// drag alone would change them by if the torques did not carry it (c_rr N_c t / m_hat).
#[test]
fn steady_turn_forces_carry_the_caster_drag() {
    let (v, radius) = (0.8, 0.6);
    for (d, x_c) in [(0.04, 0.12), (-0.04, -0.12)] {
        let mut r = robot(d, x_c, 1.0);
        r.contact.caster_rolling_resistance = 0.05;
        r.contact.cg_height = 0.03;
        let f = steady_turn_forces(&r, v, radius);
        let m = r.chassis_mass + 2.0 * r.wheel_mass;
        let xg = r.chassis_mass * d / m;
        let w = v / radius;
        let (ax, ay) = (-w * w * xg, v * w);
        let (cx, cy) = (v, w * x_c);
        let n_c = f.loads.caster;
        assert!(n_c > 0.0, "{f:?}");
        let drag = r.contact.caster_rolling_resistance * n_c;
        let (fcx, fcy) = (-drag * cx / cx.hypot(cy), -drag * cy / cx.hypot(cy));
        let [fr, fl] = f.longitudinal;
        let scale = m * ay.abs().max(ax.abs());
        assert!((fr + fl + fcx - m * ax).abs() < 1e-12 * scale, "{f:?}");
        assert!(
            (f.lateral_total + fcy - m * ay).abs() < 1e-12 * scale,
            "{f:?}"
        );
        let yaw = -xg * f.lateral_total + 0.5 * r.wheel_separation * (fr - fl) + (x_c - xg) * fcy;
        assert!(
            yaw.abs() < 1e-12 * scale * r.wheel_separation,
            "yaw {yaw}: {f:?}"
        );
        assert!(drag > 0.1 * (fr + fl).abs(), "drag {drag} vs {f:?}");
        let still = steady_turn_forces(&r, 0.0, radius);
        assert!(
            still.longitudinal == [0.0, 0.0] && still.lateral_total == 0.0,
            "{still:?}"
        );

        let mut plant = PhysicsPlant::new(r.clone(), Pose::default());
        plant.set_state(v, w, 0.0, 0.0);
        let t = 0.5;
        for _ in 0..(t / DT).round() as usize {
            plant.step_torques(r.wheel_radius * fr, r.wheel_radius * fl, DT);
        }
        let meas = plant.measurement();
        let m_hat = m + 2.0 * r.wheel_inertia / r.wheel_radius.powi(2);
        let dv_drag = drag * t / m_hat;
        assert!(
            (meas.v - v).abs() < 0.1 * dv_drag,
            "d {d}: v {} vs {v}",
            meas.v
        );
        assert!(
            (meas.omega - w).abs() < 0.1 * dv_drag / radius,
            "d {d}: omega {} vs {w}",
            meas.omega
        );
    }
}

/// The steady-turn slide onset of `steady_turn_slide_speed` in closed form and at its defining
/// condition. With the c.g. on the axle, no c.g. height and no caster drag, the caster carries
/// nothing and the wheels no longitudinal force (x_g = 0 in the yaw balance), so the turn grips
/// while m v^2 / R <= mu m g: v* = sqrt(mu g R). Off the axle (c.g. ahead and behind, raised,
/// with caster drag), at v* the lateral force uses exactly the side capacity the two cones leave,
/// |F_y| = sum_i sqrt((mu N_i)^2 - F_x,i^2) (to the 1e-12 m/s bisection), and every
/// |F_x,i| < mu N_i. With a caster drag the wheels cannot carry at any speed, the onset is 0.
#[test]
fn slide_onset_meets_the_grip_condition() {
    // (R = 1e-5 m puts v* = 0.007 m/s below the scan's first step, 0.01 m/s.)
    for (mu, radius) in [(0.5, 0.5), (0.8, 1.5), (0.5, 1e-5)] {
        let r = robot(0.0, 0.14, mu);
        let v_star = steady_turn_slide_speed(&r, radius);
        let want = (mu * GRAVITY * radius).sqrt();
        assert!(
            (v_star - want).abs() < 1e-9,
            "mu {mu}, R {radius}: {v_star} vs {want}"
        );
    }
    for (d, x_c) in [(0.04, 0.12), (-0.04, -0.12)] {
        let mut r = robot(d, x_c, 0.5);
        r.contact.cg_height = 0.03;
        r.contact.caster_rolling_resistance = 0.05;
        let radius = 0.4;
        let v_star = steady_turn_slide_speed(&r, radius);
        let f = steady_turn_forces(&r, v_star, radius);
        let mu = r.contact.friction_coefficient;
        let cones = [mu * f.loads.right, mu * f.loads.left];
        let mut side = 0.0;
        for (fx, c) in f.longitudinal.iter().zip(cones) {
            assert!(fx.abs() < c, "d {d}: {f:?}");
            side += (c * c - fx * fx).sqrt();
        }
        // d|F_y|/dv ~ 2 m v / R ~ 10 N/(m/s) here: 1e-12 m/s of bisection is ~1e-11 N.
        assert!(
            (f.lateral_total.abs() - side).abs() < 1e-9,
            "d {d}: {f:?} vs {side}"
        );
        // A caster drag beyond the wheels' grip: the wheels must push with the drag's
        // longitudinal part c_rr N_c / sqrt(1 + (x_c / R)^2) at every speed (it does not depend
        // on v), far more than mu (N_r + N_l) when c_rr = 100, so no speed grips: exactly 0.
        r.contact.caster_rolling_resistance = 100.0;
        assert_eq!(steady_turn_slide_speed(&r, radius), 0.0, "d {d}");
    }
}

/// Coulomb's law per wheel under lateral load transfer: in a turn past the slide speed with the
/// c.g. 0.1 m high, the outer (right, in a left turn) wheel carries more than the inner one
/// (roll balance: N_r - N_l = 2 m a_y h / d_w), and each wheel's friction force is bounded by
/// mu times its own load, |F_k| <= mu N_k. A friction solve that gave a wheel the other wheel's
/// cone would let the lighter wheel carry mu N of the heavier one.
#[test]
fn each_wheel_is_bounded_by_its_own_load_under_load_transfer() {
    let mu = 0.3;
    let mut robot = robot(0.04, 0.10, mu);
    robot.contact.cg_height = 0.1;
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut pi = PiController::new(&robot, PiGains::D1, DT, Discretization::Tustin);
    let (mut sliding, mut heavier_right) = (0, 0);
    let mut previous = plant.contact_forces().map(|f| f.normal);
    for step in 0..3000 {
        let meas = plant.measurement();
        // 1.5 m/s at 2 rad/s asks for 3 m/s^2 sideways, past mu g = 2.94 m/s^2.
        let (er, el) = pi.voltages(meas.v, meas.omega, 1.5, 2.0);
        plant.step(er, el, DT);
        let f = plant.contact_forces().expect("forces");
        let tel = plant.slip_telemetry().expect("telemetry");
        // The force is the mean over the step's internal contact steps, each inside mu N of
        // its own load, a load computed from the previous internal step's acceleration; the
        // loads reported are the last internal step's. So the bound holds to the loads' change
        // over a step, at most 1 % (during the launch). The other wheel's cone would be off by
        // |N_r - N_l| / N, over 5 % in the steps counted below (more than 1 N of about 20 N).
        for k in 0..2 {
            let force = f.longitudinal[k].hypot(f.lateral[k]);
            let load = previous.map_or(f.normal[k], |p| p[k].max(f.normal[k]));
            assert!(
                force <= mu * load * 1.01,
                "step {step}, wheel {k}: |F| = {force} N beyond mu N = {} N (loads {:?})",
                mu * load,
                f.normal
            );
        }
        previous = Some(f.normal);
        if tel.on_cone.iter().any(|&c| c) {
            sliding += 1;
            if f.normal[0] > f.normal[1] + 1.0 {
                heavier_right += 1;
            }
        }
    }
    // The check ran where it matters: sliding, with the loads more than 1 N apart.
    assert!(sliding > 500, "{sliding} sliding steps");
    assert!(
        heavier_right > 500,
        "{heavier_right} sliding steps with N_r > N_l + 1 N"
    );
}
