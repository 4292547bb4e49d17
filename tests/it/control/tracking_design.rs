//! The tracker's gain design reproduces the paper's numbers (claim C11: k_x = 1.8, k_y = 2.6,
//! k_theta = 2.7 from zeta = 1/sqrt 2, omega_n1 = 1.27, omega_n2 = 3.8, v_r = 2), the linearised
//! error dynamics (13) are Hurwitz for them at every reference curvature of the study, the
//! characteristic polynomial matches eq. (13)'s coefficients, and eq. (6) and the reference
//! geometry follow their closed forms.

use diffdrive::control::tracking::{tracking_errors, TrackingDesign};
use diffdrive::model::Pose;
use diffdrive::reference::{Reference, Segment};
use std::f64::consts::{FRAC_1_SQRT_2, PI};

fn paper_design(omega_r: f64) -> TrackingDesign {
    TrackingDesign {
        zeta_1: FRAC_1_SQRT_2,
        omega_n1: 1.27,
        zeta_2: FRAC_1_SQRT_2,
        omega_n2: 3.8,
        v_r: 2.0,
        omega_r,
    }
}

#[test]
fn c11_gains_come_out_of_the_design() {
    // k_x and k_theta do not depend on omega_r: 2 zeta omega_n1 = 1.796, 2 zeta omega_n2 / v_r
    // = 2.687 (the paper rounds to 1.8 and 2.7).
    let g = paper_design(0.0).gains();
    assert!((g.k_x - 1.8).abs() < 0.005, "k_x = {}", g.k_x);
    assert!((g.k_theta - 2.7).abs() < 0.015, "k_theta = {}", g.k_theta);
    // k_y = (omega_n2^2 - omega_r^2)/v_r^2 is 2.6 only for omega_r = 2.0 rad/s (which the paper
    // does not state): 3.61 at omega_r = 0 and 2.51 at the sharpest corner (pi/3 rad/m at 2 m/s).
    assert!((paper_design(2.0).gains().k_y - 2.6).abs() < 0.01);
    assert!((g.k_y - 3.61).abs() < 1e-12);
}

#[test]
fn error_dynamics_are_hurwitz_at_every_study_curvature() {
    let g = paper_design(2.0).gains();
    for kappa in [0.0, PI / 5.0, PI / 4.0, PI / 3.0] {
        let omega_r = 2.0 * kappa;
        let a = g.error_dynamics(2.0, omega_r);
        for z in a.complex_eigenvalues().iter() {
            assert!(z.re < 0.0, "pole {z} at kappa {kappa}");
        }
        // det(sI - A) coefficients: trace, sum of principal 2x2 minors, determinant.
        let (a2, a1, a0) = g.characteristic_polynomial(2.0, omega_r);
        let minors = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)] + a[(0, 0)] * a[(2, 2)]
            - a[(0, 2)] * a[(2, 0)]
            + a[(1, 1)] * a[(2, 2)]
            - a[(1, 2)] * a[(2, 1)];
        assert!((a2 + a.trace()).abs() < 1e-12);
        assert!((a1 - minors).abs() < 1e-12);
        assert!((a0 + a.determinant()).abs() < 1e-12);
        // Routh: a2 a1 > a0 > 0.
        assert!(a0 > 0.0 && a2 * a1 > a0);
    }
}

#[test]
fn errors_are_in_the_followers_frame() {
    // Follower at the origin heading +y; leader 1 m ahead of it (at (0, 1)) and 0.5 m to its
    // right (x = +0.5): x_e = 1, y_e = -0.5.
    let robot = Pose {
        x: 0.0,
        y: 0.0,
        theta: PI / 2.0,
    };
    let leader = Pose {
        x: 0.5,
        y: 1.0,
        theta: PI / 2.0 + 0.1,
    };
    let (xe, ye, te) = tracking_errors(&leader, &robot);
    assert!((xe - 1.0).abs() < 1e-12 && (ye + 0.5).abs() < 1e-12 && (te - 0.1).abs() < 1e-12);
}

#[test]
fn reference_geometry_follows_closed_forms() {
    // A full circle of radius 2 returns to the start; a quarter circle ends at (R, R) heading
    // pi/2.
    let r = Reference {
        speed: 2.0,
        start: (0.0, 0.0, 0.0),
        segments: vec![Segment::Arc {
            curvature: 0.5,
            angle: 2.0 * PI,
        }],
    };
    let end = r.at_arc_length(r.length());
    assert!(end.pose.x.abs() < 1e-12 && end.pose.y.abs() < 1e-12);
    let q = r.at_arc_length(PI);
    assert!((q.pose.x - 2.0).abs() < 1e-12 && (q.pose.y - 2.0).abs() < 1e-12);
    assert!((q.pose.theta - PI / 2.0).abs() < 1e-12);
    assert!((q.omega_r - 1.0).abs() < 1e-12);
    // Right turn (negative curvature) mirrors it.
    let m = Reference {
        segments: vec![
            Segment::Line { length: 1.0 },
            Segment::Arc {
                curvature: -0.5,
                angle: PI / 2.0,
            },
        ],
        ..r.clone()
    };
    let e = m.at_arc_length(1.0 + PI);
    assert!((e.pose.x - 3.0).abs() < 1e-12 && (e.pose.y + 2.0).abs() < 1e-12);
    // Bad references are named.
    let bad = Reference {
        speed: 0.0,
        start: (0.0, 0.0, 0.0),
        segments: vec![
            Segment::Line { length: 0.0 },
            Segment::Arc {
                curvature: f64::INFINITY,
                angle: 1.0,
            },
        ],
    };
    let fields: Vec<_> = bad
        .validate()
        .iter()
        .map(|b| (b.segment, b.field))
        .collect();
    assert_eq!(
        fields,
        vec![(None, "speed"), (Some(0), "length"), (Some(1), "curvature")]
    );
}

