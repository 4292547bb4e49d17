//! `diffdrive reproduce [--out DIR] [--plant lpv|nonlinear|physics|all]`: every figure, table and claim of
//! the paper, for the Table I robot and for its back-EMF-free variant, with `report.md` and
//! `claims.json`.

use super::study::bundled;
use super::CliError;
use crate::plant::PlantKind;
use crate::report::doc::{Block, Doc};
use crate::report::reproduce_doc::{
    caption, claims_table, racing_table, racing_timings, table2_table,
};
use crate::report::reproduce_files::{write_run_csv, write_text};
use crate::report::write_json_value;
use crate::robot::Robot;
use crate::scene::load_robot;
use crate::study::claims::{model_claims, Claim};
use crate::study::tracking::{run_tracking_study, verdicts};
use std::path::{Path, PathBuf};

/// Arguments of `reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (default out/reproduce).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Plants for the simulated claims (tracking, racing). `all` is all three, as for `run`;
    /// without the flag: lpv and physics.
    #[arg(long, value_enum)]
    pub plant: Option<super::PlantChoice>,
    /// Keep every inner-loop sample (1 kHz) in the run CSVs and each run's SVG figures (1 kHz
    /// polylines, up to about 1 MB each); by default the run CSVs hold the rows of the outer
    /// ticks only and the run figures are written as PNG only.
    #[arg(long)]
    pub full_rate_csv: bool,
}

/// The two worlds the study runs in.
pub const VARIANTS: [(&str, &str); 2] = [
    ("table1", "Table I motor constants (k_b = 9.5e-3 V s/rad)"),
    ("no-backemf", "back-EMF removed (k_b = 0, damping kept)"),
];

fn variant_robot(name: &str) -> Result<Robot, CliError> {
    let file = if name == "table1" {
        "table1.ron"
    } else {
        "table1-no-backemf.ron"
    };
    Ok(load_robot(&bundled("robots").join(file))?)
}

/// C10: Table II against our loop analysis of P1/D-I and P2/D-II at (2, 1.2) for `robot`'s
/// motor constants. Each entry within 10 % counts as matching.
fn table2_claim(robot: &Robot) -> Claim {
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
            ok += ((ours - theirs).abs() <= 0.1 * theirs.abs()) as usize;
            m.insert(
                k.into(),
                serde_json::json!({"ours": crate::report::finite_or_null(ours), "paper": theirs}),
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
                crate::study::verdict::Verdict::from_counts(ok, total),
                format!("{ok} of {total} entries within 10 % (`diffdrive inner` shows all of Table II)"),
            ),
            (
                "physics",
                serde_json::Value::Null,
                crate::study::verdict::Verdict::NotChecked,
                "a property of the linear loop; `diffdrive validate` measures how the physics plant follows it".into(),
            ),
        ],
    }
}

/// Poses at the outer ticks of a racing run and its captured horizons, as an animated lap.
fn lap_block(
    r: &crate::study::racing::RacingRow,
    variant: &str,
    out: &Path,
) -> Result<Option<Block>, CliError> {
    use crate::report::lap_svg::{lap_svg, LapAnimation};
    let file = crate::study::racing::RACE_SCENES
        .iter()
        .find(|(n, _)| *n == r.robot)
        .map_or("p1-d1-orca.ron", |(_, f)| f);
    let scene = crate::scene::load_scene(&bundled("racing").join(file))?;
    let footprint = scene.robots.first().map_or((0.28, 0.25), |(_, rb)| {
        (rb.chassis_length, rb.chassis_width)
    });
    let rec = &r.result.record;
    let ticks: Vec<usize> = (0..rec.t.len())
        .filter(|&i| rec.outer_tick.get(i) == Some(&true))
        .collect();
    let pick = |v: &[f64]| ticks.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let (t, x, y, th) = (pick(&rec.t), pick(&rec.x), pick(&rec.y), pick(&rec.theta));
    let every = crate::study::observers::HORIZON_EVERY;
    let horizons: Vec<(f64, Vec<(f64, f64)>)> = r
        .result
        .horizons
        .iter()
        .enumerate()
        .filter_map(|(k, h)| t.get(k * every).map(|&tk| (tk, h.clone())))
        .collect();
    let title = format!(
        "{} — {}, H_p = {}, {} plant: {}",
        r.result.scene,
        r.robot,
        r.horizon,
        r.result.plant.name(),
        r.result.label()
    );
    let Some(svg) = lap_svg(&LapAnimation {
        borders: &r.result.borders,
        t: &t,
        x: &x,
        y: &y,
        theta: &th,
        horizons: &horizons,
        footprint,
        title: &title,
    }) else {
        return Ok(None);
    };
    let rel = format!(
        "{variant}/racing/lap-{}-h{}-{}.svg",
        r.robot,
        r.horizon,
        r.result.plant.name()
    );
    write_text(&out.join(&rel), &svg)?;
    Ok(Some(Block::InlineSvg {
        svg,
        file: rel,
        caption: format!(
            "Animated lap ({title}), in simulated time: the green rectangle is the chassis \
             footprint centred on the recorded (x, y) at each outer tick, the black tick its \
             heading, the red line the MPC's predicted horizon captured every {every} outer steps."
        ),
    }))
}

