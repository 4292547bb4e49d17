//! The inner-loop analysis: K(s), the loop transfers at both break points, T_e against the
//! independently assembled InnerClosedLoop, eq. (5) ZOH / Tustin, peaks and bandwidths.

use diffdrive::control::{
    closed_loop_system, InnerClosedLoop, LoopAnalysis, LoopTransfers, PiGains,
};
use diffdrive::linear::{expm, logspace, sigma_max, C2dMethod, LinearError, StateSpace};
use nalgebra::{Complex, DMatrix};

use crate::support::bundled;
use bundled::{lpv, plant, robot, OMEGA_EQ, V_EQ};

fn cases() -> Vec<(&'static str, PiGains)> {
    vec![
        ("p1", PiGains::D1),
        ("p2", PiGains::D2),
        ("p1-no-backemf", PiGains::D1),
        ("p2-no-backemf", PiGains::D2),
    ]
}

fn j(w: f64) -> Complex<f64> {
    Complex::new(0.0, w)
}

fn max_abs_diff(a: &DMatrix<Complex<f64>>, b: &DMatrix<Complex<f64>>) -> f64 {
    (a - b).iter().map(|z| z.norm()).fold(0.0, f64::max)
}

fn inv(m: &DMatrix<Complex<f64>>) -> DMatrix<Complex<f64>> {
    m.clone().try_inverse().unwrap()
}

#[test]
fn k_state_space_matches_the_closed_form() {
    // Closed form: K_ii(j w) = g_i (j w + z_i)/(j w) * p/(j w + p), off-diagonals zero.
    let g = PiGains {
        rolloff: 80.0,
        ..PiGains::D2
    };
    let k = g.to_state_space();
    assert_eq!((k.nstates(), k.ninputs(), k.noutputs()), (4, 2, 2));
    for w in [0.1, 1.0, 3.5, 17.0, 100.0, 1e3] {
        let s = j(w);
        let kk = k.freq_response(w);
        for (i, (gi, zi)) in [(g.g1, g.z1), (g.g2, g.z2)].into_iter().enumerate() {
            let want = gi * (s + zi) / s * g.rolloff / (s + g.rolloff);
            assert!((kk[(i, i)] - want).norm() <= 1e-12 * want.norm(), "w = {w}");
        }
        assert!(kk[(0, 1)].norm() < 1e-15 && kk[(1, 0)].norm() < 1e-15);
    }
}

#[test]
fn loop_transfers_match_the_frequency_domain_formulas() {
    // Second computation: the definitions evaluated pointwise with complex 2x2 matrices.
    // Each PI controller twice: as it is (strictly proper, D_k = 0) and with a static
    // feedthrough D_k = diag(0.8, 0.5) added, so that the D_k terms of the interconnection
    // (A_p - B_p D_k C_p, B_p D_k, -D_k C_p) are exercised too.
    let cases = cases().into_iter().flat_map(|(name, g)| {
        let k = g.to_state_space();
        let mut kd = k.clone();
        kd.d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.8, 0.5]));
        [(name, k), (name, kd)]
    });
    for (name, k) in cases {
        let p = plant(name);
        let t = LoopTransfers::new(&p, &k).unwrap();
        for w in logspace(-1.0, 3.0, 25) {
            let pj = p.freq_response(w);
            let kj = k.freq_response(w);
            let eye = DMatrix::<Complex<f64>>::identity(2, 2);
            let s_e = inv(&(&eye + &pj * &kj));
            let s_c = inv(&(&eye + &kj * &pj));
            let t_e = &pj * &kj * &s_e;
            let t_c = &kj * &pj * &s_c;
            let ks_e = &kj * &s_e;
            let ps_c = &pj * &s_c;
            for (label, sys, want) in [
                ("S_e", &t.s_e, &s_e),
                ("T_e", &t.t_e, &t_e),
                ("S_c", &t.s_c, &s_c),
                ("T_c", &t.t_c, &t_c),
                ("KS_e", &t.ks_e, &ks_e),
                ("PS_c", &t.ps_c, &ps_c),
            ] {
                let got = sys.freq_response(w);
                let scale = want.iter().map(|z| z.norm()).fold(1e-3, f64::max);
                assert!(
                    max_abs_diff(&got, want) <= 1e-9 * scale,
                    "{name} {label} at {w} rad/s"
                );
            }
        }
    }
}

