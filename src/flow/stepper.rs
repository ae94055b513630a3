//! Pseudo-time steppers: one step U ← U + ΔU of the steady iteration, given the
//! residual R(U) of this iteration. Every implicit stepper solves (an approximation
//! of) backward Euler (V/Δt + ∂R/∂U) ΔU = −R with the local time steps
//! V_i/Δt_i = Σ_f λ_f|S_f| / CFL; the explicit one marches Runge–Kutta stages.
//! The [`steady`](super::steady) driver and its [`control`](super::control)lers
//! choose the residual, the CFL and what happens after a step; a stepper only steps.

use rayon::prelude::*;

use super::discretization::Discretization;
use super::gas::{Cons, Gas};
use super::gmres::{Krylov, NewtonSystem};
use super::lusgs::lusgs;
use super::newton::NewtonStepper;
use super::residual::{residual, ResidualOptions, Workspace};
use super::settings::{Numerics, TimeScheme};
use crate::mesh::FluidMesh;

/// What a step needs besides the state and the workspace.
pub struct StepContext<'a> {
    pub mesh: &'a FluidMesh,
    pub disc: &'a Discretization,
    pub gas: &'a Gas,
    pub num: &'a Numerics,
    /// The residual being driven to zero this iteration (flux, order, limiter).
    pub opt: &'a ResidualOptions,
    pub cfl: f64,
    /// The residual drop of `u` (‖R‖ against the cold-start reference): with
    /// `num.residual_drop` it tells a step how much reduction the solve still needs.
    pub residual_drop: f64,
    /// Free-stream conservative scales (ρ∞, ρ∞V∞ ×3, ρ∞E∞) for norms and perturbations.
    pub u_scale: [f64; 5],
}

/// One pseudo-time step. `ws` holds R(`u`) and the face spectral radii on entry;
/// `u` is updated in place. Returns the first cell whose update was not finite.
pub trait Stepper {
    fn step(&mut self, cx: &StepContext, u: &mut [Cons], ws: &mut Workspace) -> Option<usize>;

    /// Krylov steps of the last step's linear solve (0: no Krylov solver).
    fn linear_iterations(&self) -> usize {
        0
    }

    /// The relative residual its last linear solve reached (None: no Krylov solve).
    fn linear_residual(&self) -> Option<f64> {
        None
    }
}

/// The stepper of `scheme`.
pub fn for_scheme(scheme: TimeScheme, mesh: &FluidMesh, num: &Numerics) -> Box<dyn Stepper> {
    let nc = mesh.n_cells();
    match scheme {
        TimeScheme::Newton => Box::new(NewtonStepper::new(mesh, num.newton_krylov_dim)),
        TimeScheme::LuSgs => Box::new(LuSgsStepper::new(nc)),
        TimeScheme::Gmres => Box::new(GmresStepper {
            lusgs: LuSgsStepper::new(nc),
            time_diag: vec![0.0; nc],
            krylov: Krylov::new(mesh, num.krylov_dim),
            scratch: Workspace::new(mesh),
            base: vec![[0.0; 5]; nc],
        }),
        TimeScheme::Rk4 => Box::new(Rk4Stepper {
            diag: vec![0.0; nc],
            du: vec![[0.0; 5]; nc],
            stage: vec![[0.0; 5]; nc],
        }),
    }
}

/// (CFL start, CFL cap) of a scheme: the explicit scheme is capped at `cfl_explicit`.
pub fn cfl_range(scheme: TimeScheme, num: &Numerics) -> (f64, f64) {
    match scheme {
        TimeScheme::LuSgs | TimeScheme::Gmres => (num.cfl_start, num.cfl_max),
        TimeScheme::Rk4 => (num.cfl_start.min(num.cfl_explicit), num.cfl_explicit),
        TimeScheme::Newton => (num.cfl_start, num.newton_cfl_max),
    }
}

/// U ← U + s ΔU per cell with s ≤ 1 halved until |Δρ| ≤ m ρ and |Δp| ≤ m p (and the
/// state is physical); a cell that cannot be updated so keeps its state this time.
/// Returns the first cell whose ΔU is not finite, if any.
pub fn apply_update(gas: &Gas, u: &mut [Cons], du: &[Cons], m: f64) -> Option<usize> {
    u.par_iter_mut()
        .zip(du.par_iter())
        .enumerate()
        .filter_map(|(i, (u, du))| {
            if du.iter().any(|v| !v.is_finite()) {
                return Some(i);
            }
            let w0 = gas.to_prim(u);
            let mut s = 1.0f64;
            if du[0].abs() > m * w0.rho {
                s = m * w0.rho / du[0].abs();
            }
            for _ in 0..16 {
                let trial: Cons = std::array::from_fn(|k| u[k] + s * du[k]);
                let w = gas.to_prim(&trial);
                if w.is_physical() && (w.p - w0.p).abs() <= m * w0.p {
                    *u = trial;
                    break;
                }
                s *= 0.5;
            }
            None
        })
        .min()
}

/// D_i = Σ_f λ_f|S_f| (1/CFL + extra): V/Δt plus, for LU-SGS, the ½ Σ λ|S| Jacobian part.
pub fn local_diagonal(mesh: &FluidMesh, lam: &[f64], cfl: f64, extra: f64, diag: &mut [f64]) {
    diag.par_iter_mut().enumerate().for_each(|(c, d)| {
        let s: f64 = mesh.cell_faces(c).iter().map(|&f| lam[f]).sum();
        *d = s * (1.0 / cfl + extra);
    });
}

