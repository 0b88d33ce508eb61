//! Track parameters (scenario section `[track]`).
//!
//! Every value has a literature default with its source tag from
//! `reference/parameters.md` (\[V\] checked in a public file, \[C\] literature value not
//! checked against the source, \[D\] derived, \[E\] engineering estimate). Values are per
//! **rail seat** (one rail on one sleeper) unless stated otherwise.

use polywear_common::{check_non_negative, check_positive, check_range, ParamError};
use serde::{Deserialize, Serialize};

/// Built-in rail sections.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum RailSection {
    /// Chinese 75 kg/m rail (GB 2585), the heavy-haul default.
    #[default]
    #[serde(rename = "CHN75")]
    Chn75,
    /// Chinese 60 kg/m rail (GB 2585).
    #[serde(rename = "CHN60")]
    Chn60,
}

/// Section properties of one rail, resolved from [`RailSection`] and the overrides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailProperties {
    /// Young's modulus E, Pa.
    pub young_modulus_pa: f64,
    /// Mass per unit length m, kg/m.
    pub mass_kg_per_m: f64,
    /// Second moment of area for vertical bending I_y, m⁴.
    pub vertical_inertia_m4: f64,
    /// Second moment of area for lateral bending I_z, m⁴.
    pub lateral_inertia_m4: f64,
    /// Cross-section area A, m².
    pub area_m2: f64,
    /// Polar second moment I_0 = I_y + I_z (torsional inertia per length is ρ I_0), m⁴.
    pub polar_inertia_m4: f64,
    /// Torsional stiffness G K, N m²/rad.
    pub torsion_stiffness_nm2: f64,
    /// Density ρ, kg/m³.
    pub density_kg_per_m3: f64,
}

impl RailSection {
    /// Section properties of the built-in rail (parameters.md §2.1).
    ///
    /// CHN60: m, E, I_y \[V\] (TTB-2D, Zhai data); I_z, A, GK \[C\]; I_0 \[D\].
    /// CHN75: m, E, I_y, I_z, A \[C\] (GB 2585); I_0 \[D\]; GK \[E\].
    pub fn properties(self) -> RailProperties {
        match self {
            RailSection::Chn60 => RailProperties {
                young_modulus_pa: 2.059e11,
                mass_kg_per_m: 60.64,
                vertical_inertia_m4: 3.217e-5,
                lateral_inertia_m4: 5.24e-6,
                area_m2: 77.45e-4,
                polar_inertia_m4: 3.741e-5,
                torsion_stiffness_nm2: 1.9e5,
                density_kg_per_m3: 7850.0,
            },
            RailSection::Chn75 => RailProperties {
                young_modulus_pa: 2.059e11,
                mass_kg_per_m: 74.414,
                vertical_inertia_m4: 4.489e-5,
                lateral_inertia_m4: 6.65e-6,
                area_m2: 95.037e-4,
                polar_inertia_m4: 5.154e-5,
                torsion_stiffness_nm2: 2.4e5,
                density_kg_per_m3: 7850.0,
            },
        }
    }
}

/// How sleeper forces are projected on the rail's sine modes (and rail displacements
/// evaluated at the sleepers).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// Discrete sine transform (DST-I through a real FFT of length S for an even number of
    /// spans S, of the odd extension, length 2S, for odd S), O(S log S).
    #[default]
    Dst,
    /// Direct sum over sleepers and (folded) modes, O(S²); the reference for the DST.
    Direct,
}

