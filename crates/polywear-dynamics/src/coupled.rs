//! The coupled locomotive–track system (Model-I, -II, -III).
//!
//! State: `[vehicle DOFs (rigid bodies, then wheelset modal coordinates) | track DOFs]`,
//! stepped by [`crate::zhai::ZhaiIntegrator`]. At every step and for every wheel:
//!
//! 1. the wheelset position along the track `x_w = x₀ + V t + x_ws + u_x`, the rail motion
//!    there ([`TrackModel::rail_point`]) plus the irregularity;
//! 2. the contact geometry from the wheelset's lateral shift and roll relative to the rails
//!    ([`ContactGeometrySource`]);
//! 3. the vertical compression (seed Eq. 4) `δ_v = drop − (z_w + u_flex,z − z_rail) + Δr(s)`
//!    with the flexible displacement at the contact point inside `z_w` (the vehicle's point
//!    kinematics include `Σ ψ_k q_k`) and the wheel's out-of-roundness Δr at its current
//!    circumferential coordinate `s = (V t + β r₀ + s₀) mod C` (β the spin perturbation);
//!    normal compression `δ_n = δ_v cos γ`, `N = K_H δ_n^{3/2}` for δ_n > 0, else 0;
//! 4. creepages from velocities (DESIGN.md §2.5): slip velocity of the wheel's material
//!    point at the contact (rigid motion incl. the spin perturbation and the nominal spin
//!    `Ω = V/r₀` at the actual rolling radius, with the yaw coupling `−Ω ψ r`, plus the
//!    flexible tread velocity `Σ ψ_k q̇_k`, seed Eq. 6) minus the rail's velocity, resolved
//!    in the contact frame (x rolling, lateral in the tangent plane tilted by the contact
//!    angle γ, which includes the cant), divided by V; spin = (ω_wheel − ω_rail)·n / V.
//!    The rail's velocity is its material velocity (track DOFs) plus, vertically only,
//!    `V dz_irr/dx` (rolling over a slope); a lateral irregularity (alignment) moves no rail
//!    material and acts through the geometry alone, the yaw ψ being absolute;
//! 5. the normal model (Hertz on the point curvatures, or Kik-Piotrowski / KPEC with the
//!    yaw treatment on the profile gap, [`ContactGeometrySource::gap_samples`]) and the
//!    tangential model (FASTSIM or FaStrip, on every patch) → tangential forces; USFD wear
//!    depth per pass (seed Eq. 11, the largest over the patches) and the wear number
//!    (Eq. 12, summed);
//! 6. the forces on the wheelset (rigid + modal generalized forces) and the opposite
//!    loads on the rails ([`RailLoad`]).
//!
//! Contact frame per side (σ = +1 left, −1 right): x̂ along the track,
//! `t = (0, cos γ, σ sin γ)`, `n = (0, −σ sin γ, cos γ)` (into the wheel); (x̂, t, n) is
//! right-handed on both sides. γ > 0 leans the normal towards the track centre.

use polywear_common::{check_non_negative, check_positive, check_range, ParamError, Side};
use polywear_contact::fastrip::Fastrip;
use polywear_contact::fastsim::Fastsim;
use polywear_contact::hertz::CombinedMaterial;
use polywear_contact::kp::{KpOptions, KpVariant, KpWorkspace};
use polywear_contact::params::{NormalModel, TangentialModel};
use polywear_contact::patch::{StripPatch, TangentialInput, TangentialOptions};
use polywear_contact::wear::{patch_wear, WearLaw, STEEL_DENSITY_KG_M3};
use polywear_track::{RailLoad, TrackModel};
use polywear_vehicle::{VehicleModel, WheelsetPoint};
use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, StepError};
use crate::zhai::{check_time_step, SecondOrderSystem, ZhaiIntegrator};

/// Which parts are flexible (seed Figure 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Flexibility {
    /// Flexible wheelsets on the lumped (rigid-rail) track.
    I,
    /// Rigid wheelsets on the modal track.
    II,
    /// Flexible wheelsets on the modal track (the default).
    #[default]
    III,
}

/// The wheel's out-of-roundness: radius deviation (m, positive = larger radius) at the
/// circumferential coordinate `s_m` (0 ≤ s < C).
pub trait WheelSurface {
    /// Radius deviation at `s_m`, m.
    fn radius_deviation_m(&self, s_m: f64) -> f64;

    /// Radius deviation (m) and its slope dΔr/ds at `s_m`. The default differences
    /// [`WheelSurface::radius_deviation_m`] over ±1 mm of arc (so it is called up to 1 mm
    /// outside [0, C): a surface must be periodic there); a surface with an exact slope (a
    /// spline, a harmonic sum) should return it.
    fn radius_deviation_and_slope(&self, s_m: f64) -> (f64, f64) {
        let h = RADIUS_SLOPE_STEP_M;
        (
            self.radius_deviation_m(s_m),
            (self.radius_deviation_m(s_m + h) - self.radius_deviation_m(s_m - h)) / (2.0 * h),
        )
    }
}

/// A round wheel.
#[derive(Clone, Copy, Debug, Default)]
pub struct RoundWheel;

impl WheelSurface for RoundWheel {
    fn radius_deviation_m(&self, _s_m: f64) -> f64 {
        0.0
    }
}

/// A harmonic polygon `Σ A_n cos(2π n s/C + φ_n)`.
#[derive(Clone, Debug, Default)]
pub struct HarmonicWheel {
    /// Circumference C, m.
    pub circumference_m: f64,
    /// `(order n, amplitude A_n in m, phase φ_n in rad)`.
    pub harmonics: Vec<(u32, f64, f64)>,
}

impl WheelSurface for HarmonicWheel {
    fn radius_deviation_m(&self, s_m: f64) -> f64 {
        let th = 2.0 * std::f64::consts::PI * s_m / self.circumference_m;
        self.harmonics
            .iter()
            .map(|&(n, a, p)| a * (n as f64 * th + p).cos())
            .sum()
    }

    fn radius_deviation_and_slope(&self, s_m: f64) -> (f64, f64) {
        let k = 2.0 * std::f64::consts::PI / self.circumference_m;
        let slope = self
            .harmonics
            .iter()
            .map(|&(n, a, p)| -a * n as f64 * k * (n as f64 * k * s_m + p).sin())
            .sum();
        (self.radius_deviation_m(s_m), slope)
    }
}

/// One contact point of the geometry (what the dynamics needs from the contact crate's
/// geometry table).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactPoint {
    /// Contact angle γ (from the vertical, towards the track centre, cant included), rad.
    pub contact_angle_rad: f64,
    /// Rolling radius at the contact, m.
    pub rolling_radius_m: f64,
    /// Lateral position of the contact point on the wheel relative to the nominal rolling
    /// circle, m (track frame y).
    pub wheel_lateral_offset_m: f64,
    /// Lateral position of the contact point on the rail relative to the rail's reference
    /// (torsion) axis, m.
    pub rail_lateral_offset_m: f64,
    /// Vertical drop of the wheel's nominal contact point at which it just touches the
    /// rail (penetration_vertical = drop − (z_wheel − z_rail)), m.
    pub drop_m: f64,
    /// Relative longitudinal curvature A, 1/m.
    pub curvature_a_1pm: f64,
    /// Relative lateral curvature B, 1/m.
    pub curvature_b_1pm: f64,
    /// Hertz constant of the point, N/m^1.5.
    pub hertz_constant_n_per_m1_5: f64,
}

/// Contact geometry as a function of the wheelset's lateral shift and roll relative to the
/// rails (the contact crate's `ContactGeometryTable` is adapted to this trait).
pub trait ContactGeometrySource: Send {
    /// The contact point of `side` for the relative lateral shift (m, +y left) and roll (rad).
    fn lookup(&self, lateral_shift_m: f64, roll_rad: f64, side: Side) -> ContactPoint;
    /// The undeformed normal gap across the tread around the primary contact point, in its
    /// tangent frame (what a non-Hertzian normal model needs), for the same arguments as
    /// [`ContactGeometrySource::lookup`]. Default `None`: the source has no profiles, the
    /// dynamics then uses Hertz on the point's curvatures whatever the normal model.
    fn gap_samples(
        &self,
        _lateral_shift_m: f64,
        _roll_rad: f64,
        _side: Side,
    ) -> Option<&polywear_contact::geometry::GapSamples> {
        None
    }
    /// The primary contact point and a second one (a flange-root or second tread point,
    /// where the gap has a second local minimum), the second with its own `drop_m` (the
    /// primary's less its extra gap), for the same arguments as
    /// [`ContactGeometrySource::lookup`]. Default: [`ContactGeometrySource::lookup`] and no
    /// second point (single-point geometry).
    fn lookup_with_second(
        &self,
        lateral_shift_m: f64,
        roll_rad: f64,
        side: Side,
    ) -> (ContactPoint, Option<ContactPoint>) {
        (self.lookup(lateral_shift_m, roll_rad, side), None)
    }
}

/// A conical tread on a rail with a round head: the equivalent-conicity geometry
/// (linear in the lateral shift), a stand-in until the profile-based table is wired in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConicalGeometry {
    /// Nominal rolling radius r₀, m (> 0). Default 0.625 (1.25 m wheels).
    pub nominal_radius_m: f64,
    /// Tread conicity λ (0 ..= 0.5). Default 0.05 (1:20 tread).
    pub conicity: f64,
    /// Rail cant, rad (0 ..= 0.1). Default 1/40.
    pub cant_rad: f64,
    /// Rail head transverse radius, m (> 0). Default 0.3.
    pub rail_head_radius_m: f64,
    /// Young's modulus of wheel and rail steel, Pa. Default 2.06e11.
    pub young_modulus_pa: f64,
    /// Poisson ratio of wheel and rail steel. Default 0.28.
    pub poisson_ratio: f64,
}

impl Default for ConicalGeometry {
    fn default() -> Self {
        ConicalGeometry {
            nominal_radius_m: 0.625,
            conicity: 0.05,
            cant_rad: 1.0 / 40.0,
            rail_head_radius_m: 0.3,
            young_modulus_pa: 2.06e11,
            poisson_ratio: 0.28,
        }
    }
}

/// [`ConicalGeometry`] with its Hertz constant computed once.
#[derive(Clone, Debug)]
pub struct ConicalContact {
    /// The geometry.
    pub geometry: ConicalGeometry,
    hertz_constant: f64,
}

impl ConicalContact {
    /// Validate and precompute.
    pub fn new(geometry: ConicalGeometry) -> Result<Self, ParamError> {
        check_positive("nominal_radius_m", geometry.nominal_radius_m)?;
        check_range("conicity", geometry.conicity, 0.0, 0.5)?;
        check_range("cant_rad", geometry.cant_rad, 0.0, 0.1)?;
        check_positive("rail_head_radius_m", geometry.rail_head_radius_m)?;
        let mat = CombinedMaterial::identical(geometry.young_modulus_pa, geometry.poisson_ratio)?;
        let (a, b) = (
            0.5 / geometry.nominal_radius_m,
            0.5 / geometry.rail_head_radius_m,
        );
        let k =
            polywear_contact::hertz::hertz_constant(a, b, mat.contact_modulus_pa).map_err(|e| {
                ParamError::new(
                    "rail_head_radius_m",
                    geometry.rail_head_radius_m,
                    e.to_string(),
                )
            })?;
        Ok(ConicalContact {
            geometry,
            hertz_constant: k,
        })
    }
}

impl ContactGeometrySource for ConicalContact {
    fn lookup(&self, lateral_shift_m: f64, _roll_rad: f64, side: Side) -> ContactPoint {
        let g = &self.geometry;
        let s = side.sign();
        ContactPoint {
            contact_angle_rad: g.cant_rad + g.conicity,
            rolling_radius_m: g.nominal_radius_m + s * g.conicity * lateral_shift_m,
            wheel_lateral_offset_m: -lateral_shift_m,
            rail_lateral_offset_m: 0.0,
            drop_m: s * g.conicity * lateral_shift_m,
            curvature_a_1pm: 0.5 / g.nominal_radius_m,
            curvature_b_1pm: 0.5 / g.rail_head_radius_m,
            hertz_constant_n_per_m1_5: self.hertz_constant,
        }
    }
}

/// The contact crate's profile-based geometry table as a [`ContactGeometrySource`]
/// (the primary contact point and, for two-point contact, a second one from
/// `ContactGeometryTable::lookup_two_point`; Hertz on the local curvatures).
///
/// Mapping of the table's side-local quantities (geometry module docs): the contact's
/// track-frame lateral position is `σ η`; its offset on the wheel relative to the nominal
/// contact point is `σ (η − η₀) − shift` (η₀ the centred value), on the rail relative to
/// the rail's axis `σ (η − η₀)` (the nominal contact is taken on the rail axis); the
/// longitudinal relative curvature is `1/(2 r)`, the lateral `(κ_w + κ_r)/2`, floored at
/// `min_lateral_curvature_1pm` (a conformal, concave contact is outside Hertz's theory:
/// the floor is an approximation until the non-Hertzian patch is wired in).
#[derive(Debug)]
pub struct ProfileContact {
    table: polywear_contact::geometry::ContactGeometryTable,
    eta0: [f64; 2],
    contact_modulus_pa: f64,
    hertz: crate::hertz_table::HertzTable,
    /// Floor of the relative lateral curvature, 1/m. Default 0.05 (a 10 m conformity radius).
    pub min_lateral_curvature_1pm: f64,
}

impl ProfileContact {
    /// Wrap a built table; `young_modulus_pa`, `poisson_ratio` of the (identical) steels.
    pub fn new(
        table: polywear_contact::geometry::ContactGeometryTable,
        young_modulus_pa: f64,
        poisson_ratio: f64,
    ) -> Result<Self, ParamError> {
        let mat = CombinedMaterial::identical(young_modulus_pa, poisson_ratio)?;
        let eta0 = Side::BOTH.map(|sd| table.lookup(0.0, 0.0, sd).primary.track_lateral_m);
        Ok(ProfileContact {
            table,
            eta0,
            contact_modulus_pa: mat.contact_modulus_pa,
            hertz: crate::hertz_table::HertzTable::new(),
            min_lateral_curvature_1pm: 0.05,
        })
    }
}

impl ProfileContact {
    /// The dynamics' view of one of the table's contact points.
    fn point(
        &self,
        p: &polywear_contact::geometry::ContactPoint,
        drop_m: f64,
        lateral_shift_m: f64,
        side: Side,
    ) -> ContactPoint {
        let sg = side.sign();
        let d_eta = p.track_lateral_m - self.eta0[side.index()];
        let a = 0.5 / p.rolling_radius_m;
        let b = (0.5 * (p.wheel_transverse_curvature_1pm + p.rail_transverse_curvature_1pm))
            .max(self.min_lateral_curvature_1pm);
        let kh = if a > 0.0 && b > 0.0 {
            self.hertz.hertz_constant(a, b, self.contact_modulus_pa)
        } else {
            f64::NAN
        };
        ContactPoint {
            contact_angle_rad: p.contact_angle_rad,
            rolling_radius_m: p.rolling_radius_m,
            wheel_lateral_offset_m: sg * d_eta - lateral_shift_m,
            rail_lateral_offset_m: sg * d_eta,
            drop_m,
            curvature_a_1pm: a,
            curvature_b_1pm: b,
            hertz_constant_n_per_m1_5: kh,
        }
    }
}

impl ContactGeometrySource for ProfileContact {
    fn lookup(&self, lateral_shift_m: f64, roll_rad: f64, side: Side) -> ContactPoint {
        let g = self.table.lookup(lateral_shift_m, roll_rad, side);
        self.point(&g.primary, g.wheel_centre_drop_m, lateral_shift_m, side)
    }

    fn lookup_with_second(
        &self,
        lateral_shift_m: f64,
        roll_rad: f64,
        side: Side,
    ) -> (ContactPoint, Option<ContactPoint>) {
        let g = self.table.lookup_two_point(lateral_shift_m, roll_rad, side);
        let drop = g.wheel_centre_drop_m;
        (
            self.point(&g.primary, drop, lateral_shift_m, side),
            g.second
                .map(|p| self.point(&p, drop - p.gap_offset_m, lateral_shift_m, side)),
        )
    }

    fn gap_samples(
        &self,
        lateral_shift_m: f64,
        roll_rad: f64,
        side: Side,
    ) -> Option<&polywear_contact::geometry::GapSamples> {
        self.table.gap_nearest(
            lateral_shift_m,
            roll_rad,
            side,
            polywear_contact::geometry::Which::Primary,
        )
    }
}

/// Rail irregularity seen by the contact: `(vertical, lateral)` deviation of one rail (m).
pub trait RailIrregularity: Send {
    /// Deviation of `side`'s rail at `x_m`: (vertical up, lateral +y), m.
    fn at(&self, side: Side, x_m: f64) -> (f64, f64);
}

/// A perfectly smooth track.
#[derive(Clone, Copy, Debug, Default)]
pub struct SmoothTrack;

impl RailIrregularity for SmoothTrack {
    fn at(&self, _side: Side, _x_m: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// The track crate's generated or measured irregularity (vertical up, lateral +y).
impl RailIrregularity for polywear_track::irregularity::Irregularity {
    fn at(&self, side: Side, x_m: f64) -> (f64, f64) {
        polywear_track::irregularity::Irregularity::at(self, side, x_m)
    }
}

/// Options of the coupled system and of one pass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PassOptions {
    /// Running speed, km/h (> 0, ≤ 400). Default 75.
    pub speed_kmh: f64,
    /// Time step, s (> 0). Default 1e-4 (Zhai's VTCD default, parameters.md §11).
    pub time_step_s: f64,
    /// Wheel/rail friction coefficient (> 0, ≤ 1). Default 0.55 (seed).
    pub friction: f64,
    /// Position of the vehicle's reference (its centre) along the track at the start of
    /// the settling, m. Default 30 (the rear wheelset then starts about 24 m onto the beam,
    /// beyond the track's default 20 m end margin).
    pub start_x_m: f64,
    /// Duration of the damped settling pre-run (round wheels, artificial damping), s
    /// (≥ 0). Default 0.3.
    pub settle_time_s: f64,
    /// Artificial mass-proportional damping of the vehicle during settling, 1/s (≥ 0).
    /// Default 30.
    pub settle_damping_per_s: f64,
    /// Length of the pass in wheel revolutions (≥ 1). Default 2.
    pub revolutions: u32,
    /// Record the channels every n-th step (≥ 1). Default 1.
    pub record_every: usize,
    /// Channels to record (CONTRACT.md names, or `"all"`). Default none.
    pub channels: Vec<String>,
    /// Elements along x of the FASTSIM grid (≥ 4). Default 20.
    pub fastsim_elements_x: usize,
    /// Sub-steps per slipping element of the wear integration (0 ..= 256; 0 uses the element
    /// values). Default 4 (see `polywear_contact::patch::TangentialOptions::wear_substeps`).
    pub wear_substeps: usize,
    /// Strips across the Hertz patch (≥ 3). Default 15.
    pub strips: usize,
    /// Height of the contact point above the rail's torsion axis (lever of the lateral
    /// force for the rail roll moment), m (≥ 0). Default 0.1 (estimate).
    pub rail_contact_height_m: f64,
    /// Wheel circumference C, m (> 0). Default 3.927 (1.25 m wheels).
    pub circumference_m: f64,
    /// Wear law.
    pub wear_law: WearLaw,
    /// Cut-off of a first-order low-pass filter applied to the rail's lateral and
    /// longitudinal velocities at the contact where they enter the creepages, Hz (0 = no
    /// filter). Default 0: the rail's velocity enters unfiltered and the creep force's
    /// damping of the rail head is made stable by the implicit correction
    /// (`implicit_rail_creep`). The filter is the former stabiliser, kept for comparison:
    /// with it (> 0) the correction is not applied. It attenuates the rail's contribution
    /// above the cut-off (at 100 Hz: gain 0.61 and 52° lag at 130 Hz).
    pub rail_lateral_velocity_filter_hz: f64,
    /// Treat the creep force's damping of the rail head implicitly (see
    /// `CoupledSystem::implicit_creep_correction` and the crate docs). Default true.
    /// Without it (and without the filter) the explicit loop is unstable: the creep force
    /// acts as a damper c = f₂₂/V ≈ 5e5 N s/m on a rail-head point whose modal mass with
    /// modes to kilohertz is a few kg, and an explicit step needs Δt < 2m/c (measured at
    /// Δt = 1e-4 s: a limit cycle of the lateral creepage at the Nyquist frequency).
    pub implicit_rail_creep: bool,
    /// Two-point contact on the Hertz path (default true): where the profiles' gap has a
    /// second local minimum within reach (a flange root or a second tread point, from the
    /// geometry table) and its compression is positive, it is a second contact with its
    /// own Hertz patch, creepages, tangential solution and creep link, the forces summed.
    /// With false only the lowest point is in contact: the contact then jumps where the
    /// second minimum becomes the lower one. The KP models take the whole gap instead.
    pub two_point_contact: bool,
    /// The rail's own roll θ (torsion) in the contact geometry (default false): each wheel
    /// looked up in its rail's rolled frame (head at y − hθ, relative roll φ_w − θ, centre
    /// (r₀ + h)θ over) and the contact frame turned with it. Without it the roll acts on the
    /// rail's contact velocity and its loads only (the cross-level tilt of the irregularity
    /// is in the geometry either way). See the crate docs and physics.md for why it is off.
    pub rail_roll_in_geometry: bool,
    /// Normal contact model. `Hertz` on the contact point's curvatures (lateral curvature
    /// floored, see [`ProfileContact`]); `KikPiotrowski` / `MkpYaw` on the profile gap
    /// ([`ContactGeometrySource::gap_samples`]; the lateral-curvature floor is then not
    /// used for the force) with `strips` strips per patch. Default: Hertz, the fast option
    /// (see the crate docs "Contact models" for the measured cost of KP).
    pub normal_model: NormalModel,
    /// Tangential contact model: FASTSIM or FaStrip, on whichever patch the normal model
    /// gives. Default: FASTSIM (with Hertz; see the crate docs "Contact models").
    pub tangential_model: TangentialModel,
    /// Half-width of the tread band around the nominal rolling circle whose wear changes the
    /// wheel's out-of-roundness, m (> 0). Eq. 11's maximum over the strips is taken over the
    /// strips whose lateral position on the wheel (contact point + strip offset) lies within
    /// ±this of the rolling circle: wear at the flange root or on the flange (a leading
    /// wheelset's contact on a rough track) does not change the radius where the polygon
    /// lives. Default infinite (every strip, the seed's Eq. 11 as written); the scenario's
    /// `evolution.tread_band_half_width_m` sets it.
    pub tread_band_half_width_m: f64,
    /// Moving modal beam: the distance the vehicle runs on the beam before the beam is
    /// moved on under it by whole sleeper spacings, m (≥ 0; default 0 = one beam under the
    /// whole settling and pass). With a value below the pass's distance the beam is
    /// [`required_track_length_m`]'s for this distance instead of the whole pass's, so a
    /// long pass costs per step what a short one does (the rail field is carried over by
    /// [`polywear_track::window`]; the irregularity stays that of the line). No effect on
    /// the lumped track. The scenario's `simulation.beam_window_m` defaults to 10.
    pub beam_window_m: f64,
}

impl Default for PassOptions {
    fn default() -> Self {
        PassOptions {
            speed_kmh: 75.0,
            time_step_s: 1e-4,
            friction: 0.55,
            start_x_m: 30.0,
            settle_time_s: 0.3,
            settle_damping_per_s: 30.0,
            revolutions: 2,
            record_every: 1,
            channels: Vec::new(),
            fastsim_elements_x: 20,
            wear_substeps: polywear_contact::patch::DEFAULT_WEAR_SUBSTEPS,
            strips: 15,
            rail_contact_height_m: 0.1,
            circumference_m: 3.927,
            wear_law: WearLaw::default(),
            rail_lateral_velocity_filter_hz: 0.0,
            implicit_rail_creep: true,
            two_point_contact: true,
            rail_roll_in_geometry: false,
            normal_model: NormalModel::Hertz,
            tangential_model: TangentialModel::Fastsim,
            tread_band_half_width_m: f64::INFINITY,
            beam_window_m: 0.0,
        }
    }
}

impl PassOptions {
    /// Check every value.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("speed_kmh", self.speed_kmh, 0.1, 400.0)?;
        check_positive("time_step_s", self.time_step_s)?;
        check_range("friction", self.friction, 1e-3, 1.0)?;
        check_non_negative("settle_time_s", self.settle_time_s)?;
        check_non_negative("settle_damping_per_s", self.settle_damping_per_s)?;
        if self.revolutions == 0 {
            return Err(ParamError::new("revolutions", 0, ">= 1"));
        }
        if self.record_every == 0 {
            return Err(ParamError::new("record_every", 0, ">= 1"));
        }
        if self.fastsim_elements_x < 4 {
            return Err(ParamError::new(
                "fastsim_elements_x",
                self.fastsim_elements_x,
                ">= 4",
            ));
        }
        if self.strips < 3 {
            return Err(ParamError::new("strips", self.strips, ">= 3"));
        }
        if self.wear_substeps > polywear_contact::patch::MAX_WEAR_SUBSTEPS {
            return Err(ParamError::new(
                "wear_substeps",
                self.wear_substeps,
                format!("0 ..= {}", polywear_contact::patch::MAX_WEAR_SUBSTEPS),
            ));
        }
        check_non_negative("rail_contact_height_m", self.rail_contact_height_m)?;
        check_non_negative("beam_window_m", self.beam_window_m)?;
        check_positive("circumference_m", self.circumference_m)?;
        check_range(
            "rail_lateral_velocity_filter_hz",
            self.rail_lateral_velocity_filter_hz,
            0.0,
            1e5,
        )?;
        if self.tread_band_half_width_m.is_nan() || self.tread_band_half_width_m <= 0.0 {
            return Err(ParamError::new(
                "tread_band_half_width_m",
                self.tread_band_half_width_m,
                "> 0 (m)",
            ));
        }
        Ok(())
    }

