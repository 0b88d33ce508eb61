//! Built-in finite-element wheelset: free-free modes for the flexible wheelset.
//!
//! # Model
//! - The axle lies along y (left +y), centre at the origin, and is cut into 3-D
//!   Timoshenko beam elements with its diameter steps (journals, wheel seats, gear seat,
//!   mid-axle). Every node has 6 DOFs `[ux, uy, uz, rx, ry, rz]`. Per element:
//!   axial rod (uy), torsion (ry, G J), bending in the vertical plane (uz, rx, with
//!   `rx = ∂uz/∂y` in the Euler limit) and in the horizontal plane (ux, rz, with
//!   `rz = −∂ux/∂y`), Timoshenko stiffness with Φ = 12EI/(κGAL²) and its consistent
//!   translational + rotary mass (Przemieniecki 1968; Friedman & Kosmatka 1993),
//!   shear coefficient κ = 6(1+ν)/(7+6ν) for a solid circle (Cowper 1966).
//! - Each wheel: a **hub** (lumped mass and inertias on the axle node at the wheel
//!   centre), a **rim** (a separate 6-DOF node with the rim's mass and inertias) and the
//!   **web** as a 6-component spring between hub and rim: axial (umbrella), tilt
//!   (rotations about x, z: the disc's n = 1 modes), radial and torsional. The radial
//!   stiffness is an estimate; the torsional one is the annular-plate shear formula
//!   `k = 4πGt / (1/a² − 1/b²)`; the tilt stiffness is `k_axial · r_w² / 2` (a ring of
//!   uniformly distributed axial springs at the web's outer radius r_w — an
//!   approximation of the plate's n = 1 stiffness).
//! - The gear wheel and the (wheel-mounted) brake-disc pairs are lumped masses with
//!   polar and diametral inertias (gear on its axle node; discs on the hub node).
//!
//! # Calibration (stated honestly)
//! The HXD-class geometry is not public. Two parameters were **calibrated** so that the
//! built-in default reproduces the seed's measured modes: the mid-axle diameter (first
//! bending, 81.0 Hz) and the web axial stiffness (symmetric umbrella / disc lateral
//! bending, 132.5 Hz); everything else is a physical estimate \[E\] of an HXD-class
//! wheelset (wheel seat 0.25 m, journals 0.18 m, 1.25 m wheels). [`calibrate`] is the
//! routine that found them; the tests check the two frequencies and properties the
//! calibration does not touch (total mass, mass normalisation, symmetry, convergence,
//! analytic beam frequencies).
//!
//! # Eigen-solution
//! `K φ = ω² M φ` by Cholesky reduction (M = L Lᵀ, C = L⁻¹ K L⁻ᵀ, `SymmetricEigen` of C,
//! φ = L⁻ᵀ z, so φᵀ M φ = 1). The four motion families (vertical bending, horizontal
//! bending, axial, torsion) are uncoupled in an axisymmetric, non-rotating wheelset, so
//! each is solved separately: the degenerate bending pairs then come out as pure
//! vertical and pure horizontal shapes. The six rigid-body modes (2 + 2 + 1 + 1) are
//! dropped.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use polywear_common::{check_positive, check_range, ParamError};
use serde::{Deserialize, Serialize};

use crate::error::VehicleError;
use crate::modal::{ModalSet, Mode, WheelsetPoint};
use crate::params::WheelsetParams;

