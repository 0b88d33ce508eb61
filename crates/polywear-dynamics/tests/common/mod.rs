//! Shared set-up of the dynamics integration tests.

use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
use polywear_contact::profile::Profile;
use polywear_dynamics::coupled::{
    required_track_length_m, CoupledSystem, Flexibility, HarmonicWheel, PassOptions,
    ProfileContact, SmoothTrack,
};
use polywear_track::{modal::ModalTrack, TrackParams};
use polywear_vehicle::{LocomotiveParams, VehicleModel, WheelsetParams};

/// The scenario's default contact geometry: S1002 on a 1.25 m wheel against CHN60, with the
/// gauge and rail cant of `tp`.
pub fn s1002_chn60(tp: &TrackParams) -> ProfileContact {
    let table = ContactGeometryTable::build(
        &Profile::builtin("S1002-D1250").unwrap(),
        &Profile::builtin("CHN60").unwrap(),
        &WheelsetSetup {
            track_gauge_m: tp.gauge_m,
            rail_cant_rad: tp.rail_cant_rad,
            nominal_radius_m: 3.927 / (2.0 * std::f64::consts::PI),
            ..WheelsetSetup::default()
        },
    )
    .unwrap();
    ProfileContact::new(table, 2.06e11, 0.28).unwrap()
}

/// The seed's Figure 5 stand-in on a 3.927 m wheel, as the `paper-polygon-model-*` presets
/// build it: orders 17–24 at `polywear_evolution::PAPER_FIGURE5_LEVELS_DB` (dB re 1 µm rms),
/// amplitude √2·10^(L/20) µm, phase 137.5°·n.
#[allow(dead_code)]
pub fn figure5_wheel() -> HarmonicWheel {
    HarmonicWheel {
        circumference_m: 3.927,
        harmonics: polywear_evolution::PAPER_FIGURE5_LEVELS_DB
            .iter()
            .map(|&(n, l)| {
                (
                    n as u32,
                    std::f64::consts::SQRT_2 * 10f64.powf(l / 20.0) * 1e-6,
                    (n as f64 * 137.507764).rem_euclid(360.0).to_radians(),
                )
            })
            .collect(),
    }
}

/// Model-II (rigid wheelsets, modal rails) of the default locomotive on the smooth track
/// with [`s1002_chn60`], on a beam of `beam_length_m` or, without one, the beam
/// `required_track_length_m` gives for `opts`; returns the system and the beam's length.
#[allow(dead_code)]
pub fn smooth_model_ii(opts: PassOptions, beam_length_m: Option<f64>) -> (CoupledSystem, f64) {
    let v = VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap();
    let tp = TrackParams {
        irregularity_class: 0,
        ..TrackParams::default()
    };
    let length = beam_length_m.unwrap_or_else(|| required_track_length_m(&v, &tp, &opts).unwrap());
    let track = Box::new(ModalTrack::new(&tp, length).unwrap());
    let geom = Box::new(s1002_chn60(&tp));
    let sys =
        CoupledSystem::new(Flexibility::II, v, track, geom, Box::new(SmoothTrack), opts).unwrap();
    (sys, length)
}
