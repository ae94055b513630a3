//! The multidimensional pressure sensor of the anti-diffusion control of HLLC and
//! AUSM+-up ([`super::flux::towards_hll`]). ω = 1 in uniform flow and falls towards
//! p₁/p₂ in a shock, also on the faces that lie along the shock, whose own pressure
//! jump is small: the ones where the carbuncle starts. Two forms
//! (`[flow] shock_sensor`, [`ShockSensor`]); either is scaled by (1 − s)^⅓ for a
//! smooth-flow HLL share s (`[flow] hll_share`), so that the weight ω³ of the
//! flux's anti-diffusion is at most 1 − s.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::discretization::Discretization;
use super::flux::FluxScheme;
use super::gas::Prim;
use super::reconstruction::across;
use crate::mesh::FluidMesh;

/// How the cell and face sensors are formed from the pressures across each face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum ShockSensor {
    /// ω_i = min over the faces of p_min/p_max of the two sides (ghosts on the
    /// boundary), ω_f = min(ω_o, ω_n).
    #[default]
    #[serde(rename = "min")]
    Min,
    /// Differentiable: r_f = 2 p_i p_j / (p_i² + p_j²) (1 for equal pressures,
    /// ≈ 2 p_min/p_max in a strong shock), ω_i = min(1, ((1/n) Σ_f r_f⁻⁴)^(−¼)), a
    /// power mean that follows the smallest ratio, and ω_f the harmonic mean
    /// 2 ω_o ω_n / (ω_o + ω_n). 1 in uniform flow like `Min`.
    #[serde(rename = "smooth")]
    Smooth,
}

impl ShockSensor {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Min => "min",
            Self::Smooth => "smooth",
        }
    }

    /// ω_i of a cell at pressure `pc` from its neighbours' pressures.
    fn cell(self, pc: f64, neighbours: impl ExactSizeIterator<Item = f64>) -> f64 {
        match self {
            Self::Min => neighbours.fold(1.0, |m: f64, pn| m.min(pc.min(pn) / pc.max(pn))),
            Self::Smooth => {
                let n = neighbours.len() as f64;
                let mean: f64 = neighbours
                    .map(|pn| (2.0 * pc * pn / (pc * pc + pn * pn)).powi(-4))
                    .sum::<f64>()
                    / n;
                mean.powf(-0.25).min(1.0)
            }
        }
    }

    /// ω_f of an internal face from its two cells' values.
    fn face(self, o: f64, n: f64) -> f64 {
        match self {
            Self::Min => o.min(n),
            Self::Smooth => 2.0 * o * n / (o + n),
        }
    }
}

/// The anti-diffusion control of HLLC and AUSM+-up (`[flow] shock_sensor`,
/// `hll_share`). The default, `Min` with no share, is the control as it was before
/// the keys existed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AntiDiffusion {
    pub sensor: ShockSensor,
    /// The smooth-flow HLL share s ∈ [0, 1): ω_f is scaled by (1 − s)^⅓.
    pub hll_share: f64,
}

/// The face values ω_f of `control` into `face` (every face, boundary ones from
/// their owner), with the cell values in `cell`.
pub fn face_pressure_sensor(
    mesh: &FluidMesh,
    d: &Discretization,
    (prim, ghost): (&[Prim], &[Prim]),
    control: AntiDiffusion,
    cell: &mut [f64],
    face: &mut [f64],
) {
    let sensor = control.sensor;
    cell.par_iter_mut().enumerate().for_each(|(c, w)| {
        let faces = mesh.cell_faces(c).iter();
        *w = sensor.cell(
            prim[c].p,
            faces.map(|&f| across(mesh, d, prim, ghost, f, c).p),
        );
    });
    let scale = (1.0 - control.hll_share).cbrt();
    face.par_iter_mut().enumerate().for_each(|(f, w)| {
        let o = cell[mesh.owner[f]];
        let raw = if f < d.n_internal {
            sensor.face(o, cell[mesh.neighbour[f]])
        } else {
            o
        };
        *w = scale * raw;
    });
}

