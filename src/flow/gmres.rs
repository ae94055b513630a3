//! Jacobian-free Newton–Krylov step (or defect correction when the Jacobian is
//! taken of the first-order residual): right-preconditioned GMRES (Saad, *Iterative
//! Methods for Sparse Linear Systems*, 2nd ed., SIAM 2003, Algorithm 9.5) on (V/Δt + ∂R/∂U) ΔU = −R, with the Jacobian–vector product by a
//! one-sided difference of the residual, J z ≈ [R(U + εz) − R(U)]/ε (Knoll & Keyes,
//! J. Comput. Phys. 193 (2004) 357–397), right-preconditioned by the caller's M⁻¹:
//! one LU-SGS sweep of the first-order Rusanov Jacobian ([`super::lusgs`]) for the
//! `gmres` scheme, the block ILU(0) of the assembled first-order Jacobian
//! ([`super::ilu`]) for `newton`. Both are fixed linear operators during a solve, so
//! only the Arnoldi basis V is stored and ΔU = M⁻¹ V y is formed once at the end
//! (flexible GMRES would also store the m preconditioned vectors).
//!
//! Inner products are weighted per cell by 1/D_i² and per component by 1/s_k² (free-
//! stream conservative scales), so that all equations and cells count alike.
//!
//! The basis is stored in single precision and every operation on it is done in
//! double (compressed-basis GMRES: Aliaga, Anzt, Grützmacher, Quintana-Ortí and
//! Tomás, Int. J. High Perform. Comput. Appl. 36 (2022) 1–16): its rounding of
//! 6·10⁻⁸ relative lies far below the forcing terms (≥ 10⁻³ by default) the
//! solves go to, and it halves the basis, the largest array of a Newton step.

use rayon::prelude::*;

use super::discretization::Discretization;
use super::gas::{Cons, Gas};
use super::reduction::BLOCK;
use super::residual::{residual, ResidualOptions, Workspace};
use crate::mesh::FluidMesh;
use crate::Vec3;

/// A basis vector's entry for one cell (single precision).
type StoredCons = [f32; 5];

/// Gram–Schmidt is repeated when it leaves less than this fraction of ‖w‖ (1/√2).
const REORTHOGONALIZE: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Krylov vectors and scratch, allocated once per solve.
#[derive(Debug, Clone)]
pub struct Krylov {
    /// The Arnoldi basis (m + 1 vectors).
    v: Vec<Vec<StoredCons>>,
    /// z = M⁻¹ v_j of the current Arnoldi step, then V y.
    z: Vec<Cons>,
    w: Vec<Cons>,
    perturbed: Vec<Cons>,
    /// Arnoldi steps (preconditioned products) of the last solve.
    pub steps: usize,
}

/// Everything one Newton step needs.
pub struct NewtonSystem<'a> {
    pub mesh: &'a FluidMesh,
    pub disc: &'a Discretization,
    pub gas: &'a Gas,
    /// The residual whose Jacobian is used (first order: defect correction).
    pub jacobian: &'a ResidualOptions,
    pub u: &'a [Cons],
    /// The right-hand side residual R(U) (any order).
    pub res: &'a [Cons],
    /// R(U) of the `jacobian` residual, the base of the differences (`res` itself
    /// when the Jacobian is the full residual's).
    pub base: &'a [Cons],
    /// V_i/Δt_i, and the cell weights D_i = V_i/Δt_i + ½ Σ λ|S| of the inner product.
    pub time_diag: &'a [f64],
    pub diag: &'a [f64],
    /// Conservative scales s_k.
    pub scale: [f64; 5],
}

