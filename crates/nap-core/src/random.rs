//! A small seeded generator of standard normal numbers ([`Normal`]): the
//! noise of the simulated calibration campaign (`calib`), the draws of the
//! Monte Carlo uncertainty (`uncertainty`) and of the bands (`bands`).
//! Deterministic for a seed on every platform, with no dependency.

use std::f64::consts::PI;

/// A small seeded generator of standard normal numbers: SplitMix64 for the
/// uniform bits, Box-Muller for the normal pairs. Deterministic for a seed on
/// every platform, with no dependency.
#[derive(Debug, Clone)]
pub struct Normal {
    state: u64,
    spare: Option<f64>,
}

impl Normal {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Normal {
        Normal {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits (SplitMix64, Steele, Lea and Flood 2014).
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1): 53 random bits, never 0 (Box-Muller takes its log).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number.
    pub fn sample(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * PI * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_unit_variance_and_is_seeded() {
        let mut a = Normal::new(42);
        let mut b = Normal::new(42);
        let xs: Vec<f64> = (0..200_000).map(|_| a.sample()).collect();
        assert!(xs.iter().all(|&x| x == b.sample()));
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.01, "{var}");
        assert_ne!(Normal::new(1).sample(), Normal::new(2).sample());
    }
}
