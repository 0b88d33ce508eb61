//! FASTSIM's forces from the strip integrals of the march (trapezoids between the march's
//! points, the slip zone's sub-grid where it ran) against the element sums they replace in
//! the refined discretisation. The element values are point values at the grid centres,
//! which in the end elements of a strip are off-centre, and the trailing element's traction
//! is not released: at 20 elements along x the element sums were 1.6–3.4 % off the converged
//! force on a tread patch at small creepage.

mod common;

use common::{tread_input as input, tread_patch};
use polywear_contact::fastsim::Fastsim;
use polywear_contact::patch::TangentialOptions;

/// (Fx, Fy) of FASTSIM on the seed's tread patch (122 kN, a = 6.5 mm, b = 5.5 mm), and the
/// element sums of the same solve.
fn forces(creepage: [f64; 3], nx: usize) -> ([f64; 2], [f64; 2]) {
    let patch = tread_patch();
    let mut s = Fastsim::new(TangentialOptions {
        elements_along_x: nx,
        ..TangentialOptions::default()
    });
    let r = s.solve(&patch, &input(creepage)).unwrap();
    let (ex, ey, _, _) = s.fields().totals();
    ([r.fx_n, r.fy_n], [ex, ey])
}

/// Against 1280 elements (where both quadratures agree to 0.01 %): within 0.3 % at 20
/// elements and 1 % at 10, per non-zero component. Measured worst 0.09 % at 20 and 0.62 % at
/// 10 (tangent-track creepage with spin, Fy); the tolerances are about 3× and 1.6× those. The
/// element sums of the same solves are asserted to be worse at 20 elements on the first case
/// (measured 3.4 % in Fy), which is the reason for the change.
#[test]
fn strip_integrals_converge_faster() {
    let cases: [[f64; 3]; 4] = [
        [2e-4, 5e-4, -0.1],
        [1e-3, 0.0, 0.0],
        [3e-3, 2e-3, 0.5],
        [0.0, 0.0, 1.0],
    ];
    for c in cases {
        let (reference, ref_elements) = forces(c, 1280);
        for k in 0..2 {
            if reference[k].abs() < 1.0 {
                continue;
            }
            let agree = (ref_elements[k] - reference[k]).abs() / reference[k].abs();
            assert!(agree < 1e-3, "{c:?}: the two quadratures at 1280: {agree}");
            for (nx, tol) in [(20, 3e-3), (10, 1e-2)] {
                let (f, _) = forces(c, nx);
                let rel = (f[k] - reference[k]).abs() / reference[k].abs();
                assert!(
                    rel < tol,
                    "{c:?}, {nx} elements, component {k}: {:.1} against {:.1} N ({:.2} %)",
                    f[k],
                    reference[k],
                    100.0 * rel
                );
            }
        }
    }
    let (reference, _) = forces(cases[0], 1280);
    let (_, elements) = forces(cases[0], 20);
    let rel = (elements[1] - reference[1]).abs() / reference[1].abs();
    assert!(
        rel > 0.02,
        "element sums at 20 elements: {:.2} %",
        100.0 * rel
    );
}
