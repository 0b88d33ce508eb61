//! FaStrip (Sichani, Enblom, Berg, VSD 54 (2016) 748–764): Kalker's strip theory on every
//! lateral strip, with the creepages scaled by Kalker's coefficients so that the linear limit
//! is exact for any a/b, and the slip-zone traction direction taken from a FASTSIM pass.
//!
//! Implemented as CONTACT's "modified FaStrip" (`m_solvpt.f90: modif_fastrip`, M = 5; see
//! contact-models.md §7): with `p0 = 3N/(2πab)` and `C_ij` of the (equivalent) ellipse,
//! `ξ* = −2(1−ν)G C11 ξ/(π² μ p0)`, `η* = −2(1−ν)G C22 η/(π² μ p0)`, `φ* = −3G√(ab) C23 φ/(2πμp0)`;
//! per strip `X = ξ* − φ* y/a`, `D = [η*φ* + √(η*² + (1−φ*²)X²)]/(1−φ*²)`, `d = aD/(1−ν)`
//! (full slip for |φ*| ≥ 1), `(κ, λ) = (X, η* + φ* d/a)/|·|`, `λ' = λ − φ*`; in the adhesion zone
//! `x > −a_y + 2d` the tractions are `(μp0/a)(κS1 − κS2, λS1 − λ'S2)`,
//! `S1 = √(a_y² − x²)`, `S2 = √((a_y−d)² − (x−d)²)`; elsewhere the FASTSIM solution (pressure
//! bound, blended flexibilities) gives the direction of the slip traction `μ p_n`.
//!
//! [`Discretisation::Refined`](crate::patch::Discretisation) (default) uses exact strip extents
//! and centres, local strip coordinates with the lateral spin creepage of the strip centre
//! (`η*_j = η* + φ* m_j/a`, contact-models §7.6), element averages of the strip-theory
//! tractions (analytic integrals), and in the strip-theory slip zone the magnitude `μ p_n` in
//! the FASTSIM direction. [`Discretisation::ContactCompatible`] follows CONTACT: element-counted
//! strip extents and equivalent ellipse, centre sampling, `μ p_n` in the FASTSIM direction
//! outside the strip-theory adhesion zone.
//!
//! Not established (the paper could not be read): whether every detail of CONTACT's variant is
//! in the paper; the d-equation / traction-direction inconsistency for ν ≠ 0 (§7.6) is kept as
//! CONTACT has it. The slip used by the wear laws is the FASTSIM slip of the element where the
//! strip theory predicts slip, zero in the strip-theory adhesion zone.

use crate::fastsim::{check_patch, flexibilities, march};
use crate::kalker::kalker_coefficients;
use crate::params::ContactError;
use crate::patch::{
    semi_ellipse_integral, semi_ellipse_primitive, Discretisation, ElementFields, StripPatch,
    TangentialInput, TangentialOptions, TangentialResult, TractionBound,
};
use std::f64::consts::PI;

/// FaStrip solver holding its element buffers (no allocation after the first call on a patch
/// of a given size).
#[derive(Clone, Debug)]
pub struct Fastrip {
    /// Options; `bound` is ignored (FaStrip's FASTSIM pass uses the pressure).
    pub options: TangentialOptions,
    fields: ElementFields,
}

impl Default for Fastrip {
    fn default() -> Self {
        Fastrip::new(TangentialOptions::default())
    }
}

impl Fastrip {
    /// A solver with the given options.
    pub fn new(options: TangentialOptions) -> Self {
        Fastrip {
            options,
            fields: ElementFields::default(),
        }
    }

    /// The element fields of the last solve.
    pub fn fields(&self) -> &ElementFields {
        &self.fields
    }

