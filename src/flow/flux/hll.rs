//! HLL flux (Harten, Lax & van Leer, SIAM Rev. 25 (1983) 35–61) with Einfeldt's
//! (Roe-averaged) wave-speed estimates, and the anti-diffusion control that blends a
//! less dissipative flux towards it at shocks (after HLLC-ADC, Simon & Mandal,
//! J. Comput. Phys. 378 (2019) 477–496).
//!
//! F_HLL = [S_R F_L − S_L F_R + S_L S_R (U_R − U_L)] / (S_R − S_L) for S_L < 0 < S_R,
//! the upwind exact flux otherwise; S_L = min(uₙL − c_L, ũₙ − c̃),
//! S_R = max(uₙR + c_R, ũₙ + c̃) (Toro, Riemann Solvers, 3rd ed., Eqs. 10.21, 10.52).
//! Written with S_L⁻ = min(S_L, 0) and S_R⁺ = max(S_R, 0) (Einfeldt, Munz, Roe &
//! Sjögreen, J. Comput. Phys. 92 (1991) 273–295) the upwind cases are the same
//! formula; `[flow] wave_speed_smoothing` makes those minima and maxima smooth.

use crate::flow::gas::{Cons, Gas, Prim};
use crate::flow::jacobian::{Block, Vec5};
use crate::Vec3;

/// f = ω³ from the multidimensional pressure sensor ω = min p_min/p_max over the
/// faces of both cells of a face (ω = 1 in uniform flow; across the rod's Mach 5.25
/// bow shock ω ≈ 0.03 … 0.3, so f ≈ 3·10⁻⁵ … 3·10⁻²: HLL there).
#[inline]
pub fn antidiffusion_weight(omega: f64) -> f64 {
    omega.clamp(0.0, 1.0).powi(3)
}

/// The smooth minimum ½ (a + b − √((a − b)² + d²)) of width d: at most d/2 below
/// min(a, b), equal to it far from a = b, and infinitely differentiable for d > 0.
#[inline]
fn smooth_min(a: f64, b: f64, d: f64) -> f64 {
    smooth_min_with_partials(a, b, d).0
}

/// [`smooth_min`] and its partial derivatives (∂/∂a, ∂/∂b, ∂/∂d) = (½(1 − t),
/// ½(1 + t), −½ d/ρ), ρ = √((a − b)² + d²), t = (a − b)/ρ.
#[inline]
fn smooth_min_with_partials(a: f64, b: f64, d: f64) -> (f64, [f64; 3]) {
    let root = ((a - b) * (a - b) + d * d).sqrt();
    let t = (a - b) / root;
    (
        0.5 * (a + b - root),
        [0.5 * (1.0 - t), 0.5 * (1.0 + t), -0.5 * d / root],
    )
}

/// The four speeds Einfeldt's estimates choose from: the one-sided uₙL − c_L and
/// uₙR + c_R, and the Roe-averaged ũₙ and c̃ (Toro, Eq. 10.52: √ρ-weighted u and H,
/// c̃² = (γ−1)(H̃ − |ũ|²/2)).
struct Estimates {
    left: f64,
    right: f64,
    un: f64,
    c: f64,
}

impl Estimates {
    /// The estimates of the face with unit normal `n` and Roe averages `roe`.
    #[inline]
    fn new(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, roe: &Roe) -> Self {
        Self {
            left: l.vel.dot(n) - gas.sound_speed(l),
            right: r.vel.dot(n) + gas.sound_speed(r),
            un: roe.vel.dot(n),
            c: roe.c,
        }
    }

    /// (S_L, S_R), with `smoothing` w > 0 the [`smooth_min`] of width w c̃ in place of
    /// every minimum and maximum (see [`einfeldt_speeds`]).
    #[inline]
    fn speeds(&self, smoothing: f64) -> (f64, f64) {
        let (a, b, c) = (self.left, self.right, self.c);
        if smoothing > 0.0 {
            let d = smoothing * c;
            let smooth_max = |x: f64, y: f64| -smooth_min(-x, -y, d);
            return (
                smooth_min(smooth_min(a, self.un - c, d), 0.0, d),
                smooth_max(smooth_max(b, self.un + c), 0.0),
            );
        }
        (a.min(self.un - c), b.max(self.un + c))
    }

