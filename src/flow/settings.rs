//! Solver inputs: the free stream, the numerics, the boundary conditions and the
//! force reference. Plain structs with `Default` where a default makes sense.

use serde::{Deserialize, Serialize};

use super::bc::BoundaryKind;
use super::flux::FluxScheme;
use super::forces::ForceReference;
use super::gas::{Gas, Prim};
use super::reconstruction::LimiterKind;
use super::shock_sensor::AntiDiffusion;
use super::viscous::{FlowModel, Transport};
use crate::Vec3;

/// The undisturbed upstream state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freestream {
    pub gas: Gas,
    pub mach: f64,
    pub prim: Prim,
}

impl Freestream {
    /// From M∞, p∞ (Pa), T∞ (K) and the flow direction (normalised here).
    pub fn new(gas: Gas, mach: f64, pressure: f64, temperature: f64, direction: Vec3) -> Self {
        let rho = pressure / (gas.r * temperature);
        let c = (gas.gamma * gas.r * temperature).sqrt();
        Self {
            gas,
            mach,
            prim: Prim {
                rho,
                vel: direction.normalize() * (mach * c),
                p: pressure,
            },
        }
    }

    /// q∞ = ½ ρ∞ V∞², Pa.
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.prim.rho * self.prim.vel.norm_squared()
    }

    /// V∞, m/s.
    pub fn speed(&self) -> f64 {
        self.prim.vel.norm()
    }
}

/// Pseudo-time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum TimeScheme {
    /// Backward Euler, LU-SGS (matrix-free symmetric Gauss–Seidel): cheap
    /// iterations, but at second order on the rod it converges linearly and slowly
    /// (coarse: 1e-8 after 407 iterations; fine: 3.6e-4 after 700), so the coupled
    /// runs' loads stay noisy (docs/flow.md).
    #[serde(rename = "lu-sgs")]
    LuSgs,
    /// Backward Euler, Jacobian-free flexible GMRES preconditioned by LU-SGS.
    #[serde(rename = "gmres")]
    Gmres,
    /// Explicit four-stage Runge–Kutta (Jameson coefficients ¼, ⅓, ½, 1).
    #[serde(rename = "rk4")]
    Rk4,
    /// Pseudo-transient Newton–Krylov (the default): GMRES on the full Jacobian
    /// (matrix-free), preconditioned by the block ILU(0) of the assembled
    /// first-order Jacobian, with a switched-evolution-relaxation CFL up to
    /// `newton_cfl_max`, after an LU-SGS start-up. On the coarse paper rod (Rusanov,
    /// second order) it reaches a residual drop of 1e-10 in 38 iterations after a
    /// grid-sequencing level (13 of them Newton), and a warm coupled solve
    /// converges in 3 (docs/flow.md).
    #[default]
    #[serde(rename = "newton")]
    Newton,
}

