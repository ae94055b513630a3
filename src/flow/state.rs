//! The flow state (conservative variables per cell) and safe initial states.

use super::gas::{Cons, Gas, Prim};
use super::settings::Freestream;
use crate::mesh::FluidMesh;
use crate::Vec3;

/// Conservative state per cell, plus the residual norm that "converged" is
/// measured against (kept across warm starts so a restart does not re-converge
/// six orders from an already converged state).
#[derive(Debug, Clone)]
pub struct FlowState {
    pub cons: Vec<Cons>,
    pub reference_residual: Option<f64>,
    /// Spalart–Allmaras ν̃ per cell, m²/s (empty: free-stream start, or no model).
    pub nu_tilde: Vec<f64>,
    /// Carried from a coarser grid's solution (grid sequencing): the solve skips the
    /// first-order start-up but keeps the LU-SGS hand-over; `reference_residual`
    /// then holds the cold-start reference of this mesh.
    pub carried: bool,
}

impl FlowState {
    /// The free stream in every cell.
    pub fn uniform(mesh: &FluidMesh, fs: &Freestream) -> Self {
        Self {
            cons: vec![fs.gas.to_cons(&fs.prim); mesh.n_cells()],
            reference_residual: None,
            nu_tilde: Vec::new(),
            carried: false,
        }
    }

    /// Impulsive start that cannot open a vacuum behind the body (docs/architecture.md,
    /// robustness): the free stream everywhere except in the body's shadow, where
    /// the gas is at rest at p∞, ρ∞. The shadow is the set of cells downstream of a
    /// face of `body_patch` within the body's projected outline: the projection of
    /// the body's faces on the plane normal to V∞ is binned (bin = twice the largest
    /// body face size), and a cell is shadowed if its bin (or a neighbouring bin)
    /// holds a body face upstream of the cell.
    pub fn impulsive(mesh: &FluidMesh, fs: &Freestream, body_patch: &str) -> Self {
        let mut state = Self::uniform(mesh, fs);
        let Some(patch) = mesh.patch(body_patch) else {
            return state;
        };
        if patch.len == 0 {
            return state;
        }
        let dir = fs.prim.vel.normalize();
        let e1 = dir.cross(&any_perpendicular(&dir)).normalize();
        let e2 = dir.cross(&e1);
        let mut bin = 0.0f64;
        for f in patch.faces() {
            bin = bin.max(2.0 * mesh.face_area[f].norm().sqrt());
        }
        let key = |x: &Vec3| -> (i64, i64) {
            (
                (x.dot(&e1) / bin).floor() as i64,
                (x.dot(&e2) / bin).floor() as i64,
            )
        };
        let mut upstream = std::collections::HashMap::<(i64, i64), f64>::new();
        for f in patch.faces() {
            let x = mesh.face_centroid[f];
            let s = x.dot(&dir);
            let e = upstream.entry(key(&x)).or_insert(f64::INFINITY);
            *e = e.min(s);
        }
        let rest = fs.gas.to_cons(&Prim {
            rho: fs.prim.rho,
            vel: Vec3::zeros(),
            p: fs.prim.p,
        });
        for (c, u) in state.cons.iter_mut().enumerate() {
            let x = mesh.cell_centroid[c];
            let (a, b) = key(&x);
            let s = x.dot(&dir);
            let shadowed = (-1..=1).any(|da| {
                (-1..=1).any(|db| upstream.get(&(a + da, b + db)).is_some_and(|s0| s > *s0))
            });
            if shadowed {
                *u = rest;
            }
        }
        state
    }

    /// Primitive variables per cell.
    pub fn primitives(&self, gas: &Gas) -> Vec<Prim> {
        self.cons.iter().map(|u| gas.to_prim(u)).collect()
    }
}

fn any_perpendicular(d: &Vec3) -> Vec3 {
    if d.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    }
}
