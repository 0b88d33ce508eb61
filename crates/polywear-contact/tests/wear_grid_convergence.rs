//! The USFD wear of a patch must not depend on the element grid. At the creepages of tangent
//! track FASTSIM's slip zone is a fraction of one element and the USFD rate is a strongly
//! non-linear function of the local frictional power, so the wear on element values changed
//! 4× between 20 and 1280 elements along x while the forces agreed. The slip zone is now
//! marched again on a sub-grid (`TangentialOptions::wear_substeps`); these tests hold that
//! to the converged value, and check the sub-grid against the energy balance of the
//! simplified theory.

mod common;

use common::{tread_input as input, tread_patch as patch};
use polywear_contact::fastrip::Fastrip;
use polywear_contact::fastsim::Fastsim;
use polywear_contact::patch::{ElementFields, TangentialOptions, TractionBound};
use polywear_contact::wear::{patch_wear, UsfdParams, WearLaw, STEEL_DENSITY_KG_M3};

/// USFD mass loss (µg/m) of the FASTSIM solution on `nx` elements along x.
fn usfd_mass_loss(creepage: [f64; 3], nx: usize, substeps: usize) -> f64 {
    let mut s = Fastsim::new(options(nx, substeps));
    s.solve(&patch(), &input(creepage)).unwrap();
    usfd_of(s.fields(), creepage)
}

/// The same for FaStrip (its FASTSIM pass under the pressure bound).
fn fastrip_usfd_mass_loss(creepage: [f64; 3], nx: usize, substeps: usize) -> f64 {
    let mut s = Fastrip::new(options(nx, substeps));
    s.solve(&patch(), &input(creepage)).unwrap();
    usfd_of(s.fields(), creepage)
}

fn options(nx: usize, substeps: usize) -> TangentialOptions {
    TangentialOptions {
        elements_along_x: nx,
        wear_substeps: substeps,
        ..TangentialOptions::default()
    }
}

fn usfd_of(fields: &ElementFields, creepage: [f64; 3]) -> f64 {
    patch_wear(
        fields,
        creepage,
        &WearLaw::Usfd(UsfdParams::default()),
        STEEL_DENSITY_KG_M3,
        None,
    )
    .mass_loss_ug_per_m
}

/// Tangent-track creepages (small slip zone at the trailing edge, with and without spin), one
/// case with large creepage and spin, and pure spin.
const CASES: [[f64; 3]; 5] = [
    [2e-4, 5e-4, -0.1],
    [2e-4, 5e-4, 0.0],
    [1e-3, 0.0, 0.0],
    [3e-3, 2e-3, 0.5],
    [0.0, 0.0, 1.0],
];

/// With the default 4 sub-steps the mass loss on 10 and 20 elements along x is within 1.5 %
/// of the converged value (400 elements × 64 sub-steps). Measured worst: 0.53 % at 20 and
/// 1.09 % at 10 elements, both for pure spin (second-order sub-grid: the slip of a sub-step is
/// its central difference and is paired with the traction at its middle); the tolerance is
/// 1.4× the worst. Without the sub-grid the same check fails by a factor of 4 at 20 elements
/// (5.0 against 21.9 µg/m), which is asserted too so that the test would notice the sub-grid
/// being switched off.
#[test]
fn usfd_wear_converges_with_the_grid() {
    for c in CASES {
        let reference = usfd_mass_loss(c, 400, 64);
        assert!(reference > 1.0, "{c:?}: {reference}");
        for nx in [10, 20] {
            let m = usfd_mass_loss(c, nx, TangentialOptions::default().wear_substeps);
            let rel = (m - reference).abs() / reference;
            assert!(
                rel < 1.5e-2,
                "{c:?}, {nx} elements: {m:.4} against {reference:.4} µg/m ({:.2} %)",
                100.0 * rel
            );
        }
    }
    let coarse = usfd_mass_loss(CASES[0], 20, 0);
    let reference = usfd_mass_loss(CASES[0], 400, 64);
    assert!(coarse < 0.5 * reference, "{coarse} against {reference}");
}

