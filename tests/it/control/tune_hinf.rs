//! Fixed-structure H-infinity tuning (problem (4)): the weights, the weighted system, gamma, and
//! the guarantees of `tune` (stable, no worse than the first start, deterministic, bandwidths
//! at the weights' targets for P1 and P2 of Table I).

use diffdrive::control::{
    tune, LoopAnalysis, PiGains, TuneOptions, TuningProblem, Weight, Weights,
};
use diffdrive::linear::{hinf_norm, logspace, sigma_max};
use diffdrive::scene::load_weights;
use nalgebra::{Complex, DMatrix};
use std::path::{Path, PathBuf};

use crate::support::bundled;
use bundled::plant;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn a_first_order_weight_has_its_dc_crossover_and_hf_gains() {
    // Closed form: W(s) = (h s + k a)/(s + a) has |W(0)| = k, |W(j inf)| = h, |W(j w_c)| = 1.
    for (k, wc, h) in [(100.0, 9.0, 0.5), (0.01, 300.0, 2.0), (0.1, 22.8, 10.0)] {
        let w = Weight::Weight {
            dc_gain: k,
            crossover: wc,
            hf_gain: h,
        };
        assert!(w.validate().is_empty());
        assert!((w.gain(0.0) - k).abs() < 1e-12 * k);
        assert!((w.gain(wc) - 1.0).abs() < 1e-12);
        assert!((w.gain(1e9) - h).abs() < 1e-6 * h);
        assert!(w.to_state_space().unwrap().is_stable());
    }
    assert!((Weight::Constant(0.3).gain(5.0) - 0.3).abs() < 1e-15);
}

#[test]
fn bad_weights_are_rejected() {
    let bad = |dc, wc, hf| {
        Weight::Weight {
            dc_gain: dc,
            crossover: wc,
            hf_gain: hf,
        }
        .validate()
    };
    assert_eq!(bad(100.0, -9.0, 0.5)[0].0, "crossover"); // unstable pole
    assert_eq!(bad(100.0, 9.0, f64::INFINITY)[0].0, "hf_gain"); // improper
    assert_eq!(bad(100.0, 9.0, 2.0)[0].0, "hf_gain"); // never crosses 1
    assert_eq!(bad(f64::NAN, 9.0, 0.5)[0].0, "dc_gain");
    assert!(!Weight::Constant(0.0).validate().is_empty());
    // A constant weight that is not a positive number is refused as such (not by the range
    // check that follows it), and one outside [1e-8, 1e8] by the range.
    for c in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let bad = Weight::Constant(c).validate();
        assert_eq!(bad.len(), 1, "{c}: {bad:?}");
        assert!(bad[0].1.contains("finite and > 0"), "{c}: {}", bad[0].1);
    }
    for c in [1e-9, 1e9] {
        let bad = Weight::Constant(c).validate();
        assert_eq!(bad.len(), 1, "{c}: {bad:?}");
        assert!(bad[0].1.contains("must lie in"), "{c}: {}", bad[0].1);
    }
    assert!(Weight::Constant(1e-8).validate().is_empty());
    assert!(Weight::Constant(1e8).validate().is_empty());
    // The same for a first-order weight's dc_gain.
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let found = bad(k, 9.0, 0.5);
        assert_eq!(found.len(), 1, "{k}: {found:?}");
        assert_eq!(found[0].0, "dc_gain");
        assert!(found[0].1.contains("finite and > 0"), "{k}: {}", found[0].1);
    }
    // dc_gain = hf_gain = 1 never crosses 1 (W = 1 at every frequency; its pole
    // a = w_c sqrt(0/0) is undefined).
    let found = bad(1.0, 9.0, 1.0);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].0, "hf_gain");
    assert!(found[0].1.contains("must cross 1"), "{}", found[0].1);
}

