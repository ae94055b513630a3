//! `aerorod solid CASE_DIR [--out DIR]`: the TET10 finite-element model of the rod
//! under the quasi-steady `[load]` (modified-Newtonian pressure scaled to the
//! `[load]` total), with the `[solid]` support and modes. Writes `solid.json`,
//! `solid_deflection.csv` and `solid.vtu`.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context, Result};
use serde_json::json;

use super::{emit, shown, spinner, CaseArgs};
use aerorod::io::csv::CsvTable;
use aerorod::io::vtu::{write_vtu, Field, VtuGrid};
use aerorod::problem::structure::{analyse, SolidAnalysis};
use aerorod::problem::{SolidSource, StructureSetup};
use aerorod::solid::StiffnessSolver;

use aerorod::{to_vec3s, Vec3};

/// Runs `f` under a spinner showing `what`; returns its value and the wall time.
fn step<T>(what: &str, f: impl FnOnce() -> Result<T>) -> Result<(T, f64)> {
    let pb = spinner(what);
    let t = Instant::now();
    let out = f();
    let dt = t.elapsed().as_secs_f64();
    pb.finish_and_clear();
    Ok((out?, dt))
}

pub fn run(args: &CaseArgs) -> Result<()> {
    let (case, out) = args.load_with_out()?;
    let spec = &case.spec.solid;
    let rod = case.spec.rod.frustum();
    let (solid, t_mesh) = step("meshing or reading the rod (TET10)", || {
        Ok(SolidSource::new(&case)?)
    })?;
    let mesh = &solid.mesh;
    let (setup, _) = step(
        &format!("assembling K and M, {} solver set-up", spec.solver),
        || Ok(StructureSetup::new(&case, mesh)?),
    )?;
    let (a, _) = step(
        &format!("static solve and modal analysis ({} modes)", spec.modes),
        || Ok(analyse(&case, &setup)?),
    )?;
    let SolidAnalysis {
        solution: sol,
        modal,
        load_total: total,
        newtonian_p0: p0,
        line,
        reported_line: rel,
        max_deflection: (w_max, x_max),
        solve_time: t_solve,
        modal_time: t_modal,
        ..
    } = &a;
    let (t_asm, t_fac) = (setup.timing.assembly, setup.timing.factorization);
    let model = &setup.model;
    let support = setup.support;
    let free = setup.relative_to_chord();
    let peak = a.stress.peak.context("the solid mesh has no nodes")?;
    let stress = a.stress.summary.context("the solid mesh has no nodes")?;
    let (fields, warnings) = (&a.stress.fields, &a.warnings);
    let vm_max = peak.stress;

    let mut csv = CsvTable::new(["x_m", "u_x_m", "u_y_m", "u_z_m", "w_y_m", "w_z_m", "w_mm"]);
    for (a, b) in line.iter().zip(rel) {
        csv.push(vec![
            a.x,
            a.w.x,
            a.w.y,
            a.w.z,
            b.w.y,
            b.w.z,
            1e3 * b.w.y.hypot(b.w.z),
        ]);
    }
    csv.write(&out.join("solid_deflection.csv"))?;

    // The preset's counts (none for a Gmsh mesh).
    let built_in = spec.resolution().filter(|_| case.spec.mesh.solid.is_none());
    let acc = sol.rigid_acceleration;
    let v = |p: Vec3| [p.x, p.y, p.z];
    let summary = json!({
        "support": support.name(),
        "dofs": model.dofs(),
        "max_deflection_m": w_max,
        "max_deflection_x_m": x_max,
        "deflection_relative_to_chord": free,
        "frequencies_hz": modal.frequencies_hz,
        "rigid_modes_skipped": modal.rigid_modes,
        "modal_residuals": modal.residuals,
        "applied_force_n": v(sol.applied_force),
        "applied_moment_n_m": v(sol.applied_moment),
        "reaction_force_n": v(sol.reaction_force),
        "reaction_moment_n_m": v(sol.reaction_moment),
        "rigid_acceleration": {
            "linear_m_s2": v(acc.map_or(Vec3::zeros(), |a| a.linear)),
            "angular_rad_s2": v(acc.map_or(Vec3::zeros(), |a| a.angular)),
        },
        "strain_energy_j": sol.strain_energy,
        "static_backward_error": sol.backward_error,
        "max_von_mises_pa": vm_max,
        "max_von_mises_position_m": stress.max_von_mises_position_m,
        "yield_strength_pa": stress.yield_strength_pa,
        "safety_factor": stress.safety_factor,
        "warnings": warnings,
        "newtonian_p0_pa": p0,
        "load_total_n": total,
        "mesh": {
            "elements": mesh.elements.len(),
            "nodes": mesh.nodes.len(),
            "source": solid.source,
            "n_core": built_in.map(|r| r.n_core),
            "n_radial": built_in.map(|r| r.n_radial),
            "n_axial": built_in.map(|r| r.n_axial),
            "volume_m3": mesh.volume(),
            "exact_volume_m3": rod.volume(),
        },
        "mass_kg": model.total_mass(),
        "solver": solver_summary(&setup, &a),
        "timing_s": {
            "mesh": t_mesh,
            "assembly": t_asm,
            "factorization": t_fac,
            "solve": t_solve,
            "modal": t_modal,
        },
    });
    aerorod::io::write_json(&out.join("solid.json"), &summary)?;

    let mut grid = VtuGrid::from_solid(mesh)
        .with_point_field(Field::vector("Displacement", &to_vec3s(&sol.u)))
        .with_point_field(Field::scalar("VonMises", fields.von_mises.clone()));
    for (k, phi) in modal.shapes.iter().enumerate() {
        grid = grid.with_point_field(Field::vector(&format!("Mode_{}", k + 1), &to_vec3s(phi)));
    }
    write_vtu(&out.join("solid.vtu"), &grid)?;

    let mut t = String::new();
    writeln!(
        t,
        "Solid TET10 model of {} ({}, {})",
        case.name(),
        support.name(),
        solid.source
    )?;
    writeln!(
        t,
        "  mesh      {} elements, {} nodes, {} DOFs",
        mesh.elements.len(),
        mesh.nodes.len(),
        model.dofs()
    )?;
    writeln!(
        t,
        "  load      {:.1} N (modified Newtonian, p0 = {:.4} MPa)",
        sol.applied_force.z,
        p0 * 1e-6
    )?;
    if let Some(a) = acc {
        writeln!(
            t,
            "  rigid     a = {:.4e} m/s^2 (z), alpha = {:.4e} rad/s^2 (y); reactions {:.1e} N",
            a.linear.z,
            a.angular.y,
            sol.reaction_force.norm()
        )?;
    }
    writeln!(
        t,
        "  w_max     {:.4} mm at x = {:.2} mm{}",
        w_max * 1e3,
        x_max * 1e3,
        if free { " (relative to the chord)" } else { "" }
    )?;
    writeln!(
        t,
        "  sigma_vM  {:.1} MPa max (nodal average) at ({:.2}, {:.2}, {:.2}) mm{}",
        vm_max * 1e-6,
        peak.position.x * 1e3,
        peak.position.y * 1e3,
        peak.position.z * 1e3,
        stress
            .safety_factor
            .map_or(String::new(), |f| format!(", safety factor {f:.2}"))
    )?;
    for (k, f) in modal.frequencies_hz.iter().enumerate() {
        writeln!(t, "  mode {:2}   {:10.2} Hz", k + 1, f)?;
    }
    writeln!(t, "  solver    {}", solver_line(&setup, &a))?;
    writeln!(
        t,
        "  time      mesh {:.2} s, assembly {:.2} s, factorization {:.2} s, solve {:.2} s, modal {:.2} s",
        t_mesh, t_asm, t_fac, t_solve, t_modal
    )?;
    t += &aerorod::validity::lines(warnings);
    writeln!(t, "  wrote     {}", shown(&out.join("solid.json")))?;
    emit(&t)?;
    Ok(())
}