/// Numerical parameters of the steady solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    pub flux: FluxScheme,
    /// Spatial order, 1 or 2.
    pub order: u8,
    /// Venkatakrishnan K of the threshold ε² = (K h / limiter_length)³ q∞². The default
    /// 0.3 keeps a Mach 5 bow shock limited on the built-in meshes (h/D up to ≈ 0.15 at
    /// the shock): Venkatakrishnan's K = 5, meant for unit-chord meshes, gives ε ≈ ½ V∞
    /// there, leaves the shock nearly unlimited and the AUSM-family fluxes oscillate.
    pub limiter_k: f64,
    /// Venkatakrishnan (per cell, frozen once the residual stalls) or van Albada (per
    /// face, differentiable).
    pub limiter: LimiterKind,
    /// Freeze the limiter after this many second-order iterations (0: never), the
    /// usual cure for limiter "chatter" that stalls steady convergence.
    pub limiter_freeze: usize,
    /// … or once the residual has stalled (not halved in 5 iterations) below this
    /// drop (cold and grid-sequenced starts; 0: never).
    pub limiter_freeze_drop: f64,
    /// Reference length of the limiter threshold, m.
    pub limiter_length: f64,
    pub time_scheme: TimeScheme,
    /// Initial CFL, its per-iteration growth factor and its cap.
    pub cfl_start: f64,
    pub cfl_growth: f64,
    pub cfl_max: f64,
    /// CFL of the explicit scheme (cap).
    pub cfl_explicit: f64,
    /// Newton: the fraction of the first-order Rusanov Jacobian blended into the
    /// preconditioner's Jacobian of a non-Rusanov flux (0: the flux's own, 1:
    /// Rusanov's); see [`Self::default_preconditioner_blend`].
    pub preconditioner_blend: f64,
    /// Newton: the fraction of the first-order Jacobian's upwind part (its
    /// difference from the central flux's ½ A_n) kept in the preconditioner's
    /// internal-face blocks (1: all of it); see
    /// [`Self::default_preconditioner_dissipation`].
    pub preconditioner_dissipation: f64,
    /// Symmetric Gauss–Seidel sweeps per implicit step.
    pub sgs_sweeps: usize,
    /// GMRES: Krylov dimension and relative linear tolerance.
    pub krylov_dim: usize,
    pub krylov_tol: f64,
    /// Newton: CFL cap, Krylov dimension and the tightest relative linear tolerance
    /// of the Eisenstat–Walker forcing ([`super::newton`]).
    pub newton_cfl_max: f64,
    pub newton_krylov_dim: usize,
    pub newton_krylov_tol: f64,
    /// Restarts of GMRES(`newton_krylov_dim`) while a cycle ends above the forcing
    /// tolerance (0: one cycle).
    pub newton_krylov_restarts: usize,
    /// The most Newton steps one factorisation of the preconditioner serves: it is
    /// kept while the CFL stays where it was factorised (at the cap) and each linear
    /// solve succeeds (1: factorise at every step).
    pub newton_preconditioner_lag: usize,
    /// Newton's preconditioner becomes the ILU(0) of the half-slope Jacobian
    /// ([`super::half_slope`]) once the residual drop has fallen to this (0: never;
    /// second order with the Venkatakrishnan limiter, Euler only).
    pub newton_half_slope_drop: f64,
    /// Newton takes over from the LU-SGS start-up once the second-order residual has
    /// fallen to this fraction of its peak (1: at the start of the second-order phase).
    pub newton_switch: f64,
    /// … but if positive, only once the residual drop (against the cold start's
    /// reference) has reached this value: the `newton_switch`, stall and
    /// iteration-cap rules of [`super::control::Handover`] are then off and LU-SGS
    /// marches until it gets there (0: off, the default). For a start-up whose
    /// LU-SGS creeps but whose Newton fails from the early state (HLLC and
    /// AUSM+-up on the cylinder slab, docs/flow.md).
    pub newton_switch_drop: f64,
    /// GMRES Jacobian of the full second-order residual (Newton) instead of the
    /// first-order one (defect correction, more robust).
    pub newton_second_order: bool,
    /// Most start-up iterations with the positivity-preserving Rusanov flux (first order).
    pub startup_iterations: usize,
    /// Most iterations of the chosen flux at first order before MUSCL is switched on.
    pub first_order_iterations: usize,
    /// A start-up phase also ends once the residual has dropped by this factor.
    pub phase_drop: f64,
    pub max_iterations: usize,
    /// Stop when the residual norm has dropped by this factor.
    pub residual_drop: f64,
    /// Stop when the resultant force settles, |F(k) − F(k − cd_window)| <
    /// cd_tolerance |F(k)| (0 disables; [`super::control::ForceSettled`]).
    pub cd_tolerance: f64,
    pub cd_window: usize,
    /// Largest relative change of ρ and p per cell and iteration.
    pub max_relative_update: f64,
    /// CFL halvings (restarts from the last good state) before giving up.
    pub max_retries: usize,
    /// Newton iterations with the limiter frozen (or at first order) in which the
    /// residual does not halve that make a stall ([`super::control::StallWatch`]);
    /// 0: never.
    pub stall_iterations: usize,
    /// A residual this many times above the reference counts as a divergence.
    pub divergence_growth: f64,
    /// The anti-diffusion control of HLLC and AUSM+-up: the sensor form and the
    /// smooth-flow HLL share (`shock_sensor`, `hll_share`).
    pub anti_diffusion: AntiDiffusion,
    /// The width of the smooth wave-speed switches of HLLC and of AUSM+-up's HLL
    /// part (`wave_speed_smoothing`; 0: exact, [`super::FluxConstants`]).
    pub wave_speed_smoothing: f64,
}

