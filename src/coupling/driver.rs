//! The two-way FSI loop to static aeroelastic equilibrium (block Gauss–Seidel):
//! flow (warm start) → wall loads → FEM → relaxed interface displacement →
//! mesh motion → flow ….
//!
//! Iteration k solves the flow on the mesh displaced by d_k, maps the wall
//! forces (p − p∞) S_f of the flow's own integration to the solid (mirrored for
//! a half model; spread over each face, see [`super::interface_map`]), solves the
//! structure for u, interpolates d̃ = u at the fluid wall nodes, and relaxes
//! d_{k+1} = d_k + ω_k (d̃ − d_k). It has converged when
//! ‖d̃ − d_k‖ / ‖d̃‖ < tolerance and |C_D,k − C_D,k−1| < cd_tolerance on the loads
//! of a flow solved to its `residual_drop`; before that the flow solves may stop
//! earlier, as the displacement residual allows ([`flow_target`]).
//! Everything needed to continue is in [`FsiState`], which the observer may
//! checkpoint: a resumed run repeats exactly what an uninterrupted one does.
//!
//! Mesh motion is warm-started: the conjugate gradients of iteration k start from
//! the node displacements of the mesh-motion solve of iteration k − 1, which
//! [`FsiState::mesh_displacement`] carries (also through a checkpoint, so that a
//! resumed run starts its first solve from the same guess as the uninterrupted one).

use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::interface_map::{InterfaceMap, LoadFace, LoadRule, MapError};
use super::mesh_motion::{displace, MeshMotion, MotionError, MotionSettings, MotionStats};
use super::relaxation::{Aitken, Constant, Relaxation};
use crate::flow::forces::{mirror_image, with_mirror_images};
use crate::flow::{self, FlowError, FlowResult, FlowSettings, FlowState, Progress};
use crate::mesh::{FluidMesh, MeshError, SolidMesh};
use crate::solid::KcSolver;
use crate::solid::{Constraint, SolidError, SolidModel, StaticSolution};
use crate::{flatten_vec3, to_vec3s, Vec3};

/// Errors of the coupled run.
#[derive(Debug, thiserror::Error)]
pub enum FsiError {
    #[error("coupling iteration {iteration}: flow: {source}")]
    Flow { iteration: usize, source: FlowError },
    #[error("coupling iteration {iteration}: structure: {source}")]
    Solid {
        iteration: usize,
        source: SolidError,
    },
    #[error("coupling iteration {iteration}: mesh motion: {source}")]
    Motion {
        iteration: usize,
        source: MotionError,
    },
    #[error("coupling iteration {iteration}: the moved fluid mesh is invalid: {source}")]
    Mesh { iteration: usize, source: MeshError },
    #[error("interface map: {0}")]
    Map(#[from] MapError),
    #[error("{0}")]
    Setup(String),
    #[error("coupling iteration {iteration}: {message}")]
    Observer { iteration: usize, message: String },
}

/// The relaxation in use, with its state (serialisable for checkpoints).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Relaxer {
    Aitken(Aitken),
    Constant(Constant),
}

impl Relaxer {
    fn get(&mut self) -> &mut dyn Relaxation {
        match self {
            Relaxer::Aitken(a) => a,
            Relaxer::Constant(c) => c,
        }
    }
}

/// Stopping rules and per-solve effort.
#[derive(Debug, Clone)]
pub struct FsiConfig {
    pub max_iterations: usize,
    pub tolerance: f64,
    pub cd_tolerance: f64,
    /// Pseudo-time iterations of each warm-started flow solve (k ≥ 1).
    pub flow_iterations: usize,
    /// Inexact coupling ([`flow_target`]): 0 solves every flow to its `residual_drop`.
    pub flow_tolerance_ratio: f64,
    /// Factor on the wall loads handed to the structure (0: zero-load run).
    pub load_scale: f64,
}

