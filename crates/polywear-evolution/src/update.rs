//! The wear update of one iteration (seed Eq. 10) and the `[evolution]` parameters.

use polywear_common::{check_positive, check_range, ParamError};
use serde::{Deserialize, Serialize};

use crate::coherence::zero_mean_rms;
use crate::error::PolygonError;
use crate::polygon::WheelPolygon;
use crate::wear::WearAccumulator;

/// Scenario section `[evolution]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvolutionParams {
    /// Number of wear iterations (default 20, seed §3.2), 0 ..= 1000.
    pub iterations: usize,
    /// Operating distance represented by one iteration, km (default 2000, CONTRACT.md example;
    /// the seed gives none (trust tag D)), > 0 ..= 1e6.
    pub mileage_per_iteration_km: f64,
    /// Whole wheel revolutions simulated per pass after settling, over which the wear is
    /// accumulated (default 10 ≈ 39 m, ≈ 2 s at 70 km/h (trust tag D)), 1 ..= 100000. With
    /// the coherence split the default pass underestimates the flat-driven growth of orders
    /// 16–25 per iteration about 4× against 160 revolutions (session 11, the main job; 2–2.6×
    /// before session 10's geometry); 40 revolutions come within 15 %: use ≥ 40 for absolute
    /// growth rates (physics.md, "Scaling a short pass"). With the moving beam
    /// (`simulation.beam_window_m`, default) a pass's cost grows in proportion to its
    /// revolutions (Model-III: 0.93 simulated s per CPU s at 10 revolutions, 0.87 at 40).
    pub pass_revolutions: u32,
    /// Distance run before the wear is recorded, so that the start-up transient has decayed, m
    /// (default 15 m), 0 ..= 10000. The settling runs with an artificial mass-proportional
    /// damping of 30 1/s on the vehicle, which takes every vehicle mode down by e^{−15 t}:
    /// 15 m is e^{−13.5} at 60 km/h and e^{−6.8} (1e-3) at 120 km/h. (Until December 2026 the
    /// default was 30 m; on the seed's Model-III flat case the one-iteration change of orders
    /// 16–25 differs by 9–11 % between settling distances of 5, 10, 30 and 60 m with no trend:
    /// that is the pass's start position against the sleepers, not an undecayed transient.)
    pub settling_distance_m: f64,
    /// Width w of the moving average Υ of Eq. 10, m (default 0.013 ≈ the contact patch length 2a
    /// of a 25 t axle load (trust tag D)), 0 ..= 0.5; 0 disables smoothing. The window used is the smallest
    /// odd number of grid bins covering w (14.4 mm on the default grid). A centred moving
    /// average of width W has the gain `sin(πW/λ)/(m sin(πΔs/λ))` at wavelength λ, zero first at
    /// λ = W: it removes what is shorter than the patch (order 273 on the default wheel) and
    /// attenuates order 25 by 1.4 % and order 40 by 3.5 % per iteration.
    pub smoothing_window_m: f64,
    /// Absolute part of the bound on the change of the out-of-roundness per iteration, µm
    /// (default 10), > 0 ..= 10000. The bound is
    /// `max(max_change_per_iteration_um, max_change_relative × current peak-to-peak)` on the
    /// largest |change| at any grid point; when exceeded, the change is scaled down as a whole
    /// (its shape kept) and the iteration report says so.
    pub max_change_per_iteration_um: f64,
    /// Relative part of the bound (× the current peak-to-peak), default 0.5, 0 ..= 100.
    pub max_change_relative: f64,
    /// Threshold T, in standard errors, that separates the wear recurring every revolution
    /// (scaled by k) from the revolution-to-revolution scatter (scaled by √k: its sum over the
    /// mileage's revolutions grows like a random walk), default 1.5, 0 ..= 10. 0 scales all
    /// of the wheel-locked wear by k (with `paired_round_pass = false` as well: the seed's
    /// Eq. 10 as written). The shrinkage biases growth low for orders near the threshold:
    /// an order at 1.5 standard errors is scaled by √k, not k. T = 1.5 keeps an order whose
    /// per-pass mean is 2 standard errors with gain 0.44 and leaks 4 % of a pure-noise order's
    /// energy; T = 3 leaks 2·10⁻⁵ but needs passes of ≥ 40 revolutions for the flat-locked
    /// orders (≈ 1.5 standard errors on a 10-revolution pass of the default scenario) to pass.
    /// See [`crate::coherence`].
    pub coherence_threshold: f64,
    /// Half-width of the tread band around the nominal rolling circle whose wear changes the
    /// out-of-roundness, m (default 0.01 (trust tag D): the band the tread contact covers in
    /// normal running, ±5–10 mm on S1002/60E1), 0.001 ..= 1; 1 takes every strip of the patch
    /// (the seed's Eq. 11 as written). Eq. 11's maximum over the strips is taken over the
    /// strips inside the band, so that flange-root and flange contacts (a leading wheelset on
    /// a rough track) wear the flange, not the rolling circle where the polygon is measured.
    pub tread_band_half_width_m: f64,
    /// Run every wear pass twice, on the current wheels and on round wheels over the same track
    /// with the same wheel phases, and take the wear locked to the out-of-roundness as the
    /// difference (default true; doubles the cost of a pass). See [`apply_update_paired`].
    /// false: the pass's wear as it is (the seed's procedure).
    pub paired_round_pass: bool,
}

