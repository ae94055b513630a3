//! Relaxation of the interface displacement in the block Gauss–Seidel coupling:
//! given the current iterate d_k and the structure's answer d̃ = S(F(d_k)), the
//! residual is r_k = d̃ − d_k and the next iterate d_{k+1} = d_k + ω_k r_k.
//!
//! Aitken Δ² dynamic relaxation (Küttler & Wall, Comput. Mech. 43 (2008) 61–72,
//! doi:10.1007/s00466-008-0255-5, Eq. 44):
//! ω_k = −ω_{k−1} r_{k−1}ᵀ(r_k − r_{k−1}) / ‖r_k − r_{k−1}‖².
//!
//! The secant factor is clamped to [`AITKEN_RANGE`] = [0.05, 2]. For a linearised
//! map d ↦ G d + b with eigenvalue λ along the residual, the exact factor is
//! ω* = 1/(1 − λ): a negative ω* means λ > 1, an equilibrium that the plain
//! (physical) iteration is repelled from (static aeroelastic divergence), or a
//! secant spoiled by incompletely converged flow solves; neither should be
//! accepted silently. Every ω in (0, 2] converges for 0 ≤ λ < 1, and the floor
//! 0.05 keeps the iteration moving. Each clamp is recorded ([`Clamp`]) so that
//! the run can say so. When the map itself changes (the coupled run tightens its
//! flow tolerance), [`Relaxation::restart`] drops the secant's history and the next
//! step keeps the last factor.

use serde::{Deserialize, Serialize};

/// The displacement update d_{k+1} = d_k + ω_k (d̃ − d_k), with its state
/// (serialisable, so that a checkpoint restarts it exactly).
pub trait Relaxation {
    /// Returns d_{k+1} from d_k and d̃.
    fn update(&mut self, current: &[f64], answer: &[f64]) -> Vec<f64>;
    /// The factor ω used by the last update.
    fn factor(&self) -> f64;
    /// Forgets the history behind the factor, because the map d ↦ d̃ has changed
    /// (e.g. the flow tolerance was tightened); the next update keeps the last ω.
    fn restart(&mut self) {}
}

/// Constant under-relaxation ω.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Constant {
    pub omega: f64,
}

impl Relaxation for Constant {
    fn update(&mut self, current: &[f64], answer: &[f64]) -> Vec<f64> {
        current
            .iter()
            .zip(answer)
            .map(|(d, a)| d + self.omega * (a - d))
            .collect()
    }
    fn factor(&self) -> f64 {
        self.omega
    }
}

/// The range [ω_min, ω_max] the Aitken factor is clamped to (see the module notes).
pub const AITKEN_RANGE: (f64, f64) = (0.05, 2.0);

/// One update whose secant factor fell outside [`AITKEN_RANGE`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Clamp {
    /// Index of the update (0: the first, which uses the initial factor).
    pub update: usize,
    /// The secant estimate before clamping.
    pub secant: f64,
    /// The factor used instead.
    pub used: f64,
}

/// Aitken Δ² dynamic relaxation; the first step uses `omega` (the initial factor).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Aitken {
    pub omega: f64,
    /// ω is kept within [omega_min, omega_max] ([`AITKEN_RANGE`]).
    #[serde(default = "default_omega_min")]
    pub omega_min: f64,
    pub omega_max: f64,
    previous_residual: Option<Vec<f64>>,
    /// Updates done so far.
    #[serde(default)]
    pub updates: usize,
    /// The updates whose secant factor was clamped.
    #[serde(default)]
    pub clamps: Vec<Clamp>,
}

fn default_omega_min() -> f64 {
    AITKEN_RANGE.0
}

impl Aitken {
    pub fn new(initial_omega: f64) -> Self {
        Self {
            omega: initial_omega,
            omega_min: AITKEN_RANGE.0,
            omega_max: AITKEN_RANGE.1,
            previous_residual: None,
            updates: 0,
            clamps: Vec::new(),
        }
    }
}

