//! Profiles: built-ins against their published definitions and against the Manchester
//! benchmark file, file parsing and its error messages, smoothing of noisy data.

use polywear_contact::params::ContactError;
use polywear_contact::profile::{Profile, ProfileFileOptions, ProfileKind};

const MBENCH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/mbench_data/");

fn mbench_available() -> bool {
    std::path::Path::new(MBENCH)
        .join("MBench_S1002_v3.prw")
        .exists()
}

/// The built-in S1002 (from the published section polynomials) against CONTACT's
/// Manchester-benchmark S1002 point file (Simpack .prw with mirror.y = 1, inversion = 1):
/// both describe the same standard profile. On the tread and flange root (−35 … +50 mm,
/// point spacing ≤ 0.4 mm on smooth sections) they agree to the file's 8-digit precision:
/// tolerance 0.5 µm. On the flange (−65 … −35 mm, slopes up to 2.7 and section junctions
/// where the curvature jumps) the smoothed fit of 0.39 mm-spaced points deviates by up to
/// ~2 µm at the junctions: tolerance 3 µm there (far below any contact approach).
#[test]
fn profile_s1002_matches_mbench_point_file() {
    assert!(mbench_available(), "test data missing: {MBENCH}");
    let s = Profile::builtin("S1002").unwrap();
    let p = Profile::load(
        &std::path::Path::new(MBENCH).join("MBench_S1002_v3.prw"),
        ProfileKind::Wheel,
        &ProfileFileOptions::default(),
    )
    .unwrap();
    let (mut tread, mut flange): (f64, f64) = (0.0, 0.0);
    let mut y = -0.065;
    while y <= 0.050 {
        let d = (s.value_m(y) - p.value_m(y)).abs();
        if y >= -0.035 {
            tread = tread.max(d);
        } else {
            flange = flange.max(d);
        }
        y += 0.1e-3;
    }
    assert!(
        tread < 0.5e-6,
        "tread: max difference {:.3} µm",
        tread * 1e6
    );
    assert!(
        flange < 3e-6,
        "flange: max difference {:.3} µm",
        flange * 1e6
    );
}

/// Section check values of parameters.md §3 (flange height 28 mm at y = −55 mm, −2.636 mm
/// at the field end) and tangent/slope continuity of the analytic pieces (the section
/// junctions are tangent in the standard: across each, the slope change over 0.1 mm equals
/// the curvature integral within 6e-3, the grid's smearing of a curvature jump; below).
#[test]
fn profile_s1002_check_values_and_continuity() {
    let s = Profile::builtin("S1002").unwrap();
    assert!(s.value_m(0.0).abs() < 1e-9);
    assert!((s.value_m(-0.055) - 0.028).abs() < 2e-6);
    assert!((s.value_m(0.060) + 0.002636).abs() < 1e-6);
    for yj in [
        -62.764705882,
        -49.662510381,
        -39.764473993,
        -38.426669071,
        -35.0,
        -26.0,
        32.15796,
    ] {
        let y = yj * 1e-3;
        let (pa, pb) = (s.eval(y - 0.05e-3), s.eval(y + 0.05e-3));
        // a tangent junction: the slope change over 0.1 mm is the curvature integral,
        // ≈ 0.1 mm × mean z''. Where z'' jumps (R13 arc, 1.9 /mm, against the straight
        // section E) the 0.02 mm grid and its central differences smear the jump over one
        // cell, leaving ≈ 0.02 mm × 1.9/mm ≈ 4e-3: tolerance 6e-3. A real kink of the
        // definition would also break the point-file comparison above.
        let expect = 0.05e-3 * (pa.second_derivative_1pm + pb.second_derivative_1pm);
        let resid = (pb.slope - pa.slope - expect).abs();
        assert!(resid < 6e-3, "slope jump at {yj}: residual {resid}");
    }
}

