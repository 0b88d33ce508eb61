//! FRA irregularity generator against the spectra and the RMS table of parameters.md §5.

use polywear_common::Side;
use polywear_track::irregularity::{fra_coefficients, fra_psd, Component, Irregularity};
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// ∫ S dΩ over [2π/λ_max, 2π/λ_min] by the trapezoid rule on a log grid (1e5 points:
/// relative error < 1e-8 for these smooth spectra).
fn psd_variance(class: u8, c: Component, lmin: f64, lmax: f64) -> f64 {
    let k = fra_coefficients(class).unwrap();
    let (a, b) = ((2.0 * PI / lmax).ln(), (2.0 * PI / lmin).ln());
    let n = 100_000;
    let h = (b - a) / n as f64;
    (0..=n)
        .map(|i| {
            let u = a + i as f64 * h;
            let o = u.exp();
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * fra_psd(&k, c, o) * o * h
        })
        .sum()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// RMS of class 5 and 6 samples (band 1–120 m) against the table of parameters.md §5
/// (σ_v, σ_a, σ_c = 9.5/5.7/4.3 mm for class 5, 3.8/3.8/2.7 mm for class 6). Over one period
/// of the IFFT sample the variance is exactly Σ S(Ω_k) ΔΩ (the cross terms vanish), so the
/// sample RMS equals the integral up to the Riemann sum of a 26 km period (< 0.3 %, the
/// first bin at λ = 120 m is 0.2 rad/m² wide on a spectrum ∝ Ω⁻⁴ there); the table is
/// rounded to 0.1 mm, i.e. ±0.05 mm, 1.9 % of the smallest entry. Tolerances: 0.5 % to the
/// integral, 0.05 mm + 0.5 % to the table.
#[test]
fn fra_rms_table_parameters_md() {
    let cases = [
        (5u8, [9.5e-3, 5.7e-3, 4.3e-3]),
        (6u8, [3.8e-3, 3.8e-3, 2.7e-3]),
    ];
    for (class, table) in cases {
        let irr = Irregularity::fra(class, 7, 1.0, 120.0, 0.025, 20_000.0).unwrap();
        for (c, expect) in [
            Component::Vertical,
            Component::Alignment,
            Component::CrossLevel,
        ]
        .into_iter()
        .zip(table)
        {
            let (_, s) = irr.component_samples(c).unwrap();
            let r = rms(&s);
            let integral = psd_variance(class, c, 1.0, 120.0).sqrt();
            println!(
                "class {class} {c:?}: sample {:.3} mm, integral {:.3} mm, table {:.1} mm",
                r * 1e3,
                integral * 1e3,
                expect * 1e3
            );
            assert!(
                (r / integral - 1.0).abs() < 5e-3,
                "{class} {c:?}: {r} vs {integral}"
            );
            assert!(
                (r - expect).abs() < 0.05e-3 + 5e-3 * expect,
                "{class} {c:?}: {r} vs table {expect}"
            );
        }
    }
}

/// Welch PSD (Hann, 409.6 m segments, 50 % overlap, 127 segments of a 26 km sample)
/// of class-5 vertical profile and cross-level, averaged in octave bands from 0.2 to
/// 3.2 rad/m, against the FRA formula. Statistics: a band holds M ≥ 13 bins × 127 segments
/// (the 50 % overlap of Hann windows leaves about 0.9 of them independent), so the
/// relative standard error is at most 1/√(0.9·13·127) = 2.6 %; the Hann window's smoothing
/// of a spectrum ∝ Ω⁻⁴ biases the lowest band by about (ΔΩ/Ω)²·10/6 ≈ 1 %. Tolerance
/// 10 % (about 3.5 standard errors plus the bias).
#[test]
fn fra_welch_psd_matches_formula() {
    let irr = Irregularity::fra(5, 3, 1.524, 304.8, 0.025, 20_000.0).unwrap();
    let coef = fra_coefficients(5).unwrap();
    for c in [
        Component::Vertical,
        Component::CrossLevel,
        Component::Alignment,
    ] {
        let (dx, s) = irr.component_samples(c).unwrap();
        let nseg = 1 << 14;
        let hop = nseg / 2;
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(nseg);
        let win: Vec<f64> = (0..nseg)
            .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / nseg as f64).cos())
            .collect();
        let wpow: f64 = win.iter().map(|w| w * w).sum();
        let mut psd = vec![0.0; nseg / 2 + 1];
        let mut count = 0;
        let mut start = 0;
        let mut buf = fft.make_input_vec();
        let mut spec = fft.make_output_vec();
        while start + nseg <= s.len() {
            for i in 0..nseg {
                buf[i] = s[start + i] * win[i];
            }
            fft.process(&mut buf, &mut spec).unwrap();
            for (p, z) in psd.iter_mut().zip(&spec) {
                *p += z.norm_sqr();
            }
            count += 1;
            start += hop;
        }
        // one-sided PSD in m²/(rad/m): 2 |X|² Δx / (2π Σw²)
        let d_omega = 2.0 * PI / (nseg as f64 * dx);
        for p in psd.iter_mut() {
            *p *= 2.0 * dx / (2.0 * PI * wpow) / count as f64;
        }
        let mut lo = 0.2;
        while lo < 3.2 - 1e-9 {
            let hi = 2.0 * lo;
            let (mut est, mut form, mut m) = (0.0, 0.0, 0);
            for (k, p) in psd.iter().enumerate() {
                let o = k as f64 * d_omega;
                if o >= lo && o < hi {
                    est += p;
                    form += fra_psd(&coef, c, o);
                    m += 1;
                }
            }
            let ratio = est / form;
            println!("{c:?} band {lo:.2}-{hi:.2} rad/m ({m} bins, {count} segments): Welch/formula = {ratio:.3}");
            assert!((ratio - 1.0).abs() < 0.10, "{c:?} {lo}: {ratio}");
            lo = hi;
        }
    }
}

