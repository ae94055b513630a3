//! The sparse Cholesky factor of the stiffness, computed by halves on two threads.
//!
//! The nested dissection ([`super::ordering`]) orders the DOFs as [I₁, I₂, S]: the
//! interiors of the two sides of the top-level cut, then its separator, so that
//!
//! K = [A₁ 0 C₁; 0 A₂ C₂; C₁ᵀ C₂ᵀ K_SS],  L = [L₁ 0 0; 0 L₂ 0; W₁ᵀ W₂ᵀ L_S],
//! L_S L_Sᵀ = K_SS − W₁ᵀW₁ − W₂ᵀW₂.
//!
//! Each side h factorises its principal submatrix K_h = [A_h C_h; C_hᵀ K_SS]
//! (positive definite, as every principal submatrix of K) on a thread of its own.
//! Its factor holds L_h, W_hᵀ and Λ_h with Λ_h Λ_hᵀ = K_SS − W_hᵀW_h, so the
//! separator's block is the dense Cholesky of Λ₁Λ₁ᵀ + Λ₂Λ₂ᵀ − K_SS (the block
//! elimination of Schur complements; Golub & Van Loan, *Matrix Computations*,
//! 4th ed., §4.2). faer's supernodal factorization runs over the supernodes in
//! sequence and threads only each supernode's dense kernels: on the fine rod
//! preset it took 67.5 s on two threads against 92.3 s on one (docs/scaling.md);
//! the halves give each thread its own subtree of the elimination tree.
//!
//! A solve is the same block elimination: the forward solve of side h on
//! [b_h; 0] leaves z_h = −Λ_h⁻¹ W_hᵀ y_h in its separator rows, so
//! L_S y_S = b_S + Σ Λ_h z_h; after L_Sᵀ x_S = y_S the backward solve of side h on
//! [y_h; Λ_hᵀ x_S] returns x_h = L_h⁻ᵀ (y_h − W_h x_S).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::supernodal::{
    factorize_supernodal_numeric_llt, factorize_supernodal_numeric_llt_scratch, SupernodalLltRef,
    SymbolicSupernodalCholesky,
};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::traits::RealField;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};
use rayon::prelude::*;

use super::ordering::Dissection;
use super::SolidError;

/// The pattern of one side's principal submatrix K_h, in its elimination order.
#[derive(Debug)]
struct SidePattern {
    /// Original DOF of each local row: the side's interior, then the separator.
    dofs: Vec<usize>,
    /// Number of interior DOFs (the separator's rows follow them).
    interior: usize,
    /// The lower triangle of K_h.
    lower: SymbolicSparseColMat<usize>,
    /// Per stored entry of `lower`, its index in the value array of K (32 bits:
    /// 75 MB less on the fine rod preset).
    source: Vec<u32>,
    cholesky: SymbolicCholesky<usize>,
    /// The most rows of a supernode's block (the scratch of a solve).
    max_rows: usize,
}

/// The symbolic factorization of a pattern by halves: the two sides (or the
/// whole matrix as one side, with no separator, for a mesh too small to cut) and
/// the separator's entries of K.
#[derive(Debug)]
pub struct SymbolicFactor {
    sides: Vec<SidePattern>,
    /// Original DOFs of the separator, in elimination order.
    separator: Vec<usize>,
    /// (row, column, index in K's values) of the lower triangle of K_SS.
    separator_entries: Vec<(usize, usize, usize)>,
    dofs: usize,
}

