//! `[flow]`: numerics of the finite-volume Euler solver (`aerorod flow`). Every key
//! is optional; the defaults are those of [`crate::flow::Numerics::default`].
//!
//! ```toml
//! [flow]
//! flux = "rusanov"          # rusanov (default) | hll | slau2 | ausm+up | hllc
//! # start_flux = "rusanov"  # cold start with this flux to a drop of 1e-4, then `flux` (default: none)
//! order = 2                 # 1 | 2 (MUSCL)
//! limiter = "venkatakrishnan"  # venkatakrishnan | van-albada (default: by flux)
//! # shock_sensor = "min"   # hllc, ausm+up: min | smooth (their anti-diffusion control)
//! # hll_share = 0.0        # hllc, ausm+up: share of HLL away from shocks, [0, 1)
//! # wave_speed_smoothing = 0.0  # hll, hllc, ausm+up: smooth wave-speed switches, width / c̃ (default: by flux)
//! time_scheme = "newton"    # newton | lu-sgs | gmres | rk4
//! cfl = 50.0                # CFL cap of the ramp
//! residual_drop = 1e-6
//! max_iterations = 1000
//! # threads = 2             # default: all cores
//! model = "euler"           # euler | laminar | rans-sa (rod walls become no-slip)
//! # wall_temperature = 300  # K, no-slip walls (default: adiabatic)
//! grid_sequencing = true    # built-in mesh, Euler: start from the solutions on its coarser family members
//! ```

use serde::{Deserialize, Serialize};

use crate::flow::{
    AntiDiffusion, FlowModel, FluxScheme, LimiterKind, Numerics, ShockSensor, TimeScheme,
};

