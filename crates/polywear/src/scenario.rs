//! The scenario: one simulation described in TOML (CONTRACT.md "Scenarios").
//!
//! Every key has a documented default, so a scenario may be nearly empty; unknown keys are
//! errors. Sections owned by the physics crates are their parameter structs
//! (`[track]` → `polywear_track`, `[vehicle]`/`[wheelset]` → `polywear_vehicle`, ...).

use polywear_common::{check_positive, check_range, ParamError};
use serde::{Deserialize, Serialize};

/// Which parts of the wheel/rail system are flexible (seed §2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Flexibility {
    /// Model-I: flexible wheelset (modal), rigid rails on a lumped-parameter track.
    I,
    /// Model-II: rigid wheelset, rails as modal beams on discrete sleepers and ballast.
    II,
    /// Model-III: both flexible (the seed's reference model).
    #[default]
    III,
}

impl Flexibility {
    /// `true` when the wheelsets are flexible (Model-I and -III).
    pub fn flexible_wheelset(self) -> bool {
        matches!(self, Flexibility::I | Flexibility::III)
    }
    /// `true` when the rails are modal beams (Model-II and -III).
    pub fn flexible_rails(self) -> bool {
        matches!(self, Flexibility::II | Flexibility::III)
    }
}

/// The vehicle that runs on the track.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum VehicleKind {
    /// The Bo-Bo heavy-haul locomotive (seed §2.2.1).
    #[default]
    Locomotive,
    /// A quarter vehicle (one wheel, vertical only) for the vertical benchmark.
    Quarter,
}

/// `[model]`: the model variant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSection {
    /// `"I"`, `"II"` or `"III"` (default `"III"`).
    pub flexibility: Flexibility,
    /// `"locomotive"` (default) or `"quarter"` (vertical benchmark).
    pub vehicle: VehicleKind,
}

impl Default for ModelSection {
    fn default() -> Self {
        ModelSection {
            flexibility: Flexibility::III,
            vehicle: VehicleKind::Locomotive,
        }
    }
}

/// One speed class of an operation's speed distribution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedShare {
    /// Speed of the class, km/h. Allowed 1–200.
    pub speed_kmh: f64,
    /// Share of the mileage run in this class (the shares are normalised to sum to 1).
    pub mileage_fraction: f64,
}

/// `[operation]`: how the train runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OperationSection {
    /// Constant running speed, km/h (default 70, the seed's flat study). Allowed 1–200.
    pub speed_kmh: f64,
    /// Wheel/rail friction coefficient (default 0.55, seed §3.1: dry). Allowed 0.01–1.
    pub friction: f64,
    /// Optional speed distribution (default empty: every mileage at `speed_kmh`): each
    /// iteration's mileage is split over these classes by their mileage fraction, one
    /// dynamics pass per class, so that operation strategies (`polywear field
    /// distribution --toml` prints this list) can be compared as predicted growth.
    pub speed_distribution: Vec<SpeedShare>,
}

impl Default for OperationSection {
    fn default() -> Self {
        OperationSection {
            speed_kmh: 70.0,
            friction: 0.55,
            speed_distribution: Vec::new(),
        }
    }
}

impl OperationSection {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("speed_kmh", self.speed_kmh, 1.0, 200.0)?;
        check_range("friction", self.friction, 0.01, 1.0)?;
        for (i, c) in self.speed_distribution.iter().enumerate() {
            check_range(
                &format!("speed_distribution[{i}].speed_kmh"),
                c.speed_kmh,
                1.0,
                200.0,
            )?;
            check_range(
                &format!("speed_distribution[{i}].mileage_fraction"),
                c.mileage_fraction,
                0.0,
                1.0,
            )?;
        }
        if !self.speed_distribution.is_empty() {
            let sum: f64 = self
                .speed_distribution
                .iter()
                .map(|c| c.mileage_fraction)
                .sum();
            if sum.is_nan() || sum <= 0.0 {
                return Err(ParamError::new(
                    "speed_distribution",
                    sum,
                    "mileage fractions with a positive sum",
                ));
            }
        }
        Ok(())
    }

    /// The speed classes of a pass: `(speed_kmh, mileage fraction)`, fractions summing to 1.
    pub fn speed_classes(&self) -> Vec<(f64, f64)> {
        if self.speed_distribution.is_empty() {
            return vec![(self.speed_kmh, 1.0)];
        }
        let sum: f64 = self
            .speed_distribution
            .iter()
            .map(|c| c.mileage_fraction)
            .sum();
        self.speed_distribution
            .iter()
            .filter(|c| c.mileage_fraction > 0.0)
            .map(|c| (c.speed_kmh, c.mileage_fraction / sum))
            .collect()
    }
    /// Speed in m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }
}

