//! The lumped-parameter track (Model-I).
//!
//! Under each wheel contact w (on its rail), the rail is a rigid body moving with the
//! wheel: vertical `z_r`, lateral `y_r` and roll `φ_r`, on an equivalent pad to an
//! equivalent sleeper (vertical `z_s`, lateral `y_s`), an equivalent ballast (vertical
//! block `z_b`) and subgrade. Wheels do not interact through the track. State layout per
//! wheel (wheel w at `w · n_per_wheel`): vertical-only `[z_r, z_s, z_b]`; otherwise
//! `[z_r, y_r, φ_r, z_s, y_s, z_b]`.
//!
//! # Derivation of the equivalent parameters (from the same [`TrackParams`])
//! - **Vertical.** A reference modal track (one rail, vertical, 60 spans, the same
//!   supports and cut-off) is solved statically for a unit load over a sleeper and at
//!   mid-span; K_t is the mean of the two point stiffnesses. With the series support
//!   stiffness of one rail seat `k = (1/k_pad + 1/k_ballast + 1/k_subgrade)⁻¹`, the load is
//!   carried by `n = K_t / k` equivalent rail seats: every vertical spring and damper of
//!   one seat is multiplied by n, so the lumped static stiffness is exactly K_t (for the
//!   Winkler beam, n = 2/(βs)). The masses carry the kinetic energy of the static
//!   deflection shape (Rayleigh): `M_rail = Σ_k q_k²/w_r²` (mass-normalised modes),
//!   `M_sleeper = Σ_i M_seat z_s,i² / z_s²`, `M_block = Σ_i m_b z_b,i² / z_b²`, with z_s, z_b
//!   the lumped chain's static displacements (averaged over the two load positions).
//! - **Lateral** (closed form, Winkler): the rail (EI_z) on the series of the lateral pad
//!   and half the sleeper's lateral ballast resistance per seat, u_y = k_y/s, β_y =
//!   (u_y/4EI_z)^{1/4}, `K_y = 2u_y/β_y`, springs and dampers × n_y = K_y/k_y; masses from
//!   the energy of `e^{−β|x|}(cos β|x| + sin β|x|)`: `∫(w/w₀)² dx = 1.5/β`, so
//!   `M_rail,y = 1.5 m/β_y`, `M_sleeper,y = (M_sleeper/2)·1.5/(β_y s)`.
//! - **Roll** (closed form): a rod GK on the torsional foundation κ = k_roll/s:
//!   `φ = φ₀ e^{−λ|x|}`, λ = √(κ/GK), `K_roll = 2√(GK κ)`, inertia `ρI₀ ∫ e^{−2λ|x|} dx =
//!   ρI₀/λ`; the sleeper roll is not represented.
//!
//! The lateral pad acts on the rail foot (`y_r + h φ_r`, h = `rail_fastener_lever_m`) as in
//! the modal track.

use polywear_common::Side;
use std::f64::consts::PI;

use crate::modal::ModalTrack;
use crate::params::TrackParams;
use crate::winkler::{chain_frequencies_hz, pinned_pinned_euler_hz, series_stiffness, WinklerBeam};
use crate::{RailLoad, RailPoint, TrackError, TrackFrequencies, TrackModel};

/// The equivalent parameters of one wheel's lumped track (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LumpedEquivalent {
    /// Vertical static stiffness under a wheel K_t, N/m (from the modal reference).
    pub static_stiffness_n_per_m: f64,
    /// Equivalent number of vertical rail seats n = K_t / k_series.
    pub vertical_seats: f64,
    /// Rail vertical mass, kg.
    pub rail_mass_kg: f64,
    /// Pad vertical stiffness, N/m.
    pub pad_stiffness_n_per_m: f64,
    /// Pad vertical damping, N s/m.
    pub pad_damping_ns_per_m: f64,
    /// Sleeper vertical mass, kg.
    pub sleeper_mass_kg: f64,
    /// Ballast stiffness, N/m.
    pub ballast_stiffness_n_per_m: f64,
    /// Ballast damping, N s/m.
    pub ballast_damping_ns_per_m: f64,
    /// Ballast block mass, kg.
    pub ballast_mass_kg: f64,
    /// Subgrade stiffness, N/m.
    pub subgrade_stiffness_n_per_m: f64,
    /// Subgrade damping, N s/m.
    pub subgrade_damping_ns_per_m: f64,
    /// Equivalent number of lateral rail seats.
    pub lateral_seats: f64,
    /// Rail lateral mass, kg.
    pub rail_lateral_mass_kg: f64,
    /// Pad lateral stiffness, N/m.
    pub pad_lateral_stiffness_n_per_m: f64,
    /// Pad lateral damping, N s/m.
    pub pad_lateral_damping_ns_per_m: f64,
    /// Sleeper lateral mass, kg.
    pub sleeper_lateral_mass_kg: f64,
    /// Lateral ballast stiffness, N/m.
    pub ballast_lateral_stiffness_n_per_m: f64,
    /// Lateral ballast damping, N s/m.
    pub ballast_lateral_damping_ns_per_m: f64,
    /// Rail roll inertia, kg m².
    pub rail_roll_inertia_kgm2: f64,
    /// Roll stiffness rail – ground, N m/rad.
    pub roll_stiffness_nm_per_rad: f64,
    /// Roll damping, N m s/rad.
    pub roll_damping_nms_per_rad: f64,
}

