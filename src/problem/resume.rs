//! Checkpoints of the coupled run and the guard on resuming them: a checkpoint
//! holds the whole coupling state (flow, wall and mesh displacements, relaxation,
//! history); the mesh displacement (the warm start of the next mesh-motion solve)
//! is optional, absent from checkpoints written before warm starts. A checkpoint
//! carries the case keys that determine the solution (geometry, material, free
//! stream, meshes, numerics, coupling set-up); `--resume` refuses one written for
//! a different case and names every key that changed. Iteration caps, tolerances
//! and the keys of the solver's path (pseudo-time scheme, CFL, Krylov settings,
//! preconditioner) may change between the runs: they change how the discrete
//! equations are solved, not which equations (a stalled solve can be resumed with,
//! say, a larger `newton_krylov_dim`). The flux, order, limiter and its freeze,
//! model and mesh may not.

use std::path::Path;

use serde_json::{json, Map, Value};

use crate::case::{BeamSpec, CaseSpec, CouplingSpec, FlowSpec, LoadSpec, MeshSpec, SolidSpec};
use crate::coupling::driver::FsiState;
use crate::flow::FlowState;
use crate::io::checkpoint::{read_checkpoint, Checkpoint, CheckpointError};
use crate::{flatten_vec3, to_vec3s, Vec3};

/// Keys that may change between a run and its resumption (dotted case keys).
const MAY_CHANGE: [&str; 38] = [
    "title",
    "flow.start_flux",
    "flow.max_iterations",
    "flow.residual_drop",
    "flow.cd_tolerance",
    "flow.cd_window",
    "flow.threads",
    // The solver's path: how the same discrete equations are solved.
    "flow.time_scheme",
    "flow.cfl",
    "flow.cfl_start",
    "flow.cfl_growth",
    "flow.cfl_explicit",
    "flow.sgs_sweeps",
    "flow.krylov_dim",
    "flow.krylov_tol",
    "flow.newton_cfl",
    "flow.newton_krylov_dim",
    "flow.newton_krylov_tol",
    "flow.newton_krylov_restarts",
    "flow.newton_preconditioner_lag",
    "flow.newton_half_slope_drop",
    "flow.preconditioner_dissipation",
    "flow.newton_switch",
    "flow.newton_switch_drop",
    "flow.startup_iterations",
    "flow.first_order_iterations",
    "flow.phase_drop",
    "flow.preconditioner_blend",
    "flow.max_relative_update",
    "flow.max_retries",
    "flow.stall_iterations",
    "flow.grid_sequencing",
    "coupling.max_iterations",
    "coupling.tolerance",
    "coupling.cd_tolerance",
    "coupling.flow_iterations",
    "coupling.flow_tolerance_ratio",
    "beam",
];

/// Why a checkpoint cannot be resumed.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    #[error(transparent)]
    Read(#[from] CheckpointError),
    #[error("{path}: the checkpoint was written for a different case: {changes} changed since (start afresh without --resume, or restore the values)")]
    CaseChanged { path: String, changes: String },
    #[error("{path}: {message}: the checkpoint belongs to another case or mesh")]
    Content { path: String, message: String },
}

/// Flattens a JSON tree into `dotted.key → value` leaves.
fn leaves(prefix: &str, v: &Value, out: &mut Map<String, Value>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&key, x, out);
            }
        }
        _ => {
            out.insert(prefix.to_string(), v.clone());
        }
    }
}

/// The case keys that determine the solution, flattened (the wave-speed smoothing
/// as solved with), plus the mesh sizes.
pub fn fingerprint(spec: &CaseSpec, fluid_cells: usize, solid_dofs: usize) -> Value {
    let tree = serde_json::to_value(spec).unwrap_or(Value::Null);
    let mut flat = Map::new();
    leaves("", &tree, &mut flat);
    flat.retain(|k, _| !may_change(k));
    record_resolved(&spec.flow, &mut flat);
    flat.insert("meshes.fluid_cells".into(), json!(fluid_cells));
    flat.insert("meshes.solid_dofs".into(), json!(solid_dofs));
    Value::Object(flat)
}

/// Records the keys whose default depends on the flux as solved with: records
/// written before that default was by flux hold the value.
fn record_resolved(flow: &FlowSpec, flat: &mut Map<String, Value>) {
    flat.insert(
        "flow.wave_speed_smoothing".into(),
        json!(flow.wave_speed_smoothing()),
    );
}

/// Whether the dotted case key `k` may change between a run and its resumption.
fn may_change(k: &str) -> bool {
    MAY_CHANGE
        .iter()
        .any(|m| k == *m || k.starts_with(&format!("{m}.")))
}

/// The defaults of the sections whose keys all have one, flattened: a key added
/// after a checkpoint was written is absent from its record, and the run that
/// wrote it behaved as the key's default does.
fn default_leaves() -> Map<String, Value> {
    let tree = json!({
        "flow": FlowSpec::default(),
        "mesh": MeshSpec::default(),
        "solid": SolidSpec::default(),
        "coupling": CouplingSpec::default(),
        "load": LoadSpec::default(),
        "beam": BeamSpec::default(),
    });
    let mut flat = Map::new();
    leaves("", &tree, &mut flat);
    record_resolved(&FlowSpec::default(), &mut flat);
    flat
}

