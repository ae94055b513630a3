//! Modal analysis: the lowest eigenpairs of K φ = ω² M φ.
//!
//! Shift-invert block Lanczos in the M-inner product: with the operator
//! Op = (K − σM)⁻¹ M (self-adjoint in ⟨x, y⟩_M = xᵀ M y), a Krylov basis V is
//! built from a random start block, every new vector M-orthogonalised against
//! the whole basis twice (full reorthogonalisation, classical Gram–Schmidt), and
//! the Ritz values θ of T = Vᵀ M Op V give ω² = σ + 1/θ (Ericsson & Ruhe, Math.
//! Comp. 35, 1980, doi:10.1090/S0025-5718-1980-0583502-2). A block start
//! (default 3 vectors) finds the nearly repeated bending pairs of a round rod.
//! Op is applied to a whole block of basis vectors at once, so each block costs
//! one multi-column triangular solve (band Lanczos: Ruhe, Math. Comp. 33, 1979,
//! pp. 680–687).
//! The Ritz residual ‖Op y − θ y‖_M is read off the last block of T.
//!
//! For a free–free body the six rigid modes are deflated: Op = P (K_s)⁻¹ Pᵀ M with
//! the M-orthogonal projector P = I − R (RᵀMR)⁻¹ RᵀM and K_s the 3-2-1-supported
//! stiffness (this is exactly the inertia-relief solve), so Lanczos sees the
//! elastic spectrum only and the rigid modes are reported apart.
//!
//! With `[solid] solver = "iterative"` every application of K_s⁻¹ (or K_c⁻¹) is an
//! AMG-preconditioned CG solve to ‖r‖ ≤ 10⁻¹⁰ ‖b‖ (src/solid/solver.rs): the
//! Krylov relation then holds to that accuracy, and the Ritz values agree with the
//! direct solve's to ≈ 10⁻⁹ (docs/scaling.md: LOBPCG preconditioned by one V-cycle
//! was tried and needed several times more V-cycles). With `"mixed"` the modes
//! come from LOBPCG on its single-precision factor instead ([`super::lobpcg`]).

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use nalgebra::{DMatrix, Matrix6, SymmetricEigen};
use rayon::prelude::*;

use super::assembly::{SingleFactor, SolidModel};
use super::lobpcg::{lobpcg, LobpcgOptions, Pencil};
use super::solver::KcSolver;
use super::supports::{dot, Constraint};
use super::SolidError;

/// A self-adjoint (in the M-inner product) operator for Lanczos.
pub trait ModalOperator: Sync {
    fn dim(&self) -> usize;
    /// Y = Op X for a column-major block X of `x.len() / dim` vectors (fails when
    /// an inner iterative solve does not converge).
    fn apply(&self, x: &[f64], y: &mut [f64]) -> Result<(), SolidError>;
    /// y = M x.
    fn mass(&self, x: &[f64], y: &mut [f64]);
}

/// Lanczos parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LanczosOptions {
    /// Number of eigenpairs wanted.
    pub modes: usize,
    /// Start block size.
    pub block: usize,
    /// Convergence: Ritz residual ‖Op y − θ y‖_M ≤ tol · θ.
    pub tol: f64,
    /// Largest basis before giving up.
    pub max_basis: usize,
    /// Seed of the random start block.
    pub seed: u64,
}

impl LanczosOptions {
    pub fn new(modes: usize) -> Self {
        Self {
            modes,
            block: 3,
            tol: 1e-10,
            max_basis: (10 * modes).max(modes + 60),
            seed: 0x5eed_1234_abcd,
        }
    }
}

/// Eigenpairs of the shifted-inverted problem, mapped back to ω² = σ + 1/θ.
#[derive(Debug, Clone)]
pub struct Eigenpairs {
    /// ω², (rad/s)², ascending.
    pub omega2: Vec<f64>,
    /// M-orthonormal eigenvectors.
    pub vectors: Vec<Vec<f64>>,
    /// Final Lanczos basis size (number of operator applications ≈ this; 0 for
    /// LOBPCG).
    pub basis: usize,
    /// LOBPCG iterations ([`super::lobpcg`]; None for Lanczos).
    pub lobpcg_iterations: Option<usize>,
}

