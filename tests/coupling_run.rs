//! `aerorod run`, the coupled CFD/FEM loop, end to end on a very coarse case.
//! Exact answers: a zero-load run leaves the structure and the fluid mesh
//! untouched and has converged after one iteration; a run stopped after two
//! iterations and resumed from its checkpoint repeats the uninterrupted run
//! (same state ⇒ same arithmetic: agreement to 1e-8 asked, bit-identical expected);
//! the interface map conserves force and moment (1e-10); every iteration that
//! moves the mesh reports its mesh-motion CG iterations; inexact flow solves reach
//! the equilibrium of exact ones (within the coupling tolerances).

mod common;

use std::path::Path;

use serde_json::Value;

/// The paper rod on a tiny fluid mesh (≈ 3 k cells) with short flow solves.
fn small_case(dir: &Path, coupling: &str) {
    let base = std::fs::read_to_string(common::paper_case_dir().join("case.toml")).unwrap();
    let mut text: String = base
        .lines()
        .take_while(|l| !l.starts_with("[mesh]"))
        .map(|l| format!("{l}\n"))
        .collect();
    text += r#"
[mesh]
circumferential_cells = 16
radial_cells = 10
inner_radial_cells = 2
axial_cells = 12
upstream_cells = 2
downstream_cells = 2
farfield_radius = 6.0
upstream_extent = 2.0
downstream_extent = 2.0

[flow]
flux = "rusanov"
max_iterations = 150
order = 1

[solid]
mesh = "coarse"
modes = 0
"#;
    text += coupling;
    std::fs::write(dir.join("case.toml"), text).unwrap();
}

fn run(dir: &Path, extra: &[&str]) -> Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_aerorod"))
        .arg("run")
        .arg(dir)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(dir.join("output/summary.json")).unwrap())
        .unwrap()
}

#[test]
fn zero_load_run_converges_in_one_iteration_without_moving() {
    let dir = tempfile::tempdir().unwrap();
    small_case(dir.path(), "[coupling]\nload_scale = 0.0\n");
    let s = run(dir.path(), &[]);
    assert_eq!(s["converged"], true);
    assert_eq!(s["coupling"]["iterations"], 1);
    assert_eq!(s["structure"]["max_deflection_m"].as_f64().unwrap(), 0.0);
    // The beam cross-check takes the same load scale (before: 0.997 mm here).
    assert_eq!(s["beam"]["max_deflection_m"].as_f64().unwrap(), 0.0);
    let h = &s["coupling"]["history"][0];
    assert_eq!(h["displacement_residual"].as_f64().unwrap(), 0.0);
    for f in [
        "fsi.pvd",
        "fluid_000.vtu",
        "surface_000.vtu",
        "solid_000.vtu",
        "history.csv",
        "sectional_load.csv",
    ] {
        assert!(dir.path().join("output").join(f).exists(), "{f}");
    }
}

