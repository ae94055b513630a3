//! Solvers of the constrained stiffness system K_c u = b (`[solid] solver`).
//!
//! * `direct`: the sparse Cholesky L Lᵀ of K_c with the nested-dissection ordering
//!   ([`Factor`]); memory grows like the factor, O(n^{4/3}) entries on a 3-D mesh.
//! * `iterative`: conjugate gradients preconditioned by one V-cycle of
//!   smoothed-aggregation AMG for elasticity (src/linalg/amg.rs), coarsened on nodes
//!   with the six rigid-body modes as near-null space (Vaněk, Brezina & Mandel,
//!   Numer. Math. 88, 2001, doi:10.1007/PL00005446); memory O(nnz(K)).
//!   Stops at ‖b − K_c u‖₂ ≤ 10⁻¹⁰ ‖b‖₂.
//! * `mixed`: conjugate gradients in double precision preconditioned by the
//!   Cholesky factor of the diagonally scaled K_c computed in single precision
//!   (same ordering): mixed-precision refinement (Higham, *Accuracy and
//!   Stability of Numerical Algorithms*, 2nd ed., SIAM 2002, ch. 12) with CG in
//!   place of plain refinement, which would need κ(K_c)·u_single < 1; the modes by
//!   LOBPCG preconditioned by the same factor ([`super::lobpcg`]). Fine rod preset
//!   (436 k DOFs, clamped–clamped, 6 modes, back to back with `direct`): 55 s
//!   and 5.7 GB against 73–82 s and 8.2 GB (docs/scaling.md).
//! * `auto`: `direct` unless its estimated peak memory (src/resources.rs) exceeds the
//!   memory available, then `mixed` if that fits, else `iterative` (slower, but
//!   its memory grows like nnz(K)).

use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use super::assembly::{Factor, SingleFactor, SolidModel};
use super::supports::{rigid_modes, Constraint};
use super::SolidError;
use crate::linalg::{block_pcg, Amg, AmgOptions, AmgStats, CsrMatrix, Preconditioner};
use crate::resources::{available_memory_bytes, estimate_solid_bytes, estimate_solid_mixed_bytes};
use crate::Vec3;

/// Solves K_c X = B in place (B in, X out) for one constrained stiffness K_c, B a
/// column-major block of `rhs.len() / n` right-hand sides (n = the DOFs).
pub trait KcSolver: Sync {
    fn solve(&self, rhs: &mut [f64]) -> Result<(), SolidError>;

    /// The single-precision factor of a `mixed` solver, with which the modes are
    /// found by LOBPCG (one factor solve per iteration) instead of by Lanczos over
    /// CG solves.
    fn single_factor(&self) -> Option<&SingleFactor> {
        None
    }
}

impl KcSolver for Factor {
    fn solve(&self, rhs: &mut [f64]) -> Result<(), SolidError> {
        self.solve_in_place(rhs);
        Ok(())
    }
}

/// `[solid] solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverKind {
    /// Sparse Cholesky (the default).
    #[default]
    Direct,
    /// AMG-preconditioned conjugate gradients (also inside Lanczos for the modes).
    Iterative,
    /// Sparse Cholesky in single precision of the diagonally scaled stiffness,
    /// preconditioning conjugate gradients in double precision: half the factor's
    /// memory, the same answer to the CG tolerance, slower solves; the modes by
    /// LOBPCG preconditioned by the factor ([`super::lobpcg`]).
    Mixed,
    /// `direct`; `mixed` when the direct one would not fit in memory; `iterative`
    /// when neither would.
    Auto,
}

impl SolverKind {
    /// The name used in case files and outputs.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Direct => "direct",
            SolverKind::Iterative => "iterative",
            SolverKind::Mixed => "mixed",
            SolverKind::Auto => "auto",
        }
    }

    /// The solver `auto` stands for with a model of `dofs` DOFs on this machine.
    pub fn resolve(self, dofs: usize) -> SolverKind {
        self.resolve_within(dofs, available_memory_bytes())
    }

    /// The solver `auto` stands for with `dofs` DOFs and `available` bytes
    /// (unknown: `direct`): the first of `direct`, `mixed` whose estimate × 1.1 fits,
    /// else `iterative`. `mixed` comes before `iterative`: on the fine preset it takes
    /// 103 s and 5.8 GB for the static solve and 6 modes, `iterative` 6.2 GB for the
    /// static solve alone and more than an hour for the modes.
    pub fn resolve_within(self, dofs: usize, available: Option<u64>) -> SolverKind {
        if self != SolverKind::Auto {
            return self;
        }
        let fits = |bytes: f64| available.is_none_or(|a| 1.1 * bytes <= a as f64);
        if fits(estimate_solid_bytes(dofs)) {
            SolverKind::Direct
        } else if fits(estimate_solid_mixed_bytes(dofs)) {
            SolverKind::Mixed
        } else {
            SolverKind::Iterative
        }
    }
}

