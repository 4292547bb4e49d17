//! `diffdrive validate SCENE.ron [--json] [--out DIR]`.

use super::CliError;
use crate::plant::PlantKind;
use crate::report::{write_json_value, Figure, Panel};
use crate::scene::{load_scene, SceneTask};
use crate::study::grip_map::{grip_map, GripPoint, ONSET_RAMP};
use crate::study::validate::{departure_study, signal, validate};
use crate::study::validate_summary::{CoulombRow, ValidateSummary};
use std::path::PathBuf;

/// Arguments of `validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// A scene with a `Commands` task.
    pub scene: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Output directory for overlays and JSON (default out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Manoeuvre sizes of the departure study: omega_c steps in rad/s away from (2, 1.2).
pub const AMPLITUDES: [f64; 7] = [0.0, 0.01, 0.02, 0.1, 0.25, 0.5, 1.0];

/// Runs the command.
pub fn run(a: ValidateArgs) -> Result<(), CliError> {
    let scene = load_scene(&a.scene)?;
    if !matches!(scene.task, SceneTask::Commands { .. }) {
        return Err(CliError::Input(format!(
            "{}: validate needs a scene whose task is Commands(sequence: [...])",
            a.scene.display()
        )));
    }
    let out = match &a.out {
        Some(out) => out.clone(),
        None => crate::scene::names::join_inside(std::path::Path::new("out"), &scene.name)
            .map_err(CliError::Input)?,
    };
    let pb = super::spinner("validate: running the three plants", a.json);
    let (runs, cmp) = validate(&scene);
    let dep = departure_study(&scene, PlantKind::Physics, &AMPLITUDES);
    pb.finish_and_clear();
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::Runtime(format!("cannot create {}: {e}", out.display())))?;
    overlay_figures(&scene, &runs, &dep, &out)?;
    let grip = grip_map_figure(&scene, &out)?;
    let coulomb = coulomb_against_nonlinear(&scene, &runs);
    let summary = ValidateSummary::new(&runs, &cmp, coulomb, grip, &dep);
    let obj = crate::report::json::to_json(&summary);
    write_json_value(&out.join("validate.json"), &obj)?;
    if a.json {
        println!("{obj}");
        return Ok(());
    }
    print_text(
        &scene,
        &runs,
        &cmp,
        &dep,
        &summary.coulomb,
        &summary.grip_map,
    );
    println!("wrote {}", out.display());
    Ok(())
}

/// The overlay figure of each robot on the three plants, and the departure figure.
fn overlay_figures(
    scene: &crate::scene::Scene,
    runs: &[crate::study::RunResult],
    dep: &[crate::study::validate::Departure],
    out: &std::path::Path,
) -> Result<(), CliError> {
    // Overlays per robot.
    for (case, _) in &scene.robots {
        let mine: Vec<_> = runs.iter().filter(|r| r.robot == case.name).collect();
        let mut panels = Vec::new();
        for (s, unit) in [
            ("v", "m/s"),
            ("omega", "rad/s"),
            ("i_r", "A"),
            ("theta", "rad"),
        ] {
            let mut p = Panel::new(s, "t (s)", format!("{s} ({unit})"));
            for r in &mine {
                p = p.line(
                    r.plant.name(),
                    r.record.t.clone(),
                    signal(&r.record, s).to_vec(),
                );
            }
            let tol = coincidence_tolerance(mine.iter().map(|r| signal(&r.record, s)));
            panels.push(p.mark_coincident(tol, unit));
        }
        panels.push(path_panel(&mine));
        Figure::grid(
            format!(
                "{}: {} on the three plants (outcomes in the path legend)",
                scene.name, case.name
            ),
            panels,
            2,
        )
        .with_size(1200, 1100)
        .save(out, &format!("overlay-{}", case.name))?;
    }
    let mut dep_panel = Panel::new(
        format!(
            "{}: LPV model frozen at (2, 1.2) against the physics plant ({:?} wheel contact)",
            scene.name, scene.plant.wheel_contact
        ),
        "step in omega_c (rad/s)",
        "max |omega_lpv - omega_physics| (rad/s)",
    );
    for (case, _) in &scene.robots {
        let pts: Vec<_> = dep.iter().filter(|d| d.robot == case.name).collect();
        dep_panel = dep_panel.series(crate::report::Series::new(
            case.name.clone(),
            pts.iter().map(|d| d.amplitude).collect::<Vec<_>>(),
            pts.iter().map(|d| d.max_abs_omega).collect::<Vec<_>>(),
            crate::report::SeriesStyle::LineMarkers,
        ));
    }
    Figure::single(dep_panel).save(out, "departure")?;
    Ok(())
}

