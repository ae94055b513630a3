//! The assembled first-order block Jacobian P = V/Δt + ∂R₁/∂U (5×5 blocks per cell,
//! one off-diagonal block per neighbour) of the chosen flux and every boundary
//! condition, the preconditioner of the Newton–Krylov stepper ([`super::newton`]).
//!
//! R₁_i = Σ_f ±F̂(U_o, U_n; n_f)|S_f| (first order, ghost states G(U_o) on the
//! boundary). An internal face's ∂F̂/∂U_o and ∂F̂/∂U_n are exact for Rusanov and HLL
//! ([`FluxScheme::exact_jacobians`]); for the other fluxes, and on the
//! boundary (the total derivative through the ghost), they are taken by one-sided
//! differences in the conservative variables with steps h_k = 10⁻⁷ (|U_k| + 10⁻² s_k),
//! s the free-stream scales: truncation and round-off errors ≈ 10⁻⁷ relative, ample
//! for a preconditioner (the Newton matrix-vector products use the full residual).
//! The internal faces' blocks may be blended with Rusanov's and keep only part of
//! their upwind dissipation ([`JacobianForm`]), which brings them nearer the
//! second-order Jacobian. Stored in compressed rows with sorted columns for the
//! block ILU(0) of [`super::ilu`], in single precision (mixed-precision preconditioning: the blocks are computed
//! and factorised in double precision, stored in single, which halves the memory
//! traffic of every preconditioner application; its relative rounding of 6·10⁻⁸ is
//! far below the 10⁻⁷ of the differences and changes no convergence history).

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::discretization::Discretization;
use super::flux::{FluxConstants, FluxScheme};
use super::gas::{Cons, Gas, Prim};
use super::shock_sensor::flux_face_sensor;
use crate::mesh::FluidMesh;

pub type Block = SMatrix<f64, 5, 5>;
pub type Vec5 = SVector<f64, 5>;
/// A stored block (single precision).
pub type StoredBlock = SMatrix<f32, 5, 5>;

/// Block-sparse matrix in compressed rows; the columns of a row are sorted.
#[derive(Debug, Clone)]
pub struct BlockMatrix {
    pub row_start: Vec<usize>,
    pub col: Vec<usize>,
    pub val: Vec<StoredBlock>,
    /// Index of the diagonal block of each row in `col`/`val`.
    pub diag: Vec<usize>,
}

impl BlockMatrix {
    /// The zero-valued matrix whose row r has the columns `rows(r)` (any order,
    /// repeats allowed; r itself is added), for r in 0..n.
    pub fn from_rows(n: usize, mut rows: impl FnMut(usize) -> Vec<usize>) -> Self {
        let mut row_start = Vec::with_capacity(n + 1);
        let (mut col, mut diag) = (Vec::new(), Vec::with_capacity(n));
        row_start.push(0);
        for r in 0..n {
            let mut cols = rows(r);
            cols.push(r);
            cols.sort_unstable();
            cols.dedup();
            diag.push(row_start[r] + cols.binary_search(&r).unwrap_or(0));
            col.extend_from_slice(&cols);
            row_start.push(col.len());
        }
        Self {
            val: vec![StoredBlock::zeros(); col.len()],
            row_start,
            col,
            diag,
        }
    }

    pub fn n_rows(&self) -> usize {
        self.diag.len()
    }

    /// The slot of block (r, c), which must be in the pattern.
    pub fn slot(&self, r: usize, c: usize) -> usize {
        let (s, e) = (self.row_start[r], self.row_start[r + 1]);
        s + self.col[s..e].binary_search(&c).unwrap_or(0)
    }
}

/// The first-order Jacobian on the pattern of the cell adjacency, with the slots
/// of each face's blocks.
#[derive(Debug, Clone)]
pub struct FirstOrderJacobian {
    pub matrix: BlockMatrix,
    /// Per internal face: the slots of (owner, neighbour) and (neighbour, owner),
    /// each slot belonging to this face alone.
    face_slot: Vec<[usize; 2]>,
    /// Per boundary face, the total d F̂(U, G(U))/dU (× |S|).
    boundary_jac: Vec<Block>,
}

/// `val` shared by the threads of one assembly pass, each writing only slots no
/// other writes and reading only slots no one writes in that pass.
struct Slots(*mut StoredBlock);

// SAFETY: every pass below partitions the written slots among its tasks (see the
// comments there), so no slot is written twice or read while written.
unsafe impl Sync for Slots {}