/// `[output]`: what is written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSection {
    /// Highest harmonic order analysed and written (default 40). Allowed 1–500.
    pub max_order: usize,
    /// Channels to record (CONTRACT.md names, or `"all"`); empty: none for `run`, a
    /// standard set for `simulate`.
    pub channels: Vec<String>,
    /// Points written in each `polygon.csv` (default 1024; at least 1000).
    pub polygon_points: usize,
    /// Write `plots/*.svg` and `report.html` (default true).
    pub plots: bool,
    /// The wheel whose polygon and spectrum are written to `polygon.csv`, `spectrum.csv`
    /// and `evolution.csv` (default `"1l"`: the leading wheelset's left wheel; every wheel is
    /// in `polygon_wheels.csv`). `<wheelset 1-4><l|r>`.
    pub report_wheel: String,
    /// Lowest order considered for the dominant order (default 2, so that an eccentricity
    /// does not mask the polygon). Allowed 1..=max_order.
    pub dominant_min_order: usize,
}

impl Default for OutputSection {
    fn default() -> Self {
        OutputSection {
            max_order: 40,
            channels: Vec::new(),
            polygon_points: 1024,
            plots: true,
            report_wheel: "1l".into(),
            dominant_min_order: polywear_evolution::DEFAULT_DOMINANT_MIN_ORDER,
        }
    }
}

impl OutputSection {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(1..=500).contains(&self.max_order) {
            return Err(ParamError::new("max_order", self.max_order, "1 ..= 500"));
        }
        if !(1000..=100_000).contains(&self.polygon_points) {
            return Err(ParamError::new(
                "polygon_points",
                self.polygon_points,
                "1000 ..= 100000",
            ));
        }
        if self.parse_wheel().is_none() {
            return Err(ParamError::new(
                "report_wheel",
                &self.report_wheel,
                "a wheel name 1l, 1r, 2l, ... 4r",
            ));
        }
        if self.dominant_min_order == 0 || self.dominant_min_order > self.max_order {
            return Err(ParamError::new(
                "dominant_min_order",
                self.dominant_min_order,
                format!("1 ..= max_order ({})", self.max_order),
            ));
        }
        Ok(())
    }

    fn parse_wheel(&self) -> Option<usize> {
        let w = self.report_wheel.trim();
        let (num, side) = w.split_at(w.len().checked_sub(1)?);
        let ws: usize = num.parse().ok()?;
        if !(1..=4).contains(&ws) {
            return None;
        }
        let side = match side {
            "l" => polywear_common::Side::Left,
            "r" => polywear_common::Side::Right,
            _ => return None,
        };
        Some(polywear_evolution::wheel_index(ws, side))
    }

    /// Index of [`OutputSection::report_wheel`] in the per-wheel vectors (0 for `1l`).
    pub fn report_wheel_index(&self) -> usize {
        self.parse_wheel().unwrap_or(0)
    }
}

/// Check helper re-exported for sections defined here.
pub(crate) fn positive(key: &str, v: f64) -> Result<(), ParamError> {
    check_positive(key, v)
}

