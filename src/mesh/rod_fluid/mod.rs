//! Built-in fluid mesher for the frustum rod: a body-fitted, block-structured hex
//! mesh stored as an unstructured [`FluidMesh`].
//!
//! Topology (see `docs/meshes.md`): every x = const plane carries the same
//! cross-section ([`section`]): an O-grid (outer ring) from the rod circle of radius
//! r(x), centred on the bowed axis z = w0(x), to the far-field circle of radius R∞
//! about the x axis, and inside the circle a butterfly (H) core — a rounded square
//! plus an inner ring — that exists only beyond the end faces (x < 0, x > L). The
//! section is extruded along x over three segments: [−U, 0] graded towards the
//! small end face, [0, L] clustered at both end faces, [L, L + D] graded towards
//! the large end face. Radial spacing is geometric from the rod circle on both
//! sides (first cell `first_layer_height`), so the wall and the end faces' circular
//! edges are resolved alike.
//!
//! Patches: `rod` (lateral wall and both end faces), `farfield` (outer cylinder and
//! the two caps), `symmetry` (y = 0, half domain only). Cells are all hexahedra.

mod section;

use serde::{Deserialize, Serialize};

use crate::geometry::Frustum;
use crate::mesh::cell::CellKind;
use crate::mesh::fluid::{BoundaryFace, FluidMesh, MeshError};
use crate::mesh::grading::{geometric, two_sided};
use crate::Vec3;
use section::{Region, Section, Station};

/// Half (y ≥ 0, with a symmetry plane) or full domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Domain {
    #[default]
    Half,
    Full,
}

/// Parameters of the rod fluid mesher (counts, spacings in m, extents in mean
/// diameters (D0 + D1)/2). See [`crate::case::MeshSpec`] for the case-file keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RodFluidParams {
    /// Cells around the full circumference; multiple of 8.
    pub circumferential_cells: usize,
    /// Radial cells from the wall to the far field.
    pub radial_cells: usize,
    /// Radial cells from the core square to the rod circle.
    pub inner_radial_cells: usize,
    /// Axial cells along the rod (even).
    pub axial_cells: usize,
    pub upstream_cells: usize,
    pub downstream_cells: usize,
    /// First radial cell at the rod circle, m.
    pub first_layer_height: f64,
    /// Axial cell size at the end faces, m.
    pub end_spacing: f64,
    /// Far-field radius, mean diameters.
    pub farfield_radius: f64,
    /// Extent beyond x = 0, mean diameters.
    pub upstream_extent: f64,
    /// Extent beyond x = L, mean diameters.
    pub downstream_extent: f64,
    pub domain: Domain,
}

/// An inconsistent mesher parameter; `key` is the `[mesh]` key name.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{key}: {message}")]
pub struct ParamError {
    pub key: &'static str,
    pub message: String,
}