/// The tolerance under which two plants' curves of one signal count as lying on each other in
/// the overlays: 1 % of the signal's range over all of `curves`, rounded up to one
/// significant digit (so the legend can print it); 0 for a flat or empty signal.
fn coincidence_tolerance<'a>(curves: impl Iterator<Item = &'a [f64]>) -> f64 {
    let (lo, hi) = curves
        .flatten()
        .filter(|y| y.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &y| {
            (lo.min(y), hi.max(y))
        });
    let x = 0.01 * (hi - lo);
    if !x.is_finite() || x <= 0.0 {
        return 0.0;
    }
    let e = x.log10().floor() as i32;
    // The small allowance keeps a quotient like 2.0000000000000004 at 2.
    let digit = (x / 10f64.powi(e) - 1e-9).ceil();
    let decimals = usize::try_from(-e).unwrap_or(0);
    format!("{:.decimals$}", digit * 10f64.powi(e))
        .parse()
        .unwrap_or(x)
}

/// The path panel of one robot's runs: the first plant as a solid line, the second dashed and
/// the third as dots at about 60 of its samples, so curves that lie on each other stay
/// distinguishable; each legend entry names the plant, its outcome and its style.
fn path_panel(runs: &[&crate::study::RunResult]) -> Panel {
    use crate::report::{Series, SeriesStyle};
    let mut path = Panel::new("path", "x (m)", "y (m)").equal_aspect();
    for (k, r) in runs.iter().enumerate() {
        let label = format!("{}: {}", r.plant.name(), r.label());
        let (x, y) = (&r.record.x, &r.record.y);
        let series = match k {
            0 => Series::new(label, x.clone(), y.clone(), SeriesStyle::Line),
            1 => Series::new(
                format!("{label} (dashed)"),
                x.clone(),
                y.clone(),
                SeriesStyle::Dashed,
            ),
            _ => {
                let step = (x.len() / 60).max(1);
                let pick = |v: &[f64]| v.iter().step_by(step).copied().collect::<Vec<_>>();
                Series::new(
                    format!("{label} (dots)"),
                    pick(x),
                    pick(y),
                    SeriesStyle::Points,
                )
            }
        };
        path = path.series(series);
    }
    path
}

/// The unit of a compared signal.
fn signal_unit(signal: &str) -> &'static str {
    match signal {
        "v" => "m/s",
        "omega" => "rad/s",
        "x" | "y" => "m",
        "theta" => "rad",
        "i_r" | "i_l" => "A",
        _ => "?",
    }
}

fn print_text(
    scene: &crate::scene::Scene,
    runs: &[crate::study::RunResult],
    cmp: &[crate::study::validate::Comparison],
    dep: &[crate::study::validate::Departure],
    coulomb: &[CoulombRow],
    grip: &[GripPoint],
) {
    println!(
        "{:<6} {:<10} {:<10} {:<7} {:>12} {:>12} {:<6} {:>10}",
        "robot", "a", "b", "signal", "max_abs", "rms", "unit", "% range"
    );
    for c in cmp {
        let share = 100.0 * c.max_abs / c.range;
        let share = if share.is_finite() {
            format!("{share:>9.3}%")
        } else {
            format!("{:>10}", "n/a")
        };
        let note = if crate::study::validate_summary::both_completed(c, runs) {
            ""
        } else {
            "  (a run ended early: not an agreement)"
        };
        println!(
            "{:<6} {:<10} {:<10} {:<7} {:>12.3e} {:>12.3e} {:<6} {share}{note}",
            c.robot,
            c.a.name(),
            c.b.name(),
            c.signal,
            c.max_abs,
            c.rms,
            signal_unit(c.signal),
        );
    }
    println!("\nLPV frozen at (2 m/s, 1.2 rad/s) against physics, steps of (a/2 m/s, a rad/s):");
    for d in dep {
        println!(
            "  {} a = {:<5} max |d omega| = {:.4e} rad/s, max |d v| = {:.4e} m/s",
            d.robot, d.amplitude, d.max_abs_omega, d.max_abs_v
        );
    }
    println!("\nCoulomb physics (feedback as the scene says) against nonlinear, same commands:");
    for c in coulomb {
        println!(
            "  {} mu = {:<4} {:<6} max |d| = {:>10.3e} {unit} ({:>8} of range), rms {:>10.3e} {unit}  [{}]",
            c.robot,
            c.mu,
            c.signal,
            c.max_abs,
            {
                let share = 100.0 * c.max_abs / c.range;
                if share.is_finite() {
                    format!("{share:.3}%")
                } else {
                    "n/a".to_string()
                }
            },
            c.rms,
            c.outcome,
            unit = signal_unit(c.signal)
        );
    }
    println!("\nGrip map ({}): steady-turn slide speed, closed form and physics onset (ramp {ONSET_RAMP} m/s^2):", scene.robots[0].0.name);
    for g in grip.iter().filter(|g| g.measured.is_some()) {
        let m = g.measured.unwrap_or(f64::NAN);
        println!(
            "  d = {:+.3} m, R = {:.1} m: closed form {:.4} m/s, physics {:.4} m/s ({:+.2} %)",
            g.cg_offset,
            g.radius,
            g.closed_form,
            m,
            100.0 * (m / g.closed_form - 1.0)
        );
    }
    for r in runs {
        if !r.outcome.is_completed() {
            println!("{} on {}: {}", r.robot, r.plant.name(), r.label());
        }
    }
}

