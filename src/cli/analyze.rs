//! `diffdrive analyze ROBOT.ron [--cg-offset D] [--v V] [--omega W] [--json]
//! [--map stability|dc-gain|sigma --out DIR]`.

use super::CliError;
use crate::model::{mechanical_eigenvalues, LpvPlant};
use crate::report::{finite_or_null, CsvTable, Figure, HeatKind, Heatmap, Panel};
use crate::scene::load_robot;
use crate::study::maps::{
    dc_gain, dc_gain_map, marginal_offsets, plant_sigma, stability_map, Grid,
};
use std::path::PathBuf;

/// Arguments of `analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// The robot file.
    pub robot: PathBuf,
    /// Overrides the robot's c.g. offset d, m.
    #[arg(long, allow_hyphen_values = true)]
    pub cg_offset: Option<f64>,
    /// Operating speed v_eq, m/s (>= 0).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub v: f64,
    /// Operating yaw rate omega_eq, rad/s.
    #[arg(long, default_value_t = 1.2, allow_hyphen_values = true)]
    pub omega: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write a map (stability, dc-gain or sigma) as SVG, PNG and CSV.
    #[arg(long)]
    pub map: Option<String>,
    /// Output directory for maps (default out/analyze).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn complex_json(z: &[nalgebra::Complex<f64>]) -> serde_json::Value {
    z.iter()
        .map(|c| serde_json::json!({"re": finite_or_null(c.re), "im": finite_or_null(c.im)}))
        .collect()
}

fn sorted(mut z: Vec<nalgebra::Complex<f64>>) -> Vec<nalgebra::Complex<f64>> {
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    z
}

