//! Global assembly: a node-adjacency sparsity pattern expanded to 3 DOFs per
//! node, stored as a full symmetric faer `SparseColMat` (both triangles; the
//! Cholesky reads the lower one). Element matrices are computed in parallel
//! (rayon, one contiguous element range and one value array per thread, summed
//! at the end: no write races, no atomics). The symbolic Cholesky (METIS ordering,
//! elimination tree, supernodes) is computed once per pattern and reused by
//! every numeric factorization; Dirichlet DOFs are imposed by zeroing their rows
//! and columns and keeping the diagonal, so every support shares the pattern.

use std::sync::{Arc, OnceLock};

use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};
use rayon::prelude::*;

use super::element::{element_matrices, ElementMatrices};
use super::factor::{SparseLlt, SymbolicFactor};
use super::material::Isotropic;
use super::ordering::nested_dissection;
use super::SolidError;
use crate::linalg::Preconditioner;
use crate::mesh::SolidMesh;

/// Stiffness and mass values of one thread's share of the elements.
type ValuePair = (Vec<f64>, Vec<f64>);

/// The DOF-level sparsity pattern of a mesh.
#[derive(Debug, Clone)]
pub struct Pattern {
    /// Sorted neighbours of each node (including itself): `nbr[nbr_ptr[i]..nbr_ptr[i+1]]`.
    nbr_ptr: Vec<usize>,
    nbr: Vec<usize>,
    symbolic: SymbolicSparseColMat<usize>,
}

impl Pattern {
    /// Builds the pattern of `mesh` (nodes coupled through a shared element).
    pub fn new(mesh: &SolidMesh) -> Self {
        let n = mesh.nodes.len();
        let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
        for el in &mesh.elements {
            for &a in el {
                adj[a].extend_from_slice(el);
            }
        }
        adj.par_iter_mut().for_each(|v| {
            v.sort_unstable();
            v.dedup();
        });
        let mut nbr_ptr = Vec::with_capacity(n + 1);
        nbr_ptr.push(0);
        let mut nbr = Vec::new();
        for (i, v) in adj.iter().enumerate() {
            if v.is_empty() {
                nbr.push(i); // an unused node keeps its diagonal
            }
            nbr.extend_from_slice(v);
            nbr_ptr.push(nbr.len());
        }
        let mut col_ptr = Vec::with_capacity(3 * n + 1);
        col_ptr.push(0usize);
        let mut row_idx = Vec::with_capacity(9 * nbr.len());
        for j in 0..n {
            let nb = &nbr[nbr_ptr[j]..nbr_ptr[j + 1]];
            for _ in 0..3 {
                for &i in nb {
                    row_idx.extend_from_slice(&[3 * i, 3 * i + 1, 3 * i + 2]);
                }
                col_ptr.push(row_idx.len());
            }
        }
        let symbolic = SymbolicSparseColMat::new_checked(3 * n, 3 * n, col_ptr, None, row_idx);
        Self {
            nbr_ptr,
            nbr,
            symbolic,
        }
    }

    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }

    /// Index into the value array of entry (3 i + ci, 3 j + cj).
    #[inline]
    pub fn index(&self, i: usize, ci: usize, j: usize, cj: usize) -> usize {
        let nb = &self.nbr[self.nbr_ptr[j]..self.nbr_ptr[j + 1]];
        let pos = nb.binary_search(&i).expect("node pair in the pattern");
        self.symbolic.col_ptr()[3 * j + cj] + 3 * pos + ci
    }

    pub fn symbolic(&self) -> &SymbolicSparseColMat<usize> {
        &self.symbolic
    }
}

/// The assembled model: mesh, material, pattern, stiffness and mass values.
#[derive(Debug)]
pub struct SolidModel<'m> {
    pub mesh: &'m SolidMesh,
    pub material: Isotropic,
    pub pattern: Pattern,
    /// K values in pattern order, N/m.
    pub k: Vec<f64>,
    /// M values in pattern order, kg.
    pub m: Vec<f64>,
    chol: OnceLock<Arc<SymbolicFactor>>,
}

