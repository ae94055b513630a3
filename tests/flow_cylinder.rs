//! Circular cylinder in cross-flow at M = 5.253 (the paper's free stream), a
//! quasi-2D slab: half cylinder (y ≥ 0) with a symmetry plane, one cell thick with
//! symmetry on both slab faces, on a polar O-grid from `structured_hex`.
//!
//! References (docs/references.md): Rayleigh pitot Cp_max = 1.8116; modified Newtonian
//! forebody C_D = (2/3) Cp_max = 1.2077; Billig (1967) stand-off Δ/R = 0.457.

mod flow_common;

use aerorod::flow::{
    solve, AntiDiffusion, BoundaryKind, FlowState, FluxScheme, LimiterKind, Numerics, ShockSensor,
    TimeScheme,
};
use aerorod::Vec3;
use flow_common::{air, by_name, cylinder_slab, settings};

/// What the cylinder tests check: stagnation Cp, forebody and total C_D, stand-off
/// and the shock radius over 60° from the stagnation line (in R).
struct Cylinder {
    cp_max: f64,
    cd_fore: f64,
    cd: f64,
    standoff: f64,
    shock: Vec<f64>,
    converged: bool,
}

/// How a cylinder test marches to [`RESIDUAL_DROP`]: the scheme, the iteration
/// budget and the limiter's iteration freeze (`limiter_freeze`).
struct March {
    time_scheme: TimeScheme,
    max_iterations: usize,
    limiter_freeze: usize,
    /// Newton's hand-over drop (`newton_switch_drop`; 0: the shipped rules).
    newton_switch_drop: f64,
    /// The anti-diffusion control of HLLC and AUSM+-up (`shock_sensor`, `hll_share`).
    anti_diffusion: AntiDiffusion,
    /// The limiter and Newton's preconditioner blend (`preconditioner_blend`).
    limiter: LimiterKind,
    preconditioner_blend: f64,
    /// A start solved with this flux to [`START_DROP`] first, from which the
    /// flux continues warm (what `[flow] start_flux` does on the rod).
    start_flux: Option<FluxScheme>,
    /// The width of the smooth wave-speed switches (`wave_speed_smoothing`).
    wave_speed_smoothing: f64,
}

/// Every cylinder test converges to machine precision.
const RESIDUAL_DROP: f64 = 1e-10;

/// The residual drop of a start with another flux (the rod's start solve's).
const START_DROP: f64 = 1e-4;

/// With `time_scheme`, the iteration budget and the limiter's iteration
/// freeze (0: frozen only by the stall rule); the shipped Newton hand-over.
const fn to_machine_precision(
    time_scheme: TimeScheme,
    max_iterations: usize,
    limiter_freeze: usize,
) -> March {
    March {
        time_scheme,
        max_iterations,
        limiter_freeze,
        newton_switch_drop: 0.0,
        anti_diffusion: AntiDiffusion {
            sensor: ShockSensor::Min,
            hll_share: 0.0,
        },
        limiter: LimiterKind::Venkatakrishnan,
        preconditioner_blend: 0.0,
        start_flux: None,
        wave_speed_smoothing: 0.0,
    }
}

/// Newton–Krylov to machine precision (the default flux).
const NEWTON: March = to_machine_precision(TimeScheme::Newton, 800, 100);

/// Defect-correction GMRES (first-order Jacobian, LU-SGS preconditioner) to 1e-10:
/// on this slab SLAU2's Newton path leaves its LU-SGS start-up with near-vacuum
/// cells in the bow shock and does not recover (measured), while GMRES converges.
const GMRES_TIGHT: March = to_machine_precision(TimeScheme::Gmres, 800, 100);

/// A march for the fluxes with the anti-diffusion control (HLLC, AUSM+-up): to
/// 1e-10 with the limiter, and with it the shock sensor, frozen only once the
/// residual has stalled below 1e-4 (`limiter_freeze = 0`). Frozen by the iteration
/// rule, 100 second-order iterations in, while the bow shock still moves, the sensor
/// leaves plain HLLC where the shock arrives later: with LU-SGS, HLLC then froze into
/// a state with near-vacuum cells at 0.74 (measured, docs/flow.md).
const fn controlled(time_scheme: TimeScheme, max_iterations: usize) -> March {
    to_machine_precision(time_scheme, max_iterations, 0)
}

