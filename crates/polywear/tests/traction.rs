//! Traction and braking torques (issue 4, `vehicle.traction_torque_nm`): nothing holds the
//! locomotive's speed, so unbalanced torques accelerate it by Newton's second law, and the
//! pass says so; a train of wagons balances them.

use polywear::run::{build_system, simulate};
use polywear::source::load_scenario;

/// Overrides of a short Model-II pass on a smooth track with `torque_nm` on every wheelset
/// and `wagons` wagons.
fn overrides(torque_nm: f64, wagons: usize) -> Vec<String> {
    let t = format!("{torque_nm:?}");
    vec![
        format!("vehicle.traction_torque_nm=[{t}, {t}, {t}, {t}]"),
        format!("vehicle.wagons.count={wagons}"),
        "track.irregularity_class=0".into(),
        "evolution.pass_revolutions=4".into(),
        "evolution.settling_distance_m=6.0".into(),
        "output.channels=[\"normal_force_1l\"]".into(),
    ]
}

/// The carbody's longitudinal velocity at the end of the pass as the speed-drift warning
/// reports it (m/s), or `None` without the warning.
fn reported_drift_m_s(warnings: &[String]) -> Option<f64> {
    let w = warnings.iter().find(|w| w.contains("speed drifted"))?;
    let rest = &w[w.find("(carbody ")? + "(carbody ".len()..];
    rest.split_whitespace().next()?.parse().ok()
}

/// Newton on the whole locomotive: with 20 kN m on each wheelset (128 kN at the 0.625 m
/// rolling radius) and no train, the carbody's velocity at the end of the pass is
/// `a (t_pass + 1/c_s)`, `a = F / M_eff`, `M_eff` the bodies' masses plus each wheelset's
/// spin inertia over r₀², and `1/c_s` the lag of the settling's mass-proportional damping
/// (its steady velocity is a/c_s). Tolerance 2 %: the creep force follows the torque with
/// the wheelset's spin transient (milliseconds) and the settling's approach to its steady
/// velocity (e^{−c_s t_settle} ≈ 1e-4); the suspension's longitudinal oscillation about the
/// accelerating mean is below a percent of the drift. Braking gives the opposite drift; 50
/// wagons (5000 t) take the drift below the warning's 1 %. Measured: M_eff 100 818 kg,
/// drift 1.0700 m/s against Newton's 1.0679 m/s (0.2 %).
#[test]
fn unbalanced_traction_accelerates_the_locomotive_by_newtons_law() {
    let torque = 20e3;
    let loaded = load_scenario("paper-flat-model-ii", &overrides(torque, 0)).unwrap();
    let sys = build_system(&loaded, Vec::new()).unwrap();
    let v = &sys.vehicle;
    let mut m_eff: f64 = v
        .bodies
        .iter()
        .filter(|b| !b.name.starts_with("wagon"))
        .map(|b| b.mass_kg)
        .sum();
    for ws in &v.wheelsets {
        // the spin DOF's inertia (pitch of the wheelset body)
        m_eff += 1.0 / v.inv_mass[ws.rigid_dof + 4] / ws.rolling_radius_m.powi(2);
    }
    let r0 = v.wheelsets[0].rolling_radius_m;
    let force = 4.0 * torque / r0;
    let sc = &loaded.scenario;
    let speed = sc.operation.speed_m_s();
    let t_pass = (sc.evolution.pass_revolutions as f64 * sc.wheelset.circumference_m
        / speed
        / sc.simulation.time_step_s)
        .round()
        * sc.simulation.time_step_s;
    let c_s = polywear_dynamics::coupled::PassOptions::default().settle_damping_per_s;
    let expected = force / m_eff * (t_pass + 1.0 / c_s);

    let sim = simulate(&loaded).unwrap();
    let drift = reported_drift_m_s(&sim.record.warnings).expect("no speed-drift warning");
    eprintln!(
        "M_eff {m_eff:.0} kg, F {force:.0} N: carbody drift {drift:.4} m/s, Newton {expected:.4} m/s"
    );
    assert!(
        (drift - expected).abs() < 0.02 * expected,
        "drift {drift:.4} m/s against Newton's {expected:.4} m/s"
    );

    let braking = load_scenario("paper-flat-model-ii", &overrides(-torque, 0)).unwrap();
    let db = reported_drift_m_s(&simulate(&braking).unwrap().record.warnings)
        .expect("no speed-drift warning under braking");
    assert!(
        (db + drift).abs() < 0.02 * drift,
        "braking drift {db:.4} m/s against traction's {drift:.4} m/s"
    );

    let train = load_scenario("paper-flat-model-ii", &overrides(torque, 50)).unwrap();
    let w = simulate(&train).unwrap().record.warnings;
    assert!(
        reported_drift_m_s(&w).is_none(),
        "a 5000 t train still drifts: {w:?}"
    );
}
