//! Viscous (Navier–Stokes) face fluxes for the laminar and RANS models, added to
//! the inviscid face flux array in a separate parallel pass over the faces.
//!
//! Stress and heat flux (Stokes' hypothesis, Boussinesq eddy viscosity):
//! τ = (μ + μ_t) (∇u + ∇uᵀ − ⅔ (∇·u) I), q = −c_p (μ/Pr + μ_t/Pr_t) ∇T, and the
//! viscous flux through a face of unit normal n is F_v·n = (0, τ·n, (τ·n)·u − q·n);
//! the residual takes F̂ − F_v (Blazek, Computational Fluid Dynamics, 3rd ed., §2.2).
//! Sutherland's law μ(T) = μ_ref (T/T_ref)^{3/2} (T_ref + S)/(T + S).
//!
//! Face gradients: the mean of the two cells' least-squares gradients with the
//! directional (edge-normal) correction ∇q_f = ∇̄q − (∇̄q·t − (q_R − q_L)/|d|) t,
//! t = d/|d|, d = x_R − x_L (Blazek §5.4.1; Weiss et al., AIAA J. 37 (1999) 29).
//! Boundary faces use the ghost at the mirrored centroid; a no-slip wall uses the
//! wall values (u = 0, T_w or adiabatic) with the one-sided correction along the
//! wall normal, d = (x_f − x_c)·n.
//!
//! Implicit part: each face adds λ_v|S| to the face spectral radius with
//! λ_v = 2 max(4/3 (μ + μ_t), γ (μ/Pr + μ_t/Pr_t)) / (ρ_f |d·n|), twice the
//! two-point diffusion coefficient, because LU-SGS takes ½ λ on the diagonal and
//! −½ λ off it (so the viscous Jacobian is matched exactly for a pure diffusion).

use nalgebra::Matrix3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::bc::BoundaryKind;
use super::discretization::Discretization;
use super::gas::{Cons, Gas, Prim};
use super::turbulence;
use crate::mesh::FluidMesh;
use crate::Vec3;

/// The physical model (`[flow] model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum FlowModel {
    /// Inviscid (Euler equations).
    #[default]
    #[serde(rename = "euler")]
    Euler,
    /// Laminar Navier–Stokes.
    #[serde(rename = "laminar")]
    Laminar,
    /// Reynolds-averaged Navier–Stokes with the Spalart–Allmaras model (SA-neg).
    #[serde(rename = "rans-sa")]
    RansSa,
}

impl FlowModel {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Euler => "euler",
            Self::Laminar => "laminar",
            Self::RansSa => "rans-sa",
        }
    }

    /// Laminar or RANS.
    pub fn is_viscous(self) -> bool {
        self != Self::Euler
    }
}

impl std::fmt::Display for FlowModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Molecular transport properties and the wall thermal condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transport {
    /// Sutherland's law: μ_ref (Pa s) at T_ref (K), constant S (K).
    pub mu_ref: f64,
    pub t_ref: f64,
    pub sutherland: f64,
    /// Laminar and turbulent Prandtl numbers.
    pub prandtl: f64,
    pub prandtl_turbulent: f64,
    /// No-slip wall temperature, K (None: adiabatic).
    pub wall_temperature: Option<f64>,
}

impl Default for Transport {
    /// Air: μ_ref = 1.716e-5 Pa s, T_ref = 273.15 K, S = 110.4 K; Pr 0.72, Pr_t 0.9.
    fn default() -> Self {
        Self {
            mu_ref: 1.716e-5,
            t_ref: 273.15,
            sutherland: 110.4,
            prandtl: 0.72,
            prandtl_turbulent: 0.9,
            wall_temperature: None,
        }
    }
}

impl Transport {
    /// Sutherland's law μ(T), Pa s.
    #[inline]
    pub fn viscosity(&self, t: f64) -> f64 {
        let t = t.max(1e-3);
        self.mu_ref * (t / self.t_ref).powf(1.5) * (self.t_ref + self.sutherland)
            / (t + self.sutherland)
    }
}

