#![allow(clippy::field_reassign_with_default)]
//! DST against direct projection through the whole model, time-step check, loads on
//! every DOF family.

use polywear_common::Side;
use polywear_track::modal::ModalTrack;
use polywear_track::{Projection, RailLoad, TrackModel, TrackParams};

fn pseudo_state(n: usize, seed: usize, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|i| scale * ((((i + seed) * 7919) % 1009) as f64 / 1009.0 - 0.5))
        .collect()
}

/// The DST path and the direct O(S²) path compute the same finite sums, so the
/// accelerations of the full two-rail model with loads on every family agree to
/// round-off (1e-9 of the largest acceleration; both sum ~10³ terms of similar size).
#[test]
fn dst_and_direct_accelerations_agree() {
    let mut p = TrackParams::default();
    let len = p.track_length_m(5.0, 10.0).unwrap();
    let mut a = ModalTrack::new(&p, len).unwrap();
    p.projection = Projection::Direct;
    let mut b = ModalTrack::new(&p, len).unwrap();
    let n = a.n_dof();
    let d = pseudo_state(n, 1, 1e-4);
    let v = pseudo_state(n, 5, 1e-2);
    let loads = [
        RailLoad {
            wheel: 0,
            side: Side::Left,
            x_m: 21.37,
            force_n: [3e3, -2e4, -1.2e5],
            moment_x_nm: 800.0,
        },
        RailLoad {
            wheel: 1,
            side: Side::Right,
            x_m: 22.9,
            force_n: [-1e3, 2e4, -1.1e5],
            moment_x_nm: -500.0,
        },
    ];
    let (mut aa, mut ab) = (vec![0.0; n], vec![0.0; n]);
    a.accelerations(&d, &v, &loads, &mut aa);
    b.accelerations(&d, &v, &loads, &mut ab);
    let scale = aa.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for i in 0..n {
        assert!(
            (aa[i] - ab[i]).abs() < 1e-9 * scale,
            "dof {i}: {} vs {}",
            aa[i],
            ab[i]
        );
    }
}

/// Each load component drives its own family: a lateral force moves the rail laterally,
/// a moment rolls it, a longitudinal force pushes it along; statics by the same solver.
#[test]
fn load_components_reach_their_families() {
    let p = TrackParams::default();
    let len = p.track_length_m(0.0, 10.0).unwrap();
    let mut t = ModalTrack::new(&p, len).unwrap();
    let n = t.n_dof();
    let x = len / 2.0;
    let loads = [RailLoad {
        wheel: 0,
        side: Side::Left,
        x_m: x,
        force_n: [1e4, 2e4, -1e5],
        moment_x_nm: 1e3,
    }];
    let (mut d, mut v) = (vec![0.0; n], vec![0.0; n]);
    t.initial_state(&loads, &mut d, &mut v).unwrap();
    let pl = t.rail_point(&d, &v, 0, Side::Left, x);
    let pr = t.rail_point(&d, &v, 0, Side::Right, x);
    println!("{pl:?}\n{pr:?}");
    assert!(pl.z_m < 0.0 && pl.y_m > 0.0 && pl.x_m > 0.0);
    assert!(
        pl.z_m.abs() > 10.0 * pr.z_m.abs(),
        "the load is on the left rail"
    );
    // longitudinal: fasteners in parallel springs to ground, stiffness ≈ 2√(EA k_x/s)
    let r = t.rail_properties();
    let kx = 2.0
        * (r.young_modulus_pa * r.area_m2 * p.pad_longitudinal_stiffness_n_per_m
            / p.sleeper_spacing_m)
            .sqrt();
    // rod on a Winkler foundation (smeared): within 5 % (discreteness for λ s ≪ 1, λ = 0.13/m)
    assert!(
        (1e4 / pl.x_m / kx - 1.0).abs() < 0.05,
        "{} vs {kx}",
        1e4 / pl.x_m
    );
    // equilibrium: accelerations vanish
    let mut acc = vec![0.0; n];
    t.accelerations(&d, &v, &loads, &mut acc);
    let mut acc0 = vec![0.0; n];
    t.accelerations(&vec![0.0; n], &v, &loads, &mut acc0);
    let s0 = acc0.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(acc.iter().all(|a| a.abs() < 1e-8 * s0));
}

