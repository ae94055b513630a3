//! `aerorod run CASE_DIR [--out DIR] [--resume]`: the main job — two-way
//! CFD/FEM coupling to static aeroelastic equilibrium (`[coupling]`), with the
//! stepped-beam model under the final CFD sectional load as a cross-check.
//!
//! Writes per coupling iteration `fluid_NNN.vtu`, `surface_NNN.vtu` (reference
//! wall with `Displacement` point data: Warp By Vector shows the deformed rod),
//! `solid_NNN.vtu`, the `fsi.pvd` collection, `history.csv` and a checkpoint;
//! at the end `sectional_load.csv` and `summary.json`.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;

use super::flow_output::{fluid_grid, sectional_table, surface_grid};
use super::{emit, shown, spinner, thread_pool, CaseArgs};
use aerorod::beam::cross_check::CrossCheck;
use aerorod::coupling::driver::{FsiOutcome, FsiState, IterationRecord, IterationView};
use aerorod::flow::FlowSettings;
use aerorod::io::checkpoint::write_checkpoint;
use aerorod::io::csv::CsvTable;
use aerorod::io::outdir::{remove_matching, remove_temporaries, OutputLock};
use aerorod::io::vtu::{write_pvd, write_vtu, Field, VtuGrid};
use aerorod::mesh::SolidMesh;
use aerorod::problem::{memory, resume, CoupledProblem, FlowProblem, SolidSource};
use aerorod::solid::{results, Isotropic};
use aerorod::{to_vec3s, Vec3};

/// Arguments of `aerorod run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Continue a killed run from its last complete coupling iteration
    /// (OUT/checkpoint.bin).
    #[arg(long)]
    pub resume: bool,
}

const CHECKPOINT: &str = "checkpoint.bin";

/// Files a coupled run writes into OUT (removed before a fresh run so that no
/// iteration of an earlier run is mistaken for one of this run).
fn is_run_output(name: &str) -> bool {
    let numbered = |prefix: &str| {
        name.strip_prefix(prefix)
            .and_then(|r| r.strip_suffix(".vtu"))
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    };
    numbered("fluid_")
        || numbered("surface_")
        || numbered("solid_")
        || matches!(
            name,
            "fsi.pvd" | "history.csv" | CHECKPOINT | "summary.json" | "sectional_load.csv"
        )
}

fn history_table(history: &[IterationRecord]) -> CsvTable {
    let mut t = CsvTable::new([
        "iteration",
        "CD",
        "CN",
        "Cm",
        "xcp_m",
        "max_deflection_m",
        "max_deflection_x_m",
        "displacement_residual",
        "cd_change",
        "relaxation_factor",
        "flow_iterations",
        "flow_residual_drop",
        "map_force_error",
        "map_moment_error",
        "flow_time_s",
        "solid_time_s",
        "motion_time_s",
        "wall_time_s",
    ]);
    for r in history {
        t.push(vec![
            r.iteration as f64,
            r.cd,
            r.cn,
            r.cm,
            r.xcp_m,
            r.max_deflection_m,
            r.max_deflection_x_m,
            r.displacement_residual,
            r.cd_change.unwrap_or(f64::NAN),
            r.relaxation_factor,
            r.flow_iterations as f64,
            r.flow_residual_drop,
            r.map_force_error,
            r.map_moment_error,
            r.flow_time_s,
            r.solid_time_s,
            r.motion_time_s,
            r.wall_time_s,
        ]);
    }
    t
}

/// Writes the files of one coupling iteration and the checkpoint.
fn write_iteration(
    out: &Path,
    view: &IterationView,
    settings: &FlowSettings,
    reference: &[Vec3],
    solid: &SolidMesh,
    material: &Isotropic,
    fingerprint: &serde_json::Value,
) -> Result<()> {
    let k = view.record.iteration;
    write_vtu(
        &out.join(format!("fluid_{k:03}.vtu")),
        &fluid_grid(view.mesh, settings, view.flow),
    )?;
    if let Some((g, ids)) = surface_grid(view.mesh, settings, view.flow) {
        let d: Vec<Vec3> = ids
            .iter()
            .map(|&n| view.mesh.nodes[n] - reference[n])
            .collect();
        let g = VtuGrid {
            points: ids.iter().map(|&n| reference[n]).collect(),
            ..g
        }
        .with_point_field(Field::vector("Displacement", &d));
        write_vtu(&out.join(format!("surface_{k:03}.vtu")), &g)?;
    }
    let u = to_vec3s(&view.structure.u);
    let fields = results::nodal_fields(solid, material, &view.structure.u)?;
    let g = VtuGrid::from_solid(solid)
        .with_point_field(Field::vector("Displacement", &u))
        .with_point_field(Field::scalar("VonMises", fields.von_mises));
    write_vtu(&out.join(format!("solid_{k:03}.vtu")), &g)?;
    let steps: Vec<(f64, String)> = (0..=k)
        .flat_map(|i| {
            ["fluid", "surface", "solid"].map(|part| (i as f64, format!("{part}_{i:03}.vtu")))
        })
        .collect();
    write_pvd(&out.join("fsi.pvd"), &steps)?;
    history_table(&view.state.history).write(&out.join("history.csv"))?;
    write_checkpoint(
        &out.join(CHECKPOINT),
        &resume::to_checkpoint(view.state, fingerprint.clone()),
    )?;
    Ok(())
}