/// Velocity gradient G_ij = ∂u_i/∂x_j and temperature gradient of a cell, from the
/// least-squares gradients of (ρ, u, v, w, p): ∇T = (∇p − (p/ρ)∇ρ)/(ρR).
#[inline]
pub(crate) fn cell_gradients(gas: &Gas, w: &Prim, g: &[Vec3; 5]) -> (Matrix3<f64>, Vec3) {
    let gu = Matrix3::from_rows(&[g[1].transpose(), g[2].transpose(), g[3].transpose()]);
    let gt = (g[4] - g[0] * (w.p / w.rho)) / (w.rho * gas.r);
    (gu, gt)
}

/// The directionally corrected face gradient of a vector (rows) and a scalar:
/// ∇q − (∇q·t − Δq/|d|) t.
#[inline]
fn corrected(
    gu: Matrix3<f64>,
    gt: Vec3,
    du: Vec3,
    dt: f64,
    t: &Vec3,
    len: f64,
) -> (Matrix3<f64>, Vec3) {
    let cu = gu * t - du / len;
    let ct = gt.dot(t) - dt / len;
    (gu - cu * t.transpose(), gt - t * ct)
}

/// What one face needs: face velocity and temperature, their gradients, the
/// viscosities (Pa s), the face density and the normal distance for λ_v.
struct FaceValues {
    vel: Vec3,
    gu: Matrix3<f64>,
    gt: Vec3,
    mu: f64,
    mu_t: f64,
    rho: f64,
    dn: f64,
}

/// τ·n and the energy flux (τ·n)·u + k ∇T·n per unit area, and λ_v.
#[inline]
fn stress_flux(gas: &Gas, tr: &Transport, v: &FaceValues, n: &Vec3) -> (Vec3, f64, f64) {
    let m = v.mu + v.mu_t;
    let div = v.gu.trace();
    let s = v.gu + v.gu.transpose() - Matrix3::identity() * (2.0 / 3.0 * div);
    let tn = s * n * m;
    let cp = gas.gamma * gas.r / gas.gm1;
    let k = cp * (v.mu / tr.prandtl + v.mu_t / tr.prandtl_turbulent);
    let energy = tn.dot(&v.vel) + k * v.gt.dot(n);
    let lam = 2.0
        * (4.0 / 3.0 * m).max(gas.gamma * (v.mu / tr.prandtl + v.mu_t / tr.prandtl_turbulent))
        / (v.rho * v.dn.abs().max(1e-300));
    (tn, energy, lam)
}

/// Per-cell viscosities: μ(T) from Sutherland and μ_t = ρ ν̃ f_v1 (ν̃ ≥ 0; zero
/// when `nu_tilde` is empty, i.e. laminar).
pub fn cell_viscosities(
    gas: &Gas,
    tr: &Transport,
    prim: &[Prim],
    nu_tilde: &[f64],
    mu: &mut [f64],
    mu_t: &mut [f64],
) {
    mu.par_iter_mut()
        .zip(mu_t.par_iter_mut())
        .enumerate()
        .for_each(|(c, (m, mt))| {
            let w = &prim[c];
            *m = tr.viscosity(gas.temperature(w));
            *mt = nu_tilde
                .get(c)
                .map_or(0.0, |&nt| turbulence::eddy_viscosity(w.rho, nt, *m / w.rho));
        });
}

/// Scratch of the viscous pass (per cell viscosities, per boundary face wall traction).
#[derive(Debug, Clone)]
pub struct ViscousWorkspace {
    /// μ per cell, Pa s.
    pub mu: Vec<f64>,
    /// μ_t per cell, Pa s.
    pub mu_t: Vec<f64>,
    /// Friction traction −τ·n on the body per boundary face (zero off no-slip walls), Pa.
    pub wall_shear: Vec<Vec3>,
}

impl ViscousWorkspace {
    pub fn new(mesh: &FluidMesh) -> Self {
        let (nc, nb) = (mesh.n_cells(), mesh.n_faces() - mesh.n_internal_faces());
        Self {
            mu: vec![0.0; nc],
            mu_t: vec![0.0; nc],
            wall_shear: vec![Vec3::zeros(); nb],
        }
    }
}

