//! Characteristic far field (Riemann invariants; Blazek, Computational Fluid
//! Dynamics, 3rd ed., §8.4; Whitfield & Janus, AIAA 84-1552).
//!
//! With n out of the domain: supersonic inflow (u∞·n ≤ −c∞) takes the free stream,
//! supersonic outflow (uₙ ≥ c) the interior. Otherwise the outgoing invariant
//! R⁺ = uₙ + 2c/(γ−1) comes from the interior and the incoming R⁻ = u∞ₙ − 2c∞/(γ−1)
//! from the free stream: u_b = (R⁺ + R⁻)/2, c_b = (γ−1)(R⁺ − R⁻)/4; entropy p/ρ^γ and
//! the tangential velocity come from upstream: the free stream where u_b < 0, the
//! interior where u_b > 0, blended smoothly across u_b = 0 with the weight
//! θ = ½(1 + tanh(u_b / (δ c_b))), δ = [`BLEND_WIDTH`]. A hard switch there made the
//! residual non-differentiable on faces tangential to the flow (the rod mesh's end
//! planes, where u∞·n = 0), and Newton stalled at 2e-7 on the fine rod with the
//! residual in a few such faces (docs/flow.md).

use crate::flow::gas::{Gas, Prim};
use crate::Vec3;

/// Width of the upstream blend in units of the boundary sound speed: beyond
/// |u_b| = 3 δ c_b the weight is within 0.25 % of the one-sided choice.
pub(super) const BLEND_WIDTH: f64 = 0.01;

#[inline]
pub(super) fn ghost(gas: &Gas, w: &Prim, n: &Vec3, inf: &Prim) -> Prim {
    let (un, un_inf) = (w.vel.dot(n), inf.vel.dot(n));
    let (c, c_inf) = (gas.sound_speed(w), gas.sound_speed(inf));
    if un_inf <= -c_inf {
        return *inf;
    }
    if un >= c {
        return *w;
    }
    let k = 2.0 / gas.gm1;
    let r_plus = un + k * c;
    let r_minus = un_inf - k * c_inf;
    let ub = 0.5 * (r_plus + r_minus);
    let cb = 0.25 * gas.gm1 * (r_plus - r_minus);
    // θ: the interior's share (outflow), 1 − θ the free stream's (inflow).
    let theta = 0.5 * (1.0 + (ub / (BLEND_WIDTH * cb)).tanh());
    let entropy = |q: &Prim| q.p / q.rho.powf(gas.gamma);
    let s_b = theta * entropy(w) + (1.0 - theta) * entropy(inf);
    let tangential = (w.vel - n * un) * theta + (inf.vel - n * un_inf) * (1.0 - theta);
    let rho = (cb * cb / (gas.gamma * s_b)).powf(1.0 / gas.gm1);
    Prim {
        rho,
        vel: tangential + n * ub,
        p: rho * cb * cb / gas.gamma,
    }
}
