//! Diffusion-based mesh motion. Exact answers: a zero wall displacement leaves
//! the mesh bit-identical; with constant diffusivity (α = 0) the P1 solution
//! reproduces a linear field exactly (it is harmonic and in the FE space), on
//! every cell kind; prescribed translations and bendings keep all cells valid;
//! a warm start agrees with a cold one (to the CG tolerance) and a zero wall
//! displacement gives exactly zero from any initial guess.

use aerorod::coupling::mesh_motion::{displace, MeshMotion, MotionError, MotionSettings};
use aerorod::mesh::{structured_hex, structured_mixed, FluidMesh};
use aerorod::Vec3;
use std::f64::consts::PI;

/// Half O-grid (y ≥ 0) around a cylinder of radius r0 along x, far field at rf.
fn half_annulus(r0: f64, rf: f64, len: f64, n: [usize; 3]) -> FluidMesh {
    structured_hex(
        n,
        |i, j, k| {
            let r = r0 * (rf / r0).powf(i as f64 / n[0] as f64);
            let t = PI * (1.0 - j as f64 / n[1] as f64);
            Vec3::new(len * k as f64 / n[2] as f64, r * t.sin(), r * t.cos())
        },
        ["rod", "farfield", "symmetry", "symmetry", "ends", "ends"],
    )
    .unwrap()
}

/// The annulus' roles: rod moves, far field fixed, symmetry slips, `ends` free
/// unless `free` is false (then `ends` has no role).
fn roles(alpha: f64, free: bool) -> MotionSettings {
    MotionSettings {
        wall: vec!["rod".into()],
        fixed: vec!["farfield".into()],
        slip: vec!["symmetry".into()],
        free: if free { vec!["ends".into()] } else { vec![] },
        diffusion_exponent: alpha,
    }
}

fn settings(alpha: f64) -> MotionSettings {
    roles(alpha, true)
}

#[test]
fn zero_wall_displacement_leaves_the_mesh_bit_identical() {
    let mut mesh = half_annulus(0.002, 0.03, 0.05, [12, 16, 8]);
    let reference = mesh.nodes.clone();
    let volumes = mesh.cell_volume.clone();
    let motion = MeshMotion::new(&mesh, &settings(1.5)).unwrap();
    let d = motion
        .solve(&vec![Vec3::zeros(); motion.wall_nodes().len()])
        .unwrap();
    displace(&mut mesh, &reference, &d).unwrap();
    assert_eq!(mesh.nodes, reference);
    assert_eq!(mesh.cell_volume, volumes);
}

#[test]
fn rigid_translation_and_bending_keep_every_cell_valid() {
    // Rod radius 2 mm, 1 mm wall motion: half the radius, far beyond the paper's deflection.
    let mut mesh = half_annulus(0.002, 0.03, 0.05, [16, 24, 10]);
    let reference = mesh.nodes.clone();
    let motion = MeshMotion::new(&mesh, &settings(1.5)).unwrap();
    let translation = vec![Vec3::new(0.0, 0.0, 1e-3); motion.wall_nodes().len()];
    let d = motion.solve(&translation).unwrap();
    displace(&mut mesh, &reference, &d).unwrap();
    // Far field fixed; interior motion bounded by the wall motion (up to round-off).
    let dmax = d.iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(dmax <= 1e-3 * (1.0 + 1e-9), "{dmax}");
    let bend: Vec<Vec3> = motion
        .wall_nodes()
        .iter()
        .map(|&v| {
            let xi = reference[v].x / 0.05;
            Vec3::new(0.0, 0.0, 4e-3 * xi * (1.0 - xi))
        })
        .collect();
    let d = motion.solve(&bend).unwrap();
    displace(&mut mesh, &reference, &d).unwrap();
    assert!(mesh.cell_volume.iter().all(|&v| v > 0.0));
}

