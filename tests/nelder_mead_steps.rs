//! The tuner's Nelder–Mead takes the steps of Gao & Han (2012), whose coefficients in n
//! dimensions are reflection 1, expansion 1 + 2/n, contraction 3/4 - 1/(2n), shrink 1 - 1/n. In
//! one dimension (expansion 3, contraction 1/4) the first steps follow by hand from the method's
//! definition, with the simplex {x0, x0 + step} ordered by value and the centroid c of all but
//! the worst vertex w, trial points c + t (c - w):
//! - f = (x - 0.3)^2 from 0, step 1: f(0) = 0.09 beats f(1) = 0.49, so c = 0, w = 1; the
//!   reflection -1 (f = 1.69) is worse than w, so the inside contraction c - (1/4)(c - w) = 0.25
//!   is the fourth point evaluated.
//! - f = (x - 5)^2 from 0, step 1: f(1) = 16 beats f(0) = 25, so c = 1, w = 0; the reflection 2
//!   (f = 9) beats the best, so the expansion c + 3 (c - w) = 4 is the fourth point.
//!
//! A wrong coefficient (e.g. the contraction 3/4 + 1/(2n)) still converges on these bowls, so
//! only the path shows it.

use diffdrive::control::hinf_tuning::nelder_mead;

/// The first `k` points at which Nelder–Mead evaluates `f`.
fn first_points(f: impl Fn(f64) -> f64, k: usize) -> Vec<f64> {
    let mut seen = Vec::new();
    let mut g = |x: &[f64]| {
        seen.push(x[0]);
        f(x[0])
    };
    nelder_mead(&mut g, &[0.0], 1.0, k, 0.0, 0.0);
    seen.truncate(k);
    seen
}

#[test]
fn inside_contraction_is_a_quarter_in_one_dimension() {
    assert_eq!(
        first_points(|x| (x - 0.3).powi(2), 4),
        [0.0, 1.0, -1.0, 0.25]
    );
}

#[test]
fn expansion_is_three_in_one_dimension() {
    assert_eq!(first_points(|x| (x - 5.0).powi(2), 4), [0.0, 1.0, 2.0, 4.0]);
}

/// The stopping rule asks for both a small spread of values and a small simplex: on
/// (x - 0.3)^2 + 1 the values' relative spread falls below ftol = 1e-7 once the simplex is
/// ~3e-4 wide, long before its diameter reaches xtol = 1e-6, so a rule that stopped on the
/// spread alone would return a point ~1e-4 off. Stopped by the rule, the best vertex is within
/// a few diameters of the minimiser (a bound of 10 xtol).
#[test]
fn stops_only_when_the_simplex_is_small() {
    let mut f = |x: &[f64]| (x[0] - 0.3).powi(2) + 1.0;
    let (x, fx, evals) = nelder_mead(&mut f, &[0.0], 1.0, 10_000, 1e-7, 1e-6);
    assert!(
        evals < 10_000,
        "stopped by its rule, not the budget: {evals}"
    );
    assert!(
        (x[0] - 0.3).abs() < 1e-5,
        "x {} (f {fx}) after {evals}",
        x[0]
    );
}