/// The values no design parameter or gain may take: each must be finite and positive.
const NOT_FINITE_POSITIVE: [f64; 5] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -1.0];

/// Each design parameter and each gain, set alone to a non-finite or non-positive value, is
/// the one field the validation names; the paper's design and its gains pass. omega_r may be
/// zero or negative but not |omega_r| >= omega_n2, where k_y = (omega_n2^2 - omega_r^2)/v_r^2
/// would not be positive.
#[test]
fn validation_names_each_bad_field_and_only_it() {
    let names = |v: Vec<(&'static str, String)>| v.into_iter().map(|(f, _)| f).collect::<Vec<_>>();
    let good = paper_design(0.0);
    assert!(good.validate().is_empty());
    assert!(good.gains().validate().is_empty());
    for field in ["zeta_1", "omega_n1", "zeta_2", "omega_n2", "v_r"] {
        for bad in NOT_FINITE_POSITIVE {
            let mut d = good;
            match field {
                "zeta_1" => d.zeta_1 = bad,
                "omega_n1" => d.omega_n1 = bad,
                "zeta_2" => d.zeta_2 = bad,
                "omega_n2" => d.omega_n2 = bad,
                _ => d.v_r = bad,
            }
            let got = names(d.validate());
            // A bad omega_n2 also leaves no room below it for omega_r = 0 unless it is +inf
            // or NaN (both comparisons with NaN are false).
            let also_omega_r = field == "omega_n2" && bad <= 0.0;
            let want: Vec<&str> = if also_omega_r {
                vec![field, "omega_r"]
            } else {
                vec![field]
            };
            assert_eq!(got, want, "{field} = {bad}");
        }
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            names(paper_design(bad).validate()),
            ["omega_r"],
            "omega_r = {bad}"
        );
    }
    // The k_y > 0 boundary |omega_r| < omega_n2, from both sides and at both signs.
    for w in [3.8, -3.8, 3.9, -3.9] {
        assert_eq!(
            names(paper_design(w).validate()),
            ["omega_r"],
            "omega_r = {w}"
        );
    }
    for w in [3.79, -3.79, -1.0] {
        assert!(paper_design(w).validate().is_empty(), "omega_r = {w}");
        assert!(
            paper_design(w).gains().validate().is_empty(),
            "omega_r = {w}"
        );
    }
    let gains = good.gains();
    for field in ["k_x", "k_y", "k_theta"] {
        for bad in NOT_FINITE_POSITIVE {
            let mut g = gains;
            match field {
                "k_x" => g.k_x = bad,
                "k_y" => g.k_y = bad,
                _ => g.k_theta = bad,
            }
            assert_eq!(names(g.validate()), [field], "{field} = {bad}");
        }
    }
}

/// omega_n2 = sqrt(omega_r^2 + k_y v_r^2): at the design's own (v_r, omega_r) it is the design's
/// omega_n2 (k_y was chosen so), elsewhere the closed form; and the guideline warnings of eqs.
/// (14-15), 0 < k_x < B_v/5 and 0 < omega_n2 < B_omega/5, each on both sides of its bound.
#[test]
fn lateral_bandwidth_and_guideline_warnings_follow_eqs_14_15() {
    let d = paper_design(2.0);
    let g = d.gains();
    assert!((g.lateral_bandwidth(2.0, 2.0) - 3.8).abs() < 1e-12);
    // At 1 m/s on a straight line: sqrt(k_y) with k_y = (3.8^2 - 2^2)/2^2 = 2.61.
    assert!((g.lateral_bandwidth(1.0, 0.0) - 2.61f64.sqrt()).abs() < 1e-12);
    assert!((g.lateral_bandwidth(1.5, -1.0) - (1.0 + 2.61 * 2.25f64).sqrt()).abs() < 1e-12);
    let (k_x, wn2) = (g.k_x, 3.8);
    let warn = |b_v: f64, b_w: f64| g.guideline_warnings(2.0, 2.0, b_v, b_w);
    let above = 1.0 + 1e-9;
    let below = 1.0 - 1e-9;
    // Both bounds met just inside: no warning.
    assert!(warn(5.0 * k_x * above, 5.0 * wn2 * above).is_empty());
    // Each broken just outside, alone and together.
    let w = warn(5.0 * k_x * below, 5.0 * wn2 * above);
    assert!(w.len() == 1 && w[0].contains("eq. 14"), "{w:?}");
    let w = warn(5.0 * k_x * above, 5.0 * wn2 * below);
    assert!(w.len() == 1 && w[0].contains("eq. 15"), "{w:?}");
    assert_eq!(warn(5.0 * k_x * below, 5.0 * wn2 * below).len(), 2);
    // A non-positive k_x breaks eq. (14) whatever B_v is, zero included.
    for k in [-k_x, 0.0] {
        let mut neg = g;
        neg.k_x = k;
        let w = neg.guideline_warnings(2.0, 2.0, 1e6, 1e6);
        assert!(w.len() == 1 && w[0].contains("eq. 14"), "k_x = {k}: {w:?}");
    }
    // At rest on a straight line omega_n2 = 0, which breaks 0 < omega_n2 (eq. 15).
    let w = g.guideline_warnings(0.0, 0.0, 1e6, 1e6);
    assert!(w.len() == 1 && w[0].contains("eq. 15"), "{w:?}");
}
