//! Supports and the static solve.
//!
//! * Clamped ends: every DOF of the node sets `small_end` / `large_end` fixed.
//! * Inertia relief (as ANSYS IRLF): the free–free body under a load balanced by
//!   its rigid-body accelerations. With the six rigid-body modes R (translations,
//!   rotations about the centre of mass) and the mass matrix M,
//!   a = (RᵀMR)⁻¹ Rᵀ f, then K u = f − M R a is solved with a minimal 3-2-1
//!   support (six DOFs on three nodes: statically determinate, so its reactions
//!   vanish for the self-equilibrated load), and the rigid motion is removed,
//!   u ← u − R (RᵀMR)⁻¹ Rᵀ M u. The result does not depend on which nodes carry the
//!   3-2-1 support.

use nalgebra::{Matrix6, SymmetricEigen, Vector6};
use serde::{Deserialize, Serialize};

use super::assembly::SolidModel;
use super::solver::KcSolver;
use super::SolidError;
use crate::mesh::SolidMesh;
use crate::Vec3;

/// The support of the rod in the solid model (`[solid] support`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolidSupport {
    /// All DOFs of `small_end` and `large_end` fixed.
    ClampedClamped,
    /// Free at x = 0, `large_end` clamped.
    FreeClamped,
    /// `small_end` clamped, free at x = L.
    ClampedFree,
    /// Free–free with inertia relief.
    #[default]
    InertiaRelief,
}

impl SolidSupport {
    pub const ALL: [SolidSupport; 4] = [
        SolidSupport::ClampedClamped,
        SolidSupport::FreeClamped,
        SolidSupport::ClampedFree,
        SolidSupport::InertiaRelief,
    ];

    /// The name used in case files and outputs.
    pub fn name(self) -> &'static str {
        match self {
            SolidSupport::ClampedClamped => "clamped-clamped",
            SolidSupport::FreeClamped => "free-clamped",
            SolidSupport::ClampedFree => "clamped-free",
            SolidSupport::InertiaRelief => "inertia-relief",
        }
    }

    /// The clamped node sets of this support.
    pub fn clamped_sets(self) -> &'static [&'static str] {
        match self {
            SolidSupport::ClampedClamped => &["small_end", "large_end"],
            SolidSupport::FreeClamped => &["large_end"],
            SolidSupport::ClampedFree => &["small_end"],
            SolidSupport::InertiaRelief => &[],
        }
    }
}

impl std::fmt::Display for SolidSupport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The six rigid-body modes about `centre`: translations x, y, z, then rotations
/// ωₖ eₖ × (x − c) about x, y, z (units: m/m and m/rad).
pub fn rigid_modes(mesh: &SolidMesh, centre: Vec3) -> [Vec<f64>; 6] {
    std::array::from_fn(|k| {
        let mut v = vec![0.0; mesh.dofs()];
        for (i, p) in mesh.nodes.iter().enumerate() {
            let d = if k < 3 {
                Vec3::ith(k, 1.0)
            } else {
                Vec3::ith(k - 3, 1.0).cross(&(p - centre))
            };
            v[3 * i..3 * i + 3].copy_from_slice(d.as_slice());
        }
        v
    })
}

/// A minimal statically determinate 3-2-1 support: node A fixes x, y, z, node B two
/// DOFs, node C one DOF.
#[derive(Debug, Clone, PartialEq)]
pub struct Support321 {
    pub nodes: [usize; 3],
    /// The six fixed global DOFs.
    pub dofs: [usize; 6],
}

