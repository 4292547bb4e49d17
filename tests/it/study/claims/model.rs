//! The model claims of `study::claims` (C4, C8, C11, C16) for both robot worlds (Table I, and
//! Table I with k_b = 0), against values from the independent model of
//! `tests/it/support/independent.rs` (the equations of motion written out from the physics, linearised
//! by central differences, the characteristic polynomial by Faddeev-LeVerrier, its real roots
//! and sign changes by bisection), never from the code under test.

use crate::support::independent;

use diffdrive::robot::Robot;
use diffdrive::study::claims::{model_claims, C11_TOLERANCE};
use diffdrive::study::verdict::Verdict;
use independent::{bisect, claim, counts, hurwitz_stable, largest_real_root, onset, worlds};

#[test]
fn independent_values_are_the_ones_the_issue_quotes() {
    // The quoted figures: onset 13.35 m/s with Table I's k_b and 1.354 m/s with k_b = 0 (d = -0.04,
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

/// C4's second part: the marginal offset d = -rho at v = 2, 3, 4, 5 m/s against a bisection on d
/// of the independent model's Routh-Hurwitz test, and none (JSON null) where the plant is still
/// stable at the chassis end, d = -14 cm. A third world, Table I with three times k_b, is stable
/// at d = -4 cm up to 20 m/s (checked here on the independent model), so its onset is none too;
/// two more, k_b / 100 and k_b / 20, put the onset just inside and outside the paper's 10 % band.
/// The verdict is recomputed from the independent onset and rhos.
#[test]
fn c4_marginal_offsets_and_missing_onsets_match_the_independent_model() {
    // k_b / 100 and k_b / 20 put the onset at 1.47 and 1.94 m/s (the independent model): one
    // just inside the 10 % band around 1.35 (1.215-1.485), one outside it.
    let scaled = |s: f64| {
        let mut r = Robot::table1();
        r.motor.back_emf_constant *= s;
        r
    };
    let [a, b] = worlds();
    let (mut nulls, mut values) = (0, 0);
    let (mut inside, mut outside) = (0, 0);
    for (name, robot) in [
        a,
        b,
        ("3 k_b", scaled(3.0)),
        ("k_b / 100", scaled(0.01)),
        ("k_b / 20", scaled(0.05)),
    ] {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C4");
        let mut want_rhos = Vec::new();
        let at = |d: f64| robot.clone().with_cg_offset(d);
        let rhos = value["rho_at_v_2_3_4_5"].as_array().unwrap();
        for (k, v) in [2.0, 3.0, 4.0, 5.0].into_iter().enumerate() {
            let sign = |d: f64| {
                if hurwitz_stable(&at(d), v, 1.2) {
                    1.0
                } else {
                    -1.0
                }
            };
            if sign(-0.14) > 0.0 {
                assert!(rhos[k].is_null(), "{name}, v = {v}: rho {}", rhos[k]);
                want_rhos.push(f64::NAN);
                nulls += 1;
            } else {
                let want = -bisect(-0.14, 0.0, sign);
                want_rhos.push(want);
                let got = rhos[k].as_f64().unwrap();
                assert!(
                    (got - want).abs() < 1e-6,
                    "{name}, v = {v}: rho {got} vs {want}"
                );
                values += 1;
            }
        }
        let stable_to_20 = (1..=2000).all(|i| hurwitz_stable(&at(-0.04), i as f64 * 0.01, 1.2));
        let reported = &value["onset_v_for_d_minus_0_04"];
        assert_eq!(reported.is_null(), stable_to_20, "{name}: onset {reported}");
        assert_eq!(
            stable_to_20,
            name == "3 k_b",
            "{name}: the worlds are not as described"
        );
        // The verdict: onset within 10 % of the paper's 1.35 m/s, and rho strictly shrinking
        // over 2-5 m/s (a missing rho is no marginal offset, so no shrinking).
        let independent_onset = (!stable_to_20).then(|| onset(&at(-0.04)));
        let near = independent_onset.is_some_and(|v| (v - 1.35).abs() < 0.135);
        if independent_onset.is_some_and(|v| v < 2.8) {
            // Onsets near the band (within 1.45 m/s of 1.35): which side of it each is on.
            if near {
                inside += 1
            } else {
                outside += 1
            }
        }
        let shrinks = want_rhos.windows(2).all(|p| p[1] < p[0]);
        assert_eq!(
            *verdict,
            counts(near as usize + shrinks as usize, 2),
            "{name}"
        );
    }
    // Both branches of the rho search are exercised, and onsets on both sides of the band.
    assert!(nulls > 0 && values > 0, "{nulls} nulls, {values} values");
    assert!(
        inside >= 2 && outside >= 1,
        "{inside} inside, {outside} outside"
    );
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
        // Which parts agree, as the note states them: k_x and k_theta, not k_y.
        let note = &claim(&cs, "C11").3;
        assert!(note.contains("[true, false, true]"), "{name}: {note}");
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
    // Bandwidths of 20 rad/s: 5x = 100 and 10x = 200 both exceed 94.25, nothing passes.
    let cs = model_claims(&robot, Some([(20.0, 20.0), (9.0, 18.0)]));
    assert_eq!(claim(&cs, "C16").2, Verdict::DoesNotHold);
    assert_eq!(claim(&cs, "C16").1["our_max_bandwidth"], 20.0);
}
