//! Files written by `aerorod flow`: fluid.vtu, surface.vtu, residuals.csv,
//! sectional_load.csv and flow.json (the contract of issue 5; keys never renamed).

use std::path::Path;

use anyhow::{Context, Result};
use serde_json::json;

use aerorod::flow::{FlowResult, FlowSettings, FluxScheme, Forces};
use aerorod::io::csv::CsvTable;
use aerorod::io::vtu::{write_vtu, Field, VtuGrid};
use aerorod::mesh::FluidMesh;
use aerorod::problem::flow::SequenceLevel;
use aerorod::validity::Warning;
use aerorod::Vec3;

/// Run facts that the result does not carry.
pub struct RunInfo {
    pub threads: usize,
    pub mesh_source: String,
    /// The coarser meshes of a grid-sequenced start and the start solve with
    /// another flux (empty: none).
    pub levels: Vec<SequenceLevel>,
    /// The flux of that start solve, if the start used one.
    pub start_flux: Option<FluxScheme>,
    /// Notes on the case ([`aerorod::validity::unused_flow_keys`]).
    pub warnings: Vec<Warning>,
}

impl RunInfo {
    /// Wall time of the coarser levels and the start solve, s.
    pub fn sequencing_s(&self) -> f64 {
        self.levels.iter().map(|l| l.wall_time_s).sum()
    }
}

/// Writes every output file into `out`; returns the paths written.
pub fn write_all(
    out: &Path,
    mesh: &FluidMesh,
    settings: &FlowSettings,
    r: &FlowResult,
    info: &RunInfo,
) -> Result<Vec<std::path::PathBuf>> {
    let mut written = Vec::new();
    let path = out.join("fluid.vtu");
    write_vtu(&path, &fluid_grid(mesh, settings, r))
        .with_context(|| format!("writing {}", path.display()))?;
    written.push(path);

    if let Some((g, _)) = surface_grid(mesh, settings, r) {
        let path = out.join("surface.vtu");
        write_vtu(&path, &g).with_context(|| format!("writing {}", path.display()))?;
        written.push(path);
    }

    let mut res = CsvTable::new([
        "iteration",
        "residual",
        "residual_drop",
        "cfl",
        "cd",
        "linear_iterations",
        "linear_residual",
    ]);
    for h in &r.history {
        res.push(vec![
            h.iteration as f64,
            h.residual,
            h.residual_drop,
            h.cfl,
            h.cd,
            h.linear_iterations as f64,
            h.linear_residual,
        ]);
    }
    let path = out.join("residuals.csv");
    res.write(&path)
        .with_context(|| format!("writing {}", path.display()))?;
    written.push(path);

    if let Some(f) = &r.forces {
        let path = out.join("sectional_load.csv");
        sectional_table(f)
            .write(&path)
            .with_context(|| format!("writing {}", path.display()))?;
        written.push(path);
    }

    let path = out.join("flow.json");
    aerorod::io::write_json(&path, &summary(mesh, settings, r, info))
        .with_context(|| format!("writing {}", path.display()))?;
    written.push(path);
    Ok(written)
}

/// The fluid cells with `Density`, `Velocity`, `Pressure`, `Temperature`, `Mach`, `Cp`, `Residual`
/// (the last mean-flow residual per cell, scaled so that its RMS is the residual drop),
/// and for the viscous models `Viscosity`, `EddyViscosity` (Pa s), `NuTilde`
/// (m²/s, rans-sa) and `WallDistance` (m).
pub fn fluid_grid(mesh: &FluidMesh, settings: &FlowSettings, r: &FlowResult) -> VtuGrid {
    let g = inviscid_fluid_grid(mesh, settings, r);
    let Some(v) = &r.viscous else {
        return g;
    };
    let mut g = g
        .with_cell_field(Field::scalar("Viscosity", v.viscosity.clone()))
        .with_cell_field(Field::scalar("EddyViscosity", v.eddy_viscosity.clone()));
    for (name, values) in [("NuTilde", &v.nu_tilde), ("WallDistance", &v.wall_distance)] {
        if values.len() == mesh.n_cells() {
            g = g.with_cell_field(Field::scalar(name, values.clone()));
        }
    }
    g
}

