//! The pieces of the `reproduce` report: figure captions, the claims table, the Table II
//! comparison and the racing table.

use super::claim_text::{number_text, value_text};
use super::doc::Block;
use crate::plant::PlantKind;
use crate::study::claims::Claim;
use crate::study::racing::RacingRow;
use serde_json::{json, Value};

/// The caption of a stability map from its grid (`stability_max_real_pole.csv`: columns d,
/// v_eq, the largest real part of the poles): what the map shows, the unstable points counted,
/// and the lowest unstable speed for d < 0, set beside the paper's 1.35 m/s (C3, C4). `None`
/// when the text is not such a grid.
pub fn stability_caption(csv: &str) -> Option<String> {
    let mut points = 0usize;
    let mut unstable = 0usize;
    let mut lowest_behind: Option<f64> = None;
    let mut unstable_ahead = false;
    for line in csv.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let [d, v, re] = cells[..] else {
            return None;
        };
        let (d, v) = (d.parse::<f64>().ok()?, v.parse::<f64>().ok()?);
        points += 1;
        // An empty cell is a point the map could not evaluate: neither stable nor unstable.
        let Ok(re) = re.parse::<f64>() else {
            continue;
        };
        if re >= 0.0 {
            unstable += 1;
            if d < 0.0 {
                lowest_behind = Some(lowest_behind.map_or(v, |l: f64| l.min(v)));
            } else {
                unstable_ahead = true;
            }
        }
    }
    if points == 0 {
        return None;
    }
    let head = "Stability map of the linear model, eq. (3), over the c.g. offset d and the speed \
                v_eq (Figure 2).";
    Some(match lowest_behind {
        None if unstable == 0 => format!(
            "{head} Every one of its {points} grid points is stable: the paper's unstable \
             region at d < 0 above about 1.35 m/s (claims C3, C4) does not appear with these \
             motor constants."
        ),
        None => format!(
            "{head} {unstable} of {points} grid points are unstable, none of them at d < 0 \
             (the paper expects instability at d < 0 above about 1.35 m/s, claims C3, C4)."
        ),
        Some(v) => format!(
            "{head} {unstable} of {points} grid points are unstable; at d < 0 the lowest \
             unstable speed on the grid is {v:.2} m/s, against the paper's 1.35 m/s (claims \
             C3, C4){}.",
            if unstable_ahead {
                "; some points at d >= 0 are unstable too"
            } else {
                ""
            }
        ),
    })
}

/// The caption of the DC-gain map from its grid (`dc_gain.csv`: columns d, v_eq, the DC gain of
/// delta_e -> omega, empty where the plant is unstable or the gain cannot be computed): how
/// many points have no gain (drawn grey) and the range the colour scale spans. `None` when the
/// text is not such a grid.
pub fn dc_gain_caption(csv: &str) -> Option<String> {
    let mut points = 0usize;
    let mut blank = 0usize;
    let mut not_positive = 0usize;
    let mut range: Option<(f64, f64)> = None;
    for line in csv.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let [d, v, g] = cells[..] else {
            return None;
        };
        d.parse::<f64>().ok()?;
        v.parse::<f64>().ok()?;
        points += 1;
        match g.parse::<f64>() {
            // The map colours log10 of the gain: a gain that is not positive has no colour.
            Ok(g) if super::range::on_log_axis(g) => {
                range = Some(range.map_or((g, g), |(lo, hi)| (lo.min(g), hi.max(g))));
            }
            Ok(g) if g.is_finite() => not_positive += 1,
            _ => blank += 1,
        }
    }
    if points == 0 {
        return None;
    }
    let head = "DC gain map of delta_e -> omega over d and v_eq (Figure 3), log colour scale.";
    let span = |(lo, hi): (f64, f64)| {
        format!(
            "from {} to {} (rad/s)/V",
            number_text(&json!(lo)),
            number_text(&json!(hi))
        )
    };
    let odd = if not_positive > 0 {
        format!(" {not_positive} points have a gain that is not positive and are grey too.")
    } else {
        String::new()
    };
    Some(match (blank, range) {
        (_, None) => format!(
            "{head} None of its {points} grid points has a positive DC gain, so the map is all \
             grey ({blank} without a gain: unstable or singular; {not_positive} not positive)."
        ),
        (0, Some(r)) => format!(
            "{head} All {points} grid points are stable and have a DC gain, {}.{odd}",
            span(r)
        ),
        (_, Some(r)) => format!(
            "{head} {blank} of {points} grid points have no DC gain (the plant is unstable \
             there, or the gain is singular) and are grey; the others range {}.{odd}",
            span(r)
        ),
    })
}