/// Parameters of the ballasted track (scenario section `[track]`).
///
/// Defaults: the heavy-haul track of parameters.md §2 (CHN75 rail, type III concrete
/// sleepers at 0.6 m, Zhai-type ballast and subgrade), FRA class 5 irregularity.
/// Stiffness and damping values are per rail seat (one rail on one sleeper) unless the
/// doc says per sleeper.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TrackParams {
    /// Rail section: `"CHN75"` (default) or `"CHN60"`; each property below overrides it.
    pub rail: RailSection,
    /// Override of the rail's Young's modulus, Pa (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_young_modulus_pa: Option<f64>,
    /// Override of the rail mass per metre, kg/m (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_mass_kg_per_m: Option<f64>,
    /// Override of the vertical-bending second moment I_y, m⁴ (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_vertical_inertia_m4: Option<f64>,
    /// Override of the lateral-bending second moment I_z, m⁴ (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_lateral_inertia_m4: Option<f64>,
    /// Override of the cross-section area, m² (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_area_m2: Option<f64>,
    /// Override of the polar second moment I_0, m⁴ (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_polar_inertia_m4: Option<f64>,
    /// Override of the torsional stiffness G K, N m²/rad (> 0). Default: from `rail`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_torsion_stiffness_nm2: Option<f64>,
    /// Override of the rail density, kg/m³ (> 0). Default: 7850.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rail_density_kg_per_m3: Option<f64>,
    /// Modal damping ratio of every rail mode (0 ..= 0.5). Default 0.001: TTB-2D's 0.1 % \[V\]
    /// (Zhai's VTCD often uses none and dissipates through the pads, parameters.md §8.3).
    pub rail_damping_ratio: f64,
    /// Distance from the rail's torsion axis (the reference point of [`crate::RailPoint`])
    /// down to the line of action of the lateral fastener force, m (≥ 0). Default 0.05 \[E\]
    /// (shear centre of a flat-bottom rail sits low in the web).
    pub rail_fastener_lever_m: f64,
    /// Rail cant (inclination towards the track centre), rad (0 ..= 0.1). Default 1/40 \[V\]
    /// (Chinese track, parameters.md §2.1). Reported for the contact geometry; the modal
    /// beam keeps the untilted section axes (a 1.4° tilt changes I_y by < 0.1 %).
    pub rail_cant_rad: f64,
    /// Track gauge, m (1.0 ..= 1.7). Default 1.435 (standard gauge).
    pub gauge_m: f64,
    /// Half the lateral distance between the two rail seats of a sleeper, m (> 0). Default
    /// 0.755 \[D\]: (1.435 m gauge + 0.075 m head width)/2, the rail centre lines.
    pub rail_seat_half_distance_m: f64,

    /// Fastener (pad) vertical stiffness per rail seat, N/m (> 0). Default 1.2e8 \[E\]
    /// (heavy-haul range 1.0–1.5e8, parameters.md §2.2).
    pub pad_vertical_stiffness_n_per_m: f64,
    /// Fastener vertical damping per rail seat, N s/m (≥ 0). Default 7.5e4 \[V\] (Zhai 2004 via TTB-2D).
    pub pad_vertical_damping_ns_per_m: f64,
    /// Fastener lateral stiffness per rail seat, N/m (> 0). Default 4e7 \[E\] (parameters.md §2.2).
    pub pad_lateral_stiffness_n_per_m: f64,
    /// Fastener lateral damping per rail seat, N s/m (≥ 0). Default 6e4 \[E\].
    pub pad_lateral_damping_ns_per_m: f64,
    /// Fastener roll stiffness between rail and sleeper per rail seat, N m/rad (> 0).
    /// Default 2.25e5 \[D from E\]: the vertical pad stiffness spread over a 0.15 m foot,
    /// k_v w²/12.
    pub pad_roll_stiffness_nm_per_rad: f64,
    /// Fastener roll damping per rail seat, N m s/rad (≥ 0). Default 140 \[D from E\]: c_v w²/12.
    pub pad_roll_damping_nms_per_rad: f64,
    /// Fastener longitudinal stiffness per rail seat (rail to sleeper, sleeper held
    /// longitudinally), N/m (> 0). Default 2e7 \[E\].
    pub pad_longitudinal_stiffness_n_per_m: f64,
    /// Fastener longitudinal damping per rail seat, N s/m (≥ 0). Default 5e4 \[E\].
    pub pad_longitudinal_damping_ns_per_m: f64,

    /// Mass of a whole sleeper, kg (> 0). Default 340 \[E\] (type III concrete). A one-rail
    /// track carries half of it per rail seat.
    pub sleeper_mass_kg: f64,
    /// Roll moment of inertia of a whole sleeper about the track axis, kg m² (> 0).
    /// Default 191.5 \[D from E\]: M L²/12 with L = 2.6 m.
    pub sleeper_roll_inertia_kgm2: f64,
    /// Sleeper spacing, m (0.3 ..= 1.2). Default 0.6 \[E\] (1 667 per km).
    pub sleeper_spacing_m: f64,
    /// Lateral ballast resistance per sleeper (sleeper to ground), N/m (> 0). Default 5e7 \[E\].
    pub ballast_lateral_stiffness_n_per_m: f64,
    /// Lateral ballast damping per sleeper, N s/m (≥ 0). Default 4e4 \[E\].
    pub ballast_lateral_damping_ns_per_m: f64,

    /// Ballast block vertical stiffness per rail seat, N/m (> 0). Default 1.8e8 \[E\]
    /// (heavy-haul range 1.5–2.4e8).
    pub ballast_stiffness_n_per_m: f64,
    /// Ballast block vertical damping per rail seat, N s/m (≥ 0). Default 5.88e4 \[V\] (Zhai 2004).
    pub ballast_damping_ns_per_m: f64,
    /// Ballast block mass per rail seat, kg (> 0). Default 600 \[E\] (range 530–680).
    pub ballast_mass_kg: f64,
    /// Shear stiffness between adjacent ballast blocks (same rail side), N/m (≥ 0).
    /// Default 7.84e7 \[C\] (Zhai 2009).
    pub ballast_shear_stiffness_n_per_m: f64,
    /// Shear damping between adjacent ballast blocks, N s/m (≥ 0). Default 8.0e4 \[C\].
    pub ballast_shear_damping_ns_per_m: f64,
    /// Subgrade stiffness under a ballast block, N/m (> 0). Default 9e7 \[E\]
    /// (range 6.5e7–1.3e8).
    pub subgrade_stiffness_n_per_m: f64,
    /// Subgrade damping under a ballast block, N s/m (≥ 0). Default 3.1e4 \[E\].
    pub subgrade_damping_ns_per_m: f64,

    /// Number of rails modelled: 2 (default) or 1 (the left rail only, each rail seat
    /// carrying half a sleeper; the vertical benchmark of issue 8).
    pub n_rails: usize,
    /// Vertical motion only (no lateral bending, torsion, longitudinal rod, sleeper
    /// lateral). Default false.
    pub vertical_only: bool,
    /// Highest rail modal frequency kept, Hz (> 0). Default 2000: above the Euler
    /// pinned-pinned frequency of CHN75 at 0.6 m (1538 Hz), so the pinned-pinned mode is
    /// represented, and 4.6 times the highest wheelset mode (434 Hz); it allows Zhai's
    /// explicit method the step 1e-4 s (see `check_time_step`). Against 3000 Hz at the same
    /// 5e-5 s step, the seed's Model-III flat case changes its per-iteration wear in orders
    /// 16–25 by 1.7 % (physics.md "Time step and convergence").
    pub cutoff_frequency_hz: f64,
    /// Track (beam) length, m: rounded up to a whole number of sleeper spacings, and raised
    /// to hold the vehicle's start position, the distance run on the beam and the end margin
    /// if shorter. Default: none, computed from the vehicle length and the distance run on
    /// the beam ([`TrackParams::track_length_m`]): the settling and pass, or
    /// `simulation.beam_window_m` with the moving beam.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_length_m: Option<f64>,
    /// Margin left free at each end of the beam beyond the vehicle, m (≥ 0). Default 20.
    pub track_end_margin_m: f64,
    /// Projection of sleeper forces on the modes: `"dst"` (default) or `"direct"`.
    pub projection: Projection,

    /// FRA irregularity class 1 ..= 6, or 0 for a perfectly smooth track. Default 5 (the seed paper).
    pub irregularity_class: u8,
    /// Seed of the irregularity generator (ChaCha8). Default 1.
    pub irregularity_seed: u64,
    /// Shortest irregularity wavelength, m (> 0). Default 1.524 (FRA validity).
    pub irregularity_min_wavelength_m: f64,
    /// Longest irregularity wavelength, m (> min). Default 304.8 (FRA validity).
    pub irregularity_max_wavelength_m: f64,
    /// Sample spacing of the irregularity table, m (> 0, ≤ min wavelength / 8). Default 0.025.
    pub irregularity_sample_m: f64,
    /// Factor on the gauge component of the irregularity (left minus right lateral; FRA or
    /// file), 0 ..= 10. Default 1: the class's gauge spectrum as it is (FRA class 5: 4.4 mm
    /// rms over 1.5–305 m, which takes the contacts into the flange roots on narrow
    /// stretches). 0 keeps both rails on the alignment (a gauge-free track).
    pub irregularity_gauge_scale: f64,
    /// Measured irregularity: CSV file with header `x_m,vertical_left_m,vertical_right_m,
    /// lateral_left_m,lateral_right_m` (any column order). Replaces the FRA generator.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub irregularity_file: Option<String>,
}

