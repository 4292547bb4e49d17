//! Sweep figures: per plant, the Pareto front of the sweep's objectives (one panel per pair of
//! objectives) and one figure per axis (each objective against the axis's value).

use super::error::ReportError;
use super::figure::{Figure, Panel, Series, SeriesStyle};
use crate::sweep::pareto::front;
use crate::sweep::results::CaseResult;
use crate::sweep::spec::{Objective, SweepSpec};
use std::path::{Path, PathBuf};

/// tab10 grey, for dominated cases.
const GREY: usize = 7;
/// Colours of the front, by the rank of the first axis's value (tab10 without grey and the two
/// marker colours; wraps after seven values).
const FRONT: [usize; 7] = [0, 1, 2, 3, 4, 5, 6];
/// Marker colours of the paper's two c.g. positions.
const P1_COLOR: usize = 8;
const P2_COLOR: usize = 9;
/// The paper's P1 and P2 c.g. offsets, m (Table I: d = +-4 cm).
const PAPER_CG: [(f64, &str, usize); 2] = [
    (0.04, "c.g. of P1 (d = +4 cm)", P1_COLOR),
    (-0.04, "c.g. of P2 (d = -4 cm)", P2_COLOR),
];

/// An axis label with the key's unit.
fn label(o: &Objective) -> String {
    let k = o.key();
    let unit = match k {
        "stability_margin" | "max_real_pole" => " [1/s]",
        "boundary_speed" => " [m/s]",
        "max_violation_m" | "max_abs_x_error" | "max_abs_y_error" | "rms_y_error" => " [m]",
        "max_abs_heading_error" => " [rad]",
        "omega_overshoot" => " [%]",
        _ if k.ends_with("_s") => " [s]",
        _ if k.ends_with("voltage") => " [V]",
        _ => "",
    };
    match o {
        Objective::Minimize(_) => format!("{k}{unit}, lower is better"),
        Objective::Maximize(_) => format!("{k}{unit}, higher is better"),
    }
}

