//! Fill-reducing ordering of the stiffness matrix: nested dissection of the node
//! graph, each node's three DOFs kept together (George, SIAM J. Numer. Anal. 10,
//! 1973, doi:10.1137/0710032). On a 3-D mesh the separators give a Cholesky factor
//! with O(n^{4/3}) entries against the much faster growth of minimum degree once the
//! section is refined.
//!
//! At every level the smaller of two balanced vertex separators is taken: the
//! nodes on one side of the median plane across the longest axis of the piece
//! (for a rod, a cross-section: exact for a mesh built in axial layers), or the
//! multilevel separator of METIS (Karypis & Kumar, SIAM J. Sci. Comput. 20, 1998,
//! doi:10.1137/S1064827595287997). A piece whose METIS separator is the smaller,
//! or which is small, is ordered by METIS nested dissection (`METIS_NodeND`). On
//! the fine rod preset METIS alone cuts the whole rod with a 2 629-node separator
//! where a cross-section has 1 201 nodes; the plane cuts lowered the factorization
//! work by 13 % and nnz(L) by 5 % (docs/scaling.md). The top level is always cut
//! (unless the mesh is small), and its two sides are reported ([`Dissection`]) so
//! that they can be factorised independently ([`super::factor`]).

use metis_sys as metis;

use super::SolidError;
use crate::Vec3;

/// Pieces with fewer nodes go to `METIS_NodeND` without a plane trial.
const MIN_PLANE_PIECE: usize = 2000;

/// A node graph in METIS's 0-based CSR form (no self loops).
struct Graph {
    xadj: Vec<metis::idx_t>,
    adjncy: Vec<metis::idx_t>,
}

impl Graph {
    /// The subgraph induced by `nodes` of the adjacency `nbr[nbr_ptr[i]..nbr_ptr[i + 1]]`
    /// (`local` maps a global node to its index in `nodes`, usize::MAX outside).
    fn induced(
        nbr_ptr: &[usize],
        nbr: &[usize],
        nodes: &[usize],
        local: &[usize],
    ) -> Result<Self, SolidError> {
        let too_big = || {
            SolidError::Sparse(format!(
                "{} nodes exceed METIS's 32-bit indices",
                nodes.len()
            ))
        };
        let mut xadj = Vec::with_capacity(nodes.len() + 1);
        let mut adjncy = Vec::new();
        xadj.push(0);
        for (l, &g) in nodes.iter().enumerate() {
            for &j in &nbr[nbr_ptr[g]..nbr_ptr[g + 1]] {
                let lj = local[j];
                if lj != usize::MAX && lj != l {
                    adjncy.push(metis::idx_t::try_from(lj).map_err(|_| too_big())?);
                }
            }
            xadj.push(metis::idx_t::try_from(adjncy.len()).map_err(|_| too_big())?);
        }
        Ok(Self { xadj, adjncy })
    }

    fn nodes(&self) -> usize {
        self.xadj.len() - 1
    }

    /// METIS options with 0-based numbering.
    fn options() -> [metis::idx_t; metis::METIS_NOPTIONS as usize] {
        let mut options = [0 as metis::idx_t; metis::METIS_NOPTIONS as usize];
        // SAFETY: `options` has the METIS_NOPTIONS entries the call writes.
        unsafe { metis::METIS_SetDefaultOptions(options.as_mut_ptr()) };
        options[metis::moptions_et_METIS_OPTION_NUMBERING as usize] = 0;
        options
    }

    /// METIS's balanced vertex separator: per local node 0 or 1 (its side) or 2
    /// (the separator).
    fn metis_separator(&mut self) -> Result<Vec<metis::idx_t>, SolidError> {
        let mut nvtxs = self.nodes() as metis::idx_t;
        let mut part = vec![0 as metis::idx_t; self.nodes()];
        let mut sepsize: metis::idx_t = 0;
        let mut options = Self::options();
        // SAFETY: the arrays have the lengths METIS reads and writes (nvtxs + 1,
        // xadj[nvtxs], METIS_NOPTIONS, nvtxs) and outlive the call.
        let status = unsafe {
            metis::METIS_ComputeVertexSeparator(
                &mut nvtxs,
                self.xadj.as_mut_ptr(),
                self.adjncy.as_mut_ptr(),
                std::ptr::null_mut(),
                options.as_mut_ptr(),
                &mut sepsize,
                part.as_mut_ptr(),
            )
        };
        check(status, "vertex separator")?;
        Ok(part)
    }

