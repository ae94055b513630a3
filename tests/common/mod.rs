//! Helpers shared by the integration tests (and the bench): the paper rod and
//! running the built `aerorod` binary.
#![allow(dead_code)]

pub mod beam_ref;
pub mod rod;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use aerorod::geometry::Frustum;

/// Cell arrays of `fluid.vtu` / `fluid_NNN.vtu` (issue 5).
pub const FLUID_FIELDS: [&str; 6] = [
    "Density",
    "Velocity",
    "Pressure",
    "Temperature",
    "Mach",
    "Cp",
];

/// The paper's rod (docs/references.md): L = 98 mm, D = 3 mm at x = 0, 5 mm at x = L.
pub fn paper_rod() -> Frustum {
    Frustum::PAPER
}

/// `cases/profiled-rod` in this repository.
pub fn paper_case_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/profiled-rod")
}

/// Runs `aerorod VERB CASE --out OUT` (RUST_BACKTRACE=1, so a panic would show).
pub fn aerorod(verb: &str, case: &Path, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aerorod"))
        .arg(verb)
        .arg(case)
        .arg("--out")
        .arg(out)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the aerorod binary runs")
}

/// Case text without the table `[name]` (and its sub-tables `[name.*]`), for tests
/// that supply their own.
pub fn without_table(text: &str, name: &str) -> String {
    let (head, sub) = (format!("[{name}]"), format!("[{name}."));
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skip = line.starts_with(&head) || line.starts_with(&sub);
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}
