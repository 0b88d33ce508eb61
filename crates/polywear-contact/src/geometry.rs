//! Wheel/rail contact geometry: contact point search, a precomputed table against the
//! wheelset's lateral shift and roll, the gap function across the tread, equivalent conicity.
//!
//! # Frames and sign conventions
//! Every quantity is computed in a **side-local frame** of the wheel considered, in the
//! track's `y–z` plane: `η` lateral, **positive outward** (towards that side's field side;
//! `η = y` for the left side, `η = −y` for the right), `z` up, origin on the track
//! centre-line at the top-of-rail level. For the left side it is the track frame itself.
//!
//! * The wheelset's lateral shift `y_ws` (track frame, +left) is `u = side.sign()·y_ws` in
//!   the local frame: **positive `u` moves this wheel's flange towards its rail**.
//! * The wheelset's roll `φ` (right-handed about the track `x`, left side up) is
//!   `θ = side.sign()·φ` locally: positive `θ` raises the outer (field) side of this wheel.
//!   The table's roll only **rotates** the wheel about its own reference point (the axle
//!   point in the plane of its tape circle); the vertical motion of that point caused by the
//!   wheelset roll is the dynamics' business (it is in its `z_wheel`).
//! * Rails: the rail profile is rotated by the cant `c` about its profile origin so that its
//!   head leans towards the track centre (the crown tangent rises outward by `tan c`), then
//!   translated so that its innermost point at `gauge_measuring_depth_m` below its highest
//!   point lies at `η = track_gauge_m/2`, and its highest point at `z = 0`.
//! * Wheels: the flange back (wheel profile coordinate `flange_back_y_m`) lies at
//!   `η = flange_back_distance_m/2 + u`; the wheel profile origin (tape circle) is therefore at
//!   `η = flange_back_distance_m/2 − flange_back_y_m + u`.
//! * `contact_angle_rad`: angle of the contact normal from the vertical, **positive when the
//!   normal leans towards the track centre** (so the crown with 1/40 cant gives ≈ +0.025 and
//!   flange contact a large positive angle, on either side). Cant included.
//! * `wheel_centre_drop_m`: the vertical position of the wheel's reference point, relative
//!   to its nominal centred position (`u = 0`, `θ = 0`, just touching), at which the wheel
//!   just touches its rail. The vertical penetration is
//!   `wheel_centre_drop_m − (z_wheel − z_rail)` (positive = interpenetration), i.e. seed
//!   Eq. 4 reads `δ = −(z_wheel + u_flex − z_rail) + drop`. It is **positive when the wheel
//!   rises** (e.g. flange climbing) and zero at the nominal position.
//! * Curvatures: transverse curvature of each profile at the contact, **positive when the
//!   surface is convex** (bulges towards the other body): the rail crown is positive, a
//!   concave flange root negative. The relative transverse curvature for Hertz is
//!   `B = (κ_wheel + κ_rail)/2`.
//! * A second contact point is reported when the vertical gap has a second local minimum,
//!   separated from the primary one by a hump of at least `second_point_min_hump_m` and
//!   at most `second_point_max_gap_m` higher than the primary minimum; `gap_offset_m` is its
//!   extra vertical gap (it comes into contact once the vertical penetration exceeds it).
//!
//! The gap function across the tread that a non-Hertzian patch needs is **not
//! interpolated** (interpolating gap shapes across a contact-point jump is meaningless).
//! Two ways to get it, both without allocation: the exact gap sampled from the table's own
//! profiles at the looked-up contact point ([`ContactGeometryTable::sample_gap`], ≈ 0.2–0.3
//! µs per 0.2 mm sample), or the gap precomputed at the nearest table node
//! ([`ContactGeometryTable::gap_nearest`], a borrow, the fast path for time stepping).
//!
//! ```
//! use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup};
//! use polywear_contact::profile::Profile;
//! use polywear_common::Side;
//! let wheel = Profile::builtin("S1002").unwrap();
//! let rail = Profile::builtin("60E1").unwrap();
//! let setup = WheelsetSetup { nominal_radius_m: 0.46, lateral_steps: 49, roll_steps: 3,
//!     lateral_range_m: 0.006, ..WheelsetSetup::default() };
//! let table = ContactGeometryTable::build(&wheel, &rail, &setup).unwrap();
//! let g = table.lookup(0.0, 0.0, Side::Left);
//! assert!(g.wheel_centre_drop_m.abs() < 1e-9);
//! assert!((g.rolling_radius_m - 0.46).abs() < 0.002);
//! ```
//!
//! # Per time step (no allocation): geometry, penetration, KP patch
//! ```
//! use polywear_contact::geometry::{ContactGeometryTable, WheelsetSetup, Which};
//! use polywear_contact::kp::{KpOptions, KpWorkspace};
//! use polywear_contact::profile::Profile;
//! use polywear_common::Side;
//! let setup = WheelsetSetup { lateral_steps: 41, lateral_range_m: 0.004, roll_steps: 3, ..WheelsetSetup::default() };
//! let table = ContactGeometryTable::build(&Profile::builtin("S1002-D1250").unwrap(),
//!     &Profile::builtin("CHN60").unwrap(), &setup).unwrap();
//! let mut kp = KpWorkspace::new(KpOptions::default());       // one per contact, reused
//! let e_star = 2.06e11 / (2.0 * (1.0 - 0.28 * 0.28));       // identical steels
//! let (y_ws, roll, yaw, side) = (0.002, 0.0005, 0.001, Side::Left);
//! let (z_wheel_minus_z_rail, side_yaw) = (-60e-6, side.sign() * yaw);
//! let g = table.lookup(y_ws, roll, side);
//! let dv = g.wheel_centre_drop_m - z_wheel_minus_z_rail;    // vertical penetration (Eq. 4)
//! let dn = dv * g.contact_angle_rad.cos();                  // along the contact normal
//! if dn > 0.0 {
//!     let gap = table.gap_nearest(y_ws, roll, side, Which::Primary).unwrap();
//!     let n = kp.solve_penetration(gap, side_yaw, dn, e_star).unwrap();
//!     assert!(n > 0.0 && kp.patches()[0].strips.len() == 40);
//! }
//! // a second (flange) contact point, if any, has penetration dv − gap_offset_m
//! if let Some(p2) = g.second { let _dv2 = dv - p2.gap_offset_m; }
//! ```

use crate::params::ContactError;
use crate::profile::{Profile, ProfileKind};
use polywear_common::{ParamError, Side};
use serde::{Deserialize, Serialize};

