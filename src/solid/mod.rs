//! Linear-elastic TET10 finite elements: assembly, supports (clamped ends and
//! inertia relief), loads, static solve, modal analysis and results.
//!
//! Units: SI throughout (m, N, Pa, kg). Degrees of freedom are ordered
//! `3 · node + component` (x, y, z).

pub mod assembly;
pub mod element;
pub mod factor;
pub mod loads;
pub mod lobpcg;
pub mod material;
pub mod modal;
pub mod ordering;
pub mod results;
pub mod solver;
pub mod supports;

pub use assembly::SolidModel;
pub use material::Isotropic;
pub use solver::{CgCounts, IterativeSolver, KcSolver, MixedSolver, SolverKind, StiffnessSolver};
pub use supports::{Constraint, SolidSupport, StaticSolution, Support321};

use crate::mesh::solid::SolidMeshError;

/// Errors of the solid solver (bad input is reported, never a panic).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolidError {
    #[error(transparent)]
    Mesh(#[from] SolidMeshError),
    #[error("material: {0}")]
    Material(String),
    #[error(
        "the mesh has no node set `{name}` (needed by support `{support}`); it has: {available}"
    )]
    MissingSet {
        name: String,
        support: String,
        available: String,
    },
    #[error(
        "the system is under-constrained: the supports leave {free} rigid-body motion(s) free \
         ({detail})"
    )]
    UnderConstrained { free: usize, detail: String },
    #[error(
        "the stiffness matrix is singular or not positive definite ({0}): the supports do not \
         remove every rigid-body motion, or part of the mesh is disconnected or degenerate"
    )]
    NotPositiveDefinite(String),
    #[error("load: {0}")]
    Load(String),
    #[error("modal analysis: {0}")]
    Modal(String),
    #[error("sparse linear algebra: {0}")]
    Sparse(String),
}
