//! The paper rod (`cases/profiled-rod`: half mesh, α = 90°, M = 5.253, sea level)
//! on the built-in coarse mesh: convergence and the drag coefficient.
//!
//! Numerics: the case's own (Rusanov flux, second order, Newton–Krylov; see
//! docs/flow.md for the other fluxes). Grid study (second order, converged with
//! Newton): C_D = 1.241564 (coarse, 30 240 cells, to 1e-11), 1.253998 (medium,
//! 241 920 cells, to 1e-8), 1.2643300 (fine, 1 935 360 cells, to 6e-9); the paper's
//! quasi-steady 1.16 lies 7 % below the coarse value and the trend moves away from
//! it, so the regression keeps the honest converged value, checked also against two
//! independent bounds.

use std::path::Path;

use aerorod::case::{Case, MeshPreset};
use aerorod::flow::FlowModel;
use aerorod::flow::{solve, FlowResult, FlowState, StopReason, TimeScheme};
use aerorod::mesh::{rod_fluid_mesh, FluidMesh};
use aerorod::problem::flow::{flow_settings, SequenceLevel};
use aerorod::problem::patches::PatchTable;
use aerorod::problem::FlowProblem;

/// Independent bounds on the rod's C_D (docs/references.md): at least the
/// modified-Newtonian forebody drag of the cylinder less 5 % (end relief on a
/// finite rod), at most that plus the vacuum base limit 2/(γM²) = 0.052 plus 5 %.
fn within_independent_bounds(cd: f64) -> bool {
    cd > 0.95 * 1.2077 && cd < 1.05 * (1.2077 + 0.052)
}

fn coarse() -> (Case, FluidMesh) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/profiled-rod");
    let case = Case::load(&dir).expect("paper case");
    let mesh = rod_fluid_mesh(&case.spec.rod.frustum(), &MeshPreset::Coarse.params())
        .expect("coarse rod mesh");
    (case, mesh)
}

/// The case as it stands (Rusanov, second order, the default Newton–Krylov scheme)
/// converges the discrete equations to a residual drop of 1e-10 within 100
/// iterations after the first-order start (issue 12; measured: 61 second-order
/// iterations, 48 of them LU-SGS before the hand-over and 13 Newton, 172 in all).
/// The force stop is switched off so that only the residual counts. Then the
/// grid-sequenced start of the same case.
#[test]
fn coarse_rod_converges_to_1e10_within_100_second_order_iterations() {
    let (mut case, mesh) = coarse();
    assert_eq!(case.spec.flow.order, 2);
    case.spec.flow.time_scheme = TimeScheme::Newton;
    case.spec.flow.max_iterations = 400;
    case.spec.flow.residual_drop = 1e-10;
    case.spec.flow.cd_tolerance = 0.0;
    let s = flow_settings(
        &case.spec,
        &PatchTable::by_name(&mesh, FlowModel::Euler).unwrap(),
    );
    let init = FlowState::impulsive(&mesh, &s.freestream, "rod");
    let mut first_second_order = None;
    let r = solve(&mesh, init, &s, &mut |p| {
        if p.second_order && first_second_order.is_none() {
            first_second_order = Some(p.iteration);
        }
    })
    .expect("rod flow");
    let start = first_second_order.expect("a second-order phase");
    eprintln!(
        "rod coarse, Newton: {} iterations ({} after the first-order start), drop {:.2e}, {:.2} s, CD {:.5}",
        r.iterations,
        r.iterations - start,
        r.residual_drop,
        r.wall_time_s,
        drag(&r)
    );
    assert_eq!(r.stop, StopReason::ResidualDrop);
    assert!(r.residual_drop <= 1e-10);
    assert!(r.iterations - start <= 100);

    // The same case from a grid-sequenced start (what `aerorod flow` does): the
    // coarse rod starts from the solution on its 3 780-cell parent mesh and, being a
    // residual drop of 1e-10 from the same unique discrete solution, must land on
    // the same C_D (cold and sequenced differ by 1e-11 measured; 1e-8 leaves room
    // for the 1e-10 stopping residual). Measured: 53 iterations, against 172 cold.
    case.spec.mesh.preset = MeshPreset::Coarse;
    let problem = FlowProblem::new(&case).expect("flow problem");
    let (seq, levels) = problem
        .solve_cold(&case, &mut |_| {})
        .expect("sequenced flow");
    eprintln!(
        "rod coarse, grid-sequenced: {} iterations after {:?}, drop {:.2e}, CD {:.12} (cold {:.12})",
        seq.iterations,
        levels,
        seq.residual_drop,
        drag(&seq),
        drag(&r)
    );
    assert_eq!(levels.len(), 1);
    assert_eq!(levels[0].cells * 8, mesh.n_cells());
    assert_eq!(seq.stop, StopReason::ResidualDrop);
    assert!(seq.iterations <= 100);
    assert!((drag(&seq) - drag(&r)).abs() < 1e-8);
}