impl SymbolicFactor {
    /// The symbolic factors of the sides of `dissection` of the symmetric pattern
    /// `pattern` (both triangles stored), computed in parallel.
    pub fn new(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        dissection: &Dissection,
    ) -> Result<Self, SolidError> {
        let n = pattern.nrows();
        let separator = dissection.fwd[n - dissection.separator()..].to_vec();
        let mut start = 0;
        let blocks: Vec<(usize, usize)> = dissection
            .interiors
            .iter()
            .map(|&len| {
                start += len;
                (start - len, len)
            })
            .collect();
        let sides = blocks
            .par_iter()
            .map(|&(from, len)| {
                let mut dofs = dissection.fwd[from..from + len].to_vec();
                dofs.extend_from_slice(&separator);
                SidePattern::new(pattern, dofs, len)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut local = vec![usize::MAX; n];
        for (l, &g) in separator.iter().enumerate() {
            local[g] = l;
        }
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let separator_entries = separator
            .iter()
            .enumerate()
            .flat_map(|(j, &g)| {
                let local = &local;
                (cp[g]..cp[g + 1])
                    .map(move |p| (local[ri[p]], j, p))
                    .filter(move |&(i, _, _)| i != usize::MAX && i >= j)
            })
            .collect();
        Ok(Self {
            sides,
            separator,
            separator_entries,
            dofs: n,
        })
    }

    /// Number of rows of the factor.
    pub fn nrows(&self) -> usize {
        self.dofs
    }

    /// The parallelism inside one side's factorization: the global one for a
    /// single side, one thread each when the sides run side by side.
    fn side_par(&self) -> Par {
        if self.sides.len() == 1 {
            faer::get_global_parallelism()
        } else {
            Par::Seq
        }
    }

    /// The numeric factor of the matrix with values `values` (in the pattern's
    /// order, both triangles), in the precision of `T`.
    pub fn factor<T: RealField + Copy>(
        self: &std::sync::Arc<Self>,
        values: &[T],
    ) -> Result<SparseLlt<T>, SolidError> {
        let par = self.side_par();
        let factors = self
            .sides
            .par_iter()
            .map(|h| h.factor(values, par))
            .collect::<Result<Vec<_>, _>>()?;
        let (ls, lambdas): (Vec<Vec<T>>, Vec<Mat<T>>) = factors.into_iter().unzip();
        let separator = self.separator_factor(values, &lambdas)?;
        drop(lambdas);
        let sides = ls
            .into_iter()
            .zip(&self.sides)
            .map(|(l, h)| h.interior_part(l))
            .collect();
        Ok(SparseLlt {
            symbolic: self.clone(),
            sides,
            separator,
        })
    }

    /// L_S, the dense Cholesky factor of Σ Λ_h Λ_hᵀ − K_SS (in the lower triangle;
    /// the strict upper one is not referenced).
    fn separator_factor<T: RealField + Copy>(
        &self,
        values: &[T],
        lambdas: &[Mat<T>],
    ) -> Result<Mat<T>, SolidError> {
        let s = self.separator.len();
        if lambdas.len() == 1 {
            return Ok(Mat::zeros(s, s));
        }
        let par = faer::get_global_parallelism();
        let mut schur = Mat::<T>::zeros(s, s);
        for &(i, j, p) in &self.separator_entries {
            schur[(i, j)] = -values[p];
        }
        for lambda in lambdas {
            triangular::matmul(
                schur.as_mut(),
                BlockStructure::TriangularLower,
                Accum::Add,
                lambda.as_ref(),
                BlockStructure::TriangularLower,
                lambda.transpose(),
                BlockStructure::TriangularUpper,
                T::one_impl(),
                par,
            );
        }
        let mut buf =
            MemBuffer::try_new(cholesky_in_place_scratch::<T>(s, par, Default::default()))
                .map_err(|e| {
                    SolidError::Sparse(format!("out of memory for the factorization: {e:?}"))
                })?;
        cholesky_in_place(
            schur.as_mut(),
            Default::default(),
            par,
            MemStack::new(&mut buf),
            Default::default(),
        )
        .map_err(|e| {
            SolidError::NotPositiveDefinite(format!("separator block of the factor: {e:?}"))
        })?;
        Ok(schur)
    }
}

impl SidePattern {
    /// The lower triangle of the principal submatrix of `pattern` on `dofs` (in
    /// that order) and its supernodal symbolic factor.
    fn new(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        dofs: Vec<usize>,
        interior: usize,
    ) -> Result<Self, SolidError> {
        let n = pattern.nrows();
        let mut local = vec![usize::MAX; n];
        for (l, &g) in dofs.iter().enumerate() {
            local[g] = l;
        }
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        if u32::try_from(ri.len()).is_err() {
            return Err(SolidError::Sparse(format!(
                "{} stiffness entries exceed the factor's 32-bit entry indices",
                ri.len()
            )));
        }
        let mut col_ptr = Vec::with_capacity(dofs.len() + 1);
        col_ptr.push(0);
        let (mut row_idx, mut source) = (Vec::new(), Vec::new());
        let mut column: Vec<(usize, usize)> = Vec::new();
        for (j, &g) in dofs.iter().enumerate() {
            column.clear();
            column.extend(
                (cp[g]..cp[g + 1])
                    .map(|p| (local[ri[p]], p))
                    .filter(|&(i, _)| i != usize::MAX && i >= j),
            );
            column.sort_unstable();
            row_idx.extend(column.iter().map(|&(i, _)| i));
            source.extend(column.iter().map(|&(_, p)| p as u32));
            col_ptr.push(row_idx.len());
        }
        let m = dofs.len();
        let lower = SymbolicSparseColMat::new_checked(m, m, col_ptr, None, row_idx);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        // With the identity ordering faer's symbolic factorization reads the upper
        // triangle, whatever side it is told.
        let sparse = |e| SolidError::Sparse(format!("{e:?}"));
        let upper = lower.as_ref().transpose().to_col_major().map_err(sparse)?;
        let cholesky = factorize_symbolic_cholesky(
            upper.as_ref(),
            Side::Upper,
            SymmetricOrdering::Identity,
            params,
        )
        .map_err(sparse)?;
        let sym = supernodal(&cholesky);
        let max_rows = (0..sym.n_supernodes())
            .map(|s| sym_pattern_len(sym, s) + sym.supernode_end()[s] - sym.supernode_begin()[s])
            .max()
            .unwrap_or(0);
        Ok(Self {
            dofs,
            interior,
            lower,
            source,
            cholesky,
            max_rows,
        })
    }

    fn supernodal(&self) -> &SymbolicSupernodalCholesky<usize> {
        supernodal(&self.cholesky)
    }

    /// The numeric factor of K_h and its separator block Λ_h.
    fn factor<T: RealField + Copy>(
        &self,
        values: &[T],
        par: Par,
    ) -> Result<(Vec<T>, Mat<T>), SolidError> {
        let symbolic = self.supernodal();
        let gathered: Vec<T> = self.source.iter().map(|&p| values[p as usize]).collect();
        let mut l = vec![T::zero_impl(); symbolic.len_val()];
        let mut buf = MemBuffer::try_new(factorize_supernodal_numeric_llt_scratch::<usize, T>(
            symbolic,
            par,
            Default::default(),
        ))
        .map_err(|e| SolidError::Sparse(format!("out of memory for the factorization: {e:?}")))?;
        factorize_supernodal_numeric_llt(
            &mut l,
            SparseColMatRef::new(self.lower.as_ref(), &gathered),
            Default::default(),
            symbolic,
            par,
            MemStack::new(&mut buf),
            Default::default(),
        )
        .map_err(|e| SolidError::NotPositiveDefinite(format!("{e:?}")))?;
        drop((gathered, buf));
        let lambda = self.trailing_block(&l);
        Ok((l, lambda))
    }

    /// The factor `l` of K_h without the separator's columns (Λ_h, no longer
    /// needed once L_S is formed): the interior columns, with W_hᵀ in their rows of
    /// the separator. The values are stored supernode after supernode, each
    /// column-major, and the separator's columns come last (in the side's last
    /// supernode with interior columns they follow its interior ones: the side's
    /// own top separator and the top-level one form one fundamental supernode), so
    /// this is a truncation, in place (a large block is shrunk by the allocator's
    /// remapping, not copied).
    fn interior_part<T: RealField + Copy>(&self, mut l: Vec<T>) -> SideFactor<T> {
        let len = match self.interior_supernode_count() {
            0 => 0,
            count => self.interior_layout(count - 1).interior_end(),
        };
        l.truncate(len);
        l.shrink_to_fit();
        SideFactor { l }
    }

    /// Λ_h: the rows and columns of the separator in the factor `l` of K_h, dense
    /// (upper triangle zero).
    fn trailing_block<T: RealField + Copy>(&self, l: &[T]) -> Mat<T> {
        let from = self.interior;
        let s = self.dofs.len() - from;
        let mut out = Mat::<T>::zeros(s, s);
        let llt = SupernodalLltRef::new(self.supernodal(), l);
        for k in 0..self.supernodal().n_supernodes() {
            let node = llt.supernode(k);
            let (start, block) = (node.start(), node.val());
            let width = block.ncols();
            for c in from.saturating_sub(start)..width {
                let j = start + c - from;
                for r in c..width {
                    out[(start + r - from, j)] = block[(r, c)];
                }
                for (q, &i) in node.pattern().iter().enumerate() {
                    out[(i - from, j)] = block[(width + q, c)];
                }
            }
        }
        out
    }

    /// This side's rows of the column-major block `rhs` (n rows), zero in the
    /// separator's rows.
    fn gather<T: RealField + Copy>(&self, rhs: &[T], n: usize, k: usize) -> Mat<T> {
        Mat::from_fn(self.dofs.len(), k, |i, j| {
            if i < self.interior {
                rhs[j * n + self.dofs[i]]
            } else {
                T::zero_impl()
            }
        })
    }

    /// Number of supernodes with interior columns (they come first).
    fn interior_supernode_count(&self) -> usize {
        self.supernodal()
            .supernode_begin()
            .partition_point(|&start| start < self.interior)
    }

    /// Where supernode `k`'s block of L lies and which of its columns are interior.
    fn interior_layout(&self, k: usize) -> SupernodeLayout<'_> {
        let sym = self.supernodal();
        let (start, end) = (sym.supernode_begin()[k], sym.supernode_end()[k]);
        let pattern = &sym.row_idx()[sym.col_ptr_for_row_idx()[k]..][..sym_pattern_len(sym, k)];
        SupernodeLayout {
            start,
            width: end - start,
            interior: (end - start).min(self.interior - start),
            rows: end - start + pattern.len(),
            offset: sym.col_ptr_for_val()[k],
            pattern,
        }
    }

    /// The supernodes with interior columns, in elimination order: for each, the
    /// interior columns of its block of L (in `l`, which may hold only these
    /// columns of the last one) and its layout.
    fn interior_supernodes<'a, T: RealField + Copy>(
        &'a self,
        l: &'a [T],
    ) -> impl DoubleEndedIterator<Item = (MatRef<'a, T>, SupernodeLayout<'a>)> + 'a {
        (0..self.interior_supernode_count()).map(move |k| {
            let s = self.interior_layout(k);
            let values = &l[s.offset..s.interior_end()];
            (
                MatRef::from_column_major_slice(values, s.rows, s.interior),
                s,
            )
        })
    }

    /// x ← L_h⁻¹ x over the interior columns: the interior rows become y_h and
    /// the separator's rows (zero before) −W_hᵀ y_h. faer's supernodal loop
    /// (`l_solve_with_conj`) over the interior supernodes only.
    fn forward<T: RealField + Copy>(&self, l: &[T], mut x: MatMut<'_, T>, tmp: &mut Mat<T>) {
        let k = x.ncols();
        for (block, s) in self.interior_supernodes(l) {
            let (start, c) = (s.start, s.interior);
            let (top, below) = block.split_at_row(c);
            solve_lower_triangular_in_place(top, x.rb_mut().subrows_mut(start, c), Par::Seq);
            let mut t = tmp.as_mut().submatrix_mut(0, 0, below.nrows(), k);
            matmul(
                t.rb_mut(),
                Accum::Replace,
                below,
                x.rb().subrows(start, c),
                T::one_impl(),
                Par::Seq,
            );
            for (q, i) in s.rows_below().enumerate() {
                for j in 0..k {
                    x[(i, j)] -= t[(q, j)];
                }
            }
        }
    }

    /// x ← L_h⁻ᵀ x over the interior columns, the separator's rows holding x_S:
    /// the interior rows become L_h⁻ᵀ (y_h − W_h x_S).
    fn backward<T: RealField + Copy>(&self, l: &[T], mut x: MatMut<'_, T>, tmp: &mut Mat<T>) {
        let k = x.ncols();
        for (block, s) in self.interior_supernodes(l).rev() {
            let (start, c) = (s.start, s.interior);
            let (top, below) = block.split_at_row(c);
            let mut t = tmp.as_mut().submatrix_mut(0, 0, below.nrows(), k);
            for (q, i) in s.rows_below().enumerate() {
                for j in 0..k {
                    t[(q, j)] = x[(i, j)];
                }
            }
            matmul(
                x.rb_mut().subrows_mut(start, c),
                Accum::Add,
                below.transpose(),
                t.rb(),
                -T::one_impl(),
                Par::Seq,
            );
            solve_upper_triangular_in_place(
                top.transpose(),
                x.rb_mut().subrows_mut(start, c),
                Par::Seq,
            );
        }
    }

    /// Scratch for [`Self::forward`] and [`Self::backward`] with `k` columns.
    fn scratch<T: RealField + Copy>(&self, k: usize) -> Mat<T> {
        Mat::zeros(self.max_rows, k)
    }
}

