//! `diffdrive reproduce [--out DIR] [--plant lpv|physics|all]`: every figure, table and claim of
//! the paper, for the Table I robot and for its back-EMF-free variant, with `report.md` and
//! `claims.json`.

use super::study::bundled;
use super::CliError;
use crate::plant::PlantKind;
use crate::report::write_json_value;
use crate::robot::Robot;
use crate::scene::load_robot;
use crate::study::claims::{model_claims, Claim};
use crate::study::tracking::{run_tracking_study, verdicts};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (default out/reproduce).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Plants for the simulated claims: lpv, physics or all (default all = lpv and physics).
    #[arg(long)]
    pub plant: Option<String>,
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

/// Runs the command.
pub fn run(a: ReproduceArgs) -> Result<(), CliError> {
    let t0 = std::time::Instant::now();
    let plants = match a.plant.as_deref() {
        None | Some("all") => vec![PlantKind::Lpv, PlantKind::Physics],
        Some("lpv") => vec![PlantKind::Lpv],
        Some("physics") => vec![PlantKind::Physics],
        Some(o) => {
            return Err(CliError::Input(format!(
                "--plant: unknown plant `{o}` (expected lpv, physics or all)"
            )))
        }
    };
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/reproduce"));
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
    let mut md = String::new();
    let _ = writeln!(md, "# diffdrive: the paper's claims, reproduced\n");
    let _ = writeln!(
        md,
        "Generated by `diffdrive reproduce`. Each claim lists the paper's statement, our value \
         and a verdict per plant. Claims about the linear model are checked on it; the \
         simulated claims (tracking, racing) are run on each plant.\n"
    );
    let mut all_json = Vec::new();
    for (variant, label) in VARIANTS {
        let robot = variant_robot(variant)?;
        let dir = out.join(variant);
        let _ = writeln!(md, "## {label}\n");
        let mut figs = Vec::new();
        for map in ["stability", "dc-gain", "sigma"] {
            figs.extend(super::analyze::write_map(&robot, map, &dir)?);
        }
        // Figure 5 and Table II of our loop (P1 with D-I, at (2, 1.2)).
        {
            let p1 = robot.clone().with_cg_offset(0.04);
            if let Ok(la) =
                crate::control::LoopAnalysis::for_robot(&p1, 2.0, 1.2, &crate::control::PiGains::D1)
            {
                figs.extend(super::inner::write_inner_outputs(&dir, &p1, 2.0, 1.2, &la)?);
            }
        }
        let mut claims: Vec<Claim> = model_claims(&robot, None);
        // Tracking study (C12, C13) on the chosen plants, with Figure 6 per scene and plant.
        let pb = super::progress_bar(0.0, &format!("{variant} tracking"), false);
        pb.set_length((6 * plants.len()) as u64);
        let rows = run_tracking_study(&bundled("tracking"), &plants, variant != "table1", || {
            pb.inc(1)
        })?;
        pb.finish_and_clear();
        for (_, r) in &rows {
            for row in r {
                let sub = dir.join("tracking").join(&row.result.scene);
                let files = crate::report::run_report::write_run(&super::view(&row.result), &sub)?;
                figs.extend(files.into_iter().filter(|f| {
                    let n = f.to_string_lossy();
                    n.contains("pi3")
                        && (n.ends_with("-errors.png") || n.ends_with("-voltages.png"))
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
        claims.push(table2_claim(&robot));
        let horizons = [10usize, 15, 20, 25];
        let pb = super::progress_bar(0.0, &format!("{variant} racing"), false);
        pb.set_length((2 * horizons.len() * plants.len()) as u64);
        let racing = crate::study::racing::run_racing_study(
            &bundled("racing"),
            &horizons,
            &plants,
            variant != "table1",
            || pb.inc(1),
        )?;
        pb.finish_and_clear();
        // Figures 9 and 10: paths on the track at H_p = 15 and 25, voltages, lap time vs H_p.
        for (p, rows) in &racing {
            for r in rows.iter().filter(|r| r.horizon == 15 || r.horizon == 25) {
                let sub = dir
                    .join("racing")
                    .join(format!("{}-h{}", r.result.scene, r.horizon));
                let files = crate::report::run_report::write_run(&super::view(&r.result), &sub)?;
                figs.extend(files.into_iter().filter(|f| {
                    let n = f.to_string_lossy();
                    n.ends_with("-path.png") || (r.horizon == 15 && n.ends_with("-voltages.png"))
                }));
            }
            let mut panel = crate::report::Panel::new(
                format!("Lap time against horizon ({} plant)", p.name()),
                "prediction horizon H_p",
                "lap time (s)",
            );
            for robot_name in ["P1", "P2"] {
                let (x, y): (Vec<f64>, Vec<f64>) = horizons
                    .iter()
                    .map(|&h| {
                        let lap = rows
                            .iter()
                            .find(|r| r.robot == robot_name && r.horizon == h)
                            .and_then(|r| r.result.metrics.racing().map(|m| m.lap_time_s))
                            .unwrap_or(f64::NAN);
                        (h as f64, lap)
                    })
                    .unzip();
                panel = panel.line(robot_name, x, y);
            }
            figs.extend(
                crate::report::Figure::single(panel)
                    .save(&dir, &format!("lap-time-vs-horizon-{}", p.name()))?,
            );
        }
        for id in ["C14", "C15"] {
            let mut per_plant = Vec::new();
            for (p, rows) in &racing {
                if let Some((_, v, reasons)) =
                    crate::study::racing::racing_verdicts(rows, &horizons)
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
        claims.sort_by_key(|c| c.id[1..].parse::<u32>().unwrap_or(99));
        let _ = writeln!(md, "| claim | paper | plant | verdict | value |");
        let _ = writeln!(md, "|---|---|---|---|---|");
        for c in &claims {
            for (p, value, v, _) in &c.plants {
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | **{}** | `{}` |",
                    c.id,
                    c.paper,
                    p,
                    v.label(),
                    value.to_string().replace('|', "/")
                );
            }
        }
        let _ = writeln!(md);
        for f in figs
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "png"))
        {
            let rel = f.strip_prefix(&out).unwrap_or(f);
            let _ = writeln!(md, "![{}]({})\n", rel.display(), rel.display());
        }
        all_json.push(serde_json::json!({
            "variant": variant,
            "description": label,
            "claims": claims.iter().map(Claim::to_json).collect::<Vec<_>>(),
        }));
    }
    let _ = writeln!(
        md,
        "\nWall time: {:.1} s on this machine.",
        t0.elapsed().as_secs_f64()
    );
    let claims_json = serde_json::json!({
        "claims": all_json[0]["claims"].clone(),
        "variants": all_json,
    });
    write_json_value(&out.join("claims.json"), &claims_json)?;
    std::fs::write(out.join("report.md"), &md)
        .map_err(|e| CliError::Runtime(format!("cannot write report.md: {e}")))?;
    println!(
        "wrote {} and {} in {:.1} s",
        out.join("report.md").display(),
        out.join("claims.json").display(),
        t0.elapsed().as_secs_f64()
    );
    let _ = Path::new(".");
    Ok(())
}