impl Numerics {
    /// Newton's CFL cap when the case gives none: 10⁶, but 10⁴ for AUSM+-up. On the
    /// coarse rod at second order AUSM+-up reached 8e-6 at CFL 10⁶ and then cycled
    /// between 5e-6 and 1e-4 with period ≈ 2 (limiter frozen, no positivity
    /// fallback face, the linear solves alternating between 0.07 and 0.3): Newton
    /// overshooting at the kinks of its flux near the slip line behind the large
    /// end. Capped at 10⁴ it converged to 4.6e-11 in 92 iterations (10³: 142).
    /// The other fluxes keep 10⁶: at 10⁴ Rusanov took 54 iterations (191 Krylov
    /// steps) against 53 (177), SLAU2 the same 147, HLLC 108 against 115.
    pub fn default_newton_cfl(flux: FluxScheme) -> f64 {
        match flux {
            FluxScheme::AusmPlusUp => 1e4,
            _ => 1e6,
        }
    }

    /// The width of the smooth wave-speed switches when the case gives none
    /// (`wave_speed_smoothing`): 0.1 for HLL, 0 (the exact switches) otherwise. With
    /// the exact switches HLL from a Rusanov start converged the coarse rod to 1e-10
    /// in 23 iterations (0.1: 19) and the medium rod to 1e-8 in 54, 40 of them to
    /// reach 2.8e-4 (0.1: 26 in all): Newton meets the kinks of the wave speeds'
    /// minima and maxima at the leeward separation (docs/flow.md, *HLL on every
    /// grid*). The other fluxes keep the exact switches their measurements had.
    pub fn default_wave_speed_smoothing(flux: FluxScheme) -> f64 {
        match flux {
            FluxScheme::Hll => 0.1,
            _ => 0.0,
        }
    }

    /// The CFL growth of [`Default`] and of the schemes and fluxes that gain
    /// nothing from a faster one.
    pub const CFL_GROWTH: f64 = 1.1;

    /// The residual drop at which the half-slope Jacobian takes over Newton's
    /// preconditioner by default (`newton_half_slope_drop`).
    pub const HALF_SLOPE_DROP: f64 = 3e-6;

    /// The CFL growth per iteration when the case gives none (`cfl_growth`: the
    /// LU-SGS start-up's ramp and the factor of Newton's SER law): 2 for Newton
    /// with Rusanov, HLL or HLLC, 1.1 otherwise. Coarse paper rod, second order, to
    /// 1e-10, 1.1 → 2: Rusanov 53 → 38 iterations (177 → 154 Krylov steps, 4.3 →
    /// 2.8 s, C_D the same to 10 digits), HLLC 115 → 92; but SLAU2 147 → 329 and
    /// AUSM+-up stalled at 3.2e-5, so they keep 1.1. SLAU2 with its default van
    /// Albada limiter ([`Self::default_limiter`]): 136 iterations at 1.1, 77 at 1.5,
    /// 83 at 2 (to one C_D), so it takes 1.5. Medium rod (Rusanov, to 1e-8):
    /// 58 → 47 iterations, 198 → 213 steps, the same wall time back to back
    /// (docs/flow.md, *The CFL growth*). The case reader applies it; a `Numerics`
    /// built in code keeps [`Default`]'s 1.1 unless it sets `cfl_growth`.
    pub fn default_cfl_growth(flux: FluxScheme, scheme: TimeScheme) -> f64 {
        match (scheme, flux) {
            (TimeScheme::Newton, FluxScheme::Rusanov | FluxScheme::Hll | FluxScheme::Hllc) => 2.0,
            (TimeScheme::Newton, FluxScheme::Slau2) => 1.5,
            _ => Self::CFL_GROWTH,
        }
    }