/// `[flow]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowSpec {
    /// Inviscid flux.
    pub flux: FluxScheme,
    /// The flux of a cold start (its grid sequencing included), solved to a drop
    /// of 1e-4 before `flux` takes over warm (default and equal to `flux`: none;
    /// [`crate::problem::FlowProblem::sequenced_start`]).
    pub start_flux: Option<FluxScheme>,
    /// Spatial order, 1 or 2.
    pub order: u8,
    /// Pseudo-time scheme.
    pub time_scheme: TimeScheme,
    /// CFL cap of the implicit schemes.
    pub cfl: f64,
    /// Initial CFL and its growth factor per iteration (≥ 1; default 2 for Newton
    /// with `rusanov` or `hllc`, 1.5 for Newton with `slau2` and for the viscous
    /// models, 1.1 otherwise:
    /// [`Numerics::default_cfl_growth`]).
    pub cfl_start: f64,
    pub cfl_growth: Option<f64>,
    /// CFL of the explicit RK4 scheme.
    pub cfl_explicit: f64,
    /// Limiter K of the threshold ε² of either limiter; it uses the mean rod
    /// diameter as length.
    pub limiter_k: f64,
    /// `venkatakrishnan` or `van-albada` (default [`Numerics::default_limiter`]:
    /// van Albada for Newton with `slau2`, Venkatakrishnan otherwise).
    pub limiter: Option<LimiterKind>,
    /// Freeze the limiter after this many second-order iterations (0: never; default
    /// 100, 150 for the viscous models) …
    pub limiter_freeze: Option<usize>,
    /// … or once the residual has stalled below this drop (0: never).
    pub limiter_freeze_drop: f64,
    /// Newton: the fraction (0 … 1) of the first-order Rusanov Jacobian blended
    /// into the preconditioner's (default [`Numerics::default_preconditioner_blend`]:
    /// ½ for `slau2`, 0 otherwise).
    pub preconditioner_blend: Option<f64>,
    /// Newton: the fraction (0, 1] of the first-order Jacobian's upwind part kept in
    /// the preconditioner (default [`Numerics::default_preconditioner_dissipation`]).
    pub preconditioner_dissipation: Option<f64>,
    /// `hllc` and `ausm+up`: the form of the pressure sensor of their anti-diffusion
    /// control, `min` (default) or `smooth` (differentiable), and the share
    /// s ∈ [0, 1) of HLL in their flux away from shocks (default 0: HLL only at
    /// shocks); the weight of the flux's anti-diffusion is at most 1 − s
    /// ([`crate::flow::shock_sensor`]).
    pub shock_sensor: ShockSensor,
    pub hll_share: f64,
    /// `hll`, `hllc` and `ausm+up`: the width w of the smooth minima and maxima
    /// that replace the switches of the HLL wave speeds (of HLL and HLLC, and of the
    /// HLL part of AUSM+-up) and of HLLC's star state, in units of the Roe-averaged
    /// sound speed (default: by flux, [`Numerics::default_wave_speed_smoothing`];
    /// 0: the exact switches; [`crate::flow::FluxConstants`]).
    pub wave_speed_smoothing: Option<f64>,
    /// Symmetric Gauss–Seidel sweeps per LU-SGS step.
    pub sgs_sweeps: usize,
    /// GMRES Krylov dimension and relative tolerance.
    pub krylov_dim: usize,
    pub krylov_tol: f64,
    /// `time_scheme = "newton"`: CFL cap (default [`Numerics::default_newton_cfl`]
    /// of the flux), Krylov dimension and relative tolerance.
    pub newton_cfl: Option<f64>,
    pub newton_krylov_dim: usize,
    pub newton_krylov_tol: f64,
    /// GMRES restarts of a Newton step whose cycle ends above its tolerance.
    pub newton_krylov_restarts: usize,
    /// The most Newton steps one preconditioner factorisation serves at a constant
    /// CFL (default [`Numerics::default_newton_preconditioner_lag`]; 1: every step).
    pub newton_preconditioner_lag: Option<usize>,
    /// The residual drop at which Newton's preconditioner becomes the ILU(0) of the
    /// half-slope Jacobian (default [`Numerics::HALF_SLOPE_DROP`]; 0: never).
    pub newton_half_slope_drop: Option<f64>,
    /// `time_scheme = "newton"`: Newton takes over from LU-SGS once the second-order
    /// residual has fallen to this fraction of its peak (1: at once).
    pub newton_switch: f64,
    /// … or, if positive, only once the residual drop has reached this value
    /// (the fraction, stall and 150-iteration rules off; 0: off, the default).
    pub newton_switch_drop: f64,
    /// Most iterations of the Rusanov first-order start (default 200, 60 for the
    /// viscous models), and of the chosen flux at first order; each start phase also
    /// ends at a residual drop of `phase_drop`.
    pub startup_iterations: Option<usize>,
    pub first_order_iterations: usize,
    pub phase_drop: f64,
    /// Stop at this residual drop …
    pub residual_drop: f64,
    /// … or after this many iterations …
    pub max_iterations: usize,
    /// … or when the resultant force changes by less than `cd_tolerance` times its
    /// magnitude over `cd_window` iterations.
    pub cd_tolerance: f64,
    pub cd_window: usize,
    /// Largest relative change of ρ and p per cell and iteration (default 0.5 for
    /// Newton with `rusanov` and the Euler model, 0.2 otherwise:
    /// [`Numerics::default_max_relative_update`]).
    pub max_relative_update: Option<f64>,
    /// CFL halvings after a divergence before giving up.
    pub max_retries: usize,
    /// Newton iterations without the residual halving (limiter frozen) that end a
    /// stalled solve, after one refreeze of the limiter; 0: never.
    pub stall_iterations: usize,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Bins of the sectional load q(x) along the rod.
    pub sectional_bins: usize,
    /// Physical model: `euler`, `laminar` or `rans-sa` (Spalart–Allmaras).
    pub model: FlowModel,
    /// Temperature of the no-slip walls, K (absent: adiabatic walls).
    pub wall_temperature: Option<f64>,
    /// Grid sequencing of a cold start on the built-in mesh: solve on the coarser
    /// meshes of its family first and start from their solution
    /// ([`crate::problem::FlowProblem::solve_cold`]). Euler only: the viscous
    /// models start cold whatever this says.
    pub grid_sequencing: bool,
}

