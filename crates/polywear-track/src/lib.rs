//! polywear-track: railway track models for vehicle-track coupled dynamics.
//!
//! # Conventions and units (read first)
//! - SI units throughout (m, s, kg, N, rad); field names carry unit suffixes.
//! - Track frame: `x` along the track in the direction of travel, `y` lateral to the LEFT,
//!   `z` UP. [`polywear_common::Side::Left`] is the rail at `+y`. Roll is about `+x`
//!   (right-handed: a positive roll moves `+y` points up).
//! - Displacements and velocities are measured from the static equilibrium of the
//!   unloaded track under its own weight; gravity acting on the vehicle enters only
//!   through the [`RailLoad`]s the caller applies.
//! - A [`RailLoad`] is the force the WHEEL exerts ON THE RAIL, in the track frame: a
//!   wheel pressing down on the rail gives `force_n[2] < 0`, and the rail deflects down
//!   (negative `z`). `moment_x_nm` is the moment about the rail's torsion axis (the
//!   reference point of [`RailPoint`]), so the caller adds the lever arm of a contact point
//!   above that axis.
//! - State vectors are owned by the caller: `disp` and `vel` (length [`TrackModel::n_dof`])
//!   are stepped by any explicit integrator, `accelerations` writes `acc`. Nothing is
//!   allocated per call.
//! - Modal track: rail coordinates are the amplitudes of mass-normalised modes
//!   `φ_k(x) = √(2/(μL)) sin(kπx/L)` (μ the mass or inertia per metre of that motion),
//!   so their modal mass is 1 (seed Eq. 2, Zhai's Ritz method). The beam spans `0 ..= L`
//!   with sleepers at `x = i·s`, `i = 1 ..= S−1` (the sleepers on the pinned ends are
//!   attached to points that never move, so they are left out: exactly the same rail
//!   response). See [`modal::ModalTrack::layout`] for the state layout.
//! - Irregularities: [`irregularity::Irregularity::at`] gives the rail-top vertical
//!   deviation (up positive) and the lateral deviation (`+y`) of one rail.
//!
//! # Contents
//! - [`TrackParams`] (scenario section `[track]`), with [`TrackParams::benchmark_vertical`]
//!   (issue 8) and [`TrackParams::track_length_m`] (beam length for a pass).
//! - [`TrackModel`], implemented by [`modal::ModalTrack`] (Model-II/III, Zhai's model with
//!   the sleeper forces projected by a DST, [`dst`]) and [`lumped::LumpedTrack`] (Model-I).
//! - [`irregularity::Irregularity`]: FRA classes 1–6, a measured file, or smooth.
//! - [`winkler`]: closed forms (Winkler beam, pinned-pinned, the support chain), and
//!   [`track_frequencies`] / [`p2_resonance_hz`] for `polywear modes`.
//!
//! # Coupling to an explicit integrator
//! With Zhai's two-step method, advance every displacement and velocity (vehicle and
//! track) to step n+1 first, evaluate the wheel/rail forces from those, then call
//! [`TrackModel::accelerations`] with them. Using the track state of step n for the
//! contact force (a staggered coupling) is unstable with a stiff contact spring
//! (the `p2_resonance_rayleigh_vs_time_domain` test blew up that way).
//!
//! # Example
//! ```
//! use polywear_common::Side;
//! use polywear_track::{modal::ModalTrack, RailLoad, TrackModel, TrackParams};
//!
//! let params = TrackParams::benchmark_vertical();
//! let length = params.track_length_m(0.0, 30.0).unwrap(); // 71.4 m from the preset
//! let mut track = ModalTrack::new(&params, length).unwrap();
//! let n = track.n_dof();
//! let (mut disp, mut vel, mut acc) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
//! let wheel = [RailLoad::vertical(0, Side::Left, 15.0, -122.6e3)];
//! // static equilibrium under the wheel load
//! track.initial_state(&wheel, &mut disp, &mut vel).unwrap();
//! let p = track.rail_point(&disp, &vel, 0, Side::Left, 15.0);
//! assert!(p.z_m < -1.0e-3 && p.z_m > -2.0e-3); // about 1.5 mm down
//! // in equilibrium the accelerations vanish
//! track.accelerations(&disp, &vel, &wheel, &mut acc);
//! assert!(acc.iter().all(|a| a.abs() < 1e-3));
//! assert!(track.check_time_step(1e-4).is_ok());
//! ```
#![warn(missing_docs)]

pub mod dst;
pub mod irregularity;
pub mod lumped;
pub mod modal;
pub mod params;
pub mod statics;
pub mod window;
pub mod winkler;

pub use params::{Projection, RailProperties, RailSection, TrackParams};