impl std::fmt::Display for SolverKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Parameters of the iterative solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterativeOptions {
    /// CG stops at ‖r‖₂ ≤ tol ‖b‖₂.
    pub tol: f64,
    pub max_iterations: usize,
    pub amg: AmgOptions,
}

impl Default for IterativeOptions {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_iterations: 3000,
            // θ = 0.35 (of the strongest block coupling of either node): on the
            // coarse clamped rod CG took 155, 89 and 59 iterations for θ = 0.25,
            // 0.35, 0.5, the last at operator complexity 3.8 and the slowest
            // overall; the coarse level is factorised up to 3000 unknowns.
            amg: AmgOptions {
                strength: 0.35,
                max_coarse: 3000,
                ..AmgOptions::default()
            },
        }
    }
}

/// Counters of the CG solves so far.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IterativeStats {
    pub solves: usize,
    /// CG iterations summed over the solves, and of the last solve.
    pub iterations: usize,
    pub last_iterations: usize,
    pub amg: AmgStats,
}

/// K_c in CSR form with its elasticity AMG hierarchy.
pub struct IterativeSolver {
    a: CsrMatrix,
    amg: Amg,
    opts: IterativeOptions,
    cg: CgCounters,
}

impl IterativeSolver {
    /// The hierarchy of the constrained stiffness `kc` (pattern order) of `model`
    /// under `c`; the near-null space is the six rigid-body modes about the node
    /// centroid, zero at the fixed DOFs.
    pub fn new(
        model: &SolidModel<'_>,
        kc: Vec<f64>,
        c: &Constraint,
        opts: IterativeOptions,
    ) -> Result<Self, SolidError> {
        let a = csr(model, kc);
        let mesh = model.mesh;
        let centre = mesh.nodes.iter().sum::<Vec3>() / mesh.nodes.len().max(1) as f64;
        let mut null = rigid_modes(mesh, centre).to_vec();
        for b in &mut null {
            for &d in c.dofs() {
                b[d] = 0.0;
            }
        }
        let amg = Amg::with_near_null_space(a.clone(), 3, null, &opts.amg)
            .map_err(|e| SolidError::NotPositiveDefinite(format!("AMG set-up: {e}")))?;
        Ok(Self {
            a,
            amg,
            opts,
            cg: CgCounters::default(),
        })
    }

    /// z = M⁻¹ r: one AMG V-cycle (the preconditioner of CG and LOBPCG).
    pub fn precondition(&self, r: &[f64], z: &mut [f64]) {
        self.amg.apply(r, z);
    }

    /// The multigrid hierarchy.
    pub fn amg(&self) -> &Amg {
        &self.amg
    }

    /// Solve counters and the hierarchy's sizes.
    pub fn stats(&self) -> IterativeStats {
        let cg = self.cg.counts();
        IterativeStats {
            solves: cg.solves,
            iterations: cg.iterations,
            last_iterations: cg.last,
            amg: self.amg.stats(),
        }
    }

    /// Bytes held by K_c (CSR) and the hierarchy.
    pub fn bytes(&self) -> usize {
        self.a.bytes() + self.amg.stats().bytes
    }
}

impl KcSolver for IterativeSolver {
    fn solve(&self, rhs: &mut [f64]) -> Result<(), SolidError> {
        self.cg.solve(
            &self.a,
            &self.amg,
            self.opts.tol,
            self.opts.max_iterations,
            rhs,
        )
    }
}

/// Conjugate-gradient solves so far and their iterations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CgCounts {
    pub solves: usize,
    /// Summed over the solves.
    pub iterations: usize,
    /// Of the last solve.
    pub last: usize,
}

/// The conjugate-gradient solves of one operator and their counters.
#[derive(Debug, Default)]
struct CgCounters {
    solves: AtomicUsize,
    iterations: AtomicUsize,
    last: AtomicUsize,
}

impl CgCounters {
    /// Solves A X = B from zero guesses (B in `rhs`, X out), the columns in
    /// lockstep, preconditioned by `m`.
    fn solve(
        &self,
        a: &CsrMatrix,
        m: &dyn Preconditioner,
        tol: f64,
        max_iterations: usize,
        rhs: &mut [f64],
    ) -> Result<(), SolidError> {
        let b = rhs.to_vec();
        rhs.iter_mut().for_each(|v| *v = 0.0);
        let outcomes = block_pcg(a, m, &b, rhs, tol, max_iterations);
        for out in &outcomes {
            self.solves.fetch_add(1, Ordering::Relaxed);
            self.iterations.fetch_add(out.iterations, Ordering::Relaxed);
            self.last.store(out.iterations, Ordering::Relaxed);
        }
        match outcomes.iter().find(|o| !o.converged) {
            None => Ok(()),
            Some(out) => Err(SolidError::Sparse(format!(
                "preconditioned CG did not converge: relative residual {:.1e} after {} \
                 iterations (tolerance {:.0e})",
                out.relative_residual, out.iterations, tol
            ))),
        }
    }

