//! Laminar flat plate at M = 0.3 (issue 7 acceptance): skin friction against
//! Blasius, C_f = 0.664/√Re_x (Schlichting & Gersten, Boundary-Layer Theory,
//! 9th ed., §7.2), over the laminar plate away from the leading edge.

mod flow_common;

use aerorod::flow::FluxScheme;
use aerorod::flow::{FlowModel, FlowSettings, Numerics};
use flow_common::plate::{freestream, plate_settings, solve_logged, wall_friction, Plate};

/// Free stream at M 0.3, 300 K, Re = `re_per_m`.
fn laminar_settings(re_per_m: f64, numerics: Numerics) -> FlowSettings {
    plate_settings(
        freestream(0.3, 300.0, re_per_m),
        numerics,
        FlowModel::Laminar,
    )
}

/// (x, C_f, Blasius C_f) on the wall faces.
fn skin_friction(plate: &Plate, re_per_m: f64, numerics: Numerics) -> Vec<(f64, f64, f64)> {
    let mesh = plate.mesh();
    let s = laminar_settings(re_per_m, numerics);
    let fs = s.freestream;
    let r = solve_logged(&mesh, &s, 2000);
    wall_friction(&mesh, &r, fs.dynamic_pressure())
        .into_iter()
        .map(|(x, cf, _)| (x, cf, 0.664 / (re_per_m * x).sqrt()))
        .collect()
}

/// The plate of `n_plate × n_y` cells (plus an eighth of `n_plate` on the run-up),
/// L = 1 m, run-up 0.25 m, height 2 m. The height matters: with 0.4 m the
/// displacement of the layer (δ* = 5.4 mm at x = 1) accelerated the outer flow
/// by ~1 % against the far field and C_f rose to +3.4 % at x = 0.9 on the
/// converged fine grid; at 2 m that effect is 5 times smaller.
fn plate(n_plate: usize, n_y: usize) -> Plate {
    let r = 64.0 / n_plate as f64;
    Plate {
        length: 1.0,
        run_up: 0.25,
        height: 2.0,
        n_run: n_plate / 8,
        n_plate,
        n_y,
        dx_le: 0.004 * r,
        dy_wall: 2.0e-4 * 48.0 / n_y as f64,
    }
}

/// Largest |C_f/C_f,Blasius − 1| over 0.2 ≤ x ≤ 0.9 m (Re_x 2e4 to 9e4): away from
/// the leading-edge singularity and from the outlet.
fn worst_error(n_plate: usize, n_y: usize, residual_drop: f64) -> f64 {
    let numerics = Numerics {
        max_iterations: 40000,
        // SLAU2, as these plates always ran: the solver's default numerics were
        // SLAU2 until they were tied to the documented Rusanov default, which is far
        // too dissipative for a low-Mach boundary layer.
        flux: FluxScheme::Slau2,
        residual_drop,
        cd_tolerance: 0.0,
        limiter_k: 100.0,
        cfl_max: 100.0,
        // The time scheme is the default, Newton: 380 iterations on the 72 × 48
        // plate against 10 655 with LU-SGS (10.6 s against 52.7 s on one thread),
        // the same C_f.
        ..Default::default()
    };
    let cf = skin_friction(&plate(n_plate, n_y), 1.0e5, numerics);
    let mut worst = 0.0f64;
    for (x, c, b) in &cf {
        if (0.2..=0.9).contains(x) {
            eprintln!(
                "x {x:.4} C_f {c:.5e} Blasius {b:.5e} error {:+.2} %",
                100.0 * (c / b - 1.0)
            );
            worst = worst.max((c / b - 1.0).abs());
        }
    }
    eprintln!(
        "{n_plate}x{n_y}: worst |error| for 0.2 <= x <= 0.9: {:.2} %",
        100.0 * worst
    );
    worst
}

/// Issue acceptance: within 3 % of Blasius. The model error of the comparison is
/// well below that: Blasius is the Re → ∞ boundary-layer limit, and at Re_x ≥ 2e4
/// the displacement and leading-edge corrections are O(1/Re_x^½ · δ*/x) < 0.5 %;
/// compressibility at M 0.3 on the adiabatic plate changes C_f by −0.2 %
/// (reference-temperature method, T*/T_e = 1.011). Measured on 72 × 48 cells:
/// 0.98 % with Newton (380 iterations, ≈ 11 s on one thread) and with LU-SGS.
#[test]
fn laminar_plate_matches_blasius() {
    assert!(worst_error(64, 48, 1e-7) < 0.03);
}

/// The same on twice the cells in each direction, converged to 1e-8. Measured
/// 1.39 % with Newton (144 × 96 cells, 605 iterations, ≈ 2 min on one thread);
/// 1.24 % with LU-SGS (≈ 9 min).
#[test]
#[ignore]
fn laminar_plate_matches_blasius_fine() {
    assert!(worst_error(128, 96, 1e-8) < 0.03);
}