impl Default for EvolutionParams {
    fn default() -> Self {
        EvolutionParams {
            iterations: 20,
            mileage_per_iteration_km: 2000.0,
            pass_revolutions: 10,
            settling_distance_m: 15.0,
            smoothing_window_m: 0.013,
            max_change_per_iteration_um: 10.0,
            max_change_relative: 0.5,
            coherence_threshold: 1.5,
            tread_band_half_width_m: 0.01,
            paired_round_pass: true,
        }
    }
}

impl EvolutionParams {
    /// Check ranges (keys relative to `[evolution]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.iterations > 1000 {
            return Err(ParamError::new("iterations", self.iterations, "0 ..= 1000"));
        }
        check_positive("mileage_per_iteration_km", self.mileage_per_iteration_km)?;
        check_range(
            "mileage_per_iteration_km",
            self.mileage_per_iteration_km,
            0.0,
            1e6,
        )?;
        if !(1..=100_000).contains(&self.pass_revolutions) {
            return Err(ParamError::new(
                "pass_revolutions",
                self.pass_revolutions,
                "1 ..= 100000",
            ));
        }
        check_range("settling_distance_m", self.settling_distance_m, 0.0, 1e4)?;
        check_range("smoothing_window_m", self.smoothing_window_m, 0.0, 0.5)?;
        check_positive(
            "max_change_per_iteration_um",
            self.max_change_per_iteration_um,
        )?;
        check_range(
            "max_change_per_iteration_um",
            self.max_change_per_iteration_um,
            0.0,
            1e4,
        )?;
        check_range("max_change_relative", self.max_change_relative, 0.0, 100.0)?;
        check_range("coherence_threshold", self.coherence_threshold, 0.0, 10.0)?;
        check_range(
            "tread_band_half_width_m",
            self.tread_band_half_width_m,
            0.001,
            1.0,
        )?;
        Ok(())
    }

    /// Mileage per iteration, m.
    pub fn mileage_per_iteration_m(&self) -> f64 {
        self.mileage_per_iteration_km * 1e3
    }

    /// The distance a pass must cover after settling on a wheel of circumference
    /// `circumference_m`: `pass_revolutions × C`, m.
    pub fn pass_distance_m(&self, circumference_m: f64) -> f64 {
        self.pass_revolutions as f64 * circumference_m
    }
}

/// Number of bins of the moving average for a window `window_m` on bins of `bin_width_m`:
/// the smallest odd number covering the window (1 = no smoothing).
pub fn smoothing_bins(window_m: f64, bin_width_m: f64) -> usize {
    if window_m.is_nan() || bin_width_m.is_nan() || window_m <= 0.0 || bin_width_m <= 0.0 {
        return 1;
    }
    let m = (window_m / bin_width_m - 1e-9).ceil().max(1.0) as usize;
    if m % 2 == 0 {
        m + 1
    } else {
        m
    }
}