    /// The partial derivatives of S_L and of S_R of [`Self::speeds`] with respect to
    /// (left, right, ũₙ, c̃): through the two nested minima of each (their widths
    /// w c̃ included), or, with exact switches, those of the estimate chosen.
    fn speed_partials(&self, smoothing: f64) -> [[f64; 4]; 2] {
        let (c, w) = (self.c, smoothing);
        if w > 0.0 {
            let d = w * c;
            let (inner, p) = smooth_min_with_partials(self.left, self.un - c, d);
            let (_, q) = smooth_min_with_partials(inner, 0.0, d);
            let sl = [
                q[0] * p[0],
                0.0,
                q[0] * p[1],
                q[0] * (p[2] * w - p[1]) + q[2] * w,
            ];
            // S_R = −smooth_min(−smooth_max(right, ũₙ + c̃), 0), with
            // smooth_max(x, y) = −smooth_min(−x, −y).
            let (inner, p) = smooth_min_with_partials(-self.right, -(self.un + c), d);
            let (_, q) = smooth_min_with_partials(inner, 0.0, d);
            let sr = [
                0.0,
                q[0] * p[0],
                q[0] * p[1],
                q[0] * (p[1] - p[2] * w) - q[2] * w,
            ];
            return [sl, sr];
        }
        let sl = if self.left <= self.un - c {
            [1.0, 0.0, 0.0, 0.0]
        } else {
            [0.0, 0.0, 1.0, -1.0]
        };
        let sr = if self.right >= self.un + c {
            [0.0, 1.0, 0.0, 0.0]
        } else {
            [0.0, 0.0, 1.0, 1.0]
        };
        [sl, sr]
    }
}

/// The Roe averages of a face: ũ, H̃ and c̃ with the weights √ρ.
struct Roe {
    /// √ρ_L, √ρ_R.
    root: [f64; 2],
    vel: Vec3,
    h: f64,
    c: f64,
}

impl Roe {
    #[inline]
    fn new(gas: &Gas, l: &Prim, r: &Prim) -> Self {
        let root = [l.rho.sqrt(), r.rho.sqrt()];
        let wgt = 1.0 / (root[0] + root[1]);
        let vel = (l.vel * root[0] + r.vel * root[1]) * wgt;
        let h = (gas.total_enthalpy(l) * root[0] + gas.total_enthalpy(r) * root[1]) * wgt;
        // c̃² > 0 for physical states; the floor keeps round-off from a root of < 0.
        let c = (gas.gm1 * (h - 0.5 * vel.norm_squared()))
            .max(1e-300)
            .sqrt();
        Self { root, vel, h, c }
    }

    /// (∂ũₙ/∂U, ∂c̃/∂U) with respect to the state `w` of side `k` (0: L, 1: R). With
    /// R = √ρ of that side and W = √ρ_L + √ρ_R:
    /// ∂ũ/∂U = [−(u + ũ)/2, I, 0] / (R W),
    /// ∂H̃/∂U = [(γ−1)q² − H − H̃)/2, −(γ−1)uᵀ, γ] / (R W),
    /// ∂c̃/∂U = (γ−1)/(2c̃) (∂H̃/∂U − ũᵀ ∂ũ/∂U).
    fn gradients(&self, gas: &Gas, w: &Prim, n: &Vec3, k: usize) -> [Vec5; 2] {
        let g1 = gas.gm1;
        let s = 1.0 / (self.root[k] * (self.root[0] + self.root[1]));
        let mass = -0.5 * (w.vel + self.vel);
        let d_un = Vec5::new(mass.dot(n), n.x, n.y, n.z, 0.0) * s;
        let h = gas.total_enthalpy(w);
        let d_h = Vec5::new(
            0.5 * (g1 * w.vel.norm_squared() - h - self.h),
            -g1 * w.vel.x,
            -g1 * w.vel.y,
            -g1 * w.vel.z,
            gas.gamma,
        ) * s;
        let u = self.vel;
        let u_d_u = Vec5::new(u.dot(&mass), u.x, u.y, u.z, 0.0) * s;
        [d_un, (d_h - u_d_u) * (0.5 * g1 / self.c)]
    }
}

/// Einfeldt's wave-speed estimates (S_L, S_R) for the face with unit normal `n`.
/// With `smoothing` = w > 0 the choices between the two estimates and the clips
/// S_L⁻ = min(S_L, 0), S_R⁺ = max(S_R, 0) are [`smooth_min`]s of width w c̃, so
/// S_L < 0 < S_R always (the upwind cases are the formula's limit) and the flux has
/// no switch where a wave speed or the two estimates cross; w = 0: the exact ones.
#[inline]
pub(super) fn einfeldt_speeds(
    gas: &Gas,
    l: &Prim,
    r: &Prim,
    n: &Vec3,
    smoothing: f64,
) -> (f64, f64) {
    Estimates::new(gas, l, r, n, &Roe::new(gas, l, r)).speeds(smoothing)
}

/// The gradients [∂S/∂U_L, ∂S/∂U_R] of S_L and of S_R of [`einfeldt_speeds`], by
/// the chain rule from their `partials` with respect to (left, right, ũₙ, c̃)
/// ([`Estimates::speed_partials`]) through the Roe averages `roe`
/// ([`Roe::gradients`]), ∂(uₙ ∓ c)/∂U of each side by
/// [`Gas::normal_velocity_gradient`] and [`Gas::sound_speed_gradient`].
fn einfeldt_speed_gradients(
    gas: &Gas,
    (l, r): (&Prim, &Prim),
    n: &Vec3,
    roe: &Roe,
    partials: [[f64; 4]; 2],
) -> [[Vec5; 2]; 2] {
    let one_sided = |w: &Prim, sign: f64| {
        gas.normal_velocity_gradient(w, n) + gas.sound_speed_gradient(w) * sign
    };
    let zero = Vec5::zeros();
    // Per side k: the gradients of (left, right, ũₙ, c̃) with respect to U_k.
    let sides = [
        (l, 0, one_sided(l, -1.0), zero),
        (r, 1, zero, one_sided(r, 1.0)),
    ]
    .map(|(w, k, d_left, d_right)| {
        let [d_un, d_c] = roe.gradients(gas, w, n, k);
        [d_left, d_right, d_un, d_c]
    });
    partials.map(|d| sides.map(|g| g[0] * d[0] + g[1] * d[1] + g[2] * d[2] + g[3] * d[3]))
}

