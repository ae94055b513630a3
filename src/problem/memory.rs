//! The memory check before allocation: the meshes a case asks for are sized from
//! their parameters (built-in meshers) and the peak memory is estimated with the
//! calibrated constants of [`crate::resources`]; a run that would not fit in the
//! machine's available memory is refused up front, with the estimate and the
//! presets that would fit.

use crate::case::{Case, FlowSpec, MeshPreset};
use crate::flow::TimeScheme;
use crate::mesh::rod_solid::RodSolidResolution;
use crate::resources::{
    available_memory_bytes, estimate_motion_bytes, estimate_solid_bytes,
    estimate_solid_iterative_bytes, estimate_solid_mixed_bytes, MemoryEstimate,
};
use crate::solid::SolverKind;

/// Flow solver state, work arrays and the fluid mesh per cell, bytes: Newton keeps
/// the assembled block Jacobian with its ILU factor and 31 Krylov vectors in single
/// precision; its end-game's half-slope Jacobian (24.6 blocks per row against 7 for
/// the first-order one) sets the peak of `aerorod flow`: 1.20 GB on the medium rod
/// and 9.56 GB on the fine, 5.0 kB per cell (0.73 and 5.87 GB, 3.1 kB per cell,
/// with the first-order Jacobian alone); the other schemes keep a few state arrays
/// (≈ 2 kB per cell).
fn flow_bytes_per_cell(flow: &FlowSpec) -> f64 {
    let half_slope = !flow.model.is_viscous() && flow.numerics(1.0).half_slope_serves();
    match flow.time_scheme {
        TimeScheme::Newton if half_slope => 5.0e3,
        TimeScheme::Newton => 3.1e3,
        _ => 2e3,
    }
}

/// TET10 DOFs of the built-in solid mesh: (n_core + 1)² + 4 n_core n_radial
/// vertices per section, n_axial + 1 sections, ≈ 7 TET10 nodes per vertex
/// (vertex plus edge midpoints), 3 DOFs a node (17.8 k on coarse: within 5 %).
pub fn solid_dofs(r: &RodSolidResolution) -> usize {
    let section = (r.n_core + 1).pow(2) + 4 * r.n_core * r.n_radial;
    21 * section * (r.n_axial + 1)
}

/// Which parts of a case a command builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Parts {
    pub flow: bool,
    pub solid: bool,
    pub motion: bool,
}

/// The estimate for `case` (parts read from files are not counted: their size is
/// only known once read).
pub fn estimate(case: &Case, parts: Parts) -> MemoryEstimate {
    let s = &case.spec;
    let cells = if s.mesh.fluid.is_none() {
        case.fluid_params().cell_count()
    } else {
        0
    };
    let dofs = match (&s.mesh.solid, s.solid.resolution()) {
        (None, Some(r)) => solid_dofs(&r),
        _ => 0,
    };
    let on = |b: bool, v: f64| if b { v } else { 0.0 };
    let solid = match s.solid.solver.resolve(dofs) {
        SolverKind::Iterative => estimate_solid_iterative_bytes(dofs),
        SolverKind::Mixed => estimate_solid_mixed_bytes(dofs),
        _ => estimate_solid_bytes(dofs),
    };
    MemoryEstimate {
        flow: on(parts.flow, flow_bytes_per_cell(&s.flow) * cells as f64),
        mesh_motion: on(parts.motion, estimate_motion_bytes(cells)),
        solid: on(parts.solid && dofs > 0, solid),
    }
}

/// Refuses `case` when the estimate of `parts` exceeds the available memory.
pub fn check(case: &Case, parts: Parts) -> Result<MemoryEstimate, String> {
    let e = estimate(case, parts);
    let Some(available) = available_memory_bytes() else {
        return Ok(e);
    };
    if e.fits_in(available) {
        return Ok(e);
    }
    let fits = |fluid: MeshPreset, solid: &str| {
        let mut c = case.clone();
        c.spec.mesh.preset = fluid;
        c.spec.solid.mesh = solid.to_string();
        (
            c.spec.solid.n_core,
            c.spec.solid.n_radial,
            c.spec.solid.n_axial,
        ) = (None, None, None);
        estimate(&c, parts).fits_in(available)
    };
    let suggestion = [
        (MeshPreset::Fine, "fine"),
        (MeshPreset::Medium, "medium"),
        (MeshPreset::Coarse, "coarse"),
    ]
    .into_iter()
    .flat_map(|(f, _)| ["fine", "medium", "coarse"].map(move |s| (f, s)))
    .find(|(f, s)| fits(*f, s))
    .map_or("no preset fits either".to_string(), |(f, s)| {
        format!(
            "[mesh] preset = \"{}\" with [solid] mesh = \"{s}\" would fit",
            f.name()
        )
    });
    Err(format!(
        "{}: this run needs an estimated {:.1} GB (flow {:.1}, mesh motion {:.1}, solid {:.1}) but {:.1} GB are available; {suggestion}",
        case.file.display(),
        1.1 * e.total() / 1e9,
        e.flow / 1e9,
        e.mesh_motion / 1e9,
        e.solid / 1e9,
        available as f64 / 1e9
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_dofs_of_the_presets_match_the_mesher() {
        // Measured: coarse 17 835 and medium 132 435 DOFs on the paper rod.
        for (name, dofs) in [("coarse", 17_835.0), ("medium", 132_435.0)] {
            let r = RodSolidResolution::preset(name).unwrap();
            let e = solid_dofs(&r) as f64;
            assert!((e / dofs - 1.0).abs() < 0.1, "{name}: {e} vs {dofs}");
        }
    }

    /// The paper case's coupled runs against their measured peaks (docs/scaling.md):
    /// medium fluid + medium solid 2.87 GB, fine + fine 16.96 GB (direct solid by
    /// halves, Newton); the fine run fits a 24 GiB machine with the 10 % margin.
    #[test]
    fn coupled_estimates_match_the_measured_peaks() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/profiled-rod");
        let run = Parts {
            flow: true,
            solid: true,
            motion: true,
        };
        let estimate_of = |fluid: MeshPreset, solid: &str| {
            let mut case = Case::load(&dir).unwrap();
            case.spec.mesh.preset = fluid;
            case.spec.solid.mesh = solid.to_string();
            estimate(&case, run)
        };
        for (fluid, solid, measured) in [
            (MeshPreset::Medium, "medium", 2.87e9),
            (MeshPreset::Fine, "fine", 16.96e9),
        ] {
            let e = estimate_of(fluid, solid).total();
            println!(
                "{solid}: estimate {:.2} GB, measured {:.2} GB",
                e / 1e9,
                measured / 1e9
            );
            assert!((e / measured - 1.0).abs() < 0.1, "{solid}: {e:.3e}");
        }
        assert!(estimate_of(MeshPreset::Fine, "fine").fits_in(22_000_000_000));
    }

    #[test]
    fn iterative_solid_estimate_grows_linearly_and_stays_below_direct_on_fine() {
        let fine = solid_dofs(&RodSolidResolution::preset("fine").unwrap());
        let it = estimate_solid_iterative_bytes(fine);
        assert!((estimate_solid_iterative_bytes(2 * fine) / it - 2.0).abs() < 1e-12);
        assert!(it < estimate_solid_bytes(fine));
    }
}
