//! `diffdrive analyze` as text: the analysis of eq. (3) with its units.

use crate::study::plant_analysis::PlantAnalysis;

/// The analysis as the lines `analyze` prints.
pub fn plant_text(a: &PlantAnalysis) -> String {
    let mut out = format!(
        "{}: d = {} m, operating point v_eq = {} m/s, omega_eq = {} rad/s\n",
        a.robot, a.cg_offset, a.v_eq, a.omega_eq
    );
    out.push_str(&format!(
        "eq. (3) plant P(e_bar, delta_e) -> (v, omega): {}\n",
        if a.stable { "stable" } else { "UNSTABLE" }
    ));
    for z in &a.poles {
        out.push_str(&format!("  pole {:>12.5} {:+.5}j 1/s\n", z.re, z.im));
    }
    out.push_str("eq. (2) alone (no motors): poles\n");
    for z in &a.mechanical_poles {
        out.push_str(&format!("  pole {:>12.5} {:+.5}j 1/s\n", z.re, z.im));
    }
    match a.dc_gain {
        Some(g) => {
            out.push_str(&format!(
                "DC gain{} ((m/s)/V to v, (rad/s)/V to omega):\n",
                if a.stable {
                    ""
                } else {
                    " (plant unstable: not a steady state)"
                }
            ));
            out.push_str(&format!(
                "  [{:>12.5} {:>12.5}]   e_bar   -> (v, omega)\n",
                g[0][0], g[1][0]
            ));
            out.push_str(&format!(
                "  [{:>12.5} {:>12.5}]   delta_e -> (v, omega)\n",
                g[0][1], g[1][1]
            ));
        }
        None => out.push_str("DC gain: undefined (A is singular)\n"),
    }
    let s = &a.low_frequency_sigma;
    out.push_str(&format!(
        "singular values at {} rad/s: {:.2} dB, {:.2} dB\n",
        s.omega, s.sigma_db[0], s.sigma_db[1]
    ));
    out
}
