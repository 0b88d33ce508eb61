//! Contact geometry: equivalent conicity (analytic cone, S1002/60E1), the table against the
//! exact search, side symmetry and sign conventions, the sampled gap.

use polywear_common::Side;
use polywear_contact::geometry::{
    ContactGeometryTable, GapSamples, WheelRailPair, WheelsetSetup, Which,
};
use polywear_contact::profile::{Profile, ProfileKind};

fn s1002_setup() -> WheelsetSetup {
    WheelsetSetup {
        nominal_radius_m: 0.46,
        ..WheelsetSetup::default()
    }
}

fn cone(gamma: f64) -> Profile {
    // radius decreasing outward with slope γ over ±60 mm (no flange)
    let pts: Vec<(f64, f64)> = (0..=120)
        .map(|i| {
            let y = -0.06 + 1e-3 * i as f64;
            (y, -gamma * y)
        })
        .collect();
    Profile::from_points("cone", ProfileKind::Wheel, &pts, 0.0).unwrap()
}

/// A conical wheel (straight profile of slope γ) on a convex rail keeps its contact where
/// the rail slope equals γ, so r_left − r_right = 2γ y exactly and the harmonic
/// linearisation returns γ. Tolerance 1e-5 relative (contact-point refinement to ~1e-9 m
/// and the 128-point periodic quadrature, exact for this odd-linear Δr).
#[test]
fn geometry_conical_wheel_conicity() {
    let rail = Profile::builtin("60E1").unwrap();
    for gamma in [0.025, 0.05, 0.1] {
        let pair = WheelRailPair::new(&cone(gamma), &rail, &s1002_setup()).unwrap();
        for amp in [1e-3, 3e-3, 5e-3] {
            let c = pair.equivalent_conicity(amp).unwrap();
            assert!(
                (c / gamma - 1.0).abs() < 1e-5,
                "gamma {gamma}, amplitude {amp}: {c}"
            );
        }
        // and the contact angle is the cone angle
        let g = pair.contact(0.0, 0.0).unwrap();
        assert!(
            (g.contact_angle_rad - gamma.atan()).abs() < 1e-6,
            "{}",
            g.contact_angle_rad
        );
    }
}

/// S1002 (r0 = 0.46 m) on 60E1 at 1/40, gauge 1435 mm, flange-back distance 1360 mm:
/// the UIC 519-style figure at ŷ = 3 mm (harmonic linearisation, roll neglected).
/// We measured 0.176. No published figure for exactly this pair and method could be
/// retrieved with the tools available for this work; values quoted for new S1002/60E1
/// 1:40 on standard gauge are of the order 0.15–0.25 (unverified recollection), and the
/// well-known contact jump of this pair makes the small-amplitude conicity high. The test
/// therefore pins our own value (±2 %: it changes if the profiles, the gauge placement
/// or the search change) and checks it lies in that plausible range.
#[test]
fn geometry_s1002_60e1_conicity() {
    let pair = WheelRailPair::new(
        &Profile::builtin("S1002").unwrap(),
        &Profile::builtin("60E1").unwrap(),
        &s1002_setup(),
    )
    .unwrap();
    let c3 = pair.equivalent_conicity(3e-3).unwrap();
    assert!(c3 > 0.15 && c3 < 0.25, "{c3}");
    assert!((c3 / 0.1755 - 1.0).abs() < 0.02, "{c3}");
}

