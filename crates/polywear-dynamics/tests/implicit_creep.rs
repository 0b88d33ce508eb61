//! The implicit rail-head creep damping (`PassOptions::implicit_rail_creep`).
//!
//! The creep force acts on the rail head as a damper c = f₂₂/V ≈ 5e5 N s/m on a point whose
//! modal mass with rail modes to kilohertz is a few kg, so an explicit step is unstable
//! above Δt ≈ 2m/c. With the correction the creep force uses the rail's velocity at the end
//! of the step relative to a share of the wheel's (backward Euler in that one term). Checked here: without it (and
//! without the old low-pass filter) the default locomotive on a smooth track locks into a
//! limit cycle at the Nyquist frequency at Δt = 1e-4 s; with it there is none; the
//! correction leaves a steady creep force unchanged (traction); the contacts solved together
//! are stable at low speed; and under a polygon the creepage's fluctuation converges as Δt
//! falls, already at the default step (the wheel's increment in the correction).

mod common;
use polywear_dynamics::coupled::{
    required_track_length_m, ChannelRecorder, CoupledSystem, Flexibility, PassOptions, SmoothTrack,
    WheelSurface,
};
use polywear_track::{modal::ModalTrack, TrackParams};
use polywear_vehicle::{LocomotiveParams, VehicleModel, WheelsetParams};

use common::s1002_chn60;

/// One Model-II pass (rigid wheelsets, modal rails to 2 kHz, smooth track) at 70 km/h:
/// the recorded lateral and longitudinal creepage of wheel 1l.
fn pass(dt: f64, implicit: bool, traction_nm: f64, revolutions: u32) -> (Vec<f64>, Vec<f64>) {
    try_pass(dt, implicit, traction_nm, revolutions).unwrap()
}

/// A harmonic polygon of `order` and amplitude `amplitude_m` on a 1.25 m wheel.
struct Polygon {
    order: f64,
    amplitude_m: f64,
}

impl WheelSurface for Polygon {
    fn radius_deviation_m(&self, s_m: f64) -> f64 {
        let c = std::f64::consts::PI * 1.25;
        self.amplitude_m * (2.0 * std::f64::consts::PI * self.order * s_m / c).cos()
    }
}

/// [`pass`], with the pass's error.
fn try_pass(
    dt: f64,
    implicit: bool,
    traction_nm: f64,
    revolutions: u32,
) -> Result<(Vec<f64>, Vec<f64>), polywear_dynamics::DynamicsError> {
    try_pass_at(70.0, dt, implicit, traction_nm, revolutions)
}

/// [`try_pass`] at `speed_kmh`.
fn try_pass_at(
    speed_kmh: f64,
    dt: f64,
    implicit: bool,
    traction_nm: f64,
    revolutions: u32,
) -> Result<(Vec<f64>, Vec<f64>), polywear_dynamics::DynamicsError> {
    let opts = PassOptions {
        speed_kmh,
        time_step_s: dt,
        revolutions,
        implicit_rail_creep: implicit,
        channels: vec!["creepage_y_1l".into(), "creepage_x_1l".into()],
        ..PassOptions::default()
    };
    let mut sys = model_ii_system(traction_nm, opts);
    let mut rec = ChannelRecorder::default();
    sys.run_pass(&[], &mut rec)?;
    Ok((rec.column(0), rec.column(1)))
}