pub(super) fn random_vector(n: usize, state: &mut u64) -> Vec<f64> {
    (0..n)
        .map(|_| {
            *state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((*state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
        .collect()
}

/// An M-orthonormal Krylov basis V and M V, stored column-major (n × len) so
/// that its Gram–Schmidt products are dense matrix products.
struct Basis {
    n: usize,
    v: Vec<f64>,
    mv: Vec<f64>,
}

impl Basis {
    fn new(n: usize) -> Self {
        Self {
            n,
            v: Vec::new(),
            mv: Vec::new(),
        }
    }

    fn len(&self) -> usize {
        self.v.len() / self.n
    }

    /// Columns `from..to` of V or of M V as a matrix.
    fn cols<'a>(&self, of: &'a [f64], from: usize, to: usize) -> MatRef<'a, f64> {
        MatRef::from_column_major_slice(&of[from * self.n..to * self.n], self.n, to - from)
    }

    /// Y ← Y − V_J (M V_J)ᵀ Y for the columns J = `from..len` (one classical
    /// Gram–Schmidt pass on the whole block: level-3 products); adds the
    /// coefficients (rows `from..len`) to `coef`. Sequential: the threaded product
    /// of these thin matrices spent 10× longer in synchronisation on the shared
    /// cores (1.3 s against 0.1 s per block of 3 on the medium preset).
    fn project(&self, y: &mut [f64], from: usize, coef: &mut Mat<f64>) {
        let (k, b) = (self.len(), y.len() / self.n);
        let mut c = Mat::<f64>::zeros(k - from, b);
        let ym = MatMut::from_column_major_slice_mut(y, self.n, b);
        matmul(
            c.as_mut(),
            Accum::Replace,
            self.cols(&self.mv, from, k).transpose(),
            ym.as_ref(),
            1.0,
            Par::Seq,
        );
        matmul(
            ym,
            Accum::Add,
            self.cols(&self.v, from, k),
            c.as_ref(),
            -1.0,
            Par::Seq,
        );
        let mut dst = coef.as_mut().subrows_mut(from, k - from);
        dst += c;
    }

    /// M-orthogonalises the block `y` (images of consecutive basis vectors) against
    /// the basis, two classical Gram–Schmidt passes for the old basis as a block,
    /// then column by column against the columns appended before it; appends the
    /// columns that are not (numerically) in the span, and returns each column's
    /// coefficients in the basis, its M-norm after orthogonalisation at the index
    /// of the vector it became (no entry there when it was not appended).
    fn extend(&mut self, op: &dyn ModalOperator, mut y: Vec<f64>) -> Vec<Vec<f64>> {
        let (n, k0, b) = (self.n, self.len(), y.len() / self.n);
        let mut coef = Mat::<f64>::zeros(k0 + b, b);
        for _ in 0..2 {
            self.project(&mut y, 0, &mut coef);
        }
        let mut out = Vec::with_capacity(b);
        let mut mw = vec![0.0; n];
        for (j, w) in y.chunks_mut(n).enumerate() {
            let mut cj = Mat::<f64>::zeros(k0 + b, 1);
            for _ in 0..2 {
                self.project(w, k0, &mut cj);
            }
            let len = self.len();
            let mut c: Vec<f64> = (0..len).map(|i| coef[(i, j)] + cj[(i, 0)]).collect();
            op.mass(w, &mut mw);
            let beta = dot(w, &mw).max(0.0).sqrt();
            // ‖w‖²_M before orthogonalisation = β² + Σ c² (M-orthonormal basis).
            let norm0 = (beta * beta + dot(&c, &c)).sqrt();
            if !beta.is_nan() && beta > 1e-10 * norm0 {
                w.iter_mut().for_each(|x| *x /= beta);
                mw.iter_mut().for_each(|x| *x /= beta);
                self.v.extend_from_slice(w);
                self.mv.extend_from_slice(&mw);
                c.push(beta);
            }
            out.push(c);
        }
        out
    }
}

/// The `opts.modes` eigenpairs of Op with the largest θ, i.e. the ω² closest to σ
/// from above when σ lies below the spectrum.
pub fn shift_invert_lanczos(
    op: &dyn ModalOperator,
    sigma: f64,
    opts: LanczosOptions,
) -> Result<Eigenpairs, SolidError> {
    let n = op.dim();
    let nev = opts.modes;
    if nev == 0 {
        return Ok(Eigenpairs {
            omega2: vec![],
            vectors: vec![],
            basis: 0,
            lobpcg_iterations: None,
        });
    }
    let max_basis = opts.max_basis.min(n);
    if nev > max_basis {
        return Err(SolidError::Modal(format!(
            "{nev} modes requested from a {n}-DOF problem"
        )));
    }
    let block = opts.block.max(1);
    let mut state = opts.seed;
    let mut v = Basis::new(n);
    let start: Vec<f64> = (0..block)
        .flat_map(|_| random_vector(n, &mut state))
        .collect();
    v.extend(op, apply(op, &start)?);
    // h[k] = coefficients of Op v_k in the basis (column k of T, plus the new rows).
    let mut h: Vec<Vec<f64>> = Vec::new();
    let mut k = 0;
    while k < max_basis {
        if k == v.len() {
            // invariant subspace: continue with a fresh random direction
            let before = v.len();
            v.extend(op, apply(op, &random_vector(n, &mut state))?);
            if v.len() == before {
                break;
            }
        }
        // The band recurrence applies Op to v_k, …, v_{k+p−1}, all already in the
        // basis: one block solve, then the images are orthogonalised in order
        // exactly as p single steps would.
        let end = v.len().min(k + block).min(max_basis);
        let images = apply(op, &v.v[k * n..end * n])?;
        for coef in v.extend(op, images) {
            h.push(coef);
            k += 1;
        }
        if k >= nev {
            if let Some(pairs) = converged(&h, k, nev, opts.tol) {
                return Ok(ritz(&v, &pairs, sigma, k));
            }
        }
    }
    Err(SolidError::Modal(format!(
        "Lanczos did not converge to {nev} modes within a basis of {k} vectors (tolerance {:.0e})",
        opts.tol
    )))
}

/// Op X for a column-major block X.
fn apply(op: &dyn ModalOperator, x: &[f64]) -> Result<Vec<f64>, SolidError> {
    let mut y = vec![0.0; x.len()];
    op.apply(x, &mut y)?;
    Ok(y)
}

/// Ritz pairs (θ, s) of T = H[0..k, 0..k] if the top `nev` have converged.
fn converged(h: &[Vec<f64>], k: usize, nev: usize, tol: f64) -> Option<Vec<(f64, Vec<f64>)>> {
    let at = |i: usize, j: usize| h[j].get(i).copied().unwrap_or(0.0);
    let t = DMatrix::from_fn(k, k, |i, j| 0.5 * (at(i, j) + at(j, i)));
    let eig = SymmetricEigen::new(t);
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let rows = h.iter().map(Vec::len).max().unwrap_or(k);
    let mut out = Vec::with_capacity(nev);
    for &j in order.iter().take(nev) {
        let theta = eig.eigenvalues[j];
        if theta.is_nan() || theta <= 0.0 {
            return None;
        }
        let s: Vec<f64> = eig.eigenvectors.column(j).iter().copied().collect();
        let res: f64 = (k..rows)
            .map(|i| (0..k).map(|c| at(i, c) * s[c]).sum::<f64>().powi(2))
            .sum::<f64>()
            .sqrt();
        if res > tol * theta {
            return None;
        }
        out.push((theta, s));
    }
    Some(out)
}

/// Ritz vectors φ = V_k s of the converged pairs, ω² = σ + 1/θ, ascending.
fn ritz(v: &Basis, pairs: &[(f64, Vec<f64>)], sigma: f64, basis: usize) -> Eigenpairs {
    let s = Mat::<f64>::from_fn(basis, pairs.len(), |i, j| pairs[j].1[i]);
    let mut phi = Mat::<f64>::zeros(v.n, pairs.len());
    matmul(
        phi.as_mut(),
        Accum::Replace,
        v.cols(&v.v, 0, basis),
        s.as_ref(),
        1.0,
        Par::Seq,
    );
    let mut modes: Vec<(f64, Vec<f64>)> = pairs
        .iter()
        .enumerate()
        .map(|(j, (theta, _))| (sigma + 1.0 / theta, phi.col(j).iter().copied().collect()))
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    Eigenpairs {
        omega2: modes.iter().map(|m| m.0).collect(),
        vectors: modes.into_iter().map(|m| m.1).collect(),
        basis,
        lobpcg_iterations: None,
    }
}

/// Op = (K_c − σ M_c)⁻¹ M_c for clamped supports (rows of fixed DOFs removed).
struct ClampedOp<'a> {
    model: &'a SolidModel<'a>,
    mc: &'a [f64],
    solver: &'a dyn KcSolver,
}

impl ModalOperator for ClampedOp<'_> {
    fn dim(&self) -> usize {
        self.model.dofs()
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) -> Result<(), SolidError> {
        self.model.matvec_block(self.mc, x, y);
        self.solver.solve(y)
    }
    fn mass(&self, x: &[f64], y: &mut [f64]) {
        self.model.matvec(self.mc, x, y);
    }
}

