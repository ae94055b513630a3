//! Cantilever prism 100 × 4 × 4 mm (L/h = 25), steel, clamped at x = 0.
//! References: Timoshenko tip deflection PL³/(3EI) + PL/(κGA) with Cowper's
//! κ = 10(1+ν)/(12+11ν) for a rectangle; Euler–Bernoulli first frequency
//! 1.8751² √(EI/ρA) / (2π L²) (docs/references.md, "Beams").

use aerorod::mesh::{box_solid_mesh, SolidMesh};
use aerorod::solid::{
    loads, results, Constraint, Isotropic, SolidModel, SolidSupport, StaticSolution,
};
use aerorod::Vec3;

const L: f64 = 0.1;
const H: f64 = 0.004;
/// The slender prism's section (L/h = 200).
const H_SLENDER: f64 = 0.0005;

fn steel() -> Isotropic {
    Isotropic::new(200e9, 0.3, 7850.0).unwrap()
}

/// The cantilever prism L × h × h on a box mesh of `cells`, clamped at x = 0.
fn prism(h: f64, cells: [usize; 3]) -> SolidMesh {
    box_solid_mesh(Vec3::new(L, h, h), cells).unwrap()
}

/// Tip deflection of the cantilever prism `model` (section h × h, centre line in
/// `bins` stations) under a tip load P, by FEM and by Timoshenko's formula, and the
/// solution.
fn tip_deflection(model: &SolidModel, h: f64, bins: usize, p: f64) -> (f64, f64, StaticSolution) {
    let mesh = model.mesh;
    let c = Constraint::for_support(mesh, SolidSupport::ClampedFree).unwrap();

    // Tip load P in z as a uniform shear traction on the end face x = L.
    let mut f = vec![0.0; model.dofs()];
    let tip = &mesh.face_sets["large_end"];
    loads::add_traction(mesh, tip, &mut f, |_, _| Vec3::new(0.0, 0.0, p / (h * h)));
    assert!((loads::resultant(&f).z - p).abs() < 1e-12 * p);
    let sol = model.solve(&c, &f).unwrap();
    let line = results::centreline(mesh, &sol.u, bins);
    let w_tip = line.last().unwrap().w.z;

    let mat = model.material;
    let (e, nu) = (mat.youngs_modulus, mat.poisson_ratio);
    let i = h.powi(4) / 12.0;
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    let w_timo = p * L.powi(3) / (3.0 * e * i) + p * L / (kappa * mat.mu() * h * h);
    (w_tip, w_timo, sol)
}

#[test]
fn cantilever_tip_deflection_and_first_frequency() {
    let p = 10.0;
    let mesh = prism(H, [50, 4, 4]);
    let mat = steel();
    let model = SolidModel::assemble(&mesh, mat).unwrap();
    let (w_tip, w_timo, sol) = tip_deflection(&model, H, 25, p);
    let err = (w_tip - w_timo) / w_timo;
    println!("tip: FEM {w_tip:.6e} m, Timoshenko {w_timo:.6e} m, error {err:+.3e}");
    // Acceptance: 1 %. The 3-D clamp (Poisson contraction held) stiffens by O(h/L)².
    assert!(err.abs() < 0.01, "tip deflection error {err}");
    // Equilibrium: the clamp reactions balance the load (to the round-off of
    // K u with entries ~1e9 N/m: 1e-7 relative).
    assert!(
        (sol.reaction_force.z + p).abs() < 1e-7 * p,
        "{:?}",
        sol.reaction_force
    );

    let c = Constraint::for_support(&mesh, SolidSupport::ClampedFree).unwrap();
    let (e, i, a) = (mat.youngs_modulus, H.powi(4) / 12.0, H * H);
    let kc = model.constrained_stiffness(&c).unwrap();
    let fac = model.factor(&kc).unwrap();
    let modes = model.modes(&c, &kc, &fac, 3).unwrap();
    let f_eb = 1.8751041f64.powi(2) / (2.0 * std::f64::consts::PI * L * L)
        * (e * i / (mat.density * a)).sqrt();
    let f1 = modes.frequencies_hz[0];
    let ferr = (f1 - f_eb) / f_eb;
    println!(
        "f1: FEM {f1:.3} Hz (pair: {:.3}), EB {f_eb:.3} Hz, error {ferr:+.3e}; residuals {:?}",
        modes.frequencies_hz[1], modes.residuals
    );
    // Acceptance: 1 % (shear and rotary inertia lower f1 by ~0.1 % at L/h = 25).
    assert!(ferr.abs() < 0.01, "f1 error {ferr}");
    // The square section bends alike in y and z: the second mode is the pair.
    assert!((modes.frequencies_hz[1] - f1).abs() < 1e-3 * f1);
    // ‖Kφ − ω²Mφ‖/‖Kφ‖ weighs the stiff high-frequency content; the eigenvalue
    // error is of the order of its square, so 1e-5 means ω² to ~1e-10.
    assert!(
        modes.residuals.iter().all(|&r| r < 1e-5),
        "{:?}",
        modes.residuals
    );
}

/// A slender cantilever (L/h = 200, elements 2 × 0.25 × 0.25 mm) is ill-conditioned:
/// the residual K u − b of an exact Cholesky solve is the rounding of K u, 5·10⁻⁶
/// of ‖b‖, which a relative-residual check at 10⁻⁶ rejected as "singular". The
/// solve is accepted on its backward error, and the (linear-theory) answer is
/// Timoshenko's.
#[test]
fn slender_cantilever_is_solved_to_its_rounding() {
    let mesh = prism(H_SLENDER, [50, 2, 2]);
    let model = SolidModel::assemble(&mesh, steel()).unwrap();
    let (w_tip, w_timo, sol) = tip_deflection(&model, H_SLENDER, 25, 1.0);
    let err = (w_tip - w_timo) / w_timo;
    println!("slender tip: FEM {w_tip:.6e} m, Timoshenko {w_timo:.6e} m, error {err:+.3e}");
    // 2 × 2 quadratic elements across represent the linear bending strain exactly;
    // the clamp's held Poisson contraction stiffens by O(h/L)².
    assert!(err.abs() < 0.01, "tip deflection error {err}");
    // Yet the solve is backward stable: O(ε) relative to |K| |u|.
    println!("backward error {:.2e}", sol.backward_error);
    assert!(sol.backward_error < 1e-13, "{:.2e}", sol.backward_error);
    // The reactions are K u − f at the clamp: the same rounding, ≈ 10⁻⁶ of P.
    assert!(
        (sol.reaction_force.z + 1.0).abs() < 1e-5,
        "{:?}",
        sol.reaction_force
    );
}