/// CG solves and iterations of the modal analysis: all of the solver's CG work
/// after the static solve (its first).
fn modal_cg(setup: &StructureSetup, a: &SolidAnalysis) -> (usize, usize) {
    let cg = setup.solver.cg_counts().unwrap_or_default();
    let first = a.static_iterations.unwrap_or(0);
    (
        cg.solves.saturating_sub(1),
        cg.iterations.saturating_sub(first),
    )
}

/// The solver's JSON record: kind, and for the iterative one the CG iterations of
/// the static solve and of the modal analysis's solves, and the AMG level sizes.
fn solver_summary(setup: &StructureSetup, a: &SolidAnalysis) -> serde_json::Value {
    match &setup.solver {
        StiffnessSolver::Direct { factor: f, .. } => json!({
            "kind": "direct",
            "factor_entries": f.nnz(),
            "lanczos_basis": a.modal.basis,
        }),
        StiffnessSolver::Iterative(s) => {
            let (st, (solves, iterations)) = (s.stats(), modal_cg(setup, a));
            json!({
                "kind": "iterative",
                "static_cg_iterations": a.static_iterations.unwrap_or(0),
                "modal_cg_solves": solves,
                "modal_cg_iterations": iterations,
                "amg_levels": st.amg.sizes,
                "amg_operator_complexity": st.amg.operator_complexity,
                "lanczos_basis": a.modal.basis,
            })
        }
        StiffnessSolver::Mixed(s) => {
            let (solves, iterations) = modal_cg(setup, a);
            json!({
                "kind": "mixed",
                "factor_entries": s.nnz(),
                "static_cg_iterations": a.static_iterations.unwrap_or(0),
                "modal_cg_solves": solves,
                "modal_cg_iterations": iterations,
                "lanczos_basis": a.modal.basis,
                "lobpcg_iterations": a.modal.lobpcg_iterations,
            })
        }
    }
}

/// One line on the solver for the text summary.
fn solver_line(setup: &StructureSetup, a: &SolidAnalysis) -> String {
    let basis = a.modal.basis;
    let first = a.static_iterations.unwrap_or(0);
    let (solves, iterations) = modal_cg(setup, a);
    match &setup.solver {
        StiffnessSolver::Direct { factor: f, .. } => format!(
            "direct (Cholesky, {:.1} M factor entries; Lanczos basis {basis})",
            f.nnz() as f64 / 1e6
        ),
        StiffnessSolver::Iterative(s) => {
            let st = s.stats();
            format!(
                "iterative (AMG {} levels, complexity {:.2}; CG {first} iterations static, \
                 {iterations} in {solves} modal solves; Lanczos basis {basis})",
                st.amg.sizes.len(),
                st.amg.operator_complexity,
            )
        }
        StiffnessSolver::Mixed(s) => format!(
            "mixed (single-precision Cholesky, {:.1} M factor entries; CG {first} iterations \
             static; modes by LOBPCG on the factor, {} iterations)",
            s.nnz() as f64 / 1e6,
            a.modal.lobpcg_iterations.unwrap_or(0),
        ),
    }
}