    fn counts(&self) -> CgCounts {
        CgCounts {
            solves: self.solves.load(Ordering::Relaxed),
            iterations: self.iterations.load(Ordering::Relaxed),
            last: self.last.load(Ordering::Relaxed),
        }
    }
}

/// K_c in CSR form with the single-precision Cholesky factor of its scaled copy
/// ([`SingleFactor`]) as the preconditioner of conjugate gradients in double
/// precision (`[solid] solver = "mixed"`). CG stops at ‖r‖₂ ≤ [`Self::TOL`] ‖b‖₂.
pub struct MixedSolver {
    a: CsrMatrix,
    factor: SingleFactor,
    cg: CgCounters,
}

impl MixedSolver {
    /// Relative residual of each solve.
    pub const TOL: f64 = 1e-10;
    const MAX_ITERATIONS: usize = 500;

    /// Factorises `kc` (K_c in pattern order, held as the CG operator).
    pub fn new(model: &SolidModel<'_>, kc: Vec<f64>) -> Result<Self, SolidError> {
        model.prepare_symbolic()?;
        Ok(Self {
            factor: model.factor_single(&kc)?,
            a: csr(model, kc),
            cg: CgCounters::default(),
        })
    }

    /// Number of stored values of the single-precision factor.
    pub fn nnz(&self) -> usize {
        self.factor.nnz()
    }
}

impl KcSolver for MixedSolver {
    fn solve(&self, rhs: &mut [f64]) -> Result<(), SolidError> {
        self.cg
            .solve(&self.a, &self.factor, Self::TOL, Self::MAX_ITERATIONS, rhs)
    }

    fn single_factor(&self) -> Option<&SingleFactor> {
        Some(&self.factor)
    }
}

/// The symmetric matrix of values `v` in pattern order as CSR (row i of a
/// symmetric matrix is its column i, rows sorted within each column).
fn csr(model: &SolidModel<'_>, v: Vec<f64>) -> CsrMatrix {
    let s = model.pattern.symbolic();
    CsrMatrix {
        nrows: s.nrows(),
        ncols: s.ncols(),
        row_ptr: s.col_ptr().to_vec(),
        col: s.row_idx().iter().map(|&r| r as u32).collect(),
        val: v,
    }
}

/// The solver of a structure: the Cholesky factor or the AMG-preconditioned CG,
/// each holding the constrained stiffness K_c it solves (one copy: the CG
/// solvers' operator is it).
pub enum StiffnessSolver {
    Direct { factor: Factor, stiffness: Vec<f64> },
    Iterative(IterativeSolver),
    Mixed(MixedSolver),
}

impl StiffnessSolver {
    /// Builds the `kind` solver (resolved for `auto`) of `kc` under `c`.
    pub fn new(
        model: &SolidModel<'_>,
        kc: Vec<f64>,
        c: &Constraint,
        kind: SolverKind,
    ) -> Result<Self, SolidError> {
        match kind.resolve(model.dofs()) {
            SolverKind::Iterative => Ok(Self::Iterative(IterativeSolver::new(
                model,
                kc,
                c,
                IterativeOptions::default(),
            )?)),
            SolverKind::Mixed => Ok(Self::Mixed(MixedSolver::new(model, kc)?)),
            _ => {
                model.prepare_symbolic()?;
                Ok(Self::Direct {
                    factor: model.factor(&kc)?,
                    stiffness: kc,
                })
            }
        }
    }

    /// The CG solves so far; None for the direct solver.
    pub fn cg_counts(&self) -> Option<CgCounts> {
        match self {
            Self::Direct { .. } => None,
            Self::Iterative(s) => Some(s.cg.counts()),
            Self::Mixed(s) => Some(s.cg.counts()),
        }
    }

    /// The constrained stiffness K_c (pattern order) this solver solves.
    pub fn stiffness(&self) -> &[f64] {
        match self {
            Self::Direct { stiffness, .. } => stiffness,
            Self::Iterative(s) => &s.a.val,
            Self::Mixed(s) => &s.a.val,
        }
    }

    /// `direct`, `iterative` or `mixed`.
    pub fn kind(&self) -> SolverKind {
        match self {
            Self::Direct { .. } => SolverKind::Direct,
            Self::Iterative(_) => SolverKind::Iterative,
            Self::Mixed(_) => SolverKind::Mixed,
        }
    }
}

impl KcSolver for StiffnessSolver {
    fn solve(&self, rhs: &mut [f64]) -> Result<(), SolidError> {
        match self {
            Self::Direct { factor, .. } => factor.solve(rhs),
            Self::Iterative(s) => s.solve(rhs),
            Self::Mixed(s) => s.solve(rhs),
        }
    }

    fn single_factor(&self) -> Option<&SingleFactor> {
        match self {
            Self::Mixed(s) => s.single_factor(),
            _ => None,
        }
    }
}