/// Geometry and material of the built-in FE wheelset (scenario `[wheelset.fe]`).
/// Lateral positions of the rolling circles, journals and gear seat are those of
/// `[wheelset]` (`rolling_circle_semi_distance_m`, `journal_semi_distance_m`,
/// `gear_position_m`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct WheelsetFeParams {
    /// Young's modulus of steel, Pa. Default 2.1e11 \[C\]. Allowed 1e11 ..= 3e11.
    pub young_modulus_pa: f64,
    /// Poisson's ratio. Default 0.3 \[C\]. Allowed 0.2 ..= 0.35.
    pub poisson_ratio: f64,
    /// Density of steel, kg/m³. Default 7850 \[C\]. Allowed 7000 ..= 8500.
    pub density_kg_m3: f64,
    /// Half length of the axle (to the journal end faces), m. Default 1.10 \[E\].
    /// Allowed 0.9 ..= 1.6 and > journal centre.
    pub axle_half_length_m: f64,
    /// Journal diameter, m. Default 0.18 \[E\]. Allowed 0.08 ..= 0.3.
    pub journal_diameter_m: f64,
    /// Inner end of the journal (|y| from where the journal diameter applies), m.
    /// Default 0.90 \[E\].
    pub journal_inner_m: f64,
    /// Wheel-seat diameter, m. Default 0.25 \[E\] (parameters.md §8.2: 0.24–0.26).
    /// Allowed 0.1 ..= 0.35.
    pub wheel_seat_diameter_m: f64,
    /// Inner end of the wheel seat (|y|), m. Default 0.60 \[E\].
    pub wheel_seat_inner_m: f64,
    /// Mid-axle diameter, m. Default **0.2330 — calibrated** to the 81.0 Hz first
    /// bending. parameters.md §8.2 gives 0.20–0.22 m for HXD-class axles; the calibrated
    /// value is 6 % above that range because the lumped gear (400 kg) and wheel-mounted
    /// brake discs (2 × 180 kg) estimates are heavy (without the discs it would be
    /// 0.225 m). Allowed 0.1 ..= 0.35.
    pub mid_axle_diameter_m: f64,
    /// Gear-seat diameter, m. Default 0.25 \[E\]. Allowed 0.1 ..= 0.35.
    pub gear_seat_diameter_m: f64,
    /// Half width of the gear seat about `wheelset.gear_position_m`, m. Default 0.10 \[E\].
    /// Allowed 0 ..= 0.3.
    pub gear_seat_half_width_m: f64,
    /// Gear wheel: mass kg, polar and diametral inertia kg m². Default 400 kg, 55, 28 \[E\].
    pub gear_mass_kg: f64,
    /// Gear wheel polar inertia, kg m².
    pub gear_polar_inertia_kg_m2: f64,
    /// Gear wheel diametral inertia, kg m².
    pub gear_diametral_inertia_kg_m2: f64,
    /// Hub (with the inner web) of one wheel: mass, kg. Default 150 \[E\].
    pub hub_mass_kg: f64,
    /// Hub polar inertia, kg m². Default 6 \[E\].
    pub hub_polar_inertia_kg_m2: f64,
    /// Hub diametral inertia, kg m². Default 4 \[E\].
    pub hub_diametral_inertia_kg_m2: f64,
    /// Rim (with the outer web) of one wheel: mass, kg. Default 450 \[E\] (a 1.25 m wheel of
    /// about 600 kg in total).
    pub rim_mass_kg: f64,
    /// Rim polar inertia, kg m². Default 140 (450 kg at 0.56 m) \[E\].
    pub rim_polar_inertia_kg_m2: f64,
    /// Rim diametral inertia, kg m². Default 71 (ring: I_p/2 + m w²/12) \[E\].
    pub rim_diametral_inertia_kg_m2: f64,
    /// Wheel-mounted brake-disc pair of one wheel (lumped on the hub): mass, kg.
    /// Default 180 \[E\]; 0 for none.
    pub brake_disc_mass_kg: f64,
    /// Brake-disc pair polar inertia, kg m². Default 32 \[E\].
    pub brake_disc_polar_inertia_kg_m2: f64,
    /// Brake-disc pair diametral inertia, kg m². Default 16 \[E\].
    pub brake_disc_diametral_inertia_kg_m2: f64,
    /// Web axial (umbrella) stiffness between hub and rim, N/m. Default **3.201e8 —
    /// calibrated** to the 132.5 Hz symmetric umbrella / disc lateral bending mode.
    /// Allowed 1e6 ..= 1e11.
    pub web_axial_stiffness_n_per_m: f64,
    /// Outer radius of the web (rim inner radius) r_w, m, for the tilt stiffness
    /// `k_axial r_w²/2`. Default 0.55 \[E\]. Allowed 0.2 ..= 0.7.
    pub web_outer_radius_m: f64,
    /// Inner radius of the web (hub outer radius), m, for the torsional stiffness.
    /// Default 0.20 \[E\]. Allowed 0.1 ..= 0.5 and < `web_outer_radius_m`.
    pub web_inner_radius_m: f64,
    /// Web thickness, m, for the torsional stiffness. Default 0.03 \[E\]. Allowed 0.01 ..= 0.1.
    pub web_thickness_m: f64,
    /// Web radial (in-plane) stiffness, N/m. Default 5e9 \[E\]. Allowed 1e7 ..= 1e12.
    pub web_radial_stiffness_n_per_m: f64,
    /// Largest beam element length, m. Default 0.04. Allowed 0.005 ..= 0.2.
    pub max_element_length_m: f64,
}

impl Default for WheelsetFeParams {
    fn default() -> Self {
        WheelsetFeParams {
            young_modulus_pa: 2.1e11,
            poisson_ratio: 0.3,
            density_kg_m3: 7850.0,
            axle_half_length_m: 1.10,
            journal_diameter_m: 0.18,
            journal_inner_m: 0.90,
            wheel_seat_diameter_m: 0.25,
            wheel_seat_inner_m: 0.60,
            mid_axle_diameter_m: 0.23301,
            gear_seat_diameter_m: 0.25,
            gear_seat_half_width_m: 0.10,
            gear_mass_kg: 400.0,
            gear_polar_inertia_kg_m2: 55.0,
            gear_diametral_inertia_kg_m2: 28.0,
            hub_mass_kg: 150.0,
            hub_polar_inertia_kg_m2: 6.0,
            hub_diametral_inertia_kg_m2: 4.0,
            rim_mass_kg: 450.0,
            rim_polar_inertia_kg_m2: 140.0,
            rim_diametral_inertia_kg_m2: 71.0,
            brake_disc_mass_kg: 180.0,
            brake_disc_polar_inertia_kg_m2: 32.0,
            brake_disc_diametral_inertia_kg_m2: 16.0,
            web_axial_stiffness_n_per_m: 3.20121e8,
            web_outer_radius_m: 0.55,
            web_inner_radius_m: 0.20,
            web_thickness_m: 0.03,
            web_radial_stiffness_n_per_m: 5e9,
            max_element_length_m: 0.04,
        }
    }
}

