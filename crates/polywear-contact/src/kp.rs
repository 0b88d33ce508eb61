//! Kik-Piotrowski (KP) non-Hertzian normal contact, its Hertz-consistent variant KPEC, and
//! the yaw treatment exposed as `NormalModel::MkpYaw`.
//!
//! # What is implemented (contact-models.md §2, §3, §5)
//! The input is the undeformed gap across the tread in the contact tangent frame
//! ([`GapSamples`]: `gap(s)` and the wheel's longitudinal radius `R(s)`, so the 3-D gap is
//! `h(x, s) = gap(s) + (x − x_c(s))²/(2R(s))`, rail straight) and the normal approach δ.
//! * **KP**: separate patches are the connected `s`-intervals where `gap < δ`; each patch
//!   `i` has its own penetration `δ_i = δ − min gap` (§2 step 1, per-patch choice). Its
//!   strips are where `gap < min gap + ε δ_i` with virtual-penetration ratio ε = 0.55; strip
//!   half-length `c(s) = sqrt(2R(ε δ_i − gap + min gap))`; pressure
//!   `p = p0 sqrt(c² − (x − x_c)²)/c_max` (§2 step 3, strip-length form); `p0` from the
//!   **displacement condition** at the deepest point with the **full** δ_i:
//!   `δ_i = (1/(πE*)) ∬ p/r dA` (§2 step 4), so `N = p0 (π/2) Σ c_j² Δs / c_max`.
//! * **KPEC** (CONTACT's KP with ellipse correction, §3): the ratio ε varies with `s`,
//!   `ε(s) = [A a² − (A a² − B b²)((s − s_mid)/b)²]/δ`, with `A = 1/(2R(s0))`, `B` from the
//!   lateral extent of the ε = ½ region, `(a, b)` the Hertz semi-axes for `(A, B)` at
//!   approach δ: a Hertzian gap gives exactly the Hertz ellipse.
//! * **Yaw** ("KP with the exact yaw gap (MKP-Yaw-compatible recipe)", §5.3): the strips
//!   are centred at `x_c(s) = −ψ (y_a(s) + r(s) r'(s))` (relative to the contact point;
//!   `y_a` the wheel's axle coordinate from the yaw axis, `r'` = dr/dy) and the lateral gap
//!   is changed by `−ψ² (r r'²/2 + r' y_a/2)` (re-zeroed): the second-order expansion of the
//!   exact yawed gap of §5.1, minimised along each strip. §5.2 writes `r' y_a` instead of
//!   `r' y_a/2`: it drops the `cos ψ` of the axial coordinate `s = y cos ψ − x sin ψ`, which is
//!   negligible in its check 11.8 (yaw axis through the contact, y ≤ 20 mm) but not for a
//!   wheelset yawing about its centre (y_a ≈ 0.75 m). The expansion is applied in
//!   the inclined contact plane as derived for the vertical one (an approximation in flange
//!   contact). MKP-Yaw's own formulas (Sun et al. 2020) could not be established; this is
//!   **not** their model, only a recipe compatible with its stated idea. The yaw works with
//!   either variant; `NormalModel::MkpYaw` uses it with KPEC
//!   ([`crate::wheel_rail::NormalOptions::from_model`]).
//!
//! The 1/r integral: per strip, two-point Gauss–Legendre across its width; along x, the
//! closed form `∫ sqrt(c² − x²)/sqrt(x² + d²) dx = 2 sqrt(c² + d²)[K(k) − E(k)]`
//! (§1.7, for strips close to the field point, where the yaw shift is neglected) or
//! Gauss–Chebyshev of the second kind (16 nodes at `c/2 ≤ |d| < 2c`, 8 beyond; with the
//! yaw shift); the strip through the field
//! point is integrated over its width with the log singularity subtracted analytically.
//!
//! Limitations (§2, §10): geometric (not elastic) pressure shape across strips, independent
//! patches, half-space, identical materials.
//!
//! ```
//! use polywear_contact::kp::{KpWorkspace, KpOptions, KpVariant, elliptic_gap};
//! // Hertz gap h = x²/920 + y²/600 mm⁻¹ (R = 460 mm, lateral 1/600): KPEC gives Hertz.
//! let gap = elliptic_gap(1.0 / 0.46, 1.0 / 0.3, 0.03, 401);
//! let mut ws = KpWorkspace::new(KpOptions { variant: KpVariant::Kpec, ..KpOptions::default() });
//! let e_star = 2.1e11 / (1.0 - 0.3f64 * 0.3) / 2.0;
//! let delta = ws.solve_load(&gap, 0.0, 1.0e5, e_star).unwrap();
//! assert!((delta - 104.12e-6).abs() < 0.5e-6);
//! ```

use crate::geometry::GapSamples;
use crate::params::ContactError;
use crate::patch::{Strip, StripPatch};
use std::f64::consts::PI;

/// Which Kik-Piotrowski variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KpVariant {
    /// Original KP with a constant virtual-penetration ratio `epsilon`.
    Kp {
        /// Virtual-penetration ratio (0.55 in Piotrowski & Kik 2008).
        epsilon: f64,
    },
    /// CONTACT's KPEC (y-dependent ratio from Hertz).
    Kpec,
}

