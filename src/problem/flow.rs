//! The flow problem of a case: its fluid mesh, the patch roles, the solver
//! settings, and the steady solve of `aerorod flow`.

use super::patches::PatchTable;
use super::ProblemError;
use crate::case::{Case, CaseFluidMesh, CaseSpec};
use crate::flow::forces::sectional_bins;
use crate::flow::{
    self, FlowResult, FlowSettings, FlowState, FluxScheme, ForceReference, Progress, Transport,
};
use crate::mesh::{rod_fluid_mesh, transfer, FluidMesh};
use crate::Vec3;

/// A coarser mesh a grid-sequenced cold start passed through, or the start
/// solve with `[flow] start_flux` on the case's own mesh (`flow.json`
/// `grid_sequencing`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SequenceLevel {
    pub cells: usize,
    pub flux: FluxScheme,
    pub iterations: usize,
    pub residual_drop: f64,
    pub wall_time_s: f64,
}

/// Residual drop a coarser level of a grid-sequenced start is solved to (unless
/// the case asks for less): its solution only has to place the shock and the
/// expansion within a coarse cell, and its discretisation error (a few per cent of
/// C_D, docs/flow.md) is far above what a tighter solve would remove.
const LEVEL_RESIDUAL_DROP: f64 = 1e-4;

impl std::fmt::Display for SequenceLevel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "start: {} cells, {}, {} iterations, residual drop {:.2e}, {:.1} s",
            self.cells, self.flux, self.iterations, self.residual_drop, self.wall_time_s
        )
    }
}

/// The fluid side of a case, ready to solve.
#[derive(Debug, Clone)]
pub struct FlowProblem {
    pub fluid: CaseFluidMesh,
    pub patches: PatchTable,
    pub settings: FlowSettings,
}

impl FlowProblem {
    /// Builds (or reads) the fluid mesh, maps its patches and sets the solver up.
    /// Refuses a subsonic or transonic free stream (the supersonic set-up).
    pub fn new(case: &Case) -> Result<Self, ProblemError> {
        crate::validity::require_supersonic(case)?;
        let parts = super::memory::Parts {
            flow: true,
            solid: false,
            motion: false,
        };
        super::memory::check(case, parts).map_err(ProblemError::Memory)?;
        let fluid = case.fluid_mesh()?;
        Self::on_mesh(case, fluid)
    }

    /// The flow problem of `case` on a given fluid mesh.
    pub fn on_mesh(case: &Case, fluid: CaseFluidMesh) -> Result<Self, ProblemError> {
        let patches = PatchTable::new(&fluid.mesh, &case.spec.mesh, case.spec.flow.model)?;
        let settings = flow_settings(&case.spec, &patches);
        Ok(Self {
            fluid,
            patches,
            settings,
        })
    }

    pub fn mesh(&self) -> &FluidMesh {
        &self.fluid.mesh
    }

    /// The safe impulsive start: free stream, gas at rest in the body's shadow.
    pub fn initial_state(&self) -> FlowState {
        FlowState::impulsive(self.mesh(), &self.settings.freestream, self.patches.wall())
    }

    /// The coarser problems of the built-in mesh family that a cold start is
    /// sequenced through, coarsest first: every count halved ([`crate::mesh::RodFluidParams::coarsened`])
    /// while the halved mesh is still valid (the coarse preset gives one level,
    /// medium two, fine three). None for a read mesh, `[flow] grid_sequencing =
    /// false`, or a viscous model: a boundary layer carried from a first layer twice
    /// as thick starts the finer level at 170× its cold-start residual, and Newton
    /// then stalls at 1e-2 (coarse rod, `rans-sa`, docs/flow.md).
    pub fn coarser_levels(&self, case: &Case) -> Result<Vec<FlowProblem>, ProblemError> {
        let flow = &case.spec.flow;
        let sequenced = flow.grid_sequencing && !flow.model.is_viscous();
        let Some(mut params) = self.fluid.params.filter(|_| sequenced) else {
            return Ok(Vec::new());
        };
        let rod = case.spec.rod.frustum();
        let mut levels = Vec::new();
        while let Some(coarse) = params.coarsened(&rod) {
            let mesh = rod_fluid_mesh(&rod, &coarse).map_err(crate::case::CaseMeshError::from)?;
            let fluid = CaseFluidMesh {
                source: format!("{} / {}", self.fluid.source, 1 << (levels.len() + 1)),
                mesh,
                params: Some(coarse),
            };
            let mut level = Self::on_mesh(case, fluid)?;
            let num = &mut level.settings.numerics;
            num.residual_drop = num.residual_drop.max(LEVEL_RESIDUAL_DROP);
            levels.push(level);
            params = coarse;
        }
        levels.reverse();
        Ok(levels)
    }

