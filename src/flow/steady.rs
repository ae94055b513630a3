//! Steady state by pseudo-time marching: the driver that evaluates the residual,
//! asks the [`control`](super::control)lers (start-up phases, CFL, stopping,
//! divergence recovery) what to do, and lets a [`stepper`](super::stepper) (LU-SGS,
//! Jacobian-free GMRES, RK4) take the pseudo-time step.

use std::time::Instant;

use super::control::{Cfl, ForceSettled, GoodState, Handover, Phases, StallAction, StallWatch};
use super::discretization::Discretization;
use super::flux::{FluxConstants, FluxScheme};
use super::forces::{integrate, Forces};
use super::friction::{add_friction, LoadSplit, ViscousFields};
use super::gas::{Cons, Gas, Prim};
use super::residual::{residual, ResidualOptions, Workspace};
use super::settings::{FlowSettings, TimeScheme};
use super::state::FlowState;
use super::stepper::{self, StepContext};
use super::turbulence::SaSolver;
use super::viscous::Transport;
use super::FlowError;
use crate::mesh::FluidMesh;

/// Progress of one iteration (handed to the caller's callback).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    pub iteration: usize,
    /// Residual norm relative to the reference.
    pub residual_drop: f64,
    pub cfl: f64,
    pub cd: Option<f64>,
    pub second_order: bool,
    pub max_iterations: usize,
    /// Cells of the mesh being solved (a grid-sequenced solve passes through coarser ones).
    pub cells: usize,
    /// The flux being solved with (a `start_flux` start passes through another one).
    pub flux: FluxScheme,
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    ResidualDrop,
    DragSettled,
    MaxIterations,
    /// Newton's residual stopped falling with the limiter frozen, also after a
    /// refreeze ([`StallWatch`]).
    Stalled,
}

impl StopReason {
    pub fn name(self) -> &'static str {
        match self {
            Self::ResidualDrop => "residual-drop",
            Self::DragSettled => "drag-settled",
            Self::MaxIterations => "max-iterations",
            Self::Stalled => "stalled",
        }
    }

    /// Whether the solve met one of its convergence criteria.
    pub fn converged(self) -> bool {
        matches!(self, Self::ResidualDrop | Self::DragSettled)
    }
}

/// One row of the convergence history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationRecord {
    pub iteration: usize,
    pub residual: f64,
    pub residual_drop: f64,
    pub cfl: f64,
    pub cd: f64,
    /// Krylov steps of this iteration's linear solve (0 for LU-SGS and RK4).
    pub linear_iterations: usize,
    /// The relative residual that solve reached (NaN without a Krylov solve).
    pub linear_residual: f64,
}

/// The converged (or last) solution with its loads and history.
#[derive(Debug, Clone)]
pub struct FlowResult {
    pub state: FlowState,
    /// Primitive variables per cell.
    pub prim: Vec<Prim>,
    /// Per cell, the mean-flow residual of the last evaluation scaled as in the
    /// residual norm and over the cold-start reference, so that its RMS is the
    /// residual drop (`Residual` in `fluid.vtu`: where a stalled solve sits).
    pub cell_residual: Vec<f64>,
    /// Reconstructed interior state on each boundary face (index f − n_internal).
    pub boundary_state: Vec<Prim>,
    pub forces: Option<Forces>,
    pub iterations: usize,
    pub stop: StopReason,
    pub residual_drop: f64,
    pub history: Vec<IterationRecord>,
    /// CFL restarts after a divergence.
    pub retries: usize,
    pub wall_time_s: f64,
    /// Viscous models: μ, μ_t, ν̃, wall distance, wall friction, y⁺ and the
    /// pressure/friction split of `forces` (which is their sum).
    pub viscous: Option<ViscousFields>,
}

/// Scaled RMS residual: √(mean_i Σ_k (R_ik / (s_k V_i^(2/3)))²), s = free-stream fluxes.
fn residual_norm(mesh: &FluidMesh, res: &[Cons], scale: &[f64; 5]) -> f64 {
    let sum = super::reduction::sum(res.len(), |i| cell_residual_sq(mesh, res, scale, i));
    (sum / res.len().max(1) as f64).sqrt()
}

/// Cell i's term Σ_k (R_ik / (s_k V_i^(2/3)))² of [`residual_norm`].
fn cell_residual_sq(mesh: &FluidMesh, res: &[Cons], scale: &[f64; 5], i: usize) -> f64 {
    let a = mesh.cell_volume[i].powf(2.0 / 3.0);
    (0..5)
        .map(|k| (res[i][k] / (scale[k] * a)).powi(2))
        .sum::<f64>()
}