/// Options of the KP solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KpOptions {
    /// Variant (default KP with ε = 0.55).
    pub variant: KpVariant,
    /// Strips per patch (default 40).
    pub strips_per_patch: usize,
    /// Largest number of separate patches kept per gap (default 4).
    pub max_patches: usize,
}

impl Default for KpOptions {
    fn default() -> Self {
        KpOptions {
            variant: KpVariant::Kp { epsilon: 0.55 },
            strips_per_patch: 40,
            max_patches: 4,
        }
    }
}

/// Figures of one KP patch.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct KpPatchInfo {
    /// Local penetration δ_i of the patch, m.
    pub penetration_m: f64,
    /// Normal force, N.
    pub normal_force_n: f64,
    /// Peak pressure, Pa.
    pub max_pressure_pa: f64,
    /// Tangent-frame lateral position of the deepest point, m.
    pub deepest_s_m: f64,
    /// Lateral extent of the patch `(s_lo, s_hi)`, m.
    pub extent_m: (f64, f64),
    /// Patch area, m².
    pub area_m2: f64,
}

const N_CHEB: usize = 16;
const N_CHEB_FAR: usize = 8;
const MAX_SAMPLES: usize = 1024;

/// Solver state and buffers: reuse one per contact (no allocation per call once warm).
#[derive(Clone, Debug)]
pub struct KpWorkspace {
    opts: KpOptions,
    patches: Vec<StripPatch>,
    info: Vec<KpPatchInfo>,
    n_active: usize,
    f_eff: Vec<f64>,
    xs: Vec<f64>,
    cheb_t: [f64; N_CHEB],
    cheb_w: [f64; N_CHEB],
    cheb_far_t: [f64; N_CHEB_FAR],
    cheb_far_w: [f64; N_CHEB_FAR],
    lead_m: f64,
}

impl KpWorkspace {
    /// A workspace for `opts`.
    pub fn new(opts: KpOptions) -> Self {
        let ns = opts.strips_per_patch.max(4);
        let mp = opts.max_patches.max(1);
        let mut cheb_t = [0.0; N_CHEB];
        let mut cheb_w = [0.0; N_CHEB];
        for k in 0..N_CHEB {
            let th = (k + 1) as f64 * PI / (N_CHEB + 1) as f64;
            cheb_t[k] = th.cos();
            cheb_w[k] = PI / (N_CHEB + 1) as f64 * th.sin().powi(2);
        }
        let mut cheb_far_t = [0.0; N_CHEB_FAR];
        let mut cheb_far_w = [0.0; N_CHEB_FAR];
        for k in 0..N_CHEB_FAR {
            let th = (k + 1) as f64 * PI / (N_CHEB_FAR + 1) as f64;
            cheb_far_t[k] = th.cos();
            cheb_far_w[k] = PI / (N_CHEB_FAR + 1) as f64 * th.sin().powi(2);
        }
        KpWorkspace {
            opts: KpOptions {
                strips_per_patch: ns,
                max_patches: mp,
                ..opts
            },
            patches: (0..mp)
                .map(|_| StripPatch {
                    strips: Vec::with_capacity(ns),
                    ..StripPatch::default()
                })
                .collect(),
            info: vec![KpPatchInfo::default(); mp],
            n_active: 0,
            f_eff: Vec::with_capacity(MAX_SAMPLES),
            xs: Vec::with_capacity(MAX_SAMPLES),
            cheb_t,
            cheb_w,
            cheb_far_t,
            cheb_far_w,
            lead_m: 0.0,
        }
    }

    /// The options.
    pub fn options(&self) -> &KpOptions {
        &self.opts
    }

    /// The patches of the last solution (strip `y_m` = tangent-frame `s`, `x_centre_m` the
    /// yaw shift relative to the contact point).
    pub fn patches(&self) -> &[StripPatch] {
        &self.patches[..self.n_active]
    }

    /// Longitudinal position of the contact point (s = 0) caused by the yaw, m: the strip
    /// shifts `x_centre_m` are relative to it. `−ψ (y_a + r r')` at s = 0 (e.g. −7 mm for
    /// ψ = 12 mrad on a 0.72 m axle arm); 0 without yaw.
    pub fn contact_lead_m(&self) -> f64 {
        self.lead_m
    }

    /// Figures of the patches of the last solution.
    pub fn info(&self) -> &[KpPatchInfo] {
        &self.info[..self.n_active]
    }

