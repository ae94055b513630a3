//! The finite-volume residual R_i = Σ_f F̂_f · |S_f| (out of cell i), assembled in
//! two parallel passes without locks: face fluxes into a face array, then a gather
//! per cell over its faces (cell_faces CSR).

use rayon::prelude::*;

use super::discretization::Discretization;
use super::flux::{FluxConstants, FluxScheme};
use super::gas::{Cons, Gas, Prim};
use super::reconstruction::{gradients, limited_gradients, FaceStates, Limiter, LimiterKind};
use super::shock_sensor::{face_pressure_sensor, flux_face_sensor, AntiDiffusion};
use super::viscous::{add_viscous_fluxes, Transport, ViscousWorkspace};
use crate::mesh::FluidMesh;
use crate::Vec3;

/// What the residual evaluation needs besides the state.
#[derive(Debug, Clone, Copy)]
pub struct ResidualOptions {
    pub flux: FluxScheme,
    /// MUSCL reconstruction (else first order).
    pub second_order: bool,
    /// The slope limiter and its K (the threshold ε² of both kinds).
    pub limiter: LimiterKind,
    pub limiter_k: f64,
    /// Keep the limiter values φ of the previous evaluation (frozen limiter).
    pub freeze_limiter: bool,
    /// The anti-diffusion control of HLLC and AUSM+-up ([`super::shock_sensor`]).
    pub anti_diffusion: AntiDiffusion,
    /// Reference length for the limiter threshold, m.
    pub l_ref: f64,
    /// Free-stream state (ghosts).
    pub inf: Prim,
    /// The constants of every face flux: the free-stream Mach number and the width
    /// of the smooth wave-speed switches.
    pub flux_constants: FluxConstants,
    /// Navier–Stokes: the transport properties (None: Euler).
    pub viscous: Option<Transport>,
}

/// Scratch arrays, allocated once per mesh and reused every evaluation.
#[derive(Debug, Clone)]
pub struct Workspace {
    pub prim: Vec<Prim>,
    /// Spectral radius |u| + c per cell, m/s.
    pub radius: Vec<f64>,
    /// Ghost state per boundary face, from the cell values (for gradients).
    pub ghost: Vec<Prim>,
    pub grad: Vec<[Vec3; 5]>,
    pub phi: Vec<[f64; 5]>,
    /// Pressure sensor ω per cell and per face (the anti-diffusion control of HLLC
    /// and AUSM+-up, [`super::shock_sensor`]; 1 for the other fluxes), frozen with
    /// the limiter. The fluxes read the face values.
    pub shock_sensor: Vec<f64>,
    pub face_sensor: Vec<f64>,
    /// F̂_f |S_f| per face.
    pub face_flux: Vec<Cons>,
    /// λ_f |S_f| per face, λ_f = max(|u| + c) of the two cells (mirror faces: see
    /// [`FluxScheme::mirror_stiffness`]), m³/s: the implicit operator's spectral radius.
    pub face_lambda: Vec<f64>,
    /// Reconstructed interior state on each boundary face; on mirror faces (walls,
    /// symmetry) its pressure is the wall pressure p½ of the face flux, so that the
    /// integrated load is the momentum the wall takes from the discrete flow.
    pub boundary_state: Vec<Prim>,
    /// Faces that fell back to first order last evaluation (positivity).
    pub fallback_faces: usize,
    pub residual: Vec<Cons>,
    /// SA variable ν̃ per cell, m²/s (empty: no turbulence model).
    pub nu_tilde: Vec<f64>,
    /// Viscosities and wall friction of the viscous pass.
    pub viscous: ViscousWorkspace,
}

impl Workspace {
    pub fn new(mesh: &FluidMesh) -> Self {
        let (nc, nf, nb) = (
            mesh.n_cells(),
            mesh.n_faces(),
            mesh.n_faces() - mesh.n_internal_faces(),
        );
        let zero = Prim {
            rho: 1.0,
            vel: Vec3::zeros(),
            p: 1.0,
        };
        Self {
            prim: vec![zero; nc],
            radius: vec![0.0; nc],
            ghost: vec![zero; nb],
            grad: vec![[Vec3::zeros(); 5]; nc],
            phi: vec![[0.0; 5]; nc],
            shock_sensor: vec![1.0; nc],
            face_sensor: vec![1.0; nf],
            face_flux: vec![[0.0; 5]; nf],
            face_lambda: vec![0.0; nf],
            boundary_state: vec![zero; nb],
            fallback_faces: 0,
            residual: vec![[0.0; 5]; nc],
            nu_tilde: Vec::new(),
            viscous: ViscousWorkspace::new(mesh),
        }
    }
}

