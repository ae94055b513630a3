//! Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad, Iterative
//! Methods for Sparse Linear Systems, 2nd ed., Algorithm 9.1) for A x = b with A
//! and the preconditioner M⁻¹ symmetric positive definite. Stops when the
//! recursively updated residual satisfies ‖r‖₂ ≤ tol ‖b‖₂. A block of right-hand
//! sides runs as independent CG iterations in lockstep, so that a preconditioner
//! that serves a block at once (a triangular solve reading its factor once)
//! applies to all the columns still iterating together.

use rayon::prelude::*;

use super::amg::Amg;
use super::csr::{axpy, dot, CsrMatrix};

/// z = M⁻¹ r for a symmetric positive definite M.
pub trait Preconditioner: Sync {
    /// One column.
    fn apply(&self, r: &[f64], z: &mut [f64]);

    /// A column-major block of columns of length `n` (column by column unless
    /// the preconditioner does better).
    fn apply_block(&self, n: usize, r: &[f64], z: &mut [f64]) {
        for (r, z) in r.chunks(n).zip(z.chunks_mut(n)) {
            self.apply(r, z);
        }
    }
}

impl Preconditioner for Amg {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        Amg::apply(self, r, z)
    }
}

/// How a CG solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgOutcome {
    pub iterations: usize,
    /// ‖r‖₂ / ‖b‖₂ at the end (0 for b = 0).
    pub relative_residual: f64,
    pub converged: bool,
}

/// Solves A x = b from the initial guess in `x`; b = 0 gives x = 0 exactly.
pub fn pcg(
    a: &CsrMatrix,
    m: &dyn Preconditioner,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_iterations: usize,
) -> CgOutcome {
    block_pcg(a, m, b, x, tol, max_iterations)
        .first()
        .copied()
        .unwrap_or(CgOutcome {
            iterations: 0,
            relative_residual: 0.0,
            converged: true,
        })
}

/// Solves A X = B for a column-major block B of `b.len() / n` columns from the
/// initial guesses in `x`, one CG iteration per column in lockstep (a column stops
/// once it has converged); one outcome per column.
pub fn block_pcg(
    a: &CsrMatrix,
    m: &dyn Preconditioner,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_iterations: usize,
) -> Vec<CgOutcome> {
    let n = a.nrows;
    let cols = b.len() / n.max(1);
    let b_norm: Vec<f64> = b.chunks(n).map(|c| dot(c, c).sqrt()).collect();
    let mut r = vec![0.0; b.len()];
    for ((x, r), b) in x.chunks(n).zip(r.chunks_mut(n)).zip(b.chunks(n)) {
        a.matvec(x, r);
        r.par_iter_mut()
            .zip(b.par_iter())
            .with_min_len(4096)
            .for_each(|(ri, bi)| *ri = bi - *ri);
    }
    let relative = |r: &[f64], j: usize| {
        if b_norm[j] == 0.0 {
            0.0
        } else {
            dot(r, r).sqrt() / b_norm[j]
        }
    };
    let mut out: Vec<CgOutcome> = (0..cols)
        .map(|j| CgOutcome {
            iterations: 0,
            relative_residual: relative(&r[j * n..(j + 1) * n], j),
            converged: false,
        })
        .collect();
    for (j, o) in out.iter_mut().enumerate() {
        if b_norm[j] == 0.0 {
            x[j * n..(j + 1) * n].iter_mut().for_each(|v| *v = 0.0);
        }
        o.converged = o.relative_residual <= tol;
    }
    let (mut z, mut p, mut q) = (vec![0.0; b.len()], vec![0.0; b.len()], vec![0.0; n]);
    let mut rz = vec![0.0; cols];
    for k in 0..max_iterations {
        if out.iter().all(|o| o.converged) {
            break;
        }
        m.apply_block(n, &r, &mut z);
        for (j, o) in out.iter_mut().enumerate().filter(|(_, o)| !o.converged) {
            let span = j * n..(j + 1) * n;
            let (rj, zj, pj) = (&mut r[span.clone()], &z[span.clone()], &mut p[span.clone()]);
            let rz_new = dot(rj, zj);
            let beta = if k == 0 { 0.0 } else { rz_new / rz[j] };
            rz[j] = rz_new;
            pj.par_iter_mut()
                .zip(zj.par_iter())
                .with_min_len(4096)
                .for_each(|(pi, zi)| *pi = zi + beta * *pi);
            a.matvec(pj, &mut q);
            let alpha = rz[j] / dot(pj, &q);
            axpy(alpha, pj, &mut x[span]);
            axpy(-alpha, &q, rj);
            o.iterations = k + 1;
            o.relative_residual = relative(rj, j);
            o.converged = o.relative_residual <= tol;
        }
    }
    out
}