/// The diffusion coefficient κ_f = (μ + μ_t)|S| / (ρ |d·n|) of every face for the
/// approximate viscous Jacobian ([`super::jacobian::BlockMatrix::assemble`]):
/// cell averages and the centroid distance inside, the owner and the wall distance
/// at no-slip walls, zero on the other boundaries. Uses `vw`'s viscosities of the
/// last residual evaluation.
pub fn diffusion_coefficients(
    mesh: &FluidMesh,
    d: &Discretization,
    prim: &[Prim],
    vw: &ViscousWorkspace,
    kappa: &mut [f64],
) {
    let (mu, mu_t) = (&vw.mu, &vw.mu_t);
    kappa.par_iter_mut().enumerate().for_each(|(f, k)| {
        let o = mesh.owner[f];
        let n = &d.normal[f];
        let (visc, rho, dn) = if f < d.n_internal {
            let r = mesh.neighbour[f];
            let dx = mesh.cell_centroid[r] - mesh.cell_centroid[o];
            (
                0.5 * (mu[o] + mu[r] + mu_t[o] + mu_t[r]),
                0.5 * (prim[o].rho + prim[r].rho),
                dx.dot(n),
            )
        } else if d.bc[f - d.n_internal] == BoundaryKind::NoSlipWall {
            let dn = (mesh.face_centroid[f] - mesh.cell_centroid[o]).dot(n);
            (mu[o] + mu_t[o], prim[o].rho, dn)
        } else {
            (0.0, 1.0, 1.0)
        };
        *k = visc * d.area[f] / (rho * dn.abs().max(1e-300));
    });
}

