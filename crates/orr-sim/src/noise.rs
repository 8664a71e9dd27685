//! Angular errors with a slow part (Ornstein-Uhlenbeck drift) and a fast part (per-frame jitter).

use rand::Rng;
use rand_distr::StandardNormal;

/// One angular error component: `sigma (sqrt(share) x_ou + sqrt(1 - share) n)`, with `x_ou` a unit-variance
/// Ornstein-Uhlenbeck process and `n` white, so the error is stationary with standard deviation `sigma`.
#[derive(Debug, Clone)]
pub(crate) struct DriftJitter {
    /// Unit-variance OU state.
    ou: f64,
    /// Time of the last update, or `None` before the first.
    last_ns: Option<i64>,
}

impl DriftJitter {
    /// Starts the OU process in its stationary distribution, so the first frame is as noisy as any other.
    pub(crate) fn new<R: Rng>(rng: &mut R) -> Self {
        Self { ou: rng.sample(StandardNormal), last_ns: None }
    }

    /// The error at `now_ns` for these parameters. Always draws exactly two normals, whatever the parameters,
    /// so that changing a sigma does not shift the random stream (common random numbers across noise levels).
    pub(crate) fn sample<R: Rng>(&mut self, rng: &mut R, now_ns: i64, sigma: f64, share: f64, tau_secs: f64) -> f64 {
        let drive: f64 = rng.sample(StandardNormal);
        let jitter: f64 = rng.sample(StandardNormal);
        if let Some(last) = self.last_ns {
            let dt_secs = (now_ns - last).max(0) as f64 * 1e-9;
            let rho = (-dt_secs / tau_secs).exp();
            self.ou = rho * self.ou + (1.0 - rho * rho).max(0.0).sqrt() * drive;
        }
        self.last_ns = Some(now_ns);
        sigma * (share.sqrt() * self.ou + (1.0 - share).sqrt() * jitter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn stationary_std_and_lag_one_correlation_match_theory() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut e = DriftJitter::new(&mut rng);
        let dt_ns = 100_000_000;
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|k| e.sample(&mut rng, k * dt_ns, 2.0, 1.0, 1.0)).collect();
        let var = xs.iter().map(|x| x * x).sum::<f64>() / n as f64;
        let lag1 = xs.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n - 1) as f64 / var;
        assert!((var.sqrt() - 2.0).abs() < 0.05, "std {}", var.sqrt());
        assert!((lag1 - (-0.1_f64).exp()).abs() < 0.01, "lag-1 correlation {lag1}");
    }
}
