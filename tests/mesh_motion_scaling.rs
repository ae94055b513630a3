//! Mesh motion at scale on the paper rod's fluid presets: the multigrid-
//! preconditioned CG must need a bounded number of iterations under refinement
//! (at most 1.5× from one preset to the next; smoothed aggregation is
//! mesh-independent in theory). Heavy: run with
//! `cargo test --release --test mesh_motion_scaling -- --ignored --nocapture`.

use aerorod::case::MeshPreset;
use aerorod::coupling::mesh_motion::{MeshMotion, MotionStats};
use aerorod::flow::FlowModel;
use aerorod::geometry::Frustum;
use aerorod::mesh::rod_fluid_mesh;
use aerorod::problem::PatchTable;
use aerorod::Vec3;

const ROD: Frustum = Frustum::PAPER;

/// Cold and warm iterations of one preset: a 0.5 mm parabolic bend, then the next
/// coupling iteration's 10 % larger one warm-started from the first (a change of
/// amplitude only, which the scaled guess absorbs); also printed: a warm start
/// when the shape changes too (plus 5 % of an asymmetric mode ξ²(1 − ξ)).
fn iterations(preset: MeshPreset) -> (MotionStats, MotionStats) {
    let mesh = rod_fluid_mesh(&ROD, &preset.params()).unwrap();
    let motion = MeshMotion::new(
        &mesh,
        &PatchTable::by_name(&mesh, FlowModel::Euler)
            .unwrap()
            .motion_settings(1.5),
    )
    .unwrap();
    let shape = |scale: f64, asymmetric: f64| -> Vec<Vec3> {
        motion
            .wall_nodes()
            .iter()
            .map(|&v| {
                let xi = (mesh.nodes[v].x / ROD.length).clamp(0.0, 1.0);
                let w = xi * (1.0 - xi) * (scale + asymmetric * xi);
                Vec3::new(0.0, 0.0, 2e-3 * w)
            })
            .collect()
    };
    let bend = |scale: f64| shape(scale, 0.0);
    let (d, cold) = motion.solve_from(&bend(1.0), None).unwrap();
    let (_, warm) = motion.solve_from(&bend(1.1), Some(&d)).unwrap();
    let (_, reshaped) = motion.solve_from(&shape(1.1, 0.05), Some(&d)).unwrap();
    let s = motion.setup();
    println!(
        "{}: {} cells, unknowns {:?}, levels {:?}, complexity {:.2?}, {:.0} MB; set-up {:.2} s \
         (diffusivity {:.2}, assembly {:.2}, multigrid {:.2}); cold {:?} in {:.2} s, warm {:?} in \
         {:.2} s, warm with a new shape {:?} in {:.2} s; peak RSS {:.0} MB",
        preset.name(),
        mesh.n_cells(),
        s.unknowns,
        s.levels,
        s.operator_complexity,
        s.bytes as f64 / 1e6,
        s.diffusivity_s + s.assembly_s + s.multigrid_s,
        s.diffusivity_s,
        s.assembly_s,
        s.multigrid_s,
        cold.iterations,
        cold.time_s,
        warm.iterations,
        warm.time_s,
        reshaped.iterations,
        reshaped.time_s,
        aerorod::resources::peak_memory_bytes().unwrap_or(0) as f64 / 1e6
    );
    assert!(max_iterations(&reshaped) <= max_iterations(&cold));
    (cold, warm)
}

fn max_iterations(s: &MotionStats) -> usize {
    s.iterations.into_iter().max().unwrap_or(0)
}

/// The acceptance: at most 1.5× the coarse iterations on a finer preset.
fn assert_bounded_growth(coarse: &MotionStats, finer: &MotionStats) {
    assert!(
        max_iterations(finer) as f64 <= 1.5 * max_iterations(coarse) as f64,
        "{coarse:?} -> {finer:?}"
    );
}

#[test]
#[ignore = "builds the medium fluid mesh (242 k cells): about a minute"]
fn cg_iterations_stay_bounded_from_coarse_to_medium() {
    let (coarse, coarse_warm) = iterations(MeshPreset::Coarse);
    let (medium, medium_warm) = iterations(MeshPreset::Medium);
    assert_bounded_growth(&coarse, &medium);
    assert!(max_iterations(&coarse_warm) <= max_iterations(&coarse));
    assert!(max_iterations(&medium_warm) <= max_iterations(&medium));
}

#[test]
#[ignore = "builds the fine fluid mesh (1.94 M cells): several minutes and GBs"]
fn cg_iterations_stay_bounded_on_the_fine_preset() {
    let (coarse, _) = iterations(MeshPreset::Coarse);
    let (fine, _) = iterations(MeshPreset::Fine);
    assert_bounded_growth(&coarse, &fine);
}
