//! Parameter structs of the locomotive (`[vehicle]`) and the wheelset (`[wheelset]`).
//!
//! Every default comes from `reference/parameters.md` §1.2 (locomotive) and §8
//! (wheelset); the tag in brackets says how far it can be trusted:
//! **\[V\]** verified in a public source, **\[C\]** literature value not checked against
//! the source, **\[D\]** derived, **\[E\]** engineering estimate.

use polywear_common::{check_non_negative, check_positive, check_range, ParamError};
use serde::{Deserialize, Serialize};

use crate::wheelset_fe::WheelsetFeParams;

/// Mass and principal inertias of one rigid body.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RigidBodyParams {
    /// Mass, kg (allowed 1 ..= 1e6).
    pub mass_kg: f64,
    /// Principal moments of inertia about the body's x (roll), y (pitch) and z (yaw)
    /// axes through its centre of gravity, kg m² (each allowed 1e-3 ..= 1e8).
    pub inertia_kg_m2: [f64; 3],
}

impl Default for RigidBodyParams {
    fn default() -> Self {
        RigidBodyParams {
            mass_kg: 1000.0,
            inertia_kg_m2: [100.0, 100.0, 100.0],
        }
    }
}

impl RigidBodyParams {
    fn new(mass_kg: f64, inertia_kg_m2: [f64; 3]) -> Self {
        RigidBodyParams {
            mass_kg,
            inertia_kg_m2,
        }
    }

    /// Check the ranges; `key` prefixes the field names.
    pub fn validate_as(&self, key: &str) -> Result<(), ParamError> {
        check_range(&format!("{key}.mass_kg"), self.mass_kg, 1.0, 1e6)?;
        for (i, v) in self.inertia_kg_m2.iter().enumerate() {
            check_range(&format!("{key}.inertia_kg_m2[{i}]"), *v, 1e-3, 1e8)?;
        }
        Ok(())
    }
}

/// A linear spring-damper element acting in the three track-frame directions
/// (x longitudinal, y lateral, z vertical) between two attachment points.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SpringDamperParams {
    /// Stiffness in x, y, z, N/m (each allowed 0 ..= 1e11).
    pub stiffness_n_per_m: [f64; 3],
    /// Viscous damping in x, y, z, N s/m (each allowed 0 ..= 1e8).
    pub damping_ns_per_m: [f64; 3],
}

impl Default for SpringDamperParams {
    fn default() -> Self {
        SpringDamperParams {
            stiffness_n_per_m: [0.0; 3],
            damping_ns_per_m: [0.0; 3],
        }
    }
}

impl SpringDamperParams {
    fn new(k: [f64; 3], c: [f64; 3]) -> Self {
        SpringDamperParams {
            stiffness_n_per_m: k,
            damping_ns_per_m: c,
        }
    }

    /// Check the ranges; `key` prefixes the field names. `need_vertical` demands a
    /// strictly positive vertical stiffness (elements that carry the weight).
    pub fn validate_as(&self, key: &str, need_vertical: bool) -> Result<(), ParamError> {
        for (i, v) in self.stiffness_n_per_m.iter().enumerate() {
            check_range(&format!("{key}.stiffness_n_per_m[{i}]"), *v, 0.0, 1e11)?;
        }
        for (i, v) in self.damping_ns_per_m.iter().enumerate() {
            check_range(&format!("{key}.damping_ns_per_m[{i}]"), *v, 0.0, 1e8)?;
        }
        if need_vertical && self.stiffness_n_per_m[2] <= 0.0 {
            return Err(ParamError::new(
                format!("{key}.stiffness_n_per_m[2]"),
                self.stiffness_n_per_m[2],
                "> 0 (this element carries the weight)",
            ));
        }
        Ok(())
    }
}