fn inviscid_fluid_grid(mesh: &FluidMesh, settings: &FlowSettings, r: &FlowResult) -> VtuGrid {
    let fs = &settings.freestream;
    let gas = fs.gas;
    let q = fs.dynamic_pressure();
    let p_inf = fs.prim.p;
    VtuGrid::from_fluid(mesh)
        .with_cell_field(Field::scalar(
            "Density",
            r.prim.iter().map(|w| w.rho).collect(),
        ))
        .with_cell_field(Field::vector(
            "Velocity",
            &r.prim.iter().map(|w| w.vel).collect::<Vec<Vec3>>(),
        ))
        .with_cell_field(Field::scalar(
            "Pressure",
            r.prim.iter().map(|w| w.p).collect(),
        ))
        .with_cell_field(Field::scalar(
            "Temperature",
            r.prim.iter().map(|w| gas.temperature(w)).collect(),
        ))
        .with_cell_field(Field::scalar(
            "Mach",
            r.prim.iter().map(|w| gas.mach(w)).collect(),
        ))
        .with_cell_field(Field::scalar(
            "Cp",
            r.prim.iter().map(|w| (w.p - p_inf) / q).collect(),
        ))
        .with_cell_field(Field::scalar("Residual", r.cell_residual.clone()))
}

/// The force patch (rod wall) with `Cp`, `Pressure` and `Traction` per face (and
/// for the viscous models `SkinFriction`, the vector τ_w/q∞, and `YPlus`), and
/// the mesh node id of each grid point (to add point data).
pub fn surface_grid(
    mesh: &FluidMesh,
    settings: &FlowSettings,
    r: &FlowResult,
) -> Option<(VtuGrid, Vec<usize>)> {
    let fs = &settings.freestream;
    let (q, p_inf) = (fs.dynamic_pressure(), fs.prim.p);
    let patch = mesh.patch(&settings.forces.as_ref()?.patch)?;
    let ni = mesh.n_internal_faces();
    let faces: Vec<usize> = patch.faces().collect();
    let p: Vec<f64> = faces.iter().map(|&f| r.boundary_state[f - ni].p).collect();
    let traction: Vec<Vec3> = faces
        .iter()
        .zip(&p)
        .map(|(&f, p)| mesh.face_area[f].normalize() * (p - p_inf))
        .collect();
    let (g, ids) = VtuGrid::from_patch(mesh, patch);
    let g = g
        .with_cell_field(Field::scalar(
            "Cp",
            p.iter().map(|p| (p - p_inf) / q).collect(),
        ))
        .with_cell_field(Field::scalar("Pressure", p))
        .with_cell_field(Field::vector("Traction", &traction));
    let Some(v) = &r.viscous else {
        return Some((g, ids));
    };
    let cf: Vec<Vec3> = faces.iter().map(|&f| v.wall_shear[f - ni] / q).collect();
    let g = g
        .with_cell_field(Field::vector("SkinFriction", &cf))
        .with_cell_field(Field::scalar(
            "YPlus",
            faces.iter().map(|&f| v.y_plus[f - ni]).collect(),
        ));
    Some((g, ids))
}

/// sectional_load.csv: the force per unit length along the axis, per bin.
pub fn sectional_table(f: &Forces) -> CsvTable {
    let mut t = CsvTable::new(["x_lo_m", "x_hi_m", "x_mid_m", "qx_n_per_m", "qz_n_per_m"]);
    for s in &f.sections {
        t.push(vec![s.x_lo, s.x_hi, 0.5 * (s.x_lo + s.x_hi), s.qx, s.qz]);
    }
    t
}

