//! `[mesh]` case keys: presets and overrides, validation naming the key, Gmsh
//! meshes selected by path (relative to the case) with patch → boundary mapping.

mod common;

use std::path::{Path, PathBuf};

use aerorod::case::{BoundaryKind, Case, CaseError, CaseMeshError, MeshPreset};
use aerorod::mesh::Domain;
use aerorod::problem::PatchTable;

/// The patch types of a case's fluid mesh, in patch order (or the mapping error).
fn kinds(case: &Case) -> Result<Vec<BoundaryKind>, CaseMeshError> {
    let fm = case.fluid_mesh()?;
    let t = PatchTable::new(&fm.mesh, &case.spec.mesh, case.spec.flow.model)?;
    Ok(t.roles.iter().map(|r| r.kind).collect())
}

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The paper case with `mesh` appended as its `[mesh]` table, in a temp directory
/// that also holds copies of the shipped meshes under `m/`.
fn case_with(mesh: &str) -> (tempfile::TempDir, Result<Case, CaseError>) {
    let dir = tempfile::tempdir().unwrap();
    let base = common::without_table(
        &std::fs::read_to_string(root("cases/profiled-rod/case.toml")).unwrap(),
        "mesh",
    );
    std::fs::create_dir(dir.path().join("m")).unwrap();
    for f in [
        "meshes/rod_fluid.msh",
        "meshes/rod_solid.msh",
        "tests/data/hybrid.msh",
    ] {
        let name = Path::new(f).file_name().unwrap();
        std::fs::copy(root(f), dir.path().join("m").join(name)).unwrap();
    }
    let text = format!("{base}\n[mesh]\n{mesh}\n");
    std::fs::write(dir.path().join("case.toml"), text).unwrap();
    let case = Case::load(dir.path());
    (dir, case)
}

#[test]
fn preset_and_explicit_keys_combine() {
    let (_d, case) = case_with(
        "preset = \"coarse\"\nradial_cells = 30\nfirst_layer_height = 5e-5\nfarfield_radius = 15.0\ndomain = \"full\"",
    );
    let case = case.unwrap();
    let spec = &case.spec.mesh;
    assert_eq!(spec.preset, MeshPreset::Coarse);
    let p = spec.fluid_params(&case.spec.rod.frustum());
    let coarse = MeshPreset::Coarse.params();
    assert_eq!(p.radial_cells, 30);
    assert_eq!(p.first_layer_height, 5e-5);
    assert_eq!(p.farfield_radius, 15.0);
    assert_eq!(p.domain, Domain::Full);
    assert_eq!(p.circumferential_cells, coarse.circumferential_cells);
    // Presets: refinement ratio 2 in every direction.
    let (m, f) = (MeshPreset::Medium.params(), MeshPreset::Fine.params());
    assert_eq!(m.circumferential_cells, 2 * coarse.circumferential_cells);
    assert_eq!(f.axial_cells, 4 * coarse.axial_cells);
    assert_eq!(m.first_layer_height, 0.5 * coarse.first_layer_height);
}

/// The preset's wall spacings are the paper rod's (mean diameter 4 mm) and scale
/// with the rod: a 0.1 mm wire gets a 2 µm first layer and loads. With the paper
/// rod's fixed 80 µm it was refused (`mesh.first_layer_height` too large for the
/// end-face blocks), even for `aerorod solid`, which builds no fluid mesh.
#[test]
fn preset_wall_spacings_scale_with_the_rod_diameter() {
    let dir = tempfile::tempdir().unwrap();
    let paper = std::fs::read_to_string(root("cases/profiled-rod/case.toml")).unwrap();
    let wire = paper
        .replace("diameter_small = 0.003", "diameter_small = 0.0001")
        .replace("diameter_large = 0.005", "diameter_large = 0.0001");
    assert_ne!(wire, paper, "the paper case's diameters were found");
    std::fs::write(dir.path().join("case.toml"), wire).unwrap();
    let case = Case::load(dir.path()).unwrap();
    let p = case.fluid_params();
    let coarse = MeshPreset::Coarse.params();
    let scale = 0.1 / 4.0;
    assert!((p.first_layer_height / (scale * coarse.first_layer_height) - 1.0).abs() < 1e-12);
    assert!((p.end_spacing / (scale * coarse.end_spacing) - 1.0).abs() < 1e-12);
    // The paper rod keeps the preset's spacings to the bit.
    let paper = Case::load(&root("cases/profiled-rod"))
        .unwrap()
        .fluid_params();
    assert_eq!(paper.first_layer_height, coarse.first_layer_height);
    assert_eq!(paper.end_spacing, coarse.end_spacing);
}

#[test]
fn default_is_the_medium_builtin_mesh_and_the_paper_case_runs_coarse() {
    assert_eq!(
        aerorod::case::MeshSpec::default().preset,
        MeshPreset::Medium
    );
    // The README's main command runs the paper case on the coarse preset.
    let case = Case::load(&root("cases/profiled-rod")).unwrap();
    assert_eq!(case.spec.mesh.preset, MeshPreset::Coarse);
    assert!(case.spec.mesh.fluid.is_none());
}

