//! The half-slope Jacobian (`aerorod::flow::half_slope`) is the derivative of the
//! residual whose frozen limited slopes are scaled by α: its assembled product
//! J_α v against central differences of that residual, on a jittered box of all
//! four cell kinds (far field all round) and on the cylinder slab (slip wall,
//! symmetry planes, far field), for Rusanov and HLL (exact face Jacobians).

mod flow_common;

use aerorod::flow::half_slope::{HalfSlopeJacobian, Linearisation, ALPHA};
use aerorod::flow::jacobian::{BlockMatrix, FirstOrderJacobian, JacobianForm};
use aerorod::flow::{
    residual, BoundaryKind, Cons, Discretization, FlowModel, FluxConstants, FluxScheme, Freestream,
    ResidualOptions, Workspace,
};
use aerorod::mesh::FluidMesh;
use aerorod::problem::patches::default_condition;
use aerorod::Vec3;
use flow_common::{air, cylinder_slab, mixed_box, Lcg};

/// A v for each row: Σ_k A_ik v_k.
fn product(a: &BlockMatrix, v: &[Cons]) -> Vec<Cons> {
    (0..a.n_rows())
        .map(|i| {
            let mut out = [0.0; 5];
            for k in a.row_start[i]..a.row_start[i + 1] {
                let b = a.val[k].cast::<f64>();
                for (r, o) in out.iter_mut().enumerate() {
                    *o += (0..5).map(|c| b[(r, c)] * v[a.col[k]][c]).sum::<f64>();
                }
            }
            out
        })
        .collect()
}

/// max_i,k |a_ik − b_ik| / max_i,k |b_ik|, each component scaled by `s`.
fn relative_gap(a: &[Cons], b: &[Cons], s: &[f64; 5]) -> f64 {
    let max = |f: &dyn Fn(usize, usize) -> f64| {
        (0..a.len())
            .flat_map(|i| (0..5).map(move |k| (i, k)))
            .map(|(i, k)| f(i, k) / s[k])
            .fold(0.0, f64::max)
    };
    max(&|i, k| (a[i][k] - b[i][k]).abs()) / max(&|i, k| b[i][k].abs())
}

/// The free stream perturbed cell by cell by up to 5 % in ρ, each velocity
/// component (of |V|) and p: limited slopes of every size, no shock.
fn rough_state(mesh: &FluidMesh, fs: &Freestream) -> Vec<Cons> {
    let mut rng = Lcg(99);
    let v = fs.speed();
    (0..mesh.n_cells())
        .map(|_| {
            let mut w = fs.prim;
            w.rho *= 1.0 + 0.05 * rng.next();
            w.vel += Vec3::new(rng.next(), rng.next(), rng.next()) * (0.05 * v);
            w.p *= 1.0 + 0.05 * rng.next();
            fs.gas.to_cons(&w)
        })
        .collect()
}

