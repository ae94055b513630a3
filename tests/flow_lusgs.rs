//! The parallel LU-SGS ordering (`aerorod::flow::sweep_order`, used by
//! `aerorod::flow::lusgs`): the block colouring is proper, the parallel sweeps solve
//! the implicit system to the same answer as the natural-order sweeps, and they do
//! not depend on the number of threads.
//!
//! Study (ignored; run once per thread count, one test at a time):
//! `RAYON_NUM_THREADS=1 cargo test --release --test flow_lusgs -- --ignored --test-threads=1 --nocapture`
//! prints iterations to the 1e-6 residual drop and wall time of first-order Rusanov
//! on the coarse paper-rod mesh and on the cylinder slab, LU-SGS and GMRES.

mod flow_common;

use std::path::Path;

use aerorod::case::{Case, MeshPreset};
use aerorod::flow::lusgs::lusgs;
use aerorod::flow::sweep_order::{SweepOrder, MAX_BLOCKS};
use aerorod::flow::FlowModel;
use aerorod::flow::{
    residual, solve, BoundaryKind, Cons, Discretization, FlowSettings, FlowState, FluxScheme,
    Numerics, ResidualOptions, TimeScheme, Workspace,
};
use aerorod::mesh::{rod_fluid_mesh, FluidMesh};
use aerorod::problem::flow::flow_settings;
use aerorod::problem::patches::{default_condition, PatchTable};
use aerorod::Vec3;
use flow_common::{air, cylinder_slab, mixed_box, settings, Lcg};

/// The blocks tile the cells once, in order, and no internal face joins two
/// different blocks of one colour.
fn assert_proper(mesh: &FluidMesh, order: &SweepOrder) {
    assert_eq!(order.n_cells(), mesh.n_cells());
    let mut next = 0;
    for b in 0..order.n_blocks() {
        let cells = order.cells(b);
        assert_eq!(cells.start, next);
        assert!(!cells.is_empty());
        assert!(cells.clone().all(|c| order.block_of(c) == b));
        assert!(order.colour(b) < order.n_colours());
        next = cells.end;
    }
    assert_eq!(next, mesh.n_cells());
    for f in 0..mesh.n_internal_faces() {
        let (a, c) = (
            order.block_of(mesh.owner[f]),
            order.block_of(mesh.neighbour[f]),
        );
        assert!(a == c || order.colour(a) != order.colour(c), "face {f}");
    }
}

#[test]
fn block_colouring_is_proper() {
    let box_mesh = mixed_box(6, 0.2, "farfield", "farfield");
    let cyl = cylinder_slab(0.002, 24, 36, 1e-4);
    // A gmsh mesh (tetrahedra, prisms, pyramids in gmsh's own numbering).
    let msh = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/hybrid.msh");
    let gm = aerorod::mesh::gmsh::read_fluid_file(&msh).expect("hybrid.msh");
    for mesh in [&box_mesh, &cyl, &gm] {
        for n in [1, 2, 3, 7, MAX_BLOCKS, 1000] {
            let order = SweepOrder::blocks(mesh, n);
            assert_eq!(order.n_blocks(), n.min(MAX_BLOCKS).min(mesh.n_cells()));
            assert_proper(mesh, &order);
        }
        assert_proper(mesh, &SweepOrder::for_mesh(mesh));
    }
    // The rod mesher numbers the cells plane by plane along x, so its blocks are
    // slabs each touching only the next: two colours, half the blocks in parallel.
    let rod = rod_coarse(TimeScheme::LuSgs).0;
    let order = SweepOrder::for_mesh(&rod);
    assert_proper(&rod, &order);
    assert_eq!((order.n_blocks(), order.n_colours()), (MAX_BLOCKS, 2));
    assert_eq!(SweepOrder::sequential(10).n_colours(), 1);
}