#[test]
fn bad_keys_are_named() {
    let (_d, case) = case_with("circumferential_cells = 50");
    let e = case.unwrap_err().to_string();
    assert!(
        e.contains("mesh.circumferential_cells") && e.contains("multiple of 8"),
        "{e}"
    );
    let (_d, case) = case_with("farfield_radis = 10.0");
    let e = case.unwrap_err().to_string();
    assert!(e.contains("farfield_radis"), "{e}");
    let (_d, case) = case_with("preset = \"ultra\"");
    assert!(case.unwrap_err().to_string().contains("ultra"));
    let (_d, case) = case_with("[mesh.patches]\nrod = \"slippery\"");
    assert!(case.unwrap_err().to_string().contains("slippery"));
}

#[test]
fn gmsh_fluid_mesh_relative_to_the_case_with_default_patch_types() {
    let (_d, case) = case_with("fluid = \"m/rod_fluid.msh\"\nsolid = \"m/rod_solid.msh\"");
    let case = case.unwrap();
    let fm = case.fluid_mesh().unwrap();
    let names: Vec<&str> = fm.mesh.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["farfield", "rod", "symmetry"]);
    assert_eq!(
        kinds(&case).unwrap(),
        [
            BoundaryKind::Farfield,
            BoundaryKind::Wall,
            BoundaryKind::Symmetry
        ]
    );
    let t = PatchTable::new(&fm.mesh, &case.spec.mesh, case.spec.flow.model).unwrap();
    assert_eq!(t.walls(), ["rod"]);
    assert!(t.half_model());
    let (solid, source) = case.solid_mesh().unwrap();
    assert!(source.ends_with("rod_solid.msh"), "{source}");
    assert_eq!(solid.elements.len(), 4399);
}

#[test]
fn read_mesh_patches_must_be_mapped_and_exist() {
    // The fixture's patches are bottom, sides, top: none has a default type.
    let (_d, case) = case_with("fluid = \"m/hybrid.msh\"");
    match kinds(&case.unwrap()) {
        Err(CaseMeshError::Unmapped { patch, .. }) => assert_eq!(patch, "bottom"),
        other => panic!("expected Unmapped, got {other:?}"),
    }
    let map = "fluid = \"m/hybrid.msh\"\n[mesh.patches]\nbottom = \"supersonic-inflow\"\ntop = \"supersonic-outflow\"\nsides = \"wall\"";
    let (_d, case) = case_with(map);
    assert_eq!(
        kinds(&case.unwrap()).unwrap(),
        [
            BoundaryKind::SupersonicInflow,
            BoundaryKind::Wall,
            BoundaryKind::SupersonicOutflow
        ]
    );
    let (_d, case) = case_with(&format!("{map}\ninlet = \"farfield\""));
    let e = kinds(&case.unwrap()).unwrap_err();
    assert!(matches!(e, CaseMeshError::MissingPatch { .. }), "{e}");
    assert!(e.to_string().contains("mesh.patches.inlet"), "{e}");
    let (_d, case) = case_with("fluid = \"m/hybrid.msh\"\n[mesh.patches]\nbottom = \"farfield\"\ntop = \"farfield\"\nsides = \"farfield\"");
    assert!(matches!(
        kinds(&case.unwrap()),
        Err(CaseMeshError::NoWall { .. })
    ));
    // A missing file names the key and the path.
    let (_d, case) = case_with("fluid = \"m/nope.msh\"");
    let e = case.unwrap().fluid_mesh().unwrap_err().to_string();
    assert!(e.contains("mesh.fluid") && e.contains("nope.msh"), "{e}");
}

/// The shipped Gmsh meshes run the paper case: the second-order flow on the
/// hexahedral `meshes/rod_fluid.msh` settles (26 624 cells; measured: drag-settled at
/// a residual drop of 1.6e-5 after 243 iterations, C_D 1.249), inside the independent
/// bounds of the built-in mesh's test (`flow_rod.rs`), and the coupled problem builds
/// its interface map between it and `meshes/rod_solid.msh`.
#[test]
fn shipped_gmsh_meshes_run_the_flow_and_the_coupling_set_up() {
    use aerorod::flow::StopReason;
    use aerorod::problem::{CoupledProblem, FlowProblem, SolidSource};
    let (_d, case) = case_with("fluid = \"m/rod_fluid.msh\"\nsolid = \"m/rod_solid.msh\"");
    let case = case.unwrap();
    let flow = FlowProblem::new(&case).unwrap();
    let r = flow.solve(flow.initial_state(), &mut |_| {}).unwrap();
    let cd = r.forces.as_ref().unwrap().coefficients.CD;
    eprintln!(
        "Gmsh hex mesh: {} iterations ({}), drop {:.2e}, CD {cd:.5}",
        r.iterations,
        r.stop.name(),
        r.residual_drop
    );
    assert_ne!(r.stop, StopReason::MaxIterations);
    assert!(r.residual_drop < 1e-4);
    assert!(
        cd > 0.95 * 1.2077 && cd < 1.05 * (1.2077 + 0.052),
        "C_D = {cd}"
    );
    let solid = SolidSource::new(&case).unwrap();
    let coupled = CoupledProblem::new(&case, flow, &solid).unwrap();
    assert!(!coupled.interface.wall_nodes().is_empty());
}
