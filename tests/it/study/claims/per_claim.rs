//! Claims C3, C5, C6, C7, C9 (`study::claims::model_claims`) and C10
//! (`study::claims::table2_claim`) for both robot worlds (Table I, and Table I with k_b = 0):
//! each claim's value AND verdict against the same quantities computed by the independent model
//! of `tests/it/support/independent.rs` (stability by Routh-Hurwitz on its characteristic polynomial,
//! DC gains -C A^-1 B, singular values of the 2x2 frequency response in closed form) and, for
//! C10, an independent inner loop written here (PI with roll-off around that plant: frequency
//! responses by complex 2x2 algebra, step responses by RK4) against the paper's Table II as
//! `docs/paper-notes.md` quotes it.

use crate::support::independent;

use diffdrive::control::PiGains;
use diffdrive::robot::Robot;
use diffdrive::study::claims::{model_claims, table2_claim};
use diffdrive::study::verdict::Verdict;
use independent::{
    claim, counts, dc_gain, hurwitz_stable, input_matrix, jacobian, plant_at, sigma2x2, worlds,
};
use nalgebra::{Complex, Matrix2, SMatrix, SVector};

fn lin(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn c3_stable_for_all_non_negative_offsets() {
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C3");
        // The claim's grid: v in [0, 5] (51 points) x d in [0, 6 cm] (31 points), omega = 1.2.
        let (mut stable, mut n) = (0, 0);
        for &v in &lin(0.0, 5.0, 51) {
            for &d in &lin(0.0, 0.06, 31) {
                n += 1;
                stable += hurwitz_stable(&robot.clone().with_cg_offset(d), v, 1.2) as usize;
            }
        }
        println!("{name}: C3 {value} {verdict:?}; independent {stable} of {n}");
        assert_eq!(num(&value["stable_points"]) as usize, stable, "{name}");
        // The grid the claim reports is the one its statement gives (a wrong grid that stays
        // inside the stable region would pass the counts).
        let range = |key: &str| -> Vec<f64> {
            value[key]
                .as_array()
                .unwrap_or_else(|| panic!("{key}: {value}"))
                .iter()
                .map(num)
                .collect()
        };
        // (To rounding: the grid's last point is a + (b - a) (n - 1) / (n - 1).)
        let near = |got: Vec<f64>, want: [f64; 2]| {
            got.len() == 2 && got.iter().zip(want).all(|(g, w)| (g - w).abs() <= 1e-12)
        };
        assert!(near(range("v_eq_range"), [0.0, 5.0]), "{name}: {value}");
        assert!(near(range("d_range"), [0.0, 0.06]), "{name}: {value}");
        assert_eq!(num(&value["points"]) as usize, n, "{name}");
        let want = if stable == n {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        };
        assert_eq!(*verdict, want, "{name}");
    }
}

/// DC gain of delta_e -> omega (entry (1, 1)) over the stable offsets of `ds` at speed `v`.
fn omega_gains(robot: &Robot, ds: &[f64], v: f64) -> Vec<f64> {
    ds.iter()
        .map(|&d| robot.clone().with_cg_offset(d))
        .filter(|r| hurwitz_stable(r, v, 1.2))
        .map(|r| dc_gain(&r, v, 1.2)[(1, 1)])
        .collect()
}

#[test]
fn c5_omega_dc_gain_grows_as_d_falls() {
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C5");
        let ds = lin(-0.06, 0.06, 61);
        let speeds = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
        let mono = speeds
            .iter()
            .filter(|&&v| omega_gains(&robot, &ds, v).windows(2).all(|p| p[1] < p[0]))
            .count();
        println!("{name}: C5 {value} {verdict:?}; independent {mono} of 6");
        assert_eq!(num(&value["speeds_monotone"]) as usize, mono, "{name}");
        // How many (v, d) points the monotonicity was judged on: the stable ones.
        let stable: usize = speeds
            .iter()
            .map(|&v| omega_gains(&robot, &ds, v).len())
            .sum();
        assert_eq!(num(&value["stable_points"]) as usize, stable, "{name}");
        assert!(
            stable > 0 && stable <= ds.len() * speeds.len(),
            "{name}: {stable}"
        );
        let d_range: Vec<f64> = value["d_range"]
            .as_array()
            .expect("d_range")
            .iter()
            .map(num)
            .collect();
        // The stated offsets, -6 to 6 cm (to the rounding of the grid formula).
        assert!(
            d_range.len() == 2
                && (d_range[0] + 0.06).abs() <= 1e-12
                && (d_range[1] - 0.06).abs() <= 1e-12,
            "{name}: d_range {d_range:?}"
        );
        assert_eq!(num(&value["speeds"]) as usize, speeds.len(), "{name}");
        assert_eq!(*verdict, counts(mono, speeds.len()), "{name}");
    }
}

