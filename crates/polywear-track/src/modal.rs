//! The modal ballasted track (Model-II and Model-III): Zhai's three-layer model.
//!
//! Each rail is a simply supported Euler-Bernoulli beam of length L = S·s in vertical
//! and lateral bending and a fixed-fixed rod in torsion and in longitudinal motion,
//! expanded in mass-normalised sine modes (seed Eq. 2, Ritz method):
//!
//! `q̈_k + 2ζω_k q̇_k + ω_k² q_k = Σ_i F_i φ_k(x_i) + Σ_j P_j φ_k(x_j)`,
//! `φ_k(x) = √(2/(μL)) sin(kπx/L)`,
//!
//! with `ω_k = (kπ/L)² √(EI/m)` for bending, `(kπ/L) √(EA/m)` for the longitudinal rod and
//! `(kπ/L) √(GK/(ρI₀))` for torsion (μ = m, m, m, ρI₀). `F_i` are the fastener forces at
//! the sleepers (computed by the DST of [`crate::dst`]), `P_j` the wheel loads.
//!
//! Sleepers are rigid: vertical `z_s`, roll `φ_s` (two rails) and lateral `y_s` (unless
//! vertical-only). The rail seat of rail r moves `z_s + σ_r b φ_s` (σ = +1 left, −1
//! right, b = `rail_seat_half_distance_m`). Fasteners per rail seat: vertical spring-
//! damper rail – seat; lateral spring-damper between the rail foot (`y + h φ_r`, h =
//! `rail_fastener_lever_m`) and the sleeper; roll spring-damper rail – sleeper;
//! longitudinal spring-damper rail – ground (the sleeper is held longitudinally). Under
//! each rail seat a ballast block (vertical) on the sleeper – ballast spring-damper, with
//! shear spring-dampers to the neighbouring blocks of the same rail and the subgrade
//! spring-damper to the ground. The lateral ballast resistance acts on the sleeper.
//! Approximations: the lateral fastener force's lever about the sleeper's roll centre is
//! neglected, and so is the rail cant in the section axes.
//!
//! Cost per step (exact evaluation, no modes dropped): the fastener terms go modes →
//! sleepers and back by folding ([`crate::dst::FoldMap`], contiguous runs) and one DST-I
//! per field and rail (half-length real FFT for an even number of spans, [`crate::dst`]);
//! the modal sums at a wheel use tables of `sin kθ` and `k cos kθ` kept for the last 16
//! points, so the two wheels of a wheelset and the load projection of the same step share
//! one 4-lane rotation recurrence. An odd number of spans, and above all a prime one,
//! makes the DST about twice as slow (FFT of length 2S, Bluestein for prime S).

use polywear_common::Side;
use std::f64::consts::PI;
use std::ops::Range;

use crate::dst::{FoldMap, SleeperTransform};
use crate::params::{whole_spacings, RailProperties, TrackParams};
use crate::winkler::{chain_frequencies_hz, pinned_pinned_euler_hz};
use crate::{RailLoad, RailPoint, TrackError, TrackFrequencies, TrackModel};

/// One family of rail modes (shared by both rails).
#[derive(Clone, Debug)]
pub struct ModeFamily {
    /// Natural frequencies ω_k (rad/s), k = 1 ..= n.
    pub omega_rad_s: Vec<f64>,
    /// 2 ζ ω_k.
    two_zeta_omega: Vec<f64>,
    /// ω_k².
    omega2: Vec<f64>,
    /// Normalisation √(2/(μL)).
    pub norm: f64,
    fold: FoldMap,
}

impl ModeFamily {
    fn new(omega: Vec<f64>, zeta: f64, mu: f64, length: f64, spans: usize) -> Self {
        let n = omega.len();
        ModeFamily {
            two_zeta_omega: omega.iter().map(|w| 2.0 * zeta * w).collect(),
            omega2: omega.iter().map(|w| w * w).collect(),
            omega_rad_s: omega,
            norm: (2.0 / (mu * length)).sqrt(),
            fold: FoldMap::new(n, spans),
        }
    }
    /// Number of modes kept.
    pub fn len(&self) -> usize {
        self.omega_rad_s.len()
    }
    /// True when no mode is kept.
    pub fn is_empty(&self) -> bool {
        self.omega_rad_s.is_empty()
    }
}

/// Index ranges of one rail's modal coordinates in the state vector.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct RailBlocks {
    /// Vertical bending modes.
    pub vertical: Range<usize>,
    /// Lateral bending modes (empty if vertical-only).
    pub lateral: Range<usize>,
    /// Torsion modes (empty if vertical-only).
    pub torsion: Range<usize>,
    /// Longitudinal modes (empty if vertical-only).
    pub longitudinal: Range<usize>,
}

/// The state layout of a [`ModalTrack`]: for each rail (left first) its modal blocks,
/// then the sleepers' vertical displacements, roll (two rails), lateral displacements
/// (unless vertical-only), then the ballast blocks of each rail. Sleeper/block j (0-based)
/// is at `x = (j + 1) · s`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModalLayout {
    /// Number of rails (1 or 2).
    pub n_rails: usize,
    /// Number of sleeper spans S (L = S s).
    pub spans: usize,
    /// Number of sleepers modelled, S − 1.
    pub n_sleepers: usize,
    /// Modal blocks per rail (index 0 = left; index 1 empty for a one-rail track).
    pub rails: [RailBlocks; 2],
    /// Sleeper vertical displacements.
    pub sleeper_z: Range<usize>,
    /// Sleeper roll (empty for one rail).
    pub sleeper_roll: Range<usize>,
    /// Sleeper lateral displacements (empty if vertical-only).
    pub sleeper_y: Range<usize>,
    /// Ballast blocks under each rail (index 1 empty for one rail).
    pub ballast: [Range<usize>; 2],
    /// Total number of DOFs.
    pub n_dof: usize,
}

/// Per-step scratch buffers.
#[derive(Clone, Debug)]
struct Scratch {
    bins: Vec<f64>,
    tr: Vec<f64>,
    /// Rail-side fastener terms at the sleepers, per rail: k w + c ẇ (vertical),
    /// lateral foot, roll, longitudinal.
    rz: [Vec<f64>; 2],
    ry: [Vec<f64>; 2],
    rphi: [Vec<f64>; 2],
    rx: [Vec<f64>; 2],
    /// Forces on the rails at the sleepers.
    fz: [Vec<f64>; 2],
    fy: [Vec<f64>; 2],
    mx: [Vec<f64>; 2],
    fx: [Vec<f64>; 2],
}

/// Number of points whose `sin kθ` / `k cos kθ` tables are kept (a few vehicles' wheelsets).
const SIN_CACHE_SLOTS: usize = 16;

/// `sin kθ` (k = 1 ..= the largest family) and `k cos kθ` (k = 1 ..= the largest bending
/// family) at one point θ = πx/L.
#[derive(Clone, Debug)]
struct SinTable {
    theta: f64,
    sin: Vec<f64>,
    kcos: Vec<f64>,
}

/// Tables of the last [`SIN_CACHE_SLOTS`] points, replaced round-robin. The wheels of a
/// wheelset share a point, and within a step the contact evaluates
/// [`TrackModel::rail_point`] at the same points at which `accelerations` then applies
/// the loads, so one recurrence serves both rails and both calls. Behind a mutex so that
/// `rail_point` (`&self`) can fill it and the track stays `Sync`; when the lock is taken
/// by another thread, `rail_point` falls back to evaluating the recurrence itself.
#[derive(Debug)]
struct SinCache(std::sync::Mutex<SinSlots>);

