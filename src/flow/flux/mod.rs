//! Numerical inviscid fluxes, one file each, chosen by `[flow] flux`.
//!
//! Every flux takes the left (owner-side) and right primitive states and a
//! **unit** face normal pointing from left to right, and returns the flux per unit
//! area F̂(U_L, U_R; n). The schemes are written in terms of the normal velocity
//! uₙ = u·n and the full velocity vector, which is the same as rotating to the
//! face frame, solving the 1-D problem and rotating back.

mod ausm_plus_up;
mod hll;
mod hllc;
mod rusanov;
mod slau2;

pub use ausm_plus_up::ausm_plus_up;
pub use hll::{antidiffusion_weight, hll, hll_jacobians, towards_hll};
pub use hllc::hllc;
pub use rusanov::{rusanov, rusanov_jacobians};
pub use slau2::slau2;

use serde::{Deserialize, Serialize};

use super::gas::{Cons, Gas, Prim};
use super::jacobian::Block;
use crate::Vec3;

/// The flux scheme (`[flow] flux`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum FluxScheme {
    /// AUSM+-up (Liou, JCP 214 (2006) 137–170), blended towards HLL where the pressure
    /// sensor sees a shock (the control of `Hllc`): plain, its first-order stagnation
    /// pressure on the rod was 3–5 % above pitot; controlled, within 0–3 %, and its
    /// first-order solve converges in half the iterations. At second order it converges
    /// the coarse rod, and with the HLL share (`hll_share`) and a Rusanov start
    /// (`start_flux`) the medium rod and the cylinder slab, not the fine rod
    /// (docs/flow.md).
    #[serde(rename = "ausm+up")]
    AusmPlusUp,
    /// HLL with Einfeldt's wave speeds (HLLE; Einfeldt, SIAM J. Numer. Anal. 25
    /// (1988) 294–318): positivity preserving and carbuncle-free, less dissipative
    /// than Rusanov (two signal speeds instead of one). With a Rusanov start and
    /// the differentiable van Albada limiter it converges at second order on every
    /// rod preset (docs/flow.md, *HLL on every grid*).
    #[serde(rename = "hll")]
    Hll,
    /// HLLC (Toro, Spruce & Speares, Shock Waves 4 (1994) 25–34), blended towards HLL
    /// where the pressure sensor sees a shock (anti-diffusion control): plain HLLC
    /// limit-cycles at the rod's bow shock even at first order; controlled, it
    /// converges at second order on the coarse rod, with the HLL share on the medium
    /// rod and the slab, not on the fine rod (docs/flow.md).
    #[serde(rename = "hllc")]
    Hllc,
    /// Rusanov / local Lax–Friedrichs: most dissipative, positivity preserving,
    /// carbuncle-free. The default: the only flux here that converges at second order
    /// on the paper's Mach 5.25 bow shock on every rod preset (see `Slau2`).
    #[default]
    #[serde(rename = "rusanov")]
    Rusanov,
    /// SLAU2 (Kitamura & Shima, JCP 245 (2013) 62–83): AUSM family, carbuncle-free at
    /// strong bow shocks, no tunable constants. With Newton and its default van
    /// Albada limiter and its blended preconditioner it converges the coarse rod to
    /// 1e-10 in 77 iterations and the medium rod to 1e-8 in 107 (docs/flow.md).
    #[serde(rename = "slau2")]
    Slau2,
}