    /// METIS nested dissection: the local node indices in elimination order.
    fn metis_order(&mut self) -> Result<Vec<usize>, SolidError> {
        let mut nvtxs = self.nodes() as metis::idx_t;
        let mut perm = vec![0 as metis::idx_t; self.nodes()];
        let mut iperm = vec![0 as metis::idx_t; self.nodes()];
        let mut options = Self::options();
        // SAFETY: the arrays have the lengths METIS_NodeND reads and writes (nvtxs + 1,
        // xadj[nvtxs], METIS_NOPTIONS, nvtxs, nvtxs) and outlive the call.
        let status = unsafe {
            metis::METIS_NodeND(
                &mut nvtxs,
                self.xadj.as_mut_ptr(),
                self.adjncy.as_mut_ptr(),
                std::ptr::null_mut(),
                options.as_mut_ptr(),
                perm.as_mut_ptr(),
                iperm.as_mut_ptr(),
            )
        };
        check(status, "nested dissection")?;
        // perm[new] = old node.
        Ok(perm.iter().map(|&p| p as usize).collect())
    }
}

fn check(status: std::os::raw::c_int, what: &str) -> Result<(), SolidError> {
    if status == metis::rstatus_et_METIS_OK {
        Ok(())
    } else {
        Err(SolidError::Sparse(format!(
            "METIS {what} failed (status {status})"
        )))
    }
}

/// A cut of a piece: the two sides and the separator between them.
struct Cut {
    left: Vec<usize>,
    right: Vec<usize>,
    separator: Vec<usize>,
}

/// The cut at the median of the longest axis of `nodes`' bounding box: of the
/// nodes with a neighbour across the plane, the smaller side is the separator.
/// None when a side would be empty.
fn plane_cut(
    nbr_ptr: &[usize],
    nbr: &[usize],
    coords: &[Vec3],
    nodes: &[usize],
    side: &mut [u8],
) -> Option<Cut> {
    let (lo, hi) = nodes.iter().fold(
        (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), &i| (lo.inf(&coords[i]), hi.sup(&coords[i])),
    );
    let axis = (hi - lo).imax();
    let mut xs: Vec<f64> = nodes.iter().map(|&i| coords[i][axis]).collect();
    let mid = xs.len() / 2;
    let median = *xs.select_nth_unstable_by(mid, f64::total_cmp).1;
    for &i in nodes {
        side[i] = if coords[i][axis] <= median { 1 } else { 2 };
    }
    let touches = |i: usize, other: u8| {
        nbr[nbr_ptr[i]..nbr_ptr[i + 1]]
            .iter()
            .any(|&j| side[j] == other)
    };
    let border = |s: u8| -> Vec<usize> {
        nodes
            .iter()
            .copied()
            .filter(|&i| side[i] == s && touches(i, 3 - s))
            .collect()
    };
    let (bl, br) = (border(1), border(2));
    let (separator, cut_side) = if bl.len() <= br.len() {
        (bl, 1)
    } else {
        (br, 2)
    };
    let keep = |s: u8| -> Vec<usize> {
        nodes
            .iter()
            .copied()
            .filter(|&i| side[i] == s && !(s == cut_side && touches(i, 3 - s)))
            .collect()
    };
    let (left, right) = (keep(1), keep(2));
    for &i in nodes {
        side[i] = 0;
    }
    (!left.is_empty() && !right.is_empty()).then_some(Cut {
        left,
        right,
        separator,
    })
}

impl Cut {
    /// The cut of METIS's vertex separator `part` of the piece `nodes`; None when
    /// a side is empty.
    fn from_metis(nodes: &[usize], part: &[metis::idx_t]) -> Option<Self> {
        let side = |s: metis::idx_t| -> Vec<usize> {
            nodes
                .iter()
                .zip(part)
                .filter(|&(_, &p)| p == s)
                .map(|(&g, _)| g)
                .collect()
        };
        let (left, right, separator) = (side(0), side(1), side(2));
        (!left.is_empty() && !right.is_empty()).then_some(Self {
            left,
            right,
            separator,
        })
    }
}

/// The node-adjacency graph of the mesh and the scratch of the recursion.
struct Dissector<'a> {
    nbr_ptr: &'a [usize],
    nbr: &'a [usize],
    coords: &'a [Vec3],
    /// Local index of a global node in the current piece (usize::MAX outside).
    local: Vec<usize>,
    /// Side of a node in a plane trial (0 outside).
    side: Vec<u8>,
}

