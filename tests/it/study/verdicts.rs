//! `Verdict::from_counts`, `combine` and `compare` for every count pattern: the expected verdict
//! of each case is the definition in the doc of `Verdict` (all parts hold -> holds, none ->
//! does not hold, some -> partly, no parts -> not checked, a missing part -> not measured).

use diffdrive::study::verdict::Verdict;
use Verdict::*;

/// The definition, written out independently of the code under test.
fn expected(passed: usize, total: usize) -> Verdict {
    match (passed, total) {
        (_, 0) => NotChecked,
        (0, _) => DoesNotHold,
        (p, t) if p == t => Holds,
        _ => Partly,
    }
}

#[test]
fn from_counts_every_pattern_up_to_six_parts() {
    for total in 0..=6 {
        for passed in 0..=total {
            assert_eq!(
                Verdict::from_counts(passed, total),
                expected(passed, total),
                "{passed} of {total}"
            );
        }
    }
    // A verdict that reports "partly" as "holds" fails here.
    assert_eq!(Verdict::from_counts(1, 2), Partly);
    assert_eq!(Verdict::from_counts(3, 4), Partly);
    assert_eq!(Verdict::from_counts(0, 3), DoesNotHold);
    assert_eq!(Verdict::from_counts(3, 3), Holds);
}

#[test]
fn combine_every_pattern_of_up_to_three_verdicts() {
    let all = [Holds, Partly, DoesNotHold, NotChecked, NotMeasured];
    let mut cases: Vec<Vec<Verdict>> = vec![vec![]];
    for n in 1..=3 {
        let mut idx = vec![0usize; n];
        loop {
            cases.push(idx.iter().map(|&i| all[i]).collect());
            let mut k = 0;
            while k < n {
                idx[k] += 1;
                if idx[k] < all.len() {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
            if k == n {
                break;
            }
        }
    }
    assert_eq!(cases.len(), 1 + 5 + 25 + 125);
    for vs in &cases {
        let checked: Vec<_> = vs.iter().filter(|v| **v != NotChecked).collect();
        let want = if vs.contains(&NotMeasured) {
            NotMeasured
        } else if checked.is_empty() {
            NotChecked
        } else if checked.iter().all(|v| **v == Holds) {
            Holds
        } else if checked.iter().all(|v| **v == DoesNotHold) {
            DoesNotHold
        } else {
            Partly
        };
        assert_eq!(Verdict::combine(vs), want, "{vs:?}");
    }
    // Spot checks written out by hand.
    assert_eq!(Verdict::combine(&[Holds, DoesNotHold]), Partly);
    assert_eq!(Verdict::combine(&[Holds, NotChecked]), Holds);
    assert_eq!(Verdict::combine(&[Partly, Partly]), Partly);
    assert_eq!(Verdict::combine(&[Holds, NotMeasured]), NotMeasured);
    assert_eq!(Verdict::combine(&[NotChecked, NotChecked]), NotChecked);
    assert_eq!(Verdict::combine(&[]), NotChecked);
}

#[test]
fn compare_holds_fails_and_nan() {
    let lt = |a: f64, b: f64| a < b;
    assert_eq!(Verdict::compare(1.0, 2.0, lt), Holds);
    assert_eq!(Verdict::compare(2.0, 1.0, lt), DoesNotHold);
    assert_eq!(Verdict::compare(1.0, 1.0, lt), DoesNotHold);
    assert_eq!(Verdict::compare(f64::NAN, 1.0, lt), NotMeasured);
    assert_eq!(Verdict::compare(1.0, f64::NAN, lt), NotMeasured);
    // Infinite values are measured values: compared, not "not measured".
    assert_eq!(Verdict::compare(1.0, f64::INFINITY, lt), Holds);
}

#[test]
fn labels_are_distinct_words() {
    let all = [Holds, Partly, DoesNotHold, NotChecked, NotMeasured];
    let labels: Vec<_> = all.iter().map(|v| v.label()).collect();
    assert_eq!(
        labels,
        [
            "holds",
            "partly",
            "does not hold",
            "not checked",
            "not measured"
        ]
    );
}