impl NewtonSystem<'_> {
    /// The inner-product weights of cell i: 1/(D_i s_k)².
    fn weights(&self, i: usize) -> [f64; 5] {
        let w = 1.0 / (self.diag[i] * self.diag[i]);
        std::array::from_fn(|k| w / (self.scale[k] * self.scale[k]))
    }

    /// w weighted by [`Self::weights`] over `cells` (`w` holds their five numbers
    /// per cell in a row), so that ⟨w, b⟩ over them is `dot` of this and b.
    fn weighted(&self, w: &[f64], cells: std::ops::Range<usize>) -> Vec<f64> {
        cells
            .flat_map(|i| self.weights(i))
            .zip(w)
            .map(|(a, x)| a * x)
            .collect()
    }

    /// ⟨a, b⟩ weighted per cell by 1/D_i² and per component by 1/s_k².
    fn dot<T: Copy + Into<f64> + Send + Sync>(&self, a: &[Cons], b: &[[T; 5]]) -> f64 {
        super::reduction::sum(a.len(), |i| {
            let w = self.weights(i);
            (0..5).map(|k| a[i][k] * b[i][k].into() * w[k]).sum::<f64>()
        })
    }

    /// The weighted norm of the right-hand side R.
    pub fn rhs_norm(&self) -> f64 {
        self.dot(self.res, self.res).sqrt()
    }
}

impl Krylov {
    pub fn new(mesh: &FluidMesh, dim: usize) -> Self {
        let nc = mesh.n_cells();
        Self {
            v: vec![vec![[0.0; 5]; nc]; dim + 1],
            z: vec![[0.0; 5]; nc],
            w: vec![[0.0; 5]; nc],
            perturbed: vec![[0.0; 5]; nc],
            steps: 0,
        }
    }

    /// Solves for ΔU (into `du`) to relative tolerance `tol`, right-preconditioned by
    /// `precond(v, z)`: z = M⁻¹ v, in cycles of at most `dim` steps: GMRES(m)
    /// restarted from the true residual b − A ΔU (Saad 2003, Algorithm 6.11) up to
    /// `restarts` times while a cycle ends above `tol`. `ws` is the scratch of the
    /// residual evaluations (it must hold neither `s.res` nor `s.base`). Returns the achieved relative
    /// residual of the linear system; `steps` counts the products of all cycles.
    pub fn solve(
        &mut self,
        s: &NewtonSystem,
        ws: &mut Workspace,
        tol: f64,
        restarts: usize,
        du: &mut [Cons],
        precond: &mut dyn FnMut(&[Cons], &mut [Cons]),
    ) -> f64 {
        // The first residual b = −R.
        self.w
            .par_iter_mut()
            .zip(s.res.par_iter())
            .for_each(|(w, r)| *w = r.map(|x| -x));
        let b_norm = s.dot(&self.w, &self.w).sqrt();
        du.iter_mut().for_each(|x| *x = [0.0; 5]);
        self.steps = 0;
        if b_norm == 0.0 {
            return 0.0;
        }
        if !b_norm.is_finite() {
            return f64::NAN;
        }
        let mut beta = b_norm;
        let mut rel = 1.0;
        for cycle in 0..=restarts {
            store_scaled(&mut self.v[0], &self.w, 1.0 / beta);
            let (r_norm, breakdown) = self.cycle(s, ws, beta, tol * b_norm, precond);
            // ΔU += M⁻¹ V y (V y is in z).
            precond(&self.z, &mut self.w);
            du.par_iter_mut()
                .zip(self.w.par_iter())
                .for_each(|(d, w)| *d = std::array::from_fn(|k| d[k] + w[k]));
            if du.iter().any(|x| x.iter().any(|v| !v.is_finite())) {
                return f64::NAN;
            }
            rel = r_norm / b_norm;
            if rel <= tol || breakdown || cycle == restarts {
                break;
            }
            // Restart from the true residual b − A ΔU (not the cycle's estimate).
            self.z.copy_from_slice(du);
            self.apply(s, ws);
            self.w
                .par_iter_mut()
                .zip(s.res.par_iter())
                .for_each(|(w, r)| *w = std::array::from_fn(|k| -r[k] - w[k]));
            beta = s.dot(&self.w, &self.w).sqrt();
            if !(beta > 0.0 && beta.is_finite()) {
                break;
            }
        }
        rel
    }