impl WheelsetFeParams {
    /// Check the ranges (keys relative to `[wheelset.fe]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("young_modulus_pa", self.young_modulus_pa, 1e11, 3e11)?;
        check_range("poisson_ratio", self.poisson_ratio, 0.2, 0.35)?;
        check_range("density_kg_m3", self.density_kg_m3, 7000.0, 8500.0)?;
        check_range("axle_half_length_m", self.axle_half_length_m, 0.9, 1.6)?;
        check_range("journal_diameter_m", self.journal_diameter_m, 0.08, 0.3)?;
        check_range(
            "journal_inner_m",
            self.journal_inner_m,
            0.6,
            self.axle_half_length_m,
        )?;
        check_range(
            "wheel_seat_diameter_m",
            self.wheel_seat_diameter_m,
            0.1,
            0.35,
        )?;
        check_range(
            "wheel_seat_inner_m",
            self.wheel_seat_inner_m,
            0.2,
            self.journal_inner_m,
        )?;
        check_range("mid_axle_diameter_m", self.mid_axle_diameter_m, 0.1, 0.35)?;
        check_range("gear_seat_diameter_m", self.gear_seat_diameter_m, 0.1, 0.35)?;
        check_range(
            "gear_seat_half_width_m",
            self.gear_seat_half_width_m,
            0.0,
            0.3,
        )?;
        for (k, v) in [
            ("gear_mass_kg", self.gear_mass_kg),
            ("gear_polar_inertia_kg_m2", self.gear_polar_inertia_kg_m2),
            (
                "gear_diametral_inertia_kg_m2",
                self.gear_diametral_inertia_kg_m2,
            ),
            ("brake_disc_mass_kg", self.brake_disc_mass_kg),
            (
                "brake_disc_polar_inertia_kg_m2",
                self.brake_disc_polar_inertia_kg_m2,
            ),
            (
                "brake_disc_diametral_inertia_kg_m2",
                self.brake_disc_diametral_inertia_kg_m2,
            ),
            ("hub_polar_inertia_kg_m2", self.hub_polar_inertia_kg_m2),
            (
                "hub_diametral_inertia_kg_m2",
                self.hub_diametral_inertia_kg_m2,
            ),
        ] {
            check_range(k, v, 0.0, 5000.0)?;
        }
        check_range("hub_mass_kg", self.hub_mass_kg, 0.0, 2000.0)?;
        check_range("rim_mass_kg", self.rim_mass_kg, 1.0, 2000.0)?;
        check_range(
            "rim_polar_inertia_kg_m2",
            self.rim_polar_inertia_kg_m2,
            0.01,
            2000.0,
        )?;
        check_range(
            "rim_diametral_inertia_kg_m2",
            self.rim_diametral_inertia_kg_m2,
            0.01,
            2000.0,
        )?;
        check_range(
            "web_axial_stiffness_n_per_m",
            self.web_axial_stiffness_n_per_m,
            1e6,
            1e11,
        )?;
        check_range("web_outer_radius_m", self.web_outer_radius_m, 0.2, 0.7)?;
        check_range("web_inner_radius_m", self.web_inner_radius_m, 0.1, 0.5)?;
        if self.web_inner_radius_m >= self.web_outer_radius_m {
            return Err(ParamError::new(
                "web_inner_radius_m",
                self.web_inner_radius_m,
                format!("< web_outer_radius_m = {}", self.web_outer_radius_m),
            ));
        }
        check_range("web_thickness_m", self.web_thickness_m, 0.01, 0.1)?;
        check_range(
            "web_radial_stiffness_n_per_m",
            self.web_radial_stiffness_n_per_m,
            1e7,
            1e12,
        )?;
        check_range(
            "max_element_length_m",
            self.max_element_length_m,
            0.005,
            0.2,
        )?;
        check_positive("young_modulus_pa", self.young_modulus_pa)?;
        Ok(())
    }

    /// Web tilt stiffness `k_axial r_w² / 2`, N m/rad.
    pub fn web_tilt_stiffness_nm_per_rad(&self) -> f64 {
        0.5 * self.web_axial_stiffness_n_per_m * self.web_outer_radius_m.powi(2)
    }

    /// Web torsional stiffness `4πGt / (1/a² − 1/b²)` (annular plate in shear), N m/rad.
    pub fn web_torsional_stiffness_nm_per_rad(&self) -> f64 {
        let g = self.young_modulus_pa / (2.0 * (1.0 + self.poisson_ratio));
        let (a, b) = (self.web_inner_radius_m, self.web_outer_radius_m);
        4.0 * std::f64::consts::PI * g * self.web_thickness_m / (1.0 / (a * a) - 1.0 / (b * b))
    }
}

/// Family of a mode (the uncoupled DOF groups of the non-rotating axisymmetric wheelset).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Bending in the vertical plane (uz, rx).
    Vertical,
    /// Bending in the horizontal plane (ux, rz).
    Longitudinal,
    /// Axial motion (uy): axle extension and the wheels' umbrella modes.
    Axial,
    /// Torsion (ry).
    Torsion,
}

