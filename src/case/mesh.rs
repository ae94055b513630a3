//! `[mesh]`: the fluid (and solid) mesh of the case — the built-in parametric rod
//! mesher (default) or Gmsh MSH 4.1 files.
//!
//! ```toml
//! [mesh]
//! preset = "medium"              # coarse | medium | fine (refinement ratio 2 per direction)
//! circumferential_cells = 96     # around the full 360° (the half domain keeps half); multiple of 8
//! radial_cells = 40              # wall -> far field
//! inner_radial_cells = 16        # core square -> rod circle (the blocks beyond the end faces)
//! axial_cells = 64               # along the rod, x in [0, L]; even
//! upstream_cells = 20            # x in [-upstream_extent, 0]
//! downstream_cells = 20          # x in [L, L + downstream_extent]
//! first_layer_height = 4e-5      # m, wall-normal height of the first cell at the lateral wall
//! # target_y_plus = 1.0          # ... or from a target wall y+ (flat-plate estimate at Re_D; default 1 for a viscous [flow] model)
//! end_spacing = 2e-4             # m, axial cell size at both end faces
//! farfield_radius = 12.0         # in mean rod diameters (D0 + D1)/2
//! upstream_extent = 5.0          # in mean diameters, beyond the small end (x < 0)
//! downstream_extent = 5.0        # in mean diameters, beyond the large end (x > L)
//! domain = "half"                # half (y >= 0, `symmetry` patch) | full
//! # fluid = "meshes/rod_fluid.msh"   # read a Gmsh mesh instead of meshing (relative to the case)
//! # solid = "meshes/rod_solid.msh"   # TET10 solid from Gmsh (sets small_end, large_end, wall)
//! # [mesh.patches]                   # patch (physical name) -> boundary type, for read meshes
//! # rod = "wall"
//! # farfield = "farfield"
//! # symmetry = "symmetry"
//! ```
//!
//! Explicit counts and spacings override the preset's value of the same key.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::geometry::Frustum;
use crate::mesh::rod_fluid::{Domain, RodFluidParams};

/// Resolution presets of the built-in fluid mesher. Each step doubles the number of
/// cells in every direction and halves the first-layer height and end spacing
/// (grid-convergence family, refinement ratio 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshPreset {
    /// ≈ 30 k cells (half domain).
    Coarse,
    /// ≈ 240 k cells (half domain).
    #[default]
    Medium,
    /// ≈ 1.9 M cells (half domain).
    Fine,
}

impl MeshPreset {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            MeshPreset::Coarse => "coarse",
            MeshPreset::Medium => "medium",
            MeshPreset::Fine => "fine",
        }
    }

    /// Refinement level: 0 coarse, 1 medium, 2 fine.
    fn level(self) -> u32 {
        match self {
            MeshPreset::Coarse => 0,
            MeshPreset::Medium => 1,
            MeshPreset::Fine => 2,
        }
    }

    /// The preset's parameters (counts ×2ᴸ and spacings ×2⁻ᴸ from the coarse level).
    pub fn params(self) -> RodFluidParams {
        let f = 1usize << self.level();
        let h = 1.0 / f as f64;
        RodFluidParams {
            circumferential_cells: 48 * f,
            radial_cells: 20 * f,
            inner_radial_cells: 8 * f,
            axial_cells: 32 * f,
            upstream_cells: 10 * f,
            downstream_cells: 10 * f,
            first_layer_height: 8e-5 * h,
            end_spacing: 4e-4 * h,
            farfield_radius: DEFAULT_FARFIELD_RADIUS,
            upstream_extent: DEFAULT_EXTENT,
            downstream_extent: DEFAULT_EXTENT,
            domain: Domain::Half,
        }
    }
}

/// Default far-field radius in mean diameters: the M 5.25 bow shock stands ≈ 0.5 R
/// ahead of the rod and leaves the domain laterally only as a weak Mach wave.
pub const DEFAULT_FARFIELD_RADIUS: f64 = 12.0;
/// Default axial extent beyond each end face, in mean diameters.
pub const DEFAULT_EXTENT: f64 = 5.0;

