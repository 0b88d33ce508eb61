//! Issue 5, the seed's findings at reduced size: one wear iteration from the seed's flat
//! (0.15 m × 0.1 mm) on a smooth track (no track-driven scatter, so a short pass measures the
//! flat-locked wear cleanly), comparing the change of the out-of-roundness by harmonic order
//! between the models. What is asserted is a ratio between models of the same scenario, from
//! the physics (the wheelset's 81.0/132.5 Hz modes at 70 km/h are orders 16.4 and 26.8; the
//! P2 resonance with the flexible rails ≈ 35 Hz is order 7); no figure of the seed enters.

use polywear::run::{evolve, initial_state};
use polywear::source::load_scenario;
use polywear_evolution::{spectrum, WheelPolygon};
use std::collections::HashMap;

/// One wear iteration of `preset` from the seed's flat on a smooth track (6-revolution pass,
/// 10 m settling) at `speed_kmh`: wheel 1l's out-of-roundness before, and its change.
/// Computed once per (preset, speed) for the whole test binary: several findings read the
/// same iteration (the run is deterministic), and tests needing different cases still run
/// in parallel.
fn one_iteration(preset: &str, speed_kmh: f64) -> (WheelPolygon, WheelPolygon) {
    one_iteration_with_torque(preset, speed_kmh, 0.0)[0].clone()
}

/// Every wheel's out-of-roundness before and its change (1l, 1r, 2l, ...) in one iteration
/// as [`one_iteration`]'s, with a traction torque `torque_nm` on every wheelset (N m; < 0
/// brakes).
fn one_iteration_with_torque(
    preset: &str,
    speed_kmh: f64,
    torque_nm: f64,
) -> Vec<(WheelPolygon, WheelPolygon)> {
    type Cell = std::sync::Arc<std::sync::OnceLock<Vec<(WheelPolygon, WheelPolygon)>>>;
    type Key = (String, u64, u64);
    static CACHE: std::sync::OnceLock<std::sync::Mutex<HashMap<Key, Cell>>> =
        std::sync::OnceLock::new();
    let cell = {
        let mut map = CACHE
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        map.entry((preset.to_string(), speed_kmh.to_bits(), torque_nm.to_bits()))
            .or_default()
            .clone()
    };
    cell.get_or_init(|| compute_one_iteration(preset, speed_kmh, torque_nm))
        .clone()
}

fn compute_one_iteration(
    preset: &str,
    speed_kmh: f64,
    torque_nm: f64,
) -> Vec<(WheelPolygon, WheelPolygon)> {
    let t = format!("{torque_nm:?}");
    // a train of 50 wagons (5000 t) balances the torques: the speed then drifts by 0.5 %
    // over the pass instead of 6–11 % (60–80 km/h, 6 revolutions)
    let wagons = if torque_nm != 0.0 { 50 } else { 0 };
    let o: Vec<String> = vec![
        format!("vehicle.traction_torque_nm=[{t}, {t}, {t}, {t}]"),
        format!("vehicle.wagons.count={wagons}"),
        "track.irregularity_class=0".into(),
        "evolution.iterations=1".into(),
        "evolution.pass_revolutions=6".into(),
        "evolution.settling_distance_m=10.0".into(),
        format!("operation.speed_kmh={speed_kmh}"),
    ];
    let loaded = load_scenario(preset, &o).unwrap();
    let before = initial_state(&loaded).unwrap().polygons;
    let end = evolve(&loaded).unwrap();
    before
        .into_iter()
        .zip(&end.polygons)
        .map(|(b, e)| {
            let d: Vec<f64> = e
                .samples_m()
                .iter()
                .zip(b.samples_m())
                .map(|(a, b)| a - b)
                .collect();
            let change = WheelPolygon::from_samples(b.circumference_m(), d).unwrap();
            (b, change)
        })
        .collect()
}