/// The controlled march with Newton (the default scheme), handed over from its
/// LU-SGS start-up only at a residual drop of 1e-3 (`newton_switch_drop`): from the
/// shipped hand-over, at the LU-SGS stall near 0.1–0.2 with the shock still moving,
/// Newton's large steps break HLLC down at the stagnation line; handed over at 1e-2
/// it diverged, at 3e-3 it took 359 Newton iterations (measured, docs/flow.md).
const fn late_newton(max_iterations: usize) -> March {
    March {
        newton_switch_drop: 1e-3,
        ..controlled(TimeScheme::Newton, max_iterations)
    }
}

fn cylinder(flux: FluxScheme, march: March) -> Cylinder {
    let radius = 0.002; // m (the rod's mean radius)
    let (nr, nt) = (48usize, 72usize);
    let span = 0.05 * radius;
    let mesh = cylinder_slab(radius, nr, nt, span);
    let fs = air(5.253, 101325.0, 288.15, Vec3::x());
    // Second order. On this one-cell slab LU-SGS alone stays near a 4e-2 residual
    // drop for 800 iterations (measured). K = 1 with L = R: K = 0.3 (the rod
    // default, where h/L at the shock is ≈ 3× larger) clips the smooth stagnation
    // maximum by a further 0.1 % here.
    let with = |flux: FluxScheme, residual_drop: f64| {
        let numerics = Numerics {
            flux,
            time_scheme: march.time_scheme,
            residual_drop,
            limiter_k: 1.0,
            limiter_length: radius,
            limiter: march.limiter,
            preconditioner_blend: march.preconditioner_blend,
            max_iterations: march.max_iterations,
            limiter_freeze: march.limiter_freeze,
            newton_switch_drop: march.newton_switch_drop,
            anti_diffusion: march.anti_diffusion,
            wave_speed_smoothing: march.wave_speed_smoothing,
            cd_tolerance: 0.0,
            ..Default::default()
        };
        let mut s = settings(fs, numerics);
        s.boundaries = vec![
            ("cylinder".into(), BoundaryKind::SlipWall),
            ("slab".into(), BoundaryKind::Symmetry),
        ];
        by_name(s, &mesh)
    };
    let t0 = std::time::Instant::now();
    // Gas at rest in the cylinder's shadow (no vacuum from an impulsive start).
    let mut init = FlowState::impulsive(&mesh, &fs, "cylinder");
    if let Some(start) = march.start_flux {
        let r = solve(&mesh, init, &with(start, START_DROP), &mut |_| {}).expect("start");
        eprintln!("cylinder: {start} start, {} iterations", r.iterations);
        init = r.state;
    }
    let r = solve(&mesh, init, &with(flux, RESIDUAL_DROP), &mut |_| {}).expect("cylinder flow");
    eprintln!(
        "cylinder ({flux}): {} cells, {} iterations, drop {:.2e}, {:?}, {} retries, {:.2} s",
        mesh.n_cells(),
        r.iterations,
        r.residual_drop,
        r.stop,
        r.retries,
        t0.elapsed().as_secs_f64()
    );
    let q = fs.dynamic_pressure();
    let p_inf = fs.prim.p;
    let ni = mesh.n_internal_faces();
    let wall = mesh.patch("cylinder").unwrap();
    // Stagnation pressure: the wall face next to θ = π (its centre is 1.25° off the
    // axis, where Newtonian cos² lowers Cp by 0.05 %, far inside the tolerance).
    let (mut cp_max, mut fx_fore, mut fx) = (f64::MIN, 0.0, 0.0);
    for f in wall.faces() {
        let p = r.boundary_state[f - ni].p;
        cp_max = cp_max.max((p - p_inf) / q);
        let dfx = mesh.face_area[f].x * (p - p_inf);
        fx += dfx;
        if mesh.face_centroid[f].x < 0.0 {
            fx_fore += dfx;
        }
    }
    // Per unit span, both halves, on the diameter.
    let cd_of = |f: f64| 2.0 * f / span / (q * 2.0 * radius);
    let (cd_fore, cd) = (cd_of(fx_fore), cd_of(fx));
    // Shock radius per θ column: where p crosses the mean of p∞ and the normal-shock
    // pressure, walking in from the outer boundary.
    let g = fs.gas.gamma;
    let p_ns = p_inf * (1.0 + 2.0 * g / (g + 1.0) * (fs.mach * fs.mach - 1.0));
    let mid = 0.5 * (p_inf + p_ns);
    let shock_r = |j: usize| -> f64 {
        let cell = |i: usize| i + nr * j;
        for i in (0..nr - 1).rev() {
            let (a, b) = (r.prim[cell(i)].p, r.prim[cell(i + 1)].p);
            if a >= mid && b < mid {
                let (ra, rb) = (
                    mesh.cell_centroid[cell(i)].xy().norm(),
                    mesh.cell_centroid[cell(i + 1)].xy().norm(),
                );
                return ra + (a - mid) / (a - b) * (rb - ra);
            }
        }
        f64::NAN
    };
    let standoff = shock_r(nt - 1) / radius - 1.0;
    // Shock radius from the stagnation line over 60° (24 columns of 2.5°).
    let rs: Vec<f64> = (0..24).map(|k| shock_r(nt - 1 - k) / radius).collect();
    eprintln!(
        "cylinder ({flux}): Cp_max = {cp_max:.4} (Rayleigh 1.8116), C_D forebody = {cd_fore:.4} \
         (mod. Newtonian 1.2077), C_D total = {cd:.4}, standoff = {standoff:.3} R (Billig 0.457)"
    );
    eprintln!("cylinder ({flux}): shock radius / R from the axis: {rs:.3?}");
    Cylinder {
        cp_max,
        cd_fore,
        cd,
        standoff,
        shock: rs,
        converged: r.stop == aerorod::flow::StopReason::ResidualDrop,
    }
}