impl Default for TrackParams {
    fn default() -> Self {
        TrackParams {
            rail: RailSection::Chn75,
            rail_young_modulus_pa: None,
            rail_mass_kg_per_m: None,
            rail_vertical_inertia_m4: None,
            rail_lateral_inertia_m4: None,
            rail_area_m2: None,
            rail_polar_inertia_m4: None,
            rail_torsion_stiffness_nm2: None,
            rail_density_kg_per_m3: None,
            rail_damping_ratio: 0.001,
            rail_fastener_lever_m: 0.05,
            rail_cant_rad: 1.0 / 40.0,
            gauge_m: 1.435,
            rail_seat_half_distance_m: 0.755,
            pad_vertical_stiffness_n_per_m: 1.2e8,
            pad_vertical_damping_ns_per_m: 7.5e4,
            pad_lateral_stiffness_n_per_m: 4e7,
            pad_lateral_damping_ns_per_m: 6e4,
            pad_roll_stiffness_nm_per_rad: 2.25e5,
            pad_roll_damping_nms_per_rad: 140.0,
            pad_longitudinal_stiffness_n_per_m: 2e7,
            pad_longitudinal_damping_ns_per_m: 5e4,
            sleeper_mass_kg: 340.0,
            sleeper_roll_inertia_kgm2: 191.5,
            sleeper_spacing_m: 0.6,
            ballast_lateral_stiffness_n_per_m: 5e7,
            ballast_lateral_damping_ns_per_m: 4e4,
            ballast_stiffness_n_per_m: 1.8e8,
            ballast_damping_ns_per_m: 5.88e4,
            ballast_mass_kg: 600.0,
            ballast_shear_stiffness_n_per_m: 7.84e7,
            ballast_shear_damping_ns_per_m: 8.0e4,
            subgrade_stiffness_n_per_m: 9e7,
            subgrade_damping_ns_per_m: 3.1e4,
            n_rails: 2,
            vertical_only: false,
            cutoff_frequency_hz: 2000.0,
            track_length_m: None,
            track_end_margin_m: 20.0,
            projection: Projection::Dst,
            irregularity_class: 5,
            irregularity_seed: 1,
            irregularity_min_wavelength_m: 1.524,
            irregularity_max_wavelength_m: 304.8,
            irregularity_sample_m: 0.025,
            irregularity_gauge_scale: 1.0,
            irregularity_file: None,
        }
    }
}

