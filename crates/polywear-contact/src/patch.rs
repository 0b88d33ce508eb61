//! The common description of a contact patch: lateral strips with semi-elliptic pressure.
//!
//! Both Hertz and the Kik-Piotrowski family produce a [`StripPatch`]; FASTSIM and FaStrip
//! consume it. Contact frame: `x` rolling direction (material enters at the leading edge,
//! the largest `x` of a strip), `y` lateral in the tangent plane, `z` the normal into the wheel.
//! On strip `j` the pressure is `p(x) = p_j √(1 − ((x − x_j)/a_j)²)` for `|x − x_j| ≤ a_j`.

/// One lateral strip of a contact patch.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Strip {
    /// Lateral coordinate of the strip centre-line, m (contact frame).
    pub y_m: f64,
    /// Longitudinal centre of the strip, m (non-zero for yawed or skewed patches).
    pub x_centre_m: f64,
    /// Half-length of the strip along the rolling direction, m.
    pub half_length_m: f64,
    /// Peak of the strip's semi-elliptic pressure, Pa.
    pub peak_pressure_pa: f64,
}

/// A contact patch as lateral strips of equal width.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct StripPatch {
    /// The strips, ordered by increasing `y_m`.
    pub strips: Vec<Strip>,
    /// Width of every strip, m.
    pub strip_width_m: f64,
    /// Total normal force, N (the integral of the pressure).
    pub normal_force_n: f64,
    /// Semi-axis along x of the equivalent ellipse (the ellipse itself for Hertz), m.
    pub equivalent_a_m: f64,
    /// Semi-axis along y of the equivalent ellipse, m.
    pub equivalent_b_m: f64,
}

impl StripPatch {
    /// Fill `self` (reusing its storage) with the Hertzian ellipse of semi-axes `a_m`
    /// (rolling direction) and `b_m` (lateral) carrying `normal_force_n`, cut into
    /// `n_strips` strips of equal width. Peak pressure `p0 = 3N/(2πab)`.
    pub fn set_hertz(&mut self, a_m: f64, b_m: f64, normal_force_n: f64, n_strips: usize) {
        let n = n_strips.max(1);
        self.strips.clear();
        let dy = 2.0 * b_m / n as f64;
        let p0 = 3.0 * normal_force_n / (2.0 * std::f64::consts::PI * a_m * b_m);
        for j in 0..n {
            // mirror-exact positions: strip n−1−j sits at exactly −y_j (a mirrored patch,
            // the right wheel's of a centred wheelset, then gives the mirrored tractions)
            let y = if 2 * j + 1 < n {
                -b_m + (j as f64 + 0.5) * dy
            } else if 2 * j + 1 == n {
                0.0
            } else {
                b_m - ((n - 1 - j) as f64 + 0.5) * dy
            };
            let s = (1.0 - (y / b_m).powi(2)).max(0.0).sqrt();
            self.strips.push(Strip {
                y_m: y,
                x_centre_m: 0.0,
                half_length_m: a_m * s,
                peak_pressure_pa: p0 * s,
            });
        }
        self.strip_width_m = dy;
        self.normal_force_n = normal_force_n;
        self.equivalent_a_m = a_m;
        self.equivalent_b_m = b_m;
    }

    /// A new Hertzian patch (see [`StripPatch::set_hertz`]).
    pub fn hertz(a_m: f64, b_m: f64, normal_force_n: f64, n_strips: usize) -> Self {
        let mut p = StripPatch::default();
        p.set_hertz(a_m, b_m, normal_force_n, n_strips);
        p
    }

    /// Integral of the strip pressures: Σ_j (π/2) p_j a_j Δy, N.
    pub fn integrated_force_n(&self) -> f64 {
        self.strips
            .iter()
            .map(|s| 0.5 * std::f64::consts::PI * s.peak_pressure_pa * s.half_length_m)
            .sum::<f64>()
            * self.strip_width_m
    }

    /// Contact area Σ_j 2 a_j Δy, m².
    pub fn area_m2(&self) -> f64 {
        self.strips
            .iter()
            .map(|s| 2.0 * s.half_length_m)
            .sum::<f64>()
            * self.strip_width_m
    }