#[derive(Clone, Debug)]
struct SinSlots {
    tables: Vec<SinTable>,
    next: usize,
}

impl SinCache {
    fn new(n_sin: usize, n_cos: usize) -> Self {
        let t = SinTable {
            theta: f64::NAN,
            sin: vec![0.0; n_sin],
            kcos: vec![0.0; n_cos],
        };
        SinCache(std::sync::Mutex::new(SinSlots {
            tables: vec![t; SIN_CACHE_SLOTS],
            next: 0,
        }))
    }
}

impl Clone for SinCache {
    fn clone(&self) -> Self {
        let slots = match self.0.lock() {
            Ok(g) => g.clone(),
            Err(e) => e.into_inner().clone(),
        };
        SinCache(std::sync::Mutex::new(slots))
    }
}

impl SinSlots {
    /// The table of `theta`, computed into the oldest slot if not kept.
    fn get(&mut self, theta: f64) -> &SinTable {
        if let Some(i) = self.tables.iter().position(|t| t.theta == theta) {
            return &self.tables[i];
        }
        let i = self.next;
        self.next = (i + 1) % self.tables.len();
        let t = &mut self.tables[i];
        fill_sin_kcos(theta, &mut t.sin, &mut t.kcos);
        t.theta = theta;
        &self.tables[i]
    }
}

/// The modal track: rails by modal superposition on discrete sleepers, ballast and
/// subgrade (Zhai's model). See the module docs for the equations and
/// [`ModalTrack::layout`] for the state.
#[derive(Clone, Debug)]
pub struct ModalTrack {
    params: TrackParams,
    rail: RailProperties,
    length_m: f64,
    spacing_m: f64,
    layout: ModalLayout,
    vertical: ModeFamily,
    lateral: ModeFamily,
    torsion: ModeFamily,
    longitudinal: ModeFamily,
    /// Mass (or inertia) of each DOF (1 for modal coordinates).
    mass: Vec<f64>,
    sleeper_mass: f64,
    transform: SleeperTransform,
    scratch: Scratch,
    sin_cache: SinCache,
    highest_hz: f64,
    stable_dt_s: f64,
    /// [`crate::window::shift_matrix`] of the last shift: (spans, columns, matrix).
    shift: Option<(usize, usize, Vec<f64>)>,
    shift_tmp: Vec<f64>,
}

fn bending_modes(ei: f64, m: f64, length: f64, omega_c: f64) -> Vec<f64> {
    let c = (ei / m).sqrt();
    let mut v = Vec::new();
    let mut k = 1usize;
    loop {
        let w = (k as f64 * PI / length).powi(2) * c;
        if w > omega_c && k > 1 {
            break;
        }
        v.push(w);
        k += 1;
    }
    v
}

fn rod_modes(stiff: f64, mu: f64, length: f64, omega_c: f64) -> Vec<f64> {
    let c = (stiff / mu).sqrt();
    let mut v = Vec::new();
    let mut k = 1usize;
    loop {
        let w = k as f64 * PI / length * c;
        if w > omega_c && k > 1 {
            break;
        }
        v.push(w);
        k += 1;
    }
    v
}

impl ModalTrack {
    /// `ΦᵀM⁻¹Φ` between the rail points `x_a_m` and `x_b_m` per mode family: with
    /// mass-normalised sine modes `norm · sin(kπx/L)`, `k = 1..n`,
    /// `norm² Σ sin(kθ_a) sin(kθ_b) = norm² [D_n(θ_a − θ_b) − D_n(θ_a + θ_b)] / 2` with the
    /// Dirichlet sum `D_n(α) = Σ_{k=1}^{n} cos kα = [sin((n + ½)α) − sin(α/2)] / (2 sin(α/2))`
    /// (`n` at α = 0), in closed form.
    fn sine_kernel(&self, x_a_m: f64, x_b_m: f64) -> [f64; 4] {
        let ta = PI * x_a_m.clamp(0.0, self.length_m) / self.length_m;
        let tb = PI * x_b_m.clamp(0.0, self.length_m) / self.length_m;
        // the two Dirichlet sums share sin(α/2) across the families
        let dm = DirichletArg::new(ta - tb);
        let dp = DirichletArg::new(ta + tb);
        let fam = |f: &ModeFamily| {
            let n = f.len();
            if n == 0 {
                return 0.0;
            }
            f.norm * f.norm * 0.5 * (dm.cos_sum(n) - dp.cos_sum(n))
        };
        if self.params.vertical_only {
            [0.0, 0.0, fam(&self.vertical), 0.0]
        } else {
            [
                fam(&self.longitudinal),
                fam(&self.lateral),
                fam(&self.vertical),
                fam(&self.torsion),
            ]
        }
    }

