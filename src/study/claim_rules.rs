//! The pass rules of the model claims: each verdict from the numbers its claim computed, kept
//! apart from the computations (`study::claims`) so that every threshold can be tested at and
//! around its boundary with numbers chosen by hand.

use super::verdict::Verdict;

/// C7 (the v-channel is hardly affected by d and v_eq): holds when the relative spread of the
/// DC gains, (max - min) / |max|, is below 10 %.
pub fn c7_verdict(relative_spread: f64) -> Verdict {
    if relative_spread < 0.1 {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    }
}

/// C8 (P2 has a right-half-plane pole at 1.15): holds for a largest real part within 10 % of
/// 1.15, partly for any other pole in the open right half plane, does not hold otherwise (a
/// pole on the imaginary axis is not in the right half plane).
pub fn c8_verdict(max_real_pole: f64) -> Verdict {
    if (max_real_pole - 1.15).abs() < 0.1 * 1.15 {
        Verdict::Holds
    } else if max_real_pole > 0.0 {
        Verdict::Partly
    } else {
        Verdict::DoesNotHold
    }
}

/// C9's four parts from the singular values at low frequency in dB, `[sigma_max, sigma_min]`
/// of P1 and of P2, each within 3 dB: sigma_min of P1 near -20 dB, sigma_min of P2 near
/// -20 dB, sigma_max of P2 near 10 dB, and sigma_max of P2 20 dB above that of P1.
pub fn c9_parts(p1_db: [f64; 2], p2_db: [f64; 2]) -> [bool; 4] {
    [
        (p1_db[1] + 20.0).abs() < 3.0,
        (p2_db[1] + 20.0).abs() < 3.0,
        (p2_db[0] - 10.0).abs() < 3.0,
        ((p2_db[0] - p1_db[0]) - 20.0).abs() < 3.0,
    ]
}

/// Whether `ours` is within 10 % of the paper's value `theirs` (C10, Table II's entries).
pub fn within_ten_percent(ours: f64, theirs: f64) -> bool {
    (ours - theirs).abs() <= 0.1 * theirs.abs()
}