/// The half-slope preconditioner (`newton_half_slope_drop`, on by default) and
/// the first-order one alone (0) converge the coarse rod to one discrete solution:
/// both to 1e-10 from the grid-sequenced start, their C_D within 1e-8 (the room a
/// 1e-10 residual leaves), and the end-game under J_½ takes fewer Krylov steps
/// (the iterates do not depend on the machine, so the counts are reproducible).
#[test]
fn the_half_slope_preconditioner_converges_to_the_same_solution_in_fewer_krylov_steps() {
    let krylov = |r: &FlowResult| -> usize { r.history.iter().map(|h| h.linear_iterations).sum() };
    let shipped = converged_at_second_order(aerorod::flow::FluxScheme::Rusanov, 100, |_| {});
    let first = converged_at_second_order(aerorod::flow::FluxScheme::Rusanov, 100, |c| {
        c.spec.flow.newton_half_slope_drop = Some(0.0);
    });
    eprintln!(
        "half-slope: {} iterations, {} Krylov steps; first-order only: {}, {}",
        shipped.iterations,
        krylov(&shipped),
        first.iterations,
        krylov(&first)
    );
    assert!((drag(&shipped) - drag(&first)).abs() < 1e-8);
    assert!(krylov(&shipped) < krylov(&first));
}

/// GMRES restarts (`newton_krylov_restarts`) give back the Newton steps a short
/// Krylov basis truncates: with 8 vectors a cycle ends above the Eisenstat–Walker
/// tolerance in the end-game, so the unrestarted Newton converges only linearly
/// there; restarted from the true residual it meets the tolerance and needs fewer
/// nonlinear iterations, and both converge to the same discrete solution
/// (measured: 64 iterations unrestarted, 53 with 4 restarts, to 1e-9).
#[test]
fn krylov_restarts_recover_a_truncated_newton_step() {
    let (mut case, _) = coarse();
    case.spec.flow.residual_drop = 1e-9;
    case.spec.flow.cd_tolerance = 0.0;
    case.spec.flow.max_iterations = 300;
    case.spec.flow.newton_krylov_dim = 8;
    let solve_with = |restarts: usize| {
        let mut case = case.clone();
        case.spec.flow.newton_krylov_restarts = restarts;
        let problem = FlowProblem::new(&case).expect("flow problem");
        problem.solve_cold(&case, &mut |_| {}).expect("flow").0
    };
    let (short, restarted) = (solve_with(0), solve_with(4));
    eprintln!(
        "Krylov dim 8: {} iterations ({:.1e}) unrestarted, {} ({:.1e}) with 4 restarts",
        short.iterations, short.residual_drop, restarted.iterations, restarted.residual_drop
    );
    assert_eq!(restarted.stop, StopReason::ResidualDrop);
    assert!(restarted.iterations < short.iterations);
    if short.stop == StopReason::ResidualDrop {
        assert!((drag(&short) - drag(&restarted)).abs() < 1e-7);
    }
}