/// `check_time_step` accepts the step the cut-off allows and rejects a larger one,
/// naming `time_step_s` and the largest step that would do.
#[test]
fn time_step_check_names_the_step() {
    // the default 2 kHz cut-off takes Zhai's usual 1e-4 s
    let d = ModalTrack::new(&TrackParams::default(), 60.0).unwrap();
    assert!(d.check_time_step(1e-4).is_ok());
    let p = TrackParams {
        cutoff_frequency_hz: 3000.0,
        ..TrackParams::default()
    };
    let t = ModalTrack::new(&p, 60.0).unwrap();
    let f = t.highest_frequency_hz();
    assert!((3000.0..3100.0).contains(&f), "{f}");
    assert!(t.check_time_step(5e-5).is_ok());
    let e = t.check_time_step(1e-4).unwrap_err();
    assert_eq!(e.key, "time_step_s");
    assert!(
        e.allowed.contains("7.3") && e.allowed.contains("e-5"),
        "{}",
        e.allowed
    );
    let b = ModalTrack::new(&TrackParams::benchmark_vertical(), 71.4).unwrap();
    assert!(b.check_time_step(1e-4).is_ok());
}

/// Bad input is an error naming the key, never a panic.
#[test]
fn bad_input_is_an_error() {
    let mut p = TrackParams::default();
    p.ballast_mass_kg = -1.0;
    assert!(
        matches!(ModalTrack::new(&p, 60.0), Err(polywear_track::TrackError::Param(e)) if e.key == "ballast_mass_kg")
    );
    let p = TrackParams::default();
    assert!(ModalTrack::new(&p, -3.0).is_err());
    let mut p = TrackParams::default();
    p.n_rails = 1;
    assert_eq!(p.validate().unwrap_err().key, "n_rails");
}

/// `rail_point` (four interleaved rotation recurrences) against the direct sums
/// `Σ q_k √(2/(μL)) sin(kπx/L)` and the slope `Σ q_k √(2/(μL)) (kπ/L) cos(kπx/L)` with
/// libm sin/cos for every mode: same sums, recurrence error ~ (N/4)·ε, tolerance 1e-10 of
/// Σ|terms|. Also checks the load projection (accelerations with and without one load
/// differ by F φ_k(x) on each mode).
#[test]
fn rail_point_and_load_projection_match_direct_sums() {
    let p = TrackParams::default();
    let mut t = ModalTrack::new(&p, 60.0).unwrap();
    let n = t.n_dof();
    let d = pseudo_state(n, 3, 1e-4);
    let v = pseudo_state(n, 9, 1e-2);
    let l = t.length_m();
    let r = *t.rail_properties();
    let lay = t.layout().clone();
    let direct = |range: std::ops::Range<usize>, q: &[f64], mu: f64, x: f64| {
        let norm = (2.0 / (mu * l)).sqrt();
        let (mut a, mut slope, mut mag) = (0.0, 0.0, 0.0);
        for (k, i) in range.enumerate() {
            let kk = (k + 1) as f64 * std::f64::consts::PI / l;
            a += q[i] * norm * (kk * x).sin();
            slope += q[i] * norm * kk * (kk * x).cos();
            mag += (q[i] * norm).abs() * (1.0 + kk);
        }
        (a, slope, mag)
    };
    let rho_i0 = r.density_kg_per_m3 * r.polar_inertia_m4;
    for &x in &[0.37, 13.1, 29.99, 47.3] {
        for side in Side::BOTH {
            let rp = t.rail_point(&d, &v, 0, side, x);
            let rb = &lay.rails[side.index()];
            let (z, sz, mz) = direct(rb.vertical.clone(), &d, r.mass_kg_per_m, x);
            let (vz, _, mvz) = direct(rb.vertical.clone(), &v, r.mass_kg_per_m, x);
            let (y, sy, my) = direct(rb.lateral.clone(), &d, r.mass_kg_per_m, x);
            let (phi, _, mphi) = direct(rb.torsion.clone(), &d, rho_i0, x);
            let (u, _, mu) = direct(rb.longitudinal.clone(), &d, r.mass_kg_per_m, x);
            assert!((rp.z_m - z).abs() < 1e-10 * mz);
            assert!((rp.vz_m_s - vz).abs() < 1e-10 * mvz);
            assert!((rp.slope_z - sz).abs() < 1e-10 * mz);
            assert!((rp.y_m - y).abs() < 1e-10 * my);
            assert!((rp.slope_y - sy).abs() < 1e-10 * my);
            assert!((rp.roll_rad - phi).abs() < 1e-10 * mphi);
            assert!((rp.x_m - u).abs() < 1e-10 * mu);
        }
    }
    // load projection
    let x = 21.7;
    let f = -1.0e5;
    let (mut a0, mut a1) = (vec![0.0; n], vec![0.0; n]);
    t.accelerations(&d, &v, &[], &mut a0);
    t.accelerations(&d, &v, &[RailLoad::vertical(0, Side::Right, x, f)], &mut a1);
    let norm = (2.0 / (r.mass_kg_per_m * l)).sqrt();
    for (k, i) in lay.rails[1].vertical.clone().enumerate() {
        let kk = (k + 1) as f64 * std::f64::consts::PI / l;
        assert!(((a1[i] - a0[i]) - f * norm * (kk * x).sin()).abs() < 1e-9 * (f * norm).abs());
    }
    for i in lay.rails[0].vertical.clone() {
        assert_eq!(a1[i], a0[i]);
    }
}

