//! The Newton–Krylov stepper (`time_scheme = "newton"`): pseudo-transient Newton
//! (Kelley & Keyes, SIAM J. Numer. Anal. 35 (1998) 508–523) on
//! (V/Δt + ∂R/∂U) ΔU = −R, with the Jacobian of the full (second-order, viscous)
//! residual applied matrix-free ([`super::gmres`], FGMRES) and right-preconditioned
//! by the block ILU(0) ([`super::ilu`]) of the assembled first-order Jacobian of the
//! same flux and boundary conditions ([`super::jacobian`]), plus, for the viscous
//! models, a thin-layer diffusion approximation of the viscous flux Jacobian. With the switched-
//! evolution-relaxation CFL of [`super::control::Cfl`] growing to 10⁴…10⁶ the step
//! tends to Newton's, and the iteration converges to machine precision.

use super::gas::Cons;
use super::gmres::{Krylov, NewtonSystem};
use super::ilu::BlockIlu;
use super::jacobian::BlockMatrix;
use super::residual::Workspace;
use super::stepper::{apply_update, local_diagonal, StepContext, Stepper};
use super::viscous::diffusion_coefficients;
use crate::mesh::FluidMesh;

/// Assembled Jacobian (factorised in place), its pivots and the Krylov space,
/// allocated once per solve.
pub struct NewtonStepper {
    jac: BlockMatrix,
    ilu: BlockIlu,
    time_diag: Vec<f64>,
    weight: Vec<f64>,
    du: Vec<Cons>,
    /// Per-face viscous diffusion coefficients (viscous models only).
    kappa: Vec<f64>,
    krylov: Krylov,
}

impl NewtonStepper {
    pub fn new(mesh: &FluidMesh, disc: &super::Discretization, krylov_dim: usize) -> Self {
        let jac = BlockMatrix::new(mesh, disc);
        let nc = mesh.n_cells();
        Self {
            ilu: BlockIlu::new(&jac),
            jac,
            time_diag: vec![0.0; nc],
            weight: vec![0.0; nc],
            du: vec![[0.0; 5]; nc],
            kappa: vec![0.0; mesh.n_faces()],
            krylov: Krylov::new(mesh, krylov_dim),
        }
    }
}

impl Stepper for NewtonStepper {
    fn step(&mut self, cx: &StepContext, u: &mut [Cons], ws: &mut Workspace) -> Option<usize> {
        let lam = &ws.face_lambda;
        local_diagonal(cx.mesh, lam, cx.cfl, 0.0, &mut self.time_diag);
        local_diagonal(cx.mesh, lam, cx.cfl, 0.5, &mut self.weight);
        let o = cx.opt;
        let kappa = o.viscous.map(|_| {
            diffusion_coefficients(cx.mesh, cx.disc, &ws.prim, &ws.viscous, &mut self.kappa);
            self.kappa.as_slice()
        });
        self.jac.assemble(
            cx.mesh,
            cx.disc,
            cx.gas,
            o.flux,
            &o.inf,
            o.mach_inf,
            &cx.u_scale,
            u,
            &self.time_diag,
            kappa,
        );
        if !self.ilu.factor(&mut self.jac) {
            // A singular pivot: no step this time (the CFL controller cuts back).
            return Some(0);
        }
        // The matrix-free products see the same ν̃ and (frozen) limiter as R(U).
        self.krylov.ws.nu_tilde.clone_from(&ws.nu_tilde);
        self.krylov.ws.phi.clone_from(&ws.phi);
        let sys = NewtonSystem {
            mesh: cx.mesh,
            disc: cx.disc,
            gas: cx.gas,
            jacobian: o,
            u,
            res: &ws.residual,
            time_diag: &self.time_diag,
            diag: &self.weight,
            scale: cx.u_scale,
        };
        let (ilu, lu) = (&self.ilu, &self.jac);
        let mut precond = |v: &[Cons], z: &mut [Cons]| ilu.solve(lu, v, z);
        let rel = self
            .krylov
            .solve(&sys, cx.num.newton_krylov_tol, &mut self.du, &mut precond);
        if rel.is_nan() {
            return Some(0);
        }
        apply_update(cx.gas, u, &self.du, cx.num.max_relative_update)
    }
}