/// Boundary types a patch can be mapped to in `[mesh.patches]`: every condition the
/// flow solver has, plus `wall`, the rod surface whose condition follows `[flow] model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryKind {
    /// The rod surface (the fluid–structure interface): slip for Euler, no-slip for
    /// the viscous models.
    Wall,
    /// The rod surface, always inviscid (slip).
    SlipWall,
    /// The rod surface, always no-slip.
    NoSlipWall,
    /// Characteristic far field.
    Farfield,
    /// Symmetry plane (makes the mesh a half model mirrored about it).
    Symmetry,
    /// Supersonic inflow (all free-stream values imposed).
    SupersonicInflow,
    /// Supersonic outflow (all values extrapolated).
    SupersonicOutflow,
    /// Subsonic outflow at the free-stream static pressure.
    PressureOutlet,
}

impl BoundaryKind {
    /// Every type, in the order error messages list them.
    pub const ALL: [BoundaryKind; 8] = [
        BoundaryKind::Wall,
        BoundaryKind::SlipWall,
        BoundaryKind::NoSlipWall,
        BoundaryKind::Farfield,
        BoundaryKind::Symmetry,
        BoundaryKind::SupersonicInflow,
        BoundaryKind::SupersonicOutflow,
        BoundaryKind::PressureOutlet,
    ];

    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            BoundaryKind::Wall => "wall",
            BoundaryKind::SlipWall => "slip-wall",
            BoundaryKind::NoSlipWall => "no-slip-wall",
            BoundaryKind::Farfield => "farfield",
            BoundaryKind::Symmetry => "symmetry",
            BoundaryKind::SupersonicInflow => "supersonic-inflow",
            BoundaryKind::SupersonicOutflow => "supersonic-outflow",
            BoundaryKind::PressureOutlet => "pressure-outlet",
        }
    }

    /// The type a patch has by its name when `[mesh.patches]` does not list it: the
    /// built-in mesher's `rod`, `farfield` and `symmetry`, and the common names
    /// `wall`, `cylinder`, `inflow` and `outflow` of verification meshes.
    pub fn default_for(patch: &str) -> Option<Self> {
        match patch {
            "rod" | "wall" | "cylinder" => Some(Self::Wall),
            "farfield" => Some(Self::Farfield),
            "symmetry" => Some(Self::Symmetry),
            "inflow" => Some(Self::SupersonicInflow),
            "outflow" => Some(Self::SupersonicOutflow),
            _ => None,
        }
    }

    /// The rod surface (wetted by the flow, moved by the structure).
    pub fn is_wall(self) -> bool {
        matches!(self, Self::Wall | Self::SlipWall | Self::NoSlipWall)
    }

    /// All names, comma-separated (for messages).
    pub fn names() -> String {
        Self::ALL.map(Self::name).join(", ")
    }
}

/// `[mesh]`: every key is optional; the defaults give the `medium` built-in mesh.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Resolution preset of the built-in mesher (default `medium`).
    #[serde(default)]
    pub preset: MeshPreset,
    /// Cells around the full circumference (the half domain meshes half of them);
    /// a multiple of 8 (the O-grid has 8 arcs matched to the core square's sides).
    pub circumferential_cells: Option<usize>,
    /// Radial cells from the rod wall to the far field (geometric grading).
    pub radial_cells: Option<usize>,
    /// Radial cells from the core square to the rod circle, in the blocks that fill
    /// the space in front of the end faces (graded towards the circle).
    pub inner_radial_cells: Option<usize>,
    /// Axial cells along the rod, x ∈ [0, L] (even; clustered at both end faces).
    pub axial_cells: Option<usize>,
    /// Axial cells upstream of the small end, x ∈ [−upstream_extent, 0].
    pub upstream_cells: Option<usize>,
    /// Axial cells downstream of the large end, x ∈ [L, L + downstream_extent].
    pub downstream_cells: Option<usize>,
    /// Wall-normal height of the first cell layer at the lateral wall, m (also the
    /// radial size of the cells on both sides of the end faces' circular edges).
    pub first_layer_height: Option<f64>,
    /// Target wall y⁺ of the first layer: sets `first_layer_height` (when that is
    /// not given) from a flat-plate skin-friction estimate at the free-stream
    /// Reynolds number based on the mean diameter ([`super::first_layer_for_y_plus`]).
    pub target_y_plus: Option<f64>,
    /// Axial size of the cells at both end faces (on both sides), m.
    pub end_spacing: Option<f64>,
    /// Far-field radius about the x axis, in mean diameters (D0 + D1)/2 (default 12).
    pub farfield_radius: Option<f64>,
    /// Domain length beyond the small end (x < 0), in mean diameters (default 5).
    pub upstream_extent: Option<f64>,
    /// Domain length beyond the large end (x > L), in mean diameters (default 5).
    pub downstream_extent: Option<f64>,
    /// `half` (y ≥ 0 with a `symmetry` patch, default) or `full`.
    pub domain: Option<Domain>,
    /// Gmsh MSH 4.1 fluid mesh (path relative to the case directory) used instead of
    /// the built-in mesher: tet4/pyramid5/prism6/hex8 volume elements, boundary
    /// triangles/quads in named physical surfaces (the patches).
    pub fluid: Option<PathBuf>,
    /// Gmsh MSH 4.1 TET10 solid mesh (path relative to the case directory) with the
    /// physical surfaces `small_end` (x = 0), `large_end` (x = L) and `wall`.
    pub solid: Option<PathBuf>,
    /// Patch name → boundary type for read meshes. Patches not listed take
    /// [`BoundaryKind::default_for`] their name; every other patch must be listed.
    #[serde(default)]
    pub patches: BTreeMap<String, BoundaryKind>,
}

