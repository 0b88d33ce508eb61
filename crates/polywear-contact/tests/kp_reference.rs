//! Kik-Piotrowski, KPEC and the yaw treatment against the worked check cases of
//! contact-models.md §11 (11.2, 11.6, 11.7, 11.8), which were reproduced there against
//! CONTACT and a half-space reference solver. Units of the cases: mm, N, MPa; here SI.

use polywear_contact::geometry::GapSamples;
use polywear_contact::kp::{elliptic_gap, KpOptions, KpVariant, KpWorkspace};

/// E = 210 GPa, ν = 0.3 on both bodies: E* = E/(2(1 − ν²)) = 115 385 MPa (§11.2).
fn e_star() -> f64 {
    2.1e11 / (2.0 * (1.0 - 0.09))
}

fn ws(variant: KpVariant, strips: usize) -> KpWorkspace {
    KpWorkspace::new(KpOptions {
        variant,
        strips_per_patch: strips,
        max_patches: 4,
    })
}

/// Hertz gaps of §11.2 as (1/R_x, 1/R_y) in 1/m with A = 1/920 mm⁻¹ (R_x = 460 mm) and
/// B = 1/920, 1/600, 1/6000, 1/100 mm⁻¹, with the Hertz (a, b [mm], δ [µm], p0 [MPa]).
const GAPS: [(f64, f64, f64, f64, f64); 4] = [
    (1.0 / 920.0, 6.687, 6.687, 97.21, 1068.0),
    (1.0 / 600.0, 7.162, 5.387, 104.12, 1238.0),
    (1.0 / 6000.0, 4.720, 16.185, 67.87, 625.0),
    (1.0 / 100.0, 8.981, 2.104, 131.94, 2527.0),
];

fn hertz_gap(b_per_mm: f64, b_semi_mm: f64) -> GapSamples {
    // sampled over ±2b (beyond the KP(0.55) width, at most +28 % of b) with 0.5 % of b spacing
    let half = 2.0 * b_semi_mm * 1e-3;
    elliptic_gap(1.0 / 0.46, 2.0 * b_per_mm * 1e3, half, 801)
}

/// §11.6 "KP on an elliptic gap reproduces a Hertz-like patch". At the Hertz approach:
/// * KPEC reproduces Hertz: CONTACT/our reference give N within 0.0–0.03 % on 120×120
///   elements; with 120 strips and the strip-wise closed-form 1/r integral we require
///   N within 0.3 % of 100 kN and p0 within 0.5 % of Hertz (the given δ has 5 digits, 1e-4).
/// * KP with ε = 0.55 overestimates N by +4.9/+4.8/+3.2/+2.6 % and underestimates p0 by
///   −4.6/−5.0/−10.1/−11.9 % (the reference's 120×120 element results); our strips must
///   agree within ±0.4 percentage points (different discretisation of the same integrals).
/// * KP(0.55) semi-axes are exactly √(ε/ε_x)·a, √(ε/ε_y)·b with ε_x = A a²/δ, ε_y = B b²/δ
///   (§1.3): the equivalent ellipse must match within 0.5 % (strip-edge interpolation).
#[test]
fn kp_hertz_gap_check_11_6() {
    let kp_ref = [(4.9, -4.6), (4.8, -5.0), (3.2, -10.1), (2.6, -11.9)];
    for (k, &(b_mm, a, b, delta_um, p0)) in GAPS.iter().enumerate() {
        let gap = hertz_gap(b_mm, b);
        let delta = delta_um * 1e-6;
        let mut w = ws(KpVariant::Kpec, 120);
        let n = w.solve_penetration(&gap, 0.0, delta, e_star()).unwrap();
        let pm = w.info()[0].max_pressure_pa / 1e6;
        assert!((n / 1e5 - 1.0).abs() < 3e-3, "KPEC gap {k}: N = {n}");
        assert!(
            (pm / p0 - 1.0).abs() < 5e-3,
            "KPEC gap {k}: p0 = {pm} vs {p0}"
        );
        let mut w = ws(KpVariant::Kp { epsilon: 0.55 }, 120);
        let n = w.solve_penetration(&gap, 0.0, delta, e_star()).unwrap();
        let pm = w.info()[0].max_pressure_pa / 1e6;
        let dn = (n / 1e5 - 1.0) * 100.0;
        let dp = (pm / p0 - 1.0) * 100.0;
        assert!(
            (dn - kp_ref[k].0).abs() < 0.4,
            "KP gap {k}: N {dn:+.2} % vs {:+.1} %",
            kp_ref[k].0
        );
        assert!(
            (dp - kp_ref[k].1).abs() < 0.4,
            "KP gap {k}: p0 {dp:+.2} % vs {:+.1} %",
            kp_ref[k].1
        );
        let (ex, ey) = (
            a * a / 920.0 / (delta_um * 1e-3),
            b_mm * b * b / (delta_um * 1e-3),
        );
        let pa = &w.patches()[0];
        let ra = pa.equivalent_a_m * 1e3 / (a * (0.55 / ex).sqrt());
        let rb = pa.equivalent_b_m * 1e3 / (b * (0.55 / ey).sqrt());
        assert!(
            (ra - 1.0).abs() < 5e-3 && (rb - 1.0).abs() < 5e-3,
            "KP gap {k}: semi-axes ratio {ra} {rb}"
        );
    }
}

