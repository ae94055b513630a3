//! The problem layer and the defects found by using aerorod as a new user would:
//! each test failed before its fix (the message in the comment is what it did).

mod common;

use std::path::Path;

use aerorod::case::{BoundaryKind, Case, FlowSpec};
use aerorod::flow::{Coefficients, FluxScheme, LimiterKind, Numerics};
use aerorod::io::outdir::{prepare, OutDirError, OutputLock};
use aerorod::problem::beam::solve;
use aerorod::problem::flow::xcp_or_null;
use aerorod::problem::structure::centreline_bins;
use aerorod::problem::{resume, PatchTable, SolidSource};

/// The tables a beam-only case needs.
const MINIMAL: &str = "[rod]\nlength = 0.098\ndiameter_small = 0.003\ndiameter_large = 0.005\n\
[material]\nyoungs_modulus = 200e9\npoisson_ratio = 0.3\ndensity = 7850.0\n\
[freestream]\nmach = 5.253\npressure = 101325.0\ntemperature = 288.15\nangle_of_attack_deg = 90.0\n\
[load]\ndrag_coefficient = 1.16\n[beam]\nsupports = [\"clamped-clamped\"]\n";

fn case(text: &str) -> Result<Case, aerorod::case::CaseError> {
    Case::from_str(text, Path::new("case.toml"), Path::new("."))
}

/// Before: `line 1, column 1: key mesh: missing field mesh` for every command.
/// The clamped–clamped beam under 890 N ∝ D then gives the README's 0.910 mm.
#[test]
fn a_case_without_mesh_runs_the_beam_model() {
    let c = case(MINIMAL).expect("a case without [mesh], [flow], [solid], [coupling]");
    let run = solve(&c).expect("beam");
    let w = run.results[0].1.max.w;
    assert!((w - 0.910e-3).abs() < 0.005e-3, "w_max {w}");
}