/// Runs the command.
pub fn run(a: ReproduceArgs) -> Result<(), CliError> {
    let t0 = std::time::Instant::now();
    let plants = match a.plant {
        None => vec![PlantKind::Lpv, PlantKind::Physics],
        some => super::PlantChoice::resolve(some, PlantKind::Lpv),
    };
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/reproduce"));
    let mut doc = Doc::new("diffdrive: the paper's claims, reproduced");
    doc.para(
        "Generated by `diffdrive reproduce`. Each claim lists the paper's statement, our value \
         and a verdict per plant. Claims about the linear model are checked on it; the \
         simulated claims (tracking, racing) are run on each plant. Wall-clock timings of this \
         machine are in timings.json, not here, so that two runs write identical reports.",
    );
    let mut all_json = Vec::new();
    let mut timings = Vec::new();
    for (variant, label) in VARIANTS {
        let v = variant_section(&a, &plants, variant, label, &out)?;
        doc.blocks.extend(v.blocks);
        timings.push(v.timings);
        all_json.push(v.claims);
    }
    let claims_json = serde_json::json!({
        "claims": all_json[0]["claims"].clone(),
        "variants": all_json,
    });
    write_json_value(&out.join("claims.json"), &claims_json)?;
    write_text(&out.join("report.md"), &doc.to_markdown())?;
    write_text(&out.join("report.html"), &doc.to_html())?;
    let wall = t0.elapsed().as_secs_f64();
    write_json_value(
        &out.join("timings.json"),
        &serde_json::json!({"wall_time_s": wall, "variants": timings}),
    )?;
    println!(
        "wrote {}, {}, {} and {} in {wall:.1} s",
        out.join("report.html").display(),
        out.join("report.md").display(),
        out.join("claims.json").display(),
        out.join("timings.json").display(),
    );
    Ok(())
}

/// One parameter world's part of the report: its document blocks, its claims (as JSON, with
/// the variant's name) and its racing timings.
struct VariantSection {
    blocks: Vec<Block>,
    claims: serde_json::Value,
    timings: serde_json::Value,
}

/// `files`' PNGs as figure blocks, with paths relative to `out`.
fn figure_blocks(out: &Path, files: &[PathBuf]) -> Vec<Block> {
    let rel = |f: &PathBuf| {
        f.strip_prefix(out)
            .unwrap_or(f)
            .to_string_lossy()
            .replace('\\', "/")
    };
    files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "png"))
        .map(|f| Block::Figure {
            src: rel(f),
            caption: caption(&rel(f)),
        })
        .collect()
}

/// Runs and writes one parameter world (`variant`) into `out/<variant>`.
fn variant_section(
    a: &ReproduceArgs,
    plants: &[PlantKind],
    variant: &str,
    label: &str,
    out: &Path,
) -> Result<VariantSection, CliError> {
    let robot = variant_robot(variant)?;
    let dir = out.join(variant);
    let model_figs = super::analyze::write_map(&robot, super::analyze::MapKind::All, &dir)?;
    // Figure 5 and Table II of our loop (P1 with D-I, at (2, 1.2)).
    let mut inner_figs = Vec::new();
    let p1 = robot.clone().with_cg_offset(0.04);
    if let Ok(la) =
        crate::control::LoopAnalysis::for_robot(&p1, 2.0, 1.2, &crate::control::PiGains::D1)
    {
        inner_figs.extend(super::inner::write_inner_outputs(&dir, &p1, 2.0, 1.2, &la)?);
    }
    let mut claims: Vec<Claim> = model_claims(&robot, None);
    let tracking_figs = tracking_part(a, plants, variant, &dir, &mut claims)?;
    claims.push(table2_claim(&robot));
    let horizons = [10usize, 15, 20, 25];
    let (racing, racing_figs, laps) = racing_part(a, plants, variant, &horizons, out, &mut claims)?;
    claims.sort_by_key(|c| c.id[1..].parse::<u32>().unwrap_or(99));
    let mut doc = Doc::new("");
    doc.heading(1, label);
    doc.heading(
        2,
        "II. Modelling: the linear model, eq. (2)-(3) (claims C1-C9)",
    );
    doc.blocks.extend(figure_blocks(out, &model_figs));
    doc.heading(
        2,
        "III. Inner loop: Table II and Figure 5 (claims C10, C16)",
    );
    if let Some(c10) = claims.iter().find(|c| c.id == "C10") {
        doc.push(table2_table(&c10.plants[0].1));
    }
    doc.blocks.extend(figure_blocks(out, &inner_figs));
    doc.heading(
        2,
        "IV-A. Outer loop: trajectory tracking, Figure 6 (claims C11-C13)",
    );
    doc.blocks.extend(figure_blocks(out, &tracking_figs));
    doc.heading(
        2,
        "IV-B. Outer loop: racing with MPC, Figures 9-10 (claims C14, C15)",
    );
    doc.push(racing_table(&racing));
    doc.blocks.extend(laps);
    doc.blocks.extend(figure_blocks(out, &racing_figs));
    doc.heading(2, "Claims C1-C16");
    doc.push(claims_table(&claims));
    Ok(VariantSection {
        blocks: doc.blocks,
        claims: serde_json::json!({
            "variant": variant,
            "description": label,
            "claims": claims.iter().map(Claim::to_json).collect::<Vec<_>>(),
        }),
        timings: serde_json::json!({"variant": variant, "racing": racing_timings(&racing)}),
    })
}