    /// Prepare the effective gap and strip shifts for local yaw `yaw_rad`.
    fn prepare(&mut self, gap: &GapSamples, yaw_rad: f64) -> Result<(), ContactError> {
        let n = gap.s_m.len();
        if n < 3 || gap.gap_m.len() != n || gap.radius_m.len() != n {
            return Err(ContactError::NoContact(
                "gap function has fewer than 3 samples".into(),
            ));
        }
        self.f_eff.clear();
        self.xs.clear();
        let has_yaw = yaw_rad != 0.0
            && gap.axial_m.len() == n
            && gap.radius_slope.len() == n
            && gap.rolling_radius_m.len() == n;
        for k in 0..n {
            if has_yaw {
                let (ya, rp, r) = (gap.axial_m[k], gap.radius_slope[k], gap.rolling_radius_m[k]);
                // contact-models.md §5.2, with the cos ψ term of the axial coordinate kept
                // (h_min = f0 − ψ²(r r'²/2 + r' y_a/2), see the module docs)
                self.xs.push(-yaw_rad * (ya + r * rp));
                self.f_eff
                    .push(gap.gap_m[k] - yaw_rad * yaw_rad * (0.5 * r * rp * rp + 0.5 * rp * ya));
            } else {
                self.xs.push(0.0);
                self.f_eff.push(gap.gap_m[k]);
            }
        }
        let fmin = self.f_eff.iter().cloned().fold(f64::INFINITY, f64::min);
        // x shift relative to the sample nearest s = 0
        let k0 = gap
            .s_m
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |a, (k, &s)| {
                if s.abs() < a.1 {
                    (k, s.abs())
                } else {
                    a
                }
            })
            .0;
        let x0 = self.xs[k0];
        self.lead_m = x0;
        for k in 0..n {
            self.f_eff[k] -= fmin;
            self.xs[k] -= x0;
            if !self.f_eff[k].is_finite() || gap.radius_m[k].is_nan() || gap.radius_m[k] <= 0.0 {
                return Err(ContactError::NoContact("non-finite gap sample".into()));
            }
        }
        Ok(())
    }

    /// KP patches for normal approach `delta_m` on `gap` with local yaw `yaw_rad`
    /// (`side.sign()` × the wheelset yaw about +z, as for the geometry's side-local frame;
    /// 0 for no yaw treatment); returns the total normal force, N. `e_star_pa` is the contact modulus `E*`
    /// (`1/E* = Σ(1 − ν_i²)/E_i`).
    pub fn solve_penetration(
        &mut self,
        gap: &GapSamples,
        yaw_rad: f64,
        delta_m: f64,
        e_star_pa: f64,
    ) -> Result<f64, ContactError> {
        if !(delta_m.is_finite() && e_star_pa > 0.0 && e_star_pa.is_finite()) {
            return Err(ContactError::Param(polywear_common::ParamError::new(
                "penetration_m",
                delta_m,
                "finite",
            )));
        }
        self.prepare(gap, yaw_rad)?;
        Ok(self.build(gap, delta_m, e_star_pa))
    }

    /// Find the approach δ at which the total normal force equals `normal_force_n`
    /// (bracketed secant on `N^{2/3}`, which is nearly linear in δ); the patches of that
    /// solution stay in the workspace. Returns δ, m.
    pub fn solve_load(
        &mut self,
        gap: &GapSamples,
        yaw_rad: f64,
        normal_force_n: f64,
        e_star_pa: f64,
    ) -> Result<f64, ContactError> {
        if !(normal_force_n > 0.0 && normal_force_n.is_finite()) {
            return Err(ContactError::Param(polywear_common::ParamError::new(
                "normal_force_n",
                normal_force_n,
                "> 0",
            )));
        }
        if !(e_star_pa > 0.0 && e_star_pa.is_finite()) {
            return Err(ContactError::Param(polywear_common::ParamError::new(
                "contact_modulus_pa",
                e_star_pa,
                "> 0",
            )));
        }
        self.prepare(gap, yaw_rad)?;
        let f = |ws: &mut Self, d: f64| ws.build(gap, d, e_star_pa);
        root_on_two_thirds(normal_force_n, 5e-5, |d| f(self, d), "KP load")
    }

    /// Build patches for approach δ from the prepared effective gap; returns total N.
    fn build(&mut self, gap: &GapSamples, delta: f64, e_star: f64) -> f64 {
        self.n_active = 0;
        let n = gap.s_m.len();
        if delta <= 0.0 {
            return 0.0;
        }
        let mut total = 0.0;
        let mut k = 0;
        while k < n && self.n_active < self.opts.max_patches {
            if self.f_eff[k] >= delta {
                k += 1;
                continue;
            }
            let r_lo = k;
            while k < n && self.f_eff[k] < delta {
                k += 1;
            }
            let r_hi = k - 1; // inclusive
            total += self.build_patch(gap, r_lo, r_hi, delta, e_star);
        }
        total
    }

    #[inline]
    fn interp(&self, gap: &GapSamples, v: &[f64], s: f64) -> f64 {
        let s0 = gap.s_m[0];
        let ds = gap.s_m[1] - gap.s_m[0];
        let t = ((s - s0) / ds).clamp(0.0, (v.len() - 1) as f64);
        let i = (t as usize).min(v.len() - 2);
        let u = t - i as f64;
        v[i] * (1.0 - u) + v[i + 1] * u
    }

    fn build_patch(
        &mut self,
        gap: &GapSamples,
        r_lo: usize,
        r_hi: usize,
        delta: f64,
        e_star: f64,
    ) -> f64 {
        let s = &gap.s_m;
        let ds = s[1] - s[0];
        // deepest point, refined by a parabola
        let mut im = r_lo;
        for k in r_lo..=r_hi {
            if self.f_eff[k] < self.f_eff[im] {
                im = k;
            }
        }
        let (mut s0, mut fmin) = (s[im], self.f_eff[im]);
        if im > 0 && im + 1 < s.len() {
            let (a, b, c) = (self.f_eff[im - 1], self.f_eff[im], self.f_eff[im + 1]);
            let den = a - 2.0 * b + c;
            if den > 0.0 {
                let t = (0.5 * (a - c) / den).clamp(-0.5, 0.5);
                s0 = s[im] + t * ds;
                fmin = b - 0.25 * (a - c) * t;
                fmin = fmin.min(b).max(0.0f64.min(b));
            }
        }
        let di = delta - fmin;
        if di <= 0.0 {
            return 0.0;
        }
        let r0 = self.interp(gap, &gap.radius_m, s0);
        // threshold parameters
        let (kpec, eps_c, a_ax, b_ax, s_mid, aa, bb) = match self.opts.variant {
            KpVariant::Kp { epsilon } => (false, epsilon, 0.0, 0.0, 0.0, 0.0, 0.0),
            KpVariant::Kpec => {
                let half = fmin + 0.5 * di;
                let (ya, yb) = self.crossing(gap, r_lo, r_hi, |_| half);
                let ymid = 0.5 * (ya + yb);
                let a_c = 1.0 / (2.0 * r0);
                let b_c = (0.5 * di / (yb - ymid).max(1e-9).powi(2)).max(0.1);
                let (ax, mut by) = hertz_axes_from_approach(a_c, b_c, di);
                by = by.max(1.1 * (s0 - ymid).abs());
                (true, 0.0, ax, by, ymid, a_c, b_c)
            }
        };
        let eps_at = |sv: f64| -> f64 {
            if kpec {
                let q = (sv - s_mid) / b_ax;
                ((aa * a_ax * a_ax - (aa * a_ax * a_ax - bb * b_ax * b_ax) * q * q) / di)
                    .clamp(0.0, 1.0)
            } else {
                eps_c
            }
        };
        let thr = |sv: f64| fmin + eps_at(sv) * di;
        let (sa, sb) = self.crossing(gap, r_lo, r_hi, thr);
        if sb.is_nan() || sa.is_nan() || sb <= sa {
            return 0.0;
        }
        let ns = self.opts.strips_per_patch;
        let w = (sb - sa) / ns as f64;
        let slot = self.n_active;
        let mut strips = std::mem::take(&mut self.patches[slot].strips);
        strips.clear();
        let mut cmax = 0.0f64;
        let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for j in 0..ns {
            let sj = sa + (j as f64 + 0.5) * w;
            let fj = self.interp(gap, &self.f_eff, sj);
            let rj = self.interp(gap, &gap.radius_m, sj);
            let xj = self.interp(gap, &self.xs, sj);
            let c = (2.0 * rj * (thr(sj) - fj)).max(0.0).sqrt();
            cmax = cmax.max(c);
            if c > 0.0 {
                xmin = xmin.min(xj - c);
                xmax = xmax.max(xj + c);
            }
            strips.push(Strip {
                y_m: sj,
                x_centre_m: xj,
                half_length_m: c,
                peak_pressure_pa: 0.0,
            });
        }
        if cmax <= 0.0 {
            self.patches[slot].strips = strips;
            return 0.0;
        }
        // displacement integral at the deepest point (x0, s0)
        let x0 = self.interp(gap, &self.xs, s0);
        let mut dint = 0.0;
        for st in &strips {
            if st.half_length_m <= 0.0 {
                continue;
            }
            let d_lo = st.y_m - 0.5 * w - s0;
            let d_hi = st.y_m + 0.5 * w - s0;
            dint += self.strip_integral(st.half_length_m, x0 - st.x_centre_m, d_lo, d_hi);
        }
        let dint = dint / cmax;
        let p0 = PI * e_star * di / dint;
        let mut nf = 0.0;
        let mut area = 0.0;
        for st in strips.iter_mut() {
            st.peak_pressure_pa = p0 * st.half_length_m / cmax;
            nf += 0.5 * PI * st.peak_pressure_pa * st.half_length_m * w;
            area += 2.0 * st.half_length_m * w;
        }
        // equivalent ellipse (§1.6): area and bounding-box aspect ratio
        let lx = (xmax - xmin).max(1e-12);
        let ly = sb - sa;
        let r = (area / PI).sqrt();
        let p = &mut self.patches[slot];
        p.strips = strips;
        p.strip_width_m = w;
        p.normal_force_n = nf;
        p.equivalent_a_m = r * (lx / ly).sqrt();
        p.equivalent_b_m = r * (ly / lx).sqrt();
        self.info[slot] = KpPatchInfo {
            penetration_m: di,
            normal_force_n: nf,
            max_pressure_pa: p0,
            deepest_s_m: s0,
            extent_m: (sa, sb),
            area_m2: area,
        };
        self.n_active += 1;
        nf
    }

    /// First and last `s` in the run where `f_eff < thr(s)`, by linear interpolation of
    /// `f_eff − thr` between samples (clipped at the run ends).
    fn crossing(
        &self,
        gap: &GapSamples,
        r_lo: usize,
        r_hi: usize,
        thr: impl Fn(f64) -> f64,
    ) -> (f64, f64) {
        let s = &gap.s_m;
        let g = |k: usize| self.f_eff[k] - thr(s[k]);
        let mut first = None;
        let mut last = None;
        for k in r_lo..=r_hi {
            if g(k) < 0.0 {
                if first.is_none() {
                    first = Some(k);
                }
                last = Some(k);
            }
        }
        let (Some(a), Some(b)) = (first, last) else {
            return (0.0, 0.0);
        };
        let lo = if a > 0 {
            let (g0, g1) = (g(a - 1), g(a));
            s[a - 1] + (s[a] - s[a - 1]) * g0 / (g0 - g1)
        } else {
            s[a]
        };
        let hi = if b + 1 < s.len() {
            let (g0, g1) = (g(b), g(b + 1));
            s[b] + (s[b + 1] - s[b]) * g0 / (g0 - g1)
        } else {
            s[b]
        };
        (lo, hi)
    }

    /// ∫_{d_lo}^{d_hi} J(c, e, d) dd with J the x-integral of sqrt(c² − x²)/r.
    fn strip_integral(&self, c: f64, e: f64, d_lo: f64, d_hi: f64) -> f64 {
        if d_lo < 0.0 && d_hi > 0.0 {
            return singular_part(c, -d_lo) + singular_part(c, d_hi);
        }
        let mid = 0.5 * (d_lo + d_hi);
        let half = 0.5 * (d_hi - d_lo);
        let g = half / 3f64.sqrt();
        half * (self.j_shifted(c, e, mid - g) + self.j_shifted(c, e, mid + g))
    }

    #[inline]
    fn j_shifted(&self, c: f64, e: f64, d: f64) -> f64 {
        let d = d.abs();
        if d >= 2.0 * c {
            // smooth kernel: 8 nodes converge like (2 + √5)^(−16) ≈ 1e-10
            let mut acc = 0.0;
            for k in 0..N_CHEB_FAR {
                let x = c * self.cheb_far_t[k] - e;
                acc += self.cheb_far_w[k] / (x * x + d * d).sqrt();
            }
            c * c * acc
        } else if d >= 0.5 * c {
            let mut acc = 0.0;
            for k in 0..N_CHEB {
                let x = c * self.cheb_t[k] - e;
                acc += self.cheb_w[k] / (x * x + d * d).sqrt();
            }
            c * c * acc
        } else {
            strip_closed_form(c, d)
        }
    }
}