/// ω_f of face `f` as `flux` reads it: `face[f]` ([`face_pressure_sensor`]) for the
/// fluxes with the anti-diffusion control, 1 for the others (which ignore ω; their
/// `face` is not looked up).
#[inline]
pub fn flux_face_sensor(flux: FluxScheme, face: &[f64], f: usize) -> f64 {
    if flux.uses_shock_sensor() {
        face[f]
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::BoundaryKind;
    use crate::mesh::structured_hex;
    use crate::Vec3;

    /// The cell and face values of `sensor` with `hll_share` on a 4-cell row with
    /// a pressure step of 5 between cells 1 and 2 (symmetry all round).
    fn row(sensor: ShockSensor, hll_share: f64) -> (FluidMesh, Discretization, Vec<f64>, Vec<f64>) {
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
        let (mut cell, mut face) = (vec![0.0; 4], vec![0.0; mesh.n_faces()]);
        let control = AntiDiffusion { sensor, hll_share };
        face_pressure_sensor(&mesh, &d, (&prim, &ghost), control, &mut cell, &mut face);
        (mesh, d, cell, face)
    }

    /// `Min`: the two cells at the step see 1/5, the end cells 1; every internal
    /// face touches a step cell (1/5), and so do the step cells' boundary faces, the
    /// end cells' ones do not.
    #[test]
    fn min_sensor_is_the_smallest_pressure_ratio_around_a_cell() {
        let (mesh, d, cell, face) = row(ShockSensor::Min, 0.0);
        assert_eq!(cell, vec![1.0, 0.2, 0.2, 1.0]);
        for (f, w) in face.iter().enumerate() {
            let outer = f >= d.n_internal && [0, 3].contains(&mesh.owner[f]);
            assert_eq!(*w, if outer { 1.0 } else { 0.2 }, "face {f}");
        }
    }

    /// `Smooth`: a step cell has one face with r = 2·5/26 = 5/13 among its six, so
    /// ω = ((5 + (13/5)⁴)/6)^(−¼); the end cells are 1. The face between the step
    /// cells is their common value; the face between an end cell and a step cell is
    /// the harmonic mean 2ω/(1 + ω).
    #[test]
    fn smooth_sensor_is_a_power_mean_of_the_face_ratios() {
        let (mesh, d, cell, face) = row(ShockSensor::Smooth, 0.0);
        let step = ((5.0 + (13.0f64 / 5.0).powi(4)) / 6.0).powf(-0.25);
        for (c, expect) in [1.0, step, step, 1.0].into_iter().enumerate() {
            assert!((cell[c] - expect).abs() < 1e-14, "cell {c}: {}", cell[c]);
        }
        for (f, w) in face.iter().enumerate().take(d.n_internal) {
            let pair = (
                mesh.owner[f].min(mesh.neighbour[f]),
                mesh.owner[f].max(mesh.neighbour[f]),
            );
            let expect = if pair == (1, 2) {
                step
            } else {
                2.0 * step / (1.0 + step)
            };
            assert!((w - expect).abs() < 1e-14, "face {f}: {w}");
        }
    }

    /// The smooth-flow HLL share s scales every face value by (1 − s)^⅓, so the
    /// anti-diffusion weight ω³ of uniform flow is 1 − s.
    #[test]
    fn hll_share_caps_the_antidiffusion_weight() {
        for sensor in [ShockSensor::Min, ShockSensor::Smooth] {
            let (_, _, _, plain) = row(sensor, 0.0);
            let (mesh, d, _, shared) = row(sensor, 0.75);
            let end_face = (d.n_internal..mesh.n_faces())
                .find(|&f| mesh.owner[f] == 0)
                .unwrap();
            assert!(
                (shared[end_face].powi(3) - 0.25).abs() < 1e-14,
                "{sensor:?}"
            );
            for (a, b) in plain.iter().zip(&shared) {
                assert!((b / a - 0.25f64.cbrt()).abs() < 1e-14, "{sensor:?}");
            }
        }
    }
}