/// Subtracts F_v·n |S| from every face flux and adds λ_v |S| to the face spectral
/// radii. `grad` are the cell least-squares gradients of (ρ, u, v, w, p), `ghost`
/// the boundary ghosts, `nu_tilde` the SA variable per cell (empty: laminar).
#[allow(clippy::too_many_arguments)]
pub fn add_viscous_fluxes(
    mesh: &FluidMesh,
    d: &Discretization,
    gas: &Gas,
    tr: &Transport,
    prim: &[Prim],
    ghost: &[Prim],
    grad: &[[Vec3; 5]],
    nu_tilde: &[f64],
    vw: &mut ViscousWorkspace,
    face_flux: &mut [Cons],
    face_lambda: &mut [f64],
) {
    let ni = d.n_internal;
    cell_viscosities(gas, tr, prim, nu_tilde, &mut vw.mu, &mut vw.mu_t);
    let (mu, mu_t) = (&vw.mu, &vw.mu_t);
    let apply = |flux: &mut Cons, lam: &mut f64, f: usize, tn: Vec3, e: f64, l: f64| {
        let a = d.area[f];
        flux[1] -= tn.x * a;
        flux[2] -= tn.y * a;
        flux[3] -= tn.z * a;
        flux[4] -= e * a;
        *lam += l * a;
    };
    let (int_flux, bnd_flux) = face_flux.split_at_mut(ni);
    let (int_lam, bnd_lam) = face_lambda.split_at_mut(ni);
    int_flux
        .par_iter_mut()
        .zip(int_lam.par_iter_mut())
        .enumerate()
        .for_each(|(f, (flux, lam))| {
            let (o, r) = (mesh.owner[f], mesh.neighbour[f]);
            let (wl, wr) = (&prim[o], &prim[r]);
            let (gul, gtl) = cell_gradients(gas, wl, &grad[o]);
            let (gur, gtr) = cell_gradients(gas, wr, &grad[r]);
            let dx = mesh.cell_centroid[r] - mesh.cell_centroid[o];
            let len = dx.norm();
            let t = dx / len;
            let (tl, trr) = (gas.temperature(wl), gas.temperature(wr));
            let (gu, gt) = corrected(
                (gul + gur) * 0.5,
                (gtl + gtr) * 0.5,
                wr.vel - wl.vel,
                trr - tl,
                &t,
                len,
            );
            let n = &d.normal[f];
            let v = FaceValues {
                vel: (wl.vel + wr.vel) * 0.5,
                gu,
                gt,
                mu: 0.5 * (mu[o] + mu[r]),
                mu_t: 0.5 * (mu_t[o] + mu_t[r]),
                rho: 0.5 * (wl.rho + wr.rho),
                dn: dx.dot(n),
            };
            let (tn, e, l) = stress_flux(gas, tr, &v, n);
            apply(flux, lam, f, tn, e, l);
        });
    bnd_flux
        .par_iter_mut()
        .zip(bnd_lam.par_iter_mut())
        .zip(vw.wall_shear.par_iter_mut())
        .enumerate()
        .for_each(|(b, ((flux, lam), shear))| {
            let f = ni + b;
            let c = mesh.owner[f];
            let w = &prim[c];
            let n = &d.normal[f];
            let (gu, gt) = cell_gradients(gas, w, &grad[c]);
            let tc = gas.temperature(w);
            let v = if d.bc[b] == BoundaryKind::NoSlipWall {
                let dn = (mesh.face_centroid[f] - mesh.cell_centroid[c]).dot(n);
                let tw = tr.wall_temperature.unwrap_or(tc);
                let (gu, mut gt) = corrected(gu, gt, -w.vel, tw - tc, n, dn);
                if tr.wall_temperature.is_none() {
                    gt -= n * gt.dot(n);
                }
                FaceValues {
                    vel: Vec3::zeros(),
                    gu,
                    gt,
                    mu: tr.viscosity(tw),
                    mu_t: 0.0,
                    rho: w.p / (gas.r * tw),
                    dn,
                }
            } else {
                let g = &ghost[b];
                let dx = d.ghost_centroid[b] - mesh.cell_centroid[c];
                let len = dx.norm();
                let (gu, gt) = corrected(
                    gu,
                    gt,
                    g.vel - w.vel,
                    gas.temperature(g) - tc,
                    &(dx / len),
                    len,
                );
                FaceValues {
                    vel: (w.vel + g.vel) * 0.5,
                    gu,
                    gt,
                    mu: mu[c],
                    mu_t: mu_t[c],
                    rho: w.rho,
                    dn: dx.dot(n),
                }
            };
            let (tn, e, l) = stress_flux(gas, tr, &v, n);
            *shear = if d.bc[b] == BoundaryKind::NoSlipWall {
                -tn
            } else {
                Vec3::zeros()
            };
            apply(flux, lam, f, tn, e, l);
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sutherland's law returns μ_ref at T_ref and the tabulated air value at 300 K
    /// (1.846e-5 Pa s, White, Viscous Fluid Flow, Table 1-2) within 0.5 %.
    #[test]
    fn sutherland_air() {
        let tr = Transport::default();
        assert!((tr.viscosity(273.15) - 1.716e-5).abs() < 1e-12);
        assert!((tr.viscosity(300.0) / 1.846e-5 - 1.0).abs() < 5e-3);
    }

    /// Couette shear: u = (a y, 0, 0) gives τ·n = μ a x̂ on a face of normal ŷ, and
    /// the energy flux (τ·n)·u.
    #[test]
    fn couette_face_flux() {
        let gas = Gas::new(1.4, 287.05);
        let tr = Transport::default();
        let a = 100.0;
        let mut gu = Matrix3::zeros();
        gu[(0, 1)] = a;
        let v = FaceValues {
            vel: Vec3::new(3.0, 0.0, 0.0),
            gu,
            gt: Vec3::zeros(),
            mu: 2e-5,
            mu_t: 0.0,
            rho: 1.0,
            dn: 0.01,
        };
        let (tn, e, _) = stress_flux(&gas, &tr, &v, &Vec3::y());
        assert!((tn - Vec3::new(2e-5 * a, 0.0, 0.0)).norm() < 1e-15);
        assert!((e - 3.0 * 2e-5 * a).abs() < 1e-15);
    }
}
