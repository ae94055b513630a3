//! The coupled problem of `aerorod run`: flow problem + structure + interface map
//! and mesh motion, run to static aeroelastic equilibrium by
//! [`crate::coupling::driver::run`], and the summary of the outcome.

use std::time::Instant;

use serde_json::{json, Value};

use super::beam::beam_support;
use super::flow::{FlowProblem, SequenceLevel};
use super::structure::{SolidSource, StructureSetup};
use super::{resume, ProblemError};
use crate::beam::cross_check::{binned_load, converged_deflection, CrossCheck, Refinement};
use crate::case::{Case, RelaxationKind};
use crate::coupling::driver::{
    self, FsiConfig, FsiOutcome, FsiState, Interface, IterationView, Relaxer,
};
use crate::coupling::relaxation::{Aitken, Constant};
use crate::flow::forces::sectional_bins;
use crate::flow::Progress;
use crate::validity::{self, StressSummary, Structural, Warning};
use crate::Vec3;

/// Largest segment count of the beam cross-check (the `[beam] segments` bound).
const MAX_SEGMENTS: usize = 100_000;

/// Solid face sets wetted by the flow.
const WETTED: [&str; 3] = ["wall", "small_end", "large_end"];

/// Wall times of the set-up phases, s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SetupTiming {
    pub solid_assembly: f64,
    pub solid_factorization: f64,
    /// Interface map and mesh-motion operator.
    pub interface: f64,
}

/// A coupled run, set up.
pub struct CoupledProblem<'s> {
    pub case: Case,
    pub flow: FlowProblem,
    pub solid: &'s SolidSource,
    pub structure: StructureSetup<'s>,
    pub interface: Interface,
    pub config: FsiConfig,
    pub timing: SetupTiming,
}

impl<'s> CoupledProblem<'s> {
    /// Assembles and factorises the structure, builds the interface map and the
    /// mesh motion. The sectional load gets at least the solid's axial resolution.
    pub fn new(
        case: &Case,
        mut flow: FlowProblem,
        solid: &'s SolidSource,
    ) -> Result<Self, ProblemError> {
        let structure = StructureSetup::new(case, &solid.mesh)?;
        let t = Instant::now();
        let c = &case.spec.coupling;
        let rod = case.spec.rod.frustum();
        let interface = Interface::new(
            flow.mesh(),
            flow.patches.wall(),
            &solid.mesh,
            &WETTED,
            &flow.patches.motion_settings(c.diffusion_exponent),
            flow.patches.half_model(),
            c.max_map_distance * 0.5 * rod.diameter_small,
            structure.model.centre_of_mass(),
        )?;
        if let Some(r) = flow.settings.forces.as_mut() {
            r.bins = sectional_bins(r.bins, rod.length, interface.map.axial_facet_size(), None);
        }
        let timing = SetupTiming {
            solid_assembly: structure.timing.assembly,
            solid_factorization: structure.timing.factorization,
            interface: t.elapsed().as_secs_f64(),
        };
        Ok(Self {
            case: case.clone(),
            config: FsiConfig {
                max_iterations: c.max_iterations,
                tolerance: c.tolerance,
                cd_tolerance: c.cd_tolerance,
                flow_iterations: c.flow_iterations,
                flow_tolerance_ratio: c.flow_tolerance_ratio,
                load_scale: c.load_scale,
            },
            flow,
            solid,
            structure,
            interface,
            timing,
        })
    }

    /// The start of a fresh run: impulsive flow, undeformed rod.
    pub fn fresh_state(&self) -> FsiState {
        let c = &self.case.spec.coupling;
        FsiState {
            next_iteration: 0,
            flow: self.flow.initial_state(),
            wall_displacement: vec![Vec3::zeros(); self.interface.wall_nodes().len()],
            mesh_displacement: Vec::new(),
            relaxation: match c.relaxation {
                RelaxationKind::Aitken => Relaxer::Aitken(Aitken::new(c.initial_relaxation)),
                RelaxationKind::Constant => Relaxer::Constant(Constant {
                    omega: c.initial_relaxation,
                }),
            },
            history: vec![],
            converged: false,
        }
    }

