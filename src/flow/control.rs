//! Controllers of the steady iteration, each one concept: the start-up phases, the
//! CFL (geometric ramp with switched-evolution-relaxation cut-back), the stopping
//! tests, and the divergence recovery (restart from the last good state).

use super::flux::FluxScheme;
use super::gas::Cons;
use super::settings::{Numerics, TimeScheme};
use super::FlowError;
use crate::linalg::Halving;
use crate::Vec3;

/// Start-up phases (skipped on a warm start): 0 = Rusanov first order, 1 = the
/// chosen flux first order, 2 = the chosen flux at the chosen order. A phase ends
/// when the residual has dropped by `phase_drop` or its iteration budget is spent.
/// The last phase also decides when the limiter freezes.
#[derive(Debug, Clone, Copy)]
pub struct Phases {
    pub phase: u8,
    /// Iterations of the current phase.
    pub iterations: usize,
    /// The residual has stalled below `limiter_freeze_drop` in the last phase.
    dropped_to_freeze: bool,
    /// The last phase's progress.
    halving: Halving,
    /// Whether reaching `limiter_freeze_drop` freezes the limiter (not on a warm
    /// start, which begins below it with a limiter not yet relaxed on this state).
    freeze_on_drop: bool,
}

impl Phases {
    /// `skip_startup`: begin in the last phase (warm or grid-sequenced starts);
    /// `freeze_on_drop`: see [`Self::note_drop`].
    pub fn new(skip_startup: bool, freeze_on_drop: bool) -> Self {
        Self {
            phase: if skip_startup { 2 } else { 0 },
            iterations: 0,
            dropped_to_freeze: false,
            halving: Halving::default(),
            freeze_on_drop,
        }
    }

    /// Iterations without the residual halving that make a stall.
    const STALL: usize = 5;

    /// Records the residual drop of the last evaluation: once the last phase's
    /// residual has stalled (not halved for [`Self::STALL`] iterations) below
    /// `limiter_freeze_drop`, the limiter (and the shock sensor) stay frozen.
    /// Near convergence their switches can chatter and stall Newton (HLLC on the
    /// coarse rod: 15 iterations at 1.2e-6 until the iteration rule froze them);
    /// frozen early, at 6e-4 while the shock still moved, HLLC did not converge. A
    /// residual that keeps falling is left live, so that a converging solve (Rusanov)
    /// solves the live-limiter problem, whose solution does not depend on the path.
    pub fn note_drop(&mut self, num: &Numerics, drop: f64) {
        if !self.is_final() || !self.freeze_on_drop {
            return;
        }
        let since = self.halving.note(drop);
        if drop <= num.limiter_freeze_drop && since >= Self::STALL {
            self.dropped_to_freeze = true;
        }
    }

    /// Whether the limiter is frozen in this iteration: second order, in the last
    /// phase, after `limiter_freeze` iterations of it or once its residual has
    /// stalled below `limiter_freeze_drop`.
    pub fn limiter_frozen(&self, num: &Numerics) -> bool {
        self.is_final()
            && num.order >= 2
            && (self.dropped_to_freeze
                || (num.limiter_freeze > 0 && self.iterations > num.limiter_freeze))
    }

    /// Moves to the next phase if this one is done (`drop`: its last residual drop,
    /// NaN before its first iteration). Returns true when the phase changed.
    pub fn advance(&mut self, num: &Numerics, drop: f64) -> bool {
        let budget = match self.phase {
            0 => num.startup_iterations,
            1 => num.first_order_iterations,
            _ => return false,
        };
        if self.iterations < budget && (drop.is_nan() || drop > num.phase_drop) {
            return false;
        }
        self.phase += 1;
        self.iterations = 0;
        if self.phase == 1 && (num.flux == FluxScheme::Rusanov || num.order < 2) {
            self.phase = 2;
        }
        true
    }

    /// The flux and whether MUSCL is on in this phase.
    pub fn scheme(&self, num: &Numerics) -> (FluxScheme, bool) {
        match self.phase {
            0 => (FluxScheme::Rusanov, false),
            1 => (num.flux, false),
            _ => (num.flux, num.order >= 2),
        }
    }

    pub fn is_final(&self) -> bool {
        self.phase == 2
    }
}

