//! LOBPCG: the lowest eigenpairs of K x = λ M x with a preconditioner T ≈ K⁻¹
//! (Knyazev, SIAM J. Sci. Comput. 23 (2001) 517–541, doi:10.1137/S1064827500366124).
//!
//! Each iteration takes the Rayleigh–Ritz pairs of (K, M) on span[X, W, P]: X the
//! current block, W = T R the preconditioned residuals R = K X − M X Θ, P the last
//! step. The Rayleigh–Ritz step uses the exact K and M in double precision, so T
//! only has to point the right way. With the single-precision Cholesky factor as T
//! (`[solid] solver = "mixed"`) an iteration costs one block solve in single
//! precision, where shift-invert Lanczos needs ≈ 10 preconditioned CG iterations
//! for every basis vector. The basis is M-orthonormalised through the eigen-
//! decomposition of its Gram matrix, dropping numerically dependent directions
//! (SVQB: Stathopoulos & Wu, SIAM J. Sci. Comput. 23 (2002) 2165–2182), so it may
//! lose rank near convergence without breaking down.

use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef};
use nalgebra::{DMatrix, SymmetricEigen};

use super::modal::{random_vector, Eigenpairs};
use super::supports::dot;
use super::SolidError;
use crate::linalg::Halving;

/// Iterations without the worst residual halving after which LOBPCG stops at its
/// rounding floor, if that lies below [`FLOOR_MAX`] (twice as many above it end
/// the iteration with an error). The floor of
/// ‖T (K x − λ M x)‖_M is the rounding of K x against λ M x, ≈ ε λ_max/λ₁: on a
/// clamped–free rod of the paper's size (D = 3 mm, coarse mesh) it is 2–9·10⁻¹⁰,
/// above the 10⁻¹⁰ tolerance, reached after 5 iterations and held for 200.
const STALL: usize = 8;
/// The highest rounding floor accepted: the eigenvalues are then within ≈ 10⁻¹⁴
/// (the square of the residual) and the shapes within 10⁻⁷.
const FLOOR_MAX: f64 = 1e-7;

/// The pencil (K, M) on the working space, with its preconditioner.
pub trait Pencil: Sync {
    fn dim(&self) -> usize;
    /// Y = K X for a column-major block X.
    fn stiffness(&self, x: &[f64], y: &mut [f64]);
    /// Y = M X for a column-major block X.
    fn mass(&self, x: &[f64], y: &mut [f64]);
    /// X ← T X ≈ K⁻¹ X, restricted to the working space (supports, deflated modes).
    fn precondition(&self, x: &mut [f64]) -> Result<(), SolidError>;
}

/// LOBPCG parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LobpcgOptions {
    /// Eigenpairs wanted.
    pub modes: usize,
    /// Extra block columns: the last wanted pair converges at the rate set by the
    /// gap to the first unwanted one, which the guard columns widen.
    pub guard: usize,
    /// Convergence: ‖T (K x − λ M x)‖_M ≤ tol for every wanted pair (‖x‖_M = 1).
    /// With T = K⁻¹ this is the shift-invert Lanczos test of [`super::modal`],
    /// ‖K⁻¹M x − x/λ‖_M ≤ tol/λ; the single-precision T is within ≈ 20 % of it.
    pub tol: f64,
    pub max_iterations: usize,
    /// Seed of the random start block.
    pub seed: u64,
}

impl LobpcgOptions {
    pub fn new(modes: usize) -> Self {
        Self {
            modes,
            guard: 3,
            tol: 1e-10,
            max_iterations: 200,
            seed: 0x1b3_c0de,
        }
    }
}

/// A column-major block with its K and M images.
struct Block {
    x: Vec<f64>,
    kx: Vec<f64>,
    mx: Vec<f64>,
}

impl Block {
    fn new(op: &dyn Pencil, x: Vec<f64>) -> Self {
        let (mut kx, mut mx) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        op.stiffness(&x, &mut kx);
        op.mass(&x, &mut mx);
        Self { x, kx, mx }
    }

    fn cols(&self, n: usize) -> usize {
        self.x.len() / n
    }
}

/// Removes from the column-major block `y` its M-components along the
/// M-orthonormal block `x` (twice: one classical Gram–Schmidt pass loses
/// orthogonality once `y` is nearly in that span), so that the Rayleigh–Ritz basis
/// holds X exactly whatever directions of the rest it drops.
fn orthogonalize_against(y: &mut [f64], x: &Block, n: usize) {
    let (k, b) = (y.len() / n, x.cols(n));
    for _ in 0..2 {
        let mut coef = faer::Mat::<f64>::zeros(b, k);
        matmul(
            coef.as_mut(),
            Accum::Replace,
            MatRef::from_column_major_slice(&x.mx, n, b).transpose(),
            MatRef::from_column_major_slice(y, n, k),
            1.0,
            faer::get_global_parallelism(),
        );
        matmul(
            MatMut::from_column_major_slice_mut(y, n, k),
            Accum::Add,
            MatRef::from_column_major_slice(&x.x, n, b),
            coef.as_ref(),
            -1.0,
            faer::get_global_parallelism(),
        );
    }
}