impl LumpedEquivalent {
    /// Derive the equivalents from the track parameters (module docs).
    pub fn derive(params: &TrackParams) -> Result<Self, TrackError> {
        params.validate()?;
        let p = params;
        let r = p.rail_properties();
        let s = p.sleeper_spacing_m;
        // vertical: reference modal track, one rail, vertical only
        let mut rp = p.clone();
        rp.n_rails = 1;
        rp.vertical_only = true;
        rp.irregularity_class = 0;
        rp.irregularity_file = None;
        let spans = 60usize;
        let mut reference = ModalTrack::new(&rp, spans as f64 * s)?;
        let n = reference.n_dof();
        let lay = reference.layout().clone();
        let k_ser = series_stiffness(&[
            p.pad_vertical_stiffness_n_per_m,
            p.ballast_stiffness_n_per_m,
            p.subgrade_stiffness_n_per_m,
        ]);
        let mut kt_sum = 0.0;
        let mut shapes = Vec::new();
        for x in [30.0 * s, 30.5 * s] {
            let (mut d, mut v) = (vec![0.0; n], vec![0.0; n]);
            reference.initial_state(
                &[RailLoad::vertical(0, Side::Left, x, -1.0)],
                &mut d,
                &mut v,
            )?;
            let w = -reference.rail_point(&d, &v, 0, Side::Left, x).z_m;
            kt_sum += 1.0 / w;
            shapes.push((w, d));
        }
        let kt = kt_sum / 2.0;
        let nv = kt / k_ser;
        let zs_l =
            1.0 / (nv * p.ballast_stiffness_n_per_m) + 1.0 / (nv * p.subgrade_stiffness_n_per_m);
        let zb_l = 1.0 / (nv * p.subgrade_stiffness_n_per_m);
        let seat_mass = 0.5 * p.sleeper_mass_kg;
        let (mut mr, mut ms, mut mb) = (0.0, 0.0, 0.0);
        for (w, d) in &shapes {
            let er: f64 = d[lay.rails[0].vertical.clone()].iter().map(|q| q * q).sum();
            let es: f64 = d[lay.sleeper_z.clone()]
                .iter()
                .map(|z| seat_mass * z * z)
                .sum();
            let eb: f64 = d[lay.ballast[0].clone()]
                .iter()
                .map(|z| p.ballast_mass_kg * z * z)
                .sum();
            mr += 0.5 * er / (w * w);
            ms += 0.5 * es / (zs_l * zs_l);
            mb += 0.5 * eb / (zb_l * zb_l);
        }
        // lateral (Winkler)
        let ky_ser = series_stiffness(&[
            p.pad_lateral_stiffness_n_per_m,
            0.5 * p.ballast_lateral_stiffness_n_per_m,
        ]);
        let wy = WinklerBeam::smeared(r.young_modulus_pa * r.lateral_inertia_m4, ky_ser, s);
        let by = wy.beta_per_m();
        let ny = wy.point_stiffness_n_per_m() / ky_ser;
        // roll (rod on a torsional foundation)
        let kappa = p.pad_roll_stiffness_nm_per_rad / s;
        let gk = r.torsion_stiffness_nm2;
        let lambda = (kappa / gk).sqrt();
        let k_roll = 2.0 * (gk * kappa).sqrt();
        let n_roll = k_roll / p.pad_roll_stiffness_nm_per_rad;
        Ok(LumpedEquivalent {
            static_stiffness_n_per_m: kt,
            vertical_seats: nv,
            rail_mass_kg: mr,
            pad_stiffness_n_per_m: nv * p.pad_vertical_stiffness_n_per_m,
            pad_damping_ns_per_m: nv * p.pad_vertical_damping_ns_per_m,
            sleeper_mass_kg: ms,
            ballast_stiffness_n_per_m: nv * p.ballast_stiffness_n_per_m,
            ballast_damping_ns_per_m: nv * p.ballast_damping_ns_per_m,
            ballast_mass_kg: mb,
            subgrade_stiffness_n_per_m: nv * p.subgrade_stiffness_n_per_m,
            subgrade_damping_ns_per_m: nv * p.subgrade_damping_ns_per_m,
            lateral_seats: ny,
            rail_lateral_mass_kg: 1.5 * r.mass_kg_per_m / by,
            pad_lateral_stiffness_n_per_m: ny * p.pad_lateral_stiffness_n_per_m,
            pad_lateral_damping_ns_per_m: ny * p.pad_lateral_damping_ns_per_m,
            sleeper_lateral_mass_kg: 0.5 * p.sleeper_mass_kg * 1.5 / (by * s),
            ballast_lateral_stiffness_n_per_m: ny * 0.5 * p.ballast_lateral_stiffness_n_per_m,
            ballast_lateral_damping_ns_per_m: ny * 0.5 * p.ballast_lateral_damping_ns_per_m,
            rail_roll_inertia_kgm2: r.density_kg_per_m3 * r.polar_inertia_m4 / lambda,
            roll_stiffness_nm_per_rad: k_roll,
            roll_damping_nms_per_rad: n_roll * p.pad_roll_damping_nms_per_rad,
        })
    }
}

