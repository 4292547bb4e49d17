//! Frequency weights W1, W2, W3 of the mixed-sensitivity problem (4). The paper does not give
//! them; these are ours, documented here and in `scenes/weights/default.ron`.
//!
//! Each weight is diagonal (one SISO weight per channel, v then omega) and first order:
//!
//! `W(s) = (h s + k a) / (s + a)`, with DC gain `k = dc_gain`, high-frequency gain
//! `h = hf_gain`, and the pole `a` placed so that `|W(j w_c)| = 1` at `w_c = crossover`:
//! `a = w_c sqrt((1 - h^2) / (k^2 - 1))` (MATLAB's `makeweight(k, w_c, h)`). The gain must cross 1,
//! so either `k > 1 > h` (a low-pass weight, for W1) or `k < 1 < h` (a high-pass weight, for W2,
//! W3). `Constant(c)` is a static weight.
//!
//! A weights file:
//!
//! ```text
//! Weights(
//!     w1: [Weight(dc_gain: 100.0, crossover: 9.0, hf_gain: 0.5), Weight(...)],
//!     w2: [Constant(0.02), Constant(0.02)],
//!     w3: [Weight(dc_gain: 0.1, crossover: 10.8, hf_gain: 10.0), Weight(...)],
//! )
//! ```
//!
//! The bandwidth targets (B_v, B_omega) the weights aim at are the crossovers of W1: where W1
//! falls through 0 dB the sensitivity may rise to 1, which for a well-damped loop is where the
//! complementary sensitivity T_e falls 3 dB.

use crate::linear::{append, LinearError, StateSpace};
use crate::robot::short;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Smallest admitted weight gain (dc_gain, hf_gain, constant).
///
/// The weighted cost gamma of problem (4) scales with the weights, and the H-infinity level-set
/// iteration forms `gamma^2 I - D^T D`: gains within [1e-8, 1e8] scale gamma by at most 1e8
/// either way, so gamma^2 stays far from overflow and underflow (weights of 1e300 make `tune`
/// fail with "no start stabilises"). The default weights use 0.01 to 100.
pub const MIN_GAIN: f64 = 1e-8;
/// Largest admitted weight gain (see [`MIN_GAIN`]).
pub const MAX_GAIN: f64 = 1e8;
/// Admitted range of a weight's crossover and of its pole `a`, rad/s: the plant's modes are
/// at most 1e9 rad/s (`model::conditioning::MAX_RATE`), and 1e-6 rad/s is a period of 72 days.
pub const FREQUENCY_RANGE: (f64, f64) = (1e-6, 1e9);

/// Bounds of a first-order weight: gains in [[`MIN_GAIN`], [`MAX_GAIN`]], crossover and pole
/// `a = w_c sqrt((1 - h^2)/(k^2 - 1))` in [`FREQUENCY_RANGE`].
fn bound_weight(k: f64, wc: f64, h: f64) -> Vec<(&'static str, String)> {
    let mut bad = Vec::new();
    for (field, v) in [("dc_gain", k), ("hf_gain", h)] {
        if !(MIN_GAIN..=MAX_GAIN).contains(&v) {
            bad.push((
                field,
                format!("must lie in [{MIN_GAIN:e}, {MAX_GAIN:e}], got {}", short(v)),
            ));
        }
    }
    let (lo, hi) = FREQUENCY_RANGE;
    if !(lo..=hi).contains(&wc) {
        bad.push((
            "crossover",
            format!("must lie in [{lo:e}, {hi:e}] rad/s, got {}", short(wc)),
        ));
    }
    let a = wc * ((1.0 - h * h) / (k * k - 1.0)).sqrt();
    if bad.is_empty() && a.is_finite() && !(lo..=hi).contains(&a) {
        bad.push((
            "dc_gain",
            format!(
                "the weight's pole a = w_c sqrt((1 - h^2)/(k^2 - 1)) = {} rad/s lies outside \
                 [{lo:e}, {hi:e}] rad/s (dc_gain or hf_gain too close to 1)",
                short(a)
            ),
        ));
    }
    bad
}

