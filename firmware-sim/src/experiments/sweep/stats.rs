//! Order statistics of a sample: quantiles, the median and the 10-90 % band of the plots.
//!
//! Quantile `p` of `n` sorted values `x_0 <= ... <= x_{n-1}`: linear interpolation between
//! the order statistics at position `h = p (n - 1)` (Hyndman and Fan 1996, definition 7, the
//! default of R and NumPy). Non-finite values are ignored.

/// Quantile `p` in `[0, 1]` of `values`; `None` for an empty (or all non-finite) sample.
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    let mut x: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if x.is_empty() {
        return None;
    }
    x.sort_by(f64::total_cmp);
    let h = p.clamp(0.0, 1.0) * (x.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    Some(x[lo] + (h - lo as f64) * (x[hi] - x[lo]))
}

/// The median.
pub fn median(values: &[f64]) -> Option<f64> {
    quantile(values, 0.5)
}

/// The arithmetic mean; `None` for an empty sample.
pub fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// Median and the 10 % and 90 % quantiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// 10 % quantile.
    pub lo: f64,
    /// Median.
    pub mid: f64,
    /// 90 % quantile.
    pub hi: f64,
}

/// The band of `values`.
pub fn band(values: &[f64]) -> Option<Band> {
    Some(Band { lo: quantile(values, 0.1)?, mid: median(values)?, hi: quantile(values, 0.9)? })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate() {
        let x = [3.0, 1.0, 2.0, 4.0];
        assert_eq!(median(&x), Some(2.5));
        assert_eq!(quantile(&x, 0.0), Some(1.0));
        assert_eq!(quantile(&x, 1.0), Some(4.0));
        assert!((quantile(&x, 0.1).unwrap() - 1.3).abs() < 1e-12);
        assert_eq!(median(&[5.0]), Some(5.0));
        assert_eq!(median(&[]), None);
        assert_eq!(mean(&x), Some(2.5));
        let b = band(&(1..=11).map(f64::from).collect::<Vec<_>>()).unwrap();
        assert_eq!((b.lo, b.mid, b.hi), (2.0, 6.0, 10.0));
    }
}