impl Relaxation for Aitken {
    fn update(&mut self, current: &[f64], answer: &[f64]) -> Vec<f64> {
        let r: Vec<f64> = answer.iter().zip(current).map(|(a, d)| a - d).collect();
        if let Some(prev) = &self.previous_residual {
            let (mut num, mut den) = (0.0, 0.0);
            for (rk, rp) in r.iter().zip(prev) {
                let dr = rk - rp;
                num += rp * dr;
                den += dr * dr;
            }
            if den > 0.0 {
                let secant = -self.omega * num / den;
                self.omega = secant.clamp(self.omega_min, self.omega_max);
                if self.omega != secant {
                    self.clamps.push(Clamp {
                        update: self.updates,
                        secant,
                        used: self.omega,
                    });
                }
            }
        }
        self.updates += 1;
        let next = current
            .iter()
            .zip(&r)
            .map(|(d, rk)| d + self.omega * rk)
            .collect();
        self.previous_residual = Some(r);
        next
    }
    fn factor(&self) -> f64 {
        self.omega
    }
    /// The secant of residuals of two different maps would estimate neither.
    fn restart(&mut self) {
        self.previous_residual = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed point d = a d + b with a = −1.5: plain iteration diverges; the exact
    /// relaxation is ω* = 1/(1 − a) = 0.4, which Aitken's secant finds at step 2
    /// (the operator is a multiple of the identity), so the error vanishes then.
    #[test]
    fn aitken_solves_a_divergent_linear_fixed_point_in_two_steps() {
        let (a, b) = (-1.5, [1.0, -2.0, 0.5]);
        let exact: Vec<f64> = b.iter().map(|bi| bi / (1.0 - a)).collect();
        let mut relax = Aitken::new(0.5);
        let mut d = vec![0.0; 3];
        let mut errors = Vec::new();
        for _ in 0..3 {
            let answer: Vec<f64> = d.iter().zip(&b).map(|(di, bi)| a * di + bi).collect();
            d = relax.update(&d, &answer);
            errors.push(
                d.iter()
                    .zip(&exact)
                    .map(|(x, e)| (x - e).abs())
                    .fold(0.0, f64::max),
            );
        }
        assert!(errors[1] < 1e-14, "{errors:?}");
        assert!((relax.factor() - 0.4).abs() < 1e-12);
    }

    /// d = a d + b with a = 3 (a repelling fixed point): the secant asks for
    /// ω* = 1/(1 − a) = −0.5, which is clamped to the floor and recorded.
    #[test]
    fn aitken_refuses_a_negative_factor_and_records_it() {
        let (a, b) = (3.0, [1.0, 2.0]);
        let mut relax = Aitken::new(0.5);
        let mut d = vec![0.0; 2];
        for _ in 0..2 {
            let answer: Vec<f64> = d.iter().zip(&b).map(|(di, bi)| a * di + bi).collect();
            d = relax.update(&d, &answer);
        }
        assert_eq!(relax.factor(), AITKEN_RANGE.0);
        assert_eq!(relax.clamps.len(), 1);
        assert_eq!(relax.clamps[0].update, 1);
        assert!((relax.clamps[0].secant + 0.5).abs() < 1e-12);
    }

    /// After a restart the next update takes the last factor (0.4 here) instead of
    /// a secant across the change of map: with b changed to b', the step is exactly
    /// d + 0.4 (d̃ − d), and the secant resumes from there.
    #[test]
    fn aitken_restart_keeps_the_last_factor() {
        let (a, b) = (-1.5, [1.0, -2.0]);
        let mut relax = Aitken::new(0.5);
        let mut d = vec![0.0; 2];
        for _ in 0..2 {
            let answer: Vec<f64> = d.iter().zip(&b).map(|(di, bi)| a * di + bi).collect();
            d = relax.update(&d, &answer);
        }
        assert!((relax.factor() - 0.4).abs() < 1e-12);
        relax.restart();
        let answer: Vec<f64> = d.iter().map(|di| a * di + 3.0).collect();
        let next = relax.update(&d, &answer);
        for ((n, di), ai) in next.iter().zip(&d).zip(&answer) {
            assert!((n - (di + 0.4 * (ai - di))).abs() < 1e-12);
        }
        assert!((relax.factor() - 0.4).abs() < 1e-12);
    }

    #[test]
    fn constant_relaxation_blends() {
        let mut c = Constant { omega: 0.25 };
        assert_eq!(c.update(&[0.0, 4.0], &[4.0, 0.0]), vec![1.0, 3.0]);
    }
}
