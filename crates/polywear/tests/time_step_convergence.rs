//! Convergence of one wear iteration in the time step on the lumped track (Model-I), where
//! the implicit rail-head creep correction's share of the wheel's velocity increment matters
//! most (the rail body is heavy: the correction's stiffness ratio k = c_a c W_rail ≈ 0.5 at
//! the default step, against ≈ 25 for the modal rail head).
//!
//! The seed's flat (0.15 m × 0.1 mm) on a smooth track at 75 km/h, one iteration (6
//! revolutions, 10 m settling): the growth rates `Re(ΔZ_n / Z_n)` of orders 12–40 on all
//! eight wheels at the default Δt = 1e-4 s against Δt = 2.5e-5 s.

use polywear::run::{evolve, initial_state};
use polywear::source::load_scenario;
use polywear_evolution::spectrum;

/// Growth rates of orders 12–40 of every wheel for one iteration at step `dt_s`.
fn growth_rates(dt_s: f64) -> Vec<f64> {
    let o: Vec<String> = vec![
        "track.irregularity_class=0".into(),
        "evolution.iterations=1".into(),
        "evolution.pass_revolutions=6".into(),
        "evolution.settling_distance_m=10.0".into(),
        "operation.speed_kmh=75".into(),
        format!("simulation.time_step_s={dt_s}"),
    ];
    let loaded = load_scenario("paper-flat-model-i", &o).unwrap();
    let before = initial_state(&loaded).unwrap();
    let end = evolve(&loaded).unwrap();
    let mut rates = Vec::new();
    for (b, a) in before.polygons.iter().zip(&end.polygons) {
        let sb = spectrum(b, 40).unwrap();
        let sa = spectrum(a, 40).unwrap();
        for n in 12..=40 {
            let z = |s: &polywear_evolution::Spectrum| {
                let (a, ph) = (s.amplitude_um[n - 1], s.phase_rad[n - 1]);
                (a * ph.cos(), a * ph.sin())
            };
            let (zb, za) = (z(&sb), z(&sa));
            // Re((Z_a − Z_b) / Z_b)
            let (dr, di) = (za.0 - zb.0, za.1 - zb.1);
            let den = zb.0 * zb.0 + zb.1 * zb.1;
            rates.push((dr * zb.0 + di * zb.1) / den);
        }
    }
    rates
}

/// The growth rates at the default step within 5 % (relative norm over orders 12–40 and the
/// eight wheels) of those at 2.5e-5 s. Measured: 0.52 % (with the correction of sessions
/// 4–6, the rail's increment alone: 12.9 %, which fails). With a 10-revolution pass: 0.6 %,
/// and 1.5 % against the same scheme at 6.25e-6 s; the rail-only correction 12.8 % (15.4 %
/// against 6.25e-6 s), and the whole relative increment (θ = 1: the wheel's creep damping
/// made backward Euler) 22 % (33 %). The
/// tolerance is a third of the former scheme's error: a correction that again shifted the
/// creep force by the wheel's increment, or dropped the rail's, fails it.
#[test]
fn lumped_track_wear_iteration_converges_at_the_default_step() {
    let coarse = growth_rates(1e-4);
    let fine = growth_rates(2.5e-5);
    let num: f64 = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let den: f64 = fine.iter().map(|b| b * b).sum::<f64>().sqrt();
    let max = fine.iter().cloned().fold(f64::MIN, f64::max);
    println!(
        "growth rates, orders 12-40, 8 wheels: 1e-4 s vs 2.5e-5 s {:.2} % apart (largest rate {max:.3e})",
        100.0 * num / den
    );
    assert!(max > 1e-2, "the flat should grow orders 12-40: {max:e}");
    assert!(num / den < 0.05, "{:.2} %", 100.0 * num / den);
}