    /// Distance travelled from the start of settling to the end of the pass, m.
    pub fn distance_m(&self) -> f64 {
        self.speed_kmh / 3.6 * self.settle_time_s + self.revolutions as f64 * self.circumference_m
    }
}

/// What the observer receives per step and per wheel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelStep {
    /// Wheelset index, 0 = front.
    pub wheelset: usize,
    /// Side.
    pub side: Option<Side>,
    /// Time since the start of the pass (after settling), s.
    pub time_s: f64,
    /// Distance rolled by the wheel in this step (V Δt plus the spin perturbation), m.
    pub rolled_m: f64,
    /// Circumferential coordinate of the contact on the wheel, m (0 ≤ s < C).
    pub s_m: f64,
    /// Wear depth per passage through the patch (seed Eq. 11), m.
    pub wear_depth_per_pass_m: f64,
    /// Normal force, N.
    pub normal_force_n: f64,
    /// Wear number (seed Eq. 12), N.
    pub wear_number_n: f64,
}

/// Receives the pass as it runs.
pub trait PassObserver {
    /// Called every step for every wheel (8 calls per step), after settling.
    fn wheel_step(&mut self, step: &WheelStep);
    /// Called at the recording rate with the values of [`CoupledSystem::channel_names`].
    fn channels(&mut self, _time_s: f64, _values: &[f64]) {}
}

/// An observer that only stores the channels (time and values, row by row).
#[derive(Clone, Debug, Default)]
pub struct ChannelRecorder {
    /// Time of each row, s.
    pub time_s: Vec<f64>,
    /// Values, row-major (`time_s.len()` × number of channels).
    pub values: Vec<f64>,
    /// Number of channels.
    pub n_channels: usize,
}

impl PassObserver for ChannelRecorder {
    fn wheel_step(&mut self, _step: &WheelStep) {}
    fn channels(&mut self, time_s: f64, values: &[f64]) {
        self.n_channels = values.len();
        self.time_s.push(time_s);
        self.values.extend_from_slice(values);
    }
}

impl ChannelRecorder {
    /// The column of channel `j`.
    pub fn column(&self, j: usize) -> Vec<f64> {
        (0..self.time_s.len())
            .map(|i| self.values[i * self.n_channels + j])
            .collect()
    }
}

/// Summary of one pass.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PassSummary {
    /// Steps integrated after settling.
    pub steps: u64,
    /// Simulated time after settling, s.
    pub simulated_s: f64,
    /// Wall time of the pass (settling included), s.
    pub wall_s: f64,
    /// Static vertical wheel loads after settling, `[wheelset][left, right]`, N.
    pub settled_wheel_loads_n: Vec<[f64; 2]>,
    /// Mean normal force per wheel over the pass, N.
    pub mean_normal_force_n: Vec<[f64; 2]>,
    /// Steps with at least one wheel out of contact.
    pub loss_of_contact_steps: u64,
    /// Distance the modal beam was moved on under the vehicle over the settling and the
    /// pass ([`PassOptions::beam_window_m`]), m (0 without a moving beam).
    pub beam_moved_m: f64,
    /// Warnings of the pass: a wheel whose lateral creepage carries a small limit cycle at
    /// the Nyquist frequency (the creep force's loop through the rail head marginally
    /// stable at this step and speed), with its amplitude. A developed cycle (amplitude
    /// above 1e-3, the creepage's own scale) is an error instead.
    pub warnings: Vec<String>,
}

/// One contact's linearised creep damping on the rail head, kept by `contact_forces` for
/// the implicit correction ([`CoupledSystem::implicit_creep_correction`]).
#[derive(Clone, Copy, Debug, Default)]
struct CreepLink {
    /// False when the wheel is out of contact (or the rail-velocity filter is used).
    active: bool,
    /// The wheel (`2 × wheelset + side`) the contact belongs to: its rail slot on the track.
    wheel: usize,
    /// 0 = left, 1 = right.
    side: usize,
    x_m: f64,
    /// Contact point on the wheel (lateral offset from the rolling circle), m.
    offset: [f64; 3],
    /// ∂F/∂u of the longitudinal creep force on the rail with respect to the rail's
    /// longitudinal velocity at the contact (sign reversed), N s/m.
    c_x: f64,
    /// The same along the contact tangent t = (0, cos γ, σ sin γ), N s/m.
    c_t: f64,
    cos_g: f64,
    /// σ sin γ.
    sin_g: f64,
    /// Moment arm of a force along t about the rail's torsion axis, σ y_c sin γ − h cos γ, m.
    lever_m: f64,
    /// ω r_c: the wheel's slip velocity along y per unit yaw rate, m/s.
    omega_rc_m_s: f64,
    /// Rate of the wheel's slip velocity along x from the rolling radius's change as the
    /// out-of-roundness rolls through the contact, `−ω V dΔr/ds`, m/s².
    radius_slip_rate_m_s2: f64,
    /// Change over one step of the wheel material point's vertical velocity from the
    /// contact's shift ahead of the axle, `−V Δ(dΔr/ds)`, m/s.
    polygon_vertical_slip_increment_m_s: f64,
    /// The explicit creep force on the wheel along x and along t, N.
    force_xt_n: [f64; 2],
    /// The friction limit μ N of the contact, N.
    friction_limit_n: f64,
}

impl CreepLink {
    /// A contact point out of contact, kept at the wheel's section and at the point's
    /// `offset` on the wheel (its own where known, else the last one), so that its rail and
    /// wheel accelerations are those of the step it enters contact.
    fn idle(wheel: usize, side: usize, x_m: f64, offset: [f64; 3]) -> Self {
        CreepLink {
            active: false,
            wheel,
            side,
            x_m,
            offset,
            ..CreepLink::default()
        }
    }

    /// The component along the contact tangent t of a rail point vector `[x, y, z, roll]`.
    fn t_of(&self, v: [f64; 4]) -> f64 {
        self.cos_g * v[1] + self.sin_g * v[2] + self.lever_m * v[3]
    }

    /// The component along t of a wheel point vector `[x, y, z]`.
    fn t_of_wheel(&self, v: [f64; 3]) -> f64 {
        self.cos_g * v[1] + self.sin_g * v[2]
    }

    /// The wheel's contact point and the unit direction x (`dir` 0) or t (1), as
    /// [`VehicleModel::wheelset_cross_inverse_mass`] takes them.
    fn wheel_direction(&self, dir: usize) -> (WheelsetPoint, [f64; 3], [f64; 3]) {
        let e = if dir == 0 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, self.cos_g, self.sin_g]
        };
        (WheelsetPoint::wheel(Side::BOTH[self.side]), self.offset, e)
    }
}

/// Buffers of the implicit rail-head creep solve (no allocation after the first step).
#[derive(Clone, Debug, Default)]
struct CreepWork {
    /// Explicit rail accelerations at each contact, `[x, y, z, roll]`.
    acc: Vec<[f64; 4]>,
    /// The active contacts (solved together).
    members: Vec<usize>,
    /// The rail's inverse cross masses between the members (same rail), row-major.
    w: Vec<[f64; 4]>,
    /// The rail's and the wheel's inverse cross masses along `[x, t]` between the members,
    /// `[rail x, rail t, wheel x, wheel t]`.
    w_total: Vec<[f64; 4]>,
    /// Dense system matrix and right-hand side (then solution).
    mat: Vec<f64>,
    rhs: Vec<f64>,
    /// Correction force per contact, `[along x, along t]`, N.
    df: Vec<[f64; 2]>,
}

/// Solve the dense `n × n` system `mat · z = rhs` (row-major) in place by Gaussian
/// elimination with partial pivoting; `rhs` becomes `z`. The implicit creep matrices
/// `I + c_a (W + Θ W_wheel) C` are non-singular for Θ = 0 or I (W positive semi-definite,
/// C ≥ 0 diagonal); with 0 < θ_p < 1 row by row that argument does not hold in general, but
/// the wheel's receptance is far below the rail head's and the matrix stays near I + c_a W C.
/// A zero pivot leaves that unknown at zero.
fn solve_dense_in_place(mat: &mut [f64], rhs: &mut [f64], n: usize) {
    for k in 0..n {
        let piv = (k..n)
            .max_by(|&i, &j| mat[i * n + k].abs().total_cmp(&mat[j * n + k].abs()))
            .unwrap_or(k);
        if piv != k {
            for c in 0..n {
                mat.swap(k * n + c, piv * n + c);
            }
            rhs.swap(k, piv);
        }
        let d = mat[k * n + k];
        if d == 0.0 {
            continue;
        }
        for i in k + 1..n {
            let f = mat[i * n + k] / d;
            if f == 0.0 {
                continue;
            }
            for c in k..n {
                mat[i * n + c] -= f * mat[k * n + c];
            }
            rhs[i] -= f * rhs[k];
        }
    }
    for k in (0..n).rev() {
        let mut s = rhs[k];
        for c in k + 1..n {
            s -= mat[k * n + c] * rhs[c];
        }
        let d = mat[k * n + k];
        rhs[k] = if d == 0.0 { 0.0 } else { s / d };
    }
}

/// Per-wheel contact state of the last evaluation.
#[derive(Clone, Copy, Debug, Default)]
struct WheelContact {
    s_m: f64,
    normal_n: f64,
    force_track: [f64; 3],
    creepage: [f64; 3],
    wear_depth_m: f64,
    wear_number_n: f64,
    rail_z_m: f64,
    /// Lateral shift of the wheelset relative to the track centre line (m).
    shift_m: f64,
    /// Contact angle of the wheel's contact point (rad).
    contact_angle_rad: f64,
    /// Lateral position of the contact point on the wheel from the nominal rolling circle (m).
    contact_y_m: f64,
}

#[derive(Clone, Copy, Debug)]
enum Channel {
    AxleboxAccelZ(usize, Side),
    WheelsetAccelZ(usize),
    NormalForce(usize, Side),
    LateralForce(usize, Side),
    CreepageX(usize, Side),
    CreepageY(usize, Side),
    Spin(usize, Side),
    WearNumber(usize, Side),
    RailDispZ(usize, Side),
    RailAccelZ(usize, Side),
    ContactAngle(usize, Side),
    ContactY(usize, Side),
    LateralShift(usize),
    ModalCoord(usize, usize),
}

type ChannelCtor = fn(usize, Side) -> Channel;

/// Wear of one patch: Eq. 11's depth within the tread band and the wear number (Eq. 12).
/// `strip_y_sign` turns the patch's strip coordinate into track y: +1 for the Hertz patch
/// (its lateral axis has a +cos γ track-y component on both wheels), σ for KP patches (whose
/// strip coordinate is positive towards the field side).
fn band_wear(
    fields: &polywear_contact::patch::ElementFields,
    creepage: [f64; 3],
    options: &PassOptions,
    strip_depth_m: &mut Vec<f64>,
    contact_y_m: f64,
    strip_y_sign: f64,
    cos_gamma: f64,
) -> (f64, f64) {
    let whole_patch = options.tread_band_half_width_m.is_infinite();
    let pw = patch_wear(
        fields,
        creepage,
        &options.wear_law,
        STEEL_DENSITY_KG_M3,
        (!whole_patch).then_some(&mut *strip_depth_m),
    );
    if whole_patch {
        return (pw.depth_per_pass_m, pw.wear_number_n);
    }
    let d = tread_band_depth(
        &pw,
        fields,
        strip_depth_m,
        contact_y_m,
        strip_y_sign * cos_gamma,
        options.tread_band_half_width_m,
    );
    (d, pw.wear_number_n)
}

/// Eq. 11's per-pass depth restricted to the tread band: the largest depth of the strips
/// whose lateral position on the wheel, `contact_y_m + y_strip·cos γ` (the patch's lateral
/// axis lies in the contact plane; `cos_gamma` carries the sign that turns the strip
/// coordinate into track y), is within `half_width_m` of the nominal rolling circle.
/// An infinite band gives the whole patch's maximum.
fn tread_band_depth(
    pw: &polywear_contact::wear::PatchWear,
    fields: &polywear_contact::patch::ElementFields,
    strip_depth_m: &[f64],
    contact_y_m: f64,
    cos_gamma: f64,
    half_width_m: f64,
) -> f64 {
    if half_width_m.is_infinite() {
        return pw.depth_per_pass_m;
    }
    fields
        .row_y_m
        .iter()
        .zip(strip_depth_m)
        .filter(|(y, _)| (contact_y_m + *y * cos_gamma).abs() <= half_width_m)
        .map(|(_, d)| *d)
        .fold(0.0, f64::max)
}

/// The coupled vehicle–track system.
pub struct CoupledSystem {
    /// The vehicle model (rigid or flexible wheelsets).
    pub vehicle: VehicleModel,
    track: Box<dyn TrackModel>,
    geometry: Box<dyn ContactGeometrySource>,
    irregularity: Box<dyn RailIrregularity>,
    flexibility: Flexibility,
    options: PassOptions,
    material: CombinedMaterial,
    fastsim: Fastsim,
    fastrip: Fastrip,
    kp: KpWorkspace,
    patch: StripPatch,
    f_ext: Vec<f64>,
    loads: Vec<RailLoad>,
    contacts: Vec<WheelContact>,
    /// Per-strip wear depth of the last patch (scratch), m.
    strip_depth_m: Vec<f64>,
    channel_list: Vec<Channel>,
    channel_names: Vec<String>,
    channel_values: Vec<f64>,
    // run state
    speed_m_s: f64,
    x0_m: f64,
    /// Position on the line of the beam's origin (moved on by a moving beam), m: the
    /// irregularity is read at beam position + this.
    beam_offset_m: f64,
    t_offset_s: f64,
    settling: bool,
    compute_wear: bool,
    rail_filter_alpha: f64,
    rail_vy_filtered: Vec<f64>,
    rail_vx_filtered: Vec<f64>,
    update_filters: bool,
    /// Per wheel: the creep damping of the last evaluation (implicit rail-head creep).
    creep_links: Vec<CreepLink>,
    /// Per wheel: the rail's corrected acceleration at the contact of the last evaluation,
    /// `[x, y, z, roll]` (m/s², rad/s²): the a_{n−1} term of the next velocity update,
    /// projected on that step's directions.
    creep_prev_acc: Vec<[f64; 4]>,
    /// Per wheel: the wheel's acceleration at the contact under the explicit forces of the
    /// step being computed, track frame `[x, y, z]` (m/s²): with `creep_yaw_slip_rate`, the
    /// wheel's side of the creepage's increment.
    creep_wheel_acc: Vec<[f64; 3]>,
    /// Per wheel: the rate of the yaw angle's slip term, `−ω r_c ψ̇` (m/s²), of the step
    /// being computed.
    creep_yaw_slip_rate: Vec<f64>,
    /// Per wheel: the wheel's final acceleration at the contact of the last evaluation (the
    /// a_{n−1} of the wheel's velocity update), `[x, y, z]`.
    creep_prev_wheel_acc: Vec<[f64; 3]>,
    /// The velocity-update coefficients (c_a, c_p) of the accelerations being computed.
    velocity_coefficients: (f64, f64),
    correction_loads: Vec<RailLoad>,
    creep_work: CreepWork,
    /// Per wheel: curvatures (A, B) and the Hertz semi-axes (a, b) at 1 N.
    hertz_cache: Vec<(f64, f64, f64, f64)>,
    hertz_table: crate::hertz_table::HertzTable,
    rail_point_mass_kg: f64,
}

const PENETRATION_LIMIT_M: f64 = 5e-3;

impl std::fmt::Debug for CoupledSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CoupledSystem")
            .field("flexibility", &self.flexibility)
            .field("vehicle_dofs", &self.vehicle.n_dof)
            .field("track_dofs", &self.track.n_dof())
            .finish()
    }
}

impl CoupledSystem {
    /// Combine a vehicle and a track (`ModalTrack` for Model-II/III, the lumped track for
    /// Model-I; a rigid-wheelset vehicle for Model-II) with a contact geometry and the rail
    /// irregularity. `young_modulus_pa`/`poisson_ratio` of the steel are for the patch.
    pub fn new(
        flexibility: Flexibility,
        vehicle: VehicleModel,
        track: Box<dyn TrackModel>,
        geometry: Box<dyn ContactGeometrySource>,
        irregularity: Box<dyn RailIrregularity>,
        options: PassOptions,
    ) -> Result<Self, DynamicsError> {
        options.validate()?;
        match flexibility {
            Flexibility::II if vehicle.is_flexible() => {
                return Err(DynamicsError::Model(
                    "Model-II needs rigid wheelsets (VehicleModel::rigid)".into(),
                ))
            }
            Flexibility::I | Flexibility::III if !vehicle.is_flexible() => {
                return Err(DynamicsError::Model(
                    "Model-I and -III need flexible wheelsets (VehicleModel::flexible)".into(),
                ))
            }
            _ => {}
        }
        let material = CombinedMaterial::identical(2.06e11, 0.28)?;
        let topt = TangentialOptions {
            elements_along_x: options.fastsim_elements_x,
            wear_substeps: options.wear_substeps,
            ..TangentialOptions::default()
        };
        let n_w = vehicle.wheelsets.len();
        let mut sys = CoupledSystem {
            f_ext: vec![0.0; vehicle.n_dof],
            loads: Vec::with_capacity(4 * n_w),
            contacts: vec![WheelContact::default(); 2 * n_w],
            strip_depth_m: Vec::with_capacity(64),
            vehicle,
            track,
            geometry,
            irregularity,
            flexibility,
            material,
            fastsim: Fastsim::new(topt),
            fastrip: Fastrip::new(topt),
            kp: KpWorkspace::new(KpOptions {
                variant: match options.normal_model {
                    NormalModel::MkpYaw => KpVariant::Kpec,
                    _ => KpVariant::Kp { epsilon: 0.55 },
                },
                strips_per_patch: options.strips,
                ..KpOptions::default()
            }),
            patch: StripPatch::hertz(0.006, 0.005, 1e5, options.strips),
            channel_list: Vec::new(),
            channel_names: Vec::new(),
            channel_values: Vec::new(),
            speed_m_s: options.speed_kmh / 3.6,
            x0_m: options.start_x_m,
            beam_offset_m: 0.0,
            t_offset_s: 0.0,
            settling: false,
            compute_wear: true,
            rail_filter_alpha: if options.rail_lateral_velocity_filter_hz > 0.0 {
                let tau =
                    1.0 / (2.0 * std::f64::consts::PI * options.rail_lateral_velocity_filter_hz);
                options.time_step_s / (tau + options.time_step_s)
            } else {
                1.0
            },
            rail_vy_filtered: vec![0.0; 2 * n_w],
            rail_vx_filtered: vec![0.0; 2 * n_w],
            hertz_cache: vec![(f64::NAN, f64::NAN, 0.0, 0.0); 4 * n_w],
            hertz_table: crate::hertz_table::HertzTable::new(),
            rail_point_mass_kg: 30.0,
            update_filters: true,
            creep_links: vec![CreepLink::default(); 4 * n_w],
            creep_prev_acc: vec![[0.0; 4]; 4 * n_w],
            creep_wheel_acc: vec![[0.0; 3]; 4 * n_w],
            creep_yaw_slip_rate: vec![0.0; 4 * n_w],
            creep_prev_wheel_acc: vec![[0.0; 3]; 4 * n_w],
            velocity_coefficients: (options.time_step_s, 0.0),
            correction_loads: Vec::with_capacity(4 * n_w),
            creep_work: CreepWork {
                df: vec![[0.0; 2]; 4 * n_w],
                ..CreepWork::default()
            },
            options,
        };
        sys.resolve_channels()?;
        sys.rail_point_mass_kg = sys.measure_rail_point_mass_kg();
        Ok(sys)
    }

    /// Replace the rail irregularity (e.g. another sample of the same spectrum for the
    /// next pass); the next [`CoupledSystem::run_pass`] runs on it.
    pub fn set_irregularity(&mut self, irregularity: Box<dyn RailIrregularity>) {
        self.irregularity = irregularity;
    }

    /// The flexibility model.
    pub fn flexibility(&self) -> Flexibility {
        self.flexibility
    }

    /// The names of the recorded channels, in the order of [`PassObserver::channels`].
    pub fn channel_names(&self) -> &[String] {
        &self.channel_names
    }

