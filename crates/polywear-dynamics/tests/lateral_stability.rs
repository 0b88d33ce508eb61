//! Lateral stability of the default locomotive on a smooth track (no hunting).
//!
//! A single 1−cos alignment bump (5 mm, 3 m long, both rails) kicks the front wheelset
//! laterally; on an otherwise perfectly smooth, straight track the lateral wheel/rail force
//! of wheel 1l must then return to its static value. A vehicle above its critical
//! (hunting) speed would instead keep or grow a self-excited oscillation at the
//! kinematic frequency. This is what separates hunting (an instability) from the forced
//! response to the FRA alignment seen on irregular track (see `examples/lateral_probe.rs`).
//!
//! A straight track turned by a small angle (alignment ramp) checks the kinematics of the
//! lateral creepage: a vehicle that follows it (every body yawed by the angle, drifting
//! sideways at V·α) rolls without lateral slip.

use polywear_common::Side;
mod common;
use polywear_dynamics::coupled::{
    required_track_length_m, ChannelRecorder, CoupledSystem, Flexibility, PassOptions,
    RailIrregularity,
};
use polywear_track::{modal::ModalTrack, TrackParams};
use polywear_vehicle::{LocomotiveParams, VehicleModel, WheelsetParams};

struct Bump {
    x0_m: f64,
    length_m: f64,
    amplitude_m: f64,
}

impl RailIrregularity for Bump {
    fn at(&self, _side: Side, x_m: f64) -> (f64, f64) {
        let u = (x_m - self.x0_m) / self.length_m;
        if (0.0..1.0).contains(&u) {
            let c = (2.0 * std::f64::consts::PI * u).cos();
            (0.0, self.amplitude_m * 0.5 * (1.0 - c))
        } else {
            (0.0, 0.0)
        }
    }
}

/// A straight track turned by `slope` after `x0_m`, with a parabolic transition over
/// `length_m`.
struct Ramp {
    x0_m: f64,
    length_m: f64,
    slope: f64,
}

impl RailIrregularity for Ramp {
    fn at(&self, _side: Side, x_m: f64) -> (f64, f64) {
        let u = x_m - self.x0_m;
        let y = if u <= 0.0 {
            0.0
        } else if u < self.length_m {
            self.slope * u * u / (2.0 * self.length_m)
        } else {
            self.slope * (u - 0.5 * self.length_m)
        };
        (0.0, y)
    }
}

use common::s1002_chn60;

/// Peak |F − F_end| of wheel 1l's lateral force over `[t0, t1)`, N, with F_end the mean
/// over the last 0.5 s.
fn deviation(t: &[f64], f: &[f64], t0: f64, t1: f64) -> f64 {
    let t_end = t[t.len() - 1];
    let tail: Vec<f64> = t
        .iter()
        .zip(f)
        .filter(|(ti, _)| **ti > t_end - 0.5)
        .map(|(_, fi)| *fi)
        .collect();
    let f_end = tail.iter().sum::<f64>() / tail.len() as f64;
    t.iter()
        .zip(f)
        .filter(|(ti, _)| **ti >= t0 && **ti < t1)
        .map(|(_, fi)| (fi - f_end).abs())
        .fold(0.0, f64::max)
}