/// [∂F/∂U_L, ∂F/∂U_R] of the HLL flux, exact. With D = S_R − S_L:
/// ∂F/∂U_L = (S_R A_L − S_L S_R I)/D + (∂F/∂S_L) ∇_L S_Lᵀ + (∂F/∂S_R) ∇_L S_Rᵀ,
/// ∂F/∂U_R = (S_L S_R I − S_L A_R)/D + (∂F/∂S_L) ∇_R S_Lᵀ + (∂F/∂S_R) ∇_R S_Rᵀ,
/// ∂F/∂S_L = (F − F_R + S_R ΔU)/D, ∂F/∂S_R = (F_L + S_L ΔU − F)/D, A the Euler
/// normal-flux Jacobian and ∇S from [`einfeldt_speed_gradients`]; the upwind
/// cases (exact speeds, S_L ≥ 0 or S_R ≤ 0) are [A_L, 0] and [0, A_R].
pub fn hll_jacobians(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, smoothing: f64) -> [Block; 2] {
    let roe = Roe::new(gas, l, r);
    let estimates = Estimates::new(gas, l, r, n, &roe);
    let (s_l, s_r) = estimates.speeds(smoothing);
    let (al, ar) = (
        gas.normal_flux_jacobian(l, n),
        gas.normal_flux_jacobian(r, n),
    );
    if s_l >= 0.0 {
        return [al, Block::zeros()];
    }
    if s_r <= 0.0 {
        return [Block::zeros(), ar];
    }
    let (fl, fr) = (
        Vec5::from(gas.normal_flux(l, n)),
        Vec5::from(gas.normal_flux(r, n)),
    );
    let jump = Vec5::from(gas.to_cons(r)) - Vec5::from(gas.to_cons(l));
    let inv = 1.0 / (s_r - s_l);
    let f = (fl * s_r - fr * s_l + jump * (s_l * s_r)) * inv;
    let (df_dsl, df_dsr) = ((f - fr + jump * s_r) * inv, (fl + jump * s_l - f) * inv);
    let partials = estimates.speed_partials(smoothing);
    let [ds_l, ds_r] = einfeldt_speed_gradients(gas, (l, r), n, &roe, partials);
    let identity = Block::identity() * (s_l * s_r * inv);
    let speeds = |k: usize| df_dsl * ds_l[k].transpose() + df_dsr * ds_r[k].transpose();
    [
        al * (s_r * inv) - identity + speeds(0),
        identity - ar * (s_l * inv) + speeds(1),
    ]
}

/// HLL flux per unit area; `n` is the unit normal from L to R, `smoothing` the
/// width of the smooth wave-speed switches ([`einfeldt_speeds`]; 0: exact).
#[inline]
pub fn hll(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, smoothing: f64) -> Cons {
    let (s_l, s_r) = einfeldt_speeds(gas, l, r, n, smoothing);
    hll_with_speeds(gas, l, r, n, s_l, s_r)
}

/// HLL flux per unit area for wave speeds `s_l`, `s_r` already estimated.
#[inline]
pub(super) fn hll_with_speeds(gas: &Gas, l: &Prim, r: &Prim, n: &Vec3, s_l: f64, s_r: f64) -> Cons {
    if s_l >= 0.0 {
        return gas.normal_flux(l, n);
    }
    if s_r <= 0.0 {
        return gas.normal_flux(r, n);
    }
    let (fl, fr) = (gas.normal_flux(l, n), gas.normal_flux(r, n));
    let (ul, ur) = (gas.to_cons(l), gas.to_cons(r));
    let inv = 1.0 / (s_r - s_l);
    std::array::from_fn(|k| (s_r * fl[k] - s_l * fr[k] + s_l * s_r * (ur[k] - ul[k])) * inv)
}

/// F_HLL + f (F − F_HLL): the flux `full` with its anti-diffusive part F − F_HLL
/// scaled by the weight f ∈ [0, 1]; `f_hll` is evaluated only when f < 1.
#[inline]
pub fn towards_hll(full: Cons, weight: f64, f_hll: impl FnOnce() -> Cons) -> Cons {
    if weight >= 1.0 {
        return full;
    }
    let f_hll = f_hll();
    std::array::from_fn(|k| f_hll[k] + weight * (full[k] - f_hll[k]))
}