#[test]
fn c6_omega_dc_gain_against_speed_at_plus_and_minus_eps() {
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C6");
        let g = |d: f64, v: f64| dc_gain(&robot.clone().with_cg_offset(d), v, 1.2)[(1, 1)];
        let (gp1, gp2, gm1, gm2) = (g(0.01, 1.0), g(0.01, 2.0), g(-0.01, 1.0), g(-0.01, 2.0));
        println!("{name}: C6 {value} {verdict:?}; independent +eps {gp1} {gp2}, -eps {gm1} {gm2}");
        // Central differences of an exactly linear-in-state model: rounding only.
        for (k, want) in [gp1, gp2].iter().enumerate() {
            assert!(close(num(&value["d_plus"][k]), *want, 1e-6), "{name}");
        }
        for (k, want) in [gm1, gm2].iter().enumerate() {
            assert!(close(num(&value["d_minus"][k]), *want, 1e-6), "{name}");
        }
        let parts = (gp2 < gp1) as usize + (gm2 > gm1) as usize;
        assert_eq!(*verdict, counts(parts, 2), "{name}");
    }
}

#[test]
fn c7_v_channel_dc_gain_spread() {
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C7");
        let mut gains = Vec::new();
        for d in [-0.04, 0.0, 0.04] {
            for v in [0.5, 2.0, 5.0] {
                let r = robot.clone().with_cg_offset(d);
                if hurwitz_stable(&r, v, 1.2) {
                    gains.push(dc_gain(&r, v, 1.2)[(0, 0)]);
                }
            }
        }
        let lo = gains.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = gains.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let spread = (hi - lo) / hi.abs();
        println!("{name}: C7 {value} {verdict:?}; independent {lo} {hi} {spread}");
        assert!(
            close(num(&value["dc_gain_e_bar_to_v_min"]), lo, 1e-6),
            "{name}"
        );
        assert!(close(num(&value["max"]), hi, 1e-6), "{name}");
        assert!(
            close(num(&value["relative_spread"]), spread, 1e-4),
            "{name}"
        );
        let want = if spread < 0.1 {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        };
        assert_eq!(*verdict, want, "{name}");
    }
}

#[test]
fn c9_low_frequency_singular_values() {
    let db = |x: f64| 20.0 * x.log10();
    for (name, robot) in worlds() {
        let cs = model_claims(&robot, None);
        let (_, value, verdict, _) = claim(&cs, "C9");
        let s = |d: f64| sigma2x2(&plant_at(&robot.clone().with_cg_offset(d), 2.0, 1.2, 1e-2));
        let ((p1_max, p1_min), (p2_max, p2_min)) = (s(0.04), s(-0.04));
        let want = [[db(p1_max), db(p1_min)], [db(p2_max), db(p2_min)]];
        println!("{name}: C9 {value} {verdict:?}; independent {want:?}");
        for (key, w) in ["P1_sigma_db", "P2_sigma_db"].iter().zip(want) {
            for (k, x) in w.iter().enumerate() {
                let got = num(&value[key][k]);
                assert!((got - x).abs() < 1e-6, "{name}: {key}[{k}] {got} vs {x}");
            }
        }
        // The paper's statements, each within 3 dB (the claim's stated tolerance).
        let parts = [
            (want[0][1] + 20.0).abs() < 3.0,
            (want[1][1] + 20.0).abs() < 3.0,
            (want[1][0] - 10.0).abs() < 3.0,
            ((want[1][0] - want[0][0]) - 20.0).abs() < 3.0,
        ];
        let passed = parts.iter().filter(|&&p| p).count();
        assert_eq!(*verdict, counts(passed, 4), "{name}");
    }
}

/// The inner loop around the independent plant: states (x_p, integrals q, roll-off outputs y),
/// e = r - (v, omega), q' = e, y' = p (g (e + z q) - y), x_p' = A x_p + B y.
struct Loop {
    a: SMatrix<f64, 8, 8>,
    b: SMatrix<f64, 8, 2>,
    p_of: Box<dyn Fn(f64) -> Matrix2<Complex<f64>>>,
    k_gains: PiGains,
}