impl Default for FlowSpec {
    fn default() -> Self {
        let n = Numerics::default();
        Self {
            flux: n.flux,
            start_flux: None,
            order: n.order,
            time_scheme: n.time_scheme,
            cfl: n.cfl_max,
            cfl_start: n.cfl_start,
            cfl_growth: None,
            cfl_explicit: n.cfl_explicit,
            limiter_k: n.limiter_k,
            limiter: None,
            limiter_freeze: None,
            limiter_freeze_drop: n.limiter_freeze_drop,
            preconditioner_blend: None,
            preconditioner_dissipation: None,
            shock_sensor: n.anti_diffusion.sensor,
            hll_share: n.anti_diffusion.hll_share,
            wave_speed_smoothing: None,
            sgs_sweeps: n.sgs_sweeps,
            krylov_dim: n.krylov_dim,
            krylov_tol: n.krylov_tol,
            newton_cfl: None,
            newton_krylov_dim: n.newton_krylov_dim,
            newton_krylov_tol: n.newton_krylov_tol,
            newton_krylov_restarts: n.newton_krylov_restarts,
            newton_preconditioner_lag: None,
            newton_half_slope_drop: None,
            newton_switch: n.newton_switch,
            newton_switch_drop: n.newton_switch_drop,
            startup_iterations: None,
            first_order_iterations: n.first_order_iterations,
            phase_drop: n.phase_drop,
            residual_drop: n.residual_drop,
            max_iterations: n.max_iterations,
            cd_tolerance: n.cd_tolerance,
            cd_window: n.cd_window,
            max_relative_update: None,
            max_retries: n.max_retries,
            stall_iterations: n.stall_iterations,
            threads: None,
            sectional_bins: 49,
            model: FlowModel::Euler,
            wall_temperature: None,
            grid_sequencing: true,
        }
    }
}

impl FlowSpec {
    /// `wave_speed_smoothing`, or the flux's default when the case gives none.
    pub fn wave_speed_smoothing(&self) -> f64 {
        self.wave_speed_smoothing
            .unwrap_or_else(|| Numerics::default_wave_speed_smoothing(self.flux))
    }

    /// The solver numerics; `limiter_length` (m) scales the limiter threshold. The
    /// keys left out take the model's defaults ([`Numerics::viscous_defaults`] for
    /// `laminar` and `rans-sa`, [`Numerics::euler_defaults`] of the flux and scheme
    /// otherwise).
    pub fn numerics(&self, limiter_length: f64) -> Numerics {
        let base = if self.model.is_viscous() {
            Numerics::viscous_defaults()
        } else {
            Numerics::euler_defaults(self.flux, self.time_scheme)
        };
        Numerics {
            flux: self.flux,
            order: self.order,
            limiter_k: self.limiter_k,
            limiter: self.limiter.unwrap_or(base.limiter),
            limiter_freeze: self.limiter_freeze.unwrap_or(base.limiter_freeze),
            limiter_freeze_drop: self.limiter_freeze_drop,
            limiter_length,
            preconditioner_blend: self
                .preconditioner_blend
                .unwrap_or(base.preconditioner_blend),
            preconditioner_dissipation: self
                .preconditioner_dissipation
                .unwrap_or(base.preconditioner_dissipation),
            time_scheme: self.time_scheme,
            cfl_start: self.cfl_start,
            cfl_growth: self.cfl_growth.unwrap_or(base.cfl_growth),
            cfl_max: self.cfl,
            cfl_explicit: self.cfl_explicit,
            sgs_sweeps: self.sgs_sweeps,
            krylov_dim: self.krylov_dim,
            krylov_tol: self.krylov_tol,
            newton_cfl_max: self
                .newton_cfl
                .unwrap_or_else(|| Numerics::default_newton_cfl(self.flux)),
            newton_krylov_dim: self.newton_krylov_dim,
            newton_krylov_tol: self.newton_krylov_tol,
            newton_krylov_restarts: self.newton_krylov_restarts,
            newton_preconditioner_lag: self
                .newton_preconditioner_lag
                .unwrap_or(base.newton_preconditioner_lag),
            newton_half_slope_drop: self
                .newton_half_slope_drop
                .unwrap_or(base.newton_half_slope_drop),
            newton_switch: self.newton_switch,
            newton_switch_drop: self.newton_switch_drop,
            newton_second_order: false,
            startup_iterations: self.startup_iterations.unwrap_or(base.startup_iterations),
            first_order_iterations: self.first_order_iterations,
            phase_drop: self.phase_drop,
            max_iterations: self.max_iterations,
            residual_drop: self.residual_drop,
            cd_tolerance: self.cd_tolerance,
            cd_window: self.cd_window,
            max_relative_update: self.max_relative_update.unwrap_or(base.max_relative_update),
            max_retries: self.max_retries,
            stall_iterations: self.stall_iterations,
            anti_diffusion: AntiDiffusion {
                sensor: self.shock_sensor,
                hll_share: self.hll_share,
            },
            wave_speed_smoothing: self.wave_speed_smoothing(),
            ..Numerics::default()
        }
    }
}

