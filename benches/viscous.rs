//! Cost of one second-order residual evaluation of the Euler solver and of the same
//! residual with the laminar and the SA viscous fluxes (issue 7: viscous cost
//! relative to Euler), on 1 and 2 threads, on a 3-D polar block around a cylinder
//! (48 × 72 × 24 = 82 944 hexahedra). Reported per cell: time / 82 944. The Euler
//! implicit iteration on the medium rod mesh is in `benches/flow.rs`.

use std::f64::consts::PI;

use criterion::{criterion_group, criterion_main, Criterion};

use aerorod::flow::FlowModel;
use aerorod::flow::{
    residual, BoundaryKind, Discretization, FlowState, FluxScheme, Freestream, Gas,
    ResidualOptions, Transport, Workspace,
};
use aerorod::mesh::{structured_hex, FluidMesh};
use aerorod::problem::patches::default_condition;
use aerorod::Vec3;

fn mesh() -> FluidMesh {
    let radius = 0.002;
    let r_out = |t: f64| radius * (2.0 + 2.5 * (1.0 + t.cos()));
    structured_hex(
        [48, 72, 24],
        |i, j, k| {
            let t = PI * j as f64 / 72.0;
            let s = i as f64 / 48.0;
            let r = radius + (r_out(t) - radius) * ((1.5 * s).exp() - 1.0) / (1.5f64.exp() - 1.0);
            Vec3::new(r * t.cos(), r * t.sin(), 0.1 * radius * k as f64)
        },
        [
            "rod", "farfield", "symmetry", "symmetry", "symmetry", "symmetry",
        ],
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let mesh = mesh();
    let nc = mesh.n_cells();
    let fs = Freestream::new(Gas::new(1.4, 287.05), 5.253, 101325.0, 288.15, Vec3::x());
    let d = Discretization::new(&mesh, |n| default_condition(n, FlowModel::Euler)).unwrap();
    let state = FlowState::impulsive(&mesh, &fs, "rod");
    let opt = ResidualOptions {
        flux: FluxScheme::default(),
        second_order: true,
        limiter: Default::default(),
        limiter_k: 0.3,
        freeze_limiter: false,
        anti_diffusion: Default::default(),
        l_ref: 0.004,
        inf: fs.prim,
        flux_constants: aerorod::flow::FluxConstants::exact(fs.mach),
        viscous: None,
    };
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut ws = Workspace::new(&mesh);
        let mut g = c.benchmark_group(format!("viscous_{nc}_cells_{threads}_threads"));
        g.sample_size(10);
        g.bench_function("residual_second_order", |b| {
            b.iter(|| pool.install(|| residual(&mesh, &d, &fs.gas, &opt, &state.cons, &mut ws)))
        });
        // The same residual with the viscous fluxes (no-slip rod), laminar and with
        // the SA eddy viscosity (ν̃ = 3 ν∞ everywhere).
        let dv = Discretization::new(&mesh, |n| {
            if n == "rod" {
                Some(BoundaryKind::NoSlipWall)
            } else {
                default_condition(n, FlowModel::Euler)
            }
        })
        .unwrap();
        let vopt = ResidualOptions {
            viscous: Some(Transport::default()),
            ..opt
        };
        let mut wv = Workspace::new(&mesh);
        g.bench_function("residual_second_order_laminar", |b| {
            b.iter(|| pool.install(|| residual(&mesh, &dv, &fs.gas, &vopt, &state.cons, &mut wv)))
        });
        let nu_inf = Transport::default().viscosity(288.15) / fs.prim.rho;
        wv.nu_tilde = vec![3.0 * nu_inf; nc];
        g.bench_function("residual_second_order_rans_sa", |b| {
            b.iter(|| pool.install(|| residual(&mesh, &dv, &fs.gas, &vopt, &state.cons, &mut wv)))
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