/// When Newton takes over from its LU-SGS start-up: in the second-order phase, once
/// the residual has fallen to `newton_switch` × its peak in that phase, for the
/// Euler equations once LU-SGS stalls (its best residual has not halved in
/// [`Self::STALL`] iterations), or after [`Self::MAX_LU_SGS`] second-order
/// iterations; with a positive `newton_switch_drop`, instead only once the residual
/// drop has reached it (HLLC on the cylinder slab: Newton fails from the stall at
/// 0.1–0.2, converges from 1e-3; docs/flow.md). While the
/// bow shock settles and the limiter switches, a Newton step lowers the coarse rod's
/// residual by only ≈ 0.7 for the cost of ≈ 20 LU-SGS steps, which lower it by
/// ≈ 0.93 each; Newton pays once the iteration nears its quadratic end-game.
#[derive(Debug, Clone, Copy)]
pub struct Handover {
    peak: f64,
    iterations: usize,
    halving: Halving,
    on_stall: bool,
}

impl Handover {
    /// Most second-order LU-SGS iterations (the rod presets need 48 to 76).
    pub const MAX_LU_SGS: usize = 150;
    /// Second-order LU-SGS iterations without the best residual halving that make a
    /// stall. The rod presets halve it every 10–15 iterations; on the one-cell
    /// cylinder slab LU-SGS creeps (−1 % per iteration) and drifts towards a state
    /// with near-vacuum cells in the bow shock, from which Newton does not recover
    /// when it takes over after the 150 iterations (stalled at 4e-2), while from
    /// the stall 20 iterations in it converges to 1e-10.
    pub const STALL: usize = 20;

    /// `on_stall`: hand over at an LU-SGS stall (the Euler equations). Not for the
    /// viscous models: the SA flat plate's second-order LU-SGS holds ≈ 1e-3 while
    /// its boundary layer develops, and Newton taken over there stalls (2.5e-3
    /// after 473 iterations), where after the 150 iterations it converges.
    pub fn new(on_stall: bool) -> Self {
        Self {
            peak: 0.0,
            iterations: 0,
            halving: Halving::default(),
            on_stall,
        }
    }

    /// Records the residual drop of a second-order iteration; true when Newton
    /// should take over.
    pub fn ready(&mut self, num: &Numerics, drop: f64) -> bool {
        self.peak = self.peak.max(drop);
        self.iterations += 1;
        let since = self.halving.note(drop);
        if num.newton_switch_drop > 0.0 {
            return drop <= num.newton_switch_drop;
        }
        num.newton_switch >= 1.0
            || drop <= num.newton_switch * self.peak
            || (self.on_stall && since >= Self::STALL)
            || self.iterations > Self::MAX_LU_SGS
    }
}

/// What to do about a Newton solve whose residual has stopped falling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StallAction {
    Continue,
    /// Recompute the frozen limiter (and shock sensor) once at the current state.
    Refreeze,
    /// End the solve: it will not converge on this path.
    Stop,
}

/// The stall watch of Newton with the limiter frozen (or at first order) and a CFL
/// near its cap, where the residual is smooth and each iteration should lower it:
/// `stall_iterations` iterations without the best residual halving make a stall.
/// The first stall
/// refreezes the limiter at the current state (a limiter frozen on a transient
/// can leave a switch, such as the positivity fallback, chattering: the medium rod
/// frozen 2 iterations after the hand-over cycled with period 5 between 2.7e-7 and
/// 1.3e-6 for 400 iterations, at any CFL cap); the second ends the solve.
#[derive(Debug, Clone, Copy, Default)]
pub struct StallWatch {
    halving: Halving,
    refrozen: bool,
}

impl StallWatch {
    /// The fraction of the CFL cap above which an iteration counts as a Newton
    /// step that should lower the residual. Below it the pseudo-time step sets the
    /// pace: the SA flat plate of `tests/flow_sa_plate.rs` holds a drop of ≈ 1e-3
    /// for 300 iterations at CFL 100–260 (its linear solves failing and cutting the
    /// CFL) and then converges. The medium rod's cycle above ran at 2·10⁵–10⁶.
    pub const NEWTON_CFL: f64 = 1e-2;

    /// Records the residual drop of a watched iteration.
    pub fn note(&mut self, num: &Numerics, drop: f64) -> StallAction {
        if num.stall_iterations == 0 {
            return StallAction::Continue;
        }
        if self.halving.note(drop) < num.stall_iterations {
            return StallAction::Continue;
        }
        self.halving = Halving::from(drop);
        if self.refrozen || num.order < 2 {
            StallAction::Stop
        } else {
            self.refrozen = true;
            StallAction::Refreeze
        }
    }

