//! The model claims of `study::claims` (C4, C8, C11, C16) for both robot worlds (Table I, and
//! Table I with k_b = 0), against values derived in this file independently of the code under
//! test: the robot's equations of motion written out from the physics (offset-c.g. rigid body,
//! eq. (2), with both DC motors of Section II: armature l_a i' = e - r_a i - k_b k_g w_wheel,
//! wheel torque k_t k_g i - beta k_g^2 w_wheel), linearised by central differences (exact for
//! these quadratic terms up to rounding), the characteristic polynomial by Faddeev-LeVerrier,
//! and its real roots / sign changes by bisection.

use diffdrive::robot::Robot;
use diffdrive::study::claims::{model_claims, C11_TOLERANCE};
use diffdrive::study::verdict::Verdict;
use nalgebra::{Matrix4, Vector4};

/// x' = f(x) for x = (v, omega, i_r, i_l) at zero voltage (the input does not enter A).
fn f(r: &Robot, x: &Vector4<f64>) -> Vector4<f64> {
    let (v, w, ir, il) = (x[0], x[1], x[2], x[3]);
    let m = &r.motor;
    let (rad, dw, d) = (r.wheel_radius, r.wheel_separation, r.cg_offset);
    let mass = r.chassis_mass + 2.0 * r.wheel_mass;
    // Wheel spin inertia adds I_w / r^2 per wheel to the mass, I_w (d_w/2)^2 / r^2 per wheel to yaw.
    let m_eff = mass + 2.0 * r.wheel_inertia / (rad * rad);
    let i_eff = r.yaw_inertia + 2.0 * r.wheel_inertia * (dw / 2.0).powi(2) / (rad * rad);
    let (wr, wl) = ((v + w * dw / 2.0) / rad, (v - w * dw / 2.0) / rad);
    let torque = |i: f64, ww: f64| {
        m.torque_constant * m.gear_ratio * i - m.damping * m.gear_ratio.powi(2) * ww
    };
    let (tr, tl) = (torque(ir, wr), torque(il, wl));
    let force = (tr + tl) / rad;
    let yaw = (tr - tl) * dw / (2.0 * rad);
    let mcd = r.chassis_mass * d;
    Vector4::new(
        (force + mcd * w * w) / m_eff,
        (yaw - mcd * w * v) / i_eff,
        (-m.resistance * ir - m.back_emf_constant * m.gear_ratio * wr) / m.inductance,
        (-m.resistance * il - m.back_emf_constant * m.gear_ratio * wl) / m.inductance,
    )
}

fn jacobian(r: &Robot, v: f64, w: f64) -> Matrix4<f64> {
    let x0 = Vector4::new(v, w, 0.3, -0.2);
    let mut a = Matrix4::zeros();
    for j in 0..4 {
        let h = 1e-5;
        let mut xp = x0;
        let mut xm = x0;
        xp[j] += h;
        xm[j] -= h;
        let col = (f(r, &xp) - f(r, &xm)) / (2.0 * h);
        a.set_column(j, &col);
    }
    a
}

/// det(sI - A) = s^4 + c[0] s^3 + c[1] s^2 + c[2] s + c[3] (Faddeev-LeVerrier).
fn charpoly(a: &Matrix4<f64>) -> [f64; 4] {
    let mut c = [0.0; 4];
    let mut m = Matrix4::identity();
    for k in 1..=4 {
        let am = a * m;
        c[k - 1] = -am.trace() / k as f64;
        m = am + Matrix4::identity() * c[k - 1];
    }
    c
}

fn eval(c: &[f64; 4], s: f64) -> f64 {
    (((s + c[0]) * s + c[1]) * s + c[2]) * s + c[3]
}

