//! The inner-loop analysis as JSON: the object `inner --out` writes (`inner.json`), the one
//! `inner --json` prints and the one `tune --json` prints. Serialised through
//! `serde_json::Value`, so their keys come out sorted; the fields are listed in that order.
//! Non-finite numbers come out as `null`.

use crate::control::{Discretization, InnerMargins, LoopAnalysis, PiGains, TuneResult};
use crate::linear::{DelayMargin, Margins};
use serde::Serialize;
use std::collections::BTreeMap;

/// A closed-loop pole, 1/s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PoleJson {
    /// Imaginary part, 1/s.
    pub im: f64,
    /// Real part, 1/s.
    pub re: f64,
}

/// Step and bandwidth metrics of one diagonal channel of T_e.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ChannelJson {
    /// -3 dB bandwidth, rad/s (`null` if it never drops 3 dB).
    pub bandwidth: Option<f64>,
    /// Overshoot, % of the final value (0 if none).
    pub overshoot: f64,
    /// Peak absolute value of the unit step response.
    pub peak: f64,
    /// Time of the first peak, s.
    pub peak_time: f64,
    /// 10-90 % rise time, s.
    pub rise_time: f64,
    /// 2 % settling time, s.
    pub settling_time: f64,
}

/// The two channels (`null` each when the loop is unstable and has no step metrics).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ChannelsJson {
    /// The omega channel.
    pub omega: Option<ChannelJson>,
    /// The v channel.
    pub v: Option<ChannelJson>,
}

/// What every inner-loop object holds: stability, poles, channel metrics and the peaks of the
/// six closed-loop transfers (by name: `S_e`, `T_e`, ...).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoopJson {
    /// Step and bandwidth metrics per channel.
    pub channels: ChannelsJson,
    /// Closed-loop poles.
    pub closed_loop_poles: Vec<PoleJson>,
    /// Frequency of each peak, rad/s.
    pub peak_frequencies: BTreeMap<&'static str, f64>,
    /// Each peak gain: the largest singular value over frequency (units per transfer in
    /// `docs/json-units.md`).
    pub peaks: BTreeMap<&'static str, f64>,
    /// Each peak gain, dB.
    pub peaks_db: BTreeMap<&'static str, f64>,
    /// Whether the closed loop is stable.
    pub stable: bool,
}

impl LoopJson {
    /// The JSON of analysis `a`.
    pub fn new(a: &LoopAnalysis) -> Self {
        let channel = |k: usize| {
            a.channels.as_ref().map(|ch| ChannelJson {
                bandwidth: ch[k].bandwidth,
                overshoot: ch[k].step.overshoot,
                peak: ch[k].step.peak,
                peak_time: ch[k].step.peak_time,
                rise_time: ch[k].step.rise_time,
                settling_time: ch[k].step.settling_time,
            })
        };
        let named = a.peaks.named();
        LoopJson {
            channels: ChannelsJson {
                omega: channel(1),
                v: channel(0),
            },
            closed_loop_poles: a
                .poles
                .iter()
                .map(|p| PoleJson { im: p.im, re: p.re })
                .collect(),
            peak_frequencies: named.iter().map(|(n, p)| (*n, p.omega)).collect(),
            peaks: named.iter().map(|(n, p)| (*n, p.gain)).collect(),
            peaks_db: named.iter().map(|(n, p)| (*n, p.db)).collect(),
            stable: a.stable,
        }
    }
}

/// The analysis with its gains: the `inner.json` file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AnalysisJson {
    /// The analysis.
    #[serde(flatten)]
    pub analysis: LoopJson,
    /// The controller gains (g1 in V per (m/s), g2 in V per (rad/s), z1, z2 and rolloff in
    /// rad/s).
    pub gains: PiGains,
}

impl AnalysisJson {
    /// The JSON of analysis `a`.
    pub fn new(a: &LoopAnalysis) -> Self {
        AnalysisJson {
            analysis: LoopJson::new(a),
            gains: a.gains,
        }
    }
}

