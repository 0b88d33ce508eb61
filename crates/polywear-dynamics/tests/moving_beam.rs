//! `PassOptions::beam_window_m`: the modal beam moved on under the vehicle. Model-II (rigid
//! wheelsets, modal rails) on the smooth track under the Figure 5 stand-in's 17th–24th
//! orders at 75 km/h, two revolutions after a 0.3 s settling (14.1 m): on a beam over the
//! whole distance, and on one sized for 4 m of running and moved on by 3.6 m (six sleeper
//! spacings) every 4 m, once in the settling and twice in the pass; and the same 72 m
//! beam moved the same way.

mod common;
use polywear_dynamics::coupled::{
    required_line_length_m, ChannelRecorder, PassOptions, WheelSurface,
};
use polywear_track::TrackParams;
use polywear_vehicle::{LocomotiveParams, VehicleModel, WheelsetParams};

const CHANNELS: [&str; 7] = [
    "normal_force_1l",
    "lateral_force_1l",
    "creepage_x_1l",
    "creepage_y_1l",
    "rail_disp_z_1l",
    "rail_accel_z_1l",
    "normal_force_4r",
];

/// The channels of a pass, the beam's length and the distance the beam was moved; the beam
/// of `required_track_length_m`, or of `beam_length_m` when given.
fn pass(beam_window_m: f64, beam_length_m: Option<f64>) -> (Vec<Vec<f64>>, f64, f64) {
    let opts = PassOptions {
        speed_kmh: 75.0,
        revolutions: 2,
        channels: CHANNELS.iter().map(|c| c.to_string()).collect(),
        beam_window_m,
        ..PassOptions::default()
    };
    let (mut sys, length) = common::smooth_model_ii(opts, beam_length_m);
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

/// Per channel: the rms of the difference over the pass against the channel's standard
/// deviation, and the largest difference against its largest value.
fn compare(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) -> Vec<(f64, f64)> {
    CHANNELS
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let (a, b) = (&a[j], &b[j]);
            assert_eq!(a.len(), b.len());
            let n = a.len() as f64;
            let mean = a.iter().sum::<f64>() / n;
            let sd = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
            let rms = (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n).sqrt();
            let big = a.iter().fold(0.0_f64, |m, x| m.max((x - mean).abs()));
            let worst = a
                .iter()
                .zip(b)
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
            println!(
                "{what} {name}: rms difference {:.3} % of sd, largest {:.3} % of the largest",
                100.0 * rms / sd,
                100.0 * worst / big
            );
            (rms / sd, worst / big)
        })
        .collect()
}

/// The beam moved on reproduces the pass on the whole beam, per channel (rms difference
/// against the standard deviation, largest difference against the largest excursion).
///
/// - The same 72 m beam, moved 3 × 3.6 m, against itself unmoved: what differs is what each
///   move drops (the field behind the vehicle and the modal truncation's ringing, see the
///   track crate's `moving_beam` test; the accelerations carried over approximately, as
///   the ringing of the acceleration field does not vanish on the dropped stretch).
///   Measured at most 0.10 % rms and 0.37 % largest (creepage_y); with the integrator's
///   accelerations left unmapped the rms rises to 0.73 % (the review's figure). Asserted
///   0.3 % rms, 1.5 % largest; the rail's acceleration 1.5 % rms (measured 0.52 %) and 0.5 %
///   largest (0.24 %; 0.90 % when the channel reads the rail at its unmoved position after
///   a move, as before the fix).
/// - The beam sized for the window (60 m) against the 72 m whole beam, as a run uses it:
///   the beam's length adds its own difference (other modes and end reflections; two whole
///   beams of 72 and 78 m differ by 0.07–0.13 %). Measured at most 0.22 %; asserted 1 %;
///   the rail's acceleration, whose top modes' frequencies move with the length, 1.05 %
///   (asserted 3 %).
#[test]
fn a_moving_beam_reproduces_the_pass_on_the_whole_beam() {
    let (whole, l_whole, moved_whole) = pass(0.0, None);
    let (same, l_same, moved_same) = pass(4.0, Some(l_whole));
    let (moving, l_moving, moved) = pass(4.0, None);
    let opts = PassOptions {
        revolutions: 2,
        beam_window_m: 4.0,
        ..PassOptions::default()
    };
    let v = VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap();
    let tp = TrackParams::default();
    let line = required_line_length_m(&v, &tp, &opts).unwrap();
    println!("beam {l_moving} m moving (moved {moved:.1} m), {l_whole} m whole; line {line} m");
    assert_eq!(l_same, l_whole);
    assert!(l_moving < l_whole, "the moving beam is the shorter one");
    assert_eq!(line, l_whole, "the irregularity covers the whole line");
    // three moves of six spacings (3.6 m each, the most whole spacings within the 4 m run
    // at the step that reaches it): at 4 m (in the settling), 7.6 m and 11.2 m of 14.1 m
    assert!((moved - 3.0 * 3.6).abs() < 1e-9, "moved {moved} m");
    assert_eq!(moved_same, moved);
    assert_eq!(moved_whole, 0.0);
    for ((rms, worst), name) in compare(&whole, &same, "same beam")
        .into_iter()
        .zip(CHANNELS)
    {
        // the rail's acceleration carries the top modes' share of what each move drops
        // (measured 0.52 % rms): its check is the largest difference, which a channel read
        // at the unmoved position gives at the move steps (0.90 % against 0.24 %)
        let (rms_limit, worst_limit) = if name.starts_with("rail_accel") {
            (0.015, 0.005)
        } else {
            (0.003, 0.015)
        };
        assert!(rms < rms_limit, "same beam, {name}: rms {rms:e}");
        assert!(worst < worst_limit, "same beam, {name}: largest {worst:e}");
    }
    for ((rms, _), name) in compare(&whole, &moving, "sized beam")
        .into_iter()
        .zip(CHANNELS)
    {
        // the rail's acceleration is the top modes', whose frequencies move with the beam's
        // length (measured 1.05 %)
        let limit = if name.starts_with("rail_accel") {
            0.03
        } else {
            0.01
        };
        assert!(rms < limit, "sized beam, {name}: rms {rms:e}");
    }
}