/// Geometry of the wheelset on the track used to build a [`ContactGeometryTable`].
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct WheelsetSetup {
    /// Track gauge, m (default 1.435, standard gauge) — measured at `gauge_measuring_depth_m`.
    pub track_gauge_m: f64,
    /// Depth below the top of rail at which the gauge is measured, m (default 0.014, EN 13848).
    pub gauge_measuring_depth_m: f64,
    /// Distance between the flange backs of the wheelset, m (default 1.360).
    pub flange_back_distance_m: f64,
    /// Lateral position of the flange back in the wheel profile frame, m (default −0.070,
    /// S1002: tape circle 70 mm from the flange back).
    pub flange_back_y_m: f64,
    /// Nominal rolling radius at the tape circle, m (default 0.625, the seed's 1.25 m
    /// locomotive wheel, parameters.md §1.1, tag V).
    pub nominal_radius_m: f64,
    /// Rail cant (inclination), rad (default atan(1/40), seed paper; 1/20 is the other usual value).
    pub rail_cant_rad: f64,
    /// Half range of the tabulated lateral position `u + r0 sin θ` of the wheel's lowest
    /// tape-circle point, m (default 0.012; covers flange contact).
    pub lateral_range_m: f64,
    /// Number of lateral nodes (odd, ≥ 3; default 241, i.e. 0.1 mm steps).
    pub lateral_steps: usize,
    /// Half range of the tabulated relative roll, rad (default 0.005).
    pub roll_range_rad: f64,
    /// Number of roll nodes (odd, ≥ 1; default 5).
    pub roll_steps: usize,
    /// Minimum hump of the vertical gap separating a second contact point, m (default 5 µm).
    pub second_point_min_hump_m: f64,
    /// Largest extra vertical gap of a reported second contact point, m (default 2 mm).
    pub second_point_max_gap_m: f64,
}

impl Default for WheelsetSetup {
    fn default() -> Self {
        WheelsetSetup {
            track_gauge_m: 1.435,
            gauge_measuring_depth_m: 0.014,
            flange_back_distance_m: 1.360,
            flange_back_y_m: -0.070,
            nominal_radius_m: 0.625,
            rail_cant_rad: (1.0f64 / 40.0).atan(),
            lateral_range_m: 0.012,
            lateral_steps: 241,
            roll_range_rad: 0.005,
            roll_steps: 5,
            second_point_min_hump_m: 5e-6,
            second_point_max_gap_m: 2e-3,
        }
    }
}

impl WheelsetSetup {
    /// Check every field; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let pos = |k: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(ParamError::new(k, v, format!("{lo} ..= {hi}")))
            }
        };
        pos("track_gauge_m", self.track_gauge_m, 0.5, 2.0)?;
        pos(
            "gauge_measuring_depth_m",
            self.gauge_measuring_depth_m,
            0.0,
            0.03,
        )?;
        pos(
            "flange_back_distance_m",
            self.flange_back_distance_m,
            0.4,
            2.0,
        )?;
        pos("flange_back_y_m", self.flange_back_y_m, -0.2, 0.0)?;
        pos("nominal_radius_m", self.nominal_radius_m, 0.1, 1.5)?;
        pos("rail_cant_rad", self.rail_cant_rad, -0.1, 0.1)?;
        pos("lateral_range_m", self.lateral_range_m, 1e-4, 0.05)?;
        pos("roll_range_rad", self.roll_range_rad, 0.0, 0.1)?;
        pos(
            "second_point_min_hump_m",
            self.second_point_min_hump_m,
            0.0,
            1e-3,
        )?;
        pos(
            "second_point_max_gap_m",
            self.second_point_max_gap_m,
            0.0,
            0.02,
        )?;
        if self.lateral_steps < 3 || self.lateral_steps % 2 == 0 || self.lateral_steps > 100_001 {
            return Err(ParamError::new(
                "lateral_steps",
                self.lateral_steps,
                "odd, 3 ..= 100001",
            ));
        }
        if self.roll_steps < 1 || self.roll_steps % 2 == 0 || self.roll_steps > 1001 {
            return Err(ParamError::new(
                "roll_steps",
                self.roll_steps,
                "odd, 1 ..= 1001",
            ));
        }
        Ok(())
    }
}

/// One contact point of a wheel on its rail (see the module docs for the signs).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactPoint {
    /// Contact angle, rad (positive = normal leaning towards the track centre; cant included).
    pub contact_angle_rad: f64,
    /// Rolling radius at the contact, m.
    pub rolling_radius_m: f64,
    /// Lateral contact position in the wheel profile frame, m.
    pub wheel_lateral_m: f64,
    /// Lateral contact position in the rail profile frame, m.
    pub rail_lateral_m: f64,
    /// Lateral contact position in the side-local track frame (η, outward from the track
    /// centre-line), m.
    pub track_lateral_m: f64,
    /// Transverse curvature of the wheel profile at the contact, 1/m (convex positive).
    pub wheel_transverse_curvature_1pm: f64,
    /// Transverse curvature of the rail profile at the contact, 1/m (convex positive).
    pub rail_transverse_curvature_1pm: f64,
    /// Extra vertical gap of this point over the primary contact point, m (0 for the primary).
    pub gap_offset_m: f64,
    /// Lower end of the wheel-profile interval (basin of the vertical gap) that belongs to
    /// this contact point, m (wheel profile frame).
    pub basin_lo_m: f64,
    /// Upper end of that interval, m.
    pub basin_hi_m: f64,
}

/// The geometry of one wheel on its rail at a wheelset position (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactPointGeometry {
    /// Contact angle of the primary contact, rad.
    pub contact_angle_rad: f64,
    /// Rolling radius at the primary contact, m.
    pub rolling_radius_m: f64,
    /// Lateral position of the primary contact in the wheel profile frame, m.
    pub wheel_lateral_m: f64,
    /// Lateral position of the primary contact in the rail profile frame, m.
    pub rail_lateral_m: f64,
    /// Vertical position of the wheel reference at which the wheel just touches, relative
    /// to the nominal centred position, m (see the module docs).
    pub wheel_centre_drop_m: f64,
    /// Wheel transverse curvature at the primary contact, 1/m (convex positive).
    pub wheel_transverse_curvature_1pm: f64,
    /// Rail transverse curvature at the primary contact, 1/m (convex positive).
    pub rail_transverse_curvature_1pm: f64,
    /// The primary contact point in full.
    pub primary: ContactPoint,
    /// A second (e.g. flange) contact point, when one exists.
    pub second: Option<ContactPoint>,
}

