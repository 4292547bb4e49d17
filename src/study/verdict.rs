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
    /// Could not be checked (e.g. runs diverged).
    NotChecked,
}

impl Verdict {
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

    /// Combines several verdicts: all hold → holds, none hold → does not hold, else partly.
    pub fn combine(vs: &[Verdict]) -> Verdict {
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

    /// `holds`, `partly`, `does not hold`, `not checked`.
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Partly => "partly",
            Verdict::DoesNotHold => "does not hold",
            Verdict::NotChecked => "not checked",
        }
    }
}