/// The caption of figure `file` (a path relative to the report) made from the data it shows,
/// where `reproduce` writes that data beside it: `read(name)` gives the text of the file `name`
/// in the figure's folder. `None` for figures without such data.
pub fn data_caption(file: &str, read: impl Fn(&str) -> Option<String>) -> Option<String> {
    let name = file.rsplit('/').next().unwrap_or(file);
    match name {
        "stability.png" => stability_caption(&read("stability_max_real_pole.csv")?),
        "dc_gain.png" => dc_gain_caption(&read("dc_gain.csv")?),
        _ => None,
    }
}

/// What a figure written by `reproduce` shows and what to look for, from its file name.
pub fn caption(file: &str) -> String {
    let name = file.rsplit('/').next().unwrap_or(file);
    let text = if name.starts_with("stability") {
        "Stability map of the linear model, eq. (3), over the c.g. offset d and the speed v_eq \
         (Figure 2)."
    } else if name.starts_with("dc_gain_lines") {
        "DC gain of delta_e -> omega against d, one line per v_eq (Figure 3). Look for the gain \
         growing as d decreases towards marginal stability (C5, C6)."
    } else if name.starts_with("dc_gain") {
        "DC gain map of delta_e -> omega over d and v_eq (Figure 3), log colour scale; grey \
         cells (if any) have no DC gain."
    } else if name.starts_with("sigma") {
        "Open-loop singular values of P1 and P2 against frequency (Figure 4); sigma_min dashed. \
         Look for sigma_min near -20 dB and P2's sigma_max about 20 dB above P1's (C9)."
    } else if name.starts_with("figure5") {
        "Closed-loop singular values with D-I / D-II (Figure 5) and the -3 dB line: where each \
         curve crosses it is the bandwidth compared with Table II (C10)."
    } else if name.starts_with("inner-sensitivities") {
        "sigma_max of the inner loop's closed-loop transfers S_e, T_e, S_c, T_c, KS_e, PS_c \
         against frequency; their peaks are the |S_e|, |T_e| entries of Table II (C10). Series \
         with equal values draw on top of each other."
    } else if name.starts_with("inner-steps") {
        "Step responses of v and omega with the inner PI loop: overshoot, rise and settling \
         time are the Table II entries."
    } else if name.starts_with("lap-time-vs-horizon") {
        "Lap time against the prediction horizon H_p for P1 and P2 (Figure 10). Look for the \
         lap time falling with H_p and P2 below P1 (C14); a run that did not finish a lap is \
         drawn below the line labelled no lap, with how and where it ended in the legend (and \
         in the racing table)."
    } else if name.ends_with("-path.png") {
        "Driven path on the track with the MPC's predicted horizons every 15 outer steps \
         (Figure 9). Look for the line staying inside the borders."
    } else if name.ends_with("-errors.png") {
        "Tracking errors x_e, y_e and theta_e against time (Figure 6). Compare D-I and D-II: \
         the paper expects smaller |y_e| and |theta_e| for D-II (C12)."
    } else if name.ends_with("-voltages.png") {
        "Motor voltages and their difference delta_e against time (Figures 6 and 10). Look for \
         delta_e while cornering: the paper expects it smaller for D-II / P2 (C13, C15)."
    } else if name.starts_with("effects-") {
        "Real-robot effects against the c.g. offset d, for P1 (D-I) and P2 (D-II): max |y_e| \
         on the pi/3 tracking scene and the lap time on ORCA x5 (H_p = 15) with the effects \
         off, realistic and doubled (a missing point: no lap), and the longest compute delay \
         with which the lap still finishes. Look for which d keeps the error lowest as the \
         effects grow."
    } else {
        "Figure written by reproduce."
    };
    text.into()
}