/// Which contact point of a [`ContactPointGeometry`] to sample the gap at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The primary contact point.
    Primary,
    /// The second contact point (if there is none, sampling returns `NoContact`).
    Second,
}

/// Gap function across the tread near one contact point, in the contact tangent frame,
/// filled by [`ContactGeometryTable::sample_gap`] or [`WheelRailPair::sample_gap`]
/// (caller-owned buffers, reused without allocation once their capacity suffices).
///
/// Sample `k` sits at the tangent-plane lateral coordinate `s_m[k]` (uniform, increasing;
/// 0 at the contact point, positive towards the field side); `gap_m[k]` is the undeformed
/// normal distance between the surfaces (0 at the contact point when the wheel just
/// touches), `radius_m[k]` the wheel's longitudinal radius of normal curvature there
/// (`r/cos α`, Meusnier), so the 3-D gap is `gap(s) + (x − x_c(s))²/(2 radius(s))`.
/// `axial_m[k]` and `radius_slope[k]` (the wheel's axle coordinate outward from the wheelset
/// centre and `dr/dy` there) let a yaw treatment compute the strip shift `x_c(s)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GapSamples {
    /// Tangent-plane lateral coordinate, m.
    pub s_m: Vec<f64>,
    /// Undeformed normal gap, m.
    pub gap_m: Vec<f64>,
    /// Longitudinal radius of normal curvature of the wheel, m.
    pub radius_m: Vec<f64>,
    /// Wheel axial coordinate (outward from the wheelset centre), m.
    pub axial_m: Vec<f64>,
    /// Wheel radius slope `dr/dy` (outward).
    pub radius_slope: Vec<f64>,
    /// Rolling radius at the sample, m.
    pub rolling_radius_m: Vec<f64>,
    /// Contact angle of the frame, rad.
    pub contact_angle_rad: f64,
}

impl GapSamples {
    /// Empty buffers with room for `n` samples.
    pub fn with_capacity(n: usize) -> Self {
        GapSamples {
            s_m: Vec::with_capacity(n),
            gap_m: Vec::with_capacity(n),
            radius_m: Vec::with_capacity(n),
            axial_m: Vec::with_capacity(n),
            radius_slope: Vec::with_capacity(n),
            rolling_radius_m: Vec::with_capacity(n),
            contact_angle_rad: 0.0,
        }
    }
    fn clear(&mut self) {
        self.s_m.clear();
        self.gap_m.clear();
        self.radius_m.clear();
        self.axial_m.clear();
        self.radius_slope.clear();
        self.rolling_radius_m.clear();
    }
}

/// Default spacing of gap samples, m.
pub const GAP_SAMPLE_SPACING_M: f64 = 0.2e-3;
/// Default half-width of the sampled gap, m.
pub const GAP_HALF_WIDTH_M: f64 = 0.025;
/// Default largest sampled gap, m (approaches beyond 0.5 mm are not physical).
pub const GAP_MAX_M: f64 = 0.5e-3;

#[inline]
fn rot(c: f64, s: f64, a: f64, b: f64) -> (f64, f64) {
    (a * c - b * s, a * s + b * c)
}

/// A wheel profile placed against a rail profile in the side-local frame (see module docs).
/// The exact (non-tabulated) geometry: used to build the table and by
/// [`crate::wheel_rail::solve_normal`].
#[derive(Clone, Debug)]
pub struct WheelRailPair {
    wheel: Profile,
    rail: Profile,
    r0: f64,
    /// η of the wheel profile origin at u = 0
    e_w: f64,
    cos_c: f64,
    sin_c: f64,
    /// rail translation
    t_eta: f64,
    t_z: f64,
    /// rail profile range
    yr_lo: f64,
    yr_hi: f64,
    /// vertical gap at the nominal position (touching reference)
    z_nominal: f64,
    setup: WheelsetSetup,
}

/// Internal result of a contact search at one position.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Search {
    /// minimum vertical gap with the reference at its nominal height (z_ref = 0)
    pub gmin: f64,
    pub primary: ContactPoint,
    pub second: Option<ContactPoint>,
}