impl Support321 {
    /// A 3-2-1 support on the given nodes; the DOFs of B and C are chosen to make
    /// the 6 × 6 restriction of R best conditioned. Fails if the nodes are collinear.
    pub fn on_nodes(mesh: &SolidMesh, nodes: [usize; 3]) -> Result<Self, SolidError> {
        let [a, b, c] = nodes;
        let n = mesh.nodes.len();
        if nodes.iter().any(|&i| i >= n) || a == b || b == c || a == c {
            return Err(SolidError::UnderConstrained {
                free: 6,
                detail: format!("3-2-1 support nodes {nodes:?} must be three distinct mesh nodes"),
            });
        }
        let centre = mesh.nodes[a];
        let mut best: Option<([usize; 6], f64)> = None;
        for skip_b in 0..3 {
            for cc in 0..3 {
                let bd: Vec<usize> = (0..3).filter(|&d| d != skip_b).collect();
                let dofs = [
                    3 * a,
                    3 * a + 1,
                    3 * a + 2,
                    3 * b + bd[0],
                    3 * b + bd[1],
                    3 * c + cc,
                ];
                let q = restraint_quality(mesh, centre, &dofs);
                if best.is_none_or(|(_, bq)| q > bq) {
                    best = Some((dofs, q));
                }
            }
        }
        let (dofs, q) = best.expect("nine candidates");
        if q < 1e-8 {
            return Err(SolidError::UnderConstrained {
                free: 1,
                detail: format!("3-2-1 support nodes {nodes:?} are (nearly) collinear"),
            });
        }
        Ok(Self { nodes, dofs })
    }

    /// The default choice: A nearest the centroid of `small_end`, B nearest that of
    /// `large_end` (extreme-x nodes if the sets are missing), C the node farthest
    /// from the line AB.
    pub fn automatic(mesh: &SolidMesh) -> Result<Self, SolidError> {
        let all: Vec<usize> = (0..mesh.nodes.len()).collect();
        let pick = |set: &str, lowest: bool| -> usize {
            let ids = mesh.node_set(set).filter(|s| !s.is_empty());
            let ids = match ids {
                Some(s) => s,
                None => {
                    let cmp =
                        |i: &&usize, j: &&usize| mesh.nodes[**i].x.total_cmp(&mesh.nodes[**j].x);
                    let ext = if lowest {
                        all.iter().min_by(cmp)
                    } else {
                        all.iter().max_by(cmp)
                    };
                    return ext.copied().unwrap_or(0);
                }
            };
            let c = ids.iter().map(|&i| mesh.nodes[i]).sum::<Vec3>() / ids.len() as f64;
            *ids.iter()
                .min_by(|&&i, &&j| {
                    (mesh.nodes[i] - c)
                        .norm()
                        .total_cmp(&(mesh.nodes[j] - c).norm())
                })
                .expect("non-empty set")
        };
        let a = pick("small_end", true);
        let b = pick("large_end", false);
        let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
        let axis = (pb - pa).normalize();
        let c = (0..mesh.nodes.len())
            .max_by(|&i, &j| {
                let di = (mesh.nodes[i] - pa).cross(&axis).norm();
                let dj = (mesh.nodes[j] - pa).cross(&axis).norm();
                di.total_cmp(&dj)
            })
            .unwrap_or(0);
        Self::on_nodes(mesh, [a, b, c])
    }
}

