//! Spalart–Allmaras one-equation model, "SA-neg" form of the NASA Turbulence
//! Modeling Resource (https://turbmodels.larc.nasa.gov/spalart.html; Allmaras,
//! Johnson & Spalart, ICCFD7-1902, 2012), without trip terms, solved segregated
//! with its own implicit block: per mean-flow iteration the SA residual and its
//! first-order Jacobian are assembled at the state of the mean-flow residual, and
//! after the mean-flow step one implicit (at large CFL: Newton) step of ν̃ (m²/s)
//! is solved to a tolerance with the mean flow frozen.
//!
//! ∂ν̃/∂t + u·∇ν̃ = P − D + (1/σ)[∇·((ν + ν̃ f_n)∇ν̃) + c_b2 |∇ν̃|²]
//!
//! ν̃ ≥ 0: χ = ν̃/ν, f_v1 = χ³/(χ³ + c_v1³), f_v2 = 1 − χ/(1 + χ f_v1),
//! S̄ = ν̃ f_v2/(κ² d²), S̃ = Ω + S̄ if S̄ ≥ −c_v2 Ω, else
//! Ω + Ω (c_v2² Ω + c_v3 S̄)/((c_v3 − 2 c_v2) Ω − S̄); f_t2 = c_t3 exp(−c_t4 χ²),
//! r = min(ν̃/(S̃ κ² d²), 10), g = r + c_w2 (r⁶ − r), f_w = g [(1 + c_w3⁶)/(g⁶ + c_w3⁶)]^{1/6},
//! P = c_b1 (1 − f_t2) S̃ ν̃, D = (c_w1 f_w − c_b1 f_t2/κ²)(ν̃/d)², f_n = 1.
//! ν̃ < 0: P = c_b1 (1 − c_t3) Ω ν̃, D = −c_w1 (ν̃/d)², f_n = (c_n1 + χ³)/(c_n1 − χ³).
//! Eddy viscosity μ_t = ρ ν̃ f_v1 (0 for ν̃ < 0). Ω = |∇ × u|, d the wall distance.
//!
//! Discretisation (cell-centred, as FUN3D/USM3D): first-order upwind convection
//! Σ_f min(u_f·n, 0) |S| (ν̃_j − ν̃_i); the diffusion rewritten as
//! (1/σ)[∇·((ν + ν̃ f_n + c_b2 ν̃)∇ν̃) − c_b2 ν̃ ∇²ν̃] with two-point face
//! derivatives (ν̃_j − ν̃_i)/(d·n), so the face coefficient of cell i is
//! k_i = (ν_f + ν̃_f f_n + c_b2 (ν̃_f − ν̃_i))/σ; walls ν̃ = 0, inflow ν̃_∞.
//! Implicit: V/Δt (the mean flow's local time step), the convection and the
//! diffusion (max(k, 0)) Jacobians, and the positive-definite parts of the exact
//! source derivative on the diagonal; solved by symmetric Gauss–Seidel sweeps to
//! a relative tolerance.

use rayon::prelude::*;

use super::bc::BoundaryKind;
use super::discretization::Discretization;
use super::gas::Prim;
use super::settings::FlowSettings;
use super::viscous::FlowModel;
use super::FlowError;
use crate::mesh::wall_distance::{distances, patch_trimesh};
use crate::mesh::FluidMesh;
use crate::Vec3;

const CB1: f64 = 0.1355;
const SIGMA: f64 = 2.0 / 3.0;
const CB2: f64 = 0.622;
const KAPPA: f64 = 0.41;
const CW2: f64 = 0.3;
const CW3: f64 = 2.0;
const CV1: f64 = 7.1;
const CV2: f64 = 0.7;
const CV3: f64 = 0.9;
const CT3: f64 = 1.2;
const CT4: f64 = 0.5;
const CN1: f64 = 16.0;
/// Relative change of Δν̃ in one symmetric Gauss–Seidel sweep at which the linear
/// solve of an SA step stops.
pub const LINEAR_TOL: f64 = 1e-2;
/// Most symmetric Gauss–Seidel sweeps of one SA step.
pub const MAX_SWEEPS: usize = 50;
/// Free-stream ν̃/ν (TMR recommendation, fully turbulent).
pub const FREESTREAM_RATIO: f64 = 3.0;

#[inline]
fn cw1() -> f64 {
    CB1 / (KAPPA * KAPPA) + (1.0 + CB2) / SIGMA
}

/// f_v1(χ).
#[inline]
fn fv1(chi: f64) -> f64 {
    let c3 = chi * chi * chi;
    c3 / (c3 + CV1 * CV1 * CV1)
}