impl WheelRailPair {
    /// Place `wheel` against `rail` with `setup` (validated).
    pub fn new(
        wheel: &Profile,
        rail: &Profile,
        setup: &WheelsetSetup,
    ) -> Result<Self, ContactError> {
        setup.validate()?;
        if wheel.kind() != ProfileKind::Wheel {
            return Err(ContactError::Profile {
                file: wheel.name().into(),
                line: None,
                message: "a wheel profile is needed".into(),
            });
        }
        if rail.kind() != ProfileKind::Rail {
            return Err(ContactError::Profile {
                file: rail.name().into(),
                line: None,
                message: "a rail profile is needed".into(),
            });
        }
        let (cos_c, sin_c) = (setup.rail_cant_rad.cos(), setup.rail_cant_rad.sin());
        let (yr_lo, yr_hi) = rail.y_range_m();
        // Highest point of the canted rail.
        let canted = |y: f64| rot(cos_c, sin_c, y, rail.value_m(y));
        let n = 4000;
        let mut ztop = f64::NEG_INFINITY;
        let mut itop = 0;
        for i in 0..=n {
            let y = yr_lo + (yr_hi - yr_lo) * i as f64 / n as f64;
            let (_, z) = canted(y);
            if z > ztop {
                ztop = z;
                itop = i;
            }
        }
        let y_top = yr_lo + (yr_hi - yr_lo) * itop as f64 / n as f64;
        let zg = ztop - setup.gauge_measuring_depth_m;
        // gauge side: from the top towards negative y until canted z drops below zg
        let mut a = y_top;
        let mut found = None;
        let step = (yr_hi - yr_lo) / n as f64;
        while a - step >= yr_lo {
            let b = a - step;
            if canted(b).1 < zg {
                found = Some((b, a));
                break;
            }
            a = b;
        }
        let (mut lo, mut hi) = found.ok_or_else(|| ContactError::Profile {
            file: rail.name().into(),
            line: None,
            message: format!(
                "the rail profile does not reach {:.1} mm below its top on the gauge side (needed to place it at the gauge)",
                setup.gauge_measuring_depth_m * 1e3
            ),
        })?;
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if canted(m).1 < zg {
                lo = m;
            } else {
                hi = m;
            }
        }
        let (eta_g, _) = canted(0.5 * (lo + hi));
        let t_eta = 0.5 * setup.track_gauge_m - eta_g;
        let t_z = -ztop;
        let e_w = 0.5 * setup.flange_back_distance_m - setup.flange_back_y_m;
        let mut pair = WheelRailPair {
            wheel: wheel.clone(),
            rail: rail.clone(),
            r0: setup.nominal_radius_m,
            e_w,
            cos_c,
            sin_c,
            t_eta,
            t_z,
            yr_lo,
            yr_hi,
            z_nominal: 0.0,
            setup: setup.clone(),
        };
        let s = pair.search_raw(0.0, 0.0)?;
        pair.z_nominal = s.gmin;
        Ok(pair)
    }

    /// The setup this pair was built with.
    pub fn setup(&self) -> &WheelsetSetup {
        &self.setup
    }
    /// The wheel profile.
    pub fn wheel(&self) -> &Profile {
        &self.wheel
    }
    /// The rail profile.
    pub fn rail(&self) -> &Profile {
        &self.rail
    }

    /// Rail point (η, z) and local slope at rail profile coordinate `y_r`.
    #[inline]
    fn rail_point(&self, y_r: f64) -> (f64, f64, f64, f64) {
        let p = self.rail.eval(y_r);
        let (e, z) = rot(self.cos_c, self.sin_c, y_r, p.z_m);
        let (de, dz) = rot(self.cos_c, self.sin_c, 1.0, p.slope);
        (e + self.t_eta, z + self.t_z, de, dz)
    }

    /// Wheel point (η, z) and its derivative w.r.t. y_w, at wheel profile coordinate `y_w`.
    #[inline]
    fn wheel_point(&self, u: f64, th: (f64, f64), zref: f64, y_w: f64) -> (f64, f64, f64, f64) {
        let p = self.wheel.eval(y_w);
        let (e, z) = rot(th.0, th.1, y_w, -(self.r0 + p.z_m));
        let (de, dz) = rot(th.0, th.1, 1.0, -p.slope);
        (self.e_w + u + e, self.r0 + zref + z, de, dz)
    }

    /// Rail profile coordinate whose canted, placed point has lateral position `eta`.
    #[inline]
    fn rail_y_at(&self, eta: f64, mut y: f64) -> Option<f64> {
        for _ in 0..8 {
            let (e, _, de, _) = self.rail_point(y);
            let d = e - eta;
            if d.abs() < 1e-11 {
                break;
            }
            let de = if de.abs() < 0.05 { 0.05 } else { de };
            y = (y - d / de).clamp(self.yr_lo - 0.01, self.yr_hi + 0.01);
        }
        let (e, ..) = self.rail_point(y);
        ((e - eta).abs() < 1e-8).then_some(y)
    }

    /// Vertical gap between wheel point y_w and the rail below it (wheel reference at
    /// nominal height z_ref = 0); also returns the rail coordinate.
    #[inline]
    fn vgap(&self, u: f64, th: (f64, f64), y_w: f64, guess: f64) -> (f64, f64) {
        let (e, z, ..) = self.wheel_point(u, th, 0.0, y_w);
        match self.rail_y_at(e, guess) {
            Some(y_r) if y_r >= self.yr_lo && y_r <= self.yr_hi => {
                let (_, zr, ..) = self.rail_point(y_r);
                (z - zr, y_r)
            }
            _ => (f64::INFINITY, guess),
        }
    }

    fn point_at(&self, u: f64, th: (f64, f64), y_w: f64, y_r: f64, offset: f64) -> ContactPoint {
        let pw = self.wheel.eval(y_w);
        let pr = self.rail.eval(y_r);
        let (e, ..) = self.rail_point(y_r);
        let _ = (u, th);
        ContactPoint {
            contact_angle_rad: pr.slope.atan() + self.setup.rail_cant_rad,
            rolling_radius_m: self.r0 + pw.z_m,
            wheel_lateral_m: y_w,
            rail_lateral_m: y_r,
            track_lateral_m: e,
            wheel_transverse_curvature_1pm: -pw.curvature_1pm(),
            rail_transverse_curvature_1pm: -pr.curvature_1pm(),
            gap_offset_m: offset,
            basin_lo_m: y_w,
            basin_hi_m: y_w,
        }
    }

    /// Refine a discrete minimum of the vertical gap near y_w = `y` with spacing `h`.
    fn refine(
        &self,
        u: f64,
        th: (f64, f64),
        mut y: f64,
        mut h: f64,
        mut yr: f64,
    ) -> (f64, f64, f64) {
        let (mut g, r) = self.vgap(u, th, y, yr);
        yr = r;
        for _ in 0..5 {
            let (gm, _) = self.vgap(u, th, y - h, yr);
            let (gp, _) = self.vgap(u, th, y + h, yr);
            let den = gm - 2.0 * g + gp;
            let step = if den > 0.0 && den.is_finite() {
                (0.5 * h * (gm - gp) / den).clamp(-h, h)
            } else if gm < g && gm <= gp {
                -h
            } else if gp < g {
                h
            } else {
                0.0
            };
            let yn = y + step;
            let (gn, rn) = self.vgap(u, th, yn, yr);
            if gn <= g {
                y = yn;
                g = gn;
                yr = rn;
            }
            h *= 0.3;
        }
        (y, g, yr)
    }

    /// Contact search at local shift `u` and roll `theta`, reference at nominal height 0.
    pub(crate) fn search_raw(&self, u: f64, theta: f64) -> Result<Search, ContactError> {
        let th = (theta.cos(), theta.sin());
        let (w_lo, w_hi) = self.wheel.y_range_m();
        let h = 0.1e-3;
        let n = ((w_hi - w_lo) / h) as usize;
        // scan (store into a small fixed-size stack buffer in chunks is overkill here:
        // the table is built once; allocate)
        let mut g = Vec::with_capacity(n + 1);
        let mut yrs = Vec::with_capacity(n + 1);
        let mut guess = 0.0;
        for i in 0..=n {
            let y = w_lo + h * i as f64;
            let (gi, yr) = self.vgap(u, th, y, guess);
            if gi.is_finite() {
                guess = yr;
            }
            g.push(gi);
            yrs.push(yr);
        }
        let (i0, g0) = g
            .iter()
            .enumerate()
            .fold((usize::MAX, f64::INFINITY), |acc, (i, &v)| {
                if v < acc.1 {
                    (i, v)
                } else {
                    acc
                }
            });
        if i0 == usize::MAX {
            return Err(ContactError::NoContact(format!(
                "wheel {} and rail {} do not overlap laterally at shift {u:.4} m",
                self.wheel.name(),
                self.rail.name()
            )));
        }
        // second point: the lowest local minimum separated by a sufficient hump
        let hump_min = self.setup.second_point_min_hump_m;
        let max_gap = self.setup.second_point_max_gap_m;
        let mut best2: Option<(usize, usize)> = None; // (index, hump index)
        for dir in [-1i64, 1] {
            let mut hump = g0;
            let mut hump_i = i0;
            let mut i = i0 as i64 + dir;
            while i > 0 && (i as usize) < n {
                let iu = i as usize;
                let v = g[iu];
                if !v.is_finite() || v - g0 > max_gap + 0.01 {
                    break;
                }
                if v > hump {
                    hump = v;
                    hump_i = iu;
                }
                let is_min = v <= g[iu - 1] && v <= g[iu + 1];
                if is_min && hump - v >= hump_min && v - g0 <= max_gap {
                    let better = best2.map(|(b, _)| v < g[b]).unwrap_or(true);
                    if better {
                        best2 = Some((iu, hump_i));
                    }
                }
                i += dir;
            }
        }
        let basin_lim = 1.0e-3; // a basin extends while the gap is within 1 mm of its minimum
        let basin = |ic: usize, stop: Option<usize>| -> (f64, f64) {
            let gc = g[ic];
            let mut lo = ic;
            while lo > 0
                && g[lo - 1].is_finite()
                && g[lo - 1] - gc < basin_lim
                && stop != Some(lo - 1)
            {
                lo -= 1;
            }
            let mut hi = ic;
            while hi < n
                && g[hi + 1].is_finite()
                && g[hi + 1] - gc < basin_lim
                && stop != Some(hi + 1)
            {
                hi += 1;
            }
            (w_lo + h * lo as f64, w_lo + h * hi as f64)
        };
        let (y0, gmin, yr0) = self.refine(u, th, w_lo + h * i0 as f64, h, yrs[i0]);
        let mut primary = self.point_at(u, th, y0, yr0, 0.0);
        let hump_stop = best2.map(|b| b.1);
        let (blo, bhi) = basin(i0, hump_stop);
        primary.basin_lo_m = blo;
        primary.basin_hi_m = bhi;
        let second = best2.map(|(i1, hi)| {
            let (y1, g1, yr1) = self.refine(u, th, w_lo + h * i1 as f64, h, yrs[i1]);
            let mut p = self.point_at(u, th, y1, yr1, (g1 - gmin).max(0.0));
            let (lo, hi2) = basin(i1, Some(hi));
            p.basin_lo_m = lo;
            p.basin_hi_m = hi2;
            p
        });
        // the primary basin must not extend past the hump into the second basin
        Ok(Search {
            gmin,
            primary,
            second,
        })
    }

    /// Exact contact search (no table) at local shift `u` and roll `theta`: the geometry of
    /// the wheel just touching its rail.
    pub fn contact(&self, u: f64, theta: f64) -> Result<ContactPointGeometry, ContactError> {
        let s = self.search_raw(u, theta)?;
        Ok(geometry_from(&s, self.z_nominal))
    }

    /// Sample the normal gap across the tread around `point` (found at local shift `u`,
    /// roll `theta`), with the wheel just touching, in the contact tangent frame; spacing
    /// `ds_m`, limited to the point's basin, to `|s| ≤ half_width_m` and to where the gap
    /// stays below `max_gap_m` (a patch needs only gap < approach). The gap is re-zeroed at
    /// its minimum.
    #[allow(clippy::too_many_arguments)]
    pub fn sample_gap(
        &self,
        u: f64,
        theta: f64,
        point: &ContactPoint,
        ds_m: f64,
        half_width_m: f64,
        max_gap_m: f64,
        out: &mut GapSamples,
    ) -> Result<(), ContactError> {
        out.clear();
        let th = (theta.cos(), theta.sin());
        // wheel reference height at touching with this point
        let (ew, zw, ..) = self.wheel_point(u, th, 0.0, point.wheel_lateral_m);
        let (er, zr, ..) = self.rail_point(point.rail_lateral_m);
        let zref = -(zw - zr);
        let _ = ew;
        let gam = point.contact_angle_rad;
        let (cg, sg) = (gam.cos(), gam.sin());
        // P = rail contact point; t = (cos γ, sin γ) is the tangent towards +η.
        let (pe, pz) = (er, zr);
        let proj = |e: f64, z: f64| {
            (
                (e - pe) * cg + (z - pz) * sg,
                -(e - pe) * sg + (z - pz) * cg,
            )
        };
        let n_side = (half_width_m / ds_m).floor() as i64;
        let mut tmp_neg = 0usize;
        for dir in [-1i64, 1] {
            // warm starts with linear extrapolation of the previous two solutions
            let (mut yw1, mut yw0) = (point.wheel_lateral_m, point.wheel_lateral_m);
            let (mut yr1, mut yr0) = (point.rail_lateral_m, point.rail_lateral_m);
            let k0 = if dir < 0 { 1 } else { 0 };
            for k in k0..=n_side {
                let s = (dir * k) as f64 * ds_m;
                let mut yw = 2.0 * yw1 - yw0;
                let mut ok = false;
                let mut wp = (0.0, 0.0);
                for _ in 0..12 {
                    let (e, z, de, dz) = self.wheel_point(u, th, zref, yw);
                    let (ts, nz) = proj(e, z);
                    let d = ts - s;
                    wp = (nz, 0.0);
                    if d.abs() < 1e-9 {
                        ok = true;
                        break;
                    }
                    let dd = de * cg + dz * sg;
                    let dd = if dd < 0.1 { 0.1 } else { dd };
                    yw -= d / dd;
                }
                let mut yr = 2.0 * yr1 - yr0;
                let mut okr = false;
                let mut nr = 0.0;
                for _ in 0..12 {
                    let (e, z, de, dz) = self.rail_point(yr);
                    let (ts, nz) = proj(e, z);
                    let d = ts - s;
                    nr = nz;
                    if d.abs() < 1e-9 {
                        okr = true;
                        break;
                    }
                    let dd = de * cg + dz * sg;
                    let dd = if dd < 0.1 { 0.1 } else { dd };
                    yr -= d / dd;
                }
                let inside = yw >= point.basin_lo_m - 1e-9 && yw <= point.basin_hi_m + 1e-9;
                let g = wp.0 - nr;
                if !ok || !okr || !inside || yr < self.yr_lo || yr > self.yr_hi || g > max_gap_m {
                    break;
                }
                yw0 = yw1;
                yw1 = yw;
                yr0 = yr1;
                yr1 = yr;
                let pw = self.wheel.eval(yw);
                let r = self.r0 + pw.z_m;
                out.s_m.push(s);
                out.gap_m.push(g);
                out.radius_m.push(r * (1.0 + pw.slope * pw.slope).sqrt());
                out.axial_m.push(self.e_w + u + yw);
                out.radius_slope.push(pw.slope);
                out.rolling_radius_m.push(r);
                if dir < 0 {
                    tmp_neg += 1;
                }
            }
        }
        // the negative side was pushed first in reverse order: reverse that block
        for v in [
            &mut out.s_m,
            &mut out.gap_m,
            &mut out.radius_m,
            &mut out.axial_m,
            &mut out.radius_slope,
            &mut out.rolling_radius_m,
        ] {
            v[..tmp_neg].reverse();
        }
        out.contact_angle_rad = gam;
        let gmin = out.gap_m.iter().cloned().fold(f64::INFINITY, f64::min);
        for v in out.gap_m.iter_mut() {
            *v = (*v - gmin).max(0.0);
        }
        if out.s_m.len() < 3 {
            return Err(ContactError::NoContact(
                "gap function could not be sampled near the contact point".into(),
            ));
        }
        Ok(())
    }

    /// Equivalent conicity for amplitude `amplitude_m` by harmonic linearisation (describing
    /// function) of the rolling-radius difference `Δr(y) = r_left(y) − r_right(y)` over one
    /// sinusoidal cycle `y = ŷ sin t`: `γ_e = (1/(2πŷ)) ∫₀^{2π} Δr(ŷ sin t) sin t dt`, with
    /// the wheelset roll neglected. A conical wheel of slope γ on any rail gives exactly γ.
    pub fn equivalent_conicity(&self, amplitude_m: f64) -> Result<f64, ContactError> {
        if !(amplitude_m > 0.0 && amplitude_m.is_finite()) {
            return Err(ParamError::new("amplitude_m", amplitude_m, "> 0").into());
        }
        let n = 128;
        let mut acc = 0.0;
        for k in 0..n {
            let t = 2.0 * std::f64::consts::PI * (k as f64 + 0.5) / n as f64;
            let y = amplitude_m * t.sin();
            let rl = self.contact(y, 0.0)?.rolling_radius_m;
            let rr = self.contact(-y, 0.0)?.rolling_radius_m;
            acc += (rl - rr) * t.sin();
        }
        let integral = acc * 2.0 * std::f64::consts::PI / n as f64;
        Ok(integral / (2.0 * std::f64::consts::PI * amplitude_m))
    }
}