    /// Build the track for a beam of `length_m` (rounded to a whole number of sleeper
    /// spacings, at least 4; use [`TrackParams::track_length_m`] to choose it).
    pub fn new(params: &TrackParams, length_m: f64) -> Result<Self, TrackError> {
        params.validate()?;
        polywear_common::check_positive("track_length_m", length_m)?;
        let s = params.sleeper_spacing_m;
        let spans = whole_spacings(length_m, s);
        let length = spans as f64 * s;
        let rail = params.rail_properties();
        let omega_c = 2.0 * PI * params.cutoff_frequency_hz;
        let zeta = params.rail_damping_ratio;
        let m = rail.mass_kg_per_m;
        let vertical = ModeFamily::new(
            bending_modes(
                rail.young_modulus_pa * rail.vertical_inertia_m4,
                m,
                length,
                omega_c,
            ),
            zeta,
            m,
            length,
            spans,
        );
        let lateral_on = !params.vertical_only;
        let rho_i0 = rail.density_kg_per_m3 * rail.polar_inertia_m4;
        let (lateral, torsion, longitudinal) = if lateral_on {
            (
                ModeFamily::new(
                    bending_modes(
                        rail.young_modulus_pa * rail.lateral_inertia_m4,
                        m,
                        length,
                        omega_c,
                    ),
                    zeta,
                    m,
                    length,
                    spans,
                ),
                ModeFamily::new(
                    rod_modes(rail.torsion_stiffness_nm2, rho_i0, length, omega_c),
                    zeta,
                    rho_i0,
                    length,
                    spans,
                ),
                ModeFamily::new(
                    rod_modes(rail.young_modulus_pa * rail.area_m2, m, length, omega_c),
                    zeta,
                    m,
                    length,
                    spans,
                ),
            )
        } else {
            let e = || ModeFamily::new(Vec::new(), zeta, m, length, spans);
            (e(), e(), e())
        };
        let n_rails = params.n_rails;
        let ns = spans - 1;
        // layout
        let mut off = 0usize;
        let mut take = |n: usize| {
            let r = off..off + n;
            off += n;
            r
        };
        let mut rails: [RailBlocks; 2] = Default::default();
        for rb in rails.iter_mut().take(n_rails) {
            rb.vertical = take(vertical.len());
            rb.lateral = take(lateral.len());
            rb.torsion = take(torsion.len());
            rb.longitudinal = take(longitudinal.len());
        }
        let sleeper_z = take(ns);
        let sleeper_roll = take(if n_rails == 2 { ns } else { 0 });
        let sleeper_y = take(if lateral_on { ns } else { 0 });
        let ballast0 = take(ns);
        let ballast1 = take(if n_rails == 2 { ns } else { 0 });
        let n_dof = off;
        let layout = ModalLayout {
            n_rails,
            spans,
            n_sleepers: ns,
            rails,
            sleeper_z,
            sleeper_roll,
            sleeper_y,
            ballast: [ballast0, ballast1],
            n_dof,
        };
        let sleeper_mass = if n_rails == 2 {
            params.sleeper_mass_kg
        } else {
            0.5 * params.sleeper_mass_kg
        };
        let mut mass = vec![1.0; n_dof];
        mass[layout.sleeper_z.clone()].fill(sleeper_mass);
        mass[layout.sleeper_roll.clone()].fill(params.sleeper_roll_inertia_kgm2);
        mass[layout.sleeper_y.clone()].fill(sleeper_mass);
        for b in &layout.ballast {
            mass[b.clone()].fill(params.ballast_mass_kg);
        }
        let v = || vec![0.0; ns];
        let scratch = Scratch {
            bins: v(),
            tr: v(),
            rz: [v(), v()],
            ry: [v(), v()],
            rphi: [v(), v()],
            rx: [v(), v()],
            fz: [v(), v()],
            fy: [v(), v()],
            mx: [v(), v()],
            fx: [v(), v()],
        };
        let (vertical_len, lateral_len, torsion_len, longitudinal_len) = (
            vertical.len(),
            lateral.len(),
            torsion.len(),
            longitudinal.len(),
        );
        let mut track = ModalTrack {
            params: params.clone(),
            rail,
            length_m: length,
            spacing_m: s,
            layout,
            vertical,
            lateral,
            torsion,
            longitudinal,
            mass,
            sleeper_mass,
            transform: SleeperTransform::new(spans, params.projection),
            scratch,
            sin_cache: SinCache::new(
                vertical_len
                    .max(lateral_len)
                    .max(torsion_len)
                    .max(longitudinal_len),
                vertical_len.max(lateral_len),
            ),
            highest_hz: 0.0,
            stable_dt_s: 0.0,
            shift: None,
            shift_tmp: Vec::new(),
        };
        track.highest_hz = track.estimate_highest_frequency_hz();
        track.stable_dt_s = track.estimate_stable_step_s();
        Ok(track)
    }

    /// The state layout.
    pub fn layout(&self) -> &ModalLayout {
        &self.layout
    }

    /// Beam length L, m (a whole number of sleeper spacings).
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// Sleeper spacing s, m.
    pub fn spacing_m(&self) -> f64 {
        self.spacing_m
    }

    /// Position of sleeper `j` (0-based, as in the layout), m.
    pub fn sleeper_x_m(&self, j: usize) -> f64 {
        (j + 1) as f64 * self.spacing_m
    }

    /// The parameters the track was built from.
    pub fn params(&self) -> &TrackParams {
        &self.params
    }

    /// The resolved rail section.
    pub fn rail_properties(&self) -> &RailProperties {
        &self.rail
    }

    /// The vertical bending mode family.
    pub fn vertical_modes(&self) -> &ModeFamily {
        &self.vertical
    }
    /// The lateral bending mode family (empty if vertical-only).
    pub fn lateral_modes(&self) -> &ModeFamily {
        &self.lateral
    }
    /// The torsion mode family (empty if vertical-only).
    pub fn torsion_modes(&self) -> &ModeFamily {
        &self.torsion
    }
    /// The longitudinal mode family (empty if vertical-only).
    pub fn longitudinal_modes(&self) -> &ModeFamily {
        &self.longitudinal
    }

    /// Mass (or inertia) of each DOF: 1 for the mass-normalised modal coordinates, the
    /// sleeper mass / roll inertia and the ballast block mass otherwise.
    pub fn dof_masses(&self) -> &[f64] {
        &self.mass
    }

    /// True when `x_m` lies inside the beam (strictly between the pinned ends).
    pub fn contains(&self, x_m: f64) -> bool {
        x_m > 0.0 && x_m < self.length_m
    }

    fn rail_index(&self, side: Side) -> usize {
        if self.layout.n_rails == 1 {
            0
        } else {
            side.index()
        }
    }

    /// Static stiffness under a wheel at `x_m` (N/m): load `|P| = 1` on the rail(s) named
    /// by `sides` at `x_m`, static solve, stiffness = 1/deflection of the first side.
    pub fn static_stiffness_n_per_m(
        &mut self,
        x_m: f64,
        sides: &[Side],
    ) -> Result<f64, TrackError> {
        let loads: Vec<RailLoad> = sides
            .iter()
            .enumerate()
            .map(|(i, &s)| RailLoad::vertical(i, s, x_m, -1.0))
            .collect();
        let n = self.n_dof();
        let (mut d, mut v) = (vec![0.0; n], vec![0.0; n]);
        self.initial_state(&loads, &mut d, &mut v)?;
        let p = self.rail_point(&d, &v, 0, sides[0], x_m);
        Ok(-1.0 / p.z_m)
    }

    /// P2 resonance estimate (Hz) of an unsprung mass `unsprung_mass_kg` on the track at
    /// `x_m`: `f = (1/2π) √(K_t / (M_u + M_t))` (Jenkins, parameters.md §9) with the
    /// static stiffness K_t of the model and the effective track mass M_t that carries the
    /// kinetic energy of the static deflection shape (Rayleigh: `M_t = xᵀ M x / w₀²`).
    /// One wheel per rail named in `sides`, all at `x_m`.
    pub fn p2_resonance_hz(
        &mut self,
        unsprung_mass_kg: f64,
        x_m: f64,
        sides: &[Side],
    ) -> Result<f64, TrackError> {
        let loads: Vec<RailLoad> = sides
            .iter()
            .enumerate()
            .map(|(i, &s)| RailLoad::vertical(i, s, x_m, -1.0))
            .collect();
        let n = self.n_dof();
        let (mut d, mut v) = (vec![0.0; n], vec![0.0; n]);
        self.initial_state(&loads, &mut d, &mut v)?;
        let w0 = -self.rail_point(&d, &v, 0, sides[0], x_m).z_m;
        let kt = 1.0 / w0;
        let energy: f64 = d.iter().zip(&self.mass).map(|(x, m)| m * x * x).sum();
        let mt = energy / (w0 * w0) / sides.len() as f64;
        Ok((kt / (unsprung_mass_kg + mt)).sqrt() / (2.0 * PI))
    }