/// A supernode's block of L: its first column, width and pattern (the rows below
/// its own columns), the offset of its values, its row count and how many of its
/// columns are interior.
#[derive(Debug, Clone, Copy)]
struct SupernodeLayout<'a> {
    start: usize,
    width: usize,
    interior: usize,
    rows: usize,
    offset: usize,
    pattern: &'a [usize],
}

impl SupernodeLayout<'_> {
    /// The end, in the values of L, of the interior columns of this block.
    fn interior_end(&self) -> usize {
        self.offset + self.rows * self.interior
    }

    /// The rows of L below the interior columns' diagonal block, in block order:
    /// the supernode's own non-interior columns, then its pattern.
    fn rows_below(&self) -> impl Iterator<Item = usize> + '_ {
        (self.start + self.interior..self.start + self.width).chain(self.pattern.iter().copied())
    }
}

/// The supernodal structure of a symbolic factor computed with
/// `FORCE_SUPERNODAL`.
fn supernodal(cholesky: &SymbolicCholesky<usize>) -> &SymbolicSupernodalCholesky<usize> {
    match cholesky.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => s,
        SymbolicCholeskyRaw::Simplicial(_) => unreachable!("forced supernodal"),
    }
}

/// Number of pattern rows (below its own columns) of supernode `s`.
fn sym_pattern_len(sym: &SymbolicSupernodalCholesky<usize>, s: usize) -> usize {
    sym.col_ptr_for_row_idx()[s + 1] - sym.col_ptr_for_row_idx()[s]
}

