//! Free-stream preservation (docs/architecture.md verification ladder, flow rung 1): a uniform
//! supersonic stream on a randomly perturbed mixed tet/pyramid/prism/hex mesh must give a
//! zero residual up to round-off for every flux, first and second order.

mod flow_common;

use aerorod::flow::{
    residual, Discretization, FlowSettings, FlowState, FluxScheme, ResidualOptions, Workspace,
};
use aerorod::Vec3;
use flow_common::{air, by_name, mixed_box, settings};

#[test]
fn uniform_supersonic_flow_is_preserved_on_a_perturbed_mixed_mesh() {
    // Symmetry on the y sides (the flow lies in the x–z plane, tangent to them) and
    // farfield elsewhere: every boundary condition's ghost must reproduce the stream.
    let mesh = mixed_box(6, 0.15, "farfield", "symmetry");
    let kinds: std::collections::BTreeSet<_> =
        mesh.cell_kinds.iter().map(|k| format!("{k:?}")).collect();
    assert_eq!(kinds.len(), 4, "mesh must be mixed: {kinds:?}");
    let dir = Vec3::new(30f64.to_radians().cos(), 0.0, 30f64.to_radians().sin());
    let fs = air(5.25, 101325.0, 288.15, dir);
    let s: FlowSettings = by_name(settings(fs, Default::default()), &mesh);
    let d = Discretization::new(&mesh, |n| s.boundary_for(n)).unwrap();
    let state = FlowState::uniform(&mesh, &fs);
    let mut ws = Workspace::new(&mesh);
    // Scale: |F(U∞)| per component times each cell's total face area.
    let f_inf = fs.gas.normal_flux(&fs.prim, &dir);
    let fmax = f_inf.iter().fold(fs.prim.p, |m, v| m.max(v.abs()));
    for flux in FluxScheme::ALL {
        for second_order in [false, true] {
            let opt = ResidualOptions {
                flux,
                second_order,
                limiter: Default::default(),
                limiter_k: 5.0,
                freeze_limiter: false,
                anti_diffusion: Default::default(),
                l_ref: 1.0,
                inf: fs.prim,
                flux_constants: aerorod::flow::FluxConstants::exact(fs.mach),
                viscous: None,
            };
            residual(&mesh, &d, &fs.gas, &opt, &state.cons, &mut ws);
            let mut worst = 0.0f64;
            for c in 0..mesh.n_cells() {
                let area: f64 = mesh.cell_faces(c).iter().map(|&f| d.area[f]).sum();
                for k in 0..5 {
                    worst = worst.max(ws.residual[c][k].abs() / (fmax * area));
                }
            }
            // Round-off only: the cells close exactly (Σ S_f = 0 to ~1e-16 relative),
            // so 1e-12 leaves four orders of margin for the sums.
            eprintln!("{flux}, second order {second_order}: max relative residual {worst:.2e}");
            assert!(
                worst <= 1e-12,
                "{flux} (second order {second_order}): relative residual {worst:.3e}"
            );
            assert_eq!(ws.fallback_faces, 0);
        }
    }
}