/// `[contact]`: the wheel/rail contact models and profiles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactSection {
    /// Normal contact in the dynamics: `"hertz"` (default), `"kik-piotrowski"` or
    /// `"mkp-yaw"` (KPEC with the exact yaw gap). Hertz is the default for now: the
    /// non-Hertzian patch makes Model-III about 1.8× slower (KP + FaStrip runs below real
    /// time), see the dynamics crate docs.
    pub normal_model: polywear_contact::params::NormalModel,
    /// Tangential contact in the dynamics: `"fastsim"` (default) or `"fastrip"`. FaStrip's
    /// forces are the strip theory's; its wear uses FASTSIM's slip where the strip theory
    /// slips (on the tread patches measured the USFD wear is the same as FASTSIM's with the
    /// pressure bound).
    pub tangential_model: polywear_contact::params::TangentialModel,
    /// Wheel profile: a built-in name (`S1002-D1250` default: the S1002 tread on a 1.25 m
    /// wheel, standing in for the seed's JM3, whose definition is not public; `S1002`) or a
    /// file (two-column mm, or Simpack `.prw`).
    pub wheel_profile: String,
    /// Rail profile: a built-in name (`CHN60` default, built with the 60E1 arcs on a 73 mm
    /// head; `60E1`) or a file (two-column mm, or Simpack `.prr`).
    pub rail_profile: String,
    /// Young's modulus of wheel and rail steel, Pa (default 2.06e11). Allowed 1e10–1e12.
    pub young_modulus_pa: f64,
    /// Poisson's ratio (default 0.28). Allowed 0–0.5 (exclusive).
    pub poisson_ratio: f64,
    /// Wear law: `"usfd"` (default, seed §2.3) or `"archard"`.
    pub wear_law: String,
    /// Density of the wheel steel, kg/m³ (default 7850), for wear depth from mass loss.
    pub wheel_density_kg_per_m3: f64,
    /// Lateral strips of the patch in the dynamics (default 15).
    pub strips: usize,
    /// Elements along the rolling direction of the FASTSIM grid (default 20: within 0.11 %
    /// of μN of a 240×240 grid for creepage cases, the contact crate's convergence test).
    pub elements_along_x: usize,
    /// Sub-steps per slipping element of the wear integration (default 4; 0 ..= 256, 0 uses
    /// the element values). The slip zone of tangent-track creepages is a fraction of one
    /// element: on element values the USFD wear depends on `elements_along_x` (4× between
    /// 20 and 1280); with 4 sub-steps it is within 0.6 % of the converged value.
    pub wear_substeps: usize,
    /// Two-point contact with Hertz (default true): where the wheel/rail gap has a second
    /// local minimum (a flange root or a second tread point, found by the geometry table
    /// within 2 mm of the lowest) and it is compressed too, it is a contact of its own
    /// (Hertz patch, creepages, the tangential model, creep damping), the forces summed on
    /// the wheel and the rail; Eq. 11's depth is the larger of the two points' within the
    /// tread band. With false the contact is the lowest point alone and jumps where the
    /// second minimum becomes the lower (as before session 9, 22 December 2026). No effect
    /// with the KP models, whose patches cover the whole gap.
    pub two_point_contact: bool,
    /// The rail's own roll (its torsion about an axis `rail_contact_height_m` below the
    /// contact) in the contact geometry (default false): when true each wheel is looked up
    /// in its rail's rolled frame (head at y − hθ, relative roll φ_w − θ, the centre (r₀ +
    /// h)θ over) and the contact frame turns with the rail. The roll always acts on the
    /// rail's velocity at the contact and on its loads. Off by default: with it the
    /// rough-track wear of a pass scatters about 20× more (session 10: the unbounded change
    /// of the main job's first iteration 50–170 µm against 1–9 µm), through the loop rail
    /// roll → contact position and angle → lateral force → roll moment, on the track's roll
    /// stiffness and torsion axis, which are estimates not yet validated for this use.
    pub rail_roll_in_geometry: bool,
}

impl Default for ContactSection {
    fn default() -> Self {
        ContactSection {
            normal_model: polywear_contact::params::NormalModel::Hertz,
            tangential_model: polywear_contact::params::TangentialModel::Fastsim,
            wheel_profile: "S1002-D1250".into(),
            rail_profile: "CHN60".into(),
            young_modulus_pa: 2.06e11,
            poisson_ratio: 0.28,
            wear_law: "usfd".into(),
            wheel_density_kg_per_m3: 7850.0,
            strips: 15,
            elements_along_x: 20,
            wear_substeps: polywear_contact::patch::DEFAULT_WEAR_SUBSTEPS,
            two_point_contact: true,
            rail_roll_in_geometry: false,
        }
    }
}

impl ContactSection {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("young_modulus_pa", self.young_modulus_pa, 1e10, 1e12)?;
        if !(self.poisson_ratio > 0.0 && self.poisson_ratio < 0.5) {
            return Err(ParamError::new(
                "poisson_ratio",
                self.poisson_ratio,
                "0 < nu < 0.5",
            ));
        }
        if !matches!(self.wear_law.as_str(), "usfd" | "archard") {
            return Err(ParamError::new(
                "wear_law",
                &self.wear_law,
                "\"usfd\" or \"archard\"",
            ));
        }
        check_range(
            "wheel_density_kg_per_m3",
            self.wheel_density_kg_per_m3,
            1000.0,
            20000.0,
        )?;
        if !(4..=200).contains(&self.strips) {
            return Err(ParamError::new("strips", self.strips, "4 ..= 200"));
        }
        if !(4..=200).contains(&self.elements_along_x) {
            return Err(ParamError::new(
                "elements_along_x",
                self.elements_along_x,
                "4 ..= 200",
            ));
        }
        if self.wear_substeps > polywear_contact::patch::MAX_WEAR_SUBSTEPS {
            return Err(ParamError::new(
                "wear_substeps",
                self.wear_substeps,
                format!("0 ..= {}", polywear_contact::patch::MAX_WEAR_SUBSTEPS),
            ));
        }
        Ok(())
    }
}

