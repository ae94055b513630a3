//! The half-slope Jacobian J_α = V/Δt + ∂R_α/∂U, the Newton–Krylov stepper's
//! preconditioner in the end-game (below `newton_half_slope_drop`,
//! [`super::newton`]). R_α is the second-order residual with the limited
//! Venkatakrishnan slopes, φ held fixed, scaled by α: α = 0 is the first-order
//! residual (whose Jacobian J₁ is [`super::jacobian`]'s), α = 1 the residual
//! itself. The block ILU(0) of J₁ is far from the second-order operator, and that
//! of J₂ (α = 1) breaks down on the medium and fine rods; α = ½ lies between, and
//! its ILU(0) makes each GMRES step about three times as effective on the coarse,
//! medium and fine rods alike (docs/flow.md, *A Jacobian between the two orders*).
//!
//! The face state of cell c on face f is, per primitive variable v,
//! q_cf = q_c + α φ_c Σ_f' β_ff' (q_f' − q_c), with β_ff' = (x_f − x_c)·L_c⁻¹ d_f' /
//! |d_f'|² the weights of the least-squares gradient ([`super::reconstruction`]),
//! q_f' the state across face f' of c: a neighbour cell, or the ghost G(q_c) of a
//! boundary face. So row i of J_α couples the cells within two faces of i, and by
//! the chain rule
//!
//! ∂(F̂_f |S_f|)/∂U_m = |S_f| Σ_{s = L, R} ∂F̂/∂U_s · ∂U/∂q(q_s) · ∂q_s/∂q_m · ∂q/∂U(q_m),
//!
//! with ∂F̂/∂U_s the flux's first-order face Jacobian taken at the reconstructed
//! states ([`FaceFlux`]) and ∂q_s/∂q_m diagonal in v except through a ghost, whose
//! ∂G/∂q is taken by one-sided differences. A face whose reconstructed state the
//! residual replaces by the cell value (positivity) is linearised at first order.
//! The columns share their factor ∂q/∂U(q_m), so a row is gathered in q and
//! multiplied by it once per block. Rows are assembled in parallel, each face's
//! blocks once per row it enters.

use nalgebra::Matrix3;
use rayon::prelude::*;

use super::discretization::{neighbour_centroid, Discretization};
use super::gas::{Gas, Prim};
use super::ilu::split_by;
use super::jacobian::{one_sided_columns, Block, BlockMatrix, FaceFlux, JacobianForm, Vec5};
use super::reconstruction::{prim_of, q_of};
use super::residual::{ResidualOptions, Workspace};
use super::shock_sensor::flux_face_sensor;
use crate::mesh::FluidMesh;

/// The slope scale α of the preconditioner's residual (measured: docs/flow.md).
pub const ALPHA: f64 = 0.5;

/// Rows per task of the parallel assembly.
const RUN: usize = 2048;

/// J_α on the pattern of the cells within two faces of each row.
#[derive(Debug, Clone)]
pub struct HalfSlopeJacobian {
    pub matrix: BlockMatrix,
}

/// The state J_α is taken at: the residual's workspace after R(U) (primitive
/// states, ghosts, gradients, limiter values and shock sensor).
pub struct Linearisation<'a> {
    pub mesh: &'a FluidMesh,
    pub d: &'a Discretization,
    pub face: FaceFlux<'a>,
    pub ws: &'a Workspace,
    /// Primitive scales (ρ∞, V∞ ×3, p∞) of the ghost differences.
    pub q_scale: [f64; 5],
}

impl<'a> Linearisation<'a> {
    /// At the state of `ws` (after R(U) of `opt`), with the face Jacobians of
    /// `form` and the conservative scales `scale` for their differences.
    pub fn new(
        mesh: &'a FluidMesh,
        d: &'a Discretization,
        gas: &'a Gas,
        opt: &'a ResidualOptions,
        form: JacobianForm,
        scale: &'a [f64; 5],
        ws: &'a Workspace,
    ) -> Self {
        let (inf, v) = (&opt.inf, opt.inf.vel.norm());
        Self {
            mesh,
            d,
            face: FaceFlux {
                gas,
                flux: opt.flux,
                form,
                inf,
                consts: opt.flux_constants,
                scale,
            },
            ws,
            q_scale: [inf.rho, v, v, v, inf.p],
        }
    }
}

impl HalfSlopeJacobian {
    pub fn new(mesh: &FluidMesh, d: &Discretization) -> Self {
        let neighbours = |c: usize| {
            mesh.cell_faces(c)
                .iter()
                .filter_map(move |&f| d.other(mesh, f, c))
        };
        let matrix = BlockMatrix::from_rows(mesh.n_cells(), |c| {
            neighbours(c)
                .flat_map(|n| neighbours(n).chain(std::iter::once(n)))
                .collect()
        });
        Self { matrix }
    }

