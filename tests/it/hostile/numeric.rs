//! Hostile input in the numerical layer: extreme but finite matrices give an
//! error or a correct value (never a panic or a hang), robots with extreme finite fields and
//! operating points far outside physics are refused with exit status 2 and a located message,
//! and the limits do not refuse the paper's robots.

use diffdrive::linear::{
    bandwidth, eigenvalues, expm, hinf_norm, sigma_max, singular_values, StateSpace,
};
use diffdrive::model::{check_operating_point, Blame, LpvPlant};
use diffdrive::robot::Robot;
use nalgebra::{Complex, DMatrix};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn diffdrive(args: &[&str]) -> (Output, Duration) {
    let t = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (o, t.elapsed())
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

// ---- SVDs of finite matrices with huge entries ----

#[test]
fn singular_values_of_huge_finite_entries_are_exact_not_a_panic() {
    // diag(3e300, 4e300) padded to 2x3: singular values are the diagonal moduli (closed form);
    // the unscaled SVD squares 4e300 to infinity and nalgebra panics "Singular value was NaN".
    let c = |x: f64| Complex::new(x, 0.0);
    let z = c(0.0);
    let g = DMatrix::from_row_slice(2, 3, &[c(3e300), z, z, z, c(-4e300), z]);
    let sv = singular_values(&g);
    assert!(rel(sv[0], 4e300) < 1e-14, "{sv:?}");
    assert!(rel(sv[1], 3e300) < 1e-14, "{sv:?}");
    // A 3x3 complex matrix (the general SVD path): a rotation times diag(1e305, 1e300, 0) has
    // those singular values.
    let (s, co) = (0.6, 0.8);
    let g = DMatrix::from_row_slice(
        3,
        3,
        &[
            c(co * 1e305),
            c(-s * 1e300),
            z,
            c(s * 1e305),
            c(co * 1e300),
            z,
            z,
            z,
            z,
        ],
    );
    assert!(rel(sigma_max(&g), 1e305) < 1e-14);
}

#[test]
fn hinf_norm_of_a_huge_gain_system_is_its_closed_form() {
    // G(s) = k / (s + 1) with k = 1e300: the H-infinity norm is |G(0)| = 1e300 at omega = 0.
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1e300),
        DMatrix::from_element(1, 1, 0.0),
    )
    .unwrap();
    match hinf_norm(&sys) {
        Ok(n) => assert!(rel(n.gamma, 1e300) < 1e-8, "{n:?}"),
        // gamma^2 overflows in the level-set test: an error is acceptable, a panic is not.
        Err(e) => assert!(e.to_string().contains("non-finite"), "{e}"),
    }
}

// ---- bounded iterations on extreme matrices ----

#[test]
fn eigenvalues_of_huge_entries_are_scaled_back_exactly() {
    // [[0, 1e300], [1e300, 0]] has eigenvalues -1e300 and +1e300 (closed form); without the
    // power-of-two scaling the QR step forms 1e300 * 1e300 = inf.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1e300, 1e300, 0.0]);
    let e = eigenvalues(&a).unwrap();
    assert!(
        rel(e[0].re, -1e300) < 1e-14 && rel(e[1].re, 1e300) < 1e-14,
        "{e:?}"
    );
    // A 3x3 companion-like matrix scaled by 2^-1000: triangular, so its eigenvalues are its
    // diagonal (1, 2, 3) times the scale.
    let k = 2f64.powi(-1000);
    let a = DMatrix::from_row_slice(3, 3, &[k, k, k, 0.0, 2.0 * k, k, 0.0, 0.0, 3.0 * k]);
    let e = eigenvalues(&a).unwrap();
    for (z, want) in e.iter().zip([1.0, 2.0, 3.0]) {
        assert!(rel(z.re, want * k) < 1e-12, "{e:?}");
    }
}

