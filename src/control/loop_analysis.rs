//! Loop analysis of the inner (v, omega) loop at the output and input break points
//! (Section III, Table II): sensitivities S_e = (I + PK)^-1, T_e = PK (I + PK)^-1,
//! S_c = (I + KP)^-1, T_c = KP (I + KP)^-1, the control action K S_e and the input-disturbance
//! response P S_c; their H-infinity norms; closed-loop poles and internal stability; step and
//! bandwidth metrics of the two diagonal channels of T_e, (v_c -> v) and (omega_c -> omega).
//!
//! Every transfer comes from one interconnection (see [`closed_loop_system`]): the plant
//! `x_p' = A_p x_p + B_p (u + d)`, `y = C_p x_p`, the controller `x_k' = A_k x_k + B_k e`,
//! `u = C_k x_k + D_k e`, `e = r - y`, with exogenous inputs (r, d) (reference at the output,
//! disturbance at the plant input). Its state matrix is the closed-loop A of the whole loop, so
//! its eigenvalues decide internal stability (no hidden unstable mode can cancel).

use super::pi::PiGains;
use crate::linear::{
    bandwidth, default_step_time, hinf_norm, step_info, step_response, HinfNorm, LinearError,
    StateSpace, StepInfo,
};
use crate::model::LpvPlant;
use crate::robot::Robot;
use nalgebra::{Complex, DMatrix};

impl PiGains {
    /// K(s) = diag(g1 (s + z1)/s, g2 (s + z2)/s) * p/(s + p) as a continuous state space from
    /// the errors (e_v, e_omega) to the voltages (e_bar, delta_e): 2 inputs, 2 outputs, 4 states
    /// ordered (x1_v, x2_v, x1_omega, x2_omega), per channel x1' = e, x2' = p (g (e + z x1) - x2),
    /// u = x2 (the realisation of [`super::InnerClosedLoop`]).
    pub fn to_state_space(&self) -> StateSpace {
        let p = self.rolloff;
        let mut a = DMatrix::zeros(4, 4);
        let mut b = DMatrix::zeros(4, 2);
        let mut c = DMatrix::zeros(2, 4);
        for k in 0..2 {
            let (g, z) = self.channel(k);
            let (i1, i2) = (2 * k, 2 * k + 1);
            a[(i2, i1)] = p * g * z;
            a[(i2, i2)] = -p;
            b[(i1, k)] = 1.0;
            b[(i2, k)] = p * g;
            c[(k, i2)] = 1.0;
        }
        StateSpace {
            a,
            b,
            c,
            d: DMatrix::zeros(2, 2),
            dt: None,
        }
    }
}

