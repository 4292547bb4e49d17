//! The inner-loop analysis (`inner`, `tune`) as JSON and as the text comparison with the
//! paper's Table II.

use crate::control::{LoopAnalysis, PaperTable2, PiGains};
use crate::report::json::finite_or_null;
use serde_json::{json, Value};

/// The gains as the `gains` object of `inner --json`.
fn gains_json(g: &PiGains) -> Value {
    json!({"g1": g.g1, "z1": g.z1, "g2": g.g2, "z2": g.z2, "rolloff": g.rolloff})
}

/// The analysis as the JSON object of `inner --json` (non-finite numbers as null).
pub fn analysis_json(a: &LoopAnalysis) -> Value {
    let poles: Vec<Value> = a
        .poles
        .iter()
        .map(|p| json!({"re": finite_or_null(p.re), "im": finite_or_null(p.im)}))
        .collect();
    let channel = |k: usize| match &a.channels {
        Some(ch) => {
            let c = &ch[k];
            json!({
                "rise_time": finite_or_null(c.step.rise_time),
                "settling_time": finite_or_null(c.step.settling_time),
                "overshoot": finite_or_null(c.step.overshoot),
                "peak": finite_or_null(c.step.peak),
                "peak_time": finite_or_null(c.step.peak_time),
                "bandwidth": c.bandwidth.map_or(Value::Null, finite_or_null),
            })
        }
        None => Value::Null,
    };
    let mut peaks = serde_json::Map::new();
    let mut peaks_db = serde_json::Map::new();
    let mut peak_freq = serde_json::Map::new();
    for (name, p) in a.peaks.named() {
        peaks.insert(name.into(), finite_or_null(p.gain));
        peaks_db.insert(name.into(), finite_or_null(p.db));
        peak_freq.insert(name.into(), finite_or_null(p.omega));
    }
    json!({
        "stable": a.stable,
        "gains": gains_json(&a.gains),
        "closed_loop_poles": poles,
        "channels": {"v": channel(0), "omega": channel(1)},
        "peaks": peaks,
        "peaks_db": peaks_db,
        "peak_frequencies": peak_freq,
    })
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