/// The default locomotive with rigid wheelsets and `traction_nm` per wheelset on the modal
/// track (rails to 2 kHz, smooth), Model-II, with `opts` (0.2 s settling and the rail's
/// velocity unfiltered imposed).
fn model_ii_system(traction_nm: f64, opts: PassOptions) -> CoupledSystem {
    let tp = TrackParams {
        irregularity_class: 0,
        cutoff_frequency_hz: 2000.0,
        ..TrackParams::default()
    };
    let loco = LocomotiveParams {
        traction_torque_nm: [traction_nm; 4],
        ..LocomotiveParams::default()
    };
    let vehicle = VehicleModel::rigid(&loco, &WheelsetParams::default()).unwrap();
    let opts = PassOptions {
        settle_time_s: 0.2,
        rail_lateral_velocity_filter_hz: 0.0,
        ..opts
    };
    let len = required_track_length_m(&vehicle, &tp, &opts).unwrap();
    let track = Box::new(ModalTrack::new(&tp, len).unwrap());
    CoupledSystem::new(
        Flexibility::II,
        vehicle,
        track,
        Box::new(s1002_chn60(&tp)),
        Box::new(SmoothTrack),
        opts,
    )
    .unwrap()
}

/// A Model-II pass at 70 km/h and step `dt` with every wheel carrying [`Polygon`] of order 20
/// (98.9 Hz), 30 µm: the amplitude of two channels (e.g. the lateral creepage of wheels 1l
/// and 1r) at the passing frequency over the pass's second half (least-squares fit of a
/// sinusoid).
fn polygon_channel_amplitudes(dt: f64, channels: [&str; 2]) -> [f64; 2] {
    let speed_kmh = 70.0;
    let opts = PassOptions {
        speed_kmh,
        time_step_s: dt,
        revolutions: 3,
        channels: channels.iter().map(|c| c.to_string()).collect(),
        ..PassOptions::default()
    };
    let mut sys = model_ii_system(0.0, opts);
    let poly = Polygon {
        order: 20.0,
        amplitude_m: 30e-6,
    };
    let surfaces: [&dyn WheelSurface; 1] = [&poly];
    let mut rec = ChannelRecorder::default();
    sys.run_pass(&surfaces, &mut rec).unwrap();
    let f_hz = poly.order * speed_kmh / 3.6 / (std::f64::consts::PI * 1.25);
    [0, 1].map(|c| {
        let x = rec.column(c);
        let n0 = x.len() / 2;
        let tail = &x[n0..];
        let m = mean(tail);
        let w = 2.0 * std::f64::consts::PI * f_hz * dt;
        let (mut sc, mut ss) = (0.0, 0.0);
        for (k, v) in tail.iter().enumerate() {
            let th = w * (n0 + k) as f64;
            sc += (v - m) * th.cos();
            ss += (v - m) * th.sin();
        }
        2.0 * sc.hypot(ss) / tail.len() as f64
    })
}

/// Amplitude of the Nyquist-frequency component (−1)^k of the last `n` samples.
fn nyquist_amplitude(s: &[f64], n: usize) -> f64 {
    let tail = &s[s.len() - n..];
    let sum: f64 = tail
        .iter()
        .enumerate()
        .map(|(k, x)| if k % 2 == 0 { *x } else { -*x })
        .sum();
    (sum / n as f64).abs()
}

fn mean(s: &[f64]) -> f64 {
    s.iter().sum::<f64>() / s.len() as f64
}

/// At Δt = 1e-4 s, explicit: the lateral creepage locks into a limit cycle at the Nyquist
/// frequency (amplitude 8.7e-2 over the last 2000 steps before the pass's own check was
/// added, larger than the creepage itself), which the pass now stops with an error naming
/// the cycle, or, since the rail head's own motion reaches the contact geometry, as a
/// blow-up before the cycle is seen; implicit: none (measured 1.2e-10, 2.7e-11 since session
/// 10, round-off on the smooth track). Asserted: the explicit pass fails with either cause,
/// the implicit one's Nyquist amplitude is below 5e-8, far below the check's 1e-5 floor.
#[test]
fn explicit_rail_creep_is_unstable_at_1e_4_s_and_the_implicit_correction_is_not() {
    let e = try_pass(1e-4, false, 0.0, 2).expect_err("the explicit loop should be unstable");
    // since the rail head's own lateral motion and roll reach the contact geometry (session
    // 10), the unstable loop also moves the contact point and grows to a blow-up (a
    // penetration named with its step) before the Nyquist check's windows see a cycle
    let msg = e.to_string();
    assert!(
        msg.contains("Nyquist") || (msg.contains("blow-up at step") && msg.contains("penetration")),
        "{e}"
    );
    let (implicit, _) = pass(1e-4, true, 0.0, 2);
    let ni = nyquist_amplitude(&implicit, 2000);
    println!("explicit: {e}\nNyquist amplitude of the lateral creepage, implicit: {ni:.2e}");
    assert!(
        ni < 5e-8,
        "the implicit correction left a Nyquist cycle: {ni:e}"
    );
}