/// `∫_{−c}^{c} sqrt(c² − x²)/sqrt(x² + d²) dx = 2 sqrt(c² + d²)[K(k) − E(k)]`,
/// `k² = c²/(c² + d²)` (contact-models.md §1.7).
pub fn strip_closed_form(c: f64, d: f64) -> f64 {
    let q = (c * c + d * d).sqrt();
    if q == 0.0 {
        return 0.0;
    }
    let kc = d.abs() / q;
    let (k, e) = elliptic_ke_kc(kc);
    2.0 * q * (k - e)
}

/// `∫_0^w I(c, d) dd` with the log singularity at d = 0 handled analytically.
fn singular_part(c: f64, w: f64) -> f64 {
    if w <= 0.0 || c <= 0.0 {
        return 0.0;
    }
    // 2c ∫_0^w (ln(4c/d) − 1) dd = 2 c w ln(4c/w)
    let analytic = 2.0 * c * w * (4.0 * c / w).ln();
    const GX: [f64; 4] = [
        0.069_431_844_202_973_7,
        0.330_009_478_207_571_9,
        0.669_990_521_792_428_1,
        0.930_568_155_797_026_3,
    ];
    const GW: [f64; 4] = [
        0.173_927_422_568_726_9,
        0.326_072_577_431_273_1,
        0.326_072_577_431_273_1,
        0.173_927_422_568_726_9,
    ];
    let mut reg = 0.0;
    for i in 0..4 {
        let d = GX[i] * w;
        reg += GW[i] * (strip_closed_form(c, d) - 2.0 * c * ((4.0 * c / d).ln() - 1.0));
    }
    analytic + reg * w
}

