//! Kalker's FASTSIM (simplified theory of rolling contact, VSD 11 (1982) 1–13) on a
//! [`StripPatch`] grid.
//!
//! Surface displacement `u = L p` with three flexibilities (contact-models.md §1.5,
//! CONTACT `simpflex`): `L1 = 8a/(3 C11 G)`, `L2 = 8a/(3 C22 G)`, `L3 = π a √(a/b)/(4 C23 G)`,
//! optionally blended towards one flexibility at large creepage (Vollebregt & Voltr 2023).
//! Every strip is marched from the leading edge (largest x) to the trailing edge; the running
//! displacement takes the rigid slip `w = (ξ − (L1/L3) φ y, η + (L2/L3) φ x)` of each step,
//! the traction `(u_x/L1, u_y/L2)` is clipped to `μ g` (g the traction bound) where it exceeds
//! it (slip), and the slip `s = (u − u_prev + Δ w)/Δ` is kept per element (zero in adhesion).

use crate::kalker::{kalker_coefficients, KalkerCoefficients};
use crate::params::ContactError;
use crate::patch::{
    Discretisation, ElementFields, StripPatch, TangentialInput, TangentialOptions, TangentialResult,
};

/// The flexibilities `[L1, L2, L3]` (m/Pa) of the simplified theory for an ellipse `a`, `b`
/// (CONTACT `simpflex`), blended when `blend` (weight `w = min(1, √((ξ²+η²)/(ξc²+ηc²))/3)`,
/// `ξc = μN/(c²GC11)`, `ηc = μN/(c²GC22)`, towards
/// `L_c = (ξ² + η² + (φ f4/f3)²)/(ξ²/L1 + η²/L2 + (φ f4/f3)²/L3)`, `f3 = 8a/3`, `f4 = πa²/4`).
pub fn flexibilities(
    a_m: f64,
    b_m: f64,
    input: &TangentialInput,
    normal_force_n: f64,
    blend: bool,
) -> ([f64; 3], KalkerCoefficients) {
    let g = input.shear_modulus_pa;
    let k = kalker_coefficients(input.poisson_ratio, a_m / b_m);
    let mut l = [
        8.0 * a_m / (3.0 * k.c11 * g),
        8.0 * a_m / (3.0 * k.c22 * g),
        std::f64::consts::PI * a_m * (a_m / b_m).sqrt() / (4.0 * k.c23 * g),
    ];
    let [xi, eta, phi] = input.creepage;
    if blend {
        let c2 = a_m * b_m;
        let ch_xi = input.friction * normal_force_n / (c2 * g * k.c11);
        let ch_eta = input.friction * normal_force_n / (c2 * g * k.c22);
        let f43 = (std::f64::consts::PI * a_m * a_m / 4.0) / (8.0 * a_m / 3.0);
        let ps = (phi * f43).powi(2);
        let den = xi * xi / l[0] + eta * eta / l[1] + ps / l[2];
        if den > 0.0 {
            let l_c = (xi * xi + eta * eta + ps) / den;
            let f_crp = ((xi * xi + eta * eta) / (ch_xi * ch_xi + ch_eta * ch_eta))
                .sqrt()
                .max(1e-10);
            let w = (f_crp / 3.0).clamp(0.0, 1.0);
            for li in &mut l {
                *li = (1.0 - w) * *li + w * l_c;
            }
        }
    }
    (l, k)
}