#[test]
fn a_missing_required_table_is_named() {
    let text = MINIMAL.replace("[material]", "[materials]");
    let e = case(&text).unwrap_err().to_string();
    assert!(e.contains("unknown") || e.contains("materials"), "{e}");
    let text: String = MINIMAL
        .lines()
        .filter(|l| !l.starts_with("[rod]") && !l.contains("length") && !l.contains("diameter"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = case(&text).unwrap_err().to_string();
    assert!(e.contains("missing table [rod]"), "{e}");
}

/// Before: `Numerics::default()` chose SLAU2 while the README, docs/flow.md and
/// `FluxScheme`'s default said Rusanov. The README's `[flow]` row is the documented
/// default; the solver's and the case file's defaults must both equal it.
#[test]
fn a_minimal_case_gets_the_documented_flow_defaults() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README");
    let row = readme
        .lines()
        .find(|l| l.starts_with("| `[flow]`"))
        .expect("README documents [flow]");
    let documented = |key: &str| -> String {
        let at = row.find(&format!("`{key}` (")).expect(key) + key.len() + 4;
        let v = &row[at..];
        v[..v.find([')', ' ']).expect("value")]
            .trim_matches('`')
            .to_string()
    };
    let c = case(MINIMAL).unwrap();
    let f = &c.spec.flow;
    assert_eq!(f.flux.name(), documented("flux"));
    assert_eq!(Numerics::default().flux, FluxScheme::default());
    assert_eq!(f.flux, FluxScheme::default());
    assert_eq!(f.model.name(), documented("model"));
    assert_eq!(
        f.residual_drop,
        documented("residual_drop").parse::<f64>().unwrap()
    );
    // Every [flow] key that mirrors a solver parameter takes the solver's default.
    let n = Numerics::default();
    let d = FlowSpec::default();
    assert_eq!(
        (d.order, d.time_scheme, d.cfl, d.cfl_start),
        (n.order, n.time_scheme, n.cfl_max, n.cfl_start)
    );
    // Left out, the start-up keys take the model's defaults.
    let resolved = d.numerics(1.0);
    let start_up = |n: &Numerics| (n.cfl_growth, n.startup_iterations, n.limiter_freeze);
    let euler = Numerics {
        cfl_growth: Numerics::default_cfl_growth(n.flux, n.time_scheme),
        ..n
    };
    assert_eq!(start_up(&resolved), start_up(&euler));
    assert_eq!(resolved.cfl_growth, 2.0, "Newton with Rusanov: growth 2");
    let slau2 = FlowSpec {
        flux: FluxScheme::Slau2,
        ..FlowSpec::default()
    }
    .numerics(1.0);
    assert_eq!(
        (slau2.cfl_growth, slau2.limiter, slau2.preconditioner_blend),
        (1.5, LimiterKind::VanAlbada, 0.5),
        "SLAU2 with Newton: van Albada, growth 1.5, half Rusanov's Jacobian"
    );
    assert_eq!(resolved.limiter, LimiterKind::Venkatakrishnan);
    assert_eq!(
        resolved.preconditioner_blend, 0.0,
        "Rusanov: its own Jacobian"
    );
    let viscous = FlowSpec {
        model: aerorod::flow::FlowModel::RansSa,
        ..FlowSpec::default()
    }
    .numerics(1.0);
    assert_eq!(start_up(&viscous), start_up(&Numerics::viscous_defaults()));
    assert_eq!(
        (d.limiter_k, d.max_iterations, d.cd_window),
        (n.limiter_k, n.max_iterations, n.cd_window)
    );
    assert_eq!(&d, f, "a case without [flow] gets FlowSpec::default()");
}

/// Before: `aerorod solid` always built the built-in mesh.
#[test]
fn the_solid_honours_mesh_solid() {
    let mesh = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes/rod_solid.msh");
    let text = format!("{MINIMAL}[mesh]\nsolid = \"{}\"\n", mesh.display());
    let s = SolidSource::new(&case(&text).unwrap()).expect("Gmsh solid");
    assert!(s.source.ends_with("rod_solid.msh"), "{}", s.source);
    assert_eq!(s.mesh.elements.len(), 4399);
    // Before, the centre line of this unlayered mesh used the preset's n_axial
    // (32 slabs); the slab count now follows the mesh: two mean tet edges a slab.
    let bins = centreline_bins(&s.mesh);
    let edge = (6.0 * 2f64.sqrt() * s.mesh.volume() / 4399.0).cbrt();
    assert_eq!(bins, (0.098 / (2.0 * edge)).round() as usize);
}

/// Before: `--resume` accepted a checkpoint of a different case (a mixed history).
#[test]
fn a_checkpoint_of_another_case_is_refused_naming_the_change() {
    let c = case(MINIMAL).unwrap();
    let mut other = c.spec.clone();
    other.freestream.mach = 6.0;
    other.coupling.max_iterations += 5; // caps may change
    let a = resume::fingerprint(&c.spec, 100, 30);
    let mut capped = c.spec.clone();
    capped.coupling.max_iterations += 5;
    capped.flow.max_iterations += 100;
    // The solver's path may change too: the same equations, solved differently.
    capped.flow.newton_krylov_dim = 60;
    capped.flow.time_scheme = aerorod::flow::TimeScheme::LuSgs;
    assert_eq!(a, resume::fingerprint(&capped, 100, 30));
    // The smoothing is recorded as solved with: its flux default, given or not.
    capped.flow.wave_speed_smoothing = Some(0.0);
    assert_eq!(a, resume::fingerprint(&capped, 100, 30));
    let mut limiter = c.spec.clone();
    limiter.flow.limiter_freeze = Some(7);
    assert_ne!(a, resume::fingerprint(&limiter, 100, 30));
    let b = resume::fingerprint(&other, 100, 30);
    assert_ne!(a, b);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    let state = aerorod::coupling::driver::FsiState {
        next_iteration: 1,
        flow: aerorod::flow::FlowState {
            cons: vec![[1.0, 0.0, 0.0, 0.0, 2.5e5]; 100],
            reference_residual: Some(1.0),
            nu_tilde: vec![],
            carried: false,
        },
        wall_displacement: vec![aerorod::Vec3::zeros(); 4],
        mesh_displacement: vec![],
        relaxation: aerorod::coupling::driver::Relaxer::Constant(
            aerorod::coupling::relaxation::Constant { omega: 0.5 },
        ),
        history: vec![],
        converged: false,
    };
    aerorod::io::checkpoint::write_checkpoint(&path, &resume::to_checkpoint(&state, a.clone()))
        .unwrap();
    assert!(resume::from_checkpoint(&path, &a, 100, 4).is_ok());
    let e = resume::from_checkpoint(&path, &b, 100, 4)
        .unwrap_err()
        .to_string();
    assert!(e.contains("freestream.mach (5.253 -> 6.0)"), "{e}");
    let e = resume::from_checkpoint(&path, &a, 101, 4)
        .unwrap_err()
        .to_string();
    assert!(e.contains("flow_cons"), "{e}");
}

/// The mesh-motion warm start is part of the checkpoint; a checkpoint written
/// before warm starts (no `mesh_displacement` array) is still read (the next
/// mesh-motion solve starts from zero), and a field of the wrong size is refused.
#[test]
fn the_mesh_displacement_is_checkpointed_and_optional() {
    use aerorod::coupling::driver::{FsiState, Relaxer};
    use aerorod::io::checkpoint::{read_checkpoint, write_checkpoint};
    use aerorod::Vec3;
    let a = resume::fingerprint(&case(MINIMAL).unwrap().spec, 10, 30);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    let nodal: Vec<Vec3> = (0..7)
        .map(|i| Vec3::new(1e-4 * i as f64, -1e-9, 0.3))
        .collect();
    let state = FsiState {
        next_iteration: 2,
        flow: aerorod::flow::FlowState {
            cons: vec![[1.0, 0.0, 0.0, 0.0, 2.5e5]; 10],
            reference_residual: Some(1.0),
            nu_tilde: vec![],
            carried: false,
        },
        wall_displacement: vec![Vec3::new(0.0, 0.0, 1e-5); 4],
        mesh_displacement: nodal.clone(),
        relaxation: Relaxer::Constant(aerorod::coupling::relaxation::Constant { omega: 0.5 }),
        history: vec![],
        converged: false,
    };
    write_checkpoint(&path, &resume::to_checkpoint(&state, a.clone())).unwrap();
    let back = resume::from_checkpoint(&path, &a, 10, 4).unwrap();
    assert_eq!(back.mesh_displacement, nodal);
    assert!(resume::check_mesh_displacement(&back, &path, 7).is_ok());
    let e = resume::check_mesh_displacement(&back, &path, 8)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mesh_displacement") && e.contains("8 nodes"),
        "{e}"
    );
    // An older checkpoint: the same file without the array.
    let mut old = read_checkpoint(&path).unwrap();
    old.arrays.remove("mesh_displacement");
    write_checkpoint(&path, &old).unwrap();
    let back = resume::from_checkpoint(&path, &a, 10, 4).unwrap();
    assert!(back.mesh_displacement.is_empty());
    assert_eq!(back.wall_displacement, state.wall_displacement);
    assert!(resume::check_mesh_displacement(&back, &path, 7).is_ok());
}