impl Family {
    const ALL: [Family; 4] = [
        Family::Vertical,
        Family::Longitudinal,
        Family::Axial,
        Family::Torsion,
    ];
    fn dof_offsets(self) -> &'static [usize] {
        match self {
            Family::Vertical => &[2, 3],
            Family::Longitudinal => &[0, 5],
            Family::Axial => &[1],
            Family::Torsion => &[4],
        }
    }
    fn n_rigid(self) -> usize {
        match self {
            Family::Vertical | Family::Longitudinal => 2,
            _ => 1,
        }
    }
}

/// A general free-free assembly of 6-DOF nodes: beams along y, lumped masses and
/// 6-component springs. Dense matrices (a few hundred DOFs).
#[derive(Clone, Debug)]
pub struct BeamAssembly {
    /// Lateral position of every node, m (rim nodes share their hub's position).
    pub node_y: Vec<f64>,
    /// Stiffness, 6 n_nodes square.
    pub k: DMatrix<f64>,
    /// Mass, 6 n_nodes square.
    pub m: DMatrix<f64>,
    /// Web springs (hub node, rim node, stiffness diagonal), for the energy split of names.
    webs: Vec<(usize, usize, [f64; 6])>,
}

/// Material of a beam element.
#[derive(Clone, Copy, Debug)]
pub struct Material {
    /// Young's modulus, Pa.
    pub young_pa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Density, kg/m³.
    pub density: f64,
}

/// A free-free mode of an assembly.
#[derive(Clone, Debug)]
pub struct FeMode {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Family.
    pub family: Family,
    /// Mass-normalised DOF vector (6 per node).
    pub vector: Vec<f64>,
}

impl BeamAssembly {
    /// An assembly with nodes at `node_y` (no elements yet).
    pub fn new(node_y: Vec<f64>) -> Self {
        let n = 6 * node_y.len();
        BeamAssembly {
            node_y,
            k: DMatrix::zeros(n, n),
            m: DMatrix::zeros(n, n),
            webs: Vec::new(),
        }
    }

    /// Add a node (e.g. a rim) at lateral position `y`; returns its index.
    pub fn add_node(&mut self, y: f64) -> usize {
        let n_old = self.k.nrows();
        self.node_y.push(y);
        let n = n_old + 6;
        self.k = self.k.clone().resize(n, n, 0.0);
        self.m = self.m.clone().resize(n, n, 0.0);
        self.node_y.len() - 1
    }

    /// Total mass (sum of the translational mass in x of a rigid translation), kg.
    pub fn total_mass_kg(&self) -> f64 {
        let n = self.k.nrows();
        let mut t = DVector::zeros(n);
        for i in 0..n / 6 {
            t[6 * i] = 1.0;
        }
        (t.transpose() * &self.m * &t)[(0, 0)]
    }

    /// A Timoshenko beam of solid circular section, diameter `d` m, between nodes `i`
    /// and `j` (j further along +y).
    pub fn add_beam(&mut self, i: usize, j: usize, d: f64, mat: Material) {
        let l = self.node_y[j] - self.node_y[i];
        let area = std::f64::consts::PI * d * d / 4.0;
        let inertia = std::f64::consts::PI * d.powi(4) / 64.0;
        let polar = 2.0 * inertia;
        let g = mat.young_pa / (2.0 * (1.0 + mat.poisson));
        let kappa = 6.0 * (1.0 + mat.poisson) / (7.0 + 6.0 * mat.poisson);
        let (kb, mb) = timoshenko(
            l,
            mat.young_pa * inertia,
            kappa * g * area,
            mat.density * area,
            mat.density * inertia,
        );
        // Vertical plane: (uz, rx) with rx = w'.
        let vz = [6 * i + 2, 6 * i + 3, 6 * j + 2, 6 * j + 3];
        // Horizontal plane: (ux, −rz).
        let vx = [6 * i, 6 * i + 5, 6 * j, 6 * j + 5];
        let sx = [1.0, -1.0, 1.0, -1.0];
        for a in 0..4 {
            for b in 0..4 {
                self.k[(vz[a], vz[b])] += kb[a][b];
                self.m[(vz[a], vz[b])] += mb[a][b];
                self.k[(vx[a], vx[b])] += sx[a] * sx[b] * kb[a][b];
                self.m[(vx[a], vx[b])] += sx[a] * sx[b] * mb[a][b];
            }
        }
        // Axial rod (uy) and torsion (ry).
        let ka = mat.young_pa * area / l;
        let ma = mat.density * area * l / 6.0;
        let kt = g * polar / l;
        let mt = mat.density * polar * l / 6.0;
        for (off, kk, mm) in [(1usize, ka, ma), (4usize, kt, mt)] {
            let (p, q) = (6 * i + off, 6 * j + off);
            self.k[(p, p)] += kk;
            self.k[(q, q)] += kk;
            self.k[(p, q)] -= kk;
            self.k[(q, p)] -= kk;
            self.m[(p, p)] += 2.0 * mm;
            self.m[(q, q)] += 2.0 * mm;
            self.m[(p, q)] += mm;
            self.m[(q, p)] += mm;
        }
    }

