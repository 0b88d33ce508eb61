//! The vertical validation benchmark (issue 8): a quarter vehicle on one modal rail.
//!
//! Quarter vehicle: sprung mass `M_c` on the primary spring–damper (k₁, c₁) over the unsprung
//! mass `M_w` (the wheel); z up, gravity −z. Rail: the vertical modal beam on discrete
//! pad/sleeper/ballast/subgrade supports ([`VerticalTrackValues`]). Contact: Hertz
//! `N = K_H δ^{3/2}` for δ > 0, zero otherwise (no tension), with the compression
//!
//! `δ = z_rail(x_w) − z_w + Δr(s)`          (seed Eq. 4 with a rigid wheel)
//!
//! where Δr(s) is the wheel radius deviation at the circumferential contact coordinate
//! `s`: a rounded flat `Δr = −(d/2)(1 − cos 2πs/L)` for 0 ≤ s ≤ L (Zhai's form,
//! parameters.md §9). The wheel starts in static equilibrium (the static problem of the
//! discrete track under the whole static load is solved exactly), runs at constant speed and
//! the equations are integrated with [`crate::zhai::ZhaiIntegrator`].

use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, StepError};
use crate::modal_rail::{ModalRail, RailTrackValues};
use crate::zhai::{check_time_step, SecondOrderSystem, ZhaiIntegrator};
use polywear_common::{check_non_negative, check_positive, check_range, ParamError, Side};
use polywear_track::modal::ModalTrack;
use polywear_track::{RailLoad, TrackModel, TrackParams};

/// The quarter vehicle (`vehicle.kind = "quarter"`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct QuarterVehicleParams {
    /// Unsprung (wheel) mass, kg (> 0). Default 1400 (issue 8).
    pub unsprung_mass_kg: f64,
    /// Sprung mass carried by the wheel, kg (> 0). Default 11 097.45 (issue 8).
    pub sprung_mass_kg: f64,
    /// Primary suspension stiffness, N/m (> 0). Default 1.4e6 (issue 8).
    pub primary_stiffness_n_per_m: f64,
    /// Primary suspension damping, N s/m (≥ 0). Default 3.0e4 (issue 8).
    pub primary_damping_ns_per_m: f64,
    /// Gravity, m/s² (> 0). Default 9.81.
    pub gravity_m_s2: f64,
}

impl Default for QuarterVehicleParams {
    fn default() -> Self {
        QuarterVehicleParams {
            unsprung_mass_kg: 1400.0,
            sprung_mass_kg: 11_097.45,
            primary_stiffness_n_per_m: 1.4e6,
            primary_damping_ns_per_m: 3.0e4,
            gravity_m_s2: 9.81,
        }
    }
}

/// Track values of the vertical benchmark (one rail, per rail seat).
/// Defaults: issue 8 (Zhai's 60 kg/m ballasted track, TTB-2D values, parameters.md §2.2).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct VerticalTrackValues {
    /// Rail Young's modulus, Pa (> 0). Default 2.059e11.
    pub rail_young_modulus_pa: f64,
    /// Rail second moment of area (vertical bending), m⁴ (> 0). Default 3.217e-5.
    pub rail_vertical_inertia_m4: f64,
    /// Rail mass per metre, kg/m (> 0). Default 60.64.
    pub rail_mass_kg_per_m: f64,
    /// Modal damping ratio of the rail modes (0 ..= 0.5). Default 0 (issue 8: no rail damping).
    pub rail_damping_ratio: f64,
    /// Length of the simply supported modal rail, m (a whole number ≥ 2 of sleeper
    /// spacings). Default 71.4.
    pub track_length_m: f64,
    /// Sleeper spacing, m (0.3 ..= 1.2). Default 0.6 (sleepers at x = 0, 0.6, ..., 71.4 m).
    pub sleeper_spacing_m: f64,
    /// Pad stiffness per rail seat, N/m (> 0). Default 6.5e7.
    pub pad_vertical_stiffness_n_per_m: f64,
    /// Pad damping per rail seat, N s/m (≥ 0). Default 7.5e4.
    pub pad_vertical_damping_ns_per_m: f64,
    /// Sleeper mass per rail seat (half sleeper), kg (> 0). Default 125.5.
    pub sleeper_mass_per_rail_seat_kg: f64,
    /// Ballast stiffness per rail seat, N/m (> 0). Default 1.3775e8.
    pub ballast_stiffness_n_per_m: f64,
    /// Ballast damping per rail seat, N s/m (≥ 0). Default 5.88e4.
    pub ballast_damping_ns_per_m: f64,
    /// Ballast mass per rail seat, kg (> 0). Default 531.4.
    pub ballast_mass_kg: f64,
    /// Subgrade stiffness per rail seat, N/m (> 0). Default 7.75e7.
    pub subgrade_stiffness_n_per_m: f64,
    /// Subgrade damping per rail seat, N s/m (≥ 0). Default 3.115e4.
    pub subgrade_damping_ns_per_m: f64,
    /// Highest rail bending mode kept, Hz (100 ..= 20000). Default 2500: covers the Euler
    /// pinned-pinned frequency (1442 Hz) and keeps ω Δt ≤ 1.6 at Δt = 1e-4 s.
    pub cutoff_frequency_hz: f64,
}

impl Default for VerticalTrackValues {
    fn default() -> Self {
        VerticalTrackValues {
            rail_young_modulus_pa: 2.059e11,
            rail_vertical_inertia_m4: 3.217e-5,
            rail_mass_kg_per_m: 60.64,
            rail_damping_ratio: 0.0,
            track_length_m: 71.4,
            sleeper_spacing_m: 0.6,
            pad_vertical_stiffness_n_per_m: 6.5e7,
            pad_vertical_damping_ns_per_m: 7.5e4,
            sleeper_mass_per_rail_seat_kg: 125.5,
            ballast_stiffness_n_per_m: 1.3775e8,
            ballast_damping_ns_per_m: 5.88e4,
            ballast_mass_kg: 531.4,
            subgrade_stiffness_n_per_m: 7.75e7,
            subgrade_damping_ns_per_m: 3.115e4,
            cutoff_frequency_hz: 2500.0,
        }
    }
}