impl TrackParams {
    /// The vertical benchmark track of issue 8: one rail, vertical only, 60 kg/m rail
    /// (E = 2.059e11 Pa, I = 3.217e-5 m⁴, 60.64 kg/m, no rail damping), 71.4 m with
    /// sleepers every 0.6 m; per rail seat: pad 6.5e7 N/m, 7.5e4 N s/m; half sleeper
    /// 125.5 kg; ballast 1.3775e8 N/m, 5.88e4 N s/m, 531.4 kg; subgrade 7.75e7 N/m,
    /// 3.115e4 N s/m; no shear coupling; smooth. Cut-off 2500 Hz so that Δt = 1e-4 s
    /// passes `check_time_step` (the Euler pinned-pinned frequency is 1442 Hz).
    pub fn benchmark_vertical() -> Self {
        TrackParams {
            rail: RailSection::Chn60,
            rail_young_modulus_pa: Some(2.059e11),
            rail_mass_kg_per_m: Some(60.64),
            rail_vertical_inertia_m4: Some(3.217e-5),
            rail_damping_ratio: 0.0,
            pad_vertical_stiffness_n_per_m: 6.5e7,
            pad_vertical_damping_ns_per_m: 7.5e4,
            sleeper_mass_kg: 251.0,
            sleeper_spacing_m: 0.6,
            ballast_stiffness_n_per_m: 1.3775e8,
            ballast_damping_ns_per_m: 5.88e4,
            ballast_mass_kg: 531.4,
            ballast_shear_stiffness_n_per_m: 0.0,
            ballast_shear_damping_ns_per_m: 0.0,
            subgrade_stiffness_n_per_m: 7.75e7,
            subgrade_damping_ns_per_m: 3.115e4,
            n_rails: 1,
            vertical_only: true,
            cutoff_frequency_hz: 2500.0,
            track_length_m: Some(71.4),
            irregularity_class: 0,
            ..TrackParams::default()
        }
    }