/// The table against the exact search at off-node positions. `wheel_centre_drop_m` is
/// continuous (the minimum of smooth functions) with slope tan γ in the table's lateral
/// coordinate u' = u + r0 sin θ. Between nodes Δu' = 0.1 mm apart its linear interpolation
/// errs by at most Δu'·|Δ tan γ|/4 where the contact point jumps (a kink of the minimum in
/// mid-cell) and by Δu'²/8·|drop''| ≪ 1 µm elsewhere; on this pair below u' = 6 mm the
/// largest jump is tread → flange root at u ≈ 5.5 mm, γ 0.12 → 0.37 (Δ tan γ ≈ 0.27):
/// 6.8 µm. The roll nodes (2.5 mrad) add only the profile tilt, second order (< 1 µm).
/// Tolerance 7 µm over |y| ≤ 5 mm, |φ| ≤ 2 mrad (|u'| ≤ 5.9 mm).
#[test]
fn geometry_table_matches_exact_search() {
    let setup = WheelsetSetup {
        lateral_range_m: 0.008,
        lateral_steps: 161,
        ..s1002_setup()
    };
    let t0 = std::time::Instant::now();
    let table = ContactGeometryTable::build(
        &Profile::builtin("S1002").unwrap(),
        &Profile::builtin("60E1").unwrap(),
        &setup,
    )
    .unwrap();
    eprintln!(
        "table build ({:?} nodes): {:?}",
        table.dimensions(),
        t0.elapsed()
    );
    let mut worst: f64 = 0.0;
    for k in 0..97 {
        let y = -0.005 + 0.010 * (k as f64 * 0.6180339887).fract();
        let phi = -0.002 + 0.004 * (k as f64 * 0.4142135623).fract();
        for side in Side::BOTH {
            let g = table.lookup(y, phi, side);
            let e = table
                .pair()
                .contact(side.sign() * y, side.sign() * phi)
                .unwrap();
            worst = worst.max((g.wheel_centre_drop_m - e.wheel_centre_drop_m).abs());
        }
    }
    assert!(worst < 7e-6, "worst drop error {worst}");
    eprintln!("worst drop interpolation error {:.2} µm", worst * 1e6);
}

/// Sign conventions of the lookup (interfaces.md): left/right mirror symmetry, drop 0 at
/// the nominal centred position, flange contact with a large positive contact angle on
/// either side, and positive shift of the left wheelset raising the left wheel.
#[test]
fn geometry_lookup_conventions() {
    let setup = WheelsetSetup {
        lateral_range_m: 0.010,
        lateral_steps: 101,
        roll_steps: 3,
        ..s1002_setup()
    };
    let table = ContactGeometryTable::build(
        &Profile::builtin("S1002").unwrap(),
        &Profile::builtin("60E1").unwrap(),
        &setup,
    )
    .unwrap();
    let c = table.lookup(0.0, 0.0, Side::Left);
    assert!(c.wheel_centre_drop_m.abs() < 1e-12);
    // cant 1/40 and the S1002 tread slope put the centred contact angle near 1/40
    assert!(
        c.contact_angle_rad > 0.0 && c.contact_angle_rad < 0.06,
        "{}",
        c.contact_angle_rad
    );
    for (y, phi) in [(0.003, 0.001), (-0.0042, -0.002), (0.0075, 0.0)] {
        let l = table.lookup(y, phi, Side::Left);
        let r = table.lookup(-y, -phi, Side::Right);
        assert_eq!(l, r);
    }
    let fl = table.lookup(0.009, 0.0, Side::Left);
    let fr = table.lookup(-0.009, 0.0, Side::Right);
    assert!(
        fl.contact_angle_rad > 0.8 && fr.contact_angle_rad > 0.8,
        "{} {}",
        fl.contact_angle_rad,
        fr.contact_angle_rad
    );
    assert!(
        fl.wheel_centre_drop_m > 1e-3,
        "flange climbing raises the wheel: {}",
        fl.wheel_centre_drop_m
    );
    assert!(fl.rolling_radius_m > 0.47);
    // moving the wheelset left lowers the right wheel's rolling radius on the tread
    let rr = table.lookup(0.004, 0.0, Side::Right);
    assert!(rr.rolling_radius_m < 0.46, "{}", rr.rolling_radius_m);
    assert!(rr.wheel_centre_drop_m < 0.0);
}