/// Per cell, √(Σ_k (R_ik / (s_k V_i^(2/3)))²) over the cold-start reference: the
/// field whose RMS is the residual drop ([`FlowResult::cell_residual`]).
fn cell_residuals(mesh: &FluidMesh, res: &[Cons], scale: &[f64; 5], reference: f64) -> Vec<f64> {
    (0..res.len())
        .map(|i| cell_residual_sq(mesh, res, scale, i).sqrt() / reference)
        .collect()
}

fn check_state(mesh: &FluidMesh, gas: &Gas, state: &FlowState) -> Result<(), FlowError> {
    if state.cons.len() != mesh.n_cells() {
        return Err(FlowError::StateSize {
            cells: mesh.n_cells(),
            state: state.cons.len(),
        });
    }
    if let Some(c) = state
        .cons
        .iter()
        .position(|u| !gas.to_prim(u).is_physical())
    {
        return Err(FlowError::NonPhysicalInitialState { cell: c });
    }
    Ok(())
}

/// The fixed data of one solve: mesh, discretisation, gas, settings and scales.
struct Problem<'a> {
    mesh: &'a FluidMesh,
    disc: Discretization,
    gas: Gas,
    settings: &'a FlowSettings,
    viscous: Option<Transport>,
    /// Free-stream flux scales (residual norm) and conservative scales.
    flux_scale: [f64; 5],
    u_scale: [f64; 5],
}

impl<'a> Problem<'a> {
    fn new(mesh: &'a FluidMesh, settings: &'a FlowSettings) -> Result<Self, FlowError> {
        let fs = &settings.freestream;
        let gas = fs.gas;
        let disc = Discretization::new(mesh, |name| settings.boundary_for(name))?;
        let (rho, v) = (fs.prim.rho, fs.speed().max(1e-12));
        let h_inf = gas.total_enthalpy(&fs.prim);
        let e_inf = gas.to_cons(&fs.prim)[4];
        Ok(Self {
            mesh,
            disc,
            gas,
            settings,
            viscous: settings.model.is_viscous().then_some(settings.transport),
            flux_scale: [
                rho * v,
                rho * v * v,
                rho * v * v,
                rho * v * v,
                rho * v * h_inf,
            ],
            u_scale: [rho, rho * v, rho * v, rho * v, e_inf],
        })
    }

    /// The residual options of `phases`' current phase.
    fn options(&self, phases: &Phases) -> ResidualOptions {
        let (num, fs) = (&self.settings.numerics, &self.settings.freestream);
        let (flux, second_order) = phases.scheme(num);
        ResidualOptions {
            flux,
            second_order,
            limiter: num.limiter,
            limiter_k: num.limiter_k,
            freeze_limiter: second_order && phases.limiter_frozen(num),
            anti_diffusion: num.anti_diffusion,
            l_ref: num.limiter_length,
            inf: fs.prim,
            flux_constants: FluxConstants {
                mach_inf: fs.mach,
                wave_speed_smoothing: num.wave_speed_smoothing,
            },
            viscous: self.viscous,
        }
    }

    /// Wall loads of the last residual evaluation (pressure, plus friction for the
    /// viscous models) and their pressure/friction split.
    fn forces(&self, ws: &Workspace) -> (Option<Forces>, Option<LoadSplit>) {
        let fs = &self.settings.freestream;
        let Some(r) = &self.settings.forces else {
            return (None, None);
        };
        let ni = self.disc.n_internal;
        let p = integrate(self.mesh, r, fs.prim.p, fs.dynamic_pressure(), |f| {
            ws.boundary_state[f - ni].p
        });
        match self.viscous {
            Some(_) => add_friction(
                self.mesh,
                r,
                fs.dynamic_pressure(),
                p,
                &ws.viscous.wall_shear,
            ),
            None => (p, None),
        }
    }
}

/// How a solve starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Start {
    /// From a safe initial state: the first-order start-up phases, the LU-SGS
    /// hand-over, the reference residual taken from the first iterations.
    Cold,
    /// From a converged nearby state (a restart, a coupling iteration): its
    /// reference is kept, so a converged state stops at once; no start-up.
    Warm,
    /// From a coarser grid's solution carried to this mesh (grid sequencing): the
    /// shock already stands, so the first-order phases are skipped, but the LU-SGS
    /// hand-over is kept; the reference is given ([`reference_residual`]) or,
    /// if not, taken as in a cold start.
    Prolonged,
}