/// μ_t = ρ ν̃ f_v1(ν̃/ν), zero for ν̃ < 0. Pa s.
#[inline]
pub fn eddy_viscosity(rho: f64, nu_tilde: f64, nu: f64) -> f64 {
    if nu_tilde <= 0.0 {
        0.0
    } else {
        rho * nu_tilde * fv1(nu_tilde / nu)
    }
}

/// Diffusion factor f_n of SA-neg (1 for ν̃ ≥ 0).
#[inline]
fn f_n(nu_tilde: f64, nu: f64) -> f64 {
    if nu_tilde >= 0.0 {
        1.0
    } else {
        let c3 = (nu_tilde / nu).powi(3);
        (CN1 + c3) / (CN1 - c3)
    }
}

/// Production P, destruction D (m²/s²) and their exact derivatives ∂P/∂ν̃,
/// ∂D/∂ν̃ (1/s), the chain rule through χ, f_v1, f_v2, S̃, f_t2, r, g and f_w
/// (as SU2's `CSourcePieceWise_TurbSA`; for ν̃ < 0 the SA-neg source).
#[derive(Debug, Clone, Copy, PartialEq)]
struct SourceTerms {
    p: f64,
    dp: f64,
    d: f64,
    dd: f64,
}

/// [`SourceTerms`] for ν̃ ≥ 0: `nt` ν̃, `nu` ν, `d2` d², `omega` Ω.
fn positive_source(nt: f64, nu: f64, d2: f64, omega: f64) -> SourceTerms {
    let k2d2 = KAPPA * KAPPA * d2;
    let chi = nt / nu;
    let (c3, cv13) = (chi.powi(3), CV1.powi(3));
    let f1 = fv1(chi);
    let df1 = 3.0 * chi * chi * cv13 / ((c3 + cv13) * (c3 + cv13)) / nu;
    let den = 1.0 + chi * f1;
    let fv2 = 1.0 - chi / den;
    let dfv2 = -(1.0 / nu - chi * chi * df1) / (den * den);
    let sbar = nt * fv2 / k2d2;
    let dsbar = (fv2 + nt * dfv2) / k2d2;
    let (st, dst) = if sbar >= -CV2 * omega {
        (omega + sbar, dsbar)
    } else {
        let num = CV2 * CV2 * omega + CV3 * sbar;
        let m = (CV3 - 2.0 * CV2) * omega - sbar;
        (
            omega + omega * num / m,
            omega * (CV3 * m + num) / (m * m) * dsbar,
        )
    };
    let ft2 = CT3 * (-CT4 * chi * chi).exp();
    let dft2 = -2.0 * CT4 * chi * ft2 / nu;
    let (r, dr) = if st > 0.0 && nt < 10.0 * st * k2d2 {
        (nt / (st * k2d2), (1.0 - nt * dst / st) / (st * k2d2))
    } else {
        (10.0, 0.0)
    };
    let g = r + CW2 * (r.powi(6) - r);
    let dg = (1.0 + CW2 * (6.0 * r.powi(5) - 1.0)) * dr;
    let cw36 = CW3.powi(6);
    let root = ((1.0 + cw36) / (g.powi(6) + cw36)).powf(1.0 / 6.0);
    let fw = g * root;
    let dfw = root * cw36 / (g.powi(6) + cw36) * dg;
    let coef = cw1() * fw - CB1 * ft2 / (KAPPA * KAPPA);
    let dcoef = cw1() * dfw - CB1 * dft2 / (KAPPA * KAPPA);
    SourceTerms {
        p: CB1 * (1.0 - ft2) * st * nt,
        dp: CB1 * ((1.0 - ft2) * (dst * nt + st) - dft2 * st * nt),
        d: coef * nt * nt / d2,
        dd: (dcoef * nt * nt + 2.0 * coef * nt) / d2,
    }
}

/// [`SourceTerms`] of the model at ν̃ (`nt`), ν, wall distance d (m), Ω (1/s).
fn source_terms(nt: f64, nu: f64, d: f64, omega: f64) -> SourceTerms {
    let d2 = d * d;
    if nt >= 0.0 {
        return positive_source(nt, nu, d2, omega);
    }
    SourceTerms {
        p: CB1 * (1.0 - CT3) * omega * nt,
        dp: CB1 * (1.0 - CT3) * omega,
        d: -cw1() * nt * nt / d2,
        dd: -2.0 * cw1() * nt / d2,
    }
}