impl Dissector<'_> {
    fn graph(&mut self, nodes: &[usize]) -> Result<Graph, SolidError> {
        for (l, &g) in nodes.iter().enumerate() {
            self.local[g] = l;
        }
        let graph = Graph::induced(self.nbr_ptr, self.nbr, nodes, &self.local);
        for &g in nodes {
            self.local[g] = usize::MAX;
        }
        graph
    }

    /// The smaller of the median-plane cut and METIS's vertex separator of the
    /// piece `nodes` (its induced `graph`), and whether it is the plane's; None for
    /// a piece below [`MIN_PLANE_PIECE`] nodes or one neither can cut.
    fn cut(
        &mut self,
        nodes: &[usize],
        graph: &mut Graph,
    ) -> Result<Option<(Cut, bool)>, SolidError> {
        if nodes.len() < MIN_PLANE_PIECE {
            return Ok(None);
        }
        let metis = Cut::from_metis(nodes, &graph.metis_separator()?);
        let plane = plane_cut(self.nbr_ptr, self.nbr, self.coords, nodes, &mut self.side);
        Ok(match (plane, metis) {
            (Some(p), Some(m)) if m.separator.len() <= p.separator.len() => Some((m, false)),
            (Some(p), _) => Some((p, true)),
            (None, m) => m.map(|m| (m, false)),
        })
    }

    /// Appends the elimination order of the piece `nodes` to `order` (the
    /// separator last, after both sides): plane cuts while a plane is the smaller
    /// separator, then `METIS_NodeND`.
    fn dissect(&mut self, nodes: Vec<usize>, order: &mut Vec<usize>) -> Result<(), SolidError> {
        let mut graph = self.graph(&nodes)?;
        if let Some((cut, true)) = self.cut(&nodes, &mut graph)? {
            drop(graph);
            self.dissect(cut.left, order)?;
            self.dissect(cut.right, order)?;
            order.extend(cut.separator);
            return Ok(());
        }
        order.extend(graph.metis_order()?.into_iter().map(|l| nodes[l]));
        Ok(())
    }
}

/// A fill-reducing DOF permutation and the block structure of its top level.
#[derive(Debug, Clone)]
pub struct Dissection {
    /// New → old DOF.
    pub fwd: Vec<usize>,
    /// Old → new DOF.
    pub inv: Vec<usize>,
    /// DOF counts of the independent leading blocks: the two sides of the top-level
    /// cut, or the whole matrix (one block) for a mesh too small to cut. The DOFs
    /// after them are the top-level separator, coupled to both.
    pub interiors: Vec<usize>,
}

impl Dissection {
    /// Number of DOFs of the top-level separator.
    pub fn separator(&self) -> usize {
        self.fwd.len() - self.interiors.iter().sum::<usize>()
    }
}

/// The nested-dissection permutation of a matrix with 3 DOFs per node, node
/// coordinates `coords` and node adjacency `nbr[nbr_ptr[i]..nbr_ptr[i + 1]]` (which
/// may include i itself). The top level is always cut when the mesh is large
/// enough (by the smaller of the plane and METIS separators), so that the two
/// sides can be factorised independently (src/solid/factor.rs).
pub fn nested_dissection(
    nbr_ptr: &[usize],
    nbr: &[usize],
    coords: &[Vec3],
) -> Result<Dissection, SolidError> {
    let n = nbr_ptr.len() - 1;
    let mut d = Dissector {
        nbr_ptr,
        nbr,
        coords,
        local: vec![usize::MAX; n],
        side: vec![0u8; n],
    };
    let all: Vec<usize> = (0..n).collect();
    let mut graph = d.graph(&all)?;
    let mut order = Vec::with_capacity(n);
    let interiors = match d.cut(&all, &mut graph)? {
        Some((cut, _)) => {
            drop(graph);
            d.dissect(cut.left, &mut order)?;
            let left = order.len();
            d.dissect(cut.right, &mut order)?;
            let right = order.len() - left;
            order.extend(cut.separator);
            vec![3 * left, 3 * right]
        }
        None => {
            order.extend(graph.metis_order()?);
            vec![3 * n]
        }
    };
    let fwd: Vec<usize> = order
        .iter()
        .flat_map(|&p| (0..3).map(move |c| 3 * p + c))
        .collect();
    let mut inv = vec![0usize; fwd.len()];
    for (new, &old) in fwd.iter().enumerate() {
        inv[old] = new;
    }
    Ok(Dissection {
        fwd,
        inv,
        interiors,
    })
}