/// The operating point the plant was linearised at.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OperatingPoint {
    /// Angular speed, rad/s.
    pub omega: f64,
    /// Forward speed, m/s.
    pub v: f64,
}

/// Which robot at which operating point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoopContext {
    /// c.g. offset d of the robot, m.
    pub cg_offset: f64,
    /// The operating point.
    pub operating_point: OperatingPoint,
    /// The robot file, as given.
    pub robot: String,
}

/// Loop-at-a-time margins of one plant-input channel of the sampled loop: the loop broken in
/// that channel with the other closed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ChannelMarginJson {
    /// `v` (the input e_bar, driven by the v controller) or `omega` (delta_e).
    pub channel: &'static str,
    /// Gain-crossover frequency of `phase_margin_deg`, rad/s (`null`: no gain crossover).
    pub crossover_rad_s: f64,
    /// Gain margin, dB (`null`: the phase never crosses -180 degrees below Nyquist).
    pub gain_margin_db: f64,
    /// Phase-crossover frequency of `gain_margin_db`, rad/s (`null`: none).
    pub phase_crossover_rad_s: f64,
    /// Phase margin, degrees in (-180, 180] (`null`: no gain crossover).
    pub phase_margin_deg: f64,
}

impl ChannelMarginJson {
    fn new(channel: &'static str, m: &Margins) -> Self {
        ChannelMarginJson {
            channel,
            crossover_rad_s: m.gain_crossover,
            gain_margin_db: 20.0 * m.gain_margin.log10(),
            phase_crossover_rad_s: m.phase_crossover,
            phase_margin_deg: m.phase_margin,
        }
    }
}

/// `finite` (a margin), `infinite` (stable, and no characteristic locus reaches unit gain: no
/// common delay destabilises the loop) or `unstable` (the loop is unstable without delay).
fn margin_status(m: &DelayMargin) -> &'static str {
    match (m.stable, m.critical) {
        (false, _) => "unstable",
        (true, None) => "infinite",
        (true, Some(_)) => "finite",
    }
}

/// The inner loop's margins at the plant inputs (see [`InnerMargins`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MarginsJson {
    /// Loop-at-a-time margins of the sampled loop, `v` then `omega`.
    pub channel_margins: Vec<ChannelMarginJson>,
    /// Delay margin of the continuous-time loop K(s) P(s), s (`null` as `delay_margin_s`).
    pub delay_margin_continuous_s: Option<f64>,
    /// `delay_margin_status` of the continuous-time loop.
    pub delay_margin_continuous_status: &'static str,
    /// Frequency of the locus crossing that sets `delay_margin_s`, rad/s.
    pub delay_margin_crossover_rad_s: Option<f64>,
    /// Phase margin of that crossing (the turn that puts the locus on -1), degrees.
    pub delay_margin_phase_deg: Option<f64>,
    /// The smallest common delay of both voltages that destabilises the sampled loop, s
    /// (`null` when `delay_margin_status` is not `finite`).
    pub delay_margin_s: Option<f64>,
    /// `finite`, `infinite` (no locus reaches unit gain below Nyquist: no delay destabilises
    /// the loop) or `unstable` (unstable without delay: no margin).
    pub delay_margin_status: &'static str,
    /// The delay the sampling adds by itself, the zero-order hold's T/2, s (the continuous
    /// loop's margin exceeds the sampled one's by about this).
    pub discretization_delay_s: f64,
    /// Inner-loop rate of the sampled loop, Hz.
    pub inner_rate_hz: f64,
    /// The controller's discretisation (`tustin` or `zoh`).
    pub inner_discretization: &'static str,
}