/// Evaluates R(U) into `ws.residual` (and the face spectral radii `ws.face_lambda`).
pub fn residual(
    mesh: &FluidMesh,
    d: &Discretization,
    gas: &Gas,
    opt: &ResidualOptions,
    u: &[Cons],
    ws: &mut Workspace,
) {
    let ni = d.n_internal;
    ws.prim
        .par_iter_mut()
        .zip(ws.radius.par_iter_mut())
        .zip(u.par_iter())
        .for_each(|((w, s), u)| {
            *w = gas.to_prim(u);
            *s = gas.spectral_radius(w);
        });
    let (prim, radius) = (&ws.prim, &ws.radius);
    ws.ghost.par_iter_mut().enumerate().for_each(|(b, g)| {
        let f = ni + b;
        *g = d.bc[b].ghost(gas, &prim[mesh.owner[f]], &d.normal[f], &opt.inf);
    });
    let frozen = opt.second_order && opt.freeze_limiter;
    if opt.flux.uses_shock_sensor() && !frozen {
        face_pressure_sensor(
            mesh,
            d,
            (prim, &ws.ghost),
            opt.anti_diffusion,
            &mut ws.shock_sensor,
            &mut ws.face_sensor,
        );
    }
    let v = opt.inf.vel.norm();
    let limiter = Limiter {
        k: opt.limiter_k,
        l_ref: opt.l_ref,
        q_ref: [opt.inf.rho, v, v, v, opt.inf.p],
    };
    let venkatakrishnan = opt.limiter == LimiterKind::Venkatakrishnan;
    if opt.second_order && venkatakrishnan && !frozen {
        limited_gradients(
            mesh,
            d,
            prim,
            &ws.ghost,
            &limiter,
            &mut ws.grad,
            &mut ws.phi,
        );
    } else if opt.second_order || opt.viscous.is_some() {
        gradients(mesh, d, prim, &ws.ghost, &mut ws.grad);
    }
    let omega = &ws.face_sensor;
    let sensor = |f: usize| flux_face_sensor(opt.flux, omega, f);
    let faces = FaceStates {
        mesh,
        d,
        prim,
        ghost: &ws.ghost,
        grad: &ws.grad,
        phi: &ws.phi,
        limiter,
        kind: opt.second_order.then_some(opt.limiter),
    };
    let rec = |c: usize, f: usize| faces.state(c, f);
    let (int_flux, bnd_flux) = ws.face_flux.split_at_mut(ni);
    let (int_lam, bnd_lam) = ws.face_lambda.split_at_mut(ni);
    let fallback_int: usize = int_flux
        .par_iter_mut()
        .zip(int_lam.par_iter_mut())
        .enumerate()
        .map(|(f, (flux, lam))| {
            let (o, nb) = (mesh.owner[f], mesh.neighbour[f]);
            let n = &d.normal[f];
            let (mut l, mut r) = (rec(o, f), rec(nb, f));
            let fell_back = !(l.is_physical() && r.is_physical());
            if fell_back {
                (l, r) = (prim[o], prim[nb]);
            }
            let fl = opt.flux.flux(gas, &l, &r, n, opt.flux_constants, sensor(f));
            *flux = fl.map(|v| v * d.area[f]);
            *lam = radius[o].max(radius[nb]) * d.area[f];
            usize::from(fell_back)
        })
        .sum();
    let fallback_bnd: usize = bnd_flux
        .par_iter_mut()
        .zip(bnd_lam.par_iter_mut())
        .zip(ws.boundary_state.par_iter_mut())
        .enumerate()
        .map(|(b, ((flux, lam), wall))| {
            let f = ni + b;
            let o = mesh.owner[f];
            let n = &d.normal[f];
            let mut l = rec(o, f);
            let fell_back = !l.is_physical();
            if fell_back {
                l = prim[o];
            }
            let mut g = d.bc[b].ghost(gas, &l, n, &opt.inf);
            if !g.is_physical() {
                g = d.bc[b].ghost(gas, &prim[o], n, &opt.inf);
            }
            let fl = opt.flux.flux(gas, &l, &g, n, opt.flux_constants, sensor(f));
            *wall = l;
            if d.bc[b].is_mirror() {
                // The wall carries momentum only along n: its pressure is the flux's p½.
                wall.p = fl[1] * n.x + fl[2] * n.y + fl[3] * n.z;
            }
            *flux = fl.map(|v| v * d.area[f]);
            *lam = if d.bc[b].is_mirror() {
                opt.flux.mirror_stiffness() * radius[o] * d.area[f]
            } else {
                radius[o].max(gas.spectral_radius(&g)) * d.area[f]
            };
            usize::from(fell_back)
        })
        .sum();
    ws.fallback_faces = fallback_int + fallback_bnd;
    if let Some(tr) = &opt.viscous {
        add_viscous_fluxes(
            mesh,
            d,
            gas,
            tr,
            &ws.prim,
            &ws.ghost,
            &ws.grad,
            &ws.nu_tilde,
            &mut ws.viscous,
            &mut ws.face_flux,
            &mut ws.face_lambda,
        );
    }
    let face_flux = &ws.face_flux;
    ws.residual.par_iter_mut().enumerate().for_each(|(c, r)| {
        let mut acc = [0.0; 5];
        for &f in mesh.cell_faces(c) {
            let s = if mesh.owner[f] == c { 1.0 } else { -1.0 };
            for k in 0..5 {
                acc[k] += s * face_flux[f][k];
            }
        }
        *r = acc;
    });
}