/// The generalized closed loop of plant `p` (strictly proper, n_p states) and controller `k`
/// (n_k states), both square with the same size m: inputs `(r, d)` (2m), outputs
/// `(e, u, y, u + d)` (4m), states `(x_p, x_k)`.
///
/// With D_p = 0 (no algebraic loop):
/// `A = [[A_p - B_p D_k C_p, B_p C_k], [-B_k C_p, A_k]]`, `B = [[B_p D_k, B_p], [B_k, 0]]`.
///
/// Errors: dimension mismatch, a plant with feedthrough (D_p != 0), non-finite matrices.
pub fn closed_loop_system(p: &StateSpace, k: &StateSpace) -> Result<StateSpace, LinearError> {
    p.validate()?;
    k.validate()?;
    let m = p.ninputs();
    if p.noutputs() != m || k.ninputs() != m || k.noutputs() != m {
        return Err(LinearError::DimensionMismatch(format!(
            "closed_loop_system needs square P and K of the same size, got P {}x{}, K {}x{}",
            p.noutputs(),
            p.ninputs(),
            k.noutputs(),
            k.ninputs()
        )));
    }
    if p.d.iter().any(|&v| v != 0.0) {
        return Err(LinearError::InvalidArgument(
            "closed_loop_system needs a strictly proper plant (D_p = 0)".into(),
        ));
    }
    if p.dt.is_some() || k.dt.is_some() {
        return Err(LinearError::InvalidArgument(
            "closed_loop_system needs continuous-time systems".into(),
        ));
    }
    let (np, nk) = (p.nstates(), k.nstates());
    let n = np + nk;
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, 0), (np, np))
        .copy_from(&(&p.a - &p.b * &k.d * &p.c));
    a.view_mut((0, np), (np, nk)).copy_from(&(&p.b * &k.c));
    a.view_mut((np, 0), (nk, np)).copy_from(&(-(&k.b * &p.c)));
    a.view_mut((np, np), (nk, nk)).copy_from(&k.a);
    let mut b = DMatrix::zeros(n, 2 * m);
    b.view_mut((0, 0), (np, m)).copy_from(&(&p.b * &k.d));
    b.view_mut((0, m), (np, m)).copy_from(&p.b);
    b.view_mut((np, 0), (nk, m)).copy_from(&k.b);
    let mut c = DMatrix::zeros(4 * m, n);
    let mut d = DMatrix::zeros(4 * m, 2 * m);
    let eye = DMatrix::<f64>::identity(m, m);
    // e = r - C_p x_p
    c.view_mut((0, 0), (m, np)).copy_from(&(-&p.c));
    d.view_mut((0, 0), (m, m)).copy_from(&eye);
    // u = -D_k C_p x_p + C_k x_k + D_k r
    let u_xp = -(&k.d * &p.c);
    c.view_mut((m, 0), (m, np)).copy_from(&u_xp);
    c.view_mut((m, np), (m, nk)).copy_from(&k.c);
    d.view_mut((m, 0), (m, m)).copy_from(&k.d);
    // y = C_p x_p
    c.view_mut((2 * m, 0), (m, np)).copy_from(&p.c);
    // u + d
    c.view_mut((3 * m, 0), (m, np)).copy_from(&u_xp);
    c.view_mut((3 * m, np), (m, nk)).copy_from(&k.c);
    d.view_mut((3 * m, 0), (m, m)).copy_from(&k.d);
    d.view_mut((3 * m, m), (m, m)).copy_from(&eye);
    StateSpace::new(a, b, c, d)
}

/// The six closed-loop transfers of the loop, each a state space on the full closed-loop state.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopTransfers {
    /// The generalized closed loop `(r, d) -> (e, u, y, u + d)` of [`closed_loop_system`].
    pub generalized: StateSpace,
    /// S_e = (I + PK)^-1: r -> e.
    pub s_e: StateSpace,
    /// T_e = PK (I + PK)^-1: r -> y, the inner loop (v_c, omega_c) -> (v, omega).
    pub t_e: StateSpace,
    /// S_c = (I + KP)^-1: d -> u + d.
    pub s_c: StateSpace,
    /// T_c = KP (I + KP)^-1: d -> -u.
    pub t_c: StateSpace,
    /// K S_e: r -> u.
    pub ks_e: StateSpace,
    /// P S_c: d -> y.
    pub ps_c: StateSpace,
}

/// `-s`. (Applied to `d -> u`, whose D is always zero here: u has no direct path from d when
/// D_p = 0, which [`closed_loop_system`] requires; negating D is kept for the general
/// case.)
fn negated(mut s: StateSpace) -> StateSpace {
    s.c = -s.c;
    s.d = -s.d;
    s
}

impl LoopTransfers {
    /// The transfers of plant `p` under controller `k` (see [`closed_loop_system`]).
    pub fn new(p: &StateSpace, k: &StateSpace) -> Result<LoopTransfers, LinearError> {
        let g = closed_loop_system(p, k)?;
        let m = p.ninputs();
        let idx = |blk: usize| (blk * m..(blk + 1) * m).collect::<Vec<_>>();
        let (r, d) = (idx(0), idx(1));
        let (e, u, y, ud) = (idx(0), idx(1), idx(2), idx(3));
        Ok(LoopTransfers {
            s_e: g.subsystem(&e, &r)?,
            t_e: g.subsystem(&y, &r)?,
            s_c: g.subsystem(&ud, &d)?,
            t_c: negated(g.subsystem(&u, &d)?),
            ks_e: g.subsystem(&u, &r)?,
            ps_c: g.subsystem(&y, &d)?,
            generalized: g,
        })
    }