/// The start state: fresh, or the checkpoint of `out` (refused if it belongs to
/// another case). `None` when the checkpointed run has nothing left to do.
fn start_state(problem: &CoupledProblem, out: &Path, resume: bool) -> Result<Option<FsiState>> {
    if !resume {
        let bar = spinner("grid sequencing: the flow on the coarser meshes");
        let (state, levels) = problem.sequenced_state(&mut |p| {
            bar.set_message(format!(
                "grid sequencing: the flow on {} cells ({}), iteration {}, residual {:.2e}",
                p.cells, p.flux, p.iteration, p.residual_drop
            ))
        })?;
        bar.finish_and_clear();
        for l in &levels {
            emit(&format!("{l}\n"))?;
        }
        return Ok(Some(state));
    }
    let path = out.join(CHECKPOINT);
    let s = problem
        .resumed_state(&path)
        .context("--resume: cannot continue the run")?;
    if s.converged || s.next_iteration >= problem.config.max_iterations {
        let last = s.history.last();
        emit(&format!(
            "{}: the run in {} {} after {} coupling iterations (C_D {}, w_max {} mm): nothing to resume{}\n",
            problem.case.name(),
            shown(out),
            if s.converged { "has converged" } else { "stopped at its iteration cap" },
            s.history.len(),
            last.map_or("-".into(), |r| format!("{:.5}", r.cd)),
            last.map_or("-".into(), |r| format!("{:.4}", r.max_deflection_m * 1e3)),
            if s.converged { "" } else { "; raise [coupling] max_iterations to continue" },
        ))?;
        return Ok(None);
    }
    emit(&format!(
        "resuming at coupling iteration {} from {}\n",
        s.next_iteration,
        shown(&path)
    ))?;
    Ok(Some(s))
}

/// The mesh-motion CG iterations of a record, `x/y/z`, or `-` when the mesh did not move.
fn motion_iterations(r: &IterationRecord) -> String {
    r.mesh_motion_cg_iterations
        .map_or("-".into(), |[x, y, z]| format!("{x}/{y}/{z}"))
}

/// One console line per coupling iteration.
fn iteration_line(r: &IterationRecord) -> String {
    format!(
        "  iteration {:2}: C_D {:.5}  w_max {:.5} mm at {:.1} mm  d-residual {:.2e}  omega {:.3}  flow {} it ({:.1e})  motion CG {} it  {:.1} s",
        r.iteration,
        r.cd,
        r.max_deflection_m * 1e3,
        r.max_deflection_x_m * 1e3,
        r.displacement_residual,
        r.relaxation_factor,
        r.flow_iterations,
        r.flow_residual_drop,
        motion_iterations(r),
        r.wall_time_s
    )
}

/// Runs the coupling loop under a progress spinner; each finished iteration is
/// printed and written. Returns the outcome and the time spent writing, s.
fn iterate(problem: &mut CoupledProblem, out: &Path, state: FsiState) -> Result<(FsiOutcome, f64)> {
    let (pool, _) = thread_pool(&problem.case)?;
    let bar = spinner("coupling");
    let max = problem.config.max_iterations;
    let fingerprint = problem.fingerprint();
    let settings = problem.flow.settings.clone();
    let reference = problem.interface.reference_nodes.clone();
    let material = problem.structure.model.material;
    let solid = problem.solid;
    let last = std::sync::Mutex::new(String::new());
    let mut output_time = 0.0;
    let outcome = pool.install(|| {
        problem.run(
            state,
            &mut |k, p| {
                bar.set_message(format!(
                    "coupling {k}/{max}: flow it {} residual {:.2e} C_D {}{}",
                    p.iteration,
                    p.residual_drop,
                    p.cd.map_or("-".into(), |c| format!("{c:.5}")),
                    last.lock().map(|s| s.clone()).unwrap_or_default()
                ));
            },
            &mut |view| {
                let t = Instant::now();
                let r = view.record;
                *last.lock().unwrap_or_else(|e| e.into_inner()) = format!(
                    "  | last: w_max {:.4} mm, residual {:.1e}, motion CG {}",
                    r.max_deflection_m * 1e3,
                    r.displacement_residual,
                    motion_iterations(r)
                );
                bar.suspend(|| emit(&format!("{}\n", iteration_line(r))))
                    .map_err(|e| format!("{e:#}"))?;
                let written = write_iteration(
                    out,
                    view,
                    &settings,
                    &reference,
                    &solid.mesh,
                    &material,
                    &fingerprint,
                )
                .map_err(|e| format!("{e:#}"));
                output_time += t.elapsed().as_secs_f64();
                written
            },
        )
    })?;
    bar.finish_and_clear();
    Ok((outcome, output_time))
}

