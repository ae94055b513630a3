//! Validity checks on every answer: is the result inside the range of the models
//! that produced it? Each check returns [`Warning`]s (code, message, value, limit)
//! that the commands print and list under `"warnings"` in their JSON.
//!
//! | code | check | limit |
//! |---|---|---|
//! | `yield` | σ_max > `[material] yield_strength` | σ_y |
//! | `no_yield_check` | no `yield_strength` given | — |
//! | `large_deflection_length` | w_max/L > [`DEFLECTION_LENGTH_MAX`] | 0.05 |
//! | `large_deflection_diameter` | w_max/D̄ > [`DEFLECTION_DIAMETER_MAX`], both ends clamped | 0.1 |
//! | `slenderness` | L/D_max < [`SLENDERNESS_MIN`] (beam model) | 10 |
//! | `aitken_clamped` | the Aitken factor left [`AITKEN_RANGE`] | 0.05 or 2 |
//! | `unused_key` | `[flow] shock_sensor`, `hll_share` or `wave_speed_smoothing` set, but no flux of the case reads them | — |
//!
//! The limits: small-deflection (linear) theory neglects the rotation of the load
//! and the change of geometry, errors of order (w/L)², ≈ 0.3 % at w/L = 0.05; with
//! both ends clamped the axial restraint adds membrane stiffening, a one-term
//! Galerkin estimate (w = w_max (1 − cos 2πx/L)/2) of which is (w_max/D)² of the
//! bending stiffness for a solid circle (1 % at w/D = 0.1). Euler–Bernoulli theory
//! omits shear deformation and rotary inertia: Timoshenko's correction to the first
//! clamped–clamped frequency is ≈ ½ (β₁ r_g)² (1 + E/(κG)) with β₁L = 4.730,
//! r_g = D/4, ≈ 3 % at L/D = 10 and growing as (D/L)². A subsonic or transonic free
//! stream is refused by [`require_supersonic`] (flow and coupled runs).

use serde::{Deserialize, Serialize};

use crate::case::{Case, CaseError, CaseSpec, MaterialSpec};
use crate::coupling::driver::Relaxer;
pub use crate::coupling::relaxation::AITKEN_RANGE;
use crate::flow::{FluxScheme, ShockSensor};
use crate::geometry::Frustum;
use crate::solid::results::VonMisesPeak;

/// Largest w_max/L of small-deflection theory.
pub const DEFLECTION_LENGTH_MAX: f64 = 0.05;
/// Largest w_max/D̄ (mean diameter) with both ends clamped (membrane stiffening).
pub const DEFLECTION_DIAMETER_MAX: f64 = 0.1;
/// Smallest L/D_max of the Euler–Bernoulli beam model.
pub const SLENDERNESS_MIN: f64 = 10.0;
/// Smallest free-stream Mach number of the supersonic set-up (flow, run).
pub const MACH_MIN: f64 = 1.2;

/// One finding of a validity check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// Stable identifier, e.g. `yield`.
    pub code: String,
    pub message: String,
    /// The checked value (None for notes without one).
    pub value: Option<f64>,
    /// The limit it was checked against.
    pub limit: Option<f64>,
}

impl Warning {
    fn new(code: &str, message: String, value: Option<f64>, limit: Option<f64>) -> Self {
        Self {
            code: code.into(),
            message,
            value,
            limit,
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "warning [{}]: {}", self.code, self.message)
    }
}

/// One structural answer to check: which model, its largest deflection and stress.
#[derive(Debug, Clone, Copy)]
pub struct Structural<'a> {
    /// E.g. "beam clamped-clamped" or "FEM".
    pub model: &'a str,
    pub max_deflection_m: f64,
    pub max_stress_pa: f64,
    /// "bending" or "von Mises".
    pub stress_kind: &'a str,
    /// Both ends clamped (axially restrained): membrane stiffening applies.
    pub both_ends_clamped: bool,
}