/// The interconnection is not specific to 2x2 loops: for the SISO plant P = 2/(s + 1) under the
/// static controller K = 3 (D_k = 3, no states), L = 6/(s + 1) and by hand S_e = S_c =
/// (s + 1)/(s + 7), T_e = T_c = 6/(s + 7), K S_e = 3 (s + 1)/(s + 7), P S_c = 2/(s + 7), with the
/// one closed-loop pole at -7.
#[test]
fn a_siso_loop_has_the_hand_computed_transfers() {
    let one = |v: f64| DMatrix::from_element(1, 1, v);
    let p = StateSpace::new(one(-1.0), one(1.0), one(2.0), one(0.0)).unwrap();
    let k = StateSpace::static_gain(one(3.0)).unwrap();
    let t = LoopTransfers::new(&p, &k).unwrap();
    let poles = t.poles();
    assert_eq!(poles.len(), 1);
    assert!(
        (poles[0] - Complex::new(-7.0, 0.0)).norm() < 1e-12,
        "{poles:?}"
    );
    assert!(t.is_stable());
    for w in [0.0, 0.3, 1.0, 7.0, 50.0] {
        let s = j(w);
        let den = s + 7.0;
        for (label, sys, want) in [
            ("S_e", &t.s_e, (s + 1.0) / den),
            ("S_c", &t.s_c, (s + 1.0) / den),
            ("T_e", &t.t_e, 6.0 / den),
            ("T_c", &t.t_c, 6.0 / den),
            ("KS_e", &t.ks_e, 3.0 * (s + 1.0) / den),
            ("PS_c", &t.ps_c, 2.0 / den),
        ] {
            let got = sys.freq_response(w);
            assert_eq!((got.nrows(), got.ncols()), (1, 1), "{label}");
            assert!(
                (got[(0, 0)] - want).norm() <= 1e-12 * want.norm(),
                "{label} at {w}: {} vs {want}",
                got[(0, 0)]
            );
        }
    }
    // The generalized loop (r, d) -> (e, u, y, u + d) is 4x2 for m = 1.
    assert_eq!((t.generalized.noutputs(), t.generalized.ninputs()), (4, 2));
}

/// closed_loop_system needs square P and K of one size, a strictly proper plant and continuous
/// time; each case below breaks exactly one of these.
#[test]
fn closed_loop_system_refuses_what_it_cannot_close() {
    let p = plant("p2");
    let k = PiGains::D2.to_state_space();
    assert!(closed_loop_system(&p, &k).is_ok());
    let gain = |rows: usize, cols: usize| {
        StateSpace::static_gain(DMatrix::from_element(rows, cols, 1.0)).unwrap()
    };
    // P with three outputs (K still 2x2), K with one input, K with one output.
    let mut p3 = p.clone();
    p3.c = DMatrix::from_fn(3, p.nstates(), |i, j| if i == j { 1.0 } else { 0.0 });
    p3.d = DMatrix::zeros(3, 2);
    for (label, pp, kk) in [
        ("P 3x2", &p3, &k),
        ("K 2x1", &p, &gain(2, 1)),
        ("K 1x2", &p, &gain(1, 2)),
    ] {
        let r = closed_loop_system(pp, kk);
        assert!(
            matches!(r, Err(LinearError::DimensionMismatch(_))),
            "{label}: {r:?}"
        );
    }
    // A plant with feedthrough.
    let mut pd = p.clone();
    pd.d[(0, 0)] = 1e-3;
    let r = closed_loop_system(&pd, &k);
    assert!(matches!(r, Err(LinearError::InvalidArgument(_))), "{r:?}");
    // Either system in discrete time.
    let (mut p_disc, mut k_disc) = (p.clone(), k.clone());
    p_disc.dt = Some(1e-3);
    k_disc.dt = Some(1e-3);
    for (label, pp, kk) in [("P", &p_disc, &k), ("K", &p, &k_disc)] {
        let r = closed_loop_system(pp, kk);
        assert!(
            matches!(r, Err(LinearError::InvalidArgument(_))),
            "{label} discrete: {r:?}"
        );
    }
}