    /// Solve the tangential problem on `patch`.
    pub fn solve(
        &mut self,
        patch: &StripPatch,
        input: &TangentialInput,
    ) -> Result<TangentialResult, ContactError> {
        input.validate()?;
        check_patch(patch)?;
        let mut opts = self.options;
        opts.bound = TractionBound::Pressure;
        let f = &mut self.fields;
        f.build(patch, &opts);
        let (flex, kalker_flex) = flexibilities(
            patch.equivalent_a_m,
            patch.equivalent_b_m,
            input,
            patch.normal_force_n,
            opts.blending,
        );
        march(
            f,
            patch,
            flex,
            input,
            opts.discretisation,
            opts.wear_substeps,
        );
        let refined = opts.discretisation == Discretisation::Refined;
        let nu = input.poisson_ratio;
        let mu = input.friction;
        let g = input.shear_modulus_pa;
        let [xi, eta, phi] = input.creepage;
        let n_force = patch.normal_force_n;
        // equivalent ellipse: the patch's (refined) or element-counted (CONTACT)
        let (aa, bb) = if refined {
            (patch.equivalent_a_m, patch.equivalent_b_m)
        } else {
            counted_equivalent_ellipse(f)
        };
        let kalker = if refined {
            kalker_flex
        } else {
            kalker_coefficients(nu, aa / bb)
        };
        let pmax = 1.5 * n_force / (PI * aa * bb);
        let cksi = -2.0 * (1.0 - nu) * g * kalker.c11 * xi / (mu * pmax * PI * PI);
        let ceta0 = -2.0 * (1.0 - nu) * g * kalker.c22 * eta / (mu * pmax * PI * PI);
        let cphi = -3.0 * g * (aa * bb).sqrt() * kalker.c23 * phi / (2.0 * mu * pmax * PI);
        let amp = mu * pmax / aa;
        for j in 0..f.n_rows() {
            let (e0, e1) = (f.row_start[j], f.row_start[j + 1]);
            if e0 == e1 {
                continue;
            }
            let y = f.row_y_m[j];
            let strip = &patch.strips[j];
            let (a_j, m_j) = if refined {
                (strip.half_length_m, strip.x_centre_m)
            } else {
                let xs = f.x_m[e0] - 0.5 * f.dx_m;
                let xe = f.x_m[e1 - 1] + 0.5 * f.dx_m;
                ((0.5 * (xe - xs)).max(1e-13), 0.5 * (xs + xe))
            };
            let ceta = if refined {
                ceta0 + cphi * m_j / aa
            } else {
                ceta0
            };
            let xx = cksi - cphi * y / aa;
            // adhesion-zone shift d (full slip: d = a_j). CONTACT tests only φ* ≈ +1; the
            // refined variant guards both signs, a negative discriminant and D < 0.
            let one_m = 1.0 - cphi * cphi;
            let singular = if refined {
                one_m.abs() < 1e-6
            } else {
                (cphi - 1.0).abs() < 1e-6
            };
            let disc = ceta * ceta + one_m * xx * xx;
            let d_j = if singular || disc < 0.0 || one_m == 0.0 {
                a_j
            } else {
                let dd = (disc.sqrt() + ceta * cphi) / one_m;
                if dd < 0.0 {
                    a_j
                } else {
                    dd * aa / (1.0 - nu)
                }
            };
            let ly = ceta + cphi * d_j / aa;
            let nrm = (xx * xx + ly * ly).max(1e-20).sqrt();
            let r_adh = a_j - d_j;
            let st = StripTheory {
                amp,
                a_j,
                d_j,
                r2: r_adh * r_adh,
                inv_r: if r_adh > 0.0 { 1.0 / r_adh } else { 0.0 },
                kappa: xx / nrm,
                lambda: ly / nrm,
                lambdap: ly / nrm - cphi,
            };
            let xb = -a_j + 2.0 * d_j; // adhesion zone (xb, a_j] in local coordinates
                                       // bound check (CONTACT): a strip whose strip-theory adhesion traction exceeds
                                       // μ p0 anywhere keeps its FASTSIM solution.
            let limit2 = (mu * pmax).powi(2);
            // In the adhesion zone 0 ≤ S2 ≤ S1 ≤ a_j, so |κ(S1 − S2)| ≤ |κ| a_j and
            // λS1 − λ'S2 (linear in S2) lies between λS1 and (λ − λ')S1 = φ* S1: the traction
            // never exceeds amp a_j √(κ² + max(λ², φ*²)). Below μ p0 the strip cannot violate
            // and the element check is skipped (same outcome, no square roots).
            let cap = amp * a_j;
            let never = cap * cap * (st.kappa.powi(2) + st.lambda.powi(2).max(cphi * cphi))
                <= limit2 * (1.0 - 1e-12);
            let violates = !never
                && (e0..e1).any(|e| {
                    let xl = f.x_m[e] - m_j;
                    xl > xb && {
                        let (px, py) = st.point(xl);
                        px * px + py * py > limit2
                    }
                });
            if violates {
                continue;
            }
            // running primitive of S2 at the element boundaries (refined); S1's element
            // integrals are a_j × the element shape × length (from the grid build)
            let mut b_lo = -a_j;
            let mut p2_lo = st.prim2(b_lo);
            for e in e0..e1 {
                let xl = f.x_m[e] - m_j;
                let in_adh = xl > xb;
                // the FASTSIM traction's direction, where the strip theory slips (computed
                // only there: a square root and two divisions per element)
                let (px, py) = (f.px_pa[e], f.py_pa[e]);
                let direction = || {
                    let pa = (px * px + py * py).sqrt();
                    if pa > 0.0 {
                        (px / pa, py / pa)
                    } else {
                        (st.kappa, st.lambda)
                    }
                };
                if refined {
                    let len = f.len_m[e];
                    let lo = b_lo;
                    let hi = if e + 1 == e1 { a_j } else { lo + len };
                    let (mut tx, mut ty) = (0.0, 0.0);
                    if lo >= xb {
                        // wholly in the adhesion zone
                        let p2_hi = st.prim2(hi);
                        let s1 = a_j * f.shape[e] * len;
                        let s2 = p2_hi - p2_lo;
                        p2_lo = p2_hi;
                        tx = st.amp * st.kappa * (s1 - s2);
                        ty = st.amp * (st.lambda * s1 - st.lambdap * s2);
                    } else {
                        if hi > xb {
                            let (ix, iy) = st.integral(xb, hi);
                            tx += ix;
                            ty += iy;
                            p2_lo = st.prim2(hi);
                        }
                        let slip_hi = hi.min(xb);
                        // μ × the pressure integral over the slip part of the element
                        let whole = a_j * f.shape[e] * len;
                        let part = semi_ellipse_integral(a_j, 0.0, lo, slip_hi);
                        let frac = if whole > 0.0 { part / whole } else { 0.0 };
                        let gmag = mu * f.bound_pa[e] * frac * len;
                        let (dxn, dyn_) = direction();
                        tx += gmag * dxn;
                        ty += gmag * dyn_;
                    }
                    b_lo = hi;
                    let inv_len = 1.0 / len;
                    f.px_pa[e] = tx * inv_len;
                    f.py_pa[e] = ty * inv_len;
                } else if in_adh {
                    let (tx, ty) = st.point(xl);
                    f.px_pa[e] = tx;
                    f.py_pa[e] = ty;
                } else if px * px + py * py > 0.0 {
                    // strip-theory slip zone: μ p_n in the FASTSIM direction
                    let gmag = mu * f.bound_pa[e];
                    let (dxn, dyn_) = direction();
                    f.px_pa[e] = gmag * dxn;
                    f.py_pa[e] = gmag * dyn_;
                }
                f.adhesion[e] = in_adh;
                if in_adh {
                    f.sx[e] = 0.0;
                    f.sy[e] = 0.0;
                }
            }
            // the wear samples: no slip in the strip theory's adhesion zone; in its slip zone
            // the traction μ p_n in the FASTSIM direction is the FASTSIM sample's own. A
            // sample (the sub-step [x, x + len]) that straddles the zone's edge xb counts
            // with the part of its length below xb: counted whole or not at all, the wear
            // converged only to first order in the sub-step (2.9 % off at 10 elements on the
            // tread patch, 1.4 % at 20)
            let ss = &mut f.slip_samples;
            if ss.enabled {
                for e in e0..e1 {
                    for smp in ss.of_mut(e) {
                        let lo = smp.x_m - m_j;
                        if lo >= xb {
                            smp.power_density_pa = 0.0;
                            smp.slip_sq = 0.0;
                        } else if lo + smp.len_m > xb {
                            smp.len_m = xb - lo;
                        }
                    }
                }
            }
        }
        // the tractions are the strip theory's now, not the march's
        f.strip_integrals = false;
        let (fx, fy, mz, adh) = f.totals();
        Ok(TangentialResult {
            fx_n: fx,
            fy_n: fy,
            mz_nm: mz,
            adhesion_fraction: adh,
            kalker,
            flexibilities_m_per_pa: flex,
            n_elements: f.len(),
        })
    }
}

