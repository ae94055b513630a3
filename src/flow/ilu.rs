//! Block ILU(0) of a [`BlockMatrix`] (Saad, *Iterative Methods for Sparse Linear
//! Systems*, 2nd ed., SIAM 2003, §10.3, Algorithm 10.4 with 5×5 blocks), in block-
//! Jacobi form over [`PARTS`] contiguous row ranges (Saad §12.2): within a part the
//! incomplete factorisation L U ≈ A on A's own pattern, L unit block-lower, in the
//! mesh's cell order; the couplings between parts are dropped, so that the parts
//! factorise and solve in parallel. The factors overwrite A's values; the diagonal
//! blocks of U are kept inverted. Arithmetic is in double precision, storage in the
//! matrix's single precision.

use rayon::prelude::*;

use super::gas::Cons;
use super::jacobian::{BlockMatrix, StoredBlock, Vec5};

/// Row parts of the factorisation. Fixed (not the thread count), so that the
/// iterates do not depend on the machine; the built-in meshes number their cells
/// in axial slabs, so a part is a compact block of the domain.
pub const PARTS: usize = 8;

/// The pattern bounds of each part and the inverted pivots.
#[derive(Debug, Clone)]
pub struct BlockIlu {
    /// Row ranges of the parts: part p is rows `bounds[p]..bounds[p + 1]`.
    bounds: Vec<usize>,
    /// Per row, the first and one-past-last slot whose column lies in the row's part.
    inside: Vec<(usize, usize)>,
    /// (U_ii)⁻¹.
    inv_diag: Vec<StoredBlock>,
}

/// The block pattern (CSR) of the matrix.
#[derive(Clone, Copy)]
struct Pattern<'a> {
    row_start: &'a [usize],
    col: &'a [usize],
    diag: &'a [usize],
}

/// The rows of one part in the pattern.
struct Part<'a> {
    rows: std::ops::Range<usize>,
    inside: &'a [(usize, usize)],
    a: Pattern<'a>,
}

impl BlockIlu {
    /// The pivots of no matrix (to be replaced by [`Self::new`] before use).
    pub fn empty() -> Self {
        Self {
            bounds: vec![0],
            inside: Vec::new(),
            inv_diag: Vec::new(),
        }
    }

    pub fn new(a: &BlockMatrix) -> Self {
        let n = a.n_rows();
        let p = PARTS.clamp(1, n.max(1));
        let bounds: Vec<usize> = (0..=p).map(|k| k * n / p).collect();
        let mut inside = Vec::with_capacity(n);
        for w in bounds.windows(2) {
            for i in w[0]..w[1] {
                let (s, e) = (a.row_start[i], a.row_start[i + 1]);
                let cols = &a.col[s..e];
                inside.push((
                    s + cols.partition_point(|&c| c < w[0]),
                    s + cols.partition_point(|&c| c < w[1]),
                ));
            }
        }
        Self {
            bounds,
            inside,
            inv_diag: vec![StoredBlock::zeros(); n],
        }
    }

    /// Factorises `a` in place (same pattern as at construction). Returns false if
    /// a pivot block is singular (the factors are then unusable).
    pub fn factor(&mut self, a: &mut BlockMatrix) -> bool {
        let BlockMatrix {
            row_start,
            col,
            diag,
            val,
            ..
        } = a;
        let pattern = Pattern {
            row_start,
            col,
            diag,
        };
        let vals = split_by(val, self.bounds.iter().map(|&r| row_start[r]));
        let invs = split_by(&mut self.inv_diag, self.bounds.iter().copied());
        let (bounds, inside) = (&self.bounds, &self.inside);
        vals.into_par_iter()
            .zip(invs)
            .enumerate()
            .all(|(p, (val, inv))| {
                let part = Part {
                    rows: bounds[p]..bounds[p + 1],
                    inside,
                    a: pattern,
                };
                part.factor(val, inv)
            })
    }

