//! `diffdrive inner ROBOT.ron [--cg-offset D] [--v V] [--omega W] (--design d1|d2 | --gains
//! g1,z1,g2,z2) [--rolloff P] [--inner-rate HZ] [--discretization M] [--out DIR] [--json]`: the
//! inner-loop analysis of Table II.
//!
//! It also reports the margins at the plant inputs of the loop a simulation runs (the discrete
//! controller at `--inner-rate`, default 1000 Hz, `--discretization` tustin or zoh, on the
//! plant through a zero-order hold): the delay margin from the characteristic loci and the
//! loop-at-a-time gain and phase margins per channel ([`InnerMargins`]).
//!
//! Without `--design` or `--gains` the paper's design for the sign of d is used (D-I for
//! d >= 0, D-II for d < 0). An unstable closed loop is reported (with its poles) and the command
//! then exits with status 2: the gains are not a usable inner loop.

pub use super::flags::check_gains;
use super::flags::operating_point_error;
use super::CliError;
use crate::control::{Discretization, InnerMargins, LoopAnalysis, PaperTable2, PiGains};
use crate::linear::{logspace, sigma, step_response, StateSpace};
use crate::model::LpvPlant;
use crate::report::json::to_json;
pub use crate::report::loop_report::{analysis_json, comparison_text, margins_text};
use crate::report::loop_summary::{
    AnalysisJson, InnerJson, LoopContext, MarginsJson, OperatingPoint,
};
use crate::report::{write_json_value, Figure, Panel};
use crate::robot::Robot;
use crate::scene::load_robot;
use std::path::{Path, PathBuf};

/// The robot and operating point shared by `inner` and `tune`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlantArgs {
    /// The robot file (RON).
    pub robot: PathBuf,
    /// Override the robot's c.g. offset d, m (negative: behind the axle).
    #[arg(long, allow_hyphen_values = true)]
    pub cg_offset: Option<f64>,
    /// Operating speed v_eq, m/s (>= 0).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub v: f64,
    /// Operating yaw rate omega_eq, rad/s.
    #[arg(long, default_value_t = 1.2, allow_hyphen_values = true)]
    pub omega: f64,
}

impl PlantArgs {
    /// Loads the robot, applies `--cg-offset` and checks the operating point.
    pub fn robot(&self) -> Result<Robot, CliError> {
        let mut robot = load_robot(&self.robot)?;
        if let Some(d) = self.cg_offset {
            robot = robot.with_cg_offset(d);
            if let Some(bad) = crate::scene::ranges::first_problem(&robot) {
                return Err(CliError::Input(format!(
                    "--cg-offset: {}: {}",
                    bad.field, bad.reason
                )));
            }
        }
        if !self.v.is_finite() || self.v < 0.0 {
            return Err(CliError::Input(format!(
                "--v: the operating speed must be finite and >= 0, got {}",
                crate::robot::short(self.v)
            )));
        }
        if !self.omega.is_finite() {
            return Err(CliError::Input(format!(
                "--omega: the operating yaw rate must be finite, got {}",
                self.omega
            )));
        }
        super::flags::operating_point_ranges(self.v, self.omega)?;
        operating_point_error(&self.robot, &robot, self.v, self.omega, true)?;
        Ok(robot)
    }

    /// The LPV plant of eq. (3) at the operating point.
    pub fn plant(&self, robot: &Robot) -> LpvPlant {
        LpvPlant::new(robot, self.v, self.omega)
    }
}

/// Arguments of `inner`.
#[derive(Debug, clap::Args)]
pub struct InnerArgs {
    /// Robot and operating point.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// The paper's design: d1 (D-I, for P1) or d2 (D-II, for P2). Default (without `--design`
    /// or `--gains`): the design for the sign of d, D-I for d >= 0 and D-II for d < 0.
    #[arg(long, conflicts_with = "gains")]
    pub design: Option<String>,
    /// Explicit gains g1,z1,g2,z2.
    #[arg(long, allow_hyphen_values = true)]
    pub gains: Option<String>,
    /// Roll-off pole p of p/(s + p), rad/s (default 100, the paper's).
    #[arg(long, allow_hyphen_values = true)]
    pub rolloff: Option<f64>,
    /// Write the Figure 5 singular-value plot, step responses and the analysis as JSON here.
    /// Without `--out` nothing is written (the analysis is printed only).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Inner-loop rate of the sampled loop whose margins are reported, Hz (default 1000, the
    /// scenes' default).
    #[arg(long, default_value_t = 1000.0, allow_hyphen_values = true)]
    pub inner_rate: f64,
    /// How that loop's controller is discretised: tustin (default, the scenes' default) or zoh.
    #[arg(long, default_value = "tustin")]
    pub discretization: String,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Highest `--inner-rate`, Hz.
pub const MAX_INNER_RATE_HZ: f64 = 1e6;

/// Checks `--inner-rate` and parses `--discretization`.
fn sampling(a: &InnerArgs) -> Result<(f64, Discretization), CliError> {
    let r = a.inner_rate;
    if !(r.is_finite() && r > 0.0 && r <= MAX_INNER_RATE_HZ) {
        return Err(CliError::Input(format!(
            "--inner-rate: the inner-loop rate must be finite, > 0 and at most \
             {MAX_INNER_RATE_HZ:e} Hz, got {}",
            crate::robot::short(r)
        )));
    }
    let method = match a.discretization.to_ascii_lowercase().as_str() {
        "tustin" => Discretization::Tustin,
        "zoh" => Discretization::Zoh,
        other => {
            return Err(CliError::Input(format!(
                "--discretization: unknown method `{}` (expected tustin or zoh)",
                super::flags::clip(other)
            )))
        }
    };
    Ok((r, method))
}

/// Parses `g1,z1,g2,z2`.
pub fn parse_gains(text: &str) -> Result<PiGains, CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 4 {
        return Err(CliError::Input(format!(
            "--gains: expected four numbers g1,z1,g2,z2, got `{}`",
            super::flags::clip(text)
        )));
    }
    let mut v = [0.0; 4];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p.parse::<f64>().map_err(|_| {
            CliError::Input(format!(
                "--gains: `{}` is not a number (in `{}`)",
                super::flags::clip(p),
                super::flags::clip(text)
            ))
        })?;
    }
    Ok(PiGains {
        g1: v[0],
        z1: v[1],
        g2: v[2],
        z2: v[3],
        rolloff: 100.0,
    })
}