/// The FASTSIM march over `fields` (tractions, slips, adhesion flags written in place).
/// With `wear_substeps > 0` every step that ends in slip (or above the analytic bound), the
/// step after it and the last stretch from the trailing element to the strip's trailing edge
/// are marched again on a sub-grid of that many steps with the analytic bound, the slipping
/// sub-steps stored in `fields.slip_samples` for the wear laws (the element values, and so
/// the forces, are those of the element march).
pub(crate) fn march(
    fields: &mut ElementFields,
    patch: &StripPatch,
    flex: [f64; 3],
    input: &TangentialInput,
    discretisation: Discretisation,
    wear_substeps: usize,
) {
    let [l1, l2, l3] = flex;
    let [xi, eta, phi] = input.creepage;
    let mu = input.friction;
    let dx = fields.dx_m;
    let refined = discretisation == Discretisation::Refined;
    let (inv_l1, inv_l2) = (1.0 / l1, 1.0 / l2);
    let (k1, k2) = (l1 / l3 * phi, l2 / l3 * phi);
    let n_total = fields.x_m.len();
    let ElementFields {
        row_start,
        row_y_m,
        x_m,
        bound_pa,
        px_pa,
        py_pa,
        sx,
        sy,
        adhesion,
        slip_samples,
        profile,
        strip_force,
        ..
    } = fields;
    slip_samples.reset(n_total, wear_substeps > 0);
    strip_force.clear();
    strip_force.resize(row_y_m.len(), [0.0; 5]);
    let sub = SubMarch {
        n: wear_substeps,
        inv_dx_n: wear_substeps as f64 / dx,
        l: [l1, l2],
        inv_l: [inv_l1, inv_l2],
        mu,
        eta,
        phi,
        k2,
        refined,
        profile: *profile,
        parabolic: profile.parabolic,
    };
    for j in 0..row_y_m.len() {
        let y = row_y_m[j];
        let (e0, e1) = (row_start[j], row_start[j + 1]);
        if e0 == e1 {
            continue;
        }
        let n = e1 - e0;
        let xr = &x_m[e0..e1];
        let br = &bound_pa[e0..e1];
        let pxr = &mut px_pa[e0..e1];
        let pyr = &mut py_pa[e0..e1];
        let sxr = &mut sx[e0..e1];
        let syr = &mut sy[e0..e1];
        let ar = &mut adhesion[e0..e1];
        assert!(br.len() == n && pxr.len() == n && pyr.len() == n && sxr.len() == n);
        assert!(syr.len() == n && ar.len() == n);
        let strip = &patch.strips[j];
        let sst = sub.strip(strip);
        let x_lead = strip.x_centre_m + strip.half_length_m;
        let wx = xi - k1 * y;
        let (mut ux, mut uy) = (0.0_f64, 0.0_f64);
        let mut x_prev = x_lead;
        let mut prev_slip = false;
        // the sub-grid's own displacement at the end of the last sub-marched step: a run of
        // refined steps continues from it (the element march's state in the slip zone is
        // clipped to the element-average bound, not the bound at the step's start)
        let mut fine: Option<(f64, f64)> = None;
        // the strip's traction integrals ∫px, ∫py, ∫x·py, and for Eq. 12's wear number
        // ∫|px| and ∫|py (η + φx)| dx: trapezoids between the march's points (exact for the
        // linear traction of adhesion), the sub-grid's where it ran
        let mut force = [0.0_f64; 5];
        let (mut tpx, mut tpy, mut tx_prev) = (0.0_f64, 0.0_f64, x_lead);
        for i in (0..n).rev() {
            let x = xr[i];
            let (step, xs) = if refined {
                let st = (x_prev - x).max(0.0);
                (st, x + 0.5 * st)
            } else {
                (dx, x + dx / 6.0)
            };
            x_prev = x;
            let wy = eta + k2 * xs;
            let (uvx, uvy) = (ux, uy);
            ux = uvx - step * wx;
            uy = uvy - step * wy;
            let mut px = ux * inv_l1;
            let mut py = uy * inv_l2;
            let g = mu * br[i];
            let p2 = px * px + py * py;
            let slips = clip_to_bound(&mut px, &mut py, &mut ux, &mut uy, p2, g, [l1, l2]);
            if slips {
                let inv_st = if step > 0.0 { 1.0 / step } else { 1.0 / dx };
                sxr[i] = (ux - uvx + step * wx) * inv_st;
                syr[i] = (uy - uvy + step * wy) * inv_st;
                ar[i] = false;
            } else {
                sxr[i] = 0.0;
                syr[i] = 0.0;
                ar[i] = true;
            }
            pxr[i] = px;
            pyr[i] = py;
            // a step whose end state adheres under the element-average bound but exceeds the
            // analytic bound at x slips in the continuum too. Only the end elements of a strip
            // can: an interior element is centred on x, and the average of a concave bound
            // over it is below its centre value.
            let end_element = i == 0 || i + 1 == n;
            let over_point_bound = sub.n > 0 && !slips && end_element && {
                let gp = mu * sst.bound(x, sub.parabolic).0;
                p2 > gp * gp
            };
            fine = if sub.n > 0 && (slips || prev_slip || over_point_bound) {
                let u0 = fine.unwrap_or((uvx, uvy));
                Some(sub.run(
                    slip_samples,
                    e0 + i,
                    &sst,
                    u0,
                    (x + step, x),
                    wx,
                    false,
                    &mut force,
                ))
            } else {
                None
            };
            let (cx, cy) = match fine {
                Some((fx, fy)) => (fx * inv_l1, fy * inv_l2),
                None => {
                    let hh = (tx_prev - x).max(0.0);
                    add_trapezoid(&mut force, (tx_prev, tpx, tpy), (x, px, py), hh, eta, phi);
                    (px, py)
                }
            };
            (tpx, tpy, tx_prev) = (cx, cy, x);
            prev_slip = slips || over_point_bound;
        }
        // the stretch from the trailing element to the trailing edge, where the bound falls
        // to zero and the stored displacement is released by slip
        let x_trail = strip.x_centre_m - strip.half_length_m;
        if sub.n > 0 && xr[0] > x_trail {
            let u0 = fine.unwrap_or((ux, uy));
            // under the pressure bound (√ at the edge) the sub-steps are graded toward it
            let graded = !sub.parabolic;
            sub.run(
                slip_samples,
                e0,
                &sst,
                u0,
                (xr[0], x_trail),
                wx,
                graded,
                &mut force,
            );
        } else if xr[0] > x_trail {
            // the traction falls to zero at the trailing edge
            let hh = xr[0] - x_trail;
            add_trapezoid(
                &mut force,
                (xr[0], tpx, tpy),
                (x_trail, 0.0, 0.0),
                hh,
                eta,
                phi,
            );
        }
        strip_force[j] = force;
    }
}