/// A weight whose gains and crossover are in range can still put its pole
/// a = w_c sqrt((1 - h^2)/(k^2 - 1)) outside [1e-6, 1e9] rad/s when a gain is close to 1. With
/// h = 0.5 and w_c = 1e8 rad/s, k = sqrt(1 + 0.75/r^2) gives a = r w_c: r = 11 (1.1e9 rad/s) and
/// r = 9 (9e8) sit either side of the upper bound; w_c = 1e-5 gives 1.1e-4 and 9e-5, inside, and
/// h = 1 - 1e-9 with k = 100 gives a = 4.5e-7 w_c, below the lower bound for w_c = 1 rad/s.
#[test]
fn a_weight_pole_outside_the_frequency_range_is_refused_as_dc_gain() {
    let weight = |k: f64, wc: f64, h: f64| Weight::Weight {
        dc_gain: k,
        crossover: wc,
        hf_gain: h,
    };
    let k_for = |r: f64| (1.0 + 0.75 / (r * r)).sqrt();
    let refused = |w: Weight| {
        let bad = w.validate();
        assert_eq!(bad.len(), 1, "{w:?}: {bad:?}");
        assert_eq!(bad[0].0, "dc_gain", "{w:?}");
        assert!(bad[0].1.contains("pole a"), "{w:?}: {}", bad[0].1);
    };
    refused(weight(k_for(11.0), 1e8, 0.5));
    assert!(weight(k_for(9.0), 1e8, 0.5).validate().is_empty());
    assert!(weight(k_for(11.0), 1e-5, 0.5).validate().is_empty());
    assert!(weight(k_for(9.0), 1e-5, 0.5).validate().is_empty());
    refused(weight(100.0, 1.0, 1.0 - 1e-9));
    // The accepted weight's realisation has that pole: -a = -9e8 rad/s.
    let ss = weight(k_for(9.0), 1e8, 0.5).to_state_space().unwrap();
    assert!((ss.a[(0, 0)] + 9e8).abs() < 1e-6 * 9e8, "{}", ss.a[(0, 0)]);
}

#[test]
fn the_default_weights_file_is_the_built_in_default() {
    let w = load_weights(&root("scenes/weights/default.ron")).unwrap();
    assert_eq!(w, Weights::default());
    assert_eq!(w.targets(), [Some(9.0), Some(19.0)]);
}

