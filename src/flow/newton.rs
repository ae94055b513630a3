//! The Newton–Krylov stepper (`time_scheme = "newton"`): pseudo-transient Newton
//! (Kelley & Keyes, SIAM J. Numer. Anal. 35 (1998) 508–523) on
//! (V/Δt + ∂R/∂U) ΔU = −R, with the Jacobian of the full (second-order, viscous)
//! residual applied matrix-free ([`super::gmres`], GMRES) and right-preconditioned
//! by the block ILU(0) ([`super::ilu`]) of the assembled first-order Jacobian of the
//! same flux and boundary conditions ([`super::jacobian`]), plus, for the viscous
//! models, a thin-layer diffusion approximation of the viscous flux Jacobian. Below a
//! residual drop of `newton_half_slope_drop` the preconditioner becomes the ILU(0)
//! of the half-slope Jacobian ([`super::half_slope`]), which lies nearer the
//! second-order operator (Euler, Venkatakrishnan limiter). With the switched-
//! evolution-relaxation CFL of [`super::control::Cfl`] growing to 10⁴…10⁶ the step
//! tends to Newton's, and the iteration converges to machine precision. Each linear
//! solve goes to the Eisenstat–Walker tolerance ([`Forcing`]). The steady driver
//! hands the iteration to Newton only once LU-SGS has carried the second-order
//! transient down ([`super::control::Handover`]).

use super::control::linear_solve_succeeded;
use super::gas::Cons;
use super::gmres::{Krylov, NewtonSystem};
use super::half_slope::{HalfSlopeJacobian, Linearisation};
use super::ilu::BlockIlu;
use super::jacobian::{BlockMatrix, FirstOrderJacobian, JacobianForm};
use super::residual::Workspace;
use super::stepper::{apply_update, local_diagonal, StepContext, Stepper};
use super::viscous::diffusion_coefficients;
use crate::mesh::FluidMesh;

/// Assembled Jacobian (factorised in place), its pivots and the Krylov space,
/// allocated once per solve.
pub struct NewtonStepper {
    /// The Jacobian of the preconditioner (none before the first factorisation).
    jac: Option<Preconditioner>,
    ilu: BlockIlu,
    /// The half-slope Jacobian has taken over (it keeps the preconditioner from
    /// then on), or its factorisation failed (J₁ keeps it from then on).
    half_slope: HalfSlopeState,
    time_diag: Vec<f64>,
    weight: Vec<f64>,
    du: Vec<Cons>,
    /// R(U) of this step: the matrix-free products evaluate their residuals in the
    /// driver's workspace, which holds it on entry.
    rhs: Vec<Cons>,
    /// Per-face viscous diffusion coefficients (viscous models only).
    kappa: Vec<f64>,
    krylov: Krylov,
    forcing: Forcing,
    /// The relative residual of the last linear solve.
    linear_residual: Option<f64>,
    /// The CFL of the factorisation held in `jac`, and the steps it has served.
    factored: Option<(f64, usize)>,
}

/// The Eisenstat–Walker forcing term, the relative tolerance of each linear solve
/// (SIAM J. Sci. Comput. 17 (1996) 16–32, choice 2 with γ = 0.9, α = 2, and their
/// safeguard; Kelley, *Iterative Methods for Linear and Nonlinear Equations*, SIAM
/// 1995, §6.3): η_k = γ (‖R_k‖/‖R_{k−1}‖)², raised to γ η_{k−1}² when that exceeds
/// 0.1 (so that one large drop does not tighten a loose solve at once), kept within
/// [η_min, [`Self::MAX`]]. Loose while the residual falls slowly (the
/// pseudo-transient and limiter-switching phase, where a tighter solve buys
/// nothing), tight in the quadratic end-game.
#[derive(Debug, Clone, Copy)]
struct Forcing {
    prev_norm: f64,
    prev_eta: f64,
}

impl Forcing {
    const GAMMA: f64 = 0.9;
    /// Loosest tolerance, Kelley's η_max. Measured against 0.3 (docs/flow.md,
    /// *The forcing term's ceiling*): the fine rod's limiter-switching phase takes
    /// 561 Krylov steps instead of 754, because a tight solve there buys a step
    /// that the next residual does not follow.
    const MAX: f64 = 0.9;