/// `[simulation]`: time stepping of one dynamics pass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSection {
    /// Time step, s (default 1e-4, Zhai's usual step; with the track's default 2 kHz
    /// cut-off ω·Δt = 1.26 < 2). Allowed 1e-6–1e-3. Convergence on the seed's Model-III flat
    /// case against 2.5e-5 s (physics.md "Time step and convergence"): the fastest-growing
    /// order's growth rate within 2 % at 1e-4 s; the complex change of orders 16–25 per
    /// iteration within 26 % (1e-4), 15 % (7.5e-5), 7 % (5e-5): use 5e-5 s with
    /// `track.cutoff_frequency_hz = 3000` for a final check.
    pub time_step_s: f64,
    /// Record channels every this many steps (default 1).
    pub record_every: usize,
    /// Start every wear pass with the wheelsets at a different angular position relative
    /// to the track (default true): in service a wheel meets the track's features at a
    /// random phase, so wear from the track irregularity must not add up coherently on the
    /// wheel from one iteration to the next, while wear locked to the wheel's own
    /// out-of-roundness does. The phases are a fixed function of `track.irregularity_seed`
    /// and the iteration (reproducible, resumable). With `false` every pass starts at the
    /// same phase.
    pub randomise_wheel_phase: bool,
    /// Run every wear pass on another sample of the track irregularity (default true):
    /// the first iteration uses `track.irregularity_seed`, later ones a fixed hash of it and
    /// the iteration, so that many iterations represent many kilometres of track rather
    /// than one stretch repeated (whose flange contacts would otherwise dominate the wear).
    /// Reproducible and resumable. No effect on a smooth track or a measured file.
    pub vary_track_per_iteration: bool,
    /// Cut-off of a first-order low-pass filter on the rail's lateral and longitudinal
    /// velocities where they enter the creepages, Hz (default 0 = no filter), 0–1e5. The
    /// former stabiliser of the explicit creep-force loop on the rail head, kept for
    /// comparison; by default the rail's velocity enters unfiltered and the loop is made
    /// stable by the implicit rail-head creep damping (physics.md "Wheel/rail contact in the
    /// dynamics"), which a filter > 0 switches off. A 100 Hz filter attenuates the rail's
    /// contribution above ~100 Hz (gain 0.61 at 130 Hz) and moved the fastest-growing order
    /// of the seed's Model-III flat case from 18 to 14.
    pub rail_velocity_filter_hz: f64,
    /// Below this speed the pass's time step is `time_step_s × V / this`, km/h (default 40;
    /// 0 = never scale), 0–400. The creep force's damping of the rail head grows as 1/V and
    /// what the (linearised) implicit correction leaves of its explicit loop as Δt/V: at
    /// Δt = 1e-4 s the seed's cases run without a limit cycle at the Nyquist frequency at
    /// 3–120 km/h on the modal rail, and at 40 km/h and above on the lumped track (Model-I),
    /// which has weak ones below (physics.md "Low speeds"); a pass that still shows one stops
    /// with an error.
    pub step_scaling_speed_kmh: f64,
    /// Moving modal beam (Model-II/III), m (default 10; 0 = one beam under the whole
    /// settling and pass), 0–1e5: the distance the vehicle runs on the beam before the beam
    /// is moved on under it by whole sleeper spacings, the rail's modal field projected on
    /// the moved beam's modes and the sleepers' states carried over. The beam is then this
    /// distance plus the vehicle and the end margins long (67 m for the locomotive) instead
    /// of the whole settling and pass (115 m for the default 10 revolutions, 230 m for 40):
    /// a pass of many revolutions costs per step what a short one does. On the smooth track
    /// the channels agree with the whole beam's within 0.12 % rms and the wear change of an
    /// iteration within 0.1 %, as closely as two whole beams of 115 and 120 m agree
    /// (physics.md "Moving beam"). On a rough track (FRA class 5) a pass is sensitive to
    /// any change, the beam's length included: one iteration's wear change moved 8–48 %
    /// against the whole beam, and 12–38 % for a whole beam of 130 m instead of 115 m. A
    /// window at least the settling and pass distance never moves (the beam then covers
    /// it, as with 0); below one sleeper spacing it acts as one spacing. The irregularity
    /// is the line's either way.
    pub beam_window_m: f64,
}