impl FluxScheme {
    pub const ALL: [FluxScheme; 5] = [
        Self::AusmPlusUp,
        Self::Hll,
        Self::Hllc,
        Self::Rusanov,
        Self::Slau2,
    ];

    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::AusmPlusUp => "ausm+up",
            Self::Hll => "hll",
            Self::Hllc => "hllc",
            Self::Rusanov => "rusanov",
            Self::Slau2 => "slau2",
        }
    }

    /// F̂(U_L, U_R; n) per unit area; `n` is a unit normal from L to R, `k` the
    /// constants of every face, `omega` the face's pressure sensor ω ∈ (0, 1]
    /// ([`crate::flow::shock_sensor`]; the anti-diffusion control of HLLC and
    /// AUSM+-up, 1: no shock).
    #[inline]
    pub fn flux(
        self,
        gas: &Gas,
        l: &Prim,
        r: &Prim,
        n: &Vec3,
        k: FluxConstants,
        omega: f64,
    ) -> Cons {
        let smoothing = k.wave_speed_smoothing;
        match self {
            Self::AusmPlusUp => {
                let full = ausm_plus_up(gas, l, r, n, k.mach_inf);
                towards_hll(full, antidiffusion_weight(omega), || {
                    hll(gas, l, r, n, smoothing)
                })
            }
            Self::Hll => hll(gas, l, r, n, smoothing),
            Self::Hllc => hllc(gas, l, r, n, antidiffusion_weight(omega), smoothing),
            Self::Rusanov => rusanov(gas, l, r, n),
            Self::Slau2 => slau2(gas, l, r, n),
        }
    }

    /// [∂F̂/∂U_L, ∂F̂/∂U_R] where they are known exactly (Rusanov, HLL); None: the
    /// Jacobian takes differences of [`Self::flux`].
    pub fn exact_jacobians(
        self,
        gas: &Gas,
        (l, r): (&Prim, &Prim),
        n: &Vec3,
        k: FluxConstants,
    ) -> Option<[Block; 2]> {
        match self {
            Self::Hll => Some(hll_jacobians(gas, l, r, n, k.wave_speed_smoothing)),
            Self::Rusanov => Some(rusanov_jacobians(gas, l, r, n)),
            Self::AusmPlusUp | Self::Hllc | Self::Slau2 => None,
        }
    }

    /// Whether [`Self::exact_jacobians`] knows the flux's Jacobians.
    pub fn has_exact_jacobians(self) -> bool {
        matches!(self, Self::Hll | Self::Rusanov)
    }

    /// Whether the flux reads the shock sensor ω (else it need not be computed).
    pub fn uses_shock_sensor(self) -> bool {
        matches!(self, Self::Hllc | Self::AusmPlusUp)
    }

    /// Whether the flux has HLL wave speeds, which `wave_speed_smoothing` smooths.
    pub fn uses_wave_speeds(self) -> bool {
        matches!(self, Self::Hll | Self::Hllc | Self::AusmPlusUp)
    }

    /// λ of a mirror face (wall, symmetry) in units of (|u| + c)|S|, for the implicit
    /// diagonal. Its flux p½(U_i) n depends on the owner alone; for AUSM+-up
    /// ∂p½/∂(ρuₙ) ≈ 2.1 c (P±₍₅₎ and the p_u term expanded at M → 0 with the mirror
    /// ghost), four times the ½ c an interior face puts on the LU-SGS diagonal, and
    /// LU-SGS diverges at walls without it; λ = 4 (|u| + c) bounds it. The others keep
    /// the interior value: a larger one only slowed them (SLAU2 on the coarse paper rod,
    /// second order, residual after 500 LU-SGS steps: 5.9e-6 with 1, 4.0e-5 with 2,
    /// 8.6e-4 with 4).
    pub fn mirror_stiffness(self) -> f64 {
        match self {
            Self::AusmPlusUp => 4.0,
            Self::Hll | Self::Hllc | Self::Rusanov | Self::Slau2 => 1.0,
        }
    }
}

/// The constants of a flux evaluation, the same on every face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluxConstants {
    /// The free-stream Mach number (AUSM+-up's low-speed cut-off M_∞).
    pub mach_inf: f64,
    /// `[flow] wave_speed_smoothing`: the width, in units of the Roe-averaged sound
    /// speed, of the smooth switches of the HLL wave speeds (HLL, HLLC, and the HLL
    /// part of AUSM+-up) and of HLLC's star state (0: the exact switches; [`hllc`]).
    pub wave_speed_smoothing: f64,
}