impl VerticalTrackValues {
    /// Check every value against its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("rail_young_modulus_pa", self.rail_young_modulus_pa)?;
        check_positive("rail_vertical_inertia_m4", self.rail_vertical_inertia_m4)?;
        check_positive("rail_mass_kg_per_m", self.rail_mass_kg_per_m)?;
        check_range("rail_damping_ratio", self.rail_damping_ratio, 0.0, 0.5)?;
        check_range("sleeper_spacing_m", self.sleeper_spacing_m, 0.3, 1.2)?;
        check_positive("track_length_m", self.track_length_m)?;
        let spans = self.track_length_m / self.sleeper_spacing_m;
        if spans < 1.999_999 || (spans - spans.round()).abs() > 1e-6 * spans {
            return Err(ParamError::new(
                "track_length_m",
                self.track_length_m,
                "a whole number >= 2 of sleeper_spacing_m",
            ));
        }
        check_positive(
            "pad_vertical_stiffness_n_per_m",
            self.pad_vertical_stiffness_n_per_m,
        )?;
        check_non_negative(
            "pad_vertical_damping_ns_per_m",
            self.pad_vertical_damping_ns_per_m,
        )?;
        check_positive(
            "sleeper_mass_per_rail_seat_kg",
            self.sleeper_mass_per_rail_seat_kg,
        )?;
        check_positive("ballast_stiffness_n_per_m", self.ballast_stiffness_n_per_m)?;
        check_non_negative("ballast_damping_ns_per_m", self.ballast_damping_ns_per_m)?;
        check_positive("ballast_mass_kg", self.ballast_mass_kg)?;
        check_positive(
            "subgrade_stiffness_n_per_m",
            self.subgrade_stiffness_n_per_m,
        )?;
        check_non_negative("subgrade_damping_ns_per_m", self.subgrade_damping_ns_per_m)?;
        check_range(
            "cutoff_frequency_hz",
            self.cutoff_frequency_hz,
            100.0,
            20_000.0,
        )?;
        Ok(())
    }

    /// The track crate's parameters of the same one-rail vertical track (the time-domain
    /// model is `polywear_track::modal::ModalTrack` built from these).
    pub fn to_track_params(&self) -> TrackParams {
        TrackParams {
            rail_young_modulus_pa: Some(self.rail_young_modulus_pa),
            rail_mass_kg_per_m: Some(self.rail_mass_kg_per_m),
            rail_vertical_inertia_m4: Some(self.rail_vertical_inertia_m4),
            rail_damping_ratio: self.rail_damping_ratio,
            pad_vertical_stiffness_n_per_m: self.pad_vertical_stiffness_n_per_m,
            pad_vertical_damping_ns_per_m: self.pad_vertical_damping_ns_per_m,
            // a one-rail track carries half a sleeper per rail seat
            sleeper_mass_kg: 2.0 * self.sleeper_mass_per_rail_seat_kg,
            sleeper_spacing_m: self.sleeper_spacing_m,
            ballast_stiffness_n_per_m: self.ballast_stiffness_n_per_m,
            ballast_damping_ns_per_m: self.ballast_damping_ns_per_m,
            ballast_mass_kg: self.ballast_mass_kg,
            subgrade_stiffness_n_per_m: self.subgrade_stiffness_n_per_m,
            subgrade_damping_ns_per_m: self.subgrade_damping_ns_per_m,
            cutoff_frequency_hz: self.cutoff_frequency_hz,
            track_length_m: Some(self.track_length_m),
            ..TrackParams::benchmark_vertical()
        }
    }

    /// The vertical values of a scenario's `[track]` section (one rail, per rail seat).
    pub fn from_track_params(t: &TrackParams, track_length_m: f64) -> Self {
        let r = t.rail_properties();
        VerticalTrackValues {
            rail_young_modulus_pa: r.young_modulus_pa,
            rail_vertical_inertia_m4: r.vertical_inertia_m4,
            rail_mass_kg_per_m: r.mass_kg_per_m,
            rail_damping_ratio: t.rail_damping_ratio,
            track_length_m,
            sleeper_spacing_m: t.sleeper_spacing_m,
            pad_vertical_stiffness_n_per_m: t.pad_vertical_stiffness_n_per_m,
            pad_vertical_damping_ns_per_m: t.pad_vertical_damping_ns_per_m,
            sleeper_mass_per_rail_seat_kg: 0.5 * t.sleeper_mass_kg,
            ballast_stiffness_n_per_m: t.ballast_stiffness_n_per_m,
            ballast_damping_ns_per_m: t.ballast_damping_ns_per_m,
            ballast_mass_kg: t.ballast_mass_kg,
            subgrade_stiffness_n_per_m: t.subgrade_stiffness_n_per_m,
            subgrade_damping_ns_per_m: t.subgrade_damping_ns_per_m,
            cutoff_frequency_hz: t.cutoff_frequency_hz,
        }
    }

    fn to_rail(&self) -> RailTrackValues {
        RailTrackValues {
            young_modulus_pa: self.rail_young_modulus_pa,
            inertia_m4: self.rail_vertical_inertia_m4,
            mass_kg_per_m: self.rail_mass_kg_per_m,
            rail_damping_ratio: self.rail_damping_ratio,
            length_m: self.track_length_m,
            sleeper_spacing_m: self.sleeper_spacing_m,
            pad_k: self.pad_vertical_stiffness_n_per_m,
            pad_c: self.pad_vertical_damping_ns_per_m,
            sleeper_mass_kg: self.sleeper_mass_per_rail_seat_kg,
            ballast_k: self.ballast_stiffness_n_per_m,
            ballast_c: self.ballast_damping_ns_per_m,
            ballast_mass_kg: self.ballast_mass_kg,
            subgrade_k: self.subgrade_stiffness_n_per_m,
            subgrade_c: self.subgrade_damping_ns_per_m,
            cutoff_frequency_hz: self.cutoff_frequency_hz,
        }
    }
}

