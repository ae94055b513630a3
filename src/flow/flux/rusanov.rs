//! Rusanov (local Lax–Friedrichs) flux: F̂ = ½(F_L + F_R)·n − ½ λ (U_R − U_L),
//! λ = max(|uₙ| + c) over both sides (Rusanov, USSR Comput. Math. Math. Phys. 1 (1962)
//! 304–320). Positivity preserving for the Euler equations under a CFL condition.

use nalgebra::{SMatrix, SVector};

use crate::flow::gas::{Cons, Gas, Prim};
use crate::Vec3;

/// Rusanov flux per unit area; `n` is the unit normal from L to R.
#[inline]
pub fn rusanov(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3) -> Cons {
    let lam = gas.max_wave_speed(l, n).max(gas.max_wave_speed(r, n));
    let (fl, fr) = (gas.normal_flux(l, n), gas.normal_flux(r, n));
    let (ul, ur) = (gas.to_cons(l), gas.to_cons(r));
    std::array::from_fn(|k| 0.5 * (fl[k] + fr[k]) - 0.5 * lam * (ur[k] - ul[k]))
}

/// [∂F̂/∂U_L, ∂F̂/∂U_R] of the Rusanov flux, exact away from the switch s_L = s_R of
/// λ = max(s_L, s_R), s = |uₙ| + c:
/// ∂F̂/∂U_L = ½ A_n(U_L) + ½ λ I − ½ (U_R − U_L) ∂λ/∂U_L,
/// ∂F̂/∂U_R = ½ A_n(U_R) − ½ λ I − ½ (U_R − U_L) ∂λ/∂U_R,
/// ∂λ/∂U of the side that gives λ (at s_L = s_R the left one, as `f64::max` does).
pub fn rusanov_jacobians(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3) -> [SMatrix<f64, 5, 5>; 2] {
    let (sl, sr) = (gas.max_wave_speed(l, n), gas.max_wave_speed(r, n));
    let lam = sl.max(sr);
    let jump = SVector::<f64, 5>::from(gas.to_cons(r)) - SVector::<f64, 5>::from(gas.to_cons(l));
    let identity = SMatrix::<f64, 5, 5>::identity() * (0.5 * lam);
    let mut jl = gas.normal_flux_jacobian(l, n) * 0.5 + identity;
    let mut jr = gas.normal_flux_jacobian(r, n) * 0.5 - identity;
    if sl >= sr {
        jl -= jump * gas.max_wave_speed_gradient(l, n).transpose() * 0.5;
    } else {
        jr -= jump * gas.max_wave_speed_gradient(r, n).transpose() * 0.5;
    }
    [jl, jr]
}
