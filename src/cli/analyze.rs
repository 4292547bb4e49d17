//! `diffdrive analyze ROBOT.ron [--cg-offset D] [--v V] [--omega W] [--json]
//! [--map stability|dc-gain|sigma|all --out DIR]`.

use super::CliError;
use crate::model::LpvPlant;
use crate::report::{CsvTable, Figure, HeatKind, Heatmap, Panel};
use crate::scene::load_robot;
use crate::study::maps::{dc_gain_map, marginal_offsets, plant_sigma, stability_map, Grid};
use crate::study::plant_analysis::analyze_plant;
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
    /// Write one of the paper's maps (or all three) as SVG, PNG and CSV instead of printing
    /// the analysis.
    #[arg(long, value_enum)]
    pub map: Option<MapKind>,
    /// Output directory for `--map` (default out/analyze). Without `--map` nothing is written.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The paper's maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MapKind {
    /// Figure 2: stability of eq. (3) over c.g. offset and speed.
    Stability,
    /// Figure 3: DC gain of delta_e -> omega over c.g. offset and speed.
    DcGain,
    /// Figure 4: singular values of P1 and P2 at (2, 1.2).
    Sigma,
    /// The three maps.
    All,
}

impl MapKind {
    /// The single maps this choice stands for.
    fn each(self) -> Vec<MapKind> {
        match self {
            MapKind::All => vec![MapKind::Stability, MapKind::DcGain, MapKind::Sigma],
            one => vec![one],
        }
    }

    /// The name of the flag value.
    fn name(self) -> &'static str {
        match self {
            MapKind::Stability => "stability",
            MapKind::DcGain => "dc-gain",
            MapKind::Sigma => "sigma",
            MapKind::All => "all",
        }
    }
}

/// Runs the command.
pub fn run(a: AnalyzeArgs) -> Result<(), CliError> {
    let mut robot = load_robot(&a.robot)?;
    if let Some(d) = a.cg_offset {
        robot.cg_offset = d;
        if let Some(bad) = crate::scene::ranges::first_problem(&robot) {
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
    super::flags::operating_point_ranges(a.v, a.omega)?;
    super::flags::operating_point_error(&a.robot, &robot, a.v, a.omega, false)?;
    if let Some(map) = a.map {
        let out = a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/analyze"));
        let files = write_map(&robot, map, &out)?;
        if a.json {
            println!(
                "{}",
                serde_json::json!({"map": map.name(), "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>()})
            );
        } else {
            for f in files {
                println!("wrote {}", f.display());
            }
        }
        return Ok(());
    }
    let analysis = analyze_plant(&a.robot.display().to_string(), &robot, a.v, a.omega)
        .map_err(|e| CliError::Runtime(format!("the poles of the plant: {e}")))?;
    if a.json {
        let obj = serde_json::to_value(&analysis)
            .map_err(|e| CliError::Runtime(format!("the analysis as JSON: {e}")))?;
        println!("{obj}");
    } else {
        print!("{}", crate::report::plant_text::plant_text(&analysis));
    }
    Ok(())
}

/// Writes `map` (each of the three for [`MapKind::All`]) into `out`; returns the files.
pub fn write_map(
    robot: &crate::robot::Robot,
    map: MapKind,
    out: &std::path::Path,
) -> Result<Vec<PathBuf>, CliError> {
    let grid = Grid::paper(201, 101);
    let mut files = Vec::new();
    for one in map.each() {
        match one {
            MapKind::Stability => write_stability(robot, &grid, out, &mut files)?,
            MapKind::DcGain => write_dc_gain(robot, &grid, out, &mut files)?,
            MapKind::Sigma => write_sigma(robot, out, &mut files)?,
            MapKind::All => {}
        }
    }
    Ok(files)
}

/// Figure 2: the stability map, its CSVs (marginal offset per speed, largest real pole).
fn write_stability(
    robot: &crate::robot::Robot,
    grid: &Grid,
    out: &std::path::Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), CliError> {
    let z = stability_map(robot, grid);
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
    // The heatmap creates `out`; the CSVs follow it.
    files.extend(hm.save(out, "stability")?);
    let mut t = CsvTable::new(vec!["v_eq".into()], vec![grid.v.clone()]);
    t.push_column("marginal_d", marginal_offsets(robot, grid));
    let csv = out.join("stability_margin.csv");
    t.write(&csv)?;
    files.push(csv);
    files.push(write_grid_csv(
        out,
        "stability_max_real_pole.csv",
        grid,
        &z,
    )?);
    Ok(())
}

/// Figure 3: the DC-gain map, its CSV and the DC gain against d at six speeds.
fn write_dc_gain(
    robot: &crate::robot::Robot,
    grid: &Grid,
    out: &std::path::Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), CliError> {
    let z = dc_gain_map(robot, grid);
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
    files.push(write_grid_csv(out, "dc_gain.csv", grid, &z)?);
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
    Ok(())
}

/// Largest gap (dB) between two singular-value curves below which `sigma.png` and
/// `inner-sensitivities.png` draw the later one as dots on the earlier: 0.1 dB is at most about
/// one pixel on their axes (45 dB or more over about 480 px).
pub const COINCIDE_DB: f64 = 0.1;

/// Figure 4: the singular values of P1 and P2 at (2, 1.2) and their CSV.
fn write_sigma(
    robot: &crate::robot::Robot,
    out: &std::path::Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), CliError> {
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
    let panel = panel.mark_coincident(COINCIDE_DB, "dB");
    files.extend(Figure::single(panel).save(out, "sigma")?);
    let csv = out.join("sigma.csv");
    t.write(&csv)?;
    files.push(csv);
    Ok(())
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
