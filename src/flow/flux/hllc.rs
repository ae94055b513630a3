//! HLLC flux (Toro, Spruce & Speares, Shock Waves 4 (1994) 25–34,
//! doi:10.1007/BF01414629), with Einfeldt's wave-speed estimates (as HLL's) and the
//! contact speed
//! S* = [p_R − p_L + ρ_L uₙL (S_L − uₙL) − ρ_R uₙR (S_R − uₙR)] / [ρ_L (S_L − uₙL) − ρ_R (S_R − uₙR)]
//! (Toro, Riemann Solvers, 3rd ed., Eqs. 10.37–10.39),
//! with anti-diffusion control at shocks, after HLLC-ADC (Simon & Mandal, J. Comput.
//! Phys. 378 (2019) 477–496): written as F_HLLC = F_HLL + A, the anti-diffusive part A
//! (HLLC's contact and shear resolution) is scaled by a weight f ∈ [0, 1] of a
//! multidimensional pressure sensor ([`antidiffusion_weight`], 1 away from shocks):
//! F = F_HLL + f A. Along a shock, A switched on by small perturbations undoes
//! HLL's damping and grows the carbuncle; plain HLLC limit-cycles on the rod even at
//! first order (docs/flow.md). Simon & Mandal scale A of the mass and normal
//! momentum only; on the rod that split (HLL mass with HLLC energy) drove the
//! first-order start to a negative pressure, while the convex blend of the two
//! positive fluxes converges, so all five components are scaled.

use super::hll::{einfeldt_speeds, hll_with_speeds, towards_hll};
use crate::flow::gas::{Cons, Gas, Prim};
use crate::Vec3;

/// HLLC flux per unit area; `n` is the unit normal from L to R; `weight` the
/// anti-diffusion weight f: F_HLL + f (F_HLLC − F_HLL) (1: plain HLLC, 0: HLL);
/// `smoothing` the width w of the smooth switches (0: exact). With w > 0 the wave
/// speeds are smooth ([`einfeldt_speeds`]), and so is the choice of the star state:
/// F = θ F*_L + (1 − θ) F*_R, θ = ½ (1 + S*/√(S*² + d²)), d = w (S_R − S_L)/2, where
/// the exact flux switches from F*_L to F*_R at S* = 0 (there the two are equal, by the
/// Rankine–Hugoniot condition across the contact, so F stays consistent).
#[inline]
pub fn hllc(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, weight: f64, smoothing: f64) -> Cons {
    let (unl, unr) = (l.vel.dot(n), r.vel.dot(n));
    let (s_l, s_r) = einfeldt_speeds(gas, l, r, n, smoothing);
    if s_l >= 0.0 {
        return gas.normal_flux(l, n);
    }
    if s_r <= 0.0 {
        return gas.normal_flux(r, n);
    }
    let ml = l.rho * (s_l - unl);
    let mr = r.rho * (s_r - unr);
    let s_star = (r.p - l.p + ml * unl - mr * unr) / (ml - mr);
    let f_hllc = if smoothing > 0.0 {
        let d = smoothing * 0.5 * (s_r - s_l);
        let theta = 0.5 * (1.0 + s_star / (s_star * s_star + d * d).sqrt());
        let (fl, fr) = (
            star_flux(gas, l, n, s_l, s_star),
            star_flux(gas, r, n, s_r, s_star),
        );
        std::array::from_fn(|k| theta * fl[k] + (1.0 - theta) * fr[k])
    } else if s_star >= 0.0 {
        star_flux(gas, l, n, s_l, s_star)
    } else {
        star_flux(gas, r, n, s_r, s_star)
    };
    towards_hll(f_hllc, weight, || hll_with_speeds(gas, l, r, n, s_l, s_r))
}

/// F*_K = F_K + S_K (U*_K − U_K) of the side K with state `w` and wave speed `s_k`.
#[inline]
fn star_flux(gas: &Gas, w: &Prim, n: &Vec3, s_k: f64, s_star: f64) -> Cons {
    let un_k = w.vel.dot(n);
    let f = gas.normal_flux(w, n);
    let u = gas.to_cons(w);
    // Star state U*_K = ρ_K (S_K − uₙK)/(S_K − S*) [1, u + (S* − uₙK) n, E_K/ρ_K + (S* − uₙK)(S* + p_K/(ρ_K (S_K − uₙK)))].
    let fac = w.rho * (s_k - un_k) / (s_k - s_star);
    let vel_star = w.vel + n * (s_star - un_k);
    let e_star = u[4] / w.rho + (s_star - un_k) * (s_star + w.p / (w.rho * (s_k - un_k)));
    let u_star = [
        fac,
        fac * vel_star.x,
        fac * vel_star.y,
        fac * vel_star.z,
        fac * e_star,
    ];
    std::array::from_fn(|k| f[k] + s_k * (u_star[k] - u[k]))
}
