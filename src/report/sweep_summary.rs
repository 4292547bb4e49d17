//! `summary.csv`: one row per case, the swept values, the outcome, the stability facts, every
//! metric and whether the case is on the Pareto front of its plant.

use super::csv::format_value;
use crate::sweep::pareto::front_by_plant;
use crate::sweep::results::CaseResult;
use crate::sweep::spec::SweepSpec;
use std::collections::BTreeSet;
use std::fmt::Write;

fn cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), format_value),
        serde_json::Value::String(s) => s.replace([',', '"', '\n'], " "),
        other => other.to_string(),
    }
}

/// The CSV text for `results` (sorted by case index).
pub fn summary_csv(spec: &SweepSpec, results: &[CaseResult]) -> String {
    let metrics: BTreeSet<&str> = results
        .iter()
        .flat_map(|r| r.metrics.keys().map(String::as_str))
        .collect();
    let on_front = front_by_plant(results, &spec.objectives);
    let mut s = String::from("index,sample,plant");
    for a in &spec.axes {
        let _ = write!(s, ",{}", a.field);
    }
    s.push_str(
        ",label,cg_offset,v_eq,omega_eq,stable,max_real_pole,stability_margin,boundary_speed",
    );
    for m in &metrics {
        let _ = write!(s, ",{m}");
    }
    s.push_str(",on_front\n");
    for (r, f) in results.iter().zip(on_front) {
        let st = &r.stability;
        let _ = write!(s, "{},{},{}", r.index, r.sample, r.plant);
        for a in &spec.axes {
            let _ = write!(s, ",{}", r.params.get(&a.field).map_or(String::new(), cell));
        }
        let _ = write!(
            s,
            ",{},{},{},{},{},{},{},{}",
            r.label,
            format_value(st.cg_offset),
            format_value(st.v_eq),
            format_value(st.omega_eq),
            st.stable,
            format_value(st.max_real_pole),
            format_value(st.stability_margin),
            st.boundary_speed.map_or("none".into(), format_value)
        );
        for m in &metrics {
            let v = r.value(m);
            let _ = write!(s, ",{}", format_value(v));
        }
        let _ = writeln!(s, ",{f}");
    }
    s
}
