//! `[solid]`: the TET10 finite-element model of the rod (`aerorod solid`).
//!
//! ```toml
//! [solid]
//! support = "inertia-relief"  # or "clamped-clamped", "free-clamped", "clamped-free"
//! modes = 6                   # elastic modes computed (0: none)
//! mesh = "coarse"             # built-in mesh preset: "coarse", "medium", "fine"
//! solver = "direct"           # "direct" (sparse Cholesky, default), "mixed" (CG on
//!                             #   a single-precision Cholesky factor: 0.7 the memory,
//!                             #   modes by LOBPCG on that factor, slower solves), "iterative"
//!                             #   (AMG-preconditioned CG, also in the Lanczos modes)
//!                             #   or "auto" (direct; mixed if direct would not fit in
//!                             #   memory, iterative if neither would)
//! # n_core = 4                # explicit counts override the preset: quads per core side
//! # n_radial = 1              #   (circumference 4 n_core), O-ring layers,
//! # n_axial = 20              #   element layers along x
//! spin_rate = 0.0             # rad/s; centrifugal load of a spin about the mass centre
//! spin_axis = [0.0, 1.0, 0.0] # spin axis direction (body axes)
//! ```

use serde::{Deserialize, Serialize};

use crate::mesh::RodSolidResolution;
use crate::solid::{Isotropic, SolidSupport, SolverKind};

use super::MaterialSpec;

/// `[solid]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolidSpec {
    /// Support of the rod; default `inertia-relief` (free–free, as ANSYS IRLF).
    #[serde(default)]
    pub support: SolidSupport,
    /// Number of elastic modes to compute (rigid modes of a free body are skipped).
    #[serde(default = "default_modes")]
    pub modes: usize,
    /// Built-in mesh preset: `coarse`, `medium` or `fine`.
    #[serde(default = "default_mesh")]
    pub mesh: String,
    /// Solver of the stiffness system and the modes: `direct` (default), `mixed`,
    /// `iterative` or `auto` (see src/solid/solver.rs and docs/scaling.md).
    #[serde(default)]
    pub solver: SolverKind,
    /// Quads along one side of the square core (overrides the preset).
    pub n_core: Option<usize>,
    /// O-ring layers between core and wall (overrides the preset).
    pub n_radial: Option<usize>,
    /// Element layers along x (overrides the preset).
    pub n_axial: Option<usize>,
    /// Spin rate about an axis through the centre of mass, rad/s (centrifugal load).
    #[serde(default)]
    pub spin_rate: f64,
    /// Direction of the spin axis (normalised on use).
    #[serde(default = "default_axis")]
    pub spin_axis: [f64; 3],
}

fn default_modes() -> usize {
    6
}
fn default_mesh() -> String {
    "coarse".into()
}
fn default_axis() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

impl Default for SolidSpec {
    fn default() -> Self {
        Self {
            support: SolidSupport::default(),
            modes: default_modes(),
            mesh: default_mesh(),
            solver: SolverKind::default(),
            n_core: None,
            n_radial: None,
            n_axial: None,
            spin_rate: 0.0,
            spin_axis: default_axis(),
        }
    }
}

impl SolidSpec {
    /// The mesh resolution: the preset with any explicit counts applied.
    pub fn resolution(&self) -> Option<RodSolidResolution> {
        let p = RodSolidResolution::preset(&self.mesh)?;
        Some(RodSolidResolution {
            n_core: self.n_core.unwrap_or(p.n_core),
            n_radial: self.n_radial.unwrap_or(p.n_radial),
            n_axial: self.n_axial.unwrap_or(p.n_axial),
        })
    }

    /// Spin vector ω (rad/s).
    pub fn spin(&self) -> crate::Vec3 {
        let a = crate::Vec3::from(self.spin_axis);
        if self.spin_rate == 0.0 || a.norm() == 0.0 {
            return crate::Vec3::zeros();
        }
        a.normalize() * self.spin_rate
    }
}

impl MaterialSpec {
    /// The solid model's material.
    pub fn isotropic(&self) -> Result<Isotropic, crate::solid::SolidError> {
        Isotropic::new(self.youngs_modulus, self.poisson_ratio, self.density)
    }
}

/// Range checks of `[solid]`; the failure names the key.
pub(super) fn validate_solid(s: &SolidSpec) -> Result<(), (String, String)> {
    if RodSolidResolution::preset(&s.mesh).is_none() {
        return Err((
            "solid.mesh".into(),
            format!(
                "unknown preset `{}` (use \"coarse\", \"medium\" or \"fine\")",
                s.mesh
            ),
        ));
    }
    for (key, v) in [
        ("solid.n_core", s.n_core),
        ("solid.n_radial", s.n_radial),
        ("solid.n_axial", s.n_axial),
    ] {
        if let Some(n) = v {
            if !(1..=2000).contains(&n) {
                return Err((key.into(), format!("must lie in 1..=2000 (got {n})")));
            }
        }
    }
    if s.modes > 100 {
        return Err((
            "solid.modes".into(),
            format!("must lie in 0..=100 (got {})", s.modes),
        ));
    }
    if !s.spin_rate.is_finite() {
        return Err((
            "solid.spin_rate".into(),
            format!("must be finite (got {})", s.spin_rate),
        ));
    }
    let a = s.spin_axis;
    if a.iter().any(|v| !v.is_finite()) || (s.spin_rate != 0.0 && a.iter().all(|v| *v == 0.0)) {
        return Err((
            "solid.spin_axis".into(),
            "must be a finite, non-zero direction".into(),
        ));
    }
    Ok(())
}