/// One coupling iteration, as reported in `history.csv` and `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IterationRecord {
    pub iteration: usize,
    #[serde(rename = "CD")]
    pub cd: f64,
    #[serde(rename = "CN")]
    pub cn: f64,
    #[serde(rename = "CA")]
    pub ca: f64,
    #[serde(rename = "CL")]
    pub cl: f64,
    #[serde(rename = "Cm")]
    pub cm: f64,
    pub xcp_m: f64,
    /// Max deflection of the structure (relative to the chord under inertia relief), m.
    pub max_deflection_m: f64,
    pub max_deflection_x_m: f64,
    /// ‖d̃ − d_k‖ / ‖d̃‖ at the fluid wall nodes.
    pub displacement_residual: f64,
    /// |C_D,k − C_D,k−1| (none at k = 0, unless nothing moves: then 0).
    pub cd_change: Option<f64>,
    /// ω used to form d_{k+1}.
    pub relaxation_factor: f64,
    pub flow_iterations: usize,
    pub flow_residual_drop: f64,
    /// Relative mismatch of total force / moment between fluid loads and solid nodal loads.
    pub map_force_error: f64,
    pub map_moment_error: f64,
    pub flow_time_s: f64,
    pub solid_time_s: f64,
    pub motion_time_s: f64,
    pub wall_time_s: f64,
    /// CG iterations of the mesh-motion solve that moved the mesh to d_k, per
    /// component (x, y, z); none when the mesh was not moved (a fresh start).
    /// Absent from the histories of older checkpoints.
    #[serde(default)]
    pub mesh_motion_cg_iterations: Option<[usize; 3]>,
}

/// Everything needed to continue the loop (checkpointed after each iteration).
#[derive(Debug, Clone)]
pub struct FsiState {
    /// The iteration to run next.
    pub next_iteration: usize,
    pub flow: FlowState,
    /// d at the fluid wall nodes (in [`Interface::wall_nodes`] order) for the next flow solve.
    pub wall_displacement: Vec<Vec3>,
    /// Node displacements of the whole fluid mesh from the latest mesh-motion
    /// solve, the initial guess of the next one; empty before the first solve
    /// (and in checkpoints written before warm starts): that solve starts from zero.
    pub mesh_displacement: Vec<Vec3>,
    pub relaxation: Relaxer,
    pub history: Vec<IterationRecord>,
    pub converged: bool,
}

/// The structure: model, support and the solver of the constrained stiffness.
pub struct Structure<'a> {
    pub model: &'a SolidModel<'a>,
    pub constraint: &'a Constraint,
    pub stiffness: &'a [f64],
    pub solver: &'a dyn KcSolver,
    /// (w_max, x at w_max) of a displacement field.
    pub max_deflection: &'a (dyn Fn(&[f64]) -> (f64, f64) + Sync),
}

/// The fluid side of the interface: map, mesh motion and reference geometry.
pub struct Interface {
    pub map: InterfaceMap,
    pub motion: MeshMotion,
    /// Wall patch faces (fluid face ids).
    pub wall_faces: std::ops::Range<usize>,
    /// The fluid mesh is the half y ≥ 0: loads are mirrored onto y < 0.
    pub mirrored: bool,
    /// Undeformed fluid node positions.
    pub reference_nodes: Vec<Vec3>,
    /// Centre for the moment check (the centre of mass).
    pub moment_centre: Vec3,
}