/// The sampled gap: non-negative, zero at the contact point (s = 0), increasing spacing,
/// and at the centre its curvature is the relative transverse curvature of the profiles
/// (gap ≈ B s² with B = (κ_w + κ_r)/2, within 2 % at |s| = 1 mm where the quadratic
/// dominates the cubic terms).
#[test]
fn geometry_sampled_gap() {
    let setup = WheelsetSetup {
        lateral_range_m: 0.004,
        lateral_steps: 41,
        roll_steps: 1,
        ..s1002_setup()
    };
    let table = ContactGeometryTable::build(
        &Profile::builtin("S1002").unwrap(),
        &Profile::builtin("60E1").unwrap(),
        &setup,
    )
    .unwrap();
    let g = table.lookup(-0.003, 0.0, Side::Left);
    let mut gap = GapSamples::with_capacity(300);
    table
        .sample_gap(
            -0.003,
            0.0,
            Side::Left,
            &g,
            Which::Primary,
            0.5e-3,
            &mut gap,
        )
        .unwrap();
    assert!(gap.s_m.windows(2).all(|w| w[1] > w[0]));
    assert!(gap.gap_m.iter().all(|&v| v >= 0.0));
    let k0 = gap.s_m.iter().position(|&s| s.abs() < 1e-12).unwrap();
    assert!(gap.gap_m[k0] < 1e-9, "{}", gap.gap_m[k0]);
    let b = 0.5 * (g.wheel_transverse_curvature_1pm + g.rail_transverse_curvature_1pm);
    let k1 = gap
        .s_m
        .iter()
        .position(|&s| (s - 1e-3).abs() < 1e-9)
        .unwrap();
    let km = gap
        .s_m
        .iter()
        .position(|&s| (s + 1e-3).abs() < 1e-9)
        .unwrap();
    let est = 0.5 * (gap.gap_m[k1] + gap.gap_m[km]) / 1e-6;
    assert!((est / b - 1.0).abs() < 0.02, "gap curvature {est} vs B {b}");
    // the second contact point can be sampled exactly when the lookup has one
    let second = table.sample_gap(-0.003, 0.0, Side::Left, &g, Which::Second, 0.5e-3, &mut gap);
    assert_eq!(second.is_ok(), g.second.is_some(), "{second:?}");
}

/// The precomputed node gap (`gap_nearest`) is the exact sampled gap at that node: at a
/// node position it equals `sample_gap` (same code path; the node's shift is computed as
/// u0 + i·du, which differs from the literal position by round-off only: 1e-12 m).
#[test]
fn geometry_gap_nearest_is_node_gap() {
    let setup = WheelsetSetup {
        lateral_range_m: 0.004,
        lateral_steps: 41,
        roll_steps: 1,
        ..s1002_setup()
    };
    let table = ContactGeometryTable::build(
        &Profile::builtin("S1002").unwrap(),
        &Profile::builtin("60E1").unwrap(),
        &setup,
    )
    .unwrap();
    for (y, side) in [(-0.003, Side::Left), (0.0012, Side::Right)] {
        let g = table.lookup(y, 0.0, side);
        let mut gap = GapSamples::with_capacity(300);
        table
            .sample_gap(y, 0.0, side, &g, Which::Primary, 0.5e-3, &mut gap)
            .unwrap();
        let n = table
            .gap_nearest(y + 0.02e-3, 0.0, side, Which::Primary)
            .unwrap();
        assert_eq!(n.s_m.len(), gap.s_m.len());
        for k in 0..n.s_m.len() {
            assert!((n.s_m[k] - gap.s_m[k]).abs() < 1e-12);
            assert!((n.gap_m[k] - gap.gap_m[k]).abs() < 1e-12);
        }
    }
}

