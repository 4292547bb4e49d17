//! What `tune` reports about its starts, on short budgets (a few seconds, unlike the full tunes of
//! tests/it/control/tune_hinf.rs), each expectation from the documented rules of `hinf_tuning`:
//! - the first start is at the given gains exactly, scored at them; the random starts follow it;
//! - a random start draws each log-parameter within ln(RANDOM_SPREAD) of the first start's, and
//!   the roll-off pole stays the first start's unless it is tuned;
//! - every start reports the gamma of the gains it reports (the objective is gamma itself), and
//!   ends no worse than it began (Nelder–Mead keeps its best vertex, and the start is a vertex);
//! - a start's evaluations are its draws plus the minimiser's: at least the n + 1 vertices of
//!   the first simplex, and at most the budget plus n + 1 (a Nelder–Mead pass checks the budget
//!   before an iteration, and one iteration evaluates at most n + 2 points: reflection,
//!   expansion or contraction, then a shrink of n vertices; the last pass starts with at least
//!   one evaluation left);
//! - the result is the best start (the earliest on a tie), or the first start's own gains when
//!   no start beats them; a plant no start stabilises is an error.

use diffdrive::control::hinf_tuning::{minimise, MAX_DRAWS, RANDOM_SPREAD};
use diffdrive::control::{tune, PiGains, TuneError, TuneOptions, TuningProblem, Weights};
use diffdrive::linear::StateSpace;

use crate::support::bundled;
use bundled::plant;

/// The log-distance of each tuned parameter (g1, z1, g2, z2, roll-off) from `b`'s.
fn log_distances(a: &PiGains, b: &PiGains) -> [f64; 5] {
    [
        (a.g1 / b.g1).ln().abs(),
        (a.z1 / b.z1).ln().abs(),
        (a.g2 / b.g2).ln().abs(),
        (a.z2 / b.z2).ln().abs(),
        (a.rolloff / b.rolloff).ln().abs(),
    ]
}

const BUDGET: usize = 24;