/// Before: `flow` failed only after the whole solve; `kinematics` said only
/// `File exists (os error 17)`.
#[test]
fn a_bad_output_directory_is_refused_up_front_with_its_path() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "x").unwrap();
    let e = prepare(&file).unwrap_err();
    assert!(matches!(e, OutDirError::NotADirectory { .. }));
    assert!(e.to_string().contains("a_file"), "{e}");
    // Through the binary: no computation starts (it fails within a second).
    let t = std::time::Instant::now();
    let out = common::aerorod("flow", &common::paper_case_dir(), &file);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("a_file") && err.contains("not a directory"),
        "{err}"
    );
    assert!(t.elapsed().as_secs_f64() < 5.0);
    let out = common::aerorod("kinematics", &common::paper_case_dir(), &file);
    assert!(String::from_utf8_lossy(&out.stderr).contains("a_file"));
}

/// A second run on the same `--out` is refused while the first holds the lock; a
/// lock left by a killed run (its process gone) is taken over.
#[test]
fn the_output_lock_refuses_a_live_holder_and_takes_over_a_dead_one() {
    let dir = tempfile::tempdir().unwrap();
    let lock = dir.path().join(".aerorod.lock");
    std::fs::write(&lock, "1").unwrap(); // pid 1 is always alive
    let e = OutputLock::acquire(dir.path()).unwrap_err();
    assert!(matches!(e, OutDirError::Locked { pid: 1, .. }), "{e}");
    std::fs::write(&lock, u32::MAX.to_string()).unwrap(); // no such process
    let held = OutputLock::acquire(dir.path()).expect("stale lock taken over");
    assert!(lock.exists());
    drop(held);
    assert!(!lock.exists());
}

/// Before: a FIFO as case.toml hung the command.
#[test]
fn a_fifo_as_case_file_is_an_error_not_a_hang() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("case.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo unavailable: skipped");
        return;
    }
    let e = Case::load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}

/// Before: `X: msg: msg` — error chains printed each message twice.
#[test]
fn errors_print_each_message_once() {
    let text = format!("{MINIMAL}[mesh]\nfluid = \"nope.msh\"\n");
    let e = aerorod::problem::FlowProblem::new(&case(&text).unwrap()).unwrap_err();
    let report = aerorod::io::error_report(&e);
    assert!(report.contains("mesh.fluid"), "{report}");
    let parts: Vec<&str> = report.split(": ").collect();
    for (i, p) in parts.iter().enumerate() {
        assert!(!parts[i + 1..].contains(p), "repeated `{p}` in {report}");
    }
}