use polywear_common::{ParamError, Side};

/// Largest ω_max·Δt accepted by [`TrackModel::check_time_step`]: Zhai's explicit method
/// (ψ = φ = 0.5) is stable up to 2.0 undamped and 1.92 at 2 % damping (parameters.md §11);
/// 1.8 leaves a 10 % margin.
pub const MAX_OMEGA_DT: f64 = 1.8;

/// A force (and moment) that a wheel exerts on a rail at a moving point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailLoad {
    /// Index of the wheel contact (used by the lumped track to select its rail body;
    /// ignored by the modal track).
    pub wheel: usize,
    /// The rail that is loaded (a one-rail track takes every load on its rail).
    pub side: Side,
    /// Position along the track, m (inside the beam `0 < x < L` for the modal track).
    pub x_m: f64,
    /// Force on the rail in the track frame `[x, y, z]`, N (a wheel pressing down: z < 0).
    pub force_n: [f64; 3],
    /// Moment on the rail about its torsion axis (about `+x`), N m.
    pub moment_x_nm: f64,
}

impl RailLoad {
    /// A purely vertical load `force_z_n` (negative = downwards on the rail).
    pub fn vertical(wheel: usize, side: Side, x_m: f64, force_z_n: f64) -> Self {
        RailLoad {
            wheel,
            side,
            x_m,
            force_n: [0.0, 0.0, force_z_n],
            moment_x_nm: 0.0,
        }
    }
}

/// Rail motion at one point (the rail's torsion axis), in the track frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RailPoint {
    /// Longitudinal displacement, m.
    pub x_m: f64,
    /// Lateral displacement (+y = left), m.
    pub y_m: f64,
    /// Vertical displacement (+z = up), m.
    pub z_m: f64,
    /// Roll (torsion) about +x, rad.
    pub roll_rad: f64,
    /// Longitudinal velocity, m/s.
    pub vx_m_s: f64,
    /// Lateral velocity, m/s.
    pub vy_m_s: f64,
    /// Vertical velocity, m/s.
    pub vz_m_s: f64,
    /// Roll rate, rad/s.
    pub roll_rate_rad_s: f64,
    /// Vertical slope ∂z/∂x (dimensionless).
    pub slope_z: f64,
    /// Lateral slope ∂y/∂x (dimensionless).
    pub slope_y: f64,
}

/// Characteristic frequencies of a track (for `polywear modes`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TrackFrequencies {
    /// Euler-beam pinned-pinned frequency `(π/(2 s²)) √(EI/m)`, Hz (parameters.md §9).
    pub pinned_pinned_hz: f64,
    /// Pinned-pinned frequency of the model (the modal track's mode k = S, whose nodes are
    /// on the sleepers), Hz; `None` for the lumped track or when that mode is beyond the
    /// cut-off.
    pub pinned_pinned_model_hz: Option<f64>,
    /// Rail on the pads with the sleepers held: `(1/2π) √(k_pad/(m s))`, Hz.
    pub rail_on_pad_hz: f64,
    /// Full-track resonance: the lowest natural frequency of one bay of the track as a
    /// chain rail (m·s) – pad – sleeper seat – ballast – block – subgrade (the wavenumber-0
    /// cut-on of the periodic track), Hz.
    pub full_track_hz: f64,
    /// Second natural frequency of that chain (sleeper between pad and ballast), Hz.
    pub sleeper_hz: f64,
    /// Third natural frequency of that chain (rail on pad on a flexible sleeper), Hz.
    pub rail_chain_hz: f64,
    /// Highest natural frequency of the model (estimate used by `check_time_step`), Hz.
    pub highest_hz: f64,
}

/// Characteristic frequencies of the modal track described by `params` (built on a
/// 60-span beam, long enough for these local quantities): what `polywear modes` reports.
pub fn track_frequencies(params: &TrackParams) -> Result<TrackFrequencies, TrackError> {
    Ok(
        modal::ModalTrack::new(params, 60.0 * params.sleeper_spacing_m)?
            .characteristic_frequencies(),
    )
}

/// P2 resonance (Hz) of an unsprung mass `unsprung_mass_kg` per wheel on the modal track of
/// `params` (both wheels of a wheelset over a sleeper, or the one rail):
/// [`modal::ModalTrack::p2_resonance_hz`] on a 60-span beam (Rayleigh: model static
/// stiffness and the kinetic-energy mass of the static shape).
pub fn p2_resonance_hz(params: &TrackParams, unsprung_mass_kg: f64) -> Result<f64, TrackError> {
    polywear_common::check_positive("unsprung_mass_kg", unsprung_mass_kg)?;
    let mut t = modal::ModalTrack::new(params, 60.0 * params.sleeper_spacing_m)?;
    let sides: &[Side] = if params.n_rails == 2 {
        &Side::BOTH
    } else {
        &[Side::Left]
    };
    t.p2_resonance_hz(unsprung_mass_kg, 30.0 * params.sleeper_spacing_m, sides)
}