/// Complete elliptic integrals (K, E) from the complementary modulus k' (AGM).
pub(crate) fn elliptic_ke_kc(kc: f64) -> (f64, f64) {
    let kc = kc.abs();
    if kc == 0.0 {
        return (f64::INFINITY, 1.0);
    }
    let (mut a, mut b) = (1.0f64, kc);
    let mut sum = 0.5 * (1.0 - kc * kc).max(0.0);
    let mut pow = 0.5;
    for _ in 0..40 {
        let cn = 0.5 * (a - b);
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        pow *= 2.0;
        sum += pow * cn * cn;
        a = an;
        b = bn;
        if cn.abs() <= 1e-16 * a {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Hertz semi-axes `(a along x, b along y)` for relative curvatures `A` (x) and `B` (y),
/// 1/m, at approach `delta_m` (contact-models.md §1.3). Private helper of this crate's
/// geometry-level solvers (h1's `hertz` module is the public Hertz API).
pub(crate) fn hertz_axes_from_approach(a_c: f64, b_c: f64, delta: f64) -> (f64, f64) {
    axes_from_ratio(a_c, b_c, delta, hertz_ratio(a_c, b_c))
}

/// [`hertz_axes_from_approach`] with the ratio solution `(k, K, E)` already known.
fn axes_from_ratio(a_c: f64, b_c: f64, delta: f64, (k, kk, ee): (f64, f64, f64)) -> (f64, f64) {
    let a_s = a_c.min(b_c);
    let e2 = 1.0 - k * k;
    let major2 = if e2 < 1e-10 {
        delta / (2.0 * a_s)
    } else {
        delta * (kk - ee) / (kk * e2 * a_s)
    };
    let major = major2.sqrt();
    let minor = k * major;
    if a_c <= b_c {
        (major, minor)
    } else {
        (minor, major)
    }
}

/// Hertz load from approach: `N = (2/3)π a b p0`, `p0 = δ E*/(b_minor K)`; returns
/// `(a, b, N, p0)`.
pub(crate) fn hertz_from_approach(
    a_c: f64,
    b_c: f64,
    delta: f64,
    e_star: f64,
) -> (f64, f64, f64, f64) {
    let ratio = hertz_ratio(a_c, b_c);
    let (ax, by) = axes_from_ratio(a_c, b_c, delta, ratio);
    let kk = ratio.1;
    let minor = ax.min(by);
    let p0 = delta * e_star / (minor * kk);
    (ax, by, 2.0 / 3.0 * PI * ax * by * p0, p0)
}

/// Semi-axis ratio k = minor/major ≤ 1 and K, E at e² = 1 − k². The last curvature pair's
/// solution is kept per thread: a normal solve calls this at the same curvatures on every
/// iteration of its approach search.
fn hertz_ratio(a_c: f64, b_c: f64) -> (f64, f64, f64) {
    thread_local! {
        static LAST: std::cell::Cell<(f64, f64, (f64, f64, f64))> =
            const { std::cell::Cell::new((f64::NAN, f64::NAN, (0.0, 0.0, 0.0))) };
    }
    let (la, lb, r) = LAST.with(|c| c.get());
    if la == a_c && lb == b_c {
        return r;
    }
    let r = hertz_ratio_newton(a_c, b_c).unwrap_or_else(|| hertz_ratio_solve(a_c, b_c));
    LAST.with(|c| c.set((a_c, b_c, r)));
    r
}

/// Table of `u = ln k` of the ellipse-ratio equation against `w = ln(A_l/A_s)` on
/// `[0, HERTZ_TABLE_W_MAX]`, step [`HERTZ_TABLE_STEP`] (built once, by the bracketed solve).
const HERTZ_TABLE_STEP: f64 = 0.01;
const HERTZ_TABLE_W_MAX: f64 = 14.0;
/// Below this curvature ratio K − E and the equation lose digits to cancellation (e² → 0)
/// and Newton's 1e-14 criterion is out of reach: the bracketed solve is used.
const HERTZ_NEWTON_MIN_RATIO: f64 = 1.01;

fn hertz_ratio_table() -> &'static [f64] {
    static TABLE: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = (HERTZ_TABLE_W_MAX / HERTZ_TABLE_STEP).round() as usize + 1;
        (0..n)
            .map(|i| {
                let ratio = (i as f64 * HERTZ_TABLE_STEP).exp();
                hertz_ratio_solve(1.0, ratio).0.ln()
            })
            .collect()
    })
}