/// ΔU after `sweeps` LU-SGS sweeps in `order` on `threads` threads, for the cylinder
/// slab at the impulsive start (Rusanov first-order Jacobian, CFL 10) and a random
/// right-hand side b. Also returns the free-stream conservative scales.
fn cylinder_step(order: SweepOrder, sweeps: usize, threads: usize) -> (Vec<Cons>, [f64; 5]) {
    let mesh = cylinder_slab(0.002, 24, 36, 1e-4);
    let fs = air(5.253, 101325.0, 288.15, Vec3::x());
    let bc = |p: &str| match p {
        "cylinder" => Some(BoundaryKind::SlipWall),
        "slab" => Some(BoundaryKind::Symmetry),
        _ => default_condition(p, FlowModel::Euler),
    };
    let mut d = Discretization::new(&mesh, bc).unwrap();
    d.order = order;
    let u = FlowState::impulsive(&mesh, &fs, "cylinder").cons;
    let opt = ResidualOptions {
        flux: FluxScheme::Rusanov,
        second_order: false,
        limiter: Default::default(),
        limiter_k: 5.0,
        freeze_limiter: false,
        anti_diffusion: Default::default(),
        l_ref: 0.002,
        inf: fs.prim,
        flux_constants: aerorod::flow::FluxConstants::exact(fs.mach),
        viscous: None,
    };
    let cfl = 10.0;
    let mut ws = Workspace::new(&mesh);
    residual(&mesh, &d, &fs.gas, &opt, &u, &mut ws);
    let nc = mesh.n_cells();
    let diag: Vec<f64> = (0..nc)
        .map(|c| {
            let s: f64 = mesh.cell_faces(c).iter().map(|&f| ws.face_lambda[f]).sum();
            s * (1.0 / cfl + 0.5)
        })
        .collect();
    // Free-stream conservative scales [ρ, ρV, ρV, ρV, ρE].
    let (rho, rho_v) = (fs.prim.rho, fs.prim.rho * fs.speed());
    let scale = [rho, rho_v, rho_v, rho_v, fs.gas.to_cons(&fs.prim)[4]];
    let mut rng = Lcg(7);
    // b_i = D_i × (1 % of the free stream, random): ΔU of that order.
    let rhs: Vec<Cons> = diag
        .iter()
        .map(|d| std::array::from_fn(|k| 0.01 * scale[k] * d * rng.next()))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut du = vec![[0.0; 5]; nc];
    pool.install(|| {
        lusgs(
            &mesh,
            &d,
            &fs.gas,
            &u,
            &rhs,
            &ws.face_lambda,
            &diag,
            sweeps,
            &mut du,
        )
    });
    (du, scale)
}

/// max_i,k |a_ik − b_ik| / s_k.
fn distance(a: &[Cons], b: &[Cons], s: &[f64; 5]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..5).map(move |k| (x[k] - y[k]).abs() / s[k]))
        .fold(0.0, f64::max)
}

/// Symmetric Gauss–Seidel in any order is a stationary iteration for the same
/// system ΔU_i = (b_i − Σ_j O_ij ΔU_j)/D_i, so the multicolour block order and the
/// natural order converge to the same ΔU; they differ by at most the sum of their
/// distances to it, which for geometric convergence (K ≫ 1) is bounded by the
/// change from K/2 to K sweeps. Without a colour split the two would differ at
/// O(‖ΔU‖) after few sweeps (checked: one sweep already differs).
#[test]
fn parallel_sweeps_solve_the_system_like_sequential_sweeps() {
    let nc = cylinder_slab(0.002, 24, 36, 1e-4).n_cells();
    let (k, half) = (120, 60);
    let par = |sweeps, threads| {
        let mesh = cylinder_slab(0.002, 24, 36, 1e-4);
        cylinder_step(SweepOrder::for_mesh(&mesh), sweeps, threads)
    };
    let seq = |sweeps| cylinder_step(SweepOrder::sequential(nc), sweeps, 1);
    let ((p_k, s), (p_half, _)) = (par(k, 2), par(half, 2));
    let ((q_k, _), (q_half, _)) = (seq(k), seq(half));
    let size = p_k
        .iter()
        .flat_map(|x| (0..5).map(move |c| x[c].abs() / s[c]))
        .fold(0.0, f64::max);
    let (e_par, e_seq) = (distance(&p_k, &p_half, &s), distance(&q_k, &q_half, &s));
    let gap = distance(&p_k, &q_k, &s);
    eprintln!(
        "|ΔU| {size:.3e}; change {half}→{k} sweeps: parallel {e_par:.2e}, sequential \
         {e_seq:.2e}; parallel − sequential {gap:.2e}"
    );
    // Both converged far below the size of ΔU ...
    assert!(e_par < 1e-8 * size && e_seq < 1e-8 * size);
    // ... to the same ΔU. Once converged, the change stalls at the rounding floor
    // (measured ≈ 5e-14 |ΔU|); 1e-12 |ΔU| allows 20 times that for the different
    // summation orders of the two fixed points.
    assert!(gap <= e_par + e_seq + 1e-12 * size, "gap {gap:.3e}");
    // One sweep (the LU-SGS step itself) differs, the orders being different.
    let (p1, q1) = (par(1, 2).0, seq(1).0);
    assert!(distance(&p1, &q1, &s) > 1e-6 * size);
}