/// Errors of the track crate.
#[derive(Debug, thiserror::Error)]
pub enum TrackError {
    /// A parameter out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A file could not be read or parsed.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What went wrong (with the line where there is one).
        message: String,
    },
    /// The static solution did not converge.
    #[error(
        "static equilibrium did not converge after {iterations} iterations (residual {residual:e})"
    )]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
    },
}

/// A track model stepped by an external explicit integrator (`Send`: a run may step two
/// systems on two threads).
///
/// The caller owns `disp`, `vel` and `acc` (length [`TrackModel::n_dof`]).
pub trait TrackModel: Send {
    /// Number of degrees of freedom (length of the state vectors).
    fn n_dof(&self) -> usize;

    /// Fill `disp` with the static equilibrium under the constant `loads` (zeros if there
    /// are none) and `vel` with zeros. Allocates (it is called once per pass).
    fn initial_state(
        &mut self,
        loads: &[RailLoad],
        disp: &mut [f64],
        vel: &mut [f64],
    ) -> Result<(), TrackError>;

    /// Rail motion at `x_m` on `side`. `wheel` selects the rail body of the lumped track
    /// and is ignored by the modal track. No allocation.
    fn rail_point(
        &self,
        disp: &[f64],
        vel: &[f64],
        wheel: usize,
        side: Side,
        x_m: f64,
    ) -> RailPoint;

    /// Accelerations of every DOF under the `loads`: writes all of `acc`. No allocation.
    fn accelerations(&mut self, disp: &[f64], vel: &[f64], loads: &[RailLoad], acc: &mut [f64]);

    /// A state-sized vector (e.g. the accelerations) at the rail point `x_m` on `side`: its
    /// `[x, y, z, roll]` components, as [`TrackModel::rail_point`] gives them for a velocity
    /// vector (`vx, vy, vz, roll_rate`). Default: through `rail_point`. No allocation.
    fn project_point(&self, field: &[f64], wheel: usize, side: Side, x_m: f64) -> [f64; 4] {
        let p = self.rail_point(field, field, wheel, side, x_m);
        [p.vx_m_s, p.vy_m_s, p.vz_m_s, p.roll_rate_rad_s]
    }

    /// Add to `acc` the accelerations that the point `loads` alone produce (`M⁻¹Φ f`,
    /// exactly what [`TrackModel::accelerations`] adds for its loads). Used for a force
    /// correction after the step's accelerations (the implicit rail-head creep damping of
    /// the coupled system). No allocation.
    fn add_load_accelerations(&mut self, loads: &[RailLoad], acc: &mut [f64]);

    /// The rail's inverse point mass at `x_m` on `side` (`wheel` selects the lumped
    /// track's rail body): the acceleration of the point per unit load at the point,
    /// `ΦᵀM⁻¹Φ`, in each generalised direction of a [`RailLoad`]: `[x (1/kg), y (1/kg),
    /// z (1/kg), roll about x (1/(kg m²))]`. The directions are uncoupled at a point (each
    /// is its own mode family or rail DOF). Zero for a direction the model does not have.
    /// Provided: [`TrackModel::cross_inverse_mass`] of the point with itself.
    fn point_inverse_mass(&self, wheel: usize, side: Side, x_m: f64) -> [f64; 4] {
        self.cross_inverse_mass(side, wheel, x_m, wheel, x_m)
    }

    /// The rail's inverse cross mass between two points on the same `side`: the
    /// acceleration at `(wheel_b, x_b_m)` per unit load at `(wheel_a, x_a_m)`,
    /// `Φ(x_b)ᵀM⁻¹Φ(x_a)`, per direction as [`TrackModel::point_inverse_mass`] (which it
    /// equals for the same point). Symmetric in the two points; zero between separate rail
    /// bodies (the lumped track's). Used to solve the implicit rail-head creep damping of
    /// all the contacts on a rail together.
    fn cross_inverse_mass(
        &self,
        side: Side,
        wheel_a: usize,
        x_a_m: f64,
        wheel_b: usize,
        x_b_m: f64,
    ) -> [f64; 4];

