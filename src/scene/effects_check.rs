//! Validation of the scene's `effects: Effects(..)` section: every value finite and physical,
//! the PWM given a supply, the encoder noise given an encoder.

use super::scene_file::Locator;
use super::SceneError;
use crate::plant::effects::EffectsSpec;
use crate::robot::Robot;

/// Most encoder ticks per revolution accepted: 2^24, the resolution of the finest (24-bit)
/// absolute rotary encoders made.
pub const MAX_TICKS_PER_REV: u64 = 1 << 24;

/// Longest delay accepted, s: a command landing a second late is a stalled controller, not a
/// slow one (the paper's outer loop runs every 1/15 s).
pub const MAX_DELAY: f64 = 1.0;

/// Most PWM bits accepted: 24, beyond any motor driver (they run 8 to 16 bits).
pub const MAX_PWM_BITS: u32 = 24;

/// Checks `spec` against the scene's robots (the PWM needs a supply).
pub(crate) fn check_effects(
    spec: &EffectsSpec,
    robots: &[(super::RobotCase, Robot)],
    at: &Locator,
) -> Result<(), SceneError> {
    let field = |name: &str| format!("effects.{name}");
    if let Some(t) = spec.encoder_ticks_per_rev {
        if !(1..=MAX_TICKS_PER_REV).contains(&t) {
            return Err(at.err(
                &field("encoder_ticks_per_rev"),
                format!(
                    "must be between 1 and {MAX_TICKS_PER_REV} (2^24, the finest rotary \
                     encoders made), got {t}"
                ),
            ));
        }
    }
    let noise = spec.encoder_noise_ticks;
    if !noise.is_finite() || noise < 0.0 {
        return Err(at.err(
            &field("encoder_noise_ticks"),
            format!("must be finite and >= 0 ticks, got {noise}"),
        ));
    }
    if noise > 0.0 && spec.encoder_ticks_per_rev.is_none() {
        return Err(at.err(
            &field("encoder_noise_ticks"),
            "a tick error needs ticks: set `encoder_ticks_per_rev`".into(),
        ));
    }
    for (name, d) in [
        ("actuation_delay", spec.actuation_delay),
        ("compute_delay", spec.compute_delay),
    ] {
        if !d.is_finite() || !(0.0..=MAX_DELAY).contains(&d) {
            return Err(at.err(
                &field(name),
                format!("must be between 0 and {MAX_DELAY} s, got {d}"),
            ));
        }
    }
    if let Some(bits) = spec.pwm_bits {
        if !(1..=MAX_PWM_BITS).contains(&bits) {
            return Err(at.err(
                &field("pwm_bits"),
                format!("must be between 1 and {MAX_PWM_BITS}, got {bits}"),
            ));
        }
        if spec.battery.is_none() {
            if let Some((case, _)) = robots
                .iter()
                .find(|(_, r)| r.motor.supply_voltage.is_none())
            {
                return Err(at.err(
                    &field("pwm_bits"),
                    format!(
                        "PWM levels are fractions of a supply, and robot `{}` has no \
                         `supply_voltage`: give it one or add a `battery`",
                        case.name
                    ),
                ));
            }
        }
    }
    if let Some(b) = spec.battery {
        let bat = |name: &str| format!("effects.battery.{name}");
        for (name, v) in [
            ("voltage_full", b.voltage_full),
            ("voltage_empty", b.voltage_empty),
            ("capacity_ah", b.capacity_ah),
            ("internal_resistance", b.internal_resistance),
        ] {
            if !v.is_finite() {
                return Err(at.err(&bat(name), format!("must be finite, got {v}")));
            }
        }
        if b.voltage_empty <= 0.0 {
            return Err(at.err(
                &bat("voltage_empty"),
                format!("must be > 0 V, got {}", b.voltage_empty),
            ));
        }
        if b.voltage_full <= b.voltage_empty {
            return Err(at.err(
                &bat("voltage_full"),
                format!(
                    "must be above voltage_empty ({} V), got {} V",
                    b.voltage_empty, b.voltage_full
                ),
            ));
        }
        if b.capacity_ah <= 0.0 {
            return Err(at.err(
                &bat("capacity_ah"),
                format!("must be > 0 A h, got {}", b.capacity_ah),
            ));
        }
        if b.internal_resistance < 0.0 {
            return Err(at.err(
                &bat("internal_resistance"),
                format!("must be >= 0 ohm, got {}", b.internal_resistance),
            ));
        }
    }
    Ok(())
}