    /// Every channel name this system offers (what `"all"` expands to).
    pub fn available_channels(&self) -> Vec<String> {
        let mut v = Vec::new();
        for w in 0..self.vehicle.wheelsets.len() {
            let n = w + 1;
            v.push(format!("wheelset_accel_z_{n}"));
            v.push(format!("lateral_shift_{n}"));
            for side in Side::BOTH {
                let c = side.letter();
                for q in [
                    "axlebox_accel_z",
                    "normal_force",
                    "lateral_force",
                    "creepage_x",
                    "creepage_y",
                    "spin",
                    "wear_number",
                    "rail_disp_z",
                    "rail_accel_z",
                    "contact_angle",
                    "contact_y",
                ] {
                    v.push(format!("{q}_{n}{c}"));
                }
            }
            for k in 0..self.vehicle.wheelsets[w].modes.len() {
                v.push(format!("modal_coord_{n}_{}", k + 1));
            }
        }
        v
    }

    fn resolve_channels(&mut self) -> Result<(), DynamicsError> {
        let names: Vec<String> = if self.options.channels.iter().any(|c| c == "all") {
            self.available_channels()
        } else {
            self.options.channels.clone()
        };
        let n_w = self.vehicle.wheelsets.len();
        let mut list = Vec::new();
        for name in &names {
            let bad = || {
                DynamicsError::Param(ParamError::new(
                    "output.channels",
                    name,
                    "a channel of docs/CONTRACT.md or docs/guide/README.md \"Channels\" (e.g. normal_force_1l, wheelset_accel_z_1, modal_coord_1_2) or \"all\"",
                ))
            };
            let parse_ws = |s: &str| -> Option<(usize, Option<Side>)> {
                let (num, side) = match s.chars().last()? {
                    'l' => (&s[..s.len() - 1], Some(Side::Left)),
                    'r' => (&s[..s.len() - 1], Some(Side::Right)),
                    _ => (s, None),
                };
                let w: usize = num.parse().ok()?;
                if w == 0 || w > n_w {
                    return None;
                }
                Some((w - 1, side))
            };
            let ch = if let Some(rest) = name.strip_prefix("modal_coord_") {
                let mut it = rest.split('_');
                let w: usize = it.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
                let k: usize = it.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
                if w == 0 || w > n_w || k == 0 || k > self.vehicle.wheelsets[w - 1].modes.len() {
                    return Err(bad());
                }
                Channel::ModalCoord(w - 1, k - 1)
            } else if let Some(rest) = name.strip_prefix("wheelset_accel_z_") {
                match parse_ws(rest) {
                    Some((w, None)) => Channel::WheelsetAccelZ(w),
                    _ => return Err(bad()),
                }
            } else if let Some(rest) = name.strip_prefix("lateral_shift_") {
                match parse_ws(rest) {
                    Some((w, None)) => Channel::LateralShift(w),
                    _ => return Err(bad()),
                }
            } else {
                let table: [(&str, ChannelCtor); 11] = [
                    ("axlebox_accel_z_", Channel::AxleboxAccelZ),
                    ("normal_force_", Channel::NormalForce),
                    ("lateral_force_", Channel::LateralForce),
                    ("creepage_x_", Channel::CreepageX),
                    ("creepage_y_", Channel::CreepageY),
                    ("spin_", Channel::Spin),
                    ("wear_number_", Channel::WearNumber),
                    ("rail_disp_z_", Channel::RailDispZ),
                    ("rail_accel_z_", Channel::RailAccelZ),
                    ("contact_angle_", Channel::ContactAngle),
                    ("contact_y_", Channel::ContactY),
                ];
                let mut found = None;
                for (p, f) in table {
                    if let Some(rest) = name.strip_prefix(p) {
                        match parse_ws(rest) {
                            Some((w, Some(s))) => found = Some(f(w, s)),
                            _ => return Err(bad()),
                        }
                        break;
                    }
                }
                found.ok_or_else(bad)?
            };
            list.push(ch);
        }
        self.channel_values = vec![0.0; list.len()];
        self.channel_list = list;
        self.channel_names = names;
        Ok(())
    }

    fn n_vehicle(&self) -> usize {
        self.vehicle.n_dof
    }

    /// Highest natural frequency to check the time step against: the vehicle's, the
    /// track's, and the linearised Hertz spring on the unsprung side, Hz.
    pub fn highest_frequency_hz(&self) -> f64 {
        let fv = self.vehicle.highest_frequency_hz();
        let ft = self.track.highest_frequency_hz();
        // Hertz spring 1.5 K_H δ^½ at a nominal 125 kN wheel load against the rail's
        // vertical point mass at the contact (measured on the track model, see
        // `rail_point_mass_kg`; the wheel's side is far heavier and is neglected, which makes
        // the estimate an upper bound of the contact resonance).
        let cp = self.geometry.lookup(0.0, 0.0, Side::Left);
        let kh = cp.hertz_constant_n_per_m1_5;
        let d0 = (125e3 / kh).powf(2.0 / 3.0);
        let k_lin = 1.5 * kh * d0.sqrt();
        let fc = (k_lin / self.rail_point_mass_kg).sqrt() / (2.0 * std::f64::consts::PI);
        fv.max(ft).max(fc)
    }

    /// The rail's vertical point mass at a contact used by [`CoupledSystem::highest_frequency_hz`], kg.
    pub fn rail_point_mass_kg(&self) -> f64 {
        self.rail_point_mass_kg
    }

    /// The rail's vertical point mass at a contact, kg: `1/ΦᵀM⁻¹Φ` (the track's
    /// [`TrackModel::point_inverse_mass`], closed form) at the front wheelset's start
    /// position and at four more points over 0.6 m (a sleeper bay), the smallest (for a
    /// modal rail it falls as modes are added: the modes above the contact resonance make
    /// the rail locally lighter). 30 kg when the track has no vertical degree of freedom there
    /// (a rigid track has no contact resonance to bound).
    fn measure_rail_point_mass_kg(&self) -> f64 {
        let Some(front) = self.vehicle.wheelsets.first() else {
            return 30.0;
        };
        let m_min = (0..5)
            .map(|k| {
                let x = self.options.start_x_m + front.x_m + 0.15 * k as f64;
                let w = self.track.point_inverse_mass(0, Side::Left, x)[2];
                if w > 0.0 && w.is_finite() {
                    1.0 / w
                } else {
                    f64::INFINITY
                }
            })
            .fold(f64::INFINITY, f64::min);
        if m_min.is_finite() {
            m_min
        } else {
            30.0
        }
    }

    /// Evaluate the wheel/rail contact for the state and fill `f_ext`, `loads` and
    /// `contacts`. `surfaces` per wheel (index 2·wheelset + side), or round if empty.
    fn contact_forces(
        &mut self,
        t_s: f64,
        xv: &[f64],
        vv: &[f64],
        xt: &[f64],
        vt: &[f64],
        surfaces: &[&dyn WheelSurface],
    ) -> Result<(), StepError> {
        self.f_ext.iter_mut().for_each(|f| *f = 0.0);
        self.loads.clear();
        let v_nom = self.speed_m_s;
        let c_len = self.options.circumference_m;
        let h_rail = self.options.rail_contact_height_m;
        let mu = self.options.friction;
        let n_w = self.vehicle.wheelsets.len();
        // wheels; the creep links of the second contact points follow the primaries'
        let n_wheels = 2 * n_w;
        for w in 0..n_w {
            let ws = &self.vehicle.wheelsets[w];
            let d = ws.rigid_dof;
            let r0 = ws.rolling_radius_m;
            let b = ws.rolling_semi_distance_m;
            let omega = v_nom / r0;
            let x_w = self.x0_m + v_nom * t_s + ws.x_m + xv[d];
            // rails under the wheelset
            let mut rp = [polywear_track::RailPoint::default(); 2];
            let mut irr = [(0.0, 0.0); 2];
            // V·dz_irr/dx: the wheel rolling over a longitudinal slope of the rail top has its
            // contact ahead of the axle, so a wheel that follows the profile (ż = V z') does
            // not slip vertically. There is no lateral counterpart: the rail's material does
            // not move when its head is bent in plan, and the wheel's slip is ẏ − V ψ in the
            // absolute frame used here (ψ absolute); the alignment enters the contact only
            // through the geometry (the shift relative to the rails). Subtracting V·dy_irr/dx
            // as well (as before) gave a kinematically following wheelset (ẏ = V y', ψ = y')
            // a spurious lateral creepage −y' (≈ 1e-3 rms on FRA class 5).
            let mut irr_rate_z = [0.0; 2];
            let mut irr_slope_y = [0.0; 2];
            for side in Side::BOTH {
                let i = side.index();
                rp[i] = self.track.rail_point(xt, vt, 2 * w + i, side, x_w);
                let x_line = x_w + self.beam_offset_m;
                irr[i] = self.irregularity.at(side, x_line);
                let h = 1e-3;
                let (zp, yp) = self.irregularity.at(side, x_line + h);
                let (zm, ym) = self.irregularity.at(side, x_line - h);
                irr_rate_z[i] = v_nom * (zp - zm) / (2.0 * h);
                irr_slope_y[i] = (yp - ym) / (2.0 * h);
            }
            // Each wheel against its own rail (the table's two sides are independent), in
            // the rail's frame: the rail's rotation θ (the track plane's tilt by the
            // cross-level irregularity, about the rails' top, and, with
            // `rail_roll_in_geometry`, the rail's own roll about its torsion axis h below
            // the contact) turned back. The rail head's lateral
            // position at the contact height is y − hθ (as in its velocity below; plus the
            // irregularity's alignment ± half the gauge), the wheelset's relative roll
            // φ_w − θ, and its centre, r₀ above the rail top, is r₀θ further over in that
            // frame: the table rolls the wheelset about its centre, which moves its contact
            // by r₀ per radian, and a rail's rotation does not (without that term a rail's
            // roll of 1 mrad would have moved the contact like a 0.6 mm shift, and the loop
            // rolled a rail over within 8 ms). The contact frame is the table's turned by θ.
            // Before session 10 both wheels took the mean of the two rails (the gauge
            // irregularity and one rail's own lateral deflection never reached the
            // geometry), the rails' vertical difference as a roll, no rail roll and no
            // rotation of the frame.
            let (rail_head_y, rail_roll) = self.rail_frames(&rp, &irr, b);
            let frames = [0, 1]
                .map(|i| in_rail_frame(xv[d + 1], xv[d + 3], rail_head_y[i], rail_roll[i], r0));
            let shifts = frames.map(|f| f.0);
            let rolls_rel = frames.map(|f| f.1);
            // the wheelset against the track centre (the `lateral_shift` channel)
            let shift = xv[d + 1] - 0.5 * (rail_head_y[0] + rail_head_y[1]);
            let yaw = xv[d + 5];
            let beta = xv[d + 4];
            let beta_dot = vv[d + 4];
            // circumferential coordinate (rotation angle × r₀, spin perturbation included)
            let s_m = (v_nom * (t_s + self.t_offset_s) + beta * r0).rem_euclid(c_len);
            for side in Side::BOTH {
                let i = side.index();
                let sg = side.sign();
                let wi = 2 * w + i;
                let (shift_i, roll_rel) = (shifts[i], rolls_rel[i]);
                // the primary contact point and, on the Hertz path with two-point contact,
                // a second one (flange root or a second tread point) where the gap has a
                // second minimum: each is a contact of its own (its normal force from its
                // own compression, its own patch, creepages and creep link), summed on the
                // wheel and on the rail. The KP patches cover the whole gap instead.
                let (primary, second) = match self.options.normal_model {
                    NormalModel::Hertz if self.options.two_point_contact => {
                        self.geometry.lookup_with_second(shift_i, roll_rel, side)
                    }
                    _ => (self.geometry.lookup(shift_i, roll_rel, side), None),
                };
                // the creep links' step-to-step history (the implicit correction's a_{n−1})
                // follows the physical point: where the lower point changes (tread ↔ flange
                // root) the primary's slot now holds the point that was the second
                self.follow_contact_points(wi, n_wheels, primary, second);
                let point = WheelsetPoint::wheel(side);
                let (_, flex_v) = self.vehicle.flexible_point_motion(xv, vv, w, point);
                // the out-of-roundness under the contact and its slope, now and one step on
                // (the slope for the contact's shift ahead of the axle and its change over the
                // step, below)
                let (dr, dr_ds, dr_ds_next) = if self.settling || surfaces.is_empty() {
                    (0.0, 0.0, 0.0)
                } else {
                    let sf = &surfaces[wi.min(surfaces.len() - 1)];
                    let (dr, slope) = sf.radius_deviation_and_slope(s_m);
                    let s_next = (s_m + v_nom * self.options.time_step_s).rem_euclid(c_len);
                    (dr, slope, sf.radius_deviation_and_slope(s_next).1)
                };
                let z_rail = rp[i].z_m + irr[i].0;
                // rail material point at the contact: torsion axis + roll rate × (0, y_c, h)
                let rail_vy = rp[i].vy_m_s - h_rail * rp[i].roll_rate_rad_s;
                // low-pass filter of the rail's lateral contact velocity in the creepage (see
                // PassOptions::rail_lateral_velocity_filter_hz); updated once per step
                let rail_vy = if self.rail_filter_alpha < 1.0 && self.update_filters {
                    let f = &mut self.rail_vy_filtered[wi];
                    *f += self.rail_filter_alpha * (rail_vy - *f);
                    *f
                } else if self.rail_filter_alpha < 1.0 {
                    self.rail_vy_filtered[wi]
                } else {
                    rail_vy
                };
                let rail_vx = if self.rail_filter_alpha < 1.0 && self.update_filters {
                    let f = &mut self.rail_vx_filtered[wi];
                    *f += self.rail_filter_alpha * (rp[i].vx_m_s - *f);
                    *f
                } else if self.rail_filter_alpha < 1.0 {
                    self.rail_vx_filtered[wi]
                } else {
                    rp[i].vx_m_s
                };
                let mut record = WheelContact {
                    s_m,
                    rail_z_m: rp[i].z_m,
                    shift_m: shift,
                    contact_angle_rad: primary.contact_angle_rad,
                    contact_y_m: primary.wheel_lateral_offset_m,
                    ..WheelContact::default()
                };
                for k in 0..2 {
                    // the contact's creep link and Hertz cache: the primary's at the wheel's
                    // index, the second's after all primaries
                    let li = k * n_wheels + wi;
                    let cp = match (k, second) {
                        (0, _) => primary,
                        (_, Some(c)) => c,
                        _ => {
                            let off = self.creep_links[li].offset;
                            self.creep_links[li] = CreepLink::idle(wi, i, x_w, off);
                            continue;
                        }
                    };
                    let offset = [0.0, cp.wheel_lateral_offset_m, 0.0];
                    let (u, vel) = self.vehicle.point_kinematics(xv, vv, w, point, offset);
                    // seed Eq. 4: vertical compression, then normal compression
                    // The table's drop includes the wheel's rotation by the relative roll
                    // about its reference point (the tape circle's), so the wheel's vertical
                    // is taken there: the rigid roll's θ·y_c at the contact's offset y_c
                    // would count the rotation twice (≈ 25 µm at 1 mrad on a flange-root
                    // point 25 mm off the tape circle). The flexible rotations at the offset
                    // are not in the table and stay.
                    let u_z = u[2] - xv[d + 3] * offset[1];
                    // The rail's rotation θ enters through the table (the relative roll) and
                    // the frame (below); its lift at the wheel's reference point, (y_ref −
                    // y_axis)·θ, is left out: the tape circle lies within a few mm of the
                    // rail's axis (µm at mrad). It is not y_c·θ: the table's drop is that of
                    // the wheel's reference point, so the rail is taken there as well.
                    let delta_v = cp.drop_m - (u_z - z_rail) + dr;
                    let delta_n = delta_v * cp.contact_angle_rad.cos();
                    // the contact frame in the track's axes: the table's angle is the rail's,
                    // the rail turned by θ about x gives γ + σθ
                    let (sgam, cgam) = (cp.contact_angle_rad + sg * rail_roll[i]).sin_cos();
                    if k == 1 && !(delta_n > 0.0) {
                        // the second point is not in contact
                        self.creep_links[li] = CreepLink::idle(wi, i, x_w, offset);
                        continue;
                    }
                    if !(delta_n <= PENETRATION_LIMIT_M) {
                        return Err(StepError::Penetration {
                            location: format!("wheel {}{} at x = {x_w:.3} m", w + 1, side.letter()),
                            penetration_m: delta_n,
                            limit_m: PENETRATION_LIMIT_M,
                        });
                    }
                    // non-Hertzian normal contact on the profile gap when asked for and available
                    let gap = match self.options.normal_model {
                        NormalModel::Hertz => None,
                        _ if delta_n > 0.0 && k == 0 => {
                            self.geometry.gap_samples(shift_i, roll_rel, side)
                        }
                        _ => None,
                    };
                    let kp_yaw = match self.options.normal_model {
                        // the angle of attack: the yaw against the rail's own direction
                        // (its alignment and lateral bending), not the absolute yaw
                        NormalModel::MkpYaw => sg * (yaw - (rp[i].slope_y + irr_slope_y[i])),
                        _ => 0.0,
                    };
                    let normal = if let Some(g) = gap {
                        self.kp
                            .solve_penetration(g, kp_yaw, delta_n, self.material.contact_modulus_pa)
                            .map_err(|e| {
                                StepError::Model(format!(
                                    "wheel {}{}: KP: {e}",
                                    w + 1,
                                    side.letter()
                                ))
                            })?
                    } else if delta_n > 0.0 {
                        cp.hertz_constant_n_per_m1_5 * delta_n * delta_n.sqrt()
                    } else {
                        0.0
                    };
                    let use_kp = gap.is_some();
                    // slip velocity of the wheel's material point relative to the rail (track frame)
                    let r_c = cp.rolling_radius_m + dr;

                    // the rail's vertical velocity at this contact point
                    let rail_vz = rp[i].vz_m_s + cp.rail_lateral_offset_m * rp[i].roll_rate_rad_s;
                    let vs_x = v_nom + vel[0] - omega * r_c - rail_vx;
                    let vs_y = vel[1] - omega * yaw * r_c - rail_vy;
                    // the contact of an out-of-round wheel lies ahead of the axle by r₀ dΔr/ds
                    // (where its surface is parallel to the rail), so its material point moves
                    // vertically at ż − V dΔr/ds: a wheel that follows its polygon does not slip
                    let vs_z = vel[2] - v_nom * dr_ds - (rail_vz + irr_rate_z[i]);
                    let xi = vs_x / v_nom;
                    let eta = (vs_y * cgam + vs_z * sg * sgam) / v_nom;
                    // spin: (ω_wheel − ω_rail)·n, n = (0, −σ sin γ, cos γ); the rail's roll rate
                    // is about x and has no normal component
                    let om_y = omega + beta_dot + flex_v[4];
                    // the nominal spin about the rolled axle, ω (0, 1, φ_w), has ω φ_w about z:
                    // with the frame turned by the rail's rotation a wheelset rolled with its
                    // rails keeps its spin (before session 10 both were left out)
                    let om_z = vv[d + 5] + omega * xv[d + 3] + flex_v[5];
                    let phi = (-sg * sgam * om_y + cgam * om_z) / v_nom;
                    let mut fx = 0.0;
                    let mut fy = 0.0;
                    let mut mz = 0.0;
                    // linear creep coefficients G a b C11, G a b C22 and the linear force's
                    // magnitude, summed over the patches (for the implicit rail-head creep)
                    let mut lin = [0.0; 3];
                    let mut wear_depth = 0.0;
                    let mut wear_number = 0.0;
                    let input = TangentialInput {
                        creepage: [xi, eta, phi],
                        friction: mu,
                        shear_modulus_pa: self.material.shear_modulus_pa,
                        poisson_ratio: self.material.poisson_ratio,
                    };
                    if normal > 0.0 && use_kp {
                        // every KP patch: tangential solve, forces summed; wear depth per pass
                        // the largest of the patches' (Eq. 11 is a max over strips), wear
                        // numbers summed
                        // the patches' lateral coordinate is the gap samples' s, positive
                        // towards the field side: +t on the left wheel, −t on the right. The
                        // right wheel's patch is therefore solved with the creepages of its
                        // mirror image (η, φ → −η, −φ) and its lateral force and spin moment
                        // are turned back (before session 10 the right patch was solved
                        // reflected: 28 % less longitudinal force than the left at the same
                        // creepage on a centred wheelset)
                        let kp_input = TangentialInput {
                            creepage: [xi, sg * eta, sg * phi],
                            ..input
                        };
                        for patch in self.kp.patches() {
                            if patch.normal_force_n <= 0.0 {
                                continue;
                            }
                            let (res, fields) = match self.options.tangential_model {
                                TangentialModel::Fastsim => {
                                    (self.fastsim.solve(patch, &kp_input), self.fastsim.fields())
                                }
                                TangentialModel::Fastrip => {
                                    (self.fastrip.solve(patch, &kp_input), self.fastrip.fields())
                                }
                            };
                            let res = res.map_err(|e| {
                                StepError::Model(format!("wheel {}{}: {e}", w + 1, side.letter()))
                            })?;
                            fx += res.fx_n;
                            fy += sg * res.fy_n;
                            mz += sg * res.mz_nm;
                            let l = linear_creep(
                                self.material.shear_modulus_pa,
                                patch.equivalent_a_m,
                                patch.equivalent_b_m,
                                &res.kalker,
                                kp_input.creepage,
                            );
                            (0..3).for_each(|j| lin[j] += l[j]);
                            if self.compute_wear {
                                let (d, wn) = band_wear(
                                    fields,
                                    kp_input.creepage,
                                    &self.options,
                                    &mut self.strip_depth_m,
                                    cp.wheel_lateral_offset_m,
                                    sg,
                                    cgam,
                                );
                                wear_depth = f64::max(wear_depth, d);
                                wear_number += wn;
                            }
                        }
                    } else if normal > 0.0 {
                        // Hertz semi-axes: a, b ∝ N^{1/3} at fixed curvatures, so the elliptic
                        // solve is redone only when the curvatures of this wheel change
                        let cache = &mut self.hertz_cache[li];
                        if cache.0 != cp.curvature_a_1pm || cache.1 != cp.curvature_b_1pm {
                            if !(cp.curvature_a_1pm > 0.0 && cp.curvature_b_1pm > 0.0) {
                                return Err(StepError::Model(format!(
                                "wheel {}{}: Hertz needs positive relative curvatures, got A = {:.3e}, B = {:.3e} 1/m",
                                w + 1,
                                side.letter(),
                                cp.curvature_a_1pm,
                                cp.curvature_b_1pm
                            )));
                            }
                            let (a1, b1) = self.hertz_table.semi_axes_1n(
                                cp.curvature_a_1pm,
                                cp.curvature_b_1pm,
                                self.material.contact_modulus_pa,
                            );
                            *cache = (cp.curvature_a_1pm, cp.curvature_b_1pm, a1, b1);
                        }
                        let scale = normal.cbrt();
                        let (a_m, b_m) = (cache.2 * scale, cache.3 * scale);
                        self.patch.set_hertz(a_m, b_m, normal, self.options.strips);
                        let (res, fields) = match self.options.tangential_model {
                            TangentialModel::Fastsim => (
                                self.fastsim.solve(&self.patch, &input),
                                self.fastsim.fields(),
                            ),
                            TangentialModel::Fastrip => (
                                self.fastrip.solve(&self.patch, &input),
                                self.fastrip.fields(),
                            ),
                        };
                        let res = res.map_err(|e| {
                            StepError::Model(format!("wheel {}{}: {e}", w + 1, side.letter()))
                        })?;
                        fx = res.fx_n;
                        fy = res.fy_n;
                        mz = res.mz_nm;
                        lin = linear_creep(
                            self.material.shear_modulus_pa,
                            a_m,
                            b_m,
                            &res.kalker,
                            [xi, eta, phi],
                        );
                        if self.compute_wear {
                            (wear_depth, wear_number) = band_wear(
                                fields,
                                [xi, eta, phi],
                                &self.options,
                                &mut self.strip_depth_m,
                                cp.wheel_lateral_offset_m,
                                1.0,
                                cgam,
                            );
                        }
                    }
                    // force and moment on the wheel, track frame
                    let f = [
                        fx,
                        fy * cgam - normal * sg * sgam,
                        fy * sg * sgam + normal * cgam,
                    ];
                    let m = [0.0, -sg * sgam * mz, cgam * mz];
                    self.vehicle
                        .generalized_force_at(w, point, offset, f, m, &mut self.f_ext);
                    // the creep damping's saturation factor: the larger of the secant |T|/|T_lin|
                    // (the tangent across the force's direction) and the tangent along it for a
                    // Johnson–Vermeulen saturation, (1 − |T|/μN)^(2/3). The secant alone fails
                    // where the linear force is a poor guide to the force (spin on a
                    // non-Hertzian patch: |T| ≪ |T_lin| at a tangent near the linear one), and
                    // an underestimated damping leaves the rail-head loop explicit.
                    let t_force = fx.hypot(fy);
                    let sat = creep_damping_saturation(t_force, lin[2], mu * normal);
                    self.creep_links[li] = CreepLink {
                        active: normal > 0.0 && self.implicit_creep_active(),
                        wheel: wi,
                        side: i,
                        x_m: x_w,
                        offset,
                        c_x: sat * lin[0] / v_nom,
                        c_t: sat * lin[1] / v_nom,
                        cos_g: cgam,
                        sin_g: sg * sgam,
                        lever_m: sg * cp.rail_lateral_offset_m * sgam - h_rail * cgam,
                        omega_rc_m_s: omega * r_c,
                        radius_slip_rate_m_s2: -omega * v_nom * dr_ds,
                        polygon_vertical_slip_increment_m_s: -v_nom * (dr_ds_next - dr_ds),
                        force_xt_n: [fx, fy],
                        friction_limit_n: mu * normal,
                    };
                    let fr = [-f[0], -f[1], -f[2]];
                    // moment about the rail's torsion axis of the force at the contact point
                    // (lateral offset y_c, height h above the axis): (r × F)_x = y_c F_z − h F_y
                    let mx = cp.rail_lateral_offset_m * fr[2] - h_rail * fr[1] - m[0];
                    self.loads.push(RailLoad {
                        wheel: wi,
                        side,
                        x_m: x_w,
                        force_n: fr,
                        moment_x_nm: mx,
                    });
                    // the wheel's record: forces summed over its contact points, the primary's
                    // creepages, Eq. 11's depth the larger of the points' and Eq. 12's wear
                    // number summed (as over the KP patches)
                    record.normal_n += normal;
                    (0..3).for_each(|j| record.force_track[j] += f[j]);
                    if k == 0 {
                        record.creepage = [xi, eta, phi];
                    }
                    record.wear_depth_m = record.wear_depth_m.max(wear_depth);
                    record.wear_number_n += wear_number;
                }
                self.contacts[wi] = record;
            }
        }
        Ok(())
    }

