//! Step-response characteristics (rise time, settling time, overshoot, ...) following
//! python-control's `step_info` exactly (no interpolation between samples).

/// Step-response characteristics of one channel, python-control `step_info` conventions.
///
/// All times in seconds, overshoot and undershoot in percent. Fields are NaN when they are
/// undefined (final value zero or not finite, thresholds never reached, empty data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// `t[i90] - t[i10]`, with `i10` / `i90` the first samples at or beyond 10 % / 90 % of
    /// the final value (in the direction of the final value).
    pub rise_time: f64,
    /// `t[k + 1]` where `k` is the last sample with `|y/y_final - 1| >= 2 %` (the first sample
    /// after which the response stays inside the band); `t[0]` if no sample is outside.
    pub settling_time: f64,
    /// `min(min(y[i90..]), y_final)`.
    pub settling_min: f64,
    /// `max(max(y[i90..]), y_final)`.
    pub settling_max: f64,
    /// `100 (max(sign(y_final) y) - |y_final|) / |y_final|`, or 0 if not positive.
    pub overshoot: f64,
    /// `-100 y_us / y_final` for the sample most opposite to the final value, if it has the
    /// opposite sign; else 0.
    pub undershoot: f64,
    /// Peak absolute value `max |y|`.
    pub peak: f64,
    /// Time of the (first) peak absolute value.
    pub peak_time: f64,
    /// The final value used.
    pub steady_state: f64,
}

/// Settling band used by [`step_info`] (python-control's `SettlingTimeThreshold`).
pub const SETTLING_THRESHOLD: f64 = 0.02;
/// Rise-time limits used by [`step_info`] (python-control's `RiseTimeLimits`).
pub const RISE_TIME_LIMITS: (f64, f64) = (0.1, 0.9);

/// Step-response characteristics of sampled data `y` at times `t`.
///
/// `y_final` is the steady-state value; `None` uses the last sample (python-control's choice
/// for time-series data; pass the DC gain for the value python-control uses for systems).
/// Samples beyond `min(t.len(), y.len())` are ignored.
pub fn step_info(t: &[f64], y: &[f64], y_final: Option<f64>) -> StepInfo {
    step_info_with(t, y, y_final, SETTLING_THRESHOLD, RISE_TIME_LIMITS)
}

/// [`step_info`] with an explicit settling threshold (fraction, e.g. 0.02) and rise-time
/// limits (fractions, e.g. (0.1, 0.9)).
pub fn step_info_with(
    t: &[f64],
    y: &[f64],
    y_final: Option<f64>,
    settling_threshold: f64,
    rise_limits: (f64, f64),
) -> StepInfo {
    let len = t.len().min(y.len());
    let (t, y) = (&t[..len], &y[..len]);
    let nan = StepInfo {
        rise_time: f64::NAN,
        settling_time: f64::NAN,
        settling_min: f64::NAN,
        settling_max: f64::NAN,
        overshoot: f64::NAN,
        undershoot: f64::NAN,
        peak: f64::INFINITY,
        peak_time: f64::INFINITY,
        steady_state: f64::NAN,
    };
    if len == 0 {
        return nan;
    }
    let yf = match y_final.or_else(|| y.last().copied()) {
        Some(v) if v.is_finite() && v != 0.0 => v,
        _ => return nan,
    };
    if y.iter().chain(t.iter()).any(|v| !v.is_finite()) {
        return nan;
    }
    let sgn = yf.signum();

    let first_at = |frac: f64| y.iter().position(|&v| sgn * (v - frac * yf) >= 0.0);
    let (lo, hi) = (first_at(rise_limits.0), first_at(rise_limits.1));
    let rise_time = match (lo, hi) {
        (Some(l), Some(h)) => t[h] - t[l],
        _ => f64::NAN,
    };

    let settling_time = match y
        .iter()
        .rposition(|&v| (v / yf - 1.0).abs() >= settling_threshold)
    {
        Some(k) if k + 1 < len => t[k + 1],
        Some(_) => f64::NAN,
        None => t[0],
    };

    let (settling_min, settling_max) = match hi {
        Some(h) => {
            let tail = &y[h..];
            (
                tail.iter().copied().fold(f64::INFINITY, f64::min).min(yf),
                tail.iter().copied().fold(f64::NEG_INFINITY, f64::max).max(yf),
            )
        }
        None => (f64::NAN, f64::NAN),
    };

    let y_os = y.iter().map(|&v| sgn * v).fold(f64::NEG_INFINITY, f64::max);
    let dy_os = y_os.abs() - yf.abs();
    let overshoot = if dy_os > 0.0 {
        (100.0 * dy_os / yf).abs()
    } else {
        0.0
    };

    // First index of the minimum of sgn*y (numpy argmin semantics).
    let mut us_idx = 0;
    for (k, &v) in y.iter().enumerate() {
        if sgn * v < sgn * y[us_idx] {
            us_idx = k;
        }
    }
    let y_us = y[us_idx];
    let undershoot = if sgn * y_us < 0.0 {
        -100.0 * y_us / yf
    } else {
        0.0
    };

    // First index of the maximum |y| (numpy argmax semantics).
    let mut pk = 0;
    for (k, &v) in y.iter().enumerate() {
        if v.abs() > y[pk].abs() {
            pk = k;
        }
    }

    StepInfo {
        rise_time,
        settling_time,
        settling_min,
        settling_max,
        overshoot,
        undershoot,
        peak: y[pk].abs(),
        peak_time: t[pk],
        steady_state: yf,
    }
}