/// `flux` converges the rod's second-order equations (coarse, to 1e-10, unless
/// `adjust` changes the case's `[flow]` or mesh preset) from the grid-sequenced
/// start within `max_iterations`, to a C_D inside the independent bounds (with the
/// Venkatakrishnan limiter the low-dissipation fluxes' C_D depends on where the
/// limiter froze, so it is not checked to a digit here).
fn converged_at_second_order(
    flux: aerorod::flow::FluxScheme,
    max_iterations: usize,
    adjust: impl Fn(&mut Case),
) -> FlowResult {
    converged_with_levels(flux, max_iterations, adjust).0
}

/// [`converged_at_second_order`], with the start's levels (the coarser meshes and
/// a `start_flux` solve).
fn converged_with_levels(
    flux: aerorod::flow::FluxScheme,
    max_iterations: usize,
    adjust: impl Fn(&mut Case),
) -> (FlowResult, Vec<SequenceLevel>) {
    let (mut case, _) = coarse();
    case.spec.flow.flux = flux;
    case.spec.flow.residual_drop = 1e-10;
    case.spec.flow.cd_tolerance = 0.0;
    case.spec.flow.max_iterations = max_iterations;
    adjust(&mut case);
    let problem = FlowProblem::new(&case).expect("flow problem");
    let (r, levels) = problem.solve_cold(&case, &mut |_| {}).expect("flow");
    let cd = drag(&r);
    eprintln!(
        "{flux} {} (CFL growth {:?}): {} iterations, drop {:.2e}, CD {cd:.12}",
        case.spec.mesh.preset.name(),
        case.spec.flow.cfl_growth,
        r.iterations,
        r.residual_drop
    );
    assert_eq!(r.stop, StopReason::ResidualDrop);
    assert!(within_independent_bounds(cd), "C_D = {cd}");
    (r, levels)
}

/// `flux` (with `adjust`) converges the medium rod (241 920 cells) to 1e-8 within
/// 150 iterations after its start: the medium acceptance of the default flux.
fn converged_on_the_medium_rod(flux: aerorod::flow::FluxScheme, adjust: impl Fn(&mut Case)) {
    let r = converged_at_second_order(flux, 300, |c| {
        adjust(c);
        c.spec.mesh.preset = MeshPreset::Medium;
        c.spec.flow.residual_drop = 1e-8;
    });
    assert!(r.iterations <= 150, "{} iterations", r.iterations);
}

fn drag(r: &FlowResult) -> f64 {
    r.forces.as_ref().map_or(f64::NAN, |f| f.coefficients.CD)
}

/// SLAU2 with its defaults (Newton, the van Albada limiter, live throughout:
/// differentiable, nothing to freeze; `cfl_growth` 1.5) within 100 iterations on the
/// rod's mesh after the sequencing level (measured: 77; 75 with `cfl_growth = 2`),
/// and two paths (the two CFL growths) land on one discrete solution. With the
/// Venkatakrishnan limiter, frozen wherever its transient stood, SLAU2 took 197
/// iterations and its converged C_D moved by up to 4e-4 relative between paths;
/// here the two differ by 4e-12 (measured), and 1e-8 relative is asked, the room a
/// 1e-10 residual leaves. About a minute on 2 cores.
#[test]
fn slau2_converges_within_100_iterations_to_one_answer_whatever_the_path() {
    let slau2 = aerorod::flow::FluxScheme::Slau2;
    // The cap applies to the 3 780-cell sequencing level too (195 iterations).
    let a = converged_at_second_order(slau2, 250, |_| {});
    let b = converged_at_second_order(slau2, 250, |c| c.spec.flow.cfl_growth = Some(2.0));
    assert!(a.iterations <= 100, "{} iterations", a.iterations);
    assert!(((drag(&a) - drag(&b)) / drag(&a)).abs() < 1e-8);
}