/// The paper's design for the sign of d: D-I for d >= 0, D-II for d < 0.
pub fn paper_design_for(d: f64) -> PiGains {
    if d < 0.0 {
        PiGains::D2
    } else {
        PiGains::D1
    }
}

fn resolve_gains(a: &InnerArgs, d: f64) -> Result<PiGains, CliError> {
    let mut gains = match (&a.design, &a.gains) {
        (Some(name), _) => match name.to_ascii_lowercase().as_str() {
            "d1" | "d-i" => PiGains::D1,
            "d2" | "d-ii" => PiGains::D2,
            other => {
                return Err(CliError::Input(format!(
                    "--design: unknown design `{other}` (expected d1 or d2)"
                )))
            }
        },
        (None, Some(text)) => parse_gains(text)?,
        (None, None) => paper_design_for(d),
    };
    if let Some(p) = a.rolloff {
        let max = crate::model::conditioning::MAX_RATE;
        if !(p.is_finite() && p > 0.0 && p <= max) {
            return Err(CliError::Input(format!(
                "--rolloff: the roll-off pole must be finite, > 0 and at most {max:e} rad/s, \
                 got {}",
                crate::robot::short(p)
            )));
        }
        gains.rolloff = p;
    }
    check_gains(
        &gains,
        if a.gains.is_some() {
            "--gains"
        } else {
            "gains"
        },
    )?;
    Ok(gains)
}

/// The paper's Table II column to compare with: D-II for the D-II gains or (custom gains) d < 0.
pub fn paper_column(gains: &PiGains, d: f64) -> PaperTable2 {
    let same = |p: &PiGains| (gains.g1, gains.z1, gains.g2, gains.z2) == (p.g1, p.z1, p.g2, p.z2);
    if same(&PiGains::D2) || (!same(&PiGains::D1) && d < 0.0) {
        PaperTable2::D2
    } else {
        PaperTable2::D1
    }
}

/// Singular values in dB of `sys` on `w`: (sigma_max, sigma_min).
fn sigma_db(sys: &StateSpace, w: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let sv = sigma(sys, w);
    let db = |x: f64| 20.0 * x.log10();
    (
        sv.iter().map(|s| db(s[0])).collect(),
        sv.iter()
            .map(|s| db(*s.last().unwrap_or(&f64::NAN)))
            .collect(),
    )
}

/// Figure 5: sigma of T_e for D-I on P1 and D-II on P2 (d = +|d| and -|d| of `robot`, 0.04 m
/// if d = 0) at (v_eq, omega_eq) on the frequencies `w`.
fn figure5_panel(robot: &Robot, v_eq: f64, omega_eq: f64, w: &[f64]) -> Result<Panel, CliError> {
    let d = if robot.cg_offset == 0.0 {
        0.04
    } else {
        robot.cg_offset.abs()
    };
    let mut fig5 = Panel::new(
        format!("Closed-loop singular values (v_c, omega_c) -> (v, omega), |d| = {d} m"),
        "frequency (rad/s)",
        "singular value (dB)",
    )
    .log_x();
    for (name, dd, g) in [
        ("D-I on P1", d, PiGains::D1),
        ("D-II on P2", -d, PiGains::D2),
    ] {
        let r = robot.clone().with_cg_offset(dd);
        let an = LoopAnalysis::for_robot(&r, v_eq, omega_eq, &g)
            .map_err(|e| CliError::Runtime(format!("loop analysis of {name}: {e}")))?;
        let (mx, mn) = sigma_db(&an.transfers.t_e, w);
        fig5 = fig5
            .line(format!("{name} sigma_max"), w.to_vec(), mx)
            .dashed(format!("{name} sigma_min"), w.to_vec(), mn);
    }
    Ok(fig5)
}