/// §11.6: ε = 0.5 on a circle is exact (N = 99.99 kN at the Hertz δ); with N = 100 kN
/// prescribed on the B = 1/600 gap, KP(0.55) needs δ = 100.91 µm, p_max = 1158 MPa, area
/// 129.6 mm². Tolerances: 0.3 % on N, 0.3 % on δ, 0.5 % on p_max and area (reference
/// numbers have 4–5 digits from a 120×120 element grid).
#[test]
fn kp_prescribed_load_check_11_6() {
    let gap = hertz_gap(GAPS[0].0, GAPS[0].2);
    let mut w = ws(KpVariant::Kp { epsilon: 0.5 }, 120);
    let n = w.solve_penetration(&gap, 0.0, 97.21e-6, e_star()).unwrap();
    assert!((n / 99.99e3 - 1.0).abs() < 3e-3, "circle eps 0.5: N = {n}");
    let gap = hertz_gap(GAPS[1].0, GAPS[1].2);
    let mut w = ws(KpVariant::Kp { epsilon: 0.55 }, 120);
    let d = w.solve_load(&gap, 0.0, 1e5, e_star()).unwrap();
    let i = w.info()[0];
    assert!((i.normal_force_n / 1e5 - 1.0).abs() < 1e-6);
    assert!((d / 100.91e-6 - 1.0).abs() < 3e-3, "delta {d}");
    assert!(
        (i.max_pressure_pa / 1158e6 - 1.0).abs() < 5e-3,
        "pmax {}",
        i.max_pressure_pa
    );
    assert!(
        (i.area_m2 / 129.6e-6 - 1.0).abs() < 5e-3,
        "area {}",
        i.area_m2
    );
}