    /// Move the beam on under a moving vehicle (a moving window, see [`crate::window`]) by
    /// the largest whole number of sleeper spacings not above `max_shift_m`: every
    /// state-sized vector in `fields` (displacements, velocities, the integrator's
    /// accelerations) becomes that of the beam whose origin lies that much further on, the
    /// new stretch ahead at rest. Positions on the beam then read the distance moved less
    /// for the same point of the line. Returns the distance moved, m, or `None` (nothing
    /// changed) when the model has no beam to move (the lumped track travels with its
    /// wheels) or the shift would be no spacing or the whole beam. Allocates when the
    /// number of spacings differs from the last call's.
    fn shift_beam(&mut self, _max_shift_m: f64, _fields: &mut [&mut [f64]]) -> Option<f64> {
        None
    }

    /// True when the model is a beam that [`TrackModel::shift_beam`] can move on (the modal
    /// track); false for a track that travels with its wheels (the lumped track). Default
    /// false.
    fn has_beam(&self) -> bool {
        false
    }

    /// Highest natural frequency of the model, Hz (sets the stable time step).
    fn highest_frequency_hz(&self) -> f64;

    /// Characteristic frequencies (pinned-pinned, rail-on-pad, full-track resonance...).
    fn characteristic_frequencies(&self) -> TrackFrequencies;

    /// Largest stable step of Zhai's explicit method for this model, s, with a 10 %
    /// margin. Default: `MAX_OMEGA_DT / (2π f_max)` (undamped limit 2.0 × 0.9); the modal
    /// track refines it with the damping of its top modes (explicit damping lowers the
    /// limit, see [`zhai_stable_step_s`]).
    fn stable_time_step_s(&self) -> f64 {
        MAX_OMEGA_DT / (2.0 * std::f64::consts::PI * self.highest_frequency_hz())
    }

    /// Check that an explicit step `dt_s` is stable for this model:
    /// `dt_s <=` [`TrackModel::stable_time_step_s`]. The error (key `time_step_s`) states
    /// the largest step that would do.
    fn check_time_step(&self, dt_s: f64) -> Result<(), ParamError> {
        let f = self.highest_frequency_hz();
        let dt_max = self.stable_time_step_s();
        if dt_s.is_finite() && dt_s > 0.0 && dt_s <= dt_max {
            Ok(())
        } else {
            Err(ParamError::new(
                "time_step_s",
                dt_s,
                format!(
                    "0 < step <= {dt_max:.3e} s: the track's highest frequency is {f:.0} Hz \
                     (Zhai's explicit method, 10 % margin); use a smaller step or a lower \
                     track.cutoff_frequency_hz"
                ),
            ))
        }
    }
}

/// Spectral radius of Zhai's explicit two-step method (ψ = φ = 0.5) for the oscillator
/// `ẍ + γ ẋ + ω² x = 0` at step `dt` (parameters.md §11): the amplification matrix of
/// the state (x_n, v_n, a_{n−1}), its radius from repeated squaring (ρ = lim ‖Aᵏ‖^{1/k}).
pub fn zhai_spectral_radius(omega: f64, gamma: f64, dt: f64) -> f64 {
    let (psi, phi) = (0.5, 0.5);
    let (w2, h) = (omega * omega, dt);
    let a = [
        [
            1.0 - (0.5 + psi) * h * h * w2,
            h - (0.5 + psi) * h * h * gamma,
            -psi * h * h,
        ],
        [
            -(1.0 + phi) * h * w2,
            1.0 - (1.0 + phi) * h * gamma,
            -phi * h,
        ],
        [-w2, -gamma, 0.0],
    ];
    // scale the state so that the entries are of similar size: x ~ 1, v ~ ω, a ~ ω²
    let sc = [1.0, omega.max(1e-30), w2.max(1e-30)];
    let mut b = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            b[i][j] = a[i][j] * sc[j] / sc[i];
        }
    }
    let mut log = 0.0f64;
    let mut k = 1.0f64;
    for _ in 0..40 {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|m| b[i][m] * b[m][j]).sum();
            }
        }
        let norm = c.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        if norm == 0.0 || !norm.is_finite() {
            return if norm == 0.0 { 0.0 } else { f64::INFINITY };
        }
        for row in c.iter_mut() {
            for v in row.iter_mut() {
                *v /= norm;
            }
        }
        b = c;
        log = 2.0 * log + norm.ln();
        k *= 2.0;
    }
    (log / k).exp()
}

/// Largest step (s) at which Zhai's method is stable (ρ ≤ 1 + 1e-9) for `ẍ + γẋ + ω²x = 0`:
/// 2/ω undamped, less with damping (explicit damping). Bisection, 60 halvings.
pub fn zhai_stable_step_s(omega: f64, gamma: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 2.0 / omega);
    if zhai_spectral_radius(omega, gamma, hi) <= 1.0 + 1e-9 {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if zhai_spectral_radius(omega, gamma, mid) <= 1.0 + 1e-9 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}