/// Coulomb's bound on one step's traction: where `|p|² = p2` exceeds `g²` the traction is
/// scaled to `|p| = g` and the displacement `u = L p` follows it; returns whether it slips.
#[inline(always)]
fn clip_to_bound(
    px: &mut f64,
    py: &mut f64,
    ux: &mut f64,
    uy: &mut f64,
    p2: f64,
    g: f64,
    [l1, l2]: [f64; 2],
) -> bool {
    if p2 > g * g {
        let f = g / p2.sqrt();
        *px *= f;
        *py *= f;
        *ux = l1 * *px;
        *uy = l2 * *py;
        true
    } else {
        false
    }
}

/// The sub-grid march of one stretch of a strip (see [`march`]).
struct SubMarch {
    n: usize,
    /// `n` over the element grid step, 1/m: a stretch shorter than an element gets
    /// proportionally fewer steps.
    inv_dx_n: f64,
    l: [f64; 2],
    inv_l: [f64; 2],
    mu: f64,
    eta: f64,
    phi: f64,
    k2: f64,
    refined: bool,
    /// The bound of the grid build (its normalisation factors and shape).
    profile: crate::patch::BoundProfile,
    parabolic: bool,
}

impl SubMarch {
    /// The per-strip constants of [`SubMarch::run`].
    fn strip(&self, strip: &crate::patch::Strip) -> SubStrip {
        let pr = &self.profile;
        let c = strip.half_length_m;
        let peak = strip.peak_pressure_pa;
        SubStrip {
            x_centre_m: strip.x_centre_m,
            half_length_m: c,
            inv_c: if c > 0.0 { 1.0 / c } else { 0.0 },
            // bound/μ = kb w (parabolic) or kb √w (pressure), w = 1 − u²
            kb: if pr.parabolic {
                pr.bound_factor * 4.0 / 3.0 * peak * peak / pr.p0_eq_pa
            } else {
                pr.bound_factor * peak
            },
            kp: pr.pressure_factor * peak,
        }
    }