    /// Largest strip peak pressure, Pa.
    pub fn max_pressure_pa(&self) -> f64 {
        self.strips
            .iter()
            .map(|s| s.peak_pressure_pa)
            .fold(0.0, f64::max)
    }
}

/// How a [`StripPatch`] is cut into elements for FASTSIM and FaStrip.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Discretisation {
    /// Our default: element centres on a uniform grid `dx = 2 a_eq / n_x`, but the first and
    /// last element of every strip reach the exact strip edges, bounds and tractions are
    /// element averages of the analytic profiles, and the FASTSIM march starts at the exact
    /// leading edge with the rigid slip taken at the middle of each step. Exact in full
    /// adhesion and in full slip up to the strip quadrature in `y`.
    #[default]
    Refined,
    /// CONTACT's own discretisation (B = 2/3, M = 3/5): element centres inside the patch,
    /// bound sampled at the centre, implicit Euler step `dq = dx` from the element boundary,
    /// spin term at `x + dx/6`; FaStrip with element-counted strip extents and equivalent
    /// ellipse. Reproduces CONTACT's `fastsim` and `fastrip` outputs.
    ContactCompatible,
}

/// The traction bound of FASTSIM.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TractionBound {
    /// Kalker's parabolic bound: `(4/3) (p_j²/p0) (1 − u²)` per strip, `p0 = 3N/(2π a b)` of the
    /// equivalent ellipse (for a Hertz patch exactly `2N/(πab)(1 − x²/a² − y²/b²)`).
    #[default]
    Parabolic,
    /// The actual pressure `p_n` of the patch (elliptic for Hertz; KP pressure otherwise).
    Pressure,
}

/// Options of the tangential solvers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentialOptions {
    /// Elements along `x` over the equivalent-ellipse length `2 a_eq` (rows are the strips).
    /// Default 20 (with 20 strips: translational forces within 0.25 % of μN of the converged
    /// grid, test `tangential_grid_convergence_for_dynamics`).
    pub elements_along_x: usize,
    /// The discretisation.
    pub discretisation: Discretisation,
    /// FASTSIM traction bound (FaStrip always uses the pressure).
    pub bound: TractionBound,
    /// CONTACT's blending of the three flexibilities (Vollebregt & Voltr 2023).
    pub blending: bool,
    /// Rescale the bound so that its element integral equals the patch's normal force
    /// (then full sliding gives exactly `|F| = μN`). CONTACT does not.
    pub normalise_bound: bool,
    /// Sub-steps per element of the wear integration in the slip zone (0: off, the wear laws
    /// use the element values). Default 4. At the creepages of tangent track FASTSIM's slip
    /// zone is a fraction of one element, and the USFD rate is a strongly non-linear function
    /// of the local `Tγ/A`: on element values the mass loss of a tread patch changed 4×
    /// (5.0 → 21.4 µg/m) between 20 and 1280 elements along x while the forces agreed to
    /// 1.6 %. The march is repeated on a sub-grid of this many steps, with the analytic bound,
    /// over every step that slips (or exceeds the analytic bound at its end), the step after
    /// such a run, and from the trailing element to the strip's trailing
    /// edge, where the stored displacement is released; the power density of a sub-step
    /// pairs its central-difference slip with the traction at its middle (second order). The
    /// wear laws integrate over those samples ([`SlipSamples`]); the forces are those of the
    /// element march. With 4 the mass loss is within 0.6 % of its converged value at 20
    /// elements along x and 1.1 % at 10 (test `usfd_wear_converges_with_the_grid`).
    pub wear_substeps: usize,
}

impl Default for TangentialOptions {
    fn default() -> Self {
        TangentialOptions {
            elements_along_x: 20,
            discretisation: Discretisation::Refined,
            bound: TractionBound::Parabolic,
            blending: true,
            normalise_bound: true,
            wear_substeps: DEFAULT_WEAR_SUBSTEPS,
        }
    }
}

