//! Seeded percentile bootstrap of a mean and of a paired difference of means.
//!
//! Input: the per-seed values of a cell (`x_1..x_n`, and for a difference a second cell
//! `y_1..y_n` measured on the same seeds). Output: the 2.5 % and 97.5 % quantiles of the
//! mean over `resamples` resamples drawn with replacement (Efron and Tibshirani 1993,
//! ch. 13). The difference resamples seeds jointly (paired), since two controllers run with
//! the same seed see the same sensor noise and model perturbation. The resampling indices
//! come from the emulator's generator ([`crate::emulator::noise::Rng`]) seeded with `seed`, so an
//! interval is reproducible bit for bit.
use super::stats::quantile;
use crate::emulator::noise::Rng;

/// Resamples per interval.
pub const RESAMPLES: usize = 2000;

/// Seed of the resampling streams.
pub const SEED: u64 = 1;

/// A 95 % confidence interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// The statistic on the sample itself.
    pub estimate: f64,
    /// 2.5 % quantile of the bootstrap distribution.
    pub lo: f64,
    /// 97.5 % quantile.
    pub hi: f64,
}

/// Uniform index in `0..n` (`n > 0`), by rejection so that it has no modulo bias.
fn index(rng: &mut Rng, n: usize) -> usize {
    let n64 = n as u64;
    let zone = u64::MAX - u64::MAX % n64;
    loop {
        let r = rng.next_u64();
        if r < zone {
            return (r % n64) as usize;
        }
    }
}

/// Bootstrap interval of `mean(f(i))` over indices `0..n`.
fn interval(n: usize, seed: u64, f: impl Fn(usize) -> f64) -> Option<Interval> {
    if n == 0 {
        return None;
    }
    let estimate = (0..n).map(&f).sum::<f64>() / n as f64;
    let mut rng = Rng::new(seed);
    let means: Vec<f64> = (0..RESAMPLES)
        .map(|_| (0..n).map(|_| f(index(&mut rng, n))).sum::<f64>() / n as f64)
        .collect();
    Some(Interval { estimate, lo: quantile(&means, 0.025)?, hi: quantile(&means, 0.975)? })
}

/// 95 % interval of the mean of `x`.
pub fn mean_interval(x: &[f64], seed: u64) -> Option<Interval> {
    interval(x.len(), seed, |i| x[i])
}

/// 95 % interval of `mean(x) - mean(y)`, `x[i]` and `y[i]` paired; `None` if the lengths
/// differ.
pub fn paired_difference(x: &[f64], y: &[f64], seed: u64) -> Option<Interval> {
    if x.len() != y.len() {
        return None;
    }
    interval(x.len(), seed, |i| x[i] - y[i])
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn intervals_cover_and_separate() {
        let x: Vec<f64> = (0..20).map(|i| 1.0 + 0.01 * f64::from(i % 5)).collect();
        let ci = mean_interval(&x, SEED).unwrap();
        assert!(ci.lo <= ci.estimate && ci.estimate <= ci.hi);
        assert!(ci.hi - ci.lo < 0.02 && ci.hi > ci.lo);
        assert_eq!(mean_interval(&x, SEED), Some(ci), "reproducible");
        // Paired: y = x + 0.001 exactly; unpaired spread is 0.04, the paired one zero.
        let y: Vec<f64> = x.iter().map(|v| v + 0.001).collect();
        let d = paired_difference(&y, &x, SEED).unwrap();
        assert!(d.lo > 0.0009 && d.hi < 0.0011, "{d:?}");
        let same = mean_interval(&[2.0; 5], SEED).unwrap();
        assert_eq!((same.lo, same.hi), (2.0, 2.0));
        assert!(mean_interval(&[], SEED).is_none());
        assert!(paired_difference(&x, &x[1..], SEED).is_none());
    }
}
