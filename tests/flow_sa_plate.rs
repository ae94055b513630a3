//! Turbulent flat plate with Spalart–Allmaras (issue 7 acceptance): the NASA
//! Turbulence Modeling Resource 2D zero-pressure-gradient case (M 0.2,
//! Re = 5e6 per unit length, T = 300 K; plate 0 ≤ x ≤ 2 with a symmetry run-up
//! from x = −0.33, height 1; https://turbmodels.larc.nasa.gov/flatplate.html).
//! Reference: the TMR's grid-converged SA skin friction at x = 0.97, C_f = 0.00271.

mod flow_common;

use aerorod::flow::FluxScheme;
use aerorod::flow::{
    solve, FlowModel, FlowSettings, FlowState, ForceReference, Numerics, StopReason, TimeScheme,
};
use aerorod::Vec3;
use flow_common::plate::{freestream, solve_logged, wall_friction, Plate};

const RE_PER_M: f64 = 5.0e6;
const CF_TMR: f64 = 0.00271;

/// TMR free stream (M 0.2, 300 K, Re 5e6/m) on the plate, with the plate drag
/// (friction + pressure) as C_D = D/(q∞ L Δz), the mean C_f (reported per
/// iteration). Stops at the residual drop (a C_D-settled test can stop early
/// while C_D turns during the transient).
fn plate_settings(
    plate: &Plate,
    model: FlowModel,
    residual_drop: f64,
    max_iterations: usize,
) -> FlowSettings {
    let fs = freestream(0.2, 300.0, RE_PER_M);
    let numerics = Numerics {
        max_iterations,
        // LU-SGS as measured in docs/viscous.md (Newton: `sa_plate_newton_converges`).
        time_scheme: TimeScheme::LuSgs,
        // SLAU2, as these plates always ran: the solver's default numerics were
        // SLAU2 until they were tied to the documented Rusanov default, which is far
        // too dissipative for a low-Mach boundary layer.
        flux: FluxScheme::Slau2,
        residual_drop,
        cd_tolerance: 0.0,
        limiter_k: 100.0,
        cfl_max: 100.0,
        sgs_sweeps: 3,
        ..Default::default()
    };
    let mut s = flow_common::plate::plate_settings(fs, numerics, model);
    // Plate drag (friction + pressure) as mean C_f: C_D = D/(q∞ L Δz).
    s.forces = Some(ForceReference {
        patch: "wall".into(),
        area: plate.length * plate.depth(),
        length: plate.length,
        moment_centre: Vec3::zeros(),
        alpha: 0.0,
        half_model: false,
        bins: 1,
        x_min: 0.0,
        x_max: plate.length,
    });
    s
}

/// C_f at x = 0.97 (linear between the two wall faces around it), y⁺ of that face,
/// the iterations and the wall time per iteration.
fn cf_at_097(plate: &Plate, residual_drop: f64, max_iterations: usize) -> (f64, f64, usize, f64) {
    let mesh = plate.mesh();
    let s = plate_settings(plate, FlowModel::RansSa, residual_drop, max_iterations);
    let fs = s.freestream;
    let r = solve_logged(&mesh, &s, 500);
    let faces = wall_friction(&mesh, &r, fs.dynamic_pressure());
    let k = faces
        .windows(2)
        .position(|w| w[0].0 <= 0.97 && w[1].0 > 0.97)
        .unwrap();
    let (a, b) = (faces[k], faces[k + 1]);
    let s = (0.97 - a.0) / (b.0 - a.0);
    let cf = a.1 + s * (b.1 - a.1);
    for (x, c, y) in faces.iter().step_by(4) {
        eprintln!("  x {x:.4} C_f {c:.5e} y+ {y:.2}");
    }
    eprintln!(
        "SA plate {}x{}: C_f(0.97) = {cf:.5} (TMR {CF_TMR}, {:+.2} %), y+ {:.2}",
        plate.ni(),
        plate.n_y,
        100.0 * (cf / CF_TMR - 1.0),
        a.2
    );
    (
        cf,
        a.2,
        r.iterations,
        r.wall_time_s / r.iterations.max(1) as f64,
    )
}