#[test]
fn locomotive_lateral_kick_decays_at_120_kmh() {
    let speed_kmh = 120.0;
    let tp = TrackParams {
        irregularity_class: 0,
        ..TrackParams::default()
    };
    let vehicle =
        VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap();
    let opts = PassOptions {
        speed_kmh,
        time_step_s: 5e-5,
        revolutions: 25, // 98 m, 2.9 s
        record_every: 10,
        settle_time_s: 0.5,
        channels: vec!["lateral_force_1l".into()],
        ..PassOptions::default()
    };
    let len = required_track_length_m(&vehicle, &tp, &opts).unwrap();
    let track = Box::new(ModalTrack::new(&tp, len).unwrap());
    let geom = Box::new(s1002_chn60(&tp));
    // the front wheelset (x = +5.9 m from the vehicle centre) reaches the bump 2 m after
    // the settling ends
    let x_front = opts.start_x_m + speed_kmh / 3.6 * opts.settle_time_s + 5.9;
    let bump = Bump {
        x0_m: x_front + 2.0,
        length_m: 3.0,
        amplitude_m: 5e-3,
    };
    let mut sys =
        CoupledSystem::new(Flexibility::II, vehicle, track, geom, Box::new(bump), opts).unwrap();
    let mut rec = ChannelRecorder::default();
    sys.run_pass(&[], &mut rec).unwrap();
    let t = rec.time_s.clone();
    let f = rec.column(0);
    let kick = deviation(&t, &f, 0.0, 0.5);
    let late = deviation(&t, &f, 1.8, 2.4);
    println!("lateral force deviation: {kick:.0} N in 0..0.5 s, {late:.1} N in 1.8..2.4 s");
    // The kick must be felt (a bump that did nothing would make the test vacuous): measured
    // 6.8e3 N (3.7e4 N before the alignment slope was removed from the lateral creepage);
    // 2 kN is well below that and far above the smooth-track noise (≈ 40 N).
    assert!(kick > 2e3, "kick too weak: {kick} N");
    // Measured: 36 N in 1.8..2.4 s, ratio 5e-3 (the disturbance decays within ~1 s, ~30 m;
    // what is left is the smooth track's sleeper-passing noise). A hunting vehicle keeps a
    // limit cycle of the kick's order (ratio ≥ 0.5); 0.05 is 10× above the measured ratio
    // and 10× below any sustained oscillation.
    assert!(
        late < 0.05 * kick,
        "lateral oscillation not decaying at {speed_kmh} km/h: {late} N vs kick {kick} N"
    );
}

#[test]
fn turned_straight_track_gives_no_lateral_creepage() {
    let speed_kmh = 70.0;
    let slope = 2e-3;
    let tp = TrackParams {
        irregularity_class: 0,
        ..TrackParams::default()
    };
    let vehicle =
        VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap();
    let opts = PassOptions {
        speed_kmh,
        time_step_s: 5e-5,
        revolutions: 20, // 78.5 m, 4.0 s
        record_every: 10,
        settle_time_s: 0.5,
        channels: vec!["creepage_y_1l".into(), "creepage_y_4r".into()],
        ..PassOptions::default()
    };
    let len = required_track_length_m(&vehicle, &tp, &opts).unwrap();
    let track = Box::new(ModalTrack::new(&tp, len).unwrap());
    let x_front = opts.start_x_m + speed_kmh / 3.6 * opts.settle_time_s + 5.9;
    let ramp = Ramp {
        x0_m: x_front + 2.0,
        length_m: 10.0,
        slope,
    };
    let mut sys = CoupledSystem::new(
        Flexibility::II,
        vehicle,
        track,
        Box::new(s1002_chn60(&tp)),
        Box::new(ramp),
        opts,
    )
    .unwrap();
    let mut rec = ChannelRecorder::default();
    sys.run_pass(&[], &mut rec).unwrap();
    let t = &rec.time_s;
    let t_end = t[t.len() - 1];
    for (j, name) in ["1l", "4r"].iter().enumerate() {
        let c = rec.column(j);
        let tail: Vec<f64> = t
            .iter()
            .zip(&c)
            .filter(|(ti, _)| **ti > t_end - 1.0)
            .map(|(_, ci)| *ci)
            .collect();
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        println!("wheel {name}: mean lateral creepage over the last 1 s {mean:.3e}");
        // Following the turned track is pure rolling: the creepage returns to the straight
        // track's. Measured: 1.2e-6 (1l) and 7.0e-7 (4r), the straight track's own residual
        // from the cant and the geometry at rest. The same scenario before the fix (rail
        // direction entering the creepage as −y'), run through `polywear simulate` with the
        // ramp as an irregularity file: −2.3e-4 at wheel 1l with a sustained 3.7 kN change of
        // its lateral force. 2e-5 (1 % of the slope) is 17× above the measured residual and
        // 12× below the old error.
        assert!(
            mean.abs() < 0.01 * slope,
            "wheel {name}: lateral creepage {mean:e} on a turned straight track (slope {slope})"
        );
    }
}