/// A rounded wheel flat, `Δr(s) = −(d/2)(1 − cos 2πs/L)` for 0 ≤ s ≤ L.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FlatParams {
    /// Whether the wheel has the flat (false = the smooth benchmark). Default false.
    pub enabled: bool,
    /// Depth d, m (> 0, ≤ 0.01). Default 1e-4 (issue 8).
    pub depth_m: f64,
    /// Length L along the circumference, m (> 0, ≤ 1). Default 0.15 (issue 8).
    pub length_m: f64,
    /// Track position of the wheel at which the flat's leading edge enters the contact,
    /// m. Default 30.225 (issue 8: the flat's centre then falls at mid-span, 30.3 m).
    pub flat_first_contact_m: f64,
    /// Repeat distance of the flat, m: 0 = the flat enters the contact once; otherwise the
    /// wheel circumference (3.927 m), the flat then meets the rail every revolution, before
    /// and after `flat_first_contact_m`. Default 0.
    pub repeat_m: f64,
}

impl Default for FlatParams {
    fn default() -> Self {
        FlatParams {
            enabled: false,
            depth_m: 1e-4,
            length_m: 0.15,
            flat_first_contact_m: 30.225,
            repeat_m: 0.0,
        }
    }
}

impl FlatParams {
    /// Radius deviation at the contact when the wheel centre is at track position `x_m`.
    pub fn radius_deviation_m(&self, x_m: f64) -> f64 {
        if !self.enabled {
            return 0.0;
        }
        let mut s = x_m - self.flat_first_contact_m;
        if self.repeat_m > 0.0 {
            s = s.rem_euclid(self.repeat_m);
        }
        if (0.0..=self.length_m).contains(&s) {
            -0.5 * self.depth_m * (1.0 - (2.0 * std::f64::consts::PI * s / self.length_m).cos())
        } else {
            0.0
        }
    }
}

/// A harmonic wheel roughness `Δr(s) = a sin(2π s/λ)` (for the frequency-domain check);
/// s is the rolled distance from `start_x_m`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct HarmonicRoughness {
    /// Amplitude a, m (≥ 0, ≤ 1e-3). Default 0 (none).
    pub amplitude_m: f64,
    /// Wavelength λ, m (> 0). Default 0.2.
    pub wavelength_m: f64,
}

impl Default for HarmonicRoughness {
    fn default() -> Self {
        HarmonicRoughness {
            amplitude_m: 0.0,
            wavelength_m: 0.2,
        }
    }
}

/// Parameters of the vertical benchmark (`benchmark-vertical-flat` / `-smooth` presets).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct VerticalBenchmarkParams {
    /// The quarter vehicle.
    pub quarter: QuarterVehicleParams,
    /// The track (one rail).
    pub track: VerticalTrackValues,
    /// Hertz constant K_H in N = K_H δ^{3/2}, N/m^1.5 (> 0). Default 1.216e11 (Zhai's LM
    /// tread at R = 0.625 m, parameters.md §6.2; issue 8).
    pub hertz_constant_n_per_m1_5: f64,
    /// Constant speed, km/h (> 0, ≤ 500). Default 70.
    pub speed_kmh: f64,
    /// Wheel position at the start (static equilibrium there), m. Default 15.0 (over a sleeper).
    pub start_x_m: f64,
    /// Wheel position at the end, m. Default 46.0.
    pub end_x_m: f64,
    /// Time step, s (> 0). Default 1e-4.
    pub time_step_s: f64,
    /// The wheel flat.
    pub flat: FlatParams,
    /// A harmonic wheel roughness added to the flat (default none).
    pub harmonic: HarmonicRoughness,
    /// Record every n-th step in the time histories (≥ 1). Default 1.
    pub record_every: usize,
    /// With a flat: also run the smooth case and analyse the post-impact oscillation on the
    /// difference (removes the sleeper-passing response). Default true.
    pub subtract_smooth_reference: bool,
}

impl Default for VerticalBenchmarkParams {
    fn default() -> Self {
        VerticalBenchmarkParams {
            quarter: QuarterVehicleParams::default(),
            track: VerticalTrackValues::default(),
            hertz_constant_n_per_m1_5: 1.216e11,
            speed_kmh: 70.0,
            start_x_m: 15.0,
            end_x_m: 46.0,
            time_step_s: 1e-4,
            flat: FlatParams::default(),
            harmonic: HarmonicRoughness::default(),
            record_every: 1,
            subtract_smooth_reference: true,
        }
    }
}

impl VerticalBenchmarkParams {
    /// The `benchmark-vertical-flat` case (flat entering once at 30.225 m).
    pub fn flat_preset() -> Self {
        let mut p = Self::default();
        p.flat.enabled = true;
        p
    }

    /// Check every value; keys are relative to this struct (`track.pad_vertical_...`).
    pub fn validate(&self) -> Result<(), ParamError> {
        let q = &self.quarter;
        check_positive("quarter.unsprung_mass_kg", q.unsprung_mass_kg)?;
        check_positive("quarter.sprung_mass_kg", q.sprung_mass_kg)?;
        check_positive(
            "quarter.primary_stiffness_n_per_m",
            q.primary_stiffness_n_per_m,
        )?;
        check_non_negative(
            "quarter.primary_damping_ns_per_m",
            q.primary_damping_ns_per_m,
        )?;
        check_positive("quarter.gravity_m_s2", q.gravity_m_s2)?;
        self.track.validate().map_err(|e| e.prefixed("track"))?;
        check_positive("hertz_constant_n_per_m1_5", self.hertz_constant_n_per_m1_5)?;
        check_range("speed_kmh", self.speed_kmh, 1e-3, 500.0)?;
        let margin = 2.0 * self.track.sleeper_spacing_m;
        check_range(
            "start_x_m",
            self.start_x_m,
            margin,
            self.track.track_length_m - margin,
        )?;
        check_range(
            "end_x_m",
            self.end_x_m,
            self.start_x_m + 1e-3,
            self.track.track_length_m - margin,
        )?;
        check_positive("time_step_s", self.time_step_s)?;
        if self.flat.enabled {
            check_range("flat.depth_m", self.flat.depth_m, 1e-9, 0.01)?;
            check_range("flat.length_m", self.flat.length_m, 1e-4, 1.0)?;
            check_range("flat.repeat_m", self.flat.repeat_m, 0.0, 100.0)?;
            if self.flat.repeat_m > 0.0 && self.flat.repeat_m < self.flat.length_m {
                return Err(ParamError::new(
                    "flat.repeat_m",
                    self.flat.repeat_m,
                    ">= flat.length_m, or 0",
                ));
            }
        }
        check_range("harmonic.amplitude_m", self.harmonic.amplitude_m, 0.0, 1e-3)?;
        check_positive("harmonic.wavelength_m", self.harmonic.wavelength_m)?;
        if self.record_every == 0 {
            return Err(ParamError::new("record_every", 0, ">= 1"));
        }
        Ok(())
    }
}