/// Errors of the rod fluid mesher.
#[derive(Debug, thiserror::Error)]
pub enum RodMeshError {
    #[error("invalid mesh parameter {0}")]
    Param(#[from] ParamError),
    #[error("rod fluid mesh: {0}")]
    Mesh(#[from] MeshError),
}

/// Largest mesh the built-in mesher builds (guards against typos in counts).
const MAX_CELLS: usize = 20_000_000;

/// The domain lengths in metres.
struct Extents {
    farfield: f64,
    upstream: f64,
    downstream: f64,
}

impl RodFluidParams {
    fn extents(&self, rod: &Frustum) -> Extents {
        let d = rod.mean_diameter();
        Extents {
            farfield: self.farfield_radius * d,
            upstream: self.upstream_extent * d,
            downstream: self.downstream_extent * d,
        }
    }

    /// Number of cells the mesher will make.
    pub fn cell_count(&self) -> usize {
        let n = self.circumferential_cells / 8;
        let (ny, perim) = match self.domain {
            Domain::Half => (n, 4 * n),
            Domain::Full => (2 * n, 8 * n),
        };
        let layers = self.upstream_cells + self.axial_cells + self.downstream_cells;
        let ends = self.upstream_cells + self.downstream_cells;
        layers * perim * self.radial_cells + ends * (2 * n * ny + perim * self.inner_radial_cells)
    }

    /// Checks counts and lengths against each other and the rod.
    pub fn check(&self, rod: &Frustum) -> Result<(), ParamError> {
        let err = |key, message: String| Err(ParamError { key, message });
        let c = self.circumferential_cells;
        if c < 8 || c % 8 != 0 {
            return err(
                "circumferential_cells",
                format!("must be a positive multiple of 8 (got {c})"),
            );
        }
        if self.axial_cells < 2 || self.axial_cells % 2 != 0 {
            return err(
                "axial_cells",
                format!("must be even and >= 2 (got {})", self.axial_cells),
            );
        }
        for (key, v, min) in [
            ("radial_cells", self.radial_cells, 2),
            ("inner_radial_cells", self.inner_radial_cells, 1),
            ("upstream_cells", self.upstream_cells, 1),
            ("downstream_cells", self.downstream_cells, 1),
        ] {
            if v < min {
                return err(key, format!("must be >= {min} (got {v})"));
            }
        }
        for (key, v) in [
            ("first_layer_height", self.first_layer_height),
            ("end_spacing", self.end_spacing),
            ("farfield_radius", self.farfield_radius),
            ("upstream_extent", self.upstream_extent),
            ("downstream_extent", self.downstream_extent),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return err(key, format!("must be a positive number (got {v})"));
            }
        }
        let e = self.extents(rod);
        let r_max = 0.5 * rod.diameter_small.max(rod.diameter_large) + rod.bow.abs();
        if e.farfield < 2.0 * r_max {
            return err(
                "farfield_radius",
                format!(
                    "{} diameters = {:.4e} m is less than twice the rod's radius plus bow ({:.4e} m)",
                    self.farfield_radius, e.farfield, r_max
                ),
            );
        }
        // The thinnest inner-ring line (at the rounded core corner) spans ≈ 0.36 r.
        let inner_span = 0.25 * 0.5 * rod.diameter_small.min(rod.diameter_large);
        if self.first_layer_height >= 0.5 * inner_span {
            return err(
                "first_layer_height",
                format!(
                    "{:.4e} m is too large for the end-face blocks (must be < {:.4e} m)",
                    self.first_layer_height,
                    0.5 * inner_span
                ),
            );
        }
        let shortest = (0.5 * rod.length).min(e.upstream).min(e.downstream);
        if self.end_spacing >= 0.5 * shortest {
            return err(
                "end_spacing",
                format!(
                    "{:.4e} m must be below half the shortest axial segment ({:.4e} m)",
                    self.end_spacing, shortest
                ),
            );
        }
        let cells = self.cell_count();
        if cells > MAX_CELLS {
            return err(
                "preset",
                format!("the counts give {cells} cells, more than the limit {MAX_CELLS}"),
            );
        }
        Ok(())
    }

    /// The next coarser mesh of the same family, for a grid-sequenced start: every
    /// count halved, the first-layer height and end spacing doubled (the inverse of
    /// one preset step). `None` when a count does not halve into a valid mesh.
    pub fn coarsened(&self, rod: &Frustum) -> Option<Self> {
        let counts = [
            self.circumferential_cells,
            self.radial_cells,
            self.inner_radial_cells,
            self.axial_cells,
            self.upstream_cells,
            self.downstream_cells,
        ];
        if counts.iter().any(|n| n % 2 != 0) {
            return None;
        }
        let coarse = Self {
            circumferential_cells: self.circumferential_cells / 2,
            radial_cells: self.radial_cells / 2,
            inner_radial_cells: self.inner_radial_cells / 2,
            axial_cells: self.axial_cells / 2,
            upstream_cells: self.upstream_cells / 2,
            downstream_cells: self.downstream_cells / 2,
            first_layer_height: 2.0 * self.first_layer_height,
            end_spacing: 2.0 * self.end_spacing,
            ..*self
        };
        coarse.check(rod).is_ok().then_some(coarse)
    }
}

/// x stations: upstream segment, rod, downstream segment; returns the stations and
/// the indices of x = 0 and x = L.
fn stations(rod: &Frustum, p: &RodFluidParams, e: &Extents) -> (Vec<f64>, usize, usize) {
    let up = geometric(p.upstream_cells, p.end_spacing, e.upstream);
    let mut x: Vec<f64> = up.iter().rev().map(|t| -e.upstream * t).collect();
    let k0 = x.len() - 1;
    x[k0] = 0.0;
    x.extend(
        two_sided(p.axial_cells, p.end_spacing, 0.0, rod.length)
            .into_iter()
            .skip(1),
    );
    let k1 = x.len() - 1;
    x[k1] = rod.length;
    let down = geometric(p.downstream_cells, p.end_spacing, e.downstream);
    x.extend(down.iter().skip(1).map(|t| rod.length + e.downstream * t));
    (x, k0, k1)
}

/// Patch indices.
const ROD: usize = 0;
const FARFIELD: usize = 1;
const SYMMETRY: usize = 2;

/// Builds the fluid mesh around `rod` (Eq. of the bow: w0(x) = 4 s ξ(1 − ξ), see
/// [`Frustum::axis_offset`]). All cells are hexahedra.
pub fn rod_fluid_mesh(rod: &Frustum, p: &RodFluidParams) -> Result<FluidMesh, RodMeshError> {
    p.check(rod)?;
    let e = p.extents(rod);
    let (xs, k0, k1) = stations(rod, p, &e);
    let half = p.domain == Domain::Half;
    let sec = Section::new(
        p.circumferential_cells / 8,
        p.inner_radial_cells,
        p.radial_cells,
        half,
    );
    let n2 = sec.n_nodes();
    let outside_rod = |k: usize| k <= k0 || k >= k1;

    // Nodes: every 2D node at stations outside the open rod interval, only the
    // nodes on or outside the rod circle inside it.
    let mut id = vec![usize::MAX; xs.len() * n2];
    let mut nodes: Vec<Vec3> = Vec::new();
    let mut plane = vec![Vec3::zeros(); n2];
    let mut scratch = Vec::new();
    for (k, &x) in xs.iter().enumerate() {
        let inside = x > 0.0 && x < rod.length;
        let st = Station {
            x,
            radius: rod.radius(x),
            centre_z: if inside { rod.axis_offset(x) } else { 0.0 },
            farfield_radius: e.farfield,
            first_layer: p.first_layer_height,
        };
        sec.positions(&st, &mut plane, &mut scratch);
        for (j, pt) in plane.iter().enumerate() {
            if outside_rod(k) || !sec.is_inside_circle(j) {
                id[k * n2 + j] = nodes.len();
                nodes.push(*pt);
            }
        }
    }
    let at = |k: usize, j: usize| id[k * n2 + j];
    let active =
        |region: Region, layer: usize| region == Region::Outer || layer < k0 || layer >= k1;

    // Hexahedra: the quad at station k, then at k + 1.
    let layers = xs.len() - 1;
    let mut cell_nodes = Vec::with_capacity(8 * p.cell_count());
    for layer in 0..layers {
        for (q, region) in &sec.quads {
            if active(*region, layer) {
                cell_nodes.extend(q.iter().map(|&j| at(layer, j)));
                cell_nodes.extend(q.iter().map(|&j| at(layer + 1, j)));
            }
        }
    }
    let n_cells = cell_nodes.len() / 8;

    let mut boundary = Vec::new();
    let mut side = |e: [usize; 2], layer: usize, patch: usize| {
        boundary.push(BoundaryFace {
            nodes: vec![
                at(layer, e[0]),
                at(layer, e[1]),
                at(layer + 1, e[1]),
                at(layer + 1, e[0]),
            ],
            patch,
        });
    };
    for layer in 0..layers {
        for e in &sec.farfield_edges {
            side(*e, layer, FARFIELD);
        }
        for (e, region) in &sec.symmetry_edges {
            if active(*region, layer) {
                side(*e, layer, SYMMETRY);
            }
        }
        if layer >= k0 && layer < k1 {
            for e in &sec.wall_edges {
                side(*e, layer, ROD);
            }
        }
    }
    let mut cap = |k: usize, patch: usize, only_inside: bool| {
        for (q, region) in &sec.quads {
            if !only_inside || *region != Region::Outer {
                boundary.push(BoundaryFace {
                    nodes: q.iter().map(|&j| at(k, j)).collect(),
                    patch,
                });
            }
        }
    };
    cap(0, FARFIELD, false);
    cap(layers, FARFIELD, false);
    cap(k0, ROD, true);
    cap(k1, ROD, true);

    let mut names = vec!["rod".to_string(), "farfield".to_string()];
    if half {
        names.push("symmetry".to_string());
    }
    Ok(FluidMesh::from_cells(
        nodes,
        vec![CellKind::Hex; n_cells],
        cell_nodes,
        boundary,
        names,
    )?)
}