/// FaStrip's wear: its FASTSIM pass runs under the pressure bound, `μ p ∝ √(x − x_t)` at the
/// trailing edge x_t, where a near-linear traction slips over an `O(creepage²)` thin zone. On
/// equal sub-steps that converged to first order only (tangent-track case: 2.9 % off at 10
/// elements, 1.35 % at 20, 0.45 % at 40); the trailing stretch is now graded toward the edge
/// (equal steps in √(x − x_t)). Measured worst now: 0.79 % at 10 and 0.42 % at 20 elements
/// (pure spin, whose slip zone is inside the patch); tolerance 1.1 %, 1.4× the worst. The
/// tangent-track case (0.40 % at 10 elements) is held to 1 %, which the equal sub-steps
/// failed. In these cases every slip sample lies in the strip theory's slip zone, so this is
/// also FASTSIM's convergence under the pressure bound.
#[test]
fn fastrip_usfd_wear_converges_with_the_grid() {
    for (k, c) in CASES.into_iter().enumerate() {
        let reference = fastrip_usfd_mass_loss(c, 400, 64);
        assert!(reference > 1.0, "{c:?}: {reference}");
        for nx in [10, 20] {
            let m = fastrip_usfd_mass_loss(c, nx, TangentialOptions::default().wear_substeps);
            let rel = (m - reference).abs() / reference;
            let tol = if k == 0 { 1e-2 } else { 1.1e-2 };
            assert!(
                rel < tol,
                "{c:?}, {nx} elements: {m:.4} against {reference:.4} µg/m ({:.2} %)",
                100.0 * rel
            );
        }
    }
}

/// The energy balance of the simplified theory: with the elastic displacement zero at the
/// leading edge and released at the trailing edge, the frictional power dissipated by slip
/// equals the work of the tractions on the rigid slip, `∬ |τ·s| dA = |∬ τ·w dA|`, with
/// FASTSIM's rigid slip `w = (ξ − (L1/L3) φ y, η + (L2/L3) φ x)`. The left side is summed over
/// the slip samples only (stick contributes nothing), the right over the element tractions
/// of a fine grid (200 elements, whose force is converged to 0.05 %), under both traction
/// bounds. Tolerance 0.5 %: the two sides use different quadratures of the same traction
/// field (sub-grid midpoints against element midpoints); measured 0.006–0.14 % under the
/// parabolic bound (the largest for pure spin) and 0.013–0.088 % under the pressure bound
/// (its graded trailing stretch). On this fine grid
/// the trailing stretch holds too little energy for this check to notice it missing; the
/// convergence test above does (it fails at 20 elements without it).
#[test]
fn slip_samples_dissipate_the_creep_work() {
    for (c, bound) in CASES
        .into_iter()
        .flat_map(|c| [(c, TractionBound::Parabolic), (c, TractionBound::Pressure)])
    {
        let mut s = Fastsim::new(TangentialOptions {
            elements_along_x: 200,
            bound,
            ..TangentialOptions::default()
        });
        let r = s.solve(&patch(), &input(c)).unwrap();
        let f = s.fields();
        let [l1, l2, l3] = r.flexibilities_m_per_pa;
        let [xi, eta, phi] = c;
        let mut work = 0.0;
        for j in 0..f.n_rows() {
            let y = f.row_y_m[j];
            for e in f.row_start[j]..f.row_start[j + 1] {
                let wx = xi - l1 / l3 * phi * y;
                let wy = eta + l2 / l3 * phi * f.x_m[e];
                work += (f.px_pa[e] * wx + f.py_pa[e] * wy) * f.len_m[e] * f.dy_m;
            }
        }
        let ss = &f.slip_samples;
        assert!(ss.enabled);
        let dissipated: f64 = ss
            .samples
            .iter()
            .map(|smp| smp.power_density_pa * smp.len_m * f.dy_m)
            .sum();
        let rel = (dissipated - work.abs()).abs() / work.abs();
        assert!(
            rel < 5e-3,
            "{c:?}, {bound:?} bound: dissipated {dissipated:.6e} W/(m/s), creep work {:.6e} ({:.2} %)",
            work.abs(),
            100.0 * rel
        );
    }
}