/// SLAU2 with its defaults converges the medium rod (241 920 cells) to 1e-8 within
/// 150 iterations after the sequencing levels (the medium acceptance of the default
/// flux, asked here of the least dissipative one). Measured: 107 iterations, 471
/// Krylov steps, 118 s on 2 cores, C_D 1.2577166; with the ILU(0) of SLAU2's own
/// Jacobian as the preconditioner (`preconditioner_blend = 0`) 466 iterations, and
/// before the positivity guard of its face values a stall at 1–3e-5.
#[test]
#[ignore = "study: the medium rod, 2–4 minutes on 2 cores"]
fn slau2_converges_the_medium_rod_within_150_iterations() {
    converged_on_the_medium_rod(aerorod::flow::FluxScheme::Slau2, |_| {});
}

/// HLLC with its anti-diffusion control converges (plain HLLC limit-cycled at the
/// bow shock even at first order). Measured: 96 iterations to 4.2e-11 after 252 on
/// the 3 780-cell level (the cap applies to both levels), C_D 1.26602, 22–29 s on 2
/// cores; a limit cycle runs to the cap.
#[test]
fn hllc_coarse_rod_converges_at_second_order() {
    converged_at_second_order(aerorod::flow::FluxScheme::Hllc, 300, |_| {});
}

/// HLLC with the smooth sensor and a smooth-flow HLL share s = 1 − 0.64³ = 0.738
/// (`shock_sensor = "smooth"`, `hll_share`), van Albada, half Rusanov's Jacobian in
/// the preconditioner: the control that also converges the medium rod and the
/// cylinder slab (docs/flow.md, *The shipped control: `shock_sensor` and
/// `hll_share`*). With no share the same
/// set-up stalls at the leeward separation (1.3e-6 on the coarse rod).
fn hll_share(case: &mut Case) {
    let f = &mut case.spec.flow;
    f.limiter = Some(aerorod::flow::LimiterKind::VanAlbada);
    f.preconditioner_blend = Some(0.5);
    f.shock_sensor = aerorod::flow::ShockSensor::Smooth;
    f.hll_share = 1.0 - 0.64f64.powi(3);
}

/// [`hll_share`], started with Rusanov (`start_flux`).
fn rusanov_start(case: &mut Case) {
    hll_share(case);
    case.spec.flow.start_flux = Some(aerorod::flow::FluxScheme::Rusanov);
}

/// Measured: 87 iterations to 5.0e-11 after the sequencing level, C_D 1.25951.
/// Then the same case started with Rusanov (`start_flux`: the sequencing level and
/// the rod's mesh to a drop of 1e-4 with Rusanov, then HLLC warm). Both stop at a
/// residual drop of 1e-10 of the same live-limiter (van Albada) equations, so they
/// must give one C_D: 1e-8 relative is the room a 1e-10 residual leaves (measured:
/// 22 HLLC iterations after 33 of Rusanov on the rod's mesh, C_D equal to 11 digits).
#[test]
fn hllc_with_an_hll_share_converges_the_coarse_rod_within_100_iterations() {
    let hllc = aerorod::flow::FluxScheme::Hllc;
    let r = converged_at_second_order(hllc, 300, hll_share);
    assert!(r.iterations <= 100, "{} iterations", r.iterations);

    let (warm, levels) = converged_with_levels(hllc, 300, rusanov_start);
    eprintln!("hllc from a Rusanov start, after {levels:?}");
    let start = levels.last().expect("the start solve");
    assert_eq!(start.cells, warm.prim.len());
    assert_eq!(start.flux, aerorod::flow::FluxScheme::Rusanov);
    assert!(start.residual_drop <= 1e-4);
    assert!(warm.iterations <= 100, "{} iterations", warm.iterations);
    assert!(((drag(&warm) - drag(&r)) / drag(&r)).abs() < 1e-8);
}