/// Length scale making rotations comparable with translations (bounding-box diagonal).
fn length_scale(mesh: &SolidMesh) -> f64 {
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for p in &mesh.nodes {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm().max(f64::MIN_POSITIVE)
}

/// Eigenvalues (ascending) of the Gram matrix Σ_d r_d r_dᵀ of the rigid modes at
/// the fixed DOFs, with rotations scaled by the body size: a zero eigenvalue is a
/// rigid motion the support leaves free.
fn restraint_spectrum(mesh: &SolidMesh, centre: Vec3, dofs: &[usize]) -> Vector6<f64> {
    let ell = length_scale(mesh);
    let mut g = Matrix6::zeros();
    for &d in dofs {
        let (i, c) = (d / 3, d % 3);
        let rel = (mesh.nodes[i] - centre) / ell;
        let mut row = Vector6::zeros();
        row[c] = 1.0;
        for k in 0..3 {
            row[3 + k] = Vec3::ith(k, 1.0).cross(&rel)[c];
        }
        g += row * row.transpose();
    }
    let mut ev = SymmetricEigen::new(g).eigenvalues;
    ev.as_mut_slice().sort_by(f64::total_cmp);
    ev
}

fn restraint_quality(mesh: &SolidMesh, centre: Vec3, dofs: &[usize]) -> f64 {
    let ev = restraint_spectrum(mesh, centre, dofs);
    ev[0] / ev[5].max(f64::MIN_POSITIVE)
}

/// How the rod is held in a static solve.
#[derive(Debug, Clone, PartialEq)]
pub enum Constraint {
    /// Prescribed displacements (zero for clamps) on `dofs`.
    Fixed { dofs: Vec<usize>, values: Vec<f64> },
    /// Free–free under inertia relief with a 3-2-1 support.
    InertiaRelief(Support321),
}

impl Constraint {
    /// The constraint of a named support on `mesh` (node sets by name; a missing
    /// set is an error naming it).
    pub fn for_support(mesh: &SolidMesh, support: SolidSupport) -> Result<Self, SolidError> {
        if support == SolidSupport::InertiaRelief {
            return Ok(Constraint::InertiaRelief(Support321::automatic(mesh)?));
        }
        let mut dofs = Vec::new();
        for &name in support.clamped_sets() {
            let set = mesh.node_set(name).ok_or_else(|| SolidError::MissingSet {
                name: name.into(),
                support: support.name().into(),
                available: mesh
                    .node_sets
                    .keys()
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
            dofs.extend(set.iter().flat_map(|&n| [3 * n, 3 * n + 1, 3 * n + 2]));
        }
        dofs.sort_unstable();
        dofs.dedup();
        let values = vec![0.0; dofs.len()];
        Ok(Constraint::Fixed { dofs, values })
    }

    /// The fixed DOFs.
    pub fn dofs(&self) -> &[usize] {
        match self {
            Constraint::Fixed { dofs, .. } => dofs,
            Constraint::InertiaRelief(s) => &s.dofs,
        }
    }

    /// Mask of fixed DOFs.
    pub fn mask(&self, n: usize) -> Vec<bool> {
        let mut m = vec![false; n];
        for &d in self.dofs() {
            m[d] = true;
        }
        m
    }
}

/// Rigid-body accelerations of the inertia-relief solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidAcceleration {
    /// Acceleration of the centre of mass, m/s².
    pub linear: Vec3,
    /// Angular acceleration, rad/s².
    pub angular: Vec3,
}

/// Result of a static solve.
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// Displacement, m (3 per node).
    pub u: Vec<f64>,
    /// Nodal reactions K u − f_eff at the constrained DOFs (zero elsewhere), N.
    pub reactions: Vec<f64>,
    /// Resultant force and moment (about the centre of mass) of the applied load.
    pub applied_force: Vec3,
    pub applied_moment: Vec3,
    /// Resultant force and moment of the reactions.
    pub reaction_force: Vec3,
    pub reaction_moment: Vec3,
    /// Inertia relief only: a and the resultant Rᵀ M R a of the inertial load.
    pub rigid_acceleration: Option<RigidAcceleration>,
    pub inertial_resultant: Option<[f64; 6]>,
    /// ½ uᵀ K u, J.
    pub strain_energy: f64,
    /// Normwise backward error of the constrained solve,
    /// ‖K_c u − b‖ / (‖ |K_c| |u| ‖ + ‖b‖) (at most 10⁻⁸ is accepted).
    pub backward_error: f64,
}

impl SolidModel<'_> {
    /// Centre of mass c = ∫ρx dV / ∫ρ dV from the consistent mass matrix, m.
    pub fn centre_of_mass(&self) -> Vec3 {
        let ones = rigid_modes(self.mesh, Vec3::zeros());
        let mut m1 = vec![0.0; self.dofs()];
        self.matvec(&self.m, &ones[0], &mut m1);
        let (mut mass, mut first) = (0.0, Vec3::zeros());
        for (i, p) in self.mesh.nodes.iter().enumerate() {
            mass += m1[3 * i];
            first += p * m1[3 * i];
        }
        first / mass
    }

    /// Total mass ∫ρ dV, kg.
    pub fn total_mass(&self) -> f64 {
        let ones = rigid_modes(self.mesh, Vec3::zeros());
        let mut m1 = vec![0.0; self.dofs()];
        self.matvec(&self.m, &ones[0], &mut m1);
        m1.iter().step_by(3).sum()
    }

    /// Rigid modes about the centre of mass, M R, and RᵀMR.
    pub fn rigid_body(&self) -> ([Vec<f64>; 6], [Vec<f64>; 6], Matrix6<f64>) {
        let r = rigid_modes(self.mesh, self.centre_of_mass());
        let mr: [Vec<f64>; 6] = std::array::from_fn(|k| {
            let mut y = vec![0.0; self.dofs()];
            self.matvec(&self.m, &r[k], &mut y);
            y
        });
        let rmr = Matrix6::from_fn(|i, j| dot(&r[i], &mr[j]));
        (r, mr, rmr)
    }

    /// The stiffness values with `c`'s DOFs constrained (same pattern as K).
    pub fn constrained_stiffness(&self, c: &Constraint) -> Result<Vec<f64>, SolidError> {
        let (comp, count) = components(self.mesh);
        if let Some(n) = comp.iter().position(|&k| k == usize::MAX) {
            return Err(SolidError::UnderConstrained {
                free: 6,
                detail: format!("node {n} belongs to no element"),
            });
        }
        match c {
            Constraint::InertiaRelief(_) if count > 1 => {
                return Err(SolidError::UnderConstrained {
                    free: 6 * (count - 1),
                    detail: format!(
                        "the mesh has {count} disconnected parts; inertia relief needs one body"
                    ),
                });
            }
            Constraint::InertiaRelief(_) => {}
            Constraint::Fixed { dofs, .. } => {
                for part in 0..count {
                    let mine: Vec<usize> = dofs
                        .iter()
                        .copied()
                        .filter(|&d| comp[d / 3] == part)
                        .collect();
                    let spec = restraint_spectrum(self.mesh, self.centre_of_mass(), &mine);
                    let free = if mine.is_empty() {
                        6
                    } else {
                        spec.iter().filter(|&&e| e <= 1e-10 * spec[5]).count()
                    };
                    if free > 0 {
                        let what = if count > 1 {
                            format!("part {part} of {count} of the mesh: ")
                        } else {
                            String::new()
                        };
                        return Err(SolidError::UnderConstrained {
                            free,
                            detail: format!(
                                "{what}{} fixed DOFs; clamp end sets with at least three non-collinear \
                                 nodes, or use support = \"inertia-relief\" for a free body",
                                mine.len()
                            ),
                        });
                    }
                }
            }
        }
        Ok(self.constrained(&self.k, &c.mask(self.dofs()), true))
    }

    /// Constrains, factors and solves in one call (see [`Self::solve_static`]).
    pub fn solve(&self, c: &Constraint, f: &[f64]) -> Result<StaticSolution, SolidError> {
        let kc = self.constrained_stiffness(c)?;
        let factor = self.factor(&kc)?;
        self.solve_static(c, &kc, &factor, f)
    }

    /// Solves K u = f under `c`, with `solver` a solver (the Cholesky factor or the
    /// AMG-preconditioned CG) of [`Self::constrained_stiffness`]`(c)` and `kc` those
    /// values.
    pub fn solve_static(
        &self,
        c: &Constraint,
        kc: &[f64],
        solver: &dyn KcSolver,
        f: &[f64],
    ) -> Result<StaticSolution, SolidError> {
        let n = self.dofs();
        if f.len() != n || f.iter().any(|v| !v.is_finite()) {
            return Err(SolidError::Load(format!(
                "load vector must hold {n} finite values (got {})",
                f.len()
            )));
        }
        let (r, mr, rmr) = self.rigid_body();
        let resultant = |v: &[f64]| -> [f64; 6] { std::array::from_fn(|k| dot(&r[k], v)) };
        let applied = resultant(f);
        let mut f_eff = f.to_vec();
        let mut prescribed = vec![0.0; n];
        let (mut accel, mut inertial) = (None, None);
        match c {
            Constraint::Fixed { dofs, values } => {
                for (&d, &v) in dofs.iter().zip(values) {
                    prescribed[d] = v;
                }
            }
            Constraint::InertiaRelief(_) => {
                let chol = rmr.cholesky().ok_or_else(|| {
                    SolidError::NotPositiveDefinite("rigid-body mass RᵀMR".into())
                })?;
                let a = chol.solve(&Vector6::from_column_slice(&applied));
                for k in 0..6 {
                    for (fe, m) in f_eff.iter_mut().zip(&mr[k]) {
                        *fe -= a[k] * m;
                    }
                }
                let ma = rmr * a;
                accel = Some(RigidAcceleration {
                    linear: Vec3::new(a[0], a[1], a[2]),
                    angular: Vec3::new(a[3], a[4], a[5]),
                });
                inertial = Some(std::array::from_fn(|k| ma[k]));
            }
        }
        // Right-hand side of the constrained system: b = f − K ū on free DOFs, K_dd ū_d on fixed.
        let mut kubar = vec![0.0; n];
        self.matvec(&self.k, &prescribed, &mut kubar);
        let mask = c.mask(n);
        let mut b: Vec<f64> = (0..n).map(|i| f_eff[i] - kubar[i]).collect();
        let diag = diagonal(self, kc);
        for &d in c.dofs() {
            b[d] = diag[d] * prescribed[d];
        }
        let mut u = b.clone();
        solver.solve(&mut u)?;
        let eta = self.backward_error(kc, &u, &b);
        if eta.is_nan() || eta > MAX_BACKWARD_ERROR {
            return Err(SolidError::Sparse(format!(
                "the static solve is inaccurate: normwise backward error {eta:.1e} (at most \
                 {MAX_BACKWARD_ERROR:.0e}); the stiffness is too ill-conditioned for the solver \
                 (very slender or stretched elements: refine the solid mesh along the axis, or \
                 use `[solid] solver = \"direct\"`)"
            )));
        }
        let mut ku = vec![0.0; n];
        self.matvec(&self.k, &u, &mut ku);
        let mut reactions = vec![0.0; n];
        for i in (0..n).filter(|&i| mask[i]) {
            reactions[i] = ku[i] - f_eff[i];
        }
        let react = resultant(&reactions);
        if matches!(c, Constraint::InertiaRelief(_)) {
            let rmu = Vector6::from_fn(|k, _| dot(&mr[k], &u));
            let coef = rmr.cholesky().expect("checked above").solve(&rmu);
            for k in 0..6 {
                for (ui, rk) in u.iter_mut().zip(&r[k]) {
                    *ui -= coef[k] * rk;
                }
            }
            self.matvec(&self.k, &u, &mut ku);
        }
        let strain_energy = 0.5 * dot(&u, &ku);
        let v3 = |s: &[f64; 6], o: usize| Vec3::new(s[o], s[o + 1], s[o + 2]);
        Ok(StaticSolution {
            u,
            reactions,
            applied_force: v3(&applied, 0),
            applied_moment: v3(&applied, 3),
            reaction_force: v3(&react, 0),
            reaction_moment: v3(&react, 3),
            rigid_acceleration: accel,
            inertial_resultant: inertial,
            strain_energy,
            backward_error: eta,
        })
    }
}

