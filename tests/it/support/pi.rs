//! Shared by the PI channel tests (`pi_channels`, `pi_discrete`): the error sequence they feed,
//! and one channel of the discrete controller driven on its own.

use diffdrive::control::PiController;

/// A deterministic, non-smooth error sequence (not a step: exercises every coefficient).
pub fn errors(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| ((k as f64 * 0.37).sin() + 0.3 * ((k * 7919) % 13) as f64 / 13.0) * 0.2)
        .collect()
}

/// The output of channel 0 (v -> e_bar) or 1 (omega -> delta_e) of `k` for the error sequence
/// `e`, driven through the command (the measurement stays zero) with the other channel's error
/// zero; asserts that the other channel's output, (e_bar, delta_e) = ((e_r + e_l)/2, e_r - e_l),
/// stays zero.
pub fn channel_output(k: &mut PiController, channel: usize, e: &[f64]) -> Vec<f64> {
    e.iter()
        .map(|&ek| {
            let (er, el) = if channel == 0 {
                k.voltages(0.0, 0.0, ek, 0.0)
            } else {
                k.voltages(0.0, 0.0, 0.0, ek)
            };
            let (bar, diff) = (0.5 * (er + el), er - el);
            if channel == 0 {
                assert!(diff.abs() < 1e-12, "delta_e = {diff} on the v channel");
                bar
            } else {
                assert!(bar.abs() < 1e-12, "e_bar = {bar} on the omega channel");
                diff
            }
        })
        .collect()
}