    /// Keep the creep links' histories with their physical contact points: wheel `wi`'s
    /// primary link is `wi`, its second `n_wheels + wi`. When the points now looked up are
    /// nearer (on the wheel) to the other slot's last point than to their own — the lower
    /// point changed between the tread and the flange root, or the point left in contact
    /// was the second — the two slots' histories (rail and wheel accelerations of the last
    /// step, Hertz cache) are exchanged.
    fn follow_contact_points(
        &mut self,
        wi: usize,
        n_wheels: usize,
        primary: ContactPoint,
        second: Option<ContactPoint>,
    ) {
        let s = n_wheels + wi;
        let (prev0, prev1) = (
            self.creep_links[wi].offset[1],
            self.creep_links[s].offset[1],
        );
        let p = primary.wheel_lateral_offset_m;
        let swap = match second {
            // both points were in contact: keep each history with the nearer point
            Some(q) if self.creep_links[s].active => {
                let q = q.wheel_lateral_offset_m;
                (p - prev1).abs() + (q - prev0).abs() < (p - prev0).abs() + (q - prev1).abs()
            }
            // a second point appears: the former primary's history goes with whichever of
            // the two is nearer to it (the idle link's own offset is from whenever it was
            // last in contact, possibly an earlier pass, and must not decide: a resumed run
            // then drifted from an uninterrupted one)
            Some(q) => {
                let q = q.wheel_lateral_offset_m;
                (q - prev0).abs() < (p - prev0).abs()
            }
            None => self.creep_links[s].active && (p - prev1).abs() < (p - prev0).abs(),
        };
        if swap {
            self.creep_prev_acc.swap(wi, s);
            self.creep_prev_wheel_acc.swap(wi, s);
            self.hertz_cache.swap(wi, s);
        }
    }

    /// The implicit rail-head creep correction is used: asked for, and no rail-velocity
    /// filter (the filter's lag is the alternative stabiliser).
    fn implicit_creep_active(&self) -> bool {
        self.options.implicit_rail_creep && self.rail_filter_alpha >= 1.0
    }

    /// The rail head as the contact geometry takes it: its lateral position at the contact
    /// height `rail_contact_height_m` above the torsion axis (`y − hθ`, plus the
    /// irregularity's lateral `irr_lateral_m`) and the rail's own roll θ, both with θ only
    /// when `rail_roll_in_geometry` (else θ = 0 and the head is the axis's position).
    fn rail_head(&self, rp: &polywear_track::RailPoint, irr_lateral_m: f64) -> (f64, f64) {
        let torsion = if self.options.rail_roll_in_geometry {
            rp.roll_rad
        } else {
            0.0
        };
        let h = self.options.rail_contact_height_m;
        (rp.y_m - h * torsion + irr_lateral_m, torsion)
    }

    /// Both rails' frames under a wheelset (see `contact_forces`): per side the rail head's
    /// lateral position as the contact takes it ([`CoupledSystem::rail_head`], with the
    /// irregularity's alignment) and the rail's rotation θ, the track plane's tilt by the
    /// cross-level irregularity `(z_L − z_R)/2b` plus the rail's own roll when in the geometry.
    fn rail_frames(
        &self,
        rp: &[polywear_track::RailPoint; 2],
        irr: &[(f64, f64); 2],
        b: f64,
    ) -> ([f64; 2], [f64; 2]) {
        let tilt_irr = (irr[0].0 - irr[1].0) / (2.0 * b);
        let heads = [0, 1].map(|i| self.rail_head(&rp[i], irr[i].1));
        (
            heads.map(|(y, _)| y),
            heads.map(|(_, torsion)| torsion + tilt_irr),
        )
    }

    /// Implicit rail-head creep damping (called after the track's accelerations and a first
    /// evaluation of the vehicle's under the explicit forces, before the final one). The
    /// creep force acts on the rail head as a damper `c = ∂F/∂η / V` (≈ 5e5 N s/m
    /// laterally) on a point whose modal mass with modes to kilohertz is a few kg:
    /// explicitly that loop needs Δt < 2m/c. Here the force uses the rail's velocity at the
    /// END of the step relative to a share θ of the wheel's increment,
    /// `F = F_n − c (Δu_rail − θ Δu_wheel)` along the direction (backward Euler in that one
    /// term): with the increments predicted by Zhai's velocity update, `c_a a_n − c_p a_{n−1}`,
    /// on both sides (the wheel's from its accelerations under the explicit forces and the
    /// yaw angle's slip term `−ω r_c ψ̇ Δt`), and the inverse cross masses between the active
    /// contacts, the rail's `W_ij = Φ(x_i)ᵀM⁻¹Φ(x_j)` (same rail) and the wheel's
    /// `J_i M_v⁻¹ J_jᵀ` (same wheelset, rigid body and flexible modes), the increments solve
    /// `(I + c_a (W + θ W_wheel) C) r = Δu*_rail − θ Δu*_wheel` (per direction, the contact
    /// tangent and x), and the correction `−c r` is applied to the rail and, opposite, to the
    /// wheel, never taking the creep force past μN ([`friction_clamp`]). The share is
    /// `θ = k/(1 + k)` with the contact's stiffness ratio `k = c_a c W_ii`: a light rail head
    /// (the modal rail, k ≈ 25 at 1e-4 s) follows the wheel within the step, and the creep
    /// force must respond to the relative increment (θ → 1: with the rail's increment alone,
    /// sessions 4–6, a wheel and rail head moving together had their creep force shifted by
    /// `c Δu_rail`, an O(Δt) error the explicit creepage carried into the wear); a heavy rail
    /// body does not, and there the wheel's creep damping is better left to the explicit
    /// second-order update than made backward Euler (θ → 0). At 1e-4 s: the modal rail
    /// k ≈ 25 along t (θ 0.96) and 1.9 along x (the rod family's heavier point mass, θ 0.65);
    /// the lumped track 6.7 along t (its rail body's roll inertia under the lever, θ 0.87)
    /// and 0 along x (no longitudinal rail motion: no correction along x). With θ = 1 in
    /// both directions (along x on the lumped track the wheel's own creep damping then
    /// becomes backward Euler) Model-I's one-iteration growth rates were 33 % off at 1e-4 s,
    /// with θ = k/(1 + k) 1.5 %. The wheel's increment along x includes the
    /// out-of-roundness's kinematic `−ω Δr_c` ([`CreepLink`]'s `radius_slip_rate_m_s2`). The contacts are solved together because their cycles lock in phase through
    /// the cross receptances (neglected, each contact's corrected acceleration came out twice
    /// its own prediction at 40 km/h). As Δt → 0 the correction vanishes (consistent for any
    /// c and θ); a steady creep force is not changed. `c` is Kalker's linear coefficient
    /// times [`creep_damping_saturation`].
    fn implicit_creep_correction(&mut self, at: &mut [f64]) {
        if !self.implicit_creep_active() {
            return;
        }
        let (c_a, c_p) = self.velocity_coefficients;
        self.correction_loads.clear();
        // the explicit prediction Δ* = c_a a_n − c_p a_{n−1} per contact and direction
        let n_c = self.creep_links.len();
        let ws = &mut self.creep_work;
        ws.acc.clear();
        for wi in 0..n_c {
            let l = self.creep_links[wi];
            // a second contact point lies on its primary's rail section: the same rail
            // accelerations (the primaries come first)
            let a = if wi >= n_c / 2 {
                ws.acc[wi - n_c / 2]
            } else {
                self.track
                    .project_point(at, l.wheel, Side::BOTH[l.side], l.x_m)
            };
            ws.acc.push(a);
            if !l.active {
                // out of contact: no correction, but the rail's acceleration at the contact
                // is kept as the a_{n−1} of the step that regains it
                self.creep_prev_acc[wi] = a;
            }
        }
        // the active contacts, solved together: on one rail their mutual point receptances
        // through the rail are of the order of the self terms at the Nyquist frequency
        // (neglecting them left a locked 5 kHz cycle below 60 km/h); on one wheelset the
        // wheel's receptance (rigid body and flexible modes) couples its two contacts
        ws.members.clear();
        ws.members
            .extend((0..n_c).filter(|&wi| self.creep_links[wi].active));
        let n = ws.members.len();
        if n == 0 {
            return;
        }
        // W_pq: the rail's Φ(x_p)ᵀM⁻¹Φ(x_q) (same rail; also kept per direction
        // `[x, y, z, roll]` for the corrected accelerations) plus the wheel's J_p M_v⁻¹ J_qᵀ
        // (same wheelset), along `[x, t]`
        ws.w.clear();
        ws.w.resize(n * n, [0.0; 4]);
        ws.w_total.clear();
        ws.w_total.resize(n * n, [0.0; 4]);
        for p in 0..n {
            for q in p..n {
                let (wp, wq) = (ws.members[p], ws.members[q]);
                let (la, lb) = (self.creep_links[wp], self.creep_links[wq]);
                let mut tot = [0.0; 4];
                if la.side == lb.side {
                    let w = self.track.cross_inverse_mass(
                        Side::BOTH[la.side],
                        la.wheel,
                        la.x_m,
                        lb.wheel,
                        lb.x_m,
                    );
                    // symmetric: Φ(x_q)ᵀM⁻¹Φ(x_p) = Φ(x_p)ᵀM⁻¹Φ(x_q)
                    ws.w[p * n + q] = w;
                    ws.w[q * n + p] = w;
                    tot[0] = w[0];
                    tot[1] = la.cos_g * lb.cos_g * w[1]
                        + la.sin_g * lb.sin_g * w[2]
                        + la.lever_m * lb.lever_m * w[3];
                }
                if la.wheel / 2 == lb.wheel / 2 {
                    for (dir, t) in tot[2..].iter_mut().enumerate() {
                        *t = self.vehicle.wheelset_cross_inverse_mass(
                            la.wheel / 2,
                            la.wheel_direction(dir),
                            lb.wheel_direction(dir),
                        );
                    }
                }
                ws.w_total[p * n + q] = tot;
                ws.w_total[q * n + p] = tot;
            }
        }
        // longitudinal (x) and tangent (t) systems, (I + c_a (W + Θ W_wheel) C) r =
        // Δ*_rail − Θ Δ*_wheel (θ_p on row p), for the increments r of the rail's velocity
        // relative to the share θ of the wheel's: the creep force responds to the relative
        // velocity, and a wheel and a light rail head that move together (the modal rail
        // head follows the wheel up to kilohertz) do not change it. The wheel's increment
        // along x includes the out-of-roundness's −ω Δr_c (the rolling radius under the
        // contact changes by V Δt dΔr/ds over the step: the polygon drives the longitudinal
        // slip kinematically, and leaving that out while taking the wheel's dynamic
        // increment put the longitudinal creepage 15–26 % off at 1e-4 s on the modal rail).
        // Left out: the radius's change with the lateral shift (slow, and a jump where the
        // contact moves to the flange root) and the x–t coupling of the flexible modes'
        // receptance
        for dir in 0..2 {
            ws.mat.clear();
            ws.rhs.clear();
            for p in 0..n {
                let wi = ws.members[p];
                let lp = self.creep_links[wi];
                let (a, pr) = (ws.acc[wi], self.creep_prev_acc[wi]);
                let (aw, pw) = (self.creep_wheel_acc[wi], self.creep_prev_wheel_acc[wi]);
                let (d_star_rail, d_star_wheel) = if dir == 0 {
                    // the rolling radius's change over the step as the out-of-roundness
                    // rolls through the contact adds −ω Δr_c to the wheel's slip velocity
                    (
                        c_a * a[0] - c_p * pr[0],
                        c_a * aw[0] - c_p * pw[0] + (c_a - c_p) * lp.radius_slip_rate_m_s2,
                    )
                } else {
                    // the yaw angle's slip term −ω r_c ψ changes by −ω r_c ψ̇ Δt over
                    // the step (Δt = c_a − c_p in Zhai's update)
                    (
                        c_a * lp.t_of(a) - c_p * lp.t_of(pr),
                        c_a * lp.t_of_wheel(aw) - c_p * lp.t_of_wheel(pw)
                            + (c_a - c_p) * lp.cos_g * self.creep_yaw_slip_rate[wi]
                            + lp.sin_g * lp.polygon_vertical_slip_increment_m_s,
                    )
                };
                // the share θ of the wheel's increment: k/(1 + k), k = c_a c W_rail the
                // contact's own stiffness ratio. A light rail head (k ≫ 1: the modal rail
                // along t) follows the wheel within the step, and the creep force must see
                // the relative increment (θ → 1); a heavy rail body (k → 0: the lumped track
                // along x) does not, and the wheel's creep damping is better left to the
                // explicit second-order update (θ → 0) than made first-order backward Euler
                let c_own = if dir == 0 { lp.c_x } else { lp.c_t };
                let k = c_a * c_own * ws.w_total[p * n + p][dir];
                let theta = k / (1.0 + k);
                ws.rhs.push(d_star_rail - theta * d_star_wheel);
                for q in 0..n {
                    let lq = self.creep_links[ws.members[q]];
                    let cq = if dir == 0 { lq.c_x } else { lq.c_t };
                    let id = if p == q { 1.0 } else { 0.0 };
                    let w = ws.w_total[p * n + q];
                    ws.mat.push(id + c_a * (w[dir] + theta * w[2 + dir]) * cq);
                }
            }
            solve_dense_in_place(&mut ws.mat, &mut ws.rhs, n);
            for p in 0..n {
                let lp = self.creep_links[ws.members[p]];
                let c = if dir == 0 { lp.c_x } else { lp.c_t };
                ws.df[ws.members[p]][dir] = -c * ws.rhs[p];
            }
        }
        // the linearised correction never takes the creep force past the friction limit
        for &wi in &ws.members {
            let l = self.creep_links[wi];
            let f = l.force_xt_n;
            let d = [-ws.df[wi][0], -ws.df[wi][1]];
            let s = friction_clamp(f, d, l.friction_limit_n);
            ws.df[wi][0] *= s;
            ws.df[wi][1] *= s;
        }
        // the correction loads, and the corrected rail accelerations at the contacts (the
        // a_{n−1} of the next step): a_p + Σ_q W_pq f_q per direction, same rail
        for p in 0..n {
            let wi = ws.members[p];
            let l = self.creep_links[wi];
            let side = Side::BOTH[l.side];
            let mut a = ws.acc[wi];
            for q in 0..n {
                let lq = self.creep_links[ws.members[q]];
                if lq.side != l.side {
                    continue;
                }
                let [fx, ft] = ws.df[ws.members[q]];
                let w = ws.w[p * n + q];
                a[0] += w[0] * fx;
                a[1] += w[1] * ft * lq.cos_g;
                a[2] += w[2] * ft * lq.sin_g;
                a[3] += w[3] * ft * lq.lever_m;
            }
            self.creep_prev_acc[wi] = a;
            let [df_x, df_t] = ws.df[wi];
            let f_rail = [df_x, df_t * l.cos_g, df_t * l.sin_g];
            self.correction_loads.push(RailLoad {
                wheel: l.wheel,
                side,
                x_m: l.x_m,
                force_n: f_rail,
                moment_x_nm: l.lever_m * df_t,
            });
            let f_wheel = [-f_rail[0], -f_rail[1], -f_rail[2]];
            self.vehicle.generalized_force_at(
                l.wheel / 2,
                WheelsetPoint::wheel(side),
                l.offset,
                f_wheel,
                [0.0; 3],
                &mut self.f_ext,
            );
            let c = &mut self.contacts[l.wheel];
            (0..3).for_each(|j| c.force_track[j] += f_wheel[j]);
        }
        if !self.correction_loads.is_empty() {
            self.track
                .add_load_accelerations(&self.correction_loads, at);
        }
        // an idle second point's a_{n−1} is its section's corrected acceleration, which its
        // primary holds (the same rail section)
        let half = n_c / 2;
        for li in half..n_c {
            if !self.creep_links[li].active {
                self.creep_prev_acc[li] = self.creep_prev_acc[li - half];
            }
        }
    }

    /// The wheels' accelerations at their contact points from the vehicle accelerations
    /// `av` (track frame): into `creep_wheel_acc` with the yaw's slip rate `−ω r_c ψ̇`
    /// (the step's explicit prediction) or, with `final_step`, into
    /// `creep_prev_wheel_acc` (the a_{n−1} of the next step). No allocation.
    fn wheel_contact_accelerations(
        &mut self,
        xv: &[f64],
        vv: &[f64],
        av: &[f64],
        final_step: bool,
    ) {
        for wi in 0..self.creep_links.len() {
            let l = self.creep_links[wi];
            let w = l.wheel / 2;
            let side = Side::BOTH[l.side];
            let (_, a) =
                self.vehicle
                    .point_kinematics(xv, av, w, WheelsetPoint::wheel(side), l.offset);
            if final_step {
                self.creep_prev_wheel_acc[wi] = a;
            } else {
                let d = self.vehicle.wheelsets[w].rigid_dof;
                self.creep_wheel_acc[wi] = a;
                self.creep_yaw_slip_rate[wi] = -l.omega_rc_m_s * vv[d + 5];
            }
        }
    }

    fn fill_channels(&mut self, x: &[f64], v: &[f64], a: &[f64]) {
        let nv = self.n_vehicle();
        let (av, at) = a.split_at(nv);
        let _ = v;
        for (j, ch) in self.channel_list.iter().enumerate() {
            let c = |w: usize, s: Side| &self.contacts[2 * w + s.index()];
            self.channel_values[j] = match *ch {
                Channel::AxleboxAccelZ(w, s) => {
                    let (acc, _) = self.vehicle.point_kinematics(
                        av,
                        av,
                        w,
                        WheelsetPoint::journal(s),
                        [0.0; 3],
                    );
                    acc[2]
                }
                Channel::WheelsetAccelZ(w) => av[self.vehicle.wheelsets[w].rigid_dof + 2],
                Channel::NormalForce(w, s) => c(w, s).normal_n,
                Channel::LateralForce(w, s) => c(w, s).force_track[1],
                Channel::CreepageX(w, s) => c(w, s).creepage[0],
                Channel::CreepageY(w, s) => c(w, s).creepage[1],
                Channel::Spin(w, s) => c(w, s).creepage[2],
                Channel::WearNumber(w, s) => c(w, s).wear_number_n,
                Channel::RailDispZ(w, s) => c(w, s).rail_z_m,
                Channel::RailAccelZ(w, s) => {
                    // the rail's vertical acceleration at the wheel's contact point
                    let wi = 2 * w + s.index();
                    self.track
                        .project_point(at, wi, s, self.creep_links[wi].x_m)[2]
                }
                Channel::ContactAngle(w, s) => c(w, s).contact_angle_rad,
                Channel::ContactY(w, s) => c(w, s).contact_y_m,
                Channel::LateralShift(w) => c(w, Side::Left).shift_m,
                Channel::ModalCoord(w, k) => x[self.vehicle.wheelsets[w].modes[k].dof],
            };
        }
    }

