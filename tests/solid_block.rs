//! The direct solver's building blocks on the coarse paper rod: the nested-
//! dissection ordering (a node permutation whose top separator is a
//! cross-section) and the multi-column triangular solves of the block Lanczos.

mod common;

use aerorod::solid::ordering::nested_dissection;
use aerorod::solid::{Constraint, SolidModel, SolidSupport};
use common::rod::setup;

/// Adjacency of the mesh nodes (through shared elements, self included).
fn adjacency(mesh: &aerorod::mesh::SolidMesh) -> (Vec<usize>, Vec<usize>) {
    let mut adj = vec![Vec::new(); mesh.nodes.len()];
    for el in &mesh.elements {
        for &a in el {
            adj[a].extend_from_slice(el);
        }
    }
    let mut ptr = vec![0];
    let mut nbr = Vec::new();
    for mut v in adj {
        v.sort_unstable();
        v.dedup();
        nbr.extend(v);
        ptr.push(nbr.len());
    }
    (ptr, nbr)
}

/// The ordering permutes whole nodes, and its last nodes (the top separator) are
/// one cross-section of the rod: on this mesh the median plane beats METIS's
/// separator.
#[test]
fn ordering_is_a_node_permutation_ending_with_a_cross_section() {
    let (_, mesh, _) = setup("coarse");
    let (ptr, nbr) = adjacency(&mesh);
    let d = nested_dissection(&ptr, &nbr, &mesh.nodes).unwrap();
    let (fwd, inv) = (&d.fwd, &d.inv);
    assert_eq!(fwd.len(), mesh.dofs());
    for (new, &old) in fwd.iter().enumerate() {
        assert_eq!(inv[old], new);
        assert_eq!(old % 3, new % 3, "the three DOFs of a node stay together");
    }
    let x_last = mesh.nodes[fwd[fwd.len() - 1] / 3].x;
    let section = mesh
        .nodes
        .iter()
        .filter(|p| (p.x - x_last).abs() < 1e-12)
        .count();
    let tail: Vec<f64> = fwd[fwd.len() - 3 * section..]
        .iter()
        .step_by(3)
        .map(|&d| mesh.nodes[d / 3].x)
        .collect();
    println!(
        "top separator: {section} nodes at x = {:.2} mm",
        x_last * 1e3
    );
    assert!(section > 1);
    assert_eq!(d.interiors.len(), 2, "the two sides of the top-level cut");
    assert_eq!(d.separator(), 3 * section, "the top-level separator");
    assert!(tail.iter().all(|&x| (x - x_last).abs() < 1e-12));
    let length = mesh.nodes.iter().map(|p| p.x).fold(0.0, f64::max);
    assert!((x_last - 0.5 * length).abs() < 0.1 * length, "a median cut");
}

/// A block of right-hand sides solved at once equals the columns solved one by one.
#[test]
fn block_solve_equals_single_solves() {
    let (_, mesh, mat) = setup("coarse");
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    let c = Constraint::for_support(&mesh, SolidSupport::ClampedClamped).unwrap();
    let kc = model.constrained_stiffness(&c).unwrap();
    let factor = model.factor(&kc).unwrap();
    let n = model.dofs();
    let b: Vec<f64> = (0..4 * n)
        .map(|i| ((i * 7919 % 1009) as f64 / 1009.0 - 0.5) * 1e3)
        .collect();
    let mut block = b.clone();
    factor.solve_in_place(&mut block);
    let mut kx = vec![0.0; n];
    for (j, (bj, xj)) in b.chunks(n).zip(block.chunks(n)).enumerate() {
        let mut single = bj.to_vec();
        factor.solve_in_place(&mut single);
        let scale = single.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = single
            .iter()
            .zip(xj)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        model.matvec(&kc, xj, &mut kx);
        let res = kx
            .iter()
            .zip(bj)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        let norm = bj.iter().map(|v| v * v).sum::<f64>().sqrt();
        println!(
            "column {j}: block vs single {:.1e}, residual {:.1e}",
            diff / scale,
            res / norm
        );
        assert!(diff <= 1e-12 * scale);
        assert!(res <= 1e-8 * norm);
    }
}
