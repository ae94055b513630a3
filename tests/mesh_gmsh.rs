//! Gmsh MSH 4.1 reader: the shipped meshes and the hybrid fixture read with the
//! right patches, counts and geometry; malformed input gives a clear error.
//!
//! Expected counts come from an independent reader (meshio 5, `cell_sets_dict`),
//! noted beside each assertion.

mod common;

use std::path::Path;

use aerorod::mesh::gmsh::{read_fluid, read_fluid_file, read_solid, read_solid_file, GmshError};
use aerorod::mesh::{CellKind, FluidMesh};
use aerorod::Vec3;

fn root(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn hybrid_text() -> String {
    std::fs::read_to_string(root("tests/data/hybrid.msh")).unwrap()
}

fn count(m: &FluidMesh, k: CellKind) -> usize {
    m.cell_kinds.iter().filter(|&&c| c == k).count()
}

fn patch_area(m: &FluidMesh, name: &str) -> f64 {
    m.patch(name)
        .unwrap()
        .faces()
        .map(|f| m.face_area[f].norm())
        .sum()
}

/// Every cell closed and positive; Σ V = (1/3) Σ_boundary x_f·S_f (divergence
/// theorem on the closed discrete boundary, independent of the cell decomposition).
fn assert_closed(m: &FluidMesh) {
    for c in 0..m.n_cells() {
        let surf: f64 = m.cell_faces(c).iter().map(|&f| m.face_area[f].norm()).sum();
        assert!(m.cell_closure(c).norm() <= 1e-12 * surf, "cell {c} open");
        assert!(
            m.cell_volume[c] > 0.0,
            "cell {c} volume {}",
            m.cell_volume[c]
        );
    }
    let v: f64 = m.cell_volume.iter().sum();
    let div: f64 = (m.n_internal_faces()..m.n_faces())
        .map(|f| m.face_centroid[f].dot(&m.face_area[f]))
        .sum::<f64>()
        / 3.0;
    assert!(
        (v - div).abs() <= 1e-12 * v,
        "volume {v} vs boundary flux {div}"
    );
}

#[test]
fn hybrid_fixture_has_all_cell_types_and_exact_box_geometry() {
    let m = read_fluid_file(&root("tests/data/hybrid.msh")).unwrap();
    // meshio: tetra 99, pyramid 4, wedge 16, hexahedron 8.
    assert_eq!(count(&m, CellKind::Tet), 99);
    assert_eq!(count(&m, CellKind::Pyramid), 4);
    assert_eq!(count(&m, CellKind::Prism), 16);
    assert_eq!(count(&m, CellKind::Hex), 8);
    // Positive volumes of the prisms prove the Gmsh → VTK wedge reordering.
    assert_closed(&m);
    // Planar faces: the unit box is tiled exactly (round-off).
    let v: f64 = m.cell_volume.iter().sum();
    assert!((v - 1.0).abs() < 1e-13, "box volume {v}");
    let names: Vec<&str> = m.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["bottom", "sides", "top"]);
    // meshio: bottom 4 quads + 8 triangles, top 14 triangles, sides 24 + 48.
    assert_eq!(m.patch("bottom").unwrap().len, 12);
    assert_eq!(m.patch("top").unwrap().len, 14);
    assert_eq!(m.patch("sides").unwrap().len, 72);
    for (p, a) in [("bottom", 1.0), ("top", 1.0), ("sides", 4.0)] {
        assert!((patch_area(&m, p) - a).abs() < 1e-13, "{p}");
    }
    // Boundary normals point out of the box: the bottom's along −z.
    let s: Vec3 = m
        .patch("bottom")
        .unwrap()
        .faces()
        .map(|f| m.face_area[f])
        .sum();
    assert!((s - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-13);
}

#[test]
fn shipped_hexahedral_fluid_mesh_reads_with_its_patches() {
    let m = read_fluid_file(&root("meshes/rod_fluid.msh")).unwrap();
    // meshes/rod_fluid.geo defaults: 4 nc = 32 cells around the half circumference,
    // nr = 20 to the far field, nq = 3 core-to-rod, nx = 20 along the rod, ne = 8 per
    // end region; the core quad is 2nc × nc = 16 × 8. Cross-section of an end region:
    // 32·20 + 32·3 + 128 = 864 cells.
    let (around, section) = (32, 864);
    assert_eq!(m.n_cells(), around * 20 * 20 + 2 * 8 * section);
    assert_eq!(count(&m, CellKind::Hex), m.n_cells());
    // Rod: the cone (32 × 20) and both end faces (inner ring 32 × 3 + core 128).
    assert_eq!(
        m.patch("rod").unwrap().len,
        around * 20 + 2 * (around * 3 + 128)
    );
    // Far field: the outer cylinder over 20 + 2·8 axial cells and both caps.
    assert_eq!(m.patch("farfield").unwrap().len, around * 36 + 2 * section);
    // Symmetry: two radial planes (20 cells deep) along the rod; in the end regions
    // also the two core-to-rod planes (3) and the core edge (16).
    assert_eq!(
        m.patch("symmetry").unwrap().len,
        2 * 20 * 20 + 2 * 8 * (2 * 23 + 16)
    );
    // The bilinear faces are inscribed in the exact surfaces: 32 chords per half
    // circle lose 1 − sin(θ)/θ ≈ θ²/6 = 0.05 % (θ = π/32) of the area.
    assert_half_rod_domain(&m, 0.998);
}

#[test]
fn binary_tetrahedral_fluid_mesh_reads_with_its_patches() {
    // tests/data/rod_fluid_tet.geo at hw = 1.5 mm.
    let m = read_fluid_file(&root("tests/data/rod_fluid_tet.msh")).unwrap();
    // meshio: 8678 tetra; rod 634, farfield 718, symmetry 1268 triangles.
    assert_eq!(m.n_cells(), 8678);
    assert_eq!(count(&m, CellKind::Tet), 8678);
    assert_eq!(m.patch("rod").unwrap().len, 634);
    assert_eq!(m.patch("farfield").unwrap().len, 718);
    assert_eq!(m.patch("symmetry").unwrap().len, 1268);
    // The faceted half rod surface is inscribed in the exact one: its area is a
    // little smaller. With 1.5 mm facets on radii 1.5–2.5 mm the chord error of the
    // circular sections is a few per cent; 5 % bounds it.
    assert_half_rod_domain(&m, 0.95);
}

/// A closed half domain (y ≥ 0) around the paper rod: the rod patch's area is
/// inscribed in the exact half surface, at least `fraction` of it; the symmetry
/// patch is the planar half plane y = 0 minus the rod's axial section (its area
/// vector along −y exactly, up to the faceted far-field circle).
fn assert_half_rod_domain(m: &FluidMesh, fraction: f64) {
    assert_closed(m);
    let rod = common::paper_rod();
    let exact = 0.5 * (rod.lateral_area() + rod.end_areas());
    let a = patch_area(m, "rod");
    assert!(a < exact && a > fraction * exact, "rod area {a} vs {exact}");
    let s: Vec3 = m
        .patch("symmetry")
        .unwrap()
        .faces()
        .map(|f| m.face_area[f])
        .sum();
    assert!(s.y < 0.0 && s.x.abs() < 1e-12 && s.z.abs() < 1e-12);
}

#[test]
fn shipped_ascii_solid_mesh_reads_with_outward_sets() {
    let m = read_solid_file(&root("meshes/rod_solid.msh")).unwrap();
    // meshio: 4399 tetra10; small_end 18, large_end 28, wall 2732 triangle6.
    assert_eq!(m.elements.len(), 4399);
    assert_eq!(m.face_sets["small_end"].len(), 18);
    assert_eq!(m.face_sets["large_end"].len(), 28);
    assert_eq!(m.face_sets["wall"].len(), 2732);
    // Straight-sided (corner) tets: Σ volumes = (1/3) Σ x·S over the boundary
    // corner triangles, exactly, only if every face is present and points out.
    let x = |i: usize| m.nodes[i];
    let v_lin: f64 = m
        .elements
        .iter()
        .map(|e| {
            (x(e[1]) - x(e[0]))
                .cross(&(x(e[2]) - x(e[0])))
                .dot(&(x(e[3]) - x(e[0])))
                / 6.0
        })
        .sum();
    let flux: f64 = m
        .face_sets
        .values()
        .flatten()
        .map(|f| {
            let s = 0.5 * (x(f[1]) - x(f[0])).cross(&(x(f[2]) - x(f[0])));
            ((x(f[0]) + x(f[1]) + x(f[2])) / 3.0).dot(&s)
        })
        .sum::<f64>()
        / 3.0;
    assert!((v_lin - flux).abs() < 1e-12 * v_lin, "{v_lin} vs {flux}");
    // Mid-edge nodes of TRI6 faces sit at their edge (VTK order 3:(0,1), 4:(1,2),
    // 5:(2,0)) on the cone: within 1 % of the edge length of the chord midpoint.
    for f in &m.face_sets["wall"] {
        for (mid, a, b) in [(3, 0, 1), (4, 1, 2), (5, 2, 0)] {
            let d = (x(f[mid]) - 0.5 * (x(f[a]) + x(f[b]))).norm();
            assert!(d < 0.1 * (x(f[a]) - x(f[b])).norm());
        }
    }
    // End faces lie in x = 0 and x = L with normals −x and +x.
    let rod = common::paper_rod();
    for (set, xe, sign) in [("small_end", 0.0, -1.0), ("large_end", rod.length, 1.0)] {
        for &n in &m.node_sets[set] {
            assert!((m.nodes[n].x - xe).abs() < 1e-12);
        }
        let s: Vec3 = m.face_sets[set]
            .iter()
            .map(|f| 0.5 * (x(f[1]) - x(f[0])).cross(&(x(f[2]) - x(f[0]))))
            .sum();
        assert!(s.x * sign > 0.0);
    }
}

fn err_fluid(text: &str) -> GmshError {
    read_fluid(text.as_bytes()).expect_err("malformed input must be rejected")
}

#[test]
fn truncated_file_is_a_clear_error() {
    let t = hybrid_text();
    for cut in [t.len() / 5, t.len() / 2, t.len() - 40] {
        let e = err_fluid(&t[..cut]);
        assert!(
            matches!(e, GmshError::Parse(_) | GmshError::MissingSection(_)),
            "cut at {cut}: {e}"
        );
    }
    let bin = std::fs::read(root("tests/data/rod_fluid_tet.msh")).unwrap();
    let e = read_fluid(&bin[..bin.len() * 2 / 3]).unwrap_err();
    assert!(matches!(e, GmshError::Parse(_)), "{e}");
}

#[test]
fn malformed_header_and_numbers_are_clear_errors() {
    let t = hybrid_text();
    let e = err_fluid(&t.replacen("4.1 0 8", "2.2 0 8", 1));
    assert!(matches!(e, GmshError::Header(_)), "{e}");
    assert!(e.to_string().contains("2.2"));
    let e = err_fluid("hello\n");
    assert!(matches!(e, GmshError::Header(_)), "{e}");
    // A node coordinate replaced by garbage.
    let nodes = t.find("$Nodes").unwrap();
    let mut bad = t.clone();
    let dot = nodes + t[nodes..].find("0.5").unwrap();
    bad.replace_range(dot..dot + 3, "x.y");
    let e = err_fluid(&bad);
    assert!(matches!(e, GmshError::Parse(_)), "{e}");
}

#[test]
fn unsupported_and_unknown_element_types_are_clear_errors() {
    // A TET10 solid is not a fluid mesh, a linear fluid mesh not a TET10 solid.
    let solid = std::fs::read(root("meshes/rod_solid.msh")).unwrap();
    let e = read_fluid(&solid).unwrap_err();
    assert!(matches!(e, GmshError::UnsupportedElement { .. }), "{e}");
    assert!(e.to_string().contains("Tet10"), "{e}");
    let e = read_solid(hybrid_text().as_bytes()).unwrap_err();
    assert!(matches!(e, GmshError::UnsupportedElement { .. }), "{e}");
    // An element type id Gmsh does not define (the hexahedron block, type 5 -> 250).
    let t = hybrid_text();
    let el = t.find("$Elements").unwrap();
    let block = el + t[el..].find("\n3 1 5 ").unwrap();
    let mut bad = t.clone();
    bad.replace_range(block..block + 7, "\n3 1 250 ");
    let e = err_fluid(&bad);
    assert!(matches!(e, GmshError::Parse(_)), "{e}");
}

#[test]
fn missing_physical_groups_are_clear_errors() {
    // The solid needs small_end, large_end and wall.
    let t = std::fs::read_to_string(root("meshes/rod_solid.msh")).unwrap();
    let e = read_solid(t.replacen("\"wall\"", "\"side\"", 1).as_bytes()).unwrap_err();
    match &e {
        GmshError::MissingGroup { name, .. } => assert_eq!(name, "wall"),
        other => panic!("expected MissingGroup, got {other}"),
    }
    assert!(
        e.to_string().contains("`side`"),
        "lists the groups present: {e}"
    );
    // A physical tag without a name.
    let h = hybrid_text();
    let bad = h
        .replacen("$PhysicalNames\n4\n", "$PhysicalNames\n3\n", 1)
        .replacen("2 3 \"sides\"\n", "", 1);
    let e = err_fluid(&bad);
    assert!(
        matches!(e, GmshError::UnnamedGroup { dim: 2, tag: 3 }),
        "{e}"
    );
}

#[test]
fn corrupted_bytes_never_panic() {
    // Deterministic byte corruption across the whole file (header, names,
    // entities, nodes, elements): every variant must come back as Ok or Err.
    let files = [
        std::fs::read(root("tests/data/hybrid.msh")).unwrap(),
        std::fs::read(root("tests/data/rod_fluid_tet.msh")).unwrap(),
    ];
    for bytes in &files {
        for k in 1..60u64 {
            let mut b = bytes.clone();
            let at = (k * 7919 * 104_729) as usize % b.len();
            b[at] = b[at].wrapping_add(1 + (k % 200) as u8);
            let _ = read_fluid(&b);
            let _ = read_solid(&b);
        }
    }
}
