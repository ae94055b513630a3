//! Mesh-motion set-up (assembly + two multigrid hierarchies) and one solve (three
//! AMG-preconditioned CG solves) on the medium rod fluid preset (242 k cells),
//! from zero (`solve`) and warm-started, as the next coupling iteration does, from
//! the field of a wall motion 10 % smaller and without its 5 % asymmetric part
//! (`solve_warm`: a change of shape, not only of amplitude, which the scaled
//! guess would absorb exactly).
//! Run: `cargo bench --bench mesh_motion`.

use aerorod::case::MeshPreset;
use aerorod::coupling::mesh_motion::MeshMotion;
use aerorod::flow::FlowModel;
use aerorod::geometry::Frustum;
use aerorod::mesh::rod_fluid_mesh;
use aerorod::problem::PatchTable;
use aerorod::Vec3;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let rod = Frustum::PAPER;
    let mesh = rod_fluid_mesh(&rod, &MeshPreset::Medium.params()).expect("mesh");
    let settings = PatchTable::by_name(&mesh, FlowModel::Euler)
        .unwrap()
        .motion_settings(1.5);
    let mut g = c.benchmark_group(format!("mesh_motion_{}k_cells", mesh.n_cells() / 1000));
    g.sample_size(10);
    g.bench_function("setup", |b| {
        b.iter(|| MeshMotion::new(&mesh, &settings).expect("motion"))
    });
    let motion = MeshMotion::new(&mesh, &settings).expect("motion");
    // A 0.5 mm (× scale) parabolic bend, plus `asymmetric` × ξ²(1 − ξ), with a
    // little axial and lateral motion.
    let bend = |scale: f64, asymmetric: f64| -> Vec<Vec3> {
        motion
            .wall_nodes()
            .iter()
            .map(|&v| {
                let xi = (mesh.nodes[v].x / rod.length).clamp(0.0, 1.0);
                let w = 2e-3 * xi * (1.0 - xi) * (scale + asymmetric * xi);
                Vec3::new(1e-2 * w, 0.1 * w, w)
            })
            .collect()
    };
    let wall = bend(1.0, 0.05);
    g.bench_function("solve", |b| b.iter(|| motion.solve(&wall).expect("solve")));
    let previous = motion.solve(&bend(1.0 / 1.1, 0.0)).expect("solve");
    g.bench_function("solve_warm", |b| {
        b.iter(|| motion.solve_from(&wall, Some(&previous)).expect("solve"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
