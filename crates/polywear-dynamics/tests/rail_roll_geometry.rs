//! `PassOptions::rail_roll_in_geometry` (off by default): with it the rail's own roll turns
//! its profile under the wheel. Model-II (rigid wheelset, modal rails) on the smooth track
//! under the Figure 5 stand-in's 17th–24th orders at 75 km/h: the polygon's vertical force
//! rolls the rail through the contact's eccentricity (≈ 0.1 mrad), and with the option the
//! contact angle of wheel 1l follows that roll. Measured (session 10, two revolutions):
//! standard deviation of the contact angle 3.2e-4 rad with the option, 1.2e-4 rad without
//! (the rail's lateral deflection alone; 3.2e-5 in session 9, when both wheels took the
//! rails' mean). Asserted: more than twice as large with it (measured 2.7×).

mod common;
use polywear_dynamics::coupled::{ChannelRecorder, PassOptions, WheelSurface};

/// Standard deviation of the contact angle of wheel 1l over the last two thirds of a pass.
fn contact_angle_sd(rail_roll_in_geometry: bool) -> f64 {
    let opts = PassOptions {
        speed_kmh: 75.0,
        revolutions: 2,
        channels: vec!["contact_angle_1l".into()],
        rail_roll_in_geometry,
        ..PassOptions::default()
    };
    let (mut sys, _) = common::smooth_model_ii(opts, None);
    let wheel = common::figure5_wheel();
    let surfaces: [&dyn WheelSurface; 1] = [&wheel];
    let mut rec = ChannelRecorder::default();
    sys.run_pass(&surfaces, &mut rec).unwrap();
    let a = rec.column(0);
    let tail = &a[a.len() / 3..];
    let n = tail.len() as f64;
    let m = tail.iter().sum::<f64>() / n;
    (tail.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n).sqrt()
}

#[test]
fn the_rails_own_roll_turns_the_contact_only_with_the_option() {
    let (with, without) = (contact_angle_sd(true), contact_angle_sd(false));
    println!(
        "contact angle sd of wheel 1l: {with:.3e} rad with the rail's roll, {without:.3e} without"
    );
    assert!(with > 2.0 * without, "{with:e} against {without:e}");
    assert!(without > 0.0);
}