/// The mesh family: n × n cells on the plate (plus n/4 on the run-up), first
/// cell 4.8e-4/n at the wall (y⁺ ≈ 0.9 at x = 0.97 for n = 48) and 0.1/n at the
/// leading edge, both refined with n.
fn plate(n: usize) -> Plate {
    Plate {
        length: 2.0,
        run_up: 0.33,
        height: 1.0,
        n_run: n / 4,
        n_plate: n,
        n_y: n,
        dx_le: 0.1 / n as f64,
        dy_wall: 4.8e-4 / n as f64,
    }
}

/// Coarse (60 × 48 cells, ≈ 35 s on 2 idle cores), to a residual drop of 1e-7
/// (C_D then within 0.1 % of its converged value). Measured +2.1 % (the ignored
/// test gives the grid trend). The tolerance is 5 % rather than the 3 % of the
/// finest grid: on this grid the wall-normal growth ratio is 1.27 and the
/// streamwise cells at x = 0.97 are about 4 boundary-layer thicknesses long, so
/// the discretisation error is a few per cent; 5 % still catches any model error
/// (a missing f_w or c_b2 term or a laminar layer, C_f ≈ 0.0007, is off by > 20 %).
#[test]
fn sa_plate_coarse_matches_tmr() {
    let (cf, _, _, _) = cf_at_097(&plate(48), 1e-7, 20000);
    assert!((cf / CF_TMR - 1.0).abs() < 0.05, "C_f(0.97) = {cf}");
}

/// Newton with SA's own implicit block on a small plate (30 × 24 cells, y⁺ ≈ 2):
/// the six-equation residual (mean flow and SA) falls by 1e-6 within the budget
/// (measured: 423 iterations: the 200 of the first-order LU-SGS start-up, 150
/// second-order LU-SGS ones until the hand-over budget, 73 Newton). Not 1e-8: on this
/// plate the mean flow's Newton iteration (laminar alike) stalls near 3e-7 with
/// SA converged.
#[test]
fn sa_plate_newton_converges() {
    let plate = plate(24);
    let mesh = plate.mesh();
    let mut s = plate_settings(&plate, FlowModel::RansSa, 1e-6, 500);
    s.numerics.time_scheme = TimeScheme::Newton;
    let r = solve_logged(&mesh, &s, 50);
    assert_eq!(
        r.stop,
        StopReason::ResidualDrop,
        "drop {:.2e}",
        r.residual_drop
    );
}

/// Grid trend on n = 48, 64, 96 (≈ 8 min); the finest within 3 % of the TMR value.
/// Measured +2.22 %, +1.45 %, +0.87 %.
#[test]
#[ignore]
fn sa_plate_grid_trend() {
    let mut last = 0.0;
    for n in [48, 64, 96] {
        let (cf, y_plus, iterations, per) = cf_at_097(&plate(n), 2e-8, 60000);
        eprintln!(
            "TREND n = {n}: C_f(0.97) = {cf:.6} ({:+.2} % vs TMR), y+ {y_plus:.2}, {iterations} iterations, {:.2} ms/iteration",
            100.0 * (cf / CF_TMR - 1.0),
            per * 1e3
        );
        last = cf;
    }
    assert!((last / CF_TMR - 1.0).abs() < 0.03, "C_f(0.97) = {last}");
}

/// Wall time per iteration of the laminar and SA models relative to Euler on the
/// same 60 × 48 plate mesh (300 iterations each, same numerics).
#[test]
#[ignore]
fn viscous_cost_relative_to_euler() {
    let plate = plate(48);
    let mesh = plate.mesh();
    let mut per = Vec::new();
    for model in [FlowModel::Euler, FlowModel::Laminar, FlowModel::RansSa] {
        let s = plate_settings(&plate, model, 1e-12, 300);
        let r = solve(
            &mesh,
            FlowState::uniform(&mesh, &s.freestream),
            &s,
            &mut |_| {},
        )
        .unwrap();
        let t = r.wall_time_s / r.iterations as f64;
        per.push(t);
        eprintln!(
            "COST {model}: {:.3} ms/iteration ({:.2} us/cell/iteration), {:.2} x Euler",
            t * 1e3,
            t * 1e6 / mesh.n_cells() as f64,
            t / per[0]
        );
    }
    assert!(per.iter().all(|t| t.is_finite() && *t > 0.0));
}
