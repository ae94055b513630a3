//! `[coupling]`: the two-way fluid–structure iteration of `aerorod run`.
//!
//! ```toml
//! [coupling]
//! max_iterations = 12          # coupling (block Gauss–Seidel) iterations
//! tolerance = 1e-4             # on ‖d̃ − d‖ / ‖d̃‖ of the interface displacement
//! cd_tolerance = 1e-5          # on |ΔC_D| between coupling iterations
//! relaxation = "aitken"        # or "constant"
//! initial_relaxation = 0.5     # ω of the first step (and of every step for "constant")
//! diffusion_exponent = 1.5     # mesh motion: γ = 1/δ^α
//! flow_iterations = 400        # pseudo-time iterations per coupled flow solve (warm starts)
//! flow_tolerance_ratio = 0.01  # inexact coupling: a flow solve stops at this fraction of the
//!                              #   last displacement residual (at most 1e-4, at least
//!                              #   `[flow] residual_drop`); 0: every solve to `residual_drop`
//! max_map_distance = 0.1       # fraction of the small-end radius a fluid wall point may lie
//!                              #   off the solid surface before the run stops
//! load_scale = 1.0             # factor on the aerodynamic loads passed to the structure
//!                              #   (0 gives a zero-load run; load-factor studies)
//! ```

use serde::{Deserialize, Serialize};

/// Interface-displacement relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RelaxationKind {
    /// Aitken Δ² dynamic relaxation (Küttler & Wall 2008).
    #[default]
    Aitken,
    /// Constant under-relaxation.
    Constant,
}

impl RelaxationKind {
    pub fn name(self) -> &'static str {
        match self {
            RelaxationKind::Aitken => "aitken",
            RelaxationKind::Constant => "constant",
        }
    }
}

/// `[coupling]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingSpec {
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    #[serde(default = "default_cd_tolerance")]
    pub cd_tolerance: f64,
    #[serde(default)]
    pub relaxation: RelaxationKind,
    #[serde(default = "default_initial_relaxation")]
    pub initial_relaxation: f64,
    #[serde(default = "default_diffusion_exponent")]
    pub diffusion_exponent: f64,
    /// Pseudo-time iterations of each flow solve after the first (warm starts);
    /// the first solve uses `[flow] max_iterations`.
    #[serde(default = "default_flow_iterations")]
    pub flow_iterations: usize,
    /// Inexact coupling: the flow solve of an iteration stops at this fraction of
    /// the previous iteration's displacement residual, at most 1e-4 and never less
    /// than a decade above `[flow] residual_drop` (then at `residual_drop`); the run
    /// converges only on a solve to `residual_drop` (0: every solve to it).
    /// The rule: [`crate::coupling::driver::flow_target`].
    #[serde(default = "default_flow_tolerance_ratio")]
    pub flow_tolerance_ratio: f64,
    #[serde(default = "default_max_map_distance")]
    pub max_map_distance: f64,
    /// Factor on the aerodynamic wall loads handed to the structure.
    #[serde(default = "default_load_scale")]
    pub load_scale: f64,
}

fn default_max_iterations() -> usize {
    12
}
fn default_tolerance() -> f64 {
    1e-4
}
fn default_cd_tolerance() -> f64 {
    1e-5
}
fn default_initial_relaxation() -> f64 {
    0.5
}
fn default_diffusion_exponent() -> f64 {
    1.5
}
fn default_flow_iterations() -> usize {
    400
}
fn default_flow_tolerance_ratio() -> f64 {
    0.01
}
fn default_max_map_distance() -> f64 {
    0.1
}
fn default_load_scale() -> f64 {
    1.0
}

impl Default for CouplingSpec {
    fn default() -> Self {
        Self {
            max_iterations: default_max_iterations(),
            tolerance: default_tolerance(),
            cd_tolerance: default_cd_tolerance(),
            relaxation: RelaxationKind::default(),
            initial_relaxation: default_initial_relaxation(),
            diffusion_exponent: default_diffusion_exponent(),
            flow_iterations: default_flow_iterations(),
            flow_tolerance_ratio: default_flow_tolerance_ratio(),
            max_map_distance: default_max_map_distance(),
            load_scale: default_load_scale(),
        }
    }
}

/// Range checks of `[coupling]`; errors name the key.
pub(super) fn validate_coupling(c: &CouplingSpec) -> Result<(), (String, String)> {
    let bad = |key: &str, msg: String| Err((format!("coupling.{key}"), msg));
    if c.max_iterations == 0 {
        return bad("max_iterations", "must be at least 1".into());
    }
    if c.flow_iterations == 0 {
        return bad("flow_iterations", "must be at least 1".into());
    }
    for (key, v) in [
        ("tolerance", c.tolerance),
        ("cd_tolerance", c.cd_tolerance),
        ("max_map_distance", c.max_map_distance),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(key, format!("must be a positive number (got {v})"));
        }
    }
    if !(c.load_scale.is_finite() && c.load_scale >= 0.0) {
        return bad(
            "load_scale",
            format!("must be a non-negative number (got {})", c.load_scale),
        );
    }
    if !(c.flow_tolerance_ratio.is_finite() && (0.0..1.0).contains(&c.flow_tolerance_ratio)) {
        return bad(
            "flow_tolerance_ratio",
            format!("must lie in [0, 1) (got {})", c.flow_tolerance_ratio),
        );
    }
    if !(c.initial_relaxation > 0.0 && c.initial_relaxation <= 1.0) {
        return bad(
            "initial_relaxation",
            format!("must lie in (0, 1] (got {})", c.initial_relaxation),
        );
    }
    if !(c.diffusion_exponent >= 0.0 && c.diffusion_exponent <= 5.0) {
        return bad(
            "diffusion_exponent",
            format!("must lie in [0, 5] (got {})", c.diffusion_exponent),
        );
    }
    Ok(())
}