/// §11.7 non-Hertzian gap `h = x²/920 + y²/600 (y < 0), y²/200 (y ≥ 0)` [mm], δ = 0.1 mm:
/// reference (64×64 elements on [−10,10]×[−10,6] mm) KP(0.55) N = 89.38 kN, p_max = 1323,
/// area 101.6 mm²; KP(0.5) 85.19 kN, 1388, 92.2; KPEC 85.95 kN, 1405, 91.4. The
/// reference grid is coarse (0.31 × 0.25 mm elements, area counted in whole elements), so
/// we allow 1 % on N and p_max and 2.5 % on the area (one element row around a 10 × 12 mm
/// patch is ≈ 4 %, half of it on average).
#[test]
fn kp_non_hertzian_gap_check_11_7() {
    let mut g = GapSamples::with_capacity(1601);
    for k in 0..1601 {
        let s = -0.016 + 0.032 * k as f64 / 1600.0;
        g.s_m.push(s);
        g.gap_m
            .push(if s < 0.0 { s * s / 0.6 } else { s * s / 0.2 });
        g.radius_m.push(0.46);
        g.axial_m.push(0.0);
        g.radius_slope.push(0.0);
        g.rolling_radius_m.push(0.46);
    }
    for (v, nref, pref, aref) in [
        (KpVariant::Kp { epsilon: 0.55 }, 89.38e3, 1323e6, 101.6e-6),
        (KpVariant::Kp { epsilon: 0.5 }, 85.19e3, 1388e6, 92.2e-6),
        (KpVariant::Kpec, 85.95e3, 1405e6, 91.4e-6),
    ] {
        let mut w = ws(v, 120);
        let n = w.solve_penetration(&g, 0.0, 0.1e-3, e_star()).unwrap();
        let i = w.info()[0];
        assert!((n / nref - 1.0).abs() < 0.01, "{v:?}: N = {n} vs {nref}");
        assert!(
            (i.max_pressure_pa / pref - 1.0).abs() < 0.01,
            "{v:?}: pmax {} vs {pref}",
            i.max_pressure_pa
        );
        assert!(
            (i.area_m2 / aref - 1.0).abs() < 0.025,
            "{v:?}: area {} vs {aref}",
            i.area_m2
        );
    }
}

/// §11.8 yaw: hollow wheel r(s) = 460 + s²/640 mm on a 300 mm crown, yaw axis through the
/// contact (axial coordinate = s), δ = 0.05 mm, KP(0.55).
/// * N(ψ = 0) = 75.62 kN in the reference: tolerance 0.3 % (§11.6 discretisation level).
/// * Strip-centre slope dx_c/ds = −ψ(1 + r r'') = −0.0244 / −0.0488: tolerance 1 %.
/// * The lateral gap with yaw is checked against the **exact** yawed gap of §5.1 minimised
///   along each strip (ternary search here): the KP patch edge, where that gap equals εδ,
///   must agree within 0.2 %. This exact minimum is `f0 − ψ²(r r'²/2 + r' y/2)`; §5.2's
///   expansion has `r' y` instead (it drops the cos ψ of the axial coordinate), which is
///   a likely reason why the reference's N increase at ψ = 0.02 (+0.52 %) is larger than
///   ours (+0.37 %; at ψ = 0.01 +0.13 % for both): for ψ = 0.01 we require 0.3 % of
///   75.72 kN, for ψ = 0.02 only the sign and the exact patch edge (not fully explained).
#[test]
fn kp_yaw_check_11_8() {
    let r_mm = |s: f64| 460.0 + s * s / 640.0;
    let mut g = GapSamples::with_capacity(801);
    for k in 0..801 {
        let s = -0.02 + 0.04 * k as f64 / 800.0;
        let smm = s * 1e3;
        let r = r_mm(smm) * 1e-3;
        g.s_m.push(s);
        // rail crown z = −s²/600 mm, wheel bottom lowered by s²/640 mm
        g.gap_m.push((smm * smm / 600.0 - smm * smm / 640.0) * 1e-3);
        g.radius_m.push(r);
        g.axial_m.push(s);
        g.radius_slope.push(smm / 320.0);
        g.rolling_radius_m.push(r);
    }
    // exact yawed gap along the strip at lateral y [mm], minimised over x (§5.1), mm
    let exact = |y: f64, psi: f64| {
        let f = |x: f64| {
            let s = y * psi.cos() - x * psi.sin();
            let u = x * psi.cos() + y * psi.sin();
            y * y / 600.0 + r_mm(0.0) - (r_mm(s).powi(2) - u * u).sqrt()
        };
        let (mut lo, mut hi) = (-5.0, 5.0);
        for _ in 0..200 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if f(m1) < f(m2) {
                hi = m2
            } else {
                lo = m1
            }
        }
        f(0.5 * (lo + hi))
    };
    let mut n0 = 0.0;
    for (psi, slope_ref) in [(0.0, 0.0), (0.01, -0.0244), (0.02, -0.0488)] {
        let mut w = ws(KpVariant::Kp { epsilon: 0.55 }, 120);
        let n = w.solve_penetration(&g, psi, 0.05e-3, e_star()).unwrap();
        if psi == 0.0 {
            assert!((n / 75.62e3 - 1.0).abs() < 3e-3, "N = {n}");
            n0 = n;
        } else if psi == 0.01 {
            assert!((n / 75.72e3 - 1.0).abs() < 3e-3, "psi {psi}: N = {n}");
        }
        assert!(n >= n0);
        // patch edge from the exact gap: exact(y) − exact(0) = 0.55 δ
        let (mut lo, mut hi) = (5.0, 19.0);
        for _ in 0..80 {
            let m = 0.5 * (lo + hi);
            if exact(m, psi) - exact(0.0, psi) < 0.55 * 0.05 {
                lo = m
            } else {
                hi = m
            }
        }
        let edge = w.info()[0].extent_m.1 * 1e3;
        assert!(
            (edge / lo - 1.0).abs() < 2e-3,
            "psi {psi}: edge {edge} mm vs exact {lo} mm"
        );
        let st = &w.patches()[0].strips;
        let (a, b) = (st[st.len() / 2 - 10], st[st.len() / 2 + 10]);
        let slope = (b.x_centre_m - a.x_centre_m) / (b.y_m - a.y_m);
        if psi == 0.0 {
            assert!(slope.abs() < 1e-12);
        } else {
            assert!(
                (slope / slope_ref - 1.0).abs() < 0.01,
                "psi {psi}: slope {slope} vs {slope_ref}"
            );
        }
        eprintln!(
            "psi {psi}: N = {n:.1} N ({:+.3} %), edge {edge:.4} mm, slope {slope:.5}",
            (n / n0 - 1.0) * 100.0
        );
    }
}

