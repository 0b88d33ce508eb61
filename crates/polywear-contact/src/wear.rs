//! Wear inside one contact patch, from the element fields of FASTSIM or FaStrip.
//!
//! * **USFD** (Lewis & Dwyer-Joyce 2004; Braghin et al., Wear 261 (2006) 1253–1264), R8T wheel
//!   steel against UIC60 900A rail (parameters.md §4): wear rate `K` in µg/(m·mm²) of the
//!   frictional power density `Tγ/A = |p·s|` in N/mm² — mild `5.3 Tγ/A` below 10.4, severe
//!   `55` up to 77.2, catastrophic `61.9 Tγ/A − 4778.7` above. The published catastrophic line
//!   starts near 0 at 77.2 and passes 55 again at 78.09: by default ([`UsfdDip::Clamp`]) the
//!   rate is held at 55 on that short interval (`max(55, 61.9 Tγ/A − 4778.7)`), making K
//!   continuous and monotone, which a wear-feedback loop needs; [`UsfdDip::Published`] keeps the
//!   published form.
//! * **Archard / KTH** (Jendel, Wear 253 (2002) 89–99): depth rate `k p |s| / H` per unit
//!   rolled distance, with the dimensionless wear coefficient `k` from Jendel's map of
//!   contact pressure and sliding velocity. Values used (Jendel 2002, Fig. 2, as reproduced
//!   in later KTH papers, tag \[C\], not checked against the paper itself): `k = 300e-4` for
//!   `p > 0.8 H` (seizure); otherwise `k = 5e-4` for sliding speed below 0.2 m/s (mild),
//!   `35e-4` for 0.2–0.7 m/s (severe) and `5e-4` above 0.7 m/s; `H = 3.5 GPa` (the map
//!   normalises the pressure with the hardness of the softer material).
//! * **Wear number** (seed Eq. 12 with the rigid slip of Eq. 13):
//!   `W = ∬ (|q_x (ξ − φy)| + |q_y (η + φx)|) dA`, N.
//!
//! Per element the material of a wheel point passing the element for its length Δx loses the
//! depth `Δz = K Δx / ρ` (USFD, K converted to kg/(m·m²)) or `k p |s| Δx / H` (Archard); the
//! depth removed by one passage of the patch is the along-x sum per strip, and the per-pass
//! depth of the patch is its maximum over the strips (seed Eq. 11).

use crate::patch::ElementFields;
use polywear_common::{check_positive, ParamError};
use serde::{Deserialize, Serialize};

/// How the USFD dip just above 77.2 N/mm² is treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum UsfdDip {
    /// `K3 = max(55, 61.9 Tγ/A − 4778.7)`: continuous and monotone (default).
    #[default]
    Clamp,
    /// The published piecewise form (drops to ≈0 at 77.2).
    Published,
}

/// USFD wear function parameters (R8T wheel steel, parameters.md §4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UsfdParams {
    /// Mild-regime slope, µg/(m·mm²) per N/mm². Default 5.3 \[V\].
    pub k1_slope: f64,
    /// Mild/severe boundary of Tγ/A, N/mm². Default 10.4 \[V\].
    pub t1_n_per_mm2: f64,
    /// Severe-regime rate, µg/(m·mm²). Default 55.0 \[V\].
    pub k2: f64,
    /// Severe/catastrophic boundary, N/mm². Default 77.2 \[V\].
    pub t2_n_per_mm2: f64,
    /// Catastrophic slope. Default 61.9 \[V\].
    pub k3_slope: f64,
    /// Catastrophic offset (subtracted). Default 4778.7 \[V\].
    pub k3_offset: f64,
    /// Treatment of the dip at 77.2 (default `clamp`).
    pub dip: UsfdDip,
}

impl Default for UsfdParams {
    fn default() -> Self {
        UsfdParams {
            k1_slope: 5.3,
            t1_n_per_mm2: 10.4,
            k2: 55.0,
            t2_n_per_mm2: 77.2,
            k3_slope: 61.9,
            k3_offset: 4778.7,
            dip: UsfdDip::Clamp,
        }
    }
}