/// [`hertz_ratio_solve`] by Newton's method in `u = ln k` from the tabulated root
/// (interpolated to ~1e-5): two or three evaluations of K, E instead of the bracketed
/// solve's ~12. The derivatives of K and E with respect to the complementary modulus k,
/// `dK/dk = (k K − E/k)/e²` and `dE/dk = k (K − E)/e²` (`e² = 1 − k²`; Byrd & Friedman
/// 710.00). `None` outside the table or if Newton does not settle to 1e-14 in `u` within
/// six steps (the caller then uses the bracketed solve).
fn hertz_ratio_newton(a_c: f64, b_c: f64) -> Option<(f64, f64, f64)> {
    let (a_s, a_l) = (a_c.min(b_c), a_c.max(b_c));
    let ratio = a_l / a_s;
    if ratio.is_nan() || ratio < HERTZ_NEWTON_MIN_RATIO {
        return None;
    }
    let w = ratio.ln();
    let table = hertz_ratio_table();
    let t = w / HERTZ_TABLE_STEP;
    let i = t as usize;
    if i + 1 >= table.len() {
        return None;
    }
    let f = t - i as f64;
    let mut u = table[i] * (1.0 - f) + table[i + 1] * f;
    for _ in 0..6 {
        let k = u.exp();
        let (kk, ee) = elliptic_ke_kc(k);
        let e2 = 1.0 - k * k;
        let num = ee / (k * k) - kk;
        let den = kk - ee;
        let g = num / den - ratio;
        let dk = (k * kk - ee / k) / e2;
        let de = k * (kk - ee) / e2;
        let dnum = de / (k * k) - 2.0 * ee / (k * k * k) - dk;
        let dden = dk - de;
        let dg_du = k * (dnum * den - num * dden) / (den * den);
        if !(dg_du.is_finite() && dg_du != 0.0) {
            return None;
        }
        let step = g / dg_du;
        u -= step;
        if step.abs() <= 1e-14 * (1.0 + u.abs()) {
            let k = u.exp();
            let (kk, ee) = elliptic_ke_kc(k);
            return Some((k, kk, ee));
        }
    }
    None
}

