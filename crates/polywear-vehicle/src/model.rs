//! The linear multibody model of the Bo-Bo locomotive (and optional wagons).
//!
//! # DOF layout
//!
//! Bodies, in this order, each with 6 DOFs `[x, y, z, roll, pitch, yaw]` (track frame,
//! small displacements from the nominal position; rotations about x, y, z):
//!
//! | body index | body | first DOF |
//! |---|---|---|
//! | 0 | `carbody` | 0 |
//! | 1, 2 | `bogie1` (front), `bogie2` | 6, 12 |
//! | 3, 4 | `rod1`, `rod2` (traction rods of bogie 1, 2) | 18, 24 |
//! | 5..=8 | `motor1` .. `motor4` (motor of wheelset 1..4) | 30, 36, 42, 48 |
//! | 9..=12 | `wheelset1` (front) .. `wheelset4` | 54, 60, 66, 72 |
//!
//! For a wheelset the pitch DOF is the **spin perturbation** about the nominal rolling
//! Ω = V/r₀ (positive about +y, the sense of forward rolling).
//! Then, only for flexible wheelsets, the modal coordinates: wheelset 1's modes, then
//! wheelset 2's, ... (unit modal mass, stiffness ω², damping 2ζω), from DOF 78.
//! Then one DOF (x) per wagon. [`WheelsetDofs`] carries all the indices.
//!
//! # Elements
//!
//! Every suspension is a linear spring-damper acting in x, y, z (optionally about x, y,
//! z) between two attachment points; the displacement of a point p of body b is
//! `u = u_b + θ_b × (p − g_b)` (small rotations), plus on a flexible wheelset
//! `Σ_k (ψ_k(P) + ψ_k^rot(P) × (p − P)) q_k` with P the nearest modal point (journal for
//! the primary springs, gear seat for the motor bearings). K = Σ Gᵀ k G, C = Σ Gᵀ c G
//! with G the relative-displacement Jacobian (this is where the modal coupling of the
//! journals and the gear seat enters K and C).

use nalgebra::{DMatrix, DVector};
use polywear_common::{ParamError, Side, GRAVITY_M_S2};

use crate::error::VehicleError;
use crate::modal::{ModalSet, WheelsetPoint};
use crate::params::{LocomotiveParams, WheelsetParams};

/// Number of rigid 6-DOF bodies of the locomotive.
pub const N_BODIES: usize = 13;
/// Number of rigid DOFs of the locomotive (13 bodies × 6).
pub const N_RIGID_DOF: usize = 78;
/// Offsets of the six rigid DOFs of a body.
pub const DOF_X: usize = 0;
/// Lateral DOF offset.
pub const DOF_Y: usize = 1;
/// Vertical DOF offset.
pub const DOF_Z: usize = 2;
/// Roll DOF offset (about x).
pub const DOF_ROLL: usize = 3;
/// Pitch DOF offset (about y); the spin perturbation for a wheelset.
pub const DOF_PITCH: usize = 4;
/// Yaw DOF offset (about z).
pub const DOF_YAW: usize = 5;

const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// One rigid body (or wagon) of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInfo {
    /// Name (`carbody`, `bogie1`, `rod1`, `motor1`, `wheelset1`, `wagon1`, ...).
    pub name: String,
    /// Index of its first DOF.
    pub first_dof: usize,
    /// Number of DOFs (6, or 1 for a wagon).
    pub n_dof: usize,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Nominal position of its centre of gravity in the vehicle frame (origin on the rail
    /// plane under the carbody centre), m.
    pub cg_m: [f64; 3],
}

/// One flexible mode of one wheelset inside the model.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeDofs {
    /// The modal coordinate's DOF index.
    pub dof: usize,
    /// Natural frequency (free-free), Hz.
    pub frequency_hz: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
    /// Name of the mode.
    pub name: String,
    /// Mass-normalised shapes at the [`WheelsetPoint`]s (indexed by `index()`),
    /// `[ux, uy, uz, rx, ry, rz]`.
    pub shapes: [[f64; 6]; 5],
}

/// Where a wheelset's DOFs are, and what the dynamics needs to know about it.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelsetDofs {
    /// Index of its first rigid DOF; the six are `[x, y, z, roll, spin perturbation, yaw]`.
    pub rigid_dof: usize,
    /// Longitudinal position of the wheelset centre in the vehicle frame, m
    /// (wheelset 1 leads, largest x).
    pub x_m: f64,
    /// Nominal rolling radius r₀, m.
    pub rolling_radius_m: f64,
    /// Semi-distance of the nominal rolling circles b, m.
    pub rolling_semi_distance_m: f64,
    /// Mass of the wheelset, kg.
    pub mass_kg: f64,
    /// Spin (polar) inertia, kg m².
    pub spin_inertia_kg_m2: f64,
    /// Positions of the [`WheelsetPoint`]s relative to the wheelset centre, m:
    /// wheels `(0, ±b, −r₀)`, journals `(0, ±d_j, 0)`, gear `(0, y_gear, 0)`.
    pub point_offsets_m: [[f64; 3]; 5],
    /// Flexible modes (empty for a rigid wheelset).
    pub modes: Vec<ModeDofs>,
    /// Index of the body in [`VehicleModel::bodies`].
    pub body: usize,
    /// Index of its motor's body.
    pub motor_body: usize,
}

impl WheelsetDofs {
    /// Position of a point relative to the wheelset centre, m.
    pub fn point_offset(&self, p: WheelsetPoint) -> [f64; 3] {
        self.point_offsets_m[p.index()]
    }
}

