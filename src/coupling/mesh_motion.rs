//! Diffusion-based mesh motion (as Fluent's "diffusion-based smoothing"):
//! each component of the node displacement d solves −∇·(γ ∇d) = 0 with
//! γ = 1/δ^α, δ the distance to the moving wall.
//!
//! Discretisation: P1 finite elements on a tetrahedral decomposition of every
//! cell. Tetrahedra are used as they are; any other cell is split into
//! tetrahedra joining its centroid to its face triangles (quads cut along the
//! diagonal through their lowest node id, the same cut from both sides, so the
//! P1 space is conforming), and the centroid node is condensed out exactly at
//! the element level. γ is evaluated at the cell centroid.
//!
//! Boundary conditions: Dirichlet d = wall displacement on the wall patches,
//! d = 0 on fixed patches, d_y = 0 with free tangential motion on slip patches
//! (planes y = const, i.e. the symmetry plane), natural (zero flux) on free
//! patches. The matrices depend only on the undeformed mesh: they are assembled
//! once (node-graph CSR, memory O(cells)), a smoothed-aggregation multigrid
//! hierarchy is built for each of the two scalar systems (x/z with slip nodes free,
//! y with slip nodes fixed), and each [`MeshMotion::solve`] runs preconditioned
//! conjugate gradients per component (crate::linalg), optionally warm-started
//! from a previous displacement ([`MeshMotion::solve_from`]; the guess is first
//! scaled by the energy-optimal factor, which absorbs a change of amplitude of the
//! wall motion). A zero wall displacement gives exactly zero (the right-hand side
//! vanishes), whatever the guess.

use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::linalg::csr::dot;
use crate::linalg::{pcg, Amg, AmgOptions, CsrMatrix};
use crate::mesh::{wall_distance, CellKind, FluidMesh, MeshError};
use crate::Vec3;

/// Which patch does what, and the diffusivity exponent.
#[derive(Debug, Clone)]
pub struct MotionSettings {
    /// Patches that carry the prescribed wall displacement (e.g. `rod`).
    pub wall: Vec<String>,
    /// Patches held fixed (e.g. `farfield`).
    pub fixed: Vec<String>,
    /// Symmetry planes y = const: d_y = 0, tangential motion free.
    pub slip: Vec<String>,
    /// Patches with zero-flux (natural) conditions on every component.
    pub free: Vec<String>,
    /// α in γ = 1/δ^α (Fluent's default-like 1.5; 0 gives plain Laplacian smoothing).
    pub diffusion_exponent: f64,
}

/// Errors setting up or applying mesh motion.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error("patch `{0}` has no role in the mesh motion (wall, fixed, slip or free)")]
    UnassignedPatch(String),
    #[error("slip patch `{patch}` is not a plane y = const (face normal {normal:?}); only symmetry planes normal to y are supported")]
    SlipNotYPlane { patch: String, normal: [f64; 3] },
    #[error("mesh-motion matrix is not positive definite ({0}): is some region of the mesh free of any Dirichlet boundary?")]
    Factorization(String),
    #[error("wall displacement has {got} entries, the wall has {expected} nodes")]
    WallSize { got: usize, expected: usize },
    #[error("initial guess has {got} node displacements, the mesh has {expected} nodes")]
    GuessSize { got: usize, expected: usize },
    #[error("conjugate gradients for d_{component} stopped after {iterations} iterations at relative residual {residual:.1e} (tolerance {tolerance:.0e})")]
    NotConverged {
        component: char,
        iterations: usize,
        residual: f64,
        tolerance: f64,
    },
}

/// Iterative-solver parameters of the mesh motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSolver {
    /// CG stops at ‖r‖₂ ≤ tolerance ‖b‖₂ (per component).
    pub tolerance: f64,
    pub max_iterations: usize,
    pub amg: AmgOptions,
}

impl Default for MotionSolver {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 500,
            amg: AmgOptions::default(),
        }
    }
}

/// What the set-up built and how long each part took.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionSetup {
    /// Unknowns per multigrid level (x/z system).
    pub sizes: Vec<usize>,
    /// Wall distance and diffusivity, s.
    pub diffusivity_s: f64,
    /// Node-graph assembly of the operator, s.
    pub assembly_s: f64,
    /// Both multigrid hierarchies, s.
    pub multigrid_s: f64,
    /// Unknowns of the x/z and y systems.
    pub unknowns: [usize; 2],
    /// Multigrid levels of the x/z and y systems.
    pub levels: [usize; 2],
    pub operator_complexity: [f64; 2],
    /// Bytes held by both systems (operators and hierarchies).
    pub bytes: usize,
}