/// Geometry of the locomotive. Lengths in m; the vehicle frame has its origin on the
/// rail plane under the carbody centre, x forward, y left, z up.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LocomotiveGeometry {
    /// Semi-distance of the bogie centres l_c, m. Default 4.5 (HXD1, 9.0 m) \[V\].
    /// Allowed 1 ..= 15.
    pub bogie_semi_distance_m: f64,
    /// Semi-wheelbase of a bogie l_t, m. Default 1.4 (HXD1, 2.8 m) \[V\]. Allowed 0.5 ..= 3.
    pub semi_wheelbase_m: f64,
    /// Lateral semi-span of the primary springs d_p (axle-box springs over the
    /// journals), m. Default 1.0 \[E\]. Allowed 0.5 ..= 1.5.
    pub primary_lateral_semi_span_m: f64,
    /// Lateral semi-span of the secondary springs d_s, m. Default 1.0 \[E\]. Allowed 0.3 ..= 1.6.
    pub secondary_lateral_semi_span_m: f64,
    /// Longitudinal semi-span of the two flexicoil springs on one side of a bogie
    /// (4 per bogie), m. Default 0.5 \[E\]. Allowed 0 ..= 2.
    pub secondary_longitudinal_semi_span_m: f64,
    /// Height of the secondary springs' acting point above the rail, m. Default 1.2 \[E\].
    /// Allowed 0.5 ..= 2.5.
    pub secondary_height_m: f64,
    /// Height of the carbody centre of gravity above the rail, m. Default 1.8 \[E\].
    /// Allowed 0.8 ..= 3.
    pub carbody_cg_height_m: f64,
    /// Height of the bogie-frame centre of gravity above the rail, m. Default 0.8 \[E\].
    /// Allowed 0.5 ..= 1.5.
    pub bogie_cg_height_m: f64,
    /// Height of the (low-position) traction rod above the rail, m. Default 0.5 \[E\].
    /// Allowed 0.2 ..= 1.5.
    pub traction_rod_height_m: f64,
    /// Length of the traction rod between its bushings, m (the rod runs from the bogie
    /// centre towards the vehicle centre). Default 1.2 \[E\]. Allowed 0.3 ..= 3.
    pub traction_rod_length_m: f64,
    /// Longitudinal distance from the axle to the traction motor's centre of gravity
    /// (towards the bogie centre), m. Default 0.45 \[E\]. Allowed 0.1 ..= 1.2.
    pub motor_cg_offset_m: f64,
    /// Longitudinal distance from the axle to the motor's nose suspender, m (towards the
    /// bogie centre). Default 0.9 \[E\]. Allowed 0.2 ..= 1.4 and > `motor_cg_offset_m`.
    pub motor_nose_offset_m: f64,
    /// Lateral semi-span of the two axle-hung bearings of a motor about the gear seat, m.
    /// Default 0.3 \[E\]. Allowed 0.05 ..= 0.6.
    pub motor_bearing_semi_span_m: f64,
}

impl Default for LocomotiveGeometry {
    fn default() -> Self {
        LocomotiveGeometry {
            bogie_semi_distance_m: 4.5,
            semi_wheelbase_m: 1.4,
            primary_lateral_semi_span_m: 1.0,
            secondary_lateral_semi_span_m: 1.0,
            secondary_longitudinal_semi_span_m: 0.5,
            secondary_height_m: 1.2,
            carbody_cg_height_m: 1.8,
            bogie_cg_height_m: 0.8,
            traction_rod_height_m: 0.5,
            traction_rod_length_m: 1.2,
            motor_cg_offset_m: 0.45,
            motor_nose_offset_m: 0.9,
            motor_bearing_semi_span_m: 0.3,
        }
    }
}

impl LocomotiveGeometry {
    /// Check the ranges of every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        let g = "geometry";
        check_range(
            &format!("{g}.bogie_semi_distance_m"),
            self.bogie_semi_distance_m,
            1.0,
            15.0,
        )?;
        check_range(
            &format!("{g}.semi_wheelbase_m"),
            self.semi_wheelbase_m,
            0.5,
            3.0,
        )?;
        check_range(
            &format!("{g}.primary_lateral_semi_span_m"),
            self.primary_lateral_semi_span_m,
            0.5,
            1.5,
        )?;
        check_range(
            &format!("{g}.secondary_lateral_semi_span_m"),
            self.secondary_lateral_semi_span_m,
            0.3,
            1.6,
        )?;
        check_range(
            &format!("{g}.secondary_longitudinal_semi_span_m"),
            self.secondary_longitudinal_semi_span_m,
            0.0,
            2.0,
        )?;
        check_range(
            &format!("{g}.secondary_height_m"),
            self.secondary_height_m,
            0.5,
            2.5,
        )?;
        check_range(
            &format!("{g}.carbody_cg_height_m"),
            self.carbody_cg_height_m,
            0.8,
            3.0,
        )?;
        check_range(
            &format!("{g}.bogie_cg_height_m"),
            self.bogie_cg_height_m,
            0.5,
            1.5,
        )?;
        check_range(
            &format!("{g}.traction_rod_height_m"),
            self.traction_rod_height_m,
            0.2,
            1.5,
        )?;
        check_range(
            &format!("{g}.traction_rod_length_m"),
            self.traction_rod_length_m,
            0.3,
            3.0,
        )?;
        check_range(
            &format!("{g}.motor_cg_offset_m"),
            self.motor_cg_offset_m,
            0.1,
            1.2,
        )?;
        check_range(
            &format!("{g}.motor_nose_offset_m"),
            self.motor_nose_offset_m,
            0.2,
            1.4,
        )?;
        if self.motor_nose_offset_m <= self.motor_cg_offset_m {
            return Err(ParamError::new(
                format!("{g}.motor_nose_offset_m"),
                self.motor_nose_offset_m,
                format!("> motor_cg_offset_m = {}", self.motor_cg_offset_m),
            ));
        }
        check_range(
            &format!("{g}.motor_bearing_semi_span_m"),
            self.motor_bearing_semi_span_m,
            0.05,
            0.6,
        )?;
        if self.semi_wheelbase_m >= self.bogie_semi_distance_m {
            return Err(ParamError::new(
                format!("{g}.semi_wheelbase_m"),
                self.semi_wheelbase_m,
                format!("< bogie_semi_distance_m = {}", self.bogie_semi_distance_m),
            ));
        }
        Ok(())
    }
}