/// `key (old → new)` for every key whose value differs, except those that may
/// change (a checkpoint of an earlier version may still record them) and those
/// the checkpoint does not record that hold their default now.
fn differences(old: &Value, new: &Value) -> Vec<String> {
    let (Some(old), Some(new)) = (old.as_object(), new.as_object()) else {
        return vec!["the checkpoint's case record".into()];
    };
    let defaults = default_leaves();
    let added_at_default =
        |k: &str| !old.contains_key(k) && new.get(k).is_some() && new.get(k) == defaults.get(k);
    let mut keys: Vec<&String> = old.keys().chain(new.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| !may_change(k) && !added_at_default(k) && old.get(*k) != new.get(*k))
        .map(|k| {
            let show = |v: Option<&Value>| v.map_or("unset".to_string(), Value::to_string);
            format!("{k} ({} -> {})", show(old.get(k)), show(new.get(k)))
        })
        .collect()
}

/// The checkpoint of a flow `state` with the case fingerprint `case` and more
/// header entries `meta`: the conservative state and ν̃ as arrays.
fn flow_checkpoint_with(state: &FlowState, case: Value, mut meta: Value) -> Checkpoint {
    meta["case"] = case;
    meta["reference_residual"] = json!(state.reference_residual);
    let mut c = Checkpoint {
        meta,
        ..Default::default()
    };
    c.arrays.insert(
        "flow_cons".into(),
        state.cons.iter().flatten().copied().collect(),
    );
    if !state.nu_tilde.is_empty() {
        c.arrays
            .insert("flow_nu_tilde".into(), state.nu_tilde.clone());
    }
    c
}

/// The checkpoint of a flow solve (`aerorod flow`), for a warm restart with
/// `--resume`: the state, its reference residual and ν̃, and the case fingerprint.
pub fn flow_checkpoint(state: &FlowState, case: Value) -> Checkpoint {
    flow_checkpoint_with(state, case, json!({}))
}

/// Checkpoint array of the fluid node displacements ([`FsiState::mesh_displacement`]).
const MESH_DISPLACEMENT: &str = "mesh_displacement";

/// The checkpoint of a coupled-run `state` for a case with fingerprint `case`.
pub fn to_checkpoint(state: &FsiState, case: Value) -> Checkpoint {
    let meta = json!({
        "next_iteration": state.next_iteration,
        "converged": state.converged,
        "relaxation": serde_json::to_value(&state.relaxation).unwrap_or(Value::Null),
        "history": serde_json::to_value(&state.history).unwrap_or(Value::Null),
    });
    let mut c = flow_checkpoint_with(&state.flow, case, meta);
    c.arrays.insert(
        "wall_displacement".into(),
        flatten_vec3(&state.wall_displacement),
    );
    if !state.mesh_displacement.is_empty() {
        c.arrays.insert(
            MESH_DISPLACEMENT.into(),
            flatten_vec3(&state.mesh_displacement),
        );
    }
    c
}

/// The header entry `key` of checkpoint `c` (read from `path`).
fn meta_value<T: serde::de::DeserializeOwned>(
    c: &Checkpoint,
    path: &str,
    key: &str,
) -> Result<T, ResumeError> {
    let v = c
        .meta
        .get(key)
        .cloned()
        .ok_or_else(|| ResumeError::Content {
            path: path.to_string(),
            message: format!("no `{key}` in the header"),
        })?;
    serde_json::from_value(v).map_err(|e| ResumeError::Content {
        path: path.to_string(),
        message: format!("`{key}`: {e}"),
    })
}

/// Array `name` of checkpoint `c` (read from `path`), which must hold `len` values.
fn array<'c>(
    c: &'c Checkpoint,
    path: &str,
    name: &str,
    len: usize,
) -> Result<&'c [f64], ResumeError> {
    let v = c.arrays.get(name).ok_or_else(|| ResumeError::Content {
        path: path.to_string(),
        message: format!("no `{name}` array"),
    })?;
    if v.len() != len {
        return Err(ResumeError::Content {
            path: path.to_string(),
            message: format!(
                "`{name}` holds {} values, this case's meshes need {len}",
                v.len()
            ),
        });
    }
    Ok(v)
}

/// Reads the checkpoint at `path` and refuses it unless it was written for a
/// case with fingerprint `case`; returns it with the path as shown in messages.
fn read_guarded(path: &Path, case: &Value) -> Result<(Checkpoint, String), ResumeError> {
    let c = read_checkpoint(path)?;
    let shown = path.display().to_string();
    let changes = differences(c.meta.get("case").unwrap_or(&Value::Null), case);
    if !changes.is_empty() {
        return Err(ResumeError::CaseChanged {
            path: shown,
            changes: changes.join(", "),
        });
    }
    Ok((c, shown))
}

