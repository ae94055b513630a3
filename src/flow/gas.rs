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