/// The rigid-body modes R of a free body, M R, (RᵀMR)⁻¹ and the 3-2-1 support DOFs.
struct Deflation {
    r: [Vec<f64>; 6],
    mr: [Vec<f64>; 6],
    rmr_inv: Matrix6<f64>,
    /// The 3-2-1 support DOFs (their right-hand side is zeroed: u = 0 there).
    support: Vec<usize>,
}

impl Deflation {
    fn new(model: &SolidModel<'_>, c: &Constraint) -> Result<Self, SolidError> {
        let (r, mr, rmr) = model.rigid_body();
        let rmr_inv = rmr
            .try_inverse()
            .ok_or_else(|| SolidError::NotPositiveDefinite("rigid-body mass RᵀMR".into()))?;
        Ok(Self {
            r,
            mr,
            rmr_inv,
            support: c.dofs().to_vec(),
        })
    }

    /// z ← z − A C Bᵀ z with (A, B) = (M R, R) for Pᵀ or (R, M R) for P.
    fn project(&self, z: &mut [f64], a: &[Vec<f64>; 6], b: &[Vec<f64>; 6]) {
        let bz = nalgebra::Vector6::from_fn(|k, _| dot(&b[k], z));
        let c = self.rmr_inv * bz;
        z.par_iter_mut().enumerate().for_each(|(i, zi)| {
            *zi -= (0..6).map(|k| c[k] * a[k][i]).sum::<f64>();
        });
    }