#[test]
fn linear_field_is_reproduced_exactly_on_mixed_cells() {
    // Slab 0 ≤ x ≤ 1: wall at x = 0 moves by w, far field at x = 1 fixed; the exact
    // solution of ∇²d = 0 with zero-flux sides is d = (1 − x) w, linear, so P1 is exact.
    let n = [6, 6, 4];
    let point = |i: usize, j: usize, k: usize| {
        let h = [1.0 / n[0] as f64, 1.0 / n[1] as f64, 1.0 / n[2] as f64];
        let interior = i > 0 && i < n[0] && j > 0 && j < n[1] && k > 0 && k < n[2];
        let s = ((i * 7 + j * 13 + k * 29) % 17) as f64 / 17.0 - 0.5;
        let d = if interior { 0.25 * s } else { 0.0 };
        Vec3::new(
            (i as f64 + d) * h[0],
            (j as f64 - d) * h[1],
            (k as f64 + 0.5 * d) * h[2],
        )
    };
    let sides = ["rod", "farfield", "symmetry", "symmetry", "ends", "ends"];
    for mesh in [
        structured_hex(n, point, sides).unwrap(),
        structured_mixed(n, point, sides).unwrap(),
    ] {
        let motion = MeshMotion::new(&mesh, &settings(0.0)).unwrap();
        let w = Vec3::new(0.3, 0.0, 0.1);
        let d = motion.solve(&vec![w; motion.wall_nodes().len()]).unwrap();
        for (p, dv) in mesh.nodes.iter().zip(&d) {
            assert!((dv - (1.0 - p.x) * w).norm() < 1e-12, "at {p:?}: {dv:?}");
        }
    }
}

#[test]
fn unassigned_patch_and_tilted_slip_plane_are_errors() {
    let mesh = half_annulus(0.002, 0.03, 0.05, [4, 4, 2]);
    let err = MeshMotion::new(&mesh, &roles(1.5, false)).err().unwrap();
    assert!(err.to_string().contains("`ends`"), "{err}");
    let mut tilted = roles(1.5, false);
    tilted.slip.push("ends".into());
    let err = MeshMotion::new(&mesh, &tilted).err().unwrap();
    assert!(err.to_string().contains("not a plane y = const"), "{err}");
}

#[test]
fn warm_start_agrees_with_a_cold_start_in_fewer_iterations() {
    let mesh = half_annulus(0.002, 0.03, 0.05, [16, 24, 10]);
    let motion = MeshMotion::new(&mesh, &settings(1.5)).unwrap();
    // The next coupling iteration's wall motion: a slightly larger bend, tilted.
    let bend = |a: f64, tilt: f64| -> Vec<Vec3> {
        motion
            .wall_nodes()
            .iter()
            .map(|&v| {
                let xi = mesh.nodes[v].x / 0.05;
                Vec3::new(0.0, 0.1 * tilt * xi, a * xi * (1.0 - xi) + tilt * xi)
            })
            .collect()
    };
    let (previous, _) = motion.solve_from(&bend(1e-3, 0.0), None).unwrap();
    let next = bend(1.01e-3, 1e-6);
    let (cold, cold_stats) = motion.solve_from(&next, None).unwrap();
    let (warm, warm_stats) = motion.solve_from(&next, Some(&previous)).unwrap();
    assert_eq!(motion.last_stats(), Some(warm_stats));
    let scale = cold.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let diff = cold
        .iter()
        .zip(&warm)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(diff <= 1e-8 * scale, "{diff} of {scale}");
    assert!(
        warm_stats.iterations[2] < cold_stats.iterations[2],
        "{warm_stats:?} vs {cold_stats:?}"
    );
    // Zero wall motion from a nonzero guess: exactly zero.
    let zero = vec![Vec3::zeros(); motion.wall_nodes().len()];
    let (d, stats) = motion.solve_from(&zero, Some(&previous)).unwrap();
    assert!(d.iter().all(|v| *v == Vec3::zeros()));
    assert_eq!(stats.iterations, [0, 0, 0]);
    // A guess for another mesh is an error, not a panic.
    let err = motion.solve_from(&next, Some(&previous[1..])).unwrap_err();
    assert!(matches!(err, MotionError::GuessSize { .. }), "{err}");
}