    /// March from `x_hi` (displacement `u0`) down to `x_lo` in equal steps (`n` per element
    /// length), pushing the slipping sub-steps as samples of element `e` (appended to its
    /// range, which must be the last one written); returns the displacement at `x_lo`.
    ///
    /// `graded`: `n` steps whatever the length, at `x = x_hi − (x_hi − x_lo)(1 − (1 − k/n)²)`,
    /// shrinking toward `x_lo` (the trailing edge). Under the pressure bound `μ p ∝ √(x − x_lo)`
    /// there, so the slip zone of a near-linear traction is `O(creepage²)` thin; in the
    /// variable `t = 1 − √((x − x_lo)/span)` the bound is linear and equal steps in `t`
    /// restore the second order of the uniform sub-grid under the parabolic bound.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn run(
        &self,
        out: &mut crate::patch::SlipSamples,
        e: usize,
        st: &SubStrip,
        u0: (f64, f64),
        (x_hi, x_lo): (f64, f64),
        wx: f64,
        graded: bool,
        force: &mut [f64; 5],
    ) -> (f64, f64) {
        // within the strip: a strip shorter than one element has its element centre outside
        let c = st.half_length_m;
        let x_hi = x_hi.min(st.x_centre_m + c);
        let x_lo = x_lo.max(st.x_centre_m - c);
        let span = x_hi - x_lo;
        if !(span > 0.0 && c > 0.0) {
            return u0;
        }
        // a whole element (span = dx) has exactly `n` sub-steps: span·n/dx is an integer in
        // exact arithmetic there, and a bare ceil() let its round-off choose n or n + 1 (the
        // forces then moved by up to 3e-3 of a strip's between two solves of the same patch,
        // one from a fresh grid build and one rescaled from the cached build)
        let n = if graded {
            self.n.max(2)
        } else {
            ((span * self.inv_dx_n - 1e-9).ceil() as usize).clamp(2, self.n.max(2))
        };
        let (h_u, inv_h_u) = (span / n as f64, n as f64 / span);
        let [l1, l2] = self.l;
        let [il1, il2] = self.inv_l;
        let (mut ux, mut uy) = u0;
        let start = out.samples.len() as u32;
        let parabolic = self.parabolic;
        let mu = self.mu;
        let mut x_prev = x_hi;
        for k in 1..=n {
            let (x, h, inv_h) = if graded {
                let t = 1.0 - k as f64 / n as f64;
                let x = if k == n { x_lo } else { x_lo + span * t * t };
                let h = x_prev - x;
                (x, h, 1.0 / h)
            } else {
                (x_hi - k as f64 * h_u, h_u, inv_h_u)
            };
            x_prev = x;
            let xs_off = if self.refined { 0.5 * h } else { h / 6.0 };
            let hwx = h * wx;
            let wy = self.eta + self.k2 * (x + xs_off);
            let (bx, by) = (ux, uy);
            let hwy = h * wy;
            ux -= hwx;
            uy -= hwy;
            let (mut px, mut py) = (ux * il1, uy * il2);
            let (bound, w) = st.bound(x, parabolic);
            let g = mu * bound;
            let p2 = px * px + py * py;
            let slips = clip_to_bound(&mut px, &mut py, &mut ux, &mut uy, p2, g, [l1, l2]);
            // the traction integral over the sub-step
            let (tbx, tby) = (bx * il1, by * il2);
            add_trapezoid(force, (x + h, tbx, tby), (x, px, py), h, self.eta, self.phi);
            if slips {
                let sx = (ux - bx + hwx) * inv_h;
                let sy = (uy - by + hwy) * inv_h;
                // the slip is the sub-step's central difference: pair it with the traction at
                // the middle of the sub-step (second order)
                let (tx, ty) = (0.5 * (px + bx * il1), 0.5 * (py + by * il2));
                out.samples.push(crate::patch::SlipSample {
                    x_m: x,
                    len_m: h,
                    power_density_pa: (tx * sx + ty * sy).abs(),
                    pressure_sq_pa2: st.kp * st.kp * w,
                    slip_sq: sx * sx + sy * sy,
                });
            }
        }
        let end = out.samples.len() as u32;
        let r = &mut out.range[e];
        if r.0 == r.1 {
            *r = (start, end);
        } else {
            debug_assert_eq!(r.1, start, "sub-samples of an element must be contiguous");
            r.1 = end;
        }
        (ux, uy)
    }
}

/// Per-strip constants of the sub-grid march.
struct SubStrip {
    x_centre_m: f64,
    half_length_m: f64,
    inv_c: f64,
    kb: f64,
    kp: f64,
}