    /// A lumped mass with polar (about y) and diametral inertias on node `i`.
    pub fn add_lumped(&mut self, i: usize, mass: f64, polar: f64, diametral: f64) {
        let d = [mass, mass, mass, diametral, polar, diametral];
        for (a, v) in d.iter().enumerate() {
            self.m[(6 * i + a, 6 * i + a)] += v;
        }
    }

    /// A 6-component spring (diagonal stiffness in `[ux, uy, uz, rx, ry, rz]`) between
    /// coincident nodes `i` and `j`.
    pub fn add_spring(&mut self, i: usize, j: usize, k: [f64; 6]) {
        for (a, kk) in k.iter().enumerate() {
            let (p, q) = (6 * i + a, 6 * j + a);
            self.k[(p, p)] += kk;
            self.k[(q, q)] += kk;
            self.k[(p, q)] -= kk;
            self.k[(q, p)] -= kk;
        }
        self.webs.push((i, j, k));
    }

    /// Free-free modes of each family, rigid-body modes dropped, ascending in frequency;
    /// `fixed` lists DOFs held at zero (empty for free-free; then the rigid modes of each
    /// family are dropped, otherwise none are).
    pub fn modes(&self, fixed: &[usize]) -> Result<Vec<FeMode>, VehicleError> {
        let n = self.k.nrows();
        let mut out = Vec::new();
        for fam in Family::ALL {
            let idx: Vec<usize> = (0..n)
                .filter(|d| fam.dof_offsets().contains(&(d % 6)) && !fixed.contains(d))
                .collect();
            let mg = DMatrix::from_fn(idx.len(), idx.len(), |a, b| self.m[(idx[a], idx[b])]);
            let kg = DMatrix::from_fn(idx.len(), idx.len(), |a, b| self.k[(idx[a], idx[b])]);
            let chol = mg.cholesky().ok_or_else(|| {
                VehicleError::Fe(format!("{fam:?} mass matrix not positive definite"))
            })?;
            let l = chol.l();
            let y = l
                .solve_lower_triangular(&kg)
                .ok_or_else(|| VehicleError::Fe("triangular solve".into()))?;
            let c = l
                .solve_lower_triangular(&y.transpose())
                .ok_or_else(|| VehicleError::Fe("triangular solve".into()))?;
            let c = 0.5 * (&c + c.transpose());
            let eig = SymmetricEigen::new(c);
            let mut order: Vec<usize> = (0..idx.len()).collect();
            order.sort_by(|a, b| eig.eigenvalues[*a].total_cmp(&eig.eigenvalues[*b]));
            let skip = if fixed.is_empty() { fam.n_rigid() } else { 0 };
            let lt = l.transpose();
            for (rank, &col) in order.iter().enumerate() {
                let lam = eig.eigenvalues[col];
                let f = lam.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
                if rank < skip {
                    if f > 1.0 {
                        return Err(VehicleError::Fe(format!(
                            "{fam:?}: expected rigid-body mode near 0 Hz, found {f:.3} Hz"
                        )));
                    }
                    continue;
                }
                let z = eig.eigenvectors.column(col).into_owned();
                let phi = lt
                    .solve_upper_triangular(&z)
                    .ok_or_else(|| VehicleError::Fe("back substitution".into()))?;
                let mut v = vec![0.0; n];
                for (a, &d) in idx.iter().enumerate() {
                    v[d] = phi[a];
                }
                out.push(FeMode {
                    frequency_hz: f,
                    family: fam,
                    vector: v,
                });
            }
        }
        out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        Ok(out)
    }

    /// Fraction of the strain energy of `v` stored in the web springs' tilt components.
    fn web_tilt_fraction(&self, v: &[f64]) -> f64 {
        let total = {
            let x = DVector::from_column_slice(v);
            0.5 * (x.transpose() * &self.k * &x)[(0, 0)]
        };
        let mut web = 0.0;
        for (i, j, k) in &self.webs {
            for a in [3usize, 5] {
                let d = v[6 * j + a] - v[6 * i + a];
                web += 0.5 * k[a] * d * d;
            }
        }
        if total > 0.0 {
            web / total
        } else {
            0.0
        }
    }
}

