//! Cost of one second-order residual evaluation and one implicit (LU-SGS) iteration
//! of the Euler solver on 1 and 2 threads, on the built-in rod mesher's medium
//! preset for the paper rod (`cases/profiled-rod`: half mesh, 241 920 hexahedra;
//! issue 5), at a perturbed impulsive start (see below). Reported per cell: time /
//! 241 920. The implicit iteration is run in the multicolour block order
//! (`lusgs_blocks`, the solver's) and, for comparison, in the natural cell order
//! (`lusgs_sequential`, one block: the order before the parallel sweeps), and the
//! LU-SGS sweep alone likewise; and one Newton–Krylov iteration in its parts
//! (Jacobian assembly, block ILU(0) factorisation and solve, FGMRES), for Rusanov
//! and for HLL with its defaults (`*_hll`, with its second-order residual), and
//! for Rusanov the half-slope Jacobian's assembly, factorisation and solve
//! (`newton_half_slope_*`).

use std::path::Path;
use std::time::Duration;

use rayon::prelude::*;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};

use aerorod::case::{Case, MeshPreset};
use aerorod::flow::gmres::{Krylov, NewtonSystem};
use aerorod::flow::half_slope::{HalfSlopeJacobian, Linearisation};
use aerorod::flow::ilu::BlockIlu;
use aerorod::flow::jacobian::{BlockMatrix, FirstOrderJacobian, JacobianForm};
use aerorod::flow::lusgs::lusgs;
use aerorod::flow::stepper::local_diagonal;
use aerorod::flow::sweep_order::SweepOrder;
use aerorod::flow::{residual, Cons, Discretization, FlowState, Gas, ResidualOptions, Workspace};
use aerorod::flow::{FlowModel, FluxConstants, FluxScheme, LimiterKind, Numerics, TimeScheme};
use aerorod::mesh::{rod_fluid_mesh, FluidMesh};
use aerorod::problem::flow::flow_settings;
use aerorod::problem::patches::PatchTable;

fn bench(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/profiled-rod");
    let case = Case::load(&dir).expect("paper case");
    let mesh = rod_fluid_mesh(&case.spec.rod.frustum(), &MeshPreset::Medium.params())
        .expect("medium rod mesh");
    let nc = mesh.n_cells();
    let settings = flow_settings(
        &case.spec,
        &PatchTable::by_name(&mesh, FlowModel::Euler).unwrap(),
    );
    let fs = settings.freestream;
    let blocks = Discretization::new(&mesh, |p| settings.boundary_for(p)).unwrap();
    let sequential = Discretization {
        order: SweepOrder::sequential(nc),
        ..blocks.clone()
    };
    // The impulsive start with ρ and ρE of each cell perturbed by up to ±0.1 % (a
    // fixed integer hash of the cell index), so that R and ΔU are non-zero in every
    // cell, as in the shock layer and wake of a developing solution: at the bare
    // impulsive start ΔU vanishes in most of the domain and the sweeps skip it.
    let mut state = FlowState::impulsive(&mesh, &fs, "rod");
    for (c, u) in state.cons.iter_mut().enumerate() {
        let hash = (c as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
        let r = 1.0 + 1e-3 * (2.0 * hash as f64 / (1u64 << 24) as f64 - 1.0);
        u[0] *= r;
        u[4] *= r;
    }
    let opt = ResidualOptions {
        flux: settings.numerics.flux,
        second_order: true,
        limiter: Default::default(),
        limiter_k: settings.numerics.limiter_k,
        freeze_limiter: false,
        anti_diffusion: Default::default(),
        l_ref: settings.numerics.limiter_length,
        inf: fs.prim,
        flux_constants: aerorod::flow::FluxConstants::exact(fs.mach),
        viscous: None,
    };
    let p = Problem {
        mesh: &mesh,
        gas: fs.gas,
        opt,
        u: &state.cons,
    };
    let mut ws = Workspace::new(&mesh);
    let mut bufs = Buffers {
        du: vec![[0.0; 5]; nc],
        rhs: vec![[0.0; 5]; nc],
        diag: vec![0.0; nc],
    };
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let group = format!("flow_rod_medium_{nc}_cells_{threads}_threads");
        let mut g = c.benchmark_group(&group);
        g.sample_size(10)
            .sampling_mode(SamplingMode::Flat)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(5));
        // Work per thread, little affected by other processes on the machine: CPU
        // time of each pool thread over 3 runs. The sum is the total work; the
        // largest share is a lower bound of the wall time on idle cores. Equal shares
        // alone do not prove concurrency (a sequential pass may move between
        // threads), and idle rayon threads spin a little before sleeping.
        let profile = |name: &str, run: &mut (dyn FnMut() + Send)| {
            let cpu0 = pool.broadcast(|_| thread_cpu_ms());
            for _ in 0..3 {
                pool.install(&mut *run);
            }
            let cpu1 = pool.broadcast(|_| thread_cpu_ms());
            let share: Vec<String> = cpu0
                .iter()
                .zip(&cpu1)
                .map(|(a, b)| format!("{:.3}", (b - a) / 3.0 * 1e3 / nc as f64))
                .collect();
            eprintln!(
                "{group}/{name} CPU time: [{}] us/cell per pool thread",
                share.join(", ")
            );
        };
        g.bench_function("residual_second_order", |b| {
            b.iter(|| pool.install(|| residual(&mesh, &blocks, &p.gas, &p.opt, p.u, &mut ws)))
        });
        profile("residual_second_order", &mut || {
            residual(&mesh, &blocks, &p.gas, &p.opt, p.u, &mut ws)
        });
        for (name, d) in [
            ("implicit_iteration_lusgs_blocks", &blocks),
            ("implicit_iteration_lusgs_sequential", &sequential),
        ] {
            g.bench_function(name, |b| {
                b.iter(|| pool.install(|| implicit_iteration(&p, d, &mut ws, &mut bufs)))
            });
            profile(name, &mut || implicit_iteration(&p, d, &mut ws, &mut bufs));
        }
        // The LU-SGS sweep alone (b, D and λ|S| from the last implicit iteration).
        for (name, d) in [
            ("lusgs_sweep_blocks", &blocks),
            ("lusgs_sweep_sequential", &sequential),
        ] {
            g.bench_function(name, |b| {
                b.iter(|| pool.install(|| sweep(&p, d, &ws, &mut bufs)))
            });
            profile(name, &mut || sweep(&p, d, &ws, &mut bufs));
        }
        newton_parts(&mut g, "rusanov", &pool, &p, &blocks, &mut ws, &mut bufs);
        // HLL with its own defaults (van Albada, live; smooth wave speeds), whose
        // Jacobian blocks are not Rusanov's.
        let hll = Problem {
            opt: ResidualOptions {
                flux: FluxScheme::Hll,
                limiter: LimiterKind::VanAlbada,
                flux_constants: FluxConstants {
                    wave_speed_smoothing: Numerics::default_wave_speed_smoothing(FluxScheme::Hll),
                    ..p.opt.flux_constants
                },
                ..p.opt
            },
            ..p
        };
        g.bench_function("residual_second_order_hll", |b| {
            b.iter(|| pool.install(|| residual(&mesh, &blocks, &hll.gas, &hll.opt, hll.u, &mut ws)))
        });
        newton_parts(&mut g, "hll", &pool, &hll, &blocks, &mut ws, &mut bufs);
        g.finish();
    }
}