/// 60E1: crown at 0 with curvature −1/300 mm; head width 72.0 mm at the R13/side tangent
/// (EN 13674-1 construction, parameters.md §3); CHN60 built with the same arcs reaches
/// 36.5 mm half-width (73 mm head) at the corresponding tangent point.
#[test]
fn profile_rail_heads() {
    let r = Profile::builtin("60E1").unwrap();
    assert_eq!(r.kind(), ProfileKind::Rail);
    let p = r.eval(0.0);
    assert!(p.z_m.abs() < 1e-12);
    // crown curvature −1/0.3 m⁻¹: central-difference second derivative of an exact arc
    assert!(
        (p.second_derivative_1pm + 1.0 / 0.3).abs() < 1e-3,
        "{}",
        p.second_derivative_1pm
    );
    // the head is 72.0 mm wide at the R13/side tangent depth −14.300 mm (the side is steep,
    // so test the width at that depth: bisection on z(y) = −14.3 mm, tolerance 5 µm)
    let width_at = |p: &Profile, z: f64| {
        let (mut lo, mut hi) = (0.030, 0.0375);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if p.value_m(m) > z {
                lo = m
            } else {
                hi = m
            }
        }
        lo + hi
    };
    assert!(
        (width_at(&r, -0.0143) - 0.072).abs() < 5e-6,
        "{}",
        width_at(&r, -0.0143)
    );
    // CHN60: symmetric, and 73 mm wide at the R13 / 1:20 tangent point. (The width at the
    // tangent depth by bisection, as for 60E1, would find y = 36.5 mm by construction; the
    // slopes on either side locate the tangent point instead: on the 1:20 side face beyond
    // it the slope is −20, 0.2 mm inside it on the R13 arc it is far from −20.)
    let c = Profile::builtin("CHN60").unwrap();
    assert!((c.value_m(0.0365) - c.value_m(-0.0365)).abs() < 1e-12);
    assert!((c.eval(0.0367).slope + 20.0).abs() < 1e-6);
    assert!((c.eval(0.0363).slope + 20.0).abs() > 1.0);
    assert!(Profile::builtin("JM3").is_err());
}

fn parse(text: &str) -> Result<Profile, ContactError> {
    Profile::parse(
        text,
        "test.txt",
        ProfileKind::Rail,
        &ProfileFileOptions::default(),
    )
}

fn line_of(e: ContactError) -> (Option<usize>, String) {
    match e {
        ContactError::Profile {
            line,
            message,
            file,
        } => {
            assert_eq!(file, "test.txt");
            (line, message)
        }
        other => panic!("unexpected error {other:?}"),
    }
}

/// Two-column text with a header and comments: parsed, z negated for a rail (Simpack
/// convention, z down), mm → m.
#[test]
fn profile_two_column_text() {
    let mut t = String::from("# a rail profile\ny_mm z_mm\n");
    for i in 0..=40 {
        let y = -20.0 + i as f64;
        t += &format!("{y} {}  % comment\n", y * y / 600.0);
    }
    let p = parse(&t).unwrap();
    assert!((p.value_m(0.010) + 0.1e-3 / 0.6).abs() < 1e-7);
}

/// Errors name the file and the line (non-numeric, non-monotonic) or say "too short".
#[test]
fn profile_file_errors() {
    let (l, m) = line_of(parse("0 0\n1 0\n2 x\n").unwrap_err());
    assert_eq!(l, Some(3), "{m}");
    let mut t = String::new();
    for i in 0..12 {
        t += &format!("{} 0\n", if i == 7 { 3.0 } else { i as f64 });
    }
    let (l, m) = line_of(parse(&t).unwrap_err());
    assert_eq!(l, Some(8), "{m}");
    assert!(m.contains("monotonic"), "{m}");
    let (l, m) = line_of(parse("0 0\n1 0\n2 0\n").unwrap_err());
    assert_eq!(l, None);
    assert!(m.contains("too short"), "{m}");
    let e = Profile::load(
        std::path::Path::new("/nonexistent/p.txt"),
        ProfileKind::Wheel,
        &ProfileFileOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("/nonexistent/p.txt"));
}

