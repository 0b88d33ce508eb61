//! polywear-contact: a wheel/rail contact library — Hertz and Kik-Piotrowski normal contact,
//! Kalker's linear theory, FASTSIM and FaStrip tangential contact, USFD and Archard wear.
//!
//! # Conventions and units
//! * SI units throughout (m, N, Pa, rad); spin creepage in 1/m.
//! * Contact frame: `x` rolling direction (material enters at the leading edge, the largest
//!   `x` of a strip), `y` lateral in the tangent plane, `z` the normal into the wheel (body 1).
//! * Creepages `(ξ, η, φ)` are the rigid slip of the wheel relative to the rail divided by the
//!   rolling speed; rigid slip at `(x, y)`: `(ξ − φy, η + φx)`.
//! * Tractions and forces are those the rail exerts on the wheel (Kalker's signs): for small
//!   creepage `Fx = −G ab C11 ξ`, `Fy = −G ab (C22 η + √(ab) C23 φ)`, `Mz = G (ab)^{3/2} C23 η −
//!   G (ab)² C33 φ`, moment about the contact reference point (x = y = 0 of the patch).
//! * Materials: `G = 2/(1/G1 + 1/G2)`, `ν = G(ν1/G1 + ν2/G2)/2`, `1/E* = Σ(1−ν_i)/(2G_i)`
//!   ([`hertz::CombinedMaterial`]).
//! * Only rolling in `+x` is handled; for rolling in `−x` mirror the problem
//!   (`x → −x`, `(ξ, η, φ) → (−ξ, η, −φ)`, then `Fx → −Fx`, `Mz → −Mz`).
//!
//! # Modules
//! * [`hertz`]: exact Hertz (AGM elliptic integrals), `K_H` of `N = K_H δ^1.5`, materials.
//! * [`kalker`]: C11, C22, C23, C33 interpolated as CONTACT does; linear-theory forces.
//! * [`patch`]: [`patch::StripPatch`] (the patch every normal model produces), the tangential
//!   input/options/result types and the element fields kept for the wear laws, with the
//!   slip zone's sub-grid samples ([`patch::SlipSamples`]) that make the wear independent of
//!   the element grid.
//! * [`fastsim`], [`fastrip`]: FASTSIM and (modified) FaStrip solvers holding their buffers.
//! * [`wear`]: USFD and Archard (Jendel map) laws, Eq. 11 depth per pass, Eq. 12 wear number.
//! * `profile`, `geometry`, `kp`, `wheel_rail`: profiles, contact geometry, Kik-Piotrowski.
//!
//! # Per-time-step use (no allocation after the first call)
//! ```
//! use polywear_contact::hertz::{CombinedMaterial, HertzPatch, curvatures_from_radii};
//! use polywear_contact::patch::{StripPatch, TangentialInput};
//! use polywear_contact::fastsim::Fastsim;
//! use polywear_contact::wear::{patch_wear, WearLaw, STEEL_DENSITY_KG_M3};
//!
//! let mat = CombinedMaterial::identical(2.06e11, 0.28).unwrap();
//! let (a_c, b_c) = curvatures_from_radii(0.625, f64::INFINITY, 0.3);
//! let hz = HertzPatch::from_curvatures(a_c, b_c, 1.2e5, mat.contact_modulus_pa).unwrap();
//! let mut patch = StripPatch::default();          // owned by the caller, reused
//! patch.set_hertz(hz.a_m, hz.b_m, hz.normal_force_n, 20);
//! let mut solver = Fastsim::default();            // holds its buffers
//! let input = TangentialInput {
//!     creepage: [1e-4, 0.0, 0.0],
//!     friction: 0.3,
//!     shear_modulus_pa: mat.shear_modulus_pa,
//!     poisson_ratio: mat.poisson_ratio,
//! };
//! let r = solver.solve(&patch, &input).unwrap();
//! assert!(r.fx_n < 0.0 && r.fx_n.abs() < 0.3 * 1.2e5);
//! let w = patch_wear(solver.fields(), input.creepage, &WearLaw::default(), STEEL_DENSITY_KG_M3, None);
//! assert!(w.depth_per_pass_m >= 0.0);
//! ```
#![warn(missing_docs)]

pub mod fastrip;
pub mod fastsim;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod kp;
pub mod params;
pub mod patch;
pub mod profile;
pub mod wear;
pub mod wheel_rail;

/// The tangential solvers and their shared input/output types in one place.
pub mod tangential {
    pub use crate::fastrip::Fastrip;
    pub use crate::fastsim::{flexibilities, Fastsim};
    pub use crate::patch::{
        Discretisation, ElementFields, TangentialInput, TangentialOptions, TangentialResult,
        TractionBound,
    };
}
