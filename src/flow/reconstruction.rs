//! Second-order reconstruction: weighted least-squares gradients of the primitive
//! variables q = (ρ, u, v, w, p), the Venkatakrishnan limiter and MUSCL face states
//! q_f = q_c + φ ∇q·(x_f − x_c).
//!
//! Venkatakrishnan (AIAA 93-0880): per cell and variable,
//! φ = min over faces of Φ(Δ₋, Δ₊) with Δ₋ = ∇q·(x_f − x_c), Δ₊ = q_max − q_c (or
//! q_min − q_c when Δ₋ < 0), Φ = [(Δ₊² + ε²) Δ₋ + 2 Δ₋² Δ₊] / [Δ₋ (Δ₊² + 2Δ₋² + Δ₊Δ₋ + ε²)],
//! ε² = (K h / L_ref)³ q_ref² (made dimensionless with the free-stream scales).
//!
//! Or van Albada per face (`[flow] limiter = "van-albada"`): differentiable, with no
//! minimum or maximum over neighbours, so it needs no freezing ([`van_albada`]).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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

/// The slope limiter of the MUSCL reconstruction (`[flow] limiter`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum LimiterKind {
    /// Venkatakrishnan per cell: φ = min over the faces, with the neighbours' extremes
    /// as bounds. Its min/max switches keep a live limiter from converging at the bow
    /// shock, so it is frozen once the residual stalls (`limiter_freeze`).
    #[default]
    #[serde(rename = "venkatakrishnan")]
    Venkatakrishnan,
    /// van Albada per face and variable ([`van_albada`]): a smooth blend of the
    /// upwind and the central increment, nearly bounded by the two cells of the face.
    #[serde(rename = "van-albada")]
    VanAlbada,
}

impl LimiterKind {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Venkatakrishnan => "venkatakrishnan",
            Self::VanAlbada => "van-albada",
        }
    }
}

/// The van Albada increment of a face: δ = [(δ_c² + ε²) δ_u + (δ_u² + ε²) δ_c] /
/// (δ_u² + δ_c² + 2ε²), the blend of the central increment δ_c and the upwind one
/// δ_u = 2 δ_g − δ_c, δ_g = ∇q·(x_f − x_c) (the edge-based MUSCL form; van Albada,
/// van Leer & Roberts, Astron. Astrophys. 108 (1982) 76–84). δ = δ_c where the two
/// agree (second order on smooth fields), 0 where δ_u = 0 (at a captured shock the
/// least-squares gradient of the cell ahead of it spans the jump, δ_g ≈ δ_c / 2), and
/// for ε → 0 within (1 ± √2)/2 of δ_c whatever the gradient: with δ_c half the jump
/// to the neighbour, the face state lies within −0.10 … 0.60 of the way to it.
/// Smooth (no switch), hence not clipped at δ_u δ_c < 0.
#[inline]
fn van_albada(dg: f64, dc: f64, eps2: f64) -> f64 {
    let du = 2.0 * dg - dc;
    ((dc * dc + eps2) * du + (du * du + eps2) * dc) / (du * du + dc * dc + 2.0 * eps2)
}

/// The face value q_c + δ of a positive cell value q_c, kept above q_c/2 smoothly:
/// q_c + δ where δ ≥ 0, q_c − m g(−δ/m) with m = q_c/2 and g(y) = y/(1 + y⁸)^⅛
/// where δ < 0. The map is C⁷ at δ = 0 (g(y) = y − y⁹/8 + …) and departs from
/// q_c + δ by less than 1 % while the face value lies less than 37 % below q_c
/// (y < 0.73). Applied to ρ and p in place of a first-order fallback (a switch):
/// at a corner expanding into near-vacuum, van Albada's undershoot (up to 0.21 δ_c)
/// can exceed the cell value many times over (a 1 Pa cell beside a 177 kPa one).
#[inline]
fn positive_face_value(qc: f64, delta: f64) -> f64 {
    if qc <= 0.0 {
        return qc + delta;
    }
    let m = 0.5 * qc;
    let y = (-delta / m).max(0.0);
    if y < 0.1 {
        // g(y) = y (1 − y⁸/8) to rounding (the next term, 9/128 y¹⁷, is below half
        // an ulp of g), and m y = −δ: no square roots for the 86 % of the guarded
        // faces of a converged medium rod that lie here, and exactly q_c + δ where
        // δ ≥ 0. One branch for both signs of δ, which the faces take in no
        // predictable order.
        qc + delta * (1.0 - 0.125 * y.powi(8))
    } else {
        qc - m * guard_shape(y)
    }
}