    /// The rail section properties with the overrides applied.
    pub fn rail_properties(&self) -> RailProperties {
        let mut p = self.rail.properties();
        let set = |dst: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *dst = v;
            }
        };
        set(&mut p.young_modulus_pa, self.rail_young_modulus_pa);
        set(&mut p.mass_kg_per_m, self.rail_mass_kg_per_m);
        set(&mut p.vertical_inertia_m4, self.rail_vertical_inertia_m4);
        set(&mut p.lateral_inertia_m4, self.rail_lateral_inertia_m4);
        set(&mut p.area_m2, self.rail_area_m2);
        set(&mut p.polar_inertia_m4, self.rail_polar_inertia_m4);
        set(
            &mut p.torsion_stiffness_nm2,
            self.rail_torsion_stiffness_nm2,
        );
        set(&mut p.density_kg_per_m3, self.rail_density_kg_per_m3);
        p
    }

    /// Check every value; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let opt = |key: &str, v: Option<f64>| match v {
            Some(v) => check_positive(key, v),
            None => Ok(()),
        };
        opt("rail_young_modulus_pa", self.rail_young_modulus_pa)?;
        opt("rail_mass_kg_per_m", self.rail_mass_kg_per_m)?;
        opt("rail_vertical_inertia_m4", self.rail_vertical_inertia_m4)?;
        opt("rail_lateral_inertia_m4", self.rail_lateral_inertia_m4)?;
        opt("rail_area_m2", self.rail_area_m2)?;
        opt("rail_polar_inertia_m4", self.rail_polar_inertia_m4)?;
        opt(
            "rail_torsion_stiffness_nm2",
            self.rail_torsion_stiffness_nm2,
        )?;
        opt("rail_density_kg_per_m3", self.rail_density_kg_per_m3)?;
        check_range("rail_damping_ratio", self.rail_damping_ratio, 0.0, 0.5)?;
        check_range(
            "rail_fastener_lever_m",
            self.rail_fastener_lever_m,
            0.0,
            0.3,
        )?;
        check_range("rail_cant_rad", self.rail_cant_rad, 0.0, 0.1)?;
        check_range("gauge_m", self.gauge_m, 1.0, 1.7)?;
        check_positive("rail_seat_half_distance_m", self.rail_seat_half_distance_m)?;
        check_positive(
            "pad_vertical_stiffness_n_per_m",
            self.pad_vertical_stiffness_n_per_m,
        )?;
        check_non_negative(
            "pad_vertical_damping_ns_per_m",
            self.pad_vertical_damping_ns_per_m,
        )?;
        check_positive(
            "pad_lateral_stiffness_n_per_m",
            self.pad_lateral_stiffness_n_per_m,
        )?;
        check_non_negative(
            "pad_lateral_damping_ns_per_m",
            self.pad_lateral_damping_ns_per_m,
        )?;
        check_positive(
            "pad_roll_stiffness_nm_per_rad",
            self.pad_roll_stiffness_nm_per_rad,
        )?;
        check_non_negative(
            "pad_roll_damping_nms_per_rad",
            self.pad_roll_damping_nms_per_rad,
        )?;
        check_positive(
            "pad_longitudinal_stiffness_n_per_m",
            self.pad_longitudinal_stiffness_n_per_m,
        )?;
        check_non_negative(
            "pad_longitudinal_damping_ns_per_m",
            self.pad_longitudinal_damping_ns_per_m,
        )?;
        check_positive("sleeper_mass_kg", self.sleeper_mass_kg)?;
        check_positive("sleeper_roll_inertia_kgm2", self.sleeper_roll_inertia_kgm2)?;
        check_range("sleeper_spacing_m", self.sleeper_spacing_m, 0.3, 1.2)?;
        check_positive(
            "ballast_lateral_stiffness_n_per_m",
            self.ballast_lateral_stiffness_n_per_m,
        )?;
        check_non_negative(
            "ballast_lateral_damping_ns_per_m",
            self.ballast_lateral_damping_ns_per_m,
        )?;
        check_positive("ballast_stiffness_n_per_m", self.ballast_stiffness_n_per_m)?;
        check_non_negative("ballast_damping_ns_per_m", self.ballast_damping_ns_per_m)?;
        check_positive("ballast_mass_kg", self.ballast_mass_kg)?;
        check_non_negative(
            "ballast_shear_stiffness_n_per_m",
            self.ballast_shear_stiffness_n_per_m,
        )?;
        check_non_negative(
            "ballast_shear_damping_ns_per_m",
            self.ballast_shear_damping_ns_per_m,
        )?;
        check_positive(
            "subgrade_stiffness_n_per_m",
            self.subgrade_stiffness_n_per_m,
        )?;
        check_non_negative("subgrade_damping_ns_per_m", self.subgrade_damping_ns_per_m)?;
        if !(1..=2).contains(&self.n_rails) {
            return Err(ParamError::new("n_rails", self.n_rails, "1 or 2"));
        }
        if self.n_rails == 1 && !self.vertical_only {
            return Err(ParamError::new(
                "n_rails",
                self.n_rails,
                "2 unless vertical_only = true (one rail is a vertical model)",
            ));
        }
        check_range("cutoff_frequency_hz", self.cutoff_frequency_hz, 1.0, 1.0e5)?;
        if let Some(l) = self.track_length_m {
            check_positive("track_length_m", l)?;
            if l < 4.0 * self.sleeper_spacing_m {
                return Err(ParamError::new(
                    "track_length_m",
                    l,
                    format!(">= 4 sleeper spacings ({} m)", 4.0 * self.sleeper_spacing_m),
                ));
            }
        }
        check_non_negative("track_end_margin_m", self.track_end_margin_m)?;
        if self.irregularity_class > 6 {
            return Err(ParamError::new(
                "irregularity_class",
                self.irregularity_class,
                "0 (smooth) ..= 6",
            ));
        }
        check_positive(
            "irregularity_min_wavelength_m",
            self.irregularity_min_wavelength_m,
        )?;
        if !(self.irregularity_max_wavelength_m.is_finite()
            && self.irregularity_max_wavelength_m > self.irregularity_min_wavelength_m)
        {
            return Err(ParamError::new(
                "irregularity_max_wavelength_m",
                self.irregularity_max_wavelength_m,
                format!(
                    "a finite value > irregularity_min_wavelength_m ({})",
                    self.irregularity_min_wavelength_m
                ),
            ));
        }
        check_range(
            "irregularity_sample_m",
            self.irregularity_sample_m,
            1e-4,
            self.irregularity_min_wavelength_m / 8.0,
        )?;
        check_range(
            "irregularity_gauge_scale",
            self.irregularity_gauge_scale,
            0.0,
            10.0,
        )?;
        Ok(())
    }

    /// Beam length for a vehicle of `vehicle_length_m` (first to last wheel, m) that
    /// travels `distance_m`: the configured `track_length_m` if set (an error if it cannot
    /// hold the vehicle and its run with one sleeper spacing at each end) rounded to a
    /// whole number of sleeper spacings; otherwise vehicle + distance + 2 ×
    /// `track_end_margin_m`, rounded up to a whole number S of spacings with S 7-smooth
    /// (prime factors ≤ 7, for a fast DST).
    pub fn track_length_m(
        &self,
        vehicle_length_m: f64,
        distance_m: f64,
    ) -> Result<f64, ParamError> {
        check_non_negative("vehicle_length_m", vehicle_length_m)?;
        check_non_negative("distance_m", distance_m)?;
        let s = self.sleeper_spacing_m;
        let needed = vehicle_length_m + distance_m + 2.0 * s;
        let raw = match self.track_length_m {
            Some(l) => {
                if l < needed {
                    return Err(ParamError::new(
                        "track_length_m",
                        l,
                        format!(
                            ">= {needed:.3} m (vehicle {vehicle_length_m} m + distance {distance_m} m + one sleeper spacing at each end)"
                        ),
                    ));
                }
                l
            }
            None => {
                let raw = vehicle_length_m + distance_m + 2.0 * self.track_end_margin_m.max(s);
                // round the number of spans up to a 7-smooth number: the DST's FFT of
                // length 2S is then fast (a prime S costs several times more)
                return Ok(next_smooth(whole_spacings(raw, s)) as f64 * s);
            }
        };
        Ok(whole_spacings(raw, s) as f64 * s)
    }
}

