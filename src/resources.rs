//! Memory of the process and the machine (Linux `/proc`; `None` elsewhere), and
//! estimates of what a run will allocate, so that a run that cannot fit is refused
//! before it allocates.
//!
//! The estimates use constants measured (peak resident memory, VmHWM) on the
//! paper rod's presets with this code; they are approximations, not bounds:
//! * mesh motion in a coupled run, beyond the flow solve (whose measured peak
//!   includes the fluid mesh) and the solid: the node-graph diffusion operator, its
//!   multigrid hierarchy, the interface map and the moved mesh. It is what the
//!   coupled run's peak exceeds the flow's and the solid's by: medium
//!   2.81 − 0.74 − 1.71 GB = 0.36 GB at 242 k cells, fine 16.6 − 5.93 − 7.80 GB
//!   = 2.9 GB at 1.94 M cells → 1.5 kB per cell (it was 3.1 kB per cell with the
//!   fluid mesh counted a second time, which refused the fine paper run on a
//!   24 GiB machine: estimated 24.2 GB, measured 16.6 GB);
//! * solid (`aerorod solid`: assembly, nested-dissection Cholesky by halves,
//!   Lanczos): 1.84 GB at 132 k DOFs and 8.18 GB at 436 k DOFs →
//!   1.84 GB · (n / 132 k)^1.25 (the factor fills super-linearly);
//! * solid with `[solid] solver = "mixed"` (the factor in single precision, K_c
//!   as the CG operator, LOBPCG blocks): 1.44 GB at 132 k DOFs and 5.73 GB at
//!   436 k against 1.84 and 8.18 GB direct, measured the same day →
//!   [`SOLID_MIXED_FRACTION`] of the direct estimate;
//! * solid with `[solid] solver = "iterative"` (CSR stiffness, elasticity AMG,
//!   LOBPCG block): O(nnz) = O(n), [`SOLID_ITERATIVE_BYTES_PER_DOF`] per DOF.
//!
//! The flow solver's share per cell is in src/problem/memory.rs.

use std::path::Path;

/// Value in bytes of the `key:` line (in kB) of a `/proc` status-style file.
fn proc_kb(path: &Path, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    parse_kb(&text, key)
}

fn parse_kb(text: &str, key: &str) -> Option<u64> {
    text.lines().find_map(|l| {
        let rest = l.strip_prefix(key)?.strip_prefix(':')?;
        let kb: u64 = rest.trim().strip_suffix("kB")?.trim().parse().ok()?;
        Some(kb * 1024)
    })
}

/// Peak resident memory of this process so far (VmHWM), bytes.
pub fn peak_memory_bytes() -> Option<u64> {
    proc_kb(Path::new("/proc/self/status"), "VmHWM")
}

/// Current resident memory of this process (VmRSS), bytes.
pub fn resident_memory_bytes() -> Option<u64> {
    proc_kb(Path::new("/proc/self/status"), "VmRSS")
}

/// Physical memory of the machine (MemTotal), bytes.
pub fn total_memory_bytes() -> Option<u64> {
    proc_kb(Path::new("/proc/meminfo"), "MemTotal")
}

/// Memory available to new allocations without swapping (MemAvailable), bytes.
pub fn available_memory_bytes() -> Option<u64> {
    proc_kb(Path::new("/proc/meminfo"), "MemAvailable")
}

/// Mesh motion in a coupled run, bytes per fluid cell (see the module doc).
pub const MOTION_BYTES_PER_CELL: f64 = 1.5e3;
/// Solid peak at the reference size, bytes, and the growth exponent.
const SOLID_REFERENCE: (f64, f64, f64) = (132_435.0, 1.84e9, 1.25);

/// Solid peak with the iterative solver, bytes per DOF: 6.24 GB measured on the
/// fine rod preset (436 k DOFs, static solve; ≈ 100 stiffness entries a DOF held
/// as pattern, K, M and K_c values, the CSR copy and the AMG hierarchy of operator
/// complexity 3.3), the Lanczos basis adding ≈ 30 vectors.
pub const SOLID_ITERATIVE_BYTES_PER_DOF: f64 = 14.8e3;

/// Peak memory of the solid model with the iterative solver (see the module doc).
pub fn estimate_solid_iterative_bytes(dofs: usize) -> f64 {
    SOLID_ITERATIVE_BYTES_PER_DOF * dofs as f64
}

/// Estimated peak memory of the parts of a coupled run, bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryEstimate {
    pub flow: f64,
    pub mesh_motion: f64,
    pub solid: f64,
}

impl MemoryEstimate {
    pub fn total(&self) -> f64 {
        self.flow + self.mesh_motion + self.solid
    }

    /// Whether the total fits in `available` bytes with a 10 % margin.
    pub fn fits_in(&self, available: u64) -> bool {
        1.1 * self.total() <= available as f64
    }
}

/// Peak memory of the solid model with `dofs` TET10 DOFs (assembly, factor, modes).
pub fn estimate_solid_bytes(dofs: usize) -> f64 {
    let (n0, b0, p) = SOLID_REFERENCE;
    b0 * (dofs as f64 / n0).powf(p)
}

/// Peak memory of the `mixed` solid solver over the `direct` one (the larger of
/// the two measured ratios, 0.78 and 0.70; see the module doc).
pub const SOLID_MIXED_FRACTION: f64 = 0.78;

/// Peak memory of the solid model with the `mixed` solver, bytes.
pub fn estimate_solid_mixed_bytes(dofs: usize) -> f64 {
    SOLID_MIXED_FRACTION * estimate_solid_bytes(dofs)
}

/// Fluid mesh and mesh motion of `cells` cells.
pub fn estimate_motion_bytes(cells: usize) -> f64 {
    MOTION_BYTES_PER_CELL * cells as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_lines_are_parsed_in_kilobytes() {
        let text = "Name:\taerorod\nVmHWM:\t  123456 kB\nVmRSS:\t 1000 kB\n";
        assert_eq!(parse_kb(text, "VmHWM"), Some(123456 * 1024));
        assert_eq!(parse_kb(text, "VmRSS"), Some(1000 * 1024));
        assert_eq!(parse_kb(text, "VmPeak"), None);
        assert_eq!(parse_kb("VmHWMx: 5 kB", "VmHWM"), None);
    }

    #[test]
    fn estimates_reproduce_their_calibration_points() {
        assert!((estimate_solid_bytes(132_435) / 1.84e9 - 1.0).abs() < 1e-12);
        assert!((estimate_solid_bytes(435_963) / 8.18e9 - 1.0).abs() < 0.02);
        assert!((estimate_motion_bytes(241_920) / 0.36e9 - 1.0).abs() < 0.05);
        assert!((estimate_motion_bytes(1_935_360) / 2.9e9 - 1.0).abs() < 0.05);
        let e = MemoryEstimate {
            flow: 1e6,
            mesh_motion: estimate_motion_bytes(1000),
            solid: estimate_solid_bytes(132_435),
        };
        assert!((e.total() - (1e6 + 1.5e6 + 1.84e9)).abs() < 1.0);
        assert!(e.fits_in(2_100_000_000) && !e.fits_in(2_000_000_000));
    }

    #[test]
    fn peak_is_at_least_the_current_resident_memory() {
        // Resident memory first: the peak read after it cannot be below it (other
        // test threads may allocate in between, which only raises the peak).
        let now = resident_memory_bytes();
        if let (Some(now), Some(peak)) = (now, peak_memory_bytes()) {
            assert!(peak >= now, "{peak} < {now}");
            assert!(now > 1 << 20, "{now}");
        }
    }
}
