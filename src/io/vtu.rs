//! VTK XML output for ParaView: `.vtu` unstructured grids (binary, zlib-compressed,
//! via vtkio) and `.pvd` collections. All writes are atomic (temp file + rename).
//!
//! Cell connectivity follows VTK node orders throughout aerorod, so meshes are
//! written as they are stored.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, ElementType, IOBuffer,
    Piece, UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

use crate::mesh::{FluidMesh, SolidMesh};
use crate::Vec3;

/// VTK `QuadraticTetra`.
pub const VTK_QUADRATIC_TETRA: u8 = 24;
/// VTK `QuadraticTriangle`.
pub const VTK_QUADRATIC_TRIANGLE: u8 = 22;
/// VTK `Triangle`.
pub const VTK_TRIANGLE: u8 = 5;
/// VTK `Quad`.
pub const VTK_QUAD: u8 = 9;
/// VTK `Polygon`.
pub const VTK_POLYGON: u8 = 7;

/// Errors writing or reading VTK files.
#[derive(Debug, thiserror::Error)]
pub enum VtuError {
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error("field `{name}` has {got} values, {expected} expected ({components} per entity)")]
    FieldSize {
        name: String,
        got: usize,
        expected: usize,
        components: usize,
    },
    #[error("VTK cell type {0} is not one aerorod writes")]
    CellType(u8),
    #[error("{path}: not a single-piece unstructured grid with inline data")]
    NotUnstructured { path: String },
}

/// A named data array with `components` values per point or cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    pub name: String,
    pub components: usize,
    pub values: Vec<f64>,
}

impl Field {
    /// One value per entity.
    pub fn scalar(name: &str, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values,
        }
    }

    /// A 3-vector per entity.
    pub fn vector(name: &str, v: &[Vec3]) -> Self {
        Self {
            name: name.into(),
            components: 3,
            values: crate::flatten_vec3(v),
        }
    }
}

/// An unstructured grid with point and cell data, in VTK's own layout.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VtuGrid {
    pub points: Vec<Vec3>,
    pub cell_types: Vec<u8>,
    pub connectivity: Vec<usize>,
    /// End offset of each cell in `connectivity` (VTK convention, no leading 0).
    pub offsets: Vec<usize>,
    pub point_data: Vec<Field>,
    pub cell_data: Vec<Field>,
}

impl VtuGrid {
    /// The fluid mesh's cells as they are (linear VTK cells).
    pub fn from_fluid(m: &FluidMesh) -> Self {
        Self {
            points: m.nodes.clone(),
            cell_types: m.cell_kinds.iter().map(|k| k.vtk_type()).collect(),
            connectivity: m.cell_nodes.clone(),
            offsets: m.cell_node_offsets[1..].to_vec(),
            ..Default::default()
        }
    }

    /// The solid mesh as `QuadraticTetra` cells.
    pub fn from_solid(m: &SolidMesh) -> Self {
        Self {
            points: m.nodes.clone(),
            cell_types: vec![VTK_QUADRATIC_TETRA; m.elements.len()],
            connectivity: m.elements.iter().flatten().copied().collect(),
            offsets: (1..=m.elements.len()).map(|e| 10 * e).collect(),
            ..Default::default()
        }
    }

    /// A grid of the given cells (`(vtk_type, node ids into all_nodes)`) holding only
    /// the nodes they use, renumbered in order of first use. Returns the grid and,
    /// for each of its points, the id in `all_nodes` (to gather point data).
    pub fn from_cells_compact<'a>(
        all_nodes: &[Vec3],
        cells: impl IntoIterator<Item = (u8, &'a [usize])>,
    ) -> (Self, Vec<usize>) {
        let mut new_id = vec![usize::MAX; all_nodes.len()];
        let mut used = Vec::new();
        let mut g = Self::default();
        for (t, ns) in cells {
            for &n in ns {
                if new_id[n] == usize::MAX {
                    new_id[n] = used.len();
                    used.push(n);
                }
                g.connectivity.push(new_id[n]);
            }
            g.cell_types.push(t);
            g.offsets.push(g.connectivity.len());
        }
        g.points = used.iter().map(|&n| all_nodes[n]).collect();
        (g, used)
    }

    /// The faces of a fluid boundary patch as polygons (e.g. the rod wall).
    /// Returns the grid and the mesh node id of each grid point.
    pub fn from_patch(m: &FluidMesh, patch: &crate::mesh::Patch) -> (Self, Vec<usize>) {
        Self::from_cells_compact(
            &m.nodes,
            patch.faces().map(|f| {
                let ns = m.face(f);
                let t = match ns.len() {
                    3 => VTK_TRIANGLE,
                    4 => VTK_QUAD,
                    _ => VTK_POLYGON,
                };
                (t, ns)
            }),
        )
    }

    /// 6-node triangles (VTK `QuadraticTriangle` order) as a surface grid.
    pub fn from_triangles6(all_nodes: &[Vec3], tris: &[[usize; 6]]) -> (Self, Vec<usize>) {
        Self::from_cells_compact(
            all_nodes,
            tris.iter().map(|t| (VTK_QUADRATIC_TRIANGLE, &t[..])),
        )
    }

    pub fn n_points(&self) -> usize {
        self.points.len()
    }
    pub fn n_cells(&self) -> usize {
        self.cell_types.len()
    }

    /// Adds point data (checked against the point count on write).
    pub fn with_point_field(mut self, f: Field) -> Self {
        self.point_data.push(f);
        self
    }

    /// Adds cell data (checked against the cell count on write).
    pub fn with_cell_field(mut self, f: Field) -> Self {
        self.cell_data.push(f);
        self
    }