    /// Highest natural frequency: the larger of a power iteration on M⁻¹K (40 sweeps of
    /// `accelerations` with zero velocity, a lower bound that converges to the top
    /// eigenvalue) and the top modal frequency of each family raised by its smeared
    /// fastener stiffness.
    fn estimate_highest_frequency_hz(&mut self) -> f64 {
        let p = &self.params;
        let s = self.spacing_m;
        let m = self.rail.mass_kg_per_m;
        let rho_i0 = self.rail.density_kg_per_m3 * self.rail.polar_inertia_m4;
        let top = |f: &ModeFamily| f.omega2.last().copied().unwrap_or(0.0);
        let h = p.rail_fastener_lever_m;
        let mut w2 = top(&self.vertical) + p.pad_vertical_stiffness_n_per_m / (m * s);
        if !p.vertical_only {
            w2 = w2
                .max(top(&self.lateral) + p.pad_lateral_stiffness_n_per_m / (m * s))
                .max(
                    top(&self.torsion)
                        + (p.pad_roll_stiffness_nm_per_rad
                            + p.pad_lateral_stiffness_n_per_m * h * h)
                            / (rho_i0 * s),
                )
                .max(top(&self.longitudinal) + p.pad_longitudinal_stiffness_n_per_m / (m * s));
        }
        let mass = self.mass.clone();
        let lambda = crate::statics::top_eigenvalue(self, &mass, 40);
        w2.max(lambda).sqrt() / (2.0 * PI)
    }

    /// Stable Zhai step with a 10 % margin. For every rail mode above 0.7 of the top modal
    /// frequency, an oscillator with ω² = ω_k² + Σ_channels k·Σ_G n_G w_G and γ = 2ζω_k +
    /// Σ_channels c·Σ_G n_G w_G: each fastener channel (vertical; lateral at the rail foot,
    /// which couples lateral bending and torsion through the lever h; roll; longitudinal)
    /// acts on a combination of the modes of similar frequency (±20 %) folded onto the same
    /// sleeper bin (n_G per family G, weight w_G = 1/(μs) or h²/(ρI₀s)), and the rank-one
    /// bound of that term is added. Also the top frequency of the power iteration with the
    /// largest γ, and Gershgorin bounds for the sleepers and blocks.
    fn estimate_stable_step_s(&self) -> f64 {
        let p = &self.params;
        let s = self.spacing_m;
        let m = self.rail.mass_kg_per_m;
        let rho_i0 = self.rail.density_kg_per_m3 * self.rail.polar_inertia_m4;
        let h = p.rail_fastener_lever_m;
        // families: 0 vertical, 1 lateral, 2 torsion, 3 longitudinal
        let fams: [&ModeFamily; 4] = [
            &self.vertical,
            &self.lateral,
            &self.torsion,
            &self.longitudinal,
        ];
        // fastener channels: (stiffness, damping, weight per family); a channel acting on a
        // combination of modal coordinates adds k·Σ n_G w_G (rank-one bound) to ω² and
        // c·Σ n_G w_G to γ, n_G the modes of family G near that frequency in the same bin.
        let channels: [(f64, f64, [f64; 4]); 4] = [
            (
                p.pad_vertical_stiffness_n_per_m,
                p.pad_vertical_damping_ns_per_m,
                [1.0 / (m * s), 0.0, 0.0, 0.0],
            ),
            (
                p.pad_lateral_stiffness_n_per_m,
                p.pad_lateral_damping_ns_per_m,
                [0.0, 1.0 / (m * s), h * h / (rho_i0 * s), 0.0],
            ),
            (
                p.pad_roll_stiffness_nm_per_rad,
                p.pad_roll_damping_nms_per_rad,
                [0.0, 0.0, 1.0 / (rho_i0 * s), 0.0],
            ),
            (
                p.pad_longitudinal_stiffness_n_per_m,
                p.pad_longitudinal_damping_ns_per_m,
                [0.0, 0.0, 0.0, 1.0 / (m * s)],
            ),
        ];
        let w_top = fams
            .iter()
            .filter_map(|f| f.omega_rad_s.last().copied())
            .fold(0.0f64, f64::max);
        let mut dt = f64::INFINITY;
        let mut gamma_max = 0.0f64;
        let zeta = p.rail_damping_ratio;
        for (fi, fam) in fams.iter().enumerate() {
            for k in 0..fam.len() {
                let wk = fam.omega_rad_s[k];
                if wk < 0.7 * w_top {
                    continue;
                }
                let bin = fam.fold.bin[k];
                let mut near = [0.0f64; 4];
                if bin != usize::MAX {
                    for (gi, g) in fams.iter().enumerate() {
                        near[gi] = (0..g.len())
                            .filter(|&j| {
                                g.fold.bin[j] == bin && (g.omega_rad_s[j] / wk - 1.0).abs() < 0.2
                            })
                            .count() as f64;
                    }
                }
                let (mut w2, mut g) = (wk * wk, 2.0 * zeta * wk);
                for (kc, cc, wts) in &channels {
                    if wts[fi] == 0.0 {
                        continue;
                    }
                    let sum: f64 = near.iter().zip(wts).map(|(n, w)| n * w).sum();
                    w2 += kc * sum;
                    g += cc * sum;
                }
                gamma_max = gamma_max.max(g);
                dt = dt.min(crate::zhai_stable_step_s(w2.sqrt(), g));
            }
        }
        dt = dt.min(crate::zhai_stable_step_s(
            2.0 * PI * self.highest_hz,
            gamma_max,
        ));
        // sleepers and ballast blocks (Gershgorin: diagonal + |off-diagonal| row sums)
        let nr = self.layout.n_rails as f64;
        let ms = self.sleeper_mass;
        let mut rows = vec![
            (
                nr * (p.pad_vertical_stiffness_n_per_m + p.ballast_stiffness_n_per_m) * 2.0 / ms,
                nr * (p.pad_vertical_damping_ns_per_m + p.ballast_damping_ns_per_m) * 2.0 / ms,
            ),
            (
                (p.ballast_stiffness_n_per_m * 2.0
                    + p.subgrade_stiffness_n_per_m
                    + 4.0 * p.ballast_shear_stiffness_n_per_m)
                    / p.ballast_mass_kg,
                (p.ballast_damping_ns_per_m * 2.0
                    + p.subgrade_damping_ns_per_m
                    + 4.0 * p.ballast_shear_damping_ns_per_m)
                    / p.ballast_mass_kg,
            ),
        ];
        if self.layout.n_rails == 2 {
            let b2 = p.rail_seat_half_distance_m.powi(2);
            let j = p.sleeper_roll_inertia_kgm2;
            rows.push((
                2.0 * (2.0 * b2 * (p.pad_vertical_stiffness_n_per_m + p.ballast_stiffness_n_per_m)
                    + 2.0 * p.pad_roll_stiffness_nm_per_rad)
                    / j,
                2.0 * (2.0 * b2 * (p.pad_vertical_damping_ns_per_m + p.ballast_damping_ns_per_m)
                    + 2.0 * p.pad_roll_damping_nms_per_rad)
                    / j,
            ));
        }
        if !p.vertical_only {
            rows.push((
                2.0 * (p.ballast_lateral_stiffness_n_per_m + 2.0 * p.pad_lateral_stiffness_n_per_m)
                    / ms,
                2.0 * (p.ballast_lateral_damping_ns_per_m + 2.0 * p.pad_lateral_damping_ns_per_m)
                    / ms,
            ));
        }
        for (w2, g) in rows {
            dt = dt.min(crate::zhai_stable_step_s(w2.sqrt(), g));
        }
        0.9 * dt
    }
}