    /// Y ← P S Pᵀ Y for a column-major block Y of n-vectors, S a block solve with
    /// the 3-2-1-supported K_s.
    fn sandwich(
        &self,
        y: &mut [f64],
        n: usize,
        solve: impl FnOnce(&mut [f64]) -> Result<(), SolidError>,
    ) -> Result<(), SolidError> {
        for col in y.chunks_mut(n) {
            self.project(col, &self.mr, &self.r);
            for &d in &self.support {
                col[d] = 0.0;
            }
        }
        solve(y)?;
        for col in y.chunks_mut(n) {
            self.project(col, &self.r, &self.mr);
        }
        Ok(())
    }
}

/// Op = P K_s⁻¹ Pᵀ M for the free–free body (rigid modes deflated).
struct FreeOp<'a> {
    model: &'a SolidModel<'a>,
    solver: &'a dyn KcSolver,
    deflation: Deflation,
}

impl ModalOperator for FreeOp<'_> {
    fn dim(&self) -> usize {
        self.model.dofs()
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) -> Result<(), SolidError> {
        self.model.matvec_block(&self.model.m, x, y);
        self.deflation
            .sandwich(y, self.model.dofs(), |v| self.solver.solve(v))
    }
    fn mass(&self, x: &[f64], y: &mut [f64]) {
        self.model.matvec(&self.model.m, x, y);
    }
}

/// (K_c, M_c) of clamped supports for LOBPCG, preconditioned by the single-precision
/// factor of K_c (the fixed DOFs held at zero).
struct ClampedPencil<'a> {
    model: &'a SolidModel<'a>,
    kc: &'a [f64],
    mc: &'a [f64],
    fixed: Vec<bool>,
    factor: &'a SingleFactor,
}

impl Pencil for ClampedPencil<'_> {
    fn dim(&self) -> usize {
        self.model.dofs()
    }
    fn stiffness(&self, x: &[f64], y: &mut [f64]) {
        self.model.matvec_block(self.kc, x, y);
    }
    fn mass(&self, x: &[f64], y: &mut [f64]) {
        self.model.matvec_block(self.mc, x, y);
    }
    /// The fixed DOFs' rows and columns of K_c are decoupled (diagonal only), so
    /// zeroing them after the solve leaves the free DOFs' answer exact.
    fn precondition(&self, x: &mut [f64]) -> Result<(), SolidError> {
        let n = self.dim();
        self.factor.solve_in_place(x);
        x.iter_mut()
            .enumerate()
            .filter(|(i, _)| self.fixed[i % n])
            .for_each(|(_, v)| *v = 0.0);
        Ok(())
    }
}

/// (K, M) of the free–free body for LOBPCG, the rigid modes deflated:
/// T = P K_s⁻¹ Pᵀ with the single-precision factor of K_s.
struct FreePencil<'a> {
    model: &'a SolidModel<'a>,
    factor: &'a SingleFactor,
    deflation: Deflation,
}