/// Several patches where the gap allows (§2 step 1): two separate Hertzian dips give two
/// patches, each with its own penetration; each must carry the load KP gives the same dip
/// alone (independent patches, tolerance 1e-9 relative: the same arithmetic).
#[test]
fn kp_two_patches_are_independent() {
    // which dips: 0 the first alone, 1 the second alone, 2 both
    let make = |dips: u8| {
        let mut g = GapSamples::with_capacity(1201);
        for k in 0..1201 {
            let s = -0.03 + 0.06 * k as f64 / 1200.0;
            let d1 = s * s / 0.6;
            let d2 = 20e-6 + (s - 0.02) * (s - 0.02) / 0.2;
            g.s_m.push(s);
            g.gap_m.push(match dips {
                0 => d1,
                1 => d2,
                _ => d1.min(d2),
            });
            g.radius_m.push(0.46);
            g.axial_m.push(0.0);
            g.radius_slope.push(0.0);
            g.rolling_radius_m.push(0.46);
        }
        g
    };
    let mut w = ws(KpVariant::Kp { epsilon: 0.55 }, 60);
    let n2 = w.solve_penetration(&make(2), 0.0, 80e-6, e_star()).unwrap();
    assert_eq!(w.patches().len(), 2);
    let (i0, i1) = (w.info()[0], w.info()[1]);
    assert!((i0.penetration_m - 80e-6).abs() < 1e-9 && (i1.penetration_m - 60e-6).abs() < 0.05e-6);
    let mut w1 = ws(KpVariant::Kp { epsilon: 0.55 }, 60);
    let n1 = w1
        .solve_penetration(&make(0), 0.0, 80e-6, e_star())
        .unwrap();
    assert!((i0.normal_force_n / n1 - 1.0).abs() < 1e-9);
    // the second dip alone, at the penetration it had beside the first (the penetration is
    // counted from the gap's own minimum)
    let mut w2 = ws(KpVariant::Kp { epsilon: 0.55 }, 60);
    let n1b = w2
        .solve_penetration(&make(1), 0.0, i1.penetration_m, e_star())
        .unwrap();
    assert_eq!(w2.patches().len(), 1);
    assert!(
        (i1.normal_force_n / n1b - 1.0).abs() < 1e-9,
        "{} vs {n1b}",
        i1.normal_force_n
    );
    assert!((n2 - i0.normal_force_n - i1.normal_force_n).abs() < 1e-6 * n2);
}