/// Backward Euler by LU-SGS sweeps ([`super::lusgs`]).
pub struct LuSgsStepper {
    diag: Vec<f64>,
    neg: Vec<Cons>,
    du: Vec<Cons>,
}

impl LuSgsStepper {
    fn new(nc: usize) -> Self {
        Self {
            diag: vec![0.0; nc],
            neg: vec![[0.0; 5]; nc],
            du: vec![[0.0; 5]; nc],
        }
    }

    /// The LU-SGS diagonal at `cx.cfl` and the Newton step (D + O) ΔU = −R into `du`.
    fn solve(&mut self, cx: &StepContext, u: &[Cons], ws: &Workspace) {
        local_diagonal(cx.mesh, &ws.face_lambda, cx.cfl, 0.5, &mut self.diag);
        self.neg
            .par_iter_mut()
            .zip(ws.residual.par_iter())
            .for_each(|(b, r)| *b = r.map(|x| -x));
        lusgs(
            cx.mesh,
            cx.disc,
            cx.gas,
            u,
            &self.neg,
            &ws.face_lambda,
            &self.diag,
            cx.num.sgs_sweeps,
            &mut self.du,
        );
    }
}

impl Stepper for LuSgsStepper {
    fn step(&mut self, cx: &StepContext, u: &mut [Cons], ws: &mut Workspace) -> Option<usize> {
        self.solve(cx, u, ws);
        apply_update(cx.gas, u, &self.du, cx.num.max_relative_update)
    }
}

/// Backward Euler by Jacobian-free FGMRES preconditioned with LU-SGS ([`super::gmres`]);
/// the plain LU-SGS step when the Krylov solve makes no progress.
pub struct GmresStepper {
    lusgs: LuSgsStepper,
    time_diag: Vec<f64>,
    krylov: Krylov,
    /// The Krylov products' residual evaluations: the LU-SGS preconditioner reads
    /// the face spectral radii of R(U) in the driver's workspace throughout.
    scratch: Workspace,
    /// R₁(U) of the Jacobian's residual (defect correction: not R(U)).
    base: Vec<Cons>,
}

impl Stepper for GmresStepper {
    fn step(&mut self, cx: &StepContext, u: &mut [Cons], ws: &mut Workspace) -> Option<usize> {
        let lu = &mut self.lusgs;
        local_diagonal(cx.mesh, &ws.face_lambda, cx.cfl, 0.5, &mut lu.diag);
        local_diagonal(cx.mesh, &ws.face_lambda, cx.cfl, 0.0, &mut self.time_diag);
        self.scratch.nu_tilde.clone_from(&ws.nu_tilde);
        let jac = ResidualOptions {
            second_order: cx.opt.second_order && cx.num.newton_second_order,
            freeze_limiter: false,
            ..*cx.opt
        };
        residual(cx.mesh, cx.disc, cx.gas, &jac, u, &mut self.scratch);
        self.base.copy_from_slice(&self.scratch.residual);
        let sys = NewtonSystem {
            mesh: cx.mesh,
            disc: cx.disc,
            gas: cx.gas,
            jacobian: &jac,
            u,
            res: &ws.residual,
            base: &self.base,
            time_diag: &self.time_diag,
            diag: &lu.diag,
            scale: cx.u_scale,
        };
        let (diag, lam) = (&lu.diag, &ws.face_lambda);
        let mut precond = |v: &[Cons], z: &mut [Cons]| {
            lusgs(cx.mesh, cx.disc, cx.gas, u, v, lam, diag, 1, z);
        };
        let rel = self.krylov.solve(
            &sys,
            &mut self.scratch,
            cx.num.krylov_tol,
            0,
            &mut lu.du,
            &mut precond,
        );
        if rel.is_nan() || rel >= 0.99 {
            // No Krylov progress: take the plain LU-SGS step instead.
            lu.solve(cx, u, ws);
        }
        apply_update(cx.gas, u, &lu.du, cx.num.max_relative_update)
    }

    fn linear_iterations(&self) -> usize {
        self.krylov.steps
    }
}

/// Explicit four-stage Runge–Kutta, U⁽ˢ⁾ = U⁰ − α_s Δt/V R(U⁽ˢ⁻¹⁾), α = ¼, ⅓, ½, 1.
pub struct Rk4Stepper {
    diag: Vec<f64>,
    du: Vec<Cons>,
    stage: Vec<Cons>,
}

impl Stepper for Rk4Stepper {
    fn step(&mut self, cx: &StepContext, u: &mut [Cons], ws: &mut Workspace) -> Option<usize> {
        local_diagonal(cx.mesh, &ws.face_lambda, cx.cfl, 0.0, &mut self.diag);
        self.stage.copy_from_slice(u);
        for (s, alpha) in [0.25, 1.0 / 3.0, 0.5, 1.0].into_iter().enumerate() {
            if s > 0 {
                residual(cx.mesh, cx.disc, cx.gas, cx.opt, u, ws);
            }
            let (stage, diag) = (&self.stage, &self.diag);
            self.du.par_iter_mut().enumerate().for_each(|(i, d)| {
                *d = std::array::from_fn(|k| {
                    stage[i][k] - alpha * ws.residual[i][k] / diag[i] - u[i][k]
                })
            });
            let bad = apply_update(cx.gas, u, &self.du, cx.num.max_relative_update);
            if bad.is_some() {
                return bad;
            }
        }
        None
    }
}