/// The tracking study (C12, C13) on `plants`, with Figure 6 per scene and plant; pushes the two
/// claims and returns the figures the report shows.
fn tracking_part(
    a: &ReproduceArgs,
    plants: &[PlantKind],
    variant: &str,
    dir: &Path,
    claims: &mut Vec<Claim>,
) -> Result<Vec<PathBuf>, CliError> {
    let pb = super::runs_bar(6 * plants.len(), &format!("{variant} tracking"), false);
    let rows = run_tracking_study(&bundled("tracking"), plants, variant != "table1", || {
        pb.inc(1)
    })?;
    pb.finish_and_clear();
    let mut tracking_figs = Vec::new();
    for (_, r) in &rows {
        for row in r {
            let sub = dir.join("tracking").join(&row.result.scene);
            let files = write_run_csv(&super::view(&row.result), &sub, a.full_rate_csv)?;
            tracking_figs.extend(files.into_iter().filter(|f| {
                let n = f.to_string_lossy();
                n.contains("pi3") && (n.ends_with("-errors.png") || n.ends_with("-voltages.png"))
            }));
        }
    }
    for id in ["C12", "C13"] {
        let mut plants_v = Vec::new();
        for (p, r) in &rows {
            if let Some(v) = verdicts(*p, r).into_iter().find(|v| v.claim == id) {
                plants_v.push((
                    p.name(),
                    serde_json::json!(v.reasons),
                    v.verdict,
                    "six tracking scenes (P1 D-I, P2 D-II; pi/5, pi/4, pi/3 rad/m)".to_string(),
                ));
            }
        }
        claims.push(Claim {
            id,
            paper: if id == "C12" {
                "tracking: |y_e| and |theta_e| smaller for D-II at every curvature and grow more slowly; x_e unaffected by d"
            } else {
                "tracking: delta_e smaller for D-II while cornering; omega overshoot larger for D-II"
            },
            plants: plants_v,
        });
    }
    Ok(tracking_figs)
}

/// The racing rows of every plant.
type RacingResults = Vec<(PlantKind, Vec<crate::study::racing::RacingRow>)>;

/// The racing study (C14, C15) at `horizons` on `plants`: Figures 9 and 10 (paths at H_p = 15
/// and 25, voltages, lap time against H_p) and the animated lap; pushes the two claims.
fn racing_part(
    a: &ReproduceArgs,
    plants: &[PlantKind],
    variant: &str,
    horizons: &[usize],
    out: &Path,
    claims: &mut Vec<Claim>,
) -> Result<(RacingResults, Vec<PathBuf>, Vec<Block>), CliError> {
    let dir = out.join(variant);
    let pb = super::runs_bar(
        2 * horizons.len() * plants.len(),
        &format!("{variant} racing"),
        false,
    );
    let racing = crate::study::racing::run_racing_study(
        &bundled("racing"),
        horizons,
        plants,
        variant != "table1",
        || pb.inc(1),
    )?;
    pb.finish_and_clear();
    let mut racing_figs = Vec::new();
    let mut laps = Vec::new();
    for (p, rows) in &racing {
        for r in rows.iter().filter(|r| r.horizon == 15 || r.horizon == 25) {
            let sub = dir
                .join("racing")
                .join(format!("{}-h{}", r.result.scene, r.horizon));
            let files = write_run_csv(&super::view(&r.result), &sub, a.full_rate_csv)?;
            racing_figs.extend(files.into_iter().filter(|f| {
                let n = f.to_string_lossy();
                n.ends_with("-path.png") || (r.horizon == 15 && n.ends_with("-voltages.png"))
            }));
            if r.horizon == 15 && *p == plants[0] {
                laps.extend(lap_block(r, variant, out)?);
            }
        }
        racing_figs.extend(crate::report::lap_time_figure::lap_time_figure(
            *p, rows, horizons, &dir,
        )?);
    }
    for id in ["C14", "C15"] {
        let mut per_plant = Vec::new();
        for (p, rows) in &racing {
            if let Some((_, v, reasons)) = crate::study::racing::racing_verdicts(rows, horizons)
                .into_iter()
                .find(|c| c.0 == id)
            {
                per_plant.push((
                    p.name(),
                    serde_json::json!(reasons),
                    v,
                    "ORCA x5, one lap, H_p in {10, 15, 20, 25}".to_string(),
                ));
            }
        }
        claims.push(Claim {
            id,
            paper: if id == "C14" {
                "racing: lap time falls as H_p grows (10..25) for both robots; P2 is always faster; the two converge"
            } else {
                "racing: delta_e of P2 is far below P1's while cornering (H_p = 15)"
            },
            plants: per_plant,
        });
    }
    Ok((racing, racing_figs, laps))
}
