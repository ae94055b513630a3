//! Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina, Computing 56,
//! 1996, doi:10.1007/BF02238511) for symmetric positive definite operators, used as
//! a preconditioner of conjugate gradients: scalar ones (diffusion, [`Amg::new`]) and
//! vector ones with several unknowns per node and a given near-null space
//! (elasticity with its six rigid-body modes, [`Amg::with_near_null_space`]).
//!
//! Vector problems are coarsened on nodes: the strength graph is that of the
//! amalgamated matrix, ‖A_IJ‖_F for the block of nodes I and J (Vaněk, Brezina &
//! Mandel, Numer. Math. 88, 2001, doi:10.1007/PL00005446); the tentative prolongator
//! of each aggregate is the orthonormal factor Q of the aggregate's rows of the
//! near-null space B = Q R (modified Gram–Schmidt, dependent columns dropped), and R
//! is the near-null space of the coarse level, whose nodes are the aggregates. The
//! prolongator is smoothed with A itself (lumping weak couplings onto the diagonal
//! would not keep the rotations in the range of P).
//!
//! Set-up, level by level: the strength graph keeps the negative couplings within a
//! factor θ of the strongest one (see `strength`); nodes are grouped into
//! aggregates in the standard three passes (whole strong neighbourhoods, then
//! stragglers join a neighbouring aggregate, then the rest form new ones); the
//! tentative prolongator T carries the constant (the null space of the diffusion
//! operator without Dirichlet rows) on each aggregate; it is smoothed by one damped
//! Jacobi step of the filtered operator A_F (weak couplings lumped onto the
//! diagonal), P = (I − ω D_F⁻¹A_F) T with ω = 4 / (3 ρ(D_F⁻¹A_F)); the coarse
//! operator is the Galerkin product Pᵀ A P. The coarsest level is factorised
//! (sparse Cholesky). ρ is bounded by Gershgorin's theorem.
//!
//! Cycle: a symmetric V(1,1) cycle with a Chebyshev polynomial smoother in D⁻¹A on
//! [ρ/30, ρ] (Adams, Brezina, Hu & Tuminaro, J. Comput. Phys. 188, 2003,
//! doi:10.1016/S0021-9991(03)00194-3), the same polynomial before and after the
//! coarse correction, so the preconditioner is symmetric positive definite as CG
//! requires. Every step is parallel over rows and deterministic.

use std::borrow::Cow;

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use rayon::prelude::*;

use super::csr::{axpy, dot, CsrMatrix};

/// Set-up parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmgOptions {
    /// Strength-of-connection threshold θ (relative to the strongest coupling).
    pub strength: f64,
    /// Size at or below which a level is factorised directly.
    pub max_coarse: usize,
    pub max_levels: usize,
    /// Degree of the Chebyshev smoother (matrix–vector products per smoothing).
    pub smoother_degree: usize,
}

impl Default for AmgOptions {
    fn default() -> Self {
        Self {
            strength: 0.25,
            max_coarse: 400,
            max_levels: 25,
            smoother_degree: 3,
        }
    }
}

/// Set-up failures.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AmgError {
    #[error("the coarsest operator ({0} unknowns) is not positive definite")]
    NotPositiveDefinite(usize),
    #[error("a diagonal entry of the operator is not positive (row {0})")]
    Diagonal(usize),
    #[error(
        "the near-null space must be non-empty vectors of the operator's {unknowns} unknowns, \
         a whole number of nodes of {node_size}"
    )]
    NearNullSpace { unknowns: usize, node_size: usize },
}

/// One level: its operator, the transfer to the next coarser one, and the smoother.
struct Level {
    a: CsrMatrix,
    p: CsrMatrix,
    r: CsrMatrix,
    inv_diag: Vec<f64>,
    /// Upper estimate of ρ(D⁻¹A).
    rho: f64,
    /// The coarse level's near-null space (vector problems only).
    coarse_null: Option<Vec<Vec<f64>>>,
}

/// The multigrid hierarchy of one operator.
pub struct Amg {
    levels: Vec<Level>,
    coarse: Llt<usize, f64>,
    coarse_n: usize,
    degree: usize,
}

/// Sizes of the hierarchy.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AmgStats {
    /// Unknowns per level, finest first (the last is the factorised one).
    pub sizes: Vec<usize>,
    /// Σ nnz(A_l) / nnz(A_0).
    pub operator_complexity: f64,
    /// Bytes held by all levels (matrices, transfers, coarse factor excluded).
    pub bytes: usize,
}

