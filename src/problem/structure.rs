//! The structural problem of a case: the TET10 solid mesh (`[mesh] solid` or the
//! built-in `[solid]` preset), the assembled and factorised model under the
//! `[solid]` support, and `aerorod solid`'s analysis under the quasi-steady `[load]`.

use std::time::Instant;

use super::ProblemError;
use crate::case::Case;
use crate::coupling::driver::Structure;
use crate::mesh::SolidMesh;
use crate::solid::modal::ModalSolution;
use crate::solid::results::{self, NodalFields, Station, VonMisesPeak};
use crate::solid::{loads, Constraint, SolidModel, SolidSupport, StaticSolution, StiffnessSolver};
use crate::validity::{self, StressSummary, Structural, Warning};

/// The case's solid mesh and where it came from.
#[derive(Debug, Clone)]
pub struct SolidSource {
    pub mesh: SolidMesh,
    /// `built-in PRESET` or the `.msh` path.
    pub source: String,
}

impl SolidSource {
    /// Reads `[mesh] solid` or builds the `[solid]` preset (refused up front when
    /// its model would not fit in memory).
    pub fn new(case: &Case) -> Result<Self, ProblemError> {
        let parts = super::memory::Parts {
            flow: false,
            solid: true,
            motion: false,
        };
        super::memory::check(case, parts).map_err(ProblemError::Memory)?;
        let (mesh, source) = case.solid_mesh()?;
        Ok(Self { mesh, source })
    }
}

/// Number of slabs for the centre line of a mesh that is not layered in x
/// (a Gmsh mesh): two mean tetrahedron edges per slab, so that each slab average
/// spans whole elements. Layered meshes average on their planes and ignore it.
pub fn centreline_bins(mesh: &SolidMesh) -> usize {
    let (lo, hi) = mesh
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    let n = mesh.elements.len().max(1) as f64;
    // Edge a of a regular tetrahedron of the mean volume V: V = a³/(6√2).
    let edge = (6.0 * std::f64::consts::SQRT_2 * mesh.volume() / n).cbrt();
    ((hi - lo) / (2.0 * edge)).round().clamp(4.0, 2000.0) as usize
}

/// Wall times of the set-up steps, s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StructureTiming {
    pub assembly: f64,
    pub factorization: f64,
}

/// The assembled, constrained and factorised structure.
pub struct StructureSetup<'m> {
    pub model: SolidModel<'m>,
    pub support: SolidSupport,
    pub constraint: Constraint,
    /// The Cholesky factor or the AMG hierarchy of the constrained stiffness
    /// (`[solid] solver`), and those stiffness values.
    pub solver: StiffnessSolver,
    pub timing: StructureTiming,
    bins: usize,
}

impl<'m> StructureSetup<'m> {
    /// Assembles K and M of `mesh` with the case's material and factorises K under
    /// the `[solid]` support.
    pub fn new(case: &Case, mesh: &'m SolidMesh) -> Result<Self, ProblemError> {
        let t = Instant::now();
        let model = SolidModel::assemble(mesh, case.spec.material.isotropic()?)?;
        let assembly = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let support = case.spec.solid.support;
        let constraint = Constraint::for_support(mesh, support)?;
        let stiffness = model.constrained_stiffness(&constraint)?;
        let solver = StiffnessSolver::new(&model, stiffness, &constraint, case.spec.solid.solver)?;
        Ok(Self {
            model,
            support,
            constraint,
            solver,
            timing: StructureTiming {
                assembly,
                factorization: t.elapsed().as_secs_f64(),
            },
            bins: centreline_bins(mesh),
        })
    }

    /// Deflections are measured relative to the chord (free–free rod).
    pub fn relative_to_chord(&self) -> bool {
        self.support == SolidSupport::InertiaRelief
    }

    /// The centre line of `u` (relative to the chord under inertia relief).
    pub fn deflection_line(&self, u: &[f64]) -> Vec<Station> {
        let line = results::centreline(self.model.mesh, u, self.bins);
        if self.relative_to_chord() {
            results::relative_to_chord(&line)
        } else {
            line
        }
    }

    /// (w_max, x at w_max) of a displacement field.
    pub fn max_deflection(&self, u: &[f64]) -> (f64, f64) {
        results::max_deflection(&self.deflection_line(u))
    }

    /// K u = f under the support.
    pub fn solve(&self, f: &[f64]) -> Result<StaticSolution, ProblemError> {
        Ok(self
            .model
            .solve_static(&self.constraint, self.solver.stiffness(), &self.solver, f)?)
    }

    /// The lowest `modes` elastic modes (shift-invert Lanczos on the Cholesky
    /// factor or on the AMG-preconditioned CG).
    pub fn modes(&self, modes: usize) -> Result<ModalSolution, ProblemError> {
        Ok(self.model.modes(
            &self.constraint,
            self.solver.stiffness(),
            &self.solver,
            modes,
        )?)
    }