impl Slots {
    /// # Safety
    /// No other task may access slot `k` during this pass.
    unsafe fn write(&self, k: usize, b: &Block) {
        unsafe { *self.0.add(k) = b.cast::<f32>() }
    }

    /// # Safety
    /// No task may write slot `k` during this pass.
    unsafe fn read(&self, k: usize) -> Block {
        unsafe { (*self.0.add(k)).cast::<f64>() }
    }
}

impl FirstOrderJacobian {
    /// The pattern of the cell adjacency of `mesh` (diagonal plus one block per
    /// internal face on each side), zero-valued.
    pub fn new(mesh: &FluidMesh, d: &Discretization) -> Self {
        let matrix = BlockMatrix::from_rows(mesh.n_cells(), |c| {
            mesh.cell_faces(c)
                .iter()
                .filter_map(|&f| d.other(mesh, f, c))
                .collect()
        });
        let face_slot = (0..d.n_internal)
            .map(|f| {
                let (o, n) = (mesh.owner[f], mesh.neighbour[f]);
                [matrix.slot(o, n), matrix.slot(n, o)]
            })
            .collect();
        Self {
            boundary_jac: vec![Block::zeros(); mesh.n_faces() - d.n_internal],
            matrix,
            face_slot,
        }
    }

    /// Assembles V/Δt + ∂R₁/∂U at `u` for `flux`, its internal faces' blocks of the
    /// `form` [`JacobianForm`]: `time_diag[i]` = V_i/Δt_i,
    /// `omega` the faces' shock sensor (held fixed: the anti-diffusion control). With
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
        form: JacobianForm,
        inf: &Prim,
        consts: FluxConstants,
        scale: &[f64; 5],
        u: &[Cons],
        omega: &[f64],
        time_diag: &[f64],
        viscous_kappa: Option<&[f64]>,
    ) {
        let ni = d.n_internal;
        let diffusion = Block::from_diagonal(&Vec5::new(0.0, 1.0, 1.0, 1.0, 1.0));
        let face = FaceFlux {
            gas,
            flux,
            form,
            inf,
            consts,
            scale,
        };
        let kappa = |f: usize| viscous_kappa.map_or(0.0, |k| k[f]);
        let slots = Slots(self.matrix.val.as_mut_ptr());
        // Off-diagonal slots: (o, n) = ∂F̂/∂U_n, (n, o) = −∂F̂/∂U_o; each face owns
        // its two slots, so the writes of the tasks never meet.
        let face_slot = &self.face_slot;
        (0..ni).into_par_iter().for_each(|f| {
            let (o, nb) = (mesh.owner[f], mesh.neighbour[f]);
            let w = flux_face_sensor(flux, omega, f);
            let [jo, jn] = face.internal(&u[o], &u[nb], &d.normal[f], w);
            let k = diffusion * kappa(f);
            let a = d.area[f];
            // SAFETY: slots face_slot[f] belong to face f alone.
            unsafe {
                slots.write(face_slot[f][0], &(jn * a - k));
                slots.write(face_slot[f][1], &(-(jo * a + k)));
            }
        });
        self.boundary_jac
            .par_iter_mut()
            .enumerate()
            .for_each(|(b, jac)| {
                let f = ni + b;
                let w = flux_face_sensor(flux, omega, f);
                *jac = face.boundary(&u[mesh.owner[f]], &d.normal[f], &d.bc[b], w) * d.area[f]
                    + diffusion * kappa(f);
            });
        let diag = &self.matrix.diag;
        // SAFETY: this pass writes the diagonal slots (row c's by task c alone) and
        // reads off-diagonal ones only.
        (0..diag.len()).into_par_iter().for_each(|c| unsafe {
            slots.write(diag[c], &self.diagonal(mesh, d, time_diag[c], c, &slots));
        });
    }

    /// Row c's diagonal block V/Δt + Σ_f ±∂F̂_f/∂U_c. Over an internal face the
    /// owner's ∂F̂/∂U_o is minus the neighbour row's (n, o) slot and the neighbour's
    /// −∂F̂/∂U_n minus the owner row's (o, n) slot: the diagonal is the negated sum of
    /// the off-diagonal blocks of its column, plus the boundary faces.
    ///
    /// # Safety
    /// No task may write the off-diagonal slots of `slots` meanwhile.
    unsafe fn diagonal(
        &self,
        mesh: &FluidMesh,
        d: &Discretization,
        time_diag: f64,
        c: usize,
        slots: &Slots,
    ) -> Block {
        let mut sum = Block::identity() * time_diag;
        for &f in mesh.cell_faces(c) {
            if f >= d.n_internal {
                sum += self.boundary_jac[f - d.n_internal];
            } else {
                let other = usize::from(mesh.owner[f] == c);
                sum -= unsafe { slots.read(self.face_slot[f][other]) };
            }
        }
        sum
    }
}

