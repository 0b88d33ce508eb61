//! Issue 5: "a wheel that starts round on a smooth track stays round (no spurious growth)".

use polywear::run::evolve;
use polywear::source::load_scenario;

/// A round wheel on a smooth track, Model-III, two iterations of 2000 km. The wear is
/// nearly uniform: what is not uniform is the imprint of the sleeper passing (32.4 Hz at
/// 70 km/h, 6.55 sleepers per revolution, not locked to the wheel) over a two-revolution
/// pass, measured at ~0.1 % of the mean radius loss. A spurious growth mechanism (wear that
/// feeds on the wheel's own out-of-roundness without a physical cause) would grow the
/// out-of-roundness geometrically; we demand that its rms stays below 1 % of the mean radius
/// loss of the same wheel, and that the loss over the two iterations (4000 km) lies in a
/// plausibility window of 1–100 µm (a sanity bound on the scale, not a validation of the
/// wear rate, which the contact crate's `wear_usfd_archard.rs` and `wear_grid_convergence.rs` check).
#[test]
fn round_wheel_on_smooth_track_stays_round() {
    let o: Vec<String> = [
        "wheel.initial.kind=round",
        "track.irregularity_class=0",
        "evolution.iterations=2",
        "evolution.pass_revolutions=2",
        "evolution.settling_distance_m=6.0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let loaded = load_scenario("paper-flat-model-iii", &o).unwrap();
    let end = evolve(&loaded).unwrap();
    for (w, p) in end.polygons.iter().enumerate() {
        let loss = end.mean_radius_loss_m[w];
        assert!(
            loss > 1e-6 && loss < 100e-6,
            "wheel {w}: mean radius loss {loss:e} m over 4000 km"
        );
        assert!(
            p.rms_m() < 0.01 * loss,
            "wheel {w}: rms {:e} m against loss {loss:e} m",
            p.rms_m()
        );
    }
}