    /// Nodal stresses of `u`, their von Mises peak and the stress summary
    /// (safety factor against `[material] yield_strength` when given).
    pub fn stress(&self, case: &Case, u: &[f64]) -> Result<StressAnswer, ProblemError> {
        let fields = results::nodal_fields(self.model.mesh, &self.model.material, u)?;
        let peak = results::von_mises_peak(self.model.mesh, &fields);
        let summary = peak
            .as_ref()
            .map(|p| validity::stress_summary(p, &case.spec.material));
        Ok(StressAnswer {
            fields,
            peak,
            summary,
        })
    }

    /// The FEM answer the validity checks take: deflection `w_max` and the stress peak.
    pub fn fem_answer(&self, w_max: f64, stress: &StressAnswer) -> Structural<'static> {
        Structural {
            model: "FEM",
            max_deflection_m: w_max,
            max_stress_pa: stress.peak.as_ref().map_or(0.0, |p| p.stress),
            stress_kind: "von Mises",
            both_ends_clamped: self.support == SolidSupport::ClampedClamped,
        }
    }

    /// The view the coupling driver takes.
    pub fn driver_view<'a>(
        &'a self,
        max_deflection: &'a (dyn Fn(&[f64]) -> (f64, f64) + Sync),
    ) -> Structure<'a> {
        Structure {
            model: &self.model,
            constraint: &self.constraint,
            stiffness: self.solver.stiffness(),
            solver: &self.solver,
            max_deflection,
        }
    }
}

/// The stresses of a static solution.
pub struct StressAnswer {
    pub fields: NodalFields,
    /// The node of largest von Mises stress (none for an empty mesh).
    pub peak: Option<VonMisesPeak>,
    pub summary: Option<StressSummary>,
}

/// `aerorod solid`'s answer: the static solution under the quasi-steady load, the
/// modes, the stresses and the validity warnings.
pub struct SolidAnalysis {
    pub solution: StaticSolution,
    pub modal: ModalSolution,
    /// Total quasi-steady load, N, and the modified-Newtonian stagnation pressure, Pa.
    pub load_total: f64,
    pub newtonian_p0: f64,
    /// Centre line (absolute) and as reported (relative to the chord under inertia relief).
    pub line: Vec<Station>,
    pub reported_line: Vec<Station>,
    pub max_deflection: (f64, f64),
    pub stress: StressAnswer,
    pub warnings: Vec<Warning>,
    /// Wall times of the static solve and the modal analysis, s.
    pub solve_time: f64,
    pub modal_time: f64,
    /// CG iterations of the static solve (iterative and mixed solvers).
    pub static_iterations: Option<usize>,
}

/// The `[load]` pressure (modified Newtonian, scaled to the `[load]` total) plus
/// the centrifugal load of `[solid] spin_rate`, as a nodal force vector.
pub fn quasi_steady_load(
    case: &Case,
    setup: &StructureSetup,
) -> Result<(Vec<f64>, f64, f64), ProblemError> {
    let spec = &case.spec;
    let mesh = setup.model.mesh;
    let total = spec.load.total(&spec.rod, &spec.freestream);
    let mut f = vec![0.0; setup.model.dofs()];
    let wall = mesh.face_sets.get("wall").map(Vec::as_slice).unwrap_or(&[]);
    let p0 = loads::add_newtonian_crossflow(mesh, wall, total, &mut f)?;
    let spin = spec.solid.spin();
    if spin.norm() > 0.0 {
        let centre = setup.model.centre_of_mass();
        loads::add_centrifugal(mesh, setup.model.material.density, &mut f, spin, centre);
    }
    Ok((f, total, p0))
}

/// Static solve under the quasi-steady load and the `[solid] modes` lowest modes.
pub fn analyse(case: &Case, setup: &StructureSetup) -> Result<SolidAnalysis, ProblemError> {
    let t = Instant::now();
    let (f, load_total, newtonian_p0) = quasi_steady_load(case, setup)?;
    let solution = setup.solve(&f)?;
    let solve_time = t.elapsed().as_secs_f64();
    let static_iterations = setup.solver.cg_counts().map(|cg| cg.last);
    let t = Instant::now();
    let modal = setup.modes(case.spec.solid.modes)?;
    let modal_time = t.elapsed().as_secs_f64();
    let line = results::centreline(setup.model.mesh, &solution.u, setup.bins);
    let reported_line = setup.deflection_line(&solution.u);
    let max_deflection = results::max_deflection(&reported_line);
    let stress = setup.stress(case, &solution.u)?;
    let warnings = validity::structural(&case.spec, &[setup.fem_answer(max_deflection.0, &stress)]);
    Ok(SolidAnalysis {
        solution,
        modal,
        load_total,
        newtonian_p0,
        line,
        reported_line,
        max_deflection,
        stress,
        warnings,
        solve_time,
        modal_time,
        static_iterations,
    })
}