#[test]
fn eigenvalues_near_f64_max_are_exact_or_an_overflow_error() {
    // [[x, x], [-x, x]] has eigenvalues x (1 +- j) (closed form): representable for x = 1.7e308.
    let x = 1.7e308;
    let t = Instant::now();
    let e = eigenvalues(&DMatrix::from_row_slice(2, 2, &[x, x, -x, x])).unwrap();
    for z in &e {
        assert!(rel(z.re, x) < 1e-14 && rel(z.im.abs(), x) < 1e-14, "{e:?}");
    }
    // [[x, x], [x, x]] has eigenvalues 0 and 2x = 3.4e308 > f64::MAX: an error, not inf/NaN.
    let r = eigenvalues(&DMatrix::from_element(2, 2, x));
    assert!(r.unwrap_err().to_string().contains("overflow"));
    assert!(t.elapsed() < Duration::from_secs(1));
}

#[test]
fn expm_of_an_overflowing_norm_is_an_error_at_once() {
    // The 1-norm is 2 * 1e308 = inf: the scaling exponent would be infinite.
    let t = Instant::now();
    let a = DMatrix::from_element(2, 2, 1e308);
    assert!(expm(&a).is_err());
    assert!(t.elapsed() < Duration::from_secs(1));
}

#[test]
fn bandwidth_search_over_too_many_decades_is_refused() {
    // Poles at -1e-40 and -1e40: the grid would span 84 decades (8 401 points).
    let a = DMatrix::from_row_slice(2, 2, &[-1e-40, 0.0, 0.0, -1e40]);
    let sys = StateSpace::new(
        a,
        DMatrix::from_column_slice(2, 1, &[1.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1e-40, 1.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let e = bandwidth(&sys, -3.0).unwrap_err();
    assert!(e.to_string().contains("decades"), "{e}");
}

// ---- robot and operating-point limits ----

#[test]
fn derived_constants_are_the_entries_of_the_plant_at_rest() {
    // Independent computation: LpvPlant::new(robot, 0, 0) builds A_p and B_p from eq. (3);
    // Robot::derived_constants states the same entries in closed form.
    let r = Robot::table1();
    let p = LpvPlant::new(&r, 0.0, 0.0);
    let k = r.derived_constants();
    let find = |prefix: &str| k.iter().find(|c| c.name.starts_with(prefix)).unwrap().value;
    assert!(rel(find("A_p[v][i]"), p.a[(0, 2)]) < 1e-15);
    assert!(rel(find("A_p[omega][i]"), p.a[(1, 2)]) < 1e-15);
    assert!(rel(find("A_p[i][v]"), -p.a[(2, 0)]) < 1e-15);
    assert!(rel(find("A_p[i][omega]"), -p.a[(2, 1)]) < 1e-15);
    assert!(rel(find("input gain"), p.b[(2, 0)]) < 1e-15);
    assert!(rel(find("damping rate 2"), -p.a[(0, 0)]) < 1e-15);
    assert!(rel(find("damping rate d_w"), -p.a[(1, 1)]) < 1e-15);
    // Table I: l_a / r_a = 1.729e-3 / 3.01 s.
    assert!(rel(find("electrical"), 1.729e-3 / 3.01) < 1e-15);
}

#[test]
fn the_paper_robots_pass_every_limit() {
    for d in [-0.06, -0.04, 0.0, 0.025, 0.04, 0.06] {
        let r = Robot::table1().with_cg_offset(d);
        assert!(r.validate().is_empty(), "d = {d}: {:?}", r.validate());
        // The inner-loop operating points of the paper and of the maps (v up to 5 m/s).
        for v in [0.5, 2.0, 5.0] {
            assert_eq!(
                check_operating_point(&r, v, 1.2, true),
                Ok(()),
                "d = {d}, v = {v}"
            );
        }
    }
}

#[test]
fn extreme_finite_robot_fields_are_blamed_on_that_field() {
    type Mutate = fn(&mut Robot);
    let cases: [(&str, Mutate); 6] = [
        ("motor.inductance", |r| r.motor.inductance = 1e-200),
        ("motor.resistance", |r| r.motor.resistance = 1e200),
        ("motor.gear_ratio", |r| r.motor.gear_ratio = 1e80),
        ("motor.back_emf_constant", |r| {
            r.motor.back_emf_constant = 1e150
        }),
        ("motor.torque_constant", |r| r.motor.torque_constant = 1e308),
        ("wheel_radius", |r| r.wheel_radius = 1e-9),
    ];
    for (field, mutate) in cases {
        let mut r = Robot::table1();
        mutate(&mut r);
        let bad = r.validate();
        assert_eq!(
            bad.first().map(|b| b.field.as_str()),
            Some(field),
            "{bad:?}"
        );
    }
}

#[test]
fn an_operating_point_is_blamed_on_the_flag_that_breaks_it() {
    let r = Robot::table1().with_cg_offset(-0.04);
    assert_eq!(
        check_operating_point(&r, 1e308, 1.2, false).unwrap_err().0,
        Blame::Speed
    );
    assert_eq!(
        check_operating_point(&r, 2.0, 1e160, false).unwrap_err().0,
        Blame::YawRate
    );
}

// ---- the command line: exit 2 naming the flag or the field, quickly ----

fn assert_refused(args: &[&str], needle: &str) {
    let (o, took) = diffdrive(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(took < Duration::from_secs(30), "{args:?} took {took:?}");
}

#[test]
fn cli_refuses_extreme_operating_points_naming_the_flag() {
    let p2 = "scenes/robots/p2.ron";
    assert_refused(&["analyze", p2, "--v", "1e308"], "--v");
    assert_refused(&["analyze", p2, "--omega", "1e160"], "--omega");
    assert_refused(&["analyze", p2, "--omega", "1e308"], "--omega");
    // A negative speed parses as a value (as in `inner`) and is refused as one.
    assert_refused(&["analyze", p2, "--v", "-1"], "--v: the operating speed");
    assert_refused(&["inner", p2, "--v", "1e308"], "--v");
    assert_refused(&["inner", p2, "--omega", "1e10"], "--omega");
    assert_refused(
        &["inner", p2, "--gains", "1e308,12.5,8.5,3.5"],
        "--gains: g1",
    );
    assert_refused(&["inner", p2, "--rolloff", "1e308"], "--rolloff");
    assert_refused(&["tune", p2, "--starts", "1000000"], "--starts");
}

#[test]
fn cli_refuses_extreme_robot_files_at_the_field() {
    let dir =
        std::env::temp_dir().join(format!("diffdrive-hostile-numeric-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/p2.ron"),
    )
    .unwrap();
    for (from, to, field) in [
        (
            "inductance: 1.729e-3",
            "inductance: 1e-200",
            "motor.inductance",
        ),
        ("resistance: 3.01", "resistance: 1e200", "motor.resistance"),
        ("gear_ratio: 50.0", "gear_ratio: 1e80", "motor.gear_ratio"),
        (
            "back_emf_constant: 9.5e-3",
            "back_emf_constant: 1e150",
            "motor.back_emf_constant",
        ),
        (
            "torque_constant: 9.5e-3",
            "torque_constant: 1e308",
            "motor.torque_constant",
        ),
        ("wheel_radius: 0.042", "wheel_radius: 1e-9", "wheel_radius"),
    ] {
        assert!(src.contains(from));
        let f = dir.join(format!("{field}.ron"));
        std::fs::write(&f, src.replace(from, to)).unwrap();
        let f = f.to_str().unwrap();
        for cmd in ["analyze", "inner", "tune"] {
            assert_refused(&[cmd, f, "--json"], &format!("field `{field}`"));
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cli_refuses_extreme_weights_naming_the_field() {
    let dir =
        std::env::temp_dir().join(format!("diffdrive-hostile-weights-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/weights/default.ron"),
    )
    .unwrap();
    let f = dir.join("w.ron");
    std::fs::write(&f, src.replacen("dc_gain: 100.0", "dc_gain: 1e300", 1)).unwrap();
    assert_refused(
        &[
            "tune",
            "scenes/robots/p2.ron",
            "--weights",
            f.to_str().unwrap(),
            "--starts",
            "0",
        ],
        "w1[0].dc_gain",
    );
    std::fs::remove_dir_all(&dir).ok();
}
