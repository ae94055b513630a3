//! `[solid] solver = "iterative"` (AMG-preconditioned CG) and `"mixed"` (CG
//! preconditioned by the single-precision Cholesky factor; src/solid/solver.rs)
//! against the direct Cholesky on the paper rod.
//!
//! Tolerances: CG stops at ‖r‖ ≤ 10⁻¹⁰ ‖b‖ in both; the error is then at most
//! κ(K_c)·10⁻¹⁰ in the worst case but, measured in displacement, it is the part of
//! the residual in the lowest modes, which the AMG-preconditioned CG removes first:
//! 10⁻⁸ relative (max norm) holds with a margin. The frequencies are Rayleigh
//! quotients, accurate to the square of the eigenvector error: 10⁻⁶ relative.

mod common;

use aerorod::mesh::{rod_solid_mesh, RodSolidResolution};
use aerorod::solid::modal::ModalSolution;
use aerorod::solid::supports::rigid_modes;
use aerorod::solid::{
    Constraint, IterativeSolver, KcSolver, MixedSolver, SolidModel, SolidSupport, SolverKind,
    StiffnessSolver,
};
use aerorod::Vec3;
use common::rod::{crossflow, setup, total_load};

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The solvers checked against the direct one.
const CG_SOLVERS: [SolverKind; 2] = [SolverKind::Iterative, SolverKind::Mixed];

/// Static solutions of the coarse rod, clamped–clamped and inertia relief.
#[test]
fn iterative_static_matches_direct() {
    let (case, mesh, mat) = setup("coarse");
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    let f = crossflow(&mesh, total_load(&case));
    for (support, kind) in [SolidSupport::ClampedClamped, SolidSupport::InertiaRelief]
        .into_iter()
        .flat_map(|s| CG_SOLVERS.map(|k| (s, k)))
    {
        let c = Constraint::for_support(&mesh, support).unwrap();
        let kc = model.constrained_stiffness(&c).unwrap();
        let direct = StiffnessSolver::new(&model, kc.clone(), &c, SolverKind::Direct).unwrap();
        let iterative = StiffnessSolver::new(&model, kc.clone(), &c, kind).unwrap();
        assert_eq!(iterative.kind(), kind);
        let a = model.solve_static(&c, &kc, &direct, &f).unwrap();
        let b = model.solve_static(&c, &kc, &iterative, &f).unwrap();
        let diff: Vec<f64> = a.u.iter().zip(&b.u).map(|(x, y)| x - y).collect();
        let rel = max_abs(&diff) / max_abs(&a.u);
        let iterations = iterative.cg_counts().unwrap().last;
        println!(
            "{support}, {kind}: max |u_direct − u| / max |u| = {rel:.2e}, CG {iterations} iterations"
        );
        assert!(rel < 1e-8, "{support}, {kind}: {rel:.2e}");
        let de = (a.strain_energy - b.strain_energy).abs() / a.strain_energy;
        assert!(de < 1e-8, "{support}: strain energy differs by {de:.2e}");
        assert!((a.reaction_force - b.reaction_force).norm() < 1e-8 * a.applied_force.norm());
    }
}

/// The first six frequencies with the CG inside shift-invert Lanczos, on a coarser
/// rod than the preset (each Lanczos step is a CG solve: kept short).
#[test]
fn iterative_frequencies_match_direct() {
    let (_, _, mat) = setup("coarse");
    let rod = common::rod::case().spec.rod.frustum();
    let res = RodSolidResolution {
        n_core: 2,
        n_radial: 1,
        n_axial: 12,
    };
    let mesh = rod_solid_mesh(&rod, res).unwrap();
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    for (support, kind) in [SolidSupport::ClampedClamped, SolidSupport::InertiaRelief]
        .into_iter()
        .flat_map(|s| CG_SOLVERS.map(|k| (s, k)))
    {
        frequencies_match_direct(&model, support, kind);
    }
}

/// The first six frequencies of `model` under `support` with the `kind` solver
/// against the direct solver's, to 10⁻⁶ relative; the `kind` solution.
fn frequencies_match_direct(
    model: &SolidModel,
    support: SolidSupport,
    kind: SolverKind,
) -> ModalSolution {
    let c = Constraint::for_support(model.mesh, support).unwrap();
    let kc = model.constrained_stiffness(&c).unwrap();
    let direct = StiffnessSolver::new(model, kc.clone(), &c, SolverKind::Direct).unwrap();
    let other = StiffnessSolver::new(model, kc.clone(), &c, kind).unwrap();
    let a = model.modes(&c, &kc, &direct, 6).unwrap();
    let b = model.modes(&c, &kc, &other, 6).unwrap();
    assert_eq!(b.frequencies_hz.len(), 6);
    for (k, (fa, fb)) in a.frequencies_hz.iter().zip(&b.frequencies_hz).enumerate() {
        let rel = (fa - fb).abs() / fa;
        println!(
            "{support}, {kind} mode {}: {fa:.6} vs {fb:.6} Hz ({rel:.1e})",
            k + 1
        );
        assert!(rel < 1e-6, "{support}, {kind} mode {}: {rel:.2e}", k + 1);
    }
    b
}

