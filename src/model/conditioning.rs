//! Numerical admissibility of the LPV plant of eq. (3) at an operating point: finite, bounded
//! entries, no mode faster than a nanosecond and, where a DC gain is needed, a well-conditioned
//! A_p. Robots and operating points that fail are refused as input errors instead of feeding
//! overflowing or numerically singular matrices to the analysis.
//!
//! The limits and why:
//! - [`MAX_ENTRY`] = 1e12 on every entry of A_p and B_p. Table I's largest entry is
//!   r_a / l_a ≈ 1.7e3 1/s, so 1e12 is nine decades beyond the paper's robot; it keeps every
//!   product of two entries (the Hamiltonian of the H-infinity norm multiplies them) below
//!   1e24, far from overflow at 1.8e308.
//! - [`MAX_RATE`] = 1e9 rad/s on the largest eigenvalue modulus of A_p, i.e. no time constant
//!   below 1 ns: the frequency grids of the analysis end two decades above the fastest pole,
//!   and a 1 ns mode is six decades faster than the electrical time constant of a small DC
//!   motor (l_a / r_a ≈ 0.6 ms in Table I).
//! - [`MAX_CONDITION`] = 1e12 on the 1-norm condition number of A_p when the DC gain
//!   -C_p A_p^-1 B_p is needed (inner-loop analysis, tuning): its relative error is bounded by
//!   about kappa * eps = 1e12 * 2.2e-16 ≈ 2e-4, so beyond the cap fewer than four digits of the
//!   DC gain (and of everything scaled by it) would be right.
//!
//! There is no lower bound on the slowest mode: an integrator (a pole at 0, e.g. k_b = 0 and no
//! damping) is a legitimate plant for `analyze`; commands that need the DC gain refuse it
//! through the condition number.

use super::lpv_plant::LpvPlant;
use crate::robot::{short, Robot};
use nalgebra::DMatrix;

/// Largest admitted modulus of an entry of A_p or B_p.
pub const MAX_ENTRY: f64 = 1e12;
/// Largest admitted eigenvalue modulus of A_p, rad/s (time constants of at least 1 ns).
pub const MAX_RATE: f64 = 1e9;
/// Largest admitted 1-norm condition number of A_p where the DC gain is used.
pub const MAX_CONDITION: f64 = 1e12;

/// Checks the plant's matrices (see the module doc); `Err` carries the reason, naming the
/// entry or quantity at fault. `need_dc_gain` adds the condition-number test.
pub fn check_plant(p: &LpvPlant, need_dc_gain: bool) -> Result<(), String> {
    let names = ["v", "omega", "i_r", "i_l"];
    for i in 0..4 {
        for j in 0..4 {
            check_entry(p.a[(i, j)], &format!("A_p[{}][{}]", names[i], names[j]))?;
        }
        for j in 0..2 {
            check_entry(p.b[(i, j)], &format!("B_p[{}][{}]", names[i], j))?;
        }
    }
    let a = DMatrix::from_column_slice(4, 4, p.a.as_slice());
    let eig = crate::linear::eigenvalues(&a).map_err(|e| format!("the poles of A_p: {e}"))?;
    let fastest = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    if fastest.is_nan() || fastest > MAX_RATE {
        return Err(format!(
            "the fastest pole of the plant has |s| = {} rad/s, beyond the limit {MAX_RATE:e} \
             rad/s (a time constant below 1 ns)",
            short(fastest)
        ));
    }
    if need_dc_gain {
        let kappa = condition_number(&a);
        if kappa.is_nan() || kappa > MAX_CONDITION {
            return Err(format!(
                "A_p is singular or ill-conditioned (1-norm condition number {}, limit \
                 {MAX_CONDITION:e}): the plant's DC gain is not defined to four digits",
                short(kappa)
            ));
        }
    }
    Ok(())
}

fn check_entry(x: f64, what: &str) -> Result<(), String> {
    if !x.is_finite() {
        return Err(format!("{what} = {x} is not finite"));
    }
    if x.abs() > MAX_ENTRY {
        return Err(format!(
            "{what} = {} exceeds the limit {MAX_ENTRY:e} in magnitude",
            short(x)
        ));
    }
    Ok(())
}