/// Timoshenko beam element in one plane, DOFs (w1, θ1, w2, θ2) with θ = w' in the Euler
/// limit: stiffness and consistent (translational + rotary) mass.
/// `ei` bending stiffness, `kga` shear stiffness κGA, `rho_a` mass per length,
/// `rho_i` rotary inertia per length.
fn timoshenko(l: f64, ei: f64, kga: f64, rho_a: f64, rho_i: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let phi = 12.0 * ei / (kga * l * l);
    let f = ei / ((1.0 + phi) * l.powi(3));
    let l2 = l * l;
    let k = [
        [12.0 * f, 6.0 * l * f, -12.0 * f, 6.0 * l * f],
        [
            6.0 * l * f,
            (4.0 + phi) * l2 * f,
            -6.0 * l * f,
            (2.0 - phi) * l2 * f,
        ],
        [-12.0 * f, -6.0 * l * f, 12.0 * f, -6.0 * l * f],
        [
            6.0 * l * f,
            (2.0 - phi) * l2 * f,
            -6.0 * l * f,
            (4.0 + phi) * l2 * f,
        ],
    ];
    let p2 = phi * phi;
    let a1 = 13.0 / 35.0 + 7.0 * phi / 10.0 + p2 / 3.0;
    let b1 = (11.0 / 210.0 + 11.0 * phi / 120.0 + p2 / 24.0) * l;
    let a2 = 9.0 / 70.0 + 3.0 * phi / 10.0 + p2 / 6.0;
    let b2 = (13.0 / 420.0 + 3.0 * phi / 40.0 + p2 / 24.0) * l;
    let c1 = (1.0 / 105.0 + phi / 60.0 + p2 / 120.0) * l2;
    let c2 = (1.0 / 140.0 + phi / 60.0 + p2 / 120.0) * l2;
    let mt = rho_a * l / (1.0 + phi).powi(2);
    let t = [
        [a1, b1, a2, -b2],
        [b1, c1, b2, -c2],
        [a2, b2, a1, -b1],
        [-b2, -c2, -b1, c1],
    ];
    let mr = rho_i / ((1.0 + phi).powi(2) * l);
    let e = (0.1 - phi / 2.0) * l;
    let g1 = (2.0 / 15.0 + phi / 6.0 + p2 / 3.0) * l2;
    let g2 = (-1.0 / 30.0 - phi / 6.0 + p2 / 6.0) * l2;
    let r = [
        [1.2, e, -1.2, e],
        [e, g1, -e, g2],
        [-1.2, -e, 1.2, -e],
        [e, g2, -e, g1],
    ];
    let mut m = [[0.0; 4]; 4];
    for a in 0..4 {
        for b in 0..4 {
            m[a][b] = mt * t[a][b] + mr * r[a][b];
        }
    }
    (k, m)
}

/// Node positions between `-half` and `half` with element length ≤ `h`, containing
/// every position of `must` (sorted, deduplicated).
pub fn mesh(half: f64, must: &[f64], h: f64) -> Vec<f64> {
    let mut bp: Vec<f64> = must.iter().copied().filter(|y| y.abs() <= half).collect();
    bp.push(-half);
    bp.push(half);
    bp.sort_by(|a, b| a.total_cmp(b));
    bp.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut nodes = vec![bp[0]];
    for w in bp.windows(2) {
        let n = ((w[1] - w[0]) / h).ceil().max(1.0) as usize;
        for k in 1..=n {
            nodes.push(w[0] + (w[1] - w[0]) * k as f64 / n as f64);
        }
    }
    nodes
}

/// The built-in wheelset as an assembly, with the node indices of its points.
#[derive(Clone, Debug)]
pub struct WheelsetFe {
    /// The assembly.
    pub assembly: BeamAssembly,
    /// Node of each [`WheelsetPoint`] (wheels: the rim nodes).
    pub point_nodes: [usize; 5],
    /// Offsets of the contact points from their rim nodes, m (`(0, 0, −r₀)`).
    pub contact_offset_m: [f64; 3],
    /// Hub nodes (left, right).
    pub hub_nodes: [usize; 2],
    /// Sum of the masses of all parts, computed from the parameters, kg.
    pub parts_mass_kg: f64,
}