    /// [`Self::fresh_state`] with the flow grid-sequenced: solved on the coarser
    /// meshes of the built-in family and carried to this one
    /// ([`FlowProblem::sequenced_start`]), so that the first coupling iteration's
    /// flow solve starts at second order with the shock in place.
    pub fn sequenced_state(
        &self,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<(FsiState, Vec<SequenceLevel>), ProblemError> {
        let (flow, levels) = self.flow.sequenced_start(&self.case, progress)?;
        Ok((
            FsiState {
                flow,
                ..self.fresh_state()
            },
            levels,
        ))
    }

    /// What a checkpoint of this run must match to be resumed.
    pub fn fingerprint(&self) -> Value {
        resume::fingerprint(
            &self.case.spec,
            self.flow.mesh().n_cells(),
            self.structure.model.dofs(),
        )
    }

    /// The state saved in a checkpoint of this run (refused if it belongs to another case).
    pub fn resumed_state(&self, path: &std::path::Path) -> Result<FsiState, ProblemError> {
        let state = resume::from_checkpoint(
            path,
            &self.fingerprint(),
            self.flow.mesh().n_cells(),
            self.interface.wall_nodes().len(),
        )?;
        resume::check_mesh_displacement(&state, path, self.flow.mesh().n_nodes())?;
        Ok(state)
    }

    /// Runs coupling iterations from `state` to equilibrium or the iteration cap.
    /// `progress` sees each flow iteration (with the coupling iteration), `observer`
    /// each finished coupling iteration (write files, checkpoint).
    pub fn run(
        &mut self,
        state: FsiState,
        progress: &mut dyn FnMut(usize, &Progress),
        observer: &mut dyn FnMut(&IterationView) -> Result<(), String>,
    ) -> Result<FsiOutcome, ProblemError> {
        let measure = |u: &[f64]| self.structure.max_deflection(u);
        let structure = self.structure.driver_view(&measure);
        Ok(driver::run(
            &mut self.flow.fluid.mesh,
            &self.flow.settings,
            &structure,
            &self.interface,
            &self.config,
            state,
            progress,
            observer,
        )?)
    }

    /// The beam model under the final CFD sectional load (scaled like the
    /// structure's load by `[coupling] load_scale`), its segment count doubled from
    /// `[beam] segments` until w_max changes by less than 1 % (N/2N).
    pub fn beam_check(&self, outcome: &FsiOutcome) -> Result<CrossCheck, ProblemError> {
        let sections = outcome
            .flow
            .forces
            .as_ref()
            .map_or(&[][..], |f| f.sections.as_slice());
        let s = &self.case.spec;
        let support = beam_support(self.structure.support);
        let q = binned_load(sections, self.config.load_scale);
        let refinement = Refinement {
            start: s.beam.segments,
            max: MAX_SEGMENTS,
            tolerance: 0.01,
            align: sections.len().max(1),
        };
        converged_deflection(
            &s.rod.frustum(),
            s.material.youngs_modulus,
            s.material.density,
            support,
            s.beam.modes,
            &q,
            refinement,
        )
        .map_err(|source| ProblemError::Beam {
            support: support.name(),
            source,
        })
    }

    /// Validity warnings and the FEM stress answer of a finished run: `[flow]` keys
    /// no flux reads, yield and small-deflection checks of the FEM and the beam
    /// cross-check, slenderness, Aitken clamps.
    pub fn checks(
        &self,
        outcome: &FsiOutcome,
        beam: &CrossCheck,
    ) -> Result<(Vec<Warning>, Option<StressSummary>), ProblemError> {
        let stress = self.structure.stress(&self.case, &outcome.structure.u)?;
        let w = outcome
            .state
            .history
            .last()
            .map_or(0.0, |r| r.max_deflection_m);
        let fem = self.structure.fem_answer(w, &stress);
        let clamped = fem.both_ends_clamped;
        let beam = Structural {
            model: "beam cross-check",
            max_deflection_m: beam.max_deflection_m,
            max_stress_pa: 0.0,
            stress_kind: "bending",
            both_ends_clamped: clamped,
        };
        let mut warnings = validity::unused_flow_keys(&self.case);
        warnings.extend(validity::run_warnings(
            &self.case.spec,
            &fem,
            Some(&beam),
            &outcome.state.relaxation,
        ));
        Ok((warnings, stress.summary))
    }

    /// `summary.json` of a finished run with its [`Self::checks`]; `timing` holds
    /// the measured phases (s).
    pub fn summary(
        &self,
        outcome: &FsiOutcome,
        beam: &CrossCheck,
        (warnings, stress): &(Vec<Warning>, Option<StressSummary>),
        timing: Value,
    ) -> Value {
        let st = &outcome.state;
        let last = st.history.last();
        let c = outcome.flow.forces.as_ref().map(|f| f.coefficients);
        let acc = outcome.structure.rigid_acceleration;
        let v = |p: Vec3| [p.x, p.y, p.z];
        let mesh = self.flow.mesh();
        let mut summary = json!({
            "case": self.case.name(),
            "converged": st.converged,
            "coefficients": c.map(|c| json!({
                "CN": c.CN, "CA": c.CA, "CL": c.CL, "CD": c.CD, "Cm": c.Cm,
                "xcp_m": super::flow::xcp_or_null(&c),
            })),
            "structure": {
                "support": self.structure.support.name(),
                "max_deflection_m": last.map(|r| r.max_deflection_m),
                "max_deflection_x_m": last.map(|r| r.max_deflection_x_m),
                "deflection_relative_to_chord": self.structure.relative_to_chord(),
                "rigid_acceleration": {
                    "linear_m_s2": v(acc.map_or(Vec3::zeros(), |a| a.linear)),
                    "angular_rad_s2": v(acc.map_or(Vec3::zeros(), |a| a.angular)),
                },
                "reaction_force_n": v(outcome.structure.reaction_force),
                "applied_force_n": v(outcome.structure.applied_force),
            },
            "beam": {
                "support": beam_support(self.structure.support).name(),
                "max_deflection_m": beam.max_deflection_m,
                "max_deflection_x_m": beam.max_deflection_x_m,
                "segments": beam.segments,
                "segment_difference": beam.segment_difference,
                "segments_converged": beam.converged,
                "load_scale": self.config.load_scale,
            },
            "coupling": {
                "iterations": st.history.len(),
                "relaxation": self.case.spec.coupling.relaxation.name(),
                "map_worst_distance_m": self.interface.map.worst_distance(),
                "history": st.history,
            },
            "meshes": {
                "fluid_cells": mesh.n_cells(),
                "fluid_source": self.flow.fluid.source,
                "solid_elements": self.solid.mesh.elements.len(),
                "solid_dofs": self.structure.model.dofs(),
                "solid_source": self.solid.source,
            },
            "timing_s": timing,
        });
        if let Some(st) = stress {
            let s = &mut summary["structure"];
            s["max_von_mises_pa"] = json!(st.max_von_mises_pa);
            s["max_von_mises_position_m"] = json!(st.max_von_mises_position_m);
            s["yield_strength_pa"] = json!(st.yield_strength_pa);
            s["safety_factor"] = json!(st.safety_factor);
        }
        summary["warnings"] = json!(warnings);
        summary
    }
}