    /// Assembles J_α (α = [`ALPHA`]) at the state of `lin`, `time_diag[i]` =
    /// V_i/Δt_i.
    pub fn assemble(&mut self, lin: &Linearisation, time_diag: &[f64]) {
        let BlockMatrix {
            row_start,
            col,
            val,
            ..
        } = &mut self.matrix;
        let n = row_start.len() - 1;
        let cuts: Vec<usize> = (0..n).step_by(RUN).chain(std::iter::once(n)).collect();
        let runs = split_by(val, cuts.iter().map(|&r| row_start[r]));
        let (row_start, col) = (&*row_start, &*col);
        runs.into_par_iter().enumerate().for_each(|(k, vals)| {
            let mut acc = Vec::new();
            let mut at = 0;
            for i in cuts[k]..cuts[k + 1] {
                let cols = &col[row_start[i]..row_start[i + 1]];
                acc.clear();
                acc.resize(cols.len(), Block::zeros());
                let mut row = Row {
                    cols,
                    acc: &mut acc,
                };
                lin.row(i, &mut row);
                let gas = lin.face.gas;
                for (j, (&m, b)) in cols.iter().zip(row.acc.iter()).enumerate() {
                    let mut block = b * gas.prim_jacobian(&lin.ws.prim[m]);
                    if m == i {
                        block += Block::identity() * time_diag[i];
                    }
                    vals[at + j] = block.cast::<f32>();
                }
                at += cols.len();
            }
        });
    }
}

/// One row's blocks in primitive columns, ∂R_α,i/∂q_m, by column.
struct Row<'a> {
    cols: &'a [usize],
    acc: &'a mut [Block],
}

impl Row<'_> {
    fn add(&mut self, m: usize, b: &Block) {
        if let Ok(k) = self.cols.binary_search(&m) {
            self.acc[k] += b;
        }
    }
}

impl Linearisation<'_> {
    /// Row i: every face of cell i, both sides of an internal one.
    fn row(&self, i: usize, row: &mut Row) {
        let (mesh, d, ws) = (self.mesh, self.d, self.ws);
        let gas = self.face.gas;
        for &f in mesh.cell_faces(i) {
            let sign = if mesh.owner[f] == i { 1.0 } else { -1.0 };
            let (o, n) = (mesh.owner[f], &d.normal[f]);
            let omega = flux_face_sensor(self.face.flux, &ws.face_sensor, f);
            let area = sign * d.area[f];
            let l = self.state(o, f);
            if f < d.n_internal {
                let nb = mesh.neighbour[f];
                let r = self.state(nb, f);
                let physical = l.is_physical() && r.is_physical();
                let (l, r) = if physical {
                    (l, r)
                } else {
                    (ws.prim[o], ws.prim[nb])
                };
                let [jl, jr] = self
                    .face
                    .internal(&gas.to_cons(&l), &gas.to_cons(&r), n, omega);
                self.add_side(row, &(jl * gas.cons_jacobian(&l) * area), o, f, physical);
                self.add_side(row, &(jr * gas.cons_jacobian(&r) * area), nb, f, physical);
            } else {
                let physical = l.is_physical();
                let l = if physical { l } else { ws.prim[o] };
                let bc = &d.bc[f - d.n_internal];
                let j = self.face.boundary(&gas.to_cons(&l), n, bc, omega);
                self.add_side(row, &(j * gas.cons_jacobian(&l) * area), o, f, physical);
            }
        }
    }

    /// The reconstructed state of cell c on face f with the slopes × α.
    fn state(&self, c: usize, f: usize) -> Prim {
        let ws = self.ws;
        let r = self.mesh.face_centroid[f] - self.mesh.cell_centroid[c];
        let (q, phi, g) = (q_of(&ws.prim[c]), &ws.phi[c], &ws.grad[c]);
        prim_of(&std::array::from_fn(|v| {
            q[v] + ALPHA * phi[v] * g[v].dot(&r)
        }))
    }

    /// Adds a · ∂q_cf/∂q_m to the row's columns m (the stencil of c), `a` the
    /// face's ∂(F̂|S|)/∂q of c's side; at first order (`second` false) only m = c.
    fn add_side(&self, row: &mut Row, a: &Block, c: usize, f: usize, second: bool) {
        let (mesh, d) = (self.mesh, self.d);
        if !second {
            row.add(c, a);
            return;
        }
        let xc = mesh.cell_centroid[c];
        let r = mesh.face_centroid[f] - xc;
        let phi = &self.ws.phi[c];
        let lsq: &Matrix3<f64> = &d.lsq_inv[c];
        let mut own = Block::identity();
        for &g in mesh.cell_faces(c) {
            let dx = neighbour_centroid(mesh, &d.ghost_centroid, g, c, d.n_internal) - xc;
            let beta = r.dot(&(lsq * dx)) / dx.norm_squared();
            let s = Vec5::from_fn(|v, _| ALPHA * phi[v] * beta);
            for v in 0..5 {
                own[(v, v)] -= s[v];
            }
            match d.other(mesh, g, c) {
                Some(m) => row.add(m, &scale_columns(a, &s)),
                None => own += Block::from_diagonal(&s) * self.ghost_jacobian(c, g),
            }
        }
        row.add(c, &(a * own));
    }

    /// ∂G/∂q of the ghost of boundary face g at cell c's state, by one-sided
    /// differences with steps 10⁻⁷ (|q_k| + 10⁻² s_k).
    fn ghost_jacobian(&self, c: usize, g: usize) -> Block {
        let (d, gas) = (self.d, self.face.gas);
        let bc = d.bc[g - d.n_internal];
        let n = &d.normal[g];
        let q = q_of(&self.ws.prim[c]);
        let ghost = |x: &[f64; 5]| q_of(&bc.ghost(gas, &prim_of(x), n, self.face.inf));
        one_sided_columns(&q, &self.q_scale, Vec5::from(ghost(&q)), ghost)
    }
}

/// a · diag(s).
fn scale_columns(a: &Block, s: &Vec5) -> Block {
    let mut b = *a;
    for (k, sk) in s.iter().enumerate() {
        b.column_mut(k).scale_mut(*sk);
    }
    b
}