/// Largest normwise backward error of a static solve that is accepted. A backward-
/// stable Cholesky solve gives ≈ 10⁻¹⁵, CG to 10⁻¹⁰ of ‖b‖ at most 10⁻¹⁰.
const MAX_BACKWARD_ERROR: f64 = 1e-8;

/// Connected parts of the mesh: the part of each node (`usize::MAX` for a node in
/// no element) and the number of parts (union–find over element connectivity).
fn components(mesh: &SolidMesh) -> (Vec<usize>, usize) {
    let n = mesh.nodes.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let mut used = vec![false; n];
    for el in &mesh.elements {
        let r0 = root(&mut parent, el[0]);
        for &a in el {
            used[a] = true;
            let ra = root(&mut parent, a);
            parent[ra] = r0;
        }
    }
    let mut id = vec![usize::MAX; n];
    let mut label = std::collections::HashMap::new();
    for i in 0..n {
        if used[i] {
            let r = root(&mut parent, i);
            let next = label.len();
            id[i] = *label.entry(r).or_insert(next);
        }
    }
    (id, label.len())
}

fn diagonal(model: &SolidModel<'_>, values: &[f64]) -> Vec<f64> {
    let s = model.pattern.symbolic();
    let (cp, ri) = (s.col_ptr(), s.row_idx());
    (0..model.dofs())
        .map(|j| {
            (cp[j]..cp[j + 1])
                .find(|&p| ri[p] == j)
                .map_or(0.0, |p| values[p])
        })
        .collect()
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