    /// One GMRES cycle from the unit vector v0 (the residual is `beta` v0): Arnoldi
    /// with Givens rotations until the estimated residual norm falls to `target` or
    /// `dim` steps, then z = V y of the least-squares solution. Returns the estimated
    /// residual norm and whether the Krylov space broke down (no further progress).
    fn cycle(
        &mut self,
        s: &NewtonSystem,
        ws: &mut Workspace,
        beta: f64,
        target: f64,
        precond: &mut dyn FnMut(&[Cons], &mut [Cons]),
    ) -> (f64, bool) {
        let dim = self.v.len() - 1;
        let mut h = vec![vec![0.0f64; dim]; dim + 1];
        let (mut cs, mut sn) = (vec![0.0f64; dim], vec![0.0f64; dim]);
        let mut g = vec![0.0f64; dim + 1];
        g[0] = beta;
        let mut k_used = 0;
        let mut breakdown = false;
        for j in 0..dim {
            // z_j = M⁻¹ v_j, w = A z_j (v_j widened into w first).
            self.w
                .par_iter_mut()
                .zip(self.v[j].par_iter())
                .for_each(|(w, v)| *w = v.map(f64::from));
            precond(&self.w, &mut self.z);
            self.apply(s, ws);
            // Classical Gram–Schmidt, repeated once when it cancelled most of w
            // (Daniel, Gragg, Kaufman & Stewart, Math. Comp. 30 (1976) 772–795: "twice
            // is enough"): against a single-precision basis one pass leaves w only
            // orthogonal to 10⁻⁷ of its original length, which a stagnating cycle's
            // small ‖w‖ would amplify into a dependent basis. Each pass reads w and
            // the basis once (modified Gram–Schmidt reads w j + 1 times).
            let (before, mut after) = self.orthogonalize(s, j, &mut h);
            if after < REORTHOGONALIZE * REORTHOGONALIZE * before {
                after = self.orthogonalize(s, j, &mut h).1;
            }
            let hn = after.sqrt();
            h[j + 1][j] = hn;
            for i in 0..j {
                let t = cs[i] * h[i][j] + sn[i] * h[i + 1][j];
                h[i + 1][j] = -sn[i] * h[i][j] + cs[i] * h[i + 1][j];
                h[i][j] = t;
            }
            let r = h[j][j].hypot(h[j + 1][j]);
            (cs[j], sn[j]) = if r > 0.0 {
                (h[j][j] / r, h[j + 1][j] / r)
            } else {
                (1.0, 0.0)
            };
            h[j][j] = r;
            h[j + 1][j] = 0.0;
            g[j + 1] = -sn[j] * g[j];
            g[j] *= cs[j];
            k_used = j + 1;
            breakdown = hn == 0.0 || !hn.is_finite();
            if g[j + 1].abs() <= target || breakdown {
                break;
            }
            store_scaled(&mut self.v[j + 1], &self.w, 1.0 / hn);
        }
        self.steps += k_used;
        // Back substitution H y = g, then z = Σ v_j y_j.
        let mut y = vec![0.0f64; k_used];
        for i in (0..k_used).rev() {
            let mut t = g[i];
            for (l, yl) in y.iter().enumerate().skip(i + 1) {
                t -= h[i][l] * yl;
            }
            y[i] = if h[i][i] != 0.0 { t / h[i][i] } else { 0.0 };
        }
        let v = &self.v;
        self.z
            .par_chunks_mut(BLOCK)
            .enumerate()
            .for_each(|(b, block)| {
                let cells = b * BLOCK..b * BLOCK + block.len();
                let z = block.as_flattened_mut();
                z.fill(0.0);
                for (vj, yj) in v.iter().zip(&y) {
                    axpy(*yj, vj[cells.clone()].as_flattened(), z);
                }
            });
        (g[k_used].abs(), breakdown)
    }