pub fn run(args: &RunArgs) -> Result<()> {
    let t_total = Instant::now();
    let (case, out) = args.case.load_with_out()?;
    let _lock = OutputLock::acquire(&out)?;
    remove_temporaries(&out)?;
    if !args.resume {
        remove_matching(&out, is_run_output)?;
    }

    let all = memory::Parts {
        flow: true,
        solid: true,
        motion: true,
    };
    memory::check(&case, all).map_err(anyhow::Error::msg)?;
    let bar = spinner("meshing the fluid and the solid");
    let t = Instant::now();
    let flow = FlowProblem::new(&case)?;
    let solid = SolidSource::new(&case)?;
    let meshing = t.elapsed().as_secs_f64();
    bar.set_message("assembling and factorising the structure; interface map and mesh motion");
    let mut problem = CoupledProblem::new(&case, flow, &solid)?;
    bar.finish_and_clear();
    let t = Instant::now();
    let Some(state) = start_state(&problem, &out, args.resume)? else {
        return Ok(());
    };
    let start_time = t.elapsed().as_secs_f64();
    emit(&format!(
        "Coupled CFD/FEM run of {}: fluid {} cells ({}), solid {} TET10 / {} DOFs ({}, {}), map worst distance {:.2e} m\n",
        case.name(),
        problem.flow.mesh().n_cells(),
        problem.flow.fluid.source,
        solid.mesh.elements.len(),
        problem.structure.model.dofs(),
        solid.source,
        problem.structure.support.name(),
        problem.interface.map.worst_distance()
    ))?;
    let (outcome, mut output_time) = iterate(&mut problem, &out, state)?;

    let t = Instant::now();
    let beam = problem.beam_check(&outcome)?;
    let checks = problem.checks(&outcome, &beam)?;
    let beam_time = t.elapsed().as_secs_f64();
    let t = Instant::now();
    if let Some(forces) = outcome.flow.forces.as_ref() {
        sectional_table(forces).write(&out.join("sectional_load.csv"))?;
    }
    let history = &outcome.state.history;
    let sum = |f: fn(&IterationRecord) -> f64| history.iter().map(f).sum::<f64>();
    let setup = problem.timing;
    let ms = problem.interface.motion.setup();
    let motion_setup = ms.diffusivity_s + ms.assembly_s + ms.multigrid_s;
    let mut timing = json!({
        "setup": {
            "meshing": meshing,
            "solid_assembly": setup.solid_assembly,
            "solid_factorization": setup.solid_factorization,
            "interface_map": setup.interface - motion_setup,
            "mesh_motion_diffusivity": ms.diffusivity_s,
            "mesh_motion_assembly": ms.assembly_s,
            "mesh_motion_multigrid": ms.multigrid_s,
            "initial_state": start_time,
        },
        "flow": sum(|r| r.flow_time_s),
        "solid": sum(|r| r.solid_time_s),
        "mesh_motion": sum(|r| r.motion_time_s),
        "beam_check_and_validity": beam_time,
    });
    output_time += t.elapsed().as_secs_f64();
    timing["output"] = json!(output_time);
    timing["peak_memory_bytes"] = json!(aerorod::resources::peak_memory_bytes());
    timing["total"] = json!(t_total.elapsed().as_secs_f64());
    let summary = problem.summary(&outcome, &beam, &checks, timing);
    aerorod::io::write_json(&out.join("summary.json"), &summary)?;
    emit(&final_report(&problem, &outcome, &beam, &out))?;
    emit(&aerorod::validity::lines(&checks.0))
}

/// The closing lines on the console.
fn final_report(
    problem: &CoupledProblem,
    outcome: &FsiOutcome,
    beam: &CrossCheck,
    out: &Path,
) -> String {
    let st = &outcome.state;
    let Some(last) = st.history.last() else {
        return "no coupling iteration ran\n".into();
    };
    let xcp = outcome
        .flow
        .forces
        .as_ref()
        .and_then(|f| aerorod::problem::flow::xcp_or_null(&f.coefficients))
        .map_or("- (C_N ~ 0)".into(), |x| format!("{:.2} mm", x * 1e3));
    let mut t = format!(
        "{} after {} coupling iterations: C_D {:.5}, C_N {:.5}, C_m {:.5}, x_cp {xcp}\n  structure ({}): w_max {:.4} mm at {:.1} mm{}\n  beam model ({}, CFD q(x), N = {}): w_max {:.4} mm at {:.1} mm\n  wrote {} (fsi.pvd, history.csv, summary.json, ...)\n",
        if st.converged { "Converged" } else { "NOT converged" },
        st.history.len(),
        last.cd,
        last.cn,
        last.cm,
        problem.structure.support.name(),
        last.max_deflection_m * 1e3,
        last.max_deflection_x_m * 1e3,
        if problem.structure.relative_to_chord() { " (relative to the chord)" } else { "" },
        aerorod::problem::beam::beam_support(problem.structure.support).name(),
        beam.segments,
        beam.max_deflection_m * 1e3,
        beam.max_deflection_x_m * 1e3,
        shown(out)
    );
    if !st.converged {
        t += &format!(
            "warning: not converged in {} coupling iterations (tolerance {:e}); raise [coupling] max_iterations or resume with --resume\n",
            problem.config.max_iterations, problem.config.tolerance
        );
    }
    t
}
