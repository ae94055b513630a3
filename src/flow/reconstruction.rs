//! Second-order reconstruction: weighted least-squares gradients of the primitive
//! variables q = (ρ, u, v, w, p), the Venkatakrishnan limiter and MUSCL face states
//! q_f = q_c + φ ∇q·(x_f − x_c).
//!
//! Venkatakrishnan (AIAA 93-0880): per cell and variable,
//! φ = min over faces of Φ(Δ₋, Δ₊) with Δ₋ = ∇q·(x_f − x_c), Δ₊ = q_max − q_c (or
//! q_min − q_c when Δ₋ < 0), Φ = [(Δ₊² + ε²) Δ₋ + 2 Δ₋² Δ₊] / [Δ₋ (Δ₊² + 2Δ₋² + Δ₊Δ₋ + ε²)],
//! ε² = (K h / L_ref)³ q_ref² (made dimensionless with the free-stream scales).

use rayon::prelude::*;

use super::discretization::{neighbour_centroid, Discretization};
use super::gas::Prim;
use crate::mesh::FluidMesh;
use crate::Vec3;

/// Primitive variables as an array (ρ, u, v, w, p).
#[inline]
pub fn q_of(w: &Prim) -> [f64; 5] {
    [w.rho, w.vel.x, w.vel.y, w.vel.z, w.p]
}

/// The primitive state of an array (ρ, u, v, w, p).
#[inline]
pub fn prim_of(q: &[f64; 5]) -> Prim {
    Prim {
        rho: q[0],
        vel: Vec3::new(q[1], q[2], q[3]),
        p: q[4],
    }
}

/// Value across face `f` from cell `c` (neighbour cell or boundary ghost).
#[inline]
pub(super) fn across<'a>(
    mesh: &FluidMesh,
    d: &Discretization,
    prim: &'a [Prim],
    ghost: &'a [Prim],
    f: usize,
    c: usize,
) -> &'a Prim {
    match d.other(mesh, f, c) {
        Some(j) => &prim[j],
        None => &ghost[f - d.n_internal],
    }
}

/// Least-squares gradients ∇q per cell (weights 1/|d|², ghosts included).
pub fn gradients(
    mesh: &FluidMesh,
    d: &Discretization,
    prim: &[Prim],
    ghost: &[Prim],
    grad: &mut [[Vec3; 5]],
) {
    grad.par_iter_mut()
        .enumerate()
        .for_each(|(c, g)| *g = cell_gradient(mesh, d, prim, ghost, c));
}

/// The gradients and the limiter values φ in one pass over the cells (a cell's φ
/// needs its own gradient only).
pub fn limited_gradients(
    mesh: &FluidMesh,
    d: &Discretization,
    prim: &[Prim],
    ghost: &[Prim],
    limiter: &Limiter,
    grad: &mut [[Vec3; 5]],
    phi: &mut [[f64; 5]],
) {
    grad.par_iter_mut()
        .zip(phi.par_iter_mut())
        .enumerate()
        .for_each(|(c, (g, p))| {
            *g = cell_gradient(mesh, d, prim, ghost, c);
            *p = limiter.cell(mesh, d, prim, ghost, g, c);
        });
}

/// ∇q of cell `c`: the weighted least-squares fit to its neighbours and ghosts.
#[inline]
fn cell_gradient(
    mesh: &FluidMesh,
    d: &Discretization,
    prim: &[Prim],
    ghost: &[Prim],
    c: usize,
) -> [Vec3; 5] {
    let xc = mesh.cell_centroid[c];
    let qc = q_of(&prim[c]);
    let mut b = [Vec3::zeros(); 5];
    for &f in mesh.cell_faces(c) {
        let dx = neighbour_centroid(mesh, &d.ghost_centroid, f, c, d.n_internal) - xc;
        let w = 1.0 / dx.norm_squared();
        let qn = q_of(across(mesh, d, prim, ghost, f, c));
        for k in 0..5 {
            b[k] += dx * (w * (qn[k] - qc[k]));
        }
    }
    std::array::from_fn(|k| d.lsq_inv[c] * b[k])
}

/// Venkatakrishnan limiter Φ(Δ₋, Δ₊; ε²), with the common factor Δ₋ cancelled:
/// Φ = (Δ₊² + ε² + 2Δ₋Δ₊) / (Δ₊² + 2Δ₋² + Δ₋Δ₊ + ε²) (1 at Δ₋ = 0; Δ₋Δ₊ ≥ 0 by the
/// choice of Δ₊, so Φ ≥ 0; capped at 1).
#[inline]
fn venkat(dm: f64, dp: f64, eps2: f64) -> f64 {
    let (dp2, dmdp) = (dp * dp + eps2, dm * dp);
    let den = dp2 + 2.0 * dm * dm + dmdp;
    if den > 0.0 {
        ((dp2 + 2.0 * dmdp) / den).min(1.0)
    } else {
        1.0
    }
}