    /// w ← w − Σ_{i ≤ j} ⟨w, v_i⟩ v_i (one classical Gram–Schmidt pass), the
    /// coefficients added to column j of `h`. Returns ⟨w, w⟩ before and after, each
    /// summed in the pass that reads w anyway. Both passes work on blocks of cells
    /// held in cache while each basis vector streams past them once, in loops over
    /// contiguous numbers that vectorise.
    fn orthogonalize(&mut self, s: &NewtonSystem, j: usize, h: &mut [Vec<f64>]) -> (f64, f64) {
        let (w, basis) = (&self.w, &self.v[..=j]);
        let mut c = super::reduction::block_sums(w.len(), j + 2, |cells, acc| {
            let w = w[cells.clone()].as_flattened();
            let weighted = s.weighted(w, cells.clone());
            for (a, v) in acc.iter_mut().zip(basis) {
                *a += dot(&weighted, v[cells.clone()].as_flattened());
            }
            acc[j + 1] += dot(&weighted, w);
        });
        let before = c.pop().unwrap_or(0.0);
        let after = super::reduction::update_blocks_and_sum(&mut self.w, |start, block| {
            let cells = start..start + block.len();
            let w = block.as_flattened_mut();
            for (ci, v) in c.iter().zip(basis) {
                axpy(-ci, v[cells.clone()].as_flattened(), w);
            }
            dot(&s.weighted(w, cells), w)
        });
        for (i, ci) in c.iter().enumerate() {
            h[i][j] += ci;
        }
        (before, after)
    }

    /// w = (V/Δt) z + [R(U + ε z) − R(U)]/ε, R evaluated in `ws`.
    fn apply(&mut self, s: &NewtonSystem, ws: &mut Workspace) {
        let z = &self.z;
        // ε: 1e-7 of the free-stream scales, but never more than 1e-3 of the local
        // density, total energy or pressure (near-vacuum cells must stay physical,
        // else the perturbed residual falls back to first order there, a switch
        // inside the difference); the largest scaled |z| and the smallest
        // U/|z| in one pass.
        let (zmax, local) = z
            .par_iter()
            .zip(s.u.par_iter())
            .map(|(z, u)| {
                let zmax = (0..5)
                    .map(|k| (z[k] / s.scale[k]).abs())
                    .fold(0.0, f64::max);
                (zmax, headroom(s.gas, u, z))
            })
            .reduce(|| (0.0, f64::INFINITY), |a, b| (a.0.max(b.0), a.1.min(b.1)));
        if zmax == 0.0 {
            self.w.iter_mut().for_each(|x| *x = [0.0; 5]);
            return;
        }
        let eps = (1e-7 / zmax).min(1e-3 * local);
        self.perturbed
            .par_iter_mut()
            .zip(s.u.par_iter().zip(z.par_iter()))
            .for_each(|(p, (u, z))| *p = std::array::from_fn(|k| u[k] + eps * z[k]));
        residual(s.mesh, s.disc, s.gas, s.jacobian, &self.perturbed, ws);
        let (r1, r0) = (&ws.residual, s.base);
        self.w.par_iter_mut().enumerate().for_each(|(c, w)| {
            *w = std::array::from_fn(|k| s.time_diag[c] * z[c][k] + (r1[c][k] - r0[c][k]) / eps)
        });
    }
}

/// The step along z, per unit of the relative change allowed, that changes ρ, ρE
/// and p of state u by at most their own values and the velocity by at most the
/// sound speed a: min(ρ/|z_ρ|, ρE/|z_E|, p/|dp|, a/|du|), with the linearised
/// changes du = (z_m − u z_ρ)/ρ and dp = (γ−1)(z_E − u·z_m + ½|u|² z_ρ). The bound
/// on du keeps the quadratic term of p(u + εz), (γ−1) ρ ε²|du|²/2, below
/// (γ−1)γ/2 · 10⁻⁶ p ≈ 3·10⁻⁷ p at the ε|du| ≤ 10⁻³ a the caller allows.
fn headroom(gas: &Gas, u: &Cons, z: &Cons) -> f64 {
    let ratio = |u: f64, z: f64| if z != 0.0 { u / z.abs() } else { f64::INFINITY };
    let conserved = ratio(u[0], z[0]).min(ratio(u[4], z[4]));
    let w = gas.to_prim(u);
    if !w.is_physical() {
        return conserved;
    }
    let zm = Vec3::new(z[1], z[2], z[3]);
    let du = (zm - w.vel * z[0]) / w.rho;
    let dp = (gas.gamma - 1.0) * (z[4] - w.vel.dot(&zm) + 0.5 * w.vel.norm_squared() * z[0]);
    conserved
        .min(ratio(w.p, dp))
        .min(ratio(gas.sound_speed(&w), du.norm()))
}

