//! The rail channels under the wheel: `rail_accel_z_<ws><side>` is the rail's vertical
//! acceleration at the contact point. On the lumped track (Model-I) the point is the rail
//! body's DOF, so the channel must equal the second time difference of `rail_disp_z` of
//! the same wheel (no convective term). With Zhai's ψ = φ = ½ the identity is exact:
//! x_{n+1} − 2x_n + x_{n−1} = Δt² a_n (expand the two updates), so on a pass over a
//! 17th–24th order polygon (75 km/h, 90–127 Hz) the two agree to round-off.

mod common;
use polywear_common::Side;
use polywear_dynamics::coupled::{
    ChannelRecorder, CoupledSystem, Flexibility, HarmonicWheel, PassOptions, SmoothTrack,
    WheelSurface,
};
use polywear_track::{lumped::LumpedTrack, TrackParams};
use polywear_vehicle::{wheelset_modes, LocomotiveParams, VehicleModel, WheelsetParams};

/// Measured: rms of (second difference − channel) 5.6e-13 of the channel's rms (round-off of
/// differencing ~1e-4 m displacements over Δt² = 1e-8 s²); asserted 1e-6. A channel that
/// returned another quantity, another wheel's rail or the acceleration of another step
/// would be off by order one.
#[test]
fn rail_acceleration_is_the_second_derivative_of_the_rail_displacement_on_the_lumped_track() {
    let loco = LocomotiveParams::default();
    let wsp = WheelsetParams::default();
    let v = VehicleModel::flexible(&loco, &wsp, &wheelset_modes(&wsp).unwrap()).unwrap();
    let tp = TrackParams {
        irregularity_class: 0,
        ..TrackParams::default()
    };
    let dt = 1e-4;
    let opts = PassOptions {
        speed_kmh: 75.0,
        time_step_s: dt,
        revolutions: 2,
        channels: vec!["rail_disp_z_2r".into(), "rail_accel_z_2r".into()],
        ..PassOptions::default()
    };
    let sides: Vec<Side> = (0..v.wheelsets.len()).flat_map(|_| Side::BOTH).collect();
    let track = Box::new(LumpedTrack::new(&tp, &sides).unwrap());
    let geom = Box::new(common::s1002_chn60(&tp));
    let mut sys =
        CoupledSystem::new(Flexibility::I, v, track, geom, Box::new(SmoothTrack), opts).unwrap();
    let wheel = HarmonicWheel {
        circumference_m: 3.927,
        harmonics: (17..=24).map(|n| (n, 20e-6, 0.3 * n as f64)).collect(),
    };
    let surfaces: [&dyn WheelSurface; 1] = [&wheel];
    let mut rec = ChannelRecorder::default();
    sys.run_pass(&surfaces, &mut rec).unwrap();
    let z = rec.column(0);
    let a = rec.column(1);
    let n = z.len();
    let (mut e2, mut a2) = (0.0, 0.0);
    for k in n / 4..n - 1 {
        let fd = (z[k + 1] - 2.0 * z[k] + z[k - 1]) / (dt * dt);
        e2 += (fd - a[k]).powi(2);
        a2 += a[k] * a[k];
    }
    let rel = (e2 / a2).sqrt();
    println!(
        "rail acceleration rms {:.3} m/s2; second difference vs channel {:.2e}",
        (a2 / (n - 1 - n / 4) as f64).sqrt(),
        rel
    );
    assert!(a2 > 0.0);
    assert!(rel < 1e-6, "relative difference {rel}");
}