/// Strip-theory traction of one strip in its adhesion zone (local coordinates).
struct StripTheory {
    amp: f64,
    a_j: f64,
    d_j: f64,
    /// `(a_j − d_j)²` and `1/(a_j − d_j)` (0 without an adhesion zone): the adhesion
    /// zone's semi-ellipse S2
    r2: f64,
    inv_r: f64,
    kappa: f64,
    lambda: f64,
    lambdap: f64,
}

impl StripTheory {
    /// `(μp0/a)(κS1 − κS2, λS1 − λ'S2)` at local `x`.
    fn point(&self, x: f64) -> (f64, f64) {
        let s1 = (self.a_j * self.a_j - x * x).max(0.0).sqrt();
        let s2 = ((self.a_j - self.d_j).powi(2) - (x - self.d_j).powi(2))
            .max(0.0)
            .sqrt();
        (
            self.amp * self.kappa * (s1 - s2),
            self.amp * (self.lambda * s1 - self.lambdap * s2),
        )
    }

    /// Primitive of S2 at local `x` (zero below the adhesion zone).
    fn prim2(&self, x: f64) -> f64 {
        if self.inv_r <= 0.0 {
            0.0
        } else {
            self.r2 * semi_ellipse_primitive((x - self.d_j) * self.inv_r)
        }
    }