/// c.g. offsets of the grip map's closed form, m (every 0.01 m from -0.10 to 0.10).
fn grip_offsets() -> Vec<f64> {
    (-10..=10).map(|k| f64::from(k) * 0.01).collect()
}

/// Turn radii of the grip map, m.
pub const GRIP_RADII: [f64; 3] = [0.5, 1.0, 2.0];

/// The offsets at which the physics plant's onset is measured, in hundredths of a metre.
const MEASURED_CM: [i32; 5] = [-8, -4, 0, 4, 8];

/// The grip map of the scene's first robot (its friction coefficient, c.g. height and gains):
/// one panel per radius, the closed form as a line over the c.g. offset and the physics plant's
/// measured onsets as points; saved as `grip-map`.
fn grip_map_figure(
    scene: &crate::scene::Scene,
    out: &std::path::Path,
) -> Result<Vec<GripPoint>, CliError> {
    let (case, robot) = &scene.robots[0];
    let measure = |d: f64, _r: f64| {
        MEASURED_CM
            .iter()
            .any(|&c| (f64::from(c) * 0.01 - d).abs() < 1e-9)
    };
    let grip = grip_map(
        robot,
        case.gains.gains(),
        &grip_offsets(),
        &GRIP_RADII,
        measure,
    );
    let panels = GRIP_RADII
        .iter()
        .map(|&r| {
            let row: Vec<&GripPoint> = grip.iter().filter(|g| g.radius == r).collect();
            let got: Vec<&GripPoint> = row
                .iter()
                .copied()
                .filter(|g| g.measured.is_some())
                .collect();
            Panel::new(
                format!("turn radius {r} m"),
                "c.g. offset d (m)",
                "slide speed (m/s)",
            )
            .line(
                "closed form",
                row.iter().map(|g| g.cg_offset).collect::<Vec<_>>(),
                row.iter().map(|g| g.closed_form).collect::<Vec<_>>(),
            )
            .points(
                "physics onset",
                got.iter().map(|g| g.cg_offset).collect::<Vec<_>>(),
                got.iter()
                    .map(|g| g.measured.unwrap_or(f64::NAN))
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    Figure::grid(
        format!(
            "{}: steady-turn slide speed (mu = {}, c.g. height {} m)",
            case.name, robot.contact.friction_coefficient, robot.contact.cg_height
        ),
        panels,
        3,
    )
    .with_size(1500, 500)
    .save(out, "grip-map")?;
    Ok(grip)
}

/// Friction coefficients at which `validate` runs the Coulomb physics plant: the default
/// rubber-on-floor value and a slippery floor.
pub const COULOMB_MU: [f64; 2] = [0.8, 0.3];

/// Every robot of the scene on the physics plant with Coulomb wheels at each of
/// [`COULOMB_MU`], compared per signal with its nonlinear run in `runs`.
fn coulomb_against_nonlinear(
    scene: &crate::scene::Scene,
    runs: &[crate::study::RunResult],
) -> Vec<CoulombRow> {
    use crate::study::validate::{difference, SIGNALS};
    let mut out = Vec::new();
    for (i, (case, _)) in scene.robots.iter().enumerate() {
        let Some(nl) = runs
            .iter()
            .find(|r| r.robot == case.name && r.plant == PlantKind::Nonlinear)
        else {
            continue;
        };
        for mu in COULOMB_MU {
            let mut s = scene.clone();
            s.plant.wheel_contact = crate::plant::WheelContact::Coulomb;
            s.robots[i].1.contact.friction_coefficient = mu;
            let r = crate::study::run_case(&s, i, PlantKind::Physics, |_| {});
            for sig in SIGNALS {
                let (max_abs, rms) = difference(signal(&r.record, sig), signal(&nl.record, sig));
                let b = signal(&nl.record, sig);
                let lo = b.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = b.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                out.push(CoulombRow {
                    robot: case.name.clone(),
                    mu,
                    signal: sig,
                    outcome: r.label(),
                    max_abs,
                    rms,
                    range: hi - lo,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::coincidence_tolerance;

    #[test]
    fn the_overlay_tolerance_is_one_percent_of_the_range_rounded_up() {
        // Ranges by hand: 0..3.7 -> 1 % = 0.037 -> 0.04; -1..1 -> 0.02 exactly; 0..7 -> 0.07
        // (0.01 * 7 / 0.01 is 7.000000000000001 in f64, which must not round up to 0.08);
        // 0..0.5 -> 0.005; a flat signal -> 0.
        let t = |c: &[&[f64]]| coincidence_tolerance(c.iter().copied());
        assert_eq!(t(&[&[0.0, 1.0], &[3.7, 2.0]]), 0.04);
        assert_eq!(t(&[&[0.0, 7.0]]), 0.07);
        assert_eq!(t(&[&[-1.0, 1.0]]), 0.02);
        assert_eq!(t(&[&[0.0, f64::NAN, 0.5]]), 0.005);
        assert_eq!(t(&[&[2.0, 2.0]]), 0.0);
    }
}