impl WheelsetFe {
    /// Build the FE model from the wheelset parameters.
    pub fn new(ws: &WheelsetParams) -> Result<Self, VehicleError> {
        ws.validate()?;
        let p = &ws.fe;
        if ws.journal_semi_distance_m >= p.axle_half_length_m
            || ws.journal_semi_distance_m <= p.journal_inner_m
        {
            return Err(ParamError::new(
                "journal_semi_distance_m",
                ws.journal_semi_distance_m,
                format!(
                    "inside the journal, {} .. {}",
                    p.journal_inner_m, p.axle_half_length_m
                ),
            )
            .into());
        }
        let b = ws.rolling_circle_semi_distance_m;
        let yg = ws.gear_position_m;
        let (gs0, gs1) = (yg - p.gear_seat_half_width_m, yg + p.gear_seat_half_width_m);
        let must = [
            -ws.journal_semi_distance_m,
            ws.journal_semi_distance_m,
            -p.journal_inner_m,
            p.journal_inner_m,
            -b,
            b,
            -p.wheel_seat_inner_m,
            p.wheel_seat_inner_m,
            gs0,
            gs1,
            yg,
            0.0,
        ];
        let ys = mesh(p.axle_half_length_m, &must, p.max_element_length_m);
        let mat = Material {
            young_pa: p.young_modulus_pa,
            poisson: p.poisson_ratio,
            density: p.density_kg_m3,
        };
        let diameter = |y: f64| -> f64 {
            let a = y.abs();
            if a >= p.journal_inner_m {
                p.journal_diameter_m
            } else if a >= p.wheel_seat_inner_m {
                p.wheel_seat_diameter_m
            } else if y >= gs0 && y <= gs1 {
                p.gear_seat_diameter_m
            } else {
                p.mid_axle_diameter_m
            }
        };
        let mut asm = BeamAssembly::new(ys.clone());
        let mut axle_mass = 0.0;
        for e in 0..ys.len() - 1 {
            let mid = 0.5 * (ys[e] + ys[e + 1]);
            let d = diameter(mid);
            asm.add_beam(e, e + 1, d, mat);
            axle_mass += p.density_kg_m3 * std::f64::consts::PI * d * d / 4.0 * (ys[e + 1] - ys[e]);
        }
        let find = |y: f64| -> usize {
            ys.iter()
                .enumerate()
                .min_by(|a, b| (a.1 - y).abs().total_cmp(&(b.1 - y).abs()))
                .map(|(i, _)| i)
                .unwrap()
        };
        let hub_l = find(b);
        let hub_r = find(-b);
        let gear = find(yg);
        asm.add_lumped(
            gear,
            p.gear_mass_kg,
            p.gear_polar_inertia_kg_m2,
            p.gear_diametral_inertia_kg_m2,
        );
        let kt = p.web_tilt_stiffness_nm_per_rad();
        let web = [
            p.web_radial_stiffness_n_per_m,
            p.web_axial_stiffness_n_per_m,
            p.web_radial_stiffness_n_per_m,
            kt,
            p.web_torsional_stiffness_nm_per_rad(),
            kt,
        ];
        let mut rims = [0usize; 2];
        for (s, hub) in [hub_l, hub_r].iter().enumerate() {
            asm.add_lumped(
                *hub,
                p.hub_mass_kg,
                p.hub_polar_inertia_kg_m2,
                p.hub_diametral_inertia_kg_m2,
            );
            asm.add_lumped(
                *hub,
                p.brake_disc_mass_kg,
                p.brake_disc_polar_inertia_kg_m2,
                p.brake_disc_diametral_inertia_kg_m2,
            );
            let rim = asm.add_node(asm.node_y[*hub]);
            asm.add_lumped(
                rim,
                p.rim_mass_kg,
                p.rim_polar_inertia_kg_m2,
                p.rim_diametral_inertia_kg_m2,
            );
            asm.add_spring(*hub, rim, web);
            rims[s] = rim;
        }
        let parts = axle_mass
            + p.gear_mass_kg
            + 2.0 * (p.hub_mass_kg + p.brake_disc_mass_kg + p.rim_mass_kg);
        Ok(WheelsetFe {
            point_nodes: [
                rims[0],
                rims[1],
                find(ws.journal_semi_distance_m),
                find(-ws.journal_semi_distance_m),
                gear,
            ],
            contact_offset_m: [0.0, 0.0, -ws.rolling_radius_m()],
            hub_nodes: [hub_l, hub_r],
            assembly: asm,
            parts_mass_kg: parts,
        })
    }

    /// Shape `[ux, uy, uz, rx, ry, rz]` of a DOF vector at a point (wheels: at the
    /// contact point, rim translation + rim rotation × (0, 0, −r₀)).
    pub fn point_shape(&self, v: &[f64], p: WheelsetPoint) -> [f64; 6] {
        let n = self.point_nodes[p.index()];
        let mut s = [0.0; 6];
        s.copy_from_slice(&v[6 * n..6 * n + 6]);
        if matches!(p, WheelsetPoint::WheelLeft | WheelsetPoint::WheelRight) {
            let o = self.contact_offset_m;
            let r = [s[3], s[4], s[5]];
            s[0] += r[1] * o[2] - r[2] * o[1];
            s[1] += r[2] * o[0] - r[0] * o[2];
            s[2] += r[0] * o[1] - r[1] * o[0];
        }
        s
    }

    /// The free-free flexible modes with their names.
    pub fn fe_modes(&self) -> Result<Vec<(FeMode, String)>, VehicleError> {
        let modes = self.assembly.modes(&[])?;
        let mut counters = [0usize; 4];
        let mut out = Vec::new();
        for m in modes {
            let name = self.name(&m, &mut counters);
            out.push((m, name));
        }
        Ok(out)
    }

    fn name(&self, m: &FeMode, counters: &mut [usize; 4]) -> String {
        let v = &m.vector;
        let [rl, rr] = [self.point_nodes[0], self.point_nodes[1]];
        let [hl, hr] = self.hub_nodes;
        let ord = |k: usize| -> String {
            match k {
                1 => "1st".into(),
                2 => "2nd".into(),
                3 => "3rd".into(),
                k => format!("{k}th"),
            }
        };
        match m.family {
            Family::Vertical | Family::Longitudinal => {
                let plane = if m.family == Family::Vertical {
                    "vertical"
                } else {
                    "longitudinal"
                };
                if self.assembly.web_tilt_fraction(v) > 0.5 {
                    let a = if m.family == Family::Vertical { 3 } else { 5 };
                    let (tl, tr) = (v[6 * rl + a] - v[6 * hl + a], v[6 * rr + a] - v[6 * hr + a]);
                    let sym = if tl * tr > 0.0 {
                        "in phase"
                    } else {
                        "in antiphase"
                    };
                    format!("wheel-disc tilt, n=1 web mode ({plane}, wheels {sym})")
                } else {
                    let c = if m.family == Family::Vertical { 0 } else { 1 };
                    counters[c] += 1;
                    format!("{} bending ({plane})", ord(counters[c]))
                }
            }
            Family::Axial => {
                let (dl, dr) = (v[6 * rl + 1] - v[6 * hl + 1], v[6 * rr + 1] - v[6 * hr + 1]);
                let (al, ar) = (v[6 * rl + 1], v[6 * rr + 1]);
                let web = dl * dl + dr * dr;
                let abs = al * al + ar * ar;
                if web > 0.25 * abs {
                    if dl * dr < 0.0 {
                        "umbrella / wheel-disc lateral bending (symmetric)".into()
                    } else {
                        "wheel-disc lateral bending (antisymmetric, axle axial)".into()
                    }
                } else {
                    counters[2] += 1;
                    format!("{} axial (axle extension)", ord(counters[2]))
                }
            }
            Family::Torsion => {
                counters[3] += 1;
                format!("{} torsion", ord(counters[3]))
            }
        }
    }