    fn new() -> Self {
        Self {
            prev_norm: f64::NAN,
            prev_eta: f64::NAN,
        }
    }

    /// η for a right-hand side of norm `norm`, at least `eta_min`, and at least half
    /// the reduction the solve still needs (`needed`: the stop's residual drop over
    /// the current one), so that the last step does not oversolve (Kelley 1995,
    /// Eq. 6.20).
    fn next(&mut self, norm: f64, eta_min: f64, needed: f64) -> f64 {
        let mut eta = if self.prev_norm.is_finite() && self.prev_norm > 0.0 {
            Self::GAMMA * (norm / self.prev_norm).powi(2)
        } else {
            Self::MAX
        };
        self.prev_norm = norm;
        let safeguard = Self::GAMMA * self.prev_eta.powi(2);
        if safeguard > 0.1 {
            eta = eta.max(safeguard);
        }
        let floor = if needed.is_finite() {
            eta_min.max(0.5 * needed)
        } else {
            eta_min
        };
        self.prev_eta = eta.clamp(floor.min(Self::MAX), Self::MAX);
        self.prev_eta
    }
}

impl NewtonStepper {
    pub fn new(mesh: &FluidMesh, krylov_dim: usize) -> Self {
        let nc = mesh.n_cells();
        Self {
            jac: None,
            ilu: BlockIlu::empty(),
            half_slope: HalfSlopeState::Waiting,
            time_diag: vec![0.0; nc],
            weight: vec![0.0; nc],
            du: vec![[0.0; 5]; nc],
            rhs: vec![[0.0; 5]; nc],
            kappa: vec![0.0; mesh.n_faces()],
            krylov: Krylov::new(mesh, krylov_dim),
            forcing: Forcing::new(),
            linear_residual: None,
            factored: None,
        }
    }

    /// Assembles the preconditioner's Jacobian at `u` with the time term of this
    /// step and factorises it; false at a singular pivot (nothing is then held for
    /// reuse). A singular half-slope factorisation hands the preconditioner back to
    /// J₁ for the rest of the solve.
    fn factorise(&mut self, cx: &StepContext, u: &[Cons], ws: &Workspace) -> bool {
        let half = self.wants_half_slope(cx);
        if !self.holds(half) {
            // Free the old Jacobian before the new one is allocated.
            self.jac = None;
            let jac = if half {
                Preconditioner::HalfSlope(HalfSlopeJacobian::new(cx.mesh, cx.disc))
            } else {
                Preconditioner::FirstOrder(FirstOrderJacobian::new(cx.mesh, cx.disc))
            };
            self.ilu = BlockIlu::new(jac.matrix());
            self.jac = Some(jac);
        }
        let Some(jac) = self.jac.as_mut() else {
            return false;
        };
        match jac {
            Preconditioner::FirstOrder(j) => {
                assemble_first_order(j, cx, u, ws, &self.time_diag, &mut self.kappa)
            }
            Preconditioner::HalfSlope(j) => {
                let form = JacobianForm {
                    dissipation: 1.0,
                    ..JacobianForm::of(cx.num)
                };
                let (mesh, disc, scale) = (cx.mesh, cx.disc, &cx.u_scale);
                let lin = Linearisation::new(mesh, disc, cx.gas, cx.opt, form, scale, ws);
                j.assemble(&lin, &self.time_diag);
            }
        }
        let factored = self.ilu.factor(jac.matrix_mut());
        self.factored = factored.then_some((cx.cfl, 1));
        if !factored && half {
            self.half_slope = HalfSlopeState::Failed;
            return self.factorise(cx, u, ws);
        }
        factored
    }

    /// Whether this step's preconditioner is J_½: it has taken over and still
    /// applies.
    fn wants_half_slope(&self, cx: &StepContext) -> bool {
        self.half_slope == HalfSlopeState::Active && half_slope_fits(cx.opt)
    }

    /// Whether the Jacobian held is J_½ (`half`) or J₁ (not `half`).
    fn holds(&self, half: bool) -> bool {
        self.jac.as_ref().is_some_and(|j| j.is_half_slope() == half)
    }
}