/// Source P − D (1/s · m²/s) and its implicit diagonal ≥ 0: the positive-definite
/// parts of −∂(P − D)/∂ν̃, i.e. max(∂D/∂ν̃, 0) + max(−∂P/∂ν̃, 0) (a production
/// growing with ν̃ is left explicit, so the diagonal never loses dominance), for
/// vorticity Ω (1/s), wall distance d (m) and molecular ν.
#[inline]
pub fn source(nt: f64, nu: f64, d: f64, omega: f64) -> (f64, f64) {
    let t = source_terms(nt, nu, d, omega);
    (t.p - t.d, t.dd.max(0.0) + (-t.dp).max(0.0))
}

/// |∇ × u| from the cell gradients of (ρ, u, v, w, p).
#[inline]
fn vorticity(g: &[Vec3; 5]) -> f64 {
    Vec3::new(g[3].y - g[2].z, g[1].z - g[3].x, g[2].x - g[1].y).norm()
}

/// Distance of each cell centre to the nearest face of a no-slip-wall patch, m
/// (exact, parry3d BVH; floored at 1e-300 for the 1/d² of the model).
pub fn wall_distance(mesh: &FluidMesh, d: &Discretization) -> Result<Vec<f64>, FlowError> {
    let walls: Vec<&str> = mesh
        .patches
        .iter()
        .filter(|p| p.len > 0 && d.bc[p.start - d.n_internal] == BoundaryKind::NoSlipWall)
        .map(|p| p.name.as_str())
        .collect();
    if walls.is_empty() {
        return Err(FlowError::NoViscousWall);
    }
    let surface =
        patch_trimesh(mesh, &walls).map_err(|e| FlowError::WallDistance(e.to_string()))?;
    Ok(distances(&surface, &mesh.cell_centroid)
        .into_iter()
        .map(|x| x.max(1e-300))
        .collect())
}

/// The segregated SA solver: wall distance and scratch arrays, per mesh geometry.
#[derive(Debug, Clone)]
pub struct SaSolver {
    /// Distance of each cell centre to the nearest no-slip wall face, m.
    pub wall_distance: Vec<f64>,
    /// Free-stream ν̃ (= 3 ν∞), m²/s.
    pub nu_inf: f64,
    /// Free-stream speed, m/s (residual scale ν̃∞ V∞).
    speed: f64,
    res: Vec<f64>,
    diag: Vec<f64>,
    dnu: Vec<f64>,
    /// Per face: the owner's and the neighbour's residual parts and off-diagonal
    /// coefficients (of the other cell's Δν̃).
    face: Vec<[f64; 4]>,
}

impl SaSolver {
    /// The solver of `settings.model` (None unless `rans-sa`), and ν̃ to start
    /// from: `start` if it has one value per cell (warm start), else ν̃∞ = 3 ν∞
    /// everywhere, written into `nu`.
    pub fn for_model(
        mesh: &FluidMesh,
        d: &Discretization,
        settings: &FlowSettings,
        start: Vec<f64>,
        nu: &mut Vec<f64>,
    ) -> Result<Option<Self>, FlowError> {
        if settings.model != FlowModel::RansSa {
            nu.clear();
            return Ok(None);
        }
        let fs = &settings.freestream;
        let mu_inf = settings.transport.viscosity(fs.gas.temperature(&fs.prim));
        let nu_inf = FREESTREAM_RATIO * mu_inf / fs.prim.rho;
        let sa = Self::new(mesh, d, nu_inf, fs.speed().max(1e-12))?;
        *nu = if start.len() == mesh.n_cells() {
            start
        } else {
            vec![sa.nu_inf; mesh.n_cells()]
        };
        Ok(Some(sa))
    }

    /// Wall distance to every no-slip-wall patch; `nu_inf` the free-stream ν̃,
    /// `speed` the free-stream speed (m/s).
    pub fn new(
        mesh: &FluidMesh,
        d: &Discretization,
        nu_inf: f64,
        speed: f64,
    ) -> Result<Self, FlowError> {
        let wall_distance = wall_distance(mesh, d)?;
        let nc = mesh.n_cells();
        Ok(Self {
            wall_distance,
            nu_inf,
            speed,
            res: vec![0.0; nc],
            diag: vec![0.0; nc],
            dnu: vec![0.0; nc],
            face: vec![[0.0; 4]; mesh.n_faces()],
        })
    }

