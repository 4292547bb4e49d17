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
//! In one dimension 2/n equals 2n, and the one-dimensional paths above reach no shrink, so the
//! coefficients are also checked in three dimensions (expansion 5/3, contraction 7/12, shrink
//! 2/3), with the first six to nine points worked out by hand in each test's comment, and so is
//! which point each step keeps (the better of expansion and reflection; a reflection between
//! the best and the second-worst vertex without a contraction).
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

/// Then the better of expansion (f(4) = 1) and reflection (f(2) = 9) is kept: the simplex is
/// {4, 1}, c = 4, w = 1, the reflection 7 (f = 4) is no better than the best, so the outside
/// contraction c + (1/4)(c - w) = 4.75 follows.
#[test]
fn expansion_is_three_in_one_dimension() {
    assert_eq!(
        first_points(|x| (x - 5.0).powi(2), 6),
        [0.0, 1.0, 2.0, 4.0, 7.0, 4.75]
    );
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

/// The first `k` points at which Nelder–Mead evaluates `f` from `x0` in R^3, step 1.
fn first_points_from(f: impl Fn(&[f64]) -> f64, x0: [f64; 3], k: usize) -> Vec<[f64; 3]> {
    let mut seen = Vec::new();
    let mut g = |x: &[f64]| {
        seen.push([x[0], x[1], x[2]]);
        f(x)
    };
    nelder_mead(&mut g, &x0, 1.0, k, 0.0, 0.0);
    seen.truncate(k);
    seen
}

/// The same from the origin.
fn first_points_3d(f: impl Fn(&[f64]) -> f64, k: usize) -> Vec<[f64; 3]> {
    first_points_from(f, [0.0; 3], k)
}

/// |x - (c, c, c)|^2.
fn squared_distance_to(c: f64) -> impl Fn(&[f64]) -> f64 {
    move |x| x.iter().map(|xi| (xi - c).powi(2)).sum()
}

/// Close to 1e-15 in every coordinate.
fn near(a: &[f64; 3], b: [f64; 3]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-15)
}

/// In three dimensions the coefficients are expansion 1 + 2/3 = 5/3, contraction
/// 3/4 - 1/6 = 7/12 and shrink 1 - 1/3 = 2/3 (in one dimension 2/n = 2n, so the tests above
/// cannot tell 2/n from 2n, and their paths reach no shrink). The simplex is the
/// origin and the unit vectors e1, e2, e3, evaluated in that order.
///
/// f = |x - (10, 10, 10)|^2: f(0) = 300 is the worst, the e_i tie at 281 (kept in order), so the
/// centroid is c = (1/3, 1/3, 1/3) and w = 0; the reflection 2c (f = 261.3) beats the best,
/// and the expansion c + (5/3)(c - w) = (8/9, 8/9, 8/9) is the sixth point.
///
/// It is kept (f = 249.0 beats the reflection), so the next simplex is the expansion a, e1,
/// e2 and the worst e3: c = (17/27, 17/27, 8/27) and the reflection (34/27, 34/27, -11/27)
/// (f = 261.1) is no better than a but better than e2 (281): it replaces e3 without a further
/// point. The simplex is then a, that reflection r, e1 and the worst e2, and the eighth point is
/// the reflection 2 (a + r + e1)/3 - e2 = (170/81, 35/81, 26/81).
#[test]
fn expansion_is_five_thirds_in_three_dimensions() {
    let p = first_points_3d(squared_distance_to(10.0), 8);
    assert!(near(&p[4], [2.0 / 3.0; 3]), "reflection {:?}", p[4]);
    assert!(near(&p[5], [8.0 / 9.0; 3]), "expansion {:?}", p[5]);
    let r = [34.0 / 27.0, 34.0 / 27.0, -11.0 / 27.0];
    assert!(near(&p[6], r), "second reflection {:?}", p[6]);
    assert!(
        near(&p[7], [170.0 / 81.0, 35.0 / 81.0, 26.0 / 81.0]),
        "third reflection {:?}",
        p[7]
    );
}