/// Default [`TangentialOptions::wear_substeps`].
pub const DEFAULT_WEAR_SUBSTEPS: usize = 4;

/// Largest [`TangentialOptions::wear_substeps`] the scenario and case readers accept.
pub const MAX_WEAR_SUBSTEPS: usize = 256;

impl TangentialOptions {
    /// CONTACT's settings for the method (`fastsim`: parabolic bound; `fastrip`: elliptic
    /// bound), blended flexibilities, no normalisation, `n_x` elements along `2a`.
    pub fn contact_compatible(elements_along_x: usize, bound: TractionBound) -> Self {
        TangentialOptions {
            elements_along_x,
            discretisation: Discretisation::ContactCompatible,
            bound,
            blending: true,
            normalise_bound: false,
            wear_substeps: DEFAULT_WEAR_SUBSTEPS,
        }
    }
}

/// Kinematic and material input of one tangential solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentialInput {
    /// Creepages of the wheel relative to the rail: longitudinal ξ, lateral η (–), spin φ (1/m).
    pub creepage: [f64; 3],
    /// Coulomb friction coefficient μ (> 0).
    pub friction: f64,
    /// Combined shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Combined Poisson ratio ν (0 < ν < 0.5).
    pub poisson_ratio: f64,
}

impl TangentialInput {
    /// Check the input (finite creepages, μ > 0, G > 0, 0 < ν < 0.5).
    pub fn validate(&self) -> Result<(), polywear_common::ParamError> {
        for (k, c) in ["creepage[0]", "creepage[1]", "creepage[2]"]
            .iter()
            .zip(self.creepage)
        {
            if !c.is_finite() {
                return Err(polywear_common::ParamError::new(*k, c, "a finite value"));
            }
        }
        polywear_common::check_positive("friction", self.friction)?;
        polywear_common::check_positive("shear_modulus_pa", self.shear_modulus_pa)?;
        if self.poisson_ratio.is_nan() || self.poisson_ratio <= 0.0 || self.poisson_ratio >= 0.5 {
            return Err(polywear_common::ParamError::new(
                "poisson_ratio",
                self.poisson_ratio,
                "0 < ν < 0.5",
            ));
        }
        Ok(())
    }
}

/// Totals of one tangential solve.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TangentialResult {
    /// Longitudinal force on the wheel, N.
    pub fx_n: f64,
    /// Lateral force on the wheel, N.
    pub fy_n: f64,
    /// Spin moment about the contact reference point (x = y = 0 of the patch), N·m.
    pub mz_nm: f64,
    /// Adhesion area over contact area.
    pub adhesion_fraction: f64,
    /// Kalker coefficients used (at the equivalent ellipse's a/b).
    pub kalker: crate::kalker::KalkerCoefficients,
    /// Flexibilities L1, L2, L3 used (after blending), m/Pa.
    pub flexibilities_m_per_pa: [f64; 3],
    /// Number of elements in contact.
    pub n_elements: usize,
}