impl<'m> SolidModel<'m> {
    /// Checks the mesh, builds the pattern and assembles K and M in parallel.
    pub fn assemble(mesh: &'m SolidMesh, material: Isotropic) -> Result<Self, SolidError> {
        mesh.check_jacobians()?;
        let pattern = Pattern::new(mesh);
        let nnz = pattern.nnz();
        let threads = rayon::current_num_threads().max(1);
        let ne = mesh.elements.len();
        let chunk = ne.div_ceil(threads).max(1);
        let ranges: Vec<(usize, usize)> = (0..ne)
            .step_by(chunk)
            .map(|s| (s, (s + chunk).min(ne)))
            .collect();
        let parts: Result<Vec<ValuePair>, SolidError> = ranges
            .par_iter()
            .map(|&(s, t)| {
                let mut kv = vec![0.0; nnz];
                let mut mv = vec![0.0; nnz];
                let mut em = ElementMatrices::default();
                for e in s..t {
                    let x = mesh.element_coords(e);
                    element_matrices(&x, &material, e, &mut em)?;
                    scatter(&pattern, &mesh.elements[e], &em, &mut kv, &mut mv);
                }
                Ok((kv, mv))
            })
            .collect();
        let mut parts = parts?.into_iter();
        let (mut k, mut m) = parts
            .next()
            .unwrap_or_else(|| (vec![0.0; nnz], vec![0.0; nnz]));
        for (kv, mv) in parts {
            k.par_iter_mut()
                .zip(kv.par_iter())
                .for_each(|(a, b)| *a += b);
            m.par_iter_mut()
                .zip(mv.par_iter())
                .for_each(|(a, b)| *a += b);
        }
        Ok(Self {
            mesh,
            material,
            pattern,
            k,
            m,
            chol: OnceLock::new(),
        })
    }

    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.pattern.dofs()
    }

    /// A sparse matrix view of values in pattern order.
    pub fn matrix<'a>(&'a self, values: &'a [f64]) -> SparseColMatRef<'a, usize, f64> {
        SparseColMatRef::new(self.pattern.symbolic.as_ref(), values)
    }

    /// An owned sparse matrix (e.g. K) of values in pattern order.
    pub fn to_sparse(&self, values: &[f64]) -> SparseColMat<usize, f64> {
        SparseColMat::new(self.pattern.symbolic.clone(), values.to_vec())
    }

    /// y = A x for a symmetric matrix with values in pattern order (parallel rows:
    /// column i of a symmetric matrix is its row i).
    pub fn matvec(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        let cp = self.pattern.symbolic.col_ptr();
        let ri = self.pattern.symbolic.row_idx();
        y.par_iter_mut().enumerate().for_each(|(i, yi)| {
            *yi = (cp[i]..cp[i + 1]).map(|p| values[p] * x[ri[p]]).sum();
        });
    }

    /// The normwise backward error of u as a solution of A u = b (values of A in
    /// pattern order), ‖A u − b‖ / (‖ |A| |u| ‖ + ‖b‖) (the Oettli–Prager bound in
    /// the 2-norm: Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed.,
    /// SIAM 2002, §7.1). Unlike ‖A u − b‖/‖b‖ it does not grow with the conditioning:
    /// the residual of a clamped–free rod is the rounding of K u ≫ b (D = 1 mm,
    /// L = 98 mm: 5·10⁻⁶ of ‖b‖ after an exact Cholesky solve).
    pub fn backward_error(&self, values: &[f64], u: &[f64], b: &[f64]) -> f64 {
        let cp = self.pattern.symbolic.col_ptr();
        let ri = self.pattern.symbolic.row_idx();
        let (r2, m2) = (0..u.len())
            .into_par_iter()
            .map(|i| {
                let (au, mag) = (cp[i]..cp[i + 1]).fold((0.0, 0.0), |(s, m), p| {
                    let t = values[p] * u[ri[p]];
                    (s + t, m + t.abs())
                });
                ((au - b[i]).powi(2), mag * mag)
            })
            .reduce(|| (0.0, 0.0), |x, y| (x.0 + y.0, x.1 + y.1));
        let scale = m2.sqrt() + b.iter().map(|v| v * v).sum::<f64>().sqrt();
        if scale == 0.0 {
            0.0
        } else {
            r2.sqrt() / scale
        }
    }

    /// Y = A X for a column-major block X of n-vectors, reading A once: X is
    /// transposed to rows so that each stored entry multiplies a contiguous row of
    /// the block (on the fine preset a 9-column product took ≈ 9 single ones).
    pub fn matvec_block(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        let n = self.dofs();
        let k = x.len() / n.max(1);
        if k <= 1 {
            return self.matvec(values, x, y);
        }
        let cp = self.pattern.symbolic.col_ptr();
        let ri = self.pattern.symbolic.row_idx();
        let mut xt = vec![0.0; n * k];
        xt.par_chunks_mut(k).enumerate().for_each(|(i, row)| {
            row.iter_mut()
                .enumerate()
                .for_each(|(j, v)| *v = x[j * n + i]);
        });
        let mut yt = vec![0.0; n * k];
        yt.par_chunks_mut(k).enumerate().for_each(|(i, acc)| {
            for p in cp[i]..cp[i + 1] {
                let (a, xr) = (values[p], &xt[ri[p] * k..(ri[p] + 1) * k]);
                acc.iter_mut().zip(xr).for_each(|(s, v)| *s += a * v);
            }
        });
        y.par_chunks_mut(n).enumerate().for_each(|(j, col)| {
            col.iter_mut()
                .enumerate()
                .for_each(|(i, v)| *v = yt[i * k + j]);
        });
    }

    /// Values with the rows and columns of `fixed` DOFs zeroed; their diagonal is
    /// kept (`keep_diagonal`, for stiffness) or zeroed (for mass).
    pub fn constrained(&self, values: &[f64], fixed: &[bool], keep_diagonal: bool) -> Vec<f64> {
        let cp = self.pattern.symbolic.col_ptr();
        let ri = self.pattern.symbolic.row_idx();
        let mut out = values.to_vec();
        for j in 0..self.dofs() {
            for p in cp[j]..cp[j + 1] {
                let i = ri[p];
                if fixed[i] || fixed[j] {
                    out[p] = if i == j && keep_diagonal {
                        values[p]
                    } else {
                        0.0
                    };
                }
            }
        }
        out
    }

    /// The symbolic Cholesky of the pattern (nested-dissection ordering, the two
    /// sides of its top-level cut, elimination trees, supernodes), computed on the
    /// first call and then reused.
    pub fn symbolic_cholesky(&self) -> Result<Arc<SymbolicFactor>, SolidError> {
        if let Some(s) = self.chol.get() {
            return Ok(s.clone());
        }
        // Nested dissection of the node graph (approximate minimum degree, faer's
        // default, filled 2-4x more on the medium and fine rod meshes).
        let dissection =
            nested_dissection(&self.pattern.nbr_ptr, &self.pattern.nbr, &self.mesh.nodes)?;
        let sym = SymbolicFactor::new(self.pattern.symbolic.as_ref(), &dissection)?;
        Ok(self.chol.get_or_init(|| Arc::new(sym)).clone())
    }

    /// Computes the symbolic factorization now (for timing it apart).
    pub fn prepare_symbolic(&self) -> Result<(), SolidError> {
        self.symbolic_cholesky().map(|_| ())
    }

    /// Numeric Cholesky L Lᵀ of a matrix with this pattern (values in pattern order).
    pub fn factor(&self, values: &[f64]) -> Result<Factor, SolidError> {
        self.symbolic_cholesky()?.factor(values)
    }

    /// The Cholesky factor in single precision of S A S, S = diag(A)^(−1/2), for a
    /// matrix A with this pattern (values in pattern order): half the memory of
    /// [`Self::factor`]'s L, a preconditioner for conjugate gradients in double
    /// precision ([`SingleFactor`]). The unit-diagonal scaling removes the spread of
    /// the diagonal (vertex against mid-side nodes of the quadratic tetrahedra)
    /// from what single precision has to resolve.
    pub fn factor_single(&self, values: &[f64]) -> Result<SingleFactor, SolidError> {
        let symbolic = self.symbolic_cholesky()?;
        let cp = self.pattern.symbolic.col_ptr();
        let ri = self.pattern.symbolic.row_idx();
        let scale = (0..self.dofs())
            .map(|j| {
                let d = (cp[j]..cp[j + 1])
                    .find(|&p| ri[p] == j)
                    .map_or(0.0, |p| values[p]);
                if d > 0.0 {
                    Ok(1.0 / d.sqrt())
                } else {
                    Err(SolidError::NotPositiveDefinite(format!(
                        "diagonal entry {j} of the stiffness is not positive"
                    )))
                }
            })
            .collect::<Result<Vec<f64>, _>>()?;
        let scaled: Vec<f32> = (0..self.dofs())
            .into_par_iter()
            .flat_map_iter(|j| {
                let scale = &scale;
                (cp[j]..cp[j + 1]).map(move |p| (scale[ri[p]] * values[p] * scale[j]) as f32)
            })
            .collect();
        // The double-precision factor of the same matrix exists (the diagonal is
        // positive, and `direct` is what to try): a non-positive pivot here is the
        // rounding of single precision, first met on a 0.1 mm × 98 mm clamped–free
        // wire, which `direct` solves.
        let factor = symbolic.factor(&scaled).map_err(|e| {
            let SolidError::NotPositiveDefinite(pivot) = e else {
                return e;
            };
            SolidError::Sparse(format!(
                "the single-precision factorisation of the stiffness broke down ({pivot}): \
                 the stiffness is too ill-conditioned for single precision (a very slender \
                 rod?); use `[solid] solver = \"direct\"`"
            ))
        })?;
        Ok(SingleFactor { factor, scale })
    }
}

