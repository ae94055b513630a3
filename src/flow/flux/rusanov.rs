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

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(rho: f64, u: [f64; 3], p: f64) -> Prim {
        Prim {
            rho,
            vel: Vec3::from(u),
            p,
        }
    }

    /// The exact Jacobians against central differences of the flux itself, steps
    /// h_k = 10⁻⁶ of each conservative scale: the flux change over a step, J e_k h_k,
    /// to 10⁻¹² of the flux's size per component (truncation ≈ 10⁻¹², round-off
    /// ≈ 10⁻¹⁶ of it). Faces subsonic, supersonic either way (λ from the left, then
    /// from the right side) and in reversed flow.
    #[test]
    fn rusanov_jacobians_match_central_differences() {
        let gas = Gas::new(1.4, 287.05);
        let n = Vec3::new(0.48, -0.6, 0.64);
        let slow = prim(1.2, [100.0, 20.0, -5.0], 1.0e5);
        let fast = prim(0.3, [1500.0, -200.0, 50.0], 2.0e4);
        let dense = prim(2.5, [300.0, 100.0, -80.0], 6.0e5);
        let cases = [
            (slow, prim(1.1, [90.0, 30.0, 10.0], 0.9e5)),
            (fast, dense),
            (dense, fast),
            (prim(1.0, [-400.0, 250.0, -300.0], 1.0e5), slow),
        ];
        for (l, r) in cases {
            let lam = gas.max_wave_speed(&l, &n).max(gas.max_wave_speed(&r, &n));
            let (ul, ur) = (gas.to_cons(&l), gas.to_cons(&r));
            let (fl, fr) = (gas.normal_flux(&l, &n), gas.normal_flux(&r, &n));
            let size: [f64; 5] = std::array::from_fn(|i| {
                fl[i].abs() + fr[i].abs() + lam * (ul[i].abs() + ur[i].abs())
            });
            let exact = rusanov_jacobians(&gas, &l, &r, &n);
            for (side, jac) in exact.iter().enumerate() {
                let u0 = if side == 0 { ul } else { ur };
                let speed = 400.0 * u0[0];
                let scale = [u0[0], speed, speed, speed, u0[4]];
                for k in 0..5 {
                    let h = 1e-6 * scale[k];
                    let flux_at = |dh: f64| {
                        let mut u = u0;
                        u[k] += dh;
                        let w = gas.to_prim(&u);
                        if side == 0 {
                            rusanov(&gas, &w, &r, &n)
                        } else {
                            rusanov(&gas, &l, &w, &n)
                        }
                    };
                    let (fp, fm) = (flux_at(h), flux_at(-h));
                    for i in 0..5 {
                        let change = 0.5 * (fp[i] - fm[i]);
                        assert!(
                            (jac[(i, k)] * h - change).abs() <= 1e-12 * size[i],
                            "side {side}, dF{i}/dU{k}: exact {} against {}",
                            jac[(i, k)],
                            change / h
                        );
                    }
                }
            }
        }
    }
}