/// The claims as a table: id, the paper's words, plant, verdict, our value (with units), note.
pub fn claims_table(claims: &[Claim]) -> Block {
    let mut rows = Vec::new();
    for c in claims {
        for (p, value, v, note) in &c.plants {
            rows.push(vec![
                c.id.to_string(),
                c.paper.to_string(),
                p.to_string(),
                v.label().to_string(),
                value_text(value),
                note.clone(),
            ]);
        }
    }
    Block::Table {
        header: [
            "claim",
            "paper",
            "plant",
            "verdict",
            "our value",
            "how measured",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// Table II against ours, from the value of claim C10 (`{"D-I": {"B_v": {"ours", "paper"}}}`).
pub fn table2_table(c10: &Value) -> Block {
    let mut rows = Vec::new();
    if let Value::Object(designs) = c10 {
        for (design, entries) in designs {
            let Value::Object(entries) = entries else {
                rows.push(vec![
                    design.clone(),
                    value_text(entries),
                    String::new(),
                    String::new(),
                    String::new(),
                ]);
                continue;
            };
            for (k, e) in entries {
                let (ours, paper) = (e["ours"].as_f64(), e["paper"].as_f64());
                let within = match (ours, paper) {
                    (Some(o), Some(p)) => {
                        if (o - p).abs() <= 0.1 * p.abs() {
                            "yes"
                        } else {
                            "no"
                        }
                    }
                    _ => "n/a",
                };
                let unit = super::claim_text::unit_of(k);
                rows.push(vec![
                    design.clone(),
                    if unit.is_empty() {
                        k.clone()
                    } else {
                        format!("{k} ({unit})")
                    },
                    number_text(&e["paper"]),
                    number_text(&e["ours"]),
                    within.into(),
                ]);
            }
        }
    }
    Block::Table {
        header: ["design", "entry", "paper", "ours", "within 10 %"]
            .map(String::from)
            .to_vec(),
        rows,
    }
}

/// One row per racing run: robot, H_p, plant, lap time, outcome and the counts. MPC step
/// times are wall-clock measurements of this machine and go to `timings.json` instead (the
/// report's text says so once).
pub fn racing_table(racing: &[(PlantKind, Vec<RacingRow>)]) -> Block {
    let mut rows = Vec::new();
    for (p, runs) in racing {
        for r in runs {
            let m = r.result.metrics.racing();
            let count = |f: fn(&crate::study::metrics::RacingMetrics) -> usize| {
                m.map_or("n/a".to_string(), |m| f(m).to_string())
            };
            rows.push(vec![
                r.robot.to_string(),
                r.horizon.to_string(),
                p.name().to_string(),
                m.map_or("n/a".into(), |m| match number_text(&json!(m.lap_time_s)) {
                    t if t == "n/a" => t,
                    t => format!("{t} s"),
                }),
                m.map_or("n/a".into(), |m| {
                    if m.gap_to_reference.is_finite() {
                        format!("{:+.1} %", 100.0 * m.gap_to_reference)
                    } else {
                        "n/a".into()
                    }
                }),
                crate::study::racing::end_text(&r.result),
                count(|m| m.track_violations),
                m.map_or("n/a".into(), |m| {
                    format!("{} m", number_text(&json!(m.max_violation_m)))
                }),
                count(|m| m.qp_failures),
            ]);
        }
    }
    Block::Table {
        header: [
            "robot",
            "H_p",
            "plant",
            "lap time",
            "gap to the reference lap",
            "outcome (t, s where it ended)",
            "track violations",
            "max violation",
            "QP failures",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

#[cfg(test)]
mod stability_caption_tests {
    use super::stability_caption;

    /// A hand-made grid: all stable says so; unstable points behind the axle give the lowest
    /// unstable speed among them (1.5, not the 2.5 of the point ahead).
    #[test]
    fn the_stability_caption_says_what_the_grid_holds() {
        let stable = "d,v_eq,value\n-0.04,1,-3\n-0.04,2,-1\n0.04,2,-5\n";
        let c = stability_caption(stable).unwrap();
        assert!(
            c.contains("Every one of its 3 grid points is stable"),
            "{c}"
        );
        let mixed = "d,v_eq,value\n-0.04,1,-3\n-0.04,1.5,0.2\n-0.04,2,1\n0.04,2.5,0.1\n";
        let c = stability_caption(mixed).unwrap();
        assert!(c.contains("3 of 4 grid points are unstable"), "{c}");
        assert!(c.contains("1.50 m/s"), "{c}");
        assert!(c.contains("d >= 0 are unstable too"), "{c}");
        assert!(stability_caption("not,a\ngrid").is_none());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table2_rows_compare_each_entry_within_ten_percent() {
        // 9.5 is within 10 % of 9.02 (|0.48| <= 0.902); 21 is not within 10 % of 18.26.
        let v = json!({"D-I": {"B_v": {"ours": 9.5, "paper": 9.02}, "B_omega": {"ours": 21.0, "paper": 18.26}}});
        let Block::Table { rows, .. } = table2_table(&v) else {
            panic!()
        };
        assert_eq!(rows[0], ["D-I", "B_omega (rad/s)", "18.26", "21", "no"]);
        assert_eq!(rows[1], ["D-I", "B_v (rad/s)", "9.020", "9.500", "yes"]);
    }

    #[test]
    fn every_reproduce_figure_kind_has_its_own_caption() {
        let names = [
            "stability.png",
            "dc_gain.png",
            "dc_gain_lines.png",
            "sigma.png",
            "figure5.png",
            "inner-sensitivities.png",
            "inner-steps.png",
            "lap-time-vs-horizon-lpv.png",
            "P1-lpv-path.png",
            "P1-lpv-errors.png",
            "P1-lpv-voltages.png",
        ];
        let caps: Vec<String> = names.iter().map(|n| caption(n)).collect();
        for (i, c) in caps.iter().enumerate() {
            assert_ne!(c, "Figure written by reproduce.", "{}", names[i]);
            assert_eq!(caps.iter().filter(|d| *d == c).count(), 1, "{}", names[i]);
        }
    }
}
