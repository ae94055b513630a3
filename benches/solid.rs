//! Solid FEM on the paper rod, clamped–clamped under the quasi-steady cross-flow
//! load of 890 N: set-up (assembly, nested-dissection ordering + symbolic, numeric
//! Cholesky), the static solve, and six modes by block shift-invert Lanczos on the
//! same factor; and the `mixed` solver's set-up (the single-precision factor of
//! the scaled stiffness) and static solve (CG on it); and the 9-column product
//! K X of the modal iteration (LOBPCG with 6 modes + 3 guard vectors). Preset from `AEROROD_BENCH_SOLID_PRESET` (default `fine`, 12, 3, 60:
//! ≈ 0.44 M DOFs, whose numeric factorization alone takes 2–4 min on the shared
//! machine, so criterion's 10 samples of it run for most of an hour: filter with
//! `-- static_solve six_modes`, or use `medium`).
//! Run: `cargo bench --bench solid`.

use criterion::{criterion_group, criterion_main, Criterion};

use aerorod::geometry::Frustum;
use aerorod::mesh::{rod_solid_mesh, RodSolidResolution};
use aerorod::solid::{loads, Constraint, Isotropic, MixedSolver, SolidModel, SolidSupport};

fn bench(c: &mut Criterion) {
    let rod = Frustum::PAPER;
    let preset = std::env::var("AEROROD_BENCH_SOLID_PRESET").unwrap_or_else(|_| "fine".into());
    let res = RodSolidResolution::preset(&preset).expect("preset coarse, medium or fine");
    let mesh = rod_solid_mesh(&rod, res).expect("mesh");
    let mat = Isotropic::new(200e9, 0.3, 7850.0).expect("steel");
    let mut f = vec![0.0; mesh.dofs()];
    loads::add_newtonian_crossflow(&mesh, &mesh.face_sets["wall"], 890.0, &mut f).expect("load");
    let support = Constraint::for_support(&mesh, SolidSupport::ClampedClamped).expect("support");
    let mut g = c.benchmark_group(format!("solid_{preset}_{}k_dofs", mesh.dofs() / 1000));
    g.sample_size(10);
    g.bench_function("assemble", |b| {
        b.iter(|| SolidModel::assemble(&mesh, mat).expect("assembly").k.len())
    });
    let model = SolidModel::assemble(&mesh, mat).expect("assembly");
    let x: Vec<f64> = (0..9 * mesh.dofs())
        .map(|i| (i as f64 * 0.618).sin())
        .collect();
    let mut y = vec![0.0; x.len()];
    g.bench_function("block_product_9_columns", |b| {
        b.iter(|| model.matvec_block(&model.k, &x, &mut y))
    });
    let kc = model.constrained_stiffness(&support).expect("constraint");
    g.bench_function("assemble+ordering+symbolic", |b| {
        b.iter(|| {
            SolidModel::assemble(&mesh, mat)
                .expect("assembly")
                .prepare_symbolic()
                .expect("symbolic")
        })
    });
    model.prepare_symbolic().expect("symbolic");
    g.bench_function("numeric_factorization", |b| {
        b.iter(|| model.factor(&kc).expect("factor").nnz())
    });
    let factor = model.factor(&kc).expect("factor");
    g.bench_function("static_solve", |b| {
        b.iter(|| {
            model
                .solve_static(&support, &kc, &factor, &f)
                .expect("solve")
                .strain_energy
        })
    });
    g.bench_function("six_modes", |b| {
        b.iter(|| {
            model
                .modes(&support, &kc, &factor, 6)
                .expect("modes")
                .frequencies_hz[0]
        })
    });
    drop(factor);
    g.bench_function("mixed_factorization", |b| {
        b.iter(|| MixedSolver::new(&model, kc.clone()).expect("mixed").nnz())
    });
    let mixed = MixedSolver::new(&model, kc.clone()).expect("mixed");
    g.bench_function("mixed_static_solve", |b| {
        b.iter(|| {
            model
                .solve_static(&support, &kc, &mixed, &f)
                .expect("solve")
                .strain_energy
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