impl UsfdParams {
    /// Check the parameters (rates and bounds positive, `t1 < t2`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("k1_slope", self.k1_slope)?;
        check_positive("t1_n_per_mm2", self.t1_n_per_mm2)?;
        check_positive("k2", self.k2)?;
        check_positive("k3_slope", self.k3_slope)?;
        if self.t2_n_per_mm2.is_nan() || self.t2_n_per_mm2 <= self.t1_n_per_mm2 {
            return Err(ParamError::new(
                "t2_n_per_mm2",
                self.t2_n_per_mm2,
                "> t1_n_per_mm2",
            ));
        }
        Ok(())
    }

    /// Wear rate K (µg per metre rolled per mm²) at `Tγ/A` (N/mm², ≥ 0).
    pub fn rate_ug_per_m_mm2(&self, t_gamma_n_per_mm2: f64) -> f64 {
        let t = t_gamma_n_per_mm2.abs();
        if t < self.t1_n_per_mm2 {
            self.k1_slope * t
        } else if t <= self.t2_n_per_mm2 {
            self.k2
        } else {
            let k3 = self.k3_slope * t - self.k3_offset;
            match self.dip {
                UsfdDip::Clamp => k3.max(self.k2),
                UsfdDip::Published => k3.max(0.0),
            }
        }
    }
}

/// Archard (KTH) wear law with Jendel's wear-coefficient map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArchardParams {
    /// Hardness of the softer material, Pa. Default 3.5e9 \[C\].
    pub hardness_pa: f64,
    /// Rolling speed, m/s (slip velocity = |s| V). Default 19.44 (70 km/h).
    pub rolling_speed_m_s: f64,
    /// k for sliding speed below `v1_m_s` (p ≤ 0.8 H). Default 5e-4 \[C\].
    pub k_mild: f64,
    /// k for sliding speed between `v1_m_s` and `v2_m_s`. Default 35e-4 \[C\].
    pub k_severe: f64,
    /// k above `v2_m_s`. Default 5e-4 \[C\].
    pub k_high_speed: f64,
    /// k for p > 0.8 H (seizure). Default 300e-4 \[C\].
    pub k_seizure: f64,
    /// Velocity boundary mild/severe, m/s. Default 0.2 \[C\].
    pub v1_m_s: f64,
    /// Velocity boundary severe/high-speed, m/s. Default 0.7 \[C\].
    pub v2_m_s: f64,
}

impl Default for ArchardParams {
    fn default() -> Self {
        ArchardParams {
            hardness_pa: 3.5e9,
            rolling_speed_m_s: 70.0 / 3.6,
            k_mild: 5e-4,
            k_severe: 35e-4,
            k_high_speed: 5e-4,
            k_seizure: 300e-4,
            v1_m_s: 0.2,
            v2_m_s: 0.7,
        }
    }
}

impl ArchardParams {
    /// Check the parameters.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("hardness_pa", self.hardness_pa)?;
        check_positive("rolling_speed_m_s", self.rolling_speed_m_s)?;
        for (k, v) in [
            ("k_mild", self.k_mild),
            ("k_severe", self.k_severe),
            ("k_high_speed", self.k_high_speed),
            ("k_seizure", self.k_seizure),
            ("v1_m_s", self.v1_m_s),
        ] {
            check_positive(k, v)?;
        }
        if self.v2_m_s.is_nan() || self.v2_m_s <= self.v1_m_s {
            return Err(ParamError::new("v2_m_s", self.v2_m_s, "> v1_m_s"));
        }
        Ok(())
    }

    /// Jendel's wear coefficient at pressure `p` (Pa) and sliding speed `v` (m/s).
    pub fn coefficient(&self, pressure_pa: f64, sliding_speed_m_s: f64) -> f64 {
        if pressure_pa > 0.8 * self.hardness_pa {
            self.k_seizure
        } else if sliding_speed_m_s < self.v1_m_s {
            self.k_mild
        } else if sliding_speed_m_s <= self.v2_m_s {
            self.k_severe
        } else {
            self.k_high_speed
        }
    }
}

/// The wear law of a patch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WearLaw {
    /// USFD wear function.
    Usfd(UsfdParams),
    /// Archard (KTH) with Jendel's map.
    Archard(ArchardParams),
}

impl WearLaw {
    /// Depth removed from a wheel point passing `len_m` of patch with the frictional power
    /// density `|τ·s|` (Pa), the squared pressure (Pa²) and the squared local slip there, m.
    /// USFD: `K(Tγ/A) Δx / ρ` (Tγ/A in N/mm², K µg/(m·mm²) = 1e-3 kg/(m·m²)); Archard:
    /// `k p |s| Δx / H` (the squares keep the roots to this law).
    pub fn depth_m(
        &self,
        power_density_pa: f64,
        pressure_sq_pa2: f64,
        slip_sq: f64,
        len_m: f64,
        density_kg_m3: f64,
    ) -> f64 {
        match self {
            WearLaw::Usfd(p) => {
                p.rate_ug_per_m_mm2(power_density_pa * 1e-6) * 1e-3 * len_m / density_kg_m3
            }
            WearLaw::Archard(p) => {
                let (pr, s) = (pressure_sq_pa2.sqrt(), slip_sq.sqrt());
                let k = p.coefficient(pr, s * p.rolling_speed_m_s);
                k * pr * s * len_m / p.hardness_pa
            }
        }
    }
}