/// Assembles J₁ (with the thin-layer viscous approximation for the viscous models)
/// at `u`.
fn assemble_first_order(
    jac: &mut FirstOrderJacobian,
    cx: &StepContext,
    u: &[Cons],
    ws: &Workspace,
    time_diag: &[f64],
    kappa: &mut [f64],
) {
    let o = cx.opt;
    let kappa = o.viscous.map(|_| {
        diffusion_coefficients(cx.mesh, cx.disc, &ws.prim, &ws.viscous, kappa);
        &*kappa
    });
    jac.assemble(
        cx.mesh,
        cx.disc,
        cx.gas,
        o.flux,
        JacobianForm::of(cx.num),
        &o.inf,
        o.flux_constants,
        &cx.u_scale,
        u,
        &ws.face_sensor,
        time_diag,
        kappa,
    );
}

/// The Jacobian the preconditioner factorises.
enum Preconditioner {
    FirstOrder(FirstOrderJacobian),
    HalfSlope(HalfSlopeJacobian),
}

impl Preconditioner {
    fn is_half_slope(&self) -> bool {
        matches!(self, Self::HalfSlope(_))
    }

    fn matrix(&self) -> &BlockMatrix {
        match self {
            Self::FirstOrder(j) => &j.matrix,
            Self::HalfSlope(j) => &j.matrix,
        }
    }

    fn matrix_mut(&mut self) -> &mut BlockMatrix {
        match self {
            Self::FirstOrder(j) => &mut j.matrix,
            Self::HalfSlope(j) => &mut j.matrix,
        }
    }
}

/// Whether the half-slope Jacobian preconditions ([`super::half_slope`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum HalfSlopeState {
    /// Not yet: J₁ preconditions.
    Waiting,
    /// It has taken over.
    Active,
    /// Its factorisation failed: J₁ preconditions to the end.
    Failed,
}

/// Whether J_½ applies to this phase's residual `o` (the limiter and the flux are
/// [`super::Numerics::half_slope_serves`]'s): second order and inviscid (J₁
/// carries the viscous approximation).
fn half_slope_fits(o: &super::ResidualOptions) -> bool {
    o.second_order && o.viscous.is_none()
}

impl Stepper for NewtonStepper {
    fn step(&mut self, cx: &StepContext, u: &mut [Cons], ws: &mut Workspace) -> Option<usize> {
        let lam = &ws.face_lambda;
        local_diagonal(cx.mesh, lam, cx.cfl, 0.0, &mut self.time_diag);
        local_diagonal(cx.mesh, lam, cx.cfl, 0.5, &mut self.weight);
        let lag = cx.num.newton_preconditioner_lag;
        if self.half_slope == HalfSlopeState::Waiting
            && cx.num.half_slope_serves()
            && half_slope_fits(cx.opt)
            && cx.residual_drop <= cx.num.newton_half_slope_drop
        {
            self.half_slope = HalfSlopeState::Active;
        }
        let current = self.holds(self.wants_half_slope(cx));
        if current && reuses(self.factored, cx.cfl, lag, self.linear_residual) {
            self.factored = self.factored.map(|(cfl, age)| (cfl, age + 1));
        } else if !self.factorise(cx, u, ws) {
            // A singular pivot: no step this time (the CFL controller cuts back).
            return Some(0);
        }
        let o = cx.opt;
        // The matrix-free products run in `ws`, so they see the same ν̃ and (frozen)
        // limiter as R(U); its residual is kept.
        self.rhs.copy_from_slice(&ws.residual);
        let sys = NewtonSystem {
            mesh: cx.mesh,
            disc: cx.disc,
            gas: cx.gas,
            jacobian: o,
            u,
            res: &self.rhs,
            base: &self.rhs,
            time_diag: &self.time_diag,
            diag: &self.weight,
            scale: cx.u_scale,
        };
        let Some(jac) = self.jac.as_ref() else {
            return Some(0);
        };
        let (ilu, lu) = (&self.ilu, jac.matrix());
        let mut precond = |v: &[Cons], z: &mut [Cons]| ilu.solve(lu, v, z);
        let needed = cx.num.residual_drop / cx.residual_drop;
        let tol = self
            .forcing
            .next(sys.rhs_norm(), cx.num.newton_krylov_tol, needed);
        let rel = self.krylov.solve(
            &sys,
            ws,
            tol,
            cx.num.newton_krylov_restarts,
            &mut self.du,
            &mut precond,
        );
        self.linear_residual = Some(rel);
        if rel.is_nan() {
            return Some(0);
        }
        apply_update(cx.gas, u, &self.du, cx.num.max_relative_update)
    }