/// How an internal face's blocks of the preconditioner's Jacobian are formed from
/// the flux's first-order ones ([`super::Numerics::preconditioner_blend`] and
/// [`super::Numerics::preconditioner_dissipation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JacobianForm {
    /// The fraction s of Rusanov's blocks: (1 − s) J + s J_Rusanov (0: the flux's own).
    pub rusanov_share: f64,
    /// The fraction d of the upwind part kept: J_c + d (J − J_c), J_c = ½ A_n the
    /// central flux's Jacobian of that side (1: the first-order Jacobian itself).
    pub dissipation: f64,
}

impl JacobianForm {
    /// The form of the settings `num`.
    pub fn of(num: &super::Numerics) -> Self {
        Self {
            rusanov_share: num.preconditioner_blend,
            dissipation: num.preconditioner_dissipation,
        }
    }
}

/// The columns ∂G/∂x_k of G at `x` by one-sided differences from G(x) = `g0`, with
/// steps h_k = 10⁻⁷ (|x_k| + 10⁻² s_k), `scale` = s.
pub(super) fn one_sided_columns(
    x: &[f64; 5],
    scale: &[f64; 5],
    g0: Vec5,
    g: impl Fn(&[f64; 5]) -> [f64; 5],
) -> Block {
    let mut m = Block::zeros();
    for k in 0..5 {
        let h = 1e-7 * (x[k].abs() + 1e-2 * scale[k]);
        let mut up = *x;
        up[k] += h;
        m.set_column(k, &((Vec5::from(g(&up)) - g0) / h));
    }
    m
}

/// The face flux and the differences of it.
pub struct FaceFlux<'a> {
    pub gas: &'a Gas,
    pub flux: FluxScheme,
    pub form: JacobianForm,
    pub inf: &'a Prim,
    pub consts: FluxConstants,
    pub scale: &'a [f64; 5],
}