/// No carbuncle: the bow shock bulges nowhere ahead of its smooth shape: its radius
/// grows monotonically away from the stagnation line (allowing 1 % of R of
/// interpolation noise), and the stand-off is within 10 % of Billig's correlation (an
/// empirical fit, quoted to about ±5 %; a carbuncle moves the shock by tens of %).
fn assert_smooth_shock(c: &Cylinder) {
    for w in c.shock.windows(2) {
        assert!(w[1] >= w[0] - 0.01, "shock not smooth: {:?}", c.shock);
    }
    assert!(
        (c.standoff / 0.457 - 1.0).abs() < 0.10,
        "standoff {}",
        c.standoff
    );
}

/// Forebody drag vs modified Newtonian: the theory is approximate (it ignores the
/// centrifugal correction of the shock layer), so only 5 % is asked of it; the base
/// adds a positive drag bounded by the vacuum limit 2/(γ M²) = 0.052.
fn assert_drag(c: &Cylinder) {
    let vacuum = 2.0 / (1.4 * 5.253 * 5.253);
    assert!(
        (c.cd_fore / 1.2077 - 1.0).abs() < 0.05,
        "forebody C_D {}",
        c.cd_fore
    );
    assert!(
        c.cd > c.cd_fore && c.cd < c.cd_fore + vacuum + 1e-3,
        "C_D {}",
        c.cd
    );
}

/// Converged, stagnation Cp within `cp_tolerance` of Rayleigh's pitot value, smooth
/// shock (no carbuncle), Newtonian drag.
fn assert_cylinder(flux: FluxScheme, march: March, cp_tolerance: f64) {
    let c = cylinder(flux, march);
    assert!(c.converged);
    assert!(
        (c.cp_max / 1.8116 - 1.0).abs() < cp_tolerance,
        "Cp_max = {}",
        c.cp_max
    );
    assert_smooth_shock(&c);
    assert_drag(&c);
}

/// The default flux, Newton to a residual drop of 1e-10: pitot pressure within 1 %
/// (issue acceptance).
#[test]
fn cylinder_at_mach_5_25_has_the_pitot_pressure_and_no_carbuncle() {
    assert_cylinder(FluxScheme::default(), NEWTON, 0.01);
}

/// SLAU2, the carbuncle-free AUSM-family flux. Its stagnation Cp is 1.2 % low on
/// this grid (less dissipative at the shock, more clipped by the limiter at the
/// smooth maximum); 2 % is asked.
#[test]
fn slau2_cylinder_is_carbuncle_free() {
    assert_cylinder(FluxScheme::Slau2, GMRES_TIGHT, 0.02);
}

