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
/// anti-diffusion weight f: F_HLL + f (F_HLLC − F_HLL) (1: plain HLLC, 0: HLL).
#[inline]
pub fn hllc(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, weight: f64) -> Cons {
    let (unl, unr) = (l.vel.dot(n), r.vel.dot(n));
    let (s_l, s_r) = einfeldt_speeds(gas, l, r, n);
    if s_l >= 0.0 {
        return gas.normal_flux(l, n);
    }
    if s_r <= 0.0 {
        return gas.normal_flux(r, n);
    }
    let ml = l.rho * (s_l - unl);
    let mr = r.rho * (s_r - unr);
    let s_star = (r.p - l.p + ml * unl - mr * unr) / (ml - mr);
    let (w, s_k, un_k) = if s_star >= 0.0 {
        (l, s_l, unl)
    } else {
        (r, s_r, unr)
    };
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
    let f_hllc: Cons = std::array::from_fn(|k| f[k] + s_k * (u_star[k] - u[k]));
    towards_hll(f_hllc, weight, || hll_with_speeds(gas, l, r, n, s_l, s_r))
}