    /// Starts the watch afresh (the iteration is not watched: the limiter is live
    /// or LU-SGS is still marching).
    pub fn restart(&mut self) {
        self.halving = Halving::default();
    }
}

/// The CFL: grows by `cfl_growth` per iteration up to `cap`, halves (not below
/// `cfl_start`) when the residual jumps by more than 2×; the cap halves after each
/// divergence. With `ser`, switched evolution relaxation (Mulder & van Leer, J.
/// Comput. Phys. 59 (1985) 232–246): CFL ← CFL · cfl_growth · r, r = ‖R_prev‖/‖R‖
/// (the factor bounded to [0.1, `SER_MAX_FACTOR`]), so that the CFL follows the
/// residual's fall to its Newton limit; but it halves whenever the step's linear
/// solve failed (ended above [`LINEAR_FAILURE`]), because such a step is no Newton
/// step and a smaller pseudo-time step makes the next system easier. The cut stops
/// at `cfl_max`, the CFL the LU-SGS start-up marched at.
#[derive(Debug, Clone, Copy)]
pub struct Cfl {
    pub cfl: f64,
    pub cap: f64,
    pub retries: usize,
    ser: bool,
    prev_norm: f64,
}

/// Largest CFL growth per iteration of the SER controller.
const SER_MAX_FACTOR: f64 = 4.0;

/// A linear solve that leaves more than this fraction of its residual has failed.
/// Without the cut, SLAU2 on the coarse paper rod (second order, to 1e-10) climbed
/// to CFL 10⁶ while GMRES(30) ended at 0.95–0.99 relative and stalled at 4.5e-4;
/// with it, it converges (thresholds 0.5 / 0.7 / 0.8 / 0.9: 272 / 132 / 170 / 147
/// iterations). The SA flat plate of `tests/flow_sa_plate.rs` no longer converges
/// with 0.7 or 0.8 (431 iterations with 0.9, 414 without the cut). Rusanov's solves
/// on the rod end at ≤ 0.3.
const LINEAR_FAILURE: f64 = 0.9;

/// A linear solve that ended at the relative residual `linear` succeeded.
pub fn linear_solve_succeeded(linear: f64) -> bool {
    linear <= LINEAR_FAILURE
}

impl Cfl {
    pub fn new(start: f64, cap: f64, ser: bool) -> Self {
        Self {
            cfl: start,
            cap,
            retries: 0,
            ser,
            prev_norm: f64::INFINITY,
        }
    }

    /// The CFL range and law of `scheme` (SER for Newton).
    pub fn for_scheme(scheme: TimeScheme, num: &Numerics) -> Self {
        let (start, cap) = super::stepper::cfl_range(scheme, num);
        Self::new(start, cap, scheme == TimeScheme::Newton)
    }

    /// The CFL of a solve's first iteration. A warm Newton start sits near the
    /// steady state of a nearby problem, inside Newton's basin: it begins half-way
    /// (geometrically) up to the cap, 10³ for the default 10⁶ (coarse coupled run:
    /// 3 Newton iterations per warm solve, against 29 from `cfl_start`).
    pub fn for_start(scheme: TimeScheme, num: &Numerics, warm: bool) -> Self {
        let mut cfl = Self::for_scheme(scheme, num);
        if warm && scheme == TimeScheme::Newton {
            cfl.cfl = cfl.cap.sqrt().max(cfl.cfl);
        }
        cfl
    }

    /// Hands the iteration to `scheme`'s CFL range and law, keeping the CFL reached
    /// and the retries spent (each has halved the cap).
    pub fn switch_scheme(&mut self, scheme: TimeScheme, num: &Numerics) {
        let next = Self::for_scheme(scheme, num);
        self.cap = next.cap * 0.5f64.powi(self.retries as i32);
        self.ser = next.ser;
        self.cfl = self.cfl.clamp(next.cfl, next.cap);
    }

    /// Forgets the last residual (a new phase or a restart).
    pub fn reset_history(&mut self) {
        self.prev_norm = f64::INFINITY;
    }

