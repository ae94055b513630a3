//! `aerorod flow` on the paper case with the coarse built-in mesh: the output files
//! exist with the fields issue 5 names, and flow.json keeps its contract with values
//! consistent with independent formulas (q∞ = ½ γ p∞ M², S = L (D0 + D1)/2,
//! C_D = F_z / (q∞ S) at α = 90°).

mod common;

use aerorod::io::vtu::read_vtu;

#[test]
fn flow_verb_writes_the_files_and_the_json_contract() {
    // The paper case runs on the coarse built-in mesh.
    let text = std::fs::read_to_string(common::paper_case_dir().join("case.toml")).unwrap();
    assert!(text.contains("preset = \"coarse\""));
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("case.toml"), text).unwrap();
    let out = dir.path().join("out");
    let run = common::aerorod("flow", dir.path(), &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );

    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("flow.json")).unwrap()).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    for k in ["CN", "CA", "CL", "CD", "Cm", "xcp_m"] {
        assert!(num(&j["coefficients"][k]).is_finite(), "coefficients.{k}");
    }
    for k in [
        "iterations",
        "residual_drop",
        "cells",
        "threads",
        "wall_time_s",
        "us_per_cell_iteration",
    ] {
        assert!(j[k].is_number(), "{k}");
    }
    assert_eq!(j["force_n"].as_array().unwrap().len(), 3);
    assert_eq!(j["moment_nm"].as_array().unwrap().len(), 3);
    let q = 0.5 * 1.4 * 101325.0 * 5.253f64.powi(2);
    let s = 0.098 * (0.003 + 0.005) / 2.0;
    assert!((num(&j["reference"]["q_inf_pa"]) / q - 1.0).abs() < 1e-12);
    assert!((num(&j["reference"]["area_m2"]) / s - 1.0).abs() < 1e-12);
    assert!((num(&j["reference"]["length_m"]) - 0.098).abs() < 1e-15);
    let fz = num(&j["force_n"][2]);
    assert!((num(&j["coefficients"]["CD"]) - fz / (q * s)).abs() < 1e-9);
    assert_eq!(j["cells"].as_u64().unwrap(), 30240);
    // The paper case sets no key its flux ignores (validity `unused_key`).
    assert_eq!(j["warnings"], serde_json::json!([]));

    let fluid = read_vtu(&out.join("fluid.vtu")).unwrap();
    for name in common::FLUID_FIELDS {
        assert!(
            fluid.cell_data.iter().any(|f| f.name == name),
            "fluid.vtu {name}"
        );
    }
    let wall = read_vtu(&out.join("surface.vtu")).unwrap();
    for name in ["Cp", "Pressure", "Traction"] {
        assert!(
            wall.cell_data.iter().any(|f| f.name == name),
            "surface.vtu {name}"
        );
    }
    let res = std::fs::read_to_string(out.join("residuals.csv")).unwrap();
    // The shipped columns first; linear_iterations and linear_residual were
    // appended later.
    assert!(res.starts_with(
        "iteration,residual,residual_drop,cfl,cd,linear_iterations,linear_residual\n"
    ));
    assert!(j["linear_iterations"].as_u64().is_some());
    assert_eq!(
        res.lines().count(),
        j["iterations"].as_u64().unwrap() as usize + 2
    );
    let q_x = std::fs::read_to_string(out.join("sectional_load.csv")).unwrap();
    // `[flow] sectional_bins` = 49 is raised to the beam's 200 segments (finer).
    assert_eq!(q_x.lines().count(), 1 + 200);

    // The per-cell residual is the field whose RMS is the reported drop (the solve
    // stopped right after its last evaluation: residual drop or settled force).
    assert_eq!(j["converged"], true);
    let r = &fluid
        .cell_data
        .iter()
        .find(|f| f.name == "Residual")
        .unwrap()
        .values;
    let rms = (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    assert!(
        (rms / num(&j["residual_drop"]) - 1.0).abs() < 1e-9,
        "RMS {rms}"
    );
}
