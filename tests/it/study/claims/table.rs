//! `reproduce`'s claims table on the model claims (`diffdrive reproduce` has no reduced mode:
//! its simulated claims take minutes, so this builds the table with the function `reproduce`
//! calls, `report::reproduce_doc::claims_table`, from the cheap claims C1-C9, C11, C16 and
//! Table II's C10): one row per claim and plant, in order; the
//! verdict cell is the label of the verdict `study::claims` computed; the value cell carries each
//! of our numbers (four significant digits, read back here) followed by its SI unit, the units
//! typed in this file from the quantities' physics; the Markdown report holds the same rows.

use diffdrive::report::doc::{Block, Doc};
use diffdrive::report::reproduce_doc::claims_table;
use diffdrive::robot::Robot;
use diffdrive::study::claims::{model_claims, table2_claim, Claim};
use diffdrive::study::verdict::Verdict;
use serde_json::Value;

/// The unit each dimensioned key must carry, from what the quantity is.
const UNITS: &[(&str, &str)] = &[
    ("onset_v_for_d_minus_0_04", "m/s"),
    ("v_eq", "m/s"),
    ("rho_at_v_2_3_4_5", "m"),
    ("eps", "m"),
    // The grids a claim was checked on.
    ("v_eq_range", "m/s"),
    ("d_range", "m"),
    // DC gains of delta_e -> omega and e_bar -> v.
    ("d_plus", "(rad/s)/V"),
    ("d_minus", "(rad/s)/V"),
    ("dc_gain_e_bar_to_v_min", "(m/s)/V"),
    ("max", "(m/s)/V"),
    ("max_real_pole", "1/s"),
    ("P1_sigma_db", "dB"),
    ("P2_sigma_db", "dB"),
    // Frequencies and bandwidths.
    ("omega", "rad/s"),
    ("two_pi_f", "rad/s"),
    ("paper_max_bandwidth", "rad/s"),
    ("our_max_bandwidth", "rad/s"),
    ("mpc_rule_5x", "rad/s"),
    ("tracking_rule_10x", "rad/s"),
    ("B_v", "rad/s"),
    ("B_omega", "rad/s"),
    ("v_settling", "s"),
    ("omega_settling", "s"),
    ("v_rise", "s"),
    ("omega_rise", "s"),
    ("v_overshoot", "%"),
    ("omega_overshoot", "%"),
];

fn unit(key: &str) -> Option<&'static str> {
    UNITS.iter().find(|(k, _)| *k == key).map(|(_, u)| *u)
}

fn claims(robot: &Robot) -> Vec<Claim> {
    // Our D-I and D-II bandwidths (B_v, B_omega), rounded from C10, so that C16 has its
    // `our_max_bandwidth` entry.
    let mut cs = model_claims(robot, Some([(10.4, 112.5), (10.4, 93.1)]));
    cs.push(table2_claim(robot));
    cs
}

/// The numbers written after `key = ` in `cell` and the text after them.
fn read_after<'a>(cell: &'a str, key: &str) -> (Vec<f64>, &'a str) {
    let pat = format!("{key} = ");
    let at = cell
        .match_indices(&pat)
        .map(|(i, _)| i)
        .find(|&i| i == 0 || cell[..i].ends_with(' ') || cell[..i].ends_with('('))
        .unwrap_or_else(|| panic!("no `{pat}` in `{cell}`"));
    let rest = &cell[at + pat.len()..];
    let parse = |s: &str| -> f64 {
        if s == "n/a" {
            f64::NAN
        } else {
            s.parse().unwrap_or_else(|_| panic!("`{s}` in `{cell}`"))
        }
    };
    if let Some(list) = rest.strip_prefix('[') {
        let end = list.find(']').unwrap();
        let xs = list[..end].split(", ").map(parse).collect();
        (xs, &list[end + 1..])
    } else {
        let end = rest.find([' ', ';', ')']).unwrap_or(rest.len());
        (vec![parse(&rest[..end])], &rest[end..])
    }
}

