//! Deterministic parallel sums: fixed blocks summed in parallel, then the block sums
//! in order, so a result does not depend on the thread count or on work stealing.
//! (rayon's `sum` splits adaptively; the last bits then vary from run to run, and a
//! steady solve that ends in a limit cycle would not repeat itself.)

use std::ops::Range;

use rayon::prelude::*;

/// Items per block.
pub const BLOCK: usize = 4096;

/// Σ_{i < n} f(i), the same to the last bit on any number of threads.
pub fn sum(n: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    let blocks: Vec<f64> = (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| (b * BLOCK..n.min((b + 1) * BLOCK)).map(&f).sum())
        .collect();
    blocks.iter().sum()
}

/// The m sums over `0..n` in the fixed blocks of [`sum`]: `f(cells, acc)` adds
/// the terms of the items in `cells` (one block) to `acc`; the same to the last
/// bit on any number of threads.
pub fn block_sums(n: usize, m: usize, f: impl Fn(Range<usize>, &mut [f64]) + Sync) -> Vec<f64> {
    let blocks: Vec<Vec<f64>> = (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| {
            let mut acc = vec![0.0; m];
            f(b * BLOCK..n.min((b + 1) * BLOCK), &mut acc);
            acc
        })
        .collect();
    let mut total = vec![0.0; m];
    for b in &blocks {
        total.iter_mut().zip(b).for_each(|(t, x)| *t += x);
    }
    total
}

/// Updates `v` in the fixed blocks of [`sum`], `f(start, block)` in parallel with
/// `start` the index of the block's first item, and returns Σ of what `f` returns,
/// in block order: the same bits on any number of threads.
pub fn update_blocks_and_sum<T: Send>(
    v: &mut [T],
    f: impl Fn(usize, &mut [T]) -> f64 + Sync,
) -> f64 {
    let blocks: Vec<f64> = v
        .par_chunks_mut(BLOCK)
        .enumerate()
        .map(|(b, chunk)| f(b * BLOCK, chunk))
        .collect();
    blocks.iter().sum()
}

#[cfg(test)]
mod tests {
    /// Same bits on 1 and 2 threads, and equal to the serial sum within round-off.
    #[test]
    fn thread_count_does_not_change_the_sum() {
        let f = |i: usize| ((i as f64) * 0.37).sin() * 1e3 + 1.0 / (1.0 + i as f64);
        let n = 100_003;
        let on = |t: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
                .install(|| super::sum(n, f))
        };
        assert_eq!(on(1).to_bits(), on(2).to_bits());
        let serial: f64 = (0..n).map(f).sum();
        assert!((on(2) - serial).abs() < 1e-9 * serial.abs().max(1.0));
    }

    /// The block sums: each component as its scalar sum, bit for bit, when each
    /// block adds its items in order.
    #[test]
    fn block_sums_match_the_scalar_sums() {
        let f = |i: usize| ((i as f64) * 0.37).sin() * 1e3;
        let n = 50_001;
        let v = super::block_sums(n, 2, |cells, acc| {
            for i in cells {
                acc[0] += f(i);
                acc[1] += 2.0 * f(i);
            }
        });
        assert_eq!(v[0].to_bits(), super::sum(n, f).to_bits());
        assert_eq!(v[1].to_bits(), super::sum(n, |i| 2.0 * f(i)).to_bits());
    }

    /// The update's sum: the same bits as the scalar sum over the updated items.
    #[test]
    fn update_blocks_and_sum_matches_the_sum_of_the_update() {
        let n = 50_001;
        let mut v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let total = super::update_blocks_and_sum(&mut v, |start, block| {
            let mut s = 0.0;
            for (i, x) in block.iter_mut().enumerate() {
                *x = *x * 3.0 + (start + i) as f64;
                s += *x * *x;
            }
            s
        });
        assert_eq!(total.to_bits(), super::sum(n, |i| v[i] * v[i]).to_bits());
    }
}