    /// The slope limiter when the case gives none (`limiter`): van Albada for Newton
    /// with SLAU2 or HLL, Venkatakrishnan otherwise. SLAU2 converges with the
    /// Venkatakrishnan limiter only once it is frozen, to a C_D that moved by up to
    /// 4e-4 between paths (197 iterations on the coarse rod), and it failed on the
    /// medium rod; with the differentiable van Albada limiter, live throughout, it
    /// takes 77 iterations (`cfl_growth` 1.5) to one C_D, and the medium rod
    /// reaches 1e-8 (docs/flow.md, *The van Albada limiter*). The other fluxes do
    /// better with Venkatakrishnan: Rusanov 35 against 36 iterations with a coarse
    /// C_D 1.8 % below the fine one against 2.5 %, AUSM+-up 86 against 96, and HLLC, whose
    /// live shock sensor then stalls, 91 against a stall at 7e-4. HLL takes van
    /// Albada so that no answer depends on where a limiter froze (the second flux
    /// of the grid study; coarse rod: 23 iterations, against 39 with
    /// Venkatakrishnan's).
    pub fn default_limiter(flux: FluxScheme, scheme: TimeScheme) -> LimiterKind {
        match (scheme, flux) {
            (TimeScheme::Newton, FluxScheme::Slau2 | FluxScheme::Hll) => LimiterKind::VanAlbada,
            _ => LimiterKind::Venkatakrishnan,
        }
    }

    /// The per-cell update limit of [`Default`] and of the schemes and fluxes that
    /// gain nothing from a wider one.
    pub const MAX_RELATIVE_UPDATE: f64 = 0.2;

    /// The most Newton steps one preconditioner factorisation serves when the case
    /// gives none (`newton_preconditioner_lag`): 100 for Newton with Rusanov or HLL
    /// (in effect, while the CFL stays at one value and the solves succeed), 1
    /// otherwise. At the CFL cap the time term is 10⁻⁶ of the flux Jacobian's
    /// diagonal, and the first-order Jacobian of the state a step earlier
    /// preconditions as well as the current one. Medium rod, to 1e-8, lag 1 / 3 /
    /// 100: HLL 210 / 209 / 209 Krylov steps with 10 of its 20 factorisations
    /// saved, Rusanov 210 each with 3 of 13, the same iterations; fine rod,
    /// Rusanov, 100: 80 iterations and 579 steps against 81 and 561, 18 of 46
    /// saved. HLLC and AUSM+-up took more iterations on the coarse rod (96 against
    /// 91, 99 against 86), SLAU2 the same 77, so they keep 1 (docs/flow.md,
    /// *Reusing the preconditioner at the CFL cap*).
    pub fn default_newton_preconditioner_lag(flux: FluxScheme, scheme: TimeScheme) -> usize {
        match (scheme, flux) {
            (TimeScheme::Newton, FluxScheme::Rusanov | FluxScheme::Hll) => 100,
            _ => 1,
        }
    }

    /// The largest relative change of ρ and p per cell and iteration when the case
    /// gives none (`max_relative_update`): 0.5 for Newton with Rusanov, 0.2
    /// otherwise. On the fine rod the 0.2 limit clipped the Newton update in
    /// 1 700–8 600 cells (of 1.9 M) per iteration while the bow shock settled.
    /// Rusanov, 0.2 → 0.5, second order: coarse rod to 1e-10 38 → 33 iterations
    /// (C_D the same to 10 digits), medium to 1e-8 47 → 40, fine to 1e-8 79 → 67
    /// (763 → 744 Krylov steps); 1.0 on the medium rod took 78. With 0.5 SLAU2
    /// took 269 iterations on the coarse rod instead of 147 and AUSM+-up 130
    /// instead of 92, so they (and HLLC) keep 0.2 (docs/flow.md, *The per-cell
    /// update limit*). The case reader applies it ([`Self::euler_defaults`]).
    pub fn default_max_relative_update(flux: FluxScheme, scheme: TimeScheme) -> f64 {
        match (scheme, flux) {
            (TimeScheme::Newton, FluxScheme::Rusanov) => 0.5,
            _ => Self::MAX_RELATIVE_UPDATE,
        }
    }