/// The result does not depend on the number of threads: bit for bit.
#[test]
fn parallel_sweeps_do_not_depend_on_the_thread_count() {
    let mesh = cylinder_slab(0.002, 24, 36, 1e-4);
    let order = SweepOrder::for_mesh(&mesh);
    assert!(order.n_blocks() > 2);
    let one = cylinder_step(order.clone(), 3, 1).0;
    let two = cylinder_step(order, 3, 2).0;
    assert_eq!(one, two);
}

fn rod_coarse(scheme: TimeScheme) -> (FluidMesh, FlowSettings, &'static str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/profiled-rod");
    let mut case = Case::load(&dir).expect("paper case");
    let mesh = rod_fluid_mesh(&case.spec.rod.frustum(), &MeshPreset::Coarse.params())
        .expect("coarse rod mesh");
    let f = &mut case.spec.flow;
    f.flux = FluxScheme::Rusanov;
    f.order = 1;
    f.time_scheme = scheme;
    f.max_iterations = 1000;
    f.cd_tolerance = 0.0;
    let s = flow_settings(
        &case.spec,
        &PatchTable::by_name(&mesh, FlowModel::Euler).unwrap(),
    );
    (mesh, s, "rod")
}

fn cylinder(scheme: TimeScheme) -> (FluidMesh, FlowSettings, &'static str) {
    let radius = 0.002;
    let mesh = cylinder_slab(radius, 48, 72, 0.05 * radius);
    let numerics = Numerics {
        flux: FluxScheme::Rusanov,
        order: 1,
        time_scheme: scheme,
        limiter_length: radius,
        max_iterations: 1000,
        cd_tolerance: 0.0,
        ..Default::default()
    };
    let mut s = settings(air(5.253, 101325.0, 288.15, Vec3::x()), numerics);
    s.boundaries = vec![
        ("cylinder".into(), BoundaryKind::SlipWall),
        ("slab".into(), BoundaryKind::Symmetry),
    ];
    (mesh, s, "cylinder")
}

fn study(name: &str, (mesh, s, wall): (FluidMesh, FlowSettings, &str)) {
    let init = FlowState::impulsive(&mesh, &s.freestream, wall);
    let r = solve(&mesh, init, &s, &mut |_| {}).expect("flow");
    let nc = mesh.n_cells();
    let order = Discretization::new(&mesh, |p| s.boundary_for(p))
        .unwrap()
        .order;
    // First iteration at which the residual drop reached `x`.
    let reached = |x: f64| r.history.iter().position(|h| h.residual_drop <= x);
    eprintln!(
        "STUDY {name}: {} threads, {nc} cells, {} blocks / {} colours, drop 1e-3 at {:?}, \
         1e-5 at {:?}; {} iterations ({}), drop {:.2e}, {} retries, {:.2} s, \
         {:.2} us/cell/iteration",
        rayon::current_num_threads(),
        order.n_blocks(),
        order.n_colours(),
        reached(1e-3),
        reached(1e-5),
        r.iterations,
        r.stop.name(),
        r.residual_drop,
        r.retries,
        r.wall_time_s,
        r.wall_time_s * 1e6 / (nc as f64 * r.iterations.max(1) as f64)
    );
}

#[test]
#[ignore = "study: convergence and wall time (see the module comment)"]
fn study_rod_coarse_lusgs() {
    study("rod coarse LU-SGS", rod_coarse(TimeScheme::LuSgs));
}

#[test]
#[ignore = "study: convergence and wall time (see the module comment)"]
fn study_rod_coarse_gmres() {
    study("rod coarse GMRES", rod_coarse(TimeScheme::Gmres));
}

#[test]
#[ignore = "study: convergence and wall time (see the module comment)"]
fn study_cylinder_lusgs() {
    study("cylinder LU-SGS", cylinder(TimeScheme::LuSgs));
}

#[test]
#[ignore = "study: convergence and wall time (see the module comment)"]
fn study_cylinder_gmres() {
    study("cylinder GMRES", cylinder(TimeScheme::Gmres));
}