/// Marches `state` on `mesh` to a steady state. `progress` is called once per
/// iteration. Warm start: pass the previous result's state (its reference residual
/// is kept, so a converged state stops at once). A state `carried` from a coarser
/// grid starts at second order.
pub fn solve(
    mesh: &FluidMesh,
    state: FlowState,
    settings: &FlowSettings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<FlowResult, FlowError> {
    let start = match (state.carried, state.reference_residual) {
        (true, _) => Start::Prolonged,
        (false, Some(_)) => Start::Warm,
        (false, None) => Start::Cold,
    };
    march(mesh, state, start, settings, progress)
}

/// The residual norm of a cold start's first iteration at `state` (first-order
/// Rusanov, the mean flow's equations): what a cold solve from `state` measures its
/// residual drop against, so that drops of cold and sequenced solves compare.
pub fn reference_residual(
    mesh: &FluidMesh,
    state: &FlowState,
    settings: &FlowSettings,
) -> Result<f64, FlowError> {
    check_state(mesh, &settings.freestream.gas, state)?;
    let pb = Problem::new(mesh, settings)?;
    let mut ws = Workspace::new(mesh);
    let opt = pb.options(&Phases::new(false, false));
    residual(mesh, &pb.disc, &pb.gas, &opt, &state.cons, &mut ws);
    Ok(residual_norm(mesh, &ws.residual, &pb.flux_scale))
}

fn march(
    mesh: &FluidMesh,
    state: FlowState,
    start: Start,
    settings: &FlowSettings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<FlowResult, FlowError> {
    let t0 = Instant::now();
    let num = &settings.numerics;
    check_state(mesh, &settings.freestream.gas, &state)?;
    let pb = Problem::new(mesh, settings)?;
    let mut ws = Workspace::new(mesh);
    let mut sa = SaSolver::for_model(mesh, &pb.disc, settings, state.nu_tilde, &mut ws.nu_tilde)?;
    let mut u = state.cons;
    let mut reference = state.reference_residual;
    let measure_reference = reference.is_none();
    let warm = start == Start::Warm;
    let mut stepper = stepper::for_scheme(num.time_scheme, mesh, num);
    // Newton marches the first-order start-up and the second-order transient with
    // LU-SGS: while the bow shock forms and settles, the update limit and the limiter,
    // not the linear solve, set the pace, and an LU-SGS iteration costs a few per
    // cent of a Newton one ([`Handover`]).
    let mut startup = (num.time_scheme == TimeScheme::Newton && !warm)
        .then(|| stepper::for_scheme(TimeScheme::LuSgs, mesh, num));
    let mut handover = Handover::new(pb.viscous.is_none());
    let first_scheme = if startup.is_some() {
        TimeScheme::LuSgs
    } else {
        num.time_scheme
    };
    let mut cfl = Cfl::for_start(first_scheme, num, warm);
    let mut good = GoodState::new(&u, &ws.nu_tilde);
    let mut settled = ForceSettled::new(num.cd_tolerance, num.cd_window);
    let mut phases = Phases::new(start != Start::Cold, start != Start::Warm);
    let (mut stall, mut refreeze) = (StallWatch::default(), false);
    let (mut history, mut forces, mut split) = (Vec::new(), None, None);
    let (mut stop, mut drop, mut iterations) = (StopReason::MaxIterations, f64::NAN, 0);
    while iterations < num.max_iterations {
        if phases.advance(num, drop) {
            drop = f64::NAN;
            cfl.reset_history();
            continue;
        }
        let mut opt = pb.options(&phases);
        let frozen = opt.freeze_limiter;
        opt.freeze_limiter &= !std::mem::take(&mut refreeze);
        residual(mesh, &pb.disc, &pb.gas, &opt, &u, &mut ws);
        opt.freeze_limiter = frozen;
        let flow_norm = residual_norm(mesh, &ws.residual, &pb.flux_scale);
        if flow_norm.is_finite() && measure_reference && iterations < 5 {
            reference = Some(reference.map_or(flow_norm, |r: f64| r.max(flow_norm)));
        }
        // The SA system at the same state: the norm covers all six equations, the
        // reference only the mean flow's (the start-up's wall-layer SA residual
        // would otherwise set the reference).
        let norm = sa.as_mut().map_or(flow_norm, |sa| {
            flow_norm.hypot(sa.assemble(
                mesh,
                &pb.disc,
                &ws.prim,
                &ws.ghost,
                &ws.grad,
                &ws.viscous.mu,
                &ws.face_lambda,
                cfl.cfl,
                &ws.nu_tilde,
            ))
        });
        drop = norm / reference.unwrap_or(norm).max(1e-300);
        // NaN, or finite but runaway (a state drifting to near-vacuum or a limit cycle
        // that grows): restart from the last good state.
        if !norm.is_finite() || drop > num.divergence_growth {
            cfl.diverged(num, iterations, None)?;
            good.restart_from_good(&mut u, &mut ws.nu_tilde);
            settled.clear();
            continue;
        }
        phases.note_drop(num, drop);
        if phases.is_final() && startup.is_some() && handover.ready(num, drop) {
            startup = None;
            cfl.switch_scheme(num.time_scheme, num);
            cfl.reset_history();
        }
        (forces, split) = pb.forces(&ws);
        let cd = forces.as_ref().map(|f| f.coefficients.CD);
        history.push(IterationRecord {
            iteration: iterations,
            residual: norm,
            residual_drop: drop,
            cfl: cfl.cfl,
            cd: cd.unwrap_or(f64::NAN),
            linear_iterations: 0,
            linear_residual: f64::NAN,
        });
        progress(&Progress {
            iteration: iterations,
            residual_drop: drop,
            cfl: cfl.cfl,
            cd,
            second_order: opt.second_order,
            max_iterations: num.max_iterations,
            cells: mesh.n_cells(),
            flux: num.flux,
        });
        if phases.is_final() {
            if drop <= num.residual_drop {
                stop = StopReason::ResidualDrop;
                break;
            }
            if forces.as_ref().is_some_and(|f| settled.push(f.force)) {
                stop = StopReason::DragSettled;
                break;
            }
            let watched = startup.is_none()
                && num.time_scheme == TimeScheme::Newton
                && (frozen || !opt.second_order)
                && cfl.cfl >= StallWatch::NEWTON_CFL * cfl.cap;
            if !watched {
                stall.restart();
            } else {
                match stall.note(num, drop) {
                    StallAction::Continue => {}
                    StallAction::Refreeze => refreeze = true,
                    StallAction::Stop => {
                        stop = StopReason::Stalled;
                        break;
                    }
                }
            }
        }
        if iterations % GoodState::EVERY == 0 {
            good.save(&u, &ws.nu_tilde);
        }
        let cx = StepContext {
            mesh,
            disc: &pb.disc,
            gas: &pb.gas,
            num,
            opt: &opt,
            cfl: cfl.cfl,
            residual_drop: drop,
            u_scale: pb.u_scale,
        };
        let active = startup.as_mut().unwrap_or(&mut stepper);
        let bad = active.step(&cx, &mut u, &mut ws);
        let linear = active.linear_residual();
        if let Some(h) = history.last_mut() {
            h.linear_iterations = active.linear_iterations();
            h.linear_residual = linear.unwrap_or(f64::NAN);
        }
        if let (Some(sa), None) = (&mut sa, bad) {
            sa.update(mesh, &pb.disc, num.sgs_sweeps, &mut ws.nu_tilde);
        }
        iterations += 1;
        phases.iterations += 1;
        if let Some(cell) = bad {
            cfl.diverged(num, iterations, Some(cell))?;
            good.restart_from_good(&mut u, &mut ws.nu_tilde);
            settled.clear();
            continue;
        }
        cfl.update(num, norm, linear);
    }
    if stop == StopReason::MaxIterations {
        // The last step's state was not evaluated (and the Newton products leave a
        // perturbed state's fields in `ws`): evaluate it for the output.
        residual(mesh, &pb.disc, &pb.gas, &pb.options(&phases), &u, &mut ws);
        (forces, split) = pb.forces(&ws);
    }
    // Make prim/boundary_state consistent with the returned state.
    let prim: Vec<Prim> = u.iter().map(|c| pb.gas.to_prim(c)).collect();
    let reference_norm = reference.filter(|r| *r > 0.0).unwrap_or(1.0);
    let cell_residual = cell_residuals(mesh, &ws.residual, &pb.flux_scale, reference_norm);
    let viscous = pb
        .viscous
        .map(|tr| super::friction::fields(mesh, &pb.disc, &pb.gas, &tr, &ws, sa.as_ref(), split));
    Ok(FlowResult {
        viscous,
        prim,
        cell_residual,
        boundary_state: ws.boundary_state,
        state: FlowState {
            cons: u,
            reference_residual: reference,
            nu_tilde: ws.nu_tilde,
            carried: false,
        },
        forces,
        iterations,
        stop,
        residual_drop: drop,
        history,
        retries: cfl.retries,
        wall_time_s: t0.elapsed().as_secs_f64(),
    })
}