/// The two-point lookup (`lookup_two_point`) on S1002-D1250 / CHN60 (1:40, the dynamics'
/// profiles), left wheel, at roll 0 (a table node) and 1.3 mrad (between nodes), over
/// shifts 3–8 mm in 1 µm steps, where the flange root comes in beside the tread:
/// - the second point's extra gap is never negative (the primary is the lower point);
/// - a wheel held 60 µm below the touch of its lowest point has the compressions
///   `δ − gap_i` of its points; their measure `Σ max(0, δ − gap_i)^{3/2}` (the Hertz load at
///   equal stiffness) changes by at most 2 % of `δ^{3/2}` per µm (a point's smooth approach
///   gives ≈ 0.8 % per µm; a point that appears or vanishes within reach jumps by up to
///   100 %; the single-point `lookup`'s nearest-node second point would, where a node
///   lacks it within reach: on these profiles it does not happen in this sweep, both give
///   about 0.5 %);
/// - against the exact search at the same positions, off the nodes, where a second point
///   is reported, the lower point's drop is within 2 µm and, where both report it within
///   reach, its extra gap within 5 µm (bilinear interpolation over 0.1 mm cells; 2 µm is
///   3 % of the static approach). (Outside the two-point region, where the contact runs up
///   the flange at 6.5–6.6 mm, both lookups' drop is up to 14 µm off the exact search at
///   the default 0.1 mm table step: the flange's own steep transition.)
#[test]
fn geometry_two_point_lookup_is_continuous_and_follows_the_exact_second_minimum() {
    let setup = WheelsetSetup {
        nominal_radius_m: 0.625,
        ..WheelsetSetup::default()
    };
    let wheel = Profile::builtin("S1002-D1250").unwrap();
    let rail = Profile::builtin("CHN60").unwrap();
    let table = ContactGeometryTable::build(&wheel, &rail, &setup).unwrap();
    let pair = WheelRailPair::new(&wheel, &rail, &setup).unwrap();
    let delta: f64 = 60e-6;
    let measure = |g: &polywear_contact::geometry::ContactPointGeometry| {
        let mut m = delta.powf(1.5);
        if let Some(s) = g.second {
            m += (delta - s.gap_offset_m).max(0.0).powf(1.5);
        }
        m
    };
    for roll in [0.0, 1.3e-3] {
        let (mut worst_two, mut worst_one) = (0.0f64, 0.0f64);
        let mut last: Option<(f64, f64)> = None;
        let (mut worst_drop, mut worst_gap, mut compared) = (0.0f64, 0.0f64, 0);
        for k in 0..=5000 {
            let y = 3e-3 + k as f64 * 1e-6;
            let g2 = table.lookup_two_point(y, roll, Side::Left);
            let g1 = table.lookup(y, roll, Side::Left);
            if let Some(s) = g2.second {
                assert!(s.gap_offset_m >= 0.0, "negative extra gap at {y}");
            }
            let (m2, m1) = (measure(&g2), measure(&g1));
            if let Some((l2, l1)) = last {
                worst_two = worst_two.max((m2 - l2).abs() / delta.powf(1.5));
                worst_one = worst_one.max((m1 - l1).abs() / delta.powf(1.5));
            }
            last = Some((m2, m1));
            if k % 37 == 0 {
                let exact = pair.contact(y, roll).unwrap();
                if g2.second.is_some() || exact.second.is_some() {
                    let e = (g2.wheel_centre_drop_m - exact.wheel_centre_drop_m).abs();
                    worst_drop = worst_drop.max(e);
                }
                if let (Some(a), Some(b)) = (g2.second, exact.second) {
                    if a.gap_offset_m < delta && b.gap_offset_m < delta {
                        worst_gap = worst_gap.max((a.gap_offset_m - b.gap_offset_m).abs());
                        compared += 1;
                    }
                }
            }
        }
        println!(
            "roll {roll}: largest change per µm of the compression measure: two-point {:.2} %, single-point lookup {:.1} %; against the exact search: drop {:.2} µm, second point's extra gap {:.2} µm ({compared} points)",
            100.0 * worst_two,
            100.0 * worst_one,
            worst_drop * 1e6,
            worst_gap * 1e6
        );
        assert!(worst_two < 0.02, "two-point measure jumps by {worst_two}");
        assert!(worst_drop < 2e-6, "drop off by {worst_drop}");
        assert!(
            compared > 0 && worst_gap < 5e-6,
            "extra gap off by {worst_gap}"
        );
    }
}