/// Partial sums per vectorised dot product: eight, so that the additions need not
/// be reordered for the loop to run on vector registers.
const LANES: usize = 8;

/// Σ_l a_l b_l, summed in [`LANES`] interleaved partial sums.
fn dot<T: Copy + Into<f64>>(a: &[f64], b: &[T]) -> f64 {
    let (a_lanes, b_lanes) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let tail: f64 = a_lanes
        .remainder()
        .iter()
        .zip(b_lanes.remainder())
        .map(|(x, y)| x * (*y).into())
        .sum();
    let mut acc = [0.0; LANES];
    for (x, y) in a_lanes.zip(b_lanes) {
        for k in 0..LANES {
            acc[k] += x[k] * y[k].into();
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// y ← y + a x, with x in the basis' single precision.
fn axpy(a: f64, x: &[f32], y: &mut [f64]) {
    y.iter_mut()
        .zip(x)
        .for_each(|(y, x)| *y += a * f64::from(*x));
}

/// v = a w, rounded to the basis' single precision.
fn store_scaled(v: &mut [StoredCons], w: &[Cons], a: f64) {
    v.par_iter_mut()
        .zip(w.par_iter())
        .for_each(|(v, w)| *v = w.map(|x| (x * a) as f32));
}

#[cfg(test)]
mod tests {
    use super::{axpy, dot, headroom};
    use crate::flow::gas::{Gas, Prim};
    use crate::Vec3;

    /// The lane-wise dot product and axpy against plain loops, for lengths with and
    /// without a tail past the last full lane group; the sums agree to rounding.
    #[test]
    fn lane_sums_match_the_plain_loops() {
        for n in [0, 1, 7, 8, 13, 64, 5 * 4096 + 3] {
            let a: Vec<f64> = (0..n).map(|i| ((i as f64) * 0.37).sin() * 1e3).collect();
            let b: Vec<f32> = (0..n).map(|i| ((i as f32) * 0.11).cos()).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * f64::from(*y)).sum();
            let scale: f64 = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x * f64::from(*y)).abs())
                .sum();
            assert!(
                (dot(&a, &b) - plain).abs() <= 1e-13 * scale.max(1.0),
                "n {n}"
            );
            let mut y = a.clone();
            axpy(-0.5, &b, &mut y);
            for i in 0..n {
                assert_eq!(y[i], a[i] - 0.5 * f64::from(b[i]));
            }
        }
    }

    /// [`super::headroom`]: with ε = 10⁻³ × the headroom, as the products take it,
    /// the perturbed state keeps ρ, ρE and p within 0.2 % of their values for any
    /// direction z, at a near-vacuum cell where p is 4·10⁻⁴ of ρE (the 1 Pa cell at
    /// 1 500 m/s of the medium rod's rim) as at a free-stream one.
    #[test]
    fn a_step_within_the_headroom_keeps_the_state_physical() {
        let gas = Gas::new(1.4, 287.0);
        let states = [
            (0.0058, Vec3::new(-1488.7, -77.8, 464.8), 1.12),
            (0.41, Vec3::new(0.0, 0.0, 1650.0), 2.4e4),
        ];
        for (rho, vel, p) in states {
            let u = gas.to_cons(&Prim { rho, vel, p });
            for k in 0..200 {
                // Directions of every sign pattern and scale mix.
                let z: [f64; 5] = std::array::from_fn(|j| {
                    let t = ((k * 7 + j * 13) % 23) as f64 / 11.0 - 1.0;
                    t * u[j].abs().max(1.0) * 10f64.powi((k % 5) as i32 - 2)
                });
                let eps = 1e-3 * headroom(&gas, &u, &z);
                let w = gas.to_prim(&std::array::from_fn(|j| u[j] + eps * z[j]));
                assert!(
                    (w.rho / rho - 1.0).abs() <= 2e-3 && (w.p / p - 1.0).abs() <= 2e-3,
                    "z {z:?}: ρ {} p {}",
                    w.rho,
                    w.p
                );
            }
        }
    }
}