/// f = |x - (0.1, 0.1, 0.1)|^2: f(0) = 0.03, the e_i tie at 0.83, so the order is 0, e1, e2,
/// e3: c = (1/3, 1/3, 0), w = e3. The reflection (2/3, 2/3, -1) (f = 1.85) is worse than w,
/// so the inside contraction c - (7/12)(c - w) = (5/36, 5/36, 7/12) is the sixth point.
#[test]
fn inside_contraction_is_seven_twelfths_in_three_dimensions() {
    let p = first_points_3d(squared_distance_to(0.1), 6);
    assert!(
        near(&p[4], [2.0 / 3.0, 2.0 / 3.0, -1.0]),
        "reflection {:?}",
        p[4]
    );
    assert!(
        near(&p[5], [5.0 / 36.0, 5.0 / 36.0, 7.0 / 12.0]),
        "contraction {:?}",
        p[5]
    );
}

/// From (1, 1, 1): |x|^2 at the four starting vertices and 1000 + |x|^2 anywhere else. The
/// reflection and the contraction both fail (worse than every vertex), so the simplex shrinks
/// towards the best vertex x0 = (1, 1, 1) (f = 3 against 6) by 2/3: the points after the
/// contraction are x0 + (2/3) e1, x0 + (2/3) e2, x0 + (2/3) e3.
#[test]
fn shrink_is_two_thirds_in_three_dimensions() {
    let x0 = [1.0; 3];
    let start = [x0, [2.0, 1.0, 1.0], [1.0, 2.0, 1.0], [1.0, 1.0, 2.0]];
    let f = |x: &[f64]| {
        let r2 = x.iter().map(|xi| xi * xi).sum::<f64>();
        if start.iter().any(|v| v[..] == x[..]) {
            r2
        } else {
            1000.0 + r2
        }
    };
    let p = first_points_from(f, x0, 9);
    for (i, q) in p[6..9].iter().enumerate() {
        let mut want = x0;
        want[i] += 2.0 / 3.0;
        assert!(near(q, want), "shrunk vertex {i}: {q:?}");
    }
}

/// ftol is relative to the best value. On 1e6 + 1e4 |x - 0.3| a simplex of diameter 1e-6 still
/// spreads its values by up to 1e-2, within ftol = 1e-7 of 1e6 (0.1): the rule stops there,
/// near the minimiser, well before the budget. The two cases after it tell the relative rule
/// from others: where the best value is 1 or 1e-3 the spread rule binds after the diameter.
#[test]
fn the_value_spread_is_measured_relative_to_the_best_value() {
    let mut f = |x: &[f64]| 1e6 + 1e4 * (x[0] - 0.3).abs();
    let (x, _, evals) = nelder_mead(&mut f, &[0.0], 1.0, 10_000, 1e-7, 1e-6);
    assert!(
        evals < 10_000,
        "stopped by its rule, not the budget: {evals}"
    );
    assert!((x[0] - 0.3).abs() < 1e-5, "x {}", x[0]);
    // On 1 + 1e4 |x - 0.3| the spread binds after the diameter: at a diameter of 1e-6 the values
    // still spread by up to 1e-2, far above ftol = 1e-7 of 1, so the run goes on until the
    // simplex is ~1e-11 wide, and ends within 1e-9 of the minimiser (a rule that let the
    // diameter alone stop it would end ~1e-6 off).
    let mut g = |x: &[f64]| 1.0 + 1e4 * (x[0] - 0.3).abs();
    let (x, _, evals) = nelder_mead(&mut g, &[0.0], 1.0, 10_000, 1e-7, 1e-6);
    assert!(evals < 10_000, "stopped by its rule: {evals}");
    assert!((x[0] - 0.3).abs() < 1e-9, "x {}", x[0]);
    // With a best value of 1e-3 (1e-3 + 10 |x - 0.3|) the rule asks for a spread of 1e-10, so
    // the run goes on past the point where the diameter alone stops it (ftol = 1e300 makes the
    // spread rule always met); a spread measured against 1/|best| or 1 + |best| would not.
    let mut h = |x: &[f64]| 1e-3 + 10.0 * (x[0] - 0.3).abs();
    let (_, _, by_spread) = nelder_mead(&mut h, &[0.0], 1.0, 10_000, 1e-7, 1e-6);
    let (_, _, by_diameter) = nelder_mead(&mut h, &[0.0], 1.0, 10_000, 1e300, 1e-6);
    assert!(
        by_diameter < by_spread && by_spread < 10_000,
        "{by_diameter} {by_spread}"
    );
}