    /// The CFL of the next iteration after one with residual norm `norm` whose
    /// linear solve (if any) reached the relative residual `linear`.
    pub fn update(&mut self, num: &Numerics, norm: f64, linear: Option<f64>) {
        let failed = linear.is_some_and(|l| !linear_solve_succeeded(l));
        self.cfl = if self.ser && failed {
            (0.5 * self.cfl).clamp(num.cfl_max.min(self.cap), self.cap)
        } else if self.ser {
            let r = if self.prev_norm.is_finite() {
                self.prev_norm / norm
            } else {
                1.0
            };
            let factor = if r < 1.0 {
                r.max(0.1)
            } else {
                (num.cfl_growth * r).min(SER_MAX_FACTOR)
            };
            (self.cfl * factor).clamp(num.cfl_start.min(self.cap), self.cap)
        } else if norm > 2.0 * self.prev_norm {
            (0.5 * self.cfl).max(num.cfl_start)
        } else {
            (self.cfl * num.cfl_growth).min(self.cap)
        };
        self.prev_norm = norm;
    }

    /// Halves the cap after a divergence, or fails once the retries are used up.
    pub fn diverged(
        &mut self,
        num: &Numerics,
        iteration: usize,
        cell: Option<usize>,
    ) -> Result<(), FlowError> {
        self.retries += 1;
        if self.retries > num.max_retries {
            return Err(FlowError::Diverged {
                iteration,
                cell,
                cfl: self.cfl,
                retries: num.max_retries,
            });
        }
        self.cap *= 0.5;
        self.cfl = num.cfl_start.min(self.cap);
        Ok(())
    }
}

/// The force-settled stop: the resultant force F changed by less than
/// `tolerance` |F| over the last `window` iterations, |F(k) − F(k − w)| < tol |F(k)|.
/// Scaled by the force itself, so that it means the same at α = 90° (C_D ≈ 1.2) as
/// at α = 0 (a small axial force), where an absolute C_D tolerance fires early.
#[derive(Debug, Clone)]
pub struct ForceSettled {
    tolerance: f64,
    window: usize,
    history: Vec<Vec3>,
}

impl ForceSettled {
    pub fn new(tolerance: f64, window: usize) -> Self {
        Self {
            tolerance,
            window,
            history: Vec::new(),
        }
    }

    /// Records the force of this iteration; true when it has settled.
    pub fn push(&mut self, force: Vec3) -> bool {
        self.history.push(force);
        let (n, w) = (self.history.len(), self.window);
        if self.tolerance <= 0.0 || w == 0 || n <= w {
            return false;
        }
        let change = (force - self.history[n - 1 - w]).norm();
        change < self.tolerance * force.norm()
    }

    /// Forgets the history (after a restart).
    pub fn clear(&mut self) {
        self.history.clear();
    }
}

/// The last good state, every array of it: the mean flow U and the SA ν̃ (empty
/// without the model). Saved every `EVERY` iterations; a divergence restarts from it.
#[derive(Debug, Clone)]
pub struct GoodState {
    cons: Vec<Cons>,
    nu_tilde: Vec<f64>,
}

impl GoodState {
    /// Iterations between saves.
    pub const EVERY: usize = 10;

    pub fn new(cons: &[Cons], nu_tilde: &[f64]) -> Self {
        Self {
            cons: cons.to_vec(),
            nu_tilde: nu_tilde.to_vec(),
        }
    }

    pub fn save(&mut self, cons: &[Cons], nu_tilde: &[f64]) {
        self.cons.copy_from_slice(cons);
        self.nu_tilde.clear();
        self.nu_tilde.extend_from_slice(nu_tilde);
    }