    /// The preconditioner blend when the case gives none (`preconditioner_blend`):
    /// ½ for Newton with SLAU2, 0 otherwise. On the medium rod the block ILU(0) of
    /// SLAU2's own first-order Jacobian is unstable: its preconditioned vectors
    /// reach 10⁴–10⁶ free-stream units at the low-speed leeward wall (≤ 8 on the
    /// coarse rod), the linear solves fail at CFL above 50, and the solve took 466
    /// iterations to 1e-8; half Rusanov's keeps them ≤ 1.3 and it takes 107
    /// (coarse rod to 1e-10: 74 → 77 iterations, 718 → 488 Krylov steps; a share
    /// of ¼ stalled on the medium rod at 6e-7, Rusanov's alone took 113 on the
    /// coarse). HLLC took 128 iterations with ½ instead of 91, AUSM+-up 86 as
    /// before, so they keep their own (docs/flow.md, *SLAU2 on the medium rod*).
    /// HLL took ½ while it started from Rusanov with a differenced Jacobian (fine
    /// rod 63 iterations against 87). From its own start with its exact Jacobian,
    /// its own alone takes fewer Krylov steps on every grid: coarse rod 66
    /// iterations against 67, medium 84 and 210 Krylov steps against 85 and 233,
    /// fine 134 and 736 against 132 and 875 (docs/flow.md, *The exact HLL Jacobian*).
    pub fn default_preconditioner_blend(flux: FluxScheme, scheme: TimeScheme) -> f64 {
        match (scheme, flux) {
            (TimeScheme::Newton, FluxScheme::Slau2) => 0.5,
            _ => 0.0,
        }
    }

    /// The share of the upwind part of the first-order Jacobian kept in the
    /// preconditioner when the case gives none (`preconditioner_dissipation`): ¾ for
    /// Newton with Rusanov, 1 otherwise. The second-order residual's dissipation acts
    /// on reconstructed jumps, which are small for smooth modes, so its Jacobian lies
    /// nearer the central one than the first-order Jacobian does. Krylov steps to the
    /// stop with 1 / ¾ / 0.6, Rusanov: coarse rod (1e-10) 162 / 152 / 143, medium
    /// (1e-8) 210 / 185 / 193, the same iterations and C_D; HLL, already less
    /// dissipative, took 254 with ¾ and 212 with 0.9 against 209 on the medium rod
    /// (docs/flow.md, *Less dissipation in the preconditioner*).
    pub fn default_preconditioner_dissipation(flux: FluxScheme, scheme: TimeScheme) -> f64 {
        match (scheme, flux) {
            (TimeScheme::Newton, FluxScheme::Rusanov) => 0.75,
            _ => 1.0,
        }
    }

    /// Whether the half-slope preconditioner can serve these solves: Newton at
    /// second order with the Venkatakrishnan limiter (J_½ holds its φ fixed,
    /// frozen or not: near convergence a live φ hardly moves; van Albada's face
    /// slopes are not linearised there), stopping at least a decade
    /// below `newton_half_slope_drop` (for less its assembly and factorisation
    /// would serve a step or two, at 2.5 times the memory of J₁), for a flux
    /// with exact face Jacobians (Rusanov, HLL). For the others the differenced
    /// assembly, repeated every step at their lag of one, costs more than it
    /// saves: coarse HLLC 213 end-game Krylov steps against 280, but 2–5 s slower
    /// in 15–19 s (docs/flow.md).
    pub fn half_slope_serves(&self) -> bool {
        self.time_scheme == TimeScheme::Newton
            && self.flux.has_exact_jacobians()
            && self.order == 2
            && self.limiter == LimiterKind::Venkatakrishnan
            && self.newton_half_slope_drop > 0.0
            && self.residual_drop <= 0.1 * self.newton_half_slope_drop
    }

    /// The defaults of the Euler model for a flux and time scheme: [`Default`] with
    /// the limiter, the CFL growth, the per-cell update limit, the preconditioner
    /// blend, its dissipation and its lag of that pair (the wave-speed smoothing, by
    /// flux for every model, is [`crate::case::FlowSpec::wave_speed_smoothing`]'s).
    pub fn euler_defaults(flux: FluxScheme, scheme: TimeScheme) -> Self {
        Self {
            preconditioner_blend: Self::default_preconditioner_blend(flux, scheme),
            preconditioner_dissipation: Self::default_preconditioner_dissipation(flux, scheme),
            limiter: Self::default_limiter(flux, scheme),
            cfl_growth: Self::default_cfl_growth(flux, scheme),
            max_relative_update: Self::default_max_relative_update(flux, scheme),
            newton_preconditioner_lag: Self::default_newton_preconditioner_lag(flux, scheme),
            ..Self::default()
        }
    }