/// What one motion solve did: CG iterations and final relative residual per
/// component (x, y, z).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionStats {
    pub iterations: [usize; 3],
    pub relative_residual: [f64; 3],
    /// Wall time of the solve, s.
    pub time_s: f64,
}

/// One scalar Dirichlet problem: free unknowns, operator, multigrid and the
/// free–wall coupling.
struct ComponentSolver {
    /// Node id of each free unknown.
    free: Vec<usize>,
    a: CsrMatrix,
    amg: Amg,
    /// (free row, wall index, K value) for entries coupling free rows to wall nodes.
    wall_coupling: Vec<(usize, usize, f64)>,
}

/// The mesh-motion operator of one fluid mesh, ready to solve.
pub struct MeshMotion {
    n_nodes: usize,
    wall_nodes: Vec<usize>,
    /// Solver for d_x and d_z (slip nodes free), and for d_y (slip nodes fixed).
    xz: ComponentSolver,
    y: ComponentSolver,
    solver: MotionSolver,
    setup: MotionSetup,
    last: Mutex<Option<MotionStats>>,
}

/// P1 stiffness γ V ∇N_a·∇N_b of the tetrahedron `x`.
fn tet_stiffness(x: [Vec3; 4], gamma: f64) -> [[f64; 4]; 4] {
    let j = nalgebra::Matrix3::from_columns(&[x[1] - x[0], x[2] - x[0], x[3] - x[0]]);
    let vol = j.determinant().abs() / 6.0;
    let mut k = [[0.0; 4]; 4];
    let Some(inv) = j.try_inverse() else {
        return k;
    };
    // Rows of J⁻¹ are ∇N_1..3; ∇N_0 = −Σ.
    let g1 = inv.row(0).transpose();
    let g2 = inv.row(1).transpose();
    let g3 = inv.row(2).transpose();
    let g = [-(g1 + g2 + g3), g1, g2, g3];
    for a in 0..4 {
        for b in 0..4 {
            k[a][b] = gamma * vol * g[a].dot(&g[b]);
        }
    }
    k
}

/// Element matrix of cell `c` on its own nodes (centroid condensed), row-major n×n.
fn cell_stiffness(mesh: &FluidMesh, c: usize, gamma: f64) -> Vec<f64> {
    let nodes = mesh.cell(c);
    let n = nodes.len();
    let x = |l: usize| mesh.nodes[nodes[l]];
    if mesh.cell_kinds[c] == CellKind::Tet {
        let k = tet_stiffness([x(0), x(1), x(2), x(3)], gamma);
        return k.iter().flatten().copied().collect();
    }
    // Local index n is the centroid.
    let centre = (0..n).map(x).sum::<Vec3>() / n as f64;
    let pos = |l: usize| if l == n { centre } else { x(l) };
    let m = n + 1;
    let mut k = vec![0.0; m * m];
    for face in mesh.cell_kinds[c].faces() {
        let tris: Vec<[usize; 3]> = if face.len() == 3 {
            vec![[face[0], face[1], face[2]]]
        } else {
            let s = (0..4).min_by_key(|&q| nodes[face[q]]).unwrap_or(0) % 2;
            let f = |q: usize| face[(s + q) % 4];
            vec![[f(0), f(1), f(2)], [f(0), f(2), f(3)]]
        };
        for t in tris {
            let ids = [t[0], t[2], t[1], n];
            let kt = tet_stiffness(ids.map(pos), gamma);
            for a in 0..4 {
                for b in 0..4 {
                    k[ids[a] * m + ids[b]] += kt[a][b];
                }
            }
        }
    }
    // Condense the centroid: K' = K_nn − K_nc K_cn / K_cc.
    let kcc = k[n * m + n];
    let mut out = vec![0.0; n * n];
    for a in 0..n {
        for b in 0..n {
            out[a * n + b] = k[a * m + b] - k[a * m + n] * k[n * m + b] / kcc;
        }
    }
    out
}

/// Node roles, ordered by precedence (a node on two patches takes the lower).
const WALL: u8 = 0;
const SLIP: u8 = 2;
const FREE: u8 = 3;