    /// The integral of [`StripTheory::point`] over `[lo, hi]` inside the adhesion zone.
    fn integral(&self, lo: f64, hi: f64) -> (f64, f64) {
        let s1 = semi_ellipse_integral(self.a_j, 0.0, lo, hi);
        let s2 = semi_ellipse_integral(self.a_j - self.d_j, self.d_j, lo, hi);
        (
            self.amp * self.kappa * (s1 - s2),
            self.amp * (self.lambda * s1 - self.lambdap * s2),
        )
    }
}

/// CONTACT's `equiv_ellipse` on the element grid: area `S` = elements × dx dy, length and
/// width in whole elements, `a = √(S/π)√(L/W)`, `b = √(S/π)√(W/L)`.
fn counted_equivalent_ellipse(f: &ElementFields) -> (f64, f64) {
    let n = f.len() as f64;
    let area = n * f.dx_m * f.dy_m;
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut jmin, mut jmax) = (usize::MAX, 0usize);
    for j in 0..f.n_rows() {
        let (e0, e1) = (f.row_start[j], f.row_start[j + 1]);
        if e0 == e1 {
            continue;
        }
        jmin = jmin.min(j);
        jmax = jmax.max(j);
        xmin = xmin.min(f.x_m[e0]);
        xmax = xmax.max(f.x_m[e1 - 1]);
    }
    let len = ((xmax - xmin) / f.dx_m).round().max(0.0) * f.dx_m + f.dx_m;
    let wid = (jmax.saturating_sub(jmin) + 1) as f64 * f.dy_m;
    let r = (area / PI).sqrt();
    (r * (len / wid).sqrt(), r * (wid / len).sqrt())
}