    /// The defaults of the viscous models (`laminar`, `rans-sa`): a shorter Rusanov
    /// start-up (60 iterations instead of 200), a faster CFL growth (1.5 instead of
    /// 1.1 per iteration, also the SER factor of Newton) and a later limiter freeze
    /// (150 second-order iterations instead of 100). On the wall-resolved mesh
    /// (`target_y_plus = 1`) the first-order LU-SGS start-up never reaches its
    /// `phase_drop` (4.8e-3 after 200 iterations), and Newton's CFL then climbed
    /// through a flat residual at 1.1× per iteration. The live limiter does not
    /// converge there (it chatters at 4e-4), and the converged C_D depends on where
    /// it froze (medium rod: 1.2328 / 1.2382 / 1.2413 frozen after 100 / 150 / 200).
    /// Coarse rod, to 1e-8: `rans-sa` 412 → 277 iterations, `laminar` 376 → 232, at
    /// less wall time; medium `rans-sa` converges in 333 (before: 4.2e-2 after the 500
    /// of `max_iterations`); docs/viscous.md.
    pub fn viscous_defaults() -> Self {
        Self {
            startup_iterations: 60,
            cfl_growth: 1.5,
            limiter_freeze: 150,
            ..Self::default()
        }
    }
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            flux: FluxScheme::default(),
            order: 2,
            limiter_k: 0.3,
            limiter: LimiterKind::default(),
            limiter_freeze: 100,
            limiter_freeze_drop: 1e-4,
            limiter_length: 1.0,
            time_scheme: TimeScheme::default(),
            cfl_start: 1.0,
            cfl_growth: Self::CFL_GROWTH,
            cfl_max: 50.0,
            cfl_explicit: 1.0,
            preconditioner_blend: 0.0,
            preconditioner_dissipation: 1.0,
            sgs_sweeps: 1,
            krylov_dim: 10,
            krylov_tol: 0.05,
            newton_cfl_max: Self::default_newton_cfl(FluxScheme::default()),
            newton_krylov_dim: 30,
            newton_krylov_tol: 1e-3,
            newton_krylov_restarts: 0,
            newton_preconditioner_lag: 1,
            newton_half_slope_drop: Self::HALF_SLOPE_DROP,
            newton_switch: 0.02,
            newton_switch_drop: 0.0,
            newton_second_order: false,
            startup_iterations: 200,
            first_order_iterations: 100,
            phase_drop: 1e-3,
            max_iterations: 1000,
            residual_drop: 1e-6,
            cd_tolerance: 1e-5,
            cd_window: 50,
            max_relative_update: Self::MAX_RELATIVE_UPDATE,
            max_retries: 6,
            stall_iterations: 30,
            divergence_growth: 1e4,
            anti_diffusion: AntiDiffusion::default(),
            wave_speed_smoothing: 0.0,
        }
    }
}

/// Everything [`solve`](super::solve) needs besides the mesh and the state.
#[derive(Debug, Clone)]
pub struct FlowSettings {
    pub freestream: Freestream,
    pub numerics: Numerics,
    /// Boundary condition per patch name (every patch of the mesh; built by
    /// `crate::problem::PatchTable::conditions`).
    pub boundaries: Vec<(String, BoundaryKind)>,
    /// Where and how to integrate forces (None: no forces, no C_D stop).
    pub forces: Option<ForceReference>,
    /// Euler, laminar or RANS-SA, and the transport properties of the viscous models.
    pub model: FlowModel,
    pub transport: Transport,
}

impl FlowSettings {
    /// The boundary condition of a patch.
    pub fn boundary_for(&self, patch: &str) -> Option<BoundaryKind> {
        self.boundaries
            .iter()
            .find(|(n, _)| n == patch)
            .map(|(_, k)| *k)
    }
}