/// The role of every node from the patch assignment; a slip patch must be a plane y = const.
fn node_roles(mesh: &FluidMesh, settings: &MotionSettings) -> Result<Vec<u8>, MotionError> {
    let role_of = |name: &str| -> Option<u8> {
        let lists = [
            &settings.wall,
            &settings.fixed,
            &settings.slip,
            &settings.free,
        ];
        (0u8..4).find(|&r| lists[r as usize].iter().any(|p| p == name))
    };
    let mut role = vec![FREE; mesh.n_nodes()];
    for p in &mesh.patches {
        let r = role_of(&p.name).ok_or_else(|| MotionError::UnassignedPatch(p.name.clone()))?;
        if r == SLIP {
            for f in p.faces() {
                let n = mesh.face_area[f].normalize();
                if n.x.abs() > 1e-8 || n.z.abs() > 1e-8 {
                    return Err(MotionError::SlipNotYPlane {
                        patch: p.name.clone(),
                        normal: [n.x, n.y, n.z],
                    });
                }
            }
        }
        for f in p.faces() {
            for &v in mesh.face(f) {
                role[v] = role[v].min(r);
            }
        }
    }
    Ok(role)
}

/// γ at the cell centroids: 1/δ^α normalised to a maximum of 1 (δ floored at 10⁻³
/// of the smallest cell size), or 1 everywhere for α = 0 or no wall.
fn diffusivity(
    mesh: &FluidMesh,
    settings: &MotionSettings,
    has_wall: bool,
) -> Result<Vec<f64>, MotionError> {
    let alpha = settings.diffusion_exponent;
    if alpha == 0.0 || !has_wall {
        return Ok(vec![1.0; mesh.n_cells()]);
    }
    let walls: Vec<&str> = settings
        .wall
        .iter()
        .map(String::as_str)
        .filter(|w| mesh.patch(w).is_some())
        .collect();
    let surface = wall_distance::patch_trimesh(mesh, &walls)?;
    let d = wall_distance::distances(&surface, &mesh.cell_centroid);
    let floor = 1e-3
        * mesh
            .cell_volume
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            .cbrt();
    let g: Vec<f64> = d.iter().map(|&d| d.max(floor).powf(-alpha)).collect();
    let gmax = g.iter().cloned().fold(0.0, f64::max);
    Ok(g.into_iter().map(|v| v / gmax).collect())
}

/// Cells per block of the assembly (element matrices of one block are held at once).
const ASSEMBLY_BLOCK: usize = 1 << 16;