/// Four interleaved rotation recurrences (lanes k ≡ 1, 2, 3, 4 mod 4, each stepped by 4θ):
/// independent dependency chains, so the loop runs about four times faster than the
/// single recurrence; the rounding error grows like (n/4)·ε.
#[inline]
fn lanes(theta: f64) -> ([f64; 4], [f64; 4], f64, f64) {
    let mut s = [0.0; 4];
    let mut c = [0.0; 4];
    for j in 0..4 {
        let (sj, cj) = ((j + 1) as f64 * theta).sin_cos();
        s[j] = sj;
        c[j] = cj;
    }
    let (s4, c4) = (4.0 * theta).sin_cos();
    (s, c, s4, c4)
}

/// For each family `(q, v)` of `fams`: `[Σ q_k sin kθ, Σ v_k sin kθ, Σ q_k k cos kθ]` over
/// k = 1 ..= q.len(); the third sum (the slope) only for the first two (bending)
/// families, 0 for the others. One 4-lane rotation recurrence ([`lanes`]) serves all four
/// families; each family keeps its own four lane accumulators, so the sums are those of
/// a per-family recurrence, bit for bit.
#[inline]
fn point_sums(theta: f64, fams: [(&[f64], &[f64]); 4]) -> [[f64; 3]; 4] {
    let n = fams
        .iter()
        .map(|f| f.0.len().min(f.1.len()))
        .max()
        .unwrap_or(0);
    let (mut s, mut c, s4, c4) = lanes(theta);
    let mut acc = [[[0.0f64; 4]; 3]; 4];
    let mut k0 = 0;
    while k0 < n {
        let [a0, a1, a2, a3] = &mut acc;
        lane_accumulate::<true>(k0, fams[0], &s, &c, a0);
        lane_accumulate::<true>(k0, fams[1], &s, &c, a1);
        lane_accumulate::<false>(k0, fams[2], &s, &c, a2);
        lane_accumulate::<false>(k0, fams[3], &s, &c, a3);
        for j in 0..4 {
            let sn = s[j] * c4 + c[j] * s4;
            c[j] = c[j] * c4 - s[j] * s4;
            s[j] = sn;
        }
        k0 += 4;
    }
    acc.map(|a| a.map(|l| l.iter().sum::<f64>()))
}

/// Add modes k0+1 ..= k0+4 (fewer at the end) of one family to its lane accumulators
/// `a = [Σ q sin, Σ v sin, Σ q k cos]` (the last only if `SLOPE`), with `s`, `c` the
/// lanes' sin and cos of (k0 + j + 1)θ.
#[inline(always)]
fn lane_accumulate<const SLOPE: bool>(
    k0: usize,
    (q, v): (&[f64], &[f64]),
    s: &[f64; 4],
    c: &[f64; 4],
    a: &mut [[f64; 4]; 3],
) {
    let len = q.len().min(v.len());
    if k0 + 4 <= len {
        let (q, v) = (&q[k0..k0 + 4], &v[k0..k0 + 4]);
        for j in 0..4 {
            a[0][j] += q[j] * s[j];
            a[1][j] += v[j] * s[j];
            if SLOPE {
                a[2][j] += q[j] * (k0 + j + 1) as f64 * c[j];
            }
        }
    } else if k0 < len {
        for j in 0..len - k0 {
            let k = k0 + j;
            a[0][j] += q[k] * s[j];
            a[1][j] += v[k] * s[j];
            if SLOPE {
                a[2][j] += q[k] * (k + 1) as f64 * c[j];
            }
        }
    }
}

/// `sin[k−1] = sin kθ` for k = 1 ..= sin.len() and `kcos[k−1] = k cos kθ` for
/// k = 1 ..= kcos.len() (≤ sin.len()), by the recurrences of [`lanes`].
fn fill_sin_kcos(theta: f64, sin: &mut [f64], kcos: &mut [f64]) {
    let n = sin.len();
    let nc = kcos.len().min(n);
    let (mut s, mut c, s4, c4) = lanes(theta);
    // mode numbers as f64 lanes (exact integers; cheaper than converting k each time)
    let mut kf = [1.0, 2.0, 3.0, 4.0];
    let rotate = |s: &mut [f64; 4], c: &mut [f64; 4]| {
        for j in 0..4 {
            let sn = s[j] * c4 + c[j] * s4;
            c[j] = c[j] * c4 - s[j] * s4;
            s[j] = sn;
        }
    };
    let full = nc / 4;
    let (sin_c, sin_rest) = sin.split_at_mut(4 * full);
    for (out, kc) in sin_c.chunks_exact_mut(4).zip(kcos.chunks_exact_mut(4)) {
        for j in 0..4 {
            out[j] = s[j];
            kc[j] = kf[j] * c[j];
        }
        for k in &mut kf {
            *k += 4.0;
        }
        rotate(&mut s, &mut c);
    }
    // the partial chunk of k cos (if any), then sin alone
    let mut kc_tail = kcos[4 * full..nc].iter_mut();
    let mut chunks = sin_rest.chunks_exact_mut(4);
    for out in &mut chunks {
        out.copy_from_slice(&s);
        for (j, k) in kc_tail.by_ref().enumerate() {
            *k = kf[j] * c[j];
        }
        rotate(&mut s, &mut c);
    }
    let out = chunks.into_remainder();
    let m = out.len();
    out.copy_from_slice(&s[..m]);
    for (j, k) in kc_tail.enumerate() {
        *k = kf[j] * c[j];
    }
}

/// [`point_sums`] from a kept table: four-lane dot products (lane k mod 4, as in the
/// recurrence, so the sine sums are bit-identical to it; the slope sums differ by
/// round-off, `q·(k cos)` instead of `(q·k)·cos`).
#[inline]
fn table_sums(t: &SinTable, fams: [(&[f64], &[f64]); 4]) -> [[f64; 3]; 4] {
    let mut out = [[0.0; 3]; 4];
    for (f, (q, v)) in fams.into_iter().enumerate() {
        let n = q.len().min(v.len());
        let (q, v, s) = (&q[..n], &v[..n], &t.sin[..n]);
        let mut a = [[0.0f64; 4]; 3];
        if f < 2 {
            let kc = &t.kcos[..n];
            let it = q
                .chunks_exact(4)
                .zip(v.chunks_exact(4))
                .zip(s.chunks_exact(4))
                .zip(kc.chunks_exact(4));
            for (((q, v), s), kc) in it {
                for j in 0..4 {
                    a[0][j] += q[j] * s[j];
                    a[1][j] += v[j] * s[j];
                    a[2][j] += q[j] * kc[j];
                }
            }
            let r = n - n % 4;
            let tail = q[r..].iter().zip(&v[r..]).zip(&s[r..]).zip(&kc[r..]);
            for (j, (((q, v), s), kc)) in tail.enumerate() {
                a[0][j] += q * s;
                a[1][j] += v * s;
                a[2][j] += q * kc;
            }
        } else {
            let it = q
                .chunks_exact(4)
                .zip(v.chunks_exact(4))
                .zip(s.chunks_exact(4));
            for ((q, v), s) in it {
                for j in 0..4 {
                    a[0][j] += q[j] * s[j];
                    a[1][j] += v[j] * s[j];
                }
            }
            let r = n - n % 4;
            let tail = q[r..].iter().zip(&v[r..]).zip(&s[r..]);
            for (j, ((q, v), s)) in tail.enumerate() {
                a[0][j] += q * s;
                a[1][j] += v * s;
            }
        }
        out[f] = a.map(|l| l.iter().sum::<f64>());
    }
    out
}