    /// Assembles the SA residual R(ν̃) and its implicit system at the mean flow
    /// `prim` of the last residual evaluation (its cell gradients `grad`, ghosts,
    /// molecular viscosity `mu` per cell, face spectral radii `lam` for the local
    /// time step V/Δt = Σ λ|S| / `cfl`). Returns the scaled RMS
    /// √(mean_i (R_i/(ν̃∞ V∞ V_i^{2/3}))²), the SA counterpart of the mean-flow
    /// residual norm (ν̃∞ V∞ as ρ∞ V∞ for the continuity equation).
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        &mut self,
        mesh: &FluidMesh,
        d: &Discretization,
        prim: &[Prim],
        ghost: &[Prim],
        grad: &[[Vec3; 5]],
        mu: &[f64],
        lam: &[f64],
        cfl: f64,
        nt: &[f64],
    ) -> f64 {
        let ni = d.n_internal;
        let nu_inf = self.nu_inf;
        let kin = |c: usize| mu[c] / prim[c].rho;
        self.face.par_iter_mut().enumerate().for_each(|(f, out)| {
            let o = mesh.owner[f];
            let n = &d.normal[f];
            let a = d.area[f];
            let no = nt[o];
            if f < ni {
                let r = mesh.neighbour[f];
                let g = a / (mesh.cell_centroid[r] - mesh.cell_centroid[o]).dot(n);
                let un = 0.5 * (prim[o].vel + prim[r].vel).dot(n);
                let nr = nt[r];
                let nuf = 0.5 * (kin(o) + kin(r));
                let ntf = 0.5 * (no + nr);
                let base = nuf + ntf * f_n(ntf, nuf) + CB2 * ntf;
                let (ko, kr) = ((base - CB2 * no) / SIGMA, (base - CB2 * nr) / SIGMA);
                let (co, cr) = (un.min(0.0) * a, (-un).min(0.0) * a);
                *out = [
                    (co - ko * g) * (nr - no),
                    (cr - kr * g) * (no - nr),
                    co - ko.max(0.0) * g,
                    cr - kr.max(0.0) * g,
                ];
            } else {
                let b = f - ni;
                *out = if d.bc[b] == BoundaryKind::NoSlipWall {
                    let g = a / (mesh.face_centroid[f] - mesh.cell_centroid[o]).dot(n);
                    let k = (kin(o) - CB2 * no) / SIGMA;
                    [k * g * no, 0.0, -k.max(0.0) * g, 0.0]
                } else {
                    let un = 0.5 * (prim[o].vel + ghost[b].vel).dot(n);
                    let nb = match d.bc[b] {
                        BoundaryKind::Farfield | BoundaryKind::SupersonicInflow => nu_inf,
                        _ => no,
                    };
                    let c = un.min(0.0) * a;
                    [c * (nb - no), 0.0, c, 0.0]
                };
            }
        });
        let face = &self.face;
        let wd = &self.wall_distance;
        self.res
            .par_iter_mut()
            .zip(self.diag.par_iter_mut())
            .enumerate()
            .for_each(|(c, (r, dg))| {
                let (mut acc, mut diag, mut lsum) = (0.0, 0.0, 0.0);
                for &f in mesh.cell_faces(c) {
                    let k = if mesh.owner[f] == c { 0 } else { 1 };
                    acc += face[f][k];
                    diag -= face[f][2 + k];
                    lsum += lam[f];
                }
                let v = mesh.cell_volume[c];
                let (s, jac) = source(nt[c], kin(c), wd[c], vorticity(&grad[c]));
                *r = acc - v * s;
                *dg = lsum / cfl + diag + v * jac;
            });
        let scale = self.nu_inf * self.speed;
        let sum = super::reduction::sum(nt.len(), |c| {
            (self.res[c] / (scale * mesh.cell_volume[c].powf(2.0 / 3.0))).powi(2)
        });
        (sum / nt.len().max(1) as f64).sqrt()
    }

    /// Solves the assembled system for Δν̃ and adds it to `nu`: symmetric
    /// Gauss–Seidel sweeps, at least `min_sweeps`, until a sweep changes Δν̃ by
    /// less than [`LINEAR_TOL`] of its RMS (at most [`MAX_SWEEPS`]), so that the
    /// step is the implicit (Newton, at large CFL) step of the assembled first-order
    /// system rather than one relaxation sweep of it.
    pub fn update(
        &mut self,
        mesh: &FluidMesh,
        d: &Discretization,
        min_sweeps: usize,
        nu: &mut [f64],
    ) {
        self.sweep(mesh, d, min_sweeps);
        nu.par_iter_mut()
            .zip(self.dnu.par_iter())
            .for_each(|(x, dx)| {
                if dx.is_finite() {
                    *x += dx;
                }
            });
    }

    /// Symmetric Gauss–Seidel on diag Δ_i + Σ_j a_ij Δ_j = −R_i from Δ = 0 (see
    /// [`Self::update`] for the stopping rule).
    fn sweep(&mut self, mesh: &FluidMesh, d: &Discretization, min_sweeps: usize) {
        let nc = mesh.n_cells();
        let (face, res, diag, dnu) = (&self.face, &self.res, &self.diag, &mut self.dnu);
        dnu.iter_mut().for_each(|x| *x = 0.0);
        // Updates Δ_i and returns its change squared.
        let update = |dnu: &mut [f64], i: usize| {
            let mut o = 0.0;
            for &f in mesh.cell_faces(i) {
                if f >= d.n_internal {
                    continue;
                }
                let (k, j) = if mesh.owner[f] == i {
                    (2, mesh.neighbour[f])
                } else {
                    (3, mesh.owner[f])
                };
                o += face[f][k] * dnu[j];
            }
            let new = (-res[i] - o) / diag[i];
            let change = new - dnu[i];
            dnu[i] = new;
            change * change
        };
        for k in 1..=MAX_SWEEPS {
            let mut change: f64 = (0..nc).map(|i| update(dnu, i)).sum();
            change += (0..nc).rev().map(|i| update(dnu, i)).sum::<f64>();
            let size: f64 = dnu.iter().map(|x| x * x).sum();
            if k >= min_sweeps.max(1)
                && (change <= LINEAR_TOL * LINEAR_TOL * size || change.is_nan())
            {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In the log layer (ν̃ = κ u_τ y, Ω = u_τ/(κ y), χ ≫ 1) SA is in equilibrium:
    /// f_v2 → 0, S̃ → Ω, r → 1, f_w → 1, and P = D exactly in the limit
    /// (c_w1 = c_b1/κ² + (1 + c_b2)/σ balances the c_b2 gradient term: P − D =
    /// −(1 + c_b2) κ² u_τ²/σ, which cancels the diffusion κ² u_τ² (1 + c_b2)/σ).
    #[test]
    fn log_layer_balance() {
        let (ut, y, nu) = (1.0, 0.01, 1e-7);
        let nt = KAPPA * ut * y;
        let omega = ut / (KAPPA * y);
        let (s, _) = source(nt, nu, y, omega);
        let diffusion = (1.0 + CB2) / SIGMA * (KAPPA * ut).powi(2);
        assert!(
            ((s + diffusion) / diffusion).abs() < 1e-3,
            "P - D = {s}, diffusion {diffusion}"
        );
    }

    /// The analytic ∂P/∂ν̃ and ∂D/∂ν̃ match central differences (relative step
    /// 1e-6) in the log layer, the viscous sublayer, the wake (r clipped at 10), the
    /// S̃ limiter branch and for ν̃ < 0.
    #[test]
    fn source_derivatives_match_differences() {
        let nu = 1.5e-5;
        let cases = [
            (KAPPA * 0.01, nu, 0.01, 1.0 / (KAPPA * 0.01)),
            (2.0 * nu, nu, 1e-5, 2e4),
            (1e-2, nu, 1e-3, 1.0),
            (40.0 * nu, nu, 1e-4, 1e-3),
            (-3.0 * nu, nu, 1e-3, 50.0),
        ];
        for (nt, nu, d, omega) in cases {
            let t = source_terms(nt, nu, d, omega);
            let h = 1e-6 * nt.abs();
            let (a, b) = (
                source_terms(nt + h, nu, d, omega),
                source_terms(nt - h, nu, d, omega),
            );
            let (dp, dd) = ((a.p - b.p) / (2.0 * h), (a.d - b.d) / (2.0 * h));
            let tol = |x: f64| 1e-5 * x.abs().max(t.p.abs().max(t.d.abs()) / nt.abs());
            assert!(
                (t.dp - dp).abs() < tol(dp),
                "{nt} {d} {omega}: dP {} vs {dp}",
                t.dp
            );
            assert!(
                (t.dd - dd).abs() < tol(dd),
                "{nt} {d} {omega}: dD {} vs {dd}",
                t.dd
            );
        }
    }

    /// f_v1 and μ_t: zero for ν̃ ≤ 0, ρ ν̃ for χ → ∞, ½ ρ ν̃ at χ = c_v1.
    #[test]
    fn eddy_viscosity_limits() {
        assert_eq!(eddy_viscosity(1.2, -1e-5, 1e-5), 0.0);
        assert!((eddy_viscosity(1.0, 1.0, 1e-9) - 1.0).abs() < 1e-12);
        assert!((eddy_viscosity(1.0, 7.1e-5, 1e-5) - 0.5 * 7.1e-5).abs() < 1e-15);
    }
}
