//! The case's meshes: the built-in rod fluid mesh or a Gmsh file per `[mesh]`, with
//! every patch mapped to a boundary type.

use std::path::PathBuf;

use super::Case;
use crate::mesh::gmsh::{read_fluid_file, read_solid_file, GmshError};
use crate::mesh::rod_solid::RodSolidError;
use crate::mesh::{
    rod_fluid_mesh, rod_solid_mesh, FluidMesh, RodFluidParams, RodMeshError, SolidMesh,
};

/// Errors building or reading a case's meshes; each names the `[mesh]` key.
#[derive(Debug, thiserror::Error)]
pub enum CaseMeshError {
    #[error("[mesh] built-in fluid mesh: {0}")]
    Built(#[from] RodMeshError),
    #[error("mesh.{key} = {}: {source}", path.display())]
    Read {
        key: &'static str,
        path: PathBuf,
        source: GmshError,
    },
    #[error("mesh.patches: patch `{patch}` of the fluid mesh has no boundary type; add `{patch} = \"wall\"` (or another of: {kinds}) to [mesh.patches]")]
    Unmapped { patch: String, kinds: String },
    #[error("mesh.patches.{name}: the fluid mesh has no patch `{name}` (it has: {available})")]
    MissingPatch { name: String, available: String },
    #[error("mesh.patches: no patch of the fluid mesh is a wall (the rod surface); map one of its patches ({available}) to \"wall\"")]
    NoWall { available: String },
    #[error("solid.mesh: unknown preset `{0}` (coarse, medium, fine)")]
    SolidPreset(String),
    #[error("[solid] built-in TET10 mesh: {0}")]
    BuiltSolid(#[from] RodSolidError),
}

/// The fluid mesh of a case and where it came from.
#[derive(Debug, Clone)]
pub struct CaseFluidMesh {
    pub mesh: FluidMesh,
    /// Where it came from: `built-in PRESET` or the file path.
    pub source: String,
    /// The built-in mesher's parameters (`None` for a read mesh).
    pub params: Option<RodFluidParams>,
}

impl Case {
    /// The built-in mesher's parameters, with the first layer from `[mesh]
    /// target_y_plus` when `first_layer_height` is not given. The target defaults to
    /// y⁺ = 1 for a viscous `[flow] model` and to none (the preset's spacing) for Euler.
    pub fn fluid_params(&self) -> RodFluidParams {
        let spec = &self.spec.mesh;
        let rod = self.spec.rod.frustum();
        let mut p = spec.fluid_params(&rod);
        let viscous = self.spec.flow.model != crate::flow::FlowModel::Euler;
        let target = spec.target_y_plus.or(viscous.then_some(1.0));
        if let (Some(y), None) = (target, spec.first_layer_height) {
            p.first_layer_height =
                super::first_layer_for_y_plus(y, &self.spec.freestream, rod.mean_diameter());
        }
        p
    }

    /// Builds (built-in mesher) or reads (`mesh.fluid`) the fluid mesh (its patch
    /// roles: [`crate::problem::PatchTable`]).
    pub fn fluid_mesh(&self) -> Result<CaseFluidMesh, CaseMeshError> {
        let spec = &self.spec.mesh;
        let params = spec.fluid.is_none().then(|| self.fluid_params());
        let (mesh, source) = match &spec.fluid {
            Some(p) => {
                let path = self.resolve(p);
                let m = read_fluid_file(&path).map_err(|source| CaseMeshError::Read {
                    key: "fluid",
                    path: path.clone(),
                    source,
                })?;
                (m, path.display().to_string())
            }
            None => (
                rod_fluid_mesh(&self.spec.rod.frustum(), &self.fluid_params())?,
                format!("built-in {}", spec.preset.name()),
            ),
        };
        Ok(CaseFluidMesh {
            mesh,
            source,
            params,
        })
    }

    /// The TET10 solid mesh: read from `mesh.solid` if the case names a file, else
    /// the built-in rod mesher at the `[solid]` resolution. Returns the mesh and
    /// where it came from (`built-in PRESET` or the path).
    pub fn solid_mesh(&self) -> Result<(SolidMesh, String), CaseMeshError> {
        if let Some(p) = &self.spec.mesh.solid {
            let path = self.resolve(p);
            let m = read_solid_file(&path).map_err(|source| CaseMeshError::Read {
                key: "solid",
                path: path.clone(),
                source,
            })?;
            return Ok((m, path.display().to_string()));
        }
        let s = &self.spec.solid;
        let res = s
            .resolution()
            .ok_or_else(|| CaseMeshError::SolidPreset(s.mesh.clone()))?;
        let m = rod_solid_mesh(&self.spec.rod.frustum(), res)?;
        Ok((m, format!("built-in {}", s.mesh)))
    }
}