/// The lowest `opts.modes` eigenpairs of (K, M), M-orthonormal, ascending.
pub fn lobpcg(op: &dyn Pencil, opts: LobpcgOptions) -> Result<Eigenpairs, SolidError> {
    let n = op.dim();
    let b = (opts.modes + opts.guard).min(n);
    if opts.modes == 0 || opts.modes > n {
        return Err(SolidError::Modal(format!(
            "{} modes requested from a {n}-DOF problem",
            opts.modes
        )));
    }
    let mut state = opts.seed;
    let mut start: Vec<f64> = (0..b).flat_map(|_| random_vector(n, &mut state)).collect();
    op.precondition(&mut start)?;
    let mut basis = vec![Block::new(op, start)];
    let mut progress = Halving::default();
    for it in 0..=opts.max_iterations {
        let (theta, c) = rayleigh_ritz(&basis, n, b)?;
        // Every block's images are computed afresh: images carried through the
        // combinations lose their accuracy as the blocks shrink near convergence
        // (the iteration diverged from a residual of 2e-6 on the coarse rod).
        let x = Block::new(op, combine(&basis, &c, n, 0));
        let p = (basis.len() > 1).then(|| combine(&basis[1..], &c, n, basis[0].cols(n)));
        // W = T R, R = K X − M X Θ.
        let mut w = x.kx.clone();
        for ((wj, mxj), t) in w.chunks_mut(n).zip(x.mx.chunks(n)).zip(&theta) {
            wj.iter_mut().zip(mxj).for_each(|(r, m)| *r -= t * m);
        }
        op.precondition(&mut w)?;
        let mut mw = vec![0.0; w.len()];
        op.mass(&w, &mut mw);
        let worst = w
            .chunks(n)
            .zip(mw.chunks(n))
            .take(opts.modes)
            .map(|(a, b)| dot(a, b).max(0.0).sqrt())
            .fold(0.0, f64::max);
        let since = progress.note(worst);
        if since >= 2 * STALL {
            return Err(SolidError::Modal(format!(
                "LOBPCG stalled at a residual of {:.1e} for {since} iterations (tolerance \
                 {:.0e}): the single-precision factor is too inaccurate for this stiffness; \
                 use `[solid] solver = \"direct\"`",
                progress.best(),
                opts.tol
            )));
        }
        if worst <= opts.tol || (since >= STALL && progress.best() <= FLOOR_MAX) {
            return Ok(Eigenpairs {
                omega2: theta[..opts.modes].to_vec(),
                vectors: x
                    .x
                    .chunks(n)
                    .take(opts.modes)
                    .map(<[f64]>::to_vec)
                    .collect(),
                basis: 0,
                lobpcg_iterations: Some(it),
            });
        }
        let rest: Vec<Block> = [Some(w), p]
            .into_iter()
            .flatten()
            .map(|mut y| {
                orthogonalize_against(&mut y, &x, n);
                Block::new(op, y)
            })
            .collect();
        basis = std::iter::once(x).chain(rest).collect();
    }
    Err(SolidError::Modal(format!(
        "LOBPCG did not converge to {} modes in {} iterations (tolerance {:.0e})",
        opts.modes, opts.max_iterations, opts.tol
    )))
}

/// Directions of the unit-diagonal Gram matrix with eigenvalues below this
/// fraction of its largest are numerically dependent and dropped.
const DEPENDENT: f64 = 1e-10;

/// Ritz values θ (the lowest `b`, ascending) and coefficients C (rows: the basis
/// columns in order) of (K, M) on the span of `basis`.
fn rayleigh_ritz(
    basis: &[Block],
    n: usize,
    b: usize,
) -> Result<(Vec<f64>, DMatrix<f64>), SolidError> {
    let gm = gram(basis, n, |blk| &blk.mx);
    let gk = gram(basis, n, |blk| &blk.kx);
    let m = gm.nrows();
    // Scale to unit diagonal, then keep the well-conditioned directions of G_M.
    let d: Vec<f64> = (0..m)
        .map(|i| {
            if gm[(i, i)] > 0.0 {
                gm[(i, i)].sqrt().recip()
            } else {
                0.0
            }
        })
        .collect();
    let scaled = DMatrix::from_fn(m, m, |i, j| gm[(i, j)] * d[i] * d[j]);
    let eig = SymmetricEigen::new(scaled);
    let top = eig.eigenvalues.iter().fold(0.0f64, |a, &v| a.max(v));
    let keep: Vec<usize> = (0..m)
        .filter(|&i| eig.eigenvalues[i] > DEPENDENT * top)
        .collect();
    if keep.len() < b {
        return Err(SolidError::Modal(format!(
            "LOBPCG basis lost rank ({} of {b} block columns independent)",
            keep.len()
        )));
    }
    let z = DMatrix::from_fn(m, keep.len(), |i, k| {
        d[i] * eig.eigenvectors[(i, keep[k])] / eig.eigenvalues[keep[k]].sqrt()
    });
    let a = z.transpose() * &gk * &z;
    let a = (&a + a.transpose()) * 0.5;
    let red = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..keep.len()).collect();
    order.sort_by(|&i, &j| red.eigenvalues[i].total_cmp(&red.eigenvalues[j]));
    let theta = order[..b].iter().map(|&i| red.eigenvalues[i]).collect();
    let s = DMatrix::from_fn(keep.len(), b, |i, j| red.eigenvectors[(i, order[j])]);
    Ok((theta, z * s))
}

