//! Calorically perfect gas: conservative ↔ primitive conversions, wave speeds and
//! the exact Euler flux projected on a face normal. Pure functions, SI units.
//!
//! Conservative state U = (ρ, ρu, ρv, ρw, ρE) with E = e + |u|²/2, e = p/((γ−1)ρ).

use nalgebra::{SMatrix, SVector};

use crate::Vec3;

/// Conservative variables (ρ kg/m³, ρu kg/(m² s) ×3, ρE J/m³).
pub type Cons = [f64; 5];

/// Primitive variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prim {
    /// ρ, kg/m³.
    pub rho: f64,
    /// u, m/s.
    pub vel: Vec3,
    /// p, Pa.
    pub p: f64,
}

/// Calorically perfect gas with cached derived constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    /// γ.
    pub gamma: f64,
    /// Specific gas constant R, J/(kg K).
    pub r: f64,
    /// γ − 1.
    pub gm1: f64,
}

impl Gas {
    pub fn new(gamma: f64, r: f64) -> Self {
        Self {
            gamma,
            r,
            gm1: gamma - 1.0,
        }
    }

    /// U from primitives: ρE = p/(γ−1) + ρ|u|²/2.
    #[inline]
    pub fn to_cons(&self, w: &Prim) -> Cons {
        let m = w.vel * w.rho;
        [
            w.rho,
            m.x,
            m.y,
            m.z,
            w.p / self.gm1 + 0.5 * w.rho * w.vel.norm_squared(),
        ]
    }

    /// Primitives from U: p = (γ−1)(ρE − |ρu|²/(2ρ)). No positivity check (see
    /// [`Prim::is_physical`]).
    #[inline]
    pub fn to_prim(&self, u: &Cons) -> Prim {
        let rho = u[0];
        let vel = Vec3::new(u[1], u[2], u[3]) / rho;
        let p = self.gm1 * (u[4] - 0.5 * rho * vel.norm_squared());
        Prim { rho, vel, p }
    }

    /// Speed of sound c = √(γ p / ρ), m/s.
    #[inline]
    pub fn sound_speed(&self, w: &Prim) -> f64 {
        (self.gamma * w.p / w.rho).sqrt()
    }

    /// T = p / (ρ R), K.
    #[inline]
    pub fn temperature(&self, w: &Prim) -> f64 {
        w.p / (w.rho * self.r)
    }

    /// Total specific enthalpy H = γ p/((γ−1)ρ) + |u|²/2, J/kg.
    #[inline]
    pub fn total_enthalpy(&self, w: &Prim) -> f64 {
        self.gamma * w.p / (self.gm1 * w.rho) + 0.5 * w.vel.norm_squared()
    }

    /// Mach number |u|/c.
    #[inline]
    pub fn mach(&self, w: &Prim) -> f64 {
        w.vel.norm() / self.sound_speed(w)
    }

    /// Exact Euler flux F(U)·n = (ρuₙ, ρuₙu + p n, ρuₙH), n of any length
    /// (the result scales with |n|).
    #[inline]
    pub fn normal_flux(&self, w: &Prim, n: &Vec3) -> Cons {
        let un = w.vel.dot(n);
        let mdot = w.rho * un;
        let h = self.total_enthalpy(w);
        [
            mdot,
            mdot * w.vel.x + w.p * n.x,
            mdot * w.vel.y + w.p * n.y,
            mdot * w.vel.z + w.p * n.z,
            mdot * h,
        ]
    }

    /// Exact flux F(U)·n straight from conservative variables (no square roots, so
    /// it is defined for any ρ ≠ 0; used for matrix-free Jacobian products).
    #[inline]
    pub fn cons_normal_flux(&self, u: &Cons, n: &Vec3) -> Cons {
        let m = Vec3::new(u[1], u[2], u[3]);
        let un = m.dot(n) / u[0];
        let p = self.gm1 * (u[4] - 0.5 * m.norm_squared() / u[0]);
        [
            u[0] * un,
            m.x * un + p * n.x,
            m.y * un + p * n.y,
            m.z * un + p * n.z,
            (u[4] + p) * un,
        ]
    }

    /// Largest characteristic speed |uₙ| + c along a unit normal, m/s.
    #[inline]
    pub fn max_wave_speed(&self, w: &Prim, n: &Vec3) -> f64 {
        w.vel.dot(n).abs() + self.sound_speed(w)
    }