    /// The closed-loop poles (eigenvalues of the full interconnection's A), sorted.
    pub fn poles(&self) -> Vec<Complex<f64>> {
        self.generalized.poles()
    }

    /// Internal stability: every pole of the full interconnection in the open left half-plane.
    pub fn is_stable(&self) -> bool {
        self.generalized.is_stable()
    }
}

/// A peak gain in absolute value and dB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// sup_w sigma_max (absolute; `inf` when the loop is unstable).
    pub gain: f64,
    /// 20 log10(gain).
    pub db: f64,
    /// Frequency of the peak, rad/s (NaN when unstable).
    pub omega: f64,
}

impl Peak {
    fn from_norm(n: Result<HinfNorm, LinearError>) -> Peak {
        match n {
            Ok(h) => Peak {
                gain: h.gamma,
                db: 20.0 * h.gamma.log10(),
                omega: h.omega,
            },
            Err(_) => Peak {
                gain: f64::INFINITY,
                db: f64::INFINITY,
                omega: f64::NAN,
            },
        }
    }
}

/// H-infinity norms of the six transfers (the first row of Table II).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peaks {
    /// ||S_e||_inf.
    pub s_e: Peak,
    /// ||T_e||_inf.
    pub t_e: Peak,
    /// ||S_c||_inf.
    pub s_c: Peak,
    /// ||T_c||_inf.
    pub t_c: Peak,
    /// ||K S_e||_inf.
    pub ks_e: Peak,
    /// ||P S_c||_inf.
    pub ps_c: Peak,
}

impl Peaks {
    /// The peaks as (name, peak), in Table II's order.
    pub fn named(&self) -> [(&'static str, Peak); 6] {
        [
            ("S_e", self.s_e),
            ("S_c", self.s_c),
            ("T_e", self.t_e),
            ("T_c", self.t_c),
            ("KS_e", self.ks_e),
            ("PS_c", self.ps_c),
        ]
    }
}

/// Step and bandwidth metrics of one diagonal channel of T_e.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelMetrics {
    /// python-control conventions (10-90 % rise, 2 % settling), y_final = the DC gain.
    pub step: StepInfo,
    /// -3 dB bandwidth below the DC gain, rad/s (`None` if it never drops 3 dB).
    pub bandwidth: Option<f64>,
}

/// Sample step of the step responses used for the metrics, s (0.1 ms: the paper's shortest
/// rise time is 51 ms).
pub const STEP_DT: f64 = 1e-4;

/// Everything Table II reports, for one plant and controller.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopAnalysis {
    /// The controller gains.
    pub gains: PiGains,
    /// The transfers.
    pub transfers: LoopTransfers,
    /// Internal stability of the full interconnection.
    pub stable: bool,
    /// Closed-loop poles (sorted by real part).
    pub poles: Vec<Complex<f64>>,
    /// Peak gains (all infinite when unstable).
    pub peaks: Peaks,
    /// Metrics of (v_c -> v) and (omega_c -> omega); `None` when unstable.
    pub channels: Option<[ChannelMetrics; 2]>,
    /// Horizon of the step responses, s.
    pub step_horizon: f64,
}

/// Horizon for the step responses of a stable T_e: the toolkit's `7 / min |Re p|`, clamped to
/// [1, 30] s.
pub fn step_horizon(t_e: &StateSpace) -> f64 {
    default_step_time(t_e).clamp(1.0, 30.0)
}

