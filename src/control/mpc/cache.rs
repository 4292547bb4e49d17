//! What the racing MPC carries from one tick to the next (OpEn's cache): the accepted plan,
//! the inner discretisations per horizon step, the nearest-centre-line hints and the last
//! command.

use super::model::{DiscreteInner, InnerDiscretizer};
use super::qp::Plan;
use super::stats::MpcStats;
use nalgebra::Vector2;

/// One step's inner discretisation and the (v, omega) it was computed at.
pub type CachedInner = Option<(f64, f64, DiscreteInner)>;

/// The state the MPC keeps between ticks.
#[derive(Clone, Debug)]
pub struct MpcCache {
    /// The last accepted (or fallback) plan.
    pub plan: Option<Plan>,
    /// Per step: the discretisation used on the last tick.
    pub inner: Vec<CachedInner>,
    /// Per step: the discretisation being used on this tick.
    pub inner_next: Vec<CachedInner>,
    /// Per step: the centre-line index found on the last tick.
    pub hints: Vec<Option<usize>>,
    /// The last command sent.
    pub last_command: Vector2<f64>,
    /// The next tick restarts from a rollout (the last QP failed).
    pub reinit: bool,
}

impl MpcCache {
    /// An empty cache for horizon `h`.
    pub fn new(h: usize) -> MpcCache {
        MpcCache {
            plan: None,
            inner: vec![None; h],
            inner_next: vec![None; h],
            hints: vec![None; h],
            last_command: Vector2::zeros(),
            reinit: false,
        }
    }

    /// The discretisation of step `k` at (v, omega): the one cached at `source` when (v, omega)
    /// is within `tol` of where it was computed, else a new one from `disc`.
    #[allow(clippy::too_many_arguments)]
    pub fn discretization(
        &mut self,
        disc: &dyn InnerDiscretizer,
        dt: f64,
        tol: (f64, f64),
        k: usize,
        source: Option<usize>,
        v: f64,
        w: f64,
        stats: &mut MpcStats,
    ) -> DiscreteInner {
        if let Some(Some((cv, cw, d))) = source.map(|s| self.inner[s]) {
            if (cv - v).abs() <= tol.0 && (cw - w).abs() <= tol.1 {
                stats.discretization_reuses += 1;
                self.inner_next[k] = Some((cv, cw, d));
                return d;
            }
        }
        let d = disc.discrete(v, w, dt);
        stats.discretizations += 1;
        self.inner_next[k] = Some((v, w, d));
        d
    }

    /// The discretisations of this tick become last tick's.
    pub fn commit_inner(&mut self) {
        std::mem::swap(&mut self.inner, &mut self.inner_next);
    }
}

#[cfg(test)]
mod tests {
    //! The reuse rule against a discretiser that stamps (v, omega, dt) into its E_d, so the
    //! test sees which linearisation point each returned discretisation belongs to.
    use super::*;
    use nalgebra::{SMatrix, SVector};

    struct Stamp;

    impl InnerDiscretizer for Stamp {
        fn discrete(&self, v: f64, omega: f64, dt: f64) -> DiscreteInner {
            let mut e = SVector::<f64, 8>::zeros();
            e[0] = v;
            e[1] = omega;
            e[2] = dt;
            DiscreteInner {
                a: SMatrix::identity(),
                b: SMatrix::zeros(),
                e,
            }
        }
    }

    /// Step 0 is computed at (1.0, 0.5); the next tick asks for step 1 from source 0. Within
    /// the tolerance (0.01, 0.02) on both |dv| and |domega| (to either side) it gets the cached
    /// discretisation, computed at (1.0, 0.5), and counts a reuse; a step past either
    /// tolerance, either side, or no source, recomputes at the new point.
    #[test]
    fn reuses_within_the_tolerance_only() {
        let tol = (0.01, 0.02);
        let dt = 0.05;
        let reused = |v: f64, w: f64, source: Option<usize>| -> (bool, DiscreteInner) {
            let mut cache = MpcCache::new(2);
            let mut stats = MpcStats::default();
            cache.discretization(&Stamp, dt, tol, 0, None, 1.0, 0.5, &mut stats);
            cache.commit_inner();
            let d = cache.discretization(&Stamp, dt, tol, 1, source, v, w, &mut stats);
            assert_eq!(stats.discretizations + stats.discretization_reuses, 2);
            assert_eq!(cache.inner_next[1].map(|(_, _, x)| x), Some(d));
            (stats.discretization_reuses == 1, d)
        };
        for (v, w) in [(1.0, 0.5), (1.009, 0.5), (0.991, 0.519), (1.0, 0.481)] {
            let (hit, d) = reused(v, w, Some(0));
            assert!(hit, "({v}, {w})");
            assert_eq!((d.e[0], d.e[1], d.e[2]), (1.0, 0.5, dt));
        }
        for (v, w) in [(1.011, 0.5), (0.989, 0.5), (1.0, 0.521), (1.0, 0.479)] {
            let (hit, d) = reused(v, w, Some(0));
            assert!(!hit, "({v}, {w})");
            assert_eq!((d.e[0], d.e[1], d.e[2]), (v, w, dt));
        }
        // No source, or a source step with nothing cached.
        for source in [None, Some(1)] {
            let (hit, d) = reused(1.0, 0.5, source);
            assert!(!hit, "{source:?}");
            assert_eq!((d.e[0], d.e[1]), (1.0, 0.5));
        }
    }
}