/// Element fields of a solved patch, kept by the solver for the wear laws. Rows are the
/// strips of the patch; elements of a row are stored from trailing (small x) to leading
/// edge, row `j` occupying `row_start[j]..row_start[j + 1]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ElementFields {
    /// First element of each row, plus the total at the end.
    pub row_start: Vec<usize>,
    /// Lateral coordinate of each row, m.
    pub row_y_m: Vec<f64>,
    /// Strip width, m.
    pub dy_m: f64,
    /// Grid step along x, m.
    pub dx_m: f64,
    /// Element centre x, m.
    pub x_m: Vec<f64>,
    /// Element length along x (its share of the strip), m.
    pub len_m: Vec<f64>,
    /// Normal pressure (element value of the patch pressure), Pa.
    pub pressure_pa: Vec<f64>,
    /// Traction bound divided by μ (the pressure or the parabolic bound), Pa.
    pub bound_pa: Vec<f64>,
    /// Element value of the unit semi-ellipse `sqrt(1 − ((x − x_c)/a_j)²)` (average over the
    /// element when refined, centre value otherwise): the shape FaStrip's S1 integrates.
    pub shape: Vec<f64>,
    /// Tangential traction on the wheel, x, Pa.
    pub px_pa: Vec<f64>,
    /// Tangential traction on the wheel, y, Pa.
    pub py_pa: Vec<f64>,
    /// Local slip per unit rolling distance, x (0 in adhesion).
    pub sx: Vec<f64>,
    /// Local slip per unit rolling distance, y (0 in adhesion).
    pub sy: Vec<f64>,
    /// True where the element adheres.
    pub adhesion: Vec<bool>,
    /// Sub-element samples of the slip zone for the wear laws (filled by the march when
    /// [`TangentialOptions::wear_substeps`] > 0).
    pub slip_samples: SlipSamples,
    /// The analytic bound and pressure along the strips (for the sub-element samples).
    pub(crate) profile: BoundProfile,
    /// Per strip: the FASTSIM march's traction integrals `[∫px, ∫py, ∫x py, ∫|px|,
    /// ∫|py (η + φx)|] dx` (Pa·m, the last two for Eq. 12's wear number; see
    /// [`ElementFields::strip_totals`]).
    pub strip_force: Vec<[f64; 5]>,
    /// True when `strip_force` holds the tractions' integrals (after FASTSIM's refined
    /// march; FaStrip, which replaces the tractions, clears it): the forces and the wear
    /// number use them instead of the element sums.
    pub strip_integrals: bool,
    /// Cache of the last layout in units of (a_eq, p0_eq): a patch of the same normalised
    /// shape (every Hertz patch with the same strip count, whatever a, b and N) is rescaled
    /// instead of rebuilt.
    cache: LayoutCache,
}

/// Samples of the FASTSIM march on a sub-grid of the slipping elements, where the wear laws
/// integrate the local frictional power (see [`TangentialOptions::wear_substeps`]). Only
/// slipping sub-steps are stored; element `e` owns `samples[range[e].0..range[e].1]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SlipSamples {
    /// True when the samples replace the element values in the wear laws.
    pub enabled: bool,
    /// Per element: its samples' index range (empty when none slip).
    pub range: Vec<(u32, u32)>,
    /// The slipping sub-steps.
    pub samples: Vec<SlipSample>,
}

/// One slipping sub-step of the wear sub-grid.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlipSample {
    /// Position (end of the sub-step), m.
    pub x_m: f64,
    /// Sub-step length, m.
    pub len_m: f64,
    /// Frictional power density per unit rolling speed `|τ·s|` of the sub-step (its
    /// central-difference slip with the traction at its middle), Pa.
    pub power_density_pa: f64,
    /// Square of the normal pressure at the sample, Pa² (squares keep the square roots out of
    /// the march; only the Archard law needs the values).
    pub pressure_sq_pa2: f64,
    /// Square of the local slip per unit rolling distance.
    pub slip_sq: f64,
}

impl SlipSamples {
    /// Clear for `n` elements, enabled or not.
    pub(crate) fn reset(&mut self, n: usize, enabled: bool) {
        self.enabled = enabled;
        self.range.clear();
        self.range.resize(n, (0, 0));
        self.samples.clear();
    }

    /// The samples of element `e`.
    pub fn of(&self, e: usize) -> &[SlipSample] {
        let (a, b) = self.range[e];
        &self.samples[a as usize..b as usize]
    }

    /// The samples of element `e`, mutable.
    pub fn of_mut(&mut self, e: usize) -> &mut [SlipSample] {
        let (a, b) = self.range[e];
        &mut self.samples[a as usize..b as usize]
    }
}

/// What the grid build made of the analytic traction bound and pressure of a strip, for the
/// wear sub-grid to evaluate them at any x: bound `f_b (4/3)(p_j²/p0)(1 − u²)` (parabolic) or `f_b p_j √(1 − u²)` (pressure),
/// pressure `f_p p_j √(1 − u²)`, `u = (x − x_c)/c`, with the normalisation factors `f_b`, `f_p`
/// (1 without [`TangentialOptions::normalise_bound`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BoundProfile {
    pub parabolic: bool,
    pub p0_eq_pa: f64,
    pub bound_factor: f64,
    pub pressure_factor: f64,
}