/// σ_max against the yield strength, if one is given.
fn yield_check(a: &Structural, yield_strength: Option<f64>) -> Option<Warning> {
    let y = yield_strength?;
    (a.max_stress_pa > y).then(|| {
        Warning::new(
            "yield",
            format!(
                "{}: max {} stress {:.1} MPa exceeds the yield strength {:.1} MPa \
                 (safety factor {:.2}): the rod yields, linear elasticity no longer holds",
                a.model,
                a.stress_kind,
                a.max_stress_pa * 1e-6,
                y * 1e-6,
                y / a.max_stress_pa
            ),
            Some(a.max_stress_pa),
            Some(y),
        )
    })
}

/// The note that no yield check was made.
fn no_yield_check() -> Warning {
    Warning::new(
        "no_yield_check",
        "no `[material] yield_strength` given: stresses were not checked against yield".into(),
        None,
        None,
    )
}

/// w_max/L and (both ends clamped) w_max/D̄ against the small-deflection limits.
fn deflection(a: &Structural, rod: &Frustum) -> Vec<Warning> {
    let w = a.max_deflection_m.abs();
    let mut out = Vec::new();
    let by_length = w / rod.length;
    if by_length > DEFLECTION_LENGTH_MAX {
        out.push(Warning::new(
            "large_deflection_length",
            format!(
                "{}: w_max/L = {by_length:.3} exceeds {DEFLECTION_LENGTH_MAX} of small-deflection \
                 theory (load rotation and geometry change neglected)",
                a.model
            ),
            Some(by_length),
            Some(DEFLECTION_LENGTH_MAX),
        ));
    }
    let d_mean = rod.mean_diameter();
    let by_diameter = w / d_mean;
    if a.both_ends_clamped && by_diameter > DEFLECTION_DIAMETER_MAX {
        out.push(Warning::new(
            "large_deflection_diameter",
            format!(
                "{}: w_max/D = {by_diameter:.3} exceeds {DEFLECTION_DIAMETER_MAX}: with both ends \
                 clamped, membrane stiffening (≈ (w/D)² = {:.1} % of the bending stiffness) makes \
                 the linear answer too large",
                a.model,
                100.0 * by_diameter * by_diameter
            ),
            Some(by_diameter),
            Some(DEFLECTION_DIAMETER_MAX),
        ));
    }
    out
}

/// L/D_max against the Euler–Bernoulli beam model's range.
pub fn slenderness(rod: &Frustum) -> Option<Warning> {
    let ratio = rod.length / rod.diameter_small.max(rod.diameter_large);
    (ratio < SLENDERNESS_MIN).then(|| {
        Warning::new(
            "slenderness",
            format!(
                "L/D = {ratio:.2} is below {SLENDERNESS_MIN}: the Euler-Bernoulli beam model \
                 neglects shear and rotary inertia, its frequencies and deflections are too stiff \
                 (trust the FEM)"
            ),
            Some(ratio),
            Some(SLENDERNESS_MIN),
        )
    })
}

/// Yield (or the note that none was checked) and deflection checks of the answers.
pub fn structural(spec: &CaseSpec, answers: &[Structural]) -> Vec<Warning> {
    let rod = spec.rod.frustum();
    let y = spec.material.yield_strength;
    let mut out: Vec<Warning> = answers.iter().filter_map(|a| yield_check(a, y)).collect();
    if y.is_none() {
        out.push(no_yield_check());
    }
    out.extend(answers.iter().flat_map(|a| deflection(a, &rod)));
    out
}

/// The Aitken clamps of a coupled run, as one warning.
pub fn relaxation(relaxer: &Relaxer) -> Option<Warning> {
    let Relaxer::Aitken(a) = relaxer else {
        return None;
    };
    let worst = a.clamps.iter().max_by(|p, q| {
        (p.secant - p.used)
            .abs()
            .total_cmp(&(q.secant - q.used).abs())
    })?;
    Some(Warning::new(
        "aitken_clamped",
        format!(
            "the Aitken factor was clamped to [{}, {}] in {} of {} updates (worst: secant {:.3} at \
             update {}, {:.3} used); a negative secant means the iteration is repelled from its \
             equilibrium (static divergence) or the flow solves are not converged",
            a.omega_min,
            a.omega_max,
            a.clamps.len(),
            a.updates,
            worst.secant,
            worst.update,
            worst.used
        ),
        Some(worst.secant),
        Some(worst.used),
    ))
}