fn geometry_from(s: &Search, z_nominal: f64) -> ContactPointGeometry {
    let p = s.primary;
    ContactPointGeometry {
        contact_angle_rad: p.contact_angle_rad,
        rolling_radius_m: p.rolling_radius_m,
        wheel_lateral_m: p.wheel_lateral_m,
        rail_lateral_m: p.rail_lateral_m,
        wheel_centre_drop_m: -(s.gmin - z_nominal),
        wheel_transverse_curvature_1pm: p.wheel_transverse_curvature_1pm,
        rail_transverse_curvature_1pm: p.rail_transverse_curvature_1pm,
        primary: p,
        second: s.second,
    }
}

/// Precomputed contact geometry of one wheel/rail profile pair (both sides share it: the
/// table is stored in the side-local frame), see the module docs.
#[derive(Clone, Debug)]
pub struct ContactGeometryTable {
    pair: WheelRailPair,
    u0: f64,
    du: f64,
    nu: usize,
    th0: f64,
    dth: f64,
    nth: usize,
    nodes: Vec<ContactPointGeometry>,
    /// precomputed gaps per node: [primary, second] (empty when absent)
    gaps: Vec<[GapSamples; 2]>,
}

impl ContactGeometryTable {
    /// Build the table for `wheel` on `rail` (computed once; a few hundred ms at the default
    /// resolution).
    pub fn build(
        wheel: &Profile,
        rail: &Profile,
        setup: &WheelsetSetup,
    ) -> Result<Self, ContactError> {
        let pair = WheelRailPair::new(wheel, rail, setup)?;
        Self::from_pair(pair)
    }

