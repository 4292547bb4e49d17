//! The bisection helper against closed forms: sqrt(2) as the root of x^2 - 2, a predicate
//! that flips at a known point, the tolerance rules and the halving cap.

use diffdrive::numeric::{bisect, bisect_sign_change, Bracket, Stop};

/// sqrt(2) as the root of x^2 - 2 on [1, 2]: the bracket holds it and is no wider than the
/// tolerance.
#[test]
fn the_root_of_x_squared_minus_two_is_sqrt_two() {
    let tol = 1e-12;
    let r = bisect_sign_change(1.0, 2.0, Stop::Width { tol, max: 200 }, |x| x * x - 2.0);
    assert!(r.width() <= tol, "{r:?}");
    assert!(r.a <= std::f64::consts::SQRT_2 && std::f64::consts::SQRT_2 <= r.b);
    assert!((r.mid() - std::f64::consts::SQRT_2).abs() <= tol);
}

/// A sign change from positive to negative is found the same way; 40 halvings of [0, 3] leave
/// a bracket of exactly 3 / 2^40 (every midpoint is a dyadic multiple of 3, never 1 itself).
#[test]
fn a_falling_sign_change_is_found() {
    let r = bisect_sign_change(0.0, 3.0, Stop::Halvings(40), |x| 1.0 - x);
    assert!(r.a < 1.0 && 1.0 < r.b, "{r:?}");
    assert_eq!(r.width(), 3.0 / 2f64.powi(40), "{r:?}");
}

/// A predicate that flips at 0.3 on [0, 1]: a stays below it, b at or above it, and the
/// relative rule stops at rtol of b.
#[test]
fn a_predicate_that_flips_at_a_known_point() {
    let flip = 0.3;
    let rtol = 1e-10;
    let r = bisect(0.0, 1.0, Stop::RelativeWidth { rtol, max: 200 }, |x| {
        x >= flip
    });
    assert!(r.a < flip && flip <= r.b, "{r:?}");
    assert!(r.width() <= rtol * r.b, "{r:?}");
    // One halving earlier the width was twice this, above the tolerance.
    assert!(2.0 * r.width() > rtol * r.b, "{r:?}");
}

/// The iteration cap ends the search however fine the tolerance, and `Halvings(n)` halves
/// exactly n times: the width is the start's over 2^n and the predicate ran n times.
#[test]
fn the_halving_count_caps_the_search() {
    let mut calls = 0;
    let r = bisect(0.0, 1.0, Stop::Width { tol: 0.0, max: 10 }, |x| {
        calls += 1;
        x > 0.7
    });
    assert_eq!(calls, 10);
    assert_eq!(r.width(), 1.0 / 1024.0);
    assert!(r.a <= 0.7 && 0.7 <= r.b);
    let mut calls = 0;
    let r = bisect(-2.0, 2.0, Stop::Halvings(5), |x| {
        calls += 1;
        x > 0.5
    });
    assert_eq!(calls, 5);
    assert_eq!(r, Bracket { a: 0.5, b: 0.625 });
}

/// A bracket already within the tolerance is returned without evaluating the predicate.
#[test]
fn a_bracket_within_the_tolerance_is_not_evaluated() {
    let r = bisect(1.0, 1.5, Stop::Width { tol: 0.5, max: 10 }, |_| {
        panic!("evaluated")
    });
    assert_eq!(r, Bracket { a: 1.0, b: 1.5 });
}

/// The relative width is measured against the right end: [0, 1] is within rtol 1 of its right
/// end 1, so the search stops at once (against the left end 0 it would run to its cap).
#[test]
fn the_relative_width_is_relative_to_the_right_end() {
    let stop = Stop::RelativeWidth { rtol: 1.0, max: 50 };
    let r = bisect(0.0, 1.0, stop, |_| panic!("evaluated"));
    assert_eq!(r, Bracket { a: 0.0, b: 1.0 });
}