impl Interface {
    /// Builds the map (the fluid wall faces, mirrored for a half mesh (`mirrored`,
    /// from the patch-role table), spread by
    /// the default [`LoadRule`], and the wall nodes onto the solid's `wetted` face
    /// sets) and factorises the mesh motion.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mesh: &FluidMesh,
        wall_patch: &str,
        solid: &SolidMesh,
        wetted: &[&str],
        motion_settings: &MotionSettings,
        mirrored: bool,
        max_map_distance: f64,
        moment_centre: Vec3,
    ) -> Result<Self, FsiError> {
        let patch = mesh.patch(wall_patch).ok_or_else(|| {
            FsiError::Setup(format!("the fluid mesh has no wall patch `{wall_patch}`"))
        })?;
        let mut load_faces: Vec<LoadFace> = patch
            .faces()
            .map(|f| LoadFace {
                vertices: mesh.face(f).iter().map(|&n| mesh.nodes[n]).collect(),
                centroid: mesh.face_centroid[f],
            })
            .collect();
        if mirrored {
            let m: Vec<LoadFace> = load_faces
                .iter()
                .map(|f| LoadFace {
                    vertices: f.vertices.iter().rev().map(|&p| mirror_image(p)).collect(),
                    centroid: mirror_image(f.centroid),
                })
                .collect();
            load_faces.extend(m);
        }
        let motion = MeshMotion::new(mesh, motion_settings).map_err(|source| FsiError::Motion {
            iteration: 0,
            source,
        })?;
        let wall_points: Vec<Vec3> = motion.wall_nodes().iter().map(|&n| mesh.nodes[n]).collect();
        let map = InterfaceMap::new(
            solid,
            wetted,
            &load_faces,
            &wall_points,
            LoadRule::default(),
            max_map_distance,
        )?;
        Ok(Self {
            map,
            motion,
            wall_faces: patch.faces(),
            mirrored,
            reference_nodes: mesh.nodes.clone(),
            moment_centre,
        })
    }

    pub fn wall_nodes(&self) -> &[usize] {
        self.motion.wall_nodes()
    }

    /// The flow's own per-face wall forces ((p − p∞) S_f, plus the friction of the
    /// viscous models), with their mirror images appended for a half mesh.
    fn face_forces(&self, result: &FlowResult) -> Result<Vec<Vec3>, FsiError> {
        let forces = result
            .forces
            .as_ref()
            .ok_or_else(|| FsiError::Setup("the flow settings compute no wall forces".into()))?;
        if forces.face_forces.len() != self.wall_faces.len() {
            return Err(FsiError::Setup(format!(
                "the flow integrates forces on {} faces, the interface has {} wall faces: \
                 the force patch is not the coupled wall",
                forces.face_forces.len(),
                self.wall_faces.len()
            )));
        }
        Ok(with_mirror_images(&forces.face_forces, self.mirrored))
    }

    /// Moves the fluid mesh to the reference plus the motion of wall displacement
    /// `d`, solved from the node displacements `guess` (empty: from zero); returns
    /// the node displacements and what the solve did.
    fn move_mesh(
        &self,
        mesh: &mut FluidMesh,
        d: &[Vec3],
        guess: &[Vec3],
        iteration: usize,
    ) -> Result<(Vec<Vec3>, MotionStats), FsiError> {
        let guess = (!guess.is_empty()).then_some(guess);
        let (nodal, stats) = self
            .motion
            .solve_from(d, guess)
            .map_err(|source| FsiError::Motion { iteration, source })?;
        displace(mesh, &self.reference_nodes, &nodal)
            .map_err(|source| FsiError::Mesh { iteration, source })?;
        Ok((nodal, stats))
    }
}

/// What the observer sees after each iteration.
pub struct IterationView<'a> {
    pub record: &'a IterationRecord,
    /// The mesh the flow was solved on (the reference displaced by d_k).
    pub mesh: &'a FluidMesh,
    pub flow: &'a FlowResult,
    pub structure: &'a StaticSolution,
    /// d_k at the fluid wall nodes (what the mesh carries now).
    pub wall_displacement: &'a [Vec3],
    /// The state to checkpoint (already advanced to the next iteration).
    pub state: &'a FsiState,
}

/// Result of the loop.
pub struct FsiOutcome {
    pub state: FsiState,
    pub flow: FlowResult,
    pub structure: StaticSolution,
}

fn norm(v: &[Vec3]) -> f64 {
    v.iter().map(|x| x.norm_squared()).sum::<f64>().sqrt()
}

/// (force, moment) resultants of point forces about `c`.
fn resultant(points: &[Vec3], forces: &[Vec3], c: Vec3) -> (Vec3, Vec3) {
    points
        .iter()
        .zip(forces)
        .fold((Vec3::zeros(), Vec3::zeros()), |(f, m), (x, df)| {
            (f + df, m + (x - c).cross(df))
        })
}

/// The loosest residual drop an inexact flow solve stops at: the moved mesh leaves
/// a warm start at ≈ 1.3e-4 (medium paper run), so a tighter solve before the
/// displacement has settled is undone by the next mesh motion.
pub const LOOSEST_FLOW_DROP: f64 = 1e-4;