/// One SISO weight.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Weight {
    /// First-order weight through 0 dB at `crossover`.
    Weight {
        /// |W(0)|.
        dc_gain: f64,
        /// Frequency where |W| = 1, rad/s.
        crossover: f64,
        /// |W(j inf)|.
        hf_gain: f64,
    },
    /// A static gain.
    Constant(f64),
}

impl Weight {
    /// Problems with this weight as (field, reason); `field` is `dc_gain`, `crossover`,
    /// `hf_gain` or empty for a constant.
    pub fn validate(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        match *self {
            Weight::Constant(c) => {
                if !c.is_finite() || c <= 0.0 {
                    bad.push((
                        "",
                        format!("a constant weight must be finite and > 0, got {}", short(c)),
                    ));
                } else if !(MIN_GAIN..=MAX_GAIN).contains(&c) {
                    bad.push((
                        "",
                        format!(
                            "a constant weight must lie in [{MIN_GAIN:e}, {MAX_GAIN:e}], got {}",
                            short(c)
                        ),
                    ));
                }
            }
            Weight::Weight {
                dc_gain,
                crossover,
                hf_gain,
            } => {
                if !dc_gain.is_finite() || dc_gain <= 0.0 {
                    bad.push((
                        "dc_gain",
                        format!("must be finite and > 0, got {}", short(dc_gain)),
                    ));
                }
                if !hf_gain.is_finite() {
                    bad.push((
                        "hf_gain",
                        format!(
                            "must be finite, got {} (an unbounded high-frequency gain is an \
                             improper weight)",
                            short(hf_gain)
                        ),
                    ));
                } else if hf_gain <= 0.0 {
                    bad.push(("hf_gain", format!("must be > 0, got {}", short(hf_gain))));
                }
                if !crossover.is_finite() || crossover <= 0.0 {
                    bad.push((
                        "crossover",
                        format!(
                            "must be finite and > 0, got {} (a non-positive crossover puts the \
                             weight's pole on or right of the imaginary axis: an unstable \
                             weight)",
                            short(crossover)
                        ),
                    ));
                }
                if bad.is_empty() {
                    bad.extend(bound_weight(dc_gain, crossover, hf_gain));
                }
                if bad.is_empty() && (dc_gain - 1.0) * (1.0 - hf_gain) <= 0.0 {
                    bad.push((
                        "hf_gain",
                        format!(
                            "the gain must cross 1: need dc_gain > 1 > hf_gain or dc_gain < 1 < \
                             hf_gain, got dc_gain = {}, hf_gain = {}",
                            short(dc_gain),
                            short(hf_gain)
                        ),
                    ));
                }
            }
        }
        bad
    }

    /// The weight as a SISO state space (0 or 1 state). Call [`Weight::validate`] first.
    pub fn to_state_space(&self) -> Result<StateSpace, LinearError> {
        match *self {
            Weight::Constant(c) => StateSpace::static_gain(DMatrix::from_element(1, 1, c)),
            Weight::Weight {
                dc_gain: k,
                crossover: wc,
                hf_gain: h,
            } => {
                let a = wc * ((1.0 - h * h) / (k * k - 1.0)).sqrt();
                // W = h + a (k - h) / (s + a).
                StateSpace::new(
                    DMatrix::from_element(1, 1, -a),
                    DMatrix::from_element(1, 1, 1.0),
                    DMatrix::from_element(1, 1, a * (k - h)),
                    DMatrix::from_element(1, 1, h),
                )
            }
        }
    }

    /// |W(j w)|.
    pub fn gain(&self, w: f64) -> f64 {
        match self.to_state_space() {
            Ok(s) => s.freq_response(w)[(0, 0)].norm(),
            Err(_) => f64::NAN,
        }
    }
}