impl Default for SimulationSection {
    fn default() -> Self {
        SimulationSection {
            time_step_s: 1e-4,
            record_every: 1,
            randomise_wheel_phase: true,
            vary_track_per_iteration: true,
            rail_velocity_filter_hz: 0.0,
            step_scaling_speed_kmh: 40.0,
            beam_window_m: 10.0,
        }
    }
}

impl SimulationSection {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("time_step_s", self.time_step_s, 1e-6, 1e-3)?;
        check_range(
            "rail_velocity_filter_hz",
            self.rail_velocity_filter_hz,
            0.0,
            1e5,
        )?;
        check_range(
            "step_scaling_speed_kmh",
            self.step_scaling_speed_kmh,
            0.0,
            400.0,
        )?;
        check_range("beam_window_m", self.beam_window_m, 0.0, 1e5)?;
        if self.record_every == 0 {
            return Err(ParamError::new("record_every", 0, ">= 1"));
        }
        positive("time_step_s", self.time_step_s)
    }
}

/// One simulation, as read from TOML (CONTRACT.md "Scenarios").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name, used for the default output folder `runs/<name>`.
    pub name: String,
    /// `[model]`.
    pub model: ModelSection,
    /// `[operation]`.
    pub operation: OperationSection,
    /// `[vehicle]`: the locomotive.
    pub vehicle: polywear_vehicle::params::LocomotiveParams,
    /// `[wheelset]`: wheelset geometry and flexibility.
    pub wheelset: polywear_vehicle::params::WheelsetParams,
    /// `[wheel]`: the wheels' out-of-roundness (`[wheel.initial]`).
    pub wheel: polywear_evolution::WheelParams,
    /// `[track]`.
    pub track: polywear_track::TrackParams,
    /// `[contact]`.
    pub contact: ContactSection,
    /// `[simulation]`.
    pub simulation: SimulationSection,
    /// `[evolution]`.
    pub evolution: polywear_evolution::EvolutionParams,
    /// `[output]`.
    pub output: OutputSection,
    /// `[quarter]`: the vertical benchmark (used when `model.vehicle = "quarter"`; the
    /// other sections then do not apply): quarter vehicle, one rail, Hertz constant, speed,
    /// time step, flat.
    pub quarter: polywear_dynamics::vertical::VerticalBenchmarkParams,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: "polywear".into(),
            model: Default::default(),
            operation: Default::default(),
            vehicle: Default::default(),
            wheelset: Default::default(),
            wheel: Default::default(),
            track: Default::default(),
            contact: Default::default(),
            simulation: Default::default(),
            evolution: Default::default(),
            output: Default::default(),
            quarter: Default::default(),
        }
    }
}

impl Scenario {
    /// Validate every section; the error key is the full dotted path.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.name.trim().is_empty()
            || self
                .name
                .chars()
                .any(|c| c == '/' || c == '\\' || c.is_control())
        {
            return Err(ParamError::new(
                "name",
                &self.name,
                "a non-empty name without path separators",
            ));
        }
        self.operation
            .validate()
            .map_err(|e| e.prefixed("operation"))?;
        self.vehicle.validate().map_err(|e| e.prefixed("vehicle"))?;
        self.wheelset
            .validate()
            .map_err(|e| e.prefixed("wheelset"))?;
        self.wheel.validate().map_err(|e| e.prefixed("wheel"))?;
        self.track.validate().map_err(|e| e.prefixed("track"))?;
        self.contact.validate().map_err(|e| e.prefixed("contact"))?;
        self.simulation
            .validate()
            .map_err(|e| e.prefixed("simulation"))?;
        self.evolution
            .validate()
            .map_err(|e| e.prefixed("evolution"))?;
        self.output.validate().map_err(|e| e.prefixed("output"))?;
        if self.model.vehicle == VehicleKind::Quarter {
            self.quarter.validate().map_err(|e| e.prefixed("quarter"))?;
        }
        Ok(())
    }

    /// The scenario as TOML with every default filled in (`scenario.resolved.toml`).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_else(|e| format!("# cannot serialise: {e}\n"))
    }
}