    /// Run one pass: every pass starts at `start_x_m` with fresh filter and solver states (a
    /// pass depends only on the wheel surfaces: repeated calls give identical results); static
    /// guess with the wheelsets placed on the rails including the irregularity, damped
    /// settling on round wheels, then
    /// `options.revolutions` wheel revolutions at constant speed on the given wheel
    /// surfaces (one per wheel, index 2·wheelset + side (left 0, right 1); a single
    /// entry is used for every wheel; empty = round). Allocates only before the loop.
    pub fn run_pass(
        &mut self,
        surfaces: &[&dyn WheelSurface],
        observer: &mut dyn PassObserver,
    ) -> Result<PassSummary, DynamicsError> {
        let wall = std::time::Instant::now();
        let opt = self.options.clone();
        // Every pass starts from the same place with fresh filter states: a pass is a
        // function of the wheel surfaces only (repeatable iterations, resumable runs). Before
        // this reset the start drifted by the settling distance on every call and later
        // iterations began beyond the stretch of track built for the pass.
        self.x0_m = opt.start_x_m;
        self.beam_offset_m = 0.0;
        self.t_offset_s = 0.0;
        self.rail_vy_filtered.iter_mut().for_each(|v| *v = 0.0);
        self.rail_vx_filtered.iter_mut().for_each(|v| *v = 0.0);
        self.creep_prev_acc.iter_mut().for_each(|a| *a = [0.0; 4]);
        self.creep_wheel_acc.iter_mut().for_each(|a| *a = [0.0; 3]);
        self.creep_yaw_slip_rate.iter_mut().for_each(|a| *a = 0.0);
        self.creep_prev_wheel_acc
            .iter_mut()
            .for_each(|a| *a = [0.0; 3]);
        self.creep_links.iter_mut().for_each(|l| l.active = false);
        // Fresh contact solvers too: their element layouts are cached and rescaled from the
        // last patch built, so a reused solver gives results that differ in the last bits
        // from a fresh one (a resumed run, which builds a new system, then drifted from an
        // uninterrupted one by 1e-13 after one iteration). One allocation per pass.
        self.fastsim = Fastsim::new(self.fastsim.options);
        self.fastrip = Fastrip::new(self.fastrip.options);
        self.kp = KpWorkspace::new(*self.kp.options());
        self.hertz_cache
            .iter_mut()
            .for_each(|c| *c = (f64::NAN, f64::NAN, 0.0, 0.0));
        let f_max = self.highest_frequency_hz();
        check_time_step(opt.time_step_s, f_max)?;
        let nv = self.n_vehicle();
        let nt = self.track.n_dof();
        let n = nv + nt;
        // static guess: vehicle on springs (Hertz in series with ~1e8 N/m track), then the
        // track under those loads, then the wheelsets lowered onto the rails
        let guess = self
            .vehicle
            .static_equilibrium(&polywear_vehicle::WheelSupport::default())
            .map_err(|e| DynamicsError::Model(e.to_string()))?;
        let mut x0 = vec![0.0; n];
        let mut v0 = vec![0.0; n];
        x0[..nv].copy_from_slice(&guess.displacement);
        let loads: Vec<RailLoad> = (0..self.vehicle.wheelsets.len())
            .flat_map(|w| {
                let ws = &self.vehicle.wheelsets[w];
                let x = self.x0_m + ws.x_m;
                let l = guess.wheel_loads_n[w];
                Side::BOTH.map(|s| RailLoad::vertical(2 * w + s.index(), s, x, -l[s.index()]))
            })
            .collect();
        {
            let (xt, vt) = (&mut x0[nv..], &mut v0[nv..]);
            self.track
                .initial_state(&loads, xt, vt)
                .map_err(|e| DynamicsError::Model(e.to_string()))?;
        }
        // Place every wheelset on its rails as they are at its start position: the rail's
        // static deflection AND the irregularity (vertical and lateral, both rails). The
        // wheelset follows the rails' lateral position and cross-level, then is lowered to
        // the static Hertz compression. (Bug `blowup_initial_placement_irregular_track`:
        // placing it on the undeformed-by-irregularity rail gave a compression of
        // δ_static + z_irr at the first evaluation, 5.6 mm on an FRA class 5 track.)
        for w in 0..self.vehicle.wheelsets.len() {
            let d = self.vehicle.wheelsets[w].rigid_dof;
            let b = self.vehicle.wheelsets[w].rolling_semi_distance_m;
            let x_w = self.x0_m + self.vehicle.wheelsets[w].x_m;
            let mut zr = [0.0; 2];
            let mut yr = [0.0; 2];
            let mut roll_r = [0.0; 2];
            // the cross-level tilt (z_L − z_R)/2b as a sum over the sides; `rail_frames`
            // takes the difference first (the same to round-off: kept so that a pass's bits
            // stay those measured in seed-figures.md)
            let mut tilt = 0.0;
            for s in Side::BOTH {
                let i = s.index();
                let rp = self
                    .track
                    .rail_point(&x0[nv..], &v0[nv..], 2 * w + i, s, x_w);
                let (zi, yi) = self.irregularity.at(s, x_w);
                zr[i] = rp.z_m + zi;
                // the rail head as the contact sees it (see `contact_forces`)
                (yr[i], roll_r[i]) = self.rail_head(&rp, yi);
                tilt += s.sign() * zi / (2.0 * b);
            }
            let theta = roll_r.map(|r| r + tilt);
            let r0 = self.vehicle.wheelsets[w].rolling_radius_m;
            x0[d + 1] += 0.5 * (yr[0] + yr[1]) - r0 * (tilt + 0.5 * (roll_r[0] + roll_r[1]));
            x0[d + 3] += (zr[0] - zr[1]) / (2.0 * b);
            // each wheel to the static compression on its own rail: the table's drop at its
            // own shift and relative roll (a gauge change moves the two contacts apart), the
            // wheelset lowered by the mean and rolled by the difference
            let mut target = [0.0; 2];
            for s in Side::BOTH {
                let i = s.index();
                let (u, _) = self.vehicle.point_kinematics(
                    &x0[..nv],
                    &v0[..nv],
                    w,
                    WheelsetPoint::wheel(s),
                    [0.0; 3],
                );
                let (shift_i, roll_rel) = in_rail_frame(x0[d + 1], x0[d + 3], yr[i], theta[i], r0);
                let cp = self.geometry.lookup(shift_i, roll_rel, s);
                let l = guess.wheel_loads_n[w][i].max(1.0);
                let d0 =
                    (l / cp.hertz_constant_n_per_m1_5).powf(2.0 / 3.0) / cp.contact_angle_rad.cos();
                target[i] = (zr[i] + cp.drop_m - d0) - u[2];
            }
            x0[d + 2] += 0.5 * (target[0] + target[1]);
            x0[d + 3] += (target[0] - target[1]) / (2.0 * b);
        }
        let mut integ = ZhaiIntegrator::new(n, opt.time_step_s)?;
        integ.set_highest_frequency_hz(f_max);
        // damped settling on round wheels
        self.settling = true;
        self.compute_wear = false;
        self.t_offset_s = 0.0;
        {
            let mut ps = PassSystem {
                sys: self,
                surfaces,
                damping: opt.settle_damping_per_s,
            };
            let label = |e| relabel(e, "settling pre-run", 0, 0.0);
            integ.initialise(&mut ps, 0.0, &x0, &v0).map_err(label)?;
            let n_settle = (opt.settle_time_s / opt.time_step_s).round() as u64;
            for _ in 0..n_settle {
                integ.step(&mut ps).map_err(label)?;
                ps.sys.move_beam_on(&mut integ);
            }
        }
        let n_settle_steps = integ.step_index();
        let t_settle = integ.time_s();
        let settled: Vec<[f64; 2]> = (0..self.vehicle.wheelsets.len())
            .map(|w| {
                [
                    self.contacts[2 * w].normal_n,
                    self.contacts[2 * w + 1].normal_n,
                ]
            })
            .collect();
        // the pass: restart the integrator from the settled state, time measured from here
        self.settling = false;
        self.compute_wear = true;
        let xs = integ.x().to_vec();
        let vs = integ.v().to_vec();
        self.x0_m += self.speed_m_s * t_settle;
        self.t_offset_s = t_settle;
        let mut ps = PassSystem {
            sys: self,
            surfaces,
            damping: 0.0,
        };
        let mut integ = ZhaiIntegrator::new(n, opt.time_step_s)?;
        integ.set_highest_frequency_hz(f_max);
        let label = |e| relabel(e, "pass", n_settle_steps, t_settle);
        integ.initialise(&mut ps, 0.0, &xs, &vs).map_err(label)?;
        let duration = opt.revolutions as f64 * opt.circumference_m / ps.sys.speed_m_s;
        let steps = (duration / opt.time_step_s).round() as u64;
        let n_wheels = 2 * ps.sys.vehicle.wheelsets.len();
        let mut sum_n = vec![0.0; n_wheels];
        let mut prev_s: Vec<f64> = (0..n_wheels).map(|i| ps.sys.contacts[i].s_m).collect();
        let mut loss = 0u64;
        let c_len = opt.circumference_m;
        // per wheel: the lateral creepage's last two values, Σ η² and Σ (second difference)²,
        // to detect a limit cycle of the creep-force loop at the Nyquist frequency
        let mut nyq = vec![NyquistMonitor::default(); n_wheels];
        for k in 1..=steps {
            integ.step(&mut ps).map_err(label)?;
            ps.sys.move_beam_on(&mut integ);
            let t = integ.time_s();
            let mut lost = false;
            for i in 0..n_wheels {
                let c = ps.sys.contacts[i];
                let mut rolled = c.s_m - prev_s[i];
                if rolled < -0.5 * c_len {
                    rolled += c_len;
                }
                prev_s[i] = c.s_m;
                sum_n[i] += c.normal_n;
                lost |= c.normal_n <= 0.0;
                if c.normal_n > 0.0 {
                    nyq[i].add(c.creepage[1]);
                } else {
                    // out of contact: the creepage is kinematic only; restart the
                    // differences after the wheel lands
                    nyq[i].break_sequence();
                }
                observer.wheel_step(&WheelStep {
                    wheelset: i / 2,
                    side: Some(if i % 2 == 0 { Side::Left } else { Side::Right }),
                    time_s: t,
                    rolled_m: rolled,
                    s_m: c.s_m,
                    wear_depth_per_pass_m: c.wear_depth_m,
                    normal_force_n: c.normal_n,
                    wear_number_n: c.wear_number_n,
                });
            }
            if lost {
                loss += 1;
            }
            if !ps.sys.channel_list.is_empty() && k as usize % opt.record_every == 0 {
                ps.sys.fill_channels(integ.x(), integ.v(), integ.a());
                observer.channels(t, &ps.sys.channel_values);
            }
        }
        let mut warnings = Vec::new();
        for (i, m) in nyq.iter().enumerate() {
            let Some((ratio, amp)) = m.limit_cycle() else {
                continue;
            };
            let what = format!(
                "the lateral creepage of wheel {}{} carries a limit cycle at the Nyquist \
                 frequency {:.0} Hz (amplitude {amp:.1e}, {ratio:.2} of its step-to-step \
                 change): the creep force's loop through the rail head is {} at this step and \
                 speed ({:.1} km/h, time step {:.1e} s; the loop's gain grows as Δt/V)",
                i / 2 + 1,
                if i % 2 == 0 { 'l' } else { 'r' },
                0.5 / opt.time_step_s,
                if amp > NYQUIST_DEVELOPED {
                    "unstable"
                } else {
                    "marginally stable"
                },
                opt.speed_kmh,
                opt.time_step_s
            );
            if amp > NYQUIST_DEVELOPED {
                return Err(DynamicsError::Blowup {
                    step: n_settle_steps + steps,
                    time_s: t_settle + steps as f64 * opt.time_step_s,
                    cause: if opt.rail_lateral_velocity_filter_hz > 0.0 {
                        format!("{what}. Likely cause: the rail-velocity filter (simulation.rail_velocity_filter_hz = {} Hz) replaces the implicit rail-head creep damping and leaves the loop explicit; set it to 0, or lower simulation.time_step_s", opt.rail_lateral_velocity_filter_hz)
                    } else {
                        format!("{what}. Likely cause: the time step is too large for this speed; lower simulation.time_step_s")
                    },
                });
            }
            warnings.push(format!(
                "{what}; a smaller simulation.time_step_s removes it"
            ));
        }
        // the carbody's longitudinal velocity (its x DOF, relative to the nominal speed):
        // under traction or braking torques with no train to balance them the locomotive
        // accelerates, and the pass is no longer at operation.speed_kmh
        let carbody_vx = ps
            .sys
            .vehicle
            .bodies
            .iter()
            .find(|b| b.name == "carbody")
            .map_or(0.0, |b| integ.v()[b.first_dof]);
        let drift = carbody_vx / ps.sys.speed_m_s;
        if drift.abs() > SPEED_DRIFT_WARNING {
            warnings.push(format!(
                "the locomotive's speed drifted by {:+.1} % over the pass (carbody {carbody_vx:+.3} m/s): the traction/braking torques (vehicle.traction_torque_nm) are not balanced by a train; add wagons (vehicle.wagons.count) so that the pass runs at operation.speed_kmh",
                100.0 * drift
            ));
        }
        let mean: Vec<[f64; 2]> = (0..n_wheels / 2)
            .map(|w| [sum_n[2 * w] / steps as f64, sum_n[2 * w + 1] / steps as f64])
            .collect();
        Ok(PassSummary {
            steps,
            simulated_s: steps as f64 * opt.time_step_s,
            wall_s: wall.elapsed().as_secs_f64(),
            settled_wheel_loads_n: settled,
            mean_normal_force_n: mean,
            loss_of_contact_steps: loss,
            beam_moved_m: ps.sys.beam_offset_m,
            warnings,
        })
    }

    /// A moving beam ([`PassOptions::beam_window_m`]): once the vehicle has run that far
    /// on the beam since its start, move the beam on by whole sleeper spacings (up to the
    /// distance run) and carry the track's state over (the integrator's displacements,
    /// velocities and accelerations of the track DOFs), the vehicle's beam position and the
    /// beam's offset along the line with it. Between steps; nothing else holds a beam
    /// position from one step to the next.
    fn move_beam_on(&mut self, integ: &mut ZhaiIntegrator) {
        let w = self.options.beam_window_m;
        if w <= 0.0 || !self.track.has_beam() {
            return;
        }
        let run = self.x0_m + self.speed_m_s * integ.time_s() - self.options.start_x_m;
        if run < w {
            return;
        }
        let nv = self.n_vehicle();
        let [x, v, a, ap] = integ.fields_mut();
        let mut fields = [&mut x[nv..], &mut v[nv..], &mut a[nv..], &mut ap[nv..]];
        if let Some(moved) = self.track.shift_beam(run, &mut fields) {
            self.x0_m -= moved;
            self.beam_offset_m += moved;
            // the beam positions kept from the step just taken (read by the channels after
            // the step, before the next evaluation refreshes them) move with the beam
            for l in self.creep_links.iter_mut() {
                l.x_m -= moved;
            }
            for l in self.loads.iter_mut() {
                l.x_m -= moved;
            }
        }
    }

    /// The creepages `[ξ, η, φ]` of every wheel (index 2·wheelset + side) for a given
    /// vehicle state on an undeformed track at rest (for checks; allocates).
    pub fn creepages_at_state(
        &mut self,
        xv: &[f64],
        vv: &[f64],
    ) -> Result<Vec<[f64; 3]>, DynamicsError> {
        self.creepages_at_state_on(xv, vv, 0.0, &[])
    }

    /// [`CoupledSystem::creepages_at_state`] at time `t_s` of the pass with the wheels'
    /// out-of-roundness `surfaces` (as [`CoupledSystem::run_pass`] takes them).
    pub fn creepages_at_state_on(
        &mut self,
        xv: &[f64],
        vv: &[f64],
        t_s: f64,
        surfaces: &[&dyn WheelSurface],
    ) -> Result<Vec<[f64; 3]>, DynamicsError> {
        let nt = self.track.n_dof();
        let zt = vec![0.0; nt];
        self.settling = false;
        self.compute_wear = false;
        self.contact_forces(t_s, xv, vv, &zt, &zt, surfaces)
            .map_err(|e| DynamicsError::Model(e.to_string()))?;
        Ok(self.contacts.iter().map(|c| c.creepage).collect())
    }
}

/// Relabel an integrator blow-up of one phase of a pass: the step index and time become
/// those since the start of the settling (the settling and the pass restart the integrator
/// at step 0, t = 0), and the cause names the phase and the phase-local step.
fn relabel(e: DynamicsError, phase: &str, step0: u64, t0_s: f64) -> DynamicsError {
    match e {
        DynamicsError::Blowup {
            step,
            time_s,
            cause,
        } => DynamicsError::Blowup {
            step: step0 + step,
            time_s: t0_s + time_s,
            cause: format!("in the {phase} (its step {step}, t = {time_s:.6} s): {cause}"),
        },
        other => other,
    }
}

/// The geometry table's arguments for a wheel in its rail's frame: the lateral shift
/// `y_w − y_head + r₀θ` (the table rolls the wheelset about its centre, r₀ above the rail
/// top, and a rail's rotation θ does not move the contact like that) and the relative roll
/// `φ_w − θ`.
fn in_rail_frame(y_w: f64, roll_w: f64, head_y: f64, theta: f64, r0: f64) -> (f64, f64) {
    (y_w - head_y + r0 * theta, roll_w - theta)
}

/// Length of modal beam needed for a pass with `options` of `vehicle` (first to last
/// wheelset plus the distance run on the beam plus the track's end margins, rounded up to
/// whole sleeper spacings): pass it to `ModalTrack::new`. The distance is the settling's
/// and the pass's, or [`PassOptions::beam_window_m`] when that is shorter (a moving beam).
pub fn required_track_length_m(
    vehicle: &VehicleModel,
    track: &polywear_track::TrackParams,
    options: &PassOptions,
) -> Result<f64, ParamError> {
    // a move comes at the first step with at least the window run and takes whole
    // spacings: the vehicle runs up to max(window, one spacing) plus one step's travel
    let w = options.beam_window_m;
    let window = w.max(track.sleeper_spacing_m) + options.speed_kmh / 3.6 * options.time_step_s;
    let on_beam = if w > 0.0 && window < options.distance_m() {
        window
    } else {
        options.distance_m()
    };
    track_length_for(vehicle, track, options, on_beam)
}

/// Length of line a pass runs over, m: [`required_track_length_m`] of the whole settling and
/// pass distance, whether or not the beam moves on. Generate the track's irregularity over
/// it (a shorter one repeats along the pass).
pub fn required_line_length_m(
    vehicle: &VehicleModel,
    track: &polywear_track::TrackParams,
    options: &PassOptions,
) -> Result<f64, ParamError> {
    if options.beam_window_m > 0.0 && track.track_length_m.is_some() {
        // an explicit beam length is the moving beam's, checked against the window
        // (`required_track_length_m`); the line is the whole pass's all the same
        let line = polywear_track::TrackParams {
            track_length_m: None,
            ..track.clone()
        };
        return track_length_for(vehicle, &line, options, options.distance_m());
    }
    track_length_for(vehicle, track, options, options.distance_m())
}

fn track_length_for(
    vehicle: &VehicleModel,
    track: &polywear_track::TrackParams,
    options: &PassOptions,
    distance_m: f64,
) -> Result<f64, ParamError> {
    let xs: Vec<f64> = vehicle.wheelsets.iter().map(|w| w.x_m).collect();
    let front = xs.iter().cloned().fold(f64::MIN, f64::max);
    let rear = xs.iter().cloned().fold(f64::MAX, f64::min);
    // the beam starts at x = 0: the rear wheelset at the start must be inside the margin
    let end = options.start_x_m + front + distance_m;
    let l = track.track_length_m(front - rear, distance_m)?;
    if options.start_x_m + rear < track.sleeper_spacing_m {
        return Err(ParamError::new(
            "start_x_m",
            options.start_x_m,
            format!(
                "> {:.2} m (the rear wheelset must start on the beam)",
                -rear + track.sleeper_spacing_m
            ),
        ));
    }
    let l = l.max(end + track.track_end_margin_m);
    if track.track_length_m.is_some() {
        return Ok(l);
    }
    // a span count with a fast sine transform (even, 7-smooth), rounding up
    let s = track.sleeper_spacing_m;
    let spans = (l / s - 1e-9).ceil().max(4.0) as usize;
    Ok(polywear_track::params::next_even_smooth(spans) as f64 * s)
}

/// Windowed check of one wheel's lateral creepage for a limit cycle at the Nyquist
/// frequency. Per window of [`NYQUIST_WINDOW`] steps in contact: the phase-coherent Nyquist
/// amplitude `A = |Σ (−1)^k η_k| / n` against half the rms step-to-step change
/// `D = rms(η_k − η_{k−1}) / 2`. A cycle A(−1)^k gives A/D = 1 whatever else the signal
/// carries at low frequency; content in the wear band or a physical high-frequency
/// vibration (686 Hz seen on a 40 dB polygon at 60 km/h) has A/D ≪ 1 (a sine at ωΔt ≤ 0.4
/// puts < 1e-2 of its amplitude into A over a window). Loss of contact breaks the sequence.
#[derive(Clone, Copy, Debug, Default)]
struct NyquistMonitor {
    last: f64,
    /// Values since the last gap (the step-to-step change needs one before).
    run: u64,
    sign: f64,
    w_alt: f64,
    w_d1: f64,
    w_n: u32,
    /// Worst window so far: (A/D, A).
    worst: (f64, f64),
}

/// Steps per window of the Nyquist check (25.6 ms at Δt = 1e-4 s).
const NYQUIST_WINDOW: u32 = 256;

/// Half-width of [`WheelSurface::radius_deviation_and_slope`]'s default central difference,
/// m of arc.
const RADIUS_SLOPE_STEP_M: f64 = 1e-3;

/// Relative drift of the locomotive's speed over a pass above which the pass warns (the
/// wear is mapped at the nominal speed's passing frequencies).
const SPEED_DRIFT_WARNING: f64 = 0.01;

/// A Nyquist cycle above this amplitude (the scale of a tangent-track creepage itself) stops
/// the pass with an error; below it (and above [`NYQUIST_FLOOR`]) it is a warning.
const NYQUIST_DEVELOPED: f64 = 1e-3;

/// Nyquist amplitudes below this are not reported: a stable pass carries a coherent
/// residual of about 2e-6 (1 % of a tangent-track creepage of 3e-4, harmless for the wear);
/// the weakest harmful cycle seen was 1.6e-5–8e-5.
const NYQUIST_FLOOR: f64 = 1e-5;

impl NyquistMonitor {
    /// Forget the current window (a gap in the sequence).
    fn break_sequence(&mut self) {
        self.run = 0;
        self.w_alt = 0.0;
        self.w_d1 = 0.0;
        self.w_n = 0;
    }
    fn add(&mut self, eta: f64) {
        if self.run == 0 {
            self.last = eta;
            self.sign = 1.0;
            self.run = 1;
            return;
        }
        let d1 = eta - self.last;
        self.last = eta;
        self.run += 1;
        self.sign = -self.sign;
        self.w_alt += self.sign * eta;
        self.w_d1 += d1 * d1;
        self.w_n += 1;
        if self.w_n == NYQUIST_WINDOW {
            let n = f64::from(NYQUIST_WINDOW);
            let a = self.w_alt.abs() / n;
            let d = (self.w_d1 / n).sqrt() / 2.0;
            if d > 0.0 && a / d > self.worst.0 && a > NYQUIST_FLOOR {
                self.worst = (a / d, a);
            }
            self.w_alt = 0.0;
            self.w_d1 = 0.0;
            self.w_n = 0;
        }
    }
    /// `(A/D, A)` of the worst window when A/D > 0.4 and A > [`NYQUIST_FLOOR`]. Measured on
    /// the seed's flat case (class 5): stable passes have no window above the floor at 40–70
    /// km/h, 0.28 at 120 km/h, 0.23 with a 40 dB polygon losing contact at 60 km/h; the
    /// weakest cycle seen (Model-III, 60 km/h, Δt = 1e-4 s without the step scaling) 0.57
    /// (A = 4.1e-5), a developed one (40 km/h) 1.0 (A = 3.6e-3).
    fn limit_cycle(&self) -> Option<(f64, f64)> {
        (self.worst.0 > 0.4).then_some(self.worst)
    }
}