/// Optional train of wagons behind the locomotive: single masses in a longitudinal
/// chain (x only), the first coupled to the carbody's x motion.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct WagonParams {
    /// Number of wagons, default 0 (the seed's runs have none). Allowed 0 ..= 500.
    pub count: usize,
    /// Mass of one wagon, kg. Default 100 000 (4 axles at 25 t) \[E\]. Allowed 1e3 ..= 2e5.
    pub mass_kg: f64,
    /// Coupler (draft gear) stiffness, N/m. Default 2e7 \[E\]. Allowed 1e5 ..= 1e10.
    pub coupler_stiffness_n_per_m: f64,
    /// Coupler damping, N s/m. Default 1e5 \[E\]. Allowed 0 ..= 1e8.
    pub coupler_damping_ns_per_m: f64,
}

impl Default for WagonParams {
    fn default() -> Self {
        WagonParams {
            count: 0,
            mass_kg: 100_000.0,
            coupler_stiffness_n_per_m: 2e7,
            coupler_damping_ns_per_m: 1e5,
        }
    }
}

/// Locomotive parameters: scenario section `[vehicle]`.
///
/// Defaults: the 100 t Bo-Bo (25 t axle load, HXD1/HXD2 type) of
/// `reference/parameters.md` §1.2. Masses, inertias and stiffnesses there are **\[E\]**
/// (engineering estimates: the HXD values are not public); the geometry (bogie
/// distance, wheelbase) is **\[V\]**.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LocomotiveParams {
    /// Carbody incl. equipment and ballast: 65 000 kg, inertias (1.2e5, 2.2e6, 2.1e6) kg m² \[E\].
    pub carbody: RigidBodyParams,
    /// One bogie frame (2): 6 000 kg, (3.5e3, 6.0e3, 9.0e3) kg m² \[E\].
    pub bogie: RigidBodyParams,
    /// One wheelset incl. gear wheel (4): 2 800 kg, (1.3e3, 2.4e2 spin, 1.3e3) kg m² \[E\].
    pub wheelset: RigidBodyParams,
    /// One traction motor with gearbox (4): 2 500 kg, (3e2, 3e2, 3e2) kg m² \[E\].
    pub motor: RigidBodyParams,
    /// One traction rod (2), a light link body: 80 kg, (0.5, 10, 10) kg m² \[E\].
    pub traction_rod: RigidBodyParams,
    /// Primary suspension, per axle box (8): k = (15e6, 5e6, 1.4e6) N/m,
    /// c = (0, 0, 30e3) N s/m (vertical damper, 20–40e3) \[E\].
    pub primary: SpringDamperParams,
    /// Secondary suspension, per flexicoil spring (4 per bogie): k = (0.15e6, 0.15e6,
    /// 0.7e6) N/m, c = (0, 40e3, 40e3) N s/m \[E\].
    pub secondary: SpringDamperParams,
    /// Bushing at each end of a traction rod (two in series): k = (20e6, 20e6, 20e6) N/m,
    /// so the rod's axial stiffness is 10e6 N/m (parameters.md: 10e6, range 5–25e6) \[E\];
    /// c = (2e3, 2e3, 2e3) N s/m \[E\] (rubber loss).
    pub traction_rod_bushing: SpringDamperParams,
    /// Torsional stiffness of each rod bushing about the rod axis, N m/rad. Default 1e4 \[E\];
    /// it only keeps the rod's own roll from being free. Allowed 1 ..= 1e8.
    pub traction_rod_bushing_torsion_nm_per_rad: f64,
    /// Motor nose suspender (hanger) to the bogie frame, one per motor:
    /// k = (0, 0, 6e6) N/m, c = (0, 0, 15e3) N s/m \[E\].
    pub motor_nose: SpringDamperParams,
    /// Each of the two axle-hung bearings of a motor: k = (1e9, 1e9, 1e9) N/m, no damping \[E\].
    pub motor_bearing: SpringDamperParams,
    /// Geometry.
    pub geometry: LocomotiveGeometry,
    /// Traction (> 0) or braking (< 0) torque on each wheelset (1..4 from the front),
    /// N m, about +y (the sense of the nominal rolling); the reaction acts on that
    /// wheelset's motor. Default 0 (as in the seed). Allowed −2e5 ..= 2e5 each. Nothing
    /// holds the speed: unless a train (`wagons`) balances the torques the locomotive
    /// accelerates or decelerates (20 kN m on each wheelset: 13 % over a 10-revolution
    /// pass, 0.5 % with 50 wagons), and a pass whose speed drifts by more than 1 % warns.
    pub traction_torque_nm: [f64; 4],
    /// Optional wagons (none by default).
    pub wagons: WagonParams,
}

