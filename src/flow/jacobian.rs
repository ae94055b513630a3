//! The assembled first-order block Jacobian P = V/Δt + ∂R₁/∂U (5×5 blocks per cell,
//! one off-diagonal block per neighbour) of the chosen flux and every boundary
//! condition, the preconditioner of the Newton–Krylov stepper ([`super::newton`]).
//!
//! R₁_i = Σ_f ±F̂(U_o, U_n; n_f)|S_f| (first order, ghost states G(U_o) on the
//! boundary). Each face's ∂F̂/∂U_o and ∂F̂/∂U_n (on the boundary, the total
//! derivative through the ghost) are taken by one-sided differences in the
//! conservative variables with steps h_k = 10⁻⁷ (|U_k| + 10⁻² s_k), s the
//! free-stream scales: truncation and round-off errors ≈ 10⁻⁷ relative, ample for a
//! preconditioner (the Newton matrix-vector products use the full residual).
//! Stored in compressed rows with sorted columns for the block ILU(0) of [`super::ilu`].

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::discretization::Discretization;
use super::flux::FluxScheme;
use super::gas::{Cons, Gas, Prim};
use crate::mesh::FluidMesh;

pub type Block = SMatrix<f64, 5, 5>;
pub type Vec5 = SVector<f64, 5>;

/// Block-sparse matrix in compressed rows; the columns of a row are sorted.
#[derive(Debug, Clone)]
pub struct BlockMatrix {
    pub row_start: Vec<usize>,
    pub col: Vec<usize>,
    pub val: Vec<Block>,
    /// Index of the diagonal block of each row in `col`/`val`.
    pub diag: Vec<usize>,
    /// Per internal face: the slots of (owner, neighbour) and (neighbour, owner).
    face_slot: Vec<[usize; 2]>,
    /// Per internal face ∂F̂/∂U_o, ∂F̂/∂U_n (× |S|); per boundary face the total one.
    face_jac: Vec<[Block; 2]>,
}

impl BlockMatrix {
    /// The pattern of the cell adjacency of `mesh` (diagonal plus one block per
    /// internal face on each side), zero-valued.
    pub fn new(mesh: &FluidMesh, d: &Discretization) -> Self {
        let nc = mesh.n_cells();
        let mut row_start = Vec::with_capacity(nc + 1);
        let (mut col, mut diag) = (Vec::new(), Vec::with_capacity(nc));
        row_start.push(0);
        for c in 0..nc {
            let mut cols: Vec<usize> = mesh
                .cell_faces(c)
                .iter()
                .filter_map(|&f| d.other(mesh, f, c))
                .chain(std::iter::once(c))
                .collect();
            cols.sort_unstable();
            cols.dedup();
            diag.push(row_start[c] + cols.binary_search(&c).unwrap_or(0));
            col.extend_from_slice(&cols);
            row_start.push(col.len());
        }
        let slot = |r: usize, c: usize| -> usize {
            let cols = &col[row_start[r]..row_start[r + 1]];
            row_start[r] + cols.binary_search(&c).unwrap_or(0)
        };
        let face_slot = (0..d.n_internal)
            .map(|f| {
                let (o, n) = (mesh.owner[f], mesh.neighbour[f]);
                [slot(o, n), slot(n, o)]
            })
            .collect();
        Self {
            val: vec![Block::zeros(); col.len()],
            face_jac: vec![[Block::zeros(); 2]; mesh.n_faces()],
            row_start,
            col,
            diag,
            face_slot,
        }
    }

    pub fn n_rows(&self) -> usize {
        self.diag.len()
    }

