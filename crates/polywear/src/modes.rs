//! Natural frequencies for `polywear modes`: the free wheelset and the track, plus the P2
//! resonance of the unsprung mass on the track.

use crate::run::RunError;
use crate::scenario::Scenario;
use polywear_track::winkler::{series_stiffness, WinklerBeam};
use polywear_track::TrackModel;
use serde::Serialize;

/// One wheelset mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WheelsetMode {
    /// 1-based index.
    pub index: usize,
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Name from the mode shape.
    pub name: String,
}

/// The track's characteristic frequencies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackFrequencies {
    /// Euler-beam pinned-pinned frequency (π/(2 s²))√(EI/m), Hz.
    pub pinned_pinned_hz: f64,
    /// Pinned-pinned frequency of the modal model (mode with nodes on the sleepers), Hz.
    pub pinned_pinned_model_hz: Option<f64>,
    /// Rail on pads with the sleepers held, Hz.
    pub rail_on_pad_hz: f64,
    /// Full-track resonance (rail, sleeper, ballast in phase), Hz.
    pub full_track_hz: f64,
    /// P2 resonance (Jenkins et al. 1974): (1/2π)√(K_t/(M_u + M_t)), Hz — the unsprung mass
    /// per wheel `M_u` on the track's static stiffness under a wheel `K_t` (Winkler beam of
    /// the same supports) with the Rayleigh-equivalent track mass `M_t` of the static
    /// deflection shape (rail plus sleepers over 3/(2β)).
    pub p2_hz: f64,
    /// Static stiffness under one wheel, N/m (Winkler estimate).
    pub static_stiffness_n_per_m: f64,
    /// Unsprung mass per wheel used for P2, kg (half wheelset + half the axle-hung motor
    /// share per wheel).
    pub unsprung_mass_kg: f64,
    /// Equivalent track mass used for P2, kg.
    pub track_mass_kg: f64,
    /// Which track these are: `"modal"` (Model-II/III: the modal track's frequencies, P2 on
    /// the Winkler estimate) or `"lumped"` (Model-I: the lumped track's chain under one
    /// wheel, P2 its lowest mode with the unsprung mass on the rail mass).
    pub track_model: String,
    /// The lumped track's three vertical modes with the unsprung mass on its rail mass
    /// (unsprung + rail, sleeper, ballast block), Hz (Model-I only; empty for the modal
    /// track). The second, the wheel and rail on the pads against the sleeper, is the lumped
    /// track's own wheel/track resonance (about 110 Hz by default), which a continuous rail
    /// on many sleepers does not have.
    pub wheel_on_track_hz: Vec<f64>,
}

/// The `[wheelset]` section with a relative `modes_file` resolved against `base_dir`.
pub fn resolved_wheelset(
    sc: &Scenario,
    base_dir: &std::path::Path,
) -> polywear_vehicle::params::WheelsetParams {
    let mut ws = sc.wheelset.clone();
    if let Some(p) = &ws.modes_file {
        let path = std::path::Path::new(p);
        if !path.is_absolute() && base_dir.join(path).is_file() {
            ws.modes_file = Some(base_dir.join(path).to_string_lossy().to_string());
        }
    }
    ws
}

/// Everything `polywear modes` prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModesReport {
    /// The free wheelset's flexible modes up to the scenario's cut-off.
    pub wheelset: Vec<WheelsetMode>,
    /// The track.
    pub track: TrackFrequencies,
}

/// Compute the modes of a scenario's wheelset and track.
pub fn modes(sc: &Scenario) -> Result<ModesReport, RunError> {
    modes_in(sc, std::path::Path::new("."))
}