/// Measured: 83 iterations to 7.3e-9, 152 s on 2 cores, C_D 1.2707941; the shipped
/// control (min sensor, no share) stalls there at 1.7e-3.
#[test]
#[ignore = "study: the medium rod, 3–6 minutes on 2 cores"]
fn hllc_with_an_hll_share_converges_the_medium_rod() {
    converged_on_the_medium_rod(aerorod::flow::FluxScheme::Hllc, hll_share);
}

/// AUSM+-up with the same control converges the medium rod when started with
/// Rusanov (`start_flux`); from its own start it stalls there at 1.5–3.6e-7 at the
/// leeward separation. Measured: 39 iterations to 5.0e-9 after the Rusanov start
/// (91 + 33 + 39 iterations to 7.6e-5), 321 s on one thread, C_D 1.2710818.
#[test]
#[ignore = "study: the medium rod, 3–6 minutes on 2 cores"]
fn ausm_plus_up_from_a_rusanov_start_converges_the_medium_rod() {
    converged_on_the_medium_rod(aerorod::flow::FluxScheme::AusmPlusUp, rusanov_start);
}

/// [`hll_share`] without the share, its wave-speed switches smooth instead
/// (`wave_speed_smoothing = 0.1`): HLLC's own contact resolution away from shocks.
fn smooth_wave_speeds(case: &mut Case) {
    hll_share(case);
    case.spec.flow.hll_share = 0.0;
    case.spec.flow.wave_speed_smoothing = Some(0.1);
}

/// With the exact switches the same set-up stalls at 1.3e-6 at the leeward
/// separation, where cells at M 3–5 border the wake, and pure HLL (a share of 1)
/// with van Albada from its own start at 5.8e-7: Newton meets the kinks of the wave
/// speeds' minima and maxima there (HLL from a Rusanov start converges, below). Smooth, HLLC converges. Measured: 80 iterations to 5.4e-11 after
/// the sequencing level, 383 Krylov steps, 13–23 s on 2 cores, C_D 1.2581963.
#[test]
fn hllc_with_smooth_wave_speeds_converges_the_coarse_rod_without_an_hll_share() {
    let r = converged_at_second_order(aerorod::flow::FluxScheme::Hllc, 300, smooth_wave_speeds);
    assert!(r.iterations <= 100, "{} iterations", r.iterations);
}

/// The same on the medium rod, started with Rusanov (`start_flux`). Measured: 41
/// iterations to 8.0e-9 after the Rusanov start, 104 s on 2 cores, C_D 1.2700555.
#[test]
#[ignore = "study: the medium rod, 2–4 minutes on 2 cores"]
fn hllc_with_smooth_wave_speeds_converges_the_medium_rod() {
    converged_on_the_medium_rod(aerorod::flow::FluxScheme::Hllc, |c| {
        smooth_wave_speeds(c);
        c.spec.flow.start_flux = Some(aerorod::flow::FluxScheme::Rusanov);
    });
}

/// HLL with its defaults (its own start, van Albada, smooth wave speeds w = 0.1,
/// its exact Jacobian in the preconditioner) within 100 iterations on the rod's
/// mesh, and two other paths land on the same discrete solution: a Rusanov start
/// (`start_flux`: the sequencing level and the rod's mesh to 1e-4 with Rusanov,
/// then HLL warm), and half Rusanov's Jacobian in the preconditioner. 1e-8
/// relative is asked, the room a 1e-10 residual leaves. Measured: 66 iterations
/// to 6.8e-11 (LU-SGS start-up included), C_D 1.2587669; 19 after the Rusanov
/// start; 67 with the blend.
#[test]
fn hll_converges_the_coarse_rod_from_either_start_to_one_answer() {
    use aerorod::flow::FluxScheme::{Hll, Rusanov};
    let (a, levels) = converged_with_levels(Hll, 300, |_| {});
    assert!(levels.iter().all(|l| l.flux == Hll), "{levels:?}");
    assert!(a.iterations <= 100, "{} iterations", a.iterations);
    let (b, levels) = converged_with_levels(Hll, 300, |c| c.spec.flow.start_flux = Some(Rusanov));
    let start = levels.last().expect("the start solve");
    assert_eq!((start.flux, start.cells), (Rusanov, b.prim.len()));
    assert!(b.iterations <= 100, "{} iterations", b.iterations);
    let c = converged_at_second_order(Hll, 300, |c| c.spec.flow.preconditioner_blend = Some(0.5));
    for other in [&b, &c] {
        assert!(((drag(&a) - drag(other)) / drag(&a)).abs() < 1e-8);
    }
}