/// The three diagonal weights of problem (4), each `[v channel, omega channel]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// Performance weight on S_e and P S_c (first row of (4)); its crossovers are the
    /// bandwidth targets.
    pub w1: [Weight; 2],
    /// Control-effort weight on K S_e and T_c (second row).
    pub w2: [Weight; 2],
    /// Roll-off / robustness weight on T_e and P S_c (third row).
    pub w3: [Weight; 2],
}

impl Default for Weights {
    fn default() -> Self {
        Weights::DEFAULT
    }
}

impl Weights {
    /// The default weights (also in `scenes/weights/default.ron`):
    /// - W1 = makeweight(100, B, 0.5) per channel with B = 9 rad/s (v) and 19 rad/s (omega),
    ///   the paper's Table II bandwidths: |S_e| <= gamma/|W1| asks for a low-frequency error
    ///   below 1 %, |S_e| < 1 up to about B, and a sensitivity peak of at most 2 (6 dB).
    /// - W2 = makeweight(0.01, 300, 2): little penalty on the control action within the loop
    ///   bandwidth, rising above the roll-off band (limits noise-driven voltage).
    /// - W3 = makeweight(0.1, 1.2 B, 10): |T_e| must roll off from about 1.2 B, so that W1
    ///   (bandwidth at least about B) and W3 (at most about B) pin the bandwidth between them.
    ///   With W3 at 3 B instead, the omega bandwidth of P1 and P2 ran 45-60 % above the target
    ///   (nothing but the effort weight held it back).
    pub const DEFAULT: Weights = Weights {
        w1: [
            Weight::Weight {
                dc_gain: 100.0,
                crossover: 9.0,
                hf_gain: 0.5,
            },
            Weight::Weight {
                dc_gain: 100.0,
                crossover: 19.0,
                hf_gain: 0.5,
            },
        ],
        w2: [
            Weight::Weight {
                dc_gain: 0.01,
                crossover: 300.0,
                hf_gain: 2.0,
            },
            Weight::Weight {
                dc_gain: 0.01,
                crossover: 300.0,
                hf_gain: 2.0,
            },
        ],
        w3: [
            Weight::Weight {
                dc_gain: 0.1,
                crossover: 10.8,
                hf_gain: 10.0,
            },
            Weight::Weight {
                dc_gain: 0.1,
                crossover: 22.8,
                hf_gain: 10.0,
            },
        ],
    };

    /// The bandwidth targets (B_v, B_omega), rad/s: the crossovers of W1 (`None` if W1 of a
    /// channel is a constant).
    pub fn targets(&self) -> [Option<f64>; 2] {
        self.w1.map(|w| match w {
            Weight::Weight { crossover, .. } => Some(crossover),
            Weight::Constant(_) => None,
        })
    }

    /// Problems as (dotted field, reason), e.g. `("w1[0].crossover", ...)`.
    pub fn validate(&self) -> Vec<(String, String)> {
        let mut bad = Vec::new();
        for (name, ws) in [("w1", &self.w1), ("w2", &self.w2), ("w3", &self.w3)] {
            for (k, w) in ws.iter().enumerate() {
                for (field, reason) in w.validate() {
                    let f = if field.is_empty() {
                        format!("{name}[{k}]")
                    } else {
                        format!("{name}[{k}].{field}")
                    };
                    bad.push((f, reason));
                }
            }
        }
        bad
    }

    /// blkdiag(W1, W2, W3) as one 6x6 state space, outputs in the order of the rows of (4):
    /// (W1 v, W1 omega, W2 v, W2 omega, W3 v, W3 omega).
    pub fn to_state_space(&self) -> Result<StateSpace, LinearError> {
        let mut all = StateSpace::static_gain(DMatrix::zeros(0, 0))?;
        for w in self.w1.iter().chain(&self.w2).chain(&self.w3) {
            all = append(&all, &w.to_state_space()?)?;
        }
        Ok(all)
    }
}