/// The normalised layout of the last build (see [`ElementFields::build`]).
#[derive(Clone, Debug, Default, PartialEq)]
struct LayoutCache {
    /// (nx, refined, parabolic, normalise) of the cached layout; `None` when empty.
    key: Option<(usize, bool, bool, bool)>,
    /// Per strip (y/b_eq, x_c/a_eq, c/a_eq, p/p0_eq) and the strip width / b_eq.
    strips: Vec<[f64; 4]>,
    width: f64,
    /// Normalised x/a_eq, len/a_eq, pressure/p0, bound/p0 of every element (the shape is
    /// scale-free and kept in `ElementFields::shape`).
    x: Vec<f64>,
    len: Vec<f64>,
    pressure: Vec<f64>,
    bound: Vec<f64>,
    /// The normalisation factors of that build (scale-free).
    factors: (f64, f64),
}

/// `asin(x)` to 2e-8 absolute (Abramowitz & Stegun 4.4.46), about 3× cheaper than libm's.
#[inline]
pub(crate) fn fast_asin(x: f64) -> f64 {
    let ax = x.abs().min(1.0);
    let poly = 1.570_796_305_0
        + ax * (-0.214_598_801_6
            + ax * (0.088_978_987_4
                + ax * (-0.050_174_304_6
                    + ax * (0.030_891_881_0
                        + ax * (-0.017_088_125_6
                            + ax * (0.006_670_090_1 - 0.001_262_491_1 * ax))))));
    let r = std::f64::consts::FRAC_PI_2 - (1.0 - ax).sqrt() * poly;
    if x < 0.0 {
        -r
    } else {
        r
    }
}

/// Primitive of `sqrt(1 − u²)`: `½(u sqrt(1 − u²) + asin u)` (u clamped to [−1, 1]).
#[inline]
pub(crate) fn semi_ellipse_primitive(u: f64) -> f64 {
    let u = u.clamp(-1.0, 1.0);
    0.5 * (u * (1.0 - u * u).max(0.0).sqrt() + fast_asin(u))
}

/// `∫ sqrt(c² − (x − m)²) dx` over `[lo, hi]` (zero outside |x − m| < c).
pub(crate) fn semi_ellipse_integral(c: f64, m: f64, lo: f64, hi: f64) -> f64 {
    if c <= 0.0 || hi <= lo {
        return 0.0;
    }
    c * c * (semi_ellipse_primitive((hi - m) / c) - semi_ellipse_primitive((lo - m) / c))
}

