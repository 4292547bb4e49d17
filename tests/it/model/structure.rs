//! The paper's structural claims about its models: d = 0 decouples eq. (2) and eq. (3) (claim
//! C1); the closed-form eigenvalues of eq. (2) and their sign (C2); and the facts measured in
//! docs/paper-notes.md (with k_b = 0 the d = -0.04 m robot at omega_eq = 1.2 loses stability near
//! v_eq = 1.35 m/s, RHP pole about 1.39 at v_eq = 2; with Table I's k_b it is stable at (2, 1.2)).

use diffdrive::model::{mechanical_eigenvalues, LinearDynamics, LpvPlant};
use diffdrive::robot::Robot;

fn max_real_pole(robot: &Robot, v: f64, w: f64) -> f64 {
    LpvPlant::new(robot, v, w)
        .a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn no_back_emf(d: f64) -> Robot {
    let mut r = Robot::table1().with_cg_offset(d);
    r.motor.back_emf_constant = 0.0;
    r
}

#[test]
fn c1_zero_offset_decouples_the_plant() {
    let robot = Robot::table1().with_cg_offset(0.0);
    for (v, w) in [(2.0, 1.2), (4.0, -3.0)] {
        let lin = LinearDynamics::new(&robot, v, w);
        assert_eq!(
            lin.a,
            nalgebra::Matrix2::zeros(),
            "eq. (2) A is zero at d = 0"
        );
        assert_eq!(lin.e, nalgebra::Vector2::zeros());
        let p = LpvPlant::new(&robot, v, w);
        // No mechanical cross-coupling: v' does not see omega and omega' does not see v.
        assert_eq!(p.a[(0, 1)], 0.0);
        assert_eq!(p.a[(1, 0)], 0.0);
        // In (e_bar, delta_e) coordinates the plant is block diagonal: the common-mode current
        // (i_r + i_l) is driven only by v and e_bar, the differential one only by omega and
        // delta_e. Check with the transformed state (v, omega, i_r + i_l, i_r - i_l).
        let t = nalgebra::Matrix4::new(
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, -1.0,
        );
        let a = t * p.a * t.try_inverse().unwrap();
        let b = t * p.b;
        for (i, j) in [
            (0, 1),
            (0, 3),
            (1, 0),
            (1, 2),
            (2, 1),
            (2, 3),
            (3, 0),
            (3, 2),
        ] {
            assert!(a[(i, j)].abs() < 1e-9, "A[{i},{j}] = {}", a[(i, j)]);
        }
        assert!(b[(2, 1)].abs() < 1e-12 && b[(3, 0)].abs() < 1e-12);
    }
}

#[test]
fn c2_closed_form_eigenvalues_match_and_have_the_sign_of_minus_d() {
    for d in [0.04, 0.01, -0.01, -0.04] {
        for (v, w) in [(2.0, 1.2), (0.3, 2.0), (5.0, 0.5)] {
            let robot = Robot::table1().with_cg_offset(d);
            let formula = mechanical_eigenvalues(&robot, v, w);
            let numeric = LinearDynamics::new(&robot, v, w).a.complex_eigenvalues();
            let mut f: Vec<_> = formula.iter().map(|z| (z.re, z.im.abs())).collect();
            let mut n: Vec<_> = numeric.iter().map(|z| (z.re, z.im.abs())).collect();
            f.sort_by(|a, b| a.partial_cmp(b).unwrap());
            n.sort_by(|a, b| a.partial_cmp(b).unwrap());
            for (a, b) in f.iter().zip(&n) {
                assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
            }
            let all_left = f.iter().all(|z| z.0 < 0.0);
            let all_right = f.iter().all(|z| z.0 > 0.0);
            assert!(
                if d > 0.0 { all_left } else { all_right },
                "d={d} v={v} w={w}"
            );
        }
    }
}

#[test]
fn without_back_emf_p2_loses_stability_near_1_35_m_per_s() {
    let robot = no_back_emf(-0.04);
    // Bisection on v_eq for the sign change of the largest real part.
    let (mut lo, mut hi) = (0.1, 5.0);
    assert!(max_real_pole(&robot, lo, 1.2) < 0.0 && max_real_pole(&robot, hi, 1.2) > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if max_real_pole(&robot, mid, 1.2) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // docs/paper-notes.md: "about 1.35 m/s" (the paper's C4 number); measured there to 2 digits.
    assert!((lo - 1.35).abs() < 0.02, "marginal v_eq = {lo}");
    // docs/paper-notes.md: RHP pole "about 1.39" at v_eq = 2 (the paper prints 1.15).
    let p = max_real_pole(&robot, 2.0, 1.2);
    assert!((p - 1.39).abs() < 0.01, "RHP pole {p}");
}

#[test]
fn with_table1_back_emf_p2_is_stable_at_the_paper_operating_point() {
    // docs/paper-notes.md: the back-EMF path adds ~25 1/s of yaw damping, so P2 is stable at
    // (2, 1.2) and only becomes unstable above roughly 13 m/s.
    let robot = Robot::table1().with_cg_offset(-0.04);
    assert!(max_real_pole(&robot, 2.0, 1.2) < 0.0);
    assert!(max_real_pole(&robot, 10.0, 1.2) < 0.0);
    assert!(max_real_pole(&robot, 16.0, 1.2) > 0.0);
}