/// Periodic centred moving average of `m` (odd) points: `out_i = (1/m) Σ_{|j| ≤ (m−1)/2} x_{i+j}`.
pub fn moving_average(x: &[f64], m: usize, out: &mut [f64]) {
    let n = x.len();
    let m = m.max(1) | 1;
    let h = m / 2;
    for (i, o) in out.iter_mut().enumerate().take(n) {
        let mut s = 0.0;
        for j in 0..m {
            s += x[(i + n * (h / n + 1) + j - h) % n];
        }
        *o = s / m as f64;
    }
}

/// What one wheel's update did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UpdateReport {
    /// Scale k = mileage per iteration / simulated distance (Eq. 10).
    pub k_scale: f64,
    /// Mean radius reduction of this iteration (k × mean accumulated depth), m.
    pub mean_radius_loss_m: f64,
    /// Largest |change| of the out-of-roundness before bounding, µm.
    pub unbounded_change_max_um: f64,
    /// Largest |change| applied, µm.
    pub change_max_um: f64,
    /// The bound in force, µm.
    pub bound_um: f64,
    /// Whether the bound reduced the change.
    pub bound_binding: bool,
    /// Factor applied to the change (1 when the bound did not bind).
    pub bound_factor: f64,
    /// Moving-average window used, m (bins × Δs).
    pub smoothing_window_m: f64,
    /// Complete revolutions whose scatter was measured (0: no split, everything scaled by k).
    #[serde(default)]
    pub revolution_samples: u32,
    /// rms of the coherent zero-mean wear / rms of the whole zero-mean wear of the pass
    /// (1 = all of it recurs every revolution; 0 = all of it scatters).
    #[serde(default = "one")]
    pub coherent_fraction: f64,
}

fn one() -> f64 {
    1.0
}

/// Apply Eq. 10 to one wheel: `r ← r − k·Υ[W]`, split into the mean (returned as
/// `mean_radius_loss_m`, not applied) and the zero-mean rest (applied, bounded); with
/// `params.coherence_threshold > 0` the revolution-to-revolution scatter is scaled by √k
/// instead of k ([`crate::coherence`]). Same as [`apply_update_paired`] without a reference.
///
/// `scratch` is resized to the grid size. Errors: wear grid not the polygon's, non-finite or
/// non-positive `k`.
pub fn apply_update(
    polygon: &mut WheelPolygon,
    wear: &WearAccumulator,
    k: f64,
    params: &EvolutionParams,
    scratch: &mut Vec<f64>,
) -> Result<UpdateReport, PolygonError> {
    apply_update_paired(polygon, wear, None, k, params, scratch)
}

/// Eq. 10 with a paired reference pass: `reference` is the wear of the same pass (same track,
/// same wheel phases) on round wheels. The wear locked to the out-of-roundness is the
/// difference `D = W − W₀` (the track-driven wear common to both cancels, "common random
/// numbers"); its coherent part (the scatter of D from revolution to revolution removed as in
/// [`crate::coherence`]) is scaled by k, while the zero-mean part of W₀ (track-driven, at a
/// random phase to the wheel in service) and D's scatter are scaled by √k. The mean radius
/// loss is k × the mean of W. Without a reference, D = W.
pub fn apply_update_paired(
    polygon: &mut WheelPolygon,
    wear: &WearAccumulator,
    reference: Option<&WearAccumulator>,
    k: f64,
    params: &EvolutionParams,
    scratch: &mut Vec<f64>,
) -> Result<UpdateReport, PolygonError> {
    apply_update_classes(
        polygon,
        &[ClassUpdate { k, wear, reference }],
        params,
        scratch,
    )
}

/// The wear of one speed class of an iteration, with its own scale.
#[derive(Clone, Copy, Debug)]
pub struct ClassUpdate<'a> {
    /// Scale of this class: its share of the mileage / its simulated distance.
    pub k: f64,
    /// The class's pass on the current wheels.
    pub wear: &'a WearAccumulator,
    /// The same pass on round wheels, when paired.
    pub reference: Option<&'a WearAccumulator>,
}

/// One class's locked and random parts (unsmoothed, m) and its split statistics.
struct ClassParts {
    locked: Vec<f64>,
    coherent: Vec<f64>,
    random: Vec<f64>,
    samples: u32,
}