/// Vᵀ (image of V) over the blocks of `basis`, symmetrised.
fn gram(basis: &[Block], n: usize, image: impl Fn(&Block) -> &Vec<f64>) -> DMatrix<f64> {
    let offsets: Vec<usize> = basis
        .iter()
        .scan(0, |o, blk| {
            let at = *o;
            *o += blk.cols(n);
            Some(at)
        })
        .collect();
    let m: usize = basis.iter().map(|blk| blk.cols(n)).sum();
    let mut g = DMatrix::zeros(m, m);
    for (bi, oi) in basis.iter().zip(&offsets) {
        for (bj, oj) in basis.iter().zip(&offsets) {
            let (ci, cj) = (bi.cols(n), bj.cols(n));
            let mut out = faer::Mat::<f64>::zeros(ci, cj);
            matmul(
                out.as_mut(),
                Accum::Replace,
                MatRef::from_column_major_slice(&bi.x, n, ci).transpose(),
                MatRef::from_column_major_slice(image(bj), n, cj),
                1.0,
                faer::get_global_parallelism(),
            );
            for i in 0..ci {
                for j in 0..cj {
                    g[(oi + i, oj + j)] = out[(i, j)];
                }
            }
        }
    }
    (&g + g.transpose()) * 0.5
}

/// Σ over `blocks` of block · C[rows of the block, ..], the blocks' rows of C
/// starting at row `first` of `c`.
fn combine(blocks: &[Block], c: &DMatrix<f64>, n: usize, first: usize) -> Vec<f64> {
    let b = c.ncols();
    let mut out = vec![0.0; n * b];
    let mut row = first;
    for blk in blocks {
        let k = blk.cols(n);
        let ck = faer::Mat::<f64>::from_fn(k, b, |i, j| c[(row + i, j)]);
        matmul(
            MatMut::from_column_major_slice_mut(&mut out, n, b),
            Accum::Add,
            MatRef::from_column_major_slice(&blk.x, n, k),
            ck.as_ref(),
            1.0,
            faer::get_global_parallelism(),
        );
        row += k;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// K = diag(1, 2, …, n), M = diag(2), T = K⁻¹ spoiled by ±30 %: the lowest
    /// eigenvalues are k/2, found to the tolerance, with M-orthonormal vectors.
    struct Diagonal(usize);

    impl Pencil for Diagonal {
        fn dim(&self) -> usize {
            self.0
        }
        fn stiffness(&self, x: &[f64], y: &mut [f64]) {
            y.iter_mut()
                .zip(x)
                .enumerate()
                .for_each(|(i, (y, x))| *y = (i % self.0 + 1) as f64 * x);
        }
        fn mass(&self, x: &[f64], y: &mut [f64]) {
            y.iter_mut().zip(x).for_each(|(y, x)| *y = 2.0 * x);
        }
        fn precondition(&self, x: &mut [f64]) -> Result<(), SolidError> {
            x.iter_mut().enumerate().for_each(|(i, v)| {
                let k = (i % self.0 + 1) as f64;
                *v *= (1.0 + 0.3 * (7.0 * k).sin()) / k;
            });
            Ok(())
        }
    }

    #[test]
    fn lowest_eigenpairs_of_a_diagonal_pencil() {
        let op = Diagonal(400);
        let pairs = lobpcg(&op, LobpcgOptions::new(6)).unwrap();
        for (k, (lambda, v)) in pairs.omega2.iter().zip(&pairs.vectors).enumerate() {
            let exact = (k + 1) as f64 / 2.0;
            assert!(
                (lambda - exact).abs() < 1e-9 * exact,
                "mode {k}: {lambda} vs {exact}"
            );
            let m_norm: f64 = v.iter().map(|x| 2.0 * x * x).sum();
            assert!((m_norm - 1.0).abs() < 1e-12, "mode {k}: ‖v‖_M² = {m_norm}");
            let off: f64 = v
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != k)
                .map(|(_, x)| x * x)
                .sum();
            assert!(
                off.sqrt() < 1e-6,
                "mode {k}: off-axis part {:.1e}",
                off.sqrt()
            );
        }
        assert!(pairs.lobpcg_iterations.unwrap() < 40);
    }
}