/// The budget is checked before each iteration: with a budget of 2 in one dimension the two
/// vertices of the first simplex use it up and no trial point follows.
#[test]
fn a_spent_budget_stops_before_the_next_iteration() {
    let mut calls = 0;
    let mut f = |x: &[f64]| {
        calls += 1;
        (x[0] - 5.0).powi(2)
    };
    let (x, fx, evals) = nelder_mead(&mut f, &[0.0], 1.0, 2, 0.0, 0.0);
    assert_eq!((evals, calls), (2, 2));
    assert_eq!((x[0], fx), (1.0, 16.0));
}

/// The documented restart rule, written out: a pass with step 0.3, then passes with step 0.1
/// from the best point on what is left of the budget, until a pass improves by no more than a
/// relative 1e-6 or the budget is spent (every pass at ftol 1e-7, xtol 1e-5). Returns
/// (x, f(x), evaluations, restarts).
fn restarts_by_the_rule(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    budget: usize,
) -> (Vec<f64>, f64, usize, usize) {
    let (mut x, mut fx, mut used) = nelder_mead(f, x0, 0.3, budget, 1e-7, 1e-5);
    let mut restarts = 0;
    while used < budget {
        let (x2, f2, e2) = nelder_mead(f, &x, 0.1, budget - used, 1e-7, 1e-5);
        used += e2;
        restarts += 1;
        let gain = fx - f2;
        let before = fx;
        if f2 < fx {
            x = x2;
            fx = f2;
        }
        if gain <= 1e-6 * before.abs() {
            break;
        }
    }
    (x, fx, used, restarts)
}

/// f = 1 + max_i |a_i . x - 1| in four dimensions, a_ij = ((7 i + 3 j) mod 5) - 2: a max of
/// kinks, as gamma is.
fn max_of_kinks(x: &[f64]) -> f64 {
    let row = |i: usize| -> f64 {
        let a = |j: usize| ((7 * i + 3 * j) % 5) as f64 - 2.0;
        (0..4).map(|j| a(j) * x[j]).sum::<f64>() - 1.0
    };
    1.0 + (0..4).map(|i| row(i).abs()).fold(0.0, f64::max)
}

/// An objective, its start, the budget and a name.
type Case<'a> = (&'a dyn Fn(&[f64]) -> f64, Vec<f64>, usize, &'a str);

/// `minimise` follows that rule to the bit, and counts every evaluation it makes: on the max of
/// kinks from (1, 1, 1, 1) the simplex stalls and the rule restarts more than once (and, on half
/// the budget, a restart runs out of it); on a smooth bowl one restart finds nothing; given
/// exactly the first pass's evaluations as its budget, it does not restart.
#[test]
fn minimise_restarts_by_the_documented_rule() {
    use diffdrive::control::hinf_tuning::minimise;
    let bowl = |x: &[f64]| (x[0] - 0.3).powi(2) + (x[1] + 0.2).powi(2) + 1.0;
    let first_pass = nelder_mead(&mut |x: &[f64]| bowl(x), &[2.0, 1.5], 0.3, 2000, 1e-7, 1e-5).2;
    let cases: [Case; 4] = [
        (&max_of_kinks, vec![1.0; 4], 3000, "max of kinks"),
        (
            &max_of_kinks,
            vec![1.0; 4],
            1500,
            "max of kinks, budget spent in a restart",
        ),
        (&bowl, vec![2.0, 1.5], 2000, "bowl"),
        (
            &bowl,
            vec![2.0, 1.5],
            first_pass,
            "bowl, budget of one pass",
        ),
    ];
    let (mut restarts_seen, mut spent) = (Vec::new(), Vec::new());
    for (f, x0, budget, name) in cases {
        let mut calls = 0;
        let mut counted = |x: &[f64]| {
            calls += 1;
            f(x)
        };
        let (x, fx, used) = minimise(&mut counted, &x0, budget);
        assert_eq!(used, calls, "{name}: evaluations reported against made");
        let (xr, fr, ur, restarts) = restarts_by_the_rule(&mut |x: &[f64]| f(x), &x0, budget);
        assert_eq!((x, fx, used), (xr, fr, ur), "{name}");
        restarts_seen.push(restarts);
        spent.push(used >= budget);
    }
    assert!(restarts_seen[0] >= 2, "{restarts_seen:?}");
    assert!(
        restarts_seen[1] >= 1 && spent[1],
        "{restarts_seen:?} {spent:?}"
    );
    assert_eq!(restarts_seen[2..], [1, 0], "{restarts_seen:?}");
}