    /// Restores every state array from the last good state.
    pub fn restart_from_good(&self, cons: &mut [Cons], nu_tilde: &mut Vec<f64>) {
        cons.copy_from_slice(&self.cons);
        nu_tilde.clone_from(&self.nu_tilde);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limiter freezes after `limiter_freeze` iterations of the last phase or,
    /// on a cold or sequenced start, once the residual has stalled below
    /// `limiter_freeze_drop`, and stays frozen; a warm start keeps the iteration rule
    /// only; never at first order or in a start-up phase.
    #[test]
    fn limiter_freezes_by_iterations_or_by_residual_drop() {
        let num = Numerics {
            order: 2,
            limiter_freeze: 100,
            limiter_freeze_drop: 1e-4,
            ..Numerics::default()
        };
        let mut cold = Phases::new(false, true);
        for _ in 0..10 {
            cold.note_drop(&num, 1e-6);
        }
        assert!(!cold.limiter_frozen(&num), "start-up phase");
        // Halving every iteration: converging, left live however low.
        let mut sequenced = Phases::new(true, true);
        for k in 0..20 {
            sequenced.note_drop(&num, 1e-3 * 0.4f64.powi(k));
        }
        assert!(!sequenced.limiter_frozen(&num), "converging");
        // Flat above the threshold: live; flat below it for 5 iterations: frozen.
        let mut stalled = Phases::new(true, true);
        for _ in 0..10 {
            stalled.note_drop(&num, 2e-4);
        }
        assert!(!stalled.limiter_frozen(&num), "above limiter_freeze_drop");
        for k in 0..5 {
            stalled.note_drop(&num, 9e-5 * (1.0 - 0.01 * k as f64));
        }
        assert!(!stalled.limiter_frozen(&num), "4 iterations since halving");
        stalled.note_drop(&num, 8.9e-5);
        assert!(stalled.limiter_frozen(&num), "stalled");
        stalled.note_drop(&num, 3e-3);
        assert!(stalled.limiter_frozen(&num), "sticky");
        let mut warm = Phases::new(true, false);
        for _ in 0..10 {
            warm.note_drop(&num, 1e-9);
        }
        assert!(!warm.limiter_frozen(&num));
        warm.iterations = 101;
        assert!(warm.limiter_frozen(&num));
        let first_order = Numerics { order: 1, ..num };
        assert!(!warm.limiter_frozen(&first_order));
        let off = Numerics {
            limiter_freeze: 0,
            limiter_freeze_drop: 0.0,
            ..num
        };
        let mut never = Phases::new(true, true);
        for _ in 0..10 {
            never.note_drop(&off, 1e-12);
        }
        never.iterations = 10_000;
        assert!(!never.limiter_frozen(&off));
    }

    /// A residual that halves is never a stall; one that stays flat for
    /// `stall_iterations` is: first a refreeze, a full window later a stop; at first
    /// order (no limiter to refreeze) at once a stop; 0 switches the watch off.
    #[test]
    fn stall_watch_refreezes_then_stops() {
        let num = Numerics {
            stall_iterations: 4,
            ..Numerics::default()
        };
        let mut falling = StallWatch::default();
        for k in 0..20 {
            let drop = 0.4f64.powi(k);
            assert_eq!(falling.note(&num, drop), StallAction::Continue);
        }
        let mut flat = StallWatch::default();
        let actions: Vec<_> = (0..10).map(|_| flat.note(&num, 1e-6)).collect();
        use StallAction::*;
        let expected = [Continue, Continue, Continue, Continue, Refreeze];
        assert_eq!(actions[..5], expected);
        assert_eq!(actions[5..], [Continue, Continue, Continue, Stop, Continue]);
        let first_order = Numerics { order: 1, ..num };
        let mut flat = StallWatch::default();
        let actions: Vec<_> = (0..5).map(|_| flat.note(&first_order, 1e-6)).collect();
        assert_eq!(actions[4], Stop);
        let off = Numerics {
            stall_iterations: 0,
            ..num
        };
        let mut flat = StallWatch::default();
        assert!((0..100).all(|_| flat.note(&off, 1e-6) == Continue));
        // A restart (the limiter thawed) forgets the flat stretch.
        let mut watch = StallWatch::default();
        (0..4).for_each(|_| _ = watch.note(&num, 1e-6));
        watch.restart();
        assert_eq!(watch.note(&num, 1e-6), Continue);
    }

    /// Newton takes over at `newton_switch` of the peak, at an LU-SGS stall
    /// (the best residual not halved in `Handover::STALL` iterations; not for the
    /// viscous models), and at the
    /// latest after `Handover::MAX_LU_SGS` iterations; never before while LU-SGS
    /// keeps halving its residual above the switch level.
    #[test]
    fn handover_at_the_switch_level_or_at_a_stall() {
        let num = Numerics {
            newton_switch: 0.02,
            ..Numerics::default()
        };
        let mut falling = Handover::new(true);
        let ready: Vec<bool> = (0..12)
            .map(|k| falling.ready(&num, 0.6f64.powi(k)))
            .collect();
        // 0.6⁸ = 0.0168 is the first drop at or below 0.02 × 1.
        assert_eq!(ready.iter().position(|&r| r), Some(8));
        let mut creeping = Handover::new(true);
        let first = (0..200)
            .position(|k| creeping.ready(&num, 0.1 * 0.99f64.powi(k)))
            .unwrap();
        assert_eq!(first, Handover::STALL);
        let mut viscous = Handover::new(false);
        let first = (0..200)
            .position(|k| viscous.ready(&num, 0.1 * 0.99f64.powi(k)))
            .unwrap();
        assert_eq!(first, Handover::MAX_LU_SGS);
        let low_switch = Numerics {
            newton_switch: 1e-6,
            ..num
        };
        let mut halving_slowly = Handover::new(true);
        let first = (0..500)
            .position(|k| halving_slowly.ready(&low_switch, 0.5f64.powf(k as f64 / 19.0)))
            .unwrap();
        assert_eq!(first, Handover::MAX_LU_SGS);
        // A hand-over drop: LU-SGS marches past the stall and the cap until it.
        let late = Numerics {
            newton_switch_drop: 1e-3,
            ..num
        };
        let mut creeping = Handover::new(true);
        let first = (0..2000)
            .position(|k| creeping.ready(&late, 0.1 * 0.99f64.powi(k)))
            .unwrap();
        // 0.1 · 0.99^k ≤ 1e-3 first at k = 459.
        assert_eq!(first, 459);
    }

    /// At α = 0 the force is a small axial drag: an absolute tolerance of 1e-5 on
    /// C_D (the former criterion) would stop while C_D = 0.05 still drifts 1.2 %
    /// over a window; the scaled criterion waits until the drift is below 1e-5 |F|.
    #[test]
    fn force_settled_scales_with_the_force() {
        let mut s = ForceSettled::new(1e-5, 2);
        // F drifting by 0.02 % of itself per iteration: an absolute change of 2e-5 ·
        // 0.05 = 1e-6 per window, well below an absolute 1e-5.
        let f = |k: usize| Vec3::new(0.05 * (1.0 + 2e-4 * k as f64), 0.0, 0.0);
        assert!(!(0..20).any(|k| s.push(f(k))));
        // Settled to 1e-7 relative per iteration: stops once the window has filled.
        let mut s = ForceSettled::new(1e-5, 2);
        let g = |k: usize| Vec3::new(0.05 * (1.0 + 1e-7 * k as f64), 0.0, 1e-3);
        let stops: Vec<bool> = (0..4).map(|k| s.push(g(k))).collect();
        assert_eq!(stops, [false, false, true, true]);
    }

    /// SER grows the CFL with the residual's fall, but a failed linear solve halves
    /// it whatever the residual did, and a solve that met its target leaves SER alone.
    #[test]
    fn failed_linear_solve_halves_the_cfl() {
        let num = Numerics::default();
        let mut c = Cfl::new(100.0, 1e6, true);
        c.update(&num, 1.0, Some(0.2));
        c.update(&num, 0.5, Some(0.2));
        // No history on the first update (r = 1), then r = 2.
        let grown = 100.0 * num.cfl_growth * (num.cfl_growth * 2.0);
        assert!((c.cfl - grown).abs() < 1e-9 * grown);
        c.update(&num, 0.25, Some(0.95));
        assert!((c.cfl - 0.5 * grown).abs() < 1e-9 * grown);
        // Not below the LU-SGS cap cfl_max.
        for _ in 0..40 {
            c.update(&num, 0.25, Some(f64::NAN));
        }
        assert_eq!(c.cfl, num.cfl_max);
        // LU-SGS's law ignores it (no SER).
        let mut l = Cfl::new(10.0, 50.0, false);
        l.update(&num, 1.0, Some(0.99));
        assert!((l.cfl - 10.0 * num.cfl_growth).abs() < 1e-12);
    }

    /// A restart restores U and ν̃ alike (the runaway-residual branch once restored
    /// only U).
    #[test]
    fn restart_restores_every_array() {
        let mut good = GoodState::new(&[[1.0; 5]; 3], &[0.5; 3]);
        good.save(&[[2.0; 5]; 3], &[0.25; 3]);
        let (mut u, mut nu) = (vec![[9.0; 5]; 3], vec![7.0; 3]);
        good.restart_from_good(&mut u, &mut nu);
        assert_eq!(u, vec![[2.0; 5]; 3]);
        assert_eq!(nu, vec![0.25; 3]);
    }
}