/// HLLC with its anti-diffusion control (blended towards HLL where the pressure
/// sensor sees a shock), Newton handed over at 1e-3 to 1e-10 (1 467 iterations, 28
/// of them Newton, measured; LU-SGS alone took 3 752, docs/flow.md). Its stagnation
/// Cp is 1.5 % *above* pitot on this grid (1.8389), an error of the size of SLAU2's
/// 1.2 % below; 2 % is asked, as of SLAU2.
#[test]
fn hllc_cylinder_is_carbuncle_free() {
    assert_cylinder(FluxScheme::Hllc, late_newton(3000), 0.02);
}

/// HLLC with the smooth sensor and a smooth-flow HLL share of 1 − 0.64³ = 0.738
/// (the control that converges the coarse and medium rods, docs/flow.md), on the
/// march of the test above: 1 455 iterations to 4.8e-11, stagnation Cp 0.76 % above
/// pitot (1.8253; measured). Mostly HLL away from the shock, it is asked the default
/// flux's 1 %.
#[test]
fn hllc_with_an_hll_share_cylinder_is_carbuncle_free() {
    let march = March {
        anti_diffusion: AntiDiffusion {
            sensor: ShockSensor::Smooth,
            hll_share: 1.0 - 0.64f64.powi(3),
        },
        ..late_newton(3000)
    };
    assert_cylinder(FluxScheme::Hllc, march, 0.01);
}

/// AUSM+-up with the same control and Newton handed over at 1e-3 (3 440
/// iterations, 66 of them Newton, measured). Its `gmres` path, which converged in
/// 883 iterations, is not robust: after a change of the Gram–Schmidt passes' order
/// of summation alone it held 2e-5 after 1 500 (docs/flow.md). Its stagnation Cp is
/// 1.5 % above pitot (1.8390); 2 % is asked, as of the other non-default fluxes.
#[test]
fn ausm_plus_up_cylinder_is_carbuncle_free() {
    assert_cylinder(FluxScheme::AusmPlusUp, late_newton(4000), 0.02);
}

/// The rod's control for the low-dissipation fluxes (smooth sensor, HLL share
/// 1 − 0.64³, van Albada, half Rusanov's Jacobian in the preconditioner), started
/// with Rusanov (`start_flux`: Newton to 1e-4 with the shipped hand-over), then
/// Newton warm to 1e-10. From their own start-up both fluxes need a march at CFL 50
/// to 1e-3 before Newton can take over (above).
const RUSANOV_START: March = March {
    anti_diffusion: AntiDiffusion {
        sensor: ShockSensor::Smooth,
        hll_share: 0.737856,
    },
    limiter: LimiterKind::VanAlbada,
    preconditioner_blend: 0.5,
    start_flux: Some(FluxScheme::Rusanov),
    ..NEWTON
};

/// HLLC with [`RUSANOV_START`]: measured 44 Newton iterations to 7.0e-11 after 302
/// of the Rusanov start, stagnation Cp 1.8139 (+0.13 %); the default flux's 1 % is
/// asked.
#[test]
fn hllc_from_a_rusanov_start_converges_with_newton() {
    assert_cylinder(FluxScheme::Hllc, RUSANOV_START, 0.01);
}

/// AUSM+-up with [`RUSANOV_START`]: measured 43 Newton iterations to 5.0e-11,
/// stagnation Cp 1.8139 (+0.13 %), HLLC's to four digits.
#[test]
fn ausm_plus_up_from_a_rusanov_start_converges_with_newton() {
    assert_cylinder(FluxScheme::AusmPlusUp, RUSANOV_START, 0.01);
}

/// HLL with its rod defaults (its own start, van Albada, smooth wave speeds
/// w = 0.1) to 1e-10 with Newton, and from a Rusanov start the same. HLL has no
/// anti-diffusion to switch, so the default flux's 1 % is asked. Measured: from its
/// own start 414 iterations to 4.4e-11 (the LU-SGS start-up included), 2.8 s; from
/// the Rusanov start 34 Newton iterations to 4.9e-11 after 302; both stagnation Cp
/// 1.8135 (+0.10 %; Rusanov −0.62 %), stand-off 0.469 R.
#[test]
fn hll_from_either_start_converges_with_newton() {
    for start_flux in [None, Some(FluxScheme::Rusanov)] {
        let march = March {
            limiter: LimiterKind::VanAlbada,
            start_flux,
            wave_speed_smoothing: Numerics::default_wave_speed_smoothing(FluxScheme::Hll),
            ..NEWTON
        };
        assert_cylinder(FluxScheme::Hll, march, 0.01);
    }
}