/// [`modes`] with a relative `wheelset.modes_file` resolved against `base_dir` (the
/// scenario file's folder).
pub fn modes_in(sc: &Scenario, base_dir: &std::path::Path) -> Result<ModesReport, RunError> {
    let ws = resolved_wheelset(sc, base_dir);
    let listing = polywear_vehicle::mode_listing(&ws)
        .map_err(|e| RunError::Input(format!("wheelset: {e}")))?;
    let wheelset = listing
        .into_iter()
        .map(|m| WheelsetMode {
            index: m.index,
            frequency_hz: m.frequency_hz,
            name: m.name,
        })
        .collect();
    let t = &sc.track;
    let length = (200.0 * t.sleeper_spacing_m).max(60.0);
    let track = polywear_track::modal::ModalTrack::new(t, length)
        .map_err(|e| RunError::Input(format!("track: {e}")))?;
    let f = track.characteristic_frequencies();
    let rail = t.rail_properties();
    let ei = rail.young_modulus_pa * rail.vertical_inertia_m4;
    let support = series_stiffness(&[
        t.pad_vertical_stiffness_n_per_m,
        t.ballast_stiffness_n_per_m,
        t.subgrade_stiffness_n_per_m,
    ]);
    let w = WinklerBeam::smeared(ei, support, t.sleeper_spacing_m);
    let k_t = w.point_stiffness_n_per_m();
    let beta = w.beta_per_m();
    // Rayleigh mass of the shape e^{-βx}(cos βx + sin βx): ∫w²dx / w0² = 3/(2β).
    let mass_per_m = rail.mass_kg_per_m + 0.5 * t.sleeper_mass_kg / t.sleeper_spacing_m;
    let m_t = mass_per_m * 3.0 / (2.0 * beta);
    let v = &sc.vehicle;
    let m_u = 0.5 * v.wheelset.mass_kg + 0.25 * v.motor.mass_kg;
    let p2 = (k_t / (m_u + m_t)).sqrt() / (2.0 * std::f64::consts::PI);
    let mut track = TrackFrequencies {
        pinned_pinned_hz: f.pinned_pinned_hz,
        pinned_pinned_model_hz: f.pinned_pinned_model_hz,
        rail_on_pad_hz: f.rail_on_pad_hz,
        full_track_hz: f.full_track_hz,
        p2_hz: p2,
        static_stiffness_n_per_m: k_t,
        unsprung_mass_kg: m_u,
        track_mass_kg: m_t,
        track_model: "modal".into(),
        wheel_on_track_hz: Vec::new(),
    };
    if sc.model.flexibility == crate::scenario::Flexibility::I {
        // Model-I runs on the lumped track: its chain under one wheel, with the unsprung
        // mass on the rail mass
        let lt = polywear_track::lumped::LumpedTrack::new(t, &[polywear_common::Side::Left])
            .map_err(|e| RunError::Input(format!("track: {e}")))?;
        let lf = lt.characteristic_frequencies();
        let e = lt.equivalent();
        let with_wheel = polywear_track::winkler::chain_frequencies_hz(
            [m_u + e.rail_mass_kg, e.sleeper_mass_kg, e.ballast_mass_kg],
            [
                e.pad_stiffness_n_per_m,
                e.ballast_stiffness_n_per_m,
                e.subgrade_stiffness_n_per_m,
            ],
        );
        track.pinned_pinned_model_hz = None;
        // the lumped rail mass on its pads, the sleeper held
        track.rail_on_pad_hz =
            (e.pad_stiffness_n_per_m / e.rail_mass_kg).sqrt() / (2.0 * std::f64::consts::PI);
        track.full_track_hz = lf.full_track_hz;
        track.p2_hz = with_wheel[0];
        track.static_stiffness_n_per_m = e.static_stiffness_n_per_m;
        track.track_mass_kg = e.rail_mass_kg;
        track.track_model = "lumped".into();
        track.wheel_on_track_hz = with_wheel.to_vec();
    }
    Ok(ModesReport { wheelset, track })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Default scenario: the built-in wheelset has its first bending mode at the seed's
    /// 81.0 Hz (the FE model is calibrated there; 3 % as the issue allows) and P2 lands in
    /// the 30–45 Hz band that parameters.md §9 estimates for heavy-haul unsprung masses.
    #[test]
    fn default_modes_are_where_the_seed_and_the_estimates_put_them() {
        let r = modes(&Scenario::default()).unwrap();
        assert!(
            r.wheelset
                .iter()
                .any(|m| (m.frequency_hz - 81.0).abs() < 0.03 * 81.0),
            "{:?}",
            r.wheelset
        );
        assert!(
            r.track.p2_hz > 25.0 && r.track.p2_hz < 50.0,
            "{:?}",
            r.track
        );
        // Euler pinned-pinned of CHN75 at 0.6 m: 1538 Hz (parameters.md §9), within 1 %.
        assert!(
            (r.track.pinned_pinned_hz - 1538.0).abs() < 15.0,
            "{:?}",
            r.track
        );
    }

    /// Model-I reports its lumped track: the unsprung mass on the lumped chain (rail,
    /// sleeper, ballast block under one wheel). Its lowest mode is the lumped track's P2 and
    /// must be the modal track's Winkler P2 within 5 %: the lumped track takes the modal
    /// track's static stiffness under a wheel (1.232e8 against the Winkler 1.151e8 N/m,
    /// 7 % stiffer, and a lighter track mass, together +2.6 %: 35.1 against 34.2 Hz). Its
    /// second, the wheel and rail on the pads against the sleeper (109.7 Hz), lies in
    /// 80–130 Hz: the resonance behind Model-I's larger vertical force there (seed Figure 8,
    /// seed-figures.md). Each frequency is checked as a root of det(K − ω²M) of the chain
    /// built here from the equivalent parameters (relative to the product of the diagonal).
    #[test]
    fn model_i_reports_the_lumped_track_with_the_wheel_on_it() {
        let modal = modes(&Scenario::default()).unwrap().track;
        let mut sc = Scenario::default();
        sc.model.flexibility = crate::scenario::Flexibility::I;
        let lumped = modes(&sc).unwrap().track;
        assert_eq!(modal.track_model, "modal");
        assert!(modal.wheel_on_track_hz.is_empty());
        assert_eq!(lumped.track_model, "lumped");
        let f = &lumped.wheel_on_track_hz;
        assert_eq!(f.len(), 3);
        assert!(f[0] < f[1] && f[1] < f[2], "{f:?}");
        assert_eq!(lumped.p2_hz, f[0]);
        let rel = (lumped.p2_hz - modal.p2_hz).abs() / modal.p2_hz;
        assert!(
            rel < 0.05,
            "lumped P2 {} against {}",
            lumped.p2_hz,
            modal.p2_hz
        );
        assert!(f[1] > 80.0 && f[1] < 130.0, "{f:?}");
        let e =
            *polywear_track::lumped::LumpedTrack::new(&sc.track, &[polywear_common::Side::Left])
                .unwrap()
                .equivalent();
        let m = [
            lumped.unsprung_mass_kg + e.rail_mass_kg,
            e.sleeper_mass_kg,
            e.ballast_mass_kg,
        ];
        let k = [
            e.pad_stiffness_n_per_m,
            e.ballast_stiffness_n_per_m,
            e.subgrade_stiffness_n_per_m,
        ];
        for &fi in f {
            let w2 = (2.0 * std::f64::consts::PI * fi).powi(2);
            let a = [
                k[0] - w2 * m[0],
                k[0] + k[1] - w2 * m[1],
                k[1] + k[2] - w2 * m[2],
            ];
            // tridiagonal determinant with off-diagonals −k0, −k1
            let det = a[0] * (a[1] * a[2] - k[1] * k[1]) - k[0] * k[0] * a[2];
            let scale = (k[0] + k[1]) * (k[0] + k[1] + k[2]) * (k[0] + k[1] + k[2]);
            assert!(
                det.abs() < 1e-9 * scale,
                "{fi} Hz: det {det:e} of {scale:e}"
            );
        }
    }
}