impl Default for LocomotiveParams {
    fn default() -> Self {
        LocomotiveParams {
            carbody: RigidBodyParams::new(65_000.0, [1.2e5, 2.2e6, 2.1e6]),
            bogie: RigidBodyParams::new(6_000.0, [3.5e3, 6.0e3, 9.0e3]),
            wheelset: RigidBodyParams::new(2_800.0, [1.3e3, 2.4e2, 1.3e3]),
            motor: RigidBodyParams::new(2_500.0, [3.0e2, 3.0e2, 3.0e2]),
            traction_rod: RigidBodyParams::new(80.0, [0.5, 10.0, 10.0]),
            primary: SpringDamperParams::new([15e6, 5e6, 1.4e6], [0.0, 0.0, 30e3]),
            secondary: SpringDamperParams::new([0.15e6, 0.15e6, 0.7e6], [0.0, 40e3, 40e3]),
            traction_rod_bushing: SpringDamperParams::new([20e6; 3], [2e3; 3]),
            traction_rod_bushing_torsion_nm_per_rad: 1e4,
            motor_nose: SpringDamperParams::new([0.0, 0.0, 6e6], [0.0, 0.0, 15e3]),
            motor_bearing: SpringDamperParams::new([1e9; 3], [0.0; 3]),
            geometry: LocomotiveGeometry::default(),
            traction_torque_nm: [0.0; 4],
            wagons: WagonParams::default(),
        }
    }
}

impl LocomotiveParams {
    /// Check every parameter against its physical range. The error key is the field
    /// path inside `[vehicle]` (e.g. `primary.stiffness_n_per_m[2]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.carbody.validate_as("carbody")?;
        self.bogie.validate_as("bogie")?;
        self.wheelset.validate_as("wheelset")?;
        self.motor.validate_as("motor")?;
        self.traction_rod.validate_as("traction_rod")?;
        self.primary.validate_as("primary", true)?;
        self.secondary.validate_as("secondary", true)?;
        self.traction_rod_bushing
            .validate_as("traction_rod_bushing", false)?;
        for (i, k) in self
            .traction_rod_bushing
            .stiffness_n_per_m
            .iter()
            .enumerate()
        {
            check_positive(&format!("traction_rod_bushing.stiffness_n_per_m[{i}]"), *k)?;
        }
        check_range(
            "traction_rod_bushing_torsion_nm_per_rad",
            self.traction_rod_bushing_torsion_nm_per_rad,
            1.0,
            1e8,
        )?;
        self.motor_nose.validate_as("motor_nose", true)?;
        self.motor_bearing.validate_as("motor_bearing", false)?;
        for (i, k) in self.motor_bearing.stiffness_n_per_m.iter().enumerate() {
            check_positive(&format!("motor_bearing.stiffness_n_per_m[{i}]"), *k)?;
        }
        for i in 0..2 {
            check_positive(
                &format!("primary.stiffness_n_per_m[{i}]"),
                self.primary.stiffness_n_per_m[i],
            )?;
            check_positive(
                &format!("secondary.stiffness_n_per_m[{i}]"),
                self.secondary.stiffness_n_per_m[i],
            )?;
        }
        self.geometry.validate()?;
        for (i, t) in self.traction_torque_nm.iter().enumerate() {
            check_range(&format!("traction_torque_nm[{i}]"), *t, -2e5, 2e5)?;
        }
        let w = &self.wagons;
        if w.count > 500 {
            return Err(ParamError::new("wagons.count", w.count, "0 ..= 500"));
        }
        check_range("wagons.mass_kg", w.mass_kg, 1e3, 2e5)?;
        check_range(
            "wagons.coupler_stiffness_n_per_m",
            w.coupler_stiffness_n_per_m,
            1e5,
            1e10,
        )?;
        check_range(
            "wagons.coupler_damping_ns_per_m",
            w.coupler_damping_ns_per_m,
            0.0,
            1e8,
        )?;
        Ok(())
    }

    /// Total mass of the locomotive (without wagons), kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.carbody.mass_kg
            + 2.0 * self.bogie.mass_kg
            + 2.0 * self.traction_rod.mass_kg
            + 4.0 * self.motor.mass_kg
            + 4.0 * self.wheelset.mass_kg
    }
}