/// Range checks of `[flow]`; each failure names the key.
pub(super) fn validate_flow(f: &FlowSpec) -> Result<(), (String, String)> {
    let bad = |key: &str, msg: String| Err((format!("flow.{key}"), msg));
    if !(f.order == 1 || f.order == 2) {
        return bad("order", format!("must be 1 or 2 (got {})", f.order));
    }
    for (key, v) in [
        ("cfl", f.cfl),
        ("cfl_start", f.cfl_start),
        ("cfl_explicit", f.cfl_explicit),
        ("limiter_k", f.limiter_k),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(key, format!("must be a positive number (got {v})"));
        }
    }
    if let Some(c) = f.newton_cfl.filter(|c| !(c.is_finite() && *c > 0.0)) {
        return bad("newton_cfl", format!("must be a positive number (got {c})"));
    }
    if let Some(b) = f.preconditioner_blend.filter(|b| !(0.0..=1.0).contains(b)) {
        return bad(
            "preconditioner_blend",
            format!("must lie in [0, 1] (got {b})"),
        );
    }
    if let Some(d) = f
        .preconditioner_dissipation
        .filter(|d| !(*d > 0.0 && *d <= 1.0))
    {
        return bad(
            "preconditioner_dissipation",
            format!("must lie in (0, 1] (got {d})"),
        );
    }
    if !(0.0..1.0).contains(&f.hll_share) {
        return bad(
            "hll_share",
            format!("must lie in [0, 1) (got {})", f.hll_share),
        );
    }
    if let Some(w) = f.wave_speed_smoothing.filter(|w| !(0.0..=1.0).contains(w)) {
        return bad(
            "wave_speed_smoothing",
            format!("must lie in [0, 1] (got {w})"),
        );
    }
    if let Some(g) = f.cfl_growth.filter(|g| !(g.is_finite() && *g >= 1.0)) {
        return bad("cfl_growth", format!("must be >= 1 (got {g})"));
    }
    for (key, v) in [
        ("residual_drop", Some(f.residual_drop)),
        ("phase_drop", Some(f.phase_drop)),
        ("krylov_tol", Some(f.krylov_tol)),
        ("newton_krylov_tol", Some(f.newton_krylov_tol)),
        ("max_relative_update", f.max_relative_update),
    ] {
        if let Some(v) = v.filter(|v| !(*v > 0.0 && *v < 1.0)) {
            return bad(key, format!("must lie in (0, 1) (got {v})"));
        }
    }
    if !(f.newton_switch > 0.0 && f.newton_switch <= 1.0) {
        return bad(
            "newton_switch",
            format!("must lie in (0, 1] (got {})", f.newton_switch),
        );
    }
    if !(0.0..1.0).contains(&f.newton_switch_drop) {
        return bad(
            "newton_switch_drop",
            format!("must lie in [0, 1) (got {})", f.newton_switch_drop),
        );
    }
    if !(0.0..1.0).contains(&f.limiter_freeze_drop) {
        return bad(
            "limiter_freeze_drop",
            format!("must lie in [0, 1) (got {})", f.limiter_freeze_drop),
        );
    }
    if let Some(v) = f.newton_half_slope_drop {
        if !(0.0..1.0).contains(&v) {
            return bad(
                "newton_half_slope_drop",
                format!("must lie in [0, 1) (got {v})"),
            );
        }
    }
    if !(f.cd_tolerance.is_finite() && f.cd_tolerance >= 0.0) {
        return bad(
            "cd_tolerance",
            format!("must be >= 0 (got {})", f.cd_tolerance),
        );
    }
    for (key, v) in [
        ("max_iterations", f.max_iterations),
        ("sgs_sweeps", f.sgs_sweeps),
        ("krylov_dim", f.krylov_dim),
        ("newton_krylov_dim", f.newton_krylov_dim),
        (
            "newton_preconditioner_lag",
            f.newton_preconditioner_lag.unwrap_or(1),
        ),
        ("sectional_bins", f.sectional_bins),
    ] {
        if v == 0 {
            return bad(key, "must be at least 1".into());
        }
    }
    if let Some(t) = f.wall_temperature {
        if !(t.is_finite() && t > 0.0) {
            return bad(
                "wall_temperature",
                format!("must be a positive temperature in K (got {t})"),
            );
        }
        if !f.model.is_viscous() {
            return bad(
                "wall_temperature",
                "applies to no-slip walls: set model = \"laminar\" or \"rans-sa\"".into(),
            );
        }
    }
    if f.threads == Some(0) {
        return bad("threads", "must be at least 1".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The flux-dependent defaults (Newton's CFL cap, the per-cell update limit) follow
    /// the flux, scheme and model unless the case sets them; a bad value names the key.
    #[test]
    fn newton_defaults_follow_the_flux() {
        let num = |toml_text: &str| {
            let f: FlowSpec = toml::from_str(toml_text).unwrap();
            let n = f.numerics(0.004);
            (n.newton_cfl_max, n.max_relative_update)
        };
        assert_eq!(num(""), (1e6, 0.5));
        assert_eq!(num("flux = \"ausm+up\""), (1e4, 0.2));
        assert_eq!(num("flux = \"slau2\""), (1e6, 0.2));
        assert_eq!(num("flux = \"hllc\""), (1e6, 0.2));
        assert_eq!(num("time_scheme = \"lu-sgs\"").1, 0.2);
        assert_eq!(num("model = \"laminar\"").1, 0.2);
        assert_eq!(num("flux = \"ausm+up\"\nnewton_cfl = 1e6").0, 1e6);
        assert_eq!(
            num("flux = \"slau2\"\nnewton_cfl = 300.0\nmax_relative_update = 0.4"),
            (300.0, 0.4)
        );
        let mut bad = FlowSpec {
            newton_cfl: Some(0.0),
            ..Default::default()
        };
        assert_eq!(validate_flow(&bad).unwrap_err().0, "flow.newton_cfl");
        bad.newton_cfl = None;
        bad.max_relative_update = Some(1.5);
        let key = validate_flow(&bad).unwrap_err().0;
        assert_eq!(key, "flow.max_relative_update");
    }

    /// `shock_sensor` and `hll_share` reach the numerics; left out, the control is
    /// the min sensor with no share; a share outside [0, 1) names the key.
    #[test]
    fn anti_diffusion_keys() {
        let control = |toml_text: &str| {
            let f: FlowSpec = toml::from_str(toml_text).unwrap();
            f.numerics(0.004).anti_diffusion
        };
        assert_eq!(control("flux = \"hllc\""), AntiDiffusion::default());
        assert_eq!(
            control("flux = \"hllc\"\nshock_sensor = \"smooth\"\nhll_share = 0.5"),
            AntiDiffusion {
                sensor: ShockSensor::Smooth,
                hll_share: 0.5
            }
        );
        assert!(toml::from_str::<FlowSpec>("shock_sensor = \"max\"").is_err());
        for share in [1.0, -0.1, f64::NAN] {
            let bad = FlowSpec {
                hll_share: share,
                ..Default::default()
            };
            assert_eq!(validate_flow(&bad).unwrap_err().0, "flow.hll_share");
        }
    }

    #[test]
    fn defaults_and_unknown_keys() {
        let f: FlowSpec = toml::from_str("flux = \"hllc\"\norder = 1").unwrap();
        assert_eq!(f.flux, FluxScheme::Hllc);
        assert_eq!(f.order, 1);
        assert_eq!(f.residual_drop, 1e-6);
        assert!(toml::from_str::<FlowSpec>("cfl_max = 3").is_err());
        assert!(validate_flow(&FlowSpec {
            order: 3,
            ..Default::default()
        })
        .unwrap_err()
        .0
        .contains("flow.order"));
        let v: FlowSpec = toml::from_str("model = \"rans-sa\"\nwall_temperature = 300.0").unwrap();
        assert_eq!(v.model, FlowModel::RansSa);
        assert_eq!(v.wall_temperature, Some(300.0));
        assert!(validate_flow(&v).is_ok());
        assert!(toml::from_str::<FlowSpec>("model = \"k-omega\"").is_err());
        for bad in [
            FlowSpec {
                wall_temperature: Some(-1.0),
                model: FlowModel::Laminar,
                ..Default::default()
            },
            FlowSpec {
                wall_temperature: Some(300.0),
                ..Default::default()
            },
        ] {
            assert!(validate_flow(&bad)
                .unwrap_err()
                .0
                .contains("flow.wall_temperature"));
        }
    }
}