impl Loop {
    fn new(robot: &Robot, gains: PiGains) -> Loop {
        let (ap, bp) = (jacobian(robot, 2.0, 1.2), input_matrix(robot));
        let mut a = SMatrix::<f64, 8, 8>::zeros();
        let mut b = SMatrix::<f64, 8, 2>::zeros();
        a.fixed_view_mut::<4, 4>(0, 0).copy_from(&ap);
        a.fixed_view_mut::<4, 2>(0, 6).copy_from(&bp);
        let p = gains.rolloff;
        for k in 0..2 {
            let (g, z) = if k == 0 {
                (gains.g1, gains.z1)
            } else {
                (gains.g2, gains.z2)
            };
            // q_k' = r_k - x_k
            a[(4 + k, k)] = -1.0;
            b[(4 + k, k)] = 1.0;
            // y_k' = p g (r_k - x_k) + p g z q_k - p y_k
            a[(6 + k, k)] = -p * g;
            b[(6 + k, k)] = p * g;
            a[(6 + k, 4 + k)] = p * g * z;
            a[(6 + k, 6 + k)] = -p;
        }
        let r = robot.clone();
        Loop {
            a,
            b,
            p_of: Box::new(move |w| plant_at(&r, 2.0, 1.2, w)),
            k_gains: gains,
        }
    }

    fn poles_re(&self) -> Vec<f64> {
        self.a.complex_eigenvalues().iter().map(|z| z.re).collect()
    }

    /// (S_e, T_e) at j w, with K = diag(g (s + z)/s) p/(s + p).
    fn sensitivities(&self, w: f64) -> (Matrix2<Complex<f64>>, Matrix2<Complex<f64>>) {
        let s = Complex::new(0.0, w);
        let g = &self.k_gains;
        let roll = g.rolloff / (s + g.rolloff);
        let k = Matrix2::new(
            (s + g.z1) / s * g.g1 * roll,
            Complex::new(0.0, 0.0),
            Complex::new(0.0, 0.0),
            (s + g.z2) / s * g.g2 * roll,
        );
        let l = (self.p_of)(w) * k;
        let s_e = (Matrix2::identity() + l)
            .try_inverse()
            .expect("I + PK invertible");
        (s_e, l * s_e)
    }