/// One recorded instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct VerticalSample {
    /// Time since the start, s.
    pub time_s: f64,
    /// Wheel position along the track, m.
    pub x_m: f64,
    /// Wheel/rail contact force (≥ 0, compression), N.
    pub contact_force_n: f64,
    /// Wheel vertical displacement from the unloaded reference, m (z up).
    pub wheel_z_m: f64,
    /// Rail vertical displacement under the wheel, m.
    pub rail_z_m: f64,
    /// Wheel vertical acceleration, m/s².
    pub wheel_accel_m_s2: f64,
}

/// Receives the recorded samples as the run goes.
pub trait VerticalObserver {
    /// Called for every recorded sample.
    fn sample(&mut self, s: &VerticalSample);
}

impl VerticalObserver for () {
    fn sample(&mut self, _s: &VerticalSample) {}
}

/// Time histories of the recorded samples (column vectors of equal length).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct VerticalHistories {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// Wheel position, m.
    pub x_m: Vec<f64>,
    /// Contact force, N.
    pub contact_force_n: Vec<f64>,
    /// Wheel displacement, m.
    pub wheel_z_m: Vec<f64>,
    /// Rail displacement under the wheel, m.
    pub rail_z_m: Vec<f64>,
    /// Wheel acceleration, m/s².
    pub wheel_accel_m_s2: Vec<f64>,
}

impl VerticalHistories {
    fn push(&mut self, s: &VerticalSample) {
        self.time_s.push(s.time_s);
        self.x_m.push(s.x_m);
        self.contact_force_n.push(s.contact_force_n);
        self.wheel_z_m.push(s.wheel_z_m);
        self.rail_z_m.push(s.rail_z_m);
        self.wheel_accel_m_s2.push(s.wheel_accel_m_s2);
    }
}

/// Summary numbers of the benchmark (`summary.json`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct VerticalBenchmarkSummary {
    /// Static wheel load (M_c + M_w) g, N.
    pub static_wheel_load_n: f64,
    /// Static Hertz compression, m.
    pub static_contact_compression_m: f64,
    /// Static rail deflection under the wheel over a sleeper (at `start_x_m` rounded to the
    /// nearest sleeper), m (positive downwards).
    pub static_deflection_over_sleeper_m: f64,
    /// Static rail deflection under the wheel at mid-span, m (positive downwards).
    pub static_deflection_midspan_m: f64,
    /// Static track stiffness under the wheel over a sleeper, load / deflection, N/m.
    pub static_track_stiffness_n_per_m: f64,
    /// Rayleigh-equivalent track mass of the static deflection shape, kg.
    pub equivalent_track_mass_kg: f64,
    /// Lumped P2 estimate (1/2π)√(K_track/(M_u + M_track)), Hz.
    pub p2_lumped_estimate_hz: f64,
    /// Mean contact force over the run, N.
    pub mean_force_n: f64,
    /// Sleeper-passing frequency v / spacing, Hz.
    pub sleeper_passing_frequency_hz: f64,
    /// Amplitude of the force component at the sleeper-passing frequency (smooth wheel; with
    /// a flat, that of the smooth reference run), N.
    pub sleeper_passing_amplitude_n: f64,
    /// Peak contact force, N, and its time, s.
    pub peak_force_n: f64,
    /// Time of the peak force, s.
    pub peak_force_time_s: f64,
    /// Minimum contact force, N.
    pub min_force_n: f64,
    /// Time of the minimum force, s.
    pub min_force_time_s: f64,
    /// Frequency of the post-impact oscillation, Hz (flat only; NaN otherwise).
    pub post_impact_frequency_hz: f64,
    /// Damping ratio of the post-impact oscillation from the logarithmic decrement (flat
    /// only; NaN otherwise).
    pub post_impact_damping_ratio: f64,
    /// Amplitude of the contact-force response at v/λ to the harmonic roughness (force
    /// minus the smooth reference, after 0.3 s), N (NaN without roughness).
    pub harmonic_force_amplitude_n: f64,
    /// Number of rail modes kept.
    pub rail_modes: usize,
    /// Number of steps integrated.
    pub steps: u64,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Wall time of the main run (without the static solve and the smooth reference), s.
    pub wall_s: f64,
    /// Wall time per simulated second.
    pub wall_per_simulated_s: f64,
}

/// Result of [`run_vertical_benchmark`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct VerticalBenchmarkResult {
    /// Summary numbers.
    pub summary: VerticalBenchmarkSummary,
    /// Recorded histories of the main run.
    pub histories: VerticalHistories,
}

/// The quarter vehicle + the track crate's modal track as a [`SecondOrderSystem`].
/// State: `[z_c, z_w, track...]`.
struct QuarterOnRail {
    q: QuarterVehicleParams,
    track: ModalTrack,
    kh: f64,
    speed_m_s: f64,
    x0_m: f64,
    flat: FlatParams,
    harmonic: HarmonicRoughness,
    loads: [RailLoad; 1],
    // last evaluation
    force_n: f64,
    rail_z_m: f64,
    x_m: f64,
}

const PENETRATION_LIMIT_M: f64 = 5e-3;