fn class_parts(c: &ClassUpdate<'_>, n: usize, params: &EvolutionParams) -> ClassParts {
    // D = W − W₀ (or W), its per-revolution samples, and the track-driven zero-mean W₀ part
    let (locked, samples, mut random): (Vec<f64>, _, Vec<f64>) = match c.reference {
        Some(r) => {
            let mean0 = r.depth_m().iter().sum::<f64>() / n as f64;
            let d = c
                .wear
                .depth_m()
                .iter()
                .zip(r.depth_m())
                .map(|(a, b)| a - b + mean0)
                .collect();
            let samples = c
                .wear
                .revolution_samples()
                .difference(&r.revolution_samples());
            let rand0 = r.depth_m().iter().map(|v| v - mean0).collect();
            (d, samples, rand0)
        }
        None => (
            c.wear.depth_m().to_vec(),
            Some(c.wear.revolution_samples()),
            vec![0.0; n],
        ),
    };
    let split = match samples {
        Some(sm) if params.coherence_threshold > 0.0 => {
            sm.split(&locked, c.wear.revolutions(), params.coherence_threshold)
        }
        _ => None,
    };
    match split {
        Some(sp) => {
            random
                .iter_mut()
                .zip(&sp.random_m)
                .for_each(|(t, r)| *t += r);
            ClassParts {
                locked,
                coherent: sp.coherent_m,
                random,
                samples: sp.revolutions,
            }
        }
        None => ClassParts {
            coherent: locked.clone(),
            locked,
            random,
            samples: 0,
        },
    }
}

