//! Claims C1-C16 of the paper (see `docs/paper-notes.md`), each
//! computed from our models and runs, with a verdict per plant.

use super::claim_rules::{c7_verdict, c8_verdict, c9_parts, within_ten_percent};
use super::maps::{dc_gain, max_real_pole, plant_sigma};
use super::verdict::Verdict;
use crate::control::tracking::TrackingDesign;
use crate::model::{LinearDynamics, LpvPlant};
use crate::numeric::{bisect, Stop};
use crate::robot::Robot;
use serde_json::{json, Value};

/// C11's tolerance on the tracker gains: half a unit in the last digit the paper prints (1.8,
/// 2.6, 2.7).
pub const C11_TOLERANCE: f64 = 0.05;

/// One claim with the paper's statement and our findings per plant.
#[derive(Clone, Debug)]
pub struct Claim {
    /// `C1` .. `C16`.
    pub id: &'static str,
    /// What the paper says.
    pub paper: &'static str,
    /// (plant name, value as JSON, verdict, note).
    pub plants: Vec<(&'static str, Value, Verdict, String)>,
}

impl Claim {
    fn model(
        id: &'static str,
        paper: &'static str,
        value: Value,
        v: Verdict,
        note: String,
    ) -> Claim {
        Claim {
            id,
            paper,
            plants: vec![
                ("lpv", value, v, note),
                (
                    "physics",
                    Value::Null,
                    Verdict::NotChecked,
                    "a property of the linear model; `diffdrive validate` measures how closely the \
                     physics plant follows it"
                        .into(),
                ),
            ],
        }
    }