impl MeshSpec {
    /// The built-in mesher's parameters for `rod`: the preset overridden by explicit
    /// keys. The preset's wall spacings (`first_layer_height`, `end_spacing`) are
    /// those of the paper rod and scale with the rod's mean diameter, as the far
    /// field and the extents do, so that every rod gets the paper rod's mesh in
    /// diameters (its fixed 80 µm first layer did not fit a 0.1 mm wire at all).
    pub fn fluid_params(&self, rod: &Frustum) -> RodFluidParams {
        let scale = rod.mean_diameter() / Frustum::PAPER.mean_diameter();
        let mut p = self.preset.params();
        p.first_layer_height *= scale;
        p.end_spacing *= scale;
        RodFluidParams {
            circumferential_cells: self
                .circumferential_cells
                .unwrap_or(p.circumferential_cells),
            radial_cells: self.radial_cells.unwrap_or(p.radial_cells),
            inner_radial_cells: self.inner_radial_cells.unwrap_or(p.inner_radial_cells),
            axial_cells: self.axial_cells.unwrap_or(p.axial_cells),
            upstream_cells: self.upstream_cells.unwrap_or(p.upstream_cells),
            downstream_cells: self.downstream_cells.unwrap_or(p.downstream_cells),
            first_layer_height: self.first_layer_height.unwrap_or(p.first_layer_height),
            end_spacing: self.end_spacing.unwrap_or(p.end_spacing),
            farfield_radius: self.farfield_radius.unwrap_or(p.farfield_radius),
            upstream_extent: self.upstream_extent.unwrap_or(p.upstream_extent),
            downstream_extent: self.downstream_extent.unwrap_or(p.downstream_extent),
            domain: self.domain.unwrap_or(p.domain),
        }
    }

    /// The boundary type of a patch: the `[mesh.patches]` entry, else the built-in
    /// names' defaults; `None` for an unmapped name.
    pub fn boundary_kind(&self, patch: &str) -> Option<BoundaryKind> {
        self.patches
            .get(patch)
            .copied()
            .or_else(|| BoundaryKind::default_for(patch))
    }
}

/// Checks the `[mesh]` keys against each other and the rod; the error names the key.
pub(super) fn validate_mesh(m: &MeshSpec, rod: &Frustum) -> Result<(), (String, String)> {
    m.fluid_params(rod)
        .check(rod)
        .map_err(|e| (format!("mesh.{}", e.key), e.message))?;
    for (key, path) in [("mesh.fluid", &m.fluid), ("mesh.solid", &m.solid)] {
        if path.as_ref().is_some_and(|p| p.as_os_str().is_empty()) {
            return Err((key.into(), "must be a non-empty path to a .msh file".into()));
        }
    }
    Ok(())
}
