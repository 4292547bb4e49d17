//! The Pareto front of a set of cases over named objectives.

use super::results::CaseResult;
use super::spec::Objective;

/// The objectives' costs of a case (to minimise), `None` if any is not finite.
pub fn costs(r: &CaseResult, objectives: &[Objective]) -> Option<Vec<f64>> {
    let c: Vec<f64> = objectives
        .iter()
        .map(|o| o.cost(r.value(o.key())))
        .collect();
    c.iter().all(|v| v.is_finite()).then_some(c)
}

/// Whether cost vector `a` dominates `b`: no worse in every objective, better in one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// For each case, whether it is on the front: its objectives are all finite and no other case
/// with finite objectives dominates it.
pub fn front(results: &[CaseResult], objectives: &[Objective]) -> Vec<bool> {
    let c: Vec<Option<Vec<f64>>> = results.iter().map(|r| costs(r, objectives)).collect();
    c.iter()
        .map(|ci| match ci {
            None => false,
            Some(a) => !c.iter().flatten().any(|b| dominates(b, a)),
        })
        .collect()
}

/// [`front`] within each plant: a case is on the front when no case of its own plant dominates
/// it (runs on different plants are not alternatives to each other).
pub fn front_by_plant(results: &[CaseResult], objectives: &[Objective]) -> Vec<bool> {
    let mut on = vec![false; results.len()];
    let mut plants: Vec<&str> = results.iter().map(|r| r.plant.as_str()).collect();
    plants.sort_unstable();
    plants.dedup();
    for p in plants {
        let idx: Vec<usize> = (0..results.len())
            .filter(|&i| results[i].plant == p)
            .collect();
        let sub: Vec<CaseResult> = idx.iter().map(|&i| results[i].clone()).collect();
        for (&i, f) in idx.iter().zip(front(&sub, objectives)) {
            on[i] = f;
        }
    }
    on
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominance_is_strict_and_ties_are_not_dominated() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[0.0, 3.0], &[1.0, 2.0]));
    }
}