impl Pencil for FreePencil<'_> {
    fn dim(&self) -> usize {
        self.model.dofs()
    }
    fn stiffness(&self, x: &[f64], y: &mut [f64]) {
        self.model.matvec_block(&self.model.k, x, y);
    }
    fn mass(&self, x: &[f64], y: &mut [f64]) {
        self.model.matvec_block(&self.model.m, x, y);
    }
    fn precondition(&self, x: &mut [f64]) -> Result<(), SolidError> {
        let n = self.dim();
        self.deflation.sandwich(x, n, |v| {
            self.factor.solve_in_place(v);
            Ok(())
        })
    }
}

/// Natural modes of the supported rod.
#[derive(Debug, Clone)]
pub struct ModalSolution {
    /// Elastic natural frequencies, Hz, ascending.
    pub frequencies_hz: Vec<f64>,
    /// M-orthonormal mode shapes (3 per node).
    pub shapes: Vec<Vec<f64>>,
    /// Rigid-body modes found and skipped (6 for a free body, 0 otherwise).
    pub rigid_modes: usize,
    /// Relative residuals ‖K φ − ω² M φ‖ / ‖K φ‖.
    pub residuals: Vec<f64>,
    /// Lanczos basis size (0 when LOBPCG found the modes).
    pub basis: usize,
    /// LOBPCG iterations (`[solid] solver = "mixed"`; None for Lanczos).
    pub lobpcg_iterations: Option<usize>,
}

impl SolidModel<'_> {
    /// The lowest `modes` elastic modes under `c` by shift-invert Lanczos, with
    /// `solver` solving the constrained stiffness `kc` (σ = 0: the static
    /// factorization is reused; an iterative solver is run to its tolerance); by
    /// LOBPCG on the single-precision factor of a `mixed` solver.
    pub fn modes(
        &self,
        c: &Constraint,
        kc: &[f64],
        solver: &dyn KcSolver,
        modes: usize,
    ) -> Result<ModalSolution, SolidError> {
        let opts = LanczosOptions::new(modes);
        match c {
            Constraint::Fixed { .. } => {
                let fixed = c.mask(self.dofs());
                let mc = self.constrained(&self.m, &fixed, false);
                let pairs = match solver.single_factor() {
                    Some(factor) => {
                        let pencil = ClampedPencil {
                            model: self,
                            kc,
                            mc: &mc,
                            fixed,
                            factor,
                        };
                        lobpcg(&pencil, LobpcgOptions::new(modes))?
                    }
                    None => {
                        let op = ClampedOp {
                            model: self,
                            mc: &mc,
                            solver,
                        };
                        shift_invert_lanczos(&op, 0.0, opts)?
                    }
                };
                Ok(self.modal_solution(pairs, kc, &mc, 0))
            }
            Constraint::InertiaRelief(_) => {
                let deflation = Deflation::new(self, c)?;
                let pairs = match solver.single_factor() {
                    Some(factor) => {
                        let pencil = FreePencil {
                            model: self,
                            factor,
                            deflation,
                        };
                        lobpcg(&pencil, LobpcgOptions::new(modes))?
                    }
                    None => {
                        let op = FreeOp {
                            model: self,
                            solver,
                            deflation,
                        };
                        shift_invert_lanczos(&op, 0.0, opts)?
                    }
                };
                Ok(self.modal_solution(pairs, &self.k, &self.m, 6))
            }
        }
    }

    /// Frequencies and relative residuals ‖K φ − ω² M φ‖ / ‖K φ‖ of eigenpairs of
    /// (k, m) (the unsupported K for a free body, whose `rigid` modes were skipped).
    fn modal_solution(
        &self,
        pairs: Eigenpairs,
        k: &[f64],
        m: &[f64],
        rigid: usize,
    ) -> ModalSolution {
        let n = self.dofs();
        let (mut kp, mut mp) = (vec![0.0; n], vec![0.0; n]);
        let mut residuals = Vec::new();
        for (w2, phi) in pairs.omega2.iter().zip(&pairs.vectors) {
            self.matvec(k, phi, &mut kp);
            self.matvec(m, phi, &mut mp);
            let r: f64 = kp
                .iter()
                .zip(&mp)
                .map(|(a, b)| (a - w2 * b).powi(2))
                .sum::<f64>()
                .sqrt();
            residuals.push(r / dot(&kp, &kp).sqrt().max(f64::MIN_POSITIVE));
        }
        ModalSolution {
            frequencies_hz: pairs
                .omega2
                .iter()
                .map(|w2| w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
                .collect(),
            shapes: pairs.vectors,
            rigid_modes: rigid,
            residuals,
            basis: pairs.basis,
            lobpcg_iterations: pairs.lobpcg_iterations,
        }
    }
}