/// rms over the orders `lo..=hi` of the amplitude of the change of wheel 1l at 70 km/h, µm.
fn change_band_rms(preset: &str, bands: &[(usize, usize)]) -> Vec<f64> {
    let (_, change) = one_iteration(preset, 70.0);
    let sp = spectrum(&change, 40).unwrap();
    bands
        .iter()
        .map(|&(lo, hi)| {
            (lo..=hi)
                .map(|n| sp.amplitude_um[n - 1].powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Seed §3.2 / Figure 13: the flat-locked wear of orders 16–25 is stronger with the flexible
/// wheelset (Model-I) than with the rigid one (Model-II), and that of orders 5–10 (P2, the
/// sleeper support) stronger with the flexible rails. Measured (6-revolution pass, smooth
/// track, Δt 1e-4 s, the wear's slip-zone sub-grid, session 8's creep correction): orders
/// 16–25 Model-I 1.45× Model-II (0.62 against 0.43 µm; 1.42× before session 8's kinematic
/// radius term along x, 1.50× before session 7's correction, 1.6× before the sub-grid, 1.3×
/// with the former 100 Hz rail-velocity filter at 5e-5 s); orders 5–10 Model-II 1.10×
/// Model-I (1.20× in session 7, 1.07× before). We assert
/// the 16–25 ordering with a margin of 1.1 (half the measured excess: a model without the
/// wheelset's flexibility in the contact, or with its modes far from 81/132 Hz, gives ≤ 1);
/// the 5–10 ordering is printed, not asserted: its measured margin (7–20 % over the sessions, 10 % now) is within what the
/// lumped track's calibration can move.
#[test]
fn flexible_wheelset_grows_orders_16_to_25_more() {
    let bands = [(16, 25), (5, 10), (26, 35)];
    let m1 = change_band_rms("paper-flat-model-i", &bands);
    let m2 = change_band_rms("paper-flat-model-ii", &bands);
    eprintln!("orders 16-25 / 5-10 / 26-35, change rms µm: Model-I {m1:?}, Model-II {m2:?}");
    assert!(m1[0] > 0.0 && m2[0] > 0.0);
    assert!(
        m1[0] > 1.1 * m2[0],
        "orders 16-25: Model-I {} µm vs Model-II {} µm",
        m1[0],
        m2[0]
    );
}

/// The growth rate of each order in one iteration: the in-phase part of the change of the
/// out-of-roundness relative to the current harmonic, `Re(ΔZ_n / Z_n)` (> 0: the order grows),
/// for wheel 1l on a smooth track from the seed's flat, at `speed_kmh`.
fn growth_ratio(preset: &str, speed_kmh: f64) -> Vec<f64> {
    let (before, change) = one_iteration(preset, speed_kmh);
    growth_of(&before, &change)
}

/// `Re(ΔZ_n / Z_n)` of orders 1..=40 of one wheel.
fn growth_of(before: &WheelPolygon, change: &WheelPolygon) -> Vec<f64> {
    let sc = spectrum(change, 40).unwrap();
    let sz = spectrum(before, 40).unwrap();
    (0..40)
        .map(|i| {
            sc.amplitude_um[i] / sz.amplitude_um[i] * (sc.phase_rad[i] - sz.phase_rad[i]).cos()
        })
        .collect()
}

/// [`growth_ratio`] averaged over the 8 wheels, under a traction torque on every wheelset
/// (N m; 0 for none).
fn mean_growth_ratio_with_torque(preset: &str, speed_kmh: f64, torque_nm: f64) -> Vec<f64> {
    let wheels = one_iteration_with_torque(preset, speed_kmh, torque_nm);
    let mut mean = vec![0.0; 40];
    for (b, c) in &wheels {
        for (m, g) in mean.iter_mut().zip(growth_of(b, c)) {
            *m += g / wheels.len() as f64;
        }
    }
    mean
}

/// Correlation coefficient of two equally long series.
fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

/// Growth spectra `g_lo` at `v_lo` and `g_hi` at `v_hi` (orders 1..=40) compared over the
/// orders 12..=40 of `g_lo` whose same-frequency order at `v_hi` is at least 12: the
/// correlation at the same passing frequency (`g_hi` at order n·v_lo/v_hi, interpolated)
/// and at the same order (a fixed-wavelength mechanism).
fn frequency_and_order_correlation(g_lo: &[f64], g_hi: &[f64], v_lo: f64, v_hi: f64) -> (f64, f64) {
    let at = |m: f64| {
        let k = (m.floor() as usize).clamp(1, 39);
        let w = m - k as f64;
        g_hi[k - 1] * (1.0 - w) + g_hi[k] * w
    };
    let orders: Vec<usize> = (12..=40)
        .filter(|&n| n as f64 * v_lo / v_hi >= 12.0)
        .collect();
    let a: Vec<f64> = orders.iter().map(|&n| g_lo[n - 1]).collect();
    let same_freq: Vec<f64> = orders.iter().map(|&n| at(n as f64 * v_lo / v_hi)).collect();
    let same_order: Vec<f64> = orders.iter().map(|&n| g_hi[n - 1]).collect();
    (correlation(&a, &same_freq), correlation(&a, &same_order))
}

/// Seed Figure 14 and the "fixed-frequency mechanism": the orders that grow are those whose
/// passing frequency n·v/C sits at fixed frequencies (the wheelset's modes coupled to the
/// track), so as the speed rises the growing orders fall. Tested on the whole growth
/// spectrum of orders 12–40 rather than on its maximum: the growth rates at 60 km/h are
/// compared with those at 75 km/h (a) at the same passing frequency (order n·60/75,
/// interpolated) and (b) at the same order (a fixed-wavelength mechanism). Measured
/// (Model-I, smooth track, 6 revolutions; default step 1e-4 s at both speeds, the contacts
/// of a rail solved together, the wear's slip-zone sub-grid, FASTSIM's strip-integral forces):
/// correlation (a) 0.93, (b) 0.56 (0.94 and 0.57 before session 7's creep correction).
/// (Before the sub-grid, whose wear depended on the contact grid: 0.87 and 0.60, and 0.86 and
/// 0.64 at 2.5e-5 s.) Asserted: (a) > 0.7 and (a) − (b) > 0.15 (measured gap 0.37). The
/// maximum alone is not asserted: the fastest orders are now 23 (97.6 Hz) at 60 km/h and 19
/// (100.8 Hz) at 75 km/h, but before the sub-grid two families grew at nearly the same rate
/// at 60 km/h (order 16 at 67.9 Hz, near the 67.3 Hz first torsion, and orders 22–23) and
/// which led depended on the time step.
#[test]
fn fastest_growing_high_order_follows_a_fixed_frequency() {
    let c = 3.927;
    let g60 = growth_ratio("paper-flat-model-i", 60.0);
    let g75 = growth_ratio("paper-flat-model-i", 75.0);
    for (v, g) in [(60.0, &g60), (75.0, &g75)] {
        let (n, gmax) = fastest_order_12_to_40(g);
        let f = n as f64 * v / 3.6 / c;
        eprintln!("{v} km/h: fastest order {n} (growth {gmax:.2e} per iteration), {f:.1} Hz");
        assert!(gmax > 0.0, "no order of 12-40 grows at {v} km/h");
    }
    assert_fixed_frequency(&g60, &g75, 60.0, 75.0, "Model-I");
}

/// The order of 12–40 (1-based) with the largest growth rate in `g`, and that rate.
fn fastest_order_12_to_40(g: &[f64]) -> (usize, f64) {
    let (i, gmax) = (11..40)
        .map(|i| (i, g[i]))
        .fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
    (i + 1, gmax)
}

/// The growth spectra at `v_lo` and `v_hi` line up at the same passing frequency
/// (correlation > 0.7) clearly better than at the same order (by > 0.15).
fn assert_fixed_frequency(g_lo: &[f64], g_hi: &[f64], v_lo: f64, v_hi: f64, what: &str) {
    let (cf, cw) = frequency_and_order_correlation(g_lo, g_hi, v_lo, v_hi);
    eprintln!("{what}, growth {v_lo} vs {v_hi} km/h: same passing frequency corr {cf:.3}, same order {cw:.3}");
    assert!(
        cf > 0.7,
        "growth spectra do not line up in frequency: {cf:.3}"
    );
    assert!(
        cf - cw > 0.15,
        "fixed frequency {cf:.3} not clearly better than fixed wavelength {cw:.3}"
    );
}

/// The same finding as a growth rate: at 70 km/h the fastest growth of orders 16–25 with the
/// flexible wheelset (Model-I) is far above the rigid wheelset's (Model-II), whose orders
/// 18–25 do not grow at all on a smooth track. Measured (session 10, each wheel against its
/// own rail): Model-I 7.4e-2 per iteration, Model-II 2.1e-2, 3.5×; Model-II's orders 18–25
/// at most −9.7e-3. Session 9: Model-I 7.6e-2 per iteration,
/// Model-II 2.3e-2 (to the digits shown the same as before session 7: that session's change to
/// Model-II and -III here was mostly the longitudinal inconsistency session 8 removed;
/// session 7's correction without the kinematic radius term along x: 2.8e-2;
/// 7.7e-2 and 2.3e-2 before session 7's implicit creep correction with the wheel's velocity
/// increment; 3.3e-2 and 1.3e-2 before the wear's slip-zone sub-grid); asserted with a factor
/// 1.5 (measured 3.5; session 9 3.3). Model-II's orders 18–25 decay: their largest rate is
/// −9.7e-3 (session 9 −1.1e-2, session 7 −7.1e-3; asserted < 0).
#[test]
fn flexible_wheelset_growth_rate_of_orders_16_to_25() {
    let g1 = growth_ratio("paper-flat-model-i", 70.0);
    let g2 = growth_ratio("paper-flat-model-ii", 70.0);
    let max = |g: &[f64]| g[15..25].iter().cloned().fold(f64::MIN, f64::max);
    let (m1, m2) = (max(&g1), max(&g2));
    eprintln!("fastest growth of orders 16-25 at 70 km/h: Model-I {m1:.2e}, Model-II {m2:.2e}");
    assert!(m1 > 0.0);
    assert!(m1 > 1.5 * m2, "Model-I {m1:.2e} vs Model-II {m2:.2e}");
    let m2_18_25 = g2[17..25].iter().cloned().fold(f64::MIN, f64::max);
    eprintln!("fastest growth of orders 18-25 at 70 km/h: Model-II {m2_18_25:.2e}");
    assert!(m2_18_25 < 0.0, "Model-II orders 18-25 grow: {m2_18_25:.2e}");
}

/// Seed §3.3 (Figure 13): orders 16–25 evolve when the wheelset flexibility is included
/// (Model-I and -III) and not with the rail's alone (Model-II). With both flexibilities
/// (Model-III) the effect is weaker than on the lumped track (the modal rail's compliance in
/// series with the wheelset's modes), but it remains: at 70 km/h on the smooth track
/// Model-III's fastest rate over orders 18–21 is +1.9e-2 per iteration, Model-II's −9.7e-3
/// (all four decay; session 10, each wheel against its own rail; session 9: +2.0e-2 and
/// −1.1e-2; with the rail's roll in the geometry +3.1e-2 and −5.3e-3), Model-I's +7.6e-2 (session 9; 7.4e-2 in session 10, above; session 7, without the kinematic radius term along
/// x: +2.4e-2, −7.1e-3, +7.6e-2; before session 7's implicit creep correction with the
/// wheel's increment: +2.0e-2, −1.1e-2, +7.7e-2). Asserted: Model-III's is positive and
/// above Model-II's by at least 1e-2 (measured 2.9e-2; session 9 3.1e-2). On the class-5 track of the Figure 13 runs
/// the irregularity drives growth in both models as well; since session 10 Model-III stands
/// 2.0 dB above Model-II there at iteration 10 and 1.4 dB below at iteration 20 (session 9:
/// 1.3 dB above at iteration 10; seed-figures.md).
#[test]
fn wheelset_flexibility_grows_orders_18_to_21_with_flexible_rails() {
    let g2 = growth_ratio("paper-flat-model-ii", 70.0);
    let g3 = growth_ratio("paper-flat-model-iii", 70.0);
    let max = |g: &[f64]| g[17..21].iter().cloned().fold(f64::MIN, f64::max);
    let (m2, m3) = (max(&g2), max(&g3));
    eprintln!("fastest growth of orders 18-21 at 70 km/h: Model-II {m2:.2e}, Model-III {m3:.2e}");
    assert!(m3 > 0.0, "Model-III orders 18-21 do not grow: {m3:.2e}");
    assert!(
        m3 > m2 + 1e-2,
        "Model-III {m3:.2e} not above Model-II {m2:.2e}"
    );
}

/// Seed §3.3: the 7th–8th orders (30–40 Hz at 70 km/h: the P2 resonance, 34 Hz here, and the
/// sleeper passing) grow with the rail's flexibility (Model-II, -III) and not with the
/// wheelset's alone (Model-I). One iteration at 70 km/h on the smooth track, fastest growth
/// rate of orders 7–8 (session 10, each wheel against its own rail): Model-I +1.19e-2 per
/// iteration, Model-II +3.55e-2, Model-III +1.29e-2 (session 9: +8.8e-3, +3.8e-2, +1.2e-2). With the
/// rail's own roll in the geometry (`rail_roll_in_geometry`, off by default) Model-III's
/// orders 7–8 decay instead (−8.7e-3, below Model-I's −8.0e-3): the rails' outward roll of about 0.1
/// mrad under the wheel moves each contact by about 70 µm, and this smooth-track growth of
/// 1e-2 per iteration turns its sign with it. Asserted: Model-II above twice Model-I
/// (measured 3.0×), Model-III above Model-I (measured 1.08×: a thin margin).
#[test]
fn rail_flexibility_grows_orders_7_to_8() {
    let max = |g: &[f64]| g[6..8].iter().cloned().fold(f64::MIN, f64::max);
    let m1 = max(&growth_ratio("paper-flat-model-i", 70.0));
    let m2 = max(&growth_ratio("paper-flat-model-ii", 70.0));
    let m3 = max(&growth_ratio("paper-flat-model-iii", 70.0));
    eprintln!("fastest growth of orders 7-8 at 70 km/h: I {m1:.2e}, II {m2:.2e}, III {m3:.2e}");
    assert!(
        m2 > 2.0 * m1 && m2 > 0.0,
        "Model-II {m2:.2e} vs Model-I {m1:.2e}"
    );
    assert!(m3 > m1, "Model-III {m3:.2e} vs Model-I {m1:.2e}");
}

/// Why Model-II's orders 16–25 grow on the class-5 track (seed-figures.md, Figure 14) but
/// not on the smooth one: on a smooth tangent track without traction the steady creepages
/// vanish, the slip zones are thin and the polygon's wear is of second order in the
/// creepage it drives; a steady creepage (traction here, the irregularity's kinematics on
/// the class-5 track) opens the slip zones and the wear then follows the rigid wheelset's
/// coupled wheel–track resonance on the modal rail (the force per unit roughness of
/// `polywear-dynamics/tests/track_receptance.rs` peaks at 90 Hz; above it the force lags the
/// roughness). Model-II, smooth track, one iteration from the flat, 20 kN m traction on every
/// wheelset balanced by 50 wagons (about 0.24 of μN per wheel, mean longitudinal creepage
/// −7.1e-4 to −8.2e-4), growth averaged over the 8 wheels. Asserted, with the thresholds of the
/// Model-I test above: (a) the growth spectra at 60 and 80 km/h line up in passing
/// frequency (correlation > 0.7) clearly better than in order (by > 0.15); (b) the
/// fastest-growing order of 12–40 has its passing frequency in 76–117 Hz at both speeds
/// (the resonance's 90 Hz −15 % … +30 %: the growth is above it); (c) at 70 km/h the
/// traction raises the mean growth of orders 16–25 above 0.1 per iteration and above 3×
/// the value without traction. Measured: (a) 0.973 against 0.008; (b) order 22 (93.4 Hz,
/// +0.48 per iteration) at 60 km/h, order 17 (96.2 Hz, +0.44) at 80 km/h; (c) +0.33
/// against −0.011. The same runs with no train accelerate the locomotive by 6–11 % over the
/// pass (which warns) and put the fastest orders about 10 % lower in frequency.
#[test]
fn steady_creepage_grows_the_rigid_wheelset_track_resonance() {
    let c = 3.927;
    let torque = 20e3;
    let g60 = mean_growth_ratio_with_torque("paper-flat-model-ii", 60.0, torque);
    let g80 = mean_growth_ratio_with_torque("paper-flat-model-ii", 80.0, torque);
    assert_fixed_frequency(&g60, &g80, 60.0, 80.0, "Model-II under traction");
    for (v, g) in [(60.0, &g60), (80.0, &g80)] {
        let (n, gmax) = fastest_order_12_to_40(g);
        let f = n as f64 * v / 3.6 / c;
        eprintln!(
            "Model-II under traction, {v} km/h: fastest order of 12-40 {n} ({f:.1} Hz, {gmax:.3} per iteration)"
        );
        assert!(gmax > 0.0, "no order of 12-40 grows at {v} km/h");
        assert!(
            (76.0..=117.0).contains(&f),
            "fastest order at {f:.1} Hz at {v} km/h, outside 76-117 Hz"
        );
    }
    let band = |g: &[f64]| g[15..25].iter().sum::<f64>() / 10.0;
    let with = band(&mean_growth_ratio_with_torque(
        "paper-flat-model-ii",
        70.0,
        torque,
    ));
    let without = band(&mean_growth_ratio_with_torque(
        "paper-flat-model-ii",
        70.0,
        0.0,
    ));
    eprintln!("Model-II, 70 km/h: mean growth of orders 16-25 {with:.3} with traction, {without:.3} without");
    assert!(
        with > 0.1 && with > 3.0 * without,
        "traction {with:.3} vs none {without:.3}"
    );
}
