//! Model choices and errors shared by the contact modules.

use serde::{Deserialize, Serialize};

/// Normal contact model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum NormalModel {
    /// Hertz (elliptic patch from the curvatures at the contact point).
    Hertz,
    /// Kik-Piotrowski non-Hertzian patch (virtual penetration, strip-wise).
    #[default]
    KikPiotrowski,
    /// Kik-Piotrowski with the yaw-modified gap (our MKP-Yaw-compatible recipe,
    /// contact-models.md §5.3).
    MkpYaw,
}

/// Tangential contact model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TangentialModel {
    /// Kalker's FASTSIM on a grid.
    Fastsim,
    /// FaStrip (Sichani, Enblom, Berg 2016): strip theory per lateral strip.
    #[default]
    Fastrip,
}

/// Errors of the contact library.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// A parameter out of range.
    #[error(transparent)]
    Param(#[from] polywear_common::ParamError),
    /// A profile file could not be read or parsed.
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Profile {
        /// The file (or built-in name).
        file: String,
        /// The 1-based line, where there is one.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// No contact was found (the bodies are apart at this position).
    #[error("no contact found: {0}")]
    NoContact(String),
    /// An iterative solution did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// What was being solved.
        what: String,
        /// Iterations made.
        iterations: usize,
        /// Final residual.
        residual: f64,
    },
}

/// The contact-model choices of a scenario (section `[contact]`): which normal and tangential
/// models, the grid, the wear law and the elastic constants of wheel and rail (one steel).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactModelParams {
    /// Normal model: "hertz", "kik-piotrowski" or "mkp-yaw". Default "kik-piotrowski".
    pub normal_model: NormalModel,
    /// Tangential model: "fastsim" or "fastrip". Default "fastrip" (the seed's FaStrip).
    pub tangential_model: TangentialModel,
    /// Elements along the rolling direction over the equivalent-ellipse length 2a, and
    /// strips across the patch. Default [20, 20]: translational creep forces within 0.25 %
    /// of μN of the converged grid, large pure spin within 4.5 % (test
    /// `tangential_grid_convergence_for_dynamics`). Allowed 2..=400 each.
    pub grid: [usize; 2],
    /// Young's modulus of wheel and rail, Pa. Default 2.06e11 \[C\] (Zhai).
    pub young_modulus_pa: f64,
    /// Poisson ratio of wheel and rail. Default 0.28 \[C\]. Allowed 0 < ν < 0.5.
    pub poisson_ratio: f64,
    /// Wear law. Default USFD (R8T wheel steel, parameters.md §4).
    pub wear_law: crate::wear::WearLaw,
    /// Wheel steel density, kg/m³. Default 7850.
    pub density_kg_m3: f64,
}

impl Default for ContactModelParams {
    fn default() -> Self {
        ContactModelParams {
            normal_model: NormalModel::KikPiotrowski,
            tangential_model: TangentialModel::Fastrip,
            grid: [20, 20],
            young_modulus_pa: 2.06e11,
            poisson_ratio: 0.28,
            wear_law: crate::wear::WearLaw::default(),
            density_kg_m3: crate::wear::STEEL_DENSITY_KG_M3,
        }
    }
}

impl ContactModelParams {
    /// Check every value (key names as in the struct; the scenario layer prefixes `contact.`).
    pub fn validate(&self) -> Result<(), polywear_common::ParamError> {
        use polywear_common::{check_positive, ParamError};
        for (i, g) in self.grid.iter().enumerate() {
            if !(2..=400).contains(g) {
                return Err(ParamError::new(format!("grid[{i}]"), g, "2 ..= 400"));
            }
        }
        check_positive("young_modulus_pa", self.young_modulus_pa)?;
        if self.poisson_ratio.is_nan() || self.poisson_ratio <= 0.0 || self.poisson_ratio >= 0.5 {
            return Err(ParamError::new(
                "poisson_ratio",
                self.poisson_ratio,
                "0 < ν < 0.5",
            ));
        }
        check_positive("density_kg_m3", self.density_kg_m3)?;
        match &self.wear_law {
            crate::wear::WearLaw::Usfd(p) => p.validate().map_err(|e| e.prefixed("wear_law.usfd")),
            crate::wear::WearLaw::Archard(p) => {
                p.validate().map_err(|e| e.prefixed("wear_law.archard"))
            }
        }
    }

    /// The tangential-solver options of these parameters (refined discretisation, blended
    /// flexibilities, bound normalised to N; parabolic bound for Hertz, pressure otherwise).
    pub fn tangential_options(&self) -> crate::patch::TangentialOptions {
        crate::patch::TangentialOptions {
            elements_along_x: self.grid[0],
            bound: if self.normal_model == NormalModel::Hertz {
                crate::patch::TractionBound::Parabolic
            } else {
                crate::patch::TractionBound::Pressure
            },
            ..crate::patch::TangentialOptions::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Defaults validate; each bad value is rejected with its key.
    #[test]
    fn contact_model_params_validate() {
        let p = ContactModelParams::default();
        assert!(p.validate().is_ok());
        let bad = ContactModelParams {
            poisson_ratio: 0.5,
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().key, "poisson_ratio");
        let bad = ContactModelParams {
            grid: [1, 20],
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().key, "grid[0]");
        let t: ContactModelParams =
            toml::from_str("normal_model = \"hertz\"\ngrid = [10, 12]\n").unwrap();
        assert_eq!(t.grid, [10, 12]);
        assert!(toml::from_str::<ContactModelParams>("gird = [1, 2]").is_err());
    }
}
