//! The load cell between actuator and link: measures the actuator's output torque.
//!
//! `tau_meas = round((tau + n) / res) * res`, `n ~ N(0, sigma^2)` (strain-gauge bridge noise
//! before the ADC's quantiser), as the emulator's other sensors
//! ([`crate::emulator::sensors`]); noise from the seeded stream `Stream::LoadCell` of
//! [`crate::emulator::noise`], so one seed fixes every sample. A resolution or standard
//! deviation of zero switches that effect off.
use crate::emulator::noise::{Rng, Stream};
use crate::emulator::sensors::quantise;

/// One load cell.
#[derive(Clone, Debug)]
pub struct LoadCell {
    /// Noise standard deviation (N m).
    pub noise: f64,
    /// Resolution (N m).
    pub resolution: f64,
    rng: Rng,
}

impl LoadCell {
    /// A load cell for joint `joint` whose noise comes from `seed`.
    pub fn new(noise: f64, resolution: f64, seed: u64, joint: usize) -> Self {
        let mut rng = Rng::stream(seed, Stream::LoadCell);
        // Independent per joint: skip ahead by a joint-dependent seed.
        rng = Rng::new(rng.next_u64() ^ (joint as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        Self { noise, resolution, rng }
    }

    /// A measurement of the true torque `tau` (N m).
    pub fn measure(&mut self, tau: f64) -> f64 {
        let n = if self.noise > 0.0 { self.noise * self.rng.gaussian() } else { 0.0 };
        quantise(tau + n, self.resolution)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeded_quantised_and_noisy() {
        let (mut a, mut b) = (LoadCell::new(0.05, 0.01, 3, 0), LoadCell::new(0.05, 0.01, 3, 0));
        let xs: Vec<f64> = (0..100).map(|_| a.measure(10.0)).collect();
        let ys: Vec<f64> = (0..100).map(|_| b.measure(10.0)).collect();
        assert_eq!(xs, ys);
        assert!(xs.iter().all(|x| (x / 0.01 - libm::round(x / 0.01)).abs() < 1e-9));
        let mean = xs.iter().sum::<f64>() / 100.0;
        assert!((mean - 10.0).abs() < 0.02 && xs.iter().any(|&x| x != 10.0));
        let mut c = LoadCell::new(0.05, 0.01, 3, 1);
        let zs: Vec<f64> = (0..100).map(|_| c.measure(10.0)).collect();
        assert_ne!(xs, zs);
    }
}
