//! Counters and timings of the racing MPC.

/// Counters and timings.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MpcStats {
    /// Ticks.
    pub ticks: usize,
    /// QPs solved (including warm-up and re-initialisation solves).
    pub solves: usize,
    /// Solves whose status was not `Solved` (the shifted previous plan was used).
    pub qp_failures: usize,
    /// Ticks that restarted from a rollout because the previous tick's QP failed.
    pub reinitializations: usize,
    /// Solves spent on those ticks.
    pub reinit_solves: usize,
    /// Ticks whose accepted plan put a predicted axle centre beyond its inset border line
    /// (slack rho in use, by more than 1 mm).
    pub inset_crossings: usize,
    /// Inner discretisations computed.
    pub discretizations: usize,
    /// Inner discretisations re-used.
    pub discretization_reuses: usize,
    /// Wall time of the last tick (linearise, build, solve), s.
    pub last_tick_s: f64,
    /// Largest tick wall time, s.
    pub max_tick_s: f64,
    /// Sum of tick wall times, s.
    pub total_tick_s: f64,
    /// Total wall time spent linearising and picking track data, s.
    pub total_linearize_s: f64,
    /// Total wall time spent building and solving QPs, s.
    pub total_solve_s: f64,
    /// Clarabel iterations of the last solve.
    pub last_iterations: u32,
    /// Total Clarabel iterations.
    pub total_iterations: u64,
    /// Times the Clarabel solver was created (1 when in-place data updates work).
    pub solver_builds: usize,
    /// Slack of the last accepted plan (the largest, with one per stage), m.
    pub last_rho: f64,
    /// Accepted plans slower than `restart_below` everywhere (the next tick restarts).
    pub stall_restarts: usize,
    /// Ticks whose fallback was a braking plan ([`super::Recovery::Brake`]).
    pub braking_plans: usize,
}