/// One side's numeric factor: the interior columns of L of K_h.
#[derive(Debug, Clone)]
struct SideFactor<T> {
    l: Vec<T>,
}

/// A numeric sparse Cholesky factor L Lᵀ in the precision of `T`, by halves
/// (shares the symbolic part).
#[derive(Debug, Clone)]
pub struct SparseLlt<T> {
    symbolic: std::sync::Arc<SymbolicFactor>,
    sides: Vec<SideFactor<T>>,
    /// L_S (lower triangle; empty for a single side).
    separator: Mat<T>,
}

impl<T: RealField + Copy> SparseLlt<T> {
    /// Overwrites `rhs` with A⁻¹ rhs, `rhs` a column-major block of
    /// `rhs.len() / n` right-hand sides: the supernodal triangular solves then read
    /// L once for the whole block (dense level-3 kernels on each supernode). The two
    /// sides are solved on two threads, each sequentially: a supernode is too small
    /// for threads inside it (on the shared 2 cores a 12-column solve took 3.1 s of
    /// CPU sequentially and 8.0 s on two threads).
    pub fn solve_in_place(&self, rhs: &mut [T]) {
        let sym = &*self.symbolic;
        let n = sym.nrows();
        assert_eq!(rhs.len() % n.max(1), 0, "a block of whole columns");
        let k = rhs.len() / n.max(1);
        let mut parts: Vec<Mat<T>> = {
            let rhs = &*rhs;
            sym.sides
                .par_iter()
                .zip(&self.sides)
                .map(|(h, f)| {
                    let mut x = h.gather(rhs, n, k);
                    h.forward(&f.l, x.as_mut(), &mut h.scratch(k));
                    x
                })
                .collect()
        };
        let s = sym.separator.len();
        if s > 0 {
            // L_S L_Sᵀ x_S = b_S − Σ W_hᵀ y_h, then x_S into each side's rows.
            let mut xs = Mat::from_fn(s, k, |i, j| rhs[j * n + sym.separator[i]]);
            for (h, x) in sym.sides.iter().zip(&parts) {
                xs += x.as_ref().subrows(h.interior, s);
            }
            solve_lower_triangular_in_place(self.separator.as_ref(), xs.as_mut(), Par::Seq);
            solve_upper_triangular_in_place(self.separator.transpose(), xs.as_mut(), Par::Seq);
            for (h, x) in sym.sides.iter().zip(&mut parts) {
                x.as_mut().subrows_mut(h.interior, s).copy_from(&xs);
            }
            for j in 0..k {
                for (i, &g) in sym.separator.iter().enumerate() {
                    rhs[j * n + g] = xs[(i, j)];
                }
            }
        }
        parts
            .par_iter_mut()
            .zip(&sym.sides)
            .zip(&self.sides)
            .for_each(|((x, h), f)| h.backward(&f.l, x.as_mut(), &mut h.scratch(k)));
        for (x, h) in parts.iter().zip(&sym.sides) {
            for j in 0..k {
                for (i, &g) in h.dofs[..h.interior].iter().enumerate() {
                    rhs[j * n + g] = x[(i, j)];
                }
            }
        }
    }