impl LoopAnalysis {
    /// Analyses plant `p` (2x2, strictly proper) under `gains`.
    pub fn new(p: &StateSpace, gains: &PiGains) -> Result<LoopAnalysis, LinearError> {
        let transfers = LoopTransfers::new(p, &gains.to_state_space())?;
        let stable = transfers.is_stable();
        let poles = transfers.poles();
        let peak = |s: &StateSpace| {
            if stable {
                Peak::from_norm(hinf_norm(s))
            } else {
                Peak::from_norm(Err(LinearError::Unstable("closed loop".into())))
            }
        };
        let peaks = Peaks {
            s_e: peak(&transfers.s_e),
            t_e: peak(&transfers.t_e),
            s_c: peak(&transfers.s_c),
            t_c: peak(&transfers.t_c),
            ks_e: peak(&transfers.ks_e),
            ps_c: peak(&transfers.ps_c),
        };
        let step_horizon = step_horizon(&transfers.t_e);
        let channels = if stable {
            let resp = step_response(&transfers.t_e, step_horizon, STEP_DT)?;
            let dc = transfers.t_e.dc_gain()?;
            let mut out = Vec::with_capacity(2);
            for k in 0..2 {
                let siso = transfers.t_e.subsystem(&[k], &[k])?;
                out.push(ChannelMetrics {
                    step: step_info(&resp.t, &resp.y[k][k], Some(dc[(k, k)])),
                    bandwidth: bandwidth(&siso, -3.0)?,
                });
            }
            Some([out[0], out[1]])
        } else {
            None
        };
        Ok(LoopAnalysis {
            gains: *gains,
            transfers,
            stable,
            poles,
            peaks,
            channels,
            step_horizon,
        })
    }

    /// Analyses `robot` (with its own `cg_offset`) linearised at (v_eq, omega_eq) under `gains`.
    pub fn for_robot(
        robot: &Robot,
        v_eq: f64,
        omega_eq: f64,
        gains: &PiGains,
    ) -> Result<LoopAnalysis, LinearError> {
        LoopAnalysis::new(
            &LpvPlant::new(robot, v_eq, omega_eq).to_state_space(),
            gains,
        )
    }
}

/// The paper's Table II for one design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperTable2 {
    /// Design name.
    pub design: &'static str,
    /// Peak |S_e|, |S_c|, |T_e|, |T_c| (absolute).
    pub s_e: f64,
    /// Peak |S_c|.
    pub s_c: f64,
    /// Peak |T_e|.
    pub t_e: f64,
    /// Peak |T_c|.
    pub t_c: f64,
    /// Peak K S_e as printed (26.49 / 26.51: read as dB).
    pub ks_e_db: f64,
    /// Peak P S_c as printed (-21.96 / -17.74: negative, so dB).
    pub ps_c_db: f64,
    /// Settling time of v, s.
    pub v_ts: f64,
    /// Settling time of omega, s.
    pub omega_ts: f64,
    /// Rise time of v, s.
    pub v_tr: f64,
    /// Rise time of omega, s.
    pub omega_tr: f64,
    /// Bandwidth of v, rad/s.
    pub b_v: f64,
    /// Bandwidth of omega, rad/s.
    pub b_omega: f64,
    /// Overshoot of v, % (from the text).
    pub v_overshoot: f64,
    /// Overshoot of omega, % (from the text).
    pub omega_overshoot: f64,
}

impl PaperTable2 {
    /// D-I on P1 (Table II and the text below it).
    pub const D1: PaperTable2 = PaperTable2 {
        design: "D-I",
        s_e: 1.65,
        s_c: 1.65,
        t_e: 1.47,
        t_c: 1.49,
        ks_e_db: 26.49,
        ps_c_db: -21.96,
        v_ts: 0.87,
        omega_ts: 0.18,
        v_tr: 0.16,
        omega_tr: 0.051,
        b_v: 9.02,
        b_omega: 18.26,
        v_overshoot: 16.97,
        omega_overshoot: 4.19,
    };
    /// D-II on P2.
    pub const D2: PaperTable2 = PaperTable2 {
        design: "D-II",
        s_e: 1.68,
        s_c: 1.66,
        t_e: 2.01,
        t_c: 1.65,
        ks_e_db: 26.51,
        ps_c_db: -17.74,
        v_ts: 0.87,
        omega_ts: 0.65,
        v_tr: 0.16,
        omega_tr: 0.053,
        b_v: 9.05,
        b_omega: 19.05,
        v_overshoot: 16.97,
        omega_overshoot: 17.0,
    };
}