    fn linear_iterations(&self) -> usize {
        self.krylov.steps
    }

    fn linear_residual(&self) -> Option<f64> {
        self.linear_residual
    }
}

/// Whether the factorisation `factored` (its CFL and the steps it has served) serves
/// a step at `cfl` after a solve that ended at `last`: while the CFL has stayed
/// where it was made (in practice the cap), that solve succeeded, and it has served
/// fewer than `lag` steps.
fn reuses(factored: Option<(f64, usize)>, cfl: f64, lag: usize, last: Option<f64>) -> bool {
    factored.is_some_and(|(made_at, age)| {
        made_at == cfl && age < lag && last.is_some_and(linear_solve_succeeded)
    })
}

#[cfg(test)]
mod tests {
    use super::{reuses, Forcing};

    #[test]
    fn the_preconditioner_serves_only_at_its_own_cfl_after_a_good_solve() {
        let made = Some((1e6, 1));
        assert!(reuses(made, 1e6, 100, Some(0.4)));
        assert!(!reuses(None, 1e6, 100, Some(0.4)), "nothing factorised yet");
        assert!(!reuses(made, 5e5, 100, Some(0.4)), "the CFL moved");
        assert!(!reuses(made, 1e6, 100, Some(0.95)), "the last solve failed");
        assert!(
            !reuses(made, 1e6, 100, Some(f64::NAN)),
            "the last solve broke down"
        );
        assert!(!reuses(made, 1e6, 1, Some(0.4)), "lag 1: every step");
        assert!(reuses(Some((1e6, 99)), 1e6, 100, Some(0.4)));
        assert!(
            !reuses(Some((1e6, 100)), 1e6, 100, Some(0.4)),
            "served its lag"
        );
    }

    #[test]
    fn forcing_follows_eisenstat_walker_choice_2_within_its_bounds() {
        let mut f = Forcing::new();
        // No history: the loosest tolerance.
        assert_eq!(f.next(1.0, 1e-3, f64::NAN), Forcing::MAX);
        // ‖R‖ falls 10× after η = 0.9: 0.9 · 10⁻², but the safeguard keeps
        // γ η_{k−1}² = 0.729.
        assert!((f.next(0.1, 1e-3, f64::NAN) - 0.729).abs() < 1e-15);
        // Again 10×: the safeguard 0.9 · 0.729² = 0.478 still acts.
        let guard = 0.9 * 0.729f64.powi(2);
        assert!((f.next(1e-2, 1e-3, f64::NAN) - guard).abs() < 1e-15);
        // ‖R‖ halves: η = 0.9 · 0.25 = 0.225 against the safeguard 0.9 · 0.478² = 0.206.
        assert!((f.next(5e-3, 1e-3, f64::NAN) - 0.225).abs() < 1e-15);
        // 10× after 0.225: the safeguard (0.046) is below 0.1 and off: η = 0.009.
        assert!((f.next(5e-4, 1e-3, f64::NAN) - 0.009).abs() < 1e-15);
        // 100×: 0.9e-4, clamped up to η_min.
        assert_eq!(f.next(5e-6, 1e-3, f64::NAN), 1e-3);
        // 100× again, but the stop is only 1/40 of the way down: η = 0.5/40.
        assert!((f.next(5e-8, 1e-3, 1.0 / 40.0) - 0.0125).abs() < 1e-15);
        // A rising residual cannot loosen beyond the maximum.
        assert_eq!(f.next(1e-5, 1e-3, f64::NAN), Forcing::MAX);
        // Halving after η = 0.9 keeps the safeguard 0.729; but past the stop (needed
        // > 1) no looser than the maximum either.
        assert!((f.next(5e-6, 1e-3, f64::NAN) - 0.729).abs() < 1e-15);
        assert_eq!(f.next(5e-8, 1e-3, 3.0), Forcing::MAX);
        // 100× after 0.9, the stop 1/40 of the way down: the safeguard 0.729 wins
        // over 0.5/40 (the needed floor is only a floor).
        assert!((f.next(5e-10, 1e-3, 1.0 / 40.0) - 0.729).abs() < 1e-15);
    }
}
