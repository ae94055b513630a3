//! The multidimensional pressure sensor of the anti-diffusion control of HLLC and
//! AUSM+-up ([`super::flux::towards_hll`]): per cell ω_i = min over its faces of
//! p_min/p_max of the two sides (ghosts on the boundary), per face
//! ω_f = min(ω_o, ω_n). ω = 1 in uniform flow and falls towards p₁/p₂ in a shock,
//! also on the faces that lie along the shock, whose own pressure jump is small: the
//! ones where the carbuncle starts.

use rayon::prelude::*;

use super::discretization::Discretization;
use super::flux::FluxScheme;
use super::gas::Prim;
use super::reconstruction::across;
use crate::mesh::FluidMesh;

/// ω_i per cell into `omega`.
pub fn cell_pressure_sensor(
    mesh: &FluidMesh,
    d: &Discretization,
    prim: &[Prim],
    ghost: &[Prim],
    omega: &mut [f64],
) {
    omega.par_iter_mut().enumerate().for_each(|(c, w)| {
        let pc = prim[c].p;
        *w = mesh.cell_faces(c).iter().fold(1.0, |m: f64, &f| {
            let pn = across(mesh, d, prim, ghost, f, c).p;
            m.min(pc.min(pn) / pc.max(pn))
        });
    });
}

/// ω_f of face `f` as `flux` reads it: [`face_sensor`] for the fluxes with the
/// anti-diffusion control, 1 for the others (which ignore ω; their `omega` is not
/// looked up).
#[inline]
pub fn flux_face_sensor(
    flux: FluxScheme,
    mesh: &FluidMesh,
    d: &Discretization,
    omega: &[f64],
    f: usize,
) -> f64 {
    if flux.uses_shock_sensor() {
        face_sensor(mesh, d, omega, f)
    } else {
        1.0
    }
}

/// ω_f of face `f` from the cell values.
#[inline]
fn face_sensor(mesh: &FluidMesh, d: &Discretization, omega: &[f64], f: usize) -> f64 {
    let o = omega[mesh.owner[f]];
    if f < d.n_internal {
        o.min(omega[mesh.neighbour[f]])
    } else {
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::BoundaryKind;
    use crate::mesh::structured_hex;
    use crate::Vec3;

    /// A 4-cell row with a pressure step of 5 between cells 1 and 2: the two cells at
    /// the step see 1/5, the end cells 1; every internal face touches a step cell
    /// (1/5), and so do the step cells' boundary faces, the end cells' ones do not.
    #[test]
    fn sensor_is_the_smallest_pressure_ratio_around_a_cell() {
        let point = |i: usize, j: usize, k: usize| Vec3::new(i as f64, j as f64, k as f64);
        let mesh = structured_hex([4, 1, 1], point, ["a", "b", "c", "d", "e", "f"]).unwrap();
        let d = Discretization::new(&mesh, |_| Some(BoundaryKind::Symmetry)).unwrap();
        let prim: Vec<Prim> = (0..4)
            .map(|c| Prim {
                rho: 1.0,
                vel: Vec3::zeros(),
                p: if c < 2 { 1.0 } else { 5.0 },
            })
            .collect();
        let ghost: Vec<Prim> = (d.n_internal..mesh.n_faces())
            .map(|f| prim[mesh.owner[f]])
            .collect();
        let mut omega = vec![0.0; 4];
        cell_pressure_sensor(&mesh, &d, &prim, &ghost, &mut omega);
        assert_eq!(omega, vec![1.0, 0.2, 0.2, 1.0]);
        for f in 0..mesh.n_faces() {
            let outer = f >= d.n_internal && [0, 3].contains(&mesh.owner[f]);
            let expect = if outer { 1.0 } else { 0.2 };
            assert_eq!(face_sensor(&mesh, &d, &omega, f), expect, "face {f}");
        }
    }
}