    /// Number of stored values of L: the interior columns of the sides and the
    /// separator's dense block.
    pub fn nnz(&self) -> usize {
        self.sides.iter().map(|f| f.l.len()).sum::<usize>() + self.separator.nrows().pow(2)
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// The 1-D Laplacian tridiag(−1, 2 + shift, −1) on n points, both triangles.
    fn laplacian(n: usize, shift: f64) -> (SymbolicSparseColMat<usize>, Vec<f64>) {
        let (mut col_ptr, mut row_idx, mut val) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in j.saturating_sub(1)..(j + 2).min(n) {
                row_idx.push(i);
                val.push(if i == j { 2.0 + shift } else { -1.0 });
            }
            col_ptr.push(row_idx.len());
        }
        (
            SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
            val,
        )
    }

    /// The symbolic factor of a 9-point chain split at its middle point: each side
    /// is one half of the chain, the separator the middle point, in the order
    /// [left, right, middle] (a permutation the factor undoes).
    fn split_at_the_middle(pattern: &SymbolicSparseColMat<usize>) -> Arc<SymbolicFactor> {
        let fwd: Vec<usize> = (0..4).chain(5..9).chain([4]).collect();
        let mut inv = vec![0; fwd.len()];
        for (new, &old) in fwd.iter().enumerate() {
            inv[old] = new;
        }
        let dissection = Dissection {
            fwd,
            inv,
            interiors: vec![4, 4],
        };
        Arc::new(SymbolicFactor::new(pattern.as_ref(), &dissection).unwrap())
    }