/// Vertical (and weak horizontal) support of every wheel by a linear spring at its
/// nominal contact point, for [`VehicleModel::static_equilibrium`].
#[derive(Clone, Debug, PartialEq)]
pub struct WheelSupport {
    /// Vertical stiffness per wheel, N/m (e.g. the linearised Hertz spring in series
    /// with the track's receptance at 0 Hz).
    pub vertical_n_per_m: f64,
    /// Lateral stiffness per wheel, N/m (only to fix the free lateral motion).
    pub lateral_n_per_m: f64,
    /// Longitudinal stiffness per wheel, N/m (only to fix the free longitudinal motion).
    pub longitudinal_n_per_m: f64,
    /// Torsional restraint of each wheelset's spin DOF, N m/rad (a held brake: without
    /// it, rolling — translation with spin — is a free mechanism).
    pub spin_nm_per_rad: f64,
}

impl Default for WheelSupport {
    /// 1e8 N/m vertically (a ballasted track per wheel, parameters.md §9), 1e7 N/m
    /// horizontally, 4e6 N m/rad on the spin (≈ 1e7 N/m × r₀²) \[E\].
    fn default() -> Self {
        WheelSupport {
            vertical_n_per_m: 1e8,
            lateral_n_per_m: 1e7,
            longitudinal_n_per_m: 1e7,
            spin_nm_per_rad: 4e6,
        }
    }
}

/// The settled state under gravity (and the constant traction torques).
#[derive(Clone, Debug, PartialEq)]
pub struct StaticState {
    /// Displacement of every DOF, m or rad.
    pub displacement: Vec<f64>,
    /// Vertical wheel load (support reaction, positive in compression) per wheelset,
    /// `[left, right]`, N.
    pub wheel_loads_n: Vec<[f64; 2]>,
}

/// A spring-damper element, kept for inspection.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementInfo {
    /// Name, e.g. `primary.1l`.
    pub name: String,
    /// Translational stiffness x, y, z, N/m.
    pub stiffness_n_per_m: [f64; 3],
    /// Translational damping, N s/m.
    pub damping_ns_per_m: [f64; 3],
}

/// The linear multibody model: `M ẍ + C ẋ + K x = f_const + f_ext`, with `M` diagonal.
///
/// `x` is the displacement from the nominal (unloaded, undeformed) configuration, so the
/// static state under gravity is `K x = f_const` plus whatever supports the wheels.
#[derive(Clone, Debug)]
pub struct VehicleModel {
    /// Number of DOFs.
    pub n_dof: usize,
    /// Diagonal mass per DOF, kg or kg m² (1 for modal coordinates).
    pub mass: Vec<f64>,
    /// 1 / mass.
    pub inv_mass: Vec<f64>,
    /// Stiffness, dense row-major n × n.
    pub stiffness: Vec<f64>,
    /// Damping, dense row-major n × n.
    pub damping: Vec<f64>,
    /// Gravity per DOF (−m g on the z DOFs), N.
    pub gravity_force: Vec<f64>,
    /// Constant force per DOF: gravity plus the traction/braking torques
    /// (wheelset spin +T, its motor's pitch −T), N or N m.
    pub constant_force: Vec<f64>,
    /// Name of each DOF, e.g. `wheelset1.z`, `wheelset1.mode3`, `wagon1.x`.
    pub dof_names: Vec<String>,
    /// Names of the bodies (as [`BodyInfo::name`]).
    pub body_names: Vec<String>,
    /// The bodies.
    pub bodies: Vec<BodyInfo>,
    /// The four wheelsets, front first.
    pub wheelsets: Vec<WheelsetDofs>,
    /// The suspension elements.
    pub elements: Vec<ElementInfo>,
    // Compressed rows of K and C (union pattern).
    row_ptr: Vec<usize>,
    col: Vec<usize>,
    kval: Vec<f64>,
    cval: Vec<f64>,
}

/// A 6-row sparse Jacobian of a point: rows ux, uy, uz, rx, ry, rz.
type PointJac = [Vec<(usize, f64)>; 6];

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// How an element end is attached.
#[derive(Clone, Copy)]
enum Attach {
    /// A rigid body (index) at a global nominal point.
    Body(usize, [f64; 3]),
    /// A wheelset (index into wheelsets) at a global nominal point, flexible through the
    /// shapes at the given modal point.
    Wheelset(usize, WheelsetPoint, [f64; 3]),
    /// The x DOF of a body only (wagon chain).
    XOnly(usize),
}

struct Builder {
    bodies: Vec<BodyInfo>,
    wheelsets: Vec<WheelsetDofs>,
    n: usize,
    k: Vec<f64>,
    c: Vec<f64>,
    elements: Vec<ElementInfo>,
}

fn rigid_jac(body: &BodyInfo, p: [f64; 3]) -> PointJac {
    let r = sub(p, body.cg_m);
    let d = body.first_dof;
    // u = u_b + θ × r:  ux = x + θy rz − θz ry ; uy = y + θz rx − θx rz ; uz = z + θx ry − θy rx
    [
        vec![(d, 1.0), (d + 4, r[2]), (d + 5, -r[1])],
        vec![(d + 1, 1.0), (d + 5, r[0]), (d + 3, -r[2])],
        vec![(d + 2, 1.0), (d + 3, r[1]), (d + 4, -r[0])],
        vec![(d + 3, 1.0)],
        vec![(d + 4, 1.0)],
        vec![(d + 5, 1.0)],
    ]
}

