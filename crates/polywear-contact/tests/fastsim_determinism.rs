//! FASTSIM's result is a function of its input alone: the same patch gives the same forces
//! whether its element grid was built for it or rescaled from the cached build of a patch of
//! the same shape, and a patch's mirror image (spin of the opposite sign on a patch symmetric
//! in y) gives the mirrored forces. Before session 10 the sub-grid's step count of a whole
//! element, `ceil(span·n/dx)` with span = dx, was left to round-off (n or n + 1 sub-steps), so
//! the centre strip's force of a Hertz patch moved by 2.8e-3 between a fresh and a rescaled
//! build. Tolerance: round-off of the rescaled grid (x/a·a), 1e-12 of the force.

use polywear_contact::fastsim::Fastsim;
use polywear_contact::patch::{StripPatch, TangentialInput, TangentialOptions};

fn input(phi: f64) -> TangentialInput {
    TangentialInput {
        creepage: [-1.76e-4, 0.0, phi],
        friction: 0.55,
        shear_modulus_pa: 8.0469e10,
        poisson_ratio: 0.28,
    }
}

#[test]
fn fastsim_forces_do_not_depend_on_the_grid_cache_and_mirror_with_the_spin() {
    let opts = TangentialOptions {
        wear_substeps: 4,
        ..TangentialOptions::default()
    };
    // a tread patch of the locomotive's wheel (a = 6.5 mm, b = 5.5 mm, 131 kN), and the same
    // shape at a lower load (its grid is rescaled from the first one's cache)
    let patch = StripPatch::hertz(6.5e-3, 5.5e-3, 130802.0, 15);
    let smaller = StripPatch::hertz(6.0e-3, 5.077e-3, 102900.0, 15);
    for phi in [-0.0321, 0.0321, -0.5, 0.5] {
        let mut fresh = Fastsim::new(opts);
        let a = fresh.solve(&patch, &input(phi)).unwrap();
        let strips_a: Vec<f64> = fresh.fields().strip_force.iter().map(|f| f[0]).collect();
        let mut reused = Fastsim::new(opts);
        reused.solve(&smaller, &input(phi)).unwrap();
        let b = reused.solve(&patch, &input(phi)).unwrap();
        let strips_b: Vec<f64> = reused.fields().strip_force.iter().map(|f| f[0]).collect();
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0);
        assert!(
            close(a.fx_n, b.fx_n) && close(a.fy_n, b.fy_n),
            "φ {phi}: {a:?} {b:?}"
        );
        for (j, (x, y)) in strips_a.iter().zip(&strips_b).enumerate() {
            assert!(
                close(*x, *y),
                "φ {phi}: strip {j} fx {x} fresh, {y} rescaled"
            );
        }
        // the mirror image: spin −φ on the same (y-symmetric) patch
        let m = fresh.solve(&patch, &input(-phi)).unwrap();
        assert!(
            close(a.fx_n, m.fx_n),
            "φ {phi}: fx {} mirrored {}",
            a.fx_n,
            m.fx_n
        );
        assert!(
            close(a.fy_n, -m.fy_n),
            "φ {phi}: fy {} mirrored {}",
            a.fy_n,
            m.fy_n
        );
        assert!(
            close(a.mz_nm, -m.mz_nm),
            "φ {phi}: mz {} mirrored {}",
            a.mz_nm,
            m.mz_nm
        );
    }
}