/// HLL with its defaults converges the medium rod (the grid study's second flux).
/// Measured: 84 iterations and 210 Krylov steps to 6.4e-9 after the sequencing
/// levels (188 and 58 iterations), 54.9 s on 2 cores (57.5 s with half Rusanov's
/// Jacobian, 61.7 s after a Rusanov start; Rusanov itself: 42 iterations, 29 s),
/// C_D 1.2702725, 0.74 GB peak.
#[test]
#[ignore = "study: the medium rod, 2–4 minutes on 2 cores"]
fn hll_converges_the_medium_rod() {
    converged_on_the_medium_rod(aerorod::flow::FluxScheme::Hll, |_| {});
}

/// Grid sequencing is for the Euler model: a viscous case on the same built-in
/// mesh starts cold (a carried boundary layer stalls Newton, docs/flow.md), and
/// `grid_sequencing = false` turns it off for Euler.
#[test]
fn only_euler_cold_starts_are_grid_sequenced() {
    let (mut case, _) = coarse();
    let levels = |case: &Case| {
        let problem = FlowProblem::new(case).expect("flow problem");
        problem.coarser_levels(case).expect("levels").len()
    };
    assert_eq!(levels(&case), 1);
    case.spec.flow.grid_sequencing = false;
    assert_eq!(levels(&case), 0);
    case.spec.flow.grid_sequencing = true;
    case.spec.flow.model = FlowModel::RansSa;
    assert_eq!(levels(&case), 0);
}

#[test]
fn coarse_rod_drag_coefficient() {
    let (case, mesh) = coarse();
    let s = flow_settings(
        &case.spec,
        &PatchTable::by_name(&mesh, FlowModel::Euler).unwrap(),
    );
    let init = FlowState::impulsive(&mesh, &s.freestream, "rod");
    let r = solve(&mesh, init, &s, &mut |_| {}).expect("rod flow");
    let f = r.forces.expect("forces");
    let c = f.coefficients;
    eprintln!(
        "rod coarse, second order: {} iterations ({}), drop {:.2e}, {:.2} s; \
         CD {:.5} CL {:.5} Cm {:.5} xcp {:.2} mm, F = {:.1?} N",
        r.iterations,
        r.stop.name(),
        r.residual_drop,
        r.wall_time_s,
        c.CD,
        c.CL,
        c.Cm,
        c.xcp_m * 1e3,
        f.force
    );
    assert_ne!(r.stop, StopReason::MaxIterations);
    // Regression at the honest converged value (1.241564 to a drop of 1e-11). The
    // case's stop (drop 1e-6 or C_D steady to 1e-5) leaves C_D within ≈ 1e-5 of it;
    // 0.1 % catches any change of the discretisation (the coarse–medium change is 1 %).
    assert!((c.CD / 1.241564 - 1.0).abs() < 1e-3, "C_D = {}", c.CD);
    assert!(within_independent_bounds(c.CD), "C_D = {}", c.CD);
    // Half model: the side force vanishes; the load is almost purely normal.
    assert_eq!(f.force.y, 0.0);
    assert!(c.CA.abs() < 0.05 * c.CN);
    // The sectional loads integrate to the normal force.
    let sum: f64 = f.sections.iter().map(|q| q.qz * (q.x_hi - q.x_lo)).sum();
    assert!((sum / f.force.z - 1.0).abs() < 1e-9);
}