impl TrackModel for ModalTrack {
    fn n_dof(&self) -> usize {
        self.layout.n_dof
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
        _wheel: usize,
        side: Side,
        x_m: f64,
    ) -> RailPoint {
        let r = self.rail_index(side);
        let x = x_m.clamp(0.0, self.length_m);
        let theta = PI * x / self.length_m;
        let kl = PI / self.length_m;
        let rb = &self.layout.rails[r];
        let mut p = RailPoint::default();
        // one rotation recurrence shared by the four families (the lateral ones are empty
        // when vertical-only)
        let nv = self.vertical.len();
        let (nl, nt, nx) = if self.params.vertical_only {
            (0, 0, 0)
        } else {
            (
                self.lateral.len(),
                self.torsion.len(),
                self.longitudinal.len(),
            )
        };
        let span = |g: &Range<usize>, n: usize| g.start..g.start + n;
        let fams = [
            (&disp[span(&rb.vertical, nv)], &vel[span(&rb.vertical, nv)]),
            (&disp[span(&rb.lateral, nl)], &vel[span(&rb.lateral, nl)]),
            (&disp[span(&rb.torsion, nt)], &vel[span(&rb.torsion, nt)]),
            (
                &disp[span(&rb.longitudinal, nx)],
                &vel[span(&rb.longitudinal, nx)],
            ),
        ];
        let sums = match self.sin_cache.0.try_lock() {
            Ok(mut slots) => table_sums(slots.get(theta), fams),
            Err(_) => point_sums(theta, fams),
        };
        let nz = self.vertical.norm;
        p.z_m = nz * sums[0][0];
        p.vz_m_s = nz * sums[0][1];
        p.slope_z = nz * sums[0][2] * kl;
        if !self.params.vertical_only {
            let ny = self.lateral.norm;
            p.y_m = ny * sums[1][0];
            p.vy_m_s = ny * sums[1][1];
            p.slope_y = ny * sums[1][2] * kl;
            let nt = self.torsion.norm;
            p.roll_rad = nt * sums[2][0];
            p.roll_rate_rad_s = nt * sums[2][1];
            let nx = self.longitudinal.norm;
            p.x_m = nx * sums[3][0];
            p.vx_m_s = nx * sums[3][1];
        }
        p
    }

    fn accelerations(&mut self, disp: &[f64], vel: &[f64], loads: &[RailLoad], acc: &mut [f64]) {
        let p = &self.params;
        let lay = &self.layout;
        let ns = lay.n_sleepers;
        let nr = lay.n_rails;
        let lat = !p.vertical_only;
        let sc = &mut self.scratch;
        let tf = &mut self.transform;
        let (kv, cv) = (
            p.pad_vertical_stiffness_n_per_m,
            p.pad_vertical_damping_ns_per_m,
        );
        let (ky, cy) = (
            p.pad_lateral_stiffness_n_per_m,
            p.pad_lateral_damping_ns_per_m,
        );
        let (kr, cr) = (
            p.pad_roll_stiffness_nm_per_rad,
            p.pad_roll_damping_nms_per_rad,
        );
        let (kx, cx) = (
            p.pad_longitudinal_stiffness_n_per_m,
            p.pad_longitudinal_damping_ns_per_m,
        );
        let h = p.rail_fastener_lever_m;

        // 0. modal stiffness and damping; this also initialises the modal part of `acc`
        // (every other DOF is assigned below, so `acc` is never zeroed as a whole)
        for r in 0..nr {
            let rb = &lay.rails[r];
            for (fam, range) in [
                (&self.vertical, rb.vertical.clone()),
                (&self.lateral, rb.lateral.clone()),
                (&self.torsion, rb.torsion.clone()),
                (&self.longitudinal, rb.longitudinal.clone()),
            ] {
                let (a, d, v) = (&mut acc[range.clone()], &disp[range.clone()], &vel[range]);
                for ((((a, &d), &v), &c), &k) in a
                    .iter_mut()
                    .zip(d)
                    .zip(v)
                    .zip(&fam.two_zeta_omega)
                    .zip(&fam.omega2)
                {
                    *a = -(c * v + k * d);
                }
            }
        }

        // 1. rail-side fastener terms at the sleepers (modes → sleepers, one DST each)
        for r in 0..nr {
            let rb = &lay.rails[r];
            let f = &self.vertical;
            sc.bins.fill(0.0);
            f.fold.fold_add2(
                &disp[rb.vertical.clone()],
                kv * f.norm,
                &vel[rb.vertical.clone()],
                cv * f.norm,
                &mut sc.bins,
            );
            tf.apply(&sc.bins, &mut sc.rz[r]);
            if lat {
                let (fy, ft, fx) = (&self.lateral, &self.torsion, &self.longitudinal);
                sc.bins.fill(0.0);
                fy.fold.fold_add2(
                    &disp[rb.lateral.clone()],
                    ky * fy.norm,
                    &vel[rb.lateral.clone()],
                    cy * fy.norm,
                    &mut sc.bins,
                );
                ft.fold.fold_add2(
                    &disp[rb.torsion.clone()],
                    ky * h * ft.norm,
                    &vel[rb.torsion.clone()],
                    cy * h * ft.norm,
                    &mut sc.bins,
                );
                tf.apply(&sc.bins, &mut sc.ry[r]);
                sc.bins.fill(0.0);
                ft.fold.fold_add2(
                    &disp[rb.torsion.clone()],
                    kr * ft.norm,
                    &vel[rb.torsion.clone()],
                    cr * ft.norm,
                    &mut sc.bins,
                );
                tf.apply(&sc.bins, &mut sc.rphi[r]);
                sc.bins.fill(0.0);
                fx.fold.fold_add2(
                    &disp[rb.longitudinal.clone()],
                    kx * fx.norm,
                    &vel[rb.longitudinal.clone()],
                    cx * fx.norm,
                    &mut sc.bins,
                );
                tf.apply(&sc.bins, &mut sc.rx[r]);
            }
        }

        // 2. sleepers and ballast blocks
        let b = p.rail_seat_half_distance_m;
        let (kb, cb) = (p.ballast_stiffness_n_per_m, p.ballast_damping_ns_per_m);
        let (kf, cf) = (p.subgrade_stiffness_n_per_m, p.subgrade_damping_ns_per_m);
        let (kw, cw) = (
            p.ballast_shear_stiffness_n_per_m,
            p.ballast_shear_damping_ns_per_m,
        );
        let (kbl, cbl) = (
            p.ballast_lateral_stiffness_n_per_m,
            p.ballast_lateral_damping_ns_per_m,
        );
        let mb = p.ballast_mass_kg;
        let ms = self.sleeper_mass;
        let js = p.sleeper_roll_inertia_kgm2;
        for i in 0..ns {
            let zs = disp[lay.sleeper_z.start + i];
            let vzs = vel[lay.sleeper_z.start + i];
            let (phs, vphs) = if nr == 2 {
                (
                    disp[lay.sleeper_roll.start + i],
                    vel[lay.sleeper_roll.start + i],
                )
            } else {
                (0.0, 0.0)
            };
            let (ys, vys) = if lat {
                (disp[lay.sleeper_y.start + i], vel[lay.sleeper_y.start + i])
            } else {
                (0.0, 0.0)
            };
            let (mut sum_fz, mut sum_m, mut sum_fy) = (0.0, 0.0, 0.0);
            for r in 0..nr {
                let sig = if nr == 1 {
                    0.0
                } else if r == 0 {
                    1.0
                } else {
                    -1.0
                };
                let zseat = zs + sig * b * phs;
                let vseat = vzs + sig * b * vphs;
                let fz_rail = -(sc.rz[r][i] - kv * zseat - cv * vseat);
                sc.fz[r][i] = fz_rail;
                let jb = lay.ballast[r].start + i;
                let (zb, vzb) = (disp[jb], vel[jb]);
                let bf = kb * (zseat - zb) + cb * (vseat - vzb);
                let seat_force = -fz_rail - bf;
                sum_fz += seat_force;
                sum_m += sig * b * seat_force;
                acc[jb] = bf - kf * zb - cf * vzb;
                if lat {
                    let fy_rail = -(sc.ry[r][i] - ky * ys - cy * vys);
                    let mroll = -(sc.rphi[r][i] - kr * phs - cr * vphs);
                    sc.fy[r][i] = fy_rail;
                    sc.mx[r][i] = h * fy_rail + mroll;
                    sc.fx[r][i] = -sc.rx[r][i];
                    sum_fy -= fy_rail;
                    sum_m -= mroll;
                }
            }
            acc[lay.sleeper_z.start + i] = sum_fz / ms;
            if nr == 2 {
                acc[lay.sleeper_roll.start + i] = sum_m / js;
            }
            if lat {
                acc[lay.sleeper_y.start + i] = (sum_fy - kbl * ys - cbl * vys) / ms;
            }
        }
        // shear coupling between neighbouring blocks, then divide by the block mass
        for r in 0..nr {
            let br = lay.ballast[r].clone();
            if kw > 0.0 || cw > 0.0 {
                for i in 0..ns.saturating_sub(1) {
                    let (ja, jb) = (br.start + i, br.start + i + 1);
                    let f = kw * (disp[jb] - disp[ja]) + cw * (vel[jb] - vel[ja]);
                    acc[ja] += f;
                    acc[jb] -= f;
                }
            }
            for a in &mut acc[br] {
                *a /= mb;
            }
        }

        // 3. sleepers → modes (one DST each)
        for r in 0..nr {
            let rb = lay.rails[r].clone();
            tf.apply(&sc.fz[r], &mut sc.tr);
            self.vertical.fold.unfold_add(
                &sc.tr,
                self.vertical.norm,
                &mut acc[rb.vertical.clone()],
            );
            if lat {
                tf.apply(&sc.fy[r], &mut sc.tr);
                self.lateral.fold.unfold_add(
                    &sc.tr,
                    self.lateral.norm,
                    &mut acc[rb.lateral.clone()],
                );
                tf.apply(&sc.mx[r], &mut sc.tr);
                self.torsion.fold.unfold_add(
                    &sc.tr,
                    self.torsion.norm,
                    &mut acc[rb.torsion.clone()],
                );
                tf.apply(&sc.fx[r], &mut sc.tr);
                self.longitudinal.fold.unfold_add(
                    &sc.tr,
                    self.longitudinal.norm,
                    &mut acc[rb.longitudinal.clone()],
                );
            }
        }

        // 4. wheel loads at moving points
        self.add_load_accelerations(loads, acc);
    }