/// The smallest n' ≥ n whose prime factors are all ≤ 7.
pub fn next_smooth(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2usize, 3, 5, 7] {
            while r % p == 0 {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// The smallest even 7-smooth number ≥ `n`: a span count whose sine transform is a real
/// FFT of length S with only small radices (an odd S needs length 2S, a large prime factor
/// a slow butterfly: S = 184 = 8·23 cost 8 % of a Model-III step in its 23-point butterfly).
pub fn next_even_smooth(n: usize) -> usize {
    let mut m = next_smooth(n.max(2));
    while m % 2 == 1 {
        m = next_smooth(m + 1);
    }
    m
}

/// Number of whole spacings `s` in `length` (rounded to the nearest when within 1e-9
/// relative, else up), at least 4.
pub(crate) fn whole_spacings(length: f64, s: f64) -> usize {
    let r = length / s;
    let n = if (r - r.round()).abs() < 1e-9 * r.max(1.0) {
        r.round()
    } else {
        r.ceil()
    };
    (n as usize).max(4)
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_roundtrip() {
        let p = TrackParams::default();
        p.validate().unwrap();
        TrackParams::benchmark_vertical().validate().unwrap();
        let s = serde_json::to_string(&p).unwrap();
        let q: TrackParams = serde_json::from_str(&s).unwrap();
        assert_eq!(p, q);
        let r: TrackParams =
            serde_json::from_str(r#"{"rail":"CHN60","rail_mass_kg_per_m":61.0}"#).unwrap();
        assert_eq!(r.rail_properties().mass_kg_per_m, 61.0);
        assert_eq!(r.rail_properties().vertical_inertia_m4, 3.217e-5);
        assert!(serde_json::from_str::<TrackParams>(r#"{"bogus":1}"#).is_err());
    }

    #[test]
    fn bad_input_names_the_key() {
        let mut p = TrackParams::default();
        p.pad_vertical_stiffness_n_per_m = -1.0;
        assert_eq!(
            p.validate().unwrap_err().key,
            "pad_vertical_stiffness_n_per_m"
        );
        let mut p = TrackParams::default();
        p.sleeper_mass_kg = 0.0;
        assert_eq!(p.validate().unwrap_err().key, "sleeper_mass_kg");
        let mut p = TrackParams::default();
        p.sleeper_spacing_m = 0.0;
        assert_eq!(p.validate().unwrap_err().key, "sleeper_spacing_m");
        let mut p = TrackParams::default();
        p.rail_mass_kg_per_m = Some(-60.0);
        assert_eq!(p.validate().unwrap_err().key, "rail_mass_kg_per_m");
        let mut p = TrackParams::default();
        p.irregularity_class = 7;
        assert_eq!(p.validate().unwrap_err().key, "irregularity_class");
        let mut p = TrackParams::default();
        p.track_length_m = Some(10.0);
        let e = p.track_length_m(18.0, 5.0).unwrap_err();
        assert_eq!(e.key, "track_length_m");
    }

    #[test]
    fn track_length_is_whole_spacings() {
        let p = TrackParams::default();
        let l = p.track_length_m(15.0, 50.0).unwrap();
        let n = l / 0.6;
        assert!((n - n.round()).abs() < 1e-9 && l >= 105.0, "{l}");
        assert_eq!(next_smooth(n.round() as usize), n.round() as usize);
        assert_eq!(next_smooth(167), 168);
        assert_eq!(next_smooth(121), 125);
        // even and 7-smooth: 184 = 8·23 → 189 is odd → 192
        assert_eq!(next_even_smooth(184), 192);
        assert_eq!(next_even_smooth(125), 126);
        assert_eq!(next_even_smooth(168), 168);
        let b = TrackParams::benchmark_vertical();
        assert!((b.track_length_m(0.0, 31.0).unwrap() - 71.4).abs() < 1e-9);
    }
}