    /// As JSON: `{"id", "paper", "plants": {"lpv": {"value", "verdict", "note"}, ...}}`.
    pub fn to_json(&self) -> Value {
        let mut plants = serde_json::Map::new();
        for (p, value, v, note) in &self.plants {
            plants.insert(
                p.to_string(),
                json!({"value": value, "verdict": v.label(), "note": note}),
            );
        }
        json!({"id": self.id, "paper": self.paper, "plants": plants})
    }
}

fn lin(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The claims that follow from the models alone (C1-C9, C11, C16) for `robot` (its motor
/// constants; the c.g. offset is varied as each claim needs). `bandwidths` are our inner-loop
/// (B_v, B_omega) for D-I and D-II when known (for C16).
pub fn model_claims(robot: &Robot, bandwidths: Option<[(f64, f64); 2]>) -> Vec<Claim> {
    let mut out = Vec::new();
    claim_c1(robot, &mut out);
    claim_c2(robot, &mut out);
    claim_c3(robot, &mut out);
    claim_c4(robot, &mut out);
    claim_c5_c6(robot, &mut out);
    claim_c7(robot, &mut out);
    claim_c8(robot, &mut out);
    claim_c9(robot, &mut out);
    claim_c11(robot, &mut out);
    claim_c16(robot, bandwidths, &mut out);
    out
}

/// Claim C1, computed from the models; pushed onto `out`.
fn claim_c1(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    let r0 = at(0.0);
    let a_max = LinearDynamics::new(&r0, 2.0, w).a.amax();
    let g0 = dc_gain(&LpvPlant::new(&r0, 2.0, w)).map(|g| g[(0, 1)].abs().max(g[(1, 0)].abs()));
    let cross = g0.unwrap_or(f64::NAN);
    out.push(Claim::model(
        "C1",
        "d = 0 makes the A matrix of eq. (2) zero: a decoupled gain-integrator plant",
        json!({"max_abs_A_eq2": a_max, "max_cross_dc_gain_eq3": cross}),
        // The cross gain at d = 0 comes out exactly 0 for both bundled motor sets
        // (tests/it/study/claims/c1_c2.rs prints it); 1e-12 only allows for rounding.
        Verdict::from_counts((a_max == 0.0) as usize + (cross < 1e-12) as usize, 2),
        "eq. (2) A and the off-diagonal DC gains of eq. (3) at d = 0, (2, 1.2)".into(),
    ));
}

/// Claim C2, computed from the models; pushed onto `out`.
fn claim_c2(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    // Per sign of d: [points, points agreeing] (stable for d > 0, unstable for d < 0).
    // The grid has no d = 0 and every v > 0, so the trace -m_c d v / I_hat is never zero and no
    // eigenvalue has a zero real part: strict and non-strict comparisons below give the same
    // counts.
    let (mut pos, mut neg) = ([0usize; 2], [0usize; 2]);
    for &d in &[-0.06, -0.04, -0.02, -0.005, 0.005, 0.02, 0.04, 0.06] {
        for &v in &[0.5, 1.0, 2.0, 3.0, 5.0] {
            let ev = crate::model::mechanical_eigenvalues(&at(d), v, w);
            let stable = ev.iter().all(|z| z.re < 0.0);
            let unstable = ev.iter().all(|z| z.re > 0.0);
            let (side, agrees) = if d > 0.0 {
                (&mut pos, stable)
            } else {
                (&mut neg, unstable)
            };
            side[0] += 1;
            side[1] += agrees as usize;
        }
    }
    let (ok, total) = (pos[1] + neg[1], pos[0] + neg[0]);
    out.push(Claim::model(
        "C2",
        "eq. (2) alone: stable for d > 0, unstable for d < 0",
        json!({"grid_points_agreeing": ok, "grid_points": total,
               "d_positive_points": pos[0], "d_positive_stable": pos[1],
               "d_negative_points": neg[0], "d_negative_unstable": neg[1]}),
        Verdict::from_counts(ok, total),
        "closed-form eigenvalues on d in {+-0.5..6 cm} x v in {0.5..5}, omega = 1.2".into(),
    ));
}

/// Claim C3, computed from the models; pushed onto `out`.
fn claim_c3(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    let vs = lin(0.0, 5.0, 51);
    let ds_pos = lin(0.0, 0.06, 31);
    let (mut st, mut n) = (0, 0);
    // On this grid the largest real part is at most -28.1 (Table I) and -2.74 (k_b = 0),
    // far from the stability boundary (measured with `study::maps::max_real_pole` over the
    // same grid).
    for &v in &vs {
        for &d in &ds_pos {
            n += 1;
            st += (max_real_pole(&at(d), v, w) < 0.0) as usize;
        }
    }
    out.push(Claim::model(
        "C3",
        "with motors, eq. (3) is stable for all d >= 0 (omega = 1.2, v in [0, 5])",
        json!({"stable_points": st, "points": n, "v_eq_range": [vs[0], vs[vs.len() - 1]],
               "d_range": [ds_pos[0], ds_pos[ds_pos.len() - 1]]}),
        if st == n {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        },
        "51 x 31 grid".into(),
    ));
}

/// Claim C4, computed from the models; pushed onto `out`.
fn claim_c4(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    let p2 = at(-0.04);
    // `f(20.0) < 0.0` and `f(-0.14) < 0.0`: stable at the search's end, so no onset, no rho.
    let onset = {
        let f = |v: f64| max_real_pole(&p2, v, w);
        if f(20.0) < 0.0 {
            f64::NAN
        } else {
            // Both bisections below count an exact zero at a midpoint as unstable; they end
            // with brackets of 20 / 2^60 m/s and 0.14 / 2^60 m.
            bisect(0.0, 20.0, Stop::Halvings(60), |v| f(v) >= 0.0).b
        }
    };
    let rho = |v: f64| {
        let f = |d: f64| max_real_pole(&at(d), v, w);
        if f(-0.14) < 0.0 {
            return f64::NAN;
        }
        -bisect(-0.14, 0.0, Stop::Halvings(60), |d| f(d) < 0.0).b
    };
    let rhos: Vec<f64> = [2.0, 3.0, 4.0, 5.0].iter().map(|&v| rho(v)).collect();
    let shrinks = rhos.windows(2).all(|p| p[1] < p[0]);
    let near = (onset - 1.35).abs() < 0.1 * 1.35;
    out.push(Claim::model(
        "C4",
        "for d < 0 the plant is stable for v_eq < 1.35 m/s; above, a marginal d = -rho exists and rho shrinks as v_eq grows",
        json!({"onset_v_for_d_minus_0_04": onset, "rho_at_v_2_3_4_5": rhos}),
        Verdict::from_counts(near as usize + shrinks as usize, 2),
        "onset by bisection on v for d = -0.04 m; rho by bisection on d (down to -14 cm, the chassis end)".into(),
    ));
}

/// Claim C5 and C6, computed from the models; pushed onto `out`.
fn claim_c5_c6(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    let ds = lin(-0.06, 0.06, 61);
    let (mut mono, mut rows, mut kept) = (0, 0, 0);
    // The stable filter's count is reported as `stable_points`.
    for &v in &[0.5, 1.0, 2.0, 3.0, 4.0, 5.0] {
        let g: Vec<f64> = ds
            .iter()
            .filter(|&&d| max_real_pole(&at(d), v, w) < 0.0)
            .map(|&d| dc_gain(&LpvPlant::new(&at(d), v, w)).map_or(f64::NAN, |g| g[(1, 1)]))
            .collect();
        rows += 1;
        kept += g.len();
        mono += g.windows(2).all(|p| p[1] < p[0]) as usize;
    }
    out.push(Claim::model(
        "C5",
        "the DC gain of P(delta_e -> omega) grows as d decreases, up to marginal stability",
        json!({"speeds_monotone": mono, "speeds": rows, "stable_points": kept,
               "d_range": [ds[0], ds[ds.len() - 1]]}),
        Verdict::from_counts(mono, rows),
        "d from -6 to 6 cm over the stable part, v_eq in {0.5, 1, 2, 3, 4, 5}".into(),
    ));
    let gw = |d: f64, v: f64| dc_gain(&LpvPlant::new(&at(d), v, w)).map_or(f64::NAN, |g| g[(1, 1)]);
    let eps = 0.01;
    let (gp1, gp2) = (gw(eps, 1.0), gw(eps, 2.0));
    let (gm1, gm2) = (gw(-eps, 1.0), gw(-eps, 2.0));
    out.push(Claim::model(
        "C6",
        "as v_eq grows, that DC gain falls for d = +eps and rises for d = -eps",
        json!({"eps": eps, "d_plus": [gp1, gp2], "d_minus": [gm1, gm2], "v_eq": [1.0, 2.0]}),
        Verdict::from_counts((gp2 < gp1) as usize + (gm2 > gm1) as usize, 2),
        "DC gain at v_eq = 1 and 2 m/s".into(),
    ));
}

/// Claim C7, computed from the models; pushed onto `out`.
fn claim_c7(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    let gv: Vec<f64> = [-0.04, 0.0, 0.04]
        .iter()
        .flat_map(|&d| [0.5, 2.0, 5.0].map(|v| (d, v)))
        .filter(|&(d, v)| max_real_pole(&at(d), v, w) < 0.0)
        .map(|(d, v)| dc_gain(&LpvPlant::new(&at(d), v, w)).map_or(f64::NAN, |g| g[(0, 0)]))
        .collect();
    let (lo, hi) = gv
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let spread = (hi - lo) / hi.abs();
    out.push(Claim::model(
        "C7",
        "the v-channel is hardly affected by d and v_eq",
        json!({"dc_gain_e_bar_to_v_min": lo, "max": hi, "relative_spread": spread}),
        c7_verdict(spread),
        "DC gain of P(e_bar -> v) over d in {-4, 0, 4} cm, v_eq in {0.5, 2, 5} (stable points); holds below 10 % spread".into(),
    ));
}

/// Claim C8, computed from the models; pushed onto `out`.
fn claim_c8(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let p2 = robot.clone().with_cg_offset(-0.04);
    let pole = max_real_pole(&p2, 2.0, w);
    out.push(Claim::model(
        "C8",
        "P2 has a right-half-plane pole at 1.15 in its lateral dynamics",
        json!({"max_real_pole": pole}),
        c8_verdict(pole),
        "largest real part of the poles of eq. (3) at (2, 1.2), d = -0.04 m; 'partly' when unstable but not within 10 % of 1.15".into(),
    ));
}

/// Claim C9, computed from the models; pushed onto `out`.
fn claim_c9(robot: &Robot, out: &mut Vec<Claim>) {
    let w = 1.2;
    let at = |d: f64| robot.clone().with_cg_offset(d);
    let p2 = robot.clone().with_cg_offset(-0.04);
    let db = |x: f64| 20.0 * x.log10();
    let s1 = plant_sigma(&LpvPlant::new(&at(0.04), 2.0, w), 1e-2);
    let s2 = plant_sigma(&LpvPlant::new(&p2, 2.0, w), 1e-2);
    let checks = c9_parts([db(s1[0]), db(s1[1])], [db(s2[0]), db(s2[1])]);
    out.push(Claim::model(
        "C9",
        "at low frequency sigma_min of P1, P2 is near -20 dB; sigma_max of P2 is near 10 dB, 20 dB above P1",
        json!({"P1_sigma_db": [db(s1[0]), db(s1[1])], "P2_sigma_db": [db(s2[0]), db(s2[1])], "omega": 0.01}),
        Verdict::from_counts(checks.iter().filter(|&&c| c).count(), checks.len()),
        "singular values at 0.01 rad/s; each part within 3 dB".into(),
    ));
}

/// Claim C11, computed from the models; pushed onto `out`.
fn claim_c11(_robot: &Robot, out: &mut Vec<Claim>) {
    let design = |omega_r: f64| {
        TrackingDesign {
            zeta_1: std::f64::consts::FRAC_1_SQRT_2,
            omega_n1: 1.27,
            zeta_2: std::f64::consts::FRAC_1_SQRT_2,
            omega_n2: 3.8,
            v_r: 2.0,
            omega_r,
        }
        .gains()
    };
    let g = design(2.0);
    let g0 = design(0.0);
    // The paper prints two significant digits: a gain agrees when it rounds to the printed
    // value, |ours - paper| <= 0.05. The paper states no omega_r for the design, so k_y is
    // judged at omega_r = 0 (the parameters it does state); k_y at omega_r = 2 is reported.
    let (paper_kx, paper_ky, paper_kt) = (1.8, 2.6, 2.7);
    let agrees = |ours: f64, paper: f64| (ours - paper).abs() <= C11_TOLERANCE;
    let parts = [
        agrees(g0.k_x, paper_kx),
        agrees(g0.k_y, paper_ky),
        agrees(g0.k_theta, paper_kt),
    ];
    out.push(Claim::model(
        "C11",
        "k_x = 1.8, k_y = 2.6, k_theta = 2.7 from zeta = 1/sqrt 2, omega_n1 = 1.27, omega_n2 = 3.8",
        json!({"k_x": g0.k_x, "k_theta": g0.k_theta, "k_y_at_omega_r_0": g0.k_y,
               "k_y_at_omega_r_2": g.k_y, "tolerance": C11_TOLERANCE}),
        Verdict::from_counts(parts.iter().filter(|&&p| p).count(), parts.len()),
        format!(
            "each gain within {C11_TOLERANCE} of the printed value (k_x, k_y, k_theta: {:?}); \
             k_y at omega_r = 0 is {:.3}, at omega_r = 2.0 rad/s (not stated in the paper) {:.3}",
            parts, g0.k_y, g.k_y
        ),
    ));
}

/// Claim C16, computed from the models; pushed onto `out`.
fn claim_c16(_robot: &Robot, bandwidths: Option<[(f64, f64); 2]>, out: &mut Vec<Claim>) {
    let f = 15.0 * 2.0 * std::f64::consts::PI;
    let paper_b = 19.05f64;
    let mut value = json!({"two_pi_f": f, "paper_max_bandwidth": paper_b,
        "mpc_rule_5x": 5.0 * paper_b, "tracking_rule_10x": 10.0 * paper_b});
    let mut parts = vec![f >= 5.0 * paper_b, f >= 10.0 * paper_b];
    if let Some(bw) = bandwidths {
        let ours = bw.iter().fold(0.0f64, |m, (a, b)| m.max(*a).max(*b));
        value["our_max_bandwidth"] = json!(ours);
        parts.push(f >= 5.0 * ours);
        parts.push(f >= 10.0 * ours);
    }
    out.push(Claim::model(
        "C16",
        "15 Hz satisfies 2 pi f >= 5 max(B_v, B_omega) (MPC) and >= 10 max (tracking)",
        value,
        Verdict::from_counts(parts.iter().filter(|&&p| p).count(), parts.len()),
        "arithmetic with the paper's Table II bandwidths (and ours when known)".into(),
    ));
}

/// Claim C10: Table II against our loop analysis of P1/D-I and P2/D-II at (2, 1.2) for
/// `robot`'s motor constants. Each entry within 10 % of the paper's counts as matching; a
/// design whose closed loop is unstable contributes no entries.
pub fn table2_claim(robot: &Robot) -> Claim {
    use crate::control::{LoopAnalysis, PaperTable2, PiGains};
    let mut value = serde_json::Map::new();
    let (mut ok, mut total) = (0, 0);
    for (name, d, gains, paper) in [
        ("D-I", 0.04, PiGains::D1, PaperTable2::D1),
        ("D-II", -0.04, PiGains::D2, PaperTable2::D2),
    ] {
        let r = robot.clone().with_cg_offset(d);
        let Ok(la) = LoopAnalysis::for_robot(&r, 2.0, 1.2, &gains) else {
            continue;
        };
        let Some(ch) = la.channels else {
            value.insert(name.into(), serde_json::json!("closed loop unstable"));
            continue;
        };
        let pairs = [
            ("B_v", ch[0].bandwidth.unwrap_or(f64::NAN), paper.b_v),
            (
                "B_omega",
                ch[1].bandwidth.unwrap_or(f64::NAN),
                paper.b_omega,
            ),
            ("v_overshoot", ch[0].step.overshoot, paper.v_overshoot),
            (
                "omega_overshoot",
                ch[1].step.overshoot,
                paper.omega_overshoot,
            ),
            ("v_settling", ch[0].step.settling_time, paper.v_ts),
            ("omega_settling", ch[1].step.settling_time, paper.omega_ts),
            ("v_rise", ch[0].step.rise_time, paper.v_tr),
            ("omega_rise", ch[1].step.rise_time, paper.omega_tr),
            ("S_e", la.peaks.s_e.gain, paper.s_e),
            ("T_e", la.peaks.t_e.gain, paper.t_e),
        ];
        let mut m = serde_json::Map::new();
        for (k, ours, theirs) in pairs {
            total += 1;
            ok += within_ten_percent(ours, theirs) as usize;
            m.insert(
                k.into(),
                // serde_json writes a non-finite f64 as null, as report::finite_or_null does.
                serde_json::json!({"ours": ours, "paper": theirs}),
            );
        }
        value.insert(name.into(), serde_json::Value::Object(m));
    }
    Claim {
        id: "C10",
        paper: "Table II: B_v = 9.02 / 9.05, B_omega = 18.26 / 19.05 rad/s; overshoots, settling and rise times, |S_e|, |T_e| peaks (D-I / D-II)",
        plants: vec![
            (
                "lpv",
                serde_json::Value::Object(value),
                Verdict::from_counts(ok, total),
                format!("{ok} of {total} entries within 10 % (`diffdrive inner` shows all of Table II)"),
            ),
            (
                "physics",
                serde_json::Value::Null,
                Verdict::NotChecked,
                "a property of the linear loop; `diffdrive validate` measures how the physics plant follows it".into(),
            ),
        ],
    }
}