#[test]
fn weights_file_errors_name_line_column_and_field() {
    let dir = std::env::temp_dir().join(format!("diffdrive-tune-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let good = std::fs::read_to_string(root("scenes/weights/default.ron")).unwrap();
    // An unstable weight (negative crossover) on line 14 of the file: w1[1].
    let text = good.replace("crossover: 19.0", "crossover: -19.0");
    let line = text
        .lines()
        .position(|l| l.contains("-19.0"))
        .map(|i| i + 1)
        .unwrap();
    let e = load_weights(&write("neg.ron", &text)).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("w1[1].crossover"));
    assert_eq!(e.line, line);
    assert!(e.column > 1);
    // An unknown field.
    let e = load_weights(&write(
        "unknown.ron",
        &good.replace("hf_gain: 0.5", "hf: 0.5"),
    ))
    .unwrap_err();
    assert_eq!(e.field.as_deref(), Some("hf"));
    assert!(e.line > 0);
    // Wrong number of channels.
    let e = load_weights(&write(
        "three.ron",
        "Weights(w1: [Constant(1.0)], w2: [Constant(1.0), Constant(1.0)], \
         w3: [Constant(1.0), Constant(1.0)])",
    ))
    .unwrap_err();
    assert_eq!(e.field.as_deref(), Some("w1"));
    assert_eq!((e.line, e.column), (1, 9));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_weighted_system_is_eq4_evaluated_pointwise() {
    // Second computation: Z(j w) = blkdiag(W1, W2, W3)(j w) [S_e, PS_c; KS_e, T_c; T_e, PS_c]
    // from complex 2x2 matrices.
    let w = Weights::default();
    for (name, g) in [("p1", PiGains::D1), ("p2-no-backemf", PiGains::D2)] {
        let p = plant(name);
        let prob = TuningProblem::new(&p, &w).unwrap();
        let z = prob.weighted(&g).unwrap();
        assert_eq!((z.noutputs(), z.ninputs()), (6, 4));
        let k = g.to_state_space();
        let ws: Vec<Weight> = w.w1.iter().chain(&w.w2).chain(&w.w3).copied().collect();
        for om in logspace(-2.0, 3.0, 21) {
            let (pj, kj) = (p.freq_response(om), k.freq_response(om));
            let eye = DMatrix::<Complex<f64>>::identity(2, 2);
            let s_e = (&eye + &pj * &kj).try_inverse().unwrap();
            let s_c = (&eye + &kj * &pj).try_inverse().unwrap();
            let blocks = [
                [s_e.clone(), &pj * &s_c],
                [&kj * &s_e, &kj * &pj * &s_c],
                [&pj * &kj * &s_e, &pj * &s_c],
            ];
            let zj = z.freq_response(om);
            for (bi, row) in blocks.iter().enumerate() {
                for (bj, blk) in row.iter().enumerate() {
                    // Relative to the block's size: the pointwise inverse itself carries
                    // rounding of that order, so tiny entries cannot be checked relatively (absolute floor
                    // 1e-12 against gamma ~ 1).
                    let scale = blk.iter().map(|v| v.norm()).fold(0.0, f64::max);
                    for r in 0..2 {
                        let wr = ws[2 * bi + r].to_state_space().unwrap().freq_response(om)[(0, 0)];
                        for c in 0..2 {
                            let want = wr * blk[(r, c)];
                            let got = zj[(2 * bi + r, 2 * bj + c)];
                            assert!(
                                (got - want).norm() <= 1e-9 * wr.norm() * scale.max(1e-3),
                                "{name} block ({bi},{bj}) [{r},{c}] at {om}: {got} vs {want}"
                            );
                        }
                    }
                }
            }
        }
        // gamma is the peak of that response (dense sweep: a lower bound within 0.5 %).
        let gamma = prob.gamma(&g);
        assert!((gamma - hinf_norm(&z).unwrap().gamma).abs() < 1e-12 * gamma);
        let sweep = logspace(-3.0, 4.0, 3000)
            .iter()
            .map(|&om| sigma_max(&z.freq_response(om)))
            .fold(0.0, f64::max);
        assert!(sweep <= gamma * (1.0 + 1e-9) && sweep >= 0.995 * gamma);
    }
}

#[test]
fn unstable_or_invalid_gains_score_infinity() {
    let p = plant("p2-no-backemf");
    let prob = TuningProblem::new(&p, &Weights::default()).unwrap();
    let weak = PiGains {
        g2: 1e-3,
        z2: 1e-3,
        ..PiGains::D2
    };
    assert!(!LoopAnalysis::new(&p, &weak).unwrap().stable);
    assert_eq!(prob.gamma(&weak), f64::INFINITY);
    let nan = PiGains {
        g1: f64::NAN,
        ..PiGains::D2
    };
    assert_eq!(prob.gamma(&nan), f64::INFINITY);
    assert!(prob.gamma(&PiGains::D2).is_finite());
}

/// The peak over a dense sweep (1e-3..1e4 rad/s, 3000 points) of sigma_max of eq. (4) evaluated
/// pointwise from complex 2x2 matrices, blkdiag(W1, W2, W3)(j w) [S_e, PS_c; KS_e, T_c; T_e, PS_c]
/// (the second computation of `the_weighted_system_is_eq4_evaluated_pointwise`), independent of
/// `TuningProblem::weighted`: a lower bound on the H-infinity cost within the sweep's resolution.
fn pointwise_gamma(p: &diffdrive::linear::StateSpace, w: &Weights, g: &PiGains) -> f64 {
    let k = g.to_state_space();
    let ws: Vec<Weight> = w.w1.iter().chain(&w.w2).chain(&w.w3).copied().collect();
    let wss: Vec<_> = ws.iter().map(|x| x.to_state_space().unwrap()).collect();
    let mut peak: f64 = 0.0;
    for om in logspace(-3.0, 4.0, 3000) {
        let (pj, kj) = (p.freq_response(om), k.freq_response(om));
        let eye = DMatrix::<Complex<f64>>::identity(2, 2);
        let s_e = (&eye + &pj * &kj).try_inverse().unwrap();
        let s_c = (&eye + &kj * &pj).try_inverse().unwrap();
        let blocks = [
            [s_e.clone(), &pj * &s_c],
            [&kj * &s_e, &kj * &pj * &s_c],
            [&pj * &kj * &s_e, &pj * &s_c],
        ];
        let mut zj = DMatrix::<Complex<f64>>::zeros(6, 4);
        for (bi, row) in blocks.iter().enumerate() {
            for (bj, blk) in row.iter().enumerate() {
                for r in 0..2 {
                    let wr = wss[2 * bi + r].freq_response(om)[(0, 0)];
                    for c in 0..2 {
                        zj[(2 * bi + r, 2 * bj + c)] = wr * blk[(r, c)];
                    }
                }
            }
        }
        peak = peak.max(sigma_max(&zj));
    }
    peak
}

#[test]
fn tuning_p1_and_p2_meets_the_guarantees_and_the_bandwidth_targets() {
    // Targets: the crossovers of W1 (9 and 19 rad/s, Table II's B_v and B_omega).
    let w = Weights::default();
    let targets = w.targets();
    for (name, first) in [("p1", PiGains::D1), ("p2", PiGains::D2)] {
        let p = plant(name);
        let prob = TuningProblem::new(&p, &w).unwrap();
        let res = tune(&prob, &first, &TuneOptions::default()).unwrap();
        let a = LoopAnalysis::new(&p, &res.gains).unwrap();
        assert!(a.stable, "{name}");
        let s0 = &res.starts[0];
        assert_eq!(s0.initial, first);
        assert!(!s0.random && res.starts[1..].iter().all(|s| s.random));
        assert_eq!(res.starts.len(), 1 + TuneOptions::default().random_starts);
        assert!(
            res.gamma <= s0.initial_gamma && res.gamma <= s0.gamma,
            "{name}"
        );
        assert_eq!(res.gamma, prob.gamma(&res.gains));
        // The tuned cost against the pointwise eq. (4): the sweep is a lower bound on the true
        // peak, within 0.5 % of it at 430 points per decade (the resolution argued in
        // `the_weighted_system_is_eq4_evaluated_pointwise`); and the tuned design is no worse
        // than the start, evaluated the same way.
        let tuned = pointwise_gamma(&p, &w, &res.gains);
        let start = pointwise_gamma(&p, &w, &first);
        println!(
            "{name}: gamma tuned {} (sweep {tuned}), start sweep {start}",
            res.gamma
        );
        assert!(
            tuned <= res.gamma * (1.0 + 1e-9) && tuned >= 0.995 * res.gamma,
            "{name}"
        );
        assert!(
            res.gamma <= start / 0.995,
            "{name}: tuned {} vs start {start}",
            res.gamma
        );
        let ch = a.channels.unwrap();
        for k in 0..2 {
            let b = ch[k].bandwidth.unwrap();
            let t = targets[k].unwrap();
            assert!(
                (b / t - 1.0).abs() <= 0.15,
                "{name} channel {k}: bandwidth {b} vs target {t}"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_gains_bit_for_bit() {
    let p = plant("p2");
    let prob = TuningProblem::new(&p, &Weights::default()).unwrap();
    let opts = TuneOptions {
        random_starts: 2,
        seed: 7,
        max_evals_per_start: 120,
        tune_rolloff: true,
    };
    let a = tune(&prob, &PiGains::D2, &opts).unwrap();
    let b = tune(&prob, &PiGains::D2, &opts).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.gains.g1.to_bits(), b.gains.g1.to_bits());
    assert_eq!(a.gains.rolloff.to_bits(), b.gains.rolloff.to_bits());
    // A different seed draws different random starts.
    let c = tune(&prob, &PiGains::D2, &TuneOptions { seed: 8, ..opts }).unwrap();
    assert_ne!(a.starts[1].initial, c.starts[1].initial);
}