/// A clamped–free rod with `mixed`: LOBPCG's residual stalls at its rounding floor
/// (≈ ε λ_max/λ₁, above its 10⁻¹⁰ tolerance for this support) and is accepted there;
/// the frequencies are the direct solver's.
#[test]
fn mixed_frequencies_of_a_cantilever_rod_match_direct() {
    let (_, mesh, mat) = setup("coarse");
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    let b = frequencies_match_direct(&model, SolidSupport::ClampedFree, SolverKind::Mixed);
    println!("LOBPCG iterations {:?}", b.lobpcg_iterations);
}

/// A 0.1 mm × 98 mm steel wire clamped at one end: the single-precision factor of
/// its scaled stiffness meets a non-positive pivot (rounding), while the double-
/// precision one exists. `mixed` must say so and name `direct`, not blame the
/// supports (its message did before); `direct` solves it.
#[test]
fn mixed_breakdown_on_a_wire_names_the_direct_solver() {
    let (case, _, mat) = setup("coarse");
    let mut rod = case.spec.rod.frustum();
    (rod.diameter_small, rod.diameter_large) = (1e-4, 1e-4);
    let mesh = rod_solid_mesh(&rod, RodSolidResolution::preset("coarse").unwrap()).unwrap();
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    let support = Constraint::for_support(&mesh, SolidSupport::ClampedFree).unwrap();
    let kc = model.constrained_stiffness(&support).unwrap();
    let message = match MixedSolver::new(&model, kc.clone()) {
        Ok(_) => panic!("the single-precision factor of the wire no longer breaks down"),
        Err(e) => e.to_string(),
    };
    assert!(
        message.contains("single precision") && message.contains("direct"),
        "{message}"
    );
    model.prepare_symbolic().unwrap();
    assert!(model.factor(&kc).is_ok(), "direct factorises the wire");
}

/// The AMG of the clamped stiffness carries the rigid-body modes: on every DOF
/// where K_c annihilates them (away from the clamps) the smoothed prolongator
/// maps the coarse near-null space exactly onto them, P B_c = B.
#[test]
fn amg_near_null_space_reproduces_rigid_body_modes() {
    let (_, mesh, mat) = setup("coarse");
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    let c = Constraint::for_support(&mesh, SolidSupport::ClampedClamped).unwrap();
    let kc = model.constrained_stiffness(&c).unwrap();
    let solver = IterativeSolver::new(&model, kc.clone(), &c, Default::default()).unwrap();
    let amg = solver.amg();
    let (p, bc) = (
        amg.prolongator(0).unwrap(),
        amg.coarse_near_null_space(0).unwrap(),
    );
    assert_eq!(bc.len(), 6);
    let centre = mesh.nodes.iter().sum::<Vec3>() / mesh.nodes.len() as f64;
    let fixed = c.mask(model.dofs());
    let kscale = max_abs(&kc);
    let mut checked = 0;
    for (k, mut b) in rigid_modes(&mesh, centre).into_iter().enumerate() {
        b.iter_mut().zip(&fixed).for_each(|(v, &f)| {
            if f {
                *v = 0.0
            }
        });
        let mut kb = vec![0.0; b.len()];
        model.matvec(&kc, &b, &mut kb);
        let mut pb = vec![0.0; b.len()];
        p.matvec(&bc[k], &mut pb);
        let bmax = max_abs(&b);
        for i in 0..b.len() {
            if kb[i].abs() <= 1e-12 * kscale * bmax {
                checked += 1;
                assert!(
                    (pb[i] - b[i]).abs() <= 1e-9 * bmax,
                    "mode {k} DOF {i}: P B_c = {} vs B = {}",
                    pb[i],
                    b[i]
                );
            }
        }
    }
    // most of the rod is away from the clamps
    assert!(checked > 6 * model.dofs() / 2, "{checked} DOFs checked");
    // and the solver works as a KcSolver
    let mut x = vec![1.0; model.dofs()];
    solver.solve(&mut x).unwrap();
    assert!(x.iter().all(|v| v.is_finite()));
}

/// `auto` is direct unless the direct estimate does not fit in memory, then mixed
/// (0.77 of it) if that fits, else iterative.
#[test]
fn auto_solver_falls_back_to_mixed_then_iterative_when_direct_does_not_fit() {
    let gb = 1_000_000_000u64;
    let auto = SolverKind::Auto;
    let fine = aerorod::resources::estimate_solid_bytes(435_963);
    let between = (1.1 * 0.9 * fine) as u64; // below 1.1 × direct, above 1.1 × mixed
    assert_eq!(
        auto.resolve_within(435_963, Some(between)),
        SolverKind::Mixed
    );
    assert_eq!(
        auto.resolve_within(17_835, Some(16 * gb)),
        SolverKind::Direct
    );
    assert_eq!(
        auto.resolve_within(435_963, Some(16 * gb)),
        SolverKind::Direct
    );
    assert_eq!(
        auto.resolve_within(435_963, Some(6 * gb)),
        SolverKind::Iterative
    );
    assert_eq!(auto.resolve_within(435_963, None), SolverKind::Direct);
    let direct = SolverKind::Direct;
    assert_eq!(direct.resolve_within(435_963, Some(gb)), SolverKind::Direct);
    assert_eq!(SolverKind::default(), SolverKind::Direct);
}