/// The Gershgorin bound ρ(D⁻¹A) ≤ max_i Σ_j |a_ij| / a_ii. (A power-iteration
/// estimate from a smooth start vector was tried: it fell short of the top of the
/// spectrum on stretched meshes, and the Chebyshev smoother then amplified the
/// modes beyond it; CG needed two to three times the iterations.)
fn spectral_bound(a: &CsrMatrix, inv_diag: &[f64]) -> f64 {
    (0..a.nrows)
        .into_par_iter()
        .map(|i| a.row(i).1.iter().map(|v| v.abs()).sum::<f64>() * inv_diag[i])
        .reduce(|| 0.0, f64::max)
}

/// Steps of the Lanczos estimate of ρ(D⁻¹A) for vector problems.
const LANCZOS_STEPS: usize = 20;

/// ρ(D⁻¹A) for vector problems: the largest Ritz value of D^{-1/2} A D^{-1/2} after
/// [`LANCZOS_STEPS`] Lanczos steps from a fixed pseudo-random start, times 1.1
/// (the Ritz value approaches ρ from below), capped by the Gershgorin bound. The
/// Gershgorin bound alone overestimates ρ several times for elasticity (blocks of
/// mixed sign), which left the smoother and the prolongator smoothing too weak.
fn lanczos_bound(a: &CsrMatrix, inv_diag: &[f64]) -> f64 {
    let n = a.nrows;
    let gershgorin = spectral_bound(a, inv_diag);
    let s: Vec<f64> = inv_diag.iter().map(|d| d.sqrt()).collect();
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut v: Vec<f64> = (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let norm = dot(&v, &v).sqrt();
    v.iter_mut().for_each(|x| *x /= norm);
    let (mut v_old, mut w, mut tmp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    for k in 0..LANCZOS_STEPS.min(n) {
        tmp.iter_mut()
            .zip(&v)
            .zip(&s)
            .for_each(|((t, x), si)| *t = x * si);
        a.matvec(&tmp, &mut w);
        w.iter_mut().zip(&s).for_each(|(x, si)| *x *= si);
        let al = dot(&w, &v);
        let b_prev = if k == 0 { 0.0 } else { beta[k - 1] };
        w.iter_mut()
            .zip(&v)
            .zip(&v_old)
            .for_each(|((x, vi), vo)| *x -= al * vi + b_prev * vo);
        alpha.push(al);
        let b = dot(&w, &w).sqrt();
        if b.is_nan() || b <= 1e-12 * al.abs() {
            break;
        }
        beta.push(b);
        std::mem::swap(&mut v_old, &mut v);
        v.iter_mut().zip(&w).for_each(|(x, wi)| *x = wi / b);
    }
    let m = alpha.len();
    let t = nalgebra::DMatrix::from_fn(m, m, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    let top = nalgebra::SymmetricEigen::new(t)
        .eigenvalues
        .iter()
        .copied()
        .fold(0.0, f64::max);
    if top > 0.0 && top.is_finite() {
        (1.1 * top).min(gershgorin)
    } else {
        gershgorin
    }
}

/// The strength mask of every stored entry: j ≠ i is strongly connected to i when
/// s_ij = −a_ij / √(a_ii a_jj) ≥ θ min(m_i, m_j), m_i = max_k s_ik (relative to the
/// strongest coupling of either row, so that a 27-point stencil, whose couplings are
/// all small against the diagonal, still coarsens, and stretched cells aggregate
/// along their strong direction; positive couplings are weak).
fn strength(a: &CsrMatrix, diag: &[f64], theta: f64) -> Vec<bool> {
    let scaled = |i: usize, k: usize| {
        let j = a.col[k] as usize;
        if j == i {
            0.0
        } else {
            -a.val[k] / (diag[i] * diag[j]).sqrt()
        }
    };
    let row_max: Vec<f64> = (0..a.nrows)
        .into_par_iter()
        .map(|i| {
            (a.row_ptr[i]..a.row_ptr[i + 1])
                .map(|k| scaled(i, k))
                .fold(0.0, f64::max)
        })
        .collect();
    (0..a.nrows)
        .flat_map(|i| (a.row_ptr[i]..a.row_ptr[i + 1]).map(move |k| (i, k)))
        .map(|(i, k)| {
            let sk = scaled(i, k);
            sk > 0.0 && sk >= theta * row_max[i].min(row_max[a.col[k] as usize])
        })
        .collect()
}

/// Aggregate of every node: the standard three passes on the strength graph
/// (whole strong neighbourhoods; stragglers join their strongest aggregated
/// neighbour's aggregate; the rest form new aggregates).
fn aggregate(a: &CsrMatrix, strong_mask: &[bool]) -> (Vec<u32>, usize) {
    let n = a.nrows;
    let strong = |i: usize| {
        (a.row_ptr[i]..a.row_ptr[i + 1])
            .filter(|&k| strong_mask[k])
            .map(|k| (a.col[k] as usize, a.val[k].abs()))
    };
    const NONE: u32 = u32::MAX;
    let mut agg = vec![NONE; n];
    let mut count = 0u32;
    for i in 0..n {
        if agg[i] == NONE && strong(i).all(|(j, _)| agg[j] == NONE) {
            agg[i] = count;
            strong(i).for_each(|(j, _)| agg[j] = count);
            count += 1;
        }
    }
    let first = agg.clone();
    for (i, a_i) in agg.iter_mut().enumerate() {
        if *a_i == NONE {
            let best = strong(i)
                .filter(|&(j, _)| first[j] != NONE)
                .max_by(|x, y| x.1.total_cmp(&y.1));
            if let Some((j, _)) = best {
                *a_i = first[j];
            }
        }
    }
    for i in 0..n {
        if agg[i] == NONE {
            agg[i] = count;
            for (j, _) in strong(i) {
                if agg[j] == NONE {
                    agg[j] = count;
                }
            }
            count += 1;
        }
    }
    (agg, count as usize)
}

/// A with the weak couplings dropped and added to the diagonal (row sums, hence the
/// constant, are kept).
fn filtered(a: &CsrMatrix, strong_mask: &[bool]) -> CsrMatrix {
    let rows = (0..a.nrows)
        .map(|i| {
            let mut lumped = 0.0;
            let mut row = Vec::new();
            let s = a.row_ptr[i]..a.row_ptr[i + 1];
            for ((&c, &v), &strong) in a.col[s.clone()]
                .iter()
                .zip(&a.val[s.clone()])
                .zip(&strong_mask[s])
            {
                if c as usize == i || strong {
                    row.push((c, v));
                } else {
                    lumped += v;
                }
            }
            if let Some(d) = row.iter_mut().find(|e| e.0 as usize == i) {
                d.1 += lumped;
            }
            row
        })
        .collect();
    CsrMatrix::from_rows(a.ncols, rows)
}

/// An upper estimate of ρ(D⁻¹A) from A and D⁻¹.
type Bound = fn(&CsrMatrix, &[f64]) -> f64;

/// P = (I − ω D⁻¹A) T with ω = 4 / (3 ρ(D⁻¹A)) (every entry of T lies in the
/// pattern of A T, as A has its diagonal).
fn smoothed_prolongator(a: &CsrMatrix, t: &CsrMatrix, rho: Bound) -> Result<CsrMatrix, AmgError> {
    let inv_diag = inverse_diagonal(a)?;
    let rho = rho(a, &inv_diag);
    let mut p = a.mul(t);
    let omega = 4.0 / (3.0 * rho);
    for (i, &inv) in inv_diag.iter().enumerate() {
        let s = p.row_ptr[i]..p.row_ptr[i + 1];
        let (cols, vals) = (&p.col[s.clone()], &mut p.val[s]);
        vals.iter_mut().for_each(|v| *v *= -omega * inv);
        let (tc, tv) = t.row(i);
        for (c, v) in tc.iter().zip(tv) {
            if let Ok(k) = cols.binary_search(c) {
                vals[k] += v;
            }
        }
    }
    Ok(p)
}

fn inverse_diagonal(a: &CsrMatrix) -> Result<Vec<f64>, AmgError> {
    a.diagonal()
        .iter()
        .enumerate()
        .map(|(i, &d)| {
            if d > 0.0 && d.is_finite() {
                Ok(1.0 / d)
            } else {
                Err(AmgError::Diagonal(i))
            }
        })
        .collect()
}

fn factorise(a: &CsrMatrix) -> Result<Llt<usize, f64>, AmgError> {
    let n = a.nrows;
    let triplets: Vec<Triplet<usize, usize, f64>> = (0..n)
        .flat_map(|r| {
            let (cols, vals) = a.row(r);
            cols.iter()
                .zip(vals)
                .map(move |(&c, &v)| Triplet::new(r, c as usize, v))
        })
        .collect();
    SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .ok()
        .and_then(|m| m.sp_cholesky(Side::Lower).ok())
        .ok_or(AmgError::NotPositiveDefinite(n))
}

/// Unknowns grouped into nodes with a near-null space (vector problems).
#[derive(Clone)]
struct Blocks {
    /// Node i holds unknowns `ptr[i]..ptr[i + 1]`.
    ptr: Vec<usize>,
    /// Near-null-space vectors (columns of B), each of the level's length.
    null: Vec<Vec<f64>>,
}

/// The amalgamated node matrix of `a`: diagonal ‖A_II‖_F, off-diagonal −‖A_IJ‖_F, so
/// that [`strength`] reads the block measure ‖A_IJ‖_F / √(‖A_II‖_F ‖A_JJ‖_F).
fn node_graph(a: &CsrMatrix, blocks: &Blocks) -> CsrMatrix {
    let nodes = blocks.ptr.len() - 1;
    let mut owner = vec![0u32; a.nrows];
    for i in 0..nodes {
        owner[blocks.ptr[i]..blocks.ptr[i + 1]].fill(i as u32);
    }
    let rows: Vec<Vec<(u32, f64)>> = (0..nodes)
        .into_par_iter()
        .with_min_len(256)
        .map_init(
            || (vec![usize::MAX; nodes], Vec::<(u32, f64)>::new()),
            |(slot, acc), i| {
                acc.clear();
                for r in blocks.ptr[i]..blocks.ptr[i + 1] {
                    let (cols, vals) = a.row(r);
                    for (&c, &v) in cols.iter().zip(vals) {
                        let j = owner[c as usize];
                        let s = &mut slot[j as usize];
                        if *s == usize::MAX {
                            *s = acc.len();
                            acc.push((j, v * v));
                        } else {
                            acc[*s].1 += v * v;
                        }
                    }
                }
                let mut row: Vec<(u32, f64)> = acc
                    .iter()
                    .map(|&(j, s2)| {
                        slot[j as usize] = usize::MAX;
                        (
                            j,
                            if j as usize == i {
                                s2.sqrt()
                            } else {
                                -s2.sqrt()
                            },
                        )
                    })
                    .collect();
                row.sort_unstable_by_key(|e| e.0);
                row
            },
        )
        .collect();
    CsrMatrix::from_rows(nodes, rows)
}

/// An aggregate's unknowns, the columns of Q and the rows of R.
type LocalQr = (Vec<usize>, Vec<Vec<f64>>, Vec<Vec<f64>>);

/// The tentative prolongator of the aggregates `agg` (of nodes) for a near-null
/// space: per aggregate, B_a = Q_a R_a by modified Gram–Schmidt (two passes; a column
/// whose remainder is below 10⁻¹⁰ of its norm is dropped). Returns T (rows of
/// Q_a) and the coarse level (one node per aggregate that kept a column, R_a rows
/// as its near-null space).
fn tentative(blocks: &Blocks, agg: &[u32], nc: usize) -> (CsrMatrix, Blocks) {
    let n = *blocks.ptr.last().unwrap_or(&0);
    let k = blocks.null.len();
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); nc];
    for (node, &a) in agg.iter().enumerate() {
        members[a as usize].extend(blocks.ptr[node]..blocks.ptr[node + 1]);
    }
    let local: Vec<LocalQr> = members
        .into_par_iter()
        .map(|dofs| {
            let cols: Vec<Vec<f64>> = blocks
                .null
                .iter()
                .map(|b| dofs.iter().map(|&d| b[d]).collect())
                .collect();
            let q = orthonormal_columns(&cols);
            let r = q
                .iter()
                .map(|qj| cols.iter().map(|c| local_dot(qj, c)).collect())
                .collect();
            (dofs, q, r)
        })
        .collect();
    let mut rows: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    let mut ptr = vec![0usize];
    let mut null = vec![Vec::new(); k];
    for (dofs, q, r) in &local {
        if q.is_empty() {
            continue;
        }
        let base = *ptr.last().unwrap_or(&0);
        for (pos, &d) in dofs.iter().enumerate() {
            rows[d] = q
                .iter()
                .enumerate()
                .map(|(j, qj)| ((base + j) as u32, qj[pos]))
                .collect();
        }
        for rj in r {
            for (c, v) in rj.iter().enumerate() {
                null[c].push(*v);
            }
        }
        ptr.push(base + q.len());
    }
    let coarse_n = *ptr.last().unwrap_or(&0);
    (CsrMatrix::from_rows(coarse_n, rows), Blocks { ptr, null })
}

fn local_dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// An orthonormal basis of the span of `cols` (modified Gram–Schmidt, twice).
fn orthonormal_columns(cols: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut q: Vec<Vec<f64>> = Vec::new();
    for c in cols {
        let norm0 = local_dot(c, c).sqrt();
        let mut v = c.clone();
        for _ in 0..2 {
            for qj in &q {
                let h = local_dot(qj, &v);
                v.iter_mut().zip(qj).for_each(|(vi, qi)| *vi -= h * qi);
            }
        }
        let norm = local_dot(&v, &v).sqrt();
        if norm0 > 0.0 && norm > 1e-10 * norm0 {
            v.iter_mut().for_each(|vi| *vi /= norm);
            q.push(v);
        }
    }
    q
}

/// The piecewise-constant tentative prolongator of a scalar problem.
fn constant_tentative(agg: &[u32], nc: usize) -> CsrMatrix {
    let n = agg.len();
    CsrMatrix {
        nrows: n,
        ncols: nc,
        row_ptr: (0..=n).collect(),
        col: agg.to_vec(),
        val: vec![1.0; n],
    }
}

/// One coarsening step: the prolongator and the coarse blocks (None for scalar
/// problems), or None when the level does not coarsen enough.
fn coarsen(
    a: &CsrMatrix,
    blocks: Option<&Blocks>,
    theta: f64,
) -> Result<Option<(CsrMatrix, Option<Blocks>)>, AmgError> {
    let graph = match blocks {
        None => Cow::Borrowed(a),
        Some(b) => Cow::Owned(node_graph(a, b)),
    };
    let gdiag = graph.diagonal();
    let mask = strength(&graph, &gdiag, theta);
    let (agg, nc) = aggregate(&graph, &mask);
    if nc as f64 > 0.9 * graph.nrows as f64 {
        return Ok(None);
    }
    let (p, coarse_blocks) = match blocks {
        None => (
            smoothed_prolongator(
                &filtered(a, &mask),
                &constant_tentative(&agg, nc),
                spectral_bound,
            )?,
            None,
        ),
        Some(b) => {
            let (t, cb) = tentative(b, &agg, nc);
            (smoothed_prolongator(a, &t, lanczos_bound)?, Some(cb))
        }
    };
    if p.ncols == 0 || p.ncols as f64 > 0.9 * a.nrows as f64 {
        return Ok(None);
    }
    Ok(Some((p, coarse_blocks)))
}

impl Amg {
    /// Builds the hierarchy of the SPD scalar operator `a` (near-null space: the
    /// constant).
    pub fn new(a: CsrMatrix, opts: &AmgOptions) -> Result<Self, AmgError> {
        Self::build(a, None, opts)
    }

    /// Builds the hierarchy of the SPD operator `a` with `node_size` unknowns per
    /// node (consecutive) and the near-null-space vectors `null` (e.g. the rigid-body
    /// modes of elasticity; rows of constrained unknowns should be zero).
    pub fn with_near_null_space(
        a: CsrMatrix,
        node_size: usize,
        null: Vec<Vec<f64>>,
        opts: &AmgOptions,
    ) -> Result<Self, AmgError> {
        let node_size = node_size.max(1);
        if a.nrows % node_size != 0 || null.is_empty() || null.iter().any(|b| b.len() != a.nrows) {
            return Err(AmgError::NearNullSpace {
                unknowns: a.nrows,
                node_size,
            });
        }
        let ptr = (0..=a.nrows / node_size).map(|i| node_size * i).collect();
        Self::build(a, Some(Blocks { ptr, null }), opts)
    }

    fn build(a: CsrMatrix, blocks: Option<Blocks>, opts: &AmgOptions) -> Result<Self, AmgError> {
        let mut levels = Vec::new();
        let (mut a, mut blocks) = (a, blocks);
        while a.nrows > opts.max_coarse && levels.len() + 1 < opts.max_levels {
            let inv_diag = inverse_diagonal(&a)?;
            let Some((p, coarse_blocks)) = coarsen(&a, blocks.as_ref(), opts.strength)? else {
                break;
            };
            let rho = match blocks {
                None => spectral_bound(&a, &inv_diag),
                Some(_) => lanczos_bound(&a, &inv_diag),
            };
            let r = p.transpose();
            let coarse = r.mul(&a.mul(&p));
            levels.push(Level {
                a,
                p,
                r,
                inv_diag,
                rho,
                coarse_null: coarse_blocks.as_ref().map(|b| b.null.clone()),
            });
            a = coarse;
            blocks = coarse_blocks;
        }
        let coarse_n = a.nrows;
        let coarse = factorise(&a)?;
        Ok(Self {
            levels,
            coarse,
            coarse_n,
            degree: opts.smoother_degree.max(1),
        })
    }

    /// The prolongator from level `l + 1` to level `l` (0: finest), if any.
    pub fn prolongator(&self, l: usize) -> Option<&CsrMatrix> {
        self.levels.get(l).map(|level| &level.p)
    }

    /// The near-null space of level `l + 1` (vector problems), if any: P_l maps
    /// it onto that of level l where A_l annihilates it (see the module doc).
    pub fn coarse_near_null_space(&self, l: usize) -> Option<&[Vec<f64>]> {
        self.levels.get(l)?.coarse_null.as_deref()
    }

    /// Number of unknowns of the finest level.
    pub fn dim(&self) -> usize {
        self.levels.first().map_or(self.coarse_n, |l| l.a.nrows)
    }

    /// Level sizes, operator complexity and memory.
    pub fn stats(&self) -> AmgStats {
        let mut sizes: Vec<usize> = self.levels.iter().map(|l| l.a.nrows).collect();
        sizes.push(self.coarse_n);
        let nnz: Vec<usize> = self.levels.iter().map(|l| l.a.nnz()).collect();
        let total: usize = nnz.iter().sum();
        AmgStats {
            sizes,
            operator_complexity: total as f64 / nnz.first().copied().unwrap_or(1).max(1) as f64,
            bytes: self
                .levels
                .iter()
                .map(|l| l.a.bytes() + l.p.bytes() + l.r.bytes() + 16 * l.a.nrows)
                .sum(),
        }
    }

    /// z = M⁻¹ r: one V-cycle from a zero guess.
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        z.copy_from_slice(&self.cycle(0, r));
    }

    fn cycle(&self, l: usize, b: &[f64]) -> Vec<f64> {
        let Some(level) = self.levels.get(l) else {
            let rhs = Mat::from_fn(b.len(), 1, |i, _| b[i]);
            let x = self.coarse.solve(&rhs);
            return (0..b.len()).map(|i| x[(i, 0)]).collect();
        };
        let n = b.len();
        let mut x = vec![0.0; n];
        self.smooth(level, &mut x, b, true);
        let mut res = vec![0.0; n];
        level.a.matvec(&x, &mut res);
        res.par_iter_mut()
            .zip(b.par_iter())
            .with_min_len(4096)
            .for_each(|(r, bi)| *r = bi - *r);
        let mut bc = vec![0.0; level.r.nrows];
        level.r.matvec(&res, &mut bc);
        let xc = self.cycle(l + 1, &bc);
        level.p.matvec(&xc, &mut res);
        axpy(1.0, &res, &mut x);
        self.smooth(level, &mut x, b, false);
        x
    }

    /// Chebyshev iteration for A x = b preconditioned by D on [ρ/30, ρ] (Saad,
    /// Iterative Methods for Sparse Linear Systems, 2nd ed., Algorithm 12.1).
    fn smooth(&self, level: &Level, x: &mut [f64], b: &[f64], x_is_zero: bool) {
        let n = b.len();
        let (lo, hi) = (level.rho / 30.0, level.rho);
        let (theta, delta) = (0.5 * (hi + lo), 0.5 * (hi - lo));
        let sigma = theta / delta;
        let mut rho = 1.0 / sigma;
        let mut ad = vec![0.0; n];
        let mut r: Vec<f64> = if x_is_zero {
            b.to_vec()
        } else {
            level.a.matvec(x, &mut ad);
            b.iter().zip(&ad).map(|(bi, ai)| bi - ai).collect()
        };
        r.iter_mut().zip(&level.inv_diag).for_each(|(v, d)| *v *= d);
        let mut d: Vec<f64> = r.iter().map(|v| v / theta).collect();
        for k in 0..self.degree {
            axpy(1.0, &d, x);
            if k + 1 == self.degree {
                break;
            }
            level.a.matvec(&d, &mut ad);
            let rho_new = 1.0 / (2.0 * sigma - rho);
            let (c1, c2) = (rho_new * rho, 2.0 * rho_new / delta);
            r.par_iter_mut()
                .zip(d.par_iter_mut())
                .zip(ad.par_iter().zip(level.inv_diag.par_iter()))
                .with_min_len(4096)
                .for_each(|((ri, di), (ai, inv))| {
                    *ri -= ai * inv;
                    *di = c1 * *di + c2 * *ri;
                });
            rho = rho_new;
        }
    }
}