    /// max over w of `of(w)`: a log grid (400 points per decade, 1e-3..1e4 rad/s), then golden
    /// section between the neighbours of the best point.
    fn peak(&self, of: impl Fn(f64) -> f64) -> f64 {
        let ws: Vec<f64> = (0..=2800)
            .map(|i| 10f64.powf(-3.0 + i as f64 / 400.0))
            .collect();
        let best = (1..ws.len() - 1)
            .max_by(|&i, &j| of(ws[i]).total_cmp(&of(ws[j])))
            .unwrap();
        let (mut lo, mut hi) = (ws[best - 1].ln(), ws[best + 1].ln());
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let (x1, x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if of(x1.exp()) > of(x2.exp()) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        of((0.5 * (lo + hi)).exp()).max(of(ws[best]))
    }

    /// First w where |T_kk(j w)| falls 3 dB below T_kk(0) = 1 (integral action): a log scan at
    /// 200 points per decade from 1e-3 rad/s, then bisection.
    fn bandwidth(&self, k: usize) -> f64 {
        let level = 10f64.powf(-3.0 / 20.0);
        let gain = |w: f64| self.sensitivities(w).1[(k, k)].norm();
        let mut prev = 1e-3;
        loop {
            let w = prev * 10f64.powf(1.0 / 200.0);
            if gain(w) < level {
                return independent::bisect(prev, w, |x| gain(x) - level);
            }
            prev = w;
            assert!(w < 1e5, "no bandwidth");
        }
    }

    /// Unit step on reference `k` by RK4 at 1e-4 s up to `horizon`: (overshoot %, 2 % settling
    /// time, 10-90 % rise time) of output k with final value 1, python-control's sampled rules
    /// (the claim's documented conventions).
    fn step(&self, k: usize, horizon: f64) -> (f64, f64, f64) {
        let h = 1e-4;
        let n = (horizon / h).round() as usize;
        let mut r = SVector::<f64, 2>::zeros();
        r[k] = 1.0;
        let rhs = |x: &SVector<f64, 8>| self.a * x + self.b * r;
        let mut x = SVector::<f64, 8>::zeros();
        let mut y = Vec::with_capacity(n + 1);
        y.push(0.0);
        for _ in 0..n {
            let k1 = rhs(&x);
            let k2 = rhs(&(x + k1 * (h / 2.0)));
            let k3 = rhs(&(x + k2 * (h / 2.0)));
            let k4 = rhs(&(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            y.push(x[k]);
        }
        let peak = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let overshoot = (100.0 * (peak - 1.0)).max(0.0);
        let last_out = y.iter().rposition(|v| (v - 1.0).abs() >= 0.02).unwrap();
        let settling = (last_out + 1) as f64 * h;
        let i10 = y.iter().position(|&v| v >= 0.1).unwrap();
        let i90 = y.iter().position(|&v| v >= 0.9).unwrap();
        (overshoot, settling, (i90 - i10) as f64 * h)
    }
}

/// The paper's Table II and the text below it (docs/paper-notes.md, C10), D-I then D-II: B_v,
/// B_omega, v and omega overshoot (%), settling (s), rise (s), |S_e|, |T_e| peaks.
const TABLE2: [[(&str, f64); 10]; 2] = [
    [
        ("B_v", 9.02),
        ("B_omega", 18.26),
        ("v_overshoot", 16.97),
        ("omega_overshoot", 4.19),
        ("v_settling", 0.87),
        ("omega_settling", 0.18),
        ("v_rise", 0.16),
        ("omega_rise", 0.051),
        ("S_e", 1.65),
        ("T_e", 1.47),
    ],
    [
        ("B_v", 9.05),
        ("B_omega", 19.05),
        ("v_overshoot", 16.97),
        ("omega_overshoot", 17.0),
        ("v_settling", 0.87),
        ("omega_settling", 0.65),
        ("v_rise", 0.16),
        ("omega_rise", 0.053),
        ("S_e", 1.68),
        ("T_e", 2.01),
    ],
];

/// Our Table II entries for one design from the independent loop, in `TABLE2`'s order, and
/// each one's tolerance against the code's (rounding for the frequency-domain values, one
/// 0.1 ms sample for the sampled times, 1e-3 percentage points for overshoots).
fn independent_entries(robot: &Robot, gains: PiGains) -> Option<[(f64, f64); 10]> {
    let lp = Loop::new(robot, gains);
    let re = lp.poles_re();
    if re.iter().any(|&x| x >= 0.0) {
        return None;
    }
    let slowest = re.iter().map(|x| x.abs()).fold(f64::INFINITY, f64::min);
    let horizon = (7.0 / slowest).clamp(1.0, 30.0);
    let (ov_v, ts_v, tr_v) = lp.step(0, horizon);
    let (ov_w, ts_w, tr_w) = lp.step(1, horizon);
    let s_e = lp.peak(|w| sigma2x2(&lp.sensitivities(w).0).0);
    let t_e = lp.peak(|w| sigma2x2(&lp.sensitivities(w).1).0);
    let (bv, bw) = (lp.bandwidth(0), lp.bandwidth(1));
    let sample = 1.01e-4;
    Some([
        (bv, 1e-6 * bv),
        (bw, 1e-6 * bw),
        (ov_v, 1e-3),
        (ov_w, 1e-3),
        (ts_v, sample),
        (ts_w, sample),
        (tr_v, sample),
        (tr_w, sample),
        (s_e, 1e-5 * s_e),
        (t_e, 1e-5 * t_e),
    ])
}

#[test]
fn c10_table2_against_an_independent_inner_loop() {
    for (name, robot) in worlds() {
        let c = table2_claim(&robot);
        let (_, value, verdict, _) = &c.plants[0];
        assert_eq!(c.id, "C10");
        let (mut ok, mut total) = (0, 0);
        for (k, (design, d, gains)) in [("D-I", 0.04, PiGains::D1), ("D-II", -0.04, PiGains::D2)]
            .into_iter()
            .enumerate()
        {
            let r = robot.clone().with_cg_offset(d);
            let Some(ours) = independent_entries(&r, gains) else {
                assert_eq!(value[design], "closed loop unstable", "{name} {design}");
                continue;
            };
            for ((key, paper), (want, tol)) in TABLE2[k].iter().zip(ours) {
                let entry = &value[design][*key];
                let got = num(&entry["ours"]);
                println!(
                    "{name} {design} {key}: code {got:.5}, independent {want:.5}, paper {paper}"
                );
                assert!(
                    (got - want).abs() <= tol,
                    "{name} {design} {key}: {got} vs {want}"
                );
                assert_eq!(num(&entry["paper"]), *paper, "{name} {design} {key}");
                // The verdict counts an entry within 10 % of the paper's; none may sit so close
                // to that edge that the tolerance above could flip it.
                let edge = 0.1 * paper.abs();
                assert!(
                    ((want - paper).abs() - edge).abs() > tol,
                    "{key} on the edge"
                );
                total += 1;
                ok += ((want - paper).abs() <= edge) as usize;
            }
        }
        println!("{name}: C10 {ok} of {total} within 10 %, verdict {verdict:?}");
        assert_eq!(*verdict, counts(ok, total), "{name}");
        // The note states the two counts.
        let note = &c.plants[0].3;
        assert!(
            note.starts_with(&format!("{ok} of {total} entries within 10 %")),
            "{name}: {note}"
        );
    }
}
