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
