//! An independent model of the robot for the claim tests, written from the physics and not from
//! the code under test: the offset-c.g. rigid body of eq. (2) with both DC motors of Section II
//! (armature l_a i' = e - r_a i - k_b k_g w_wheel, wheel torque k_t k_g i - beta k_g^2 w_wheel),
//! linearised by central differences (exact for these quadratic terms up to rounding), the
//! characteristic polynomial by Faddeev-LeVerrier, its real roots by bisection, stability by
//! the Routh-Hurwitz conditions of a quartic, and frequency responses by complex solves.

#![allow(dead_code)]

use diffdrive::robot::Robot;
use diffdrive::study::claims::Claim;
use diffdrive::study::verdict::Verdict;
use nalgebra::{Complex, Matrix2, Matrix4, Matrix4x2, Vector4};

/// x' = f(x, e_r, e_l) for x = (v, omega, i_r, i_l).
pub fn f(r: &Robot, x: &Vector4<f64>, e_r: f64, e_l: f64) -> Vector4<f64> {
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
        (e_r - m.resistance * ir - m.back_emf_constant * m.gear_ratio * wr) / m.inductance,
        (e_l - m.resistance * il - m.back_emf_constant * m.gear_ratio * wl) / m.inductance,
    )
}

/// A of the linearisation at (v, omega) (the currents do not enter A: f is affine in them).
pub fn jacobian(r: &Robot, v: f64, w: f64) -> Matrix4<f64> {
    let x0 = Vector4::new(v, w, 0.3, -0.2);
    let mut a = Matrix4::zeros();
    for j in 0..4 {
        let h = 1e-5;
        let mut xp = x0;
        let mut xm = x0;
        xp[j] += h;
        xm[j] -= h;
        let col = (f(r, &xp, 0.0, 0.0) - f(r, &xm, 0.0, 0.0)) / (2.0 * h);
        a.set_column(j, &col);
    }
    a
}

/// B for the inputs (e_bar, delta_e), with e_r = e_bar + delta_e / 2, e_l = e_bar - delta_e / 2
/// (e_bar the mean voltage, delta_e the difference), by differences of f (exact: f is affine in
/// the voltages).
pub fn input_matrix(r: &Robot) -> Matrix4x2<f64> {
    let x0 = Vector4::new(1.0, 0.5, 0.3, -0.2);
    let base = f(r, &x0, 0.0, 0.0);
    let mut b = Matrix4x2::zeros();
    b.set_column(0, &(f(r, &x0, 1.0, 1.0) - base));
    b.set_column(1, &(f(r, &x0, 0.5, -0.5) - base));
    b
}

/// det(sI - A) = s^4 + c[0] s^3 + c[1] s^2 + c[2] s + c[3] (Faddeev-LeVerrier).
pub fn charpoly(a: &Matrix4<f64>) -> [f64; 4] {
    let mut c = [0.0; 4];
    let mut m = Matrix4::identity();
    for k in 1..=4 {
        let am = a * m;
        c[k - 1] = -am.trace() / k as f64;
        m = am + Matrix4::identity() * c[k - 1];
    }
    c
}

pub fn eval(c: &[f64; 4], s: f64) -> f64 {
    (((s + c[0]) * s + c[1]) * s + c[2]) * s + c[3]
}

/// Routh-Hurwitz for s^4 + a1 s^3 + a2 s^2 + a3 s + a4: every root in the open left half plane
/// iff all a_i > 0, a1 a2 > a3 and a1 a2 a3 > a3^2 + a1^2 a4.
pub fn hurwitz_stable(r: &Robot, v: f64, w: f64) -> bool {
    let [a1, a2, a3, a4] = charpoly(&jacobian(r, v, w));
    a1 > 0.0
        && a2 > 0.0
        && a3 > 0.0
        && a4 > 0.0
        && a1 * a2 > a3
        && a1 * a2 * a3 > a3 * a3 + a1 * a1 * a4
}

pub fn bisect(mut lo: f64, mut hi: f64, g: impl Fn(f64) -> f64) -> f64 {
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
pub fn largest_real_root(r: &Robot, v: f64, w: f64) -> Option<f64> {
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

/// Lowest v_eq in (0, 20] where a real pole crosses into the RHP at omega = 1.2: the constant
/// term det(-A) of the characteristic polynomial changes sign there.
pub fn onset(r: &Robot) -> f64 {
    let c0 = |v: f64| charpoly(&jacobian(r, v, 1.2))[3];
    let mut v = 0.01;
    while c0(v + 0.01) * c0(0.01) > 0.0 {
        v += 0.01;
        assert!(v < 20.0, "no onset below 20 m/s");
    }
    bisect(v, v + 0.01, c0)
}

/// The DC gain -C A^-1 B from (e_bar, delta_e) to (v, omega).
pub fn dc_gain(r: &Robot, v: f64, w: f64) -> Matrix2<f64> {
    let a = jacobian(r, v, w);
    let x = a.try_inverse().expect("A invertible") * input_matrix(r);
    -x.fixed_rows::<2>(0).into_owned()
}

/// P(j omega) = C (j omega I - A)^-1 B.
pub fn plant_at(r: &Robot, v: f64, w: f64, omega: f64) -> Matrix2<Complex<f64>> {
    let a = jacobian(r, v, w).map(|x| Complex::new(x, 0.0));
    let m = Matrix4::<Complex<f64>>::identity() * Complex::new(0.0, omega) - a;
    let b = input_matrix(r).map(|x| Complex::new(x, 0.0));
    let x = m.lu().solve(&b).expect("j omega not a pole");
    x.fixed_rows::<2>(0).into_owned()
}

/// Singular values (largest, smallest) of a complex 2x2 in closed form:
/// sigma^2 = (F +- sqrt(F^2 - 4 |det|^2)) / 2 with F the squared Frobenius norm.
pub fn sigma2x2(g: &Matrix2<Complex<f64>>) -> (f64, f64) {
    let fro: f64 = g.iter().map(|z| z.norm_sqr()).sum();
    let det = (g[(0, 0)] * g[(1, 1)] - g[(0, 1)] * g[(1, 0)]).norm();
    let disc = (fro * fro - 4.0 * det * det).max(0.0).sqrt();
    (
        (0.5 * (fro + disc)).sqrt(),
        (0.5 * (fro - disc)).max(0.0).sqrt(),
    )
}

/// Table I, and Table I with k_b = 0.
pub fn worlds() -> [(&'static str, Robot); 2] {
    let table1 = Robot::table1();
    let mut no_kb = table1.clone();
    no_kb.motor.back_emf_constant = 0.0;
    [("table1", table1), ("k_b = 0", no_kb)]
}

/// The lpv entry (plant name, value, verdict, note) of claim `id`.
pub fn claim<'a>(
    cs: &'a [Claim],
    id: &str,
) -> &'a (&'static str, serde_json::Value, Verdict, String) {
    &cs.iter().find(|c| c.id == id).unwrap().plants[0]
}

/// Ok when all `passed` of `total` sub-checks pass, partly when some, does not hold when none.
pub fn counts(passed: usize, total: usize) -> Verdict {
    match passed {
        0 => Verdict::DoesNotHold,
        p if p == total => Verdict::Holds,
        _ => Verdict::Partly,
    }
}