/// One Newton–Krylov iteration in its parts (CFL 10³): the assembly of the
/// first-order block Jacobian, its block ILU(0), one preconditioner application,
/// and one FGMRES(30) solve to 10⁻² with matrix-free second-order products.
fn newton_parts(
    g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    flux: &str,
    pool: &rayon::ThreadPool,
    p: &Problem,
    d: &Discretization,
    ws: &mut Workspace,
    b: &mut Buffers,
) {
    let mesh = p.mesh;
    pool.install(|| residual(mesh, d, &p.gas, &p.opt, p.u, ws));
    let lam_sum = |extra: f64| -> Vec<f64> {
        let mut v = vec![0.0; mesh.n_cells()];
        local_diagonal(mesh, &ws.face_lambda, 1e3, extra, &mut v);
        v
    };
    let (time_diag, weight) = (lam_sum(0.0), lam_sum(0.5));
    let scale = [1.0, 1787.0, 1787.0, 1787.0, 2.1e6];
    let mut jac = FirstOrderJacobian::new(mesh, d);
    // The preconditioner's form of the flux's Newton defaults.
    let form = JacobianForm::of(&Numerics::euler_defaults(p.opt.flux, TimeScheme::Newton));
    let assemble = |jac: &mut FirstOrderJacobian| {
        let o = &p.opt;
        jac.assemble(
            mesh,
            d,
            &p.gas,
            o.flux,
            form,
            &o.inf,
            o.flux_constants,
            &scale,
            p.u,
            &ws.face_sensor,
            &time_diag,
            None,
        )
    };
    g.bench_function(format!("newton_jacobian_assembly_{flux}"), |bch| {
        bch.iter(|| pool.install(|| assemble(&mut jac)))
    });
    let (ilu, lu) = ilu_parts(
        g,
        &format!("newton_ilu0_{{}}_{flux}"),
        pool,
        &jac.matrix,
        &ws.residual,
        &mut b.du,
    );
    let mut krylov = Krylov::new(mesh, 30);
    let rhs = ws.residual.clone();
    let sys = NewtonSystem {
        mesh,
        disc: d,
        gas: &p.gas,
        jacobian: &p.opt,
        u: p.u,
        res: &rhs,
        base: &rhs,
        time_diag: &time_diag,
        diag: &weight,
        scale,
    };
    g.bench_function(format!("newton_fgmres30_{flux}"), |bch| {
        bch.iter(|| {
            pool.install(|| {
                let mut pre = |v: &[Cons], z: &mut [Cons]| ilu.solve(&lu, v, z);
                krylov.solve(&sys, ws, 1e-2, 0, &mut b.du, &mut pre)
            })
        })
    });
    if p.opt.limiter == LimiterKind::Venkatakrishnan {
        // R(U) again: the products of the solve left their states in `ws`.
        let o = &p.opt;
        pool.install(|| residual(mesh, d, &p.gas, o, p.u, ws));
        let form = JacobianForm {
            rusanov_share: 0.0,
            dissipation: 1.0,
        };
        let lin = Linearisation::new(mesh, d, &p.gas, o, form, &scale, ws);
        half_slope_parts(g, flux, pool, &lin, &time_diag, &mut b.du);
    }
}