/// The lumped track: one set of rigid rail bodies per wheel contact (module docs).
#[derive(Clone, Debug)]
pub struct LumpedTrack {
    params: TrackParams,
    eq: LumpedEquivalent,
    sides: Vec<Side>,
    per_wheel: usize,
    mass: Vec<f64>,
    highest_hz: f64,
}

impl LumpedTrack {
    /// A lumped track for wheel contacts `wheel_sides` (wheel index i runs on rail
    /// `wheel_sides[i]`; a [`RailLoad`] with `wheel = i` loads that body).
    pub fn new(params: &TrackParams, wheel_sides: &[Side]) -> Result<Self, TrackError> {
        let eq = LumpedEquivalent::derive(params)?;
        let per_wheel = if params.vertical_only { 3 } else { 6 };
        let n = per_wheel * wheel_sides.len();
        let mut mass = vec![0.0; n];
        for w in 0..wheel_sides.len() {
            let m = &mut mass[w * per_wheel..(w + 1) * per_wheel];
            if params.vertical_only {
                m.copy_from_slice(&[eq.rail_mass_kg, eq.sleeper_mass_kg, eq.ballast_mass_kg]);
            } else {
                m.copy_from_slice(&[
                    eq.rail_mass_kg,
                    eq.rail_lateral_mass_kg,
                    eq.rail_roll_inertia_kgm2,
                    eq.sleeper_mass_kg,
                    eq.sleeper_lateral_mass_kg,
                    eq.ballast_mass_kg,
                ]);
            }
        }
        let mut t = LumpedTrack {
            params: params.clone(),
            eq,
            sides: wheel_sides.to_vec(),
            per_wheel,
            mass,
            highest_hz: 0.0,
        };
        let mass = t.mass.clone();
        let lambda = crate::statics::top_eigenvalue(&mut t, &mass, 200);
        t.highest_hz = lambda.max(0.0).sqrt() / (2.0 * PI);
        Ok(t)
    }

    /// The equivalent parameters.
    pub fn equivalent(&self) -> &LumpedEquivalent {
        &self.eq
    }

    /// DOFs per wheel (3 vertical-only, else 6); wheel w starts at `w · dofs_per_wheel()`.
    pub fn dofs_per_wheel(&self) -> usize {
        self.per_wheel
    }

    /// Mass (or inertia) of each DOF.
    pub fn dof_masses(&self) -> &[f64] {
        &self.mass
    }
}

impl TrackModel for LumpedTrack {
    fn n_dof(&self) -> usize {
        self.mass.len()
    }

    fn initial_state(
        &mut self,
        loads: &[RailLoad],
        disp: &mut [f64],
        vel: &mut [f64],
    ) -> Result<(), TrackError> {
        vel.fill(0.0);
        let mass = self.mass.clone();
        crate::statics::solve_static(self, &mass, loads, disp).map(|_| ())
    }

    fn rail_point(
        &self,
        disp: &[f64],
        vel: &[f64],
        wheel: usize,
        _side: Side,
        _x_m: f64,
    ) -> RailPoint {
        let mut p = RailPoint::default();
        if wheel >= self.sides.len() {
            return p;
        }
        let o = wheel * self.per_wheel;
        p.z_m = disp[o];
        p.vz_m_s = vel[o];
        if self.per_wheel == 6 {
            p.y_m = disp[o + 1];
            p.roll_rad = disp[o + 2];
            p.vy_m_s = vel[o + 1];
            p.roll_rate_rad_s = vel[o + 2];
        }
        p
    }