/// Eq. 10 over several speed classes of one iteration (an operation's speed distribution):
/// each class contributes `k_i·Υ[coherent_i] + √k_i·Υ[random_i]` ([`apply_update_paired`] for
/// one class), the classes being independent samples of the service. The report gives
/// `k_scale = Σ k_i`, the smallest number of revolution samples over the classes, and the
/// coherent share of the combined locked wear.
pub fn apply_update_classes(
    polygon: &mut WheelPolygon,
    classes: &[ClassUpdate<'_>],
    params: &EvolutionParams,
    scratch: &mut Vec<f64>,
) -> Result<UpdateReport, PolygonError> {
    let n = polygon.n_points();
    for c in classes {
        for acc in std::iter::once(c.wear).chain(c.reference) {
            if acc.n_bins() != n {
                return Err(PolygonError::GridMismatch {
                    expected: n,
                    found: acc.n_bins(),
                });
            }
        }
    }
    let m = smoothing_bins(params.smoothing_window_m, polygon.bin_width_m());
    scratch.resize(3 * n, 0.0);
    let (change, rest) = scratch.split_at_mut(n);
    let (next, smoothed) = rest.split_at_mut(n);
    change.iter_mut().for_each(|c| *c = 0.0);
    let mut locked_sum = vec![0.0; n];
    let mut coherent_sum = vec![0.0; n];
    let mut samples = u32::MAX;
    for c in classes {
        let parts = class_parts(c, n, params);
        samples = samples.min(parts.samples);
        // coherent part × k, revolution-to-revolution scatter × √k (crate::coherence)
        moving_average(&parts.coherent, m, smoothed);
        change
            .iter_mut()
            .zip(smoothed.iter())
            .for_each(|(o, v)| *o += c.k * v);
        moving_average(&parts.random, m, smoothed);
        let kr = c.k.sqrt();
        change
            .iter_mut()
            .zip(smoothed.iter())
            .for_each(|(o, v)| *o += kr * v);
        for i in 0..n {
            locked_sum[i] += c.k * parts.locked[i];
            coherent_sum[i] += c.k * parts.coherent[i];
        }
    }
    if samples == u32::MAX {
        samples = 0;
    }
    let rl = zero_mean_rms(&locked_sum);
    let coherent_fraction = if samples == 0 || rl == 0.0 {
        1.0
    } else {
        zero_mean_rms(&coherent_sum) / rl
    };
    let mut mean = change.iter().sum::<f64>();
    mean /= n as f64;
    let mut max_abs: f64 = 0.0;
    for c in change.iter_mut() {
        *c -= mean;
        max_abs = max_abs.max(c.abs());
    }
    let bound = (params.max_change_per_iteration_um * 1e-6)
        .max(params.max_change_relative * polygon.peak_to_peak_m());
    let (factor, binding) = if max_abs > bound {
        (bound / max_abs, true)
    } else {
        (1.0, false)
    };
    for ((o, z), c) in next.iter_mut().zip(polygon.samples_m()).zip(change.iter()) {
        *o = z - factor * c;
    }
    polygon.set_samples(next)?;
    Ok(UpdateReport {
        k_scale: classes.iter().map(|c| c.k).sum(),
        mean_radius_loss_m: mean,
        unbounded_change_max_um: max_abs * 1e6,
        change_max_um: factor * max_abs * 1e6,
        bound_um: bound * 1e6,
        bound_binding: binding,
        bound_factor: factor,
        smoothing_window_m: m as f64 * polygon.bin_width_m(),
        revolution_samples: samples,
        coherent_fraction,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The moving average of m bins has gain sin(πnm/N)/(m sin(πn/N)) at order n (exact for a
    /// sampled harmonic; round-off ~1e-15): a harmonic whose wavelength is the window vanishes,
    /// and order 25 keeps the analytic gain. Tolerance 1e-12 (relative to the amplitude).
    #[test]
    fn moving_average_transfer_function() {
        let n = 4096;
        let m = smoothing_bins(0.013, 3.927 / n as f64);
        assert_eq!(m, 15);
        for &order in &[n / m, 25, 273] {
            let x: Vec<f64> = (0..n)
                .map(|i| (2.0 * PI * (order * i) as f64 / n as f64 + 0.3).cos())
                .collect();
            let mut y = vec![0.0; n];
            moving_average(&x, m, &mut y);
            let gain = (PI * (order * m) as f64 / n as f64).sin()
                / (m as f64 * (PI * order as f64 / n as f64).sin());
            for i in 0..n {
                assert!((y[i] - gain * x[i]).abs() < 1e-12, "order {order}");
            }
        }
        // exactly one window length: 4096/15 is not whole, so use N = 4095 = 15·273
        let n2 = 4095;
        let x: Vec<f64> = (0..n2)
            .map(|i| (2.0 * PI * (273 * i) as f64 / n2 as f64).sin())
            .collect();
        let mut y = vec![0.0; n2];
        moving_average(&x, 15, &mut y);
        assert!(y.iter().all(|v| v.abs() < 1e-13));
        assert_eq!(smoothing_bins(0.0, 1e-3), 1);
    }

    #[test]
    fn params_validate_and_toml() {
        let p = EvolutionParams::default();
        p.validate().unwrap();
        let back: EvolutionParams = toml::from_str(&toml::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
        let bad = EvolutionParams {
            mileage_per_iteration_km: -1.0,
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().key, "mileage_per_iteration_km");
        let bad = EvolutionParams {
            pass_revolutions: 0,
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().key, "pass_revolutions");
        assert!(toml::from_str::<EvolutionParams>("iteration = 3").is_err());
    }

    /// Where the wear lands: wear recorded while the contact rolls over [1.0, 1.001) m on the
    /// wheel removes radius there and only there (no smoothing, no half-bin shift): the
    /// polygon's minimum is the grid point nearest s = 1.0005 m, and the grid points more than
    /// one bin away are unchanged apart from the mean correction.
    #[test]
    fn wear_lands_where_it_was_recorded() {
        let (c, n) = (3.927, 4096);
        let mut p = WheelPolygon::round(c, n).unwrap();
        let mut w = WearAccumulator::new(n, c);
        w.add(1.0, 0.001, 1e-9);
        let params = EvolutionParams {
            smoothing_window_m: 0.0,
            ..Default::default()
        };
        let r = apply_update(&mut p, &w, 1e3, &params, &mut Vec::new()).unwrap();
        let z = p.samples_m();
        let imin = (0..n).min_by(|&a, &b| z[a].total_cmp(&z[b])).unwrap();
        let expect = (1.0005 / (c / n as f64)).round() as usize;
        assert_eq!(imin, expect);
        let far = z[(expect + 3) % n];
        // the zero-mean change raises the untouched points by the mean loss (kept apart)
        assert!((far - r.mean_radius_loss_m).abs() < 1e-12 * r.mean_radius_loss_m.abs() + 1e-24);
        assert!(p.radius_deviation_m(1.0005) < far);
    }

    /// The paired update by hand: W₀ (round-wheel reference) = uniform 2e-9 plus an order-3
    /// track-driven pattern 5e-10·cos 3θ; W = W₀ + 1e-10·cos 20θ (locked to the wheel). With
    /// no smoothing and no bound, the change of the out-of-roundness must be
    /// −(k·1e-10·cos 20θ + √k·5e-10·cos 3θ) and the mean loss k·2e-9: exact up to round-off
    /// (the wear is added bin by bin, 1e-12 relative to the largest term). Without the
    /// reference the order-3 pattern would be scaled by k, 224× more at k = 5e4: the test
    /// tells the two apart by far.
    #[test]
    fn paired_update_scales_locked_by_k_and_track_by_sqrt_k() {
        let (c, n) = (3.927, 512);
        let dsb = c / n as f64;
        let k: f64 = 5e4;
        let th = |i: usize| 2.0 * PI * i as f64 / n as f64;
        let mut w = WearAccumulator::new(n, c);
        let mut w0 = WearAccumulator::new(n, c);
        for i in 0..n {
            let base = 2e-9 + 5e-10 * (3.0 * th(i)).cos();
            w0.add(i as f64 * dsb - 0.5 * dsb, dsb, base);
            w.add(
                i as f64 * dsb - 0.5 * dsb,
                dsb,
                base + 1e-10 * (20.0 * th(i)).cos(),
            );
        }
        let params = EvolutionParams {
            smoothing_window_m: 0.0,
            max_change_per_iteration_um: 1e4,
            ..Default::default()
        };
        let mut p = WheelPolygon::round(c, n).unwrap();
        let r = apply_update_paired(&mut p, &w, Some(&w0), k, &params, &mut Vec::new()).unwrap();
        assert!(!r.bound_binding);
        assert!((r.mean_radius_loss_m / (k * 2e-9) - 1.0).abs() < 1e-12);
        let scale = k * 1e-10;
        for (i, z) in p.samples_m().iter().enumerate() {
            let expect =
                -(k * 1e-10 * (20.0 * th(i)).cos() + k.sqrt() * 5e-10 * (3.0 * th(i)).cos());
            assert!(
                (z - expect).abs() < 1e-12 * scale,
                "bin {i}: {z} vs {expect}"
            );
        }
        // identical passes: only the track-driven part, at √k
        let mut p2 = WheelPolygon::round(c, n).unwrap();
        apply_update_paired(&mut p2, &w0, Some(&w0), k, &params, &mut Vec::new()).unwrap();
        let amp = p2.peak_to_peak_m() / 2.0;
        assert!((amp / (k.sqrt() * 5e-10) - 1.0).abs() < 1e-9, "{amp}");
    }

    /// A bound that binds scales the change as a whole and says so.
    #[test]
    fn bound_binds_and_reports() {
        let c = 3.927;
        let n = 1024;
        let mut p = WheelPolygon::round(c, n).unwrap();
        let mut w = WearAccumulator::new(n, c);
        for i in 0..n {
            let s = (i as f64 - 0.5) * c / n as f64;
            w.add(
                s,
                c / n as f64,
                1e-9 * (1.0 + (2.0 * PI * 5.0 * i as f64 / n as f64).cos()),
            );
        }
        let params = EvolutionParams {
            smoothing_window_m: 0.0,
            max_change_per_iteration_um: 10.0,
            ..Default::default()
        };
        let mut scratch = Vec::new();
        // k = 1e5: change amplitude 1e-4 m = 100 µm > 10 µm bound
        let r = apply_update(&mut p, &w, 1e5, &params, &mut scratch).unwrap();
        assert!(r.bound_binding);
        assert!((r.unbounded_change_max_um - 100.0).abs() < 1e-6);
        assert!((r.change_max_um - 10.0).abs() < 1e-9);
        assert!((r.mean_radius_loss_m - 1e-4).abs() < 1e-15);
        assert!((p.peak_to_peak_m() - 20e-6).abs() < 1e-12);
        assert!(p.mean_m().abs() < 1e-18);
    }
}