/// The stress answer of the FEM: largest von Mises stress, where, and the safety
/// factor σ_y/σ_max when a yield strength is given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StressSummary {
    pub max_von_mises_pa: f64,
    pub max_von_mises_position_m: [f64; 3],
    pub yield_strength_pa: Option<f64>,
    pub safety_factor: Option<f64>,
}

/// The [`StressSummary`] of a von Mises peak for the case material.
pub fn stress_summary(peak: &VonMisesPeak, material: &MaterialSpec) -> StressSummary {
    let p = peak.position;
    StressSummary {
        max_von_mises_pa: peak.stress,
        max_von_mises_position_m: [p.x, p.y, p.z],
        yield_strength_pa: material.yield_strength,
        safety_factor: material.yield_strength.map(|y| y / peak.stress),
    }
}

/// All warnings of a coupled run: the FEM answer (and the beam cross-check, with
/// its slenderness) checked for yield and deflection, and the Aitken clamps.
pub fn run_warnings(
    spec: &CaseSpec,
    fem: &Structural,
    beam: Option<&Structural>,
    relaxer: &Relaxer,
) -> Vec<Warning> {
    let answers: Vec<Structural> = std::iter::once(*fem).chain(beam.copied()).collect();
    let mut out = structural(spec, &answers);
    if beam.is_some() {
        out.extend(slenderness(&spec.rod.frustum()));
    }
    out.extend(relaxation(relaxer));
    out
}

/// Which fluxes read a `[flow]` key.
type ReadBy = fn(FluxScheme) -> bool;

/// Notes on `[flow]` keys set away from their defaults that no flux of the case
/// reads (as the flux or as the start flux): `shock_sensor` and `hll_share` act in
/// `hllc` and `ausm+up` only, `wave_speed_smoothing` in those and `hll`.
pub fn unused_flow_keys(case: &Case) -> Vec<Warning> {
    let flow = &case.spec.flow;
    let fluxes: Vec<FluxScheme> = std::iter::once(flow.flux)
        .chain(crate::problem::flow::start_flux(case))
        .collect();
    // (key, which fluxes read it, set away from its default)
    let keys: [(&str, ReadBy, bool); 3] = [
        (
            "shock_sensor",
            FluxScheme::uses_shock_sensor,
            flow.shock_sensor != ShockSensor::default(),
        ),
        (
            "hll_share",
            FluxScheme::uses_shock_sensor,
            flow.hll_share != 0.0,
        ),
        (
            "wave_speed_smoothing",
            FluxScheme::uses_wave_speeds,
            flow.wave_speed_smoothing.is_some_and(|w| w != 0.0),
        ),
    ];
    let names: Vec<&str> = fluxes.iter().map(|f| f.name()).collect();
    keys.iter()
        .filter(|(_, reads, set)| *set && !fluxes.iter().any(|&f| reads(f)))
        .map(|(key, reads, _)| {
            let readers: Vec<&str> = FluxScheme::ALL
                .into_iter()
                .filter(|&f| reads(f))
                .map(FluxScheme::name)
                .collect();
            Warning::new(
                "unused_key",
                format!(
                    "`[flow] {key}` in {} has no effect: only {} read it, the case uses {}",
                    case.file.display(),
                    readers.join(", "),
                    names.join(" and ")
                ),
                None,
                None,
            )
        })
        .collect()
}

/// Refuses a free stream below [`MACH_MIN`] for the flow solver's set-up: the
/// impulsive start, the far-field extent (12 mean diameters) and the supersonic
/// inflow/outflow conditions all assume a detached bow shock inside the domain,
/// whose stand-off 0.386 R exp(4.67/M²) (Billig 1967) grows without bound as M → 1.
pub fn require_supersonic(case: &Case) -> Result<(), CaseError> {
    let m = case.spec.freestream.mach;
    if m >= MACH_MIN {
        return Ok(());
    }
    Err(CaseError::Invalid {
        file: case.file.clone(),
        key: "freestream.mach".into(),
        message: format!(
            "M = {m} is subsonic or transonic: the flow solver's supersonic set-up needs M >= \
             {MACH_MIN} (beam and solid, which use only q and [load], accept any M)"
        ),
    })
}

