//! Bad input through the built binary: every malformed case gives a non-zero
//! exit and exactly one line of error text naming the file and the key, with no
//! panic or backtrace (RUST_BACKTRACE=1 is set to make one show if it happened).
//! Reference: the list of errors; expected key names are the case-file
//! contract.

use std::path::{Path, PathBuf};

mod common;

const PAPER: &str = include_str!("../cases/profiled-rod/case.toml");

/// Runs `aerorod beam` on `dir` and returns (exit success, stderr).
fn run(dir: &Path) -> (bool, String) {
    let out = common::aerorod("beam", dir, &dir.join("out"));
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A case directory whose case.toml is the paper case with one line replaced.
fn case_with(root: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    assert!(
        PAPER.contains(from),
        "test setup: `{from}` not in the paper case"
    );
    let dir = root.join(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("case.toml"), PAPER.replacen(from, to, 1)).unwrap();
    dir
}

fn assert_one_message(dir: &Path, needles: &[&str]) {
    let (ok, err) = run(dir);
    assert!(!ok, "{}: exited with success", dir.display());
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(
        lines.len(),
        1,
        "{}: expected one line, got:\n{err}",
        dir.display()
    );
    for bad in ["panicked", "backtrace", "RUST_BACKTRACE"] {
        assert!(!err.contains(bad), "{}: {err}", dir.display());
    }
    assert!(err.contains("case.toml"), "no file name in: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing in: {err}");
    }
}

#[test]
fn malformed_cases_fail_with_one_message_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let r = tmp.path();
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "syntax",
            "length = 0.098",
            "length = = 0.098",
            &["line 5", "rod.length"],
        ),
        (
            "unknown",
            "mach = 5.253",
            "mach = 5.253\nmachh = 3",
            &["freestream.machh", "unknown field"],
        ),
        (
            "wrong_type",
            "youngs_modulus = 200e9",
            "youngs_modulus = \"steel\"",
            &["material.youngs_modulus", "invalid type"],
        ),
        (
            "neg_length",
            "length = 0.098",
            "length = -0.098",
            &["rod.length", "positive"],
        ),
        (
            "zero_length",
            "length = 0.098",
            "length = 0.0",
            &["rod.length"],
        ),
        (
            "zero_diameter",
            "diameter_small = 0.003",
            "diameter_small = 0.0",
            &["rod.diameter_small"],
        ),
        (
            "neg_diameter",
            "diameter_large = 0.005",
            "diameter_large = -0.005",
            &["rod.diameter_large"],
        ),
        (
            "zero_modulus",
            "youngs_modulus = 200e9",
            "youngs_modulus = 0.0",
            &["material.youngs_modulus"],
        ),
        (
            "neg_modulus",
            "youngs_modulus = 200e9",
            "youngs_modulus = -200e9",
            &["material.youngs_modulus"],
        ),
        (
            "nu_half",
            "poisson_ratio = 0.3",
            "poisson_ratio = 0.5",
            &["material.poisson_ratio", "(-1, 0.5)"],
        ),
        (
            "nu_minus_one",
            "poisson_ratio = 0.3",
            "poisson_ratio = -1.0",
            &["material.poisson_ratio"],
        ),
        (
            "nu_big",
            "poisson_ratio = 0.3",
            "poisson_ratio = 0.7",
            &["material.poisson_ratio"],
        ),
        (
            "mach_zero",
            "mach = 5.253",
            "mach = 0.0",
            &["freestream.mach"],
        ),
        (
            "mach_neg",
            "mach = 5.253",
            "mach = -2.0",
            &["freestream.mach"],
        ),
        (
            "bad_support",
            "\"free-free\"]",
            "\"free-freee\"]",
            &["beam.supports", "free-freee"],
        ),
        (
            "bad_solid_solver",
            "mesh = \"coarse\"           #",
            "solver = \"cholesky\"\nmesh = \"coarse\" #",
            &["solid.solver", "cholesky"],
        ),
        (
            "neg_segments",
            "segments = 200",
            "segments = -5",
            &["beam.segments"],
        ),
        (
            "bad_model",
            "max_iterations = 500",
            "max_iterations = 500\nmodel = \"k-omega\"",
            &["flow.model", "k-omega"],
        ),
        (
            "wall_temperature_euler",
            "max_iterations = 500",
            "max_iterations = 500\nwall_temperature = 300.0",
            &["flow.wall_temperature"],
        ),
        (
            "wall_temperature_negative",
            "max_iterations = 500",
            "max_iterations = 500\nmodel = \"laminar\"\nwall_temperature = -3.0",
            &["flow.wall_temperature", "positive"],
        ),
        (
            "preconditioner_blend_above_one",
            "max_iterations = 500",
            "max_iterations = 500\npreconditioner_blend = 1.5",
            &["flow.preconditioner_blend", "[0, 1]"],
        ),
        (
            "hll_share_of_one",
            "max_iterations = 500",
            "max_iterations = 500\nhll_share = 1.0",
            &["flow.hll_share", "[0, 1)"],
        ),
        (
            "wave_speed_smoothing_negative",
            "max_iterations = 500",
            "max_iterations = 500\nwave_speed_smoothing = -0.1",
            &["flow.wave_speed_smoothing", "[0, 1]"],
        ),
        (
            "half_slope_drop_negative",
            "max_iterations = 500",
            "max_iterations = 500\nnewton_half_slope_drop = -1e-6",
            &["flow.newton_half_slope_drop", "[0, 1)"],
        ),
        (
            "start_flux_unknown",
            "max_iterations = 500",
            "max_iterations = 500\nstart_flux = \"roe\"",
            &["start_flux", "roe"],
        ),
        (
            "target_y_plus_zero",
            "preset = \"coarse\"",
            "preset = \"coarse\"\ntarget_y_plus = 0.0",
            &["mesh.target_y_plus", "positive"],
        ),
        (
            "missing_key",
            "density = 7850.0",
            "",
            &["material.density", "missing"],
        ),
    ];
    for (name, from, to, needles) in cases {
        assert_one_message(&case_with(r, name, from, to), needles);
    }
}

#[test]
fn unreadable_case_files_fail_with_one_message() {
    let tmp = tempfile::tempdir().unwrap();
    // No case.toml at all.
    let empty = tmp.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert_one_message(&empty, &["cannot read"]);
    // case.toml is a directory (unreadable even for root, unlike chmod 000).
    let dir = tmp.path().join("isdir");
    std::fs::create_dir_all(dir.join("case.toml")).unwrap();
    assert_one_message(&dir, &["cannot read"]);
    // Not UTF-8.
    let bin = tmp.path().join("binary");
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::write(bin.join("case.toml"), [0xff, 0xfe, 0x00]).unwrap();
    assert_one_message(&bin, &["cannot read"]);
}