impl SecondOrderSystem for QuarterOnRail {
    fn n_dof(&self) -> usize {
        2 + self.track.n_dof()
    }
    fn accelerations(
        &mut self,
        t_s: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), StepError> {
        let xw = self.x0_m + self.speed_m_s * t_s;
        self.x_m = xw;
        let zr = self
            .track
            .rail_point(&x[2..], &v[2..], 0, Side::Left, xw)
            .z_m;
        let rough = if self.harmonic.amplitude_m > 0.0 {
            self.harmonic.amplitude_m
                * (2.0 * std::f64::consts::PI * (xw - self.x0_m) / self.harmonic.wavelength_m).sin()
        } else {
            0.0
        };
        // seed Eq. 4 (rigid wheel): δ = z_rail − z_wheel + Δr(s)
        let delta = zr - x[1] + self.flat.radius_deviation_m(xw) + rough;
        if !(delta <= PENETRATION_LIMIT_M) {
            return Err(StepError::Penetration {
                location: format!("wheel at x = {xw:.3} m"),
                penetration_m: delta,
                limit_m: PENETRATION_LIMIT_M,
            });
        }
        let n = if delta > 0.0 {
            self.kh * delta * delta.sqrt()
        } else {
            0.0
        };
        self.force_n = n;
        self.rail_z_m = zr;
        let g = self.q.gravity_m_s2;
        let fs = self.q.primary_stiffness_n_per_m * (x[0] - x[1])
            + self.q.primary_damping_ns_per_m * (v[0] - v[1]);
        a[0] = -fs / self.q.sprung_mass_kg - g;
        a[1] = (fs + n) / self.q.unsprung_mass_kg - g;
        self.loads[0] = RailLoad::vertical(0, Side::Left, xw, -n);
        self.track
            .accelerations(&x[2..], &v[2..], &self.loads, &mut a[2..]);
        Ok(())
    }
}

struct StaticSolution {
    state: Vec<f64>,
    deflection_m: f64,
    compression_m: f64,
    load_n: f64,
}

fn build_track(p: &VerticalBenchmarkParams) -> Result<ModalTrack, DynamicsError> {
    ModalTrack::new(&p.track.to_track_params(), p.track.track_length_m)
        .map_err(|e| DynamicsError::Model(format!("track: {e}")))
}

fn solve_static(
    p: &VerticalBenchmarkParams,
    track: &mut ModalTrack,
    x_m: f64,
) -> Result<StaticSolution, DynamicsError> {
    let q = &p.quarter;
    let w = (q.sprung_mass_kg + q.unsprung_mass_kg) * q.gravity_m_s2;
    let nt = track.n_dof();
    let (mut disp, mut vel) = (vec![0.0; nt], vec![0.0; nt]);
    track
        .initial_state(
            &[RailLoad::vertical(0, Side::Left, x_m, -w)],
            &mut disp,
            &mut vel,
        )
        .map_err(|e| DynamicsError::Model(format!("track static solution: {e}")))?;
    let zr = track.rail_point(&disp, &vel, 0, Side::Left, x_m).z_m;
    let d0 = (w / p.hertz_constant_n_per_m1_5).powf(2.0 / 3.0);
    let zw = zr - d0 + p.flat.radius_deviation_m(x_m);
    let zc = zw - q.sprung_mass_kg * q.gravity_m_s2 / q.primary_stiffness_n_per_m;
    let mut state = vec![zc, zw];
    state.extend_from_slice(&disp);
    Ok(StaticSolution {
        state,
        deflection_m: -zr,
        compression_m: d0,
        load_n: w,
    })
}

/// Rayleigh-equivalent mass Σ m_i u_i² / u(x)² of a static track state (DOF masses from
/// the track: 1 for the mass-normalised modes, sleeper and ballast masses).
fn rayleigh_mass(track: &ModalTrack, disp: &[f64], x_m: f64) -> f64 {
    let zero = vec![0.0; disp.len()];
    let u0 = track.rail_point(disp, &zero, 0, Side::Left, x_m).z_m;
    let m: f64 = track
        .dof_masses()
        .iter()
        .zip(disp)
        .map(|(m, u)| m * u * u)
        .sum();
    m / (u0 * u0)
}

/// Amplitude of the component of `y` (mean removed) at frequency `f_hz`, over the largest
/// whole number of periods from the start.
pub(crate) fn harmonic_amplitude(t: &[f64], y: &[f64], f_hz: f64) -> f64 {
    if t.len() < 2 {
        return f64::NAN;
    }
    let dt = t[1] - t[0];
    let periods = ((t[t.len() - 1] - t[0]) * f_hz).floor();
    if periods < 1.0 {
        return f64::NAN;
    }
    let n = ((periods / f_hz) / dt).round() as usize;
    let n = n.min(y.len());
    let mean = y[..n].iter().sum::<f64>() / n as f64;
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let (mut c, mut s) = (0.0, 0.0);
    for i in 0..n {
        let ph = w * (t[i] - t[0]);
        c += (y[i] - mean) * ph.cos();
        s += (y[i] - mean) * ph.sin();
    }
    2.0 * (c * c + s * s).sqrt() / n as f64
}

/// Frequency (from the mean spacing of upward zero crossings) and damping ratio (from the
/// logarithmic decrement of successive positive peaks) of a decaying oscillation `y`.
pub fn oscillation_frequency_and_damping(t: &[f64], y: &[f64]) -> (f64, f64) {
    let mut crossings = Vec::new();
    for i in 1..y.len() {
        if y[i - 1] < 0.0 && y[i] >= 0.0 {
            let f = y[i - 1] / (y[i - 1] - y[i]);
            crossings.push(t[i - 1] + f * (t[i] - t[i - 1]));
        }
    }
    if crossings.len() < 2 {
        return (f64::NAN, f64::NAN);
    }
    let freq = (crossings.len() - 1) as f64 / (crossings[crossings.len() - 1] - crossings[0]);
    // positive peak between consecutive upward crossings
    let mut peaks = Vec::new();
    for w in crossings.windows(2) {
        let mut pk = f64::MIN;
        for i in 0..y.len() {
            if t[i] >= w[0] && t[i] < w[1] {
                pk = pk.max(y[i]);
            }
        }
        if pk > 0.0 {
            peaks.push(pk);
        }
    }
    let zeta = if peaks.len() >= 2 {
        let n = (peaks.len() - 1) as f64;
        let dec = (peaks[0] / peaks[peaks.len() - 1]).ln() / n;
        dec / (4.0 * std::f64::consts::PI * std::f64::consts::PI + dec * dec).sqrt()
    } else {
        f64::NAN
    };
    (freq, zeta)
}

struct RunOutput {
    hist: VerticalHistories,
    steps: u64,
    wall_s: f64,
}