/// Wheelset parameters: scenario section `[wheelset]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct WheelsetParams {
    /// Nominal wheel circumference, m. Default 3.927 (1.25 m wheel, HXD1) \[V\]; the nominal
    /// rolling radius is `circumference_m / 2π`. Allowed 2.0 ..= 4.5.
    pub circumference_m: f64,
    /// Semi-distance of the nominal rolling circles b, m. Default 0.7465 (1 493 mm) \[C\].
    /// Allowed 0.5 ..= 1.0.
    pub rolling_circle_semi_distance_m: f64,
    /// Lateral position of the journal centres (primary springs act there), m.
    /// Default 1.0 \[E\]. Allowed 0.6 ..= 1.5.
    pub journal_semi_distance_m: f64,
    /// Lateral position of the gear seat (motor axle-hung bearings act about it), m,
    /// positive to the left. Default 0.40 \[E\]. Allowed −0.7 ..= 0.7.
    pub gear_position_m: f64,
    /// Optional modal file (CONTRACT.md format) to use instead of the built-in FE model.
    pub modes_file: Option<String>,
    /// Modal damping ratio ζ of every flexible mode that does not carry its own in the
    /// modal file. Default **0.02**: parameters.md §8.3 recommends 0.02 from the usual
    /// 0.01–0.02 range [C/E]; the 0.01 in CONTRACT.md is an example scenario value, not a
    /// default. Allowed 0 ..= 0.2.
    pub modal_damping_ratio: f64,
    /// Highest modal frequency kept, Hz. Default 434 (the seed keeps 12 modes up to
    /// 434 Hz) [V, seed]. Allowed 1 ..= 5000.
    pub max_mode_frequency_hz: f64,
    /// The built-in finite-element wheelset (used when `modes_file` is not given).
    pub fe: WheelsetFeParams,
}

impl Default for WheelsetParams {
    fn default() -> Self {
        WheelsetParams {
            circumference_m: 3.927,
            rolling_circle_semi_distance_m: 0.7465,
            journal_semi_distance_m: 1.0,
            gear_position_m: 0.40,
            modes_file: None,
            modal_damping_ratio: 0.02,
            max_mode_frequency_hz: 434.0,
            fe: WheelsetFeParams::default(),
        }
    }
}

impl WheelsetParams {
    /// Check every parameter against its range (keys relative to `[wheelset]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("circumference_m", self.circumference_m, 2.0, 4.5)?;
        check_range(
            "rolling_circle_semi_distance_m",
            self.rolling_circle_semi_distance_m,
            0.5,
            1.0,
        )?;
        check_range(
            "journal_semi_distance_m",
            self.journal_semi_distance_m,
            0.6,
            1.5,
        )?;
        check_range("gear_position_m", self.gear_position_m, -0.7, 0.7)?;
        check_range("modal_damping_ratio", self.modal_damping_ratio, 0.0, 0.2)?;
        check_range(
            "max_mode_frequency_hz",
            self.max_mode_frequency_hz,
            1.0,
            5000.0,
        )?;
        check_non_negative("max_mode_frequency_hz", self.max_mode_frequency_hz)?;
        if let Some(p) = &self.modes_file {
            if p.trim().is_empty() {
                return Err(ParamError::new("modes_file", "\"\"", "a non-empty path"));
            }
        }
        self.fe.validate().map_err(|e| e.prefixed("fe"))?;
        Ok(())
    }

    /// Nominal rolling radius r₀ = C / 2π, m.
    pub fn rolling_radius_m(&self) -> f64 {
        self.circumference_m / (2.0 * std::f64::consts::PI)
    }
}