impl Default for WearLaw {
    fn default() -> Self {
        WearLaw::Usfd(UsfdParams::default())
    }
}

/// Density of wheel steel used by default, kg/m³.
pub const STEEL_DENSITY_KG_M3: f64 = 7850.0;

/// Wear of one patch (one evaluation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PatchWear {
    /// Depth removed from a wheel point by one passage through the patch: the maximum over the
    /// strips of the along-x sum (seed Eq. 11), m.
    pub depth_per_pass_m: f64,
    /// Mass lost per metre rolled, µg/m.
    pub mass_loss_ug_per_m: f64,
    /// Wear number of seed Eq. 12 (rigid slip, Eq. 13), N.
    pub wear_number_n: f64,
    /// Index of the strip with the largest depth.
    pub max_strip: usize,
}

/// Wear of the patch whose element fields are `fields`, for creepages `(ξ, η, φ)` (for the
/// wear number) and material density (kg/m³). When `depth_profile_m` is given it receives the
/// per-pass depth of every strip (resized to the number of strips: allocation only when it
/// grows). No allocation otherwise.
pub fn patch_wear(
    fields: &ElementFields,
    creepage: [f64; 3],
    law: &WearLaw,
    density_kg_m3: f64,
    mut depth_profile_m: Option<&mut Vec<f64>>,
) -> PatchWear {
    let [xi, eta, phi] = creepage;
    let dy = fields.dy_m;
    let mut out = PatchWear::default();
    if let Some(v) = depth_profile_m.as_deref_mut() {
        v.clear();
        v.resize(fields.n_rows(), 0.0);
    }
    let mut mass_kg_per_m = 0.0;
    for j in 0..fields.n_rows() {
        let y = fields.row_y_m[j];
        let mut depth = 0.0;
        for e in fields.row_start[j]..fields.row_start[j + 1] {
            let (px, py) = (fields.px_pa[e], fields.py_pa[e]);
            let (sx, sy) = (fields.sx[e], fields.sy[e]);
            let len = fields.len_m[e];
            let x = fields.x_m[e];
            // Eq. 12–13: rigid slip (from the march's strip integrals when there are)
            if !fields.strip_integrals {
                out.wear_number_n +=
                    ((px * (xi - phi * y)).abs() + (py * (eta + phi * x)).abs()) * len * dy;
            }
            // depth per passage of this element, m: over the slip samples of the element
            // where the march made them, else from the element values
            let dz = if fields.slip_samples.enabled {
                fields.slip_samples.of(e).iter().fold(0.0, |d, smp| {
                    d + law.depth_m(
                        smp.power_density_pa,
                        smp.pressure_sq_pa2,
                        smp.slip_sq,
                        smp.len_m,
                        density_kg_m3,
                    )
                })
            } else {
                let pr = fields.pressure_pa[e];
                law.depth_m(
                    (px * sx + py * sy).abs(),
                    pr * pr,
                    sx * sx + sy * sy,
                    len,
                    density_kg_m3,
                )
            };
            depth += dz;
            // volume per metre rolled = Σ dz·dy (per element: depth × strip width per metre)
            mass_kg_per_m += dz * dy * density_kg_m3;
        }
        if fields.strip_integrals {
            let [_, _, _, ax, ay] = fields.strip_force[j];
            out.wear_number_n += ((xi - phi * y).abs() * ax + ay) * dy;
        }
        if let Some(v) = depth_profile_m.as_deref_mut() {
            v[j] = depth;
        }
        if depth > out.depth_per_pass_m {
            out.depth_per_pass_m = depth;
            out.max_strip = j;
        }
    }
    out.mass_loss_ug_per_m = mass_kg_per_m * 1e9;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three USFD regimes at hand-picked points (exact arithmetic of the table).
    #[test]
    fn usfd_regimes() {
        let p = UsfdParams::default();
        assert!((p.rate_ug_per_m_mm2(5.0) - 26.5).abs() < 1e-12);
        assert_eq!(p.rate_ug_per_m_mm2(50.0), 55.0);
        assert!((p.rate_ug_per_m_mm2(100.0) - (6190.0 - 4778.7)).abs() < 1e-9);
        // the dip: published ≈ 0 just above 77.2, clamped 55
        assert_eq!(p.rate_ug_per_m_mm2(77.5), 55.0);
        let pubd = UsfdParams {
            dip: UsfdDip::Published,
            ..UsfdParams::default()
        };
        assert!((pubd.rate_ug_per_m_mm2(77.5) - (61.9 * 77.5 - 4778.7)).abs() < 1e-9);
    }
}