    /// Build the table from an existing pair.
    pub fn from_pair(pair: WheelRailPair) -> Result<Self, ContactError> {
        let s = pair.setup.clone();
        let nu = s.lateral_steps;
        let nth = s.roll_steps;
        let u0 = -s.lateral_range_m;
        let du = 2.0 * s.lateral_range_m / (nu - 1) as f64;
        let (th0, dth) = if nth == 1 {
            (0.0, 1.0)
        } else {
            (-s.roll_range_rad, 2.0 * s.roll_range_rad / (nth - 1) as f64)
        };
        let mut nodes = Vec::with_capacity(nu * nth);
        let mut gaps = Vec::with_capacity(nu * nth);
        for j in 0..nth {
            for i in 0..nu {
                // nodes on (u', θ) with u' = u + r0 sin θ, the lateral position of the wheel's
                // lowest tape-circle point: at fixed u' the geometry depends only weakly on θ
                let th = th0 + dth * j as f64;
                let u = u0 + du * i as f64 - pair.r0 * th.sin();
                let sr = pair.search_raw(u, th)?;
                let geo = geometry_from(&sr, pair.z_nominal);
                let mut pg = [GapSamples::default(), GapSamples::default()];
                for (k, p) in [Some(geo.primary), geo.second].iter().enumerate() {
                    if let Some(p) = p {
                        let mut g = GapSamples::default();
                        if pair
                            .sample_gap(
                                u,
                                th,
                                p,
                                GAP_SAMPLE_SPACING_M,
                                GAP_HALF_WIDTH_M,
                                GAP_MAX_M,
                                &mut g,
                            )
                            .is_ok()
                        {
                            g.s_m.shrink_to_fit();
                            g.gap_m.shrink_to_fit();
                            g.radius_m.shrink_to_fit();
                            g.axial_m.shrink_to_fit();
                            g.radius_slope.shrink_to_fit();
                            g.rolling_radius_m.shrink_to_fit();
                            pg[k] = g;
                        }
                    }
                }
                gaps.push(pg);
                nodes.push(geo);
            }
        }
        Ok(ContactGeometryTable {
            pair,
            u0,
            du,
            nu,
            th0,
            dth,
            nth,
            nodes,
            gaps,
        })
    }