/// The operator on all nodes: node-graph CSR pattern (nodes sharing a cell), values
/// summed cell by cell in cell order (element matrices computed in parallel per block).
fn assemble(mesh: &FluidMesh, gamma: &[f64]) -> CsrMatrix {
    let n = mesh.n_nodes();
    let mut start = vec![0usize; n + 1];
    for c in 0..mesh.n_cells() {
        mesh.cell(c).iter().for_each(|&v| start[v + 1] += 1);
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut cells = vec![0u32; start[n]];
    for c in 0..mesh.n_cells() {
        for &v in mesh.cell(c) {
            cells[fill[v]] = c as u32;
            fill[v] += 1;
        }
    }
    let rows: Vec<Vec<(u32, f64)>> = (0..n)
        .into_par_iter()
        .map(|v| {
            let mut nb: Vec<u32> = cells[start[v]..start[v + 1]]
                .iter()
                .flat_map(|&c| mesh.cell(c as usize).iter().map(|&w| w as u32))
                .collect();
            nb.sort_unstable();
            nb.dedup();
            nb.into_iter().map(|w| (w, 0.0)).collect()
        })
        .collect();
    let mut a = CsrMatrix::from_rows(n, rows);
    for first in (0..mesh.n_cells()).step_by(ASSEMBLY_BLOCK) {
        let last = (first + ASSEMBLY_BLOCK).min(mesh.n_cells());
        let blocks: Vec<Vec<f64>> = (first..last)
            .into_par_iter()
            .map(|c| cell_stiffness(mesh, c, gamma[c]))
            .collect();
        for (c, k) in (first..last).zip(blocks) {
            let nodes = mesh.cell(c);
            for (i, &r) in nodes.iter().enumerate() {
                let (lo, hi) = (a.row_ptr[r], a.row_ptr[r + 1]);
                for (j, &col) in nodes.iter().enumerate() {
                    let at = a.col[lo..hi]
                        .binary_search(&(col as u32))
                        .expect("cell nodes are in the node graph");
                    a.val[lo + at] += k[i * nodes.len() + j];
                }
            }
        }
    }
    a
}

/// Fails unless every connected part of the free unknowns touches a Dirichlet node
/// (`anchored` rows couple to one), i.e. unless the free–free block is nonsingular.
fn check_anchored(a: &CsrMatrix, anchored: &[bool], what: &str) -> Result<(), MotionError> {
    let n = a.nrows;
    let mut seen = vec![false; n];
    let mut stack = Vec::new();
    for s in 0..n {
        if seen[s] {
            continue;
        }
        let (mut size, mut ok) = (0usize, false);
        seen[s] = true;
        stack.push(s);
        while let Some(i) = stack.pop() {
            size += 1;
            ok |= anchored[i];
            for &j in a.row(i).0 {
                if !seen[j as usize] {
                    seen[j as usize] = true;
                    stack.push(j as usize);
                }
            }
        }
        if !ok {
            return Err(MotionError::Factorization(format!(
                "{size} unknowns of the {what} system are connected to no wall, fixed or slip node"
            )));
        }
    }
    Ok(())
}

impl ComponentSolver {
    /// The system on the nodes where `is_free`, with its multigrid hierarchy.
    fn new(
        full: &CsrMatrix,
        is_free: impl Fn(usize) -> bool,
        wall_index: &[usize],
        what: &str,
        opts: &AmgOptions,
    ) -> Result<Self, MotionError> {
        let free: Vec<usize> = (0..full.nrows).filter(|&v| is_free(v)).collect();
        let (a, coupling) = full.split(&free);
        let mut anchored = vec![false; free.len()];
        let mut wall_coupling = Vec::new();
        for (r, c, v) in coupling {
            anchored[r] |= v != 0.0;
            if wall_index[c] != usize::MAX {
                wall_coupling.push((r, wall_index[c], v));
            }
        }
        check_anchored(&a, &anchored, what)?;
        let amg = Amg::new(a.clone(), opts)
            .map_err(|e| MotionError::Factorization(format!("{what} system: {e}")))?;
        Ok(Self {
            free,
            a,
            amg,
            wall_coupling,
        })
    }

    fn bytes(&self) -> usize {
        self.a.bytes()
            + self.amg.stats().bytes
            + 24 * self.wall_coupling.len()
            + 8 * self.free.len()
    }

    /// The multiple α g of the guess `g` closest to the solution of A x = `b` in the
    /// energy norm, α = gᵀb / gᵀAg (one matrix–vector product): successive coupling
    /// iterations mostly change the amplitude of the wall motion, which this absorbs.
    /// `g` itself when gᵀAg is not positive (g = 0).
    fn scaled_guess(&self, mut g: Vec<f64>, b: &[f64]) -> Vec<f64> {
        let mut ag = vec![0.0; g.len()];
        self.a.matvec(&g, &mut ag);
        let gag = dot(&g, &ag);
        if gag > 0.0 && gag.is_finite() {
            let alpha = dot(&g, b) / gag;
            g.iter_mut().for_each(|v| *v *= alpha);
        }
        g
    }

    /// Solves for component `comp` of `d` at the free nodes, from `guess` (scaled by
    /// [`Self::scaled_guess`]) or zero.
    fn solve(
        &self,
        d: &mut [Vec3],
        wall: &[Vec3],
        guess: Option<&[Vec3]>,
        comp: usize,
        solver: &MotionSolver,
    ) -> Result<(usize, f64), MotionError> {
        let mut b = vec![0.0; self.free.len()];
        for &(r, w, k) in &self.wall_coupling {
            b[r] -= k * wall[w][comp];
        }
        let mut x: Vec<f64> = match guess {
            Some(g) => self.scaled_guess(self.free.iter().map(|&v| g[v][comp]).collect(), &b),
            None => vec![0.0; self.free.len()],
        };
        let out = pcg(
            &self.a,
            &self.amg,
            &b,
            &mut x,
            solver.tolerance,
            solver.max_iterations,
        );
        if !out.converged {
            return Err(MotionError::NotConverged {
                component: ['x', 'y', 'z'][comp],
                iterations: out.iterations,
                residual: out.relative_residual,
                tolerance: solver.tolerance,
            });
        }
        for (&v, xv) in self.free.iter().zip(x) {
            d[v][comp] = xv;
        }
        Ok((out.iterations, out.relative_residual))
    }
}

impl MeshMotion {
    /// Assembles the operator for `mesh` in its reference position and builds its
    /// multigrid preconditioners (default solver parameters).
    pub fn new(mesh: &FluidMesh, settings: &MotionSettings) -> Result<Self, MotionError> {
        Self::with_solver(mesh, settings, MotionSolver::default())
    }

    /// As [`MeshMotion::new`] with explicit solver parameters.
    pub fn with_solver(
        mesh: &FluidMesh,
        settings: &MotionSettings,
        solver: MotionSolver,
    ) -> Result<Self, MotionError> {
        let t = Instant::now();
        let role = node_roles(mesh, settings)?;
        let wall_nodes: Vec<usize> = (0..mesh.n_nodes()).filter(|&v| role[v] == WALL).collect();
        let gamma = diffusivity(mesh, settings, !wall_nodes.is_empty())?;
        let diffusivity_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let full = assemble(mesh, &gamma);
        let assembly_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let mut wall_index = vec![usize::MAX; mesh.n_nodes()];
        for (i, &v) in wall_nodes.iter().enumerate() {
            wall_index[v] = i;
        }
        let xz = ComponentSolver::new(&full, |v| role[v] >= SLIP, &wall_index, "x/z", &solver.amg)?;
        let y = ComponentSolver::new(&full, |v| role[v] == FREE, &wall_index, "y", &solver.amg)?;
        let stats = [xz.amg.stats(), y.amg.stats()];
        let setup = MotionSetup {
            sizes: stats[0].sizes.clone(),
            diffusivity_s,
            assembly_s,
            multigrid_s: t.elapsed().as_secs_f64(),
            unknowns: [xz.free.len(), y.free.len()],
            levels: stats.clone().map(|s| s.sizes.len()),
            operator_complexity: stats.map(|s| s.operator_complexity),
            bytes: xz.bytes() + y.bytes(),
        };
        Ok(Self {
            n_nodes: mesh.n_nodes(),
            wall_nodes,
            xz,
            y,
            solver,
            setup,
            last: Mutex::new(None),
        })
    }

    /// Node ids of the moving wall, in the order [`MeshMotion::solve`] expects.
    pub fn wall_nodes(&self) -> &[usize] {
        &self.wall_nodes
    }

    /// Set-up times and sizes.
    pub fn setup(&self) -> &MotionSetup {
        &self.setup
    }

    /// Iterations and residuals of the latest solve (none before the first).
    pub fn last_stats(&self) -> Option<MotionStats> {
        *self.last.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Node displacements of the whole mesh for the given wall displacements
    /// (CG from a zero guess).
    pub fn solve(&self, wall_displacement: &[Vec3]) -> Result<Vec<Vec3>, MotionError> {
        self.solve_from(wall_displacement, None).map(|(d, _)| d)
    }

    /// As [`MeshMotion::solve`], warm-started from `guess` (node displacements, e.g.
    /// those of the previous coupling iteration; CG starts from its energy-optimal
    /// multiple, per component); also returns what the solve did. The result
    /// differs from a cold start only within the CG tolerance.
    pub fn solve_from(
        &self,
        wall_displacement: &[Vec3],
        guess: Option<&[Vec3]>,
    ) -> Result<(Vec<Vec3>, MotionStats), MotionError> {
        let t = Instant::now();
        if wall_displacement.len() != self.wall_nodes.len() {
            return Err(MotionError::WallSize {
                got: wall_displacement.len(),
                expected: self.wall_nodes.len(),
            });
        }
        if let Some(g) = guess.filter(|g| g.len() != self.n_nodes) {
            return Err(MotionError::GuessSize {
                got: g.len(),
                expected: self.n_nodes,
            });
        }
        let mut d = vec![Vec3::zeros(); self.n_nodes];
        for (&v, &w) in self.wall_nodes.iter().zip(wall_displacement) {
            d[v] = w;
        }
        let mut stats = MotionStats::default();
        for comp in 0..3 {
            let system = if comp == 1 { &self.y } else { &self.xz };
            let (it, res) = system.solve(&mut d, wall_displacement, guess, comp, &self.solver)?;
            stats.iterations[comp] = it;
            stats.relative_residual[comp] = res;
        }
        stats.time_s = t.elapsed().as_secs_f64();
        *self.last.lock().unwrap_or_else(|e| e.into_inner()) = Some(stats);
        Ok((d, stats))
    }
}

/// Moves `mesh` to `reference + displacement` and recomputes its geometry;
/// an inverted cell is an error naming the cell and where it is.
pub fn displace(
    mesh: &mut FluidMesh,
    reference: &[Vec3],
    displacement: &[Vec3],
) -> Result<(), MeshError> {
    for ((p, r), d) in mesh.nodes.iter_mut().zip(reference).zip(displacement) {
        *p = r + d;
    }
    mesh.update_geometry()
}
