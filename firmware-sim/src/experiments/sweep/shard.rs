//! Deterministic, balanced slices of a grid (`--shard K/N`).
//!
//! Run `i` belongs to shard `(i mod N) + 1`. Slices differ in size by at most one run, and
//! since consecutive runs differ mostly in seed and controller, every slice gets the same
//! mix of cheap and expensive runs (a diverged run stops early, a star task is longer than
//! a figure 8): no shard waits for another's slow corner of the grid. The assignment
//! depends only on the grid's size, so any array-job scheduler that hands out `K = 1..N`
//! runs a sweep unchanged.

/// Shard `k` of `n` (1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This slice, `1..=n`.
    pub k: usize,
    /// Number of slices.
    pub n: usize,
}

impl Shard {
    /// The whole grid.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Parses `K/N` with `1 <= K <= N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard: `{s}` is not K/N with 1 <= K <= N");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) =
            (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether run `index` is in this slice.
    pub fn contains(&self, index: usize) -> bool {
        index % self.n.max(1) + 1 == self.k
    }

    /// The run indices of this slice of a grid of `len` runs.
    pub fn indices(&self, len: usize) -> impl Iterator<Item = usize> {
        let n = self.n.max(1);
        (self.k.saturating_sub(1)..len).step_by(n)
    }

    /// The part file of this slice: `part-K-of-N.csv`.
    pub fn file_name(&self) -> String {
        format!("part-{}-of-{}.csv", self.k, self.n)
    }
}

impl core::fmt::Display for Shard {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn slices_partition_and_balance() {
        for len in [0, 1, 7, 100] {
            for n in 1..6 {
                let mut seen = vec![0; len];
                let mut sizes = Vec::new();
                for k in 1..=n {
                    let s = Shard { k, n };
                    let idx: Vec<usize> = s.indices(len).collect();
                    assert!(idx.iter().all(|&i| s.contains(i)));
                    idx.iter().for_each(|&i| seen[i] += 1);
                    sizes.push(idx.len());
                }
                assert!(seen.iter().all(|&c| c == 1), "len {len} n {n}");
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1);
            }
        }
    }

    #[test]
    fn parsing() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
        for bad in ["0/3", "4/3", "1", "a/b", "1/0", "-1/2"] {
            assert!(Shard::parse(bad).unwrap_err().contains("K/N"), "{bad}");
        }
    }
}
