//! Mesh core and mesh motion timings on a ~100 k-cell half O-grid block:
//! face-table construction, geometry update (done after every mesh motion),
//! mesh-motion factorisation (once per case) and one motion solve (per
//! coupling iteration); and the `.vtu` encoding of the medium rod's fluid grid
//! with the flow output's eight cell fields (written once per coupling iteration).

use std::f64::consts::PI;

use aerorod::case::MeshPreset;
use aerorod::coupling::mesh_motion::{MeshMotion, MotionSettings};
use aerorod::geometry::Frustum;
use aerorod::io::vtu::{to_vtu_bytes, Field, VtuGrid};
use aerorod::mesh::{rod_fluid_mesh, structured_hex, FluidMesh};
use aerorod::Vec3;
use criterion::{criterion_group, criterion_main, Criterion};

const N: [usize; 3] = [40, 50, 50];

fn annulus() -> FluidMesh {
    structured_hex(
        N,
        |i, j, k| {
            let r = 0.002 * 15f64.powf(i as f64 / N[0] as f64);
            let t = PI * (1.0 - j as f64 / N[1] as f64);
            Vec3::new(0.1 * k as f64 / N[2] as f64, r * t.sin(), r * t.cos())
        },
        ["rod", "farfield", "symmetry", "symmetry", "ends", "ends"],
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("mesh_100k_cells");
    g.sample_size(10);
    g.bench_function("face_table_and_geometry", |b| b.iter(annulus));
    let mut mesh = annulus();
    g.bench_function("update_geometry", |b| {
        b.iter(|| mesh.update_geometry().unwrap())
    });
    let settings = MotionSettings {
        wall: vec!["rod".into()],
        fixed: vec!["farfield".into()],
        slip: vec!["symmetry".into()],
        free: vec!["ends".into()],
        diffusion_exponent: 1.5,
    };
    g.bench_function("mesh_motion_setup", |b| {
        b.iter(|| MeshMotion::new(&mesh, &settings).unwrap())
    });
    let motion = MeshMotion::new(&mesh, &settings).unwrap();
    let wall = vec![Vec3::new(0.0, 0.0, 1e-4); motion.wall_nodes().len()];
    g.bench_function("mesh_motion_solve", |b| {
        b.iter(|| motion.solve(&wall).unwrap())
    });
    g.finish();
}

/// The medium rod's fluid grid with smooth, flow-like cell fields (seven scalars and
/// a vector, as `fluid.vtu` has), encoded as `write_vtu` does before its atomic write.
fn vtu(c: &mut Criterion) {
    let mesh = rod_fluid_mesh(&Frustum::PAPER, &MeshPreset::Medium.params()).expect("mesh");
    let field = |k: f64| -> Vec<f64> {
        mesh.cell_centroid
            .iter()
            .map(|x| 1.0 + (k * 300.0 * x.x).sin() * (k * 500.0 * x.z).cos())
            .collect()
    };
    let velocity: Vec<Vec3> = mesh
        .cell_centroid
        .iter()
        .map(|x| Vec3::new((300.0 * x.y).sin(), 0.1, 1700.0 * (200.0 * x.z).cos()))
        .collect();
    let names = [
        "Density",
        "Pressure",
        "Mach",
        "Temperature",
        "Cp",
        "Entropy",
        "Residual",
    ];
    let grid = names
        .iter()
        .enumerate()
        .fold(VtuGrid::from_fluid(&mesh), |g, (k, name)| {
            g.with_cell_field(Field::scalar(name, field(k as f64 + 1.0)))
        })
        .with_cell_field(Field::vector("Velocity", &velocity));
    let mut g = c.benchmark_group(format!("vtu_{}k_cells", mesh.n_cells() / 1000));
    g.sample_size(10);
    g.bench_function("encode_fluid", |b| {
        b.iter(|| to_vtu_bytes(&grid).expect("vtu"))
    });
    g.finish();
}

criterion_group!(benches, bench, vtu);
criterion_main!(benches);