    /// The Euler normal-flux Jacobian A_n = ∂(F·n)/∂U at `w` (Hirsch, *Numerical
    /// Computation of Internal and External Flows* 2, 1990, §16.1; q² = |u|²,
    /// H the total enthalpy): rows mass, momentum, energy,
    /// [0, nᵀ, 0];
    /// [½(γ−1)q² n − uₙ u, u nᵀ − (γ−1) n uᵀ + uₙ I, (γ−1) n];
    /// [uₙ(½(γ−1)q² − H), H nᵀ − (γ−1) uₙ uᵀ, γ uₙ].
    pub fn normal_flux_jacobian(&self, w: &Prim, n: &Vec3) -> SMatrix<f64, 5, 5> {
        let (u, un, g1) = (w.vel, w.vel.dot(n), self.gm1);
        let (phi2, h) = (0.5 * g1 * u.norm_squared(), self.total_enthalpy(w));
        let mut a = SMatrix::<f64, 5, 5>::zeros();
        for j in 0..3 {
            a[(0, j + 1)] = n[j];
            a[(4, j + 1)] = h * n[j] - g1 * un * u[j];
        }
        for i in 0..3 {
            a[(i + 1, 0)] = phi2 * n[i] - un * u[i];
            for j in 0..3 {
                a[(i + 1, j + 1)] = u[i] * n[j] - g1 * n[i] * u[j];
            }
            a[(i + 1, i + 1)] += un;
            a[(i + 1, 4)] = g1 * n[i];
        }
        a[(4, 0)] = un * (phi2 - h);
        a[(4, 4)] = self.gamma * un;
        a
    }

    /// ∂(|uₙ| + c)/∂U at `w`, the gradient of [`Self::max_wave_speed`]:
    /// sign(uₙ) ∂uₙ/∂U + ∂c/∂U.
    pub fn max_wave_speed_gradient(&self, w: &Prim, n: &Vec3) -> SVector<f64, 5> {
        let sign = if w.vel.dot(n) < 0.0 { -1.0 } else { 1.0 };
        self.normal_velocity_gradient(w, n) * sign + self.sound_speed_gradient(w)
    }

    /// ∂uₙ/∂U = [−uₙ, nᵀ, 0]/ρ at `w`.
    pub fn normal_velocity_gradient(&self, w: &Prim, n: &Vec3) -> SVector<f64, 5> {
        let un = w.vel.dot(n);
        SVector::<f64, 5>::new(-un, n.x, n.y, n.z, 0.0) / w.rho
    }

    /// ∂c/∂U = γ/(2ρc) [½(γ−1)q² − p/ρ, −(γ−1)uᵀ, γ−1] at `w` (c² = γ p/ρ).
    pub fn sound_speed_gradient(&self, w: &Prim) -> SVector<f64, 5> {
        let (u, g1) = (w.vel, self.gm1);
        let k = self.gamma / (2.0 * w.rho * self.sound_speed(w));
        SVector::<f64, 5>::new(
            0.5 * g1 * u.norm_squared() - w.p / w.rho,
            -g1 * u.x,
            -g1 * u.y,
            -g1 * u.z,
            g1,
        ) * k
    }

    /// ∂U/∂q at `w`, q = (ρ, u, v, w, p): rows ρ; ρu = u ρ + ρ u; ρE = ½|u|² ρ +
    /// ρ uᵀ u + p/(γ−1).
    pub fn cons_jacobian(&self, w: &Prim) -> SMatrix<f64, 5, 5> {
        let (u, rho) = (w.vel, w.rho);
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        m[(0, 0)] = 1.0;
        for i in 0..3 {
            m[(i + 1, 0)] = u[i];
            m[(i + 1, i + 1)] = rho;
            m[(4, i + 1)] = rho * u[i];
        }
        m[(4, 0)] = 0.5 * u.norm_squared();
        m[(4, 4)] = 1.0 / self.gm1;
        m
    }

    /// ∂q/∂U at `w`, the inverse of [`Self::cons_jacobian`]: ∂u/∂U = [−u, 1, 0, 0,
    /// 0]/ρ (and alike), ∂p/∂U = (γ−1) [½|u|², −uᵀ, 1].
    pub fn prim_jacobian(&self, w: &Prim) -> SMatrix<f64, 5, 5> {
        let (u, g1) = (w.vel, self.gm1);
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        m[(0, 0)] = 1.0;
        for i in 0..3 {
            m[(i + 1, 0)] = -u[i] / w.rho;
            m[(i + 1, i + 1)] = 1.0 / w.rho;
            m[(4, i + 1)] = -g1 * u[i];
        }
        m[(4, 0)] = 0.5 * g1 * u.norm_squared();
        m[(4, 4)] = g1;
        m
    }