#[test]
fn t_e_equals_the_inner_closed_loop() {
    // InnerClosedLoop::new assembles A_cl entry by entry (a separate implementation).
    for (name, g) in cases() {
        let lpv = lpv(name);
        let inner = InnerClosedLoop::new(&lpv, &g);
        let cl = inner.to_state_space();
        let t = LoopTransfers::new(&lpv.to_state_space(), &g.to_state_space()).unwrap();
        // InnerClosedLoop's own poles (unsorted eigenvalues of its A) are the same set.
        let mut own = inner.poles();
        own.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        assert_eq!(own.len(), 8, "{name}");
        for (a, b) in own.iter().zip(&cl.poles()) {
            assert!(
                (a - b).norm() <= 1e-8 * b.norm().max(1.0),
                "{name}: {a} vs {b}"
            );
        }
        assert_eq!(inner.is_stable(), t.is_stable(), "{name}");
        assert!(
            inner.is_stable(),
            "{name}: the paper's designs close these loops"
        );
        let (pa, pb) = (t.poles(), cl.poles());
        assert_eq!(pa.len(), pb.len());
        for (a, b) in pa.iter().zip(&pb) {
            assert!(
                (a - b).norm() <= 1e-8 * b.norm().max(1.0),
                "{name}: {a} vs {b}"
            );
        }
        for w in logspace(-2.0, 3.0, 30) {
            let d = max_abs_diff(&t.t_e.freq_response(w), &cl.freq_response(w));
            assert!(d < 1e-10, "{name} at {w}: {d}");
        }
    }
}

/// Continuous step response at t (zero state, unit step on every input column):
/// y(t) = C A^-1 (e^{A t} - I) B, valid for invertible A (a stable closed loop).
fn continuous_step(sys: &StateSpace, t: f64) -> DMatrix<f64> {
    let n = sys.nstates();
    let e = expm(&(&sys.a * t)).unwrap();
    let ainv = sys.a.clone().try_inverse().unwrap();
    &sys.c * ainv * (e - DMatrix::identity(n, n)) * &sys.b
}

/// Worst deviation over 30 samples between the discrete step response of eq. (5) and the
/// continuous one at the sample instants.
fn eq5_step_error(cl: &InnerClosedLoop, dt: f64, method: C2dMethod) -> f64 {
    let cont = cl.to_state_space();
    let d = cl.discretize(dt, method).unwrap();
    let ad = DMatrix::from_column_slice(8, 8, d.a.as_slice());
    let bd = DMatrix::from_column_slice(8, 2, d.b.as_slice());
    let cd = DMatrix::from_column_slice(2, 8, d.c.as_slice());
    let mut x = DMatrix::<f64>::zeros(8, 2);
    let mut worst: f64 = 0.0;
    for k in 0..=30 {
        let y = &cd * &x;
        let want = continuous_step(&cont, k as f64 * dt);
        worst = worst.max((y - want).abs().max());
        x = &ad * x + &bd;
    }
    worst
}

#[test]
fn eq5_zoh_equals_the_continuous_response_at_the_samples_and_tustin_does_not() {
    // Independent value: the closed form y(t) = C A^-1 (e^{At} - I) B at t = k dt.
    let tustin = C2dMethod::Tustin { prewarp: None };
    for (name, g) in cases() {
        let lpv = lpv(name);
        let cl = InnerClosedLoop::new(&lpv, &g);
        // ZOH is exact for a held step, at the paper's 15 Hz and at 1 kHz.
        for dt in [1.0 / 15.0, 1e-3] {
            let e = eq5_step_error(&cl, dt, C2dMethod::Zoh);
            assert!(e < 1e-9, "{name} ZOH at dt = {dt}: {e}");
        }
        // Tustin at 1 kHz (well above every closed-loop time constant but the electrical
        // poles near -1700) is close to the sampled response but not equal to it.
        let e = eq5_step_error(&cl, 1e-3, tustin);
        assert!(e > 1e-7 && e < 0.05, "{name} Tustin at 1 kHz: {e}");
        // At 15 Hz Tustin is visibly different (fast poles are warped).
        let e = eq5_step_error(&cl, 1.0 / 15.0, tustin);
        println!("{name}: Tustin at 15 Hz deviates by {e:.4} from the sampled step response");
        assert!(e > 1e-3, "{name} Tustin at 15 Hz: {e}");
    }
}

#[test]
fn peaks_match_a_dense_frequency_sweep() {
    // Second computation: sigma_max on a dense log grid (a lower bound that must come within
    // 0.5 % of the level-set norm).
    for (name, g) in cases() {
        let a = LoopAnalysis::for_robot(&robot(name), V_EQ, OMEGA_EQ, &g).unwrap();
        assert!(a.stable);
        let w = logspace(-3.0, 4.0, 4000);
        let t = &a.transfers;
        for (label, sys, peak) in [
            ("S_e", &t.s_e, a.peaks.s_e),
            ("T_e", &t.t_e, a.peaks.t_e),
            ("S_c", &t.s_c, a.peaks.s_c),
            ("T_c", &t.t_c, a.peaks.t_c),
            ("KS_e", &t.ks_e, a.peaks.ks_e),
            ("PS_c", &t.ps_c, a.peaks.ps_c),
        ] {
            let sweep = w
                .iter()
                .map(|&wk| sigma_max(&sys.freq_response(wk)))
                .fold(0.0, f64::max);
            assert!(
                sweep <= peak.gain * (1.0 + 1e-9) && sweep >= peak.gain * 0.995,
                "{name} {label}: sweep {sweep}, norm {}",
                peak.gain
            );
            assert!((peak.db - 20.0 * peak.gain.log10()).abs() < 1e-12);
        }
    }
}