/// The free helpers for `polywear modes`: the 60-span track gives the same local
/// quantities as the 71.4 m benchmark track (P2 within 1 %: the static shape decays as
/// e^{−βx} with β ≈ 1.15/m, so the beam length does not matter beyond a few metres).
#[test]
fn track_frequencies_helpers() {
    let p = TrackParams::benchmark_vertical();
    let f = polywear_track::track_frequencies(&p).unwrap();
    assert!((f.pinned_pinned_hz - 1442.1).abs() < 0.1);
    assert_eq!(
        f.pinned_pinned_model_hz
            .map(|v| (v - f.pinned_pinned_hz).abs() < 1e-9),
        Some(true)
    );
    let p2 = polywear_track::p2_resonance_hz(&p, 1400.0).unwrap();
    let mut t = ModalTrack::new(&p, 71.4).unwrap();
    let p2b = t.p2_resonance_hz(1400.0, 36.0, &[Side::Left]).unwrap();
    assert!((p2 / p2b - 1.0).abs() < 0.01, "{p2} vs {p2b}");
    assert!(polywear_track::p2_resonance_hz(&p, -1.0).is_err());
}

/// `rail_point` keeps sin/cos tables of the last 16 points: with 40 points visited in three
/// different orders (so tables are both reused and replaced), every evaluation must give
/// the bits of the first one, and the accelerations (which use the same tables for the
/// loads) must not depend on what `rail_point` evaluated before. The first pass itself is
/// checked against the direct sum Σ q_k φ_k(x) with libm sines (1e-10 of Σ|terms|, as in
/// `rail_point_and_load_projection_match_direct_sums`).
#[test]
fn rail_point_tables_reused_only_for_their_point() {
    let p = TrackParams::default();
    let mut t = ModalTrack::new(&p, 30.0).unwrap();
    let n = t.n_dof();
    let d = pseudo_state(n, 4, 1e-4);
    let v = pseudo_state(n, 8, 1e-2);
    let l = t.length_m();
    let m = t.rail_properties().mass_kg_per_m;
    let rb = t.layout().rails[1].vertical.clone();
    let xs: Vec<f64> = (0..40).map(|i| 0.3 + 0.71 * i as f64).collect();
    let first: Vec<_> = xs
        .iter()
        .map(|&x| t.rail_point(&d, &v, 0, Side::Right, x))
        .collect();
    let norm = (2.0 / (m * l)).sqrt();
    for (&x, p) in xs.iter().zip(&first) {
        let (mut z, mut mag) = (0.0, 0.0);
        for (k, i) in rb.clone().enumerate() {
            let s = ((k + 1) as f64 * std::f64::consts::PI * x / l).sin();
            z += d[i] * norm * s;
            mag += (d[i] * norm).abs();
        }
        assert!((p.z_m - z).abs() < 1e-10 * mag, "x = {x}");
    }
    let orders: [Vec<usize>; 2] = [
        (0..40).rev().collect(),
        (0..40).map(|i| (i * 7) % 40).collect(),
    ];
    for order in &orders {
        for &i in order {
            assert_eq!(
                t.rail_point(&d, &v, 0, Side::Right, xs[i]),
                first[i],
                "x = {}",
                xs[i]
            );
        }
    }
    let load = [RailLoad::vertical(0, Side::Left, 11.3, -1e5)];
    let mut fresh = ModalTrack::new(&p, 30.0).unwrap();
    let (mut a0, mut a1) = (vec![0.0; n], vec![0.0; n]);
    fresh.accelerations(&d, &v, &load, &mut a0);
    t.accelerations(&d, &v, &load, &mut a1);
    assert_eq!(a0, a1);
}

