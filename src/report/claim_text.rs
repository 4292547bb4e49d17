//! Claim values as text a person reads: numbers with four significant digits and their unit,
//! objects as `key = value` pairs, lists of reasons one after the other. The units of the keys
//! the claims use are listed here, in one place ([`unit_of`]).

use serde_json::Value;

/// The SI unit of a claim value's key, or `""` when it is a count, a ratio or not known here.
pub fn unit_of(key: &str) -> &'static str {
    match key {
        "onset_v_for_d_minus_0_04" | "v_eq" | "v_eq_range" => "m/s",
        "rho_at_v_2_3_4_5" | "eps" | "d_range" => "m",
        "d_plus" | "d_minus" => "(rad/s)/V",
        "dc_gain_e_bar_to_v_min" | "max" => "(m/s)/V",
        "max_real_pole" => "1/s",
        "P1_sigma_db" | "P2_sigma_db" => "dB",
        "omega"
        | "two_pi_f"
        | "paper_max_bandwidth"
        | "mpc_rule_5x"
        | "tracking_rule_10x"
        | "our_max_bandwidth"
        | "B_v"
        | "B_omega" => "rad/s",
        "v_settling" | "omega_settling" | "v_rise" | "omega_rise" => "s",
        "v_overshoot" | "omega_overshoot" => "%",
        _ => "",
    }
}

/// A number with four significant digits (integers as integers); `null` (a non-finite value in
/// our JSON) reads as "n/a".
pub fn number_text(v: &Value) -> String {
    match v {
        Value::Number(n) if n.is_i64() || n.is_u64() => n.to_string(),
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x == x.trunc() && x.abs() < 1e6 {
                format!("{x:.0}")
            } else if x.abs() >= 1e-3 && x.abs() < 1e5 {
                let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
                format!("{x:.digits$}")
            } else {
                format!("{x:.3e}")
            }
        }
        Value::Null => "n/a".into(),
        Value::Bool(b) => b.to_string(),
        Value::String(s) => s.clone(),
        other => value_text(other),
    }
}

fn with_unit(text: String, key: &str) -> String {
    match unit_of(key) {
        "" => text,
        u => format!("{text} {u}"),
    }
}

fn scalar_or_list(v: &Value) -> String {
    match v {
        Value::Array(a) => format!(
            "[{}]",
            a.iter().map(number_text).collect::<Vec<_>>().join(", ")
        ),
        other => number_text(other),
    }
}

/// A claim value as text: an object becomes `key = value unit; ...` (nested objects in
/// parentheses), a list of strings its items joined by "; ", `null` "n/a".
pub fn value_text(v: &Value) -> String {
    match v {
        Value::Object(m) => m
            .iter()
            .map(|(k, x)| match x {
                Value::Object(inner) if inner.contains_key("ours") => {
                    let ours = with_unit(number_text(&inner["ours"]), k);
                    format!("{k} = {ours} (paper {})", number_text(&inner["paper"]))
                }
                Value::Object(_) => format!("{k}: ({})", value_text(x)),
                other => format!("{k} = {}", with_unit(scalar_or_list(other), k)),
            })
            .collect::<Vec<_>>()
            .join("; "),
        Value::Array(a) if a.iter().all(Value::is_string) => a
            .iter()
            .filter_map(Value::as_str)
            .collect::<Vec<_>>()
            .join("; "),
        Value::Array(_) => scalar_or_list(v),
        other => number_text(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn numbers_carry_units_and_four_significant_digits() {
        // 1.15 / 2 rounded by hand to four significant digits; the key is a pole (1/s).
        assert_eq!(
            value_text(&json!({"max_real_pole": 0.575})),
            "max_real_pole = 0.5750 1/s"
        );
        assert_eq!(
            value_text(&json!({"P1_sigma_db": [-20.123456, 3.0]})),
            "P1_sigma_db = [-20.12, 3] dB"
        );
        assert_eq!(
            value_text(&json!({"speeds_monotone": 6, "speeds": 6})),
            "speeds = 6; speeds_monotone = 6"
        );
        assert_eq!(number_text(&json!(null)), "n/a");
        assert_eq!(number_text(&json!(1.234e-5)), "1.234e-5");
    }

    #[test]
    fn table2_pairs_and_reasons_read_as_text() {
        let v = json!({"D-I": {"B_v": {"ours": 9.1, "paper": 9.02}}});
        assert_eq!(value_text(&v), "D-I: (B_v = 9.100 rad/s (paper 9.020))");
        let r = json!(["P1 faster", "P2 slower"]);
        assert_eq!(value_text(&r), "P1 faster; P2 slower");
        assert!(!value_text(&v).contains('{'), "no raw JSON in a cell");
    }
}