/// Simpack flags: a wheel file with mirror.y = 1 and reversed order gives the same
/// profile as the plain two-column file of the mirrored points.
#[test]
fn profile_simpack_flags() {
    let pts: Vec<(f64, f64)> = (0..=60)
        .map(|i| (-30.0 + i as f64, 0.001 * (i as f64 - 20.0).powi(2)))
        .collect();
    let mut sp = String::from("header.begin\n type = 1\nheader.end\nspline.begin\n mirror.y = 1\n inversion = 1\n units.len.f = 1000.\n point.begin\n");
    for &(y, z) in pts.iter().rev() {
        sp += &format!("{} {}\n", -y, z);
    }
    sp += " point.end\nspline.end\n";
    let mut plain = String::new();
    for &(y, z) in &pts {
        plain += &format!("{y} {z}\n");
    }
    let o = ProfileFileOptions::default();
    let a = Profile::parse(&sp, "a.prw", ProfileKind::Wheel, &o).unwrap();
    let b = Profile::parse(&plain, "b.txt", ProfileKind::Wheel, &o).unwrap();
    for y in [-0.025, -0.01, 0.0, 0.012, 0.025] {
        assert!((a.value_m(y) - b.value_m(y)).abs() < 1e-12);
    }
}

/// Noisy measured data: a 300 mm arc sampled every 0.1 mm with ±2 µm uniform noise
/// (σ = 1.15 µm, a good laser profilometer), smoothing half-window 3 mm. A weighted local
/// quadratic over ±h with N points has σ(z'') ≈ 7σ/(√N h²) (uniform weights; tricube
/// roughly doubles it): ≈ 0.15 1/m here, 4–5 % of 1/0.3 m, so the worst of 41 correlated
/// samples stays below 20 %; the value error stays below the noise amplitude (2 µm). The
/// minimum 7-point fit (no smoothing) must be at least twice as bad in curvature: the
/// smoothing is what makes curvatures of measured data usable. Deterministic pseudo-noise.
#[test]
fn profile_noisy_data_smoothing() {
    let mut state: u64 = 12345;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut t = String::new();
    for i in 0..=600 {
        let y = -30.0 + 0.1 * i as f64;
        let z = 300.0 - (300.0f64 * 300.0 - y * y).sqrt(); // depth, z down
        t += &format!("{y} {}\n", z + 0.002 * rnd());
    }
    let smooth = Profile::parse(
        &t,
        "n.txt",
        ProfileKind::Rail,
        &ProfileFileOptions {
            smoothing_length_m: 3.0e-3,
            ..Default::default()
        },
    )
    .unwrap();
    let raw = Profile::parse(
        &t,
        "n.txt",
        ProfileKind::Rail,
        &ProfileFileOptions {
            smoothing_length_m: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    let mut worst_s: f64 = 0.0;
    let mut worst_r: f64 = 0.0;
    let mut worst_z: f64 = 0.0;
    for k in 0..=40 {
        let y = -0.02 + 1e-3 * k as f64;
        let exact_z = -(0.3 - (0.09 - y * y).sqrt());
        worst_z = worst_z.max((smooth.value_m(y) - exact_z).abs());
        let ks = smooth.eval(y).curvature_1pm();
        let kr = raw.eval(y).curvature_1pm();
        worst_s = worst_s.max((ks + 1.0 / 0.3).abs() * 0.3);
        worst_r = worst_r.max((kr + 1.0 / 0.3).abs() * 0.3);
    }
    assert!(worst_z < 2e-6, "value error {worst_z}");
    assert!(worst_s < 0.20, "smoothed curvature error {worst_s}");
    assert!(
        worst_r > 2.0 * worst_s,
        "raw {worst_r} vs smoothed {worst_s}"
    );
}
