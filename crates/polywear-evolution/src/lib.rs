//! polywear-evolution: the long-term evolution of a wheel's out-of-roundness (polygonal wear).
//!
//! # Conventions and units
//! - SI units; names carry their unit (`_m`, `_um` = µm, `_km`, `_db`).
//! - A wheel's out-of-roundness is its **radius deviation** `z(s)` (m, positive = larger
//!   radius, a flat is negative) against the arc coordinate `s ∈ [0, C)` along the rolling
//!   circle, `C` the circumference (default 3.927 m). `s` is the contact position the dynamics
//!   uses: wheel rotation angle × rolling radius, modulo C. Angle `θ = 360° · s / C`.
//! - [`WheelPolygon`] holds `z` on a fixed grid `s_i = i·C/N` (default N = 4096) with periodic
//!   cubic-spline interpolation between grid points.
//! - Harmonic order `n` has `n` wavelengths around the wheel (wavelength `C/n`); amplitude
//!   `A_n` is the single-sided Fourier amplitude (`z = Σ A_n cos(2πns/C + φ_n)`), and the
//!   level is the rms of the harmonic in dB re 1 µm: `L_n = 20 log10(A_n/√2 / 1 µm)`
//!   (DESIGN.md §3), floored at [`LEVEL_FLOOR_DB`] = −100 dB.
//! - Wheels are indexed `2·(wheelset − 1) + side` (1l, 1r, 2l, …), see [`wheel_index`].
//!
//! # The loop (seed §2.1, Eqs. 10–11)
//! A [`WearPass`] (the coupled dynamics) runs over the current polygons and fills one
//! [`WearAccumulator`] per wheel with the Eq. 11 per-pass depth mapped onto the circumference;
//! [`run_evolution`] scales it by `k = mileage / simulated distance`, smooths it with the moving
//! average Υ, keeps its mean apart ([`EvolutionState::mean_radius_loss_m`]) and subtracts the
//! zero-mean rest (bounded) from the polygon ([`apply_update`]); an [`EvolutionObserver`]
//! receives each new state, which serialises exactly for resuming.
//!
//! ```
//! use polywear_evolution::*;
//! let c = DEFAULT_CIRCUMFERENCE_M;
//! // the seed's 0.15 m × 0.1 mm rounded flat
//! let wheel = InitialWheel::flat(0.15, 0.1, 0.0)
//!     .build(c, DEFAULT_GRID_POINTS, &mut |_| Err("no files".into()))
//!     .unwrap();
//! assert!((wheel.radius_deviation_m(0.0) + 1e-4).abs() < 1e-12);
//! let sp = spectrum(&wheel, 40).unwrap();
//! let summary = summarize(&wheel, &sp, DEFAULT_DOMINANT_MIN_ORDER);
//! assert!((summary.peak_to_peak_um - 100.0).abs() < 1e-9);
//! // accumulate uniform wear over one revolution: no bin favoured
//! let mut acc = WearAccumulator::for_polygon(&wheel);
//! let ds = c / 2000.0;
//! for k in 0..2000 {
//!     acc.add(k as f64 * ds, ds, 1e-9);
//! }
//! assert!(acc.depth_m().iter().all(|d| (d - 1e-9).abs() < 1e-20));
//! ```
#![warn(missing_docs)]

pub mod coherence;
mod error;
mod evolution;
mod file;
mod initial;
mod polygon;
mod spectrum;
mod spline;
mod update;
mod wear;

pub use coherence::{CoherenceSplit, RevolutionSamples};
pub use error::{EvolutionError, PolygonError, PolygonFileError, WheelBuildError};
pub use evolution::{
    run_evolution, EvolutionObserver, EvolutionState, IterationReport, NoObserver, PassOutcome,
    SpeedClassWear, WearPass,
};
pub use file::{parse_polygon_csv, polygon_csv, polygons_csv, MeasuredPolygon, MIN_FILE_POINTS};
pub use initial::{
    rounded_flat_m, wheel_index, wheel_name, Harmonic, InitialKind, InitialWheel, PerWheelInitial,
    WheelParams, PAPER_FIGURE5_LEVELS_DB,
};
pub use polygon::{
    PolygonData, WheelPolygon, DEFAULT_CIRCUMFERENCE_M, DEFAULT_GRID_POINTS, MAX_GRID_POINTS,
    MIN_GRID_POINTS,
};
pub use spectrum::{
    level_db, measured_spectrum, spectrum, spectrum_csv, summarize, HarmonicAnalyser,
    PolygonSummary, Spectrum, DEFAULT_DOMINANT_MIN_ORDER, LEVEL_FLOOR_DB,
};
pub use update::{
    apply_update, apply_update_paired, moving_average, smoothing_bins, EvolutionParams,
    UpdateReport,
};
pub use wear::WearAccumulator;
