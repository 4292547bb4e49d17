//! Verdicts on the paper's claims: holds, partly holds, does not hold.

use serde::Serialize;

/// A verdict on a claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every part of the claim holds.
    Holds,
    /// Some parts hold, some do not.
    Partly,
    /// No part holds.
    DoesNotHold,
    /// Not a question for this plant (a property of the linear model, say).
    NotChecked,
    /// A question for this plant, but the data to answer it is missing: a run it needs did not
    /// complete, or a value is not finite. The reasons say which.
    NotMeasured,
}

impl Verdict {
    /// A comparison `holds` of two measured values, or not measured when either is NaN.
    pub fn compare(a: f64, b: f64, holds: impl Fn(f64, f64) -> bool) -> Verdict {
        if a.is_nan() || b.is_nan() {
            Verdict::NotMeasured
        } else if holds(a, b) {
            Verdict::Holds
        } else {
            Verdict::DoesNotHold
        }
    }

    /// From the number of sub-checks that passed out of `total`.
    pub fn from_counts(passed: usize, total: usize) -> Verdict {
        if total == 0 {
            Verdict::NotChecked
        } else if passed == total {
            Verdict::Holds
        } else if passed == 0 {
            Verdict::DoesNotHold
        } else {
            Verdict::Partly
        }
    }

    /// Combines several verdicts: any part not measured → not measured (a claim is not judged
    /// on part of its evidence); of the checked parts, all hold → holds, none hold → does not
    /// hold, else partly.
    pub fn combine(vs: &[Verdict]) -> Verdict {
        if vs.contains(&Verdict::NotMeasured) {
            return Verdict::NotMeasured;
        }
        let checked: Vec<_> = vs.iter().filter(|v| **v != Verdict::NotChecked).collect();
        if checked.is_empty() {
            return Verdict::NotChecked;
        }
        if checked.iter().all(|v| **v == Verdict::Holds) {
            Verdict::Holds
        } else if checked.iter().all(|v| **v == Verdict::DoesNotHold) {
            Verdict::DoesNotHold
        } else {
            Verdict::Partly
        }
    }

    /// `holds`, `partly`, `does not hold`, `not checked`, `not measured`.
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Partly => "partly",
            Verdict::DoesNotHold => "does not hold",
            Verdict::NotChecked => "not checked",
            Verdict::NotMeasured => "not measured",
        }
    }
}