fn integrate(
    p: &VerticalBenchmarkParams,
    observer: &mut dyn VerticalObserver,
) -> Result<(RunOutput, StaticSolution, ModalTrack), DynamicsError> {
    let mut track = build_track(p)?;
    let flat = p.flat.clone();
    let st = solve_static(p, &mut track, p.start_x_m)?;
    let v = p.speed_kmh / 3.6;
    // highest frequency: rail modes / supports, and the linearised Hertz spring on the
    // wheel and the rail's local modal mass (m L / N)
    let kh_lin = 1.5 * p.hertz_constant_n_per_m1_5 * st.compression_m.sqrt();
    let n_modes = track.vertical_modes().len();
    let m_rail_local = p.track.rail_mass_kg_per_m * p.track.track_length_m / n_modes as f64;
    let f_contact = (kh_lin * (1.0 / m_rail_local + 1.0 / p.quarter.unsprung_mass_kg)).sqrt()
        / (2.0 * std::f64::consts::PI);
    let f_max = track.highest_frequency_hz().max(f_contact);
    check_time_step(p.time_step_s, f_max)?;
    let n_dof = 2 + track.n_dof();
    let mut sys = QuarterOnRail {
        q: p.quarter.clone(),
        track,
        loads: [RailLoad::vertical(0, Side::Left, p.start_x_m, 0.0)],
        kh: p.hertz_constant_n_per_m1_5,
        speed_m_s: v,
        x0_m: p.start_x_m,
        flat,
        harmonic: p.harmonic.clone(),
        force_n: 0.0,
        rail_z_m: 0.0,
        x_m: p.start_x_m,
    };
    let mut it = ZhaiIntegrator::new(n_dof, p.time_step_s)?;
    it.set_highest_frequency_hz(f_max);
    let v0 = vec![0.0; n_dof];
    it.initialise(&mut sys, 0.0, &st.state, &v0)?;
    let duration = (p.end_x_m - p.start_x_m) / v;
    let steps = (duration / p.time_step_s).round() as u64;
    let mut hist = VerticalHistories::default();
    let cap = (steps as usize) / p.record_every + 2;
    for c in [
        &mut hist.time_s,
        &mut hist.x_m,
        &mut hist.contact_force_n,
        &mut hist.wheel_z_m,
        &mut hist.rail_z_m,
        &mut hist.wheel_accel_m_s2,
    ] {
        c.reserve(cap);
    }
    let start = std::time::Instant::now();
    let record = |it: &ZhaiIntegrator,
                  sys: &QuarterOnRail,
                  hist: &mut VerticalHistories,
                  obs: &mut dyn VerticalObserver| {
        let s = VerticalSample {
            time_s: it.time_s(),
            x_m: sys.x_m,
            contact_force_n: sys.force_n,
            wheel_z_m: it.x()[1],
            rail_z_m: sys.rail_z_m,
            wheel_accel_m_s2: it.a()[1],
        };
        hist.push(&s);
        obs.sample(&s);
    };
    record(&it, &sys, &mut hist, observer);
    for k in 1..=steps {
        it.step(&mut sys)?;
        if k as usize % p.record_every == 0 {
            record(&it, &sys, &mut hist, observer);
        }
    }
    let wall_s = start.elapsed().as_secs_f64();
    Ok((
        RunOutput {
            hist,
            steps,
            wall_s,
        },
        st,
        sys.track,
    ))
}

/// Run the vertical benchmark: static solution, the time integration, the summary.
pub fn run_vertical_benchmark(
    params: &VerticalBenchmarkParams,
    observer: &mut dyn VerticalObserver,
) -> Result<VerticalBenchmarkResult, DynamicsError> {
    params.validate()?;
    let (main, st, mut track) = integrate(params, observer)?;
    let h = &main.hist;
    let spacing = params.track.sleeper_spacing_m;
    // static deflections over a sleeper and at mid-span (nearest to the start)
    let x_sl = (params.start_x_m / spacing).round() * spacing;
    let mut p_static = params.clone();
    p_static.flat.enabled = false;
    let s_sl = solve_static(&p_static, &mut track, x_sl)?;
    let s_mid = solve_static(&p_static, &mut track, x_sl + 0.5 * spacing)?;
    let k_track = s_sl.load_n / s_sl.deflection_m;
    let m_track = rayleigh_mass(&track, &s_sl.state[2..], x_sl);
    let p2 = (k_track / (params.quarter.unsprung_mass_kg + m_track)).sqrt()
        / (2.0 * std::f64::consts::PI);
    let v = params.speed_kmh / 3.6;
    let f_sl = v / spacing;
    let mean = h.contact_force_n.iter().sum::<f64>() / h.contact_force_n.len() as f64;
    let (mut pk, mut tpk, mut mn, mut tmn) = (f64::MIN, 0.0, f64::MAX, 0.0);
    for (i, &f) in h.contact_force_n.iter().enumerate() {
        if f > pk {
            pk = f;
            tpk = h.time_s[i];
        }
        if f < mn {
            mn = f;
            tmn = h.time_s[i];
        }
    }
    let mut sleeper_amp = harmonic_amplitude(&h.time_s, &h.contact_force_n, f_sl);
    let (mut f_post, mut z_post) = (f64::NAN, f64::NAN);
    let mut harmonic_amp = f64::NAN;
    let rough = params.flat.enabled || params.harmonic.amplitude_m > 0.0;
    let reference = if rough && params.subtract_smooth_reference {
        let mut smooth = params.clone();
        smooth.flat.enabled = false;
        smooth.harmonic.amplitude_m = 0.0;
        let (r, _, _) = integrate(&smooth, &mut ())?;
        sleeper_amp = harmonic_amplitude(&r.hist.time_s, &r.hist.contact_force_n, f_sl);
        r.hist.contact_force_n
    } else {
        vec![mean; h.contact_force_n.len()]
    };
    if params.harmonic.amplitude_m > 0.0 {
        // steady state: skip the first 0.3 s (start-up transient of the P2 response)
        let i0 = h.time_s.iter().position(|&t| t >= 0.3).unwrap_or(0);
        let d: Vec<f64> = (i0..h.time_s.len())
            .map(|i| h.contact_force_n[i] - reference[i])
            .collect();
        harmonic_amp = harmonic_amplitude(&h.time_s[i0..], &d, v / params.harmonic.wavelength_m);
    }
    if params.flat.enabled {
        // window: from the end of the first flat passage (+ 5 ms for the P1 transient to
        // decay) for 150 ms or until the next passage
        let first = if params.flat.repeat_m > 0.0 {
            let r = params.flat.repeat_m;
            params.flat.flat_first_contact_m
                - ((params.flat.flat_first_contact_m - params.start_x_m) / r).floor() * r
        } else {
            params.flat.flat_first_contact_m
        };
        let t_end = (first + params.flat.length_m - params.start_x_m) / v + 0.005;
        let mut t_stop = t_end + 0.15;
        if params.flat.repeat_m > 0.0 {
            t_stop = t_stop.min((first + params.flat.repeat_m - params.start_x_m) / v);
        }
        let mut tt = Vec::new();
        let mut yy = Vec::new();
        for i in 0..h.time_s.len() {
            if h.time_s[i] >= t_end && h.time_s[i] <= t_stop {
                tt.push(h.time_s[i]);
                yy.push(h.contact_force_n[i] - reference[i]);
            }
        }
        (f_post, z_post) = oscillation_frequency_and_damping(&tt, &yy);
    }
    let simulated_s = main.steps as f64 * params.time_step_s;
    let summary = VerticalBenchmarkSummary {
        static_wheel_load_n: st.load_n,
        static_contact_compression_m: st.compression_m,
        static_deflection_over_sleeper_m: s_sl.deflection_m,
        static_deflection_midspan_m: s_mid.deflection_m,
        static_track_stiffness_n_per_m: k_track,
        equivalent_track_mass_kg: m_track,
        p2_lumped_estimate_hz: p2,
        mean_force_n: mean,
        sleeper_passing_frequency_hz: f_sl,
        sleeper_passing_amplitude_n: sleeper_amp,
        peak_force_n: pk,
        peak_force_time_s: tpk,
        min_force_n: mn,
        min_force_time_s: tmn,
        post_impact_frequency_hz: f_post,
        post_impact_damping_ratio: z_post,
        harmonic_force_amplitude_n: harmonic_amp,
        rail_modes: track.vertical_modes().len(),
        steps: main.steps,
        simulated_s,
        wall_s: main.wall_s,
        wall_per_simulated_s: main.wall_s / simulated_s,
    };
    Ok(VerticalBenchmarkResult {
        summary,
        histories: main.hist,
    })
}