impl ElementFields {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.x_m.len()
    }

    /// True when there is no element.
    pub fn is_empty(&self) -> bool {
        self.x_m.is_empty()
    }

    /// Number of rows (strips).
    pub fn n_rows(&self) -> usize {
        self.row_y_m.len()
    }

    /// Fill the grid from `patch` (reusing the storage: no allocation once the buffers are
    /// large enough). A patch whose shape in units of `(a_eq, b_eq, p0)` equals the previous
    /// one (every Hertz patch of the same strip count) is rescaled from a cached layout
    /// instead of rebuilt. Tractions and slips are left to the solvers.
    pub fn build(&mut self, patch: &StripPatch, opts: &TangentialOptions) {
        let a_eq = patch.equivalent_a_m;
        let b_eq = patch.equivalent_b_m;
        let p0_eq = 3.0 * patch.normal_force_n / (2.0 * std::f64::consts::PI * a_eq * b_eq);
        let key = (
            opts.elements_along_x.max(2),
            opts.discretisation == Discretisation::Refined,
            opts.bound == TractionBound::Parabolic,
            opts.normalise_bound,
        );
        if self.cache_matches(patch, key, a_eq, b_eq, p0_eq) {
            self.rescale_from_cache(patch, a_eq, b_eq, p0_eq);
            return;
        }
        self.build_full(patch, opts);
        self.store_cache(patch, key, a_eq, b_eq, p0_eq);
        // the grid as the cached path gives it (x/a·a is not always x): a solve's bits then
        // do not depend on whether its patch was the first of its shape
        if self.cache.key.is_some() {
            self.rescale_from_cache(patch, a_eq, b_eq, p0_eq);
        }
    }

    fn cache_matches(
        &self,
        patch: &StripPatch,
        key: (usize, bool, bool, bool),
        a_eq: f64,
        b_eq: f64,
        p0_eq: f64,
    ) -> bool {
        const TOL: f64 = 1e-12;
        let c = &self.cache;
        if c.key != Some(key)
            || c.strips.len() != patch.strips.len()
            || !(a_eq > 0.0 && b_eq > 0.0 && p0_eq > 0.0)
            || (patch.strip_width_m / b_eq - c.width).abs() > TOL
        {
            return false;
        }
        let (ia, ib, ip) = (1.0 / a_eq, 1.0 / b_eq, 1.0 / p0_eq);
        patch.strips.iter().zip(&c.strips).all(|(s, n)| {
            (s.y_m * ib - n[0]).abs() <= TOL
                && (s.x_centre_m * ia - n[1]).abs() <= TOL
                && (s.half_length_m * ia - n[2]).abs() <= TOL
                && (s.peak_pressure_pa * ip - n[3]).abs() <= TOL
        })
    }

    fn store_cache(
        &mut self,
        patch: &StripPatch,
        key: (usize, bool, bool, bool),
        a_eq: f64,
        b_eq: f64,
        p0_eq: f64,
    ) {
        if !(a_eq > 0.0 && b_eq > 0.0 && p0_eq > 0.0) {
            self.cache.key = None;
            return;
        }
        let (ia, ib, ip) = (1.0 / a_eq, 1.0 / b_eq, 1.0 / p0_eq);
        let c = &mut self.cache;
        c.key = Some(key);
        c.width = patch.strip_width_m * ib;
        c.strips.clear();
        c.strips.extend(patch.strips.iter().map(|s| {
            [
                s.y_m * ib,
                s.x_centre_m * ia,
                s.half_length_m * ia,
                s.peak_pressure_pa * ip,
            ]
        }));
        c.x.clear();
        c.x.extend(self.x_m.iter().map(|v| v * ia));
        c.len.clear();
        c.len.extend(self.len_m.iter().map(|v| v * ia));
        c.pressure.clear();
        c.pressure.extend(self.pressure_pa.iter().map(|v| v * ip));
        c.bound.clear();
        c.bound.extend(self.bound_pa.iter().map(|v| v * ip));
        c.factors = (self.profile.bound_factor, self.profile.pressure_factor);
    }

    fn rescale_from_cache(&mut self, patch: &StripPatch, a_eq: f64, _b_eq: f64, p0_eq: f64) {
        // row_start and the array lengths are those of the cached build
        let c = &self.cache;
        for (y, s) in self.row_y_m.iter_mut().zip(&patch.strips) {
            *y = s.y_m;
        }
        self.dx_m = 2.0 * a_eq / c.key.map(|k| k.0).unwrap_or(2) as f64;
        self.dy_m = patch.strip_width_m;
        for (d, v) in self.x_m.iter_mut().zip(&c.x) {
            *d = v * a_eq;
        }
        for (d, v) in self.len_m.iter_mut().zip(&c.len) {
            *d = v * a_eq;
        }
        for (d, v) in self.pressure_pa.iter_mut().zip(&c.pressure) {
            *d = v * p0_eq;
        }
        for (d, v) in self.bound_pa.iter_mut().zip(&c.bound) {
            *d = v * p0_eq;
        }
        self.profile.p0_eq_pa = p0_eq;
        (self.profile.bound_factor, self.profile.pressure_factor) = c.factors;
    }

    fn build_full(&mut self, patch: &StripPatch, opts: &TangentialOptions) {
        self.row_start.clear();
        self.row_y_m.clear();
        self.x_m.clear();
        self.len_m.clear();
        self.pressure_pa.clear();
        self.bound_pa.clear();
        self.shape.clear();
        let a_eq = patch.equivalent_a_m;
        let b_eq = patch.equivalent_b_m;
        let nx = opts.elements_along_x.max(2) as f64;
        let dx = 2.0 * a_eq / nx;
        let inv_dx = 1.0 / dx;
        self.dx_m = dx;
        self.dy_m = patch.strip_width_m;
        let refined = opts.discretisation == Discretisation::Refined;
        let parabolic = opts.bound == TractionBound::Parabolic;
        let p0_eq = 3.0 * patch.normal_force_n / (2.0 * std::f64::consts::PI * a_eq * b_eq);
        let (mut tot_p, mut tot_b) = (0.0_f64, 0.0_f64);
        let f_end = semi_ellipse_primitive(1.0);
        for s in &patch.strips {
            self.row_start.push(self.x_m.len());
            self.row_y_m.push(s.y_m);
            let (c, m, p) = (s.half_length_m, s.x_centre_m, s.peak_pressure_pa);
            if c <= 0.0 || p <= 0.0 || dx.is_nan() || dx <= 0.0 {
                continue;
            }
            let inv_c = 1.0 / c;
            // columns x_k = −a_eq + (k + ½) dx with |x_k − m| < c
            let mut k_lo = ((m - c + a_eq) * inv_dx - 0.5).floor() as i64;
            let mut k_hi = ((m + c + a_eq) * inv_dx - 0.5).ceil() as i64;
            let inside = |k: i64| {
                let u = (-a_eq + (k as f64 + 0.5) * dx - m) * inv_c;
                u * u < 1.0
            };
            while k_lo <= k_hi && !inside(k_lo) {
                k_lo += 1;
            }
            while k_hi >= k_lo && !inside(k_hi) {
                k_hi -= 1;
            }
            if k_lo > k_hi {
                if !refined {
                    continue;
                }
                // a strip shorter than one element still carries its load
                let k = ((m + a_eq) * inv_dx - 0.5).round() as i64;
                k_lo = k;
                k_hi = k;
            }
            let par = 4.0 / 3.0 * p * p / p0_eq;
            if refined {
                // element averages of the analytic profiles; the end elements reach the strip
                // edges, so the strip integrals are exact: (π/2) p c and (4/3) par c.
                tot_p += 0.5 * std::f64::consts::PI * p * c;
                tot_b += if parabolic {
                    4.0 / 3.0 * par * c
                } else {
                    0.5 * std::f64::consts::PI * p * c
                };
                let mut f_prev = -f_end;
                let mut q_prev = -2.0 / 3.0;
                let mut lo = m - c;
                for k in k_lo..=k_hi {
                    let x = -a_eq + (k as f64 + 0.5) * dx;
                    let last = k == k_hi;
                    let (hi, f_hi, u_hi) = if last {
                        (m + c, f_end, 1.0)
                    } else {
                        let hi = x + 0.5 * dx;
                        let u = (hi - m) * inv_c;
                        (hi, semi_ellipse_primitive(u), u)
                    };
                    let len = hi - lo;
                    let inv_len = 1.0 / len;
                    let sh = c * (f_hi - f_prev) * inv_len;
                    let pr = p * sh;
                    f_prev = f_hi;
                    self.shape.push(sh);
                    let bound = if parabolic {
                        let q_hi = u_hi - u_hi * u_hi * u_hi / 3.0;
                        let v = par * c * (q_hi - q_prev) * inv_len;
                        q_prev = q_hi;
                        v
                    } else {
                        pr
                    };
                    self.x_m.push(x);
                    self.len_m.push(len);
                    self.pressure_pa.push(pr);
                    self.bound_pa.push(bound);
                    lo = hi;
                }
            } else {
                for k in k_lo..=k_hi {
                    let x = -a_eq + (k as f64 + 0.5) * dx;
                    let u = (x - m) * inv_c;
                    let w = (1.0 - u * u).max(0.0);
                    let sh = w.sqrt();
                    let pr = p * sh;
                    self.shape.push(sh);
                    let bound = if parabolic { par * w } else { pr };
                    tot_p += pr * dx;
                    tot_b += bound * dx;
                    self.x_m.push(x);
                    self.len_m.push(dx);
                    self.pressure_pa.push(pr);
                    self.bound_pa.push(bound);
                }
            }
        }
        self.row_start.push(self.x_m.len());
        self.profile = BoundProfile {
            parabolic,
            p0_eq_pa: p0_eq,
            bound_factor: 1.0,
            pressure_factor: 1.0,
        };
        if opts.normalise_bound {
            let n = patch.normal_force_n;
            let dy = self.dy_m;
            if tot_b > 0.0 {
                let f = n / (tot_b * dy);
                self.bound_pa.iter_mut().for_each(|b| *b *= f);
                self.profile.bound_factor = f;
            }
            if tot_p > 0.0 {
                let f = n / (tot_p * dy);
                self.pressure_pa.iter_mut().for_each(|b| *b *= f);
                self.profile.pressure_factor = f;
            }
        }
        // tractions, slips and flags are all written by the solvers: no zeroing needed
        let n = self.x_m.len();
        for v in [&mut self.px_pa, &mut self.py_pa, &mut self.sx, &mut self.sy] {
            v.resize(n, 0.0);
        }
        self.adhesion.resize(n, false);
    }

    /// Totals `(Fx, Fy, Mz)` of the FASTSIM march's strip integrals ([`Self::strip_force`]):
    /// the traction integrated along each strip by trapezoids between the march's points
    /// (exact for the linear traction of adhesion, where the element values are point values
    /// at the grid centres, off-centre in the end elements) and over the slip zone's sub-grid.
    /// On a tread patch at 20 elements along x they are within 0.1 % of the converged force
    /// where the element sums are 1.6–3.4 % off (test `strip_integrals_converge_faster`).
    pub fn strip_totals(&self) -> (f64, f64, f64) {
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        for (j, [a, b, c, _, _]) in self.strip_force.iter().enumerate() {
            fx += a;
            fy += b;
            mz += c - self.row_y_m[j] * a;
        }
        (fx * self.dy_m, fy * self.dy_m, mz * self.dy_m)
    }

    /// The adhesion area over the contact area (element lengths; the strips are of equal
    /// width).
    pub fn adhesion_fraction(&self) -> f64 {
        let (mut adh, mut tot) = (0.0, 0.0);
        for (w, a) in self.len_m.iter().zip(&self.adhesion) {
            tot += w;
            if *a {
                adh += w;
            }
        }
        if tot > 0.0 {
            adh / tot
        } else {
            0.0
        }
    }

    /// Totals `(Fx, Fy, Mz, adhesion fraction)` of the current tractions.
    pub fn totals(&self) -> (f64, f64, f64, f64) {
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        for j in 0..self.n_rows() {
            let y = self.row_y_m[j];
            let r = self.row_start[j]..self.row_start[j + 1];
            let (mut rx, mut ry, mut rm) = (0.0, 0.0, 0.0);
            for (((px, py), x), w) in self.px_pa[r.clone()]
                .iter()
                .zip(&self.py_pa[r.clone()])
                .zip(&self.x_m[r.clone()])
                .zip(&self.len_m[r])
            {
                rx += px * w;
                ry += py * w;
                rm += x * py * w;
            }
            fx += rx;
            fy += ry;
            mz += rm - y * rx;
        }
        let dy = self.dy_m;
        (fx * dy, fy * dy, mz * dy, self.adhesion_fraction())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The strip sum of a Hertz ellipse converges to N at second order in the strip width
    /// (midpoint rule on a smooth integrand except at the ends, where the sqrt singularity of
    /// the derivative makes it O(Δy^1.5)): 200 strips give better than 1e-3.
    #[test]
    fn hertz_strips_carry_the_load() {
        let p = StripPatch::hertz(0.006, 0.004, 1.0e5, 200);
        let rel = (p.integrated_force_n() - 1.0e5).abs() / 1.0e5;
        assert!(rel < 1e-3, "rel {rel}");
        let area = std::f64::consts::PI * 0.006 * 0.004;
        assert!((p.area_m2() - area).abs() / area < 1e-3);
    }
}
