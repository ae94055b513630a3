//! The iterative solid solver (`[solid] solver = "iterative"`: elasticity AMG +
//! CG, src/solid/solver.rs) on the paper rod, clamped–clamped under the
//! quasi-steady cross-flow load of 890 N: the AMG set-up and the static solve.
//! Preset from `AEROROD_BENCH_SOLID_PRESET` (default `fine`, ≈ 0.44 M DOFs; its
//! set-up alone took 172 s under load, so criterion's minimum of 10 samples runs
//! for most of an hour there: use `medium` for a quick look).
//! Run: `cargo bench --bench solid_iterative`.

use criterion::{criterion_group, criterion_main, Criterion};

use aerorod::geometry::Frustum;
use aerorod::mesh::{rod_solid_mesh, RodSolidResolution};
use aerorod::solid::{loads, Constraint, Isotropic, IterativeSolver, SolidModel, SolidSupport};

fn bench(c: &mut Criterion) {
    let rod = Frustum::PAPER;
    let preset = std::env::var("AEROROD_BENCH_SOLID_PRESET").unwrap_or_else(|_| "fine".into());
    let res = RodSolidResolution::preset(&preset).expect("preset coarse, medium or fine");
    let mesh = rod_solid_mesh(&rod, res).expect("mesh");
    let mat = Isotropic::new(200e9, 0.3, 7850.0).expect("steel");
    let mut f = vec![0.0; mesh.dofs()];
    loads::add_newtonian_crossflow(&mesh, &mesh.face_sets["wall"], 890.0, &mut f).expect("load");
    let support = Constraint::for_support(&mesh, SolidSupport::ClampedClamped).expect("support");
    let model = SolidModel::assemble(&mesh, mat).expect("assembly");
    let kc = model.constrained_stiffness(&support).expect("constraint");
    let mut g = c.benchmark_group(format!(
        "solid_iterative_{preset}_{}k_dofs",
        mesh.dofs() / 1000
    ));
    g.sample_size(10);
    g.bench_function("amg_setup", |b| {
        b.iter(|| {
            IterativeSolver::new(&model, kc.clone(), &support, Default::default())
                .expect("amg")
                .bytes()
        })
    });
    let solver =
        IterativeSolver::new(&model, kc.clone(), &support, Default::default()).expect("amg");
    g.bench_function("static_solve", |b| {
        b.iter(|| {
            model
                .solve_static(&support, &kc, &solver, &f)
                .expect("solve")
                .strain_energy
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