/// Four significant digits (`report::claim_text::number_text`'s rule, restated): the written
/// number is within half a unit of the value's fourth significant digit; integers exactly.
fn agrees(written: f64, value: f64) -> bool {
    if value.is_nan() {
        return written.is_nan();
    }
    if value == value.trunc() {
        return written == value;
    }
    let tol = 0.5 * 10f64.powi(value.abs().log10().floor() as i32 - 3);
    (written - value).abs() <= tol * (1.0 + 1e-9)
}

/// Every numeric entry of `value` (one level, and the `ours` of C10's nested entries) appears in
/// `cell` as written by four significant digits, followed by its unit when it has one.
fn check_value_cell(id: &str, value: &Value, cell: &str) {
    let Value::Object(m) = value else {
        assert_eq!(cell, "n/a", "{id}: a missing value reads n/a");
        return;
    };
    for (k, x) in m {
        let (nums, after): (Vec<f64>, &str) = match x {
            Value::Object(inner) if inner.contains_key("ours") => {
                let (n, a) = read_after(cell, k);
                let v = inner["ours"].as_f64().unwrap_or(f64::NAN);
                assert!(agrees(n[0], v), "{id} {k}: {} for {v}", n[0]);
                (n, a)
            }
            Value::Object(_) => {
                let sub = format!("{k}: (");
                let at = cell.find(&sub).unwrap_or_else(|| panic!("{id}: no {sub}"));
                check_value_cell(id, x, &cell[at + sub.len()..]);
                continue;
            }
            Value::Array(xs) => {
                let (n, a) = read_after(cell, k);
                assert_eq!(n.len(), xs.len(), "{id} {k}");
                for (w, v) in n.iter().zip(xs) {
                    let v = v.as_f64().unwrap_or(f64::NAN);
                    assert!(agrees(*w, v), "{id} {k}: {w} for {v}");
                }
                (n, a)
            }
            Value::Number(n) => {
                let (w, a) = read_after(cell, k);
                let v = n.as_f64().unwrap();
                assert!(agrees(w[0], v), "{id} {k}: {} for {v} in `{cell}`", w[0]);
                (w, a)
            }
            _ => continue,
        };
        assert!(!nums.is_empty());
        if let Some(u) = unit(k) {
            assert!(
                after.starts_with(&format!(" {u}")),
                "{id} {k}: unit {u} missing in `{cell}`"
            );
        }
    }
}

#[test]
fn claims_table_rows_carry_the_computed_verdicts_and_values_with_units() {
    let table1 = Robot::table1();
    let mut no_kb = table1.clone();
    no_kb.motor.back_emf_constant = 0.0;
    for robot in [table1, no_kb] {
        let cs = claims(&robot);
        let Block::Table { header, rows } = claims_table(&cs) else {
            panic!("not a table");
        };
        assert_eq!(header[3], "verdict");
        assert_eq!(header[4], "our value");
        let mut k = 0;
        let mut seen_units = 0;
        for c in &cs {
            for (plant, value, verdict, note) in &c.plants {
                let row = &rows[k];
                k += 1;
                assert_eq!(row[0], c.id);
                assert_eq!(row[2], *plant);
                assert_eq!(row[3], verdict.label(), "{} {plant}", c.id);
                assert_eq!(row[5], *note);
                check_value_cell(c.id, value, &row[4]);
                if *verdict == Verdict::NotChecked {
                    assert_eq!(row[4], "n/a");
                }
                seen_units += UNITS
                    .iter()
                    .filter(|(key, u)| row[4].contains(&format!("{key} = ")) && row[4].contains(u))
                    .count();
            }
        }
        assert_eq!(k, rows.len(), "one row per claim and plant");
        assert!(seen_units > 20, "the table carries dimensioned values");
        // The Markdown report writes the same verdict cells.
        let mut doc = Doc::new("claims");
        doc.push(claims_table(&cs));
        let md = doc.to_markdown();
        for c in &cs {
            let (plant, _, verdict, _) = &c.plants[0];
            let line = md
                .lines()
                .find(|l| l.starts_with(&format!("| {} |", c.id)) && l.contains(plant))
                .unwrap_or_else(|| panic!("{} not in the Markdown", c.id));
            assert!(line.contains(&format!("| {plant} | {} |", verdict.label())));
        }
    }
}