    fn has_beam(&self) -> bool {
        true
    }

    fn shift_beam(&mut self, max_shift_m: f64, fields: &mut [&mut [f64]]) -> Option<f64> {
        let lay = &self.layout;
        if max_shift_m.is_nan() || max_shift_m <= 0.0 {
            return None;
        }
        let spans = (max_shift_m / self.spacing_m + 1e-9).floor() as usize;
        if spans == 0 || spans >= lay.spans {
            return None;
        }
        let delta = spans as f64 * self.spacing_m;
        let n_max = [
            &self.vertical,
            &self.lateral,
            &self.torsion,
            &self.longitudinal,
        ]
        .iter()
        .map(|f| f.len())
        .max()
        .unwrap_or(0);
        if !matches!(&self.shift, Some((s, n, _)) if *s == spans && *n == n_max) {
            let p = crate::window::shift_matrix(n_max, self.length_m, delta);
            self.shift = Some((spans, n_max, p));
        }
        let p = &self.shift.as_ref().expect("shift matrix just built").2;
        let tmp = &mut self.shift_tmp;
        tmp.resize(n_max, 0.0);
        let ns = lay.n_sleepers;
        for field in fields.iter_mut() {
            // the modes: q' = P q per family and rail
            for rb in lay.rails.iter().take(lay.n_rails) {
                for range in [&rb.vertical, &rb.lateral, &rb.torsion, &rb.longitudinal] {
                    let q = &mut field[range.clone()];
                    let n = q.len();
                    crate::window::apply(p, n_max, q, &mut tmp[..n]);
                    q.copy_from_slice(&tmp[..n]);
                }
            }
            // sleepers and ballast blocks: block i takes block i + spans, the new ones rest
            for range in [
                &lay.sleeper_z,
                &lay.sleeper_roll,
                &lay.sleeper_y,
                &lay.ballast[0],
                &lay.ballast[1],
            ] {
                if range.len() != ns {
                    continue;
                }
                let blk = &mut field[range.clone()];
                blk.copy_within(spans.min(ns).., 0);
                blk[ns.saturating_sub(spans)..].fill(0.0);
            }
        }
        Some(delta)
    }

    fn add_load_accelerations(&mut self, loads: &[RailLoad], acc: &mut [f64]) {
        let lay = &self.layout;
        let nr = lay.n_rails;
        let lat = !self.params.vertical_only;
        let length = self.length_m;
        // sin kθ from the tables shared with `rail_point`
        let slots = match self.sin_cache.0.get_mut() {
            Ok(s) => s,
            Err(e) => e.into_inner(),
        };
        for ld in loads {
            let r = if nr == 1 { 0 } else { ld.side.index() };
            let rb = &lay.rails[r];
            let x = ld.x_m.clamp(0.0, length);
            let theta = PI * x / length;
            let sin = &slots.get(theta).sin;
            let add = |fam: &ModeFamily, range: Range<usize>, force: f64, acc: &mut [f64]| {
                if force == 0.0 || fam.is_empty() {
                    return;
                }
                let g = force * fam.norm;
                for (a, s) in acc[range].iter_mut().zip(sin) {
                    *a += g * s;
                }
            };
            add(&self.vertical, rb.vertical.clone(), ld.force_n[2], acc);
            if lat {
                add(&self.lateral, rb.lateral.clone(), ld.force_n[1], acc);
                add(&self.torsion, rb.torsion.clone(), ld.moment_x_nm, acc);
                add(
                    &self.longitudinal,
                    rb.longitudinal.clone(),
                    ld.force_n[0],
                    acc,
                );
            }
        }
    }