fn bisect(mut lo: f64, mut hi: f64, g: impl Fn(f64) -> f64) -> f64 {
    let glo = g(lo);
    assert!(glo * g(hi) <= 0.0, "no sign change on [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (g(mid) > 0.0) == (glo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The largest real root of the characteristic polynomial: scan down from 1e3 for a sign change.
fn largest_real_root(r: &Robot, v: f64, w: f64) -> Option<f64> {
    let c = charpoly(&jacobian(r, v, w));
    let mut s: f64 = 1e3;
    while s > -1e4 {
        let next = s - 1e-2 * s.abs().max(1.0);
        if eval(&c, s) * eval(&c, next) <= 0.0 {
            return Some(bisect(next, s, |x| eval(&c, x)));
        }
        s = next;
    }
    None
}

/// Lowest v_eq in (0, 20] where a real pole crosses into the RHP at d = -0.04, omega = 1.2:
/// the constant term det(-A) of the characteristic polynomial changes sign there.
fn onset(r: &Robot) -> f64 {
    let c0 = |v: f64| charpoly(&jacobian(r, v, 1.2))[3];
    let mut v = 0.01;
    while c0(v + 0.01) * c0(0.01) > 0.0 {
        v += 0.01;
        assert!(v < 20.0, "no onset below 20 m/s");
    }
    bisect(v, v + 0.01, c0)
}

fn worlds() -> [(&'static str, Robot); 2] {
    let table1 = Robot::table1();
    let mut no_kb = table1.clone();
    no_kb.motor.back_emf_constant = 0.0;
    [("table1", table1), ("k_b = 0", no_kb)]
}

fn claim<'a>(
    cs: &'a [diffdrive::study::claims::Claim],
    id: &str,
) -> &'a (&'static str, serde_json::Value, Verdict, String) {
    &cs.iter().find(|c| c.id == id).unwrap().plants[0]
}

#[test]
fn independent_values_are_the_ones_the_issue_quotes() {
    // Issue 17's figures: onset 13.35 m/s with Table I's k_b and 1.354 m/s with k_b = 0 (d = -0.04,
    // omega = 1.2); RHP pole 1.3926 at v = 2 with k_b = 0.
    let [(_, t1), (_, nk)] = worlds();
    let p2 = |r: &Robot| r.clone().with_cg_offset(-0.04);
    assert!(
        (onset(&p2(&t1)) - 13.35).abs() < 0.005,
        "{}",
        onset(&p2(&t1))
    );
    assert!(
        (onset(&p2(&nk)) - 1.354).abs() < 0.0005,
        "{}",
        onset(&p2(&nk))
    );
    let pole = largest_real_root(&p2(&nk), 2.0, 1.2).unwrap();
    assert!((pole - 1.3926).abs() < 5e-5, "{pole}");
}

#[test]
fn c4_onset_and_c8_pole_match_the_independent_model_in_both_worlds() {
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let p2 = robot.clone().with_cg_offset(-0.04);
        let want_onset = onset(&p2);
        let (_, value, verdict, _) = claim(&cs, "C4");
        let got = value["onset_v_for_d_minus_0_04"].as_f64().unwrap();
        assert!(
            (got - want_onset).abs() < 1e-6 * want_onset,
            "{name}: C4 onset {got} vs {want_onset}"
        );
        // The paper's 1.35 m/s within 10 %: so for k_b = 0 only (1.354); with Table I's k_b
        // (13.35) that part fails, so C4 cannot hold there.
        if want_onset < 1.485 {
            assert_ne!(*verdict, Verdict::DoesNotHold, "{name}");
        } else {
            assert_ne!(*verdict, Verdict::Holds, "{name}");
        }
        let (_, value, verdict, _) = claim(&cs, "C8");
        let got = value["max_real_pole"].as_f64().unwrap();
        match largest_real_root(&p2, 2.0, 1.2) {
            Some(want) if want > 0.0 => {
                assert!((got - want).abs() < 1e-6, "{name}: C8 pole {got} vs {want}");
                // 1.39 is outside 10 % of the paper's 1.15: unstable but not at 1.15.
                let want_v = if (want - 1.15).abs() < 0.115 {
                    Verdict::Holds
                } else {
                    Verdict::Partly
                };
                assert_eq!(*verdict, want_v, "{name}");
            }
            _ => {
                assert!(got < 0.0, "{name}: C8 pole {got}");
                assert_eq!(*verdict, Verdict::DoesNotHold, "{name}");
            }
        }
    }
}

#[test]
fn c11_is_computed_from_the_gains() {
    // Hand: k_x = 2 (1/sqrt 2) 1.27 = 1.796; k_theta = 2 (1/sqrt 2) 3.8 / 2 = 2.687;
    // k_y = 3.8^2 / 2^2 = 3.61 at omega_r = 0 (2.61 at omega_r = 2). Against 1.8, 2.6, 2.7
    // within 0.05: k_x and k_theta agree, k_y does not, so two of three parts: partly.
    assert_eq!(C11_TOLERANCE, 0.05);
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C11");
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((value["k_x"].as_f64().unwrap() - 2.0 * s * 1.27).abs() < 1e-12);
        assert!((value["k_theta"].as_f64().unwrap() - s * 3.8).abs() < 1e-12);
        assert!((value["k_y_at_omega_r_0"].as_f64().unwrap() - 3.61).abs() < 1e-12);
        assert!((value["k_y_at_omega_r_2"].as_f64().unwrap() - 2.61).abs() < 1e-12);
        assert_eq!(*verdict, Verdict::Partly, "{name}");
    }
}

#[test]
fn c16_is_arithmetic_on_the_bandwidths() {
    // 2 pi 15 = 94.25 rad/s; Table II's largest bandwidth 19.05: 5x = 95.25 (fails by 1 rad/s),
    // 10x = 190.5 (fails). With our bandwidths 9 and 18: 5x = 90 passes, 10x = 180 fails.
    let robot = Robot::table1();
    let cs = model_claims(&robot, None);
    assert_eq!(claim(&cs, "C16").2, Verdict::DoesNotHold);
    let cs = model_claims(&robot, Some([(9.0, 18.0), (9.0, 17.0)]));
    assert_eq!(claim(&cs, "C16").2, Verdict::Partly);
    let cs = model_claims(&robot, Some([(1.0, 2.0), (1.0, 2.0)]));
    assert_eq!(claim(&cs, "C16").2, Verdict::Partly);
}