#[test]
fn tune_reports_every_start_and_keeps_the_best() {
    let p = plant("p2");
    let prob = TuningProblem::new(&p, &Weights::default()).unwrap();
    let opts = TuneOptions {
        random_starts: 2,
        seed: 7,
        tune_rolloff: false,
        max_evals_per_start: BUDGET,
    };
    let res = tune(&prob, &PiGains::D2, &opts).unwrap();
    assert_eq!(res.starts.len(), 3);
    let first = &res.starts[0];
    assert!(!first.random && res.starts[1..].iter().all(|s| s.random));
    assert_eq!(first.initial, PiGains::D2);
    // Scored at the given gains (or at exp(ln(gains)), the minimiser's first point, if that is
    // lower by rounding).
    let g0 = prob.gamma(&PiGains::D2);
    assert!(first.initial_gamma <= g0 && first.initial_gamma >= g0 * (1.0 - 1e-12));
    let n = 4;
    for (i, s) in res.starts.iter().enumerate() {
        assert_eq!(s.gamma, prob.gamma(&s.gains), "start {i}: reported gamma");
        assert!(s.gamma.is_finite(), "start {i}");
        if s.random {
            assert_eq!(s.initial_gamma, prob.gamma(&s.initial), "start {i}");
            assert!(s.gamma <= s.initial_gamma, "start {i}");
            let d = log_distances(&s.initial, &PiGains::D2);
            assert!(d[..4]
                .iter()
                .all(|&x| x <= RANDOM_SPREAD.ln() * (1.0 + 1e-12)));
            assert!(
                d[..4].iter().any(|&x| x > 0.0),
                "start {i} is not the first"
            );
            assert_eq!(s.initial.rolloff, PiGains::D2.rolloff, "start {i}");
        } else {
            assert!(s.gamma <= s.initial_gamma * (1.0 + 1e-12));
        }
        assert_eq!(
            s.gains.rolloff,
            PiGains::D2.rolloff,
            "start {i}: roll-off not tuned"
        );
        // The first start is one draw; a random one up to MAX_DRAWS.
        let draws = if s.random { 1..=MAX_DRAWS } else { 1..=1 };
        assert!(
            s.evaluations >= n + 1 + draws.start() && s.evaluations <= BUDGET + n + 1 + draws.end(),
            "start {i}: {} evaluations",
            s.evaluations
        );
    }
    // The first start is the minimiser run from the logarithms of D2's gains on gamma (as a
    // function of those logarithms, the roll-off held): the same point, value and evaluations
    // (plus its one draw).
    let d2 = PiGains::D2;
    let gains_of = |x: &[f64]| PiGains {
        g1: x[0].exp(),
        z1: x[1].exp(),
        g2: x[2].exp(),
        z2: x[3].exp(),
        rolloff: d2.rolloff,
    };
    let ln_d2 = [d2.g1.ln(), d2.z1.ln(), d2.g2.ln(), d2.z2.ln()];
    let (x, fx, used) = minimise(&mut |x: &[f64]| prob.gamma(&gains_of(x)), &ln_d2, BUDGET);
    assert_eq!(
        (first.gains, first.gamma, first.evaluations),
        (gains_of(&x), fx, used + 1)
    );
    // On this budget the first start improves on D2 (it is not the optimum of the weights).
    assert!(first.gamma < first.initial_gamma);
    // The result: the earliest start with the lowest gamma, here a random one (with seed 7 the
    // last start ends lowest, below the first start's end and its start).
    assert!(res.gamma < first.gamma && res.gamma < res.starts[1].gamma);
    let best = res
        .starts
        .iter()
        .min_by(|a, b| a.gamma.total_cmp(&b.gamma))
        .unwrap();
    assert_eq!((res.gains, res.gamma), (best.gains, best.gamma));
    // The random starts were drawn from the seed: the same seed repeats them, another does not.
    let again = tune(&prob, &PiGains::D2, &opts).unwrap();
    assert_eq!(again, res);
    let other = tune(&prob, &PiGains::D2, &TuneOptions { seed: 8, ..opts }).unwrap();
    assert_ne!(other.starts[1].initial, res.starts[1].initial);
    assert_eq!(other.starts[0], res.starts[0]);
}

#[test]
fn a_tuned_rolloff_is_drawn_and_moved_with_the_gains() {
    let p = plant("p2");
    let prob = TuningProblem::new(&p, &Weights::default()).unwrap();
    let opts = TuneOptions {
        random_starts: 1,
        seed: 5,
        tune_rolloff: true,
        max_evals_per_start: BUDGET,
    };
    let res = tune(&prob, &PiGains::D2, &opts).unwrap();
    let s = &res.starts[1];
    let d = log_distances(&s.initial, &PiGains::D2);
    assert!(d[4] > 0.0 && d[4] <= RANDOM_SPREAD.ln() * (1.0 + 1e-12));
    // Five parameters: at least the six vertices of the first simplex.
    assert!(s.evaluations > 6);
    for s in &res.starts {
        assert_eq!(s.gamma, prob.gamma(&s.gains));
    }
    // The first start's simplex steps the roll-off too, and every later trial point mixes all
    // five parameters: its end has a roll-off other than D2's (fixed, it stays D2's exactly: the
    // test above).
    assert_ne!(res.starts[0].gains.rolloff, PiGains::D2.rolloff);
}

/// The plant with its outputs negated: positive PI gains then feed back positively, and the
/// loop of every start (all gains positive) is unstable.
#[test]
fn a_plant_no_start_stabilises_is_an_error() {
    let p = plant("p2");
    let flipped = StateSpace::new(p.a.clone(), p.b.clone(), -&p.c, -&p.d).unwrap();
    let prob = TuningProblem::new(&flipped, &Weights::default()).unwrap();
    assert_eq!(prob.gamma(&PiGains::D2), f64::INFINITY);
    let opts = TuneOptions {
        random_starts: 2,
        seed: 1,
        tune_rolloff: false,
        max_evals_per_start: BUDGET,
    };
    assert_eq!(
        tune(&prob, &PiGains::D2, &opts),
        Err(TuneError::NoStabilisingStart)
    );
}
