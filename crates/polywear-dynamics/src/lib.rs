//! Coupled train–track dynamics for polywear: Zhai's explicit integrator, the vertical
//! validation benchmark (quarter vehicle on a modal track, issue 8) and the coupled
//! locomotive–track system.
//!
//! Conventions (shared with the other polywear crates): SI units; track frame x along the
//! track in the direction of travel, y lateral to the left, z up; gravity −z. Contact forces
//! are those the rail exerts on the wheel; creepages are those of the wheel relative to the
//! rail divided by the rolling speed (Kalker's sign).
//!
//! # Contact models (`PassOptions::normal_model`, `tangential_model`)
//! Hertz + FASTSIM is the default, KP or MKP-Yaw + FaStrip the option. Measured with
//! `polywear simulate paper-polygon-model-iii` (Model-III, four flexible wheelsets, both
//! rails modal to 2 kHz, S1002 on CHN60, Δt = 1e-4 s, one thread, 18 December 2026, best of
//! several runs on a noisy 2-core machine): Hertz + FASTSIM 0.84 simulated s per wall s with
//! the wear's slip-zone sub-grid (1.22 without it, `contact.wear_substeps = 0`), MKP-Yaw +
//! FaStrip 0.34. Both are below real time, which issue 4 rules out ("never slower than real
//! time"); the non-Hertzian option is not the default for that reason. Its former limit
//! cycle of the creep loop at the Nyquist frequency is gone since the contacts of a rail are
//! solved together and the creep damping's saturation factor takes the larger of the secant
//! and the Johnson–Vermeulen tangent (see "Implicit rail-head creep damping").
//! Where their time goes (perf, MKP-Yaw + FaStrip): FaStrip's solve 19 %, the KPEC
//! ellipse-ratio equation (`kp::hertz_ratio`, solved per patch and step) 14 %, the element
//! fields for the wear 11 %, the KP patch build 11 %. On a tread contact the two agree: on the
//! exactly elliptic gap of S1002/60E1's centred curvatures KPEC's normal force is Hertz's
//! within 0.3 %, KP's (ε = 0.55) within 4.8 %, and F_η/N of KP+FaStrip within 3.8 % of
//! Hertz+FASTSIM (test `kp_fastrip_vs_hertz_fastsim_tread`). On the real profiles the gap is
//! not elliptic and KP gives 12.6 % more normal force at the same approach than Hertz on the
//! point curvatures: that difference is physics Hertz cannot represent. With KP the
//! lateral-curvature floor of [`coupled::ProfileContact`] is not used for the force (only in
//! the time-step and initial-placement estimates). Hertz's coefficients come from a table
//! ([`hertz_table`]) instead of two ratio-equation solves per wheel and step.
//!
//! # Performance (single thread)
//! Simulated s per wall s, `polywear simulate paper-polygon-model-<m>` with 10 revolutions
//! (settling included), best of three on a noisy 2-core machine (session 6):
//!
//! | model | Hertz + FASTSIM (default) | MKP-Yaw + FaStrip |
//! | --- | --- | --- |
//! | Model-I | 1.50 | 0.52 |
//! | Model-II | 0.95 | 0.43 |
//! | Model-III | 0.93 | 0.42 |
//!
//! Session 8 (the creepage's kinematic terms, quiet machine, one run each): Hertz + FASTSIM
//! Model-I 1.42, Model-II 0.91, Model-III 0.90; MKP-Yaw + FaStrip Model-III 0.40.
//! Session 9 (quiet machine, one run each): Hertz + FASTSIM Model-I 1.28, Model-II 0.87,
//! Model-III 0.84 (the two-point contact's flange-root contacts on the class-5 track are
//! contacts of their own, with large slip and so many sub-grid steps; on a smooth track the
//! profile bench is unchanged, 1.13); MKP-Yaw + FaStrip Model-III 0.44 (FaStrip skips its
//! bound check where the strip theory provably stays below μp₀: the profile bench's
//! MKP-Yaw + FaStrip 0.46 → 0.51 simulated s per CPU s, quiet machine).
//!
//! History (Model-III, default contact): 0.62 in session 2 (Δt = 5e-5 s, rail modes to
//! 3 kHz, 100 Hz rail-velocity filter), 1.4 in session 4 (Δt = 1e-4 s with the implicit
//! rail-head creep, 2 kHz, span count even and 7-smooth), 0.84–0.93 with the wear's
//! slip-zone sub-grid (session 5 on; 0.96 on a quiet machine in session 6); session 7's
//! implicit creep correction on the relative increment costs about 4 % more (perf: the
//! correction, the second vehicle evaluation and the wheel's receptances 6.0 % of a polygon
//! pass against 2.2 %). A binary built
//! with `-C target-cpu=native` is about 11 % faster (1.07) with byte-identical results (user
//! guide, Installation). Where the time goes
//! (perf, Model-III polygon pass, default contact): FASTSIM ≈ 34 % (the sub-grid's march 14 %,
//! the element march 13 %, the USFD wear 3 %, the grid rescale 1.5 %), the modal track ≈ 38 %
//! (accelerations 7 %, rail-point sums 6.7 %, load projections 5.2 %, the sleeper sine
//! transforms and their FFTs ≈ 8 %, the sin tables 2.8 %, the creep correction's projection
//! 2.3 %), the integrator ≈ 4 %, the vehicle ≈ 2 %, writing `channels.csv` ≈ 3 %. On the
//! seed's flat case with the class-5 track (the README's main job) the slip zones are larger
//! and FASTSIM takes ≈ 50 % (sub-grid 23 %, element march 19 %). The sub-grid march is a chain
//! of dependent square roots and divisions per strip; marching two strips in lockstep to
//! overlap the chains gave no measurable gain (session 6) and was not kept. The 5 simulated s
//! per wall s of the issue are not reached; the next factors are structural: the beam spans
//! the whole pass (≈ 100 m for a 12 m vehicle with 54 m of settling and pass), at 2 kHz
//! 10.9 modes per metre and rail of which the torsion family is the largest (5.2 per metre,
//! against 3.1 lateral, 1.9 vertical, 0.8 longitudinal: 370 of 778 on 71.4 m), and the
//! contact's 15 × 20 grid with its slip-zone sub-grid costs ≈ 7 µs per wheel and step.
//!
//! The contact resonance in the time-step check uses the rail's vertical point mass measured
//! on the track model at construction (`CoupledSystem::rail_point_mass_kg`: 39 kg on the
//! default modal track with its 2 kHz cut-off, 32 kg at 3 kHz), not a guessed 30 kg.
//!
//! # Implicit rail-head creep damping
//! The creep force acts on the rail head as a damper `c = ∂F/∂η / V` (≈ 5e5 N s/m) on a point
//! whose modal mass with rail modes to kilohertz is a few kg; explicitly that needs
//! Δt < 2m/c (at 1e-4 s the explicit loop's lateral creepage locks into a Nyquist cycle,
//! test `implicit_creep`). The force uses the rail's velocity at the end of the step
//! relative to a share θ of the wheel's increment, `F = F_n − c (Δu_rail − θ Δu_wheel)`,
//! with Zhai's velocity update projected on the contact direction on both sides
//! (`SecondOrderSystem::velocity_update_coefficients`; the wheel's increment from its
//! accelerations under the explicit forces), the inverse point and cross masses of the rail,
//! Φ(x_i)ᵀM⁻¹Φ(x_j) (`TrackModel::point_inverse_mass`, `cross_inverse_mass`, closed form),
//! and of the wheel, J_i M_v⁻¹ J_jᵀ (rigid body and flexible modes), and the correction
//! applied to the rail (`TrackModel::add_load_accelerations`) and, opposite, to the wheel,
//! along x and along the contact tangent (lateral bending, vertical bending through sin γ
//! and torsion through its lever). All active contacts are solved together: with the rail's
//! cross terms neglected the four wheels' cycles locked in phase below 60 km/h; the wheel's
//! terms couple a wheelset's contacts (two, or up to four with second contact points). The share is `θ = k/(1 + k)`, `k = c_a c W_ii`
//! the contact's stiffness ratio: the modal rail head (k ≈ 25 at 1e-4 s) follows the wheel
//! within a step and the force must respond to the relative increment; a heavy rail body
//! does not, and the wheel's creep damping is then better left to the explicit update
//! (along x the modal rail's rod family has k ≈ 1.9, θ 0.65; the lumped track has k ≈ 6.7
//! along t from its rail body's roll inertia and none along x, where it has no rail
//! motion). Along x the wheel's increment includes the out-of-roundness's kinematic
//! `−ω Δr_c`, the rolling radius's change `V Δt dΔr/ds` under the contact over the step
//! (session 8: without it the longitudinal creepage under a 20th-order polygon was 17.9 %
//! off at 1e-4 s on the modal rail, now 1.3 %, test
//! `polygon_longitudinal_creepage_converges_with_the_time_step`; the smooth-track
//! one-iteration wear of Model-III 13.7 / 10.9 / 6.9 % off in orders 5–10 / 12–40 / 16–25,
//! now 1.3 / 1.7 / 1.2 %). It vanishes as Δt → 0 and leaves a steady creep force unchanged; a
//! correction never takes the creep force past μN. Until session 7 only the rail's
//! increment was used (θ = 0): a wheel and rail head moving together then had their creep
//! force shifted by `c Δu_rail`, and the explicit creepage — what the wear sees — carried
//! that shift as an error of O(Δt): under a 20th-order polygon (Model-II, 70 km/h) the
//! lateral creepage at the passing frequency was 42–78 % off at 1e-4 s (now 1 %, test
//! `polygon_creepage_converges_with_the_time_step`); Model-I's one-iteration growth rates on
//! the smooth track 15 % off a 6.25e-6 s reference (now 1.5 %, test
//! `lumped_track_wear_iteration_converges_at_the_default_step`); the flat case on the
//! class-5 track (Model-III) 102 % off in orders 16–25 (44 % in session 7, 46.5 % with
//! session 8's kinematic radius term, carried by single-point flange-root approaches;
//! 17.5 % with session 9's two-point contact, [`coupled::PassOptions::two_point_contact`],
//! and roll fix, against 39.3 % single-point in the same build on that track sample, but
//! 11–46 % against 17–48 % over six samples: the rough track's own sensitivity, physics.md
//! "Time step and convergence"; each contact point of a wheel has its own link). The correction replaces the former
//! 100 Hz low-pass of the rail's velocity in the creepage
//! (`PassOptions::rail_lateral_velocity_filter_hz`, still available, which switches the
//! correction off), whose attenuation (gain 0.61 at 130 Hz) moved the fastest-growing order
//! of the seed's Model-III flat case from 18 to 14.
//!
//! The correction is linearised: `c` is Kalker's coefficient times the larger of the secant
//! saturation `|T|/|T_lin|` and the Johnson–Vermeulen tangent `(1 − |T|/μN)^{2/3}` (the
//! secant alone under-estimates the slope of a non-Hertzian patch under spin). At 1e-4 s the
//! seed's cases run without a Nyquist cycle at 3–120 km/h on the modal rail; the lumped
//! track (heavier rail bodies, the wheel's share θ ≈ 0.3 of its increment) has weak ones
//! below 40 km/h (up to 1.6e-4 at 20 km/h), so the scenario layer scales the step by
//! V/40 km/h there. Every pass
//! checks each wheel's lateral creepage for a phase-coherent Nyquist component
//! (`PassSummary::warnings` above 1e-5, an error above 1e-3).
//!
//! # Seed Figures 7–10 (tests/seed_figures.rs)
//! On the Fig. 5 polygon at 75 km/h, smooth track, scenario defaults: wheelset (axle-box)
//! vertical acceleration 80–130 Hz: I 13.6, II 8.8, III 9.4 m/s² rms (seed ordering holds);
//! lateral creepage std: I 3.06e-5, II 1.60e-5, III 1.62e-5 (holds, thinly; with the rail's
//! own roll in the contact geometry, `PassOptions::rail_roll_in_geometry`, III falls below
//! II); vertical force 80–130 Hz:
//! I 20.1, II 12.5, III 12.8 kN rms — the seed has II and III above I; here the lumped
//! track's single rail/sleeper mass on the ballast spring under each wheel has a real
//! receptance that crosses zero near 105 Hz, so with the unsprung mass and the contact
//! spring it makes a wheel–track resonance in the band: its force per unit roughness over
//! 80–130 Hz is 1.45× the continuous modal rail's (tests/track_receptance.rs), and Model-I's
//! force is the largest (Fig. 8 test ignored, not tuned).
//!
//! ```
//! use polywear_dynamics::zhai::{check_time_step, SecondOrderSystem, ZhaiIntegrator};
//! use polywear_dynamics::StepError;
//! struct Spring;
//! impl SecondOrderSystem for Spring {
//!     fn n_dof(&self) -> usize { 1 }
//!     fn accelerations(&mut self, _t: f64, x: &[f64], _v: &[f64], a: &mut [f64])
//!         -> Result<(), StepError> { a[0] = -x[0]; Ok(()) }
//! }
//! let dt = 0.01;
//! check_time_step(dt, 1.0 / (2.0 * std::f64::consts::PI)).unwrap();
//! let mut it = ZhaiIntegrator::new(1, dt).unwrap();
//! let mut s = Spring;
//! it.initialise(&mut s, 0.0, &[1.0], &[0.0]).unwrap();
//! for _ in 0..314 { it.step(&mut s).unwrap(); }
//! assert!((it.x()[0] - 3.14f64.cos()).abs() < 1e-3);
//! ```
#![warn(missing_docs)]
// Index loops mirror the equations; `!(a <= b)` is deliberate: it is true for NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod coupled;
pub mod error;
pub mod hertz_table;
mod modal_rail;
pub mod vertical;
pub mod zhai;

pub use error::{DynamicsError, StepError};