/// The warnings as printed lines.
pub fn lines(warnings: &[Warning]) -> String {
    warnings.iter().map(|w| format!("{w}\n")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::relaxation::{Aitken, Clamp};

    fn answer(w: f64, s: f64) -> Structural<'static> {
        Structural {
            model: "test",
            max_deflection_m: w,
            max_stress_pa: s,
            stress_kind: "bending",
            both_ends_clamped: true,
        }
    }

    fn rod() -> Frustum {
        Frustum {
            length: 0.1,
            diameter_small: 0.004,
            diameter_large: 0.004,
            bow: 0.0,
        }
    }

    #[test]
    fn deflection_limits_are_checked_against_length_and_diameter() {
        assert!(deflection(&answer(3e-4, 0.0), &rod()).is_empty());
        let w = deflection(&answer(1e-3, 0.0), &rod());
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].code, "large_deflection_diameter");
        let w = deflection(&answer(-6e-3, 0.0), &rod());
        assert_eq!(w[0].code, "large_deflection_length");
        assert!((w[0].value.unwrap() - 0.06).abs() < 1e-12);
    }

    #[test]
    fn slender_rods_pass_fat_ones_do_not() {
        assert!(slenderness(&rod()).is_none());
        let fat = Frustum {
            diameter_large: 0.012,
            ..rod()
        };
        assert_eq!(slenderness(&fat).unwrap().code, "slenderness");
    }

    #[test]
    fn yield_is_checked_only_when_given() {
        assert!(yield_check(&answer(0.0, 400e6), Some(350e6)).is_some());
        assert!(yield_check(&answer(0.0, 300e6), Some(350e6)).is_none());
        assert!(yield_check(&answer(0.0, 400e6), None).is_none());
    }

    #[test]
    fn anti_diffusion_keys_are_noted_only_where_no_flux_reads_them() {
        let text = include_str!("../cases/profiled-rod/case.toml");
        let path = std::path::Path::new("case.toml");
        let mut case = Case::from_str(text, path, path).unwrap();
        let codes =
            |c: &Case| -> Vec<String> { unused_flow_keys(c).into_iter().map(|w| w.code).collect() };
        assert!(codes(&case).is_empty(), "the defaults are not noted");
        let flow = &mut case.spec.flow;
        (flow.flux, flow.hll_share, flow.shock_sensor) =
            (FluxScheme::Rusanov, 0.5, ShockSensor::Smooth);
        assert_eq!(codes(&case), ["unused_key", "unused_key"]);
        case.spec.flow.wave_speed_smoothing = Some(0.1);
        assert_eq!(unused_flow_keys(&case).len(), 3);
        case.spec.flow.start_flux = Some(FluxScheme::Hllc);
        assert!(codes(&case).is_empty(), "the start flux reads them");
        (case.spec.flow.flux, case.spec.flow.start_flux) = (FluxScheme::AusmPlusUp, None);
        assert!(codes(&case).is_empty(), "ausm+up reads them");
        case.spec.flow.flux = FluxScheme::Hll;
        let notes = unused_flow_keys(&case);
        assert_eq!(notes.len(), 2, "hll reads the smoothing alone");
        assert!(notes
            .iter()
            .all(|w| !w.message.contains("wave_speed_smoothing")));
        assert!(
            notes[0].message.ends_with("the case uses hll"),
            "{}",
            notes[0].message
        );
        case.spec.flow.start_flux = Some(FluxScheme::Rusanov);
        let notes = unused_flow_keys(&case);
        assert!(
            notes[0].message.ends_with("the case uses hll and rusanov"),
            "{}",
            notes[0].message
        );
    }

    #[test]
    fn aitken_clamps_become_one_warning() {
        let mut a = Aitken::new(0.5);
        assert!(relaxation(&Relaxer::Aitken(a.clone())).is_none());
        a.updates = 4;
        a.clamps = vec![Clamp {
            update: 2,
            secant: -0.998,
            used: AITKEN_RANGE.0,
        }];
        let w = relaxation(&Relaxer::Aitken(a)).unwrap();
        assert_eq!(w.code, "aitken_clamped");
        assert_eq!(w.value, Some(-0.998));
    }
}
