//! Unstructured meshes: fluid polyhedra with a face table, solid TET10.

pub mod cell;
pub mod fluid;
pub mod gmsh;
pub mod grading;
pub mod quality;
pub mod rod_fluid;
pub mod rod_solid;
pub mod solid;
pub mod structured;
pub mod transfer;
pub mod wall_distance;

pub use cell::CellKind;
pub use fluid::{BoundaryFace, FluidMesh, MeshError, Patch};
pub use rod_fluid::{rod_fluid_mesh, Domain, RodFluidParams, RodMeshError};
pub use rod_solid::{box_solid_mesh, rod_solid_mesh, RodSolidResolution};
pub use solid::SolidMesh;
pub use structured::{structured_hex, structured_mixed};