/// The finite range of `v` widened by 5 % on each side (by 1 when it is a single value);
/// `None` without finite values.
fn padded(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo > hi {
        return None;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
    Some((lo - pad, hi + pad))
}

/// Fixes the panel's ranges to its series' data, padded so no marker sits on an axis.
fn pad_panel(mut p: Panel) -> Panel {
    let x = padded(p.series.iter().flat_map(|s| s.x.clone()));
    let y = padded(p.series.iter().flat_map(|s| s.y.clone()));
    p.x_range = x;
    p.y_range = y;
    p
}

fn numeric(v: &serde_json::Value) -> f64 {
    v.as_f64()
        .or_else(|| v.as_bool().map(|b| f64::from(u8::from(b))))
        .unwrap_or(f64::NAN)
}

fn pareto_panel(
    spec: &SweepSpec,
    results: &[CaseResult],
    on: &[bool],
    a: usize,
    b: usize,
) -> Panel {
    let (oa, ob) = (&spec.objectives[a], &spec.objectives[b]);
    let xy = |sel: &dyn Fn(usize, &CaseResult) -> bool| -> (Vec<f64>, Vec<f64>) {
        results
            .iter()
            .enumerate()
            .filter(|(i, r)| sel(*i, r))
            .map(|(_, r)| (r.value(oa.key()), r.value(ob.key())))
            .unzip()
    };
    let mut p = Panel::new(
        format!("{} vs {}", ob.key(), oa.key()),
        label(oa),
        label(ob),
    );
    let (x, y) = xy(&|i, _| !on[i]);
    p = p.series(Series::new("dominated", x, y, SeriesStyle::Points).with_color(GREY));
    let field = &spec.axes[0].field;
    let mut vals: Vec<f64> = results
        .iter()
        .map(|r| r.params.get(field).map_or(f64::NAN, numeric))
        .collect();
    vals.sort_by(f64::total_cmp);
    vals.dedup();
    for (rank, v) in vals.iter().enumerate() {
        let (x, y) = xy(&|i, r| {
            on[i]
                && r.params
                    .get(field)
                    .map_or(f64::NAN, numeric)
                    .total_cmp(v)
                    .is_eq()
        });
        if x.is_empty() {
            continue;
        }
        // Labels round to 1e-9 (a Range's values carry float noise such as -0.04999999999999999).
        let shown = (v * 1e9).round() / 1e9;
        let s = Series::new(
            format!("front, {field} = {shown}"),
            x,
            y,
            SeriesStyle::Points,
        );
        p = p.series(s.with_color(FRONT[rank % FRONT.len()]));
    }
    for (d, name, color) in PAPER_CG {
        let (x, y) = xy(&|_, r| (r.stability.cg_offset - d).abs() < 1e-9);
        if !x.is_empty() {
            p = p.series(Series::new(name, x, y, SeriesStyle::Points).with_color(color));
        }
    }
    pad_panel(p)
}

/// Writes `pareto-<plant>.svg`/`.png` into `dir` for every plant of the results (the front of
/// each plant's cases); nothing when the sweep has fewer than two objectives.
pub fn pareto_figures(
    dir: &Path,
    spec: &SweepSpec,
    results: &[CaseResult],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut plants: Vec<&str> = results.iter().map(|r| r.plant.as_str()).collect();
    plants.sort_unstable();
    plants.dedup();
    let mut files = Vec::new();
    for p in plants {
        let rs: Vec<CaseResult> = results.iter().filter(|r| r.plant == p).cloned().collect();
        files.extend(pareto_figure(dir, spec, &rs, p)?);
    }
    Ok(files)
}

fn pareto_figure(
    dir: &Path,
    spec: &SweepSpec,
    results: &[CaseResult],
    plant: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    let n = spec.objectives.len();
    if n < 2 {
        return Ok(Vec::new());
    }
    let on = front(results, &spec.objectives);
    let panels: Vec<Panel> = (0..n)
        .flat_map(|a| ((a + 1)..n).map(move |b| (a, b)))
        .map(|(a, b)| pareto_panel(spec, results, &on, a, b))
        .collect();
    let count = panels.len();
    let title = format!(
        "{}, {plant} plant: Pareto front of {} cases ({} on the front)",
        spec.name,
        results.len(),
        on.iter().filter(|&&f| f).count()
    );
    Figure::grid(title, panels, count.min(3))
        .with_size(700 * count.min(3) as u32, 600)
        .save(dir, &format!("pareto-{plant}"))
}

/// Writes `axis-<k>.svg`/`.png` for every numeric axis k: each objective against the axis's
/// value, every case as a point, and per plant a line through the best value at each axis value
/// (the best over the other axes).
pub fn axis_figures(
    dir: &Path,
    spec: &SweepSpec,
    results: &[CaseResult],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let mut plants: Vec<&str> = results.iter().map(|r| r.plant.as_str()).collect();
    plants.sort_unstable();
    plants.dedup();
    for (k, axis) in spec.axes.iter().enumerate() {
        let x_of = |r: &CaseResult| r.params.get(&axis.field).map_or(f64::NAN, numeric);
        let mut panels = Vec::new();
        for o in &spec.objectives {
            let mut p = Panel::new(o.key(), axis.field.clone(), label(o));
            for (c, plant) in plants.iter().enumerate() {
                let rs: Vec<&CaseResult> = results.iter().filter(|r| r.plant == *plant).collect();
                let (x, y): (Vec<f64>, Vec<f64>) =
                    rs.iter().map(|r| (x_of(r), r.value(o.key()))).unzip();
                let mut xs = x.clone();
                xs.retain(|v| v.is_finite());
                xs.sort_by(f64::total_cmp);
                xs.dedup();
                let best: Vec<f64> = xs
                    .iter()
                    .map(|xv| {
                        rs.iter()
                            .filter(|r| x_of(r) == *xv)
                            .map(|r| o.cost(r.value(o.key())))
                            .filter(|v| v.is_finite())
                            .fold(f64::NAN, f64::min)
                    })
                    .map(|c| o.cost(c))
                    .collect();
                p = p.series(
                    Series::new(format!("{plant}, cases"), x, y, SeriesStyle::Points).with_color(c),
                );
                p = p.series(
                    Series::new(format!("{plant}, best"), xs, best, SeriesStyle::LineMarkers)
                        .with_color(c),
                );
            }
            panels.push(pad_panel(p));
        }
        let n = panels.len();
        let title = format!("{}: objectives against {}", spec.name, axis.field);
        let fig = Figure::grid(title, panels, n.min(3)).with_size(600 * n.min(3) as u32, 500);
        files.extend(fig.save(dir, &format!("axis-{k}"))?);
    }
    Ok(files)
}