/// Runs the command.
pub fn run(a: AnalyzeArgs) -> Result<(), CliError> {
    let mut robot = load_robot(&a.robot)?;
    if let Some(d) = a.cg_offset {
        robot.cg_offset = d;
        if let Some(bad) = robot.validate().into_iter().next() {
            return Err(CliError::Input(format!("--cg-offset: {}", bad.reason)));
        }
    }
    if !a.v.is_finite() || a.v < 0.0 {
        return Err(CliError::Input(format!(
            "--v: the operating speed must be finite and non-negative, got {}",
            crate::robot::short(a.v)
        )));
    }
    if !a.omega.is_finite() {
        return Err(CliError::Input(format!(
            "--omega: the operating yaw rate must be finite, got {}",
            a.omega
        )));
    }
    super::flags::operating_point_error(&a.robot, &robot, a.v, a.omega, false)?;
    if let Some(map) = &a.map {
        let out = a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/analyze"));
        let files = write_map(&robot, map, &out)?;
        if a.json {
            println!(
                "{}",
                serde_json::json!({"map": map, "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>()})
            );
        } else {
            for f in files {
                println!("wrote {}", f.display());
            }
        }
        return Ok(());
    }
    let p = LpvPlant::new(&robot, a.v, a.omega);
    let a_p = nalgebra::DMatrix::from_column_slice(4, 4, p.a.as_slice());
    let poles = crate::linear::eigenvalues(&a_p)
        .map_err(|e| CliError::Runtime(format!("the poles of the plant: {e}")))?;
    let stable = poles.iter().all(|z| z.re < 0.0);
    let mech = sorted(mechanical_eigenvalues(&robot, a.v, a.omega).to_vec());
    let dc = dc_gain(&p);
    let low_w = 1e-2;
    let sv = plant_sigma(&p, low_w);
    let db = |x: f64| 20.0 * x.log10();
    if a.json {
        let dc_json = match dc {
            Some(g) => serde_json::json!([
                [finite_or_null(g[(0, 0)]), finite_or_null(g[(0, 1)])],
                [finite_or_null(g[(1, 0)]), finite_or_null(g[(1, 1)])]
            ]),
            None => serde_json::Value::Null,
        };
        let obj = serde_json::json!({
            "robot": a.robot.display().to_string(),
            "cg_offset": robot.cg_offset,
            "v_eq": a.v,
            "omega_eq": a.omega,
            "stable": stable,
            "poles": complex_json(&poles),
            "dc_gain": dc_json,
            "dc_gain_meaningful": stable,
            "mechanical_poles": complex_json(&mech),
            "low_frequency_sigma": {"omega": low_w, "sigma_db": [finite_or_null(db(sv[0])), finite_or_null(db(sv[1]))]},
        });
        println!("{obj}");
        return Ok(());
    }
    println!(
        "{}: d = {} m, operating point v_eq = {} m/s, omega_eq = {} rad/s",
        a.robot.display(),
        robot.cg_offset,
        a.v,
        a.omega
    );
    println!(
        "eq. (3) plant P(e_bar, delta_e) -> (v, omega): {}",
        if stable { "stable" } else { "UNSTABLE" }
    );
    for z in &poles {
        println!("  pole {:>12.5} {:+.5}j", z.re, z.im);
    }
    println!("eq. (2) alone (no motors): poles");
    for z in &mech {
        println!("  pole {:>12.5} {:+.5}j", z.re, z.im);
    }
    match dc {
        Some(g) => {
            println!(
                "DC gain{}:",
                if stable {
                    ""
                } else {
                    " (plant unstable: not a steady state)"
                }
            );
            println!(
                "  [{:>12.5} {:>12.5}]   e_bar   -> (v, omega)",
                g[(0, 0)],
                g[(1, 0)]
            );
            println!(
                "  [{:>12.5} {:>12.5}]   delta_e -> (v, omega)",
                g[(0, 1)],
                g[(1, 1)]
            );
        }
        None => println!("DC gain: undefined (A is singular)"),
    }
    println!(
        "singular values at {low_w} rad/s: {:.2} dB, {:.2} dB",
        db(sv[0]),
        db(sv[1])
    );
    Ok(())
}

/// Writes one of the maps; returns the files.
pub fn write_map(
    robot: &crate::robot::Robot,
    map: &str,
    out: &std::path::Path,
) -> Result<Vec<PathBuf>, CliError> {
    let grid = Grid::paper(201, 101);
    let mut files = Vec::new();
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
    match map {
        "stability" => {
            let z = stability_map(robot, &grid);
            let stable: Vec<Vec<f64>> = z
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|&x| if x < 0.0 { 1.0 } else { 0.0 })
                        .collect()
                })
                .collect();
            let hm = Heatmap {
                title: format!(
                    "Stability of eq. (3), omega_eq = {} rad/s (k_b = {} V s/rad)",
                    grid.omega, robot.motor.back_emf_constant
                ),
                x_label: "c.g. offset d (m)".into(),
                y_label: "v_eq (m/s)".into(),
                x: grid.d.clone(),
                y: grid.v.clone(),
                z: stable,
                colorbar_label: String::new(),
                kind: HeatKind::Binary {
                    true_label: "stable".into(),
                    false_label: "unstable".into(),
                },
                contour_zero: false,
            };
            files.extend(hm.save(out, "stability")?);
            let mut t = CsvTable::new(vec!["v_eq".into()], vec![grid.v.clone()]);
            t.push_column("marginal_d", marginal_offsets(robot, &grid));
            let csv = out.join("stability_margin.csv");
            t.write(&csv)?;
            files.push(csv);
            files.push(write_grid_csv(
                out,
                "stability_max_real_pole.csv",
                &grid,
                &z,
            )?);
        }
        "dc-gain" => {
            let z = dc_gain_map(robot, &grid);
            let hm = Heatmap {
                title: "DC gain of P(delta_e -> omega), omega_eq = 1.2 rad/s".into(),
                x_label: "c.g. offset d (m)".into(),
                y_label: "v_eq (m/s)".into(),
                x: grid.d.clone(),
                y: grid.v.clone(),
                z: z.clone(),
                colorbar_label: "DC gain (rad/s per V)".into(),
                kind: HeatKind::Continuous { log: true },
                contour_zero: false,
            };
            files.extend(hm.save(out, "dc_gain")?);
            files.push(write_grid_csv(out, "dc_gain.csv", &grid, &z)?);
            let mut panel = Panel::new(
                "DC gain of P(delta_e -> omega) against d",
                "c.g. offset d (m)",
                "DC gain (rad/s per V)",
            );
            for &vi in &[0usize, 20, 40, 60, 80, 100] {
                panel = panel.line(
                    format!("v_eq = {:.1} m/s", grid.v[vi]),
                    grid.d.clone(),
                    z[vi].clone(),
                );
            }
            files.extend(Figure::single(panel).save(out, "dc_gain_lines")?);
        }
        "sigma" => {
            let w = crate::linear::logspace(-2.0, 3.0, 300);
            let mut panel = Panel::new(
                "Singular values of P(e_bar, delta_e) -> (v, omega) at (2, 1.2)",
                "frequency (rad/s)",
                "singular value (dB)",
            )
            .log_x();
            let mut t = CsvTable::new(vec!["omega".into()], vec![w.clone()]);
            for (name, d) in [("P1", 0.04), ("P2", -0.04)] {
                let p = LpvPlant::new(&robot.clone().with_cg_offset(d), 2.0, 1.2);
                let sv: Vec<[f64; 2]> = w.iter().map(|&wi| plant_sigma(&p, wi)).collect();
                let hi: Vec<f64> = sv.iter().map(|s| 20.0 * s[0].log10()).collect();
                let lo: Vec<f64> = sv.iter().map(|s| 20.0 * s[1].log10()).collect();
                panel = panel
                    .line(
                        format!("{name} sigma_max (d = {d} m)"),
                        w.clone(),
                        hi.clone(),
                    )
                    .dashed(format!("{name} sigma_min"), w.clone(), lo.clone());
                t.push_column(format!("{name}_sigma_max_db"), hi);
                t.push_column(format!("{name}_sigma_min_db"), lo);
            }
            files.extend(Figure::single(panel).save(out, "sigma")?);
            let csv = out.join("sigma.csv");
            t.write(&csv)?;
            files.push(csv);
        }
        other => {
            return Err(CliError::Input(format!(
                "--map: unknown map `{other}` (expected stability, dc-gain or sigma)"
            )))
        }
    }
    Ok(files)
}

fn write_grid_csv(
    out: &std::path::Path,
    name: &str,
    grid: &Grid,
    z: &[Vec<f64>],
) -> Result<PathBuf, CliError> {
    let mut rows = Vec::new();
    for (iv, v) in grid.v.iter().enumerate() {
        for (id, d) in grid.d.iter().enumerate() {
            rows.push(vec![*d, *v, z[iv][id]]);
        }
    }
    let path = out.join(name);
    crate::report::write_rows(&path, &["d", "v_eq", "value"], &rows)?;
    Ok(path)
}