#[test]
fn bandwidth_is_the_minus_3_db_point_of_each_diagonal_channel() {
    // Definition check: |T_kk(j B)| = 10^(-3/20) |T_kk(0)|, and the gain is above it just before.
    for (name, g) in cases() {
        let a = LoopAnalysis::for_robot(&robot(name), V_EQ, OMEGA_EQ, &g).unwrap();
        let ch = a.channels.unwrap();
        for (k, c) in ch.iter().enumerate() {
            let b = c.bandwidth.unwrap();
            let gain = |w: f64| a.transfers.t_e.freq_response(w)[(k, k)].norm();
            let dc = a.transfers.t_e.dc_gain().unwrap()[(k, k)];
            assert!((dc - 1.0).abs() < 1e-9, "integral action: unit DC gain");
            assert!(
                (gain(b) / dc - 10f64.powf(-0.15)).abs() < 1e-6,
                "{name} ch {k}"
            );
            assert!(logspace(-3.0, (0.999 * b).log10(), 300)
                .iter()
                .all(|&w| gain(w) > 10f64.powf(-0.15)));
            // The step metrics are those of a unit-DC step (final value 1).
            assert!((c.step.steady_state - 1.0).abs() < 1e-9);
            assert!(c.step.rise_time > 0.0 && c.step.settling_time > c.step.rise_time);
        }
    }
}

#[test]
fn table1_p2_is_stable_under_d2_and_no_backemf_p2_is_open_loop_unstable() {
    // docs/paper-notes.md: with Table I's back-EMF P2 is stable at (2, 1.2); without it the d < 0
    // robot has a right-half-plane pole (about 1.39).
    let open = |name: &str| plant(name);
    assert!(open("p2").is_stable());
    let p2n = open("p2-no-backemf");
    let rhp: Vec<_> = p2n.poles().into_iter().filter(|p| p.re > 0.0).collect();
    assert_eq!(rhp.len(), 1);
    assert!((rhp[0].re - 1.39).abs() < 0.02, "{}", rhp[0]);
    // D-II stabilises it: internal stability of the full interconnection.
    let a = LoopAnalysis::new(&p2n, &PiGains::D2).unwrap();
    assert!(a.stable);
}

#[test]
fn a_weak_controller_leaves_the_unstable_plant_unstable() {
    // A tiny omega gain cannot move the RHP pole at ~1.39: the loop is reported unstable with
    // infinite peaks and no step metrics.
    let p = plant("p2-no-backemf");
    let weak = PiGains {
        g2: 1e-3,
        z2: 1e-3,
        ..PiGains::D2
    };
    let a = LoopAnalysis::new(&p, &weak).unwrap();
    assert!(!a.stable);
    let lpv = lpv("p2-no-backemf");
    assert!(!InnerClosedLoop::new(&lpv, &weak).is_stable());
    assert!(InnerClosedLoop::new(&lpv, &PiGains::D2).is_stable());
    assert!(a.poles.iter().any(|p| p.re > 0.0));
    assert!(a.peaks.s_e.gain.is_infinite() && a.channels.is_none());
}

/// The step horizon is 7 / min |Re p| (python-control's rule) clamped to [1, 30] s; first-order
/// systems 1/(s + a) give 7/a.
#[test]
fn step_horizon_is_seven_slowest_time_constants_clamped_to_1_and_30_s() {
    use diffdrive::control::loop_analysis::step_horizon;
    let first_order = |a: f64| {
        StateSpace::new(
            DMatrix::from_element(1, 1, -a),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, a),
            DMatrix::zeros(1, 1),
        )
        .unwrap()
    };
    for (a, want) in [(0.5, 14.0), (2.0, 3.5), (100.0, 1.0), (0.01, 30.0)] {
        let h = step_horizon(&first_order(a));
        assert!((h - want).abs() < 1e-12, "a = {a}: {h} vs {want}");
    }
}
