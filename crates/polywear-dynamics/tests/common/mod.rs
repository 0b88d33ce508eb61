//! Shared set-up of the dynamics integration tests.

use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
use polywear_contact::profile::Profile;
use polywear_dynamics::coupled::ProfileContact;
use polywear_track::TrackParams;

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