/// [`hertz_ratio`] without the cache.
fn hertz_ratio_solve(a_c: f64, b_c: f64) -> (f64, f64, f64) {
    let (a_s, a_l) = (a_c.min(b_c), a_c.max(b_c));
    let ratio = a_l / a_s;
    if ratio < 1.0 + 1e-9 {
        return (1.0, PI / 2.0, PI / 2.0);
    }
    let f = |k: f64| {
        let (kk, ee) = elliptic_ke_kc(k);
        (ee / (k * k) - kk) / (kk - ee) - ratio
    };
    // f falls as k rises; root in u = ln k on [ln 1e-8, ln(1 − 1e-12)] by the Illinois
    // variant of false position (superlinear, bracketed: ~10 evaluations of K, E instead of
    // the 80 of a bisection to the same 1e-15 in u)
    let (mut lo, mut hi) = (1e-8f64.ln(), (1.0f64 - 1e-12).ln());
    let (mut glo, mut ghi) = (f(lo.exp()), f(hi.exp()));
    let u = if glo.is_nan() || glo <= 0.0 {
        lo
    } else if ghi.is_nan() || ghi >= 0.0 {
        hi
    } else {
        let mut side = 0i8;
        let mut u = 0.5 * (lo + hi);
        for _ in 0..200 {
            u = (lo * ghi - hi * glo) / (ghi - glo);
            let gu = f(u.exp());
            if gu == 0.0 {
                break;
            }
            if gu > 0.0 {
                lo = u;
                glo = gu;
                if side == -1 {
                    ghi *= 0.5;
                }
                side = -1;
            } else {
                hi = u;
                ghi = gu;
                if side == 1 {
                    glo *= 0.5;
                }
                side = 1;
            }
            if hi - lo <= 1e-15 * (1.0 + u.abs()) {
                break;
            }
        }
        u
    };
    let k = u.exp();
    let (kk, ee) = elliptic_ke_kc(k);
    (k, kk, ee)
}