fn flex_jac(ws: &WheelsetDofs, point: WheelsetPoint, offset: [f64; 3], jac: &mut PointJac) {
    for m in &ws.modes {
        let s = &m.shapes[point.index()];
        let rot = [s[3], s[4], s[5]];
        let extra = cross(rot, offset);
        for i in 0..3 {
            let v = s[i] + extra[i];
            if v != 0.0 {
                jac[i].push((m.dof, v));
            }
            if rot[i] != 0.0 {
                jac[3 + i].push((m.dof, rot[i]));
            }
        }
    }
}

impl Builder {
    fn jac(&self, a: Attach) -> PointJac {
        match a {
            Attach::Body(b, p) => rigid_jac(&self.bodies[b], p),
            Attach::Wheelset(w, point, p) => {
                let ws = &self.wheelsets[w];
                let body = &self.bodies[ws.body];
                let mut j = rigid_jac(body, p);
                let pp = ws.point_offset(point);
                let nominal = [
                    body.cg_m[0] + pp[0],
                    body.cg_m[1] + pp[1],
                    body.cg_m[2] + pp[2],
                ];
                flex_jac(ws, point, sub(p, nominal), &mut j);
                j
            }
            Attach::XOnly(b) => [
                vec![(self.bodies[b].first_dof, 1.0)],
                vec![],
                vec![],
                vec![],
                vec![],
                vec![],
            ],
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn element(
        &mut self,
        name: String,
        a: Attach,
        b: Attach,
        k: [f64; 3],
        c: [f64; 3],
        k_rot: [f64; 3],
        c_rot: [f64; 3],
    ) {
        let ja = self.jac(a);
        let jb = self.jac(b);
        let n = self.n;
        let mut g = vec![0.0; n];
        for row in 0..6 {
            let (kk, cc) = if row < 3 {
                (k[row], c[row])
            } else {
                (k_rot[row - 3], c_rot[row - 3])
            };
            if kk == 0.0 && cc == 0.0 {
                continue;
            }
            g.iter_mut().for_each(|v| *v = 0.0);
            for &(d, v) in &jb[row] {
                g[d] += v;
            }
            for &(d, v) in &ja[row] {
                g[d] -= v;
            }
            let nz: Vec<(usize, f64)> = g
                .iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(i, v)| (i, *v))
                .collect();
            for &(i, gi) in &nz {
                for &(j, gj) in &nz {
                    self.k[i * n + j] += kk * gi * gj;
                    self.c[i * n + j] += cc * gi * gj;
                }
            }
        }
        self.elements.push(ElementInfo {
            name,
            stiffness_n_per_m: k,
            damping_ns_per_m: c,
        });
    }
}

impl VehicleModel {
    /// The locomotive with rigid wheelsets (Model-II).
    pub fn rigid(loco: &LocomotiveParams, ws: &WheelsetParams) -> Result<Self, VehicleError> {
        Self::build(loco, ws, None)
    }

    /// The locomotive with flexible wheelsets described by `modes` (the same set for all
    /// four), truncated at `ws.max_mode_frequency_hz` (Model-I and -III).
    ///
    /// Notes: the rigid DOFs keep the mass and inertias of `[vehicle] wheelset` (2 800 kg
    /// incl. axle boxes) while the modes carry the FE (or file) mass distribution
    /// (2 683 kg for the built-in default). The motor's axle-hung bearings act at the gear
    /// seat ± `motor_bearing_semi_span_m`, through the gear-seat shapes (translation +
    /// rotation × offset), so the 2.5 t motor takes part in the axle's bending: inside the
    /// vehicle the free-free 81.0 Hz first bending appears near 67 Hz in the vertical
    /// contact receptance (wheels on 1e8 N/m), the 132.5 Hz umbrella mode near 135 Hz.
    pub fn flexible(
        loco: &LocomotiveParams,
        ws: &WheelsetParams,
        modes: &ModalSet,
    ) -> Result<Self, VehicleError> {
        Self::build(loco, ws, Some(modes))
    }

