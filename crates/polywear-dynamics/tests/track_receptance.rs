//! The mechanism behind the one seed figure polywear does not reproduce (Fig. 8, the
//! vertical wheel/rail force in 80–130 Hz, which the seed finds stronger on the flexible
//! rails than on the lumped track): the vertical point receptance of the two track models
//! under one wheel. A harmonic vertical force on the rail (each track alone, Zhai's
//! integrator, steady state after 0.4 s) gives |z/F| at the load point. If the lumped
//! track's receptance in the band is the lower (a stiffer support under the same roughness
//! gives the larger force), the ignored test in `seed_figures.rs` fails for that reason.
//! What decides the force is the complex receptance in series with the wheel's mass and
//! the contact spring, so that is what is compared.

use polywear_common::Side;
use polywear_dynamics::zhai::{SecondOrderSystem, ZhaiIntegrator};
use polywear_dynamics::StepError;
use polywear_track::{lumped::LumpedTrack, modal::ModalTrack, RailLoad, TrackModel, TrackParams};

struct Driven<'a> {
    track: &'a mut dyn TrackModel,
    x_m: f64,
    omega: f64,
    loads: Vec<RailLoad>,
}

impl SecondOrderSystem for Driven<'_> {
    fn n_dof(&self) -> usize {
        self.track.n_dof()
    }
    fn accelerations(
        &mut self,
        t: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), StepError> {
        self.loads.clear();
        self.loads.push(RailLoad::vertical(
            0,
            Side::Left,
            self.x_m,
            1e3 * (self.omega * t).sin(),
        ));
        self.track.accelerations(x, v, &self.loads, a);
        Ok(())
    }
}

/// Complex receptance z/F (m/N) of the rail at the load point at `f_hz`: with
/// F = F₀ sin ωt and z = F₀ (α_re sin ωt + α_im cos ωt) in the steady state (Fourier
/// coefficients over whole periods after 0.4 s).
fn receptance(track: &mut dyn TrackModel, x_m: f64, f_hz: f64) -> (f64, f64) {
    let dt = 2.5e-5;
    let n = track.n_dof();
    let omega = 2.0 * std::f64::consts::PI * f_hz;
    let mut sys = Driven {
        track,
        x_m,
        omega,
        loads: Vec::with_capacity(1),
    };
    let mut it = ZhaiIntegrator::new(n, dt).unwrap();
    it.initialise(&mut sys, 0.0, &vec![0.0; n], &vec![0.0; n])
        .unwrap();
    let period = 1.0 / f_hz;
    let t0 = (0.4 / period).ceil() * period;
    let t1 = t0 + (0.2 / period).ceil() * period;
    let (mut a, mut b, mut m) = (0.0, 0.0, 0usize);
    while it.time_s() < t1 {
        it.step(&mut sys).unwrap();
        let t = it.time_s();
        if t > t0 && t <= t1 {
            let z = sys.track.rail_point(it.x(), it.v(), 0, Side::Left, x_m).z_m;
            a += z * (omega * t).sin();
            b += z * (omega * t).cos();
            m += 1;
        }
    }
    // the load is +z on the rail: z/F with both positive up
    (2.0 * a / m as f64 / 1e3, 2.0 * b / m as f64 / 1e3)
}

/// Force per unit roughness |F/r| = 1/|α_rail + α_contact + α_wheel| of an unsprung mass on
/// a linearised Hertz spring on the rail (receptances in the direction of the force:
/// α_wheel = −1/(m ω²)).
fn force_per_roughness(rail: (f64, f64), unsprung_kg: f64, contact_n_per_m: f64, f_hz: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let re = rail.0 + 1.0 / contact_n_per_m - 1.0 / (unsprung_kg * w * w);
    1.0 / re.hypot(rail.1)
}

/// Measured (default track, vertical, one rail, modal rail to 2 kHz on a 36 m beam, load
/// midway between sleepers; the lumped track of the same parameters), with the seed's
/// unsprung mass per wheel (2025 kg, `polywear modes`) on the Hertz spring at 120 kN
/// (1.8e9 N/m): the force per unit roughness over 80–130 Hz is on average 1.45× larger on
/// the lumped track (2.2× at 110 Hz: 5.5e8 against 2.5e8 N/m). The lumped track's real
/// receptance crosses zero near 105 Hz (above its 60 Hz rail/sleeper resonance), so little
/// compliance is left in series with the wheel's mass line and the contact spring there: a
/// wheel–track resonance in the band. The continuous rail's point receptance there is
/// 3–4e-9 m/N real and as much damped. That is the mechanism of Model-I's larger 80–130 Hz
/// force (I 20.1 kN against III 12.8 kN, 1.57×, the same flexible wheelset;
/// `seed_figures.rs`). Asserted: lumped > 1.2 × modal in the band mean. Not a tuning
/// target: both tracks keep their parameters.md values.
#[test]
fn lumped_track_gives_the_larger_force_per_roughness_in_80_to_130_hz() {
    let tp = TrackParams {
        irregularity_class: 0,
        vertical_only: true,
        n_rails: 1,
        ..TrackParams::default()
    };
    let mut modal = ModalTrack::new(&tp, 36.0).unwrap();
    let mut lumped = LumpedTrack::new(&tp, &[Side::Left]).unwrap();
    let x = 18.3; // mid-span (sleepers at multiples of 0.6 m)
    let (m_u, k_c) = (2025.0, 1.8e9);
    let mut sum = [0.0; 2];
    for f in [40.0, 60.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 200.0] {
        let rm = receptance(&mut modal, x, f);
        let rl = receptance(&mut lumped, x, f);
        let (fm, fl) = (
            force_per_roughness(rm, m_u, k_c, f),
            force_per_roughness(rl, m_u, k_c, f),
        );
        println!(
            "{f:5.0} Hz: rail receptance modal {:.2e}{:+.2e}i, lumped {:.2e}{:+.2e}i m/N; force per roughness modal {:.3e}, lumped {:.3e} N/m",
            rm.0, rm.1, rl.0, rl.1, fm, fl
        );
        if (80.0..=130.0).contains(&f) {
            sum[0] += fm;
            sum[1] += fl;
        }
    }
    println!(
        "80-130 Hz mean force per roughness lumped / modal: {:.2}",
        sum[1] / sum[0]
    );
    assert!(
        sum[1] > 1.2 * sum[0],
        "lumped {:.3e} vs modal {:.3e}",
        sum[1],
        sum[0]
    );
}