/// Before: x_cp = x_cg − (C_m/C_N) l was printed as a number when C_N ≈ 0 (−378 mm at α = 0).
#[test]
fn xcp_is_null_without_normal_force() {
    let mut c = Coefficients {
        CN: 1e-9,
        CA: 0.3,
        CL: 0.0,
        CD: 0.3,
        Cm: 1e-6,
        xcp_m: -0.378,
    };
    assert_eq!(xcp_or_null(&c), None);
    c.CN = 1.24;
    c.xcp_m = 0.053;
    assert_eq!(xcp_or_null(&c), Some(0.053));
}

/// `[mesh.patches]` expresses every condition the solver has; the table answers
/// condition, motion role, wetted and mirror once.
#[test]
fn the_patch_table_maps_every_type() {
    use aerorod::flow::{BoundaryKind as C, FlowModel};
    use aerorod::problem::MotionRole;
    let mesh = aerorod::mesh::rod_fluid_mesh(
        &common::paper_rod(),
        &aerorod::case::MeshPreset::Coarse.params(),
    )
    .unwrap();
    let t = PatchTable::by_name(&mesh, FlowModel::Euler).unwrap();
    let rod = t.get("rod").unwrap();
    assert_eq!(
        (rod.condition, rod.motion, rod.wetted()),
        (C::SlipWall, MotionRole::Wall, true)
    );
    assert!(t.half_model() && t.get("symmetry").unwrap().mirror());
    let viscous = PatchTable::by_name(&mesh, FlowModel::RansSa).unwrap();
    assert_eq!(viscous.get("rod").unwrap().condition, C::NoSlipWall);
    let mut spec = aerorod::case::MeshSpec::default();
    for (patch, kind) in [("farfield", "pressure-outlet"), ("symmetry", "slip-wall")] {
        spec.patches.insert(
            patch.into(),
            toml::Value::String(kind.into()).try_into().unwrap(),
        );
    }
    let t = PatchTable::new(&mesh, &spec, FlowModel::Euler).unwrap();
    assert_eq!(t.get("farfield").unwrap().condition, C::PressureOutlet);
    assert_eq!(t.get("farfield").unwrap().motion, MotionRole::Fixed);
    // A slip wall is wetted and moves with the structure; no mirror remains.
    assert_eq!(t.walls(), ["rod", "symmetry"]);
    assert!(!t.half_model());
    assert_eq!(BoundaryKind::ALL.len(), 8);
}

/// Before: `[solid] n_core = 2000` (accepted by the validator) aborted with an
/// allocation failure (SIGABRT). Now the estimate refuses it before allocating and
/// names a preset that fits.
#[test]
fn a_solid_too_large_for_the_machine_is_refused_up_front() {
    let text = format!("{MINIMAL}[solid]\nn_core = 2000\n");
    let t = std::time::Instant::now();
    let e = SolidSource::new(&case(&text).unwrap()).expect_err("refused");
    let msg = e.to_string();
    assert!(
        msg.contains("not enough memory") && msg.contains("would fit"),
        "{msg}"
    );
    assert!(t.elapsed().as_secs_f64() < 5.0);
}

/// `aerorod flow --resume`: the flow checkpoint restores the state exactly and is
/// refused for another case, naming the change.
#[test]
fn a_flow_checkpoint_round_trips_and_guards_its_case() {
    let c = case(MINIMAL).unwrap();
    let state = aerorod::flow::FlowState {
        cons: vec![[1.2, 3.0, 0.0, 400.0, 2.5e5]; 7],
        reference_residual: Some(0.25),
        nu_tilde: vec![],
        carried: false,
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flow_checkpoint.bin");
    let fp = resume::fingerprint(&c.spec, 7, 0);
    aerorod::io::checkpoint::write_checkpoint(&path, &resume::flow_checkpoint(&state, fp.clone()))
        .unwrap();
    let back = resume::flow_state_from(&path, &fp, 7).unwrap();
    assert_eq!(back.cons, state.cons);
    assert_eq!(back.reference_residual, Some(0.25));
    let mut other = c.spec.clone();
    other.rod.length = 0.1;
    let e = resume::flow_state_from(&path, &resume::fingerprint(&other, 7, 0), 7)
        .unwrap_err()
        .to_string();
    assert!(e.contains("rod.length (0.098 -> 0.1)"), "{e}");
    assert!(resume::flow_state_from(&path, &fp, 8).is_err());
}