    /// The modal set (point shapes in the CONTRACT format), up to `max_frequency_hz`.
    pub fn modal_set(&self, max_frequency_hz: f64) -> Result<ModalSet, VehicleError> {
        let mut modes = Vec::new();
        for (m, name) in self.fe_modes()? {
            if m.frequency_hz > max_frequency_hz {
                continue;
            }
            let mut shapes = [[0.0; 6]; 5];
            for p in WheelsetPoint::ALL {
                shapes[p.index()] = self.point_shape(&m.vector, p);
            }
            modes.push(Mode {
                frequency_hz: m.frequency_hz,
                damping_ratio: None,
                name,
                shapes,
            });
        }
        Ok(ModalSet { modes })
    }
}

/// Free-free modes of the built-in FE wheelset of `ws`, up to `ws.max_mode_frequency_hz`.
pub fn modes(ws: &WheelsetParams) -> Result<ModalSet, VehicleError> {
    WheelsetFe::new(ws)?.modal_set(ws.max_mode_frequency_hz)
}

/// Frequencies of the two calibration targets of a wheelset: (first vertical bending,
/// symmetric umbrella), Hz.
pub fn calibration_frequencies(ws: &WheelsetParams) -> Result<(f64, f64), VehicleError> {
    let fe = WheelsetFe::new(ws)?;
    let modes = fe.fe_modes()?;
    let bend = modes
        .iter()
        .find(|(_, n)| n == "1st bending (vertical)")
        .map(|(m, _)| m.frequency_hz)
        .ok_or_else(|| VehicleError::Fe("no first vertical bending mode".into()))?;
    let umb = modes
        .iter()
        .find(|(_, n)| n.starts_with("umbrella"))
        .map(|(m, _)| m.frequency_hz)
        .ok_or_else(|| VehicleError::Fe("no umbrella mode".into()))?;
    Ok((bend, umb))
}

/// The calibration that set the defaults: adjusts `fe.mid_axle_diameter_m` and
/// `fe.web_axial_stiffness_n_per_m` (Newton iteration on log-parameters with a
/// finite-difference Jacobian) until the first vertical bending and the symmetric
/// umbrella mode hit `targets_hz` (seed: 81.0, 132.5). Returns the calibrated parameters.
pub fn calibrate(
    ws: &WheelsetParams,
    targets_hz: (f64, f64),
) -> Result<WheelsetParams, VehicleError> {
    let mut w = ws.clone();
    for _ in 0..30 {
        let (f1, f2) = calibration_frequencies(&w)?;
        let r = [(f1 / targets_hz.0).ln(), (f2 / targets_hz.1).ln()];
        if r[0].abs() < 1e-6 && r[1].abs() < 1e-6 {
            return Ok(w);
        }
        let h: f64 = 1e-4;
        let mut jac = [[0.0; 2]; 2];
        #[allow(clippy::needless_range_loop)]
        for c in 0..2 {
            let mut t = w.clone();
            if c == 0 {
                t.fe.mid_axle_diameter_m *= h.exp();
            } else {
                t.fe.web_axial_stiffness_n_per_m *= h.exp();
            }
            let (g1, g2) = calibration_frequencies(&t)?;
            jac[0][c] = ((g1 / targets_hz.0).ln() - r[0]) / h;
            jac[1][c] = ((g2 / targets_hz.1).ln() - r[1]) / h;
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        if det.abs() < 1e-12 {
            return Err(VehicleError::Fe("calibration Jacobian singular".into()));
        }
        let dx = [
            -(jac[1][1] * r[0] - jac[0][1] * r[1]) / det,
            -(-jac[1][0] * r[0] + jac[0][0] * r[1]) / det,
        ];
        w.fe.mid_axle_diameter_m *= dx[0].clamp(-0.3, 0.3).exp();
        w.fe.web_axial_stiffness_n_per_m *= dx[1].clamp(-1.0, 1.0).exp();
        w.fe.validate()
            .map_err(|e| VehicleError::Fe(format!("calibration left the range: {e}")))?;
    }
    Err(VehicleError::Fe("calibration did not converge".into()))
}