/// Under a steady traction torque the longitudinal creepage is set by the torque (F = T/r
/// shared by the wheels); the correction acts only on changes of the rail's velocity, so
/// the mean creepage must not depend on it beyond the step's own error. Compared: at
/// 1e-4 s and at 2.5e-5 s, where the correction is four times smaller (c_a ∝ Δt). Measured:
/// mean ξ of wheel 1l over the second half of the pass −7.9740e-4 and −7.9741e-4, 1.3e-5
/// apart relatively (−7.9465e-4 and −7.9466e-4 before session 7's correction); asserted 1 % (a correction that biased the steady force by its own
/// size, c·Δ with Δ the explicit increment, would move it by the ratio of the two steps).
#[test]
fn steady_traction_creepage_is_not_changed_by_the_correction() {
    let t = 20e3;
    let (_, xa) = pass(1e-4, true, t, 2);
    let (_, xb) = pass(2.5e-5, true, t, 2);
    let (ma, mb) = (mean(&xa[xa.len() / 2..]), mean(&xb[xb.len() / 2..]));
    println!("mean longitudinal creepage under {t} N m: {ma:.4e} (1e-4 s), {mb:.4e} (2.5e-5 s)");
    assert!(
        ma.abs() > 1e-5,
        "the torque should produce a creepage: {ma:e}"
    );
    assert!((ma - mb).abs() < 0.01 * mb.abs(), "{ma:e} vs {mb:e}");
}

/// The contacts on one rail solved together. With the rank-one correction (each contact
/// alone, the rails' cross receptances between the wheels neglected) this pass at 40 km/h
/// and 1e-4 s locked all four wheels on a rail into an in-phase Nyquist cycle (amplitude
/// 2.5e-3 in the lateral creepage; each contact's corrected rail acceleration came out twice
/// its own prediction, the rest from its neighbours' corrections) and stopped with the
/// cycle's error. Coupled: measured 1.1e-10 at 40 km/h and 5e-11 at 20 km/h (round-off on
/// the smooth track); asserted
/// below 5e-8 as above, and the pass must succeed at 20 km/h too (c ∝ 1/V twice as large).
#[test]
fn the_contacts_of_a_rail_solved_together_are_stable_at_low_speed() {
    for v in [40.0, 20.0] {
        let (eta, _) =
            try_pass_at(v, 1e-4, true, 0.0, 1).unwrap_or_else(|e| panic!("{v} km/h: {e}"));
        let n = nyquist_amplitude(&eta, 2000);
        println!("{v} km/h, 1e-4 s: Nyquist amplitude of the lateral creepage {n:.2e}");
        assert!(n < 5e-8, "{v} km/h: Nyquist cycle {n:e}");
    }
}