/// The factor `s ∈ [0, 1]` of a creep force correction `d` (on the wheel, `[x, t]`, N) that
/// keeps the corrected force `f + s d` within the friction limit `mu_n` (Coulomb): 1 when
/// `|f + d| ≤ μN`, else the root of `|f + s d| = max(μN, |f|)`.
fn friction_clamp(f: [f64; 2], d: [f64; 2], mu_n: f64) -> f64 {
    let lim = mu_n.max(f[0].hypot(f[1]));
    let g = [f[0] + d[0], f[1] + d[1]];
    let dd = d[0] * d[0] + d[1] * d[1];
    if g[0] * g[0] + g[1] * g[1] <= lim * lim || dd == 0.0 {
        return 1.0;
    }
    let fd = f[0] * d[0] + f[1] * d[1];
    let ff = f[0] * f[0] + f[1] * f[1];
    let disc = (fd * fd - dd * (ff - lim * lim)).max(0.0);
    ((-fd + disc.sqrt()) / dd).clamp(0.0, 1.0)
}

/// Saturation factor of the rail-head creep damping (1 linear, → 0 in full slip): the
/// larger of the secant `|T|/|T_lin|` and the Johnson–Vermeulen tangent
/// `(1 − |T|/(μN))^(2/3)` (of `F/μN = 1 − (1 − u/3)³`, `u = k s/(μN)`; Johnson & Vermeulen
/// 1964), capped at 1.
fn creep_damping_saturation(t_force_n: f64, t_linear_n: f64, mu_n: f64) -> f64 {
    let secant = if t_linear_n > 0.0 {
        t_force_n / t_linear_n
    } else {
        1.0
    };
    let tangent = if mu_n > 0.0 {
        (1.0 - (t_force_n / mu_n).min(1.0)).powf(2.0 / 3.0)
    } else {
        0.0
    };
    secant.max(tangent).min(1.0)
}

/// Kalker's linear creep coefficients of a patch, `[G a b C11, G a b C22, |T_lin|]`, with
/// `T_lin = G a b (C11 ξ, C22 η + √(ab) C23 φ)` the linear theory's tangential force for the
/// creepages `[ξ, η, φ]` (Kalker 1967; the FASTSIM flexibilities are fitted to these).
fn linear_creep(
    shear_modulus_pa: f64,
    a_m: f64,
    b_m: f64,
    k: &polywear_contact::kalker::KalkerCoefficients,
    creepage: [f64; 3],
) -> [f64; 3] {
    let gab = shear_modulus_pa * a_m * b_m;
    let [xi, eta, phi] = creepage;
    let fx = gab * k.c11 * xi;
    let fy = gab * (k.c22 * eta + (a_m * b_m).sqrt() * k.c23 * phi);
    [gab * k.c11, gab * k.c22, fx.hypot(fy)]
}

/// The coupled system with the pass's wheel surfaces, as a [`SecondOrderSystem`].
struct PassSystem<'a, 'b> {
    sys: &'a mut CoupledSystem,
    surfaces: &'a [&'b dyn WheelSurface],
    damping: f64,
}

impl SecondOrderSystem for PassSystem<'_, '_> {
    fn n_dof(&self) -> usize {
        self.sys.vehicle.n_dof + self.sys.track.n_dof()
    }
    fn accelerations(
        &mut self,
        t_s: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), StepError> {
        let nv = self.sys.vehicle.n_dof;
        let (xv, xt) = x.split_at(nv);
        let (vv, vt) = v.split_at(nv);
        self.sys
            .contact_forces(t_s, xv, vv, xt, vt, self.surfaces)?;
        let (av, at) = a.split_at_mut(nv);
        self.sys.track.accelerations(xt, vt, &self.sys.loads, at);
        let implicit = self.sys.implicit_creep_active();
        if implicit {
            // the wheels' accelerations under the explicit forces: their velocity
            // increments over the step are the wheel's side of the creepage's increment
            self.vehicle_accelerations(xv, vv, av);
            self.sys.wheel_contact_accelerations(xv, vv, av, false);
        }
        self.sys.implicit_creep_correction(at);
        self.vehicle_accelerations(xv, vv, av);
        if implicit {
            self.sys.wheel_contact_accelerations(xv, vv, av, true);
        }
        Ok(())
    }
    fn velocity_update_coefficients(&mut self, c_a: f64, c_p: f64) {
        self.sys.velocity_coefficients = (c_a, c_p);
    }
}