/// The Venkatakrishnan limiter's constants: K, the reference length and the
/// variable scales (ρ∞, V∞, V∞, V∞, p∞).
#[derive(Debug, Clone, Copy)]
pub struct Limiter {
    pub k: f64,
    pub l_ref: f64,
    pub q_ref: [f64; 5],
}

impl Limiter {
    /// φ per variable of cell `c` with gradient `grad`.
    ///
    /// The minimum over the faces is taken without evaluating Φ at every face:
    /// with Δ₊ fixed by the sign of Δ₋, min(1, Φ) is non-increasing in
    /// t = Δ₋/Δ₊ ≥ 0 (Φ ≥ 1 for t ≤ ½, and dΦ/dt < 0 for t > ¼), so the smallest
    /// value over the faces is that of the largest positive Δ₋ (with
    /// Δ₊ = q_max − q_c) or of the most negative one (with q_min − q_c): two
    /// evaluations per variable instead of one per face.
    #[inline]
    fn cell(
        &self,
        mesh: &FluidMesh,
        d: &Discretization,
        prim: &[Prim],
        ghost: &[Prim],
        grad: &[Vec3; 5],
        c: usize,
    ) -> [f64; 5] {
        let qc = q_of(&prim[c]);
        let xc = mesh.cell_centroid[c];
        let (mut qmin, mut qmax) = (qc, qc);
        let (mut dm_min, mut dm_max) = ([0.0f64; 5], [0.0f64; 5]);
        for &f in mesh.cell_faces(c) {
            let qn = q_of(across(mesh, d, prim, ghost, f, c));
            let r = mesh.face_centroid[f] - xc;
            for v in 0..5 {
                qmin[v] = qmin[v].min(qn[v]);
                qmax[v] = qmax[v].max(qn[v]);
                let dm = grad[v].dot(&r);
                dm_min[v] = dm_min[v].min(dm);
                dm_max[v] = dm_max[v].max(dm);
            }
        }
        let s = (self.k * d.h[c] / self.l_ref).powi(3);
        std::array::from_fn(|v| {
            let eps2 = s * self.q_ref[v] * self.q_ref[v];
            let mut p = 1.0f64;
            if dm_max[v] > 0.0 {
                p = p.min(venkat(dm_max[v], qmax[v] - qc[v], eps2));
            }
            if dm_min[v] < 0.0 {
                p = p.min(venkat(dm_min[v], qmin[v] - qc[v], eps2));
            }
            p
        })
    }
}

/// MUSCL face value of cell `c` at point `x`: q_c + φ ∇q·(x − x_c).
#[inline]
pub fn face_state(
    mesh: &FluidMesh,
    prim: &[Prim],
    grad: &[[Vec3; 5]],
    phi: &[[f64; 5]],
    c: usize,
    x: &Vec3,
) -> Prim {
    let r = x - mesh.cell_centroid[c];
    let q = q_of(&prim[c]);
    prim_of(&std::array::from_fn(|v| {
        q[v] + phi[c][v] * grad[c][v].dot(&r)
    }))
}

#[cfg(test)]
mod tests {
    use super::venkat;

    /// What [`super::Limiter::cell`] relies on: for fixed Δ₊ and ε², min(1, Φ) does
    /// not increase with Δ₋/Δ₊ ≥ 0, so its minimum over a cell's faces is its value
    /// at the extreme Δ₋. Checked on a fine grid of t = Δ₋/Δ₊ from 0 to 50 and
    /// ε²/Δ₊² from 0 to 10⁴, for both signs of Δ₊ and for Δ₊ = 0.
    #[test]
    fn venkatakrishnan_is_non_increasing_in_the_projected_difference() {
        for dp in [2.5f64, -0.7, 0.0] {
            for e in [0.0, 1e-6, 1e-2, 0.3, 1.0, 7.0, 1e4] {
                let eps2 = e * if dp == 0.0 { 1.0 } else { dp * dp };
                let sign: f64 = if dp < 0.0 { -1.0 } else { 1.0 };
                let mut prev = f64::INFINITY;
                for i in 0..=20_000 {
                    let dm = sign * 50.0 * i as f64 / 20_000.0 * dp.abs().max(1.0);
                    let phi = venkat(dm, dp, eps2);
                    assert!((0.0..=1.0).contains(&phi), "phi {phi} at dm {dm}, dp {dp}");
                    assert!(
                        phi <= prev * (1.0 + 1e-15),
                        "increases at dm {dm}, dp {dp}, eps2 {eps2}"
                    );
                    prev = phi;
                }
            }
        }
    }
}
