//! HLL flux (Harten, Lax & van Leer, SIAM Rev. 25 (1983) 35–61) with Einfeldt's
//! (Roe-averaged) wave-speed estimates, and the anti-diffusion control that blends a
//! less dissipative flux towards it at shocks (after HLLC-ADC, Simon & Mandal,
//! J. Comput. Phys. 378 (2019) 477–496).
//!
//! F_HLL = [S_R F_L − S_L F_R + S_L S_R (U_R − U_L)] / (S_R − S_L) for S_L < 0 < S_R,
//! the upwind exact flux otherwise; S_L = min(uₙL − c_L, ũₙ − c̃),
//! S_R = max(uₙR + c_R, ũₙ + c̃) (Toro, Riemann Solvers, 3rd ed., Eqs. 10.21, 10.52).
//! Written with S_L⁻ = min(S_L, 0) and S_R⁺ = max(S_R, 0) (Einfeldt, Munz, Roe &
//! Sjögreen, J. Comput. Phys. 92 (1991) 273–295) the upwind cases are the same
//! formula; `[flow] wave_speed_smoothing` makes those minima and maxima smooth.

use crate::flow::gas::{Cons, Gas, Prim};
use crate::Vec3;

/// f = ω³ from the multidimensional pressure sensor ω = min p_min/p_max over the
/// faces of both cells of a face (ω = 1 in uniform flow; across the rod's Mach 5.25
/// bow shock ω ≈ 0.03 … 0.3, so f ≈ 3·10⁻⁵ … 3·10⁻²: HLL there).
#[inline]
pub fn antidiffusion_weight(omega: f64) -> f64 {
    omega.clamp(0.0, 1.0).powi(3)
}

/// The smooth minimum ½ (a + b − √((a − b)² + d²)) of width d: at most d/2 below
/// min(a, b), equal to it far from a = b, and infinitely differentiable for d > 0.
#[inline]
fn smooth_min(a: f64, b: f64, d: f64) -> f64 {
    0.5 * (a + b - ((a - b) * (a - b) + d * d).sqrt())
}

/// Einfeldt's wave-speed estimates (S_L, S_R) for the face with unit normal `n`.
/// With `smoothing` = w > 0 the choices between the two estimates and the clips
/// S_L⁻ = min(S_L, 0), S_R⁺ = max(S_R, 0) are [`smooth_min`]s of width w c̃, so
/// S_L < 0 < S_R always (the upwind cases are the formula's limit) and the flux has
/// no switch where a wave speed or the two estimates cross; w = 0: the exact ones.
#[inline]
pub(super) fn einfeldt_speeds(
    gas: &Gas,
    l: &Prim,
    r: &Prim,
    n: &Vec3,
    smoothing: f64,
) -> (f64, f64) {
    let (cl, cr) = (gas.sound_speed(l), gas.sound_speed(r));
    let (hl, hr) = (gas.total_enthalpy(l), gas.total_enthalpy(r));
    let (sl, sr) = (l.rho.sqrt(), r.rho.sqrt());
    let wgt = 1.0 / (sl + sr);
    let vel = (l.vel * sl + r.vel * sr) * wgt;
    let h = (hl * sl + hr * sr) * wgt;
    let c = (gas.gm1 * (h - 0.5 * vel.norm_squared()))
        .max(1e-300)
        .sqrt();
    let un = vel.dot(n);
    let (left, right) = (l.vel.dot(n) - cl, r.vel.dot(n) + cr);
    if smoothing > 0.0 {
        let d = smoothing * c;
        let smooth_max = |a: f64, b: f64| -smooth_min(-a, -b, d);
        return (
            smooth_min(smooth_min(left, un - c, d), 0.0, d),
            smooth_max(smooth_max(right, un + c), 0.0),
        );
    }
    (left.min(un - c), right.max(un + c))
}

/// HLL flux per unit area; `n` is the unit normal from L to R, `smoothing` the
/// width of the smooth wave-speed switches ([`einfeldt_speeds`]; 0: exact).
#[inline]
pub fn hll(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, smoothing: f64) -> Cons {
    let (s_l, s_r) = einfeldt_speeds(gas, l, r, n, smoothing);
    hll_with_speeds(gas, l, r, n, s_l, s_r)
}

/// HLL flux per unit area for wave speeds `s_l`, `s_r` already estimated.
#[inline]
pub(super) fn hll_with_speeds(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, s_l: f64, s_r: f64) -> Cons {
    if s_l >= 0.0 {
        return gas.normal_flux(l, n);
    }
    if s_r <= 0.0 {
        return gas.normal_flux(r, n);
    }
    let (fl, fr) = (gas.normal_flux(l, n), gas.normal_flux(r, n));
    let (ul, ur) = (gas.to_cons(l), gas.to_cons(r));
    let inv = 1.0 / (s_r - s_l);
    std::array::from_fn(|k| (s_r * fl[k] - s_l * fr[k] + s_l * s_r * (ur[k] - ul[k])) * inv)
}

/// F_HLL + f (F − F_HLL): the flux `full` with its anti-diffusive part F − F_HLL
/// scaled by the weight f ∈ [0, 1]; `f_hll` is evaluated only when f < 1.
#[inline]
pub fn towards_hll(full: Cons, weight: f64, f_hll: impl FnOnce() -> Cons) -> Cons {
    if weight >= 1.0 {
        return full;
    }
    let f_hll = f_hll();
    std::array::from_fn(|k| f_hll[k] + weight * (full[k] - f_hll[k]))
}