    fn accelerations(&mut self, disp: &[f64], vel: &[f64], loads: &[RailLoad], acc: &mut [f64]) {
        let e = &self.eq;
        let h = self.params.rail_fastener_lever_m;
        let pw = self.per_wheel;
        for w in 0..self.sides.len() {
            let o = w * pw;
            let (ir, is, ib) = if pw == 3 {
                (o, o + 1, o + 2)
            } else {
                (o, o + 3, o + 5)
            };
            let pad = e.pad_stiffness_n_per_m * (disp[ir] - disp[is])
                + e.pad_damping_ns_per_m * (vel[ir] - vel[is]);
            let bal = e.ballast_stiffness_n_per_m * (disp[is] - disp[ib])
                + e.ballast_damping_ns_per_m * (vel[is] - vel[ib]);
            let sub =
                e.subgrade_stiffness_n_per_m * disp[ib] + e.subgrade_damping_ns_per_m * vel[ib];
            acc[ir] = -pad;
            acc[is] = pad - bal;
            acc[ib] = bal - sub;
            if pw == 6 {
                let (iy, iphi, isy) = (o + 1, o + 2, o + 4);
                let dy = disp[iy] + h * disp[iphi] - disp[isy];
                let dvy = vel[iy] + h * vel[iphi] - vel[isy];
                let fy =
                    e.pad_lateral_stiffness_n_per_m * dy + e.pad_lateral_damping_ns_per_m * dvy;
                let fb = e.ballast_lateral_stiffness_n_per_m * disp[isy]
                    + e.ballast_lateral_damping_ns_per_m * vel[isy];
                let mroll = e.roll_stiffness_nm_per_rad * disp[iphi]
                    + e.roll_damping_nms_per_rad * vel[iphi];
                acc[iy] = -fy;
                acc[iphi] = -h * fy - mroll;
                acc[isy] = fy - fb;
            }
        }
        for (a, m) in acc.iter_mut().zip(&self.mass) {
            *a /= m;
        }
        self.add_load_accelerations(loads, acc);
    }

    fn add_load_accelerations(&mut self, loads: &[RailLoad], acc: &mut [f64]) {
        let pw = self.per_wheel;
        for ld in loads {
            if ld.wheel >= self.sides.len() {
                continue;
            }
            let o = ld.wheel * pw;
            acc[o] += ld.force_n[2] / self.mass[o];
            if pw == 6 {
                acc[o + 1] += ld.force_n[1] / self.mass[o + 1];
                acc[o + 2] += ld.moment_x_nm / self.mass[o + 2];
            }
        }
    }

    fn cross_inverse_mass(
        &self,
        _side: Side,
        wheel_a: usize,
        _x_a_m: f64,
        wheel_b: usize,
        _x_b_m: f64,
    ) -> [f64; 4] {
        // one rail body per wheel: no coupling through the mass between wheels
        if wheel_a != wheel_b || wheel_a >= self.sides.len() {
            return [0.0; 4];
        }
        let o = wheel_a * self.per_wheel;
        if self.per_wheel == 6 {
            [
                0.0,
                1.0 / self.mass[o + 1],
                1.0 / self.mass[o],
                1.0 / self.mass[o + 2],
            ]
        } else {
            [0.0, 0.0, 1.0 / self.mass[o], 0.0]
        }
    }

    fn highest_frequency_hz(&self) -> f64 {
        self.highest_hz
    }

    fn characteristic_frequencies(&self) -> TrackFrequencies {
        let p = &self.params;
        let r = p.rail_properties();
        let e = &self.eq;
        let chain = chain_frequencies_hz(
            [e.rail_mass_kg, e.sleeper_mass_kg, e.ballast_mass_kg],
            [
                e.pad_stiffness_n_per_m,
                e.ballast_stiffness_n_per_m,
                e.subgrade_stiffness_n_per_m,
            ],
        );
        TrackFrequencies {
            pinned_pinned_hz: pinned_pinned_euler_hz(
                r.young_modulus_pa * r.vertical_inertia_m4,
                r.mass_kg_per_m,
                p.sleeper_spacing_m,
            ),
            pinned_pinned_model_hz: None,
            rail_on_pad_hz: (p.pad_vertical_stiffness_n_per_m
                / (r.mass_kg_per_m * p.sleeper_spacing_m))
                .sqrt()
                / (2.0 * PI),
            full_track_hz: chain[0],
            sleeper_hz: chain[1],
            rail_chain_hz: chain[2],
            highest_hz: self.highest_hz,
        }
    }
}