    fn build(
        loco: &LocomotiveParams,
        wsp: &WheelsetParams,
        modes: Option<&ModalSet>,
    ) -> Result<Self, VehicleError> {
        loco.validate()?;
        wsp.validate()?;
        let g = &loco.geometry;
        if wsp.journal_semi_distance_m <= wsp.rolling_circle_semi_distance_m {
            return Err(ParamError::new(
                "wheelset.journal_semi_distance_m",
                wsp.journal_semi_distance_m,
                format!(
                    "> rolling_circle_semi_distance_m = {}",
                    wsp.rolling_circle_semi_distance_m
                ),
            )
            .into());
        }
        let r0 = wsp.rolling_radius_m();
        let lc = g.bogie_semi_distance_m;
        let lt = g.semi_wheelbase_m;
        let bogie_x = [lc, -lc];
        let ws_x = [lc + lt, lc - lt, -lc + lt, -lc - lt];

        let mut bodies: Vec<BodyInfo> = Vec::new();
        let mut inertias: Vec<[f64; 3]> = Vec::new();
        let mut push = |name: String, mass: f64, inertia: [f64; 3], cg: [f64; 3]| {
            let first = bodies.len() * 6;
            bodies.push(BodyInfo {
                name,
                first_dof: first,
                n_dof: 6,
                mass_kg: mass,
                cg_m: cg,
            });
            inertias.push(inertia);
        };
        push(
            "carbody".into(),
            loco.carbody.mass_kg,
            loco.carbody.inertia_kg_m2,
            [0.0, 0.0, g.carbody_cg_height_m],
        );
        for (i, xb) in bogie_x.iter().enumerate() {
            push(
                format!("bogie{}", i + 1),
                loco.bogie.mass_kg,
                loco.bogie.inertia_kg_m2,
                [*xb, 0.0, g.bogie_cg_height_m],
            );
        }
        let mut rod_ends = Vec::new();
        for (i, xb) in bogie_x.iter().enumerate() {
            let s = xb.signum();
            let pb = [*xb, 0.0, g.traction_rod_height_m];
            let pc = [
                *xb - s * g.traction_rod_length_m,
                0.0,
                g.traction_rod_height_m,
            ];
            let cg = [0.5 * (pb[0] + pc[0]), 0.0, g.traction_rod_height_m];
            push(
                format!("rod{}", i + 1),
                loco.traction_rod.mass_kg,
                loco.traction_rod.inertia_kg_m2,
                cg,
            );
            rod_ends.push((pb, pc));
        }
        let mut motor_dir = [0.0; 4];
        for j in 0..4 {
            let s = (bogie_x[j / 2] - ws_x[j]).signum();
            motor_dir[j] = s;
            push(
                format!("motor{}", j + 1),
                loco.motor.mass_kg,
                loco.motor.inertia_kg_m2,
                [ws_x[j] + s * g.motor_cg_offset_m, 0.0, r0],
            );
        }
        for (j, x) in ws_x.iter().enumerate() {
            push(
                format!("wheelset{}", j + 1),
                loco.wheelset.mass_kg,
                loco.wheelset.inertia_kg_m2,
                [*x, 0.0, r0],
            );
        }
        debug_assert_eq!(bodies.len(), N_BODIES);

        // Modal DOFs.
        let kept: Vec<crate::modal::Mode> = match modes {
            Some(set) => set.truncated(wsp.max_mode_frequency_hz).modes,
            None => Vec::new(),
        };
        let mut n = N_RIGID_DOF;
        let b = wsp.rolling_circle_semi_distance_m;
        let dj = wsp.journal_semi_distance_m;
        let mut wheelsets = Vec::new();
        for (j, x) in ws_x.iter().enumerate() {
            let body = 9 + j;
            let mut mds = Vec::new();
            for m in &kept {
                mds.push(ModeDofs {
                    dof: n,
                    frequency_hz: m.frequency_hz,
                    damping_ratio: m.damping_ratio.unwrap_or(wsp.modal_damping_ratio),
                    name: m.name.clone(),
                    shapes: m.shapes,
                });
                n += 1;
            }
            wheelsets.push(WheelsetDofs {
                rigid_dof: bodies[body].first_dof,
                x_m: *x,
                rolling_radius_m: r0,
                rolling_semi_distance_m: b,
                mass_kg: loco.wheelset.mass_kg,
                spin_inertia_kg_m2: loco.wheelset.inertia_kg_m2[1],
                point_offsets_m: [
                    [0.0, b, -r0],
                    [0.0, -b, -r0],
                    [0.0, dj, 0.0],
                    [0.0, -dj, 0.0],
                    [0.0, wsp.gear_position_m, 0.0],
                ],
                modes: mds,
                body,
                motor_body: 5 + j,
            });
        }
        // Wagons.
        let n_wagons = loco.wagons.count;
        for w in 0..n_wagons {
            bodies.push(BodyInfo {
                name: format!("wagon{}", w + 1),
                first_dof: n,
                n_dof: 1,
                mass_kg: loco.wagons.mass_kg,
                cg_m: [0.0; 3],
            });
            n += 1;
        }

        let mut bld = Builder {
            bodies,
            wheelsets,
            n,
            k: vec![0.0; n * n],
            c: vec![0.0; n * n],
            elements: Vec::new(),
        };
        // Modal stiffness and damping.
        for w in 0..4 {
            for m in &bld.wheelsets[w].modes {
                let om = 2.0 * std::f64::consts::PI * m.frequency_hz;
                bld.k[m.dof * n + m.dof] += om * om;
                bld.c[m.dof * n + m.dof] += 2.0 * m.damping_ratio * om;
            }
        }
        let z3 = [0.0; 3];
        // Primary suspension: bogie frame ↔ wheelset journal, per axle box.
        for (j, x) in ws_x.iter().enumerate() {
            for side in Side::BOTH {
                let p = [*x, side.sign() * g.primary_lateral_semi_span_m, r0];
                bld.element(
                    format!("primary.{}{}", j + 1, side.letter()),
                    Attach::Body(1 + j / 2, p),
                    Attach::Wheelset(j, WheelsetPoint::journal(side), p),
                    loco.primary.stiffness_n_per_m,
                    loco.primary.damping_ns_per_m,
                    z3,
                    z3,
                );
            }
        }
        // Secondary suspension: carbody ↔ bogie frame, 4 flexicoils per bogie.
        for (i, xb) in bogie_x.iter().enumerate() {
            for side in Side::BOTH {
                for (l, sl) in [1.0, -1.0].iter().enumerate() {
                    let p = [
                        xb + sl * g.secondary_longitudinal_semi_span_m,
                        side.sign() * g.secondary_lateral_semi_span_m,
                        g.secondary_height_m,
                    ];
                    bld.element(
                        format!("secondary.{}{}{}", i + 1, side.letter(), l + 1),
                        Attach::Body(0, p),
                        Attach::Body(1 + i, p),
                        loco.secondary.stiffness_n_per_m,
                        loco.secondary.damping_ns_per_m,
                        z3,
                        z3,
                    );
                }
            }
        }
        // Traction rods: bogie ↔ rod ↔ carbody, a bushing at each end.
        let kt = loco.traction_rod_bushing_torsion_nm_per_rad;
        for (i, (pb, pc)) in rod_ends.iter().enumerate() {
            bld.element(
                format!("rod{}.bogie", i + 1),
                Attach::Body(1 + i, *pb),
                Attach::Body(3 + i, *pb),
                loco.traction_rod_bushing.stiffness_n_per_m,
                loco.traction_rod_bushing.damping_ns_per_m,
                [kt, 0.0, 0.0],
                z3,
            );
            bld.element(
                format!("rod{}.carbody", i + 1),
                Attach::Body(0, *pc),
                Attach::Body(3 + i, *pc),
                loco.traction_rod_bushing.stiffness_n_per_m,
                loco.traction_rod_bushing.damping_ns_per_m,
                [kt, 0.0, 0.0],
                z3,
            );
        }
        // Motors: nose suspender to the bogie frame, two axle-hung bearings on the axle.
        for (j, x) in ws_x.iter().enumerate() {
            let s = motor_dir[j];
            let pn = [x + s * g.motor_nose_offset_m, 0.0, r0];
            bld.element(
                format!("motor{}.nose", j + 1),
                Attach::Body(1 + j / 2, pn),
                Attach::Body(5 + j, pn),
                loco.motor_nose.stiffness_n_per_m,
                loco.motor_nose.damping_ns_per_m,
                z3,
                z3,
            );
            for (l, sl) in [1.0, -1.0].iter().enumerate() {
                let p = [
                    *x,
                    wsp.gear_position_m + sl * g.motor_bearing_semi_span_m,
                    r0,
                ];
                bld.element(
                    format!("motor{}.bearing{}", j + 1, l + 1),
                    Attach::Wheelset(j, WheelsetPoint::Gear, p),
                    Attach::Body(5 + j, p),
                    loco.motor_bearing.stiffness_n_per_m,
                    loco.motor_bearing.damping_ns_per_m,
                    z3,
                    z3,
                );
            }
        }
        // Wagons: carbody x ↔ wagon1 x ↔ wagon2 x ...
        for w in 0..n_wagons {
            let a = if w == 0 {
                Attach::XOnly(0)
            } else {
                Attach::XOnly(N_BODIES + w - 1)
            };
            bld.element(
                format!("coupler{}", w + 1),
                a,
                Attach::XOnly(N_BODIES + w),
                [loco.wagons.coupler_stiffness_n_per_m, 0.0, 0.0],
                [loco.wagons.coupler_damping_ns_per_m, 0.0, 0.0],
                z3,
                z3,
            );
        }

        // Mass, names, gravity.
        let mut mass = vec![0.0; n];
        let mut dof_names = vec![String::new(); n];
        let mut gravity = vec![0.0; n];
        for (bi, body) in bld.bodies.iter().enumerate() {
            if body.n_dof == 6 {
                for a in 0..6 {
                    let d = body.first_dof + a;
                    mass[d] = if a < 3 {
                        body.mass_kg
                    } else {
                        inertias[bi][a - 3]
                    };
                    let axis = if body.name.starts_with("wheelset") && a == DOF_PITCH {
                        "spin"
                    } else {
                        AXES[a]
                    };
                    dof_names[d] = format!("{}.{}", body.name, axis);
                }
                gravity[body.first_dof + DOF_Z] = -body.mass_kg * GRAVITY_M_S2;
            } else {
                mass[body.first_dof] = body.mass_kg;
                dof_names[body.first_dof] = format!("{}.x", body.name);
            }
        }
        for (j, w) in bld.wheelsets.iter().enumerate() {
            for (k, m) in w.modes.iter().enumerate() {
                mass[m.dof] = 1.0;
                dof_names[m.dof] = format!("wheelset{}.mode{}", j + 1, k + 1);
            }
        }
        // Flexible modes get no gravity load: mass-normalised free-free modes are
        // M-orthogonal to the rigid translation, so φᵀ M g = 0.
        let mut constant = gravity.clone();
        for (j, w) in bld.wheelsets.iter().enumerate() {
            let t = loco.traction_torque_nm[j];
            constant[w.rigid_dof + DOF_PITCH] += t;
            constant[bld.bodies[w.motor_body].first_dof + DOF_PITCH] -= t;
        }

        // Symmetrise against round-off, then the compressed rows.
        for i in 0..n {
            for j in 0..i {
                let a = 0.5 * (bld.k[i * n + j] + bld.k[j * n + i]);
                bld.k[i * n + j] = a;
                bld.k[j * n + i] = a;
                let c = 0.5 * (bld.c[i * n + j] + bld.c[j * n + i]);
                bld.c[i * n + j] = c;
                bld.c[j * n + i] = c;
            }
        }
        let mut row_ptr = vec![0usize; n + 1];
        let mut col = Vec::new();
        let mut kval = Vec::new();
        let mut cval = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (kk, cc) = (bld.k[i * n + j], bld.c[i * n + j]);
                if kk != 0.0 || cc != 0.0 {
                    col.push(j);
                    kval.push(kk);
                    cval.push(cc);
                }
            }
            row_ptr[i + 1] = col.len();
        }
        let inv_mass = mass.iter().map(|m| 1.0 / m).collect();
        let body_names = bld.bodies.iter().map(|b| b.name.clone()).collect();
        Ok(VehicleModel {
            n_dof: n,
            mass,
            inv_mass,
            stiffness: bld.k,
            damping: bld.c,
            gravity_force: gravity,
            constant_force: constant,
            dof_names,
            body_names,
            bodies: bld.bodies,
            wheelsets: bld.wheelsets,
            elements: bld.elements,
            row_ptr,
            col,
            kval,
            cval,
        })
    }

    /// The model a scenario asks for: flexible wheelsets (modes from
    /// `ws.modes_file` or the built-in FE model, see [`crate::wheelset_modes`]) when
    /// `flexible_wheelsets` (Model-I, -III), rigid ones otherwise (Model-II).
    pub fn from_params(
        loco: &LocomotiveParams,
        ws: &WheelsetParams,
        flexible_wheelsets: bool,
    ) -> Result<Self, VehicleError> {
        if flexible_wheelsets {
            let set = crate::wheelset_modes(ws)?;
            Self::flexible(loco, ws, &set)
        } else {
            Self::rigid(loco, ws)
        }
    }

    /// Whether the wheelsets carry flexible modes.
    pub fn is_flexible(&self) -> bool {
        self.wheelsets.iter().any(|w| !w.modes.is_empty())
    }

    /// Number of stored non-zeros of the union pattern of K and C.
    pub fn n_nonzeros(&self) -> usize {
        self.col.len()
    }

    /// Accelerations `a = M⁻¹ (f_ext + f_const − K x − C v)` (sparse rows, no allocation).
    /// `f_ext` holds the generalized external forces (contact), e.g. accumulated with
    /// [`VehicleModel::generalized_force_at`]. All slices have length `n_dof`.
    pub fn accelerations(&self, x: &[f64], v: &[f64], f_ext: &[f64], a: &mut [f64]) {
        let n = self.n_dof;
        assert!(x.len() == n && v.len() == n && f_ext.len() == n && a.len() == n);
        for i in 0..n {
            let (lo, hi) = (self.row_ptr[i], self.row_ptr[i + 1]);
            let mut s = f_ext[i] + self.constant_force[i];
            for ((&j, &k), &c) in self.col[lo..hi]
                .iter()
                .zip(&self.kval[lo..hi])
                .zip(&self.cval[lo..hi])
            {
                s -= k * x[j] + c * v[j];
            }
            a[i] = s * self.inv_mass[i];
        }
    }

    /// Add to `out` (length `n_dof`) the generalized forces of a force `force` \[N\] and a
    /// moment `moment` [N m] (track frame) acting on wheelset `wheelset` at the point
    /// `point` displaced by `position_offset` \[m\] (e.g. the actual contact point relative
    /// to the nominal one). Rigid part: force on x, y, z, moment `M + r × F` on roll,
    /// spin, yaw with r from the wheelset centre; flexible part:
    /// `f_k += ψ_k(P)·F + ψ_k^rot(P)·(M + o × F)` (the offset o moves rigidly with the
    /// point's rotation). No allocation.
    pub fn generalized_force_at(
        &self,
        wheelset: usize,
        point: WheelsetPoint,
        position_offset: [f64; 3],
        force: [f64; 3],
        moment: [f64; 3],
        out: &mut [f64],
    ) {
        let ws = &self.wheelsets[wheelset];
        let p0 = ws.point_offset(point);
        let r = [
            p0[0] + position_offset[0],
            p0[1] + position_offset[1],
            p0[2] + position_offset[2],
        ];
        let d = ws.rigid_dof;
        let rf = cross(r, force);
        for i in 0..3 {
            out[d + i] += force[i];
            out[d + 3 + i] += moment[i] + rf[i];
        }
        if ws.modes.is_empty() {
            return;
        }
        let of = cross(position_offset, force);
        let mo = [moment[0] + of[0], moment[1] + of[1], moment[2] + of[2]];
        let pi = point.index();
        for m in &ws.modes {
            let s = &m.shapes[pi];
            out[m.dof] += s[0] * force[0]
                + s[1] * force[1]
                + s[2] * force[2]
                + s[3] * mo[0]
                + s[4] * mo[1]
                + s[5] * mo[2];
        }
    }

    /// Displacement and velocity (track frame, m and m/s) of the material point at
    /// `point` + `offset` of wheelset `wheelset`: rigid small-rotation kinematics plus
    /// the flexible part `Σ (ψ_k + ψ_k^rot × offset) q_k`. The nominal rolling is not
    /// included (only the spin perturbation). No allocation.
    pub fn point_kinematics(
        &self,
        x: &[f64],
        v: &[f64],
        wheelset: usize,
        point: WheelsetPoint,
        offset: [f64; 3],
    ) -> ([f64; 3], [f64; 3]) {
        let ws = &self.wheelsets[wheelset];
        let p0 = ws.point_offset(point);
        let r = [p0[0] + offset[0], p0[1] + offset[1], p0[2] + offset[2]];
        let d = ws.rigid_dof;
        let th = [x[d + 3], x[d + 4], x[d + 5]];
        let om = [v[d + 3], v[d + 4], v[d + 5]];
        let a = cross(th, r);
        let b = cross(om, r);
        let mut u = [x[d] + a[0], x[d + 1] + a[1], x[d + 2] + a[2]];
        let mut w = [v[d] + b[0], v[d + 1] + b[1], v[d + 2] + b[2]];
        let pi = point.index();
        for m in &ws.modes {
            let s = &m.shapes[pi];
            let e = cross([s[3], s[4], s[5]], offset);
            let (q, qd) = (x[m.dof], v[m.dof]);
            for i in 0..3 {
                let c = s[i] + e[i];
                u[i] += c * q;
                w[i] += c * qd;
            }
        }
        (u, w)
    }

    /// The flexible part only at a modal point: `(Σ ψ_k q_k, Σ ψ_k q̇_k)`, six components
    /// `[ux, uy, uz, rx, ry, rz]` each (zeros for a rigid wheelset). This is
    /// `u_fw` of seed Eq. 4 and the flexible tread velocity of Eqs. 5–6. No allocation.
    pub fn flexible_point_motion(
        &self,
        x: &[f64],
        v: &[f64],
        wheelset: usize,
        point: WheelsetPoint,
    ) -> ([f64; 6], [f64; 6]) {
        let mut u = [0.0; 6];
        let mut w = [0.0; 6];
        let pi = point.index();
        for m in &self.wheelsets[wheelset].modes {
            let s = &m.shapes[pi];
            for i in 0..6 {
                u[i] += s[i] * x[m.dof];
                w[i] += s[i] * v[m.dof];
            }
        }
        (u, w)
    }

    /// Dense row-major n × n stiffness of supporting every wheel by linear springs at its
    /// nominal contact point (and the spin restraint), as used by
    /// [`VehicleModel::static_equilibrium`].
    pub fn support_stiffness(&self, support: &WheelSupport) -> Vec<f64> {
        let n = self.n_dof;
        let mut ks = vec![0.0; n * n];
        let kd = [
            support.longitudinal_n_per_m,
            support.lateral_n_per_m,
            support.vertical_n_per_m,
        ];
        let mut g = vec![0.0; n];
        for w in 0..self.wheelsets.len() {
            let d = self.wheelsets[w].rigid_dof + DOF_PITCH;
            ks[d * n + d] += support.spin_nm_per_rad;
            for side in Side::BOTH {
                for (dir, kk) in kd.iter().enumerate() {
                    if *kk == 0.0 {
                        continue;
                    }
                    self.point_row(w, WheelsetPoint::wheel(side), dir, &mut g);
                    for i in 0..n {
                        if g[i] == 0.0 {
                            continue;
                        }
                        for j in 0..n {
                            ks[i * n + j] += kk * g[i] * g[j];
                        }
                    }
                }
            }
        }
        ks
    }

    /// The wheelset's inverse cross mass between two of its points: the acceleration along
    /// unit direction `b.2` at point `b.0` (displaced by `b.1`, m) per unit force along `a.2`
    /// at point `a.0` (displaced by `a.1`), `J_b M⁻¹ J_aᵀ` over the wheelset's rigid and
    /// modal coordinates (the mass matrix is diagonal; the rows are those of
    /// [`VehicleModel::generalized_force_at`]), 1/kg. Symmetric in `a` and `b`. What the
    /// implicit rail-head creep correction needs of the wheel, as
    /// `TrackModel::cross_inverse_mass` of the rail. No allocation.
    pub fn wheelset_cross_inverse_mass(
        &self,
        wheelset: usize,
        a: (WheelsetPoint, [f64; 3], [f64; 3]),
        b: (WheelsetPoint, [f64; 3], [f64; 3]),
    ) -> f64 {
        let ws = &self.wheelsets[wheelset];
        let d = ws.rigid_dof;
        // rigid rows: the force on x, y, z and the moment r × e on roll, spin, yaw
        let rigid = |(p, o, e): (WheelsetPoint, [f64; 3], [f64; 3])| {
            let p0 = ws.point_offset(p);
            let r = [p0[0] + o[0], p0[1] + o[1], p0[2] + o[2]];
            let m = cross(r, e);
            [e[0], e[1], e[2], m[0], m[1], m[2]]
        };
        let (ga, gb) = (rigid(a), rigid(b));
        let mut w: f64 = (0..6).map(|i| ga[i] * gb[i] * self.inv_mass[d + i]).sum();
        // modal rows: ψ_k(P)·e + ψ_k^rot(P)·(o × e)
        let (oa, ob) = (cross(a.1, a.2), cross(b.1, b.2));
        let row = |s: &[f64; 6], e: [f64; 3], mo: [f64; 3]| {
            s[0] * e[0] + s[1] * e[1] + s[2] * e[2] + s[3] * mo[0] + s[4] * mo[1] + s[5] * mo[2]
        };
        w += ws
            .modes
            .iter()
            .map(|m| {
                row(&m.shapes[a.0.index()], a.2, oa)
                    * row(&m.shapes[b.0.index()], b.2, ob)
                    * self.inv_mass[m.dof]
            })
            .sum::<f64>();
        w
    }

    /// The row of the displacement Jacobian of a wheelset point in direction `dir`
    /// (0 = x, 1 = y, 2 = z), written into `g` (length `n_dof`).
    pub fn point_row(&self, wheelset: usize, point: WheelsetPoint, dir: usize, g: &mut [f64]) {
        g.iter_mut().for_each(|v| *v = 0.0);
        let mut f = [0.0; 3];
        f[dir] = 1.0;
        // By virtual work the generalized force of a unit force is the Jacobian row.
        self.generalized_force_at(wheelset, point, [0.0; 3], f, [0.0; 3], g);
    }

    /// Static equilibrium under the constant forces (gravity and traction torques) with
    /// every wheel supported by `support` at its nominal contact point: solves
    /// `(K + K_s) x = f_const` and returns `x` and the vertical wheel loads. Start the
    /// dynamics from this `x` (zero velocity) so that it begins settled.
    pub fn static_equilibrium(&self, support: &WheelSupport) -> Result<StaticState, VehicleError> {
        for (k, v) in [
            ("vertical_n_per_m", support.vertical_n_per_m),
            ("lateral_n_per_m", support.lateral_n_per_m),
            ("longitudinal_n_per_m", support.longitudinal_n_per_m),
            ("spin_nm_per_rad", support.spin_nm_per_rad),
        ] {
            polywear_common::check_positive(k, v)?;
        }
        let n = self.n_dof;
        let ks = self.support_stiffness(support);
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = self.stiffness[i * n + j] + ks[i * n + j];
            }
        }
        let rhs = DVector::from_column_slice(&self.constant_force);
        let chol = a.clone().cholesky().ok_or_else(|| {
            VehicleError::Singular(
                "K + support is not positive definite (a free mechanism?)".into(),
            )
        })?;
        let xs = chol.solve(&rhs);
        let x: Vec<f64> = xs.iter().copied().collect();
        let zero = vec![0.0; n];
        let mut loads = Vec::new();
        for w in 0..self.wheelsets.len() {
            let mut lr = [0.0; 2];
            for side in Side::BOTH {
                let (u, _) =
                    self.point_kinematics(&x, &zero, w, WheelsetPoint::wheel(side), [0.0; 3]);
                lr[side.index()] = -support.vertical_n_per_m * u[2];
            }
            loads.push(lr);
        }
        Ok(StaticState {
            displacement: x,
            wheel_loads_n: loads,
        })
    }

    /// Undamped natural modes of `(M, K + K_s)` with the DOFs in `fixed` held at zero and
    /// the wheels optionally supported: `(frequency_hz, shape)` ascending, each shape of
    /// length `n_dof` (zeros at the fixed DOFs), normalised to unit Euclidean norm of
    /// `M^1/2 φ`. Dense eigen-solve: for tests and checks, not per step.
    pub fn natural_modes(
        &self,
        fixed: &[usize],
        support: Option<&WheelSupport>,
    ) -> Vec<(f64, Vec<f64>)> {
        let n = self.n_dof;
        let ks = support.map(|s| self.support_stiffness(s));
        let free: Vec<usize> = (0..n).filter(|i| !fixed.contains(i)).collect();
        let m = free.len();
        let mut a = DMatrix::<f64>::zeros(m, m);
        for (ii, &i) in free.iter().enumerate() {
            for (jj, &j) in free.iter().enumerate() {
                let mut k = self.stiffness[i * n + j];
                if let Some(ks) = &ks {
                    k += ks[i * n + j];
                }
                a[(ii, jj)] = k / (self.mass[i] * self.mass[j]).sqrt();
            }
        }
        let eig = a.symmetric_eigen();
        let mut out: Vec<(f64, Vec<f64>)> = (0..m)
            .map(|c| {
                let lam = eig.eigenvalues[c].max(0.0);
                let mut shape = vec![0.0; n];
                for (ii, &i) in free.iter().enumerate() {
                    shape[i] = eig.eigenvectors[(ii, c)] / self.mass[i].sqrt();
                }
                (lam.sqrt() / (2.0 * std::f64::consts::PI), shape)
            })
            .collect();
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        out
    }

    /// The DOF indices of all four wheelsets' rigid and modal DOFs (to hold them fixed).
    pub fn wheelset_dofs(&self) -> Vec<usize> {
        let mut v = Vec::new();
        for w in &self.wheelsets {
            v.extend(w.rigid_dof..w.rigid_dof + 6);
            v.extend(w.modes.iter().map(|m| m.dof));
        }
        v
    }

    /// Highest undamped natural frequency of the free model (no supports), Hz, for the
    /// time-step check of an explicit integrator (Zhai: ω_max Δt < 2).
    pub fn highest_frequency_hz(&self) -> f64 {
        self.natural_modes(&[], None)
            .last()
            .map(|m| m.0)
            .unwrap_or(0.0)
    }

    /// Steady-state receptance (displacement / force, complex, m/N) at `freq_hz` in
    /// direction `dir_out` of point `out_point` for a unit harmonic force in direction
    /// `dir_in` at point `in_point`, both on wheelset `wheelset`, with the wheels
    /// supported by `support` (or free when `None`, which is singular at 0 Hz):
    /// `X = (K + K_s − ω² M + iω C)⁻¹ F`. Dense complex solve: for checks, not per step.
    #[allow(clippy::too_many_arguments)]
    pub fn receptance(
        &self,
        wheelset: usize,
        in_point: WheelsetPoint,
        dir_in: usize,
        out_point: WheelsetPoint,
        dir_out: usize,
        freq_hz: f64,
        support: Option<&WheelSupport>,
    ) -> Result<(f64, f64), VehicleError> {
        use nalgebra::Complex;
        let n = self.n_dof;
        let om = 2.0 * std::f64::consts::PI * freq_hz;
        let ks = support.map(|s| self.support_stiffness(s));
        let mut a = DMatrix::<Complex<f64>>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let mut k = self.stiffness[i * n + j];
                if let Some(ks) = &ks {
                    k += ks[i * n + j];
                }
                if i == j {
                    k -= om * om * self.mass[i];
                }
                a[(i, j)] = Complex::new(k, om * self.damping[i * n + j]);
            }
        }
        let mut f = vec![0.0; n];
        self.point_row(wheelset, in_point, dir_in, &mut f);
        let mut g = vec![0.0; n];
        self.point_row(wheelset, out_point, dir_out, &mut g);
        let rhs = DVector::from_iterator(n, f.iter().map(|v| Complex::new(*v, 0.0)));
        let x = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| VehicleError::Singular(format!("dynamic stiffness at {freq_hz} Hz")))?;
        let mut re = 0.0;
        let mut im = 0.0;
        for i in 0..n {
            re += g[i] * x[i].re;
            im += g[i] * x[i].im;
        }
        Ok((re, im))
    }
}