    /// The halves and the separator's block solve the whole system.
    #[test]
    fn halves_and_their_separator_solve_the_whole_system() {
        let n = 9;
        let (pattern, values) = laplacian(n, 0.1);
        let symbolic = split_at_the_middle(&pattern);
        let factor = symbolic.factor(&values).unwrap();
        // Two right-hand sides made from known solutions x = A⁻¹ b.
        let x: Vec<f64> = (0..2 * n).map(|i| ((i * 37 % 11) as f64) - 5.0).collect();
        let mut b = vec![0.0; 2 * n];
        for c in 0..2 {
            for j in 0..n {
                for p in pattern.col_ptr()[j]..pattern.col_ptr()[j + 1] {
                    b[c * n + pattern.row_idx()[p]] += values[p] * x[c * n + j];
                }
            }
        }
        factor.solve_in_place(&mut b);
        for (got, want) in b.iter().zip(&x) {
            assert!((got - want).abs() < 1e-12, "{got} against {want}");
        }
    }

    /// A matrix that is not positive definite is refused in its separator block
    /// when both sides are: tridiag(−1, 1.8, −1) on 9 points has
    /// λ_min = 1.8 − 2 cos(π/10) < 0, its 5-point principal submatrices
    /// λ_min = 1.8 − 2 cos(π/6) > 0.
    #[test]
    fn an_indefinite_separator_block_is_an_error() {
        let (pattern, values) = laplacian(9, -0.2);
        let symbolic = split_at_the_middle(&pattern);
        match symbolic.factor(&values) {
            Err(SolidError::NotPositiveDefinite(m)) => assert!(m.contains("separator"), "{m}"),
            other => panic!(
                "expected a non-positive separator pivot, got {:?}",
                other.map(|_| ())
            ),
        }
    }
}