    /// A cold solve, from [`Self::sequenced_start`]. Returns the result on this
    /// mesh and the coarser levels' summaries.
    pub fn solve_cold(
        &self,
        case: &Case,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<(FlowResult, Vec<SequenceLevel>), ProblemError> {
        let (start, levels) = self.sequenced_start(case, progress)?;
        Ok((self.solve(start, progress)?, levels))
    }

    /// The start of a cold solve: [`Self::initial_state`], or, grid-sequenced, the
    /// solution of [`Self::coarser_levels`] carried to this mesh. Each level starts
    /// from the last one's solution carried cell to cell ([`transfer`]) and skips
    /// the first-order start-up; each measures its residual drop against its own
    /// cold-start reference ([`flow::reference_residual`]). With `[flow]
    /// start_flux`, [`Self::start_flux_solve`].
    pub fn sequenced_start(
        &self,
        case: &Case,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<(FlowState, Vec<SequenceLevel>), ProblemError> {
        if let Some(start_case) = start_flux_case(case) {
            return self.start_flux_solve(&start_case, progress);
        }
        let levels = self.coarser_levels(case)?;
        let mut summaries = Vec::new();
        let mut carried: Option<(&FluidMesh, FlowState)> = None;
        for level in &levels {
            let start = level.start_from(carried.take())?;
            let result = level.solve(start, progress)?;
            summaries.push(level.summary(&result));
            carried = Some((level.mesh(), result.state));
        }
        Ok((self.start_from(carried)?, summaries))
    }

    /// The cold start of `start_case` (the case with its `start_flux` as flux),
    /// grid sequencing included, solved on this mesh to [`LEVEL_RESIDUAL_DROP`];
    /// the case's own flux continues from it warm (Newton from the first
    /// iteration, the reference residual kept). A dissipative start flux places
    /// the shocks and the leeward separation, which the start-up of a
    /// low-dissipation flux fails to do on the medium rod and the cylinder slab
    /// (docs/flow.md, *A start with another flux*).
    fn start_flux_solve(
        &self,
        start_case: &Case,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<(FlowState, Vec<SequenceLevel>), ProblemError> {
        let (start, mut levels) = self.sequenced_start(start_case, progress)?;
        let settings = flow_settings(&start_case.spec, &self.patches);
        let result = flow::solve(self.mesh(), start, &settings, progress)?;
        levels.push(SequenceLevel {
            flux: settings.numerics.flux,
            ..self.summary(&result)
        });
        let state = FlowState {
            carried: false,
            ..result.state
        };
        Ok((state, levels))
    }

    /// The `flow.json` record of `result`, a solve of this problem.
    fn summary(&self, result: &FlowResult) -> SequenceLevel {
        SequenceLevel {
            cells: self.mesh().n_cells(),
            flux: self.settings.numerics.flux,
            iterations: result.iterations,
            residual_drop: result.residual_drop,
            wall_time_s: result.wall_time_s,
        }
    }

    /// [`Self::initial_state`], or `carried`, a solution on a coarser mesh, carried
    /// to this one with this mesh's cold-start reference residual.
    fn start_from(
        &self,
        carried: Option<(&FluidMesh, FlowState)>,
    ) -> Result<FlowState, ProblemError> {
        let Some((from, state)) = carried else {
            return Ok(self.initial_state());
        };
        let map = transfer::nearest_cells(from, self.mesh());
        let reference =
            flow::reference_residual(self.mesh(), &self.initial_state(), &self.settings)?;
        Ok(FlowState {
            cons: transfer::inject(&state.cons, &map),
            reference_residual: Some(reference),
            nu_tilde: if state.nu_tilde.is_empty() {
                Vec::new()
            } else {
                transfer::inject(&state.nu_tilde, &map)
            },
            carried: true,
        })
    }

    /// Marches `state` (e.g. [`Self::initial_state`] or a checkpoint) to a steady state.
    pub fn solve(
        &self,
        state: FlowState,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<FlowResult, ProblemError> {
        Ok(flow::solve(self.mesh(), state, &self.settings, progress)?)
    }
}

/// The flux a cold start of `case` begins with when it is not the case's flux
/// (`[flow] start_flux`; a start flux equal to the flux means none).
pub fn start_flux(case: &Case) -> Option<FluxScheme> {
    let flow = &case.spec.flow;
    flow.start_flux.filter(|&f| f != flow.flux)
}

/// `case` with its [`start_flux`] as the flux and its residual drop at most
/// [`LEVEL_RESIDUAL_DROP`]; none without a start flux.
fn start_flux_case(case: &Case) -> Option<Case> {
    let start = start_flux(case)?;
    let mut start_case = case.clone();
    let f = &mut start_case.spec.flow;
    f.flux = start;
    f.start_flux = None;
    f.residual_drop = f.residual_drop.max(LEVEL_RESIDUAL_DROP);
    Some(start_case)
}

/// The flow solver settings of a case on a mesh with patch roles `patches`: free
/// stream from `[freestream]`, numerics from `[flow]` (limiter length = mean
/// diameter), forces on the wall patch with S = L (D0 + D1)/2, l = L, moments about
/// the centre of mass on the axis, doubled when a symmetry patch makes the mesh a
/// half model. The sectional load has `[flow] sectional_bins` bins at least, more
/// where the beam's segments are finer.
pub fn flow_settings(spec: &CaseSpec, patches: &PatchTable) -> FlowSettings {
    let rod = spec.rod.frustum();
    let mean_d = rod.mean_diameter();
    FlowSettings {
        freestream: spec.freestream.state(),
        numerics: spec.flow.numerics(mean_d),
        boundaries: patches.conditions(),
        forces: Some(ForceReference {
            patch: patches.wall().to_string(),
            area: rod.planform_area(),
            length: rod.length,
            moment_centre: Vec3::new(rod.centroid_x(), 0.0, 0.0),
            alpha: spec.freestream.alpha(),
            half_model: patches.half_model(),
            bins: sectional_bins(
                spec.flow.sectional_bins,
                rod.length,
                None,
                Some(spec.beam.segments),
            ),
            x_min: 0.0,
            x_max: rod.length,
        }),
        model: spec.flow.model,
        transport: Transport {
            wall_temperature: spec.flow.wall_temperature,
            ..Transport::default()
        },
    }
}

/// x_cp, m, or `None` when the normal force is too small for a centre of pressure
/// (|C_N| below 1e-3 of the resultant force coefficient √(C_N² + C_A²), e.g. at α = 0).
pub fn xcp_or_null(c: &crate::flow::Coefficients) -> Option<f64> {
    (c.CN.abs() >= 1e-3 * c.CN.hypot(c.CA) && c.CN != 0.0).then_some(c.xcp_m)
}