    fn project_point(&self, field: &[f64], _wheel: usize, side: Side, x_m: f64) -> [f64; 4] {
        let r = self.rail_index(side);
        let x = x_m.clamp(0.0, self.length_m);
        let theta = PI * x / self.length_m;
        let rb = &self.layout.rails[r];
        let Ok(mut slots) = self.sin_cache.0.try_lock() else {
            let p = self.rail_point(field, field, 0, side, x_m);
            return [p.vx_m_s, p.vy_m_s, p.vz_m_s, p.roll_rate_rad_s];
        };
        let sin = &slots.get(theta).sin;
        // one dot product per family, four lanes
        let dot = |fam: &ModeFamily, range: &Range<usize>| -> f64 {
            let n = fam.len().min(range.len());
            if n == 0 {
                return 0.0;
            }
            let q = &field[range.start..range.start + n];
            let s = &sin[..n];
            let mut l = [0.0f64; 4];
            let (qc, sc) = (q.chunks_exact(4), s.chunks_exact(4));
            let (qr, sr) = (qc.remainder(), sc.remainder());
            for (a, b) in qc.zip(sc) {
                for j in 0..4 {
                    l[j] += a[j] * b[j];
                }
            }
            for (j, (a, b)) in qr.iter().zip(sr).enumerate() {
                l[j] += a * b;
            }
            fam.norm * l.iter().sum::<f64>()
        };
        let z = dot(&self.vertical, &rb.vertical);
        if self.params.vertical_only {
            return [0.0, 0.0, z, 0.0];
        }
        [
            dot(&self.longitudinal, &rb.longitudinal),
            dot(&self.lateral, &rb.lateral),
            z,
            dot(&self.torsion, &rb.torsion),
        ]
    }

    fn cross_inverse_mass(
        &self,
        _side: Side,
        _wheel_a: usize,
        x_a_m: f64,
        _wheel_b: usize,
        x_b_m: f64,
    ) -> [f64; 4] {
        self.sine_kernel(x_a_m, x_b_m)
    }

    fn highest_frequency_hz(&self) -> f64 {
        self.highest_hz
    }

    fn stable_time_step_s(&self) -> f64 {
        self.stable_dt_s
    }

    fn characteristic_frequencies(&self) -> TrackFrequencies {
        let p = &self.params;
        let r = &self.rail;
        let ei = r.young_modulus_pa * r.vertical_inertia_m4;
        let s = self.spacing_m;
        let m = r.mass_kg_per_m;
        let pp = pinned_pinned_euler_hz(ei, m, s);
        let spans = self.layout.spans;
        let pp_model = self
            .vertical
            .omega_rad_s
            .get(spans - 1)
            .map(|w| w / (2.0 * PI));
        let chain = chain_frequencies_hz(
            [m * s, 0.5 * p.sleeper_mass_kg, p.ballast_mass_kg],
            [
                p.pad_vertical_stiffness_n_per_m,
                p.ballast_stiffness_n_per_m,
                p.subgrade_stiffness_n_per_m,
            ],
        );
        TrackFrequencies {
            pinned_pinned_hz: pp,
            pinned_pinned_model_hz: pp_model,
            rail_on_pad_hz: (p.pad_vertical_stiffness_n_per_m / (m * s)).sqrt() / (2.0 * PI),
            full_track_hz: chain[0],
            sleeper_hz: chain[1],
            rail_chain_hz: chain[2],
            highest_hz: self.highest_hz,
        }
    }
}

/// The Dirichlet sum `Σ_{k=1}^{n} cos(kα) = [sin((n + ½)α) − sin(α/2)] / (2 sin(α/2))` for one
/// α and several n (`n` itself where `sin(α/2)` vanishes, α a multiple of 2π).
struct DirichletArg {
    alpha: f64,
    half_sin: f64,
    /// α − 2πm, the distance to the nearest multiple of 2π (used where sin(α/2) ≈ 0).
    residual: f64,
}

impl DirichletArg {
    fn new(alpha: f64) -> Self {
        let m = (alpha / (2.0 * PI)).round();
        DirichletArg {
            alpha,
            half_sin: (0.5 * alpha).sin(),
            residual: alpha - 2.0 * PI * m,
        }
    }

    fn cos_sum(&self, n: usize) -> f64 {
        let nf = n as f64;
        if self.half_sin.abs() < 1e-9 {
            // every cos(kα) = 1 − (kr)²/2 + …: Σ = n − r² n(n+1)(2n+1)/12 (the next term
            // is below 1e-12 relative here)
            let r = self.residual;
            return nf - r * r * nf * (nf + 1.0) * (2.0 * nf + 1.0) / 12.0;
        }
        ((nf + 0.5) * self.alpha).sin() / (2.0 * self.half_sin) - 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sin/cos tables behind a mutex keep the track `Send + Sync` (it may be shared
    /// read-only between threads for `rail_point`).
    #[test]
    fn modal_track_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<ModalTrack>();
    }

    /// The table path of `rail_point` (fill_sin_kcos + table_sums) against the fallback
    /// recurrence (point_sums) taken when the table lock is busy: the sine sums use the
    /// same lane values in the same order, so they must be bit-identical; the slope sums
    /// round `q·(k cos)` instead of `(q·k)·cos`, a relative difference of a few ε per
    /// term, so 1e-13 of Σ|q k| (lengths up to 785 modes, ragged tails).
    #[test]
    fn table_sums_match_recurrence() {
        let lens = [234usize, 378, 785, 117];
        let q: Vec<Vec<f64>> = lens
            .iter()
            .map(|&n| {
                (0..n)
                    .map(|k| ((k * 37 % 23) as f64 - 11.3) * 1e-5)
                    .collect()
            })
            .collect();
        let v: Vec<Vec<f64>> = lens
            .iter()
            .map(|&n| {
                (0..n)
                    .map(|k| ((k * 17 % 19) as f64 - 9.1) * 1e-3)
                    .collect()
            })
            .collect();
        let mut t = SinTable {
            theta: f64::NAN,
            sin: vec![0.0; 785],
            kcos: vec![0.0; 378],
        };
        for &theta in &[1e-3, 0.37, 1.0, 2.9, PI - 1e-4] {
            fill_sin_kcos(theta, &mut t.sin, &mut t.kcos);
            let fams = |i: usize| (&q[i][..], &v[i][..]);
            let fams = [fams(0), fams(1), fams(2), fams(3)];
            let a = point_sums(theta, fams);
            let b = table_sums(&t, fams);
            for f in 0..4 {
                assert_eq!(a[f][0], b[f][0], "theta {theta} family {f}");
                assert_eq!(a[f][1], b[f][1], "theta {theta} family {f}");
                let mag: f64 = q[f]
                    .iter()
                    .enumerate()
                    .map(|(k, x)| x.abs() * (k + 1) as f64)
                    .sum();
                assert!(
                    (a[f][2] - b[f][2]).abs() <= 1e-13 * mag,
                    "theta {theta} family {f}"
                );
                if f >= 2 {
                    assert_eq!(b[f][2], 0.0);
                }
            }
            // vertical-only: both tables as long as the one family (234 = 4·58 + 2)
            let mut tv = SinTable {
                theta: f64::NAN,
                sin: vec![0.0; 234],
                kcos: vec![0.0; 234],
            };
            fill_sin_kcos(theta, &mut tv.sin, &mut tv.kcos);
            let e: (&[f64], &[f64]) = (&[], &[]);
            let fv = [(&q[0][..], &v[0][..]), e, e, e];
            let (a, b) = (point_sums(theta, fv), table_sums(&tv, fv));
            assert_eq!(a[0][0], b[0][0]);
            assert_eq!(a[0][1], b[0][1]);
            assert!((a[0][2] - b[0][2]).abs() <= 1e-13 * a[0][2].abs().max(1e-30) * 1e3);
        }
    }
}