impl MarginsJson {
    /// The JSON of margins `m`.
    pub fn new(m: &InnerMargins) -> Self {
        let crit = m.discrete.critical;
        MarginsJson {
            channel_margins: ["v", "omega"]
                .iter()
                .zip(&m.channels)
                .map(|(name, c)| ChannelMarginJson::new(name, c))
                .collect(),
            delay_margin_continuous_s: m.continuous.delay(),
            delay_margin_continuous_status: margin_status(&m.continuous),
            delay_margin_crossover_rad_s: crit.map(|c| c.omega),
            delay_margin_phase_deg: crit.map(|c| c.phase_margin.to_degrees()),
            delay_margin_s: m.discrete.delay(),
            delay_margin_status: margin_status(&m.discrete),
            discretization_delay_s: m.discretization_delay(),
            inner_rate_hz: m.rate_hz,
            inner_discretization: match m.method {
                Discretization::Tustin => "tustin",
                Discretization::Zoh => "zoh",
            },
        }
    }
}

/// The `inner --json` object.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InnerJson {
    /// The analysis and gains.
    #[serde(flatten)]
    pub analysis: AnalysisJson,
    /// Robot and operating point.
    #[serde(flatten)]
    pub context: LoopContext,
    /// The margins at the plant inputs.
    #[serde(flatten)]
    pub margins: MarginsJson,
    /// The files written (`--out`), empty without it.
    pub files: Vec<String>,
}

/// One start of the tuning.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StartJson {
    /// gamma evaluations spent.
    pub evaluations: usize,
    /// Tuned gains [g1, z1, g2, z2] (V per (m/s), rad/s, V per (rad/s), rad/s).
    pub gains: [f64; 4],
    /// Tuned H-infinity cost gamma (dimensionless).
    pub gamma: f64,
    /// Starting gains [g1, z1, g2, z2].
    pub initial: [f64; 4],
    /// gamma at the start (`null` if no stabilising random draw was found).
    pub initial_gamma: f64,
    /// Starting roll-off pole, rad/s.
    pub initial_rolloff: f64,
    /// True for a seeded random start.
    pub random: bool,
    /// Tuned roll-off pole, rad/s.
    pub rolloff: f64,
}

/// The bandwidth targets of the tuning, rad/s (`null`: none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TargetsJson {
    /// Target of the omega channel.
    pub omega: Option<f64>,
    /// Target of the v channel.
    pub v: Option<f64>,
}

/// The `tune --json` object: the analysis of the tuned loop and the tuning record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TuneJson {
    /// The analysis of the tuned loop.
    #[serde(flatten)]
    pub analysis: LoopJson,
    /// Robot and operating point.
    #[serde(flatten)]
    pub context: LoopContext,
    /// Tuned gains [g1, z1, g2, z2].
    pub gains: [f64; 4],
    /// Tuned gamma.
    pub gamma: f64,
    /// Tuned roll-off pole, rad/s.
    pub rolloff: f64,
    /// Wall-clock time of the tuning, s.
    pub seconds: f64,
    /// Seed of the random starts.
    pub seed: u64,
    /// Every start.
    pub starts: Vec<StartJson>,
    /// The bandwidth targets.
    pub targets: TargetsJson,
}

/// The gains as [g1, z1, g2, z2].
fn gain_array(g: &PiGains) -> [f64; 4] {
    [g.g1, g.z1, g.g2, g.z2]
}

impl TuneJson {
    /// The JSON of tuning `result` (whose tuned loop is `analysis`) with `seed`, `targets` and
    /// its wall-clock `seconds`.
    pub fn new(
        analysis: &LoopAnalysis,
        context: LoopContext,
        result: &TuneResult,
        seed: u64,
        targets: [Option<f64>; 2],
        seconds: f64,
    ) -> Self {
        let starts = result
            .starts
            .iter()
            .map(|s| StartJson {
                evaluations: s.evaluations,
                gains: gain_array(&s.gains),
                gamma: s.gamma,
                initial: gain_array(&s.initial),
                initial_gamma: s.initial_gamma,
                initial_rolloff: s.initial.rolloff,
                random: s.random,
                rolloff: s.gains.rolloff,
            })
            .collect();
        TuneJson {
            analysis: LoopJson::new(analysis),
            context,
            gains: gain_array(&result.gains),
            gamma: result.gamma,
            rolloff: result.gains.rolloff,
            seconds,
            seed,
            starts,
            targets: TargetsJson {
                omega: targets[1],
                v: targets[0],
            },
        }
    }
}