    /// z = (L U)⁻¹ v with the factors left in `lu` by [`Self::factor`].
    pub fn solve(&self, lu: &BlockMatrix, v: &[Cons], z: &mut [Cons]) {
        let pattern = Pattern {
            row_start: &lu.row_start,
            col: &lu.col,
            diag: &lu.diag,
        };
        let zs = split_by(z, self.bounds.iter().copied());
        zs.into_par_iter().enumerate().for_each(|(p, z)| {
            let part = Part {
                rows: self.bounds[p]..self.bounds[p + 1],
                inside: &self.inside,
                a: pattern,
            };
            part.solve(&lu.val, &self.inv_diag, v, z);
        });
    }
}

impl Part<'_> {
    /// ILU(0) of the part's rows; `val` holds its slots from `row_start[rows.start]`,
    /// `inv` its pivots.
    fn factor(&self, val: &mut [StoredBlock], inv: &mut [StoredBlock]) -> bool {
        let a = self.a;
        let (r0, off) = (self.rows.start, a.row_start[self.rows.start]);
        let wide = |b: &StoredBlock| b.cast::<f64>();
        for i in self.rows.clone() {
            let (s, e) = self.inside[i];
            for kk in s..a.diag[i] {
                let k = a.col[kk];
                let lik = wide(&val[kk - off]) * wide(&inv[k - r0]);
                val[kk - off] = lik.cast();
                // A_ij −= L_ik U_kj for j > k in both rows i and k (inside the part).
                let (ks, ke) = (a.diag[k] + 1, self.inside[k].1);
                let (mut p, mut q) = (kk + 1, ks);
                while p < e && q < ke {
                    match a.col[p].cmp(&a.col[q]) {
                        std::cmp::Ordering::Less => p += 1,
                        std::cmp::Ordering::Greater => q += 1,
                        std::cmp::Ordering::Equal => {
                            let aij = wide(&val[p - off]) - lik * wide(&val[q - off]);
                            val[p - off] = aij.cast();
                            p += 1;
                            q += 1;
                        }
                    }
                }
            }
            match wide(&val[a.diag[i] - off]).try_inverse() {
                Some(d) if d.iter().all(|x| x.is_finite()) => inv[i - r0] = d.cast(),
                _ => return false,
            }
        }
        true
    }

    /// Forward and backward substitution of the part; `z` holds its rows.
    fn solve(&self, val: &[StoredBlock], inv_diag: &[StoredBlock], v: &[Cons], z: &mut [Cons]) {
        let (lu, r0) = (self.a, self.rows.start);
        for i in self.rows.clone() {
            let mut acc = v[i];
            for k in self.inside[i].0..lu.diag[i] {
                sub_product(&mut acc, &val[k], &z[lu.col[k] - r0]);
            }
            z[i - r0] = acc;
        }
        for i in self.rows.clone().rev() {
            let mut acc = z[i - r0];
            for k in lu.diag[i] + 1..self.inside[i].1 {
                sub_product(&mut acc, &val[k], &z[lu.col[k] - r0]);
            }
            z[i - r0] = (inv_diag[i].cast::<f64>() * Vec5::from(acc)).into();
        }
    }
}

/// acc −= B x, in double precision.
#[inline]
fn sub_product(acc: &mut Cons, b: &StoredBlock, x: &Cons) {
    for (c, xc) in x.iter().enumerate() {
        let column = b.column(c);
        for r in 0..5 {
            acc[r] -= f64::from(column[r]) * xc;
        }
    }
}

/// `v` cut at the increasing offsets `cuts` (first 0, last `v.len()`).
pub(super) fn split_by<T>(mut v: &mut [T], cuts: impl Iterator<Item = usize>) -> Vec<&mut [T]> {
    let mut out = Vec::new();
    let mut at = 0;
    for (i, c) in cuts.enumerate() {
        if i > 0 {
            let (head, tail) = std::mem::take(&mut v).split_at_mut(c - at);
            out.push(head);
            v = tail;
        }
        at = c;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::split_by;

    #[test]
    fn split_by_cuts_at_the_offsets() {
        let mut v = [0, 1, 2, 3, 4, 5];
        let parts = split_by(&mut v, [0, 2, 2, 6].into_iter());
        let lens: Vec<usize> = parts.iter().map(|p| p.len()).collect();
        assert_eq!(lens, [2, 0, 4]);
    }
}