/// The flow state of checkpoint `c` on `cells` cells.
fn flow_state(c: &Checkpoint, path: &str, cells: usize) -> Result<FlowState, ResumeError> {
    Ok(FlowState {
        cons: array(c, path, "flow_cons", 5 * cells)?
            .chunks_exact(5)
            .map(|c| [c[0], c[1], c[2], c[3], c[4]])
            .collect(),
        reference_residual: meta_value(c, path, "reference_residual")?,
        // Spalart–Allmaras ν̃ (rans-sa runs only; absent: free-stream start).
        nu_tilde: c
            .arrays
            .get("flow_nu_tilde")
            .filter(|v| v.len() == cells)
            .cloned()
            .unwrap_or_default(),
        carried: false,
    })
}

/// The optional fluid node displacements of checkpoint `c`: empty when absent
/// (an older checkpoint: the next mesh-motion solve starts from zero).
fn mesh_displacement(c: &Checkpoint, path: &str) -> Result<Vec<Vec3>, ResumeError> {
    match c.arrays.get(MESH_DISPLACEMENT) {
        None => Ok(Vec::new()),
        Some(v) if v.len() % 3 == 0 => Ok(to_vec3s(v)),
        Some(v) => Err(ResumeError::Content {
            path: path.to_string(),
            message: format!(
                "`{MESH_DISPLACEMENT}` holds {} values, not a multiple of 3",
                v.len()
            ),
        }),
    }
}

/// Fails unless the node displacements of a resumed `state` (if any) cover the
/// `nodes` fluid nodes of this case.
pub fn check_mesh_displacement(
    state: &FsiState,
    path: &Path,
    nodes: usize,
) -> Result<(), ResumeError> {
    let n = state.mesh_displacement.len();
    if n == 0 || n == nodes {
        return Ok(());
    }
    Err(ResumeError::Content {
        path: path.display().to_string(),
        message: format!(
            "`{MESH_DISPLACEMENT}` holds {n} node displacements, this case's fluid mesh has {nodes} nodes"
        ),
    })
}

/// Reads a coupled-run checkpoint for a case with fingerprint `case`, `cells` fluid
/// cells and `wall_nodes` fluid wall nodes; refuses a checkpoint of another case.
/// The mesh displacement's size is checked by [`check_mesh_displacement`].
pub fn from_checkpoint(
    path: &Path,
    case: &Value,
    cells: usize,
    wall_nodes: usize,
) -> Result<FsiState, ResumeError> {
    let (c, shown) = read_guarded(path, case)?;
    let d = array(&c, &shown, "wall_displacement", 3 * wall_nodes)?;
    Ok(FsiState {
        next_iteration: meta_value(&c, &shown, "next_iteration")?,
        converged: meta_value(&c, &shown, "converged")?,
        flow: flow_state(&c, &shown, cells)?,
        wall_displacement: to_vec3s(d),
        mesh_displacement: mesh_displacement(&c, &shown)?,
        relaxation: meta_value(&c, &shown, "relaxation")?,
        history: meta_value(&c, &shown, "history")?,
    })
}

/// The flow state of a [`flow_checkpoint`] for a case with fingerprint `case` on
/// `cells` cells; refuses one of another case, naming what changed.
pub fn flow_state_from(path: &Path, case: &Value, cells: usize) -> Result<FlowState, ResumeError> {
    let (c, shown) = read_guarded(path, case)?;
    flow_state(&c, &shown, cells)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_changed_and_missing_keys() {
        let a = json!({"freestream.mach": 5.253, "rod.length": 0.098});
        let b = json!({"freestream.mach": 6.0, "rod.length": 0.098, "rod.bow": 0.001});
        let d = differences(&a, &b);
        assert_eq!(
            d,
            vec![
                "freestream.mach (5.253 -> 6.0)".to_string(),
                "rod.bow (unset -> 0.001)".to_string()
            ]
        );
        assert!(differences(&a, &a).is_empty());
    }

    /// A checkpoint written before a key joined [`MAY_CHANGE`] still records it;
    /// its value is not compared. One written before a key existed lacks it.
    #[test]
    fn keys_that_may_change_are_not_compared_even_when_recorded() {
        let old = json!({"flow.flux": "hllc", "flow.newton_krylov_dim": 30});
        let new = json!({"flow.flux": "hllc"});
        assert!(differences(&old, &new).is_empty());
        // A key newer than the checkpoint: at its default it is what the old run
        // did; set away from it, it is a change.
        let added = json!({"flow.flux": "hllc", "flow.wave_speed_smoothing": 0.0});
        assert!(differences(&old, &added).is_empty());
        let set = json!({"flow.flux": "hllc", "flow.wave_speed_smoothing": 0.1});
        assert_eq!(
            differences(&old, &set),
            vec!["flow.wave_speed_smoothing (unset -> 0.1)".to_string()]
        );
        let other = json!({"flow.flux": "rusanov"});
        assert_eq!(
            differences(&old, &other),
            vec![r#"flow.flux ("hllc" -> "rusanov")"#.to_string()]
        );
    }
}