impl PassSystem<'_, '_> {
    /// The vehicle's accelerations under the current external forces (with the settling
    /// damping).
    fn vehicle_accelerations(&self, xv: &[f64], vv: &[f64], av: &mut [f64]) {
        self.sys.vehicle.accelerations(xv, vv, &self.sys.f_ext, av);
        if self.damping > 0.0 {
            for (a, v) in av.iter_mut().zip(vv) {
                *a -= self.damping * v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use polywear_track::{TrackError, TrackFrequencies, TrackParams};
    use polywear_vehicle::{LocomotiveParams, ModalSet, Mode, WheelsetParams};

    /// The tread band's selection of strips on a FASTSIM solution (Hertz 6 × 5 mm, 15 strips,
    /// creepages that slide part of the patch): an infinite band gives the whole patch's Eq. 11
    /// maximum; a band that covers the patch (contact at the rolling circle, ±10 mm) the
    /// same; a band of ±0.4 mm (less than one 0.67 mm strip) only the middle strip; a contact
    /// at the flange root (28 mm away) nothing. Selection is exact (no tolerance needed: the
    /// values are copies of the strips').
    #[test]
    fn tread_band_selects_strips_on_the_wheel() {
        let mut patch = StripPatch::default();
        patch.set_hertz(6e-3, 5e-3, 1.2e5, 15);
        let mut fs = Fastsim::new(TangentialOptions::default());
        let input = TangentialInput {
            creepage: [1e-3, 2e-3, 0.05],
            friction: 0.55,
            shear_modulus_pa: 8.0e10,
            poisson_ratio: 0.28,
        };
        fs.solve(&patch, &input).unwrap();
        let fields = fs.fields();
        let mut strips = Vec::new();
        let pw = patch_wear(
            fields,
            input.creepage,
            &WearLaw::default(),
            STEEL_DENSITY_KG_M3,
            Some(&mut strips),
        );
        assert!(pw.depth_per_pass_m > 0.0);
        let all = tread_band_depth(&pw, fields, &strips, 0.0, 1.0, f64::INFINITY);
        assert_eq!(all, pw.depth_per_pass_m);
        let covered = tread_band_depth(&pw, fields, &strips, 0.0, 1.0, 0.01);
        assert_eq!(covered, pw.depth_per_pass_m);
        let mid = fields.n_rows() / 2;
        let middle = tread_band_depth(&pw, fields, &strips, 0.0, 1.0, 4e-4);
        assert_eq!(middle, strips[mid]);
        assert!(middle < pw.depth_per_pass_m || pw.max_strip == mid);
        let flange = tread_band_depth(&pw, fields, &strips, -0.028, 0.9, 0.01);
        assert_eq!(flange, 0.0);
    }

    /// A rigid track at rest (zero DOFs): rail motion zero everywhere.
    struct RigidTrack;
    impl TrackModel for RigidTrack {
        fn n_dof(&self) -> usize {
            0
        }
        fn initial_state(
            &mut self,
            _l: &[RailLoad],
            _d: &mut [f64],
            _v: &mut [f64],
        ) -> Result<(), TrackError> {
            Ok(())
        }
        fn rail_point(
            &self,
            _d: &[f64],
            _v: &[f64],
            _w: usize,
            _s: Side,
            _x: f64,
        ) -> polywear_track::RailPoint {
            polywear_track::RailPoint::default()
        }
        fn accelerations(&mut self, _d: &[f64], _v: &[f64], _l: &[RailLoad], _a: &mut [f64]) {}
        fn add_load_accelerations(&mut self, _l: &[RailLoad], _a: &mut [f64]) {}
        fn cross_inverse_mass(
            &self,
            _s: Side,
            _a: usize,
            _xa: f64,
            _b: usize,
            _xb: f64,
        ) -> [f64; 4] {
            [0.0; 4]
        }
        fn highest_frequency_hz(&self) -> f64 {
            1.0
        }
        fn characteristic_frequencies(&self) -> TrackFrequencies {
            // test double: the coupled system never asks for these
            unreachable!("RigidTrack has no characteristic frequencies")
        }
    }

    fn rigid_vehicle() -> VehicleModel {
        VehicleModel::rigid(&LocomotiveParams::default(), &WheelsetParams::default()).unwrap()
    }

    /// A synthetic first-bending-like mode at `f_hz`: wheels move vertically in phase
    /// (0.03 kg^-1/2), journals opposite (−0.02), a mass-normalised amplitude of the order
    /// of a 2.5 t wheelset's bending mode.
    fn synthetic_modes(f_hz: f64) -> ModalSet {
        let mut shapes = [[0.0; 6]; 5];
        shapes[WheelsetPoint::WheelLeft.index()][2] = 0.03;
        shapes[WheelsetPoint::WheelRight.index()][2] = 0.03;
        shapes[WheelsetPoint::JournalLeft.index()][2] = -0.02;
        shapes[WheelsetPoint::JournalRight.index()][2] = -0.02;
        ModalSet {
            modes: vec![Mode {
                frequency_hz: f_hz,
                damping_ratio: Some(0.02),
                name: "synthetic bending".into(),
                shapes,
            }],
        }
    }

    /// Model-II's rigid vehicle on the rigid track with the conical contact, smooth track,
    /// default options (the creepage checks at a given state).
    fn rigid_track_system() -> CoupledSystem {
        CoupledSystem::new(
            Flexibility::II,
            rigid_vehicle(),
            Box::new(RigidTrack),
            conical(),
            Box::new(SmoothTrack),
            PassOptions::default(),
        )
        .unwrap()
    }

    fn conical() -> Box<ConicalContact> {
        Box::new(ConicalContact::new(ConicalGeometry::default()).unwrap())
    }

    /// The dense solve of the coupled implicit creep system: a 5 × 5 matrix of the form
    /// `I + c_a W C` (W a Gram matrix, so positive semi-definite, C ≥ 0 diagonal, with a
    /// zero entry as for a contact in full slip) and a known solution; the residual and the
    /// solution's error are round-off (asserted 1e-12 relative to the matrix's size ~30).
    #[test]
    fn dense_solve_of_the_coupled_creep_system() {
        let n = 5;
        let v: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let x = i as f64;
                [1.0 + 0.3 * x, (0.7 * x).sin(), 0.2 * x * x - 0.5]
            })
            .collect();
        let c = [3.0, 0.0, 10.0, 1.5, 7.0];
        let mut mat = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let w: f64 = (0..3).map(|k| v[i][k] * v[j][k]).sum();
                mat[i * n + j] = if i == j { 1.0 } else { 0.0 } + w * c[j];
            }
        }
        let z: Vec<f64> = (0..n).map(|i| 1.0 - 0.4 * i as f64).collect();
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| mat[i * n + j] * z[j]).sum())
            .collect();
        let m0 = mat.clone();
        solve_dense_in_place(&mut mat, &mut rhs, n);
        for i in 0..n {
            assert!(
                (rhs[i] - z[i]).abs() < 1e-12 * 30.0,
                "{i}: {} vs {}",
                rhs[i],
                z[i]
            );
            let r: f64 = (0..n).map(|j| m0[i * n + j] * rhs[j]).sum::<f64>()
                - (0..n).map(|j| m0[i * n + j] * z[j]).sum::<f64>();
            assert!(r.abs() < 1e-12 * 30.0);
        }
    }

    /// The friction clamp of the implicit creep correction, on exact cases (the corrected
    /// force `f + s d` on the circle |·| = μN).
    #[test]
    fn friction_clamp_keeps_the_corrected_force_within_mu_n() {
        // inside the limit: the correction is kept whole
        assert_eq!(friction_clamp([3e4, 0.0], [1e4, 0.0], 6e4), 1.0);
        // along the force: |3e4 + s·6e4| = 6e4 → s = 0.5 (exact)
        assert_eq!(friction_clamp([3e4, 0.0], [6e4, 0.0], 6e4), 0.5);
        // across it: |(3e4, s·8e4)| = 5e4 → s = 0.5 (3-4-5)
        let s = friction_clamp([3e4, 0.0], [0.0, 8e4], 5e4);
        assert!((s - 0.5).abs() < 1e-15, "{s}");
        // a correction back toward zero is never clamped
        assert_eq!(friction_clamp([5e4, 0.0], [-9e4, 0.0], 5e4), 1.0);
        // an explicit force already at the limit may not grow
        let s = friction_clamp([5e4, 0.0], [1e3, 2e3], 5e4);
        let g = (5e4 + s * 1e3_f64).hypot(s * 2e3);
        assert!(g <= 5e4 * (1.0 + 1e-12), "{g}");
    }

    /// The creep damping's saturation factor: 1 in the linear regime (|T| = |T_lin| ≪ μN);
    /// in full slip (|T| = μN) the secant μN/|T_lin| (the across-direction slope); a patch
    /// under spin whose force is far below the linear one at low friction use (|T| = 0.24
    /// |T_lin|, 7 % of μN, as measured on MKP-Yaw + FaStrip) the Johnson–Vermeulen tangent
    /// (1 − 0.07)^{2/3} = 0.953, not the secant 0.24.
    #[test]
    fn creep_damping_saturation_factor() {
        assert_eq!(creep_damping_saturation(1e3, 1e3, 7e4), 1.0);
        let s = creep_damping_saturation(7e4, 2e5, 7e4);
        assert!((s - 0.35).abs() < 1e-12, "{s}");
        let s = creep_damping_saturation(4.9e3, 4.9e3 / 0.24, 7e4);
        assert!((s - 0.93f64.powf(2.0 / 3.0)).abs() < 1e-12, "{s}");
        // no linear force (zero creepage): linear slope
        assert_eq!(creep_damping_saturation(0.0, 0.0, 7e4), 1.0);
    }

    /// The Nyquist check. A 300 Hz creepage (the top of the wear band) of 1e-4 at Δt = 1e-4 s:
    /// its alternating sum over a window leaks less than 5e-7 (computed here over every
    /// window), below the reporting floor 1e-5, so no window is recorded at all. The same
    /// plus an alternating 1e-5 (10 % of it), with a gap every 1000 samples: a cycle, its
    /// amplitude recovered within 5 % (the leak is 5 % of it at most). The same signal with
    /// a gap every 200 samples (shorter than the 256-sample window: every gap restarts the
    /// window, so none fills): never a cycle. A signal at round-off scale: never.
    #[test]
    fn nyquist_monitor_separates_the_wear_band_from_a_limit_cycle() {
        let dt = 1e-4;
        let w = 2.0 * std::f64::consts::PI * 300.0;
        let mut band = NyquistMonitor::default();
        let mut cycle = NyquistMonitor::default();
        let mut gaps = NyquistMonitor::default();
        let mut tiny = NyquistMonitor::default();
        let sine = |k: usize| 1e-4 * (w * k as f64 * dt).sin();
        for k in 0..20000 {
            let e = sine(k);
            let alt = if k % 2 == 0 { 1e-5 } else { -1e-5 };
            band.add(e);
            if k % 1000 == 500 {
                cycle.break_sequence();
            } else {
                cycle.add(e + alt);
            }
            if k % 200 == 0 {
                gaps.break_sequence();
            } else {
                gaps.add(e + alt);
            }
            tiny.add(1e-9 * (e * 1e4 + alt * 1e5));
        }
        let n = NYQUIST_WINDOW as usize;
        let leak = (0..20000 / n)
            .map(|m| {
                let s: f64 = (0..n)
                    .map(|j| if j % 2 == 0 { 1.0 } else { -1.0 } * sine(1 + m * n + j))
                    .sum();
                s.abs() / n as f64
            })
            .fold(0.0, f64::max);
        assert!(leak < 5e-7, "{leak}");
        assert!(band.limit_cycle().is_none(), "{:?}", band.worst);
        assert_eq!(band.worst, (0.0, 0.0), "nothing above the floor");
        let (ratio, amp) = cycle
            .limit_cycle()
            .expect("the alternating part is a cycle");
        assert!(ratio > 0.5, "{ratio}");
        assert!((amp / 1e-5 - 1.0).abs() < 0.05, "{amp}");
        assert!(gaps.limit_cycle().is_none(), "{:?}", gaps.worst);
        assert_eq!(gaps.worst, (0.0, 0.0));
        assert!(tiny.limit_cycle().is_none());
    }

    /// A wheel whose centre follows its out-of-roundness (ż = V dΔr/ds, the contact lying
    /// r₀ dΔr/ds ahead of the axle where the surface is parallel to the rail) does not slip:
    /// its material point at the contact has no vertical velocity, so the lateral creepage
    /// (which takes σ sin γ of the vertical slip) is zero; a wheel held still over the same
    /// slope approaches the rail at −V dΔr/ds and slips by −σ sin γ dΔr/ds. A 20th-order
    /// polygon of 30 µm at its steepest (dΔr/ds = 9.6e-4) on the conical test geometry
    /// (γ = 0.075 rad): expected η = 0 and ∓7.2e-5 to the central difference's 1e-6 of the
    /// slope (1 mm step on a 196 mm wavelength), asserted to 1 %.
    #[test]
    fn a_wheel_following_its_polygon_does_not_slip() {
        struct Poly;
        impl WheelSurface for Poly {
            fn radius_deviation_m(&self, s_m: f64) -> f64 {
                30e-6 * (2.0 * std::f64::consts::PI * 20.0 * s_m / 3.927).sin()
            }
        }
        let mut sys = rigid_track_system();
        let ws = sys.vehicle.wheelsets[0].clone();
        let vv = sys.options.speed_kmh / 3.6;
        let n = sys.vehicle.n_dof;
        let (x, mut vel) = (vec![0.0; n], vec![0.0; n]);
        let d = ws.rigid_dof;
        // at t = 0 the arc under the contact is 0, where the polygon is steepest
        let slope = 30e-6 * 2.0 * std::f64::consts::PI * 20.0 / 3.927;
        let surfaces: [&dyn WheelSurface; 1] = [&Poly];
        let still = sys.creepages_at_state_on(&x, &vel, 0.0, &surfaces).unwrap();
        vel[d + 2] = vv * slope;
        let following = sys.creepages_at_state_on(&x, &vel, 0.0, &surfaces).unwrap();
        let gam = ConicalGeometry::default().conicity + ConicalGeometry::default().cant_rad;
        for (i, sg) in [(0usize, 1.0), (1, -1.0)] {
            let expected = -sg * gam.sin() * slope;
            assert!(
                following[i][1].abs() < 0.01 * expected.abs(),
                "side {i}: following wheel slips laterally, eta {:e}",
                following[i][1]
            );
            assert!(
                (still[i][1] - expected).abs() < 0.01 * expected.abs(),
                "side {i}: eta {:e} vs {expected:e}",
                still[i][1]
            );
        }
    }

    #[test]
    fn coupled_creepages_linearised_wheelset() {
        // Classic linearised creepages of a wheelset on a rigid track (e.g. Garg & Dukkipati;
        // Wickens), conicity λ, contact angle γ, with our frame (ξ along x, η along the
        // tangent t = (0, cos γ, σ sin γ), spin about n into the wheel):
        //   ξ_L,R = ∓ λ y / r₀ ∓ b ψ̇ / V − r₀ β̇ / V
        //   η_L,R = (ẏ / V − ψ) cos γ
        //   φ_L,R = ∓ sin γ / r₀ + ψ̇ cos γ / V
        // (β the spin perturbation). The velocity-built creepages keep second-order terms
        // (λ y ψ, the rolling-radius change in the yaw coupling): the tolerance is 1 % of each
        // term's magnitude, far below what any sign error (100 % or 200 %) would produce.
        let mut sys = rigid_track_system();
        let ws = sys.vehicle.wheelsets[0].clone();
        let opts = sys.options.clone();
        let n = sys.vehicle.n_dof;
        let (mut x, mut vel) = (vec![0.0; n], vec![0.0; n]);
        let d = ws.rigid_dof;
        let (y, psi, yd, psid, betad) = (2e-3, 1e-3, 0.01, 0.02, 0.01);
        let g = ConicalGeometry::default();
        let (lam, r0, b) = (g.conicity, ws.rolling_radius_m, ws.rolling_semi_distance_m);
        x[d + 1] = y;
        x[d + 3] = lam * y / b;
        x[d + 5] = psi;
        vel[d + 1] = yd;
        vel[d + 4] = betad;
        vel[d + 5] = psid;
        let c = sys.creepages_at_state(&x, &vel).unwrap();
        let vv = opts.speed_kmh / 3.6;
        let gam = g.conicity + g.cant_rad;
        for (i, sg) in [(0usize, 1.0), (1, -1.0)] {
            let xi = -sg * lam * y / r0 - sg * b * psid / vv - r0 * betad / vv;
            let eta = (yd / vv - psi) * gam.cos();
            let phi = -sg * gam.sin() / r0 + psid * gam.cos() / vv;
            let scale_xi = lam * y / r0 + b * psid / vv + r0 * betad / vv;
            assert!(
                (c[i][0] - xi).abs() < 0.01 * scale_xi,
                "xi side {i}: {} vs {xi}",
                c[i][0]
            );
            assert!(
                (c[i][1] - eta).abs() < 0.01 * (yd / vv + psi),
                "eta side {i}: {} vs {eta}",
                c[i][1]
            );
            assert!(
                (c[i][2] - phi).abs() < 0.01 * phi.abs(),
                "phi side {i}: {} vs {phi}",
                c[i][2]
            );
        }
    }

    /// A long-wave irregularity with a level offset: both rails 6 mm up (more than the
    /// 5 mm penetration limit on its own), a 2 mm vertical wave of 25 m wavelength on the
    /// left rail only (cross-level) and a 3 mm lateral wave of 40 m.
    struct LongWaveTrack;
    impl RailIrregularity for LongWaveTrack {
        fn at(&self, side: Side, x_m: f64) -> (f64, f64) {
            let tau = 2.0 * std::f64::consts::PI;
            let wave = if side == Side::Left {
                2e-3 * (tau * x_m / 25.0).sin()
            } else {
                0.0
            };
            (6e-3 + wave, 3e-3 * (tau * x_m / 40.0).sin())
        }
    }

    fn irregular_system(settle_time_s: f64) -> CoupledSystem {
        let opts = PassOptions {
            revolutions: 1,
            settle_time_s,
            ..PassOptions::default()
        };
        CoupledSystem::new(
            Flexibility::II,
            rigid_vehicle(),
            Box::new(RigidTrack),
            conical(),
            Box::new(LongWaveTrack),
            opts,
        )
        .unwrap()
    }

    #[test]
    fn blowup_initial_placement_irregular_track() {
        // Regression of the blow-up "penetration 5.6e-3 m at step 0" of `polywear run` on an
        // FRA class 5 track: the wheelsets were lowered onto the rails without the
        // irregularity, so the first evaluation saw δ_static + z_irr. With a 6 mm level
        // offset the old placement fails at once (6 mm > 5 mm limit). Fixed: the pass runs
        // without loss of contact and, after settling, the wheels carry the vehicle's weight:
        // Σ N = M g within 2 % (the 25 m, 2 mm cross-level wave at 20.8 m/s is a 0.83 Hz
        // input, its vertical acceleration (2π·0.83)²·1 mm = 0.03 m/s² at the track centre is
        // 0.3 % of g; the rest of the margin is the settling's residual motion).
        let mut sys = irregular_system(0.3);
        let total = LocomotiveParams::default().total_mass_kg() * polywear_common::GRAVITY_M_S2;
        let s = sys.run_pass(&[], &mut ChannelRecorder::default()).unwrap();
        let sum: f64 = s.settled_wheel_loads_n.iter().flatten().sum();
        println!("settled sum of wheel loads {sum:.1} N vs weight {total:.1} N");
        assert!((sum / total - 1.0).abs() < 0.02, "{sum} vs {total}");
        assert_eq!(s.loss_of_contact_steps, 0);
    }

    #[test]
    fn blowup_repeated_passes_start_at_the_same_place() {
        // Second half of the same bug: `run_pass` advanced the start position by the
        // settling distance on every call, so the third iteration of a run began 8 m further
        // on, beyond the stretch of track (and irregularity) built for the pass. Two passes
        // of the same system must now be identical bit for bit (deterministic integration
        // from the same start).
        let mut sys = irregular_system(0.1);
        let a = sys.run_pass(&[], &mut ChannelRecorder::default()).unwrap();
        let b = sys.run_pass(&[], &mut ChannelRecorder::default()).unwrap();
        assert_eq!(a.mean_normal_force_n, b.mean_normal_force_n);
        assert_eq!(a.settled_wheel_loads_n, b.settled_wheel_loads_n);
    }

    #[test]
    fn blowup_label_names_phase_step_and_time() {
        // A 20 mm bump on the wheel (far beyond any polygon) overruns the 5 mm penetration
        // limit in the pass, not in the settling (round wheels there). The error must say so
        // and count its step and time from the start of the settling (1000 settling steps of
        // 1e-4 s): step ≥ 1000 and t ≥ 0.1 s.
        struct Bump;
        impl WheelSurface for Bump {
            fn radius_deviation_m(&self, s_m: f64) -> f64 {
                if (1.0..1.05).contains(&s_m) {
                    0.02
                } else {
                    0.0
                }
            }
        }
        let mut sys = irregular_system(0.1);
        let surfaces: [&dyn WheelSurface; 1] = [&Bump];
        let e = sys
            .run_pass(&surfaces, &mut ChannelRecorder::default())
            .unwrap_err();
        println!("{e}");
        match e {
            DynamicsError::Blowup {
                step,
                time_s,
                cause,
            } => {
                assert!(step >= 1000 && time_s >= 0.1 - 1e-9, "{step} {time_s}");
                assert!(cause.starts_with("in the pass"), "{cause}");
                assert!(cause.contains("penetration"), "{cause}");
            }
            other => panic!("unexpected error {other}"),
        }
    }

    fn modal_track(v: &VehicleModel, opts: &PassOptions) -> Box<dyn TrackModel> {
        let tp = TrackParams {
            irregularity_class: 0,
            cutoff_frequency_hz: 2000.0,
            ..TrackParams::default()
        };
        let l = required_track_length_m(v, &tp, opts).unwrap();
        Box::new(polywear_track::modal::ModalTrack::new(&tp, l).unwrap())
    }

    #[test]
    fn coupled_static_wheel_loads_and_smooth_run() {
        // Model-II, round wheels, smooth track. (1) After settling, every wheel carries the
        // axle-load share (total mass g / 8) within 2 %: the locomotive is symmetric, but the
        // nose-suspended motors shift load between the axles of a bogie by design, by about
        // 1 %. (2) Steady running: |ξ|, |η| stay below 1e-4 (a lateral shift of 1 mm on a
        // 1:20 cone gives ξ = 8e-5). (3) The wear per pass accumulated on 32 circumferential
        // bins weighted by the rolled distance is uniform within 5 % (the sleeper-passing
        // modulation of the normal force is ≈ 1 % and maps to wear at a wavelength that does
        // not divide C): no spurious pattern.
        let v = rigid_vehicle();
        let total = LocomotiveParams::default().total_mass_kg() * polywear_common::GRAVITY_M_S2;
        let opts = PassOptions {
            revolutions: 1,

            channels: vec![
                "creepage_x_1l".into(),
                "creepage_y_1l".into(),
                "normal_force_1l".into(),
            ],
            ..PassOptions::default()
        };
        let track = modal_track(&v, &opts);
        let mut sys = CoupledSystem::new(
            Flexibility::II,
            v,
            track,
            conical(),
            Box::new(SmoothTrack),
            opts.clone(),
        )
        .unwrap();
        struct Obs {
            rec: ChannelRecorder,
            bins: Vec<f64>,
            weight: Vec<f64>,
        }
        impl PassObserver for Obs {
            fn wheel_step(&mut self, s: &WheelStep) {
                if s.wheelset == 0 && s.side == Some(Side::Left) {
                    let nb = self.bins.len();
                    let j = ((s.s_m / 3.927) * nb as f64) as usize % nb;
                    self.bins[j] += s.wear_depth_per_pass_m * s.rolled_m;
                    self.weight[j] += s.rolled_m;
                }
            }
            fn channels(&mut self, t: f64, v: &[f64]) {
                self.rec.channels(t, v);
            }
        }
        let mut obs = Obs {
            rec: ChannelRecorder::default(),
            bins: vec![0.0; 32],
            weight: vec![0.0; 32],
        };
        let s = sys.run_pass(&[], &mut obs).unwrap();
        println!("{s:?}");
        let share = total / 8.0;
        for l in &s.settled_wheel_loads_n {
            for &f in l {
                assert!(
                    (f / share - 1.0).abs() < 0.02,
                    "wheel load {f} vs share {share}"
                );
            }
        }
        let xi = obs.rec.column(0);
        let eta = obs.rec.column(1);
        // every step of the pass recorded (record_every = 1): the maxima below are over it
        assert_eq!(xi.len() as u64, s.steps);
        let xmax = xi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let emax = eta.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        println!("max |xi| {xmax:e}, max |eta| {emax:e}");

        assert!(xmax < 1e-4 && emax < 1e-4);
        let w: Vec<f64> = obs
            .bins
            .iter()
            .zip(&obs.weight)
            .map(|(b, w)| b / w)
            .collect();
        let mean = w.iter().sum::<f64>() / w.len() as f64;
        let (mn, mx) = w
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        println!("wear per pass mean {mean:e}, min {mn:e}, max {mx:e}");
        assert!(mean > 0.0 && (mx - mn) / mean < 0.05);
        assert_eq!(s.loss_of_contact_steps, 0);
    }

    fn modal_amplitude(flex: Flexibility, order: u32) -> Result<f64, DynamicsError> {
        let loco = LocomotiveParams::default();
        let wsp = WheelsetParams::default();
        let v = match flex {
            Flexibility::II => VehicleModel::rigid(&loco, &wsp).unwrap(),
            _ => VehicleModel::flexible(&loco, &wsp, &synthetic_modes(81.0)).unwrap(),
        };
        let ch = if flex == Flexibility::II {
            "wheelset_accel_z_1"
        } else {
            "modal_coord_1_1"
        };
        let opts = PassOptions {
            revolutions: 3,
            settle_time_s: 0.2,
            channels: vec![ch.into()],
            ..PassOptions::default()
        };
        let track = modal_track(&v, &opts);
        let mut sys = CoupledSystem::new(flex, v, track, conical(), Box::new(SmoothTrack), opts)?;
        let wheel = HarmonicWheel {
            circumference_m: 3.927,
            harmonics: vec![(order, 10e-6, 0.0)],
        };
        let surfaces: [&dyn WheelSurface; 1] = [&wheel];
        let mut rec = ChannelRecorder::default();
        sys.run_pass(&surfaces, &mut rec)?;
        // amplitude at the polygon's passing frequency over the last two revolutions (the
        // switch-on transient of the polygon decays with 1/(ζω) = 0.1 s before them)
        let c = rec.column(0);
        let i0 = c.len() / 3;
        let f = order as f64 * 75.0 / 3.6 / 3.927;
        Ok(crate::vertical::harmonic_amplitude(
            &rec.time_s[i0..],
            &c[i0..],
            f,
        ))
    }

    #[test]
    fn coupled_wheelset_mode_response_model_iii_vs_ii() {
        // A 10 µm harmonic polygon at 75 km/h (wheel rotation 5.305 Hz) on Model-III with one
        // synthetic bending mode, 81 Hz free-free, 2 % damping, wheel shape ψ = 0.03 kg^-½.
        // In contact the wheel points are held by the track (≈ 1e8 N/m per wheel), which
        // raises the mode to f ≈ (1/2π)√(ω₀² + 2ψ² k_t) ≈ 105 Hz. The modal coordinate's
        // amplitude at the passing frequency must peak there: order 20 (106 Hz) more than
        // twice orders 10 (53 Hz) and 30 (159 Hz) (measured 2.6× and 2.9×). Without the
        // modal coupling at the contact there is no such peak. Model-II's rigid wheelset has
        // no modal coordinate: asking for one is an error.
        let a10 = modal_amplitude(Flexibility::III, 10).unwrap();
        let a20 = modal_amplitude(Flexibility::III, 20).unwrap();
        let a30 = modal_amplitude(Flexibility::III, 30).unwrap();
        println!("modal amplitude: order 10 {a10:e}, 20 {a20:e}, 30 {a30:e}");
        assert!(
            a20 > 2.0 * a10 && a20 > 2.0 * a30,
            "{a10:e} {a20:e} {a30:e}"
        );
        let v = rigid_vehicle();
        let opts = PassOptions {
            channels: vec!["modal_coord_1_1".into()],
            ..PassOptions::default()
        };
        let track = modal_track(&v, &opts);
        assert!(CoupledSystem::new(
            Flexibility::II,
            v,
            track,
            conical(),
            Box::new(SmoothTrack),
            opts
        )
        .is_err());
        // Model-II runs with the same polygon (rigid wheelset response only)
        assert!(modal_amplitude(Flexibility::II, 20).unwrap() > 0.0);
    }

    #[test]
    fn profile_contact_adapter_signs() {
        // S1002 on 60E1 (contact crate built-ins) at r0 = 0.625 m. Shifting the wheelset left
        // (+y) moves the flange of the LEFT wheel towards its rail: its rolling radius grows,
        // the right one's shrinks (positive conicity), and the contact point moves towards the
        // flange on the left wheel, i.e. to −y relative to the wheel (as for a cone: offset
        // ≈ −shift). Centred: zero offsets and zero drop.
        use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
        use polywear_contact::profile::Profile;
        let wheel = Profile::builtin("S1002").unwrap();
        let rail = Profile::builtin("60E1").unwrap();
        let setup = WheelsetSetup {
            nominal_radius_m: 0.625,
            lateral_steps: 41,
            roll_steps: 3,
            lateral_range_m: 0.006,
            ..WheelsetSetup::default()
        };
        let table = ContactGeometryTable::build(&wheel, &rail, &setup).unwrap();
        let pc = ProfileContact::new(table, 2.06e11, 0.28).unwrap();
        let l0 = pc.lookup(0.0, 0.0, Side::Left);
        let r0 = pc.lookup(0.0, 0.0, Side::Right);
        assert!(l0.wheel_lateral_offset_m.abs() < 1e-9 && l0.drop_m.abs() < 1e-9);
        let l = pc.lookup(0.002, 0.0, Side::Left);
        let r = pc.lookup(0.002, 0.0, Side::Right);
        assert!(
            l.rolling_radius_m > l0.rolling_radius_m && r.rolling_radius_m < r0.rolling_radius_m
        );
        assert!(
            l.wheel_lateral_offset_m < 0.0 && r.wheel_lateral_offset_m < 0.0,
            "{} {}",
            l.wheel_lateral_offset_m,
            r.wheel_lateral_offset_m
        );
        assert!(l.hertz_constant_n_per_m1_5 > 1e10 && l.hertz_constant_n_per_m1_5 < 1e12);
    }

    /// The conical geometry, but with the curvatures (A, B) of a tread contact and their
    /// exactly elliptic gap `h = A x² + B y²` as the profile gap (an analytic check case for
    /// the non-Hertzian path).
    struct EllipticGapSource {
        cone: ConicalContact,
        a: f64,
        b: f64,
        k: f64,
        gap: polywear_contact::geometry::GapSamples,
    }
    impl EllipticGapSource {
        fn new(a: f64, b: f64) -> Self {
            let mat = CombinedMaterial::identical(2.06e11, 0.28).unwrap();
            EllipticGapSource {
                cone: ConicalContact::new(ConicalGeometry::default()).unwrap(),
                a,
                b,
                k: polywear_contact::hertz::hertz_constant(a, b, mat.contact_modulus_pa).unwrap(),
                gap: polywear_contact::kp::elliptic_gap(2.0 * a, 2.0 * b, 0.03, 601),
            }
        }
    }
    impl ContactGeometrySource for EllipticGapSource {
        fn lookup(&self, shift: f64, roll: f64, side: Side) -> ContactPoint {
            ContactPoint {
                curvature_a_1pm: self.a,
                curvature_b_1pm: self.b,
                hertz_constant_n_per_m1_5: self.k,
                ..self.cone.lookup(shift, roll, side)
            }
        }
        fn gap_samples(
            &self,
            _shift: f64,
            _roll: f64,
            _side: Side,
        ) -> Option<&polywear_contact::geometry::GapSamples> {
            Some(&self.gap)
        }
    }

    /// Normal force, tangent-plane lateral force and lateral creepage of wheel 1l for a
    /// wheelset lowered 0.1 mm onto a rigid track with 0.03 m/s lateral velocity at 75 km/h.
    fn tread_contact(
        geometry: Box<dyn ContactGeometrySource>,
        nm: NormalModel,
        tm: TangentialModel,
    ) -> (f64, f64, f64) {
        let v = rigid_vehicle();
        let d = v.wheelsets[0].rigid_dof;
        let opts = PassOptions {
            normal_model: nm,
            tangential_model: tm,
            ..PassOptions::default()
        };
        let mut sys = CoupledSystem::new(
            Flexibility::II,
            v,
            Box::new(RigidTrack),
            geometry,
            Box::new(SmoothTrack),
            opts,
        )
        .unwrap();
        let n = sys.vehicle.n_dof;
        let (mut x, mut vel) = (vec![0.0; n], vec![0.0; n]);
        x[d + 2] = -1e-4;
        vel[d + 1] = 0.03;
        sys.creepages_at_state(&x, &vel).unwrap();
        let c = sys.contacts[0];
        // force in the tangent plane t = (0, cos γ, σ sin γ), left side σ = +1
        let g = ConicalGeometry::default();
        let (sg, cg) = (g.cant_rad + g.conicity).sin_cos();
        (
            c.normal_n,
            c.force_track[1] * cg + c.force_track[2] * sg,
            c.creepage[1],
        )
    }

    #[test]
    fn kp_fastrip_vs_hertz_fastsim_tread() {
        // Tread contact of S1002 on 60E1 at the centred position: A = 0.800 1/m (r = 0.625 m),
        // B = 0.376 1/m (wheel −2.58, rail +3.33 1/m), approach 0.1 mm (≈ 140 kN), lateral
        // creepage η = 1.44e-3 (about half of μ = 0.55's saturation). On the exactly elliptic
        // gap of those curvatures:
        // (1) KPEC's normal force equals Hertz's within 1 % (KPEC is exact for elliptic
        //     gaps by construction, contact-models.md §3; the margin is the strip and
        //     sampling discretisation);
        // (2) original KP (ε = 0.55) within 8 % (its virtual-penetration ratio is
        //     calibrated, not exact: for tread a/b its area and force on elliptic gaps
        //     deviate by several %, Piotrowski & Kik 2008, contact-models.md §2);
        // (3) FaStrip and FASTSIM give the same F_η/N on the same patch within 5 %
        //     (both exact in Kalker's linear limit; in partial slip FASTSIM errs by a few %
        //     against exact theory, Sichani et al. 2016);
        // (4) KP+FaStrip vs Hertz+FASTSIM: F_η/N within 8 % (sum of (2)'s patch-shape and
        //     (3)'s solver differences).
        let (a, b) = (0.8001, 0.3758);
        let ell = || Box::new(EllipticGapSource::new(a, b));
        let (nh, fh, eh) = tread_contact(ell(), NormalModel::Hertz, TangentialModel::Fastsim);
        let (_, fhr, _) = tread_contact(ell(), NormalModel::Hertz, TangentialModel::Fastrip);
        let (ne, fe, _) = tread_contact(ell(), NormalModel::MkpYaw, TangentialModel::Fastrip);
        let (nk, fk, _) =
            tread_contact(ell(), NormalModel::KikPiotrowski, TangentialModel::Fastrip);
        let (nks, fks, _) =
            tread_contact(ell(), NormalModel::KikPiotrowski, TangentialModel::Fastsim);
        println!(
            "elliptic gap, eta {eh:.3e}: Hertz+FASTSIM N {nh:.0} F {fh:.0}; Hertz+FaStrip F {fhr:.0}; \
             KPEC+FaStrip N {ne:.0} F {fe:.0}; KP+FaStrip N {nk:.0} F {fk:.0}; KP+FASTSIM F {fks:.0}"
        );
        assert!(nh > 1e5 && eh.abs() > 1e-3);
        assert!((ne / nh - 1.0).abs() < 0.01, "KPEC {ne} vs Hertz {nh}");
        assert!((nk / nh - 1.0).abs() < 0.08, "KP {nk} vs Hertz {nh}");
        assert!(
            ((fhr / nh) / (fh / nh) - 1.0).abs() < 0.05,
            "Hertz patch: FaStrip {fhr} vs FASTSIM {fh}"
        );
        assert!(
            ((fk / nk) / (fks / nks) - 1.0).abs() < 0.05,
            "KP patch: FaStrip {fk} vs FASTSIM {fks}"
        );
        assert!(
            ((fk / nk) / (fh / nh) - 1.0).abs() < 0.08,
            "KP+FaStrip {fk}/{nk} vs Hertz+FASTSIM {fh}/{nh}"
        );
        // The real profiles (same position): the gap is not elliptic (the wheel's concave
        // tread and the rail's 300 mm crown blending into its 80 mm radius inside the
        // patch), so KP departs from Hertz on the point curvatures; printed for the record,
        // and FaStrip vs FASTSIM checked on the KP patch as in (3).
        use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
        use polywear_contact::profile::Profile;
        let table = ContactGeometryTable::build(
            &Profile::builtin("S1002").unwrap(),
            &Profile::builtin("60E1").unwrap(),
            &WheelsetSetup {
                nominal_radius_m: 0.625,
                ..WheelsetSetup::default()
            },
        )
        .unwrap();
        let prof = || Box::new(ProfileContact::new(table.clone(), 2.06e11, 0.28).unwrap());
        let (nh, fh, _) = tread_contact(prof(), NormalModel::Hertz, TangentialModel::Fastsim);
        let (nk, fk, _) =
            tread_contact(prof(), NormalModel::KikPiotrowski, TangentialModel::Fastrip);
        let (nks, fks, _) =
            tread_contact(prof(), NormalModel::KikPiotrowski, TangentialModel::Fastsim);
        println!(
            "S1002/60E1: Hertz+FASTSIM N {nh:.0} F {fh:.0}; KP+FaStrip N {nk:.0} F {fk:.0}; KP+FASTSIM F {fks:.0}"
        );
        assert!(((fk / nk) / (fks / nks) - 1.0).abs() < 0.05);
    }

    #[test]
    fn coupled_pass_with_each_contact_model() {
        // Model-II on S1002 / 60E1, one revolution, with every normal × tangential model
        // pair: the settled wheel loads equal the axle-load share within 2 % (as with
        // Hertz + FASTSIM in `coupled_profile_geometry_settles`: the normal model changes
        // the compression, not the equilibrium), no loss of contact, and the wear of wheel
        // 1l is positive with every pair: the slip zone at the trailing edge exists at any
        // creepage and the wear sub-grid resolves it. FaStrip's wear is FASTSIM's samples in
        // the strip theory's slip zone, which at these small creepages (width 2d ∝ creepage,
        // against FASTSIM's O(creepage²)) holds all of them: it is FASTSIM's wear under the
        // pressure bound instead of the parabolic one, so the two tangential models' wear
        // agree within 15 % on the same normal model (measured: 4.9 % on the Hertz patch,
        // 7.1 % with KP, 5.3 % with MKP-Yaw; tolerance about twice the largest). The table
        // has the default lateral resolution: the KP patch is built on the gap of the
        // nearest table node, and on a 61-node table (0.5 mm apart) a 70 µm move of the
        // contact (session 10: each wheel against its own, deflected rail) switched nodes
        // and moved KP + FaStrip's wear by 17 %.
        use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
        use polywear_contact::profile::Profile;
        let table = ContactGeometryTable::build(
            &Profile::builtin("S1002").unwrap(),
            &Profile::builtin("60E1").unwrap(),
            &WheelsetSetup {
                nominal_radius_m: 0.625,
                lateral_steps: 241,
                roll_steps: 5,
                ..WheelsetSetup::default()
            },
        )
        .unwrap();
        let share =
            LocomotiveParams::default().total_mass_kg() * polywear_common::GRAVITY_M_S2 / 8.0;
        struct Wear(f64, u64);
        impl PassObserver for Wear {
            fn wheel_step(&mut self, s: &WheelStep) {
                if s.wheelset == 0 && s.side == Some(Side::Left) {
                    self.0 += s.wear_depth_per_pass_m;
                    self.1 += 1;
                }
            }
        }
        let mut wear = Vec::new();
        for nm in [
            NormalModel::Hertz,
            NormalModel::KikPiotrowski,
            NormalModel::MkpYaw,
        ] {
            for tm in [TangentialModel::Fastsim, TangentialModel::Fastrip] {
                let v = rigid_vehicle();
                let opts = PassOptions {
                    revolutions: 1,
                    settle_time_s: 0.2,
                    normal_model: nm,
                    tangential_model: tm,
                    ..PassOptions::default()
                };
                let track = modal_track(&v, &opts);
                let pc = Box::new(ProfileContact::new(table.clone(), 2.06e11, 0.28).unwrap());
                let mut sys =
                    CoupledSystem::new(Flexibility::II, v, track, pc, Box::new(SmoothTrack), opts)
                        .unwrap();
                let mut w = Wear(0.0, 0);
                let s = sys.run_pass(&[], &mut w).unwrap();
                println!(
                    "{nm:?}+{tm:?}: settled 1l {:.0} N, summed wear per pass {:e} m over {} steps",
                    s.settled_wheel_loads_n[0][0], w.0, w.1
                );
                for l in &s.settled_wheel_loads_n {
                    for &f in l {
                        assert!(
                            (f / share - 1.0).abs() < 0.02,
                            "{nm:?}+{tm:?}: {f} vs {share}"
                        );
                    }
                }
                assert_eq!(s.loss_of_contact_steps, 0, "{nm:?}+{tm:?}");
                assert!(w.1 > 0 && w.0 > 0.0, "{nm:?}+{tm:?}: wear {}", w.0);
                wear.push(w.0);
            }
            let (fastsim, fastrip) = (wear[wear.len() - 2], wear[wear.len() - 1]);
            assert!(
                (fastrip / fastsim - 1.0).abs() < 0.15,
                "{nm:?}: FaStrip wear {fastrip:e} against FASTSIM {fastsim:e} m"
            );
        }
    }

    #[test]
    fn coupled_profile_geometry_settles() {
        // Model-II on the profile geometry (S1002 / 60E1): the settled wheel loads equal the
        // axle-load share within 2 % (as on the cone) and one revolution runs without loss of
        // contact; the steady lateral creepage of the round wheel stays below 1e-3 (the
        // curved profiles give a gravitational stiffness and small steady offsets, no
        // limit cycle).
        use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
        use polywear_contact::profile::Profile;
        let wheel = Profile::builtin("S1002").unwrap();
        let rail = Profile::builtin("60E1").unwrap();
        let setup = WheelsetSetup {
            nominal_radius_m: 0.625,
            lateral_steps: 61,
            roll_steps: 5,
            ..WheelsetSetup::default()
        };
        let table = ContactGeometryTable::build(&wheel, &rail, &setup).unwrap();
        let pc = Box::new(ProfileContact::new(table, 2.06e11, 0.28).unwrap());
        let v = rigid_vehicle();
        let opts = PassOptions {
            revolutions: 1,
            channels: vec!["creepage_y_1l".into()],
            ..PassOptions::default()
        };
        let track = modal_track(&v, &opts);
        let mut sys =
            CoupledSystem::new(Flexibility::II, v, track, pc, Box::new(SmoothTrack), opts).unwrap();
        let mut rec = ChannelRecorder::default();
        let s = sys.run_pass(&[], &mut rec).unwrap();
        let share =
            LocomotiveParams::default().total_mass_kg() * polywear_common::GRAVITY_M_S2 / 8.0;
        for l in &s.settled_wheel_loads_n {
            for &f in l {
                assert!(
                    (f / share - 1.0).abs() < 0.02,
                    "wheel load {f} vs share {share}"
                );
            }
        }
        assert_eq!(s.loss_of_contact_steps, 0);
        let eta = rec.column(0);
        assert_eq!(eta.len() as u64, s.steps);
        let emax = eta.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        println!("profile geometry: max |eta| {emax:e}");
        assert!(emax < 1e-3);
    }

    /// Model-II's rigid vehicle on the rigid track with the S1002-D1250 / CHN60 profile
    /// geometry (cant 1/40, the table's lateral nodes `lateral_steps` over ±12 mm), smooth
    /// track, two-point contact as asked.
    fn profile_rigid_track_system(two_point_contact: bool, lateral_steps: usize) -> CoupledSystem {
        profile_rigid_track_system_on(two_point_contact, lateral_steps, Box::new(SmoothTrack))
    }

    /// A constant offset of each rail, `(vertical, lateral)` by side index, as irregularity.
    struct RailOffsets([(f64, f64); 2]);

    impl RailIrregularity for RailOffsets {
        fn at(&self, side: Side, _x_m: f64) -> (f64, f64) {
            self.0[side.index()]
        }
    }

    /// [`profile_rigid_track_system`] on a given irregularity.
    fn profile_rigid_track_system_on(
        two_point_contact: bool,
        lateral_steps: usize,
        irregularity: Box<dyn RailIrregularity>,
    ) -> CoupledSystem {
        use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
        use polywear_contact::profile::Profile;
        let table = ContactGeometryTable::build(
            &Profile::builtin("S1002-D1250").unwrap(),
            &Profile::builtin("CHN60").unwrap(),
            &WheelsetSetup {
                nominal_radius_m: 0.625,
                lateral_steps,
                ..WheelsetSetup::default()
            },
        )
        .unwrap();
        CoupledSystem::new(
            Flexibility::II,
            rigid_vehicle(),
            Box::new(RigidTrack),
            Box::new(ProfileContact::new(table, 2.06e11, 0.28).unwrap()),
            irregularity,
            PassOptions {
                two_point_contact,
                ..PassOptions::default()
            },
        )
        .unwrap()
    }

    /// A centred wheelset on S1002-D1250 / CHN60 is its own mirror image: with the same
    /// longitudinal creepage on both wheels (−1.8e-4: the wheelset's forward velocity, −3.9e-4
    /// of the speed, less the tread's larger rolling radius) and the spin of the contact angle, the right wheel's normal and longitudinal
    /// forces equal the left's and its lateral force is the left's mirrored, for every normal
    /// model. The KP patches' lateral coordinate points to the field side on both wheels, so
    /// the right one is solved as its mirror image (before the fix: 7590 against 5463 N of
    /// longitudinal force with KP + FASTSIM). Both wheels run the same arithmetic on the same
    /// patch, so the tolerance is round-off (1e-9 relative).
    #[test]
    fn a_centred_wheelset_has_mirror_symmetric_contact_forces_with_every_normal_model() {
        for nm in [
            NormalModel::Hertz,
            NormalModel::KikPiotrowski,
            NormalModel::MkpYaw,
        ] {
            for tm in [TangentialModel::Fastsim, TangentialModel::Fastrip] {
                let mut sys = profile_rigid_track_system(true, 241);
                sys.options.normal_model = nm;
                sys.options.tangential_model = tm;
                let n = sys.n_vehicle();
                let d = sys.vehicle.wheelsets[0].rigid_dof;
                let mut xv = vec![0.0; n];
                xv[d + 2] = sys.geometry.lookup(0.0, 0.0, Side::Left).drop_m - 100e-6;
                let mut vv = vec![0.0; n];
                vv[d] = -3.9e-4 * sys.speed_m_s;
                let cr = sys.creepages_at_state(&xv, &vv).unwrap();
                let (l, r) = (sys.contacts[0], sys.contacts[1]);
                let close = |a: f64, b: f64, what: &str| {
                    assert!(
                        (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0),
                        "{nm:?} + {tm:?}: {what} left {a} right {b}"
                    )
                };
                assert!(
                    l.normal_n > 1e5 && cr[0][0] < -1e-4,
                    "{nm:?}: N {} xi {}",
                    l.normal_n,
                    cr[0][0]
                );
                close(l.normal_n, r.normal_n, "normal force");
                close(l.force_track[0], r.force_track[0], "longitudinal force");
                close(
                    l.force_track[1],
                    -r.force_track[1],
                    "lateral force (mirrored)",
                );
                close(l.force_track[2], r.force_track[2], "vertical force");
                close(cr[0][0], cr[1][0], "longitudinal creepage");
                close(cr[0][2], -cr[1][2], "spin (mirrored)");
                assert!(l.force_track[0].abs() > 1e3, "{nm:?}: {}", l.force_track[0]);
            }
        }
    }

    /// Each wheel meets its own rail: on a gauge widened by 3 mm (each rail 1.5 mm outward)
    /// a centred wheelset's left wheel has the contact of a wheelset shifted 1.5 mm to the
    /// right on the nominal gauge, its right wheel that of one shifted 1.5 mm to the left
    /// (same lookup: round-off, 1e-9). Before session 10 both wheels took the rails' mean
    /// position, and a gauge change did not reach the contact.
    #[test]
    fn a_gauge_change_moves_each_wheels_contact_with_its_own_rail() {
        let half = 1.5e-3;
        let mut wide = profile_rigid_track_system_on(
            true,
            241,
            Box::new(RailOffsets([(0.0, half), (0.0, -half)])),
        );
        let mut nominal = profile_rigid_track_system(true, 241);
        let n = wide.n_vehicle();
        let d = wide.vehicle.wheelsets[0].rigid_dof;
        let drop = |y: f64, side: Side| nominal.geometry.lookup(y, 0.0, side).drop_m;
        let z = drop(-half, Side::Left).min(drop(half, Side::Right)) - 80e-6;
        let state = |y: f64| {
            let mut xv = vec![0.0; n];
            xv[d + 1] = y;
            xv[d + 2] = z;
            xv
        };
        let zero = vec![0.0; n];
        wide.creepages_at_state(&state(0.0), &zero).unwrap();
        let (wl, wr) = (wide.contacts[0], wide.contacts[1]);
        nominal.creepages_at_state(&state(-half), &zero).unwrap();
        let nl = nominal.contacts[0];
        nominal.creepages_at_state(&state(half), &zero).unwrap();
        let nr = nominal.contacts[1];
        for (w, c, side) in [(wl, nl, "left"), (wr, nr, "right")] {
            assert!(w.normal_n > 1e4, "{side}: {}", w.normal_n);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-3);
            assert!(
                close(w.normal_n, c.normal_n),
                "{side}: N {} against {}",
                w.normal_n,
                c.normal_n
            );
            assert!(
                close(w.contact_angle_rad, c.contact_angle_rad),
                "{side}: angle"
            );
            assert!(close(w.contact_y_m, c.contact_y_m), "{side}: contact y");
            for j in 0..3 {
                assert!(
                    close(w.force_track[j], c.force_track[j]),
                    "{side}: force {j}"
                );
            }
        }
        // both wheels sit 1.5 mm towards the track centre on their rails (mirror images), and
        // not where the centred wheelset on the nominal gauge has them
        assert!((wl.normal_n - wr.normal_n).abs() < 1e-6 * wl.normal_n);
        nominal.creepages_at_state(&state(0.0), &zero).unwrap();
        let centred = nominal.contacts[0];
        assert!(
            (wl.normal_n - centred.normal_n).abs() > 1e3,
            "{} {}",
            wl.normal_n,
            centred.normal_n
        );
    }

    /// A wheelset rolled with its rails (the cross-level irregularity tilts the track plane by
    /// θ = 3 mrad, the wheelset rolls with it) is the level case turned by θ: the same normal
    /// force and spin, the force vector turned about x. Before session 10 the contact frame
    /// was not turned (the lateral component of the tilted normal force, ≈ 2Nθ per wheelset,
    /// was missing) and the spin lacked the nominal spin's ω φ about z. Tolerance 1e-4 of the
    /// force: the tilted case agrees to first order in θ (θ² ≈ 1e-5).
    #[test]
    fn a_wheelset_rolled_with_its_rails_has_the_level_contact_turned_with_them() {
        let theta: f64 = 3e-3;
        let mut level = profile_rigid_track_system(true, 241);
        let b = level.vehicle.wheelsets[0].rolling_semi_distance_m;
        let mut tilted = profile_rigid_track_system_on(
            true,
            241,
            Box::new(RailOffsets([(b * theta, 0.0), (-b * theta, 0.0)])),
        );
        let n = level.n_vehicle();
        let d = level.vehicle.wheelsets[0].rigid_dof;
        let z = level.geometry.lookup(0.0, 0.0, Side::Left).drop_m - 100e-6;
        let zero = vec![0.0; n];
        let mut xv = vec![0.0; n];
        xv[d + 2] = z;
        let cl = level.creepages_at_state(&xv, &zero).unwrap();
        // the whole system turned by θ about the track's centre line at the rail tops: the
        // wheelset's centre, r₀ above it, moves over by −r₀θ (the vehicle's kinematics are
        // linear in the rotations, so its r₀θ²/2 drop is not a state of the model)
        let r0 = level.vehicle.wheelsets[0].rolling_radius_m;
        xv[d + 1] = -r0 * theta;
        xv[d + 3] = theta;
        let ct = tilted.creepages_at_state(&xv, &zero).unwrap();
        let (c, s) = (theta.cos(), theta.sin());
        for i in 0..2 {
            let (l, t) = (level.contacts[i], tilted.contacts[i]);
            let f = l.force_track;
            let turned = [f[0], f[1] * c - f[2] * s, f[1] * s + f[2] * c];
            let scale = l.normal_n;
            assert!(
                (t.normal_n - l.normal_n).abs() < 1e-6 * scale,
                "wheel {i}: N"
            );
            for j in 0..3 {
                assert!(
                    (t.force_track[j] - turned[j]).abs() < 1e-4 * scale,
                    "wheel {i}, force {j}: {} against the turned {}",
                    t.force_track[j],
                    turned[j]
                );
            }
            assert!(
                (ct[i][2] - cl[i][2]).abs() < 1e-4 * cl[i][2].abs(),
                "wheel {i}: spin"
            );
        }
        // the tilt's lateral force on the wheelset: 2 N θ, downhill (to the right)
        let fy: f64 = (0..2).map(|i| tilted.contacts[i].force_track[1]).sum();
        let fy0: f64 = (0..2).map(|i| level.contacts[i].force_track[1]).sum();
        let expected = -(level.contacts[0].normal_n + level.contacts[1].normal_n) * theta;
        assert!(
            (fy - fy0 - expected).abs() < 0.02 * expected.abs(),
            "{fy} {fy0} {expected}"
        );
    }

    /// The contact record of the left wheel of wheelset 1 at lateral shift `y_m` and roll
    /// `roll_rad` with the wheel's reference point at `z_m` (at rest, rigid track).
    fn left_wheel_at(sys: &mut CoupledSystem, y_m: f64, roll_rad: f64, z_m: f64) -> WheelContact {
        let n = sys.n_vehicle();
        let d = sys.vehicle.wheelsets[0].rigid_dof;
        let b = sys.vehicle.wheelsets[0].rolling_semi_distance_m;
        let mut xv = vec![0.0; n];
        xv[d + 1] = y_m;
        xv[d + 3] = roll_rad;
        // the left wheel's reference point at z_m: the centre lower by b·roll
        xv[d + 2] = z_m - b * roll_rad;
        sys.creepages_at_state(&xv, &vec![0.0; n]).unwrap();
        sys.contacts[0]
    }

    /// Two-point contact on S1002-D1250 / CHN60 (cant 1/40), the left wheel shifted towards
    /// its flange: near 5.5 mm the flange root comes into contact beside the tread.
    /// - Held 60 µm below the touch of its lowest point, each point carries Hertz's
    ///   `K (δ cos γ)^1.5` of its own compression, the second's `δ − gap offset`, and the
    ///   wheel's normal force is their sum (round-off: 1e-9); both points' creep links are
    ///   active. The single-point model carries the lowest point's alone.
    /// - Across the shift where the lower point changes from the tread to the flange root,
    ///   at a wheel height that follows the touch of the lowest point (60 µm below it, taken
    ///   from a table of 0.02 mm steps, at roll 0 and at 2 mrad, where the roll is between
    ///   table nodes), the two-point force is the profiles' and not the table's: within 2 %
    ///   of the force on the five times finer table (bilinear interpolation of each point
    ///   with its own kind converges as h²; measured well below 1 %), and its largest change
    ///   between neighbouring 5 µm shifts is within 1.5 × the finer table's (no jump). The
    ///   single-point force there is more than 10 % off the finer table's (its lookup blends
    ///   a tread point with a flange-root point, angle and curvature, across the 0.1 mm cell).
    #[test]
    fn two_point_contact_shares_the_load_and_is_continuous_where_the_lower_point_changes() {
        let approach = 60e-6;
        let mut two = profile_rigid_track_system(true, 241);
        let mut one = profile_rigid_track_system(false, 241);
        let mut two_fine = profile_rigid_track_system(true, 1201);
        let mut one_fine = profile_rigid_track_system(false, 1201);
        assert!(two.options.two_point_contact && PassOptions::default().two_point_contact);
        let second_slot = 2 * two.vehicle.wheelsets.len();
        // the change of the lower point: the primary's position on the wheel jumps
        let lower = |sys: &CoupledSystem, y: f64, roll: f64| {
            sys.geometry.lookup_with_second(y, roll, Side::Left)
        };
        let change_at = |sys: &CoupledSystem, roll: f64| {
            let mut prev = lower(sys, 3.5e-3, roll).0;
            (1..=1000).find_map(|k| {
                let y = 3.5e-3 + k as f64 * 2.5e-6;
                let cp = lower(sys, y, roll).0;
                let jumped = (cp.wheel_lateral_offset_m - prev.wheel_lateral_offset_m).abs() > 5e-3;
                prev = cp;
                jumped.then_some(y)
            })
        };
        let y_swap = change_at(&two, 0.0);
        let y_swap = y_swap.expect("the flange root becomes the lower point within 3.5-6 mm");
        println!("lower point changes at {:.4} mm", y_swap * 1e3);
        // load sharing at a shift with both points in contact
        let y = y_swap - 20e-6;
        let (p, s) = lower(&two, y, 0.0);
        let s = s.expect("a second point near the change");
        let gap = p.drop_m - s.drop_m;
        assert!(gap > 0.0 && gap < approach, "second point's gap {gap:e}");
        let hertz = |c: &ContactPoint, delta_v: f64| {
            let dn = delta_v * c.contact_angle_rad.cos();
            c.hertz_constant_n_per_m1_5 * dn * dn.sqrt()
        };
        let expected = hertz(&p, approach) + hertz(&s, approach - gap);
        let got = left_wheel_at(&mut two, y, 0.0, p.drop_m - approach).normal_n;
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "two-point normal force {got} N, Hertz on each point {expected} N"
        );
        assert!(two.creep_links[0].active && two.creep_links[second_slot].active);
        let p1 = one.geometry.lookup(y, 0.0, Side::Left);
        let single = left_wheel_at(&mut one, y, 0.0, p1.drop_m - approach).normal_n;
        assert!((single - hertz(&p1, approach)).abs() < 1e-9 * single);
        println!(
            "at {:.4} mm: two-point {got:.0} N (second point {:.0} N), single {single:.0} N",
            y * 1e3,
            hertz(&s, approach - gap)
        );
        // across the change, against the finer table at the same wheel height
        let force = |sys: &mut CoupledSystem, y: f64, roll: f64, z: f64| {
            let c = left_wheel_at(sys, y, roll, z);
            [c.force_track[1], c.force_track[2]]
        };
        let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        for roll in [0.0, 2e-3] {
            let y_swap = change_at(&two, roll).expect("a change of the lower point");
            let (mut worst_two, mut worst_one) = (0.0f64, 0.0f64);
            let (mut step_two, mut step_fine) = (0.0f64, 0.0f64);
            let mut last: Option<([f64; 2], [f64; 2])> = None;
            for k in 0..=40 {
                let y = y_swap - 100e-6 + k as f64 * 5e-6;
                let z = lower(&two_fine, y, roll).0.drop_m - approach;
                let fine = force(&mut two_fine, y, roll, z);
                let f2 = force(&mut two, y, roll, z);
                let f1 = force(&mut one, y, roll, z);
                let f1_fine = force(&mut one_fine, y, roll, z);
                worst_two = worst_two.max(dist(f2, fine) / fine[0].hypot(fine[1]));
                worst_one = worst_one.max(dist(f1, f1_fine) / f1_fine[0].hypot(f1_fine[1]));
                if let Some((l2, lf)) = last {
                    step_two = step_two.max(dist(f2, l2));
                    step_fine = step_fine.max(dist(fine, lf));
                }
                last = Some((f2, fine));
            }
            println!(
                "roll {roll}: change at {:.4} mm; off the 0.02 mm table within ±0.1 mm of it: two-point {:.2} %, single-point {:.1} %; largest change per 5 µm: two-point {step_two:.0} N, fine table {step_fine:.0} N",
                y_swap * 1e3,
                100.0 * worst_two,
                100.0 * worst_one
            );
            assert!(worst_two < 0.02, "two-point at roll {roll}: {worst_two}");
            assert!(
                step_two < 1.5 * step_fine,
                "{step_two} N against {step_fine} N"
            );
            assert!(worst_one > 0.1, "single-point at roll {roll}: {worst_one}");
        }
    }

    /// The creep links' histories follow their physical contact points: when the lower point
    /// changes (the point now looked up as the primary lies where the second link's point
    /// was), the two slots' rail and wheel accelerations and Hertz caches are exchanged;
    /// when the points stay where they were, nothing moves; when only the former second
    /// point is left in contact, its history moves to the primary slot. Exact (copies).
    #[test]
    fn creep_link_histories_follow_their_contact_points() {
        let mut sys = profile_rigid_track_system(true, 241);
        let n_wheels = 2 * sys.vehicle.wheelsets.len();
        let (wi, s) = (0, n_wheels);
        let point = |y: f64| ContactPoint {
            wheel_lateral_offset_m: y,
            ..sys.geometry.lookup(0.0, 0.0, Side::Left)
        };
        let (tread, flange) = (point(-2e-3), point(-27e-3));
        let set = |sys: &mut CoupledSystem, active_second: bool| {
            sys.creep_links[wi] = CreepLink::idle(wi, 0, 0.0, [0.0, -2e-3, 0.0]);
            sys.creep_links[wi].active = true;
            sys.creep_links[s] = CreepLink::idle(wi, 0, 0.0, [0.0, -27e-3, 0.0]);
            sys.creep_links[s].active = active_second;
            sys.creep_prev_acc[wi] = [1.0; 4];
            sys.creep_prev_acc[s] = [2.0; 4];
            sys.creep_prev_wheel_acc[wi] = [1.0; 3];
            sys.creep_prev_wheel_acc[s] = [2.0; 3];
            sys.hertz_cache[wi] = (1.0, 1.0, 1.0, 1.0);
            sys.hertz_cache[s] = (2.0, 2.0, 2.0, 2.0);
        };
        // the points stay: tread lower, flange root second
        set(&mut sys, true);
        sys.follow_contact_points(wi, n_wheels, tread, Some(flange));
        assert_eq!(sys.creep_prev_wheel_acc[wi], [1.0; 3]);
        assert_eq!(sys.creep_prev_acc[s], [2.0; 4]);
        // the lower point changes: the flange root is now the primary
        set(&mut sys, true);
        sys.follow_contact_points(wi, n_wheels, flange, Some(tread));
        assert_eq!(sys.creep_prev_wheel_acc[wi], [2.0; 3]);
        assert_eq!(sys.creep_prev_wheel_acc[s], [1.0; 3]);
        assert_eq!(sys.creep_prev_acc[wi], [2.0; 4]);
        assert_eq!(sys.hertz_cache[wi].0, 2.0);
        // only the former second point is left in contact
        set(&mut sys, true);
        sys.follow_contact_points(wi, n_wheels, flange, None);
        assert_eq!(sys.creep_prev_wheel_acc[wi], [2.0; 3]);
        // ... but not when that slot was idle (its history is not a contact's)
        set(&mut sys, false);
        sys.follow_contact_points(wi, n_wheels, flange, None);
        assert_eq!(sys.creep_prev_wheel_acc[wi], [1.0; 3]);
    }
}
