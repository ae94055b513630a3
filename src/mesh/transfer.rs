//! Cell-to-cell transfer between two meshes of the same domain: each target cell
//! takes the values of the source cell whose centroid is nearest to its own (a
//! k-d tree over the source centroids). On the built-in family, where each preset
//! halves every cell of the one below, that is the parent cell, up to ties on
//! strongly stretched layers — an injection, which is all the initial state of a
//! grid-sequenced start needs: it copies physical states, so it cannot create a
//! negative density or pressure.

use kiddo::{ImmutableKdTree, SquaredEuclidean};

use super::fluid::FluidMesh;

/// For every cell of `target`, the nearest cell (by centroid) of `source`.
/// Empty if `source` has no cells.
pub fn nearest_cells(source: &FluidMesh, target: &FluidMesh) -> Vec<usize> {
    let points: Vec<[f64; 3]> = source
        .cell_centroid
        .iter()
        .map(|c| [c.x, c.y, c.z])
        .collect();
    let Ok(tree) = ImmutableKdTree::<f64, 3>::new_from_slice(&points) else {
        return Vec::new();
    };
    let queries: Vec<[f64; 3]> = target
        .cell_centroid
        .iter()
        .map(|c| [c.x, c.y, c.z])
        .collect();
    tree.query_batch(&queries)
        .nearest_one::<SquaredEuclidean<f64>>()
        .execute()
        .into_iter()
        .map(|r| r.item as usize)
        .collect()
}

/// `values` of the source cells carried to the target cells by `map`
/// ([`nearest_cells`]).
pub fn inject<T: Copy>(values: &[T], map: &[usize]) -> Vec<T> {
    map.iter().map(|&c| values[c]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::structured_hex;
    use crate::Vec3;

    #[test]
    fn every_fine_cell_finds_its_parent_on_a_nested_box() {
        let unit_box = |n: usize| {
            let h = 1.0 / n as f64;
            let point = |i, j, k| Vec3::new(i as f64 * h, j as f64 * h, k as f64 * h);
            structured_hex([n; 3], point, ["a", "b", "c", "d", "e", "f"]).unwrap()
        };
        let (coarse, fine) = (unit_box(2), unit_box(4));
        let map = nearest_cells(&coarse, &fine);
        assert_eq!(map.len(), fine.n_cells());
        for (f, &c) in map.iter().enumerate() {
            let (xf, xc) = (fine.cell_centroid[f], coarse.cell_centroid[c]);
            // The parent's centroid is 1/8 of the box per axis away, a neighbour's 3/8.
            assert!((xf - xc).abs().max() < 0.25, "cell {f} -> {c}");
        }
    }
}