/// flow.json: the issue-5 contract plus extra keys.
fn summary(
    mesh: &FluidMesh,
    settings: &FlowSettings,
    r: &FlowResult,
    info: &RunInfo,
) -> serde_json::Value {
    let nan = f64::NAN;
    let (coeffs, force, moment) = match &r.forces {
        Some(Forces {
            coefficients: c,
            force,
            moment,
            ..
        }) => (
            json!({"CN": c.CN, "CA": c.CA, "CL": c.CL, "CD": c.CD, "Cm": c.Cm, "xcp_m": aerorod::problem::flow::xcp_or_null(c)}),
            vec![force.x, force.y, force.z],
            vec![moment.x, moment.y, moment.z],
        ),
        None => (json!({}), vec![nan; 3], vec![nan; 3]),
    };
    let (area, length) = settings
        .forces
        .as_ref()
        .map_or((nan, nan), |f| (f.area, f.length));
    let cells = mesh.n_cells();
    let per = r.wall_time_s * 1e6 / (cells.max(1) * r.iterations.max(1)) as f64;
    let sequencing_s = info.sequencing_s();
    let n = &settings.numerics;
    let coefficients_of = |f: &Forces| {
        let c = &f.coefficients;
        json!({"CN": c.CN, "CA": c.CA, "CL": c.CL, "CD": c.CD, "Cm": c.Cm})
    };
    let split = r.viscous.as_ref().and_then(|v| v.loads.as_ref());
    let wall_y_plus = r.viscous.as_ref().map(|v| {
        let on_wall = v.y_plus.iter().copied().filter(|y| *y > 0.0);
        let (n, sum, max) = on_wall.fold((0usize, 0.0, 0.0f64), |(n, s, m), y| {
            (n + 1, s + y, m.max(y))
        });
        json!({"mean": sum / n.max(1) as f64, "max": max})
    });
    json!({
        "model": settings.model.name(),
        "coefficients_pressure": split.map(|s| coefficients_of(&s.pressure)),
        "coefficients_friction": split.map(|s| coefficients_of(&s.friction)),
        "wall_y_plus": wall_y_plus,
        "coefficients": coeffs,
        "force_n": force,
        "moment_nm": moment,
        "reference": {
            "area_m2": area,
            "length_m": length,
            "q_inf_pa": settings.freestream.dynamic_pressure(),
            "mach": settings.freestream.mach,
            "p_inf_pa": settings.freestream.prim.p,
            "t_inf_k": settings.freestream.gas.temperature(&settings.freestream.prim),
            "rho_inf_kg_m3": settings.freestream.prim.rho,
            "v_inf_m_s": settings.freestream.speed(),
        },
        "iterations": r.iterations,
        "linear_iterations": r.history.iter().map(|h| h.linear_iterations).sum::<usize>(),
        "residual_drop": r.residual_drop,
        "cells": cells,
        "threads": info.threads,
        "wall_time_s": r.wall_time_s + sequencing_s,
        "us_per_cell_iteration": per,
        "grid_sequencing": {"levels": info.levels, "wall_time_s": sequencing_s},
        "stop_reason": r.stop.name(),
        "converged": r.stop.converged(),
        "warnings": info.warnings,
        "retries": r.retries,
        "mesh": info.mesh_source,
        "numerics": {
            "flux": n.flux.name(),
            "start_flux": info.start_flux.map(FluxScheme::name),
            "order": n.order,
            "cfl_max": n.cfl_max,
            "limiter_k": n.limiter_k,
            "limiter": n.limiter.name(),
            "preconditioner_blend": n.preconditioner_blend,
            "preconditioner_dissipation": n.preconditioner_dissipation,
            "shock_sensor": n.anti_diffusion.sensor.name(),
            "hll_share": n.anti_diffusion.hll_share,
            "wave_speed_smoothing": n.wave_speed_smoothing,
        },
    })
}