impl FluxConstants {
    /// The exact switches at free-stream Mach number `mach_inf`.
    pub fn exact(mach_inf: f64) -> Self {
        Self {
            mach_inf,
            wave_speed_smoothing: 0.0,
        }
    }
}

impl std::fmt::Display for FluxScheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gas() -> Gas {
        Gas::new(1.4, 287.05)
    }

    fn state(rho: f64, u: [f64; 3], p: f64) -> Prim {
        Prim {
            rho,
            vel: Vec3::new(u[0], u[1], u[2]),
            p,
        }
    }

    fn close(a: &Cons, b: &Cons, tol: f64) -> bool {
        let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol * scale)
    }

    fn normals() -> Vec<Vec3> {
        vec![
            Vec3::x(),
            Vec3::new(0.3, -0.5, 0.8).normalize(),
            Vec3::new(-0.9, 0.1, 0.2).normalize(),
        ]
    }

    /// Every flux, and the controlled ones also with their anti-diffusion partly and
    /// fully off and with smooth wave-speed switches: (flux, ω, smoothing).
    fn schemes() -> Vec<(FluxScheme, f64, f64)> {
        let mut v: Vec<_> = FluxScheme::ALL.iter().map(|&s| (s, 1.0, 0.0)).collect();
        for s in FluxScheme::ALL {
            if s.uses_wave_speeds() {
                v.push((s, 1.0, 0.1));
            }
            if s.uses_shock_sensor() {
                v.extend([(s, 0.6, 0.0), (s, 0.0, 0.0), (s, 0.6, 0.1)]);
            }
        }
        v
    }

    fn at_mach(mach_inf: f64, smoothing: f64) -> FluxConstants {
        FluxConstants {
            mach_inf,
            wave_speed_smoothing: smoothing,
        }
    }

    fn states() -> Vec<Prim> {
        vec![
            state(1.225, [1787.6, 0.0, 0.0], 101325.0),   // M 5.25
            state(0.8, [120.0, -40.0, 30.0], 6.0e4),      // subsonic
            state(5.0, [-5.0, 2.0, 1.0], 2.0e6),          // near rest, high p
            state(0.01, [-2500.0, 300.0, -100.0], 500.0), // hypersonic, thin
        ]
    }

    /// The exact Jacobians of every flux that has them against central differences
    /// of the flux itself, steps h_k = 10⁻⁶ of each conservative scale: the flux
    /// change over a step, J e_k h_k, to 10⁻¹² of the flux's size per component
    /// (truncation ≈ 10⁻¹², round-off ≈ 10⁻¹⁶ of it), 10⁻¹⁰ with smooth wave speeds,
    /// whose curvature grows as 1/(w c̃) (measured below 10⁻¹¹ at w = 0.1). Faces
    /// subsonic, supersonic either way (λ from the left, then from the right side;
    /// for HLL both upwind cases) and in reversed flow, on an oblique normal.
    #[test]
    fn exact_jacobians_match_central_differences() {
        let gas = gas();
        let n = Vec3::new(0.48, -0.6, 0.64);
        let slow = state(1.2, [100.0, 20.0, -5.0], 1.0e5);
        let fast = state(0.3, [1500.0, -200.0, 50.0], 2.0e4);
        let dense = state(2.5, [300.0, 100.0, -80.0], 6.0e5);
        let cases = [
            (slow, state(1.1, [90.0, 30.0, 10.0], 0.9e5)),
            (fast, dense),
            (dense, fast),
            (state(1.0, [-400.0, 250.0, -300.0], 1.0e5), slow),
            (fast, state(0.35, [1400.0, -150.0, 80.0], 2.5e4)),
            (
                state(0.35, [-1400.0, 150.0, -80.0], 2.5e4),
                state(0.3, [-1500.0, 200.0, -50.0], 2.0e4),
            ),
        ];
        let schemes = [
            (FluxScheme::Rusanov, 0.0),
            (FluxScheme::Hll, 0.0),
            (FluxScheme::Hll, 0.1),
        ];
        for (scheme, smoothing) in schemes {
            let k = at_mach(5.0, smoothing);
            let tol = if smoothing > 0.0 { 1e-10 } else { 1e-12 };
            for (l, r) in cases {
                let exact = scheme.exact_jacobians(&gas, (&l, &r), &n, k).unwrap();
                let (ul, ur) = (gas.to_cons(&l), gas.to_cons(&r));
                let (fl, fr) = (gas.normal_flux(&l, &n), gas.normal_flux(&r, &n));
                let lam = gas.max_wave_speed(&l, &n).max(gas.max_wave_speed(&r, &n));
                let size: [f64; 5] = std::array::from_fn(|i| {
                    fl[i].abs() + fr[i].abs() + lam * (ul[i].abs() + ur[i].abs())
                });
                for (side, jac) in exact.iter().enumerate() {
                    let u0 = if side == 0 { ul } else { ur };
                    let speed = 400.0 * u0[0];
                    let scale = [u0[0], speed, speed, speed, u0[4]];
                    for j in 0..5 {
                        let h = 1e-6 * scale[j];
                        let flux_at = |dh: f64| {
                            let mut u = u0;
                            u[j] += dh;
                            let w = gas.to_prim(&u);
                            let (a, b) = if side == 0 { (w, r) } else { (l, w) };
                            scheme.flux(&gas, &a, &b, &n, k, 1.0)
                        };
                        let (fp, fm) = (flux_at(h), flux_at(-h));
                        for i in 0..5 {
                            let change = 0.5 * (fp[i] - fm[i]);
                            assert!(
                                (jac[(i, j)] * h - change).abs() <= tol * size[i],
                                "{scheme} (w {smoothing}), side {side}, dF{i}/dU{j}: exact {} against {}",
                                jac[(i, j)],
                                change / h
                            );
                        }
                    }
                }
            }
        }
    }

    /// Consistency F̂(u, u; n) = F(u)·n: exact for any consistent flux, so the
    /// tolerance is round-off (1e-12 relative to the largest component).
    #[test]
    fn consistency_with_the_exact_flux() {
        let g = gas();
        for (s, omega, sm) in schemes() {
            for w in states() {
                for n in normals() {
                    let f = s.flux(&g, &w, &w, &n, at_mach(5.25, sm), omega);
                    assert!(
                        close(&f, &g.normal_flux(&w, &n), 1e-12),
                        "{s} (ω {omega}, smoothing {sm}): F(u,u) != F(u).n for {w:?}, n = {n:?}"
                    );
                }
            }
        }
    }

    /// Supersonic upwinding: if both states move along n faster than sound, the
    /// flux is the left state's exact flux (and the right's if both move against n).
    #[test]
    fn supersonic_upwinding() {
        let g = gas();
        let n = Vec3::new(0.6, 0.8, 0.0);
        let l = state(1.2, [1200.0, 1600.0, 30.0], 9.0e4); // uₙ = 2000, c ≈ 324
        let r = state(0.9, [900.0, 1200.0, -10.0], 7.0e4); // uₙ = 1500, c ≈ 330
                                                           // SLAU2's mass flux is not exactly upwind here: with g = 0 it is the
                                                           // density-weighted ρ_L (ρ_L uₙL + ρ_R uₙR)/(ρ_L + ρ_R) (Kitamura & Shima 2013, Eq. 2b).
        for s in [FluxScheme::AusmPlusUp, FluxScheme::Hll, FluxScheme::Hllc] {
            assert!(
                close(
                    &s.flux(&g, &l, &r, &n, FluxConstants::exact(5.0), 1.0),
                    &g.normal_flux(&l, &n),
                    1e-12
                ),
                "{s}: not upwind (left)"
            );
            let (lm, rm) = (l.mirrored(&n), r.mirrored(&n));
            assert!(
                close(
                    &s.flux(&g, &rm, &lm, &n, FluxConstants::exact(5.0), 1.0),
                    &g.normal_flux(&lm, &n),
                    1e-12
                ),
                "{s}: not upwind (right)"
            );
        }
        // Rusanov is not upwind; it must still lie between the two exact fluxes'
        // mass fluxes up to its dissipation, and be exactly upwind only when the
        // states coincide (checked by consistency). Here check its dissipation sign:
        // mass flux = mean − ½ λ (ρ_R − ρ_L) with ρ_R < ρ_L adds mass flux.
        let f = FluxScheme::Rusanov.flux(&g, &l, &r, &n, FluxConstants::exact(5.0), 1.0);
        let mean = 0.5 * (g.normal_flux(&l, &n)[0] + g.normal_flux(&r, &n)[0]);
        assert!(f[0] > mean);
    }

    /// Reflection symmetry: swapping L and R and reversing n gives −F̂, and mirroring
    /// both states in a plane mirrors the flux.
    #[test]
    fn symmetry_under_reflection() {
        let g = gas();
        let st = states();
        for (s, omega, sm) in schemes() {
            for n in normals() {
                for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 0), (1, 3)] {
                    let (l, r) = (st[a], st[b]);
                    let f = s.flux(&g, &l, &r, &n, at_mach(5.25, sm), omega);
                    let back = s.flux(&g, &r, &l, &(-n), at_mach(5.25, sm), omega);
                    let neg: Cons = std::array::from_fn(|k| -back[k]);
                    assert!(close(&f, &neg, 1e-12), "{s}: F(L,R,n) != -F(R,L,-n)");
                    // Mirror in the plane with unit normal m (m ⟂ nothing special).
                    let m = Vec3::new(0.2, 0.9, -0.4).normalize();
                    let fm = s.flux(
                        &g,
                        &l.mirrored(&m),
                        &r.mirrored(&m),
                        &(n - m * (2.0 * n.dot(&m))),
                        at_mach(5.25, sm),
                        omega,
                    );
                    let mom = Vec3::new(f[1], f[2], f[3]);
                    let mom_m = mom - m * (2.0 * mom.dot(&m));
                    let expect = [f[0], mom_m.x, mom_m.y, mom_m.z, f[4]];
                    assert!(close(&fm, &expect, 1e-12), "{s}: not mirror symmetric");
                }
            }
        }
    }

    /// A wall (mirror ghost) carries no mass or energy, only pressure along n.
    #[test]
    fn mirror_state_gives_no_mass_flux() {
        let g = gas();
        let n = Vec3::new(0.0, 0.6, 0.8);
        let w = state(1.1, [300.0, 200.0, -150.0], 8.0e4);
        for (s, omega, sm) in schemes() {
            let f = s.flux(&g, &w, &w.mirrored(&n), &n, at_mach(3.0, sm), omega);
            let scale = g.normal_flux(&w, &n)[1].abs().max(w.p);
            assert!(f[0].abs() < 1e-12 * w.rho * 300.0, "{s}: mass {}", f[0]);
            assert!(f[4].abs() < 1e-12 * scale * 300.0, "{s}: energy {}", f[4]);
            let mom = Vec3::new(f[1], f[2], f[3]);
            assert!(
                (mom - n * mom.dot(&n)).norm() < 1e-12 * scale,
                "{s}: tangential"
            );
            assert!(mom.dot(&n) > 0.0);
        }
    }

    /// `wave_speed_smoothing` removes the kink where the left wave speed crosses 0
    /// (a sonic point: there the exact HLL and HLLC switch to the upwind flux F_L).
    /// Both states get a common normal velocity t, so only that switch moves with t
    /// (the choice between Einfeldt's two estimates does not), and the second
    /// difference at the switch t₀ is h × the jump of dF/dt for the exact flux but
    /// O(h²) for the smooth one: with h = 10⁻³ c it must drop below a tenth.
    #[test]
    fn smooth_wave_speeds_remove_the_sonic_kink() {
        let g = gas();
        let n = Vec3::x();
        let (l0, r0) = (
            state(1.0, [0.0, 20.0, 0.0], 1.0e5),
            state(0.6, [-150.0, 0.0, 10.0], 0.5e5),
        );
        let shifted = |p: &Prim, t: f64| Prim {
            vel: p.vel + n * t,
            ..*p
        };
        let t0 = -hll::einfeldt_speeds(&g, &l0, &r0, &n, 0.0).0;
        let h = 1e-3 * g.sound_speed(&l0);
        for omega in [0.0, 1.0] {
            let second_difference = |smoothing: f64| {
                let f = |t: f64| {
                    let k = at_mach(5.25, smoothing);
                    FluxScheme::Hllc.flux(&g, &shifted(&l0, t), &shifted(&r0, t), &n, k, omega)
                };
                let (a, b, c) = (f(t0 - h), f(t0), f(t0 + h));
                (0..5)
                    .map(|k| (a[k] - 2.0 * b[k] + c[k]).abs())
                    .fold(0.0, f64::max)
            };
            let (exact, smooth) = (second_difference(0.0), second_difference(0.1));
            assert!(
                exact > 1e-3 * h * 1.0e5,
                "ω {omega}: no kink to remove ({exact:e})"
            );
            assert!(
                smooth < 0.1 * exact,
                "ω {omega}: {smooth:e} against {exact:e}"
            );
        }
    }

    /// At a full shock (ω → 0) the controlled HLLC and AUSM+-up are the HLL flux of
    /// Harten, Lax & van Leer (SIAM Rev. 25 (1983) 35–61) with Einfeldt's wave speeds,
    /// written out here on its own, which `hll` is whatever ω; in between each is
    /// the convex blend f F + (1 − f) F_HLL.
    #[test]
    fn controlled_fluxes_are_hll_at_a_shock_and_blend_between() {
        let g = gas();
        let (l, r) = (
            state(1.225, [1787.6, 30.0, 0.0], 101325.0),
            state(6.0, [300.0, 20.0, -5.0], 3.3e6),
        );
        let n = Vec3::new(0.8, 0.6, 0.0);
        let hll = {
            let (cl, cr) = (g.sound_speed(&l), g.sound_speed(&r));
            let (a, b) = (l.rho.sqrt(), r.rho.sqrt());
            let u = (l.vel * a + r.vel * b) / (a + b);
            let h = (g.total_enthalpy(&l) * a + g.total_enthalpy(&r) * b) / (a + b);
            let c = (0.4 * (h - 0.5 * u.norm_squared())).sqrt();
            let sl = (l.vel.dot(&n) - cl).min(u.dot(&n) - c);
            let sr = (r.vel.dot(&n) + cr).max(u.dot(&n) + c);
            let (fl, fr) = (g.normal_flux(&l, &n), g.normal_flux(&r, &n));
            let (ul, ur) = (g.to_cons(&l), g.to_cons(&r));
            let f: Cons = std::array::from_fn(|k| {
                (sr * fl[k] - sl * fr[k] + sl * sr * (ur[k] - ul[k])) / (sr - sl)
            });
            f
        };
        let controlled: Vec<_> = FluxScheme::ALL
            .into_iter()
            .filter(|s| s.uses_shock_sensor())
            .collect();
        assert_eq!(controlled, [FluxScheme::AusmPlusUp, FluxScheme::Hllc]);
        for omega in [0.0, 1.0] {
            let plain = FluxScheme::Hll.flux(&g, &l, &r, &n, FluxConstants::exact(5.25), omega);
            assert!(close(&plain, &hll, 1e-12), "hll: {plain:?} != {hll:?}");
        }
        for s in controlled {
            let at = |omega: f64| s.flux(&g, &l, &r, &n, FluxConstants::exact(5.25), omega);
            assert!(
                close(&at(0.0), &hll, 1e-12),
                "{s}: {:?} != {hll:?}",
                at(0.0)
            );
            let (full, w) = (at(1.0), antidiffusion_weight(0.7));
            let blend: Cons = std::array::from_fn(|k| w * full[k] + (1.0 - w) * hll[k]);
            assert!(close(&at(0.7), &blend, 1e-12), "{s}: not the blend");
            assert!((w - 0.343).abs() < 1e-12);
        }
    }
}