    /// |u| + c, m/s: the face spectral radius of the implicit operator. It bounds the
    /// dissipation of every flux here, including the AUSM-family pressure fluxes whose
    /// velocity diffusion scales with the full speed |u| rather than with |uₙ| + c
    /// (SLAU2's √(½(|u_L|² + |u_R|²)) term), which |uₙ| + c does not bound on faces
    /// along a hypersonic stream; an operator that under-estimates the dissipation makes
    /// LU-SGS unstable at large CFL.
    #[inline]
    pub fn spectral_radius(&self, w: &Prim) -> f64 {
        w.vel.norm() + self.sound_speed(w)
    }
}

impl Prim {
    /// ρ > 0 and p > 0, both finite.
    #[inline]
    pub fn is_physical(&self) -> bool {
        self.rho > 0.0 && self.p > 0.0 && self.rho.is_finite() && self.p.is_finite()
    }

    /// The state with its velocity mirrored in the plane of unit normal `n`:
    /// u − 2 (u·n) n (slip walls and symmetry planes).
    #[inline]
    pub fn mirrored(&self, n: &Vec3) -> Prim {
        Prim {
            rho: self.rho,
            vel: self.vel - n * (2.0 * self.vel.dot(n)),
            p: self.p,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`Gas::cons_jacobian`] against central differences of `to_cons` in q (steps
    /// 10⁻⁶ of each variable's size, truncation ≈ 10⁻¹² relative), and
    /// [`Gas::prim_jacobian`] as its inverse.
    #[test]
    fn primitive_jacobians_are_the_derivatives_and_inverse() {
        let g = Gas::new(1.4, 287.05);
        let w = Prim {
            rho: 0.7,
            vel: Vec3::new(1500.0, -200.0, 40.0),
            p: 3.0e4,
        };
        let m = g.cons_jacobian(&w);
        let q = [w.rho, w.vel.x, w.vel.y, w.vel.z, w.p];
        for j in 0..5 {
            let h = 1e-6 * if (1..4).contains(&j) { 1500.0 } else { q[j] };
            let at = |dh: f64| {
                let mut x = q;
                x[j] += dh;
                g.to_cons(&Prim {
                    rho: x[0],
                    vel: Vec3::new(x[1], x[2], x[3]),
                    p: x[4],
                })
            };
            let (up, dn) = (at(h), at(-h));
            for i in 0..5 {
                let fd = (up[i] - dn[i]) / (2.0 * h);
                let size = m.row(i).abs().max() + 1e-300;
                assert!((m[(i, j)] - fd).abs() <= 1e-8 * size, "({i}, {j})");
            }
        }
        // M P = I to rounding: each entry within 10⁻¹⁴ of the sum of the magnitudes
        // of its products (|M| |P|), which reach 10⁶ through ½|u|².
        let p = g.prim_jacobian(&w);
        let (gap, size) = (m * p - SMatrix::<f64, 5, 5>::identity(), m.abs() * p.abs());
        assert!(gap
            .iter()
            .zip(size.iter())
            .all(|(e, s)| e.abs() <= 1e-14 * s));
    }

    #[test]
    fn conversions_round_trip() {
        let g = Gas::new(1.4, 287.05);
        let w = Prim {
            rho: 1.2,
            vel: Vec3::new(300.0, -20.0, 5.0),
            p: 101325.0,
        };
        let back = g.to_prim(&g.to_cons(&w));
        assert!((back.rho - w.rho).abs() < 1e-14);
        assert!((back.vel - w.vel).norm() < 1e-10);
        assert!((back.p - w.p).abs() < 1e-8);
        // c at 288.15 K: sqrt(1.4 * 287.05 * 288.15) = 340.29 m/s.
        let air = Prim {
            rho: 101325.0 / (287.05 * 288.15),
            vel: Vec3::zeros(),
            p: 101325.0,
        };
        assert!((g.sound_speed(&air) - 340.294).abs() < 1e-2);
        assert!((g.temperature(&air) - 288.15).abs() < 1e-10);
    }
}