/// `point_inverse_mass` (closed form of Σ sin²kθ) against what it claims to be: the
/// acceleration at the point of a unit load at the point, i.e. `add_load_accelerations`
/// of a unit load on a zero vector projected back with `rail_point` (the velocity slot
/// carries the accelerations). Both are sums of ~10³ positive terms of similar size, so
/// they agree to 1e-12 relative; one direction at a time, so the directions' independence
/// is checked too (a load in one family leaves the other projections at 0). Also the
/// lumped track (a division by each DOF's mass, exact to 1e-15). `project_point`, the
/// dedicated projection, against `rail_point`'s sums to 1e-12 of the inverse mass.
#[test]
fn point_inverse_mass_is_the_projected_unit_load() {
    let p = TrackParams::default();
    let len = p.track_length_m(12.0, 20.0).unwrap();
    let mut t = ModalTrack::new(&p, len).unwrap();
    let n = t.n_dof();
    let zero = vec![0.0; n];
    for (x, side) in [
        (17.3, Side::Left),
        (0.3 * len, Side::Right),
        (len - 0.7, Side::Left),
    ] {
        let im = t.point_inverse_mass(0, side, x);
        assert!(im.iter().all(|&m| m > 0.0), "{im:?}");
        for dir in 0..4 {
            let acc = unit_load_accelerations(&mut t, side, x, dir);
            let rp = t.rail_point(&zero, &acc, 0, side, x);
            let proj = [rp.vx_m_s, rp.vy_m_s, rp.vz_m_s, rp.roll_rate_rad_s];
            // the dedicated projection (one dot product per family) is the same sum
            let pp = t.project_point(&acc, 0, side, x);
            for k in 0..4 {
                assert!(
                    (pp[k] - proj[k]).abs() <= 1e-12 * im[k],
                    "x {x} dir {dir} k {k}"
                );
            }
            for k in 0..4 {
                if k == dir {
                    let rel = (proj[k] - im[k]).abs() / im[k];
                    assert!(rel < 1e-12, "x {x} dir {dir}: {} vs {}", proj[k], im[k]);
                } else {
                    assert_eq!(proj[k], 0.0, "x {x}: load {dir} moved direction {k}");
                }
            }
            // the other rail does not move
            let os = if side == Side::Left {
                Side::Right
            } else {
                Side::Left
            };
            let other = t.rail_point(&zero, &acc, 0, os, x);
            assert_eq!(
                [
                    other.vx_m_s,
                    other.vy_m_s,
                    other.vz_m_s,
                    other.roll_rate_rad_s
                ],
                [0.0; 4]
            );
        }
    }
    // lumped: 1/m of the rail body's DOFs
    let mut l = polywear_track::lumped::LumpedTrack::new(&p, &[Side::Left, Side::Right]).unwrap();
    let nl = l.n_dof();
    let im = l.point_inverse_mass(1, Side::Right, 5.0);
    let mut acc = vec![0.0; nl];
    let load = RailLoad {
        wheel: 1,
        side: Side::Right,
        x_m: 5.0,
        force_n: [0.0, 2.0, 3.0],
        moment_x_nm: 5.0,
    };
    l.add_load_accelerations(&[load], &mut acc);
    let rp = l.rail_point(&vec![0.0; nl], &acc, 1, Side::Right, 5.0);
    assert!((rp.vy_m_s - 2.0 * im[1]).abs() <= 1e-15 * rp.vy_m_s.abs());
    assert!((rp.vz_m_s - 3.0 * im[2]).abs() <= 1e-15 * rp.vz_m_s.abs());
    assert!((rp.roll_rate_rad_s - 5.0 * im[3]).abs() <= 1e-15 * rp.roll_rate_rad_s.abs());
    assert_eq!(im[0], 0.0);
}

