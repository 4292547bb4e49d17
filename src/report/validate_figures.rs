//! The figures of `validate`: per robot the overlay of the three plants (v, omega, i_r,
//! theta and the path), the departure of the frozen LPV model from physics, and the grip map.

use super::{Figure, Panel, ReportError, Series, SeriesStyle};
use crate::scene::Scene;
use crate::sim::columns;
use crate::study::grip_map::GripPoint;
use crate::study::validate::{signal, Departure};
use crate::study::validate_study::{ValidateStudy, GRIP_RADII};
use crate::study::RunResult;
use std::path::Path;

/// Writes every figure of `study` (of `scene`) into `out` as SVG and PNG.
pub fn write_validate_figures(
    scene: &Scene,
    study: &ValidateStudy,
    out: &Path,
) -> Result<(), ReportError> {
    overlay_figures(scene, &study.runs, &study.departure, out)?;
    grip_map_figure(scene, &study.grip, out)
}

/// The overlay figure of each robot on the three plants, and the departure figure.
fn overlay_figures(
    scene: &Scene,
    runs: &[RunResult],
    dep: &[Departure],
    out: &Path,
) -> Result<(), ReportError> {
    // Overlays per robot.
    for (case, _) in &scene.robots {
        let mine: Vec<_> = runs.iter().filter(|r| r.robot == case.name).collect();
        let mut panels = Vec::new();
        for c in [columns::V, columns::OMEGA, columns::I_R, columns::THETA] {
            let curves: Vec<_> = mine.iter().map(|r| signal(&r.record, &c)).collect();
            let tol = coincidence_tolerance(curves.iter().map(|s| &s[..]));
            let mut p = Panel::new(c.name, "t (s)", c.axis());
            for (r, curve) in mine.iter().zip(curves) {
                p = p.line(r.plant.name(), r.record.t.clone(), curve.into_owned());
            }
            panels.push(p.mark_coincident(tol, c.unit));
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
        dep_panel = dep_panel.series(Series::new(
            case.name.clone(),
            pts.iter().map(|d| d.amplitude).collect::<Vec<_>>(),
            pts.iter().map(|d| d.max_abs_omega).collect::<Vec<_>>(),
            SeriesStyle::LineMarkers,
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
fn path_panel(runs: &[&RunResult]) -> Panel {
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

/// The grip map of the scene's first robot: one panel per radius, the closed form as a line
/// over the c.g. offset and the physics plant's measured onsets as points; saved as
/// `grip-map`.
fn grip_map_figure(scene: &Scene, grip: &[GripPoint], out: &Path) -> Result<(), ReportError> {
    let (case, robot) = &scene.robots[0];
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
    Ok(())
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