    /// The exact geometry the table was built from.
    pub fn pair(&self) -> &WheelRailPair {
        &self.pair
    }

    /// Interpolated geometry of the `side` wheel at wheelset lateral shift `lateral_shift_m`
    /// (track frame, +left, relative to the track centre-line) and relative roll `roll_rad`
    /// (right-handed about the track x). Bilinear in roll and in the lateral position of the
    /// wheel's lowest tape-circle point `u + r0 sin θ` (the table's lateral coordinate, so that
    /// a roll, which swings the tread sideways by `r0·θ`, does not smear flange contact
    /// across roll nodes); values outside the table are clamped to its edge. A second contact point is interpolated when all four
    /// surrounding nodes have one, otherwise taken from the nearest node. No allocation.
    #[inline]
    pub fn lookup(&self, lateral_shift_m: f64, roll_rad: f64, side: Side) -> ContactPointGeometry {
        self.lookup_in(&self.cell_of(lateral_shift_m, roll_rad, side))
    }

    /// [`ContactGeometryTable::lookup`] in a cell already located.
    #[inline]
    fn lookup_in(&self, c: &TableCell) -> ContactPointGeometry {
        let [n00, n10, n01, n11] = c.nodes.map(|k| &self.nodes[k]);
        let w = c.weights;
        let lerp = |f: &dyn Fn(&ContactPointGeometry) -> f64| {
            w[0] * f(n00) + w[1] * f(n10) + w[2] * f(n01) + w[3] * f(n11)
        };
        let primary = mix_points(&w, [&n00.primary, &n10.primary, &n01.primary, &n11.primary]);
        let second = match (n00.second, n10.second, n01.second, n11.second) {
            (Some(a), Some(b), Some(c), Some(d)) => Some(mix_points(&w, [&a, &b, &c, &d])),
            _ => self.nodes[c.nearest].second,
        };
        ContactPointGeometry {
            contact_angle_rad: primary.contact_angle_rad,
            rolling_radius_m: primary.rolling_radius_m,
            wheel_lateral_m: primary.wheel_lateral_m,
            rail_lateral_m: primary.rail_lateral_m,
            wheel_centre_drop_m: lerp(&|n| n.wheel_centre_drop_m),
            wheel_transverse_curvature_1pm: primary.wheel_transverse_curvature_1pm,
            rail_transverse_curvature_1pm: primary.rail_transverse_curvature_1pm,
            primary,
            second,
        }
    }

    /// [`ContactGeometryTable::lookup`] for a two-point contact. Each of the two contact
    /// points is interpolated with its own kind (matched by its position on the wheel
    /// profile against a node that has both, so that a tread point is never mixed with a
    /// flange-root point where the lower of the two changes between nodes), each with its
    /// own drop; the lower one (the larger drop) is then the primary and the other the
    /// second, `gap_offset_m` their difference (≥ 0). At a node where one of the kinds is
    /// missing (no second minimum there) that kind counts as `second_point_max_gap_m`
    /// above the node's contact, with the geometry of the node that has it: the second
    /// point fades out across the cell instead of switching at its middle, so the forces
    /// stay continuous. Without a second point at any of the four nodes it is
    /// [`ContactGeometryTable::lookup`]. (`lookup` mixes the nodes' primaries: across the
    /// cell where the lower point changes it blends a tread point with a flange-root point,
    /// angle and curvature included, and it takes the second point from the nearest node.)
    pub fn lookup_two_point(
        &self,
        lateral_shift_m: f64,
        roll_rad: f64,
        side: Side,
    ) -> ContactPointGeometry {
        let c = self.cell_of(lateral_shift_m, roll_rad, side);
        let nodes = c.nodes.map(|k| &self.nodes[k]);
        // the reference kinds: the first node with both points
        let Some((ref_a, ref_b)) = nodes.iter().find_map(|n| n.second.map(|q| (n.primary, q)))
        else {
            return self.lookup_in(&c);
        };
        let far = self.pair.setup.second_point_max_gap_m;
        let near_a = |p: &ContactPoint| {
            (p.wheel_lateral_m - ref_a.wheel_lateral_m).abs()
                <= (p.wheel_lateral_m - ref_b.wheel_lateral_m).abs()
        };
        let mut a = [ref_a; 4];
        let mut b = [ref_b; 4];
        let mut drop = [[0.0; 2]; 4];
        for k in 0..4 {
            let (p, d) = (nodes[k].primary, nodes[k].wheel_centre_drop_m);
            (a[k], b[k], drop[k]) = match nodes[k].second {
                Some(q) if near_a(&p) || !near_a(&q) => (p, q, [d, d - q.gap_offset_m]),
                Some(q) => (q, p, [d - q.gap_offset_m, d]),
                None if near_a(&p) => (p, ref_b, [d, d - far]),
                None => (ref_a, p, [d - far, d]),
            };
        }
        let w = c.weights;
        let pa = mix_points(&w, [&a[0], &a[1], &a[2], &a[3]]);
        let pb = mix_points(&w, [&b[0], &b[1], &b[2], &b[3]]);
        let da: f64 = (0..4).map(|k| w[k] * drop[k][0]).sum();
        let db: f64 = (0..4).map(|k| w[k] * drop[k][1]).sum();
        let (mut primary, mut second, d_p, d_s) = if da >= db {
            (pa, pb, da, db)
        } else {
            (pb, pa, db, da)
        };
        primary.gap_offset_m = 0.0;
        second.gap_offset_m = d_p - d_s;
        ContactPointGeometry {
            contact_angle_rad: primary.contact_angle_rad,
            rolling_radius_m: primary.rolling_radius_m,
            wheel_lateral_m: primary.wheel_lateral_m,
            rail_lateral_m: primary.rail_lateral_m,
            wheel_centre_drop_m: d_p,
            wheel_transverse_curvature_1pm: primary.wheel_transverse_curvature_1pm,
            rail_transverse_curvature_1pm: primary.rail_transverse_curvature_1pm,
            primary,
            second: (second.gap_offset_m < far).then_some(second),
        }
    }