/// The half-slope Jacobian's parts (the end-game preconditioner) at the state of
/// `lin`: assembly on the two-ring pattern, block ILU(0) factorisation and one
/// application.
fn half_slope_parts(
    g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    flux: &str,
    pool: &rayon::ThreadPool,
    lin: &Linearisation,
    time_diag: &[f64],
    du: &mut [Cons],
) {
    let mut jac = HalfSlopeJacobian::new(lin.mesh, lin.d);
    g.bench_function(format!("newton_half_slope_assembly_{flux}"), |bch| {
        bch.iter(|| pool.install(|| jac.assemble(lin, time_diag)))
    });
    let name = format!("newton_half_slope_ilu0_{{}}_{flux}");
    ilu_parts(g, &name, pool, &jac.matrix, &lin.ws.residual, du);
}

/// The block ILU(0) of `a`: its factorisation and one application to `rhs`, timed
/// as `name` with `{}` replaced by `factor` and `solve`. Returns the factors.
fn ilu_parts(
    g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    name: &str,
    pool: &rayon::ThreadPool,
    a: &BlockMatrix,
    rhs: &[Cons],
    du: &mut [Cons],
) -> (BlockIlu, BlockMatrix) {
    let mut ilu = BlockIlu::new(a);
    let mut lu = a.clone();
    g.bench_function(name.replace("{}", "factor"), |bch| {
        bch.iter(|| {
            lu.val.copy_from_slice(&a.val);
            pool.install(|| ilu.factor(&mut lu))
        })
    });
    g.bench_function(name.replace("{}", "solve"), |bch| {
        bch.iter(|| pool.install(|| ilu.solve(&lu, rhs, du)))
    });
    (ilu, lu)
}

/// The fixed inputs of the iteration.
struct Problem<'a> {
    mesh: &'a FluidMesh,
    gas: Gas,
    opt: ResidualOptions,
    u: &'a [Cons],
}

/// Per-cell arrays of the implicit step (allocated once).
struct Buffers {
    du: Vec<Cons>,
    rhs: Vec<Cons>,
    diag: Vec<f64>,
}

/// One implicit iteration as the solver does it: R(U), D_i = Σ λ|S| (1/CFL + ½) at
/// CFL 50, b = −R, one LU-SGS sweep in `d.order`.
fn implicit_iteration(p: &Problem, d: &Discretization, ws: &mut Workspace, b: &mut Buffers) {
    let mesh = p.mesh;
    residual(mesh, d, &p.gas, &p.opt, p.u, ws);
    let ws = &*ws;
    b.diag
        .par_iter_mut()
        .zip(b.rhs.par_iter_mut())
        .enumerate()
        .for_each(|(c, (dc, bc))| {
            let s: f64 = mesh.cell_faces(c).iter().map(|&f| ws.face_lambda[f]).sum();
            *dc = s * (1.0 / 50.0 + 0.5);
            *bc = ws.residual[c].map(|x| -x);
        });
    sweep(p, d, ws, b);
}

/// One LU-SGS sweep in `d.order` for the current b and D.
fn sweep(p: &Problem, d: &Discretization, ws: &Workspace, b: &mut Buffers) {
    lusgs(
        p.mesh,
        d,
        &p.gas,
        p.u,
        &b.rhs,
        &ws.face_lambda,
        &b.diag,
        1,
        &mut b.du,
    );
}

/// CPU time of the calling thread, ms (Linux `/proc/thread-self/schedstat`; NaN
/// elsewhere).
fn thread_cpu_ms() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-6)
}

criterion_group!(benches, bench);
criterion_main!(benches);
