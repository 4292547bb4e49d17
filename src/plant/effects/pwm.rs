//! A PWM motor driver of finite resolution: the armature sees the supply switched at a duty
//! cycle of `bits` bits, so the mean voltage takes the levels k supply / 2^bits,
//! k = -2^bits ..= 2^bits (an H-bridge: either polarity).

/// The voltage a `bits`-bit driver on `supply` volts puts out for the demand `e`: `e` clamped to
/// +-supply, then rounded to the nearest level (half a level away from zero), so the error is at
/// most supply / 2^(bits + 1), half the bound supply / 2^bits of a truncating driver. No supply (0 V, or a
/// supply that is not a number) puts out 0 V.
pub fn quantize(e: f64, supply: f64, bits: u32) -> f64 {
    if supply.is_nan() || supply <= 0.0 {
        return 0.0;
    }
    let level = supply / (1u64 << bits) as f64;
    (clamp_to(e, supply) / level).round() * level
}

/// `e` clamped to +-`supply` (`e` itself when `supply` is not a number; `f64::clamp` would
/// panic).
pub fn clamp_to(e: f64, supply: f64) -> f64 {
    if e > supply {
        supply
    } else if e < -supply {
        -supply
    } else {
        e
    }
}