/// `||A||_1 ||A^-1||_1`, `+inf` when A is not invertible.
pub fn condition_number(a: &DMatrix<f64>) -> f64 {
    let one_norm = |m: &DMatrix<f64>| {
        (0..m.ncols())
            .map(|j| m.column(j).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    match a.clone().try_inverse() {
        Some(inv) if inv.iter().all(|v| v.is_finite()) => {
            let k = one_norm(a) * one_norm(&inv);
            if k.is_nan() {
                f64::INFINITY
            } else {
                k
            }
        }
        _ => f64::INFINITY,
    }
}

/// Which input a refused operating point is blamed on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blame {
    /// The robot itself: its plant fails at rest (v = omega = 0).
    Robot,
    /// The operating speed: the plant fails at (v, 0) already.
    Speed,
    /// The operating yaw rate: the plant fails at (0, omega) already.
    YawRate,
    /// Neither alone, only the two together.
    Both,
}

/// Checks the plant of `robot` at (v, omega) with [`check_plant`]; on failure also says which
/// input is to blame, by re-checking at rest, at (v, 0) and at (0, omega).
pub fn check_operating_point(
    robot: &Robot,
    v: f64,
    omega: f64,
    need_dc_gain: bool,
) -> Result<(), (Blame, String)> {
    let at = |v, w, dc| check_plant(&LpvPlant::new(robot, v, w), dc);
    let Err(reason) = at(v, omega, need_dc_gain) else {
        return Ok(());
    };
    let blame = if at(0.0, 0.0, false).is_err() {
        Blame::Robot
    } else if at(v, 0.0, false).is_err() {
        Blame::Speed
    } else if at(0.0, omega, false).is_err() {
        Blame::YawRate
    } else {
        Blame::Both
    };
    Err((blame, reason))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_plant_passes_at_the_paper_operating_point() {
        // Table I at (2 m/s, 1.2 rad/s): entries up to r_a/l_a = 3.01/1.729e-3 = 1741 1/s.
        let p = LpvPlant::new(&Robot::table1(), 2.0, 1.2);
        assert_eq!(check_plant(&p, true), Ok(()));
    }

    #[test]
    fn huge_operating_speed_is_refused_by_the_entry_bound() {
        // A_p[omega][omega] contains -m_c d v / I_hat = -2.76 * 0.025 * 1e20 / 0.0521... > 1e12.
        let p = LpvPlant::new(&Robot::table1(), 1e20, 1.2);
        let e = check_plant(&p, false).unwrap_err();
        assert!(e.contains("A_p[omega][omega]"), "{e}");
    }

    #[test]
    fn singular_plant_is_refused_only_when_the_dc_gain_is_needed() {
        // k_b = 0 and no damping at rest: the mechanical rows of A_p are zero, A_p is singular.
        let mut r = Robot::table1();
        r.motor.back_emf_constant = 0.0;
        r.motor.damping = 0.0;
        let p = LpvPlant::new(&r, 0.0, 0.0);
        assert_eq!(check_plant(&p, false), Ok(()));
        assert!(check_plant(&p, true)
            .unwrap_err()
            .contains("condition number"));
    }

    #[test]
    fn blame_names_the_input_that_breaks_the_plant() {
        let r = Robot::table1();
        assert_eq!(check_operating_point(&r, 2.0, 1.2, true), Ok(()));
        // |A_p[omega][omega]| = m_c d v / I_hat > 1e12 for v = 1e20 whatever omega is.
        assert_eq!(
            check_operating_point(&r, 1e20, 1.2, false).unwrap_err().0,
            Blame::Speed
        );
        // A_p[v][omega] = 2 m_c d omega / m_hat > 1e12 for omega = 1e20.
        assert_eq!(
            check_operating_point(&r, 2.0, 1e20, false).unwrap_err().0,
            Blame::YawRate
        );
    }
}