/// `cross_inverse_mass` (closed form of Σ sin kθ_a sin kθ_b by the Dirichlet sum) against
/// the acceleration at point b of a unit load at point a, projected with `project_point`:
/// both are sums of ~10³ terms of either sign; the tolerance 1e-11 of the self term is
/// rounding of that size (the cross term itself can be ~1 % of the self term). Checked for
/// wheelbase-like separations (2.8 m, 9 m), neighbouring points (1 mm: close to the point
/// term), symmetry, and the same point (equal to `point_inverse_mass`). The lumped
/// track: the same body gives its point term, another wheel's body zero.
#[test]
fn cross_inverse_mass_is_the_projected_unit_load_elsewhere() {
    let p = TrackParams::default();
    let len = p.track_length_m(12.0, 20.0).unwrap();
    let mut t = ModalTrack::new(&p, len).unwrap();
    let side = Side::Left;
    let xa = 0.4 * len;
    for xb in [xa + 2.8, xa - 9.0, xa + 0.001, xa, 1.0] {
        let w = t.cross_inverse_mass(side, 0, xa, 2, xb);
        let w_sym = t.cross_inverse_mass(side, 2, xb, 0, xa);
        let self_a = t.point_inverse_mass(0, side, xa);
        for dir in 0..4 {
            let acc = unit_load_accelerations(&mut t, side, xa, dir);
            let proj = t.project_point(&acc, 2, side, xb)[dir];
            assert!(
                (proj - w[dir]).abs() <= 1e-11 * self_a[dir],
                "xb {xb} dir {dir}: {proj} vs {}",
                w[dir]
            );
            assert!((w[dir] - w_sym[dir]).abs() <= 1e-12 * self_a[dir]);
            if xb == xa {
                assert!((w[dir] - self_a[dir]).abs() <= 1e-12 * self_a[dir]);
            }
            if (xb - xa).abs() < 0.01 {
                // 1 − Σ cos(kΔx)/n ≈ (k_max Δx)²/6 < 3e-4 for the ≤ 600 modes per family
                // on this ~50 m beam
                let rel = (w[dir] - self_a[dir]).abs() / self_a[dir];
                assert!(rel <= 1e-3, "dir {dir}: {rel}");
            }
        }
    }
    let l = polywear_track::lumped::LumpedTrack::new(&p, &[Side::Left, Side::Right]).unwrap();
    assert_eq!(
        l.cross_inverse_mass(Side::Right, 1, 5.0, 1, 5.0),
        l.point_inverse_mass(1, Side::Right, 5.0)
    );
    assert_eq!(l.cross_inverse_mass(Side::Right, 1, 5.0, 3, 7.8), [0.0; 4]);
}

/// The track's accelerations under a unit load at `x_m` on `side` (wheel 0) in direction
/// `dir` (0–2 force x, y, z; 3 the moment about x), from rest.
fn unit_load_accelerations(t: &mut ModalTrack, side: Side, x_m: f64, dir: usize) -> Vec<f64> {
    let mut f = [0.0; 3];
    let mut mx = 0.0;
    if dir < 3 {
        f[dir] = 1.0;
    } else {
        mx = 1.0;
    }
    let load = RailLoad {
        wheel: 0,
        side,
        x_m,
        force_n: f,
        moment_x_nm: mx,
    };
    let mut acc = vec![0.0; t.n_dof()];
    t.add_load_accelerations(&[load], &mut acc);
    acc
}
