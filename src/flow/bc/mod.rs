//! Boundary conditions by patch, one file each, as ghost states: the boundary face
//! flux is F̂(U_b, U_ghost; n) with the scheme's own flux, n the unit normal out of
//! the domain. Which patch gets which condition is decided by the patch-role table
//! (`crate::problem::PatchTable`, from `[mesh.patches]`).

mod farfield;
mod no_slip_wall;
mod pressure_outlet;
mod slip_wall;
mod supersonic_inflow;
mod supersonic_outflow;
mod symmetry;

use serde::{Deserialize, Serialize};

use super::gas::{Gas, Prim};
use crate::Vec3;

/// The boundary condition of a patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryKind {
    /// All characteristics enter: the ghost is the free stream.
    SupersonicInflow,
    /// All characteristics leave: the ghost is the interior state.
    SupersonicOutflow,
    /// Characteristic far field (Riemann invariants), in- or outflow picked per face.
    Farfield,
    /// Inviscid wall: no normal velocity (mirror ghost).
    SlipWall,
    /// Symmetry plane (mirror ghost; identical to a slip wall for the Euler equations).
    Symmetry,
    /// Viscous wall: zero velocity (reversed-velocity ghost), adiabatic or isothermal.
    NoSlipWall,
    /// Subsonic outflow at the free-stream static pressure (interior ρ, u).
    PressureOutlet,
}

impl BoundaryKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::SupersonicInflow => "supersonic-inflow",
            Self::SupersonicOutflow => "supersonic-outflow",
            Self::Farfield => "farfield",
            Self::SlipWall => "slip-wall",
            Self::Symmetry => "symmetry",
            Self::NoSlipWall => "no-slip-wall",
            Self::PressureOutlet => "pressure-outlet",
        }
    }

    /// The ghost state for interior state `w`, unit outward normal `n`, free stream `inf`.
    #[inline]
    pub fn ghost(self, gas: &Gas, w: &Prim, n: &Vec3, inf: &Prim) -> Prim {
        match self {
            Self::SupersonicInflow => supersonic_inflow::ghost(inf),
            Self::SupersonicOutflow => supersonic_outflow::ghost(w),
            Self::Farfield => farfield::ghost(gas, w, n, inf),
            Self::SlipWall => slip_wall::ghost(w, n),
            Self::Symmetry => symmetry::ghost(w, n),
            Self::NoSlipWall => no_slip_wall::ghost(w),
            Self::PressureOutlet => pressure_outlet::ghost(gas, w, n, inf),
        }
    }

    /// Mirror conditions (slip wall, symmetry) and the no-slip wall (its reversed
    /// velocity ghost mirrors uₙ the same way and has zero mass flux): the inviscid
    /// face flux is a pure pressure p½ n.
    pub fn is_mirror(self) -> bool {
        matches!(self, Self::SlipWall | Self::Symmetry | Self::NoSlipWall)
    }
}

impl std::fmt::Display for BoundaryKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn farfield_picks_the_supersonic_cases() {
        let g = Gas::new(1.4, 287.05);
        let inf = Prim {
            rho: 1.225,
            vel: Vec3::new(1787.0, 0.0, 0.0),
            p: 101325.0,
        };
        let w = Prim {
            rho: 2.0,
            vel: Vec3::new(1500.0, 10.0, 0.0),
            p: 2.0e5,
        };
        // Inflow face (n = −x): free stream. Outflow face (n = +x): interior.
        assert_eq!(BoundaryKind::Farfield.ghost(&g, &w, &-Vec3::x(), &inf), inf);
        assert_eq!(BoundaryKind::Farfield.ghost(&g, &w, &Vec3::x(), &inf), w);
        // Uniform free stream on a tangential face stays the free stream.
        let t = BoundaryKind::Farfield.ghost(&g, &inf, &Vec3::y(), &inf);
        assert!((t.rho - inf.rho).abs() < 1e-12 && (t.p - inf.p).abs() < 1e-7);
        assert!((t.vel - inf.vel).norm() < 1e-9);
    }

    /// On a face tangential to the free stream (u∞·n = 0) the far-field ghost is
    /// continuous in the interior normal velocity: a step of 2 mm/s in uₙ (1 mm/s in
    /// u_b, across u_b = 0) moves it by O(step/(δ c_b)) ≈ 3e-4, where the upstream
    /// switch used to jump from the interior's entropy and tangential velocity to the
    /// free stream's (here a factor 2.9 in density and 287 m/s).
    #[test]
    fn farfield_is_continuous_across_a_tangential_face() {
        let g = Gas::new(1.4, 287.05);
        let inf = Prim {
            rho: 1.225,
            vel: Vec3::new(0.0, 0.0, 1787.0),
            p: 101325.0,
        };
        let n = Vec3::x();
        let ghost = |un: f64| {
            // A wake state: other entropy and tangential velocity than the free
            // stream, shifted so that u_b = (R⁺ + R⁻)/2 = un/2.
            let w = Prim {
                rho: 0.9,
                vel: Vec3::new(un, 0.0, 1500.0),
                p: 101325.0,
            };
            let k = 2.0 / g.gm1;
            let shift = -(k * g.sound_speed(&w) - k * g.sound_speed(&inf));
            let w = Prim {
                vel: Vec3::new(un + shift, 0.0, 1500.0),
                ..w
            };
            BoundaryKind::Farfield.ghost(&g, &w, &n, &inf)
        };
        let (a, b) = (ghost(-1e-3), ghost(1e-3));
        assert!((a.rho - b.rho).abs() < 1e-3 * a.rho, "{a:?} {b:?}");
        assert!((a.vel - b.vel).norm() < 1.0, "{a:?} {b:?}");
        // Away from u_b = 0 each side is its own upstream: the free stream's
        // tangential velocity on inflow, the interior's on outflow.
        assert!((ghost(-100.0).vel.z - 1787.0).abs() < 1e-6);
        assert!((ghost(100.0).vel.z - 1500.0).abs() < 1e-6);
    }
}