/// Left/right combination at the samples: z_L − z_R is the cross-level, (z_L + z_R)/2 the
/// vertical profile, y_L − y_R the gauge and (y_L + y_R)/2 the alignment (round-off: the
/// components are ~1e-3 m, so 1e-15 m is a few ulps).
#[test]
fn left_right_combination() {
    let irr = Irregularity::fra(4, 11, 1.524, 304.8, 0.025, 500.0).unwrap();
    let (dx, cl) = irr.component_samples(Component::CrossLevel).unwrap();
    let (_, g) = irr.component_samples(Component::Gauge).unwrap();
    let (_, v) = irr.component_samples(Component::Vertical).unwrap();
    let (_, al) = irr.component_samples(Component::Alignment).unwrap();
    for j in [0usize, 17, 999, 12345] {
        let x = j as f64 * dx;
        let (zl, yl) = irr.at(Side::Left, x);
        let (zr, yr) = irr.at(Side::Right, x);
        assert!(((zl - zr) - cl[j]).abs() < 1e-15);
        assert!(((yl - yr) - g[j]).abs() < 1e-15);
        assert!((0.5 * (zl + zr) - v[j]).abs() < 1e-15, "{j}: profile");
        assert!((0.5 * (yl + yr) - al[j]).abs() < 1e-15, "{j}: alignment");
    }
}

/// `irregularity_gauge_scale` scales the gauge (left minus right lateral) and leaves the
/// alignment (their mean) and the vertical profile as they are: 0 puts both rails on the
/// alignment, 2 doubles the gauge. Exact up to the round-off of (a ± g/2).
#[test]
fn gauge_scale_scales_the_gauge_and_keeps_the_alignment() {
    use polywear_common::Side;
    use polywear_track::TrackParams;
    let at = |scale: f64| {
        let p = TrackParams {
            irregularity_gauge_scale: scale,
            ..TrackParams::default()
        };
        let irr = Irregularity::generate(&p, 200.0).unwrap();
        (0..400)
            .map(|k| {
                let x = 0.37 * k as f64;
                (irr.at(Side::Left, x), irr.at(Side::Right, x))
            })
            .collect::<Vec<_>>()
    };
    let (one, zero, two) = (at(1.0), at(0.0), at(2.0));
    let mut gauge_sq = 0.0;
    for ((a, b), c) in one.iter().zip(&zero).zip(&two) {
        let (g1, g0, g2) = (a.0 .1 - a.1 .1, b.0 .1 - b.1 .1, c.0 .1 - c.1 .1);
        let (m1, m0, m2) = (
            0.5 * (a.0 .1 + a.1 .1),
            0.5 * (b.0 .1 + b.1 .1),
            0.5 * (c.0 .1 + c.1 .1),
        );
        assert!(
            g0.abs() < 1e-15 && (g2 - 2.0 * g1).abs() < 1e-15,
            "{g1} {g0} {g2}"
        );
        assert!((m0 - m1).abs() < 1e-15 && (m2 - m1).abs() < 1e-15);
        assert!(a.0 .0 == b.0 .0 && a.1 .0 == c.1 .0, "vertical unchanged");
        gauge_sq += g1 * g1;
    }
    assert!(gauge_sq > 0.0, "class 5 has a gauge component");
    let bad = TrackParams {
        irregularity_gauge_scale: -1.0,
        ..TrackParams::default()
    };
    assert_eq!(bad.validate().unwrap_err().key, "irregularity_gauge_scale");
}