impl FaceFlux<'_> {
    /// The columns ∂G/∂U_k of G(U) at `u` by one-sided differences from G(u) = `g0`.
    fn columns(&self, u: &Cons, g0: Vec5, g: impl Fn(&Cons) -> Cons) -> Block {
        one_sided_columns(u, self.scale, g0, g)
    }

    /// [∂F̂/∂U_L, ∂F̂/∂U_R] of an internal face in the [`JacobianForm`] of `self`.
    pub fn internal(&self, ul: &Cons, ur: &Cons, n: &crate::Vec3, omega: f64) -> [Block; 2] {
        let (l, r) = (self.gas.to_prim(ul), self.gas.to_prim(ur));
        let upwind = self.blended(ul, ur, (&l, &r), n, omega);
        let d = self.form.dissipation;
        if d == 1.0 {
            return upwind;
        }
        let central = |w: &Prim| self.gas.normal_flux_jacobian(w, n) * 0.5;
        let (cl, cr) = (central(&l), central(&r));
        [cl + (upwind[0] - cl) * d, cr + (upwind[1] - cr) * d]
    }

    /// The flux's first-order face blocks: exact for Rusanov and HLL
    /// ([`FluxScheme::exact_jacobians`]), else by differences (each side's primitive
    /// state and the unperturbed flux computed once), blended with Rusanov's as
    /// (1 − s) J + s J_Rusanov, s = the form's `rusanov_share`.
    fn blended(
        &self,
        ul: &Cons,
        ur: &Cons,
        (l, r): (&Prim, &Prim),
        n: &crate::Vec3,
        omega: f64,
    ) -> [Block; 2] {
        let rusanov = || super::flux::rusanov_jacobians(self.gas, l, r, n);
        let s = self.form.rusanov_share;
        if self.flux == FluxScheme::Rusanov || s == 1.0 {
            return rusanov();
        }
        let own = self
            .flux
            .exact_jacobians(self.gas, (l, r), n, self.consts)
            .unwrap_or_else(|| {
                let f = |a: &Prim, b: &Prim| self.flux.flux(self.gas, a, b, n, self.consts, omega);
                let f0 = Vec5::from(f(l, r));
                [
                    self.columns(ul, f0, |x| f(&self.gas.to_prim(x), r)),
                    self.columns(ur, f0, |x| f(l, &self.gas.to_prim(x))),
                ]
            });
        if s == 0.0 {
            return own;
        }
        let [jl, jr] = rusanov();
        [own[0] * (1.0 - s) + jl * s, own[1] * (1.0 - s) + jr * s]
    }

    /// d F̂(U, G(U))/dU of a boundary face with condition `bc`.
    pub fn boundary(
        &self,
        u: &Cons,
        n: &crate::Vec3,
        bc: &super::bc::BoundaryKind,
        omega: f64,
    ) -> Block {
        let flux_through = |x: &Cons| {
            let w = self.gas.to_prim(x);
            let ghost = bc.ghost(self.gas, &w, n, self.inf);
            self.flux.flux(self.gas, &w, &ghost, n, self.consts, omega)
        };
        self.columns(u, Vec5::from(flux_through(u)), flux_through)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    fn prim(rho: f64, u: [f64; 3], p: f64) -> Prim {
        Prim {
            rho,
            vel: Vec3::new(u[0], u[1], u[2]),
            p,
        }
    }

    /// A face's blocks with the upwind part scaled by d are the Jacobians of the
    /// Rusanov flux with its dissipation scaled by d, ½ (F_L + F_R) − ½ d λ (U_R −
    /// U_L): against central differences of that flux (steps 10⁻⁶ of each side's
    /// conservative scale, so truncation ≈ 10⁻¹² of the flux's size), on a subsonic
    /// and a supersonic face with λ from either side; d = 1 is Rusanov's own.
    #[test]
    fn scaled_dissipation_is_the_jacobian_of_the_scaled_flux() {
        let gas = Gas::new(1.4, 287.05);
        let n = Vec3::new(0.48, -0.6, 0.64);
        let faces = [
            (
                prim(1.2, [100.0, 20.0, -5.0], 1.0e5),
                prim(1.1, [90.0, 30.0, 10.0], 0.9e5),
            ),
            (
                prim(0.3, [1500.0, -200.0, 50.0], 2.0e4),
                prim(2.5, [300.0, 100.0, -80.0], 6.0e5),
            ),
        ];
        let (inf, scale) = (faces[0].0, [1.0; 5]);
        let consts = FluxConstants {
            mach_inf: 5.0,
            wave_speed_smoothing: 0.0,
        };
        for d in [1.0, 0.75, 0.4] {
            let face = FaceFlux {
                gas: &gas,
                flux: FluxScheme::Rusanov,
                form: JacobianForm {
                    rusanov_share: 0.0,
                    dissipation: d,
                },
                inf: &inf,
                consts,
                scale: &scale,
            };
            let flux = |l: &Prim, r: &Prim| {
                let lam = gas.max_wave_speed(l, &n).max(gas.max_wave_speed(r, &n));
                let (fl, fr) = (gas.normal_flux(l, &n), gas.normal_flux(r, &n));
                let (ul, ur) = (gas.to_cons(l), gas.to_cons(r));
                Vec5::from_fn(|k, _| 0.5 * (fl[k] + fr[k]) - 0.5 * d * lam * (ur[k] - ul[k]))
            };
            for (l, r) in faces.iter().flat_map(|&(a, b)| [(a, b), (b, a)]) {
                let (ul, ur) = (gas.to_cons(&l), gas.to_cons(&r));
                let blocks = face.internal(&ul, &ur, &n, 1.0);
                let size = flux(&l, &r).abs().max() + flux(&r, &l).abs().max();
                for (side, jac) in blocks.iter().enumerate() {
                    let u0 = if side == 0 { ul } else { ur };
                    for j in 0..5 {
                        let h = 1e-6
                            * if j == 0 || j == 4 {
                                u0[j]
                            } else {
                                400.0 * u0[0]
                            };
                        let at = |dh: f64| {
                            let mut u = u0;
                            u[j] += dh;
                            let w = gas.to_prim(&u);
                            if side == 0 {
                                flux(&w, &r)
                            } else {
                                flux(&l, &w)
                            }
                        };
                        let change = (at(h) - at(-h)) * 0.5;
                        let err = (jac.column(j) * h - change).abs().max();
                        assert!(
                            err <= 1e-11 * size,
                            "d {d}, side {side}, column {j}: {err:e}"
                        );
                    }
                }
            }
        }
    }
}