    fn check(&self) -> Result<(), VtuError> {
        for (fields, n) in [
            (&self.point_data, self.n_points()),
            (&self.cell_data, self.n_cells()),
        ] {
            for f in fields {
                if f.values.len() != n * f.components {
                    return Err(VtuError::FieldSize {
                        name: f.name.clone(),
                        got: f.values.len(),
                        expected: n * f.components,
                        components: f.components,
                    });
                }
            }
        }
        Ok(())
    }
}

fn attribute(f: &Field) -> Attribute {
    Attribute::DataArray(DataArray {
        name: f.name.clone(),
        elem: ElementType::Generic(f.components as u32),
        data: IOBuffer::F64(f.values.clone()),
    })
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> VtuError {
    VtuError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Encodes a grid as a binary, zlib-compressed VTK XML `UnstructuredGrid`
/// document: level 1 of the zlib-rs backend, 0.55 s for the medium rod's fluid
/// grid against 1.10 s at level 6 and 2.15 s at level 1 of miniz_oxide
/// (`cargo bench --bench mesh -- vtu`).
pub fn to_vtu_bytes(g: &VtuGrid) -> Result<Vec<u8>, VtuError> {
    g.check()?;
    let piece = UnstructuredGridPiece {
        points: IOBuffer::F64(crate::flatten_vec3(&g.points)),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: g.connectivity.iter().map(|&n| n as u64).collect(),
                offsets: g.offsets.iter().map(|&n| n as u64).collect(),
            },
            types: g
                .cell_types
                .iter()
                .map(|&t| vtk_cell_type(t).ok_or(VtuError::CellType(t)))
                .collect::<Result<_, _>>()?,
        },
        data: Attributes {
            point: g.point_data.iter().map(attribute).collect(),
            cell: g.cell_data.iter().map(attribute).collect(),
        },
    };
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::UnstructuredGrid {
            meta: None,
            pieces: vec![Piece::Inline(Box::new(piece))],
        },
        file_path: None,
    };
    let file = vtk
        .try_into_xml_format(Compressor::ZLib, 1)
        .map_err(|e| io_err(Path::new("<vtu>"), e))?;
    let mut bytes = Vec::new();
    file.write(&mut bytes)
        .map_err(|e| io_err(Path::new("<vtu>"), e))?;
    Ok(bytes)
}

fn vtk_cell_type(t: u8) -> Option<CellType> {
    // The VTK ids of the cell types aerorod writes.
    match t {
        5 => Some(CellType::Triangle),
        7 => Some(CellType::Polygon),
        9 => Some(CellType::Quad),
        10 => Some(CellType::Tetra),
        12 => Some(CellType::Hexahedron),
        13 => Some(CellType::Wedge),
        14 => Some(CellType::Pyramid),
        22 => Some(CellType::QuadraticTriangle),
        24 => Some(CellType::QuadraticTetra),
        3 => Some(CellType::Line),
        1 => Some(CellType::Vertex),
        _ => None,
    }
}

/// Writes `g` to `path` (binary zlib-compressed `.vtu`), atomically.
pub fn write_vtu(path: &Path, g: &VtuGrid) -> Result<(), VtuError> {
    let bytes = to_vtu_bytes(g)?;
    crate::io::write_atomic(path, &bytes).map_err(|e| io_err(path, e))
}

/// Reads a single-piece `.vtu` written by [`write_vtu`] (or by VTK/ParaView).
pub fn read_vtu(path: &Path) -> Result<VtuGrid, VtuError> {
    let vtk = Vtk::import(path).map_err(|e| io_err(path, e))?;
    let not_ug = || VtuError::NotUnstructured {
        path: path.display().to_string(),
    };
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(not_ug());
    };
    let Some(Piece::Inline(piece)) = pieces.into_iter().next() else {
        return Err(not_ug());
    };
    let coords: Vec<f64> = piece.points.cast_into().ok_or_else(not_ug)?;
    let (connectivity, offsets) = piece.cells.cell_verts.into_xml();
    let fields = |attrs: Vec<Attribute>| -> Vec<Field> {
        attrs
            .into_iter()
            .filter_map(|a| match a {
                Attribute::DataArray(d) => Some(Field {
                    name: d.name,
                    components: d.elem.num_comp() as usize,
                    values: d.data.cast_into().unwrap_or_default(),
                }),
                Attribute::Field { .. } => None,
            })
            .collect()
    };
    Ok(VtuGrid {
        points: crate::to_vec3s(&coords),
        cell_types: piece.cells.types.iter().map(|&t| t as u8).collect(),
        connectivity: connectivity.into_iter().map(|n| n as usize).collect(),
        offsets: offsets.into_iter().map(|n| n as usize).collect(),
        point_data: fields(piece.data.point),
        cell_data: fields(piece.data.cell),
    })
}

/// Writes a ParaView `.pvd` collection: `(time, file)` entries, files relative
/// to the `.pvd`. Entries sharing a time become parts 0, 1, … of that step.
pub fn write_pvd(path: &Path, steps: &[(f64, String)]) -> Result<(), VtuError> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    let mut part = 0;
    for (i, (t, file)) in steps.iter().enumerate() {
        part = if i > 0 && steps[i - 1].0 == *t {
            part + 1
        } else {
            0
        };
        s.push_str(&format!(
            "    <DataSet timestep=\"{t}\" group=\"\" part=\"{part}\" file=\"{}\"/>\n",
            xml_escape(file)
        ));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    crate::io::write_atomic(path, s.as_bytes()).map_err(|e| io_err(path, e))
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