/// The creepage converges in Δt under a polygon: the lateral creepage's amplitude at the
/// passing frequency of a 20th-order, 30 µm polygon (98.9 Hz at 70 km/h, smooth track,
/// Model-II) at 1e-4 s and at 5e-5 s against 2.5e-5 s. The correction uses the increment of
/// the rail's velocity relative to the wheel's: with the rail's alone (before session 7) a
/// wheel and rail head moving together had their creep force shifted by `c Δu_rail`, an
/// O(Δt) error that the recorded (explicit) creepage, which the wear sees, carried.
/// Measured, amplitude on wheel 1l (1r) at 1e-4 / 5e-5 / 2.5e-5 s: 7.94 / 7.97 / 8.01e-6
/// (6.34 / 6.37 / 6.39e-6), 0.9 % (0.8 %) apart at the default step against 2.5e-5 s (session
/// 8, with the polygon's vertical slip term in the creepage; session 7, without it, at
/// 1e-4 / 5e-5 / 2.5e-5 / 1.25e-5 / 6.25e-6 s: 7.62 / 7.65 / 7.69 / 7.73 / 7.79e-6, 1r
/// 6.55 / 6.58 / 6.60 / 6.64 / 6.68e-6). The share θ = k/(1 + k) of the wheel's increment falls
/// with the step (k ∝ Δt; 0.96 at 1e-4 s, 0.6 at 6.25e-6 s), so in session 7 the finest steps
/// crept up toward the θ = 1 scheme's 8.0e-6 (6.85e-6), flat from 1e-4 to 2.5e-5 s: at the
/// default step this measure was about 5 % low (not re-measured with the vertical slip term). The former correction (the rail's increment
/// alone, θ = 0) gave 8.38 / 5.10 / 5.91 / 6.86 / 7.42e-6 (1r: 9.89 / 5.81 / 5.55 / 6.04 /
/// 6.42e-6): the same limit, approached at first order from 42 % (78 %) off at 1e-4 s.
/// Asserted within 10 % at 1e-4 s and 5 % at 5e-5 s (the former correction fails both).
#[test]
fn polygon_creepage_converges_with_the_time_step() {
    assert_polygon_channels_converge(["creepage_y_1l", "creepage_y_1r"], "lateral creepage");
}

/// The polygon's passing-frequency amplitude of `channels` (wheels 1l, 1r) at 1e-4 s within
/// 10 % and at 5e-5 s within 5 % of its value at 2.5e-5 s.
fn assert_polygon_channels_converge(channels: [&str; 2], what: &str) {
    let r = polygon_channel_amplitudes(2.5e-5, channels);
    for (dt, tol) in [(1e-4, 0.10), (5e-5, 0.05)] {
        let a = polygon_channel_amplitudes(dt, channels);
        for k in 0..2 {
            let e = (a[k] / r[k] - 1.0).abs();
            println!(
                "wheel 1{}: {what} at 98.9 Hz {:.3e} at {dt:e} s, {:.3e} at 2.5e-5 s ({:.1} %)",
                ["l", "r"][k],
                a[k],
                r[k],
                100.0 * e
            );
            assert!(
                r[k] > 1e-7,
                "the polygon should move the {what}: {:e}",
                r[k]
            );
            assert!(e < tol, "wheel {k}: {:e} vs {:e}", a[k], r[k]);
        }
    }
}

/// The longitudinal creepage under the same polygon converges too. Along x the modal rail's
/// point mass is heavier (the rod family: k ≈ 1.9, θ ≈ 0.65 at 1e-4 s), and the polygon
/// drives the longitudinal slip kinematically: the rolling radius under the contact changes
/// by `V Δt dΔr/ds` over a step, `−ω Δr_c` in the slip velocity. The correction's wheel
/// increment includes that term since session 8; without it (the wheel's dynamic increment
/// alone) the recorded creepage on wheel 1l was 8.91e-6 at 1e-4 s against 7.56e-6 at
/// 2.5e-5 s, 17.9 % off. Measured, amplitude on wheel 1l (1r) at 1e-4 / 5e-5 / 2.5e-5 s:
/// 7.27 / 7.33 / 7.36e-6 (7.09 / 7.16 / 7.19e-6), 1.3 % (1.4 %) apart at the default step.
/// Asserted as the lateral one: 10 % at 1e-4 s, 5 % at 5e-5 s.
#[test]
fn polygon_longitudinal_creepage_converges_with_the_time_step() {
    assert_polygon_channels_converge(["creepage_x_1l", "creepage_x_1r"], "longitudinal creepage");
}
