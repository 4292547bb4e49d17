//! Bisection of a bracket [a, b] on which a predicate flips once: false at `a`, true at `b`.
//!
//! Every step evaluates the predicate at the midpoint `0.5 * (a + b)` and moves the end on the
//! midpoint's side there, so the bracket keeps `flipped(a) == false` and `flipped(b) == true`
//! (assumed at the start, not checked). The stopping rule ([`Stop`]) is tested before each
//! step. The caller picks the point it reports from the returned bracket: its midpoint, or the
//! end on the side it needs (e.g. `b`, the first point known to have flipped).

/// When a bisection stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    /// After exactly this many halvings.
    Halvings(usize),
    /// When `b - a <= tol` (an absolute width, in the units of the bracket), or after `max`
    /// halvings.
    Width {
        /// The width at which it stops.
        tol: f64,
        /// Halvings at most.
        max: usize,
    },
    /// When `b - a <= rtol * max(|b|, 1e-300)` (a width relative to the right end), or after
    /// `max` halvings.
    RelativeWidth {
        /// The relative width at which it stops.
        rtol: f64,
        /// Halvings at most.
        max: usize,
    },
}

/// Smallest scale of [`Stop::RelativeWidth`], so that a bracket ending at 0 still stops.
const RELATIVE_FLOOR: f64 = 1e-300;

impl Stop {
    /// Whether the bracket `[a, b]` after `done` halvings is finished.
    fn done(&self, a: f64, b: f64, done: usize) -> bool {
        match *self {
            Stop::Halvings(n) => done >= n,
            Stop::Width { tol, max } => done >= max || b - a <= tol,
            Stop::RelativeWidth { rtol, max } => {
                done >= max || b - a <= rtol * b.abs().max(RELATIVE_FLOOR)
            }
        }
    }
}

/// The final bracket of a bisection: `flipped(a)` false, `flipped(b)` true.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracket {
    /// The end where the predicate has not flipped.
    pub a: f64,
    /// The end where it has.
    pub b: f64,
}

impl Bracket {
    /// The midpoint `0.5 * (a + b)`.
    pub fn mid(&self) -> f64 {
        0.5 * (self.a + self.b)
    }

    /// The width `b - a`.
    pub fn width(&self) -> f64 {
        self.b - self.a
    }
}

/// Bisects `[a, b]` (`a < b`) for the point where `flipped` turns from false (at `a`) to true
/// (at `b`), until `stop`. A midpoint where `flipped` is true becomes the new `b`, else the new
/// `a`.
pub fn bisect(a: f64, b: f64, stop: Stop, mut flipped: impl FnMut(f64) -> bool) -> Bracket {
    let (mut a, mut b) = (a, b);
    let mut done = 0;
    while !stop.done(a, b, done) {
        let mid = 0.5 * (a + b);
        if flipped(mid) {
            b = mid;
        } else {
            a = mid;
        }
        done += 1;
    }
    Bracket { a, b }
}

/// Bisects a sign change of `f` on `[a, b]`: a point has flipped when `f` there is positive
/// and `f(a)` is not, or the other way round (a zero counts as not positive).
pub fn bisect_sign_change(a: f64, b: f64, stop: Stop, mut f: impl FnMut(f64) -> f64) -> Bracket {
    let positive_at_a = f(a) > 0.0;
    bisect(a, b, stop, |x| (f(x) > 0.0) != positive_at_a)
}