    /// Assembles V/Δt + ∂R₁/∂U at `u` for `flux`: `time_diag[i]` = V_i/Δt_i. With
    /// `viscous_kappa` (per face, viscous models) it adds the thin-layer diffusion
    /// approximation of the viscous flux Jacobian, F_v,f ≈ −κ_f D (U_j − U_i) out of
    /// cell i with D = diag(0, 1, 1, 1, 1) (momentum and energy diffuse, mass does
    /// not; at a no-slip wall U_j = 0 in momentum), see
    /// [`super::viscous::diffusion_coefficients`].
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        &mut self,
        mesh: &FluidMesh,
        d: &Discretization,
        gas: &Gas,
        flux: FluxScheme,
        inf: &Prim,
        mach_inf: f64,
        scale: &[f64; 5],
        u: &[Cons],
        time_diag: &[f64],
        viscous_kappa: Option<&[f64]>,
    ) {
        let ni = d.n_internal;
        let diffusion = Block::from_diagonal(&Vec5::new(0.0, 1.0, 1.0, 1.0, 1.0));
        let face = FaceFlux {
            gas,
            flux,
            inf,
            mach_inf,
            scale,
        };
        self.face_jac
            .par_iter_mut()
            .enumerate()
            .for_each(|(f, jac)| {
                let (n, a) = (&d.normal[f], d.area[f]);
                let o = mesh.owner[f];
                *jac = if f < ni {
                    face.internal(&u[o], &u[mesh.neighbour[f]], n)
                        .map(|b| b * a)
                } else {
                    [face.boundary(&u[o], n, &d.bc[f - ni]) * a, Block::zeros()]
                };
                if let Some(kappa) = viscous_kappa {
                    jac[0] += diffusion * kappa[f];
                    if f < ni {
                        jac[1] -= diffusion * kappa[f];
                    }
                }
            });
        self.gather(mesh, d, time_diag);
    }

    /// Row i: diag = V/Δt + Σ_f ±∂F̂_f/∂U_i, off-diagonal (i, j) = ±∂F̂_f/∂U_j.
    fn gather(&mut self, mesh: &FluidMesh, d: &Discretization, time_diag: &[f64]) {
        let (row_start, face_jac, face_slot) = (&self.row_start, &self.face_jac, &self.face_slot);
        let mut rows: Vec<&mut [Block]> = Vec::with_capacity(self.diag.len());
        let mut rest = self.val.as_mut_slice();
        for r in 0..self.diag.len() {
            let (head, tail) = rest.split_at_mut(row_start[r + 1] - row_start[r]);
            rows.push(head);
            rest = tail;
        }
        let diag = &self.diag;
        rows.into_par_iter().enumerate().for_each(|(c, row)| {
            row.iter_mut().for_each(|b| *b = Block::zeros());
            let base = row_start[c];
            row[diag[c] - base] = Block::identity() * time_diag[c];
            for &f in mesh.cell_faces(c) {
                let [jo, jn] = &face_jac[f];
                if f >= d.n_internal {
                    row[diag[c] - base] += jo;
                } else if mesh.owner[f] == c {
                    row[diag[c] - base] += jo;
                    row[face_slot[f][0] - base] += jn;
                } else {
                    row[diag[c] - base] -= jn;
                    row[face_slot[f][1] - base] -= jo;
                }
            }
        });
    }

    /// y = A x.
    pub fn mul(&self, x: &[Cons], y: &mut [Cons]) {
        y.par_iter_mut().enumerate().for_each(|(r, out)| {
            let mut acc = Vec5::zeros();
            for k in self.row_start[r]..self.row_start[r + 1] {
                acc += self.val[k] * Vec5::from(x[self.col[k]]);
            }
            *out = acc.into();
        });
    }
}

/// The face flux and the differences of it.
struct FaceFlux<'a> {
    gas: &'a Gas,
    flux: FluxScheme,
    inf: &'a Prim,
    mach_inf: f64,
    scale: &'a [f64; 5],
}

impl FaceFlux<'_> {
    fn step(&self, u: &Cons, k: usize) -> f64 {
        1e-7 * (u[k].abs() + 1e-2 * self.scale[k])
    }

    /// The columns ∂G/∂U_k of G(U) at `u` by one-sided differences.
    fn columns(&self, u: &Cons, g: impl Fn(&Cons) -> Cons) -> Block {
        let g0 = Vec5::from(g(u));
        let mut m = Block::zeros();
        for k in 0..5 {
            let h = self.step(u, k);
            let mut up = *u;
            up[k] += h;
            m.set_column(k, &((Vec5::from(g(&up)) - g0) / h));
        }
        m
    }

    /// [∂F̂/∂U_L, ∂F̂/∂U_R] of an internal face.
    fn internal(&self, ul: &Cons, ur: &Cons, n: &crate::Vec3) -> [Block; 2] {
        let f = |a: &Cons, b: &Cons| {
            let (l, r) = (self.gas.to_prim(a), self.gas.to_prim(b));
            self.flux.flux(self.gas, &l, &r, n, self.mach_inf)
        };
        [
            self.columns(ul, |x| f(x, ur)),
            self.columns(ur, |x| f(ul, x)),
        ]
    }

    /// d F̂(U, G(U))/dU of a boundary face with condition `bc`.
    fn boundary(&self, u: &Cons, n: &crate::Vec3, bc: &super::bc::BoundaryKind) -> Block {
        self.columns(u, |x| {
            let w = self.gas.to_prim(x);
            let g = bc.ghost(self.gas, &w, n, self.inf);
            self.flux.flux(self.gas, &w, &g, n, self.mach_inf)
        })
    }
}