/// The residual drop the flow solve of a coupling iteration stops at (inexact
/// block Gauss–Seidel): `ratio` × the previous iteration's displacement residual
/// (1 before the first), at most [`LOOSEST_FLOW_DROP`], so that the flow's load
/// error stays below what the coupling still changes and the solves tighten as
/// the displacement converges. A target less than a decade above `residual_drop`
/// (it would save at most one Newton iteration) is `residual_drop` itself, as is
/// every target with `ratio` = 0.
pub fn flow_target(residual_drop: f64, ratio: f64, previous_residual: Option<f64>) -> f64 {
    let loose = (ratio * previous_residual.unwrap_or(1.0)).min(LOOSEST_FLOW_DROP);
    if loose >= 10.0 * residual_drop {
        loose
    } else {
        residual_drop
    }
}

/// Runs coupling iterations from `state` until convergence or `max_iterations`.
/// `mesh` is the reference (undeformed) mesh, also for a resumed state.
#[allow(clippy::too_many_arguments)]
pub fn run(
    mesh: &mut FluidMesh,
    flow_settings: &FlowSettings,
    structure: &Structure,
    interface: &Interface,
    config: &FsiConfig,
    mut state: FsiState,
    progress: &mut dyn FnMut(usize, &Progress),
    observer: &mut dyn FnMut(&IterationView) -> Result<(), String>,
) -> Result<FsiOutcome, FsiError> {
    let load_points = interface.map.load_points().to_vec();
    let solid_nodes = &structure.model.mesh.nodes;
    loop {
        let k = state.next_iteration;
        let t_start = Instant::now();
        // Iteration k starts by moving the mesh to d_k (nothing to do on a fresh
        // start; a resumed run starts from the reference mesh), warm-started from
        // the previous solve.
        let mut motion_iterations = None;
        if k > 0 || norm(&state.wall_displacement) > 0.0 {
            let (nodal, stats) =
                interface.move_mesh(mesh, &state.wall_displacement, &state.mesh_displacement, k)?;
            state.mesh_displacement = nodal;
            motion_iterations = Some(stats.iterations);
        }
        let motion_time = t_start.elapsed().as_secs_f64();
        let mut settings = flow_settings.clone();
        if state.flow.reference_residual.is_some() && !state.flow.carried {
            settings.numerics.max_iterations = config.flow_iterations;
        }
        // Without loads nothing couples: the one flow solve is the answer.
        let full_drop = settings.numerics.residual_drop;
        let ratio = if config.load_scale == 0.0 {
            0.0
        } else {
            config.flow_tolerance_ratio
        };
        let target_after = |h: &[IterationRecord]| {
            flow_target(full_drop, ratio, h.last().map(|r| r.displacement_residual))
        };
        let target = target_after(&state.history);
        settings.numerics.residual_drop = target;
        // A tightened flow tolerance changes the map d ↦ d̃ by the loose solve's
        // load error: the relaxation's secant must not span the change.
        let map_changed = state
            .history
            .split_last()
            .is_some_and(|(_, before)| target_after(before) != target);
        let t_flow = Instant::now();
        let flow = flow::solve(mesh, state.flow.clone(), &settings, &mut |p| progress(k, p))
            .map_err(|source| FsiError::Flow {
                iteration: k,
                source,
            })?;
        let flow_time = t_flow.elapsed().as_secs_f64();
        let coefficients = flow
            .forces
            .as_ref()
            .map(|f| f.coefficients)
            .ok_or_else(|| FsiError::Setup("the flow settings compute no wall forces".into()))?;

        let t_solid = Instant::now();
        let forces: Vec<Vec3> = interface
            .face_forces(&flow)?
            .into_iter()
            .map(|f| f * config.load_scale)
            .collect();
        let nodal = interface.map.loads_to_solid(&forces, solid_nodes.len());
        let (f_fluid, m_fluid) = resultant(&load_points, &forces, interface.moment_centre);
        let (f_solid, m_solid) = resultant(solid_nodes, &nodal, interface.moment_centre);
        let scale = forces
            .iter()
            .map(|f| f.norm())
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let lever = solid_nodes
            .iter()
            .map(|x| (x - interface.moment_centre).norm())
            .fold(0.0, f64::max);
        let solution = structure
            .model
            .solve_static(
                structure.constraint,
                structure.stiffness,
                structure.solver,
                &flatten_vec3(&nodal),
            )
            .map_err(|source| FsiError::Solid {
                iteration: k,
                source,
            })?;
        let (w_max, x_max) = (structure.max_deflection)(&solution.u);
        let answer = interface.map.displacements_to_fluid(&to_vec3s(&solution.u));
        let solid_time = t_solid.elapsed().as_secs_f64();

        let current = state.wall_displacement.clone();
        let diff: Vec<Vec3> = answer.iter().zip(&current).map(|(a, d)| a - d).collect();
        let (dn, an) = (norm(&diff), norm(&answer));
        let residual = if dn == 0.0 {
            0.0
        } else {
            dn / an.max(f64::MIN_POSITIVE)
        };
        let cd_change = match state.history.last() {
            Some(prev) => Some((coefficients.CD - prev.cd).abs()),
            // Nothing moves: the next flow would be this one again.
            None if dn == 0.0 => Some(0.0),
            None => None,
        };
        // Converged only on loads of a flow solved to the case's residual drop.
        let converged = residual < config.tolerance
            && cd_change.is_some_and(|c| c < config.cd_tolerance)
            && target == full_drop;
        if map_changed {
            state.relaxation.get().restart();
        }
        let next = if converged {
            current.clone()
        } else {
            to_vec3s(
                &state
                    .relaxation
                    .get()
                    .update(&flatten_vec3(&current), &flatten_vec3(&answer)),
            )
        };
        state.history.push(IterationRecord {
            iteration: k,
            cd: coefficients.CD,
            cn: coefficients.CN,
            ca: coefficients.CA,
            cl: coefficients.CL,
            cm: coefficients.Cm,
            xcp_m: coefficients.xcp_m,
            max_deflection_m: w_max,
            max_deflection_x_m: x_max,
            displacement_residual: residual,
            cd_change,
            relaxation_factor: state.relaxation.get().factor(),
            flow_iterations: flow.iterations,
            flow_residual_drop: flow.residual_drop,
            map_force_error: (f_fluid - f_solid).norm() / scale,
            map_moment_error: (m_fluid - m_solid).norm() / (scale * lever.max(f64::MIN_POSITIVE)),
            flow_time_s: flow_time,
            solid_time_s: solid_time,
            motion_time_s: motion_time,
            wall_time_s: t_start.elapsed().as_secs_f64(),
            mesh_motion_cg_iterations: motion_iterations,
        });
        state.flow = flow.state.clone();
        state.wall_displacement = next;
        state.next_iteration = k + 1;
        state.converged = converged;
        let done = converged || state.next_iteration >= config.max_iterations;
        observer(&IterationView {
            record: state.history.last().expect("pushed above"),
            mesh,
            flow: &flow,
            structure: &solution,
            wall_displacement: &current,
            state: &state,
        })
        .map_err(|message| FsiError::Observer {
            iteration: k,
            message,
        })?;
        if done {
            return Ok(FsiOutcome {
                state,
                flow,
                structure: solution,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The schedule of the case defaults (residual_drop 1e-6, ratio 0.01): loose
    /// (1e-4) while the displacement still changes by ≥ 1 %, a decade above it
    /// after that, and the full drop once that would be less than a decade looser.
    #[test]
    fn flow_target_follows_the_displacement_residual() {
        let t = |r| flow_target(1e-6, 0.01, r);
        assert_eq!(t(None), 1e-4);
        assert_eq!(t(Some(0.5)), 1e-4);
        assert!((t(Some(2e-3)) - 2e-5).abs() < 1e-20);
        assert_eq!(t(Some(9e-4)), 1e-6);
        assert_eq!(t(Some(0.0)), 1e-6);
        // Off, or a case tolerance already near the loosest target.
        assert_eq!(flow_target(1e-6, 0.0, Some(0.5)), 1e-6);
        assert_eq!(flow_target(2e-5, 0.01, None), 2e-5);
    }
}