/// g(y) = y/(1 + y⁸)^⅛ of [`positive_face_value`], written without overflow for
/// large y.
#[inline]
fn guard_shape(y: f64) -> f64 {
    let root8 = |x: f64| x.sqrt().sqrt().sqrt();
    if y <= 1.0 {
        y / root8(1.0 + y.powi(8))
    } else {
        1.0 / root8(1.0 + y.powi(-8))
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
    /// The threshold ε² = (K h / L_ref)³ q_ref² per variable of cell `c`.
    #[inline]
    fn eps2(&self, d: &Discretization, c: usize) -> [f64; 5] {
        let s = (self.k * d.h[c] / self.l_ref).powi(3);
        self.q_ref.map(|q| s * q * q)
    }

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
        let eps2 = self.eps2(d, c);
        std::array::from_fn(|v| {
            let eps2 = eps2[v];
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

/// The face states of one residual evaluation: first order, MUSCL with the
/// Venkatakrishnan φ per cell, or van Albada per face.
pub struct FaceStates<'a> {
    pub mesh: &'a FluidMesh,
    pub d: &'a Discretization,
    pub prim: &'a [Prim],
    pub ghost: &'a [Prim],
    pub grad: &'a [[Vec3; 5]],
    pub phi: &'a [[f64; 5]],
    pub limiter: Limiter,
    /// The limiter of the second-order reconstruction (None: first order).
    pub kind: Option<LimiterKind>,
}

impl FaceStates<'_> {
    /// The state of cell `c` on its face `f`.
    #[inline]
    pub fn state(&self, c: usize, f: usize) -> Prim {
        let Some(kind) = self.kind else {
            return self.prim[c];
        };
        let xc = self.mesh.cell_centroid[c];
        let r = self.mesh.face_centroid[f] - xc;
        let (qc, g) = (q_of(&self.prim[c]), &self.grad[c]);
        prim_of(&match kind {
            // MUSCL: q_c + φ ∇q·(x_f − x_c).
            LimiterKind::Venkatakrishnan => {
                std::array::from_fn(|v| qc[v] + self.phi[c][v] * g[v].dot(&r))
            }
            // q_c + δ ([`van_albada`]), δ_c = (q_n − q_c) (x_f − x_c)·d / |d|², d the
            // step to the neighbour (or mirror ghost) across `f`.
            LimiterKind::VanAlbada => {
                let (mesh, d) = (self.mesh, self.d);
                let dn = neighbour_centroid(mesh, &d.ghost_centroid, f, c, d.n_internal) - xc;
                let share = r.dot(&dn) / dn.norm_squared();
                let qn = q_of(across(mesh, d, self.prim, self.ghost, f, c));
                let eps2 = self.limiter.eps2(d, c);
                std::array::from_fn(|v| {
                    let dv = van_albada(g[v].dot(&r), share * (qn[v] - qc[v]), eps2[v]);
                    match v {
                        0 | 4 => positive_face_value(qc[v], dv),
                        _ => qc[v] + dv,
                    }
                })
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{positive_face_value, van_albada, venkat};

    /// [`super::positive_face_value`] below q_c: q_c − m g(y), m = q_c/2,
    /// y = −δ/m, with g(y) = y/(1 + y⁸)^⅛ evaluated here by `powf`, to rounding,
    /// on both sides of the series' end (y = 0.1) and of the branch at y = 1.
    #[test]
    fn positive_face_value_is_the_closed_form_to_rounding() {
        let qc = 3.7e4;
        let m = 0.5 * qc;
        let exact = |y: f64| qc - m * y * (1.0 + y.powi(8)).powf(-0.125);
        let sweep = (0..=2000).map(|i| 1.2 * 10f64.powf(-12.0 + 12.0 * i as f64 / 2000.0));
        let ends = [0.1f64, 1.0].map(|y0| [y0 * (1.0 - 1e-15), y0, y0 * (1.0 + 1e-15)]);
        for y in sweep.chain(ends.into_iter().flatten()) {
            let (f, e) = (positive_face_value(qc, -m * y), exact(y));
            assert!(
                (f - e).abs() <= 4.0 * f64::EPSILON * qc,
                "y {y}: {f} against {e}"
            );
        }
    }

    /// [`super::positive_face_value`]: unchanged for δ ≥ 0, at least q_c/2 and
    /// non-decreasing in δ for any δ < 0 (down to −10³⁰⁰ q_c, with no rounding to 0
    /// or overflow), within 1 % of δ while y = −2δ/q_c < 0.73, and with slope 1 at
    /// δ = 0 (C¹, by a central difference across it).
    #[test]
    fn positive_face_value_stays_above_half_the_cell_value_and_is_smooth_at_zero() {
        for qc in [1.0f64, 1.1e-3, 1.8e5] {
            assert_eq!(positive_face_value(qc, 0.3 * qc), 1.3 * qc);
            let mut prev = qc;
            for i in 1..=3000 {
                let delta = -qc * 10f64.powf(-8.0 + 308.0 * i as f64 / 3000.0);
                let f = positive_face_value(qc, delta);
                assert!(f >= 0.5 * qc && f <= prev, "q_c {qc}, δ {delta}: {f}");
                let y = -2.0 * delta / qc;
                if y < 0.73 {
                    assert!(((f - qc) / delta - 1.0).abs() < 0.01, "y {y}: {f}");
                }
                prev = f;
            }
            let h = 1e-6 * qc;
            let slope = (positive_face_value(qc, h) - positive_face_value(qc, -h)) / (2.0 * h);
            assert!((slope - 1.0).abs() < 1e-9, "slope {slope}");
        }
    }

    /// The van Albada increment's properties that [`super::van_albada`] states, for
    /// ε → 0: δ = δ_c on a linear field (δ_g = δ_c), 0 at a captured shock's upwind
    /// cell (δ_g = δ_c / 2), and δ/δ_c within (1 ± √2)/2 for any δ_g, the bounds
    /// taken at δ_u/δ_c = 1 ± √2.
    #[test]
    fn van_albada_is_exact_on_linear_fields_and_bounded_by_the_central_increment() {
        let eps2 = 1e-30;
        let (lo, hi) = ((1.0 - 2f64.sqrt()) / 2.0, (1.0 + 2f64.sqrt()) / 2.0);
        for dc in [1.0f64, -0.3, 4e3] {
            assert!((van_albada(dc, dc, eps2) - dc).abs() <= 1e-14 * dc.abs());
            assert!(van_albada(0.5 * dc, dc, eps2).abs() <= 1e-14 * dc.abs());
            for (t, bound) in [(1.0 + 2f64.sqrt(), hi), (1.0 - 2f64.sqrt(), lo)] {
                let d = van_albada(0.5 * (t + 1.0) * dc, dc, eps2) / dc;
                assert!((d - bound).abs() < 1e-12, "{d} against {bound}");
            }
            for i in 0..=4000 {
                let dg = dc * (-50.0 + 100.0 * i as f64 / 4000.0);
                let d = van_albada(dg, dc, eps2) / dc;
                assert!(d >= lo - 1e-12 && d <= hi + 1e-12, "δ/δ_c = {d}");
            }
        }
    }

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
