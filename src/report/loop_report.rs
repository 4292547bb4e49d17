//! The inner-loop analysis (`inner`, `tune`) as JSON and as the text comparison with the
//! paper's Table II.

use super::json::to_json;
use super::loop_summary::AnalysisJson;
use crate::control::{InnerMargins, LoopAnalysis, PaperTable2};
use crate::linear::DelayMargin;
use serde_json::Value;

/// The analysis with its gains as the JSON object of `inner.json` (non-finite numbers as
/// null).
pub fn analysis_json(a: &LoopAnalysis) -> Value {
    to_json(&AnalysisJson::new(a))
}

fn fmt(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        format!("{x}")
    }
}

fn differs(ours: f64, paper: f64, rel: f64) -> &'static str {
    if !ours.is_finite() {
        return "differs";
    }
    let scale = paper.abs().max(1e-12);
    if ((ours - paper) / scale).abs() <= rel {
        "matches"
    } else {
        "differs"
    }
}

/// The human comparison with Table II (10 % relative agreement counts as "matches"; 0.5 dB for
/// the two quantities the paper prints in dB), as the lines `inner` and `tune` print.
pub fn comparison_text(a: &LoopAnalysis, paper: &PaperTable2) -> String {
    let mut out = String::new();
    out += &format!(
        "closed loop: {} ({} poles, slowest Re = {} 1/s)\n",
        if a.stable {
            "internally stable"
        } else {
            "NOT internally stable"
        },
        a.poles.len(),
        fmt(
            a.poles
                .iter()
                .map(|p| p.re)
                .fold(f64::NEG_INFINITY, f64::max),
            4
        )
    );
    out += &format!(
        "{:<22} {:>12} {:>12}  (paper's {} in Table II)\n",
        "quantity", "ours", "paper", paper.design
    );
    let row = |name: &str, ours: f64, paper_v: f64, verdict: &str| {
        format!(
            "{:<22} {:>12} {:>12}  {}\n",
            name,
            fmt(ours, 4),
            fmt(paper_v, 4),
            verdict
        )
    };
    let pk = &a.peaks;
    for (name, ours, pv) in [
        ("|S_e| peak", pk.s_e.gain, paper.s_e),
        ("|S_c| peak", pk.s_c.gain, paper.s_c),
        ("|T_e| peak", pk.t_e.gain, paper.t_e),
        ("|T_c| peak", pk.t_c.gain, paper.t_c),
    ] {
        out += &row(name, ours, pv, differs(ours, pv, 0.1));
    }
    for (name, ours, pv) in [
        ("KS_e peak (dB)", pk.ks_e.db, paper.ks_e_db),
        ("PS_c peak (dB)", pk.ps_c.db, paper.ps_c_db),
    ] {
        let verdict = if ours.is_finite() && (ours - pv).abs() <= 0.5 {
            "matches"
        } else {
            "differs"
        };
        out += &row(name, ours, pv, verdict);
    }
    if let Some(ch) = &a.channels {
        let (v, w) = (&ch[0], &ch[1]);
        let bv = v.bandwidth.unwrap_or(f64::NAN);
        let bw = w.bandwidth.unwrap_or(f64::NAN);
        for (name, ours, pv) in [
            ("v settling (s)", v.step.settling_time, paper.v_ts),
            ("omega settling (s)", w.step.settling_time, paper.omega_ts),
            ("v rise (s)", v.step.rise_time, paper.v_tr),
            ("omega rise (s)", w.step.rise_time, paper.omega_tr),
            ("B_v (rad/s)", bv, paper.b_v),
            ("B_omega (rad/s)", bw, paper.b_omega),
            ("v overshoot (%)", v.step.overshoot, paper.v_overshoot),
            (
                "omega overshoot (%)",
                w.step.overshoot,
                paper.omega_overshoot,
            ),
        ] {
            out += &row(name, ours, pv, differs(ours, pv, 0.1));
        }
    }
    out += "note: \"matches\" means within 10 % (0.5 dB for KS_e, PS_c). With Table I's back-EMF \
            the plant is far more damped than the paper's analysis implies (docs/paper-notes.md), \
            so differences are expected; the model is not tuned to match.\n";
    out
}

/// The delay margin of `m` in words: `N ms (locus crossing at W rad/s, phase margin P deg)`,
/// `infinite (no locus reaches unit gain)` or `none: the loop is unstable without delay`.
fn delay_text(m: &DelayMargin) -> String {
    match (m.stable, m.critical) {
        (false, _) => "none: the loop is unstable without delay".into(),
        (true, None) => "infinite (no characteristic locus reaches unit gain)".into(),
        (true, Some(c)) => format!(
            "{} ms (locus crossing at {} rad/s, phase margin {} deg)",
            fmt(c.delay * 1e3, 3),
            fmt(c.omega, 3),
            fmt(c.phase_margin.to_degrees(), 2)
        ),
    }
}

/// The margins at the plant inputs as the lines `inner` prints: the delay margin of the
/// sampled loop and of the continuous-time loop, the hold's own delay, and the loop-at-a-time
/// gain and phase margins of each channel.
pub fn margins_text(m: &InnerMargins) -> String {
    let method = match m.method {
        crate::control::Discretization::Tustin => "Tustin",
        crate::control::Discretization::Zoh => "ZOH",
    };
    let mut out = format!(
        "delay margin (common delay of both voltages): {} at {} Hz ({method} PI, ZOH plant); \
         continuous-time loop: {}; the hold's own delay T/2 = {} ms\n",
        delay_text(&m.discrete),
        m.rate_hz,
        delay_text(&m.continuous),
        fmt(m.discretization_delay() * 1e3, 3)
    );
    for (name, c) in ["v (e_bar)", "omega (delta_e)"].iter().zip(&m.channels) {
        out += &format!(
            "loop-at-a-time margins, input {name}: gain margin {} dB at {} rad/s, phase margin \
             {} deg at {} rad/s\n",
            fmt(20.0 * c.gain_margin.log10(), 2),
            fmt(c.phase_crossover, 3),
            fmt(c.phase_margin, 2),
            fmt(c.gain_crossover, 3)
        );
    }
    out
}