/// (J_α v, the difference quotient of R_α, J₁ v, the flux scales) at `u` for a
/// random v.
fn products(
    mesh: &FluidMesh,
    d: &Discretization,
    fs: &Freestream,
    flux: FluxScheme,
    u: &[Cons],
) -> (Vec<Cons>, Vec<Cons>, Vec<Cons>, [f64; 5]) {
    let mut opt = ResidualOptions {
        flux,
        second_order: true,
        limiter: Default::default(),
        limiter_k: 0.3,
        freeze_limiter: false,
        anti_diffusion: Default::default(),
        l_ref: 1.0,
        inf: fs.prim,
        flux_constants: FluxConstants::exact(fs.mach),
        viscous: None,
    };
    let gas = &fs.gas;
    let mut ws = Workspace::new(mesh);
    residual(mesh, d, gas, &opt, u, &mut ws);
    assert!(
        ws.phi.iter().flatten().any(|&p| p < 0.9),
        "limiter inactive"
    );
    let nc = mesh.n_cells();
    let (rho, rho_v) = (fs.prim.rho, fs.prim.rho * fs.speed());
    let scale = [rho, rho_v, rho_v, rho_v, gas.to_cons(&fs.prim)[4]];
    let form = JacobianForm {
        rusanov_share: 0.0,
        dissipation: 1.0,
    };
    let lin = Linearisation::new(mesh, d, gas, &opt, form, &scale, &ws);
    let no_time = vec![0.0; nc];
    let mut half = HalfSlopeJacobian::new(mesh, d);
    half.assemble(&lin, &no_time);
    let mut first = FirstOrderJacobian::new(mesh, d);
    first.assemble(
        mesh,
        d,
        gas,
        flux,
        lin.face.form,
        &fs.prim,
        opt.flux_constants,
        &scale,
        u,
        &ws.face_sensor,
        &no_time,
        None,
    );
    let mut rng = Lcg(3);
    let v: Vec<Cons> = (0..nc)
        .map(|_| std::array::from_fn(|k| scale[k] * rng.next()))
        .collect();
    // R_α: the frozen φ × α.
    let mut frozen = ws.clone();
    frozen.phi.iter_mut().flatten().for_each(|p| *p *= ALPHA);
    opt.freeze_limiter = true;
    let eps = 1e-6;
    let mut at = |sign: f64| {
        let shifted: Vec<Cons> = u
            .iter()
            .zip(&v)
            .map(|(a, b)| std::array::from_fn(|k| a[k] + sign * eps * b[k]))
            .collect();
        residual(mesh, d, gas, &opt, &shifted, &mut frozen);
        frozen.residual.clone()
    };
    let (up, down) = (at(1.0), at(-1.0));
    let quotient = up
        .iter()
        .zip(&down)
        .map(|(a, b)| std::array::from_fn(|k| (a[k] - b[k]) / (2.0 * eps)))
        .collect();
    let flux_scale = scale.map(|s| s * fs.speed());
    (
        product(&half.matrix, &v),
        quotient,
        product(&first.matrix, &v),
        flux_scale,
    )
}

/// J_α v matches the difference quotient to 10⁻⁵ of its largest entry: the blocks
/// are stored in single precision (6·10⁻⁸ relative, summed over ≈ 25 blocks) and
/// the ghosts' ∂G/∂q are one-sided differences (≈ 10⁻⁷); the central quotient's
/// truncation and rounding are ≈ 10⁻¹⁰. J₁ v misses it by more than 1 %, so the
/// check tells the two orders apart.
fn check(mesh: &FluidMesh, d: &Discretization, fs: &Freestream) {
    let u = rough_state(mesh, fs);
    for flux in [FluxScheme::Rusanov, FluxScheme::Hll] {
        let (half, quotient, first, s) = products(mesh, d, fs, flux, &u);
        let (gap, gap1) = (
            relative_gap(&half, &quotient, &s),
            relative_gap(&first, &quotient, &s),
        );
        eprintln!("{}: J_α {gap:.2e}, J₁ {gap1:.2e}", flux.name());
        assert!(gap < 1e-5, "{}: J_α v off by {gap:.3e}", flux.name());
        assert!(gap1 > 1e-2, "{}: J₁ v within {gap1:.3e}", flux.name());
    }
}

#[test]
fn half_slope_jacobian_is_the_derivative_on_a_mixed_box() {
    let mesh = mixed_box(5, 0.2, "farfield", "farfield");
    let fs = air(2.0, 101325.0, 288.15, Vec3::new(0.8, 0.36, 0.48));
    let d = Discretization::new(&mesh, |p| default_condition(p, FlowModel::Euler)).unwrap();
    check(&mesh, &d, &fs);
}

#[test]
fn half_slope_jacobian_is_the_derivative_on_the_cylinder_slab() {
    let mesh = cylinder_slab(0.002, 12, 18, 1e-4);
    let fs = air(5.253, 101325.0, 288.15, Vec3::x());
    let bc = |p: &str| match p {
        "cylinder" => Some(BoundaryKind::SlipWall),
        "slab" => Some(BoundaryKind::Symmetry),
        _ => default_condition(p, FlowModel::Euler),
    };
    let d = Discretization::new(&mesh, bc).unwrap();
    check(&mesh, &d, &fs);
}