#[test]
fn resumed_run_repeats_the_uninterrupted_one() {
    let full = tempfile::tempdir().unwrap();
    small_case(
        full.path(),
        "[coupling]\nmax_iterations = 3\nflow_iterations = 40\n",
    );
    let a = run(full.path(), &[]);

    let part = tempfile::tempdir().unwrap();
    small_case(
        part.path(),
        "[coupling]\nmax_iterations = 2\nflow_iterations = 40\n",
    );
    // A per-iteration file of an earlier run is removed by a fresh run.
    let stale = part.path().join("output/fluid_009.vtu");
    std::fs::create_dir_all(stale.parent().unwrap()).unwrap();
    std::fs::write(&stale, "old").unwrap();
    run(part.path(), &[]);
    assert!(!stale.exists(), "stale fluid_009.vtu kept");
    // Resuming a run that has reached its cap reports it and iterates no more.
    let again = std::process::Command::new(env!("CARGO_BIN_EXE_aerorod"))
        .args(["run", "--resume"])
        .arg(part.path())
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&again.stdout);
    assert!(
        again.status.success() && said.contains("nothing to resume"),
        "{said}"
    );
    // The temporary file of a killed write is removed on resume.
    let tmp = part.path().join("output/.summary.json.999999.tmp");
    std::fs::write(&tmp, "partial").unwrap();
    small_case(
        part.path(),
        "[coupling]\nmax_iterations = 3\nflow_iterations = 40\n",
    );
    let b = run(part.path(), &["--resume"]);
    assert!(!tmp.exists(), "leftover temporary file kept");

    let ha = a["coupling"]["history"].as_array().unwrap();
    let hb = b["coupling"]["history"].as_array().unwrap();
    assert_eq!(ha.len(), 3);
    assert_eq!(hb.len(), 3);
    for (ra, rb) in ha.iter().zip(hb) {
        for key in [
            "CD",
            "CN",
            "Cm",
            "max_deflection_m",
            "displacement_residual",
            "relaxation_factor",
        ] {
            let (x, y) = (ra[key].as_f64().unwrap(), rb[key].as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-8 * x.abs().max(1e-30),
                "{key}: {x} vs {y}"
            );
        }
        // Conservation through the map, every iteration.
        assert!(ra["map_force_error"].as_f64().unwrap() < 1e-10);
        assert!(ra["map_moment_error"].as_f64().unwrap() < 1e-10);
    }
    assert_eq!(a["coefficients"], b["coefficients"]);
}

#[test]
fn history_reports_the_mesh_motion_cg_iterations() {
    let dir = tempfile::tempdir().unwrap();
    small_case(
        dir.path(),
        "[coupling]\nmax_iterations = 3\nflow_iterations = 20\n",
    );
    let s = run(dir.path(), &[]);
    let h = s["coupling"]["history"].as_array().unwrap();
    assert_eq!(h.len(), 3);
    // Iteration 0 runs on the undeformed mesh: no mesh-motion solve.
    assert!(h[0]["mesh_motion_cg_iterations"].is_null(), "{}", h[0]);
    for r in &h[1..] {
        let it: Vec<u64> = r["mesh_motion_cg_iterations"]
            .as_array()
            .unwrap_or_else(|| panic!("{r}"))
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(it.len(), 3);
        assert!(it.iter().any(|&n| n > 0), "{it:?}");
    }
}

/// Inexact coupling (`flow_tolerance_ratio`, default 0.01) against every flow
/// solved to its `residual_drop` (ratio 0, the reference): both stop on the same
/// tolerances (displacement residual 1e-4, |ΔC_D| 1e-5), so their deflections agree
/// to about that residual and their C_D to cd_tolerance; the inexact run's early
/// flow solves stop before the full drop and its last one reaches it.
#[test]
fn inexact_flow_solves_reach_the_equilibrium_of_exact_ones() {
    let solve = |coupling: &str| {
        let dir = tempfile::tempdir().unwrap();
        small_case(dir.path(), coupling);
        run(dir.path(), &[])
    };
    let exact = solve("[coupling]\nflow_tolerance_ratio = 0.0\n");
    let inexact = solve("[coupling]\n");
    for s in [&exact, &inexact] {
        assert_eq!(s["converged"], true);
    }
    let w = |s: &Value| s["structure"]["max_deflection_m"].as_f64().unwrap();
    let cd = |s: &Value| s["coefficients"]["CD"].as_f64().unwrap();
    assert!(
        (w(&inexact) / w(&exact) - 1.0).abs() < 2e-4,
        "w_max {} vs {}",
        w(&inexact),
        w(&exact)
    );
    assert!((cd(&inexact) - cd(&exact)).abs() < 1e-5);
    let drops = |s: &Value| -> Vec<f64> {
        s["coupling"]["history"]
            .as_array()
            .unwrap()
            .iter()
            .map(|h| h["flow_residual_drop"].as_f64().unwrap())
            .collect()
    };
    let (d_exact, d_inexact) = (drops(&exact), drops(&inexact));
    assert!(d_exact.iter().all(|&d| d <= 1e-6), "{d_exact:?}");
    assert!(d_inexact[0] > 1e-6, "{d_inexact:?}");
    assert!(*d_inexact.last().unwrap() <= 1e-6, "{d_inexact:?}");
}
