//! `PassOptions::beam_window_m`: the modal beam moved on under the vehicle. Model-II (rigid
//! wheelsets, modal rails) on the smooth track under the Figure 5 stand-in's 17th–24th
//! orders at 75 km/h, two revolutions after a 0.3 s settling (14.1 m): on a beam over the
//! whole distance, and on one sized for 4 m of running and moved on by 3.6 m (six sleeper
//! spacings) every 4 m, once in the settling and twice in the pass.

mod common;
use polywear_dynamics::coupled::{
    required_line_length_m, required_track_length_m, ChannelRecorder, CoupledSystem, Flexibility,
    PassOptions, SmoothTrack, WheelSurface,
};
use polywear_track::{modal::ModalTrack, TrackParams};
use polywear_vehicle::{LocomotiveParams, VehicleModel, WheelsetParams};

const CHANNELS: [&str; 6] = [
    "normal_force_1l",
    "lateral_force_1l",
    "creepage_x_1l",
    "creepage_y_1l",
    "rail_disp_z_1l",
    "normal_force_4r",
];

/// The channels of a pass, the beam's length and the distance the beam was moved.
fn pass(beam_window_m: f64) -> (Vec<Vec<f64>>, f64, f64) {
    let v = VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap();
    let tp = TrackParams {
        irregularity_class: 0,
        ..TrackParams::default()
    };
    let opts = PassOptions {
        speed_kmh: 75.0,
        revolutions: 2,
        channels: CHANNELS.iter().map(|c| c.to_string()).collect(),
        beam_window_m,
        ..PassOptions::default()
    };
    let length = required_track_length_m(&v, &tp, &opts).unwrap();
    let track = Box::new(ModalTrack::new(&tp, length).unwrap());
    let geom = Box::new(common::s1002_chn60(&tp));
    let mut sys =
        CoupledSystem::new(Flexibility::II, v, track, geom, Box::new(SmoothTrack), opts).unwrap();
    let wheel = common::figure5_wheel();
    let surfaces: [&dyn WheelSurface; 1] = [&wheel];
    let mut rec = ChannelRecorder::default();
    let summary = sys.run_pass(&surfaces, &mut rec).unwrap();
    (
        (0..CHANNELS.len()).map(|j| rec.column(j)).collect(),
        length,
        summary.beam_moved_m,
    )
}

/// The beam moved on reproduces the pass on the whole beam: per channel, the rms of the
/// difference over the pass against the channel's standard deviation. What the moving
/// beam changes is the beam's length (60 against 72 m here: other modes, other end
/// reflections) and, at each of its three moves, the modal truncation's ringing (see the track crate's
/// `moving_beam` test); measured on the CLI preset (Model-III, 10 revolutions, 115 m
/// against 67 m) the same figure is 0.12 % at most, and a beam of 120 m instead of 115 m
/// without moving changes it by 0.11 %. Here measured at most 0.22 % (creepage_x_1l); asserted 1 %.
#[test]
fn a_moving_beam_reproduces_the_pass_on_the_whole_beam() {
    let (whole, l_whole, moved_whole) = pass(0.0);
    let (moving, l_moving, moved) = pass(4.0);
    let opts = PassOptions {
        revolutions: 2,
        beam_window_m: 4.0,
        ..PassOptions::default()
    };
    let v = VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap();
    let tp = TrackParams::default();
    let line = required_line_length_m(&v, &tp, &opts).unwrap();
    println!("beam {l_moving} m moving (moved {moved:.1} m), {l_whole} m whole; line {line} m");
    assert!(l_moving < l_whole, "the moving beam is the shorter one");
    // three moves of six spacings (3.6 m each, the most whole spacings within the 4 m run
    // at the step that reaches it): at 4 m (in the settling), 7.6 m and 11.2 m of 14.1 m
    assert!((moved - 3.0 * 3.6).abs() < 1e-9, "moved {moved} m");
    assert_eq!(moved_whole, 0.0);
    assert_eq!(line, l_whole, "the irregularity covers the whole line");
    for (j, name) in CHANNELS.iter().enumerate() {
        let (a, b) = (&whole[j], &moving[j]);
        assert_eq!(a.len(), b.len());
        let n = a.len() as f64;
        let mean = a.iter().sum::<f64>() / n;
        let sd = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let diff = (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n).sqrt();
        println!(
            "{name}: rms difference {:.3e} of sd {sd:.3e} ({:.3} %)",
            diff,
            100.0 * diff / sd
        );
        assert!(diff < 0.01 * sd, "{name}: {diff:e} of {sd:e}");
    }
}
