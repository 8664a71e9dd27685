//! Shared fixtures.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` uniform values in `[lo, hi)` from a fixed seed.
pub fn random(n: usize, seed: u64, lo: f32, hi: f32) -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(lo..hi)).collect()
}

/// Largest absolute difference, relative to the largest absolute reference value, or to a hundredth of the
/// largest magnitude a sum could have (`floor_scale`) where the taps cancel almost exactly (a Mexican hat
/// folded onto a 1 x 1 periodic grid sums to ~0, so its own size says nothing about the rounding).
pub fn rel_err(got: &[f32], want: &[f32], floor_scale: f64) -> f64 {
    let scale = want.iter().fold(0.0_f64, |m, &v| m.max(f64::from(v).abs())).max(floor_scale / 100.0).max(1e-30);
    got.iter().zip(want).map(|(&g, &w)| (f64::from(g) - f64::from(w)).abs()).fold(0.0, f64::max) / scale
}