/// Writes Figure 5 (closed-loop singular values of T_e for D-I on P1 and D-II on P2, derived
/// from `robot` with d = +|d| and -|d|, 0.04 m if d = 0), this loop's sensitivities and step
/// responses, and `inner.json`. Returns the files written.
pub fn write_inner_outputs(
    dir: &Path,
    robot: &Robot,
    v_eq: f64,
    omega_eq: f64,
    a: &LoopAnalysis,
) -> Result<Vec<PathBuf>, CliError> {
    let w = logspace(-2.0, 3.0, 400);
    let fig5 = figure5_panel(robot, v_eq, omega_eq, &w)?;
    let mut files = Figure::single(fig5.hline(-3.0, "-3 dB")).save(dir, "figure5")?;

    let mut sens = Panel::new(
        format!(
            "This loop (d = {} m, v = {v_eq} m/s, omega = {omega_eq} rad/s): sigma_max of the \
             closed-loop transfers",
            robot.cg_offset
        ),
        "frequency (rad/s)",
        "sigma_max (dB)",
    )
    .log_x();
    let t = &a.transfers;
    for (name, sys) in [
        ("S_e", &t.s_e),
        ("T_e", &t.t_e),
        ("S_c", &t.s_c),
        ("T_c", &t.t_c),
        ("KS_e", &t.ks_e),
        ("PS_c", &t.ps_c),
    ] {
        let (mx, _) = sigma_db(sys, &w);
        sens = sens.line(name, w.clone(), mx);
    }
    let sens = sens.mark_coincident(super::analyze::COINCIDE_DB, "dB");
    files.extend(Figure::single(sens).save(dir, "inner-sensitivities")?);

    if a.stable {
        let resp = step_response(&t.t_e, a.step_horizon.min(3.0), 1e-3)
            .map_err(|e| CliError::Runtime(format!("step response: {e}")))?;
        let names = ["v", "omega"];
        let mut panels = Vec::new();
        for (j, cmd) in ["v_c", "omega_c"].iter().enumerate() {
            let mut p = Panel::new(format!("Unit step on {cmd}"), "t (s)", "response");
            for (i, out) in names.iter().enumerate() {
                p = p.line(*out, resp.t.clone(), resp.y[i][j].clone());
            }
            panels.push(p.hline(1.0, "1"));
        }
        files.extend(
            Figure::grid("Inner closed-loop step responses", panels, 2)
                .with_size(1200, 500)
                .save(dir, "inner-steps")?,
        );
    }
    let path = dir.join("inner.json");
    write_json_value(&path, &analysis_json(a))?;
    files.push(path);
    Ok(files)
}

/// Runs `inner`.
pub fn run(a: InnerArgs) -> Result<(), CliError> {
    let robot = a.plant.robot()?;
    let gains = resolve_gains(&a, robot.cg_offset)?;
    let (rate, method) = sampling(&a)?;
    let plant = a.plant.plant(&robot).to_state_space();
    let analysis = LoopAnalysis::new(&plant, &gains)
        .map_err(|e| CliError::Runtime(format!("loop analysis: {e}")))?;
    let margins = InnerMargins::new(&plant, &gains, rate, method)
        .map_err(|e| CliError::Runtime(format!("margins: {e}")))?;
    let files = match &a.out {
        Some(dir) => write_inner_outputs(dir, &robot, a.plant.v, a.plant.omega, &analysis)?,
        None => Vec::new(),
    };
    if a.json {
        let obj = InnerJson {
            analysis: AnalysisJson::new(&analysis),
            context: LoopContext {
                cg_offset: robot.cg_offset,
                operating_point: OperatingPoint {
                    omega: a.plant.omega,
                    v: a.plant.v,
                },
                robot: a.plant.robot.display().to_string(),
            },
            margins: MarginsJson::new(&margins),
            files: files.iter().map(|f| f.display().to_string()).collect(),
        };
        println!("{}", to_json(&obj));
    } else {
        println!(
            "inner loop of {} (d = {} m) at v = {} m/s, omega = {} rad/s, gains g1 = {}, z1 = {}, \
             g2 = {}, z2 = {}, roll-off {} rad/s",
            a.plant.robot.display(),
            robot.cg_offset,
            a.plant.v,
            a.plant.omega,
            gains.g1,
            gains.z1,
            gains.g2,
            gains.z2,
            gains.rolloff
        );
        print!(
            "{}",
            comparison_text(&analysis, &paper_column(&gains, robot.cg_offset))
        );
        print!("{}", margins_text(&margins));
        for f in &files {
            println!("wrote {}", f.display());
        }
    }
    if !analysis.stable {
        return Err(CliError::Input(format!(
            "the closed loop is not internally stable with these gains (poles with Re >= 0: {})",
            analysis
                .poles
                .iter()
                .filter(|p| p.re >= 0.0)
                .map(|p| format!("{:.4}{:+.4}i", p.re, p.im))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(())
}