impl SubStrip {
    /// The analytic bound/μ at `x` (Pa) and `w = 1 − u²`, `u = (x − x_c)/c`: `kb w`
    /// (parabolic) or `kb √w` (pressure), as the grid build scaled them.
    #[inline(always)]
    fn bound(&self, x_m: f64, parabolic: bool) -> (f64, f64) {
        let u = (x_m - self.x_centre_m) * self.inv_c;
        let w = (1.0 - u * u).max(0.0);
        (
            if parabolic {
                self.kb * w
            } else {
                self.kb * w.sqrt()
            },
            w,
        )
    }
}

/// Adds the trapezoid over `[b.0, a.0]` (length `h`) of the strip integrals `∫px, ∫py,
/// ∫x·py, ∫|px|, ∫|py (η + φx)|` to `force`, from the tractions `(x, px, py)` at its ends.
#[inline(always)]
fn add_trapezoid(
    force: &mut [f64; 5],
    a: (f64, f64, f64),
    b: (f64, f64, f64),
    h: f64,
    eta: f64,
    phi: f64,
) {
    let ((xa, pxa, pya), (xb, pxb, pyb)) = (a, b);
    force[0] += 0.5 * (pxa + pxb) * h;
    force[1] += 0.5 * (pya + pyb) * h;
    force[2] += 0.5 * (xa * pya + xb * pyb) * h;
    force[3] += 0.5 * (pxa.abs() + pxb.abs()) * h;
    force[4] += 0.5 * ((pya * (eta + phi * xa)).abs() + (pyb * (eta + phi * xb)).abs()) * h;
}

/// FASTSIM solver holding its element buffers (reused between calls: after the first call on
/// a patch of a given size it does not allocate).
#[derive(Clone, Debug, Default)]
pub struct Fastsim {
    /// Options (grid, bound, blending, discretisation).
    pub options: TangentialOptions,
    fields: ElementFields,
}

impl Fastsim {
    /// A solver with the given options.
    pub fn new(options: TangentialOptions) -> Self {
        Fastsim {
            options,
            fields: ElementFields::default(),
        }
    }

    /// Solve the tangential problem on `patch`. Flexibilities and Kalker coefficients are
    /// those of the patch's equivalent ellipse.
    pub fn solve(
        &mut self,
        patch: &StripPatch,
        input: &TangentialInput,
    ) -> Result<TangentialResult, ContactError> {
        input.validate()?;
        check_patch(patch)?;
        self.fields.build(patch, &self.options);
        let (flex, kalker) = flexibilities(
            patch.equivalent_a_m,
            patch.equivalent_b_m,
            input,
            patch.normal_force_n,
            self.options.blending,
        );
        march(
            &mut self.fields,
            patch,
            flex,
            input,
            self.options.discretisation,
            self.options.wear_substeps,
        );
        // the refined discretisation integrates the traction along each strip by trapezoids
        // between the march's points and over the slip zone's sub-grid; CONTACT's sums the
        // element values, as CONTACT does
        self.fields.strip_integrals = self.options.discretisation == Discretisation::Refined;
        let (fx, fy, mz, adh) = if self.fields.strip_integrals {
            let (fx, fy, mz) = self.fields.strip_totals();
            (fx, fy, mz, self.fields.adhesion_fraction())
        } else {
            self.fields.totals()
        };
        Ok(TangentialResult {
            fx_n: fx,
            fy_n: fy,
            mz_nm: mz,
            adhesion_fraction: adh,
            kalker,
            flexibilities_m_per_pa: flex,
            n_elements: self.fields.len(),
        })
    }

    /// The element fields of the last solve (traction, slip, pressure) for the wear laws.
    pub fn fields(&self) -> &ElementFields {
        &self.fields
    }
}

/// Reject a patch that cannot be solved (no strips, non-finite or non-positive sizes).
pub(crate) fn check_patch(patch: &StripPatch) -> Result<(), ContactError> {
    use polywear_common::check_positive;
    check_positive("equivalent_a_m", patch.equivalent_a_m)?;
    check_positive("equivalent_b_m", patch.equivalent_b_m)?;
    check_positive("strip_width_m", patch.strip_width_m)?;
    check_positive("normal_force_n", patch.normal_force_n)?;
    if patch.strips.is_empty() {
        return Err(ContactError::NoContact("the patch has no strips".into()));
    }
    Ok(())
}
