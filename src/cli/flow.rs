//! `aerorod flow CASE_DIR [--out DIR] [--resume]`: the steady Euler flow around the
//! rigid rod. Meshes per `[mesh]`, solves per `[flow]`, shows a progress bar
//! (iteration, residual drop, C_D) and writes the files of [`super::flow_output`]
//! and `flow_checkpoint.bin`, from which `--resume` continues (a warm restart with
//! the reference residual kept: a state that met `residual_drop` stops at once;
//! raise `[flow] max_iterations` or lower `residual_drop` to go on).

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};

use super::flow_output::{write_all, RunInfo};
use super::{emit, shown, thread_pool, CaseArgs};
use aerorod::io::checkpoint::write_checkpoint;
use aerorod::problem::{resume, FlowProblem};

/// Arguments of `aerorod flow`.
#[derive(Debug, clap::Args)]
pub struct FlowArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Continue from OUT/flow_checkpoint.bin of an earlier run of this case.
    #[arg(long)]
    pub resume: bool,
}

const CHECKPOINT: &str = "flow_checkpoint.bin";
/// Iterations between progress lines when the output is not a terminal.
const LOG_EVERY: usize = 10;

pub fn run(args: &FlowArgs) -> Result<()> {
    let (case, out) = args.case.load_with_out()?;
    let problem = FlowProblem::new(&case)?;
    let fingerprint = resume::fingerprint(&case.spec, problem.mesh().n_cells(), 0);
    let resumed = if args.resume {
        let path = out.join(CHECKPOINT);
        let s = resume::flow_state_from(&path, &fingerprint, problem.mesh().n_cells())?;
        emit(&format!("resuming from {}\n", shown(&path)))?;
        Some(s)
    } else {
        None
    };
    let (mesh, settings, fluid) = (problem.mesh(), &problem.settings, &problem.fluid);
    let (pool, threads) = thread_pool(&case)?;
    emit(&format!(
        "Flow around {} ({}, {} cells, {} threads): M {} at alpha {} deg, flux {}, order {}{}\n",
        case.name(),
        fluid.source,
        mesh.n_cells(),
        threads,
        case.spec.freestream.mach,
        case.spec.freestream.angle_of_attack_deg,
        settings.numerics.flux,
        settings.numerics.order,
        if settings.numerics.order == 2 {
            format!(", {} limiter", settings.numerics.limiter.name())
        } else {
            String::new()
        }
    ))?;
    let warnings = aerorod::validity::unused_flow_keys(&case);
    emit(&aerorod::validity::lines(&warnings))?;
    let bar = ProgressBar::new(settings.numerics.max_iterations as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed_precise}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut on_progress = |p: &aerorod::flow::Progress| {
        bar.set_position(p.iteration as u64);
        let level = start_label(p, mesh.n_cells(), settings.numerics.flux);
        let line = format!(
            "residual {:.2e}  C_D {}  CFL {:.1}{}{level}",
            p.residual_drop,
            p.cd.map_or("-".into(), |c| format!("{c:.5}")),
            p.cfl,
            if p.second_order { "" } else { " (1st order)" }
        );
        // Without a terminal (a log file) the bar is hidden: a line every 10 iterations.
        if bar.is_hidden() && p.iteration % LOG_EVERY == 0 {
            eprintln!("  iteration {}: {line}", p.iteration);
        }
        bar.set_message(line);
    };
    let solved = pool.install(|| match resumed {
        Some(state) => problem
            .solve(state, &mut on_progress)
            .map(|r| (r, Vec::new())),
        None => problem.solve_cold(&case, &mut on_progress),
    });
    bar.finish_and_clear();
    let (result, levels) = solved?;
    let mut t = String::new();
    for l in &levels {
        t += &format!("  {l}\n");
    }
    let info = RunInfo {
        threads,
        mesh_source: fluid.source.clone(),
        levels,
        start_flux: if args.resume {
            None
        } else {
            aerorod::problem::flow::start_flux(&case)
        },
        warnings,
    };
    let sequencing_s = info.sequencing_s();
    let mut written = write_all(&out, mesh, settings, &result, &info)?;
    let path = out.join(CHECKPOINT);
    write_checkpoint(&path, &resume::flow_checkpoint(&result.state, fingerprint))?;
    written.push(path);
    t += &format!(
        "  {} iterations ({}), residual drop {:.2e}, {:.1} s, {:.3} us/cell/iteration\n",
        result.iterations,
        result.stop.name(),
        result.residual_drop,
        result.wall_time_s + sequencing_s,
        result.wall_time_s * 1e6 / (mesh.n_cells() * result.iterations.max(1)) as f64
    );
    if let Some(f) = &result.forces {
        let c = &f.coefficients;
        t += &format!(
            "  C_D {:.5}  C_L {:.5}  C_N {:.5}  C_A {:.5}  C_m {:.5}  x_cp {}\n  force ({:.2}, {:.2}, {:.2}) N\n",
            c.CD, c.CL, c.CN, c.CA, c.Cm,
            aerorod::problem::flow::xcp_or_null(c).map_or("- (C_N ~ 0)".into(), |x| format!("{:.2} mm", x * 1e3)),
            f.force.x, f.force.y, f.force.z
        );
    }
    if let Some(split) = result.viscous.as_ref().and_then(|v| v.loads.as_ref()) {
        t += &format!(
            "  C_D = {:.5} (pressure) + {:.5} (friction), model {}\n",
            split.pressure.coefficients.CD, split.friction.coefficients.CD, settings.model
        );
    }
    if !result.stop.converged() {
        let why = match result.stop {
            aerorod::flow::StopReason::Stalled => format!(
                "after {} iterations: Newton's residual did not halve in {} iterations, also after a refreeze of the limiter (try a later limiter_freeze)",
                result.iterations, settings.numerics.stall_iterations
            ),
            _ => format!("in {} iterations", result.iterations),
        };
        t += &format!(
            "  warning: not converged {why} (residual drop {:.2e} > {:.0e}); the loads are not reliable\n",
            result.residual_drop, settings.numerics.residual_drop
        );
    }
    for p in written {
        t += &format!("  wrote {}\n", shown(&p));
    }
    emit(&t)
}

/// The progress line's note on a solve of the start (grid sequencing on a coarser
/// mesh, or `[flow] start_flux` on the case's): empty for the case's own solve.
fn start_label(
    p: &aerorod::flow::Progress,
    cells: usize,
    flux: aerorod::flow::FluxScheme,
) -> String {
    let mut parts = Vec::new();
    if p.cells != cells {
        parts.push(format!("grid sequencing: {} cells", p.cells));
    }
    if p.flux != flux {
        parts.push(format!("start flux {}", p.flux));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join(", "))
    }
}
