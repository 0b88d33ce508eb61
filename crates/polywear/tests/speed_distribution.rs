//! The speed-distribution run (`operation.speed_distribution`): each iteration's mileage is
//! split over speed classes, one pass per class, k·w = (M/C) Σ m_i w̄_i.

use polywear::run::{evolve, initial_state};
use polywear::source::load_scenario;

const SHORT: &[&str] = &[
    "evolution.iterations=1",
    "evolution.pass_revolutions=1",
    "evolution.settling_distance_m=4.0",
    "track.irregularity_class=0",
];

/// The seed's linear Eq. 10 (no paired reference, no coherence split): the mileage split is
/// then exact, whatever the classes.
const LINEAR: &[&str] = &[
    "evolution.paired_round_pass=false",
    "evolution.coherence_threshold=0",
];

/// The preset's initial wheel 1l.
fn initial_polygon() -> Vec<f64> {
    let loaded = load_scenario("paper-flat-model-ii", &[]).unwrap();
    initial_state(&loaded).unwrap().polygons[0]
        .samples_m()
        .to_vec()
}

/// Largest sample-wise difference, m.
fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn final_polygon(extra: &[&str]) -> Vec<f64> {
    let mut o: Vec<String> = SHORT.iter().map(|s| s.to_string()).collect();
    o.extend(extra.iter().map(|s| s.to_string()));
    let loaded = load_scenario("paper-flat-model-ii", &o).unwrap();
    let end = evolve(&loaded).unwrap();
    end.polygons[0].samples_m().to_vec()
}

/// Two classes at the same speed with shares 0.3/0.7 must give the update of the single
/// speed: the passes are identical (deterministic), so the combined depth per revolution
/// equals the single pass's depth per revolution, and k·w follows. Only the order of the
/// floating-point sums differs: 1e-9 of the largest change is far above that round-off
/// (≈1e-15) and far below any modelling difference. With the linear update (LINEAR); the
/// default update scales the track-driven part by √k per class, and two identical class
/// passes are then not two independent samples, so the invariance does not hold there by
/// design (see `paired_split_keeps_the_locked_part`).
#[test]
fn split_over_equal_speeds_equals_the_single_speed() {
    let base = final_polygon(LINEAR);
    let mut o = LINEAR.to_vec();
    o.push("operation.speed_distribution=[{speed_kmh = 70.0, mileage_fraction = 0.3}, {speed_kmh = 70.0, mileage_fraction = 0.7}]");
    let split = final_polygon(&o);
    let change = max_abs_diff(&base, &initial_polygon());
    assert!(change > 0.0, "the pass changed nothing");
    let diff = max_abs_diff(&base, &split);
    assert!(diff <= 1e-9 * change, "diff {diff:e} vs change {change:e}");
}

/// A distribution over two different speeds changes the result (each class really runs at
/// its own speed): the update differs from the single speed's by more than 1 % of the
/// update itself (the wear per revolution changes with the speed through the creepages and
/// the polygon's passing frequencies; round-off differences would be ~1e-9 of it).
#[test]
fn different_speeds_give_a_different_update() {
    let base = final_polygon(&[]);
    let mixed = final_polygon(&[
        "operation.speed_distribution=[{speed_kmh = 60.0, mileage_fraction = 0.5}, {speed_kmh = 75.0, mileage_fraction = 0.5}]",
    ]);
    let change = max_abs_diff(&base, &initial_polygon());
    let diff = max_abs_diff(&base, &mixed);
    eprintln!("different speeds: diff {diff:e} against the update {change:e}");
    assert!(change > 0.0, "the pass changed nothing");
    assert!(diff > 1e-2 * change, "diff {diff:e} vs change {change:e}");
}

/// With the paired update every speed class is updated with its own k_i = m_i M / d_i, its
/// own revolution samples and reference (independent samples of the service). On a round wheel
/// on a smooth track the locked difference is exactly zero, so both polygons change only by the
/// track-driven part: √k·Z for the single speed, Σ √(m_i)·√k·Z for two classes at the same
/// speed, whose passes are identical and therefore add coherently: (√0.3 + √0.7) = 1.3837 times
/// the single speed's, to 1e-9 (only the order of the sums differs). Weighting the classes by
/// m_i (1.0) or a missing reference (0) fails by far.
#[test]
fn paired_classes_scale_the_track_driven_part_by_sqrt_k_each() {
    let round = ["wheel.initial.kind=\"round\""];
    let single = final_polygon(&round);
    let split = final_polygon(&[
        round[0],
        "operation.speed_distribution=[{speed_kmh = 70.0, mileage_fraction = 0.3}, {speed_kmh = 70.0, mileage_fraction = 0.7}]",
    ]);
    let dev = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|x| (x - m).abs()).fold(0.0, f64::max)
    };
    let (a, b) = (dev(&single), dev(&split));
    assert!(a > 0.0, "no track-driven part on a smooth track (sleepers)");
    let expect = 0.3f64.sqrt() + 0.7f64.sqrt();
    assert!(
        (b / a / expect - 1.0).abs() < 1e-9,
        "{b:e} / {a:e} vs {expect}"
    );
}
