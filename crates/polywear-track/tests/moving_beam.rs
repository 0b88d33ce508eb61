//! The moving beam (`TrackModel::shift_beam`, `polywear_track::window`): the track's state
//! carried over to a beam moved on by whole sleeper spacings.

use polywear_common::Side;
use polywear_track::modal::ModalTrack;
use polywear_track::{RailLoad, TrackModel, TrackParams};

/// Vertical, lateral and roll loads of a wheelset on both rails at `x`.
fn wheelset_loads(x: f64) -> Vec<RailLoad> {
    Side::BOTH
        .iter()
        .enumerate()
        .map(|(i, &s)| RailLoad {
            wheel: i,
            side: s,
            x_m: x,
            force_n: [2.0e3, -8.0e3 * s.sign(), -110.0e3 - 10.0e3 * i as f64],
            moment_x_nm: 300.0 * s.sign(),
        })
        .collect()
}

fn static_state(track: &mut ModalTrack, loads: &[RailLoad]) -> Vec<f64> {
    let n = track.n_dof();
    let (mut d, mut v) = (vec![0.0; n], vec![0.0; n]);
    track.initial_state(loads, &mut d, &mut v).unwrap();
    d
}

/// The static state under two wheelsets at 36 and 38.8 m (vertical, lateral, longitudinal
/// loads and roll moments on both rails), moved on by 10 spacings (6 m), against the static
/// state under the same wheelsets at 30 and 32.8 m, along the beam (rail deflection, lateral
/// displacement, roll and longitudinal displacement at 0.5 m steps, both rails).
///
/// What limits the agreement is the modal truncation, not the projection: the point loads'
/// static field, truncated at the cut-off, rings along the whole beam at the top modes'
/// wavelength (its last ten modal coefficients are 2–4e-3 of the largest; 25 m from the
/// loads, where the exact field is e^{−β·25} ≈ 0, the rail still shows 3.2e-7 m). Moving
/// the beam drops the ringing on the dropped stretch and re-expands the rest, so the moved
/// state differs from the moved loads' solution in the top modes (in an equilibrium residual,
/// which weights them by ω², it shows as 2e-2, against 2e-12 for the solver's own solution).
/// As a field the difference is 8.6e-8 m, 8.7e-5 of the largest deflection and below the
/// truncation's own ringing. Asserted: below that ringing (measured here, 3.2e-7 m) and
/// below 2e-4 of the largest deflection; the sleepers and ballast blocks within 1e-3 of
/// their largest value.
#[test]
fn a_moved_static_state_is_the_static_state_of_the_moved_loads() {
    let p = TrackParams::default();
    let mut track = ModalTrack::new(&p, 72.0).unwrap();
    let s = track.spacing_m();
    let loads_at = |x0: f64| {
        let mut l = wheelset_loads(x0);
        l.extend(wheelset_loads(x0 + 2.8));
        l
    };
    let mut moved = static_state(&mut track, &loads_at(36.0));
    let mut zero_v = vec![0.0; moved.len()];
    let shifted = track
        .shift_beam(10.0 * s + 0.3, &mut [&mut moved[..], &mut zero_v[..]])
        .expect("a modal beam moves");
    assert!((shifted - 10.0 * s).abs() < 1e-12, "moved {shifted} m");
    assert!(zero_v.iter().all(|v| *v == 0.0));
    let want = static_state(&mut track, &loads_at(36.0 - shifted));
    let zero = vec![0.0; want.len()];
    let field = |state: &[f64], side: Side, x: f64| {
        let p = track.rail_point(state, &zero, 0, side, x);
        [p.z_m, p.y_m, p.roll_rad, p.x_m]
    };
    let (mut worst, mut scale, mut ringing) = (0.0_f64, 0.0_f64, 0.0_f64);
    for x in (0..=120).map(|i| 6.0 + 0.5 * i as f64) {
        for side in Side::BOTH {
            let (a, b) = (field(&moved, side, x), field(&want, side, x));
            for (u, w) in a.iter().zip(&b) {
                worst = worst.max((u - w).abs());
                scale = scale.max(w.abs());
                if x >= 56.0 {
                    ringing = ringing.max(w.abs());
                }
            }
        }
    }
    println!(
        "moved against solved: worst {worst:.3e} of {scale:.3e}; truncation ringing {ringing:.3e}"
    );
    assert!(
        worst < ringing,
        "worst {worst:e} against the ringing {ringing:e}"
    );
    assert!(worst < 2e-4 * scale, "worst {worst:e} of {scale:e}");
    // the sleepers and ballast blocks (vertical, roll, lateral; both rails' blocks): block i
    // takes block i + 10. Measured 0.7–4.4e-4 of the largest value (the same truncation
    // ringing, through the pads); a carry-over one sleeper off would give 0.37 of it
    let lay = track.layout();
    for (name, r) in [
        ("sleeper_z", lay.sleeper_z.clone()),
        ("sleeper_roll", lay.sleeper_roll.clone()),
        ("sleeper_y", lay.sleeper_y.clone()),
        ("ballast left", lay.ballast[0].clone()),
        ("ballast right", lay.ballast[1].clone()),
    ] {
        let big = want[r.clone()].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let off = moved[r.clone()]
            .iter()
            .zip(&want[r])
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        println!("{name}: worst {off:.3e} of {big:.3e}");
        assert!(big > 0.0, "{name} carries the load");
        assert!(off < 1e-3 * big, "{name}: {off:e} of {big:e}");
    }
}

/// Shifts that are no whole spacing, or the whole beam, leave the state alone.
#[test]
fn a_shift_of_no_spacing_or_the_whole_beam_does_nothing() {
    let p = TrackParams::default();
    let mut track = ModalTrack::new(&p, 36.0).unwrap();
    let mut d = static_state(&mut track, &wheelset_loads(18.0));
    let keep = d.clone();
    for m in [0.0, 0.59, -3.0, f64::NAN, 36.0, 40.0] {
        assert!(
            track.shift_beam(m, &mut [&mut d[..]]).is_none(),
            "shift {m}"
        );
        assert_eq!(d, keep);
    }
}