/// Linear frequency-domain solution of the same system: the amplitude of the contact force
/// under a wheel roughness of amplitude `a` at frequency `f_hz`, wheel at `x_m` (fixed: the
/// moving-load effect is neglected, v ≪ the track's critical speed):
/// `|N| = a / |1/k_H + α_r + α_w|` with the linearised Hertz stiffness
/// `k_H = 1.5 K_H δ₀^{1/2}`, the rail point receptance α_r and the wheel receptance α_w of
/// the two-mass vehicle.
pub fn receptance_force_amplitude(
    params: &VerticalBenchmarkParams,
    x_m: f64,
    f_hz: f64,
    amplitude_m: f64,
) -> Result<f64, DynamicsError> {
    params.validate()?;
    let mut rail = ModalRail::new(params.track.to_rail()).map_err(DynamicsError::Model)?;
    let q = &params.quarter;
    let w = (q.sprung_mass_kg + q.unsprung_mass_kg) * q.gravity_m_s2;
    let d0 = (w / params.hertz_constant_n_per_m1_5).powf(2.0 / 3.0);
    let kh = 1.5 * params.hertz_constant_n_per_m1_5 * d0.sqrt();
    let om = 2.0 * std::f64::consts::PI * f_hz;
    let alpha_r = rail.point_receptance(x_m, om);
    let k1 = realfft::num_complex::Complex::new(
        q.primary_stiffness_n_per_m,
        om * q.primary_damping_ns_per_m,
    );
    let w2 = om * om;
    let dyn_w = -w2 * q.unsprung_mass_kg + k1 - k1 * k1 / (k1 - w2 * q.sprung_mass_kg);
    let alpha_w = 1.0 / dyn_w;
    Ok(amplitude_m / (alpha_r + alpha_w + 1.0 / kh).norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertical_static_deflection_winkler() {
        // Winkler beam (Hetényi): w0 = W β/(2k), β = (k/(4EI))^¼, with the foundation modulus
        // k = k_eq/s of the same supports (pad, ballast, subgrade in series, per spacing s).
        // Here β s = 0.69: for β s < 0.8 the discrete-support solution differs from the
        // continuous one by well under 1 % (the over-sleeper / mid-span difference itself is
        // 0.03 % here) and the modes above 2.5 kHz carry < 0.1 % of the static deflection,
        // so 1 % is demanded. Measured: 1.5017 mm over a sleeper, 1.5022 mm at mid-span
        // against 1.508 mm.
        let p = VerticalBenchmarkParams::default();
        let r = run_vertical_benchmark(
            &VerticalBenchmarkParams {
                end_x_m: 15.1,
                ..p.clone()
            },
            &mut (),
        )
        .unwrap();
        let t = &p.track;
        let keq = 1.0
            / (1.0 / t.pad_vertical_stiffness_n_per_m
                + 1.0 / t.ballast_stiffness_n_per_m
                + 1.0 / t.subgrade_stiffness_n_per_m);
        let k = keq / t.sleeper_spacing_m;
        let beta = (k / (4.0 * t.rail_young_modulus_pa * t.rail_vertical_inertia_m4)).powf(0.25);
        let w = r.summary.static_wheel_load_n;
        let w0 = w * beta / (2.0 * k);
        let s = &r.summary;
        assert!(
            (s.static_deflection_over_sleeper_m / w0 - 1.0).abs() < 0.01,
            "{} vs {w0}",
            s.static_deflection_over_sleeper_m
        );
        assert!(
            (s.static_deflection_midspan_m / w0 - 1.0).abs() < 0.01,
            "{} vs {w0}",
            s.static_deflection_midspan_m
        );
        // discrete supports: softer between sleepers
        assert!(s.static_deflection_midspan_m > s.static_deflection_over_sleeper_m);
        // static load and Hertz compression (parameters.md §6.2: 122.6 kN, 0.100 mm)
        assert!((w - 122_600.0).abs() < 1.0);
        assert!((s.static_contact_compression_m - 1.005e-4).abs() < 1e-6);
    }

    #[test]
    fn vertical_starts_in_static_equilibrium() {
        // The static problem is solved exactly for the discrete model, so the accelerations
        // at t = 0 vanish to round-off (a drop test would start at g = 9.81 m/s²; 1e-6 m/s²
        // is 1e-7 g). Over the smooth run the force stays within 0.5 % of the static load
        // (sleeper passing ≈ 63 N and the small moving-load transient, ≈ 400 N at most).
        let p = VerticalBenchmarkParams::default();
        let r = run_vertical_benchmark(&p, &mut ()).unwrap();
        let h = &r.histories;
        assert!(
            h.wheel_accel_m_s2[0].abs() < 1e-6,
            "a0 = {}",
            h.wheel_accel_m_s2[0]
        );
        let w = r.summary.static_wheel_load_n;
        for &f in &h.contact_force_n {
            assert!((f / w - 1.0).abs() < 0.005, "force {f}");
        }
        assert!((r.summary.mean_force_n / w - 1.0).abs() < 1e-4);
    }

    #[test]
    fn vertical_sleeper_passing_frequency() {
        // Smooth wheel: the largest spectral component of the force above 5 Hz lies at the
        // sleeper-passing frequency v/0.6 m = 32.41 Hz, within the scan resolution 0.25 Hz.
        let p = VerticalBenchmarkParams::default();
        let r = run_vertical_benchmark(&p, &mut ()).unwrap();
        let h = &r.histories;
        let (mut best_f, mut best_a) = (0.0, 0.0);
        let mut f = 5.0;
        while f < 300.0 {
            let a = harmonic_amplitude(&h.time_s, &h.contact_force_n, f);
            if a > best_a {
                best_a = a;
                best_f = f;
            }
            f += 0.25;
        }
        let fs = r.summary.sleeper_passing_frequency_hz;
        assert!(
            (best_f - fs).abs() <= 0.25,
            "peak at {best_f} Hz, expected {fs}"
        );
        // its amplitude (measured 62.8 N, the ≈ 63 N of the smooth-run test above) within a
        // factor of about two: a support that lost its discreteness would give nothing, one
        // resonating at the sleeper-passing frequency far more
        let amp = r.summary.sleeper_passing_amplitude_n;
        assert!((30.0..130.0).contains(&amp), "{amp} N");
    }

    #[test]
    fn vertical_time_step_convergence() {
        // Flat case at Δt = 1e-4 and 5e-5 s. Second order: the difference is ≈ 3/4 of the
        // error at 1e-4 s. Peak and minimum force must agree within 1 % of the static load,
        // the post-impact frequency within 1 %.
        let p = VerticalBenchmarkParams::flat_preset();
        let a = run_vertical_benchmark(&p, &mut ()).unwrap().summary;
        let b = run_vertical_benchmark(
            &VerticalBenchmarkParams {
                time_step_s: 5e-5,
                ..p
            },
            &mut (),
        )
        .unwrap()
        .summary;
        let w = a.static_wheel_load_n;
        assert!(
            (a.peak_force_n - b.peak_force_n).abs() < 0.01 * w,
            "{} vs {}",
            a.peak_force_n,
            b.peak_force_n
        );
        assert!(
            (a.min_force_n - b.min_force_n).abs() < 0.01 * w,
            "{} vs {}",
            a.min_force_n,
            b.min_force_n
        );
        assert!((a.post_impact_frequency_hz / b.post_impact_frequency_hz - 1.0).abs() < 0.01);
    }

    #[test]
    fn vertical_p2_frequency_lumped_estimate() {
        // Post-impact (P2) oscillation after the flat against the lumped estimate
        // f = (1/2π)√(K_track/(M_u + M_track)), K_track the static track stiffness under the
        // wheel and M_track the Rayleigh-equivalent mass of the static deflection shape
        // (rail, sleepers, ballast). The lumping ignores the frequency dependence of the
        // track's dynamic stiffness (ballast-on-subgrade resonance near 60 Hz, pad and ballast
        // damping), so 10 % is allowed.
        let r = run_vertical_benchmark(&VerticalBenchmarkParams::flat_preset(), &mut ())
            .unwrap()
            .summary;
        let est = r.p2_lumped_estimate_hz;
        assert!((25.0..45.0).contains(&est), "estimate {est}");
        assert!(
            (r.post_impact_frequency_hz / est - 1.0).abs() < 0.10,
            "{} vs {est}",
            r.post_impact_frequency_hz
        );
        assert!(r.post_impact_damping_ratio > 0.0 && r.post_impact_damping_ratio < 0.5);
        // the impact happens where the flat is
        let t_flat = (30.225 - 15.0) / (70.0 / 3.6);
        assert!(r.min_force_time_s > t_flat && r.min_force_time_s < t_flat + 0.02);
        assert!(r.peak_force_n > r.static_wheel_load_n && r.min_force_n < r.static_wheel_load_n);
    }

    #[test]
    fn vertical_receptance_harmonic_roughness() {
        // One wheel on the modal track with a 1 µm harmonic roughness against the linear
        // frequency-domain receptance solution of the same system (wheel fixed at mid-span,
        // linearised Hertz spring). Differences come from the moving wheel (receptance varies
        // along the span, 0.03 % statically, more near pinned-pinned), the Hertz nonlinearity
        // (second order in ΔN/N ≈ 1e-2) and the smooth-reference subtraction: 3 % allowed.
        for f_hz in [50.0, 100.0, 200.0] {
            let v = 70.0 / 3.6;
            let mut p = VerticalBenchmarkParams::default();
            p.harmonic.amplitude_m = 1e-6;
            p.harmonic.wavelength_m = v / f_hz;
            let r = run_vertical_benchmark(&p, &mut ()).unwrap().summary;
            let fr = receptance_force_amplitude(&p, 30.3, f_hz, 1e-6).unwrap();
            println!(
                "f {f_hz}: time domain {} N, receptance {fr} N",
                r.harmonic_force_amplitude_n
            );
            assert!(
                (r.harmonic_force_amplitude_n / fr - 1.0).abs() < 0.03,
                "f {f_hz}: {} vs {fr}",
                r.harmonic_force_amplitude_n
            );
        }
    }
}
