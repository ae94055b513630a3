//! Compressible finite-volume Euler solver on unstructured meshes, implicit to
//! steady state (docs/architecture.md, numerics → Flow), with laminar Navier–Stokes and
//! Spalart–Allmaras RANS as options (`[flow] model`, docs/viscous.md).
//!
//! - [`gas`]: calorically perfect gas, conversions, exact flux.
//! - [`flux`]: AUSM+-up (default), HLLC, Rusanov, one file each.
//! - [`bc`]: boundary conditions as ghost states, one file each.
//! - [`reconstruction`]: least-squares gradients, Venkatakrishnan limiter, MUSCL.
//! - [`residual`](mod@residual): the parallel face-flux / cell-gather residual.
//! - [`lusgs`]: the matrix-free implicit step; [`gmres`]: Jacobian-free GMRES
//!   preconditioned by LU-SGS; [`stepper`]: the pseudo-time steppers behind one
//!   trait; [`control`]: start-up phases, CFL, stopping, divergence recovery;
//!   [`steady`]: the driver.
//! - [`sweep_order`]: the multicolour block order that runs LU-SGS in parallel.
//! - [`state`]: the state and the safe impulsive start (gas at rest in the body's
//!   shadow).
//! - [`forces`]: wall loads and the paper's Eq. 33 coefficients.
//! - [`viscous`]: Navier–Stokes face fluxes (laminar and RANS, `[flow] model`);
//!   [`turbulence`]: the Spalart–Allmaras model (SA-neg), solved segregated.
//!
//! Library API: [`solve`]`(mesh, state, settings, progress) -> FlowResult`.

pub mod bc;
pub mod control;
pub mod discretization;
pub mod flux;
pub mod forces;
pub mod friction;
pub mod gas;
pub mod gmres;
pub mod half_slope;
pub mod ilu;
pub mod jacobian;
pub mod lusgs;
pub mod newton;
pub mod reconstruction;
pub mod reduction;
pub mod residual;
pub mod settings;
pub mod shock_sensor;
pub mod state;
pub mod steady;
pub mod stepper;
pub mod sweep_order;
pub mod turbulence;
pub mod viscous;

pub use bc::BoundaryKind;
pub use discretization::Discretization;
pub use flux::{FluxConstants, FluxScheme};
pub use forces::{Coefficients, ForceReference, Forces, SectionLoad};
pub use gas::{Cons, Gas, Prim};
pub use reconstruction::LimiterKind;
pub use residual::{residual, ResidualOptions, Workspace};
pub use settings::{FlowSettings, Freestream, Numerics, TimeScheme};
pub use shock_sensor::{AntiDiffusion, ShockSensor};
pub use state::FlowState;
pub use steady::{reference_residual, solve, FlowResult, IterationRecord, Progress, StopReason};
pub use viscous::{FlowModel, Transport};

/// Errors of the flow solver.
#[derive(Debug, thiserror::Error)]
pub enum FlowError {
    #[error("patch `{patch}` has no boundary condition: give it a type in [mesh.patches] (wall, slip-wall, no-slip-wall, farfield, symmetry, supersonic-inflow, supersonic-outflow, pressure-outlet)")]
    MissingBoundary { patch: String },
    #[error("[flow] model = \"rans-sa\" needs a no-slip-wall patch for the wall distance")]
    NoViscousWall,
    #[error("wall distance: {0}")]
    WallDistance(String),
    #[error("the flow state has {state} cells but the mesh has {cells}")]
    StateSize { cells: usize, state: usize },
    #[error("the initial state of cell {cell} has non-positive density or pressure")]
    NonPhysicalInitialState { cell: usize },
    #[error("the flow diverged at iteration {iteration}{} (CFL {cfl:.3}) after {retries} restarts with halved CFL; try a smaller [flow] cfl, more startup_iterations, or order = 1", match .cell { Some(c) => format!(" (negative density or pressure in cell {c})"), None => " (NaN or runaway residual)".to_string() })]
    Diverged {
        iteration: usize,
        cell: Option<usize>,
        cfl: f64,
        retries: usize,
    },
}