/// The double-precision factor of [`SolidModel::factor`].
pub type Factor = SparseLlt<f64>;

/// The single-precision Cholesky factor of S A S ([`SolidModel::factor_single`]):
/// applies z = S (L Lᵀ)⁻¹ S r ≈ A⁻¹ r, the rounding of single precision (≈ 6·10⁻⁸
/// relative, amplified by the condition number) left to the conjugate gradients
/// it preconditions.
#[derive(Debug, Clone)]
pub struct SingleFactor {
    factor: SparseLlt<f32>,
    scale: Vec<f64>,
}

impl SingleFactor {
    /// Number of stored values of L.
    pub fn nnz(&self) -> usize {
        self.factor.nnz()
    }

    /// x ← S (L Lᵀ)⁻¹ S x for a column-major block x, in one triangular solve (the
    /// factor read once for all columns).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = self.scale.len();
        let mut y: Vec<f32> = x
            .iter()
            .enumerate()
            .map(|(i, v)| (v * self.scale[i % n]) as f32)
            .collect();
        self.factor.solve_in_place(&mut y);
        for (i, (x, y)) in x.iter_mut().zip(&y).enumerate() {
            *x = f64::from(*y) * self.scale[i % n];
        }
    }
}

impl Preconditioner for SingleFactor {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        self.apply_block(r.len(), r, z);
    }

    /// The whole block in one triangular solve.
    fn apply_block(&self, _n: usize, r: &[f64], z: &mut [f64]) {
        z.copy_from_slice(r);
        self.solve_in_place(z);
    }
}

fn scatter(p: &Pattern, el: &[usize; 10], em: &ElementMatrices, kv: &mut [f64], mv: &mut [f64]) {
    for b in 0..10 {
        for a in 0..10 {
            for cj in 0..3 {
                let base = p.index(el[a], 0, el[b], cj);
                for ci in 0..3 {
                    kv[base + ci] += em.k[3 * a + ci][3 * b + cj];
                }
                mv[base + cj] += em.m[a][b];
            }
        }
    }
}