/// Solve `F(x) = target` for `x > 0` where `F ≥ 0` grows like `x^{3/2}`: bracketed secant
/// (Illinois) on `F^{2/3}`. Relative tolerance 1e-7 on F.
pub(crate) fn root_on_two_thirds(
    target: f64,
    x_start: f64,
    mut f: impl FnMut(f64) -> f64,
    what: &str,
) -> Result<f64, ContactError> {
    let t = target.powf(2.0 / 3.0);
    let phi = |v: f64| v.max(0.0).powf(2.0 / 3.0) - t;
    let mut xa = x_start;
    let mut fa = f(xa);
    let mut it = 0;
    while fa <= 0.0 {
        xa *= 4.0;
        fa = f(xa);
        it += 1;
        if it > 30 || !xa.is_finite() {
            return Err(ContactError::NoContact(format!(
                "{what}: no contact force at any approach"
            )));
        }
    }
    // second point from the 3/2 power law
    let mut xb = xa * (target / fa).powf(2.0 / 3.0);
    let mut fb = f(xb);
    let (mut pa, mut pb) = (phi(fa), phi(fb));
    // bracket
    let (mut lo, mut plo, mut hi, mut phi_hi) = if pa < pb {
        (xa, pa, xb, pb)
    } else {
        (xb, pb, xa, pa)
    };
    let mut guard = 0;
    while !(plo <= 0.0 && phi_hi >= 0.0) {
        guard += 1;
        if guard > 60 {
            return Err(ContactError::NoConvergence {
                what: what.into(),
                iterations: guard,
                residual: plo.min(phi_hi),
            });
        }
        if plo > 0.0 {
            lo *= 0.5;
            plo = phi(f(lo));
        } else {
            hi *= 2.0;
            phi_hi = phi(f(hi));
        }
    }
    let mut side = 0i32;
    for k in 0..100 {
        let x = if phi_hi != plo {
            hi - phi_hi * (hi - lo) / (phi_hi - plo)
        } else {
            0.5 * (lo + hi)
        };
        let x = if x > lo && x < hi { x } else { 0.5 * (lo + hi) };
        let v = f(x);
        let p = phi(v);
        if (v - target).abs() <= 1e-7 * target || (hi - lo) < 1e-15 {
            // make sure the workspace holds the solution at x
            let _ = k;
            return Ok(x);
        }
        if p < 0.0 {
            lo = x;
            plo = p;
            if side == -1 {
                phi_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = x;
            phi_hi = p;
            if side == 1 {
                plo *= 0.5;
            }
            side = 1;
        }
        xa = xb;
        xb = x;
        pa = pb;
        pb = p;
        fb = v;
    }
    let _ = (xa, pa, fb);
    Err(ContactError::NoConvergence {
        what: what.into(),
        iterations: 100,
        residual: pb,
    })
}

/// A sampled Hertzian gap `h = A x² + B y²` (`gap(s) = B s²`, longitudinal radius
/// `R = 1/(2A)`), from the curvatures `1/R_x = 2A` and `1/R_y = 2B` in 1/m, sampled at `n`
/// points over `±half_width_m`. For tests and examples.
pub fn elliptic_gap(inv_rx_1pm: f64, inv_ry_1pm: f64, half_width_m: f64, n: usize) -> GapSamples {
    let mut g = GapSamples::with_capacity(n);
    for k in 0..n {
        let s = -half_width_m + 2.0 * half_width_m * k as f64 / (n - 1) as f64;
        g.s_m.push(s);
        g.gap_m.push(0.5 * inv_ry_1pm * s * s);
        g.radius_m.push(1.0 / inv_rx_1pm);
        g.axial_m.push(0.0);
        g.radius_slope.push(0.0);
        g.rolling_radius_m.push(1.0 / inv_rx_1pm);
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Illinois root of the ellipse-ratio equation against an 80-step bisection (the
    /// former solver, exact to the last bit of u = ln k) over curvature ratios 1.001–1e4:
    /// k within 1e-13 relative, and the equation's residual within 1e-11 of the ratio.
    /// The Newton path from the table against the bracketed solve, over curvature ratios
    /// 1.01–1e6 (log-spaced, 400 points; below 1.01 the bracketed solve is used): k and E
    /// within 1e-13 relative, K within 1e-11 (both roots are converged to ~1e-15 in ln k;
    /// K's sensitivity to k grows like 1/e² near k = 1).
    #[test]
    fn hertz_ratio_newton_matches_the_bracketed_solve() {
        for i in 0..400 {
            let ratio = (1.01f64.ln() + i as f64 / 399.0 * (1e6f64.ln() - 1.01f64.ln())).exp();
            let (k0, kk0, ee0) = hertz_ratio_solve(1.0, ratio);
            let (k1, kk1, ee1) = hertz_ratio_newton(1.0, ratio)
                .unwrap_or_else(|| panic!("Newton settles at {ratio}"));
            for (a, b, what) in [(k0, k1, "k"), (kk0, kk1, "K"), (ee0, ee1, "E")] {
                assert!(
                    (a - b).abs()
                        <= 1e-13 * a.abs().max(1e-300) * if what == "K" { 1e2 } else { 1.0 },
                    "ratio {ratio}: {what} {a} vs {b}"
                );
            }
            // the curvature order does not matter
            assert_eq!(hertz_ratio_newton(ratio, 1.0).map(|r| r.0), Some(k1));
        }
        assert!(hertz_ratio_newton(1.0, 1.0).is_none());
        assert!(hertz_ratio_newton(1.0, 1.005).is_none());
        assert!(hertz_ratio_newton(1.0, 1e7).is_none());
    }

    #[test]
    fn hertz_ratio_root_matches_bisection() {
        for &ratio in &[1.001, 1.05, 1.5, 2.0, 3.7, 10.0, 42.0, 300.0, 1e4] {
            let f = |k: f64| {
                let (kk, ee) = elliptic_ke_kc(k);
                (ee / (k * k) - kk) / (kk - ee) - ratio
            };
            let (mut lo, mut hi) = (1e-8f64.ln(), (1.0f64 - 1e-12).ln());
            for _ in 0..80 {
                let m = 0.5 * (lo + hi);
                if f(m.exp()) > 0.0 {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            let k_ref = (0.5 * (lo + hi)).exp();
            let (k, _, _) = hertz_ratio(1.0, ratio);
            assert!(
                (k - k_ref).abs() <= 1e-13 * k_ref,
                "ratio {ratio}: {k} vs {k_ref}"
            );
            assert!(
                f(k).abs() <= 1e-11 * ratio,
                "ratio {ratio}: residual {}",
                f(k)
            );
        }
    }

    /// contact-models.md §11.11 (checked there against quadrature to 1e-6).
    #[test]
    fn strip_integral_check_values() {
        for (c, d, v) in [
            (3.0, 0.5, 13.200238),
            (3.0, 2.0, 5.898289),
            (1.0, 5.0, 0.312612),
            (4.0, 0.01, 51.022163),
        ] {
            let got = strip_closed_form(c, d);
            assert!((got - v).abs() < 2e-6, "I({c},{d}) = {got}, expected {v}");
        }
    }

    /// Circle: major = minor = sqrt(R δ).
    #[test]
    fn hertz_circle_axes() {
        let (a, b) = hertz_axes_from_approach(1.0 / (2.0 * 0.46), 1.0 / (2.0 * 0.46), 1e-4);
        let r = (0.46f64 * 1e-4).sqrt();
        assert!((a - r).abs() < 1e-12 && (b - r).abs() < 1e-12);
    }
}