    /// The table cell of a lookup: its four nodes (indices into `nodes`, in the order
    /// 00, 10, 01, 11), their bilinear weights and the nearest node.
    #[inline]
    fn cell_of(&self, lateral_shift_m: f64, roll_rad: f64, side: Side) -> TableCell {
        let th = side.sign() * roll_rad;
        let u = side.sign() * lateral_shift_m + self.pair.r0 * th.sin();
        let (i, fu) = cell(u, self.u0, self.du, self.nu);
        let (j, ft) = if self.nth == 1 {
            (0, 0.0)
        } else {
            cell(th, self.th0, self.dth, self.nth)
        };
        let j1 = if self.nth == 1 { 0 } else { j + 1 };
        let iu = if fu < 0.5 { i } else { i + 1 };
        let jt = if ft < 0.5 { j } else { j1 };
        TableCell {
            nodes: [
                j * self.nu + i,
                j * self.nu + i + 1,
                j1 * self.nu + i,
                j1 * self.nu + i + 1,
            ],
            weights: [
                (1.0 - fu) * (1.0 - ft),
                fu * (1.0 - ft),
                (1.0 - fu) * ft,
                fu * ft,
            ],
            nearest: jt * self.nu + iu,
        }
    }

    /// Sample the normal gap across the tread at a looked-up geometry `geom` (from
    /// [`ContactGeometryTable::lookup`] with the same shift, roll and side), around its
    /// primary or second contact point, into caller-owned `out` (no allocation once its
    /// capacity suffices: `2·GAP_HALF_WIDTH_M/GAP_SAMPLE_SPACING_M + 1` = 251 samples),
    /// where the gap is below `max_gap_m` (at most [`GAP_MAX_M`]; the cost is proportional
    /// to the number of samples, ≈ 0.2 µs each: pass about 1.5 × the current normal
    /// penetration in a time-stepping loop).
    #[allow(clippy::too_many_arguments)]
    pub fn sample_gap(
        &self,
        lateral_shift_m: f64,
        roll_rad: f64,
        side: Side,
        geom: &ContactPointGeometry,
        which: Which,
        max_gap_m: f64,
        out: &mut GapSamples,
    ) -> Result<(), ContactError> {
        let p = match which {
            Which::Primary => geom.primary,
            Which::Second => geom
                .second
                .ok_or_else(|| ContactError::NoContact("no second contact point".into()))?,
        };
        self.pair.sample_gap(
            side.sign() * lateral_shift_m,
            side.sign() * roll_rad,
            &p,
            GAP_SAMPLE_SPACING_M,
            GAP_HALF_WIDTH_M,
            max_gap_m.min(GAP_MAX_M),
            out,
        )
    }

    /// The precomputed gap of the table node nearest to (`lateral_shift_m`, `roll_rad`) for
    /// `side` — the fast path for a time-stepping loop (a borrowed slice set, no copy, no
    /// allocation, a few ns). It is the exact normal gap at that node (sampled like
    /// [`ContactGeometryTable::sample_gap`], gap < [`GAP_MAX_M`]), in the tangent frame of the
    /// node's contact point: an approximation of the gap at the requested position off by at
    /// most half a node step (0.05 mm laterally at the default 0.1 mm) in the wheel position.
    /// `None` if the node has no such contact point. The yaw enters later, in the KP solve.
    pub fn gap_nearest(
        &self,
        lateral_shift_m: f64,
        roll_rad: f64,
        side: Side,
        which: Which,
    ) -> Option<&GapSamples> {
        let th = side.sign() * roll_rad;
        let u = side.sign() * lateral_shift_m + self.pair.r0 * th.sin();
        let (i, fu) = cell(u, self.u0, self.du, self.nu);
        let iu = if fu < 0.5 { i } else { i + 1 };
        let jt = if self.nth == 1 {
            0
        } else {
            let (j, ft) = cell(th, self.th0, self.dth, self.nth);
            if ft < 0.5 {
                j
            } else {
                j + 1
            }
        };
        let g = &self.gaps[jt * self.nu + iu][match which {
            Which::Primary => 0,
            Which::Second => 1,
        }];
        (g.s_m.len() >= 3).then_some(g)
    }

    /// Equivalent conicity (see [`WheelRailPair::equivalent_conicity`]).
    pub fn equivalent_conicity(&self, amplitude_m: f64) -> Result<f64, ContactError> {
        self.pair.equivalent_conicity(amplitude_m)
    }

    /// Number of lateral and roll nodes.
    pub fn dimensions(&self) -> (usize, usize) {
        (self.nu, self.nth)
    }
}

/// The four nodes of a table lookup with their bilinear weights.
struct TableCell {
    nodes: [usize; 4],
    weights: [f64; 4],
    nearest: usize,
}

/// The weighted mix of four contact points (bilinear interpolation between table nodes).
#[inline]
fn mix_points(w: &[f64; 4], p: [&ContactPoint; 4]) -> ContactPoint {
    let m = |f: &dyn Fn(&ContactPoint) -> f64| {
        w[0] * f(p[0]) + w[1] * f(p[1]) + w[2] * f(p[2]) + w[3] * f(p[3])
    };
    ContactPoint {
        contact_angle_rad: m(&|c| c.contact_angle_rad),
        rolling_radius_m: m(&|c| c.rolling_radius_m),
        wheel_lateral_m: m(&|c| c.wheel_lateral_m),
        rail_lateral_m: m(&|c| c.rail_lateral_m),
        track_lateral_m: m(&|c| c.track_lateral_m),
        wheel_transverse_curvature_1pm: m(&|c| c.wheel_transverse_curvature_1pm),
        rail_transverse_curvature_1pm: m(&|c| c.rail_transverse_curvature_1pm),
        gap_offset_m: m(&|c| c.gap_offset_m),
        basin_lo_m: m(&|c| c.basin_lo_m),
        basin_hi_m: m(&|c| c.basin_hi_m),
    }
}

#[inline]
fn cell(x: f64, x0: f64, dx: f64, n: usize) -> (usize, f64) {
    let t = ((x - x0) / dx).clamp(0.0, (n - 1) as f64);
    let t = if t.is_nan() { 0.0 } else { t };
    let i = (t as usize).min(n - 2);
    (i, t - i as f64)
}

impl WheelRailPair {
    /// Vertical gap between the wheel point at wheel profile coordinate `y_w` and the rail
    /// below it, at local shift `u` and roll `theta`, with the wheel reference at its nominal
    /// height (so the minimum over `y_w` is `−wheel_centre_drop_m`), m; infinite where the
    /// rail does not extend below the wheel point.
    pub fn vertical_gap_m(&self, u: f64, theta: f64, y_w: f64) -> f64 {
        self.vgap(u, (theta.cos(), theta.sin()), y_w, -0.02).0 - self.z_nominal
    }
}
